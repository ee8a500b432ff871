//! `MotionSystem`: plant and controller closed inside one FMU (SPEC §8).
//!
//! Its parts are the two FMUs' own adapters, and its variables their declarations
//! ([`crate::fmi::compose`]): the controller's measurement inputs are fed from the plant's
//! outputs of the same name and the plant's valve commands from the controller's `u[i]`; the
//! nominal geometry (and `u_max`), declared by both, is one parameter that sets both.
//!
//! Inside one communication step the loop runs exactly the SPEC §6 master at
//! `h = T_inner`: at every inner sample the controller takes the plant's outputs at that
//! instant and steps, then the plant steps to the next sample with the new command. A
//! communication point between samples advances the plant to it with the command held. So
//! the outputs at every multiple of `T_inner` are those of the two-FMU loop at 1 ms, whatever
//! the master's step.

use serde::{Deserialize, Serialize};

use super::{ControllerFmu, PlantFmu};
use crate::fmi::compose::{feed, Builder, Composed, Composition, Tables};
use crate::fmi::{DefaultExperiment, EnumerationType, FmuModel, StepLog, StepOutcome, Variable};

/// How far (in inner samples) a master's communication point may drift off a sample instant
/// and still be taken as that instant: 1 µs at 1 ms, more than a million accumulated
/// roundings of a long run, and far below any step a master means.
const MASTER_DRIFT: f64 = 1e-3;

/// The plant's inputs the controller feeds.
const PLANT_FED_INPUTS: [&str; 3] = ["u[1]", "u[2]", "u[3]"];
/// The controller's inputs the plant's sensors feed.
const CONTROLLER_FED_INPUTS: [&str; 6] = ["q[1]", "q[2]", "q[3]", "roll", "pitch", "heave"];

/// The closed loop's FMU state: both parts, each with its parameters, inputs and state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MotionSystemFmu {
    controller: ControllerFmu,
    plant: PlantFmu,
}

crate::part_of!(MotionSystemFmu, plant: PlantFmu, controller: ControllerFmu);

/// Room for the parts' variables together.
const CAPACITY: usize = ControllerFmu::VARIABLES.len() + PlantFmu::VARIABLES.len();

/// The closed loop's tables, computed at compile time from the parts' declarations (the
/// controller first: its reference inputs lead the table).
static TABLES: Tables<MotionSystemFmu, CAPACITY> = Builder::new()
    .part::<ControllerFmu>(&CONTROLLER_FED_INPUTS)
    .part::<PlantFmu>(&PLANT_FED_INPUTS)
    .build();

static COMPOSITION: Composition<MotionSystemFmu> = TABLES.composition();

impl Composed for MotionSystemFmu {
    #[inline]
    fn composition() -> &'static Composition<Self> {
        &COMPOSITION
    }
}

impl MotionSystemFmu {
    #[cfg(test)]
    pub(super) fn plant_params(&self) -> &crate::plant::PlantParams {
        self.plant.params()
    }

    #[cfg(test)]
    pub(super) fn controller_params(&self) -> &crate::control::CascadeParams {
        self.controller.params()
    }

    /// Inner sample `n` at its instant `t_n`: feeds the plant's outputs to the controller,
    /// runs the sample, then steps the plant over `span` with the new command.
    #[inline]
    fn sample(&mut self, n: u64, t_n: f64, span: f64, log: &mut dyn StepLog) -> StepOutcome {
        let composition = Self::composition();
        feed(self, composition.connections_into::<ControllerFmu>());
        let control = self.controller.do_sample(n, log);
        feed(self, composition.connections_into::<PlantFmu>());
        worse(control, self.plant.do_step(t_n, span, log))
    }

    /// The common step, exactly the next sample from its instant to the one after (within
    /// [`MASTER_DRIFT`]): that sample, its instant and its span.
    #[inline]
    fn common_sample(&self, t: f64, h: f64) -> Option<(u64, f64, f64)> {
        let controller = self.controller.controller()?;
        let t_inner = controller.params().t_inner;
        let instants = controller.inner_instants();
        let drift = MASTER_DRIFT * t_inner;
        let next = controller.next_inner_sample();
        let t_next = instants.time_of(next);
        let common =
            (t_next - t).abs() <= drift && (instants.time_of(next + 1) - (t + h)).abs() <= drift;
        common.then_some((next, t_next, t_inner))
    }

    /// The whole communication step (other than the common one, which `do_step` runs
    /// itself); the state is left wherever it failed.
    ///
    /// A master that accumulates `t += h` (fmpy.ssp, ECOS) drifts off the sample instants, in
    /// long runs by more than the controller clock's own tolerance, so instants are matched
    /// to communication points within [`MASTER_DRIFT`]: a sample that close to a point
    /// belongs to the step that starts there and takes that step's references; it is never
    /// skipped when just before `t`, never run when just before the step's end.
    #[inline]
    fn run_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        let Some(controller) = self.controller.controller() else {
            return StepOutcome::Discarded("the controller was not initialized".into());
        };
        let t_inner = controller.params().t_inner;
        let instants = controller.inner_instants();
        let drift = MASTER_DRIFT * t_inner;
        let end = t + h;
        let next = controller.next_inner_sample();
        let t_next = instants.time_of(next);
        let mut due = controller.inner_samples_due(t, h);
        if next < due.start && t_next >= t - drift {
            due.start = next;
        }
        while due.end > due.start && instants.time_of(due.end - 1) >= end - drift {
            due.end -= 1;
        }
        self.controller.begin_step(due.end - due.start);
        let first = (!due.is_empty()).then(|| instants.time_of(due.start));
        let mut outcome = StepOutcome::Completed;
        if first.is_none_or(|t_0| t_0 - t > drift) {
            // From a point between samples to the first sample (or the step's end): the
            // plant alone, with the command held.
            let until = first.unwrap_or(end);
            outcome = self.plant.do_step(t, until - t, log);
        }
        for n in due.clone() {
            if matches!(outcome, StepOutcome::Discarded(_)) {
                break;
            }
            let t_n = instants.time_of(n);
            // A whole sample (exactly T_inner, as the 1 ms loop steps) unless the step ends
            // before the next sample.
            let whole = n + 1 < due.end || instants.time_of(n + 1) <= end + drift;
            let span = if whole { t_inner } else { end - t_n };
            outcome = worse(outcome, self.sample(n, t_n, span, log));
        }
        outcome
    }
}

/// The more serious of two outcomes (a discard over a warning over completion).
fn worse(a: StepOutcome, b: StepOutcome) -> StepOutcome {
    match (a, b) {
        (StepOutcome::Discarded(m), _) | (_, StepOutcome::Discarded(m)) => {
            StepOutcome::Discarded(m)
        }
        (StepOutcome::CompletedWithWarning, _) | (_, StepOutcome::CompletedWithWarning) => {
            StepOutcome::CompletedWithWarning
        }
        _ => StepOutcome::Completed,
    }
}

impl FmuModel for MotionSystemFmu {
    const MODEL_IDENTIFIER: &'static str = "MotionSystem";
    const DESCRIPTION: &'static str = "SIMPRO 3-DOF pneumatic motion platform with its \
        kinematic task-space cascade controller, closed inside one FMU: the joint loops run at \
        T_inner whatever the master's communication step (docs/specification.md §8)";
    const STATE_VERSION: u32 = 3;
    const NO_DIRECT_FEEDTHROUGH: bool = true;

    /// Its own model, wiring and step, then the equations of its two parts.
    fn documentation() -> Vec<super::pages::Section> {
        use super::pages;
        vec![
            (pages::MODEL, pages::motion_system_model()),
            ("The plant (PneumaticPlatform)", pages::plant_model()),
            (
                "The controller (CascadeController)",
                pages::controller_model(),
            ),
            (pages::WIRING, pages::motion_system_wiring()),
            (pages::STEP, pages::motion_system_step()),
        ]
    }

    /// Both parts' rules, each parameter once (the nominal geometry is shared).
    fn parameter_rules() -> Vec<crate::fmi::ParameterRule> {
        super::pages::motion_system_rules()
    }

    fn new_default() -> Self {
        Self {
            controller: ControllerFmu::new_default(),
            plant: PlantFmu::new_default(),
        }
    }

    const VARIABLES: &'static [Variable<Self>] = COMPOSITION.variables();
    const ENUMERATION_TYPES: &'static [EnumerationType] = COMPOSITION.enumeration_types();

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        }
    }

    /// The hooks besides the step (resource directory, instance constants, tunable
    /// parameters, deserialized states, step sizes) go to both parts, the layer's default
    /// ([`crate::fmi::compose`]): neither part needs resources today, and the controller
    /// bounds the step.
    fn parts() -> Option<&'static Composition<Self>> {
        Some(Self::composition())
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        self.plant.initialize(start_time)?;
        self.controller.initialize(start_time)?;
        // The controller's inputs show the plant's first outputs at once (a get before the
        // first step reads them; the first sample feeds them again).
        feed(
            self,
            Self::composition().connections_into::<ControllerFmu>(),
        );
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        // A step is all or nothing: a plant that fails in its middle leaves the state of
        // the step's start (fmi2Discard), as in either part alone. Only what a step changes
        // is kept aside (a fifth of the parts; the rest is parameters and what they derive).
        if let Some((n, t_n, span)) = self.common_sample(t, h) {
            // The common step, one sample: the plant's step changes nothing of it when it
            // fails, so only the controller's motion and the command fed to the plant are
            // kept aside.
            let start = (self.controller.motion(), self.plant.motion_inputs());
            self.controller.begin_step(1);
            let outcome = self.sample(n, t_n, span, log);
            if matches!(outcome, StepOutcome::Discarded(_)) {
                self.controller.restore_motion(&start.0);
                self.plant.restore_motion_inputs(start.1);
            }
            return outcome;
        }
        let start = (self.controller.motion(), self.plant.motion());
        let outcome = self.run_step(t, h, log);
        if matches!(outcome, StepOutcome::Discarded(_)) {
            self.controller.restore_motion(&start.0);
            self.plant.restore_motion(&start.1);
        }
        outcome
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::{ClosedLoop, Run};
    use crate::control::{CascadeParams, ControlMode, FineInterpolator};
    use crate::fmi::{Causality, VariableKind};
    use crate::plant::PlantParams;

    struct Silent;
    impl StepLog for Silent {
        fn event(&mut self, _: std::fmt::Arguments<'_>) {}
        fn warning(&mut self, _: std::fmt::Arguments<'_>) {}
    }

    fn names(causality: Causality) -> Vec<&'static str> {
        MotionSystemFmu::variables()
            .iter()
            .filter(|v| v.causality == causality)
            .map(|v| v.name)
            .collect()
    }

    fn of<M: FmuModel>(causality: Causality) -> Vec<&'static str> {
        M::variables()
            .iter()
            .filter(|v| v.causality == causality)
            .map(|v| v.name)
            .collect()
    }

    fn set_real(model: &mut MotionSystemFmu, name: &str, value: f64) {
        let variable = MotionSystemFmu::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        match &variable.kind {
            VariableKind::Real { set: Some(set), .. } => set.write(model, value),
            _ => panic!("{name} is not a settable Real"),
        }
    }

    fn get_real(model: &MotionSystemFmu, name: &str) -> f64 {
        let variable = MotionSystemFmu::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        match &variable.kind {
            VariableKind::Real { get, .. } => get.read(model),
            _ => panic!("{name} is not a Real"),
        }
    }

    #[test]
    fn the_table_is_both_parts_less_the_connected_inputs() {
        assert_eq!(
            names(Causality::Input),
            ["roll_ref", "pitch_ref", "heave_ref"]
        );
        let mut outputs = of::<ControllerFmu>(Causality::Output);
        outputs.extend(of::<PlantFmu>(Causality::Output));
        assert_eq!(names(Causality::Output), outputs);
        let mut parameters = of::<ControllerFmu>(Causality::Parameter);
        for name in of::<PlantFmu>(Causality::Parameter) {
            if !parameters.contains(&name) {
                parameters.push(name);
            }
        }
        assert_eq!(names(Causality::Parameter), parameters);
        let shared: Vec<_> = of::<ControllerFmu>(Causality::Parameter)
            .into_iter()
            .filter(|name| of::<PlantFmu>(Causality::Parameter).contains(name))
            .collect();
        assert_eq!(
            shared,
            [
                "u_max",
                "payload",
                "base_radius",
                "platform_radius",
                "azimuth[1]",
                "azimuth[2]",
                "azimuth[3]",
                "l_min",
                "stroke",
                "home_stroke"
            ]
        );
        let connections: Vec<_> = MotionSystemFmu::composition()
            .connections()
            .map(|c| (c.name, c.from_part, c.to_part))
            .collect();
        let into_controller =
            CONTROLLER_FED_INPUTS.map(|name| (name, "PneumaticPlatform", "CascadeController"));
        let into_plant =
            PLANT_FED_INPUTS.map(|name| (name, "CascadeController", "PneumaticPlatform"));
        assert_eq!(
            connections,
            [&into_controller[..], &into_plant[..]].concat()
        );
    }

    /// The one composition rule a constant cannot check: a shared parameter's parts agree
    /// on its default.
    #[test]
    fn the_parts_agree_on_the_default_of_every_shared_parameter() {
        let composition = MotionSystemFmu::composition();
        assert_eq!(
            composition.check_shared(&MotionSystemFmu::new_default()),
            Ok(())
        );
        let mut apart = MotionSystemFmu::new_default();
        apart.plant = {
            let mut plant = PlantFmu::new_default();
            set_part_real(&mut plant, "stroke", 0.45);
            plant
        };
        assert!(composition.check_shared(&apart).is_err());
    }

    fn set_part_real<M: FmuModel>(model: &mut M, name: &str, value: f64) {
        match M::variables()
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.kind)
        {
            Some(VariableKind::Real { set: Some(set), .. }) => set.write(model, value),
            _ => panic!("{name} is not a settable Real"),
        }
    }

    #[test]
    fn a_shared_parameter_sets_both_parts_and_a_split_one_is_refused() {
        let mut model = MotionSystemFmu::new_default();
        set_real(&mut model, "stroke", 0.45);
        assert_eq!(model.plant_params().geometry.stroke, 0.45);
        assert_eq!(model.controller_params().geometry.stroke, 0.45);
        model.initialize(0.0).unwrap();
        assert_eq!(model.check_deserialized(), Ok(()));
        // Bytes could carry two values; only a setter keeps them one.
        let mut split = model.clone();
        split.controller = {
            let mut controller = ControllerFmu::new_default();
            controller.initialize(0.0).unwrap();
            controller
        };
        let error = split.check_deserialized().unwrap_err();
        assert!(error.contains("stroke"), "{error}");
    }

    /// The FMU at any whole-multiple step, references held over each step, against the
    /// in-process SPEC §6 loop at 1 ms fed what the controller takes at each sample (the
    /// held references; in `cascade_ff` interpolated across each step): every output equal.
    #[test]
    fn steps_of_whole_samples_equal_the_one_millisecond_loop() {
        for mode in ControlMode::ALL {
            for (run, samples_per_step) in [(Run::Pulse, 60), (Run::Sine, 10), (Run::Pulse, 7)] {
                let controller = CascadeParams {
                    mode,
                    ..CascadeParams::default()
                };
                let mut reference_loop =
                    ClosedLoop::new(PlantParams::default(), controller, 1e-3).unwrap();
                let mut model = MotionSystemFmu::new_default();
                model.controller = ControllerFmu::with_params(controller);
                model.initialize(0.0).unwrap();
                let mut hold = FineInterpolator::default();
                let h = samples_per_step as f64 * 1e-3;
                // Across the first pulse edge (2 s) and many outer samples.
                for k in 0..(2.5 / h) as u64 {
                    let t = k as f64 * h;
                    let reference = run.reference(t);
                    set_real(&mut model, "roll_ref", reference.roll);
                    set_real(&mut model, "pitch_ref", reference.pitch);
                    set_real(&mut model, "heave_ref", reference.heave);
                    let mut last = None;
                    hold.begin(samples_per_step);
                    for _ in 0..samples_per_step {
                        let taken = if mode.interpolates_held_reference() {
                            hold.next(&reference)
                        } else {
                            reference
                        };
                        last = Some(reference_loop.step(taken).unwrap());
                    }
                    assert_eq!(model.do_step(t, h, &mut Silent), StepOutcome::Completed);
                    let plant = reference_loop.plant().outputs();
                    let last = last.unwrap();
                    let pairs = [
                        ("q[1]", plant.measured.strokes[0]),
                        ("q[3]", plant.measured.strokes[2]),
                        ("heave", plant.measured.pose.heave),
                        ("roll_true", plant.true_pose.roll),
                        ("pitch_true", plant.true_pose.pitch),
                        ("heave_true", plant.true_pose.heave),
                        ("u[1]", last.u[0]),
                        ("u[2]", last.u[1]),
                        ("q_ref[3]", last.q_ref[2]),
                    ];
                    for (name, expected) in pairs {
                        assert_eq!(
                            get_real(&model, name).to_bits(),
                            expected.to_bits(),
                            "{mode:?} {run:?} h = {h}: {name} at step {k}"
                        );
                    }
                }
            }
        }
    }

    /// A step's motion, restored, gives back the model it was taken of: the whole FMU state
    /// (serialized) and the fields serialization skips (in the motions' Debug). Only the
    /// actuators' step-matrix memo is left as the step made it: keyed by the step size, it
    /// changes no result.
    #[test]
    fn a_restored_motion_is_the_whole_state_a_step_changes() {
        let state = |m: &MotionSystemFmu| {
            (
                postcard::to_stdvec(m).unwrap(),
                format!("{:?} {:?}", m.controller.motion(), m.plant.motion()),
            )
        };
        for mode in ControlMode::ALL {
            let mut model = MotionSystemFmu::new_default();
            model.controller = ControllerFmu::with_params(CascadeParams {
                mode,
                ..CascadeParams::default()
            });
            model.initialize(0.0).unwrap();
            let steps = [1e-3, 10e-3, 2.5e-3, 60e-3, 0.4e-3];
            let mut t = 0.0;
            for h in steps.into_iter().cycle().take(40) {
                let reference = Run::Sine.reference(t);
                set_real(&mut model, "heave_ref", reference.heave + 0.01);
                set_real(&mut model, "roll_ref", reference.roll);
                let before = state(&model);
                let motion = (model.controller.motion(), model.plant.motion());
                let mut stepped = model.clone();
                let outcome = stepped.do_step(t, h, &mut Silent);
                assert!(!matches!(outcome, StepOutcome::Discarded(_)), "{outcome:?}");
                assert_ne!(state(&stepped), before, "the step changed nothing");
                stepped.controller.restore_motion(&motion.0);
                stepped.plant.restore_motion(&motion.1);
                assert!(state(&stepped) == before, "{mode:?}, h = {h}: not restored");
                model.do_step(t, h, &mut Silent);
                t += h;
            }
        }
    }

    /// Masters that accumulate `t += h` (fmpy.ssp, ECOS) drift off the sample instants by
    /// ulps: every step still completes, and the result stays within rounding of the exact
    /// communication points'.
    #[test]
    fn accumulated_communication_points_step_cleanly() {
        for h in [0.01, 0.001, 0.0025, 0.06] {
            let mut exact = MotionSystemFmu::new_default();
            let mut drifting = MotionSystemFmu::new_default();
            exact.initialize(0.0).unwrap();
            drifting.initialize(0.0).unwrap();
            let steps = (30.0 / h) as u64;
            let mut t = 0.0;
            for k in 0..steps {
                let reference = Run::Sine.reference(k as f64 * h);
                for model in [&mut exact, &mut drifting] {
                    set_real(model, "roll_ref", reference.roll);
                    set_real(model, "heave_ref", reference.heave);
                }
                assert_eq!(
                    exact.do_step(k as f64 * h, h, &mut Silent),
                    StepOutcome::Completed
                );
                let outcome = drifting.do_step(t, h, &mut Silent);
                assert_eq!(outcome, StepOutcome::Completed, "h = {h}, t = {t:e}");
                t += h;
                let next =
                    |m: &MotionSystemFmu| m.controller.controller().unwrap().next_inner_sample();
                assert_eq!(
                    next(&exact),
                    next(&drifting),
                    "h = {h}: samples run by step {k}"
                );
            }
            for name in ["q[1]", "q[2]", "heave_true", "roll_true", "u[1]"] {
                let (a, b) = (get_real(&exact, name), get_real(&drifting, name));
                assert!((a - b).abs() < 1e-9, "h = {h}: {name} {a} vs {b}");
            }
        }
    }

    /// A plant that fails in the middle of a long step leaves the state of the step's start.
    #[test]
    fn a_discarded_step_keeps_the_state_of_its_start() {
        // 100 ms steps (many samples each), and 1 ms steps (the one-sample path, which keeps
        // aside only the controller's motion and the plant's command).
        for h in [0.1, 1e-3] {
            discarded_step_keeps_its_start(h);
        }
    }

    fn discarded_step_keeps_its_start(h: f64) {
        let mut model = MotionSystemFmu::new_default();
        for (name, value) in [
            ("base_radius", 1.0),
            ("platform_radius", 0.1),
            ("l_min", 0.5),
            ("home_stroke", 0.45),
            ("initial_stroke[1]", 0.45),
            ("initial_stroke[2]", 0.45),
            ("initial_stroke[3]", 0.45),
            ("roll_ref", 0.6),
            ("pitch_ref", -0.6),
        ] {
            set_real(&mut model, name, value);
        }
        model.initialize(0.0).unwrap();
        for k in 0..(20.0 / h) as u64 {
            let before = postcard::to_stdvec(&model).unwrap();
            match model.do_step(k as f64 * h, h, &mut Silent) {
                StepOutcome::Discarded(reason) => {
                    assert!(!reason.is_empty());
                    assert_eq!(postcard::to_stdvec(&model).unwrap(), before);
                    return;
                }
                _ => continue,
            }
        }
        panic!("h = {h}: no step failed: the test no longer reaches a discarded step");
    }
}
