//! The generic FMI Co-Simulation layer, written once for any [`FmuModel`]: the model trait,
//! the variable table and its shapes, the accessors, the instance and its states, FMU states
//! and their serialization, logging, composed models and the documentation page. What is
//! particular to one version of the standard (its C functions and their state table, its
//! modelDescription.xml, its platform folders) is a backend beside it: [`fmi2`] for FMI 2.0,
//! [`fmi3`] for FMI 3.0. What both modelDescription writers share (the rules a declaration
//! must follow, the elements both schemas write alike, the fingerprint behind the GUID and the
//! instantiation token) is [`description`]; [`shapes`] is how one scalar table becomes FMI
//! 3.0's arrays.
//!
//! A model adapter (see `crate::fmus`) declares its variables once as a table of
//! [`Variable`]s; the modelDescription.xml, the value references and the getters and setters
//! of both standards all come from that table ([`shapes`] gives FMI 3.0's arrays).
//! [`fmi2::abi`] and [`fmi3::abi`] hold every function of each standard, generic over the
//! model, and [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3)
//! export them under their C names.
//!
//! The instance ([`instance`]) is generic over the [`standard::Standard`] driving it: it
//! returns a neutral [`Status`], logs through a neutral sink ([`logging::LogSink`], which each
//! backend implements over its callback), and names functions and states in that standard's
//! words. The states ([`State`]) are shared; each backend has its function enum and table of
//! allowed states.
//!
//! Not yet neutral: the documentation page reads the causality names of the FMI 2.0 schema.
//!
//! Status semantics, in short (details in `abi` and `instance`):
//! - a refused call (illegal call sequence, bad argument, value or variable) returns
//!   Error, logs why and changes nothing: the instance stays usable;
//! - a failing model computation (`initialize`) returns Error and enters the Error state;
//! - a discarded step returns Discard and enters StepFailed (FMI 3.0: StepDiscarded);
//! - a panic returns Fatal and enters Fatal, where only freeing the instance works.

mod accessors;
mod c_calls;
mod call_error;
pub mod compose;
pub mod description;
mod documentation;
pub mod fmi2;
pub mod fmi3;
mod fmu_state;
pub mod instance;
pub mod logging;
mod model;
mod number;
mod set_plan;
pub mod shapes;
pub mod standard;
mod state_machine;
mod state_serialization;
mod status;
pub mod units;
mod variable_access;
mod variables;

pub use documentation::documentation_html;

pub use fmi2::functions::Fmi2Function;
pub use logging::{LogCategory, LOG_CATEGORIES};
pub use model::{
    DefaultExperiment, EnumerationType, FmuModel, ParameterRule, StepLog, StepOutcome,
};
pub use state_machine::{State, StateMask};
pub use state_serialization::fnv1a64;
pub use status::Status;
pub use variable_access::{check_value, DeclaredRange, ValueRefusal};
pub use variables::{Causality, Getter, Initial, Setter, Variability, Variable, VariableKind};
