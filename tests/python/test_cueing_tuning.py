"""The cueing tuning campaign (issue 20, item 4): the objective through ``platform cueing
--objective``, the CMA-ES search, ``run_tuning_campaign`` and its campaign file checks.

The objective's own composition (``objective`` = the mean of ``manoeuvre_cost``) is checked
against the crate's in-process function by ``tests/cli.rs``; here the Python side is checked
against the CLI's plain evaluation (``platform cueing --json``), a different path through it.
Small budgets on the bump (the shortest manoeuvre) keep this file well under a minute.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import tomllib

import numpy as np
import pytest

from conftest import REPO_ROOT

from platform_cosim.campaign import engine
from platform_cosim.campaign.schema import CampaignError
from platform_cosim.campaign.tuning import run_tuning_campaign
from platform_cosim.campaign.tuning_objective import (ObjectiveError, ObjectiveProcess, ObjectiveSetup,
                                                      ObjectiveTask, read_knobs)
from platform_cosim.campaign.tuning_search import StopRules, cma_search
from platform_cosim.campaign.tuning_spec import parse_tuning

CUES = REPO_ROOT / "tests" / "data" / "vehicle_cues"
FOUR = tuple(CUES / f"{m}.csv" for m in ("braking", "lane_change", "step_steer", "bump"))
BUMP = (CUES / "bump.csv",)
#: The vehicle model's g, and the classical washout, whose tuning most of these tests run
#: (the default algorithm is the predictive planner).
GRAVITY = (("gravity", 9.81), ("algorithm", 1))


def _plain_metrics(cli, manoeuvres, sets) -> dict:
    cmd = [str(cli), "cueing", "--json"] + [a for p in manoeuvres for a in ("--vehicle", str(p))]
    cmd += [f"--set={n}={v!r}" for n, v in sets]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return {m["name"]: m for m in json.loads(out)["manoeuvres"]}


def test_the_objective_of_the_defaults_matches_the_clis_own_evaluation(cli_path):
    task = ObjectiveTask(ObjectiveSetup(cli_path, FOUR, GRAVITY))
    try:
        row = task({"generation": 0, "index": 0, "params": {}})
    finally:
        task.close()
    plain = _plain_metrics(cli_path, FOUR, GRAVITY)
    assert set(plain) == {"braking", "lane_change", "step_steer", "bump"}
    for name, m in plain.items():
        assert row[f"ratio.{name}"] == pytest.approx(m["summed_perceived_error"] / m["summed_no_motion"], rel=1e-12)
        assert row[f"dominant.{name}"] == pytest.approx(m["dominant_ratio"], rel=1e-12)
        assert row[f"guard.{name}"] == m["guard_active_fraction"]
        assert row[f"contacts.{name}"] == m["end_stop_contacts"]
    # At the defaults (re-tuned in session 28 under the guard's present limits) every
    # manoeuvre keeps the guard within its budget (5 %), so each cost is its ratio (no penalty
    # charged: the targets are met) and the objective their mean.
    for n in plain:
        assert row[f"guard.{n}"] <= 0.05, n
        assert row[f"cost.{n}"] == pytest.approx(row[f"ratio.{n}"], rel=1e-12), n
    assert row["objective"] == pytest.approx(np.mean([row[f"cost.{n}"] for n in plain]), rel=1e-12)
    knobs = read_knobs(cli_path, GRAVITY)
    assert len(knobs) == 12 and {k.name for k in knobs} <= set(row)
    for k in knobs:
        assert row[k.name] == k.value and k.low <= k.value <= k.high


#: Issue 18's washout, the defaults before session 28: with the guard's present limits it
#: shapes 18 % of the step steer, so the budget's penalty is charged there.
ISSUE_18_WASHOUT = {"k_f": 0.6175, "k_z": 0.7792, "omega_tilt": 7.960, "tilt_rate_max": 0.09356,
                    "tilt_acceleration_max": 0.6977, "tilt_max": 0.3442, "omega_pitch": 0.9133,
                    "omega_heave": 1.424, "zeta_heave": 0.5002, "omega_heave_break": 0.5332}


def test_the_guards_budget_is_charged_where_the_guard_works_too_often(cli_path):
    task = ObjectiveTask(ObjectiveSetup(cli_path, FOUR, GRAVITY))
    try:
        row = task({"generation": 0, "index": 0, "params": ISSUE_18_WASHOUT})
    finally:
        task.close()
    plain = _plain_metrics(cli_path, FOUR, GRAVITY + tuple(ISSUE_18_WASHOUT.items()))
    for name, m in plain.items():
        assert row[f"guard.{name}"] == m["guard_active_fraction"]
        # 20 per unit of guard share over the budget, 0 where the guard stays within it.
        penalty = 20.0 * max(m["guard_active_fraction"] - 0.05, 0.0)
        assert row[f"cost.{name}"] == pytest.approx(row[f"ratio.{name}"] + penalty, rel=1e-12), name
    assert row["guard.step_steer"] > 0.05 and row["cost.step_steer"] > row["ratio.step_steer"] + 1.0
    assert row["cost.braking"] == row["ratio.braking"]
    assert row["objective"] == pytest.approx(np.mean([row[f"cost.{n}"] for n in plain]), rel=1e-12)


def test_a_persistent_process_answers_like_a_fresh_one_and_holds_to_its_baseline(cli_path):
    candidate = {"k_f": 0.45, "k_z": 0.3}
    with ObjectiveProcess(ObjectiveSetup(cli_path, BUMP, GRAVITY).command()) as process:
        start = process.evaluate({})
        first = process.evaluate(candidate)
        again = process.evaluate(candidate)
    assert first == again and first["status"] == "ok"
    with ObjectiveProcess(ObjectiveSetup(cli_path, BUMP, GRAVITY).command()) as fresh:
        assert fresh.evaluate(candidate) == first
    ratio = first["manoeuvres"][0]["summed_ratio"]
    assert ratio > start["manoeuvres"][0]["summed_ratio"], "the candidate should cue the bump worse than the defaults"
    held = ObjectiveSetup(cli_path, BUMP, GRAVITY, baseline=(start["manoeuvres"][0]["summed_ratio"],))
    with ObjectiveProcess(held.command()) as process:
        charged = process.evaluate(candidate)
    assert charged["objective"] == pytest.approx(first["objective"] + 50.0 * (ratio - start["manoeuvres"][0]["summed_ratio"]))


def test_a_refused_candidate_is_a_failed_answer_and_the_process_goes_on(cli_path):
    with ObjectiveProcess(ObjectiveSetup(cli_path, BUMP, GRAVITY).command()) as process:
        refused = process.evaluate({"k_f": -1.0})
        after = process.evaluate({})
    assert refused["status"] == "failed" and "k_f" in refused["message"]
    assert after["status"] == "ok"
    task = ObjectiveTask(ObjectiveSetup(cli_path, BUMP, GRAVITY))
    try:
        with pytest.raises(ObjectiveError, match="k_f"):
            task({"params": {"k_f": -1.0}})
    finally:
        task.close()


def _search(cli_path, seed):
    knobs = read_knobs(cli_path, GRAVITY)
    task = ObjectiveTask(ObjectiveSetup(cli_path, BUMP, GRAVITY))
    try:
        f0 = task({"params": {}})["objective"]

        def evaluate(points, generation):
            return [task({"params": {k.name: k.from_unit(x) for k, x in zip(knobs, p)}})["objective"] for p in points]

        return f0, cma_search(evaluate, np.array([k.to_unit(k.value) for k in knobs]), f0, sigma=0.2, seed=seed,
                              stop=StopRules(generations=3, evaluations=1000, tolerance=0.0), popsize=6)
    finally:
        task.close()


def test_the_search_is_deterministic_for_a_seed_and_improves_on_its_start(cli_path):
    f0, a = _search(cli_path, seed=7)
    _, b = _search(cli_path, seed=7)
    _, c = _search(cli_path, seed=8)
    assert [g.values for g in a.generations] == [g.values for g in b.generations]
    assert np.array_equal(a.best_point, b.best_point) and a.best_value == b.best_value
    assert [g.values for g in a.generations] != [g.values for g in c.generations]
    assert a.evaluations == 18 and len(a.generations) == 3
    assert all(0.0 <= x <= 1.0 for g in a.generations for p in g.points for x in p)
    assert a.best_value < f0


def _tiny(tmp_path, cli_path, **tuning):
    spec = {"campaign": {"name": "tiny", "kind": "tuning", "seed": 5},
            "tuning": {"cli": str(cli_path), "manoeuvres": [str(p) for p in BUMP],
                       "set": {"gravity": 9.81, "algorithm": 1},
                       "knobs": ["k_z", "omega_heave", "omega_heave_break"], "explore": 0.5, "sigma_explore": 0.2,
                       "sigma": 0.05, "population": 4,
                       "stop": {"generations": 3}, **tuning}}
    return spec


def _rows(path):
    import pandas as pd

    return pd.read_parquet(path)


def test_a_tiny_campaign_writes_its_results_the_same_serially_and_on_two_workers(tmp_path, cli_path, capsys):
    spec = _tiny(tmp_path, cli_path)
    assert run_tuning_campaign(spec, None, tmp_path / "serial", progress=False) == 0
    with engine.connect(workers=2) as client:
        assert run_tuning_campaign(spec, client, tmp_path / "two", progress=False) == 0
    serial, two = _rows(tmp_path / "serial" / "tiny.parquet"), _rows(tmp_path / "two" / "tiny.parquet")
    # The start; two generations exploring (half of three); the explored best held to the
    # start's ratios (if it was better without the hold); one generation held.
    stages = list(serial["stage"])
    assert stages[0] == "start" and stages[1:9] == ["explore"] * 8 and stages[-4:] == ["search"] * 4
    assert len(serial) in (13, 14)
    assert list(serial["generation"][:9]) == [0] + [1] * 4 + [2] * 4
    assert (serial["status"] == "ok").all()
    columns = ["stage", "generation", "index", "key", "objective", "cost.bump", "ratio.bump", "k_z", "omega_heave"]
    assert serial[columns].equals(two[columns])
    # Only the searched knobs move; the objective at generation 0 is the start's.
    assert serial["k_f"].nunique() == 1 and serial["k_z"].nunique() > 1
    held = serial[serial["stage"] != "explore"]
    best = tomllib.loads((tmp_path / "serial" / "tiny.best.toml").read_text())["tuning"]["start"]
    assert best["k_z"] == held.loc[held["objective"].idxmin(), "k_z"]
    assert f"--set k_z={best['k_z']!r}" in (tmp_path / "serial" / "tiny.best.args").read_text()
    summary = json.loads((tmp_path / "serial" / "tiny.summary.json").read_text())
    assert summary["best"]["objective"] == held["objective"].min() < summary["start"]["objective"]
    assert (tmp_path / "serial" / "tiny.png").stat().st_size > 10_000
    assert len(list((tmp_path / "serial").glob("tiny.csv"))) == 1


def test_a_rerun_takes_its_answers_from_the_earlier_rows(tmp_path, cli_path):
    spec = _tiny(tmp_path, cli_path)
    out = tmp_path / "out"
    assert run_tuning_campaign(spec, None, out, progress=False) == 0
    first = _rows(out / "tiny.parquet")
    moved = tmp_path / "cli"
    shutil.copy(cli_path, moved)
    spec["tuning"]["cli"] = str(moved)
    # A different binary is a different setup: nothing reused, same answers all the same.
    assert run_tuning_campaign(spec, None, out, progress=False) == 0
    assert _rows(out / "tiny.parquet")["objective"].equals(first["objective"])
    lines = (out / "tiny.rows.jsonl").read_text().splitlines()
    assert run_tuning_campaign(spec, None, out, progress=False) == 0
    assert (out / "tiny.rows.jsonl").read_text().splitlines() == lines, "a rerun re-evaluated what it had"
    assert _rows(out / "tiny.parquet")["objective"].equals(first["objective"])


@pytest.mark.parametrize("change, needle", [
    ({"tuning": {"knobs": ["k_q"]}}, "tuning.knobs: 'k_q' is not a knob"),
    ({"tuning": {"sigmaa": 0.1}}, "tuning.sigmaa: unknown key"),
    ({"tuning": {"stop": {"generation": 3}}}, "tuning.stop.generation: unknown key"),
    ({"tuning": {"stop": {"evaluations": 0}}}, "tuning.stop.evaluations: must be an integer ≥ 1"),
    ({"tuning": {"sigma": 2.0}}, "tuning.sigma: is in units of each knob's range"),
    ({"tuning": {"explore": 1.0}}, "tuning.explore: is a share of the budget"),
    ({"tuning": {"elitist": 1}}, "tuning.elitist: must be true or false"),
    ({"tuning": {"drives": ["no/such/drive.csv"]}}, "tuning.drives: no/such/drive.csv: no such file"),
    ({"tuning": {"set": {"gravity": "9.81"}}}, "tuning.set.gravity: must be a finite number"),
    ({"tuning": {"start": {"k_f": -1.0}}}, "tuning.set / tuning.start"),
    ({"tuning": {"cli": "/no/platform"}}, "tuning.cli: /no/platform: no such file"),
    ({"grid": {"payload": [1, 2]}}, "grid: a tuning campaign has only [campaign] and [tuning]"),
    ({"campaign": {"name": "a b"}}, "campaign.name"),
    ({"tuning": {"hold": "washout"}}, "tuning.hold: must be true, false or \"classical\""),
    ({"tuning": {"preview": True}}, "tuning.preview: a preview is for the predictive planner"),
    ({"tuning": {"preview": 1}}, "tuning.preview: must be true or false"),
])
def test_bad_campaign_keys_are_named(tmp_path, cli_path, change, needle):
    spec = _tiny(tmp_path, cli_path)
    for table, values in change.items():
        spec.setdefault(table, {}).update(values)
    with pytest.raises(CampaignError) as error:
        run_tuning_campaign(spec, None, tmp_path / "out", progress=False)
    assert needle in str(error.value)


@pytest.mark.parametrize("name", ["cueing_tuning", "cueing_tuning_from_issue_11"])
def test_the_shipped_campaign_files_parse(cli_path, monkeypatch, name):
    monkeypatch.chdir(REPO_ROOT)
    spec = parse_tuning(tomllib.loads((REPO_ROOT / "campaigns" / f"{name}.toml").read_text()))
    assert [p.stem for p in spec.manoeuvres] == ["braking", "lane_change", "step_steer", "bump"]
    assert spec.hold and spec.stop.evaluations >= 1600 and spec.name == name


def test_the_predictive_campaign_file_parses(cli_path, monkeypatch):
    monkeypatch.chdir(REPO_ROOT)
    spec = parse_tuning(tomllib.loads((REPO_ROOT / "campaigns" / "predictive_tuning.toml").read_text()))
    assert [p.stem for p in spec.manoeuvres] == ["braking", "lane_change", "step_steer", "bump"]
    assert spec.hold and spec.hold_to == "classical" and spec.preview is False
    # algorithm stays an Integer (the CLI refuses 2.0), and the knobs are the planner's.
    assert ("algorithm", 2) in spec.sets and isinstance(dict(spec.sets)["algorithm"], int)
    knobs = [k.name for k in read_knobs(cli_path, spec.sets)]
    assert knobs[:4] == ["forecast_decay", "forecast_decay_heave", "washout_tilt", "washout_heave"]


def test_a_predictive_campaign_is_held_to_the_classical_washouts_ratios(tmp_path, cli_path):
    spec = {"campaign": {"name": "tiny_predictive", "kind": "tuning", "seed": 3},
            "tuning": {"cli": str(cli_path), "manoeuvres": [str(p) for p in BUMP],
                       "set": {"gravity": 9.81, "algorithm": 2}, "hold": "classical", "preview": True,
                       "knobs": ["washout_heave"], "sigma": 0.1, "population": 2,
                       "stop": {"generations": 1}}}
    assert run_tuning_campaign(spec, None, tmp_path, progress=False) == 0
    rows = _rows(tmp_path / "tiny_predictive.parquet")
    washout = _plain_metrics(cli_path, BUMP, GRAVITY)["bump"]
    classical = washout["summed_perceived_error"] / washout["summed_no_motion"]
    previewed = subprocess.run([str(cli_path), "cueing", "--json", "--set", "gravity=9.81", "--set", "algorithm=2",
                                "--preview", "--vehicle", str(BUMP[0])], capture_output=True, text=True, check=True)
    m = json.loads(previewed.stdout)["manoeuvres"][0]
    start = rows.iloc[0]
    assert start["ratio.bump"] == m["summed_perceived_error"] / m["summed_no_motion"]
    # Better than the washout: the hold to its ratio charges nothing.
    assert start["ratio.bump"] < classical and start["cost.bump"] == start["ratio.bump"]
    summary = json.loads((tmp_path / "tiny_predictive.summary.json").read_text())
    assert summary["hold_to"] == "classical" and summary["preview"] is True
