//! Parameters of the whole controller, validated once when it is built.

use serde::{Deserialize, Serialize};

use super::joint_params::{PAPER_PREFIX, ROBUST_PREFIX};
use super::{ControlMode, JointControllerParams, JointDesign};
use crate::kinematics::GeometryParams;
use crate::params::{element_name, require_non_negative, require_positive, ParamError};
use crate::plant::PAYLOAD;

/// Relative tolerance on `T_outer / T_inner` being an integer.
const RATIO_TOLERANCE: f64 = 1e-9;
/// Largest accepted `T_outer / T_inner`: far beyond any use, and small enough that the
/// sample arithmetic stays exact in both `u64` and `f64`.
const MAX_RATIO: f64 = CascadeParams::MAX_RATIO;
/// See [`CascadeParams::WHOLE_MULTIPLE`].
const WHOLE_MULTIPLE: &str = CascadeParams::WHOLE_MULTIPLE;

/// Everything the controller is configured with; the field names follow the FMU's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CascadeParams {
    /// The geometry the controller's inverse kinematics uses. Nominal by default: the
    /// controller does not know the as-built deviations (that mismatch is what the task loop
    /// removes).
    pub geometry: GeometryParams,
    /// Joint controllers (7), (8), (8), in leg order: the paper's design.
    pub joint: [JointControllerParams; 3],
    /// The robust joint controllers, in leg order (run when `design` is `Robust`).
    pub robust_joint: [JointControllerParams; 3],
    /// Which of the two sets the joint loops run.
    pub design: JointDesign,
    /// The set-point speed fed forward to each valve (`cascade_ff`, along its reference
    /// model; the robust design's `joint` and `cascade`, along its shaped set-point), V·s/m. The
    /// actuator's speed per volt at low frequency is `b0/c0`, which the payload does not
    /// change (both scale with `1/m`, SPEC §11), so `c0/b0` of (4), (5) is right at every
    /// payload. 0 switches a leg's feedforward off.
    pub ff_velocity_gain: [f64; 3],
    /// `cascade_ff`: the actuator model's `c1/b0` per leg, V·s²/m: the set-point
    /// acceleration's share of the inverse the reference model's feedforward applies
    /// ([`ReferenceModel`](super::ReferenceModel)). The payload does not change it.
    pub ff_acceleration_gain: [f64; 3],
    /// `cascade_ff`: the actuator model's `1/b0` per leg at the identified mass, V·s³/m:
    /// the jerk's share of the inverse, multiplied by `payload` (the only share the mass
    /// changes, SPEC §11).
    pub ff_jerk_gain: [f64; 3],
    /// The moving-mass ratio the controller's feedforward is made for (`cascade_ff`), the
    /// plant's `payload` when the controller knows it (MotionSystem shares the parameter).
    pub payload: f64,
    /// `cascade_ff`: the bandwidth `ω` of the reference model `ω³/(s + ω)³` every leg
    /// follows, rad/s. Its delay is `3/ω`.
    pub reference_bandwidth: f64,
    /// `cascade_ff`: the fastest the task-space reference is followed, per axis (roll,
    /// pitch in rad/s; heave in m/s): a step of the reference becomes a move no faster.
    pub reference_speed_limit: [f64; 3],
    /// `cascade_ff`: the largest acceleration of the followed task-space reference, per
    /// axis (rad/s², m/s²).
    pub reference_acceleration_limit: [f64; 3],
    /// `cascade_ff`: the largest jerk of the followed task-space reference, per axis
    /// (rad/s³, m/s³): it bounds the jerk the reference models, and so the feedforward, ask
    /// of the valves ([`TaskShaper`](super::TaskShaper)).
    pub reference_jerk_limit: [f64; 3],
    /// The fastest set-point speed of the robust design's joint and cascade modes, m/s:
    /// their set-point shaper moves no faster (the piston's `v_max` is 0.6 m/s).
    pub set_point_speed_limit: f64,
    /// The robust design's set-point acceleration limit, m/s².
    pub set_point_acceleration_limit: f64,
    /// Valve command limit, V (`|u| ≤ u_max`).
    pub u_max: f64,
    /// Inner (joint) sample period, s.
    pub t_inner: f64,
    /// Outer (task) sample period, s; an integer multiple of `t_inner`.
    pub t_outer: f64,
    /// Task integrator gains `K_I` (roll, pitch, heave), 1/s.
    pub k_i: [f64; 3],
    pub mode: ControlMode,
}

impl Default for CascadeParams {
    /// The paper's controller: nominal geometry, (7)/(8), 1 ms / 60 ms, `K_I = diag(3, 3, 3)`.
    fn default() -> Self {
        // The feedforward inverts the identified actuators (4), (5): `c0/b0` (the valve command
        // per set-point speed in steady state), `c1/b0`, `1/b0`, taken from the plant's own
        // models rather than written again.
        let actuators = crate::actuator::ActuatorParams::nominal_set();
        Self {
            geometry: GeometryParams::nominal(),
            joint: JointControllerParams::nominal_set(),
            robust_joint: JointControllerParams::robust_set(),
            design: JointDesign::Paper,
            ff_velocity_gain: actuators.map(|a| a.c0 / a.b0),
            ff_acceleration_gain: actuators.map(|a| a.c1 / a.b0),
            ff_jerk_gain: actuators.map(|a| 1.0 / a.b0),
            payload: 1.0,
            reference_bandwidth: REFERENCE_BANDWIDTH,
            reference_speed_limit: REFERENCE_SPEED_LIMIT,
            reference_acceleration_limit: REFERENCE_ACCELERATION_LIMIT,
            reference_jerk_limit: REFERENCE_JERK_LIMIT,
            set_point_speed_limit: 0.6,
            set_point_acceleration_limit: 1.5,
            u_max: 5.0,
            t_inner: 0.001,
            t_outer: 0.06,
            k_i: [3.0; 3],
            mode: ControlMode::Cascade,
        }
    }
}

impl CascadeParams {
    /// The default parameters in `mode`.
    pub fn with_mode(mode: ControlMode) -> Self {
        Self {
            mode,
            ..Self::default()
        }
    }

    /// The same in `mode` with the joint-controller `design`.
    pub fn with_mode_and_design(mode: ControlMode, design: JointDesign) -> Self {
        Self {
            mode,
            design,
            ..Self::default()
        }
    }

    /// The joint controllers the loops run: the paper's or the robust set, by `design`.
    pub fn active_joint(&self) -> &[JointControllerParams; 3] {
        match self.design {
            JointDesign::Paper => &self.joint,
            JointDesign::Robust => &self.robust_joint,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        self.geometry.validate()?;
        // Both sets, whichever runs: a bad value is reported where it was set.
        for (i, joint) in self.joint.iter().enumerate() {
            joint.validate_as(PAPER_PREFIX, i)?;
        }
        for (i, joint) in self.robust_joint.iter().enumerate() {
            joint.validate_as(ROBUST_PREFIX, i)?;
        }
        for i in 0..3 {
            FF_GAIN.check(
                element_name("ff_velocity_gain", i),
                self.ff_velocity_gain[i],
            )?;
            FF_GAIN.check(
                element_name("ff_acceleration_gain", i),
                self.ff_acceleration_gain[i],
            )?;
            FF_GAIN.check(element_name("ff_jerk_gain", i), self.ff_jerk_gain[i])?;
            let limits = [
                ("reference_speed_limit", self.reference_speed_limit[i]),
                (
                    "reference_acceleration_limit",
                    self.reference_acceleration_limit[i],
                ),
                ("reference_jerk_limit", self.reference_jerk_limit[i]),
            ];
            for (name, value) in limits {
                REFERENCE_LIMIT.check(element_name(name, i), value)?;
            }
        }
        PAYLOAD.check("payload", self.payload)?;
        REFERENCE_BANDWIDTH_RANGE.check("reference_bandwidth", self.reference_bandwidth)?;
        require_positive("set_point_speed_limit", self.set_point_speed_limit)?;
        require_positive(
            "set_point_acceleration_limit",
            self.set_point_acceleration_limit,
        )?;
        require_positive("u_max", self.u_max)?;
        self.outer_ratio()?;
        validate_k_i(&self.k_i)
    }

    /// Largest accepted `T_outer / T_inner` (the documentation page states it).
    pub(crate) const MAX_RATIO: f64 = 1e9;
    /// How a `T_outer` that is no whole multiple of `T_inner` is refused: the text of the
    /// requirement, which the documentation's rule for `T_outer` matches.
    pub const WHOLE_MULTIPLE: &str = "must be a whole multiple";

    /// Inner samples per outer sample, `T_outer / T_inner`, checked to be a whole number.
    pub fn outer_ratio(&self) -> Result<u64, ParamError> {
        require_positive("T_inner", self.t_inner)?;
        require_positive("T_outer", self.t_outer)?;
        let ratio = self.t_outer / self.t_inner;
        let whole = ratio.round();
        if !((1.0..=MAX_RATIO).contains(&whole) && (ratio - whole).abs() <= RATIO_TOLERANCE * ratio)
        {
            return Err(ParamError::new(
                "T_outer",
                self.t_outer,
                format!(
                    "{WHOLE_MULTIPLE} (1 to {MAX_RATIO:e}) of T_inner = {} s",
                    self.t_inner
                ),
            ));
        }
        Ok(whole as u64)
    }
}

/// The default reference-model bandwidth, rad/s: a delay of 3/ω = 7.5 ms.
pub const REFERENCE_BANDWIDTH: f64 = 400.0;

/// The accepted feedforward gains (`ff_*_gain[i]`), V·s^k/m: not negative, and far below any
/// overflow of the feedforward (the actuators' own are below 1.1).
pub const FF_GAIN: crate::params::Range = crate::params::Range {
    min: Some(0.0),
    max: Some(1e3),
    min_exclusive: false,
};

/// The accepted limits of `cascade_ff`'s task shapers (`reference_*_limit[i]`): positive,
/// and at most 1e6 (in rad/s^k or m/s^k), so that their ratios, which the shapers' laws
/// use, stay finite.
pub const REFERENCE_LIMIT: crate::params::Range = crate::params::Range {
    min: Some(0.0),
    max: Some(1e6),
    min_exclusive: true,
};

/// The accepted reference-model bandwidths, rad/s.
pub const REFERENCE_BANDWIDTH_RANGE: crate::params::Range = crate::params::Range::closed(1.0, 1e4);

/// Default task-space speed limits (roll, pitch rad/s; heave m/s).
pub const REFERENCE_SPEED_LIMIT: [f64; 3] = [0.8, 0.8, 0.4];

/// Default task-space acceleration limits (roll, pitch rad/s²; heave m/s²): above the
/// bumps a road gives (a 3°, 0.4 s raised cosine: 6.5 rad/s²; 30 mm: 3.7 m/s²).
pub const REFERENCE_ACCELERATION_LIMIT: [f64; 3] = [10.0, 10.0, 5.0];

/// Default task-space jerk limits (roll, pitch rad/s³; heave m/s³): leg 1 moves by about
/// 0.5 m per radian of pitch, so both ask it for at most 300 m/s³, which its feedforward
/// turns into 1.2 V at payload 1 and 2.4 V at payload 2 (of u_max = 5 V).
pub const REFERENCE_JERK_LIMIT: [f64; 3] = [600.0, 600.0, 300.0];

/// `K_I` must be finite and not negative (0 switches an axis's task integrator off).
pub(super) fn validate_k_i(k_i: &[f64; 3]) -> Result<(), ParamError> {
    for (i, &k) in k_i.iter().enumerate() {
        require_non_negative(element_name("K_I", i), k)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_sixty_to_one() {
        let p = CascadeParams::default();
        p.validate().unwrap();
        assert_eq!(p.outer_ratio().unwrap(), 60);
        assert_eq!(p.geometry, GeometryParams::nominal());
    }

    #[test]
    fn invalid_values_name_the_fmu_variable() {
        type Spoil = fn(&mut CascadeParams);
        let cases: [(Spoil, &str); 10] = [
            (|p| p.t_outer = 0.0605, "T_outer"),
            (|p| p.t_outer = 0.0005, "T_outer"),
            (|p| p.t_outer = f64::NAN, "T_outer"),
            (|p| p.t_inner = -1e-3, "T_inner"),
            (|p| p.k_i[2] = -1.0, "K_I[3]"),
            (|p| p.u_max = 0.0, "u_max"),
            (|p| p.joint[1].gain = f64::INFINITY, "jc_gain[2]"),
            (|p| p.geometry.stroke = -0.5, "stroke"),
            (|p| p.robust_joint[2].den_a0 = 0.0, "rjc_den_a0[3]"),
            (|p| p.ff_velocity_gain[0] = -1.0, "ff_velocity_gain[1]"),
        ];
        for (spoil, name) in cases {
            let mut p = CascadeParams::default();
            spoil(&mut p);
            assert_eq!(p.validate().unwrap_err().parameter, name);
        }
    }

    #[test]
    fn ratio_tolerates_rounding_only() {
        let mut p = CascadeParams {
            t_inner: 0.1 / 3.0,
            t_outer: 0.1,
            ..CascadeParams::default()
        };
        assert_eq!(p.outer_ratio().unwrap(), 3);
        p.t_outer = 0.1 * (1.0 + 1e-7);
        assert!(p.outer_ratio().is_err());
    }
}
