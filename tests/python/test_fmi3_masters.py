"""The masters' FMI 3 layer (``masters.fmu`` on fmpy's ``FMU3Slave``), checked on the Reference
FMU StateSpace (Float64 arrays ``u``, ``y``, ``x0`` of 3 elements; tests/python/reference_fmu.py)
and, where they exist, on our FMI 3 FMUs in dist/fmi3/.

What the callers rely on: an FMI 2 name such as ``u[2]`` is element 2 of the FMI 3 array ``u``;
reading and writing by those names gives the FMU's values in the callers' order; an array only
partly written keeps its other elements; an FMI 3 file asked for as FMI 2 (or the other way
round) is refused; a wrong ``nValues`` raises ``FMICallException`` and the FMU logs why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from platform_cosim.errors import FmuCallError, FmuNotFoundError, ParameterError
from platform_cosim.masters.fmu import FmuArchive, load_fmu, standard_dir
from reference_fmu import build_reference_fmu
from test_fmi3_validate import FMI3_MODELS, fmi3_fmu

from conftest import REPO_ROOT


@pytest.fixture(scope="module")
def state_space():
    return load_fmu(build_reference_fmu(), fmi_version=3)


def test_the_fmi2_view_names_every_array_element(state_space):
    assert state_space.fmi_major == 3
    assert state_space.names("input") == ["u[1]", "u[2]", "u[3]"]
    assert state_space.names("output") == ["y[1]", "y[2]", "y[3]"]
    u2 = state_space.variable("u[2]")
    u = next(v for v in state_space.model_description.modelVariables if v.name == "u")
    assert (u2.valueReference, u2.index, u2.length, u2.type) == (u.valueReference, 1, 3, "Real")
    assert [state_space.variable(f"u[{i}]").start for i in (1, 2, 3)] == str(u.start).split()
    assert "time" not in state_space.variables  # FMI 3's independent variable has no FMI 2 name


def test_an_fmi3_file_asked_for_as_fmi2_is_refused(state_space):
    with pytest.raises(FmuNotFoundError, match="FMI 3.0 FMU, not FMI 2.0"):
        load_fmu(state_space.path, fmi_version=2)
    with pytest.raises(FmuNotFoundError, match="not FMI 2.0"):
        FmuArchive(state_space.path, fmi_version=2)
    with pytest.raises(ParameterError, match="2 or 3"):
        load_fmu(state_space.path, fmi_version=4)
    assert standard_dir("dist", 3) == Path("dist") / "fmi3"
    assert standard_dir("dist", 2) == standard_dir("dist", None) == Path("dist")


def test_values_by_fmi2_name_read_and_write_the_array_elements(state_space):
    with state_space.instantiate("ss") as inst:
        # before initialization FMI 3 allows no get: u[2] alone keeps u[1], u[3] at their starts
        inst.initialize({"u[2]": 5.0}, set_before_init=True)
        assert inst.get(["u[3]", "u[1]", "u[2]"]) == {"u[3]": 3.0, "u[1]": 1.0, "u[2]": 5.0}
        inst.real_writer(["u[3]"])([7.0])  # a partial write keeps the other elements
        assert list(inst.get_real(["u[1]", "u[2]", "u[3]"])) == [1.0, 5.0, 7.0]
        permuted = inst.real_reader(["y[3]", "u[2]", "y[1]"])
        whole = inst.real_reader(["y[1]", "y[2]", "y[3]", "u[1]", "u[2]", "u[3]"])
        assert inst.do_step(0.0, 0.1) == 0
        assert inst.last_step()["lastSuccessfulTime"] == 0.1
        y_and_u = whole().copy()
        raw = np.array(inst.slave.getFloat64([state_space.vr("y[1]"), state_space.vr("u[1]")], nValues=6))
        assert np.array_equal(y_and_u, raw)
        assert np.array_equal(permuted(), raw[[2, 4, 0]])
        assert y_and_u[0] != 1.0  # the step moved y: the read is the FMU's, not a start value


def test_fmu_state_round_trip_through_bytes(state_space):
    with state_space.instantiate("ss_state") as inst:
        inst.initialize()
        read = inst.real_reader(["y[1]", "y[2]", "y[3]"])
        inst.do_step(0.0, 0.1)
        state = inst.get_state()
        data = inst.serialize_state(state)
        inst.free_state(state)
        inst.do_step(0.1, 0.1)
        after = read().copy()
        restored = inst.deserialize_state(data)
        inst.set_state(restored)
        inst.free_state(restored)
        inst.do_step(0.1, 0.1)
        assert np.array_equal(read(), after)


def test_a_wrong_n_values_on_the_reference_fmu_raises_and_is_logged(state_space):
    with state_space.instantiate("ss_nvalues") as inst:
        inst.initialize()
        before = inst.log.count()
        with pytest.raises(FMICallException):
            inst.slave.getFloat64([state_space.vr("y[1]")], nValues=2)
        logged = [r.message for r in inst.log.since(before)]
        assert any("nValues" in m for m in logged), logged
        inst._failed = True  # the FMU is in its error state now: free without terminate


def test_a_refused_call_through_the_wrapper_carries_the_fmus_words(state_space):
    with state_space.instantiate("ss_wrapper") as inst:
        inst.initialize()
        with pytest.raises(FmuCallError, match="nValues"):
            inst._call(inst.slave.getFloat64, [state_space.vr("y[1]")], nValues=1)


# ---- our FMI 3 FMUs: the same view as their FMI 2 files ----------------------------------


@pytest.mark.parametrize("name", FMI3_MODELS)
def test_our_fmi3_fmu_shows_the_fmi2_names_and_types(name):
    fmi3 = load_fmu(fmi3_fmu(name), fmi_version=3)
    fmi2 = load_fmu(REPO_ROOT / "dist" / f"{name}.fmu", fmi_version=2)
    for causality in ("input", "output", "parameter"):
        assert fmi3.names(causality) == fmi2.names(causality), causality
    for n in fmi2.names():
        v2, v3 = fmi2.variable(n), fmi3.variable(n)
        assert (v3.type, v3.causality, v3.variability) == (v2.type, v2.causality, v2.variability), n
        if v2.start is not None and v2.type == "Real":
            assert float(v3.start) == float(v2.start), n


@pytest.mark.parametrize("name", FMI3_MODELS)
def test_a_wrong_n_values_on_our_fmu_raises_and_is_logged(name):
    archive = load_fmu(fmi3_fmu(name), fmi_version=3)
    arrays = [v for v in archive.model_description.modelVariables if v.dimensions and v.type == "Float64"]
    assert arrays, f"{name} has no Float64 array"
    array = arrays[0]
    with archive.instantiate(f"{name}_nvalues") as inst:
        inst.initialize()
        before = inst.log.count()
        with pytest.raises(FMICallException) as raised:
            inst.slave.getFloat64([array.valueReference], nValues=1)
        assert raised.value.status == 3  # fmi3Error
        logged = " | ".join(r.message for r in inst.log.since(before))
        assert "nValues" in logged or "values" in logged, logged
        inst._failed = True
