"""The plant FMU alone: slicing invariance (SPEC §4), input saturation, sensor noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from platform_cosim.masters.closed_loop import PLANT_OUTPUTS, simulate

STROKE = 0.5
HOME = 0.25
SPEED_LIMIT = 0.6
SAMPLE = 0.010  # common multiple of every step size below: compare every 10 ms

# Held valve commands (duration s, (u1, u2, u3) V), boundaries on the 10 ms grid. The first
# segment drives actuators 1 and 3 into the upper end stop and actuator 2 into the lower one
# at the speed limit; the others reverse at full speed, idle, creep, overdrive (|u| > 5 V).
SCHEDULE = (
    (0.60, (5.0, -5.0, 0.3)),
    (0.25, (-0.2, 0.1, -5.0)),
    (0.20, (0.0, 0.0, 0.0)),
    (0.40, (1.5, -1.5, 0.05)),
    (0.35, (-5.0, 7.5, 5.0)),
    (0.30, (0.02, -0.01, 0.0)),
)


def step_plant(plant_fmu, h: float, schedule=SCHEDULE, parameters=None, tag="") -> np.ndarray:
    """Steps the plant alone with step h under the held commands; outputs every 10 ms
    (rows: t = 0, 10 ms, ...; columns: PLANT_OUTPUTS)."""
    per_sample = int(round(SAMPLE / h))
    assert abs(per_sample * h - SAMPLE) < 1e-15
    with plant_fmu.instantiate(f"plant_slice_{tag}") as plant:
        plant.initialize(parameters)
        read = plant.real_reader(PLANT_OUTPUTS)
        write = plant.real_writer(("u[1]", "u[2]", "u[3]"))
        rows = [read().copy()]
        k = 0
        for duration, u in schedule:
            write(u)
            n = int(round(duration / h))
            assert n % per_sample == 0
            for _ in range(n):
                plant.do_step(k * h, h)
                k += 1
                if k % per_sample == 0:
                    rows.append(read().copy())
    return np.array(rows)


@pytest.fixture(scope="module")
def sliced(plant_fmu):
    return {h: step_plant(plant_fmu, h, tag=str(h)) for h in (1e-3, 5e-4, 2.5e-3, 1e-2)}


def test_schedule_exercises_speed_limit_and_end_stops(sliced):
    """Guards the test below: it is only meaningful if the limits are actually hit."""
    y = sliced[1e-3]
    q = y[:, 0:3]
    assert q.min() >= 0.0 and q.max() <= STROKE
    assert np.isclose(q[:, 0], STROKE, atol=1e-12, rtol=0).sum() >= 3, "actuator 1 never rests at the upper stop"
    assert np.isclose(q[:, 1], 0.0, atol=1e-12, rtol=0).sum() >= 3, "actuator 2 never rests at the lower stop"
    assert np.isclose(q[:, 2], STROKE, atol=1e-12, rtol=0).sum() >= 3, "actuator 3 never rests at the upper stop"
    speed = np.abs(np.diff(q, axis=0)) / SAMPLE  # mean speed over each 10 ms
    assert speed.max() <= SPEED_LIMIT * (1 + 1e-9), f"speed limit exceeded: {speed.max()} m/s"
    assert speed.max() >= 0.999 * SPEED_LIMIT, f"the speed limit was never reached ({speed.max()} m/s)"
    assert np.all(y[0, 0:3] == HOME)


@pytest.mark.parametrize("h", [5e-4, 2.5e-3, 1e-2])
def test_plant_result_does_not_depend_on_the_step_size(sliced, h):
    """Strokes (the integrated actuator state) and pose (forward kinematics of the strokes)
    are checked separately, so a failure says which part depends on the slicing."""
    ref, y = sliced[1e-3], sliced[h]
    assert y.shape == ref.shape
    diff = np.abs(y - ref).max(axis=0)
    print(f"\nh = {h * 1e3:g} ms vs 1 ms, max |diff| per output: " + ", ".join(f"{n}={d:.2g}" for n, d in zip(PLANT_OUTPUTS, diff)))
    rows = np.abs(y - ref)
    q_worst = int(np.argmax(rows[:, 0:3].max(axis=1)))
    assert diff[0:3].max() <= 1e-12, f"slicing changes the strokes by {diff[0:3].max():.3g} (worst at t = {q_worst * SAMPLE:.2f} s)"
    pose_worst = int(np.argmax(rows[:, 3:].max(axis=1)))
    assert diff[3:].max() <= 1e-12, (
        f"strokes agree to {diff[0:3].max():.2g} m, but the pose differs by {diff[3:].max():.3g} "
        f"(worst at t = {pose_worst * SAMPLE:.2f} s): the forward kinematics depends on its warm start"
    )


def _as_built_leg_lengths(plant_fmu, roll, pitch, heave):
    """Pin-to-pin lengths of the as-built platform at a pose, from the plant's own parameter
    defaults (SPEC §2–4): ‖p + R_y(φ) R_x(θ) b_i − a_i‖, p = (0, 0, z0 + h), z0 nominal."""
    par = {v: float(plant_fmu.variable(v).start) for v in (
        "base_radius", "platform_radius", "l_min", "home_stroke",
        *(f"azimuth[{i}]" for i in (1, 2, 3)),
        *(f"platform_joint_offset_x[{i}]" for i in (1, 2, 3)),
        *(f"platform_joint_offset_y[{i}]" for i in (1, 2, 3)),
    )}  # fmt: skip
    ra, rb = par["base_radius"], par["platform_radius"]
    z0 = math.sqrt((par["l_min"] + par["home_stroke"]) ** 2 - (ra - rb) ** 2)
    ct, st, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    r = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]) @ np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])
    p = np.array([0.0, 0.0, z0 + heave])
    out = []
    for i in (1, 2, 3):
        az = par[f"azimuth[{i}]"]
        a = np.array([ra * math.cos(az), ra * math.sin(az), 0.0])
        b = np.array([rb * math.cos(az) + par[f"platform_joint_offset_x[{i}]"],
                      rb * math.sin(az) + par[f"platform_joint_offset_y[{i}]"], 0.0])  # fmt: skip
        out.append(float(np.linalg.norm(p + r @ b - a)))
    return np.array(out)


def test_true_pose_solves_the_as_built_kinematics(plant_fmu, sliced):
    """Independent check of the plant's forward kinematics: at every sample the true pose
    must give leg lengths L_min + q_i + δ_i (δ: the as-built leg offsets)."""
    l_min = float(plant_fmu.variable("l_min").start)
    delta = np.array([float(plant_fmu.variable(f"leg_length_offset[{i}]").start) for i in (1, 2, 3)])
    assert np.abs(delta).max() > 0, "expected the as-built deviations to be on by default"
    y = sliced[1e-3]
    residual = max(
        float(np.abs(_as_built_leg_lengths(plant_fmu, *row[6:9]) - (l_min + row[0:3] + delta)).max()) for row in y
    )
    print(f"\nmax |leg length(true pose) − (L_min + q + δ)| = {residual:.3g} m")
    assert residual < 1e-9


def test_commands_beyond_the_valve_range_saturate_at_5_volts(plant_fmu):
    over = step_plant(plant_fmu, 1e-3, ((0.3, (9.0, -12.0, 5.0)),), tag="over")
    at = step_plant(plant_fmu, 1e-3, ((0.3, (5.0, -5.0, 5.0)),), tag="at")
    assert np.array_equal(over, at)


def test_zero_command_keeps_the_platform_at_home(plant_fmu):
    y = step_plant(plant_fmu, 1e-3, ((0.5, (0.0, 0.0, 0.0)),), tag="idle")
    assert np.all(y[:, 0:3] == HOME)
    assert np.all(y == y[0])


NOISE = {"noise_seed": 42, "sigma_roll": math.radians(0.05), "sigma_pitch": math.radians(0.03), "sigma_heave": 5e-4}


def test_sensor_noise_is_reproducible_from_its_seed(plant_fmu, controller_fmu):
    a = simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=3.0, plant_parameters=NOISE, tag="_noise_a")
    b = simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=3.0, plant_parameters=NOISE, tag="_noise_b")
    c = simulate(plant_fmu, controller_fmu, "pulse", "cascade", duration=3.0,
                 plant_parameters={**NOISE, "noise_seed": 43}, tag="_noise_c")  # fmt: skip
    assert a.data.tobytes() == b.data.tobytes(), "same seed, different run"
    assert not np.array_equal(a["heave"], c["heave"]), "another seed gave the same noise"
    for axis, key in (("roll", "sigma_roll"), ("pitch", "sigma_pitch"), ("heave", "sigma_heave")):
        noise = a[axis] - a[f"{axis}_true"]
        assert abs(noise.mean()) < 0.1 * NOISE[key], axis
        assert noise.std() == pytest.approx(NOISE[key], rel=0.1), axis
    # the strokes are not noisy (only the IMU and the encoder are)
    assert np.isfinite(a.data).all()
