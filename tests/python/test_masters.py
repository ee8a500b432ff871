"""The FMUs in the external co-simulation masters: fmpy.ssp, the OSP libcosim (libcosimpy) and
ECOS (ecospy), through the SSP packages ``dist/PlatformLoop.ssp`` and ``dist/MotionSystem.ssp``
(written by ``platform-cosim ssp --dist dist``).

* ``mode`` (an FMI Integer) reaches the controller in libcosim and ECOS through the package's
  parameter set: mode 1 gives the joint-mode heave error of the pulse run (> 2 mm), mode 2
  the cascade's (< 0.2 mm), with the real SPEC §6 metric over the whole 26 s run.
* Each master's result equals the project's own master stepped the same way
  (:mod:`platform_cosim.masters.jacobi`, Jacobi with the master's quirks) within 1e-12 on every
  output column.

libcosim and ECOS run in a child process (``masters.run_isolated``, with a timeout), so that
a crash of a native master fails a test instead of the session.
"""

from __future__ import annotations

import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO_ROOT, _require
from platform_cosim.masters import external as masters, jacobi, ssp
from platform_cosim.masters.fmu import load_fmu
from platform_cosim.masters.closed_loop import COLUMNS, Trajectory
from platform_cosim.experiments.metrics import compute_metrics
from platform_cosim.experiments.references import pulse_reference

DIST = REPO_ROOT / "dist"
PLATFORM_LOOP = DIST / "PlatformLoop.ssp"
MOTION_SSP = DIST / "MotionSystem.ssp"
TOLERANCE = 1e-12
EXTERNAL = ("libcosim", "ecos")
SCHEME = {"fmpy": jacobi.FMPY_SSP, "libcosim": jacobi.LIBCOSIM, "ecos": jacobi.ECOS}
BUILD = "run `.venv/bin/platform-cosim ssp --dist dist` after fmu-build"


def _require_ssp(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"missing {path}: {BUILD}", pytrace=False)
    return path


@pytest.fixture(scope="session")
def motion_fmu():
    return load_fmu(_require(DIST / "MotionSystem.fmu"))


@pytest.fixture(scope="session")
def packages(plant_path, controller_path):
    paths = {"PlatformLoop": _require_ssp(PLATFORM_LOOP), "MotionSystem": _require_ssp(MOTION_SSP)}
    _require(DIST / "MotionSystem.fmu")
    return paths


# ---- the packages themselves ---------------------------------------------------------------


def test_packages_embed_the_current_fmus_and_validate(packages):
    """The .ssp files hold byte-for-byte the FMUs in dist/ (a stale package fails), their SSD
    validates against the SSP 1.0 schema (fmpy's reader), and they are wired as documented."""
    from fmpy.ssp.ssd import read_ssd

    for name, path in packages.items():
        with zipfile.ZipFile(path) as z:
            resources = [n for n in z.namelist() if n.startswith("resources/")]
            assert resources, name
            for r in resources:
                assert z.read(r) == (DIST / Path(r).name).read_bytes(), f"{path}: {r} is not dist/{Path(r).name}; {BUILD}"
        read_ssd(str(path), validate=True)
    start, stop, h = ssp.read_experiment(packages["PlatformLoop"])
    assert (start, h) == (0.0, 1e-3)
    assert ssp.read_experiment(packages["MotionSystem"])[2] == 10e-3
    pset = ssp.read_parameter_set(packages["PlatformLoop"])
    assert isinstance(pset["controller.mode"], int)
    assert set(pset) == {"controller.mode", "controller.roll_ref", "controller.pitch_ref", "controller.heave_ref"}

    ssd = read_ssd(str(packages["PlatformLoop"]))
    conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    plant, controller = load_fmu(DIST / "PneumaticPlatform.fmu"), load_fmu(DIST / "CascadeController.fmu")
    expected = {("plant", n, "controller", n) for n in plant.names("output") if n in controller.names("input")}
    expected |= {("controller", n, "plant", n) for n in plant.names("input")}
    assert conns == expected
    assert len([c for c in conns if c[0] == "plant"]) == 6 and len([c for c in conns if c[0] == "controller"]) == 3


# ---- mode reaches the controller in libcosim and ECOS --------------------------------------


@pytest.fixture(scope="session")
def pulse_packages(tmp_path_factory, plant_path, controller_path, motion_fmu):
    """PlatformLoop / MotionSystem packages with mode 1 or 2 in the parameter set, references 0
    (the pulse is driven through each master's API), 26 s."""
    out = tmp_path_factory.mktemp("pulse_ssp")
    zero = {"roll_ref": 0.0, "pitch_ref": 0.0, "heave_ref": 0.0}
    made = {}
    for mode in (1, 2):
        made[("PlatformLoop", mode)] = ssp.write_platform_loop(
            out / f"PlatformLoop_mode{mode}.ssp", plant_path, controller_path, mode=mode, references=zero, stop_time=26.0)
        made[("MotionSystem", mode)] = ssp.write_motion_system(
            out / f"MotionSystem_mode{mode}.ssp", DIST / "MotionSystem.fmu", mode=mode, references=zero, stop_time=26.0)
    return made


ZERO = {"roll_ref": 0.0, "pitch_ref": 0.0, "heave_ref": 0.0}


def _trajectory(rec: jacobi.Record, plant: str, controller: str, h: float) -> Trajectory:
    """The master's record (outputs at the end of each step) as a COLUMNS trajectory at t_{k+1}."""
    n = len(rec.time)
    t = np.array([(k + 1) * h for k in range(n)])
    assert np.allclose(rec.time, t, rtol=0, atol=1e-9), "the master's time grid is not the step grid"
    data = np.empty((n, len(COLUMNS)))
    data[:, 0] = t
    data[:, 1:4] = np.array([pulse_reference(x) for x in t])
    for j, c in enumerate(COLUMNS[4:], start=4):
        part = controller if (c.startswith("q_ref") or c.startswith("u[")) else plant
        data[:, j] = rec[f"{part}.{c}"]
    return Trajectory(data)


@pytest.fixture(scope="session")
def pulse_record(pulse_packages):
    """``pulse_record(master, package, mode)``: the master's 26 s pulse run (cached)."""
    cache = {}

    def run(master: str, package: str, mode: int) -> jacobi.Record:
        key = (master, package, mode)
        if key not in cache:
            controller = "controller" if package == "PlatformLoop" else "motion"
            cache[key] = masters.run_isolated(master, pulse_packages[key[1:]], pulse_component=controller, timeout=120)
        return cache[key]

    return run


def _parts(package: str) -> tuple[str, str]:
    return ("plant", "controller") if package == "PlatformLoop" else ("motion", "motion")


@pytest.mark.parametrize("package", ["PlatformLoop", "MotionSystem"])
@pytest.mark.parametrize("master", EXTERNAL)
def test_mode_from_the_parameter_set_reaches_the_controller(pulse_packages, pulse_record, master, package):
    """Pulse run, 26 s: mode = 1 gives joint control's heave plateau error (> 2 mm), mode = 2
    the cascade's (< 0.2 mm). Had the master dropped ``mode``, both would be the default."""
    plant, controller = _parts(package)
    heave = {}
    for mode in (1, 2):
        h = ssp.read_experiment(pulse_packages[(package, mode)])[2]
        rec = pulse_record(master, package, mode)
        assert len(rec.time) == round(26.0 / h)
        traj = _trajectory(rec, plant, controller, h)
        assert np.isfinite(traj.data).all()
        m = compute_metrics(traj, "pulse")
        heave[mode] = m["plateau_error"]["heave"] * 1e3
        joints = [e * 1e3 for e in m["joint_plateau_error"]]
        print(f"\n{master} {package} mode {mode}: heave plateau error {heave[mode]:.6g} mm, "
              f"joints {', '.join(f'{e:.3g}' for e in joints)} mm")
        if mode == 1:
            assert max(joints) < 0.1, f"joint mode: joints must settle, got {joints} mm"
    assert heave[1] > 2.0, f"{master}: mode = 1 did not give joint-mode behaviour: {heave[1]} mm"
    assert heave[2] < 0.2, f"{master}: mode = 2 did not give cascade behaviour: {heave[2]} mm"


@pytest.mark.parametrize("package", ["PlatformLoop", "MotionSystem"])
@pytest.mark.parametrize("master", EXTERNAL)
def test_pulse_through_master_equals_our_jacobi_master(pulse_packages, pulse_record, plant_fmu, controller_fmu,
                                                        motion_fmu, master, package):
    """The pulse runs above, references driven through the master's API, equal the project's
    Jacobi master with the same scheme and the same references within 1e-12."""
    plant, controller = _parts(package)
    for mode in (1, 2):
        path = pulse_packages[(package, mode)]
        start, stop, h = ssp.read_experiment(path)
        if package == "PlatformLoop":
            comps, conns = jacobi.platform_loop_components(plant_fmu, controller_fmu, {"mode": mode, **ZERO})
        else:
            comps, conns = [jacobi.Component("motion", motion_fmu, {"mode": mode, **ZERO})], []
        ref = jacobi.simulate_jacobi(comps, conns, h, stop, SCHEME[master], external=masters.pulse_heave(controller))
        rec = pulse_record(master, package, mode)
        diff = ref.max_abs_diff(rec)
        worst = max(diff, key=diff.get)
        print(f"\n{master} {package} mode {mode} pulse: max |difference| {diff[worst]:.3g} ({worst}); "
              f"steps the FMU discarded (and the master ignored): {ref.discards}")
        assert diff[worst] <= TOLERANCE, f"{master} {package} mode {mode}: {diff}"


def test_motion_system_steps_at_accumulated_communication_points(motion_fmu):
    """fmpy.ssp and ECOS hand fmi2DoStep t_k accumulated as t += h; at 10 ms that drifts off
    the multiples of T_inner by up to ~1e-12 s over the 26 s run. MotionSystem must step
    through it (SPEC §8: any communication step); ECOS ignores a Discard and runs on."""
    with motion_fmu.instantiate("motion_accumulated") as inst:
        inst.log.limit = 10
        inst.initialize({"mode": 2})
        t, h, k = 0.0, 0.01, 0
        while t < 26.0:
            try:
                inst.do_step(t, h)
            except Exception as e:
                pytest.fail(f"MotionSystem refused doStep({t!r}, {h}) at step {k} (k·h = {k * h!r}): {e}; "
                            f"FMU log: {[str(r) for r in inst.log.records]}", pytrace=False)
            t += h
            k += 1


# ---- every master equals the project's master stepped the same way -------------------------


@pytest.fixture(scope="session")
def jacobi_reference(plant_fmu, controller_fmu, motion_fmu, packages):
    """``jacobi_reference(package, master)``: our Jacobi run with that master's scheme (cached)."""
    cache = {}

    def run(package: str, master: str) -> jacobi.Record:
        key = (package, master)
        if key not in cache:
            path = packages[package]
            start, stop, h = ssp.read_experiment(path)
            pset = ssp.read_parameter_set(path)
            if package == "PlatformLoop":
                params = {k.split(".", 1)[1]: v for k, v in pset.items() if k.startswith("controller.")}
                comps, conns = jacobi.platform_loop_components(plant_fmu, controller_fmu, params)
            else:
                params = {k.split(".", 1)[1]: v for k, v in pset.items() if k.startswith("motion.")}
                comps, conns = [jacobi.Component("motion", motion_fmu, params)], []
            cache[key] = jacobi.simulate_jacobi(comps, conns, h, stop, SCHEME[master], start_time=start)
        return cache[key]

    return run


@pytest.fixture(scope="session")
def master_record(packages):
    cache = {}

    def run(package: str, master: str) -> jacobi.Record:
        key = (package, master)
        if key not in cache:
            if master == "fmpy":
                cache[key] = masters.run_fmpy_ssp(packages[package])
            else:
                cache[key] = masters.run_isolated(master, packages[package], timeout=120)
        return cache[key]

    return run


@pytest.mark.parametrize("package", ["PlatformLoop", "MotionSystem"])
@pytest.mark.parametrize("master", ["fmpy", "libcosim", "ecos"])
def test_master_equals_our_jacobi_master(master_record, jacobi_reference, master, package):
    rec = master_record(package, master)
    ref = jacobi_reference(package, master)
    start, stop, h = ssp.read_experiment(PLATFORM_LOOP if package == "PlatformLoop" else MOTION_SSP)
    assert rec.columns == ref.columns, f"{master}: columns {rec.columns} vs {ref.columns}"
    assert rec.data.shape == ref.data.shape, f"{master}: {rec.data.shape} rows/cols vs ours {ref.data.shape}"
    assert len(rec.time) >= round((stop - start) / h)
    assert np.isfinite(rec.data).all()
    assert np.abs(rec.time - ref.time).max() <= 1e-12
    diff = ref.max_abs_diff(rec)
    worst = max(diff, key=diff.get)
    print(f"\n{master} {package}: {len(rec.time)} steps, max |difference| {diff[worst]:.3g} ({worst})")
    bad = {c: d for c, d in diff.items() if not d <= TOLERANCE}
    assert not bad, f"{master} {package} differs from our Jacobi master by more than {TOLERANCE}: {bad}"
    # the run did something: the platform moved to the references
    pset = ssp.read_parameter_set(PLATFORM_LOOP if package == "PlatformLoop" else MOTION_SSP)
    part = "plant" if package == "PlatformLoop" else "motion"
    ctrl = "controller" if package == "PlatformLoop" else "motion"
    assert abs(rec[f"{part}.heave_true"][-1] - pset[f"{ctrl}.heave_ref"]) < 2e-3
    assert abs(rec[f"{part}.roll_true"][-1] - pset[f"{ctrl}.roll_ref"]) < math.radians(0.2)


def test_the_schemes_quirks_matter(master_record, jacobi_reference, plant_fmu, controller_fmu, packages):
    """The mimicked quirks are real: fmpy.ssp's zero first inputs and libcosim's nanosecond
    time each change the two-FMU result, so the 1e-12 agreement above is not by chance."""
    fmpy_rec = master_record("PlatformLoop", "fmpy")
    ecos_like = jacobi_reference("PlatformLoop", "ecos")  # same time arithmetic, no zero first inputs
    n = min(len(fmpy_rec.time), len(ecos_like.time))
    d = np.abs(fmpy_rec.data[:n] - ecos_like.data[:n]).max()
    print(f"\nfmpy.ssp vs Jacobi without its zero first inputs: {d:.3g}")
    assert d > 1e-6
    cosim = master_record("PlatformLoop", "libcosim")
    d = np.abs(cosim.data - ecos_like.data).max()
    print(f"libcosim vs Jacobi with t += h: {d:.3g}")
    assert d > 0.0
