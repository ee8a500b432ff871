"""MotionCueing.fmu's preview (issue 22, item 2): a drive packed as ``resources/preview.csv`` by
``platform-cosim cueing preview-fmu``, predictive cueing (``algorithm`` = 2) planning against it.

fmpy runs the packed FMU (FMI 2.0 and FMI 3.0) and MotionSystem.fmu (``cascade_ff``) at 1 ms,
Gauss-Seidel, over a committed drive (tests/data/vehicle_cues), after the in-process chain's
3 s warm-up on the drive's first cue; the platform's true motion is scored as the in-process
chain scores it (head kinematics of the true pose after each step, the vestibular models, the
summed RMS perceived error in threshold units against the platform held at home by its
controller), and the figure must be the in-process ``platform cueing --set algorithm=2
--preview`` one.

The tolerance: both sides run the same Rust code on the same inputs (the CSV's decimal numbers
parse to the same doubles, and the master's ``k·h`` is the in-process chain's time), so the
platform's motion is the same; what differs is only the metric's implementation (numpy's
filters and sums here, the crate's there: rounding). Measured on 2026-12-23 (both standards): the
classical washout 3.8e-11 (bump) and 8.7e-12 (braking) relative, the preview 2.1e-10 and 1.9e-10.
``METRIC_TOLERANCE`` = 1e-8 leaves a margin of 50 over the largest for other numpy builds, and is
far below any difference of the figures themselves (the preview's 0.27 against no preview's 0.41
on the bump). :func:`test_the_classical_washout_scores_as_in_process` checks the metric alone,
where nothing else can differ.
"""

from __future__ import annotations

import functools
import json
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from platform_cosim.cueing import metrics as cm
from platform_cosim.cueing.preview_fmu import PREVIEW_ENTRY, DriveError, check_drive, main as preview_main, write_preview_fmu
from platform_cosim.errors import FmuCallError
from platform_cosim.masters.fmu import load_fmu

from conftest import REPO_ROOT

DRIVES = REPO_ROOT / "tests" / "data" / "vehicle_cues"
CUEING = {2: REPO_ROOT / "dist" / "MotionCueing.fmu", 3: REPO_ROOT / "dist" / "fmi3" / "MotionCueing.fmu"}
MOTION = {2: REPO_ROOT / "dist" / "MotionSystem.fmu", 3: REPO_ROOT / "dist" / "fmi3" / "MotionSystem.fmu"}
H = 1e-3  # s: the master at the planner's and the joint loops' period
WARMUP = 3.0  # s: the in-process chain's (src/cueing/evaluation.rs WARMUP)
GRAVITY = 9.81  # the vehicle model's g, as `platform cueing --set gravity=9.81`
#: Relative difference allowed between this metric and the crate's on the same motion (see the
#: module doc for the measured ones).
METRIC_TOLERANCE = 1e-8
CUES = ("f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z")
REFERENCES = ("roll_ref", "pitch_ref", "heave_ref")
POSE = ("roll_true", "pitch_true", "heave_true")


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"missing {path}: build it with `cargo run --release -p fmu-build -- --platforms linux64`", pytrace=False)
    return path


def read_drive(name: str) -> tuple[np.ndarray, np.ndarray]:
    data = np.loadtxt(DRIVES / f"{name}.csv", delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1:]


def run_chain(cueing_fmu: Path, motion_fmu: Path, drive: str, cueing_parameters: dict) -> dict:
    """The chain at 1 ms: warm-up on the drive's first cue, then the drive (each row held until
    the next, as ``Manoeuvre::at``); the platform's true pose at the warm-up's end and after
    each drive step, the cueing's ``solver_fallbacks`` at the end."""
    times, cues = read_drive(drive)
    steps = int(np.floor(times[-1] / H))
    warmup = int(round(WARMUP / H))
    cueing_archive, motion_archive = load_fmu(str(cueing_fmu)), load_fmu(str(motion_fmu))
    cueing = cueing_archive.instantiate("cueing")
    motion = motion_archive.instantiate("motion")
    try:
        cueing.initialize(cueing_parameters)
        motion.initialize({"mode": 3})
        to_cueing, to_motion = cueing.real_writer(CUES), motion.real_writer(REFERENCES)
        references, pose = cueing.real_reader(REFERENCES), motion.real_reader(POSE)
        poses = np.empty((steps + 1, 3))
        row = 0
        for k in range(warmup + steps):
            if k >= warmup:
                t_drive = (k - warmup) * H
                while row + 1 < len(times) and times[row + 1] <= t_drive + 1e-12:
                    row += 1
            to_cueing(cues[row])
            cueing.do_step(k * H, H)
            to_motion(references())
            motion.do_step(k * H, H)
            if k + 1 >= warmup:
                poses[k + 1 - warmup] = pose()
        fallbacks = float(cueing.real_reader(["solver_fallbacks"])()[0])
    finally:
        cueing.free()
        motion.free()
    vehicle = np.array([cues[np.searchsorted(times, k * H + 1e-12, side="right") - 1] for k in range(steps)])
    return {"poses": poses, "vehicle": vehicle, "fallbacks": fallbacks}


def held_at_home(motion_fmu: Path, steps: int) -> np.ndarray:
    """No motion: MotionSystem with references 0, warm-up then ``steps`` steps; the poses as
    :func:`run_chain` records them."""
    motion = load_fmu(str(motion_fmu)).instantiate("home")
    try:
        motion.initialize({"mode": 3})
        motion.real_writer(REFERENCES)([0.0, 0.0, 0.0])
        pose = motion.real_reader(POSE)
        warmup = int(round(WARMUP / H))
        poses = np.empty((steps + 1, 3))
        for k in range(warmup + steps):
            motion.do_step(k * H, H)
            if k + 1 >= warmup:
                poses[k + 1 - warmup] = pose()
    finally:
        motion.free()
    return poses


@functools.cache
def head_height() -> float:
    """MotionCueing's default ``head_height``, which the in-process chain uses too."""
    from platform_cosim.cueing.manoeuvres import cueing_parameter

    return cueing_parameter(_require(CUEING[2]), "head_height")


def simulator_cues(poses: np.ndarray) -> dict:
    """The head cues of the poses after each step, the head at rest at the first (the
    warm-up's end), as the crate's ``HeadKinematics::at_rest`` then ``next``."""
    cues = cm.head_cues(poses[:, 0], poses[:, 1], poses[:, 2], H, head_height(), g=GRAVITY)
    return {k: v[1:] for k, v in cues.items()}


def summed(vehicle: np.ndarray, simulator: dict) -> float:
    v = {c: vehicle[:, i] for i, c in enumerate(CUES)}
    per_axis = cm.perceived_python(v, simulator, H, vehicle_g=GRAVITY, simulator_g=GRAVITY)
    thresholds = {a: cm.FALSE_CUE_FORCE if a.startswith("f_") else cm.FALSE_CUE_RATE for a in cm.AXES}
    return sum(per_axis[a]["rms_perceived_error"] / thresholds[a] for a in cm.AXES)


def fmu_ratio(run: dict, home: np.ndarray) -> float:
    return summed(run["vehicle"], simulator_cues(run["poses"])) / summed(run["vehicle"], simulator_cues(home))


def in_process_ratio(cli: Path, drive: str, *settings: str, preview: bool = False) -> float:
    cmd = [str(cli), "cueing", "--json", "--set", f"gravity={GRAVITY}", "--vehicle", str(DRIVES / f"{drive}.csv")]
    for s in settings:
        cmd += ["--set", s]
    if preview:
        cmd.append("--preview")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    m = json.loads(out)["manoeuvres"][0]
    return m["summed_perceived_error"] / m["summed_no_motion"]


@pytest.fixture(scope="module")
def packed(tmp_path_factory) -> dict:
    """(standard, drive) → MotionCueing with the drive packed, by the user tool."""
    out = tmp_path_factory.mktemp("preview")
    result = {}
    for standard, fmu in CUEING.items():
        for drive in ("braking", "bump"):
            path = out / f"fmi{standard}" / f"MotionCueing-{drive}.fmu"
            assert preview_main(["--drive", str(DRIVES / f"{drive}.csv"), "--out", str(path),
                                 "--fmu", str(_require(fmu))]) == 0
            result[standard, drive] = path
    return result


@pytest.fixture(scope="module")
def homes() -> dict:
    return {(standard, drive): held_at_home(_require(MOTION[standard]), int(np.floor(read_drive(drive)[0][-1] / H)))
            for standard in MOTION for drive in ("braking", "bump")}


@pytest.mark.parametrize("standard", [2, 3])
def test_the_classical_washout_scores_as_in_process(standard, homes, cli_path):
    """The calibration of ``METRIC_TOLERANCE``: algorithm 1, no preview, where the FMU chain
    and the in-process chain share everything but the metric's implementation."""
    run = run_chain(_require(CUEING[standard]), _require(MOTION[standard]), "bump", {"gravity": GRAVITY})
    ours, theirs = fmu_ratio(run, homes[standard, "bump"]), in_process_ratio(cli_path, "bump")
    assert ours == pytest.approx(theirs, rel=METRIC_TOLERANCE), (ours, theirs)


@pytest.mark.parametrize("drive", ["braking", "bump"])
@pytest.mark.parametrize("standard", [2, 3])
def test_the_packed_preview_gives_the_in_process_preview_figures(standard, drive, packed, homes, cli_path):
    parameters = {"gravity": GRAVITY, "algorithm": 2, "preview": True, "preview_start": WARMUP}
    run = run_chain(packed[standard, drive], _require(MOTION[standard]), drive, parameters)
    ours = fmu_ratio(run, homes[standard, drive])
    with_preview = in_process_ratio(cli_path, drive, "algorithm=2", preview=True)
    without = in_process_ratio(cli_path, drive, "algorithm=2")
    assert ours == pytest.approx(with_preview, rel=METRIC_TOLERANCE), (ours, with_preview)
    # The preview helps (the bump: 0.170 against 0.305 without, measured with session 28's
    # tuning and the planner's terminal weight on the otoliths and preview lead; braking 0.29
    # against 0.39).
    assert ours < without, f"{drive}: the preview ({ours:.3f}) does not beat no preview ({without:.3f})"
    assert run["fallbacks"] == 0


def test_without_the_parameter_the_packed_drive_is_ignored(packed, homes, cli_path):
    """The same packed FMU with ``preview`` false plans as without preview."""
    run = run_chain(packed[2, "bump"], _require(MOTION[2]), "bump", {"gravity": GRAVITY, "algorithm": 2})
    ours = fmu_ratio(run, homes[2, "bump"])
    assert ours == pytest.approx(in_process_ratio(cli_path, "bump", "algorithm=2"), rel=METRIC_TOLERANCE)


def _initialization_error(fmu: Path, parameters: dict) -> str:
    instance = load_fmu(str(fmu)).instantiate("bad")
    try:
        with pytest.raises(FmuCallError) as raised:
            instance.initialize(parameters)
    finally:
        instance.free()
    return str(raised.value)


@pytest.mark.parametrize("standard", [2, 3])
def test_a_missing_or_bad_drive_is_an_error_at_initialization_naming_the_file_and_line(standard, tmp_path):
    fmu = _require(CUEING[standard])
    parameters = {"algorithm": 2, "preview": True}
    message = _initialization_error(fmu, parameters)
    assert "ExitInitializationMode" in message and PREVIEW_ENTRY in message and "cannot be read" in message, message
    # A bad line, packed by hand (the tool refuses it): the FMU names the line.
    good = (DRIVES / "bump.csv").read_text().splitlines()
    good[5] = good[5].replace(",", ",x", 1)
    bad = tmp_path / "bad.fmu"
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(bad, "w") as copy:
        for item in source.infolist():
            copy.writestr(item, source.read(item.filename))
        copy.writestr(PREVIEW_ENTRY, "\n".join(good) + "\n")
    message = _initialization_error(bad, parameters)
    assert PREVIEW_ENTRY in message and "line 6" in message, message
    # The classical washout with the parameter set reads the drive too: asked for, it must exist.
    assert PREVIEW_ENTRY in _initialization_error(fmu, {"preview": True})


def test_the_tool_checks_the_drive_as_the_fmu_reads_it(tmp_path):
    text = (DRIVES / "bump.csv").read_text()
    assert check_drive(text) == len(text.splitlines()) - 1
    lines = text.splitlines()
    cases = {
        "header": ("time,f_x\n" + "\n".join(lines[1:]), "line 1"),
        "value": ("\n".join(lines[:3] + [lines[3].replace(",", ",nope", 1)] + lines[4:]), "line 4"),
        "count": ("\n".join(lines[:2] + [lines[2] + ",1"] + lines[3:]), "line 3: 8 values"),
        "order": ("\n".join(lines[:2] + [lines[3], lines[2]] + lines[4:]), "line 4: time"),
        "negative": ("\n".join([lines[0], "-1" + lines[1][lines[1].index(","):]] + lines[2:]), "line 2"),
        "infinite": ("\n".join(lines[:2] + ["inf" + lines[2][lines[2].index(","):]] + lines[3:]), "not finite"),
        "underscore": ("\n".join(lines[:2] + ["1_0" + lines[2][lines[2].index(","):]] + lines[3:]), "line 3"),
        "short": ("\n".join(lines[:2]), "fewer than two"),
    }
    for case, (bad, needle) in cases.items():
        with pytest.raises(DriveError, match=needle):
            check_drive(bad)
        path = tmp_path / f"{case}.csv"
        path.write_text(bad)
        assert preview_main(["--drive", str(path), "--out", str(tmp_path / f"{case}.fmu"),
                             "--fmu", str(_require(CUEING[2]))]) == 1, case
        assert not (tmp_path / f"{case}.fmu").exists(), case


def test_the_tool_replaces_a_packed_drive_and_refuses_another_fmu(tmp_path):
    first = write_preview_fmu(_require(CUEING[3]), DRIVES / "bump.csv", tmp_path / "a.fmu")
    second = write_preview_fmu(first, DRIVES / "braking.csv", tmp_path / "b.fmu")
    with zipfile.ZipFile(second) as z, zipfile.ZipFile(_require(CUEING[3])) as original:
        names = z.namelist()
        assert names.count(PREVIEW_ENTRY) == 1
        assert z.read(PREVIEW_ENTRY).decode() == (DRIVES / "braking.csv").read_text()
        assert sorted(set(names) - {PREVIEW_ENTRY}) == sorted(original.namelist())
        for name in original.namelist():
            assert z.read(name) == original.read(name), name
    assert preview_main(["--drive", str(DRIVES / "bump.csv"), "--out", str(tmp_path / "c.fmu"),
                         "--fmu", str(_require(MOTION[2]))]) == 2


def test_the_tool_is_the_platform_cosim_cueing_subcommand(tmp_path):
    from platform_cosim.cli import main

    out = tmp_path / "MotionCueing-bump.fmu"
    assert main(["cueing", "preview-fmu", "--drive", str(DRIVES / "bump.csv"), "--out", str(out),
                 "--fmu", str(_require(CUEING[2]))]) == 0
    with zipfile.ZipFile(out) as z:
        assert z.read(PREVIEW_ENTRY).decode() == (DRIVES / "bump.csv").read_text()
