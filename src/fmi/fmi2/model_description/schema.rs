//! The elements of modelDescription.xml (fmi2ModelDescription.xsd) as serde structs; those FMI
//! 3.0 writes alike (units, log categories, the default experiment) are shared, in
//! [`crate::fmi::description::common`].
//!
//! Only what this crate emits is modelled. Field order is element order, which the schema
//! fixes (`xs:sequence`); attributes carry quick-xml's `@` prefix. Numbers that must
//! round-trip exactly are pre-formatted strings (see `number`). Optional elements whose
//! schema demands at least one child are `None` when empty, never present and empty.

use serde::Serialize;

pub use crate::fmi::description::common::{
    causality_name, initial_name, variability_name, Category, DefaultExperiment, LogCategories,
    UnitDefinitions,
};

#[derive(Serialize)]
pub struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: &'static str,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    pub number_of_event_indicators: u32,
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

/// The Co-Simulation capabilities, the same for every model of this crate: the generic layer
/// implements them once.
#[derive(Serialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    /// Spelled as in the FMI 2.0 schema.
    #[serde(rename = "@canRunAsynchronuously")]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: bool,
}

#[derive(Serialize)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType")]
    pub simple_types: Vec<SimpleType>,
}

#[derive(Serialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
    #[serde(rename = "Enumeration")]
    pub enumeration: EnumerationItems,
}

#[derive(Serialize)]
pub struct EnumerationItems {
    #[serde(rename = "Item")]
    pub items: Vec<Item>,
}

#[derive(Serialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
}

#[derive(Serialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub description: &'static str,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    #[serde(rename = "$value")]
    pub type_element: TypeElement,
}

/// The one type element of a ScalarVariable; the variant name is the element name.
#[derive(Serialize)]
pub enum TypeElement {
    Real(RealElement),
    Integer(IntegerElement),
    Boolean(BooleanElement),
    Enumeration(EnumerationElement),
}

#[derive(Serialize)]
pub struct RealElement {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Serialize)]
pub struct IntegerElement {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

#[derive(Serialize)]
pub struct BooleanElement {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

#[derive(Serialize)]
pub struct EnumerationElement {
    #[serde(rename = "@declaredType")]
    pub declared_type: &'static str,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

#[derive(Serialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    pub initial_unknowns: Option<Unknowns>,
}

#[derive(Serialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown")]
    pub unknowns: Vec<Unknown>,
}

/// `index` is the 1-based position in ModelVariables. `dependencies` left out is FMI's "may
/// depend on every known"; `Some("")` declares no direct dependency at all.
#[derive(Serialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    pub dependencies: Option<&'static str>,
}
