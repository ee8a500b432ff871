//! The FMI 2.0 state machine: every function in every reachable state of a toy instance,
//! against a table written from the standard's Co-Simulation state table.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::ffi::{c_int, CStr};
use std::ptr;

use fmi2_support::toy::{vr, Toy};
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::types::*;

// ----- the state table -------------------------------------------------------------------

/// The states a toy instance can be driven to (StepCanceled needs asynchronous steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

use Reach::*;

const REACHABLE: [Reach; 7] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
];

fn name_of(state: Reach) -> &'static str {
    match state {
        Instantiated => "Instantiated",
        InitializationMode => "InitializationMode",
        StepComplete => "StepComplete",
        StepFailed => "StepFailed",
        Terminated => "Terminated",
        Error => "Error",
        Fatal => "Fatal",
    }
}

/// A session in `state`, with an FMU state taken right after instantiation.
fn session_in(state: Reach) -> (Session<Toy>, Fmi2FmuState) {
    let s = Session::<Toy>::new();
    let saved = s.get_state();
    match state {
        Error => assert_eq!(s.set_real(vr::K, 0.0), Fmi2Status::Ok),
        Fatal => assert_eq!(s.set_integer(vr::PANIC_AT_STEP, 0), Fmi2Status::Ok),
        _ => {}
    }
    if state != Instantiated {
        assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_init(), Fmi2Status::Ok);
    }
    match state {
        Instantiated | InitializationMode => {}
        Error => assert_eq!(s.exit_init(), Fmi2Status::Error),
        _ => assert_eq!(s.exit_init(), Fmi2Status::Ok),
    }
    match state {
        StepFailed => {
            assert_eq!(s.set_real(vr::DISCARD_ABOVE, -1.0), Fmi2Status::Ok);
            assert_eq!(s.step(0.0, H), Fmi2Status::Discard);
        }
        Terminated => assert_eq!(s.terminate(), Fmi2Status::Ok),
        Fatal => assert_eq!(s.step(0.0, H), Fmi2Status::Fatal),
        _ => {}
    }
    assert_eq!(s.state_name(), name_of(state));
    s.log.clear();
    (s, saved)
}

/// Valid serialized bytes of a toy state.
fn valid_bytes() -> Vec<u8> {
    let s = Session::<Toy>::started(0.0);
    let state = s.get_state();
    s.serialize(state)
}

type Call = fn(&Session<Toy>, Fmi2FmuState, &[u8]) -> Fmi2Status;

struct Row {
    function: &'static str,
    call: Call,
    /// The states the standard allows the call in.
    allowed: &'static [Reach],
    /// The status of an allowed call with these (valid) arguments.
    status: Fmi2Status,
    /// The state after an allowed call; `None`: unchanged.
    next: Option<Reach>,
}

const ALIVE: &[Reach] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const READABLE: &[Reach] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const WRITABLE: &[Reach] = &[Instantiated, InitializationMode, StepComplete];
const STATUS: &[Reach] = &[StepComplete, StepFailed, Terminated];

fn table() -> Vec<Row> {
    use Fmi2Status as S;
    let row = |function, call: Call, allowed, status, next| Row {
        function,
        call,
        allowed,
        status,
        next,
    };
    vec![
        row(
            "fmi2SetDebugLogging",
            |s, _, _| s.set_debug_logging(false, &[]),
            ALIVE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SetupExperiment",
            |s, _, _| s.setup(0.0, None),
            &[Instantiated],
            S::Ok,
            None,
        ),
        row(
            "fmi2EnterInitializationMode",
            |s, _, _| s.enter_init(),
            &[Instantiated],
            S::Ok,
            Some(InitializationMode),
        ),
        row(
            "fmi2ExitInitializationMode",
            |s, _, _| s.exit_init(),
            &[InitializationMode],
            S::Ok,
            Some(StepComplete),
        ),
        row(
            "fmi2Terminate",
            |s, _, _| s.terminate(),
            &[StepComplete, StepFailed],
            S::Ok,
            Some(Terminated),
        ),
        row(
            "fmi2Reset",
            |s, _, _| s.reset(),
            ALIVE,
            S::Ok,
            Some(Instantiated),
        ),
        row(
            "fmi2GetReal",
            |s, _, _| s.get_real(vr::X).map_or_else(|e| e, |_| S::Ok),
            READABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetInteger",
            |s, _, _| s.get_integer(vr::STEPS).map_or_else(|e| e, |_| S::Ok),
            READABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetBoolean",
            |s, _, _| s.get_boolean(vr::ENABLED).map_or_else(|e| e, |_| S::Ok),
            READABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetString",
            |s, _, _| unsafe { abi::fmi2_get_string::<Toy>(s.c, ptr::null(), 0, ptr::null_mut()) },
            READABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SetReal",
            |s, _, _| s.set_real(vr::U, 1.0),
            WRITABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SetInteger",
            |s, _, _| s.set_integer(vr::INCREMENT, 2),
            WRITABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SetBoolean",
            |s, _, _| s.set_boolean(vr::ENABLED, FMI2_TRUE),
            WRITABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SetString",
            |s, _, _| unsafe { abi::fmi2_set_string::<Toy>(s.c, ptr::null(), 0, ptr::null()) },
            WRITABLE,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetFMUstate",
            |s, _, _| {
                let mut state = ptr::null_mut();
                unsafe { abi::fmi2_get_fmu_state::<Toy>(s.c, &mut state) }
            },
            ALIVE,
            S::Ok,
            None,
        ),
        // The saved state was taken in Instantiated: restoring it restores that state.
        row(
            "fmi2SetFMUstate",
            |s, saved, _| s.set_state(saved),
            ALIVE,
            S::Ok,
            Some(Instantiated),
        ),
        row(
            "fmi2FreeFMUstate",
            |s, saved, _| {
                let mut state = saved;
                s.free_state(&mut state)
            },
            ALIVE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SerializedFMUstateSize",
            |s, saved, _| {
                let mut size = 0;
                unsafe { abi::fmi2_serialized_fmu_state_size::<Toy>(s.c, saved, &mut size) }
            },
            ALIVE,
            S::Ok,
            None,
        ),
        row(
            "fmi2SerializeFMUstate",
            |s, saved, _| {
                let mut bytes = vec![0u8; 4096];
                unsafe {
                    abi::fmi2_serialize_fmu_state::<Toy>(
                        s.c,
                        saved,
                        bytes.as_mut_ptr().cast(),
                        bytes.len(),
                    )
                }
            },
            ALIVE,
            S::Ok,
            None,
        ),
        row(
            "fmi2DeSerializeFMUstate",
            |s, _, bytes| {
                let mut state = ptr::null_mut();
                s.deserialize_into(bytes, &mut state)
            },
            ALIVE,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetDirectionalDerivative",
            |s, _, _| unsafe {
                abi::fmi2_get_directional_derivative::<Toy>(
                    s.c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null_mut(),
                )
            },
            READABLE,
            S::Error,
            None,
        ),
        row(
            "fmi2SetRealInputDerivatives",
            |s, _, _| unsafe {
                abi::fmi2_set_real_input_derivatives::<Toy>(
                    s.c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null(),
                )
            },
            WRITABLE,
            S::Error,
            None,
        ),
        row(
            "fmi2GetRealOutputDerivatives",
            |s, _, _| unsafe {
                abi::fmi2_get_real_output_derivatives::<Toy>(
                    s.c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null_mut(),
                )
            },
            &[StepComplete, StepFailed, Terminated, Error],
            S::Error,
            None,
        ),
        row(
            "fmi2DoStep",
            |s, _, _| s.step(0.0, H),
            &[StepComplete],
            S::Ok,
            None,
        ),
        row(
            "fmi2CancelStep",
            |s, _, _| s.cancel_step(),
            &[],
            S::Error,
            None,
        ),
        row(
            "fmi2GetStatus",
            |s, _, _| {
                let mut value = Fmi2Status::Ok;
                unsafe { abi::fmi2_get_status::<Toy>(s.c, FMI2_DO_STEP_STATUS, &mut value) }
            },
            STATUS,
            S::Discard,
            None,
        ),
        row(
            "fmi2GetRealStatus",
            |s, _, _| s.last_successful_time().map_or_else(|e| e, |_| S::Ok),
            STATUS,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetIntegerStatus",
            |s, _, _| {
                let mut value = 0;
                unsafe {
                    abi::fmi2_get_integer_status::<Toy>(s.c, FMI2_LAST_SUCCESSFUL_TIME, &mut value)
                }
            },
            STATUS,
            S::Error,
            None,
        ),
        row(
            "fmi2GetBooleanStatus",
            |s, _, _| s.terminated_status().map_or_else(|e| e, |_| S::Ok),
            STATUS,
            S::Ok,
            None,
        ),
        row(
            "fmi2GetStringStatus",
            |s, _, _| {
                let mut value: Fmi2String = ptr::null();
                unsafe { abi::fmi2_get_string_status::<Toy>(s.c, FMI2_PENDING_STATUS, &mut value) }
            },
            STATUS,
            S::Discard,
            None,
        ),
    ]
}

#[test]
fn every_function_in_every_reachable_state_follows_the_standard() {
    let bytes = valid_bytes();
    let mut checked = 0;
    for row in table() {
        for state in REACHABLE {
            let (s, saved) = session_in(state);
            let status = (row.call)(&s, saved, &bytes);
            let lines = s.log.take();
            let context = format!("{} in {}: {lines:?}", row.function, name_of(state));
            let illegal = format!(
                "{}: illegal call sequence (state {})",
                row.function,
                name_of(state)
            );
            if row.allowed.contains(&state) {
                assert_eq!(status, row.status, "{context}");
                assert!(
                    lines
                        .iter()
                        .all(|l| !l.message.contains("illegal call sequence")),
                    "{context}"
                );
                if status == Fmi2Status::Error {
                    assert!(
                        lines.iter().any(|l| l.message.starts_with(row.function)),
                        "{context}"
                    );
                }
                assert_eq!(
                    s.state_name(),
                    name_of(row.next.unwrap_or(state)),
                    "{context}"
                );
            } else {
                assert_eq!(status, Fmi2Status::Error, "{context}");
                assert_eq!(lines.len(), 1, "{context}");
                assert!(lines[0].message.starts_with(&illegal), "{context}");
                assert_eq!(lines[0].status, Fmi2Status::Error as c_int, "{context}");
                assert_eq!(lines[0].category, "logStatusError", "{context}");
                assert_eq!(
                    s.state_name(),
                    name_of(state),
                    "{context}: a refused call changed the state"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 30 * REACHABLE.len());
}

#[test]
fn free_instance_works_in_every_state_and_on_null() {
    for state in REACHABLE {
        let (s, _saved) = session_in(state);
        let _more_states = (state != Fatal).then(|| s.get_state());
        s.free();
    }
    unsafe { abi::fmi2_free_instance::<Toy>(ptr::null_mut()) };
}

#[test]
fn platform_and_version() {
    let platform = unsafe { CStr::from_ptr(abi::fmi2_get_types_platform()) };
    let version = unsafe { CStr::from_ptr(abi::fmi2_get_version()) };
    assert_eq!(platform.to_str(), Ok("default"));
    assert_eq!(version.to_str(), Ok("2.0"));
}
