"""The end-of-campaign summary, computed from the result rows alone.

Per metric: how many samples define it and its percentiles (0, 5, 50, 95, 100) over the
``ok`` rows; per requirement (the rows' ``check:`` columns: SPEC §6 minimum results and the
per-case requirements of issue 14): how many samples it applies to and the fraction of those
that fail it; the verdicts; the failed samples with their messages; the worst samples of each
metric. Written as ``OUT/NAME.summary.md`` and ``OUT/NAME.summary.json``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

PERCENTILES = (0, 5, 50, 95, 100)
IDENTITY = ("index", "key", "seed", "status", "message", "wall_time_s", "verdict", "worker")


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v is not None


def metric_columns(rows: list[dict], parameters=()) -> list[str]:
    """Numeric result columns that are neither identity, parameters nor checks."""
    out: list[str] = []
    for row in rows:
        for k, v in row.items():
            if k in IDENTITY or k in parameters or k.startswith("check:") or k in out:
                continue
            if _number(v):
                out.append(k)
    return out


def summarize(rows: list[dict], parameters=()) -> dict:
    """The summary dict of ``rows`` (see the module doc); ``parameters``: the parameter
    columns (reported with the worst samples, not as metrics)."""
    ok = [r for r in rows if r.get("status") == "ok"]
    status = {s: sum(1 for r in rows if r.get("status") == s) for s in ("ok", "failed", "lost")}
    verdicts: dict[str, int] = {}
    for r in ok:
        verdicts[str(r.get("verdict"))] = verdicts.get(str(r.get("verdict")), 0) + 1
    metrics = {}
    for name in metric_columns(ok, parameters):
        values = np.array([float(r[name]) for r in ok if _number(r.get(name)) and math.isfinite(float(r[name]))])
        entry = {"samples": int(values.size)}
        if values.size:
            entry.update({f"p{p}": float(np.percentile(values, p)) for p in PERCENTILES})
            worst = max((r for r in ok if _number(r.get(name)) and math.isfinite(float(r[name]))), key=lambda r: r[name])
            entry["worst_index"] = int(worst["index"])
        metrics[name] = entry
    checks = {}
    names = []
    for r in rows:
        names += [k for k in r if k.startswith("check:") and k not in names]
    for name in names:
        applied = [r for r in ok if r.get(name) is not None]
        failing = [r for r in applied if not bool(r[name])]
        checks[name[len("check:"):]] = {
            "samples": len(applied),
            "failing": len(failing),
            "fraction_failing": (len(failing) / len(applied)) if applied else None,
            "failing_indices": [int(r["index"]) for r in failing[:20]],
        }
    failures = [{"index": int(r["index"]), "status": r.get("status"), "message": r.get("message")}
                for r in rows if r.get("status") != "ok"]
    return {"samples": len(rows), "status": status, "verdicts": verdicts, "metrics": metrics, "requirements": checks,
            "failures": failures[:50], "parameters": list(parameters)}


def _g(v) -> str:
    return "" if v is None else f"{v:.4g}"


def markdown(summary: dict, title: str, rows: list[dict] | None = None) -> str:
    s = summary
    lines = [f"# Campaign {title}", "",
             f"{s['samples']} samples: {s['status']['ok']} ok, {s['status']['failed']} failed, {s['status']['lost']} lost"
             + (" (lost: their workers died more often than the scheduler allows; run again to resume them)."
                if s['status']['lost'] else "."), ""]
    if s["verdicts"]:
        lines += ["Verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(s["verdicts"].items())), ""]
    if s["requirements"]:
        lines += ["## Requirements (fraction of the samples each applies to that fail it)", "",
                  "| requirement | samples | failing | fraction failing |", "|---|---:|---:|---:|"]
        for name, c in s["requirements"].items():
            frac = "" if c["fraction_failing"] is None else f"{100 * c['fraction_failing']:.1f} %"
            lines.append(f"| {name} | {c['samples']} | {c['failing']} | {frac} |")
        lines.append("")
    if s["metrics"]:
        lines += ["## Metrics (ok samples)", "", "| metric | samples | " + " | ".join(f"p{p}" for p in PERCENTILES)
                  + " | worst sample |", "|---|---:|" + "---:|" * len(PERCENTILES) + "---:|"]
        for name, m in s["metrics"].items():
            cells = " | ".join(_g(m.get(f"p{p}")) for p in PERCENTILES)
            lines.append(f"| {name} | {m['samples']} | {cells} | {m.get('worst_index', '')} |")
        lines.append("")
    if s["failures"]:
        lines += ["## Failed samples", ""]
        for f in s["failures"]:
            msg = (f["message"] or "").replace("\n", " ")
            lines.append(f"- sample {f['index']} ({f['status']}): {msg[:400]}")
        lines.append("")
    return "\n".join(lines)


def write(summary: dict, out_dir: Path, name: str) -> list[Path]:
    out_dir = Path(out_dir)
    js = out_dir / f"{name}.summary.json"
    md = out_dir / f"{name}.summary.md"
    js.write_text(json.dumps(summary, indent=2) + "\n")
    md.write_text(markdown(summary, name) + "\n")
    return [md, js]


def short(summary: dict) -> str:
    """A few lines for the terminal: counts, and each requirement's failing fraction."""
    s = summary
    out = [f"{s['samples']} samples: {s['status']['ok']} ok, {s['status']['failed']} failed, {s['status']['lost']} lost"]
    if s["verdicts"]:
        out.append("verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(s["verdicts"].items())))
    for name, c in s["requirements"].items():
        if c["samples"]:
            out.append(f"  {100 * c['fraction_failing']:5.1f} % fail  {name}  ({c['failing']}/{c['samples']})")
    return "\n".join(out)
