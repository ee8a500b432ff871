//! Behaviour of one actuator against independent computations: the transfer function, the
//! matrix exponential, Runge-Kutta integration, and the limits' own definitions.

use super::*;
use crate::test_numbers::Numbers;
use nalgebra::{Complex, Matrix3, Matrix4, Vector3, Vector4};

fn actuator(params: ActuatorParams) -> Actuator {
    Actuator::new(params, 0).expect("valid test parameters")
}

/// The same dynamics with limits so far away that nothing is ever hit.
fn unlimited(params: ActuatorParams) -> ActuatorParams {
    ActuatorParams {
        u_max: 1e3,
        v_max: 1e3,
        stroke: 1e3,
        ..params
    }
}

fn state(position: f64, velocity: f64, acceleration: f64) -> ActuatorState {
    ActuatorState {
        position,
        velocity,
        acceleration,
        mode: ActuatorMode::Linear,
    }
}

/// `n` steps of `h` with `u` held.
fn run(a: &mut Actuator, start: ActuatorState, u: f64, h: f64, n: usize) -> ActuatorState {
    (0..n).fold(start, |s, _| a.advance(&s, u, h).expect("valid step"))
}

fn max_abs_difference(a: &ActuatorState, b: &ActuatorState) -> f64 {
    (a.position - b.position)
        .abs()
        .max((a.velocity - b.velocity).abs())
        .max((a.acceleration - b.acceleration).abs())
}

/// The transfer function `b0 / (s (s² + c1 s + c0))` at `s = jω`.
fn transfer_function(p: &ActuatorParams, omega: f64) -> Complex<f64> {
    let s = Complex::new(0.0, omega);
    Complex::new(p.b0, 0.0) / (s * (s * s + s * p.c1 + p.c0))
}

/// Least-squares fit of `x_k ≈ A sin ωt + B cos ωt + C + D (t − t_mid)`; returns `A + jB`.
fn fit_sinusoid(samples: &[(f64, f64)], omega: f64) -> Complex<f64> {
    let t_mid = 0.5 * (samples[0].0 + samples[samples.len() - 1].0);
    let mut normal = Matrix4::zeros();
    let mut rhs = Vector4::zeros();
    for &(t, x) in samples {
        let phi = Vector4::new((omega * t).sin(), (omega * t).cos(), 1.0, t - t_mid);
        normal += phi * phi.transpose();
        rhs += phi * x;
    }
    let c = normal.lu().solve(&rhs).expect("well-posed fit");
    Complex::new(c[0], c[1])
}

/// Drives an unlimited actuator from rest with `amplitude · sin ωt` and fits the steady
/// state of position and velocity; returns both responses divided by the input amplitude.
///
/// The command is sampled at each step's midpoint, so the held (zero-order-hold) staircase's
/// fundamental is exactly `sinc(ωh/2) · amplitude · sin ωt` with no half-step delay; the
/// staircase's other harmonics sit near `2π/h` and are filtered by the plant (`~1/ω³`).
fn measured_response(params: ActuatorParams, omega: f64, h: f64) -> (Complex<f64>, Complex<f64>) {
    let mut a = actuator(params);
    let amplitude = 1.0;
    let settle_steps = (15.0 / h).round() as usize; // e^{-σ·15} < 1e-23
    let fit_steps = (4.0 * std::f64::consts::TAU / omega / h).round() as usize;
    let mut s = ActuatorState::at_rest(0.5 * params.stroke);
    let (mut positions, mut velocities) = (Vec::new(), Vec::new());
    for k in 0..settle_steps + fit_steps {
        let t = k as f64 * h;
        let u = amplitude * (omega * (t + 0.5 * h)).sin();
        s = a.advance(&s, u, h).expect("valid step");
        assert_eq!(s.mode, ActuatorMode::Linear, "the test must stay linear");
        if k + 1 > settle_steps {
            positions.push((t + h, s.position));
            velocities.push((t + h, s.velocity));
        }
    }
    let hold = (0.5 * omega * h).sin() / (0.5 * omega * h);
    let scale = amplitude * hold;
    (
        fit_sinusoid(&positions, omega) / scale,
        fit_sinusoid(&velocities, omega) / scale,
    )
}

/// The SPEC asks for 0.1 % and 0.1°; the exact discretisation gives about 1e-9 of either,
/// so the test holds it to 1e-7 and 1e-6° to catch any real modelling error.
fn assert_response_matches(measured: Complex<f64>, expected: Complex<f64>, what: &str) {
    let ratio = measured / expected;
    let gain_error = ratio.norm() - 1.0;
    let phase_error_deg = ratio.arg().to_degrees();
    assert!(
        gain_error.abs() < 1e-7 && phase_error_deg.abs() < 1e-6,
        "{what}: measured {measured} vs transfer function {expected}: \
         gain error {gain_error:e}, phase error {phase_error_deg:e}°"
    );
}

#[test]
fn frequency_response_matches_the_transfer_function() {
    for params in [
        ActuatorParams::actuator_1(),
        ActuatorParams::actuators_2_3(),
    ] {
        // Wide stroke and speed limit; u stays at 1 V, inside u_max.
        let params = ActuatorParams {
            v_max: 10.0,
            stroke: 10.0,
            ..params
        };
        for omega in [1.0, 10.0] {
            let (position, velocity) = measured_response(params, omega, 1e-3);
            let g = transfer_function(&params, omega);
            let what = format!("b0 {} at {omega} rad/s", params.b0);
            assert_response_matches(position, g, &format!("{what}, position"));
            let sg = g * Complex::new(0.0, omega);
            assert_response_matches(velocity, sg, &format!("{what}, velocity"));
        }
    }
}

/// `x(h)` from `nalgebra`'s exponential of the augmented system `[[A, B], [0, 0]]·h`.
fn exponential_step(p: &ActuatorParams, x: &ActuatorState, u: f64, h: f64) -> Vector3<f64> {
    #[rustfmt::skip]
    let m = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, -p.c0, -p.c1, p.b0,
        0.0, 0.0, 0.0, 0.0,
    ) * h;
    let e = m.exp();
    let z = e * Vector4::new(x.position, x.velocity, x.acceleration, u);
    Vector3::new(z[0], z[1], z[2])
}

/// Classical Runge-Kutta on `ẋ = A x + B u` with `n` steps over `h`.
fn rk4_step(p: &ActuatorParams, x: &ActuatorState, u: f64, h: f64, n: usize) -> Vector3<f64> {
    #[rustfmt::skip]
    let a = Matrix3::new(
        0.0, 1.0, 0.0,
        0.0, 0.0, 1.0,
        0.0, -p.c0, -p.c1,
    );
    let b = Vector3::new(0.0, 0.0, p.b0 * u);
    let f = |x: &Vector3<f64>| a * x + b;
    let dt = h / n as f64;
    let mut x = Vector3::new(x.position, x.velocity, x.acceleration);
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (0.5 * dt)));
        let k3 = f(&(x + k2 * (0.5 * dt)));
        let k4 = f(&(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    x
}

/// Component-wise relative agreement, each relative to that component's size at the start
/// or the end (whichever is larger), so a component passing near zero is not over-judged.
fn assert_relative(got: &ActuatorState, want: &Vector3<f64>, start: &ActuatorState, tol: f64) {
    let pairs = [
        (got.position, want[0], start.position),
        (got.velocity, want[1], start.velocity),
        (got.acceleration, want[2], start.acceleration),
    ];
    for (i, (g, w, s)) in pairs.into_iter().enumerate() {
        let scale = w.abs().max(s.abs());
        assert!(
            (g - w).abs() <= tol * scale,
            "component {i}: {g} vs {w} (relative error {:e})",
            (g - w).abs() / scale
        );
    }
}

#[test]
fn linear_step_matches_the_matrix_exponential() {
    for base in [
        ActuatorParams::actuator_1(),
        ActuatorParams::actuators_2_3(),
    ] {
        let p = unlimited(base);
        let mut a = actuator(p);
        let start = state(500.0, 0.3, -4.0);
        for &(u, h) in &[(2.0, 1e-3), (-1.5, 1e-2), (0.7, 0.3), (3.0, 2.0)] {
            let got = a.advance(&start, u, h).unwrap();
            assert_eq!(got.mode, ActuatorMode::Linear);
            assert_relative(&got, &exponential_step(&p, &start, u, h), &start, 1e-9);
        }
    }
}

#[test]
fn linear_step_matches_runge_kutta() {
    for base in [
        ActuatorParams::actuator_1(),
        ActuatorParams::actuators_2_3(),
    ] {
        let p = unlimited(base);
        let mut a = actuator(p);
        let start = state(500.0, -0.2, 6.0);
        let (u, h) = (2.5, 0.05);
        let reference = rk4_step(&p, &start, u, h, 20_000);
        assert_relative(&a.advance(&start, u, h).unwrap(), &reference, &start, 1e-9);
        assert_relative(&run(&mut a, start, u, 1e-3, 50), &reference, &start, 1e-9);
    }
}

/// The three slicings of SPEC §4: 1 × 10 ms, 10 × 1 ms, 4 × 2.5 ms.
fn sliced(params: ActuatorParams, start: ActuatorState, u: f64) -> [ActuatorState; 3] {
    let mut a = actuator(params);
    [
        run(&mut a, start, u, 10e-3, 1),
        run(&mut a, start, u, 1e-3, 10),
        run(&mut a, start, u, 2.5e-3, 4),
    ]
}

fn assert_slicing_invariant(name: &str, results: &[ActuatorState; 3]) {
    for r in &results[1..] {
        assert_eq!(r.mode, results[0].mode, "{name}: modes differ: {results:?}");
        let d = max_abs_difference(r, &results[0]);
        assert!(d <= 1e-12, "{name}: slicings differ by {d:e}: {results:?}");
    }
}

/// The unlimited model's extreme |v| and y over the 10 ms window, sampled every 10 µs: the
/// evidence that a scenario really runs into a limit.
fn unlimited_extremes(params: ActuatorParams, start: ActuatorState, u: f64) -> (f64, f64, f64) {
    let mut a = actuator(unlimited(params));
    let mut s = ActuatorState {
        mode: ActuatorMode::Linear,
        ..start
    };
    let (mut v_max, mut y_min, mut y_max) = (s.velocity.abs(), s.position, s.position);
    for _ in 0..1000 {
        s = a.advance(&s, u, 1e-5).unwrap();
        v_max = v_max.max(s.velocity.abs());
        y_min = y_min.min(s.position);
        y_max = y_max.max(s.position);
    }
    (v_max, y_min, y_max)
}

#[test]
fn slicing_invariance_in_the_linear_regime() {
    for p in [
        ActuatorParams::actuator_1(),
        ActuatorParams::actuators_2_3(),
    ] {
        let start = state(0.25, 0.1, 1.0);
        let (v, y_min, y_max) = unlimited_extremes(p, start, 0.5);
        assert!(v < p.v_max && y_min > 0.0 && y_max < p.stroke);
        let results = sliced(p, start, 0.5);
        assert_eq!(results[0].mode, ActuatorMode::Linear);
        assert_slicing_invariant("linear", &results);
    }
}

/// Scenarios whose unlimited trajectory crosses a limit inside the 10 ms window, with the
/// mode the limited one must end in.
#[test]
fn slicing_invariance_when_limits_are_hit_and_left_inside_the_step() {
    use ActuatorMode::*;
    use Direction::*;
    use EndStop::*;
    let p1 = ActuatorParams::actuator_1();
    let p2 = ActuatorParams::actuators_2_3();
    let speed_limited = |d: Direction, y: f64| ActuatorState {
        position: y,
        velocity: d.sign() * 0.6,
        acceleration: 0.0,
        mode: SpeedLimited(d),
    };
    #[rustfmt::skip]
    let cases: Vec<(&str, ActuatorParams, ActuatorState, f64, ActuatorMode)> = vec![
        ("speed limit reached and held", p1, state(0.25, 0.55, 2.0), 5.0, SpeedLimited(Extending)),
        ("speed limit touched and left", p1, state(0.25, 0.55, 10.0), 0.5, Linear),
        ("speed limit reached, retracting", p2, state(0.25, -0.5, -30.0), -5.0, SpeedLimited(Retracting)),
        ("end stop reached and held", p1, state(0.497, 0.5, 0.0), 2.0, AtEndStop(Upper)),
        ("end stop reached and left", p1, state(0.499, 0.5, 0.0), -5.0, Linear),
        ("speed limit, then end stop", p1, state(0.495, 0.55, 2.0), 5.0, AtEndStop(Upper)),
        ("speed limit to the lower stop", p1, speed_limited(Retracting, 0.003), -5.0, AtEndStop(Lower)),
        ("speed limit left by the drive", p1, speed_limited(Extending, 0.25), -5.0, Linear),
        ("end stop left by the drive", p2, ActuatorState { mode: AtEndStop(Lower), ..state(0.0, 0.0, 0.0) }, 5.0, Linear),
    ];
    for (name, p, start, u, final_mode) in cases {
        let (v, y_min, y_max) = unlimited_extremes(p, start, u);
        let starts_limited = start.mode != Linear;
        let crosses = v > p.v_max || y_min < 0.0 || y_max > p.stroke;
        assert!(starts_limited || crosses, "{name}: scenario hits no limit");
        let results = sliced(p, start, u);
        assert_eq!(results[0].mode, final_mode, "{name}: {results:?}");
        assert_slicing_invariant(name, &results);
    }
}

#[test]
fn slicing_invariance_over_a_long_window_with_many_events() {
    // From rest, full drive out for 1 s (speed limit, then the upper stop), then full drive
    // back for 1 s (leaves the stop, speed limit, lower stop), in three slicings.
    let p = ActuatorParams::actuators_2_3();
    let mut a = actuator(p);
    let trip = |a: &mut Actuator, h: f64| {
        let n = (1.0 / h).round() as usize;
        let out = run(a, ActuatorState::at_rest(0.25), 5.0, h, n);
        let back = run(a, out, -5.0, h, n);
        (out, back)
    };
    let reference = trip(&mut a, 1.0);
    assert_eq!(reference.0.mode, ActuatorMode::AtEndStop(EndStop::Upper));
    assert_eq!(reference.1.mode, ActuatorMode::AtEndStop(EndStop::Lower));
    for h in [1e-3, 2.5e-3, 0.1] {
        let sliced = trip(&mut a, h);
        assert_eq!(sliced, reference, "h = {h}");
    }
}

#[test]
fn limit_events_happen_where_the_exact_solution_crosses_the_limit() {
    // Independent location: bisection on the matrix-exponential solution.
    let p = ActuatorParams::actuator_1();
    let crossing_time = |start: &ActuatorState, u: f64, crossed: &dyn Fn(&Vector3<f64>) -> bool| {
        let (mut lo, mut hi) = (0.0, 10e-3);
        assert!(crossed(&exponential_step(&p, start, u, hi)));
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if crossed(&exponential_step(&p, start, u, mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    };
    let mut a = actuator(p);

    let to_stop = state(0.497, 0.5, 0.0);
    let t = crossing_time(&to_stop, 2.0, &|x| x[0] > p.stroke);
    let before = a.advance(&to_stop, 2.0, t - 1e-9).unwrap();
    let after = a.advance(&to_stop, 2.0, t + 1e-9).unwrap();
    assert_eq!(before.mode, ActuatorMode::Linear);
    assert!(before.position < p.stroke);
    assert_eq!(after.mode, ActuatorMode::AtEndStop(EndStop::Upper));

    let to_speed = state(0.25, 0.55, 2.0);
    let t = crossing_time(&to_speed, 5.0, &|x| x[1] > p.v_max);
    let before = a.advance(&to_speed, 5.0, t - 1e-9).unwrap();
    let after = a.advance(&to_speed, 5.0, t + 1e-6).unwrap();
    assert_eq!(before.mode, ActuatorMode::Linear);
    assert!(before.velocity < p.v_max);
    assert_eq!(after.mode, ActuatorMode::SpeedLimited(Direction::Extending));
    let y_at_crossing = exponential_step(&p, &to_speed, 5.0, t)[0];
    let expected = y_at_crossing + p.v_max * 1e-6;
    assert!(
        (after.position - expected).abs() < 1e-13,
        "{after:?} vs {expected}"
    );
}

#[test]
fn end_stop_holds_the_piston_and_releases_it_when_the_drive_reverses() {
    for (stop, u) in [(EndStop::Upper, 1.0), (EndStop::Lower, -1.0)] {
        let p = ActuatorParams::actuators_2_3();
        let bound = if stop == EndStop::Upper {
            p.stroke
        } else {
            0.0
        };
        let mut a = actuator(p);
        let mut s = ActuatorState::at_rest(0.25);
        let mut reached = false;
        for _ in 0..10_000 {
            s = a.advance(&s, u, 1e-3).unwrap();
            reached |= s.mode == ActuatorMode::AtEndStop(stop);
            if reached {
                assert_eq!((s.position, s.velocity, s.acceleration), (bound, 0.0, 0.0));
                assert_eq!(s.mode, ActuatorMode::AtEndStop(stop));
            }
        }
        assert!(reached, "{stop:?} never reached");
        let long = a.advance(&s, u, 100.0).unwrap();
        assert_eq!(long, s);

        // A gentle reverse drive (below the speed limit's steady state) so it stays linear.
        let released = run(&mut a, s, -0.2 * u, 1e-3, 50);
        assert_eq!(released.mode, ActuatorMode::Linear);
        assert!((released.position - bound).abs() > 1e-4, "{released:?}");
        assert!(
            released.velocity * u < 0.0,
            "moves away from the stop: {released:?}"
        );
    }
}

#[test]
fn the_speed_limit_is_never_exceeded_and_is_reached() {
    for p in [
        ActuatorParams::actuator_1(),
        ActuatorParams::actuators_2_3(),
    ] {
        for h in [1e-3, 7.3e-3, 0.1] {
            let mut a = actuator(p);
            let mut s = ActuatorState::at_rest(0.25);
            let mut fastest = 0.0f64;
            let mut t = 0.0;
            while t < 6.0 {
                // Full drive, reversing every 0.3 s: repeatedly hits the speed limit.
                let u = if ((t / 0.3) as usize).is_multiple_of(2) {
                    5.0
                } else {
                    -5.0
                };
                s = a.advance(&s, u, h).unwrap();
                t += h;
                assert!(s.velocity.abs() <= p.v_max, "h {h}: {s:?}");
                assert!((0.0..=p.stroke).contains(&s.position), "h {h}: {s:?}");
                fastest = fastest.max(s.velocity.abs());
            }
            assert_eq!(fastest, p.v_max, "h {h}: the limit is reached exactly");
        }
    }
}

#[test]
fn at_the_speed_limit_the_stroke_moves_at_v_max() {
    let p = ActuatorParams::actuator_1();
    let mut a = actuator(p);
    let start = ActuatorState {
        position: 0.1,
        velocity: p.v_max,
        acceleration: 0.0,
        mode: ActuatorMode::SpeedLimited(Direction::Extending),
    };
    let s = run(&mut a, start, 5.0, 1e-3, 100);
    assert_eq!(s.mode, start.mode);
    assert!((s.position - (0.1 + p.v_max * 0.1)).abs() < 1e-14, "{s:?}");
}

#[test]
fn commands_beyond_u_max_act_as_u_max() {
    let p = ActuatorParams::actuator_1();
    for sign in [1.0, -1.0] {
        let mut a = actuator(p);
        let mut at_limit = ActuatorState::at_rest(0.25);
        let mut beyond = at_limit;
        for _ in 0..500 {
            at_limit = a.advance(&at_limit, sign * p.u_max, 1e-3).unwrap();
            beyond = a.advance(&beyond, sign * 100.0, 1e-3).unwrap();
            assert_eq!(at_limit, beyond);
        }
        let below = run(
            &mut a,
            ActuatorState::at_rest(0.25),
            sign * 0.5 * p.u_max,
            1e-3,
            50,
        );
        let full = run(
            &mut a,
            ActuatorState::at_rest(0.25),
            sign * p.u_max,
            1e-3,
            50,
        );
        assert!(
            (below.position - full.position).abs() > 1e-4,
            "saturation is not a no-op"
        );
    }
}

#[test]
fn bad_inputs_return_errors_and_leave_the_actuator_usable() {
    let p = ActuatorParams::actuator_1();
    let mut a = actuator(p);
    let s = state(0.25, 0.1, 1.0);
    for u in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            a.advance(&s, u, 1e-3),
            Err(ActuatorError::NonFiniteCommand { .. })
        ));
    }
    for h in [0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            a.advance(&s, 1.0, h),
            Err(ActuatorError::InvalidStepSize { .. })
        ));
    }
    let bad_states = [
        state(f64::NAN, 0.0, 0.0),
        state(-1e-12, 0.0, 0.0),
        state(p.stroke + 1e-12, 0.0, 0.0),
        state(0.25, f64::NAN, 0.0),
        state(0.25, p.v_max * 1.001, 0.0),
        state(0.25, 0.0, f64::INFINITY),
        ActuatorState {
            mode: ActuatorMode::AtEndStop(EndStop::Upper),
            ..state(0.25, 0.0, 0.0)
        },
        ActuatorState {
            mode: ActuatorMode::SpeedLimited(Direction::Retracting),
            ..state(0.25, p.v_max, 0.0)
        },
    ];
    for bad in bad_states {
        assert!(a.validate_state(&bad).is_err(), "{bad:?}");
        assert!(matches!(
            a.advance(&bad, 1.0, 1e-3),
            Err(ActuatorError::InvalidState { .. })
        ));
    }
    let after_errors = a.advance(&s, 1.0, 1e-3).unwrap();
    let fresh = actuator(p).advance(&s, 1.0, 1e-3).unwrap();
    assert_eq!(after_errors, fresh);
    assert!(after_errors.position.is_finite() && after_errors.acceleration.is_finite());
}

#[test]
fn invalid_parameters_are_named_as_the_fmu_names_them() {
    let p = ActuatorParams {
        b0: f64::NAN,
        ..ActuatorParams::actuator_1()
    };
    assert_eq!(Actuator::new(p, 1).unwrap_err().parameter, "b0[2]");
    let p = ActuatorParams {
        c1: 1e200,
        ..ActuatorParams::actuator_1()
    };
    assert_eq!(Actuator::new(p, 2).unwrap_err().parameter, "c1[3]");
}

#[test]
fn the_cache_does_not_change_results() {
    let p = ActuatorParams::actuators_2_3();
    let mut warm = actuator(p);
    let mut s = state(0.3, -0.2, 5.0);
    for k in 0..200 {
        let h = [1e-3, 2.5e-3, 1e-3, 1e-3, 0.37e-3][k % 5];
        let u = 4.0 * (0.05 * k as f64).sin();
        let next = warm.advance(&s, u, h).unwrap();
        let cold = actuator(p).advance(&s, u, h).unwrap();
        assert_eq!(next, cold, "step {k}");
        s = next;
    }
}

#[test]
fn serialization_round_trip_keeps_results_and_revalidates() {
    let p = ActuatorParams::actuators_2_3();
    let mut a = Actuator::new(p, 1).unwrap();
    let s = state(0.3, -0.2, 5.0);
    let first = a.advance(&s, 2.0, 1e-3).unwrap();
    let json = serde_json::to_string(&a).unwrap();
    let mut restored: Actuator = serde_json::from_str(&json).unwrap();
    assert_eq!(restored.params(), a.params());
    assert_eq!(restored.advance(&s, 2.0, 1e-3).unwrap(), first);
    let state_json = serde_json::to_string(&first).unwrap();
    assert_eq!(
        serde_json::from_str::<ActuatorState>(&state_json).unwrap(),
        first
    );

    let tampered = json.replace("\"stroke\":0.5", "\"stroke\":-0.5");
    assert_ne!(tampered, json);
    assert!(serde_json::from_str::<Actuator>(&tampered).is_err());
}

#[test]
fn very_long_steps_end_finite() {
    let mut a = actuator(ActuatorParams::actuator_1());
    let moving = state(0.25, 0.3, -2.0);
    let at_rest = a.advance(&moving, 0.0, 1e6).unwrap();
    assert_eq!(at_rest.mode, ActuatorMode::Linear);
    assert_eq!((at_rest.velocity, at_rest.acceleration), (0.0, 0.0));
    let drifted = a.advance(&moving, 1e-9, 1e12).unwrap();
    assert_eq!(drifted.mode, ActuatorMode::AtEndStop(EndStop::Upper));
    let huge = a.advance(&moving, -1e-3, 1e300).unwrap();
    assert_eq!(huge.mode, ActuatorMode::AtEndStop(EndStop::Lower));
}

#[test]
fn lightly_damped_very_long_step_is_refused_not_hung() {
    let p = ActuatorParams {
        c1: 1e-9,
        ..ActuatorParams::actuator_1()
    };
    let mut a = actuator(p);
    let result = a.advance(&state(0.25, 0.3, 0.0), 1e-6, 1e9);
    assert!(
        matches!(result, Err(ActuatorError::StepTooLong { .. })),
        "{result:?}"
    );
}

/// A random state near an end stop (where every kind of event happens), a random command
/// (also beyond `u_max`) and one of the two identified models.
fn random_case(rng: &mut Numbers) -> (ActuatorParams, ActuatorState, f64) {
    let p = if rng.unit() < 0.5 {
        ActuatorParams::actuator_1()
    } else {
        ActuatorParams::actuators_2_3()
    };
    let y = if rng.unit() < 0.5 {
        rng.range(0.0, 0.01)
    } else {
        rng.range(0.49, 0.5)
    };
    let start = state(y, rng.range(-0.6, 0.6), rng.range(-50.0, 50.0));
    (p, start, rng.range(-7.0, 7.0))
}

#[test]
fn slicing_invariance_in_random_cases_near_the_limits() {
    // Position and velocity agree to 1e-12. The acceleration just after an end-stop impact
    // grows at the jerk `w`, so it inherits the impact time's conditioning: a position
    // rounded to ulp(0.5) ≈ 1e-16 m at impact speed v moves the impact by 1e-16/v s and the
    // acceleration by |w|·1e-16/v (up to 1.2e-11 m/s² seen in 20 000 cases); hence 1e-10.
    let mut rng = Numbers(0x9E37_79B9_7F4A_7C15);
    let mut modes = std::collections::HashSet::new();
    for _ in 0..2000 {
        let (p, start, u) = random_case(&mut rng);
        let r = sliced(p, start, u);
        modes.insert(format!("{:?}", r[0].mode));
        for x in &r[1..] {
            assert_eq!(x.mode, r[0].mode, "{start:?} u {u}: {r:?}");
            let ok = (x.position - r[0].position).abs() <= 1e-12
                && (x.velocity - r[0].velocity).abs() <= 1e-12
                && (x.acceleration - r[0].acceleration).abs() <= 1e-10;
            assert!(ok, "{start:?} u {u}: {r:?}");
        }
    }
    assert_eq!(modes.len(), 5, "every mode is exercised: {modes:?}");
}

/// An independent, deliberately simple model of the same hybrid semantics: RK4 micro-steps of
/// `dt` with the limits applied at the end of each micro-step (so events are up to `dt`
/// late). Converges to the exact answer as `dt → 0`.
fn reference_hybrid(
    p: &ActuatorParams,
    start: ActuatorState,
    u: f64,
    duration: f64,
    dt: f64,
) -> ActuatorState {
    let w = p.b0 * u.clamp(-p.u_max, p.u_max);
    let (mut y, mut v, mut a, mut mode) = (
        start.position,
        start.velocity,
        start.acceleration,
        start.mode,
    );
    let n = (duration / dt).round() as usize;
    let f = |x: [f64; 3]| [x[1], x[2], -p.c0 * x[1] - p.c1 * x[2] + w];
    for _ in 0..n {
        match mode {
            ActuatorMode::AtEndStop(EndStop::Lower) if w < 0.0 => continue,
            ActuatorMode::AtEndStop(EndStop::Upper) if w > 0.0 => continue,
            ActuatorMode::SpeedLimited(d) if d.sign() * w > p.c0 * p.v_max => {
                y += d.sign() * p.v_max * dt;
                if y >= p.stroke {
                    (y, v, a, mode) = (p.stroke, 0.0, 0.0, ActuatorMode::AtEndStop(EndStop::Upper));
                }
                if y <= 0.0 {
                    (y, v, a, mode) = (0.0, 0.0, 0.0, ActuatorMode::AtEndStop(EndStop::Lower));
                }
                continue;
            }
            _ => mode = ActuatorMode::Linear,
        }
        let x = [y, v, a];
        let add =
            |x: [f64; 3], k: [f64; 3], s: f64| [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]];
        let k1 = f(x);
        let k2 = f(add(x, k1, 0.5 * dt));
        let k3 = f(add(x, k2, 0.5 * dt));
        let k4 = f(add(x, k3, dt));
        y += dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
        v += dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        a += dt / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]);
        if v.abs() > p.v_max {
            let d = Direction::of(v);
            v = d.sign() * p.v_max;
            a = 0.0;
            if d.sign() * w > p.c0 * p.v_max {
                mode = ActuatorMode::SpeedLimited(d);
            }
        }
        if y > p.stroke {
            (y, v, a) = (p.stroke, 0.0, 0.0);
            if w > 0.0 {
                mode = ActuatorMode::AtEndStop(EndStop::Upper);
            } else {
                mode = ActuatorMode::Linear;
            }
        }
        if y < 0.0 {
            (y, v, a) = (0.0, 0.0, 0.0);
            if w < 0.0 {
                mode = ActuatorMode::AtEndStop(EndStop::Lower);
            } else {
                mode = ActuatorMode::Linear;
            }
        }
    }
    ActuatorState {
        position: y,
        velocity: v,
        acceleration: a,
        mode,
    }
}

#[test]
fn hybrid_steps_agree_with_micro_stepping_in_random_cases() {
    // Tolerances are a few times the reference's own O(dt) error at dt = 1 µs (seen: 5e-7 m,
    // 3e-5 m/s, 1.3e-3 m/s²); a missed or misplaced event differs by orders more.
    let mut rng = Numbers(0x1234_5678_9ABC_DEF1);
    for _ in 0..300 {
        let (p, start, u) = random_case(&mut rng);
        let got = actuator(p).advance(&start, u, 0.02).unwrap();
        let want = reference_hybrid(&p, start, u, 0.02, 1e-6);
        assert_eq!(got.mode, want.mode, "{start:?} u {u}: {got:?} vs {want:?}");
        let ok = (got.position - want.position).abs() < 3e-6
            && (got.velocity - want.velocity).abs() < 1.5e-4
            && (got.acceleration - want.acceleration).abs() < 1e-2;
        assert!(ok, "{start:?} u {u}: {got:?} vs {want:?}");
    }
}

#[test]
fn long_steps_match_many_short_steps_in_random_cases() {
    // Steps spanning one or more half periods of the oscillation, where the acceleration
    // changes sign several times inside a step and the velocity and stroke overshoot between
    // the step ends: the sub-interval subdivision and the energy bounds must find every
    // interior crossing. Tolerances allow the rounding of up to 500 short steps and events.
    let mut rng = Numbers(0x2545_F491_4F6C_DD1D);
    let mut modes = std::collections::HashSet::new();
    for _ in 0..300 {
        let p = if rng.unit() < 0.5 {
            ActuatorParams::actuator_1()
        } else {
            ActuatorParams::actuators_2_3()
        };
        let start = state(
            rng.range(0.0, 0.5),
            rng.range(-0.6, 0.6),
            rng.range(-50.0, 50.0),
        );
        // Mostly small commands, whose steady speed is near the limit, so the oscillating
        // velocity overshoots it between step ends.
        let u = rng.range(-1.0, 1.0) * if rng.unit() < 0.8 { 0.6 } else { 6.0 };
        let n = [50, 130, 500][(rng.unit() * 3.0) as usize % 3];
        let mut a = actuator(p);
        let long = a.advance(&start, u, n as f64 * 1e-3).unwrap();
        let short = run(&mut a, start, u, 1e-3, n);
        modes.insert(format!("{:?}", long.mode));
        assert_eq!(
            long.mode, short.mode,
            "{start:?} u {u} n {n}: {long:?} vs {short:?}"
        );
        let ok = (long.position - short.position).abs() <= 1e-10
            && (long.velocity - short.velocity).abs() <= 1e-10
            && (long.acceleration - short.acceleration).abs() <= 1e-8;
        assert!(ok, "{start:?} u {u} n {n}: {long:?} vs {short:?}");
    }
    assert_eq!(modes.len(), 5, "every mode is exercised: {modes:?}");
}

/// Starts the motion from `(v0, a = 0)` under `u` so close to the upper stop that the
/// unlimited motion's first peak would pass it by a fifth of its excursion, while the end of
/// one step of `duration` stays inside; that step must still find the stop.
fn assert_overshoot_inside_a_step_is_caught(p: ActuatorParams, v0: f64, u: f64, duration: f64) {
    let mut probe = actuator(unlimited(p));
    let fine = (duration / 1e-5).round() as usize;
    let mut s = state(0.25, v0, 0.0);
    let mut peak = s.position;
    for _ in 0..fine {
        s = probe.advance(&s, u, 1e-5).unwrap();
        peak = peak.max(s.position);
    }
    let (excursion, end_excursion) = (peak - 0.25, s.position - 0.25);
    let y0 = p.stroke - 0.8 * excursion;
    assert!(
        y0 + end_excursion < p.stroke,
        "the step's end would be inside"
    );
    let mut a = actuator(p);
    let start = state(y0, v0, 0.0);
    let long = a.advance(&start, u, duration).unwrap();
    let short = run(&mut a, start, u, 1e-3, (duration / 1e-3).round() as usize);
    let reference = reference_hybrid(&p, start, u, duration, 1e-6);
    assert_eq!(long.mode, ActuatorMode::Linear);
    assert!(
        max_abs_difference(&long, &short) < 1e-11,
        "{long:?} vs {short:?}"
    );
    assert!(
        (long.position - reference.position).abs() < 3e-6,
        "{long:?} vs {reference:?}"
    );
    let free_end = y0 + end_excursion;
    assert!(
        (long.position - free_end).abs() > 1e-3,
        "the stop changed the motion"
    );
}

#[test]
fn a_stroke_overshoot_between_step_ends_is_caught() {
    // A free oscillation (u = 0): found by the sub-interval search.
    assert_overshoot_inside_a_step_is_caught(ActuatorParams::actuators_2_3(), 0.3, 0.0, 0.08);
    // A drift away from the stop (steady speed −0.1 m/s) with an initial velocity towards it:
    // the oscillation makes y non-monotone although the drift dominates later, which the
    // long-step shortcut must not mistake for monotone.
    let p = ActuatorParams::actuator_1();
    let u = -0.1 * p.c0 / p.b0;
    assert_overshoot_inside_a_step_is_caught(p, 0.07, u, 0.5);
}
