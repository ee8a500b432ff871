//! Short constructors for variable declarations, so each adapter's table reads as a list of
//! variables rather than a wall of struct literals.

use crate::fmi::{
    Causality, FmuModel, Getter, Initial, Setter, Variability, Variable, VariableKind,
};
use crate::params::Range;

/// A Real with a getter and an optional setter; `unit` "" means dimensionless (no unit).
/// Angles and angular rates (`rad`, `rad/s`, `rad/s2`) are displayed in degrees.
#[allow(clippy::too_many_arguments)]
const fn real<M>(
    name: &'static str,
    description: &'static str,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    unit: &'static str,
    get: fn(&M) -> f64,
    set: Option<fn(&mut M, f64)>,
) -> Variable<M> {
    let display_unit = match unit.as_bytes() {
        b"rad" => Some("deg"),
        b"rad/s" => Some("deg/s"),
        b"rad/s2" => Some("deg/s2"),
        _ => None,
    };
    Variable {
        name,
        description,
        causality,
        variability,
        initial,
        kind: VariableKind::Real {
            unit: if unit.is_empty() { None } else { Some(unit) },
            display_unit,
            min: None,
            max: None,
            min_exclusive: false,
            get: Getter::Fn(get),
            set: match set {
                Some(set) => Some(Setter::Fn(set)),
                None => None,
            },
            slot: None,
        },
    }
}

/// A continuous Real input; angles (unit `rad`) get `displayUnit="deg"`.
pub const fn input<M>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    real(
        name,
        description,
        Causality::Input,
        Variability::Continuous,
        None,
        unit,
        get,
        Some(set),
    )
}

/// A continuous Real input kept in element `I` of the model's
/// [`FmuModel::real_slots`](crate::fmi::FmuModel::real_slots), which the FMI layer writes in
/// place; its getter and setter access the same element.
pub const fn slot_input<M: FmuModel, const I: usize>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
) -> Variable<M> {
    let mut variable = input(
        name,
        description,
        unit,
        read_slot::<M, I>,
        write_slot::<M, I>,
    );
    if let VariableKind::Real { slot, .. } = &mut variable.kind {
        *slot = Some(I);
    }
    variable
}

/// Element `I` of the model's slots (0 if it has none that long, which a test rules out).
fn read_slot<M: FmuModel, const I: usize>(model: &M) -> f64 {
    model.real_slots().get(I).copied().unwrap_or_default()
}

fn write_slot<M: FmuModel, const I: usize>(model: &mut M, value: f64) {
    if let Some(slot) = model.real_slots_mut().get_mut(I) {
        *slot = value;
    }
}

/// A continuous Real output computed by the model.
pub const fn output<M>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M) -> f64,
) -> Variable<M> {
    real(
        name,
        description,
        Causality::Output,
        Variability::Continuous,
        Some(Initial::Calculated),
        unit,
        get,
        None,
    )
}

/// A Real parameter fixed after initialization.
pub const fn parameter<M>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    real(
        name,
        description,
        Causality::Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        unit,
        get,
        Some(set),
    )
}

/// A Real parameter that may change between communication steps.
pub const fn tunable<M>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    real(
        name,
        description,
        Causality::Parameter,
        Variability::Tunable,
        Some(Initial::Exact),
        unit,
        get,
        Some(set),
    )
}

/// A Real computed from parameters at initialization.
pub const fn calculated_parameter<M>(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    get: fn(&M) -> f64,
) -> Variable<M> {
    real(
        name,
        description,
        Causality::CalculatedParameter,
        Variability::Fixed,
        Some(Initial::Calculated),
        unit,
        get,
        None,
    )
}

/// An Integer parameter fixed after initialization.
pub const fn integer_parameter<M>(
    name: &'static str,
    description: &'static str,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    Variable {
        name,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        kind: VariableKind::Integer {
            min: None,
            max: None,
            get: Getter::Fn(get),
            set: Some(Setter::Fn(set)),
        },
    }
}

/// An Integer parameter fixed after initialization whose values lie in `range` (declared as
/// `min`/`max`, so the FMI layer refuses others before the setter runs).
pub const fn bounded_integer_parameter<M>(
    name: &'static str,
    description: &'static str,
    range: (i32, i32),
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    let mut variable = integer_parameter(name, description, get, set);
    if let VariableKind::Integer { min, max, .. } = &mut variable.kind {
        *min = Some(range.0);
        *max = Some(range.1);
    }
    variable
}

/// `variable` (a Real) declared with the bounds of `range` as `min`/`max`: the range the
/// model's validation checks (the same constant), so the FMI layer refuses values outside
/// it before the setter runs and importers show it. A strict lower bound (`> 0`) is
/// declared as its inclusive limit (`min="0"`): FMI 2.0 has no exclusive bounds; the
/// declaration keeps the strictness (`min_exclusive`) for the documentation page and the
/// FMI layer's messages.
pub const fn within<M>(range: Range, mut variable: Variable<M>) -> Variable<M> {
    if let VariableKind::Real {
        min,
        max,
        min_exclusive,
        ..
    } = &mut variable.kind
    {
        *min = range.min;
        *max = range.max;
        *min_exclusive = range.min_exclusive;
    }
    variable
}
