"""From a campaign to its samples: the grid × the random draws, each sample with its own seed.

Sample ``i`` of a campaign with seed ``S`` draws its random parameters from
``numpy.random.default_rng(seed_i)`` with ``seed_i`` derived from ``(S, i)`` alone
(:func:`sample_seed`), never from a worker, a process or the order the samples run in, so a
sample is the same sample serially, on a LocalCluster and on any other cluster. The samples
are planned once, on the client; the workers receive finished parameter values.

Order: the grid's cells in the order of the file's ``[grid]`` keys (the first key varies
slowest), and within each cell ``campaign.samples`` random draws. Every sample gets a ``key``,
a hash of everything that decides its result (the FMU files' SHA-256, the system, the step,
the runs, the parameters, its seed): the results are keyed by it, so a rerun skips what is
already done and a rebuilt FMU is not mistaken for the old one.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math

import numpy as np

from .schema import Campaign, CampaignError, Distribution

#: Roles of the FMUs per system (the task looks their archives up by role).
ROLES = {"two_fmu": ("plant", "controller"), "motion_system": ("motion_system",), "cueing_chain": ("cueing", "motion")}
#: Enumeration-like Integer parameters a campaign may give by name.
NAMED_VALUES = {"mode": {"joint": 1, "cascade": 2, "cascade_ff": 3}, "design": {"paper": 1, "robust": 2}}
#: Bump when the task computes different metrics, so old results are not resumed as new ones.
TASK_VERSION = 1


def sample_seed(campaign_seed: int, index: int) -> int:
    """The seed of sample ``index``: 63 bits from ``SeedSequence([campaign_seed, index])``."""
    a, b = np.random.SeedSequence([int(campaign_seed), int(index)]).generate_state(2, np.uint32)
    return int((int(a) << 32 | int(b)) & (2**63 - 1))


def _parameter(archive, name: str):
    v = archive.variables.get(name)
    return v if v is not None and v.causality == "parameter" else None


def route(campaign: Campaign, archives: dict) -> dict[str, tuple[str, str]]:
    """Which FMU (role) and which FMI parameter each campaign parameter sets.

    ``plant.x`` and ``controller.x`` name the FMU; a bare name goes to the first FMU of the
    system that declares it as a parameter (the plant before the controller: ``payload`` is
    the plant's moving mass, ``controller.payload`` the feedforward's known payload)."""
    roles = ROLES[campaign.system]
    names = list(campaign.fixed) + list(campaign.grid) + list(campaign.random)
    table: dict[str, tuple[str, str]] = {}
    for name in names:
        role, _, bare = name.partition(".") if name.split(".", 1)[0] in roles else ("", "", name)
        candidates = [role] if role else list(roles)
        found = next((r for r in candidates if _parameter(archives[r], bare) is not None), None)
        if found is None:
            where = " or ".join(archives[r].model_identifier for r in candidates)
            params = sorted({n for r in candidates for n in archives[r].names("parameter")})
            import difflib

            close = difflib.get_close_matches(bare, params, n=3, cutoff=0.75)
            hint = f" (did you mean {', '.join(close[:3])}?)" if close else ""
            raise CampaignError(f"{campaign.path}: parameter {name!r}: not a parameter of {where}{hint}")
        table[name] = (found, bare)
    return table


def _nominal(archive, fmi_name: str, name: str, path) -> float:
    start = _parameter(archive, fmi_name).start
    try:
        value = float(start)
    except (TypeError, ValueError):
        raise CampaignError(f"{path}: random.{name}: relative to a nominal value, but "
                            f"{archive.model_identifier} declares no numeric start for {fmi_name}") from None
    if value == 0.0:
        raise CampaignError(f"{path}: random.{name}: relative to the nominal value, which is 0 in "
                            f"{archive.model_identifier}: give an absolute distribution instead")
    return value


def draw(dist: Distribution, rng: np.random.Generator, nominal: float | None = None):
    """One value of ``dist`` from ``rng`` (a relative draw scales ``nominal``)."""
    if dist.kind == "choice":
        return dist.args[int(rng.integers(len(dist.args)))]
    if dist.kind == "integers":
        return int(rng.integers(dist.args[0], dist.args[1], endpoint=True))
    if dist.kind == "uniform":
        x = float(rng.uniform(dist.args[0], dist.args[1]))
    elif dist.kind == "normal":
        x = float(rng.normal(dist.args[0], dist.args[1]))
    else:  # truncated_normal: rejection, bounded (the schema refuses windows far in a tail)
        mean, sd, lo, hi = dist.args
        for _ in range(100_000):
            x = float(rng.normal(mean, sd))
            if lo <= x <= hi:
                break
        else:
            raise CampaignError(f"truncated normal {dist.args}: no draw inside [{lo}, {hi}] in 100000 tries")
    return nominal * (1.0 + x) if dist.relative else x


def sample_key(identity: dict, parameters: dict, seed: int | None) -> str:
    """A 20-hex-digit SHA-256 of the sample's identity, parameters and seed (floats by repr,
    so two values differ in the key exactly when they differ in the run)."""
    text = json.dumps({"identity": identity, "parameters": parameters, "seed": seed, "task": TASK_VERSION},
                      sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def plan(campaign: Campaign, archives: dict, identity: dict) -> list[dict]:
    """The campaign's samples: ``{"index", "seed", "key", "parameters"}`` each, in order.

    ``archives``: the FMUs by role (for routing and nominal values); ``identity``: what else
    decides a result (FMU hashes, system, step, runs), folded into every key."""
    table = route(campaign, archives)
    nominal = {n: _nominal(archives[table[n][0]], table[n][1], n, campaign.path)
               for n, d in campaign.random.items() if d.relative}
    for name, (role, fmi_name) in table.items():
        for value in ([campaign.fixed[name]] if name in campaign.fixed else campaign.grid.get(name, [])):
            if isinstance(value, str) and value not in NAMED_VALUES.get(fmi_name, {}):
                named = NAMED_VALUES.get(fmi_name)
                hint = f"; its names: {', '.join(named)}" if named else ""
                raise CampaignError(f"{campaign.path}: parameter {name!r}: {value!r} is not a value of "
                                    f"{archives[role].model_identifier}.{fmi_name}{hint}")
    cells = list(itertools.product(*campaign.grid.values())) if campaign.grid else [()]
    samples = []
    for c, cell in enumerate(cells):
        for r in range(campaign.samples):
            index = c * campaign.samples + r
            seed = sample_seed(campaign.seed, index) if campaign.seed is not None else None
            params = dict(campaign.fixed)
            params.update(zip(campaign.grid, cell))
            if campaign.random:
                rng = np.random.default_rng(seed)
                for name, dist in campaign.random.items():
                    value = draw(dist, rng, nominal.get(name))
                    if isinstance(value, float) and not math.isfinite(value):
                        raise CampaignError(f"{campaign.path}: random.{name}: drew {value!r}")
                    params[name] = value
            samples.append({"index": index, "seed": seed, "key": sample_key(identity, params, seed),
                            "parameters": params})
    keys = [s["key"] for s in samples]
    if len(set(keys)) != len(keys):
        raise CampaignError(f"{campaign.path}: two samples are identical (same parameters and seed): "
                            "a grid with a repeated value?")
    return samples
