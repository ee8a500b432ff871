//! Issue 18, item 4, in process (what `platform cueing` computes: washout, plant and
//! controller in `cascade_ff` at 1 ms, the platform's true motion at the head): the shipped
//! washout defaults on the vehicle model's four manoeuvres cue the bump (more than 5 mm of
//! heave, its f_z perceived error at most 0.8 of no motion's), cue no manoeuvre worse than
//! issue 11's washout on the same chain, and still meet issue 11's targets.
//!
//! The vehicle's cues are `tests/data/vehicle_cues/*.csv`, written by
//! `platform-cosim vehicle-cues --dist dist --out tests/data/vehicle_cues` from
//! `dist/VehicleDynamics.fmu`; `tests/python/test_cueing_targets.py` checks that they are
//! what the vehicle FMU gives today.

use std::path::PathBuf;

use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::cueing::evaluation::{
    evaluate, evaluate_with, Chain, Manoeuvre, ManoeuvreMetrics, NoMotion, WARMUP,
};
use pneumatic_platform::cueing::tuning::{dominant_axis, dominant_ratio, summed_ratio};
use pneumatic_platform::cueing::{Algorithm, CueingParams};
use pneumatic_platform::plant::PlantParams;

/// The vehicle model's g (commonroad-vehicle-models), as `--set gravity=9.81`.
const VEHICLE_GRAVITY: f64 = 9.81;
const MANOEUVRES: [&str; 4] = ["braking", "lane_change", "step_steer", "bump"];
/// Index of f_z in `cueing::metrics::AXES`.
const F_Z: usize = 2;

fn manoeuvres() -> Vec<Manoeuvre> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/vehicle_cues");
    MANOEUVRES
        .iter()
        .map(|name| {
            let path = dir.join(format!("{name}.csv"));
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            Manoeuvre::from_csv(name, &text).unwrap()
        })
        .collect()
}

/// The shipped classical washout (`algorithm` = 1; the default is the planner).
fn washout() -> CueingParams {
    CueingParams {
        algorithm: Algorithm::Classical,
        ..CueingParams::default()
    }
}

fn metrics(cueing: CueingParams, manoeuvres: &[Manoeuvre]) -> Vec<ManoeuvreMetrics> {
    let chain = Chain {
        cueing: CueingParams {
            gravity: VEHICLE_GRAVITY,
            ..cueing
        },
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    manoeuvres
        .iter()
        .map(|m| evaluate(m, &chain).unwrap())
        .collect()
}

#[test]
fn the_shipped_washout_cues_the_bump_and_no_manoeuvre_worse_than_issue_11s() {
    let manoeuvres = manoeuvres();
    let shipped = metrics(washout(), &manoeuvres);
    let issue_11 = metrics(CueingParams::issue_11(), &manoeuvres);

    let bump = &shipped[3];
    assert_eq!(bump.name, "bump");
    assert!(
        bump.peak_heave_used > 5e-3,
        "the bump uses {} m of heave",
        bump.peak_heave_used
    );
    let f_z = bump.cueing[F_Z].rms_perceived_error / bump.no_motion[F_Z].rms_perceived_error;
    assert!(f_z <= 0.8, "bump f_z: {f_z} of no motion's");

    for (now, before) in shipped.iter().zip(&issue_11) {
        let (moving, still) = now.summed_error();
        let (moving_before, _) = before.summed_error();
        assert!(
            moving <= moving_before,
            "{}: summed perceived error {moving} > issue 11's {moving_before}",
            now.name
        );
        // Issue 11's targets.
        assert!(
            moving < still,
            "{}: {moving} not below no motion's {still}",
            now.name
        );
        assert!(summed_ratio(now) < 1.0);
        assert_eq!(now.end_stop_contacts, 0, "{}", now.name);
        // Since issue 22 the guard also limits the references' stroke acceleration (2.5 m/s²
        // at the rate limit, 3.5 at rest, so the platform follows them inside the workspace):
        // with issue 18's washout it shaped 18 % of the step steer; the washout re-tuned under
        // those limits (session 28, docs/cueing-tuning.md) keeps it within the tuning's 5 %
        // budget (4.8 % of the step steer measured, 1.0 % of the lane change).
        assert!(
            now.guard_active_fraction <= 0.05,
            "{}: guard active {}",
            now.name,
            now.guard_active_fraction
        );
        assert!(0.0 < now.peak_stroke_fraction && now.peak_stroke_fraction < 1.0);
    }
    for (index, axis) in [(0, 0), (2, 1)] {
        let m = &shipped[index];
        assert_eq!(dominant_axis(m), axis, "{}", m.name);
        assert!(
            dominant_ratio(m) <= 0.6,
            "{}: dominant axis at {}",
            m.name,
            dominant_ratio(m)
        );
    }
}

#[test]
fn issue_11s_washout_keeps_almost_no_heave_on_the_bump() {
    // What the retune changed: the same check fails on issue 11's values.
    let manoeuvres = manoeuvres();
    let bump = &metrics(CueingParams::issue_11(), &manoeuvres[3..])[0];
    assert!(bump.peak_heave_used < 5e-3, "{}", bump.peak_heave_used);
    let f_z = bump.cueing[F_Z].rms_perceived_error / bump.no_motion[F_Z].rms_perceived_error;
    assert!(f_z > 0.8, "{f_z}");
}

/// Issue 22, items 2 and 6: the predictive planner (`algorithm` = 2) with the shipped
/// defaults (tuned by `campaigns/predictive_tuning.toml`, docs/cueing-tuning.md), on the same
/// in-process chain, against the classical washout's figures computed here.
fn predictive_ratios(preview: bool, manoeuvres: &[Manoeuvre]) -> Vec<f64> {
    let chain = Chain {
        cueing: CueingParams {
            gravity: VEHICLE_GRAVITY,
            algorithm: Algorithm::Predictive,
            ..CueingParams::default()
        },
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    manoeuvres
        .iter()
        .map(|m| {
            let still = NoMotion::of(m, &chain).unwrap();
            let metrics = evaluate_with(m, &chain, &still, preview).unwrap();
            assert_eq!(
                metrics.end_stop_contacts, 0,
                "{}, preview {preview}",
                m.name
            );
            assert_eq!(metrics.solver_fallbacks, 0, "{}, preview {preview}", m.name);
            summed_ratio(&metrics)
        })
        .collect()
}

#[test]
fn the_shipped_predictive_planner_cues_every_manoeuvre_better_than_the_washout() {
    let manoeuvres = manoeuvres();
    let classical: Vec<f64> = metrics(washout(), &manoeuvres)
        .iter()
        .map(summed_ratio)
        .collect();
    let predictive = predictive_ratios(false, &manoeuvres);
    // Issue 22's targets without preview, met since session 27's forecast
    // (src/cueing/predictive/forecast.rs; docs/cueing-tuning.md, "The forecast"), with both
    // algorithms re-tuned by their campaigns in session 28 (docs/cueing-tuning.md,
    // "Session 28"), the planner's terminal weight on the otoliths and preview lead, and
    // (session 29) the full rate limit in bursts with the guard's followers
    // (docs/motion-cueing.md, "The previewed bump"): measured 0.386 / 0.761 / 0.398 / 0.305
    // against the washout's 0.626 / 0.913 / 0.546 / 0.497, i.e. 0.617, 0.834 and 0.729 of the
    // washout's on braking, lane change and step steer (targets 0.75, 0.9, 0.75). The bounds
    // are just above the figures: the step steer has little room (0.012 of the washout's
    // ratio from its target); the lane change moves by several hundredths with small changes
    // of the planner's weights, through the workspace guard (docs/cueing-tuning.md).
    for ((name, p), c) in MANOEUVRES.iter().zip(&predictive).zip(&classical) {
        assert!(p < c, "{name}: predictive {p} not below classical {c}");
    }
    assert!(
        predictive[3] <= 0.32,
        "bump: {} (target 0.8)",
        predictive[3]
    );
    for (index, most) in [(0, 0.63), (1, 0.85), (2, 0.74)] {
        let share = predictive[index] / classical[index];
        assert!(share <= most, "{}: {share} of classical", MANOEUVRES[index]);
    }
}

#[test]
fn the_shipped_predictive_planner_with_preview_meets_issue_22s_targets() {
    let manoeuvres = manoeuvres();
    let previewed = predictive_ratios(true, &manoeuvres);
    // Issue 22: within 1.2 times the bound on braking, lane change and step steer.
    for (index, target) in [(0, 0.30), (1, 0.59), (2, 0.40)] {
        assert!(
            previewed[index] <= target,
            "{}: {} > {target}",
            MANOEUVRES[index],
            previewed[index]
        );
    }
    // And the bump's target, 0.15: measured 0.145 since session 29, when the plan got the
    // guard's full rate limit in bursts (the guard's followers, src/cueing/guard.rs,
    // SUSTAINED_RATE_SHARE); 0.170 at 0.9 of it after session 28's re-tuning and the
    // planner's terminal weight on the otoliths and preview lead; 0.217 before them, 0.347
    // when the guard held 2.5 m/s² at any rate (docs/motion-cueing.md, "The previewed
    // bump"). With preview: 0.288 / 0.583 / 0.264 on braking, lane change and step steer.
    assert!(previewed[3] <= 0.15, "bump: {} > 0.15", previewed[3]);
    let without = predictive_ratios(false, &manoeuvres);
    for ((name, with), without) in MANOEUVRES.iter().zip(&previewed).zip(&without) {
        assert!(
            with < without,
            "{name}: the preview does not help ({with} vs {without})"
        );
    }
}
