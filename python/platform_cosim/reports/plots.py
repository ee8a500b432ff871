"""The paper's Figs. 10–12, recomputed from our own runs (matplotlib, Agg: no display needed).

Each ``figN_*`` function takes trajectories (anything indexable by CSV column name) and writes
one PNG; the matching ``build_figN`` returns the :class:`~matplotlib.figure.Figure` instead, so
that a test can inspect what is drawn. Every figure follows the same conventions, so a reader
takes it in at a glance:

* legends sit outside the data, right of the axes (constrained layout makes room for them);
* a reference (set-point, reference pose) is drawn on top of the curves, black, thin and
  dashed, so a curve that tracks it still shows through the gaps;
* the windows the metrics are computed over are shaded light grey, labelled once per legend;
  they come from :func:`platform_cosim.experiments.metrics.metric_windows` (through
  :func:`plateau_windows` and :func:`rms_window`), the function that says which samples
  :func:`~platform_cosim.experiments.metrics.compute_metrics` uses, so shading and metric cannot drift
  apart;
* a one-line caption under the axes says what the figure shows.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from ..experiments import metrics  # noqa: E402
from ..experiments.references import PULSE_HEIGHT, SINE_AMPLITUDES, SINE_OMEGA  # noqa: E402

MODE_STYLE = {
    "joint": dict(color="tab:red", label="joint control"),
    "cascade": dict(color="tab:blue", label="cascade (paper, Fig. 8)"),
    "cascade_ff": dict(color="tab:green", label="cascade + feed-forward"),
}
JOINT_COLORS = ("tab:blue", "tab:orange", "tab:green")

#: Style of every reference line: on top of the data (zorder), black, thin, dashed.
REFERENCE_STYLE = dict(color="black", lw=0.9, ls=(0, (4, 3)), zorder=4)
#: Data curves sit between the shading/zero line (below) and the reference (above).
DATA_ZORDER = 2
WINDOW_STYLE = dict(color="0.6", alpha=0.25, lw=0, zorder=0)
#: ``gid`` of the artists a test looks for.
GID_REFERENCE = "reference"
GID_WINDOW = "metric-window"
GID_CAPTION = "caption"
CAPTION_FONTSIZE = 9
DPI = 110


def _run_of(traj, run, default: str):
    """The run whose metric windows a figure shades: ``run`` if given, else the one the
    trajectory recorded (``meta["run"]``, set by ``master.simulate``), else ``default``."""
    if run is not None:
        return run
    return getattr(traj, "meta", {}).get("run") or default


def plateau_windows(traj, run=None) -> list[tuple[float, float]]:
    """(start, end) in s of the plateau-error windows of ``traj`` (mean |error| over
    start ≤ t < end): the pulse run's six, by default; for another run, the ones
    :func:`metrics.metric_windows` finds in its reference."""
    return list(metrics.metric_windows(traj, _run_of(traj, run, "pulse")).plateaus)


def rms_window(traj, run=None, settle: float | None = None) -> tuple[float, float] | None:
    """(start, last sample) in s of the RMS and max-error interval t ≥ rms_from of ``traj``
    (the sine run's t ≥ 10 s, by default); ``None`` if the run defines no RMS metric."""
    start = metrics.metric_windows(traj, _run_of(traj, run, "sine"), settle).rms_from
    if start is None:
        return None
    return float(start), float(np.max(np.asarray(traj["time"])))


def _sine_amplitudes() -> str:
    """The sine run's amplitudes as the paper writes them, e.g. "4°, 4°, 4 cm"."""
    roll, pitch, heave = SINE_AMPLITUDES
    return f"{np.degrees(roll):g}°, {np.degrees(pitch):g}°, {heave * 1e2:g} cm"


def _step_ms(t: np.ndarray) -> str:
    """The communication step of a trajectory, for the captions (e.g. "1 ms")."""
    if len(t) < 2:
        return "?"
    return f"{float(np.median(np.diff(t))) * 1e3:.3g} ms"


def _x_range(t: np.ndarray, t_last: float | None = None) -> tuple[float, float]:
    """x-limits from the first row to one step after the last (the run's duration, so the
    last tick, e.g. 26 s or 40 s, shows)."""
    last = float(t[-1]) if t_last is None else t_last
    step = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    return float(t[0]), last + step


def _figure(width: float, height: float, caption: str) -> Figure:
    """A constrained-layout figure with ``caption`` on one line under the axes; the layout
    keeps the bottom strip free for it."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    strip = 0.38 / height  # figure fraction of the caption line (≈ 0.38 in)
    fig.get_layout_engine().set(rect=(0.0, strip, 1.0, 1.0 - strip))
    fig.text(0.5, 0.1 * strip, caption, ha="center", va="bottom", fontsize=CAPTION_FONTSIZE, gid=GID_CAPTION)
    return fig


def _shade(ax, windows: Sequence[tuple[float, float]], label: str) -> None:
    """Shades the metric windows; only the first carries the legend label."""
    for k, (start, end) in enumerate(windows):
        ax.axvspan(start, end, label=label if k == 0 else "_nolegend_", gid=GID_WINDOW, **WINDOW_STYLE)


def _legend_right(ax, **kwargs) -> None:
    """The axes' legend outside the data, right of the axes, top-aligned."""
    kwargs.setdefault("fontsize", 8)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kwargs)


def _zero_line(ax) -> None:
    ax.axhline(0.0, color="black", lw=0.6, zorder=1)


def _save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


def _pulse_window_label() -> str:
    return f"metric window (last {metrics.PLATEAU_WINDOW:g} s of each plateau)"


def build_fig10(traj, run=None) -> Figure:
    """Fig. 10: strokes q[i] and set-points q_ref[i] in the pulse run under joint control."""
    t = np.asarray(traj["time"])
    caption = (
        f"Strokes q[i] and their set-points q_ref[i] during the pulse run under joint control "
        f"(two-FMU loop, step {_step_ms(t)}); shaded: the windows of the joint plateau-error metric."
    )
    fig = _figure(13.0, 8.0, caption)
    axes = fig.subplots(3, 1, sharex=True)
    windows = plateau_windows(traj, run)
    for i, ax in enumerate(axes, start=1):
        _shade(ax, windows, _pulse_window_label())
        ax.plot(t, 1e3 * np.asarray(traj[f"q[{i}]"]), color=JOINT_COLORS[i - 1], lw=1.4, zorder=DATA_ZORDER,
                label=f"stroke q[{i}]")
        ax.plot(t, 1e3 * np.asarray(traj[f"q_ref[{i}]"]), gid=GID_REFERENCE, label=f"set-point q_ref[{i}]",
                **REFERENCE_STYLE)
        ax.set_ylabel(f"actuator {i} stroke [mm]")
        ax.grid(True, alpha=0.3)
        _legend_right(ax)
    axes[0].set_xlim(*_x_range(t))
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Fig. 10 — joint displacements, pulse run, joint control")
    return fig


def build_fig11(trajs: Mapping[str, object], run=None) -> Figure:
    """Fig. 11: task-space errors (reference − true pose) in the pulse run, per mode.

    Top: heave error in mm (the paper's figure); middle: the same zoomed onto the plateaus,
    where the steady mismatch of joint control shows (transients clipped); bottom: roll and
    pitch errors in degrees.
    """
    first_traj = next(iter(trajs.values()))
    first = np.asarray(first_traj["time"])
    windows = plateau_windows(first_traj, run)  # the modes share the reference, so the windows
    caption = (
        f"Errors e = reference − true pose during the pulse run ({PULSE_HEIGHT * 1e2:g} cm heave pulses), per control mode, "
        f"two-FMU loop, step {_step_ms(first)}; shaded: the windows of the plateau-error metric."
    )
    fig = _figure(13.0, 9.5, caption)
    ax_h, ax_z, ax_a = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2, 2]})
    for ax in (ax_h, ax_z, ax_a):
        _shade(ax, windows, _pulse_window_label())
        _zero_line(ax)
    steady = 0.0
    t_end = float(first[-1])
    for mode, traj in trajs.items():
        style = MODE_STYLE.get(mode, dict(label=mode))
        t = np.asarray(traj["time"])
        t_end = max(t_end, float(t[-1]))
        e_h = 1e3 * (np.asarray(traj["heave_ref"]) - np.asarray(traj["heave_true"]))
        ax_h.plot(t, e_h, lw=1.2, zorder=DATA_ZORDER, **style)
        ax_z.plot(t, e_h, lw=1.2, zorder=DATA_ZORDER, **style)
        for start, end in windows:  # the zoom shows what the metric averages
            mask = (t >= start) & (t < end)
            if mask.any():
                steady = max(steady, float(np.max(np.abs(e_h[mask]))))
        e_r = np.degrees(np.asarray(traj["roll_ref"]) - np.asarray(traj["roll_true"]))
        e_p = np.degrees(np.asarray(traj["pitch_ref"]) - np.asarray(traj["pitch_true"]))
        ax_a.plot(t, e_r, lw=1.0, color=style.get("color"), zorder=DATA_ZORDER, label=f"roll, {style['label']}")
        ax_a.plot(t, e_p, lw=1.0, ls="--", color=style.get("color"), zorder=DATA_ZORDER,
                  label=f"pitch, {style['label']}")
    ax_h.set_ylabel("heave error [mm]")
    zoom = max(2.0 * steady, 0.5)
    ax_z.set_ylim(-zoom, zoom)
    ax_z.set_ylabel("heave error [mm]\n(zoom, transients clipped)")
    ax_a.set_ylabel("roll, pitch error [deg]")
    ax_a.set_xlabel("time [s]")
    ax_a.margins(y=0.15)
    ax_h.set_xlim(*_x_range(first, t_end))
    for ax in (ax_h, ax_z, ax_a):
        ax.grid(True, alpha=0.3)
    _legend_right(ax_h)  # the zoom shows the same curves: one legend beside the two heave panels
    _legend_right(ax_a)
    fig.suptitle("Fig. 11 — task-space error (reference − true pose), pulse run")
    return fig


def build_fig12(trajs: Mapping[str, object], run=None, settle: float | None = None) -> Figure:
    """Fig. 12: sine tracking of roll, pitch (deg) and heave (mm), reference vs true pose,
    with the errors (reference − true) in the second row, for each mode given; shaded: the
    interval of the RMS and max-error metrics (``settle`` as for ``compute_metrics``)."""
    axes_spec = (("roll", "deg", np.degrees), ("pitch", "deg", np.degrees), ("heave", "mm", lambda x: 1e3 * x))
    first = next(iter(trajs.values()))
    t0 = np.asarray(first["time"])
    t_end = max(float(np.max(np.asarray(tr["time"]))) for tr in trajs.values())
    window = rms_window(first, run, settle)  # every mode's run ends at its last sample
    windows = [] if window is None else [(window[0], t_end)]
    shaded = "" if window is None else (
        f"; shaded: t ≥ {window[0]:g} s, the interval of the RMS and max-error metrics"
    )
    caption = (
        f"Sine run ({_sine_amplitudes()} at {SINE_OMEGA:g} rad/s): true pose against the reference (top) and error "
        f"e = reference − true pose (bottom), two-FMU loop, step {_step_ms(t0)}{shaded}."
    )
    fig = _figure(16.0, 8.0, caption)
    axes = fig.subplots(2, 3, sharex=True)
    window_label = "" if window is None else f"metric window (RMS, max: t ≥ {window[0]:g} s)"
    for col, (axis, unit, conv) in enumerate(axes_spec):
        top, bottom = axes[0, col], axes[1, col]
        for ax in (top, bottom):
            _shade(ax, windows, window_label)
        _zero_line(bottom)
        for mode, traj in trajs.items():
            style = MODE_STYLE.get(mode, dict(label=mode))
            t = np.asarray(traj["time"])
            top.plot(t, conv(np.asarray(traj[f"{axis}_true"])), lw=1.4, zorder=DATA_ZORDER, **style)
            bottom.plot(t, conv(np.asarray(traj[f"{axis}_ref"]) - np.asarray(traj[f"{axis}_true"])), lw=1.0,
                        zorder=DATA_ZORDER, **style)
        top.plot(t0, conv(np.asarray(first[f"{axis}_ref"])), gid=GID_REFERENCE, label="reference",
                 **REFERENCE_STYLE)
        top.set_title(f"{axis}: reference vs true pose")
        top.set_ylabel(f"{axis} [{unit}]")
        bottom.set_title(f"{axis} error (reference − true)")
        bottom.set_ylabel(f"{axis} error [{unit}]")
        bottom.set_xlabel("time [s]")
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
    axes[0, 0].set_xlim(*_x_range(t0, t_end))
    # one legend for all six axes (the same curves everywhere), right of the plots
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right upper", fontsize=9)
    fig.suptitle("Fig. 12 — sine tracking, reference vs true pose and error")
    return fig


#: The file names of the paper's figures in an output directory.
FIGURE_FILES = {
    "fig10": "fig10_joint_displacements.png",
    "fig11": "fig11_heave_error.png",
    "fig12": "fig12_sine_tracking.png",
}


def write_paper_figures(trajs: Mapping[tuple[str, str], object], out: str | Path, modes: Sequence[str] | None = None
                        ) -> list[Path]:
    """Writes Figs. 10–12 into ``out`` from the runs ``trajs[(run, mode)]`` that exist.

    Fig. 10 needs ("pulse", "joint"); Fig. 11 takes every pulse run, Fig. 12 every sine run,
    in the order of ``modes`` (default: the order of ``trajs``). Returns the paths written.
    """
    out = Path(out)
    if modes is None:
        modes = list(dict.fromkeys(mode for _, mode in trajs))
    written = []
    if ("pulse", "joint") in trajs:
        written.append(fig10_joint_displacements(trajs[("pulse", "joint")], out / FIGURE_FILES["fig10"], "pulse"))
    pulse = {m: trajs[("pulse", m)] for m in modes if ("pulse", m) in trajs}
    if pulse:
        written.append(fig11_heave_error(pulse, out / FIGURE_FILES["fig11"], "pulse"))
    sine = {m: trajs[("sine", m)] for m in modes if ("sine", m) in trajs}
    if sine:
        written.append(fig12_sine_tracking(sine, out / FIGURE_FILES["fig12"], "sine"))
    return written


def fig10_joint_displacements(traj, path: str | Path, run=None) -> Path:
    """Writes Fig. 10 (:func:`build_fig10`) to ``path``."""
    return _save(build_fig10(traj, run), path)


def fig11_heave_error(trajs: Mapping[str, object], path: str | Path, run=None) -> Path:
    """Writes Fig. 11 (:func:`build_fig11`) to ``path``."""
    return _save(build_fig11(trajs, run), path)


def fig12_sine_tracking(trajs: Mapping[str, object], path: str | Path, run=None, settle: float | None = None) -> Path:
    """Writes Fig. 12 (:func:`build_fig12`) to ``path``."""
    return _save(build_fig12(trajs, run, settle), path)
