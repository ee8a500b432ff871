"""SSP 1.0 packages of the FMUs, written from the FMUs' own model descriptions.

Two packages, each a zip with ``SystemStructure.ssd`` and the FMUs as ``resources/X.fmu``:

* ``PlatformLoop.ssp``: ``controller`` (CascadeController) and ``plant`` (PneumaticPlatform);
  every plant output connected to the controller input of the same name, controller ``u[i]``
  to plant ``u[i]``. Default experiment at 1 ms (the two-FMU loop is measured stable at
  1–4 ms only, SPEC §8).
* ``MotionSystem.ssp``: the one component ``motion`` (MotionSystem), every output a connector.
  Default experiment at 10 ms (a step vehicle-dynamics co-simulations use; MotionSystem is
  exact at any step, SPEC §8).

The layout is the one that ran in fmpy.ssp, libcosim and ECOS alike (see
``shared/notes/measured-facts.md``): components of type ``application/x-fmu-sharedlibrary``;
``ssc:Real`` connectors and connections naming both elements and both connectors; no
system-level connectors (libcosim rejects system inputs, ECOS fails on them); an inline
ParameterSet named ``initial`` on the controller part with ``mode`` as ``ssv:Integer`` and the
references' start values as ``ssv:Real`` (the reference inputs are deliberately *not*
connectors: fmpy.ssp would overwrite an unconnected input connector with 0.0 at every step);
and the OSP annotation ``osp:FixedStepAlgorithm baseStepSize`` in the DefaultExperiment
(libcosim segfaults without it).

    platform-cosim ssp --dist dist            # writes dist/PlatformLoop.ssp, dist/MotionSystem.ssp
    platform-cosim ssp --dist dist --cueing-chain   # writes dist/CueingChain.ssp

``CueingChain.ssp`` (:func:`write_cueing_chain`): ``vehicle`` (VehicleDynamics, the pythonfmu
FMU) and ``chain`` (CueingChain: MotionCueing and MotionSystem composed in one FMU, the
references fed every 1 ms inside, the variant that scores best with the master at 10 ms,
``platform-cosim cueing --chains``, issue 22); the six vehicle cues connected to the chain's
inputs of the same name; parameter sets with the vehicle's ``manoeuvre`` (Integer, default 1
braking), the chain's ``mode`` (Integer 3, cascade_ff) and its ``gravity`` (the vehicle model's
9.81 m/s²); 10 ms, 12 s. With
``composed=False`` the older three-component layout (``cueing`` MotionCueing, ``motion``
MotionSystem, the references connected by the master). It is written separately
(``--cueing-chain``) because VehicleDynamics.fmu is built by another step
(``python -m vehicle_fmu.build``).
"""

from __future__ import annotations

import argparse
import math
import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence
from xml.etree import ElementTree as ET

from fmpy import read_model_description

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)

PLATFORM_LOOP_STEP = 1e-3  # s
MOTION_SYSTEM_STEP = 10e-3  # s
#: The references the shipped SSPs hold as the controller's input start values: a step of
#: 2° roll, −1.5° pitch and 2 cm heave at t = 0 (nonzero on every axis).
DEFAULT_REFERENCES: dict[str, float] = {
    "roll_ref": math.radians(2.0),
    "pitch_ref": math.radians(-1.5),
    "heave_ref": 0.02,
}
DEFAULT_MODE = 2  # cascade, the paper's scheme (the FMUs' default too)
DEFAULT_STOP_TIME = 4.0  # s


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _fmt(value: float) -> str:
    return repr(float(value))  # shortest round-trip: the value read back is the value written


@dataclass
class Part:
    """One component of the system: an FMU archive, its instance name, its connectors."""

    name: str
    fmu: Path
    connectors: Sequence[tuple[str, str]]  # (variable name, "input" | "output")
    parameters: Mapping[str, int | float] = field(default_factory=dict)

    @property
    def source(self) -> str:
        return f"resources/{self.fmu.name}"


def _variables(fmu: Path) -> dict:
    md = read_model_description(str(fmu), validate=False)
    return {v.name: v for v in md.modelVariables}


def _ssd(system_name: str, parts: Sequence[Part], connections: Sequence[tuple[str, str, str, str]],
         step: float, stop_time: float) -> bytes:
    root = ET.Element(_q("ssd", "SystemStructureDescription"), {"name": system_name, "version": "1.0"})
    system = ET.SubElement(root, _q("ssd", "System"), {"name": system_name})
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    for part in parts:
        variables = _variables(part.fmu)
        comp = ET.SubElement(elements, _q("ssd", "Component"), {
            "name": part.name, "type": "application/x-fmu-sharedlibrary", "source": part.source})
        conns = ET.SubElement(comp, _q("ssd", "Connectors"))
        for var_name, kind in part.connectors:
            var = variables.get(var_name)
            if var is None or var.causality != kind or var.type != "Real":
                raise ValueError(f"{part.fmu.name}: {var_name!r} is not a Real {kind}")
            c = ET.SubElement(conns, _q("ssd", "Connector"), {"name": var_name, "kind": kind})
            ET.SubElement(c, _q("ssc", "Real"))
        if part.parameters:
            bindings = ET.SubElement(comp, _q("ssd", "ParameterBindings"))
            binding = ET.SubElement(bindings, _q("ssd", "ParameterBinding"))
            values = ET.SubElement(binding, _q("ssd", "ParameterValues"))
            pset = ET.SubElement(values, _q("ssv", "ParameterSet"), {"version": "1.0", "name": "initial"})
            params = ET.SubElement(pset, _q("ssv", "Parameters"))
            for name, value in part.parameters.items():
                var = variables.get(name)
                if var is None:
                    raise ValueError(f"{part.fmu.name} has no variable {name!r}")
                p = ET.SubElement(params, _q("ssv", "Parameter"), {"name": name})
                if var.type == "Integer":
                    ET.SubElement(p, _q("ssv", "Integer"), {"value": str(int(value))})
                elif var.type == "Real":
                    ET.SubElement(p, _q("ssv", "Real"), {"value": _fmt(value)})
                else:  # ssv:Enumeration is refused by all three masters
                    raise ValueError(f"{name}: only Integer and Real parameters are written, not {var.type}")
    if connections:
        cons = ET.SubElement(system, _q("ssd", "Connections"))
        for se, sc, ee, ec in connections:
            ET.SubElement(cons, _q("ssd", "Connection"), {
                "startElement": se, "startConnector": sc, "endElement": ee, "endConnector": ec})
    exp = ET.SubElement(root, _q("ssd", "DefaultExperiment"), {"startTime": "0.0", "stopTime": _fmt(stop_time)})
    anns = ET.SubElement(exp, _q("ssd", "Annotations"))
    ann = ET.SubElement(anns, _q("ssc", "Annotation"), {"type": "com.opensimulationplatform"})
    alg = ET.SubElement(ann, _q("osp", "Algorithm"))
    ET.SubElement(alg, _q("osp", "FixedStepAlgorithm"), {"baseStepSize": _fmt(step)})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def _write_package(path: Path, ssd: bytes, parts: Sequence[Part]) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for fmu in {p.fmu.resolve(): None for p in parts}:
            z.write(fmu, f"resources/{fmu.name}", compress_type=zipfile.ZIP_STORED)
    tmp.replace(path)
    return path


def _outputs(fmu: Path) -> list[str]:
    md = read_model_description(str(fmu), validate=False)
    return [v.name for v in md.modelVariables if v.causality == "output"]


def controller_parameters(mode: int, references: Mapping[str, float]) -> dict[str, int | float]:
    params: dict[str, int | float] = {"mode": int(mode)}
    params.update({k: float(v) for k, v in references.items()})
    return params


def write_platform_loop(
    path: str | Path,
    plant_fmu: str | Path,
    controller_fmu: str | Path,
    mode: int = DEFAULT_MODE,
    references: Mapping[str, float] = DEFAULT_REFERENCES,
    step: float = PLATFORM_LOOP_STEP,
    stop_time: float = DEFAULT_STOP_TIME,
) -> Path:
    """Writes the two-FMU loop; returns its path."""
    plant_fmu, controller_fmu = Path(plant_fmu), Path(controller_fmu)
    plant_out = _outputs(plant_fmu)
    plant_vars = _variables(plant_fmu)
    ctrl_vars = _variables(controller_fmu)
    ctrl_out = _outputs(controller_fmu)
    # plant output -> controller input of the same name; controller u[i] -> plant input u[i]
    to_ctrl = [n for n in plant_out if n in ctrl_vars and ctrl_vars[n].causality == "input"]
    to_plant = [n for n in ctrl_out if n in plant_vars and plant_vars[n].causality == "input"]
    plant_inputs = [v.name for v in plant_vars.values() if v.causality == "input"]
    if sorted(to_plant) != sorted(plant_inputs):
        raise ValueError(f"plant inputs {plant_inputs} are not all controller outputs {ctrl_out}")
    controller = Part("controller", controller_fmu,
                      [(n, "input") for n in to_ctrl] + [(n, "output") for n in ctrl_out],
                      controller_parameters(mode, references))
    plant = Part("plant", plant_fmu, [(n, "input") for n in plant_inputs] + [(n, "output") for n in plant_out])
    connections = [("plant", n, "controller", n) for n in to_ctrl] + [("controller", n, "plant", n) for n in to_plant]
    ssd = _ssd("PlatformLoop", [controller, plant], connections, step, stop_time)
    return _write_package(Path(path), ssd, [controller, plant])


def write_motion_system(
    path: str | Path,
    motion_fmu: str | Path,
    mode: int = DEFAULT_MODE,
    references: Mapping[str, float] = DEFAULT_REFERENCES,
    step: float = MOTION_SYSTEM_STEP,
    stop_time: float = DEFAULT_STOP_TIME,
) -> Path:
    """Writes the one-FMU MotionSystem package; returns its path."""
    motion_fmu = Path(motion_fmu)
    part = Part("motion", motion_fmu, [(n, "output") for n in _outputs(motion_fmu)],
                controller_parameters(mode, references))
    ssd = _ssd("MotionSystem", [part], [], step, stop_time)
    return _write_package(Path(path), ssd, [part])


CUEING_CHAIN_STEP = 10e-3  # s
#: The vehicle FMU's manoeuvre in the shipped CueingChain.ssp (1: braking -0.3 g) and its run.
CUEING_CHAIN_MANOEUVRE = 1
CUEING_CHAIN_STOP_TIME = 12.0  # s
CUEING_CHAIN_MODE = 3  # cascade_ff
#: The vehicle model's g (commonroad's mb: 9.81), which the cueing's ``gravity`` must be: the
#: predictive planner (the default) cues a difference as small as 9.81 − 9.80665 as a
#: sustained vertical force, holding the platform 7 mm off home.
VEHICLE_GRAVITY = 9.81
VEHICLE_CUES = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
PLATFORM_REFERENCES = ("roll_ref", "pitch_ref", "heave_ref")


def cueing_chain_parts(vehicle_fmu: str | Path, cueing_fmu: str | Path, motion_fmu: str | Path,
                       manoeuvre: int = CUEING_CHAIN_MANOEUVRE, mode: int = CUEING_CHAIN_MODE,
                       vehicle_parameters: Mapping[str, int | float] | None = None):
    """The parts and connections of CueingChain.ssp: ``vehicle`` (VehicleDynamics), ``cueing``
    (MotionCueing), ``motion`` (MotionSystem); vehicle cues -> cueing inputs of the same name,
    cueing references -> motion inputs of the same name; every output a connector."""
    vehicle_fmu, cueing_fmu, motion_fmu = Path(vehicle_fmu), Path(cueing_fmu), Path(motion_fmu)
    cueing_vars = _variables(cueing_fmu)
    motion_vars = _variables(motion_fmu)
    cueing_inputs = [v.name for v in cueing_vars.values() if v.causality == "input"]
    motion_inputs = [v.name for v in motion_vars.values() if v.causality == "input"]
    if sorted(cueing_inputs) != sorted(VEHICLE_CUES):
        raise ValueError(f"MotionCueing inputs {cueing_inputs} are not {VEHICLE_CUES}")
    if sorted(motion_inputs) != sorted(PLATFORM_REFERENCES):
        raise ValueError(f"MotionSystem inputs {motion_inputs} are not {PLATFORM_REFERENCES}")
    vehicle = Part("vehicle", vehicle_fmu, [(n, "output") for n in _outputs(vehicle_fmu)],
                   {"manoeuvre": int(manoeuvre), **dict(vehicle_parameters or {})})
    cueing = Part("cueing", cueing_fmu, [(n, "input") for n in cueing_inputs] + [(n, "output") for n in _outputs(cueing_fmu)],
                  {"gravity": VEHICLE_GRAVITY})
    motion = Part("motion", motion_fmu, [(n, "input") for n in motion_inputs] + [(n, "output") for n in _outputs(motion_fmu)],
                  {"mode": int(mode)})
    connections = [("vehicle", n, "cueing", n) for n in VEHICLE_CUES]
    connections += [("cueing", n, "motion", n) for n in PLATFORM_REFERENCES]
    return [vehicle, cueing, motion], connections


def composed_chain_parts(vehicle_fmu: str | Path, chain_fmu: str | Path,
                         manoeuvre: int = CUEING_CHAIN_MANOEUVRE, mode: int = CUEING_CHAIN_MODE,
                         vehicle_parameters: Mapping[str, int | float] | None = None):
    """The parts and connections of the composed CueingChain.ssp: ``vehicle`` (VehicleDynamics)
    and ``chain`` (CueingChain.fmu); vehicle cues -> chain inputs of the same name; every
    output a connector."""
    vehicle_fmu, chain_fmu = Path(vehicle_fmu), Path(chain_fmu)
    chain_inputs = [v.name for v in _variables(chain_fmu).values() if v.causality == "input"]
    if sorted(chain_inputs) != sorted(VEHICLE_CUES):
        raise ValueError(f"CueingChain inputs {chain_inputs} are not {VEHICLE_CUES}")
    vehicle = Part("vehicle", vehicle_fmu, [(n, "output") for n in _outputs(vehicle_fmu)],
                   {"manoeuvre": int(manoeuvre), **dict(vehicle_parameters or {})})
    chain = Part("chain", chain_fmu, [(n, "input") for n in chain_inputs] + [(n, "output") for n in _outputs(chain_fmu)],
                 {"mode": int(mode), "gravity": VEHICLE_GRAVITY})
    return [vehicle, chain], [("vehicle", n, "chain", n) for n in VEHICLE_CUES]


def write_cueing_chain(
    path: str | Path,
    vehicle_fmu: str | Path,
    cueing_fmu: str | Path,
    motion_fmu: str | Path,
    manoeuvre: int = CUEING_CHAIN_MANOEUVRE,
    mode: int = CUEING_CHAIN_MODE,
    step: float = CUEING_CHAIN_STEP,
    stop_time: float = CUEING_CHAIN_STOP_TIME,
    vehicle_parameters: Mapping[str, int | float] | None = None,
    chain_fmu: str | Path | None = None,
) -> Path:
    """Writes the cueing chain; returns its path. With ``chain_fmu`` (CueingChain.fmu) the
    composed layout vehicle -> CueingChain (the one shipped); without it vehicle ->
    MotionCueing -> MotionSystem chained by the master (``cueing_fmu``, ``motion_fmu``).

    The vehicle's ``manoeuvre`` and the platform's ``mode`` are in the parameter set
    "initial" (fmpy.ssp needs them passed explicitly, ECOS by name, libcosim applies them)."""
    if chain_fmu is not None:
        parts, connections = composed_chain_parts(vehicle_fmu, chain_fmu, manoeuvre, mode, vehicle_parameters)
        ssd = _ssd("CueingChain", parts, connections, step, stop_time)
        return _write_package(Path(path), ssd, parts)
    parts, connections = cueing_chain_parts(vehicle_fmu, cueing_fmu, motion_fmu, manoeuvre, mode, vehicle_parameters)
    ssd = _ssd("CueingChain", parts, connections, step, stop_time)
    return _write_package(Path(path), ssd, parts)


def write_all(dist: str | Path, **kwargs) -> list[Path]:
    dist = Path(dist)
    return [
        write_platform_loop(dist / "PlatformLoop.ssp", dist / "PneumaticPlatform.fmu",
                            dist / "CascadeController.fmu", **kwargs),
        write_motion_system(dist / "MotionSystem.ssp", dist / "MotionSystem.fmu", **kwargs),
    ]


# ---- reading a package back: what each master is told ------------------------------------


def read_parameter_set(ssp: str | Path, name: str = "initial") -> dict[str, int | float]:
    """The inline parameter sets called ``name``, as {"component.variable": value}."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    out: dict[str, int | float] = {}
    for comp in root.iter(_q("ssd", "Component")):
        for pset in comp.iter(_q("ssv", "ParameterSet")):
            if pset.get("name") != name:
                continue
            for p in pset.iter(_q("ssv", "Parameter")):
                i = p.find(_q("ssv", "Integer"))
                r = p.find(_q("ssv", "Real"))
                out[f"{comp.get('name')}.{p.get('name')}"] = int(i.get("value")) if i is not None else float(r.get("value"))
    return out


def read_experiment(ssp: str | Path) -> tuple[float, float, float]:
    """(start, stop, OSP base step) of the package's DefaultExperiment."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    exp = root.find(_q("ssd", "DefaultExperiment"))
    step = exp.find(f".//{_q('osp', 'FixedStepAlgorithm')}")
    return float(exp.get("startTime", "0")), float(exp.get("stopTime")), float(step.get("baseStepSize"))


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim ssp", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dist", default="dist", help="directory with the FMUs; the .ssp files go there too")
    ap.add_argument("--mode", type=int, default=DEFAULT_MODE, choices=(1, 2, 3), help=f"the controller mode of the parameter set (default {DEFAULT_MODE})")
    ap.add_argument("--cueing-chain", action="store_true",
                    help="write only dist/CueingChain.ssp (needs VehicleDynamics.fmu and CueingChain.fmu)")
    args = ap.parse_args(argv)
    dist = Path(args.dist)
    if args.cueing_chain:
        path = write_cueing_chain(dist / "CueingChain.ssp", dist / "VehicleDynamics.fmu", dist / "MotionCueing.fmu",
                                  dist / "MotionSystem.fmu", chain_fmu=dist / "CueingChain.fmu")
        print(f"wrote {path}")
        return 0
    for path in write_all(args.dist, mode=args.mode):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
