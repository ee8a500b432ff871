//! What choosing the washout's gains for SIMPRO's workspace (issues 11, 18 and 20) minimises,
//! and over which parameters: the summed RMS perceived error over the manoeuvres, each
//! relative to the same manoeuvre without motion, with the guard active at most 5 % of the
//! time, no end stop touched, and no manoeuvre cued worse than with the parameters the search
//! starts from. The search itself is a campaign (issue 20: CMA-ES, each generation's
//! candidates evaluated in parallel on Dask, `campaigns/cueing_tuning.toml`,
//! `docs/cueing-tuning.md`) that evaluates this objective through
//! `platform cueing --objective`: one objective, here, whatever searches it.

use super::evaluation::ManoeuvreMetrics;
use super::params::{Algorithm, CueingParams};

/// A tuned parameter: its name, how to read and write it, and its range.
pub struct Knob {
    pub name: &'static str,
    pub get: fn(&CueingParams) -> f64,
    pub set: fn(&mut CueingParams, f64),
    pub range: (f64, f64),
}

/// The parameters the search moves, with the ranges it may choose from. The tilt rate may
/// exceed the 3°/s of the literature if that buys more than the rotation it lets the driver
/// feel: the canal model charges for it. The heave channel's whole shape (both frequencies and
/// the damping) and the rotation channel's frequencies are searched too (issue 18): with the
/// platform's axes decoupled the heave cue is worth having, and how much stroke the heave
/// takes from the tilt in a long turn depends on its shape, not on `k_z` alone. The lower
/// bounds keep every washout's time constant at most 5 s (0.2 rad/s rotation, 0.3 rad/s
/// heave) and the heave no more than mildly underdamped (`zeta_heave` 0.5).
pub const KNOBS: &[Knob] = &[
    Knob {
        name: "k_f",
        get: |p| p.k_f,
        set: |p, v| p.k_f = v,
        range: (0.1, 1.0),
    },
    Knob {
        name: "omega_tilt",
        get: |p| p.omega_tilt,
        set: |p, v| p.omega_tilt = v,
        range: (0.5, 8.0),
    },
    Knob {
        name: "tilt_rate_max",
        get: |p| p.tilt_rate_max,
        set: |p, v| p.tilt_rate_max = v,
        range: (1f64.to_radians(), 8f64.to_radians()),
    },
    Knob {
        name: "tilt_acceleration_max",
        get: |p| p.tilt_acceleration_max,
        set: |p, v| p.tilt_acceleration_max = v,
        range: (2f64.to_radians(), 40f64.to_radians()),
    },
    Knob {
        name: "tilt_max",
        get: |p| p.tilt_max,
        set: |p, v| p.tilt_max = v,
        range: (5f64.to_radians(), 20f64.to_radians()),
    },
    Knob {
        name: "k_z",
        get: |p| p.k_z,
        set: |p, v| p.k_z = v,
        range: (0.005, 1.0),
    },
    Knob {
        name: "omega_heave",
        get: |p| p.omega_heave,
        set: |p, v| p.omega_heave = v,
        range: (0.3, 10.0),
    },
    Knob {
        name: "omega_heave_break",
        get: |p| p.omega_heave_break,
        set: |p, v| p.omega_heave_break = v,
        range: (0.3, 10.0),
    },
    Knob {
        name: "zeta_heave",
        get: |p| p.zeta_heave,
        set: |p, v| p.zeta_heave = v,
        range: (0.5, 2.0),
    },
    Knob {
        name: "omega_roll",
        get: |p| p.omega_roll,
        set: |p, v| p.omega_roll = v,
        range: (0.2, 5.0),
    },
    Knob {
        name: "omega_pitch",
        get: |p| p.omega_pitch,
        set: |p, v| p.omega_pitch = v,
        range: (0.2, 5.0),
    },
    Knob {
        name: "k_omega",
        get: |p| p.k_omega,
        set: |p, v| p.k_omega = v,
        range: (0.0, 1.0),
    },
];

/// The predictive planner's parameters the search moves (issue 22, item 6), with their
/// ranges: how it expects the unknown future without preview (the cue now decaying per
/// axis, the decay growing with the cue's age, its trend), the weights that pull its plan home and those on its
/// accelerations. The decays span a cue
/// gone within a re-plan to one held past the horizon (1.09 s); the weights span no pull at
/// all to one that dominates a perceived error of many thresholds.
pub const PREDICTIVE_KNOBS: &[Knob] = &[
    Knob {
        name: "forecast_decay",
        get: |p| p.forecast_decay,
        set: |p, v| p.forecast_decay = v,
        range: (0.02, 3.0),
    },
    Knob {
        name: "forecast_decay_heave",
        get: |p| p.forecast_decay_heave,
        set: |p, v| p.forecast_decay_heave = v,
        range: (0.002, 1.0),
    },
    Knob {
        name: "washout_tilt",
        get: |p| p.washout_tilt,
        set: |p, v| p.washout_tilt = v,
        range: (0.0, 100.0),
    },
    Knob {
        name: "washout_heave",
        get: |p| p.washout_heave,
        set: |p, v| p.washout_heave = v,
        range: (0.0, 30.0),
    },
    Knob {
        name: "smoothing_tilt",
        get: |p| p.smoothing_tilt,
        set: |p, v| p.smoothing_tilt = v,
        range: (0.0005, 0.05),
    },
    Knob {
        name: "smoothing_heave",
        get: |p| p.smoothing_heave,
        set: |p, v| p.smoothing_heave = v,
        range: (0.0005, 0.05),
    },
    // The forecast of session 27 (src/cueing/predictive/forecast.rs): f_y's and the rates'
    // base decays, the growth of the decay with a cue's age and the trend carried forward.
    Knob {
        name: "forecast_decay_lateral",
        get: |p| p.forecast_decay_lateral,
        set: |p, v| p.forecast_decay_lateral = v,
        range: (0.02, 3.0),
    },
    Knob {
        name: "forecast_decay_rate",
        get: |p| p.forecast_decay_rate,
        set: |p, v| p.forecast_decay_rate = v,
        range: (0.02, 3.0),
    },
    Knob {
        name: "forecast_growth",
        get: |p| p.forecast_growth,
        set: |p, v| p.forecast_growth = v,
        range: (0.0, 10.0),
    },
    Knob {
        name: "forecast_growth_lateral",
        get: |p| p.forecast_growth_lateral,
        set: |p, v| p.forecast_growth_lateral = v,
        range: (0.0, 10.0),
    },
    Knob {
        name: "forecast_trend",
        get: |p| p.forecast_trend,
        set: |p, v| p.forecast_trend = v,
        range: (0.0, 1.5),
    },
    Knob {
        name: "forecast_trend_decay",
        get: |p| p.forecast_trend_decay,
        set: |p, v| p.forecast_trend_decay = v,
        range: (0.02, 1.0),
    },
];

/// The knobs of the algorithm `params` select: the washout's [`KNOBS`] or the planner's
/// [`PREDICTIVE_KNOBS`] (the objective is the same for both).
pub fn knobs_of(params: &CueingParams) -> &'static [Knob] {
    match params.algorithm {
        Algorithm::Classical => KNOBS,
        Algorithm::Predictive => PREDICTIVE_KNOBS,
    }
}

/// The largest share of a manoeuvre the guard may be active.
pub const GUARD_BUDGET: f64 = 0.05;

/// Where the cue is sustained (braking, a step steer), the dominant axis's perceived error
/// may be at most this share of no motion's (issue 11's target).
pub const SUSTAINED_TARGET: f64 = 0.6;

/// The axis whose cue dominates a manoeuvre: the largest error without motion, in units of
/// the perception thresholds.
pub fn dominant_axis(metrics: &ManoeuvreMetrics) -> usize {
    let thresholds = super::evaluation::THRESHOLDS;
    (0..metrics.no_motion.len())
        .max_by(|&a, &b| {
            let weigh = |i: usize| metrics.no_motion[i].rms_perceived_error / thresholds[i];
            weigh(a).total_cmp(&weigh(b))
        })
        .unwrap_or(0)
}

/// The dominant axis's perceived error relative to no motion's.
pub fn dominant_ratio(metrics: &ManoeuvreMetrics) -> f64 {
    let axis = dominant_axis(metrics);
    metrics.cueing[axis].rms_perceived_error
        / metrics.no_motion[axis].rms_perceived_error.max(1e-12)
}

/// How much a manoeuvre cued worse than with the parameters the search starts from costs, per
/// unit of its summed-error ratio: steep, so that a retune lowers the mean without buying it
/// by trading one manoeuvre for the others (the mean of the ratios alone gives up 0.01 on one
/// manoeuvre for 0.01 on another: on the decoupled platform it bought the bump's heave with
/// a worse lane change).
pub const REGRESSION_WEIGHT: f64 = 50.0;

/// A manoeuvre's summed perceived error relative to no motion's.
pub fn summed_ratio(metrics: &ManoeuvreMetrics) -> f64 {
    let (moving, still) = metrics.summed_error();
    moving / still.max(1e-9)
}

/// What one manoeuvre adds to the [`objective`] (before the mean over the manoeuvres): its
/// summed perceived error relative to no motion, plus penalties that make a guard above its
/// budget, an end-stop contact, a manoeuvre cued worse than no motion, a sustained one
/// (`sustained`) whose dominant axis misses [`SUSTAINED_TARGET`], or one whose ratio exceeds
/// `baseline` (its ratio with the parameters the search starts from; `None`: no such hold)
/// not worth it.
pub fn manoeuvre_cost(metrics: &ManoeuvreMetrics, sustained: bool, baseline: Option<f64>) -> f64 {
    let mut cost = 0.0;
    if sustained {
        cost += 4.0 * (dominant_ratio(metrics) - (SUSTAINED_TARGET - 0.02)).max(0.0);
    }
    let ratio = summed_ratio(metrics);
    cost += ratio;
    cost += 4.0 * (ratio - 0.97).max(0.0);
    if let Some(before) = baseline {
        cost += REGRESSION_WEIGHT * (ratio - before).max(0.0);
    }
    cost += 20.0 * (metrics.guard_active_fraction - GUARD_BUDGET).max(0.0);
    cost += 10.0 * f64::from(metrics.end_stop_contacts.min(1));
    cost
}

/// The search's objective for `metrics` of every manoeuvre: the mean of their
/// [`manoeuvre_cost`]s, each held to its `baseline` ratio (empty: none held).
pub fn objective(metrics: &[ManoeuvreMetrics], sustained: &[bool], baseline: &[f64]) -> f64 {
    let total: f64 = metrics
        .iter()
        .zip(sustained)
        .enumerate()
        .map(|(i, (m, &sustained))| manoeuvre_cost(m, sustained, baseline.get(i).copied()))
        .sum();
    total / metrics.len().max(1) as f64
}
