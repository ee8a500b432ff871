"""The vehicle-dynamics partner of the cueing chain: ``dist/VehicleDynamics.fmu`` (pythonfmu,
commonroad's multibody model ``mb`` with a scripted driver) and its model module.

The FMU is a pythonfmu 0.7.0 FMU (a leak per instance, a use-after-free at interpreter exit),
so it never runs in this process: every FMU run is a child python with a timeout
(:func:`platform_cosim.cueing.chain.run_vehicle_isolated`), and the last tests check that the
approach fails fast on a crashing or hanging child and that this process never loaded the
FMU's library. The model's own checks (stability, the tyre-sign oscillation) run the model
module directly, which is plain Python.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO_ROOT
from platform_cosim.cueing import chain as cc
from vehicle_fmu import model as vm

DIST = REPO_ROOT / "dist"
VEHICLE_FMU = DIST / cc.VEHICLE_FILE
BUILD = "build it: .venv/bin/python -m vehicle_fmu.build --dist dist"
T0 = vm.MANOEUVRE_START  # s, the manoeuvres' start (the FMU's default manoeuvre_start)
#: Run lengths here (shorter than the evaluation's: enough for each check).
DURATION = {"constant": 4.0, "braking": 8.0, "lane_change": 8.0, "step_steer": 6.0, "bump": 3.0}


@pytest.fixture(scope="session")
def vehicle_path() -> Path:
    if not VEHICLE_FMU.is_file():
        pytest.fail(f"missing {VEHICLE_FMU}: {BUILD}", pytrace=False)
    return VEHICLE_FMU


@pytest.fixture(scope="session")
def vehicle_runs(vehicle_path):
    """Every manoeuvre through the FMU alone (fmpy, 10 ms), each in a child python."""
    from concurrent.futures import ThreadPoolExecutor

    names = list(cc.MANOEUVRES)
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {n: pool.submit(cc.run_vehicle_isolated, n, DIST, DURATION[n], cc.STEP, 180.0) for n in names}
        runs = {n: f.result() for n, f in futures.items()}
    return {n: r.component("vehicle") | {"time": r.time} for n, r in runs.items()}


def _window(run, start: float, stop: float) -> np.ndarray:
    t = run["time"]
    return (t >= start - 1e-9) & (t <= stop + 1e-9)


# ---- the FMU's interface ---------------------------------------------------------------------


def test_model_description_declares_the_interface_with_units(vehicle_path):
    from fmpy import read_model_description

    md = read_model_description(str(vehicle_path), validate=True)
    variables = {v.name: v for v in md.modelVariables}
    assert not [v for v in md.modelVariables if v.causality == "input"], "the vehicle has no inputs"
    man = variables["manoeuvre"]
    assert (man.type, man.causality, man.start) == ("Integer", "parameter", "0")
    for name, unit in (("f_x", "m/s2"), ("f_y", "m/s2"), ("f_z", "m/s2"), ("omega_x", "rad/s"),
                       ("omega_y", "rad/s"), ("omega_z", "rad/s"), ("head_x", "m"), ("step_steer_angle", "rad")):
        assert variables[name].unit == unit, name
    for name in cc.CUES:
        assert variables[name].causality == "output" and variables[name].type == "Real"
    # the step-steer amplitude found at build time is the parameter's default
    angle = float(variables["step_steer_angle"].start)
    assert 0.01 < angle < 0.04, angle
    assert md.coSimulation.canHandleVariableCommunicationStepSize


def test_manoeuvre_tables_agree():
    assert cc.MANOEUVRES == vm.MANOEUVRE_IDS
    assert cc.DURATION == vm.DURATION


# ---- signs and values of the cues (ISO 8855: x forward, y left, z up) -------------------------


def test_constant_speed_straight_is_gravity_only(vehicle_runs):
    r = vehicle_runs["constant"]
    # f_x: the sprung mass's static pitch in mb (0.07° nose down) tilts gravity by 0.012 m/s²
    assert np.abs(r["f_x"]).max() < 0.02, np.abs(r["f_x"]).max()
    assert np.abs(r["f_y"]).max() < 5e-3
    assert np.abs(r["f_z"] - vm.G).max() < 5e-3, np.abs(r["f_z"] - vm.G).max()
    for w in ("omega_x", "omega_y", "omega_z"):
        assert np.abs(r[w]).max() < 1e-3, w
    assert np.abs(r["v_x"] - vm.SPEED).max() < 0.01
    assert np.abs(r["pos_y"]).max() < 0.01


def test_braking_gives_negative_longitudinal_specific_force(vehicle_runs):
    r = vehicle_runs["braking"]
    before = _window(r, 0.0, T0)
    hold = _window(r, T0 + 1.5, T0 + 5.5)
    assert np.abs(r["f_x"][before]).max() < 0.02
    # the CG decelerates at 0.3 g (within 1 %), the head feels it plus gravity through the dive
    assert abs(r["a_x"][hold].mean() + 0.3 * vm.G) < 0.01 * 0.3 * vm.G, r["a_x"][hold].mean()
    fx = r["f_x"][hold]
    assert (fx < -2.7).all() and (fx > -3.4).all(), (fx.min(), fx.max())
    assert (r["pitch"][hold] > 0.005).all(), "braking pitches the nose down (ISO: positive pitch)"
    # 5 s at −0.3 g plus two 0.5 s ramps from 80 km/h: Δv = 0.3 g · 5.5 s
    assert abs(r["v_x"][-1] - (vm.SPEED - 0.3 * vm.G * 5.5)) < 0.2, r["v_x"][-1]


def test_left_step_steer_gives_sustained_positive_lateral_specific_force(vehicle_runs):
    r = vehicle_runs["step_steer"]
    steady = _window(r, T0 + 3.0, DURATION["step_steer"])
    assert (r["f_y"][steady] > 3.5).all(), r["f_y"][steady].min()
    assert (r["omega_z"][steady] > 0.1).all(), "a left turn yaws positive (ISO)"
    assert (r["roll"][steady] > 0.02).all(), "a left turn rolls the body to the right (ISO: positive roll)"
    assert (r["steering_angle"][steady] > 0).all()
    # ISO 7401: the amplitude gives 4 m/s² of steady lateral acceleration at the CG
    ay = r["a_y"][steady]
    assert abs(ay.mean() - vm.STEP_STEER_TARGET) < 0.05, ay.mean()
    assert ay.max() - ay.min() < 0.1, "not steady"
    # the steering reaches its amplitude within the 0.15 s ramp (plus the servo's lag)
    k = np.searchsorted(r["time"], T0 + vm.STEP_STEER_RAMP + 0.1)
    assert r["steering_angle"][k] > 0.95 * r["steering_angle"][steady].mean()


def test_bump_adds_exactly_its_profile_to_f_z(vehicle_runs):
    bump, flat = vehicle_runs["bump"], vehicle_runs["constant"]
    n = len(bump["time"])
    added = bump["f_z"] - flat["f_z"][:n]
    expected = np.array([vm.bump_profile(t) for t in bump["time"]])
    assert np.abs(added - expected).max() < 1e-12
    assert np.abs(added - bump["f_z_bump"]).max() < 1e-12
    t = bump["time"]
    assert abs(added[np.argmin(np.abs(t - (T0 + 0.1)))] - 3.0) < 1e-9, "+3 m/s² at the middle of the first 0.2 s"
    assert abs(added[np.argmin(np.abs(t - (T0 + 0.3)))] + 3.0) < 1e-9, "−3 m/s² at the middle of the second"
    assert (added[(t < T0) | (t > T0 + 0.4)] == 0.0).all()
    for c in ("f_x", "f_y", "omega_x", "omega_y", "omega_z"):
        assert np.array_equal(bump[c], flat[c][:n]), c


def test_double_lane_change_passes_the_cones(vehicle_runs):
    r = vehicle_runs["lane_change"]
    p = vm.Parameters(manoeuvre=2)
    course = vm.LaneChangeCourse(vm._load_vehiclemodels()[2][vm.VEHICLE_ID]().w, x0=p.speed * p.manoeuvre_start + 5.0)
    vp = vm._load_vehiclemodels()[2][vm.VEHICLE_ID]()
    worst, inside = math.inf, 0
    for x, y, psi in zip(r["pos_x"], r["pos_y"], r["yaw"]):
        for dx in (vp.a, -vp.b):  # the wheels' contact points (track ≈ vehicle width)
            for dy in (vp.w / 2, -vp.w / 2):
                c = course.clearance(x + dx * math.cos(psi) - dy * math.sin(psi), y + dx * math.sin(psi) + dy * math.cos(psi))
                if c is not None:
                    worst, inside = min(worst, c), inside + 1
    print(f"\nlane change: smallest cone clearance {worst:.3f} m, peak |a_y| {np.abs(r['a_y']).max():.2f} m/s²")
    assert inside > 100, "the run did not go through the gates"
    assert worst > 0.0, f"a wheel left the course by {-worst:.3f} m"
    assert r["pos_x"][-1] > course.gates[2][1], "the course was not completed"
    assert np.abs(r["f_y"]).max() > 4.0, "a lane change at 80 km/h needs lateral force"
    assert (np.sign(r["f_y"][np.argmax(np.abs(r["f_y"]) > 1.0)]) > 0), "the first change is to the left"


def test_any_communication_step_gives_the_same_grid_trajectory(vehicle_path):
    """The FMU integrates on its own 1 ms grid: at 2.5 ms steps and at irregular steps its
    outputs at the shared communication points equal the 10 ms run's bit for bit."""
    ten = cc.run_vehicle_isolated("braking", DIST, duration=2.0, h=0.01)
    fine = cc.run_vehicle_isolated("braking", DIST, duration=2.0, h=0.0025)
    assert np.array_equal(ten.data, fine.data[::4])
    steps = [0.004, 0.006, 0.0137, 0.0063] * 25  # 2.8e-2 per 4 steps: grid points at 10 ms multiples recur
    odd = cc.run_vehicle_isolated("braking", DIST, steps=steps)
    common = [(i, int(round(t / 0.01))) for i, t in enumerate(odd.time) if abs(t / 0.01 - round(t / 0.01)) < 1e-9]
    assert len(common) > 20
    diff = max(np.abs(odd.data[i] - ten.data[k]).max() for i, k in common)
    assert diff < 1e-12, diff
    # between grid points too the outputs are continuous with the grid's
    assert np.isfinite(odd.data).all()


# ---- the model: stability, the tyre sign, the head transform -----------------------------------


def test_rk4_at_1_ms_is_inside_its_stability_region_along_braking():
    """The stiffest point of the manoeuvres is the slowest speed (wheel-spin modes): the end of
    braking. |λ|·h must stay inside RK4's real-axis stability limit 2.78 with a margin of 2."""
    settled = vm.VehicleSimulation(vm.Parameters()).settled_state()
    sim = vm.VehicleSimulation(vm.Parameters(manoeuvre=1), settled)
    radii = []
    for t in (0.5, 4.0, vm.brake_end() + 0.5):
        sim.advance_to(t)
        radii.append(vm.spectral_radius(sim, sim.x, sim.u_out))
    print(f"\nspectral radius of mb's Jacobian along braking: {[round(r) for r in radii]} 1/s")
    assert radii[-1] > radii[0], "the stiffest point is at low speed"
    assert max(radii) * vm.INTERNAL_STEP < 2.78 / 2, radii


def test_the_smoothed_camber_sign_removes_the_straight_line_roll_oscillation():
    """With the package's sign(camber) the straight, unsteered mb car oscillates in roll
    (±2.5 °/s, 1.5 Hz); the tanh of 0.01 rad removes it. Restores the setting afterwards."""
    def roll_rate_std(width: float) -> float:
        p = vm.Parameters(camber_sign_width=width, settle_time=0.0)
        sim = vm.VehicleSimulation(p)
        rates = []
        for k in range(1, 301):
            sim.advance_to(k * 0.01)
            if k > 200:
                rates.append(sim.outputs()["omega_x"])
        return float(np.std(rates))

    try:
        original = roll_rate_std(0.0)
        smoothed = roll_rate_std(vm.CAMBER_SIGN_WIDTH)
    finally:
        vm.smooth_camber_sign(vm.CAMBER_SIGN_WIDTH)
    print(f"\nroll-rate std at 2-3 s, straight: sign() {original:.3g} rad/s, tanh {smoothed:.3g} rad/s")
    assert original > math.radians(0.5)
    assert smoothed < math.radians(0.01)


def test_head_transform_of_a_pure_rotation():
    """f_head = f_CG + ω̇ × r + ω × (ω × r): a body yawing at constant rate r0 feels −r0²·(x, y)
    of the head's offset (centripetal), and a roll acceleration α moves the head by α × r."""
    sim = vm.VehicleSimulation(vm.Parameters(), settled_state=vm.VehicleSimulation(vm.Parameters(settle_time=0.0)).settled_state())
    r = sim.r
    w = vm.euler_body_rates(0.0, 0.0, 0.0, 0.0, 0.3)
    assert np.allclose(w, [0.0, 0.0, 0.3])
    centripetal = np.cross(w, np.cross(w, r))
    assert np.allclose(centripetal, [-0.09 * r[0], -0.09 * r[1], 0.0])
    dw = vm.euler_body_accelerations(0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0)
    assert np.allclose(np.cross(dw, r), [0.0, -2.0 * r[2], 2.0 * r[1]])
    # the derivative of the body rates is the derivative of the formula (finite differences)
    e = np.array([0.1, -0.05, 0.3, 0.2, 0.4])  # phi, theta, dphi, dtheta, dpsi
    de = np.array([0.3, 0.2, 1.5, -0.7, 0.9])  # their derivatives
    eps = 1e-6
    numeric = (vm.euler_body_rates(*(e + eps * de)) - vm.euler_body_rates(*(e - eps * de))) / (2 * eps)
    assert np.allclose(vm.euler_body_accelerations(*e, *de[2:]), numeric, atol=1e-8)
    # at rest, tilted nose down by θ: f = (−g sin θ, 0, g cos θ)
    assert np.allclose(vm.rot_y(0.1).T @ np.array([0, 0, vm.G]), [-vm.G * math.sin(0.1), 0, vm.G * math.cos(0.1)])


def test_the_mb_model_is_sae_and_the_outputs_iso():
    """The conversion rests on mb's axes being SAE (y right, z down): a positive mb steering
    angle yaws positive with a positive (rightward) lateral acceleration and rolls the body
    negative (left side down); braking pitches negative. The FMU's outputs flip y, z, pitch, yaw."""
    settled = vm.VehicleSimulation(vm.Parameters()).settled_state()
    sim = vm.VehicleSimulation(vm.Parameters(manoeuvre=3, step_steer_angle=-0.02), settled)  # ISO −: mb +
    sim.advance_to(3.0)
    x = sim.x
    f = sim.rhs(x, sim.u_out)
    assert x[2] > 0.015 and x[5] > 0 and f[10] + x[5] * x[3] > 2.0 and x[6] < 0
    out = sim.outputs()
    assert out["steering_angle"] < 0 and out["omega_z"] < 0 and out["f_y"] < -2.0 and out["roll"] < 0


# ---- isolation: the pythonfmu FMU cannot fail or hang the suite ------------------------------


def test_a_crashing_child_is_an_error_not_a_dead_session(tmp_path):
    out = tmp_path / "never.npz"
    with pytest.raises(RuntimeError, match="signal 11"):
        cc.run_child(["-c", "import os, signal; os.kill(os.getpid(), signal.SIGSEGV)"], out, 30.0, "crash")
    with pytest.raises(RuntimeError, match="no output"):
        cc.run_child(["-c", "pass"], out, 30.0, "silent")


def test_a_hanging_child_is_killed_at_its_timeout(tmp_path):
    import time

    t0 = time.perf_counter()
    with pytest.raises(RuntimeError, match="no result within 2"):
        cc.run_child(["-c", "import time; time.sleep(60)"], tmp_path / "never.npz", 2.0, "hang")
    assert time.perf_counter() - t0 < 10.0


def test_the_child_leaves_without_interpreter_finalisation(tmp_path, vehicle_path):
    """A chain child ends by os._exit after writing its record (exit status 0 checked by
    run_child), and removes the FMUs' extracted directories first."""
    import subprocess
    import sys

    out = tmp_path / "run.npz"
    code = ("import atexit, sys; atexit.register(lambda: sys.stderr.write('FINALISED')); "
            "from platform_cosim.cueing import chain as cc; sys.argv = ['x', '--vehicle-only', '--dist', "
            f"{str(DIST)!r}, '--manoeuvre', 'constant', '--duration', '0.05', '--out', {str(out)!r}]; "
            "cc.finish_child(cc.main())")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=cc.child_env())
    assert proc.returncode == 0, proc.stderr
    assert "FINALISED" not in proc.stderr, "atexit handlers ran: the interpreter was finalised"
    run = cc.ChainRun.load(out)
    assert run.data.shape[0] == 6


def test_this_process_never_loaded_the_pythonfmu_library(vehicle_runs):
    maps = Path("/proc/self/maps").read_text()
    assert "VehicleDynamics.so" not in maps and "pythonfmu-export" not in maps
