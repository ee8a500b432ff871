//! Safe under anything (issue 22, item 4): the seeded random drive (src/cueing/random_drive.rs:
//! steps up to ±8 m/s², ±60°/s, held 0.05–2 s, noise on every sample) through the in-process
//! chain at 1 ms (MotionCueing, then plant and controller: what MotionSystem computes).
//!
//! What holds: the chain runs the drive with every metric finite, the predictive planner's
//! solves all succeed (its workspace rows are soft, so every program is feasible), and the
//! platform's TRUE strokes stay out of the stroke margin, its legs within `rate_fraction ·
//! v_max` (central differences over ±5 ms) and off the end stops, with both algorithms.
//! That is the guard's doing (src/cueing/guard.rs): the references keep the closed loop's
//! tracking room from the margin, a share of the rate limit, a stroke-acceleration limit
//! and stoppability, so they are smooth enough for the platform to follow.
//!
//! Three minutes of the drive here (about a minute in release mode); the full 30 minutes run
//! through `platform cueing --random-drive SEED` and, for the planner's time, in
//! `cargo bench --bench predictive_cueing` (docs/performance.md).

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::cueing::evaluation::{
    evaluate_with, Chain, ManoeuvreMetrics, NoMotion, WARMUP,
};
use pneumatic_platform::cueing::random_drive::random_manoeuvre;
use pneumatic_platform::cueing::{Algorithm, CueingParams};
use pneumatic_platform::plant::PlantParams;

fn run(algorithm: Algorithm, seed: u64, minutes: f64) -> ManoeuvreMetrics {
    let chain = Chain {
        cueing: CueingParams {
            algorithm,
            gravity: 9.81,
            ..CueingParams::default()
        },
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    let drive = random_manoeuvre(seed, 60.0 * minutes, chain.cueing.period, 9.81);
    let still = NoMotion::of(&drive, &chain).unwrap();
    let m = evaluate_with(&drive, &chain, &still, false).unwrap();
    eprintln!(
        "{algorithm:?}, seed {seed}, {minutes} min: end-stop contacts {}, stroke-margin \
         violations {}, leg-speed violations {} (samples × legs); peak stroke used {:.1} mm \
         ({:.0} %), guard active {:.1} %, summed ratio {:.3}, solver fallbacks {}",
        m.end_stop_contacts,
        m.stroke_margin_violations,
        m.leg_speed_violations,
        1e3 * m.peak_stroke_used,
        100.0 * m.peak_stroke_fraction,
        100.0 * m.guard_active_fraction,
        m.summed_error().0 / m.summed_error().1,
        m.solver_fallbacks
    );
    m
}

fn assert_finite(m: &ManoeuvreMetrics) {
    let (moving, still) = m.summed_error();
    assert!(moving.is_finite() && still.is_finite(), "{m:?}");
    for axis in m.cueing.iter().chain(&m.no_motion) {
        assert!(axis.rms_perceived_error.is_finite(), "{m:?}");
    }
    // The drive moves the platform: a test of the workspace, not of a platform at rest.
    assert!(m.peak_stroke_fraction > 0.3, "{}", m.peak_stroke_fraction);
}

fn assert_inside(m: &ManoeuvreMetrics) {
    assert_eq!(m.end_stop_contacts, 0);
    assert_eq!(m.stroke_margin_violations, 0);
    assert_eq!(m.leg_speed_violations, 0);
}

#[test]
fn the_chain_runs_the_random_drive_finite_without_fallbacks() {
    let m = run(Algorithm::Predictive, 1, 3.0);
    assert_finite(&m);
    assert_eq!(m.solver_fallbacks, 0);
    assert_finite(&run(Algorithm::Classical, 1, 3.0));
}

#[test]
fn the_predictive_chain_stays_inside_on_the_random_drive() {
    assert_inside(&run(Algorithm::Predictive, 1, 3.0));
    assert_inside(&run(Algorithm::Predictive, 2, 1.0));
}

#[test]
fn the_classical_chain_stays_inside_on_the_random_drive() {
    assert_inside(&run(Algorithm::Classical, 1, 3.0));
}
