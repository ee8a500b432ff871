"""The Python API of issue 13: custom references, one exception type carrying the FMU's own
messages, metrics of any run (overshoot and settling time per step), ``__all__``, and the
example of `docs/python-api.md`.

The metric tests build trajectories by hand with known overshoot and settling time; the FMU
tests run at most a few seconds of simulated time each.
"""

from __future__ import annotations

import importlib
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from _helpers import synthetic

import platform_cosim
from platform_cosim import PlatformError, Run, compute_metrics, metric_windows, simulate, simulate_motion_system
from platform_cosim.errors import FmuCallError, ParameterError, ReferenceInputError
from platform_cosim.masters.closed_loop import Trajectory
from platform_cosim.experiments.metrics import PLATEAU_WINDOW, SETTLING_BAND, find_plateaus, step_responses
from platform_cosim.experiments.references import read_reference_csv
from platform_cosim.errors import ArgumentError
from platform_cosim.masters.motion_system import communication_points
from platform_cosim.masters.rust_cli import parse_json_output
from platform_cosim.masters.timing import MAX_RECORDS, steps_to
from platform_cosim.reports.tables import text_table


from conftest import CHECKOUT_ROOT, REPO_ROOT

H = 1e-3


# ---- __all__ ---------------------------------------------------------------------------------


def test_all_lists_exactly_the_public_names_and_each_exists():
    names = platform_cosim.__all__
    assert len(names) == len(set(names)), names
    for name in names:
        assert getattr(platform_cosim, name) is not None, name
    # what the issue asks to be public
    for name in ("Run", "simulate", "compute_metrics", "PlatformError", "load_fmu", "simulate_motion_system"):
        assert name in names, name
    # nothing public (not underscored, not a submodule) is left out of __all__
    public = {
        n for n, v in vars(platform_cosim).items()
        if not n.startswith("_") and not isinstance(v, type(platform_cosim))
    }  # fmt: skip
    assert public == set(names), public ^ set(names)
    exec_ns: dict = {}
    exec("from platform_cosim import *", exec_ns)
    assert set(names) <= set(exec_ns)


def test_every_error_class_is_a_platform_error():
    errors = importlib.import_module("platform_cosim.errors")
    classes = [v for v in vars(errors).values() if isinstance(v, type) and v.__module__ == errors.__name__]
    assert len(classes) >= 5
    for cls in classes:
        assert issubclass(cls, PlatformError), cls


# ---- references: CSV rules -------------------------------------------------------------------


def _write(tmp_path, text, name="ref.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_csv_reference_interpolates_linearly_and_holds_the_last_row(tmp_path):
    ref = read_reference_csv(_write(tmp_path, "time,roll,pitch,heave\n0,0,0,0\n2,0.1,-0.2,0.04\n3,0.1,-0.2,0.01\n"))
    assert ref(0.0) == (0.0, 0.0, 0.0)
    assert ref(0.5) == pytest.approx((0.025, -0.05, 0.01), abs=1e-15)  # a quarter of the way
    assert ref(2.0) == (0.1, -0.2, 0.04)
    assert ref(2.5) == pytest.approx((0.1, -0.2, 0.025), abs=1e-15)
    assert ref(3.0) == ref(100.0) == (0.1, -0.2, 0.01)  # held after the last row
    assert ref.end_time == 3.0


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("t,roll,pitch,heave\n0,0,0,0\n1,0,0,0\n", "line 1: header is 't,roll,pitch,heave'; expected time,roll,pitch,heave"),
        ("time,roll,pitch,heave\n0,0,0,0\n", "line 2: 1 data rows; a reference needs at least 2"),
        ("time,roll,pitch,heave\n0.5,0,0,0\n1,0,0,0\n", "line 2: the first time is 0.5 s; the reference must start at time 0"),
        ("time,roll,pitch,heave\n0,0,0,0\n1,0,0,0\n1,0,0,0.01\n", "line 4: time 1.0 s is not after the previous row's 1.0 s"),
        ("time,roll,pitch,heave\n0,0,0,0\n1,0,nan,0\n", "line 3: pitch = nan is not finite"),
        ("time,roll,pitch,heave\n0,0,0,0\n1,0,zero,0\n", "line 3: pitch 'zero' is not a number"),
        ("time,roll,pitch,heave\n0,0,0\n1,0,0,0\n", "line 2: 3 values; expected 4"),
        ("", "line 1: empty file"),
    ],
)  # fmt: skip
def test_a_bad_csv_reference_is_a_platform_error_that_says_what_is_wrong(tmp_path, text, fragment):
    path = _write(tmp_path, text)
    with pytest.raises(ReferenceInputError) as e:
        read_reference_csv(path)
    assert isinstance(e.value, PlatformError)
    assert fragment in str(e.value) and str(path) in str(e.value), str(e.value)


def test_a_missing_csv_or_an_unknown_run_name_is_a_platform_error(plant_fmu, controller_fmu, tmp_path):
    with pytest.raises(PlatformError, match="cannot read the reference file"):
        simulate(plant_fmu, controller_fmu, reference=tmp_path / "absent.csv", mode="cascade")
    with pytest.raises(PlatformError, match="unknown run 'pules'"):
        simulate(plant_fmu, controller_fmu, "pules", "cascade")
    with pytest.raises(PlatformError, match="unknown mode 'cascde'"):
        simulate(plant_fmu, controller_fmu, "pulse", "cascde", duration=0.01)


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"reference": lambda t: (0.0, 0.0, 0.0)}, "give stop_time"),
        ({"reference": "pulse", "run": "sine"}, "not both"),
        ({}, "no reference"),
        ({"run": "pulse", "h": 0.0}, "finite and > 0"),
        ({"run": "pulse", "h": math.nan}, "finite and > 0"),
        ({"run": "pulse", "h": -1e-3}, "finite and > 0"),
        ({"run": "pulse", "stop_time": math.inf}, "stop_time must be finite"),
        ({"run": "pulse", "stop_time": 1.0, "duration": 2.0}, "disagree"),
    ],
)  # fmt: skip
def test_bad_arguments_are_platform_errors(plant_fmu, controller_fmu, kwargs, fragment):
    with pytest.raises(PlatformError, match=re.escape(fragment)):
        simulate(plant_fmu, controller_fmu, mode="cascade", **kwargs)


# ---- errors carry the FMU's own messages -----------------------------------------------------


@pytest.mark.parametrize("value", [-1, 0])
def test_a_refused_stroke_raises_platform_error_with_the_fmus_message(plant_fmu, controller_fmu, motion_system_fmu, value):
    """Issue 13: "fmi2ExitInitializationMode failed with status 3" alone was all the user saw.
    Whichever call the FMU refuses the value in (fmi2SetReal against the declared range, or
    fmi2ExitInitializationMode against its own checks), the error carries what it logged."""
    cases = [
        lambda: simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.01, plant_parameters={"stroke": value}),
        lambda: simulate_motion_system(motion_system_fmu, "pulse", "cascade", duration=0.1, parameters={"stroke": value}),
    ]
    for case in cases:
        with pytest.raises(PlatformError) as e:
            case()
        err = e.value
        assert isinstance(err, FmuCallError), type(err)
        assert err.log, f"no FMU log lines in {err}"
        for line in err.log:
            assert line in str(err)
        logged = " ".join(err.log)
        assert f"stroke = {value}" in logged or f"stroke (value reference" in logged, logged
        assert str(value) in logged and "failed with status 3" in str(err)
    if value == 0:  # passes the declared min = 0, refused by the model's own check at initialization
        assert "fmi2ExitInitializationMode" in str(err) and "invalid parameter stroke = 0: must be finite and > 0" in str(err)


def test_unknown_parameters_and_wrong_types_are_parameter_errors(plant_fmu, controller_fmu):
    with pytest.raises(ParameterError, match="has no variable 'strok'.*stroke"):
        simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.01, plant_parameters={"strok": 0.2})
    with pytest.raises(ParameterError, match="stroke is a Real; cannot set it to 'x'"):
        simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.01, plant_parameters={"stroke": "x"})
    with pytest.raises(ParameterError, match="mode is an Integer; cannot set it to 2.5"):
        simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.01, controller_parameters={"mode": 2.5})
    with pytest.raises(PlatformError, match="roll .*cannot be set"):  # an output: the FMU says why
        simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.01, plant_parameters={"roll": 0.1})


def test_a_nan_in_the_reference_names_the_time(plant_fmu, controller_fmu, motion_system_fmu):
    def bad(t):
        return 0.0, 0.0, math.nan if t >= 0.25 else 0.0

    with pytest.raises(ReferenceInputError, match=r"not finite at t = 0\.25 s"):
        simulate(plant_fmu, controller_fmu, reference=bad, mode="cascade", stop_time=0.5)
    with pytest.raises(ReferenceInputError, match=r"not finite at t = 0\.25 s"):
        simulate_motion_system(motion_system_fmu, reference=bad, mode="cascade", stop_time=0.5)
    # a Run built by hand is checked too
    with pytest.raises(PlatformError, match=r"not finite at t = 0\.25 s"):
        simulate(plant_fmu, controller_fmu, Run("mine", bad, 0.5), "cascade")
    with pytest.raises(PlatformError, match=r"at t = 0\.0 s: expected \(roll, pitch, heave\) as 3 numbers"):
        simulate(plant_fmu, controller_fmu, reference=lambda t: (0.0, 0.0), mode="cascade", stop_time=0.1)


# ---- custom references through the FMUs ------------------------------------------------------


def smooth(t: float) -> tuple[float, float, float]:
    """A smooth trajectory in all three axes (rad, rad, m)."""
    return (
        math.radians(3.0) * math.sin(2.1 * t),
        math.radians(-2.0) * (1.0 - math.cos(1.3 * t)),
        0.02 * math.sin(0.9 * t) ** 2,
    )


def _csv_of(function, tmp_path, n: int, h: float = H):
    rows = ["time,roll,pitch,heave"] + [",".join(map(repr, (k * h, *function(k * h)))) for k in range(n + 1)]
    return _write(tmp_path, "\n".join(rows) + "\n", "smooth.csv")


def test_a_callable_and_a_csv_of_the_same_trajectory_give_the_same_run(plant_fmu, controller_fmu, motion_system_fmu, tmp_path):
    stop = 1.5
    path = _csv_of(smooth, tmp_path, int(round(stop / H)))
    a = simulate(plant_fmu, controller_fmu, reference=smooth, mode="cascade_ff", stop_time=stop)
    b = simulate(plant_fmu, controller_fmu, reference=str(path), mode="cascade_ff")  # stop time: the CSV's last time
    assert len(a) == len(b) == 1500
    assert np.max(np.abs(a.data - b.data)) <= 1e-12
    # it is a real run: the platform moved, following the reference
    assert np.max(np.abs(a["heave_true"] - a["heave_true"][0])) > 5e-3
    assert a.meta["run"] == "smooth" and b.meta["run"] == "reference:smooth.csv"
    assert a.meta["paper_run"] is False and b.meta["paper_run"] is False
    # MotionSystem takes the same kinds (its 10 ms points fall between or on the CSV's rows)
    ma = simulate_motion_system(motion_system_fmu, reference=smooth, mode="cascade_ff", stop_time=stop)
    mb = simulate_motion_system(motion_system_fmu, reference=path, mode="cascade_ff")
    assert len(ma) == len(mb) == 150
    assert np.max(np.abs(ma.data - mb.data)) <= 1e-12


def test_the_positional_run_argument_still_works(plant_fmu, controller_fmu):
    a = simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=0.3, tag="_pos")
    b = simulate(plant_fmu, controller_fmu, reference="pulse", mode="cascade", stop_time=0.3, tag="_kw")
    assert len(a) == 300 and (a.data == b.data).all()


# ---- metrics of any run: synthetic trajectories with known answers --------------------------




def _step_and_back(n=8000, up=2000, down=5000, size=0.03):
    """heave_ref: 0, then ``size`` from row ``up``, then 0 from row ``down``; the true heave:
    from each edge, a straight 100 ms ramp to 1.2 × the step (20 % overshoot), 1.2 held to
    200 ms, then exactly 1.01 × (inside the ±2 % band) from 300 ms on — so the overshoot is 20 %
    and the settling time 300 ms, by construction."""
    k = np.arange(n)
    ref = np.where((k >= up) & (k < down), size, 0.0)
    y = np.zeros(n)
    for edge, start, target in ((up, 0.0, size), (down, size, 0.0)):
        step = target - start
        seg = np.arange(edge, (down if edge == up else n))
        m = seg - edge
        shape = np.where(m < 100, 1.2 * m / 100.0, np.where(m < 300, 1.2, 1.01))
        y[seg] = start + step * shape
    return synthetic(n, heave_ref=ref, heave_true=y)


def test_overshoot_and_settling_time_of_a_hand_made_step_response():
    traj = _step_and_back()
    steps = compute_metrics(traj, "custom")["steps"]
    assert steps["roll"] == [] and steps["pitch"] == []
    up, down = steps["heave"]
    assert (up["time"], up["end"], down["time"], down["end"]) == (2.0, 5.0, 5.0, 8.0)
    assert up["size"] == 0.03 and down["size"] == -0.03
    for s in (up, down):
        assert s["overshoot_pct"] == pytest.approx(20.0, rel=1e-9)  # below the new value for the falling edge
        assert s["settling_time"] == pytest.approx(0.300, abs=1e-12)


def test_settling_time_matches_an_independent_loop_on_a_damped_oscillation():
    """Second-order response, ζ = 0.3, ω = 12 rad/s: overshoot exp(−πζ/√(1−ζ²)) (37.2 %), and
    the settling time from a plain-Python scan for the last sample outside ±2 %."""
    n, edge, size, zeta, w = 6000, 1000, 0.02, 0.3, 12.0
    t = np.arange(n) * H
    wd = w * math.sqrt(1 - zeta**2)
    y = np.zeros(n)
    for k in range(edge, n):
        s = (k - edge) * H
        y[k] = size * (1 - math.exp(-zeta * w * s) * (math.cos(wd * s) + zeta / math.sqrt(1 - zeta**2) * math.sin(wd * s)))
    ref = np.where(np.arange(n) >= edge, size, 0.0)
    (step,) = step_responses(synthetic(n, heave_ref=ref, heave_true=y), "heave")
    expected_overshoot = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert step["overshoot_pct"] == pytest.approx(expected_overshoot, rel=1e-4)
    last_outside = max(k for k in range(edge, n) if abs(y[k] - size) > SETTLING_BAND * size)
    assert step["settling_time"] == pytest.approx(t[last_outside + 1] - t[edge], abs=1e-12)
    assert 0.9 < step["settling_time"] < 1.2  # ≈ 4/(ζω) = 1.1 s: the scan found the envelope


def test_a_step_that_never_settles_is_none_and_the_table_says_not_settled():
    n = 26000
    k = np.arange(n)
    href = np.where((k >= 2000) & (k < 26000) & ((k - 2000) % 8000 < 4000), 0.03, 0.0)  # the pulse run
    low = href - 0.0015  # 1.5 mm (5 % of the step) below the reference: never within ±2 %
    traj = synthetic(n, heave_ref=href, heave_true=low)
    m = compute_metrics(traj, "pulse")
    assert [s["time"] for s in m["steps"]["heave"]] == [2.0, 6.0, 10.0, 14.0, 18.0, 22.0]
    assert all(s["settling_time"] is None for s in m["steps"]["heave"])
    # short of the new value after a rise (no overshoot), beyond it after a fall (5 %)
    assert [round(s["overshoot_pct"], 9) for s in m["steps"]["heave"]] == [0.0, 5.0] * 3
    table = text_table({("pulse", "joint"): m}, ["joint"])
    row = next(line for line in table.splitlines() if "settling time" in line and "pulse 2 rise at 10 s" in line)
    assert row.rstrip().endswith("not settled"), row
    row = next(line for line in table.splitlines() if "heave overshoot, pulse 3 rise at 18 s" in line)
    assert row.split()[-1] == "0", row


def test_plateaus_are_found_in_the_reference_and_measured_over_their_last_window():
    """Reference: 0 for 1.5 s, a 0.4 s ramp (no plateau), 0.02 m for 2.1 s, 0.01 m for 0.6 s
    (too short to be a plateau). Error 1 mm on the first plateau's last 0.5 s, 3 mm on the
    second's, 50 mm elsewhere (must be excluded)."""
    n = 4600
    k = np.arange(n)
    ref = np.select([k < 1500, k < 1900, k < 4000], [0.0, 0.02 * (k - 1499) / 401.0, 0.02], 0.01)
    err = np.full(n, 0.05)
    err[1000:1500] = 0.001
    err[3500:4000] = -0.003
    traj = synthetic(n, heave_ref=ref, heave_true=ref - err, **{"q_ref[2]": 0.3, "q[2]": 0.3 - 1e-4})
    t = traj.time
    found = find_plateaus(t, np.column_stack([np.zeros(n), np.zeros(n), ref]))
    assert found == [(0.0, t[1500]), (t[1900], t[4000])]  # rows 0–1499 and 1900–3999
    w = metric_windows(traj)
    assert w.plateaus == [(t[1500] - PLATEAU_WINDOW, t[1500]), (t[4000] - PLATEAU_WINDOW, t[4000])]
    assert w.rms_from == 0.0
    m = compute_metrics(traj)
    assert m["plateau_error"]["heave"] == pytest.approx(0.003, rel=1e-9)
    assert m["joint_plateau_error"][1] == pytest.approx(1e-4, rel=1e-9)
    rms = math.sqrt(sum(float(e) ** 2 for e in err) / n)
    assert m["rms_error"]["heave"] == pytest.approx(rms, rel=1e-12) and m["max_error"]["heave"] == 0.05
    # the 0.4 s ramp moves 0.05 mm per row: not a step; the 0.01 m drop at 4.0 s is one
    assert [(s["time"], s["size"]) for s in m["steps"]["heave"]] == [(4.0, pytest.approx(-0.01))]
    later = compute_metrics(traj, settle=3.0)
    assert later["rms_error"]["heave"] == pytest.approx(math.sqrt(np.mean(err[3000:] ** 2)), rel=1e-12)


def test_the_paper_runs_keep_their_metrics_and_gain_steps(fmu_run):
    """The existing keys of the pulse metrics are the paper's (fixed plateau ends, not the
    found ones: the found ones would add the 0–2 s start-up plateau)."""
    traj = fmu_run("pulse", "cascade")
    m = compute_metrics(traj, "pulse")
    assert set(m) >= {"run", "plateau_error", "joint_plateau_error", "rms_error", "max_error", "heave_overshoot_pct", "steps"}
    assert traj.meta["run"] == "pulse" and traj.meta["paper_run"] is True
    assert compute_metrics(traj) == m  # run=None: traj.meta says it is the paper's pulse
    custom = compute_metrics(traj, "my_pulse")
    assert custom["plateau_error"]["heave"] >= m["plateau_error"]["heave"]
    assert [s["time"] for s in m["steps"]["heave"]] == [2.0, 6.0, 10.0, 14.0, 18.0, 22.0]
    for s in m["steps"]["heave"]:  # the cascade settles within 4 s
        assert s["settling_time"] is not None and 0.0 < s["settling_time"] < 4.0, s


# ---- a reference file is never a paper run, whatever it is called (review item 1) -------------


@pytest.mark.parametrize("stem", ["sine", "pulse"])
def test_a_csv_named_like_a_paper_run_is_scored_as_a_custom_run(plant_fmu, controller_fmu, tmp_path, stem):
    path = _write(tmp_path, "time,roll,pitch,heave\n0,0,0,0\n0.2,0,0,0\n0.21,0,0,0.01\n1.5,0,0,0.01\n", f"{stem}.csv")
    traj = simulate(plant_fmu, controller_fmu, reference=str(path), mode="cascade")
    assert traj.meta["run"] == f"reference:{stem}.csv" and traj.meta["paper_run"] is False
    m = compute_metrics(traj)
    assert m["run"] == f"reference:{stem}.csv" and m["paper_run"] is False
    assert "heave_overshoot_pct" not in m and m["settle"] == 0.0  # the custom layout
    # RMS over every row (a paper sine would start at 10 s and have no row here)
    e = traj["heave_ref"] - traj["heave_true"]
    assert m["rms_error"]["heave"] == pytest.approx(math.sqrt(np.mean(e * e)), rel=1e-12)
    # the plateaus found in this reference (0–0.2 s is too short; 0.21–1.5 s is one)
    assert m["plateau_error"]["heave"] == pytest.approx(np.mean(np.abs(e[1000:1500])), rel=1e-12)
    # and the 10 mm step at 0.2 s (ramped over 10 ms) is found
    assert [(s["time"], s["size"]) for s in m["steps"]["heave"]] == [(0.2, 0.01)]
    # the explicit paper name still gives the paper's definitions
    assert compute_metrics(traj, stem)["paper_run"] is True


def test_a_callable_or_run_named_like_a_paper_run_is_renamed(plant_fmu, controller_fmu):
    def sine(t):
        return 0.0, 0.0, 0.01 * math.sin(t)

    traj = simulate(plant_fmu, controller_fmu, reference=sine, mode="cascade", stop_time=0.05)
    assert traj.meta["run"] == "custom:sine" and traj.meta["paper_run"] is False
    hand_built = Run("pulse", platform_cosim.RUNS["pulse"].reference, 26.0)  # the same function, not the paper run
    traj = simulate(plant_fmu, controller_fmu, reference=hand_built, mode="cascade", stop_time=0.05)
    assert traj.meta["run"] == "custom:pulse" and traj.meta["paper_run"] is False
    assert compute_metrics(traj)["paper_run"] is False


# ---- mode=None is the FMU's default, by name (review item 7) -----------------------------------


def test_the_default_mode_is_recorded_by_its_name(plant_fmu, controller_fmu, motion_system_fmu):
    traj = simulate(plant_fmu, controller_fmu, "pulse", stop_time=0.01)
    assert traj.meta["mode"] == "cascade"
    ms = simulate_motion_system(motion_system_fmu, "pulse", stop_time=0.02)
    assert ms.meta["mode"] == "cascade"
    assert simulate(plant_fmu, controller_fmu, "pulse", controller_parameters={"mode": 3}, stop_time=0.01).meta["mode"] == "cascade_ff"
    with pytest.raises(FmuCallError) as e:
        simulate(plant_fmu, controller_fmu, "pulse", plant_parameters={"stroke": 0.0}, stop_time=0.01)
    assert "_pulse_cascade" in e.value.instance and "None" not in str(e.value), str(e.value)


# ---- the row count and its limit: the Rust CLI's rules (review items 3 and 5) ------------------


def test_the_row_count_is_the_rust_rule_and_the_paper_runs_keep_theirs(plant_fmu, controller_fmu, motion_system_fmu):
    # the paper runs: exactly the rows they always had
    for stop, h, n in ((26.0, 1e-3, 26000), (40.0, 1e-3, 40000), (26.0, 10e-3, 2600), (40.0, 10e-3, 4000)):
        assert steps_to(stop, h) == n
        assert len(communication_points(stop, h=h)) == n + 1
    assert platform_cosim.RUNS["pulse"].steps() == 26000 and platform_cosim.RUNS["sine"].steps(10e-3) == 4000
    # not whole: rounded up (round() would give 1000, and 0 for the last two)
    assert steps_to(1.0005, 1e-3) == 1001 and steps_to(0.0004, 1e-3) == 1 and steps_to(1e-9, 1.0) == 1
    assert steps_to(0.0105, 1e-3) == 11  # round(10.5) is 10 in Python
    assert len(simulate(plant_fmu, controller_fmu, "pulse", "cascade", stop_time=0.0105)) == 11
    assert len(simulate_motion_system(motion_system_fmu, "pulse", "cascade", h=0.01, stop_time=0.0105)) == 2


@pytest.mark.parametrize("stop, h", [(1e12, 1e-3), (2000.001, 1e-3), (1.0, 1e-300)])
def test_a_run_longer_than_the_record_limit_is_refused_before_it_starts(plant_fmu, controller_fmu, motion_system_fmu, stop, h):
    assert steps_to(stop, h) > MAX_RECORDS
    with pytest.raises(ArgumentError, match=f"at most {MAX_RECORDS}"):
        simulate(plant_fmu, controller_fmu, "pulse", "cascade", h=h, stop_time=stop)
    with pytest.raises(ArgumentError, match=f"at most {MAX_RECORDS}"):
        simulate_motion_system(motion_system_fmu, "pulse", "cascade", h=h, stop_time=stop)
    with pytest.raises(ArgumentError, match=f"at most {MAX_RECORDS}"):
        communication_points(stop, h=h)


def test_the_record_limit_itself_is_allowed():
    assert steps_to(2000.0, 1e-3) == MAX_RECORDS
    assert len(communication_points(2000.0, h=1.0)) == 2001  # far below: fine


# ---- the reference CSV: the same outcome as the Rust CLI on every shared case (review item 2) --

REFERENCE_CASES = REPO_ROOT / "tests" / "data" / "reference_csv"


def _reference_cases() -> dict:
    import json

    return json.loads((REFERENCE_CASES / "cases.json").read_text())


def _case_files() -> list[str]:
    return sorted(p.name for p in REFERENCE_CASES.glob("*.csv"))


def test_every_reference_case_file_is_listed_once():
    cases = _reference_cases()
    listed = list(cases["ok"]) + list(cases["bad"])
    assert len(listed) == len(set(listed))
    assert sorted(listed) == _case_files()
    assert len(cases["ok"]) >= 5 and len(cases["bad"]) >= 20


def _python_outcome(path):
    """("ok", rows, last row) or ("bad", line, message) of the Python reader."""
    try:
        table = read_reference_csv(path)
    except ReferenceInputError as e:
        match = re.search(r": line (\d+): ", str(e))
        return ("bad", int(match.group(1)) if match else None, str(e))
    return ("ok", len(table.times), [table.times[-1], *table.values[-1]])


def _cli_outcome(cli, path):
    """("ok", None, None) or ("bad", line, message) of ``platform simulate --reference``."""
    proc = subprocess.run(
        [str(cli), "simulate", "--reference", str(path), "--stop-time", "0.001"], capture_output=True, text=True, timeout=60
    )
    if proc.returncode == 0:
        return ("ok", None, None)
    first = proc.stderr.splitlines()[0] if proc.stderr else ""
    match = re.match(r"error: --reference .*?:(\d+): ", first)
    return ("bad" if proc.returncode == 2 else f"exit {proc.returncode}", int(match.group(1)) if match else None, first)


@pytest.mark.parametrize("name", _case_files())
def test_the_python_reader_gives_the_rust_clis_outcome_on_every_case(cli_path, name):
    cases = _reference_cases()
    path = REFERENCE_CASES / name
    kind, where, what = _python_outcome(path)
    if name in cases["ok"]:
        expected = cases["ok"][name]
        assert kind == "ok", f"Python refused {name}: {what}"
        assert (where, what) == (expected["rows"], expected["last"])
    else:
        expected = cases["bad"][name]
        assert kind == "bad", f"Python accepted {name}"
        assert where == expected["line"], what
        assert expected["contains"] in what.lower(), what
    cli_kind, cli_line, cli_message = _cli_outcome(cli_path, path)
    assert cli_kind == kind, (cli_kind, cli_message)
    if kind == "bad":
        assert cli_line == where, f"the CLI names line {cli_line}, Python line {where}: {cli_message} / {what}"
        assert expected["contains"] in cli_message.lower(), cli_message


STEP_AND_RAMPS = (
    "time,roll,pitch,heave\n0,0,0,0\n1.0,0,0,0\n1.03,0.02,-0.01,0.02\n2.5,0.02,-0.01,0.02\n3.0,0,0,0.01\n"
)


@pytest.mark.parametrize("stop_time", [None, 2.0005])
def test_a_csv_reference_through_python_and_the_rust_cli_gives_the_same_run(plant_fmu, controller_fmu, cli_path, tmp_path, stop_time):
    """The same models through the FMUs and in process: the same rows (the Rust row count,
    also for a stop time that is not a whole number of steps) and values to 1e-9, and the
    Python metrics of the FMU run equal to the CLI's JSON."""
    path = _write(tmp_path, STEP_AND_RAMPS, "steps.csv")
    out = tmp_path / "cli.csv"
    cmd = [str(cli_path), "simulate", "--reference", str(path), "--mode", "cascade_ff", "--csv", str(out), "--json"]
    if stop_time is not None:
        cmd += ["--stop-time", repr(stop_time)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    cli_metrics = parse_json_output(proc.stdout)
    cli = Trajectory.read_csv(out)
    traj = simulate(plant_fmu, controller_fmu, reference=path, mode="cascade_ff", stop_time=stop_time)
    assert len(traj) == len(cli) == (3000 if stop_time is None else 2001)
    diff = traj.max_abs_diff(cli)
    assert max(diff.values()) <= 1e-9, diff
    assert np.max(np.abs(traj["heave_true"])) > 5e-3  # the platform moved
    ours = compute_metrics(traj)
    compared = 0
    for key in ("rms_error", "max_error", "plateau_error"):
        if cli_metrics.get(key) is None:
            continue
        for axis, value in cli_metrics[key].items():
            assert ours[key][axis] == pytest.approx(value, abs=1e-9), (key, axis)
            compared += 1
    if cli_metrics.get("joint_plateau_error") is not None:
        assert ours["joint_plateau_error"] == pytest.approx(cli_metrics["joint_plateau_error"], abs=1e-9)
    assert compared >= 6, cli_metrics  # RMS and max of the three axes at least


# ---- the Python API guide's example ------------------------------------------------------------

GUIDE = "docs/python-api.md"
GUIDE_HEADING = "## Custom trajectory"


def guide_example(guide_text: str) -> str | None:
    """The first ```python block after the heading ``## Custom trajectory``."""
    start = guide_text.find(GUIDE_HEADING)
    if start < 0:
        return None
    match = re.search(r"```python\n(.*?)```", guide_text[start:], re.S)
    return match.group(1) if match else None


def run_guide_example(code: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")  # the installed package (conftest checks it is this checkout's)
    return subprocess.run([sys.executable, "-c", code], cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=300)


def test_the_guide_example_of_a_custom_trajectory_runs(plant_path, controller_path):
    guide = CHECKOUT_ROOT / GUIDE
    code = guide_example(guide.read_text())
    assert code is not None, f"{guide} has no '{GUIDE_HEADING}' section with a ```python block"
    proc = run_guide_example(code)
    assert proc.returncode == 0, f"the {GUIDE} example failed:\n{proc.stdout}\n{proc.stderr}"
    out = proc.stdout
    assert "overshoot" in out and "settling time" in out and "plateau error" in out, out
    assert "refused:" in out and "stroke" in out, out
