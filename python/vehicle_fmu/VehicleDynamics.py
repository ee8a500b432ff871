"""pythonfmu slave: the ``VehicleDynamics`` FMU (FMI 2.0 Co-Simulation).

No inputs: a scripted driver drives the commonroad ``mb`` model through the manoeuvre chosen
by the Integer parameter ``manoeuvre`` (0 constant speed, 1 braking, 2 ISO 3888-1 double lane
change, 3 ISO 7401 step steer, 4 road bump). Outputs: specific force and angular velocity at
the driver's head (ISO 8855 vehicle axes), and diagnostics. See :mod:`vehicle_fmu.model`.

The build (``python -m vehicle_fmu.build``) puts this file at the FMU's ``resources/`` root,
the ``vehicle_fmu`` package beside it, and ``calibration.json`` (the step-steer amplitude for
4 m/s², and the settled initial state for the default parameters) in ``resources/``.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.default_experiment import DefaultExperiment

try:  # the package beside this file inside the FMU (resources/vehicle_fmu)
    from vehicle_fmu import model
except ImportError:  # pragma: no cover - built from another layout
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from vehicle_fmu import model

#: Parameters: name -> (attribute of model.Parameters, unit, description).
REAL_PARAMETERS = {
    "speed": ("m/s", "Initial and cruise speed (80 km/h, docs/specification.md §9)"),
    "head_x": ("m", "Driver's head relative to the sprung mass's CG, x forward (ISO body axes)"),
    "head_y": ("m", "Driver's head relative to the CG, y left (ISO body axes)"),
    "head_z": ("m", "Driver's head relative to the CG, z up (ISO body axes)"),
    "step_steer_angle": ("rad", "ISO 7401 step-steer amplitude, road wheels, positive left "
                                "(default: found at build time for 4 m/s^2 steady lateral acceleration)"),
    "brake_deceleration": ("m/s2", "Braking manoeuvre's deceleration (0.3 g)"),
    "bump_amplitude": ("m/s2", "Road bump: peak of the vertical specific force added at the head"),
    "bump_half_period": ("s", "Road bump: duration of each half (+ then -)"),
    "manoeuvre_start": ("s", "Start of braking, step steer and bump; the lane-change course starts 5 m after v * manoeuvre_start"),
    "camber_sign_width": ("rad", "Width of the tanh replacing sign(camber) in the tyre model (0: the package's sign)"),
    "internal_step": ("s", "Fixed RK4 step of the mb model (any communication step is reached exactly)"),
}


class VehicleDynamics(Fmi2Slave):
    author = "SIMPRO motion-platform project"
    description = ("commonroad-vehicle-models 3.0.2 multibody model (mb, BMW 320i) with a scripted driver: "
                   "specific force and angular velocity at the driver's head, ISO 8855 axes")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=12.0, step_size=0.01)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        calibration = self._read_calibration()
        defaults = model.Parameters()
        self.manoeuvre = 0
        for name in REAL_PARAMETERS:
            setattr(self, name, float(getattr(defaults, name)))
        self.step_steer_angle = float(calibration.get("step_steer_angle", 0.0))
        self._settled = calibration.get("settled")  # {"key": [...], "state": [...]}
        self.register_variable(Integer(
            "manoeuvre", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
            description="0 constant speed, 1 braking -0.3 g, 2 ISO 3888-1 double lane change, "
                        "3 ISO 7401 step steer, 4 road bump"))
        for name, (_unit, doc) in REAL_PARAMETERS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed, description=doc))
        for name in model.OUTPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output,
                                        variability=Fmi2Variability.continuous,
                                        description=model.OUTPUT_DOC[name][1]))
        self.f_z = model.G
        self._sim = None

    def _read_calibration(self) -> dict:
        if self.resources:
            path = Path(self.resources) / "calibration.json"
            if path.is_file():
                return json.loads(path.read_text())
        return {}

    def _parameters(self) -> model.Parameters:
        values = {name: float(getattr(self, name)) for name in REAL_PARAMETERS}
        return model.Parameters(manoeuvre=int(self.manoeuvre), **values)

    def exit_initialization_mode(self):
        p = self._parameters()
        for name in REAL_PARAMETERS:
            if not math.isfinite(getattr(p, name)):
                raise ValueError(f"parameter {name} must be finite")
        settled = None
        if self._settled and self._settled.get("key") == settle_key(p):
            settled = self._settled["state"]
        self._sim = model.VehicleSimulation(p, settled)
        self._publish()

    def _publish(self) -> None:
        for name, value in self._sim.outputs().items():
            setattr(self, name, value)

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self._sim is None:
            raise RuntimeError("doStep before initialization")
        self._sim.advance_to(current_time + step_size)
        self._publish()
        return True


def settle_key(p: model.Parameters) -> list[float]:
    """What the settled initial state depends on (a cached state is used only if it matches)."""
    return [float(p.speed), float(p.camber_sign_width), float(p.internal_step), float(p.settle_time), float(model.VEHICLE_ID)]
