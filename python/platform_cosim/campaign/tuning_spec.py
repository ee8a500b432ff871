"""The ``[tuning]`` table of a cueing-tuning campaign file, checked key by key.

``[campaign]`` (name, kind = "tuning", description, seed) is the campaign schema's
(docs/campaigns.md); everything the tuning needs is under ``[tuning]`` and documented in
docs/cueing-tuning.md. Every problem is a :class:`~.schema.CampaignError` naming the key and
what is wrong, so a user fixes the file without reading this code. Relative paths are taken
from the working directory (the repository's root, where the commands run).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from .schema import CampaignError
from .tuning_search import StopRules

#: The keys of ``[tuning]`` and of ``[tuning.stop]``.
TUNING_KEYS = ("cli", "manoeuvres", "drives", "set", "start", "knobs", "hold", "sigma", "elitist", "explore",
               "sigma_explore", "population", "preview", "stop")
STOP_KEYS = ("generations", "evaluations", "tolerance")
#: The vehicle model's four manoeuvres (SPEC §9), recorded by ``python -m
#: platform_cosim.cueing.vehicle_cues`` (``platform-cosim vehicle-cues``) and kept in the repository.
DEFAULT_MANOEUVRES = tuple(f"tests/data/vehicle_cues/{m}.csv" for m in ("braking", "lane_change", "step_steer", "bump"))
DEFAULT_CLI = "target/release/platform"
#: CMA-ES's initial step in units of each knob's range, for the search and for the optional
#: exploration before it (docs/cueing-tuning.md: what they find from the shipped defaults and
#: from issue 11's values).
DEFAULT_SIGMA = 0.01
DEFAULT_SIGMA_EXPLORE = 0.1
#: The share of the budget spent exploring without the hold before the search (0: none).
DEFAULT_EXPLORE = 0.0


@dataclass(frozen=True)
class TuningSpec:
    """A checked tuning campaign (each field in docs/cueing-tuning.md)."""

    name: str
    seed: int
    cli: Path
    manoeuvres: tuple[Path, ...]
    sets: tuple[tuple[str, float], ...]
    start: tuple[tuple[str, float], ...]
    knobs: tuple[str, ...] | None
    hold: bool
    sigma: float
    elitist: bool
    explore: float
    sigma_explore: float
    population: int | None
    stop: StopRules
    #: The predictive planner (``set.algorithm = 2``) given each manoeuvre's cues ahead.
    preview: bool = False
    #: What ``hold`` holds every manoeuvre to: its ratio at the ``"start"``, or the classical
    #: washout's (``"classical"``: algorithm 1 with the same ``set`` and ``start``, no preview;
    #: issue 22's "never worse than classical" for the predictive planner's tuning).
    hold_to: str = "start"


def _fail(key: str, why: str):
    raise CampaignError(f"{key}: {why}")


def _unknown(table: dict, where: str, allowed: tuple[str, ...]) -> None:
    extra = sorted(set(table) - set(allowed))
    if extra:
        _fail(f"{where}.{extra[0]}", f"unknown key (known: {', '.join(allowed)})")


def _number(value, key: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(key, f"must be a finite number, got {value!r}")
    if positive and not value > 0:
        _fail(key, f"must be > 0, got {value!r}")
    return float(value)


def _integer(value, key: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        _fail(key, f"must be an integer ≥ {low}, got {value!r}")
    return value


def _paths(value, key: str) -> tuple[Path, ...]:
    if not isinstance(value, list) or not all(isinstance(p, str) and p for p in value):
        _fail(key, f"must be a list of CSV paths, got {value!r}")
    paths = tuple(Path(p) for p in value)
    for p in paths:
        if not p.is_file():
            _fail(key, f"{p}: no such file (a vehicle-cue CSV: time,f_x,f_y,f_z,omega_x,omega_y,omega_z)")
    return paths


def _assignments(value, key: str) -> tuple[tuple[str, float], ...]:
    if not isinstance(value, dict):
        _fail(key, f"must be a table of MotionCueing parameters, e.g. {{ gravity = 9.81 }}, got {value!r}")
    out = []
    for name, v in value.items():
        if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            _fail(f"{key}.{name}", "not a parameter name")
        number = _number(v, f"{key}.{name}")
        # An Integer parameter (algorithm) stays an int: the CLI refuses 2.0 for it.
        out.append((name, v if isinstance(v, int) else number))
    return tuple(out)


def parse_tuning(spec: dict) -> TuningSpec:
    """The checked :class:`TuningSpec` of a parsed campaign file (``spec``: the TOML's dict)."""
    meta = spec.get("campaign", {})
    if not isinstance(meta, dict):
        _fail("campaign", "must be a table")
    if meta.get("kind", "tuning") != "tuning":
        _fail("campaign.kind", f"a tuning campaign has kind = \"tuning\", got {meta.get('kind')!r}")
    name = meta.get("name", "cueing_tuning")
    if not isinstance(name, str) or not re.match(r"^[A-Za-z0-9_.-]+$", name):
        _fail("campaign.name", f"used for file names: letters, digits, '_', '-', '.' only, got {name!r}")
    seed = _integer(meta.get("seed", 1), "campaign.seed", 0)
    extra = sorted(set(spec) - {"campaign", "tuning"})
    if extra:
        _fail(extra[0], "a tuning campaign has only [campaign] and [tuning] (the sweep's tables do not apply)")
    tuning = spec.get("tuning")
    if not isinstance(tuning, dict):
        _fail("tuning", "a tuning campaign needs a [tuning] table (docs/cueing-tuning.md)")
    _unknown(tuning, "tuning", TUNING_KEYS)
    cli = tuning.get("cli", DEFAULT_CLI)
    if not isinstance(cli, str) or not cli:
        _fail("tuning.cli", f"must be the path of the platform CLI, got {cli!r}")
    if not Path(cli).is_file():
        _fail("tuning.cli", f"{cli}: no such file (build it: cargo build --release -p pneumatic-platform --bin platform)")
    manoeuvres = _paths(tuning.get("manoeuvres", list(DEFAULT_MANOEUVRES)), "tuning.manoeuvres")
    drives = _paths(tuning.get("drives", []), "tuning.drives")
    library = manoeuvres + drives
    if not library:
        _fail("tuning.manoeuvres", "the library is empty: give manoeuvres or drives")
    stems = [p.stem for p in library]
    twice = sorted({s for s in stems if stems.count(s) > 1})
    if twice:
        _fail("tuning.drives", f"two CSVs named {twice[0]!r}: each manoeuvre is named by its file's stem")
    knobs = tuning.get("knobs")
    if knobs is not None:
        if not isinstance(knobs, list) or not knobs or not all(isinstance(k, str) for k in knobs) \
                or len(set(knobs)) != len(knobs):
            _fail("tuning.knobs", f"must be a non-empty list of distinct knob names, got {knobs!r}")
        knobs = tuple(knobs)
    hold = tuning.get("hold", True)
    hold_to = "start"
    if hold == "classical":
        hold, hold_to = True, "classical"
    if not isinstance(hold, bool):
        _fail("tuning.hold", f"must be true, false or \"classical\", got {hold!r}")
    explore = _number(tuning.get("explore", DEFAULT_EXPLORE), "tuning.explore")
    if not 0 <= explore < 1:
        _fail("tuning.explore", f"is a share of the budget: 0 ≤ explore < 1, got {explore!r}")
    steps = {}
    for key, default in (("sigma", DEFAULT_SIGMA), ("sigma_explore", DEFAULT_SIGMA_EXPLORE)):
        steps[key] = _number(tuning.get(key, default), f"tuning.{key}", positive=True)
        if steps[key] > 1:
            _fail(f"tuning.{key}", f"is in units of each knob's range: at most 1, got {steps[key]!r}")
    elitist = tuning.get("elitist", True)
    if not isinstance(elitist, bool):
        _fail("tuning.elitist", f"must be true or false, got {elitist!r}")
    preview = tuning.get("preview", False)
    if not isinstance(preview, bool):
        _fail("tuning.preview", f"must be true or false, got {preview!r}")
    sets = _assignments(tuning.get("set", {}), "tuning.set")
    if preview and dict(sets).get("algorithm") != 2:
        _fail("tuning.preview", "a preview is for the predictive planner: set algorithm = 2 in tuning.set")
    population = tuning.get("population")
    if population is not None:
        population = _integer(population, "tuning.population", 2)
    stop = tuning.get("stop", {})
    if not isinstance(stop, dict):
        _fail("tuning.stop", "must be a table: generations, evaluations, tolerance")
    _unknown(stop, "tuning.stop", STOP_KEYS)
    defaults = StopRules()
    rules = StopRules(
        generations=_integer(stop.get("generations", defaults.generations), "tuning.stop.generations", 1),
        evaluations=_integer(stop.get("evaluations", defaults.evaluations), "tuning.stop.evaluations", 1),
        tolerance=_number(stop.get("tolerance", defaults.tolerance), "tuning.stop.tolerance"),
    )
    if rules.tolerance < 0:
        _fail("tuning.stop.tolerance", f"must be ≥ 0, got {rules.tolerance!r}")
    return TuningSpec(name, seed, Path(cli), library, sets,
                      _assignments(tuning.get("start", {}), "tuning.start"), knobs, hold, steps["sigma"], elitist,
                      explore, steps["sigma_explore"], population, rules, preview, hold_to)
