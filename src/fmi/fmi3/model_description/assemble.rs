//! From a model's scalar table to the FMI 3.0 element tree: `time` first, then each FMI 3.0
//! variable of [`crate::fmi::shapes`] (a scalar, or an array of a run `q[1]`…`q[n]`), checking
//! every element with the rules FMI 2.0 shares ([`crate::fmi::description`]) so both
//! descriptions say the same about every value.
//!
//! Nothing here is written by hand per model: the variable table, the enumeration types, the
//! default experiment and the defaults of `M::new_default()` are the only inputs.

use crate::fmi::description::attributes::{Attributes, Definitions};
use crate::fmi::description::common::{causality_name, initial_name, variability_name};
use crate::fmi::description::declarations::{
    check_model, default_experiment, generation_tool, NameRegister,
};
use crate::fmi::description::rules::{classify, Classified};
use crate::fmi::shapes::{array_description, fmi3_variables, time_value_reference, Fmi3Variable};
use crate::fmi::{Causality, FmuModel, Variability, Variable, VariableKind, LOG_CATEGORIES_FMI3};

use super::schema as xml;
use super::DescriptionError;

/// The name, description and unit of the independent variable FMI 3.0 requires.
pub const TIME_NAME: &str = "time";
const TIME_DESCRIPTION: &str = "Simulation time";
const TIME_UNIT: &str = "s";

/// The complete description of `M`, with an empty instantiation token (the caller fills it in).
pub fn assemble<M: FmuModel>() -> Result<xml::FmiModelDescription, DescriptionError> {
    check_model::<M>()?;
    let model = M::new_default();
    let table = M::variables();
    let shapes =
        fmi3_variables(table).map_err(|reason| DescriptionError::InvalidShape { reason })?;
    let mut definitions = Definitions::new(M::enumeration_types());
    // The FMI 2.0 names of the entries and the FMI 3.0 names of the variables, apart: `q` and
    // `q[1]` are not a clash, but two FMI 3.0 variables `q` (or a table entry `time`) are.
    let mut entry_names = NameRegister::default();
    let mut variable_names = NameRegister::default();

    let time_value_reference = value_reference(time_value_reference(table), table.len())?;
    if let Some(independent) = table.iter().find(|v| v.causality == Causality::Independent) {
        return Err(DescriptionError::IndependentInTable {
            variable: independent.name,
        });
    }
    if table.iter().any(|v| v.name == TIME_NAME) {
        return Err(DescriptionError::InvalidVariableName {
            variable: TIME_NAME,
            reason: "FMI 3.0 declares `time` itself, as the independent variable",
        });
    }
    entry_names.reserve(TIME_NAME, Causality::Independent);
    variable_names.reserve(TIME_NAME, Causality::Independent);
    definitions.use_unit(TIME_NAME, Some(TIME_UNIT), None)?;
    let mut variables = Vec::with_capacity(shapes.len() + 1);
    variables.push(xml::ModelVariable::Float64(xml::Variable {
        name: TIME_NAME,
        value_reference: time_value_reference,
        description: TIME_DESCRIPTION.to_owned(),
        causality: causality_name(Causality::Independent),
        variability: variability_name(Variability::Continuous),
        initial: None,
        declared_type: None,
        unit: Some(TIME_UNIT),
        display_unit: None,
        min: None,
        max: None,
        start: None,
        dimension: None,
    }));

    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for shape in &shapes {
        let elements = &table[shape.elements()];
        variable_names.check_name(shape.name)?;
        let mut checked = Vec::with_capacity(elements.len());
        for element in elements {
            entry_names.check(element)?;
            checked.push(check_element(element, &model, &mut definitions)?);
        }
        let value_reference = value_reference(shape.first, table.len())?;
        let (first, classified) = &checked[0];
        let causality = elements[0].causality;
        if causality == Causality::Output {
            // Without direct feedthrough an output changes only in fmi3DoStep, so masters
            // see no algebraic loop between two such FMUs connected both ways; the FMI 2.0
            // description declares the same (`dependencies=""`).
            outputs.push(xml::Unknown {
                value_reference,
                dependencies: M::NO_DIRECT_FEEDTHROUGH.then_some(""),
            });
        }
        if classified.is_initial_unknown(causality) {
            initial_unknowns.push(xml::Unknown {
                value_reference,
                dependencies: None,
            });
        }
        let start = classified
            .has_start
            .then(|| start_list(shape, &checked))
            .transpose()?;
        let common = xml::Variable {
            name: shape.name,
            value_reference,
            description: description(shape, elements),
            causality: causality_name(causality),
            variability: variability_name(elements[0].variability),
            initial: elements[0].initial.map(initial_name),
            declared_type: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            start,
            dimension: shape.is_array.then_some(xml::Dimension {
                start: shape.len as u64,
            }),
        };
        variables.push(variable_element(first, common));
    }

    Ok(xml::FmiModelDescription {
        fmi_version: "3.0",
        model_name: M::MODEL_IDENTIFIER,
        instantiation_token: String::new(),
        description: M::DESCRIPTION,
        generation_tool: generation_tool(),
        variable_naming_convention: "structured",
        co_simulation: co_simulation(M::MODEL_IDENTIFIER),
        unit_definitions: definitions.unit_definitions()?,
        type_definitions: type_definitions(&definitions),
        log_categories: xml::LogCategories {
            categories: LOG_CATEGORIES_FMI3
                .iter()
                .map(|&(name, description)| xml::Category { name, description })
                .collect(),
        },
        default_experiment: default_experiment(M::default_experiment())?,
        model_variables: xml::ModelVariables { variables },
        model_structure: xml::ModelStructure {
            outputs,
            initial_unknowns,
        },
    })
}

/// A table index as a value reference; `count` (the table's length) for the error.
fn value_reference(index: usize, count: usize) -> Result<u32, DescriptionError> {
    u32::try_from(index).map_err(|_| DescriptionError::TooManyVariables { count })
}

/// One element checked as FMI 2.0 checks its scalar: the combination of causality, variability
/// and initial, then the typed attributes with the start read from the model's defaults.
fn check_element<M>(
    element: &Variable<M>,
    model: &M,
    definitions: &mut Definitions,
) -> Result<(Attributes, Classified), DescriptionError> {
    let is_real = matches!(element.kind, VariableKind::Real { .. });
    let classified = classify(
        element.name,
        element.causality,
        element.variability,
        element.initial,
        is_real,
    )?;
    let attributes = definitions.attributes(element, model, classified.has_start)?;
    Ok((attributes, classified))
}

/// The `start` of a variable: its elements' starts, in order, separated by spaces.
fn start_list(
    shape: &Fmi3Variable,
    checked: &[(Attributes, Classified)],
) -> Result<String, DescriptionError> {
    let starts: Option<Vec<String>> = checked.iter().map(|(a, _)| a.start_text()).collect();
    starts.map(|s| s.join(" ")).ok_or_else(|| {
        DescriptionError::Xml(format!(
            "{}: an element that needs a start has none (a bug in the FMI 3.0 writer)",
            shape.name
        ))
    })
}

/// A scalar's own description; an array's made from its elements' ([`array_description`]).
fn description<M>(shape: &Fmi3Variable, elements: &[Variable<M>]) -> String {
    if shape.is_array {
        let descriptions: Vec<&str> = elements.iter().map(|e| e.description).collect();
        array_description(&descriptions)
    } else {
        elements[0].description.to_owned()
    }
}

/// The typed element of a variable: the attributes its elements share (shapes.rs makes an array
/// only of elements declared alike) on top of `common`.
fn variable_element(first: &Attributes, common: xml::Variable) -> xml::ModelVariable {
    match first {
        Attributes::Real {
            unit,
            display_unit,
            min,
            max,
            ..
        } => xml::ModelVariable::Float64(xml::Variable {
            unit: *unit,
            display_unit: *display_unit,
            min: min.clone(),
            max: max.clone(),
            ..common
        }),
        Attributes::Integer { min, max, .. } => xml::ModelVariable::Int32(xml::Variable {
            min: min.map(|v| v.to_string()),
            max: max.map(|v| v.to_string()),
            ..common
        }),
        Attributes::Enumeration { declared_type, .. } => {
            xml::ModelVariable::Enumeration(xml::Variable {
                declared_type: Some(declared_type),
                ..common
            })
        }
        Attributes::Boolean { .. } => xml::ModelVariable::Boolean(common),
    }
}

/// What the FMI 3.0 ABI of this crate implements (`crate::fmi::fmi3::abi`): Co-Simulation with
/// any communication step and FMU states, and Event Mode (FMI 3.0.2 §4.4: `hasEventMode` says
/// the FMU supports it, and the ABI does: with `eventModeUsed` initialization ends in Event Mode,
/// fmi3EnterEventMode and fmi3UpdateDiscreteStates work; the models raise no events and have no
/// clocks, so an importer gains nothing by it, yet one that always uses it is not refused), and
/// nothing it does not (no intermediate update, no early return).
fn co_simulation(model_identifier: &'static str) -> xml::CoSimulation {
    xml::CoSimulation {
        model_identifier,
        needs_execution_tool: false,
        can_be_instantiated_only_once_per_process: false,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivatives: false,
        provides_adjoint_derivatives: false,
        provides_per_element_dependencies: false,
        can_handle_variable_communication_step_size: true,
        max_output_derivative_order: 0,
        provides_intermediate_update: false,
        might_return_early_from_do_step: false,
        can_return_early_after_intermediate_update: false,
        has_event_mode: true,
        provides_evaluate_discrete_states: false,
    }
}

/// The used enumeration types, in declaration order; their values are FMI 3.0's Int64.
fn type_definitions(definitions: &Definitions) -> Option<xml::TypeDefinitions> {
    let enumeration_types: Vec<_> = definitions
        .used_enumeration_types()
        .map(|enumeration| xml::EnumerationType {
            name: enumeration.name,
            description: enumeration.description,
            items: enumeration
                .items
                .iter()
                .map(|&(name, value, description)| xml::Item {
                    name,
                    value: i64::from(value),
                    description,
                })
                .collect(),
        })
        .collect();
    (!enumeration_types.is_empty()).then_some(xml::TypeDefinitions { enumeration_types })
}
