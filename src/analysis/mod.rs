//! The paper's own figures (SPEC §7), computed from the model parameters the product runs.
//!
//! The paper states the joint loops' dominant poles (ξ = 0.7, ωn = 10 rad/s), their sensitivity
//! at the operating frequency (−38 dB, no peak), and the outer loop's behaviour in its one-delay
//! model ((17): overdamped at `K_h K_I = 3`, stable below 20). This module recomputes each from
//! the transfer functions (4), (5), (7), (8) and the outer controller (16), and also with the
//! real digital joint loops in place of the delay, so that the report can say where the
//! paper's numbers follow from its own models and where they do not.
//!
//! Self-contained on purpose: its own polynomials, transfer functions and state-space models,
//! so that it checks the simulation and the controllers rather than sharing their mistakes.

mod error;
mod joint_loop;
mod lti;
mod margins;
mod numerics;
mod polynomial;
mod report;
mod response_model;
mod task_loop;

#[cfg(test)]
mod tests;

pub use error::AnalysisError;
pub use margins::{loop_margins, LoopMargins};
pub use report::{
    robustness_table, AnalysisReport, DelayModelReport, DesignRobustness, DiscreteJointLoopReport,
    DiscreteModeReport, InnerDynamicsReport, JointLoopReport, JointTypeTaskReport, PairReport,
    PaperFigures, PayloadLoops, PoleReport, TaskLoopReport,
};
pub use response_model::{
    response_report, MeasuredAxis, ResponseModel, ResponseReport, MEASURED_FREQUENCIES_HZ,
    MEASURING_AMPLITUDE,
};

use nalgebra::{Complex, Matrix3};

use crate::actuator::ActuatorParams;
use crate::control::JointControllerParams;
use crate::kinematics::{GeometryParams, Pose};
use crate::params::ParamError;
use joint_loop::{
    damping_and_frequency, quadratic_damping_and_frequency, z_to_s, DiscreteJointLoop, JointLoop,
};
use report::pair;
use task_loop::{overshoot_pct, settling_samples, DelayModel, SampledTaskLoop};

/// `K = K_h K_I` of the paper's design (SPEC §5 default).
pub const DESIGN_GAIN: f64 = 3.0;
/// The platform's operating frequency in the paper's robustness analysis, rad/s.
pub const OPERATING_FREQUENCY: f64 = 0.82;
/// Range and resolution of the |S| peak search, rad/s.
const PEAK_SEARCH: (f64, f64, usize) = (1e-3, 1e4, 20_001);

/// Computes every SPEC §7 figure.
///
/// `geometry` is the geometry the controller's inverse kinematics uses (the nominal one): the
/// task loop is linearised at home with its Jacobian. `t_outer` must be an even multiple of
/// `t_inner`, because the 30 ms variant runs at `t_outer / 2`.
pub fn analyze(
    actuators: &[ActuatorParams; 3],
    controllers: &[JointControllerParams; 3],
    geometry: &GeometryParams,
    t_inner: f64,
    t_outer: f64,
) -> Result<AnalysisReport, AnalysisError> {
    for i in 0..3 {
        actuators[i].validate(i)?;
        controllers[i].validate(i)?;
    }
    let steps = inner_steps(t_inner, t_outer)?;
    let geom = geometry.build()?;
    let (_, jacobian) = geom.lengths_and_jacobian(&Pose::HOME);

    let loops: [JointLoop; 3] =
        std::array::from_fn(|i| JointLoop::new(&actuators[i], &controllers[i]));
    let mut discrete = Vec::with_capacity(3);
    for l in &loops {
        discrete.push(l.discrete(t_inner)?);
    }
    let discrete: [DiscreteJointLoop; 3] = [
        discrete[0].clone(),
        discrete[1].clone(),
        discrete[2].clone(),
    ];

    let groups = identical_groups(actuators, controllers);
    let mut joint_loops = Vec::with_capacity(groups.len());
    for g in &groups {
        joint_loops.push(joint_loop_report(&loops[g[0]], &discrete[g[0]], g)?);
    }

    let task_loop = report::TaskLoopReport {
        design_gain: DESIGN_GAIN,
        delay_model: delay_report(DelayModel {
            t: t_outer,
            delays: 1,
        })?,
        inner_dynamics: inner_report(&discrete, &groups, jacobian, steps)?,
        t30_two_delays: delay_report(DelayModel {
            t: t_outer / 2.0,
            delays: 2,
        })?,
        t30_inner_dynamics: inner_report(&discrete, &groups, jacobian, steps / 2)?,
    };
    Ok(AnalysisReport {
        t_inner,
        t_outer,
        paper: PaperFigures::stated(),
        joint_loops,
        task_loop,
    })
}

/// The payloads of the robustness figures (SPEC §11: the real range is 0.5 to 2).
pub const ROBUSTNESS_PAYLOADS: [f64; 4] = [0.5, 1.0, 1.5, 2.0];
/// The margins a design must keep at every payload to count as robust (issue 14).
pub const REQUIRED_PHASE_MARGIN_DEG: f64 = 45.0;
pub const REQUIRED_GAIN_MARGIN_DB: f64 = 6.0;

/// The stability and margins of every joint loop of each design in `designs` (name and its
/// three controllers) at each payload: the plant's identified `actuators` divided by the
/// payload (SPEC §11), sampled at `t_inner` as the product runs them.
pub fn payload_robustness(
    actuators: &[ActuatorParams; 3],
    designs: &[(&str, [JointControllerParams; 3])],
    payloads: &[f64],
    t_inner: f64,
) -> Result<Vec<DesignRobustness>, AnalysisError> {
    if !(t_inner.is_finite() && t_inner > 0.0) {
        return Err(ParamError::new("t_inner", t_inner, "must be finite and > 0").into());
    }
    for &m in payloads {
        if !(m.is_finite() && m > 0.0) {
            return Err(ParamError::new("payload", m, "must be finite and > 0").into());
        }
    }
    let mut out = Vec::with_capacity(designs.len());
    for (name, controllers) in designs {
        for i in 0..3 {
            actuators[i].validate(i)?;
            controllers[i].validate(i)?;
        }
        let mut joint_loops = Vec::new();
        for group in identical_groups(actuators, controllers) {
            let leg = group[0];
            let mut margins = Vec::with_capacity(payloads.len());
            for &m in payloads {
                margins.push(loop_margins(
                    &actuators[leg].with_payload(m),
                    &controllers[leg],
                    m,
                    t_inner,
                )?);
            }
            joint_loops.push(PayloadLoops {
                actuators: group.iter().map(|i| i + 1).collect(),
                margins,
            });
        }
        out.push(DesignRobustness {
            design: name.to_string(),
            joint_loops,
        });
    }
    Ok(out)
}

/// Inner samples per outer sample; refuses periods that are not an even whole multiple.
fn inner_steps(t_inner: f64, t_outer: f64) -> Result<usize, AnalysisError> {
    if !(t_inner.is_finite() && t_inner > 0.0) {
        return Err(ParamError::new("t_inner", t_inner, "must be finite and > 0").into());
    }
    let ratio = t_outer / t_inner;
    let steps = ratio.round();
    let even_multiple = t_outer.is_finite()
        && (2.0..=1e6).contains(&steps)
        && (ratio - steps).abs() <= 1e-9 * steps
        && (steps as usize).is_multiple_of(2);
    if !even_multiple {
        return Err(ParamError::new(
            "t_outer",
            t_outer,
            format!("must be an even multiple of t_inner = {t_inner} s (at most 1e6 of them)"),
        )
        .into());
    }
    Ok(steps as usize)
}

/// Legs with identical linear plant and controller share one joint-loop report: 1-based
/// actuator numbers, in leg order.
fn identical_groups(
    actuators: &[ActuatorParams; 3],
    controllers: &[JointControllerParams; 3],
) -> Vec<Vec<usize>> {
    let same = |i: usize, j: usize| {
        let (a, b) = (&actuators[i], &actuators[j]);
        a.b0 == b.b0 && a.c1 == b.c1 && a.c0 == b.c0 && controllers[i] == controllers[j]
    };
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in 0..3 {
        match groups.iter_mut().find(|g| same(g[0], i)) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
}

fn pole_report(pole: Complex<f64>, step_weight: f64) -> PoleReport {
    let (xi, omega_n) = damping_and_frequency(pole);
    PoleReport {
        pole: pair(pole),
        xi,
        omega_n,
        step_weight,
    }
}

fn pair_report(poles: [Complex<f64>; 2]) -> PairReport {
    let (xi, omega_n) = quadratic_damping_and_frequency(poles[0], poles[1]);
    PairReport {
        poles: poles.iter().map(|&p| pair(p)).collect(),
        xi,
        omega_n,
    }
}

fn joint_loop_report(
    l: &JointLoop,
    d: &DiscreteJointLoop,
    group: &[usize],
) -> Result<JointLoopReport, AnalysisError> {
    let modes = l.modes()?;
    let poles: Vec<Complex<f64>> = modes.iter().map(|m| m.pole).collect();
    let dominant = l.dominant_pair()?;
    let slowest_complex = modes.iter().find(|m| m.pole.im > 0.0);
    let (peak_w, peak) = l.sensitivity_peak(PEAK_SEARCH.0, PEAK_SEARCH.1, PEAK_SEARCH.2);

    // Digital loop: map each eigenvalue to s and match it to the nearest continuous pole.
    let poles_z = d.poles_z()?;
    let mut unmatched: Vec<Complex<f64>> = poles_z.iter().map(|&z| z_to_s(z, d.t)).collect();
    let mut poles_s = Vec::with_capacity(poles.len());
    for p in &poles {
        let nearest = unmatched
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - p).norm().total_cmp(&(b.1 - p).norm()))
            .map(|(i, _)| i);
        if let Some(i) = nearest {
            poles_s.push(unmatched.swap_remove(i));
        }
    }
    let matched = |target: Complex<f64>| {
        poles
            .iter()
            .position(|&p| p == target)
            .and_then(|i| poles_s.get(i).copied())
    };
    let discrete_dominant = dominant.and_then(|pair| {
        let s1 = matched(pair.poles[0])?;
        let s2 = matched(pair.poles[1])?;
        Some(pair_report([s1, s2]))
    });

    Ok(JointLoopReport {
        actuators: group.iter().map(|i| i + 1).collect(),
        poles: poles.iter().map(|&p| pair(p)).collect(),
        pole_details: modes
            .iter()
            .map(|m| pole_report(m.pole, m.step_weight))
            .collect(),
        zeros: l.closed_loop_zeros()?.into_iter().map(pair).collect(),
        dominant: dominant.map(|pair| pair_report(pair.poles)),
        slowest_complex: slowest_complex.map(|m| pole_report(m.pole, m.step_weight)),
        sensitivity_db_at_0_82: db(l.sensitivity_magnitude(OPERATING_FREQUENCY)),
        sensitivity_peak_db: db(peak),
        sensitivity_peak_rad_s: peak_w,
        sensitivity_peaks: peak > 1.0,
        discrete: DiscreteJointLoopReport {
            t: d.t,
            poles_z: poles_z.into_iter().map(pair).collect(),
            poles_s: poles_s.into_iter().map(pair).collect(),
            dominant: discrete_dominant,
        },
    })
}

fn db(magnitude: f64) -> f64 {
    20.0 * magnitude.log10()
}

/// `z^{d+1} − z^d + T·K` written out, e.g. `z^2 − z + 0.06·K`.
fn characteristic_text(delays: usize, t: f64) -> String {
    let power = |n: usize| {
        if n == 1 {
            "z".to_string()
        } else {
            format!("z^{n}")
        }
    };
    format!("{} − {} + {}·K", power(delays + 1), power(delays), t)
}

fn delay_report(model: DelayModel) -> Result<DelayModelReport, AnalysisError> {
    let characteristic = model.characteristic(DESIGN_GAIN);
    let poles = characteristic.roots()?;
    let rho = poles.iter().fold(0.0, |r: f64, z| r.max(z.norm()));
    let stable = rho < 1.0;
    let overshoot = stable.then(|| {
        let y = model.step_response(DESIGN_GAIN, settling_samples(rho));
        overshoot_pct(&y)
    });
    Ok(DelayModelReport {
        t_outer: model.t,
        delays: model.delays,
        characteristic: characteristic_text(model.delays, model.t),
        k_bound: model.bound()?,
        k_bound_analytic: model.analytic_bound(),
        poles_at_3: poles.iter().map(|&z| pair(z)).collect(),
        poles_real_positive_at_3: poles.iter().all(|z| z.im == 0.0 && z.re > 0.0),
        overshoot_pct_at_3: overshoot,
        overdamped_at_3: overshoot == Some(0.0),
    })
}

fn mode_reports(
    task: &SampledTaskLoop,
    k: f64,
    count: usize,
) -> Result<Vec<DiscreteModeReport>, AnalysisError> {
    Ok(task
        .modes(k)?
        .into_iter()
        .take(count)
        .map(|m| {
            let s = z_to_s(m.z, task.t);
            let (xi, omega_n) = damping_and_frequency(s);
            DiscreteModeReport {
                z: pair(m.z),
                s: pair(s),
                xi,
                omega_n,
                step_weight: m.step_weight,
            }
        })
        .collect())
}

fn inner_report(
    discrete: &[DiscreteJointLoop; 3],
    groups: &[Vec<usize>],
    jacobian: Matrix3<f64>,
    steps: usize,
) -> Result<InnerDynamicsReport, AnalysisError> {
    let task = SampledTaskLoop::new(discrete.clone(), jacobian, steps)?;
    let rho = task.spectral_radius(DESIGN_GAIN)?;
    let stable = rho < 1.0;
    let samples = settling_samples(rho);
    let step = stable.then(|| task.heave_step(DESIGN_GAIN, samples));
    let step_fine = stable.then(|| task.heave_step_inner_rate(DESIGN_GAIN, samples));
    let overshoot = step.as_ref().map(|s| s.overshoot_pct());

    let mut per_joint_type = Vec::with_capacity(groups.len());
    for g in groups {
        let d = &discrete[g[0]];
        let same = SampledTaskLoop::new([d.clone(), d.clone(), d.clone()], jacobian, steps)?;
        let rho_g = same.spectral_radius(DESIGN_GAIN)?;
        let overshoot_g = (rho_g < 1.0).then(|| {
            same.heave_step(DESIGN_GAIN, settling_samples(rho_g))
                .overshoot_pct()
        });
        per_joint_type.push(JointTypeTaskReport {
            actuators: g.iter().map(|i| i + 1).collect(),
            k_bound: same.bound()?,
            overshoot_pct_at_3: overshoot_g,
            overdamped_at_3: overshoot_g == Some(0.0),
            dominant_modes_at_3: mode_reports(&same, DESIGN_GAIN, 3)?,
        });
    }

    Ok(InnerDynamicsReport {
        t_outer: task.t,
        inner_steps: steps,
        state_dimension: task.order(),
        k_bound: task.bound()?,
        spectral_radius_at_3: rho,
        dominant_modes_at_3: mode_reports(&task, DESIGN_GAIN, 6)?,
        overshoot_pct_at_3: overshoot,
        overshoot_pct_at_3_inner_rate: step_fine.as_ref().map(|s| s.overshoot_pct()),
        overdamped_at_3: overshoot == Some(0.0),
        max_roll_per_heave: step.as_ref().map(|s| s.max_roll),
        max_pitch_per_heave: step.as_ref().map(|s| s.max_pitch),
        per_joint_type,
    })
}
