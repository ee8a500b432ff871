"""MotionSystem.fmu (``cascade_ff``) driven by a reference sampled every 1 ms, through fmpy.

The one way the bound touches the platform: the identification's excitation runs and the
verification of an optimum both go through :func:`run_motion_system`, so the model is fitted
to, and the optimum judged by, the same FMU the product ships. The master steps at the
controller's own period (1 ms), so the reference moves every controller sample and no
fine interpolation or hold is involved (SPEC §8: exact at any step).

Like the cueing chain (:mod:`platform_cosim.cueing.chain`), the run starts with a warm-up at
home (:data:`WARMUP`, 3 s): the plant starts from its initial strokes, which are not the
as-built home, and the controller settles it there first.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...masters.fmu import FmuArchive
from ..chain import MOTION_MODE, REFERENCES, WARMUP

T_INNER = 1e-3  # s, the controller's sample period and the master's step here
POSE = ("roll_true", "pitch_true", "heave_true")
STROKES = ("q[1]", "q[2]", "q[3]")
VALVES = ("u[1]", "u[2]", "u[3]")


@dataclass
class PlantRun:
    """MotionSystem's outputs at t = 0, 1 ms, 2 ms, … after the warm-up: pose (N, 3), strokes
    (N, 3) as the potentiometers read them, valve commands (N, 3)."""

    reference: np.ndarray
    pose: np.ndarray
    strokes: np.ndarray
    valves: np.ndarray

    @property
    def period(self) -> float:
        return T_INNER


def run_motion_system(fmu: str | Path, reference: np.ndarray, warmup: float = WARMUP,
                      parameters: dict | None = None) -> PlantRun:
    """``reference`` (N, 3: roll, pitch rad, heave m from home, at t = k ms) through
    MotionSystem.fmu in mode 3 at a 1 ms step, after ``warmup`` s at home. Row k of the result
    is what the FMU shows at t = k ms, the reference's row k applied from t = k ms on."""
    reference = np.asarray(reference, dtype=np.float64)
    if reference.ndim != 2 or reference.shape[1] != 3:
        raise ValueError(f"reference must be (N, 3), got {reference.shape}")
    if not np.all(np.isfinite(reference)):
        raise ValueError("reference holds non-finite values")
    archive = FmuArchive(fmu)
    names = POSE + STROKES + VALVES
    inst = archive.instantiate("motion")
    try:
        inst.initialize({"mode": MOTION_MODE, **(parameters or {})})
        read = inst.real_reader(names)
        write = inst.real_writer(REFERENCES)
        n_w = int(round(warmup / T_INNER))
        write(np.zeros(3))
        for k in range(n_w):
            inst.do_step(k * T_INNER, T_INNER)
        n = len(reference)
        out = np.empty((n, len(names)))
        for k in range(n):
            out[k] = read()
            write(reference[k])
            inst.do_step((n_w + k) * T_INNER, T_INNER)
    finally:
        inst.free()
        archive.cleanup()
    return PlantRun(reference, out[:, 0:3], out[:, 3:6], out[:, 6:9])
