"""The campaign file: TOML read with Python's ``tomllib``, checked key by key.

Every problem is a :class:`CampaignError` whose message names the file, the key and what is
wrong with it ("campaigns/x.toml: random.payload: uniform needs [low, high] with low < high,
got [2.0, 0.5]"), so a user fixes the file without reading this code. The schema itself is
documented in docs/campaigns.md; this module is its one implementation.

The checks that need the FMUs (is ``payload`` a parameter of one of them, what is the
nominal value of ``b0[2]``) are made later, by :func:`platform_cosim.campaign.samplers.plan`,
with the same error type.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import PlatformError

#: What a campaign simulates: the SPEC §6 two-FMU loop, MotionSystem.fmu (SPEC §8), or the
#: cueing chain MotionCueing → MotionSystem on recorded drives (vehicle-cue CSVs, SPEC §9).
SYSTEMS = ("two_fmu", "motion_system", "cueing_chain")
#: ``sweep``: grid × random samples through :mod:`.evaluators`; ``tuning``: handed to
#: :func:`platform_cosim.campaign.tuning.run_tuning_campaign`.
KINDS = ("sweep", "tuning")
PAPER_RUNS = ("pulse", "sine")
DISTRIBUTIONS = ("uniform", "normal", "truncated_normal", "choice", "integers", "scale")
#: Columns of every result row; a parameter may not take one of these names.
RESERVED = ("index", "key", "seed", "status", "message", "wall_time_s", "verdict", "worker")
#: ``b0[1..3]``: one parameter per leg, b0[1], b0[2], b0[3], each drawn on its own.
_RANGE = re.compile(r"^(?P<base>[A-Za-z_][A-Za-z0-9_.]*)\[(?P<lo>\d+)\.\.(?P<hi>\d+)\]$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*(\[\d+\])?$")


class CampaignError(PlatformError, ValueError):
    """A campaign file that cannot be run: the message names the file, the key and why."""


@dataclass(frozen=True)
class Distribution:
    """One random parameter: ``kind`` one of :data:`DISTRIBUTIONS` (``scale`` already turned
    into a relative ``uniform``), its ``args`` as written, ``relative``: the draw is a
    fraction of the FMU's nominal value (value = nominal · (1 + draw))."""

    kind: str
    args: tuple
    relative: bool = False


@dataclass
class Campaign:
    """A checked campaign file (every field in docs/campaigns.md)."""

    path: Path
    name: str
    kind: str
    description: str
    seed: int | None
    samples: int
    system: str
    fmu_dir: Path
    step: float
    runs: list[str]
    stop_time: float | None
    fixed: dict[str, object]
    grid: dict[str, list]
    random: dict[str, Distribution]
    keep: list[str]
    figure: list[str]
    raw: dict = field(repr=False, default_factory=dict)
    #: Run only the first ``limit`` samples (``--limit``); ``None``: all.
    limit: int | None = None

    @property
    def parameter_names(self) -> list[str]:
        return [*self.fixed, *self.grid, *self.random]

    def run_label(self, run: str) -> str:
        """The prefix of a run's metrics: ``pulse``, ``sine`` or a reference CSV's file stem."""
        return run if run in PAPER_RUNS else Path(run).stem


def expand_name(name: str) -> list[str]:
    """``b0[1..3]`` → ``["b0[1]", "b0[2]", "b0[3]"]``; any other name → ``[name]``."""
    m = _RANGE.match(name)
    if not m:
        return [name]
    lo, hi = int(m["lo"]), int(m["hi"])
    return [f"{m['base']}[{i}]" for i in range(lo, hi + 1)]


class _Checker:
    """Reads one file's dict, failing with the file and the key in the message."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, key: str, what: str):
        raise CampaignError(f"{self.path}: {key}: {what}")

    def table(self, data: dict, key: str, required: bool = False) -> dict:
        value = data.get(key.rsplit(".", 1)[-1])
        if value is None:
            if required:
                self.fail(key, "missing (a [" + key + "] table is required)")
            return {}
        if not isinstance(value, dict):
            self.fail(key, f"must be a table, got {type(value).__name__} {value!r}")
        return value

    def unknown(self, table: dict, key: str, allowed: tuple[str, ...]) -> None:
        for k in table:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k, f"unknown key; allowed here: {', '.join(allowed)}")

    def number(self, value, key: str, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"must be a finite number, got {value!r}")
        if positive and not value > 0:
            self.fail(key, f"must be > 0, got {value!r}")
        return float(value)

    def integer(self, value, key: str, minimum: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"must be an integer, got {value!r}")
        if minimum is not None and value < minimum:
            self.fail(key, f"must be ≥ {minimum}, got {value}")
        return int(value)

    def string(self, value, key: str, choices: tuple[str, ...] | None = None) -> str:
        if not isinstance(value, str) or not value:
            self.fail(key, f"must be a non-empty string, got {value!r}")
        if choices is not None and value not in choices:
            self.fail(key, f"must be one of {', '.join(choices)}, got {value!r}")
        return value

    def scalar(self, value, key: str):
        if isinstance(value, bool) or isinstance(value, (int, str)):
            return value
        if isinstance(value, float) and math.isfinite(value):
            return value
        self.fail(key, f"must be a number, a boolean or a string, got {value!r}")

    def parameter_names(self, name: str, key: str) -> list[str]:
        names = expand_name(name)
        if _RANGE.match(name) and not names:
            self.fail(key, f"empty index range in {name!r}")
        for n in names:
            if not _NAME.match(n):
                self.fail(key, f"{n!r} is not a parameter name (letters, digits, _ and an optional [i]; "
                               "a range is written like b0[1..3])")
            if n in RESERVED or n.startswith("check:"):
                self.fail(key, f"{n!r} is the name of a result column ({', '.join(RESERVED)})")
        return names


def _distribution(ck: _Checker, value, key: str) -> Distribution:
    if not isinstance(value, dict):
        ck.fail(key, "must be an inline table such as { uniform = [0.5, 2.0] }, "
                     "{ normal = [mean, sd] }, { truncated_normal = [mean, sd, low, high] }, "
                     "{ choice = [...] }, { integers = [low, high] } or { scale = 0.2 }")
    kinds = [k for k in value if k in DISTRIBUTIONS]
    extra = [k for k in value if k not in DISTRIBUTIONS and k != "relative"]
    if extra:
        ck.fail(f"{key}.{extra[0]}", f"unknown key; a distribution is one of {', '.join(DISTRIBUTIONS)} "
                                     "(plus relative = true)")
    if len(kinds) != 1:
        ck.fail(key, f"give exactly one distribution of {', '.join(DISTRIBUTIONS)}, got {kinds or 'none'}")
    kind = kinds[0]
    args = value[kind]
    relative = value.get("relative", False)
    if not isinstance(relative, bool):
        ck.fail(f"{key}.relative", f"must be true or false, got {relative!r}")
    where = f"{key}.{kind}"
    if kind == "scale":
        s = ck.number(args, where, positive=True)
        if s >= 1:
            ck.fail(where, f"a relative variation of ±{s:g} (≥ 100 %) could make the value change sign")
        return Distribution("uniform", (-s, s), True)
    if kind == "choice":
        if not isinstance(args, list) or not args:
            ck.fail(where, f"must be a non-empty list of values, got {args!r}")
        if relative:
            ck.fail(f"{key}.relative", "a choice cannot be relative")
        return Distribution("choice", tuple(ck.scalar(a, f"{where}[{i}]") for i, a in enumerate(args)))
    sizes = {"uniform": 2, "normal": 2, "truncated_normal": 4, "integers": 2}
    if not isinstance(args, list) or len(args) != sizes[kind]:
        names = {"uniform": "[low, high]", "normal": "[mean, sd]", "truncated_normal": "[mean, sd, low, high]",
                 "integers": "[low, high] (both included)"}
        ck.fail(where, f"must be {names[kind]}, got {args!r}")
    if kind == "integers":
        lo, hi = (ck.integer(a, f"{where}[{i}]") for i, a in enumerate(args))
        if lo > hi:
            ck.fail(where, f"needs low ≤ high, got {args!r}")
        if relative:
            ck.fail(f"{key}.relative", "integers cannot be relative")
        return Distribution("integers", (lo, hi))
    nums = tuple(ck.number(a, f"{where}[{i}]") for i, a in enumerate(args))
    if kind == "uniform" and not nums[0] < nums[1]:
        ck.fail(where, f"needs low < high, got {list(nums)}")
    if kind in ("normal", "truncated_normal") and not nums[1] > 0:
        ck.fail(where, f"needs sd > 0, got {nums[1]!r}")
    if kind == "truncated_normal":
        mean, sd, lo, hi = nums
        if not lo < hi:
            ck.fail(where, f"needs low < high, got low {lo!r}, high {hi!r}")
        if hi < mean - 6 * sd or lo > mean + 6 * sd:
            ck.fail(where, f"[{lo!r}, {hi!r}] lies more than 6 sd from the mean {mean!r}: nothing to draw from")
    return Distribution(kind, nums, relative)


def parse(data: dict, path: Path) -> Campaign:
    """A :class:`Campaign` from a TOML document already read (``path``: for the messages and
    for resolving relative reference CSVs)."""
    ck = _Checker(path)
    meta = ck.table(data, "campaign", required=True)
    name = ck.string(meta.get("name"), "campaign.name")
    if not re.match(r"^[A-Za-z0-9_.-]+$", name):
        ck.fail("campaign.name", f"used for file names: letters, digits, '_', '-', '.' only, got {name!r}")
    kind = ck.string(meta.get("kind", "sweep"), "campaign.kind", KINDS)
    description = meta.get("description", "")
    if not isinstance(description, str):
        ck.fail("campaign.description", f"must be a string, got {description!r}")
    if kind == "tuning":  # platform_cosim.campaign.tuning checks and reads its own tables from ``raw``
        return Campaign(path, name, kind, description, meta.get("seed"), 1, "two_fmu", Path("dist"), 1e-3, [], None,
                        {}, {}, {}, [], [], data)
    ck.unknown(data, "", ("campaign", "system", "run", "parameters", "grid", "random", "metrics"))
    ck.unknown(meta, "campaign", ("name", "kind", "description", "seed", "samples"))
    seed = None if meta.get("seed") is None else ck.integer(meta["seed"], "campaign.seed", 0)
    samples = ck.integer(meta.get("samples", 1), "campaign.samples", 1)

    system = ck.table(data, "system", required=True)
    ck.unknown(system, "system", ("kind", "fmu_dir", "step"))
    system_kind = ck.string(system.get("kind"), "system.kind", SYSTEMS)
    fmu_dir = Path(ck.string(system.get("fmu_dir", "dist"), "system.fmu_dir"))
    default_step = 1e-3 if system_kind == "two_fmu" else 10e-3
    step = ck.number(system.get("step", default_step), "system.step", positive=True)

    run = ck.table(data, "run", required=True)
    ck.unknown(run, "run", ("references", "stop_time"))
    refs = run.get("references")
    if not isinstance(refs, list) or not refs:
        ck.fail("run.references", f"must be a non-empty list of runs (\"pulse\", \"sine\" or a reference CSV path), got {refs!r}")
    runs: list[str] = []
    for i, r in enumerate(refs):
        r = ck.string(r, f"run.references[{i}]")
        if r not in PAPER_RUNS:
            csv = Path(r) if Path(r).is_absolute() else (path.parent / r)
            if not csv.is_file():
                ck.fail(f"run.references[{i}]", f"{r!r} is neither a paper run ({', '.join(PAPER_RUNS)}) nor a "
                                                f"reference CSV file (looked for {csv})")
            r = str(csv.resolve())
        runs.append(r)
    labels = [Path(r).stem if r not in PAPER_RUNS else r for r in runs]
    if len(set(labels)) != len(labels):
        ck.fail("run.references", f"two runs would share the metric prefix: {labels}")
    stop_time = None if run.get("stop_time") is None else ck.number(run["stop_time"], "run.stop_time", positive=True)
    if system_kind == "cueing_chain":
        for i, r in enumerate(runs):
            if r in PAPER_RUNS:
                ck.fail(f"run.references[{i}]", f"the cueing chain runs recorded drives (vehicle-cue CSVs: "
                                                f"time,f_x,f_y,f_z,omega_x,omega_y,omega_z), not the paper run {r!r}")
        if stop_time is not None:
            ck.fail("run.stop_time", "a recorded drive runs to its last row; cut the CSV instead")

    fixed: dict[str, object] = {}
    for k, v in ck.table(data, "parameters").items():
        for n in ck.parameter_names(k, f"parameters.{k}"):
            fixed[n] = ck.scalar(v, f"parameters.{k}")
    grid: dict[str, list] = {}
    for k, v in ck.table(data, "grid").items():
        if not isinstance(v, list) or not v:
            ck.fail(f"grid.{k}", f"must be a non-empty list of values, got {v!r}")
        for n in ck.parameter_names(k, f"grid.{k}"):
            grid[n] = [ck.scalar(x, f"grid.{k}[{i}]") for i, x in enumerate(v)]
    random: dict[str, Distribution] = {}
    for k, v in ck.table(data, "random").items():
        dist = _distribution(ck, v, f"random.{k}")
        for n in ck.parameter_names(k, f"random.{k}"):
            random[n] = dist
    for n in grid:
        if n in fixed:
            ck.fail(f"grid.{n}", "also set in [parameters]: give it in one table")
    for n in random:
        if n in fixed or n in grid:
            ck.fail(f"random.{n}", f"also set in [{'parameters' if n in fixed else 'grid'}]: give it in one table")
    if random and seed is None:
        ck.fail("campaign.seed", "missing: random parameters need a seed (every sample's seed is derived from it)")
    if samples > 1 and not random:
        ck.fail("campaign.samples", f"{samples} samples without [random] parameters would all be the same sample")

    metrics = ck.table(data, "metrics")
    ck.unknown(metrics, "metrics", ("keep", "figure"))
    keep = metrics.get("keep", ["*"])
    if not isinstance(keep, list) or not keep or not all(isinstance(p, str) and p for p in keep):
        ck.fail("metrics.keep", f"must be a non-empty list of metric names or patterns (\"pulse.*\"), got {keep!r}")
    figure = metrics.get("figure", [])
    if not isinstance(figure, list) or not all(isinstance(p, str) and p for p in figure):
        ck.fail("metrics.figure", f"must be a list of metric names to plot, got {figure!r}")
    return Campaign(path, name, kind, description, seed, samples, system_kind, fmu_dir, step, runs, stop_time,
                    fixed, grid, random, list(keep), list(figure), data)


def load(path: str | Path) -> Campaign:
    """Reads and checks a campaign file (:class:`CampaignError` on any problem)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise CampaignError(f"{path}: cannot read the campaign file: {e.strerror or e}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{path}: not valid TOML: {e}") from None
    return parse(data, path)
