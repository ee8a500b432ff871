"""``platform-cosim view RUN.csv -o view.html``: :func:`platform_cosim.viewer` from the
command line, the Python twin of the Rust CLI's ``platform view`` (the same page).

    platform-cosim view RUN.csv -o view.html [--fmu-dir DIR] [--title TEXT] [--rate N]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import PlatformError
from ..fmu_files import FMU_DIR_HELP
from .run_data import DEFAULT_RATE
from .run_view import view


def main(argv=None) -> int:
    """``platform-cosim view``: as ``platform view`` of the Rust CLI, from Python."""
    parser = argparse.ArgumentParser(
        prog="platform-cosim view",
        description="Writes the 3-D view of a run's CSV (the master's columns): the platform moving, the "
                    "reference pose as a ghost, the time series; one HTML file that opens from disk with no "
                    "network. The geometry is the plant FMU's.",
    )
    parser.add_argument("csv", type=Path, help="the run's CSV")
    parser.add_argument("-o", "--output", type=Path, required=True, help="the HTML file to write")
    parser.add_argument("--fmu-dir", type=Path, default=None, help=FMU_DIR_HELP)
    parser.add_argument("--title", default=None, help="the page's title (default: the CSV's file name)")
    parser.add_argument("--rate", type=float, default=DEFAULT_RATE, help="rows per second kept (default 100)")
    args = parser.parse_args(argv)
    try:
        path = view(args.csv, args.output, title=args.title, fmu_dir=args.fmu_dir, rate=args.rate)
    except PlatformError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
