//! From a model's declarations to the FMI 2.0 XML element tree, checking every FMI rule on the
//! way (the rules themselves are shared with FMI 3.0: [`crate::fmi::description`]).
//!
//! Nothing here is written by hand per model: the variable table, the enumeration types, the
//! default experiment and the defaults of `M::new_default()` are the only inputs.

use crate::fmi::description::attributes::{Attributes, Definitions};
use crate::fmi::description::declarations::{
    check_model, default_experiment, generation_tool, NameRegister,
};
use crate::fmi::description::rules::classify;
use crate::fmi::{Causality, FmuModel, VariableKind};

use super::schema::{self as xml, causality_name, initial_name, variability_name};
use super::DescriptionError;
use crate::fmi::LOG_CATEGORIES;

/// The complete description of `M`, with an empty GUID (the caller fills it in).
pub fn assemble<M: FmuModel>() -> Result<xml::FmiModelDescription, DescriptionError> {
    check_model::<M>()?;
    let model = M::new_default();
    let mut definitions = Definitions::new(M::enumeration_types());
    let variables = M::variables();
    let mut names = NameRegister::default();
    let mut scalar_variables = Vec::with_capacity(variables.len());
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();

    for (position, variable) in variables.iter().enumerate() {
        let too_many = || DescriptionError::TooManyVariables {
            count: variables.len(),
        };
        let value_reference = u32::try_from(position).map_err(|_| too_many())?;
        let index = value_reference.checked_add(1).ok_or_else(too_many)?;
        names.check(variable)?;

        let is_real = matches!(variable.kind, VariableKind::Real { .. });
        let classified = classify(
            variable.name,
            variable.causality,
            variable.variability,
            variable.initial,
            is_real,
        )?;
        let attributes = definitions.attributes(variable, &model, classified.has_start)?;

        if variable.causality == Causality::Output {
            // Without direct feedthrough an output changes only in fmi2DoStep, so masters
            // see no algebraic loop between two such FMUs connected both ways.
            let dependencies = M::NO_DIRECT_FEEDTHROUGH.then_some("");
            outputs.push(xml::Unknown {
                index,
                dependencies,
            });
        }
        if classified.is_initial_unknown(variable.causality) {
            initial_unknowns.push(xml::Unknown {
                index,
                dependencies: None,
            });
        }

        scalar_variables.push(xml::ScalarVariable {
            name: variable.name,
            value_reference,
            description: variable.description,
            causality: causality_name(variable.causality),
            variability: variability_name(variable.variability),
            initial: variable.initial.map(initial_name),
            type_element: type_element(attributes),
        });
    }

    Ok(xml::FmiModelDescription {
        fmi_version: "2.0",
        model_name: M::MODEL_IDENTIFIER,
        guid: String::new(),
        description: M::DESCRIPTION,
        generation_tool: generation_tool(),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: co_simulation(M::MODEL_IDENTIFIER),
        unit_definitions: definitions.unit_definitions()?,
        type_definitions: type_definitions(&definitions),
        log_categories: xml::LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| xml::Category { name, description })
                .collect(),
        },
        default_experiment: default_experiment(M::default_experiment())?,
        model_variables: xml::ModelVariables {
            variables: scalar_variables,
        },
        model_structure: xml::ModelStructure {
            outputs: non_empty(outputs),
            initial_unknowns: non_empty(initial_unknowns),
        },
    })
}

/// The schema requires at least one `Unknown` inside `Outputs`/`InitialUnknowns`.
fn non_empty(unknowns: Vec<xml::Unknown>) -> Option<xml::Unknowns> {
    (!unknowns.is_empty()).then_some(xml::Unknowns { unknowns })
}

fn co_simulation(model_identifier: &'static str) -> xml::CoSimulation {
    xml::CoSimulation {
        model_identifier,
        needs_execution_tool: false,
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    }
}

/// The FMI 2.0 type element (`Real`, `Integer`, `Boolean`, `Enumeration`) of a scalar.
fn type_element(attributes: Attributes) -> xml::TypeElement {
    match attributes {
        Attributes::Real {
            unit,
            display_unit,
            min,
            max,
            start,
        } => xml::TypeElement::Real(xml::RealElement {
            unit,
            display_unit,
            min,
            max,
            start,
        }),
        Attributes::Integer { min, max, start } => {
            xml::TypeElement::Integer(xml::IntegerElement { min, max, start })
        }
        Attributes::Enumeration {
            declared_type,
            start,
        } => xml::TypeElement::Enumeration(xml::EnumerationElement {
            declared_type,
            start,
        }),
        Attributes::Boolean { start } => xml::TypeElement::Boolean(xml::BooleanElement { start }),
    }
}

/// The used enumeration types as FMI 2.0 `SimpleType`s, in declaration order.
fn type_definitions(definitions: &Definitions) -> Option<xml::TypeDefinitions> {
    let simple_types: Vec<_> = definitions
        .used_enumeration_types()
        .map(|enumeration| xml::SimpleType {
            name: enumeration.name,
            description: enumeration.description,
            enumeration: xml::EnumerationItems {
                items: enumeration
                    .items
                    .iter()
                    .map(|&(name, value, description)| xml::Item {
                        name,
                        value,
                        description,
                    })
                    .collect(),
            },
        })
        .collect();
    (!simple_types.is_empty()).then_some(xml::TypeDefinitions { simple_types })
}
