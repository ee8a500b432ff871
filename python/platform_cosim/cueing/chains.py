"""The cueing chain at 1 ms (issue 22, item 3): the vehicle cues of the four manoeuvres
(``tests/data/vehicle_cues/*.csv``, sampled every 10 ms) through the platform with the master
at 10 ms, in two ways, for the classical washout (``algorithm`` 1) and predictive cueing (2):

- ``chained``: ``MotionCueing.fmu`` and ``MotionSystem.fmu`` chained by the master (fmpy,
  Gauss-Seidel, the cueing first): the references reach the controller once per master step
  and are held over it, although the cueing computes one every millisecond;
- ``jacobi``: the same two chained by a Jacobi master (what fmpy.ssp, libcosim and ECOS do
  with an SSP: every input takes the other FMU's output of the step before), so the references
  reach the controller one master step late;
- ``composed``: ``CueingChain.fmu``, the two composed inside one FMU: the references reach the
  controller every ``T_cueing`` (1 ms) whatever the master's step.

Each run has the warm-up of the in-process chain (``platform cueing``, 3 s with the first
cue) and is scored twice with the product's metric (the platform's true pose through the head
kinematics and the vestibular models, per axis in threshold units, summed, as a ratio to no
motion: the figure of docs/cueing-bound.md):

- from the master's samples (every 10 ms), by :mod:`platform_cosim.cueing.metrics`, as
  ``platform-cosim cueing`` scores the FMU chain; it cannot see the motion between
  communication points;
- at every 1 ms sample by the crate (``target/release/platform cueing --json``, when built):
  the composed FMU is the in-process chain at 1 ms (bit for bit at every communication point,
  ``src/fmus/cueing_chain_fmu.rs``' tests) and ``--master-step 0.01`` is the two FMUs chained
  by a master at 10 ms (bit for bit too). These decide which variant is best.

    .venv/bin/platform-cosim cueing --chains --dist dist --out out

writes ``out/cueing_chains.md`` and ``out/cueing_chains.json``.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from . import metrics as cm
from .chain import CUEING_FILE, CUES, MOTION_FILE, MOTION_MODE, REFERENCES

CHAIN_FILE = "CueingChain.fmu"
#: The recorded drives, sampled every 10 ms (``platform-cosim vehicle-cues``).
VEHICLE_CUES = Path(__file__).resolve().parents[3] / "tests" / "data" / "vehicle_cues"
MANOEUVRES = ("braking", "lane_change", "step_steer", "bump")
VARIANTS = ("chained", "jacobi", "composed")
#: The variants the crate scores at 1 ms too (``platform cueing [--master-step]``).
CRATE_VARIANTS = ("chained", "composed")
ALGORITHMS = (1, 2)
STEP = 10e-3  # s, the master's step
WARMUP = 3.0  # s, as the in-process chain (crate::cueing::evaluation::WARMUP)
#: The vehicle model behind the recorded cues (commonroad's mb) uses g = 9.81: the cueing's
#: ``gravity`` and the metric's take it (``platform cueing --set gravity=9.81``).
GRAVITY = 9.81
#: What the platform's motion is read as.
POSE = ("roll_true", "pitch_true", "heave_true")


def read_cues(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A vehicle-cue CSV (``time,f_x,...,omega_z``): times (n,) and cues (n, 6)."""
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    header = Path(path).read_text().splitlines()[0].strip().split(",")
    if header != ["time", *CUES]:
        raise ValueError(f"{path}: header {header}, expected time,{','.join(CUES)}")
    return data[:, 0], data[:, 1:]


def run(variant: str, cues: np.ndarray, dist: Path, algorithm: int, h: float = STEP,
        warmup: float = WARMUP, extra: Mapping[str, object] | None = None) -> dict[str, np.ndarray]:
    """One drive through ``variant`` with the master at ``h``: row ``k`` of ``cues`` held over
    master step ``k`` (after the warm-up on row 0); the outputs after every recorded step."""
    from ..masters.fmu import load_fmu

    params = {"algorithm": int(algorithm), "gravity": GRAVITY, **dict(extra or {})}
    n_w = int(round(warmup / h))
    steps = len(cues) - 1  # the in-process chain runs floor(duration / T_cueing) samples
    recorded = {}
    if variant == "composed":
        archive = load_fmu(dist / CHAIN_FILE)
        chain = archive.instantiate("chain")
        instances = [chain]
        try:
            chain.initialize({**params, "mode": MOTION_MODE})
            names = [*POSE, "q[1]", "q[2]", "q[3]", "solver_fallbacks", "guard_scale"]
            read = chain.real_reader(names)
            write = chain.real_writer(CUES)
            rows = np.empty((steps, len(names)))
            for k in range(n_w + steps):
                write(cues[max(0, k - n_w)])
                chain.do_step(k * h, h)
                if k >= n_w:
                    rows[k - n_w] = read()
        finally:
            for i in instances:
                i.free()
    elif variant in ("chained", "jacobi"):
        cueing = load_fmu(dist / CUEING_FILE).instantiate("cueing")
        motion = load_fmu(dist / MOTION_FILE).instantiate("motion")
        instances = [cueing, motion]
        try:
            cueing.initialize(params)
            motion.initialize({"mode": MOTION_MODE})
            names = [*POSE, "q[1]", "q[2]", "q[3]"]
            read = motion.real_reader(names)
            read_cueing = cueing.real_reader([*REFERENCES, "solver_fallbacks", "guard_scale"])
            write = cueing.real_writer(CUES)
            to_motion = motion.real_writer(REFERENCES)
            rows = np.empty((steps, len(names) + 2))
            to_motion(read_cueing()[:3])
            for k in range(n_w + steps):
                write(cues[max(0, k - n_w)])
                if variant == "jacobi":
                    to_motion(read_cueing()[:3])  # the references of the step before
                cueing.do_step(k * h, h)
                out = read_cueing()
                if variant == "chained":
                    to_motion(out[:3])
                motion.do_step(k * h, h)
                if k >= n_w:
                    rows[k - n_w, :len(names)] = read()
                    rows[k - n_w, len(names):] = out[3:]
            names = [*names, "solver_fallbacks", "guard_scale"]
        finally:
            for i in reversed(instances):
                i.free()
    else:
        raise ValueError(f"unknown variant {variant!r} (one of {VARIANTS})")
    for j, name in enumerate(names):
        recorded[name] = rows[:, j]
    return recorded


def score(cues: np.ndarray, recorded: Mapping[str, np.ndarray], h: float, head_height: float) -> dict:
    """The product's metric of a run sampled every ``h``: the summed perceived error in
    threshold units as a ratio to no motion, per axis RMS error and correlation."""
    from .optimal.problem import THRESHOLDS

    vehicle = {c: cues[:len(recorded["roll_true"]), i] for i, c in enumerate(CUES)}
    platform = cm.head_cues(recorded["roll_true"], recorded["pitch_true"], recorded["heave_true"], h,
                            head_height, g=GRAVITY)
    moving = cm.PERCEIVED(vehicle, platform, h, vehicle_g=GRAVITY, simulator_g=GRAVITY)
    still = cm.PERCEIVED(vehicle, cm.no_motion(vehicle, g=GRAVITY), h, vehicle_g=GRAVITY, simulator_g=GRAVITY)
    summed = sum(moving[a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES)
    base = sum(still[a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES)
    return {
        "ratio": summed / base,
        "axes": {a: {"rms_perceived_error": moving[a]["rms_perceived_error"], "correlation": moving[a]["correlation"]}
                 for a in cm.AXES},
        "solver_fallbacks": int(recorded["solver_fallbacks"][-1]) if len(recorded["solver_fallbacks"]) else 0,
    }


def in_process_ratio(cli: Path, csv: Path, algorithm: int, master_step: float | None = None) -> float | None:
    """The in-process chain's ratio scored at 1 ms by the crate: ``platform cueing --json``;
    with ``master_step`` the references reach the platform once per master step, as the two
    FMUs chained by a master at that step."""
    if not cli.is_file():
        return None
    extra = [] if master_step is None else ["--master-step", repr(float(master_step))]
    proc = subprocess.run([str(cli), "cueing", "--json", "--set", f"gravity={GRAVITY}", "--set",
                           f"algorithm={algorithm}", "--vehicle", str(csv), *extra],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"{cli} cueing: exit {proc.returncode}\n{proc.stderr[-2000:]}")
    m = json.loads(proc.stdout)["manoeuvres"][0]
    return float(m["summed_perceived_error"] / m["summed_no_motion"])


def compare(dist: Path, manoeuvres: Sequence[str] = MANOEUVRES, algorithms: Sequence[int] = ALGORITHMS,
            h: float = STEP, cli: Path | None = None, progress=None) -> dict:
    """Every manoeuvre × algorithm × variant: ``{manoeuvre: {algorithm: {variant: score}}}``,
    each score with ``"ratio"`` (from the master's samples) and, where ``cli`` is given and
    built, ``"ratio_1ms"`` (the crate's, at every 1 ms sample)."""
    from .manoeuvres import cueing_parameter

    head_height = cueing_parameter(dist / CUEING_FILE, "head_height")
    results: dict = {}
    total = len(manoeuvres) * len(algorithms) * len(VARIANTS)
    done = 0
    for name in manoeuvres:
        csv = VEHICLE_CUES / f"{name}.csv"
        _, cues = read_cues(csv)
        for algorithm in algorithms:
            entry = results.setdefault(name, {}).setdefault(str(algorithm), {})
            for variant in VARIANTS:
                t0 = time.perf_counter()
                entry[variant] = score(cues, run(variant, cues, dist, algorithm, h), h, head_height)
                entry[variant]["wall_time"] = time.perf_counter() - t0
                done += 1
                if progress:
                    progress(done, total, f"{name} algorithm {algorithm} {variant}: {entry[variant]['ratio']:.3f}")
            if cli is not None:
                entry["composed"]["ratio_1ms"] = in_process_ratio(cli, csv, algorithm)
                entry["chained"]["ratio_1ms"] = in_process_ratio(cli, csv, algorithm, h)
    return results


def markdown(results: dict, h: float, command: str) -> str:
    lines = [
        "# The cueing chain at 1 ms: chained by the master or composed",
        "",
        f"Summed perceived error as a ratio to no motion (lower is better), master step {h * 1e3:g} ms. "
        "`chained`: MotionCueing.fmu and MotionSystem.fmu chained by the master (the references reach "
        "the controller once per master step); `composed`: CueingChain.fmu (every 1 ms inside). "
        "Scored at every 1 ms sample by the crate (`platform cueing --json`, without and with "
        f"`--master-step {h:g}`: the same runs bit for bit at the communication points), and from the "
        "master's samples (what `platform-cosim cueing` scores; blind between communication points).",
        "",
        "`jacobi`: the two FMUs chained by a Jacobi master (fmpy.ssp, libcosim, ECOS running an SSP: "
        "the references one master step late), scored from the master's samples only.",
        "",
        "| manoeuvre | algorithm | chained (1 ms) | composed (1 ms) | composed / chained (1 ms) "
        f"| chained ({h * 1e3:g} ms samples) | composed ({h * 1e3:g} ms samples) | jacobi ({h * 1e3:g} ms samples) "
        "| composed / jacobi |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def num(x):
        return "—" if x is None else f"{x:.3f}"

    for name, by_algorithm in results.items():
        for algorithm, entry in by_algorithm.items():
            a, b = entry["chained"].get("ratio_1ms"), entry["composed"].get("ratio_1ms")
            c, j = entry["composed"]["ratio"], entry["jacobi"]["ratio"]
            lines.append(f"| {name} | {algorithm} | {num(a)} | {num(b)} | {num(None if a is None else b / a)} | "
                         f"{num(entry['chained']['ratio'])} | {num(c)} | {num(j)} | {num(c / j)} |")
    lines += ["", f"Command: `{command}`", ""]
    return "\n".join(lines)


def total(results: dict, variant: str, key: str = "ratio") -> float:
    """The sum of a variant's ratios over every manoeuvre and algorithm."""
    return sum(e[variant][key] for r in results.values() for e in r.values())


def best_variant(results: dict, variants: Sequence[str] = CRATE_VARIANTS) -> str:
    """Of ``variants``, the one with the lowest summed ratio over every manoeuvre and algorithm,
    on the 1 ms figures where all have them, else on the master's samples."""
    key = "ratio_1ms" if all(e[v].get("ratio_1ms") is not None for r in results.values() for e in r.values()
                             for v in variants) else "ratio"
    return min(variants, key=lambda v: total(results, v, key))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim cueing --chains", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--chains", action="store_true", help="(this comparison)")
    ap.add_argument("--dist", default=None, help=FMU_DIR_HELP)
    ap.add_argument("--out", default="out", help="directory of cueing_chains.md/.json (default: out)")
    ap.add_argument("--step", type=float, default=STEP, help=f"the master's step, s (default {STEP:g})")
    ap.add_argument("--manoeuvres", nargs="+", default=list(MANOEUVRES), choices=list(MANOEUVRES))
    ap.add_argument("--algorithms", nargs="+", type=int, default=list(ALGORITHMS), choices=list(ALGORITHMS))
    ap.add_argument("--cli", default="target/release/platform",
                    help="the crate's CLI for the in-process ratios (default target/release/platform; skipped if absent)")
    args = ap.parse_args(argv)
    dist = runner_fmu_dir(args.dist, (CUEING_FILE, MOTION_FILE, CHAIN_FILE))
    for f in (CUEING_FILE, MOTION_FILE, CHAIN_FILE):
        if not (dist / f).is_file():
            print(f"error: missing {dist / f} (build it: cargo run --release -p fmu-build)", file=sys.stderr)
            return 2
    cli = Path(args.cli) if args.cli else None
    if cli is not None and not cli.is_file():
        print(f"note: {cli} is not built: the in-process ratios are left out", file=sys.stderr)
        cli = None

    def progress(done: int, total: int, text: str) -> None:
        print(f"[{done}/{total}] {text}", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    results = compare(dist, args.manoeuvres, args.algorithms, args.step, cli, progress)
    command = "platform-cosim cueing --chains " + " ".join(
        f"--{k} {v}" for k, v in (("dist", args.dist or "dist"), ("out", args.out), ("step", args.step)))
    md = markdown(results, args.step, command)
    best = best_variant(results)
    best_ssp = best_variant(results, ("jacobi", "composed"))
    md += (f"Lowest summed ratio, a Gauss-Seidel master (fmpy, `platform-cosim cueing`): **{best}**; "
           f"a Jacobi master (the SSP masters): **{best_ssp}**.\n")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    report = {"meta": {"step": args.step, "warmup": WARMUP, "gravity": GRAVITY, "command": command,
                       "wall_time": time.perf_counter() - t0, "best": best,
                       "best_jacobi": best_ssp},
              "manoeuvres": results}
    (out / "cueing_chains.json").write_text(json.dumps(report, indent=1, default=float) + "\n")
    (out / "cueing_chains.md").write_text(md)
    print(md)
    print(f"wrote {out / 'cueing_chains.md'}, {out / 'cueing_chains.json'}")
    bad = [n for n, e in results.items() for a in e.values() for v in VARIANTS if not math.isfinite(a[v]["ratio"])]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
