"""Builds ``dist/VehicleDynamics.fmu`` with pythonfmu 0.7.0.

    .venv/bin/python -m vehicle_fmu.build --dist dist

1. Runs the vehicle model once: the settled state at 80 km/h (cached in the FMU so that
   instantiation does not repeat the 4 s settling run) and the ISO 7401 step-steer amplitude
   for 4 m/s² of steady lateral acceleration (secant search, about 3 s).
2. Stages ``VehicleDynamics.py``, the ``vehicle_fmu`` package and ``calibration.json`` and
   lets pythonfmu build the FMU from them.
3. Adds units (``UnitDefinitions`` and ``unit``/``displayUnit`` attributes; pythonfmu 0.7.0
   writes none) to the model description, and a ``documentation/index.html``; the result is
   validated against the FMI 2.0 schema (fmpy).

The FMU runs the Python of the process that loads it (pythonfmu resolves the CPython API from
the host process): load it from the project's ``.venv`` python (fmpy, libcosimpy, ecospy),
where ``commonroad-vehicle-models`` is installed.
"""

from __future__ import annotations

import argparse
import html
import json
import shutil
import sys
import tempfile
import time
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from . import model

HERE = Path(__file__).resolve().parent
FMU_NAME = "VehicleDynamics.fmu"
UNITS = {  # unit -> SI base-unit exponents
    "m": {"m": "1"},
    "m/s": {"m": "1", "s": "-1"},
    "m/s2": {"m": "1", "s": "-2"},
    "rad": {"rad": "1"},
    "rad/s": {"rad": "1", "s": "-1"},
    "s": {"s": "1"},
}


def calibrate(log=print) -> dict:
    t0 = time.perf_counter()
    p = model.Parameters()
    sim = model.VehicleSimulation(p)
    settled = sim.settled_state()
    angle, achieved, history = model.calibrate_step_steer(settled_state=settled, log=log)
    from .VehicleDynamics import settle_key

    log(f"step steer: {angle:.6f} rad road-wheel angle -> {achieved:.4f} m/s^2 steady lateral "
        f"acceleration at {p.speed * 3.6:.0f} km/h ({len(history)} runs, {time.perf_counter() - t0:.1f} s)")
    return {
        "step_steer_angle": angle,
        "step_steer_lateral_acceleration": achieved,
        "step_steer_target": model.STEP_STEER_TARGET,
        "step_steer_search": history,
        "settled": {"key": settle_key(p), "state": settled},
    }


def _units_of() -> dict[str, str]:
    from .VehicleDynamics import REAL_PARAMETERS

    units = {name: unit for name, (unit, _doc) in REAL_PARAMETERS.items()}
    units.update({name: unit for name, (unit, _doc) in model.OUTPUT_DOC.items()})
    return units


def add_units(xml: bytes) -> bytes:
    """The model description with UnitDefinitions and unit attributes on every Real."""
    root = ET.fromstring(xml)
    units = _units_of()
    used = sorted({units[v.get("name")] for v in root.iter("ScalarVariable") if v.get("name") in units})
    defs = ET.Element("UnitDefinitions")
    for u in used:
        unit = ET.SubElement(defs, "Unit", {"name": u})
        ET.SubElement(unit, "BaseUnit", UNITS[u])
        if u in ("rad", "rad/s"):
            ET.SubElement(unit, "DisplayUnit", {"name": "deg" if u == "rad" else "deg/s", "factor": repr(180.0 / 3.141592653589793)})
    # FMI 2.0 order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, ...
    children = list(root)
    index = next(i for i, c in enumerate(children) if c.tag == "CoSimulation") + 1
    root.insert(index, defs)
    for v in root.iter("ScalarVariable"):
        real = v.find("Real")
        unit = units.get(v.get("name"))
        if real is not None and unit:
            real.set("unit", unit)
            if unit in ("rad", "rad/s"):
                real.set("displayUnit", "deg" if unit == "rad" else "deg/s")
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def documentation(calibration: dict) -> str:
    doc = model.__doc__ or ""
    from .VehicleDynamics import REAL_PARAMETERS

    rows = "\n".join(f"<tr><td><code>{n}</code></td><td>{u}</td><td>{html.escape(d)}</td></tr>"
                     for n, (u, d) in REAL_PARAMETERS.items())
    outs = "\n".join(f"<tr><td><code>{n}</code></td><td>{u}</td><td>{html.escape(d)}</td></tr>"
                     for n, (u, d) in model.OUTPUT_DOC.items())
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>VehicleDynamics</title></head><body>
<h1>VehicleDynamics</h1>
<p>Integer parameter <code>manoeuvre</code>: {', '.join(f'{k} {v}' for k, v in model.MANOEUVRES.items())}.
Head position relative to the CG (ISO body axes): {model.HEAD_POSITION} m.
Step-steer amplitude found at build time: {calibration['step_steer_angle']:.6f} rad
({calibration['step_steer_lateral_acceleration']:.4f} m/s² steady lateral acceleration).</p>
<h2>Parameters</h2><table>{rows}</table>
<h2>Outputs</h2><table>{outs}</table>
<h2>Model</h2><pre>{html.escape(doc)}</pre>
<p>Runs in the Python of the host process (pythonfmu 0.7.0): that Python needs numpy and
commonroad-vehicle-models 3.0.2.</p>
</body></html>
"""


def build(dist: str | Path, calibration: dict | None = None, log=print) -> Path:
    from pythonfmu.builder import FmuBuilder

    dist = Path(dist)
    dist.mkdir(parents=True, exist_ok=True)
    calibration = calibration or calibrate(log)
    dest = dist / FMU_NAME
    with tempfile.TemporaryDirectory(prefix="vehicle_fmu_") as tmp:
        stage = Path(tmp)
        package = stage / "vehicle_fmu"
        package.mkdir()
        for name in ("__init__.py", "model.py"):
            shutil.copy2(HERE / name, package / name)
        shutil.copy2(HERE / "VehicleDynamics.py", stage / "VehicleDynamics.py")
        (stage / "calibration.json").write_text(json.dumps(calibration, indent=1))
        docs = stage / "doc"
        docs.mkdir()
        (docs / "index.html").write_text(documentation(calibration), encoding="utf-8")
        out = stage / "out"
        built = FmuBuilder.build_FMU(stage / "VehicleDynamics.py", dest=out / FMU_NAME,
                                     project_files=[package, stage / "calibration.json"],
                                     documentation_folder=docs)
        sys.modules.pop("VehicleDynamics", None)
        tmp_fmu = dest.with_name(dest.name + ".tmp")
        with zipfile.ZipFile(built) as src, zipfile.ZipFile(tmp_fmu, "w", zipfile.ZIP_DEFLATED) as dst:
            for info in src.infolist():
                data = src.read(info.filename)
                if info.filename == "modelDescription.xml":
                    data = add_units(data)
                dst.writestr(info, data)
    from fmpy import read_model_description

    read_model_description(str(tmp_fmu), validate=True)
    tmp_fmu.replace(dest)
    log(f"wrote {dest}")
    return dest


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m vehicle_fmu.build", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dist", default="dist", help="directory VehicleDynamics.fmu is written to (default: dist)")
    args = ap.parse_args(argv)
    build(args.dist)
    return 0


if __name__ == "__main__":
    sys.exit(main())
