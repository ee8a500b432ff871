"""``view(run, path)``: the self-contained 3-D page of one run, yours or the experiments'.

    from platform_cosim.viewer import view
    view("out/pulse_cascade.csv", "pulse_cascade.html", fmu_dir="dist")
    view(traj, "my_run.html", plant_fmu="dist/PneumaticPlatform.fmu")   # a simulate() result
    view(traj, "mine.html", fmu_dir="dist", parameters={"leg_length_offset[1]": 0.0})

The geometry is read from the plant FMU's declared parameters (so a run of the as-built plant
shows its own leg-length and joint deviations); ``MotionCueing.fmu`` beside it adds the guard
margin (legs drawn red within it) and the driver's head height. The FMUs are found as
:func:`platform_cosim.find_fmu` finds them."""

from __future__ import annotations

from pathlib import Path

from ..fmu_files import find_fmu_dir
from . import template
from .run_data import DEFAULT_RATE, run_payload

PLANT_FILE = "PneumaticPlatform.fmu"
CUEING_FILE = "MotionCueing.fmu"


def view(run, path, *, title: str | None = None, plant_fmu=None, fmu_dir=None, parameters=None,
         rate: float = DEFAULT_RATE) -> Path:
    """Writes the 3-D view of ``run`` (a :class:`~platform_cosim.masters.closed_loop.Trajectory`
    or a run's CSV path) to ``path`` and returns the path. Opens from disk, needs no network.

    ``parameters``: the plant parameters the run set (``simulate(..., plant_parameters=...)``),
    when they change the geometry, e.g. ``{"leg_length_offset[1]": 0.0}``."""
    if plant_fmu is None:
        directory = find_fmu_dir([PLANT_FILE], fmu_dir)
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
