"""The co-simulation master of SPEC §6: plant and controller, Gauss-Seidel, fixed step h.

At each communication point t_k = k·h (computed as ``k * h``, never accumulated, so the
time grid is the one the Rust closed loop uses), exactly this order:

    y = plant outputs at t_k
    controller inputs <- ref(t_k), measured y;   controller.doStep(t_k, h)
    u = controller outputs; record row k
    plant inputs <- u;                             plant.doStep(t_k, h)

A row therefore holds the plant's outputs at t_k and the controller's outputs computed from
them, which is what the Rust CLI writes, so the two can be compared column by column.
"""

from __future__ import annotations

import csv
import time as _time
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import ArgumentError, CsvFormatError
from .fmu import FmuArchive, FmuInstance, open_pair
from ..experiments.references import MODES, RUNS, CheckedReference, Reference, ReferenceLike, Run, TableReference, as_run, mode_value
from .timing import positive_seconds, record_count

#: The CSV columns, in the order of the Rust CLI's header.
COLUMNS: tuple[str, ...] = (
    "time",
    "roll_ref", "pitch_ref", "heave_ref",
    "roll", "pitch", "heave",
    "roll_true", "pitch_true", "heave_true",
    "q[1]", "q[2]", "q[3]",
    "q_ref[1]", "q_ref[2]", "q_ref[3]",
    "u[1]", "u[2]", "u[3]",
)  # fmt: skip
CSV_HEADER = ",".join(COLUMNS)

PLANT_OUTPUTS = ("q[1]", "q[2]", "q[3]", "roll", "pitch", "heave", "roll_true", "pitch_true", "heave_true")
PLANT_INPUTS = ("u[1]", "u[2]", "u[3]")
CONTROLLER_INPUTS = ("roll_ref", "pitch_ref", "heave_ref", "q[1]", "q[2]", "q[3]", "roll", "pitch", "heave")
CONTROLLER_OUTPUTS = ("u[1]", "u[2]", "u[3]", "q_ref[1]", "q_ref[2]", "q_ref[3]")


class Trajectory:
    """A recorded run: an (N, 19) float64 array with the CSV's columns, addressable by name."""

    def __init__(self, data: np.ndarray, columns: Sequence[str] = COLUMNS, meta: dict | None = None):
        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape[1] != len(columns):
            raise ValueError(f"expected an (N, {len(columns)}) array, got {data.shape}")
        self.data = data
        self.columns = tuple(columns)
        self._index = {c: i for i, c in enumerate(self.columns)}
        self.meta = dict(meta or {})

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self._index[name]]

    def __len__(self) -> int:
        return self.data.shape[0]

    @property
    def time(self) -> np.ndarray:
        return self["time"]

    def as_dict(self) -> dict[str, np.ndarray]:
        return {c: self.data[:, i] for i, c in enumerate(self.columns)}

    def to_structured(self) -> np.ndarray:
        out = np.empty(len(self), dtype=[(c, np.float64) for c in self.columns])
        for i, c in enumerate(self.columns):
            out[c] = self.data[:, i]
        return out

    def slice(self, start: int, stop: int | None = None, step: int = 1) -> "Trajectory":
        return Trajectory(self.data[start:stop:step], self.columns, self.meta)

    def max_abs_diff(self, other: "Trajectory") -> dict[str, float]:
        """Largest |self − other| per column (rows must correspond; NaN counts as infinite)."""
        if self.columns != other.columns:
            raise ValueError(f"column mismatch: {self.columns} vs {other.columns}")
        if len(self) != len(other):
            raise ValueError(f"row count mismatch: {len(self)} vs {len(other)}")
        diff = np.abs(self.data - other.data)
        diff[np.isnan(diff)] = np.inf
        return {c: float(diff[:, i].max(initial=0.0)) for i, c in enumerate(self.columns)}

    def write_csv(self, path: str | Path) -> Path:
        """Writes the CSV with the shortest round-trip representation of every value."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as f:
            f.write(",".join(self.columns) + "\n")
            for row in self.data.tolist():
                f.write(",".join(map(repr, row)) + "\n")
        return path

    @classmethod
    def read_csv(cls, path: str | Path, expected_header: str | None = CSV_HEADER) -> "Trajectory":
        """Reads a CSV written by :meth:`write_csv` or by the Rust CLI; checks the header."""
        path = Path(path)
        with path.open(newline="") as f:
            header = f.readline().rstrip("\r\n")
            if expected_header is not None and header != expected_header:
                raise CsvFormatError(f"{path}: header\n  {header!r}\nis not\n  {expected_header!r}")
            columns = next(csv.reader([header]))
            try:
                data = np.loadtxt(f, delimiter=",", dtype=np.float64, ndmin=2)
            except ValueError as e:
                raise CsvFormatError(f"{path}: {e}") from None
        if data.size == 0:
            data = np.empty((0, len(columns)))
        return cls(data, columns, {"source": str(path)})


class ClosedLoop:
    """Plant and controller connected by name, stepped by the SPEC §6 master.

    The instances are owned by the caller; this class only binds value references (looked up
    by name in the model descriptions) to buffers and steps. ``k`` is the index of the next
    communication point, so a loop can be run in pieces, and its FMUs saved and restored in
    between, for the state tests.
    """

    def __init__(
        self,
        plant: FmuInstance,
        controller: FmuInstance,
        reference: Reference,
        h: float = 1e-3,
        k0: int = 0,
        allow_rollback: bool = False,
    ):
        h = positive_seconds(h, "step size h")
        self.plant = plant
        self.controller = controller
        self.reference = reference
        self.h = float(h)
        self.k = k0
        # True when the master may later restore an FMU state from before the current point
        # (fmi2DoStep's noSetFMUStatePriorToCurrentPoint is then false).
        self.allow_rollback = allow_rollback
        self._read_plant = plant.real_reader(PLANT_OUTPUTS)
        self._write_controller = controller.real_writer(CONTROLLER_INPUTS)
        self._read_controller = controller.real_reader(CONTROLLER_OUTPUTS)
        self._write_plant = plant.real_writer(PLANT_INPUTS)
        self._controller_in = np.empty(len(CONTROLLER_INPUTS))

    def step(self, row: np.ndarray | None = None) -> np.ndarray:
        """One communication step from t_k; fills and returns row k (len 19)."""
        if row is None:
            row = np.empty(len(COLUMNS))
        k = self.k
        h = self.h
        t = k * h
        no_prior = not self.allow_rollback
        y = self._read_plant()  # q1..3, roll, pitch, heave, *_true at t_k
        ref = self.reference(t)
        cin = self._controller_in
        cin[0:3] = ref
        cin[3:9] = y[0:6]
        self._write_controller(cin)
        self.controller.do_step(t, h, no_prior)
        c = self._read_controller()  # u1..3, q_ref1..3
        row[0] = t
        row[1:4] = ref
        row[4:7] = y[3:6]  # measured pose
        row[7:10] = y[6:9]  # true pose
        row[10:13] = y[0:3]  # q
        row[13:16] = c[3:6]  # q_ref
        row[16:19] = c[0:3]  # u
        self._write_plant(c[0:3])
        self.plant.do_step(t, h, no_prior)
        self.k = k + 1
        return row

    def run(self, n: int, on_step: Callable[[int, "ClosedLoop", np.ndarray], None] | None = None) -> Trajectory:
        """Runs ``n`` communication steps from the current ``k``; returns their rows.

        ``on_step(k, loop, row)`` is called after each step (tests use it to inspect or to
        perturb the loop between steps).
        """
        data = np.empty((n, len(COLUMNS)))
        for i in range(n):
            k = self.k
            self.step(data[i])
            if on_step is not None:
                on_step(k, self, data[i])
        return Trajectory(data, COLUMNS, {"h": self.h})


def controller_parameters_for(mode: str | int | None, overrides: Mapping[str, object] | None = None) -> dict:
    """Controller parameters: ``mode`` (name or enumeration value; ``None``: the FMU's default)
    plus ``overrides``."""
    params: dict[str, object] = {} if mode is None else {"mode": mode_value(mode)}
    if overrides:
        params.update(overrides)
    return params


def mode_name(parameters: Mapping[str, object], archive: FmuArchive) -> str:
    """The name of the mode a run uses: ``parameters["mode"]`` if set (name or value), else
    the FMU's default (the start value of its ``mode`` parameter: ``"cascade"``)."""
    value = parameters.get("mode")
    if value is None:
        value = int(archive.variable("mode").start)
    if isinstance(value, str):
        return value
    names = {v: k for k, v in MODES.items()}
    return names.get(int(value), str(value))


def resolve_run(run: ReferenceLike | None, reference: ReferenceLike | None) -> Run:
    """The :class:`Run` of ``simulate``'s ``run`` (positional, as before) or ``reference``
    (keyword) argument: exactly one of them. A reference that is not one of the paper's runs
    or a validated table is checked at every call (finite, three numbers); one that is not a
    paper run but is named like one is renamed ``"custom:<name>"``."""
    if run is not None and reference is not None:
        raise ArgumentError("give the reference once: run=... or reference=..., not both")
    if run is None and reference is None:
        raise ArgumentError("no reference: give run='pulse' | 'sine', or reference=<callable | CSV path | Run>")
    resolved = as_run(run if run is not None else reference)
    if resolved.reference not in (r.reference for r in RUNS.values()) and not isinstance(
        resolved.reference, (TableReference, CheckedReference)
    ):
        resolved = Run(resolved.name, CheckedReference(resolved.reference, resolved.name), resolved.duration)
    if resolved.name in RUNS and not resolved.is_paper_run:
        # a callable or a hand-built Run called "pulse" or "sine" is not the paper's run: its
        # recorded name must not say so (plots and tables look runs up by name)
        resolved = Run(f"custom:{resolved.name}", resolved.reference, resolved.duration)
    return resolved


def resolve_stop_time(run: Run, duration: float | None, stop_time: float | None) -> float:
    """The stop time (s) of a run from t = 0: ``stop_time`` or its older name ``duration``,
    else the run's own duration; :class:`ArgumentError` if none, or not finite and > 0."""
    if duration is not None and stop_time is not None and float(duration) != float(stop_time):
        raise ArgumentError(f"stop_time={stop_time!r} and duration={duration!r} disagree; give one")
    value = stop_time if stop_time is not None else duration
    if value is None:
        value = run.duration
    if value is None:
        raise ArgumentError(f"reference {run.name!r} has no end of its own: give stop_time (s)")
    return positive_seconds(value, "stop_time")


def simulate(
    plant: FmuArchive,
    controller: FmuArchive,
    run: ReferenceLike | None = None,
    mode: str | int | None = None,
    h: float = 1e-3,
    duration: float | None = None,
    plant_parameters: Mapping[str, object] | None = None,
    controller_parameters: Mapping[str, object] | None = None,
    on_step: Callable[[int, ClosedLoop, np.ndarray], None] | None = None,
    tag: str = "",
    *,
    reference: ReferenceLike | None = None,
    stop_time: float | None = None,
) -> Trajectory:
    """One closed-loop co-simulation from t = 0 with fresh instances (freed afterwards).

    The reference, as ``run`` (positional) or ``reference`` (keyword), one of:

    - a run name, ``"pulse"`` or ``"sine"`` (the paper's runs), or a :class:`Run`;
    - a callable ``t -> (roll, pitch, heave)`` in rad, rad, m (needs ``stop_time``);
    - the path of a CSV file with the header ``time,roll,pitch,heave`` (s, rad, rad, m),
      interpolated linearly between rows and held after the last one
      (:func:`~platform_cosim.experiments.references.read_reference_csv`).

    ``mode``: ``"joint"``, ``"cascade"``, ``"cascade_ff"`` (or 1, 2, 3; ``None``: the FMU's
    default, ``"cascade"``); ``meta["mode"]`` is the name of the mode used. ``meta["run"]``
    names the reference (``"pulse"``, ``"sine"``, ``"reference:<file name>"``, a callable's
    name) and ``meta["paper_run"]`` says whether it is one of the paper's runs, which
    :func:`~platform_cosim.experiments.metrics.compute_metrics` measures by the paper's definitions.
    ``h``: the communication step (s). ``stop_time`` (or its older name
    ``duration``) defaults to the run's (26 s pulse, 40 s sine) or the CSV's last time;
    N rows at t_k = k·h, k = 0 … N−1, with N = stop_time / h when that is whole (to 1e-9),
    else rounded up, at least 1, at most 2 000 000 (the Rust CLI's rule and limit:
    :func:`~platform_cosim.masters.timing.steps_to`). ``plant_parameters`` and
    ``controller_parameters``: FMU parameters by their FMI names.

    Every failure raises :class:`~platform_cosim.errors.PlatformError`: an FMU that refuses a
    value (with the FMU's own messages), an unknown parameter or a value of the wrong type,
    a reference that is not finite (naming the time) or a CSV that does not parse.
    """
    run = resolve_run(run, reference)
    h = positive_seconds(h, "step size h")
    stop = resolve_stop_time(run, duration, stop_time)
    n = record_count(stop, h, "simulate")
    cparams = controller_parameters_for(mode, controller_parameters)
    mode = mode_name(cparams, controller)
    p, c = open_pair(plant, controller, plant_parameters, cparams, tag=tag or f"_{run.name}_{mode}")
    with p, c:
        loop = ClosedLoop(p, c, run.reference, h=h)
        started = _time.perf_counter()
        traj = loop.run(n, on_step)
        traj.meta.update(
            run=run.name,
            paper_run=run.is_paper_run,
            mode=mode,
            stop_time=stop,
            wall_time=_time.perf_counter() - started,
            plant_warnings=p.warnings,
            controller_warnings=c.warnings,
            controller_log=[str(r) for r in c.log.records[:20]],
            plant_log=[str(r) for r in p.log.records[:20]],
        )
    return traj
