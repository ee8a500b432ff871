//! The vehicle cues the planner expects over its horizon: known (a preview of a scripted or
//! recorded drive) or predicted from the cue now.
//!
//! Without preview the planner must guess the unknown future. Holding the cue now over the
//! horizon made the first trial worse than no motion on the lane change and the bump
//! (a transient taken as sustained is tilted for, then washed out as a false cue); the guess
//! here is the cue now decaying exponentially to rest with `forecast_decay` (s): the planner
//! cues what it sees at once, and plans to be back, at rest, for whatever comes.

use super::model::NW;
use crate::cueing::evaluation::Manoeuvre;
use crate::cueing::washout::{FORCE_BOUND, RATE_BOUND};
use crate::cueing::VehicleCues;

/// The model's disturbance of `cues`: `[f_x, f_y, f_z − g, ω_x, ω_y]`, held within the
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

/// The cue now decaying with time constant `decay` s (`decay_heave` for f_z), averaged over
/// each block.
pub fn decaying(
    now: &[f64; NW],
    decay: f64,
    decay_heave: f64,
    lengths: &[f64],
    out: &mut [[f64; NW]],
) {
    // The mean of e^{−t/τ} over [start, start + length].
    let mean = |tau: f64, start: f64, length: f64| {
        tau * (libm::exp(-start / tau) - libm::exp(-(start + length) / tau)) / length
    };
    let mut start = 0.0;
    for (&length, w) in lengths.iter().zip(out.iter_mut()) {
        let (plane, vertical) = (mean(decay, start, length), mean(decay_heave, start, length));
        *w = std::array::from_fn(|i| now[i] * if i == 2 { vertical } else { plane });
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

/// The recorded cues from `t` on, averaged over each block (held past the recording's end),
/// the vertical one faded beyond [`VERTICAL_PREVIEW_FULL`].
pub fn previewed(
    preview: &Manoeuvre,
    t: f64,
    gravity: f64,
    lengths: &[f64],
    cursor: &mut usize,
    out: &mut [[f64; NW]],
) {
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

    #[test]
    fn the_decaying_forecast_averages_the_exponential() {
        let lengths = [0.1, 0.2];
        let mut out = [[0.0; NW]; 2];
        decaying(&[1.0, 2.0, 3.0, 0.0, 0.0], 0.5, 0.1, &lengths, &mut out);
        let mean0 = 0.5 * (1.0 - (-0.2f64).exp()) / 0.1;
        assert!((out[0][0] - mean0).abs() < 1e-12);
        assert!((out[0][1] - 2.0 * mean0).abs() < 1e-12);
        let vertical = 0.1 * (1.0 - (-1.0f64).exp()) / 0.1;
        assert!((out[0][2] - 3.0 * vertical).abs() < 1e-12);
        let mean1 = 0.5 * ((-0.2f64).exp() - (-0.6f64).exp()) / 0.2;
        assert!((out[1][0] - mean1).abs() < 1e-12);
    }
}
