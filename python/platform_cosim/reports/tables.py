"""The metrics table (modes side by side) in plain text and Markdown.

A cell is a number in the row's display unit, "—" where the run does not define the metric,
or "not settled" for a settling time that the response never reaches within the ±2 % band
before the next edge.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

from ..experiments.metrics import AXES, PULSE_EDGES, SETTLING_BAND, Criterion
from ..experiments.references import SINE_AMPLITUDES

MODE_ORDER = ("joint", "cascade", "cascade_ff")

#: label, unit, value in display units (None: not defined; a str: shown as it is)
Row = tuple[str, str, Callable[[dict], float | str | None]]
NOT_SETTLED = "not settled"


def _get(path: Sequence, scale: float = 1.0) -> Callable[[dict], float | None]:
    def value(m: dict) -> float | None:
        v = m
        for key in path:
            if v is None:
                return None
            v = v.get(key) if isinstance(v, Mapping) else v[key]
        return None if v is None else v * scale

    return value


def _deg(path: Sequence) -> Callable[[dict], float | None]:
    return _get(path, math.degrees(1.0))


def _step(axis: str, edge: float, key: str) -> Callable[[dict], float | str | None]:
    """The ``key`` of the step of ``axis`` at ``edge`` s (within half a millisecond)."""

    def value(m: dict) -> float | str | None:
        for step in (m.get("steps") or {}).get(axis, []):
            if abs(step["time"] - edge) < 5e-4:
                v = step[key]
                return NOT_SETTLED if v is None else v
        return None

    return value


def _pulse_edge_rows() -> list[Row]:
    """Overshoot and settling time of each heave edge of the pulse run (pulse n rises at
    2 + 8(n − 1) s and falls 4 s later)."""
    rows: list[Row] = []
    band = f"±{SETTLING_BAND * 100:g} %"
    for i, edge in enumerate(PULSE_EDGES):
        what = f"pulse {i // 2 + 1} {'rise' if i % 2 == 0 else 'fall'} at {edge:g} s"
        rows.append((f"heave overshoot, {what}", "%", _step("heave", edge, "overshoot_pct")))
        rows.append((f"heave settling time ({band}), {what}", "s", _step("heave", edge, "settling_time")))
    return rows


ROWS: dict[str, list[Row]] = {
    "pulse": [
        ("heave plateau error", "mm", _get(("plateau_error", "heave"), 1e3)),
        ("roll plateau error", "deg", _deg(("plateau_error", "roll"))),
        ("pitch plateau error", "deg", _deg(("plateau_error", "pitch"))),
    ]
    + [(f"joint {i + 1} plateau error", "mm", _get(("joint_plateau_error", i), 1e3)) for i in range(3)]
    + [("heave overshoot, worst edge (vs settled values)", "%", _get(("heave_overshoot_pct",)))]
    + _pulse_edge_rows()
    + [
        ("roll RMS error (all rows)", "deg", _deg(("rms_error", "roll"))),
        ("pitch RMS error (all rows)", "deg", _deg(("rms_error", "pitch"))),
        ("heave RMS error (all rows)", "mm", _get(("rms_error", "heave"), 1e3)),
        ("roll max error (all rows)", "deg", _deg(("max_error", "roll"))),
        ("pitch max error (all rows)", "deg", _deg(("max_error", "pitch"))),
        ("heave max error (all rows)", "mm", _get(("max_error", "heave"), 1e3)),
    ],
    "sine": [
        ("roll RMS error (t ≥ 10 s)", "deg", _deg(("rms_error", "roll"))),
        ("pitch RMS error (t ≥ 10 s)", "deg", _deg(("rms_error", "pitch"))),
        ("heave RMS error (t ≥ 10 s)", "mm", _get(("rms_error", "heave"), 1e3)),
    ]
    + [
        (f"{a} RMS error / amplitude", "%", _get(("rms_error", a), 100.0 / amp))
        for a, amp in zip(AXES, SINE_AMPLITUDES)
    ]
    + [
        ("roll max error (t ≥ 10 s)", "deg", _deg(("max_error", "roll"))),
        ("pitch max error (t ≥ 10 s)", "deg", _deg(("max_error", "pitch"))),
        ("heave max error (t ≥ 10 s)", "mm", _get(("max_error", "heave"), 1e3)),
    ],
}


def _fmt(v: float | str | None) -> str:
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    if not math.isfinite(v):
        return str(v)
    return f"{v:.4g}"


def table_rows(metrics: Mapping[tuple[str, str], dict], modes: Sequence[str] = MODE_ORDER) -> list[list[str]]:
    rows = []
    for run, specs in ROWS.items():
        if not any((run, m) in metrics for m in modes):
            continue
        for label, unit, value in specs:
            cells = [f"{run}: {label}", unit]
            for mode in modes:
                m = metrics.get((run, mode))
                cells.append(_fmt(value(m)) if m is not None else "—")
            rows.append(cells)
    return rows


def text_table(metrics: Mapping[tuple[str, str], dict], modes: Sequence[str] = MODE_ORDER) -> str:
    header = ["metric", "unit", *modes]
    rows = [header, *table_rows(metrics, modes)]
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    lines = []
    for n, r in enumerate(rows):
        lines.append("  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths))))
        if n == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def markdown_table(metrics: Mapping[tuple[str, str], dict], modes: Sequence[str] = MODE_ORDER) -> str:
    header = ["metric", "unit", *modes]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(["---", "---"] + ["---:"] * len(modes)) + "|"]
    for r in table_rows(metrics, modes):
        lines.append("| " + " | ".join(r) + " |")
    return "\n".join(lines)


def criteria_lines(criteria: Sequence[Criterion]) -> list[str]:
    return [c.describe() for c in criteria]


def print_verdict(checks: Sequence[tuple[str, bool, str]], written: Sequence[object], what: str) -> int:
    """Prints each requirement check ``(what, passed, measured)`` as a PASS/FAIL line, the files
    written and the one-line result of a study (``what``: "robustness", "decoupling"); returns
    the study's exit code: 0 when every check passes, 1 otherwise."""
    print()
    for w, p, m in checks:
        print(f"{'PASS' if p else 'FAIL'}  {w}: {m}")
    print("\nWrote " + ", ".join(str(f) for f in written))
    ok = all(p for _, p, _ in checks)
    print("RESULT: " + (f"every {what} requirement passes" if ok else "FAILED (see above)"))
    return 0 if ok else 1

