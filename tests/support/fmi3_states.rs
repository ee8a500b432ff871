//! The FMI 3.0 Co-Simulation states a test can drive an instance to, the sets of states in
//! which the FMI 3.0.2 standard allows the families of functions (see the table and its
//! sources in tests/fmi3_state_table.rs), and the state an instance reports. Shared by the
//! FMI 3.0 state-table and random-sequence tests; include beside `fmi3_support`.
#![allow(dead_code)]

use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::FmuModel;

use super::fmi3_support::Session;

pub use Reach::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    Instantiated,
    InitializationMode,
    EventMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
    Fatal,
}

pub const REACHABLE: [Reach; 8] = [
    Instantiated,
    InitializationMode,
    EventMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
    Fatal,
];

/// The state names of the FMI 3.0 standard (the instance's word for Terminated-after-error
/// is Error).
pub fn name_of(state: Reach) -> &'static str {
    match state {
        Instantiated => "Instantiated",
        InitializationMode => "InitializationMode",
        EventMode => "EventMode",
        StepMode => "StepMode",
        StepDiscarded => "StepDiscarded",
        Terminated => "Terminated",
        Error => "Error",
        Fatal => "Fatal",
    }
}

/// The state the instance reports, read from the "illegal call sequence" message of a call
/// the standard forbids there: fmi3DoStep with NULL outputs (legal only in Step Mode, where
/// the NULL arguments are refused before anything happens), then, in Step Mode,
/// fmi3EnterStepMode (legal only in Event Mode). Neither changes anything. Leaves the log
/// empty.
pub fn state_name<M: FmuModel>(s: &Session<M>) -> String {
    let before = s.log.take();
    assert!(before.is_empty(), "unread messages: {before:?}");
    let null = std::ptr::null_mut();
    let status = unsafe {
        abi::fmi3DoStep::<M>(
            s.instance,
            0.0,
            1e-3,
            FMI3_FALSE,
            null,
            null,
            null,
            std::ptr::null_mut(),
        )
    };
    assert_eq!(status, Fmi3Status::Error, "fmi3DoStep with NULL outputs");
    let mut lines = s.log.take();
    let mut prefix = "fmi3DoStep: illegal call sequence (state ";
    if lines.iter().all(|l| !l.message.starts_with(prefix)) {
        let status = unsafe { abi::fmi3EnterStepMode::<M>(s.instance) };
        assert_eq!(status, Fmi3Status::Error, "fmi3EnterStepMode in Step Mode");
        prefix = "fmi3EnterStepMode: illegal call sequence (state ";
        lines = s.log.take();
    }
    let line = lines
        .iter()
        .find(|l| l.message.starts_with(prefix))
        .unwrap_or_else(|| panic!("no state in {lines:?}"));
    line.message[prefix.len()..]
        .split(')')
        .next()
        .expect("closing parenthesis")
        .to_owned()
}

/// §2.3.1: every state of the super state FMU State Setable (all but Fatal).
pub const SETABLE: &[Reach] = &[
    Instantiated,
    InitializationMode,
    EventMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
];
/// Where fmi3Get{VariableType} is allowed: Initialization Mode, Event Mode, Step Mode, Step
/// Discarded, Terminated (and Error, which is Terminated).
pub const GET: &[Reach] = &[
    InitializationMode,
    EventMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
];
/// Where fmi3Set{VariableType} is allowed for a tunable parameter or an input.
pub const SET: &[Reach] = &[Instantiated, InitializationMode, EventMode, StepMode];
/// §2.3 Super State Initialized, where fmi3Terminate is allowed.
pub const INITIALIZED: &[Reach] = &[EventMode, StepMode, StepDiscarded];
