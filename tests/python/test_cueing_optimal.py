"""The bound of motion cueing (issue 22 item 1, :mod:`platform_cosim.cueing.optimal`), on a
short drive (the first 2 s of the bump: the vehicle cruising, then f_z +3/−3 m/s²):

* the identified model of MotionSystem fits the FMU's responses to an excitation it was not
  fitted on, and is cached by content;
* the bound is feasible, verified through MotionSystem.fmu (here re-run and re-scored
  independently of the module's own verification), respects the workspace, and beats the
  classical washout (MotionCueing.fmu → MotionSystem.fmu) and no motion on the same drive;
* the program's pieces: its vestibular filters are the metric's, its cue Jacobian the head
  kinematics' derivative; bad CSV input is a clear error.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from conftest import REPO_ROOT
from platform_cosim.cueing import metrics as cm
from platform_cosim.cueing.optimal import optimal_cueing, read_vehicle_csv, spline
from platform_cosim.cueing.optimal.classical import classical
from platform_cosim.cueing.optimal.plant_runs import run_motion_system
from platform_cosim.cueing.optimal.problem import (MARGIN, RATE_FRACTION, THRESHOLDS, cue_jacobian,
                                                   organ_state_space, sim_cues)
from platform_cosim.errors import ArgumentError

#: the module (the package exports its function ``identify`` under the same name)
idf = importlib.import_module("platform_cosim.cueing.optimal.identify")

DIST = REPO_ROOT / "dist"
MOTION = DIST / "MotionSystem.fmu"
CUEING = DIST / "MotionCueing.fmu"
DRIVE_CSV = REPO_ROOT / "tests" / "data" / "vehicle_cues" / "bump.csv"
SECONDS = 2.0
HEAD = 0.6


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("bound-cache")


@pytest.fixture(scope="module")
def model(cache):
    for f in (MOTION, CUEING):
        if not f.is_file():
            pytest.fail(f"missing {f}: cargo run --release -p fmu-build", pytrace=False)
    return idf.identify(MOTION, cache_dir=cache, log=lambda *_: None)


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    # the short drive written as a vehicle-cue CSV, so the CSV path is the one under test
    lines = DRIVE_CSV.read_text().splitlines()
    keep = [lines[0]] + [ln for ln in lines[1:] if float(ln.split(",")[0]) <= SECONDS + 1e-9]
    path = tmp_path_factory.mktemp("drive") / "short_bump.csv"
    path.write_text("\n".join(keep) + "\n")
    return read_vehicle_csv(path)


@pytest.fixture(scope="module")
def bound(model, drive):
    return optimal_cueing(drive, MOTION, HEAD, name="short bump", model=model, refinements=1, log=lambda *_: None)


def test_the_identified_model_fits_the_fmu_on_an_excitation_it_was_not_fitted_on(model):
    c = idf.excitation(10.0, seed=4242)
    y, _ = idf.responses(MOTION, c)
    err = idf.nrmse(model.respond(c), y)
    assert max(np.abs(np.linalg.eigvals(model.A))) < 1.0
    assert max(err.values()) < 0.03, err
    # and it is not trivially so: the platform at rest (the model answering 0) misses everything
    assert max(idf.nrmse(np.zeros_like(y), y).values()) == pytest.approx(1.0)


def test_the_identification_is_cached_by_content(model, cache):
    files = list(cache.glob("model-*.npz"))
    assert len(files) == 1
    again = idf.identify(MOTION, cache_dir=cache, log=lambda *_: pytest.fail("identified again"))
    assert np.array_equal(again.A, model.A) and again.fit == model.fit


def test_the_bound_is_verified_through_the_fmu_and_respects_the_workspace(bound, drive):
    s = bound.verified.safety
    assert bound.safe
    assert s["stroke_margin_violations"] == 0 and s["speed_violations"] == 0 and s["end_stop_contacts"] == 0
    # the spline is inside cascade_ff's shaper limits everywhere (so the FMU saw no reshaping)
    speed, acc, jerk = spline.derivative_bounds(bound.control_points)
    assert np.all(speed <= idf.SPEED_LIMIT) and np.all(acc <= idf.ACCELERATION_LIMIT) and np.all(jerk <= idf.JERK_LIMIT)
    # re-run the optimum through the FMU and score it here, independently of verify()
    run = run_motion_system(MOTION, spline.evaluate(bound.control_points))
    n = len(drive["f_x"])
    pose = run.pose[::spline.SUBSAMPLES][:n]
    sim = cm.head_cues(pose[:, 0], pose[:, 1], pose[:, 2], 0.01, HEAD)
    ours = cm.PERCEIVED(drive, sim, 0.01)
    none = cm.PERCEIVED(drive, cm.no_motion(drive), 0.01)
    ratio = sum(ours[a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES) / sum(
        none[a]["rms_perceived_error"] / THRESHOLDS[a] for a in cm.AXES)
    assert ratio == pytest.approx(bound.ratio, rel=1e-9)
    q = run.strokes
    assert q.min() >= MARGIN and q.max() <= 0.5 - MARGIN
    assert np.abs(np.diff(q, axis=0)).max() / 1e-3 < 1.2 * RATE_FRACTION * idf.V_MAX  # 1 ms, quantisation included
    # the platform moved: the bound is not no motion in disguise
    assert np.abs(pose[:, 2]).max() > 5e-3


def test_the_bound_beats_the_classical_washout_and_no_motion(bound, drive):
    washout = classical(drive, CUEING, MOTION, HEAD)
    assert bound.ratio < 1.0
    assert bound.ratio < washout["ratio"], (bound.ratio, washout["ratio"])
    # re-linearised around the FMU's own motion, the program predicts the FMU better than at home
    first, refined = bound.history[0], bound.history[1]
    assert abs(refined["predicted_ratio"] - refined["verified_ratio"]) < abs(first["predicted_ratio"] - first["verified_ratio"])
    assert bound.predicted_ratio == pytest.approx(bound.ratio, rel=0.25)
    # the dominant axis of a bump is f_z: there the bound must be the better one
    assert bound.verified.metrics["f_z"]["rms_perceived_error"] < washout["axes"]["f_z"]["rms_perceived_error"]


def test_the_programs_filters_are_the_metrics_and_its_jacobian_the_head_kinematics_derivative():
    rng = np.random.default_rng(3)
    x = np.concatenate([[0.0], np.cumsum(rng.standard_normal(799)) * 0.01])
    for axis in cm.AXES:
        A, B, C, D = organ_state_space(axis, 0.01)
        z, y = np.zeros(A.shape[0]), []
        for xk in x:
            y.append(float((C @ z)[0] + D[0, 0] * xk))
            z = A @ z + B[:, 0] * xk
        assert np.allclose(y, cm.perceive(x, cm.organ_for(axis), 0.01), atol=1e-10), axis
    k = np.arange(200)
    pose = np.column_stack([0.2 * np.sin(0.05 * k), 0.25 * np.cos(0.03 * k) - 0.25, 0.05 * np.sin(0.1 * k)])
    J = cue_jacobian(pose, 0.01, HEAD)
    d = rng.standard_normal(pose.shape) * 1e-6
    exact = (sim_cues(pose + d, 0.01, HEAD) - sim_cues(pose, 0.01, HEAD)).ravel(order="F")
    assert np.abs(J @ d.ravel(order="F") - exact).max() < 1e-3 * np.abs(exact).max()


def test_a_bad_vehicle_csv_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,f_x,f_y\n0,0,0\n0.01,0,0\n")
    with pytest.raises(ArgumentError, match="missing column"):
        read_vehicle_csv(bad)
    bad.write_text("time,f_x,f_y,f_z,omega_x,omega_y,omega_z\n" + "".join(
        f"{k * 0.01},{'nan' if k == 5 else 0},0,9.81,0,0,0\n" for k in range(20)))
    with pytest.raises(ArgumentError, match="finite"):
        read_vehicle_csv(bad)
    with pytest.raises(ArgumentError, match="not found"):
        read_vehicle_csv(tmp_path / "none.csv")
    assert math.isfinite(sum(read_vehicle_csv(DRIVE_CSV)["f_z"]))


def test_the_cueing_report_puts_the_bound_beside_the_washout():
    from platform_cosim.cueing.manoeuvres import bound_markdown, summed_ratio

    axes = {a: {"rms_perceived_error": 0.1 * (i + 1), "correlation": 0.5} for i, a in enumerate(cm.AXES)}
    none = {a: {"rms_perceived_error": 0.4 * (i + 1), "correlation": float("nan")} for i, a in enumerate(cm.AXES)}
    result = {"platform": axes, "no_motion": none}
    expected = sum(0.1 * (i + 1) / THRESHOLDS[a] for i, a in enumerate(cm.AXES)) / sum(
        0.4 * (i + 1) / THRESHOLDS[a] for i, a in enumerate(cm.AXES))
    assert summed_ratio(result) == pytest.approx(expected)
    bound = {"ratio": 0.125, "safe": True, "axes": {a: {"rms_perceived_error": 0.01, "correlation": 0.99} for a in cm.AXES}}
    md = bound_markdown({"braking": result}, {"braking": bound})
    assert f"| braking | {expected:.3f} | 0.125 | {expected / 0.125:.1f}× | yes |" in md
    assert md.count("| braking | ") == 1 + len(cm.AXES)
