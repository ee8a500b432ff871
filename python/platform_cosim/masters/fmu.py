"""A thin layer over fmpy's ``FMU2Slave`` and ``FMU3Slave``: one extracted archive, many named instances.

Why a wrapper at all: the closed loop calls the FMUs 26 000 to 40 000 times per run, so value
references are looked up by name once (never hard-coded) and bound to preallocated ctypes
buffers; and every instance is terminated and freed deterministically (context manager), so
a failing test cannot leak a native instance into the next one.

Every failing FMI call raises :class:`~platform_cosim.errors.FmuCallError` (a
``PlatformError``) whose message carries what the FMU logged during that call, read before
the instance is freed: "fmi2SetReal failed with status 3" alone says nothing, the FMU's
"variable stroke (value reference 18) cannot be set to -1: the value is below min = 0" says
what to fix (and for stroke = 0, which modelDescription's min allows, fmi2ExitInitializationMode
carries the model's own "invalid parameter stroke = 0: must be finite and > 0").

FMI 2.0 and FMI 3.0 Co-Simulation FMUs load alike (issue 19): the callers see the same names
and types either way. An FMI 3 archive shows its variables in the FMI 2 view of
:mod:`.fmi3_view` (``q[1]`` is element 1 of the FMI 3 array ``q``, Float64 is ``Real``); its
instances are fmpy ``FMU3Slave`` (the ``instantiationToken`` passed as ``guid``), read and
written with ``fmi3GetFloat64(vrs, nValues=N)`` over whole arrays. ``load_fmu(path,
fmi_version=3)`` insists on one standard.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import numbers
import shutil
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2False,
    fmi2Real,
    fmi2True,
    fmi2ValueReference,
    fmi2Warning,
)
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3ValueReference

from ..errors import FmuCallError, FmuNotFoundError, ParameterError, UnknownVariableError
from . import fmi3_view

STATUS_LABELS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


# --------------------------------------------------------------------------------------------
# Logging: fmpy's native proxy (which formats printf-style messages) forwards every FMU
# message to ONE process-wide Python callback, so the callback dispatches by instance name.
# --------------------------------------------------------------------------------------------


@dataclass
class LogRecord:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        label = STATUS_LABELS[self.status] if 0 <= self.status < len(STATUS_LABELS) else "?"
        return f"[{label}] {self.category}: {self.message}"


@dataclass
class InstanceLog:
    """Messages of one instance; keeps the first ``limit`` records and counts the rest.

    The last ``RECENT`` records are kept as well, whatever the limit, so that the message of
    a call that fails late in a long, chatty run is never among the dropped ones.
    """

    RECENT = 20

    limit: int = 1000
    records: list[LogRecord] = field(default_factory=list)
    dropped: int = 0
    recent: deque = field(default_factory=lambda: deque(maxlen=InstanceLog.RECENT))

    def add(self, record: LogRecord) -> None:
        if len(self.records) < self.limit:
            self.records.append(record)
        else:
            self.dropped += 1
        self.recent.append(record)

    def since(self, total_before: int) -> list[LogRecord]:
        """The records added after the log held ``total_before`` (at most ``RECENT``)."""
        new = self.count() - total_before
        return list(self.recent)[-new:] if new > 0 else []

    def count(self, status: int | None = None) -> int:
        if status is None:
            return len(self.records) + self.dropped
        return sum(1 for r in self.records if r.status == status)


_LOG_SINKS: dict[bytes, InstanceLog] = {}


def _dispatch_log(_env, instance_name, status, category, message) -> None:
    sink = _LOG_SINKS.get(instance_name or b"")
    text = (message or b"").decode("utf-8", "replace")
    record = LogRecord(status, (category or b"").decode("utf-8", "replace"), text)
    if sink is None:  # an instance we did not create (e.g. fmpy.simulate_fmu): print like fmpy
        print(record)
    else:
        sink.add(record)


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch_log)


def _make_callbacks() -> fmi2CallbackFunctions:
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    from fmpy.logging import addLoggerProxy

    addLoggerProxy(ctypes.byref(callbacks))
    return callbacks


# --------------------------------------------------------------------------------------------
# Archive: read and extracted once, then instantiated as often as needed.
# --------------------------------------------------------------------------------------------

_INSTANCE_COUNTER = itertools.count(1)


def fmi_major(fmi_version: str) -> int | None:
    """2 for ``fmiVersion="2.0"``, 3 for ``"3.0"`` (and 3.x), else ``None``."""
    if fmi_version == "2.0":
        return 2
    if str(fmi_version).startswith("3."):
        return 3
    return None


def check_fmi_version(fmi_version) -> int | None:
    """``fmi_version`` (2, 3, "2", "3", "2.0", "3.0" or ``None`` for either) as 2, 3 or ``None``;
    :class:`ParameterError` for anything else."""
    if fmi_version is None:
        return None
    text = str(fmi_version)
    major = {"2": 2, "2.0": 2, "3": 3, "3.0": 3}.get(text)
    if major is None:
        raise ParameterError(f"fmi_version must be 2 or 3 (FMI 2.0 or FMI 3.0), not {fmi_version!r}")
    return major


class FmuArchive:
    """An FMU file (FMI 2.0 or 3.0 Co-Simulation), its model description and its extracted directory.

    ``fmi_version`` (2 or 3): the standard the file must have (``None``: either).
    ``fmi_major`` is the one it has. ``variables`` maps the FMI 2 names to variables: fmpy's
    for FMI 2, :class:`~.fmi3_view.Element` views for FMI 3 (same attributes the callers use:
    ``valueReference``, ``type`` in FMI 2 spelling, ``causality``, ``start``, ``min``, ``max``…).
    """

    def __init__(self, path: str | Path, fmi_version: int | str | None = None):
        wanted = check_fmi_version(fmi_version)
        self.path = Path(path).resolve()
        if not self.path.is_file():
            raise FmuNotFoundError(f"FMU not found: {self.path}")
        try:
            self.model_description = read_model_description(str(self.path))
        except Exception as e:  # a zip without modelDescription.xml, a broken XML, not a zip
            raise FmuNotFoundError(f"{self.path} is not a readable FMU: {e}") from e
        md = self.model_description
        self.fmi_major = fmi_major(md.fmiVersion)
        if self.fmi_major is None or md.coSimulation is None:
            raise FmuNotFoundError(f"{self.path} is not an FMI 2.0 or 3.0 Co-Simulation FMU (fmiVersion {md.fmiVersion!r})")
        if wanted is not None and wanted != self.fmi_major:
            raise FmuNotFoundError(f"{self.path} is an FMI {md.fmiVersion} FMU, not FMI {wanted}.0 as asked")
        self.model_identifier = md.coSimulation.modelIdentifier
        if self.fmi_major == 2:
            self.variables = {v.name: v for v in md.modelVariables}
        else:
            self.variables = fmi3_view.element_variables(md)
        self.unzip_dir = Path(extract(str(self.path)))

    def variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            close = [n for n in self.variables if n.lower() == str(name).lower()]
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            params = ", ".join(self.names("parameter"))
            raise UnknownVariableError(
                f"{self.model_identifier} has no variable {name!r}{hint}; its parameters are: {params}"
            ) from None

    def vr(self, name: str) -> int:
        """The value reference of ``name`` (FMI 3: the array's, shared by its elements)."""
        return self.variable(name).valueReference

    def vrs(self, names: Iterable[str]) -> list[int]:
        return [self.vr(n) for n in names]

    def names(self, causality: str | None = None) -> list[str]:
        """The FMI 2 names (FMI 3: every array element by its FMI 2 name), in the XML's order."""
        variables = self.model_description.modelVariables if self.fmi_major == 2 else self.variables.values()
        return [v.name for v in variables if causality is None or v.causality == causality]

    def float64_layout(self, names: Sequence[str]) -> "fmi3_view.Layout":
        """FMI 3: how the Float64 values of ``names`` are read or written (:func:`.fmi3_view.layout`);
        :class:`ParameterError` for a name that is not a Float64."""
        elements = [self.variable(n) for n in names]
        wrong = [e.name for e in elements if e.fmi3_type != "Float64"]
        if wrong:
            raise ParameterError(f"{self.model_identifier}: {', '.join(wrong)} not Float64 (Real) variables")
        return fmi3_view.layout(elements)

    def instantiate(self, instance_name: str | None = None, logging_on: bool = False) -> "FmuInstance":
        return FmuInstance(self, instance_name, logging_on=logging_on)

    def cleanup(self) -> None:
        """Removes the extracted directory (only once no instance of it is alive)."""
        shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __repr__(self) -> str:
        return f"FmuArchive({str(self.path)!r})"


class RealReader:
    """Reads a fixed list of Real variables into a reused buffer (no per-call allocation); FMI 2."""

    def __init__(self, instance: "FmuInstance", names: Sequence[str]):
        self.names = tuple(names)
        n = len(self.names)
        self._n = n
        self._vrs = (fmi2ValueReference * n)(*instance.archive.vrs(self.names))
        self._buffer = (fmi2Real * n)()
        self._view = np.frombuffer(self._buffer, dtype=np.float64)
        self._slave = instance.slave
        self._instance = instance

    def __call__(self) -> np.ndarray:
        """The current values; a view on the buffer, valid until the next call."""
        try:
            self._slave.fmi2GetReal(self._slave.component, self._vrs, self._n, self._buffer)
        except FMICallException as e:
            raise self._instance.call_error(e) from None
        return self._view


class RealWriter:
    """Writes a fixed list of Real variables from a reused buffer; FMI 2."""

    def __init__(self, instance: "FmuInstance", names: Sequence[str]):
        self.names = tuple(names)
        n = len(self.names)
        self._n = n
        self._vrs = (fmi2ValueReference * n)(*instance.archive.vrs(self.names))
        self._buffer = (fmi2Real * n)()
        self._view = np.frombuffer(self._buffer, dtype=np.float64)
        self._slave = instance.slave
        self._instance = instance

    def __call__(self, values) -> None:
        self._view[:] = values
        try:
            self._slave.fmi2SetReal(self._slave.component, self._vrs, self._n, self._buffer)
        except FMICallException as e:
            raise self._instance.call_error(e) from None


class Float64Reader:
    """FMI 3: reads a fixed list of Float64 variables (FMI 2 names) into a reused buffer.

    One ``fmi3GetFloat64`` of the names' arrays (each once, with ``nValues`` their total
    length) into ``values``; when the names are those values in order (``q[1], q[2], q[3]``
    after scalars) the result is a view on them, else they are picked out into a second buffer."""

    def __init__(self, instance: "FmuInstance", names: Sequence[str]):
        self.names = tuple(names)
        lay = instance.archive.float64_layout(self.names)
        self._nvr = len(lay.vrs)
        self._vrs = (fmi3ValueReference * self._nvr)(*lay.vrs)
        self._n_values = lay.n_values
        self._values = (fmi3Float64 * lay.n_values)()
        values = np.frombuffer(self._values, dtype=np.float64) if lay.n_values else np.empty(0)
        self._identity = lay.identity
        self._positions = np.asarray(lay.positions, dtype=np.intp)
        self._values_view = values
        self._view = values if lay.identity else np.empty(len(self.names))
        self._slave = instance.slave
        self._instance = instance

    def __call__(self) -> np.ndarray:
        """The current values; a view on the buffer, valid until the next call."""
        try:
            self._slave.fmi3GetFloat64(self._slave.component, self._vrs, self._nvr, self._values, self._n_values)
        except FMICallException as e:
            raise self._instance.call_error(e) from None
        if not self._identity:
            np.take(self._values_view, self._positions, out=self._view)
        return self._view


class Float64Writer:
    """FMI 3: writes a fixed list of Float64 variables (FMI 2 names) from a reused buffer.

    FMI 3 sets whole arrays; an array only partly named (``leg_length_offset[2]`` alone) is
    read first so that its other elements keep their values."""

    def __init__(self, instance: "FmuInstance", names: Sequence[str]):
        self.names = tuple(names)
        lay = instance.archive.float64_layout(self.names)
        self._nvr = len(lay.vrs)
        self._vrs = (fmi3ValueReference * self._nvr)(*lay.vrs)
        self._n_values = lay.n_values
        self._values = (fmi3Float64 * lay.n_values)()
        self._values_view = np.frombuffer(self._values, dtype=np.float64) if lay.n_values else np.empty(0)
        self._identity = lay.identity
        self._partial = lay.partial
        self._positions = np.asarray(lay.positions, dtype=np.intp)
        self._slave = instance.slave
        self._instance = instance

    def __call__(self, values) -> None:
        slave = self._slave
        try:
            if self._partial:
                slave.fmi3GetFloat64(slave.component, self._vrs, self._nvr, self._values, self._n_values)
            if self._identity:
                self._values_view[:] = values
            else:
                self._values_view[self._positions] = values
            slave.fmi3SetFloat64(slave.component, self._vrs, self._nvr, self._values, self._n_values)
        except FMICallException as e:
            raise self._instance.call_error(e) from None


#: fmpy's FMI 3 getter/setter suffix of each FMI 3 type (an Enumeration is Int64-valued).
_FMI3_ACCESSOR = {"Enumeration": "Int64"}


def _fmi3_python_value(fmi3_type: str, text: str):
    """A start value (XML text) as the Python value of its FMI 3 type."""
    if fmi3_type in ("Float64", "Float32"):
        return float(text)
    if fmi3_type == "Boolean":
        return text in ("true", "1")
    if fmi3_type == "String":
        return text
    return int(text)


class FmuInstance:
    """One instance of an FMU. Use as a context manager: leaving it terminates and frees."""

    def __init__(self, archive: FmuArchive, instance_name: str | None = None, logging_on: bool = False):
        self.archive = archive
        base = instance_name or archive.model_identifier
        # Log dispatch is by name, so names must be unique within the process.
        self.name = f"{base}#{next(_INSTANCE_COUNTER)}"
        self.log = InstanceLog()
        self.warnings = 0  # fmi2Warning / fmi3Warning returns of doStep
        self.fmi_major = archive.fmi_major
        md = archive.model_description
        self._initialized = False
        self._failed = False  # an FMI call returned Error/Fatal: terminate is skipped
        self._freed = False
        # FMI 3 only: what was set before initialization (an array's other elements, for a
        # partial set while fmi3Get is not allowed yet: _values_readable is false until
        # enterInitializationMode).
        self._set_before_init: dict[int, list] = {}
        self._values_readable = False
        if self.fmi_major == 3:
            self._init_fmi3(md, logging_on)
            return
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(archive.unzip_dir),
            modelIdentifier=archive.model_identifier,
            instanceName=self.name,
        )
        _LOG_SINKS[self.name.encode("utf-8")] = self.log
        self._callbacks = _make_callbacks()
        try:
            self.slave.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        except Exception as e:  # fmpy raises a plain Exception when fmi2Instantiate returns NULL
            _LOG_SINKS.pop(self.name.encode("utf-8"), None)
            self._freed = True
            raise self.call_error(e, 0, "fmi2Instantiate") from None

    def _init_fmi3(self, md, logging_on: bool) -> None:
        """fmi3InstantiateCoSimulation through fmpy's FMU3Slave (no event mode, no early return:
        our FMUs have neither), the instantiationToken passed as fmpy's ``guid``. FMI 3 passes
        the logger the message already formatted and no instance name, so each instance has
        its own callback, writing into its own log."""
        log = self.log

        def log_message(_env, status, category, message) -> None:
            log.add(LogRecord(status, (category or b"").decode("utf-8", "replace"),
                              (message or b"").decode("utf-8", "replace")))

        self.slave = FMU3Slave(
            guid=md.guid,  # fmpy keeps the instantiationToken in ``guid``
            unzipDirectory=str(self.archive.unzip_dir),
            modelIdentifier=self.archive.model_identifier,
            instanceName=self.name,
        )
        self._event_handling_needed = fmi3Boolean()
        self._terminate_simulation = fmi3Boolean()
        self._early_return = fmi3Boolean()
        self._last_successful_time = fmi3Float64()
        self._step_outs = tuple(
            ctypes.byref(x)
            for x in (self._event_handling_needed, self._terminate_simulation, self._early_return, self._last_successful_time)
        )
        try:
            self.slave.instantiate(loggingOn=logging_on, logMessage=log_message)
        except Exception as e:  # fmpy raises a plain Exception when the instantiation returns NULL
            self._freed = True
            raise self.call_error(e, 0, "fmi3InstantiateCoSimulation") from None

    # ---- errors -----------------------------------------------------------------------------

    def call_error(self, error: Exception, total_before: int | None = None, function: str | None = None) -> FmuCallError:
        """The :class:`FmuCallError` for ``error`` raised by an FMI call, with the records the
        FMU logged since the log held ``total_before`` records. Without ``total_before`` (the
        per-step calls do not count, to stay cheap) or when the call logged nothing: the last
        Error/Fatal records, else the last few records. Marks the instance as failed."""
        self._failed = True
        function = function or getattr(error, "function", "") or "FMI call"
        status = getattr(error, "status", 3)
        records = self.log.since(total_before) if total_before is not None else []
        if not records:
            recent = list(self.log.recent)
            records = [r for r in recent if r.status >= 3][-5:] or recent[-5:]
        lines = [str(r) for r in records]
        label = STATUS_LABELS[status] if isinstance(status, int) and 0 <= status < len(STATUS_LABELS) else "?"
        message = f"{self.archive.model_identifier} (instance {self.name}): {function} failed with status {status} ({label})"
        message += "; the FMU logged: " + " | ".join(lines) if lines else "; the FMU logged nothing"
        return FmuCallError(message, function=function, status=status, instance=self.name, log=lines)

    def _call(self, method, *args, **kwargs):
        """``method(*args, **kwargs)`` (an fmpy FMU2Slave method); an FMI error becomes an
        :class:`FmuCallError` with the FMU's log lines."""
        total = self.log.count()
        try:
            return method(*args, **kwargs)
        except FMICallException as e:
            raise self.call_error(e, total) from None

    # ---- life cycle -------------------------------------------------------------------------

    def initialize(
        self, parameters: Mapping[str, object] | None = None, start_time: float = 0.0, set_before_init: bool = False
    ) -> None:
        """setupExperiment, enterInitializationMode, set ``parameters``, exitInitializationMode
        (FMI 3: enterInitializationMode(startTime), set, exitInitializationMode).

        ``set_before_init``: set ``parameters`` before enterInitializationMode instead (after
        setupExperiment in FMI 2), as fmpy.ssp does. Raises :class:`PlatformError` (an
        :class:`FmuCallError` carrying the FMU's messages when the FMU refuses a value; a
        :class:`ParameterError` for an unknown name or a value of the wrong type)."""
        if self.fmi_major == 2:
            self._call(self.slave.setupExperiment, startTime=start_time)
        if parameters and set_before_init:
            self.set(parameters)
        if self.fmi_major == 2:
            self._call(self.slave.enterInitializationMode)
        else:
            self._call(self.slave.enterInitializationMode, startTime=start_time)
        self._values_readable = True
        if parameters and not set_before_init:
            self.set(parameters)
        self._call(self.slave.exitInitializationMode)
        self._initialized = True

    def reset(self) -> None:
        """fmi2Reset: back to the state right after instantiation (initialize again after it)."""
        self._call(self.slave.reset)
        self._initialized = False
        self._values_readable = False
        self._set_before_init.clear()
        self._failed = False

    def terminate(self) -> None:
        if self._initialized:
            self._initialized = False
            if not self._failed:  # after Error/Fatal the FMU may refuse it; free directly
                self._call(self.slave.terminate)

    def free(self) -> None:
        if self._freed:
            return
        self._freed = True
        try:
            self.terminate()
        finally:
            self.slave.freeInstance()
            if self.fmi_major == 2:
                _LOG_SINKS.pop(self.name.encode("utf-8"), None)

    close = free

    def __enter__(self) -> "FmuInstance":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.free()
            return
        try:  # an exception is on its way: do not let a failing terminate replace it
            self.free()
        except Exception:  # noqa: BLE001
            pass

    # ---- values by name ---------------------------------------------------------------------

    def set(self, values: Mapping[str, object]) -> None:
        """Sets variables by name, dispatching on their declared type.

        An unknown name or a value that is not of the variable's type (a string for a Real,
        2.5 for an Integer, …) raises :class:`ParameterError` before anything is set; the
        FMU's own checks (ranges, finiteness) come back as :class:`FmuCallError` with its
        messages, from this call or from exitInitializationMode."""
        if self.fmi_major == 3:
            self._set_fmi3(values)
            return
        groups: dict[str, tuple[list[int], list]] = {}
        for name, value in values.items():
            var = self.archive.variable(name)
            kind = "Integer" if var.type == "Enumeration" else var.type
            vrs, vals = groups.setdefault(kind, ([], []))
            vrs.append(var.valueReference)
            vals.append(_convert(self.archive.model_identifier, name, kind, value))
        for kind, (vrs, vals) in groups.items():
            if kind == "Real":
                self._call(self.slave.setReal, vrs, vals)
            elif kind == "Integer":
                self._call(self.slave.setInteger, vrs, vals)
            elif kind == "Boolean":
                self._call(self.slave.setBoolean, vrs, [fmi2True if v else fmi2False for v in vals])
            else:
                self._call(self.slave.setString, vrs, vals)

    def _set_fmi3(self, values: Mapping[str, object]) -> None:
        """FMI 3 :meth:`set`: by FMI 3 type, every array written whole (its other elements as
        they are: read from the FMU once it is initializing, else as set before, else its
        start values)."""
        model = self.archive.model_identifier
        groups: dict[str, dict[int, list]] = {}  # FMI 3 type -> vr -> the array's values
        for name, value in values.items():
            e = self.archive.variable(name)
            kind = "Integer" if e.type == "Enumeration" else e.type
            if kind not in ("Real", "Integer", "Boolean", "String"):
                raise ParameterError(f"{model}: cannot set {name!r}, a variable of type {e.fmi3_type}")
            converted = _convert(model, name, kind, value)
            arrays = groups.setdefault(e.fmi3_type, {})
            if e.valueReference not in arrays:
                arrays[e.valueReference] = self._current_array(e)
            arrays[e.valueReference][e.index] = converted
        for fmi3_type, arrays in groups.items():
            setter = getattr(self.slave, "set" + _FMI3_ACCESSOR.get(fmi3_type, fmi3_type))
            vrs = list(arrays)
            self._call(setter, vrs, [v for vr in vrs for v in arrays[vr]])
            if not self._values_readable:
                self._set_before_init.update({vr: list(arrays[vr]) for vr in vrs})

    def _current_array(self, element) -> list:
        """The values of ``element``'s whole FMI 3 variable, before a set changes some of them."""
        if element.length == 1:
            return [None]
        if self._values_readable:
            getter = getattr(self.slave, "get" + _FMI3_ACCESSOR.get(element.fmi3_type, element.fmi3_type))
            return list(self._call(getter, [element.valueReference], nValues=element.length))
        if element.valueReference in self._set_before_init:
            return list(self._set_before_init[element.valueReference])
        starts = [self.archive.variable(n) for n in self.archive.names() if self.archive.variable(n).valueReference == element.valueReference]
        if any(s.start is None for s in starts):
            raise ParameterError(f"{self.archive.model_identifier}: cannot set {element.name!r} alone before "
                                 "initialization: its array has no start values; set every element")
        return [_fmi3_python_value(s.fmi3_type, s.start) for s in starts]

    def _get_fmi3(self, names: Sequence[str]) -> dict[str, object]:
        elements = [self.archive.variable(n) for n in names]
        by_type: dict[str, list] = {}
        for e in elements:
            by_type.setdefault(e.fmi3_type, []).append(e)
        values = {}
        for fmi3_type, group in by_type.items():
            lay = fmi3_view.layout(group)
            getter = getattr(self.slave, "get" + _FMI3_ACCESSOR.get(fmi3_type, fmi3_type))
            got = self._call(getter, list(lay.vrs), nValues=lay.n_values)
            for e, pos in zip(group, lay.positions):
                v = got[pos]
                values[e.name] = bool(v) if e.type == "Boolean" else float(v) if e.type == "Real" else v
        return {n: values[n] for n in names}

    def get(self, names: Sequence[str]) -> dict[str, object]:
        """Gets variables by name, dispatching on their declared type."""
        if self.fmi_major == 3:
            return self._get_fmi3(names)
        out = {}
        for name in names:
            var = self.archive.variable(name)
            vr = [var.valueReference]
            if var.type == "Real":
                out[name] = self._call(self.slave.getReal, vr)[0]
            elif var.type in ("Integer", "Enumeration"):
                out[name] = self._call(self.slave.getInteger, vr)[0]
            elif var.type == "Boolean":
                out[name] = bool(self._call(self.slave.getBoolean, vr)[0])
            else:
                out[name] = self._call(self.slave.getString, vr)[0]
        return out

    def get_real(self, names: Sequence[str]) -> np.ndarray:
        if self.fmi_major == 3:
            return self.real_reader(names)().copy()
        return np.array(self._call(self.slave.getReal, self.archive.vrs(names)), dtype=np.float64)

    def set_real(self, names: Sequence[str], values) -> None:
        if self.fmi_major == 3:
            self.real_writer(names)([float(v) for v in values])
            return
        self._call(self.slave.setReal, self.archive.vrs(names), [float(v) for v in values])

    def real_reader(self, names: Sequence[str]) -> RealReader | Float64Reader:
        """A reader of the Real (FMI 3: Float64) variables ``names`` into a reused buffer."""
        return RealReader(self, names) if self.fmi_major == 2 else Float64Reader(self, names)

    def real_writer(self, names: Sequence[str]) -> RealWriter | Float64Writer:
        """A writer of the Real (FMI 3: Float64) variables ``names`` from a reused buffer."""
        return RealWriter(self, names) if self.fmi_major == 2 else Float64Writer(self, names)

    # ---- stepping ---------------------------------------------------------------------------

    def do_step(self, t: float, h: float, no_set_state_prior: bool = True) -> int:
        """fmi2DoStep / fmi3DoStep; returns the status (OK or Warning; worse raises
        :class:`FmuCallError`). FMI 3's out-arguments are :meth:`last_step`."""
        try:
            if self.fmi_major == 2:
                status = self.slave.fmi2DoStep(
                    self.slave.component, t, h, fmi2True if no_set_state_prior else fmi2False
                )
            else:
                status = self.slave.fmi3DoStep(self.slave.component, t, h, bool(no_set_state_prior), *self._step_outs)
        except FMICallException as e:
            raise self.call_error(e) from None
        if status == fmi2Warning:
            self.warnings += 1
        return status

    def last_step(self) -> dict[str, object]:
        """FMI 3: what the last fmi3DoStep reported (eventHandlingNeeded, terminateSimulation,
        earlyReturn, lastSuccessfulTime)."""
        if self.fmi_major != 3:
            raise ParameterError("last_step is FMI 3's fmi3DoStep out-arguments; this is an FMI 2 FMU")
        return {
            "eventHandlingNeeded": bool(self._event_handling_needed.value),
            "terminateSimulation": bool(self._terminate_simulation.value),
            "earlyReturn": bool(self._early_return.value),
            "lastSuccessfulTime": float(self._last_successful_time.value),
        }

    # ---- FMU state --------------------------------------------------------------------------

    def get_state(self):
        return self._call(self.slave.getFMUstate if self.fmi_major == 2 else self.slave.getFMUState)

    def set_state(self, state) -> None:
        self._call(self.slave.setFMUstate if self.fmi_major == 2 else self.slave.setFMUState, state)

    def free_state(self, state) -> None:
        self._call(self.slave.freeFMUstate if self.fmi_major == 2 else self.slave.freeFMUState, state)

    def serialize_state(self, state) -> bytes:
        return self._call(self.slave.serializeFMUstate if self.fmi_major == 2 else self.slave.serializeFMUState, state)

    def deserialize_state(self, data: bytes):
        """A new FMU state from bytes (apply it with :meth:`set_state`, free it afterwards)."""
        return self._call(self.slave.deSerializeFMUstate if self.fmi_major == 2 else self.slave.deserializeFMUState, data)

    def __repr__(self) -> str:
        return f"FmuInstance({self.name!r})"


def _convert(model: str, name: str, kind: str, value):
    """``value`` as the Python value of an FMI ``kind``; :class:`ParameterError` if it is not one."""
    if kind == "Real":
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            return float(value)
    elif kind == "Integer":
        if isinstance(value, numbers.Integral) and not isinstance(value, bool):
            return int(value)
        if isinstance(value, numbers.Real) and float(value).is_integer():
            return int(value)
    elif kind == "Boolean":
        if isinstance(value, (bool, np.bool_)) or (isinstance(value, numbers.Integral) and value in (0, 1)):
            return bool(value)
    elif kind == "String":
        if isinstance(value, str):
            return value
    else:
        raise ParameterError(f"{model}: cannot set {name!r}, a variable of type {kind}")
    raise ParameterError(f"{model}: {name} is a{'n' if kind[0] in 'AEIOU' else ''} {kind}; cannot set it to {value!r}")


def open_pair(
    plant: FmuArchive,
    controller: FmuArchive,
    plant_parameters: Mapping[str, object] | None = None,
    controller_parameters: Mapping[str, object] | None = None,
    tag: str = "",
    initialize: bool = True,
) -> tuple[FmuInstance, FmuInstance]:
    """Instantiates (and by default initializes) one plant and one controller."""
    p = plant.instantiate(f"plant{tag}")
    try:
        c = controller.instantiate(f"controller{tag}")
    except Exception:
        p.free()
        raise
    if initialize:
        try:
            p.initialize(plant_parameters)
            c.initialize(controller_parameters)
        except Exception:
            p.free()
            c.free()
            raise
    return p, c


_ARCHIVES: dict[tuple[str, int, int], FmuArchive] = {}


def load_fmu(path: str | Path, fmi_version: int | str | None = None) -> FmuArchive:
    """The archive for ``path``, read and extracted once per process (re-read if the file changes).

    ``fmi_version`` (2 or 3): :class:`FmuNotFoundError` unless the file is of that standard
    (``None``: FMI 2.0 or 3.0, whichever it is)."""
    wanted = check_fmi_version(fmi_version)
    resolved = Path(path).resolve()
    if not resolved.is_file():
        raise FmuNotFoundError(f"FMU not found: {resolved}")
    stat = resolved.stat()
    key = (str(resolved), stat.st_mtime_ns, stat.st_size)
    archive = _ARCHIVES.get(key)
    if archive is None:
        archive = _ARCHIVES[key] = FmuArchive(resolved)
    if wanted is not None and archive.fmi_major != wanted:
        raise FmuNotFoundError(f"{resolved} is an FMI {archive.model_description.fmiVersion} FMU, not FMI {wanted}.0 as asked")
    return archive


#: Where fmu-build puts the FMI 3 FMUs, relative to the FMI 2 ones (issue 19): dist/fmi3/.
FMI3_SUBDIR = "fmi3"


def standard_dir(fmu_dir: str | Path, fmi_version: int | str | None) -> Path:
    """The folder of the FMUs of ``fmi_version`` given the FMI 2 folder ``fmu_dir`` (``dist``):
    ``fmu_dir`` itself for FMI 2 (or ``None``), ``fmu_dir/fmi3`` for FMI 3 (the same file names)."""
    return Path(fmu_dir) / FMI3_SUBDIR if check_fmi_version(fmi_version) == 3 else Path(fmu_dir)


@atexit.register
def _remove_extracted_archives() -> None:
    """The extracted directories are temporary; by exit every instance has been freed."""
    for archive in _ARCHIVES.values():
        archive.cleanup()
