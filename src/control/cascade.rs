//! The whole controller: task loop (60 ms) around three joint controllers (1 ms).

use serde::{Deserialize, Serialize};

use super::cascade_params::validate_k_i;
use super::fine_interpolator::{CorrectionRamp, FineInterpolator};
use super::reference_model::{InverseGains, ReferenceModel, ReferenceModelCoefficients};
use super::sample_clock::{SampleClock, SampleInstants};
use super::task_shaper::{ShaperCoefficients, ShaperLimits, TaskShaper};
use super::workspace::{clamp_strokes, inside, violation};
use super::{CascadeParams, ControlMode, JointController, JointDesign, SetPointShaper};
use crate::kinematics::{Geometry, Pose};
use crate::params::{require_finite, ParamError};

/// Largest task error (rad or m) the integrator takes in one sample. Far beyond any pose of
/// the platform (|roll|, |pitch| < 90°, |heave| < stroke): it only bounds garbage inputs.
const TASK_ERROR_LIMIT: f64 = std::f64::consts::PI;

/// Largest start offset (measured stroke − nominal inverse kinematics of the measured pose)
/// taken as a kinematic mismatch, m. The as-built rig's is under 6 mm; a larger one is not a
/// mismatch but a measurement that is not there yet (fmpy.ssp, for one, feeds 0.0 on every
/// input at the first step), and trusting it would hold the legs at that wrong offset for
/// good. Then the start is the paper's (`x_c(0)` = the measured pose, no offset).
pub const START_OFFSET_LIMIT: f64 = 0.02;

/// What the controller reads, held over a communication step (the FMU only knows them at `t`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// Task-space reference `y_ref` (roll, pitch in rad; heave in m).
    pub reference: Pose,
    /// Measured pose `y` (IMU roll and pitch, encoder heave).
    pub measured_pose: Pose,
    /// Measured strokes `q` (potentiometers), m.
    pub measured_strokes: [f64; 3],
}

impl ControllerInputs {
    /// Whether all nine values are finite. `x·0` is `±0` for every finite `x` and NaN for
    /// infinities and NaN, so the sum of those products is 0 exactly when all are finite:
    /// one test instead of nine, on every controller step.
    pub fn is_finite(&self) -> bool {
        let zero = |pose: &Pose| pose.roll * 0.0 + pose.pitch * 0.0 + pose.heave * 0.0;
        let [q1, q2, q3] = self.measured_strokes;
        zero(&self.reference) + zero(&self.measured_pose) + (q1 * 0.0 + q2 * 0.0 + q3 * 0.0) == 0.0
    }
}

/// What the controller holds between samples: the values of the last sample run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutputs {
    /// Valve commands, V, within `±u_max`.
    pub u: [f64; 3],
    /// Joint set-points, m, within `[0, stroke]`.
    pub q_ref: [f64; 3],
    /// The task-space command whose nominal inverse kinematics (before clamping) is `q_ref`:
    /// `y_ref` in joint mode, the integrator output of (16) in `cascade`, the followed
    /// (shaped) command in `cascade_ff`.
    pub x_c: Pose,
}

/// What happened during one `do_step`, for the FMI layer to log. A plain `Copy` value so the
/// controller itself never logs or allocates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepEvents {
    /// Inner sample instants that fell inside the step.
    pub samples: u64,
    /// Per leg: the sample time at which its `q_ref` started being clamped to the stroke
    /// range during this step (the first such onset, if several).
    pub clamp_started: [Option<f64>; 3],
    /// Per leg: the sample time at which its command came back inside (the last, if several).
    pub clamp_ended: [Option<f64>; 3],
    /// Per leg: whether its `q_ref` is clamped after this step.
    pub clamped: [bool; 3],
    /// The inputs, `t` or `h` were not finite: no state or output changed (the sample clock
    /// still moved past the step's instants when `t` and `h` were usable).
    pub non_finite_input: bool,
}

impl StepEvents {
    /// Whether a workspace clamp started or ended on any leg.
    #[inline]
    pub fn has_workspace_event(&self) -> bool {
        self.clamp_started
            .iter()
            .chain(self.clamp_ended.iter())
            .any(Option::is_some)
    }
}

/// State of the task-space integrator of the cascade modes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct TaskIntegrator {
    /// Whether the first outer sample (bumpless initialisation) has run.
    started: bool,
    /// `cascade`: `x_c` itself. `cascade_ff`: the correction `T_outer·Σ K_I·e(j)` added to the
    /// reference.
    state: [f64; 3],
    /// The error integrated at the next outer sample, sampled at the last one:
    /// `cascade`: `e(k − 1) = y_ref − y`, (16); `cascade_ff`: its part that the joints'
    /// tracking error does not explain (see [`CascadeController::mismatch_error`]).
    last_error: [f64; 3],
    /// The joint-space start offset `d = q(0) − IK(y(0))` (measured strokes against the
    /// nominal inverse kinematics of the measured pose, at the first task sample), the
    /// kinematic mismatch of the start pose, kept as its two terms: set-points are
    /// `q(0) + (IK(x_c) − IK(y(0)))`, so that a command equal to the measured pose gives
    /// exactly the measured strokes (bumpless, SPEC §5) instead of moving the legs by the
    /// mismatch; (16) itself is untouched. Both zero when the start measurement is not
    /// plausible ([`START_OFFSET_LIMIT`]): the set-points are then `IK(x_c)`, the paper's.
    start_strokes: [f64; 3],
    start_nominal: [f64; 3],
}

/// The paper's cascade controller (SPEC §5), with its own inner and outer sample clocks.
///
/// Everything needed to resume exactly is in this struct (no heap), so serialising it is a
/// complete FMU state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CascadeController {
    params: CascadeParams,
    /// The nominal geometry (from `params.geometry`), for inverse kinematics only.
    geometry: Geometry,
    joints: [JointController; 3],
    /// Inner sample instants; outer samples are every `outer_ratio`-th of them.
    clock: SampleClock,
    outer_ratio: u64,
    task: TaskIntegrator,
    clamped: [bool; 3],
    outputs: ControllerOutputs,
    /// `cascade_ff`: the correction `state` as applied, moved to each new value across the
    /// task period that follows it (a step of the correction would ask the reference
    /// models for a jerk spike).
    applied_correction: CorrectionRamp,
    /// The robust design's set-point shapers, one per leg; `None` before the first sample
    /// (they start at rest at the measured strokes).
    shapers: Option<[SetPointShaper; 3]>,
    /// `cascade_ff`: the task-space reference fed to the shapers, interpolated over each
    /// communication step from the reference held over the one before.
    hold: FineInterpolator,
    /// `cascade_ff`: the followed task-space command, one shaper per axis (roll, pitch,
    /// heave); `None` before the first sample (they start at rest at the measured pose).
    task_shapers: Option<[TaskShaper; 3]>,
    /// `cascade_ff`: every leg's reference model; `None` before the first sample (they start
    /// at rest at the first set-points).
    reference_models: Option<[ReferenceModel; 3]>,
    /// The reference model sampled at `T_inner` (derived from the parameters).
    model_coefficients: ReferenceModelCoefficients,
    /// The actuator inverse each leg's feedforward applies, `payload·ff_jerk_gain`,
    /// `ff_acceleration_gain`, `ff_velocity_gain` (derived from the parameters).
    inverse_gains: [InverseGains; 3],
    /// The task shapers' limits at `T_inner`, per axis (derived from the parameters).
    shaper_coefficients: [ShaperCoefficients; 3],
    /// `cascade_ff`: how far from its end stops every set-point must be for no command to
    /// need the workspace check (the shapers' largest stopping distances through the
    /// levers of [`CascadeController::within_workspace`]; derived from the parameters).
    clear_margin: f64,
    /// What a sample can carry a set-point towards its end stop beyond the shapers' stopping
    /// distances, m (derived from the parameters).
    approach_slack: f64,
}

/// Everything [`CascadeController::do_step`] changes, so that a model running the
/// controller with others can undo a step without copying the parameters and the geometry.
#[derive(Clone, Copy, Debug)]
pub struct ControllerMotion {
    joints: [JointController; 3],
    clock: SampleClock,
    task: TaskIntegrator,
    clamped: [bool; 3],
    outputs: ControllerOutputs,
    shapers: Option<[SetPointShaper; 3]>,
    hold: FineInterpolator,
    applied_correction: CorrectionRamp,
    task_shapers: Option<[TaskShaper; 3]>,
    reference_models: Option<[ReferenceModel; 3]>,
}

impl CascadeController {
    /// What a step changes, to restore with [`CascadeController::restore_motion`].
    #[inline]
    pub fn motion(&self) -> ControllerMotion {
        ControllerMotion {
            joints: self.joints,
            clock: self.clock,
            task: self.task,
            clamped: self.clamped,
            outputs: self.outputs,
            shapers: self.shapers,
            hold: self.hold,
            applied_correction: self.applied_correction,
            task_shapers: self.task_shapers,
            reference_models: self.reference_models,
        }
    }

    /// Puts the controller back where [`CascadeController::motion`] was taken (of this
    /// controller: the parameters are not part of it).
    pub fn restore_motion(&mut self, motion: &ControllerMotion) {
        self.joints = motion.joints;
        self.clock = motion.clock;
        self.task = motion.task;
        self.clamped = motion.clamped;
        self.outputs = motion.outputs;
        self.shapers = motion.shapers;
        self.hold = motion.hold;
        self.applied_correction = motion.applied_correction;
        self.task_shapers = motion.task_shapers;
        self.reference_models = motion.reference_models;
    }

    /// Validates `params` and builds the controller, whose first sample is at `start_time`.
    ///
    /// Before the first sample the outputs are `u = 0` (valve neutral), `q_ref` the nominal
    /// home strokes and `x_c` the home pose.
    pub fn new(params: CascadeParams, start_time: f64) -> Result<Self, ParamError> {
        params.validate()?;
        require_finite("startTime", start_time)?;
        let geometry = params.geometry.build()?;
        let outer_ratio = params.outer_ratio()?;
        let active = params.active_joint();
        let joint = |i: usize| JointController::new(&active[i], i, params.t_inner, params.u_max);
        let joints = [joint(0)?, joint(1)?, joint(2)?];
        let shaper_coefficients: [ShaperCoefficients; 3] = std::array::from_fn(|i| {
            let limits = ShaperLimits {
                speed: params.reference_speed_limit[i],
                acceleration: params.reference_acceleration_limit[i],
                jerk: params.reference_jerk_limit[i],
            };
            ShaperCoefficients::new(&limits, params.t_inner)
        });
        let model_coefficients =
            ReferenceModelCoefficients::new(params.reference_bandwidth, params.t_inner);
        if !model_coefficients.is_usable() {
            return Err(ParamError::new(
                "reference_bandwidth",
                params.reference_bandwidth,
                format!(
                    "gives no usable reference model at T_inner = {} s",
                    params.t_inner
                ),
            ));
        }
        let lever = levers(&geometry);
        // What one sample can add to a leg's distance to its end stop beyond what the last
        // sample's stopping distances allowed for: the travel at the speed limits and the
        // growth of the stopping distances, on every axis at once, and a millimetre.
        let approach_slack = (0..3).fold(1e-3, |sum, i| {
            sum + lever[i] * shaper_coefficients[i].largest_travel_and_growth()
        });
        let home = clamp_strokes(
            &geometry.strokes(&Pose::HOME),
            geometry.stroke,
            &[params.geometry.home_stroke; 3],
        );
        Ok(Self {
            params,
            geometry,
            joints,
            clock: SampleClock::new(start_time, params.t_inner),
            outer_ratio,
            task: TaskIntegrator {
                started: false,
                state: [0.0; 3],
                last_error: [0.0; 3],
                start_strokes: [0.0; 3],
                start_nominal: [0.0; 3],
            },
            clamped: [false; 3],
            outputs: ControllerOutputs {
                u: [0.0; 3],
                q_ref: home.q_ref,
                x_c: Pose::HOME,
            },
            shapers: None,
            hold: FineInterpolator::default(),
            applied_correction: CorrectionRamp::default(),
            task_shapers: None,
            reference_models: None,
            model_coefficients,
            inverse_gains: std::array::from_fn(|leg| InverseGains {
                jerk: params.payload * params.ff_jerk_gain[leg],
                acceleration: params.ff_acceleration_gain[leg],
                velocity: params.ff_velocity_gain[leg],
            }),
            shaper_coefficients,
            clear_margin: (0..3).fold(approach_slack, |sum, i| {
                sum + lever[i] * shaper_coefficients[i].largest_stopping_distance()
            }),
            approach_slack,
        })
    }

    /// Advances over the communication step `[t, t + h)`: runs every inner sample instant in
    /// it, with `inputs` held at their values at `t`; the outputs are then those of the last
    /// sample run (unchanged if none fell inside the step).
    ///
    /// Sample instants are `t_n = start_time + n·T_inner` with `t ≤ t_n < t + h` (to a
    /// tolerance of about `1e-9·T_inner`), counted by integer index: the result does not
    /// depend on how the master slices time, and a step with no instant inside changes
    /// nothing. Instants already run are never run again; instants before `t` that were never
    /// run (a master that skipped time) are skipped. The work is proportional to `h / T_inner`
    /// and allocates nothing.
    ///
    /// Non-finite inputs are refused, not propagated: the step's samples pass without changing
    /// any state or output, and `non_finite_input` is set (the FMI layer rejects them earlier).
    /// Inlined into the FMU adapter's step (in the FMU library's crate), so that the
    /// events, which the adapter only inspects, need not be built in memory.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64, inputs: &ControllerInputs) -> StepEvents {
        // `abs() <= MAX` is `is_finite` as a plain compare (see `SampleClock::due`).
        let times_finite = t.abs() <= f64::MAX && h.abs() <= f64::MAX;
        let due = self.clock.due(t, h);
        self.begin_step(due.end - due.start);
        self.run_samples(due, inputs, times_finite)
    }

    /// Runs inner sample `n` alone, as `do_step` over a step holding just that instant
    /// does, for a model that steps something else between samples (the closed loop in
    /// one FMU) and knows which sample is due. A sample already run is not run again.
    ///
    /// Such a model announces each communication step first with
    /// [`CascadeController::begin_step`], so that `cascade_ff` interpolates the reference
    /// over the step's samples as `do_step` does.
    #[inline]
    pub fn do_sample(&mut self, n: u64, inputs: &ControllerInputs) -> StepEvents {
        let next = self.clock.next();
        self.run_samples(n.max(next)..(n + 1).max(next), inputs, true)
    }

    #[inline]
    fn run_samples(
        &mut self,
        due: std::ops::Range<u64>,
        inputs: &ControllerInputs,
        times_finite: bool,
    ) -> StepEvents {
        let inputs_finite = inputs.is_finite();
        let mut events = StepEvents {
            samples: due.end - due.start,
            non_finite_input: !(inputs_finite && times_finite),
            ..StepEvents::default()
        };
        if inputs_finite {
            for n in due.clone() {
                self.run_sample(n, inputs, &mut events);
            }
        }
        self.clock.advance_to(due.end);
        events.clamped = self.clamped;
        events
    }

    /// Starts a communication step of `samples` inner samples run one by one with
    /// [`CascadeController::do_sample`], over which the reference is held: `cascade_ff`
    /// moves its followed reference from the last step's to this one's across them
    /// ([`FineInterpolator`]).
    #[inline]
    pub fn begin_step(&mut self, samples: u64) {
        if self.params.mode.interpolates_held_reference() {
            self.hold.begin(samples);
        }
    }

    pub fn outputs(&self) -> &ControllerOutputs {
        &self.outputs
    }

    /// The inner samples `do_step(t, h, …)` would run, by index: for a model that steps
    /// something else between them (the closed loop in one FMU).
    #[inline]
    pub fn inner_samples_due(&self, t: f64, h: f64) -> std::ops::Range<u64> {
        self.clock.due(t, h)
    }

    /// The index of the first inner sample not yet run.
    #[inline]
    pub fn next_inner_sample(&self) -> u64 {
        self.clock.next()
    }

    /// The inner sample instants.
    #[inline]
    pub fn inner_instants(&self) -> SampleInstants {
        self.clock.instants()
    }

    pub fn params(&self) -> &CascadeParams {
        &self.params
    }

    /// Legs whose `q_ref` is currently clamped to the stroke range.
    pub fn clamped_legs(&self) -> [bool; 3] {
        self.clamped
    }

    /// Checks that this controller is one [`CascadeController::new`] and `do_step` can
    /// produce: its derived constants (geometry, joint controller coefficients, sample
    /// instants, outer ratio) are those its parameters give, and its joint states and
    /// outputs are finite and within their limits.
    ///
    /// A controller decoded from serialized bytes (of another build, or edited with the
    /// checksum recomputed) may be neither, and running it could then panic (a negative
    /// `u_max` in a joint controller) or run a practically unbounded number of samples per
    /// step (a tiny sample period the step-size limit does not know of).
    pub fn check_consistent(&self) -> Result<(), String> {
        let built = CascadeController::new(self.params, self.clock.start())
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        if self.geometry != built.geometry
            || self.outer_ratio != built.outer_ratio
            || self.model_coefficients != built.model_coefficients
            || self.shaper_coefficients != built.shaper_coefficients
            || self.inverse_gains != built.inverse_gains
            || self.clear_margin.to_bits() != built.clear_margin.to_bits()
            || self.approach_slack.to_bits() != built.approach_slack.to_bits()
            || !self.clock.has_instants_of(&built.clock)
        {
            return Err("its derived constants do not match its parameters".into());
        }
        for leg in 0..3 {
            if !self.joints[leg].is_consistent_with(&built.joints[leg]) {
                return Err(format!(
                    "joint controller {} does not match its parameters, or its state is not \
                     finite",
                    leg + 1
                ));
            }
        }
        let outputs = &self.outputs;
        let outputs_in_range = outputs.u.iter().all(|u| u.abs() <= self.params.u_max)
            && outputs
                .q_ref
                .iter()
                .all(|q| (0.0..=self.geometry.stroke).contains(q))
            && outputs.x_c.is_finite()
            && self.hold.is_finite()
            && self.applied_correction.is_finite()
            && self
                .task_shapers
                .is_none_or(|s| s.iter().all(TaskShaper::is_finite))
            && self.reference_models.is_none_or(|m| {
                m.iter()
                    .all(|m| m.is_finite() && (0.0..=self.geometry.stroke).contains(&m.position()))
            })
            && (0..3).all(|i| {
                (self.task.start_strokes[i] - self.task.start_nominal[i]).abs()
                    <= START_OFFSET_LIMIT
            })
            && self
                .shapers
                .is_none_or(|s| s.iter().all(SetPointShaper::is_finite));
        if !outputs_in_range {
            return Err("its outputs are not finite or outside their limits".into());
        }
        Ok(())
    }

    /// Changes the task integrator gains from the next outer sample on. The integrator
    /// accumulates increments `T_outer·K_I·e`, so a change is bumpless.
    pub fn set_k_i(&mut self, k_i: [f64; 3]) -> Result<(), ParamError> {
        validate_k_i(&k_i)?;
        self.params.k_i = k_i;
        Ok(())
    }

    /// Inner sample `n`: new set-points where they are due (every sample in joint mode, at
    /// outer samples in the cascade modes), then the joint update with the new `q_ref`.
    ///
    /// Most samples of the cascade modes only run the three joint controllers, so that is
    /// all this function holds; the set-point update is kept out of line, where its many
    /// intermediate values do not cost the common sample register spills.
    ///
    /// `cascade_ff` updates its set-points at every inner sample, not only at the task
    /// samples ([`CascadeController::followed_set_points`]), and its legs follow the reference
    /// model ([`CascadeController::model_following_joints`]).
    #[inline]
    fn run_sample(&mut self, n: u64, inputs: &ControllerInputs, events: &mut StepEvents) {
        let task_due = || !self.task.started || n.checked_rem(self.outer_ratio) == Some(0);
        match self.params.mode {
            ControlMode::Joint => self.update_set_points(n, inputs, false, events),
            ControlMode::Cascade => {
                if task_due() {
                    self.update_set_points(n, inputs, true, events);
                }
            }
            ControlMode::CascadeFeedforward => {
                let task = task_due();
                self.followed_set_points(n, inputs, task, events);
            }
        }
        match (self.params.design, self.params.mode) {
            (JointDesign::Paper, ControlMode::Joint | ControlMode::Cascade) => {
                for leg in 0..3 {
                    let error = self.outputs.q_ref[leg] - inputs.measured_strokes[leg];
                    self.outputs.u[leg] = self.joints[leg].update(error);
                }
            }
            (_, ControlMode::CascadeFeedforward) => self.model_following_joints(inputs),
            (JointDesign::Robust, _) => self.robust_joints(inputs),
        }
    }

    /// `cascade_ff`, either design: every leg follows the common reference model driven by
    /// its set-point, with the model's inverse-actuator command fed forward, and the joint
    /// controller closes on the model's output ([`ReferenceModel`]).
    #[inline]
    fn model_following_joints(&mut self, inputs: &ControllerInputs) {
        let q_ref = self.outputs.q_ref;
        let models = self
            .reference_models
            .get_or_insert_with(|| q_ref.map(ReferenceModel::at_rest));
        for (leg, model) in models.iter_mut().enumerate() {
            let gains = &self.inverse_gains[leg];
            let sample = model.advance(q_ref[leg], &self.model_coefficients, gains);
            let error = sample.position - inputs.measured_strokes[leg];
            self.outputs.u[leg] =
                self.joints[leg].update_with_feedforward(error, sample.feedforward);
        }
    }

    /// The robust design in `joint` and `cascade` mode: each leg's set-point shaped (speed
    /// and acceleration limited), the shaped set-point's speed fed forward through `ff_velocity_gain`, and
    /// the joint controller closing on the shaped set-point.
    #[inline]
    fn robust_joints(&mut self, inputs: &ControllerInputs) {
        let stroke = self.geometry.stroke;
        let shapers = self.shapers.get_or_insert_with(|| {
            inputs
                .measured_strokes
                .map(|q| SetPointShaper::at_rest(q.clamp(0.0, stroke)))
        });
        let (t, v, a) = (
            self.params.t_inner,
            self.params.set_point_speed_limit,
            self.params.set_point_acceleration_limit,
        );
        for (leg, shaper) in shapers.iter_mut().enumerate() {
            let (set_point, speed) = shaper.advance(self.outputs.q_ref[leg], t, v, a);
            let error = set_point - inputs.measured_strokes[leg];
            let feedforward = self.params.ff_velocity_gain[leg] * speed;
            self.outputs.u[leg] = self.joints[leg].update_with_feedforward(error, feedforward);
        }
    }

    /// New joint set-points at sample `n`: `q_ref = IK(y_ref)` in joint mode, the task
    /// update's in `cascade` at a task sample (`task`; `cascade_ff` has its own,
    /// [`CascadeController::followed_set_points`]).
    #[inline(never)]
    fn update_set_points(
        &mut self,
        n: u64,
        inputs: &ControllerInputs,
        task: bool,
        events: &mut StepEvents,
    ) {
        let strokes = match self.params.mode {
            ControlMode::Joint => {
                self.outputs.x_c = inputs.reference;
                self.geometry.strokes(&inputs.reference)
            }
            _ => {
                debug_assert!(task, "cascade updates its set-points at task samples only");
                self.task_update(inputs)
            }
        };
        self.apply_set_points(n, &strokes, events);
    }

    /// `cascade_ff`'s set-points at sample `n`: the reference, interpolated over the
    /// communication step, plus the task integrator's correction (updated at a task sample,
    /// `task`) is followed by one shaper per task axis (speed and acceleration limited, so a
    /// step of the reference asks the reference models for a bounded jerk and one axis's
    /// step moves no other axis), and the set-points are `IK(shaped) + d`.
    ///
    /// The integrator's error is the shaped command less the correction, against the
    /// measured pose, less the joints' lag behind the set-points
    /// ([`CascadeController::mismatch_error`]); to first order the shapers' and the
    /// reference models' lag cancel out of it, leaving the kinematic mismatch.
    #[inline(never)]
    fn followed_set_points(
        &mut self,
        n: u64,
        inputs: &ControllerInputs,
        task: bool,
        events: &mut StepEvents,
    ) {
        let target = self.hold.next(&inputs.reference).to_array();
        if task {
            if self.task.started {
                let increment: [f64; 3] = std::array::from_fn(|i| {
                    self.params.t_outer * self.params.k_i[i] * self.task.last_error[i]
                });
                self.integrate(target, increment);
            } else {
                self.task.state = [0.0; 3];
                let plausible;
                (self.task.start_strokes, self.task.start_nominal, plausible) = start_offset(
                    &inputs.measured_strokes,
                    &self.geometry.strokes(&inputs.measured_pose),
                );
                self.task.started = true;
                // Bumpless: the followed command starts where the platform is, unless the
                // start measurement is not trusted.
                let from = if plausible && inputs.measured_pose.is_finite() {
                    inputs.measured_pose.to_array()
                } else {
                    target
                };
                self.task_shapers = Some(from.map(TaskShaper::at_rest));
            }
        }
        if task {
            self.applied_correction
                .begin(self.task.state, self.outer_ratio);
        }
        let correction = self.applied_correction.next(&self.task.state);
        let command: [f64; 3] = std::array::from_fn(|i| target[i] + correction[i]);
        let (command, unreachable) = self.within_workspace(command);
        let shapers = self
            .task_shapers
            .get_or_insert_with(|| command.map(TaskShaper::at_rest));
        let coefficients = &self.shaper_coefficients;
        let shaped = Pose::from_array(std::array::from_fn(|i| {
            shapers[i].advance(command[i], &coefficients[i])
        }));
        if shaped.is_finite() {
            self.outputs.x_c = shaped;
        }
        let strokes = self.set_point_strokes(&shaped);
        self.apply_set_points_of(n, &strokes, unreachable, events);
        if task {
            let shaped = shaped.to_array();
            let measured = inputs.measured_pose.to_array();
            self.task.last_error = std::array::from_fn(|i| {
                (shaped[i] - correction[i] - measured[i]).clamp(-TASK_ERROR_LIMIT, TASK_ERROR_LIMIT)
            });
            self.task.last_error = self.mismatch_error(inputs);
        }
    }

    /// `cascade_ff`'s command kept inside the workspace, and the legs whose set-point it
    /// would put outside: a command beyond the workspace is replaced by the point
    /// [`BOUNDARY_SHARE`] of the way from home to where the ray from home to it leaves the
    /// workspace, so the shapers stop short of the boundary instead of running on beyond
    /// it (and then taking as long to come back when the reference returns); what the
    /// shapers' landing adds stays inside.
    ///
    /// Cheap where it can be: while every leg's set-point is farther from its end stops
    /// than the followed command can travel before standing still (the shapers' stopping
    /// distances through the largest stroke per unit of each axis: the platform radius per
    /// radian, 1 per metre of heave), no command can carry it out in time to matter, and
    /// the command's own inverse kinematics is not computed: it is checked on the approach.
    fn within_workspace(&self, command: [f64; 3]) -> ([f64; 3], [bool; 3]) {
        let stroke = self.geometry.stroke;
        if !self.clamped.contains(&true) {
            let q = self.outputs.q_ref;
            let within = |margin: f64| q.iter().all(|&s| s >= margin && s <= stroke - margin);
            // First against the largest stopping distance (one compare a leg), then
            // against the shapers' own from where they are.
            if within(self.clear_margin) {
                return (command, [false; 3]);
            }
            if let Some(shapers) = &self.task_shapers {
                let lever = levers(&self.geometry);
                let margin = (0..3).fold(self.approach_slack, |sum, i| {
                    sum + lever[i] * shapers[i].stopping_distance(&self.shaper_coefficients[i])
                });
                if within(margin) {
                    return (command, [false; 3]);
                }
            }
        }
        let strokes = self.set_point_strokes(&Pose::from_array(command));
        let unreachable = strokes.map(|s| !(0.0..=stroke).contains(&s));
        if !unreachable.contains(&true) || !inside(&self.set_point_strokes(&Pose::HOME), stroke) {
            return (command, unreachable);
        }
        let fraction = BOUNDARY_SHARE * self.fraction_to_boundary(&Pose::HOME, &command);
        (command.map(|c| fraction * c), unreachable)
    }

    /// The set-points `strokes` clamped to the stroke range, with the clamp's onsets and
    /// ends at sample `n` recorded in `events`.
    #[inline]
    fn apply_set_points(&mut self, n: u64, strokes: &[f64; 3], events: &mut StepEvents) {
        self.apply_set_points_of(n, strokes, [false; 3], events);
    }

    /// [`CascadeController::apply_set_points`], with the legs of `unreachable` reported as
    /// clamped too (a command outside the workspace that the set-points were kept from).
    #[inline]
    fn apply_set_points_of(
        &mut self,
        n: u64,
        strokes: &[f64; 3],
        unreachable: [bool; 3],
        events: &mut StepEvents,
    ) {
        let mut command = clamp_strokes(strokes, self.geometry.stroke, &self.outputs.q_ref);
        for (outside, beyond) in command.outside.iter_mut().zip(unreachable) {
            *outside |= beyond;
        }
        self.outputs.q_ref = command.q_ref;
        let time = self.clock.time_of(n);
        for leg in 0..3 {
            match (self.clamped[leg], command.outside[leg]) {
                (false, true) => {
                    events.clamp_started[leg].get_or_insert(time);
                }
                (true, false) => events.clamp_ended[leg] = Some(time),
                _ => {}
            }
        }
        self.clamped = command.outside;
    }

    /// One outer sample of (16) (`cascade`); returns the strokes of the nominal inverse
    /// kinematics of the new command `x_c`, not yet clamped.
    fn task_update(&mut self, inputs: &ControllerInputs) -> [f64; 3] {
        let reference = inputs.reference.to_array();
        let measured = inputs.measured_pose.to_array();
        let base = [0.0; 3]; // (16) integrates x_c itself: no reference under it.
        let (command, strokes) = if self.task.started {
            let increment: [f64; 3] = std::array::from_fn(|i| {
                self.params.t_outer * self.params.k_i[i] * self.task.last_error[i]
            });
            self.integrate(base, increment)
        } else {
            // Bumpless start: the cascade begins where the platform is, from the measured
            // strokes: the offset makes `IK(measured pose) + d` the measured strokes.
            self.task.state = measured;
            (self.task.start_strokes, self.task.start_nominal, _) = start_offset(
                &inputs.measured_strokes,
                &self.geometry.strokes(&inputs.measured_pose),
            );
            self.task.started = true;
            let command = Pose::from_array(std::array::from_fn(|i| base[i] + self.task.state[i]));
            (command, self.set_point_strokes(&command))
        };
        // Clipped, so absurd finite inputs (1e308 against −1e308) cannot overflow the
        // integrator to ±inf and then NaN; no real pose error of this mechanism comes near.
        self.task.last_error = std::array::from_fn(|i| {
            (reference[i] - measured[i]).clamp(-TASK_ERROR_LIMIT, TASK_ERROR_LIMIT)
        });
        if command.is_finite() {
            self.outputs.x_c = command;
        }
        strokes
    }

    /// Adds as much of `increment` to the integrator as the workspace allows and returns the
    /// command `x_c = base + state (+ increment)`.
    ///
    /// Anti-windup (the integrator never runs away outside the workspace, and never locks
    /// there either):
    /// - an increment that keeps the command inside is accumulated in full, as (16) says;
    /// - one that would carry the command out from inside is accumulated only up to the
    ///   workspace boundary (the largest fraction found by bisection);
    /// - when the command is already outside (a bumpless start outside, an unreachable
    ///   reference fed forward), an increment is accumulated only if it reduces the total
    ///   stroke violation, i.e. brings the command back;
    /// - an error sampled while `q_ref` was clamped holds the unreachable part of the
    ///   reference, so it too is accumulated only if it reduces the violation.
    ///
    /// The command returned is the full candidate when that lies outside (so `q_ref` is
    /// clamped to the stroke range and the episode is reported), and otherwise the
    /// integrator's new output.
    fn integrate(&mut self, base: [f64; 3], increment: [f64; 3]) -> (Pose, [f64; 3]) {
        let stroke = self.geometry.stroke;
        let hold = Pose::from_array(std::array::from_fn(|i| base[i] + self.task.state[i]));
        let candidate =
            Pose::from_array(std::array::from_fn(|i| hold.to_array()[i] + increment[i]));
        let candidate_strokes = self.set_point_strokes(&candidate);
        let candidate_inside = inside(&candidate_strokes, stroke);
        let error_was_clamped = self.clamped.iter().any(|&c| c);
        if candidate_inside && !error_was_clamped {
            self.accumulate(1.0, &increment);
            return (candidate, candidate_strokes);
        }
        let hold_strokes = self.set_point_strokes(&hold);
        let hold_violation = violation(&hold_strokes, stroke);
        if violation(&candidate_strokes, stroke) < hold_violation {
            self.accumulate(1.0, &increment);
        } else if hold_violation == 0.0 && !error_was_clamped {
            let fraction = self.fraction_to_boundary(&hold, &increment);
            self.accumulate(fraction, &increment);
        } else if candidate_inside {
            // A refused increment that stays inside is not commanded either.
            return (hold, hold_strokes);
        }
        (candidate, candidate_strokes)
    }

    fn accumulate(&mut self, fraction: f64, increment: &[f64; 3]) {
        for (state, inc) in self.task.state.iter_mut().zip(increment) {
            let next = *state + fraction * inc;
            if next.is_finite() {
                *state = next;
            }
        }
    }

    /// The largest `α ∈ [0, 1)` (to `2⁻⁴⁰`) for which `hold + α·increment` is inside the
    /// workspace, given that `hold` is inside and `hold + increment` is not.
    fn fraction_to_boundary(&self, hold: &Pose, increment: &[f64; 3]) -> f64 {
        let hold = hold.to_array();
        let (mut inside_at, mut outside_at) = (0.0, 1.0);
        for _ in 0..BOUNDARY_BISECTIONS {
            let mid = 0.5 * (inside_at + outside_at);
            let pose = Pose::from_array(std::array::from_fn(|i| hold[i] + mid * increment[i]));
            if inside(&self.set_point_strokes(&pose), self.geometry.stroke) {
                inside_at = mid;
            } else {
                outside_at = mid;
            }
        }
        inside_at
    }
}

impl CascadeController {
    /// The set-points of the task command `command` before clamping: the nominal inverse
    /// kinematics moved by the start offset, `q(0) + (IK(x_c) − IK(y(0)))`.
    #[inline]
    fn set_point_strokes(&self, command: &Pose) -> [f64; 3] {
        let strokes = self.geometry.strokes(command);
        std::array::from_fn(|i| {
            self.task.start_strokes[i] + (strokes[i] - self.task.start_nominal[i])
        })
    }

    /// `cascade_ff`'s integrator input: the task error less the part of it the joints'
    /// tracking error explains, `e = (y_ref − y) − J⁻¹ (q_ref − q)`, with `J` the Jacobian of
    /// the nominal inverse kinematics at the command `x_c`.
    ///
    /// Why: the correction exists to remove the kinematic mismatch, the error that remains
    /// when the joints are where they were sent. While they are on their way (a 30 mm step)
    /// the task error is mostly their tracking error, and integrating it winds the
    /// correction up: the pulse overshot by 55 % before. `J⁻¹ (q_ref − q)` is, to first
    /// order, how far the nominal mechanism's pose is from `x_c` because the joints lag, so
    /// what remains is the mismatch at any speed and payload. In steady state `q = q_ref`, so
    /// the integrator still drives the task error itself to zero. One 3×3 solve per task
    /// sample; no forward kinematics (no iteration on the strokes). A singular `J` (never
    /// inside the workspace) falls back to the plain task error.
    fn mismatch_error(&self, inputs: &ControllerInputs) -> [f64; 3] {
        let task_error = self.task.last_error;
        let at = self.geometry.evaluate(&self.outputs.x_c);
        let rows = self.geometry.jacobian(&at);
        let jacobian = nalgebra::Matrix3::from_fn(|i, k| rows[i][k]);
        let Some(inverse) = jacobian.try_inverse() else {
            return task_error;
        };
        let joint_error =
            nalgebra::Vector3::from_fn(|i, _| self.outputs.q_ref[i] - inputs.measured_strokes[i]);
        let explained = inverse * joint_error;
        std::array::from_fn(|i| {
            let e = task_error[i] - explained[i];
            if e.is_finite() {
                e.clamp(-TASK_ERROR_LIMIT, TASK_ERROR_LIMIT)
            } else {
                task_error[i]
            }
        })
    }
}

/// The two terms of the start offset `q − IK(y)`, or zeros when any leg's is not finite or
/// beyond [`START_OFFSET_LIMIT`] (the start measurement is then not trusted); and whether it
/// was trusted.
fn start_offset(
    measured_strokes: &[f64; 3],
    nominal_strokes: &[f64; 3],
) -> ([f64; 3], [f64; 3], bool) {
    let plausible =
        (0..3).all(|i| (measured_strokes[i] - nominal_strokes[i]).abs() <= START_OFFSET_LIMIT);
    if plausible {
        (*measured_strokes, *nominal_strokes, true)
    } else {
        ([0.0; 3], [0.0; 3], false)
    }
}

/// The largest stroke per unit of each task axis anywhere: the largest distance of a
/// platform joint from the platform centre per radian of roll or pitch (a joint moves by at
/// most its distance per radian), 1 per metre of heave (a leg's length changes at most by the
/// platform's own motion).
fn levers(geometry: &Geometry) -> [f64; 3] {
    let r = geometry.platform_joints.iter().fold(0.0f64, |m, b| {
        m.max((b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt())
    });
    [r, r, 1.0]
}

/// How far towards the workspace boundary `cascade_ff` follows a command beyond it: short
/// of it by a thousandth of the way from home (a quarter of a millimetre of stroke), more
/// than the task shapers' landing overshoots.
const BOUNDARY_SHARE: f64 = 0.999;

/// Bisection steps locating the workspace boundary along an increment: 2⁻⁴⁰ of it.
const BOUNDARY_BISECTIONS: u32 = 40;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::GeometryParams;

    const T_IN: f64 = 1e-3;
    const T_OUT: f64 = 0.06;

    fn nominal() -> Geometry {
        GeometryParams::nominal().build().unwrap()
    }

    fn inputs(
        reference: Pose,
        measured_pose: Pose,
        measured_strokes: [f64; 3],
    ) -> ControllerInputs {
        ControllerInputs {
            reference,
            measured_pose,
            measured_strokes,
        }
    }

    fn controller(mode: ControlMode) -> CascadeController {
        CascadeController::new(CascadeParams::with_mode(mode), 0.0).unwrap()
    }

    /// Inputs that change every 2.5 ms window and stay finite and inside the workspace.
    fn windowed_inputs(window: usize) -> ControllerInputs {
        let w = window as f64;
        inputs(
            Pose::new(
                0.02 * (0.3 * w).sin(),
                0.01 * (0.17 * w).cos(),
                0.02 * (0.11 * w).sin(),
            ),
            Pose::new(
                0.015 * (0.29 * w).sin(),
                0.012 * (0.2 * w).cos(),
                0.018 * (0.1 * w).sin(),
            ),
            [
                0.25 + 0.01 * (0.23 * w).sin(),
                0.25 + 0.02 * (0.31 * w).cos(),
                0.24 + 0.01 * (0.07 * w).sin(),
            ],
        )
    }

    /// Steps a controller with step `h` for `duration`, inputs held per 2.5 ms window, and
    /// records the outputs after each step keyed by the number of inner samples run so far.
    fn run_with_step(mode: ControlMode, h: f64, steps: u32) -> Vec<(u64, ControllerOutputs)> {
        let mut c = controller(mode);
        let mut total = 0;
        let mut trace = Vec::new();
        for k in 0..steps {
            let t = f64::from(k) * h;
            let window = ((t + 1e-12) / 2.5e-3).floor() as usize;
            total += c.do_step(t, h, &windowed_inputs(window)).samples;
            trace.push((total, *c.outputs()));
        }
        trace
    }

    #[test]
    fn only_controllers_its_parameters_give_are_consistent() {
        let mut c = controller(ControlMode::Cascade);
        for k in 0..200u32 {
            c.do_step(f64::from(k) * 1e-3, 1e-3, &windowed_inputs(k as usize / 3));
        }
        assert_eq!(c.check_consistent(), Ok(()));
        let altered: [fn(&mut CascadeController); 6] = [
            |c| {
                let p = c.params;
                c.joints[1] =
                    JointController::new(&p.joint[1], 1, p.t_inner, 2.0 * p.u_max).unwrap();
            },
            |c| c.clock = SampleClock::new(c.clock.start(), 1e-11),
            |c| c.outer_ratio = 0,
            |c| c.params.u_max = f64::NAN,
            |c| c.outputs.u[2] = 2.0 * c.params.u_max,
            |c| c.outputs.q_ref[0] = f64::NAN,
        ];
        for (i, alter) in altered.iter().enumerate() {
            let mut bad = c.clone();
            alter(&mut bad);
            assert!(bad.check_consistent().is_err(), "alteration {i} accepted");
        }
        // cascade_ff's own state and derived constants.
        let mut c = controller(ControlMode::CascadeFeedforward);
        for k in 0..200u32 {
            c.do_step(f64::from(k) * 1e-3, 1e-3, &windowed_inputs(k as usize / 3));
        }
        assert_eq!(c.check_consistent(), Ok(()));
        let altered: [fn(&mut CascadeController); 5] = [
            |c| c.reference_models.as_mut().unwrap()[1] = ReferenceModel::at_rest(0.6),
            |c| c.reference_models.as_mut().unwrap()[0] = ReferenceModel::at_rest(f64::NAN),
            |c| c.task_shapers.as_mut().unwrap()[2] = TaskShaper::at_rest(f64::INFINITY),
            |c| c.clear_margin *= 0.5,
            |c| c.model_coefficients = ReferenceModelCoefficients::new(100.0, 1e-3),
        ];
        for (i, alter) in altered.iter().enumerate() {
            let mut bad = c.clone();
            alter(&mut bad);
            assert!(
                bad.check_consistent().is_err(),
                "cascade_ff alteration {i} accepted"
            );
        }
    }

    /// The inputs of the `samples` inner samples of a step over which `step` is held, as
    /// the controller takes them: in `cascade_ff` the reference interpolated across the step
    /// by `hold` (the same arithmetic as the controller's), held as it is otherwise.
    fn per_sample_inputs(
        mode: ControlMode,
        hold: &mut FineInterpolator,
        step: &ControllerInputs,
        samples: u32,
    ) -> Vec<ControllerInputs> {
        if mode.interpolates_held_reference() {
            hold.begin(u64::from(samples));
        }
        (0..samples)
            .map(|_| match mode.interpolates_held_reference() {
                true => ControllerInputs {
                    reference: hold.next(&step.reference),
                    ..*step
                },
                false => *step,
            })
            .collect()
    }

    #[test]
    fn outputs_do_not_depend_on_the_communication_step() {
        for mode in ControlMode::ALL {
            let reference = run_with_step(mode, 1e-3, 400);
            assert_eq!(reference.last().unwrap().0, 400);
            // cascade_ff interpolates a reference held over several samples (see
            // `long_steps_equal_one_step_per_sample_of_the_interpolated_reference`).
            let steps: &[(f64, u32)] = match mode {
                ControlMode::CascadeFeedforward => &[(5e-4, 800)],
                _ => &[(5e-4, 800), (2.5e-3, 160)],
            };
            for &(h, steps) in steps {
                let other = run_with_step(mode, h, steps);
                assert_eq!(other.last().unwrap().0, 400, "{mode} h = {h}");
                let mut compared = 0;
                for (samples, out) in &other {
                    if let Some((_, want)) = reference.iter().find(|(n, _)| n == samples) {
                        assert_eq!(out, want, "{mode} h = {h} after {samples} samples");
                        compared += 1;
                    }
                }
                assert!(compared >= 160, "{mode} h = {h}: compared {compared}");
            }
        }
    }

    #[test]
    fn a_60_ms_step_runs_60_inner_samples_like_60_steps_of_1_ms() {
        let held = windowed_inputs(3);
        let mut coarse = controller(ControlMode::Cascade);
        let mut fine = controller(ControlMode::Cascade);
        for k in 0..5u32 {
            let t = f64::from(k) * T_OUT;
            assert_eq!(coarse.do_step(t, T_OUT, &held).samples, 60);
            for j in 0..60u32 {
                let tj = f64::from(k * 60 + j) * T_IN;
                assert_eq!(fine.do_step(tj, T_IN, &held).samples, 1);
            }
            assert_eq!(coarse.outputs(), fine.outputs(), "after outer sample {k}");
        }
        assert_eq!(coarse, fine);
        // 7.3 ms steps over 73 ms run exactly the 73 instants 0..=72 ms.
        let mut odd = controller(ControlMode::Joint);
        let total: u64 = (0..10u32)
            .map(|k| odd.do_step(f64::from(k) * 7.3e-3, 7.3e-3, &held).samples)
            .sum();
        assert_eq!(total, 73);
    }

    #[test]
    fn a_step_between_samples_changes_nothing() {
        let mut c = controller(ControlMode::Joint);
        let held = windowed_inputs(0);
        c.do_step(0.0, 0.5e-3, &held);
        let before = c.clone();
        assert_eq!(c.do_step(0.5e-3, 0.5e-3, &held).samples, 0);
        assert_eq!(c, before);
        assert_eq!(c.do_step(1e-3, 0.5e-3, &held).samples, 1);
        assert_ne!(c.outputs().u, before.outputs().u);
    }

    #[test]
    fn cascade_integrator_follows_equation_16() {
        let g = nominal();
        let k_i = [3.0, 2.0, 1.5];
        let mut params = CascadeParams::with_mode(ControlMode::Cascade);
        params.k_i = k_i;
        let mut c = CascadeController::new(params, 0.0).unwrap();
        let reference = Pose::new(0.03, -0.02, 0.03);
        let measured = [
            Pose::new(0.001, 0.002, -0.004),
            Pose::new(0.01, -0.005, 0.01),
            Pose::new(0.02, -0.01, 0.02),
            Pose::new(0.028, -0.018, 0.027),
            Pose::new(0.031, -0.021, 0.031),
        ];
        let mut x_c = measured[0].to_array();
        let mut last_error = [0.0; 3];
        for (k, y) in measured.iter().enumerate() {
            if k > 0 {
                x_c = std::array::from_fn(|i| x_c[i] + T_OUT * k_i[i] * last_error[i]);
            }
            last_error = std::array::from_fn(|i| reference.to_array()[i] - y.to_array()[i]);
            // Joint strokes far from q_ref: the joint loops must not affect the task loop.
            let step = inputs(reference, *y, [0.1, 0.4, 0.3]);
            c.do_step(k as f64 * T_OUT, T_OUT, &step);
            let got = c.outputs().x_c.to_array();
            for i in 0..3 {
                assert!(
                    (got[i] - x_c[i]).abs() < 1e-15,
                    "k = {k}: {got:?} vs {x_c:?}"
                );
            }
            assert_eq!(c.outputs().q_ref, g.strokes(&Pose::from_array(got)));
        }
    }

    #[test]
    fn cascade_q_ref_is_held_between_outer_samples() {
        let mut c = controller(ControlMode::Cascade);
        let first = inputs(Pose::new(0.0, 0.0, 0.03), Pose::HOME, [0.25; 3]);
        c.do_step(0.0, T_IN, &first);
        let q0 = c.outputs().q_ref;
        assert_eq!(q0, [0.25; 3], "bumpless start: the measured strokes");
        let moved = inputs(
            Pose::new(0.0, 0.0, 0.03),
            Pose::new(0.0, 0.0, 0.01),
            [0.25; 3],
        );
        for n in 1..60u32 {
            c.do_step(f64::from(n) * T_IN, T_IN, &moved);
            assert_eq!(c.outputs().q_ref, q0, "sample {n}");
        }
        c.do_step(T_OUT, T_IN, &moved);
        // x_c(1) = x_c(0) + T_outer·K_I·e(0), with e(0) from the first sample's inputs,
        // moved by the start offset q(0) − IK(y(0)).
        let ik = nominal().strokes(&Pose::new(0.0, 0.0, T_OUT * 3.0 * 0.03));
        let home = nominal().strokes(&Pose::HOME);
        let expected: [f64; 3] = std::array::from_fn(|i| 0.25 + (ik[i] - home[i]));
        assert_eq!(c.outputs().q_ref, expected);
    }

    /// `cascade_ff`'s task loop: at each task sample the correction integrates the error
    /// sampled at the last one, `c(k) = c(k−1) + T_outer·K_I·e(k−1)`, the correction applied
    /// moves to it across the task period (1/60 of the way at the task sample itself), the
    /// set-points are the followed command's nominal inverse kinematics moved by the start
    /// offset, and the error is the followed command less the applied correction against
    /// the measured pose, less the joints' lag mapped to the task by the Jacobian at `x_c`.
    #[test]
    fn cascade_ff_integrates_the_mismatch_and_ramps_its_correction() {
        let g = nominal();
        let mut c = controller(ControlMode::CascadeFeedforward);
        let references = [
            Pose::new(0.01, 0.02, 0.0),
            Pose::new(0.02, 0.01, 0.01),
            Pose::new(-0.01, 0.03, 0.02),
            Pose::new(0.0, 0.0, -0.02),
        ];
        let measured = Pose::new(0.005, 0.01, -0.003);
        let strokes = [0.25, 0.252, 0.247];
        let start_nominal = g.strokes(&measured);
        for (k, r) in references.iter().enumerate() {
            let (state_before, error_before) = (c.task.state, c.task.last_error);
            let step = inputs(*r, measured, strokes);
            c.do_step(k as f64 * T_OUT, T_IN, &step);
            let state = c.task.state;
            let expected: [f64; 3] = std::array::from_fn(|i| {
                if k == 0 {
                    0.0
                } else {
                    state_before[i] + T_OUT * 3.0 * error_before[i]
                }
            });
            assert_eq!(state, expected, "k = {k}");
            let applied: [f64; 3] = std::array::from_fn(|i| {
                if k == 0 {
                    0.0
                } else {
                    state_before[i] + (state[i] - state_before[i]) / 60.0
                }
            });
            // Set-points: the nominal inverse kinematics moved by the start offset.
            let x_c = c.outputs().x_c;
            let ik = g.strokes(&x_c);
            let q_ref: [f64; 3] = std::array::from_fn(|i| strokes[i] + (ik[i] - start_nominal[i]));
            assert_eq!(c.outputs().q_ref, q_ref, "k = {k}");
            let (_, jacobian) = g.lengths_and_jacobian(&x_c);
            let joint_error = nalgebra::Vector3::from_fn(|i, _| q_ref[i] - strokes[i]);
            let explained = jacobian.try_inverse().unwrap() * joint_error;
            let error: [f64; 3] = std::array::from_fn(|i| {
                x_c.to_array()[i] - applied[i] - measured.to_array()[i] - explained[i]
            });
            for i in 0..3 {
                assert!(
                    (c.task.last_error[i] - error[i]).abs() < 1e-15,
                    "k = {k}: {:?} vs {error:?}",
                    c.task.last_error
                );
            }
            for n in 1..60u32 {
                let t = k as f64 * T_OUT + f64::from(n) * T_IN;
                c.do_step(t, T_IN, &step);
            }
            // The applied correction has reached the state by the period's last sample.
            assert_eq!(c.applied_correction.applied, state);
        }
    }

    #[test]
    fn a_reference_at_the_measured_pose_starts_at_the_measured_strokes() {
        // As-built strokes and pose: the nominal inverse kinematics of the pose is not the
        // strokes (by millimetres), yet the set-points start exactly at the strokes and stay.
        let measured = Pose::new(0.004, -0.006, 0.0042);
        let strokes = [0.2501, 0.2498, 0.2503];
        for mode in [ControlMode::Cascade, ControlMode::CascadeFeedforward] {
            for design in JointDesign::ALL {
                let mut c =
                    CascadeController::new(CascadeParams::with_mode_and_design(mode, design), 0.0)
                        .unwrap();
                for n in 0..200u32 {
                    c.do_step(
                        f64::from(n) * T_IN,
                        T_IN,
                        &inputs(measured, measured, strokes),
                    );
                    assert_eq!(c.outputs().q_ref, strokes, "{mode} {design} sample {n}");
                    assert_eq!(c.outputs().u, [0.0; 3], "{mode} {design} sample {n}");
                }
            }
        }
    }

    #[test]
    fn an_implausible_start_measurement_is_not_taken_as_a_mismatch() {
        // fmpy.ssp feeds 0.0 on every input at the first step: strokes 0 at the home pose
        // would be a 0.25 m "mismatch", held for good. It is refused: the paper's start.
        let g = nominal();
        let mut c = controller(ControlMode::Cascade);
        c.do_step(0.0, T_IN, &inputs(Pose::HOME, Pose::HOME, [0.0; 3]));
        assert_eq!(c.outputs().q_ref, g.strokes(&Pose::HOME));
    }

    #[test]
    fn joint_mode_tracks_the_inverse_kinematics_every_inner_sample() {
        let g = nominal();
        let mut c = controller(ControlMode::Joint);
        for n in 0..130u32 {
            let w = f64::from(n);
            let r = Pose::new(
                0.05 * (0.1 * w).sin(),
                -0.03 * (0.07 * w).cos(),
                0.04 * (0.05 * w).sin(),
            );
            c.do_step(
                w * T_IN,
                T_IN,
                &inputs(r, Pose::new(0.3, 0.3, 0.3), [0.25; 3]),
            );
            assert_eq!(c.outputs().q_ref, g.strokes(&r), "sample {n}");
            assert_eq!(c.outputs().x_c, r);
        }
    }

    /// One step over many samples gives what one step per sample gives with the same held
    /// inputs, in every mode, outputs, events and states alike; references that clamp and
    /// come back are included.
    /// A step of several samples equals one 1 ms step per sample fed what the controller
    /// takes at each sample (in `cascade_ff` the reference interpolated across the step).
    #[test]
    fn long_steps_equal_one_step_per_sample_of_the_interpolated_reference() {
        for mode in ControlMode::ALL {
            let mut long = controller(mode);
            let mut short = controller(mode);
            let mut hold = FineInterpolator::default();
            let mut t = 0.0;
            for k in 0..200u32 {
                let w = f64::from(k);
                let roll = if k % 50 < 10 {
                    0.9
                } else {
                    0.05 * (0.3 * w).sin()
                };
                let reference = Pose::new(roll, -0.04 * (0.2 * w).cos(), 0.03 * (0.1 * w).sin());
                let measured = Pose::new(0.5 * roll, 0.01, -0.01 * (0.05 * w).cos());
                let step = inputs(reference, measured, [0.25, 0.26 - 1e-4 * w, 0.24]);
                let samples = 1 + k % 7;
                let h = f64::from(samples) * T_IN;
                let events = long.do_step(t, h, &step);
                let (mut clamp_started, mut clamp_ended) = ([None; 3], [None; 3]);
                let per_sample = per_sample_inputs(mode, &mut hold, &step, samples);
                for (j, sample_inputs) in (0..samples).zip(&per_sample) {
                    let e = short.do_step(t + f64::from(j) * T_IN, T_IN, sample_inputs);
                    for leg in 0..3 {
                        clamp_started[leg] = clamp_started[leg].or(e.clamp_started[leg]);
                        clamp_ended[leg] = e.clamp_ended[leg].or(clamp_ended[leg]);
                    }
                }
                assert_eq!(long.outputs(), short.outputs(), "{mode} step {k}");
                assert_eq!(events.clamp_started, clamp_started, "{mode} step {k}");
                assert_eq!(events.clamp_ended, clamp_ended, "{mode} step {k}");
                assert_eq!(events.clamped, short.clamped_legs(), "{mode} step {k}");
                t += h;
            }
            assert_eq!(long.joints, short.joints, "{mode}");
            assert_eq!(long.task, short.task, "{mode}");
        }
    }

    #[test]
    fn joint_commands_are_the_joint_controllers_of_the_stroke_error() {
        let params = CascadeParams::with_mode(ControlMode::Joint);
        let mut c = CascadeController::new(params, 0.0).unwrap();
        let mut joints: [JointController; 3] = std::array::from_fn(|i| {
            JointController::new(&params.joint[i], i, T_IN, params.u_max).unwrap()
        });
        let r = Pose::new(0.01, -0.01, 0.02);
        let q_ref = nominal().strokes(&r);
        for n in 0..200u32 {
            let q = [0.25 + 1e-5 * f64::from(n), 0.25, 0.25 - 2e-5 * f64::from(n)];
            c.do_step(f64::from(n) * T_IN, T_IN, &inputs(r, Pose::HOME, q));
            for leg in 0..3 {
                assert_eq!(c.outputs().u[leg], joints[leg].update(q_ref[leg] - q[leg]));
            }
        }
    }

    /// Heave of the nominal platform with every stroke at `s` (roll = pitch = 0), in closed
    /// form: the legs are then vertical-plane segments of horizontal span 0.05 m.
    fn heave_of_equal_strokes(s: f64) -> f64 {
        let g = GeometryParams::nominal();
        let span = g.base_radius - g.platform_radius;
        let length = g.l_min + s;
        (length * length - span * span).sqrt() - nominal().z0
    }

    #[test]
    fn an_unreachable_reference_clamps_q_ref_and_reports_once() {
        let g = nominal();
        let top = heave_of_equal_strokes(g.stroke);
        for mode in ControlMode::ALL {
            let mut c = controller(mode);
            // A fake plant that reaches every (pure heave) set-point within one outer period.
            let mut measured = Pose::HOME;
            let mut step = |c: &mut CascadeController, k: u32, heave_ref: f64| {
                let q = c.outputs().q_ref;
                let ev = c.do_step(
                    f64::from(k) * T_OUT,
                    T_OUT,
                    &inputs(Pose::new(0.0, 0.0, heave_ref), measured, q),
                );
                measured = Pose::new(0.0, 0.0, heave_of_equal_strokes(c.outputs().q_ref[0]));
                ev
            };
            let mut onsets = [0; 3];
            let mut states = Vec::new();
            for k in 0..20 {
                let ev = step(&mut c, k, 1.0);
                for (count, started) in onsets.iter_mut().zip(ev.clamp_started) {
                    *count += usize::from(started.is_some());
                }
                assert!(ev.clamp_ended.iter().all(Option::is_none), "{mode}");
                states.push(c.task.state);
            }
            assert_eq!(onsets, [1; 3], "{mode}: one onset per leg");
            if mode == ControlMode::CascadeFeedforward {
                // Its followed command stops just short of the boundary (BOUNDARY_SHARE).
                let q = c.outputs().q_ref;
                assert!(q.iter().all(|s| (g.stroke - s).abs() < 1e-3), "{q:?}");
            } else {
                assert_eq!(c.outputs().q_ref, [g.stroke; 3], "{mode}");
            }
            assert_eq!(c.clamped_legs(), [true; 3]);
            // The integrator stops: its state no longer moves, and in the cascade it rests
            // on the workspace boundary, not beyond.
            assert_eq!(
                states[states.len() - 10..],
                [*states.last().unwrap(); 10],
                "{mode}"
            );
            let rest = states.last().unwrap()[2];
            match mode {
                ControlMode::Cascade => {
                    assert!(rest <= top && rest > top - 1e-9, "{mode}: {rest} vs {top}")
                }
                _ => assert_eq!(rest, 0.0, "{mode}"),
            }

            // Back to a reachable reference: one end event per leg, within two outer samples.
            let mut ends = [None; 3];
            for k in 20..30 {
                let ev = step(&mut c, k, 0.01);
                // Nothing of the unreachable episode was integrated: the command strays
                // from the reference no more than after a step from where the platform
                // stood (the one error sampled while the platform still lags there).
                let bound = T_OUT * 3.0 * (top - 0.01) + 1e-12;
                match mode {
                    ControlMode::Joint => {
                        let x_c = c.outputs().x_c;
                        assert!((x_c.heave - 0.01).abs() <= bound, "{mode} k = {k}: {x_c:?}");
                    }
                    // cascade_ff's followed command comes back at its speed limit; its
                    // correction is what must not have wound up.
                    ControlMode::CascadeFeedforward => {
                        let correction = c.task.state[2];
                        assert!(correction.abs() <= bound, "{mode} k = {k}: {correction}");
                    }
                    ControlMode::Cascade => {}
                }
                assert!(
                    ev.clamp_started.iter().all(Option::is_none),
                    "{mode}: {ev:?}"
                );
                for (end, ended) in ends.iter_mut().zip(ev.clamp_ended) {
                    if let Some(t) = ended {
                        assert!(end.replace(t).is_none(), "{mode}: second end event");
                    }
                }
            }
            for end in ends {
                let end = end.unwrap_or_else(|| panic!("{mode}: no end event"));
                assert!(end <= 21.0 * T_OUT + 1e-12, "{mode}: ended at {end}");
            }
            assert_eq!(c.clamped_legs(), [false; 3]);
            let q = c.outputs().q_ref;
            assert!(
                q.iter().all(|s| (0.0..g.stroke).contains(s)),
                "{mode}: {q:?}"
            );
        }
    }

    #[test]
    fn the_first_onset_time_and_the_leg_are_reported() {
        let mut c = controller(ControlMode::Joint);
        let start = inputs(Pose::HOME, Pose::HOME, [0.25; 3]);
        c.do_step(0.0, 0.01, &start);
        // Strong positive roll lengthens leg 3 and shortens leg 2 (and leaves leg 1).
        let tilted = inputs(Pose::new(0.7, 0.0, 0.0), Pose::HOME, [0.25; 3]);
        let ev = c.do_step(0.01, 0.01, &tilted);
        let strokes = nominal().strokes(&tilted.reference);
        for leg in 0..3 {
            let outside = !(0.0..=0.5).contains(&strokes[leg]);
            assert_eq!(
                ev.clamp_started[leg],
                outside.then_some(0.01),
                "leg {leg}: {strokes:?}"
            );
        }
        assert!(ev.clamped.iter().any(|&c| c), "{strokes:?}");
        let ev = c.do_step(0.02, 0.01, &tilted);
        assert!(!ev.has_workspace_event());
    }

    #[test]
    fn non_finite_inputs_change_nothing_and_never_reach_the_outputs() {
        for mode in ControlMode::ALL {
            let mut c = controller(mode);
            let good = windowed_inputs(1);
            c.do_step(0.0, T_OUT, &good);
            let before = *c.outputs();
            let mut bad = good;
            bad.measured_pose.heave = f64::NAN;
            let ev = c.do_step(T_OUT, T_OUT, &bad);
            assert!(ev.non_finite_input);
            assert_eq!(*c.outputs(), before);
            bad = good;
            bad.measured_strokes[1] = f64::INFINITY;
            assert!(c.do_step(2.0 * T_OUT, T_OUT, &bad).non_finite_input);
            assert!(c.do_step(f64::NAN, T_OUT, &good).non_finite_input);
            assert_eq!(*c.outputs(), before);
            // Absurd but finite inputs: still finite outputs.
            let huge = inputs(
                Pose::new(1e300, -1e300, 1e300),
                Pose::new(-1e300, 1e300, -1e300),
                [1e300, -1e300, 0.0],
            );
            for k in 3..10u32 {
                c.do_step(f64::from(k) * T_OUT, T_OUT, &huge);
                let o = c.outputs();
                assert!(
                    o.u.iter().chain(o.q_ref.iter()).all(|v| v.is_finite()),
                    "{mode} {o:?}"
                );
                assert!(o.x_c.is_finite(), "{mode} {o:?}");
            }
        }
    }

    #[test]
    fn absurd_finite_inputs_do_not_break_the_task_integrator() {
        // 1e308 against −1e308 once overflowed the error to ±inf and the integrator to NaN,
        // after which x_c never moved again. After the garbage, normal inputs must move x_c
        // again, towards the reference.
        for mode in [ControlMode::Cascade, ControlMode::CascadeFeedforward] {
            let mut c = controller(mode);
            let normal = inputs(Pose::new(0.0, 0.0, 0.01), Pose::HOME, [0.25; 3]);
            c.do_step(0.0, T_OUT, &normal);
            let huge = inputs(
                Pose::new(1e308, -1e308, 1e308),
                Pose::new(-1e308, 1e308, -1e308),
                [0.25; 3],
            );
            for k in 1..3u32 {
                c.do_step(f64::from(k) * T_OUT, T_OUT, &huge);
            }
            let mut heave = Vec::new();
            for k in 3..40u32 {
                c.do_step(f64::from(k) * T_OUT, T_OUT, &normal);
                assert!(c.outputs().x_c.is_finite(), "{mode} {:?}", c.outputs());
                heave.push(c.outputs().x_c.heave);
            }
            assert!(
                heave.windows(2).any(|w| w[1] != w[0]),
                "{mode}: x_c is frozen after absurd inputs: {heave:?}"
            );
        }
    }

    #[test]
    fn k_i_is_tunable_and_validated() {
        let mut c = controller(ControlMode::Cascade);
        assert_eq!(c.set_k_i([1.0, -1.0, 1.0]).unwrap_err().parameter, "K_I[2]");
        c.set_k_i([0.0; 3]).unwrap();
        let step = inputs(Pose::new(0.0, 0.0, 0.03), Pose::HOME, [0.25; 3]);
        for k in 0..5u32 {
            c.do_step(f64::from(k) * T_OUT, T_OUT, &step);
            assert_eq!(c.outputs().x_c, Pose::HOME, "K_I = 0 holds x_c");
        }
        assert_eq!(c.params().k_i, [0.0; 3]);
    }

    #[test]
    fn serialised_state_resumes_exactly() {
        let mut c = controller(ControlMode::CascadeFeedforward);
        for k in 0..7u32 {
            c.do_step(f64::from(k) * 7e-3, 7e-3, &windowed_inputs(k as usize));
        }
        let bytes = postcard::to_stdvec(&c).unwrap();
        let mut resumed: CascadeController = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(resumed, c);
        for k in 7..40u32 {
            let t = f64::from(k) * 7e-3;
            c.do_step(t, 7e-3, &windowed_inputs(k as usize));
            resumed.do_step(t, 7e-3, &windowed_inputs(k as usize));
        }
        assert_eq!(resumed, c);
    }

    #[test]
    fn inputs_are_finite_exactly_when_each_of_the_nine_is() {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -f64::MAX,
            f64::MAX,
            f64::MIN_POSITIVE / 8.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for position in 0..9 {
            for value in specials {
                let mut values = [0.25; 9];
                values[position] = value;
                let [a, b, c, d, e, f, q1, q2, q3] = values;
                let inputs = ControllerInputs {
                    reference: Pose::new(a, b, c),
                    measured_pose: Pose::new(d, e, f),
                    measured_strokes: [q1, q2, q3],
                };
                assert_eq!(
                    inputs.is_finite(),
                    values.iter().all(|v| v.is_finite()),
                    "{values:?}"
                );
            }
        }
        let huge = ControllerInputs {
            reference: Pose::new(f64::MAX, f64::MAX, f64::MAX),
            measured_pose: Pose::new(f64::MAX, -f64::MAX, f64::MAX),
            measured_strokes: [f64::MAX; 3],
        };
        assert!(huge.is_finite(), "finite values whose sum overflows");
    }

    #[test]
    fn construction_validates_every_parameter() {
        let p = CascadeParams {
            t_outer: 0.0615,
            ..CascadeParams::default()
        };
        assert_eq!(
            CascadeController::new(p, 0.0).unwrap_err().parameter,
            "T_outer"
        );
        assert_eq!(
            CascadeController::new(CascadeParams::default(), f64::NAN)
                .unwrap_err()
                .parameter,
            "startTime"
        );
        let c = CascadeController::new(CascadeParams::default(), 2.0).unwrap();
        assert_eq!(c.outputs().u, [0.0; 3]);
        assert!(c.outputs().q_ref.iter().all(|q| (q - 0.25).abs() < 1e-15));
    }
}
