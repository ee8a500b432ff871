//! `cascade_ff`'s shaper of one task axis: the followed reference moves towards the command
//! no faster than a speed limit, with a bounded acceleration and a bounded jerk.

use serde::{Deserialize, Serialize};

/// Gain of the position law's linear zone near the target, 1/s (as the set-point shaper's).
const POSITION_GAIN: f64 = 50.0;

/// The share of the acceleration limit the position law plans its braking with. The speed
/// follows the position law's wish with a jerk-limited lag; braking as if only this share
/// were available leaves room for that lag, so a step lands without overshoot (measured on
/// 30 mm and 2° steps at the default limits: none; with the full limit: 1.6 %).
const BRAKING_SHARE: f64 = 0.6;

/// One task axis's followed reference: position, speed and acceleration.
///
/// Why a jerk limit: every leg follows the reference model ([`ReferenceModel`]), whose
/// feedforward is the actuator's inverse, `m·r⃛/b0 + …`; a reference whose acceleration jumps
/// (a step shaped by speed and acceleration alone switches from `+a` to `−a` at once) asks
/// leg 1 (b0 = 246) for `m·0.27·ω·2a/b0` volts, 7 V at payload 2, beyond the valve. With the
/// jerk bounded here the model's jerk stays within it too (its poles are real: it does not
/// overshoot a jerk), so the valves stay in their range and every leg keeps following the
/// model. A smooth reference inside the limits passes with the target's own speed fed
/// through, so it is followed without lag.
///
/// Two laws in cascade, each the time-optimal square-root law of a double integrator: the
/// position gap asks for a speed `v_d = v_target + √(2·share·a·|gap|)`, and the speed gap for
/// an acceleration `a_d = √(2 j |v_d − v|)` within `±a`, reached at most at the jerk `j`.
///
/// [`ReferenceModel`]: super::ReferenceModel
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskShaper {
    position: f64,
    speed: f64,
    acceleration: f64,
    /// The target at the previous sample, for the target's own speed.
    last_target: f64,
}

/// The limits of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaperLimits {
    pub speed: f64,
    pub acceleration: f64,
    pub jerk: f64,
}

/// `gain·gap` near zero, the square-root law `√(2 limit (|gap| − limit/(2 gain²)))` beyond,
/// which meet in value and slope at `|gap| = limit/gain²`.
#[inline]
fn square_root_law(gap: f64, limit: f64, gain: f64) -> f64 {
    let linear_zone = limit / (gain * gain);
    if gap.abs() <= linear_zone {
        gain * gap
    } else {
        gap.signum() * (2.0 * limit * (gap.abs() - 0.5 * linear_zone)).sqrt()
    }
}

impl TaskShaper {
    /// A shaper at rest at `position`.
    pub fn at_rest(position: f64) -> Self {
        Self {
            position,
            last_target: position,
            ..Self::default()
        }
    }

    /// The followed reference.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// Whether the state is finite (a deserialized one may not be).
    pub fn is_finite(&self) -> bool {
        self.position.is_finite()
            && self.speed.is_finite()
            && self.acceleration.is_finite()
            && self.last_target.is_finite()
    }

    /// One sample of period `t` towards `target`; returns the new followed reference.
    /// The limits are validated > 0.
    #[inline]
    pub fn advance(&mut self, target: f64, t: f64, limits: &ShaperLimits) -> f64 {
        let ShaperLimits {
            speed: v_max,
            acceleration: a_max,
            jerk: j_max,
        } = *limits;
        let target_speed = ((target - self.last_target) / t).clamp(-v_max, v_max);
        self.last_target = target;
        // The gap left once the target's own motion over this sample is followed.
        let gap = target - self.position - target_speed * t;
        let wanted_speed = (target_speed
            + square_root_law(gap, BRAKING_SHARE * a_max, POSITION_GAIN))
        .clamp(-v_max, v_max);
        let wanted_acceleration =
            square_root_law(wanted_speed - self.speed, j_max, 2.0 * j_max / a_max)
                .clamp(-a_max, a_max);
        let step = j_max * t;
        self.acceleration += (wanted_acceleration - self.acceleration).clamp(-step, step);
        self.position += t * (self.speed + 0.5 * t * self.acceleration);
        self.speed += t * self.acceleration;
        self.position
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1e-3;
    const HEAVE: ShaperLimits = ShaperLimits {
        speed: 0.4,
        acceleration: 4.0,
        jerk: 300.0,
    };

    #[test]
    fn a_step_becomes_a_move_within_every_limit_that_lands_on_the_target() {
        let mut s = TaskShaper::at_rest(0.0);
        let (mut peak, mut last_speed, mut last_acceleration) = (f64::MIN, 0.0, 0.0);
        for n in 0..1000 {
            s.advance(0.03, T, &HEAVE);
            assert!(s.speed.abs() <= HEAVE.speed + 1e-12, "sample {n}");
            assert!(
                s.acceleration.abs() <= HEAVE.acceleration + 1e-12,
                "sample {n}"
            );
            assert!((s.speed - last_speed).abs() <= HEAVE.acceleration * T + 1e-12);
            assert!((s.acceleration - last_acceleration).abs() <= HEAVE.jerk * T + 1e-9);
            (last_speed, last_acceleration) = (s.speed, s.acceleration);
            peak = peak.max(s.position);
        }
        assert!(peak - 0.03 < 3e-5, "overshoot {} m", peak - 0.03);
        assert!((s.position - 0.03).abs() < 1e-9 && s.speed.abs() < 1e-7);
    }

    /// A bump within the limits (30 mm raised cosine over 0.4 s: 0.24 m/s, 3.7 m/s², a
    /// jump of acceleration at its start) passes within a fraction of a millimetre.
    #[test]
    fn a_smooth_bump_passes_nearly_unchanged() {
        let mut s = TaskShaper::at_rest(0.0);
        let mut worst = 0.0f64;
        for n in 0..1000 {
            let t = n as f64 * T;
            let target = if t <= 0.4 {
                0.015 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.4).cos())
            } else {
                0.0
            };
            worst = worst.max((s.advance(target, T, &HEAVE) - target).abs());
        }
        assert!(worst < 1e-3, "{worst} m");
    }
}
