"""Times, step sizes and row counts of a run, with the Rust CLI's rules (``platform simulate``).

One place for them, so that the two-FMU master, MotionSystem's communication points and the
runner's options check a number of seconds the same way and record the same number of rows as
the CLI for the same stop time and step.
"""

from __future__ import annotations

import math

from ..errors import ArgumentError

#: The most communication points a run may record, as the Rust CLI (``MAX_RECORDS`` in
#: src/bin/platform/simulate.rs): a mistyped stop time or step is refused at once instead of
#: filling the memory (2e6 rows of 19 float64 are 300 MB).
MAX_RECORDS = 2_000_000


def positive_seconds(value, what: str) -> float:
    """``value`` as a float, or :class:`ArgumentError` naming ``what`` unless it is a finite
    number > 0 (a step size, a stop time, a duration: all in s)."""
    if isinstance(value, bool):
        raise ArgumentError(f"{what} must be a number of seconds, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ArgumentError(f"{what} must be a number of seconds, got {value!r}") from None
    if not (math.isfinite(number) and number > 0.0):
        raise ArgumentError(f"{what} must be finite and > 0 s, got {value!r}")
    return number


def steps_to(stop_time: float, h: float) -> int:
    """The number of communication steps of ``h`` that reach ``stop_time`` from 0: stop/h
    when it is whole (within 1e-9 relative, so that 26 s at 1 ms is 26000 although 26/0.001
    is 26000.000000000004), else rounded up, and at least 1 — ``steps_to`` of
    src/closed_loop/mod.rs, operation for operation (Rust's ``round`` takes halves away from
    zero). ``inf`` when stop/h overflows."""
    n = stop_time / h
    if not math.isfinite(n):
        return math.inf
    whole = math.floor(n)
    if n - whole >= 0.5:
        whole += 1
    steps = whole if abs(n - whole) <= 1e-9 * max(whole, 1.0) else math.ceil(n)
    return max(int(steps), 1)


def record_count(stop_time: float, h: float, what: str = "the run") -> int:
    """:func:`steps_to`, or :class:`ArgumentError` when it is more than :data:`MAX_RECORDS`."""
    n = steps_to(stop_time, h)
    if n > MAX_RECORDS:
        shown = "more than 1e308" if n == math.inf else f"{n}"
        raise ArgumentError(
            f"{what}: stop time {stop_time!r} s at step {h!r} s is {shown} communication steps; "
            f"a run records at most {MAX_RECORDS}"
        )
    return n
