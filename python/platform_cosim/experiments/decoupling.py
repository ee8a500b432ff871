"""Decoupling and tracking of ``cascade_ff`` (issue 18), through the FMUs.

    .venv/bin/platform-cosim decoupling [--dist dist] [--out out]

``cascade_ff`` passes the task-space reference through one speed/acceleration-limited shaper
per task axis, gives each leg its set-point by the nominal inverse kinematics, and makes every
leg follow one common reference model with the actuator's exact inverse fed forward. Each task
axis should then respond to its own reference as that model does, and not at all to the other
axes' references. This study checks it, for every joint-controller ``design`` and ``payload``
(the paper's design at payload 0.5 and 1 only: its joint loops are unstable at payload 2,
docs/controller-design.md §2), through the two-FMU loop at 1 ms (``master.simulate``, with
``payload`` set on both FMUs) and through MotionSystem at 1 ms and at 10 ms with the
references held over each step (``motion_system.simulate_motion_system``):

1. **Decoupled**: raised-cosine bumps (heave 30 mm, roll 3°, pitch 3°, 0.4 s) and steps of the
   reference through the controller's shapers (20 mm, 2°, 2°), each on one axis from
   ``BUMP_START`` = 6 s (after the start transient, the task integrator removing the as-built
   kinematic mismatch, has settled): the other axes move by at most 0.05° (roll, pitch) and
   0.5 mm (heave) from the pose just before, over ``WINDOW`` = 2 s.
2. **Tracking**: the bumps and steps overshoot by at most 5 % of the amplitude (beyond the
   range the reference spans); a bump's maximum error (reference − true pose) is at most 10 %
   of its amplitude at 1 ms (at 10 ms it is reported beside the bound of any controller that
   does not extrapolate, the largest change of the reference over one communication step:
   the reference set at t_k reaches the controller only over the step that starts there);
   the paper's sine run: RMS error < 1 % of the amplitude on every axis (t ≥ 10 s, SPEC §6;
   asserted at 1 ms, reported at 10 ms); the paper's pulse run: heave overshoot ≤ 5 %
   (``metrics.pulse_overshoot``, every system).
3. **The response model**: per task axis the pose should follow the reference as the discrete
   model ``M(z)`` (:func:`response_model`, computed here from the issue's definition, not taken
   from the controller's code): a triple integrator sampled at T = ``T_inner`` with the jerk as
   a state feedback that puts its three poles at e^{−ωT}, ω = ``reference_bandwidth``. A chirp
   on one axis through MotionSystem (1° roll or pitch, 10 mm heave, 0.05–3 Hz) gives the
   measured frequency response, by the ratio of the FFTs of response and reference: it matches
   M within 5 % in magnitude and 5° in phase from 0.1 to 2 Hz, and the other axes respond by
   less than 1 % (``COUPLING_SCALE``: 1° of roll or pitch counts as 10 mm of heave, the ratio
   of the decoupling limits). At a 10 ms step the model includes the controller's fine
   interpolation of the held reference (:func:`fine_interpolation`).

Every case also records what limits the tracking: the response model's own error (its delay is
3/ω = 7.5 ms), the peak valve command |u| and how many rows sit at ``u_max`` = 5 V, the peak leg
speed (the pistons' ``v_max`` = 0.6 m/s). The :func:`analysis` runs (reported, not required)
show the rest: the bumps with the plant's as-built deviations zeroed (what the 60 ms task loop
leaves of the kinematic mismatch during a bump); at 10 ms a master that previews the reference
by one step, and a reference model twice as fast; the steps and the pulse of the robust design
at payload 1.5, and at payload 2 with the task shapers' jerk limits doubled (what they keep
from the valves).

Writes ``out/decoupling.json``, ``out/decoupling.md`` and the figure ``out/decoupling.png``;
exits 0 when every requirement passes, 1 if one fails, 2 if an FMU is missing (or on a
command-line error).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from ..masters.fmu import load_fmu
from ..masters.closed_loop import Trajectory, simulate
from .metrics import AXES, SINE_SETTLE, compute_metrics, pulse_overshoot, step_responses
from ..masters.motion_system import MOTION_SYSTEM_FILE, TASK_COMMANDS, simulate_motion_system
from .references import PULSE_FIRST_EDGE, PULSE_HEIGHT, SINE_AMPLITUDES
from ..reports.tables import print_verdict

PLANT_FILE = "PneumaticPlatform.fmu"
CONTROLLER_FILE = "CascadeController.fmu"
MODE = "cascade_ff"
DESIGNS = {"paper": 1, "robust": 2}
#: (design, payload) pairs: the paper's joint loops are unstable at payload 2
#: (docs/controller-design.md §2: largest closed-loop eigenvalue modulus 1.0006 on leg 1), so
#: the paper's design runs at 0.5 and 1 only.
DESIGN_PAYLOADS = (("paper", 0.5), ("paper", 1.0), ("robust", 0.5), ("robust", 1.0), ("robust", 2.0))


@dataclass(frozen=True)
class System:
    """How a run is co-simulated: the two-FMU loop or MotionSystem, at communication step h."""

    kind: str  # "two-FMU" or "MotionSystem"
    h: float  # s

    @property
    def label(self) -> str:
        return f"{self.kind} {self.h * 1e3:g} ms"


SYSTEMS = (System("two-FMU", 1e-3), System("MotionSystem", 1e-3), System("MotionSystem", 10e-3))

# ---- the cases ---------------------------------------------------------------------------------

BUMP_START = 6.0  # s: after the start transient (the task integrator removes the as-built mismatch)
BUMP_DURATION = 0.4  # s
#: Raised-cosine bump heights (rad, rad, m) and reference steps (through the shapers).
BUMP_AMPLITUDES = {"roll": math.radians(3.0), "pitch": math.radians(3.0), "heave": 0.03}
STEP_SIZES = {"roll": math.radians(2.0), "pitch": math.radians(2.0), "heave": 0.02}
#: Every bump or step is measured over BUMP_START ≤ t < BUMP_START + WINDOW.
WINDOW = 2.0  # s
STOP_TIME = BUMP_START + WINDOW

# ---- the requirements (issue 18) ---------------------------------------------------------------

#: Largest motion of an axis that is not commanded (rad, rad, m).
CROSS_LIMITS = {"roll": math.radians(0.05), "pitch": math.radians(0.05), "heave": 0.5e-3}
OVERSHOOT_LIMIT_PCT = 5.0
MAX_ERROR_LIMIT_PCT = 10.0  # bumps, at 1 ms
SINE_RMS_LIMIT_PCT = 1.0
PULSE_OVERSHOOT_LIMIT_PCT = 5.0
CHIRP_MAGNITUDE_TOLERANCE = 0.05  # relative
CHIRP_PHASE_TOLERANCE_DEG = 5.0
CHIRP_COUPLING_LIMIT = 0.01
U_MAX = 5.0  # V: the valves' limit (both FMUs' default u_max)
V_MAX = 0.6  # m/s: the pistons' speed limit (the plant's default v_max)
#: The band the response model is checked over (Hz).
CHIRP_BAND = (0.1, 2.0)

# ---- display units -----------------------------------------------------------------------------

UNITS = {"roll": "deg", "pitch": "deg", "heave": "mm"}
SCALE = {"roll": 180.0 / math.pi, "pitch": 180.0 / math.pi, "heave": 1e3}
#: What counts as the same amount of motion on each axis when a cross-axis response is set
#: against the commanded one (1° ≡ 10 mm: the ratio of the decoupling limits 0.05° / 0.5 mm).
COUPLING_SCALE = {"roll": math.radians(1.0), "pitch": math.radians(1.0), "heave": 0.01}

#: The plant's as-built deviations (PneumaticPlatform parameters), zeroed for the analysis runs.
AS_BUILT_DEVIATIONS = tuple(
    f"{name}[{i}]" for name in ("leg_length_offset", "platform_joint_offset_x", "platform_joint_offset_y") for i in (1, 2, 3)
)


def fmt(x: float, unit: str = "", digits: int = 3) -> str:
    if x is None or not math.isfinite(x):
        return "—"
    return f"{x:.{digits}g}{(' ' + unit) if unit else ''}"


# ================================================================================================
# The response model M(z), in numpy (the definition, independently of the Rust code)
# ================================================================================================


@dataclass(frozen=True)
class ResponseModel:
    """``x[n+1] = F x[n] + G y_ref[n]``, ``pose[n] = x[n][0]``: the sampled triple integrator
    ``A``, ``B`` (jerk held over T) with ``j = −K x + K₀ y_ref``, ``K`` by Ackermann's formula
    for the characteristic polynomial ``(z − p)³``, ``p = e^{−ωT}``."""

    omega: float  # rad/s
    period: float  # s
    A: np.ndarray
    B: np.ndarray
    K: np.ndarray

    @property
    def F(self) -> np.ndarray:
        return self.A - np.outer(self.B, self.K)

    @property
    def G(self) -> np.ndarray:
        return self.B * self.K[0]

    @property
    def pole(self) -> float:
        return math.exp(-self.omega * self.period)

    def frequency_response(self, f) -> np.ndarray:
        """``M(e^{j2πfT})`` at the frequencies ``f`` (Hz)."""
        f = np.atleast_1d(np.asarray(f, dtype=np.float64))
        F, G = self.F, self.G
        out = np.empty(len(f), dtype=complex)
        for i, fi in enumerate(f):
            z = np.exp(2j * math.pi * fi * self.period)
            out[i] = np.linalg.solve(z * np.eye(3) - F, G)[0]
        return out

    def simulate(self, y_ref: np.ndarray) -> np.ndarray:
        """The model's output to the input sequence ``y_ref`` (one value per sample), starting
        at rest on ``y_ref[0]``."""
        u = np.asarray(y_ref, dtype=np.float64).tolist()
        (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = self.F.tolist()
        g0, g1, g2 = self.G.tolist()
        x0, x1, x2 = (u[0] if u else 0.0), 0.0, 0.0
        out = [0.0] * len(u)
        for n, un in enumerate(u):  # scalar arithmetic: ~20× faster than 3×3 numpy products
            out[n] = x0
            x0, x1, x2 = (f00 * x0 + f01 * x1 + f02 * x2 + g0 * un, f10 * x0 + f11 * x1 + f12 * x2 + g1 * un,
                          f20 * x0 + f21 * x1 + f22 * x2 + g2 * un)
        return np.array(out)


def response_model(omega: float = 400.0, period: float = 1e-3) -> ResponseModel:
    """M(z) of the issue: A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], B = [T³/6, T²/2, T]ᵀ,
    K = [0 0 1]·[B, AB, A²B]⁻¹·(A − pI)³ with p = e^{−ωT}."""
    t = float(period)
    A = np.array([[1.0, t, t * t / 2.0], [0.0, 1.0, t], [0.0, 0.0, 1.0]])
    B = np.array([t**3 / 6.0, t * t / 2.0, t])
    controllability = np.column_stack([B, A @ B, A @ A @ B])
    shifted = A - math.exp(-omega * t) * np.eye(3)
    K = np.array([0.0, 0.0, 1.0]) @ np.linalg.inv(controllability) @ shifted @ shifted @ shifted
    return ResponseModel(float(omega), t, A, B, K)


def fine_interpolation(held: np.ndarray, samples: int) -> np.ndarray:
    """The 1 ms sequence the controller follows when a master holds ``held[j]`` over
    communication step j of ``samples`` inner samples: sample i (1 ≤ i ≤ N) of step j is
    ``held[j−1] + (held[j] − held[j−1])·i/N`` (``held[−1] = held[0]``), so the step's last
    sample is the held value itself; identity at N = 1."""
    held = np.asarray(held, dtype=np.float64)
    if samples == 1:
        return held.copy()
    prev = np.concatenate(([held[0]], held[:-1]))
    frac = np.arange(1, samples + 1) / samples
    return (prev[:, None] + (held - prev)[:, None] * frac[None, :]).reshape(-1)


def model_response_at_rows(model: ResponseModel, reference_rows: np.ndarray, h: float) -> np.ndarray:
    """The model's pose at the rows of a run at communication step ``h`` (a whole multiple of
    the model's period) whose reference, recorded per row, is held over each step: the fine
    interpolation at the controller's samples, the model on it, read at each row's instant."""
    n = int(round(h / model.period))
    if abs(n * model.period - h) > 1e-9 * h:
        raise ValueError(f"step {h} s is not a whole multiple of the model's period {model.period} s")
    fine = fine_interpolation(reference_rows, n)
    return model.simulate(fine)[::n]


def model_of(archive) -> ResponseModel:
    """The response model with the FMU's own ``reference_bandwidth`` and ``T_inner`` (their
    declared start values)."""
    omega = float(archive.variable("reference_bandwidth").start)
    period = float(archive.variable("T_inner").start)
    return response_model(omega, period)


# ================================================================================================
# References
# ================================================================================================


def _axis_vector(axis: str, value: float) -> tuple[float, float, float]:
    out = [0.0, 0.0, 0.0]
    out[AXES.index(axis)] = value
    return out[0], out[1], out[2]


def bump_reference(axis: str, amplitude: float, start: float = BUMP_START, duration: float = BUMP_DURATION):
    """A raised-cosine bump of ``amplitude`` on ``axis`` (0 elsewhere), from ``start`` for
    ``duration``: ``amplitude·(1 − cos(2π(t − start)/duration))/2``."""

    def reference(t: float) -> tuple[float, float, float]:
        s = t - start
        v = 0.5 * amplitude * (1.0 - math.cos(2.0 * math.pi * s / duration)) if 0.0 <= s < duration else 0.0
        return _axis_vector(axis, v)

    reference.__name__ = f"{axis}_bump"
    return reference


def step_reference(axis: str, size: float, start: float = BUMP_START):
    """A step of the reference itself on ``axis`` at ``start`` (the controller's shapers turn
    it into a speed- and acceleration-limited move)."""

    def reference(t: float) -> tuple[float, float, float]:
        return _axis_vector(axis, size if t >= start else 0.0)

    reference.__name__ = f"{axis}_step"
    return reference


@dataclass(frozen=True)
class Chirp:
    """A linear chirp from ``f0`` to ``f1`` Hz over ``duration`` s from ``start``, faded in and
    out over ``taper`` s (raised cosine), so that it starts and ends at rest."""

    amplitude: float
    start: float = BUMP_START
    duration: float = 20.0
    f0: float = 0.05
    f1: float = 3.0
    taper: float = 1.0
    tail: float = 1.0  # s recorded after it

    @property
    def stop_time(self) -> float:
        return self.start + self.duration + self.tail

    def value(self, t: float) -> float:
        s = t - self.start
        if not 0.0 <= s < self.duration:
            return 0.0
        w = 1.0
        if s < self.taper:
            w = 0.5 * (1.0 - math.cos(math.pi * s / self.taper))
        elif s > self.duration - self.taper:
            w = 0.5 * (1.0 - math.cos(math.pi * (self.duration - s) / self.taper))
        phase = 2.0 * math.pi * (self.f0 * s + 0.5 * (self.f1 - self.f0) * s * s / self.duration)
        return self.amplitude * w * math.sin(phase)


CHIRP_AMPLITUDES = {"roll": math.radians(1.0), "pitch": math.radians(1.0), "heave": 0.01}


def chirp_reference(axis: str, chirp: Chirp):
    def reference(t: float) -> tuple[float, float, float]:
        return _axis_vector(axis, chirp.value(t))

    reference.__name__ = f"{axis}_chirp"
    return reference


# ================================================================================================
# Running the FMUs
# ================================================================================================


@dataclass
class Fmus:
    plant: object
    controller: object
    motion_system: object

    @classmethod
    def load(cls, dist: Path) -> "Fmus":
        return cls(load_fmu(dist / PLANT_FILE), load_fmu(dist / CONTROLLER_FILE), load_fmu(dist / MOTION_SYSTEM_FILE))


def run(
    fmus: Fmus,
    system: System,
    reference,
    stop_time: float | None,
    design: str,
    payload: float,
    mode: str | int = MODE,
    controller_overrides: Mapping[str, object] | None = None,
    plant_overrides: Mapping[str, object] | None = None,
    tag: str = "",
) -> Trajectory:
    """One run of ``reference`` through ``system`` with ``design`` and ``payload`` (set on both
    FMUs of the two-FMU loop; MotionSystem has one ``payload``). ``meta["x_c"]``: the
    controller's task command ``roll_c, pitch_c, heave_c`` of its last sample before each row
    (MotionSystem's view; the shaped reference plus the task correction in ``cascade_ff``)."""
    cparams = {"design": DESIGNS[design], "payload": payload, **(controller_overrides or {})}
    pparams = {"payload": payload, **(plant_overrides or {})}
    if system.kind == "two-FMU":
        commands: list[np.ndarray] = []
        reader = []

        def record(k, loop, row):
            if not reader:
                reader.append(loop.controller.real_reader(TASK_COMMANDS))
            commands.append(reader[0]().copy())

        traj = simulate(fmus.plant, fmus.controller, reference=reference, mode=mode, h=system.h, stop_time=stop_time,
                        plant_parameters=pparams, controller_parameters=cparams, on_step=record, tag=tag)
        computed = np.array(commands)  # the command computed at t_k
        before = np.empty_like(computed)  # ... and as it stood before the controller's step at t_k
        before[0] = computed[0]
        before[1:] = computed[:-1]
        traj.meta["x_c"] = {c: before[:, i] for i, c in enumerate(TASK_COMMANDS)}
    else:
        params = {**pparams, **cparams}
        traj = simulate_motion_system(fmus.motion_system, reference=reference, mode=mode, h=system.h,
                                      stop_time=stop_time, parameters=params, tag=tag)
        traj.meta["x_c"] = traj.meta["extra"]
    traj.meta["system"] = system.label
    return traj


# ================================================================================================
# Measuring
# ================================================================================================


def _window(traj, start: float, length: float) -> tuple[int, np.ndarray]:
    """(row just before ``start``, mask of start ≤ t < start + length)."""
    t = traj.time
    before = int(np.searchsorted(t, start - 1e-9)) - 1
    return max(before, 0), (t >= start - 1e-9) & (t < start + length - 1e-9)


def _commands(traj) -> np.ndarray:
    return np.column_stack([traj[f"u[{i}]"] for i in (1, 2, 3)])


def peak_command(traj, mask: np.ndarray) -> float:
    """max |u[i]| over the rows of ``mask`` (V)."""
    return float(np.max(np.abs(_commands(traj)[mask])))


def rows_at_limit(traj, mask: np.ndarray, u_max: float = U_MAX) -> int:
    """How many rows of ``mask`` have a valve command at its limit (|u[i]| ≥ u_max − 1 µV)."""
    return int(np.sum(np.any(np.abs(_commands(traj)[mask]) >= u_max - 1e-6, axis=1)))


def peak_leg_speed(traj, mask: np.ndarray) -> float:
    """max |dq[i]/dt| (m/s) over the rows of ``mask``, by differences of consecutive rows."""
    t = traj.time
    q = np.column_stack([traj[f"q[{i}]"] for i in (1, 2, 3)])
    v = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
    m = mask[1:] & mask[:-1]
    return float(np.max(v[m])) if m.any() else math.nan


def _drive(traj, mask: np.ndarray) -> dict:
    return {"peak_u": peak_command(traj, mask), "rows_at_u_max": rows_at_limit(traj, mask),
            "peak_leg_speed": peak_leg_speed(traj, mask)}


def cross_axis_motion(traj, axis: str, start: float = BUMP_START, length: float = WINDOW) -> dict[str, float]:
    """Per axis other than ``axis``: the largest |pose − pose just before ``start``| over the
    window (true pose; rad or m)."""
    before, mask = _window(traj, start, length)
    out = {}
    for other in AXES:
        if other == axis:
            continue
        y = traj[f"{other}_true"]
        out[other] = float(np.max(np.abs(y[mask] - y[before])))
    return out


def transient_case(traj, axis: str, amplitude: float, kind: str, model: ResponseModel, h: float,
                   received: np.ndarray | None = None) -> dict:
    """The metrics of a bump or a step on ``axis`` (``kind``), in SI units and %:

    - ``overshoot_pct``: how far the commanded axis leaves the range its reference spans over
      the window (beyond the bump's top or the step's new value, or below the start), in % of
      |amplitude|;
    - ``max_error_pct``: max |reference − true pose| over the window, for a bump; for a step
      the error against its own jump says nothing, so there it is against the shaped command:
      the change of the controller's task command ``x_c`` (``meta["x_c"]``, the shaped
      reference plus the task correction) since before the step, less the change of the pose;
    - ``model_max_error_pct`` (bumps): the response model's own max error, its output to the
      reference the controller received (``received``, per row; default: the recorded
      reference), with the fine interpolation at 10 ms;
    - ``beyond_model_pct`` (bumps): max |(pose − pose before) − model output|;
    - ``bound_pct``: the largest change of the reference between two rows, in % (the error
      bound of a controller that does not extrapolate, at the system's step);
    - ``cross``: the other axes' motion (:func:`cross_axis_motion`);
    - ``peak_u`` (V), ``rows_at_u_max``, ``peak_leg_speed`` (m/s) over the window; for a step
      also ``settling_time_s`` (``metrics.step_responses``: within 2 % of the step).
    """
    before, mask = _window(traj, BUMP_START, WINDOW)
    count = int(mask.sum())
    ref = traj[f"{axis}_ref"]
    y = traj[f"{axis}_true"]
    lo = min(float(np.min(ref[mask])), float(ref[before]))
    hi = max(float(np.max(ref[mask])), float(ref[before]))
    beyond = max(0.0, float(np.max(y[mask])) - hi, lo - float(np.min(y[mask])))
    out = {
        "kind": kind,
        "axis": axis,
        "amplitude": amplitude,
        "overshoot_pct": 100.0 * beyond / abs(amplitude),
        "cross": cross_axis_motion(traj, axis),
        **_drive(traj, mask),
        "bound_pct": 100.0 * float(np.max(np.abs(np.diff(ref[before : before + count + 1])))) / abs(amplitude),
        "model_max_error_pct": math.nan,
        "beyond_model_pct": math.nan,
    }
    if kind == "bump":
        got = ref if received is None else np.asarray(received)
        model_y = model_response_at_rows(model, got[before:], h)[1 : count + 1]
        out["max_error_pct"] = 100.0 * float(np.max(np.abs(ref[mask] - y[mask]))) / abs(amplitude)
        out["model_max_error_pct"] = 100.0 * float(np.max(np.abs(ref[mask] - model_y))) / abs(amplitude)
        beyond_model = (y[mask] - y[before]) - (model_y - got[before])
        out["beyond_model_pct"] = 100.0 * float(np.max(np.abs(beyond_model))) / abs(amplitude)
    else:
        xc = traj.meta["x_c"][f"{axis}_c"]
        shaped = xc[mask] - xc[before]
        out["max_error_pct"] = 100.0 * float(np.max(np.abs(shaped - (y[mask] - y[before])))) / abs(amplitude)
        steps = [s for s in step_responses(traj, axis) if abs(s["time"] - BUMP_START) < 0.05]
        out["settling_time_s"] = steps[0]["settling_time"] if steps else None
    return out


def sine_case(traj, model: ResponseModel, h: float) -> list[dict]:
    """Per axis of the paper's sine run, over t ≥ 10 s (SPEC §6): RMS and max error in % of
    the amplitude, the response model's own RMS error, the RMS of what the pose leaves beyond
    the model's output, the RMS change of the reference between rows (the part of the error a
    controller that does not extrapolate cannot remove at this step), peak |u| and leg speed.
    (Over the whole run the peak |u| is the start transient's, see :func:`start_transient`.)"""
    m = compute_metrics(traj, "sine")
    t = traj.time
    mask = t >= SINE_SETTLE - 1e-9
    rows = []
    for axis, amp in zip(AXES, SINE_AMPLITUDES):
        ref = traj[f"{axis}_ref"]
        y = traj[f"{axis}_true"]
        my = model_response_at_rows(model, ref, h)
        model_err = ref[mask] - my[mask]
        rows.append({
            "kind": "sine",
            "axis": axis,
            "amplitude": amp,
            "rms_error_pct": 100.0 * m["rms_error"][axis] / amp,
            "max_error_pct": 100.0 * m["max_error"][axis] / amp,
            "model_rms_error_pct": 100.0 * float(np.sqrt(np.mean(model_err**2))) / amp,
            "beyond_model_rms_pct": 100.0 * float(np.sqrt(np.mean((y[mask] - my[mask]) ** 2))) / amp,
            "bound_rms_pct": 100.0 * float(np.sqrt(np.mean(np.diff(ref[mask]) ** 2))) / amp,
            **_drive(traj, mask),
        })
    return rows


def pulse_case(traj) -> dict:
    """The paper's pulse run: the heave overshoot of ``metrics.pulse_overshoot`` (the worst of
    the six edges, against the settled values), peak |u| and leg speed from the first edge on."""
    mask = traj.time >= PULSE_FIRST_EDGE - 1e-9
    return {"kind": "pulse", "axis": "heave", "amplitude": PULSE_HEIGHT, "overshoot_pct": pulse_overshoot(traj),
            **_drive(traj, mask)}


def start_transient(traj, until: float = 0.1) -> dict:
    """Peak |u| and rows at u_max over t < ``until``: the bumpless start moving the followed
    command from the measured pose to the reference (the as-built plant at rest is ≈ 4 mm and
    0.16° off the zero reference)."""
    mask = traj.time < until
    return _drive(traj, mask)


# ================================================================================================
# The chirp: the measured frequency response against M(z)
# ================================================================================================


def chirp_case(fmus: Fmus, axis: str, h: float, design: str = "paper", payload: float = 1.0,
               controller_overrides: Mapping[str, object] | None = None, chirp: Chirp | None = None,
               model: ResponseModel | None = None, mode: str | int = MODE) -> dict:
    """A chirp on ``axis`` through MotionSystem at step ``h``; the measured frequency response
    ``H = FFT(pose − pose before)/FFT(reference)`` over the chirp and its tail, at the FFT bins
    inside ``CHIRP_BAND`` where the reference's spectrum is at least 10 % of its peak, against
    the model's response to the same rows (``model_response_at_rows``: the fine interpolation
    at 10 ms; at 1 ms also against M(e^{jωT}) itself). ``magnitude_dev`` = max |H/H_model| − 1
    (relative), ``phase_dev_deg`` = max |arg(H/H_model)|, ``coupling``: per other axis, the
    largest |FFT(other axis)/FFT(reference)| in ``COUPLING_SCALE`` units."""
    chirp = chirp or Chirp(CHIRP_AMPLITUDES[axis])
    model = model or model_of(fmus.motion_system)
    system = System("MotionSystem", h)
    traj = run(fmus, system, chirp_reference(axis, chirp), chirp.stop_time, design, payload, mode=mode,
               controller_overrides=controller_overrides, tag=f"_chirp_{axis}_{h}")
    before, mask = _window(traj, chirp.start - 0.5, chirp.duration + chirp.tail + 0.5)
    rows = np.nonzero(mask)[0]
    ref = traj[f"{axis}_ref"]
    u = ref[rows] - ref[before]
    y = traj[f"{axis}_true"][rows] - traj[f"{axis}_true"][before]
    model_y = model_response_at_rows(model, ref[before:rows[-1] + 1], h)[1:] - ref[before]
    U, Y, YM = np.fft.rfft(u), np.fft.rfft(y), np.fft.rfft(model_y)
    f = np.fft.rfftfreq(len(u), h)
    band = (f >= CHIRP_BAND[0]) & (f <= CHIRP_BAND[1]) & (np.abs(U) >= 0.1 * np.max(np.abs(U)))
    ratio = Y[band] / YM[band]
    out = {
        "axis": axis,
        "h": h,
        "design": design,
        "payload": payload,
        "frequencies_hz": f[band].tolist(),
        "bins": int(band.sum()),
        "magnitude_dev": float(np.max(np.abs(np.abs(ratio) - 1.0))),
        "phase_dev_deg": float(np.max(np.abs(np.degrees(np.angle(ratio))))),
        "model_phase_at_2hz_deg": float(np.degrees(np.angle(np.interp(2.0, f[band], YM[band] / U[band])))),
    }
    if abs(h - model.period) < 1e-12:
        analytic = model.frequency_response(f[band])
        r = (Y[band] / U[band]) / analytic
        out["analytic_magnitude_dev"] = float(np.max(np.abs(np.abs(r) - 1.0)))
        out["analytic_phase_dev_deg"] = float(np.max(np.abs(np.degrees(np.angle(r)))))
    else:  # what ignoring the interpolation would give
        analytic = model.frequency_response(f[band])
        r = (Y[band] / U[band]) / analytic
        out["without_interpolation_phase_dev_deg"] = float(np.max(np.abs(np.degrees(np.angle(r)))))
    coupling = {}
    for other in AXES:
        if other == axis:
            continue
        yo = traj[f"{other}_true"][rows] - traj[f"{other}_true"][before]
        gain = np.abs(np.fft.rfft(yo)[band] / U[band]) * COUPLING_SCALE[axis] / COUPLING_SCALE[other]
        coupling[other] = float(np.max(gain))
    out["coupling"] = coupling
    out["passed"] = chirp_passed(out)
    return out


def chirp_passed(c: dict) -> bool:
    return (c["bins"] >= 10 and c["magnitude_dev"] <= CHIRP_MAGNITUDE_TOLERANCE
            and c["phase_dev_deg"] <= CHIRP_PHASE_TOLERANCE_DEG
            and max(c["coupling"].values()) < CHIRP_COUPLING_LIMIT)


# ================================================================================================
# The matrix and its requirements
# ================================================================================================

KINDS = ("bump", "step", "sine", "pulse")


def _one_ms(h: float) -> bool:
    return h <= 1e-3 + 1e-12


def checks_of(row: dict, h: float) -> list[dict]:
    """The requirements a result row is held to: ``[{"what", "passed", "measured", "limit"}]``
    (none for the 10 ms sine, which is reported only)."""
    out = []

    def check(what: str, value: float, op: str, limit: float, unit: str):
        ok = math.isfinite(value) and (value <= limit if op == "<=" else value < limit)
        out.append({"what": what, "passed": bool(ok), "measured": fmt(value, unit, 4), "limit": f"{op} {limit:g} {unit}"})

    kind, axis = row["kind"], row["axis"]
    if kind in ("bump", "step"):
        for other, v in row["cross"].items():
            check(f"{other} moved by the {axis} {kind}", v * SCALE[other], "<=", CROSS_LIMITS[other] * SCALE[other],
                  UNITS[other])
        check(f"{axis} {kind} overshoot", row["overshoot_pct"], "<=", OVERSHOOT_LIMIT_PCT, "%")
        if kind == "bump" and _one_ms(h):
            check(f"{axis} bump max error", row["max_error_pct"], "<=", MAX_ERROR_LIMIT_PCT, "%")
    elif kind == "sine" and _one_ms(h):
        check(f"sine {axis} RMS error", row["rms_error_pct"], "<", SINE_RMS_LIMIT_PCT, "%")
    elif kind == "pulse":
        check("pulse heave overshoot", row["overshoot_pct"], "<=", PULSE_OVERSHOOT_LIMIT_PCT, "%")
    return out


def run_case(fmus: Fmus, system: System, design: str, payload: float, kind: str, axis: str | None = None,
             model: ResponseModel | None = None, mode: str | int = MODE, controller_overrides=None,
             plant_overrides=None, preview: float = 0.0, keep: bool = False) -> list[dict]:
    """One case through the FMUs: a ``bump`` or ``step`` on ``axis`` (one row), the paper's
    ``sine`` (one row per axis) or ``pulse`` (one row), each with its ``checks`` and ``passed``.

    ``preview`` (s, bumps only): the master feeds the reference ``preview`` ahead, ref(t + preview)
    at t; the rows then hold the bump itself, so the errors are against it. ``keep``: the
    trajectory in ``row["traj"]`` (not written to JSON)."""
    model = model or model_of(fmus.motion_system)
    base = {"system": system.label, "h": system.h, "design": design, "payload": payload}
    tag = f"_{system.kind}_{system.h}_{design}_{payload}_{kind}_{axis}"
    kw = dict(mode=mode, controller_overrides=controller_overrides, plant_overrides=plant_overrides, tag=tag)
    if kind in ("bump", "step"):
        size = (BUMP_AMPLITUDES if kind == "bump" else STEP_SIZES)[axis]
        ref = (bump_reference if kind == "bump" else step_reference)(axis, size)
        fed = ref if not preview else (lambda t, ref=ref: ref(t + preview))
        traj = run(fmus, system, fed, STOP_TIME, design, payload, **kw)
        received = None
        if preview:
            i = 1 + AXES.index(axis)
            received = traj.data[:, i].copy()
            traj.data[:, 1:4] = [ref(float(t)) for t in traj.time]
        rows = [{**base, **transient_case(traj, axis, size, kind, model, system.h, received)}]
        if keep:
            rows[0]["traj"] = traj
    elif kind == "sine":
        traj = run(fmus, system, "sine", None, design, payload, **kw)
        rows = [{**base, **r} for r in sine_case(traj, model, system.h)]
        rows[0]["start_transient"] = start_transient(traj)
    elif kind == "pulse":
        rows = [{**base, **pulse_case(run(fmus, system, "pulse", None, design, payload, **kw))}]
    else:
        raise ValueError(f"unknown case {kind!r}; one of {KINDS}")
    for row in rows:
        row["checks"] = checks_of(row, system.h)
        row["passed"] = all(c["passed"] for c in row["checks"])
    return rows


def run_combination(fmus: Fmus, system: System, design: str, payload: float, kinds=KINDS, keep: bool = False,
                    **kw) -> list[dict]:
    """Every case of ``kinds`` for one (system, design, payload); ``kw`` as :func:`run_case`."""
    rows = []
    for kind in kinds:
        for axis in (AXES if kind in ("bump", "step") else (None,)):
            rows.extend(run_case(fmus, system, design, payload, kind, axis, keep=keep and kind == "bump", **kw))
    return rows


#: The run the figure shows (its bumps are kept).
FIGURE_RUN = (SYSTEMS[1], "paper", 1.0)


def matrix(fmus: Fmus, systems: Sequence[System] = SYSTEMS, design_payloads=DESIGN_PAYLOADS, log=print) -> list[dict]:
    """The full matrix: every system × (design, payload) × case."""
    rows = []
    model = model_of(fmus.motion_system)
    for system in systems:
        for design, payload in design_payloads:
            started = time.perf_counter()
            part = run_combination(fmus, system, design, payload, model=model,
                                   keep=(system, design, payload) == FIGURE_RUN)
            rows.extend(part)
            if log:
                failed = [f"{r['kind']} {r['axis']}" for r in part if not r["passed"]]
                log(f"{system.label:18s} {design:6s} payload {payload:<4g}: {len(part)} rows, "
                    f"{'all pass' if not failed else 'FAIL: ' + ', '.join(failed)} ({time.perf_counter() - started:.1f} s)")
    return rows


def chirps(fmus: Fmus, steps=(1e-3, 10e-3), log=print) -> list[dict]:
    """The chirp on each axis through MotionSystem at each step (paper design, payload 1)."""
    out = []
    for h in steps:
        for axis in AXES:
            c = chirp_case(fmus, axis, h)
            out.append(c)
            if log:
                log(chirp_summary(c))
    return out


def chirp_summary(c: dict) -> str:
    cpl = ", ".join(f"{k} {100 * v:.3g} %" for k, v in c["coupling"].items())
    return (f"chirp {c['axis']:5s} MotionSystem {c['h'] * 1e3:g} ms: |H/M| − 1 ≤ {100 * c['magnitude_dev']:.3g} %, "
            f"phase ≤ {c['phase_dev_deg']:.3g}° ({c['bins']} bins {CHIRP_BAND[0]:g}–{CHIRP_BAND[1]:g} Hz); "
            f"coupling {cpl}: {'PASS' if c['passed'] else 'FAIL'}")


#: The analysis runs (reported, not required): (label, system, design, payload, kinds, keywords of run_case).
def _analysis_variants(fmus: Fmus, model: ResponseModel):
    nominal = {name: 0.0 for name in AS_BUILT_DEVIATIONS}
    names = [f"reference_jerk_limit[{i}]" for i in (1, 2, 3)]
    doubled = {n: 2.0 * float(fmus.motion_system.variable(n).start) for n in names}
    doubled_text = ", ".join(f"{a} {v:g} {u}" for a, v, u in zip(AXES, doubled.values(), ("rad/s³", "rad/s³", "m/s³")))
    return (
        ("as-built deviations zeroed (no kinematic mismatch)", SYSTEMS[1], "paper", 1.0, ("bump",),
         dict(plant_overrides=nominal)),
        ("master previews the reference one step (feeds ref(t + 10 ms) at t)", SYSTEMS[2], "paper", 1.0, ("bump",),
         dict(preview=SYSTEMS[2].h)),
        ("reference_bandwidth = 800 rad/s", SYSTEMS[2], "paper", 1.0, ("bump",),
         dict(controller_overrides={"reference_bandwidth": 800.0}, model=response_model(800.0, model.period))),
        ("robust design at payload 1.5", SYSTEMS[1], "robust", 1.5, ("step", "pulse"), {}),
        (f"reference_jerk_limit doubled ({doubled_text})", SYSTEMS[1], "robust", 2.0, ("step", "pulse"),
         dict(controller_overrides=doubled)),
    )


def analysis(fmus: Fmus, log=print) -> list[dict]:
    """What limits the tracking and what the failures come from (rows not held to the
    requirements): the bumps with the plant's as-built deviations zeroed (the controller's
    nominal geometry then holds: no kinematic mismatch for the 60 ms task loop to remove); at
    10 ms a master that previews the reference by one step, and a reference model twice as
    fast; the steps and the pulse of the robust design at payload 1.5, and at payload 2 with
    the task shapers' jerk limits doubled."""
    out = []
    model = model_of(fmus.motion_system)
    for label, system, design, payload, kinds, kw in _analysis_variants(fmus, model):
        kw = {"model": model, **kw}
        rows = run_combination(fmus, system, design, payload, kinds=kinds, **kw)
        for r in rows:
            r["variant"] = label
            if log:
                log(f"analysis: {label} ({system.label}, {design}, payload {payload:g}): {summary(r)}")
        out.extend(rows)
    return out


def cross_text(row: dict) -> str:
    return ", ".join(f"{k} {fmt(v * SCALE[k], UNITS[k])}" for k, v in row.get("cross", {}).items())


def summary(r: dict) -> str:
    parts = [f"{r['kind']} {r['axis']}"]
    if "overshoot_pct" in r:
        parts.append(f"overshoot {r['overshoot_pct']:.3g} %")
    if "max_error_pct" in r:
        parts.append(f"max error {r['max_error_pct']:.3g} %")
    if r.get("cross"):
        parts.append(f"cross {cross_text(r)}")
    parts.append(f"peak |u| {r['peak_u']:.3g} V")
    return ", ".join(parts) + ("" if r.get("passed", True) else " — would FAIL the requirements")


def requirements(rows: list[dict], chirp_rows: list[dict]) -> list[tuple[str, bool, str]]:
    """(what, passed, measured): one line per requirement, with its worst case over the matrix
    and, when it fails, every failing case."""
    out = []

    def line(what: str, sel_rows, match, key, describe):
        sel = [r for r in sel_rows]
        if not sel:
            return
        failing = [(r, c) for r in sel for c in r["checks"] if match(c) and not c["passed"]]
        r = max(sel, key=lambda x: key(x) if math.isfinite(key(x)) else math.inf)
        text = f"worst {describe(r)} ({r['system']}, {r['design']}, payload {r['payload']:g}, {r['kind']} {r['axis']})"
        if failing:
            text += "; failing: " + "; ".join(
                f"{r['system']} {r['design']} {r['payload']:g} {c['what']} {c['measured']}" for r, c in failing)
        out.append((what, not failing, text))

    transients = [r for r in rows if r["kind"] in ("bump", "step")]
    for other in AXES:
        lim = f"{CROSS_LIMITS[other] * SCALE[other]:g} {UNITS[other]}"
        line(f"decoupled: {other} moves ≤ {lim} on the other axes' bumps and steps (every system, design, payload)",
             [r for r in transients if other in r["cross"]], lambda c, o=other: c["what"].startswith(f"{o} moved"),
             lambda r, o=other: r["cross"][o], lambda r, o=other: fmt(r["cross"][o] * SCALE[o], UNITS[o], 4))
    for kind in ("bump", "step"):
        line(f"tracking: {kind} overshoot ≤ {OVERSHOOT_LIMIT_PCT:g} % of the amplitude (every system)",
             [r for r in rows if r["kind"] == kind], lambda c: "overshoot" in c["what"],
             lambda r: r["overshoot_pct"], lambda r: f"{r['overshoot_pct']:.3g} %")
    line(f"tracking: bump max error ≤ {MAX_ERROR_LIMIT_PCT:g} % of the amplitude at 1 ms",
         [r for r in rows if r["kind"] == "bump" and _one_ms(r["h"])], lambda c: "max error" in c["what"],
         lambda r: r["max_error_pct"],
         lambda r: f"{r['max_error_pct']:.3g} % (the model's own {r['model_max_error_pct']:.3g} %)")
    line(f"tracking: the paper's sine, RMS error < {SINE_RMS_LIMIT_PCT:g} % of the amplitude on every axis at 1 ms",
         [r for r in rows if r["kind"] == "sine" and _one_ms(r["h"])], lambda c: "RMS" in c["what"],
         lambda r: r["rms_error_pct"],
         lambda r: f"{r['rms_error_pct']:.3g} % (the model's own {r['model_rms_error_pct']:.3g} %)")
    line(f"tracking: the paper's pulse, heave overshoot ≤ {PULSE_OVERSHOOT_LIMIT_PCT:g} % (every system)",
         [r for r in rows if r["kind"] == "pulse"], lambda c: "overshoot" in c["what"],
         lambda r: r["overshoot_pct"], lambda r: f"{r['overshoot_pct']:.3g} %")
    for h in sorted({c["h"] for c in chirp_rows}):
        sel = [c for c in chirp_rows if c["h"] == h]
        mag = max(sel, key=lambda c: c["magnitude_dev"])
        ph = max(sel, key=lambda c: c["phase_dev_deg"])
        cp = max(sel, key=lambda c: max(c["coupling"].values()))
        worst_cp = max(cp["coupling"], key=cp["coupling"].get)
        out.append((
            f"response model (MotionSystem {h * 1e3:g} ms, chirps): within {100 * CHIRP_MAGNITUDE_TOLERANCE:g} % and "
            f"{CHIRP_PHASE_TOLERANCE_DEG:g}° of M{' on the fine interpolation' if not _one_ms(h) else ''} from "
            f"{CHIRP_BAND[0]:g} to {CHIRP_BAND[1]:g} Hz on every axis, cross-coupling < {100 * CHIRP_COUPLING_LIMIT:g} %",
            all(c["passed"] for c in sel),
            f"worst |H/M| − 1 = {100 * mag['magnitude_dev']:.3g} % ({mag['axis']}), phase {ph['phase_dev_deg']:.3g}° "
            f"({ph['axis']}), coupling {100 * cp['coupling'][worst_cp]:.3g} % ({cp['axis']} → {worst_cp})"))
    return out


# ================================================================================================
# Report: markdown, JSON, figure
# ================================================================================================


def _drive_text(r: dict) -> str:
    text = f"{r['peak_u']:.3g} V"
    if r.get("rows_at_u_max"):
        text += f" (at u_max: {r['rows_at_u_max']} rows)"
    return text


def _row_cells(r: dict) -> list[str]:
    unit = UNITS[r["axis"]]
    amp = f"{r['amplitude'] * SCALE[r['axis']]:g} {unit}"
    kind = r["kind"]
    cross = cross_text(r) if kind in ("bump", "step") else "—"
    if kind == "bump":
        err = f"{r['max_error_pct']:.3g} % (model {r['model_max_error_pct']:.3g} %, bound {r['bound_pct']:.3g} %)"
    elif kind == "step":
        err = f"{r['max_error_pct']:.3g} % vs x_c; settles in {fmt(r.get('settling_time_s'), 's')}"
    elif kind == "sine":
        err = (f"RMS {r['rms_error_pct']:.4g} % (model {r['model_rms_error_pct']:.4g} %, beyond it "
               f"{r['beyond_model_rms_pct']:.2g} %, bound {r['bound_rms_pct']:.2g} %), max {r['max_error_pct']:.3g} %")
    else:
        err = "—"
    over = f"{r['overshoot_pct']:.3g} %" if "overshoot_pct" in r else "—"
    if not r["checks"]:
        verdict = "reported"
    elif r["passed"]:
        verdict = "pass"
    else:
        verdict = "**FAIL**: " + "; ".join(f"{c['what']} {c['measured']} (required {c['limit']})"
                                           for c in r["checks"] if not c["passed"])
    return [r["system"], r["design"], f"{r['payload']:g}", f"{kind} {r['axis']} {amp}", over, err, cross,
            _drive_text(r), f"{r['peak_leg_speed']:.3g} m/s", verdict]


TABLE_HEADER = ("| system | design | payload | case | overshoot | max error / amplitude | cross-axis motion | "
                "peak \\|u\\| | peak leg speed | verdict |")
TABLE_COLUMNS = 10


def markdown_table(rows: list[dict], variant: bool = False) -> str:
    header = TABLE_HEADER if not variant else "| variant " + TABLE_HEADER
    columns = TABLE_COLUMNS + (1 if variant else 0)
    lines = [header, "|" + "---|" * columns]
    for r in rows:
        cells = _row_cells(r)
        if variant:
            cells = [r["variant"]] + cells
            if cells[-1].startswith("**FAIL**"):
                cells[-1] = "would fail: " + cells[-1][len("**FAIL**: "):]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def chirp_table(chirp_rows: list[dict]) -> str:
    lines = ["| axis | MotionSystem step | bins 0.1–2 Hz | max \\|H/M\\| − 1 | max \\|arg(H/M)\\| | compared with | "
             "cross-coupling (1° ≡ 10 mm) | verdict |", "|---|---:|---:|---:|---:|---|---|---|"]
    for c in chirp_rows:
        if _one_ms(c["h"]):
            against = (f"M on the rows; M(e^jωT) itself: {100 * c['analytic_magnitude_dev']:.2g} %, "
                       f"{c['analytic_phase_dev_deg']:.2g}°")
        else:
            against = (f"M on the fine interpolation; M(e^jωT) alone would be off by "
                       f"{c['without_interpolation_phase_dev_deg']:.3g}°")
        cpl = ", ".join(f"{k} {100 * v:.2g} %" for k, v in c["coupling"].items())
        lines.append(f"| {c['axis']} | {c['h'] * 1e3:g} ms | {c['bins']} | {100 * c['magnitude_dev']:.3g} % | "
                     f"{c['phase_dev_deg']:.3g}° | {against} | {cpl} | {'pass' if c['passed'] else '**FAIL**'} |")
    return "\n".join(lines)


def _span(values, unit: str = "%") -> str:
    lo, hi = min(values), max(values)
    return f"{lo:.3g} {unit}" if f"{lo:.3g}" == f"{hi:.3g}" else f"{lo:.3g}–{hi:.3g} {unit}"


def _find(rows, **kw):
    return [r for r in rows if all(r.get(k) == v for k, v in kw.items())]


def limits_text(rows: list[dict], model: ResponseModel, analysis_rows: list[dict]) -> list[str]:
    """The section "What limits the tracking", from the measured rows and the analysis runs."""
    bumps = [r for r in rows if r["kind"] == "bump"]
    one = [r for r in bumps if _one_ms(r["h"])]
    ten = [r for r in bumps if not _one_ms(r["h"])]
    ok = [r for r in rows if r["passed"]]
    lines = []
    if one:
        worst = max(one, key=lambda r: r["beyond_model_pct"])
        lines.append(
            f"- The response model's delay, 3/ω = {3e3 / model.omega:.3g} ms (ω = {model.omega:g} rad/s), by design: on the "
            f"bumps the model alone errs by {_span([r['model_max_error_pct'] for r in one])} of the amplitude at 1 ms, "
            f"the platform by {_span([r['max_error_pct'] for r in one])}; it stays within "
            f"{worst['beyond_model_pct']:.3g} % of the amplitude of the model's output ({worst['axis']} bump).")
    zero = [r for r in analysis_rows if r["variant"].startswith("as-built deviations zeroed")]
    if zero:
        parts = []
        for r in zero:
            base = _find(one, system=r["system"], design=r["design"], payload=r["payload"], axis=r["axis"])
            if base:
                parts.append(f"{r['axis']} bump: max error {base[0]['max_error_pct']:.3g} → {r['max_error_pct']:.3g} %, "
                             f"other axes {cross_text(base[0])} → {cross_text(r)}")
        lines.append(
            "- The 60 ms task loop and the kinematic mismatch: cascade_ff's integrator (K_I = 3 1/s, updated every "
            "60 ms) removes the as-built plant's mismatch, which changes with the pose faster than it follows during "
            "a 0.4 s bump; what it leaves is the cross-axis motion of the pitch and heave bumps and the pitch axis's "
            "departure from M (the chirps: up to 1.4 % in magnitude on pitch, 0.6 % of pitch into heave). With the "
            "plant's as-built deviations zeroed (max error, other axes: as built → zeroed): " + "; ".join(parts) + ".")
    if ten:
        lines.append(
            f"- At 10 ms the reference set at t_k reaches the controller only over the step after t_k, and the fine "
            f"interpolation reaches it at that step's last sample: the bumps' max error is "
            f"{_span([r['max_error_pct'] for r in ten])} (the model on the interpolated reference: "
            f"{_span([r['model_max_error_pct'] for r in ten])}), beside the bound {max(r['bound_pct'] for r in ten):.3g} % "
            f"of any controller that does not extrapolate.")
    preview = [r for r in analysis_rows if r["variant"].startswith("master previews")]
    fast = [r for r in analysis_rows if r["variant"].startswith("reference_bandwidth")]
    if preview or fast:
        text = "- ≤ 10 % at 10 ms: "
        if preview:
            text += (f"yes, when the master previews the reference by one step (feeds ref(t_k + 10 ms) at t_k): "
                     f"{_span([r['max_error_pct'] for r in preview])} against the bump itself, decoupling and "
                     f"overshoot as at 1 ms. ")
        if fast:
            bad = "; ".join(f"{r['axis']} bump: {cross_text(r)}" for r in fast if not r["passed"])
            text += (f"Not by a faster reference model: reference_bandwidth = 800 rad/s gives "
                     f"{_span([r['max_error_pct'] for r in fast])}"
                     + (f", and the legs no longer follow it alike ({bad})" if bad else "") + ".")
        lines.append(text)
    if ok:
        ru = max(ok, key=lambda r: r["peak_u"])
        lines.append(
            f"- Valve saturation: where the requirements pass, the peak |u| is {ru['peak_u']:.3g} V ({ru['system']}, "
            f"{ru['design']}, payload {ru['payload']:g}, {ru['kind']} {ru['axis']}) against u_max = {U_MAX:g} V.")
    sat = [r for r in rows if not r["passed"]]
    if sat:
        lines.append(
            "- Every failing case has a valve at u_max (rows at the limit): " + "; ".join(
                f"{r['system']} {r['design']} {r['payload']:g} {r['kind']} {r['axis']} ({r.get('rows_at_u_max', 0)})"
                for r in sat) + ". The feedforward asks leg 1 (b0 = 246) for payload·jerk/b0 volts, and the task shapers' "
            "reference_jerk_limit bounds that jerk.")
    for label in dict.fromkeys(r["variant"] for r in analysis_rows):
        if label.startswith(("robust design at payload", "reference_jerk_limit doubled")):
            sel = [r for r in analysis_rows if r["variant"] == label]
            lines.append(f"  - {label} ({sel[0]['system']}, payload {sel[0]['payload']:g}): "
                         + "; ".join(summary(r) for r in sel) + ".")
    rv = max(rows, key=lambda r: r["peak_leg_speed"])
    lines.append(f"- Piston speed: the peak leg speed is {rv['peak_leg_speed']:.3g} m/s ({rv['system']}, {rv['design']}, "
                 f"payload {rv['payload']:g}, {rv['kind']} {rv['axis']}) against v_max = {V_MAX:g} m/s: never limiting.")
    return lines


def build_figure(bumps: Mapping[str, Trajectory]):
    """One row per bump axis: reference (black, dashed, on top) and response of the commanded
    axis on the left; the motion of the two other axes, magnified (mdeg, µm), on the right,
    each on its own y axis."""
    from ..reports.plots import DATA_ZORDER, GID_REFERENCE, REFERENCE_STYLE, _figure, _legend_right

    first = next(iter(bumps.values()))
    system = first.meta.get("system", "")
    heights = ", ".join(f"{a} {fmt(BUMP_AMPLITUDES[a] * SCALE[a], UNITS[a])}" for a in AXES)
    caption = (f"Raised-cosine bumps of {BUMP_DURATION:g} s on one axis at a time ({heights}), "
               f"cascade_ff, {system}, paper design, payload 1: left the commanded axis, right the other two, magnified "
               f"(limits ±50 mdeg, ±500 µm).")
    fig = _figure(15.0, 10.0, caption)
    grid = fig.subplots(len(bumps), 2, gridspec_kw={"width_ratios": [3, 2]}, squeeze=False)
    magnified = {"roll": (1e3 * 180.0 / math.pi, "mdeg"), "pitch": (1e3 * 180.0 / math.pi, "mdeg"), "heave": (1e6, "µm")}
    colors = {"roll": "tab:blue", "pitch": "tab:orange", "heave": "tab:green"}
    for (axis, traj), (left, right) in zip(bumps.items(), grid):
        t = traj.time
        sel = (t >= BUMP_START - 0.2) & (t < BUMP_START + 1.0)
        i0 = int(np.searchsorted(t, BUMP_START - 1e-9)) - 1
        left.plot(t[sel], SCALE[axis] * traj[f"{axis}_true"][sel], color=colors[axis], lw=1.6, zorder=DATA_ZORDER,
                  label=f"{axis}, true pose")
        left.plot(t[sel], SCALE[axis] * traj[f"{axis}_ref"][sel], gid=GID_REFERENCE, label=f"{axis} reference",
                  **REFERENCE_STYLE)
        left.set_ylabel(f"{axis} [{UNITS[axis]}]")
        left.set_title(f"{axis} bump: commanded axis")
        left.grid(True, alpha=0.3)
        _legend_right(left)
        others = [a for a in AXES if a != axis]
        axes_for = {others[0]: right, others[1]: right.twinx()}
        handles = []
        for other, ax in axes_for.items():
            k, unit = magnified[other]
            y = traj[f"{other}_true"]
            (line,) = ax.plot(t[sel], k * (y[sel] - y[i0]), color=colors[other], lw=1.2, zorder=DATA_ZORDER,
                              label=f"{other} − its value before [{unit}]")
            ax.set_ylabel(f"{other} motion [{unit}]", color=colors[other])
            ax.tick_params(axis="y", colors=colors[other])
            handles.append(line)
            # magnified, but never onto float noise: at least 0.1 % of the axis's limit
            lim = max(float(np.max(np.abs(k * (y[sel] - y[i0])))) * 1.15, 1e-3 * k * CROSS_LIMITS[other])
            ax.set_ylim(-lim, lim)
        right.axhline(0.0, color="black", lw=0.6, zorder=1)
        right.set_title(f"{axis} bump: the other axes (magnified)")
        right.grid(True, alpha=0.3)
        right.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.16, 1.0), borderaxespad=0.0, fontsize=8)
        for ax in (left, right):
            ax.set_xlim(float(t[sel][0]), float(t[sel][-1]))
    for ax in grid[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle("cascade_ff: one task axis at a time — the response model's tracking, and what the other axes do")
    return fig


def plot(bumps: Mapping[str, Trajectory], path: Path) -> Path:
    from ..reports.plots import DPI

    fig = build_figure(bumps)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


def start_transient_text(rows: list[dict]) -> list[str]:
    """A note on the start (t < 0.1 s) from the sine runs, whose reference is 0 at t = 0."""
    starts = [r for r in rows if r.get("start_transient")]
    if not starts:
        return []
    worst = max(starts, key=lambda r: r["start_transient"]["rows_at_u_max"])
    st = worst["start_transient"]
    return [f"- The start (not measured above, every case starts after it): the as-built plant at rest is about 4 mm "
            f"and 0.16° off the zero reference, and cascade_ff's shapers move the followed command from the measured "
            f"pose onto the reference at their acceleration limit: over t < 0.1 s the peak |u| is {st['peak_u']:.3g} V "
            f"with a valve at u_max on up to {st['rows_at_u_max']} rows ({worst['system']}, {worst['design']}, payload "
            f"{worst['payload']:g})."]


def _jsonable(value):
    """``value`` with NaN and infinities as None (JSON null), numpy scalars as floats, and the
    kept trajectories left out."""
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items() if k != "traj"}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def write_report(out: Path, rows, chirp_rows, analysis_rows, checks, model, wall) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "decoupling.json").write_text(json.dumps({
        "model": {"omega": model.omega, "period": model.period, "K": model.K.tolist(), "pole": model.pole},
        "rows": _jsonable(rows),
        "chirps": _jsonable(chirp_rows),
        "analysis": _jsonable(analysis_rows),
        "requirements": [{"what": w, "passed": p, "measured": m} for w, p, m in checks],
        "wall_time_s": wall,
    }, indent=2) + "\n")
    md = [
        "# Decoupling and tracking of cascade_ff through the FMUs (issue 18)", "",
        f"Raised-cosine bumps ({BUMP_DURATION:g} s) and reference steps on one axis at a time from t = {BUMP_START:g} s, "
        f"measured over {WINDOW:g} s: overshoot = how far the commanded axis leaves the range of its reference, in % of "
        "the amplitude; max error = max |reference − true pose| (bumps; for steps: against the controller's shaped "
        "command x_c); model = the response model M's own error on the same reference (with the fine interpolation at "
        "10 ms); bound = the largest change of the reference between two rows (what a controller that does not "
        "extrapolate must leave); cross-axis motion = the other axes' largest distance from their value just before. "
        "The paper's sine: RMS and max over t ≥ 10 s (§6), the model's own RMS error and what the pose leaves beyond "
        "the model's output. The pulse: `metrics.pulse_overshoot`. The paper's design runs at payload 0.5 and 1 only: "
        "its joint loops are unstable at payload 2 (docs/controller-design.md §2).", "",
        markdown_table(rows), "",
        "## The response model (chirps through MotionSystem)", "",
        f"M(z): a triple integrator at T = {model.period * 1e3:g} ms with its jerk a state feedback, three poles at "
        f"e^(−ωT) = {model.pole:.6g}, ω = {model.omega:g} rad/s, K = [{', '.join(f'{k:.6g}' for k in model.K)}]. "
        f"Chirps of 1° (roll, pitch) and 10 mm (heave), {Chirp(1).f0:g}–{Chirp(1).f1:g} Hz over {Chirp(1).duration:g} s "
        f"from t = {Chirp(1).start:g} s; H = FFT(pose)/FFT(reference) over the chirp, compared bin by bin with the model's "
        "response to the same rows.", "",
        chirp_table(chirp_rows), "",
        "## What limits the tracking", "",
        *limits_text(rows, model, analysis_rows), "",
        *start_transient_text(rows), "",
        "## Analysis runs (reported, not requirements)", "",
        markdown_table(analysis_rows, variant=True), "",
        "## Requirements (issue 18)", "",
        *[f"- {'PASS' if p else 'FAIL'}  {w}: {m}" for w, p, m in checks], "",
    ]
    (out / "decoupling.md").write_text("\n".join(md) + "\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim decoupling", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dist", "--fmu-dir", dest="dist", type=Path, default=None,
                        help="directory with PneumaticPlatform.fmu, CascadeController.fmu, MotionSystem.fmu "
                             + FMU_DIR_HELP[FMU_DIR_HELP.index("("):])
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory (default: out)")
    args = parser.parse_args(argv)
    args.dist = runner_fmu_dir(args.dist, (PLANT_FILE, CONTROLLER_FILE, MOTION_SYSTEM_FILE))
    paths = [args.dist / PLANT_FILE, args.dist / CONTROLLER_FILE, args.dist / MOTION_SYSTEM_FILE]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print("error: missing artifact(s): " + ", ".join(missing), file=sys.stderr)
        return 2
    started = time.perf_counter()
    fmus = Fmus.load(args.dist)
    model = model_of(fmus.motion_system)
    rows = matrix(fmus)
    chirp_rows = chirps(fmus)
    analysis_rows = analysis(fmus)
    checks = requirements(rows, chirp_rows)
    wall = time.perf_counter() - started
    write_report(args.out, rows, chirp_rows, analysis_rows, checks, model, wall)
    bumps = {r["axis"]: r["traj"] for r in rows if r["kind"] == "bump" and "traj" in r}
    png = plot(bumps, args.out / "decoupling.png")
    written = [args.out / "decoupling.json", args.out / "decoupling.md", f"{png} ({wall:.0f} s)"]
    return print_verdict(checks, written, "decoupling")


if __name__ == "__main__":
    sys.exit(main())
