//! The FMI 2.0 Co-Simulation state machine (standard §4.2.4) as data: the states an instance
//! can be in, and for every function the set of states in which the standard allows it.
//!
//! The table follows the standard's, with two decisions of ours:
//! - `stepInProgress` does not exist: steps never run asynchronously
//!   (`canRunAsynchronuously="false"`), so fmi2CancelStep is never allowed.
//! - `Fatal` allows fmi2FreeInstance. The standard says nothing may be called after
//!   fmi2Fatal; freeing the instance cannot make matters worse, while leaking it would.

use serde::{Deserialize, Serialize};

/// The state of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// The last fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// Only reachable through an asynchronous step being canceled, so never entered here;
    /// kept so the table reads like the standard's.
    StepCanceled,
    Terminated,
    /// A model computation failed (fmi2Error); see the standard's list of what is allowed.
    Error,
    /// A panic was caught; only fmi2FreeInstance is left.
    Fatal,
}

impl State {
    pub const ALL: [State; 8] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateMask(u16);

impl StateMask {
    pub const NONE: StateMask = StateMask(0);

    pub const fn of(states: &[State]) -> StateMask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        StateMask(bits)
    }

    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }

    /// This set and `state`.
    pub const fn with(self, state: State) -> StateMask {
        StateMask(self.0 | state.bit())
    }
}

use State::*;

/// Every state but Fatal: where an instance still works at all.
const ALIVE: StateMask = StateMask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values can be read: once initialization has started.
const READABLE: StateMask = StateMask::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values can be written (which variables, `variable_access` decides).
const WRITABLE: StateMask = StateMask::of(&[Instantiated, InitializationMode, StepComplete]);
/// Where the fmi2GetXXXStatus functions are allowed (stepInProgress aside).
const STATUS: StateMask = StateMask::of(&[StepComplete, StepFailed, Terminated]);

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
            F::FreeInstance => StateMask::of(&State::ALL),
            F::SetupExperiment | F::EnterInitializationMode => StateMask::of(&[Instantiated]),
            F::ExitInitializationMode => StateMask::of(&[InitializationMode]),
            F::Terminate => StateMask::of(&[StepComplete, StepFailed]),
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
                StateMask::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            F::DoStep => StateMask::of(&[StepComplete]),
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
    fn masks_distinguish_every_state() {
        let mask = StateMask::of(&[StepComplete, Terminated]);
        for state in State::ALL {
            assert_eq!(
                mask.contains(state),
                matches!(state, StepComplete | Terminated)
            );
        }
        assert!(State::ALL.iter().all(|&s| !StateMask::NONE.contains(s)));
    }
}
