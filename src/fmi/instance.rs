//! One FMU instance and the meaning of every FMI call on it, in safe Rust: the C layer
//! (`abi`) has already turned pointers into slices and references and checked the state
//! machine.
//!
//! Every refusal leaves the instance exactly as it was: all arguments are checked before
//! anything is written, and model computations that may fail run on a copy or are undone.

use std::ffi::c_void;
use std::fmt;
use std::marker::PhantomData;
use std::ptr::NonNull;

use super::accessors::{Accessor, Accessors};
use super::call_error::CallError;
use super::fmu_state::{Magic, RunState, StoredState};
use super::logging::{LogCategory, Logger, StepLogger};
use super::set_plan::SetPlans;
use super::standard::{CallFunction, Standard};
use super::state_machine::State;
use super::state_serialization::{envelope_size, read_envelope, write_envelope, EnvelopeError};
use super::status::Status;
use super::variable_access::{check_writable, type_name, ScalarType, WriteRefusal};
use super::{FmuModel, Setter, StepOutcome, Variable, VariableKind};

/// The result of a call body: a status, or the reason for Error.
pub type CallResult = Result<Status, CallError>;

/// An FMU state handle as the C functions pass it (`fmi2FMUstate`, `fmi3FMUState`).
pub type FmuStateHandle = *mut c_void;

/// Relative tolerance of the communication point and stop time checks: masters computing
/// `t + h` in floating point land within a few ulps of the FMU's own sum.
const TIME_TOLERANCE: f64 = 1e-9;

/// One instance, owned through the C instance pointer (`fmi2Component`, `fmi3Instance`) and
/// driven through the functions of standard `B`.
#[repr(C)]
pub struct Instance<M: FmuModel, B: Standard> {
    /// [`Magic::instance`] while the instance lives; first, so it can be checked through an
    /// untrusted pointer.
    pub(crate) magic: u64,
    pub(crate) logger: Logger,
    /// The `resources` directory, if the instantiation gave a usable one.
    resource_directory: Option<String>,
    pub(crate) run: RunState<M>,
    /// FMU states this instance created and has not freed; only these are accepted back.
    stored_states: Vec<NonNull<StoredState<M>>>,
    /// Per FMI type and value reference, what a get or set needs of the variable (the
    /// states in which it may be written: [`check_writable`] evaluated once), so that each
    /// element of every fmi2GetXXX and fmi2SetXXX is a load and a few compares.
    accessors: Accessors<M>,
    /// The last list each fmi2SetXXX type was called with and accepted, checked once.
    plans: SetPlans<M>,
    /// What only the backend of `B` keeps.
    pub(crate) data: B::InstanceData,
}

// SAFETY: an instance exclusively owns its model, its logger and the boxes in
// `stored_states`, so moving it to another thread moves all of it. The master's environment
// pointer inside the logger is never dereferenced by the FMU.
unsafe impl<M: FmuModel, B: Standard> Send for Instance<M, B> {}

impl<M: FmuModel, B: Standard> Instance<M, B> {
    /// The magic number of a live instance of `M` driven through `B`.
    pub const MAGIC: u64 = Magic::<M>::instance::<B>();

    pub fn new(
        logger: Logger,
        resource_directory: Option<String>,
        data: B::InstanceData,
    ) -> Instance<M, B> {
        let mut run = RunState::<M>::fresh();
        if let Some(directory) = &resource_directory {
            run.model.set_resource_directory(directory);
        }
        Instance {
            magic: Self::MAGIC,
            logger,
            resource_directory,
            run,
            stored_states: Vec::new(),
            accessors: Accessors::new(),
            plans: SetPlans::default(),
            data,
        }
    }

    /// The state the instance is in.
    pub fn state(&self) -> State {
        self.run.state
    }

    /// The state machine check at the top of every call; inlined, so that with the function
    /// known at the call site it is one bit test.
    #[inline]
    pub fn check_state(&self, function: B::Function) -> Result<(), Status> {
        if function.allowed_states().contains(self.run.state) {
            Ok(())
        } else {
            Err(self.refuse_call_sequence(function))
        }
    }

    #[cold]
    fn refuse_call_sequence(&self, function: B::Function) -> Status {
        self.logger.error(format_args!(
            "{}: illegal call sequence (state {}){}",
            function.name(),
            B::state_name(self.run.state),
            function.hint()
        ));
        Status::Error
    }

    /// Logs why a call was refused and returns Error.
    pub fn fail(&self, function: B::Function, error: &CallError) -> Status {
        self.logger
            .error(format_args!("{}: {}", function.name(), error));
        Status::Error
    }

    /// After a caught panic: nothing but freeing the instance is allowed any more.
    pub fn enter_fatal(&mut self, function: B::Function, panic_message: &str) {
        self.run.state = State::Fatal;
        self.logger.fatal(format_args!(
            "{}: internal error (panic: {panic_message}); the instance is unusable and can \
             only be freed",
            function.name()
        ));
    }

    /// Inlined, so that where `logCalls` is off the arguments are not even assembled.
    #[inline]
    pub(crate) fn log_call(&self, arguments: fmt::Arguments<'_>) {
        self.logger.call(arguments);
    }

    pub fn log_instantiated(&self, logging_on: bool) {
        if self.logger.will_send(LogCategory::Calls) {
            let resources = self.resource_directory.as_deref().unwrap_or("(none)");
            self.log_call(format_args!(
                "{}(instanceName = {:?}, loggingOn = {logging_on}): resources at {resources}",
                B::NAMES.instantiate,
                self.logger.instance_name()
            ));
        }
    }

    pub fn log_freed(&self) {
        self.log_call(format_args!("{}()", B::NAMES.free_instance));
    }

    // ----- logging, experiment, mode changes -------------------------------------------

    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[LogCategory],
    ) -> CallResult {
        self.logger.set_debug_logging(logging_on, categories);
        if self.logger.will_send(LogCategory::Calls) {
            let names: Vec<&str> = categories.iter().map(|c| c.name()).collect();
            self.log_call(format_args!(
                "{}(loggingOn = {logging_on}, categories = [{}])",
                B::NAMES.set_debug_logging,
                names.join(", ")
            ));
        }
        Ok(Status::Ok)
    }

    /// The tolerance is not used: the models step with fixed internal sample times.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        self.log_call(format_args!(
            "{}(tolerance = {tolerance:?}, startTime = {start_time}, stopTime = {stop_time:?})",
            B::NAMES.setup_experiment
        ));
        self.set_experiment(start_time, stop_time)
    }

    /// The checks and effect of setting up the experiment, without the logCalls line.
    pub(crate) fn set_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        if !start_time.is_finite() {
            return Err(CallError::BadNumber {
                argument: "startTime",
                value: start_time,
                requirement: "finite",
            });
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(CallError::BadNumber {
                    argument: "stopTime",
                    value: stop,
                    requirement: "finite and not before startTime",
                });
            }
        }
        self.run.start_time = start_time;
        self.run.time = start_time;
        self.run.stop_time = stop_time;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.log_call(format_args!("{}()", B::NAMES.enter_initialization_mode));
        self.enter_initialization()
    }

    /// Entering initialization mode, without the logCalls line.
    pub(crate) fn enter_initialization(&mut self) -> CallResult {
        self.run.state = State::InitializationMode;
        self.run.needs_initialization = true;
        Ok(Status::Ok)
    }

    /// A failed initialization is a failure of the model's computation: state Error.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.log_call(format_args!("{}()", B::NAMES.exit_initialization_mode));
        if let Err(error) = self.initialize_if_needed() {
            self.run.state = State::Error;
            return Err(error);
        }
        self.run.time = self.run.start_time;
        self.run.state = State::Stepping;
        Ok(Status::Ok)
    }

    /// Runs `initialize` on a copy, so a failure leaves the model as it was.
    #[inline]
    fn initialize_if_needed(&mut self) -> Result<(), CallError> {
        if !self.run.needs_initialization {
            return Ok(());
        }
        self.initialize()
    }

    /// Out of line: the copy of the model it makes must not weigh on the callers' frames.
    #[cold]
    #[inline(never)]
    fn initialize(&mut self) -> Result<(), CallError> {
        let mut candidate = self.run.model.clone();
        candidate
            .initialize(self.run.start_time)
            .map_err(CallError::InitializationFailed)?;
        self.run.model = candidate;
        self.run.needs_initialization = false;
        Ok(())
    }

    pub fn terminate(&mut self) -> CallResult {
        self.log_call(format_args!("{}()", B::NAMES.terminate));
        self.run.state = State::Terminated;
        Ok(Status::Ok)
    }

    /// As after instantiation; the logging settings and stored FMU states stay.
    pub fn reset(&mut self) -> CallResult {
        self.log_call(format_args!("{}()", B::NAMES.reset));
        self.replace_run(RunState::fresh())
            .map_err(CallError::InstanceConstants)?;
        Ok(Status::Ok)
    }

    /// Puts `run` in place of the instance's run, the model keeping the instance's constants
    /// ([`FmuModel::keep_instance_constants`]); on the model's refusal the instance stays as
    /// it was.
    fn replace_run(&mut self, run: RunState<M>) -> Result<(), String> {
        let replaced = std::mem::replace(&mut self.run, run);
        if let Err(message) = self.run.model.keep_instance_constants(&replaced.model) {
            self.run = replaced;
            return Err(message);
        }
        Ok(())
    }

    // ----- variables ---------------------------------------------------------------------

    pub(crate) fn variable(vr: u32) -> Result<&'static Variable<M>, CallError> {
        usize::try_from(vr)
            .ok()
            .and_then(|index| M::variables().get(index))
            .ok_or(CallError::UnknownValueReference(vr))
    }

    /// The accessor of `vr` as type `T`, if `vr` is a variable at all.
    #[inline]
    fn accessor<T: ScalarType>(&self, vr: u32) -> Option<&Accessor<M, T>> {
        usize::try_from(vr)
            .ok()
            .and_then(|index| T::table(&self.accessors).get(index))
    }

    /// fmi2GetReal/Integer/Boolean. Every value reference is checked before any value is
    /// written. In initialization mode the model is initialized first if anything was set
    /// since, so calculated values are consistent.
    /// `function` is the C function's name, for the logCalls line.
    pub fn get_values<T: ScalarType>(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &mut [T::C],
    ) -> CallResult {
        for &vr in vrs {
            match self.accessor::<T>(vr) {
                Some(accessor) if accessor.get.is_some() => {}
                _ => return Err(refused_read::<M, B, T>(vr)),
            }
        }
        if self.run.state == State::InitializationMode && !vrs.is_empty() {
            self.initialize_if_needed()?;
        }
        let table = T::table(&self.accessors);
        let model = &self.run.model;
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            // Checked above: the entry exists and has a getter.
            let Some(accessor) = table.get(vr as usize) else {
                continue;
            };
            if let Some(&slot) = T::slots(model).get(accessor.slot) {
                *value = slot.to_c();
            } else if let Some(get) = accessor.get {
                *value = get.read(model).to_c();
            }
        }
        if self.logger.will_send(LogCategory::Calls) {
            self.log_values::<T>(function, vrs, values);
        }
        Ok(Status::Ok)
    }

    /// fmi2SetReal/Integer/Boolean: every element is checked before any is written. Tunable
    /// parameters set between steps are handed to the model, which may reject them; the
    /// previous values are then restored.
    pub fn set_values<T: ScalarType>(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &[T::C],
    ) -> CallResult {
        let state = self.run.state;
        let plan = T::plan(&self.plans);
        if let Some(writes) = plan.writes_for(vrs, state) {
            if plan.accepts(writes, values, M::enumeration_types()) {
                for (write, &value) in writes.iter().zip(values) {
                    write_value(&mut self.run.model, write.slot, write.set, T::from_c(value));
                }
                self.values_set::<T>(function, vrs, values, state);
                return Ok(Status::Ok);
            }
        }
        self.check_and_set_values::<T>(function, vrs, values, state)
    }

    /// [`Instance::set_values`] of a list that has no plan (or a value the plan's quick
    /// check refused): every element checked in full, then written.
    fn check_and_set_values<T: ScalarType>(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &[T::C],
        state: State,
    ) -> CallResult {
        let between_steps = state.is_running();
        let mut sets_tunable_parameter = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let Some(accessor) = self.accessor::<T>(vr) else {
                return Err(CallError::UnknownValueReference(vr));
            };
            if !accessor.writable_in.contains(state) {
                return Err(refused_write::<M, B, T>(vr, state, None));
            }
            let value = T::from_c(value);
            if !value.fits(&accessor.limits, M::enumeration_types()) {
                return Err(refused_write::<M, B, T>(vr, state, Some(value)));
            }
            sets_tunable_parameter |= between_steps && accessor.is_parameter;
        }
        if sets_tunable_parameter {
            // Never planned: each such set must reach the model's check.
            self.set_tunable_parameters::<T>(vrs, values)?;
        } else {
            self.write_values::<T>(vrs, values);
            T::plan_mut(&mut self.plans).record(vrs, state, T::table(&self.accessors));
        }
        self.values_set::<T>(function, vrs, values, state);
        Ok(Status::Ok)
    }

    /// What follows every successful set: values set before the end of initialization
    /// require `initialize` to run (again), and the logCalls line.
    #[inline]
    fn values_set<T: ScalarType>(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &[T::C],
        state: State,
    ) {
        if !vrs.is_empty() {
            self.run.needs_initialization |= !state.is_running();
        }
        if self.logger.will_send(LogCategory::Calls) {
            self.log_values::<T>(function, vrs, values);
        }
    }

    /// Writes values already checked by [`Instance::set_values`].
    #[inline]
    fn write_values<T: ScalarType>(&mut self, vrs: &[u32], values: &[T::C]) {
        let table = T::table(&self.accessors);
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Some(accessor) = table.get(vr as usize) {
                write_value(
                    &mut self.run.model,
                    accessor.slot,
                    accessor.set,
                    T::from_c(value),
                );
            }
        }
    }

    /// Writes checked values that change tunable parameters, which the model may refuse:
    /// then the model is restored as it was. Out of line, so that the copy of the model it
    /// keeps costs the per-step writes of inputs nothing.
    #[cold]
    #[inline(never)]
    fn set_tunable_parameters<T: ScalarType>(
        &mut self,
        vrs: &[u32],
        values: &[T::C],
    ) -> Result<(), CallError> {
        let previous = self.run.model.clone();
        self.write_values::<T>(vrs, values);
        if let Err(message) = self.run.model.tunable_parameters_changed() {
            self.run.model = previous;
            return Err(CallError::TunableParametersRejected(message));
        }
        Ok(())
    }

    /// The logCalls line of a get or set by `function`.
    #[cold]
    #[inline(never)]
    fn log_values<T: ScalarType>(&self, function: &str, vrs: &[u32], values: &[T::C]) {
        self.log_call(format_args!(
            "{function}: {}",
            ValueList::<M, T>::new(vrs, values)
        ));
    }

    /// fmi2GetString and fmi2SetString: the models have no String variables.
    pub fn string_values(&self, function: B::Function, vrs: &[u32]) -> CallResult {
        self.log_call(format_args!("{}(nvr = {})", function.name(), vrs.len()));
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(&vr) => {
                let variable = Self::variable(vr)?;
                Err(CallError::WrongType {
                    vr,
                    name: variable.name,
                    actual: type_name(&variable.kind),
                    expected: "String",
                })
            }
        }
    }

    // ----- stepping ----------------------------------------------------------------------

    /// A step from `t` over `h`. On success the instance's time becomes exactly `t + h`
    /// as the master computes it, so masters stepping `n·h` do not drift from the FMU.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if self.logger.will_send(LogCategory::Calls) {
            self.log_step(t, h);
        }
        // Finite and > 0, as two plain compares (`is_finite` next to another compare
        // becomes an integer class test).
        if !(h > 0.0 && h <= f64::MAX) {
            return Err(CallError::BadNumber {
                argument: "communicationStepSize",
                value: h,
                requirement: "finite and > 0",
            });
        }
        if !finite(t) {
            return Err(CallError::BadNumber {
                argument: "currentCommunicationPoint",
                value: t,
                requirement: "finite",
            });
        }
        let now = self.run.time;
        if (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return Err(CallError::CommunicationPointMismatch {
                given: t,
                expected: now,
            });
        }
        let end = t + h;
        if !finite(end) {
            return Err(CallError::BadNumber {
                argument: "communicationStepSize",
                value: h,
                requirement: "small enough for t + h to be finite",
            });
        }
        if let Some(stop) = self.run.stop_time {
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return Err(CallError::PastStopTime {
                    end,
                    stop,
                    set_by: B::NAMES.setup_experiment,
                });
            }
        }
        self.run
            .model
            .check_step_size(h)
            .map_err(CallError::StepTooLong)?;
        let mut log = StepLogger {
            logger: &self.logger,
            function: B::NAMES.do_step,
            time: t,
        };
        match self.run.model.do_step(t, h, &mut log) {
            StepOutcome::Completed => {
                self.run.time = end;
                Ok(Status::Ok)
            }
            StepOutcome::CompletedWithWarning => {
                self.run.time = end;
                Ok(Status::Warning)
            }
            StepOutcome::Discarded(reason) => {
                self.run.time = t;
                self.run.state = State::StepDiscarded;
                self.logger.step_discarded(format_args!(
                    "{}: the step from t = {t} over h = {h} was discarded, the FMU stays at \
                     t = {t}: {reason}",
                    B::NAMES.do_step
                ));
                Ok(Status::Discard)
            }
        }
    }

    #[cold]
    #[inline(never)]
    fn log_step(&self, t: f64, h: f64) {
        self.log_call(format_args!(
            "{}(currentCommunicationPoint = {t}, communicationStepSize = {h})",
            B::NAMES.do_step
        ));
    }

    /// The capabilities the FMUs declare false.
    pub fn not_provided(&self, function: B::Function, capability: &'static str) -> CallResult {
        self.log_call(format_args!("{}()", function.name()));
        Err(CallError::NotProvided(capability))
    }

    // ----- FMU states --------------------------------------------------------------------

    fn stored_state(&self, handle: FmuStateHandle) -> Result<NonNull<StoredState<M>>, CallError> {
        self.stored_states
            .iter()
            .copied()
            .find(|stored| stored.as_ptr().cast() == handle)
            // SAFETY: the pointers in `stored_states` are live boxes owned by this instance.
            .filter(|stored| unsafe { stored.as_ref().magic } == Magic::<M>::FMU_STATE)
            .ok_or(CallError::ForeignFmuState(handle as usize))
    }

    /// Stores `run` into the state `*slot` names, or into a new one if it is NULL.
    fn store(&mut self, slot: &mut FmuStateHandle, run: RunState<M>) -> Result<(), CallError> {
        if slot.is_null() {
            let stored = Box::new(StoredState {
                magic: Magic::<M>::FMU_STATE,
                run,
            });
            let stored = NonNull::from(Box::leak(stored));
            self.stored_states.push(stored);
            *slot = stored.as_ptr().cast();
        } else {
            let mut stored = self.stored_state(*slot)?;
            // SAFETY: a live box owned by this instance, not otherwise borrowed.
            unsafe { stored.as_mut().run = run };
        }
        Ok(())
    }

    /// fmi2GetFMUstate: a new state if `*slot` is NULL, else the given state (one of ours)
    /// is overwritten, as the standard allows.
    pub fn get_fmu_state(&mut self, slot: &mut FmuStateHandle) -> CallResult {
        self.log_call(format_args!(
            "{}(*FMUstate = {:p})",
            B::NAMES.get_fmu_state,
            *slot
        ));
        if !slot.is_null() {
            self.stored_state(*slot)?;
        }
        let run = self.run.clone();
        self.store(slot, run)?;
        Ok(Status::Ok)
    }

    /// fmi2SetFMUstate, also the way out of the Error and StepFailed states.
    pub fn set_fmu_state(&mut self, handle: FmuStateHandle) -> CallResult {
        self.log_call(format_args!(
            "{}(FMUstate = {handle:p})",
            B::NAMES.set_fmu_state
        ));
        if handle.is_null() {
            return Err(CallError::NullArgument("FMUstate"));
        }
        let stored = self.stored_state(handle)?;
        // SAFETY: a live box owned by this instance.
        let run = unsafe { &stored.as_ref().run };
        self.replace_run(run.clone())
            .map_err(CallError::InstanceConstants)?;
        Ok(Status::Ok)
    }

    /// fmi2FreeFMUstate: NULL (or a pointer to NULL) is a no-op.
    pub fn free_fmu_state(&mut self, slot: Option<&mut FmuStateHandle>) -> CallResult {
        let Some(slot) = slot else {
            return Ok(Status::Ok);
        };
        self.log_call(format_args!(
            "{}(*FMUstate = {:p})",
            B::NAMES.free_fmu_state,
            *slot
        ));
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        let stored = self.stored_state(*slot)?;
        self.stored_states.retain(|&other| other != stored);
        // SAFETY: created by Box::leak in `store`, removed from the list just now, so this
        // is the only owner.
        unsafe { free_stored_state(stored) };
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    }

    pub fn serialized_fmu_state_size(
        &self,
        handle: FmuStateHandle,
        size: &mut usize,
    ) -> CallResult {
        self.log_call(format_args!(
            "{}(FMUstate = {handle:p})",
            B::NAMES.serialized_fmu_state_size
        ));
        let stored = self.stored_state(handle)?;
        // SAFETY: a live box owned by this instance.
        let run = unsafe { &stored.as_ref().run };
        *size = envelope_size(M::MODEL_IDENTIFIER, run).map_err(CallError::Envelope)?;
        Ok(Status::Ok)
    }

    pub fn serialize_fmu_state(&self, handle: FmuStateHandle, bytes: &mut [u8]) -> CallResult {
        self.log_call(format_args!(
            "{}(FMUstate = {handle:p}, size = {})",
            B::NAMES.serialize_fmu_state,
            bytes.len()
        ));
        let stored = self.stored_state(handle)?;
        // SAFETY: a live box owned by this instance.
        let run = unsafe { &stored.as_ref().run };
        write_envelope(M::MODEL_IDENTIFIER, M::STATE_VERSION, run, bytes).map_err(|error| {
            match error {
                EnvelopeError::BufferTooSmall { needed, got } => CallError::BufferTooSmall {
                    needed,
                    got,
                    size_function: B::NAMES.serialized_fmu_state_size,
                },
                error => CallError::Envelope(error),
            }
        })?;
        Ok(Status::Ok)
    }

    /// fmi2DeSerializeFMUstate: into a new state if `*slot` is NULL, else into the given one
    /// (which must be ours). Refused bytes leave `*slot` and the state it names untouched.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8], slot: &mut FmuStateHandle) -> CallResult {
        self.log_call(format_args!(
            "{}(size = {}, *FMUstate = {:p})",
            B::NAMES.deserialize_fmu_state,
            bytes.len(),
            *slot
        ));
        if !slot.is_null() {
            self.stored_state(*slot)?;
        }
        let run: RunState<M> = read_envelope(M::MODEL_IDENTIFIER, M::STATE_VERSION, bytes)
            .map_err(CallError::Envelope)?;
        run.check_restorable(B::STATES)
            .map_err(CallError::UnrestorableState)?;
        run.model
            .check_deserialized()
            .map_err(CallError::InconsistentModel)?;
        if let Some(name) = non_finite_real(&run.model) {
            return Err(CallError::InconsistentModel(format!(
                "variable {name} is not finite"
            )));
        }
        self.store(slot, run)?;
        Ok(Status::Ok)
    }
}

impl<M: FmuModel, B: Standard> Drop for Instance<M, B> {
    /// Freeing the instance (fmi2FreeInstance, fmi3FreeInstance) frees "all the allocated
    /// memory", FMU states the master did not free included.
    fn drop(&mut self) {
        self.magic = 0;
        for stored in self.stored_states.drain(..) {
            // SAFETY: every pointer in the list is a live box owned only by this instance.
            unsafe { free_stored_state(stored) };
        }
    }
}

/// # Safety
/// `stored` must come from `Box::leak` in [`Instance::store`] and have no other owner.
unsafe fn free_stored_state<M>(stored: NonNull<StoredState<M>>) {
    let mut boxed = unsafe { Box::from_raw(stored.as_ptr()) };
    boxed.magic = 0;
    drop(boxed);
}

/// The first Real variable of `model` whose value is not finite. fmi2SetReal refuses such
/// values, so only decoded bytes (edited, with the checksum recomputed) can carry one, and
/// fmi2GetReal must never hand one out.
fn non_finite_real<M: FmuModel>(model: &M) -> Option<&'static str> {
    M::variables()
        .iter()
        .find_map(|variable| match variable.kind {
            VariableKind::Real { get, .. } if !get.read(model).is_finite() => Some(variable.name),
            _ => None,
        })
}

/// `x.is_finite()` as one float compare, for the per-step checks: LLVM turns `is_finite`
/// combined with other compares into an integer class test several times as long.
#[inline]
fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// Writes one checked value: into its slot if it has one, else through its setter.
#[inline]
fn write_value<M: FmuModel, T: ScalarType>(
    model: &mut M,
    slot: usize,
    set: Option<Setter<M, T>>,
    value: T,
) {
    if let Some(cell) = T::slots_mut(model).get_mut(slot) {
        *cell = value;
    } else if let Some(set) = set {
        set.write(model, value);
    }
}

/// Why `vr` cannot be read as type `T`, which its accessor says it cannot.
#[cold]
#[inline(never)]
fn refused_read<M: FmuModel, B: Standard, T: ScalarType>(vr: u32) -> CallError {
    match Instance::<M, B>::variable(vr) {
        Ok(variable) => wrong_type::<M, T>(vr, variable),
        Err(error) => error,
    }
}

/// Why `vr` cannot be written in `state` (with `value`, if given), which its accessor says it
/// cannot: the declaration, consulted again, words the reason. The checks come in the order
/// the master's mistakes are best explained: the type, the state, then the value.
#[cold]
#[inline(never)]
fn refused_write<M: FmuModel, B: Standard, T: ScalarType>(
    vr: u32,
    state: State,
    value: Option<T>,
) -> CallError {
    let variable = match Instance::<M, B>::variable(vr) {
        Ok(variable) => variable,
        Err(error) => return error,
    };
    let Some(bounds) = T::bounds(&variable.kind) else {
        return wrong_type::<M, T>(vr, variable);
    };
    if let Err(why) = check_writable(variable, state) {
        return CallError::NotWritable {
            vr,
            name: variable.name,
            state: B::state_name(state),
            why,
            enter_initialization: B::NAMES.enter_initialization_mode,
        };
    }
    let why = value.and_then(|value| {
        value
            .check(bounds, M::enumeration_types())
            .err()
            .map(|why| (value, why))
    });
    match why {
        Some((value, why)) => CallError::BadValue {
            vr,
            name: variable.name,
            value: value.scalar(),
            why,
        },
        // The accessor and the declaration disagree, which `Accessors::new` rules out; still
        // a refusal, never a write.
        None => CallError::NotWritable {
            vr,
            name: variable.name,
            state: B::state_name(state),
            why: WriteRefusal::NotTunable,
            enter_initialization: B::NAMES.enter_initialization_mode,
        },
    }
}

#[cold]
fn wrong_type<M, T: ScalarType>(vr: u32, variable: &'static Variable<M>) -> CallError {
    CallError::WrongType {
        vr,
        name: variable.name,
        actual: type_name(&variable.kind),
        expected: T::NAME,
    }
}

/// `name = value, ...` of a get or set, for the logCalls line.
struct ValueList<'a, M, T: ScalarType> {
    vrs: &'a [u32],
    values: &'a [T::C],
    model: PhantomData<fn() -> M>,
}

impl<'a, M, T: ScalarType> ValueList<'a, M, T> {
    fn new(vrs: &'a [u32], values: &'a [T::C]) -> Self {
        ValueList {
            vrs,
            values,
            model: PhantomData,
        }
    }
}

impl<M: FmuModel, T: ScalarType> fmt::Display for ValueList<'_, M, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (&vr, &value)) in self.vrs.iter().zip(self.values).enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            let name = Self::name(vr);
            write!(f, "{name} = {}", T::from_c(value))?;
        }
        Ok(())
    }
}

impl<M: FmuModel, T: ScalarType> ValueList<'_, M, T> {
    fn name(vr: u32) -> &'static str {
        usize::try_from(vr)
            .ok()
            .and_then(|index| M::variables().get(index))
            .map_or("?", |variable| variable.name)
    }
}
