"""The controller's claim about the two-FMU loop, checked with the FMUs.

The controller warns when its communication step exceeds T_inner and names the largest step
the step up to which the two-FMU loop "was measured stable and accurate (every SPEC §6 minimum
result met)". Read from the warning itself, that step is checked here with whole 26 s pulse
runs (cheap: under 9,000 steps at 3 ms):

* at the claimed step the loop is stable (no end stop, the joint error decays on every
  plateau: ``step_sizes.oscillates``) and accurate: the SPEC §6 pulse minimum results in joint
  mode (joints < 0.1 mm, heave > 2 mm) and in cascade (heave plateau error < 0.2 mm, roll and
  pitch < 0.02°);
* the next tested step (5 ms) oscillates (or, were the claim 3 ms, 4 ms fails SPEC §6 in
  joint mode): the claim is not too cautious;
* at 10 ms the two-FMU loop fails (a stroke hits its end stop; heave plateau error 78 mm);
* MotionSystem at 10 ms is stable with a heave plateau error < 0.2 mm (measured 0.0031 mm,
  the 1 ms loop's figure).
"""

from __future__ import annotations

import re

import pytest

from platform_cosim.masters.fmu import open_pair
from platform_cosim.masters.closed_loop import ClosedLoop, controller_parameters_for, simulate
from platform_cosim.experiments.metrics import compute_metrics, minimum_results
from platform_cosim.masters.motion_system import simulate_motion_system
from platform_cosim.experiments.references import pulse_reference
from platform_cosim.experiments.step_sizes import hit_end_stop, oscillates
from platform_cosim.experiments import step_sizes

TESTED_STEPS_MS = (1, 2, 4, 5, 10, 60)
HEAVE_BOUND_MM = 0.2  # SPEC §6, pulse/cascade


@pytest.fixture(scope="module")
def claimed_step(plant_fmu, controller_fmu) -> float:
    """The step (s) the controller's long-step warning names."""
    p, c = open_pair(plant_fmu, controller_fmu, None, controller_parameters_for("cascade"), tag="_claim")
    with p, c:
        ClosedLoop(p, c, pulse_reference, h=2e-3).run(5)
        text = " ".join(r.message for r in c.log.records if r.status == 1)
    match = re.search(r"up to ([0-9.eE+-]+) s", text)
    assert match, f"the warning names no step: {text!r}"
    return float(match.group(1))


def _cascade_pulse(plant_fmu, controller_fmu, h):
    traj = simulate(plant_fmu, controller_fmu, "pulse", "cascade", h=h, tag=f"_claim_{h}")
    return traj, compute_metrics(traj, "pulse")


def test_claimed_step_is_stable_and_accurate(plant_fmu, controller_fmu, claimed_step):
    assert claimed_step >= 1e-3, claimed_step
    traj, metrics = _cascade_pulse(plant_fmu, controller_fmu, claimed_step)
    assert not hit_end_stop(traj), f"end stop at the claimed {claimed_step} s"
    assert not oscillates(traj), f"the joint loops do not settle at the claimed {claimed_step} s"
    joint = simulate(plant_fmu, controller_fmu, "pulse", "joint", h=claimed_step, tag="_claim_joint")
    criteria = minimum_results({("pulse", "cascade"): metrics, ("pulse", "joint"): compute_metrics(joint, "pulse")})
    for c in criteria:
        print(c.describe())
    assert all(c.passed for c in criteria), [c.describe() for c in criteria if not c.passed]
    assert metrics["plateau_error"]["heave"] * 1e3 < HEAVE_BOUND_MM


def test_next_tested_step_is_not_good(plant_fmu, controller_fmu, claimed_step):
    """The claim is not too cautious: at the next tested step the loop oscillates, hits an end
    stop or fails a SPEC §6 pulse result (measured: 5 ms oscillates; 4 ms, next after 3 ms, is
    stable but leaves joint 1 at 0.59 mm in joint mode, SPEC §6: < 0.1 mm)."""
    larger = [s for s in TESTED_STEPS_MS if s * 1e-3 > claimed_step * (1 + 1e-9)]
    assert larger, "the claim covers every tested step"
    h = larger[0] * 1e-3
    trajs = {mode: simulate(plant_fmu, controller_fmu, "pulse", mode, h=h, tag=f"_next_{mode}") for mode in ("cascade", "joint")}
    criteria = minimum_results({("pulse", m): compute_metrics(t, "pulse") for m, t in trajs.items()})
    failed = [c.describe() for c in criteria if not c.passed]
    unstable = [m for m, t in trajs.items() if oscillates(t) or hit_end_stop(t)]
    print(f"{larger[0]} ms: unstable in {unstable}; failed: {failed}")
    assert unstable or failed, f"{larger[0]} ms is stable and meets SPEC §6: the claimed step is too small"


def test_two_fmus_fail_at_ten_milliseconds(plant_fmu, controller_fmu):
    traj, metrics = _cascade_pulse(plant_fmu, controller_fmu, 10e-3)
    heave_mm = metrics["plateau_error"]["heave"] * 1e3
    print(f"10 ms: heave plateau error {heave_mm:.3g} mm, end stop {hit_end_stop(traj)}")
    assert hit_end_stop(traj) or oscillates(traj)
    assert heave_mm > HEAVE_BOUND_MM


def test_motion_system_is_exact_at_ten_milliseconds(motion_system_fmu):
    traj = simulate_motion_system(motion_system_fmu, "pulse", "cascade", h=10e-3)
    metrics = compute_metrics(traj, "pulse")
    heave_mm = metrics["plateau_error"]["heave"] * 1e3
    print(f"MotionSystem 10 ms: heave plateau error {heave_mm:.3g} mm")
    assert len(traj) == 2600 and traj.meta["warnings"] == 0
    assert not hit_end_stop(traj) and not oscillates(traj)
    assert heave_mm < HEAVE_BOUND_MM
    assert all(c.passed for c in minimum_results({("pulse", "cascade"): metrics}))


def test_the_summary_says_when_no_tested_step_is_stable():
    """`--steps 10 60` (no stable step of the two-FMU loop) once crashed the summary (None:g);
    it now says so, and names the steps that do hold."""
    rows = [
        {"system": "two FMUs", "step_ms": 10.0, "verdict": "oscillates", "spec6_all_pass": False},
        {"system": "two FMUs", "step_ms": 60.0, "verdict": "end stop", "spec6_all_pass": False},
        {"system": "MotionSystem", "step_ms": 10.0, "verdict": "stable", "spec6_all_pass": True},
        {"system": "MotionSystem", "step_ms": 60.0, "verdict": "stable", "spec6_all_pass": False},
    ]
    line = step_sizes.summary_line(rows)
    assert line.count("none of the tested steps") == 2, line
    assert line.endswith("up to 10 ms."), line
