//! Choosing the washout's gains for SIMPRO's workspace (issues 11 and 18): a Nelder–Mead
//! search that minimises the summed RMS perceived error over the manoeuvres, each relative to
//! the same manoeuvre without motion, with the guard active at most 5 % of the time, no end
//! stop touched, and no manoeuvre cued worse than with the parameters it starts from.
//! Rerunnable: `platform cueing --tune` prints the parameters it found.

use super::evaluation::Manoeuvre;
use super::evaluation::{evaluate, Chain, ManoeuvreMetrics};
use super::params::CueingParams;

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

/// The search's objective for `metrics` of every manoeuvre: the mean of each manoeuvre's
/// summed perceived error relative to no motion, plus penalties that make a guard above its
/// budget, an end-stop contact, a manoeuvre cued worse than no motion, a sustained one
/// (`sustained`) whose dominant axis misses [`SUSTAINED_TARGET`], or one whose ratio exceeds
/// its `baseline` (the ratio with the parameters the search starts from; empty: none) not
/// worth it.
pub fn objective(metrics: &[ManoeuvreMetrics], sustained: &[bool], baseline: &[f64]) -> f64 {
    let mut total = 0.0;
    for (i, (m, &sustained)) in metrics.iter().zip(sustained).enumerate() {
        if sustained {
            total += 4.0 * (dominant_ratio(m) - (SUSTAINED_TARGET - 0.02)).max(0.0);
        }
        let ratio = summed_ratio(m);
        total += ratio;
        total += 4.0 * (ratio - 0.97).max(0.0);
        if let Some(&before) = baseline.get(i) {
            total += REGRESSION_WEIGHT * (ratio - before).max(0.0);
        }
        total += 20.0 * (m.guard_active_fraction - GUARD_BUDGET).max(0.0);
        total += 10.0 * f64::from(m.end_stop_contacts.min(1));
    }
    total / metrics.len().max(1) as f64
}

/// The result of a search.
pub struct Tuned {
    pub params: CueingParams,
    pub objective: f64,
    pub evaluations: u32,
}

/// Nelder–Mead from `start` over [`KNOBS`] (each scaled to [0, 1] of its range), for at most
/// `evaluations` runs of the chain (and the few that give the start's own ratios), in two
/// stages of half the budget each: the [`objective`] alone, to find where it is low, then
/// from the better of that point and the start with every manoeuvre held to its ratio at the
/// start. Each stage restarts the simplex from its best point when it has collapsed.
pub fn tune(
    manoeuvres: &[Manoeuvre],
    sustained: &[bool],
    start: &Chain,
    evaluations: u32,
) -> Result<Tuned, String> {
    let to_unit = |p: &CueingParams| -> Vec<f64> {
        KNOBS
            .iter()
            .map(|k| (((k.get)(p) - k.range.0) / (k.range.1 - k.range.0)).clamp(0.0, 1.0))
            .collect()
    };
    let from_unit = |x: &[f64]| -> CueingParams {
        let mut p = start.cueing;
        for (k, &u) in KNOBS.iter().zip(x) {
            (k.set)(
                &mut p,
                k.range.0 + u.clamp(0.0, 1.0) * (k.range.1 - k.range.0),
            );
        }
        p
    };
    // Every manoeuvre's ratio with the parameters as given: the search may not make one
    // worse (see [`REGRESSION_WEIGHT`]).
    let baseline: Vec<f64> = manoeuvres
        .iter()
        .map(|m| evaluate(m, start).map(|metrics| summed_ratio(&metrics)))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("the starting parameters: {e}"))?;
    let count = std::cell::Cell::new(0u32);
    let cost = |x: &[f64], baseline: &[f64]| -> f64 {
        count.set(count.get() + 1);
        let chain = Chain {
            cueing: from_unit(x),
            ..*start
        };
        let metrics: Result<Vec<_>, _> = manoeuvres.iter().map(|m| evaluate(m, &chain)).collect();
        match metrics {
            Ok(metrics) => objective(&metrics, sustained, baseline),
            Err(_) => f64::INFINITY,
        }
    };
    let x0 = to_unit(&start.cueing);
    let explore = |x: &[f64]| cost(x, &[]);
    let mut explored = (x0.clone(), explore(&x0));
    search(&explore, &mut explored, || count.get() >= evaluations / 2);
    let hold = |x: &[f64]| cost(x, &baseline);
    let (at_start, at_explored) = (hold(&x0), hold(&explored.0));
    let mut best = if at_explored < at_start {
        (explored.0, at_explored)
    } else {
        (x0, at_start)
    };
    search(&hold, &mut best, || count.get() >= evaluations);
    Ok(Tuned {
        params: from_unit(&best.0),
        objective: best.1,
        evaluations: count.get(),
    })
}

/// Nelder–Mead from `best` until `done()`, restarted from the best point whenever its
/// simplex has collapsed (a collapsed simplex stops moving long before a minimum); `best`
/// is the best point found and its cost.
fn search(cost: &dyn Fn(&[f64]) -> f64, best: &mut (Vec<f64>, f64), done: impl Fn() -> bool) {
    while !done() {
        let found = nelder_mead(cost, best.clone(), RESTART_STEP, &done);
        if found.1 < best.1 {
            *best = found;
        }
    }
}

/// The size of a fresh simplex, in units of each knob's range.
const RESTART_STEP: f64 = 0.2;

/// The simplex has collapsed when no vertex is farther than this from the best, in units of
/// each knob's range.
const COLLAPSED: f64 = 1e-3;

/// Nelder–Mead on [0, 1]ⁿ from `start` (its point and cost) with a simplex of `step`, until
/// the simplex collapses or `done()`; the best point and its cost.
fn nelder_mead(
    cost: &dyn Fn(&[f64]) -> f64,
    start: (Vec<f64>, f64),
    step: f64,
    done: &dyn Fn() -> bool,
) -> (Vec<f64>, f64) {
    let n = start.0.len();
    let x0 = start.0.clone();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push(start);
    for i in 0..n {
        let mut x = x0.clone();
        x[i] = if x[i] > 0.5 { x[i] - step } else { x[i] + step };
        let f = cost(&x);
        simplex.push((x, f));
    }
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = simplex[1..]
            .iter()
            .flat_map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()))
            .fold(0.0f64, f64::max);
        if done() || spread < COLLAPSED {
            break;
        }
        let worst = simplex[n].clone();
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|(x, _)| x[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|j| (centroid[j] + t * (worst.0[j] - centroid[j])).clamp(0.0, 1.0))
                .collect()
        };
        let reflected = along(-1.0);
        let fr = cost(&reflected);
        if fr < simplex[0].1 {
            let expanded = along(-2.0);
            let fe = cost(&expanded);
            simplex[n] = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            let contracted = along(0.5);
            let fc = cost(&contracted);
            if fc < worst.1 {
                simplex[n] = (contracted, fc);
            } else {
                // Shrink towards the best.
                let best = simplex[0].0.clone();
                for entry in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = (0..n).map(|j| 0.5 * (best[j] + entry.0[j])).collect();
                    let f = cost(&x);
                    *entry = (x, f);
                }
            }
        }
    }
    simplex.swap_remove(0)
}
