//! The FMI 3.0 Co-Simulation state table (standard §4.2, §2.3.2) as data: for every function
//! that takes an instance, the set of states in which it may be called, and the names FMI 3.0
//! gives the states.
//!
//! Decisions of ours, as in FMI 2.0's table ([`crate::fmi::fmi2::functions`]):
//! - `ConfigurationMode` and `ReconfigurationMode` are never entered (no structural
//!   parameters), `IntermediateUpdateMode` never (no intermediate update callback calls, no
//!   early return), `ClockActivationMode` never (no clocks);
//! - `Fatal` allows fmi3FreeInstance, so a broken instance can still be freed;
//! - the functions that do not apply to these Co-Simulation FMUs (Model Exchange, Scheduled
//!   Execution, clocks, derivatives, configuration) are allowed wherever the instance is alive
//!   and then refused by their body with a logged reason ("this FMU is Co-Simulation only"),
//!   which tells the master more than "illegal call sequence" would;
//! - the Error state allows what it allows in FMI 2.0: reading values, the FMU state
//!   functions (to restart from a stored state), fmi3Reset, fmi3FreeInstance and
//!   fmi3SetDebugLogging.

use super::values::Fmi3Data;
use crate::fmi::standard::{CallFunction, Names, Standard};
use crate::fmi::state_machine::{State, StateMask};

use State::*;

/// Every FMI 3.0 state the instances enter but Fatal.
const ALIVE: StateMask = StateMask::of(&[
    Instantiated,
    InitializationMode,
    EventMode,
    Stepping,
    StepDiscarded,
    Terminated,
    Error,
]);
/// Every FMI 3.0 state the instances enter.
const FMI3_STATES: StateMask = ALIVE.with(Fatal);
/// Where values can be read: once initialization has started.
const READABLE: StateMask = StateMask::of(&[
    InitializationMode,
    EventMode,
    Stepping,
    StepDiscarded,
    Terminated,
    Error,
]);
/// Where values can be written (which variables, `variable_access` decides).
const WRITABLE: StateMask = StateMask::of(&[Instantiated, InitializationMode, EventMode, Stepping]);

/// FMI 3.0, as the instance sees it.
pub enum Fmi3 {}

impl Standard for Fmi3 {
    type Function = Fmi3Function;
    type InstanceData = Fmi3Data;
    const TAG: u64 = u64::from_le_bytes(*b"FMI3.0CS");
    const STATES: StateMask = FMI3_STATES;
    const NAMES: Names = Names {
        instantiate: "fmi3InstantiateCoSimulation",
        free_instance: "fmi3FreeInstance",
        set_debug_logging: "fmi3SetDebugLogging",
        setup_experiment: "fmi3EnterInitializationMode",
        enter_initialization_mode: "fmi3EnterInitializationMode",
        exit_initialization_mode: "fmi3ExitInitializationMode",
        terminate: "fmi3Terminate",
        reset: "fmi3Reset",
        do_step: "fmi3DoStep",
        get_fmu_state: "fmi3GetFMUState",
        set_fmu_state: "fmi3SetFMUState",
        free_fmu_state: "fmi3FreeFMUState",
        serialized_fmu_state_size: "fmi3SerializedFMUStateSize",
        serialize_fmu_state: "fmi3SerializeFMUState",
        deserialize_fmu_state: "fmi3DeserializeFMUState",
    };

    fn state_name(state: State) -> &'static str {
        match state {
            Instantiated => "Instantiated",
            InitializationMode => "InitializationMode",
            EventMode => "EventMode",
            Stepping => "StepMode",
            StepDiscarded => "StepDiscarded",
            Terminated => "Terminated",
            Error => "Error",
            Fatal => "Fatal",
            // FMI 2.0's; never entered by an FMI 3.0 instance.
            StepCanceled => "StepCanceled",
        }
    }
}

/// The FMI 3.0 functions that take an instance (fmi3GetVersion and the three
/// fmi3InstantiateXXX take none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Function {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

impl Fmi3Function {
    pub const ALL: [Fmi3Function; 71] = [
        Fmi3Function::SetDebugLogging,
        Fmi3Function::FreeInstance,
        Fmi3Function::EnterInitializationMode,
        Fmi3Function::ExitInitializationMode,
        Fmi3Function::EnterEventMode,
        Fmi3Function::Terminate,
        Fmi3Function::Reset,
        Fmi3Function::GetFloat32,
        Fmi3Function::GetFloat64,
        Fmi3Function::GetInt8,
        Fmi3Function::GetUInt8,
        Fmi3Function::GetInt16,
        Fmi3Function::GetUInt16,
        Fmi3Function::GetInt32,
        Fmi3Function::GetUInt32,
        Fmi3Function::GetInt64,
        Fmi3Function::GetUInt64,
        Fmi3Function::GetBoolean,
        Fmi3Function::GetString,
        Fmi3Function::GetBinary,
        Fmi3Function::GetClock,
        Fmi3Function::SetFloat32,
        Fmi3Function::SetFloat64,
        Fmi3Function::SetInt8,
        Fmi3Function::SetUInt8,
        Fmi3Function::SetInt16,
        Fmi3Function::SetUInt16,
        Fmi3Function::SetInt32,
        Fmi3Function::SetUInt32,
        Fmi3Function::SetInt64,
        Fmi3Function::SetUInt64,
        Fmi3Function::SetBoolean,
        Fmi3Function::SetString,
        Fmi3Function::SetBinary,
        Fmi3Function::SetClock,
        Fmi3Function::GetNumberOfVariableDependencies,
        Fmi3Function::GetVariableDependencies,
        Fmi3Function::GetFmuState,
        Fmi3Function::SetFmuState,
        Fmi3Function::FreeFmuState,
        Fmi3Function::SerializedFmuStateSize,
        Fmi3Function::SerializeFmuState,
        Fmi3Function::DeserializeFmuState,
        Fmi3Function::GetDirectionalDerivative,
        Fmi3Function::GetAdjointDerivative,
        Fmi3Function::EnterConfigurationMode,
        Fmi3Function::ExitConfigurationMode,
        Fmi3Function::GetIntervalDecimal,
        Fmi3Function::GetIntervalFraction,
        Fmi3Function::GetShiftDecimal,
        Fmi3Function::GetShiftFraction,
        Fmi3Function::SetIntervalDecimal,
        Fmi3Function::SetIntervalFraction,
        Fmi3Function::SetShiftDecimal,
        Fmi3Function::SetShiftFraction,
        Fmi3Function::EvaluateDiscreteStates,
        Fmi3Function::UpdateDiscreteStates,
        Fmi3Function::EnterContinuousTimeMode,
        Fmi3Function::CompletedIntegratorStep,
        Fmi3Function::SetTime,
        Fmi3Function::SetContinuousStates,
        Fmi3Function::GetContinuousStateDerivatives,
        Fmi3Function::GetEventIndicators,
        Fmi3Function::GetContinuousStates,
        Fmi3Function::GetNominalsOfContinuousStates,
        Fmi3Function::GetNumberOfEventIndicators,
        Fmi3Function::GetNumberOfContinuousStates,
        Fmi3Function::EnterStepMode,
        Fmi3Function::GetOutputDerivatives,
        Fmi3Function::DoStep,
        Fmi3Function::ActivateModelPartition,
    ];

    /// The C name, used in every message about the call.
    pub const fn name(self) -> &'static str {
        use Fmi3Function as F;
        match self {
            F::SetDebugLogging => "fmi3SetDebugLogging",
            F::FreeInstance => "fmi3FreeInstance",
            F::EnterInitializationMode => "fmi3EnterInitializationMode",
            F::ExitInitializationMode => "fmi3ExitInitializationMode",
            F::EnterEventMode => "fmi3EnterEventMode",
            F::Terminate => "fmi3Terminate",
            F::Reset => "fmi3Reset",
            F::GetFloat32 => "fmi3GetFloat32",
            F::GetFloat64 => "fmi3GetFloat64",
            F::GetInt8 => "fmi3GetInt8",
            F::GetUInt8 => "fmi3GetUInt8",
            F::GetInt16 => "fmi3GetInt16",
            F::GetUInt16 => "fmi3GetUInt16",
            F::GetInt32 => "fmi3GetInt32",
            F::GetUInt32 => "fmi3GetUInt32",
            F::GetInt64 => "fmi3GetInt64",
            F::GetUInt64 => "fmi3GetUInt64",
            F::GetBoolean => "fmi3GetBoolean",
            F::GetString => "fmi3GetString",
            F::GetBinary => "fmi3GetBinary",
            F::GetClock => "fmi3GetClock",
            F::SetFloat32 => "fmi3SetFloat32",
            F::SetFloat64 => "fmi3SetFloat64",
            F::SetInt8 => "fmi3SetInt8",
            F::SetUInt8 => "fmi3SetUInt8",
            F::SetInt16 => "fmi3SetInt16",
            F::SetUInt16 => "fmi3SetUInt16",
            F::SetInt32 => "fmi3SetInt32",
            F::SetUInt32 => "fmi3SetUInt32",
            F::SetInt64 => "fmi3SetInt64",
            F::SetUInt64 => "fmi3SetUInt64",
            F::SetBoolean => "fmi3SetBoolean",
            F::SetString => "fmi3SetString",
            F::SetBinary => "fmi3SetBinary",
            F::SetClock => "fmi3SetClock",
            F::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            F::GetVariableDependencies => "fmi3GetVariableDependencies",
            F::GetFmuState => "fmi3GetFMUState",
            F::SetFmuState => "fmi3SetFMUState",
            F::FreeFmuState => "fmi3FreeFMUState",
            F::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            F::SerializeFmuState => "fmi3SerializeFMUState",
            F::DeserializeFmuState => "fmi3DeserializeFMUState",
            F::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            F::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            F::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            F::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            F::GetIntervalDecimal => "fmi3GetIntervalDecimal",
            F::GetIntervalFraction => "fmi3GetIntervalFraction",
            F::GetShiftDecimal => "fmi3GetShiftDecimal",
            F::GetShiftFraction => "fmi3GetShiftFraction",
            F::SetIntervalDecimal => "fmi3SetIntervalDecimal",
            F::SetIntervalFraction => "fmi3SetIntervalFraction",
            F::SetShiftDecimal => "fmi3SetShiftDecimal",
            F::SetShiftFraction => "fmi3SetShiftFraction",
            F::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            F::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            F::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            F::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            F::SetTime => "fmi3SetTime",
            F::SetContinuousStates => "fmi3SetContinuousStates",
            F::GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            F::GetEventIndicators => "fmi3GetEventIndicators",
            F::GetContinuousStates => "fmi3GetContinuousStates",
            F::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            F::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            F::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            F::EnterStepMode => "fmi3EnterStepMode",
            F::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            F::DoStep => "fmi3DoStep",
            F::ActivateModelPartition => "fmi3ActivateModelPartition",
        }
    }

    /// The states in which the function may be called.
    #[inline]
    pub const fn allowed_states(self) -> StateMask {
        use Fmi3Function as F;
        match self {
            F::FreeInstance => FMI3_STATES,
            F::SetDebugLogging | F::Reset => ALIVE,
            F::EnterInitializationMode => StateMask::of(&[Instantiated]),
            F::ExitInitializationMode => StateMask::of(&[InitializationMode]),
            // Only with eventModeUsed, which the body checks.
            F::EnterEventMode => StateMask::of(&[Stepping]),
            F::UpdateDiscreteStates | F::EnterStepMode => StateMask::of(&[EventMode]),
            F::Terminate => StateMask::of(&[EventMode, Stepping, StepDiscarded]),
            F::DoStep => StateMask::of(&[Stepping]),
            F::GetFloat32
            | F::GetFloat64
            | F::GetInt8
            | F::GetUInt8
            | F::GetInt16
            | F::GetUInt16
            | F::GetInt32
            | F::GetUInt32
            | F::GetInt64
            | F::GetUInt64
            | F::GetBoolean
            | F::GetString
            | F::GetBinary
            | F::GetClock => READABLE,
            F::SetFloat32
            | F::SetFloat64
            | F::SetInt8
            | F::SetUInt8
            | F::SetInt16
            | F::SetUInt16
            | F::SetInt32
            | F::SetUInt32
            | F::SetInt64
            | F::SetUInt64
            | F::SetBoolean
            | F::SetString
            | F::SetBinary
            | F::SetClock => WRITABLE,
            F::GetFmuState
            | F::SetFmuState
            | F::FreeFmuState
            | F::SerializedFmuStateSize
            | F::SerializeFmuState
            | F::DeserializeFmuState => ALIVE,
            // Not provided by these FMUs: allowed while alive, refused by the body with the
            // reason.
            F::GetNumberOfVariableDependencies
            | F::GetVariableDependencies
            | F::GetDirectionalDerivative
            | F::GetAdjointDerivative
            | F::EnterConfigurationMode
            | F::ExitConfigurationMode
            | F::GetIntervalDecimal
            | F::GetIntervalFraction
            | F::GetShiftDecimal
            | F::GetShiftFraction
            | F::SetIntervalDecimal
            | F::SetIntervalFraction
            | F::SetShiftDecimal
            | F::SetShiftFraction
            | F::EvaluateDiscreteStates
            | F::EnterContinuousTimeMode
            | F::CompletedIntegratorStep
            | F::SetTime
            | F::SetContinuousStates
            | F::GetContinuousStateDerivatives
            | F::GetEventIndicators
            | F::GetContinuousStates
            | F::GetNominalsOfContinuousStates
            | F::GetNumberOfEventIndicators
            | F::GetNumberOfContinuousStates
            | F::GetOutputDerivatives
            | F::ActivateModelPartition => ALIVE,
        }
    }

    /// Inlined: with the function a constant at the call site, this is one bit test.
    #[inline]
    pub const fn is_allowed_in(self, state: State) -> bool {
        self.allowed_states().contains(state)
    }
}

impl CallFunction for Fmi3Function {
    fn name(self) -> &'static str {
        Fmi3Function::name(self)
    }

    #[inline]
    fn allowed_states(self) -> StateMask {
        Fmi3Function::allowed_states(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_allows_only_freeing_the_instance() {
        for function in Fmi3Function::ALL {
            assert_eq!(
                function.is_allowed_in(Fatal),
                function == Fmi3Function::FreeInstance,
                "{}",
                function.name()
            );
        }
    }

    #[test]
    fn every_function_has_a_distinct_fmi3_name() {
        let mut names: Vec<&str> = Fmi3Function::ALL.iter().map(|f| f.name()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi3")));
        names.sort_unstable();
        names.dedup();
        // The 75 functions of fmi3Functions.h but fmi3GetVersion and the three
        // fmi3InstantiateXXX.
        assert_eq!(names.len(), 71);
    }

    #[test]
    fn fmi2_only_states_are_never_allowed() {
        assert!(!FMI3_STATES.contains(StepCanceled));
        assert!(Fmi3Function::ALL
            .iter()
            .all(|f| !f.is_allowed_in(StepCanceled)));
    }

    #[test]
    fn steps_only_in_step_mode() {
        for state in State::ALL {
            assert_eq!(Fmi3Function::DoStep.is_allowed_in(state), state == Stepping);
        }
    }
}
