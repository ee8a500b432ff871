//! `CascadeController`: the controller FMU.

use serde::{Deserialize, Serialize};

use super::declare::{
    bounded_integer_parameter, concat, nominal_geometry, output, parameter, slot_input, tunable,
    within, NominalGeometry, NOMINAL_GEOMETRY_LEN,
};
use crate::control::{
    CascadeController, CascadeParams, ControlMode, ControllerInputs, ControllerMotion,
    ControllerOutputs, JointDesign, FF_GAIN, REFERENCE_BANDWIDTH_RANGE, REFERENCE_LIMIT,
};
use crate::fmi::{DefaultExperiment, FmuModel, StepLog, StepOutcome, Variable};
use crate::kinematics::Pose;
use crate::params::Range;
use crate::plant::{PAYLOAD, PAYLOAD_DESCRIPTION};

/// The controller's FMU state: parameters as set, the inputs, and the controller once
/// initialized.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ControllerFmu {
    params: CascadeParams,
    /// The nine inputs, the FMI layer's slots (a master's fmi2SetReal writes them in
    /// place), in the order of the fields of the `ControllerInputs` they stand for (see
    /// [`Input`]): serialized, they are the same nine numbers in the same order.
    inputs: [f64; INPUTS],
    controller: Option<CascadeController>,
    /// Whether this instance has warned that its communication step is longer than
    /// `T_inner` (once per instance: the master's step does not change).
    warned_long_step: bool,
}

/// The longest communication step at which the two-FMU loop was measured stable and meeting
/// every SPEC §6 minimum result (fmpy, Gauss-Seidel): the joint loops close through the
/// master, so they see measurements held for a whole step. At 4 ms the loop is still stable
/// but joint control leaves 0.6 mm (SPEC §6: < 0.1 mm); at 5 ms it oscillates, from 10 ms a
/// stroke hits its end stop. Measured by `platform-cosim step-sizes`;
/// `tests/python/test_step_sizes.py` checks the claim.
pub const LARGEST_STABLE_STEP: f64 = 0.003;

/// The inputs, by their element of [`ControllerFmu::inputs`].
#[derive(Clone, Copy)]
#[repr(usize)]
enum Input {
    RollRef,
    PitchRef,
    HeaveRef,
    Roll,
    Pitch,
    Heave,
    Q1,
    Q2,
    Q3,
}

const INPUTS: usize = 9;

/// Element `input` of the slots, as a const generic argument.
const fn at(input: Input) -> usize {
    input as usize
}

/// What a step of [`ControllerFmu`] changes: its inputs, whether it warned, and the
/// controller's motion.
#[derive(Clone, Copy, Debug)]
pub struct ControllerFmuMotion {
    inputs: [f64; INPUTS],
    warned_long_step: bool,
    controller: Option<ControllerMotion>,
}

impl ControllerFmu {
    /// What a step changes, to restore with [`ControllerFmu::restore_motion`].
    #[inline]
    pub fn motion(&self) -> ControllerFmuMotion {
        ControllerFmuMotion {
            inputs: self.inputs,
            warned_long_step: self.warned_long_step,
            controller: self.controller.as_ref().map(CascadeController::motion),
        }
    }

    pub fn restore_motion(&mut self, motion: &ControllerFmuMotion) {
        self.inputs = motion.inputs;
        self.warned_long_step = motion.warned_long_step;
        if let (Some(controller), Some(saved)) =
            (self.controller.as_mut(), motion.controller.as_ref())
        {
            controller.restore_motion(saved);
        }
    }

    /// An uninitialized controller with `params` (its inputs at their defaults).
    pub fn with_params(params: CascadeParams) -> Self {
        Self {
            params,
            ..Self::new_default()
        }
    }

    /// The parameters as set.
    pub fn params(&self) -> &CascadeParams {
        &self.params
    }

    /// Runs the controller's inner sample `n` alone with the inputs as set (see
    /// [`CascadeController::do_sample`]): for the closed loop in one FMU, which steps the
    /// plant between samples.
    #[inline]
    pub fn do_sample(&mut self, n: u64, log: &mut dyn StepLog) -> StepOutcome {
        let inputs = self.controller_inputs();
        let Some(controller) = self.controller.as_mut() else {
            return StepOutcome::Discarded("the controller was not initialized".into());
        };
        let events = controller.do_sample(n, &inputs);
        super::workspace_log::report(&events, log)
    }

    /// Starts a communication step of `samples` inner samples run by
    /// [`ControllerFmu::do_sample`] (see [`CascadeController::begin_step`]).
    #[inline]
    pub fn begin_step(&mut self, samples: u64) {
        if let Some(controller) = self.controller.as_mut() {
            controller.begin_step(samples);
        }
    }

    /// The controller, once initialized.
    pub fn controller(&self) -> Option<&CascadeController> {
        self.controller.as_ref()
    }

    /// One number of the controller's outputs, read in place (a getter runs per variable and
    /// communication step); 0, as in `ControllerOutputs::default()`, before the controller
    /// exists (readable in the Error state after a failed initialization).
    #[inline]
    fn output(&self, pick: impl Fn(&ControllerOutputs) -> f64) -> f64 {
        self.controller.as_ref().map_or(0.0, |c| pick(c.outputs()))
    }

    /// The inputs as the controller takes them.
    fn controller_inputs(&self) -> ControllerInputs {
        let [roll_ref, pitch_ref, heave_ref, roll, pitch, heave, q1, q2, q3] = self.inputs;
        ControllerInputs {
            reference: Pose::new(roll_ref, pitch_ref, heave_ref),
            measured_pose: Pose::new(roll, pitch, heave),
            measured_strokes: [q1, q2, q3],
        }
    }
}

/// The most controller samples one communication step may run, so that a mistyped step size
/// (1e9 s) is refused at once instead of computing for hours.
const MAX_SAMPLES_PER_STEP: f64 = 1e7;
/// Steps up to this many samples pass [`FmuModel::check_step_size`] without the division
/// the exact count needs: `h ≤ 0.5·MAX·T_inner` guarantees `h / T_inner ≤ MAX` whatever the
/// rounding, so only the rare long steps are counted exactly.
const SURELY_ALLOWED_SAMPLES: f64 = 0.5 * MAX_SAMPLES_PER_STEP;

impl FmuModel for ControllerFmu {
    const MODEL_IDENTIFIER: &'static str = "CascadeController";
    const DESCRIPTION: &'static str = "Kinematic task-space cascade controller of the SIMPRO \
        platform (Izaguirre, Hernandez, Urquijo): decoupled joint controllers (7)/(8) every \
        T_inner inside a task-space integral loop (16) every T_outer, with the nominal inverse \
        kinematics";
    const STATE_VERSION: u32 = 4;
    const NO_DIRECT_FEEDTHROUGH: bool = true;

    fn documentation() -> Vec<super::pages::Section> {
        use super::pages;
        vec![
            (pages::MODEL, pages::controller_model()),
            (pages::WIRING, pages::two_fmu_wiring()),
            (pages::STEP, pages::two_fmu_step()),
        ]
    }

    fn parameter_rules() -> Vec<crate::fmi::ParameterRule> {
        super::pages::controller_parameter_rules()
    }

    fn new_default() -> Self {
        let params = CascadeParams::default();
        // Measurements start at the home pose, so a controller run alone with its defaults
        // sits at rest instead of chasing strokes of 0.
        let mut inputs = [0.0; INPUTS];
        inputs[at(Input::Q1)..=at(Input::Q3)].fill(params.geometry.home_stroke);
        Self {
            params,
            inputs,
            controller: None,
            warned_long_step: false,
        }
    }

    const VARIABLES: &'static [Variable<Self>] = &CONTROLLER_VARIABLES;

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
            step_size: 0.001,
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        self.controller =
            Some(CascadeController::new(self.params, start_time).map_err(|e| e.to_string())?);
        Ok(())
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        match self.controller.as_mut() {
            Some(c) => c.set_k_i(self.params.k_i).map_err(|e| e.to_string()),
            None => self.params.validate().map_err(|e| e.to_string()),
        }
    }

    /// Only a controller its own parameters give is accepted from serialized bytes: see
    /// [`CascadeController::check_consistent`].
    fn check_deserialized(&self) -> Result<(), String> {
        match &self.controller {
            Some(controller) => controller.check_consistent(),
            None => Ok(()),
        }
    }

    /// The limit counts the samples of the controller that will run them: in a restored
    /// state its `T_inner` is the one it was built with.
    #[inline]
    fn check_step_size(&self, h: f64) -> Result<(), String> {
        let t_inner = self
            .controller
            .as_ref()
            .map_or(self.params.t_inner, |c| c.params().t_inner);
        if h <= SURELY_ALLOWED_SAMPLES * t_inner {
            return Ok(());
        }
        step_too_long(h, t_inner)
    }

    /// Inlined into the FMI layer's fmi2DoStep (another crate), with the controller step.
    #[inline]
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        let inputs = self.controller_inputs();
        let Some(controller) = self.controller.as_mut() else {
            return StepOutcome::Discarded("the controller was not initialized".into());
        };
        let t_inner = controller.params().t_inner;
        let events = controller.do_step(t, h, &inputs);
        let outcome = super::workspace_log::report(&events, log);
        // Longer than T_inner by more than rounding (a master's step computed as a
        // difference of times).
        if h - t_inner > 1e-9 * t_inner && !self.warned_long_step {
            self.warned_long_step = true;
            warn_long_step(h, t_inner, log);
            return StepOutcome::CompletedWithWarning;
        }
        outcome
    }
}

/// The warning of a communication step longer than `T_inner`.
#[cold]
#[inline(never)]
fn warn_long_step(h: f64, t_inner: f64, log: &mut dyn StepLog) {
    log.warning(format_args!(
        "communication step {h} s is longer than T_inner = {t_inner} s: the joint loops close \
         through the master and see the measurements held for a whole step. The two-FMU loop \
         was measured stable and accurate (every minimum result of docs/specification.md §6 met) up to \
         {LARGEST_STABLE_STEP} s; beyond it the joints lose accuracy, from 5 ms the platform \
         oscillates and from 10 ms it hits its end stops. Use MotionSystem.fmu (plant and \
         controller in one FMU, exact at any communication step) for longer steps"
    ));
}

/// Counts the samples of a long step exactly; refuses it beyond the limit.
#[cold]
#[inline(never)]
fn step_too_long(h: f64, t_inner: f64) -> Result<(), String> {
    let samples = h / t_inner;
    if samples > MAX_SAMPLES_PER_STEP {
        return Err(format!(
            "a step of {h} s needs {samples:.3e} joint-controller samples of T_inner = {} s; \
             one step may run at most {MAX_SAMPLES_PER_STEP:e} ({} s)",
            t_inner,
            MAX_SAMPLES_PER_STEP * t_inner
        ));
    }
    Ok(())
}

type M = ControllerFmu;

impl NominalGeometry for ControllerFmu {
    fn nominal_geometry(&self) -> &crate::kinematics::GeometryParams {
        &self.params.geometry
    }
    fn nominal_geometry_mut(&mut self) -> &mut crate::kinematics::GeometryParams {
        &mut self.params.geometry
    }
}

#[rustfmt::skip]
const CONTROLLER_OWN: &[Variable<M>] = &[
    // Inputs: references.
    slot_input::<M, { at(Input::RollRef) }>("roll_ref", "Roll reference", "rad"),
    slot_input::<M, { at(Input::PitchRef) }>("pitch_ref", "Pitch reference", "rad"),
    slot_input::<M, { at(Input::HeaveRef) }>("heave_ref", "Heave reference, from home", "m"),
    // Inputs: measurements (connect to the plant's outputs of the same name).
    slot_input::<M, { at(Input::Q1) }>("q[1]", "Measured stroke of actuator 1", "m"),
    slot_input::<M, { at(Input::Q2) }>("q[2]", "Measured stroke of actuator 2", "m"),
    slot_input::<M, { at(Input::Q3) }>("q[3]", "Measured stroke of actuator 3", "m"),
    slot_input::<M, { at(Input::Roll) }>("roll", "Measured roll (IMU)", "rad"),
    slot_input::<M, { at(Input::Pitch) }>("pitch", "Measured pitch (IMU)", "rad"),
    slot_input::<M, { at(Input::Heave) }>("heave", "Measured heave (encoder), from home", "m"),
    // Outputs.
    output("u[1]", "Valve command of actuator 1, relative to the valve's neutral point", "V",
        |m: &M| m.output(|o| o.u[0])),
    output("u[2]", "Valve command of actuator 2, relative to the valve's neutral point", "V",
        |m: &M| m.output(|o| o.u[1])),
    output("u[3]", "Valve command of actuator 3, relative to the valve's neutral point", "V",
        |m: &M| m.output(|o| o.u[2])),
    output("q_ref[1]", "Stroke set-point of actuator 1", "m", |m: &M| m.output(|o| o.q_ref[0])),
    output("q_ref[2]", "Stroke set-point of actuator 2", "m", |m: &M| m.output(|o| o.q_ref[1])),
    output("q_ref[3]", "Stroke set-point of actuator 3", "m", |m: &M| m.output(|o| o.q_ref[2])),
    output("roll_c", "Task-space command x_c: roll (the reference in joint mode)", "rad",
        |m: &M| m.output(|o| o.x_c.roll)),
    output("pitch_c", "Task-space command x_c: pitch", "rad", |m: &M| m.output(|o| o.x_c.pitch)),
    output("heave_c", "Task-space command x_c: heave", "m", |m: &M| m.output(|o| o.x_c.heave)),
    // Loops.
    // An Integer, not an Enumeration: the OSP libcosim and ECOS masters drop FMI 2.0
    // Enumeration variables, so their users could not choose the mode (SPEC §5).
    bounded_integer_parameter("mode",
        "Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every \
         inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = \
         IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, \
         and every leg following one reference model with the actuator's inverse fed forward, so \
         one axis's reference moves no other axis)",
        ControlMode::FMI_RANGE,
        // The FMI layer refuses values outside [min, max] before the setter.
        |m: &M| m.params.mode.to_fmi(),
        |m: &mut M, v| m.params.mode = ControlMode::from_fmi(v).unwrap_or(m.params.mode)),
    within(Range::NON_NEGATIVE, tunable("K_I[1]", "Task integral gain of roll, eq. (14)", "1/s",
        |m: &M| m.params.k_i[0], |m: &mut M, v| m.params.k_i[0] = v)),
    within(Range::NON_NEGATIVE, tunable("K_I[2]", "Task integral gain of pitch, eq. (14)", "1/s",
        |m: &M| m.params.k_i[1], |m: &mut M, v| m.params.k_i[1] = v)),
    within(Range::NON_NEGATIVE, tunable("K_I[3]", "Task integral gain of heave, eq. (14)", "1/s",
        |m: &M| m.params.k_i[2], |m: &mut M, v| m.params.k_i[2] = v)),
    within(Range::POSITIVE, parameter("T_inner", "Sample period of the joint controllers", "s",
        |m: &M| m.params.t_inner, |m: &mut M, v| m.params.t_inner = v)),
    within(Range::POSITIVE, parameter("T_outer", "Sample period of the task loop; a whole multiple of T_inner", "s",
        |m: &M| m.params.t_outer, |m: &mut M, v| m.params.t_outer = v)),
    within(Range::POSITIVE, parameter("u_max", "Valve command limit |u| <= u_max; the joint integrators stop winding up there", "V",
        |m: &M| m.params.u_max, |m: &mut M, v| m.params.u_max = v)),
    // Joint controllers (7)/(8): C(s) = jc_gain (s^2 + jc_num_b1 s + jc_num_b0)(s + jc_zero) / (s (s^2 + jc_den_a1 s + jc_den_a0)).
    within(Range::POSITIVE, parameter("jc_gain[1]", "Gain of joint controller 1, eq. (7)", "V/m",
        |m: &M| m.params.joint[0].gain, |m: &mut M, v| m.params.joint[0].gain = v)),
    within(Range::POSITIVE, parameter("jc_gain[2]", "Gain of joint controller 2, eq. (8)", "V/m",
        |m: &M| m.params.joint[1].gain, |m: &mut M, v| m.params.joint[1].gain = v)),
    within(Range::POSITIVE, parameter("jc_gain[3]", "Gain of joint controller 3, eq. (8)", "V/m",
        |m: &M| m.params.joint[2].gain, |m: &mut M, v| m.params.joint[2].gain = v)),
    parameter("jc_num_b1[1]", "Numerator s coefficient of joint controller 1", "1/s",
        |m: &M| m.params.joint[0].num_b1, |m: &mut M, v| m.params.joint[0].num_b1 = v),
    parameter("jc_num_b1[2]", "Numerator s coefficient of joint controller 2", "1/s",
        |m: &M| m.params.joint[1].num_b1, |m: &mut M, v| m.params.joint[1].num_b1 = v),
    parameter("jc_num_b1[3]", "Numerator s coefficient of joint controller 3", "1/s",
        |m: &M| m.params.joint[2].num_b1, |m: &mut M, v| m.params.joint[2].num_b1 = v),
    parameter("jc_num_b0[1]", "Numerator constant of joint controller 1", "1/s2",
        |m: &M| m.params.joint[0].num_b0, |m: &mut M, v| m.params.joint[0].num_b0 = v),
    parameter("jc_num_b0[2]", "Numerator constant of joint controller 2", "1/s2",
        |m: &M| m.params.joint[1].num_b0, |m: &mut M, v| m.params.joint[1].num_b0 = v),
    parameter("jc_num_b0[3]", "Numerator constant of joint controller 3", "1/s2",
        |m: &M| m.params.joint[2].num_b0, |m: &mut M, v| m.params.joint[2].num_b0 = v),
    parameter("jc_zero[1]", "Real zero of joint controller 1", "1/s",
        |m: &M| m.params.joint[0].zero, |m: &mut M, v| m.params.joint[0].zero = v),
    parameter("jc_zero[2]", "Real zero of joint controller 2", "1/s",
        |m: &M| m.params.joint[1].zero, |m: &mut M, v| m.params.joint[1].zero = v),
    parameter("jc_zero[3]", "Real zero of joint controller 3", "1/s",
        |m: &M| m.params.joint[2].zero, |m: &mut M, v| m.params.joint[2].zero = v),
    within(Range::POSITIVE, parameter("jc_den_a1[1]", "Denominator s coefficient of joint controller 1", "1/s",
        |m: &M| m.params.joint[0].den_a1, |m: &mut M, v| m.params.joint[0].den_a1 = v)),
    within(Range::POSITIVE, parameter("jc_den_a1[2]", "Denominator s coefficient of joint controller 2", "1/s",
        |m: &M| m.params.joint[1].den_a1, |m: &mut M, v| m.params.joint[1].den_a1 = v)),
    within(Range::POSITIVE, parameter("jc_den_a1[3]", "Denominator s coefficient of joint controller 3", "1/s",
        |m: &M| m.params.joint[2].den_a1, |m: &mut M, v| m.params.joint[2].den_a1 = v)),
    within(Range::POSITIVE, parameter("jc_den_a0[1]", "Denominator constant of joint controller 1", "1/s2",
        |m: &M| m.params.joint[0].den_a0, |m: &mut M, v| m.params.joint[0].den_a0 = v)),
    within(Range::POSITIVE, parameter("jc_den_a0[2]", "Denominator constant of joint controller 2", "1/s2",
        |m: &M| m.params.joint[1].den_a0, |m: &mut M, v| m.params.joint[1].den_a0 = v)),
    within(Range::POSITIVE, parameter("jc_den_a0[3]", "Denominator constant of joint controller 3", "1/s2",
        |m: &M| m.params.joint[2].den_a0, |m: &mut M, v| m.params.joint[2].den_a0 = v)),
    // Which joint controllers run (ours: the robust design beside the paper's).
    bounded_integer_parameter("design",
        "Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin >= 45 deg and gain margin >= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)",
        JointDesign::FMI_RANGE,
        // The FMI layer refuses values outside [min, max] before the setter.
        |m: &M| m.params.design.to_fmi(),
        |m: &mut M, v| m.params.design = JointDesign::from_fmi(v).unwrap_or(m.params.design)),
    // Robust joint controllers, same form as (7)/(8): C(s) = rjc_gain (s^2 + rjc_num_b1 s + rjc_num_b0)(s + rjc_zero) / (s (s^2 + rjc_den_a1 s + rjc_den_a0)).
    within(Range::POSITIVE, parameter("rjc_gain[1]", "Gain of robust joint controller 1", "V/m",
        |m: &M| m.params.robust_joint[0].gain, |m: &mut M, v| m.params.robust_joint[0].gain = v)),
    within(Range::POSITIVE, parameter("rjc_gain[2]", "Gain of robust joint controller 2", "V/m",
        |m: &M| m.params.robust_joint[1].gain, |m: &mut M, v| m.params.robust_joint[1].gain = v)),
    within(Range::POSITIVE, parameter("rjc_gain[3]", "Gain of robust joint controller 3", "V/m",
        |m: &M| m.params.robust_joint[2].gain, |m: &mut M, v| m.params.robust_joint[2].gain = v)),
    parameter("rjc_num_b1[1]", "Numerator s coefficient of robust joint controller 1", "1/s",
        |m: &M| m.params.robust_joint[0].num_b1, |m: &mut M, v| m.params.robust_joint[0].num_b1 = v),
    parameter("rjc_num_b1[2]", "Numerator s coefficient of robust joint controller 2", "1/s",
        |m: &M| m.params.robust_joint[1].num_b1, |m: &mut M, v| m.params.robust_joint[1].num_b1 = v),
    parameter("rjc_num_b1[3]", "Numerator s coefficient of robust joint controller 3", "1/s",
        |m: &M| m.params.robust_joint[2].num_b1, |m: &mut M, v| m.params.robust_joint[2].num_b1 = v),
    parameter("rjc_num_b0[1]", "Numerator constant of robust joint controller 1", "1/s2",
        |m: &M| m.params.robust_joint[0].num_b0, |m: &mut M, v| m.params.robust_joint[0].num_b0 = v),
    parameter("rjc_num_b0[2]", "Numerator constant of robust joint controller 2", "1/s2",
        |m: &M| m.params.robust_joint[1].num_b0, |m: &mut M, v| m.params.robust_joint[1].num_b0 = v),
    parameter("rjc_num_b0[3]", "Numerator constant of robust joint controller 3", "1/s2",
        |m: &M| m.params.robust_joint[2].num_b0, |m: &mut M, v| m.params.robust_joint[2].num_b0 = v),
    parameter("rjc_zero[1]", "Real zero of robust joint controller 1", "1/s",
        |m: &M| m.params.robust_joint[0].zero, |m: &mut M, v| m.params.robust_joint[0].zero = v),
    parameter("rjc_zero[2]", "Real zero of robust joint controller 2", "1/s",
        |m: &M| m.params.robust_joint[1].zero, |m: &mut M, v| m.params.robust_joint[1].zero = v),
    parameter("rjc_zero[3]", "Real zero of robust joint controller 3", "1/s",
        |m: &M| m.params.robust_joint[2].zero, |m: &mut M, v| m.params.robust_joint[2].zero = v),
    within(Range::POSITIVE, parameter("rjc_den_a1[1]", "Denominator s coefficient of robust joint controller 1", "1/s",
        |m: &M| m.params.robust_joint[0].den_a1, |m: &mut M, v| m.params.robust_joint[0].den_a1 = v)),
    within(Range::POSITIVE, parameter("rjc_den_a1[2]", "Denominator s coefficient of robust joint controller 2", "1/s",
        |m: &M| m.params.robust_joint[1].den_a1, |m: &mut M, v| m.params.robust_joint[1].den_a1 = v)),
    within(Range::POSITIVE, parameter("rjc_den_a1[3]", "Denominator s coefficient of robust joint controller 3", "1/s",
        |m: &M| m.params.robust_joint[2].den_a1, |m: &mut M, v| m.params.robust_joint[2].den_a1 = v)),
    within(Range::POSITIVE, parameter("rjc_den_a0[1]", "Denominator constant of robust joint controller 1", "1/s2",
        |m: &M| m.params.robust_joint[0].den_a0, |m: &mut M, v| m.params.robust_joint[0].den_a0 = v)),
    within(Range::POSITIVE, parameter("rjc_den_a0[2]", "Denominator constant of robust joint controller 2", "1/s2",
        |m: &M| m.params.robust_joint[1].den_a0, |m: &mut M, v| m.params.robust_joint[1].den_a0 = v)),
    within(Range::POSITIVE, parameter("rjc_den_a0[3]", "Denominator constant of robust joint controller 3", "1/s2",
        |m: &M| m.params.robust_joint[2].den_a0, |m: &mut M, v| m.params.robust_joint[2].den_a0 = v)),
    within(FF_GAIN, parameter("ff_velocity_gain[1]", "Set-point speed fed forward to valve 1 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off", "V.s/m",
        |m: &M| m.params.ff_velocity_gain[0], |m: &mut M, v| m.params.ff_velocity_gain[0] = v)),
    within(FF_GAIN, parameter("ff_velocity_gain[2]", "Set-point speed fed forward to valve 2 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off", "V.s/m",
        |m: &M| m.params.ff_velocity_gain[1], |m: &mut M, v| m.params.ff_velocity_gain[1] = v)),
    within(FF_GAIN, parameter("ff_velocity_gain[3]", "Set-point speed fed forward to valve 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off", "V.s/m",
        |m: &M| m.params.ff_velocity_gain[2], |m: &mut M, v| m.params.ff_velocity_gain[2] = v)),
    within(FF_GAIN, parameter("ff_acceleration_gain[1]", "Set-point acceleration fed forward to valve 1 (cascade_ff): c1/b0 of the actuator model, which the payload does not change", "V.s2/m",
        |m: &M| m.params.ff_acceleration_gain[0], |m: &mut M, v| m.params.ff_acceleration_gain[0] = v)),
    within(FF_GAIN, parameter("ff_acceleration_gain[2]", "Set-point acceleration fed forward to valve 2 (cascade_ff): c1/b0 of the actuator model, which the payload does not change", "V.s2/m",
        |m: &M| m.params.ff_acceleration_gain[1], |m: &mut M, v| m.params.ff_acceleration_gain[1] = v)),
    within(FF_GAIN, parameter("ff_acceleration_gain[3]", "Set-point acceleration fed forward to valve 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change", "V.s2/m",
        |m: &M| m.params.ff_acceleration_gain[2], |m: &mut M, v| m.params.ff_acceleration_gain[2] = v)),
    within(FF_GAIN, parameter("ff_jerk_gain[1]", "Set-point jerk fed forward to valve 1 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload", "V.s3/m",
        |m: &M| m.params.ff_jerk_gain[0], |m: &mut M, v| m.params.ff_jerk_gain[0] = v)),
    within(FF_GAIN, parameter("ff_jerk_gain[2]", "Set-point jerk fed forward to valve 2 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload", "V.s3/m",
        |m: &M| m.params.ff_jerk_gain[1], |m: &mut M, v| m.params.ff_jerk_gain[1] = v)),
    within(FF_GAIN, parameter("ff_jerk_gain[3]", "Set-point jerk fed forward to valve 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload", "V.s3/m",
        |m: &M| m.params.ff_jerk_gain[2], |m: &mut M, v| m.params.ff_jerk_gain[2] = v)),
    within(PAYLOAD, parameter("payload", PAYLOAD_DESCRIPTION,
        "", |m: &M| m.params.payload, |m: &mut M, v| m.params.payload = v)),
    within(REFERENCE_BANDWIDTH_RANGE, parameter("reference_bandwidth", "Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)", "rad/s",
        |m: &M| m.params.reference_bandwidth, |m: &mut M, v| m.params.reference_bandwidth = v)),
    within(REFERENCE_LIMIT, parameter("reference_speed_limit[1]", "Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)", "rad/s",
        |m: &M| m.params.reference_speed_limit[0], |m: &mut M, v| m.params.reference_speed_limit[0] = v)),
    within(REFERENCE_LIMIT, parameter("reference_speed_limit[2]", "Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)", "rad/s",
        |m: &M| m.params.reference_speed_limit[1], |m: &mut M, v| m.params.reference_speed_limit[1] = v)),
    within(REFERENCE_LIMIT, parameter("reference_speed_limit[3]", "Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)", "m/s",
        |m: &M| m.params.reference_speed_limit[2], |m: &mut M, v| m.params.reference_speed_limit[2] = v)),
    within(REFERENCE_LIMIT, parameter("reference_acceleration_limit[1]", "Largest roll acceleration of the reference cascade_ff follows", "rad/s2",
        |m: &M| m.params.reference_acceleration_limit[0], |m: &mut M, v| m.params.reference_acceleration_limit[0] = v)),
    within(REFERENCE_LIMIT, parameter("reference_acceleration_limit[2]", "Largest pitch acceleration of the reference cascade_ff follows", "rad/s2",
        |m: &M| m.params.reference_acceleration_limit[1], |m: &mut M, v| m.params.reference_acceleration_limit[1] = v)),
    within(REFERENCE_LIMIT, parameter("reference_acceleration_limit[3]", "Largest heave acceleration of the reference cascade_ff follows", "m/s2",
        |m: &M| m.params.reference_acceleration_limit[2], |m: &mut M, v| m.params.reference_acceleration_limit[2] = v)),
    within(REFERENCE_LIMIT, parameter("reference_jerk_limit[1]", "Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves", "rad/s3",
        |m: &M| m.params.reference_jerk_limit[0], |m: &mut M, v| m.params.reference_jerk_limit[0] = v)),
    within(REFERENCE_LIMIT, parameter("reference_jerk_limit[2]", "Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves", "rad/s3",
        |m: &M| m.params.reference_jerk_limit[1], |m: &mut M, v| m.params.reference_jerk_limit[1] = v)),
    within(REFERENCE_LIMIT, parameter("reference_jerk_limit[3]", "Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves", "m/s3",
        |m: &M| m.params.reference_jerk_limit[2], |m: &mut M, v| m.params.reference_jerk_limit[2] = v)),
    within(Range::POSITIVE, parameter("set_point_speed_limit", "Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)", "m/s",
        |m: &M| m.params.set_point_speed_limit, |m: &mut M, v| m.params.set_point_speed_limit = v)),
    within(Range::POSITIVE, parameter("set_point_acceleration_limit", "Largest acceleration of the robust design's shaped set-point in joint and cascade mode", "m/s2",
        |m: &M| m.params.set_point_acceleration_limit, |m: &mut M, v| m.params.set_point_acceleration_limit = v)),
];

/// The controller's table: its own variables, then the nominal geometry for the inverse
/// kinematics (the controller knows no as-built deviation).
static CONTROLLER_VARIABLES: [Variable<M>; CONTROLLER_OWN.len() + NOMINAL_GEOMETRY_LEN] =
    concat(&[
        CONTROLLER_OWN,
        &nominal_geometry::<M>("Piston stroke; set-points are clamped to [0, stroke]"),
    ]);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::VariableKind;

    fn variable(name: &str) -> &'static Variable<ControllerFmu> {
        CONTROLLER_VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// Each input variable, written through its declaration, arrives where the controller
    /// reads that input: the slot order and [`ControllerFmu::controller_inputs`] agree.
    #[test]
    fn inputs_reach_the_controller_by_name() {
        let names = [
            "roll_ref",
            "pitch_ref",
            "heave_ref",
            "q[1]",
            "q[2]",
            "q[3]",
            "roll",
            "pitch",
            "heave",
        ];
        let mut model = ControllerFmu::new_default();
        for (k, name) in names.iter().enumerate() {
            match variable(name).kind {
                VariableKind::Real { set: Some(set), .. } => set.write(&mut model, 10.0 + k as f64),
                _ => panic!("{name} is not a settable Real"),
            }
        }
        let inputs = model.controller_inputs();
        let read = [
            inputs.reference.roll,
            inputs.reference.pitch,
            inputs.reference.heave,
            inputs.measured_strokes[0],
            inputs.measured_strokes[1],
            inputs.measured_strokes[2],
            inputs.measured_pose.roll,
            inputs.measured_pose.pitch,
            inputs.measured_pose.heave,
        ];
        let expected: Vec<f64> = (0..9).map(|k| 10.0 + k as f64).collect();
        assert_eq!(read.to_vec(), expected);
    }

    /// The inputs are serialized exactly as the `ControllerInputs` the state held before
    /// they became slots, so the state layout (and `STATE_VERSION`) did not change. Each
    /// slot gets a different value: the order counts.
    #[test]
    fn the_inputs_keep_their_serialized_form() {
        let mut model = ControllerFmu::new_default();
        for (k, slot) in model.real_slots_mut().iter_mut().enumerate() {
            *slot = 0.1 * k as f64 - 0.3;
        }
        let as_struct = postcard::to_stdvec(&model.controller_inputs()).unwrap();
        let as_slots = postcard::to_stdvec(&model.inputs).unwrap();
        assert_eq!(as_slots, as_struct);
    }

    /// Before `initialize` (readable after a failed one) every output reads what
    /// `ControllerOutputs::default()` holds.
    #[test]
    fn outputs_before_initialization_are_the_default() {
        let model = ControllerFmu::new_default();
        let default = ControllerOutputs::default();
        let expected = [
            ("u[1]", default.u[0]),
            ("u[3]", default.u[2]),
            ("q_ref[2]", default.q_ref[1]),
            ("roll_c", default.x_c.roll),
            ("heave_c", default.x_c.heave),
        ];
        for (name, value) in expected {
            let VariableKind::Real { get, .. } = variable(name).kind else {
                panic!("{name} is not a Real");
            };
            assert_eq!(get.read(&model).to_bits(), value.to_bits(), "{name}");
        }
    }

    #[test]
    fn default_inputs_hold_the_home_strokes() {
        let inputs = ControllerFmu::new_default().controller_inputs();
        let home = CascadeParams::default().geometry.home_stroke;
        assert_eq!(inputs.measured_strokes, [home; 3]);
        assert_eq!(inputs.reference, Pose::HOME);
        assert_eq!(inputs.measured_pose, Pose::HOME);
    }
}
