//! `MotionCueing`: the classical washout (SPEC §9) or predictive cueing (issue 22, parameter
//! `algorithm`) as an FMU, between an external vehicle model and `MotionSystem`.

use serde::{Deserialize, Serialize};

use super::declare::{
    boolean_parameter, bounded_integer_parameter, concat, nominal_geometry, output, parameter,
    slot_input, within, NominalGeometry, NOMINAL_GEOMETRY_LEN,
};
use crate::cueing::{Algorithm, Cueing, CueingOutputs, CueingParams, VehicleCues, G};
use crate::fmi::{DefaultExperiment, FmuModel, StepLog, StepOutcome, Variable};

use super::cueing_preview::PreviewSource;

/// The FMU state: parameters as set, the six inputs (the FMI layer's slots, in the order of
/// [`VehicleCues`]' fields), and the algorithm once initialized. The preview's drive is not
/// part of it: a constant of the instance (see [`super::cueing_preview`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CueingFmu {
    params: CueingParams,
    inputs: [f64; 6],
    /// Predictive cueing plans against the drive in `resources/preview.csv`, whose time 0 is
    /// the simulation time `preview_start`.
    preview: bool,
    preview_start: f64,
    cueing: Option<Cueing>,
    #[serde(skip)]
    resources: PreviewSource,
}

/// The most washout samples one communication step may run (a mistyped 1e9 s step is
/// refused at once instead of computing for hours).
pub(super) const MAX_SAMPLES_PER_STEP: f64 = 1e7;
/// The same for predictive cueing, whose samples re-plan every 10 ms (a solve of a few ms):
/// 1e5 samples (100 s at 1 ms) are about 1e4 solves, tens of seconds; 1e7 would be hours.
pub(super) const MAX_PLANNER_SAMPLES_PER_STEP: f64 = 1e5;

impl CueingFmu {
    /// The parameters as set.
    pub fn params(&self) -> &CueingParams {
        &self.params
    }

    fn cues(&self) -> VehicleCues {
        let [fx, fy, fz, wx, wy, wz] = self.inputs;
        VehicleCues {
            specific_force: [fx, fy, fz],
            angular_velocity: [wx, wy, wz],
        }
    }

    /// The simulator cues, computed when read; at rest before initialization.
    fn simulator(&self) -> VehicleCues {
        self.cueing
            .as_ref()
            .map_or(VehicleCues::REST, Cueing::simulator)
    }

    /// One number of the outputs; before initialization those of a platform at home.
    #[inline]
    fn output(&self, pick: impl Fn(&CueingOutputs) -> f64) -> f64 {
        match &self.cueing {
            Some(cueing) => pick(cueing.outputs()),
            None => pick(&CueingOutputs {
                reference: crate::kinematics::Pose::HOME,
                tilt: [0.0; 2],
                rotation: [0.0; 2],
                heave: 0.0,
                guard_scale: 1.0,
            }),
        }
    }
}

impl FmuModel for CueingFmu {
    const MODEL_IDENTIFIER: &'static str = "MotionCueing";
    const DESCRIPTION: &'static str = "Motion cueing for the SIMPRO roll-pitch-heave platform: \
        from the vehicle's specific force and angular velocity at the driver's head to platform \
        references inside the workspace (docs/specification.md §9), by a model-predictive \
        planner against the driver's perceived error (algorithm 2, the default, issue 22; with or \
        without a preview of the drive) or the classical washout (Reid & Nahon; algorithm 1)";
    // 2: the algorithm (issue 22): the parameters gained `algorithm` and the predictive
    // planner's, the state holds either algorithm. 3: the planner's parameters gained
    // smoothing_tilt and smoothing_heave (issue 22's tuning), `preview` and `preview_start`.
    // 4: the forecast's parameters (forecast_decay_lateral to forecast_trend_decay) and the
    // planner's cue history (session 27). 5: the guard's followers, in either algorithm's
    // state (session 29).
    const STATE_VERSION: u32 = 5;
    const NO_DIRECT_FEEDTHROUGH: bool = true;

    fn documentation() -> Vec<super::pages::Section> {
        use super::pages;
        vec![
            (pages::MODEL, pages::cueing_model()),
            (pages::WIRING, pages::cueing_wiring()),
            (pages::STEP, pages::cueing_step()),
            (pages::PREVIEW, pages::cueing_preview()),
        ]
    }

    fn parameter_rules() -> Vec<crate::fmi::ParameterRule> {
        super::pages::cueing_parameter_rules()
    }

    fn new_default() -> Self {
        Self {
            params: CueingParams::default(),
            inputs: [0.0, 0.0, G, 0.0, 0.0, 0.0],
            preview: false,
            preview_start: 0.0,
            cueing: None,
            resources: PreviewSource::default(),
        }
    }

    const VARIABLES: &'static [Variable<Self>] = &CUEING_VARIABLES;

    fn real_slots(&self) -> &[f64] {
        &self.inputs
    }

    fn real_slots_mut(&mut self) -> &mut [f64] {
        &mut self.inputs
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        }
    }

    /// The drive is read here, the first time (the FMI layer initializes a copy and keeps
    /// it, drive and all, on success); the washout ignores it, but a preview asked for and
    /// not readable is an error with either algorithm.
    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        let mut cueing = Cueing::new(self.params, start_time).map_err(|e| e.to_string())?;
        if self.preview {
            if !self.preview_start.is_finite() {
                return Err(format!(
                    "preview_start = {} is not finite",
                    self.preview_start
                ));
            }
            cueing.set_preview(Some(self.resources.drive()?), self.preview_start);
        }
        self.cueing = Some(cueing);
        Ok(())
    }

    fn set_resource_directory(&mut self, directory: &str) {
        self.resources.set_directory(directory);
    }

    /// A running planner gets this instance's drive back (read now if this instance has
    /// not read it yet), where it looked in it kept from the state.
    fn keep_instance_constants(&mut self, replaced: &Self) -> Result<(), String> {
        self.resources = replaced.resources.clone();
        let Some(cueing) = self.cueing.as_mut() else {
            return Ok(());
        };
        let drive = if self.preview {
            Some(self.resources.drive()?)
        } else {
            None
        };
        cueing.restore_preview(drive, self.preview_start)
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// A decoded washout must run with the parameters the FMU reports and be one its
    /// computations can produce (see [`Cueing::check_consistent`]).
    fn check_deserialized(&self) -> Result<(), String> {
        match &self.cueing {
            Some(cueing) if *cueing.params() != self.params => {
                Err("the washout does not run with the parameters the FMU reports".into())
            }
            Some(_) if !self.preview_start.is_finite() => Err("preview_start is not finite".into()),
            Some(cueing) => cueing.check_consistent(),
            None => Ok(()),
        }
    }

    fn check_step_size(&self, h: f64) -> Result<(), String> {
        let samples = h / self.params.period;
        let (limit, what) = match self.params.algorithm {
            Algorithm::Classical => (MAX_SAMPLES_PER_STEP, "washout"),
            Algorithm::Predictive => (MAX_PLANNER_SAMPLES_PER_STEP, "predictive cueing"),
        };
        if samples > limit {
            return Err(format!(
                "a step of {h} s needs {samples:.3e} {what} samples of T_cueing = {} s; one \
                 step may run at most {limit:e}",
                self.params.period
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        let cues = self.cues();
        let Some(cueing) = self.cueing.as_mut() else {
            return StepOutcome::Discarded("the washout was not initialized".into());
        };
        // The planner's first fallback of the run is logged (once; solver_fallbacks counts
        // every one).
        if let Some(message) = cueing.do_step(t, h, &cues) {
            log.event(format_args!("{message}"));
        }
        StepOutcome::Completed
    }
}

type M = CueingFmu;

impl NominalGeometry for CueingFmu {
    fn nominal_geometry(&self) -> &crate::kinematics::GeometryParams {
        &self.params.geometry
    }
    fn nominal_geometry_mut(&mut self) -> &mut crate::kinematics::GeometryParams {
        &mut self.params.geometry
    }
}

#[rustfmt::skip]
const CUEING_OWN: &[Variable<M>] = &[
    // Inputs: the vehicle at the driver's head, ISO 8855 axes.
    slot_input::<M, 0>("f_x", "Specific force at the driver's head along x (forward), vehicle axes ISO 8855", "m/s2"),
    slot_input::<M, 1>("f_y", "Specific force at the driver's head along y (left)", "m/s2"),
    slot_input::<M, 2>("f_z", "Specific force at the driver's head along z (up); +9.81 at rest", "m/s2"),
    slot_input::<M, 3>("omega_x", "Angular velocity of the vehicle about x (roll rate)", "rad/s"),
    slot_input::<M, 4>("omega_y", "Angular velocity of the vehicle about y (pitch rate)", "rad/s"),
    slot_input::<M, 5>("omega_z", "Angular velocity of the vehicle about z (yaw rate; the platform has no yaw)", "rad/s"),
    // Outputs: the references, in the platform's frame (SPEC §2: x backwards).
    output("roll_ref", "Roll reference of the platform (about x backwards)", "rad", |m: &M| m.output(|o| o.reference.roll)),
    output("pitch_ref", "Pitch reference of the platform (about y right); negative lowers the front", "rad", |m: &M| m.output(|o| o.reference.pitch)),
    output("heave_ref", "Heave reference of the platform, from home", "m", |m: &M| m.output(|o| o.reference.heave)),
    // Diagnostics.
    output("roll_tilt", "Tilt-coordination part of the roll reference, before the guard", "rad", |m: &M| m.output(|o| o.tilt[0])),
    output("pitch_tilt", "Tilt-coordination part of the pitch reference, before the guard", "rad", |m: &M| m.output(|o| o.tilt[1])),
    output("roll_rot", "Rotational (high-passed roll rate) part of the roll reference, before the guard", "rad", |m: &M| m.output(|o| o.rotation[0])),
    output("pitch_rot", "Rotational (high-passed pitch rate) part of the pitch reference, before the guard", "rad", |m: &M| m.output(|o| o.rotation[1])),
    output("heave_washout", "Heave the washout asks for, before the guard", "m", |m: &M| m.output(|o| o.heave)),
    output("solver_fallbacks", "Predictive cueing (algorithm 2): re-plans whose QP solve gave no plan within its iteration budget, each replaced by the shifted previous plan (then a return home); the first is logged. 0 for the classical washout", "", |m: &M| m.cueing.as_ref().map_or(0.0, |c| c.solver_fallbacks() as f64)),
    output("guard_scale", "1 where the workspace guard passed the reference unchanged; below 1 where it scaled it back", "", |m: &M| m.output(|o| o.guard_scale)),
    output("f_sim_x", "Specific force the references give at the driver's head, x (forward)", "m/s2", |m: &M| m.simulator().specific_force[0]),
    output("f_sim_y", "Specific force the references give at the driver's head, y (left)", "m/s2", |m: &M| m.simulator().specific_force[1]),
    output("f_sim_z", "Specific force the references give at the driver's head, z (up)", "m/s2", |m: &M| m.simulator().specific_force[2]),
    output("omega_sim_x", "Angular velocity the references give, about x (forward)", "rad/s", |m: &M| m.simulator().angular_velocity[0]),
    output("omega_sim_y", "Angular velocity the references give, about y (left)", "rad/s", |m: &M| m.simulator().angular_velocity[1]),
    output("omega_sim_z", "Angular velocity the references give, about z (up)", "rad/s", |m: &M| m.simulator().angular_velocity[2]),
    // The algorithm.
    // An Integer, not an Enumeration: the OSP libcosim and ECOS masters drop FMI 2.0
    // Enumeration variables (as the controller's `mode`).
    bounded_integer_parameter("algorithm",
        "The cueing algorithm: 1 the classical washout (Reid & Nahon; the parameters k_* to omega_heave_break), 2 (the default) predictive (issue 22: every 10 ms a model-predictive planner chooses the references over the next 1.09 s against the driver's perceived error through the vestibular models, with strokes and stroke rates as hard constraints; without preview it extrapolates the cues so far: each axis's cue decays, the longer the more it has kept its sign (forecast_decay*, forecast_growth*), and the plane forces' trend is carried forward (forecast_trend*); washout_tilt and washout_heave pull its plan home). Both keep the workspace guard as the last line",
        Algorithm::FMI_RANGE,
        |m: &M| m.params.algorithm.to_fmi(),
        |m: &mut M, v| m.params.algorithm = Algorithm::from_fmi(v).unwrap_or(m.params.algorithm)),
    boolean_parameter("preview",
        "Predictive cueing: plan against the drive packed into the FMU as resources/preview.csv (a scripted or recorded drive, the vehicle-cue CSV time,f_x,f_y,f_z,omega_x,omega_y,omega_z of `platform cueing --vehicle`; `platform-cosim cueing preview-fmu` packs one), the future cues known over the horizon, instead of the decaying forecast. The file is read at initialization; a missing or bad file is an error there. The washout ignores the drive",
        |m: &M| m.preview,
        |m: &mut M, v| m.preview = v),
    parameter("preview_start", "Predictive cueing with preview: the simulation time of the drive's time 0 (before it the planner forecasts as without preview; past the drive's end its last cue is held)", "s", |m: &M| m.preview_start, |m: &mut M, v| m.preview_start = v),
    within(CueingParams::FORECAST_DECAY, parameter("forecast_decay", "Predictive cueing without preview: the base time constant with which the planner expects the vehicle's longitudinal specific force f_x now to decay to rest over its horizon (f_y: forecast_decay_lateral; the rates: forecast_decay_rate)", "s", |m: &M| m.params.forecast_decay, |m: &mut M, v| m.params.forecast_decay = v)),
    within(CueingParams::FORECAST_DECAY, parameter("forecast_decay_heave", "Predictive cueing: the same for the vertical specific force f_z (road inputs are short)", "s", |m: &M| m.params.forecast_decay_heave, |m: &mut M, v| m.params.forecast_decay_heave = v)),
    within(CueingParams::WASHOUT_WEIGHT, parameter("washout_tilt", "Predictive cueing: the weight that pulls the planned roll and pitch home: the cost of 1 rad^2 held for 1 s, where a perceived error of one threshold (0.1 m/s2, 3 deg/s) held for 1 s costs 1", "", |m: &M| m.params.washout_tilt, |m: &mut M, v| m.params.washout_tilt = v)),
    within(CueingParams::WASHOUT_WEIGHT, parameter("washout_heave", "Predictive cueing: the weight that pulls the planned heave home: the cost of 1 m^2 held for 1 s, on the same scale", "", |m: &M| m.params.washout_heave, |m: &mut M, v| m.params.washout_heave = v)),
    within(CueingParams::SMOOTHING_WEIGHT, parameter("smoothing_tilt", "Predictive cueing: the weight on the planned roll and pitch accelerations: the cost of 1 (rad/s2)^2 held for 1 s, on the same scale (lower: the plan tilts harder for a cue it expects to pass)", "", |m: &M| m.params.smoothing_tilt, |m: &mut M, v| m.params.smoothing_tilt = v)),
    within(CueingParams::SMOOTHING_WEIGHT, parameter("smoothing_heave", "Predictive cueing: the weight on the planned heave acceleration: the cost of 1 (m/s2)^2 held for 1 s, on the same scale", "", |m: &M| m.params.smoothing_heave, |m: &mut M, v| m.params.smoothing_heave = v)),
    // Scaling.
    within(CueingParams::SCALE, parameter("k_f", "Scale of the longitudinal and lateral specific force", "", |m: &M| m.params.k_f, |m: &mut M, v| m.params.k_f = v)),
    within(CueingParams::SCALE, parameter("k_z", "Scale of the vertical specific force (heave channel)", "", |m: &M| m.params.k_z, |m: &mut M, v| m.params.k_z = v)),
    within(CueingParams::SCALE, parameter("k_omega", "Scale of the roll and pitch rates", "", |m: &M| m.params.k_omega, |m: &mut M, v| m.params.k_omega = v)),
    // Tilt coordination.
    within(CueingParams::FREQUENCY, parameter("omega_tilt", "Natural frequency of the tilt-coordination low-pass w^2/(s^2 + 2 zeta w s + w^2)", "1/s", |m: &M| m.params.omega_tilt, |m: &mut M, v| m.params.omega_tilt = v)),
    within(CueingParams::DAMPING, parameter("zeta_tilt", "Damping of the tilt-coordination low-pass", "", |m: &M| m.params.zeta_tilt, |m: &mut M, v| m.params.zeta_tilt = v)),
    within(CueingParams::TILT_RATE, parameter("tilt_rate_max", "Tilt rate limit (below the perception threshold of rotation)", "rad/s", |m: &M| m.params.tilt_rate_max, |m: &mut M, v| m.params.tilt_rate_max = v)),
    within(CueingParams::TILT_ACCELERATION, parameter("tilt_acceleration_max", "Tilt acceleration limit, so that the rate limit does not jerk", "rad/s2", |m: &M| m.params.tilt_acceleration_max, |m: &mut M, v| m.params.tilt_acceleration_max = v)),
    within(CueingParams::TILT_ANGLE, parameter("tilt_max", "Tilt angle limit", "rad", |m: &M| m.params.tilt_max, |m: &mut M, v| m.params.tilt_max = v)),
    // Rotation.
    within(CueingParams::FREQUENCY, parameter("omega_roll", "Natural frequency of the roll-rate high-pass s^2/(s^2 + 2 zeta w s + w^2)", "1/s", |m: &M| m.params.omega_roll, |m: &mut M, v| m.params.omega_roll = v)),
    within(CueingParams::FREQUENCY, parameter("omega_pitch", "Natural frequency of the pitch-rate high-pass", "1/s", |m: &M| m.params.omega_pitch, |m: &mut M, v| m.params.omega_pitch = v)),
    within(CueingParams::DAMPING, parameter("zeta_rotation", "Damping of the rotation high-passes", "", |m: &M| m.params.zeta_rotation, |m: &mut M, v| m.params.zeta_rotation = v)),
    // Heave.
    within(CueingParams::FREQUENCY, parameter("omega_heave", "Natural frequency of the heave high-pass s^2/(s^2 + 2 zeta w s + w^2) * s/(s + w_b)", "1/s", |m: &M| m.params.omega_heave, |m: &mut M, v| m.params.omega_heave = v)),
    within(CueingParams::DAMPING, parameter("zeta_heave", "Damping of the heave high-pass", "", |m: &M| m.params.zeta_heave, |m: &mut M, v| m.params.zeta_heave = v)),
    within(CueingParams::FREQUENCY, parameter("omega_heave_break", "Break frequency w_b of the heave high-pass's first-order part (returns the heave home)", "1/s", |m: &M| m.params.omega_heave_break, |m: &mut M, v| m.params.omega_heave_break = v)),
    within(CueingParams::PERIOD, parameter("T_cueing", "Sample period of the washout's own clock (Tustin with pre-warping)", "s", |m: &M| m.params.period, |m: &mut M, v| m.params.period = v)),
    // Workspace guard.
    within(CueingParams::STROKE_MARGIN, parameter("stroke_margin", "The references keep every nominal stroke within [stroke_margin, stroke - stroke_margin]", "m", |m: &M| m.params.stroke_margin, |m: &mut M, v| m.params.stroke_margin = v)),
    within(CueingParams::SPEED, parameter("v_max", "Piston speed limit of the platform", "m/s", |m: &M| m.params.v_max, |m: &mut M, v| m.params.v_max = v)),
    within(CueingParams::RATE_FRACTION, parameter("rate_fraction", "The references keep every stroke rate within rate_fraction * v_max", "", |m: &M| m.params.rate_fraction, |m: &mut M, v| m.params.rate_fraction = v)),
    within(CueingParams::GUARD_KNEE, parameter("guard_knee", "Fraction of the way to the workspace boundary that passes unchanged; beyond it the reference is scaled back smoothly", "", |m: &M| m.params.guard_knee, |m: &mut M, v| m.params.guard_knee = v)),
    within(CueingParams::GRAVITY, parameter("gravity", "Gravity in the vehicle model's specific force: a vehicle at rest reads f_z = gravity (set it to the vehicle model's value)", "m/s2", |m: &M| m.params.gravity, |m: &mut M, v| m.params.gravity = v)),
    within(CueingParams::HEAD_HEIGHT, parameter("head_height", "Height of the driver's head above the platform centre, where the simulator cues are computed", "m", |m: &M| m.params.head_height, |m: &mut M, v| m.params.head_height = v)),
];

/// The forecast's parameters of session 27, declared after the nominal geometry so that every
/// earlier variable keeps its value reference.
const CUEING_FORECAST: &[Variable<M>] = &[
    within(CueingParams::FORECAST_DECAY, parameter("forecast_decay_lateral", "Predictive cueing without preview: the base time constant with which the planner expects the lateral specific force f_y now to decay to rest", "s", |m: &M| m.params.forecast_decay_lateral, |m: &mut M, v| m.params.forecast_decay_lateral = v)),
    within(CueingParams::FORECAST_DECAY, parameter("forecast_decay_rate", "Predictive cueing without preview: the same for the roll and pitch rates omega_x, omega_y", "s", |m: &M| m.params.forecast_decay_rate, |m: &mut M, v| m.params.forecast_decay_rate = v)),
    within(CueingParams::FORECAST_GROWTH, parameter("forecast_growth", "Predictive cueing without preview: how f_x's decay grows with the time a the cue has kept its sign above its perception threshold, T = min(forecast_decay + forecast_growth * a^3, 3 s) (a cue held is expected to last)", "1/s2", |m: &M| m.params.forecast_growth, |m: &mut M, v| m.params.forecast_growth = v)),
    within(CueingParams::FORECAST_GROWTH, parameter("forecast_growth_lateral", "Predictive cueing without preview: the same for f_y and the rates (from forecast_decay_lateral, forecast_decay_rate)", "1/s2", |m: &M| m.params.forecast_growth_lateral, |m: &mut M, v| m.params.forecast_growth_lateral = v)),
    within(CueingParams::FORECAST_TREND, parameter("forecast_trend", "Predictive cueing without preview: the share of the rate now of f_x and f_y (filtered, 50 ms) that the planner carries forward, fading with forecast_trend_decay, so that it sees a reversal coming (0: none)", "", |m: &M| m.params.forecast_trend, |m: &mut M, v| m.params.forecast_trend = v)),
    within(CueingParams::FORECAST_DECAY, parameter("forecast_trend_decay", "Predictive cueing without preview: the time constant with which the carried-forward trend of f_x and f_y fades", "s", |m: &M| m.params.forecast_trend_decay, |m: &mut M, v| m.params.forecast_trend_decay = v)),
];

/// MotionCueing's table: its own variables, then the nominal geometry (declared as the
/// controller declares it) for the workspace guard.
static CUEING_VARIABLES: [Variable<M>;
    CUEING_OWN.len() + NOMINAL_GEOMETRY_LEN + CUEING_FORECAST.len()] = concat(&[
    CUEING_OWN,
    &nominal_geometry::<M>("Piston stroke"),
    CUEING_FORECAST,
]);
