//! What the version-neutral instance needs to know of the standard whose C functions drive it:
//! the standard's function enum and its state table, the names of its states and functions
//! (every message names the C function called and the state, in the standard's own words),
//! and the per-instance data only that backend uses.
//!
//! The instance ([`crate::fmi::instance::Instance`]) is generic over a [`Standard`], so each
//! backend's messages read as its standard writes them while the meaning of every call exists
//! once.

use super::state_machine::{State, StateMask};

/// One backend's function enum: every C function that takes an instance, with the states its
/// standard allows it in.
pub trait CallFunction: Copy + 'static {
    /// The C name, used in every message about the call.
    fn name(self) -> &'static str;
    /// The states in which the function may be called.
    fn allowed_states(self) -> StateMask;
    /// Why the call can never be allowed here, appended to the "illegal call sequence"
    /// message ("" when there is nothing to add).
    fn hint(self) -> &'static str {
        ""
    }
}

/// The C names of the operations the instance itself logs or mentions in messages.
pub struct Names {
    pub instantiate: &'static str,
    pub free_instance: &'static str,
    pub set_debug_logging: &'static str,
    /// Where the experiment (start and stop time) is set: fmi2SetupExperiment, or
    /// fmi3EnterInitializationMode, which takes its arguments.
    pub setup_experiment: &'static str,
    pub enter_initialization_mode: &'static str,
    pub exit_initialization_mode: &'static str,
    pub terminate: &'static str,
    pub reset: &'static str,
    pub do_step: &'static str,
    pub get_fmu_state: &'static str,
    pub set_fmu_state: &'static str,
    pub free_fmu_state: &'static str,
    pub serialized_fmu_state_size: &'static str,
    pub serialize_fmu_state: &'static str,
    pub deserialize_fmu_state: &'static str,
}

/// A version of the standard, as the instance sees it.
pub trait Standard: Sized + 'static {
    /// The backend's function enum and state table.
    type Function: CallFunction;
    /// What only this backend keeps per instance (FMI 3.0: the lookup from its value
    /// references to the scalar table). Built at instantiation, freed with the instance.
    type InstanceData: Send;
    /// Mixed into the instance's magic number, so that one standard's functions refuse an
    /// instance made by the other's (both can live in one process, the tests' for one).
    const TAG: u64;
    /// The states this standard's instances can be in; a deserialized FMU state recording
    /// another is refused.
    const STATES: StateMask;
    /// The names the instance's messages use.
    const NAMES: Names;
    /// The name the standard gives `state`.
    fn state_name(state: State) -> &'static str;
}
