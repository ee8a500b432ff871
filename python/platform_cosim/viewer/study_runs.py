"""Representative runs of the studies that write no per-run CSV, so the results page can show
them moving: each function runs one case again through the FMUs (the study's own master and
parameters) and writes its trajectory CSV beside the study's report.

* the communication-step study: the two-FMU loop at the first step it is not stable at (or
  its largest step), and MotionSystem at its largest step: ``step_sizes_<system>_<h>ms_pulse_cascade.csv``;
* the robustness sweep: its worst case, and the worst case of the robust design:
  ``robustness_worst_<design>_payload<p>_<mode>_pulse.csv``;
* the cueing chain: the platform's trajectory of each manoeuvre, ``cueing_<manoeuvre>.csv``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..masters.closed_loop import COLUMNS, Trajectory, simulate
from ..masters.motion_system import simulate_motion_system

REPRESENTATIVE = ("pulse", "cascade")


def write_step_size_runs(plant, controller, motion_system, rows: list[dict], out: Path, log=print) -> list[Path]:
    """The two-FMU loop where it first goes wrong (else at its largest step) and MotionSystem
    at its largest step, on the pulse in cascade mode."""
    run, mode = REPRESENTATIVE
    two = [r for r in rows if r["system"] == "two FMUs"]
    ms = [r for r in rows if r["system"] == "MotionSystem"]
    written = []
    if two:
        bad = [r for r in two if r["verdict"] != "stable" or not r["spec6_all_pass"]]
        pick = min(bad, key=lambda r: r["step_ms"]) if bad else max(two, key=lambda r: r["step_ms"])
        h = pick["step_ms"] * 1e-3
        traj = simulate(plant, controller, run, mode, h=h, tag=f"_page_{pick['step_ms']}")
        written.append(traj.write_csv(out / f"step_sizes_two_fmus_{pick['step_ms']:g}ms_{run}_{mode}.csv"))
    if ms:
        pick = max(ms, key=lambda r: r["step_ms"])
        traj = simulate_motion_system(motion_system, run, mode, h=pick["step_ms"] * 1e-3, tag=f"_page_{pick['step_ms']}")
        written.append(traj.write_csv(out / f"step_sizes_motion_system_{pick['step_ms']:g}ms_{run}_{mode}.csv"))
    for p in written:
        log(f"wrote {p} (a representative run for the results page)")
    return written


def _severity(row: dict) -> tuple:
    """Orders the sweep's rows worst first: not stable before stable, then by overshoot."""
    unstable = row["verdict"] not in ("stable",)
    return (unstable, row.get("pulse", {}).get("heave_overshoot_pct", 0.0))


def write_robustness_runs(plant, controller, rows: list[dict], designs: dict, out: Path, log=print) -> list[Path]:
    """The pulse run of the sweep's worst case and of the robust design's worst case."""
    runnable = [r for r in rows if r["verdict"] != "failed"]
    picks = []
    if runnable:
        picks.append(max(runnable, key=_severity))
        robust = [r for r in runnable if r["design"] == "robust"]
        if robust and max(robust, key=_severity) is not picks[0]:
            picks.append(max(robust, key=_severity))
    written = []
    for r in picks:
        traj = simulate(plant, controller, "pulse", r["mode"], plant_parameters={"payload": r["payload"]},
                        controller_parameters={"design": designs[r["design"]]}, tag="_page_worst")
        path = out / f"robustness_worst_{r['design']}_payload{r['payload']:g}_{r['mode']}_pulse.csv"
        written.append(traj.write_csv(path))
        log(f"wrote {path} ({r['verdict']}; a representative run for the results page)")
    return written


def chain_trajectory(run) -> Trajectory:
    """A cueing chain's run (``ChainRun``: columns ``component.variable``) as the master's
    columns: the washout's references and MotionSystem's outputs."""
    source = {c: f"cueing.{c}" if c.endswith("_ref") and "[" not in c else f"motion.{c}" for c in COLUMNS[1:]}
    data = np.column_stack([run.time] + [run[source[c]] for c in COLUMNS[1:]])
    return Trajectory(data, COLUMNS, {"source": "cueing chain"})


def write_cueing_runs(runs: dict, out: Path, log=print) -> list[Path]:
    """``cueing_<manoeuvre>.csv`` for every chain run."""
    written = []
    for name, run in runs.items():
        written.append(chain_trajectory(run).write_csv(out / f"cueing_{name}.csv"))
    if written:
        log(f"wrote {', '.join(p.name for p in written)} (the platform's trajectories, for the results page)")
    return written
