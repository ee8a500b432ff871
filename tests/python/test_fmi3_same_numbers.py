"""Issue 19, item 4: the same numbers in both standards, through fmpy.

The two-FMU loop (PneumaticPlatform + CascadeController, the SPEC §6 Gauss-Seidel master at
1 ms) and MotionSystem alone at 10 ms, the paper's pulse and sine runs over their full length
(26 s, 40 s), every ``mode``: the FMI 3.0 FMUs (dist/fmi3/, fmpy ``FMU3Slave``, arrays read
whole with ``fmi3GetFloat64(vrs, nValues)``) give every recorded output equal to the FMI 2.0
FMUs' (dist/, ``FMU2Slave``) bit for bit: ``numpy.array_equal`` on each column, the task
command and the values at the last point, and the same number of fmi*Warning returns.

Both standards run the same Rust model behind different C ABIs, so any difference is the
FMI 3 layer's (array packing, a value taken from the wrong element, a time or step handled
differently), and exactly what this test is for.
"""

from __future__ import annotations

import numpy as np
import pytest

from platform_cosim.experiments.references import MODES
from platform_cosim.masters.closed_loop import COLUMNS, simulate
from platform_cosim.masters.fmu import load_fmu
from platform_cosim.masters.motion_system import TASK_COMMANDS, simulate_motion_system
from test_fmi3_validate import fmi3_fmu

RUNS = ("pulse", "sine")


@pytest.fixture(scope="module")
def fmi3():
    return {name: load_fmu(fmi3_fmu(name), fmi_version=3)
            for name in ("PneumaticPlatform", "CascadeController", "MotionSystem")}


def assert_columns_equal(a: np.ndarray, b: np.ndarray, columns, what: str) -> None:
    """Every column bit for bit (``array_equal``); the message names those that differ."""
    assert a.shape == b.shape, f"{what}: {a.shape} vs {b.shape}"
    differ = [c for i, c in enumerate(columns) if not np.array_equal(a[:, i], b[:, i])]
    assert not differ, f"{what}: columns differ between FMI 2 and FMI 3: " + ", ".join(
        f"{c} (max |d| {np.max(np.abs(a[:, columns.index(c)] - b[:, columns.index(c)])):.3g})" for c in differ)


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("run", RUNS)
def test_the_two_fmu_loop_at_1ms_is_bit_identical(plant_fmu, controller_fmu, fmi3, run, mode):
    assert plant_fmu.fmi_major == controller_fmu.fmi_major == 2
    two = simulate(plant_fmu, controller_fmu, run, mode, h=1e-3)
    three = simulate(fmi3["PneumaticPlatform"], fmi3["CascadeController"], run, mode, h=1e-3)
    assert len(two) == {"pulse": 26000, "sine": 40000}[run]
    assert_columns_equal(two.data, three.data, list(COLUMNS), f"two-FMU {run}/{mode}")
    assert (two.meta["plant_warnings"], two.meta["controller_warnings"]) == (
        three.meta["plant_warnings"], three.meta["controller_warnings"])
    assert np.ptp(three["heave"]) > 0.01, "the run moved the platform (a constant trajectory proves little)"


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("run", RUNS)
def test_motion_system_at_10ms_is_bit_identical(motion_system_fmu, fmi3, run, mode):
    assert motion_system_fmu.fmi_major == 2
    two = simulate_motion_system(motion_system_fmu, run, mode, h=10e-3)
    three = simulate_motion_system(fmi3["MotionSystem"], run, mode, h=10e-3)
    assert len(two) == {"pulse": 2600, "sine": 4000}[run]
    assert_columns_equal(two.data, three.data, list(COLUMNS), f"MotionSystem {run}/{mode}")
    extra2 = np.column_stack([two.meta["extra"][c] for c in TASK_COMMANDS])
    extra3 = np.column_stack([three.meta["extra"][c] for c in TASK_COMMANDS])
    assert_columns_equal(extra2, extra3, list(TASK_COMMANDS), f"MotionSystem {run}/{mode} task command")
    assert list(two.meta["end"]) == list(three.meta["end"])
    assert all(np.array_equal(two.meta["end"][k], three.meta["end"][k]) for k in two.meta["end"])
    assert two.meta["warnings"] == three.meta["warnings"]
    assert np.ptp(three["heave"]) > 0.01
