"""MotionSystem.fmu (SPEC §8) against the two-FMU Gauss-Seidel loop at h = 1 ms.

MotionSystem is stepped at H with the reference held over each communication step; the
two-FMU loop is fed the SAME held reference (``held_reference``: the reference at the start
of each MotionSystem step), at 1 ms, and recorded in MotionSystem's view (its controller
outputs as they stand before the controller's step, i.e. those of the previous 1 ms sample,
which is what MotionSystem shows at a communication point). Then at every MotionSystem point
that is a multiple of 1 ms, every output (the 9 plant outputs, u, q_ref and the task command
roll_c, pitch_c, heave_c) and the reference must be equal: bit for bit when every step is a
whole number of milliseconds, within 1e-12 otherwise (the plant integrates a millisecond in
two pieces: rounding).

The windows: the pulse run from 0 to 3 s (its first rising edge at 2 s, then 1 s of transient
and 16 task-loop samples of 60 ms after the edge; 50 in all), the sine run from 0 to 3 s
(moving from t = 0). Every compared point is checked, and :func:`_assert_window_is_live`
checks that u changes between consecutive milliseconds almost everywhere after the edge, so
that a dropped, repeated or reordered controller sample inside MotionSystem would change
every later point and be caught.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from platform_cosim.masters.closed_loop import simulate
from platform_cosim.masters.motion_system import (
    compare_with_two_fmu,
    simulate_motion_system,
    simulate_two_fmu_held,
)

MODES = ("joint", "cascade", "cascade_ff")
RUNS = ("pulse", "sine")
DURATION = 3.0  # s
# s: from when the loop moves at every sample. The sine from its first task sample on: the
# cascade starts bumpless (SPEC §5), holding q_ref = q and u = 0 over its first 60 ms.
LIVE_FROM = {"pulse": 2.0, "sine": 0.06}
SEED = 20261218
TOLERANCE = 1e-12  # the non-multiple slicings (measured: < 2e-13, in u)
# cascade_ff's valve commands at the non-multiple slicings: its reference models turn a
# set-point that differs by rounding, δ m, into a jerk of about ω³·δ and a command of
# ω³·δ/b0 ≈ 2.6e5·δ V (ω = 400 rad/s, b0 = 246), so rounding of 1e-16 m reads as 1e-11 V
# (measured: ≤ 5e-11 V); the strokes and the pose stay within TOLERANCE.
FEEDFORWARD_U_TOLERANCE = 1e-9


def _ms_points(spec: str) -> np.ndarray:
    """The communication points of a named slicing, covering [0, DURATION]."""
    rng = np.random.default_rng(SEED + sum(map(ord, spec)))
    end_ms = int(round(DURATION * 1e3))
    if spec in ("1ms", "10ms", "60ms"):
        step = int(spec[:-2])
        return np.array([m * 1e-3 for m in range(0, end_ms + 1, step)])
    if spec == "2.5ms":
        return np.array([j * 2.5e-3 for j in range(int(round(DURATION / 2.5e-3)) + 1)])
    if spec == "random_multiples":
        # whole milliseconds, 1 to 60 ms a step
        ms = [0]
        while ms[-1] < end_ms:
            ms.append(ms[-1] + int(rng.integers(1, 61)))
        return np.array([m * 1e-3 for m in ms])
    if spec == "random_any":
        # mostly points between milliseconds (0.05–15 ms steps), every few steps a jump to a
        # whole millisecond, so that there are points to compare
        pts = [0.0]
        while pts[-1] < DURATION:
            t_ms = pts[-1] * 1e3
            if rng.random() < 0.3:
                pts.append((np.floor(t_ms) + int(rng.integers(1, 20))) * 1e-3)
            else:
                x = t_ms + rng.uniform(0.05, 15.0)
                if abs(x - round(x)) < 1e-3:  # keep the between-points clearly between
                    x += 0.5
                pts.append(x * 1e-3)
        return np.array(pts)
    raise ValueError(spec)


def _assert_window_is_live(two, run: str) -> None:
    """u must change between consecutive 1 ms rows at ≥ 99 % of the rows after the run's
    start of motion: otherwise a dropped or repeated sample could go unseen."""
    t = two.time
    u = np.column_stack([two[f"u[{i}]"] for i in (1, 2, 3)])
    moving = np.any(np.diff(u, axis=0) != 0.0, axis=1)[t[1:] >= LIVE_FROM[run]]
    assert moving.mean() >= 0.99, f"{run}: u is constant at {(~moving).sum()} of {moving.size} samples"


def _compare(motion_system_fmu, plant_fmu, controller_fmu, run, mode, spec):
    pts = _ms_points(spec)
    ms = simulate_motion_system(motion_system_fmu, run, mode, points=pts, tag=f"_{spec}")
    two = simulate_two_fmu_held(plant_fmu, controller_fmu, run, mode, pts, tag=f"_held_{spec}")
    assert ms.meta["warnings"] == 0 and not ms.meta["log"], ms.meta["log"]
    _assert_window_is_live(two, run)
    result = compare_with_two_fmu(ms, two)
    # every point that is a multiple of 1 ms, and not fewer than the slicing has
    n_whole = int(np.sum(np.abs(np.rint(pts[:-1] * 1e3) - pts[:-1] * 1e3) < 1e-6))
    assert len(result["times"]) == n_whole and n_whole >= 20, (len(result["times"]), n_whole)
    # the end point too (after the last step)
    k_end = int(round(pts[-1] * 1e3))
    if abs(k_end * 1e-3 - pts[-1]) < 1e-9:
        end_two = two.meta["end"]
        assert end_two.keys() == ms.meta["end"].keys()
        end_pair = (np.array(list(ms.meta["end"].values())), np.array(list(end_two.values())))
    else:
        end_pair = None
    return result, end_pair, ms, two


def _first_difference(result, tol=None) -> str:
    a, b = result["ms"], result["two"]
    bad = (a != b) if tol is None else ~(np.abs(a - b) <= tol)
    r, c = np.argwhere(bad)[0]
    return (
        f"{bad.sum()} values differ; first at t = {result['times'][r]!r} in {result['columns'][c]}: "
        f"MotionSystem {a[r, c]!r}, two FMUs {b[r, c]!r}; max |diff| {np.nanmax(np.abs(a - b)):.3g}"
    )


@pytest.mark.parametrize("spec", ["1ms", "10ms", "60ms", "random_multiples"])
@pytest.mark.parametrize("run", RUNS)
@pytest.mark.parametrize("mode", MODES)
def test_bit_identical_at_whole_millisecond_steps(motion_system_fmu, plant_fmu, controller_fmu, mode, run, spec):
    result, end_pair, _, _ = _compare(motion_system_fmu, plant_fmu, controller_fmu, run, mode, spec)
    a, b = result["ms"], result["two"]
    assert (a.view(np.uint64) == b.view(np.uint64)).all(), _first_difference(result)
    if end_pair is not None:
        assert (end_pair[0] == end_pair[1]).all(), "outputs after the last step differ"


@pytest.mark.parametrize("spec", ["2.5ms", "random_any"])
@pytest.mark.parametrize("run", RUNS)
@pytest.mark.parametrize("mode", MODES)
def test_within_rounding_at_other_steps(motion_system_fmu, plant_fmu, controller_fmu, mode, run, spec):
    result, _, _, _ = _compare(motion_system_fmu, plant_fmu, controller_fmu, run, mode, spec)
    a, b = result["ms"], result["two"]
    diff = np.abs(a - b)
    print(f"\n{run}/{mode} {spec}: {len(a)} points, max |diff| {diff.max():.3g}")
    tolerance = np.array([
        FEEDFORWARD_U_TOLERANCE if mode == "cascade_ff" and name.startswith("u[") else TOLERANCE
        for name in result["columns"]
    ])
    assert (diff <= tolerance).all(), _first_difference(result, tolerance)


def test_the_comparison_has_teeth(motion_system_fmu, plant_fmu, controller_fmu):
    """The same comparison fails on a one-sample shift, on the reference not held, and on a
    dropped sample: so the tests above would catch these."""
    run, mode = "sine", "joint"
    pts = _ms_points("10ms")
    ms = simulate_motion_system(motion_system_fmu, run, mode, points=pts, tag="_teeth")
    two = simulate_two_fmu_held(plant_fmu, controller_fmu, run, mode, pts, tag="_teeth")
    assert (compare_with_two_fmu(ms, two)["ms"] == compare_with_two_fmu(ms, two)["two"]).all()
    # (1) the controller columns of the master's layout: one sample later
    shifted = two.meta["master_view"]
    shifted.meta.update(extra=two.meta["extra"])
    r = compare_with_two_fmu(ms, shifted)
    assert (r["ms"] != r["two"]).any(axis=0)[[r["columns"].index(c) for c in ("u[1]", "q_ref[1]")]].all()
    # (2) the two-FMU loop at 1 ms with the reference sampled every millisecond
    unheld = simulate(plant_fmu, controller_fmu, run, mode, h=1e-3, duration=DURATION)
    k = np.rint(pts[1:-1] * 1e3).astype(int)
    assert (unheld.data[k, 4:13] != ms.data[1:, 4:13]).any()
    # (3) a dropped sample: the 1 ms rows with the one at t = 2.5 s left out (the later ones
    # one millisecond early) differ at every later compared point
    dropped = two.slice(0)
    dropped.data = np.delete(two.data, 2500, axis=0)
    dropped.meta["extra"] = {c: np.delete(v, 2500) for c, v in two.meta["extra"].items()}
    dropped.data[2500:, 0] = two.data[2500:-1, 0]
    r = compare_with_two_fmu(ms, dropped)
    later = r["times"] > 2.5
    assert later.sum() >= 40 and (r["ms"][later] != r["two"][later]).any(axis=1).all()


# ---- the controller's long-step warning (SPEC §8) ------------------------------------------


def _warnings(records):
    return [r for r in records if r.status == 1]


def test_controller_warns_once_at_two_milliseconds(plant_fmu, controller_fmu):
    from platform_cosim.masters.fmu import open_pair
    from platform_cosim.masters.closed_loop import ClosedLoop, controller_parameters_for
    from platform_cosim.experiments.references import pulse_reference

    for h, expected in ((2e-3, 1), (1e-3, 0)):
        p, c = open_pair(plant_fmu, controller_fmu, None, controller_parameters_for("cascade"), tag=f"_warn{h}")
        with p, c:
            ClosedLoop(p, c, pulse_reference, h=h).run(int(round(0.5 / h)))
            warned = _warnings(c.log.records)
            assert len(warned) == expected and c.log.dropped == 0, [str(r) for r in c.log.records]
            assert c.warnings == expected, "fmi2DoStep returned fmi2Warning a different number of times"
            assert not _warnings(p.log.records), [str(r) for r in p.log.records]
            if expected:
                text = warned[0].message
                # It names the measured step (checked in test_step_sizes.py) and the way out.
                assert re.search(r"up to 0\.\d+ s", text) and "MotionSystem" in text, text
                print(f"\nh = {h * 1e3:g} ms: {warned[0]}")


def test_motion_system_does_not_warn_at_ten_milliseconds(motion_system_fmu):
    inst = motion_system_fmu.instantiate("motion_system_warn", logging_on=True)
    with inst:
        inst.initialize({"mode": 2})
        for j in range(100):
            inst.set_real(["heave_ref"], [0.03 if j >= 20 else 0.0])
            inst.do_step(j * 1e-2, 1e-2)
        messages = [str(r) for r in inst.log.records]
        assert inst.warnings == 0, messages
        assert not _warnings(inst.log.records), messages
        assert not any("T_inner" in m or "MotionSystem" in m for m in messages), messages
