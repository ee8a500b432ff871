//! The elements of an FMI 3.0 modelDescription.xml (fmi3ModelDescription.xsd and the schema
//! files it includes) as serde structs; those FMI 2.0 writes alike (units, log categories, the
//! default experiment) are shared, in [`crate::fmi::description::common`].
//!
//! Only what this crate emits is modelled. Field order is element order, which the schema
//! fixes (`xs:sequence`); attributes carry quick-xml's `@` prefix. Numbers that must round-trip
//! exactly are pre-formatted strings; a `start` of an array is the space-separated list
//! (`xs:list`) of its elements' starts.

use serde::Serialize;

pub use crate::fmi::description::common::{
    Category, DefaultExperiment, LogCategories, UnitDefinitions,
};

#[derive(Serialize)]
pub struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: &'static str,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// The Co-Simulation capabilities (fmi3CoSimulation in fmi3InterfaceType.xsd), the same for
/// every model of this crate. Every attribute is written, defaults included, so a reader sees
/// what the FMU does not do as plainly as what it does.
#[derive(Serialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    pub provides_adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies")]
    pub provides_per_element_dependencies: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    pub provides_evaluate_discrete_states: bool,
}

/// FMI 3.0 lists type definitions directly (no `SimpleType` wrapper); only enumerations here.
#[derive(Serialize)]
pub struct TypeDefinitions {
    #[serde(rename = "EnumerationType")]
    pub enumeration_types: Vec<EnumerationType>,
}

#[derive(Serialize)]
pub struct EnumerationType {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
    #[serde(rename = "Item")]
    pub items: Vec<Item>,
}

/// An enumeration item; FMI 3.0 enumerations are Int64-valued (`xs:long`).
#[derive(Serialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@value")]
    pub value: i64,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
}

#[derive(Serialize)]
pub struct ModelVariables {
    #[serde(rename = "$value")]
    pub variables: Vec<ModelVariable>,
}

/// One variable; the variant name is the element name (fmi3Variable.xsd's choice). The four
/// types this crate declares share one attribute set: a Float64 has no `declaredType`, an
/// Int32 or Boolean no unit, and so on, each `None` there.
#[derive(Serialize)]
pub enum ModelVariable {
    Float64(Variable),
    Int32(Variable),
    Boolean(Variable),
    /// Read and written through fmi3GetInt64/fmi3SetInt64.
    Enumeration(Variable),
}

#[derive(Serialize)]
pub struct Variable {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<&'static str>,
    /// `xs:double` for a Float64, `xs:int` for an Int32.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    /// One value per element, separated by spaces.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
    /// Present for an array (even of one element), absent for a scalar.
    #[serde(rename = "Dimension", skip_serializing_if = "Option::is_none")]
    pub dimension: Option<Dimension>,
}

/// `<Dimension start="n"/>`: a fixed array length.
#[derive(Serialize)]
pub struct Dimension {
    #[serde(rename = "@start")]
    pub start: u64,
}

/// `Output` and `InitialUnknown` elements, each in the schema's order.
#[derive(Serialize)]
pub struct ModelStructure {
    #[serde(rename = "Output", skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", skip_serializing_if = "Vec::is_empty")]
    pub initial_unknowns: Vec<Unknown>,
}

/// An unknown by its value reference. `dependencies` left out is FMI's "may depend on every
/// known"; `Some("")` (an empty list) declares no direct dependency at all.
#[derive(Serialize)]
pub struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    pub dependencies: Option<&'static str>,
}
