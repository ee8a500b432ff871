"""Fixtures of the fmpy suite.

Artifacts are looked up relative to the repository root: ``$PLATFORM_REPO_ROOT`` if set,
else the checkout this file is in. A missing FMU or CLI is a test FAILURE with a message
saying what to build, never a skip; and any skip is turned into a failure (hook below), so a
green run always means every check ran.

    .venv/bin/python -m pytest tests/python
    PLATFORM_REPO_ROOT=/work/main .venv/bin/python -m pytest tests/python --durations=0
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

import platform_cosim
from platform_cosim.experiments.metrics import compute_metrics
from platform_cosim.masters.closed_loop import simulate
from platform_cosim.masters.fmu import load_fmu
from platform_cosim.masters.rust_cli import run_cli

CHECKOUT_ROOT = Path(__file__).resolve().parents[2]
#: The package under test: the one installed (scripts/setup-python installs this checkout's
#: python/ editable), or python/ first on PYTHONPATH; either way it must be this checkout's.
PACKAGE_DIR = Path(platform_cosim.__file__).resolve().parent
if PACKAGE_DIR != CHECKOUT_ROOT / "python" / "platform_cosim":
    pytest.exit(
        f"the platform_cosim imported is {PACKAGE_DIR}, not this checkout's {CHECKOUT_ROOT / 'python'}: "
        "run scripts/setup-python (it installs python/ editable into .venv) and pytest with .venv/bin/python",
        returncode=4,
    )

REPO_ROOT = Path(os.environ.get("PLATFORM_REPO_ROOT", CHECKOUT_ROOT)).resolve()
PLANT_FMU = REPO_ROOT / "dist" / "PneumaticPlatform.fmu"
CONTROLLER_FMU = REPO_ROOT / "dist" / "CascadeController.fmu"
MOTION_SYSTEM_FMU = REPO_ROOT / "dist" / "MotionSystem.fmu"
PLATFORM_CLI = REPO_ROOT / "target" / "release" / "platform"

HOW_TO_BUILD = {
    PLANT_FMU: "the plant FMU (built by the fmu-build packaging tool into dist/)",
    CONTROLLER_FMU: "the controller FMU (built by the fmu-build packaging tool into dist/)",
    MOTION_SYSTEM_FMU: "MotionSystem.fmu (built by the fmu-build packaging tool into dist/)",
    PLATFORM_CLI: "the Rust CLI (cargo build --release --bin platform)",
}


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(
            f"missing artifact {path}: {HOW_TO_BUILD.get(path, '')}. "
            f"Repository root is {REPO_ROOT} (set PLATFORM_REPO_ROOT to use another).",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def plant_path() -> Path:
    return _require(PLANT_FMU)


@pytest.fixture(scope="session")
def controller_path() -> Path:
    return _require(CONTROLLER_FMU)


@pytest.fixture(scope="session")
def cli_path() -> Path:
    return _require(PLATFORM_CLI)


@pytest.fixture(scope="session")
def plant_fmu(plant_path):
    return load_fmu(plant_path)


@pytest.fixture(scope="session")
def controller_fmu(controller_path):
    return load_fmu(controller_path)


@pytest.fixture(scope="session")
def motion_system_fmu():
    return load_fmu(_require(MOTION_SYSTEM_FMU))


class RunCache:
    """Runs each (run, mode) closed loop once per session, on first use."""

    def __init__(self, compute):
        self._compute = compute
        self._cache = {}

    def __call__(self, run: str, mode: str):
        key = (run, mode)
        if key not in self._cache:
            self._cache[key] = self._compute(run, mode)
        return self._cache[key]


@pytest.fixture(scope="session")
def fmu_run(plant_fmu, controller_fmu):
    """``fmu_run(run, mode)``: the full-length co-simulation through the FMUs (cached)."""
    return RunCache(lambda run, mode: simulate(plant_fmu, controller_fmu, run, mode))


@pytest.fixture(scope="session")
def fmu_metrics(fmu_run):
    return RunCache(lambda run, mode: compute_metrics(fmu_run(run, mode), run))


@pytest.fixture(scope="session")
def cli_run(cli_path, tmp_path_factory):
    """``cli_run(run, mode)``: (trajectory, JSON metrics) of the Rust in-process run (cached)."""
    out = tmp_path_factory.mktemp("cli")
    return RunCache(lambda run, mode: run_cli(cli_path, run, mode, out / f"{run}_{mode}.csv"))


# ---- never skip silently -------------------------------------------------------------------


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"skipped tests count as failures in this suite: {reason}"


def pytest_sessionfinish(session, exitstatus):
    if session.testscollected == 0:
        print("\nerror: no tests were collected; this suite must never pass empty", file=sys.stderr)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
