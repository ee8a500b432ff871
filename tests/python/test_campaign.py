"""Issue 20: campaigns as data, run on dask.distributed (platform_cosim.campaign).

The schema's errors, the samples and their seeds, the summary's fractions from rows, and,
through the FMUs: the same results bit for bit serially, on a LocalCluster and on a
scheduler and workers started as separate processes (``dask scheduler`` / ``dask worker``
from the venv, on free ports, stopped afterwards); resuming; a worker killed mid-campaign;
a parameter the FMU refuses, recorded failed with the FMU's own message. The campaigns are
short runs (pulse cut at 2 s) so the module takes well under a minute.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from platform_cosim.campaign import engine, samplers, summary
from platform_cosim.campaign.__main__ import main as campaign_main
from platform_cosim.campaign.results import ResultStore, read_rows
from platform_cosim.campaign.schema import CampaignError, load, parse

from conftest import REPO_ROOT
from platform_cosim.masters.fmu import load_fmu

PYTHON_DIR = Path(__file__).resolve().parents[2] / "python"
DASK = Path(sys.executable).with_name("dask")

SMALL = """
[campaign]
name = "small"
seed = 11
samples = 3

[system]
kind = "two_fmu"
fmu_dir = "{dist}"

[run]
references = ["pulse"]
stop_time = 2.0

[parameters]
sigma_heave = 1e-5

[grid]
mode = ["cascade", "cascade_ff"]

[random]
payload = {{ uniform = [0.5, 2.0] }}
"b0[1..3]" = {{ scale = 0.2 }}
noise_seed = {{ integers = [1, 1000000] }}
"""


def write(tmp_path: Path, text: str, name: str = "c.toml") -> Path:
    path = tmp_path / name
    path.write_text(text.format(dist=REPO_ROOT / "dist"))
    return path


def table(rows):
    """The rows without their wall times (the only column that may differ between runs)."""
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def identical(a: list[dict], b: list[dict]) -> None:
    """Bit-for-bit equality of result rows (floats compared by their bits, NaN = NaN)."""
    assert len(a) == len(b)
    for ra, rb in zip(table(a), table(b)):
        assert ra.keys() == rb.keys(), (ra.keys() ^ rb.keys())
        for k in ra:
            x, y = ra[k], rb[k]
            if isinstance(x, float) and isinstance(y, float):
                assert x.hex() == y.hex() or (math.isnan(x) and math.isnan(y)), (ra["index"], k, x, y)
            else:
                assert x == y, (ra["index"], k, x, y)


# ---- the schema -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "change, key, words",
    [
        (("[campaign]\n", "[campaign]\nbogus = 1\n"), "campaign.bogus", "unknown key"),
        (('kind = "two_fmu"', 'kind = "three_fmu"'), "system.kind", "must be one of"),
        (('payload = {{ uniform = [0.5, 2.0] }}', 'payload = {{ uniform = [2.0, 0.5] }}'), "random.payload.uniform",
         "low < high"),
        (('payload = {{ uniform = [0.5, 2.0] }}', 'payload = {{ gaussian = [1, 0.1] }}'), "random.payload.gaussian",
         "unknown key"),
        (('"b0[1..3]" = {{ scale = 0.2 }}', '"b0[1..3]" = {{ scale = 1.5 }}'), "random.b0[1..3].scale", "sign"),
        (('stop_time = 2.0', 'stop_time = -2.0'), "run.stop_time", "must be > 0"),
        (('references = ["pulse"]', 'references = ["nope.csv"]'), "run.references[0]", "neither a paper run"),
        (("seed = 11\n", ""), "campaign.seed", "need a seed"),
        (('mode = ["cascade", "cascade_ff"]', 'status = ["a"]'), "grid.status", "result column"),
    ],
)
def test_a_bad_campaign_file_names_the_file_the_key_and_the_problem(tmp_path, change, key, words):
    text = SMALL.replace(*change)
    assert text != SMALL
    path = write(tmp_path, text)
    with pytest.raises(CampaignError) as e:
        load(path)
    message = str(e.value)
    assert message.startswith(f"{path}: {key}: "), message
    assert words in message, message


def test_not_toml_and_unknown_parameters_are_usage_errors(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[campaign\nname = 1")
    assert campaign_main([str(bad), "--serial"]) == 2
    assert "not valid TOML" in capsys.readouterr().err
    path = write(tmp_path, SMALL.replace("sigma_heave", "sigma_heav"))
    assert campaign_main([str(path), "--serial", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "parameter 'sigma_heav'" in err and "did you mean" in err and "sigma_heave" in err, err
    assert campaign_main([str(path), "--serial", "--workers", "2"]) == 2


def test_the_help_explains_the_file_and_the_exit_codes(capsys):
    assert campaign_main(["--help"]) == 0
    text = capsys.readouterr().out
    for words in ("campaign file", "--scheduler", "--serial", "--traces", "docs/campaigns.md", "Exit status", "resume"):
        assert words in text, words


# ---- samples ----------------------------------------------------------------------------------


def test_samples_expand_the_grid_and_draw_each_leg_from_the_samples_own_seed(tmp_path, plant_fmu, controller_fmu):
    campaign = load(write(tmp_path, SMALL))
    archives = {"plant": plant_fmu, "controller": controller_fmu}
    samples = samplers.plan(campaign, archives, {"x": 1})
    assert [s["index"] for s in samples] == list(range(6))
    assert [s["parameters"]["mode"] for s in samples] == ["cascade"] * 3 + ["cascade_ff"] * 3
    nominal = [float(plant_fmu.variable(f"b0[{i}]").start) for i in (1, 2, 3)]
    for s in samples:
        p = s["parameters"]
        assert s["seed"] == samplers.sample_seed(11, s["index"])
        assert 0.5 <= p["payload"] <= 2.0 and p["sigma_heave"] == 1e-5
        ratios = [p[f"b0[{i}]"] / nominal[i - 1] for i in (1, 2, 3)]
        assert all(0.8 <= r <= 1.2 for r in ratios) and len(set(ratios)) == 3, ratios
    # a sample's draws depend on its seed only: a campaign with more samples per cell has
    # other indices, but sample (seed 11, index i) is the same wherever it is planned
    again = samplers.plan(load(write(tmp_path, SMALL)), archives, {"x": 1})
    assert again == samples
    assert len({s["key"] for s in samples}) == 6
    assert samplers.plan(campaign, archives, {"x": 2})[0]["key"] != samples[0]["key"]  # FMU hash in the key


def test_truncated_normal_and_choice_stay_in_their_support():
    import numpy as np

    from platform_cosim.campaign.schema import Distribution

    rng = np.random.default_rng(1)
    tn = Distribution("truncated_normal", (1.0, 0.5, 0.9, 1.1))
    xs = [samplers.draw(tn, rng) for _ in range(500)]
    assert min(xs) >= 0.9 and max(xs) <= 1.1 and abs(np.mean(xs) - 1.0) < 0.02
    ch = Distribution("choice", ("paper", "robust"))
    assert {samplers.draw(ch, rng) for _ in range(50)} == {"paper", "robust"}


# ---- the summary ------------------------------------------------------------------------------


def test_the_summary_fractions_and_percentiles_come_from_the_rows():
    rows = [
        {"index": i, "status": "ok", "verdict": "stable", "x.metric": float(i),
         "check:A": i % 4 != 0, "check:B": (i < 5) if i % 2 else None}
        for i in range(20)
    ] + [{"index": 20, "status": "failed", "message": "plant: refused", "check:A": None}]
    s = summary.summarize(rows, parameters=())
    assert s["status"] == {"ok": 20, "failed": 1, "lost": 0}
    a = s["requirements"]["A"]
    assert (a["samples"], a["failing"], a["fraction_failing"]) == (20, 5, 0.25)
    b = s["requirements"]["B"]  # applies to the 10 odd rows, fails on 5, 7, …, 19
    assert (b["samples"], b["failing"]) == (10, 8) and b["fraction_failing"] == 0.8
    m = s["metrics"]["x.metric"]
    assert (m["p0"], m["p50"], m["p100"], m["worst_index"]) == (0.0, 9.5, 19.0, 19)
    assert s["failures"] == [{"index": 20, "status": "failed", "message": "plant: refused"}]
    assert "25.0 %" in summary.markdown(s, "t")


# ---- through the FMUs -------------------------------------------------------------------------


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SeparateCluster:
    """``dask scheduler`` and ``dask worker`` processes on localhost (free ports)."""

    def __init__(self, workers: int):
        self.env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR), DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED="False")
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.scheduler = self._spawn([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                                      "--no-dashboard"])
        self.workers = [self.add_worker() for _ in range(workers)]

    def _spawn(self, cmd):
        return subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)

    def add_worker(self):
        # no nanny: the worker is this process, so killing it kills the worker for good
        return self._spawn([str(DASK), "worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                            "--local-directory", str(Path(os.environ.get("TMPDIR", "/tmp")))])

    def stop(self):
        for p in [*self.workers, self.scheduler]:
            if p.poll() is None:
                p.terminate()
        for p in [*self.workers, self.scheduler]:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


@pytest.fixture(scope="module")
def cluster():
    c = SeparateCluster(2)
    try:
        from distributed import Client

        with Client(c.address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield c
    finally:
        c.stop()


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("serial")
    campaign = load(write(tmp, SMALL))
    return engine.run_sweep(campaign, None, tmp / "out", progress=False, log=None)


def test_serial_runs_give_metrics_and_the_tables_hold_them(serial_rows, tmp_path):
    assert len(serial_rows) == 6 and all(r["status"] == "ok" for r in serial_rows), serial_rows
    r = serial_rows[0]
    for k in ("index", "key", "seed", "mode", "payload", "b0[1]", "pulse.heave_rms_mm", "pulse.end_stop", "verdict"):
        assert k in r, k
    assert math.isfinite(r["pulse.heave_rms_mm"]) and r["pulse.heave_rms_mm"] > 0
    assert len({row["pulse.heave_rms_mm"] for row in serial_rows}) == 6  # the parameters reach the FMUs


def test_the_same_bits_serially_in_any_order_on_a_local_cluster_and_on_separate_processes(
        serial_rows, cluster, tmp_path):
    campaign = load(write(tmp_path, SMALL))
    samples, config, refs = engine.prepare(campaign)
    from platform_cosim.campaign.evaluators import SampleTask

    reversed_results = engine.evaluate(None, SampleTask(config), samples[::-1], progress=False)
    identical([engine.make_row(s, r) for s, r in zip(samples[::-1], reversed_results)][::-1], serial_rows)
    with engine.connect(workers=2) as client:
        local = engine.run_sweep(campaign, client, tmp_path / "local", progress=False, log=None)
    identical(local, serial_rows)
    with engine.connect(cluster.address) as client:
        separate = engine.run_sweep(campaign, client, tmp_path / "separate", progress=False, log=None)
    identical(separate, serial_rows)
    # and what the files hold is what was computed: Parquet, CSV and the journal
    identical(read_rows(tmp_path / "separate" / "small.parquet"), serial_rows)
    identical(read_rows(tmp_path / "separate" / "small.rows.jsonl"), serial_rows)
    csv = read_rows(tmp_path / "separate" / "small.csv")
    assert [r["pulse.heave_rms_mm"] for r in csv] == [r["pulse.heave_rms_mm"] for r in serial_rows]


def test_a_rerun_resumes_and_a_torn_line_is_run_again(serial_rows, tmp_path, capsys):
    path = write(tmp_path, SMALL)
    out = tmp_path / "out"
    assert campaign_main([str(path), "--serial", "--out", str(out), "--limit", "4", "--no-progress"]) in (0, 1, 3)
    journal = out / "small.rows.jsonl"
    lines = journal.read_text().splitlines()
    assert len(lines) == 4
    journal.write_text("\n".join(lines[:3]) + "\n" + lines[3][: len(lines[3]) // 2])  # died mid-write
    capsys.readouterr()
    assert campaign_main([str(path), "--serial", "--out", str(out), "--no-progress"]) in (0, 1, 3)
    said = capsys.readouterr().out
    assert "6 samples, 3 already in" in said and "3 to run" in said, said
    identical(read_rows(out / "small.parquet"), serial_rows)
    capsys.readouterr()
    assert campaign_main([str(path), "--serial", "--out", str(out), "--no-progress"]) in (0, 1, 3)
    assert "6 samples, 6 already in" in capsys.readouterr().out


def test_a_refused_parameter_is_a_failed_row_with_the_fmus_message_and_the_rest_goes_on(cluster, tmp_path):
    text = SMALL.replace('[random]\npayload = {{ uniform = [0.5, 2.0] }}\n', '[random]\n').replace(
        'mode = ["cascade", "cascade_ff"]', 'payload = [1.0, 2.5]')
    campaign = load(write(tmp_path, text))
    with engine.connect(cluster.address) as client:
        rows = engine.run_sweep(campaign, client, tmp_path / "out", progress=False, log=None)
    assert [r["status"] for r in rows] == ["ok"] * 3 + ["failed"] * 3
    for r in rows[3:]:
        # the FMU's own words (fmi2SetReal's range check), through the worker, named by run
        assert r["message"].startswith("pulse: "), r["message"]
        assert "payload" in r["message"] and "max = 2" in r["message"], r["message"]
        assert r.get("pulse.heave_rms_mm") is None
    assert "max = 2" in (tmp_path / "out" / "small.csv").read_text()
    s = summary.summarize(rows)
    assert s["status"]["failed"] == 3 and "max = 2" in s["failures"][0]["message"]


def test_a_worker_killed_mid_campaign_costs_only_time(cluster, serial_rows, tmp_path):
    victim = cluster.add_worker()
    cluster.workers.append(victim)
    from distributed import Client

    campaign = load(write(tmp_path, SMALL.replace("samples = 3", "samples = 8")))
    samples, config, refs = engine.prepare(campaign)
    from platform_cosim.campaign.evaluators import SampleTask, share_fmus

    with Client(cluster.address, timeout="30s") as client:
        deadline = time.monotonic() + 60
        while victim.pid not in (by_pid := {pid: addr for addr, pid in client.run(os.getpid).items()}):
            assert time.monotonic() < deadline, "the third worker did not join"
            time.sleep(0.2)
        victim_address = by_pid[victim.pid]
        share_fmus(client, refs.values())
        seen, taken = [], []

        def kill_after_two(i, result):
            seen.append(i)
            if len(seen) == 2:
                taken.extend(client.processing(workers=[victim_address])[victim_address])
                os.kill(victim.pid, signal.SIGKILL)

        results = engine.evaluate(client, SampleTask(config), samples, progress=False, on_result=kill_after_two)
    assert victim.wait(timeout=10) == -signal.SIGKILL
    assert taken, "the killed worker had no task: nothing was tested"
    assert [r["status"] for r in results] == ["ok"] * len(samples), [r.get("message") for r in results]
    rows = [engine.make_row(s, r) for s, r in zip(samples, results)]
    # samples 0-2 are the serial campaign's samples 0-2 (same index, seed, parameters): same bits
    identical(rows[:3], serial_rows[:3])


def test_traces_go_to_files_only_when_asked(tmp_path):
    path = write(tmp_path, SMALL.replace("samples = 3", "samples = 1"))
    assert campaign_main([str(path), "--serial", "--out", str(tmp_path / "a"), "--no-progress"]) == 3
    assert not (tmp_path / "a" / "small_traces").exists()
    assert campaign_main([str(path), "--serial", "--out", str(tmp_path / "b"), "--no-progress", "--traces"]) == 3
    traces = sorted((tmp_path / "b" / "small_traces").glob("*.csv"))
    assert len(traces) == 2 and all(t.name.endswith("_pulse.csv") for t in traces), traces
    from platform_cosim.masters.closed_loop import Trajectory

    rows = read_rows(tmp_path / "b" / "small.parquet")
    traj = Trajectory.read_csv(traces[0])
    assert len(traj) == 2000 and traj.time[-1] == pytest.approx(1.999)
    assert float(abs(traj["heave_ref"] - traj["heave_true"]).max() * 1e3) == rows[0]["pulse.heave_max_mm"]


def test_the_engine_contract_order_failures_and_progress(capsys):
    from platform_cosim.campaign.evaluators import noop_task

    def task(sample):
        if sample["index"] == 2:
            raise ValueError("no good")
        return noop_task(sample)

    results = engine.evaluate(None, task, [{"index": i} for i in range(4)], label="t")
    assert [r["status"] for r in results] == ["ok", "ok", "failed", "ok"]
    assert [r.get("x") for r in results] == [0, 1, None, 3]
    assert "no good" in results[2]["message"]
    err = capsys.readouterr().err
    assert "4/4 done, 1 failed" in err and "/s" in err and "left" in err, err


def test_the_robustness_sweep_is_its_campaign_file():
    """One implementation: the sweep's grid is campaigns/robustness.toml's."""
    from platform_cosim.experiments import robustness

    campaign = robustness.load_campaign()
    assert campaign.grid == {"design": list(robustness.DESIGNS), "payload": list(robustness.PAYLOADS),
                             "mode": list(robustness.MODE_NAMES)}
    assert campaign.runs == list(robustness.RUNS) and campaign.step == 1e-3


@pytest.mark.parametrize("name", ["tolerances.toml", "robustness.toml", "demo.toml", "cueing_drives.toml"])
def test_the_shipped_campaigns_are_valid(name, plant_fmu, controller_fmu, motion_system_fmu):
    campaign = load(REPO_ROOT / "campaigns" / name)
    fmus = {"plant": plant_fmu, "controller": controller_fmu, "motion_system": motion_system_fmu,
            "cueing": load_fmu(REPO_ROOT / "dist" / "MotionCueing.fmu"), "motion": motion_system_fmu}
    samples = samplers.plan(campaign, {r: fmus[r] for r in samplers.ROLES[campaign.system]}, {})
    if name == "tolerances.toml":
        assert len(samples) == 1000
        designs = {(s["parameters"]["design"], s["parameters"]["mode"]) for s in samples}
        assert len(designs) == 6
        for s in samples:
            p = s["parameters"]
            assert 0.5 <= p["payload"] <= 2.0
            assert all(abs(p[f"{n}[{i}]"]) <= 0.005 for n in ("leg_length_offset", "platform_joint_offset_x",
                                                              "platform_joint_offset_y") for i in (1, 2, 3))
            assert abs(p["K_M_heave"] - 1.0) <= 0.02


DRIVES = """
[campaign]
name = "drives"
seed = 3
samples = 2

[system]
kind = "cueing_chain"
fmu_dir = "{dist}"

[run]
references = ["{data}/bump.csv", "{bad}"]

[parameters]
# the classical washout, whose heave gain k_z varies (the default algorithm is the planner)
algorithm = 1

[random]
k_z = {{ scale = 0.2 }}
"""


def test_a_cueing_chain_campaign_replays_recorded_drives_and_keeps_the_section_9_metrics(tmp_path):
    bad = tmp_path / "bad_drive.csv"
    bad.write_text("time,f_x\n0,1\n0.01,1\n")
    data = REPO_ROOT / "tests" / "data" / "vehicle_cues"
    path = tmp_path / "d.toml"
    path.write_text(DRIVES.format(dist=REPO_ROOT / "dist", data=data, bad=bad))
    rows = engine.run_sweep(load(path), None, tmp_path / "out", progress=False, log=None)
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert rows[0]["message"].startswith("bad_drive: ") and "header must be time,f_x" in rows[0]["message"]
    path.write_text(DRIVES.format(dist=REPO_ROOT / "dist", data=data, bad=data / "braking.csv"))
    rows = engine.run_sweep(load(path), None, tmp_path / "out2", progress=False, log=None)
    assert [r["status"] for r in rows] == ["ok", "ok"], rows
    for r in rows:
        assert r["check:§9 bump: no end-stop contact"] is True and r["verdict"] == "stable"
        assert r["bump.f_z.rms_perceived_error"] > 0 and r["braking.f_x.rms_perceived_error"] > 0
    # the heave washout's gain reaches the FMU: the bump's perceived heave cue changes with it
    assert rows[0]["k_z"] != rows[1]["k_z"]
    assert rows[0]["bump.f_z.rms_perceived_error"] != rows[1]["bump.f_z.rms_perceived_error"]
