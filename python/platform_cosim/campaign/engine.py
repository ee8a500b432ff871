"""The campaign engine: samples as ``dask.distributed`` tasks (or serially), results in order.

:func:`connect` gives a client: a ``LocalCluster`` of single-threaded worker processes, one
per core (the FMUs and numpy are CPU-bound and the FMUs' log dispatch is per process, so
processes, not threads), or ``Client(ADDRESS)`` of an existing cluster (``dask scheduler``
and ``dask worker`` started anywhere); the code after it is the same for both.

:func:`evaluate` runs ``task(sample) -> dict`` for every sample. A task that raises becomes a
row ``status="failed"`` with the exception's text (for an FMU's refusal, its own log lines),
never a failed campaign; a worker killed mid-task costs only time, because the scheduler
reschedules its tasks on the others (``distributed.scheduler.allowed-failures``, 3 by
default; a task whose workers die more often than that is recorded ``status="lost"`` and run
again on the next resume). Results come back as they finish, for the progress bar and the
incremental result file, and are returned in the samples' order.

:func:`run_sweep` is a whole sweep campaign: plan the samples, skip those already in the
results, evaluate the rest, write the table and the summary.
"""

from __future__ import annotations

import logging
import os
import time
import traceback
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import Callable

from .progress import Progress

#: The statuses of a row: the task ran (``ok``), raised (``failed``), or never finished
#: because its workers kept dying (``lost``; retried on resume).
STATUSES = ("ok", "failed", "lost")


@contextmanager
def connect(scheduler: str | None = None, workers: int | None = None):
    """A ``dask.distributed.Client``: of the cluster at ``scheduler`` (``tcp://host:port``), or
    of a new ``LocalCluster`` with ``workers`` single-threaded worker processes (default: one
    per core), closed on exit."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="20s")
        try:
            yield client
        finally:
            client.close()
        return
    n = workers if workers is not None else (os.cpu_count() or 1)
    if n < 1:
        raise ValueError(f"workers must be ≥ 1, got {n}")
    # dask's statistical profiler samples every worker's stack every 10 ms and keeps the
    # profiles of the last 1,000 s: CPU a campaign needs, and worker memory that grows for
    # its first quarter hour (measured: +9 MB per worker over 2,700 short samples with it,
    # +2.3 MB over 1,800 without). A cluster started elsewhere sets it for its own workers
    # (DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False, docs/campaigns.md). The rest of
    # that growth is the worker's bounded event logs filling up (1,000s of entries, a few per
    # task); kept short, a worker's memory is flat after its first 1,000 samples (measured:
    # +0.0 MB from 1,200 to 2,000 samples, against +0.6 MB from 1,200 to 2,100 with the defaults).
    with dask.config.set({"distributed.worker.profile.enabled": False,
                          "distributed.admin.low-level-log-length": 10,
                          "distributed.admin.log-length": 10}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


class Guarded:
    """``task`` with its exceptions turned into ``failed`` rows and its wall time measured;
    a picklable object, so dask ships it like the task it wraps."""

    def __init__(self, task: Callable[[dict], dict]):
        self.task = task

    def __call__(self, sample: dict) -> dict:
        started = time.perf_counter()
        try:
            result = dict(self.task(sample))
            result.setdefault("status", "ok")
            result.setdefault("message", None)
        except Exception as e:  # noqa: BLE001 - a failing sample is a result, not the end of the campaign
            text = str(e) or type(e).__name__
            if not isinstance(e, _expected_errors()):
                text = f"{type(e).__name__}: {text}\n" + "".join(traceback.format_tb(e.__traceback__)[-3:])
            result = {"status": "failed", "message": text}
        result["wall_time_s"] = time.perf_counter() - started
        return result


def _expected_errors() -> tuple[type, ...]:
    from ..errors import PlatformError

    return (PlatformError,)


def evaluate(client, task: Callable[[dict], dict], samples: list[dict], *, progress: bool = True, label: str = "",
             on_result: Callable[[int, dict], None] | None = None, skipped: int = 0) -> list[dict]:
    """``task(sample)`` for every sample, as dask tasks on ``client`` (``None``: serially in
    this process); the result dicts in the samples' order, each with ``status`` (``ok``,
    ``failed`` with ``message``, or ``lost``) and ``wall_time_s``. ``on_result(i, result)``
    is called on this thread as each one finishes (the incremental result file)."""
    bar = Progress(len(samples), label, enabled=progress, skipped=skipped)
    results: list[dict | None] = [None] * len(samples)
    guarded = Guarded(task)

    def finish(i: int, result: dict) -> None:
        results[i] = result
        bar.update(result["status"] != "ok")
        if on_result is not None:
            on_result(i, result)

    try:
        if client is None:
            for i, sample in enumerate(samples):
                finish(i, guarded(sample))
        elif samples:
            from distributed import as_completed

            token = uuid.uuid4().hex[:10]
            keys = [f"{label or 'sample'}-{token}-{i}" for i in range(len(samples))]
            futures = client.map(guarded, samples, key=keys, pure=False)
            where = {f.key: i for i, f in enumerate(futures)}
            for future in as_completed(futures):
                i = where[future.key]
                try:
                    result = future.result()
                except Exception as e:  # noqa: BLE001 - KilledWorker: its workers kept dying
                    result = {"status": "lost", "message": f"{type(e).__name__}: {e}", "wall_time_s": None}
                future.release()
                finish(i, result)
    finally:
        bar.close()
    return results  # type: ignore[return-value]


# ---- sweep campaigns ---------------------------------------------------------------------------


def fmu_paths(campaign, fmu_dir: Path | None = None) -> dict[str, Path]:
    """The FMU files of the campaign's system, by role, in ``fmu_dir`` (default: the file's
    ``system.fmu_dir``); :class:`~.schema.CampaignError` naming the missing ones."""
    from .evaluators import FILES
    from .samplers import ROLES
    from .schema import CampaignError

    folder = Path(fmu_dir) if fmu_dir is not None else campaign.fmu_dir
    paths = {role: folder / FILES[role] for role in ROLES[campaign.system]}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise CampaignError(f"{campaign.path}: system: missing FMU(s) {', '.join(missing)} "
                            "(build them into dist/, or give --fmu-dir)")
    return paths


def prepare(campaign, fmu_dir: Path | None = None, traces: Path | None = None):
    """(samples, task config, FMU refs) of a sweep campaign, planned on the client."""
    from ..masters.fmu import load_fmu
    from .evaluators import fmu_ref
    from .samplers import plan, route

    paths = fmu_paths(campaign, fmu_dir)
    refs = {role: fmu_ref(p) for role, p in paths.items()}
    archives = {role: load_fmu(p) for role, p in paths.items()}
    identity = {"system": campaign.system, "fmus": {r: ref.sha256 for r, ref in refs.items()}, "step": campaign.step,
                "runs": [r if "/" not in r else os.path.basename(r) + ":" + _file_hash(r) for r in campaign.runs],
                "stop_time": campaign.stop_time}
    samples = plan(campaign, archives, identity)
    if campaign.limit is not None:
        samples = samples[: campaign.limit]
    config = {"system": campaign.system, "fmus": refs, "step": campaign.step, "runs": list(campaign.runs),
              "stop_time": campaign.stop_time, "route": route(campaign, archives), "keep": list(campaign.keep),
              "traces": str(Path(traces).resolve()) if traces is not None else None}
    return samples, config, refs


def _file_hash(path: str) -> str:
    from .evaluators import file_sha256

    return file_sha256(path)[:16]


def run_sweep(campaign, client, out_dir: Path, *, fmu_dir: Path | None = None, traces: bool = False,
              progress: bool = True, log: Callable[[str], None] | None = print) -> list[dict]:
    """Runs a sweep campaign on ``client`` (``None``: serially) and writes its results under
    ``out_dir`` (:mod:`.results`); returns every row (resumed and new) in sample order."""
    from .evaluators import SampleTask, share_fmus
    from .results import ResultStore

    out_dir = Path(out_dir)
    trace_dir = out_dir / f"{campaign.name}_traces" if traces else None
    if trace_dir is not None:
        trace_dir.mkdir(parents=True, exist_ok=True)
    samples, config, refs = prepare(campaign, fmu_dir, trace_dir)
    store = ResultStore(out_dir, campaign.name)
    todo = [s for s in samples if not store.done(s["key"])]
    resumed = len(samples) - len(todo)
    if log:
        where = "serially" if client is None else f"on {len(client.scheduler_info().get('workers', {}))} worker(s)"
        log(f"campaign {campaign.name}: {len(samples)} samples, {resumed} already in {store.rows_path}, "
            f"{len(todo)} to run {where}")
    if client is not None and todo:
        share_fmus(client, refs.values())
    task = SampleTask(config)

    def record(i: int, result: dict) -> None:
        store.append(make_row(todo[i], result))

    evaluate(client, task, todo, progress=progress, label=campaign.name, on_result=record, skipped=resumed)
    rows = store.rows_for([s["key"] for s in samples])
    store.write_tables(rows)
    return rows


def make_row(sample: dict, result: dict) -> dict:
    """One result row: index, key, seed, the parameters, then the task's metrics and status."""
    row = {"index": sample["index"], "key": sample["key"], "seed": sample["seed"]}
    row.update(sample["parameters"])
    for k, v in result.items():
        if k not in row:
            row[k] = v
    return row
