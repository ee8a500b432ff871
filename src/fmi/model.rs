//! What a model must provide to be exported by the generic FMI layer.

use serde::{de::DeserializeOwned, Serialize};
use std::fmt;

use super::compose::Composition;
use super::Variable;

/// An FMI Enumeration type (a `SimpleType` in modelDescription.xml).
#[derive(Clone, Copy)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, value, description)` of each item.
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// A rule a parameter must satisfy with others, which no `min`/`max` can declare: the one
/// route by which a model states it, for its documentation page and its tests.
#[derive(Clone, Copy, Debug)]
pub struct ParameterRule {
    /// The parameter's FMI name.
    pub parameter: &'static str,
    /// The rule as the documentation page states it (plain text), beside the declared range.
    pub text: &'static str,
    /// Texts the model's refusal of this rule contains (the constants the validation
    /// formats its message with, such as `GeometryParams::AT_MOST_STROKE`), so a test can
    /// tell this rule's refusal from a range's. Empty when the model's refusal names another
    /// parameter (`T_inner`'s rule is refused naming `T_outer`).
    pub refusals: &'static [&'static str],
}

/// The `DefaultExperiment` element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Messages a model emits during a step. Formatting happens only when a message is sent, so
/// a step that has nothing to say costs nothing.
pub trait StepLog {
    /// An event worth a line in the log (category `logEvents`), for example a workspace clamp.
    fn event(&mut self, message: fmt::Arguments<'_>);
    /// A warning (category `logStatusWarning`); the step then returns fmi2Warning.
    fn warning(&mut self, message: fmt::Arguments<'_>);
}

/// How a step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// The whole step was computed.
    Completed,
    /// The step was computed, but something the user should know happened (already logged
    /// through [`StepLog::warning`]).
    CompletedWithWarning,
    /// The step could not be computed; the model kept the state it had at the step's start
    /// (fmi2Discard: the master may retry, roll back or terminate). The message says why.
    Discarded(String),
}

/// A model exported as an FMI 2.0 Co-Simulation FMU.
///
/// The model holds parameters, inputs, states and outputs in one plain struct. It is `Clone`
/// (fmi2GetFMUstate) and serde-serializable (fmi2SerializeFMUstate); everything needed to
/// resume exactly must be inside it.
pub trait FmuModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The FMI modelIdentifier, also the shared library's name inside the FMU.
    const MODEL_IDENTIFIER: &'static str;
    /// The modelDescription's `description` attribute.
    const DESCRIPTION: &'static str;
    /// How and with what communication step to use the FMU, for its documentation page
    /// (plain text; empty: no such section).
    const USAGE: &'static str = "";
    /// The sections of the documentation page between the description and the variable
    /// tables, `(title, body)`: what the FMU computes (its equations, with the parameters'
    /// names), how to wire it, which communication step to take. The body is an HTML
    /// fragment, well-formed (each element closed), without scripts or external resources.
    fn documentation() -> Vec<(&'static str, &'static str)> {
        Vec::new()
    }

    /// The rules a parameter must satisfy that involve other parameters: no `min`/`max` can
    /// declare them (`home_stroke <= stroke`), so the documentation page states them beside
    /// the declared range, and the tests check that the model refuses what they forbid.
    fn parameter_rules() -> Vec<ParameterRule> {
        Vec::new()
    }

    /// The version of the serialized state layout; bump it whenever the struct changes.
    const STATE_VERSION: u32;
    /// True when no output depends directly on an input: outputs change only in
    /// fmi2DoStep. The XML then declares `dependencies=""` on every output, so a master
    /// connecting two such FMUs both ways sees no algebraic loop.
    const NO_DIRECT_FEEDTHROUGH: bool = false;

    /// An instance with every parameter at its default; the XML start values are read from
    /// it, so defaults are written down only once.
    fn new_default() -> Self;

    /// The variable table; a variable's value reference is its index here. A constant, so
    /// that a composed model can compute its own table from its parts' at compile time
    /// ([`crate::fmi::compose`]) and nothing built at run time outlives the library.
    const VARIABLES: &'static [Variable<Self>];

    /// [`FmuModel::VARIABLES`]; not to be overridden (a composition reads the constant).
    fn variables() -> &'static [Variable<Self>] {
        Self::VARIABLES
    }

    /// The Real values the FMI layer reads and writes in place, for the variables declared
    /// with a `slot` (see [`crate::fmi::VariableKind::Real`]): no call per value. Empty by
    /// default; the slice must have the same length for every state of the model.
    fn real_slots(&self) -> &[f64] {
        &[]
    }

    /// [`FmuModel::real_slots`], to write.
    fn real_slots_mut(&mut self) -> &mut [f64] {
        &mut []
    }

    /// Enumeration types referenced by the variable table (a constant, as
    /// [`FmuModel::VARIABLES`]).
    const ENUMERATION_TYPES: &'static [EnumerationType] = &[];

    /// [`FmuModel::ENUMERATION_TYPES`]; not to be overridden (a composition reads the
    /// constant).
    fn enumeration_types() -> &'static [EnumerationType] {
        Self::ENUMERATION_TYPES
    }

    fn default_experiment() -> DefaultExperiment;

    /// Validates the parameters and prepares the model to start at `start_time`
    /// (fmi2ExitInitializationMode). The error names the offending variable.
    ///
    /// It may run more than once per run: a get in initialization mode runs it early so
    /// calculated values are consistent, and fmi2ExitInitializationMode runs it again if values
    /// were set since. So it must derive the whole starting state from the parameters alone.
    fn initialize(&mut self, start_time: f64) -> Result<(), String>;

    /// A composed model's composition ([`crate::fmi::compose`]): the defaults of the hooks
    /// below (resource directory, instance constants, tunable parameters, deserialized
    /// states, step sizes) then forward each to every part, combined as the [`Composition`]
    /// method of the same name says. Default: `None`, a model of its own, whose hooks'
    /// defaults do nothing (or accept).
    fn parts() -> Option<&'static Composition<Self>> {
        None
    }

    /// Hands the model the FMU's `resources` directory (ending in a path separator), once,
    /// at instantiation (fmi2Instantiate's `fmuResourceLocation`, fmi3InstantiateCoSimulation's
    /// `resourcePath`), when the master gave a usable one. What a model takes from its
    /// resources is a constant of the instance, never part of the FMU state: it keeps the
    /// directory and reads its files when it initializes (never on the hot path), and the
    /// layer carries both over whenever it replaces the model
    /// ([`FmuModel::keep_instance_constants`]). Default: the model needs no resources (a
    /// composed model: every part gets the directory).
    fn set_resource_directory(&mut self, directory: &str) {
        if let Some(parts) = Self::parts() {
            parts.set_resource_directory(self, directory);
        }
    }

    /// Called on the model the FMI layer puts in place of `replaced` (fmi2Reset, fmi3Reset,
    /// setting an FMU state): takes over the instance's constants `replaced` holds (what
    /// [`FmuModel::set_resource_directory`] gave and what was read from the resources), so
    /// a state restored, even one serialized by another instance, runs with this instance's
    /// resources. An error (a state that needs a resource this instance cannot read) refuses
    /// the call and leaves the instance as it was. Default: nothing to keep (a composed
    /// model: every part keeps its own).
    fn keep_instance_constants(&mut self, replaced: &Self) -> Result<(), String> {
        Self::parts().map_or(Ok(()), |parts| {
            parts.keep_instance_constants(self, replaced)
        })
    }

    /// Called after tunable parameters were set between steps. On error the FMI layer
    /// restores the previous values. The error names the offending variable. Default:
    /// nothing to check (a composed model: every part checks its own).
    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        Self::parts().map_or(Ok(()), |parts| parts.tunable_parameters_changed(self))
    }

    /// Checks a model decoded by fmi2DeSerializeFMUstate before the state is accepted. The
    /// bytes passed the envelope's checksum, yet they may come from another build with the
    /// same `STATE_VERSION` or have been edited: the model refuses what its own computations
    /// cannot produce (derived constants that do not match its parameters, states outside
    /// their limits) wherever running it could panic, take unbounded time or output NaN.
    /// The message says what is wrong. Default: nothing to check (a composed model: every
    /// part checks its own, then the shared parameters must agree).
    fn check_deserialized(&self) -> Result<(), String> {
        Self::parts().map_or(Ok(()), |parts| parts.check_deserialized(self))
    }

    /// Refuses a step the model cannot compute in bounded time (for example one that needs
    /// more controller samples than a step may run), before anything is computed. The
    /// message says what the limit is. Default: any step (a composed model: a step every
    /// part allows).
    fn check_step_size(&self, h: f64) -> Result<(), String> {
        Self::parts().map_or(Ok(()), |parts| parts.check_step_size(self, h))
    }

    /// Advances the model from `t` over `h` (> 0, finite, already checked) with the inputs
    /// as currently set.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome;
}
