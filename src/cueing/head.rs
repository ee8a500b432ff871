//! The specific force and angular velocity at the driver's head that a platform pose
//! history gives: what the driver of the simulator feels, in the vehicle axes of SPEC §9,
//! for the washout's diagnostics and for the evaluation of a run.

use serde::{Deserialize, Serialize};

#[cfg(test)]
use super::params::G;
use super::washout::VehicleCues;
use crate::kinematics::{sin_cos, Pose};

/// Finite differences of the poses one sample apart: rates backward, accelerations from
/// the last three.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadKinematics {
    period: f64,
    /// The head above the platform centre along z', m.
    head_height: f64,
    /// The gravity in the specific force, m/s².
    gravity: f64,
    /// The last two poses.
    poses: [Pose; 2],
}

impl HeadKinematics {
    /// At rest at `pose`.
    pub fn at_rest(pose: Pose, period: f64, head_height: f64, gravity: f64) -> Self {
        HeadKinematics {
            period,
            head_height,
            gravity,
            poses: [pose; 2],
        }
    }

    /// Whether this history is one a washout with `period`, `head_height` and `gravity`
    /// can hold (for a decoded state): its own constants, and poses and rates a platform can
    /// have, so that no cue can overflow.
    pub fn is_plausible(&self, period: f64, head_height: f64, gravity: f64) -> bool {
        let pose_ok = |p: &Pose| {
            p.roll.abs() <= std::f64::consts::PI
                && p.pitch.abs() <= std::f64::consts::PI
                && p.heave.abs() <= 10.0
        };
        self.period == period
            && self.head_height == head_height
            && self.gravity == gravity
            && self.poses.iter().all(pose_ok)
    }

    /// The cues at `pose`, one period after the last, which it then remembers.
    pub fn next(&mut self, pose: &Pose) -> VehicleCues {
        let cues = self.cues_at(pose);
        self.push(*pose);
        cues
    }

    /// The last pose remembered.
    #[inline]
    pub fn last(&self) -> Pose {
        self.poses[0]
    }

    /// Remembers `pose` as the last.
    #[inline]
    pub fn push(&mut self, pose: Pose) {
        self.poses = [pose, self.poses[0]];
    }

    /// The cues at `pose`, one period after the last, without remembering it: what a
    /// model computes only when they are read.
    pub fn cues_at(&self, pose: &Pose) -> VehicleCues {
        let t = self.period;
        let [last, before] = self.poses;
        let heave_acceleration = (pose.heave - 2.0 * last.heave + before.heave) / (t * t);
        let (sin_roll, cos_roll) = sin_cos(pose.roll);
        let (sin_pitch, cos_pitch) = sin_cos(pose.pitch);
        let omega = body_rates(pose, &last, t);
        let omega_before = body_rates(&last, &before, t);
        let alpha: [f64; 3] = std::array::from_fn(|i| (omega[i] - omega_before[i]) / t);
        // Rᵀ·(0, 0, ḧ + g): gravity and heave in body axes.
        let up = heave_acceleration + self.gravity;
        let vertical = [
            -sin_pitch * up,
            cos_pitch * sin_roll * up,
            cos_pitch * cos_roll * up,
        ];
        // The head at r = (0, 0, h): α × r + ω × (ω × r).
        let r = self.head_height;
        let squared = omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2];
        let relative = [
            alpha[1] * r + omega[0] * omega[2] * r,
            -alpha[0] * r + omega[1] * omega[2] * r,
            omega[2] * omega[2] * r - squared * r,
        ];
        let f: [f64; 3] = std::array::from_fn(|i| vertical[i] + relative[i]);
        // Platform axes (x backwards, y right) to vehicle axes (x forward, y left).
        VehicleCues {
            specific_force: [-f[0], -f[1], f[2]],
            angular_velocity: [-omega[0], -omega[1], omega[2]],
        }
    }
}

/// Body rates of `R = R_y(pitch)·R_x(roll)` (SPEC §2) from `before` to `pose` in `t` s.
fn body_rates(pose: &Pose, before: &Pose, t: f64) -> [f64; 3] {
    let roll_rate = (pose.roll - before.roll) / t;
    let pitch_rate = (pose.pitch - before.pitch) / t;
    let (sin_roll, cos_roll) = sin_cos(pose.roll);
    [roll_rate, pitch_rate * cos_roll, -pitch_rate * sin_roll]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_platform_at_rest_gives_the_cues_of_a_vehicle_at_rest() {
        let mut head = HeadKinematics::at_rest(Pose::HOME, 1e-3, 0.6, G);
        let cues = head.next(&Pose::HOME);
        assert_eq!(cues, VehicleCues::REST);
    }

    #[test]
    fn a_held_tilt_gives_the_specific_force_of_gravity_through_it() {
        // Platform pitch −5° (front down, SPEC §2 x backwards): in vehicle axes the nose is
        // down, the driver is pushed forward: f_x = −g sin 5° (braking).
        let pose = Pose::new(0.0, -5f64.to_radians(), 0.0);
        let mut head = HeadKinematics::at_rest(pose, 1e-3, 0.6, G);
        let cues = head.next(&pose);
        let expected = -G * 5f64.to_radians().sin();
        assert!(
            (cues.specific_force[0] - expected).abs() < 1e-12,
            "{cues:?}"
        );
        assert!(cues.specific_force[1].abs() < 1e-12);
        // Platform roll −3° (about x backwards: its right side down): f_y > 0 in vehicle
        // axes, the specific force of a left turn.
        let pose = Pose::new(-3f64.to_radians(), 0.0, 0.0);
        let mut head = HeadKinematics::at_rest(pose, 1e-3, 0.6, G);
        let cues = head.next(&pose);
        assert!((cues.specific_force[1] - G * 3f64.to_radians().sin()).abs() < 1e-12);
    }

    #[test]
    fn heave_acceleration_and_rates_come_through() {
        let t = 1e-3;
        let mut head = HeadKinematics::at_rest(Pose::HOME, t, 0.0, G);
        // h = a t²/2 with a = 2 m/s²: the second difference is exact.
        let mut cues = VehicleCues::REST;
        for k in 1..=10 {
            let time = k as f64 * t;
            cues = head.next(&Pose::new(0.0, 0.0, 0.5 * 2.0 * time * time));
        }
        assert!(
            (cues.specific_force[2] - (G + 2.0)).abs() < 1e-6,
            "{cues:?}"
        );
        let mut head = HeadKinematics::at_rest(Pose::HOME, t, 0.0, G);
        for k in 1..=10 {
            cues = head.next(&Pose::new(0.01 * k as f64 * t, 0.0, 0.0));
        }
        // Platform roll rate +0.01 rad/s is a vehicle roll rate of −0.01.
        assert!((cues.angular_velocity[0] + 0.01).abs() < 1e-12, "{cues:?}");
    }
}
