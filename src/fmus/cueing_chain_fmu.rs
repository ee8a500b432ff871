//! `CueingChain`: MotionCueing and MotionSystem closed inside one FMU (issue 22, item 3).
//!
//! Chained by a master, the cueing's references reach MotionSystem once per communication
//! step and are held over it (10 ms for a vehicle model stepped at that rate), although the
//! cueing computes them every `T_cueing` (1 ms): the platform follows a staircase, and a
//! predictive plan's fine timing (the bump's cue) is lost. Here the two adapters are the
//! parts of one composed model ([`crate::fmi::compose`]): MotionSystem's reference inputs are
//! fed from MotionCueing's outputs of the same name at every sample of the cueing's own clock,
//! whatever the master's step. The nominal geometry, declared by both, is one parameter.
//!
//! Inside a communication step, at every cueing sample instant `t_n` the cueing steps from
//! `t_n` to the next instant with the vehicle cues held (its outputs are then the references
//! for that interval), and MotionSystem steps over the same interval with those references:
//! exactly the in-process chain of [`crate::cueing::evaluation`] (the washout, then the 1 ms
//! closed loop), so the outputs at every multiple of `T_cueing` are those of that chain fed the
//! same held cues, whatever the master's step.

use serde::{Deserialize, Serialize};

use super::{CueingFmu, MotionSystemFmu};
use crate::fmi::compose::{feed, Builder, Composed, Composition, Tables};
use crate::fmi::{DefaultExperiment, EnumerationType, FmuModel, StepLog, StepOutcome, Variable};
use crate::sampling::first_index_at_or_after_with_inverse;

/// How far (in cueing samples) a communication point may lie off a sample instant and still
/// be taken as that instant (as MotionSystem's own tolerance: 1 µs at 1 ms).
const MASTER_DRIFT: f64 = 1e-3;

/// MotionSystem's inputs the cueing feeds.
const MOTION_FED_INPUTS: [&str; 3] = ["roll_ref", "pitch_ref", "heave_ref"];

/// The chain's FMU state: both parts, each with its parameters, inputs and state, and the
/// start time of the cueing's clock once initialized.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CueingChainFmu {
    cueing: CueingFmu,
    motion: MotionSystemFmu,
    start_time: Option<f64>,
}

crate::part_of!(CueingChainFmu, cueing: CueingFmu, motion: MotionSystemFmu);

/// Room for the parts' variables together.
const CAPACITY: usize = CueingFmu::VARIABLES.len() + MotionSystemFmu::VARIABLES.len();

/// The chain's tables, computed at compile time from the parts' declarations (the cueing
/// first: the vehicle cues lead the table).
static TABLES: Tables<CueingChainFmu, CAPACITY> = Builder::new()
    .part::<CueingFmu>(&[])
    .part::<MotionSystemFmu>(&MOTION_FED_INPUTS)
    .build();

static COMPOSITION: Composition<CueingChainFmu> = TABLES.composition();

impl Composed for CueingChainFmu {
    #[inline]
    fn composition() -> &'static Composition<Self> {
        &COMPOSITION
    }
}

impl CueingChainFmu {
    /// One interval of the cueing's clock, `[a, a + span]`: the cueing steps (a sample if
    /// `a` is an instant), its references are fed to MotionSystem, which steps the same span.
    #[inline]
    fn interval(&mut self, a: f64, span: f64, log: &mut dyn StepLog) -> StepOutcome {
        let cueing = self.cueing.do_step(a, span, log);
        feed(
            self,
            Self::composition().connections_into::<MotionSystemFmu>(),
        );
        worse(cueing, self.motion.do_step(a, span, log))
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

impl FmuModel for CueingChainFmu {
    const MODEL_IDENTIFIER: &'static str = "CueingChain";
    const DESCRIPTION: &'static str = "Motion cueing (MotionCueing) and the SIMPRO platform \
        with its controller (MotionSystem) closed inside one FMU: the cueing's references \
        reach the controller every T_cueing whatever the master's communication step \
        (docs/motion-cueing.md, issue 22)";
    // 2: MotionCueing's state gained the forecast's cue history (its STATE_VERSION 4). 3: and
    // the guard's followers (its STATE_VERSION 5).
    const STATE_VERSION: u32 = 3;
    const NO_DIRECT_FEEDTHROUGH: bool = true;

    /// Its own wiring and step, then the equations of its parts.
    fn documentation() -> Vec<super::pages::Section> {
        use super::pages;
        vec![
            (pages::MODEL, pages::cueing_chain_model()),
            ("The cueing (MotionCueing)", pages::cueing_model()),
            ("The plant (PneumaticPlatform)", pages::plant_model()),
            (
                "The controller (CascadeController)",
                pages::controller_model(),
            ),
            (pages::WIRING, pages::cueing_chain_wiring()),
            (pages::STEP, pages::cueing_chain_step()),
        ]
    }

    /// Both parts' rules, each parameter once (the nominal geometry is shared).
    fn parameter_rules() -> Vec<crate::fmi::ParameterRule> {
        let mut rules = MotionSystemFmu::parameter_rules();
        for rule in CueingFmu::parameter_rules() {
            if !rules.iter().any(|r| r.parameter == rule.parameter) {
                rules.push(rule);
            }
        }
        rules
    }

    fn new_default() -> Self {
        Self {
            cueing: CueingFmu::new_default(),
            motion: MotionSystemFmu::new_default(),
            start_time: None,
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

    /// The hooks besides the step go to both parts, the layer's default
    /// ([`crate::fmi::compose`]): the cueing reads its preview in the resource directory
    /// (`preview`) and keeps it across restored states as in its own FMU, and each part
    /// bounds the step by its own limit.
    fn parts() -> Option<&'static Composition<Self>> {
        Some(Self::composition())
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        // The parts' own messages ("invalid parameter NAME = VALUE: ..."), unprefixed: the
        // parameters are the chain's under the same names.
        self.cueing.initialize(start_time)?;
        self.motion.initialize(start_time)?;
        // MotionSystem's hidden inputs show the cueing's first outputs at once.
        feed(
            self,
            Self::composition().connections_into::<MotionSystemFmu>(),
        );
        self.start_time = Some(start_time);
        Ok(())
    }

    /// The parts' checks and the shared parameters (the layer's), then the chain's own
    /// clock.
    fn check_deserialized(&self) -> Result<(), String> {
        Self::composition().check_deserialized(self)?;
        match self.start_time {
            Some(t) if !t.is_finite() => Err("the start time is not finite".into()),
            _ => Ok(()),
        }
    }

    /// The step cut at the cueing's sample instants (see the module's documentation), a
    /// loop bounded by their count (a crafted start time must not make it endless). A
    /// part that discards ends the step there: the state is that of the last instant both
    /// parts completed, the cueing's sample of the failed interval included (FMI 2.0
    /// §4.2.3: after fmi2Discard a master only reads, resets or terminates).
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        let Some(start) = self.start_time else {
            return StepOutcome::Discarded("the chain was not initialized".into());
        };
        let period = self.cueing.params().period;
        let inverse = 1.0 / period;
        let drift = MASTER_DRIFT * period;
        let end = t + h;
        // The instants strictly inside the step (beyond the drift at either end), by index:
        // the loop is bounded by their count, whatever a crafted state's start time is.
        let first = first_index_at_or_after_with_inverse(start, period, inverse, t + drift);
        let last = first_index_at_or_after_with_inverse(start, period, inverse, end - drift);
        if last.saturating_sub(first) as f64 > super::cueing_fmu::MAX_SAMPLES_PER_STEP {
            return StepOutcome::Discarded(format!(
                "a step of {h} s from t = {t} s crosses more than {:e} cueing samples",
                super::cueing_fmu::MAX_SAMPLES_PER_STEP
            ));
        }
        let mut a = t;
        let mut outcome = StepOutcome::Completed;
        for n in first..last {
            let b = start + n as f64 * period;
            if !(b > a && b < end) {
                continue;
            }
            outcome = worse(outcome, self.interval(a, b - a, log));
            if matches!(outcome, StepOutcome::Discarded(_)) {
                return outcome;
            }
            a = b;
        }
        worse(outcome, self.interval(a, end - a, log))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cueing::evaluation::{run, Chain, Manoeuvre, WARMUP};
    use crate::cueing::VehicleCues;
    use crate::fmi::{Causality, VariableKind};

    struct Silent;
    impl StepLog for Silent {
        fn event(&mut self, _: std::fmt::Arguments<'_>) {}
        fn warning(&mut self, _: std::fmt::Arguments<'_>) {}
    }

    fn names<M: FmuModel>(causality: Causality) -> Vec<&'static str> {
        M::variables()
            .iter()
            .filter(|v| v.causality == causality)
            .map(|v| v.name)
            .collect()
    }

    fn variable(name: &str) -> &'static Variable<CueingChainFmu> {
        CueingChainFmu::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    fn set_real(model: &mut CueingChainFmu, name: &str, value: f64) {
        match &variable(name).kind {
            VariableKind::Real { set: Some(set), .. } => set.write(model, value),
            _ => panic!("{name} is not a settable Real"),
        }
    }

    fn set_integer(model: &mut CueingChainFmu, name: &str, value: i32) {
        match &variable(name).kind {
            VariableKind::Integer { set: Some(set), .. } => set.write(model, value),
            _ => panic!("{name} is not a settable Integer"),
        }
    }

    fn get_real(model: &CueingChainFmu, name: &str) -> f64 {
        match &variable(name).kind {
            VariableKind::Real { get, .. } => get.read(model),
            _ => panic!("{name} is not a Real"),
        }
    }

    #[test]
    fn the_table_is_both_parts_less_the_fed_references() {
        assert_eq!(
            names::<CueingChainFmu>(Causality::Input),
            names::<CueingFmu>(Causality::Input)
        );
        let mut outputs = names::<CueingFmu>(Causality::Output);
        outputs.extend(names::<MotionSystemFmu>(Causality::Output));
        assert_eq!(names::<CueingChainFmu>(Causality::Output), outputs);
        let mut parameters = names::<CueingFmu>(Causality::Parameter);
        for name in names::<MotionSystemFmu>(Causality::Parameter) {
            if !parameters.contains(&name) {
                parameters.push(name);
            }
        }
        assert_eq!(names::<CueingChainFmu>(Causality::Parameter), parameters);
        let connections: Vec<_> = CueingChainFmu::composition()
            .connections()
            .map(|c| (c.name, c.from_part, c.to_part))
            .collect();
        assert_eq!(
            connections,
            MOTION_FED_INPUTS.map(|name| (name, "MotionCueing", "MotionSystem"))
        );
    }

    #[test]
    fn the_parts_agree_on_every_shared_parameter_and_a_setter_writes_all() {
        let composition = CueingChainFmu::composition();
        let mut model = CueingChainFmu::new_default();
        assert_eq!(composition.check_shared(&model), Ok(()));
        set_real(&mut model, "stroke", 0.45);
        assert_eq!(model.cueing.params().geometry.stroke, 0.45);
        assert_eq!(composition.check_shared(&model), Ok(()));
        let mut apart = model.clone();
        apart.cueing = CueingFmu::new_default();
        let error = composition.check_shared(&apart).unwrap_err();
        assert!(error.contains("stroke"), "{error}");
    }

    /// The layer forwards the hooks to both parts ([`crate::fmi::compose`]): a step only
    /// predictive cueing's sample limit refuses, and one only MotionSystem's controller
    /// refuses, are each refused by the chain as by that part; a tunable gain of the
    /// controller (inside MotionSystem) set out of its range is refused by the chain as by
    /// MotionSystem. (The resource directory and the instance constants reaching the cueing:
    /// `steps_of_ten_milliseconds_equal_the_in_process_chain` below, with its preview.)
    #[test]
    fn a_hook_either_part_refuses_is_refused_by_the_chain() {
        let composition = CueingChainFmu::composition();
        let parts: Vec<_> = composition.part_names().collect();
        assert_eq!(parts, ["MotionCueing", "MotionSystem"]);
        let mut model = CueingChainFmu::new_default();
        set_integer(&mut model, "algorithm", 2);
        let h = 200.0; // 2e5 planner samples of 1 ms, 2e5 controller samples
        let refusal = model.cueing.check_step_size(h);
        assert!(refusal.is_err() && model.motion.check_step_size(h).is_ok());
        assert_eq!(model.check_step_size(h), refusal);
        let mut model = CueingChainFmu::new_default();
        set_integer(&mut model, "algorithm", 1);
        set_real(&mut model, "T_cueing", 0.01);
        let h = 2e4; // 2e6 washout samples of 10 ms, 2e7 controller samples of 1 ms
        let refusal = model.motion.check_step_size(h);
        assert!(refusal.is_err() && model.cueing.check_step_size(h).is_ok());
        assert_eq!(model.check_step_size(h), refusal);
        assert_eq!(model.check_step_size(1.0), Ok(()));
        let mut model = CueingChainFmu::new_default();
        model.initialize(0.0).unwrap();
        assert_eq!(model.tunable_parameters_changed(), Ok(()));
        set_real(&mut model, "K_I[2]", -1.0);
        let refusal = model.motion.tunable_parameters_changed();
        assert!(
            refusal.as_ref().is_err_and(|e| e.contains("K_I")),
            "{refusal:?}"
        );
        assert_eq!(model.tunable_parameters_changed(), refusal);
    }

    /// A braking pulse and a road bump, sampled every 10 ms.
    fn pulse_and_bump() -> Manoeuvre {
        let h = 0.01;
        let samples: Vec<(f64, VehicleCues)> = (0..150)
            .map(|k| {
                let t = k as f64 * h;
                let pulse = if (0.3..0.8).contains(&t) { -3.0 } else { 0.0 };
                let bump = if (1.0..1.2).contains(&t) { 3.0 } else { 0.0 };
                let cues = VehicleCues {
                    specific_force: [pulse, 0.2 * pulse, crate::cueing::G + bump],
                    angular_velocity: [0.0, 0.05 * pulse, 0.0],
                };
                (t, cues)
            })
            .collect();
        Manoeuvre {
            name: "pulse".into(),
            samples,
        }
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

    fn get_part_real<M: FmuModel>(model: &M, name: &str) -> f64 {
        match M::variables()
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.kind)
        {
            Some(VariableKind::Real { get, .. }) => get.read(model),
            _ => panic!("{name} is not a Real"),
        }
    }

    const CUES: [&str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
    const POSE: [&str; 3] = ["roll_true", "pitch_true", "heave_true"];

    /// The cue of master step `k` of 10 ms (the first during the warm-up).
    fn cue_of(manoeuvre: &Manoeuvre, k: u64, warmup: u64) -> VehicleCues {
        match k.checked_sub(warmup) {
            Some(i) => manoeuvre.samples[i as usize].1,
            None => manoeuvre.samples[0].1,
        }
    }

    fn chain_of(model: &CueingChainFmu) -> Chain {
        Chain {
            cueing: *model.cueing.params(),
            plant: *model.motion.plant_params(),
            controller: *model.motion.controller_params(),
            warmup: WARMUP,
        }
    }

    fn set_boolean(model: &mut CueingChainFmu, name: &str, value: bool) {
        match &variable(name).kind {
            VariableKind::Boolean { set: Some(set), .. } => set.write(model, value),
            _ => panic!("{name} is not a settable Boolean"),
        }
    }

    /// A resources directory (ending in a separator, as the layer gives it) holding
    /// `manoeuvre` as the preview drive.
    fn resources_with(manoeuvre: &Manoeuvre) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "cueing-chain-preview-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let mut text = format!("{}\n", crate::cueing::evaluation::VEHICLE_CSV_HEADER);
        for (t, c) in &manoeuvre.samples {
            let [fx, fy, fz] = c.specific_force;
            let [wx, wy, wz] = c.angular_velocity;
            text += &format!("{t},{fx},{fy},{fz},{wx},{wy},{wz}\n");
        }
        std::fs::write(dir.join(super::super::PREVIEW_FILE), text).unwrap();
        dir
    }

    /// The chain stepped by a master at 10 ms (cues held over each step) against the
    /// in-process chain at 1 ms fed the same cues (the manoeuvre sampled every 10 ms): the
    /// platform's motion is the same at every communication point, bit for bit, for both
    /// algorithms, and for the predictive one with the drive as its preview (read from the
    /// chain's resources, handed to its cueing part).
    #[test]
    fn steps_of_ten_milliseconds_equal_the_in_process_chain() {
        let h = 0.01;
        let manoeuvre = pulse_and_bump();
        for (algorithm, preview) in [(1, false), (2, false), (2, true)] {
            let mut model = CueingChainFmu::new_default();
            set_integer(&mut model, "algorithm", algorithm);
            let resources = preview.then(|| resources_with(&manoeuvre));
            if let Some(dir) = &resources {
                let period = model.cueing.params().period;
                set_boolean(&mut model, "preview", true);
                set_real(
                    &mut model,
                    "preview_start",
                    (WARMUP / period).round() * period,
                );
                model.set_resource_directory(&format!("{}/", dir.display()));
            }
            let chain = chain_of(&model);
            model.initialize(0.0).unwrap();
            let warmup = (WARMUP / h).round() as u64;
            let reference = run(&manoeuvre, &chain, preview, 1).unwrap().poses;
            let steps = warmup + manoeuvre.samples.len() as u64 - 1;
            assert_eq!(reference.len() as u64, 10 * steps);
            for k in 0..steps {
                let cue = cue_of(&manoeuvre, k, warmup);
                for (name, value) in CUES
                    .into_iter()
                    .zip(cue.specific_force.into_iter().chain(cue.angular_velocity))
                {
                    set_real(&mut model, name, value);
                }
                let outcome = model.do_step(k as f64 * h, h, &mut Silent);
                assert_eq!(outcome, StepOutcome::Completed, "step {k}");
                let at = reference[10 * k as usize + 9];
                let expected = [at.roll, at.pitch, at.heave];
                let pose = POSE.map(|name| get_real(&model, name));
                assert_eq!(
                    pose.map(f64::to_bits),
                    expected.map(f64::to_bits),
                    "algorithm {algorithm}, preview {preview}: step {k}"
                );
            }
            if let Some(dir) = resources {
                std::fs::remove_dir_all(dir).unwrap();
            }
        }
    }

    /// The in-process emulation of the two FMUs chained by a master at 10 ms (what
    /// `platform cueing --master-step 0.01` scores) is MotionCueing and MotionSystem stepped
    /// that way, bit for bit at every communication point: its figures are theirs.
    #[test]
    fn the_master_chained_emulation_is_the_two_fmus_chained_at_ten_milliseconds() {
        let h = 0.01;
        let manoeuvre = pulse_and_bump();
        for algorithm in [1, 2] {
            // The parts as the composed model's setters leave them.
            let mut model = CueingChainFmu::new_default();
            set_integer(&mut model, "algorithm", algorithm);
            let chain = chain_of(&model);
            let (mut cueing, mut motion) = (model.cueing, model.motion);
            assert_eq!(
                cueing.params().algorithm.to_fmi(),
                algorithm,
                "the algorithm reached the part"
            );
            cueing.initialize(0.0).unwrap();
            motion.initialize(0.0).unwrap();
            let warmup = (WARMUP / h).round() as u64;
            let emulated = run(&manoeuvre, &chain, false, 10).unwrap().poses;
            let steps = warmup + manoeuvre.samples.len() as u64 - 1;
            let mut differs_from_the_fine_chain = false;
            let fine = run(&manoeuvre, &chain, false, 1).unwrap().poses;
            for k in 0..steps {
                let cue = cue_of(&manoeuvre, k, warmup);
                for (name, value) in CUES
                    .into_iter()
                    .zip(cue.specific_force.into_iter().chain(cue.angular_velocity))
                {
                    set_part_real(&mut cueing, name, value);
                }
                let t = k as f64 * h;
                assert_eq!(cueing.do_step(t, h, &mut Silent), StepOutcome::Completed);
                for name in MOTION_FED_INPUTS {
                    set_part_real(&mut motion, name, get_part_real(&cueing, name));
                }
                assert_eq!(motion.do_step(t, h, &mut Silent), StepOutcome::Completed);
                let at = emulated[10 * k as usize + 9];
                let expected = [at.roll, at.pitch, at.heave];
                let pose = POSE.map(|name| get_part_real(&motion, name));
                assert_eq!(
                    pose.map(f64::to_bits),
                    expected.map(f64::to_bits),
                    "algorithm {algorithm}: step {k}"
                );
                differs_from_the_fine_chain |= fine[10 * k as usize + 9] != at;
            }
            assert!(
                differs_from_the_fine_chain,
                "the test no longer tells them apart"
            );
        }
    }
}
