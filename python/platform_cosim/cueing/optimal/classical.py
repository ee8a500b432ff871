"""The classical washout on a recorded drive, for comparison with the bound: MotionCueing.fmu
→ MotionSystem.fmu (mode 3) at the chain's 10 ms, Gauss-Seidel as
:func:`platform_cosim.cueing.chain.simulate_chain` steps it, the vehicle's cues read from
arrays instead of the vehicle FMU (so a vehicle-cue CSV gets its classical figure too), the
warm-up at the drive's first cue, scored with the same metric as the bound."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...masters.fmu import FmuArchive
from .. import metrics as cm
from ..chain import CUES, MOTION_MODE, REFERENCES, STEP, WARMUP
from .verify import summed


def classical(vehicle: dict, cueing_fmu: str | Path, motion_fmu: str | Path, head_height: float,
              h: float = STEP, warmup: float = WARMUP) -> dict:
    """Per axis metrics, summed error and ratio to no motion of the washout on ``vehicle``
    (arrays every ``h`` from t = 0), and the perceived cues (``felt``: axis → simulator side)."""
    n = len(np.asarray(vehicle["f_x"]))
    cues = np.column_stack([np.asarray(vehicle[c], dtype=np.float64)[:n] for c in CUES])
    archives = [FmuArchive(cueing_fmu), FmuArchive(motion_fmu)]
    cue = archives[0].instantiate("cueing")
    mot = archives[1].instantiate("motion")
    try:
        cue.initialize({"algorithm": 1})  # the classical washout (the default is the planner)
        mot.initialize({"mode": MOTION_MODE})
        to_cueing = cue.real_writer(CUES)
        refs = cue.real_reader(REFERENCES)
        to_motion = mot.real_writer(REFERENCES)
        pose_of = mot.real_reader(("roll_true", "pitch_true", "heave_true"))
        n_w = int(round(warmup / h))
        to_cueing(cues[0])
        to_motion(refs())
        pose = np.empty((n, 3))
        for k in range(n_w + n - 1):
            # the chain's row j = k + 1 − n_w: the vehicle's cue at t_{j}
            j = k + 1 - n_w
            to_cueing(cues[max(j, 0)])
            cue.do_step(k * h, h)
            to_motion(refs())
            mot.do_step(k * h, h)
            if j >= 0:
                pose[j] = pose_of()
            elif j == -1:
                pose[0] = pose_of()
    finally:
        cue.free()
        mot.free()
        for a in archives:
            a.cleanup()
    sim = cm.head_cues(pose[:, 0], pose[:, 1], pose[:, 2], h, head_height)
    per_axis = cm.PERCEIVED(vehicle, sim, h)
    none = cm.PERCEIVED(vehicle, cm.no_motion(vehicle), h)
    total, base = summed(per_axis), summed(none)
    return {"summed_error": total, "no_motion_summed_error": base, "ratio": total / base,
            "axes": {a: {k: per_axis[a][k] for k in ("rms_perceived_error", "correlation", "false_cue_time")} for a in cm.AXES},
            "felt": {a: per_axis[a]["felt_simulator"] for a in cm.AXES}}
