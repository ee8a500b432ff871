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
    /// Whether the followed reference is the target itself (see [`TaskShaper::advance`]).
    locked: bool,
}

/// How close to the target, and to its speed, the followed reference locks onto it: far
/// below any motion of the platform (a micrometre, 0.1 mm/s; the snap onto the target asks
/// the reference models for less than 0.1 V).
const LOCK_POSITION: f64 = 1e-6;
const LOCK_SPEED: f64 = 1e-4;

/// The limits of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaperLimits {
    pub speed: f64,
    pub acceleration: f64,
    pub jerk: f64,
}

/// One axis's limits at a sample period, with what the laws derive from them computed once
/// (they run at every inner sample).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShaperCoefficients {
    period: f64,
    per_period: f64,
    speed: f64,
    acceleration: f64,
    jerk_step: f64,
    /// The position law: its limit (the braking share of the acceleration) and linear zone.
    braking: f64,
    position_zone: f64,
    /// The speed law: its gain `2j/a` and linear zone.
    jerk: f64,
    speed_gain: f64,
    speed_zone: f64,
    /// `1/(2j)`, `1/j`, `1/(2·braking)`, for the stopping distance.
    half_per_jerk: f64,
    per_jerk: f64,
    half_per_braking: f64,
}

impl ShaperCoefficients {
    /// The coefficients of `limits` (validated > 0) at the sample period `period`.
    pub fn new(limits: &ShaperLimits, period: f64) -> Self {
        let braking = BRAKING_SHARE * limits.acceleration;
        let speed_gain = 2.0 * limits.jerk / limits.acceleration;
        Self {
            period,
            per_period: 1.0 / period,
            speed: limits.speed,
            acceleration: limits.acceleration,
            jerk_step: limits.jerk * period,
            braking,
            position_zone: braking / (POSITION_GAIN * POSITION_GAIN),
            jerk: limits.jerk,
            speed_gain,
            speed_zone: limits.jerk / (speed_gain * speed_gain),
            half_per_jerk: 0.5 / limits.jerk,
            per_jerk: 1.0 / limits.jerk,
            half_per_braking: 0.5 / braking,
        }
    }

    /// An upper bound of what one sample can add to the distance the followed reference
    /// travels before standing still: its travel over the sample at the speed limit, plus the
    /// growth of [`TaskShaper::stopping_distance`] over the sample (its slopes in speed and
    /// acceleration at the limits, times the largest change of each in a sample).
    pub fn largest_travel_and_growth(&self) -> f64 {
        let (v, a) = (self.speed, self.acceleration);
        let speed = v + a * a * self.half_per_jerk;
        let ramp = (a + self.braking) * self.per_jerk;
        let per_speed = ramp + speed * 2.0 * self.half_per_braking;
        let per_acceleration = a * self.per_jerk * per_speed + speed * self.per_jerk;
        v * self.period + per_speed * a * self.period + per_acceleration * self.jerk_step
    }

    /// The farthest the followed reference can travel before standing still from any
    /// motion within the limits (the largest [`TaskShaper::stopping_distance`]).
    pub fn largest_stopping_distance(&self) -> f64 {
        TaskShaper {
            speed: self.speed,
            acceleration: self.acceleration,
            ..TaskShaper::default()
        }
        .stopping_distance(self)
    }
}

/// `gain·gap` near zero, the square-root law `√(2 limit (|gap| − limit/(2 gain²)))` beyond,
/// which meet in value and slope at `|gap| = limit/gain² = linear_zone`.
#[inline]
fn square_root_law(gap: f64, limit: f64, gain: f64, linear_zone: f64) -> f64 {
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
            locked: true,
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

    /// An upper bound of the distance the followed reference travels before it can stand
    /// still, from its speed and acceleration now: the acceleration ramped to the braking
    /// share at the jerk limit (at the speed it has then), then braking at that share.
    #[inline]
    pub fn stopping_distance(&self, c: &ShaperCoefficients) -> f64 {
        let speed = self.speed.abs() + self.acceleration * self.acceleration * c.half_per_jerk;
        let ramp = (self.acceleration.abs() + c.braking) * c.per_jerk;
        speed * (ramp + speed * c.half_per_braking)
    }

    /// One sample towards `target`; returns the new followed reference.
    ///
    /// Locked onto the target (it was reached, with its speed), the followed reference is
    /// the target itself for as long as the target moves within every limit (its sample
    /// differences: speed, acceleration and jerk), which is what the laws would give it to
    /// a micrometre, at a fraction of their cost on every sample of a smooth drive; a target
    /// beyond a limit (a step) unlocks it, and the laws take over from there.
    #[inline]
    pub fn advance(&mut self, target: f64, c: &ShaperCoefficients) -> f64 {
        if self.locked {
            let speed = (target - self.last_target) * c.per_period;
            let acceleration = (speed - self.speed) * c.per_period;
            if speed.abs() <= c.speed
                && acceleration.abs() <= c.acceleration
                && (acceleration - self.acceleration).abs() <= c.jerk_step
            {
                (self.position, self.speed, self.acceleration) = (target, speed, acceleration);
                self.last_target = target;
                return target;
            }
            self.locked = false;
        }
        let t = c.period;
        let (v_max, a_max) = (c.speed, c.acceleration);
        let target_speed = ((target - self.last_target) * c.per_period).clamp(-v_max, v_max);
        self.last_target = target;
        // The gap left once the target's own motion over this sample is followed.
        let gap = target - self.position - target_speed * t;
        let wanted_speed = (target_speed
            + square_root_law(gap, c.braking, POSITION_GAIN, c.position_zone))
        .clamp(-v_max, v_max);
        let wanted_acceleration = square_root_law(
            wanted_speed - self.speed,
            c.jerk,
            c.speed_gain,
            c.speed_zone,
        )
        .clamp(-a_max, a_max);
        self.acceleration +=
            (wanted_acceleration - self.acceleration).clamp(-c.jerk_step, c.jerk_step);
        self.position += t * (self.speed + 0.5 * t * self.acceleration);
        self.speed += t * self.acceleration;
        if (target - self.position).abs() <= LOCK_POSITION
            && (target_speed - self.speed).abs() <= LOCK_SPEED
        {
            self.locked = true;
        }
        self.position
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1e-3;
    const HEAVE_LIMITS: ShaperLimits = ShaperLimits {
        speed: 0.4,
        acceleration: 4.0,
        jerk: 300.0,
    };

    fn heave() -> ShaperCoefficients {
        ShaperCoefficients::new(&HEAVE_LIMITS, T)
    }

    #[test]
    fn a_step_becomes_a_move_within_every_limit_that_lands_on_the_target() {
        let mut s = TaskShaper::at_rest(0.0);
        let (mut peak, mut last_speed, mut last_acceleration) = (f64::MIN, 0.0, 0.0);
        for n in 0..1000 {
            s.advance(0.03, &heave());
            assert!(s.speed.abs() <= HEAVE_LIMITS.speed + 1e-12, "sample {n}");
            assert!(
                s.acceleration.abs() <= HEAVE_LIMITS.acceleration + 1e-12,
                "sample {n}"
            );
            assert!((s.speed - last_speed).abs() <= HEAVE_LIMITS.acceleration * T + 1e-12);
            assert!((s.acceleration - last_acceleration).abs() <= HEAVE_LIMITS.jerk * T + 1e-9);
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
            worst = worst.max((s.advance(target, &heave()) - target).abs());
        }
        assert!(worst < 1e-3, "{worst} m");
    }

    /// From any motion, aimed at a target behind it, the followed reference stops within
    /// the stopping distance it states.
    #[test]
    fn it_stops_within_its_stopping_distance() {
        for (speed, acceleration) in [
            (0.4, 0.0),
            (0.3, 5.0),
            (-0.2, 5.0),
            (0.4, -5.0),
            (0.05, 5.0),
        ] {
            let mut s = TaskShaper {
                position: 0.0,
                speed,
                acceleration,
                last_target: 0.0,
                locked: false,
            };
            let bound = s.stopping_distance(&heave());
            let mut farthest = 0.0f64;
            for _ in 0..2000 {
                s.advance(0.0, &heave());
                farthest = farthest.max(s.position.abs());
            }
            assert!(
                farthest <= bound + 1e-6,
                "{speed} {acceleration}: {farthest} > {bound}"
            );
        }
    }

    #[test]
    fn the_largest_stopping_distance_bounds_every_motion_within_the_limits() {
        let c = heave();
        let largest = c.largest_stopping_distance();
        for speed in [-0.4, -0.1, 0.0, 0.2, 0.4] {
            for acceleration in [-4.0, -1.0, 0.0, 2.5, 4.0] {
                let s = TaskShaper {
                    speed,
                    acceleration,
                    ..TaskShaper::default()
                };
                assert!(
                    s.stopping_distance(&c) <= largest + 1e-15,
                    "{speed} {acceleration}"
                );
            }
        }
    }

    /// A smooth target is followed exactly once reached (locked), and a step unlocks it.
    #[test]
    fn it_locks_onto_a_smooth_target_and_a_step_unlocks_it() {
        let c = heave();
        let mut s = TaskShaper::at_rest(0.0);
        for n in 0..3000 {
            let target = 0.01 * (0.82 * n as f64 * T).sin();
            s.advance(target, &c);
        }
        assert!(s.locked, "not locked onto a slow sine");
        let target = 0.01 * (0.82 * 3000.0 * T).sin();
        assert_eq!(s.advance(target, &c), target);
        s.advance(target + 0.02, &c);
        assert!(!s.locked, "a 20 mm step left it locked");
        assert!(s.position < target + 1e-3, "the step was followed at once");
    }
}
