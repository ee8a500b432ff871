"""The communication-step study: the two-FMU loop against MotionSystem at 1 … 60 ms.

    .venv/bin/platform-cosim step-sizes [--fmu-dir dist] [--out out]
        [--steps 1 2 3 4 5 10 60]

For each step h (ms) it runs, through fmpy:

* the two-FMU loop (``master.simulate``: Gauss-Seidel, the project's master, every FMU
  stepped by h, the reference sampled at each communication point);
* ``MotionSystem.fmu`` stepped by h (``motion_system.simulate_motion_system``, the reference
  held over each step);

each on the pulse run in ``cascade`` (heave plateau error, the issue's figure) and in
``joint`` (the worst joint plateau error, SPEC §6: < 0.1 mm), and on the sine run in
``cascade_ff`` (RMS error over t ≥ 10 s; ``cascade`` lags the sine by design, ~19 %, whatever
the step). Each (system, step) gets a verdict: ``end stop`` if a stroke reached 0 or the
stroke length, ``oscillates`` if the joint error of a pulse run does not decay on a plateau
(:func:`oscillates`), else ``stable``; and whether every SPEC §6 minimum result holds.

Prints a Markdown table and writes it to ``out/step_sizes.md`` and the numbers to
``out/step_sizes.json``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from ..masters.fmu import load_fmu
from ..masters.closed_loop import simulate
from .metrics import PLATEAU_ENDS, SINE_AMPLITUDES, compute_metrics, minimum_results
from ..masters.motion_system import MOTION_SYSTEM_FILE, simulate_motion_system

PLANT_FILE = "PneumaticPlatform.fmu"
CONTROLLER_FILE = "CascadeController.fmu"
DEFAULT_STEPS_MS = (1, 2, 3, 4, 5, 10, 60)
STROKE = 0.5  # m, the default piston stroke
RUNS = (("pulse", "cascade"), ("pulse", "joint"), ("sine", "cascade_ff"))

#: The decay test of :func:`oscillates`.
DECAY_LATE = 0.5  # s: the last 0.5 s of a plateau …
DECAY_EARLY = (2.0, 1.5)  # … against [end − 2.0, end − 1.5) s
DECAY_RATIO = 0.5  # a stable loop's joint error shrinks by more than this over 1.5 s …
DECAY_FLOOR = 1e-5  # m … unless it is already below 0.01 mm (the cascade's own residual)


def joint_error(traj) -> np.ndarray:
    """max over the three joints of |q_ref[i] − q[i]|, per row."""
    return np.max(np.abs(np.column_stack([traj[f"q_ref[{i}]"] - traj[f"q[{i}]"] for i in (1, 2, 3)])), axis=1)


def hit_end_stop(traj, stroke: float = STROKE) -> bool:
    q = np.column_stack([traj[f"q[{i}]"] for i in (1, 2, 3)])
    return bool(not np.isfinite(q).all() or q.min() <= 1e-9 or q.max() >= stroke - 1e-9)


def decay_ratios(traj) -> list[tuple[float, float]]:
    """Per plateau of a pulse run: (largest joint error over the plateau's last 0.5 s, over
    [end − 2.0, end − 1.5)) in m."""
    t = traj.time
    e = joint_error(traj)
    out = []
    for end in PLATEAU_ENDS:
        late = (t >= end - DECAY_LATE) & (t < end)
        early = (t >= end - DECAY_EARLY[0]) & (t < end - DECAY_EARLY[1])
        if not late.any() or not early.any():
            out.append((math.nan, math.nan))
        else:
            out.append((float(e[late].max()), float(e[early].max())))
    return out


def oscillates(traj) -> bool:
    """Whether a pulse run's joint loops fail to settle: on some plateau the joint error over
    its last 0.5 s is above 0.01 mm and more than half of what it was 1.5 s before.

    Measured (two-FMU loop, pulse): at 3 ms and 4 ms the error falls by 10–70× over those
    1.5 s (4 ms: a slow, well damped decay); at 4.5 ms and 5 ms it stays (ratio 0.7–0.95, a
    sustained oscillation of 1–15 mm); from 10 ms a stroke hits its end stop.
    """
    for late, early in decay_ratios(traj):
        if not (math.isfinite(late) and math.isfinite(early)):
            return True
        if late > DECAY_FLOOR and late > DECAY_RATIO * early:
            return True
    return False


def verdict(trajs: dict) -> str:
    """``end stop``, ``oscillates`` or ``stable`` for one system at one step (all its runs)."""
    if any(hit_end_stop(t) for t in trajs.values()):
        return "end stop"
    if any(oscillates(t) for (run, _), t in trajs.items() if run == "pulse"):
        return "oscillates"
    return "stable"


def measure(plant, controller, motion_system, steps_ms, log=print) -> list[dict]:
    rows = []
    for step_ms in steps_ms:
        h = step_ms * 1e-3
        for system in ("two FMUs", "MotionSystem"):
            trajs, metrics = {}, {}
            started = time.perf_counter()
            for run, mode in RUNS:
                if system == "two FMUs":
                    traj = simulate(plant, controller, run, mode, h=h, tag=f"_steps_{step_ms}")
                else:
                    traj = simulate_motion_system(motion_system, run, mode, h=h, tag=f"_steps_{step_ms}")
                trajs[(run, mode)] = traj
                metrics[(run, mode)] = compute_metrics(traj, run)
            criteria = minimum_results(metrics)
            pc, pj, sf = metrics[("pulse", "cascade")], metrics[("pulse", "joint")], metrics[("sine", "cascade_ff")]
            row = {
                "step_ms": step_ms,
                "system": system,
                "pulse_cascade_heave_plateau_error_mm": pc["plateau_error"]["heave"] * 1e3,
                "pulse_joint_worst_joint_plateau_error_mm": max(pj["joint_plateau_error"]) * 1e3,
                "sine_cascade_ff_heave_rms_mm": sf["rms_error"]["heave"] * 1e3,
                "sine_cascade_ff_worst_rms_percent": max(
                    100.0 * sf["rms_error"][a] / amp for a, amp in zip(("roll", "pitch", "heave"), SINE_AMPLITUDES)
                ),
                "verdict": verdict(trajs),
                "end_stop": {f"{r}/{m}": hit_end_stop(t) for (r, m), t in trajs.items()},
                "spec6_all_pass": all(c.passed for c in criteria),
                "spec6_failed": [c.describe() for c in criteria if not c.passed],
                "wall_time_s": time.perf_counter() - started,
            }
            rows.append(row)
            log(
                f"{system:12s} {step_ms:>3g} ms: {row['verdict']:10s} pulse/cascade heave "
                f"{row['pulse_cascade_heave_plateau_error_mm']:.4g} mm, sine/cascade_ff heave RMS "
                f"{row['sine_cascade_ff_heave_rms_mm']:.4g} mm ({row['wall_time_s']:.1f} s)"
            )
    return rows


def _g(v: float) -> str:
    return f"{v:.3g}" if math.isfinite(v) else str(v)


def markdown(rows: list[dict]) -> str:
    by = {(r["step_ms"], r["system"]): r for r in rows}
    steps = sorted({r["step_ms"] for r in rows})
    lines = [
        "| step | two FMUs: pulse heave plateau error (cascade) | two FMUs: sine heave RMS (cascade_ff) "
        "| two FMUs: worst joint plateau error (pulse, joint) | two FMUs | "
        "MotionSystem: pulse heave plateau error (cascade) | MotionSystem: sine heave RMS (cascade_ff) "
        "| MotionSystem: worst joint plateau error (pulse, joint) | MotionSystem |",
        "|---:|---:|---:|---:|---|---:|---:|---:|---|",
    ]
    for s in steps:
        cells = [f"{s:g} ms"]
        for system in ("two FMUs", "MotionSystem"):
            r = by.get((s, system))
            if r is None:
                cells += ["—"] * 4
                continue
            status = r["verdict"] + ("" if r["spec6_all_pass"] else "; docs/specification.md §6 fails")
            cells += [
                f"{_g(r['pulse_cascade_heave_plateau_error_mm'])} mm",
                f"{_g(r['sine_cascade_ff_heave_rms_mm'])} mm ({_g(r['sine_cascade_ff_worst_rms_percent'])} %)",
                f"{_g(r['pulse_joint_worst_joint_plateau_error_mm'])} mm",
                status,
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def largest_stable(rows: list[dict], system: str = "two FMUs", require_spec6: bool = False) -> float | None:
    """The largest step (ms) up to which every tested step of ``system`` is stable (and,
    with ``require_spec6``, meets every SPEC §6 minimum result)."""
    best = None
    for r in sorted((r for r in rows if r["system"] == system), key=lambda r: r["step_ms"]):
        if r["verdict"] != "stable" or (require_spec6 and not r["spec6_all_pass"]):
            break
        best = r["step_ms"]
    return best


def summary_line(rows: list[dict]) -> str:
    """The study's verdict in one sentence; "none of the tested steps" where even the smallest
    step a user asked for (``--steps``) fails."""

    def up_to(step: float | None) -> str:
        return "none of the tested steps" if step is None else f"{step:g} ms"

    return (
        f"Two-FMU loop: largest tested step up to which it is stable: {up_to(largest_stable(rows))}; "
        f"stable and meeting every docs/specification.md §6 minimum result: {up_to(largest_stable(rows, require_spec6=True))}. "
        f"MotionSystem: stable and meeting docs/specification.md §6 up to "
        f"{up_to(largest_stable(rows, 'MotionSystem', True))}."
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim step-sizes", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmu-dir", type=Path, default=None, help=FMU_DIR_HELP)
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory (default: out)")
    parser.add_argument("--steps", type=float, nargs="+", default=list(DEFAULT_STEPS_MS), help="steps in ms")
    args = parser.parse_args(argv)
    args.fmu_dir = runner_fmu_dir(args.fmu_dir, (PLANT_FILE, CONTROLLER_FILE, MOTION_SYSTEM_FILE))
    paths = [args.fmu_dir / f for f in (PLANT_FILE, CONTROLLER_FILE, MOTION_SYSTEM_FILE)]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print("error: missing artifact(s): " + ", ".join(missing), file=sys.stderr)
        return 2
    plant, controller, motion_system = (load_fmu(p) for p in paths)
    rows = measure(plant, controller, motion_system, args.steps)
    table = markdown(rows)
    stable = largest_stable(rows)
    accurate = largest_stable(rows, require_spec6=True)
    summary = summary_line(rows)
    failures = [f"- {r['system']} at {r['step_ms']:g} ms: {f}" for r in rows for f in r["spec6_failed"]]
    print()
    print(table)
    print()
    print(summary)
    args.out.mkdir(parents=True, exist_ok=True)
    md = [
        "# Communication step: the two-FMU loop against MotionSystem",
        "",
        "`.venv/bin/platform-cosim step-sizes` (fmpy). Pulse: heave plateau "
        "error in `cascade` (largest over the six plateaus of the mean |reference − true heave| over "
        "the last 0.5 s); worst joint plateau error in `joint`. Sine: heave RMS error over t ≥ 10 s in "
        "`cascade_ff`, in brackets the worst axis's RMS / amplitude. Verdict: `end stop` (a stroke "
        "reached 0 or 0.5 m), `oscillates` (the joint error does not decay on a pulse plateau), "
        "`stable`; and whether every docs/specification.md §6 minimum result holds.",
        "",
        table,
        "",
        summary,
    ]
    if failures:
        md += ["", "docs/specification.md §6 minimum results that fail:", ""] + failures
    (args.out / "step_sizes.md").write_text("\n".join(md) + "\n")
    (args.out / "step_sizes.json").write_text(
        json.dumps({"rows": rows, "largest_stable_ms": stable, "largest_stable_and_spec6_ms": accurate}, indent=2) + "\n"
    )
    print(f"\nWrote {args.out / 'step_sizes.md'} and {args.out / 'step_sizes.json'}")
    from ..viewer.study_runs import write_step_size_runs  # the results page's representative runs

    write_step_size_runs(plant, controller, motion_system, rows, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
