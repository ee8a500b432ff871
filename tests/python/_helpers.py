"""Assertions shared by the FMU tests."""

from __future__ import annotations

import numpy as np

from platform_cosim.masters.closed_loop import COLUMNS


def assert_identical(actual, expected, what: str = "trajectories") -> None:
    """Bit-for-bit equality of two (N, 19) arrays or Trajectories, with a useful message."""
    a = np.asarray(getattr(actual, "data", actual))
    b = np.asarray(getattr(expected, "data", expected))
    assert a.shape == b.shape, f"{what}: shapes differ {a.shape} vs {b.shape}"
    same = a.view(np.uint64) == b.view(np.uint64)
    if same.all():
        return
    rows, cols = np.nonzero(~same)
    r, c = rows[0], cols[0]
    diff = np.abs(a - b)
    worst = {COLUMNS[j]: float(diff[:, j].max()) for j in sorted(set(cols.tolist()))} if a.shape[1] == len(COLUMNS) else {}
    raise AssertionError(
        f"{what} are not bit-identical: {(~same).sum()} values differ; first at row {r}, "
        f"column {COLUMNS[c] if a.shape[1] == len(COLUMNS) else c}: {a[r, c]!r} vs {b[r, c]!r}; "
        f"max |diff| per column: {worst}"
    )


def max_abs_diff_by_column(a, b) -> dict[str, float]:
    a = np.asarray(getattr(a, "data", a))
    b = np.asarray(getattr(b, "data", b))
    return {c: float(np.max(np.abs(a[:, i] - b[:, i]), initial=0.0)) for i, c in enumerate(COLUMNS)}


def synthetic(n: int, h: float = 1e-3, **columns):
    """A trajectory of ``n`` rows at t_k = k·h, every column 0 but those given (name → values)."""
    from platform_cosim.masters.closed_loop import Trajectory

    data = np.zeros((n, len(COLUMNS)))
    data[:, 0] = np.arange(n) * h
    traj = Trajectory(data)
    for name, values in columns.items():
        traj[name][:] = values
    return traj


#: MotionCueing's defaults of issue 11 (the Rust crate's ``CueingParams::issue_11``), tuned when
#: a fast heave still pitched the platform: what issue 18's retuned defaults are compared with.
ISSUE_11_WASHOUT = {
    "k_f": 0.62, "k_z": 0.005, "k_omega": 1.0, "omega_tilt": 8.0, "zeta_tilt": 1.0,
    "tilt_rate_max": 0.0834, "tilt_acceleration_max": 0.698, "tilt_max": 0.337,
    "omega_roll": 1.0, "omega_pitch": 0.8, "zeta_rotation": 1.0,
    "omega_heave": 10.0, "zeta_heave": 1.0, "omega_heave_break": 1.0,
}
