"""The vehicle FMU's cues at the driver's head, per manoeuvre, as CSV files the Rust crate
reads (``platform cueing``): the in-process chain and the tuning of the washout run on the same
vehicle motion the FMU chain uses.

``platform-cosim vehicle-cues --dist dist --out out/vehicle`` writes
``<manoeuvre>.csv`` with the columns ``time,f_x,f_y,f_z,omega_x,omega_y,omega_z`` (SI, ISO 8855
vehicle axes), sampled every 10 ms, the vehicle cruising for the chain's warm-up first so that
t = 0 is where the recorded chain starts.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from .chain import DURATION, STEP, WARMUP, run_vehicle_isolated

HEADER = "time,f_x,f_y,f_z,omega_x,omega_y,omega_z"
CUES = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
#: The manoeuvres the washout is tuned and judged on (SPEC §9).
MANOEUVRES = ("braking", "lane_change", "step_steer", "bump")


def write_vehicle_cues(dist: str | Path, out: str | Path, manoeuvres=MANOEUVRES, h: float = STEP) -> list[Path]:
    """One CSV per manoeuvre; the vehicle runs ``WARMUP`` s longer and starts its manoeuvre
    that much later, as in the chain, and the rows start after the warm-up."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in manoeuvres:
        run = run_vehicle_isolated(name, dist, duration=DURATION[name] + WARMUP, h=h,
                                   parameters={"manoeuvre_start": WARMUP + 1.0})
        start = int(round(WARMUP / h))
        times = run.time[start:] - run.time[start]
        columns = np.column_stack([times] + [run[f"vehicle.{c}"][start:] for c in CUES])
        path = out / f"{name}.csv"
        with path.open("w") as f:
            f.write(HEADER + "\n")
            for row in columns.tolist():
                f.write(",".join(map(repr, row)) + "\n")
        written.append(path)
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim vehicle-cues", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dist", default=None, help="directory with VehicleDynamics.fmu " + FMU_DIR_HELP[FMU_DIR_HELP.index("("):])
    parser.add_argument("--out", default="out/vehicle", help="directory for the CSV files")
    args = parser.parse_args(argv)
    args.dist = runner_fmu_dir(args.dist, ["VehicleDynamics.fmu"])
    for path in write_vehicle_cues(args.dist, args.out):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
