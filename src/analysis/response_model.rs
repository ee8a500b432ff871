//! The reference-to-pose response of `cascade_ff`: the model every leg follows, stated as a
//! transfer function with numbers, and measured on the closed loop (plant and controller in
//! process, the as-built plant) for the gain, phase and cross-coupling.
//!
//! The model, derived here from the parameters on its own (not from the controller's code):
//! each leg's set-point drives the sampled triple integrator `x = (r, ṙ, r̈)`,
//! `x[n+1] = A x[n] + B j[n]`, `A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]]`,
//! `B = [T³/6, T²/2, T]`, with the jerk `j = −K (x − (q_ref, 0, 0))` placing all three poles
//! at `p = e^{−ωT}`; with the actuator's inverse fed forward the leg is at `r`, so to first
//! order in the pose each task axis responds to its own reference as
//! `M(z) = K₀ C (zI − A + BK)⁻¹ B` (`C = [1, 0, 0]`), the sampled counterpart of
//! `ω³/(s + ω)³`, and to no other axis's.

use serde::Serialize;

use nalgebra::{Complex, Matrix3, RowVector3, Vector3};

use crate::closed_loop::{ClosedLoop, ClosedLoopError};
use crate::control::{CascadeParams, ControlMode};
use crate::kinematics::Pose;
use crate::plant::PlantParams;

/// Frequencies of the measured response, Hz: up to the 2 Hz the model is stated for.
pub const MEASURED_FREQUENCIES_HZ: [f64; 5] = [0.1, 0.25, 0.5, 1.0, 2.0];
/// Amplitudes of the measuring sines (roll, pitch in rad; heave in m): small, so that the
/// mechanism stays linear, and far inside every speed and valve limit.
pub const MEASURING_AMPLITUDE: [f64; 3] = [0.0175, 0.0175, 0.01];
/// Settling time before a measuring sine starts (the as-built start transient), s.
const SETTLE: f64 = 5.0;

/// The stated model of one axis: `M(z) = (b₂ z² + b₁ z + b₀) / (z − p)³` at `T_inner`.
#[derive(Clone, Debug, Serialize)]
pub struct ResponseModel {
    /// `ω`, rad/s, and `T_inner`, s.
    pub bandwidth_parameter_rad_s: f64,
    pub t_inner: f64,
    /// The triple pole `p = e^{−ωT}` (z-plane), and its s-plane value `−ω`.
    pub pole_z: f64,
    pub pole_s: f64,
    /// Numerator `[b₂, b₁, b₀]` of `M(z)` (descending powers) and its zeros (z-plane; a
    /// sampled triple integrator has two, near −0.27 and −3.7).
    pub numerator: [f64; 3],
    pub zeros_z: [[f64; 2]; 2],
    /// `M(1)`: 1 (no steady error).
    pub dc_gain: f64,
    /// Where `|M|` falls to −3 dB, Hz.
    pub bandwidth_hz: f64,
    /// The delay at low frequency, `−dφ/dω` at 0, s: `3T/(1 − p) − T ≈ 3/ω + T/2 + ωT²/4`
    /// (`3/ω` for `ω³/(s + ω)³`; about half a sample more for the set-point held over it).
    pub delay_s: f64,
    /// `|M|` and its phase at the measured frequencies.
    pub gain: Vec<f64>,
    pub phase_deg: Vec<f64>,
}

/// One axis's response, measured on the closed loop.
#[derive(Clone, Debug, Serialize)]
pub struct MeasuredAxis {
    pub axis: &'static str,
    /// Gain and phase of the commanded axis at each frequency of
    /// [`MEASURED_FREQUENCIES_HZ`], and their deviation from the model.
    pub gain: Vec<f64>,
    pub phase_deg: Vec<f64>,
    pub gain_error_pct: Vec<f64>,
    pub phase_error_deg: Vec<f64>,
    /// The largest response of another axis per unit of this one's reference (rad/m, m/rad
    /// and rad/rad alike; what one axis's motion moves the others by).
    pub cross_coupling: f64,
}

/// The model and its measurement.
#[derive(Clone, Debug, Serialize)]
pub struct ResponseReport {
    pub frequencies_hz: Vec<f64>,
    pub model: ResponseModel,
    pub measured: Vec<MeasuredAxis>,
}

impl ResponseModel {
    /// The model of bandwidth `omega` (rad/s) sampled every `t` s.
    pub fn new(omega: f64, t: f64) -> Self {
        let a = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
        let b = Vector3::new(t * t * t / 6.0, 0.5 * t * t, t);
        let p = (-omega * t).exp();
        let reachability = Matrix3::from_columns(&[b, a * b, a * a * b]);
        let shifted = a - Matrix3::identity() * p;
        let k = RowVector3::new(0.0, 0.0, 1.0)
            * reachability.try_inverse().unwrap_or_else(Matrix3::zeros)
            * shifted
            * shifted
            * shifted;
        let closed = a - b * k;
        // adj(zI − A) = z² I + z (A + a₂ I) + (A² + a₂ A + a₁ I) for det(zI − A) =
        // z³ + a₂ z² + a₁ z + a₀; here a₂ = −3p, a₁ = 3p².
        let (a2, a1) = (-3.0 * p, 3.0 * p * p);
        let c = RowVector3::new(1.0, 0.0, 0.0);
        let k0 = k[0];
        let numerator = [
            k0 * (c * b)[0],
            k0 * (c * (closed + Matrix3::identity() * a2) * b)[0],
            k0 * (c * (closed * closed + closed * a2 + Matrix3::identity() * a1) * b)[0],
        ];
        let zeros = quadratic_roots(numerator);
        let response = |f: f64| -> Complex<f64> {
            let z = Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * f * t);
            let num = numerator[0] * z * z + numerator[1] * z + numerator[2];
            let den = (z - p) * (z - p) * (z - p);
            num / den
        };
        let dc_gain = response(0.0).re;
        let bandwidth_hz = bisect(|f| response(f).norm() - 0.5f64.sqrt(), 1e-3, 0.5 / t);
        let df = 1e-4;
        let delay_s = -response(df).arg() / (2.0 * std::f64::consts::PI * df);
        let values: Vec<Complex<f64>> = MEASURED_FREQUENCIES_HZ
            .iter()
            .map(|&f| response(f))
            .collect();
        Self {
            bandwidth_parameter_rad_s: omega,
            t_inner: t,
            pole_z: p,
            pole_s: -omega,
            numerator,
            zeros_z: zeros,
            dc_gain,
            bandwidth_hz,
            delay_s,
            gain: values.iter().map(|v| v.norm()).collect(),
            phase_deg: values.iter().map(|v| v.arg().to_degrees()).collect(),
        }
    }
}

/// The model at the default controller's `reference_bandwidth` and `T_inner`, and the
/// closed loop's measured response (default plant, as built; `cascade_ff`, `design`).
pub fn response_report(
    plant: &PlantParams,
    controller: &CascadeParams,
) -> Result<ResponseReport, ClosedLoopError> {
    let model = ResponseModel::new(controller.reference_bandwidth, controller.t_inner);
    let controller = CascadeParams {
        mode: ControlMode::CascadeFeedforward,
        ..*controller
    };
    let mut measured = Vec::with_capacity(3);
    for (axis, name) in ["roll", "pitch", "heave"].into_iter().enumerate() {
        let mut gain = Vec::new();
        let mut phase = Vec::new();
        let mut cross = 0.0f64;
        for &f in &MEASURED_FREQUENCIES_HZ {
            let [own, others @ ..] = measure_sine(plant, &controller, axis, f)?;
            gain.push(own.norm());
            phase.push(own.arg().to_degrees());
            cross = others.iter().fold(cross, |m, c| m.max(c.norm()));
        }
        let gain_error_pct = gain
            .iter()
            .zip(&model.gain)
            .map(|(g, m)| 100.0 * (g - m) / m)
            .collect();
        let phase_error_deg = phase
            .iter()
            .zip(&model.phase_deg)
            .map(|(g, m)| wrap_deg(g - m))
            .collect();
        measured.push(MeasuredAxis {
            axis: name,
            gain,
            phase_deg: phase,
            gain_error_pct,
            phase_error_deg,
            cross_coupling: cross,
        });
    }
    Ok(ResponseReport {
        frequencies_hz: MEASURED_FREQUENCIES_HZ.to_vec(),
        model,
        measured,
    })
}

/// The closed loop's response to a sine of `f` Hz on `axis`: the complex gain of the
/// commanded axis first, then of the two others (per unit of the commanded reference), each
/// fitted by least squares over whole periods after the start transient and one period.
fn measure_sine(
    plant: &PlantParams,
    controller: &CascadeParams,
    axis: usize,
    f: f64,
) -> Result<[Complex<f64>; 3], ClosedLoopError> {
    let h = controller.t_inner;
    let mut closed = ClosedLoop::new(*plant, *controller, h)?;
    let periods = (2.0 * f).ceil().max(2.0);
    let start = SETTLE + 1.0 / f;
    let end = start + periods / f;
    let amplitude = MEASURING_AMPLITUDE[axis];
    let omega = 2.0 * std::f64::consts::PI * f;
    // The sine fades in over its first period (a raised-cosine envelope), so that its start
    // asks for no step of speed, which would kick the valves and leave a slow transient in
    // the fitted window.
    let reference = |t: f64| {
        let mut r = [0.0; 3];
        if t >= SETTLE {
            let fade = (f * (t - SETTLE)).min(1.0);
            let envelope = 0.5 * (1.0 - (std::f64::consts::PI * fade).cos());
            r[axis] = envelope * amplitude * (omega * (t - SETTLE)).sin();
        }
        Pose::from_array(r)
    };
    // Normal equations of y ≈ a sin + b cos + c per axis, and of the reference itself.
    let mut fits = [SineFit::default(); 4];
    let steps = (end / h).round() as usize;
    for _ in 0..steps {
        let t = closed.time();
        let record = closed.step(reference(t))?;
        if t >= start {
            let phase = omega * (t - SETTLE);
            let pose = record.true_pose.to_array();
            fits[3].add(phase, record.reference.to_array()[axis]);
            for (k, fit) in fits.iter_mut().take(3).enumerate() {
                fit.add(phase, pose[(axis + k) % 3]);
            }
        }
    }
    let input = fits[3].solve();
    Ok(std::array::from_fn(|k| fits[k].solve() / input))
}

/// Least squares of `y ≈ a sin φ + b cos φ + c`; its phasor `a + jb` (the sine's amplitude
/// and phase, relative to `sin φ`).
#[derive(Clone, Copy, Default)]
struct SineFit {
    normal: [[f64; 3]; 3],
    right: [f64; 3],
}

impl SineFit {
    fn add(&mut self, phase: f64, y: f64) {
        let basis = [phase.sin(), phase.cos(), 1.0];
        for i in 0..3 {
            for j in 0..3 {
                self.normal[i][j] += basis[i] * basis[j];
            }
            self.right[i] += basis[i] * y;
        }
    }

    fn solve(&self) -> Complex<f64> {
        let m = Matrix3::from_fn(|i, j| self.normal[i][j]);
        let x = m
            .try_inverse()
            .map_or(Vector3::zeros(), |inv| inv * Vector3::from(self.right));
        Complex::new(x[0], x[1])
    }
}

/// The two roots of `c₀ z² + c₁ z + c₂` as `[re, im]` pairs.
fn quadratic_roots([a, b, c]: [f64; 3]) -> [[f64; 2]; 2] {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let s = disc.sqrt();
        [[(-b - s) / (2.0 * a), 0.0], [(-b + s) / (2.0 * a), 0.0]]
    } else {
        let s = (-disc).sqrt();
        [
            [-b / (2.0 * a), -s / (2.0 * a)],
            [-b / (2.0 * a), s / (2.0 * a)],
        ]
    }
}

/// A root of the decreasing `g` on `[lo, hi]` by bisection.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// An angle difference in (−180°, 180°].
fn wrap_deg(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

impl ResponseReport {
    /// The report's table, for `platform analyze`.
    pub fn to_table(&self) -> String {
        let m = &self.model;
        let mut out = String::new();
        out.push_str(&format!(
            "\nReference-to-pose response of cascade_ff (the model every leg follows; docs/controller-design.md §7)\n\
             per task axis, at T_inner = {} s: M(z) = ({:.6e} z^2 + {:.6e} z + {:.6e}) / (z - {:.6})^3\n\
             the pole-matched w^3/(s + w)^3, w = reference_bandwidth = {} rad/s (pole s = {}); zeros z = {:.4}, {:.4}; M(1) = {:.12}\n\
             bandwidth (-3 dB) {:.2} Hz, delay at low frequency {:.2} ms; cross-coupling in the model: 0\n",
            m.t_inner,
            m.numerator[0],
            m.numerator[1],
            m.numerator[2],
            m.pole_z,
            m.bandwidth_parameter_rad_s,
            m.pole_s,
            m.zeros_z[0][0],
            m.zeros_z[1][0],
            m.dc_gain,
            m.bandwidth_hz,
            1e3 * m.delay_s
        ));
        out.push_str(&format!(
            "measured in process (the default plant, as built; sines of {:.2} deg, {:.2} deg, {} mm \
             faded in over a period): gain, phase and their error to the model; cross-coupling = \
             the largest response of another axis per unit of the commanded reference\n",
            MEASURING_AMPLITUDE[0].to_degrees(),
            MEASURING_AMPLITUDE[1].to_degrees(),
            1e3 * MEASURING_AMPLITUDE[2]
        ));
        out.push_str("| axis | f (Hz) | model gain | model phase (deg) | measured gain | measured phase (deg) | gain error (%) | phase error (deg) |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
        for axis in &self.measured {
            for (i, f) in self.frequencies_hz.iter().enumerate() {
                out.push_str(&format!(
                    "| {} | {} | {:.4} | {:.2} | {:.4} | {:.2} | {:+.2} | {:+.2} |\n",
                    axis.axis,
                    f,
                    m.gain[i],
                    m.phase_deg[i],
                    axis.gain[i],
                    axis.phase_deg[i],
                    axis.gain_error_pct[i],
                    axis.phase_error_deg[i]
                ));
            }
        }
        for axis in &self.measured {
            out.push_str(&format!(
                "cross-coupling from {}: {:.2e}\n",
                axis.axis, axis.cross_coupling
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{ReferenceModel, ReferenceModelCoefficients};

    /// The stated model is the controller's: its step response, computed from the numerator
    /// and the pole, equals the controller's reference model fed the same step.
    #[test]
    fn the_stated_model_is_the_controllers_reference_model() {
        let (omega, t) = (400.0, 1e-3);
        let model = ResponseModel::new(omega, t);
        assert!((model.dc_gain - 1.0).abs() < 1e-9, "{}", model.dc_gain);
        let coefficients = ReferenceModelCoefficients::new(omega, t);
        let gains = crate::control::InverseGains {
            jerk: 0.0,
            acceleration: 0.0,
            velocity: 0.0,
        };
        let mut leg = ReferenceModel::at_rest(0.0);
        // y[n] of M(z) for a unit step: y[n] = 3p y[n−1] − 3p² y[n−2] + p³ y[n−3] + b·u.
        let p = model.pole_z;
        let [b2, b1, b0] = model.numerator;
        let mut y = [0.0f64; 3];
        for n in 0..100 {
            let u = |k: i64| if k >= 0 { 1.0 } else { 0.0 };
            let n = n as i64;
            let next = 3.0 * p * y[0] - 3.0 * p * p * y[1]
                + p * p * p * y[2]
                + b2 * u(n - 1)
                + b1 * u(n - 2)
                + b0 * u(n - 3);
            let sample = leg.advance(1.0, &coefficients, &gains);
            assert!((sample.position - next).abs() < 1e-9, "n = {n}");
            y = [next, y[0], y[1]];
        }
    }

    #[test]
    fn the_delay_and_bandwidth_are_those_of_three_lags_and_a_held_sample() {
        let model = ResponseModel::new(400.0, 1e-3);
        // 3/ω = 7.5 ms for the lags, and half a sample for the set-point held over it.
        assert!((model.delay_s - 8.0e-3).abs() < 0.2e-3, "{}", model.delay_s);
        // ω·√(2^{1/3} − 1) = 204 rad/s = 32.5 Hz for ω³/(s + ω)³.
        assert!(
            (model.bandwidth_hz - 32.5).abs() < 3.0,
            "{}",
            model.bandwidth_hz
        );
    }

    /// The closed loop (as-built plant, the controller knowing the payload) follows the
    /// stated model on every axis within 5 % in gain and 5° in phase up to 2 Hz, and one
    /// axis moves the others by less than 1 % of its reference, for both designs at every
    /// payload where the design is stable (the paper's loses stability at 2, SPEC §11).
    #[test]
    fn the_closed_loop_follows_the_stated_model() {
        use crate::control::JointDesign;
        for (design, payloads) in [
            (JointDesign::Paper, &[0.5, 1.0][..]),
            (JointDesign::Robust, &[0.5, 1.0, 2.0][..]),
        ] {
            for &payload in payloads {
                let plant = PlantParams::with_payload(payload);
                let controller = CascadeParams {
                    design,
                    payload,
                    ..CascadeParams::default()
                };
                let report = response_report(&plant, &controller).unwrap();
                for axis in &report.measured {
                    let worst_gain = axis
                        .gain_error_pct
                        .iter()
                        .fold(0.0f64, |m, e| m.max(e.abs()));
                    let worst_phase = axis
                        .phase_error_deg
                        .iter()
                        .fold(0.0f64, |m, e| m.max(e.abs()));
                    let what = format!("{design} payload {payload} {}", axis.axis);
                    assert!(worst_gain < 5.0, "{what}: gain off by {worst_gain} %");
                    assert!(worst_phase < 5.0, "{what}: phase off by {worst_phase} deg");
                    assert!(
                        axis.cross_coupling < 0.01,
                        "{what}: {}",
                        axis.cross_coupling
                    );
                }
            }
        }
    }

    /// The measurement can tell: the paper's cascade (no reference model) lags the model by
    /// far more than 5° at 2 Hz.
    #[test]
    fn the_measurement_sees_a_controller_that_does_not_follow_the_model() {
        let plant = PlantParams::default();
        let controller = CascadeParams::default();
        let model = ResponseModel::new(controller.reference_bandwidth, controller.t_inner);
        let heave = measure_sine(&plant, &controller, 2, 2.0).unwrap()[0];
        let error = wrap_deg(heave.arg().to_degrees() - model.phase_deg[4]);
        assert!(error.abs() > 5.0, "cascade: {error} deg");
    }
}
