"""The cueing chain on a recorded drive: vehicle cues from a CSV → MotionCueing → MotionSystem.

The chain of :mod:`platform_cosim.cueing.chain` with the vehicle FMU replaced by its record: a
CSV with the header ``time,f_x,f_y,f_z,omega_x,omega_y,omega_z`` (SI; what
``platform-cosim vehicle-cues`` writes for the four manoeuvres, or a drive recorded on
a real car or another simulator) sampled at the communication step. Without the pythonfmu
vehicle FMU the chain runs in the worker's own process (the vehicle FMU needs a child process
per run, see :mod:`platform_cosim.cueing.chain`), so a campaign over drives scales like any
other. Gauss-Seidel as in the chain: at step k the cueing gets the record's row k+1 (the vehicle
"after its step"), then MotionSystem the cueing's references. A warm-up of ``warmup`` seconds
holds the first row (the platform settles at home, as in the chain), not recorded.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..cueing.chain import CUES, MOTION_MODE, REFERENCES, WARMUP, ChainRun
from ..errors import ReferenceInputError

HEADER = ("time",) + CUES


def read_drive(path: str | Path, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(times, cues N×6) of a vehicle-cue CSV; :class:`ReferenceInputError` unless it has the
    header, finite numbers, at least two rows and rows every ``h`` seconds from 0."""
    path = Path(path)
    with path.open(newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows or tuple(c.strip() for c in rows[0]) != HEADER:
        raise ReferenceInputError(f"{path}: the header must be {','.join(HEADER)}")
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=np.float64)
    except ValueError as e:
        raise ReferenceInputError(f"{path}: {e}") from None
    if data.ndim != 2 or data.shape[0] < 2 or data.shape[1] != len(HEADER):
        raise ReferenceInputError(f"{path}: needs at least two rows of {len(HEADER)} numbers")
    if not np.isfinite(data).all():
        raise ReferenceInputError(f"{path}: a value is not finite (row {int(np.nonzero(~np.isfinite(data))[0][0]) + 2})")
    times = data[:, 0]
    expected = np.arange(len(times)) * h
    if np.max(np.abs(times - expected)) > 1e-6:
        raise ReferenceInputError(f"{path}: rows must be every {h:g} s from 0 (the communication step)")
    return expected, data[:, 1:]


def simulate_drive(cueing, motion, drive: str | Path, h: float = 0.01, cueing_parameters=None,
                   motion_parameters=None, warmup: float = WARMUP, tag: str = "") -> ChainRun:
    """One run of the chain on a recorded drive (archives from :func:`load_fmu`); a
    :class:`ChainRun` with columns ``vehicle.*`` (the record), ``cueing.*``, ``motion.*``."""
    times, cues = read_drive(drive, h)
    n = len(times) - 1
    n_w = int(round(warmup / h))
    params = {"cueing": dict(cueing_parameters or {}), "motion": {"mode": MOTION_MODE, **(motion_parameters or {})}}
    archives = {"cueing": cueing, "motion": motion}
    instances = {}
    try:
        for c in ("cueing", "motion"):
            instances[c] = archives[c].instantiate(f"{c}{tag}")
        for c in ("cueing", "motion"):
            instances[c].initialize(params[c])
        outputs = {c: archives[c].names("output") for c in ("cueing", "motion")}
        readers = {c: instances[c].real_reader(outputs[c]) for c in ("cueing", "motion")}
        columns = tuple(f"vehicle.{c}" for c in CUES) + tuple(f"{c}.{v}" for c in ("cueing", "motion") for v in outputs[c])
        c_index = [outputs["cueing"].index(x) for x in REFERENCES]
        to_cueing = instances["cueing"].real_writer(CUES)
        to_motion = instances["motion"].real_writer(REFERENCES)
        data = np.empty((n + 1, len(columns)))
        k_cue = len(CUES)
        k_mid = k_cue + len(outputs["cueing"])

        def record(j: int, vehicle_row: int) -> None:
            row = data[j]
            row[:k_cue] = cues[vehicle_row]
            row[k_cue:k_mid] = readers["cueing"]()
            row[k_mid:] = readers["motion"]()

        to_cueing(cues[0])
        to_motion(readers["cueing"]()[c_index])
        if n_w == 0:
            record(0, 0)
        cue, mot = instances["cueing"], instances["motion"]
        for k in range(n_w + n):
            t = k * h
            row = max(0, k + 1 - n_w)
            to_cueing(cues[row])
            cue.do_step(t, h)
            to_motion(readers["cueing"]()[c_index])
            mot.do_step(t, h)
            if k + 1 >= n_w:
                record(k + 1 - n_w, row)
    finally:
        for inst in reversed(list(instances.values())):
            inst.free()
    return ChainRun(times, columns, data, {"drive": str(drive), "h": h, "warmup": n_w * h, "parameters": params})


def drive_metrics(label: str, run: ChainRun, head_height: float) -> dict:
    """The SPEC §9 metrics of one drive, flat: per perceived cue ``LABEL.CUE.METRIC`` (the
    platform's motion against the vehicle's, :func:`platform_cosim.cueing.manoeuvres.evaluate`) and
    ``LABEL.workspace.*`` (end-stop contacts, strokes, guard, heave used)."""
    from ..cueing.manoeuvres import evaluate

    result = evaluate(run, head_height)
    out: dict = {}
    for axis, metrics in result["platform"].items():
        for k, v in metrics.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                out[f"{label}.{axis}.{k}"] = None if isinstance(v, float) and math.isnan(v) else float(v)
    for k, v in result["workspace"].items():
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out[f"{label}.workspace.{k}"] = float(v)
    return out
