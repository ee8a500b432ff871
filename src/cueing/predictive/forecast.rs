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

/// The recorded cues from `t` on, averaged over each block (held past the recording's end).
pub fn previewed(
    preview: &Manoeuvre,
    t: f64,
    gravity: f64,
    lengths: &[f64],
    cursor: &mut usize,
    out: &mut [[f64; NW]],
) {
    let mut start = t;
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
        *w = sum.map(|s| s / PREVIEW_POINTS as f64);
        start += length;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
