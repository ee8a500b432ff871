//! A declaration's typed attributes (unit, display unit, bounds, start) as both standards write
//! them, checked against FMI's rules, and the unit and enumeration-type definitions they use.
//!
//! The start value is read from `M::new_default()`, so defaults are written down only once;
//! bounds and starts must be finite, `min <= start <= max` (FMI 2.0 and 3.0 alike), and an
//! enumeration's start must be one of its items.

use crate::fmi::number::format_f64;
use crate::fmi::units::{UnitDefinition, UNITS};
use crate::fmi::{EnumerationType, Variable, VariableKind};

use super::common::{self as xml, UnitDefinitions};
use super::DescriptionError;

/// The typed attributes of one scalar, formatted; `start` is `None` where FMI forbids it.
#[derive(Clone, Debug, PartialEq)]
pub enum Attributes {
    Real {
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<String>,
        max: Option<String>,
        start: Option<String>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
        start: Option<i32>,
    },
    Enumeration {
        declared_type: &'static str,
        start: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
}

impl Attributes {
    /// The start value as the schema's lexical form (`xs:double`, `xs:int`, `xs:boolean`).
    pub fn start_text(&self) -> Option<String> {
        match self {
            Attributes::Real { start, .. } => start.clone(),
            Attributes::Integer { start, .. } | Attributes::Enumeration { start, .. } => {
                start.map(|v| v.to_string())
            }
            Attributes::Boolean { start } => start.map(|v| v.to_string()),
        }
    }
}

/// Builds attributes and remembers which units and enumeration types they use, so only those
/// are defined.
pub struct Definitions {
    enumeration_types: &'static [EnumerationType],
    units_used: Vec<bool>,
    types_used: Vec<bool>,
}

impl Definitions {
    pub fn new(enumeration_types: &'static [EnumerationType]) -> Self {
        Self {
            enumeration_types,
            units_used: vec![false; UNITS.len()],
            types_used: vec![false; enumeration_types.len()],
        }
    }

    /// The checked attributes of `variable`, with its start read from `model` when `with_start`.
    pub fn attributes<M>(
        &mut self,
        variable: &Variable<M>,
        model: &M,
        with_start: bool,
    ) -> Result<Attributes, DescriptionError> {
        let name = variable.name;
        Ok(match &variable.kind {
            VariableKind::Real {
                unit,
                display_unit,
                min,
                max,
                get,
                ..
            } => {
                self.use_unit(name, *unit, *display_unit)?;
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
                Attributes::Real {
                    unit: *unit,
                    display_unit: *display_unit,
                    min: min_text,
                    max: max_text,
                    start,
                }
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
                Attributes::Integer {
                    min: *min,
                    max: *max,
                    start,
                }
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
                Attributes::Enumeration {
                    declared_type: type_name,
                    start,
                }
            }
            VariableKind::Boolean { get, .. } => Attributes::Boolean {
                start: with_start.then(|| get.read(model)),
            },
        })
    }

    /// Checks that `unit` is in the unit table and `display_unit` one of its display units, and
    /// marks the unit used.
    pub fn use_unit(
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

    /// The used units, in the table's order; `None` when no variable has a unit.
    pub fn unit_definitions(&self) -> Result<Option<UnitDefinitions>, DescriptionError> {
        let mut units = Vec::new();
        for (definition, _) in UNITS.iter().zip(&self.units_used).filter(|(_, &used)| used) {
            units.push(unit_element(definition)?);
        }
        Ok((!units.is_empty()).then_some(UnitDefinitions { units }))
    }

    /// The used enumeration types, in declaration order.
    pub fn used_enumeration_types(&self) -> impl Iterator<Item = &'static EnumerationType> + '_ {
        self.enumeration_types
            .iter()
            .zip(&self.types_used)
            .filter(|(_, &used)| used)
            .map(|(enumeration, _)| enumeration)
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

/// FMI requires `min <= start <= max`.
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
