"""A thin layer over fmpy's ``FMU2Slave``: one extracted archive, many named instances.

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

from ..errors import FmuCallError, FmuNotFoundError, ParameterError, UnknownVariableError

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


class FmuArchive:
    """An FMU file, its model description and its extracted directory."""

    def __init__(self, path: str | Path):
        self.path = Path(path).resolve()
        if not self.path.is_file():
            raise FmuNotFoundError(f"FMU not found: {self.path}")
        try:
            self.model_description = read_model_description(str(self.path))
        except Exception as e:  # a zip without modelDescription.xml, a broken XML, not a zip
            raise FmuNotFoundError(f"{self.path} is not a readable FMU: {e}") from e
        if self.model_description.fmiVersion != "2.0" or self.model_description.coSimulation is None:
            raise FmuNotFoundError(f"{self.path} is not an FMI 2.0 Co-Simulation FMU")
        self.model_identifier = self.model_description.coSimulation.modelIdentifier
        self.variables = {v.name: v for v in self.model_description.modelVariables}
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
        return self.variable(name).valueReference

    def vrs(self, names: Iterable[str]) -> list[int]:
        return [self.vr(n) for n in names]

    def names(self, causality: str | None = None) -> list[str]:
        return [
            v.name
            for v in self.model_description.modelVariables
            if causality is None or v.causality == causality
        ]

    def instantiate(self, instance_name: str | None = None, logging_on: bool = False) -> "FmuInstance":
        return FmuInstance(self, instance_name, logging_on=logging_on)

    def cleanup(self) -> None:
        """Removes the extracted directory (only once no instance of it is alive)."""
        shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __repr__(self) -> str:
        return f"FmuArchive({str(self.path)!r})"


class RealReader:
    """Reads a fixed list of Real variables into a reused buffer (no per-call allocation)."""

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
    """Writes a fixed list of Real variables from a reused buffer."""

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


class FmuInstance:
    """One instance of an FMU. Use as a context manager: leaving it terminates and frees."""

    def __init__(self, archive: FmuArchive, instance_name: str | None = None, logging_on: bool = False):
        self.archive = archive
        base = instance_name or archive.model_identifier
        # Log dispatch is by name, so names must be unique within the process.
        self.name = f"{base}#{next(_INSTANCE_COUNTER)}"
        self.log = InstanceLog()
        self.warnings = 0  # fmi2Warning returns of doStep
        md = archive.model_description
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(archive.unzip_dir),
            modelIdentifier=archive.model_identifier,
            instanceName=self.name,
        )
        _LOG_SINKS[self.name.encode("utf-8")] = self.log
        self._callbacks = _make_callbacks()
        self._initialized = False
        self._failed = False  # an FMI call returned Error/Fatal: terminate is skipped
        self._freed = False
        try:
            self.slave.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        except Exception as e:  # fmpy raises a plain Exception when fmi2Instantiate returns NULL
            _LOG_SINKS.pop(self.name.encode("utf-8"), None)
            self._freed = True
            raise self.call_error(e, 0, "fmi2Instantiate") from None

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

    def initialize(self, parameters: Mapping[str, object] | None = None, start_time: float = 0.0) -> None:
        """setupExperiment, enterInitializationMode, set ``parameters``, exitInitializationMode.

        Raises :class:`PlatformError` (an :class:`FmuCallError` carrying the FMU's messages
        when the FMU refuses a value; a :class:`ParameterError` for an unknown name or a value
        of the wrong type)."""
        self._call(self.slave.setupExperiment, startTime=start_time)
        self._call(self.slave.enterInitializationMode)
        if parameters:
            self.set(parameters)
        self._call(self.slave.exitInitializationMode)
        self._initialized = True

    def reset(self) -> None:
        """fmi2Reset: back to the state right after instantiation (initialize again after it)."""
        self._call(self.slave.reset)
        self._initialized = False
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

    def get(self, names: Sequence[str]) -> dict[str, object]:
        """Gets variables by name, dispatching on their declared type."""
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
        return np.array(self._call(self.slave.getReal, self.archive.vrs(names)), dtype=np.float64)

    def set_real(self, names: Sequence[str], values) -> None:
        self._call(self.slave.setReal, self.archive.vrs(names), [float(v) for v in values])

    def real_reader(self, names: Sequence[str]) -> RealReader:
        return RealReader(self, names)

    def real_writer(self, names: Sequence[str]) -> RealWriter:
        return RealWriter(self, names)

    # ---- stepping ---------------------------------------------------------------------------

    def do_step(self, t: float, h: float, no_set_state_prior: bool = True) -> int:
        """fmi2DoStep; returns the status (OK or Warning; worse raises :class:`FmuCallError`)."""
        try:
            status = self.slave.fmi2DoStep(
                self.slave.component, t, h, fmi2True if no_set_state_prior else fmi2False
            )
        except FMICallException as e:
            raise self.call_error(e) from None
        if status == fmi2Warning:
            self.warnings += 1
        return status

    # ---- FMU state --------------------------------------------------------------------------

    def get_state(self):
        return self._call(self.slave.getFMUstate)

    def set_state(self, state) -> None:
        self._call(self.slave.setFMUstate, state)

    def free_state(self, state) -> None:
        self._call(self.slave.freeFMUstate, state)

    def serialize_state(self, state) -> bytes:
        return self._call(self.slave.serializeFMUstate, state)

    def deserialize_state(self, data: bytes):
        """A new FMU state from bytes (apply it with :meth:`set_state`, free it afterwards)."""
        return self._call(self.slave.deSerializeFMUstate, data)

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


def load_fmu(path: str | Path) -> FmuArchive:
    """The archive for ``path``, read and extracted once per process (re-read if the file changes)."""
    resolved = Path(path).resolve()
    if not resolved.is_file():
        raise FmuNotFoundError(f"FMU not found: {resolved}")
    stat = resolved.stat()
    key = (str(resolved), stat.st_mtime_ns, stat.st_size)
    archive = _ARCHIVES.get(key)
    if archive is None:
        archive = _ARCHIVES[key] = FmuArchive(resolved)
    return archive


@atexit.register
def _remove_extracted_archives() -> None:
    """The extracted directories are temporary; by exit every instance has been freed."""
    for archive in _ARCHIVES.values():
        archive.cleanup()
