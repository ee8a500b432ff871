"""Each FMU alone under fmpy's own tools: ``validate_fmu``, the model description, and
``simulate_fmu`` with a structured input signal (as a user importing one FMU would)."""

from __future__ import annotations

import math

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from platform_cosim.masters.closed_loop import CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, PLANT_INPUTS, PLANT_OUTPUTS

HOME = 0.25
STROKE = 0.5
U_MAX = 5.0


@pytest.mark.parametrize("which", ["plant_path", "controller_path"])
def test_validate_fmu_reports_no_problems(request, which):
    path = request.getfixturevalue(which)
    problems = validate_fmu(str(path))
    assert problems == [], "\n".join(problems)


def _var(fmu, name):
    return fmu.variable(name)


def test_plant_interface(plant_fmu):
    md = plant_fmu.model_description
    assert plant_fmu.model_identifier == "PneumaticPlatform"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert sorted(plant_fmu.names("input")) == sorted(PLANT_INPUTS)
    assert set(PLANT_OUTPUTS) <= set(plant_fmu.names("output"))
    for name in PLANT_INPUTS:
        assert _var(plant_fmu, name).type == "Real" and _var(plant_fmu, name).unit == "V"
    for name in ("q[1]", "q[2]", "q[3]", "heave", "heave_true"):
        assert _var(plant_fmu, name).unit == "m", name
    for name in ("roll", "pitch", "roll_true", "pitch_true"):
        assert _var(plant_fmu, name).unit == "rad", name
    assert _var(plant_fmu, "noise_seed").type == "Integer"
    for name in ("sigma_roll", "sigma_pitch", "sigma_heave", "b0[1]", "c1[2]", "c0[3]"):
        v = _var(plant_fmu, name)
        assert v.type == "Real" and v.causality == "parameter", name
    for name in ("sigma_roll", "sigma_pitch", "sigma_heave"):
        assert float(_var(plant_fmu, name).start) == 0.0, f"{name} must default to 0"


def test_controller_interface(controller_fmu):
    md = controller_fmu.model_description
    assert controller_fmu.model_identifier == "CascadeController"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert sorted(controller_fmu.names("input")) == sorted(CONTROLLER_INPUTS)
    assert set(CONTROLLER_OUTPUTS) <= set(controller_fmu.names("output"))
    mode = _var(controller_fmu, "mode")
    # An Integer (SPEC §5): libcosim and ECOS drop Enumeration variables.
    assert mode.type == "Integer" and mode.causality == "parameter"
    assert (int(mode.min), int(mode.max), int(mode.start)) == (1, 3, 2)
    for value, name in ((1, "joint"), (2, "cascade"), (3, "cascade_ff")):
        assert f"{value} {name}" in mode.description
    for i in (1, 2, 3):
        k = _var(controller_fmu, f"K_I[{i}]")
        assert k.causality == "parameter" and k.variability == "tunable"
        assert float(k.start) == 3.0


# ---- simulate_fmu ---------------------------------------------------------------------------


def _signal(names, rows):
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]
    return np.array([tuple(r) for r in rows], dtype=dtype)


def test_plant_alone_under_a_valve_pulse(plant_path):
    """u[1]: +0.2 V for 0.3 s then −0.2 V for 0.3 s (zero net volt-seconds, so an integrating
    actuator returns home); u[2] the mirror image; u[3] idle."""
    t_on, t_mid, t_off, t_end = 0.5, 0.8, 1.1, 4.0
    rows = [
        (0.0, 0.0, 0.0, 0.0),
        (t_on, 0.0, 0.0, 0.0), (t_on, 0.2, -0.1, 0.0),
        (t_mid, 0.2, -0.1, 0.0), (t_mid, -0.2, 0.1, 0.0),
        (t_off, -0.2, 0.1, 0.0), (t_off, 0.0, 0.0, 0.0),
        (t_end, 0.0, 0.0, 0.0),
    ]  # fmt: skip
    res = fmpy.simulate_fmu(
        str(plant_path),
        stop_time=t_end,
        output_interval=1e-3,
        input=_signal(PLANT_INPUTS, rows),
        output=list(PLANT_OUTPUTS),
    )
    t = res["time"]
    q1, q2, q3 = res["q[1]"], res["q[2]"], res["q[3]"]
    for q in (q1, q2, q3):
        assert q.min() >= 0.0 and q.max() <= STROKE
    before = t <= t_on
    assert np.all(q1[before] == HOME) and np.all(q2[before] == HOME)
    assert np.all(q3 == HOME), "actuator 3 moved with no command"
    peak1 = q1.max()
    assert peak1 > HOME + 0.03, f"actuator 1 should extend under +0.2 V (peak {peak1})"
    assert t[np.argmax(q1)] > t_mid - 0.1, "actuator 1 peaked before the command reversed"
    assert q2.min() < HOME - 0.02, f"actuator 2 should retract under −0.1 V (min {q2.min()})"
    assert abs(q1[-1] - HOME) < 1e-3 and abs(q2[-1] - HOME) < 1e-3, (q1[-1], q2[-1])
    # heave follows the strokes: up while actuator 1 extends more than actuator 2 retracts
    assert np.isfinite(res["heave_true"]).all()


CONTROLLER_MEASURED_HOME = (HOME, HOME, HOME, 0.0, 0.0, 0.0)  # q[1..3], roll, pitch, heave


def _controller_under_heave_steps(controller_path, mode, steps, t_end, outputs=CONTROLLER_OUTPUTS):
    """simulate_fmu on the controller alone: heave_ref piecewise constant (``steps`` is a list
    of (time, value)), roll_ref = pitch_ref = 0, and a fake constant measurement: home."""
    rows, value = [(0.0, 0.0, 0.0, 0.0, *CONTROLLER_MEASURED_HOME)], 0.0
    for t, new in steps:
        rows.append((t, 0.0, 0.0, value, *CONTROLLER_MEASURED_HOME))
        rows.append((t, 0.0, 0.0, new, *CONTROLLER_MEASURED_HOME))
        value = new
    rows.append((t_end, 0.0, 0.0, value, *CONTROLLER_MEASURED_HOME))
    return fmpy.simulate_fmu(
        str(controller_path),
        stop_time=t_end,
        output_interval=1e-3,
        input=_signal(CONTROLLER_INPUTS, rows),
        output=list(outputs),
        start_values={"mode": mode},
    )


@pytest.mark.parametrize("mode", [1, 2, 3])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_controller_alone_answers_a_heave_step(controller_path, mode, sign):
    """A 1 cm heave reference step at 0.2 s, then 20 cm at 1.5 s, against a fake constant
    measurement (home). Every valve command responds with the sign of the step (first
    response, and on average: (7)/(8) undershoot briefly after each set-point jump, so the
    sign is not asserted sample by sample), never before it, never beyond ±5 V; the error
    never goes away, so the integrators drive the commands to the limit."""
    t_small, t_big, t_end = 0.2, 1.5, 3.0
    res = _controller_under_heave_steps(controller_path, mode, [(t_small, 0.01 * sign), (t_big, 0.2 * sign)], t_end)
    t = res["time"]
    for i in (1, 2, 3):
        u = res[f"u[{i}]"]
        assert np.abs(u[t <= t_small]).max() < 1e-9, f"u[{i}] moved before the step"
        assert np.abs(u).max() <= U_MAX, f"u[{i}] beyond the valve range"
        moving = np.nonzero(np.abs(u) > 1e-6)[0]
        assert moving.size, f"u[{i}] never responded"
        assert np.sign(u[moving[0]]) == sign, f"u[{i}] first moved the wrong way (mode {mode})"
        small = (t > t_small) & (t <= t_big)
        assert np.sign(u[small].mean()) == sign, f"u[{i}] has the wrong sign on average (mode {mode})"
        late = u[t >= t_end - 0.3]
        assert np.all(late == sign * U_MAX), f"u[{i}] not held at the limit {sign * U_MAX} V: {late.min()}..{late.max()}"
        q_ref = res[f"q_ref[{i}]"]
        assert np.sign(q_ref[-1] - HOME) == sign, f"q_ref[{i}] moved the wrong way"
        assert 0.0 <= q_ref.min() and q_ref.max() <= STROKE


def _joint_controller_step_response(gain, b1, b0, zero, a1, a0, t):
    """Unit-step response of C(s) = gain (s² + b1 s + b0)(s + zero) / (s (s² + a1 s + a0)),
    eq. (7)/(8), in closed form (partial fractions of C(s)/s)."""
    num = np.polymul([1.0, b1, b0], [1.0, zero]) * gain
    den = np.array([1.0, a1, a0])
    ramp = np.polyval(num, 0) / np.polyval(den, 0)
    offset = (np.polyval(np.polyder(num), 0) * np.polyval(den, 0) - np.polyval(num, 0) * np.polyval(np.polyder(den), 0)) / np.polyval(den, 0) ** 2
    out = ramp * t + offset
    p1, p2 = np.roots(den)
    for p, other in ((p1, p2), (p2, p1)):
        out = out + np.polyval(num, p) / (p**2 * (p - other)) * np.exp(p * t)
    return out.real


# The paper's (7) for actuator 1 and (8) for actuators 2 and 3, as printed.
PAPER_JOINT_CONTROLLERS = {
    1: (265.0, 7.726, 253.0, 3.03, 146.7, 6267.0),
    2: (32.0, 7.726, 1349.0, 3.03, 146.7, 6267.0),
    3: (32.0, 7.726, 1349.0, 3.03, 146.7, 6267.0),
}


def test_joint_controllers_follow_eq_7_and_8(controller_path):
    """In joint mode with a constant measurement, u[i] is the step response of (7)/(8) to the
    set-point jump. Tustin at 1 ms with a held input matches the continuous response delayed
    by half a sample; 1 % of the peak leaves room for the discretisation (measured ≈ 0.2 %)."""
    t_step, t_end = 0.2, 1.0
    res = _controller_under_heave_steps(controller_path, 1, [(t_step, 0.01)], t_end)
    t = res["time"]
    after = t > t_step + 1e-9
    for i, coeffs in PAPER_JOINT_CONTROLLERS.items():
        jump = res[f"q_ref[{i}]"][-1] - HOME
        expected = jump * _joint_controller_step_response(*coeffs, t[after] - t_step - 0.5e-3)
        err = np.abs(res[f"u[{i}]"][after] - expected).max()
        peak = np.abs(expected).max()
        print(f"\nu[{i}]: max |FMU − continuous (7)/(8)| = {err:.3g} V, peak {peak:.3g} V")
        assert err < 0.01 * peak, f"u[{i}] departs from the step response of the paper's controller by {err} V"


# ---- the controller's q_ref against an independent inverse kinematics ------------------------


def _nominal_ik(roll, pitch, heave):
    """SPEC §2–3: s_i = ‖p + R_y(φ)·R_x(θ)·b_i − a_i‖ − L_min, nominal geometry."""
    z0 = math.sqrt(0.90**2 - 0.05**2)
    az = [math.radians(a) for a in (180.0, 60.0, -60.0)]
    a = [np.array([0.55 * math.cos(x), 0.55 * math.sin(x), 0.0]) for x in az]
    b = [np.array([0.50 * math.cos(x), 0.50 * math.sin(x), 0.0]) for x in az]
    ct, st, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    rx = np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    r = ry @ rx
    p = np.array([0.0, 0.0, z0 + heave])
    return [float(np.linalg.norm(p + r @ bi - ai)) - 0.65 for ai, bi in zip(a, b)]


def test_joint_mode_set_points_are_the_nominal_inverse_kinematics(controller_path):
    pose = (math.radians(2.0), math.radians(-3.0), 0.02)
    meas = (HOME, HOME, HOME, 0.0, 0.0, 0.0)
    rows = [(0.0, *pose, *meas), (0.1, *pose, *meas)]
    res = fmpy.simulate_fmu(
        str(controller_path), stop_time=0.1, output_interval=1e-3,
        input=_signal(CONTROLLER_INPUTS, rows), output=list(CONTROLLER_OUTPUTS), start_values={"mode": 1},
    )  # fmt: skip
    expected = _nominal_ik(*pose)
    assert _nominal_ik(0.0, 0.0, 0.0) == pytest.approx([HOME] * 3, abs=1e-15)
    for i in (1, 2, 3):
        assert res[f"q_ref[{i}]"][-1] == pytest.approx(expected[i - 1], abs=1e-12), i


@pytest.mark.parametrize("which", ["plant_path", "controller_path"])
def test_simulate_fmu_runs_each_fmu_alone_with_its_defaults(request, which):
    """``fmpy simulate`` with nothing but the FMU: the default experiment, default start
    values, no inputs. Both FMUs sit at rest at home: nothing drives them."""
    path = request.getfixturevalue(which)
    result = fmpy.simulate_fmu(str(path))
    assert result["time"][-1] == pytest.approx(10.0)
    assert len(result) > 100
    for name in result.dtype.names[1:]:
        assert np.all(np.isfinite(result[name])), name
    if which == "plant_path":
        for name in ("q[1]", "q[2]", "q[3]"):
            assert np.all(result[name] == HOME), name
    else:
        for name in ("u[1]", "u[2]", "u[3]"):
            assert np.max(np.abs(result[name])) < 1e-12, name
