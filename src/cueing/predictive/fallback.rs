//! What the planner does when the solver gives no plan: first the previous plan, shifted
//! (it was feasible, and it ends at rest inside the workspace: the program's terminal rows),
//! then, once it has run out, a return home from rest that is feasible by construction.
//!
//! The return home moves along the straight line from the pose it starts at to home,
//! `pose(t) = from · (1 − σ(t/T))` with the smooth step `σ(s) = 3s² − 2s³`. Home is inside and
//! the workspace is star-shaped about home along such rays (the guard relies on the same), so
//! every pose on the way is inside; the strokes' rates are at most `1.5 · Δs / T` for the
//! largest stroke change `Δs`, and `T` is chosen to keep that within the rate limit.

use serde::{Deserialize, Serialize};

use crate::kinematics::Pose;

/// The shortest return home, s: slow enough to be barely felt.
pub const SHORTEST_RETURN: f64 = 2.0;

/// A return home in progress.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReturnHome {
    from: Pose,
    duration: f64,
    elapsed: f64,
}

impl ReturnHome {
    /// From `from` (at rest, with the largest stroke change to home `stroke_change`, m) with
    /// stroke rates within `rate_limit` m/s.
    pub fn new(from: Pose, stroke_change: f64, rate_limit: f64) -> Self {
        let duration = (1.5 * stroke_change / rate_limit).max(SHORTEST_RETURN);
        ReturnHome {
            from,
            duration: if duration.is_finite() {
                duration
            } else {
                SHORTEST_RETURN
            },
            elapsed: 0.0,
        }
    }

    /// The pose `period` s later, its rate and its acceleration (for the model), and whether
    /// it is home.
    pub fn step(&mut self, period: f64) -> (Pose, [f64; 3], [f64; 3], bool) {
        self.elapsed = (self.elapsed + period).min(self.duration);
        let s = self.elapsed / self.duration;
        let shape = 1.0 - s * s * (3.0 - 2.0 * s);
        let rate = -6.0 * s * (1.0 - s) / self.duration;
        let acceleration = -6.0 * (1.0 - 2.0 * s) / (self.duration * self.duration);
        let f = &self.from;
        let of = |x: f64| [f.pitch * x, f.roll * x, f.heave * x];
        (
            Pose::new(f.roll * shape, f.pitch * shape, f.heave * shape),
            of(rate),
            of(acceleration),
            self.elapsed >= self.duration,
        )
    }

    pub fn is_finite(&self) -> bool {
        [
            self.from.roll,
            self.from.pitch,
            self.from.heave,
            self.duration,
            self.elapsed,
        ]
        .iter()
        .all(|x| x.is_finite())
            && self.duration > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_return_home_ends_home_at_rest_within_the_rate() {
        let from = Pose::new(0.1, -0.2, 0.05);
        let mut back = ReturnHome::new(from, 0.2, 0.4);
        let mut last = from;
        let mut done = false;
        let mut steps = 0;
        while !done {
            let (pose, rate, _, finished) = back.step(1e-3);
            // Along the ray: the pose stays a fraction of `from`, decreasing.
            let fraction = pose.pitch / from.pitch;
            assert!((0.0..=1.0).contains(&fraction));
            assert!((pose.roll - from.roll * fraction).abs() < 1e-15);
            assert!(pose.pitch.abs() <= last.pitch.abs());
            // The largest stroke change moves at most at the rate limit.
            assert!(0.2 * (rate[0] / from.pitch).abs() <= 0.4 + 1e-12);
            last = pose;
            done = finished;
            steps += 1;
        }
        assert_eq!(last, Pose::new(0.0, 0.0, 0.0));
        assert!(steps as f64 * 1e-3 >= SHORTEST_RETURN - 1e-9);
    }
}
