"""Runs the paper's experiments through the FMUs and checks the minimum results of docs/specification.md §6.

    platform-cosim run [--fmu-dir dist] [--fmi 2|3] [--out out] [--cli target/release/platform]
        [--runs pulse sine] [--modes joint cascade cascade_ff]
        [--motion-system-step 0.01 | --no-motion-system] [--duration SECONDS]

Every run goes through the two-FMU loop at 1 ms (docs/specification.md §6) and, beside it,
through MotionSystem.fmu at a 10 ms communication step (§8; reference held over each step); the
minimum results are applied to both. The metrics (with overshoot and settling time of every
pulse edge) go to OUT/metrics.md and OUT/metrics.json, the trajectories to OUT/*.csv, the
figures to OUT/*.png.

Exit status:
  0  every minimum result checked passes (for the two-FMU loop and for MotionSystem; and,
     with --cli, every two-FMU run matches the Rust in-process run to 1e-9)
  1  a minimum result fails, a run differs from the Rust CLI's, or a run fails (an FMU
     refuses a value, an output cannot be written): one line on stderr says why
  2  a usage error: a bad option value or a missing FMU, named in the message
  3  nothing failed, but no minimum result was checked: the selected runs and modes have
     none (they exist for pulse/joint, pulse/cascade and sine/cascade_ff), or --duration
     changed the runs they are defined on
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from ..reports import plots
from ..errors import ArgumentError, FmuNotFoundError, PlatformError
from ..fmu_files import FMU_DIR_HELP, find_fmu_dir
from ..masters.fmu import load_fmu, standard_dir
from ..masters.closed_loop import simulate
from .metrics import compute_metrics, minimum_results
from ..masters.motion_system import MOTION_SYSTEM_FILE, simulate_motion_system
from .references import MODES, RUNS
from ..reports.tables import MODE_ORDER, criteria_lines, markdown_table, text_table
from ..masters.timing import positive_seconds, record_count

PLANT_FILE = "PneumaticPlatform.fmu"
CONTROLLER_FILE = "CascadeController.fmu"
CLI_TOLERANCE = 1e-9
MS_STEP = 10e-3  # s: MotionSystem's communication step in these runs
TWO_FMU_STEP = 1e-3  # s: the two-FMU loop's step (docs/specification.md §6)
SPEC_REF = "docs/specification.md §6"

EXIT_PASS, EXIT_FAIL, EXIT_USAGE, EXIT_NOTHING_CHECKED = 0, 1, 2, 3
#: The (run, mode) pairs that have minimum results (docs/specification.md §6).
CHECKED_PAIRS = (("pulse", "joint"), ("pulse", "cascade"), ("sine", "cascade_ff"))


def ms_label(mode: str, step: float) -> str:
    """The column label of a MotionSystem run in the tables."""
    return f"{mode} (MotionSystem {step * 1e3:g} ms)"


def _ms_vs_two(ms_traj, two_traj) -> float:
    """Largest |difference| of the plant outputs at MotionSystem's points, against the
    two-FMU 1 ms rows at the same instants: 0 wherever the controller sees the same
    reference (the pulse, constant over each 10 ms step; the cascade modes, which sample it at
    their 60 ms task instants, all communication points); the sine in joint mode differs by
    its reference being held over 10 ms (SPEC §8)."""
    import numpy as np

    k = np.rint(ms_traj.time / 1e-3).astype(int)
    keep = (np.abs(k * 1e-3 - ms_traj.time) <= 1e-9) & (k < len(two_traj))
    return float(np.max(np.abs(ms_traj.data[keep, 4:13] - two_traj.data[k[keep], 4:13]), initial=0.0))


def _undefined(value) -> bool:
    """A metric that is not defined: ``None`` (JSON null) or NaN (a window without rows)."""
    return value is None or (isinstance(value, float) and math.isnan(value))


def _metrics_close(a, b, tol: float) -> list[str]:
    """Differences beyond ``tol`` between two metric dicts (same layout), as messages: for
    the keys both report (plateau, joint plateau, RMS and max errors), every value, key by
    key; one side defining a value the other does not (None or NaN) is a difference."""
    problems = []

    def walk(x, y, path):
        if _undefined(x) or _undefined(y):
            if not (_undefined(x) and _undefined(y)):
                problems.append(f"{path}: {x!r} vs {y!r}")
            return
        if isinstance(x, dict) and isinstance(y, dict):
            if set(x) != set(y):
                problems.append(f"{path}: keys {sorted(x)} vs {sorted(y)}")
            for key in x:
                if key in y:
                    walk(x[key], y[key], f"{path}.{key}")
        elif isinstance(x, (list, tuple)) and isinstance(y, (list, tuple)):
            if len(x) != len(y):
                problems.append(f"{path}: {len(x)} values vs {len(y)}")
            for i, (xi, yi) in enumerate(zip(x, y)):
                walk(xi, yi, f"{path}[{i}]")
        elif isinstance(x, (int, float)) and isinstance(y, (int, float)):
            if not (abs(x - y) <= tol):
                problems.append(f"{path}: {x!r} vs {y!r}")
        else:
            problems.append(f"{path}: {x!r} vs {y!r}")

    for key in ("plateau_error", "joint_plateau_error", "rms_error", "max_error"):
        walk(a.get(key), b.get(key), key)
    return problems


def _positive_seconds(text: str) -> float:
    """argparse type: a finite number of seconds > 0 (:func:`timing.positive_seconds`)."""
    try:
        return positive_seconds(text, "the value")
    except ArgumentError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _duration(text: str) -> float:
    """argparse type of --duration: seconds > 0 that the two-FMU loop at 1 ms records in at
    most MAX_RECORDS rows (the Rust CLI's limit), so a mistyped 1e9 is a usage error."""
    value = _positive_seconds(text)
    try:
        record_count(value, TWO_FMU_STEP, "the two-FMU loop")
    except ArgumentError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return value


def build_parser(prog: str = "platform-cosim run") -> argparse.ArgumentParser:
    doc = __doc__.split("\n\n")
    epilog = next(part for part in doc if part.startswith("Exit status:"))
    parser = argparse.ArgumentParser(
        prog=prog,
        description=doc[0] + "\n\n" + doc[2],
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--fmu-dir", type=Path, default=None,
                        help=f"directory with {PLANT_FILE}, {CONTROLLER_FILE} and {MOTION_SYSTEM_FILE}; "
                             + FMU_DIR_HELP.replace("directory with the FMUs ", ""))
    parser.add_argument("--fmi", type=int, choices=(2, 3), default=None,
                        help="the FMI standard of the FMUs: 3 takes them from FMU_DIR/fmi3/ when that folder exists "
                             "(fmu-build's layout), else from FMU_DIR; refused if a file is of the other standard "
                             "(default: whichever the files in FMU_DIR are)")
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory, created if missing (default: out)")
    parser.add_argument("--cli", type=Path, default=None,
                        help="the Rust CLI (target/release/platform) to compare every two-FMU run against (optional)")
    parser.add_argument("--runs", nargs="+", choices=sorted(RUNS), default=["pulse", "sine"], metavar="RUN",
                        help=f"runs to simulate: {', '.join(sorted(RUNS))} (default: both)")
    parser.add_argument("--modes", nargs="+", choices=list(MODES), default=list(MODE_ORDER), metavar="MODE",
                        help=f"controller modes: {', '.join(MODES)} (default: all)")
    parser.add_argument("--motion-system-step", type=_positive_seconds, default=MS_STEP, metavar="SECONDS",
                        help="communication step (s) of the MotionSystem runs (default 0.01)")
    parser.add_argument("--no-motion-system", action="store_true", help="run the two-FMU loop only")
    parser.add_argument("--duration", type=_duration, default=None, metavar="SECONDS",
                        help="simulate every run for this long instead of its own duration (26 s pulse, 40 s sine), "
                             "for a quick look; no minimum result is checked then (exit 3)")
    return parser


def _check_args(parser: argparse.ArgumentParser, args) -> None:
    """The checks argparse's types cannot make; each failure exits 2 naming the option."""
    wanted = [PLANT_FILE, CONTROLLER_FILE] + ([] if args.no_motion_system else [MOTION_SYSTEM_FILE])
    if args.fmu_dir is None:
        try:
            args.fmu_dir = find_fmu_dir(wanted)
        except FmuNotFoundError as e:
            parser.error(f"--fmu-dir not given and {e}")
    if args.fmi == 3 and standard_dir(args.fmu_dir, 3).is_dir():
        args.fmu_dir = standard_dir(args.fmu_dir, 3)
    if not args.fmu_dir.is_dir():
        parser.error(f"--fmu-dir: {args.fmu_dir} is not a directory (build the FMUs into dist/ first)")
    missing = [name for name in wanted if not (args.fmu_dir / name).is_file()]
    if missing:
        parser.error(f"--fmu-dir: missing FMU(s) in {args.fmu_dir}: {', '.join(missing)}")
    if args.out.exists() and not args.out.is_dir():
        parser.error(f"--out: {args.out} exists and is not a directory")
    if args.cli is not None and not args.cli.is_file():
        parser.error(f"--cli: {args.cli} is not a file (cargo build --release --bin platform)")
    if args.cli is not None and args.duration is not None:
        parser.error("--duration cannot be combined with --cli (the comparison is over the full runs)")
    if not args.no_motion_system:
        longest = args.duration if args.duration is not None else max(RUNS[r].duration for r in args.runs)
        try:
            record_count(longest, args.motion_system_step, "MotionSystem")
        except ArgumentError as e:
            parser.error(f"--motion-system-step {args.motion_system_step:g}: {e}")


def main(argv=None, prog: str = "platform-cosim run") -> int:
    """The runner; returns the exit status (see the module doc), also for usage errors."""
    parser = build_parser(prog)
    try:
        args = parser.parse_args(argv)
        _check_args(parser, args)
    except SystemExit as e:  # argparse's exit: 0 after --help, 2 after a usage error
        return e.code if isinstance(e.code, int) else EXIT_USAGE
    try:
        return run_experiments(args)
    except PlatformError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_FAIL
    except OSError as e:  # an output that cannot be written
        where = f": {e.filename}" if e.filename else ""
        print(f"error: {e.strerror or e}{where}", file=sys.stderr)
        return EXIT_FAIL


def run_experiments(args) -> int:
    """Runs, reports and checks; returns the exit status."""
    plant_path = args.fmu_dir / PLANT_FILE
    controller_path = args.fmu_dir / CONTROLLER_FILE
    ms_path = args.fmu_dir / MOTION_SYSTEM_FILE
    plant = load_fmu(plant_path, fmi_version=args.fmi)
    controller = load_fmu(controller_path, fmi_version=args.fmi)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    trajs = {}
    metrics = {}
    cli_report = {}
    ms_fmu = None if args.no_motion_system else load_fmu(ms_path, fmi_version=args.fmi)
    ms_trajs, ms_metrics, ms_report = {}, {}, {}
    ok = True

    for run in args.runs:
        for mode in args.modes:
            started = time.perf_counter()
            traj = simulate(plant, controller, run, mode, stop_time=args.duration)
            elapsed = time.perf_counter() - started
            trajs[(run, mode)] = traj
            metrics[(run, mode)] = compute_metrics(traj, run)
            written.append(traj.write_csv(out / f"{run}_{mode}.csv"))
            warn = traj.meta["plant_warnings"] + traj.meta["controller_warnings"]
            line = f"{run:5s} / {mode:10s}: {len(traj)} steps through the FMUs in {elapsed:6.2f} s"
            if warn:
                line += f" ({warn} steps returned fmi2Warning)"
            if args.cli is not None:
                from ..masters.rust_cli import run_cli

                cli_traj, cli_metrics = run_cli(args.cli, run, mode, out / "cli" / f"{run}_{mode}.csv")
                diffs = traj.max_abs_diff(cli_traj) if len(cli_traj) == len(traj) else None
                worst = max(diffs.values()) if diffs else math.inf
                cli_ok = worst <= CLI_TOLERANCE
                own = compute_metrics(cli_traj, run)
                metric_problems = _metrics_close(cli_metrics, own, CLI_TOLERANCE)
                cli_report[f"{run}_{mode}"] = {
                    "rows_fmu": len(traj),
                    "rows_cli": len(cli_traj),
                    "max_abs_diff": diffs,
                    "matches": cli_ok,
                    "cli_metrics": cli_metrics,
                    "cli_metrics_vs_python_metrics_of_cli_csv": metric_problems,
                }
                ok &= cli_ok and not metric_problems
                line += f"; vs Rust CLI: max |diff| = {worst:.3g} ({'ok' if cli_ok else 'MISMATCH'})"
                if metric_problems:
                    line += f"; CLI metrics differ from ours: {metric_problems}"
            print(line, flush=True)
            if not args.no_motion_system:
                step = args.motion_system_step
                started = time.perf_counter()
                ms_traj = simulate_motion_system(ms_fmu, run, mode, h=step, stop_time=args.duration)
                elapsed = time.perf_counter() - started
                ms_trajs[(run, mode)] = ms_traj
                ms_metrics[(run, mode)] = compute_metrics(ms_traj, run)
                written.append(ms_traj.write_csv(out / f"{run}_{mode}_motion_system.csv"))
                diff = _ms_vs_two(ms_traj, traj)
                ms_report[f"{run}_{mode}"] = {"max_abs_diff_plant_outputs_vs_two_fmu_1ms": diff}
                line = (
                    f"{run:5s} / {mode:10s}: {len(ms_traj)} steps of {step * 1e3:g} ms through MotionSystem in "
                    f"{elapsed:6.2f} s; plant outputs vs the two-FMU 1 ms run: max |diff| = {diff:.3g}"
                )
                if ms_traj.meta["warnings"]:
                    line += f" ({ms_traj.meta['warnings']} steps returned fmi2Warning)"
                print(line, flush=True)

    if args.duration is None:
        criteria = minimum_results(metrics)
        ms_criteria = minimum_results(ms_metrics)
    else:  # the minimum results are defined on the full runs only
        criteria, ms_criteria = [], []
    for c in ms_criteria:
        c.mode = ms_label(c.mode, args.motion_system_step)
    labels = list(args.modes)
    table_metrics = dict(metrics)
    if ms_metrics:
        labels += [ms_label(m, args.motion_system_step) for m in args.modes]
        table_metrics.update({(r, ms_label(m, args.motion_system_step)): v for (r, m), v in ms_metrics.items()})
    print()
    print(f"Metrics of {SPEC_REF} (error = reference − true pose): the two-FMU loop at 1 ms"
          + (f", beside MotionSystem at {args.motion_system_step * 1e3:g} ms" if ms_metrics else ""))
    print(text_table(table_metrics, labels))
    print()
    not_checked = _nothing_checked_reason(args, criteria + ms_criteria)
    print(f"Minimum results ({SPEC_REF}), the two-FMU loop at 1 ms:")
    for line in criteria_lines(criteria) or [f"none checked: {not_checked}"]:
        print("  " + line)
    ok &= all(c.passed for c in criteria)
    if ms_metrics:
        print(f"Minimum results, MotionSystem at {args.motion_system_step * 1e3:g} ms:")
        for line in criteria_lines(ms_criteria) or [f"none checked: {not_checked}"]:
            print("  " + line)
        ok &= all(c.passed for c in ms_criteria)

    json_path = out / "metrics.json"
    json_path.write_text(
        json.dumps(
            {
                "metrics": {f"{r}_{m}": v for (r, m), v in metrics.items()},
                "minimum_results": [c.as_dict() for c in criteria],
                "minimum_results_not_checked": not_checked,
                "rust_cli_comparison": cli_report or None,
                "wall_time_s": {f"{r}_{m}": t.meta["wall_time"] for (r, m), t in trajs.items()},
                "motion_system": None
                if not ms_metrics
                else {
                    "communication_step_s": args.motion_system_step,
                    "metrics": {f"{r}_{m}": v for (r, m), v in ms_metrics.items()},
                    "minimum_results": [c.as_dict() for c in ms_criteria],
                    "vs_two_fmu_1ms": ms_report,
                    "wall_time_s": {f"{r}_{m}": t.meta["wall_time"] for (r, m), t in ms_trajs.items()},
                },
            },
            indent=2,
        )
        + "\n"
    )
    written.append(json_path)
    md_path = out / "metrics.md"
    md = [f"# Metrics of {SPEC_REF} (co-simulation of the two FMUs)", "", "Error = reference − true pose."]
    md += [
        "",
        "Heave overshoot: how far the true heave goes beyond the new reference value after an edge, in % of the "
        "step; settling time: from the edge until the true heave stays within ±2 % of the step around the "
        "reference up to the next edge (\"not settled\" if it never does). Units: mm, deg, %, s as listed.",
    ]
    if ms_metrics:
        md[0] = f"# Metrics of {SPEC_REF} (the two FMUs at 1 ms; MotionSystem at a longer step)"
        md += [
            "",
            f"Columns `MODE`: the two-FMU loop, Gauss-Seidel, 1 ms. Columns `MODE (MotionSystem "
            f"{args.motion_system_step * 1e3:g} ms)`: MotionSystem.fmu stepped by {args.motion_system_step * 1e3:g} ms, "
            "the reference held over each step, metrics from the rows at its communication points.",
        ]
    md += ["", markdown_table(table_metrics, labels)]
    none = [f"- none checked: {not_checked}"]
    md += ["", "## Minimum results", ""] + ([f"- {line}" for line in criteria_lines(criteria)] or none)
    if ms_metrics:
        md += ["", f"## Minimum results, MotionSystem at {args.motion_system_step * 1e3:g} ms", ""]
        md += [f"- {line}" for line in criteria_lines(ms_criteria)] or none
        md += ["", "Plant outputs of MotionSystem against the two-FMU 1 ms run at the same instants:", ""]
        md += [f"- {key}: max |diff| = {rep['max_abs_diff_plant_outputs_vs_two_fmu_1ms']:.3g}" for key, rep in ms_report.items()]
    if cli_report:
        md += ["", "## Comparison with the Rust in-process closed loop", ""]
        for key, rep in cli_report.items():
            worst = max(rep["max_abs_diff"].values()) if rep["max_abs_diff"] else math.inf
            md.append(f"- {key}: max |FMU − CLI| over all columns = {worst:.3g} ({'ok' if rep['matches'] else 'MISMATCH'})")
    md_path.write_text("\n".join(md) + "\n")
    written.append(md_path)

    written += plots.write_paper_figures(trajs, out, args.modes)

    print()
    print("Wrote:")
    for p in written:
        print(f"  {p}")
    print()
    if not ok:
        print("RESULT: FAILED (see above)")
        return EXIT_FAIL
    if not_checked:
        print(f"RESULT: NOTHING CHECKED — no minimum result of {SPEC_REF} was checked: {not_checked}")
        return EXIT_NOTHING_CHECKED
    n = len(criteria) + len(ms_criteria)
    print(f"RESULT: all {n} minimum results checked pass ({SPEC_REF})")
    return EXIT_PASS


def _nothing_checked_reason(args, criteria) -> str | None:
    """Why no minimum result was checked (``None`` when some were)."""
    if criteria:
        return None
    chosen = [(r, m) for r in args.runs for m in args.modes]
    if not any(pair in CHECKED_PAIRS for pair in chosen):
        pairs = ", ".join(f"{r}/{m}" for r, m in CHECKED_PAIRS)
        names = ", ".join(f"{r}/{m}" for r, m in chosen)
        return f"the selected runs/modes ({names}) have none; they exist for {pairs}"
    return f"--duration {args.duration:g} s changes the runs, and the minimum results are defined on the full runs"


if __name__ == "__main__":
    sys.exit(main())
