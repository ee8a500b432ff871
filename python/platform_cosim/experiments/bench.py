"""Times the fmpy co-simulation master on the 40 s sine run, and says where its time goes.

    .venv/bin/platform-cosim bench [--fmu-dir dist] [--mode cascade_ff]
        [--runs 5] [--profile-seconds 5]

The figure is seconds of wall time per simulated second of ``master.simulate`` (the loop
only: instantiation and initialization excluded), the median of ``--runs`` whole runs with
their range, since the machine may be shared. It compares with the two Rust rows of
``cargo bench --bench fmu_step``: the same loop in process, and through the C ABI.

Then the breakdown of one communication step (six fmi2 calls in the SPEC §6 order):

* each call timed where the master makes it, during a run (so the FMUs do their real work),
  through fmpy's ``FMU2Slave`` method: a Python method, fmpy's ``_call`` with its status
  check, then the ctypes foreign call;
* the same path and the bare ctypes function object for an fmi2GetReal of no variables: the
  cost of a call as such, as good as none of it the FMU's (the Rust C-ABI bench puts the
  FMU's side of an empty call at ~10 ns, and the FMUs' whole work per step at under 1 µs);
* a cProfile of a ``--profile-seconds`` run, for the master's own Python (numpy slicing, the
  reference, the reader and writer objects).

First of all, MotionSystem.fmu (issue 10, item 5: ≥ 1,000× real time): the same 40 s sine run
through fmpy at a 10 ms communication step (``motion_system.simulate_motion_system``: get 18
outputs, set 3 references, fmi2DoStep of 10 ms, which closes ten 1 ms samples of the loop
inside the FMU), the loop only, median of ``--runs`` runs. ``--motion-system-only`` stops
after it.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import statistics
import sys
import timeit
from pathlib import Path
from time import perf_counter_ns

from fmpy.fmi2 import fmi2Real, fmi2ValueReference

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from ..masters.fmu import load_fmu, open_pair
from ..masters.closed_loop import (
    CONTROLLER_INPUTS,
    CONTROLLER_OUTPUTS,
    PLANT_INPUTS,
    PLANT_OUTPUTS,
    ClosedLoop,
    controller_parameters_for,
    simulate,
)
from ..masters.motion_system import MOTION_SYSTEM_FILE, simulate_motion_system
from .references import MODES, RUNS, sine_reference

PLANT_FILE = "PneumaticPlatform.fmu"
CONTROLLER_FILE = "CascadeController.fmu"
H = 1e-3
MS_H = 10e-3  # s: MotionSystem's communication step in its benchmark
MS_TARGET = 1000.0  # × real time


def _median_and_range(samples: list[float]) -> tuple[float, float, float]:
    return statistics.median(samples), min(samples), max(samples)


def time_runs(plant, controller, mode: str, runs: int) -> list[float]:
    """Seconds per simulated second of ``runs`` whole 40 s sine runs."""
    duration = RUNS["sine"].duration
    out = []
    for i in range(runs):
        traj = simulate(plant, controller, "sine", mode, h=H, tag=f"_bench{i}")
        out.append(traj.meta["wall_time"] / duration)
    return out


def time_motion_system_runs(motion_system, mode: str, runs: int, h: float = MS_H) -> list[float]:
    """Seconds per simulated second of ``runs`` whole 40 s sine runs of MotionSystem at ``h``."""
    duration = RUNS["sine"].duration
    out = []
    for i in range(runs):
        traj = simulate_motion_system(motion_system, "sine", mode, h=h, tag=f"_bench{i}")
        assert len(traj) == int(round(duration / h))
        out.append(traj.meta["wall_time"] / duration)
    return out


def _per_call_ns(call, number: int, repeat: int = 7) -> float:
    """Median nanoseconds of one ``call()``, over ``repeat`` batches of ``number`` calls."""
    return 1e9 * statistics.median(timeit.repeat(call, number=number, repeat=repeat)) / number


def _timed(function, bucket: list[int]):
    """``function`` with the nanoseconds of each call added to ``bucket = [total, count]``."""

    def call(*args):
        start = perf_counter_ns()
        result = function(*args)
        bucket[0] += perf_counter_ns() - start
        bucket[1] += 1
        return result

    return call


def _timer_overhead_ns(number: int) -> float:
    """What `_timed` records around a call that does nothing."""
    bucket = [0, 0]
    nothing = _timed(lambda *args: 0, bucket)
    for _ in range(number):
        nothing(None, None, 0, None)
    return bucket[0] / bucket[1]


#: (instance role, fmi2 function) of the six calls of a step, in the master's order.
STEP_CALLS = (
    ("plant", "fmi2GetReal", len(PLANT_OUTPUTS)),
    ("controller", "fmi2SetReal", len(CONTROLLER_INPUTS)),
    ("controller", "fmi2DoStep", None),
    ("controller", "fmi2GetReal", len(CONTROLLER_OUTPUTS)),
    ("plant", "fmi2SetReal", len(PLANT_INPUTS)),
    ("plant", "fmi2DoStep", None),
)


def call_breakdown(plant_archive, controller_archive, mode: str, seconds: float, number: int) -> dict:
    """Nanoseconds of each fmi2 call of a step as the master makes it (timed during a
    ``seconds`` run), and of an empty call through fmpy and through ctypes."""
    controller_params = controller_parameters_for(mode)
    buckets = {(role, name): [0, 0] for role, name, _ in STEP_CALLS}
    p, c = open_pair(plant_archive, controller_archive, None, controller_params, tag="_bench_calls")
    with p, c:
        for role, name, _ in STEP_CALLS:
            slave = (p if role == "plant" else c).slave
            # An instance attribute shadows fmpy's method for this slave only.
            setattr(slave, name, _timed(getattr(slave, name), buckets[(role, name)]))
        ClosedLoop(p, c, sine_reference, h=H).run(int(round(seconds / H)))
    overhead = _timer_overhead_ns(number)
    in_loop = {key: total / count - overhead for key, (total, count) in buckets.items()}

    p, c = open_pair(plant_archive, controller_archive, None, controller_params, tag="_bench_empty")
    with p, c:
        slave = p.slave
        vrs = (fmi2ValueReference * 1)(0)
        values = (fmi2Real * 1)()
        raw = slave._functions["fmi2GetReal"]  # fmpy's ctypes function object
        empty_fmpy = _per_call_ns(lambda: slave.fmi2GetReal(slave.component, vrs, 0, values), number)
        empty_ctypes = _per_call_ns(lambda: raw(slave.component, vrs, 0, values), number)
    return {
        "in_loop": in_loop,
        "empty_fmpy": empty_fmpy,
        "empty_ctypes": empty_ctypes,
        "reference": _per_call_ns(lambda: sine_reference(12.345), number),
    }


def profile_run(plant, controller, mode: str, seconds: float, top: int = 14) -> str:
    """cProfile of a ``seconds`` sine run: the functions with the most own time."""
    profiler = cProfile.Profile()
    profiler.enable()
    simulate(plant, controller, "sine", mode, h=H, duration=seconds, tag="_bench_profile")
    profiler.disable()
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(top)
    return text.getvalue()


def _table(breakdown: dict, step: float) -> str:
    """The breakdown of a master step of ``step`` ns (the median of the whole runs)."""
    lines = [f"{'per communication step':<32} {'as made':>9}"]
    calls = 0.0
    for role, name, n in STEP_CALLS:
        ns = breakdown["in_loop"][(role, name)]
        calls += ns
        label = f"{name} {role}" + (f" ({n})" if n else "")
        lines.append(f"{label:<32} {ns:>6.0f} ns")
    empty_fmpy, empty_ctypes = breakdown["empty_fmpy"], breakdown["empty_ctypes"]

    def share(ns: float) -> str:
        return f"{ns:7.0f} ns ({100 * ns / step:3.0f} %)"

    lines += [
        "",
        f"an empty call (fmi2GetReal of no variable): {empty_fmpy:.0f} ns through fmpy, "
        f"{empty_ctypes:.0f} ns through ctypes alone",
        f"a master step (the median of the runs above)      {step:7.0f} ns",
        f"  the six fmi2 calls                             {share(calls)}",
        f"    ctypes: six empty crossings                  {share(6 * empty_ctypes)}",
        f"    fmpy: six times method, _call, status check  {share(6 * (empty_fmpy - empty_ctypes))}",
        f"    the rest: argument conversion, FMU work      {share(calls - 6 * empty_fmpy)}",
        "      (the FMUs' own work alone: the `cargo bench --bench fmu_step` row",
        "      'loop through the C ABI', under 1 µs per step)",
        f"  the master's own Python (buffers, numpy)       {share(step - calls)}",
        f"    of which the reference                       {share(breakdown['reference'])}",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim bench", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmu-dir", type=Path, default=None, help=FMU_DIR_HELP)
    parser.add_argument("--mode", choices=sorted(MODES), default="cascade_ff", help="controller mode (default: cascade_ff)")
    parser.add_argument("--runs", type=int, default=5, help="whole 40 s runs to time")
    parser.add_argument("--calls", type=int, default=20_000, help="calls per timed batch in the breakdown")
    parser.add_argument("--breakdown-seconds", type=float, default=10.0, help="length of the run whose calls are timed")
    parser.add_argument("--profile-seconds", type=float, default=5.0, help="length of the profiled run (0: none)")
    parser.add_argument("--motion-system-only", action="store_true", help="time MotionSystem only")
    args = parser.parse_args(argv)
    args.fmu_dir = runner_fmu_dir(args.fmu_dir, [MOTION_SYSTEM_FILE] + ([] if args.motion_system_only else [PLANT_FILE, CONTROLLER_FILE]))

    ms_path = args.fmu_dir / MOTION_SYSTEM_FILE
    if not ms_path.is_file():
        print(f"missing {ms_path}: build it with `cargo run --release -p fmu-build`", file=sys.stderr)
        return 2
    per_second = time_motion_system_runs(load_fmu(ms_path), args.mode, args.runs)
    median, low, high = _median_and_range(per_second)
    verdict = "meets" if 1 / median >= MS_TARGET else "MISSES"
    print(f"MotionSystem through fmpy, 40 s sine, {args.mode}, {1e3 * MS_H:g} ms communication step, {args.runs} runs:")
    print(
        f"  {1e3 * median:.2f} ms per simulated s (= {1 / median:,.0f} x real time, {verdict} the "
        f"{MS_TARGET:,.0f}x target)  [{1 / high:,.0f} – {1 / low:,.0f} x]"
    )
    print(f"  {1e6 * median * MS_H:.1f} µs per communication step of {1e3 * MS_H:g} ms")
    print()
    if args.motion_system_only:
        return 0

    paths = [args.fmu_dir / PLANT_FILE, args.fmu_dir / CONTROLLER_FILE]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print(
            f"missing {', '.join(missing)}: build them with `cargo run --release -p fmu-build`",
            file=sys.stderr,
        )
        return 2
    plant, controller = (load_fmu(p) for p in paths)

    per_second = time_runs(plant, controller, args.mode, args.runs)
    median, low, high = _median_and_range(per_second)
    print(f"fmpy master, 40 s sine, {args.mode}, {args.runs} runs:")
    print(
        f"  {median:.3f} s per simulated s (= {1 / median:.1f} x real time)  [{low:.3f} – {high:.3f} s]"
    )
    print(f"  {1e6 * median * H:.1f} µs per communication step of {1e3 * H:g} ms")
    print()
    breakdown = call_breakdown(plant, controller, args.mode, args.breakdown_seconds, args.calls)
    print(_table(breakdown, 1e9 * median * H))
    if args.profile_seconds > 0:
        print()
        print(f"cProfile of a {args.profile_seconds:g} s run (own time; the ctypes calls count in fmpy's _call):")
        print(profile_run(plant, controller, args.mode, args.profile_seconds))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
