//! The generic FMI Co-Simulation layer, written once for any [`FmuModel`]: the model trait,
//! the variable table and its accessors, the instance and its state machine, FMU states and
//! their serialization, logging, composed models and the documentation page. What is
//! particular to one version of the standard (its C functions, its modelDescription.xml, its
//! platform folders) is a backend beside it: [`fmi2`] for FMI 2.0, [`fmi3`] for FMI 3.0. What
//! both modelDescription writers share (the rules a declaration must follow, the elements both
//! schemas write alike, the fingerprint behind the GUID and the instantiation token) is
//! [`description`]; [`shapes`] is how one scalar table becomes FMI 3.0's arrays.
//!
//! A model adapter (see `crate::fmus`) declares its variables once as a table of
//! [`Variable`]s; the modelDescription.xml, the value references and the getters and setters
//! all come from that table. [`fmi2::abi`] holds every FMI 2.0 function, generic over the
//! model, and [`export_fmi2!`](crate::export_fmi2) exports them under their C names.
//!
//! Not yet neutral (the next step of the split, issue 19): the instance, its logger and its
//! state table still speak the FMI 2.0 types of [`fmi2::types`] (fmi2Status, the callback
//! functions, `Fmi2Function`), and the page reads the causality names of the FMI 2.0 schema.
//!
//! Status semantics, in short (details in `abi` and `instance`):
//! - a refused call (illegal call sequence, bad argument, value or variable) returns
//!   fmi2Error, logs why and changes nothing: the instance stays usable;
//! - a failing model computation (`initialize`) returns fmi2Error and enters the Error state;
//! - a discarded step returns fmi2Discard and enters StepFailed;
//! - a panic returns fmi2Fatal and enters Fatal, where only fmi2FreeInstance works.

mod accessors;
mod call_error;
pub mod compose;
pub mod description;
mod documentation;
pub mod fmi2;
pub mod fmi3;
mod fmu_state;
mod instance;
mod logging;
mod model;
mod number;
mod set_plan;
pub mod shapes;
mod state_machine;
mod state_serialization;
pub mod units;
mod variable_access;
mod variables;

pub use documentation::documentation_html;

pub use logging::{LogCategory, LOG_CATEGORIES};
pub use model::{
    DefaultExperiment, EnumerationType, FmuModel, ParameterRule, StepLog, StepOutcome,
};
pub use state_machine::{Fmi2Function, State, StateMask};
pub use state_serialization::fnv1a64;
pub use variable_access::{check_value, DeclaredRange, ValueRefusal};
pub use variables::{Causality, Getter, Initial, Setter, Variability, Variable, VariableKind};
