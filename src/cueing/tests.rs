//! Behaviour of the washout (SPEC §9): signs, steady state, limits, the guard.

use super::*;
use crate::kinematics::Pose;
use crate::test_numbers::Numbers;

const T: f64 = 1e-3;

fn run(
    cueing: &mut MotionCueing,
    seconds: f64,
    cues: impl Fn(f64) -> VehicleCues,
) -> Vec<CueingOutputs> {
    let steps = (seconds / T).round() as u64;
    (0..steps)
        .map(|k| {
            let t = k as f64 * T;
            cueing.do_step(t, T, &cues(t));
            *cueing.outputs()
        })
        .collect()
}

fn cueing() -> MotionCueing {
    MotionCueing::new(CueingParams::default(), 0.0).unwrap()
}

/// The heave channel at the literature's gains, so that its shape is tested beside the
/// defaults' (a larger, slower heave: see `CueingParams::default`).
fn with_heave() -> MotionCueing {
    let params = CueingParams {
        k_z: 0.5,
        omega_heave: 4.0,
        ..CueingParams::default()
    };
    MotionCueing::new(params, 0.0).unwrap()
}

fn with_force(f: [f64; 3]) -> VehicleCues {
    VehicleCues {
        specific_force: f,
        angular_velocity: [0.0; 3],
    }
}

/// A smooth step from 0 to 1 over `ramp` s starting at `start`.
fn ramp(t: f64, start: f64, ramp: f64) -> f64 {
    ((t - start) / ramp).clamp(0.0, 1.0)
}

#[test]
fn a_vehicle_at_rest_or_cruising_leaves_the_platform_at_home() {
    let mut c = cueing();
    for k in 0..20_000 {
        c.do_step(k as f64 * T, T, &VehicleCues::REST);
        assert_eq!(c.outputs().reference, Pose::HOME);
        assert_eq!(c.simulator(), VehicleCues::REST);
    }
    // Started in a steady turn (constant yaw rate, sustained lateral force): the filters
    // start at its steady state, so what the washout asks for is constant from the first
    // sample; the platform, at home before the start, goes there within the rate limits.
    let mut c = cueing();
    let turning = VehicleCues {
        specific_force: [0.0, 2.0, G],
        angular_velocity: [0.0, 0.0, 0.2],
    };
    let outputs = run(&mut c, 6.0, |_| turning);
    let first = outputs[0];
    for out in &outputs {
        assert_eq!((out.rotation, out.heave), (first.rotation, first.heave));
    }
    let settled = outputs.last().unwrap();
    assert!(settled.reference.roll < -1f64.to_radians(), "{settled:?}");
    assert_eq!(
        outputs[outputs.len() - 2].reference,
        settled.reference,
        "settled"
    );
}

#[test]
fn sustained_braking_lowers_the_front_of_the_platform() {
    let mut c = cueing();
    // −0.3 g from t = 1 s, with a 0.5 s ramp.
    let outputs = run(&mut c, 8.0, |t| {
        with_force([-0.3 * G * ramp(t, 1.0, 0.5), 0.0, G])
    });
    let last = outputs.last().unwrap().reference;
    // Platform pitch < 0 lowers actuator 1's side (the front; SPEC §2, x backwards).
    assert!(last.pitch < -1f64.to_radians(), "{last:?}");
    let geometry = crate::kinematics::GeometryParams::nominal()
        .build()
        .unwrap();
    let strokes = geometry.strokes(&last);
    assert!(
        strokes[0] < strokes[1] && strokes[0] < strokes[2],
        "{strokes:?}"
    );
    // The driver feels it as braking: the simulator's f_x is negative.
    assert!(c.simulator().specific_force[0] < -0.5);
}

#[test]
fn a_sustained_left_turn_lowers_the_right_side() {
    let mut c = cueing();
    let outputs = run(&mut c, 8.0, |t| {
        with_force([0.0, 4.0 * ramp(t, 1.0, 0.5), G])
    });
    let last = outputs.last().unwrap().reference;
    // Platform roll < 0 (about x backwards, y right) lowers its right side.
    assert!(last.roll < -1f64.to_radians(), "{last:?}");
    let geometry = crate::kinematics::GeometryParams::nominal()
        .build()
        .unwrap();
    let strokes = geometry.strokes(&last);
    // The leg whose base joint has y > 0 (y right in the platform frame) is on the right;
    // it shortens.
    let right = if geometry.base_joints[1][1] > 0.0 {
        1
    } else {
        2
    };
    let left = 3 - right;
    assert!(strokes[right] < strokes[left], "{strokes:?}");
    assert!(c.simulator().specific_force[1] > 0.5);
}

#[test]
fn a_bump_lifts_the_platform_which_then_returns_home() {
    let bump = |t: f64| {
        let f = if (1.0..1.2).contains(&t) {
            3.0
        } else if (1.2..1.4).contains(&t) {
            -3.0
        } else {
            0.0
        };
        with_force([0.0, 0.0, G + f])
    };
    // At the literature's heave gain, and at the defaults', which cue the bump with more
    // than 5 mm of heave (issue 18).
    for (mut c, lift) in [(with_heave(), 5e-4), (cueing(), 5e-3)] {
        let outputs = run(&mut c, 12.0, bump);
        let peak = outputs
            .iter()
            .map(|o| o.reference.heave)
            .fold(f64::MIN, f64::max);
        assert!(peak > lift, "the bump lifts the platform: {peak}");
        let first_up = outputs
            .iter()
            .position(|o| o.reference.heave > 0.5 * peak)
            .unwrap();
        let first_down = outputs.iter().position(|o| o.reference.heave < -0.5 * peak);
        assert!(first_down.is_none_or(|d| d > first_up), "up first");
        assert!(outputs.last().unwrap().reference.heave.abs() < 1e-3 * peak);
    }
}

#[test]
fn a_sustained_vertical_input_returns_the_heave_home() {
    for mut c in [with_heave(), cueing()] {
        let outputs = run(&mut c, 20.0, |t| {
            with_force([0.0, 0.0, G + 1.0 * ramp(t, 0.5, 0.2)])
        });
        let peak = outputs
            .iter()
            .map(|o| o.reference.heave.abs())
            .fold(0.0, f64::max);
        assert!(peak > 1e-3, "{peak}");
        let end = outputs.last().unwrap().reference.heave;
        assert!(
            end.abs() < 1e-3 * peak,
            "heave {end} after a sustained input (peak {peak})"
        );
    }
}

#[test]
fn the_tilt_rate_never_exceeds_its_limit() {
    let p = CueingParams::default();
    let mut c = cueing();
    // A hard braking step: the tilt target jumps to the tilt limit.
    let outputs = run(&mut c, 10.0, |t| {
        with_force([
            if t > 0.5 { -0.6 * G } else { 0.0 },
            2.0 * (t * 3.0).sin(),
            G,
        ])
    });
    let mut worst = 0.0f64;
    for pair in outputs.windows(2) {
        for axis in 0..2 {
            let rate = (pair[1].tilt[axis] - pair[0].tilt[axis]) / T;
            worst = worst.max(rate.abs());
        }
    }
    assert!(
        worst <= p.tilt_rate_max * (1.0 + 1e-9),
        "{worst} > {}",
        p.tilt_rate_max
    );
    assert!(
        worst > 0.9 * p.tilt_rate_max,
        "the limit was reached: {worst}"
    );
    let tilt_limit = outputs.iter().map(|o| o.tilt[1].abs()).fold(0.0, f64::max);
    assert!(tilt_limit <= p.tilt_max * (1.0 + 1e-9));
}

#[test]
fn the_guard_holds_under_random_inputs() {
    let p = CueingParams::default();
    let geometry = p.geometry.build().unwrap();
    let (low, high) = (p.stroke_margin, geometry.stroke - p.stroke_margin);
    let max_step = p.rate_fraction * p.v_max * T;
    let mut numbers = Numbers(0x5eed);
    for sequence in 0..10_000u32 {
        let mut c = cueing();
        let kind = sequence % 4;
        let amplitude = [
            numbers.range(-3.0, 3.0) * G,
            numbers.range(-3.0, 3.0) * G,
            numbers.range(-3.0, 3.0) * G,
        ];
        let rates = [
            numbers.range(-5.0, 5.0),
            numbers.range(-5.0, 5.0),
            numbers.range(-5.0, 5.0),
        ];
        let mut last = c.strokes();
        let steps = 200 + (sequence % 7) as u64 * 50;
        for k in 0..steps {
            let t = k as f64 * T;
            let shape = match kind {
                0 => {
                    if t > 0.05 {
                        1.0
                    } else {
                        0.0
                    }
                }
                1 => (t / 0.3).min(1.0),
                2 => numbers.range(-1.0, 1.0),
                _ => (40.0 * t).sin(),
            };
            let cues = VehicleCues {
                specific_force: [
                    amplitude[0] * shape,
                    amplitude[1] * shape,
                    G + amplitude[2] * shape,
                ],
                angular_velocity: [rates[0] * shape, rates[1] * shape, rates[2] * shape],
            };
            c.do_step(t, T, &cues);
            let strokes = c.strokes();
            for leg in 0..3 {
                assert!(
                    strokes[leg] >= low - 1e-12 && strokes[leg] <= high + 1e-12,
                    "sequence {sequence}, step {k}: {strokes:?}"
                );
                assert!(
                    (strokes[leg] - last[leg]).abs() <= max_step * (1.0 + 1e-9),
                    "sequence {sequence}, step {k}: rate"
                );
            }
            let out = c.outputs();
            assert!(
                out.reference.roll.is_finite()
                    && out.reference.pitch.is_finite()
                    && out.reference.heave.is_finite()
            );
            last = strokes;
        }
    }
}

#[test]
fn slicing_does_not_change_the_result() {
    let cues = |t: f64| {
        with_force([
            -2.0 * (t * 1.3).sin(),
            1.5 * (t * 0.7).cos(),
            G + 0.8 * (t * 2.1).sin(),
        ])
    };
    let mut one = cueing();
    let reference = run(&mut one, 3.0, cues);
    let mut sliced = cueing();
    let mut t = 0.0;
    let mut k = 0u64;
    // 10 ms steps, inputs held at each step's start: equal to 1 ms steps held the same way.
    let mut held = cueing();
    while k < 300 {
        let c = cues(t);
        sliced.do_step(t, 0.01, &c);
        for j in 0..10 {
            held.do_step((k * 10 + j) as f64 * T, T, &c);
        }
        assert_eq!(sliced.outputs(), held.outputs());
        k += 1;
        t = k as f64 * 0.01;
    }
    assert_eq!(reference.len(), 3000);
}

#[test]
fn a_serialized_washout_continues_bit_for_bit() {
    let cues = |t: f64| VehicleCues {
        specific_force: [
            -2.0 * (t * 1.3).sin(),
            1.5 * (t * 0.7).cos(),
            G + 0.8 * (t * 2.1).sin(),
        ],
        angular_velocity: [0.2 * (t * 3.0).sin(), -0.1 * (t * 2.0).cos(), 0.05],
    };
    let mut c = cueing();
    for k in 0..70 {
        c.do_step(k as f64 * T, T, &cues(k as f64 * T));
    }
    let bytes = postcard::to_stdvec(&c).unwrap();
    let mut restored: MotionCueing = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored.check_consistent(), Ok(()));
    for k in 70..200 {
        let t = k as f64 * T;
        c.do_step(t, T, &cues(t));
        restored.do_step(t, T, &cues(t));
        assert_eq!(c.outputs(), restored.outputs(), "step {k}");
    }
}
