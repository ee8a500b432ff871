//! The FMI 2.0 Co-Simulation state table (standard §4.2.4) as data: for every function that
//! takes an instance, the set of states in which the standard allows it, and the names FMI 2.0
//! gives the states.
//!
//! The table follows the standard's, with two decisions of ours:
//! - `stepInProgress` does not exist: steps never run asynchronously
//!   (`canRunAsynchronuously="false"`), so fmi2CancelStep is never allowed.
//! - `Fatal` allows fmi2FreeInstance. The standard says nothing may be called after
//!   fmi2Fatal; freeing the instance cannot make matters worse, while leaking it would.

use crate::fmi::standard::{CallFunction, Names, Standard};
use crate::fmi::state_machine::{State, StateMask};

use State::*;

/// Every state FMI 2.0 has but Fatal: where an instance still works at all.
const ALIVE: StateMask = StateMask::of(&[
    Instantiated,
    InitializationMode,
    Stepping,
    StepDiscarded,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values can be read: once initialization has started.
const READABLE: StateMask = StateMask::of(&[
    InitializationMode,
    Stepping,
    StepDiscarded,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values can be written (which variables, `variable_access` decides).
const WRITABLE: StateMask = StateMask::of(&[Instantiated, InitializationMode, Stepping]);
/// Where the fmi2GetXXXStatus functions are allowed (stepInProgress aside).
const STATUS: StateMask = StateMask::of(&[Stepping, StepDiscarded, Terminated]);
/// Every FMI 2.0 state.
const FMI2_STATES: StateMask = ALIVE.with(Fatal);

/// FMI 2.0, as the instance sees it.
pub enum Fmi2 {}

impl Standard for Fmi2 {
    type Function = Fmi2Function;
    type InstanceData = ();
    const TAG: u64 = 0;
    const STATES: StateMask = FMI2_STATES;
    const NAMES: Names = Names {
        instantiate: "fmi2Instantiate",
        free_instance: "fmi2FreeInstance",
        set_debug_logging: "fmi2SetDebugLogging",
        setup_experiment: "fmi2SetupExperiment",
        enter_initialization_mode: "fmi2EnterInitializationMode",
        exit_initialization_mode: "fmi2ExitInitializationMode",
        terminate: "fmi2Terminate",
        reset: "fmi2Reset",
        do_step: "fmi2DoStep",
        get_fmu_state: "fmi2GetFMUstate",
        set_fmu_state: "fmi2SetFMUstate",
        free_fmu_state: "fmi2FreeFMUstate",
        serialized_fmu_state_size: "fmi2SerializedFMUstateSize",
        serialize_fmu_state: "fmi2SerializeFMUstate",
        deserialize_fmu_state: "fmi2DeSerializeFMUstate",
    };

    fn state_name(state: State) -> &'static str {
        match state {
            Instantiated => "Instantiated",
            InitializationMode => "InitializationMode",
            Stepping => "StepComplete",
            StepDiscarded => "StepFailed",
            StepCanceled => "StepCanceled",
            Terminated => "Terminated",
            Error => "Error",
            Fatal => "Fatal",
            // Not an FMI 2.0 state; never entered by an FMI 2.0 instance.
            EventMode => "EventMode",
        }
    }
}

impl CallFunction for Fmi2Function {
    fn name(self) -> &'static str {
        Fmi2Function::name(self)
    }

    #[inline]
    fn allowed_states(self) -> StateMask {
        Fmi2Function::allowed_states(self)
    }

    fn hint(self) -> &'static str {
        Fmi2Function::hint(self)
    }
}

/// The FMI functions that take an instance. (fmi2GetTypesPlatform and fmi2GetVersion take
/// none and are allowed at any time.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi2Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Fmi2Function {
    pub const ALL: [Fmi2Function; 31] = [
        Fmi2Function::SetDebugLogging,
        Fmi2Function::FreeInstance,
        Fmi2Function::SetupExperiment,
        Fmi2Function::EnterInitializationMode,
        Fmi2Function::ExitInitializationMode,
        Fmi2Function::Terminate,
        Fmi2Function::Reset,
        Fmi2Function::GetReal,
        Fmi2Function::GetInteger,
        Fmi2Function::GetBoolean,
        Fmi2Function::GetString,
        Fmi2Function::SetReal,
        Fmi2Function::SetInteger,
        Fmi2Function::SetBoolean,
        Fmi2Function::SetString,
        Fmi2Function::GetFmuState,
        Fmi2Function::SetFmuState,
        Fmi2Function::FreeFmuState,
        Fmi2Function::SerializedFmuStateSize,
        Fmi2Function::SerializeFmuState,
        Fmi2Function::DeSerializeFmuState,
        Fmi2Function::GetDirectionalDerivative,
        Fmi2Function::SetRealInputDerivatives,
        Fmi2Function::GetRealOutputDerivatives,
        Fmi2Function::DoStep,
        Fmi2Function::CancelStep,
        Fmi2Function::GetStatus,
        Fmi2Function::GetRealStatus,
        Fmi2Function::GetIntegerStatus,
        Fmi2Function::GetBooleanStatus,
        Fmi2Function::GetStringStatus,
    ];

    /// The C name, used in every message about the call.
    pub const fn name(self) -> &'static str {
        use Fmi2Function as F;
        match self {
            F::SetDebugLogging => "fmi2SetDebugLogging",
            F::FreeInstance => "fmi2FreeInstance",
            F::SetupExperiment => "fmi2SetupExperiment",
            F::EnterInitializationMode => "fmi2EnterInitializationMode",
            F::ExitInitializationMode => "fmi2ExitInitializationMode",
            F::Terminate => "fmi2Terminate",
            F::Reset => "fmi2Reset",
            F::GetReal => "fmi2GetReal",
            F::GetInteger => "fmi2GetInteger",
            F::GetBoolean => "fmi2GetBoolean",
            F::GetString => "fmi2GetString",
            F::SetReal => "fmi2SetReal",
            F::SetInteger => "fmi2SetInteger",
            F::SetBoolean => "fmi2SetBoolean",
            F::SetString => "fmi2SetString",
            F::GetFmuState => "fmi2GetFMUstate",
            F::SetFmuState => "fmi2SetFMUstate",
            F::FreeFmuState => "fmi2FreeFMUstate",
            F::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            F::SerializeFmuState => "fmi2SerializeFMUstate",
            F::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            F::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            F::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            F::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            F::DoStep => "fmi2DoStep",
            F::CancelStep => "fmi2CancelStep",
            F::GetStatus => "fmi2GetStatus",
            F::GetRealStatus => "fmi2GetRealStatus",
            F::GetIntegerStatus => "fmi2GetIntegerStatus",
            F::GetBooleanStatus => "fmi2GetBooleanStatus",
            F::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the function may be called.
    #[inline]
    pub const fn allowed_states(self) -> StateMask {
        use Fmi2Function as F;
        match self {
            F::SetDebugLogging => ALIVE,
            F::FreeInstance => FMI2_STATES,
            F::SetupExperiment | F::EnterInitializationMode => StateMask::of(&[Instantiated]),
            F::ExitInitializationMode => StateMask::of(&[InitializationMode]),
            F::Terminate => StateMask::of(&[Stepping, StepDiscarded]),
            F::Reset => ALIVE,
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => READABLE,
            F::SetReal | F::SetInteger | F::SetBoolean | F::SetString => WRITABLE,
            F::GetFmuState
            | F::SetFmuState
            | F::FreeFmuState
            | F::SerializedFmuStateSize
            | F::SerializeFmuState
            | F::DeSerializeFmuState => ALIVE,
            F::GetDirectionalDerivative => READABLE,
            F::SetRealInputDerivatives => WRITABLE,
            F::GetRealOutputDerivatives => {
                StateMask::of(&[Stepping, StepDiscarded, StepCanceled, Terminated, Error])
            }
            F::DoStep => StateMask::of(&[Stepping]),
            // Only in stepInProgress, which synchronous steps never enter.
            F::CancelStep => StateMask::NONE,
            F::GetStatus
            | F::GetRealStatus
            | F::GetIntegerStatus
            | F::GetBooleanStatus
            | F::GetStringStatus => STATUS,
        }
    }

    /// Inlined: with the function a constant at the call site, this is one bit test.
    #[inline]
    pub const fn is_allowed_in(self, state: State) -> bool {
        self.allowed_states().contains(state)
    }

    /// Why the call can never be allowed here, appended to the "illegal call sequence" message.
    pub fn hint(self) -> &'static str {
        match self {
            Fmi2Function::CancelStep => {
                ": there is never a step to cancel, steps run synchronously \
                 (canRunAsynchronuously=\"false\")"
            }
            _ => "",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_allows_only_freeing_the_instance() {
        for function in Fmi2Function::ALL {
            assert_eq!(
                function.is_allowed_in(Fatal),
                function == Fmi2Function::FreeInstance,
                "{}",
                function.name()
            );
        }
    }

    #[test]
    fn error_state_allows_what_the_standard_lists() {
        // The Error column of the standard's Co-Simulation state table: reading (values,
        // derivatives), the FMU state functions (to restart from a stored state), fmi2Reset,
        // fmi2FreeInstance and fmi2SetDebugLogging.
        use Fmi2Function as F;
        let allowed = [
            F::SetDebugLogging,
            F::FreeInstance,
            F::Reset,
            F::GetReal,
            F::GetInteger,
            F::GetBoolean,
            F::GetString,
            F::GetFmuState,
            F::SetFmuState,
            F::FreeFmuState,
            F::SerializedFmuStateSize,
            F::SerializeFmuState,
            F::DeSerializeFmuState,
            F::GetDirectionalDerivative,
            F::GetRealOutputDerivatives,
        ];
        for function in F::ALL {
            assert_eq!(
                function.is_allowed_in(Error),
                allowed.contains(&function),
                "{}",
                function.name()
            );
        }
    }

    #[test]
    fn every_function_has_a_distinct_fmi2_name() {
        let mut names: Vec<&str> = Fmi2Function::ALL.iter().map(|f| f.name()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Fmi2Function::ALL.len());
    }

    #[test]
    fn no_function_is_allowed_in_event_mode() {
        // EventMode is FMI 3.0's; an FMI 2.0 instance never enters it.
        assert!(!FMI2_STATES.contains(EventMode));
        assert!(Fmi2Function::ALL
            .iter()
            .all(|f| !f.is_allowed_in(EventMode)));
    }
}
