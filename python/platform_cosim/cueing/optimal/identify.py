"""MotionSystem (``cascade_ff``) as a linear model, identified from its own responses.

From the spline's control points (every 10 ms, :mod:`.spline`) to what the platform does at
the knots: true roll, pitch, heave and the three strokes (from the as-built home). Steps:

1. **Excitation**: smooth random control points (a slow large and a fast small band-limited
   component per axis, seeded), scaled so that the spline stays within 60 % of cascade_ff's
   shaper limits (so the shaper passes it unchanged) and the legs within 0.8 · v_max.
2. **Responses** of MotionSystem.fmu at 1 ms (:func:`.plant_runs.run_motion_system`), sampled
   at the knots.
3. **Markov parameters** by least squares (an FIR of :data:`FIR_TAPS` taps, 1.5 s), the
   input at knot k being control point ``c[k+2]`` (the last one that shapes the reference up
   to ``kT``; the later ones move the platform only after ``kT``).
4. **ERA** (eigensystem realisation, Juang & Pappa 1985): the block-Hankel matrix of the
   Markov parameters, its SVD truncated at :data:`ORDER` states, ``A = Σ^-½ Uᵀ H₁ V Σ^-½``.
5. **Check** on a separate seeded excitation: the model's simulated outputs against the
   FMU's, a normalised RMS error per output (:attr:`LinearModel.fit`).

The result is cached by content (the FMU's bytes and every setting, :func:`identify`), so it
is computed once per FMU: about 10 s on this machine.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.signal as ss

from . import spline
from .plant_runs import run_motion_system

ORDER = 20
#: Orders tried, first to last, until one is stable and fits (see :func:`identify`).
ORDERS = (20, 18, 16, 14, 12)
SMOOTHING = 1e-2
DECAY_TAPS = 40.0
#: The largest check NRMSE accepted.
FIT_TOLERANCE = 0.05
FIR_TAPS = 150
TRAIN_SECONDS = 120.0
CHECK_SECONDS = 30.0
OUTPUTS = ("roll", "pitch", "heave", "q1", "q2", "q3")
#: cascade_ff's shaper limits (MotionSystem's reference_*_limit defaults): roll, pitch, heave.
SPEED_LIMIT = np.array([0.8, 0.8, 0.4])
ACCELERATION_LIMIT = np.array([10.0, 10.0, 5.0])
JERK_LIMIT = np.array([600.0, 600.0, 300.0])
EXCITATION_SHARE = 0.6
#: Excitation amplitudes (standard deviations before scaling): slow and fast bands.
SLOW = (np.radians([6.0, 6.0]).tolist() + [0.06], 0.4)  # (rad, rad, m), corner Hz
FAST = (np.radians([1.5, 1.5]).tolist() + [0.015], 4.0)
V_MAX = 0.6  # m/s, MotionSystem's v_max
#: Bumped when the method changes, so stale caches are not reused.
METHOD_VERSION = 2


@dataclass
class LinearModel:
    """x_{k+1} = A x_k + B v_k, y_k = C x_k + D v_k at the knot period; v_k = c[k+2];
    y = (roll, pitch, heave, q1 − q1_home, q2 − q2_home, q3 − q3_home)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    home_strokes: np.ndarray
    period: float = spline.KNOT_PERIOD
    fit: dict = field(default_factory=dict)
    singular_values: np.ndarray | None = None

    def simulate(self, v: np.ndarray) -> np.ndarray:
        x = np.zeros(self.A.shape[0])
        y = np.empty((len(v), self.C.shape[0]))
        for k, vk in enumerate(np.asarray(v, dtype=np.float64)):
            y[k] = self.C @ x + self.D @ vk
            x = self.A @ x + self.B @ vk
        return y

    def respond(self, c: np.ndarray) -> np.ndarray:
        """Outputs at the n knots of control points ``c`` (n + 3, 3)."""
        return self.simulate(np.asarray(c)[2:-1])


def excitation(seconds: float, seed: int) -> np.ndarray:
    """Control points (n + 3, 3) of a smooth random reference within the shaper's limits."""
    rng = np.random.default_rng(seed)
    n = int(round(seconds / spline.KNOT_PERIOD))
    fs = 1.0 / spline.KNOT_PERIOD
    c = np.zeros((n + 3, 3))
    for amplitude, corner in (SLOW, FAST):
        sos = ss.butter(3, corner, fs=fs, output="sos")
        noise = ss.sosfiltfilt(sos, rng.standard_normal((n + 3, 3)), axis=0)
        c += noise / noise.std(axis=0) * np.asarray(amplitude)
    # start and end at rest: a raised-cosine window over the first and last 2 s
    ramp = int(2.0 * fs)
    w = np.ones(n + 3)
    w[:ramp] = 0.5 - 0.5 * np.cos(np.pi * np.arange(ramp) / ramp)
    w[-ramp:] = w[:ramp][::-1]
    c *= w[:, None]
    c[:3] = 0.0
    speed, acc, jerk = spline.derivative_bounds(c)
    limits = EXCITATION_SHARE * np.stack([SPEED_LIMIT, ACCELERATION_LIMIT, JERK_LIMIT])
    scale = np.min(np.stack([limits[0] / speed, np.sqrt(limits[1] / acc), np.cbrt(limits[2] / jerk), np.ones(3)]), axis=0)
    # legs: a stroke speed ≈ heave speed + 0.55 m · tilt rate; keep it within 0.8 · v_max
    leg = scale[2] * speed[2] + 0.55 * (scale[0] * speed[0] + scale[1] * speed[1])
    scale *= min(1.0, 0.8 * V_MAX / leg)
    return c * scale


def responses(fmu: str | Path, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The FMU's outputs at the knots for control points ``c``, and its as-built home
    strokes."""
    run = run_motion_system(fmu, spline.evaluate(c))
    at = slice(0, None, spline.SUBSAMPLES)
    home = run.strokes[0].copy()
    y = np.column_stack([run.pose[at], run.strokes[at] - home])
    return y, home


def markov_parameters(v: np.ndarray, y: np.ndarray, taps: int = FIR_TAPS, smoothing: float = SMOOTHING,
                      decay: float = DECAY_TAPS) -> np.ndarray:
    """h[0..taps-1] (taps, outputs, inputs) of y_k = Σ_j h_j v_{k-j}, regularised least squares.

    Why regularised: the excitation must stay inside the shaper's jerk limit, so it holds
    almost nothing near the Nyquist frequency, and plain least squares fills that gap with
    taps alternating in sign (measured: ±4 on a unit DC gain), from which ERA realises
    unstable models. The penalty is on the taps' first differences, growing as e^{j/decay}
    with the lag (a "tuned/correlated"-kernel prior: a smooth impulse response that dies
    out), scaled by ``smoothing`` times the mean regressor energy."""
    n, m = v.shape
    phi = np.zeros((n, taps * m))
    for j in range(taps):
        phi[j:, j * m:(j + 1) * m] = v[:n - j]
    gram = phi.T @ phi
    diff = np.kron((np.eye(taps) - np.eye(taps, k=-1))[1:], np.eye(m))
    weight = np.sqrt(np.kron(np.exp(np.arange(taps) / decay), np.ones(m)))
    penalty = (diff.T @ diff) * np.outer(weight, weight)
    theta = np.linalg.solve(gram + smoothing * np.trace(gram) / len(gram) * penalty, phi.T @ y)
    return theta.reshape(taps, m, y.shape[1]).transpose(0, 2, 1)


def era(h: np.ndarray, order: int) -> tuple[np.ndarray, ...]:
    """A, B, C, D of ``order`` states from Markov parameters h (taps, p, m); D = h[0]."""
    taps, p, m = h.shape
    rows = (taps - 1) // 2
    cols = taps - 1 - rows
    H0 = np.block([[h[1 + i + j] for j in range(cols)] for i in range(rows)])
    H1 = np.block([[h[2 + i + j] for j in range(cols)] for i in range(rows)])
    U, s, Vt = np.linalg.svd(H0, full_matrices=False)
    U, s, Vt = U[:, :order], s[:order], Vt[:order]
    root = np.sqrt(s)
    A = (U / root).T @ H1 @ (Vt.T / root)
    B = (root[:, None] * Vt)[:, :m]
    C = (U * root)[:p, :]
    return A, B, C, h[0].copy(), s


def real_modal(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, ...]:
    """The same system in real modal coordinates: A block diagonal (1×1 for a real pole, 2×2
    for a complex pair). Why: ERA's A is dense (n² nonzeros per time step in the program);
    block diagonal it has about 2n, which keeps the convex program's KKT system sparse."""
    poles, V = np.linalg.eig(A)
    order = np.argsort(-np.abs(poles))
    poles, V = poles[order], V[:, order]
    cols, done = [], np.zeros(len(poles), dtype=bool)
    for i, p in enumerate(poles):
        if done[i]:
            continue
        done[i] = True
        if abs(p.imag) < 1e-12:
            cols.append(V[:, i].real[:, None])
        else:
            j = next(k for k in range(len(poles)) if not done[k] and abs(poles[k] - p.conj()) < 1e-9)
            done[j] = True
            cols.append(np.column_stack([V[:, i].real, V[:, i].imag]))
    T = np.hstack(cols)
    Ti = np.linalg.inv(T)
    Am = Ti @ A @ T
    Am[np.abs(Am) < 1e-12 * np.abs(Am).max()] = 0.0
    return Am, Ti @ B, C @ T


def nrmse(model_y: np.ndarray, true_y: np.ndarray) -> dict[str, float]:
    """Per output: RMS(model − FMU) / RMS(FMU)."""
    err = np.sqrt(np.mean((model_y - true_y) ** 2, axis=0))
    scale = np.sqrt(np.mean(true_y ** 2, axis=0))
    return {name: float(e / s) for name, e, s in zip(OUTPUTS, err, scale)}


def file_digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def settings_key(fmu: str | Path, order: int, taps: int, seed: int) -> str:
    settings = {"fmu": file_digest(fmu), "order": order, "taps": taps, "seed": seed, "train": TRAIN_SECONDS,
                "check": CHECK_SECONDS, "smoothing": SMOOTHING, "decay": DECAY_TAPS, "slow": SLOW, "fast": FAST, "share": EXCITATION_SHARE, "version": METHOD_VERSION}
    return hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:20]


def default_cache_dir() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "platform-cosim" / "cueing-bound"


def identify(fmu: str | Path, order: int = ORDER, taps: int = FIR_TAPS, seed: int = 1,
             cache_dir: str | Path | None = None, log=print) -> LinearModel:
    """The identified model of ``fmu``, from the cache if the same FMU and settings were
    identified before (``cache_dir``; default ``$XDG_CACHE_HOME/platform-cosim/cueing-bound``)."""
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = cache / f"model-{settings_key(fmu, order, taps, seed)}.npz"
    if path.is_file():
        with np.load(path) as z:
            return LinearModel(z["A"], z["B"], z["C"], z["D"], z["home"], fit=json.loads(str(z["fit"])),
                               singular_values=z["s"])
    log(f"identifying {fmu} (ERA, up to {order} states; cached in {path})")
    c_train = excitation(TRAIN_SECONDS, seed)
    y_train, home = responses(fmu, c_train)
    h = markov_parameters(c_train[2:-1], y_train, taps)
    c_check = excitation(CHECK_SECONDS, seed + 1000)
    y_check, _ = responses(fmu, c_check)
    tried = {}
    model = None
    for n in [o for o in ORDERS if o <= order] or [order]:
        A, B, C, D, s = era(h, n)
        A, B, C = real_modal(A, B, C)
        radius = float(np.max(np.abs(np.linalg.eigvals(A))))
        if radius >= 1.0:
            tried[n] = f"unstable (spectral radius {radius:.4f})"
            continue
        candidate = LinearModel(A, B, C, D, home, singular_values=s)
        check = nrmse(candidate.respond(c_check), y_check)
        if max(check.values()) > FIT_TOLERANCE:
            tried[n] = f"check NRMSE {max(check.values()):.3f}"
            continue
        candidate.fit = {"order": n, "train": nrmse(candidate.respond(c_train), y_train), "check": check,
                         "spectral_radius": radius, "rejected": tried}
        model = candidate
        break
    if model is None:
        raise RuntimeError(f"no stable model fits {fmu}: {tried}")
    cache.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, A=model.A, B=model.B, C=model.C, D=model.D, home=home, s=model.singular_values,
             fit=json.dumps(model.fit))
    os.replace(tmp, path)
    return model
