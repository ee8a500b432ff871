"""Python side of the pneumatic-platform FMUs: an fmpy co-simulation master for the
``PneumaticPlatform`` and ``CascadeController`` FMUs (and ``MotionSystem``, both in one), the
metrics of docs/specification.md §6 for the paper's runs and for your own references, and the
paper's figures. Run ``platform-cosim --help``.

    from platform_cosim import find_fmu, load_fmu, simulate, compute_metrics, PlatformError
    plant = load_fmu(find_fmu("PneumaticPlatform"))
    controller = load_fmu(find_fmu("CascadeController"))
    traj = simulate(plant, controller, reference=lambda t: (0.0, 0.0, 0.02 if t >= 1 else 0.0),
                    mode="cascade_ff", stop_time=4.0)
    print(compute_metrics(traj))

``find_fmu`` looks in the directory given, else ``$PLATFORM_COSIM_FMU_DIR``, else the
package's own FMUs, else ``./dist`` (:mod:`platform_cosim.fmu_files`). Every failure raises
:class:`PlatformError`; when an FMU refused, its message carries the FMU's own log lines.

The modules, by job: :mod:`platform_cosim.masters` (FMU access, the two-FMU loop, MotionSystem,
SSP and the external masters), :mod:`platform_cosim.experiments` (references, metrics, the
paper's runner and the studies), :mod:`platform_cosim.cueing` (the motion-cueing chain),
:mod:`platform_cosim.reports` (tables and figures), :mod:`platform_cosim.viewer` (the results
page and the 3-D view of a run, :func:`view`); :mod:`platform_cosim.cli` is the ``platform-cosim``
command.
"""

from .errors import (
    ArgumentError,
    CsvFormatError,
    FmuCallError,
    FmuNotFoundError,
    ParameterError,
    PlatformError,
    ReferenceInputError,
    UnknownVariableError,
)
from .experiments.metrics import compute_metrics, metric_windows, minimum_results, step_responses
from .experiments.references import (
    MODES,
    RUNS,
    Run,
    TableReference,
    pulse_reference,
    read_reference_csv,
    sine_reference,
)
from .fmu_files import FMU_DIR_ENV, find_fmu
from .masters.closed_loop import COLUMNS, CSV_HEADER, ClosedLoop, Trajectory, simulate
from .masters.fmu import FmuArchive, FmuInstance, load_fmu, open_pair
from .masters.motion_system import simulate_motion_system
from .version import __version__, fmu_versions
from .viewer import view

__all__ = [
    "PlatformError", "ArgumentError", "CsvFormatError", "FmuCallError", "FmuNotFoundError", "ParameterError",
    "ReferenceInputError", "UnknownVariableError",
    "find_fmu", "FMU_DIR_ENV", "fmu_versions",
    "FmuArchive", "FmuInstance", "load_fmu", "open_pair",
    "COLUMNS", "CSV_HEADER", "ClosedLoop", "Trajectory", "simulate",
    "simulate_motion_system", "view",
    "compute_metrics", "metric_windows", "minimum_results", "step_responses",
    "MODES", "RUNS", "Run", "TableReference", "pulse_reference", "read_reference_csv", "sine_reference",
]  # fmt: skip
