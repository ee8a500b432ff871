"""What a cueing-tuning campaign leaves in its output folder.

- ``NAME.rows.jsonl``: one line per evaluation as it finishes (a rerun of the same campaign
  takes its answers from here: the search is deterministic, so it asks the same candidates);
- ``NAME.parquet`` and ``NAME.csv``: one row per evaluation: generation, index, key, every
  knob's value, the objective, per manoeuvre its part of the objective (``cost.NAME``), its
  summed-error ratio to no motion (``ratio.NAME``), its dominant axis's ratio, guard share and
  end-stop contacts, status and message (generation 0 is the start);
- ``NAME.best.toml``: the best parameters as a ``[tuning.start]`` table (paste it into a
  campaign to go on from there), and ``NAME.best.args``: the same as ``platform cueing`` flags;
- ``NAME.summary.json`` and ``NAME.summary.md``: start and best, per manoeuvre, the search;
- ``NAME.png``: the convergence (every evaluation and the best so far, how far below the
  start the best has come, CMA-ES's step size, and the best point's knobs in units of their
  ranges, generation by generation).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def write_table(rows: list[dict], out_dir: Path, name: str) -> list[Path]:
    """Parquet (pandas + pyarrow) and CSV of ``rows``."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    parquet, csv = out_dir / f"{name}.parquet", out_dir / f"{name}.csv"
    frame.to_parquet(parquet, index=False)
    frame.to_csv(csv, index=False)
    return [parquet, csv]


def write_best(best: dict, knobs: list[str], out_dir: Path, name: str, header: str) -> list[Path]:
    """The best row's knob values as a TOML ``[tuning.start]`` table and as ``--set`` flags."""
    toml = out_dir / f"{name}.best.toml"
    lines = [f"# {line}" for line in header.splitlines()] + ["[tuning.start]"]
    lines += [f"{k} = {float(best[k])!r}" for k in knobs]
    toml.write_text("\n".join(lines) + "\n")
    args = out_dir / f"{name}.best.args"
    args.write_text(" ".join(f"--set {k}={float(best[k])!r}" for k in knobs) + "\n")
    return [toml, args]


def write_summary(summary: dict, out_dir: Path, name: str) -> list[Path]:
    js, md = out_dir / f"{name}.summary.json", out_dir / f"{name}.summary.md"
    js.write_text(json.dumps(summary, indent=2) + "\n")
    lines = [f"# Cueing tuning `{name}`", "",
             f"CMA-ES (seed {summary['seed']}, σ₀ {summary['sigma']}, population {summary['population']}): "
             f"{summary['evaluations']} evaluations in {summary['generations']} generations, "
             f"{summary['wall_time_s']:.1f} s on {summary['workers']}; stopped by {summary['stop']}.", "",
             f"Objective: start {summary['start']['objective']:.6f}, best {summary['best']['objective']:.6f} "
             f"(generation {summary['best']['generation']}).", "",
             "| manoeuvre | ratio at start | ratio at best | cost at start | cost at best |",
             "|---|---:|---:|---:|---:|"]
    for m in summary["manoeuvres"]:
        lines.append(f"| {m} | {summary['start']['ratio'][m]:.4f} | {summary['best']['ratio'][m]:.4f} | "
                     f"{summary['start']['cost'][m]:.4f} | {summary['best']['cost'][m]:.4f} |")
    lines += ["", "| knob | start | best |", "|---|---:|---:|"]
    for k in summary["knobs"]:
        lines.append(f"| {k} | {summary['start']['parameters'][k]:.6g} | {summary['best']['parameters'][k]:.6g} |")
    md.write_text("\n".join(lines) + "\n")
    return [js, md]


def plot_convergence(rows: list[dict], generations, knobs, path: Path, title: str) -> Path:
    """Every evaluation's objective and the best so far against the evaluations; CMA-ES's step
    size; the best point's knobs (fraction of each range) by generation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [(i, r) for i, r in enumerate(rows) if r.get("status") == "ok"]
    final = [(i, r["objective"]) for i, r in ok if r.get("stage") != "explore"]
    explored = [(i, r["objective"]) for i, r in ok if r.get("stage") == "explore"]
    x, values = (np.array([i for i, _ in final]), np.array([v for _, v in final])) if final else (np.array([]), np.array([]))
    best = np.minimum.accumulate(values) if len(values) else values
    fig, (ax1, ax4, ax2, ax3) = plt.subplots(4, 1, figsize=(9, 13), sharex=False,
                                             gridspec_kw={"height_ratios": [3, 2, 2, 3]})
    start = values[0] if len(values) else np.nan
    if explored:
        ax1.scatter([i for i, _ in explored], [v for _, v in explored], s=6, alpha=0.3, color="C1",
                    label="exploring (objective without the hold)")
    ax1.scatter(x, values, s=6, alpha=0.4, color="C0", label="the objective")
    ax1.step(x, best, where="post", color="C3", label=f"best so far: {best[-1]:.6f}" if len(best) else "best")
    ax1.axhline(start, color="0.5", ls="--", lw=0.8, label=f"start {start:.6f}")
    if len(values):
        top = min(max(values.max(), start), start + 4 * max(start - best[-1], 0.02))
        ax1.set_ylim(best[-1] - 0.1 * (top - best[-1]) - 1e-6, top)
    ax1.set_xlabel("evaluation")
    ax1.set_ylabel("objective (mean cost over the manoeuvres)")
    ax1.set_title(title)
    ax1.legend(loc="upper right")
    ax1.grid(alpha=0.3)
    # How far below the start the best has come: visible however small (a tuned start moves
    # by 1e-5 in an objective of 0.64, which the first panel cannot show).
    gain = start - best if len(best) else best
    shown = gain > 0
    if shown.any():
        ax4.semilogy(x[shown], gain[shown], drawstyle="steps-post", color="C3")
    ax4.set_xlim(ax1.get_xlim())
    ax4.set_xlabel("evaluation")
    ax4.set_ylabel("start − best so far")
    ax4.grid(alpha=0.3, which="both")
    g = [gen.number for gen in generations]
    ax2.semilogy(g, [gen.sigma for gen in generations], color="C2")
    ax2.set_xlabel("generation")
    ax2.set_ylabel("CMA-ES step σ (fraction of range)")
    ax2.grid(alpha=0.3)
    if generations:
        points = np.array([gen.best_point for gen in generations])
        for j, name in enumerate(knobs):
            ax3.plot(g, points[:, j], label=name)
    ax3.set_xlabel("generation")
    ax3.set_ylabel("best point (fraction of range)")
    ax3.set_ylim(-0.02, 1.02)
    ax3.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.18))
    ax3.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
