//! The workspace guard: whatever the washout (or the planner) asks for, the references stay
//! where the platform can follow them and stay in its workspace (SPEC §9, issue 22 item 4):
//! nominal inverse-kinematics strokes within `[margin, stroke − margin]` widened by the closed
//! loop's tracking room, stroke rates within a share of `rate_fraction · v_max`, stroke
//! accelerations limited, every stroke always able to stop before its margin at that
//! deceleration, and never more than [`LAG_BUDGET`] ahead of where legs moving at the
//! sustained rate would be (see [`Guard::apply`]).
//!
//! A reference far inside passes unchanged. Along the ray from home through it, a reference
//! beyond `knee` of the way to the workspace boundary is pulled in smoothly (the distance is
//! mapped through a `tanh` that meets the identity with slope 1 at the knee and never reaches
//! the boundary), so the motion is scaled back, never clipped into a step.

use crate::kinematics::{forward_kinematics, Geometry, Pose};

/// What the platform (the cascade controller with feedforward on the as-built plant) follows
/// within the workspace the cueing promises (true strokes `stroke_margin` from the end stops,
/// leg speeds within `rate_fraction · v_max`): the references keep `TRACKING_MARGIN` further
/// in, their stroke rates within `TRACKING_RATE_SHARE` of the rate limit and their stroke
/// accelerations within [`STROKE_ACCELERATION`]. Chosen from the true strokes through
/// the closed loop on the seeded random drive (docs/cueing.md, "Safe under anything"): the
/// loop lags its references (true minus reference stroke up to 10 mm, RMS 4.9 mm, with
/// references at 0.3 m/s and 1–2 m/s²), and overshoots them in speed where their rates
/// change fast (at 5 m/s² and 0.8 of the rate, legs reach 0.57 m/s against 0.48 allowed).
/// The predictive planner with its tuned weights still exceeded the leg speed 7–47 times in
/// 3 minutes at 3 m/s² with 0.7–0.75 of the rate; at these values both algorithms give 0.
pub const STROKE_ACCELERATION: StrokeAcceleration = StrokeAcceleration {
    at_rate_limit: 2.5,
    at_rest: 3.5,
};

/// The stroke acceleration the references may have, m/s²: `at_rest` for a stroke at rest,
/// falling linearly with the stroke's rate to `at_rate_limit` at the rate limit. Why it
/// depends on the rate: the closed loop overshoots a leg's speed where its rate changes fast
/// *near the rate limit*; a stroke far below it has the room. A road bump (±3 m/s² of heave
/// over 0.4 s at under 0.2 m/s) needs about 3.5 m/s² of stroke acceleration: held to 2.5 it
/// lost a third of its cue (the previewed bump 0.347 against 0.268, the guard active
/// through its peaks). Measured on the 30-minute random drive (seed 1) through the closed
/// loop: 3.5 m/s² at rest gives 0 violations for both algorithms, and the bump all it got
/// from 4; 4 m/s² gave the planner with its history forecast 11 leg-speed violations (0
/// with the forecast before it), 5 m/s² 50 in 3 minutes. Braking and stoppability use
/// `at_rate_limit`, the smaller, so that the guard stays feasible by construction (see
/// [`Guard::apply`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeAcceleration {
    pub at_rate_limit: f64,
    pub at_rest: f64,
}

pub const TRACKING_MARGIN: f64 = 0.012;
pub const TRACKING_RATE_SHARE: f64 = 0.7;

/// The stroke rate the platform sustains under every load, as a share of the guard's rate
/// limit, and how far a reference may run ahead of legs moving at that rate, m: what the
/// references may use of the rate limit for a short burst (a road bump's 0.4 s) but not for
/// long. Why: the legs do not sustain the guard's rate limit (0.336 m/s) under every load.
/// On the seeded random drive, references moving every leg at 0.33 m/s for 0.7 s left the
/// extending leg at 0.28 m/s and 32 mm behind; the reversal that followed swung it to
/// 0.50 m/s catching up (the limit is 0.48). So the guard runs a follower per leg, the
/// stroke that moves towards the reference at `SUSTAINED_RATE_SHARE` of the rate limit, and
/// keeps each reference within `LAG_BUDGET` of it, stoppably (braking at the acceleration
/// limit, relative to the follower). Measured with the planner at the full rate limit on the
/// 30-minute drive (`platform cueing --random-drive 1 --set gravity=9.81`), sustained share /
/// budget → leg-speed violations: 0.8 / 8 mm 0, **0.8 / 10 mm 0**, 0.8 / 12 mm 13 (a single
/// reversal at full rate, the legs 8 mm behind: 0.487 m/s), 0.78 / 12 mm 16, 0.75 / 12 mm
/// 14, 0.75 / 20 mm 33; with the planner's former variables (accelerations, the same
/// program) 0.85 / 8 mm 40, 0.82 / 8 mm 12, 0.8 / 8 and 12 mm 0. Without the followers 45 in
/// the drive's first 3 minutes. The previewed bump keeps what the full rate gives it (0.170
/// at 0.9 of the rate, 0.145 at 1 with any of these); the budget is the lane change's (with
/// preview 0.591 at 8 mm, 0.583 at 10; target 0.59). The planner knows the followers' bound
/// (its stroke rows, see `predictive::condensed::FollowerRoom`), or its plans would run into
/// the guard (the lane change without preview 1.11 against 0.74, both at 0.85 / 8 mm). These are one seed's
/// measurements: the margin they leave is small (12 mm is over).
pub const SUSTAINED_RATE_SHARE: f64 = 0.8;
pub const LAG_BUDGET: f64 = 0.010;

/// Bisection steps that locate the boundary along a ray: to 2⁻²⁴ of the ray's length.
const BISECTIONS: u32 = 24;

#[derive(Clone, Debug, PartialEq)]
pub struct Guard {
    pub(crate) geometry: Geometry,
    low: f64,
    high: f64,
    /// How far every stroke is from its limits at home, m, and the platform radius: a pose
    /// with `|heave| + radius·(|roll| + |pitch|)` below `clearance` is surely inside (each
    /// stroke moves at most 1 m per m of heave and `radius` m per rad of tilt).
    clearance: f64,
    radius: f64,
    /// The largest stroke change in one sample, m, and the largest change of that change
    /// from one sample to the next (the stroke acceleration limit times the period²), m.
    max_stroke_step: f64,
    max_stroke_acceleration_step: f64,
    /// How much larger that change may be at rest (falling linearly to 0 at the rate limit).
    extra_acceleration_step_at_rest: f64,
    knee: f64,
    /// The follower's stroke change in one sample, m ([`SUSTAINED_RATE_SHARE`]).
    sustained_step: f64,
}

/// Where a reference may be, relative to the guard's followers, over a plan: each stroke
/// within `budget + rate · t` of its follower `t` seconds on (the follower moves at `rate`
/// towards the reference at most).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerBound {
    pub followers: [f64; 3],
    pub budget: f64,
    pub rate: f64,
}

impl Guard {
    /// The guard of `geometry` for a platform that must keep strokes `margin` from the ends
    /// and stroke rates within `rate`, m/s: the references keep `margin + TRACKING_MARGIN`,
    /// `TRACKING_RATE_SHARE · rate` and stroke accelerations within `acceleration`, at one
    /// reference every `period` s.
    pub fn new(
        geometry: Geometry,
        margin: f64,
        rate: f64,
        acceleration: StrokeAcceleration,
        period: f64,
        knee: f64,
    ) -> Self {
        // The closed loop's room: the references keep further in, and slower, than the
        // platform must.
        let margin = margin + TRACKING_MARGIN;
        let rate = rate * TRACKING_RATE_SHARE;
        let (low, high) = (margin, geometry.stroke - margin);
        let home = geometry.strokes(&Pose::HOME);
        let clearance = home
            .iter()
            .map(|&s| (s - low).min(high - s))
            .fold(f64::INFINITY, f64::min);
        let radius = geometry
            .platform_joints
            .iter()
            .map(|b| (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt())
            .fold(0.0, f64::max);
        Guard {
            geometry,
            low,
            high,
            // A thousandth less, for the rounding of the bound itself.
            clearance: 0.999 * clearance,
            radius,
            max_stroke_step: rate * period,
            max_stroke_acceleration_step: acceleration.at_rate_limit * period * period,
            extra_acceleration_step_at_rest: (acceleration.at_rest - acceleration.at_rate_limit)
                .max(0.0)
                * period
                * period,
            knee,
            sustained_step: rate * SUSTAINED_RATE_SHARE * period,
        }
    }

    /// The bound the followers `followers` put on the strokes ahead (for a planner).
    pub fn follower_bound(&self, followers: &[f64; 3], period: f64) -> FollowerBound {
        FollowerBound {
            followers: *followers,
            budget: LAG_BUDGET,
            rate: self.sustained_rate(period),
        }
    }

    /// The followers' stroke rate, m/s.
    pub fn sustained_rate(&self, period: f64) -> f64 {
        self.sustained_step / period
    }

    /// Whether decoded followers can run: finite and within the stroke (any such value is
    /// safe: a reference beyond its follower's bound brakes, within the workspace).
    pub fn followers_valid(&self, followers: &[f64; 3]) -> bool {
        followers
            .iter()
            .all(|&f| f.is_finite() && (0.0..=self.geometry.stroke).contains(&f))
    }

    /// The margin the references keep from the end stops, m, and their largest stroke
    /// rate, m/s, (as the guard enforces them) for a planner that should not be reshaped.
    pub fn margin(&self) -> f64 {
        self.low
    }

    pub fn rate(&self, period: f64) -> f64 {
        self.max_stroke_step / period
    }

    pub fn strokes(&self, pose: &Pose) -> [f64; 3] {
        self.geometry.strokes(pose)
    }

    /// Whether `pose`'s strokes lie within `[margin, stroke − margin]`.
    pub fn inside(&self, pose: &Pose) -> bool {
        self.strokes(pose)
            .iter()
            .all(|&s| s >= self.low && s <= self.high)
    }

    /// Whether `pose` is surely inside by the Lipschitz bound alone (no inverse kinematics):
    /// what [`Guard::inside`] would say wherever this says yes.
    #[inline]
    fn surely_inside(&self, pose: &Pose) -> bool {
        pose.heave.abs() + self.radius * (pose.roll.abs() + pose.pitch.abs()) <= self.clearance
    }

    /// The reference for `wanted`, given the last one, `previous` (inside, with its
    /// strokes), and the strokes of the one before, `before` (their difference is the
    /// strokes' rate now): `(reference, its strokes, scale)`, `scale` < 1 where the guard
    /// pulled it in or held its rate or acceleration back. `followers` (see
    /// [`SUSTAINED_RATE_SHARE`]) move towards the reference's strokes.
    ///
    /// Each stroke's step is kept within the acceleration band of the last step (wider for a
    /// slow stroke, never narrower than `b`, see [`StrokeAcceleration`]), within the rate
    /// limit, and stoppable: after the step, braking at the acceleration limit stops the
    /// stroke before the margin (`s + Δ²/(2·b) ≤ high`, `b` the change of a step in one
    /// sample at the rate limit's acceleration, and alike below). Braking by `b` from a
    /// stoppable state is stoppable again (`s + Δ + (Δ − b)²/(2b) = s + Δ²/(2b) − b/2`) and
    /// lies in the band, so some step always satisfies all three: the limits can never
    /// contradict each other (feasible by construction). The
    /// step taken is the one of braking, moved as far toward the wanted one as the limits
    /// allow, in stroke space, then turned back into a pose (forward kinematics).
    ///
    /// The followers' bound is a margin that moves: a stroke `room = f + budget − s` behind
    /// it, with the follower `f` moving on by `v` (the sustained step) a sample, may step
    /// `v + stoppable_step(room, b)`, and alike below, which braking by `b` again satisfies
    /// (the argument above, relative to the follower); so it never contradicts the others.
    pub fn apply(
        &self,
        wanted: Pose,
        previous_wanted: &Pose,
        previous: &Pose,
        previous_strokes: &[f64; 3],
        before: &[f64; 3],
        followers: &mut [f64; 3],
    ) -> (Pose, [f64; 3], f64) {
        let (pose, strokes, scale) = self.limited(
            wanted,
            previous_wanted,
            previous,
            previous_strokes,
            before,
            followers,
        );
        let v = self.sustained_step;
        for (follower, s) in followers.iter_mut().zip(&strokes) {
            *follower += (s - *follower).max(-v).min(v);
        }
        (pose, strokes, scale)
    }

    fn limited(
        &self,
        wanted: Pose,
        previous_wanted: &Pose,
        previous: &Pose,
        previous_strokes: &[f64; 3],
        before: &[f64; 3],
        followers: &[f64; 3],
    ) -> (Pose, [f64; 3], f64) {
        let mut scale = self.workspace_scale(&wanted);
        let mut pose = scaled(&wanted, scale);
        let mut strokes = self.strokes(&pose);
        let (b, r) = (self.max_stroke_acceleration_step, self.max_stroke_step);
        // Where the wanted strokes were a sample ago (pulled in alike): the step wanted is
        // theirs since then, plus a correction of what the references lag them (or lead),
        // itself stoppable (at most `stoppable_step` of the lag, so it never overshoots).
        // Without it, a reference held back by the acceleration limit would chase the wanted
        // one bang-bang and oscillate about a constant one forever.
        let wanted_before = self.strokes(&scaled(
            previous_wanted,
            self.workspace_scale(previous_wanted),
        ));
        let desired: [f64; 3] = std::array::from_fn(|i| {
            let lag = previous_strokes[i] - wanted_before[i];
            let correction = -lag.signum() * stoppable_step(lag.abs(), b);
            strokes[i] - wanted_before[i] + correction
        });
        // Whether the desired step is the wanted one (the references follow exactly).
        let mut follows =
            (0..3).all(|i| (previous_strokes[i] + desired[i] - strokes[i]).abs() <= 1e-13);
        let mut brake = [0.0; 3];
        let mut lowest = [0.0; 3];
        let mut highest = [0.0; 3];
        let mut fraction: f64 = 1.0;
        for i in 0..3 {
            let s = previous_strokes[i];
            // max/min, not clamp: limits a decoded state or extreme finite parameters made
            // NaN or infinite must not panic (the result is refused below).
            let rate = (previous_strokes[i] - before[i]).max(-r).min(r);
            brake[i] = rate - rate.signum() * rate.abs().min(b);
            let room_up = stoppable_step(self.high - s, b);
            let room_down = stoppable_step(s - self.low, b);
            // The band a step may take, wider at lower rates; it always holds `brake`.
            let band = self.acceleration_band(rate);
            let (ahead, behind) = (
                followers[i] + LAG_BUDGET - s,
                s - (followers[i] - LAG_BUDGET),
            );
            // The followers' bound never excludes braking: from any state the guard produced
            // at the nominal limits braking satisfies it anyway (the argument above); where it
            // would not (a stroke crossing its follower faster than the follower's step plus
            // a braking step, only at rate limits several times the nominal, or a decoded
            // follower far away), the bound yields to braking rather than make the guard
            // brake blindly below.
            let v = self.sustained_step;
            lowest[i] = (rate - band)
                .max(-r)
                .max(-room_down)
                .max((-v - stoppable_step(behind, b)).min(brake[i]));
            highest[i] = (rate + band)
                .min(r)
                .min(room_up)
                .min((v + stoppable_step(ahead, b)).max(brake[i]));
            if lowest[i] > brake[i] || highest[i] < brake[i] {
                // Only a state that was not stoppable (decoded, or the first samples of a
                // run started at the margin) gets here: brake, within the workspace.
                lowest[i] = brake[i].min((self.high - s).max(0.0));
                lowest[i] = lowest[i].max((self.low - s).min(0.0));
                highest[i] = lowest[i];
                brake[i] = lowest[i];
            }
            let step = desired[i];
            if step > highest[i] {
                fraction = fraction.min((highest[i] - brake[i]) / (step - brake[i]));
            } else if step < lowest[i] {
                fraction = fraction.min((lowest[i] - brake[i]) / (step - brake[i]));
            }
        }
        follows &= fraction >= 1.0;
        if !follows {
            // Rounding must not carry the step past its limit: a hair less than allowed.
            let fraction = (fraction.min(1.0) * (1.0 - 1e-9)).max(0.0);
            let target: [f64; 3] = std::array::from_fn(|i| {
                let step = brake[i] + fraction * (desired[i] - brake[i]);
                previous_strokes[i] + step.max(lowest[i]).min(highest[i])
            });
            if !target.iter().all(|s| s.is_finite()) {
                return (*previous, *previous_strokes, 0.0);
            }
            match forward_kinematics(&self.geometry, &target, previous) {
                Ok(solution) => {
                    pose = solution.pose;
                    strokes = self.strokes(&pose);
                }
                Err(_) => return (*previous, *previous_strokes, 0.0),
            }
            scale = scale.min(fraction).min(1.0 - f64::EPSILON);
        }
        let slack = 1e-12;
        let within_rate = (0..3)
            .all(|i| (strokes[i] - previous_strokes[i]).abs() <= self.max_stroke_step + slack);
        if !within_rate
            || !strokes
                .iter()
                .all(|&s| s >= self.low - slack && s <= self.high + slack)
        {
            return (*previous, *previous_strokes, 0.0);
        }
        (pose, strokes, scale)
    }

    /// The largest change of a stroke's step from one sample to the next at the step `rate`
    /// (m per sample): [`StrokeAcceleration`] in samples, never below the braking one.
    #[inline]
    fn acceleration_band(&self, rate: f64) -> f64 {
        let slow = (1.0 - rate.abs() / self.max_stroke_step).max(0.0);
        self.max_stroke_acceleration_step + self.extra_acceleration_step_at_rest * slow
    }

    /// The factor that brings `wanted` inside (1 when it is well inside).
    fn workspace_scale(&self, wanted: &Pose) -> f64 {
        let beyond_knee = scaled(wanted, 1.0 / self.knee);
        if self.surely_inside(&beyond_knee) || self.inside(&beyond_knee) {
            return 1.0;
        }
        // The boundary along the ray: inside at `inside`, outside at `outside` (times wanted).
        let (mut inside, mut outside) = (0.0, 1.0 / self.knee);
        for _ in 0..BISECTIONS {
            let middle = 0.5 * (inside + outside);
            if self.inside(&scaled(wanted, middle)) {
                inside = middle;
            } else {
                outside = middle;
            }
        }
        // `wanted` lies at `distance` of the way to the boundary (> knee here).
        let distance = 1.0 / inside.max(f64::MIN_POSITIVE);
        let knee = self.knee;
        let pulled = knee + (1.0 - knee) * libm::tanh((distance - knee) / (1.0 - knee));
        let mut scale = pulled / distance;
        // A ray that leaves and re-enters the workspace (not seen for this mechanism) could
        // put the pulled point outside: shrink until it is in.
        for _ in 0..64 {
            if self.inside(&scaled(wanted, scale)) {
                return scale;
            }
            scale *= 0.9;
        }
        0.0
    }
}

/// The longest step (m per sample) after which a stroke `room` from its margin can still
/// stop there braking by `b` per sample: the root of `Δ + Δ²/(2b) = room` (`room` itself
/// when there is none, which moves back in).
fn stoppable_step(room: f64, b: f64) -> f64 {
    if room <= 0.0 {
        room
    } else {
        b * ((1.0 + 2.0 * room / b).sqrt() - 1.0)
    }
}

fn scaled(pose: &Pose, factor: f64) -> Pose {
    Pose::new(pose.roll * factor, pose.pitch * factor, pose.heave * factor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::GeometryParams;
    use crate::test_numbers::Numbers;

    /// The guard of the nominal geometry with a 10 mm margin and the washout's knee, for a
    /// platform whose strokes may move at `rate`, at one reference every `period` s.
    fn nominal_guard(rate: f64, period: f64) -> Guard {
        Guard::new(
            GeometryParams::nominal().build().unwrap(),
            0.01,
            rate,
            STROKE_ACCELERATION,
            period,
            0.7,
        )
    }

    /// The bound never calls a pose inside that is not: it may only skip the exact check.
    #[test]
    fn the_lipschitz_bound_is_conservative() {
        let guard = nominal_guard(1.0, 1e-3);
        let mut numbers = Numbers(0xb0);
        let mut surely = 0;
        for _ in 0..200_000 {
            let pose = Pose::new(
                numbers.range(-0.5, 0.5),
                numbers.range(-0.5, 0.5),
                numbers.range(-0.3, 0.3),
            );
            if guard.surely_inside(&pose) {
                surely += 1;
                assert!(guard.inside(&pose), "{pose:?}");
            }
        }
        assert!(
            surely > 1000,
            "the bound is too weak to be of use: {surely}"
        );
    }

    /// Wanted poses that jump anywhere (far outside too) every sample: every reference is
    /// inside the guard's margin, its strokes' rates within the rate limit, their changes
    /// within the acceleration limit, and the strokes can always still stop before the
    /// margin and stay within the followers' budget (each assertion would fail if the limits
    /// ever contradicted each other, for the guard would then hold the last reference, a
    /// step in rate).
    #[test]
    fn references_keep_rate_acceleration_and_stoppability_whatever_is_wanted() {
        random_wanted(0.48, 1e-3, true);
    }

    /// The same at a rate limit ten times the nominal and ten times the period (within the
    /// parameters' ranges): there the followers' bound may yield to braking (see
    /// [`Guard::apply`]), but never makes the guard contradict its other limits.
    #[test]
    fn at_extreme_rates_the_followers_never_contradict_the_other_limits() {
        random_wanted(4.8, 1e-2, false);
    }

    /// [`references_keep_rate_acceleration_and_stoppability_whatever_is_wanted`] at the rate
    /// limit `rate` and the period `period`; `within_budget`: whether to assert the followers'
    /// budget too.
    fn random_wanted(rate: f64, period: f64, within_budget: bool) {
        let guard = nominal_guard(rate, period);
        let (step, change) = (
            TRACKING_RATE_SHARE * rate * period,
            STROKE_ACCELERATION.at_rate_limit * period * period,
        );
        let change_at_rest = STROKE_ACCELERATION.at_rest * period * period;
        let mut numbers = Numbers(0x5afe);
        let mut last = Pose::HOME;
        let mut strokes = guard.strokes(&last);
        let mut before = strokes;
        let mut wanted = Pose::HOME;
        let mut last_wanted = Pose::HOME;
        let mut followers = strokes;
        let sustained = SUSTAINED_RATE_SHARE * rate * TRACKING_RATE_SHARE * period;
        let mut limited = 0;
        let mut faster = 0;
        for k in 0..200_000 {
            if k % 400 == 0 {
                wanted = Pose::new(
                    numbers.range(-0.6, 0.6),
                    numbers.range(-0.6, 0.6),
                    numbers.range(-0.4, 0.4),
                );
            }
            let noisy = Pose::new(
                wanted.roll + numbers.range(-0.02, 0.02),
                wanted.pitch + numbers.range(-0.02, 0.02),
                wanted.heave + numbers.range(-0.01, 0.01),
            );
            let followed = followers;
            let (pose, now, scale) = guard.apply(
                noisy,
                &last_wanted,
                &last,
                &strokes,
                &before,
                &mut followers,
            );
            last_wanted = noisy;
            assert_eq!(now, guard.strokes(&pose));
            assert!(guard.inside(&pose), "{k}: {pose:?}");
            if scale < 1.0 {
                limited += 1;
            }
            for i in 0..3 {
                let (v, v_before) = (now[i] - strokes[i], strokes[i] - before[i]);
                assert!(v.abs() <= step * (1.0 + 1e-6), "{k}: rate {}", v / period);
                // The acceleration allowed falls linearly from rest to the rate limit.
                let slow = (1.0 - v_before.abs() / step).max(0.0);
                let allowed = change + (change_at_rest - change) * slow;
                assert!(
                    (v - v_before).abs() <= allowed * (1.0 + 1e-6) + 1e-15,
                    "{k}: acceleration {} at rate {}",
                    (v - v_before) / (period * period),
                    v_before / period
                );
                if (v - v_before).abs() > change * (1.0 + 1e-6) {
                    faster += 1;
                }
                // The follower moved towards the reference by the sustained step at most,
                // and the reference is within the budget of it (reached in the next test:
                // here the noise keeps the references slow).
                let moved = followers[i] - followed[i];
                assert!(
                    moved.abs() <= sustained * (1.0 + 1e-9),
                    "{k}: follower {moved}"
                );
                assert!(
                    !within_budget || (now[i] - followers[i]).abs() <= LAG_BUDGET + 1e-12,
                    "{k}: leg {i} {} from its follower",
                    now[i] - followers[i]
                );

                let braking = v * v / (2.0 * change);
                // Stopping takes `braking` further the way the stroke moves.
                assert!(
                    if v > 0.0 {
                        now[i] + braking <= guard.high + 1e-9
                    } else {
                        now[i] - braking >= guard.low - 1e-9
                    },
                    "{k}: leg {i} at {} moving {} cannot stop",
                    now[i],
                    v / period
                );
            }
            (before, strokes, last) = (strokes, now, pose);
        }
        // The test drives the limits: most samples are limited, and some use the room the
        // band gives slow strokes.
        assert!(limited > 100_000, "{limited}");
        assert!(faster > 1000, "{faster}");
    }

    /// Wanted poses far outside, above and below by turns, each for a second: the
    /// references run at the full rate limit for a burst, then no faster than the
    /// followers, and never more than the budget from them (the rate limit alone would
    /// leave them 50 mm ahead after a second).
    #[test]
    fn references_use_the_full_rate_in_bursts_only() {
        let (rate, period) = (0.48, 1e-3);
        let guard = nominal_guard(rate, period);
        let (full, sustained) = (
            TRACKING_RATE_SHARE * rate * period,
            SUSTAINED_RATE_SHARE * TRACKING_RATE_SHARE * rate * period,
        );
        let mut last = Pose::HOME;
        let mut strokes = guard.strokes(&last);
        let mut before = strokes;
        let mut followers = strokes;
        let mut last_wanted = Pose::HOME;
        let (mut fastest, mut widest, mut sustained_long) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..8_000 {
            let heave = if (k / 1000) % 2 == 0 { 0.5 } else { -0.5 };
            let wanted = Pose::new(0.0, 0.0, heave);
            let (pose, now, _) = guard.apply(
                wanted,
                &last_wanted,
                &last,
                &strokes,
                &before,
                &mut followers,
            );
            last_wanted = wanted;
            for i in 0..3 {
                let step = (now[i] - strokes[i]).abs();
                let gap = (now[i] - followers[i]).abs();
                assert!(gap <= LAG_BUDGET + 1e-12, "{k}: leg {i} {gap} ahead");
                fastest = fastest.max(step);
                widest = widest.max(gap);
                // 0.4 s into a second the burst is over.
                if k % 1000 > 400 && k % 1000 < 900 {
                    sustained_long = sustained_long.max(step);
                }
            }
            (before, strokes, last) = (strokes, now, pose);
        }
        assert!(fastest > 0.99 * full, "{} m/s", fastest / period);
        assert!(widest > 0.9 * LAG_BUDGET, "{widest} m");
        assert!(
            sustained_long <= sustained * (1.0 + 1e-6),
            "{} m/s after the burst",
            sustained_long / period
        );
    }
}
