//! Which variable may be written in which state (FMI 2.0 §4.2.4, footnotes of the state
//! table), and the checks of a new value against its declaration.

use std::fmt;

use super::accessors::{Accessor, Accessors};
use super::call_error::ScalarValue;
use super::set_plan::{SetPlan, SetPlans};
use super::state_machine::State;
use super::{
    Causality, EnumerationType, FmuModel, Getter, Initial, Setter, Variability, Variable,
    VariableKind,
};

/// The `initial` attribute in force: the declared one, or the standard's default for the
/// causality and variability (FMI 2.0 §2.2.7). `None` for inputs and the independent
/// variable, which have no `initial`.
pub fn effective_initial<M>(variable: &Variable<M>) -> Option<Initial> {
    if variable.initial.is_some() {
        return variable.initial;
    }
    match (variable.causality, variable.variability) {
        (Causality::Input | Causality::Independent, _) => None,
        (_, Variability::Constant) | (Causality::Parameter, _) => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    }
}

/// Why a variable cannot be written now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteRefusal {
    Constant,
    /// Outputs, calculated parameters, the independent variable: the model computes them.
    Computed(Causality),
    /// A local whose initial value the model calculates.
    CalculatedLocal,
    /// `initial="approx"` in initialization mode.
    ApproxInInitialization,
    /// A fixed parameter or another non-input after initialization.
    NotTunable,
    /// The declaration has no setter (a mistake in the model's table).
    NoSetter,
}

impl fmt::Display for WriteRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteRefusal::Constant => f.write_str("it is a constant"),
            WriteRefusal::Computed(causality) => {
                write!(f, "its causality is {causality:?}: the model computes it")
            }
            WriteRefusal::CalculatedLocal => {
                f.write_str("it is a local variable whose initial value the model calculates")
            }
            WriteRefusal::ApproxInInitialization => f.write_str(
                "its initial value is only a guess (initial=\"approx\"), which can be set \
                 before fmi2EnterInitializationMode only",
            ),
            WriteRefusal::NotTunable => {
                f.write_str("after initialization only inputs and tunable parameters can be set")
            }
            WriteRefusal::NoSetter => f.write_str("the model provides no setter for it"),
        }
    }
}

/// Whether `variable` may be written in `state` (which must be one where fmi2SetXXX is
/// allowed at all):
/// - Instantiated: inputs, and variables with `initial` exact or approx;
/// - InitializationMode: inputs, and variables with `initial` exact;
/// - Stepping: inputs, and tunable parameters.
pub fn check_writable<M>(variable: &Variable<M>, state: State) -> Result<(), WriteRefusal> {
    if variable.variability == Variability::Constant {
        return Err(WriteRefusal::Constant);
    }
    match variable.causality {
        Causality::Output | Causality::CalculatedParameter | Causality::Independent => {
            return Err(WriteRefusal::Computed(variable.causality));
        }
        Causality::Input | Causality::Parameter | Causality::Local => {}
    }
    let is_input = variable.causality == Causality::Input;
    let initial = effective_initial(variable);
    let allowed = match state {
        State::Instantiated => {
            is_input || matches!(initial, Some(Initial::Exact | Initial::Approx))
        }
        State::InitializationMode => is_input || initial == Some(Initial::Exact),
        _ => {
            is_input
                || (variable.causality == Causality::Parameter
                    && variable.variability == Variability::Tunable)
        }
    };
    if !allowed {
        return Err(match (state, initial) {
            (State::Instantiated | State::InitializationMode, Some(Initial::Calculated)) => {
                WriteRefusal::CalculatedLocal
            }
            (State::InitializationMode, _) => WriteRefusal::ApproxInInitialization,
            _ => WriteRefusal::NotTunable,
        });
    }
    if has_setter(&variable.kind) {
        Ok(())
    } else {
        Err(WriteRefusal::NoSetter)
    }
}

fn has_setter<M>(kind: &VariableKind<M>) -> bool {
    match kind {
        VariableKind::Real { set, .. } => set.is_some(),
        VariableKind::Integer { set, .. } => set.is_some(),
        VariableKind::Enumeration { set, .. } => set.is_some(),
        VariableKind::Boolean { set, .. } => set.is_some(),
    }
}

/// Why a value does not fit its declaration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ValueRefusal {
    NotFinite,
    /// Below the declared `min`; the whole declared range, for the message.
    BelowMin(DeclaredRange),
    /// Above the declared `max`; the whole declared range, for the message.
    AboveMax(DeclaredRange),
    /// Not an item of the named enumeration type (or the type is not declared).
    NotAnItem(&'static str),
}

/// A variable's declared `min`/`max`, and whether the model refuses `min` itself: what a
/// refusal states so that the user sees the whole rule, not only the bound crossed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeclaredRange {
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `> min` rather than `>= min` (see [`VariableKind::Real`]'s `min_exclusive`).
    pub min_exclusive: bool,
}

impl DeclaredRange {
    /// No bounds: any finite value.
    pub const UNBOUNDED: DeclaredRange = DeclaredRange {
        min: None,
        max: None,
        min_exclusive: false,
    };
}

impl fmt::Display for DeclaredRange {
    /// `valid: > 0`, `valid: >= 0`, `valid: <= 10`, `valid range [0.5, 2]`, `valid range (0, 2]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_exclusive { "(" } else { "[" };
        let low = if self.min_exclusive { ">" } else { ">=" };
        match (self.min, self.max) {
            (Some(min), Some(max)) => write!(f, "valid range {open}{min}, {max}]"),
            (Some(min), None) => write!(f, "valid: {low} {min}"),
            (None, Some(max)) => write!(f, "valid: <= {max}"),
            (None, None) => f.write_str("valid: any finite value"),
        }
    }
}

impl fmt::Display for ValueRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValueRefusal::NotFinite => f.write_str("the value is not a finite number"),
            ValueRefusal::BelowMin(range) => match range.min {
                Some(min) => write!(f, "the value is below min = {min} ({range})"),
                None => write!(f, "the value is out of range ({range})"),
            },
            ValueRefusal::AboveMax(range) => match range.max {
                Some(max) => write!(f, "the value is above max = {max} ({range})"),
                None => write!(f, "the value is out of range ({range})"),
            },
            ValueRefusal::NotAnItem(type_name) => {
                write!(f, "the value is not an item of the enumeration {type_name}")
            }
        }
    }
}

pub fn check_real(value: f64, range: DeclaredRange) -> Result<(), ValueRefusal> {
    if !value.is_finite() {
        return Err(ValueRefusal::NotFinite);
    }
    check_range(value, range)
}

pub fn check_integer(value: i32, min: Option<i32>, max: Option<i32>) -> Result<(), ValueRefusal> {
    let range = DeclaredRange {
        min: min.map(f64::from),
        max: max.map(f64::from),
        min_exclusive: false,
    };
    check_range(f64::from(value), range)
}

/// FMI 2.0 bounds are inclusive: `min` itself passes here even when the model refuses it.
fn check_range(value: f64, range: DeclaredRange) -> Result<(), ValueRefusal> {
    match (range.min, range.max) {
        (Some(min), _) if value < min => Err(ValueRefusal::BelowMin(range)),
        (_, Some(max)) if value > max => Err(ValueRefusal::AboveMax(range)),
        _ => Ok(()),
    }
}

pub fn check_enumeration(
    value: i32,
    type_name: &'static str,
    types: &[EnumerationType],
) -> Result<(), ValueRefusal> {
    let is_item = types
        .iter()
        .filter(|t| t.name == type_name)
        .any(|t| t.items.iter().any(|&(_, item, _)| item == value));
    if is_item {
        Ok(())
    } else {
        Err(ValueRefusal::NotAnItem(type_name))
    }
}

/// Whether `value` may be written to a variable declared as `kind`: the one range check,
/// which the FMI layer applies before a setter runs (its refusal states the reason) and the
/// command line before it sets a parameter. Reals must be finite and within `min`/`max`
/// (inclusive, as FMI 2.0 declares them), Integers within theirs, Enumerations an item of
/// their type in `types`.
pub fn check_value<M, T: ScalarType>(
    kind: &VariableKind<M>,
    value: T,
    types: &[EnumerationType],
) -> Result<(), ValueRefusal> {
    value.check(T::bounds(kind).unwrap_or(Bounds::Free), types)
}

/// The declared limits a written value must respect.
#[derive(Clone, Copy, Debug)]
pub enum Bounds {
    Real(DeclaredRange),
    Integer { min: Option<i32>, max: Option<i32> },
    Enumeration(&'static str),
    Free,
}

/// The three FMI scalar types the variable table can hold, with their C representation.
pub trait ScalarType: Copy + fmt::Display + 'static {
    /// The type at the ABI.
    type C: Copy;
    /// The declared limits in the form [`ScalarType::fits`] tests with the fewest branches.
    type Limits: Copy;
    /// "Real", "Integer", "Boolean", as in the function names.
    const NAME: &'static str;
    /// This type's table of an instance's accessors.
    fn table<M>(accessors: &Accessors<M>) -> &[Accessor<M, Self>];
    /// The declared slot of a variable of this type, if any (only Reals have slots).
    fn slot<M>(kind: &VariableKind<M>) -> Option<usize>;
    /// The model's values of this type kept in slots.
    fn slots<M: FmuModel>(model: &M) -> &[Self];
    fn slots_mut<M: FmuModel>(model: &mut M) -> &mut [Self];
    /// `bounds` (`None` for a variable of another type, which is never written) as limits.
    fn limits(bounds: Option<Bounds>) -> Self::Limits;
    /// Whether the value may be written: exactly when [`ScalarType::check`] of the
    /// declaration's bounds accepts it, which then says why not.
    fn fits(self, limits: &Self::Limits, types: &[EnumerationType]) -> bool;
    /// Whether `limits` admit every value the type itself admits.
    fn is_unbounded(limits: &Self::Limits) -> bool;
    /// Whether every value fits limits for which [`ScalarType::is_unbounded`] holds.
    fn all_fit_unbounded(values: &[Self::C]) -> bool;
    /// This type's plan of an instance's last set.
    fn plan<M>(plans: &SetPlans<M>) -> &SetPlan<M, Self>;
    fn plan_mut<M>(plans: &mut SetPlans<M>) -> &mut SetPlan<M, Self>;
    /// The declared limits a written value must respect. This lookup and the next two are
    /// `Some` exactly when the variable has this type (Integer includes Enumeration); each
    /// loads only what its caller needs, since they run for every value of every call.
    fn bounds<M>(kind: &VariableKind<M>) -> Option<Bounds>;
    /// The getter, for reads.
    fn getter<M>(kind: &VariableKind<M>) -> Option<Getter<M, Self>>;
    /// The setter, for writes already checked; `None` also when the variable has none.
    fn setter<M>(kind: &VariableKind<M>) -> Option<Setter<M, Self>>;
    fn from_c(value: Self::C) -> Self;
    fn to_c(self) -> Self::C;
    fn check(self, bounds: Bounds, types: &[EnumerationType]) -> Result<(), ValueRefusal>;
    /// The value for messages.
    fn scalar(self) -> ScalarValue;
}

/// A Real's accepted interval, the finite range where nothing narrower is declared, so that
/// one pair of compares refuses NaN, infinities and values out of range alike.
#[derive(Clone, Copy, Debug)]
pub struct RealLimits {
    low: f64,
    high: f64,
}

impl ScalarType for f64 {
    type C = f64;
    type Limits = RealLimits;
    const NAME: &'static str = "Real";

    fn table<M>(accessors: &Accessors<M>) -> &[Accessor<M, f64>] {
        &accessors.real
    }

    fn slot<M>(kind: &VariableKind<M>) -> Option<usize> {
        match *kind {
            VariableKind::Real { slot, .. } => slot,
            _ => None,
        }
    }

    #[inline]
    fn slots<M: FmuModel>(model: &M) -> &[f64] {
        model.real_slots()
    }

    #[inline]
    fn slots_mut<M: FmuModel>(model: &mut M) -> &mut [f64] {
        model.real_slots_mut()
    }

    fn limits(bounds: Option<Bounds>) -> RealLimits {
        let (min, max) = match bounds {
            Some(Bounds::Real(range)) => (range.min, range.max),
            _ => (None, None),
        };
        // `f64::max`/`min` ignore a NaN bound, as `check_range` does.
        RealLimits {
            low: min.map_or(-f64::MAX, |min| min.max(-f64::MAX)),
            high: max.map_or(f64::MAX, |max| max.min(f64::MAX)),
        }
    }

    #[inline]
    fn fits(self, limits: &RealLimits, _: &[EnumerationType]) -> bool {
        self >= limits.low && self <= limits.high
    }

    fn is_unbounded(limits: &RealLimits) -> bool {
        limits.low == -f64::MAX && limits.high == f64::MAX
    }

    /// All finite, tested without a branch per value.
    #[inline]
    fn all_fit_unbounded(values: &[f64]) -> bool {
        values
            .iter()
            .fold(true, |all, value| all & (value.abs() <= f64::MAX))
    }

    fn plan<M>(plans: &SetPlans<M>) -> &SetPlan<M, f64> {
        &plans.real
    }

    fn plan_mut<M>(plans: &mut SetPlans<M>) -> &mut SetPlan<M, f64> {
        &mut plans.real
    }

    fn bounds<M>(kind: &VariableKind<M>) -> Option<Bounds> {
        match *kind {
            VariableKind::Real {
                min,
                max,
                min_exclusive,
                ..
            } => Some(Bounds::Real(DeclaredRange {
                min,
                max,
                min_exclusive,
            })),
            _ => None,
        }
    }

    fn getter<M>(kind: &VariableKind<M>) -> Option<Getter<M, f64>> {
        match *kind {
            VariableKind::Real { get, .. } => Some(get),
            _ => None,
        }
    }

    fn setter<M>(kind: &VariableKind<M>) -> Option<Setter<M, f64>> {
        match *kind {
            VariableKind::Real { set, .. } => set,
            _ => None,
        }
    }

    fn from_c(value: f64) -> f64 {
        value
    }

    fn to_c(self) -> f64 {
        self
    }

    fn check(self, bounds: Bounds, _: &[EnumerationType]) -> Result<(), ValueRefusal> {
        match bounds {
            Bounds::Real(range) => check_real(self, range),
            _ => check_real(self, DeclaredRange::UNBOUNDED),
        }
    }

    fn scalar(self) -> ScalarValue {
        ScalarValue::Real(self)
    }
}

/// An Integer's accepted range, or the enumeration type whose items an Enumeration takes.
#[derive(Clone, Copy, Debug)]
pub enum IntegerLimits {
    Range { low: i32, high: i32 },
    Enumeration(&'static str),
}

impl ScalarType for i32 {
    type C = std::ffi::c_int;
    type Limits = IntegerLimits;
    const NAME: &'static str = "Integer";

    fn table<M>(accessors: &Accessors<M>) -> &[Accessor<M, i32>] {
        &accessors.integer
    }

    fn slot<M>(_: &VariableKind<M>) -> Option<usize> {
        None
    }

    fn slots<M: FmuModel>(_: &M) -> &[i32] {
        &[]
    }

    fn slots_mut<M: FmuModel>(_: &mut M) -> &mut [i32] {
        &mut []
    }

    fn limits(bounds: Option<Bounds>) -> IntegerLimits {
        match bounds {
            Some(Bounds::Enumeration(type_name)) => IntegerLimits::Enumeration(type_name),
            Some(Bounds::Integer { min, max }) => IntegerLimits::Range {
                low: min.unwrap_or(i32::MIN),
                high: max.unwrap_or(i32::MAX),
            },
            _ => IntegerLimits::Range {
                low: i32::MIN,
                high: i32::MAX,
            },
        }
    }

    fn fits(self, limits: &IntegerLimits, types: &[EnumerationType]) -> bool {
        match *limits {
            IntegerLimits::Range { low, high } => (low..=high).contains(&self),
            IntegerLimits::Enumeration(type_name) => {
                check_enumeration(self, type_name, types).is_ok()
            }
        }
    }

    fn is_unbounded(limits: &IntegerLimits) -> bool {
        matches!(
            limits,
            IntegerLimits::Range {
                low: i32::MIN,
                high: i32::MAX
            }
        )
    }

    fn all_fit_unbounded(_: &[std::ffi::c_int]) -> bool {
        true
    }

    fn plan<M>(plans: &SetPlans<M>) -> &SetPlan<M, i32> {
        &plans.integer
    }

    fn plan_mut<M>(plans: &mut SetPlans<M>) -> &mut SetPlan<M, i32> {
        &mut plans.integer
    }

    fn bounds<M>(kind: &VariableKind<M>) -> Option<Bounds> {
        match *kind {
            VariableKind::Integer { min, max, .. } => Some(Bounds::Integer { min, max }),
            VariableKind::Enumeration { type_name, .. } => Some(Bounds::Enumeration(type_name)),
            _ => None,
        }
    }

    fn getter<M>(kind: &VariableKind<M>) -> Option<Getter<M, i32>> {
        match *kind {
            VariableKind::Integer { get, .. } | VariableKind::Enumeration { get, .. } => Some(get),
            _ => None,
        }
    }

    fn setter<M>(kind: &VariableKind<M>) -> Option<Setter<M, i32>> {
        match *kind {
            VariableKind::Integer { set, .. } | VariableKind::Enumeration { set, .. } => set,
            _ => None,
        }
    }

    fn from_c(value: std::ffi::c_int) -> i32 {
        value
    }

    fn to_c(self) -> std::ffi::c_int {
        self
    }

    fn check(self, bounds: Bounds, types: &[EnumerationType]) -> Result<(), ValueRefusal> {
        match bounds {
            Bounds::Integer { min, max } => check_integer(self, min, max),
            Bounds::Enumeration(type_name) => check_enumeration(self, type_name, types),
            _ => Ok(()),
        }
    }

    fn scalar(self) -> ScalarValue {
        ScalarValue::Integer(self)
    }
}

impl ScalarType for bool {
    type C = std::ffi::c_int;
    type Limits = ();
    const NAME: &'static str = "Boolean";

    fn table<M>(accessors: &Accessors<M>) -> &[Accessor<M, bool>] {
        &accessors.boolean
    }

    fn slot<M>(_: &VariableKind<M>) -> Option<usize> {
        None
    }

    fn slots<M: FmuModel>(_: &M) -> &[bool] {
        &[]
    }

    fn slots_mut<M: FmuModel>(_: &mut M) -> &mut [bool] {
        &mut []
    }

    fn limits(_: Option<Bounds>) {}

    fn fits(self, _: &(), _: &[EnumerationType]) -> bool {
        true
    }

    fn is_unbounded(_: &()) -> bool {
        true
    }

    fn all_fit_unbounded(_: &[std::ffi::c_int]) -> bool {
        true
    }

    fn plan<M>(plans: &SetPlans<M>) -> &SetPlan<M, bool> {
        &plans.boolean
    }

    fn plan_mut<M>(plans: &mut SetPlans<M>) -> &mut SetPlan<M, bool> {
        &mut plans.boolean
    }

    fn bounds<M>(kind: &VariableKind<M>) -> Option<Bounds> {
        match *kind {
            VariableKind::Boolean { .. } => Some(Bounds::Free),
            _ => None,
        }
    }

    fn getter<M>(kind: &VariableKind<M>) -> Option<Getter<M, bool>> {
        match *kind {
            VariableKind::Boolean { get, .. } => Some(get),
            _ => None,
        }
    }

    fn setter<M>(kind: &VariableKind<M>) -> Option<Setter<M, bool>> {
        match *kind {
            VariableKind::Boolean { set, .. } => set,
            _ => None,
        }
    }

    /// C truth: any non-zero `int` is true. The C form is FMI 2.0's `fmi2Boolean`; the FMI
    /// 3.0 backend converts its one-byte `fmi3Boolean` to and from it.
    fn from_c(value: std::ffi::c_int) -> bool {
        value != 0
    }

    fn to_c(self) -> std::ffi::c_int {
        std::ffi::c_int::from(self)
    }

    fn check(self, _: Bounds, _: &[EnumerationType]) -> Result<(), ValueRefusal> {
        Ok(())
    }

    fn scalar(self) -> ScalarValue {
        ScalarValue::Boolean(self)
    }
}

/// The FMI type name of a declaration, for "is a Real, not an Integer" messages.
pub fn type_name<M>(kind: &VariableKind<M>) -> &'static str {
    match kind {
        VariableKind::Real { .. } => "Real",
        VariableKind::Integer { .. } => "Integer",
        VariableKind::Enumeration { .. } => "Enumeration",
        VariableKind::Boolean { .. } => "Boolean",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Dummy;

    fn real(
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
    ) -> Variable<Dummy> {
        Variable {
            name: "v",
            description: "",
            causality,
            variability,
            initial,
            kind: VariableKind::Real {
                unit: None,
                display_unit: None,
                min: None,
                max: None,
                min_exclusive: false,
                get: Getter::Fn(|_| 0.0),
                set: Some(Setter::Fn(|_, _| {})),
                slot: None,
            },
        }
    }

    const SETTABLE_STATES: [State; 3] = [
        State::Instantiated,
        State::InitializationMode,
        State::Stepping,
    ];

    fn writable_in(variable: &Variable<Dummy>) -> [bool; 3] {
        SETTABLE_STATES.map(|state| check_writable(variable, state).is_ok())
    }

    #[test]
    fn writability_follows_the_standard_footnotes() {
        use Causality as C;
        use Variability as V;
        // (causality, variability, initial) → writable in [Instantiated, Init, Stepping]
        let table = [
            (C::Parameter, V::Fixed, None, [true, true, false]),
            (C::Parameter, V::Tunable, None, [true, true, true]),
            (
                C::Parameter,
                V::Tunable,
                Some(Initial::Exact),
                [true, true, true],
            ),
            (C::Input, V::Continuous, None, [true, true, true]),
            (C::Input, V::Discrete, None, [true, true, true]),
            (C::Output, V::Continuous, None, [false, false, false]),
            (
                C::Output,
                V::Discrete,
                Some(Initial::Exact),
                [false, false, false],
            ),
            (
                C::CalculatedParameter,
                V::Fixed,
                None,
                [false, false, false],
            ),
            (C::Local, V::Continuous, None, [false, false, false]),
            (
                C::Local,
                V::Continuous,
                Some(Initial::Exact),
                [true, true, false],
            ),
            (
                C::Local,
                V::Continuous,
                Some(Initial::Approx),
                [true, false, false],
            ),
            (C::Parameter, V::Constant, None, [false, false, false]),
            (C::Independent, V::Continuous, None, [false, false, false]),
        ];
        for (causality, variability, initial, expected) in table {
            let variable = real(causality, variability, initial);
            assert_eq!(
                writable_in(&variable),
                expected,
                "{causality:?} {variability:?} {initial:?}"
            );
        }
    }

    #[test]
    fn a_variable_without_setter_is_never_written() {
        let mut variable = real(Causality::Input, Variability::Continuous, None);
        variable.kind = VariableKind::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            min_exclusive: false,
            get: Getter::Fn(|_| 0.0),
            set: None,
            slot: None,
        };
        for state in SETTABLE_STATES {
            assert_eq!(
                check_writable(&variable, state),
                Err(WriteRefusal::NoSetter)
            );
        }
    }

    #[test]
    fn values_are_checked_against_the_declaration() {
        let unbounded = DeclaredRange::UNBOUNDED;
        assert_eq!(
            check_real(f64::NAN, unbounded),
            Err(ValueRefusal::NotFinite)
        );
        assert_eq!(
            check_real(f64::INFINITY, unbounded),
            Err(ValueRefusal::NotFinite)
        );
        let positive = DeclaredRange {
            min: Some(0.0),
            max: None,
            min_exclusive: true,
        };
        assert_eq!(
            check_real(-0.5, positive),
            Err(ValueRefusal::BelowMin(positive))
        );
        // FMI bounds are inclusive: the model, not the FMI layer, refuses a strict min.
        assert_eq!(check_real(0.0, positive), Ok(()));
        let unit = DeclaredRange {
            min: Some(0.0),
            max: Some(1.0),
            min_exclusive: false,
        };
        assert_eq!(check_real(2.0, unit), Err(ValueRefusal::AboveMax(unit)));
        assert_eq!(check_real(1.0, unit), Ok(()));
        let counts = DeclaredRange {
            min: Some(0.0),
            max: Some(3.0),
            min_exclusive: false,
        };
        assert_eq!(
            check_integer(-1, Some(0), Some(3)),
            Err(ValueRefusal::BelowMin(counts))
        );
        assert_eq!(check_integer(3, Some(0), Some(3)), Ok(()));
        let types = [EnumerationType {
            name: "Mode",
            description: "",
            items: &[("a", 1, ""), ("b", 3, "")],
        }];
        assert_eq!(check_enumeration(3, "Mode", &types), Ok(()));
        assert_eq!(
            check_enumeration(2, "Mode", &types),
            Err(ValueRefusal::NotAnItem("Mode"))
        );
        assert_eq!(
            check_enumeration(1, "Other", &types),
            Err(ValueRefusal::NotAnItem("Other"))
        );
    }

    /// A refusal states the whole declared range and whether its min is strict.
    #[test]
    fn refusals_state_the_declared_range() {
        let positive = DeclaredRange {
            min: Some(0.0),
            max: None,
            min_exclusive: true,
        };
        assert_eq!(
            check_real(-1.0, positive).unwrap_err().to_string(),
            "the value is below min = 0 (valid: > 0)"
        );
        let non_negative = DeclaredRange {
            min_exclusive: false,
            ..positive
        };
        assert_eq!(
            check_real(-1.0, non_negative).unwrap_err().to_string(),
            "the value is below min = 0 (valid: >= 0)"
        );
        let payload = DeclaredRange {
            min: Some(0.5),
            max: Some(2.0),
            min_exclusive: false,
        };
        assert_eq!(
            check_real(3.0, payload).unwrap_err().to_string(),
            "the value is above max = 2 (valid range [0.5, 2])"
        );
        let open = DeclaredRange {
            min_exclusive: true,
            ..payload
        };
        assert_eq!(
            check_real(0.1, open).unwrap_err().to_string(),
            "the value is below min = 0.5 (valid range (0.5, 2])"
        );
        let capped = DeclaredRange {
            min: None,
            max: Some(10.0),
            min_exclusive: false,
        };
        assert_eq!(
            check_real(11.0, capped).unwrap_err().to_string(),
            "the value is above max = 10 (valid: <= 10)"
        );
    }
}
