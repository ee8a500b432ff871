"""The cueing tuning as a campaign (issue 20): the washout's parameters optimised over the
manoeuvre library by CMA-ES, each generation's candidates evaluated in parallel on dask.

    .venv/bin/python -m platform_cosim.campaign campaigns/cueing_tuning.toml

One implementation of each part: the objective is the crate's (``src/cueing/tuning.rs``,
evaluated by ``platform cueing --objective``, :mod:`.tuning_objective`), the search is
:mod:`.tuning_search` (``cma``), the file's ``[tuning]`` table is :mod:`.tuning_spec`, the
outputs are :mod:`.tuning_results`; ``platform cueing --tune`` points here. The start's
ratios are measured first (in this process); with ``hold`` (the default) every candidate is
charged for a manoeuvre cued worse than at the start, as the former Rust search's second
stage did, so the objective minimised is the one it reported. docs/cueing-tuning.md.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np

from . import engine
from .schema import CampaignError
from .tuning_objective import ObjectiveError, ObjectivePlugin, ObjectiveProcess, ObjectiveSetup, ObjectiveTask, \
    candidate_line, read_knobs
from .tuning_results import plot_convergence, write_best, write_summary, write_table
from .tuning_search import FAILED_OBJECTIVE, StopRules, cma_search
from .tuning_spec import TuningSpec, parse_tuning

EXIT_DONE, EXIT_FAILED = 0, 1


class _Rows:
    """The evaluations so far, in order, and those of an earlier run of the same campaign (by
    key), appended to ``NAME.rows.jsonl`` generation by generation."""

    def __init__(self, path: Path):
        self.path = path
        self.rows: list[dict] = []
        self.earlier: dict[str, dict] = {}
        if path.is_file():
            for line in path.read_text().splitlines():
                try:
                    row = json.loads(line)
                except ValueError:
                    continue  # a line cut short by an interruption
                if row.get("status") == "ok" and "key" in row:
                    self.earlier[row["key"]] = row
        self._file = path.open("a")

    def add(self, rows: list[dict], fresh: list[dict]) -> None:
        self.rows.extend(rows)
        for row in fresh:
            self._file.write(json.dumps(row) + "\n")
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def _key(setup_key: str, params: dict) -> str:
    return hashlib.sha256(f"{setup_key}\n{candidate_line(params)}".encode()).hexdigest()[:16]


def _workers(client) -> str:
    if client is None:
        return "1 process (serial)"
    n = len(client.scheduler_info().get("workers", {}))
    return f"{n} dask worker{'s' if n != 1 else ''}"


def run_tuning_campaign(spec: dict, client, out_dir: Path, *, progress: bool = True) -> int:
    """Runs the tuning campaign ``spec`` (a parsed campaign file, ``[campaign]`` kind =
    "tuning" and ``[tuning]``) on ``client`` (``None``: serially in this process) and writes its
    results into ``out_dir``; 0 when done, 1 when some evaluations failed (the results are
    written all the same). A bad file raises :class:`~.schema.CampaignError`."""
    t = parse_tuning(spec)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    base_sets = t.sets + t.start
    try:
        knobs = read_knobs(t.cli, base_sets)
    except ObjectiveError as e:
        raise CampaignError(f"tuning.set / tuning.start: {e}") from None
    names = [k.name for k in knobs]
    unknown = [k for k in (t.knobs or ()) if k not in names]
    if unknown:
        raise CampaignError(f"tuning.knobs: {unknown[0]!r} is not a knob of the tuning (knobs: {', '.join(names)})")
    searched = [k for k in knobs if t.knobs is None or k.name in t.knobs]

    # The start, in this process: its ratios are what every candidate is held to.
    free = ObjectiveSetup(t.cli, t.manoeuvres, base_sets, None, t.preview)
    with ObjectiveProcess(free.command()) as process:
        try:
            answer = process.evaluate({})
        except ObjectiveError as e:
            raise CampaignError(f"tuning.set / tuning.start / tuning.manoeuvres: {e}") from None
    if answer.get("status") != "ok":
        raise CampaignError(f"tuning.set / tuning.start: the start cannot be evaluated: {answer.get('message')}")
    baseline = tuple(m["summed_ratio"] for m in answer["manoeuvres"]) if t.hold else None
    if t.hold and t.hold_to == "classical":
        # Held to the classical washout's ratios instead: the same chain with algorithm 1.
        classical_sets = tuple((n, v) for n, v in base_sets if n != "algorithm") + (("algorithm", 1),)
        with ObjectiveProcess(ObjectiveSetup(t.cli, t.manoeuvres, classical_sets).command()) as process:
            try:
                held = process.evaluate({})
            except ObjectiveError as e:
                raise CampaignError(f"tuning.hold = \"classical\": {e}") from None
        if held.get("status") != "ok":
            raise CampaignError(f"tuning.hold = \"classical\": the washout cannot be evaluated: {held.get('message')}")
        baseline = tuple(m["summed_ratio"] for m in held["manoeuvres"])
    final = ObjectiveSetup(t.cli, t.manoeuvres, base_sets, baseline, t.preview)
    start_task = ObjectiveTask(final)
    try:
        start_sample = {"stage": "start", "generation": 0, "index": 0, "key": _key(final.key(), {}), "params": {}}
        start_row = start_task(start_sample) | {"status": "ok", "message": None}
    finally:
        start_task.close()

    rows = _Rows(out_dir / f"{t.name}.rows.jsonl")
    rows.add([start_row], [] if start_row["key"] in rows.earlier else [start_row])
    explore = t.hold and t.explore > 0
    setups = {"explore": free, "search": final} if explore else {"search": final}
    plugins, tasks, keys = [], {}, {}
    for stage, setup in setups.items():
        name = None
        if client is not None:
            plugin = ObjectivePlugin(setup)
            client.register_plugin(plugin, name=plugin.name)
            plugins.append(plugin.name)
            name = plugin.name
        tasks[stage], keys[stage] = ObjectiveTask(setup, name), setup.key()
    best = [start_row["objective"]]
    # The bar redraws on a terminal; in a log, one line a generation says more.
    bar = progress and sys.stderr.isatty()

    def evaluator(stage: str):
        def evaluate_generation(points: list[np.ndarray], generation: int) -> list[float]:
            samples = []
            for i, u in enumerate(points):
                params = {k.name: k.from_unit(x) for k, x in zip(searched, u)}
                samples.append({"stage": stage, "generation": generation, "index": i,
                                "key": _key(keys[stage], params), "params": params})
            todo = [s for s in samples if s["key"] not in rows.earlier]
            label = f"{stage}, generation {generation} (best {best[0]:.6f})"
            done = engine.evaluate(client, tasks[stage], todo, progress=bar, label=label) if todo else []
            fresh = {}
            for sample, result in zip(todo, done):
                row = {k: v for k, v in sample.items() if k != "params"}
                if result.get("status") != "ok":
                    row.update(sample["params"])
                row.update(result)
                fresh[sample["key"]] = row
            out = [rows.earlier.get(s["key"]) or fresh[s["key"]] for s in samples]
            out = [dict(r, stage=stage, generation=s["generation"], index=s["index"]) for r, s in zip(out, samples)]
            rows.add(out, [fresh[s["key"]] for s in todo])
            values = [r["objective"] if r.get("status") == "ok" else FAILED_OBJECTIVE for r in out]
            if stage == "search":
                best[0] = min(best[0], *values)
            return values

        return evaluate_generation

    def log_generation(generation) -> None:
        if progress:
            print(f"generation {generation.number}: {len(generation.points)} candidates, best of the generation "
                  f"{min(generation.values):.6f}, best so far {generation.best_value:.6f}, step {generation.sigma:.3g}",
                  file=sys.stderr, flush=True)

    generations = []
    try:
        x0, f0 = np.array([k.to_unit(k.value) for k in searched]), start_row["objective"]
        budget = t.stop
        if explore:
            share = StopRules(max(1, round(t.explore * budget.generations)),
                              max(1, round(t.explore * budget.evaluations)), budget.tolerance)
            first = cma_search(evaluator("explore"), x0, f0, sigma=t.sigma_explore, seed=t.seed, stop=share,
                               popsize=t.population, inject_best=False, on_generation=log_generation)
            generations += first.generations
            used = first.evaluations
            if first.best_value < f0:
                # The explored best, held to the start's ratios: where the search goes on if better.
                number = len(generations) + 1
                held = evaluator("search")([first.best_point], number)[0]
                used += 1
                if held < f0:
                    x0, f0 = first.best_point, held
            budget = StopRules(max(1, budget.generations - len(generations)), budget.evaluations - used,
                               budget.tolerance)
        if budget.evaluations > 0:
            result = cma_search(evaluator("search"), x0, f0, sigma=t.sigma,
                                seed=t.seed + 1, stop=budget, popsize=t.population, inject_best=t.elitist,
                                first_generation=len(generations) + 2 if explore else 1,
                                on_generation=log_generation)
            generations += result.generations
            stop = result.stop
        else:
            stop = {"maxfevals": t.stop.evaluations}
    finally:
        rows.close()
        for task in tasks.values():
            task.close()
        for name in plugins:
            try:
                client.unregister_worker_plugin(name)
            except Exception as e:  # noqa: BLE001 - the results are what matters; say it and go on
                print(f"warning: could not remove the worker plugin {name}: {e}", file=sys.stderr)
    wall = time.perf_counter() - started
    return _report(t, rows.rows, generations, stop, searched, knobs, wall, _workers(client), out_dir)


def _report(t: TuningSpec, rows: list[dict], generations, stop: dict, searched, knobs, wall: float, workers: str,
            out_dir: Path) -> int:
    ok = [r for r in rows if r.get("status") == "ok" and r["stage"] != "explore"]
    failed = [r for r in rows if r.get("status") != "ok"]
    best = min(ok, key=lambda r: (r["objective"], r["generation"], r["index"]))
    start = rows[0]
    manoeuvres = [p.stem for p in t.manoeuvres]
    part = lambda row, what: {m: row[f"{what}.{m}"] for m in manoeuvres}  # noqa: E731
    knob_names = [k.name for k in knobs]
    summary = {
        "name": t.name, "seed": t.seed, "sigma": t.sigma,
        "elitist": t.elitist, "explore": t.explore, "sigma_explore": t.sigma_explore,
        "population": len(generations[0].points) if generations else t.population,
        "hold": t.hold, "hold_to": t.hold_to, "preview": t.preview, "evaluations": len(rows), "generations": len(generations),
        "failed": len(failed), "wall_time_s": wall, "workers": workers,
        "stop": ", ".join(f"{k} {v}" for k, v in stop.items()) or "?",
        "knobs": knob_names, "searched": [k.name for k in searched], "manoeuvres": manoeuvres,
        "start": {"objective": start["objective"], "ratio": part(start, "ratio"), "cost": part(start, "cost"),
                  "parameters": {k: start[k] for k in knob_names}},
        "best": {"objective": best["objective"], "generation": best["generation"], "index": best["index"],
                 "ratio": part(best, "ratio"), "cost": part(best, "cost"),
                 "parameters": {k: best[k] for k in knob_names}},
    }
    written = write_table(rows, out_dir, t.name)
    header = (f"The best parameters of the cueing tuning {t.name!r}: objective {best['objective']!r} "
              f"(start {start['objective']!r}),\ngeneration {best['generation']}, over "
              f"{', '.join(manoeuvres)}. Use as [tuning.start] of a campaign, or see {t.name}.best.args.")
    written += write_best(best, knob_names, out_dir, t.name, header)
    written += write_summary(summary, out_dir, t.name)
    written.append(plot_convergence(rows, generations, [k.name for k in searched], out_dir / f"{t.name}.png",
                                    f"cueing tuning {t.name}: CMA-ES, {len(rows)} evaluations"))
    print(f"\ncueing tuning {t.name}: {len(rows)} evaluations in {len(generations)} generations, "
          f"{wall:.1f} s on {workers} (stopped: {summary['stop']})")
    print(f"  objective: start {start['objective']:.6f}, best {best['objective']:.6f} "
          f"(generation {best['generation']})")
    for m in manoeuvres:
        print(f"  {m}: summed-error ratio {start['ratio.' + m]:.4f} -> {best['ratio.' + m]:.4f}")
    print("  best: " + " ".join(f"{k}={best[k]:.6g}" for k in knob_names))
    print("wrote " + ", ".join(str(p) for p in written))
    if failed:
        print(f"RESULT: {len(failed)} evaluation(s) failed (see status/message in {written[1]})")
        return EXIT_FAILED
    return EXIT_DONE
