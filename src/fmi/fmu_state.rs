//! What an FMU state (fmi2GetFMUstate, fmi3GetFMUState) holds, and the boxes handed to the
//! master.

use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use super::standard::Standard;
use super::state_machine::{State, StateMask};
use super::state_serialization::fnv1a64;
use super::FmuModel;

/// Everything that decides how an instance continues: the model, the time, the experiment
/// and the state machine. The environment (name, logger, debug settings) is not part of it,
/// so restoring a state, even into another instance, keeps that instance's logging.
#[derive(Clone, Serialize, Deserialize)]
pub struct RunState<M> {
    pub model: M,
    /// The instance's time: the end of the last completed step.
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub state: State,
    /// Parameters or inputs were set since `initialize` last ran.
    pub needs_initialization: bool,
}

impl<M: FmuModel> RunState<M> {
    /// As after instantiation: default parameters, start time from the default experiment
    /// until the master sets up the experiment.
    pub fn fresh() -> RunState<M> {
        let start = M::default_experiment().start_time;
        let start = if start.is_finite() { start } else { 0.0 };
        RunState {
            model: M::new_default(),
            time: start,
            start_time: start,
            stop_time: None,
            state: State::Instantiated,
            needs_initialization: true,
        }
    }

    /// Checks what a deserialized state could carry but a real one never does.
    /// `states` are those of the standard restoring it: FMI 3.0's EventMode means nothing to
    /// an FMI 2.0 instance.
    pub fn check_restorable(&self, states: StateMask) -> Result<(), &'static str> {
        if self.state == State::Fatal {
            return Err("it records the Fatal state");
        }
        if !states.contains(self.state) {
            return Err("it records a state this version of the standard does not have");
        }
        let finite_stop = self.stop_time.is_none_or(f64::is_finite);
        if !(self.time.is_finite() && self.start_time.is_finite() && finite_stop) {
            return Err("it records a time that is not finite");
        }
        Ok(())
    }
}

/// The magic numbers that tag this model's instances and FMU states in memory, so a pointer
/// of another model (or a freed one, whose magic was cleared) is recognised.
pub struct Magic<M>(PhantomData<M>);

impl<M: FmuModel> Magic<M> {
    const MODEL: u64 = fnv1a64(M::MODEL_IDENTIFIER.as_bytes()) ^ ((M::STATE_VERSION as u64) << 17);
    pub const INSTANCE: u64 = Self::MODEL ^ u64::from_le_bytes(*b"INSTANCE");
    pub const FMU_STATE: u64 = Self::MODEL ^ u64::from_le_bytes(*b"FMUSTATE");

    /// The magic of an instance driven through standard `B`'s functions.
    pub const fn instance<B: Standard>() -> u64 {
        Self::INSTANCE ^ B::TAG
    }
}

/// An FMU state as handed to the master: a box whose first field is the magic number.
#[repr(C)]
pub struct StoredState<M> {
    pub magic: u64,
    pub run: RunState<M>,
}
