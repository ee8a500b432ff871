"""FMU state: get/set, serialize/deserialize into fresh instances, and fmi2Reset.

All on the pulse/cascade run, saved at t = 3 s (after the first rising edge at 2 s, while
the task integrator is active), compared bit for bit with the session's solo run.
"""

from __future__ import annotations

import math

import pytest
from _helpers import assert_identical

from platform_cosim.masters.fmu import open_pair
from platform_cosim.masters.closed_loop import ClosedLoop, controller_parameters_for
from platform_cosim.experiments.references import RUNS

RUN, MODE = "pulse", "cascade"
K_SAVE = 3000  # t = 3 s
N_SEGMENT = 1000  # 1 s


def _loop(plant_fmu, controller_fmu, mode=MODE, plant_parameters=None, tag="", k0=0):
    p, c = open_pair(plant_fmu, controller_fmu, plant_parameters, controller_parameters_for(mode), tag=tag)
    return ClosedLoop(p, c, RUNS[RUN].reference, k0=k0, allow_rollback=True)


def test_get_and_set_state_replays_bit_for_bit(plant_fmu, controller_fmu, fmu_run):
    solo = fmu_run(RUN, MODE)
    loop = _loop(plant_fmu, controller_fmu, tag="_state")
    with loop.plant, loop.controller:
        head = loop.run(K_SAVE)
        assert_identical(head, solo.slice(0, K_SAVE), "a fresh run and the session's solo run")
        sp, sc = loop.plant.get_state(), loop.controller.get_state()
        first = loop.run(N_SEGMENT)
        loop.plant.set_state(sp)
        loop.controller.set_state(sc)
        loop.k = K_SAVE
        second = loop.run(N_SEGMENT)
        assert_identical(second, first, "the replayed second after fmi2SetFMUstate")
        assert_identical(first, solo.slice(K_SAVE, K_SAVE + N_SEGMENT), "the run with a saved state and the solo run")
        # a state can be restored more than once, and the loop goes on as if never rewound
        loop.plant.set_state(sp)
        loop.controller.set_state(sc)
        loop.k = K_SAVE
        third = loop.run(2 * N_SEGMENT)
        assert_identical(third, solo.slice(K_SAVE, K_SAVE + 2 * N_SEGMENT), "a second replay")
        loop.plant.free_state(sp)
        loop.controller.free_state(sc)


def test_serialized_state_continues_in_fresh_instances(plant_fmu, controller_fmu, fmu_run):
    solo = fmu_run(RUN, MODE)
    loop = _loop(plant_fmu, controller_fmu, tag="_ser")
    with loop.plant, loop.controller:
        loop.run(K_SAVE)
        sp, sc = loop.plant.get_state(), loop.controller.get_state()
        bytes_p = loop.plant.serialize_state(sp)
        bytes_c = loop.controller.serialize_state(sc)
        assert bytes_p and bytes_c
        assert loop.plant.serialize_state(sp) == bytes_p, "serializing the same state twice differs"
        loop.plant.free_state(sp)
        loop.controller.free_state(sc)
        expected = loop.run(N_SEGMENT)
    assert_identical(expected, solo.slice(K_SAVE, K_SAVE + N_SEGMENT))

    # Fresh instances, initialized as the standard requires before fmi2SetFMUstate; on purpose
    # with other parameter values (mode = joint, plant noise on), which the state must override.
    fresh = _loop(
        plant_fmu,
        controller_fmu,
        mode="joint",
        plant_parameters={"noise_seed": 99, "sigma_heave": 1e-3},
        tag="_deser",
        k0=K_SAVE,
    )
    with fresh.plant, fresh.controller:
        sp2 = fresh.plant.deserialize_state(bytes_p)
        sc2 = fresh.controller.deserialize_state(bytes_c)
        fresh.plant.set_state(sp2)
        fresh.controller.set_state(sc2)
        assert fresh.controller.get(["mode"])["mode"] == 2, "the state did not carry the mode"
        assert fresh.plant.serialize_state(sp2) == bytes_p, "deserialize → serialize is not the identity"
        fresh.plant.free_state(sp2)
        fresh.controller.free_state(sc2)
        resumed = fresh.run(N_SEGMENT)
    assert_identical(resumed, expected, "the run resumed from a deserialized state")


def test_reset_then_new_run_reproduces_the_first(plant_fmu, controller_fmu, fmu_run):
    solo = fmu_run(RUN, MODE)
    noisy = {"noise_seed": 5, "sigma_roll": math.radians(0.02), "sigma_pitch": math.radians(0.02), "sigma_heave": 2e-4}
    loop = _loop(plant_fmu, controller_fmu, mode="joint", plant_parameters=noisy, tag="_reset")
    p, c = loop.plant, loop.controller
    with p, c:
        first = loop.run(2500)

        # reset: every variable back to its default (mode, noise), then a default-parameter run
        p.reset()
        c.reset()
        p.initialize()
        c.initialize(controller_parameters_for(MODE))
        second = ClosedLoop(p, c, RUNS[RUN].reference).run(K_SAVE)
        assert_identical(second, solo.slice(0, K_SAVE), "the run after fmi2Reset and the solo run")

        # reset again with the first run's parameters: the first run, noise included
        p.reset()
        c.reset()
        p.initialize(noisy)
        c.initialize(controller_parameters_for("joint"))
        third = ClosedLoop(p, c, RUNS[RUN].reference).run(2500)
        assert_identical(third, first, "the repeated run after fmi2Reset")
    assert not (first["heave"] == first["heave_true"]).all(), "noise parameters had no effect"


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_state_of_one_instance_can_be_set_into_another(plant_fmu, controller_fmu, which):
    """fmi2GetFMUstate's state belongs to its instance; the portable way across instances is
    (de)serialization, covered above. Here: a second live instance at another time."""
    a = _loop(plant_fmu, controller_fmu, tag="_a")
    b = _loop(plant_fmu, controller_fmu, tag="_b")
    with a.plant, a.controller, b.plant, b.controller:
        a.run(1500)
        b.run(500)
        src = getattr(a, which)
        dst = getattr(b, which)
        s_src = src.get_state()
        data = src.serialize_state(s_src)
        src.free_state(s_src)
        st = dst.deserialize_state(data)
        dst.set_state(st)
        dst.free_state(st)
        s_dst = dst.get_state()
        assert dst.serialize_state(s_dst) == data
        dst.free_state(s_dst)
