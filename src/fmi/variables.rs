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

/// How a variable of type `T` is read from a model `M`.
pub enum Getter<M, T> {
    /// A function of the model: what a model's own declarations use.
    Fn(fn(&M) -> T),
    /// A function of the model and an index it passes along: what a table built at run time
    /// uses, where a plain `fn` could not tell which variable it reads (a composed model's
    /// variables, each read through one of its parts' declarations; see
    /// [`crate::fmi::compose`]).
    Indexed(fn(&M, usize) -> T, usize),
}

impl<M, T> Getter<M, T> {
    #[inline]
    pub fn read(&self, model: &M) -> T {
        match *self {
            Getter::Fn(get) => get(model),
            Getter::Indexed(get, index) => get(model, index),
        }
    }
}

impl<M, T> Clone for Getter<M, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, T> Copy for Getter<M, T> {}

/// How a variable of type `T` is written to a model `M`; the counterpart of [`Getter`].
pub enum Setter<M, T> {
    Fn(fn(&mut M, T)),
    Indexed(fn(&mut M, usize, T), usize),
}

impl<M, T> Setter<M, T> {
    #[inline]
    pub fn write(&self, model: &mut M, value: T) {
        match *self {
            Setter::Fn(set) => set(model, value),
            Setter::Indexed(set, index) => set(model, index, value),
        }
    }
}

impl<M, T> Clone for Setter<M, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, T> Copy for Setter<M, T> {}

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
        /// Whether the model refuses `min` itself (`> min`, a strict bound such as a length's
        /// `> 0`). FMI 2.0 bounds are inclusive, so the XML declares `min` alone and fmi2SetReal
        /// accepts it; the model refuses it at initialization. The documentation page and the
        /// FMI layer's refusal messages state the strictness from here.
        min_exclusive: bool,
        get: Getter<M, f64>,
        set: Option<Setter<M, f64>>,
        /// The element of [`crate::fmi::FmuModel::real_slots`] that holds the value, if the
        /// model keeps it there: the FMI layer then reads and writes that element itself,
        /// without calling `get` or `set`, which must read and write the same element (the
        /// adapters' `declare` helpers build all three from one index). For the values a
        /// master sets every communication step.
        slot: Option<usize>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
        get: Getter<M, i32>,
        set: Option<Setter<M, i32>>,
    },
    /// An FMI Enumeration, read and written with fmi2Get/SetInteger.
    Enumeration {
        /// The name of one of the model's [`crate::fmi::EnumerationType`]s.
        type_name: &'static str,
        get: Getter<M, i32>,
        set: Option<Setter<M, i32>>,
    },
    Boolean {
        get: Getter<M, bool>,
        set: Option<Setter<M, bool>>,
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

// By hand: a derive would require `M: Copy`, yet only accessors of `M` are copied. Copy so
// that a composed model's table can be computed by a `const fn` (see [`crate::fmi::compose`]).
impl<M> Clone for VariableKind<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for VariableKind<M> {}

impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Variable<M> {}
