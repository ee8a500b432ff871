//! What FMI 3.0 Co-Simulation adds to the neutral instance's life cycle: the experiment set at
//! fmi3EnterInitializationMode, Event Mode for masters that ask for it (`eventModeUsed`), and
//! fmi3DoStep's output arguments.

use super::functions::Fmi3;
use crate::fmi::call_error::CallError;
use crate::fmi::instance::{CallResult, Instance};
use crate::fmi::state_machine::State;
use crate::fmi::status::Status;
use crate::fmi::FmuModel;

/// What fmi3DoStep reports beside its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The models raise no events.
    pub event_handling_needed: bool,
    /// The models can always go on (a discarded step can be retried from a stored state).
    pub terminate_simulation: bool,
    /// Steps never return early.
    pub early_return: bool,
    /// The end of the last completed step: `t + h` after a completed step, `t` after a
    /// discarded or refused one.
    pub last_successful_time: f64,
}

/// What fmi3UpdateDiscreteStates reports: nothing ever changes, no event is ahead.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct DiscreteStatesReport {
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time_defined: bool,
}

impl<M: FmuModel> Instance<M, Fmi3> {
    /// fmi3EnterInitializationMode: the experiment (fmi2SetupExperiment's arguments) and the
    /// mode change in one call, one logCalls line.
    pub fn enter_initialization_mode_with(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        self.log_call(format_args!(
            "fmi3EnterInitializationMode(tolerance = {tolerance:?}, startTime = {start_time}, \
             stopTime = {stop_time:?})"
        ));
        self.set_experiment(start_time, stop_time)?;
        self.enter_initialization()
    }

    /// fmi3ExitInitializationMode: initializes the model, then Step Mode, or Event Mode where
    /// the master instantiated with `eventModeUsed`.
    pub fn exit_initialization_mode_fmi3(&mut self) -> CallResult {
        let status = self.exit_initialization_mode()?;
        if self.data.event_mode_used {
            self.run.state = State::EventMode;
        }
        Ok(status)
    }

    /// fmi3EnterEventMode: only for masters that asked for Event Mode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.log_call(format_args!("fmi3EnterEventMode()"));
        if !self.data.event_mode_used {
            return Err(CallError::EventModeNotUsed);
        }
        self.run.state = State::EventMode;
        Ok(Status::Ok)
    }

    /// fmi3UpdateDiscreteStates: the models have no discrete states that events change.
    pub fn update_discrete_states(&mut self) -> Result<DiscreteStatesReport, CallError> {
        self.log_call(format_args!("fmi3UpdateDiscreteStates()"));
        Ok(DiscreteStatesReport::default())
    }

    /// fmi3EnterStepMode: from Event Mode back to stepping.
    pub fn enter_step_mode(&mut self) -> CallResult {
        self.log_call(format_args!("fmi3EnterStepMode()"));
        self.run.state = State::Stepping;
        Ok(Status::Ok)
    }

    /// fmi3DoStep: the neutral step, and what FMI 3.0 reports beside the status, truthfully
    /// for every outcome (a refused step reports the unchanged time).
    #[inline(always)]
    pub fn do_step_fmi3(&mut self, t: f64, h: f64, report: &mut StepReport) -> CallResult {
        let result = self.do_step(t, h);
        *report = StepReport {
            event_handling_needed: false,
            terminate_simulation: false,
            early_return: false,
            last_successful_time: self.run.time,
        };
        result
    }
}

impl<M: FmuModel> Instance<M, Fmi3> {
    /// The functions of interface types and features these FMUs do not have (Model Exchange,
    /// Scheduled Execution, clocks): `why` says which.
    pub fn not_this_interface(
        &self,
        function: super::functions::Fmi3Function,
        why: &'static str,
    ) -> CallResult {
        self.log_call(format_args!("{}()", function.name()));
        Err(CallError::NotThisInterface(why))
    }
}
