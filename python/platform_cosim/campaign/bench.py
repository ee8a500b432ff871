"""The campaign engine's benchmark (issue 20, item 5): throughput, overhead, worker memory.

    .venv/bin/python -m platform_cosim.campaign.bench [--campaign campaigns/tolerances.toml]
        [--samples 60] [--workers 2] [--noop 1000] [--memory-samples 1000]

1. **Throughput**: the first ``--samples`` samples of the campaign, serially in this process
   and on a LocalCluster of ``--workers`` single-threaded worker processes (started before
   the clock runs, the FMUs shared and unpacked by one warm-up task per worker); samples per
   second and the speed-up.
2. **Scheduling overhead**: ``--noop`` tasks that do nothing, on the same cluster: wall time
   per task (submit, schedule, run, return, as :func:`engine.evaluate` does it).
3. **Worker memory**: ``--memory-samples`` short samples (the campaign's parameters, the
   pulse run cut at 2 s) on the cluster, each worker's RSS after every tenth of them: a flat
   line means nothing is kept per run.

A benchmark, not a test: the numbers depend on the machine and on what else runs on it; the
results are printed and written as JSON (``--json``).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path


def _rss_mb() -> float:
    import psutil

    return psutil.Process().memory_info().rss / 2**20


class SeparateCluster:
    """``dask scheduler`` and ``workers`` × ``dask worker`` as processes of their own, each in
    its own session (as services on a machine are), on a free localhost port."""

    def __init__(self, workers: int):
        import socket
        import subprocess

        with socket.socket() as sock:
            sock.bind(("127.0.0.1", 0))
            port = sock.getsockname()[1]
        self.address = f"tcp://127.0.0.1:{port}"
        python_dir = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ, PYTHONPATH=python_dir, DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED="False")
        dask_bin = str(Path(sys.executable).with_name("dask"))
        spawn = lambda cmd: subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,  # noqa: E731
                                             start_new_session=True)
        self.procs = [spawn([dask_bin, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"])]
        self.procs += [spawn([dask_bin, "worker", self.address, "--nthreads", "1", "--no-dashboard"])
                       for _ in range(workers)]
        self.workers = workers

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=15)
            except Exception:  # noqa: BLE001
                p.kill()


def throughput(campaign, samples: int, workers: int, rounds: int = 3, separate: bool = False) -> dict:
    """Serial against cluster, interleaved in ``rounds`` (serial batch, cluster batch, …), so
    a change of the machine's load during the benchmark hits both alike. ``separate``: the
    cluster is :class:`SeparateCluster` instead of a LocalCluster."""
    import contextlib

    from . import engine
    from .evaluators import SampleTask, share_fmus

    planned, config, refs = engine.prepare(campaign)
    todo = planned[:samples]
    task = SampleTask(config)
    task(todo[0])  # warm: the FMUs unpacked in this process too
    batches = [todo[i::rounds] for i in range(rounds)]
    t_serial = t_parallel = 0.0
    serial, parallel = [], []
    load = [os.getloadavg()[0]]
    with contextlib.ExitStack() as stack:
        if separate:
            cluster = stack.enter_context(SeparateCluster(workers))
            client = stack.enter_context(engine.connect(_wait_for(cluster.address)))
            client.wait_for_workers(workers, timeout=60)
        else:
            client = stack.enter_context(engine.connect(workers=workers))
        share_fmus(client, refs.values())
        engine.evaluate(client, task, todo[:workers], progress=False)  # warm-up: one task per worker
        for batch in batches:
            started = time.perf_counter()
            serial += engine.evaluate(None, task, batch, progress=False)
            t_serial += time.perf_counter() - started
            started = time.perf_counter()
            parallel += engine.evaluate(client, task, batch, progress=False)
            t_parallel += time.perf_counter() - started
    load.append(os.getloadavg()[0])
    same = all({k: v for k, v in a.items() if k != "wall_time_s"} == {k: v for k, v in b.items() if k != "wall_time_s"}
               for a, b in zip(serial, parallel))
    return {"samples": len(todo), "rounds": rounds, "serial_s": t_serial, "serial_per_s": len(todo) / t_serial,
            "cluster_s": t_parallel, "cluster_per_s": len(todo) / t_parallel, "workers": workers,
            "speedup": t_serial / t_parallel, "identical_results": same,
            "failed": sum(r["status"] != "ok" for r in serial), "load_average": load}


def _wait_for(address: str, timeout: float = 30.0) -> str:
    """``address`` once a scheduler listens on it."""
    import socket

    host, port = address.removeprefix("tcp://").rsplit(":", 1)
    deadline = time.monotonic() + timeout
    while True:
        try:
            socket.create_connection((host, int(port)), timeout=1).close()
            return address
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)


def overhead(n: int, workers: int) -> dict:
    from . import engine
    from .evaluators import noop_task

    samples = [{"index": i} for i in range(n)]
    with engine.connect(workers=workers) as client:
        engine.evaluate(client, noop_task, samples[:50], progress=False)
        started = time.perf_counter()
        engine.evaluate(client, noop_task, samples, progress=False)
        wall = time.perf_counter() - started
    return {"tasks": n, "wall_s": wall, "per_task_ms": 1e3 * wall / n, "workers": workers}


def memory(campaign, n: int, workers: int) -> dict:
    from . import engine
    from .evaluators import SampleTask, share_fmus

    short = dataclasses.replace(campaign, runs=[r for r in campaign.runs if r == "pulse"] or campaign.runs[:1],
                                stop_time=2.0, samples=max(campaign.samples, n), limit=n)
    planned, config, refs = engine.prepare(short)
    task = SampleTask(config)
    trace = []
    with engine.connect(workers=workers) as client:
        share_fmus(client, refs.values())
        tenth = max(1, n // 10)
        done = 0
        for start in range(0, n, tenth):
            engine.evaluate(client, task, planned[start:start + tenth], progress=False)
            done += len(planned[start:start + tenth])
            rss = client.run(_rss_mb)
            trace.append({"samples": done, "rss_mb": sorted(rss.values())})
    first = trace[0]["rss_mb"]
    last = trace[-1]["rss_mb"]
    return {"samples": n, "trace": trace, "growth_mb": [b - a for a, b in zip(first, last)],
            "growth_per_sample_kb": [1024 * (b - a) / max(1, n - trace[0]["samples"]) for a, b in zip(first, last)]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m platform_cosim.campaign.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--campaign", type=Path, default=Path("campaigns/tolerances.toml"))
    ap.add_argument("--samples", type=int, default=60)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--noop", type=int, default=1000)
    ap.add_argument("--memory-samples", type=int, default=1000)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    from .schema import load

    campaign = load(args.campaign)
    result = {"campaign": str(args.campaign)}
    for key, separate, what in (("throughput", False, "LocalCluster"),
                                ("throughput_separate", True, "dask scheduler + dask worker processes")):
        t = result[key] = throughput(campaign, args.samples, args.workers, separate=separate)
        print(f"throughput, {t['samples']} samples of {args.campaign}: serial {t['serial_per_s']:.2f}/s, "
              f"{what}, {t['workers']} workers {t['cluster_per_s']:.2f}/s: {t['speedup']:.2f}× "
              f"(results identical: {t['identical_results']}; load average {t['load_average'][0]:.1f} → "
              f"{t['load_average'][1]:.1f})", flush=True)
    o = result["overhead"] = overhead(args.noop, args.workers)
    print(f"scheduling overhead: {o['tasks']} no-op tasks in {o['wall_s']:.2f} s: {o['per_task_ms']:.2f} ms per task",
          flush=True)
    m = result["memory"] = memory(campaign, args.memory_samples, args.workers)
    for point in m["trace"]:
        print(f"  after {point['samples']:5d} samples: worker RSS " + ", ".join(f"{x:.1f}" for x in point["rss_mb"]) + " MB")
    print(f"worker memory: growth over the last {m['samples'] - m['trace'][0]['samples']} samples "
          + ", ".join(f"{g:+.1f} MB" for g in m["growth_mb"]))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
