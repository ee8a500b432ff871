use super::{Geometry, KinematicsError, LegEvaluation, Pose};

/// Newton stops when every leg-length residual is below this times the longest leg (at
/// least 1 m): a few dozen ulps, so the pose does not depend (beyond ~1e-14) on where the
/// warm start came from, on any size of platform. `certainly_converged` spends half of it
/// on the Taylor remainder and leaves half (5e-15 m per metre) for the rounding of the two
/// length evaluations, about 2–4e-15 today: lowering this needs that budget revisited.
pub const FK_RESIDUAL_TOLERANCE: f64 = 1e-14;
/// A residual within this many tolerances that no Newton step can reduce is rounding noise
/// of the lengths themselves: accepted as converged rather than reported as a failure.
const ROUNDING_FLOOR: f64 = 100.0;
/// Newton gives up after this many iterations; from a warm start it needs one to three.
pub const FK_MAX_ITERATIONS: u32 = 30;
/// Strokes this far outside `[0, stroke]` are still accepted, to absorb rounding, m.
const WORKSPACE_SLACK: f64 = 1e-9;
/// A relative Jacobian determinant below this is treated as singular.
const SINGULAR_DETERMINANT: f64 = 1e-10;

/// A converged forward-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkSolution {
    pub pose: Pose,
    /// Newton iterations used (Jacobian solves); 0 when the warm start already fits.
    pub iterations: u32,
    /// Poses Newton evaluated after the warm start (landings and step halvings); 0 when
    /// every step it took was certified converged from its size.
    pub evaluations: u32,
    /// The mechanism evaluated at `pose`, the start of the next solve in a simulation; `None`
    /// when the last Newton step was certified converged without evaluating where it landed.
    pub evaluation: Option<LegEvaluation>,
}

/// Forward kinematics: the pose whose strokes (as the sensors read them) are `strokes`.
///
/// Newton's method on `L(x) = L_measured` with the analytic Jacobian, started from
/// `warm_start` (the last pose, in a simulation), with step halving whenever a full step
/// would increase the residual, so that a poor start cannot run away.
pub fn forward_kinematics(
    geometry: &Geometry,
    strokes: &[f64; 3],
    warm_start: &Pose,
) -> Result<FkSolution, KinematicsError> {
    forward_kinematics_from(geometry, strokes, &geometry.evaluate(warm_start))
}

/// [`forward_kinematics`] from a warm start already evaluated, typically the `evaluation` of
/// the previous solution: a simulation step then evaluates only the poses Newton visits.
pub fn forward_kinematics_from(
    geometry: &Geometry,
    strokes: &[f64; 3],
    warm_start: &LegEvaluation,
) -> Result<FkSolution, KinematicsError> {
    for (leg, &s) in strokes.iter().enumerate() {
        if !s.is_finite() {
            return Err(KinematicsError::NonFinite { what: "stroke" });
        }
        if s < -WORKSPACE_SLACK || s > geometry.stroke + WORKSPACE_SLACK {
            return Err(KinematicsError::OutOfWorkspace {
                leg,
                stroke: s,
                max: geometry.stroke,
            });
        }
    }
    if !warm_start.pose().is_finite() {
        return Err(KinematicsError::NonFinite {
            what: "warm-start pose",
        });
    }
    let target: [f64; 3] = std::array::from_fn(|i| geometry.length_of_stroke(i, strokes[i]));
    let residual_of =
        |at: &LegEvaluation| -> [f64; 3] { std::array::from_fn(|i| at.lengths()[i] - target[i]) };
    let max_abs = |r: &[f64; 3]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));

    let tolerance = FK_RESIDUAL_TOLERANCE * target.iter().fold(1.0f64, |m, l| m.max(l.abs()));
    let mut current = *warm_start;
    let mut residual = residual_of(&current);
    let mut norm = max_abs(&residual);
    let mut iterations = 0;
    let mut evaluations = 0;
    while norm > tolerance {
        if iterations >= FK_MAX_ITERATIONS || !norm.is_finite() {
            return Err(KinematicsError::NotConverged {
                iterations,
                residual: norm,
            });
        }
        iterations += 1;
        let pose = *current.pose();
        let jacobian = geometry.jacobian(&current);
        let step = newton_step(&jacobian, &residual).ok_or(KinematicsError::Singular { pose })?;
        let landed = Pose::new(
            pose.roll - step[0],
            pose.pitch - step[1],
            pose.heave - step[2],
        );
        if within_tilt_range(&landed)
            && certainly_converged(
                geometry, &current, &residual, &jacobian, &step, &landed, tolerance,
            )
        {
            return Ok(FkSolution {
                pose: landed,
                iterations,
                evaluations,
                evaluation: None,
            });
        }
        let mut factor = 1.0;
        loop {
            let candidate = geometry.evaluate(&Pose::new(
                pose.roll - factor * step[0],
                pose.pitch - factor * step[1],
                pose.heave - factor * step[2],
            ));
            evaluations += 1;
            let candidate_residual = residual_of(&candidate);
            let candidate_norm = max_abs(&candidate_residual);
            if candidate_norm >= norm && factor < 1e-6 && norm <= ROUNDING_FLOOR * tolerance {
                return Ok(FkSolution {
                    pose: *current.pose(),
                    iterations,
                    evaluations,
                    evaluation: Some(current),
                });
            }
            if candidate_norm < norm || factor < 1e-6 {
                current = candidate;
                residual = candidate_residual;
                norm = candidate_norm;
                break;
            }
            factor *= 0.5;
        }
        if !within_tilt_range(current.pose()) {
            return Err(KinematicsError::NotConverged {
                iterations,
                residual: norm,
            });
        }
    }
    Ok(FkSolution {
        pose: *current.pose(),
        iterations,
        evaluations,
        evaluation: Some(current),
    })
}

/// A pose past ±90° of tilt is not on the mechanism's branch: Newton has run away.
fn within_tilt_range(pose: &Pose) -> bool {
    pose.roll.abs() <= std::f64::consts::FRAC_PI_2
        && pose.pitch.abs() <= std::f64::consts::FRAC_PI_2
}

/// Whether the full Newton step from `at` (residual `residual`, Jacobian `jacobian`) to
/// `landed` certainly ends within half of `tolerance`, proved from the size of the step
/// instead of evaluating the mechanism at `landed` (two sines, two cosines and three square
/// roots, a third of a plant step). From a warm start extrapolated over 1 ms the step is
/// ~1e-8 and the bound ~1e-16 m.
///
/// Taylor's theorem with the second-order remainder: `L_i(x − s) = L_i(x) − J_i·s + ½ sᵀH_i s`
/// with `H_i` the Hessian of `‖d_i‖` somewhere on the segment, and
/// `|sᵀH_i s| ≤ ‖Dd_i·s‖²/‖d_i‖ + ‖D²d_i[s, s]‖`. For `d = p + R_y(φ)R_x(θ)b − a` the
/// derivatives of `R·b` by θ or φ, first or second, have norm at most `‖b‖`, and heave
/// enters linearly, so with `α = |s_θ| + |s_φ|`: `‖Dd·s‖ ≤ ‖b‖α + |s_h|` and
/// `‖D²d[s, s]‖ ≤ ‖b‖α²`. Along the segment `‖d_i‖ ≥ L_i(x) − ‖Dd·s‖`, required to stay
/// within 1/64 of the shortest leg at `x`. The linear part `r − J·s`, with the roundings of
/// the Jacobian, the step and `x − s`, is bounded with a few ulps. Evaluating the lengths
/// rounds by about ten ulps of a metre (≲ 2.5e-15 m at `x` and at `landed` together), which
/// the other half of the tolerance covers: the residual Newton's own check would compute at
/// `landed` is below `tolerance`, and the result is the pose that check would accept.
fn certainly_converged(
    geometry: &Geometry,
    at: &LegEvaluation,
    residual: &[f64; 3],
    jacobian: &[[f64; 3]; 3],
    step: &[f64; 3],
    landed: &Pose,
    tolerance: f64,
) -> bool {
    const ULPS: f64 = 16.0 * f64::EPSILON;
    let reach = geometry
        .platform_joints
        .iter()
        .fold(0.0f64, |m, [x, y, z]| m.max(x * x + y * y + z * z))
        .sqrt();
    let angular = step[0].abs() + step[1].abs();
    let moved = reach * angular + step[2].abs();
    let shortest = at.lengths().iter().fold(f64::INFINITY, |m, &l| m.min(l));
    // Written so that a NaN anywhere refuses the certificate.
    let legs_stay_long = 64.0 * moved <= shortest;
    if !legs_stay_long {
        return false;
    }
    // ½·(moved²/(63/64·shortest) + reach·α²), times `shortest` to leave out the division.
    let remainder_times_shortest =
        0.5 * (moved * moved * (64.0 / 63.0) + reach * angular * angular * shortest);
    let landed = landed.to_array();
    let mut linear = 0.0f64;
    for (row, &r) in jacobian.iter().zip(residual) {
        let predicted = row[0] * step[0] + row[1] * step[1] + row[2] * step[2];
        let magnitude: f64 = r.abs() + (0..3).map(|k| (row[k] * step[k]).abs()).sum::<f64>();
        let rounding_of_landed: f64 = (0..3).map(|k| (row[k] * landed[k]).abs()).sum();
        linear = linear.max((r - predicted).abs() + ULPS * (magnitude + rounding_of_landed));
    }
    let budget = 0.5 * tolerance;
    linear <= budget && remainder_times_shortest <= (budget - linear) * shortest
}

/// The Newton step `J⁻¹·r` by Cramer's rule, or `None` when `J` (rows) is singular relative
/// to the scale of its heave column. One division rather than a whole inverse's nine:
/// divisions and square roots share one unit, and a plant step waits on them.
fn newton_step(j: &[[f64; 3]; 3], r: &[f64; 3]) -> Option<[f64; 3]> {
    let [[m11, m12, m13], [m21, m22, m23], [m31, m32, m33]] = *j;
    // The adjugate, whose first column holds the cofactors of the first row.
    let adjugate = [
        [
            m22 * m33 - m23 * m32,
            m13 * m32 - m12 * m33,
            m12 * m23 - m13 * m22,
        ],
        [
            m23 * m31 - m21 * m33,
            m11 * m33 - m13 * m31,
            m13 * m21 - m11 * m23,
        ],
        [
            m21 * m32 - m22 * m31,
            m12 * m31 - m11 * m32,
            m11 * m22 - m12 * m21,
        ],
    ];
    let determinant = m11 * adjugate[0][0] + m12 * adjugate[1][0] + m13 * adjugate[2][0];
    // `|det| / ‖heave column‖³ ≤ SINGULAR_DETERMINANT`, squared: no square root or division
    // on the way to the step. A NaN determinant counts as singular too.
    let column = m13 * m13 + m23 * m23 + m33 * m33;
    let threshold = SINGULAR_DETERMINANT * SINGULAR_DETERMINANT * column * column * column;
    let regular = determinant * determinant > threshold;
    if !regular {
        return None;
    }
    let inverse_determinant = 1.0 / determinant;
    Some(adjugate.map(|row| (row[0] * r[0] + row[1] * r[1] + row[2] * r[2]) * inverse_determinant))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::GeometryParams;

    fn grid() -> impl Iterator<Item = Pose> {
        let angles = [-10.0f64, -5.0, -1.0, 0.0, 2.5, 7.0, 10.0];
        let heaves = [-0.1, -0.05, 0.0, 0.04, 0.1];
        angles.into_iter().flat_map(move |r| {
            angles.into_iter().flat_map(move |p| {
                heaves
                    .into_iter()
                    .map(move |h| Pose::new(r.to_radians(), p.to_radians(), h))
            })
        })
    }

    #[test]
    fn fk_inverts_ik_over_the_grid_from_home() {
        for params in [GeometryParams::nominal(), GeometryParams::as_built()] {
            let g = params.build().unwrap();
            for pose in grid() {
                let s = g.strokes(&pose);
                let sol = forward_kinematics(&g, &s, &Pose::HOME).unwrap();
                let e = [
                    sol.pose.roll - pose.roll,
                    sol.pose.pitch - pose.pitch,
                    sol.pose.heave - pose.heave,
                ];
                assert!(
                    e.iter().all(|v| v.abs() < 1e-9),
                    "{pose:?} -> {:?}",
                    sol.pose
                );
            }
        }
    }

    /// One Newton step from `start` towards the strokes of `pose`: what the certificate is
    /// given, and the residual an evaluation at the landing pose computes.
    fn certify_one_step(g: &Geometry, pose: &Pose, start: &Pose) -> (bool, f64, f64) {
        let target: [f64; 3] = std::array::from_fn(|i| g.leg_lengths(pose)[i]);
        let tolerance = FK_RESIDUAL_TOLERANCE * target.iter().fold(1.0f64, |m, l| m.max(*l));
        let at = g.evaluate(start);
        let residual: [f64; 3] = std::array::from_fn(|i| at.lengths()[i] - target[i]);
        let jacobian = g.jacobian(&at);
        let step = newton_step(&jacobian, &residual).unwrap();
        let landed = Pose::new(
            start.roll - step[0],
            start.pitch - step[1],
            start.heave - step[2],
        );
        let certified =
            certainly_converged(g, &at, &residual, &jacobian, &step, &landed, tolerance);
        let lengths = g.leg_lengths(&landed);
        let evaluated = (0..3).fold(0.0f64, |m, i| m.max((lengths[i] - target[i]).abs()));
        (certified, evaluated, tolerance)
    }

    #[test]
    fn a_certified_newton_step_lands_within_the_tolerance() {
        let g = GeometryParams::as_built().build().unwrap();
        let directions = [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.6, -0.7, 0.4],
        ];
        let (mut granted, mut refused) = (0, 0);
        for pose in grid() {
            for offset in [1e-12, 1e-10, 1e-9, 1e-8, 3e-8, 1e-6, 1e-4] {
                for d in directions {
                    let start = Pose::new(
                        pose.roll + offset * d[0],
                        pose.pitch + offset * d[1],
                        pose.heave + offset * d[2],
                    );
                    let (certified, evaluated, tolerance) = certify_one_step(&g, &pose, &start);
                    if certified {
                        granted += 1;
                        assert!(
                            evaluated <= tolerance,
                            "{pose:?} from {offset:e}: {evaluated:e}"
                        );
                    } else {
                        refused += 1;
                    }
                    // Where the plant's warm starts are, the certificate must hold; far
                    // off, it must not (the step's own error is then ~1e-8 m).
                    if offset <= 1e-8 {
                        assert!(certified, "{pose:?} from {offset:e} not certified");
                    }
                    if offset >= 1e-4 {
                        assert!(!certified, "{pose:?} from {offset:e} certified");
                    }
                }
            }
        }
        assert!(granted > 0 && refused > 0, "{granted} {refused}");
    }

    #[test]
    fn warm_start_converges_in_few_iterations() {
        let g = GeometryParams::as_built().build().unwrap();
        let pose = Pose::new(0.05, -0.03, 0.02);
        let near = Pose::new(0.05 + 1e-5, -0.03 - 1e-5, 0.02 + 1e-5);
        let sol = forward_kinematics(&g, &g.strokes(&pose), &near).unwrap();
        assert!(sol.iterations <= 2, "{}", sol.iterations);
        let exact = forward_kinematics(&g, &g.strokes(&pose), &pose).unwrap();
        assert_eq!(exact.iterations, 0);
    }

    #[test]
    fn a_platform_two_hundred_times_larger_converges_as_well() {
        // The tolerance scales with the legs: a fixed 1e-14 m is below the rounding of a
        // 180 m leg, and Newton would report failure on a valid pose.
        let nominal = GeometryParams::nominal();
        let big = GeometryParams {
            base_radius: 200.0 * nominal.base_radius,
            platform_radius: 200.0 * nominal.platform_radius,
            l_min: 200.0 * nominal.l_min,
            stroke: 200.0 * nominal.stroke,
            home_stroke: 200.0 * nominal.home_stroke,
            ..nominal
        };
        let g = big.build().unwrap();
        for pose in grid() {
            let pose = Pose::new(pose.roll, pose.pitch, 200.0 * pose.heave);
            let sol = forward_kinematics(&g, &g.strokes(&pose), &Pose::HOME).unwrap();
            assert!((sol.pose.roll - pose.roll).abs() < 1e-9, "{pose:?}");
            assert!((sol.pose.heave - pose.heave).abs() < 2e-7, "{pose:?}");
        }
    }

    #[test]
    fn strokes_outside_the_range_are_an_error() {
        let g = GeometryParams::nominal().build().unwrap();
        for s in [[-0.01, 0.25, 0.25], [0.25, 0.51, 0.25], [0.25, 0.25, 1e3]] {
            let err = forward_kinematics(&g, &s, &Pose::HOME).unwrap_err();
            assert!(
                matches!(err, KinematicsError::OutOfWorkspace { .. }),
                "{err}"
            );
        }
        let err = forward_kinematics(&g, &[f64::NAN, 0.25, 0.25], &Pose::HOME).unwrap_err();
        assert!(matches!(err, KinematicsError::NonFinite { .. }));
    }

    #[test]
    fn every_stroke_corner_gives_a_pose_or_an_error_never_nan() {
        let g = GeometryParams::as_built().build().unwrap();
        for a in [0.0, 0.5] {
            for b in [0.0, 0.5] {
                for c in [0.0, 0.5] {
                    match forward_kinematics(&g, &[a, b, c], &Pose::HOME) {
                        Ok(sol) => assert!(sol.pose.is_finite()),
                        Err(e) => assert!(!e.to_string().is_empty()),
                    }
                }
            }
        }
    }
}
