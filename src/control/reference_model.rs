//! The reference model every leg follows in `cascade_ff`, and the feedforward that makes it.
//!
//! Why: leg 1's actuator (4) and legs 2, 3's (5) answer the same valve command very
//! differently (b0 = 246 against 2008, resonances 15.9 against 36.7 rad/s), so a feedforward
//! of the set-point speed alone leaves each leg its own lag, and a reference on one task axis
//! moves the others (a 30 mm heave bump pitched the platform by 2.2°). Here each leg's
//! set-point first passes through one common model `M(s) = ω³/(s + ω)³`; the valve command
//! is the actuator's exact inverse applied to the model's output,
//! `u_ff = (m·r⃛ + c1·r̈ + c0·ṙ)/b0`, and the joint controller closes on the model's output
//! `r`, not on the raw set-point. Where the actuator is its linear model, every leg then
//! moves as `M` drives it, so the legs stay in the proportions the inverse kinematics gives
//! them and the feedback only corrects what the model leaves (the kinematic mismatch, the
//! plant's nonlinearity, noise). `M` has relative degree 3, that of the actuator, so the
//! inverse needs no derivative of the set-point itself: `ṙ`, `r̈`, `r⃛` are states of the
//! model.

use serde::{Deserialize, Serialize};

/// One leg's reference model: its position `r`, speed `ṙ` and acceleration `r̈`, moved by
/// a jerk held over each sample (m, m/s, m/s²).
///
/// Why a held jerk: the actuator is driven by a valve command held over each sample, and
/// with a held command its jerk is (nearly) constant over the sample too. A model whose
/// jerk varied inside a sample (a continuous `ω³/(s + ω)³` fed a set-point held over the
/// sample: its jerk jumps by `ω³·Δq_ref` at each sample and decays within it) could not be
/// followed by any held command, and measured at 400 rad/s its speed was followed with a 15 %
/// error. The jerk is a discrete state feedback towards the set-point that puts the three
/// poles of the model at `e^{−ωT}`, the sampled poles of `ω³/(s + ω)³`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReferenceModel {
    position: f64,
    speed: f64,
    acceleration: f64,
}

/// The model shared by the three legs: the sample period and the jerk's feedback gains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReferenceModelCoefficients {
    period: f64,
    /// `j = −(k[0]·(r − q_ref) + k[1]·ṙ + k[2]·r̈)`.
    k: [f64; 3],
    /// `T/2`, `T²/2`, `T²/6`, `T³/6`: the held jerk's polynomials over a sample.
    half_period: f64,
    half_period_squared: f64,
    sixth_period_squared: f64,
    sixth_period_cubed: f64,
}

impl ReferenceModelCoefficients {
    /// Whether the gains are usable: finite and positive (they are for any bandwidth and
    /// period the parameters accept, unless the period is so small that `[B AB A²B]`
    /// cannot be inverted in floating point).
    pub fn is_usable(&self) -> bool {
        self.k.iter().all(|k| k.is_finite() && *k > 0.0)
    }

    /// The model of bandwidth `omega` (rad/s) sampled every `period` s; both validated > 0.
    ///
    /// The gains by Ackermann's formula for the sampled triple integrator
    /// `x' = A x + B j`, `A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]]`, `B = [T³/6, T²/2, T]`,
    /// with the characteristic polynomial `(z − p)³`, `p = e^{−ωT}`:
    /// `K = [0 0 1] [B AB A²B]⁻¹ (A − pI)³`.
    pub fn new(omega: f64, period: f64) -> Self {
        use nalgebra::{Matrix3, RowVector3, Vector3};
        let t = period;
        let a = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
        let b = Vector3::new(t * t * t / 6.0, 0.5 * t * t, t);
        let controllability = Matrix3::from_columns(&[b, a * b, a * a * b]);
        let p = libm::exp(-omega * period);
        let shifted = a - Matrix3::identity() * p;
        let k = controllability
            .try_inverse()
            .map(|inverse| RowVector3::new(0.0, 0.0, 1.0) * inverse * shifted * shifted * shifted)
            .map_or([0.0; 3], |k| [k[0], k[1], k[2]]);
        Self {
            period,
            k,
            half_period: 0.5 * t,
            half_period_squared: 0.5 * t * t,
            sixth_period_squared: t * t / 6.0,
            sixth_period_cubed: t * t * t / 6.0,
        }
    }
}

/// What the model gives a leg over one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSample {
    /// The model's output at the sample instant, the stroke the joint controller closes on, m.
    pub position: f64,
    /// The valve command that moves the actuator model as the model moves over the coming
    /// sample (the average over the sample of the actuator's inverse along it), V.
    pub feedforward: f64,
}

/// The actuator model the feedforward inverts, per leg: `u = jerk·r⃛ + acceleration·r̈ +
/// velocity·ṙ`, i.e. `m/b0`, `c1/b0`, `c0/b0` of `b0/m / (s (s² + c1/m s + c0/m))`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InverseGains {
    pub jerk: f64,
    pub acceleration: f64,
    pub velocity: f64,
}

impl ReferenceModel {
    /// A model at rest at `position` (the first set-point: bumpless).
    pub fn at_rest(position: f64) -> Self {
        Self {
            position,
            speed: 0.0,
            acceleration: 0.0,
        }
    }

    /// The model's output, m.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// Its speed `ṙ`, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Its acceleration `r̈`, m/s².
    pub fn acceleration(&self) -> f64 {
        self.acceleration
    }

    /// Whether every state is finite (a deserialized one may not be).
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.speed.is_finite() && self.acceleration.is_finite()
    }

    /// One sample towards the set-point `target`: returns the output at the sample's start
    /// and the feedforward over the sample, and moves to the sample's end.
    ///
    /// With the jerk `j` held, `ṙ` and `r̈` are polynomials in time over the sample; the
    /// feedforward is the inverse's exact average over it,
    /// `jerk·j + acceleration·(r̈ + jT/2) + velocity·(ṙ + r̈T/2 + jT²/6)`.
    #[inline]
    pub fn advance(
        &mut self,
        target: f64,
        c: &ReferenceModelCoefficients,
        gains: &InverseGains,
    ) -> ModelSample {
        let t = c.period;
        let (r, v, a) = (self.position, self.speed, self.acceleration);
        let jerk = -(c.k[0] * (r - target) + c.k[1] * v + c.k[2] * a);
        let mean_acceleration = a + c.half_period * jerk;
        let mean_speed = v + c.half_period * a + c.sixth_period_squared * jerk;
        self.position = r + t * v + c.half_period_squared * a + c.sixth_period_cubed * jerk;
        self.speed = v + t * a + c.half_period_squared * jerk;
        self.acceleration = a + t * jerk;
        ModelSample {
            position: r,
            feedforward: gains.jerk * jerk
                + gains.acceleration * mean_acceleration
                + gains.velocity * mean_speed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1e-3;
    const GAINS: InverseGains = InverseGains {
        jerk: 1.0 / 246.0,
        acceleration: 7.73 / 246.0,
        velocity: 253.0 / 246.0,
    };

    #[test]
    fn a_step_is_followed_without_overshoot_and_settles_on_the_target() {
        let c = ReferenceModelCoefficients::new(400.0, T);
        let mut m = ReferenceModel::at_rest(0.25);
        let mut peak = f64::NEG_INFINITY;
        for _ in 0..200 {
            m.advance(0.26, &c, &GAINS);
            peak = peak.max(m.position());
        }
        assert!(peak <= 0.26 + 1e-15, "overshoot {}", peak - 0.26);
        assert!((m.position() - 0.26).abs() < 1e-12);
        assert!(m.speed().abs() < 1e-9 && m.acceleration().abs() < 1e-6);
    }

    /// The model's poles are where they were placed: its error to a held target shrinks
    /// like `(ωT)² e^{−ωT k}`-shaped modes, so after `k` samples it is below that envelope.
    #[test]
    fn the_model_has_its_three_poles_at_the_sampled_bandwidth() {
        let (omega, t) = (300.0, T);
        let c = ReferenceModelCoefficients::new(omega, t);
        // The characteristic polynomial of A − B K is (z − p)³: check it through the
        // trace, the sum of the principal 2×2 minors and the determinant.
        use nalgebra::{Matrix3, RowVector3, Vector3};
        let a = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
        let b = Vector3::new(t * t * t / 6.0, 0.5 * t * t, t);
        let closed = a - b * RowVector3::new(c.k[0], c.k[1], c.k[2]);
        let p = (-omega * t).exp();
        let minors = closed[(0, 0)] * closed[(1, 1)] - closed[(0, 1)] * closed[(1, 0)]
            + closed[(0, 0)] * closed[(2, 2)]
            - closed[(0, 2)] * closed[(2, 0)]
            + closed[(1, 1)] * closed[(2, 2)]
            - closed[(1, 2)] * closed[(2, 1)];
        assert!(
            (closed.trace() - 3.0 * p).abs() < 1e-9,
            "{}",
            closed.trace()
        );
        assert!((minors - 3.0 * p * p).abs() < 1e-9, "{minors}");
        assert!((closed.determinant() - p * p * p).abs() < 1e-9);
    }

    /// The feedforward over a sample is the inverse of the actuator model applied to the
    /// model's motion: an actuator of exactly that model, driven by it alone (with the
    /// command held over each sample), follows the model's output to a small fraction of
    /// its motion.
    #[test]
    fn the_feedforward_alone_moves_the_actuator_model_along_the_reference_model() {
        let c = ReferenceModelCoefficients::new(400.0, T);
        let mut m = ReferenceModel::at_rest(0.0);
        // Actuator 1, b0/(s(s² + c1 s + c0)), in states (y, ẏ, ÿ), by fine Euler steps.
        let (b0, c1, c0) = (246.0, 7.73, 253.0);
        let (mut y, mut v, mut a) = (0.0f64, 0.0f64, 0.0f64);
        let target = |n: usize| {
            let t = n as f64 * T;
            if t < 0.4 {
                0.015 * (1.0 - (2.0 * std::f64::consts::PI * t / 0.4).cos())
            } else {
                0.0
            }
        };
        let mut worst = 0.0f64;
        for n in 0..800 {
            let sample = m.advance(target(n), &c, &GAINS);
            let u = sample.feedforward;
            for _ in 0..1000 {
                let dt = T / 1000.0;
                let jerk = b0 * u - c1 * a - c0 * v;
                y += v * dt;
                v += a * dt;
                a += jerk * dt;
            }
            worst = worst.max((y - m.position()).abs());
        }
        assert!(worst < 2e-5, "{worst} m off a 30 mm bump");
    }
}
