"""The tuning targets of issues 11 and 18, on the external vehicle model's four manoeuvres (SPEC
§9), as the Rust crate measures them (``platform cueing``): the vehicle FMU's cues at the
driver's head, the washout with its default (tuned) gains, plant and controller at 1 ms, and the
vestibular models applied to the vehicle's cues and to the cues of the platform's true motion,
against the platform held at home ("no motion").

Targets (issue 11, item 4):
* on every manoeuvre the summed RMS perceived error is below that of no motion (errors in units
  of the perception thresholds, so force and rotation weigh alike);
* on braking and on the step steer, where the cue is sustained, the dominant axis's perceived
  error is at most 60 % of no motion's;
* no end-stop contact, the guard active at most 5 % of the time.

Targets (issue 18, item 4: the washout retuned once ``cascade_ff`` moved the axes independently):
* the bump is cued: more than 5 mm of heave, its f_z perceived error at most 0.8 of no motion's
  (issue 11's washout, which kept almost no heave, misses both);
* no manoeuvre's summed perceived error is worse than with issue 11's washout.

The vehicle cues the crate's own test (``tests/cueing_targets.rs``) reads are committed in
``tests/data/vehicle_cues``; a test here checks that they are what the vehicle FMU gives.
"""

from __future__ import annotations

import json
import subprocess

import pytest

from _helpers import ISSUE_11_WASHOUT
from conftest import CHECKOUT_ROOT, PLATFORM_CLI, _require
from platform_cosim.cueing.vehicle_cues import MANOEUVRES, write_vehicle_cues

#: The vehicle model (commonroad-vehicle-models) uses g = 9.81.
VEHICLE_GRAVITY = 9.81
#: The crate's copy of the vehicle cues (tests/cueing_targets.rs).
COMMITTED_CUES = CHECKOUT_ROOT / "tests" / "data" / "vehicle_cues"
F_Z = 2  # index of f_z in the axes


@pytest.fixture(scope="module")
def vehicle_csvs(tmp_path_factory, plant_path):
    out = tmp_path_factory.mktemp("vehicle")
    return {path.stem: path for path in write_vehicle_cues(plant_path.parent, out)}


def cueing(csvs: dict, names=MANOEUVRES, **parameters) -> dict:
    # The washout's targets: algorithm 1 unless told otherwise (the default is the planner).
    parameters = {"algorithm": 1, **parameters}
    cli = _require(PLATFORM_CLI)
    cmd = [str(cli), "cueing", "--json", "--set", f"gravity={VEHICLE_GRAVITY}"]
    for name, value in parameters.items():
        cmd += ["--set", f"{name}={value}"]
    for name in names:
        cmd += ["--vehicle", str(csvs[name])]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return {m["name"]: m for m in json.loads(proc.stdout)["manoeuvres"]}


@pytest.fixture(scope="module")
def results(vehicle_csvs) -> dict:
    results = cueing(vehicle_csvs)
    for name, m in results.items():
        print(f"\n{name}: summed {m['summed_perceived_error']:.3f} vs no motion {m['summed_no_motion']:.3f}; "
              f"dominant {m['dominant_axis']} at {100 * m['dominant_ratio']:.0f} %; guard {100 * m['guard_active_fraction']:.1f} %; "
              f"peak stroke {1e3 * m['peak_stroke_used']:.0f} mm")
    return results


def test_no_manoeuvre_touches_an_end_stop_or_overuses_the_guard(results):
    assert set(results) == set(MANOEUVRES)
    for name, m in results.items():
        assert m["end_stop_contacts"] == 0, name
        # Issue 22 item 4: the true strokes keep the margin and the leg speeds their limit.
        assert m["stroke_margin_violations"] == 0 and m["leg_speed_violations"] == 0, name
        # The guard limits the references' stroke acceleration since issue 22 (so the platform
        # follows them inside the workspace): it shaped 19 % of the step steer with issue 18's
        # washout; the washout re-tuned under those limits (session 28, docs/cueing-tuning.md)
        # keeps it within the tuning's 5 % budget (4.8 % of the step steer measured).
        assert m["guard_active_fraction"] <= 0.05, (name, m["guard_active_fraction"])
        assert 0.0 < m["peak_stroke_fraction"] < 1.0, name


@pytest.mark.parametrize("name", MANOEUVRES)
def test_cueing_is_perceived_better_than_no_motion(results, name):
    m = results[name]
    assert m["summed_perceived_error"] < m["summed_no_motion"], m


@pytest.mark.parametrize("name, axis", [("braking", "f_x"), ("step_steer", "f_y")])
def test_sustained_cues_lose_at_least_40_percent_of_their_error(results, name, axis):
    m = results[name]
    assert m["dominant_axis"] == axis
    assert m["dominant_ratio"] <= 0.6, m["dominant_ratio"]


def _f_z_ratio(m: dict) -> float:
    return m["cueing"][F_Z]["rms_perceived_error"] / m["no_motion"][F_Z]["rms_perceived_error"]


@pytest.fixture(scope="module")
def issue_11(vehicle_csvs) -> dict:
    return cueing(vehicle_csvs, **ISSUE_11_WASHOUT)


def test_the_bump_is_cued_with_heave(results, issue_11):
    bump = results["bump"]
    print(f"\nbump: heave used {1e3 * bump['peak_heave_used']:.1f} mm, f_z at {_f_z_ratio(bump):.3f} of no motion "
          f"(issue 11's washout: {1e3 * issue_11['bump']['peak_heave_used']:.2f} mm, {_f_z_ratio(issue_11['bump']):.3f})")
    assert bump["peak_heave_used"] > 5e-3, bump["peak_heave_used"]
    assert _f_z_ratio(bump) <= 0.8, _f_z_ratio(bump)
    # the targets tell the washouts apart: issue 11's missed both
    assert issue_11["bump"]["peak_heave_used"] < 5e-3
    assert _f_z_ratio(issue_11["bump"]) > 0.8


@pytest.mark.parametrize("name", MANOEUVRES)
def test_no_manoeuvre_is_cued_worse_than_with_issue_11s_washout(results, issue_11, name):
    now, before = results[name]["summed_perceived_error"], issue_11[name]["summed_perceived_error"]
    print(f"\n{name}: summed perceived error {now:.4f}, issue 11's washout {before:.4f}")
    assert now <= before, (now, before)


@pytest.mark.parametrize("name", MANOEUVRES)
def test_the_committed_vehicle_cues_are_the_vehicle_models(vehicle_csvs, name):
    committed = (COMMITTED_CUES / f"{name}.csv").read_text()
    assert committed == vehicle_csvs[name].read_text(), (
        f"{COMMITTED_CUES / name}.csv is stale: rewrite it with "
        "`.venv/bin/platform-cosim vehicle-cues --dist dist --out tests/data/vehicle_cues`")
