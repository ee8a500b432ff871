"""The bound: the best any cueing could do on a drive, verified through MotionSystem.

:func:`optimal_cueing` solves the convex program (:mod:`.problem`) linearised at home (the
small-angle head cues, the identified model as it is), verifies its optimum through the FMU
(:mod:`.verify`), and refines: it linearises the exact head cues around the FMU's own motion
and adds what the FMU did beyond the model (pose and stroke residuals), solves again, verifies
again, until the verified figure settles (changes by less than :data:`CONVERGED`) or gets
worse. The result is the best *verified* safe
optimum, with the program's prediction beside it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import metrics as cm
from .identify import LinearModel, identify
from .problem import Linearisation, solve
from .verify import Verified, verify

REFINEMENTS = 4
#: Stop refining once the verified summed error improves by less than this share.
CONVERGED = 0.003


@dataclass
class Bound:
    """The verified optimum of one drive."""

    name: str
    verified: Verified
    predicted_summed_error: float
    control_points: np.ndarray
    history: list = field(default_factory=list)  # per pass: predicted, verified ratio, safe, solve s
    model_fit: dict = field(default_factory=dict)
    wall_time: float = 0.0

    @property
    def ratio(self) -> float:
        return self.verified.ratio

    @property
    def predicted_ratio(self) -> float:
        return self.predicted_summed_error / self.verified.no_motion_summed_error

    @property
    def safe(self) -> bool:
        s = self.verified.safety
        return s["stroke_margin_violations"] == 0 and s["speed_violations"] == 0 and s["end_stop_contacts"] == 0

    def summary(self) -> dict:
        """JSON-ready: the ratio, per axis RMS / correlation, the safety, the passes."""
        return {"name": self.name, "ratio": self.ratio, "predicted_ratio": self.predicted_ratio,
                "summed_error": self.verified.summed_error, "no_motion_summed_error": self.verified.no_motion_summed_error,
                "axes": self.verified.per_axis(), "safety": self.verified.safety, "safe": self.safe,
                "passes": self.history, "model_fit": self.model_fit, "wall_time": self.wall_time}


def _safe(v: Verified) -> bool:
    s = v.safety
    return s["stroke_margin_violations"] == 0 and s["speed_violations"] == 0 and s["end_stop_contacts"] == 0


def optimal_cueing(vehicle: dict, fmu: str | Path, head_height: float = 0.6, name: str = "drive",
                   model: LinearModel | None = None, objective: str = "rms", refinements: int = REFINEMENTS,
                   cache_dir: str | Path | None = None, progress=None, log=print) -> Bound:
    """The bound for ``vehicle`` (cue arrays every 10 ms from t = 0, the platform at home
    then: names of :data:`platform_cosim.cueing.metrics.ALL_CUES`) on MotionSystem ``fmu``.

    ``progress(done, total, text)`` is called after each pass (a progress bar)."""
    t0 = time.perf_counter()
    model = model if model is not None else identify(fmu, cache_dir=cache_dir, log=log)
    n = len(np.asarray(vehicle["f_x"]))
    vehicle = {a: np.asarray(vehicle[a], dtype=np.float64)[:n] for a in cm.ALL_CUES if a in vehicle}
    lin = Linearisation.at_home(n)
    best: tuple[Verified, float, np.ndarray] | None = None
    history = []
    last = None
    for k in range(refinements + 1):
        sol = solve(model, vehicle, head_height, lin, objective=objective)
        ver = verify(fmu, sol.control_points, vehicle, head_height)
        predicted = sol.predicted_summed_error
        safe = _safe(ver)
        history.append({"pass": k, "predicted_ratio": predicted / ver.no_motion_summed_error, "verified_ratio": ver.ratio,
                        "safe": safe, "solve_time": sol.solve_time, "status": sol.status})
        if progress:
            progress(k + 1, refinements + 1, f"{name}: pass {k}, verified {ver.ratio:.3f}")
        if safe and (best is None or ver.summed_error < best[0].summed_error):
            best = (ver, predicted, sol.control_points)
        if last is not None and abs(last - ver.summed_error) < CONVERGED * last:
            break
        if last is not None and ver.summed_error > last:
            # worse than the pass it was linearised around: the re-linearisation is no
            # contraction here (measured on the bump: 0.058, then 0.071, 0.087, 0.116)
            break
        last = ver.summed_error
        # re-linearise around the FMU's own motion; the residual: what the FMU did beyond the model
        y = model.respond(sol.control_points)
        lin = Linearisation(ver.pose.copy(), ver.pose - y[:, :3], (ver.strokes - model.home_strokes) - y[:, 3:])
    if best is None:
        raise RuntimeError(f"{name}: no pass of the bound was safe through the FMU: {history}")
    ver, predicted, c = best
    return Bound(name, ver, predicted, c, history, model.fit, time.perf_counter() - t0)
