//! `--set NAME=VALUE`: a parameter of an FMU set by its FMI name, through the FMU's own
//! declaration (its setter, its type, its declared `min`/`max`), so the names, the types and
//! the meanings are exactly the FMU's and nothing here restates them.

use std::marker::PhantomData;

use pneumatic_platform::fmi::{
    check_value, Causality, FmuModel, ValueRefusal, Variable, VariableKind,
};

/// `NAME=VALUE` as given, split at the first `=`.
#[derive(Clone, Debug)]
pub struct Assignment {
    pub name: String,
    pub value: String,
}

impl Assignment {
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() => Ok(Self {
                name: name.trim().to_owned(),
                value: value.trim().to_owned(),
            }),
            _ => Err("expected NAME=VALUE, e.g. stroke=0.5 or K_I[3]=2".into()),
        }
    }
}

/// A value typed as its variable declares.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// A parameter of `M` and the value to give it, checked against its declaration.
pub struct Setting<M> {
    index: usize,
    value: Value,
    model: PhantomData<fn() -> M>,
}

// By hand: a derive would require `M: Clone`.
impl<M> Clone for Setting<M> {
    fn clone(&self) -> Self {
        Self {
            index: self.index,
            value: self.value,
            model: PhantomData,
        }
    }
}

impl<M: FmuModel> std::fmt::Debug for Setting<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={:?}", M::variables()[self.index].name, self.value)
    }
}

impl<M: FmuModel> Setting<M> {
    /// The setting of `assignment` on `M`: `None` if `M` declares no such parameter; an
    /// error if the value does not have the declared type (or, for an Integer, lies outside
    /// its `min`/`max`).
    pub fn parse(assignment: &Assignment) -> Option<Result<Self, String>> {
        let index = M::variables().iter().position(|v| {
            v.name == assignment.name && v.causality == Causality::Parameter && settable(v)
        })?;
        let variable = &M::variables()[index];
        Some(typed_value(variable, &assignment.value).map(|value| Self {
            index,
            value,
            model: PhantomData,
        }))
    }

    /// Whether a Real value passes the FMI layer's own check ([`check_value`]: finite,
    /// within its declared `min` and `max`). Checked after the model validated its
    /// parameters: a value the model refuses gets the model's message ("must be finite
    /// and > 0"), which says more than the bounds (the declared `min` of a length is 0,
    /// which the model refuses too). Integers are checked when parsed, as their setters
    /// cannot hold a value out of range.
    pub fn check_range(&self) -> Result<(), String> {
        let variable = &M::variables()[self.index];
        match self.value {
            Value::Real(_) => checked(variable, self.value),
            _ => Ok(()),
        }
    }

    /// Writes the value through the declaration's setter.
    pub fn apply(&self, model: &mut M) {
        let variable = &M::variables()[self.index];
        match (&variable.kind, self.value) {
            (VariableKind::Real { set: Some(set), .. }, Value::Real(v)) => set.write(model, v),
            (VariableKind::Integer { set: Some(set), .. }, Value::Integer(v))
            | (VariableKind::Enumeration { set: Some(set), .. }, Value::Integer(v)) => {
                set.write(model, v)
            }
            (VariableKind::Boolean { set: Some(set), .. }, Value::Boolean(v)) => {
                set.write(model, v)
            }
            // `parse` typed the value from this declaration.
            _ => unreachable!("a setting typed from its own declaration"),
        }
    }
}

/// The settable parameters of `M`, by name.
pub fn names<M: FmuModel>() -> impl Iterator<Item = &'static str> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Parameter && settable(v))
        .map(|v| v.name)
}

fn settable<M>(variable: &Variable<M>) -> bool {
    match &variable.kind {
        VariableKind::Real { set, .. } => set.is_some(),
        VariableKind::Integer { set, .. } | VariableKind::Enumeration { set, .. } => set.is_some(),
        VariableKind::Boolean { set, .. } => set.is_some(),
    }
}

fn typed_value<M: FmuModel>(variable: &Variable<M>, text: &str) -> Result<Value, String> {
    let name = variable.name;
    match &variable.kind {
        VariableKind::Real { .. } => {
            // The range is checked after the model's own validation (see
            // `Setting::check_range`), whose message says more than the bounds.
            let v: f64 = text
                .parse()
                .map_err(|_| format!("{name}: '{text}' is not a number"))?;
            Ok(Value::Real(v))
        }
        VariableKind::Integer { .. } | VariableKind::Enumeration { .. } => {
            let v = parse_integer(name, text)?;
            checked(variable, Value::Integer(v))?;
            Ok(Value::Integer(v))
        }
        VariableKind::Boolean { .. } => match text {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(format!("{name}: '{text}' is not a Boolean (true or false)")),
        },
    }
}

fn parse_integer(name: &str, text: &str) -> Result<i32, String> {
    text.parse()
        .map_err(|_| format!("{name}: '{text}' is not an integer (the parameter is an Integer)"))
}

/// The FMI layer's check of `value` for `variable` ([`check_value`]), its refusal worded
/// for the command line: the declared range, or the items an Enumeration takes.
fn checked<M: FmuModel>(variable: &Variable<M>, value: Value) -> Result<(), String> {
    let (name, model) = (variable.name, M::MODEL_IDENTIFIER);
    let types = M::enumeration_types();
    let (v, verdict) = match value {
        Value::Real(v) => (v.to_string(), check_value(&variable.kind, v, types)),
        Value::Integer(v) => (v.to_string(), check_value(&variable.kind, v, types)),
        Value::Boolean(_) => return Ok(()),
    };
    let Err(why) = verdict else {
        return Ok(());
    };
    Err(match why {
        ValueRefusal::NotFinite => format!("{name} = {v} is not a finite number"),
        ValueRefusal::BelowMin(range) | ValueRefusal::AboveMax(range) => {
            let bound = |b: Option<f64>| b.map_or_else(|| "none".to_owned(), |b| b.to_string());
            format!(
                "{name} = {v} is outside the range {model} declares (min {}, max {})",
                bound(range.min),
                bound(range.max)
            )
        }
        ValueRefusal::NotAnItem(type_name) => {
            let items = types
                .iter()
                .find(|t| t.name == type_name)
                .map_or(&[][..], |t| t.items);
            let allowed: Vec<String> = items
                .iter()
                .map(|(n, value, _)| format!("{value} ({n})"))
                .collect();
            format!("{name} = {v}: {model} declares only {}", allowed.join(", "))
        }
    })
}

/// The message for a name no FMU of the command declares, with the closest names.
/// `none_has` says who lacks it: "MotionCueing has no parameter".
pub fn unknown(name: &str, none_has: &str, candidates: &[&'static str]) -> String {
    let close = closest(name, candidates);
    let hint = if close.is_empty() {
        "the parameters are listed in the FMUs' modelDescription.xml and documentation".to_owned()
    } else {
        format!("did you mean {}?", close.join(", "))
    };
    format!("{none_has} '{name}'; {hint}")
}

/// Up to three names within a small edit distance of `name` (case ignored), closest first.
fn closest(name: &str, candidates: &[&'static str]) -> Vec<&'static str> {
    let wanted = name.to_lowercase();
    let limit = (wanted.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &'static str)> = candidates
        .iter()
        .map(|c| (edit_distance(&wanted, &c.to_lowercase()), *c))
        .filter(|(d, _)| *d <= limit)
        .collect();
    scored.sort();
    scored.dedup_by_key(|(_, c)| *c);
    scored.into_iter().take(3).map(|(_, c)| c).collect()
}

/// Levenshtein distance, by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != *cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_names_are_found_by_edit_distance_ignoring_case() {
        let names = ["stroke", "home_stroke", "K_I[1]", "K_I[3]", "payload"];
        assert_eq!(closest("strok", &names), ["stroke"]);
        assert_eq!(closest("k_i[3]", &names)[0], "K_I[3]");
        assert!(closest("zzzzzzzz", &names).is_empty());
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
