"""The paper's acceptance runs through the two FMUs (SPEC §6), against the minimum results and
against the Rust in-process closed loop (``platform simulate``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from platform_cosim.masters.closed_loop import COLUMNS
from platform_cosim.experiments.metrics import minimum_results
from platform_cosim.experiments.references import RUNS
from platform_cosim.reports.tables import text_table

PAIRS = [(run, mode) for run in ("pulse", "sine") for mode in ("joint", "cascade", "cascade_ff")]
ASSERTED = [("pulse", "joint"), ("pulse", "cascade"), ("sine", "cascade_ff")]
CLI_TOLERANCE = 1e-9
STROKE = 0.5
U_MAX = 5.0


@pytest.mark.parametrize("run, mode", PAIRS)
def test_run_is_well_formed_and_physical(fmu_run, fmu_metrics, run, mode):
    """Every pair (asserted or only reported): the grid, the references, and the limits."""
    traj = fmu_run(run, mode)
    n = RUNS[run].steps()
    assert len(traj) == n
    assert np.array_equal(traj.time, np.array([k * 1e-3 for k in range(n)]))
    refs = np.array([RUNS[run].reference(k * 1e-3) for k in range(n)])
    assert np.array_equal(traj.data[:, 1:4], refs)
    assert np.isfinite(traj.data).all(), "NaN or inf in the trajectory"
    for i in (1, 2, 3):
        assert traj[f"q[{i}]"].min() >= 0.0 and traj[f"q[{i}]"].max() <= STROKE
        assert traj[f"q_ref[{i}]"].min() >= 0.0 and traj[f"q_ref[{i}]"].max() <= STROKE
        assert np.abs(traj[f"u[{i}]"]).max() <= U_MAX
    # default sensors: K_M = 1, no noise, so measured pose == true pose
    for axis in ("roll", "pitch", "heave"):
        assert np.array_equal(traj[axis], traj[f"{axis}_true"]), axis
    print(f"\n{run}/{mode}: {traj.meta['wall_time']:.2f} s wall, warnings "
          f"plant={traj.meta['plant_warnings']} controller={traj.meta['controller_warnings']}")  # fmt: skip
    print(text_table({(run, mode): fmu_metrics(run, mode)}, [mode]))


@pytest.mark.parametrize("run, mode", ASSERTED)
def test_minimum_results(fmu_metrics, run, mode):
    criteria = minimum_results({(run, mode): fmu_metrics(run, mode)})
    assert criteria, "no criterion evaluated"
    for c in criteria:
        print(c.describe())
    failed = [c.describe() for c in criteria if not c.passed]
    assert not failed, "\n".join(failed)


def test_cascade_removes_the_error_joint_control_leaves(fmu_metrics):
    """The paper's point (Figs. 10–11): joint control leaves the kinematic mismatch in heave;
    the task-space loop removes most of it."""
    joint = fmu_metrics("pulse", "joint")["plateau_error"]
    cascade = fmu_metrics("pulse", "cascade")["plateau_error"]
    for axis in ("roll", "pitch", "heave"):
        assert cascade[axis] < 0.1 * joint[axis], (axis, cascade[axis], joint[axis])


@pytest.mark.parametrize("run, mode", PAIRS)
def test_matches_rust_in_process_run(fmu_run, cli_run, run, mode):
    fmu = fmu_run(run, mode)
    cli, _ = cli_run(run, mode)
    assert cli.columns == COLUMNS
    assert len(cli) == len(fmu), f"CLI wrote {len(cli)} rows, the co-simulation has {len(fmu)}"
    diffs = fmu.max_abs_diff(cli)
    print(f"\n{run}/{mode}: max |FMU − CLI| = {max(diffs.values()):.3g}")
    bad = {c: d for c, d in diffs.items() if not d <= CLI_TOLERANCE}
    if bad:
        col = max(bad, key=bad.get)
        i = COLUMNS.index(col)
        k = int(np.argmax(np.abs(fmu.data[:, i] - cli.data[:, i])))
        first = int(np.argmax(np.abs(fmu.data[:, i] - cli.data[:, i]) > CLI_TOLERANCE))
        pytest.fail(
            f"FMU co-simulation and Rust in-process run differ by more than {CLI_TOLERANCE:g}: {bad}; "
            f"worst column {col} at t = {fmu.time[k]} (FMU {fmu.data[k, i]!r}, CLI {cli.data[k, i]!r}); "
            f"first exceedance in {col} at t = {fmu.time[first]}"
        )


def _walk(expected, actual, path=""):
    if isinstance(expected, dict):
        for key, value in expected.items():
            assert key in actual, f"CLI JSON lacks {path}{key}"
            yield from _walk(value, actual[key], f"{path}{key}.")
    elif isinstance(expected, (list, tuple)):
        assert len(actual) == len(expected), f"{path}: length {len(actual)} vs {len(expected)}"
        for i, (e, a) in enumerate(zip(expected, actual)):
            yield from _walk(e, a, f"{path}{i}.")
    else:
        yield path.rstrip("."), expected, actual


@pytest.mark.parametrize("run, mode", PAIRS)
def test_cli_json_metrics_match_ours(fmu_metrics, cli_run, run, mode):
    """The Rust metrics (CLI --json) against ours, computed independently from the FMU run."""
    _, js = cli_run(run, mode)
    assert js.get("run") == run and js.get("mode") == mode, js
    ours = fmu_metrics(run, mode)
    # RMS and max always (issue 13, item 2): the pulse run's over every row
    keys = ("plateau_error", "joint_plateau_error", "rms_error", "max_error") if run == "pulse" else ("rms_error", "max_error")
    mismatches = []
    for key in keys:
        assert js.get(key) is not None, f"CLI JSON has no {key} for {run}"
        for path, e, a in _walk(ours[key], js[key], f"{key}."):
            if not (isinstance(a, (int, float)) and math.isfinite(a) and abs(a - e) <= CLI_TOLERANCE):
                mismatches.append(f"{path}: ours {e!r}, CLI {a!r}")
    assert not mismatches, "\n".join(mismatches)


def test_runner_writes_its_outputs_and_passes(plant_path, controller_path, cli_path, tmp_path, capsys):
    """``platform-cosim run`` end to end on the pulse run (the sine run is the same code)."""
    import json

    from platform_cosim.experiments.paper import main

    assert plant_path.parent == controller_path.parent
    out = tmp_path / "out"
    rc = main(["--fmu-dir", str(plant_path.parent), "--out", str(out), "--cli", str(cli_path),
               "--runs", "pulse", "--modes", "joint", "cascade"])  # fmt: skip
    printed = capsys.readouterr().out
    assert rc == 0, printed
    for name in ("pulse_joint.csv", "pulse_cascade.csv", "metrics.json", "metrics.md",
                 "fig10_joint_displacements.png", "fig11_heave_error.png"):  # fmt: skip
        assert (out / name).is_file(), name
        assert str(out / name) in printed, f"{name} not reported as written"
    report = json.loads((out / "metrics.json").read_text())
    assert {c["quantity"] for c in report["minimum_results"] if c["passed"]} >= {"heave plateau error"}
    assert all(c["passed"] for c in report["minimum_results"])
    assert all(r["matches"] for r in report["rust_cli_comparison"].values())
    assert "PASS  pulse/cascade: heave plateau error" in printed
