//! From a model's declarations to the XML element tree, checking every FMI rule on the way.
//!
//! Nothing here is written by hand per model: the variable table, the enumeration types, the
//! default experiment and the defaults of `M::new_default()` are the only inputs.

use std::collections::HashSet;

use crate::fmi::{Causality, EnumerationType, FmuModel, Initial, Variable, VariableKind};

use super::names::{check_structured_name, is_c_identifier};
use super::rules::{classify, Classified};
use super::schema::{self as xml, causality_name, initial_name, variability_name};
use super::DescriptionError;
use crate::fmi::number::format_f64;
use crate::fmi::units::{UnitDefinition, UNITS};
use crate::fmi::LOG_CATEGORIES;

/// The generating tool, versioned so the GUID also changes with the crate.
fn generation_tool() -> String {
    format!("pneumatic-platform {}", env!("CARGO_PKG_VERSION"))
}

/// The complete description of `M`, with an empty GUID (the caller fills it in).
pub fn assemble<M: FmuModel>() -> Result<xml::FmiModelDescription, DescriptionError> {
    if !is_c_identifier(M::MODEL_IDENTIFIER) {
        return Err(DescriptionError::InvalidModelIdentifier {
            identifier: M::MODEL_IDENTIFIER,
        });
    }
    check_text("the model description", M::DESCRIPTION)?;
    let enumeration_types = M::enumeration_types();
    check_enumeration_types(enumeration_types)?;

    let model = M::new_default();
    let mut collector = Collector {
        enumeration_types,
        units_used: vec![false; UNITS.len()],
        types_used: vec![false; enumeration_types.len()],
    };
    let variables = M::variables();
    if variables.is_empty() {
        return Err(DescriptionError::NoVariables);
    }
    let mut names = HashSet::with_capacity(variables.len());
    let mut independent: Option<&'static str> = None;
    let mut scalar_variables = Vec::with_capacity(variables.len());
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();

    for (position, variable) in variables.iter().enumerate() {
        let too_many = || DescriptionError::TooManyVariables {
            count: variables.len(),
        };
        let value_reference = u32::try_from(position).map_err(|_| too_many())?;
        let index = value_reference.checked_add(1).ok_or_else(too_many)?;

        check_structured_name(variable.name).map_err(|reason| {
            DescriptionError::InvalidVariableName {
                variable: variable.name,
                reason,
            }
        })?;
        if !names.insert(variable.name) {
            return Err(DescriptionError::DuplicateVariableName {
                variable: variable.name,
            });
        }
        check_text(
            &format!("the description of {}", variable.name),
            variable.description,
        )?;
        if variable.causality == Causality::Independent {
            if let Some(first) = independent {
                return Err(DescriptionError::MultipleIndependentVariables {
                    first,
                    second: variable.name,
                });
            }
            independent = Some(variable.name);
        }

        let is_real = matches!(variable.kind, VariableKind::Real { .. });
        let classified = classify(
            variable.name,
            variable.causality,
            variable.variability,
            variable.initial,
            is_real,
        )?;
        let type_element = collector.type_element(variable, &model, classified)?;

        if variable.causality == Causality::Output {
            // Without direct feedthrough an output changes only in fmi2DoStep, so masters
            // see no algebraic loop between two such FMUs connected both ways.
            let dependencies = M::NO_DIRECT_FEEDTHROUGH.then_some("");
            outputs.push(xml::Unknown {
                index,
                dependencies,
            });
        }
        let unknown_at_initialization = match variable.causality {
            Causality::Output => matches!(
                classified.effective_initial,
                Some(Initial::Calculated | Initial::Approx)
            ),
            Causality::CalculatedParameter => true,
            _ => false,
        };
        if unknown_at_initialization {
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
            type_element,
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
        unit_definitions: collector.unit_definitions()?,
        type_definitions: collector.type_definitions(),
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

fn default_experiment(
    experiment: crate::fmi::DefaultExperiment,
) -> Result<xml::DefaultExperiment, DescriptionError> {
    let invalid = |reason| DescriptionError::InvalidDefaultExperiment { reason };
    let finite = |value: f64, reason| format_f64(value).ok_or_else(|| invalid(reason));
    let start_time = finite(experiment.start_time, "startTime is NaN or infinite")?;
    let stop_time = finite(experiment.stop_time, "stopTime is NaN or infinite")?;
    let step_size = finite(experiment.step_size, "stepSize is NaN or infinite")?;
    if experiment.stop_time <= experiment.start_time {
        return Err(invalid("stopTime must be greater than startTime"));
    }
    if experiment.step_size <= 0.0 {
        return Err(invalid("stepSize must be > 0"));
    }
    Ok(xml::DefaultExperiment {
        start_time,
        stop_time,
        step_size,
    })
}

/// Refuses characters XML 1.0 cannot carry (C0 controls other than tab, LF, CR; U+FFFE/FFFF).
fn check_text(context: &str, text: &str) -> Result<(), DescriptionError> {
    let legal = |c: char| {
        matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
    };
    if text.chars().all(legal) {
        Ok(())
    } else {
        Err(DescriptionError::InvalidText {
            context: context.to_owned(),
            reason: "contains a control character XML 1.0 cannot carry",
        })
    }
}

fn check_enumeration_types(types: &'static [EnumerationType]) -> Result<(), DescriptionError> {
    for (i, enumeration) in types.iter().enumerate() {
        let invalid = |reason: String| DescriptionError::InvalidEnumerationType {
            type_name: enumeration.name,
            reason,
        };
        if enumeration.name.is_empty() {
            return Err(invalid("the type name is empty".into()));
        }
        check_text(
            &format!("enumeration type {:?}", enumeration.name),
            enumeration.name,
        )?;
        check_text(
            &format!("the description of enumeration type {}", enumeration.name),
            enumeration.description,
        )?;
        if types[i + 1..]
            .iter()
            .any(|other| other.name == enumeration.name)
        {
            return Err(invalid("declared more than once".into()));
        }
        if enumeration.items.is_empty() {
            return Err(invalid("has no items; FMI 2.0 needs at least one".into()));
        }
        for (j, &(name, value, description)) in enumeration.items.iter().enumerate() {
            if name.is_empty() {
                return Err(invalid(format!(
                    "item with value {value} has an empty name"
                )));
            }
            check_text(&format!("item {name:?} of {}", enumeration.name), name)?;
            check_text(&format!("the description of item {name}"), description)?;
            for &(other_name, other_value, _) in &enumeration.items[j + 1..] {
                if other_name == name {
                    return Err(invalid(format!("item name {name:?} is used twice")));
                }
                if other_value == value {
                    return Err(invalid(format!(
                        "items {name:?} and {other_name:?} share the value {value}"
                    )));
                }
            }
        }
    }
    Ok(())
}

/// Builds the type elements and remembers which units and enumeration types they use, so
/// only those are defined.
struct Collector {
    enumeration_types: &'static [EnumerationType],
    units_used: Vec<bool>,
    types_used: Vec<bool>,
}

impl Collector {
    fn type_element<M>(
        &mut self,
        variable: &'static Variable<M>,
        model: &M,
        classified: Classified,
    ) -> Result<xml::TypeElement, DescriptionError> {
        let name = variable.name;
        let with_start = classified.has_start;
        Ok(match &variable.kind {
            VariableKind::Real {
                unit,
                display_unit,
                min,
                max,
                get,
                ..
            } => {
                self.check_unit(name, *unit, *display_unit)?;
                let finite = |value: f64, attribute| {
                    format_f64(value).ok_or(DescriptionError::NonFinite {
                        variable: name,
                        attribute,
                    })
                };
                let min_text = min.map(|v| finite(v, "min")).transpose()?;
                let max_text = max.map(|v| finite(v, "max")).transpose()?;
                check_range(name, *min, *max, real_text)?;
                let start = if with_start {
                    let value = get.read(model);
                    let text = finite(value, "start (from new_default)")?;
                    check_start(name, value, *min, *max, real_text)?;
                    Some(text)
                } else {
                    None
                };
                xml::TypeElement::Real(xml::RealElement {
                    unit: *unit,
                    display_unit: *display_unit,
                    min: min_text,
                    max: max_text,
                    start,
                })
            }
            VariableKind::Integer { min, max, get, .. } => {
                check_range(name, *min, *max, |v: i32| v.to_string())?;
                let start = if with_start {
                    let value = get.read(model);
                    check_start(name, value, *min, *max, |v: i32| v.to_string())?;
                    Some(value)
                } else {
                    None
                };
                xml::TypeElement::Integer(xml::IntegerElement {
                    min: *min,
                    max: *max,
                    start,
                })
            }
            VariableKind::Enumeration { type_name, get, .. } => {
                let position = self
                    .enumeration_types
                    .iter()
                    .position(|t| t.name == *type_name)
                    .ok_or(DescriptionError::UnknownEnumerationType {
                        variable: name,
                        type_name,
                    })?;
                if let Some(used) = self.types_used.get_mut(position) {
                    *used = true;
                }
                let start = if with_start {
                    let value = get.read(model);
                    let items = self.enumeration_types[position].items;
                    if !items.iter().any(|&(_, item_value, _)| item_value == value) {
                        return Err(DescriptionError::EnumerationStartNotAnItem {
                            variable: name,
                            type_name,
                            start: value,
                        });
                    }
                    Some(value)
                } else {
                    None
                };
                xml::TypeElement::Enumeration(xml::EnumerationElement {
                    declared_type: type_name,
                    start,
                })
            }
            VariableKind::Boolean { get, .. } => xml::TypeElement::Boolean(xml::BooleanElement {
                start: with_start.then(|| get.read(model)),
            }),
        })
    }

    fn check_unit(
        &mut self,
        variable: &'static str,
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
    ) -> Result<(), DescriptionError> {
        let Some(unit) = unit else {
            return match display_unit {
                Some(display_unit) => Err(DescriptionError::DisplayUnitWithoutUnit {
                    variable,
                    display_unit,
                }),
                None => Ok(()),
            };
        };
        let (position, definition) = UNITS
            .iter()
            .enumerate()
            .find(|(_, known)| known.name == unit)
            .ok_or(DescriptionError::UnknownUnit { variable, unit })?;
        if let Some(display_unit) = display_unit {
            if definition.display_unit(display_unit).is_none() {
                return Err(DescriptionError::UnknownDisplayUnit {
                    variable,
                    unit,
                    display_unit,
                });
            }
        }
        if let Some(used) = self.units_used.get_mut(position) {
            *used = true;
        }
        Ok(())
    }

    /// The used units, in the table's order.
    fn unit_definitions(&self) -> Result<Option<xml::UnitDefinitions>, DescriptionError> {
        let mut units = Vec::new();
        for (definition, _) in UNITS.iter().zip(&self.units_used).filter(|(_, &used)| used) {
            units.push(unit_element(definition)?);
        }
        Ok((!units.is_empty()).then_some(xml::UnitDefinitions { units }))
    }

    /// The used enumeration types, in declaration order.
    fn type_definitions(&self) -> Option<xml::TypeDefinitions> {
        let simple_types: Vec<_> = self
            .enumeration_types
            .iter()
            .zip(&self.types_used)
            .filter(|(_, &used)| used)
            .map(|(enumeration, _)| xml::SimpleType {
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
}

fn unit_element(definition: &'static UnitDefinition) -> Result<xml::Unit, DescriptionError> {
    let exponent = |e: i32| (e != 0).then_some(e);
    let base = definition.base;
    let mut display_units = Vec::with_capacity(definition.display_units.len());
    for display in definition.display_units {
        let non_finite = || DescriptionError::InvalidUnitDefinition {
            unit: definition.name,
            reason: "a display unit's factor or offset is NaN or infinite",
        };
        display_units.push(xml::DisplayUnit {
            name: display.name,
            factor: format_f64(display.factor).ok_or_else(non_finite)?,
            offset: if display.offset == 0.0 {
                None
            } else {
                Some(format_f64(display.offset).ok_or_else(non_finite)?)
            },
        });
    }
    Ok(xml::Unit {
        name: definition.name,
        base_unit: xml::BaseUnit {
            kg: exponent(base.kg),
            m: exponent(base.m),
            s: exponent(base.s),
            a: exponent(base.a),
            k: exponent(base.k),
            mol: exponent(base.mol),
            cd: exponent(base.cd),
            rad: exponent(base.rad),
        },
        display_units,
    })
}

/// Text of a bound or start already known to be finite, for error messages.
fn real_text(value: f64) -> String {
    format_f64(value).unwrap_or_else(|| value.to_string())
}

fn check_range<T: PartialOrd + Copy>(
    variable: &'static str,
    min: Option<T>,
    max: Option<T>,
    text: impl Fn(T) -> String,
) -> Result<(), DescriptionError> {
    match (min, max) {
        (Some(min), Some(max)) if min > max => Err(DescriptionError::EmptyRange {
            variable,
            min: text(min),
            max: text(max),
        }),
        _ => Ok(()),
    }
}

/// FMI 2.0 requires `min <= start <= max`.
fn check_start<T: PartialOrd + Copy>(
    variable: &'static str,
    start: T,
    min: Option<T>,
    max: Option<T>,
    text: impl Fn(T) -> String,
) -> Result<(), DescriptionError> {
    let below = min.is_some_and(|min| start < min);
    let above = max.is_some_and(|max| start > max);
    if below || above {
        return Err(DescriptionError::StartOutOfRange {
            variable,
            start: text(start),
            min: min.map(&text),
            max: max.map(&text),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::DefaultExperiment;

    fn experiment(start_time: f64, stop_time: f64, step_size: f64) -> DefaultExperiment {
        DefaultExperiment {
            start_time,
            stop_time,
            step_size,
        }
    }

    #[test]
    fn default_experiment_must_be_a_forward_run_with_a_positive_step() {
        let written = default_experiment(experiment(0.0, 40.0, 1e-3)).expect("valid");
        assert_eq!(
            (written.start_time, written.stop_time, written.step_size),
            ("0".into(), "40".into(), "0.001".into())
        );
        for bad in [
            experiment(1.0, 1.0, 1e-3),
            experiment(0.0, 1.0, 0.0),
            experiment(0.0, 1.0, -1e-3),
            experiment(f64::NAN, 1.0, 1e-3),
            experiment(0.0, f64::INFINITY, 1e-3),
        ] {
            assert!(
                matches!(
                    default_experiment(bad),
                    Err(DescriptionError::InvalidDefaultExperiment { .. })
                ),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn enumeration_types_need_unique_named_items() {
        const GOOD: EnumerationType = EnumerationType {
            name: "Mode",
            description: "",
            items: &[("joint", 1, ""), ("cascade", 2, "")],
        };
        assert_eq!(check_enumeration_types(&[GOOD]), Ok(()));
        let bad: [&'static [EnumerationType]; 5] = [
            &[GOOD, GOOD],
            &[EnumerationType { items: &[], ..GOOD }],
            &[EnumerationType {
                items: &[("a", 1, ""), ("b", 1, "")],
                ..GOOD
            }],
            &[EnumerationType {
                items: &[("a", 1, ""), ("a", 2, "")],
                ..GOOD
            }],
            &[EnumerationType {
                items: &[("", 1, "")],
                ..GOOD
            }],
        ];
        for types in bad {
            assert!(
                matches!(
                    check_enumeration_types(types),
                    Err(DescriptionError::InvalidEnumerationType {
                        type_name: "Mode",
                        ..
                    })
                ),
                "{:?}",
                types.iter().map(|t| t.items).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn text_xml_cannot_carry_is_refused() {
        assert_eq!(check_text("x", "tab\tnewline\n \u{e9}\u{1F600}"), Ok(()));
        for bad in ["bell\u{7}", "nul\0", "\u{FFFF}"] {
            assert!(check_text("x", bad).is_err(), "{bad:?}");
        }
    }
}
