use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

use super::Pose;
use crate::params::{element_name, require_finite, require_positive, ParamError, Range};

/// Geometry as a user states it (SPEC §3 and the as-built deviations of SPEC §4).
///
/// Every value is an FMU parameter; the field names are the FMU's parameter names.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometryParams {
    /// Radius of the circle of base joints `a_i`, m.
    pub base_radius: f64,
    /// Radius of the circle of platform joints `b_i`, m.
    pub platform_radius: f64,
    /// Azimuth of each leg about z, rad (leg 1 at 180°, on the longitudinal axis).
    pub azimuth: [f64; 3],
    /// Pin-to-pin length at zero stroke, m.
    pub l_min: f64,
    /// Usable piston stroke, m.
    pub stroke: f64,
    /// Stroke of every leg at the home pose, m; it defines `z0` and so heave = 0.
    pub home_stroke: f64,
    /// As-built leg-length offsets δ_i, m: the true pin-to-pin length is `l_min + s_i + δ_i`.
    pub leg_length_offset: [f64; 3],
    /// As-built displacement of each platform joint `b_i` in the platform frame, (x', y') in m.
    pub platform_joint_offset: [[f64; 2]; 3],
}

impl GeometryParams {
    // The requirements of the rules between parameters, which the documentation's rules
    // match (`crate::fmus` pages): a refusal is that rule's when its message contains one.
    /// `home_stroke` (and the plant's `initial_stroke[i]`) above `stroke`.
    pub const AT_MOST_STROKE: &'static str = "must be at most stroke";
    /// A home pose the legs cannot reach.
    pub const HOME_POSE_REACH: &'static str =
        "l_min + home_stroke must exceed |base_radius - platform_radius|";
    /// A `leg_length_offset[i]` as long as a leg.
    pub const SMALLER_THAN_L_MIN: &'static str =
        "must be finite and smaller in magnitude than l_min";
    /// A `platform_joint_offset_*[i]` as long as the platform's radius.
    pub const SMALLER_THAN_PLATFORM_RADIUS: &'static str =
        "must be finite and smaller in magnitude than platform_radius";
    /// The declared range of `home_stroke`, which `validate` checks before the rules.
    pub const HOME_STROKE: Range = Range::NON_NEGATIVE;

    /// The nominal geometry of SPEC §3: the one the controller knows.
    pub fn nominal() -> Self {
        Self {
            base_radius: 0.55,
            platform_radius: 0.50,
            azimuth: [
                180f64.to_radians(),
                60f64.to_radians(),
                (-60f64).to_radians(),
            ],
            l_min: 0.65,
            stroke: 0.5,
            home_stroke: 0.25,
            leg_length_offset: [0.0; 3],
            platform_joint_offset: [[0.0; 2]; 3],
        }
    }

    /// The as-built geometry of SPEC §4: the one the plant has.
    pub fn as_built() -> Self {
        Self {
            leg_length_offset: [0.006, 0.003, 0.004],
            platform_joint_offset: [[0.008, 0.0], [0.0, 0.0], [0.0, 0.0]],
            ..Self::nominal()
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        require_positive("base_radius", self.base_radius)?;
        require_positive("platform_radius", self.platform_radius)?;
        require_positive("l_min", self.l_min)?;
        require_positive("stroke", self.stroke)?;
        for (i, &a) in self.azimuth.iter().enumerate() {
            require_finite(element_name("azimuth", i), a)?;
        }
        Self::HOME_STROKE.check("home_stroke", self.home_stroke)?;
        if self.home_stroke > self.stroke {
            return Err(ParamError::new(
                "home_stroke",
                self.home_stroke,
                format!("{} = {} m", Self::AT_MOST_STROKE, self.stroke),
            ));
        }
        let reach = self.l_min + self.home_stroke;
        let span = (self.base_radius - self.platform_radius).abs();
        if reach <= span {
            return Err(ParamError::new(
                "home_stroke",
                self.home_stroke,
                format!(
                    "{} = {span} m, or the home pose does not exist",
                    Self::HOME_POSE_REACH
                ),
            ));
        }
        for i in 0..3 {
            let d = self.leg_length_offset[i];
            if !(d.is_finite() && d.abs() < self.l_min) {
                return Err(ParamError::new(
                    element_name("leg_length_offset", i),
                    d,
                    Self::SMALLER_THAN_L_MIN,
                ));
            }
            for (axis, &o) in ["x", "y"].iter().zip(self.platform_joint_offset[i].iter()) {
                if !(o.is_finite() && o.abs() < self.platform_radius) {
                    return Err(ParamError::new(
                        format!("platform_joint_offset_{axis}[{}]", i + 1),
                        o,
                        Self::SMALLER_THAN_PLATFORM_RADIUS,
                    ));
                }
            }
        }
        Ok(())
    }

    /// Validates and builds the joint coordinates.
    pub fn build(&self) -> Result<Geometry, ParamError> {
        self.validate()?;
        let mut base_joints = [[0.0; 3]; 3];
        let mut platform_joints = [[0.0; 3]; 3];
        for i in 0..3 {
            // libm, not the platform's C library: the same joints, to the bit, on every platform.
            let (s, c) = libm::sincos(self.azimuth[i]);
            base_joints[i] = [self.base_radius * c, self.base_radius * s, 0.0];
            platform_joints[i] = [
                self.platform_radius * c + self.platform_joint_offset[i][0],
                self.platform_radius * s + self.platform_joint_offset[i][1],
                0.0,
            ];
        }
        // Home is defined on the nominal circles, so heave = 0 means the same height for the
        // plant (with its deviations) and for the controller (without them).
        let reach = self.l_min + self.home_stroke;
        let span = self.base_radius - self.platform_radius;
        let z0 = (reach * reach - span * span).sqrt();
        Ok(Geometry {
            base_joints,
            platform_joints,
            l_min: self.l_min,
            stroke: self.stroke,
            leg_length_offset: self.leg_length_offset,
            z0,
        })
    }
}

/// Joint coordinates of a validated geometry; the inputs of IK and FK.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// `a_i` in the base frame O, m.
    pub base_joints: [[f64; 3]; 3],
    /// `b_i` in the platform frame P, m.
    pub platform_joints: [[f64; 3]; 3],
    pub l_min: f64,
    pub stroke: f64,
    pub leg_length_offset: [f64; 3],
    /// Height of the platform centre at heave 0, m.
    pub z0: f64,
}

/// The mechanism evaluated at one pose: the leg lengths, with the sines and cosines they came
/// from.
///
/// Forward kinematics keeps the evaluation of its last iterate, so the Jacobian of the next
/// Newton step needs no further trigonometry, and hands it back when it has one (a step it
/// certified converged is not evaluated at all), so a solve that must restart from the last
/// pose need not evaluate it again. (The leg vectors are not kept: recomputing
/// them from the sines and cosines is cheaper than copying them around.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegEvaluation {
    pose: Pose,
    trig: Trig,
    lengths: [f64; 3],
}

impl LegEvaluation {
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// True pin-to-pin lengths `‖d_i‖`, m.
    pub fn lengths(&self) -> &[f64; 3] {
        &self.lengths
    }
}

/// Sine and cosine of roll θ and pitch φ, and the products of them that the rotation
/// `R(θ, φ) = R_y(φ)·R_x(θ) = [[cφ, sφ·sθ, sφ·cθ], [0, cθ, −sθ], [−sφ, cφ·sθ, cφ·cθ]]` holds.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Trig {
    sin_roll: f64,
    cos_roll: f64,
    sin_pitch: f64,
    cos_pitch: f64,
}

impl Trig {
    fn of(pose: &Pose) -> Self {
        let (sin_roll, cos_roll) = super::sin_cos(pose.roll);
        let (sin_pitch, cos_pitch) = super::sin_cos(pose.pitch);
        Trig {
            sin_roll,
            cos_roll,
            sin_pitch,
            cos_pitch,
        }
    }

    /// `(sφ·sθ, sφ·cθ, cφ·sθ, cφ·cθ)`: the entries `R[0][1], R[0][2], R[2][1], R[2][2]`.
    fn products(&self) -> (f64, f64, f64, f64) {
        (
            self.sin_pitch * self.sin_roll,
            self.sin_pitch * self.cos_roll,
            self.cos_pitch * self.sin_roll,
            self.cos_pitch * self.cos_roll,
        )
    }
}

impl Geometry {
    /// Leg vectors `d_i = p + R·b_i − a_i`, m, with the rotation written out: the products
    /// with its zeros and ones are exact, so this is bit for bit the matrix product (the tests
    /// check it against nalgebra's) at a fraction of its cost.
    fn leg_vectors(&self, heave: f64, trig: &Trig) -> [[f64; 3]; 3] {
        let (r01, r02, r21, r22) = trig.products();
        let (st, ct, sp, cp) = (trig.sin_roll, trig.cos_roll, trig.sin_pitch, trig.cos_pitch);
        let height = self.z0 + heave;
        std::array::from_fn(|i| {
            let [bx, by, bz] = self.platform_joints[i];
            let [ax, ay, az] = self.base_joints[i];
            let rotated = [
                cp * bx + r01 * by + r02 * bz,
                ct * by - st * bz,
                -sp * bx + r21 * by + r22 * bz,
            ];
            [rotated[0] - ax, rotated[1] - ay, height + rotated[2] - az]
        })
    }

    /// The leg lengths at `pose`, with what the Jacobian there needs.
    pub fn evaluate(&self, pose: &Pose) -> LegEvaluation {
        let trig = Trig::of(pose);
        let legs = self.leg_vectors(pose.heave, &trig);
        LegEvaluation {
            pose: *pose,
            trig,
            lengths: legs.map(|[x, y, z]| (x * x + y * y + z * z).sqrt()),
        }
    }

    /// The analytic Jacobian `∂L_i/∂(roll, pitch, heave)` at an evaluated pose, as rows:
    /// `∂L_i/∂x = d_i·(∂d_i/∂x) / L_i`, with `∂(R·b)/∂θ = R_y(φ)·R_x'(θ)·b` and
    /// `∂(R·b)/∂φ = R_y'(φ)·R_x(θ)·b` written out like [`leg_vectors`](Self::leg_vectors).
    /// One division per leg: divisions and square roots share one unit, and a plant step
    /// waits on them.
    pub fn jacobian(&self, at: &LegEvaluation) -> [[f64; 3]; 3] {
        let trig = &at.trig;
        let legs = self.leg_vectors(at.pose.heave, trig);
        let (r01, r02, r21, r22) = trig.products();
        let (st, ct, sp, cp) = (trig.sin_roll, trig.cos_roll, trig.sin_pitch, trig.cos_pitch);
        std::array::from_fn(|i| {
            let [bx, by, bz] = self.platform_joints[i];
            let [dx, dy, dz] = legs[i];
            let d_roll = [r02 * by - r01 * bz, -st * by - ct * bz, r22 * by - r21 * bz];
            let d_pitch = [
                -sp * bx + r21 * by + r22 * bz,
                -cp * bx - r01 * by - r02 * bz,
            ];
            let inverse_length = 1.0 / at.lengths[i];
            [
                (dx * d_roll[0] + dy * d_roll[1] + dz * d_roll[2]) * inverse_length,
                (dx * d_pitch[0] + dz * d_pitch[1]) * inverse_length,
                dz * inverse_length,
            ]
        })
    }

    /// True pin-to-pin lengths `‖p + R·b_i − a_i‖`, m.
    pub fn leg_lengths(&self, pose: &Pose) -> [f64; 3] {
        self.evaluate(pose).lengths
    }

    /// Inverse kinematics: the strokes a linear sensor reads at `pose`,
    /// `s_i = ‖p + R·b_i − a_i‖ − l_min − δ_i`, m. Not clamped to the stroke range.
    pub fn strokes(&self, pose: &Pose) -> [f64; 3] {
        let lengths = self.leg_lengths(pose);
        std::array::from_fn(|i| lengths[i] - self.l_min - self.leg_length_offset[i])
    }

    /// The pin-to-pin length that stroke `s` of leg `i` gives.
    pub fn length_of_stroke(&self, leg: usize, s: f64) -> f64 {
        self.l_min + s + self.leg_length_offset[leg]
    }

    /// Leg lengths and their analytic Jacobian `∂L_i/∂(roll, pitch, heave)` at `pose`.
    pub fn lengths_and_jacobian(&self, pose: &Pose) -> ([f64; 3], Matrix3<f64>) {
        let at = self.evaluate(pose);
        let rows = self.jacobian(&at);
        (at.lengths, Matrix3::from_fn(|i, k| rows[i][k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_strokes_are_the_home_stroke() {
        let g = GeometryParams::nominal().build().unwrap();
        for s in g.strokes(&Pose::HOME) {
            assert!((s - 0.25).abs() < 1e-15, "{s}");
        }
        assert!((g.z0 - (0.90f64 * 0.90 - 0.05 * 0.05).sqrt()).abs() < 1e-15);
    }

    /// The leg lengths as nalgebra's matrix products compute them: the independent reference
    /// for the written-out rotation (from the same sines and cosines: `trig` tests those).
    fn lengths_by_matrix_products(g: &Geometry, pose: &Pose) -> [f64; 3] {
        use nalgebra::Vector3;
        let (st, ct) = crate::kinematics::sin_cos(pose.roll);
        let (sp, cp) = crate::kinematics::sin_cos(pose.pitch);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ct, -st, 0.0, st, ct);
        let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
        let r = ry * rx;
        let p = Vector3::new(0.0, 0.0, g.z0 + pose.heave);
        std::array::from_fn(|i| {
            let b = Vector3::from(g.platform_joints[i]);
            let a = Vector3::from(g.base_joints[i]);
            (p + r * b - a).norm()
        })
    }

    #[test]
    fn lengths_are_bit_for_bit_those_of_the_matrix_product() {
        // A grid over and beyond the workspace, and pseudo-random poses in between.
        let mut poses: Vec<Pose> = Vec::new();
        for r in -6..=6 {
            for p in -6..=6 {
                for h in -4..=4 {
                    poses.push(Pose::new(0.05 * r as f64, 0.05 * p as f64, 0.04 * h as f64));
                }
            }
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..20_000 {
            poses.push(Pose::new(0.6 * uniform(), 0.6 * uniform(), 0.3 * uniform()));
        }
        for params in [GeometryParams::nominal(), GeometryParams::as_built()] {
            let g = params.build().unwrap();
            for pose in &poses {
                let got = g.leg_lengths(pose).map(f64::to_bits);
                let want = lengths_by_matrix_products(&g, pose).map(f64::to_bits);
                assert_eq!(got, want, "{pose:?}");
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let g = GeometryParams::as_built().build().unwrap();
        let pose = Pose::new(0.07, -0.05, 0.03);
        let (_, j) = g.lengths_and_jacobian(&pose);
        let h = 1e-6;
        for k in 0..3 {
            let mut plus = pose.to_array();
            let mut minus = pose.to_array();
            plus[k] += h;
            minus[k] -= h;
            let lp = g.leg_lengths(&Pose::from_array(plus));
            let lm = g.leg_lengths(&Pose::from_array(minus));
            for i in 0..3 {
                let fd = (lp[i] - lm[i]) / (2.0 * h);
                assert!(
                    (fd - j[(i, k)]).abs() < 1e-8,
                    "J[{i},{k}] {} vs {fd}",
                    j[(i, k)]
                );
            }
        }
    }

    #[test]
    fn invalid_geometry_names_the_parameter() {
        let mut p = GeometryParams::nominal();
        p.stroke = 0.0;
        assert_eq!(p.build().unwrap_err().parameter, "stroke");
        let mut p = GeometryParams::nominal();
        p.azimuth[1] = f64::NAN;
        assert_eq!(p.build().unwrap_err().parameter, "azimuth[2]");
    }
}
