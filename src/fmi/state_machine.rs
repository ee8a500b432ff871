//! The Co-Simulation states an instance can be in, for both standards, and sets of them.
//!
//! FMI 2.0 (§4.2.4) and FMI 3.0 (§4.2) draw nearly the same machine with different names:
//! FMI 2.0's StepComplete is FMI 3.0's StepMode ([`State::Stepping`] here), StepFailed is
//! StepDiscarded. FMI 3.0 adds EventMode (entered only when the master sets `eventModeUsed`)
//! and ConfigurationMode (never entered: the FMUs have no structural parameters); FMI 2.0 has
//! StepCanceled (never entered: steps run synchronously). Each backend has its own function
//! enum and table of allowed states ([`crate::fmi::fmi2::functions`],
//! [`crate::fmi::fmi3::functions`]) and names the states in its own words
//! ([`crate::fmi::standard::Standard::state_name`]).

use serde::{Deserialize, Serialize};

/// The state of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Between steps after initialization (FMI 2.0 StepComplete, FMI 3.0 StepMode).
    Stepping,
    /// The last step returned Discard (FMI 2.0 StepFailed, FMI 3.0 StepDiscarded).
    StepDiscarded,
    /// FMI 2.0 only: reachable through an asynchronous step being canceled, so never entered
    /// here; kept so the table reads like the standard's.
    StepCanceled,
    Terminated,
    /// A model computation failed (fmi2Error, fmi3Error); see the standard's list of what is
    /// allowed.
    Error,
    /// A panic was caught; only freeing the instance is left.
    Fatal,
    /// FMI 3.0 only, with `eventModeUsed`: after initialization and fmi3EnterEventMode. No
    /// event ever happens in these models, so it is left again at once (fmi3EnterStepMode).
    /// Last, so that the serialized form of the other states keeps its numbers.
    EventMode,
}

impl State {
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::Stepping,
        State::StepDiscarded,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
    ];

    /// After initialization and not stopped: where inputs and tunable parameters are set
    /// (Stepping, and FMI 3.0's EventMode, which allows the same).
    #[inline]
    pub const fn is_running(self) -> bool {
        matches!(self, State::Stepping | State::EventMode)
    }

    const fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateMask(u16);

impl StateMask {
    pub const NONE: StateMask = StateMask(0);

    pub const fn of(states: &[State]) -> StateMask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        StateMask(bits)
    }

    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }

    /// This set and `state`.
    pub const fn with(self, state: State) -> StateMask {
        StateMask(self.0 | state.bit())
    }
}

#[cfg(test)]
mod tests {
    use super::State::*;
    use super::*;

    #[test]
    fn masks_distinguish_every_state() {
        let mask = StateMask::of(&[Stepping, Terminated]);
        for state in State::ALL {
            assert_eq!(mask.contains(state), matches!(state, Stepping | Terminated));
            assert!(StateMask::NONE.with(state).contains(state));
        }
        assert!(State::ALL.iter().all(|&s| !StateMask::NONE.contains(s)));
    }

    #[test]
    fn running_means_stepping_or_event_mode() {
        for state in State::ALL {
            assert_eq!(state.is_running(), matches!(state, Stepping | EventMode));
        }
    }
}
