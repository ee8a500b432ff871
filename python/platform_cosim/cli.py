"""The ``platform-cosim`` command: one console script whose subcommands are the package's runners.

    platform-cosim run --fmu-dir dist --out out      # the paper's runs (= python -m platform_cosim)
    platform-cosim step-sizes --help
    platform-cosim --version                          # the package's and the FMUs' versions

Each subcommand is a module with ``main(argv) -> int`` (its own argparse parser, its options,
``--help`` and exit status, unchanged); this module only picks the module from the first
argument and imports it then, so ``platform-cosim --help`` needs none of the runners' imports.
To add a subcommand, add one line to :data:`COMMANDS`. The name ``campaign`` is reserved
for the Dask campaigns (issue 21).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from .version import __version__, fmu_versions

#: subcommand → (module with ``main(argv) -> int``, one line for ``--help``).
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("platform_cosim.experiments.paper",
            "the paper's pulse and sine runs through the FMUs; checks the minimum results (= python -m platform_cosim)"),
    "step-sizes": ("platform_cosim.experiments.step_sizes", "communication-step study: two-FMU loop against MotionSystem"),
    "robustness": ("platform_cosim.experiments.robustness", "robustness sweep payload × mode × joint-controller design"),
    "decoupling": ("platform_cosim.experiments.decoupling", "decoupling study of cascade_ff (bumps, steps, chirps)"),
    "bench": ("platform_cosim.experiments.bench", "speed of the fmpy loop and of MotionSystem.fmu"),
    "cueing": ("platform_cosim.cueing.manoeuvres", "the four motion-cueing manoeuvres through the FMU chain"),
    "cueing-chain": ("platform_cosim.cueing.chain", "one manoeuvre through the cueing chain, written as .npz"),
    "vehicle-cues": ("platform_cosim.cueing.vehicle_cues", "the vehicle FMU's cues as CSV files for `platform cueing`"),
    "ssp": ("platform_cosim.masters.ssp", "writes the SSP packages PlatformLoop, MotionSystem, CueingChain"),
    "external-master": ("platform_cosim.masters.external", "runs an SSP in fmpy.ssp, libcosim or ECOS (a record .npz)"),
    "design-figures": ("platform_cosim.reports.design_figures", "the controller-design figures of docs/controller-design.md"),
    "build-vehicle-fmu": ("vehicle_fmu.build", "builds VehicleDynamics.fmu with pythonfmu (extra [vehicle])"),
    "page": ("platform_cosim.viewer.page", "the results page out/index.html: every run and study, each in 3-D"),
    "view": ("platform_cosim.viewer.command", "the 3-D view of one run's CSV, one HTML file (as `platform view`)"),
}  # fmt: skip


def version_lines() -> list[str]:
    """``platform-cosim VERSION`` and, for every FMU found (see :func:`platform_cosim.find_fmu`),
    its ``generationTool``."""
    lines = [f"platform-cosim {__version__}"]
    try:
        found = fmu_versions()
    except Exception as e:  # an unreadable FMU must not hide the package's version
        return lines + [f"FMUs: cannot read them: {e}"]
    if not found:
        from .fmu_files import HOW_TO_PROVIDE

        return lines + [f"FMUs: none found ({HOW_TO_PROVIDE})"]
    return lines + [f"{name}.fmu: {tool or 'no generationTool'} ({path})" for name, (path, tool) in found.items()]


def build_parser() -> argparse.ArgumentParser:
    width = max(map(len, COMMANDS))
    commands = "\n".join(f"  {name:{width}s}  {summary}" for name, (_, summary) in COMMANDS.items())
    parser = argparse.ArgumentParser(
        prog="platform-cosim",
        description="The runners of the pneumatic-platform FMUs (fmpy co-simulation, experiments, motion "
        "cueing, SSP packages), one subcommand each.\n\n`platform-cosim COMMAND --help` explains a command's "
        "options and exit status.",
        epilog="commands:\n" + commands,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="store_true", help="print the package's version and the FMUs' versions")
    parser.add_argument("command", nargs="?", choices=list(COMMANDS), metavar="COMMAND", help="one of the commands below")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """The console script; returns the subcommand's exit status (2 for a usage error)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in COMMANDS:
        module = importlib.import_module(COMMANDS[argv[0]][0])
        return module.main(argv[1:])
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # 0 after --help, 2 after an unknown command
        return e.code if isinstance(e.code, int) else 2
    if args.version:
        print("\n".join(version_lines()))
        return 0
    parser.print_usage(sys.stderr)
    print(f"{parser.prog}: error: a COMMAND is required: {', '.join(COMMANDS)}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
