"""Issue 18 through the FMUs: in ``cascade_ff`` a reference on one task axis moves no other axis
(0.05° roll and pitch, 0.5 mm heave), every axis tracks its reference as the response model M(z)
(computed in numpy by ``platform_cosim.experiments.decoupling``, not taken from the controller), and the
checks that say so fail when the controller is broken.

What runs here (about 25 s): every bump and step of every (design, payload) through the three
systems (two-FMU loop at 1 ms, MotionSystem at 1 ms and at 10 ms); the paper's sine run through
MotionSystem at 1 ms for every (design, payload) and through the two-FMU loop once (MotionSystem
at 1 ms equals the two-FMU loop bit for bit, SPEC §8, tests/python/test_motion_system.py); the
paper's pulse run through MotionSystem at 1 and 10 ms and the two-FMU loop once; the chirps at
1 and 10 ms; the same checks on broken controllers (no jerk feedforward, legs 2 and 3 unequal,
the paper's ``cascade`` mode). The full matrix and its report: ``python -m
platform_cosim.experiments.decoupling``.

    .venv/bin/python -m pytest tests/python/test_decoupling.py -q
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from platform_cosim.experiments import decoupling as dec
from platform_cosim.experiments.metrics import AXES

REPO = Path(__file__).resolve().parents[2]
SYSTEM_IDS = {s: s.label.replace(" ", "") for s in dec.SYSTEMS}
TWO_FMU, MS_1MS, MS_10MS = dec.SYSTEMS

@pytest.fixture(scope="module")
def fmus(plant_fmu, controller_fmu, motion_system_fmu):
    return dec.Fmus(plant_fmu, controller_fmu, motion_system_fmu)


@pytest.fixture(scope="module")
def model(fmus):
    return dec.model_of(fmus.motion_system)


@pytest.fixture(scope="module")
def case(fmus, model):
    """``case(system, design, payload, kind, axis=None)``: the rows of one case of the matrix,
    run once per module (the MotionSystem 1 ms bumps of the paper's design at payload 1, the
    figure's, keep their trajectories)."""
    cache = {}

    def get(system, design, payload, kind, axis=None):
        key = (system, design, payload, kind, axis)
        if key not in cache:
            keep = (system, design, payload) == dec.FIGURE_RUN and kind == "bump"
            cache[key] = dec.run_case(fmus, system, design, payload, kind, axis, model=model, keep=keep)
        return cache[key]

    get.cache = cache
    return get


@pytest.fixture(scope="module")
def chirp(fmus, model):
    cache = {}

    def get(axis, h):
        if (axis, h) not in cache:
            cache[(axis, h)] = dec.chirp_case(fmus, axis, h, model=model)
        return cache[(axis, h)]

    get.cache = cache
    return get


def _failed(rows) -> set[str]:
    return {c["what"] for r in rows for c in r["checks"] if not c["passed"]}


def _explain(rows) -> str:
    return "; ".join(f"{c['what']} = {c['measured']} (required {c['limit']})" for r in rows for c in r["checks"])


# ---- the response model, in numpy ------------------------------------------------------------------


def test_the_response_model_is_the_issues_definition():
    """M(z): the sampled triple integrator, jerk held over T, with the three poles of A − BK at
    p = e^{−ωT} (the characteristic polynomial is (z − p)³), unit DC gain, no overshoot on a
    step, and close to the continuous ω³/(s + ω)³ it samples."""
    m = dec.response_model(400.0, 1e-3)
    T = 1e-3
    np.testing.assert_array_equal(m.A, [[1, T, T * T / 2], [0, 1, T], [0, 0, 1]])
    np.testing.assert_allclose(m.B, [T**3 / 6, T * T / 2, T], rtol=1e-15)
    p = math.exp(-0.4)
    np.testing.assert_allclose(np.poly(m.F), [1.0, -3 * p, 3 * p * p, -(p**3)], rtol=0, atol=1e-12)
    assert abs(m.frequency_response(0.0)[0] - 1.0) < 1e-12
    y = m.simulate(np.concatenate([np.zeros(5), np.ones(200)]))
    assert y[-1] == pytest.approx(1.0, abs=1e-9) and y.max() <= 1.0 + 1e-12 and y[5] == 0.0
    # Its frequency response is what simulate() gives a sine in steady state …
    f = 2.0
    n = np.arange(4000)
    u = np.sin(2 * math.pi * f * n * T)
    out = m.simulate(u)[2000:]
    fit = np.linalg.lstsq(np.column_stack([np.sin(2 * math.pi * f * n[2000:] * T), np.cos(2 * math.pi * f * n[2000:] * T)]),
                          out, rcond=None)[0]
    np.testing.assert_allclose(complex(fit[0], fit[1]), m.frequency_response(f)[0], atol=1e-9)
    # … and close to the continuous model: the delay 3/ω and one sample.
    for fi in (0.5, 1.0, 2.0):
        continuous = (400.0 / (2j * math.pi * fi + 400.0)) ** 3
        discrete = m.frequency_response(fi)[0]
        assert abs(abs(discrete) / abs(continuous) - 1) < 1e-2
        assert abs(math.degrees(np.angle(discrete / continuous))) < 0.5
    assert math.degrees(np.angle(m.frequency_response(2.0)[0])) == pytest.approx(-5.83, abs=0.01)


def test_the_fine_interpolation_reaches_each_held_value_at_its_steps_last_sample():
    held = np.array([0.0, 1.0, 1.0, 3.0])
    np.testing.assert_array_equal(dec.fine_interpolation(held, 1), held)
    fine = dec.fine_interpolation(held, 4)
    np.testing.assert_allclose(fine, [0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1, 1, 1.5, 2, 2.5, 3])
    assert list(fine[3::4]) == list(held)


def test_the_model_of_the_fmu_uses_its_declared_bandwidth_and_sample_period(fmus, model):
    assert model.omega == float(fmus.motion_system.variable("reference_bandwidth").start) == 400.0
    assert model.period == float(fmus.motion_system.variable("T_inner").start) == 1e-3
    # the controller declares the same (the two-FMU loop runs it)
    assert float(fmus.controller.variable("reference_bandwidth").start) == model.omega


# ---- 1 and 2: decoupled and tracked ------------------------------------------------------------------


TRANSIENTS = [
    pytest.param(system, design, payload, kind, axis, id=f"{SYSTEM_IDS[system]}-{design}-{payload:g}-{kind}-{axis}")
    for system in dec.SYSTEMS
    for design, payload in dec.DESIGN_PAYLOADS
    for kind in ("bump", "step")
    for axis in AXES
]


@pytest.mark.parametrize("system,design,payload,kind,axis", TRANSIENTS)
def test_a_bump_or_step_on_one_axis_moves_no_other_axis_and_does_not_overshoot(case, system, design, payload, kind,
                                                                                   axis):
    """The other two axes stay within 0.05° / 0.5 mm of where they were; the commanded axis
    overshoots by at most 5 %; a bump's max error is at most 10 % of its height at 1 ms."""
    (row,) = case(system, design, payload, kind, axis)
    names = {c["what"] for c in row["checks"]}
    others = [a for a in AXES if a != axis]
    assert {f"{o} moved by the {axis} {kind}" for o in others} <= names
    assert f"{axis} {kind} overshoot" in names
    assert (f"{axis} bump max error" in names) == (kind == "bump" and system.h == 1e-3)
    assert row["passed"], _explain([row])


@pytest.mark.parametrize("design,payload", dec.DESIGN_PAYLOADS, ids=lambda v: str(v))
def test_at_10_ms_a_bump_errs_by_the_interpolation_delay_and_the_models_own(case, design, payload):
    """At 10 ms the max error is reported, not required: the reference set at t_k is reached
    over the next step, so even a perfect follower leaves the bound |ref(t_k) − ref(t_{k−1})|
    (7.8 % of the bump), and the platform errs as the model on the interpolated reference does,
    give or take what the task shapers' jerk limit takes off the bump's start (a jump of its
    acceleration, and the kinks of the interpolated reference; up to 1.5 % of the
    amplitude)."""
    for axis in AXES:
        (row,) = case(MS_10MS, design, payload, "bump", axis)
        assert 7.5 < row["bound_pct"] < 7.9
        assert row["bound_pct"] < row["max_error_pct"] < 16.0
        assert abs(row["max_error_pct"] - row["model_max_error_pct"]) < 2.5


SINES = [pytest.param(MS_1MS, d, m, id=f"MotionSystem1ms-{d}-{m:g}") for d, m in dec.DESIGN_PAYLOADS] + [
    pytest.param(TWO_FMU, "robust", 2.0, id="two-FMU1ms-robust-2")
]


@pytest.mark.parametrize("system,design,payload", SINES)
def test_the_papers_sine_is_tracked_to_1_percent_rms_and_errs_as_the_model(case, system, design, payload):
    rows = case(system, design, payload, "sine")
    assert [r["axis"] for r in rows] == list(AXES)
    assert all(r["checks"] for r in rows)
    assert all(r["passed"] for r in rows), _explain(rows)
    for r in rows:
        # decoupled: what is left beyond the model's own error is small (the kinematic
        # mismatch the 60 ms task loop follows: 0.23 % on pitch, 0.1 % on heave)
        assert r["beyond_model_rms_pct"] < 0.5, r


PULSES = [
    pytest.param(system, d, m, id=f"{SYSTEM_IDS[system]}-{d}-{m:g}")
    for system in (MS_1MS, MS_10MS)
    for d, m in dec.DESIGN_PAYLOADS
] + [pytest.param(TWO_FMU, "paper", 1.0, id="two-FMU1ms-paper-1")]


@pytest.mark.parametrize("system,design,payload", PULSES)
def test_the_papers_pulse_overshoots_by_at_most_5_percent(case, system, design, payload):
    (row,) = case(system, design, payload, "pulse")
    assert [c["what"] for c in row["checks"]] == ["pulse heave overshoot"]
    assert row["passed"], _explain([row])


# ---- 3: the response model, by chirps ------------------------------------------------------------------


@pytest.mark.parametrize("h", [1e-3, 10e-3], ids=["1ms", "10ms"])
@pytest.mark.parametrize("axis", AXES)
def test_a_chirp_through_motion_system_follows_the_response_model(chirp, axis, h):
    """Within 5 % and 5° of M from 0.1 to 2 Hz, the other axes below 1 % (1° ≡ 10 mm). At 10 ms
    M runs on the fine interpolation of the held rows; M alone would be more than 5° off at 2 Hz
    (the interpolation's 9 ms), so the check sees the interpolation."""
    c = chirp(axis, h)
    assert c["bins"] >= 30 and min(c["frequencies_hz"]) <= 0.15 and max(c["frequencies_hz"]) >= 1.95
    assert c["magnitude_dev"] <= dec.CHIRP_MAGNITUDE_TOLERANCE, c
    assert c["phase_dev_deg"] <= dec.CHIRP_PHASE_TOLERANCE_DEG, c
    assert max(c["coupling"].values()) < dec.CHIRP_COUPLING_LIMIT, c
    assert c["passed"]
    if h == 1e-3:
        assert c["analytic_magnitude_dev"] <= dec.CHIRP_MAGNITUDE_TOLERANCE
        assert c["analytic_phase_dev_deg"] <= dec.CHIRP_PHASE_TOLERANCE_DEG
    else:
        assert c["without_interpolation_phase_dev_deg"] > dec.CHIRP_PHASE_TOLERANCE_DEG


# ---- every check can fail ------------------------------------------------------------------------------------


def test_the_checks_fail_without_the_jerk_feedforward(fmus, model):
    """ff_jerk_gain = 0 on every leg: the legs no longer follow the model, each with its own
    lag, so the bumps move the other axes, overshoot and err, the pulse overshoots and the
    chirp leaves the model and couples the axes."""
    broken = {f"ff_jerk_gain[{i}]": 0.0 for i in (1, 2, 3)}
    kw = dict(model=model, controller_overrides=broken)
    heave = dec.run_case(fmus, MS_1MS, "paper", 1.0, "bump", "heave", **kw)
    assert {"pitch moved by the heave bump", "heave bump overshoot", "heave bump max error"} <= _failed(heave)
    pitch = dec.run_case(fmus, MS_1MS, "paper", 1.0, "bump", "pitch", **kw)
    assert "heave moved by the pitch bump" in _failed(pitch)
    assert "pulse heave overshoot" in _failed(dec.run_case(fmus, MS_1MS, "paper", 1.0, "pulse", **kw))
    c = dec.chirp_case(fmus, "pitch", 1e-3, controller_overrides=broken, model=model)
    assert c["magnitude_dev"] > dec.CHIRP_MAGNITUDE_TOLERANCE and c["phase_dev_deg"] > dec.CHIRP_PHASE_TOLERANCE_DEG
    assert c["coupling"]["heave"] > dec.CHIRP_COUPLING_LIMIT and not c["passed"]


def test_the_roll_checks_fail_when_legs_2_and_3_differ(fmus, model):
    """Roll moves legs 2 and 3 against each other (same actuators): only an asymmetry between
    them couples roll to pitch and heave. ff_jerk_gain[3] = 0 makes one."""
    broken = {"ff_jerk_gain[3]": 0.0}
    kw = dict(model=model, controller_overrides=broken)
    roll = dec.run_case(fmus, MS_1MS, "paper", 1.0, "bump", "roll", **kw)
    assert {"pitch moved by the roll bump", "heave moved by the roll bump"} <= _failed(roll)
    heave = dec.run_case(fmus, MS_1MS, "paper", 1.0, "bump", "heave", **kw)
    assert "roll moved by the heave bump" in _failed(heave)
    c = dec.chirp_case(fmus, "roll", 1e-3, controller_overrides=broken, model=model)
    assert min(c["coupling"].values()) > dec.CHIRP_COUPLING_LIMIT and not c["passed"]


def test_the_tracking_checks_fail_in_the_papers_cascade_mode(fmus, model):
    """``cascade`` (the paper's 60 ms task loop, no reference model): its legs barely move within
    a 0.4 s bump (so nothing couples), but it neither tracks the bump nor the sine, and it is
    not the response model."""
    kw = dict(model=model, mode="cascade")
    bump = dec.run_case(fmus, MS_1MS, "paper", 1.0, "bump", "heave", **kw)
    assert "heave bump max error" in _failed(bump)
    sine = dec.run_case(fmus, MS_1MS, "paper", 1.0, "sine", **kw)
    assert {f"sine {a} RMS error" for a in AXES} <= _failed(sine)
    c = dec.chirp_case(fmus, "heave", 1e-3, model=model, mode="cascade")
    assert c["phase_dev_deg"] > dec.CHIRP_PHASE_TOLERANCE_DEG and not c["passed"]


def test_the_two_fmu_loop_needs_the_payload_on_both_fmus(fmus, model):
    """The controller's jerk feedforward is payload·jerk/b0: a controller left at payload 1
    driving the plant at payload 2 pitches the platform on a heave bump. (``decoupling.run``
    sets ``payload`` on both FMUs, which is why the matrix passes.)"""
    rows = dec.run_case(fmus, TWO_FMU, "robust", 2.0, "bump", "heave", model=model,
                        controller_overrides={"payload": 1.0})
    assert {"pitch moved by the heave bump", "heave bump overshoot", "heave bump max error"} <= _failed(rows)


def test_a_failing_case_fails_its_requirement_line(case, chirp):
    rows = case(MS_1MS, "paper", 1.0, "bump", "heave")
    bad = [dict(rows[0], cross={"roll": 0.0, "pitch": math.radians(0.2)})]
    bad[0]["checks"] = dec.checks_of(bad[0], 1e-3)
    bad[0]["passed"] = all(c["passed"] for c in bad[0]["checks"])
    assert not bad[0]["passed"]
    lines = {w: ok for w, ok, _ in dec.requirements(bad + case(MS_1MS, "paper", 1.0, "step", "heave")
                                                     + case(MS_1MS, "paper", 1.0, "sine")
                                                     + case(MS_1MS, "paper", 1.0, "pulse"), [chirp("heave", 1e-3)])}
    pitch_line = next(w for w in lines if w.startswith("decoupled: pitch"))
    assert lines[pitch_line] is False
    assert all(ok for w, ok in lines.items() if w != pitch_line)


# ---- the figure, the report, the runner ---------------------------------------------------------------


@pytest.fixture(scope="module")
def figure(case):
    bumps = {axis: case(MS_1MS, "paper", 1.0, "bump", axis)[0]["traj"] for axis in AXES}
    fig = dec.build_figure(bumps)
    fig.canvas.draw()
    return fig, bumps


def test_the_figure_shows_each_bump_with_its_reference_on_top_and_the_other_axes_magnified(figure):
    from platform_cosim.reports import plots

    fig, bumps = figure
    renderer = fig.canvas.get_renderer()
    commanded = [ax for ax in fig.axes if "commanded axis" in ax.get_title()]
    assert len(commanded) == 3
    for ax, axis in zip(commanded, AXES):
        refs = [line for line in ax.get_lines() if line.get_gid() == plots.GID_REFERENCE]
        assert len(refs) == 1
        ref = refs[0]
        data = [line for line in ax.get_lines() if line is not ref]
        assert data and ref.get_zorder() > max(line.get_zorder() for line in data)
        assert ref.get_color() == "black" and ref.get_linestyle() != "-"
        assert ref.get_linewidth() < min(line.get_linewidth() for line in data)
        assert f"[{dec.UNITS[axis]}]" in ax.get_ylabel()
        assert np.max(ref.get_ydata()) == pytest.approx(dec.BUMP_AMPLITUDES[axis] * dec.SCALE[axis], rel=1e-3)
    # the other two axes of each bump, each on its own magnified y axis (mdeg, µm)
    magnified = [ax for ax in fig.axes if "magnified" in ax.get_title() or ax.get_title() == ""]
    assert len(magnified) == 6
    labels = " ".join(ax.get_ylabel() for ax in magnified)
    assert labels.count("[mdeg]") == 4 and labels.count("[µm]") == 2
    # legends outside every axes, inside the figure
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 6
    for legend in legends:
        box = legend.get_window_extent(renderer)
        assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1
        for ax in fig.axes:
            a = ax.get_window_extent(renderer)
            overlap = max(0.0, min(a.x1, box.x1) - max(a.x0, box.x0)) * max(0.0, min(a.y1, box.y1) - max(a.y0, box.y0))
            assert overlap == 0.0, f"a legend covers the axes {ax.get_title()!r}"
    captions = [t for t in fig.texts if t.get_gid() == plots.GID_CAPTION]
    assert len(captions) == 1 and "\n" not in captions[0].get_text()
    assert captions[0].get_window_extent(renderer).y1 <= min(ax.get_tightbbox(renderer).y0 for ax in fig.axes)


def test_the_report_is_written_with_every_case(tmp_path, case, chirp, model, figure):
    _, bumps = figure
    rows = [r for key, rs in case.cache.items() if key[0] == MS_1MS and key[1:3] == ("paper", 1.0) for r in rs]
    chirps = list(chirp.cache.values())
    checks = dec.requirements(rows, chirps)
    dec.write_report(tmp_path, rows, chirps, [], checks, model, 0.0)
    png = dec.plot(bumps, tmp_path / "decoupling.png")
    assert png.stat().st_size > 10_000
    data = json.loads((tmp_path / "decoupling.json").read_text())
    assert len(data["rows"]) == len(rows) and all("traj" not in r for r in data["rows"])
    assert {r["kind"] for r in data["rows"]} == {"bump", "step", "sine", "pulse"}
    assert data["model"]["omega"] == 400.0 and len(data["chirps"]) == len(chirps)
    md = (tmp_path / "decoupling.md").read_text()
    table = [line for line in md.splitlines() if line.startswith("| MotionSystem 1 ms |")]
    assert len(table) == len(rows)
    header = next(line for line in md.splitlines() if line.startswith("| system |"))
    assert all(line.replace("\\|", "").count("|") == header.replace("\\|", "").count("|") for line in table)
    assert "## Requirements (issue 18)" in md and "What limits the tracking" in md


def test_the_study_exits_2_without_the_fmus(tmp_path, capsys):
    assert dec.main(["--dist", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    assert "missing artifact" in capsys.readouterr().err


def test_run_experiments_runs_the_study_after_the_robustness_sweep():
    script = (REPO / "scripts" / "run-experiments").read_text()
    robustness = script.index("platform-cosim robustness")
    study = script.index("platform-cosim decoupling --dist dist --out out")
    assert robustness < study
    # a failing requirement (exit 1) lets the cueing runs after it go on, then fails the script
    assert "platform-cosim decoupling --dist dist --out out || decoupling_status=$?" in script
    assert script.rstrip().endswith('exit "$decoupling_status"\nfi')
