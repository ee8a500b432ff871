"""The bound of a drive as a plain record, cached by content, and its table.

A record (:func:`bound_for`) is the JSON-ready summary of :class:`.bound.Bound` plus the
arrays the figures need (perceived cues of vehicle and bound, the bound's pose and strokes at
the knots). It is cached under the identification's cache directory, keyed by the FMU's
bytes, the drive's cues, the head height, the objective and the method's version: the
cueing report (``platform-cosim cueing``) shows the bound beside the washout without solving
again.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np

from .. import metrics as cm
from .identify import METHOD_VERSION, default_cache_dir, file_digest

#: Below these no-motion RMS errors an axis has no cue worth a ratio (as the cueing report).
CUE_FLOOR = {"f_x": 0.01, "f_y": 0.01, "f_z": 0.01, "omega_x": math.radians(0.1), "omega_y": math.radians(0.1)}
ARRAYS = ("felt_vehicle", "felt_bound", "pose", "strokes", "control_points")
UNITS = {"f_x": "m/s²", "f_y": "m/s²", "f_z": "m/s²", "omega_x": "rad/s", "omega_y": "rad/s"}


def drive_key(vehicle: dict, fmu, head_height: float, objective: str) -> str:
    h = hashlib.sha256()
    h.update(file_digest(fmu).encode())
    h.update(json.dumps({"head_height": head_height, "objective": objective, "version": METHOD_VERSION}).encode())
    # rounded to 1e-9 (m/s², rad/s): the chain's vehicle run and `platform-cosim vehicle-cues`
    # give the same drive to within 4e-14, which must not make another bound
    for a in cm.ALL_CUES:
        h.update(np.ascontiguousarray(np.round(np.asarray(vehicle[a], dtype=np.float64), 9)).tobytes())
    return h.hexdigest()[:24]


def record_of(bound) -> dict:
    v = bound.verified
    rec = bound.summary()
    rec["period"] = 0.01
    rec["felt_vehicle"] = np.column_stack([v.metrics[a]["felt_vehicle"] for a in cm.AXES])
    rec["felt_bound"] = np.column_stack([v.metrics[a]["felt_simulator"] for a in cm.AXES])
    rec["pose"] = v.pose
    rec["strokes"] = v.strokes
    rec["control_points"] = bound.control_points
    return rec


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, np.generic):
        return x.item()
    return x


def save(rec: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = {k: v for k, v in rec.items() if k not in ARRAYS}
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, meta=json.dumps(_clean(meta)), **{k: rec[k] for k in ARRAYS})
    os.replace(tmp, path)


def load(path: Path) -> dict:
    with np.load(path) as z:
        rec = json.loads(str(z["meta"]))
        rec.update({k: z[k] for k in ARRAYS})
    return rec


def bound_for(name: str, vehicle: dict, fmu, head_height: float, objective: str = "rms", cache_dir=None,
              progress=None, log=print) -> dict:
    """The record of the bound of ``vehicle`` (computed, or from the cache)."""
    from .bound import optimal_cueing

    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = cache / f"bound-{drive_key(vehicle, fmu, head_height, objective)}.npz"
    if path.is_file():
        rec = load(path)
        rec["name"] = name
        rec["cached"] = True
        return rec
    bound = optimal_cueing(vehicle, fmu, head_height, name=name, objective=objective, cache_dir=cache,
                           progress=progress, log=log)
    rec = record_of(bound)
    save(rec, path)
    rec["cached"] = False
    return rec


def _num(x, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}g}"


def markdown(results: dict, meta: dict) -> str:
    lines = [
        "# The bound: the best any cueing could do (perfect foresight), verified through MotionSystem",
        "",
        "Per drive: the spline reference that minimises the summed perceived error (Σ over f_x, f_y, f_z, ω_x, ω_y "
        "of RMS / threshold, 0.1 m/s², 3°/s) on MotionSystem identified as a linear model (ERA) with the head cues "
        "re-linearised around the FMU's own motion, strokes ≥ 10 mm from the stops and leg speeds ≤ 0.8 v_max "
        "(docs/cueing-bound.md), **fed through MotionSystem.fmu at 1 ms and scored with the product's metric**. "
        "ratio: summed error / no motion's (the platform held at home). predicted: the program's own figure. "
        "classical washout: MotionCueing.fmu → MotionSystem.fmu at 10 ms on the same drive, the same metric.",
        "",
        f"Command: `{meta.get('command', 'platform-cosim cueing --optimal')}`",
        "",
        "| drive | classical washout | bound ratio (verified) | predicted | no-motion summed error | peak stroke used | peak leg speed | "
        "peak tilt | peak valve | margin / speed violations | end-stop contacts | passes | time |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in results.items():
        s = r["safety"]
        c = r.get("classical")
        lines.append(f"| {name} | {_num(c and c['ratio'])} | **{r['ratio']:.3f}** | {r['predicted_ratio']:.3f} | {r['no_motion_summed_error']:.2f} | "
                     f"{s['peak_stroke_used'] * 1e3:.0f} mm | {s['peak_leg_speed']:.2f} m/s | {s['peak_tilt_deg']:.1f}° | "
                     f"{s['peak_valve_command']:.2f} V | {s['stroke_margin_violations']} / {s['speed_violations']} | "
                     f"{s['end_stop_contacts']} | {len(r['passes'])} | "
                     f"{'cached' if r.get('cached') else '%.0f s' % r['wall_time']} |")
    lines += ["", "Per axis (as the literature reports cueing): RMS perceived error, Pearson r of the perceived cues, "
              "false-cue time.", "",
              "| drive | axis | bound RMS | no motion RMS | ratio | r | false cue (s) | classical RMS | classical r |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, r in results.items():
        c = r.get("classical")
        for axis in cm.AXES:
            a = r["axes"][axis]
            base = a["no_motion_rms"]
            ratio = a["rms_perceived_error"] / base if base is not None and base >= CUE_FLOOR[axis] else None
            lines.append(f"| {name} | {axis} [{UNITS[axis]}] | {_num(a['rms_perceived_error'])} | {_num(base)} | "
                         f"{_num(ratio, 2)} | {_num(a['correlation'], 2)} | {a['false_cue_time']:.2f} | "
                         f"{_num(c and c['axes'][axis]['rms_perceived_error'])} | {_num(c and c['axes'][axis]['correlation'], 2)} |")
    fit = next((r.get("model_fit") for r in results.values() if r.get("model_fit")), None)
    if fit:
        lines += ["", f"Model: ERA, {fit.get('order')} states; fit on a separate excitation (NRMSE per output): "
                  + ", ".join(f"{k} {100 * v:.2f} %" for k, v in fit["check"].items()) + "."]
    return "\n".join(lines) + "\n"
