"""Runs the in-process Rust closed loop (``platform simulate``) for comparison with the FMUs."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from ..errors import PlatformError
from .closed_loop import Trajectory


class CliError(PlatformError):
    """``platform`` exited with an error, or printed no JSON object that parses."""


class CliNotFoundError(CliError, FileNotFoundError):
    """The ``platform`` executable is not where it was said to be (build it with
    ``cargo build --release -p pneumatic-platform --bin platform``)."""


def run_cli(cli: str | Path, run: str, mode: str, csv_path: str | Path, timeout: float = 600.0) -> tuple[Trajectory, dict]:
    """``platform simulate --run RUN --mode MODE --csv FILE --json``: its trajectory and metrics.

    The metrics are the CLI's JSON object without its ``"units"`` (the same for every run:
    rad for roll and pitch, m for heave and the joints, s for times), so the dict has the
    layout of :func:`platform_cosim.experiments.metrics.compute_metrics`' result."""
    cli = Path(cli)
    if not cli.is_file():
        raise CliNotFoundError(
            f"Rust CLI not found: {cli} (build it: cargo build --release -p pneumatic-platform --bin platform)"
        )
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    cmd = [str(cli), "simulate", "--run", run, "--mode", mode, "--csv", str(csv_path), "--json"]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise CliError(f"{' '.join(cmd)} could not run: {e}") from None
    if proc.returncode != 0:
        raise CliError(f"{' '.join(cmd)} exited with {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}")
    metrics = parse_json_output(proc.stdout)
    metrics.pop("units", None)
    return Trajectory.read_csv(csv_path), metrics


def parse_json_output(stdout: str) -> dict:
    """The JSON object the CLI printed (tolerating other lines around it)."""
    text = stdout.strip()
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        pass
    start = text.find("{")
    if start < 0:
        raise CliError(f"no JSON object in the CLI output:\n{stdout}")
    try:
        obj, _ = json.JSONDecoder().raw_decode(text[start:])
    except json.JSONDecodeError as e:
        raise CliError(f"cannot parse the CLI's JSON ({e}):\n{stdout}") from None
    return obj
