"""The project's own master stepping Jacobi-style, to compare external masters with.

fmpy.ssp, libcosim and ECOS all step a loop Jacobi-style, not in the SPEC §6 Gauss-Seidel
order of :mod:`platform_cosim.masters.closed_loop`: at every communication point t_k, every FMU gets its
inputs from the outputs the others had at t_k (before anyone steps), then all step over
[t_k, t_k + h]. So the plant integrates over [t_k, t_k + h] with the ``u`` the controller
computed at t_{k−1}: one step more delay than the Gauss-Seidel loop.

The masters also differ in details that change the numbers, so each is mimicked by a
:class:`Scheme`:

* ``zero_first_inputs``: fmpy.ssp initialises every connector to 0.0 and so feeds 0.0 to every
  connected input on the first step (libcosim and ECOS feed the outputs after initialisation);
* ``parameters_before_init``: fmpy.ssp sets parameter-set values after fmi2SetupExperiment,
  before fmi2EnterInitializationMode; libcosim and ECOS set them in initialisation mode (as
  :meth:`FmuInstance.initialize` does);
* ``time``: the communication point and step handed to fmi2DoStep: ``"accumulated"``
  (t += h, the step h, fmpy.ssp and ECOS), ``"ns"`` (libcosim counts integer nanoseconds:
  t_k = k·round(h·1e9) / 1e9 and the step t_{k+1} − t_k, which is not always h to the last
  bit: with a constant h the plant's result differs by up to 7e-14 m over 4 s) or
  ``"product"`` (t = k·h, the step h, the project's own master);
* ``ignore_discard``: ECOS carries on after an fmi2DoStep that returned fmi2Discard (fmpy.ssp
  raises). The FMU is then in FMI's stepFailed state, refuses every later set and step, and
  its outputs stay frozen at the discarded step's start, which ECOS records without a word;
  mimicked here by no longer setting or stepping that FMU. Discards are listed in
  ``Record.discards``;
* ``steps``: fmpy.ssp steps ``while t < stop`` with the accumulated t (4.0 s at 1 ms: 4001
  steps); libcosim and ECOS step round(stop / h) times when asked for the stop time.

A result is the outputs of every component after every step: ``Record.data[k]`` holds them at
t_{k+1}, which is what each external master's observer sees.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard

from .fmu import FmuArchive, FmuInstance


@dataclass(frozen=True)
class Scheme:
    name: str
    zero_first_inputs: bool = False
    parameters_before_init: bool = False
    time: str = "product"  # "product" | "accumulated" | "ns"
    steps: str = "round"  # "round" | "while_less"
    ignore_discard: bool = False  # ECOS: a doStep returning fmi2Discard is not an error

    def steps_for(self, stop_time: float, h: float, start_time: float = 0.0) -> list[tuple[float, float]]:
        """(t_k, step size) handed to fmi2DoStep, one per step."""
        times = self.times(stop_time, h, start_time)
        if self.time != "ns":
            return [(t, h) for t in times]
        h_ns, s_ns = int(round(h * 1e9)), int(round(start_time * 1e9))
        return [(t, (s_ns + (k + 1) * h_ns) / 1e9 - t) for k, t in enumerate(times)]

    def times(self, stop_time: float, h: float, start_time: float = 0.0) -> list[float]:
        """The communication points t_k handed to fmi2DoStep, one per step."""
        if self.steps == "while_less":
            out, t = [], start_time
            while t < stop_time:
                out.append(t)
                t += h
            return out
        n = int(round((stop_time - start_time) / h))
        if self.time == "accumulated":
            out, t = [], start_time
            for _ in range(n):
                out.append(t)
                t += h
            return out
        if self.time == "ns":
            h_ns = int(round(h * 1e9))
            s_ns = int(round(start_time * 1e9))
            return [(s_ns + k * h_ns) / 1e9 for k in range(n)]
        return [start_time + k * h for k in range(n)]


FMPY_SSP = Scheme("fmpy.ssp", zero_first_inputs=True, parameters_before_init=True, time="accumulated", steps="while_less")
LIBCOSIM = Scheme("libcosim", time="ns")
ECOS = Scheme("ecos", time="accumulated", ignore_discard=True)
SCHEMES = {s.name: s for s in (FMPY_SSP, LIBCOSIM, ECOS)}


@dataclass
class Component:
    name: str
    archive: FmuArchive
    parameters: Mapping[str, object] = field(default_factory=dict)


@dataclass
class Record:
    """Outputs after every step: ``data[k, j]`` is ``columns[j]`` ("component.variable") at
    ``time[k]`` = the end of step k."""

    time: np.ndarray
    columns: tuple[str, ...]
    data: np.ndarray
    discards: list[tuple[str, float]] = field(default_factory=list)  # (component, t_k)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]

    def max_abs_diff(self, other: "Record") -> dict[str, float]:
        if self.data.shape != other.data.shape:
            raise ValueError(f"shape {self.data.shape} vs {other.data.shape}")
        out = {}
        for j, c in enumerate(self.columns):
            d = np.abs(self.data[:, j] - other[c])
            d[np.isnan(d)] = np.inf
            out[c] = float(d.max(initial=0.0))
        return out


def _initialize(inst: FmuInstance, params: Mapping[str, object], before_init: bool, start_time: float) -> None:
    inst.initialize(params, start_time=start_time, set_before_init=before_init)


def simulate_jacobi(
    components: Sequence[Component],
    connections: Sequence[tuple[str, str, str, str]],
    h: float,
    stop_time: float,
    scheme: Scheme,
    external: Callable[[float], Mapping[tuple[str, str], float]] | None = None,
    start_time: float = 0.0,
) -> Record:
    """Runs the components Jacobi-style; records every component's outputs after every step.

    ``connections`` are (start component, output, end component, input). ``external(t)``
    gives inputs set from outside at t_k (a user driving the references through the master's
    API); it is called with t_k = start + k·h whatever the scheme's time arithmetic.
    """
    instances: list[FmuInstance] = []
    try:
        for c in components:
            instances.append(c.archive.instantiate(c.name))
        by_name = {c.name: inst for c, inst in zip(components, instances)}
        for c, inst in zip(components, instances):
            _initialize(inst, c.parameters, scheme.parameters_before_init, start_time)
        outputs = {c.name: c.archive.names("output") for c in components}
        columns = tuple(f"{c}.{v}" for c in outputs for v in outputs[c])
        readers = {c: by_name[c].real_reader(outputs[c]) for c in outputs}
        index = {(c, v): i for c in outputs for i, v in enumerate(outputs[c])}
        # inputs per end component, each bound to its source (component, position)
        wiring: dict[str, list[tuple[str, str, int]]] = {}
        for sc, so, ec, ei in connections:
            wiring.setdefault(ec, []).append((ei, sc, index[(sc, so)]))
        writers = {ec: by_name[ec].real_writer([w[0] for w in ws]) for ec, ws in wiring.items()}
        steps = scheme.steps_for(stop_time, h, start_time)
        data = np.empty((len(steps), len(columns)))
        discards: list[tuple[str, float]] = []
        stuck: set[str] = set()
        for k, (t, dt) in enumerate(steps):
            current = {c: np.array(readers[c]()) for c in outputs}  # outputs at t_k
            ext = external(start_time + k * h) if external is not None else {}
            for ec, ws in wiring.items():
                if ec in stuck:
                    continue
                if k == 0 and scheme.zero_first_inputs:
                    values = np.zeros(len(ws))
                else:
                    values = np.array([current[sc][i] for _, sc, i in ws])
                writers[ec](values)
            for (ec, ei), value in ext.items():
                if ec not in stuck:
                    by_name[ec].set_real([ei], [value])
            for c, inst in zip(components, instances):
                if c.name in stuck:
                    continue
                try:
                    inst.do_step(t, dt)
                except FMICallException as e:
                    if not (scheme.ignore_discard and e.status == fmi2Discard):
                        raise
                    discards.append((c.name, t))
                    stuck.add(c.name)
            row = data[k]
            j = 0
            for c in outputs:
                vals = readers[c]()
                row[j:j + len(vals)] = vals
                j += len(vals)
        return Record(np.array([t + dt for t, dt in steps]), columns, data, discards)
    finally:
        for inst in reversed(instances):
            inst.free()


def platform_loop_components(plant: FmuArchive, controller: FmuArchive, controller_parameters: Mapping[str, object],
                             plant_parameters: Mapping[str, object] | None = None):
    """The components and connections of PlatformLoop.ssp (names as in :mod:`platform_cosim.masters.ssp`)."""
    comps = [Component("controller", controller, dict(controller_parameters)), Component("plant", plant, dict(plant_parameters or {}))]
    ctrl_inputs = set(controller.names("input"))
    plant_inputs = set(plant.names("input"))
    conns = [("plant", n, "controller", n) for n in plant.names("output") if n in ctrl_inputs]
    conns += [("controller", n, "plant", n) for n in controller.names("output") if n in plant_inputs]
    return comps, conns
