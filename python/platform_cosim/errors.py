"""The package's one exception type.

Every failure the package reports to its user — an FMU that rejects a parameter, a
reference that is not finite, a CSV that does not parse, an unknown parameter name, a
failing `platform` CLI — raises `PlatformError` (or a subclass), so a caller needs to
catch exactly one type.
"""

from fmpy.fmi1 import FMICallException


class PlatformError(RuntimeError):
    """The one exception type of the package.

    When the failure comes from an FMU, the message carries the FMU's own log lines (what
    the FMU reported through its logger callback before the failing call), not only the
    FMI status code, so the user sees *why* the FMU refused: e.g. for stroke = -1 the
    message of fmi2SetReal, "variable stroke (value reference 18) cannot be set to -1: the
    value is below min = 0"; for stroke = 0 that of fmi2ExitInitializationMode, "invalid
    parameter stroke = 0: must be finite and > 0".
    """


class FmuCallError(PlatformError, FMICallException):
    """An FMI call returned Error or Fatal (or Discard, which fmpy also raises on).

    ``function`` is the FMI function, ``status`` its return value, ``instance`` the instance
    name, ``log`` the instance's log lines (as strings) from that call; the message contains
    all of them. It is also an ``fmpy`` ``FMICallException``, so code that catches that one
    (e.g. to ignore a Discard) keeps working.
    """

    def __init__(self, message: str, function: str = "", status: int = 3, instance: str = "", log=()):
        Exception.__init__(self, message)
        self.function = function
        self.status = status
        self.instance = instance
        self.log = tuple(log)


class FmuNotFoundError(PlatformError, FileNotFoundError):
    """An FMU file (or the Rust CLI) does not exist, or is not an FMI 2.0 Co-Simulation FMU."""


class ParameterError(PlatformError, ValueError):
    """A parameter the FMU does not have, or a value of the wrong type for it."""


class ReferenceInputError(PlatformError, ValueError):
    """A reference (run name, callable or CSV file) that cannot be used: unknown run, a
    malformed CSV, a value that is not finite, a callable without a stop time."""


class ArgumentError(PlatformError, ValueError):
    """An argument of the Python API out of its range (a step size ≤ 0, a stop time that is
    not finite, …)."""


class UnknownVariableError(ParameterError, KeyError):
    """A variable name the FMU does not declare."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class CsvFormatError(PlatformError, ValueError):
    """A trajectory CSV whose header or rows are not the expected ones."""
