//! Why a call was refused or failed: one value per reason, turned into the logged message
//! (prefixed with the function's name) only when the message is actually sent.

use std::fmt;

use super::state_serialization::EnvelopeError;
use super::variable_access::{ValueRefusal, WriteRefusal};

/// A scalar as the master passed it, for messages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScalarValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    /// An FMI 3.0 Int64 (the values of Enumerations).
    Int64(i64),
}

impl fmt::Display for ScalarValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScalarValue::Real(value) => write!(f, "{value}"),
            ScalarValue::Integer(value) => write!(f, "{value}"),
            ScalarValue::Boolean(value) => write!(f, "{value}"),
            ScalarValue::Int64(value) => write!(f, "{value}"),
        }
    }
}

#[derive(Debug, PartialEq)]
pub enum CallError {
    NullArgument(&'static str),
    MisalignedArgument(&'static str),
    ArgumentTooLong {
        name: &'static str,
        len: usize,
    },
    UnknownValueReference(u32),
    WrongType {
        vr: u32,
        name: &'static str,
        actual: &'static str,
        expected: &'static str,
    },
    NotWritable {
        vr: u32,
        name: &'static str,
        /// The state, as the standard names it.
        state: &'static str,
        why: WriteRefusal,
        /// The standard's name of the function that ends the time for approximate values
        /// (fmi2EnterInitializationMode, fmi3EnterInitializationMode).
        enter_initialization: &'static str,
    },
    /// FMI 3.0: a value reference of an array's element other than its first; arrays are
    /// addressed by their own value reference only.
    InsideArray {
        vr: u32,
        array: &'static str,
        array_vr: u32,
        len: u32,
    },
    /// FMI 3.0: `nValues` differs from the number of values the value references hold.
    ValueCount {
        given: usize,
        expected: usize,
    },
    BadValue {
        vr: u32,
        name: &'static str,
        value: ScalarValue,
        why: ValueRefusal,
    },
    /// A number argument outside what the function accepts.
    BadNumber {
        argument: &'static str,
        value: f64,
        requirement: &'static str,
    },
    CommunicationPointMismatch {
        given: f64,
        expected: f64,
    },
    PastStopTime {
        end: f64,
        stop: f64,
        /// The function that set the stop time.
        set_by: &'static str,
    },
    UnknownLogCategory(String),
    UnknownStatusKind(i32),
    WrongStatusType {
        kind: &'static str,
        function_type: &'static str,
    },
    /// A capability the FMU declares false; the text names the XML attribute.
    NotProvided(&'static str),
    ForeignFmuState(usize),
    Envelope(EnvelopeError),
    /// The serialization buffer is too small; `size_function` gives the size needed.
    BufferTooSmall {
        needed: usize,
        got: usize,
        size_function: &'static str,
    },
    UnrestorableState(&'static str),
    /// The model refused the decoded state (`FmuModel::check_deserialized`).
    InconsistentModel(String),
    /// The model cannot run the FMU state with this instance's constants (its resources,
    /// [`crate::fmi::FmuModel::keep_instance_constants`]).
    InstanceConstants(String),
    InitializationFailed(String),
    TunableParametersRejected(String),
    /// The model cannot take a step this long; nothing was computed.
    StepTooLong(String),
    /// FMI 3.0: fmi3EnterEventMode on an instance created with `eventModeUsed = false`.
    EventModeNotUsed,
    /// FMI 3.0: a function this FMU's interface type does not have; the text says which.
    NotThisInterface(&'static str),
}

impl fmt::Display for CallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CallError::NullArgument(name) => write!(f, "argument {name} is NULL"),
            CallError::MisalignedArgument(name) => {
                write!(f, "argument {name} is not aligned for its type")
            }
            CallError::ArgumentTooLong { name, len } => {
                write!(f, "argument {name} cannot hold {len} elements")
            }
            CallError::UnknownValueReference(vr) => {
                write!(f, "there is no variable with value reference {vr}")
            }
            CallError::WrongType {
                vr,
                name,
                actual,
                expected,
            } => write!(
                f,
                "variable {name} (value reference {vr}) is {} {actual}, not {} {expected}",
                article(actual),
                article(expected)
            ),
            CallError::NotWritable {
                vr,
                name,
                state,
                why,
                enter_initialization,
            } => {
                write!(
                    f,
                    "variable {name} (value reference {vr}) cannot be set in state {state}: "
                )?;
                match why {
                    WriteRefusal::ApproxInInitialization => write!(
                        f,
                        "its initial value is only a guess (initial=\"approx\"), which can be \
                         set before {enter_initialization} only"
                    ),
                    why => why.fmt(f),
                }
            }
            CallError::InsideArray {
                vr,
                array,
                array_vr,
                len,
            } => write!(
                f,
                "value reference {vr} is an element of the array {array} (value reference \
                 {array_vr}, {len} elements); FMI 3.0 addresses an array by its own value \
                 reference, with its {len} values consecutive in values[]"
            ),
            CallError::ValueCount { given, expected } => write!(
                f,
                "nValues = {given}, but the value references hold {expected} values (an array \
                 counts all its elements); nothing was changed"
            ),
            CallError::BadValue {
                vr,
                name,
                value,
                why,
            } => write!(
                f,
                "variable {name} (value reference {vr}) cannot be set to {value}: {why}"
            ),
            CallError::BadNumber {
                argument,
                value,
                requirement,
            } => {
                write!(
                    f,
                    "{argument} = {value} is refused: it must be {requirement}"
                )
            }
            CallError::CommunicationPointMismatch { given, expected } => write!(
                f,
                "currentCommunicationPoint = {given} does not match the FMU's time {expected} \
                 (the previous step ended there)"
            ),
            CallError::PastStopTime { end, stop, set_by } => write!(
                f,
                "the step would end at t = {end}, after the stopTime {stop} set by {set_by}"
            ),
            CallError::UnknownLogCategory(name) => {
                write!(f, "unknown log category {name:?}; this FMU logs ")?;
                let names: Vec<&str> = super::LOG_CATEGORIES.iter().map(|c| c.0).collect();
                f.write_str(&names.join(", "))
            }
            CallError::UnknownStatusKind(kind) => write!(f, "{kind} is not an fmi2StatusKind"),
            CallError::WrongStatusType {
                kind,
                function_type,
            } => {
                write!(f, "status kind {kind} is not of type {function_type}")
            }
            CallError::NotProvided(capability) => {
                write!(
                    f,
                    "this capability is not provided by the FMU ({capability})"
                )
            }
            CallError::ForeignFmuState(address) => write!(
                f,
                "FMUstate {address:#x} was not created by this instance, or was freed already"
            ),
            CallError::Envelope(error) => error.fmt(f),
            CallError::BufferTooSmall {
                needed,
                got,
                size_function,
            } => write!(
                f,
                "the buffer holds {got} bytes, the serialized state needs {needed} (see \
                 {size_function})"
            ),
            CallError::UnrestorableState(why) => {
                write!(f, "the serialized state cannot be restored: {why}")
            }
            CallError::InconsistentModel(message) => write!(
                f,
                "the serialized state cannot be restored: the model in it is inconsistent: \
                 {message}"
            ),
            CallError::InstanceConstants(message) => write!(
                f,
                "the FMU state cannot run with this instance's resources, the instance is kept \
                 as it was: {message}"
            ),
            CallError::InitializationFailed(message) => {
                write!(f, "the model could not be initialized: {message}")
            }
            CallError::TunableParametersRejected(message) => write!(
                f,
                "the new parameter values were rejected, the previous ones are kept: {message}"
            ),
            CallError::StepTooLong(message) => {
                write!(f, "communicationStepSize refused: {message}")
            }
            CallError::EventModeNotUsed => f.write_str(
                "the instance was created with eventModeUsed = false, so it never enters \
                 Event Mode (the models raise no events either way)",
            ),
            CallError::NotThisInterface(why) => f.write_str(why),
        }
    }
}

/// "a" or "an" before a type name (Real, Integer, Boolean, Enumeration, String).
fn article(type_name: &str) -> &'static str {
    if type_name.starts_with(['A', 'E', 'I', 'O', 'U']) {
        "an"
    } else {
        "a"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_variable_and_the_reason() {
        let error = CallError::WrongType {
            vr: 3,
            name: "x",
            actual: "Real",
            expected: "Integer",
        };
        assert_eq!(
            error.to_string(),
            "variable x (value reference 3) is a Real, not an Integer"
        );
        let error = CallError::BadValue {
            vr: 1,
            name: "k",
            value: ScalarValue::Real(f64::NAN),
            why: ValueRefusal::NotFinite,
        };
        assert_eq!(
            error.to_string(),
            "variable k (value reference 1) cannot be set to NaN: the value is not a finite number"
        );
        let error = CallError::UnknownLogCategory("logAll".into());
        assert!(error
            .to_string()
            .starts_with("unknown log category \"logAll\"; this FMU logs logEvents, "));
    }
}
