//! `PneumaticPlatform`: the plant FMU.

use serde::{Deserialize, Serialize};

use super::declare::{
    calculated_parameter, integer_parameter, output, parameter, slot_input, tunable, within,
};
use super::pages;
use crate::fmi::{DefaultExperiment, FmuModel, StepLog, StepOutcome, Variable};
use crate::params::Range;
use crate::plant::{
    Plant, PlantMotion, PlantOutputs, PlantParams, PAYLOAD, PAYLOAD_DESCRIPTION, STROKE_POSITION,
};

/// The plant's FMU state: parameters as set, the held valve commands, and the plant once
/// initialized.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlantFmu {
    params: PlantParams,
    /// The valve commands `u[1..3]`, the FMI layer's slots (fmi2SetReal writes them in place).
    u: [f64; 3],
    plant: Option<Plant>,
}

/// What a step of [`PlantFmu`] changes: the valve commands it was given and the plant's
/// motion.
#[derive(Clone, Copy, Debug)]
pub struct PlantFmuMotion {
    u: [f64; 3],
    plant: Option<PlantMotion>,
}

impl PlantFmu {
    /// What a step changes, to restore with [`PlantFmu::restore_motion`].
    #[inline]
    pub fn motion(&self) -> PlantFmuMotion {
        PlantFmuMotion {
            u: self.u,
            plant: self.plant.as_ref().map(Plant::motion),
        }
    }

    /// The valve commands as set: all a failed step of the plant leaves changed (the plant
    /// itself changes nothing on a failed step, [`Plant::step`]).
    #[inline]
    pub fn motion_inputs(&self) -> [f64; 3] {
        self.u
    }

    /// Puts back the valve commands of [`PlantFmu::motion_inputs`].
    #[inline]
    pub fn restore_motion_inputs(&mut self, u: [f64; 3]) {
        self.u = u;
    }

    pub fn restore_motion(&mut self, motion: &PlantFmuMotion) {
        self.u = motion.u;
        if let (Some(plant), Some(saved)) = (self.plant.as_mut(), motion.plant.as_ref()) {
            plant.restore_motion(saved);
        }
    }

    /// The parameters as set.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// One number of the plant's outputs, read in place (a getter runs per variable and
    /// communication step); 0, as in `PlantOutputs::default()`, before the plant exists.
    #[inline]
    fn output(&self, pick: impl Fn(&PlantOutputs) -> f64) -> f64 {
        self.plant.as_ref().map_or(0.0, |p| pick(p.outputs()))
    }

    /// `z0` as the geometry defines it; finite (0) even for parameters that `initialize`
    /// will refuse, huge ones included, whose `z0` overflows to infinity or NaN.
    fn z0(&self) -> f64 {
        self.params
            .geometry
            .build()
            .map(|g| g.z0)
            .ok()
            .filter(|z0| z0.is_finite())
            .unwrap_or(0.0)
    }
}

impl FmuModel for PlantFmu {
    const MODEL_IDENTIFIER: &'static str = "PneumaticPlatform";
    const DESCRIPTION: &'static str = "SIMPRO 3-DOF pneumatic motion platform (RPSU-2SPS: roll, \
        pitch, heave): three electro-pneumatic actuators (4)/(5) with valve saturation, speed \
        limit and end stops, the as-built mechanism, and its stroke, IMU and encoder sensors";
    const STATE_VERSION: u32 = 3;
    const NO_DIRECT_FEEDTHROUGH: bool = true;

    fn documentation() -> Vec<pages::Section> {
        vec![
            (pages::MODEL, pages::plant_model()),
            (pages::WIRING, pages::two_fmu_wiring()),
            (pages::STEP, pages::two_fmu_step()),
        ]
    }

    fn parameter_rules() -> Vec<crate::fmi::ParameterRule> {
        super::pages::plant_rules()
    }

    fn new_default() -> Self {
        Self {
            params: PlantParams::default(),
            u: [0.0; 3],
            plant: None,
        }
    }

    const VARIABLES: &'static [Variable<Self>] = PLANT_VARIABLES;

    fn real_slots(&self) -> &[f64] {
        &self.u
    }

    fn real_slots_mut(&mut self) -> &mut [f64] {
        &mut self.u
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.001,
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        self.plant = Some(Plant::new(self.params, start_time).map_err(|e| e.to_string())?);
        Ok(())
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        match self.plant.as_mut() {
            Some(plant) => plant
                .set_sensor_params(self.params.sensors)
                .map_err(|e| e.to_string()),
            None => self.params.sensors.validate().map_err(|e| e.to_string()),
        }
    }

    /// Only a plant its own parameters give, run with the parameters the FMU reports, is
    /// accepted from serialized bytes: see [`Plant::check_consistent`].
    fn check_deserialized(&self) -> Result<(), String> {
        match &self.plant {
            Some(plant) if *plant.params() != self.params => {
                Err("the plant does not run with the parameters the FMU reports".into())
            }
            Some(plant) => plant.check_consistent(),
            None => Ok(()),
        }
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn StepLog) -> StepOutcome {
        let Some(plant) = self.plant.as_mut() else {
            return StepOutcome::Discarded("the plant was not initialized".into());
        };
        match plant.step(self.u, t, h) {
            Ok(()) => StepOutcome::Completed,
            Err(e) => StepOutcome::Discarded(e.to_string()),
        }
    }
}

type M = PlantFmu;

#[rustfmt::skip]
static PLANT_VARIABLES: &[Variable<M>] = &[
    // Inputs, kept in `u`, the FMI layer's slots.
    slot_input::<M, 0>("u[1]", "Valve command of actuator 1, relative to the valve's neutral point", "V"),
    slot_input::<M, 1>("u[2]", "Valve command of actuator 2, relative to the valve's neutral point", "V"),
    slot_input::<M, 2>("u[3]", "Valve command of actuator 3, relative to the valve's neutral point", "V"),
    // Outputs.
    output("q[1]", "Stroke of actuator 1 as its linear potentiometer reads it", "m",
        |m: &M| m.output(|o| o.measured.strokes[0])),
    output("q[2]", "Stroke of actuator 2 as its linear potentiometer reads it", "m",
        |m: &M| m.output(|o| o.measured.strokes[1])),
    output("q[3]", "Stroke of actuator 3 as its linear potentiometer reads it", "m",
        |m: &M| m.output(|o| o.measured.strokes[2])),
    output("roll", "Roll as the IMU measures it (K_M_roll * true + noise)", "rad",
        |m: &M| m.output(|o| o.measured.pose.roll)),
    output("pitch", "Pitch as the IMU measures it (K_M_pitch * true + noise)", "rad",
        |m: &M| m.output(|o| o.measured.pose.pitch)),
    output("heave", "Heave from home as the encoder measures it (K_M_heave * true + noise)", "m",
        |m: &M| m.output(|o| o.measured.pose.heave)),
    output("roll_true", "True roll of the platform", "rad", |m: &M| m.output(|o| o.true_pose.roll)),
    output("pitch_true", "True pitch of the platform", "rad", |m: &M| m.output(|o| o.true_pose.pitch)),
    output("heave_true", "True heave of the platform centre from home", "m",
        |m: &M| m.output(|o| o.true_pose.heave)),
    // Geometry (as built).
    within(Range::POSITIVE, parameter("base_radius", "Radius of the circle of base joints a_i", "m",
        |m: &M| m.params.geometry.base_radius, |m: &mut M, v| m.params.geometry.base_radius = v)),
    within(Range::POSITIVE, parameter("platform_radius", "Radius of the circle of platform joints b_i", "m",
        |m: &M| m.params.geometry.platform_radius,
        |m: &mut M, v| m.params.geometry.platform_radius = v)),
    parameter("azimuth[1]", "Azimuth of leg 1 about z (180 deg: front, on the longitudinal axis)",
        "rad", |m: &M| m.params.geometry.azimuth[0], |m: &mut M, v| m.params.geometry.azimuth[0] = v),
    parameter("azimuth[2]", "Azimuth of leg 2 about z", "rad",
        |m: &M| m.params.geometry.azimuth[1], |m: &mut M, v| m.params.geometry.azimuth[1] = v),
    parameter("azimuth[3]", "Azimuth of leg 3 about z", "rad",
        |m: &M| m.params.geometry.azimuth[2], |m: &mut M, v| m.params.geometry.azimuth[2] = v),
    within(Range::POSITIVE, parameter("l_min", "Pin-to-pin length of a leg at zero stroke", "m",
        |m: &M| m.params.geometry.l_min, |m: &mut M, v| m.params.geometry.l_min = v)),
    within(Range::POSITIVE, parameter("stroke", "Piston stroke; the end stops are at 0 and stroke", "m",
        |m: &M| m.params.geometry.stroke, |m: &mut M, v| m.params.geometry.stroke = v)),
    within(Range::NON_NEGATIVE, parameter("home_stroke", "Stroke of every leg at the home pose, which defines heave = 0", "m",
        |m: &M| m.params.geometry.home_stroke, |m: &mut M, v| m.params.geometry.home_stroke = v)),
    calculated_parameter("z0", "Height of the platform centre at the home pose", "m", |m: &M| m.z0()),
    parameter("leg_length_offset[1]",
        "As-built leg-length offset of leg 1: true length = l_min + stroke + offset", "m",
        |m: &M| m.params.geometry.leg_length_offset[0],
        |m: &mut M, v| m.params.geometry.leg_length_offset[0] = v),
    parameter("leg_length_offset[2]", "As-built leg-length offset of leg 2", "m",
        |m: &M| m.params.geometry.leg_length_offset[1],
        |m: &mut M, v| m.params.geometry.leg_length_offset[1] = v),
    parameter("leg_length_offset[3]", "As-built leg-length offset of leg 3", "m",
        |m: &M| m.params.geometry.leg_length_offset[2],
        |m: &mut M, v| m.params.geometry.leg_length_offset[2] = v),
    parameter("platform_joint_offset_x[1]", "As-built displacement of platform joint b_1 along x'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[0][0],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[0][0] = v),
    parameter("platform_joint_offset_x[2]", "As-built displacement of platform joint b_2 along x'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[1][0],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[1][0] = v),
    parameter("platform_joint_offset_x[3]", "As-built displacement of platform joint b_3 along x'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[2][0],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[2][0] = v),
    parameter("platform_joint_offset_y[1]", "As-built displacement of platform joint b_1 along y'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[0][1],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[0][1] = v),
    parameter("platform_joint_offset_y[2]", "As-built displacement of platform joint b_2 along y'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[1][1],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[1][1] = v),
    parameter("platform_joint_offset_y[3]", "As-built displacement of platform joint b_3 along y'",
        "m", |m: &M| m.params.geometry.platform_joint_offset[2][1],
        |m: &mut M, v| m.params.geometry.platform_joint_offset[2][1] = v),
    within(STROKE_POSITION, parameter("initial_stroke[1]", "Stroke of actuator 1 at the start, at rest (set it together with home_stroke to start away from the home pose)", "m",
        |m: &M| m.params.initial_strokes[0], |m: &mut M, v| m.params.initial_strokes[0] = v)),
    within(STROKE_POSITION, parameter("initial_stroke[2]", "Stroke of actuator 2 at the start, at rest (set it together with home_stroke to start away from the home pose)", "m",
        |m: &M| m.params.initial_strokes[1], |m: &mut M, v| m.params.initial_strokes[1] = v)),
    within(STROKE_POSITION, parameter("initial_stroke[3]", "Stroke of actuator 3 at the start, at rest (set it together with home_stroke to start away from the home pose)", "m",
        |m: &M| m.params.initial_strokes[2], |m: &mut M, v| m.params.initial_strokes[2] = v)),
    // Actuators: Y/U = b0 / (s (s^2 + c1 s + c0)).
    within(Range::POSITIVE, parameter("b0[1]", "Gain b0 of actuator 1, eq. (4)", "m/(V.s3)",
        |m: &M| m.params.actuators[0].b0, |m: &mut M, v| m.params.actuators[0].b0 = v)),
    within(Range::POSITIVE, parameter("b0[2]", "Gain b0 of actuator 2, eq. (5)", "m/(V.s3)",
        |m: &M| m.params.actuators[1].b0, |m: &mut M, v| m.params.actuators[1].b0 = v)),
    within(Range::POSITIVE, parameter("b0[3]", "Gain b0 of actuator 3, eq. (5)", "m/(V.s3)",
        |m: &M| m.params.actuators[2].b0, |m: &mut M, v| m.params.actuators[2].b0 = v)),
    within(Range::POSITIVE, parameter("c1[1]", "Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4)", "1/s",
        |m: &M| m.params.actuators[0].c1, |m: &mut M, v| m.params.actuators[0].c1 = v)),
    within(Range::POSITIVE, parameter("c1[2]", "Damping coefficient c1 of actuator 2, eq. (5)", "1/s",
        |m: &M| m.params.actuators[1].c1, |m: &mut M, v| m.params.actuators[1].c1 = v)),
    within(Range::POSITIVE, parameter("c1[3]", "Damping coefficient c1 of actuator 3, eq. (5)", "1/s",
        |m: &M| m.params.actuators[2].c1, |m: &mut M, v| m.params.actuators[2].c1 = v)),
    within(Range::POSITIVE, parameter("c0[1]", "Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4)", "1/s2",
        |m: &M| m.params.actuators[0].c0, |m: &mut M, v| m.params.actuators[0].c0 = v)),
    within(Range::POSITIVE, parameter("c0[2]", "Stiffness coefficient c0 of actuator 2, eq. (5)", "1/s2",
        |m: &M| m.params.actuators[1].c0, |m: &mut M, v| m.params.actuators[1].c0 = v)),
    within(Range::POSITIVE, parameter("c0[3]", "Stiffness coefficient c0 of actuator 3, eq. (5)", "1/s2",
        |m: &M| m.params.actuators[2].c0, |m: &mut M, v| m.params.actuators[2].c0 = v)),
    within(Range::POSITIVE, parameter("u_max", "Valve command saturation |u| <= u_max (MPYE-5: 0-10 V around 5 V)", "V",
        |m: &M| m.params.actuators[0].u_max,
        |m: &mut M, v| m.params.actuators.iter_mut().for_each(|a| a.u_max = v))),
    within(Range::POSITIVE, parameter("v_max", "Piston speed limit |dy/dt| <= v_max", "m/s",
        |m: &M| m.params.actuators[0].v_max,
        |m: &mut M, v| m.params.actuators.iter_mut().for_each(|a| a.v_max = v))),
    // Payload (SPEC §11): every actuator runs with b0/payload, c1/payload, c0/payload.
    // Declared with min/max (PAYLOAD, the range the plant validates), so fmi2SetReal
    // refuses a value outside it; the plant checks it again when built.
    within(PAYLOAD, parameter("payload", PAYLOAD_DESCRIPTION,
        "", |m: &M| m.params.payload, |m: &mut M, v| m.params.payload = v)),
    // Sensors.
    tunable("K_M_roll", "Measuring gain of the IMU roll", "",
        |m: &M| m.params.sensors.k_m[0], |m: &mut M, v| m.params.sensors.k_m[0] = v),
    tunable("K_M_pitch", "Measuring gain of the IMU pitch", "",
        |m: &M| m.params.sensors.k_m[1], |m: &mut M, v| m.params.sensors.k_m[1] = v),
    tunable("K_M_heave", "Measuring gain of the heave encoder", "",
        |m: &M| m.params.sensors.k_m[2], |m: &mut M, v| m.params.sensors.k_m[2] = v),
    within(Range::NON_NEGATIVE, tunable("sigma_roll", "Standard deviation of the roll noise", "rad",
        |m: &M| m.params.sensors.sigma_pose[0], |m: &mut M, v| m.params.sensors.sigma_pose[0] = v)),
    within(Range::NON_NEGATIVE, tunable("sigma_pitch", "Standard deviation of the pitch noise", "rad",
        |m: &M| m.params.sensors.sigma_pose[1], |m: &mut M, v| m.params.sensors.sigma_pose[1] = v)),
    within(Range::NON_NEGATIVE, tunable("sigma_heave", "Standard deviation of the heave noise", "m",
        |m: &M| m.params.sensors.sigma_pose[2], |m: &mut M, v| m.params.sensors.sigma_pose[2] = v)),
    within(Range::NON_NEGATIVE, tunable("sigma_q", "Standard deviation of the stroke-sensor noise", "m",
        |m: &M| m.params.sensors.sigma_q, |m: &mut M, v| m.params.sensors.sigma_q = v)),
    within(Range::POSITIVE, parameter("sensor_period", "Period at which the sensor noise is redrawn and held; the true values are read at every communication point", "s",
        |m: &M| m.params.sensors.sample_period, |m: &mut M, v| m.params.sensors.sample_period = v)),
    integer_parameter("noise_seed", "Seed of the sensor noise: the same seed, the same run",
        |m: &M| m.params.sensors.seed as i32, |m: &mut M, v| m.params.sensors.seed = v as u32),
];
