//! Short constructors for variable declarations, so each adapter's table reads as a list of
//! variables rather than a wall of struct literals.

use crate::fmi::{
    Causality, FmuModel, Getter, Initial, Setter, Variability, Variable, VariableKind,
};
use crate::kinematics::GeometryParams;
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

/// A Boolean parameter fixed after initialization.
pub const fn boolean_parameter<M>(
    name: &'static str,
    description: &'static str,
    get: fn(&M) -> bool,
    set: fn(&mut M, bool),
) -> Variable<M> {
    Variable {
        name,
        description,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        kind: VariableKind::Boolean {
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

/// A model that holds the platform's nominal geometry as parameters: the controller (for
/// its inverse kinematics) and MotionCueing (for its workspace guard) declare it through
/// [`nominal_geometry`], so both state it the same way and it is written once.
pub trait NominalGeometry {
    fn nominal_geometry(&self) -> &GeometryParams;
    fn nominal_geometry_mut(&mut self) -> &mut GeometryParams;
}

/// How many variables [`nominal_geometry`] declares.
pub const NOMINAL_GEOMETRY_LEN: usize = 8;

/// The nominal geometry's parameters; `stroke` is the description of `stroke`, which says
/// what the model does with it.
#[rustfmt::skip]
pub const fn nominal_geometry<M: NominalGeometry>(
    stroke: &'static str,
) -> [Variable<M>; NOMINAL_GEOMETRY_LEN] {
    [
        within(Range::POSITIVE, parameter("base_radius", "Nominal radius of the circle of base joints", "m",
            |m: &M| m.nominal_geometry().base_radius, |m: &mut M, v| m.nominal_geometry_mut().base_radius = v)),
        within(Range::POSITIVE, parameter("platform_radius", "Nominal radius of the circle of platform joints", "m",
            |m: &M| m.nominal_geometry().platform_radius,
            |m: &mut M, v| m.nominal_geometry_mut().platform_radius = v)),
        parameter("azimuth[1]", "Azimuth of leg 1 about z", "rad",
            |m: &M| m.nominal_geometry().azimuth[0], |m: &mut M, v| m.nominal_geometry_mut().azimuth[0] = v),
        parameter("azimuth[2]", "Azimuth of leg 2 about z", "rad",
            |m: &M| m.nominal_geometry().azimuth[1], |m: &mut M, v| m.nominal_geometry_mut().azimuth[1] = v),
        parameter("azimuth[3]", "Azimuth of leg 3 about z", "rad",
            |m: &M| m.nominal_geometry().azimuth[2], |m: &mut M, v| m.nominal_geometry_mut().azimuth[2] = v),
        within(Range::POSITIVE, parameter("l_min", "Nominal pin-to-pin length at zero stroke", "m",
            |m: &M| m.nominal_geometry().l_min, |m: &mut M, v| m.nominal_geometry_mut().l_min = v)),
        within(Range::POSITIVE, parameter("stroke", stroke, "m",
            |m: &M| m.nominal_geometry().stroke, |m: &mut M, v| m.nominal_geometry_mut().stroke = v)),
        within(Range::NON_NEGATIVE, parameter("home_stroke", "Stroke of every leg at the home pose (heave = 0)", "m",
            |m: &M| m.nominal_geometry().home_stroke, |m: &mut M, v| m.nominal_geometry_mut().home_stroke = v)),
    ]
}

/// `parts` one after the other, as one table of `N` variables (`N` their total length), so
/// that a table can include declarations made elsewhere ([`nominal_geometry`]).
pub const fn concat<M, const N: usize>(parts: &[&[Variable<M>]]) -> [Variable<M>; N] {
    let mut table = [const { placeholder::<M>() }; N];
    let mut n = 0;
    let mut p = 0;
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            assert!(n < N, "concat: more variables than the table's length");
            table[n] = parts[p][i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "concat: fewer variables than the table's length");
    table
}

/// What [`concat`] fills its table with before it copies the parts in (all overwritten).
const fn placeholder<M>() -> Variable<M> {
    Variable {
        name: "",
        description: "",
        causality: Causality::Local,
        variability: Variability::Constant,
        initial: None,
        kind: VariableKind::Boolean {
            get: Getter::Fn(|_| false),
            set: None,
        },
    }
}
