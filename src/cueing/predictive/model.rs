//! The planner's prediction model: the platform's motion, the cues it gives at the driver's
//! head (linearised) and the driver's vestibular organs, as one linear system whose outputs
//! are the perceived errors (simulator minus vehicle, per axis of the metric).
//!
//! Why this model. The controller's closed loop (`cascade_ff`, issue 15) makes every task axis
//! follow its reference through `ω³/(s + ω)³` with ω = 400 rad/s: a 7.5 ms delay, flat in gain
//! to 20 Hz and decoupled (src/analysis/response_model.rs). Over a plan of blocks of 10 ms and
//! more it is the identity, so the planner plans the reference itself: per task axis a double
//! integrator driven by its acceleration, held over each block. Linearised at home, the head
//! cues of [`crate::cueing::HeadKinematics`] are `f_x = g·θ − r·θ̈`, `f_y = −g·φ + r·φ̈`,
//! `f_z − g = ḧ`, `ω_x = −φ̇`, `ω_y = −θ̇` (vehicle axes; θ, φ the platform's pitch and roll,
//! r the head height), so the channels pitch (f_x, ω_y), roll (f_y, ω_x) and heave (f_z)
//! separate. The organs are those of SPEC §9 (src/cueing/vestibular.rs) in controllable
//! canonical form, driven by the cue difference; by linearity their outputs are the
//! perceived errors the metric sums.
//!
//! State (18): pitch `[θ, θ̇, otolith_x (2), canal_y (3)]`, roll `[φ, φ̇, otolith_y (2),
//! canal_x (3)]`, heave `[h, ḣ, otolith_z (2)]`. Inputs: the accelerations `[θ̈, φ̈, ḧ]`;
//! disturbances: the vehicle cues `[f_x, f_y, f_z − g, ω_x, ω_y]`. Outputs: the perceived
//! errors on the same five axes.

use nalgebra::DMatrix;

use crate::cueing::vestibular::{TAU_ADAPTATION, TAU_PITCH, TAU_ROLL};

/// The state's size, the inputs', the vehicle cues' and the outputs'.
pub const NX: usize = 18;
pub const NU: usize = 3;
pub const NW: usize = 5;
pub const NY: usize = 5;

/// Where the poses and rates are in the state: pitch, roll, heave.
pub const PITCH: usize = 0;
pub const ROLL: usize = 7;
pub const HEAVE: usize = 14;

/// A discrete model over one hold of `length` s: `x⁺ = A x + B u + E w`.
#[derive(Clone, Debug, PartialEq)]
pub struct Discrete {
    pub a: [[f64; NX]; NX],
    pub b: [[f64; NU]; NX],
    pub e: [[f64; NW]; NX],
}

impl Discrete {
    /// One step of the model (the hot path: written as the matrix product it is).
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub fn step(&self, x: &[f64; NX], u: &[f64; NU], w: &[f64; NW]) -> [f64; NX] {
        let mut next = [0.0; NX];
        for (i, n) in next.iter_mut().enumerate() {
            let mut sum = 0.0;
            for j in 0..NX {
                sum += self.a[i][j] * x[j];
            }
            for j in 0..NU {
                sum += self.b[i][j] * u[j];
            }
            for j in 0..NW {
                sum += self.e[i][j] * w[j];
            }
            *n = sum;
        }
        next
    }
}

/// The continuous model `ẋ = A x + B u + E w`, `y = C x`.
#[derive(Clone, Debug)]
pub struct Continuous {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub e: DMatrix<f64>,
    pub c: DMatrix<f64>,
}

/// `(b₁ s + b₀) / (s² + a₁ s + a₀)` of the otolith `0.4 (13.2 s + 1) / ((5.33 s + 1)(0.66 s + 1))`.
fn otolith() -> ([f64; 2], [f64; 2]) {
    let (t1, t2) = (5.33, 0.66);
    let d = t1 * t2;
    ([0.4 / d, 0.4 * 13.2 / d], [1.0 / d, (t1 + t2) / d])
}

/// `b₂ s² / (s³ + a₂ s² + a₁ s + a₀)` of the canal `τ_L τ_a s² / ((τ_L s + 1)(0.1 s + 1)(τ_a s + 1))`.
fn canal(tau_long: f64) -> (f64, [f64; 3]) {
    let (p1, p2, p3) = (1.0 / tau_long, 1.0 / TAU_ADAPTATION, 10.0);
    (
        10.0,
        [p1 * p2 * p3, p1 * p2 + p1 * p3 + p2 * p3, p1 + p2 + p3],
    )
}

impl Continuous {
    /// The model for gravity `g` and the head `head_height` m above the platform centre.
    pub fn new(g: f64, head_height: f64) -> Self {
        let r = head_height;
        let mut a = DMatrix::zeros(NX, NX);
        let mut b = DMatrix::zeros(NX, NU);
        let mut e = DMatrix::zeros(NX, NW);
        let mut c = DMatrix::zeros(NY, NX);
        let (ob, oa) = otolith();
        // An organ's input row gets `coefficient · (state or input)`; the canonical form's
        // last state carries it.
        // Each channel: pose, rate, then its organs.
        for (base, input) in [(PITCH, 0usize), (ROLL, 1), (HEAVE, 2)] {
            a[(base, base + 1)] = 1.0;
            b[(base + 1, input)] = 1.0;
        }
        // Otoliths at o, o + 1: ẋ₀ = x₁, ẋ₁ = −a₀x₀ − a₁x₁ + e, y = b₀x₀ + b₁x₁.
        let otoliths = [(PITCH + 2, 0usize), (ROLL + 2, 1), (HEAVE + 2, 2)];
        for &(o, axis) in &otoliths {
            a[(o, o + 1)] = 1.0;
            a[(o + 1, o)] = -oa[0];
            a[(o + 1, o + 1)] = -oa[1];
            c[(axis, o)] = ob[0];
            c[(axis, o + 1)] = ob[1];
            e[(o + 1, axis)] = -1.0;
        }
        // f_x = g θ − r θ̈; f_y = −g φ + r φ̈; f_z − g = ḧ.
        a[(PITCH + 3, PITCH)] = g;
        b[(PITCH + 3, 0)] = -r;
        a[(ROLL + 3, ROLL)] = -g;
        b[(ROLL + 3, 1)] = r;
        b[(HEAVE + 3, 2)] = 1.0;
        // Canals at k, k + 1, k + 2: ω_y = −θ̇ (axis 4), ω_x = −φ̇ (axis 3).
        for (k, axis, tau, rate) in [
            (PITCH + 4, 4usize, TAU_PITCH, PITCH + 1),
            (ROLL + 4, 3, TAU_ROLL, ROLL + 1),
        ] {
            let (gain, den) = canal(tau);
            a[(k, k + 1)] = 1.0;
            a[(k + 1, k + 2)] = 1.0;
            a[(k + 2, k)] = -den[0];
            a[(k + 2, k + 1)] = -den[1];
            a[(k + 2, k + 2)] = -den[2];
            a[(k + 2, rate)] = -1.0;
            e[(k + 2, axis)] = -1.0;
            c[(axis, k + 2)] = gain;
        }
        Continuous { a, b, e, c }
    }

    /// The exact discretisation with `u` and `w` held over `length` s.
    pub fn hold(&self, length: f64) -> Discrete {
        let n = NX + NU + NW;
        let mut m = DMatrix::zeros(n, n);
        m.view_mut((0, 0), (NX, NX)).copy_from(&(&self.a * length));
        m.view_mut((0, NX), (NX, NU)).copy_from(&(&self.b * length));
        m.view_mut((0, NX + NU), (NX, NW))
            .copy_from(&(&self.e * length));
        let exp = matrix_exp(&m);
        Discrete {
            a: std::array::from_fn(|i| std::array::from_fn(|j| exp[(i, j)])),
            b: std::array::from_fn(|i| std::array::from_fn(|j| exp[(i, NX + j)])),
            e: std::array::from_fn(|i| std::array::from_fn(|j| exp[(i, NX + NU + j)])),
        }
    }

    /// The perceived errors of state `x`.
    #[cfg(test)]
    pub fn outputs(&self, x: &[f64; NX]) -> [f64; NY] {
        std::array::from_fn(|i| (0..NX).map(|j| self.c[(i, j)] * x[j]).sum())
    }
}

/// `e^M` by scaling and squaring of a Taylor series: only sums and products, so the same
/// bits on every platform (no libm), computed once at initialisation.
fn matrix_exp(m: &DMatrix<f64>) -> DMatrix<f64> {
    let norm = m.iter().map(|x| x.abs()).fold(0.0, f64::max) * m.nrows() as f64;
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.25 {
        scale *= 0.5;
        squarings += 1;
    }
    let scaled = m * scale;
    let n = m.nrows();
    let mut sum = DMatrix::identity(n, n);
    let mut term = DMatrix::identity(n, n);
    for k in 1..=18 {
        term = &term * &scaled / k as f64;
        sum += &term;
    }
    for _ in 0..squarings {
        sum = &sum * &sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cueing::head::HeadKinematics;
    use crate::cueing::vestibular::Organ;
    use crate::cueing::G;
    use crate::kinematics::Pose;

    /// The linearised head cues are HeadKinematics' for small motions: a pitch and roll of
    /// 1 mrad sinusoids and a 1 mm heave, sampled at 1 ms.
    #[test]
    fn the_linear_cues_are_the_head_kinematics_for_small_motions() {
        let (t, r) = (1e-3, 0.6);
        let mut head = HeadKinematics::at_rest(Pose::HOME, t, r, G);
        let mut worst: f64 = 0.0;
        for k in 1..3000 {
            let s = k as f64 * t;
            let w = 3.0;
            let (th, ph, h) = (
                1e-3 * (w * s).sin(),
                1e-3 * (2.0 * w * s).sin(),
                1e-3 * (w * s).cos(),
            );
            let cues = head.next(&Pose::new(ph, th, h));
            if k < 10 {
                continue;
            }
            let fx = G * th + r * 1e-3 * w * w * (w * s).sin();
            let fy = -G * ph - r * 1e-3 * 4.0 * w * w * (2.0 * w * s).sin();
            let fz = -1e-3 * w * w * (w * s).cos();
            let wy = -1e-3 * w * (w * s).cos();
            worst = worst
                .max((cues.specific_force[0] - fx).abs())
                .max((cues.specific_force[1] - fy).abs())
                .max((cues.specific_force[2] - G - fz).abs())
                .max((cues.angular_velocity[1] - wy).abs() * 10.0);
        }
        // Finite differences at 1 ms against the exact derivatives: 1e-4 of the 0.01 m/s².
        assert!(worst < 2e-4, "{worst}");
    }

    /// A held vehicle cue through the model's organs is perceived as the vestibular models'
    /// filters perceive it.
    #[test]
    fn the_organs_are_those_of_the_metric() {
        let model = Continuous::new(G, 0.6);
        let hold = model.hold(1e-3);
        let mut x = [0.0; NX];
        let mut organ_x = Organ::otolith(1e-3);
        let mut canal_y = Organ::canal(TAU_PITCH, 1e-3);
        organ_x.settle(0.0);
        canal_y.settle(0.0);
        let (mut fx_err, mut wy_err): (f64, f64) = (0.0, 0.0);
        for k in 0..8000 {
            let w = [1.0, 0.0, 0.0, 0.0, 0.2];
            let felt = [organ_x.step(1.0), canal_y.step(0.2)];
            x = hold.step(&x, &[0.0; NU], &w);
            let y = model.outputs(&x);
            // No motion: the error is minus the vehicle's perceived cue.
            if k > 5 {
                fx_err = fx_err.max((y[0] + felt[0]).abs());
                wy_err = wy_err.max((y[4] + felt[1]).abs());
            }
        }
        assert!(fx_err < 2e-3 && wy_err < 2e-3, "{fx_err} {wy_err}");
    }

    #[test]
    fn the_hold_of_a_double_integrator_is_exact() {
        let model = Continuous::new(G, 0.6);
        let hold = model.hold(0.1);
        let x = hold.step(&[0.0; NX], &[2.0, 0.0, 1.0], &[0.0; NW]);
        assert!((x[PITCH] - 0.01).abs() < 1e-14 && (x[PITCH + 1] - 0.2).abs() < 1e-14);
        assert!((x[HEAVE] - 0.005).abs() < 1e-14);
    }
}
