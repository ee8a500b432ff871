//! Keeping joint set-points inside the stroke range.

/// Joint set-points from inverse-kinematics strokes, limited to `[0, stroke]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Clamped {
    pub q_ref: [f64; 3],
    /// Legs whose stroke was outside the range (or not finite).
    pub outside: [bool; 3],
}

/// Clamps `strokes` to `[0, stroke]`; a non-finite stroke keeps that leg's `last_valid`.
/// Run at every joint-mode sample, so written with plain compares: `s.clamp(0.0, stroke)`
/// would also check its bounds each time (and panic on a NaN `stroke`).
#[inline]
pub(super) fn clamp_strokes(strokes: &[f64; 3], stroke: f64, last_valid: &[f64; 3]) -> Clamped {
    let mut q_ref = *last_valid;
    let mut outside = [false; 3];
    for leg in 0..3 {
        let s = strokes[leg];
        outside[leg] = !(0.0..=stroke).contains(&s);
        if s.is_finite() {
            q_ref[leg] = if s < 0.0 {
                0.0
            } else if s > stroke {
                stroke
            } else {
                s
            };
        }
    }
    Clamped { q_ref, outside }
}

/// Total distance of `strokes` outside `[0, stroke]`, m; infinite if any is not finite.
///
/// Used to tell whether a task-integrator increment moves the command further out of the
/// workspace (refused: that is windup) or back towards it (accepted).
pub(super) fn violation(strokes: &[f64; 3], stroke: f64) -> f64 {
    strokes.iter().fold(0.0, |sum, &s| {
        if s.is_finite() {
            sum + (-s).max(0.0) + (s - stroke).max(0.0)
        } else {
            f64::INFINITY
        }
    })
}

pub(super) fn inside(strokes: &[f64; 3], stroke: f64) -> bool {
    strokes.iter().all(|s| (0.0..=stroke).contains(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_and_flags_each_leg() {
        let c = clamp_strokes(&[-0.1, 0.3, 0.7], 0.5, &[0.25; 3]);
        assert_eq!(c.q_ref, [0.0, 0.3, 0.5]);
        assert_eq!(c.outside, [true, false, true]);
        let c = clamp_strokes(&[f64::NAN, 0.5, 0.0], 0.5, &[0.2, 0.25, 0.25]);
        assert_eq!(c.q_ref, [0.2, 0.5, 0.0]);
        assert_eq!(c.outside, [true, false, false]);
    }

    /// The plain compares give what `f64::clamp` gives, for every kind of stroke.
    #[test]
    fn clamping_is_f64_clamp() {
        let strokes = [
            -1.0,
            -0.0,
            0.0,
            1e-300,
            0.25,
            0.5,
            0.5 + f64::EPSILON,
            7.0,
            f64::MAX,
            -f64::MAX,
        ];
        for s in strokes {
            let c = clamp_strokes(&[s; 3], 0.5, &[0.1; 3]);
            assert_eq!(c.q_ref[0].to_bits(), s.clamp(0.0, 0.5).to_bits(), "{s}");
        }
    }

    #[test]
    fn violation_measures_the_distance_outside() {
        assert_eq!(violation(&[0.1, 0.2, 0.5], 0.5), 0.0);
        assert!((violation(&[-0.1, 0.2, 0.7], 0.5) - 0.3).abs() < 1e-15);
        assert_eq!(violation(&[f64::INFINITY, 0.2, 0.3], 0.5), f64::INFINITY);
        assert!(inside(&[0.0, 0.5, 0.25], 0.5));
        assert!(!inside(&[0.0, 0.5, f64::NAN], 0.5));
    }
}
