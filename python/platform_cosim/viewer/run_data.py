"""One run as the 3-D view takes it: ``{title, source, csv, geometry, versions}``.

The CSV is the run's own (the master's columns, docs/specification.md §6), thinned to at most
``rate`` rows per second and with values rounded to 1e-6 (µm, µrad, µV), so a page holds many
runs; the view parses it in the page (viewer.js), the same parser for ``platform view``."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import PlatformError
from ..masters.closed_loop import Trajectory
from ..version import generation_tool
from . import model_description

#: Rows per second kept in a page: 100 Hz shows the paper's fastest motion (a 30 mm heave
#: step at the 0.6 m/s piston limit takes 50 ms) and keeps a 40 s run near 0.5 MB.
DEFAULT_RATE = 100.0
#: The columns the view draws; any others of a CSV are dropped from the page.
VIEW_COLUMNS = (
    "time", "roll_ref", "pitch_ref", "heave_ref", "roll_true", "pitch_true", "heave_true",
    "q[1]", "q[2]", "q[3]", "q_ref[1]", "q_ref[2]", "q_ref[3]", "u[1]", "u[2]", "u[3]",
)  # fmt: skip
REQUIRED_COLUMNS = VIEW_COLUMNS[:10]


def thinned_rows(time: np.ndarray, rate: float) -> np.ndarray:
    """Indices of the rows kept at ``rate`` rows per second: the first, each row at least
    1/rate after the last kept one (to 1 ns), and the last."""
    if not (rate > 0 and math.isfinite(rate)):
        raise PlatformError(f"rate = {rate}: must be finite and > 0 rows per second")
    keep, last = [], -math.inf
    period = 1.0 / rate - 1e-9
    for i, t in enumerate(time.tolist()):
        if t - last >= period:
            keep.append(i)
            last = t
    if keep and keep[-1] != len(time) - 1:
        keep.append(len(time) - 1)
    return np.asarray(keep, dtype=int)


def _number(v: float) -> str:
    text = f"{v:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def csv_text(traj: Trajectory, rate: float = DEFAULT_RATE) -> str:
    """The run's view columns as CSV text, thinned to ``rate`` and rounded to 1e-6."""
    missing = [c for c in REQUIRED_COLUMNS if c not in traj.columns]
    if missing:
        raise PlatformError(f"{traj.meta.get('source', 'the run')}: has no column {', '.join(missing)}")
    columns = [c for c in VIEW_COLUMNS if c in traj.columns]
    data = np.column_stack([traj[c] for c in columns])
    if len(data) < 2:
        raise PlatformError(f"{traj.meta.get('source', 'the run')}: needs at least two rows")
    if not np.all(np.isfinite(data)):
        row = int(np.argwhere(~np.isfinite(data))[0][0])
        raise PlatformError(f"{traj.meta.get('source', 'the run')}: row {row + 1} holds a value that is not finite")
    if not np.all(np.diff(data[:, 0]) > 0):
        raise PlatformError(f"{traj.meta.get('source', 'the run')}: time does not increase")
    rows = data[thinned_rows(data[:, 0], rate)]
    lines = [",".join(columns)]
    lines += [",".join(map(_number, row)) for row in rows.tolist()]
    return "\n".join(lines) + "\n"


def as_trajectory(run) -> Trajectory:
    """A :class:`Trajectory`, or the CSV file (path) of one, as a Trajectory."""
    if isinstance(run, Trajectory):
        return run
    if isinstance(run, (str, Path)):
        path = Path(run)
        if not path.is_file():
            raise PlatformError(f"{path}: no such run CSV")
        with path.open(newline="") as f:
            header = [c.strip() for c in f.readline().rstrip("\r\n").split(",")]
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise PlatformError(f"{path}: the header has no column {', '.join(missing)} (a run's CSV has "
                                f"the master's columns: {', '.join(REQUIRED_COLUMNS)}, ...)")
        return Trajectory.read_csv(path, expected_header=None)
    raise PlatformError(f"expected a Trajectory or the path of a run's CSV, got {type(run).__name__}")


def versions(fmus) -> dict[str, str]:
    """``{model: generationTool}`` of each FMU file that exists, e.g.
    ``{"PneumaticPlatform.fmu": "pneumatic-platform 0.1.0"}``."""
    out = {}
    for fmu in fmus:
        if fmu is not None and Path(fmu).is_file():
            out[Path(fmu).name] = generation_tool(fmu) or "no generationTool"
    return out


def run_payload(run, *, title: str, plant_fmu, cueing_fmu=None, rate: float = DEFAULT_RATE,
                source: str | None = None, parameters=None) -> dict:
    """The view's input for ``run`` (a Trajectory or a CSV path), its geometry declared by
    ``plant_fmu`` with the ``parameters`` the run set (by default a Trajectory's
    ``meta["plant_parameters"]``, if it has them), and ``cueing_fmu``'s guard margin and head
    height."""
    traj = as_trajectory(run)
    if parameters is None:
        parameters = traj.meta.get("plant_parameters")
    return {
        "title": title,
        "source": source if source is not None else str(traj.meta.get("source", "")),
        "csv": csv_text(traj, rate),
        "geometry": model_description.geometry(plant_fmu, cueing_fmu, parameters),
        "versions": versions([plant_fmu, cueing_fmu]),
    }
