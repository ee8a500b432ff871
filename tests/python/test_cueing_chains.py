"""The cueing chain at 1 ms (issue 22, item 3; :mod:`platform_cosim.cueing.chains`):
CueingChain.fmu (MotionCueing and MotionSystem composed, the references fed every 1 ms) with
the master at 10 ms runs the in-process 1 ms chain; against the two FMUs chained by a master at
10 ms it is as good or better on braking, lane change and step steer and slightly worse on the
bump with a Gauss-Seidel master, better with a Jacobi master (the SSP masters), for the
classical washout and predictive cueing.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO_ROOT
from platform_cosim.cueing import chains

DIST = REPO_ROOT / "dist"
CLI = REPO_ROOT / "target" / "release" / "platform"
#: The 1 ms chain scored at 1 ms in Python against the crate's in-process figure: the same runs,
#: two implementations of the metric (the crate's no motion is the platform held at home by its
#: controller, Python's gravity alone).
IN_PROCESS_TOLERANCE = 0.01
#: Where Python's metric (platform_cosim.cueing.metrics) and the crate's disagree on the same
#: run by more: predictive cueing on the bump, 0.329 against 0.408 at 1 ms (measured
#: 2026-12-23; the classical bump agrees to 1e-4). Not the chain: the composed FMU is the
#: in-process chain bit for bit at every 10 ms point; an open question of the metric layer.
METRIC_DISAGREES = {("bump", "2")}


@pytest.fixture(scope="session")
def fmus():
    for name in (chains.CUEING_FILE, chains.MOTION_FILE, chains.CHAIN_FILE):
        if not (DIST / name).is_file():
            pytest.fail(f"missing {DIST / name}: build it with `cargo run --release -p fmu-build`", pytrace=False)
    return DIST


@pytest.fixture(scope="session")
def comparison(fmus):
    return chains.compare(DIST, cli=CLI if CLI.is_file() else None)


@pytest.mark.parametrize("algorithm", chains.ALGORITHMS)
def test_the_composed_fmu_at_10_ms_is_the_1_ms_chain_at_every_communication_point(fmus, algorithm):
    # The two FMUs chained by the master at 1 ms are the in-process chain (references every
    # 1 ms); the composed FMU stepped at 10 ms must give its motion at every 10 ms point.
    _, cues = chains.read_cues(chains.VEHICLE_CUES / "bump.csv")
    cues = cues[:301]
    composed = chains.run("composed", cues, DIST, algorithm, h=0.01)
    fine = chains.run("chained", np.repeat(cues, 10, axis=0)[: 10 * (len(cues) - 1) + 1], DIST, algorithm, h=0.001)
    for name in (*chains.POSE, "q[1]", "q[2]", "q[3]"):
        at_points = fine[name][9::10]
        assert len(at_points) == len(composed[name])
        diff = np.abs(at_points - composed[name]).max()
        assert diff <= 1e-12, f"algorithm {algorithm}: {name} differs by {diff}"
    # and the master-chained variant at 10 ms does not: its references are held 10 ms
    chained = chains.run("chained", cues, DIST, algorithm, h=0.01)
    assert np.abs(chained["heave_true"] - composed["heave_true"]).max() > 1e-5


@pytest.mark.parametrize("name", chains.MANOEUVRES)
def test_the_composed_fmus_figures_are_the_in_process_chains(fmus, comparison, name):
    # The 1 ms chain through the FMUs (MotionCueing and MotionSystem chained by the master at
    # 1 ms, the in-process chain's steps): the composed FMU at 10 ms has the same numbers from
    # its samples, and the chain's 1 ms score is the crate's in-process figure within
    # IN_PROCESS_TOLERANCE (the two metric implementations: the crate's no motion is the
    # platform held at home by its controller, Python's gravity alone).
    from platform_cosim.cueing.manoeuvres import cueing_parameter

    head_height = cueing_parameter(DIST / chains.CUEING_FILE, "head_height")
    _, cues = chains.read_cues(chains.VEHICLE_CUES / f"{name}.csv")
    fine_cues = np.repeat(cues, 10, axis=0)[: 10 * (len(cues) - 1) + 1]
    for algorithm, entry in comparison[name].items():
        fine = chains.run("chained", fine_cues, DIST, int(algorithm), h=0.001)
        decimated = {k: v[9::10] for k, v in fine.items()}
        at_10 = chains.score(cues, decimated, 0.01, head_height)["ratio"]
        assert abs(at_10 - entry["composed"]["ratio"]) <= 1e-9, (algorithm, at_10, entry["composed"]["ratio"])
        at_1 = chains.score(fine_cues, fine, 0.001, head_height)["ratio"]
        in_process = entry["composed"].get("ratio_1ms")
        print(f"{name} algorithm {algorithm}: composed {entry['composed']['ratio']:.4f} from 10 ms samples, "
              f"1 ms chain {at_1:.4f} at 1 ms, in process {in_process}")
        if in_process is None:
            pytest.skip(f"{CLI} is not built (cargo build --release)")
        if (name, algorithm) in METRIC_DISAGREES:
            # The same run (bit for bit at 10 ms, the first test), two metrics that disagree.
            assert abs(at_1 - in_process) > IN_PROCESS_TOLERANCE, "the metrics agree now: drop the exception"
            continue
        assert abs(at_1 - in_process) <= IN_PROCESS_TOLERANCE, (algorithm, at_1, in_process)


#: The bump through the composed FMU against the two FMUs chained by a Gauss-Seidel master, at
#: most this much worse (measured 1.010 classical, 1.017 predictive, scored at 1 ms): cascade_ff
#: moves towards each 10 ms reference across the step, which low-passes the bump's heave; at
#: 1 ms its faster motion counts as a little more error. On the other manoeuvres it is better.
BUMP_MARGIN = 1.02


def test_the_composed_fmu_against_the_fmus_chained_by_a_gauss_seidel_master(comparison):
    if not CLI.is_file():
        pytest.skip(f"{CLI} is not built (cargo build --release)")
    for name, by_algorithm in comparison.items():
        for algorithm, entry in by_algorithm.items():
            chained, composed = entry["chained"]["ratio_1ms"], entry["composed"]["ratio_1ms"]
            print(f"{name} algorithm {algorithm}: chained {chained:.4f}, composed {composed:.4f} (1 ms)")
            assert np.isfinite(composed) and np.isfinite(chained)
            margin = BUMP_MARGIN if name == "bump" else 1 + 1e-9
            assert composed <= chained * margin, (name, algorithm, chained, composed)


def test_the_composed_fmu_cues_better_than_the_fmus_chained_by_a_jacobi_master(comparison):
    # What the SSP masters (fmpy.ssp, libcosim, ECOS) do with two FMUs: the references one step
    # late. The shipped CueingChain.ssp holds the variant with the lower summed ratio.
    better = 0
    for name, by_algorithm in comparison.items():
        for algorithm, entry in by_algorithm.items():
            jacobi, composed = entry["jacobi"]["ratio"], entry["composed"]["ratio"]
            print(f"{name} algorithm {algorithm}: jacobi {jacobi:.4f}, composed {composed:.4f}")
            better += composed < jacobi
    assert better >= 6, better
    assert chains.best_variant(comparison, ("jacobi", "composed")) == "composed"
    assert chains.total(comparison, "composed") < chains.total(comparison, "jacobi")


def test_the_command_writes_its_report(fmus, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "platform_cosim.cli", "cueing", "--chains", "--dist", str(DIST),
                           "--out", str(tmp_path), "--manoeuvres", "bump", "--algorithms", "1", "--cli", ""],
                          capture_output=True, text=True, cwd=REPO_ROOT, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((tmp_path / "cueing_chains.json").read_text())
    entry = report["manoeuvres"]["bump"]["1"]
    assert set(entry) >= {"chained", "composed"}
    assert 0.0 < entry["composed"]["ratio"] < 2.0
    assert "| bump | 1 |" in (tmp_path / "cueing_chains.md").read_text()
