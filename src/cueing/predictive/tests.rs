//! Tests of the predictive planner: its plans keep the constraints, its fallback engages and
//! stays feasible, its references stay inside on the manoeuvres.

use super::*;
use crate::cueing::params::Algorithm;
use crate::test_numbers::Numbers;

fn predictive() -> CueingParams {
    CueingParams {
        algorithm: Algorithm::Predictive,
        gravity: 9.81,
        ..CueingParams::default()
    }
}

fn manoeuvre(name: &str) -> Manoeuvre {
    let path = format!(
        "{}/tests/data/vehicle_cues/{name}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    Manoeuvre::from_csv(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The plan just solved, run through the program's block models from the state it was
/// solved for: the largest violation of the linearised stroke and rate constraints, m and
/// m/s (≤ 0 when all hold), and whether it ends at rest.
fn plan_violation(p: &PredictiveCueing, x0: &[f64; NX]) -> (f64, f64, f64) {
    let d = p.derived.as_ref().unwrap();
    let ws = linearised_workspace(
        &d.geometry_for_tests(),
        p.state.params.stroke_margin,
        RATE_SHARE * d.rate_limit,
    );
    let mut x = *x0;
    let (mut stroke, mut rate) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (hold, u) in d.program.holds.iter().zip(&p.state.plan) {
        x = hold.step(&x, u, &[0.0; NW]);
        for leg in 0..3 {
            let j = ws.jacobian[leg];
            let s = j[0] * x[ROLL] + j[1] * x[PITCH] + j[2] * x[HEAVE];
            let v = j[0] * x[ROLL + 1] + j[1] * x[PITCH + 1] + j[2] * x[HEAVE + 1];
            stroke = stroke.max(s - ws.room_up[leg]).max(-s - ws.room_down[leg]);
            rate = rate.max(v.abs() - ws.rate_limit);
        }
    }
    let rest = [x[PITCH + 1], x[ROLL + 1], x[HEAVE + 1]]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    (stroke, rate, rest)
}

/// Every reference of a run inside the workspace with its margins and within the rate limit.
fn assert_inside(p: &PredictiveCueing, last: &Pose) {
    let d = p.derived.as_ref().unwrap();
    let r = p.outputs().reference;
    assert!(d.guard.inside(&r), "{r:?}");
    let (now, before) = (d.guard.strokes(&r), d.guard.strokes(last));
    let step = d.rate_limit * p.state.params.period;
    for leg in 0..3 {
        assert!(
            (now[leg] - before[leg]).abs() <= step * (1.0 + 1e-9),
            "{r:?} from {last:?}"
        );
    }
    assert!([r.roll, r.pitch, r.heave].iter().all(|x| x.is_finite()));
}

/// Random cues (steps up to ±8 m/s², ±60°/s, held 0.05–1 s, and noise): every plan keeps the
/// linearised strokes and rates within their limits (to the solver's tolerance) and ends at
/// rest, and every reference is inside.
#[test]
fn the_plans_respect_the_constraints_on_random_cues() {
    let mut p = PredictiveCueing::new(predictive(), 0.0).unwrap();
    let mut numbers = Numbers(0x005e_ed22);
    let mut cue = VehicleCues::REST;
    let mut hold = 0;
    let mut last = Pose::HOME;
    let (mut checked, mut worst) = (0, (f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0f64));
    for k in 0..20_000u64 {
        if hold == 0 {
            hold = numbers.range(50.0, 1000.0) as u32;
            let rate = 60f64.to_radians();
            cue = VehicleCues {
                specific_force: [
                    numbers.range(-8.0, 8.0),
                    numbers.range(-8.0, 8.0),
                    9.81 + numbers.range(-3.0, 3.0),
                ],
                angular_velocity: [numbers.range(-rate, rate), numbers.range(-rate, rate), 0.0],
            };
        }
        hold -= 1;
        let mut noisy = cue;
        noisy.specific_force[0] += numbers.range(-0.2, 0.2);
        let replans = p.state.until_replan == 0;
        let x0 = p.state.x;
        let solves = p.solves();
        p.do_step(k as f64 * 1e-3, 1e-3, &noisy);
        if replans && p.solves() > solves && p.fallbacks() == 0 {
            let v = plan_violation(&p, &x0);
            worst = (worst.0.max(v.0), worst.1.max(v.1), worst.2.max(v.2));
            checked += 1;
        }
        assert_inside(&p, &last);
        last = p.outputs().reference;
    }
    assert_eq!(p.fallbacks(), 0, "no solve should fail on these cues");
    assert!(checked > 1500, "{checked}");
    assert!(
        worst.0 < 1e-6 && worst.1 < 1e-6 && worst.2 < 1e-6,
        "{worst:?}"
    );
}

/// With a solver whose budget is one iteration, every solve fails: the planner runs the
/// shifted previous plan, then returns home, logging the first failure once and counting
/// every one, its references inside and finite throughout.
#[test]
fn a_forced_solver_failure_falls_back_and_stays_feasible() {
    let drive = manoeuvre("braking");
    let mut p = PredictiveCueing::new(predictive(), 0.0).unwrap();
    let mut cursor = 0;
    let mut last = Pose::HOME;
    let mut messages = 0;
    let mut run =
        |p: &mut PredictiveCueing, from: u64, to: u64, messages: &mut u32, last: &mut Pose| {
            for k in from..to {
                let t = k as f64 * 1e-3;
                let cue = drive.at(t, &mut cursor);
                if p.do_step(t, 1e-3, &cue).first_fallback.is_some() {
                    *messages += 1;
                }
                assert_inside(p, last);
                *last = p.outputs().reference;
            }
        };
    // Into the braking, planning normally: the platform is tilted and moving.
    run(&mut p, 0, 1500, &mut messages, &mut last);
    assert_eq!(p.fallbacks(), 0);
    assert!(
        p.outputs().reference.pitch.abs() > 0.02,
        "{:?}",
        p.outputs()
    );
    let derived = p.derived.as_mut().unwrap();
    derived.solver = QpSolver::new(&derived.program, 1).unwrap();
    run(&mut p, 1500, 1510, &mut messages, &mut last);
    assert_eq!(p.fallbacks(), 1);
    assert_eq!(p.state.mode, Mode::Plan, "the shifted plan runs first");
    // The previous plan (1.09 s) runs out, then the return home (at least 2 s) ends home.
    run(&mut p, 1510, 6000, &mut messages, &mut last);
    assert_eq!(messages, 1, "the first failure is logged once");
    assert_eq!(p.fallbacks(), p.solves() - 150);
    assert_eq!(p.state.mode, Mode::Home);
    assert_eq!(p.outputs().reference, Pose::HOME);
}

/// The planner alone on the four manoeuvres, with and without preview: every reference
/// inside, within the rate limit, no fallback.
#[test]
fn algorithm_2_stays_inside_on_the_four_manoeuvres() {
    for name in ["braking", "lane_change", "step_steer", "bump"] {
        let drive = Arc::new(manoeuvre(name));
        for preview in [false, true] {
            let mut p = PredictiveCueing::new(predictive(), 0.0).unwrap();
            if preview {
                p.set_preview(Some(drive.clone()), 0.0);
            }
            let mut cursor = 0;
            let mut last = Pose::HOME;
            let steps = (drive.duration() / 1e-3) as u64;
            for k in 0..steps {
                let t = k as f64 * 1e-3;
                let cue = drive.at(t, &mut cursor);
                p.do_step(t, 1e-3, &cue);
                assert_inside(&p, &last);
                last = p.outputs().reference;
            }
            assert_eq!(p.fallbacks(), 0, "{name}, preview {preview}");
        }
    }
}

/// The linearisation margin covers the strokes' curvature: every pose the linearised
/// constraints allow (sampled on their boundary, along rays from home) is inside the
/// guard's workspace.
#[test]
fn the_linearised_workspace_is_inside() {
    let params = predictive();
    let geometry = params.geometry.build().unwrap();
    let ws = linearised_workspace(&geometry, params.stroke_margin, 1.0);
    let guard = Guard::new(geometry, params.stroke_margin, 1.0, GUARD_KNEE);
    let mut numbers = Numbers(0x11ea);
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        let direction = [
            numbers.range(-1.0, 1.0),
            numbers.range(-1.0, 1.0),
            numbers.range(-1.0, 1.0),
        ];
        // The largest scale along the ray the linear constraints allow.
        let mut scale = f64::INFINITY;
        for leg in 0..3 {
            let j = ws.jacobian[leg];
            let s = j[0] * direction[0] + j[1] * direction[1] + j[2] * direction[2];
            if s > 0.0 {
                scale = scale.min(ws.room_up[leg] / s);
            } else if s < 0.0 {
                scale = scale.min(ws.room_down[leg] / -s);
            }
        }
        let pose = Pose::new(
            direction[0] * scale,
            direction[1] * scale,
            direction[2] * scale,
        );
        assert!(guard.inside(&pose), "{pose:?}");
        let strokes = guard.strokes(&pose);
        let (low, high) = (
            params.stroke_margin,
            params.geometry.stroke - params.stroke_margin,
        );
        for s in strokes {
            worst = worst.max(LINEARISATION_MARGIN - (s - low).min(high - s));
        }
    }
    // How much of the margin the curvature uses (the doc comment of LINEARISATION_MARGIN).
    eprintln!(
        "the curvature uses {:.2} mm of the linearisation margin",
        1e3 * worst
    );
    assert!(worst < LINEARISATION_MARGIN, "{worst}");
}
