//! Why a model's declarations cannot be turned into a valid modelDescription.xml, in either
//! standard.
//!
//! Every variant names the variable (or type) at fault in FMI's own spelling, because the
//! message ends up in an FMI log or a failed build and must say what to change.

use std::fmt;

use crate::fmi::{Causality, Initial, Variability};

use super::common::{causality_name, initial_name, variability_name};

/// A declaration FMI (2.0 or 3.0) does not allow, or one the FMI layer cannot describe.
#[derive(Clone, Debug, PartialEq)]
pub enum DescriptionError {
    /// The modelIdentifier is not a C identifier (it prefixes the exported symbols).
    InvalidModelIdentifier {
        identifier: &'static str,
    },
    /// The model declares no variable (FMI 2.0 requires one; FMI 3.0 would have only `time`).
    NoVariables,
    /// More variables than value references.
    TooManyVariables {
        count: usize,
    },
    InvalidVariableName {
        variable: &'static str,
        reason: &'static str,
    },
    DuplicateVariableName {
        variable: &'static str,
    },
    /// The causality/variability pair is not in FMI's table.
    IllegalCausalityVariability {
        variable: &'static str,
        causality: Causality,
        variability: Variability,
    },
    /// Only Real variables may be continuous.
    ContinuousNonReal {
        variable: &'static str,
    },
    /// Inputs and the independent variable must not declare `initial`.
    InitialNotAllowed {
        variable: &'static str,
        causality: Causality,
    },
    /// The declared `initial` is not allowed for this causality and variability.
    IllegalInitial {
        variable: &'static str,
        causality: Causality,
        variability: Variability,
        initial: Initial,
    },
    /// FMI allows at most one independent variable (FMI 3.0 declares `time` itself).
    MultipleIndependentVariables {
        first: &'static str,
        second: &'static str,
    },
    /// The unit is not in the FMI layer's unit table.
    UnknownUnit {
        variable: &'static str,
        unit: &'static str,
    },
    /// The display unit is not defined for the variable's unit.
    UnknownDisplayUnit {
        variable: &'static str,
        unit: &'static str,
        display_unit: &'static str,
    },
    /// An entry of the unit table itself is unusable.
    InvalidUnitDefinition {
        unit: &'static str,
        reason: &'static str,
    },
    DisplayUnitWithoutUnit {
        variable: &'static str,
        display_unit: &'static str,
    },
    /// A start value or bound is NaN or infinite (`attribute` is `start`, `min` or `max`).
    NonFinite {
        variable: &'static str,
        attribute: &'static str,
    },
    /// `min > max`.
    EmptyRange {
        variable: &'static str,
        min: String,
        max: String,
    },
    /// The start value (read from the model's defaults) lies outside `[min, max]`.
    StartOutOfRange {
        variable: &'static str,
        start: String,
        min: Option<String>,
        max: Option<String>,
    },
    UnknownEnumerationType {
        variable: &'static str,
        type_name: &'static str,
    },
    /// The default of an Enumeration variable is not one of its type's item values.
    EnumerationStartNotAnItem {
        variable: &'static str,
        type_name: &'static str,
        start: i32,
    },
    InvalidEnumerationType {
        type_name: &'static str,
        reason: String,
    },
    InvalidDefaultExperiment {
        reason: &'static str,
    },
    /// Text that XML 1.0 cannot carry (control characters) or that must not be empty.
    InvalidText {
        context: String,
        reason: &'static str,
    },
    /// The table declares an independent variable, which FMI 3.0 declares itself (`time`).
    IndependentInTable {
        variable: &'static str,
    },
    /// The table has no FMI 3.0 shape (an array name also declared otherwise; see
    /// [`crate::fmi::shapes`]); the reason names the entry.
    InvalidShape {
        reason: String,
    },
    /// The XML serializer failed (a bug in this module rather than in the model).
    Xml(String),
}

impl fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use DescriptionError as E;
        match self {
            E::InvalidModelIdentifier { identifier } => write!(
                f,
                "modelIdentifier {identifier:?} is not a C identifier (letters, digits, '_', \
                 not starting with a digit)"
            ),
            E::NoVariables => write!(f, "the model declares no variables; FMI needs one"),
            E::TooManyVariables { count } => {
                write!(f, "{count} variables exceed the value reference range")
            }
            E::InvalidVariableName { variable, reason } => write!(
                f,
                "variable name {variable:?} is not a valid structured FMI name: {reason}"
            ),
            E::DuplicateVariableName { variable } => {
                write!(f, "variable name {variable:?} is declared more than once")
            }
            E::IllegalCausalityVariability {
                variable,
                causality,
                variability,
            } => write!(
                f,
                "variable {variable}: causality=\"{}\" with variability=\"{}\" is not allowed \
                 by FMI",
                causality_name(*causality),
                variability_name(*variability)
            ),
            E::ContinuousNonReal { variable } => write!(
                f,
                "variable {variable}: only Real variables may have variability=\"continuous\""
            ),
            E::InitialNotAllowed {
                variable,
                causality,
            } => write!(
                f,
                "variable {variable}: causality=\"{}\" must not declare initial",
                causality_name(*causality)
            ),
            E::IllegalInitial {
                variable,
                causality,
                variability,
                initial,
            } => write!(
                f,
                "variable {variable}: initial=\"{}\" is not allowed with causality=\"{}\" and \
                 variability=\"{}\"",
                initial_name(*initial),
                causality_name(*causality),
                variability_name(*variability)
            ),
            E::MultipleIndependentVariables { first, second } => write!(
                f,
                "variables {first} and {second} are both independent; FMI allows one"
            ),
            E::UnknownUnit { variable, unit } => write!(
                f,
                "variable {variable}: unit {unit:?} is not in the FMI layer's unit table \
                 (add it to fmi::units::UNITS)"
            ),
            E::UnknownDisplayUnit {
                variable,
                unit,
                display_unit,
            } => write!(
                f,
                "variable {variable}: display unit {display_unit:?} is not defined for unit \
                 {unit:?}"
            ),
            E::InvalidUnitDefinition { unit, reason } => {
                write!(f, "unit table entry {unit:?}: {reason}")
            }
            E::DisplayUnitWithoutUnit {
                variable,
                display_unit,
            } => write!(
                f,
                "variable {variable}: display unit {display_unit:?} needs a unit"
            ),
            E::NonFinite {
                variable,
                attribute,
            } => write!(f, "variable {variable}: {attribute} is NaN or infinite"),
            E::EmptyRange { variable, min, max } => {
                write!(
                    f,
                    "variable {variable}: min {min} is greater than max {max}"
                )
            }
            E::StartOutOfRange {
                variable,
                start,
                min,
                max,
            } => write!(
                f,
                "variable {variable}: default {start} lies outside [{}, {}]",
                min.as_deref().unwrap_or("-inf"),
                max.as_deref().unwrap_or("inf")
            ),
            E::UnknownEnumerationType {
                variable,
                type_name,
            } => write!(
                f,
                "variable {variable}: enumeration type {type_name:?} is not among the model's \
                 enumeration_types()"
            ),
            E::EnumerationStartNotAnItem {
                variable,
                type_name,
                start,
            } => write!(
                f,
                "variable {variable}: default {start} is not an item value of enumeration \
                 {type_name}"
            ),
            E::InvalidEnumerationType { type_name, reason } => {
                write!(f, "enumeration type {type_name:?}: {reason}")
            }
            E::InvalidDefaultExperiment { reason } => {
                write!(f, "DefaultExperiment: {reason}")
            }
            E::InvalidText { context, reason } => write!(f, "{context}: {reason}"),
            E::IndependentInTable { variable } => write!(
                f,
                "variable {variable}: FMI 3.0 declares the independent variable `time` itself, \
                 at the first free value reference, so the table must not declare one"
            ),
            E::InvalidShape { reason } => write!(f, "FMI 3.0 arrays: {reason}"),
            E::Xml(message) => write!(f, "XML serialization failed: {message}"),
        }
    }
}

impl std::error::Error for DescriptionError {}
