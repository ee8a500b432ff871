"""Issue 14 through the FMUs: the plant's ``payload`` (also MotionSystem's, by composition),
the controller's ``design`` (1 paper, 2 robust), the bumpless start of the task-loop modes,
``cascade_ff`` without the overshoot, and the robustness sweep payload × mode × design.

The sweep (``platform_cosim.experiments.robustness``, 48 runs at 1 ms, about 35 s) runs once per module.
"""

from __future__ import annotations

import numpy as np
import pytest

from platform_cosim.masters.closed_loop import ClosedLoop, controller_parameters_for
from platform_cosim.experiments.metrics import compute_metrics, pulse_overshoot
from platform_cosim.masters.motion_system import (
    compare_with_two_fmu,
    simulate_motion_system,
    simulate_two_fmu_held,
)
from platform_cosim.experiments import robustness

TASK_LOOP_MODES = ("cascade", "cascade_ff")


@pytest.fixture(scope="module")
def sweep(plant_fmu, controller_fmu):
    return robustness.sweep(plant_fmu, controller_fmu, log=None)


def test_payload_and_design_are_declared_once_and_composed(plant_fmu, controller_fmu, motion_system_fmu):
    payload = plant_fmu.variable("payload")
    assert (payload.causality, payload.variability, payload.type) == ("parameter", "fixed", "Real")
    assert float(payload.start) == 1.0
    design = controller_fmu.variable("design")
    assert (design.causality, design.type, int(design.start)) == ("parameter", "Integer", 1)
    assert (int(design.min), int(design.max)) == (1, 2)
    # MotionSystem takes both from its parts' declarations.
    for name, part in (("payload", payload), ("design", design)):
        composed = motion_system_fmu.variable(name)
        assert (composed.causality, composed.type, composed.start) == (part.causality, part.type, part.start)
        assert composed.description == part.description


@pytest.mark.parametrize("value", [0.49, 2.01, 0.0, -1.0])
def test_a_payload_outside_its_range_is_refused_naming_it(plant_fmu, motion_system_fmu, value):
    for archive in (plant_fmu, motion_system_fmu):
        inst = archive.instantiate(f"bad_payload_{archive.model_identifier}_{value}")
        with inst:
            with pytest.raises(Exception):
                inst.initialize({"payload": value})
            messages = " ".join(str(r) for r in inst.log.records)
            # Outside the declared [min, max] = [0.5, 2] fmi2SetReal refuses it ("below min =
            # 0.5", "above max = 2"); the plant's own check says "[0.5, 2]".
            assert "payload" in messages, messages
            assert any(s in messages for s in ("[0.5, 2]", "min = 0.5", "max = 2")), messages


def test_motion_system_runs_the_payload_and_the_design_like_the_two_fmus(motion_system_fmu, plant_fmu, controller_fmu):
    """MotionSystem at 10 ms with payload 2 and the robust design equals the two-FMU loop fed
    the same held reference, bit for bit: the parameters reach its parts (``payload`` both:
    MotionSystem shares it between the plant and the controller's feedforward)."""
    pts = np.array([m * 1e-3 for m in range(0, 3001, 10)])
    params = {"payload": 2.0, "design": 2}
    ms = simulate_motion_system(motion_system_fmu, "pulse", "cascade_ff", points=pts, parameters=params, tag="_m2")
    two = simulate_two_fmu_held(plant_fmu, controller_fmu, "pulse", "cascade_ff", pts,
                                plant_parameters={"payload": 2.0}, controller_parameters={"design": 2, "payload": 2.0},
                                tag="_m2")
    result = compare_with_two_fmu(ms, two)
    assert (result["ms"].view(np.uint64) == result["two"].view(np.uint64)).all()
    # … and it is not the default run: the payload reaches both parts. The plant needs more
    # valve command for the same motion, which the controller's feedforward gives it
    # (issue 18: with the payload known the motion is the default's, to a micrometre).
    default = simulate_two_fmu_held(plant_fmu, controller_fmu, "pulse", "cascade_ff", pts, tag="_m1")
    assert np.max(np.abs(two["u[1]"] - default["u[1]"])) > 1e-2
    assert np.max(np.abs(two["heave_true"] - default["heave_true"])) < 1e-5


@pytest.mark.parametrize("design", [1, 2])
@pytest.mark.parametrize("mode", TASK_LOOP_MODES)
def test_bumpless_start_at_the_measured_pose(plant_fmu, controller_fmu, mode, design):
    """Reference = the measured pose at t = 0 (the as-built plant at rest: heave ≈ 4 mm, and
    the nominal inverse kinematics of that pose ≈ 5 mm off the strokes): q_ref(0) = q(0) to
    1e-9 m, and the heave stays within 0.1 mm for 1 s."""
    p = plant_fmu.instantiate(f"plant_bumpless_{mode}_{design}")
    c = controller_fmu.instantiate(f"controller_bumpless_{mode}_{design}")
    with p, c:
        p.initialize()
        c.initialize(controller_parameters_for(mode, {"design": design}))
        y0 = p.get_real(["roll", "pitch", "heave", "heave_true"])
        assert y0[2] > 2e-3, y0
        pose0 = (float(y0[0]), float(y0[1]), float(y0[2]))
        traj = ClosedLoop(p, c, lambda t: pose0).run(1000)
    jump = max(abs(traj[f"q_ref[{i}]"][0] - traj[f"q[{i}]"][0]) for i in (1, 2, 3))
    assert jump < 1e-9, jump
    excursion = float(np.max(np.abs(traj["heave_true"] - y0[3])))
    assert excursion < 1e-4, excursion


def test_cascade_ff_pulse_overshoot_is_no_larger_than_joint_modes(fmu_run, fmu_metrics):
    """Default design and payload: the same run in joint mode and in cascade_ff."""
    joint = pulse_overshoot(fmu_run("pulse", "joint"))
    ff = pulse_overshoot(fmu_run("pulse", "cascade_ff"))
    print(f"\nheave overshoot: joint {joint:.4g} %, cascade_ff {ff:.4g} %")
    assert ff <= joint
    m = fmu_metrics("pulse", "cascade_ff")
    assert max([m["plateau_error"]["heave"]] + m["joint_plateau_error"]) < 1e-5
    s = fmu_metrics("sine", "cascade_ff")["rms_error"]
    for axis, amp in zip(("roll", "pitch", "heave"), robustness.SINE_AMPLITUDES):
        assert s[axis] < 0.01 * amp, (axis, s[axis])


def test_the_overshoot_metric_measures_a_known_response():
    """A first-order step response (no overshoot) and one with a known 25 % overshoot."""
    t = np.arange(26000) * 1e-3
    phase = t - 2.0
    high = (phase >= 0) & (phase < 24) & (np.fmod(np.maximum(phase, 0), 8.0) < 4.0)
    target = np.where(high, 0.03, 0.0)
    y = np.zeros_like(t)
    for k in range(1, len(t)):
        y[k] = y[k - 1] + 0.02 * (target[k - 1] - y[k - 1])
    # (a first-order approach ends a hair below its plateau's mean: round-off, not overshoot)
    assert pulse_overshoot({"time": t, "heave_true": y}) < 1e-9
    bump = y + np.where(high & (np.fmod(np.maximum(phase, 0), 8.0) > 0.5) & (np.fmod(np.maximum(phase, 0), 8.0) < 0.6), 0.0075, 0.0)
    # 7.5 mm on a 30 mm step, riding on a response 1.4 µm short of its plateau at 0.5 s
    assert abs(pulse_overshoot({"time": t, "heave_true": bump}) - 25.0) < 0.01


def test_the_sweep_meets_every_requirement(sweep):
    checks = robustness.requirements(sweep)
    for what, passed, measured in checks:
        print(f"{'PASS' if passed else 'FAIL'}  {what}: {measured}")
    assert len(checks) == 4 * 3 * 2 + 4 * 2 + 3, len(checks)
    failed = [f"{w}: {m}" for w, p, m in checks if not p]
    assert not failed, "\n".join(failed)


def test_the_sweep_shows_why_the_paper_design_is_not_robust(sweep):
    """At payload 2 the paper's joint loops are unstable (SPEC §11); the sweep must see it."""
    for mode in robustness.MODE_NAMES:
        row = robustness.find(sweep, "paper", 2.0, mode)
        assert row["verdict"] != "stable", row
        row = robustness.find(sweep, "paper", 1.0, mode)
        assert row["verdict"] == "stable", row


def test_the_sweep_writes_its_table_and_plot(sweep, tmp_path):
    md = robustness.markdown(sweep)
    assert md.count("\n") == len(sweep) + 1
    png = robustness.plot(sweep, tmp_path / "robustness.png")
    assert png.stat().st_size > 10_000
