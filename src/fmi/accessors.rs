//! Per value reference and per FMI type, what fmi2GetXXX and fmi2SetXXX need of a variable,
//! gathered from its declaration once per instance.
//!
//! A master gets and sets the same few variables every communication step; walking the
//! declaration for each element (match the kind, look up the bounds, test the state against
//! the causality) costs more than the model's own work on a controller step. Here each
//! element is one indexed load of a small entry, a bit test and a range compare; the
//! declaration is only consulted again to word the message of a refusal.

use super::state_machine::{State, StateMask};
use super::variable_access::{check_writable, ScalarType};
use super::{Causality, FmuModel, Getter, Setter, Variable};

/// The slot index of a variable without a slot: no slice is that long.
pub const NO_SLOT: usize = usize::MAX;

/// What a get or set of one variable as type `T` needs.
pub struct Accessor<M, T: ScalarType> {
    /// `None` when the variable is not of type `T` (the only way that can be: every
    /// declaration has a getter).
    pub get: Option<Getter<M, T>>,
    /// `None` when the variable is not of type `T` or has no setter.
    pub set: Option<Setter<M, T>>,
    /// The states in which the variable may be written ([`check_writable`]); empty when it
    /// is not of type `T`.
    pub writable_in: StateMask,
    /// Causality parameter: a write between steps is a change of a tunable parameter.
    pub is_parameter: bool,
    /// The element of the model's slots of type `T` holding the value, read and written in
    /// place instead of through `get` and `set`; [`NO_SLOT`] (out of every slice's range)
    /// when the variable has none.
    pub slot: usize,
    /// The declared limits, in the form [`ScalarType::fits`] tests fastest.
    pub limits: T::Limits,
}

impl<M, T: ScalarType> Accessor<M, T> {
    fn of(variable: &Variable<M>) -> Self {
        let bounds = T::bounds(&variable.kind);
        let writable_in = match bounds {
            Some(_) => State::ALL
                .into_iter()
                .filter(|&state| check_writable(variable, state).is_ok())
                .fold(StateMask::NONE, StateMask::with),
            None => StateMask::NONE,
        };
        Accessor {
            get: T::getter(&variable.kind),
            set: T::setter(&variable.kind),
            writable_in,
            is_parameter: variable.causality == Causality::Parameter,
            slot: T::slot(&variable.kind).unwrap_or(NO_SLOT),
            limits: T::limits(bounds),
        }
    }
}

/// The accessors of every variable of a model, one table per FMI type, indexed by value
/// reference (so each table has an entry for every variable; those of other types say so).
pub struct Accessors<M> {
    pub(super) real: Box<[Accessor<M, f64>]>,
    pub(super) integer: Box<[Accessor<M, i32>]>,
    pub(super) boolean: Box<[Accessor<M, bool>]>,
}

impl<M: FmuModel> Accessors<M> {
    /// The tables of `M`'s variable table. Allocates: called once per instance.
    pub fn new() -> Self {
        Accessors {
            real: table(M::variables()),
            integer: table(M::variables()),
            boolean: table(M::variables()),
        }
    }
}

fn table<M, T: ScalarType>(variables: &[Variable<M>]) -> Box<[Accessor<M, T>]> {
    variables.iter().map(Accessor::of).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::VariableKind;

    struct Dummy(f64);

    fn real(min: Option<f64>, max: Option<f64>) -> Variable<Dummy> {
        Variable {
            name: "x",
            description: "",
            causality: Causality::Input,
            variability: crate::fmi::Variability::Continuous,
            initial: None,
            kind: VariableKind::Real {
                unit: None,
                display_unit: None,
                min,
                max,
                min_exclusive: false,
                get: Getter::Fn(|m| m.0),
                set: Some(crate::fmi::Setter::Fn(|m, v| m.0 = v)),
                slot: None,
            },
        }
    }

    /// The fast range test accepts exactly what the declaration's check accepts.
    #[test]
    fn real_limits_accept_what_the_declaration_accepts() {
        let declarations = [
            (None, None),
            (Some(0.0), None),
            (None, Some(1.0)),
            (Some(-1.0), Some(1.0)),
            (Some(f64::NEG_INFINITY), Some(f64::INFINITY)),
            (Some(f64::INFINITY), None),
            (None, Some(f64::NEG_INFINITY)),
            (Some(f64::NAN), Some(f64::NAN)),
            (Some(2.0), Some(1.0)),
        ];
        let values = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            -f64::MAX,
            -1.0 - f64::EPSILON,
            -1.0,
            -0.0,
            0.0,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            1.5,
            f64::MIN_POSITIVE,
        ];
        for (min, max) in declarations {
            let variable = real(min, max);
            let accessor = Accessor::<Dummy, f64>::of(&variable);
            let bounds = f64::bounds(&variable.kind).unwrap();
            for value in values {
                assert_eq!(
                    value.fits(&accessor.limits, &[]),
                    value.check(bounds, &[]).is_ok(),
                    "{value} in [{min:?}, {max:?}]"
                );
            }
        }
    }

    #[test]
    fn entries_of_other_types_are_neither_read_nor_written() {
        let variable = real(None, None);
        let as_integer = Accessor::<Dummy, i32>::of(&variable);
        assert!(as_integer.get.is_none() && as_integer.set.is_none());
        assert_eq!(as_integer.writable_in, StateMask::NONE);
        let as_real = Accessor::<Dummy, f64>::of(&variable);
        assert!(as_real.get.is_some() && as_real.set.is_some());
        assert!(State::ALL
            .iter()
            .all(|&s| as_real.writable_in.contains(s) == check_writable(&variable, s).is_ok()));
    }
}
