"""Cueing metrics of SPEC §9 in Python: the driver's vestibular models applied to the vehicle's
cues and to the simulator's, per axis, and the platform's workspace use.

A thin layer mirroring the Rust crate's ``src/cueing/{vestibular,metrics,head}.rs`` (which the
CLI does not expose yet): the same axes (``f_x``, ``f_y``, ``f_z`` − g, ``omega_x``,
``omega_y``; the platform has no yaw), the same organs (Tustin with pre-warping at the slowest
corner, started at the steady state of each signal's first value), the same metrics
(RMS perceived error, Pearson correlation, false-cue time above 0.1 m/s² or 3°/s with the
vehicle's opposite sign). Everything goes through :data:`PERCEIVED`, one function
``(vehicle, simulator, period) -> {axis: {...}}``: replace it (e.g. by a call of the Rust
CLI) and the report, the tests and the plots follow.

Gravity: commonroad's mb model uses g = 9.81, the Rust crate standard gravity 9.80665, so the
vertical axis is each side's f_z minus its own g (``vehicle_g``, ``simulator_g``); with one
g for both, a vehicle at rest would show a constant perceived error of 0.4·0.00335 m/s².
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

import numpy as np

G_RUST = 9.80665  # m/s², the crate's G (MotionCueing's f_z at rest)
G_VEHICLE = 9.81  # m/s², commonroad's mb model
AXES = ("f_x", "f_y", "f_z", "omega_x", "omega_y")
ALL_CUES = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
FALSE_CUE_FORCE = 0.1  # m/s²
FALSE_CUE_RATE = math.radians(3.0)  # rad/s
TAU_ROLL, TAU_PITCH, TAU_ADAPTATION = 6.1, 5.3, 30.0

# ---- linear filters -----------------------------------------------------------------------


def otolith() -> list[tuple[list[float], list[float], float]]:
    """``0.4 (13.2 s + 1) / ((5.33 s + 1)(0.66 s + 1))`` as [(num, den, warp)], highest power first."""
    return [([0.4 * 13.2, 0.4], list(np.polymul([5.33, 1.0], [0.66, 1.0])), 1.0 / 5.33)]


def canal(tau_long: float, tau_adaptation: float = TAU_ADAPTATION):
    """``τ_L τ_a s² / ((τ_L s + 1)(0.1 s + 1)(τ_a s + 1))`` as a second-order section (pre-warped
    at 1/τ_L) and ``1/(0.1 s + 1)`` (pre-warped at 10 rad/s), as the Rust crate splits it."""
    d = tau_long * tau_adaptation
    return [
        ([d, 0.0, 0.0], list(np.polymul([tau_long, 1.0], [tau_adaptation, 1.0])), 1.0 / tau_long),
        ([1.0], [0.1, 1.0], 10.0),
    ]


def tustin(num: Sequence[float], den: Sequence[float], period: float, warp: float) -> tuple[np.ndarray, np.ndarray]:
    """Digital (b, a), a[0] = 1, of num(s)/den(s) by s = c (z − 1)/(z + 1), c = ω / tan(ω T / 2)."""
    n = len(den) - 1
    num = [0.0] * (n + 1 - len(num)) + list(num)
    c = warp / math.tan(warp * period / 2.0) if warp > 0 else 2.0 / period
    zm, zp = np.array([1.0, -1.0]), np.array([1.0, 1.0])

    def mapped(coeffs):
        out = np.zeros(n + 1)
        for k, ck in enumerate(coeffs):  # ck multiplies s^(n-k)
            power = n - k
            term = ck * c ** power
            poly = np.array([1.0])
            for _ in range(power):
                poly = np.polymul(poly, zm)
            for _ in range(n - power):
                poly = np.polymul(poly, zp)
            out += term * poly
        return out

    b, a = mapped(num), mapped(den)
    return b / a[0], a / a[0]


def _steady_state(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Direct-form-II-transposed states for a unit constant input at steady state."""
    n = len(a) - 1
    if n == 0:
        return np.zeros(0)
    companion = np.zeros((n, n))
    companion[0, :] = -a[1:]
    companion[1:, :-1] += np.eye(n - 1)
    rhs = b[1:] - a[1:] * b[0]
    return np.linalg.solve(np.eye(n) - companion.T, rhs)


def lfilter(b: np.ndarray, a: np.ndarray, x: np.ndarray, settle: bool = True) -> np.ndarray:
    """y = (b/a)·x, direct form II transposed, started at the steady state of x[0]."""
    x = np.asarray(x, dtype=np.float64)
    n = len(a) - 1
    z = _steady_state(b, a) * x[0] if (settle and len(x)) else np.zeros(n)
    y = np.empty_like(x)
    b0 = b[0]
    for k, xk in enumerate(x.tolist()):
        yk = b0 * xk + (z[0] if n else 0.0)
        for i in range(n - 1):
            z[i] = b[i + 1] * xk + z[i + 1] - a[i + 1] * yk
        if n:
            z[n - 1] = b[n] * xk - a[n] * yk
        y[k] = yk
    return y


def perceive(signal: np.ndarray, sections, period: float) -> np.ndarray:
    """The organ (cascade of sections) applied to ``signal`` sampled every ``period``."""
    y = np.asarray(signal, dtype=np.float64)
    for num, den, warp in sections:
        b, a = tustin(num, den, period, warp)
        y = lfilter(b, a, y)
    return y


def organ_for(axis: str):
    if axis.startswith("f_"):
        return otolith()
    return canal(TAU_ROLL if axis == "omega_x" else TAU_PITCH)


# ---- the metrics ----------------------------------------------------------------------------


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2:
        return float("nan")
    da, db = a - a.mean(), b - b.mean()
    saa, sbb = float(da @ da), float(db @ db)
    if saa == 0.0 or sbb == 0.0:
        return float("nan")
    return float(da @ db / math.sqrt(saa * sbb))


def axis_metrics(felt_vehicle: np.ndarray, felt_simulator: np.ndarray, threshold: float, period: float) -> dict:
    err = felt_simulator - felt_vehicle
    false = (np.abs(felt_simulator) > threshold) & (felt_simulator * felt_vehicle < 0.0)
    return {
        "rms_perceived_error": float(math.sqrt(np.mean(err * err))) if len(err) else 0.0,
        "correlation": pearson(felt_vehicle, felt_simulator),
        "false_cue_time": float(np.count_nonzero(false) * period),
    }


def perceived_python(vehicle: Mapping[str, np.ndarray], simulator: Mapping[str, np.ndarray], period: float,
                     vehicle_g: float = G_VEHICLE, simulator_g: float = G_RUST) -> dict[str, dict]:
    """Per axis of :data:`AXES`: the perceived metrics of ``simulator`` against ``vehicle``
    (dicts of cue arrays named as the vehicle FMU's outputs, sampled every ``period``), and the
    perceived signals themselves under ``"felt_vehicle"``/``"felt_simulator"``."""
    out = {}
    for axis in AXES:
        v = np.asarray(vehicle[axis], dtype=np.float64)
        s = np.asarray(simulator[axis], dtype=np.float64)
        n = min(len(v), len(s))
        v, s = v[:n], s[:n]
        if axis == "f_z":
            v, s = v - vehicle_g, s - simulator_g
        organ = organ_for(axis)
        fv, fs = perceive(v, organ, period), perceive(s, organ, period)
        m = axis_metrics(fv, fs, FALSE_CUE_FORCE if axis.startswith("f_") else FALSE_CUE_RATE, period)
        m["felt_vehicle"], m["felt_simulator"] = fv, fs
        out[axis] = m
    return out


#: The one call the report uses: swap it for another implementation of the same contract.
PERCEIVED: Callable[..., dict[str, dict]] = perceived_python


def no_motion(vehicle: Mapping[str, np.ndarray], g: float = G_RUST) -> dict[str, np.ndarray]:
    """The simulator cues of a platform held at home: gravity only."""
    n = len(np.asarray(vehicle["f_x"]))
    zero = np.zeros(n)
    return {"f_x": zero, "f_y": zero, "f_z": np.full(n, g), "omega_x": zero, "omega_y": zero, "omega_z": zero}


# ---- the platform's motion at the head ----------------------------------------------------


def head_cues(roll: np.ndarray, pitch: np.ndarray, heave: np.ndarray, period: float, head_height: float,
              g: float = G_RUST) -> dict[str, np.ndarray]:
    """Specific force and angular velocity at the driver's head (vehicle axes, ISO 8855) that a
    platform pose history (SPEC §2 frame, sampled every ``period``, at rest before the first
    sample) gives: the port of the crate's ``HeadKinematics`` (rates by backward differences,
    heave acceleration by the second difference, head at ``(0, 0, head_height)`` in P)."""
    roll, pitch, heave = (np.asarray(v, dtype=np.float64) for v in (roll, pitch, heave))
    t = period
    prev = lambda x: np.concatenate([[x[0]], x[:-1]])  # noqa: E731
    prev2 = lambda x: np.concatenate([[x[0], x[0]], x[:-2]])[: len(x)]  # noqa: E731
    roll_rate = (roll - prev(roll)) / t
    pitch_rate = (pitch - prev(pitch)) / t
    heave_acc = (heave - 2.0 * prev(heave) + prev2(heave)) / (t * t)
    sr, cr, sp, cp = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
    omega = np.stack([roll_rate, pitch_rate * cr, -pitch_rate * sr])
    alpha = (omega - np.concatenate([np.zeros((3, 1)), omega[:, :-1]], axis=1)) / t
    up = heave_acc + g
    vertical = np.stack([-sp * up, cp * sr * up, cp * cr * up])
    r = head_height
    sq = (omega ** 2).sum(axis=0)
    relative = np.stack([alpha[1] * r + omega[0] * omega[2] * r,
                         -alpha[0] * r + omega[1] * omega[2] * r,
                         omega[2] ** 2 * r - sq * r])
    f = vertical + relative
    return {"f_x": -f[0], "f_y": -f[1], "f_z": f[2],
            "omega_x": -omega[0], "omega_y": -omega[1], "omega_z": omega[2]}


# ---- workspace ------------------------------------------------------------------------------


def end_stop_contacts(q: np.ndarray, stroke: float, tol: float = 1e-6) -> int:
    """How many times a stroke arrives at an end stop (0 or ``stroke``): entries, not samples."""
    q = np.asarray(q, dtype=np.float64)
    at = (q <= tol) | (q >= stroke - tol)
    return int(np.count_nonzero(at[1:] & ~at[:-1]) + (1 if len(at) and at[0] else 0))


def workspace(strokes: np.ndarray, guard_scale: np.ndarray, period: float, stroke: float = 0.5,
              home: float = 0.25, margin: float = 0.01) -> dict:
    """Peak stroke used (the largest |q − home| over the actuators, m, and as a fraction of the
    usable home − margin), the time the workspace guard scaled the references back, and the
    end-stop contacts of every actuator (strokes: (N, 3))."""
    strokes = np.asarray(strokes, dtype=np.float64)
    dev = np.abs(strokes - home)
    peak = float(dev.max()) if dev.size else 0.0
    active = np.asarray(guard_scale, dtype=np.float64) < 1.0 - 1e-12
    return {
        "peak_stroke_used": peak,
        "peak_stroke_fraction": peak / (home - margin),
        "stroke_min": float(strokes.min()), "stroke_max": float(strokes.max()),
        "guard_active_time": float(np.count_nonzero(active) * period),
        "end_stop_contacts": int(sum(end_stop_contacts(strokes[:, i], stroke) for i in range(strokes.shape[1]))),
    }
