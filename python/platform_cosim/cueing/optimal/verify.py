"""An optimum judged as the product judges cueing: its 1 ms reference through MotionSystem.fmu,
the platform's true pose sampled at the chain's 10 ms, the head cues of the crate's head
kinematics, the metric of SPEC §9 (:data:`platform_cosim.cueing.metrics.PERCEIVED`), and the
workspace as the platform's potentiometers read it at 1 ms."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import metrics as cm
from . import spline
from .plant_runs import PlantRun, run_motion_system
from .problem import MARGIN, RATE_FRACTION, STROKE, THRESHOLDS
from .identify import V_MAX

#: Leg speeds are judged as central differences over this many 1 ms samples either side: the
#: potentiometer reading is quantised (about 1e-5 m), which a 1 ms difference turns into
#: ±0.03 m/s of apparent speed.
SPEED_HALF_SPAN = 5


@dataclass
class Verified:
    run: PlantRun
    pose: np.ndarray  # (N, 3) at the knots
    strokes: np.ndarray  # (N, 3) at the knots, absolute
    metrics: dict  # per axis: rms_perceived_error, correlation, false_cue_time, felt_*
    no_motion: dict
    summed_error: float
    no_motion_summed_error: float
    safety: dict

    @property
    def ratio(self) -> float:
        return self.summed_error / self.no_motion_summed_error

    def per_axis(self) -> dict:
        out = {}
        for axis in cm.AXES:
            m, z = self.metrics[axis], self.no_motion[axis]
            out[axis] = {"rms_perceived_error": m["rms_perceived_error"], "correlation": m["correlation"],
                         "false_cue_time": m["false_cue_time"], "no_motion_rms": z["rms_perceived_error"]}
        return out


def summed(per_axis: dict) -> float:
    return float(sum(per_axis[a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES))


def safety(run: PlantRun, margin: float = MARGIN, stroke: float = STROKE) -> dict:
    """Stroke-margin and leg-speed violations (samples) and end-stop contacts at 1 ms."""
    q = run.strokes
    k = SPEED_HALF_SPAN
    speed = np.abs(q[2 * k:] - q[:-2 * k]) / (2 * k * run.period) if len(q) > 2 * k else np.zeros((0, 3))
    limit = RATE_FRACTION * V_MAX
    return {
        "stroke_min": float(q.min()), "stroke_max": float(q.max()),
        "stroke_margin_violations": int(np.count_nonzero((q < margin) | (q > stroke - margin))),
        "peak_leg_speed": float(speed.max()) if speed.size else 0.0,
        "speed_violations": int(np.count_nonzero(speed > limit)),
        "end_stop_contacts": int(sum(cm.end_stop_contacts(q[:, i], stroke) for i in range(3))),
        "peak_stroke_used": float(np.abs(q - q[0]).max()),
        "peak_valve_command": float(np.abs(run.valves).max()),
        "peak_tilt_deg": float(np.degrees(np.abs(run.pose[:, :2]).max())),
    }


def verify(fmu, control_points: np.ndarray, vehicle: dict, head_height: float,
           period: float = spline.KNOT_PERIOD) -> Verified:
    """Runs the spline of ``control_points`` through ``fmu`` and scores it against ``vehicle``."""
    n = len(np.asarray(vehicle["f_x"]))
    reference = spline.evaluate(control_points)
    run = run_motion_system(fmu, reference)
    at = slice(0, None, spline.SUBSAMPLES)
    pose = run.pose[at][:n]
    sim = cm.head_cues(pose[:, 0], pose[:, 1], pose[:, 2], period, head_height)
    metrics = cm.PERCEIVED(vehicle, sim, period)
    none = cm.PERCEIVED(vehicle, cm.no_motion(vehicle), period)
    return Verified(run, pose, run.strokes[at][:n], metrics, none, summed(metrics), summed(none), safety(run))
