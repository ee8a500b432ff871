"""The cueing chain vehicle dynamics → MotionCueing → MotionSystem (SPEC §1, §9; issue 11).

* The chain through fmpy (Gauss-Seidel, 10 ms; :mod:`platform_cosim.cueing.chain`), each run in
  a child python because the vehicle is a pythonfmu FMU: the signs of SPEC §9 on the platform
  itself (SPEC §2 frame: x backwards, actuator 1 at the front, actuator 2 on the right), the
  bump's return home, constant speed leaving the platform home, and 0 end-stop contacts; and
  issue 18's retuned washout against issue 11's on the four manoeuvres.
* The Python metric layer (:mod:`platform_cosim.cueing.metrics`): the vestibular models against
  their analytic step responses, the head kinematics against MotionCueing's own ``f_sim_*``.
* ``dist/CueingChain.ssp`` (the vehicle and the composed CueingChain.fmu, issue 22) in
  fmpy.ssp, libcosim and ECOS (child processes), each equal to the project's Jacobi master
  stepped as that master steps.
"""

from __future__ import annotations

import math
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from _helpers import ISSUE_11_WASHOUT
from conftest import REPO_ROOT
from platform_cosim.cueing import chain as cc
from platform_cosim.cueing import metrics as cm
from platform_cosim.masters import external as masters, ssp
from platform_cosim.cueing.manoeuvres import evaluate

DIST = REPO_ROOT / "dist"
CHAIN_SSP = DIST / "CueingChain.ssp"
T0 = cc.VEHICLE_MANOEUVRE_START  # s after the recorded t = 0
HOME = 0.25  # m
DEG = math.pi / 180.0
#: Run lengths here: enough for each check.
DURATION = {"constant": 4.0, "braking": 7.5, "lane_change": 8.0, "step_steer": 6.0, "bump": 6.0}
BUILD = {
    cc.VEHICLE_FILE: ".venv/bin/python -m vehicle_fmu.build --dist dist",
    cc.CUEING_FILE: "cargo run --release -p fmu-build",
    cc.MOTION_FILE: "cargo run --release -p fmu-build",
    "CueingChain.fmu": "cargo run --release -p fmu-build",
}


#: The signs and shapes here are the classical washout's channels (SPEC §9): its chains run it
#: (the default algorithm is the predictive planner, whose FMU chains test_cueing_chains.py and
#: test_cueing_preview_fmu.py run).
WASHOUT = {"algorithm": 1}


@pytest.fixture(scope="session")
def chain_fmus() -> Path:
    for name, how in BUILD.items():
        if not (DIST / name).is_file():
            pytest.fail(f"missing {DIST / name}: build it with `{how}`", pytrace=False)
    return DIST


@pytest.fixture(scope="session")
def chains(chain_fmus):
    """Every manoeuvre through the chain, two child processes at a time."""
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {m: pool.submit(cc.run_chain_isolated, m, DIST, DURATION[m], cc.STEP, 240.0, WASHOUT)
                   for m in DURATION}
        return {m: f.result() for m, f in futures.items()}


@pytest.fixture(scope="session")
def head_height(chain_fmus) -> float:
    from platform_cosim.cueing.manoeuvres import cueing_parameter

    return cueing_parameter(DIST / cc.CUEING_FILE, "head_height")


def _at(run, t: float) -> int:
    return int(np.argmin(np.abs(run.time - t)))


def _home_strokes(run) -> np.ndarray:
    return np.array([run[f"motion.q[{i}]"][0] for i in (1, 2, 3)])


# ---- the chain's behaviour: SPEC §9 signs on the platform ------------------------------------


def test_the_chain_starts_at_home_with_the_vehicle_cruising(chains):
    for name, run in chains.items():
        assert run.meta["warmup"] == cc.WARMUP and run.time[0] == 0.0
        assert abs(run["vehicle.v_x"][0] - 80 / 3.6) < 0.01, name
        for c in ("motion.roll_true", "motion.pitch_true"):
            assert abs(run[c][0]) < 0.1 * DEG, (name, c, run[c][0])
        assert abs(run["motion.heave_true"][0]) < 0.5e-3, name
        assert np.isfinite(run.data).all(), name


def test_braking_lowers_the_front_of_the_platform(chains):
    run = chains["braking"]
    hold = (run.time > T0 + 3.0) & (run.time < T0 + 5.5)
    assert (run["vehicle.f_x"][hold] < -2.5).all()
    assert (run["cueing.pitch_ref"][hold] < -5 * DEG).all(), "pitch_ref: negative lowers the front"
    assert (run["motion.pitch_true"][hold] < -5 * DEG).all(), run["motion.pitch_true"][hold].max() / DEG
    q1, q2, q3 = (run[f"motion.q[{i}]"] for i in (1, 2, 3))
    home = _home_strokes(run)
    assert (q1[hold] < home[0] - 0.05).all(), "actuator 1 (front) retracts"
    assert (q2[hold] > home[1] + 0.02).all() and (q3[hold] > home[2] + 0.02).all(), "the rear rises"
    # the simulator's own cue at the head is a braking cue too (tilt coordination)
    assert (run["cueing.f_sim_x"][hold] < -0.5).all()


def test_a_left_turn_lowers_the_platform_right_side(chains):
    run = chains["step_steer"]
    steady = run.time > T0 + 3.0
    assert (run["vehicle.f_y"][steady] > 3.5).all()
    assert (run["motion.roll_true"][steady] < -5 * DEG).all(), "roll about x backwards: negative = right side down"
    q1, q2, q3 = (run[f"motion.q[{i}]"] for i in (1, 2, 3))
    home = _home_strokes(run)
    assert (q2[steady] < home[1] - 0.03).all(), "actuator 2 (azimuth +60°, right) retracts"
    assert (q3[steady] > home[2] + 0.03).all(), "actuator 3 (azimuth −60°, left) extends"
    # the heave channel answers the turn's vertical cue too, and moves every leg alike
    heave = run["motion.heave_true"] - run["motion.heave_true"][0]
    assert (np.abs(q1[steady] - home[0] - heave[steady]) < 0.015).all(), "actuator 1 sits on the roll axis"
    assert (run["cueing.f_sim_y"][steady] > 0.5).all()


#: The literature's heave channel, faster than the defaults' (whose slow return home outlasts
#: the run), so that the return home shows within the run.
LITERATURE_HEAVE = {**WASHOUT, "k_z": 0.5, "omega_heave": 4.0}


def test_the_bump_lifts_the_platform_which_returns_home(chains, chain_fmus):
    default = chains["bump"]
    first = (default.time > T0) & (default.time < T0 + 0.45)
    lift = default["motion.heave_true"] - default["motion.heave_true"][0]
    assert lift[first].max() > 5e-3, "the defaults cue the bump with more than 5 mm of heave (issue 18)"
    assert T0 < default.time[np.argmax(lift * first)] < T0 + 0.45, "up first"
    run = cc.run_chain_isolated("bump", DIST, DURATION["bump"], cc.STEP, 240.0, LITERATURE_HEAVE)
    t = run.time
    first = (t > T0) & (t < T0 + 0.45)
    assert run["motion.heave_true"][first].max() > 5e-3, run["motion.heave_true"][first].max()
    k_up = np.argmax(run["motion.heave_true"] * first)
    assert T0 < t[k_up] < T0 + 0.45, "the platform rises during the bump's upward half"
    end = t > t[-1] - 0.5
    assert (np.abs(run["motion.heave_true"][end]) < 0.5e-3).all(), np.abs(run["motion.heave_true"][end]).max()
    assert (np.abs(run["cueing.heave_ref"][end]) < 0.5e-3).all()
    for c in ("motion.roll_true", "motion.pitch_true"):
        assert (np.abs(run[c][end] - run[c][0]) < 0.05 * DEG).all(), c


def test_constant_speed_leaves_the_platform_at_home(chains):
    run = chains["constant"]
    for c in ("motion.roll_true", "motion.pitch_true"):
        assert np.abs(run[c]).max() < 0.1 * DEG, (c, np.abs(run[c]).max() / DEG)
    assert np.abs(run["motion.heave_true"]).max() < 0.5e-3
    strokes = np.column_stack([run[f"motion.q[{i}]"] for i in (1, 2, 3)])
    assert np.abs(strokes - strokes[0]).max() < 1e-3


def test_no_end_stop_contact_on_any_manoeuvre(chains):
    for name, run in chains.items():
        strokes = np.column_stack([run[f"motion.q[{i}]"] for i in (1, 2, 3)])
        contacts = sum(cm.end_stop_contacts(strokes[:, i], 0.5) for i in range(3))
        print(f"\n{name}: strokes {strokes.min() * 1e3:.1f}..{strokes.max() * 1e3:.1f} mm, "
              f"guard scale min {run['cueing.guard_scale'].min():.3f}, {contacts} end-stop contacts")
        assert contacts == 0, name
        assert strokes.min() > 0.01 and strokes.max() < 0.49, name


def test_the_evaluation_reports_what_the_cueing_buys(chains, head_height):
    """The metrics are computed for every run; on the sustained cues (braking f_x, step steer
    f_y) the cueing is perceived closer to the vehicle than no motion, with a positive
    correlation."""
    results = {m: evaluate(run, head_height) for m, run in chains.items()}
    for m, r in results.items():
        assert r["workspace"]["end_stop_contacts"] == 0
        for axis in cm.AXES:
            for label in ("platform", "references", "no_motion"):
                assert math.isfinite(r[label][axis]["rms_perceived_error"]), (m, label, axis)
            assert math.isnan(r["no_motion"][axis]["correlation"]), "no motion has nothing to correlate"
            assert r["no_motion"][axis]["false_cue_time"] == 0.0
    for m, axis in (("braking", "f_x"), ("step_steer", "f_y")):
        p, n = results[m]["platform"][axis], results[m]["no_motion"][axis]
        print(f"\n{m} {axis}: perceived RMS error {p['rms_perceived_error']:.3g} vs no motion "
              f"{n['rms_perceived_error']:.3g} m/s², r = {p['correlation']:.2f}")
        assert p["rms_perceived_error"] < n["rms_perceived_error"]
        assert p["correlation"] > 0.3


def _summed(result: dict, label: str) -> float:
    """A run's summed RMS perceived error, each axis in units of its perception threshold."""
    threshold = {"f_x": cm.FALSE_CUE_FORCE, "f_y": cm.FALSE_CUE_FORCE, "f_z": cm.FALSE_CUE_FORCE,
                 "omega_x": cm.FALSE_CUE_RATE, "omega_y": cm.FALSE_CUE_RATE}
    return sum(result[label][a]["rms_perceived_error"] / threshold[a] for a in cm.AXES)


def test_the_chain_cues_no_manoeuvre_worse_than_issue_11s_washout(chain_fmus, head_height):
    """Issue 18, item 4, through the FMU chain: the retuned defaults against issue 11's
    washout, on the four manoeuvres at their full length (as :mod:`platform_cosim.cueing.manoeuvres`)."""
    names = ["braking", "lane_change", "step_steer", "bump"]
    now = cc.run_chains_isolated(names, DIST, jobs=2, cueing_parameters=WASHOUT)
    before = cc.run_chains_isolated(names, DIST, jobs=2, cueing_parameters={**WASHOUT, **ISSUE_11_WASHOUT})
    for name in names:
        r_now, r_before = evaluate(now[name], head_height), evaluate(before[name], head_height)
        s_now, s_before = _summed(r_now, "platform"), _summed(r_before, "platform")
        print(f"\n{name}: summed perceived error {s_now:.4f}, issue 11's washout {s_before:.4f} "
              f"(no motion {_summed(r_now, 'no_motion'):.4f})")
        assert s_now <= s_before, (name, s_now, s_before)
        assert r_now["workspace"]["end_stop_contacts"] == 0
    bump = evaluate(now["bump"], head_height)
    assert bump["workspace"]["peak_heave_used"] > 5e-3, bump["workspace"]["peak_heave_used"]
    assert bump["platform"]["f_z"]["rms_vs_no_motion"] <= 0.8, bump["platform"]["f_z"]


# ---- the metric layer ---------------------------------------------------------------------------


def test_vestibular_models_match_their_analytic_step_responses():
    period = 0.01
    t = np.arange(0, 40, period)
    step = np.ones_like(t)
    step[0] = 0.0  # at rest, then a unit step
    mid = t - period / 2  # Tustin's half-sample delay

    oto = cm.perceive(step, cm.otolith(), period)
    p1, p2 = -1 / 5.33, -1 / 0.66
    num = lambda s: 0.4 * (13.2 * s + 1)  # noqa: E731
    dden = lambda s: 2 * 5.33 * 0.66 * s + 5.33 + 0.66  # noqa: E731
    exact = 0.4 + sum(num(p) / (p * dden(p)) * np.exp(p * mid) for p in (p1, p2))
    assert np.abs(oto[1:] - exact[1:]).max() < 2e-3
    assert abs(oto[-1] - 0.4) < 1e-2, "a sustained specific force is felt at 0.4 of it"

    for tau in (cm.TAU_ROLL, cm.TAU_PITCH):
        scc = cm.perceive(step, cm.canal(tau), period)
        a, b, c = tau, 0.1, cm.TAU_ADAPTATION
        poles = (-1 / a, -1 / b, -1 / c)
        # N = τ_L τ_a s², D = (a s + 1)(b s + 1)(c s + 1): residues N(p)/(p D'(p)) of N/(s D)
        def dd(s):
            return a * (b * s + 1) * (c * s + 1) + b * (a * s + 1) * (c * s + 1) + c * (a * s + 1) * (b * s + 1)

        exact = sum(a * c * p * p / (p * dd(p)) * np.exp(p * mid) for p in poles)
        assert np.abs(scc[1:] - exact[1:]).max() < 2e-3, tau
        assert scc.max() > 0.5 and abs(scc[-1]) < 0.3, "the canal forgets a sustained rate"
    # started at the steady state of the first value: a constant is perceived as constant
    assert np.allclose(cm.perceive(np.full(500, 2.0), cm.otolith(), period), 0.8)
    assert np.abs(cm.perceive(np.full(500, 0.3), cm.canal(6.1), period)).max() < 1e-8


def test_metrics_of_identical_opposite_and_absent_cues():
    period = 0.01
    t = np.arange(0, 10, period)
    fx = np.where(t > 1, -3.0, 0.0)
    vehicle = {"f_x": fx, "f_y": 0 * t, "f_z": np.full_like(t, cm.G_VEHICLE), "omega_x": 0.1 * np.sin(t),
               "omega_y": 0 * t, "omega_z": 0 * t}
    same = dict(vehicle, f_z=np.full_like(t, cm.G_RUST))
    m = cm.PERCEIVED(vehicle, same, period)
    assert m["f_x"]["rms_perceived_error"] == 0.0 and abs(m["f_x"]["correlation"] - 1) < 1e-12
    assert m["f_z"]["rms_perceived_error"] == 0.0, "each side's f_z is taken minus its own g"
    opposite = dict(same, f_x=-fx)
    m = cm.PERCEIVED(vehicle, opposite, period)
    none = cm.PERCEIVED(vehicle, cm.no_motion(vehicle), period)
    assert m["f_x"]["false_cue_time"] > 8.0 and m["f_x"]["correlation"] < -0.99
    assert abs(m["f_x"]["rms_perceived_error"] - 2 * none["f_x"]["rms_perceived_error"]) < 1e-12
    assert none["f_x"]["false_cue_time"] == 0.0 and math.isnan(none["f_x"]["correlation"])
    assert cm.end_stop_contacts(np.array([0.2, 0.0, 0.0, 0.1, 0.5, 0.3, 0.0]), 0.5) == 3


def test_head_kinematics_equal_the_cueing_fmus_own_at_its_sample_period(chain_fmus, head_height):
    """Stepped at its own 1 ms, MotionCueing's f_sim_*/omega_sim_* are the head kinematics of
    its references: the Python port gives the same numbers (signs and axes included)."""
    from platform_cosim.masters.fmu import load_fmu

    arch = load_fmu(DIST / cc.CUEING_FILE)
    h = 1e-3
    outs = ["roll_ref", "pitch_ref", "heave_ref", "f_sim_x", "f_sim_y", "f_sim_z", "omega_sim_x", "omega_sim_y", "omega_sim_z"]
    rows = []
    with arch.instantiate("cueing_head") as inst:
        inst.initialize({})
        read, write = inst.real_reader(outs), inst.real_writer(list(cc.CUES))
        rows.append(np.array(read()))
        for k in range(2500):
            t = k * h
            write([-2.0 * min(t, 1.0), 1.5 * math.sin(2.0 * t), cm.G_RUST + 0.8 * math.sin(5.0 * t),
                   0.3 * math.sin(3.0 * t), 0.2 * math.sin(2.5 * t), 0.0])
            inst.do_step(t, h)
            rows.append(np.array(read()))
    rows = np.array(rows)
    port = cm.head_cues(rows[:, 0], rows[:, 1], rows[:, 2], h, head_height)
    names = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"]
    for j, name in enumerate(names, start=3):
        scale = max(1.0, np.abs(rows[:, j]).max())
        assert np.abs(port[name][2:] - rows[2:, j]).max() < 1e-9 * scale, name
    assert np.abs(rows[:, 4]).max() > 0.1 and np.abs(rows[:, 6]).max() > 0.01, "the run moved"


# ---- the SSP in the external masters -----------------------------------------------------------


def test_cueing_chain_ssp_embeds_the_current_fmus_and_is_wired_as_documented(chain_fmus):
    from fmpy.ssp.ssd import read_ssd

    if not CHAIN_SSP.is_file():
        pytest.fail(f"missing {CHAIN_SSP}: run `.venv/bin/platform-cosim ssp "
                    f"--dist dist --cueing-chain` after building the FMUs", pytrace=False)
    with zipfile.ZipFile(CHAIN_SSP) as z:
        for r in (n for n in z.namelist() if n.startswith("resources/")):
            assert z.read(r) == (DIST / Path(r).name).read_bytes(), f"{r} is stale: rewrite {CHAIN_SSP}"
    ssd = read_ssd(str(CHAIN_SSP), validate=True)
    conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert conns == {("vehicle", n, "chain", n) for n in cc.CUES}
    assert {c.name for c in ssd.system.elements} == {"vehicle", "chain"}
    pset = ssp.read_parameter_set(CHAIN_SSP)
    # The chain's gravity is the vehicle model's g (the planner would cue the 0.00335 m/s²
    # between it and standard gravity as a sustained vertical force).
    assert pset == {"vehicle.manoeuvre": 1, "chain.mode": 3, "chain.gravity": 9.81}
    assert ssp.read_experiment(CHAIN_SSP) == (0.0, 12.0, 0.01)


@pytest.fixture(scope="session")
def master_runs(chain_fmus, tmp_path_factory):
    """Each master on the chain (2 s: the vehicle starts braking at 1 s) and our Jacobi master
    with its scheme, every run in a child python that leaves by os._exit."""
    path = ssp.write_cueing_chain(tmp_path_factory.mktemp("chain") / "CueingChain.ssp", DIST / cc.VEHICLE_FILE,
                                  DIST / cc.CUEING_FILE, DIST / cc.MOTION_FILE, stop_time=2.0,
                                  chain_fmu=DIST / "CueingChain.fmu")
    jobs = {(m, kind): (m if kind == "master" else f"jacobi:{'fmpy.ssp' if m == 'fmpy' else m}")
            for m in ("fmpy", "libcosim", "ecos") for kind in ("master", "ours")}
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {k: pool.submit(masters.run_isolated, runner, path, None, None, 120.0, True) for k, runner in jobs.items()}
        return {k: f.result() for k, f in futures.items()}


@pytest.mark.parametrize("master", ["fmpy", "libcosim", "ecos"])
def test_cueing_chain_runs_in_each_master_as_our_jacobi_master(master_runs, master):
    rec, ref = master_runs[(master, "master")], master_runs[(master, "ours")]
    assert rec.columns == ref.columns
    assert rec.data.shape == ref.data.shape == (200, len(rec.columns))
    assert np.abs(rec.time - ref.time).max() <= 1e-12
    diff = ref.max_abs_diff(rec)
    worst = max(diff, key=diff.get)
    print(f"\n{master}: {len(rec.time)} steps, max |difference| from our Jacobi master {diff[worst]:.3g} ({worst})")
    assert diff[worst] <= 1e-12, {c: d for c, d in diff.items() if d > 1e-12}
    # the parameter set reached the FMUs: the vehicle brakes (manoeuvre 1), the cueing (the
    # predictive planner, the default) tilts
    assert rec["vehicle.f_x"][-1] < -2.0
    assert rec["chain.pitch_tilt"][-1] < -1 * DEG
    if master == "fmpy":
        # fmpy.ssp feeds 0.0 to every input on the first step: the cueing settles on f_z = 0,
        # then sees a +9.81 m/s² vertical step, which the planner cues within the workspace
        # (strokes within the margins), the tilt for the braking still on its side
        assert rec["chain.pitch_ref"][-1] < 0.0 and rec["chain.pitch_true"][-1] < 0.0
        strokes = np.column_stack([rec[f"chain.q[{i}]"] for i in (1, 2, 3)])
        assert strokes.min() > 0.01 and strokes.max() < 0.49
    else:
        assert rec["chain.pitch_ref"][-1] < -1 * DEG and rec["chain.pitch_true"][-1] < -1 * DEG
