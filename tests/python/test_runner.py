"""The runner's exit codes (``platform-cosim run``, issue 13 item 3): usage errors are
argparse errors (exit 2, naming the option), failures one line without a traceback (exit 1),
and checking nothing is said and has its own code (3), never "pass".

Each run here is a subprocess, as a user starts it; none simulates more than 0.2 s.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from platform_cosim.experiments import paper as runner



def run_runner(*args: str, cwd=None) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")  # the installed package (conftest checks it is this checkout's)
    return subprocess.run(
        [sys.executable, "-m", "platform_cosim", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300
    )


@pytest.fixture(scope="module")
def fmu_dir(plant_path, controller_path):
    return str(plant_path.parent)


@pytest.mark.parametrize(
    "args, option",
    [
        (["--motion-system-step", "0"], "--motion-system-step"),
        (["--motion-system-step", "-0.01"], "--motion-system-step"),
        (["--motion-system-step", "nan"], "--motion-system-step"),
        (["--motion-system-step", "inf"], "--motion-system-step"),
        (["--duration", "0"], "--duration"),
        (["--duration", "1e9"], "--duration"),  # 1e12 rows at 1 ms: more than the 2e6 a run may record
        (["--duration", "2000.5"], "--duration"),  # 2 000 500 rows at 1 ms
        (["--motion-system-step", "1e-6"], "--motion-system-step"),  # 4e7 rows over the 40 s sine
        (["--motion-system-step", "1e-4", "--duration", "1000"], "--motion-system-step"),  # 1e7 rows
        (["--modes", "cascade", "bogus"], "--modes"),
        (["--runs", "step"], "--runs"),
        (["--fmu-dir", "/nonexistent/dist"], "--fmu-dir"),
        (["--cli", "/nonexistent/platform"], "--cli"),
        (["--duration", "1", "--cli", "{cli}"], "--duration"),
    ],
)  # fmt: skip
def test_bad_options_exit_2_naming_the_option(fmu_dir, tmp_path, args, option):
    args = [a.replace("{cli}", sys.executable) for a in args]
    if "--fmu-dir" not in args:
        args += ["--fmu-dir", fmu_dir]
    proc = run_runner(*args, "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert option in proc.stderr and "usage:" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()  # nothing ran


def test_out_naming_an_existing_file_is_a_usage_error(fmu_dir, tmp_path):
    target = tmp_path / "metrics.txt"
    target.write_text("keep me\n")
    proc = run_runner("--fmu-dir", fmu_dir, "--out", str(target))
    assert proc.returncode == 2 and "--out" in proc.stderr and "not a directory" in proc.stderr, proc.stderr
    assert target.read_text() == "keep me\n"


def test_a_missing_fmu_in_the_directory_is_named(tmp_path):
    (tmp_path / "PneumaticPlatform.fmu").write_bytes(b"")
    proc = run_runner("--fmu-dir", str(tmp_path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert "--fmu-dir" in proc.stderr and "CascadeController.fmu" in proc.stderr and "MotionSystem.fmu" in proc.stderr


def test_a_broken_fmu_is_one_line_and_exit_1(plant_path, tmp_path):
    """A PlatformError reaches the user as one line on stderr, not a traceback."""
    for name in ("CascadeController.fmu", "MotionSystem.fmu"):
        (tmp_path / name).write_bytes((plant_path.parent / name).read_bytes())
    (tmp_path / "PneumaticPlatform.fmu").write_text("not a zip\n")
    proc = run_runner("--fmu-dir", str(tmp_path), "--out", str(tmp_path / "out"), "--duration", "0.01")
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "PneumaticPlatform.fmu" in lines[0], proc.stderr


@pytest.mark.parametrize(
    "args, reason",
    [
        (["--runs", "sine", "--modes", "cascade"], "the selected runs/modes (sine/cascade) have none"),
        (["--runs", "pulse", "--modes", "cascade"], "--duration 0.2 s changes the runs"),
    ],
)  # fmt: skip
def test_checking_nothing_is_said_and_exits_3(fmu_dir, tmp_path, args, reason):
    out = tmp_path / "out"
    proc = run_runner("--fmu-dir", fmu_dir, "--out", str(out), "--duration", "0.2", *args)
    assert proc.returncode == 3, (proc.returncode, proc.stdout, proc.stderr)
    assert "NOTHING CHECKED" in proc.stdout and reason in proc.stdout, proc.stdout
    assert "pass" not in proc.stdout.split("RESULT:")[-1], proc.stdout
    assert "none checked" in (out / "metrics.md").read_text()
    report = json.loads((out / "metrics.json").read_text())
    assert report["minimum_results"] == [] and reason in report["minimum_results_not_checked"]


def test_help_documents_every_exit_code():
    proc = run_runner("--help")
    assert proc.returncode == 0
    text = proc.stdout
    assert "Exit status:" in text
    for code in ("0", "1", "2", "3"):
        assert f"\n  {code}  " in text, code
    assert "docs/specification.md §6" in text and "SPEC §" not in text


def test_the_report_has_overshoot_and_settling_time_per_pulse_for_every_mode(fmu_run):
    """The table rows of the pulse run: per edge, overshoot and settling time, one column per
    mode (here from the full pulse runs of the session cache, no subprocess)."""
    from platform_cosim.experiments.metrics import compute_metrics
    from platform_cosim.reports.tables import markdown_table

    modes = ("joint", "cascade", "cascade_ff")
    metrics = {("pulse", m): compute_metrics(fmu_run("pulse", m), "pulse") for m in modes}
    md = markdown_table(metrics)
    for edge, what in ((2, "pulse 1 rise"), (6, "pulse 1 fall"), (10, "pulse 2 rise"), (18, "pulse 3 rise")):
        over = next(line for line in md.splitlines() if f"heave overshoot, {what} at {edge} s" in line)
        settle = next(line for line in md.splitlines() if f"settling time (±2 %), {what} at {edge} s" in line)
        over_cells = [c.strip() for c in over.strip("|").split("|")][2:]
        settle_cells = [c.strip() for c in settle.strip("|").split("|")][2:]
        assert len(over_cells) == len(settle_cells) == 3
        step = {m: next(s for s in metrics[("pulse", m)]["steps"]["heave"] if s["time"] == edge) for m in modes}
        for cell, mode in zip(over_cells, modes):
            assert float(cell) == pytest.approx(step[mode]["overshoot_pct"], rel=1e-3), (mode, cell)
        for cell, mode in zip(settle_cells, modes):
            st = step[mode]["settling_time"]
            assert cell == ("not settled" if st is None else f"{st:.4g}"), (mode, cell)
    # issue 18: cascade_ff follows its reference model onto the 30 mm pulse within 5 %, and
    # below the paper's cascade (4.1 %) and joint control (35 %)
    first = {m: next(s for s in metrics[("pulse", m)]["steps"]["heave"] if s["time"] == 2.0) for m in modes}
    assert first["cascade_ff"]["overshoot_pct"] < first["cascade"]["overshoot_pct"] < 5.0, first
    assert first["joint"]["overshoot_pct"] > 20.0, first


def test_main_returns_the_exit_code_for_usage_errors(tmp_path, capsys):
    """In process, too: ``main()`` returns 2 (no SystemExit escapes to the caller)."""
    assert runner.main(["--fmu-dir", str(tmp_path), "--motion-system-step", "0"]) == 2
    assert "--motion-system-step" in capsys.readouterr().err
