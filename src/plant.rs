//! The plant `PneumaticPlatform`: three actuators moving the as-built mechanism, read by the
//! sensors (SPEC §4).
//!
//! The true pose follows from the true leg lengths by forward kinematics on the as-built
//! geometry, warm-started from the pose extrapolated from the last three (see
//! [`Plant::step`]). A step either succeeds as a whole or changes
//! nothing, so an FMU can report a failed step and still hold its last good state.

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::actuator::{Actuator, ActuatorError, ActuatorParams, ActuatorState};
use crate::kinematics::{
    forward_kinematics, forward_kinematics_from, Geometry, GeometryParams, KinematicsError,
    LegEvaluation, Pose,
};
use crate::params::{element_name, ParamError, Range};
use crate::sensors::{Measurement, SensorParams};

/// A pose extrapolated further than this from the last one (rad, m) is not used as the warm
/// start: it comes from a step far longer than the motion's time scale, where the last pose,
/// on the right branch of the mechanism for sure, is the safer start.
const PREDICTION_LIMIT: f64 = 1e-2;
/// The largest leg-length residual, m, of the pose in a plant accepted from serialized bytes:
/// far above what forward kinematics leaves (about 1e-14 m), far below any real deviation.
const CONSISTENT_POSE_RESIDUAL: f64 = 1e-9;

/// Plant parameters. The stroke, valve range and speed limit are single values shared by the
/// three actuators and the geometry, as on the real platform.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// The as-built geometry (the controller only knows the nominal one).
    pub geometry: GeometryParams,
    /// The actuators' linear models; their `stroke` is taken from `geometry.stroke`.
    pub actuators: [ActuatorParams; 3],
    /// Strokes at the start, at rest, m.
    pub initial_strokes: [f64; 3],
    pub sensors: SensorParams,
    /// Moving-mass ratio `m` (SPEC §11): the identified models (4), (5) hold for the rig's
    /// own moving mass (`m = 1`); a driver and a cabin mock-up change it. For a cylinder
    /// `M ÿ = A Δp − b ẏ`, `Δṗ = k_v u − k_p ẏ`, every coefficient of
    /// `b0 / (s (s² + c1 s + c0))` scales with `1/M`, so the actuators run with `b0/m`,
    /// `c1/m`, `c0/m`. Kept apart from `actuators` so that those stay the identified values
    /// and a payload study changes one number.
    pub payload: f64,
}

/// The moving-mass ratios the plant accepts (SPEC §11): from an empty cabin at half the rig's
/// moving mass to a driver and a cabin mock-up doubling it. Outside it the models (4), (5)
/// are an extrapolation nobody identified.
pub const PAYLOAD_RANGE: (f64, f64) = (0.5, 2.0);

/// [`PAYLOAD_RANGE`] as the validation checks it and the FMU declares it (`min`/`max`).
pub const PAYLOAD: Range = Range::closed(PAYLOAD_RANGE.0, PAYLOAD_RANGE.1);

/// The `payload` parameter's description, one text for the plant and the controller, which
/// both declare it (so MotionSystem shares it: the controller knows the mass it moves).
pub const PAYLOAD_DESCRIPTION: &str = "Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)";

/// Where a stroke may start, whatever the stroke is: from the lower end stop up; the upper
/// end stop `stroke` is a rule between two parameters, checked when the plant is built.
pub const STROKE_POSITION: Range = Range::NON_NEGATIVE;

impl Default for PlantParams {
    fn default() -> Self {
        let geometry = GeometryParams::as_built();
        Self {
            geometry,
            actuators: ActuatorParams::nominal_set(),
            initial_strokes: [geometry.home_stroke; 3],
            sensors: SensorParams::default(),
            payload: 1.0,
        }
    }
}

impl PlantParams {
    /// The as-built deviations removed: the plant then matches the controller's geometry.
    pub fn nominal() -> Self {
        Self {
            geometry: GeometryParams::nominal(),
            ..Self::default()
        }
    }

    /// The default plant carrying `payload` (moving-mass ratio).
    pub fn with_payload(payload: f64) -> Self {
        Self {
            payload,
            ..Self::default()
        }
    }

    /// Refuses a payload outside [`PAYLOAD_RANGE`] (or not finite), naming the parameter.
    pub fn validate_payload(&self) -> Result<(), ParamError> {
        let (lo, hi) = PAYLOAD_RANGE;
        if PAYLOAD.contains(self.payload) {
            Ok(())
        } else {
            Err(ParamError::new(
                "payload",
                self.payload,
                format!("must lie in [{lo}, {hi}] (moving-mass ratio, 1 = the identified rig)"),
            ))
        }
    }

    /// Actuator `leg`'s linear model as the plant runs it: the identified coefficients
    /// divided by the payload, the stroke the geometry's.
    pub fn effective_actuator(&self, leg: usize) -> ActuatorParams {
        actuator_params(self, leg)
    }
}

/// Why a plant could not be built or stepped.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantError {
    Param(ParamError),
    /// The initial strokes have no pose on the as-built mechanism.
    InitialPose(KinematicsError),
    Actuator {
        leg: usize,
        error: ActuatorError,
    },
    /// The strokes reached have no pose on the as-built mechanism.
    Kinematics(KinematicsError),
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::Param(e) => write!(f, "{e}"),
            PlantError::InitialPose(e) => write!(
                f,
                "the initial strokes give no pose on the as-built geometry: {e}"
            ),
            PlantError::Actuator { leg, error } => write!(f, "actuator {}: {error}", leg + 1),
            PlantError::Kinematics(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PlantError {}

impl From<ParamError> for PlantError {
    fn from(e: ParamError) -> Self {
        PlantError::Param(e)
    }
}

/// What the plant shows at its current time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// What the sensors read (strokes `q`, IMU roll and pitch, encoder heave).
    pub measured: Measurement,
    pub true_pose: Pose,
    pub true_strokes: [f64; 3],
}

/// The plant's state and its derived quantities.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    geometry: Geometry,
    actuators: [Actuator; 3],
    states: [ActuatorState; 3],
    start_time: f64,
    time: f64,
    outputs: PlantOutputs,
    last_fk_iterations: u32,
    /// Mechanism evaluations the last step's forward kinematics made after its warm start: a
    /// diagnostic of the step's cost, not state.
    #[serde(skip)]
    last_fk_evaluations: u32,
    /// The true poses one and two steps before `outputs.true_pose`, for the extrapolated
    /// warm start; part of the state, since the pose depends (to ~1e-14) on the warm start.
    earlier_poses: [Pose; 2],
    /// The mechanism evaluated at `outputs.true_pose`, where the last solve ended, for a step
    /// that starts there instead of evaluating that pose again. Derived from the pose alone,
    /// so it is not serialized: a restored plant evaluates the pose once, to the same bits.
    #[serde(skip)]
    fk_start: Option<LegEvaluation>,
}

/// Everything [`Plant::step`] changes, so that a model running the plant with others can undo
/// a step without copying the parameters and what they derive (most of the plant).
#[derive(Clone, Copy, Debug)]
pub struct PlantMotion {
    states: [ActuatorState; 3],
    time: f64,
    outputs: PlantOutputs,
    last_fk_iterations: u32,
    last_fk_evaluations: u32,
    earlier_poses: [Pose; 2],
    fk_start: Option<LegEvaluation>,
}

impl Plant {
    /// What a step changes, to restore with [`Plant::restore_motion`].
    #[inline]
    pub fn motion(&self) -> PlantMotion {
        PlantMotion {
            states: self.states,
            time: self.time,
            outputs: self.outputs,
            last_fk_iterations: self.last_fk_iterations,
            last_fk_evaluations: self.last_fk_evaluations,
            earlier_poses: self.earlier_poses,
            fk_start: self.fk_start,
        }
    }

    /// Puts the plant back where [`Plant::motion`] was taken (of this plant: the parameters
    /// are not part of it).
    pub fn restore_motion(&mut self, motion: &PlantMotion) {
        self.states = motion.states;
        self.time = motion.time;
        self.outputs = motion.outputs;
        self.last_fk_iterations = motion.last_fk_iterations;
        self.last_fk_evaluations = motion.last_fk_evaluations;
        self.earlier_poses = motion.earlier_poses;
        self.fk_start = motion.fk_start;
    }

    pub fn new(params: PlantParams, start_time: f64) -> Result<Self, PlantError> {
        let geometry = params.geometry.build()?;
        params.sensors.validate()?;
        params.validate_payload()?;
        for (leg, actuator) in params.actuators.iter().enumerate() {
            // The identified values are validated as given, so a bad one is named as the
            // user set it, not divided by the payload.
            actuator.validate(leg)?;
        }
        let actuators = [
            Actuator::new(actuator_params(&params, 0), 0)?,
            Actuator::new(actuator_params(&params, 1), 1)?,
            Actuator::new(actuator_params(&params, 2), 2)?,
        ];
        for (leg, &s0) in params.initial_strokes.iter().enumerate() {
            let name = element_name("initial_stroke", leg);
            STROKE_POSITION.check(name.as_str(), s0)?;
            if s0 > geometry.stroke {
                return Err(ParamError::new(
                    name,
                    s0,
                    format!("{} = {} m", GeometryParams::AT_MOST_STROKE, geometry.stroke),
                )
                .into());
            }
        }
        let states = params.initial_strokes.map(ActuatorState::at_rest);
        let strokes = params.initial_strokes;
        let solution = forward_kinematics(&geometry, &strokes, &Pose::HOME)
            .map_err(PlantError::InitialPose)?;
        let mut plant = Self {
            params,
            geometry,
            actuators,
            states,
            start_time,
            time: start_time,
            outputs: PlantOutputs::default(),
            last_fk_iterations: 0,
            last_fk_evaluations: 0,
            earlier_poses: [solution.pose; 2],
            fk_start: solution.evaluation,
        };
        plant.outputs = plant.observe(solution.pose, strokes, start_time)?;
        Ok(plant)
    }

    /// The outputs at `time`; an error if a sensor reading overflows.
    fn observe(
        &self,
        true_pose: Pose,
        true_strokes: [f64; 3],
        time: f64,
    ) -> Result<PlantOutputs, ParamError> {
        Ok(PlantOutputs {
            measured: self.params.sensors.measure_finite(
                &true_pose,
                &true_strokes,
                self.start_time,
                time,
            )?,
            true_pose,
            true_strokes,
        })
    }

    /// Advances from `t` over `h` with valve commands `u` held; `t + h` becomes the plant's
    /// time (the master's arithmetic, so `n·h` masters do not drift). On error nothing changes.
    ///
    /// The forward kinematics starts from the pose extrapolated (quadratically) from the last
    /// three: its error is of order `h³` times the pose's third derivative, so one Newton
    /// iteration converges where the last pose needs two, and each iteration costs a Jacobian
    /// and a 3×3 solve on the critical path. Should the extrapolation be far from the last
    /// pose, or Newton fail from it, the solve starts from the last pose, as it always did.
    pub fn step(&mut self, u: [f64; 3], t: f64, h: f64) -> Result<(), PlantError> {
        let mut next = self.states;
        for leg in 0..3 {
            next[leg] = self.actuators[leg]
                .advance(&self.states[leg], u[leg], h)
                .map_err(|error| PlantError::Actuator { leg, error })?;
        }
        let strokes = next.map(|s| s.position);
        let last_pose = self.outputs.true_pose;
        let solution = match self.extrapolated_pose() {
            Some(predicted) => {
                let start = self.geometry.evaluate(&predicted);
                forward_kinematics_from(&self.geometry, &strokes, &start).ok()
            }
            None => None,
        };
        let solution = match solution {
            Some(solution) => solution,
            None => {
                let start = match self.fk_start {
                    Some(start) if *start.pose() == last_pose => start,
                    _ => self.geometry.evaluate(&last_pose),
                };
                forward_kinematics_from(&self.geometry, &strokes, &start)
                    .map_err(PlantError::Kinematics)?
            }
        };
        let outputs = self.observe(solution.pose, strokes, t + h)?;
        self.states = next;
        self.time = t + h;
        self.last_fk_iterations = solution.iterations;
        self.last_fk_evaluations = solution.evaluations;
        self.earlier_poses = [last_pose, self.earlier_poses[0]];
        self.fk_start = solution.evaluation;
        self.outputs = outputs;
        Ok(())
    }

    /// Checks a plant decoded from serialized bytes: accepted only if its own parameters give
    /// it. The derived geometry and the actuators must be the ones the parameters build, the
    /// actuator states valid, the clock finite and not before the start, the pose the one
    /// the strokes give (to [`CONSISTENT_POSE_RESIDUAL`]) and the outputs what the sensors
    /// read there, so an edited or foreign state is refused instead of stepping a mechanism
    /// nobody configured.
    pub fn check_consistent(&self) -> Result<(), String> {
        let geometry = self
            .params
            .geometry
            .build()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        self.params
            .sensors
            .validate()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        self.params
            .validate_payload()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        if self.geometry != geometry {
            return Err("its derived geometry does not match its parameters".into());
        }
        for leg in 0..3 {
            if *self.actuators[leg].params() != actuator_params(&self.params, leg) {
                return Err(format!(
                    "actuator {} does not match its parameters",
                    leg + 1
                ));
            }
            self.actuators[leg]
                .validate_state(&self.states[leg])
                .map_err(|e| format!("the state of actuator {}: {e}", leg + 1))?;
        }
        if !(self.start_time.is_finite() && self.time.is_finite() && self.time >= self.start_time) {
            return Err(format!(
                "its time {} is not finite or before its start time {}",
                self.time, self.start_time
            ));
        }
        let strokes = self.states.map(|s| s.position);
        let pose = self.outputs.true_pose;
        let poses = [pose, self.earlier_poses[0], self.earlier_poses[1]];
        if !poses
            .iter()
            .all(|p| p.to_array().iter().all(|x| x.is_finite()))
        {
            return Err("its poses are not finite".into());
        }
        let lengths = geometry.leg_lengths(&pose);
        let residuals: [f64; 3] = std::array::from_fn(|leg| {
            (lengths[leg] - geometry.length_of_stroke(leg, strokes[leg])).abs()
        });
        if !residuals.iter().all(|r| *r <= CONSISTENT_POSE_RESIDUAL) {
            return Err(format!(
                "its pose is not the one its strokes give (leg length residuals {:.1e}, {:.1e}, \
                 {:.1e} m)",
                residuals[0], residuals[1], residuals[2]
            ));
        }
        let observed = self
            .observe(pose, strokes, self.time)
            .map_err(|e| format!("its sensors cannot read its pose: {e}"))?;
        if observed != self.outputs {
            return Err("its outputs are not what its actuators and sensors give".into());
        }
        Ok(())
    }

    /// `3·x_n − 3·x_{n−1} + x_{n−2}`, if within [`PREDICTION_LIMIT`] of `x_n`.
    fn extrapolated_pose(&self) -> Option<Pose> {
        let now = self.outputs.true_pose.to_array();
        let [before, before_that] = self.earlier_poses.map(Pose::to_array);
        let predicted: [f64; 3] =
            std::array::from_fn(|i| 3.0 * now[i] - 3.0 * before[i] + before_that[i]);
        let close = (0..3).all(|i| (predicted[i] - now[i]).abs() <= PREDICTION_LIMIT);
        close.then(|| Pose::from_array(predicted))
    }

    pub fn outputs(&self) -> &PlantOutputs {
        &self.outputs
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Newton iterations the last step's forward kinematics needed.
    pub fn last_fk_iterations(&self) -> u32 {
        self.last_fk_iterations
    }

    /// Poses the last step's forward kinematics evaluated besides its warm start: 0 when its
    /// Newton step was certified converged without evaluating where it landed.
    pub fn last_fk_evaluations(&self) -> u32 {
        self.last_fk_evaluations
    }

    /// Changes the sensor parameters mid-run (they are tunable: a sensor fault or a
    /// recalibration); the new values apply from the current time on.
    pub fn set_sensor_params(&mut self, sensors: SensorParams) -> Result<(), ParamError> {
        sensors.validate()?;
        let measured = sensors.measure_finite(
            &self.outputs.true_pose,
            &self.outputs.true_strokes,
            self.start_time,
            self.time,
        )?;
        self.params.sensors = sensors;
        self.outputs.measured = measured;
        Ok(())
    }
}

fn actuator_params(params: &PlantParams, leg: usize) -> ActuatorParams {
    ActuatorParams {
        stroke: params.geometry.stroke,
        ..params.actuators[leg].with_payload(params.payload)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pose of `plant`'s true strokes solved from home: an independent cold start.
    fn cold_pose(plant: &Plant) -> Pose {
        let geometry = plant.params.geometry.build().unwrap();
        forward_kinematics(&geometry, &plant.outputs().true_strokes, &Pose::HOME)
            .unwrap()
            .pose
    }

    fn distance(a: &Pose, b: &Pose) -> f64 {
        let (a, b) = (a.to_array(), b.to_array());
        (0..3).fold(0.0f64, |m, i| m.max((a[i] - b[i]).abs()))
    }

    #[test]
    fn the_extrapolated_start_needs_one_newton_iteration_on_smooth_motion() {
        let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
        let h = 1e-3;
        let mut iterations = [0u32; 4];
        let mut certified = 0;
        for k in 0..3000 {
            let t = k as f64 * h;
            let s = (2.0 * t).sin();
            plant.step([0.3 * s, -0.2 * s, 0.25 * s], t, h).unwrap();
            if k >= 3 {
                iterations[plant.last_fk_iterations().min(3) as usize] += 1;
                certified +=
                    u32::from(plant.last_fk_iterations() == 1 && plant.last_fk_evaluations() == 0);
            }
            assert!(distance(&plant.outputs().true_pose, &cold_pose(&plant)) < 1e-13);
        }
        // Two only where the pistons change regime (speed limit, stop) within a step.
        assert_eq!(iterations[3], 0, "{iterations:?}");
        assert!(iterations[2] < 30, "{iterations:?}");
        assert!(iterations[1] > 2800, "{iterations:?}");
        // The one Newton step is almost always certified converged from its size, so the
        // landing pose is not evaluated (and the pose still equals the cold solve's above).
        assert!(certified > 2500, "{certified} of 2997");
    }

    #[test]
    fn only_plants_their_parameters_give_are_consistent() {
        let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
        for k in 0..300 {
            let s = (2.0 * k as f64 * 1e-3).sin();
            plant
                .step([0.3 * s, -0.2, 0.25], k as f64 * 1e-3, 1e-3)
                .unwrap();
        }
        assert_eq!(plant.check_consistent(), Ok(()));
        let mut noisy = plant.clone();
        let mut sensors = noisy.params.sensors;
        sensors.sigma_q = 1e-4;
        noisy.set_sensor_params(sensors).unwrap();
        assert_eq!(noisy.check_consistent(), Ok(()), "a tuned plant is its own");
        let altered: [fn(&mut Plant); 10] = [
            |p| p.geometry.z0 += 1e-6,
            |p| p.params.geometry.leg_length_offset[1] = 0.0,
            |p| p.params.actuators[2].v_max *= 2.0,
            |p| p.states[0].velocity = 1e3,
            |p| p.time = p.start_time - 1.0,
            |p| p.start_time = f64::NAN,
            // A pose the strokes do not give, read consistently by the sensors.
            |p| {
                p.outputs.true_pose.roll += 1e-6;
                let (pose, strokes) = (p.outputs.true_pose, p.outputs.true_strokes);
                p.outputs = p.observe(pose, strokes, p.time).unwrap();
            },
            |p| p.outputs.true_strokes[1] += 1e-6,
            |p| p.earlier_poses[1].heave = f64::INFINITY,
            |p| p.outputs.measured.strokes[2] += 1e-6,
        ];
        for (i, alter) in altered.iter().enumerate() {
            let mut bad = plant.clone();
            alter(&mut bad);
            assert!(bad.check_consistent().is_err(), "alteration {i} accepted");
        }
    }

    #[test]
    fn the_payload_is_validated_and_named() {
        for bad in [0.49, 2.01, 0.0, -1.0, f64::NAN, f64::INFINITY] {
            match Plant::new(PlantParams::with_payload(bad), 0.0) {
                Err(PlantError::Param(e)) => assert_eq!(e.parameter, "payload", "{bad}"),
                other => panic!("payload {bad}: {other:?}"),
            }
        }
        for good in [0.5, 1.0, 2.0] {
            Plant::new(PlantParams::with_payload(good), 0.0).unwrap();
        }
    }

    /// SPEC §11: every coefficient scales with 1/m, so the steady speed per volt `b0/c0` is
    /// the same at every payload, while the heavier rig rises more slowly.
    #[test]
    fn the_payload_slows_the_actuators_but_keeps_their_speed_per_volt() {
        let h = 1e-3;
        let run = |payload: f64| {
            let mut plant = Plant::new(PlantParams::with_payload(payload), 0.0).unwrap();
            let mut early = [0.0; 3];
            for k in 0..5000 {
                plant.step([0.02, 0.02, 0.02], k as f64 * h, h).unwrap();
                if k == 49 {
                    early = plant.states.map(|s| s.velocity);
                }
            }
            (early, plant.states.map(|s| s.velocity))
        };
        let (early_1, steady_1) = run(1.0);
        for payload in [0.5, 2.0] {
            let (early, steady) = run(payload);
            for leg in 0..3 {
                let a = ActuatorParams::nominal_set()[leg];
                let expected = a.b0 / a.c0 * 0.02;
                // Settled to the decay of the slowest resonance, e^(−c1/(2m)·5 s) < 1e-4.
                assert!(
                    (steady[leg] - expected).abs() < 1e-4 * expected,
                    "{payload} {leg}"
                );
                assert!((steady_1[leg] - expected).abs() < 1e-4 * expected);
                // 50 ms in: the lighter rig is further along, the heavier behind.
                if payload > 1.0 {
                    assert!(early[leg] < early_1[leg], "{payload} {leg}");
                } else {
                    assert!(early[leg] > early_1[leg], "{payload} {leg}");
                }
            }
        }
        let p = PlantParams::with_payload(2.0);
        let a = p.effective_actuator(1);
        assert_eq!((a.b0, a.c1, a.c0), (1004.0, 3.64, 674.5));
    }

    #[test]
    fn after_long_steps_the_solve_starts_from_the_last_pose() {
        let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
        let mut t = 0.0;
        for (u, h) in [
            ([2.0, -2.0, 1.0], 1e-3),
            ([2.0, -2.0, 1.0], 0.05),
            ([-1.0, 1.0, -1.0], 0.05),
        ] {
            plant.step(u, t, h).unwrap();
            t += h;
        }
        // Extrapolating these steps would land far from the last pose.
        assert!(plant.extrapolated_pose().is_none());
        plant.step([1.0, 1.0, 1.0], t, 0.05).unwrap();
        assert!(distance(&plant.outputs().true_pose, &cold_pose(&plant)) < 1e-13);
    }
}
