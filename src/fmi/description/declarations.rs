//! The checks of a model's declarations that do not depend on the standard written: the model's
//! identity, each variable's name and texts, the enumeration types and the default experiment.
//! Both backends run them in the same order, so a model is refused by both for the same reason.

use std::collections::HashSet;

use crate::fmi::number::format_f64;
use crate::fmi::{Causality, EnumerationType, FmuModel, Variable};

use super::common::DefaultExperiment;
use super::names::{check_structured_name, is_c_identifier};
use super::DescriptionError;

/// The generating tool, versioned so the GUID and the instantiation token also change with the
/// crate.
pub fn generation_tool() -> String {
    format!("pneumatic-platform {}", env!("CARGO_PKG_VERSION"))
}

/// The modelIdentifier (a C identifier), the description's text and the enumeration types.
pub fn check_model<M: FmuModel>() -> Result<(), DescriptionError> {
    if !is_c_identifier(M::MODEL_IDENTIFIER) {
        return Err(DescriptionError::InvalidModelIdentifier {
            identifier: M::MODEL_IDENTIFIER,
        });
    }
    check_text("the model description", M::DESCRIPTION)?;
    check_enumeration_types(M::enumeration_types())?;
    if M::variables().is_empty() {
        return Err(DescriptionError::NoVariables);
    }
    Ok(())
}

/// Remembers the names and the independent variable seen so far, to refuse duplicates.
#[derive(Default)]
pub struct NameRegister {
    names: HashSet<&'static str>,
    independent: Option<&'static str>,
}

impl NameRegister {
    /// Takes `name` (a name the model does not declare, such as FMI 3.0's `time`) as already
    /// declared, with `causality`.
    pub fn reserve(&mut self, name: &'static str, causality: Causality) {
        self.names.insert(name);
        if causality == Causality::Independent {
            self.independent = Some(name);
        }
    }

    /// Checks one declaration's name (structured, unique), its description and that it is not
    /// a second independent variable, and registers it.
    pub fn check<M>(&mut self, variable: &Variable<M>) -> Result<(), DescriptionError> {
        self.check_name(variable.name)?;
        check_text(
            &format!("the description of {}", variable.name),
            variable.description,
        )?;
        if variable.causality == Causality::Independent {
            if let Some(first) = self.independent {
                return Err(DescriptionError::MultipleIndependentVariables {
                    first,
                    second: variable.name,
                });
            }
            self.independent = Some(variable.name);
        }
        Ok(())
    }

    /// Checks that `name` is a valid structured name, unique so far, and registers it.
    pub fn check_name(&mut self, name: &'static str) -> Result<(), DescriptionError> {
        check_structured_name(name).map_err(|reason| DescriptionError::InvalidVariableName {
            variable: name,
            reason,
        })?;
        if !self.names.insert(name) {
            return Err(DescriptionError::DuplicateVariableName { variable: name });
        }
        Ok(())
    }
}

/// The `DefaultExperiment` element: a forward run with a positive step, every number finite.
pub fn default_experiment(
    experiment: crate::fmi::DefaultExperiment,
) -> Result<DefaultExperiment, DescriptionError> {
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
    Ok(DefaultExperiment {
        start_time,
        stop_time,
        step_size,
    })
}

/// Refuses characters XML 1.0 cannot carry (C0 controls other than tab, LF, CR; U+FFFE/FFFF).
pub fn check_text(context: &str, text: &str) -> Result<(), DescriptionError> {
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

/// Names present, unique and writable; items present, with unique names and values.
pub fn check_enumeration_types(types: &'static [EnumerationType]) -> Result<(), DescriptionError> {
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
            return Err(invalid("has no items; FMI needs at least one".into()));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::DefaultExperiment as Experiment;

    fn experiment(start_time: f64, stop_time: f64, step_size: f64) -> Experiment {
        Experiment {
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
