"""The references a run can follow: the paper's two acceptance runs (SPEC §6), or your own.

The paper's references must be bit-identical to the Rust side's, so each is written with
exactly the float operations of the contract (``math.fmod``, ``math.radians``, one ``sin``
shared by all three axes); do not "simplify" them.

Your own reference (:func:`as_run`) is a callable ``t -> (roll, pitch, heave)`` in rad, rad,
m, or a CSV file with the header ``time,roll,pitch,heave`` (SI: s, rad, rad, m), read by
:func:`read_reference_csv` with the rules of the Rust CLI's ``platform simulate --reference``
(the same files accepted, the others refused naming the same line): at least two rows, every
value a finite plain decimal number, the first time 0, times strictly increasing; between
rows the reference is interpolated linearly, after the last row it holds the last row.
"""

from __future__ import annotations

import bisect
import math
import numbers
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Union

from ..errors import ArgumentError, ReferenceInputError
from ..masters.timing import steps_to

Reference = Callable[[float], tuple[float, float, float]]

#: Sine amplitudes (roll rad, pitch rad, heave m), the base of the 5 % RMS criterion.
SINE_AMPLITUDES = (math.radians(4.0), math.radians(4.0), 0.04)
SINE_OMEGA = 0.82  # rad/s
PULSE_HEIGHT = 0.03  # m
PULSE_FIRST_EDGE = 2.0  # s
PULSE_PERIOD = 8.0  # s
PULSE_HIGH = 4.0  # s (50 % duty)
PULSE_COUNT = 3


def pulse_reference(t: float) -> tuple[float, float, float]:
    """(roll_ref, pitch_ref, heave_ref) of the pulse run: 3 heave pulses of 3 cm from t = 2 s."""
    phase = t - 2.0
    heave_ref = 0.03 if (phase >= 0.0 and phase < 24.0 and math.fmod(phase, 8.0) < 4.0) else 0.0
    return 0.0, 0.0, heave_ref


def sine_reference(t: float) -> tuple[float, float, float]:
    """(roll_ref, pitch_ref, heave_ref) of the sine run: 4°, 4°, 4 cm at 0.82 rad/s."""
    a = math.radians(4.0)
    roll_ref = a * math.sin(0.82 * t)
    pitch_ref = a * math.sin(0.82 * t)
    heave_ref = 0.04 * math.sin(0.82 * t)
    return roll_ref, pitch_ref, heave_ref


@dataclass(frozen=True)
class Run:
    """A named reference and its natural duration (s; ``None``: none, give a stop time)."""

    name: str
    reference: Reference
    duration: float | None  # s

    def steps(self, h: float = 1e-3) -> int:
        """Number of communication steps N (rows t_k = k·h, k = 0..N−1) covering the run:
        :func:`~platform_cosim.masters.timing.steps_to` (the Rust CLI's rule)."""
        if self.duration is None:
            raise ReferenceInputError(f"run {self.name!r} has no duration of its own: give a stop time")
        return steps_to(self.duration, h)

    @property
    def is_paper_run(self) -> bool:
        """True for the paper's runs themselves (``RUNS["pulse"]``, ``RUNS["sine"]``), which
        the metrics measure by the paper's definitions; False for any other reference, also
        one named "pulse" or "sine" (a CSV file ``sine.csv`` is not the paper's sine run)."""
        return RUNS.get(self.name) is self


RUNS: dict[str, Run] = {
    "pulse": Run("pulse", pulse_reference, 26.0),
    "sine": Run("sine", sine_reference, 40.0),
}

MODES: dict[str, int] = {"joint": 1, "cascade": 2, "cascade_ff": 3}


#: The CSV header of a reference file (SI units: s, rad, rad, m).
REFERENCE_CSV_HEADER = ("time", "roll", "pitch", "heave")


class TableReference:
    """A reference given as rows (t_i, roll_i, pitch_i, heave_i): linear interpolation between
    rows, the first row before t_0 = 0, the last row held after the last time.

    At a time equal to a row's time the value is that row's, bit for bit (the interpolation
    weight is exactly 0), so a table sampled on the communication grid reproduces the
    callable it was sampled from exactly.
    """

    def __init__(self, times, values, source: str = "table"):
        self.times = [float(t) for t in times]
        self.values = [tuple(float(x) for x in v) for v in values]
        self.source = source
        _check_table(self.times, self.values, source)

    @property
    def end_time(self) -> float:
        return self.times[-1]

    def __call__(self, t: float) -> tuple[float, float, float]:
        times = self.times
        i = bisect.bisect_right(times, t) - 1
        if i < 0:
            return self.values[0]
        if i >= len(times) - 1:
            return self.values[-1]
        t0, t1 = times[i], times[i + 1]
        w = (t - t0) / (t1 - t0)
        a, b = self.values[i], self.values[i + 1]
        return (a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w)


def _check_table(times, values, source: str) -> None:
    if len(times) != len(values):
        raise ReferenceInputError(f"{source}: {len(times)} times but {len(values)} rows of values")
    if len(times) < 2:
        raise ReferenceInputError(f"{source}: a reference needs at least 2 rows, got {len(times)}")
    for i, (t, v) in enumerate(zip(times, values)):
        if len(v) != 3:
            raise ReferenceInputError(f"{source}: row {i + 1} has {len(v)} values, expected roll, pitch, heave")
        if not all(math.isfinite(x) for x in (t, *v)):
            raise ReferenceInputError(f"{source}: row {i + 1} (time {t!r}) has a value that is not finite: {v}")
    if times[0] != 0.0:
        raise ReferenceInputError(f"{source}: the first time must be 0, got {times[0]!r}")
    for i in range(1, len(times)):
        if not times[i] > times[i - 1]:
            raise ReferenceInputError(
                f"{source}: times must increase strictly; row {i + 1} has time {times[i]!r} after {times[i - 1]!r}"
            )


#: A number in a reference CSV: Rust's ``f64`` decimal grammar without its ``inf``/``nan``
#: words (those are refused as not finite before this is tried), ASCII digits only.
_CSV_NUMBER = re.compile(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?", re.ASCII)
_CSV_NON_FINITE = re.compile(r"[+-]?(nan|inf|infinity)", re.ASCII | re.IGNORECASE)
_CSV_BLANK = " \t"  # the only characters trimmed (not a non-breaking space, not \r)


def read_reference_csv(path: str | os.PathLike) -> TableReference:
    """The reference in a CSV file: header ``time,roll,pitch,heave`` (s, rad, rad, m), then
    one row per time. Anything else raises :class:`ReferenceInputError` naming the file, the
    line and what is wrong.

    The rules are those of the Rust CLI's ``platform simulate --reference``
    (src/closed_loop/reference.rs), so the two accept the same files and refuse the others
    naming the same line (tested on every file of tests/data/reference_csv/):

    - UTF-8 text, one leading byte-order mark ignored; lines end with LF or CRLF (a ``\\r``
      elsewhere belongs to the line); line numbers are physical lines from 1;
    - only spaces and tabs are trimmed; a line of nothing else is blank and skipped anywhere;
    - the first non-blank line is exactly the header ``time,roll,pitch,heave``;
    - every other non-blank line has 4 comma-separated plain decimal numbers (no quotes, no
      ``_``, no hex; ``1e-3``, ``+2.5E+1``, ``.5``, ``5.`` are numbers), each finite;
    - the first time is 0, times increase strictly, at least 2 rows.

    Checks run in file order and the first failure is reported; too few rows is reported at
    the last non-blank line.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise ReferenceInputError(f"cannot read the reference file {path}: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ReferenceInputError(f"{path}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    if text.startswith("\ufeff"):
        text = text[1:]
    times: list[float] = []
    values: list[tuple[float, float, float]] = []
    header_line = None
    last_line = 1

    def fail(line: int, message: str):
        raise ReferenceInputError(f"{path}: line {line}: {message}")

    for line, content in enumerate(text.split("\n"), start=1):
        if content.endswith("\r"):
            content = content[:-1]
        content = content.strip(_CSV_BLANK)
        if not content:
            continue
        last_line = line
        if header_line is None:
            header_line = line
            if tuple(c.strip(_CSV_BLANK) for c in content.split(",")) != REFERENCE_CSV_HEADER:
                fail(line, f"header is {content!r}; expected {','.join(REFERENCE_CSV_HEADER)} (s, rad, rad, m)")
            continue
        fields = [c.strip(_CSV_BLANK) for c in content.split(",")]
        if len(fields) != 4:
            fail(line, f"{len(fields)} values; expected 4 ({','.join(REFERENCE_CSV_HEADER)})")
        row = [_csv_number(field, column, line, fail) for column, field in zip(REFERENCE_CSV_HEADER, fields)]
        time = row[0]
        if not times and time != 0.0:
            fail(line, f"the first time is {time!r} s; the reference must start at time 0")
        if times and not time > times[-1]:
            fail(line, f"time {time!r} s is not after the previous row's {times[-1]!r} s; times must increase strictly")
        times.append(time)
        values.append((row[1], row[2], row[3]))
    if header_line is None:
        fail(1, f"empty file; expected the header {','.join(REFERENCE_CSV_HEADER)}")
    if len(times) < 2:
        fail(last_line, f"{len(times)} data rows; a reference needs at least 2 (the first at time 0)")
    return TableReference(times, values, source=str(path))


def _csv_number(field: str, column: str, line: int, fail) -> float:
    """One value of a reference CSV row, by the rules of :func:`read_reference_csv`."""
    if not field:
        fail(line, f"{column} is empty")
    if _CSV_NON_FINITE.fullmatch(field):
        fail(line, f"{column} = {field} is not finite")
    if not _CSV_NUMBER.fullmatch(field):
        fail(line, f"{column} {field!r} is not a number")
    value = float(field)  # correctly rounded, like Rust's f64::from_str on this grammar
    if not math.isfinite(value):
        fail(line, f"{column} = {field} is not finite (out of the range of a double)")
    return value


class CheckedReference:
    """A user's callable, checked at every call: three finite numbers, or a
    :class:`ReferenceInputError` naming the time (instead of a NaN sent into the FMU)."""

    def __init__(self, function: Callable, name: str = "custom"):
        self.function = function
        self.name = name

    def __call__(self, t: float) -> tuple[float, float, float]:
        try:
            value = self.function(t)
            roll, pitch, heave = (float(x) for x in value)
        except ReferenceInputError:
            raise
        except Exception as e:  # noqa: BLE001 - the user's function failed: say where
            raise ReferenceInputError(
                f"reference {self.name!r} at t = {t!r} s: expected (roll, pitch, heave) as 3 numbers, got an error: "
                f"{type(e).__name__}: {e}"
            ) from e
        if not (math.isfinite(roll) and math.isfinite(pitch) and math.isfinite(heave)):
            raise ReferenceInputError(
                f"reference {self.name!r} is not finite at t = {t!r} s: (roll, pitch, heave) = ({roll!r}, {pitch!r}, {heave!r})"
            )
        return roll, pitch, heave


ReferenceLike = Union[str, os.PathLike, Run, Callable[[float], tuple[float, float, float]]]


def as_run(reference: ReferenceLike) -> Run:
    """The :class:`Run` for any reference the API takes.

    - a run name (``"pulse"``, ``"sine"``) or a :class:`Run`: as it is;
    - a path (``str`` that is not a run name, or ``os.PathLike``): the CSV file's reference
      (:func:`read_reference_csv`), named ``"reference:<file name>"`` (never a paper run,
      whatever the file is called), lasting until its last time;
    - a callable ``t -> (roll, pitch, heave)`` (rad, rad, m): checked at every call
      (:class:`CheckedReference`), without a duration (the caller gives the stop time).
    """
    if isinstance(reference, Run):
        return reference
    if isinstance(reference, str) and reference in RUNS:
        return RUNS[reference]
    if isinstance(reference, (str, os.PathLike)):
        path = Path(reference)
        if not path.suffix and not path.exists():
            raise ReferenceInputError(
                f"unknown run {str(reference)!r}: the runs are {', '.join(sorted(RUNS))}, "
                "or give a CSV file (time,roll,pitch,heave) or a callable t -> (roll, pitch, heave)"
            )
        table = read_reference_csv(path)
        return Run(f"reference:{path.name}", table, table.end_time)
    if callable(reference):
        name = getattr(reference, "__name__", None) or type(reference).__name__
        if name == "<lambda>":
            name = "custom"
        return Run(name, CheckedReference(reference, name), None)
    raise ReferenceInputError(
        f"a reference is a run name ({', '.join(sorted(RUNS))}), a Run, a CSV path or a callable "
        f"t -> (roll, pitch, heave); got {type(reference).__name__}"
    )


def mode_value(mode: str | int) -> int:
    """The controller's ``mode`` Integer for a mode name (or a value 1, 2, 3)."""
    if isinstance(mode, str):
        if mode not in MODES:
            raise ArgumentError(f"unknown mode {mode!r}: the modes are {', '.join(MODES)}")
        return MODES[mode]
    if isinstance(mode, bool) or not isinstance(mode, numbers.Integral) or int(mode) not in MODES.values():
        raise ArgumentError(f"unknown mode {mode!r}: the modes are {', '.join(f'{k} ({v})' for k, v in MODES.items())}")
    return int(mode)
