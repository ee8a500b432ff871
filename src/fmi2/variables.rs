//! Variable declarations: one entry per FMU variable, the single source of its metadata and
//! of its accessors.
//!
//! The value reference of a variable is its index in the model's table, so it cannot drift
//! away from the declaration; the committed modelDescription.xml (checked by a test) makes
//! any renumbering visible.

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The type of a variable and how to read and write it on a model `M`.
///
/// Setters write only; validation of the new value's meaning happens when the model is
/// (re)initialised or told that a tunable parameter changed, so a setter cannot fail.
pub enum VariableKind<M> {
    Real {
        /// A unit name from the FMI layer's unit table (`m`, `rad`, `V`, ...).
        unit: Option<&'static str>,
        /// `deg` for angles; must be a display unit the unit table defines for `unit`.
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
        /// The element of [`crate::fmi2::FmuModel::real_slots`] that holds the value, if the
        /// model keeps it there: the FMI layer then reads and writes that element itself,
        /// without calling `get` or `set`, which must read and write the same element (the
        /// adapters' `declare` helpers build all three from one index). For the values a
        /// master sets every communication step.
        slot: Option<usize>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    /// An FMI Enumeration, read and written with fmi2Get/SetInteger.
    Enumeration {
        /// The name of one of the model's [`crate::fmi2::EnumerationType`]s.
        type_name: &'static str,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
}

/// One FMU variable.
pub struct Variable<M> {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` where FMI 2.0 forbids the attribute (inputs, independent) or uses its default.
    pub initial: Option<Initial>,
    pub kind: VariableKind<M>,
}
