"""The task of a sweep campaign: one sample through the FMUs, metrics out (never traces).

**FMUs once per worker.** The client reads each FMU file once, hashes it (SHA-256) and
registers a :class:`FmuPlugin` per FMU on the cluster: dask pickles the plugin, with the
file's bytes, to every worker, also to workers that join later (a restarted one after a
kill), and its ``setup`` writes the file into that worker's local directory. The first task
that needs it extracts it (:class:`~platform_cosim.masters.fmu.FmuArchive`) and keeps the archive on
the plugin, so every later task of that worker reuses the unpacked FMU. The cache lives in the
worker's own plugin object, keyed by the hash: it dies with the worker process and is removed
by the plugin's ``teardown``; a worker on another machine needs no shared file system.
Serially (``--serial``, no worker) the task takes the archive from
:func:`~platform_cosim.masters.fmu.load_fmu`, the package's per-process cache of the same file.

**Metrics, flat.** A task returns one flat dict: per run ``RUN.metric`` in display units
(mm, deg, %), the verdict (``stable`` / ``oscillates`` / ``end stop``) and one boolean
``check:...`` per requirement that applies to the sample: the SPEC §6 minimum results
(:func:`platform_cosim.experiments.metrics.minimum_results`) and the per-case requirements of issue 14
(:func:`platform_cosim.experiments.robustness.case_checks`), each computed by its one implementation.
"""

from __future__ import annotations

import fnmatch
import hashlib
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from ..errors import PlatformError
from ..masters.fmu import FmuArchive, load_fmu
from ..masters.closed_loop import simulate
from ..experiments.metrics import AXES, SINE_AMPLITUDES, compute_metrics, minimum_results
from ..masters.motion_system import simulate_motion_system
from ..experiments.references import RUNS, as_run
from ..experiments.step_sizes import hit_end_stop, oscillates
from .samplers import NAMED_VALUES

FILES = {"plant": "PneumaticPlatform.fmu", "controller": "CascadeController.fmu", "motion_system": "MotionSystem.fmu",
         "cueing": "MotionCueing.fmu", "motion": "MotionSystem.fmu"}


class RunFailed(PlatformError):
    """A run of a sample failed; the message names the run and carries the FMU's own."""


@dataclass(frozen=True)
class FmuRef:
    """An FMU by its content: ``sha256`` of the file, its ``path`` on the client (used when
    there is no worker), its ``name`` (the file name)."""

    name: str
    sha256: str
    path: str

    @property
    def plugin_name(self) -> str:
        return f"platform-cosim-fmu-{self.sha256[:24]}"


def file_sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def fmu_ref(path: str | Path) -> FmuRef:
    path = Path(path).resolve()
    return FmuRef(path.name, file_sha256(path), str(path))


class LibraryKeeper:
    """Keeps an FMU's shared library loaded while it lives.

    fmpy's ``freeInstance`` also unloads the library (``dlclose``) when its last instance is
    freed, so a worker that runs one sample at a time loaded and unloaded the FMU's library
    once per run, and every load cost about 24 KB that the unload did not give back (measured:
    1,000 instantiate/initialize/free cycles of MotionSystem.fmu through
    :class:`~platform_cosim.masters.fmu.FmuInstance` grew the RSS by 22 MB, flat with a keeper; raw
    fmi2Instantiate/fmi2FreeInstance without the unload are flat). One fmpy ``FMU2Slave`` that
    is never instantiated holds a reference to the library, so it stays loaded."""

    def __init__(self, archive: FmuArchive):
        from fmpy.fmi2 import FMU2Slave

        md = archive.model_description
        self._slave = FMU2Slave(guid=md.guid, unzipDirectory=str(archive.unzip_dir),
                                modelIdentifier=archive.model_identifier, instanceName="library-keeper")

    def release(self) -> None:
        if self._slave is not None:
            self._slave.freeLibrary()
            self._slave = None


class FmuPlugin(WorkerPlugin):
    """One FMU's bytes, written to each worker once, extracted on first use, kept for the
    worker's life (see the module doc)."""

    def __init__(self, ref: FmuRef, content: bytes):
        self.ref = ref
        self.content = content
        self._archive: FmuArchive | None = None
        self._keeper: LibraryKeeper | None = None
        self._file: Path | None = None

    def setup(self, worker) -> None:
        folder = Path(worker.local_directory) / "fmus" / self.ref.sha256[:24]
        folder.mkdir(parents=True, exist_ok=True)
        self._file = folder / self.ref.name
        if not self._file.is_file():
            tmp = self._file.with_suffix(f".{os.getpid()}.part")
            tmp.write_bytes(self.content)
            tmp.replace(self._file)
        self.content = b""  # on disk now; the worker need not hold it twice

    def archive(self) -> FmuArchive:
        if self._archive is None:
            self._archive = FmuArchive(self._file)
            self._keeper = LibraryKeeper(self._archive)
        return self._archive

    def teardown(self, worker) -> None:
        if self._keeper is not None:
            self._keeper.release()
            self._keeper = None
        if self._archive is not None:
            self._archive.cleanup()
            self._archive = None


def share_fmus(client, refs) -> None:
    """Registers a :class:`FmuPlugin` per FMU on ``client``'s cluster (no-op without one)."""
    if client is None:
        return
    for ref in refs:
        client.register_plugin(FmuPlugin(ref, Path(ref.path).read_bytes()), name=ref.plugin_name)


def archive(ref: FmuRef, keepers: dict | None = None) -> FmuArchive:
    """The unpacked FMU ``ref`` in this process: the worker's plugin's, or (no worker, or a
    client that did not share it) :func:`load_fmu` of its path, its library kept loaded by a
    :class:`LibraryKeeper` in ``keepers`` (the caller's)."""
    try:
        from distributed import get_worker

        plugin = get_worker().plugins.get(ref.plugin_name)
    except ValueError:  # not in a worker
        plugin = None
    if plugin is not None:
        return plugin.archive()
    found = load_fmu(ref.path)
    if keepers is not None and ref.sha256 not in keepers:
        keepers[ref.sha256] = LibraryKeeper(found)
    return found


def _fmi_value(fmi_name: str, value):
    named = NAMED_VALUES.get(fmi_name)
    if named is not None and isinstance(value, str):
        return named[value]
    return value


def _finite(x) -> float | None:
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def run_metrics(label: str, m: dict, traj, full_run: bool = True, stroke: float = 0.5) -> dict:
    """The flat metrics of one run (``m``: :func:`compute_metrics`) in display units;
    ``stroke``: the plant's piston stroke (m), for the end-stop test."""
    out = {}
    if m.get("plateau_error") is not None:
        pe = m["plateau_error"]
        out[f"{label}.heave_plateau_mm"] = 1e3 * pe["heave"]
        out[f"{label}.roll_plateau_deg"] = math.degrees(pe["roll"])
        out[f"{label}.pitch_plateau_deg"] = math.degrees(pe["pitch"])
        for i, e in enumerate(m["joint_plateau_error"], start=1):
            out[f"{label}.joint_plateau_mm[{i}]"] = 1e3 * e
    if "heave_overshoot_pct" in m:
        out[f"{label}.heave_overshoot_pct"] = m["heave_overshoot_pct"]
    scale = {"roll": (math.degrees(1.0), "deg"), "pitch": (math.degrees(1.0), "deg"), "heave": (1e3, "mm")}
    for a in AXES:
        k, unit = scale[a]
        out[f"{label}.{a}_rms_{unit}"] = k * m["rms_error"][a]
        out[f"{label}.{a}_max_{unit}"] = k * m["max_error"][a]
    if label == "sine" and m.get("paper_run"):
        for a, amp in zip(AXES, SINE_AMPLITUDES):
            out[f"sine.{a}_rms_pct"] = 100.0 * m["rms_error"][a] / amp
    out[f"{label}.end_stop"] = hit_end_stop(traj, stroke)
    if label == "pulse" and m.get("paper_run") and full_run:  # the decay test needs every plateau
        out["pulse.oscillates"] = oscillates(traj)
    return {k: (_finite(v) if not isinstance(v, bool) else v) for k, v in out.items()}


@dataclass
class SampleTask:
    """``task(sample) -> dict``: a sample's runs through the campaign's system, its metrics.

    ``config``: plain data from :func:`platform_cosim.campaign.engine.prepare` — the
    system, the FMU refs by role, the step, the runs, the stop time, the routing of the
    parameters, the metric patterns to keep, and the traces folder (``None``: no traces)."""

    config: dict

    def __post_init__(self):
        self._keepers: dict = {}  # libraries kept loaded when the task runs outside a worker

    def __getstate__(self):  # a worker gets the config; its plugin keeps the libraries
        return {"config": self.config}

    def __setstate__(self, state):
        self.config = state["config"]
        self._keepers = {}

    def __call__(self, sample: dict) -> dict:
        cfg = self.config
        archives = {role: archive(ref, self._keepers) for role, ref in cfg["fmus"].items()}
        per_role: dict[str, dict] = {role: {} for role in archives}
        for name, value in sample["parameters"].items():
            role, fmi_name = cfg["route"][name]
            per_role[role][fmi_name] = _fmi_value(fmi_name, value)
        mode = _mode_name(per_role)
        tag = f"_{sample['key'][:8]}"
        out: dict = {}
        runs: dict = {}
        if cfg["system"] == "cueing_chain":
            return self._drives(sample, archives, per_role, tag)
        for run in cfg["runs"]:
            label = run if run in RUNS else Path(run).stem
            reference = RUNS[run] if run in RUNS else as_run(run)
            try:
                if cfg["system"] == "two_fmu":
                    params = dict(per_role["controller"])
                    traj = simulate(archives["plant"], archives["controller"], reference, params.pop("mode", None),
                                    h=cfg["step"], plant_parameters=per_role["plant"], controller_parameters=params,
                                    stop_time=cfg["stop_time"], tag=tag)
                else:
                    params = dict(per_role["motion_system"])
                    traj = simulate_motion_system(archives["motion_system"], reference, params.pop("mode", None),
                                                  h=cfg["step"], parameters=params, stop_time=cfg["stop_time"], tag=tag)
            except PlatformError as e:  # the FMU's refusal, with its log lines, named by run
                raise RunFailed(f"{label}: {e}") from e
            m = compute_metrics(traj, reference)
            runs[label] = m
            stroke = float(per_role.get("plant", per_role.get("motion_system", {})).get("stroke", 0.5))
            out.update(run_metrics(label, m, traj, cfg["stop_time"] is None, stroke))
            if cfg.get("traces"):
                folder = Path(cfg["traces"])
                traj.write_csv(folder / f"{sample['index']:06d}_{sample['key']}_{label}.csv")
        end_stop = any(out.get(f"{label}.end_stop") for label in runs)
        out["verdict"] = "end stop" if end_stop else ("oscillates" if out.get("pulse.oscillates") else "stable")
        out.update(checks(runs, out, mode, sample["parameters"], full_runs=cfg["stop_time"] is None))
        keep = cfg["keep"]
        return {k: v for k, v in out.items() if k == "verdict" or k.startswith("check:") or _kept(k, keep)}


    def _drives(self, sample: dict, archives: dict, per_role: dict, tag: str) -> dict:
        """The cueing chain on each recorded drive (:mod:`.drives`): SPEC §9 metrics; the
        verdict is ``end stop`` if the platform touched one (SPEC §9: must never), and a check
        per drive says so."""
        from .drives import drive_metrics, simulate_drive

        cfg = self.config
        head_height = float(per_role["cueing"].get("head_height", archives["cueing"].variable("head_height").start))
        out: dict = {}
        contacts = 0
        for drive in cfg["runs"]:
            label = Path(drive).stem
            try:
                run = simulate_drive(archives["cueing"], archives["motion"], drive, cfg["step"], per_role["cueing"],
                                     per_role["motion"], tag=tag)
            except PlatformError as e:
                raise RunFailed(f"{label}: {e}") from e
            metrics = drive_metrics(label, run, head_height)
            n = int(metrics.get(f"{label}.workspace.end_stop_contacts", 0))
            contacts += n
            out[f"check:§9 {label}: no end-stop contact"] = n == 0
            out.update({k: v for k, v in metrics.items() if _kept(k, cfg["keep"])})
            if cfg.get("traces"):
                run.save(Path(cfg["traces"]) / f"{sample['index']:06d}_{sample['key']}_{label}.npz")
        out["verdict"] = "end stop" if contacts else "stable"
        return out


def _kept(name: str, patterns) -> bool:
    return any(fnmatch.fnmatchcase(name, p) for p in patterns)


def _mode_name(per_role: dict) -> str:
    for params in per_role.values():
        if "mode" in params:
            names = {v: k for k, v in NAMED_VALUES["mode"].items()}
            return names.get(int(params["mode"]), str(params["mode"]))
    return "cascade"  # the FMUs' default mode


def checks(runs: dict, flat: dict, mode: str, parameters: dict, full_runs: bool) -> dict:
    """``check:<requirement>`` → passed, for every requirement that applies to this sample:
    the SPEC §6 minimum results of its paper runs in its mode (full runs only: they are
    defined on them) and issue 14's per-case requirements of its design."""
    out: dict = {}
    if not full_runs:
        return out
    paper = {(label, mode): m for label, m in runs.items() if label in RUNS and m.get("paper_run")}
    for c in minimum_results(paper):
        out[f"check:§6 {c.run}/{c.mode}: {c.quantity} {c.op} {c.threshold:g} {c.unit}"] = bool(c.passed)
    from ..experiments import robustness

    row = robustness.nested_row(flat, parameters)
    if row is not None:
        for generic, _what, passed, _measured in robustness.case_checks(row):
            out[f"check:issue 14 {generic}"] = bool(passed)
    return out


def noop_task(sample: dict) -> dict:
    """A task that does nothing: the scheduling overhead of the benchmark."""
    return {"x": sample.get("index", 0)}


def sleep_task(sample: dict) -> dict:
    """A task that sleeps ``sample["seconds"]`` (tests: a worker killed while it runs)."""
    time.sleep(float(sample.get("seconds", 0.1)))
    return {"slept": float(sample.get("seconds", 0.1)), "pid": os.getpid()}
