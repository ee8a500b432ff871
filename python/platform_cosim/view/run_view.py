"""``view(run, path)``: the self-contained 3-D page of one run, yours or the experiments'.

    from platform_cosim.view import view
    view("out/pulse_cascade.csv", "pulse_cascade.html", fmu_dir="dist")
    view(traj, "my_run.html", plant_fmu="dist/PneumaticPlatform.fmu")   # a simulate() result
    view(traj, "mine.html", fmu_dir="dist", parameters={"leg_length_offset[1]": 0.0})

The geometry is read from the plant FMU's declared parameters (so a run of the as-built plant
shows its own leg-length and joint deviations); ``MotionCueing.fmu`` beside it adds the guard
margin (legs drawn red within it) and the driver's head height."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import PlatformError
from . import template
from .run_data import DEFAULT_RATE, run_payload

PLANT_FILE = "PneumaticPlatform.fmu"
CUEING_FILE = "MotionCueing.fmu"
#: Where the FMUs are when neither ``plant_fmu`` nor ``fmu_dir`` says.
FMU_DIR_VARIABLE = "PLATFORM_FMU_DIR"


def find_fmu_dir(fmu_dir=None) -> Path:
    """``fmu_dir``, else ``$PLATFORM_FMU_DIR``, else ``./dist``: the first that holds the plant FMU."""
    candidates = [fmu_dir] if fmu_dir is not None else [os.environ.get(FMU_DIR_VARIABLE), "dist"]
    for c in candidates:
        if c and (Path(c) / PLANT_FILE).is_file():
            return Path(c)
    raise PlatformError(
        f"no {PLANT_FILE} found (looked in {', '.join(str(c) for c in candidates if c)}): pass "
        f"plant_fmu= or fmu_dir=, or set {FMU_DIR_VARIABLE}"
    )


def view(run, path, *, title: str | None = None, plant_fmu=None, fmu_dir=None, parameters=None,
         rate: float = DEFAULT_RATE) -> Path:
    """Writes the 3-D view of ``run`` (a :class:`~platform_cosim.master.Trajectory` or a run's
    CSV path) to ``path`` and returns the path. Opens from disk, needs no network.

    ``parameters``: the plant parameters the run set (``simulate(..., plant_parameters=...)``),
    when they change the geometry, e.g. ``{"leg_length_offset[1]": 0.0}``."""
    if plant_fmu is None:
        directory = find_fmu_dir(fmu_dir)
        plant_fmu, cueing_fmu = directory / PLANT_FILE, directory / CUEING_FILE
    else:
        cueing_fmu = Path(plant_fmu).parent / CUEING_FILE
    if title is None:
        title = Path(run).stem if isinstance(run, (str, Path)) else "run"
    payload = run_payload(run, title=title, plant_fmu=plant_fmu, cueing_fmu=cueing_fmu, rate=rate,
                          parameters=parameters)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(template.single_view(payload), encoding="utf-8")
    return path
