"""The cueing tuning's objective, evaluated by the Rust crate: ``platform cueing --objective``.

The objective has one implementation, ``src/cueing/tuning.rs`` (``objective``,
``manoeuvre_cost``): the mean over the manoeuvres of each one's summed RMS perceived error
relative to no motion, with its penalties. This module only talks to it. ``platform cueing
--objective`` reads one candidate per line of stdin (``NAME=VALUE`` assignments, exactly what
``--set`` takes) and answers each with one JSON line, flushed at once; so a worker keeps one
such process for the whole campaign (:class:`ObjectiveProcess`) instead of paying the start-up
(reading every manoeuvre's CSV and running no motion once per manoeuvre) per candidate: 34 ms
of CPU a candidate against 57 ms with a process each, on the four manoeuvres
(docs/cueing-tuning.md, "Performance").

On a cluster the process lives in an :class:`ObjectivePlugin`, a dask ``WorkerPlugin`` that
carries the ``platform`` binary and the manoeuvre CSVs as bytes and writes them into each
worker's local directory, so a worker on another machine (same OS and architecture) needs
neither the repository nor a shared file system. :class:`ObjectiveTask` is the dask task: it
finds its worker's plugin, or, run serially in this process, keeps its own process.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import stat
import subprocess
import threading
from dataclasses import dataclass
from pathlib import Path

from ..errors import PlatformError


class ObjectiveError(PlatformError):
    """``platform cueing --objective`` could not start, or answered with something that is not
    one JSON line per candidate (a candidate the model refuses is a ``failed`` answer instead)."""


@dataclass(frozen=True)
class Knob:
    """A searched parameter of MotionCueing and its range (the search's bounds), from the crate's
    ``KNOBS`` (``platform cueing --knobs``); ``value``: its value with the campaign's ``set``."""

    name: str
    low: float
    high: float
    value: float
    unit: str

    def to_unit(self, value: float) -> float:
        """``value`` as a fraction of the range, clamped to [0, 1] (as the Rust search did)."""
        return min(1.0, max(0.0, (value - self.low) / (self.high - self.low)))

    def from_unit(self, u: float) -> float:
        """The value at fraction ``u`` of the range (clamped), the same formula as the crate's."""
        return self.low + min(1.0, max(0.0, float(u))) * (self.high - self.low)


@dataclass(frozen=True)
class ObjectiveSetup:
    """What a ``platform cueing --objective`` process is started with: the binary, the manoeuvre
    CSVs (their stems name them, and ``braking``/``step_steer`` are sustained cues), the fixed
    ``--set`` parameters and, if the search holds every manoeuvre to its ratio at the start,
    those ratios (``--baseline``, one per manoeuvre); ``preview``: the predictive planner
    (``algorithm = 2``) is given each manoeuvre's cues ahead (``--preview``)."""

    cli: Path
    manoeuvres: tuple[Path, ...]
    sets: tuple[tuple[str, float], ...] = ()
    baseline: tuple[float, ...] | None = None
    preview: bool = False

    def command(self, cli: Path | None = None, manoeuvres: tuple[Path, ...] | None = None) -> list[str]:
        """The command line, with ``cli`` and ``manoeuvres`` where they are on this machine."""
        cmd = [str(cli or self.cli), "cueing", "--objective"]
        for path in manoeuvres or self.manoeuvres:
            cmd += ["--vehicle", str(path)]
        for name, value in self.sets:
            cmd += ["--set", f"{name}={_number(value)}"]
        if self.baseline is not None:
            cmd += ["--baseline", ",".join(_number(r) for r in self.baseline)]
        if self.preview:
            cmd.append("--preview")
        return cmd

    def key(self) -> str:
        """A short hash of everything that decides an answer: the plugin's name on a cluster."""
        h = hashlib.sha256()
        for path in (self.cli, *self.manoeuvres):
            h.update(str(path).encode() + b"\0" + Path(path).read_bytes() + b"\0")
        h.update(json.dumps([self.sets, self.baseline] + ([True] if self.preview else [])).encode())
        return h.hexdigest()[:20]


def _number(value: float) -> str:
    """``value`` as text the crate parses back to the same double (Python's repr is the shortest
    round-tripping form; Rust's ``str::parse::<f64>`` is correctly rounded); an int as an
    int (an Integer parameter such as ``algorithm`` takes no ``2.0``)."""
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    value = float(value)
    if not math.isfinite(value):
        raise ObjectiveError(f"a parameter must be finite, got {value!r}")
    return repr(value)


def candidate_line(params: dict[str, float]) -> str:
    """One stdin line of ``--objective``: the candidate's assignments (empty: the ``--set``)."""
    return " ".join(f"{name}={_number(value)}" for name, value in params.items())


def read_knobs(cli: Path, sets: tuple[tuple[str, float], ...] = ()) -> list[Knob]:
    """The crate's searched parameters and their ranges: ``platform cueing --knobs``."""
    cmd = [str(cli), "cueing", "--knobs"] + [f"--set={n}={_number(v)}" for n, v in sets]
    proc = _run(cmd)
    try:
        knobs = json.loads(proc.stdout)["knobs"]
        return [Knob(k["name"], float(k["min"]), float(k["max"]), float(k["value"]), k["unit"]) for k in knobs]
    except (ValueError, KeyError, TypeError) as e:
        raise ObjectiveError(f"{' '.join(cmd)}: not the knobs' JSON ({e}):\n{proc.stdout[:500]}") from None


def _run(cmd: list[str]) -> subprocess.CompletedProcess:
    if not Path(cmd[0]).is_file():
        raise ObjectiveError(f"{cmd[0]}: no such file (build the CLI: cargo build --release -p pneumatic-platform "
                             "--bin platform, or give tuning.cli)")
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise ObjectiveError(f"{' '.join(cmd)} could not run: {e}") from None
    if proc.returncode != 0:
        raise ObjectiveError(f"{' '.join(cmd)} exited with {proc.returncode}: {proc.stderr.strip()}")
    return proc


class ObjectiveProcess:
    """One ``platform cueing --objective`` process, fed one candidate at a time. Started on first
    use; started again if it died (its last words are in the error). Thread-safe."""

    def __init__(self, command: list[str]):
        self.command = command
        self._proc: subprocess.Popen | None = None
        self._lock = threading.Lock()

    def _start(self) -> subprocess.Popen:
        if not Path(self.command[0]).is_file():
            _run(self.command[:1])  # the "no such file" message
        try:
            return subprocess.Popen(self.command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, bufsize=1)
        except OSError as e:
            raise ObjectiveError(f"{' '.join(self.command)} could not start: {e}") from None

    def evaluate(self, params: dict[str, float]) -> dict:
        """The crate's answer for one candidate: ``status`` ``ok`` with ``objective``,
        ``manoeuvres`` and ``parameters``, or ``failed`` with ``message``."""
        line = candidate_line(params)
        with self._lock:
            if self._proc is None or self._proc.poll() is not None:
                self._proc = self._start()
            try:
                self._proc.stdin.write(line + "\n")
                self._proc.stdin.flush()
                answer = self._proc.stdout.readline()
            except (OSError, ValueError) as e:
                answer, error = "", e
            else:
                error = None
            if not answer:
                proc, self._proc = self._proc, None
                proc.kill()
                stderr = proc.stderr.read() if proc.stderr else ""
                raise ObjectiveError(f"{' '.join(self.command[:3])} ended without an answer "
                                     f"(exit {proc.wait()}{', ' + str(error) if error else ''}): {stderr.strip()[-2000:]}")
        try:
            return json.loads(answer)
        except ValueError as e:
            raise ObjectiveError(f"--objective answered {answer[:300]!r}, not JSON ({e})") from None

    def close(self) -> None:
        with self._lock:
            if self._proc is not None:
                try:
                    self._proc.stdin.close()
                    self._proc.wait(timeout=10)
                except (OSError, subprocess.TimeoutExpired):
                    self._proc.kill()
                    self._proc.wait()
                self._proc = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # pragma: no cover - dask is pinned; serial runs do not need it
    WorkerPlugin = object  # type: ignore[misc,assignment]


class ObjectivePlugin(WorkerPlugin):
    """The objective process of one worker: the binary and the CSVs travel as bytes, are written
    to the worker's local directory at setup, and the process runs from there until teardown."""

    def __init__(self, setup: ObjectiveSetup):
        self.setup_ = setup
        self.name = f"platform-cosim-cueing-objective-{setup.key()}"
        self.files = {"platform": setup.cli.read_bytes(),
                      **{f"{i}/{p.name}": p.read_bytes() for i, p in enumerate(setup.manoeuvres)}}
        self.process: ObjectiveProcess | None = None

    def setup(self, worker) -> None:
        folder = Path(worker.local_directory) / self.name
        for rel, content in self.files.items():
            path = folder / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(path.suffix + f".{os.getpid()}.part")
            tmp.write_bytes(content)
            tmp.replace(path)
        cli = folder / "platform"
        cli.chmod(cli.stat().st_mode | stat.S_IXUSR)
        manoeuvres = tuple(folder / f"{i}/{p.name}" for i, p in enumerate(self.setup_.manoeuvres))
        self.files = {}
        self.process = ObjectiveProcess(self.setup_.command(cli, manoeuvres))

    def teardown(self, worker) -> None:
        if self.process is not None:
            self.process.close()


class ObjectiveTask:
    """The dask task of one candidate: ``sample`` has ``params`` (knob → value) and whatever else
    the row should carry (generation, index); the result is the flat row: the sample's fields,
    ``objective`` and per manoeuvre ``cost.NAME``, ``ratio.NAME``, ``dominant.NAME``,
    ``guard.NAME``, ``contacts.NAME``. A candidate the crate refuses raises
    :class:`ObjectiveError` with its message (the engine records the row as failed)."""

    def __init__(self, setup: ObjectiveSetup, plugin_name: str | None = None):
        self.setup = setup
        self.plugin_name = plugin_name
        self._local: ObjectiveProcess | None = None

    def __getstate__(self):
        return {"setup": self.setup, "plugin_name": self.plugin_name, "_local": None}

    def _process(self) -> ObjectiveProcess:
        if self.plugin_name is not None:
            try:
                from distributed import get_worker

                plugin = get_worker().plugins.get(self.plugin_name)
            except (ImportError, ValueError):  # not in a worker
                plugin = None
            if plugin is not None and plugin.process is not None:
                return plugin.process
        if self._local is None:
            self._local = ObjectiveProcess(self.setup.command())
        return self._local

    def __call__(self, sample: dict) -> dict:
        answer = self._process().evaluate(sample["params"])
        if answer.get("status") != "ok":
            raise ObjectiveError(answer.get("message") or f"--objective answered {answer!r}")
        return self.row(sample, answer)

    @staticmethod
    def row(sample: dict, answer: dict) -> dict:
        """The flat row of ``sample`` (without its ``params``) and the crate's ``answer``."""
        row = {k: v for k, v in sample.items() if k != "params"}
        row.update(answer["parameters"])
        row["objective"] = answer["objective"]
        for m in answer["manoeuvres"]:
            name = m["name"]
            row[f"cost.{name}"] = m["cost"]
            row[f"ratio.{name}"] = m["summed_ratio"]
            row[f"dominant.{name}"] = m["dominant_ratio"]
            row[f"guard.{name}"] = m["guard_active_fraction"]
            row[f"contacts.{name}"] = m["end_stop_contacts"]
        return row

    def close(self) -> None:
        if self._local is not None:
            self._local.close()
            self._local = None
