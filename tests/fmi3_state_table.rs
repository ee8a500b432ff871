//! The FMI 3.0 Co-Simulation state machine: every fmi3 function that takes an instance, in
//! every state a toy instance can be driven to, and in every state a MotionCueing instance
//! can be driven to with either `algorithm` (1 the washout, 2 predictive: the table holds for
//! the planner too), against a table written from the FMI 3.0.2 standard's text, not from
//! the implementation (src/fmi/fmi3/functions.rs is never read here). The MotionCueing cases
//! also read back the algorithm each session runs and the references its step computed, and
//! require the two algorithms' to differ, so neither case can pass by running the other.
//!
//! The table, from the standard:
//! - §2.3.1 "Super State: FMU State Setable" (entered by fmi3InstantiateCoSimulation, left by
//!   fmi3FreeInstance or an fmi3Fatal): fmi3SetDebugLogging, fmi3Reset, fmi3FreeInstance and
//!   the six FMU state functions are allowed in every state but Fatal. "If any function called
//!   in super state FMU State Setable returns fmi3Error, the FMU enters state Terminated": the
//!   instance calls that state Error, and it must allow exactly what Terminated allows.
//! - §2.3 "State: Instantiated": fmi3Set{VariableType} (variability ≠ constant, initial exact
//!   or approx), fmi3EnterInitializationMode (→ Initialization Mode).
//! - §2.3 "State: Initialization Mode": fmi3Set{VariableType}, fmi3Get{VariableType},
//!   fmi3ExitInitializationMode: to Step Mode, or, where the master instantiated with
//!   `eventModeUsed`, to Event Mode (the Co-Simulation state machine's reading, as the
//!   Reference FMUs implement it; §2.3's sentence "changes the state to Event Mode (ME),
//!   Step Mode (CS)" names only the case without Event Mode).
//! - §2.3 "Super State: Initialized" (Event Mode, Step Mode and Step Discarded):
//!   fmi3Terminate (→ Terminated).
//! - §2.3 "State: Event Mode" (only with `eventModeUsed`): fmi3Set{VariableType} (inputs and
//!   tunable parameters), fmi3Get{VariableType}, fmi3SetClock/fmi3GetClock,
//!   fmi3UpdateDiscreteStates, fmi3EnterStepMode (→ Step Mode).
//! - §4.2 "State Machine for Co-Simulation", "State: Step Mode": fmi3Set{VariableType} (inputs
//!   and tunable parameters), fmi3Get{VariableType}, fmi3DoStep, fmi3EnterEventMode
//!   (→ Event Mode; "must not be called, if fmi3InstantiateCoSimulation signaled
//!   eventModeUsed = fmi3False").
//! - Step Discarded (the state after fmi3DoStep returned fmi3Discard): fmi3Get{VariableType}
//!   to inspect the values, fmi3Terminate, and the super state's functions (restore an FMU
//!   state with fmi3SetFMUState); no fmi3DoStep, no fmi3Set{VariableType}.
//! - §2.3 "State: Terminated": fmi3Get{VariableType} ("the final values ... can be
//!   retrieved") and the super state's functions.
//! - Fatal: the instance is unusable; only fmi3FreeInstance (tested separately) is allowed.
//!
//! A call the table forbids must return fmi3Error, log exactly one "illegal call sequence"
//! error naming the function and the state, and change nothing (the serialized FMU state
//! before and after is byte-identical). The functions that do not apply to these
//! Co-Simulation FMUs (Model Exchange, Scheduled Execution, clocks with values, derivatives,
//! configuration; §2.3 lists them in their states) must return fmi3Error with a logged reason
//! and change nothing in every state; which message they log (the reason or "illegal call
//! sequence") is not asserted.

#[path = "support/fmi3_calls.rs"]
mod fmi3_calls;
#[path = "support/fmi3_states.rs"]
mod fmi3_states;
mod fmi3_support;

use std::ffi::c_char;
use std::ptr;

use fmi3_calls::*;
use fmi3_states::*;
use fmi3_support::toy::{vr, Toy};
use fmi3_support::*;
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmus::CueingFmu;

/// A toy session (with `eventModeUsed`, so that Event Mode is reachable) in `state`, and an
/// FMU state taken right after instantiation.
fn toy_session_in(state: Reach) -> (Session<Toy>, Fmi3FmuState) {
    let s = Session::<Toy>::with(false, true);
    let saved = s.get_state();
    match state {
        // k = 0 makes the toy's initialization fail (fmi3Error), k = PANIC_K panic.
        Error => assert_eq!(s.set_f64(&[vr::K], &[0.0]), Fmi3Status::Ok),
        Fatal => assert_eq!(s.set_i32(&[vr::PANIC_AT_STEP], &[0]), Fmi3Status::Ok),
        _ => {}
    }
    reach(&s, state, |s| {
        assert_eq!(s.set_f64(&[vr::DISCARD_ABOVE], &[-1.0]), Fmi3Status::Ok);
    });
    (s, saved)
}

/// The states of the table a MotionCueing instance can be driven to. Not Step Discarded:
/// its step has no failure (the workspace guard holds the last reference where it cannot
/// place a new one; tests/abi_state_machine.rs, `motion_cueing_steps_never_fail`); not
/// Fatal: no input reaches a panic. Those two columns are the toy's.
const CUEING_REACHABLE: [Reach; 6] = [
    Instantiated,
    InitializationMode,
    EventMode,
    StepMode,
    Terminated,
    Error,
];

/// A MotionCueing session with `algorithm` (1 the washout, 2 predictive), `eventModeUsed`,
/// and a braking-like cue f_x = -4 m/s² set, in `state`; and an FMU state taken right
/// after instantiation. Error: `omega_heave` = 2000 1/s, which fmi3ExitInitializationMode
/// refuses.
fn cueing_session_in(algorithm: i32, state: Reach) -> (Session<CueingFmu>, Fmi3FmuState) {
    let s = Session::<CueingFmu>::with(false, true);
    let saved = s.get_state();
    let set = |name: &str, value: f64| {
        let status = s.set_f64(&[fmi3_vr::<CueingFmu>(name)], &[value]);
        assert_eq!(status, Fmi3Status::Ok, "{name}: {:?}", s.log.lines());
    };
    let algorithm_vr = fmi3_vr::<CueingFmu>("algorithm");
    assert_eq!(s.set_i32(&[algorithm_vr], &[algorithm]), Fmi3Status::Ok);
    set("f_x", CUE_F_X);
    if state == Error {
        // Inside the declared range (fmi3SetFloat64 takes it), refused at initialization's
        // end (the heave high-pass's frequency must stay below half the Nyquist frequency).
        set("omega_heave", 2000.0);
    }
    reach(&s, state, |_| {
        unreachable!("MotionCueing has no Step Discarded")
    });
    if state != Instantiated {
        // The instance runs the algorithm asked for (read back from the FMU).
        assert_eq!(
            s.get_i32(&[algorithm_vr], 1),
            (Fmi3Status::Ok, vec![algorithm])
        );
        s.log.clear();
    }
    (s, saved)
}

/// The cue the MotionCueing sessions are given (m/s²).
const CUE_F_X: f64 = -4.0;

/// Drives a fresh session (still Instantiated, its failure for Error or Fatal arranged) to
/// `state`; `discard` arranges the next step's fmi3Discard. Leaves the log empty.
fn reach<M: TableModel>(s: &Session<M>, state: Reach, discard: impl FnOnce(&Session<M>)) {
    if state != Instantiated {
        assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    }
    match state {
        Instantiated | InitializationMode => {}
        Error => assert_eq!(s.exit_init(), Fmi3Status::Error),
        // With eventModeUsed, initialization ends in Event Mode.
        _ => assert_eq!(s.exit_init(), Fmi3Status::Ok, "{:?}", s.log.lines()),
    }
    if !matches!(state, Instantiated | InitializationMode | EventMode | Error) {
        assert_eq!(enter_step_mode(s), Fmi3Status::Ok, "{:?}", s.log.lines());
    }
    match state {
        StepDiscarded => {
            discard(s);
            assert_eq!(s.step(0.0, H).status, Fmi3Status::Discard);
        }
        Terminated => assert_eq!(s.terminate(), Fmi3Status::Ok),
        Fatal => assert_eq!(s.step(0.0, H).status, Fmi3Status::Fatal),
        _ => {}
    }
    s.log.clear();
    assert_eq!(state_name(s), name_of(state));
}

/// Every row of the table in every state of `reachable`, each on a fresh session from
/// `session_in`; `after` sees each session after its call (for the model's own checks).
/// Returns the number of cells checked.
fn check_table<M: TableModel>(
    reachable: &[Reach],
    session_in: impl Fn(Reach) -> (Session<M>, Fmi3FmuState),
    mut after: impl FnMut(&Row<M>, Reach, &Session<M>),
) -> usize {
    let bytes = valid_bytes::<M>();
    let rows = table::<M>();
    // Every function of fmi3Functions.h that takes an instance, but fmi3FreeInstance (below).
    assert_eq!(rows.len(), 70);
    let mut names: Vec<&str> = rows.iter().map(|r| r.function).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 70, "a function is listed twice");
    let mut checked = 0;
    for row in &rows {
        for &state in reachable {
            let (s, saved) = session_in(state);
            let before = snapshot(&s, state);
            let status = (row.call)(&s, saved, &bytes);
            let lines = s.log.take();
            let context = format!(
                "{} {} in {}: {status:?} {lines:?}",
                M::MODEL_IDENTIFIER,
                row.function,
                name_of(state)
            );
            let illegal = format!(
                "{}: illegal call sequence (state {})",
                row.function,
                name_of(state)
            );
            let refused = match row.expect {
                Expect::Allowed {
                    states,
                    status: expected,
                    next,
                } if states.contains(&state) => {
                    assert_eq!(status, expected, "{context}");
                    assert!(
                        lines
                            .iter()
                            .all(|l| !l.message.contains("illegal call sequence")),
                        "{context}"
                    );
                    assert_eq!(state_name(&s), name_of(next.unwrap_or(state)), "{context}");
                    false
                }
                Expect::Allowed { .. } => {
                    assert_eq!(lines.len(), 1, "{context}");
                    assert!(lines[0].message.starts_with(&illegal), "{context}");
                    true
                }
                Expect::NotProvided => {
                    assert_eq!(lines.len(), 1, "{context}");
                    assert!(
                        lines[0].message.starts_with(&format!("{}: ", row.function)),
                        "{context}"
                    );
                    true
                }
            };
            if refused {
                assert_eq!(status, Fmi3Status::Error, "{context}");
                assert_eq!(lines[0].status, Fmi3Status::Error, "{context}");
                assert_eq!(lines[0].category, "logStatusError", "{context}");
                assert_eq!(
                    state_name(&s),
                    name_of(state),
                    "{context}: a refused call changed the state"
                );
                assert_eq!(
                    snapshot(&s, state),
                    before,
                    "{context}: a refused call changed the instance"
                );
            }
            after(row, state, &s);
            checked += 1;
        }
    }
    checked
}

#[test]
fn every_function_in_every_reachable_state_follows_the_standard() {
    let checked = check_table(&REACHABLE, toy_session_in, |_, _, _| {});
    assert_eq!(checked, 70 * REACHABLE.len());
}

/// The table on MotionCueing with `algorithm`; returns the references (roll, pitch, heave)
/// its one fmi3DoStep in Step Mode computed from [`CUE_F_X`].
fn motion_cueing_follows_the_table(algorithm: i32) -> Vec<f64> {
    let references: Vec<u32> = ["roll_ref", "pitch_ref", "heave_ref"]
        .map(fmi3_vr::<CueingFmu>)
        .to_vec();
    let mut stepped = None;
    let checked = check_table(
        &CUEING_REACHABLE,
        |state| cueing_session_in(algorithm, state),
        |row, state, s| {
            if row.function == "fmi3DoStep" && state == StepMode {
                let (status, values) = s.get_f64(&references, 3);
                assert_eq!(status, Fmi3Status::Ok);
                stepped = Some(values);
            }
        },
    );
    assert_eq!(checked, 70 * CUEING_REACHABLE.len());
    let references = stepped.expect("fmi3DoStep ran in Step Mode");
    assert!(references.iter().all(|r| r.is_finite()), "{references:?}");
    // A braking cue tilts the platform (pitch) from the first step on, with either
    // algorithm.
    assert!(references[1] != 0.0, "{references:?}");
    references
}

#[test]
fn motion_cueing_follows_the_standard_with_either_algorithm() {
    let washout = motion_cueing_follows_the_table(1);
    let predictive = motion_cueing_follows_the_table(2);
    // The two cases run two algorithms, not one twice.
    assert_ne!(washout, predictive);
}

#[test]
fn enter_event_mode_needs_event_mode_used() {
    let s = Session::<Toy>::started(0.0);
    let before = snapshot(&s, StepMode);
    assert_eq!(enter_event_mode(&s), Fmi3Status::Error);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].message.starts_with("fmi3EnterEventMode: "),
        "{lines:?}"
    );
    assert!(lines[0].message.contains("eventModeUsed"), "{lines:?}");
    assert_eq!(state_name(&s), "StepMode");
    assert_eq!(snapshot(&s, StepMode), before);
}

#[test]
fn initialization_ends_in_step_mode_without_event_mode_used() {
    let s = Session::<Toy>::with(false, false);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(state_name(&s), "StepMode");
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
}

#[test]
fn free_instance_works_in_every_state_and_on_null() {
    for state in REACHABLE {
        let (s, _saved) = toy_session_in(state);
        // An FMU state still held must not keep the instance from being freed (nor leak).
        let _more = (state != Fatal).then(|| s.get_state());
        drop(s);
    }
    unsafe { abi::fmi3FreeInstance::<Toy>(ptr::null_mut()) };
}

#[test]
fn the_version_is_3_0() {
    let version = unsafe { std::ffi::CStr::from_ptr(abi::fmi3GetVersion() as *const c_char) };
    assert_eq!(version.to_str(), Ok("3.0"));
}
