"""Issue 22's comparison table: per manoeuvre and per axis, the RMS perceived error and the
correlation of the perceived cues (as the motion-cueing literature reports them), and the
summed-error ratio to no motion, for the classical washout, the predictive planner without
preview, the predictive planner with preview, and the bound (the perfect-foresight optimum,
``platform-cosim cueing --optimal``, from its cache of verified results).

The three algorithms run through the crate's in-process chain at 1 ms (``platform cueing
--json``: MotionCueing's defaults, plant and controller in ``cascade_ff``, the platform's true
motion at the head), the product's own metric. The bound is computed only by ``platform-cosim
cueing --optimal`` (minutes a drive); this module reads its cache and never solves it, so a
drive whose bound is not cached is shown without one and named in the output.

    PYTHONPATH=python .venv/bin/python -m platform_cosim.cueing.comparison \\
        --cli target/release/platform --dist dist --out out/cueing_comparison.md
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from .metrics import AXES

#: The perception thresholds the summed error weighs each axis with (SPEC §9: 0.1 m/s², 3°/s).
THRESHOLDS = {"f_x": 0.1, "f_y": 0.1, "f_z": 0.1, "omega_x": math.radians(3.0), "omega_y": math.radians(3.0)}
MANOEUVRES = ("braking", "lane_change", "step_steer", "bump")
#: The columns: (label, extra ``platform cueing`` arguments).
ALGORITHMS = (
    ("classical", ["--set", "algorithm=1"]),
    ("predictive", ["--set", "algorithm=2"]),
    ("predictive, preview", ["--set", "algorithm=2", "--preview"]),
)
#: Below these no-motion RMS errors an axis carries no cue worth a correlation (as the bound's table).
CUE_FLOOR = {"f_x": 0.01, "f_y": 0.01, "f_z": 0.01, "omega_x": math.radians(0.1), "omega_y": math.radians(0.1)}


def run_chain(cli: Path, csv: Path, extra: list[str], gravity: float = 9.81) -> dict:
    """``platform cueing --json`` on one manoeuvre: ``{"ratio", "axes": {axis: {"rms",
    "correlation", "no_motion_rms"}}}``."""
    cmd = [str(cli), "cueing", "--json", "--set", f"gravity={gravity}", "--vehicle", str(csv), *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {proc.returncode}: {proc.stderr.strip()}")
    m = json.loads(proc.stdout)["manoeuvres"][0]
    axes = {a: {"rms": c["rms_perceived_error"], "correlation": c["correlation"],
                "no_motion_rms": n["rms_perceived_error"]}
            for a, c, n in zip(AXES, m["cueing"], m["no_motion"])}
    return {"ratio": m["summed_perceived_error"] / m["summed_no_motion"], "axes": axes,
            "end_stop_contacts": m["end_stop_contacts"], "solver_fallbacks": m["solver_fallbacks"]}


def cached_bound(csv: Path, dist: Path, cache_dir: Path | None = None) -> dict | None:
    """The verified bound of ``csv`` from ``platform-cosim cueing --optimal``'s cache (the same
    key: MotionSystem.fmu's bytes, the drive, the head height), or ``None`` if not cached."""
    from .manoeuvres import cueing_parameter
    from .optimal import drives, store
    from .optimal.identify import default_cache_dir

    fmu = dist / "MotionSystem.fmu"
    cueing = dist / "MotionCueing.fmu"
    head_height = cueing_parameter(cueing, "head_height") if cueing.is_file() else 0.6
    vehicle = drives.read_vehicle_csv(csv)
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = cache / f"bound-{store.drive_key(vehicle, fmu, head_height, 'rms')}.npz"
    if not path.is_file():
        return None
    rec = store.load(path)
    axes = {a: {"rms": rec["axes"][a]["rms_perceived_error"], "correlation": rec["axes"][a]["correlation"],
                "no_motion_rms": rec["axes"][a]["no_motion_rms"]} for a in AXES}
    return {"ratio": rec["ratio"], "axes": axes, "file": path.name}


def _r(x) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:+.2f}"


def markdown(results: dict[str, dict[str, dict | None]]) -> str:
    """The tables: the ratio per manoeuvre and algorithm, then per axis RMS (in threshold units
    and SI) and correlation."""
    labels = [a for a, _ in ALGORITHMS] + ["bound"]
    lines = ["| manoeuvre | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    for name, row in results.items():
        lines.append(f"| {name} | " + " | ".join("—" if row.get(k) is None else f"{row[k]['ratio']:.3f}"
                                                  for k in labels) + " |")
    lines += ["", "Per axis: RMS perceived error (m/s² for f, rad/s for ω) and, in brackets, the Pearson "
              "correlation of the perceived simulator and vehicle cues (— where the vehicle gives the axis "
              "no cue: its no-motion RMS below 0.01 m/s² or 0.1°/s).", "",
              "| manoeuvre | axis | no motion | " + " | ".join(labels) + " |",
              "|---|---|---:|" + "---:|" * len(labels)]
    for name, row in results.items():
        first = next(v for v in row.values() if v is not None)
        for axis in AXES:
            base = first["axes"][axis]["no_motion_rms"]
            cells = []
            for k in labels:
                v = row.get(k)
                if v is None:
                    cells.append("—")
                    continue
                a = v["axes"][axis]
                corr = a["correlation"] if base >= CUE_FLOOR[axis] else None
                cells.append(f"{a['rms']:.4f} ({_r(corr)})")
            lines.append(f"| {name} | {axis} | {base:.4f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def compare(cli: Path, data: Path, dist: Path, manoeuvres=MANOEUVRES, log=print, cache_dir=None) -> dict:
    """Every manoeuvre of ``manoeuvres`` (``data/NAME.csv``) by the three algorithms and the
    bound of ``dist``'s MotionSystem.fmu from the cache (``cache_dir``; default the bound's)."""
    results = {}
    total = len(manoeuvres) * (len(ALGORITHMS) + 1)
    done = 0
    for name in manoeuvres:
        csv = data / f"{name}.csv"
        row = {}
        for label, extra in ALGORITHMS:
            row[label] = run_chain(cli, csv, extra)
            done += 1
            log(f"[{done}/{total}] {name}, {label}: ratio {row[label]['ratio']:.3f}")
        row["bound"] = cached_bound(csv, dist, cache_dir) if (dist / "MotionSystem.fmu").is_file() else None
        done += 1
        log(f"[{done}/{total}] {name}, bound: " + ("not cached (run platform-cosim cueing --optimal --vehicle "
                                                   f"{csv})" if row["bound"] is None else
                                                   f"ratio {row['bound']['ratio']:.3f} ({row['bound']['file']})"))
        results[name] = row
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m platform_cosim.cueing.comparison", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default="target/release/platform", help="the platform CLI (cargo build --release)")
    ap.add_argument("--data", default="tests/data/vehicle_cues", help="the manoeuvres' vehicle-cue CSVs")
    ap.add_argument("--dist", default="dist", help="the FMUs whose bound is cached (MotionSystem.fmu)")
    ap.add_argument("--out", default=None, help="write the markdown here (and NAME.json beside it)")
    args = ap.parse_args(argv)
    results = compare(Path(args.cli), Path(args.data), Path(args.dist), log=lambda s: print(s, file=sys.stderr))
    md = markdown(results)
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(md)
        out.with_suffix(".json").write_text(json.dumps(results, indent=1) + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
