"""The cueing chain of docs/specification.md §1 through fmpy: vehicle dynamics → ``MotionCueing`` → ``MotionSystem``.

Three FMUs, Gauss-Seidel at a fixed communication step h (10 ms by default), upstream first:

    for k = 0 .. n_w+n-1 (t_k = k·h):
        vehicle.doStep(t_k, h)                          -> vehicle outputs at t_{k+1}
        cueing inputs  <- vehicle f_x, f_y, f_z, omega_x, omega_y, omega_z (at t_{k+1})
        cueing.doStep(t_k, h)                           -> references at t_{k+1}
        motion inputs  <- cueing roll_ref, pitch_ref, heave_ref (at t_{k+1})
        motion.doStep(t_k, h)
        row k+1-n_w: every output of the three (recorded from k+1 = n_w on)

with a warm-up of n_w steps (:data:`WARMUP`, 3 s) that is run but not recorded, time
rebased to 0 at its end.

(no feedback, so the order only decides whether a link adds one step of delay: here none; the
SSP masters step Jacobi-style, with one step per link, see :mod:`platform_cosim.masters.jacobi`).
``MotionSystem`` runs in mode 3 (``cascade_ff``); it is exact at any step (SPEC §8), and
``MotionCueing`` runs its own 1 ms clock.

The vehicle FMU (``dist/VehicleDynamics.fmu``) is a pythonfmu 0.7.0 FMU, which leaks about
2.3 KB per instance and has a use-after-free at interpreter exit: :func:`run_chain_isolated`
runs the chain in a child python with a timeout, which writes its record and leaves by
``os._exit`` (no interpreter finalisation, so the exit cannot crash), and a child that crashes,
hangs or writes nothing is an error with its stderr, never a hang of the caller.

    platform-cosim cueing-chain --manoeuvre braking --out run.npz
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from .metrics import G_VEHICLE

VEHICLE_FILE = "VehicleDynamics.fmu"
CUEING_FILE = "MotionCueing.fmu"
MOTION_FILE = "MotionSystem.fmu"
CUES = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
REFERENCES = ("roll_ref", "pitch_ref", "heave_ref")
COMPONENTS = ("vehicle", "cueing", "motion")
STEP = 10e-3  # s
MOTION_MODE = 3  # cascade_ff
#: Seconds run before the recorded t = 0: the plant starts from its initial strokes (0.25 m),
#: which are not the as-built home (leg-length offsets of 3–6 mm), and the cascade settles it
#: at home within about 2 s; the vehicle cruises meanwhile (its manoeuvre starts this much
#: later), so t = 0 is a platform at home and a vehicle cruising at 80 km/h.
WARMUP = 3.0  # s
VEHICLE_MANOEUVRE_START = 1.0  # s after the recorded t = 0 (the vehicle FMU's default)

# The manoeuvres (names and Integer values of the vehicle FMU's ``manoeuvre``) and run lengths;
# kept in step with vehicle_fmu.model (tests/python/test_vehicle.py checks it).
MANOEUVRES = {"constant": 0, "braking": 1, "lane_change": 2, "step_steer": 3, "bump": 4}
DURATION = {"constant": 8.0, "braking": 12.0, "lane_change": 10.0, "step_steer": 8.0, "bump": 6.0}


@dataclass
class ChainRun:
    """Every output of the three FMUs at t = 0, h, 2h, …: columns "component.variable"."""

    time: np.ndarray
    columns: tuple[str, ...]
    data: np.ndarray
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def component(self, name: str) -> dict[str, np.ndarray]:
        prefix = name + "."
        return {c[len(prefix):]: self.data[:, j] for j, c in enumerate(self.columns) if c.startswith(prefix)}

    @property
    def period(self) -> float:
        return float(self.meta.get("h", self.time[1] - self.time[0]))

    def save(self, path: str | Path) -> None:
        np.savez(path, time=self.time, columns=json.dumps(list(self.columns)), data=self.data,
                 meta=json.dumps(self.meta))

    @staticmethod
    def load(path: str | Path) -> "ChainRun":
        with np.load(path) as z:
            return ChainRun(z["time"], tuple(json.loads(str(z["columns"]))), z["data"], json.loads(str(z["meta"])))


def manoeuvre_id(manoeuvre: str | int) -> int:
    if isinstance(manoeuvre, str):
        return MANOEUVRES[manoeuvre]
    if manoeuvre not in MANOEUVRES.values():
        raise ValueError(f"unknown manoeuvre {manoeuvre}")
    return int(manoeuvre)


def manoeuvre_name(manoeuvre: str | int) -> str:
    i = manoeuvre_id(manoeuvre)
    return next(k for k, v in MANOEUVRES.items() if v == i)


def simulate_chain(
    vehicle,
    cueing,
    motion,
    manoeuvre: str | int,
    duration: float | None = None,
    h: float = STEP,
    vehicle_parameters: Mapping[str, object] | None = None,
    cueing_parameters: Mapping[str, object] | None = None,
    motion_parameters: Mapping[str, object] | None = None,
    warmup: float = WARMUP,
) -> ChainRun:
    """Runs the chain (archives from :func:`platform_cosim.masters.fmu.load_fmu`) in this process.

    The first ``warmup`` seconds (a whole number of steps) are run but not recorded, and the
    vehicle's ``manoeuvre_start`` is moved by as much: the recorded time starts at 0 with the
    platform at home. Prefer :func:`run_chain_isolated`: the vehicle FMU is a pythonfmu FMU
    (see the module doc)."""
    name = manoeuvre_name(manoeuvre)
    duration = DURATION[name] if duration is None else float(duration)
    n = int(round(duration / h))
    n_w = int(round(warmup / h))
    archives = {"vehicle": vehicle, "cueing": cueing, "motion": motion}
    vehicle_parameters = dict(vehicle_parameters or {})
    vehicle_parameters["manoeuvre_start"] = float(vehicle_parameters.get("manoeuvre_start", VEHICLE_MANOEUVRE_START)) + n_w * h
    params = {
        "vehicle": {"manoeuvre": manoeuvre_id(manoeuvre), **vehicle_parameters},
        # The vehicle model's g unless told otherwise: the predictive planner (the default)
        # cues even 9.81 − 9.80665 m/s² as a sustained vertical force (7 mm off home).
        "cueing": {"gravity": G_VEHICLE, **dict(cueing_parameters or {})},
        "motion": {"mode": MOTION_MODE, **(motion_parameters or {})},
    }
    instances = {}
    t0 = _time.perf_counter()
    try:
        for c in COMPONENTS:
            instances[c] = archives[c].instantiate(c)
        for c in COMPONENTS:
            instances[c].initialize(params[c])
        outputs = {c: archives[c].names("output") for c in COMPONENTS}
        readers = {c: instances[c].real_reader(outputs[c]) for c in COMPONENTS}
        columns = tuple(f"{c}.{v}" for c in COMPONENTS for v in outputs[c])
        v_index = [outputs["vehicle"].index(x) for x in CUES]
        c_index = [outputs["cueing"].index(x) for x in REFERENCES]
        to_cueing = instances["cueing"].real_writer(CUES)
        to_motion = instances["motion"].real_writer(REFERENCES)
        data = np.empty((n + 1, len(columns)))

        def record(row: np.ndarray) -> None:
            j = 0
            for c in COMPONENTS:
                vals = readers[c]()
                row[j:j + len(vals)] = vals
                j += len(vals)

        # the first inputs: the vehicle at t = 0 (the cueing settles on its first sample's input)
        to_cueing(readers["vehicle"]()[v_index])
        to_motion(readers["cueing"]()[c_index])
        if n_w == 0:
            record(data[0])
        veh, cue, mot = instances["vehicle"], instances["cueing"], instances["motion"]
        for k in range(n_w + n):
            t = k * h
            veh.do_step(t, h)
            to_cueing(readers["vehicle"]()[v_index])
            cue.do_step(t, h)
            to_motion(readers["cueing"]()[c_index])
            mot.do_step(t, h)
            if k + 1 >= n_w:
                record(data[k + 1 - n_w])
    finally:
        for inst in reversed(list(instances.values())):
            inst.free()
    elapsed = _time.perf_counter() - t0
    return ChainRun(np.arange(n + 1) * h, columns, data,
                    {"manoeuvre": name, "h": h, "duration": duration, "warmup": n_w * h, "master": "fmpy Gauss-Seidel",
                     "wall_time": elapsed, "parameters": params})


def simulate_vehicle(vehicle, manoeuvre: str | int, duration: float | None = None, h: float = STEP,
                     parameters: Mapping[str, object] | None = None, steps: Sequence[float] | None = None) -> ChainRun:
    """The vehicle FMU alone: outputs at t = 0 and after every step (fixed ``h``, or the given
    ``steps``); columns "vehicle.<output>". Prefer :func:`run_vehicle_isolated`."""
    name = manoeuvre_name(manoeuvre)
    duration = DURATION[name] if duration is None else float(duration)
    if steps is None:
        n = int(round(duration / h))
        points = [k * h for k in range(n + 1)]
    else:
        points = [0.0]
        for s in steps:
            points.append(points[-1] + float(s))
    outputs = vehicle.names("output")
    data = np.empty((len(points), len(outputs)))
    t0 = _time.perf_counter()
    with vehicle.instantiate("vehicle") as inst:
        inst.initialize({"manoeuvre": manoeuvre_id(manoeuvre), **dict(parameters or {})})
        read = inst.real_reader(outputs)
        data[0] = read()
        for k in range(len(points) - 1):
            inst.do_step(points[k], points[k + 1] - points[k])
            data[k + 1] = read()
    return ChainRun(np.array(points), tuple(f"vehicle.{c}" for c in outputs), data,
                    {"manoeuvre": name, "h": h if steps is None else None, "duration": points[-1],
                     "wall_time": _time.perf_counter() - t0, "warmup": 0.0})


# ---- isolation: the pythonfmu FMU runs in a child python ----------------------------------


def child_env() -> dict[str, str]:
    env = dict(os.environ)
    here = str(Path(__file__).resolve().parents[2])  # the directory holding platform_cosim/
    env["PYTHONPATH"] = here + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def run_child(args: Sequence[str], out: Path, timeout: float, what: str) -> None:
    """Runs ``python <args>`` that must write ``out``; raises RuntimeError (with the child's
    stderr) on a non-zero exit, a signal, no output or no end within ``timeout`` s (killed)."""
    cmd = [sys.executable, *args]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=child_env())
    except subprocess.TimeoutExpired as e:
        raise RuntimeError(f"{what}: no result within {timeout} s (killed)\nstderr:\n{(e.stderr or '')[-3000:] if isinstance(e.stderr, str) else ''}") from e
    if proc.returncode != 0 or not out.is_file():
        status = f"signal {-proc.returncode}" if proc.returncode < 0 else f"exit status {proc.returncode}"
        raise RuntimeError(f"{what}: {status}{'' if out.is_file() else ', no output'}\nstderr:\n{proc.stderr[-3000:]}")


def run_chain_isolated(manoeuvre: str | int, dist: str | Path = "dist", duration: float | None = None,
                       h: float = STEP, timeout: float = 180.0,
                       cueing_parameters: Mapping[str, object] | None = None,
                       vehicle_parameters: Mapping[str, object] | None = None,
                       warmup: float = WARMUP) -> ChainRun:
    """:func:`simulate_chain` with the FMUs of ``dist`` in a child python (see the module doc)."""
    with tempfile.TemporaryDirectory(prefix="cueing_chain_") as tmp:
        out = Path(tmp) / "run.npz"
        args = ["-m", "platform_cosim.cueing.chain", "--dist", str(Path(dist).resolve()),
                "--manoeuvre", manoeuvre_name(manoeuvre), "--step", repr(float(h)), "--warmup", repr(float(warmup)),
                "--out", str(out)]
        if duration is not None:
            args += ["--duration", repr(float(duration))]
        if cueing_parameters:
            args += ["--cueing-parameters", json.dumps(dict(cueing_parameters))]
        if vehicle_parameters:
            args += ["--vehicle-parameters", json.dumps(dict(vehicle_parameters))]
        run_child(args, out, timeout, f"cueing chain ({manoeuvre_name(manoeuvre)})")
        return ChainRun.load(out)


def run_vehicle_isolated(manoeuvre: str | int, dist: str | Path = "dist", duration: float | None = None,
                         h: float = STEP, timeout: float = 120.0, parameters: Mapping[str, object] | None = None,
                         steps: Sequence[float] | None = None) -> ChainRun:
    """:func:`simulate_vehicle` on ``dist/VehicleDynamics.fmu`` in a child python."""
    with tempfile.TemporaryDirectory(prefix="vehicle_") as tmp:
        out = Path(tmp) / "run.npz"
        args = ["-m", "platform_cosim.cueing.chain", "--vehicle-only", "--dist", str(Path(dist).resolve()),
                "--manoeuvre", manoeuvre_name(manoeuvre), "--step", repr(float(h)), "--out", str(out)]
        if duration is not None:
            args += ["--duration", repr(float(duration))]
        if parameters:
            args += ["--vehicle-parameters", json.dumps(dict(parameters))]
        if steps is not None:
            args += ["--steps", json.dumps([float(s) for s in steps])]
        run_child(args, out, timeout, f"vehicle FMU ({manoeuvre_name(manoeuvre)})")
        return ChainRun.load(out)


def run_chains_isolated(manoeuvres: Sequence[str], dist: str | Path = "dist", h: float = STEP,
                        timeout: float = 300.0, jobs: int | None = None,
                        cueing_parameters: Mapping[str, object] | None = None) -> dict[str, ChainRun]:
    """Several chains, ``jobs`` child processes at a time (default: the CPU count)."""
    from concurrent.futures import ThreadPoolExecutor

    jobs = jobs or max(1, min(len(manoeuvres), os.cpu_count() or 1))
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {m: pool.submit(run_chain_isolated, m, dist, None, h, timeout, cueing_parameters) for m in manoeuvres}
        return {m: f.result() for m, f in futures.items()}


def finish_child(code: int = 0) -> None:
    """Leaves a child process without interpreter finalisation (pythonfmu's exit bug), after
    removing the FMUs' extracted directories (the atexit hook that does it will not run)."""
    try:
        from ..masters.fmu import _remove_extracted_archives

        _remove_extracted_archives()
    except Exception:  # noqa: BLE001 - leaving anyway
        pass
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim cueing-chain", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dist", default=None, help=FMU_DIR_HELP)
    ap.add_argument("--manoeuvre", required=True, choices=sorted(MANOEUVRES), help="the scripted manoeuvre")
    ap.add_argument("--duration", type=float)
    ap.add_argument("--step", type=float, default=STEP, help=f"communication step, s (default {STEP:g})")
    ap.add_argument("--warmup", type=float, default=WARMUP)
    ap.add_argument("--cueing-parameters", type=json.loads, default=None, help="JSON object")
    ap.add_argument("--vehicle-parameters", type=json.loads, default=None, help="JSON object")
    ap.add_argument("--out", required=True, help=".npz written by ChainRun.save")
    ap.add_argument("--vehicle-only", action="store_true", help="run VehicleDynamics.fmu alone")
    ap.add_argument("--steps", type=json.loads, default=None, help="JSON list of step sizes (--vehicle-only)")
    args = ap.parse_args(argv)
    from ..masters.fmu import load_fmu

    dist = runner_fmu_dir(args.dist, [VEHICLE_FILE] if args.vehicle_only else [VEHICLE_FILE, CUEING_FILE, MOTION_FILE])
    if args.vehicle_only:
        run = simulate_vehicle(load_fmu(dist / VEHICLE_FILE), args.manoeuvre, args.duration, args.step,
                               args.vehicle_parameters, args.steps)
        run.save(args.out)
        return 0
    run = simulate_chain(load_fmu(dist / VEHICLE_FILE), load_fmu(dist / CUEING_FILE), load_fmu(dist / MOTION_FILE),
                         args.manoeuvre, args.duration, args.step, vehicle_parameters=args.vehicle_parameters,
                         cueing_parameters=args.cueing_parameters, warmup=args.warmup)
    run.save(args.out)
    return 0


if __name__ == "__main__":
    try:
        code = main()
    except SystemExit as e:  # argparse
        code = e.code if isinstance(e.code, int) else 2
    except BaseException:
        import traceback

        traceback.print_exc()
        code = 1
    finish_child(code)
