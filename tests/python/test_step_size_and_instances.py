"""The master's freedom: a finer communication step, and several instances in one process."""

from __future__ import annotations

import numpy as np
import pytest
from _helpers import assert_identical, max_abs_diff_by_column

from platform_cosim.masters.fmu import open_pair
from platform_cosim.masters.closed_loop import COLUMNS, ClosedLoop, controller_parameters_for, simulate
from platform_cosim.experiments.references import RUNS

# Why ~1e-12 and not bit-identical: the controller samples at its own 1 ms instants whatever
# the communication step, and holds its outputs in between, so the plant sees the same held
# u; only the plant's integration over 2 × 0.5 ms instead of 1 × 1 ms can differ, by rounding.
# Positions (m) and angles (rad) are O(1), so rounding is ~1e-16 per step; u is the controller
# gain (≈265 V/m at high frequency) times that, hence a looser bound in volts.
POSITION_TOL = 1e-12
VOLTAGE_TOL = 1e-9
HALF_MS_DURATION = 8.0  # s: pulse edges at 2 s and 6 s, 133 outer (60 ms) samples


@pytest.mark.parametrize("run, mode", [("pulse", "cascade"), ("sine", "cascade_ff"), ("pulse", "joint")])
def test_half_millisecond_communication_step(plant_fmu, controller_fmu, fmu_run, run, mode):
    half = simulate(plant_fmu, controller_fmu, run, mode, h=5e-4, duration=HALF_MS_DURATION, tag="_half")
    n = int(round(HALF_MS_DURATION / 1e-3))
    full = fmu_run(run, mode).slice(0, n)
    even = half.slice(0, None, 2)
    assert np.array_equal(even.time, full.time), "t = 2k · 0.5 ms is not bit-identical to k · 1 ms"
    # between its samples the controller holds u and q_ref
    odd = half.data[1::2]
    for col in ("u[1]", "u[2]", "u[3]", "q_ref[1]", "q_ref[2]", "q_ref[3]"):
        i = COLUMNS.index(col)
        assert np.array_equal(odd[:, i], half.data[0::2, i]), f"{col} changed between controller samples"
    diffs = max_abs_diff_by_column(even, full)
    print(f"\n{run}/{mode}, h = 0.5 ms vs 1 ms, max |diff|: " + ", ".join(f"{c}={d:.2g}" for c, d in diffs.items() if d))
    too_big = {c: d for c, d in diffs.items() if d > (VOLTAGE_TOL if c.startswith("u[") else POSITION_TOL)}
    loop_state = {c: d for c, d in too_big.items() if c.startswith(("q", "u"))}
    assert not loop_state, f"0.5 ms and 1 ms communication steps disagree in strokes/commands: {too_big}"
    assert not too_big, (
        f"strokes, set-points and commands agree, but the pose differs: {too_big} "
        "(the plant's forward kinematics depends on its warm start, see test_plant.py)"
    )


INTERLEAVED = [("pulse", "joint"), ("pulse", "cascade"), ("sine", "cascade_ff"), ("sine", "joint")]
N_INTERLEAVED = 6000


def test_interleaved_instances_do_not_interfere(plant_fmu, controller_fmu, fmu_run):
    """Four plants and four controllers alive at once, stepped in turn: each loop must give
    exactly its solo run (no shared state between instances of one shared library)."""
    loops = []
    try:
        for j, (run, mode) in enumerate(INTERLEAVED):
            p, c = open_pair(plant_fmu, controller_fmu, None, controller_parameters_for(mode), tag=f"_mix{j}")
            loops.append(ClosedLoop(p, c, RUNS[run].reference))
        data = [np.empty((N_INTERLEAVED, len(COLUMNS))) for _ in loops]
        for i in range(N_INTERLEAVED):
            for loop, d in zip(loops, data):
                loop.step(d[i])
    finally:
        for loop in loops:
            loop.plant.free()
            loop.controller.free()
    for (run, mode), d in zip(INTERLEAVED, data):
        assert_identical(d, fmu_run(run, mode).slice(0, N_INTERLEAVED), f"interleaved {run}/{mode} and its solo run")
