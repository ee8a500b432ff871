//! Tests of the predictive planner: its plans keep the constraints, its fallback engages and
//! stays feasible, its references stay inside on the manoeuvres.

use super::*;
use crate::cueing::params::Algorithm;
use crate::test_numbers::Numbers;

/// A cue of the random drives these tests hold for a while: specific forces up to ±8 m/s²
/// (vertical 9.81 ± `heave`), roll and pitch rates up to ±60°/s.
fn random_cue(numbers: &mut Numbers, heave: f64) -> VehicleCues {
    let rate = 60f64.to_radians();
    VehicleCues {
        specific_force: [
            numbers.range(-8.0, 8.0),
            numbers.range(-8.0, 8.0),
            9.81 + numbers.range(-heave, heave),
        ],
        angular_velocity: [numbers.range(-rate, rate), numbers.range(-rate, rate), 0.0],
    }
}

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
/// solved for (with the guard's followers then): the largest violation of the linearised
/// stroke (the workspace's and the followers' room) and rate constraints, m and m/s (≤ 0
/// when all hold), and whether it ends at rest.
fn plan_violation(p: &PredictiveCueing, x0: &[f64; NX], followers: &[f64; 3]) -> (f64, f64, f64) {
    let d = p.derived.as_ref().unwrap();
    let period = p.state.params.period;
    let ws = linearised_workspace(
        &d.geometry_for_tests(),
        d.guard.margin(),
        RATE_SHARE * d.guard.rate(period),
    );
    let bound = d.guard.follower_bound(followers, period);
    let mut x = *x0;
    let mut t = 0.0;
    let (mut stroke, mut rate) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for ((hold, u), length) in d
        .program
        .holds
        .iter()
        .zip(&p.state.plan)
        .zip(&d.program.lengths)
    {
        x = hold.step(&x, u, &[0.0; NW]);
        t += length;
        for leg in 0..3 {
            let j = ws.jacobian[leg];
            let s = j[0] * x[ROLL] + j[1] * x[PITCH] + j[2] * x[HEAVE];
            let v = j[0] * x[ROLL + 1] + j[1] * x[PITCH + 1] + j[2] * x[HEAVE + 1];
            let room = bound.budget + bound.rate * t;
            let follower = bound.followers[leg] - d.home_strokes[leg];
            stroke = stroke
                .max(s - ws.room_up[leg])
                .max(-s - ws.room_down[leg])
                .max(s - (follower + room))
                .max((follower - room) - s);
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
    let step = d.guard.rate(p.state.params.period) * p.state.params.period;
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
    // Plans that used the slack: the state the guard left them (braking at its acceleration
    // limit where a plan would stop harder) had no plan within the hard rows.
    let mut softened = 0;
    for k in 0..20_000u64 {
        if hold == 0 {
            hold = numbers.range(50.0, 1000.0) as u32;
            cue = random_cue(&mut numbers, 3.0);
        }
        hold -= 1;
        let mut noisy = cue;
        noisy.specific_force[0] += numbers.range(-0.2, 0.2);
        let replans = p.state.until_replan == 0;
        let (x0, followers) = (p.state.x, p.state.followers);
        let solves = p.solves();
        p.do_step(k as f64 * 1e-3, 1e-3, &noisy);
        let slack = p.derived.as_ref().unwrap().last_slack;
        if replans && p.solves() > solves && p.fallbacks() == 0 && slack > 1e-7 {
            softened += 1;
        } else if replans && p.solves() > solves && p.fallbacks() == 0 {
            let v = plan_violation(&p, &x0, &followers);
            worst = (worst.0.max(v.0), worst.1.max(v.1), worst.2.max(v.2));
            checked += 1;
        }
        assert_inside(&p, &last);
        last = p.outputs().reference;
    }
    assert_eq!(p.fallbacks(), 0, "no solve should fail on these cues");
    eprintln!("{checked} plans within the hard rows, {softened} used the slack");
    assert!(checked > 1500, "{checked}");
    assert!(softened * 10 < checked, "{softened} of {checked}");
    // The solver's feasibility tolerance (1e-6) is relative to the program's norms: since
    // the otoliths' terminal weight (qp::terminal_weight) the plans exceed their rows by up
    // to 4.5 µm and 2.5 µm/s here (below 1e-6 before), and since the guard's followers bound
    // the stroke rows too (binding far more often) by up to 14 µm and 6.8 µm/s: a
    // thousandth of the 5 mm LINEARISATION_MARGIN that covers the solver's tolerance, and
    // the guard holds the references to its limits whatever is planned.
    assert!(
        worst.0 < 2e-5 && worst.1 < 1e-5 && worst.2 < 1e-6,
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
    derived.solver = solver_of(&derived.program, 1).unwrap();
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
    let guard = Guard::new(
        geometry,
        params.stroke_margin,
        1.0,
        STROKE_ACCELERATION,
        1e-3,
        GUARD_KNEE,
    );
    let ws = linearised_workspace(&guard.geometry, guard.margin(), 1.0);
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
        let (low, high) = (guard.margin(), params.geometry.stroke - guard.margin());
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

/// `½ zᵀ P z` for `P` given by its upper triangle.
fn half_quadratic(p: &clarabel::algebra::CscMatrix<f64>, z: &[f64]) -> f64 {
    let mut sum = 0.0;
    for j in 0..p.n {
        for at in p.colptr[j]..p.colptr[j + 1] {
            let (i, v) = (p.rowval[at], p.nzval[at]);
            sum += if i == j {
                0.5 * v * z[i] * z[i]
            } else {
                v * z[i] * z[j]
            };
        }
    }
    sum
}

/// The condensed program the planner solves has the optimum of the sparse program as it is
/// written down (qp::Program), on the states and forecasts of a run on random cues (steps up
/// to ±8 m/s², ±60°/s, and noise):
/// - both solved by Clarabel at its default tolerances (1e-8): the same cost, and the same
///   accelerations as far as the cost determines them;
/// - the planner's own plan (condensed, at its tolerances) as close to that optimum as the
///   sparse program at the same tolerances (the planner before condensing) comes, and the
///   same cost.
#[test]
fn the_condensed_program_has_the_sparse_optimum() {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    };
    let tight = |p: &CscMatrix<f64>,
                 q: &[f64],
                 a: &CscMatrix<f64>,
                 b: &[f64],
                 cones: &[SupportedConeT<f64>]| {
        let mut solver = DefaultSolver::new(
            p,
            q,
            a,
            b,
            cones,
            DefaultSettings {
                verbose: false,
                ..DefaultSettings::default()
            },
        )
        .unwrap();
        solver.solve();
        (solver.solution.status == SolverStatus::Solved).then(|| solver.solution.x.clone())
    };
    let params = predictive();
    let mut p = PredictiveCueing::new(params, 0.0).unwrap();
    let model = Continuous::new(params.gravity, params.head_height);
    let geometry = params.geometry.build().unwrap();
    // The planner's workspace: the guard's limits (with the closed loop's room).
    let (margin, rate) = {
        let d = p.derived.as_ref().unwrap();
        (d.guard.margin(), d.guard.rate(params.period))
    };
    let workspace = linearised_workspace(&geometry, margin, RATE_SHARE * rate);
    let (_, lengths) = blocks_of(params.period);
    let sparse = qp::Program::new(&model, &weights(&params), &workspace, lengths);
    let mut sparse_solver = QpSolver::new(
        &sparse.p,
        &sparse.q,
        &sparse.a,
        &sparse.b,
        &sparse.cones,
        ITERATION_BUDGET,
    )
    .unwrap();
    let blocks = sparse.blocks();
    let u0 = qp::u_index(blocks, 0);
    let mut numbers = Numbers(0x00c0_de22);
    let mut cue = VehicleCues::REST;
    let mut hold = 0;
    let mut compared = 0;
    let mut infeasible = 0;
    // The largest differences: tight against tight, the planner's plan and the sparse
    // program's at the planner's tolerances against the tight optimum (accelerations as a
    // fraction of the largest), and the planner's cost against the optimum's.
    let (mut tight_u, mut planner_u, mut sparse_u) = (0.0f64, 0.0f64, 0.0f64);
    let (mut tight_cost, mut planner_cost) = (0.0f64, 0.0f64);
    for k in 0..12_000u64 {
        if hold == 0 {
            hold = numbers.range(50.0, 1500.0) as u32;
            cue = random_cue(&mut numbers, 4.0);
        }
        hold -= 1;
        let mut noisy = cue;
        noisy.specific_force[1] += numbers.range(-0.3, 0.3);
        let replans = p.state.until_replan == 0;
        let (x0, followers) = (p.state.x, p.state.followers);
        p.do_step(k as f64 * 1e-3, 1e-3, &noisy);
        // Every seventh re-plan (the tight solves are the slow ones).
        if !replans || k % 70 != 0 {
            continue;
        }
        let d = p.derived.as_mut().unwrap();
        let forecast = d.forecast.clone();
        // Both with the followers' room the planner had.
        let room = d.follower_room(&followers, params.period);
        let mut b = sparse.b.clone();
        sparse.write_dynamics(&mut b, &x0, &forecast);
        sparse.write_followers(&mut b, &workspace, &room);
        let (mut qc, mut bc) = (d.q.clone(), d.b.clone());
        d.program.write(&mut qc, &mut bc, &x0, &forecast, &room);
        let condensed = tight(&d.program.p, &qc, &d.program.a, &bc, &d.program.cones)
            .expect("the condensed program, its rows soft, is always feasible");
        // A state the guard left with no plan within the hard rows: the sparse program (hard
        // rows) is infeasible, the condensed one uses its slack; nothing to compare.
        let z = match tight(&sparse.p, &sparse.q, &sparse.a, &b, &sparse.cones) {
            Some(z) => z,
            None => {
                assert!(
                    condensed[d.program.variables() - 1] > 1e-9,
                    "feasible, yet no sparse optimum"
                );
                infeasible += 1;
                continue;
            }
        };
        let production = sparse_solver.solve(&sparse.q, &b).unwrap().to_vec();
        // A plan in the sparse variables (its states run through the blocks).
        let expand = |plan: &[[f64; NU]]| {
            let mut z = vec![0.0; sparse.p.n];
            let mut x = x0;
            for (k, (hold, u)) in sparse.holds.iter().zip(plan).enumerate() {
                x = hold.step(&x, u, &forecast[k]);
                z[qp::x_index(k)..qp::x_index(k) + NX].copy_from_slice(&x);
                let at = qp::u_index(blocks, k);
                z[at..at + NU].copy_from_slice(u);
            }
            z
        };
        let planned = expand(&p.state.plan);
        let condensed_plan: Vec<[f64; NU]> = (0..blocks)
            .map(|k| d.program.accelerations(&condensed, k))
            .collect();
        let relative = |z: &[f64], optimum: f64| {
            (half_quadratic(&sparse.p, z) - optimum).abs() / optimum.abs().max(1e-9)
        };
        let scale = z[u0..].iter().fold(1.0f64, |m, u| m.max(u.abs()));
        let apart = |u: &[f64]| {
            u.iter()
                .zip(&z[u0..])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / scale))
        };
        tight_u = tight_u.max(apart(condensed_plan.as_flattened()));
        planner_u = planner_u.max(apart(&planned[u0..]));
        sparse_u = sparse_u.max(apart(&production[u0..]));
        let optimum = half_quadratic(&sparse.p, &z);
        tight_cost = tight_cost.max(relative(&expand(&condensed_plan), optimum));
        planner_cost = planner_cost.max(relative(&planned, optimum));
        compared += 1;
    }
    eprintln!(
        "{compared} plans against the sparse optimum: condensed at 1e-8 within {tight_u:.2e} \
         of the largest acceleration, its cost within {tight_cost:.2e}; the planner's plan within {planner_u:.2e} (the sparse \
         program at the planner's tolerances: {sparse_u:.2e}), its cost within {planner_cost:.2e}"
    );
    eprintln!("{infeasible} states with no plan within the hard rows (not compared)");
    assert_eq!(p.fallbacks(), 0);
    assert!(compared >= 150, "{compared}");
    assert!(infeasible * 10 < compared, "{infeasible} of {compared}");
    // The cost is flat along some plans (the accelerations' weights are small): the optimum's
    // cost is determined far more sharply than its accelerations (to about 1e-3 of them).
    assert!(
        tight_cost < 1e-7 && tight_u < 1e-2,
        "{tight_cost} {tight_u}"
    );
    // At the planner's tolerances (a duality gap of 1e-4, solver.rs) both forms stop where
    // the cost is within about 1e-4 of the optimum (measured 1.11e-4 with the accelerations
    // as the condensed form's variables, 3.4e-5 with the block-end rates: the gap is judged
    // on the scaled program); along the flat directions (the tuned acceleration weights,
    // `smoothing_tilt` 5e-4) that leaves the accelerations some per cent of the largest
    // apart: measured 2.1e-1 for the condensed form (in rates; 2.5e-1 in accelerations)
    // against 2.0e-1 for the sparse one, with the tuned defaults (3.5e-2 and 1.1e-2 at a gap
    // of 1e-6, in accelerations); since the guard's followers bound the stroke rows (other
    // states, the plan at the full rate limit) 3.3e-1 against 7.1e-2, with the cost within
    // 3.2e-5: the spread is along the flat directions, the cost is what binds.
    assert!(planner_u <= 6.0 * sparse_u + 1e-4, "{planner_u} {sparse_u}");
    assert!(planner_cost < 2e-4, "{planner_cost}");
}

/// Safe when the solver fails mid-drive: on the random drive, a solver whose budget is one
/// iteration for 5 s (every solve fails: the shifted plan, then the return home), then the
/// normal solver again. Every failed solve is counted, the first logged once; every
/// reference is inside and within the rate limit throughout; the planner plans again
/// afterwards. (Through the platform see tests/cueing_random_drive.rs.)
#[test]
fn a_forced_failure_mid_random_drive_falls_back_inside() {
    use crate::cueing::random_drive::RandomDrive;
    let params = predictive();
    let period = params.period;
    let mut p = PredictiveCueing::new(params, 0.0).unwrap();
    let mut drive = RandomDrive::new(3, params.gravity);
    let (fail_from, fail_to, end) = (20_000u64, 25_000u64, 35_000u64);
    let (mut last, mut messages) = (Pose::HOME, 0);
    let mut modes = Vec::new();
    let swap = |p: &mut PredictiveCueing, budget: u32| {
        let derived = p.derived.as_mut().unwrap();
        derived.solver = solver_of(&derived.program, budget).unwrap();
    };
    for k in 0..end {
        if k == fail_from {
            assert_eq!(p.fallbacks(), 0);
            swap(&mut p, 1);
        }
        if k == fail_to {
            assert_eq!(
                p.fallbacks(),
                (fail_to - fail_from) / 10,
                "every solve failed, counted"
            );
            swap(&mut p, ITERATION_BUDGET);
        }
        let t = k as f64 * period;
        if p.do_step(t, period, &drive.next_cues(period))
            .first_fallback
            .is_some()
        {
            messages += 1;
        }
        assert_inside(&p, &last);
        last = p.outputs().reference;
        modes.push(p.state.mode);
    }
    assert_eq!(messages, 1, "the first failure is logged once");
    assert_eq!(p.fallbacks(), (fail_to - fail_from) / 10);
    // The shifted plan ran out and the return home took over within the failure.
    assert!(modes[(fail_from + 1500) as usize..fail_to as usize]
        .iter()
        .any(|m| matches!(m, Mode::Returning(_) | Mode::Home)));
    assert_eq!(modes[end as usize - 1], Mode::Plan, "it plans again");
}

/// The terminal weight is the cost of the otoliths' free decay: for otolith states drawn at
/// random (the platform at rest, no cue difference), `xᵀ P x` against the perceived errors'
/// weighted squares summed along the exact discrete decay (trapezoids of 2 ms over 600 s,
/// over 100 times the otoliths' slow 5.33 s); and the other states carry none of it.
#[test]
fn the_terminal_weight_is_the_otoliths_cost_to_go() {
    let params = predictive();
    let model = Continuous::new(params.gravity, params.head_height);
    let w = Weights {
        terminal: 1.0,
        terminal_heave: 1.0,
        ..weights(&params)
    };
    let p = qp::terminal_weight(&model, &w).unwrap();
    let h = 2e-3;
    let step = model.hold(h);
    let mut numbers = Numbers(0x7e57);
    let cost_of = |x: &[f64; NX]| -> f64 {
        let y = model.outputs(x);
        y.iter()
            .zip(&w.error)
            .map(|(e, weight)| weight * e * e)
            .sum()
    };
    for _ in 0..5 {
        let mut x = [0.0; NX];
        for i in qp::OTOLITHS {
            x[i] = numbers.range(-0.1, 0.1);
        }
        let predicted: f64 = (0..NX)
            .map(|i| (0..NX).map(|j| x[i] * p[i][j] * x[j]).sum::<f64>())
            .sum();
        let mut summed = 0.5 * h * cost_of(&x);
        let mut state = x;
        for _ in 0..(600.0 / h) as usize {
            state = step.step(&state, &[0.0; NU], &[0.0; NW]);
            summed += h * cost_of(&state);
        }
        assert!(
            (predicted - summed).abs() <= 1e-4 * summed,
            "x'Px {predicted} against the decay's {summed}"
        );
    }
    for i in (0..NX).filter(|i| !qp::OTOLITHS.contains(i)) {
        assert!((0..NX).all(|j| p[i][j] == 0.0 && p[j][i] == 0.0), "{i}");
    }
    // Something to measure: the errors are far from zero.
    assert!(p[PITCH + 2][PITCH + 2] > 0.0 && p[HEAVE + 3][HEAVE + 3] > 0.0);
}

/// A decoded planner whose guard's followers are not strokes (not finite, or outside the
/// stroke) is refused; one with followers anywhere within the stroke runs.
#[test]
fn decoded_followers_that_are_not_strokes_are_refused() {
    let mut p = PredictiveCueing::new(predictive(), 0.0).unwrap();
    assert_eq!(p.check_consistent(), Ok(()));
    let stroke = p.derived.as_ref().unwrap().guard.geometry.stroke;
    let home = p.state.followers;
    for bad in [f64::NAN, f64::INFINITY, -1e-3, stroke + 1e-3] {
        p.state.followers = [home[0], bad, home[2]];
        assert!(p.check_consistent().is_err(), "{bad}");
    }
    p.state.followers = [0.0, stroke, home[2]];
    assert_eq!(p.check_consistent(), Ok(()));
    // And it runs from there, inside.
    let last = p.outputs().reference;
    p.do_step(0.0, 1e-3, &VehicleCues::REST);
    assert_inside(&p, &last);
}
