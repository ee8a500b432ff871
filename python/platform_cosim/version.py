"""The package's version and that of the FMUs it runs (issue 21 item 5).

``__version__`` is the workspace version of Cargo.toml (tests/python/test_package.py asserts
they are equal), so the package and the FMUs built from the same checkout say the same; the
FMUs' own version is their modelDescription.xml ``generationTool`` (``"pneumatic-platform
0.1.0"``, ``"PythonFMU 0.7.0"`` for the vehicle), read by :func:`fmu_versions`.
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from .errors import FmuNotFoundError, PlatformError

__version__ = "0.1.0"

#: The FMUs the package ships runners for, in the order they are reported.
KNOWN_FMUS = ("PneumaticPlatform", "CascadeController", "MotionSystem", "MotionCueing", "VehicleDynamics")


def generation_tool(path: str | os.PathLike) -> str:
    """The ``generationTool`` attribute of an FMU's modelDescription.xml (``""`` if it has none)."""
    try:
        with zipfile.ZipFile(path) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
    except (OSError, KeyError, zipfile.BadZipFile, ET.ParseError) as e:
        raise PlatformError(f"{path}: cannot read its modelDescription.xml: {e}") from e
    return root.get("generationTool", "")


def fmu_versions(fmu_dir: str | os.PathLike | None = None) -> dict[str, tuple[Path, str]]:
    """``{name: (path, generationTool)}`` of the known FMUs that :func:`~platform_cosim.find_fmu`
    finds (searched as it searches; the ones not found are left out)."""
    from .fmu_files import find_fmu

    found = {}
    for name in KNOWN_FMUS:
        try:
            path = find_fmu(name, fmu_dir)
        except FmuNotFoundError:
            continue
        found[name] = (path, generation_tool(path))
    return found
