//! The vehicle cues the planner expects over its horizon: known (a preview of a scripted or
//! recorded drive) or extrapolated from the cues so far.
//!
//! Without preview the planner must guess the unknown future. Holding the cue now over the
//! horizon made the first trial worse than no motion on the lane change and the bump
//! (a transient taken as sustained is tilted for, then washed out as a false cue). The cue
//! now decaying to rest with one time constant (the forecast before session 27) put the
//! sustained cues against the transient ones: the decay braking and the step steer need cues
//! the lane change worse than no motion does (docs/cueing-tuning.md). The forecast here
//! tells them apart with two things the cue's history gives, per axis:
//!
//! - **persistence**: the decay grows with the time the cue has kept its sign above the
//!   perception threshold, `T = min(T₀ + γ·age³, DECAY_MAX)`: a cue held for seconds (braking,
//!   a steady turn) is expected to last, one that reverses within a second or so (a lane
//!   change's lobes) is not (the cube keeps the first second short: linear growth cost the
//!   lane change what it bought the step steer);
//! - **trend**: the plane forces' rate now, from a filtered derivative, carried forward and
//!   damped, `k·ẇ·τ_t·(1 − e^{−τ/τ_t})`, so the planner sees a reversal coming.
//!
//! Each axis has its own base decay: f_x (`forecast_decay`), f_y (`forecast_decay_lateral`),
//! the rates (`forecast_decay_rate`) and f_z (`forecast_decay_heave`, no growth, no trend: a
//! road input is over at once, and a trend on f_z cued the bump worse than no motion).

use serde::{Deserialize, Serialize};

use super::model::NW;
use crate::cueing::evaluation::{Manoeuvre, THRESHOLDS};
use crate::cueing::params::CueingParams;
use crate::cueing::washout::{FORCE_BOUND, RATE_BOUND};
use crate::cueing::VehicleCues;

/// The disturbance's axes: `[f_x, f_y, f_z − g, ω_x, ω_y]`.
const HEAVE_AXIS: usize = 2;
/// The longest decay the persistence gives, s (beyond the 1.09 s horizon a longer one hardly
/// changes the forecast).
pub const DECAY_MAX: f64 = 3.0;
/// The power of the cue's age in the decay's growth (see the module's doc).
pub const GROWTH_POWER: f64 = 3.0;
/// The time constant of the filter whose difference to the cue gives its rate, s: exact for a
/// ramp, and it keeps the 1 ms noise of a measured cue out of the trend.
pub const TREND_FILTER: f64 = 0.05;
/// The cue's age is counted to this, s (the decay is at [`DECAY_MAX`] long before).
pub const AGE_LIMIT: f64 = 100.0;

/// The disturbance of `cues`: `[f_x, f_y, f_z − g, ω_x, ω_y]`, held within the
/// washout's bounds (finite but absurd cues cannot overflow the plan).
pub fn disturbance(cues: &VehicleCues, gravity: f64) -> [f64; NW] {
    let f = cues
        .specific_force
        .map(|f| f.clamp(-FORCE_BOUND, FORCE_BOUND));
    let w = cues
        .angular_velocity
        .map(|w| w.clamp(-RATE_BOUND, RATE_BOUND));
    [f[0], f[1], f[2] - gravity, w[0], w[1]]
}

/// How the planner extrapolates the cue without preview, per axis of the disturbance (from
/// the parameters; see the module's doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// The base time constant of each axis's decay to rest, s.
    pub decay: [f64; NW],
    /// How the decay grows with the cue's age, s per s³.
    pub growth: [f64; NW],
    /// The share of each axis's rate carried forward (0: none).
    pub trend: [f64; NW],
    /// The trend's own decay, s.
    pub trend_decay: f64,
}

impl Shape {
    pub fn of(p: &CueingParams) -> Shape {
        let (x, y, rate) = (
            p.forecast_growth,
            p.forecast_growth_lateral,
            p.forecast_growth_lateral,
        );
        Shape {
            decay: [
                p.forecast_decay,
                p.forecast_decay_lateral,
                p.forecast_decay_heave,
                p.forecast_decay_rate,
                p.forecast_decay_rate,
            ],
            growth: [x, y, 0.0, rate, rate],
            trend: [p.forecast_trend, p.forecast_trend, 0.0, 0.0, 0.0],
            trend_decay: p.forecast_trend_decay,
        }
    }
}

/// What the forecast remembers of the cues so far (part of the planner's FMU state).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CueHistory {
    /// The disturbance low-passed with [`TREND_FILTER`].
    lowpass: [f64; NW],
    /// How long each axis's cue has kept its sign above its perception threshold, s.
    age: [f64; NW],
}

impl CueHistory {
    /// A vehicle at rest so far.
    pub const REST: CueHistory = CueHistory {
        lowpass: [0.0; NW],
        age: [0.0; NW],
    };

    /// Takes the disturbance `w` of one sample of `period` s; its rate now, per s.
    pub fn push(&mut self, w: &[f64; NW], period: f64) -> [f64; NW] {
        let slope = std::array::from_fn(|i| (w[i] - self.lowpass[i]) / TREND_FILTER);
        let alpha = -libm::expm1(-period / TREND_FILTER);
        for i in 0..NW {
            let kept = w[i].abs() >= THRESHOLDS[i] && w[i] * self.lowpass[i] > 0.0;
            self.age[i] = if kept {
                (self.age[i] + period).min(AGE_LIMIT)
            } else {
                0.0
            };
            self.lowpass[i] += alpha * (w[i] - self.lowpass[i]);
        }
        slope
    }

    /// Whether a decoded history is one a run can hold: finite, the filter within the
    /// cues' bounds, the ages within `[0, AGE_LIMIT]`.
    pub fn is_plausible(&self) -> bool {
        let bound = FORCE_BOUND.max(RATE_BOUND) + 20.0;
        self.lowpass
            .iter()
            .all(|y| y.is_finite() && y.abs() <= bound)
            && self.age.iter().all(|a| (0.0..=AGE_LIMIT).contains(a))
    }
}

/// The mean of `e^{−a τ}` over `[start, start + length]` (`a ≥ 0`, 1/s).
fn mean_exp(a: f64, start: f64, length: f64) -> f64 {
    let x = a * length;
    if x < 1e-12 {
        return libm::exp(-a * start);
    }
    libm::exp(-a * start) * -libm::expm1(-x) / x
}

/// The cue now `now` with its rate `slope` (per s) and the history's ages, extrapolated per
/// axis as `w(τ) = w₀·e^{−τ/T} + k·ẇ₀·τ_t·(1 − e^{−τ/τ_t})`, `T` grown with the cue's age,
/// averaged over each block of `lengths` (exactly). No allocation: it runs once per re-plan.
pub fn extrapolated(
    now: &[f64; NW],
    slope: &[f64; NW],
    history: &CueHistory,
    shape: &Shape,
    lengths: &[f64],
    out: &mut [[f64; NW]],
) {
    let rates: [f64; NW] = std::array::from_fn(|i| {
        let grown = shape.decay[i] + shape.growth[i] * libm::pow(history.age[i], GROWTH_POWER);
        1.0 / grown.min(DECAY_MAX.max(shape.decay[i]))
    });
    let tt = shape.trend_decay;
    let mut start = 0.0;
    for (&length, w) in lengths.iter().zip(out.iter_mut()) {
        let ramp = tt * (1.0 - mean_exp(1.0 / tt, start, length));
        *w = std::array::from_fn(|i| {
            let level = now[i] * mean_exp(rates[i], start, length);
            if i == HEAVE_AXIS {
                level
            } else {
                level + shape.trend[i] * slope[i] * ramp
            }
        });
        start += length;
    }
}

/// Points per block at which a preview is averaged.
const PREVIEW_POINTS: usize = 5;

/// How far ahead, s, the previewed vertical specific force counts in full; beyond it, it
/// fades linearly to nothing at the horizon's end. Why: the plan must be at rest at the
/// horizon's end, so a road input that has just entered the horizon (the bump, 0.4 s long,
/// first seen 1 s ahead) is planned as if it had to be ridden and stopped within the last
/// blocks, and the planner moves the heave at once, abruptly (a false f_z cue of up to
/// 1 m/s² at the drive's start, over half of the previewed bump's perceived f_z error). Faded,
/// it is taken up gradually as it comes closer. Measured (`platform cueing --set
/// gravity=9.81 --set algorithm=2 --preview`, summed ratio): the bump 0.267 with no fade,
/// 0.245 fading from 0.8 s, 0.233 from 0.6 s, 0.226 from 0.4 s, 0.223 from 0.2 s; braking,
/// lane change and step steer within 0.001 of their unfaded figures throughout. Fading the
/// horizontal cues too costs those: from 0.4 s braking 0.288 → 0.355.
pub const VERTICAL_PREVIEW_FULL: f64 = 0.4;

/// How far ahead of the planner's clock the preview is read, s: the platform follows its
/// references `ω³/(s + ω)³` (ω = 400 rad/s, src/analysis/response_model.rs), 3/ω = 7.5 ms
/// late, and the planner's model takes it as the identity (src/cueing/predictive/model.rs),
/// so a plan against the cues now reaches the driver 7.5 ms after them. Against the cues
/// 7.5 ms ahead it reaches them on time. Measured (`platform cueing --set gravity=9.81
/// --set algorithm=2 --preview`, with the planner's rate share 1 and the tilt channels'
/// cost after the horizon): the bump 0.152 → 0.147 (f_z's RMS perceived error 0.0124 →
/// 0.0119; on time, the bump's ±3 m/s² at 2.5 Hz were cued about 14 ms late, an error of
/// ±0.04 m/s² perceived); 14 ms gave 0.145 but braking 0.290 (0.288 without the lead);
/// braking, lane change and step steer move by at most 0.003. Without preview the future
/// is not known, so there is no lead.
pub const PREVIEW_LEAD: f64 = 0.0075;

/// The recorded cues from `t` + [`PREVIEW_LEAD`] on, averaged over each block (held past the
/// recording's end), the vertical one faded beyond [`VERTICAL_PREVIEW_FULL`].
pub fn previewed(
    preview: &Manoeuvre,
    t: f64,
    gravity: f64,
    lengths: &[f64],
    cursor: &mut usize,
    out: &mut [[f64; NW]],
) {
    let t = t + PREVIEW_LEAD;
    let mut start = t;
    let horizon: f64 = lengths.iter().sum();
    // The cursor moves to `t`; the blocks' points, later, search on from there.
    preview.at(t, cursor);
    let mut local = *cursor;
    for (length, w) in lengths.iter().zip(out.iter_mut()) {
        let mut sum = [0.0; NW];
        for i in 0..PREVIEW_POINTS {
            let at = start + length * (i as f64 + 0.5) / PREVIEW_POINTS as f64;
            let cue = disturbance(&preview.at(at, &mut local), gravity);
            for (s, c) in sum.iter_mut().zip(cue) {
                *s += c;
            }
        }
        let vertical = vertical_fade(start - t + 0.5 * length, horizon);
        *w = std::array::from_fn(|i| {
            let fade = if i == 2 { vertical } else { 1.0 };
            fade * sum[i] / PREVIEW_POINTS as f64
        });
        start += length;
    }
}

/// The weight of the previewed vertical cue `ahead` s ahead in a horizon of `horizon` s: 1
/// up to [`VERTICAL_PREVIEW_FULL`], falling linearly to 0 at the horizon's end.
fn vertical_fade(ahead: f64, horizon: f64) -> f64 {
    if ahead <= VERTICAL_PREVIEW_FULL || horizon <= VERTICAL_PREVIEW_FULL {
        1.0
    } else {
        ((horizon - ahead) / (horizon - VERTICAL_PREVIEW_FULL)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant previewed drive: the horizontal cues and the rates are the drive's over the
    /// whole horizon; the vertical one is the drive's up to VERTICAL_PREVIEW_FULL ahead, then
    /// falls with the blocks' distance, to less than a fifth of it in the last block.
    #[test]
    fn the_preview_fades_only_the_vertical_cue_far_ahead() {
        let cues = VehicleCues {
            specific_force: [1.0, -2.0, 9.81 + 3.0],
            angular_velocity: [0.1, -0.2, 0.0],
        };
        let drive = Manoeuvre {
            name: "constant".into(),
            samples: (0..2000).map(|k| (k as f64 * 1e-3, cues)).collect(),
        };
        let lengths = [
            0.01, 0.01, 0.03, 0.03, 0.07, 0.07, 0.07, 0.16, 0.16, 0.16, 0.16, 0.16,
        ];
        let mut out = [[0.0; NW]; 12];
        let mut cursor = 0;
        previewed(&drive, 0.2, 9.81, &lengths, &mut cursor, &mut out);
        let mut start = 0.0;
        let mut last_vertical = f64::INFINITY;
        for (w, length) in out.iter().zip(lengths) {
            for (i, want) in [(0, 1.0), (1, -2.0), (3, 0.1), (4, -0.2)] {
                assert!((w[i] - want).abs() < 1e-12, "{i}: {}", w[i]);
            }
            let middle = start + 0.5 * length;
            if middle <= VERTICAL_PREVIEW_FULL {
                assert!((w[2] - 3.0).abs() < 1e-12, "{middle}: {}", w[2]);
            } else {
                assert!(w[2] < 3.0 && w[2] <= last_vertical, "{middle}: {}", w[2]);
            }
            last_vertical = w[2];
            start += length;
        }
        assert!(out[11][2] < 0.6, "{}", out[11][2]);
    }

    fn shape(decay: f64, growth: f64, trend: f64) -> Shape {
        Shape {
            decay: [decay, decay, 0.1, decay, decay],
            growth: [growth, growth, 0.0, growth, growth],
            trend: [trend, trend, 0.0, 0.0, 0.0],
            trend_decay: 0.2,
        }
    }

    /// Without growth or trend the forecast is the cue decaying exponentially (the forecast
    /// before session 27), averaged over each block.
    #[test]
    fn without_history_the_forecast_averages_the_exponential() {
        let lengths = [0.1, 0.2];
        let mut out = [[0.0; NW]; 2];
        let now = [1.0, 2.0, 3.0, 0.0, 0.0];
        extrapolated(
            &now,
            &[5.0; NW],
            &CueHistory::REST,
            &shape(0.5, 1.0, 0.0),
            &lengths,
            &mut out,
        );
        let mean0 = 0.5 * (1.0 - (-0.2f64).exp()) / 0.1;
        assert!((out[0][0] - mean0).abs() < 1e-12);
        assert!((out[0][1] - 2.0 * mean0).abs() < 1e-12);
        let vertical = 0.1 * (1.0 - (-1.0f64).exp()) / 0.1;
        assert!((out[0][2] - 3.0 * vertical).abs() < 1e-12);
        let mean1 = 0.5 * ((-0.2f64).exp() - (-0.6f64).exp()) / 0.2;
        assert!((out[1][0] - mean1).abs() < 1e-12);
    }

    /// The trend adds `k·ẇ·τ_t·(1 − e^{−τ/τ_t})` averaged over each block (checked by
    /// quadrature), on the plane forces only; the history's rate is exact for a ramp.
    #[test]
    fn the_trend_carries_a_ramp_forward_on_the_plane_forces() {
        let period = 1e-3;
        let mut history = CueHistory::REST;
        let mut slope = [0.0; NW];
        // A ramp of 2 per s on every axis, long enough for the filter to settle.
        for n in 0..2000 {
            slope = history.push(&[2.0 * n as f64 * period; NW], period);
        }
        // The filter's lag of a ramp, `r·h/α` (α its gain per sample), over its time
        // constant: the ramp's rate to within h/(2·TREND_FILTER), 1 % at 1 ms.
        let alpha = -(-period / TREND_FILTER).exp_m1();
        let rate = 2.0 * period / (alpha * TREND_FILTER);
        assert!((rate - 2.0).abs() < 2.0 * 0.0101);
        for s in slope {
            assert!((s - rate).abs() < 1e-9, "the rate of a ramp: {s}");
        }
        let lengths = [0.05, 0.3];
        let mut with = [[0.0; NW]; 2];
        let mut without = [[0.0; NW]; 2];
        let now = [0.0; NW];
        extrapolated(
            &now,
            &slope,
            &history,
            &shape(0.5, 0.0, 0.5),
            &lengths,
            &mut with,
        );
        extrapolated(
            &now,
            &slope,
            &history,
            &shape(0.5, 0.0, 0.0),
            &lengths,
            &mut without,
        );
        let mut start = 0.0;
        for (k, &length) in lengths.iter().enumerate() {
            let points = 10_000;
            let mean = (0..points)
                .map(|j| {
                    let t = start + length * (j as f64 + 0.5) / points as f64;
                    0.5 * rate * 0.2 * (1.0 - (-t / 0.2f64).exp())
                })
                .sum::<f64>()
                / points as f64;
            for i in [0, 1] {
                assert!(
                    (with[k][i] - without[k][i] - mean).abs() < 1e-8,
                    "block {k} axis {i}"
                );
            }
            for i in [2, 3, 4] {
                assert_eq!(with[k][i], without[k][i], "block {k} axis {i} has no trend");
            }
            start += length;
        }
    }

    /// A cue held above its threshold ages and its decay grows (to `DECAY_MAX`); one below
    /// its threshold, or one that changes sign, starts again.
    #[test]
    fn a_held_cue_is_expected_to_last_and_a_reversed_one_is_not() {
        let period = 1e-3;
        // The f_y forecast of a second block of 1 ns after one of 1 s is e^{−1/T}.
        let decay_of = |history: &CueHistory| {
            let mut out = [[0.0; NW]; 2];
            let shape = shape(0.2, 0.4, 0.0);
            extrapolated(
                &[1.0; NW],
                &[0.0; NW],
                history,
                &shape,
                &[1.0, 1e-9],
                &mut out,
            );
            -1.0 / out[1][1].ln()
        };
        let mut history = CueHistory::REST;
        for _ in 0..1000 {
            history.push(&[0.5, 0.5, 0.5, 0.1, 0.1], period);
        }
        // 1 s held (less the samples the filter took to take the sign): 0.2 + 0.4·age³.
        let age = history.age[1];
        assert!(age > 0.99 && age <= 1.0, "{age}");
        let expected = 0.2 + 0.4 * age.powi(3);
        assert!((decay_of(&history) - expected).abs() < 1e-6);
        for _ in 0..3000 {
            history.push(&[0.5, 0.5, 0.5, 0.1, 0.1], period);
        }
        assert!((decay_of(&history) - DECAY_MAX).abs() < 1e-6);
        // Below the threshold (0.1 m/s²): no age.
        history.push(&[0.05, 0.05, 0.5, 0.1, 0.1], period);
        assert_eq!(history.age[1], 0.0);
        assert!((decay_of(&history) - 0.2).abs() < 1e-6);
        // Reversed: the filter still has the old sign, so no age.
        let mut reversed = CueHistory::REST;
        for _ in 0..1000 {
            reversed.push(&[0.5; NW], period);
        }
        reversed.push(&[-0.5; NW], period);
        assert_eq!(reversed.age, [0.0; NW]);
        assert!(reversed.is_plausible());
    }
}
