//! The value-reference list of the last successful fmi2SetXXX, checked once.
//!
//! A co-simulation master sets the same inputs every communication step. What a set checks
//! of each value reference (that the variable exists, has the call's type and may be
//! written in the current state) depends only on the reference and the state, so for a
//! list seen before in the same state those checks are already done: what remains is the
//! values themselves, and the writes. The plan remembers one list per FMI type; any other
//! list, or the same list in another state, takes the full checks (which then record it).

use super::accessors::{Accessor, NO_SLOT};
use super::state_machine::State;
use super::variable_access::ScalarType;
use super::{EnumerationType, Setter};

/// The longest list a plan remembers; longer ones are always checked in full.
pub const PLAN_CAPACITY: usize = 32;

/// One element of a planned list: where its value goes and the limits it must respect.
pub struct PlannedWrite<M, T: ScalarType> {
    /// As [`Accessor::slot`].
    pub slot: usize,
    pub set: Option<Setter<M, T>>,
    limits: T::Limits,
}

// By hand: derived impls would demand `M: Copy`.
impl<M, T: ScalarType> Clone for PlannedWrite<M, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, T: ScalarType> Copy for PlannedWrite<M, T> {}

/// The checked list of the last successful set of type `T`.
pub struct SetPlan<M, T: ScalarType> {
    /// How many value references the list has; 0 when there is no plan.
    len: usize,
    /// The state the list was checked in: writability depends on it.
    state: State,
    vrs: [u32; PLAN_CAPACITY],
    writes: [PlannedWrite<M, T>; PLAN_CAPACITY],
    /// No variable of the list has limits beyond its type's own (no min, max or
    /// enumeration), so the values are checked in one pass over the array.
    unbounded: bool,
}

impl<M, T: ScalarType> Default for SetPlan<M, T> {
    fn default() -> Self {
        SetPlan {
            len: 0,
            state: State::Instantiated,
            vrs: [0; PLAN_CAPACITY],
            writes: [PlannedWrite {
                slot: NO_SLOT,
                set: None,
                limits: T::limits(None),
            }; PLAN_CAPACITY],
            unbounded: false,
        }
    }
}

impl<M, T: ScalarType> SetPlan<M, T> {
    /// The planned writes, if `vrs` is the planned list and `state` the state it was
    /// checked in. Compares the whole list without an early exit, which vectorizes.
    #[inline]
    pub fn writes_for(&self, vrs: &[u32], state: State) -> Option<&[PlannedWrite<M, T>]> {
        let len = self.len;
        if len == 0 || vrs.len() != len || state != self.state {
            return None;
        }
        let differing = vrs
            .iter()
            .zip(&self.vrs[..len])
            .fold(0, |bits, (a, b)| bits | (a ^ b));
        (differing == 0).then(|| &self.writes[..len])
    }

    /// Whether `values` are acceptable for the planned list (same length): exactly when the
    /// full check of each value against its declaration accepts it.
    #[inline]
    pub fn accepts(
        &self,
        writes: &[PlannedWrite<M, T>],
        values: &[T::C],
        types: &[EnumerationType],
    ) -> bool {
        if self.unbounded {
            T::all_fit_unbounded(values)
        } else {
            writes
                .iter()
                .zip(values)
                .all(|(write, &value)| T::from_c(value).fits(&write.limits, types))
        }
    }

    /// Remembers `vrs`, which passed every check in `state` through `table`. Lists too short
    /// to gain from a plan (single values, which a master setting variables one by one
    /// would alternate) and too long to store are forgotten instead.
    pub fn record(&mut self, vrs: &[u32], state: State, table: &[Accessor<M, T>]) {
        self.len = 0;
        if !(2..=PLAN_CAPACITY).contains(&vrs.len()) {
            return;
        }
        let mut unbounded = true;
        for (i, &vr) in vrs.iter().enumerate() {
            let Some(accessor) = usize::try_from(vr).ok().and_then(|index| table.get(index)) else {
                return;
            };
            self.vrs[i] = vr;
            self.writes[i] = PlannedWrite {
                slot: accessor.slot,
                set: accessor.set,
                limits: accessor.limits,
            };
            unbounded &= T::is_unbounded(&accessor.limits);
        }
        self.unbounded = unbounded;
        self.state = state;
        self.len = vrs.len();
    }
}

/// One plan per FMI type, as [`super::accessors::Accessors`] has one table per type.
pub struct SetPlans<M> {
    pub(super) real: SetPlan<M, f64>,
    pub(super) integer: SetPlan<M, i32>,
    pub(super) boolean: SetPlan<M, bool>,
}

impl<M> Default for SetPlans<M> {
    fn default() -> Self {
        SetPlans {
            real: SetPlan::default(),
            integer: SetPlan::default(),
            boolean: SetPlan::default(),
        }
    }
}
