"""The bound of motion cueing (issue 22, item 1): the reference that minimises the driver's
summed perceived error over a whole drive with perfect knowledge of the future, within the
platform's workspace, verified through MotionSystem.fmu: what the platform could give, beside
which every cueing algorithm is judged (docs/cueing-bound.md).

    from platform_cosim.cueing.optimal import optimal_cueing, read_vehicle_csv
    bound = optimal_cueing(read_vehicle_csv("tests/data/vehicle_cues/bump.csv"), "dist/MotionSystem.fmu")
    bound.ratio, bound.verified.per_axis(), bound.verified.safety

- :mod:`.plant_runs`: MotionSystem.fmu at 1 ms through fmpy;
- :mod:`.spline`: references as cubic B-splines (10 ms control points, 1 ms samples);
- :mod:`.identify`: MotionSystem as an ERA model, cached by content;
- :mod:`.problem`: the convex program (cvxpy, Clarabel);
- :mod:`.verify`: an optimum through the FMU, scored with the product's metric;
- :mod:`.bound`: solve, verify, re-linearise, until the verified figure settles;
- :mod:`.store`, :mod:`.drives`, :mod:`.plots`, :mod:`.cli`: records and cache, drives, figure,
  ``platform-cosim cueing --optimal``.
"""

from .bound import Bound, optimal_cueing
from .drives import manoeuvre_cues, read_vehicle_csv
from .identify import LinearModel, identify

__all__ = ["Bound", "optimal_cueing", "manoeuvre_cues", "read_vehicle_csv", "LinearModel", "identify"]
