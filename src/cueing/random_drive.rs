//! A seeded random drive: the vehicle cues a test of "safe under anything" feeds the cueing
//! chain (issue 22, item 4), and the drive its real-time benchmark measures (item 5).
//!
//! The cues are steps with noise: every channel jumps to a new uniform value (specific force
//! `f_x`, `f_y` within ±8 m/s², `f_z` within `g ± 4` m/s², angular velocities within ±60°/s)
//! and holds it for a uniform 0.05–2 s, so the drive has both the abrupt changes a washout
//! finds hardest and holds long enough to be tilted for; on every sample a uniform noise
//! (±0.3 m/s², ±2°/s) is added, as a recorded drive's sensor noise would be. The cues reach
//! beyond what any manoeuvre of the library asks, on purpose: the workspace must hold anyway.
//!
//! Deterministic from its seed (xorshift64, seeded through splitmix64 so that every seed,
//! 0 included, gives a full-period stream): the same seed is the same drive on every run and
//! platform (only sums and products of exactly representable numbers).

use super::evaluation::Manoeuvre;
use super::washout::VehicleCues;

/// The largest specific force (horizontal, m/s²), vertical deviation from g (m/s²) and
/// angular velocity (rad/s) of a step.
pub const FORCE_RANGE: f64 = 8.0;
pub const VERTICAL_RANGE: f64 = 4.0;
pub const RATE_RANGE: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// How long a step holds, s.
pub const HOLD_RANGE: (f64, f64) = (0.05, 2.0);
/// The noise on every sample: specific force (m/s²) and angular velocity (rad/s).
pub const FORCE_NOISE: f64 = 0.3;
pub const RATE_NOISE: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// The drive's state: its random stream, the step in force and how long it still holds.
#[derive(Clone, Debug)]
pub struct RandomDrive {
    stream: u64,
    gravity: f64,
    step: VehicleCues,
    remaining: f64,
}

impl RandomDrive {
    /// The drive of `seed` for a vehicle model with gravity `gravity` (m/s²).
    pub fn new(seed: u64, gravity: f64) -> Self {
        // splitmix64 of the seed: a nonzero, well-mixed xorshift state for every seed.
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        RandomDrive {
            stream: if z == 0 { 0x22 } else { z },
            gravity,
            step: VehicleCues {
                specific_force: [0.0, 0.0, gravity],
                angular_velocity: [0.0; 3],
            },
            remaining: 0.0,
        }
    }

    fn unit(&mut self) -> f64 {
        self.stream ^= self.stream << 13;
        self.stream ^= self.stream >> 7;
        self.stream ^= self.stream << 17;
        (self.stream >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[-half, half)`.
    fn symmetric(&mut self, half: f64) -> f64 {
        half * (2.0 * self.unit() - 1.0)
    }

    /// The cues of the next sample, `period` s after the last (the first is the first
    /// sample's): a new step when the last has held its time, plus the noise.
    pub fn next_cues(&mut self, period: f64) -> VehicleCues {
        if self.remaining <= 0.0 {
            let (shortest, longest) = HOLD_RANGE;
            self.remaining = shortest + (longest - shortest) * self.unit();
            self.step = VehicleCues {
                specific_force: [
                    self.symmetric(FORCE_RANGE),
                    self.symmetric(FORCE_RANGE),
                    self.gravity + self.symmetric(VERTICAL_RANGE),
                ],
                angular_velocity: [
                    self.symmetric(RATE_RANGE),
                    self.symmetric(RATE_RANGE),
                    self.symmetric(RATE_RANGE),
                ],
            };
        }
        self.remaining -= period;
        let mut cues = self.step;
        for f in &mut cues.specific_force {
            *f += self.symmetric(FORCE_NOISE);
        }
        for w in &mut cues.angular_velocity {
            *w += self.symmetric(RATE_NOISE);
        }
        cues
    }
}

/// The drive of `seed` as a recorded manoeuvre: `duration` s of samples every `period` s
/// (named `random_drive_SEED`).
pub fn random_manoeuvre(seed: u64, duration: f64, period: f64, gravity: f64) -> Manoeuvre {
    let mut drive = RandomDrive::new(seed, gravity);
    let samples = (duration / period).round().max(0.0) as u64;
    Manoeuvre {
        name: format!("random_drive_{seed}"),
        samples: (0..=samples)
            .map(|k| (k as f64 * period, drive.next_cues(period)))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seed_is_one_drive_and_the_cues_stay_in_their_ranges() {
        let a = random_manoeuvre(7, 120.0, 1e-3, 9.81);
        assert_eq!(a, random_manoeuvre(7, 120.0, 1e-3, 9.81));
        assert_ne!(a.samples, random_manoeuvre(8, 120.0, 1e-3, 9.81).samples);
        assert_eq!(a.samples.len(), 120_001);
        assert!((a.duration() - 120.0).abs() < 1e-9);
        let (mut steps, mut largest) = (0, [0.0f64; 3]);
        let mut last = a.samples[0].1;
        for (_, c) in &a.samples {
            let f = c.specific_force;
            assert!(f[0].abs() <= FORCE_RANGE + FORCE_NOISE);
            assert!((f[2] - 9.81).abs() <= VERTICAL_RANGE + FORCE_NOISE);
            assert!(c
                .angular_velocity
                .iter()
                .all(|w| w.abs() <= RATE_RANGE + RATE_NOISE));
            // A step: a change beyond what the noise alone can give.
            if (f[0] - last.specific_force[0]).abs() > 2.0 * FORCE_NOISE {
                steps += 1;
            }
            largest[0] = largest[0].max(f[0].abs());
            largest[1] = largest[1].max((f[2] - 9.81).abs());
            largest[2] = largest[2].max(c.angular_velocity[1].abs());
            last = *c;
        }
        // 120 s of holds of 1 s on average: about 120 steps, most beyond the noise.
        assert!((60..=200).contains(&steps), "{steps}");
        // The ranges are used, not just allowed.
        assert!(largest[0] > 0.95 * FORCE_RANGE, "{largest:?}");
        assert!(largest[1] > 0.95 * VERTICAL_RANGE, "{largest:?}");
        assert!(largest[2] > 0.95 * RATE_RANGE, "{largest:?}");
    }
}
