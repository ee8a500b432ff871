"""The perfect-foresight cueing problem as a convex program (cvxpy, Clarabel).

Decision: the spline's control points ``c`` (every 10 ms, :mod:`.spline`). Everything from
them to the driver's perceived cues is linear (or linearised):

    c ──identified MotionSystem (:mod:`.identify`)──▶ pose, strokes at the knots
      ──head cues linearised around a pose history (:func:`cue_jacobian`)──▶ f_x, f_y, f_z − g, ω_x, ω_y
      ──vestibular models of SPEC §9, the metric's own Tustin filters (:func:`organ_state_space`)──▶ perceived

Objective, by default the product's metric itself (``objective="rms"``): the sum over the five
axes of RMS(perceived simulator − perceived vehicle) in units of the axis's threshold
(0.1 m/s², 3°/s), a sum of Euclidean norms (a second-order cone program). ``"squared"`` is the
sum of the squares instead (a QP; it spends more effort on the large axis).

Hard constraints: the spline inside cascade_ff's shaper limits (speed, acceleration, jerk;
:data:`SHAPER_SHARE` of them, so the shaper passes it unchanged and the platform stays
linear), the strokes at least ``margin`` + :data:`STROKE_GUARD` from the end stops and the
leg speeds within :data:`SPEED_SHARE` · 0.8 · v_max (the guard and the share cover what
happens between the knots and the model's error; the verification checks the real thing at
1 ms).

The linearisation point and the model's residual (:class:`Linearisation`) come from the
previous verified run (:mod:`.bound`): the FMU's own motion, so the refined problem predicts
what the FMU does, including the drop of f_z under tilt that the small-angle model misses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal as ss
import scipy.sparse as sp

from .. import metrics as cm
from . import spline
from .identify import ACCELERATION_LIMIT, JERK_LIMIT, SPEED_LIMIT, V_MAX, LinearModel

THRESHOLDS = {"f_x": cm.FALSE_CUE_FORCE, "f_y": cm.FALSE_CUE_FORCE, "f_z": cm.FALSE_CUE_FORCE,
              "omega_x": cm.FALSE_CUE_RATE, "omega_y": cm.FALSE_CUE_RATE}
SHAPER_SHARE = 0.9
STROKE = 0.5  # m
MARGIN = 0.01  # m, SPEC §9: strokes within 10 mm of the end stops
STROKE_GUARD = 0.003  # m, kept beyond the margin in the program
RATE_FRACTION = 0.8  # of v_max
SPEED_SHARE = 0.9
#: Clarabel (qdldl) at gap 1e-6 / feasibility 1e-7 rather than its default 1e-8: measured on a 4 s
#: drive, 3.1 s of CPU against 13 s for faer at the defaults (and 27 s wall for qdldl at the
#: defaults, machine loaded), the same objective to 8 digits.
SOLVER_OPTIONS: dict = {"direct_solve_method": "qdldl", "tol_gap_rel": 1e-6, "tol_gap_abs": 1e-6, "tol_feas": 1e-7}


@dataclass
class Linearisation:
    """Where the program is linearised: the pose at the knots (N, 3) the head cues are
    linearised around, and what the FMU did beyond the linear model at the last optimum
    (pose and stroke residuals, (N, 3) each; zero at the first pass)."""

    pose: np.ndarray
    pose_residual: np.ndarray
    stroke_residual: np.ndarray

    @staticmethod
    def at_home(n: int) -> "Linearisation":
        z = np.zeros((n, 3))
        return Linearisation(z, z.copy(), z.copy())


def sim_cues(pose: np.ndarray, period: float, head_height: float) -> np.ndarray:
    """(N, 5) head cues of a pose history, f_z minus the simulator's g (the metric's axes)."""
    c = cm.head_cues(pose[:, 0], pose[:, 1], pose[:, 2], period, head_height)
    out = np.column_stack([c[a] for a in cm.AXES])
    out[:, 2] -= cm.G_RUST
    return out


def cue_jacobian(pose: np.ndarray, period: float, head_height: float, delta: float = 1e-6) -> sp.csr_matrix:
    """Sparse ∂cues/∂pose (5N × 3N, both flattened axis by axis) of :func:`sim_cues`.

    A cue at sample k depends on the pose at k, k−1 and k−2 only (backward differences), so
    perturbing every third sample of a channel at once (three colours) attributes each change
    to one sample: 9 central differences give the whole Jacobian."""
    n = len(pose)
    rows, cols, vals = [], [], []
    ks = np.arange(n)
    for ch in range(3):
        for colour in range(3):
            d = np.zeros_like(pose)
            d[colour::3, ch] = delta
            diff = (sim_cues(pose + d, period, head_height) - sim_cues(pose - d, period, head_height)) / (2 * delta)
            # the perturbed sample j ≤ k with j ≡ colour (mod 3), j ≥ k − 2
            j = ks - ((ks - colour) % 3)
            ok = j >= 0
            for a in range(5):
                rows.append(a * n + ks[ok])
                cols.append(ch * n + j[ok])
                vals.append(diff[ok, a])
    rows, cols, vals = (np.concatenate(x) for x in (rows, cols, vals))
    keep = vals != 0.0
    return sp.csr_matrix((vals[keep], (rows[keep], cols[keep])), shape=(5 * n, 3 * n))


def organ_state_space(axis: str, period: float) -> tuple[np.ndarray, ...]:
    """(A, B, C, D) of the metric's perceiving filter for ``axis`` (its Tustin sections in
    series, :func:`platform_cosim.cueing.metrics.perceive`), zero state = at rest."""
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.eye(1)
    for num, den, warp in cm.organ_for(axis):
        b, a = cm.tustin(num, den, period, warp)
        a2, b2, c2, d2 = ss.tf2ss(b, a)
        # series: first (A, B, C, D), then (a2, b2, c2, d2)
        n1, n2 = A.shape[0], a2.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [b2 @ C, a2]])
        B = np.vstack([B, b2 @ D])
        C = np.hstack([d2 @ C, c2])
        D = d2 @ D
    return _modal(A, B, C, D)


def _modal(A, B, C, D):
    """The same filter in modal coordinates, each state scaled to the input's size at steady
    state. Why: the companion form tf2ss gives has poles near 1 (time constants of 5–30 s at
    10 ms) and states ~10⁴ times the input whose difference is the output; Clarabel's
    iterations stalled on it. The organs' poles are real and distinct (SPEC §9)."""
    poles, V = np.linalg.eig(A)
    if np.iscomplexobj(poles) and np.abs(poles.imag).max() > 0:
        return A, B, C, D
    poles, V = poles.real, V.real
    Vi = np.linalg.inv(V)
    Bm, Cm = Vi @ B, C @ V
    scale = Bm[:, 0] / (1.0 - poles)  # state i at steady state of a unit input
    scale[scale == 0.0] = 1.0
    return np.diag(poles), Bm / scale[:, None], Cm * scale[None, :], D


def vehicle_perceived(vehicle: dict, period: float) -> np.ndarray:
    """(N, 5) the vehicle's cues as the driver perceives them (the metric's own filters)."""
    out = []
    for axis in cm.AXES:
        v = np.asarray(vehicle[axis], dtype=np.float64)
        if axis == "f_z":
            v = v - cm.G_VEHICLE
        out.append(cm.perceive(v, cm.organ_for(axis), period))
    return np.column_stack(out)


@dataclass
class Solution:
    control_points: np.ndarray  # (N + 3, 3)
    predicted_pose: np.ndarray  # (N, 3), with the residual
    predicted_strokes: np.ndarray  # (N, 3), from home, with the residual
    predicted_perceived: np.ndarray  # (N, 5)
    predicted_summed_error: float  # Σ RMS / threshold
    status: str
    solve_time: float


def solve(model: LinearModel, vehicle: dict, head_height: float, lin: Linearisation,
          objective: str = "rms", margin: float = MARGIN, stroke: float = STROKE, verbose: bool = False) -> Solution:
    """The optimum of the program linearised at ``lin`` for the vehicle cues ``vehicle``
    (arrays at the knot period, names of :data:`platform_cosim.cueing.metrics.AXES`)."""
    import cvxpy as cp

    T = model.period
    n = len(np.asarray(vehicle["f_x"]))
    if lin.pose.shape != (n, 3):
        raise ValueError(f"linearisation of {lin.pose.shape} for {n} samples")
    target = vehicle_perceived(vehicle, T)
    c = cp.Variable((n + 3, 3), name="c")
    x = cp.Variable((n + 1, model.A.shape[0]), name="x")
    v = c[2:n + 2]
    cons = [c[:3] == 0, x[0] == 0, x[1:] == x[:-1] @ model.A.T + v @ model.B.T]
    # pose, strokes, cues and perceived cues are variables of their own, tied by equalities:
    # substituted as expressions, every use would repeat their dependence on all the states
    # (measured: 0.7 M nonzeros at 4 s of drive, and Clarabel's iterations stalled)
    pose = cp.Variable((n, 3), name="pose")
    strokes = cp.Variable((n, 3), name="strokes")
    y = x[:-1] @ model.C.T + v @ model.D.T
    cons += [pose == y[:, :3] + lin.pose_residual, strokes == y[:, 3:] + lin.stroke_residual]
    # the shaper's limits, everywhere between the knots (convex hull of the derivatives)
    for order, limit in ((1, SPEED_LIMIT), (2, ACCELERATION_LIMIT), (3, JERK_LIMIT)):
        d = cp.diff(c, order, axis=0)  # bounded by limit · T^order: keeps the program well scaled
        cons += [cp.abs(d) <= np.broadcast_to(SHAPER_SHARE * limit * T ** order, (n + 3 - order, 3))]
    low = margin + STROKE_GUARD - model.home_strokes
    high = stroke - margin - STROKE_GUARD - model.home_strokes
    cons += [strokes >= np.broadcast_to(low, (n, 3)), strokes <= np.broadcast_to(high, (n, 3))]
    speed = SPEED_SHARE * RATE_FRACTION * V_MAX
    cons += [cp.abs(cp.diff(strokes, 1, axis=0)) <= speed * T]
    # head cues, linearised at lin.pose
    cues0 = sim_cues(lin.pose, T, head_height)
    J = cue_jacobian(lin.pose, T, head_height)
    flat = cp.vec(pose - lin.pose, order="F")
    cues = cp.Variable((n, 5), name="cues")
    cons += [cp.vec(cues, order="F") == J @ flat + cues0.ravel(order="F")]
    terms = []
    perceived = []
    for a, axis in enumerate(cm.AXES):
        Af, Bf, Cf, Df = organ_state_space(axis, T)
        z = cp.Variable((n + 1, Af.shape[0]), name=f"z_{axis}")
        s = cues[:, a:a + 1]
        cons += [z[0] == 0, z[1:] == z[:-1] @ Af.T + s @ Bf.T]
        p = cp.Variable((n, 1), name=f"perceived_{axis}")
        cons += [p == z[:-1] @ Cf.T + s @ Df.T]
        perceived.append(p)
        err = cp.vec(p, order="F") - target[:, a]
        w = 1.0 / (THRESHOLDS[axis] * np.sqrt(n))
        terms.append(w * cp.norm(err, 2) if objective == "rms" else cp.sum_squares(w * err))
    if objective not in ("rms", "squared"):
        raise ValueError(f"objective must be 'rms' or 'squared', not {objective!r}")
    prob = cp.Problem(cp.Minimize(cp.sum(terms)), cons)
    prob.solve(solver=cp.CLARABEL, verbose=verbose, **SOLVER_OPTIONS)
    if c.value is None:
        raise RuntimeError(f"the cueing program has no solution: {prob.status}")
    pp = np.column_stack([p.value.ravel() for p in perceived])
    summed = float(sum(np.sqrt(np.mean((pp[:, a] - target[:, a]) ** 2)) / THRESHOLDS[ax] for a, ax in enumerate(cm.AXES)))
    return Solution(c.value.copy(), pose.value.copy(), strokes.value.copy(), pp, summed, prob.status,
                    float(prob.solver_stats.solve_time or 0.0))
