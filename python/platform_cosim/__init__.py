"""Python side of the pneumatic-platform FMUs: an fmpy co-simulation master for the
``PneumaticPlatform`` and ``CascadeController`` FMUs (and ``MotionSystem``, both in one), the
metrics of docs/specification.md §6 for the paper's runs and for your own references, and the
paper's figures. Run ``python -m platform_cosim --help``.

    from platform_cosim import load_fmu, simulate, compute_metrics, PlatformError
    plant = load_fmu("dist/PneumaticPlatform.fmu")
    controller = load_fmu("dist/CascadeController.fmu")
    traj = simulate(plant, controller, reference=lambda t: (0.0, 0.0, 0.02 if t >= 1 else 0.0),
                    mode="cascade_ff", stop_time=4.0)
    print(compute_metrics(traj))

Every failure raises :class:`PlatformError`; when an FMU refused, its message carries the
FMU's own log lines.
"""

from .errors import PlatformError
from .fmu import FmuArchive, FmuInstance, load_fmu, open_pair
from .master import COLUMNS, CSV_HEADER, ClosedLoop, Trajectory, simulate
from .metrics import compute_metrics, metric_windows, minimum_results, step_responses
from .motion_system import simulate_motion_system
from .references import (
    MODES,
    RUNS,
    Run,
    TableReference,
    pulse_reference,
    read_reference_csv,
    sine_reference,
)

__all__ = [
    "PlatformError",
    "FmuArchive", "FmuInstance", "load_fmu", "open_pair",
    "COLUMNS", "CSV_HEADER", "ClosedLoop", "Trajectory", "simulate",
    "simulate_motion_system",
    "compute_metrics", "metric_windows", "minimum_results", "step_responses",
    "MODES", "RUNS", "Run", "TableReference", "pulse_reference", "read_reference_csv", "sine_reference",
]  # fmt: skip
