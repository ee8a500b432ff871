"""The figure of a campaign: the distribution of each chosen metric and its worst samples.

    .venv/bin/python -m platform_cosim.campaign.figures out/campaigns/tolerances.parquet \
        [--metrics pulse.heave_plateau_mm sine.heave_rms_pct ...] [--out out/campaigns/tolerances.png]

One panel per metric: a histogram of the ``ok`` samples, stacked by joint-controller design
and mode when the campaign varies them (so a bad corner of the tolerances shows which
controller it belongs to), the requirement's bound where the metric has one, and the three
worst samples marked with their index (look them up in the table). Below, the worst samples
of the first metric with the parameters that differ most from nominal.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

#: Bounds drawn on the panels: the SPEC §6 and issue 14 limits in the metrics' units.
BOUNDS = {
    "pulse.heave_plateau_mm": [(0.2, "cascade < 0.2 mm (§6, issue 14)")],
    "pulse.heave_overshoot_pct": [(20.0, "robust ≤ 20 % (issue 14)")],
    "pulse.joint_plateau_mm[1]": [(0.1, "joint < 0.1 mm (§6)")],
    "pulse.joint_plateau_mm[2]": [(0.1, "joint < 0.1 mm (§6)")],
    "pulse.joint_plateau_mm[3]": [(0.1, "joint < 0.1 mm (§6)")],
    "sine.roll_rms_pct": [(5.0, "cascade_ff < 5 % (§6)"), (2.0, "robust < 2 %")],
    "sine.pitch_rms_pct": [(5.0, "cascade_ff < 5 % (§6)"), (2.0, "robust < 2 %")],
    "sine.heave_rms_pct": [(5.0, "cascade_ff < 5 % (§6)"), (2.0, "robust < 2 %")],
}


def _groups(rows: list[dict]) -> list[tuple[str, list[dict]]]:
    keys = [k for k in ("design", "mode") if any(k in r for r in rows)]
    if not keys:
        return [("all samples", rows)]
    out: dict[str, list[dict]] = {}
    for r in rows:
        out.setdefault(" / ".join(str(r.get(k)) for k in keys), []).append(r)
    return sorted(out.items())


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v))


def plot_campaign(rows: list[dict], metrics: list[str], path: Path, title: str = "", parameters=()) -> Path:
    """Writes the figure of ``rows`` (campaign result rows) for ``metrics`` to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("status") == "ok"]
    metrics = [m for m in metrics if any(_finite(r.get(m)) for r in ok)]
    n = max(1, len(metrics))
    cols = min(3, n)
    nrows = math.ceil(n / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(5.6 * cols, 3.9 * nrows + 0.9), layout="constrained", squeeze=False)
    groups = _groups(ok)
    colors = plt.get_cmap("tab10")
    for ax, metric in zip(axes.flat, metrics):
        values = np.array([float(r[metric]) for r in ok if _finite(r.get(metric))])
        positive = values[values > 0]
        log = positive.size == values.size and positive.size > 0 and positive.max() / max(positive.min(), 1e-300) > 1e3
        edges = (np.geomspace(positive.min(), positive.max(), 41) if log
                 else np.linspace(values.min(), values.max() if values.max() > values.min() else values.min() + 1, 41))
        stacks = [np.array([float(r[metric]) for r in g if _finite(r.get(metric))]) for _, g in groups]
        ax.hist(stacks, bins=edges, stacked=True, label=[name for name, _ in groups],
                color=[colors(i % 10) for i in range(len(groups))])
        if log:
            ax.set_xscale("log")
        for bound, text in BOUNDS.get(metric, []):
            if edges[0] <= bound <= edges[-1] or not log:
                ax.axvline(bound, color="black", lw=0.9, ls="--")
                ax.annotate(text, (bound, 1), xycoords=("data", "axes fraction"), xytext=(3, -3),
                            textcoords="offset points", fontsize=7, va="top", rotation=90)
        worst = sorted((r for r in ok if _finite(r.get(metric))), key=lambda r: -float(r[metric]))[:3]
        for w in worst:
            ax.annotate(f"#{w['index']}", (float(w[metric]), 0), xytext=(0, 12), textcoords="offset points",
                        fontsize=7, ha="center", color="darkred", arrowprops=dict(arrowstyle="-", color="darkred", lw=0.6))
        p50, p95 = np.percentile(values, [50, 95])
        ax.set_title(f"{metric}\nmedian {p50:.3g}, p95 {p95:.3g}, worst {values.max():.3g} (#{worst[0]['index']})",
                     fontsize=9)
        ax.set_ylabel("samples")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(metrics):]:
        ax.axis("off")
    if metrics and len(groups) > 1:
        handles, labels = axes.flat[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside right upper", fontsize=8, title="design / mode")
    failed = len(rows) - len(ok)
    fig.suptitle(f"Campaign {title}: {len(rows)} samples ({failed} not ok); histograms of the ok samples, "
                 "worst three marked #index; dashed: requirement bounds", fontsize=10)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def worst_cases(rows: list[dict], metric: str, parameters, count: int = 5) -> list[dict]:
    """The ``count`` ok rows with the largest ``metric``, with their parameters."""
    ok = [r for r in rows if r.get("status") == "ok" and _finite(r.get(metric))]
    ok.sort(key=lambda r: -float(r[metric]))
    return [{"index": r["index"], metric: r[metric], **{p: r.get(p) for p in parameters}} for r in ok[:count]]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m platform_cosim.campaign.figures", description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="a campaign's .parquet, .csv or .rows.jsonl")
    ap.add_argument("--metrics", nargs="+", default=None, help="metrics to plot (default: the campaign's, or six)")
    ap.add_argument("--out", type=Path, default=None, help="the PNG (default: beside the results, NAME.png)")
    args = ap.parse_args(argv)
    from .results import read_rows

    if not args.results.is_file():
        print(f"error: {args.results} is not a file", file=sys.stderr)
        return 2
    rows = read_rows(args.results)
    name = args.results.name.split(".")[0]
    metrics = args.metrics or list(BOUNDS)[:2] + [m for m in BOUNDS if m.startswith("sine")]
    out = args.out or args.results.with_name(f"{name}.png")
    print(plot_campaign(rows, metrics, out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
