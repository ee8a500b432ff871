"""What the 3-D view needs from an FMU's modelDescription.xml, read without loading the FMU's
binary: the declared geometry (parameter start values) and the guard margin and head height of
``MotionCueing``. (Which build an FMU is: :func:`platform_cosim.version.generation_tool`.)"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from ..errors import PlatformError

#: The plant's geometry parameters (docs/specification.md §3, §4), by their FMI names.
GEOMETRY_SCALARS = ("base_radius", "platform_radius", "l_min", "stroke", "home_stroke")
#: MotionCueing's parameters the view draws: the guard margin and the driver's head point.
CUEING_SCALARS = ("stroke_margin", "head_height")


def read_model_description(fmu: str | Path) -> ET.Element:
    """The root element of ``fmu``'s modelDescription.xml; a clear error if it has none."""
    path = Path(fmu)
    try:
        with zipfile.ZipFile(path) as archive:
            text = archive.read("modelDescription.xml")
    except (OSError, KeyError, zipfile.BadZipFile) as error:
        raise PlatformError(f"{path}: cannot read modelDescription.xml ({error})") from None
    return ET.fromstring(text)


def start_values(root: ET.Element) -> dict[str, float]:
    """Every Real variable's ``start`` value, by name."""
    values = {}
    for variable in root.iter("ScalarVariable"):
        real = variable.find("Real")
        if real is not None and real.get("start") is not None:
            values[variable.get("name")] = float(real.get("start"))
    return values


def geometry(plant_fmu: str | Path, cueing_fmu: str | Path | None = None, parameters=None) -> dict:
    """The geometry the view draws, as the FMUs declare it: the plant's (``PneumaticPlatform``
    or ``MotionSystem``, as built, with its joint and leg-length deviations), with
    ``parameters`` (FMI name → value, those a run set) over the declared values, and, when
    ``cueing_fmu`` is given, ``MotionCueing``'s guard margin and head height."""
    root = read_model_description(plant_fmu)
    start = start_values(root)
    declared = {v.get("name") for v in root.iter("ScalarVariable")}
    for name, v in (parameters or {}).items():
        if name not in declared:
            raise PlatformError(f"{plant_fmu}: declares no parameter {name}")
        if name in start:
            start[name] = float(v)

    def value(name: str) -> float:
        if name not in start or not math.isfinite(start[name]):
            raise PlatformError(f"{plant_fmu}: declares no finite start value of {name}")
        return start[name]

    g = {name: value(name) for name in GEOMETRY_SCALARS}
    g["azimuth"] = [value(f"azimuth[{i}]") for i in (1, 2, 3)]
    g["leg_length_offset"] = [value(f"leg_length_offset[{i}]") for i in (1, 2, 3)]
    g["platform_joint_offset"] = [
        [value(f"platform_joint_offset_x[{i}]"), value(f"platform_joint_offset_y[{i}]")] for i in (1, 2, 3)
    ]
    if cueing_fmu is not None and Path(cueing_fmu).is_file():
        cueing = start_values(read_model_description(cueing_fmu))
        for name in CUEING_SCALARS:
            if name in cueing:
                g[name] = cueing[name]
    return g
