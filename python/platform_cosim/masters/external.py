"""Runs an SSP in the external co-simulation masters: fmpy.ssp, libcosim (libcosimpy), ECOS (ecospy).

Each runner returns a :class:`platform_cosim.masters.jacobi.Record`: every component's outputs after
every step, columns "component.variable", so it compares column by column with
:func:`platform_cosim.masters.jacobi.simulate_jacobi` run with the master's :class:`Scheme`.

How each master applies the SSP's parameter set (measured with fmpy 0.3.32, libcosimpy 0.0.6,
ecospy 0.7.2):

* fmpy.ssp parses ParameterBindings but never applies them; the values must be passed as
  ``simulate_ssp(..., parameter_set=ParameterSet(parameters=[Parameter(name="controller.mode",
  value=1), ...]))`` (an ``fmpy.ssp.ssd.ParameterSet``; a plain dict raises AttributeError
  ``'dict' object has no attribute 'parameters'``). It sets them before
  fmi2EnterInitializationMode.
* libcosim applies the component's inline parameter set by itself when it loads the SSP
  (libcosimpy 0.0.6 has no argument to choose one by name).
* ECOS applies it only when asked by name: ``sim.init(parameter_set="initial")``; a plain
  ``sim.init()`` silently keeps the FMUs' defaults.

External inputs (a time-varying reference) go through each master's own API: libcosim's
override manipulator, ECOS's ``set_real``. The libcosim and ECOS runners can be run in a
child process (:func:`run_isolated`) so that a crash of the native master fails a test
instead of killing the test session.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Callable, Mapping

import numpy as np

from .jacobi import Record
from .ssp import read_experiment, read_parameter_set

External = Callable[[float], Mapping[tuple[str, str], float]]


def run_fmpy_ssp(ssp: str | Path, stop_time: float | None = None, step: float | None = None,
                 parameters: Mapping[str, object] | None = None) -> Record:
    """fmpy.ssp.simulate_ssp with the package's parameter set (or ``parameters``) passed explicitly."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    start, stop, base = read_experiment(ssp)
    stop = stop if stop_time is None else stop_time
    h = base if step is None else step
    values = read_parameter_set(ssp) if parameters is None else dict(parameters)
    pset = ParameterSet(name="initial", parameters=[Parameter(name=k, value=v) for k, v in values.items()])
    result = simulate_ssp(str(ssp), start_time=start, stop_time=stop, step_size=h, parameter_set=pset)
    ssd = read_ssd(str(ssp))
    outputs = [f"{e.name}.{c.name}" for e in ssd.system.elements for c in e.connectors if c.kind == "output"]
    data = np.column_stack([np.asarray(result[c], dtype=np.float64) for c in outputs])
    return Record(np.asarray(result["time"]) + h, tuple(outputs), data)


def _osp_outputs(ex, slave_index: int):
    from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType

    return [
        (v.name.decode(), v.reference)
        for v in ex.slave_variables(slave_index)
        if v.causality == CosimVariableCausality.OUTPUT.value and v.type == CosimVariableType.REAL.value
    ]


def run_libcosim(ssp: str | Path, stop_time: float | None = None, external: External | None = None) -> Record:
    """libcosim from the SSP (its DefaultExperiment's OSP step), last-value observer after every step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    start, stop, h = read_experiment(ssp)
    stop = stop if stop_time is None else stop_time
    ex = CosimExecution.from_ssp_file(str(ssp))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator)
    slaves = sorted((s.name.decode(), s.index) for s in ex.slave_infos())
    # the SSD's element order, as the other masters record it
    order = _element_order(ssp)
    slaves.sort(key=lambda s: order.index(s[0]))
    index = dict(slaves)
    outs = [(name, idx, _osp_outputs(ex, idx)) for name, idx in slaves]
    inputs = {(name, v.name.decode()): v.reference for name, idx in slaves for v in ex.slave_variables(idx)}
    columns = tuple(f"{name}.{var}" for name, _, vs in outs for var, _ in vs)
    n = int(round((stop - start) / h))
    data = np.empty((n, len(columns)))
    last: dict[tuple[str, str], float] = {}
    for k in range(n):
        if external is not None:
            for (comp, var), value in external(start + k * h).items():
                if last.get((comp, var)) != value:
                    manipulator.slave_real_values(index[comp], [inputs[(comp, var)]], [value])
                    last[(comp, var)] = value
        if not ex.step(1):
            raise RuntimeError(f"libcosim: step {k} failed: {ex.status()}")
        j = 0
        for _, idx, vs in outs:
            vals = observer.last_real_values(idx, [r for _, r in vs])
            data[k, j:j + len(vals)] = vals
            j += len(vals)
    times = np.array([(int(round(start * 1e9)) + (k + 1) * int(round(h * 1e9))) / 1e9 for k in range(n)])
    return Record(times, columns, data)


def run_ecos(ssp: str | Path, stop_time: float | None = None, external: External | None = None,
             parameter_set: str | None = "initial") -> Record:
    """ECOS from the SSP at its DefaultExperiment's step; ``init(parameter_set=...)``."""
    from ecospy import EcosSimulation
    from fmpy import read_model_description
    import zipfile

    start, stop, h = read_experiment(ssp)
    stop = stop if stop_time is None else stop_time
    order = _element_order(ssp)
    # the outputs of each component, from the FMUs inside the package
    outs: list[tuple[str, list[str]]] = []
    with zipfile.ZipFile(ssp) as z, tempfile.TemporaryDirectory() as tmp:
        for name, source in _element_sources(ssp):
            path = Path(tmp) / Path(source).name
            path.write_bytes(z.read(source))
            md = read_model_description(str(path), validate=False)
            outs.append((name, [v.name for v in md.modelVariables if v.causality == "output"]))
    outs.sort(key=lambda o: order.index(o[0]))
    columns = tuple(f"{c}.{v}" for c, vs in outs for v in vs)
    ids = [f"{c}::{v}" for c, vs in outs for v in vs]
    sim = EcosSimulation(ssp_path=str(ssp), step_size=h)
    try:
        if not sim.init(start_time=start, parameter_set=parameter_set):
            raise RuntimeError("ECOS: init failed")
        n = int(round((stop - start) / h))
        data = np.empty((n, len(columns)))
        times = np.empty(n)
        get = sim.get_real
        for k in range(n):
            if external is not None:
                for (comp, var), value in external(start + k * h).items():
                    sim.set_real(f"{comp}::{var}", value)
            times[k] = sim.step(1)
            data[k] = [get(i) for i in ids]
        sim.terminate()
    finally:
        sim.free()
    return Record(times, columns, data)


def ecos_scalar_outputs(path: str | Path) -> list[str]:
    """The outputs of an FMU that ECOS can read: every Float64 output that is not an array.

    Why not the arrays: ECOS 0.7.2 (fmilibcpp on fmi4c) sees every FMI 3 variable as a scalar,
    ignoring ``<Dimension>``, and calls ``fmi3GetFloat64(vrs, nvr, values, nValues = nvr)``
    (measured: on the Reference FMU StateSpace, "ss::y" reads 0.0 and "ss::y[1]" does not
    exist). For a 3-array that is one value where three are needed; our FMUs refuse the call
    with fmi3Error and log why, and ECOS fetches all marked variables in one call, so asking for
    one array would spoil every value of the step. The FMI 2 names of those outputs are the
    same (a scalar's name is its FMI 2 name)."""
    from fmpy import read_model_description

    md = read_model_description(str(path), validate=False)
    return [v.name for v in md.modelVariables
            if v.causality == "output" and v.type in ("Float64", "Real") and not v.dimensions]


def run_ecos_fmi3(models: Mapping[str, str | Path], step: float, stop_time: float,
                  connections: list[tuple[str, str, str, str]] = (),
                  parameters: Mapping[str, object] | None = None,
                  external: External | None = None,
                  outputs: Mapping[str, list[str]] | None = None) -> Record:
    """ECOS on FMUs directly (no SSP: ``EcosSimulationStructure.add_model`` loads FMI 3, which
    ECOS's SSP loader cannot be given here), stepped ``round(stop_time / step)`` times.

    ``models``: component name → FMU path. ``connections``: (component, output, component,
    input) by FMI 3 names, made with ``make_real_connection``. ``parameters``:
    ``"component.variable"`` → value, applied as the parameter set "initial" (``init(parameter_set=
    "initial")``: an ``int`` goes through ECOS's set_integer, i.e. fmi3SetInt32 for an Int32
    such as ``mode``). ``external(t_k)`` sets inputs by (component, variable) before each step.
    ``outputs``: component → the outputs to record (default: :func:`ecos_scalar_outputs`).
    Columns "component.variable" as the other runners'."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    outs = [(c, list(outputs[c]) if outputs is not None else ecos_scalar_outputs(p)) for c, p in models.items()]
    columns = tuple(f"{c}.{v}" for c, vs in outs for v in vs)
    ids = [f"{c}::{v}" for c, vs in outs for v in vs]
    structure = EcosSimulationStructure()
    for name, path in models.items():
        structure.add_model(name, str(Path(path).resolve()))
    for sc, so, ec, ei in connections:
        structure.make_real_connection(f"{sc}::{so}", f"{ec}::{ei}")
    if parameters:
        values = {k.replace(".", "::", 1): v for k, v in parameters.items()}
        structure.add_parameter_set("initial", values)
    sim = EcosSimulation(structure=structure, step_size=step)
    try:
        if not sim.init(start_time=0, parameter_set="initial" if parameters else None):
            raise RuntimeError("ECOS: init failed")
        n = int(round(stop_time / step))
        data = np.empty((n, len(columns)))
        times = np.empty(n)
        get = sim.get_real
        for k in range(n):
            if external is not None:
                for (comp, var), value in external(k * step).items():
                    sim.set_real(f"{comp}::{var}", value)
            times[k] = sim.step(1)
            data[k] = [get(i) for i in ids]
        sim.terminate()
    finally:
        sim.free()
        structure.free()
    return Record(times, columns, data)


def _element_sources(ssp) -> list[tuple[str, str]]:
    import zipfile
    from xml.etree import ElementTree as ET

    from .ssp import _q

    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    return [(c.get("name"), c.get("source")) for c in root.iter(_q("ssd", "Component"))]


def _element_order(ssp) -> list[str]:
    return [name for name, _ in _element_sources(ssp)]


# ---- isolation: a native master that crashes must fail a test, not the session ------------


def pulse_heave(component: str = "controller") -> External:
    from ..experiments.references import pulse_reference

    def ext(t: float):
        roll, pitch, heave = pulse_reference(t)
        return {(component, "roll_ref"): roll, (component, "pitch_ref"): pitch, (component, "heave_ref"): heave}

    return ext


def run_jacobi_ssp(ssp: str | Path, scheme: str, stop_time: float | None = None) -> Record:
    """The project's Jacobi master (:func:`platform_cosim.masters.jacobi.simulate_jacobi`) on the
    package's own components, connections and parameter set, stepped as the master ``scheme``
    ("fmpy.ssp", "libcosim", "ecos") steps: what that master must give."""
    import zipfile

    from fmpy.ssp.ssd import read_ssd

    from .fmu import load_fmu
    from .jacobi import SCHEMES, Component, simulate_jacobi

    start, stop, h = read_experiment(ssp)
    stop = stop if stop_time is None else stop_time
    pset = read_parameter_set(ssp)
    ssd = read_ssd(str(ssp))
    comps = []
    with zipfile.ZipFile(ssp) as z, tempfile.TemporaryDirectory(prefix="ssp_jacobi_") as tmp:
        for name, source in _element_sources(ssp):
            path = Path(tmp) / Path(source).name
            if not path.exists():
                path.write_bytes(z.read(source))
            params = {k.split(".", 1)[1]: v for k, v in pset.items() if k.split(".", 1)[0] == name}
            comps.append(Component(name, load_fmu(path), params))  # extracted elsewhere by fmpy
    conns = [(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections]
    return simulate_jacobi(comps, conns, h, stop, SCHEMES[scheme], start_time=start)


RUNNERS = {"fmpy": run_fmpy_ssp, "libcosim": run_libcosim, "ecos": run_ecos}
#: Our Jacobi master on a package, with each external master's scheme ("jacobi:libcosim", ...).
JACOBI_RUNNERS = {f"jacobi:{name}": name for name in ("fmpy.ssp", "libcosim", "ecos")}


def run_isolated(master: str, ssp: str | Path, stop_time: float | None = None, pulse_component: str | None = None,
                 timeout: float = 120.0, hard_exit: bool = False) -> Record:
    """Runs one master on ``ssp`` in a child python; raises with its stderr on crash or timeout.

    ``hard_exit``: the child leaves by ``os._exit(0)`` once its record is written, without
    interpreter finalisation (for packages holding a pythonfmu FMU, whose library has a
    use-after-free at interpreter exit)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "record.npz"
        cmd = [sys.executable, "-m", "platform_cosim.masters.external", "--master", master, "--ssp", str(ssp), "--out", str(out)]
        if stop_time is not None:
            cmd += ["--stop-time", repr(float(stop_time))]
        if pulse_component is not None:
            cmd += ["--pulse", pulse_component]
        if hard_exit:
            cmd += ["--hard-exit"]
        env = dict(os.environ)
        env["PYTHONPATH"] = str(Path(__file__).resolve().parents[2]) + os.pathsep + env.get("PYTHONPATH", "")
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        except subprocess.TimeoutExpired as e:
            raise RuntimeError(f"{master} on {ssp}: no result within {timeout} s (killed)") from e
        if proc.returncode != 0 or not out.is_file():
            raise RuntimeError(f"{master} on {ssp}: exit status {proc.returncode}\nstderr:\n{proc.stderr[-3000:]}")
        with np.load(out) as z:
            return Record(z["time"], tuple(json.loads(str(z["columns"]))), z["data"])


def _hard_exit() -> None:
    """os._exit(0) without interpreter finalisation, after removing fmpy's extracted FMUs
    (whose atexit hook will not run)."""
    from .fmu import _remove_extracted_archives

    _remove_extracted_archives()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim external-master", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--master", choices=sorted(RUNNERS) + sorted(JACOBI_RUNNERS), required=True,
                    help="the master; jacobi:M is the project's Jacobi master stepping as M does")
    ap.add_argument("--ssp", required=True, help="the SSP package to run")
    ap.add_argument("--out", required=True, help=".npz with time, columns (JSON), data")
    ap.add_argument("--stop-time", type=float, help="stop time, s (default: the SSP's DefaultExperiment)")
    ap.add_argument("--pulse", metavar="COMPONENT", help="drive the pulse run's references on COMPONENT")
    ap.add_argument("--hard-exit", action="store_true",
                    help="leave by os._exit(0) after writing the record (no interpreter finalisation)")
    args = ap.parse_args(argv)
    kwargs = {"stop_time": args.stop_time}
    if args.master in JACOBI_RUNNERS:
        if args.pulse:
            ap.error("--pulse is for the external masters")
        rec = run_jacobi_ssp(args.ssp, JACOBI_RUNNERS[args.master], args.stop_time)
        np.savez(args.out, time=rec.time, columns=json.dumps(list(rec.columns)), data=rec.data)
        if args.hard_exit:
            _hard_exit()
        return 0
    if args.pulse:
        if args.master == "fmpy":
            ap.error("fmpy.ssp takes no external inputs for component inputs")
        kwargs["external"] = pulse_heave(args.pulse)
    rec = RUNNERS[args.master](args.ssp, **kwargs)
    np.savez(args.out, time=rec.time, columns=json.dumps(list(rec.columns)), data=rec.data)
    if args.hard_exit:
        _hard_exit()
    return 0


if __name__ == "__main__":
    sys.exit(main())
