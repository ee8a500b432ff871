"""The drives the bound is computed for: a vehicle-cue CSV (the format ``platform cueing
--vehicle`` reads, ``platform-cosim vehicle-cues`` writes) or one of the manoeuvres through
the vehicle FMU, as cue arrays on the bound's 10 ms grid from t = 0."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...errors import ArgumentError
from ..chain import DURATION, WARMUP, run_vehicle_isolated
from ..metrics import ALL_CUES
from .spline import KNOT_PERIOD

COLUMNS = ("time",) + ALL_CUES


def read_vehicle_csv(path: str | Path, period: float = KNOT_PERIOD) -> dict[str, np.ndarray]:
    """The cues of ``path`` on the grid t = 0, period, … up to its last time, each sample held
    until the next (as ``platform cueing`` holds them). A missing column, a non-finite value,
    times not increasing or a drive shorter than 0.1 s are an :class:`ArgumentError`."""
    path = Path(path)
    if not path.is_file():
        raise ArgumentError(f"vehicle-cue file not found: {path}")
    with path.open() as f:
        header = [h.strip() for h in f.readline().split(",")]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ArgumentError(f"{path}: missing column(s) {', '.join(missing)} (need {','.join(COLUMNS)})")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise ArgumentError(f"{path}: not a numeric CSV: {e}") from None
    if data.shape[0] < 2 or not np.all(np.isfinite(data)):
        raise ArgumentError(f"{path}: needs at least two rows of finite numbers")
    t = data[:, header.index("time")]
    if np.any(np.diff(t) <= 0):
        raise ArgumentError(f"{path}: times must increase")
    duration = t[-1] - t[0]
    if duration < 0.1:
        raise ArgumentError(f"{path}: the drive lasts {duration:g} s; the bound needs at least 0.1 s")
    grid = t[0] + np.arange(int(math.floor(duration / period + 1e-9)) + 1) * period
    index = np.searchsorted(t, grid + 1e-9, side="right") - 1
    return {c: data[index, header.index(c)] for c in ALL_CUES}


def manoeuvre_cues(name: str, dist: str | Path, period: float = KNOT_PERIOD) -> dict[str, np.ndarray]:
    """The vehicle FMU's cues of manoeuvre ``name`` as the cueing chain sees them (cruising
    through the chain's warm-up first, t = 0 where the chain's record starts)."""
    if name not in DURATION:
        raise ArgumentError(f"unknown manoeuvre {name!r} (one of {', '.join(DURATION)})")
    run = run_vehicle_isolated(name, dist, duration=DURATION[name] + WARMUP, h=period,
                               parameters={"manoeuvre_start": WARMUP + 1.0})
    start = int(round(WARMUP / period))
    return {c: np.asarray(run[f"vehicle.{c}"][start:]) for c in ALL_CUES}
