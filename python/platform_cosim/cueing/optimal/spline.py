"""References as uniform cubic B-splines: control points every knot period (10 ms), the
reference itself every controller sample (1 ms).

Why a spline and not the knots held or joined by straight lines: ``cascade_ff`` follows its
reference through a shaper that bounds speed, acceleration and jerk (``reference_*_limit``,
src/control/task_shaper.rs); a reference inside those bounds passes unchanged and the
platform answers it linearly, one outside is reshaped (a nonlinearity no linear model
follows). A straight-line join has a speed jump at every knot, an acceleration of Δv/1 ms; a
cubic B-spline has a continuous acceleration and a jerk constant over each knot interval, and
its derivatives are B-splines of the control points' differences, so bounding the differences
bounds the derivatives everywhere between the knots too (the convex-hull property):

    |Δc|/T ≤ v,  |Δ²c|/T² ≤ a,  |Δ³c|/T³ ≤ j   ⇒   |ṙ| ≤ v, |r̈| ≤ a, |r⃛| ≤ j at every instant.

Indexing: ``c`` holds ``n + 3`` control points; knot interval k (``t ∈ [kT, (k+1)T)``) is
shaped by ``c[k .. k+3]``. With ``c[0..3] = 0`` the reference starts at rest at home.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

#: Knot period, s, and controller samples per knot.
KNOT_PERIOD = 10e-3
SUBSAMPLES = 10


def basis(u: np.ndarray) -> np.ndarray:
    """The four uniform cubic B-spline weights at ``u ∈ [0, 1)`` (rows: u, columns: c[k+i])."""
    u = np.asarray(u, dtype=np.float64)
    return np.stack([(1 - u) ** 3, 3 * u ** 3 - 6 * u ** 2 + 4, -3 * u ** 3 + 3 * u ** 2 + 3 * u + 1, u ** 3], axis=-1) / 6.0


def sample_matrix(n: int, subsamples: int = SUBSAMPLES) -> sp.csr_matrix:
    """The sparse (n·subsamples, n + 3) map from control points to the reference at every
    controller sample of the n knot intervals."""
    w = basis(np.arange(subsamples) / subsamples)
    rows, cols, vals = [], [], []
    for k in range(n):
        for j in range(subsamples):
            for i in range(4):
                rows.append(k * subsamples + j)
                cols.append(k + i)
                vals.append(w[j, i])
    return sp.csr_matrix((vals, (rows, cols)), shape=(n * subsamples, n + 3))


def evaluate(c: np.ndarray, subsamples: int = SUBSAMPLES) -> np.ndarray:
    """The reference at every controller sample, (n·subsamples, channels), of control points
    ``c`` (n + 3, channels)."""
    c = np.asarray(c, dtype=np.float64)
    return sample_matrix(len(c) - 3, subsamples) @ c


def derivative_bounds(c: np.ndarray, period: float = KNOT_PERIOD) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per channel, the largest |speed|, |acceleration|, |jerk| the control points allow (the
    convex-hull bounds above)."""
    c = np.asarray(c, dtype=np.float64)
    return tuple(np.abs(np.diff(c, k, axis=0)).max(axis=0) / period ** k for k in (1, 2, 3))
