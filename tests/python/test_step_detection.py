"""Step detection of the metrics does not depend on the sampling (review of issue 13, item 6).

A step is a change of an axis's reference by more than the threshold within 50 ms (or one
row) onto a plateau of that axis (metrics.find_steps). Checked here on synthetic
trajectories: a step ramped over 30 ms (two CSV rows 30 ms apart) is found at 1 ms and at
10 ms; the sine, sampled at 1 ms, every 60 ms, or held over 60 ms, has no step; and the
paper's pulse gives the same six edges, overshoots and settling times as the per-row
detection it replaced (kept below as ``per_row_step_responses``, the code as it was).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from platform_cosim.masters.closed_loop import COLUMNS, Trajectory
from platform_cosim.experiments.metrics import (
    AXES,
    SETTLING_BAND,
    STEP_MAX_DURATION,
    STEP_THRESHOLDS,
    _end_time,
    compute_metrics,
    find_steps,
    step_responses,
)
from platform_cosim.experiments.references import TableReference, pulse_reference, sine_reference


def trajectory(times, reference, response=None) -> Trajectory:
    """Rows at ``times``: the reference (a function of t) and a true pose; ``response(t,
    ref)`` gives the true pose (N × 3), default: the reference itself."""
    t = np.asarray(times, dtype=np.float64)
    ref = np.array([reference(x) for x in t])
    data = np.zeros((len(t), len(COLUMNS)))
    data[:, 0] = t
    data[:, 1:4] = ref
    data[:, 7:10] = ref if response is None else response(t, ref)
    return Trajectory(data, COLUMNS)


def grid(stop, h):
    return np.arange(int(round(stop / h))) * h


def second_order(t, ref, zeta=0.4, w=9.0):
    """Each axis's true pose: a damped second-order response to every jump of the reference
    (superposed), so it overshoots and settles like the platform."""
    out = np.zeros_like(ref)
    wd = w * math.sqrt(1 - zeta**2)
    for axis in range(ref.shape[1]):
        r = ref[:, axis]
        for k in np.nonzero(np.diff(r))[0] + 1:
            s = t[k:] - t[k]
            out[k:, axis] += (r[k] - r[k - 1]) * (
                1 - np.exp(-zeta * w * s) * (np.cos(wd * s) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * s))
            )
        out[:, axis] += r[0]
    return out


# ---- the per-row detection as it was before (for the unchanged-pulse comparison) ------------


def _per_row_steps(ref, threshold):
    d = np.diff(ref)
    jumps = np.nonzero(np.abs(d) > threshold)[0] + 1
    steps = []
    for row in jumps.tolist():
        if steps and row == steps[-1][1] + 1 and np.sign(d[row - 1]) == np.sign(d[row - 2]):
            steps[-1] = (steps[-1][0], row)
        else:
            steps.append((row, row))
    return steps


def per_row_step_responses(traj, axis, band=SETTLING_BAND):
    t = np.asarray(traj["time"])
    ref = np.asarray(traj[f"{axis}_ref"])
    y = np.asarray(traj[f"{axis}_true"])
    rows = _per_row_steps(ref, STEP_THRESHOLDS[axis])
    out = []
    for j, (first, last) in enumerate(rows):
        stop = rows[j + 1][0] if j + 1 < len(rows) else len(t)
        size = float(ref[last] - ref[first - 1])
        sign = math.copysign(1.0, size)
        e = (y[first:stop] - ref[first:stop]) * sign
        overshoot = 100.0 * max(0.0, float(np.max(e))) / abs(size)
        outside = np.nonzero(~(np.abs(e) <= band * abs(size)))[0]
        if len(outside) == 0:
            settling = 0.0
        elif outside[-1] == len(e) - 1:
            settling = None
        else:
            settling = float(t[first + outside[-1] + 1] - t[first])
        end = float(t[stop]) if stop < len(t) else _end_time(t)
        out.append({"time": float(t[first]), "end": end, "size": size, "overshoot_pct": overshoot, "settling_time": settling})
    return out


# ---- a step written as two CSV rows 30 ms apart ---------------------------------------------

RAMPED = TableReference(
    [0.0, 1.0, 1.03, 4.0],
    [(0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (math.radians(2.0), 0.0, 0.02), (math.radians(2.0), 0.0, 0.02)],
)


@pytest.mark.parametrize("h", [1e-3, 10e-3])
def test_a_step_ramped_over_30_ms_is_found_at_1_and_at_10_ms(h):
    traj = trajectory(grid(4.0, h), RAMPED, second_order)
    for axis, size in (("heave", 0.02), ("roll", math.radians(2.0))):
        (step,) = step_responses(traj, axis)
        assert step["time"] == 1.0, step  # the change starts at the last row at rest
        assert step["change_end"] == pytest.approx(1.03, abs=1e-12)
        assert step["size"] == size and step["end"] == pytest.approx(4.0, abs=1e-12)
        assert step["overshoot_pct"] > 5.0 and step["settling_time"] is not None
    assert step_responses(traj, "pitch") == []
    # the per-row detection, for contrast, missed it at 1 ms (each row moves 0.67 mm < 1 mm)
    if h == 1e-3:
        assert per_row_step_responses(traj, "heave") == []


def test_the_ramped_steps_response_is_measured_alike_at_1_and_10_ms():
    """Overshoot and settling time from the end of the change: the same to within what the
    coarser sampling can resolve (one 10 ms row)."""
    fine, coarse = (step_responses(trajectory(grid(4.0, h), RAMPED, second_order), "heave")[0] for h in (1e-3, 10e-3))
    assert coarse["overshoot_pct"] == pytest.approx(fine["overshoot_pct"], abs=0.5)
    assert coarse["settling_time"] == pytest.approx(fine["settling_time"], abs=10e-3 + 1e-12)


def test_a_ramp_slower_than_the_step_duration_is_not_a_step():
    slow = 2 * STEP_MAX_DURATION
    ref = TableReference([0.0, 1.0, 1.0 + slow, 4.0], [(0, 0, 0), (0, 0, 0), (0, 0, 0.02), (0, 0, 0.02)])
    assert step_responses(trajectory(grid(4.0, 1e-3), ref), "heave") == []


# ---- the sine has no step, however it is sampled ---------------------------------------------


def held_every(period, reference):
    return lambda t: reference(math.floor(t / period + 1e-9) * period)


@pytest.mark.parametrize(
    "times, reference, what",
    [
        (grid(40.0, 1e-3), sine_reference, "rows at 1 ms"),
        (grid(40.0, 60e-3), sine_reference, "rows every 60 ms"),
        (grid(40.0, 1e-3), held_every(60e-3, sine_reference), "held over 60 ms, rows at 1 ms"),
        (grid(40.0, 1e-3), TableReference(grid(40.0, 60e-3), [sine_reference(x) for x in grid(40.0, 60e-3)]), "a CSV of 60 ms samples at 1 ms"),
    ],
)  # fmt: skip
def test_the_sine_has_no_step_at_any_sampling(times, reference, what):
    traj = trajectory(times, reference)
    found = {a: step_responses(traj, a) for a in AXES}
    assert found == {a: [] for a in AXES}, what
    assert compute_metrics(traj, "sine")["steps"] == {a: [] for a in AXES}


def test_the_per_row_detection_found_spurious_steps_in_a_coarse_sine():
    """The case the new rule fixes: rows every 60 ms move the heave by up to 2 mm."""
    traj = trajectory(grid(40.0, 60e-3), sine_reference)
    assert len(per_row_step_responses(traj, "heave")) > 5


# ---- the paper's pulse: unchanged --------------------------------------------------------


@pytest.mark.parametrize("h", [1e-3, 10e-3])
def test_the_pulse_gives_its_six_edges_as_before(h):
    traj = trajectory(grid(26.0, h), pulse_reference, second_order)
    before = per_row_step_responses(traj, "heave")
    now = step_responses(traj, "heave")
    assert len(now) == 6
    assert [s["time"] for s in now] == pytest.approx([2.0, 6.0, 10.0, 14.0, 18.0, 22.0], abs=1e-9)
    for old, new in zip(before, now):
        assert new["change_end"] == new["time"]  # a jump between two rows
        assert {k: new[k] for k in old} == old
    assert all(s["overshoot_pct"] > 10.0 and s["settling_time"] is not None for s in now)
    assert step_responses(traj, "roll") == step_responses(traj, "pitch") == []


def test_find_steps_needs_the_new_value_to_be_held():
    """A 20 mm jump held only 0.2 s, then back to 0 for 1.8 s: the jump is not a step (its
    plateau is shorter than STEP_MIN_HOLD), the return is; with a shorter minimum both are."""
    t = grid(3.0, 1e-3)
    ref = np.where((t >= 1.0) & (t < 1.2), 0.02, 0.0)
    assert [s.reached for s in find_steps(t, ref, 1e-3)] == [1200]  # the return to 0, held 1.8 s
    assert [s.reached for s in find_steps(t, ref, 1e-3, min_hold=0.15)] == [1000, 1200]
