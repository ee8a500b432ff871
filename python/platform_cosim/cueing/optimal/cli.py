"""``platform-cosim cueing --optimal``: the bound, the best any cueing could do on a drive,
verified through MotionSystem.fmu and scored with the product's metric.

    platform-cosim cueing --optimal --dist dist --out out                      # the four manoeuvres
    platform-cosim cueing --optimal --vehicle tests/data/vehicle_cues/bump.csv --out out

writes ``out/cueing_bound.md``, ``out/cueing_bound.json`` and, per drive,
``out/cueing_bound_<drive>.png`` (vehicle, bound and no-motion perceived cues). The model of
MotionSystem is identified once per FMU and cached (``--cache``), and so is each drive's
bound (keyed by the FMU, the drive's cues and the settings): a second run is a look-up.
Exit status 1 if a verified bound is not safe (a stroke-margin or speed violation or an
end-stop contact), 2 on bad arguments or a missing FMU.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from ...errors import ArgumentError
from ...fmu_files import FMU_DIR_HELP, runner_fmu_dir
from ..chain import CUEING_FILE, MOTION_FILE, VEHICLE_FILE
from . import drives
from .classical import classical
from .identify import default_cache_dir
from .store import bound_for, markdown

MANOEUVRES = ("braking", "lane_change", "step_steer", "bump")


class Progress:
    """A one-line progress bar on stderr: drives × passes."""

    def __init__(self, total: int, stream=sys.stderr, width: int = 30):
        self.total, self.done, self.stream, self.width, self.t0 = total, 0, stream, width, time.perf_counter()

    def __call__(self, text: str, advance: int = 1) -> None:
        self.done = min(self.total, self.done + advance)
        filled = int(self.width * self.done / max(self.total, 1))
        elapsed = time.perf_counter() - self.t0
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                          f"{elapsed:5.0f} s  {text[:60]:<60}")
        self.stream.flush()
        if self.done >= self.total:
            self.stream.write("\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim cueing --optimal", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--optimal", action="store_true", help="(this command)")
    ap.add_argument("--dist", default=None, help=FMU_DIR_HELP)
    ap.add_argument("--out", default="out", help="directory of cueing_bound.md/.json and the figures (default: out)")
    ap.add_argument("--vehicle", action="append", default=[], metavar="FILE.csv",
                    help="a drive's vehicle cues (columns time,f_x,f_y,f_z,omega_x,omega_y,omega_z); repeatable. "
                         "Default: the four manoeuvres through the vehicle FMU")
    ap.add_argument("--manoeuvres", nargs="+", default=None, choices=list(MANOEUVRES), help="manoeuvres (default: all four)")
    ap.add_argument("--objective", choices=("rms", "squared"), default="rms",
                    help="rms: the metric itself, Σ RMS/threshold (default); squared: Σ squares")
    ap.add_argument("--cache", default=None, help=f"cache directory (default {default_cache_dir()})")
    ap.add_argument("--no-plots", action="store_true", help="write the tables only")
    args = ap.parse_args(argv)
    needed = (MOTION_FILE,) if args.vehicle else (MOTION_FILE, VEHICLE_FILE, CUEING_FILE)
    dist = Path(runner_fmu_dir(args.dist, needed))
    for f in needed:
        if not (dist / f).is_file():
            print(f"error: missing {dist / f}", file=sys.stderr)
            return 2
    from ..manoeuvres import cueing_parameter

    head_height = cueing_parameter(dist / CUEING_FILE, "head_height") if (dist / CUEING_FILE).is_file() else 0.6
    try:
        if args.vehicle:
            cues = {Path(p).stem: drives.read_vehicle_csv(p) for p in args.vehicle}
        else:
            cues = {m: drives.manoeuvre_cues(m, dist) for m in (args.manoeuvres or MANOEUVRES)}
    except ArgumentError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from .bound import REFINEMENTS

    bar = Progress(len(cues) * (REFINEMENTS + 1))
    t0 = time.perf_counter()
    results = {}
    for name, vehicle in cues.items():
        passes_seen = [0]

        def tick(done, total, text):
            bar(text)
            passes_seen[0] = done

        results[name] = bound_for(name, vehicle, dist / MOTION_FILE, head_height, objective=args.objective,
                                  cache_dir=args.cache, progress=tick)
        bar(f"{name}: verified {results[name]['ratio']:.3f}", advance=(REFINEMENTS + 1) - passes_seen[0])
        if (dist / CUEING_FILE).is_file():  # the classical washout on the same drive, beside it
            results[name]["classical"] = classical(vehicle, dist / CUEING_FILE, dist / MOTION_FILE, head_height)
    given = [a for a in (argv if argv is not None else sys.argv[1:]) if a != "--optimal"]
    meta = {"command": "platform-cosim cueing --optimal " + " ".join(given),
            "head_height": head_height, "objective": args.objective, "wall_time": time.perf_counter() - t0}
    report = {"meta": meta, "drives": results}
    (out / "cueing_bound.json").write_text(json.dumps(_jsonable(report), indent=1) + "\n")
    md = markdown(results, meta)
    (out / "cueing_bound.md").write_text(md)
    print(md)
    if not args.no_plots:
        from .plots import bound_figure

        for name in results:
            c = results[name].get("classical")
            path = bound_figure(results[name], out / f"cueing_bound_{name}.png", name,
                                classical=c and c["felt"], classical_ratio=c and c["ratio"])
            print(f"wrote {path}")
    unsafe = [n for n, r in results.items() if not r["safe"]]
    if unsafe:
        print(f"FAIL: the verified bound is not safe on {unsafe}", file=sys.stderr)
        return 1
    return 0


def _jsonable(x):
    import numpy as np

    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items() if not isinstance(v, np.ndarray)}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, np.generic):
        return _jsonable(x.item())
    return x


if __name__ == "__main__":
    sys.exit(main())
