"""Runs a simulation campaign: many samples through the FMUs, one dask task each.

    .venv/bin/platform-cosim campaign FILE [--out out/campaigns]
        [--serial | --scheduler ADDRESS | --workers N] [--fmu-dir DIR] [--traces] [--limit N]

FILE is a campaign file (TOML; the schema is in docs/campaigns.md; campaigns/ ships
tolerances.toml, robustness.toml, demo.toml, cueing_drives.toml): the system (the two-FMU
loop, MotionSystem, or the cueing chain on recorded drives), the runs, the communication step, the parameters (fixed, a grid, random distributions with a
seed) and the metrics to keep. Every sample runs as one task: by default on a new
LocalCluster with one single-threaded worker process per core; --scheduler uses a running
cluster (`dask scheduler`, then `dask worker tcp://HOST:PORT` on each machine, all with this
package installed); --serial runs in this process without dask (the same results, bit for
bit).

Writes OUT/NAME.rows.jsonl (one line per sample as it finishes: a rerun resumes from it),
OUT/NAME.parquet and OUT/NAME.csv (one row per sample: parameters, seed, key, metrics,
requirement checks, status, the FMU's messages when it failed), OUT/NAME.summary.md and .json
(percentiles, the fraction of samples failing each SPEC §6 / issue 14 requirement), and with
[metrics] figure = [...] the figure OUT/NAME.png. With --traces every run's trajectory goes to
OUT/NAME_traces/ (on a cluster: the workers must see OUT). A campaign with kind = "tuning" is
run by platform_cosim.campaign.tuning.

Exit status:
  0  every sample ran, and every requirement checked passes on every sample it applies to
  1  a sample failed or was lost, or a requirement fails on some sample (see the summary),
     or the campaign could not run (an FMU refuses, an output cannot be written)
  2  a usage error: a bad option or campaign file (named, with the key and what is wrong)
  3  every sample ran, but no requirement applies to any of them (e.g. runs cut short)
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..errors import PlatformError
from .schema import CampaignError, load

EXIT_PASS, EXIT_FAIL, EXIT_USAGE, EXIT_NOTHING_CHECKED = 0, 1, 2, 3


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be ≥ 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    doc = __doc__.split("\n\n")
    parser = argparse.ArgumentParser(
        prog="platform-cosim campaign",
        description="\n\n".join([doc[0], *doc[2:-1]]),
        epilog=doc[-1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("file", type=Path, metavar="FILE", help="the campaign file (TOML)")
    parser.add_argument("--out", type=Path, default=Path("out/campaigns"),
                        help="output directory, created if missing (default: out/campaigns)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--serial", action="store_true", help="run every sample in this process, without dask")
    where.add_argument("--scheduler", metavar="ADDRESS", help="a running dask scheduler, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--workers", type=_positive_int, default=None, metavar="N",
                        help="worker processes of the LocalCluster (default: one per core)")
    parser.add_argument("--fmu-dir", type=Path, default=None, help="the FMUs' folder (default: the file's system.fmu_dir)")
    parser.add_argument("--traces", action="store_true", help="write every run's trajectory CSV to OUT/NAME_traces/")
    parser.add_argument("--limit", type=_positive_int, default=None, metavar="N",
                        help="run only the first N samples (a quick look; the rest resume later)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.workers is not None and (args.serial or args.scheduler):
            parser.error("--workers sizes the LocalCluster: it cannot be combined with --serial or --scheduler")
        if args.out.exists() and not args.out.is_dir():
            parser.error(f"--out: {args.out} exists and is not a directory")
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else EXIT_USAGE
    try:
        campaign = load(args.file)
        if campaign.kind == "sweep":
            from .engine import prepare

            prepare(campaign, args.fmu_dir)  # every check that needs the FMUs, before a cluster starts
    except CampaignError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    try:
        return run(campaign, args)
    except CampaignError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except PlatformError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_FAIL
    except OSError as e:
        where = f": {e.filename}" if e.filename else ""
        print(f"error: {e.strerror or e}{where}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        print(f"\ninterrupted: the finished samples are in {args.out}; run the same command again to resume",
              file=sys.stderr)
        return 130


def _client(args):
    from contextlib import nullcontext

    from .engine import connect

    return nullcontext(None) if args.serial else connect(args.scheduler, args.workers)


def run(campaign, args) -> int:
    args.out.mkdir(parents=True, exist_ok=True)
    if campaign.kind == "tuning":
        try:
            from . import tuning
        except ImportError as e:
            raise CampaignError(f"{campaign.path}: kind = \"tuning\": tuning campaigns need "
                                f"platform_cosim.campaign.tuning ({e})") from None
        with _client(args) as client:
            return int(tuning.run_tuning_campaign(campaign.raw, client, args.out))
    from . import summary as summary_mod
    from .engine import run_sweep

    if args.limit is not None:
        campaign = _limited(campaign, args.limit)
    started = time.perf_counter()
    with _client(args) as client:
        rows = run_sweep(campaign, client, args.out, fmu_dir=args.fmu_dir, traces=args.traces,
                         progress=not args.no_progress)
    wall = time.perf_counter() - started
    summary = summary_mod.summarize(rows, campaign.parameter_names)
    written = summary_mod.write(summary, args.out, campaign.name)
    written = [args.out / f"{campaign.name}.parquet", args.out / f"{campaign.name}.csv", *written]
    if campaign.figure:
        from .figures import plot_campaign

        written.append(plot_campaign(rows, campaign.figure, args.out / f"{campaign.name}.png", campaign.name,
                                     campaign.parameter_names))
    print()
    print(summary_mod.short(summary))
    print(f"\n{len(rows)} samples in {wall:.1f} s; wrote " + ", ".join(str(p) for p in written))
    status = summary["status"]
    failing = [n for n, c in summary["requirements"].items() if c["failing"]]
    applied = [n for n, c in summary["requirements"].items() if c["samples"]]
    if status["failed"] or status["lost"] or failing:
        print(f"RESULT: FAILED: {status['failed']} failed and {status['lost']} lost samples, "
              f"{len(failing)} requirement(s) failing on some sample (see {args.out / (campaign.name + '.summary.md')})")
        return EXIT_FAIL
    if not applied:
        print("RESULT: NOTHING CHECKED: every sample ran, but no requirement applies to them")
        return EXIT_NOTHING_CHECKED
    print(f"RESULT: every sample ran and all {len(applied)} requirements pass on every sample they apply to")
    return EXIT_PASS


def _limited(campaign, limit: int):
    """The campaign with only its first ``limit`` samples (in plan order)."""
    import dataclasses

    return dataclasses.replace(campaign, limit=limit)


if __name__ == "__main__":
    sys.exit(main())
