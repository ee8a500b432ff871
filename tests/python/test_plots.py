"""The paper's Figs. 10–12 (platform_cosim.reports.plots) read at a glance: legends outside the data,
the reference on top, the metric windows shaded where the metrics look, a caption, the
expected file names. Synthetic trajectories built by hand (no FMU runs), rendered with Agg.

    .venv/bin/python -m pytest tests/python/test_plots.py -q
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.transforms import Bbox

from _helpers import synthetic

from platform_cosim.experiments import metrics
from platform_cosim.reports import plots
from platform_cosim.masters.closed_loop import Trajectory
from platform_cosim.experiments.references import pulse_reference, sine_reference

H = 0.01  # s: a coarse grid keeps the test fast; the figures do not depend on the step




def _pulse_runs() -> dict[str, Trajectory]:
    n = int(round(26.0 / H))
    t = np.arange(n) * H
    href = np.array([pulse_reference(x)[2] for x in t])
    lagged = np.concatenate([np.zeros(30), href[:-30]])  # a 0.3 s lag
    runs = {}
    for mode, offset in (("joint", 0.004), ("cascade", 0.0002), ("cascade_ff", 0.0)):
        joint = float(mode == "joint")
        cols = {"heave_ref": href, "heave_true": lagged - offset,
                "roll_true": 0.001 * joint * np.sin(t), "pitch_true": -0.0027 * joint}  # fmt: skip
        for i in (1, 2, 3):
            cols[f"q_ref[{i}]"] = 0.25 + href * (1 + 0.1 * i)
            cols[f"q[{i}]"] = 0.25 + lagged * (1 + 0.1 * i)
        runs[mode] = synthetic(n, H, **cols)
    return runs


def _sine_runs() -> dict[str, Trajectory]:
    n = int(round(40.0 / H))
    t = np.arange(n) * H
    refs = np.array([sine_reference(x) for x in t])
    lag = np.array([sine_reference(x - 0.02) for x in t])
    runs = {}
    for mode, gain in (("cascade", 0.97), ("cascade_ff", 1.0)):
        cols = {}
        for i, a in enumerate(("roll", "pitch", "heave")):
            cols[f"{a}_ref"] = refs[:, i]
            cols[f"{a}_true"] = lag[:, i] * gain
        runs[mode] = synthetic(n, H, **cols)
    return runs


@pytest.fixture(scope="module")
def pulse():
    return _pulse_runs()


@pytest.fixture(scope="module")
def sine():
    return _sine_runs()


@pytest.fixture(scope="module")
def figures(pulse, sine):
    """The three figures, drawn once (the layout is final only after a draw)."""
    figs = {
        "fig10": plots.build_fig10(pulse["joint"]),
        "fig11": plots.build_fig11(pulse),
        "fig12": plots.build_fig12(sine),
    }
    for fig in figs.values():
        fig.canvas.draw()
    return figs


def _legends(fig):
    return [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)


def _overlap_area(a: Bbox, b: Bbox) -> float:
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(w, 0.0) * max(h, 0.0)


def _spans(ax) -> list[tuple[float, float]]:
    """x-ranges (data coordinates) of the shaded metric windows of ``ax``, sorted."""
    out = []
    for patch in ax.patches:
        if patch.get_gid() != plots.GID_WINDOW:
            continue
        verts = patch.get_patch_transform().transform(patch.get_path().vertices)
        out.append((float(verts[:, 0].min()), float(verts[:, 0].max())))
    return sorted(out)


@pytest.mark.parametrize("name", ["fig10", "fig11", "fig12"])
def test_legends_are_outside_every_axes_and_inside_the_figure(figures, name):
    fig = figures[name]
    renderer = fig.canvas.get_renderer()
    legends = _legends(fig)
    assert legends, f"{name} has no legend"
    fig_box = fig.bbox
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            area = _overlap_area(box, ax.get_window_extent(renderer))
            assert area == 0.0, f"{name}: a legend covers {area:.0f} px² of the axes '{ax.get_ylabel()}'"
        assert fig_box.x0 <= box.x0 and box.x1 <= fig_box.x1 and fig_box.y0 <= box.y0 and box.y1 <= fig_box.y1, (
            f"{name}: a legend is cut off at the figure's edge: {box} not in {fig_box}"
        )


@pytest.mark.parametrize(
    "name,expected_axes", [("fig10", 3), ("fig12", 3)], ids=["fig10 set-points", "fig12 reference pose"]
)
def test_reference_is_drawn_on_top_in_a_distinct_style(figures, pulse, sine, name, expected_axes):
    fig = figures[name]
    with_reference = 0
    for ax in fig.axes:
        refs = [line for line in ax.get_lines() if line.get_gid() == plots.GID_REFERENCE]
        if not refs:
            continue
        with_reference += 1
        assert len(refs) == 1
        ref = refs[0]
        others = [a for a in ax.get_lines() + ax.patches if a is not ref]
        data_lines = [line for line in ax.get_lines() if line is not ref and len(line.get_xdata()) > 2]
        assert data_lines, "no data curve beside the reference"
        assert ref.get_zorder() > max(a.get_zorder() for a in others), "reference is not the topmost line"
        assert ref.get_visible() and ref.get_alpha() in (None, 1.0)
        assert ref.get_linestyle() != "-" and ref.get_color() == "black"
        assert ref.get_linewidth() < min(line.get_linewidth() for line in data_lines), "reference not thinner"
        # it is the reference of the run (converted to display units), inside the visible range
        y = np.asarray(ref.get_ydata())
        if name == "fig10":
            i = int(ax.get_ylabel().split()[1])
            expected = 1e3 * np.asarray(pulse["joint"][f"q_ref[{i}]"])
        else:
            axis = ax.get_ylabel().split()[0]
            ref_col = np.asarray(next(iter(sine.values()))[f"{axis}_ref"])
            expected = 1e3 * ref_col if axis == "heave" else np.degrees(ref_col)
        np.testing.assert_allclose(y, expected)
        lo, hi = ax.get_ylim()
        assert lo <= y.min() and y.max() <= hi
        labels = [t.get_text() for legend in _legends(fig) for t in legend.get_texts()]
        assert ref.get_label() in labels, "reference missing from the legend"
    assert with_reference == expected_axes


@pytest.mark.parametrize("name", ["fig10", "fig11"])
def test_pulse_figures_shade_exactly_the_plateau_windows(figures, pulse, name):
    t = np.asarray(pulse["joint"]["time"])
    used = np.any(metrics.plateau_masks(t), axis=0)  # the samples the plateau metrics average
    expected = [(end - metrics.PLATEAU_WINDOW, end) for end in metrics.PLATEAU_ENDS]
    assert metrics.metric_windows(pulse["joint"], "pulse").plateaus == expected
    for ax in figures[name].axes:
        spans = _spans(ax)
        assert len(spans) == len(metrics.PLATEAU_ENDS), ax.get_ylabel()
        np.testing.assert_allclose(spans, expected, rtol=0, atol=1e-12)
        shaded = np.any([(t >= a) & (t < b) for a, b in spans], axis=0)
        assert np.array_equal(shaded, used), "the shading and the metric's samples differ"


def test_sine_figure_shades_the_rms_interval(figures, sine):
    traj = next(iter(sine.values()))
    t = np.asarray(traj["time"])
    assert metrics.metric_windows(traj, "sine").rms_from == metrics.SINE_SETTLE
    e = np.where(t >= metrics.SINE_SETTLE, 1.0, 1e3)  # large outside the metric's interval
    for ax in figures["fig12"].axes:
        spans = _spans(ax)
        assert len(spans) == 1, ax.get_title()
        start, end = spans[0]
        assert start == metrics.SINE_SETTLE and end == t[-1]
        inside = (t >= start) & (t <= end)
        # the metric over the shaded samples alone is the metric of the run
        assert metrics.rms_and_max(t, e) == metrics.rms_and_max(t[inside], e[inside], t_from=-math.inf)


def test_a_custom_run_shades_the_windows_its_metrics_use():
    """A trajectory of another reference (steps at 1 s and 4 s, meta["run"] not a paper run):
    the plateau windows and the RMS interval shaded are those of metrics.metric_windows."""
    n = int(round(7.0 / H))
    t = np.arange(n) * H
    href = np.where(t >= 4.0, 0.01, np.where(t >= 1.0, 0.02, 0.0))
    roll_ref = np.radians(1.0) * (t >= 1.0)
    traj = synthetic(n, H, heave_ref=href, heave_true=0.98 * href, roll_ref=roll_ref, roll_true=roll_ref)
    traj.meta["run"] = "my_steps"
    windows = metrics.metric_windows(traj)
    assert windows.plateaus, "the reference has plateaus"
    fig11 = plots.build_fig11({"cascade": traj})
    for ax in fig11.axes:
        np.testing.assert_allclose(_spans(ax), windows.plateaus, rtol=0, atol=1e-12)
    fig12 = plots.build_fig12({"cascade": traj}, settle=2.5)
    assert metrics.metric_windows(traj, settle=2.5).rms_from == 2.5
    for ax in fig12.axes:
        assert _spans(ax) == [(2.5, float(t[-1]))]


@pytest.mark.parametrize("name", ["fig10", "fig11", "fig12"])
def test_metric_window_is_labelled_once_per_legend(figures, name):
    fig = figures[name]
    counts = [sum("metric window" in t.get_text() for t in legend.get_texts()) for legend in _legends(fig)]
    assert counts and all(c == 1 for c in counts), counts


@pytest.mark.parametrize("name", ["fig10", "fig11", "fig12"])
def test_each_figure_has_a_one_line_caption_under_the_axes(figures, name):
    fig = figures[name]
    renderer = fig.canvas.get_renderer()
    captions = [t for t in fig.texts if t.get_gid() == plots.GID_CAPTION]
    assert len(captions) == 1
    text = captions[0].get_text()
    assert len(text) > 40 and "\n" not in text and "shaded" in text
    box = captions[0].get_window_extent(renderer)
    assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1 and box.y0 >= fig.bbox.y0, "caption cut off"
    lowest = min(ax.get_tightbbox(renderer).y0 for ax in fig.axes)
    assert box.y1 <= lowest, "caption overlaps the axes (tick labels, x label)"


@pytest.mark.parametrize(
    "name,units",
    [("fig10", {"[mm]", "[s]"}), ("fig11", {"[mm]", "[deg]", "[s]"}), ("fig12", {"[mm]", "[deg]", "[s]"})],
)
def test_axes_labels_carry_units(figures, name, units):
    labels = " ".join(ax.get_ylabel() + " " + ax.get_xlabel() for ax in figures[name].axes)
    for unit in units:
        assert unit in labels, f"{name}: no axis in {unit}"
    for ax in figures[name].axes:
        assert "[" in ax.get_ylabel(), f"{name}: y label without unit: {ax.get_ylabel()!r}"


def test_figures_are_written_with_the_expected_names(tmp_path, pulse, sine):
    trajs = {("pulse", m): tr for m, tr in pulse.items()} | {("sine", m): tr for m, tr in sine.items()}
    written = plots.write_paper_figures(trajs, tmp_path / "out")
    assert [p.name for p in written] == [
        "fig10_joint_displacements.png",
        "fig11_heave_error.png",
        "fig12_sine_tracking.png",
    ]
    for p in written:
        assert p.parent == tmp_path / "out"
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p
        assert p.stat().st_size > 20_000, p  # a real figure, not an empty canvas
    # only what was run is drawn: no joint pulse run, no Fig. 10; no sine run, no Fig. 12
    only_cascade = plots.write_paper_figures({("pulse", "cascade"): pulse["cascade"]}, tmp_path / "partial")
    assert [p.name for p in only_cascade] == ["fig11_heave_error.png"]


def test_a_legend_inside_the_data_is_detected(pulse):
    """The overlap check itself can fail: a legend put back inside the axes is caught."""
    fig = plots.build_fig11(pulse)
    fig.axes[0].legend(loc="upper right")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.axes[0].get_legend().get_window_extent(renderer)
    assert _overlap_area(box, fig.axes[0].get_window_extent(renderer)) > 0.0



# ---- the cueing figure (platform_cosim.cueing.plots) ------------------------------------------


class _CueingRun:
    """The parts of a cueing chain run the figure reads: time and two components' columns."""

    def __init__(self):
        self.time = np.arange(0.0, 20.0, 0.05)
        t = self.time
        self._motion = {"roll_true": 0.02 * np.sin(t), "pitch_true": 0.03 * np.sin(0.5 * t),
                        "heave_true": 0.01 * np.sin(0.3 * t)}  # fmt: skip
        for i in (1, 2, 3):
            self._motion[f"q[{i}]"] = 0.25 + 0.05 * i * np.sin(0.4 * t)
        self._cueing = {"roll_ref": 0.021 * np.sin(t), "pitch_ref": 0.031 * np.sin(0.5 * t),
                        "heave_ref": 0.011 * np.sin(0.3 * t)}  # fmt: skip

    def component(self, name):
        return {"motion": self._motion, "cueing": self._cueing}[name]


def test_cueing_figure_legends_outside_references_on_top_caption_no_spec(tmp_path):
    from platform_cosim.cueing.plots import build_manoeuvre_figure, manoeuvre_figure

    run = _CueingRun()
    t = run.time
    axes = ("f_x", "f_y", "f_z", "omega_x", "omega_y")
    felt = {a: (np.sin(k * t), 0.8 * np.sin(k * t)) for k, a in enumerate(axes, start=1)}
    result = {"platform_felt": felt,
              "workspace": {"peak_stroke_used": 0.12, "guard_active_time": 0.0, "end_stop_contacts": 0}}  # fmt: skip
    fig = build_manoeuvre_figure(run, result, "test manoeuvre")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = _legends(fig)
    assert len(legends) == 4
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            assert _overlap_area(box, ax.get_window_extent(renderer)) == 0.0
        assert box.x1 <= fig.bbox.x1, "legend cut off"
    checked = 0
    for ax in fig.axes:  # the pose panel and its heave twin
        refs = [line for line in ax.get_lines() if line.get_label().endswith("_ref")]
        platform = [line for line in ax.get_lines() if "(platform)" in line.get_label()]
        for ref in refs:
            assert ref.get_zorder() > max(line.get_zorder() for line in platform), ref.get_label()
            checked += 1
    assert checked == 3  # roll_ref, pitch_ref, heave_ref
    captions = [t for t in fig.texts if t.get_gid() == plots.GID_CAPTION]
    assert len(captions) == 1 and "end-stop contacts" in captions[0].get_text()
    texts = [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]
    assert not [x for x in texts if "SPEC §" in x], "a figure a user reads cites SPEC §n"
    path = manoeuvre_figure(run, result, tmp_path / "cueing_test.png", "test manoeuvre")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
