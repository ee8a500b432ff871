"""CMA-ES over the unit cube of the knobs, one generation at a time (the package ``cma``).

The search knows nothing of dask or of the crate: it asks ``evaluate_generation(points,
generation)`` for the objective of every point of a generation at once (the campaign runs
them as parallel tasks) and feeds the values back. Deterministic for a seed: the normal draws
come from a ``numpy.random.Generator`` of its own (``cma``'s ``randn`` option; its ``seed`` is
NaN, so the global ``numpy.random`` is neither seeded nor used), and the values come back in
the points' order whatever evaluated them; so one worker or two give the same search.

Why CMA-ES: a population method whose generation of ``popsize`` candidates is independent
work (the parallel part), derivative-free, at home on a dozen bounded, badly scaled and
correlated parameters with penalty kinks (what the washout's objective is), and with
well-tried stop rules.

Two things the washout's objective asks for (docs/cueing-tuning.md, "How the search was
chosen"). Its optimum lies on the bounds of several knobs (``omega_roll`` at its lower bound,
``k_omega`` at its upper) and on the edge of the guard's budget: so a candidate outside the
unit cube is evaluated where it is clipped to the cube, as the former Nelder–Mead search
did, and CMA-ES is told that value plus :data:`BOUND_PENALTY` times the squared distance
clipped away (half the candidates near a bound then sit exactly on it; ``cma``'s own
``BoundTransform`` never reaches a bound, which cost every candidate there). And, from a
start that is already an optimum, the best point so far is injected into every generation
(``inject_best``, the campaign's ``elitist``), which keeps the distribution near it when a
kink makes most of a generation worse than where it started; from a start far from one that
holds the search back, and is left off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

#: What a failed candidate (the crate refused it, the chain could not run) is charged: far
#: above any objective (the start's is about 0.64; the penalties of an end-stop contact on
#: every manoeuvre give 10) and finite, which CMA-ES's ranking needs.
FAILED_OBJECTIVE = 1e3
#: What a candidate outside the unit cube is charged per squared unit of distance clipped away:
#: enough to bring the distribution back, small beside the objective's own differences at a
#: distance of 1 % of a range (1e-5 against the 1e-3 the objective changes there).
BOUND_PENALTY = 0.1


@dataclass(frozen=True)
class StopRules:
    """When the search stops (the first that holds): ``generations`` generations done,
    ``evaluations`` candidates evaluated (a generation is not cut short: the last one may pass
    it by less than a population), or the objective flat to ``tolerance`` (``cma``'s
    ``tolfun``: the spread of the last generations' values below it)."""

    generations: int = 100
    evaluations: int = 1600
    tolerance: float = 1e-9


@dataclass
class Generation:
    """One generation's candidates (unit cube), their objective values, and the best so far."""

    number: int
    points: list[np.ndarray]
    values: list[float]
    sigma: float
    best_value: float
    best_point: np.ndarray


@dataclass
class SearchResult:
    best_point: np.ndarray
    best_value: float
    evaluations: int
    generations: list[Generation] = field(default_factory=list)
    stop: dict = field(default_factory=dict)


def cma_search(evaluate_generation: Callable[[list[np.ndarray], int], list[float]], x0: np.ndarray,
               f0: float, *, sigma: float, seed: int, stop: StopRules, popsize: int | None = None,
               inject_best: bool = True, first_generation: int = 1,
               on_generation: Callable[[Generation], None] | None = None) -> SearchResult:
    """CMA-ES from ``x0`` (whose objective ``f0`` is known: the best so far at the start) with
    step ``sigma`` in units of each knob's range, the best point so far injected into every
    generation if ``inject_best``; the best point evaluated and its value. Generations are
    numbered from ``first_generation``."""
    import cma

    rng = np.random.default_rng(seed)
    opts = {
        "seed": math.nan,  # "do nothing": no global numpy.random
        "randn": lambda *shape: rng.standard_normal(shape),
        "maxiter": stop.generations,
        "maxfevals": stop.evaluations,
        "tolfun": stop.tolerance,
        # An injected best repeats its value generation after generation: not a flat objective.
        "tolfunhist": 0,
        "verbose": -9,
    }
    if popsize is not None:
        opts["popsize"] = popsize
    x0 = np.clip(np.asarray(x0, float), 0.0, 1.0)
    es = cma.CMAEvolutionStrategy(x0, sigma, opts)
    best_point, best_value = x0.copy(), float(f0)
    result = SearchResult(best_point, best_value, 0)
    number = first_generation - 1
    while not es.stop():
        number += 1
        if inject_best and number > first_generation:
            es.inject([best_point])
        asked = [np.asarray(p, float) for p in es.ask()]
        points = [np.clip(p, 0.0, 1.0) for p in asked]
        values = [float(v) if math.isfinite(v) else FAILED_OBJECTIVE for v in evaluate_generation(points, number)]
        es.tell(asked, [v + BOUND_PENALTY * float(np.sum((a - p) ** 2)) for v, a, p in zip(values, asked, points)])
        result.evaluations += len(points)
        i = int(np.argmin(values))
        if values[i] < best_value:
            best_point, best_value = points[i].copy(), values[i]
        generation = Generation(number, points, values, float(es.sigma), best_value, best_point.copy())
        result.generations.append(generation)
        if on_generation is not None:
            on_generation(generation)
    result.best_point, result.best_value = best_point, best_value
    result.stop = {k: (v if isinstance(v, (int, float, str)) else str(v)) for k, v in es.stop().items()}
    return result
