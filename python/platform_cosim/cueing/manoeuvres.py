"""The motion-cueing evaluation of docs/specification.md §9: the manoeuvres through the chain
vehicle dynamics → MotionCueing → MotionSystem (fmpy, Gauss-Seidel, 10 ms), and per manoeuvre
and axis the driver's perceived cues against the vehicle's, beside "no motion" (the platform
held at home).

    .venv/bin/platform-cosim cueing --dist dist --out out

writes ``out/cueing_metrics.json``, ``out/cueing_metrics.md`` and one plot per manoeuvre
``out/cueing_<manoeuvre>.png``. Exit status 1 if a run touched an end stop (docs/specification.md §9: must be
0), 2 on a missing FMU.

The simulator's cues are those of the platform's *measured motion*: MotionSystem's
``roll_true``, ``pitch_true``, ``heave_true`` through the head kinematics of the crate
(:func:`platform_cosim.cueing.metrics.head_cues`, head at MotionCueing's ``head_height`` above
the platform centre), so the platform's own tracking counts; the cueing FMU's ``f_sim_*``
(the references' cues, the platform assumed perfect) are reported beside them. The metrics go
through :data:`platform_cosim.cueing.metrics.PERCEIVED` (one call to swap).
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
from . import metrics as cm
from .chain import CUEING_FILE, DURATION, MOTION_FILE, STEP, VEHICLE_FILE, ChainRun, run_chains_isolated

#: Reported manoeuvres: the four of SPEC §9 and constant speed (should leave the platform home).
MANOEUVRES = ("braking", "lane_change", "step_steer", "bump", "constant")
TITLES = {
    "braking": "braking −0.3 g, 5 s, 0.5 s ramps, from 80 km/h",
    "lane_change": "ISO 3888-1 double lane change, 80 km/h",
    "step_steer": "ISO 7401 step steer to the left, 80 km/h, 4 m/s²",
    "bump": "road bump: f_z +3 then −3 m/s², 0.2 s each, 80 km/h",
    "constant": "constant speed 80 km/h, straight",
}
UNITS = {"f_x": "m/s²", "f_y": "m/s²", "f_z": "m/s²", "omega_x": "rad/s", "omega_y": "rad/s"}
#: Below these no-motion RMS errors the vehicle gives no cue on the axis worth a ratio.
CUE_FLOOR = {"f_x": 0.01, "f_y": 0.01, "f_z": 0.01, "omega_x": math.radians(0.1), "omega_y": math.radians(0.1)}


def _cues(component: dict[str, np.ndarray], prefix: str = "") -> dict[str, np.ndarray]:
    return {c: component[prefix + c] for c in cm.ALL_CUES}


def cueing_parameter(cueing_fmu: Path, name: str) -> float:
    from fmpy import read_model_description

    md = read_model_description(str(cueing_fmu), validate=False)
    return float(next(v.start for v in md.modelVariables if v.name == name))


def evaluate(run: ChainRun, head_height: float, stroke: float = 0.5, margin: float = 0.01,
             home_stroke: float = 0.25) -> dict:
    """The metrics of one chain run: per axis for the platform's motion, for the references'
    (cueing FMU f_sim_*) and for no motion; the workspace use."""
    h = run.period
    veh = run.component("vehicle")
    cue = run.component("cueing")
    mot = run.component("motion")
    vehicle = _cues(veh)
    platform = cm.head_cues(mot["roll_true"], mot["pitch_true"], mot["heave_true"], h, head_height)
    references = {c: cue[f"{c[:1]}_sim_{c[2:]}" if c.startswith("f_") else f"omega_sim_{c[6:]}"] for c in cm.ALL_CUES}
    result = {}
    for label, sim in (("platform", platform), ("references", references), ("no_motion", cm.no_motion(vehicle))):
        per_axis = cm.PERCEIVED(vehicle, sim, h)
        result[label] = {a: {k: v for k, v in m.items() if not k.startswith("felt_")} for a, m in per_axis.items()}
        result[label + "_felt"] = {a: (m["felt_vehicle"], m["felt_simulator"]) for a, m in per_axis.items()}
    strokes = np.column_stack([mot[f"q[{i}]"] for i in (1, 2, 3)])
    # home strokes of the as-built plant: the strokes at t = 0 (after the warm-up, at home)
    ws = cm.workspace(strokes - strokes[0] + home_stroke, cue["guard_scale"], h, stroke, home_stroke, margin)
    ws["end_stop_contacts"] = int(sum(cm.end_stop_contacts(strokes[:, i], stroke) for i in range(3)))
    ws["stroke_min"], ws["stroke_max"] = float(strokes.min()), float(strokes.max())
    ws["home_strokes"] = [float(x) for x in strokes[0]]
    ws["guard_scale_min"] = float(np.min(cue["guard_scale"]))
    # the heave the washout uses: the platform's true heave from where the run starts
    ws["peak_heave_used"] = float(np.abs(mot["heave_true"] - mot["heave_true"][0]).max())
    result["workspace"] = ws
    result["platform_cues"] = platform
    for axis in cm.AXES:
        base = result["no_motion"][axis]["rms_perceived_error"]
        for label in ("platform", "references"):
            m = result[label][axis]
            m["rms_vs_no_motion"] = m["rms_perceived_error"] / base if base >= CUE_FLOOR[axis] else float("nan")
    return result


def _num(x: float, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}g}"


def markdown(results: dict, meta: dict) -> str:
    lines = [
        "# Motion cueing: perceived cues, docs/specification.md §9",
        "",
        f"Chain vehicle dynamics (commonroad mb, BMW 320i) → MotionCueing → MotionSystem (mode 3, cascade_ff), "
        f"fmpy Gauss-Seidel at {meta['step'] * 1e3:g} ms, after a {meta['warmup']:g} s warm-up at home. "
        "Simulator cues from the platform's true pose at the head "
        f"({meta['head_height']:g} m above the platform centre). Perceived = vestibular models of docs/specification.md §9 "
        "(otolith for f, canals for ω); RMS of perceived simulator − vehicle; r: Pearson correlation of the "
        "perceived cues; false cue: time the perceived simulator cue exceeds 0.1 m/s² or 3°/s with the vehicle's "
        "opposite sign. \"no motion\": the platform held at home. f_z is taken minus g. ratio: RMS / no-motion RMS "
        "(— where the no-motion RMS is below 0.01 m/s² or 0.1°/s: no cue to reproduce on that axis).",
        "",
        f"Command: `{meta['command']}`",
        "",
        "| manoeuvre | axis | RMS perceived error | no motion | ratio | r | false cue (s) | no-motion false cue (s) |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in results.items():
        for axis in cm.AXES:
            p, n = r["platform"][axis], r["no_motion"][axis]
            lines.append(f"| {name} | {axis} [{UNITS[axis]}] | {_num(p['rms_perceived_error'])} | "
                         f"{_num(n['rms_perceived_error'])} | {_num(p['rms_vs_no_motion'], 2)} | "
                         f"{_num(p['correlation'], 2)} | {p['false_cue_time']:.2f} | {n['false_cue_time']:.2f} |")
    lines += [
        "",
        "| manoeuvre | peak stroke used (from home) | of home − margin | heave used | strokes min / max | guard active | min guard scale | end-stop contacts |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in results.items():
        w = r["workspace"]
        lines.append(f"| {name} | {w['peak_stroke_used'] * 1e3:.1f} mm | {100 * w['peak_stroke_fraction']:.0f} % | "
                     f"{w['peak_heave_used'] * 1e3:.1f} mm | "
                     f"{w['stroke_min'] * 1e3:.1f} / {w['stroke_max'] * 1e3:.1f} mm | {w['guard_active_time']:.2f} s | "
                     f"{w['guard_scale_min']:.3f} | {w['end_stop_contacts']} |")
    lines += ["", "References' cues (MotionCueing f_sim_*, the platform assumed perfect), RMS perceived error:", "",
              "| manoeuvre | " + " | ".join(cm.AXES) + " |", "|---|" + "---:|" * len(cm.AXES)]
    for name, r in results.items():
        lines.append(f"| {name} | " + " | ".join(_num(r["references"][a]["rms_perceived_error"]) for a in cm.AXES) + " |")
    return "\n".join(lines) + "\n"


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, np.generic):
        return _jsonable(x.item())
    return x


def summed_ratio(result: dict, label: str = "platform") -> float:
    """The summed perceived error over the axes in threshold units (0.1 m/s², 3°/s), as a
    ratio to no motion's: the figure the bound (docs/cueing-bound.md) is compared on."""
    from .optimal.problem import THRESHOLDS

    total = sum(result[label][a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES)
    base = sum(result["no_motion"][a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES)
    return total / base


def bound_markdown(results: dict, bounds: dict) -> str:
    """The bound beside the washout: summed ratio, and per axis RMS and r."""
    lines = ["", "## Beside the bound (the best any cueing could do, docs/cueing-bound.md)", "",
             "Summed perceived error over the five axes in threshold units, as a ratio to no motion; the bound "
             "verified through MotionSystem.fmu at 1 ms (`platform-cosim cueing --optimal`).", "",
             "| manoeuvre | classical washout | bound | classical / bound | bound safe |", "|---|---:|---:|---:|---|"]
    for name, b in bounds.items():
        c = summed_ratio(results[name])
        safe = "yes" if b["safe"] else "**no**"
        lines.append(f"| {name} | {c:.3f} | {b['ratio']:.3f} | {c / b['ratio']:.1f}× | {safe} |")
    lines += ["", "| manoeuvre | axis | classical RMS | classical r | bound RMS | bound r |", "|---|---|---:|---:|---:|---:|"]
    for name, b in bounds.items():
        for axis in cm.AXES:
            p, q = results[name]["platform"][axis], b["axes"][axis]
            lines.append(f"| {name} | {axis} [{UNITS[axis]}] | {_num(p['rms_perceived_error'])} | {_num(p['correlation'], 2)} | "
                         f"{_num(q['rms_perceived_error'])} | {_num(q['correlation'], 2)} |")
    return "\n".join(lines) + "\n"


def compute_bounds(runs: dict, names, dist: Path, head_height: float, cache=None) -> dict:
    """The bound of each manoeuvre (not ``constant``: no cue), on the chain's own vehicle cues,
    from the cache when it holds them (a solve is minutes; see docs/cueing-bound.md)."""
    from .optimal.cli import Progress
    from .optimal.bound import REFINEMENTS
    from .optimal.store import bound_for

    names = [n for n in names if n != "constant"]
    bar = Progress(len(names) * (REFINEMENTS + 1))
    bounds = {}
    for name in names:
        seen = [0]

        def tick(done, total, text):
            bar(text)
            seen[0] = done

        vehicle = {c: runs[name][f"vehicle.{c}"] for c in cm.ALL_CUES}
        bounds[name] = bound_for(name, vehicle, dist / MOTION_FILE, head_height, cache_dir=cache, progress=tick)
        bar(f"{name}: bound {bounds[name]['ratio']:.3f}", advance=(REFINEMENTS + 1) - seen[0])
    return bounds


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["preview-fmu"]:
        from .preview_fmu import main as preview_fmu_main

        return preview_fmu_main(argv[1:])
    if "--optimal" in argv:
        from .optimal.cli import main as optimal_main

        return optimal_main(argv)
    if "--chains" in argv:
        from .chains import main as chains_main

        return chains_main(argv)
    ap = argparse.ArgumentParser(prog="platform-cosim cueing", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dist", default=None, help=FMU_DIR_HELP)
    ap.add_argument("--out", default="out", help="directory of cueing_metrics.md/.json and the figures (default: out)")
    ap.add_argument("--step", type=float, default=STEP, help=f"communication step of the chain, s (default {STEP:g})")
    ap.add_argument("--manoeuvres", nargs="+", default=list(MANOEUVRES), choices=list(DURATION), help="manoeuvres to run (default: the four of docs/specification.md §9)")
    ap.add_argument("--jobs", type=int, default=None, help="chains run at once (default: CPU count)")
    ap.add_argument("--no-plots", action="store_true", help="write the metrics only")
    ap.add_argument("--no-bound", action="store_true", help="leave the bound out (docs/cueing-bound.md; minutes a "
                    "manoeuvre the first time, cached by content after)")
    ap.add_argument("--bound-cache", default=None, help="the bound's cache directory (default: $XDG_CACHE_HOME/platform-cosim/cueing-bound)")
    ap.add_argument("--chains", action="store_true", help="only the chain at 1 ms: the recorded drives with the master "
                    "at 10 ms, MotionCueing + MotionSystem chained by the master against CueingChain.fmu "
                    "(`platform-cosim cueing --chains --help`)")
    ap.add_argument("--optimal", action="store_true", help="only the bound, for the manoeuvres or --vehicle CSV files "
                    "(`platform-cosim cueing --optimal --help`)")
    ap.epilog = ("`platform-cosim cueing preview-fmu --drive DRIVE.csv --out FMU` packs a drive into a copy of "
                 "MotionCueing.fmu as predictive cueing's preview (`platform-cosim cueing preview-fmu --help`).")
    args = ap.parse_args(argv)
    args.dist = runner_fmu_dir(args.dist, (VEHICLE_FILE, CUEING_FILE, MOTION_FILE))
    dist, out = Path(args.dist), Path(args.out)
    for f in (VEHICLE_FILE, CUEING_FILE, MOTION_FILE):
        if not (dist / f).is_file():
            build = "python -m vehicle_fmu.build --dist dist" if f == VEHICLE_FILE else "cargo run --release -p fmu-build"
            print(f"error: missing {dist / f} (build it: {build})", file=sys.stderr)
            return 2
    head_height = cueing_parameter(dist / CUEING_FILE, "head_height")
    t0 = time.perf_counter()
    # The classical washout, as this report labels it beside the bound (the FMU's default is
    # the predictive planner, which `platform cueing --set algorithm=2` and
    # `platform-cosim cueing --chains` report).
    runs = run_chains_isolated(args.manoeuvres, dist, args.step, jobs=args.jobs,
                               cueing_parameters={"algorithm": 1})
    results = {name: evaluate(runs[name], head_height) for name in args.manoeuvres}
    meta = {
        "step": args.step, "warmup": runs[args.manoeuvres[0]].meta["warmup"], "head_height": head_height,
        "command": ".venv/bin/platform-cosim cueing --dist dist --out out",
        "wall_time": time.perf_counter() - t0,
    }
    out.mkdir(parents=True, exist_ok=True)
    report = {"meta": meta, "manoeuvres": {
        name: {k: r[k] for k in ("platform", "references", "no_motion", "workspace")} for name, r in results.items()}}
    (out / "cueing_metrics.json").write_text(json.dumps(_jsonable(report), indent=1) + "\n")
    bounds = {}
    if not args.no_bound:
        try:
            import cvxpy  # noqa: F401  (the bound's solver: the optional dependency group "bound")
        except ImportError:
            print("note: the bound is left out: cvxpy is not installed (pip install 'platform-cosim[bound]')", file=sys.stderr)
        else:
            bounds = compute_bounds(runs, args.manoeuvres, dist, head_height, args.bound_cache)
    if bounds:
        report["bound"] = {n: {k: v for k, v in b.items() if not hasattr(v, "shape")} for n, b in bounds.items()}
        for name, b in bounds.items():
            report["manoeuvres"][name]["summed_ratio"] = summed_ratio(results[name])
            report["manoeuvres"][name]["bound_ratio"] = b["ratio"]
        (out / "cueing_metrics.json").write_text(json.dumps(_jsonable(report), indent=1) + "\n")
    md = markdown(results, meta) + (bound_markdown(results, bounds) if bounds else "")
    (out / "cueing_metrics.md").write_text(md)
    print(md)
    if not args.no_plots:
        from .plots import manoeuvre_figure

        for name in args.manoeuvres:
            path = manoeuvre_figure(runs[name], results[name], out / f"cueing_{name}.png", TITLES.get(name, name))
            print(f"wrote {path}")
        from .optimal.plots import bound_figure

        for name, b in bounds.items():
            felt = {a: results[name]["platform_felt"][a][1] for a in cm.AXES}
            path = bound_figure(b, out / f"cueing_bound_{name}.png", TITLES.get(name, name), classical=felt,
                                classical_ratio=summed_ratio(results[name]))
            print(f"wrote {path}")
    from ..viewer.study_runs import write_cueing_runs  # the platform's trajectories, for the results page

    write_cueing_runs(runs, out)
    print(f"wrote {out / 'cueing_metrics.md'}, {out / 'cueing_metrics.json'} ({meta['wall_time']:.1f} s)")
    contacts = {n: r["workspace"]["end_stop_contacts"] for n, r in results.items() if r["workspace"]["end_stop_contacts"]}
    if contacts:
        print(f"FAIL: end-stop contacts (docs/specification.md §9: must be 0): {contacts}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
