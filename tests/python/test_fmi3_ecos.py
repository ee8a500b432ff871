"""Issue 19, item 4 (ECOS): ECOS (ecospy 0.7.2) runs our FMI 3 FMUs with ``mode`` set.

ECOS loads FMI 3 from ``EcosSimulationStructure.add_model`` (its SSP loader is fed FMI 2 here),
sets ``mode`` (an Int32 in FMI 3) from a parameter set, steps Jacobi-style with the time
accumulated (t += h), and is compared with the project's Jacobi master stepping as ECOS does
(``masters.jacobi.ECOS``) on the same FMI 3 files through fmpy.

What ECOS cannot do, measured and asserted here so that a newer ECOS that can is noticed:
ECOS 0.7.2 sees every FMI 3 variable as a scalar (its model description ignores
``<Dimension>``) and gets and sets with ``nValues`` = the number of value references. Our
arrays (``q``, ``u``, ``q_ref`` of 3) are therefore read with one value where three are needed;
the FMU refuses the whole call with fmi3Error and logs why. So ECOS records MotionSystem's
scalar outputs (pose, true pose, task command; the references are scalars too), and a
PlatformLoop, whose connections include the arrays ``q`` and ``u``, runs in ECOS without any
value crossing (every recorded value 0 from the second step on).

ECOS runs in a child process: a crash of the native master fails a test, not the session.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from platform_cosim.experiments.references import MODES, pulse_reference
from platform_cosim.masters import jacobi
from platform_cosim.masters.external import ecos_scalar_outputs
from platform_cosim.masters.fmu import load_fmu
from test_fmi3_validate import fmi3_fmu

STOP = 4.0  # s: the first pulse edge at 2 s and 2 s of its response
H_MS = 10e-3  # MotionSystem's communication step
H_LOOP = 1e-3
PYTHON_DIR = Path(__file__).resolve().parents[2] / "python"


def _run_ecos_isolated(tmp_path: Path, kwargs: dict, pulse_component: str | None, timeout: float = 180.0,
                       log_level: str | None = None):
    """``external.run_ecos_fmi3(**kwargs)`` in a child python; (record, its stdout + stderr) or
    raises. ``log_level="debug"`` makes ECOS print the FMUs' log messages (on stdout)."""
    out = tmp_path / "ecos.npz"
    script = textwrap.dedent(f"""
        import json, numpy as np
        from ecospy.lib import EcosLib
        if {log_level!r}:
            EcosLib.set_log_level({log_level!r})
        from platform_cosim.masters.external import run_ecos_fmi3, pulse_heave
        kwargs = json.loads({json.dumps(json.dumps(kwargs))})
        kwargs["connections"] = [tuple(c) for c in kwargs.get("connections", [])]
        pulse = {pulse_component!r}
        if pulse:
            kwargs["external"] = pulse_heave(pulse)
        rec = run_ecos_fmi3(**kwargs)
        np.savez({str(out)!r}, time=rec.time, columns=json.dumps(list(rec.columns)), data=rec.data)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, "PYTHONPATH": str(PYTHON_DIR)})
    if proc.returncode != 0 or not out.is_file():
        raise RuntimeError(f"ECOS exit status {proc.returncode}\nstderr:\n{proc.stderr[-3000:]}")
    with np.load(out) as z:
        return jacobi.Record(z["time"], tuple(json.loads(str(z["columns"]))), z["data"]), proc.stdout + proc.stderr


def _jacobi_motion_system(archive, mode: str, outputs: list[str]):
    comps = [jacobi.Component("motion", archive, {"mode": MODES[mode]})]

    def external(t):
        r, p, z = pulse_reference(t)
        return {("motion", "roll_ref"): r, ("motion", "pitch_ref"): p, ("motion", "heave_ref"): z}

    rec = jacobi.simulate_jacobi(comps, [], H_MS, STOP, jacobi.ECOS, external=external)
    cols = [f"motion.{v}" for v in outputs]
    return rec.time, np.column_stack([rec[c] for c in cols])


@pytest.mark.parametrize("mode", list(MODES))
def test_ecos_runs_motion_system_fmi3_with_mode_set(tmp_path, mode):
    path = fmi3_fmu("MotionSystem")
    archive = load_fmu(path, fmi_version=3)
    assert archive.variable("mode").fmi3_type == "Int32"
    outputs = ecos_scalar_outputs(path)
    assert {"roll", "pitch", "heave", "heave_true", "heave_c"} <= set(outputs)
    rec, _ = _run_ecos_isolated(tmp_path, {
        "models": {"motion": str(path)}, "step": H_MS, "stop_time": STOP,
        "parameters": {"motion.mode": MODES[mode]}, "outputs": {"motion": outputs},
    }, pulse_component="motion")
    times, expected = _jacobi_motion_system(archive, mode, outputs)
    assert rec.data.shape == expected.shape == (int(round(STOP / H_MS)), len(outputs))
    assert np.array_equal(rec.time, times)
    differ = [c for i, c in enumerate(outputs) if not np.array_equal(rec.data[:, i], expected[:, i])]
    assert not differ, f"ECOS and the Jacobi master (ECOS's scheme) differ on {differ}"
    assert np.ptp(rec["motion.heave"]) > 0.01, "the pulse reached the platform"


def test_ecos_mode_reaches_motion_system(tmp_path):
    """The three modes give three different runs in ECOS (mode was applied, not ignored)."""
    path = fmi3_fmu("MotionSystem")
    runs = {}
    for mode in MODES:
        rec, _ = _run_ecos_isolated(tmp_path, {
            "models": {"motion": str(path)}, "step": H_MS, "stop_time": STOP,
            "parameters": {"motion.mode": MODES[mode]}, "outputs": {"motion": ["heave"]},
        }, pulse_component="motion")
        runs[mode] = rec.data[:, 0]
    modes = list(runs)
    for i, a in enumerate(modes):
        for b in modes[i + 1:]:
            assert not np.array_equal(runs[a], runs[b]), f"mode {a} and {b} gave the same run in ECOS"


def test_ecos_cannot_exchange_our_fmi3_arrays(tmp_path):
    """The PlatformLoop through ECOS: its connections include the arrays q and u. ECOS 0.7.2
    fetches a component's connected outputs in one fmi3GetFloat64 with nValues = the number of
    value references (7 for the plant's q, roll, pitch, heave, … where they hold 9 values); the
    FMU refuses it with fmi3Error, logs why, and changes nothing, so from the second step on
    every value ECOS records is 0 while the same loop through fmpy moves. Asserted as measured: when this fails, ECOS
    learned FMI 3 arrays and this should become the bit-for-bit comparison of the MotionSystem
    test."""
    plant, controller = fmi3_fmu("PneumaticPlatform"), fmi3_fmu("CascadeController")
    connections = [("plant", "q", "controller", "q"), ("controller", "u", "plant", "u")]
    connections += [("plant", v, "controller", v) for v in ("roll", "pitch", "heave")]
    rec, output = _run_ecos_isolated(tmp_path, {
        "models": {"controller": str(controller), "plant": str(plant)}, "step": H_LOOP, "stop_time": STOP,
        "connections": connections, "parameters": {"controller.mode": MODES["cascade"]},
    }, pulse_component="controller", log_level="debug")
    refusals = [line for line in output.splitlines() if "fmi3GetFloat64" in line and "nValues" in line]
    assert refusals, "the FMUs logged no nValues refusal: " + output[-1000:]
    for component in ("[plant]", "[controller]"):
        assert any(component in line for line in refusals), f"{component} logged no refusal"
    # after the first step (whose values ECOS read one variable at a time, when it first asked
    # for them) every recorded value is 0: nothing read, nothing crossed
    assert rec.data.shape[0] == int(round(STOP / H_LOOP))
    assert np.all(rec.data[1:] == 0.0)
    comps, conns = jacobi.platform_loop_components(load_fmu(plant, 3), load_fmu(controller, 3), {"mode": MODES["cascade"]})

    def external(t):
        r, p, z = pulse_reference(t)
        return {("controller", "roll_ref"): r, ("controller", "pitch_ref"): p, ("controller", "heave_ref"): z}

    fmpy_loop = jacobi.simulate_jacobi(comps, conns, H_LOOP, STOP, jacobi.ECOS, external=external)
    assert np.ptp(fmpy_loop["plant.heave"]) > 0.01, "through fmpy the same FMI 3 loop closes and moves"
