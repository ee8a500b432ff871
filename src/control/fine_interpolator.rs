//! Fine interpolation of a value that changes once per interval of several inner samples: a
//! reference a master holds over a communication step, the task integrator's correction
//! held over a task period.

use serde::{Deserialize, Serialize};

use crate::kinematics::Pose;

/// A value moved from the one held over the last interval to the one held over this
/// interval across this interval's inner samples (`cascade_ff`'s reference over a
/// communication step, its task correction over a task period).
///
/// Why: a master at 10 ms gives the controller a new reference every ten inner samples; fed
/// as it is held, the followed reference would stand still for nine samples and jump at the
/// tenth, and the reference models would ask the valves for a pulse train instead of a
/// speed. Motion controllers that take coarse set-points from a slower planner interpolate
/// them at the servo period ("fine interpolation"); so does this one, linearly, at the cost
/// of one communication step of delay: over a step of `N` samples the reference reaches the
/// held value at the step's last sample. With one sample a step (the two-FMU loop at 1 ms)
/// it is the held reference itself, exactly. No derivative of the held reference is taken:
/// the speed and acceleration the valves get come from the shapers and the reference models.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FineInterpolator {
    /// The reference reached at the end of the last step; `None` before the first sample.
    from: Option<[f64; 3]>,
    /// The current step's samples, and how many of them have run.
    samples: u64,
    taken: u64,
}

impl FineInterpolator {
    /// A new interval (communication step, task period) of `samples` inner samples (0 for
    /// one with none).
    #[inline]
    pub fn begin(&mut self, samples: u64) {
        // An interval with no sample changes nothing: the last one has ended (all its
        // samples ran), so its end value is already where the next one starts from.
        if samples > 0 {
            self.taken = 0;
            self.samples = samples;
        }
    }

    /// The value for the next sample of the interval, with `held` held over it: the last
    /// interval's value moved `k/N` of the way to `held` at the interval's `k`-th of `N`
    /// samples, `held` itself from the `N`-th on (and for a non-finite `held`, which the
    /// controller then refuses).
    #[inline]
    pub fn next(&mut self, held: &Pose) -> Pose {
        if self.samples <= 1 {
            // One sample an interval (the common step): the held value itself.
            self.from = Some(held.to_array());
            return *held;
        }
        let held_values = held.to_array();
        let from = *self.from.get_or_insert(held_values);
        self.taken += 1;
        if self.taken >= self.samples || !held.is_finite() {
            self.from = Some(held_values);
            return *held;
        }
        let fraction = self.taken as f64 / self.samples as f64;
        Pose::from_array(std::array::from_fn(|i| {
            from[i] + (held_values[i] - from[i]) * fraction
        }))
    }

    /// Whether the state is finite (a deserialized one may not be).
    pub fn is_finite(&self) -> bool {
        self.from.is_none_or(|f| f.iter().all(|x| x.is_finite())) && self.taken <= self.samples
    }
}

/// The task integrator's correction as `cascade_ff` applies it: moved to each new value in
/// equal increments across the task period that follows it, reaching it exactly at the
/// period's last sample (the [`FineInterpolator`]'s ramp, by increments: three additions a
/// sample, on the hot path of every sample).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CorrectionRamp {
    pub(super) applied: [f64; 3],
    increment: [f64; 3],
    /// Samples left until the target is reached.
    remaining: u64,
}

impl CorrectionRamp {
    /// Moves from the value applied now to `target` over the next `samples` samples.
    #[inline]
    pub fn begin(&mut self, target: [f64; 3], samples: u64) {
        let n = samples.max(1) as f64;
        self.increment = std::array::from_fn(|i| (target[i] - self.applied[i]) / n);
        self.remaining = samples.max(1);
    }

    /// The value applied at the next sample, towards `target` (the one given to `begin`;
    /// the task integrator's state, which does not change within a task period).
    #[inline]
    pub fn next(&mut self, target: &[f64; 3]) -> [f64; 3] {
        if self.remaining > 1 {
            for (a, d) in self.applied.iter_mut().zip(self.increment) {
                *a += d;
            }
            self.remaining -= 1;
        } else {
            self.applied = *target;
            self.remaining = 0;
        }
        self.applied
    }

    /// Whether the state is finite (a deserialized one may not be).
    pub fn is_finite(&self) -> bool {
        self.applied
            .iter()
            .chain(&self.increment)
            .all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sample_a_step_is_the_held_reference_itself() {
        let mut hold = FineInterpolator::default();
        for k in 0..50 {
            let held = Pose::new(0.01 * k as f64, -0.3 / (k + 1) as f64, 1e-3 * k as f64);
            hold.begin(1);
            assert_eq!(hold.next(&held), held);
        }
    }

    #[test]
    fn a_held_step_is_ramped_over_its_samples_and_reached_at_the_last() {
        let mut hold = FineInterpolator::default();
        hold.begin(10);
        let first = Pose::new(0.0, 0.0, 0.01);
        for _ in 0..10 {
            assert_eq!(
                hold.next(&first),
                first,
                "the first step starts at its reference"
            );
        }
        hold.begin(10);
        let second = Pose::new(0.0, 0.0, 0.02);
        let heaves: Vec<f64> = (0..10).map(|_| hold.next(&second).heave).collect();
        for (j, h) in heaves.iter().enumerate() {
            let expected = 0.01 + 0.01 * (j + 1) as f64 / 10.0;
            assert!(
                (h - expected).abs() < 1e-15,
                "sample {j}: {h} against {expected}"
            );
        }
        assert_eq!(heaves[9], 0.02);
    }

    #[test]
    fn the_correction_reaches_each_new_value_at_the_periods_last_sample() {
        let mut ramp = CorrectionRamp::default();
        ramp.begin([0.0, 0.3, -0.6], 3);
        let applied: Vec<[f64; 3]> = (0..4).map(|_| ramp.next(&[0.0, 0.3, -0.6])).collect();
        let near = |a: [f64; 3], b: [f64; 3]| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-15);
        assert!(near(applied[0], [0.0, 0.1, -0.2]), "{:?}", applied[0]);
        assert!(near(applied[1], [0.0, 0.2, -0.4]), "{:?}", applied[1]);
        assert_eq!(applied[2], [0.0, 0.3, -0.6]);
        assert_eq!(applied[3], [0.0, 0.3, -0.6], "held after the period");
    }
}
