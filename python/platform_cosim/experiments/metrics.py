"""The SPEC §6 metrics and minimum results, computed with numpy from a recorded trajectory,
and the same kinds of metrics for any other reference.

Written from the SPEC, independently of the Rust code, so the two can check each other.
The error is always reference − TRUE pose (``*_true``): the measured pose contains sensor
noise and gain, the true pose is what the platform did.

Units: angles in rad, heave and joint strokes in m, times in s, overshoot in % of the step.

The paper's runs keep the paper's definitions (pulse: the six fixed plateau windows; sine:
RMS and max over t ≥ 10 s; the pulse also gets RMS and max over every row). Any other
trajectory gets (:func:`compute_metrics`):

- RMS and max error per axis over t ≥ ``settle`` (default 0 s; the pulse run gets these
  too, over every row);
- plateau errors wherever the reference has plateaus: segments where all three reference
  axes stay exactly constant for at least ``PLATEAU_MIN_DURATION``, each measured over its
  last ``PLATEAU_WINDOW``, like the pulse run's;
- for every step of an axis's reference (a change by more than ``STEP_THRESHOLDS`` within
  ``STEP_MAX_DURATION`` or one row, onto a plateau of that axis lasting ≥ ``STEP_MIN_HOLD``:
  :func:`find_steps`, independent of the sampling), the overshoot and the settling time
  (:func:`step_responses`); the paper's runs get these too.

:func:`metric_windows` returns the time windows all of these use (for plots).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Mapping

import numpy as np

from .references import RUNS, SINE_AMPLITUDES, Run

AXES = ("roll", "pitch", "heave")
JOINTS = ("q[1]", "q[2]", "q[3]")
#: Ends of the six plateaus of the pulse run (low 0–2 … high 18–22, low 22–26).
PLATEAU_ENDS = (6.0, 10.0, 14.0, 18.0, 22.0, 26.0)
PLATEAU_WINDOW = 0.5  # s: the last 0.5 s of each plateau
SINE_SETTLE = 10.0  # s: RMS and max over t ≥ 10 s


def _column(traj, name: str) -> np.ndarray:
    return np.asarray(traj[name], dtype=np.float64)


def axis_errors(traj) -> dict[str, np.ndarray]:
    """reference − true pose, per axis."""
    return {a: _column(traj, f"{a}_ref") - _column(traj, f"{a}_true") for a in AXES}


def joint_errors(traj) -> list[np.ndarray]:
    """q_ref[i] − q[i], per joint."""
    return [_column(traj, f"q_ref[{i}]") - _column(traj, f"q[{i}]") for i in (1, 2, 3)]


def plateau_masks(t: np.ndarray, ends=PLATEAU_ENDS, window=PLATEAU_WINDOW) -> list[np.ndarray]:
    """One mask per plateau: end − window ≤ t < end."""
    return [(t >= end - window) & (t < end) for end in ends]


def plateau_error(t: np.ndarray, error: np.ndarray, ends=PLATEAU_ENDS, window=PLATEAU_WINDOW) -> float:
    """The largest, over the plateaus, of the mean |error| over each plateau's last window.

    A plateau without samples (a run cut short) makes the metric undefined: NaN, so that no
    criterion can pass on missing data.
    """
    worst = -math.inf
    for mask in plateau_masks(t, ends, window):
        if not mask.any():
            return math.nan
        worst = max(worst, float(np.mean(np.abs(error[mask]))))
    return worst


def rms_and_max(t: np.ndarray, error: np.ndarray, t_from: float = SINE_SETTLE) -> tuple[float, float]:
    mask = t >= t_from
    if not mask.any():
        return math.nan, math.nan
    e = error[mask]
    return float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e)))


#: The six edges of the pulse run (rising at 2, 10, 18 s; falling at 6, 14, 22 s).
PULSE_EDGES = (2.0, 6.0, 10.0, 14.0, 18.0, 22.0)
PULSE_PLATEAU = 4.0  # s between edges


def pulse_overshoot(traj, axis: str = "heave", edges=PULSE_EDGES, window=PLATEAU_WINDOW) -> float:
    """Overshoot of the pulse run in % of the step, the worst over the six edges.

    At each edge the step is from the settled value before it (mean of the true pose over the
    last ``window`` before the edge) to the settled value of the next plateau (mean over its
    last ``window``); the overshoot is how far the true pose goes beyond the new settled value,
    in the step's direction, during that plateau, as a percentage of the step (0 when it never
    goes beyond). Measured against the settled values, not the reference, so that joint mode,
    whose plateaus keep the kinematic mismatch, is measured like the cascade modes. NaN when a
    plateau has no samples or does not move (a run cut short).
    """
    t = _column(traj, "time")
    y = _column(traj, f"{axis}_true")
    worst = 0.0
    for edge in edges:
        before = (t >= edge - window) & (t < edge)
        plateau = (t >= edge) & (t < edge + PULSE_PLATEAU)
        settled = (t >= edge + PULSE_PLATEAU - window) & (t < edge + PULSE_PLATEAU)
        if not (before.any() and plateau.any() and settled.any()):
            return math.nan
        v0, v1 = float(np.mean(y[before])), float(np.mean(y[settled]))
        step = v1 - v0
        if step == 0.0:
            return math.nan
        beyond = float(np.max((y[plateau] - v1) * math.copysign(1.0, step)))
        worst = max(worst, 100.0 * beyond / abs(step))
    return worst


# --------------------------------------------------------------------------------------------
# Any reference: plateaus and steps found in the recorded reference columns.
# --------------------------------------------------------------------------------------------

#: A plateau is at least this long (s): all three reference axes exactly constant over it.
PLATEAU_MIN_DURATION = 1.0
#: A step changes an axis's reference by more than this (rad, rad, m): far below a step
#: anyone would command, far above float noise.
STEP_THRESHOLDS = {"roll": math.radians(0.1), "pitch": math.radians(0.1), "heave": 1e-3}
#: A step's change lasts at most this long (s) — or one row interval, whatever the sampling:
#: a step written as two CSV rows 30 ms apart is a step, a 0.4 s ramp is not.
STEP_MAX_DURATION = 0.05
#: After a step the axis's reference stays exactly constant for at least this long (s), the
#: plateau its overshoot and settling time are measured on (a smooth reference never is).
STEP_MIN_HOLD = 0.5
#: Settled: within ± this fraction of the step size around the reference.
SETTLING_BAND = 0.02


@dataclass(frozen=True)
class StepWindow:
    """A step of ``size`` (rad or m) starting at t = ``edge`` (s) and reaching its new value
    at ``change_end`` (s; = ``edge`` for a jump between two rows); its overshoot and settling
    time are measured over ``change_end ≤ t < end`` (``end``: the end of the plateau after
    it)."""

    edge: float
    end: float
    size: float
    change_end: float | None = None


@dataclass(frozen=True)
class MetricWindows:
    """The time windows (s) the metrics of one trajectory use.

    ``plateaus``: (start, end) of each plateau-error window (mean |error| over start ≤ t <
    end); ``rms_from``: RMS and max error over t ≥ rms_from (10 s for the sine, else 0 s or
    the ``settle`` given); ``steps``: per axis, the steps (possibly none)."""

    plateaus: list[tuple[float, float]]
    rms_from: float | None
    steps: dict[str, list[StepWindow]] = field(default_factory=dict)


def _end_time(t: np.ndarray) -> float:
    """The end of the recorded interval: one step after the last row."""
    if len(t) == 0:
        return 0.0
    if len(t) == 1:
        return float(t[0])
    n = len(t)
    end = float(t[0] + (t[-1] - t[0]) * n / (n - 1))
    # to 12 significant digits: a grid t_k = k·h ends on N·h, not an ulp beside it
    return float(f"{end:.12g}")


def _references(traj) -> np.ndarray:
    return np.column_stack([_column(traj, f"{a}_ref") for a in AXES])


def find_plateaus(t: np.ndarray, refs: np.ndarray, min_duration: float = PLATEAU_MIN_DURATION) -> list[tuple[float, float]]:
    """(start, end) in s of every plateau: a maximal run of rows over which all reference
    columns of ``refs`` (N × 3) are exactly equal, lasting ≥ ``min_duration`` (from its first
    row to the next change, or to one step after the last row)."""
    n = len(t)
    if n < 2:
        return []
    change = np.any(refs[1:] != refs[:-1], axis=1)  # change[i]: row i+1 differs from row i
    starts = np.concatenate(([0], np.nonzero(change)[0] + 1))
    end_time = _end_time(t)
    out = []
    for j, i0 in enumerate(starts):
        t_end = float(t[starts[j + 1]]) if j + 1 < len(starts) else end_time
        if t_end - float(t[i0]) >= min_duration:
            out.append((float(t[i0]), t_end))
    return out


@dataclass(frozen=True)
class StepRows:
    """Rows of one step: ``start`` (the last row at rest before the change), ``reached``
    (the first row of the plateau at the new value), ``stop`` (one past the plateau's last
    row)."""

    start: int
    reached: int
    stop: int


def find_steps(
    t: np.ndarray,
    ref: np.ndarray,
    threshold: float,
    max_duration: float = STEP_MAX_DURATION,
    min_hold: float = STEP_MIN_HOLD,
) -> list[StepRows]:
    """The steps of one axis's reference ``ref`` sampled at times ``t``, independent of the
    sampling (a step ramped over 30 ms is found at 1 ms and at 10 ms; a sine at any sampling
    has none).

    A step ends on a plateau: a maximal run of rows from row ``reached`` on over which
    ``ref`` is exactly constant, lasting ≥ ``min_hold`` (to the next change, or to one step
    after the last row). It starts at row ``start``: the last row at rest (equal to the row
    before it, or row 0) with t_reached − t_start ≤ ``max_duration``; if there is none, the
    row just before the plateau (a jump from a moving reference). It is a step if
    |ref[reached] − ref[start]| > ``threshold``.
    """
    n = len(t)
    if n < 2:
        return []
    change = np.nonzero(ref[1:] != ref[:-1])[0] + 1  # rows whose value differs from the row before
    starts = np.concatenate(([0], change))
    stops = np.concatenate((change, [n]))
    end_time = _end_time(t)
    ends = np.where(stops < n, t[np.minimum(stops, n - 1)], end_time)
    rest = np.ones(n, dtype=bool)
    rest[1:] = ref[1:] == ref[:-1]
    out: list[StepRows] = []
    for j in np.nonzero(ends - t[starts] >= min_hold)[0].tolist():
        b = int(starts[j])
        if b == 0:
            continue
        lo = int(np.searchsorted(t, t[b] - max_duration, side="left"))
        while lo > 0 and t[b] - t[lo - 1] <= max_duration:
            lo -= 1
        while lo < b and t[b] - t[lo] > max_duration:
            lo += 1
        at_rest = np.nonzero(rest[lo:b])[0]
        a = lo + int(at_rest[-1]) if len(at_rest) else b - 1
        if abs(float(ref[b] - ref[a])) > threshold:
            out.append(StepRows(a, b, int(stops[j])))
    return out


def step_responses(traj, axis: str, threshold: float | None = None, band: float = SETTLING_BAND) -> list[dict]:
    """Overshoot and settling time of every step of ``axis``'s reference (:func:`find_steps`).

    Per step: ``time`` (s), when the change starts — the last row at rest before it if the
    change spans rows in between (a ramp), else (a jump between two consecutive rows) the
    first row at the new value; ``change_end`` (s), the first row at the new value;
    ``end`` (s), the end of the plateau after it; ``size`` = new − old reference value (rad
    or m). Over change_end ≤ t < end, with e = (true pose − reference) · sign(size):

    - ``overshoot_pct``: 100 · max(0, max e) / |size| — how far the platform goes beyond the
      new value, in the step's direction, in % of the step;
    - ``settling_time`` (s, from ``change_end``): until |e| stays ≤ ``band`` · |size| up to
      the end of the plateau; ``None`` if it is outside that band at the plateau's last row
      (not settled).
    """
    t = _column(traj, "time")
    ref = _column(traj, f"{axis}_ref")
    y = _column(traj, f"{axis}_true")
    thr = STEP_THRESHOLDS[axis] if threshold is None else threshold
    end_time = _end_time(t)
    out = []
    for rows in find_steps(t, ref, thr):
        a, b, stop = rows.start, rows.reached, rows.stop
        size = float(ref[b] - ref[a])
        sign = math.copysign(1.0, size)
        e = (y[b:stop] - ref[b:stop]) * sign
        overshoot = 100.0 * max(0.0, float(np.max(e))) / abs(size)
        outside = np.nonzero(~(np.abs(e) <= band * abs(size)))[0]  # NaN counts as outside
        if len(outside) == 0:
            settling = 0.0
        elif outside[-1] == len(e) - 1:
            settling = None
        else:
            settling = float(t[b + outside[-1] + 1] - t[b])
        out.append(
            {
                "time": float(t[a] if b > a + 1 else t[b]),
                "change_end": float(t[b]),
                "end": float(t[stop]) if stop < len(t) else end_time,
                "size": size,
                "overshoot_pct": overshoot,
                "settling_time": settling,
            }
        )
    return out


def _run_of(traj, run) -> tuple[str, bool]:
    """(name, is a paper run) of ``run``: a :class:`Run` (a paper run only if it is
    ``RUNS[name]`` itself), a name (``"pulse"``, ``"sine"``: the paper's runs), or ``None``:
    what :func:`~platform_cosim.masters.closed_loop.simulate` recorded, ``meta["run"]`` and
    ``meta["paper_run"]`` (a trajectory without ``paper_run`` is not a paper run)."""
    if isinstance(run, Run):
        return run.name, run.is_paper_run
    if run is None:
        meta = getattr(traj, "meta", {}) or {}
        return str(meta.get("run", "custom")), bool(meta.get("paper_run", False))
    return str(run), str(run) in RUNS


def metric_windows(traj, run: str | Run | None = None, settle: float | None = None) -> MetricWindows:
    """The windows :func:`compute_metrics` uses for ``traj`` (same ``run`` and ``settle``)."""
    t = _column(traj, "time")
    name, paper = _run_of(traj, run)
    steps = {
        a: [StepWindow(s["time"], s["end"], s["size"], s["change_end"]) for s in step_responses(traj, a)]
        for a in AXES
    }
    if paper and name == "pulse":
        return MetricWindows([(end - PLATEAU_WINDOW, end) for end in PLATEAU_ENDS], 0.0 if settle is None else settle, steps)
    if paper and name == "sine":
        return MetricWindows([], SINE_SETTLE if settle is None else settle, steps)
    plateaus = [(end - PLATEAU_WINDOW, end) for _, end in find_plateaus(t, _references(traj))]
    return MetricWindows(plateaus, 0.0 if settle is None else settle, steps)


def compute_metrics(traj, run: str | Run | None = None, settle: float | None = None) -> dict:
    """The metrics of one run, in the layout of the Rust CLI's ``--json`` (SI units: rad, m).

    ``run``: ``"pulse"``, ``"sine"`` (the paper's runs, by the paper's definitions), any other
    name or :class:`Run` (a custom reference; a ``Run`` is a paper run only if it is
    ``RUNS[name]`` itself), or ``None``: what :func:`~platform_cosim.masters.closed_loop.simulate`
    recorded, ``traj.meta["run"]`` and ``traj.meta["paper_run"]`` (a CSV reference, whatever
    its file is called, is never a paper run). ``paper_run`` in the result says which.

    - ``plateau_error`` (rad, rad, m per axis) and ``joint_plateau_error`` (m per joint): the
      largest, over the plateaus, of the mean |error| over each plateau's last 0.5 s. Pulse:
      the six plateaus ending at 6, 10, …, 26 s (SPEC §6); custom: the plateaus found in the
      reference (:func:`find_plateaus`); ``None`` when there are none (the sine).
    - ``rms_error`` and ``max_error`` (rad, rad, m per axis), always: the root of the mean
      squared error and the largest |error| over the rows with t ≥ ``settle``; by default
      the sine from 10 s (SPEC §6), the pulse and custom runs from 0 s (every row).
    - ``heave_overshoot_pct`` (pulse only, %): :func:`pulse_overshoot`, against the settled
      values.
    - ``steps``: per axis, a list with one dict per step of the reference
      (:func:`find_steps`, :func:`step_responses`): ``time`` (s, the start of the change),
      ``change_end`` (s), ``end`` (s, the end of the plateau after it), ``size`` (rad or m),
      ``overshoot_pct`` (% of the step, against the reference) and ``settling_time`` (s from
      ``change_end``, or ``None``: not within ±2 % of the step at the plateau's end).
    - ``settle`` (s, custom runs only): the start of the RMS window.
    """
    t = _column(traj, "time")
    errs = axis_errors(traj)
    name, paper = _run_of(traj, run)
    out: dict = {"run": name, "paper_run": paper, "plateau_error": None, "joint_plateau_error": None, "rms_error": None, "max_error": None}
    if paper and name == "pulse":
        out["plateau_error"] = {a: plateau_error(t, errs[a]) for a in AXES}
        out["joint_plateau_error"] = [plateau_error(t, e) for e in joint_errors(traj)]
        out["heave_overshoot_pct"] = pulse_overshoot(traj)
        rm = {a: rms_and_max(t, errs[a], 0.0 if settle is None else float(settle)) for a in AXES}
        out["rms_error"] = {a: rm[a][0] for a in AXES}
        out["max_error"] = {a: rm[a][1] for a in AXES}
    elif paper and name == "sine":
        t_from = SINE_SETTLE if settle is None else settle
        rm = {a: rms_and_max(t, errs[a], t_from) for a in AXES}
        out["rms_error"] = {a: rm[a][0] for a in AXES}
        out["max_error"] = {a: rm[a][1] for a in AXES}
    else:
        t_from = 0.0 if settle is None else float(settle)
        ends = [end for _, end in find_plateaus(t, _references(traj))]
        if ends:
            out["plateau_error"] = {a: plateau_error(t, errs[a], ends) for a in AXES}
            out["joint_plateau_error"] = [plateau_error(t, e, ends) for e in joint_errors(traj)]
        rm = {a: rms_and_max(t, errs[a], t_from) for a in AXES}
        out["rms_error"] = {a: rm[a][0] for a in AXES}
        out["max_error"] = {a: rm[a][1] for a in AXES}
        out["settle"] = t_from
    out["steps"] = {a: step_responses(traj, a) for a in AXES}
    return out


@dataclass
class Criterion:
    """One of the paper's minimum results, evaluated."""

    run: str
    mode: str
    quantity: str  # e.g. "heave plateau error"
    value: float  # in display units
    op: str  # "<" or ">"
    threshold: float  # in display units
    unit: str

    @property
    def passed(self) -> bool:
        if not math.isfinite(self.value):
            return False
        return self.value < self.threshold if self.op == "<" else self.value > self.threshold

    def describe(self) -> str:
        verdict = "PASS" if self.passed else "FAIL"
        return (
            f"{verdict}  {self.run}/{self.mode}: {self.quantity} = {self.value:.6g} {self.unit} "
            f"(required {self.op} {self.threshold:g} {self.unit})"
        )

    def as_dict(self) -> dict:
        d = asdict(self)
        d["passed"] = self.passed
        return d


def minimum_results(metrics: Mapping[tuple[str, str], dict]) -> list[Criterion]:
    """The SPEC §6 minimum results for the (run, mode) pairs present in ``metrics``."""
    out: list[Criterion] = []
    m = metrics.get(("pulse", "joint"))
    if m is not None:
        for i, e in enumerate(m["joint_plateau_error"], start=1):
            out.append(Criterion("pulse", "joint", f"joint {i} plateau error", e * 1e3, "<", 0.1, "mm"))
        out.append(Criterion("pulse", "joint", "heave plateau error", m["plateau_error"]["heave"] * 1e3, ">", 2.0, "mm"))
    m = metrics.get(("pulse", "cascade"))
    if m is not None:
        pe = m["plateau_error"]
        out.append(Criterion("pulse", "cascade", "heave plateau error", pe["heave"] * 1e3, "<", 0.2, "mm"))
        out.append(Criterion("pulse", "cascade", "roll plateau error", math.degrees(pe["roll"]), "<", 0.02, "deg"))
        out.append(Criterion("pulse", "cascade", "pitch plateau error", math.degrees(pe["pitch"]), "<", 0.02, "deg"))
    m = metrics.get(("sine", "cascade_ff"))
    if m is not None:
        for axis, amp in zip(AXES, SINE_AMPLITUDES):
            pct = 100.0 * m["rms_error"][axis] / amp
            out.append(Criterion("sine", "cascade_ff", f"{axis} RMS error / amplitude", pct, "<", 5.0, "%"))
    return out
