//! Step outcomes (discard, panic, warning) and what reaches the master's logger.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::ffi::c_int;

use fmi2_support::toy::{vr, Toy, PANIC_K};
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::types::*;
use pneumatic_platform::fmi::{LogCategory, LOG_CATEGORIES};

// ----- discard, panic ---------------------------------------------------------------------

#[test]
fn a_discarded_step_keeps_the_start_and_enters_step_failed() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_real(vr::DISCARD_ABOVE, 0.012), Fmi2Status::Ok);
    let before = s.get_state();
    assert_eq!(s.step(0.0, H), Fmi2Status::Ok);
    assert_eq!(s.step(H, H), Fmi2Status::Ok);
    let x = s.get_real(vr::X).expect("x");
    // The master's communication point, a little off the FMU's own sum but within tolerance.
    let t2 = 2.0 * H + 1e-13;
    assert_eq!(s.step(t2, H), Fmi2Status::Discard);
    let lines = s.log.take();
    assert_eq!(
        lines.len(),
        1,
        "the reason of a discarded step is always sent: {lines:?}"
    );
    assert_eq!(lines[0].category, "logStatusDiscard");
    assert_eq!(s.state_name(), "StepFailed");
    assert_eq!(
        s.last_successful_time(),
        Ok(t2),
        "the discarded step's start"
    );
    assert_eq!(s.terminated_status(), Ok(FMI2_FALSE));
    assert_eq!(s.get_real(vr::X), Ok(x), "the model kept the step's start");
    assert_eq!(
        s.step(2.0 * H, H / 2.0),
        Fmi2Status::Error,
        "no steps in StepFailed"
    );
    // Roll back and go on.
    assert_eq!(s.set_state(before), Fmi2Status::Ok);
    assert_eq!(s.state_name(), "StepComplete");
    assert_eq!(s.step(0.0, H), Fmi2Status::Ok);
    assert_eq!(s.terminate(), Fmi2Status::Ok);
}

#[test]
fn discard_messages_are_sent_even_with_debug_logging_off() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_debug_logging(false, &[]), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::DISCARD_ABOVE, -1.0), Fmi2Status::Ok);
    assert_eq!(s.step(0.0, H), Fmi2Status::Discard);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].status, Fmi2Status::Discard as c_int);
    assert_eq!(lines[0].category, "logStatusDiscard");
    assert!(lines[0]
        .message
        .starts_with("fmi2DoStep: the step from t = 0 over h = 0.01 was discarded"));
    assert!(lines[0]
        .message
        .ends_with("x would reach 0.005 > discard_above"));
    assert_eq!(s.reset(), Fmi2Status::Ok, "reset from StepFailed");
    assert_eq!(s.state_name(), "Instantiated");
}

#[test]
fn a_panicking_step_is_fatal_and_the_instance_can_still_be_freed() {
    let s = Session::<Toy>::new();
    assert_eq!(s.set_integer(vr::PANIC_AT_STEP, 2), Fmi2Status::Ok);
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    let _unfreed_state = s.get_state();
    assert_eq!(s.step(0.0, H), Fmi2Status::Ok);
    assert_eq!(s.step(H, H), Fmi2Status::Ok);
    assert_eq!(s.step(2.0 * H, H), Fmi2Status::Fatal);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].status, Fmi2Status::Fatal as c_int);
    assert_eq!(lines[0].category, "logStatusFatal");
    assert!(
        lines[0]
            .message
            .starts_with("fmi2DoStep: internal error (panic: toy panic at step 2)"),
        "{}",
        lines[0].message
    );
    assert_eq!(s.state_name(), "Fatal");
    assert_eq!(s.get_real(vr::X), Err(Fmi2Status::Error));
    assert_eq!(s.reset(), Fmi2Status::Error);
    s.free();
}

#[test]
fn a_panicking_initialization_is_fatal() {
    let s = Session::<Toy>::new();
    assert_eq!(s.set_real(vr::K, PANIC_K), Fmi2Status::Ok);
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Err(Fmi2Status::Fatal));
    assert!(s.log.take()[0]
        .message
        .contains("panic: toy panic in initialize"));
    assert_eq!(s.exit_init(), Fmi2Status::Error);
    assert_eq!(s.state_name(), "Fatal");
}

#[test]
fn warnings_reach_the_master_with_fmi2_warning() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_real(vr::U, 6.0), Fmi2Status::Ok);
    assert_eq!(s.step(0.0, H), Fmi2Status::Warning);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].status, Fmi2Status::Warning as c_int);
    assert_eq!(lines[0].category, "logStatusWarning");
    assert_eq!(lines[0].message, "fmi2DoStep at t = 0: u = 6 is large");
    assert_eq!(s.state_name(), "StepComplete");
    assert_eq!(s.last_successful_time(), Ok(H));
}

// ----- logging -----------------------------------------------------------------------------

#[test]
fn debug_categories_are_off_by_default_and_follow_set_debug_logging() {
    let s = Session::<Toy>::started(0.0);
    let mut t = 0.0;
    let mut step = |s: &Session<Toy>| {
        assert_eq!(s.step(t, H), Fmi2Status::Ok);
        t += H;
    };
    for _ in 0..5 {
        step(&s);
    }
    assert!(s.log.take().is_empty(), "nothing is logged by default");
    assert_eq!(s.set_debug_logging(true, &[c"logCalls"]), Fmi2Status::Ok);
    step(&s);
    assert_eq!(s.get_reals(&[vr::X, vr::U]).map(|v| v.len()), Ok(2));
    let lines = s.log.take();
    let messages: Vec<&str> = lines.iter().map(|l| l.message.as_str()).collect();
    assert_eq!(messages.len(), 3, "{messages:?}");
    assert!(
        messages[0].starts_with("fmi2SetDebugLogging(loggingOn = true, categories = [logCalls])")
    );
    assert!(
        messages[1].starts_with("fmi2DoStep(currentCommunicationPoint = 0.0"),
        "{}",
        messages[1]
    );
    assert!(
        messages[1].ends_with(", communicationStepSize = 0.01)"),
        "{}",
        messages[1]
    );
    assert!(
        messages[2].starts_with("fmi2GetReal: x = "),
        "{}",
        messages[2]
    );
    assert!(messages[2].ends_with(", u = 0"));
    assert!(lines
        .iter()
        .all(|l| l.category == "logCalls" && l.status == 0 && l.instance == "toy"));
    // logEvents: the toy reports every fifth step count.
    assert_eq!(s.set_debug_logging(true, &[c"logEvents"]), Fmi2Status::Ok);
    for _ in 0..5 {
        step(&s);
    }
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].category, "logEvents");
    assert!(
        lines[0].message.starts_with("fmi2DoStep at t = 0.0"),
        "{}",
        lines[0].message
    );
    assert!(
        lines[0].message.ends_with(": step counter reached 10"),
        "{}",
        lines[0].message
    );
    // Off again: errors still arrive.
    assert_eq!(s.set_debug_logging(false, &[]), Fmi2Status::Ok);
    step(&s);
    assert_eq!(s.set_real(vr::X, 1.0), Fmi2Status::Error);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].category, "logStatusError");
}

#[test]
fn every_message_is_passed_as_format_percent_s() {
    let s = Session::<Toy>::with_logging(true);
    assert_eq!(s.set_real(vr::U, 1.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(999, 1.0), Fmi2Status::Error);
    assert_eq!(s.set_debug_logging(true, &[c"%n%s%d"]), Fmi2Status::Error);
    let lines = s.log.take();
    assert!(lines.len() >= 4, "{lines:?}");
    assert!(lines.iter().all(|l| l.format == "%s"), "{lines:?}");
    assert!(lines
        .last()
        .is_some_and(|l| l.message.contains("\"%n%s%d\"")));
}

#[test]
fn logging_on_at_instantiation_enables_every_debug_category() {
    let s = Session::<Toy>::with_logging(true);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0]
        .message
        .starts_with("fmi2Instantiate(instanceName = \"toy\", loggingOn = true)"));
    assert!(
        lines[0]
            .message
            .ends_with("resources at /tmp/toy/resources/"),
        "{}",
        lines[0].message
    );
}

#[test]
fn the_declared_log_categories() {
    let names: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
    assert_eq!(
        names,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logCalls"
        ]
    );
    for category in LogCategory::ALL {
        assert!(LOG_CATEGORIES.contains(&(category.name(), category.description())));
    }
    // Each declared category is accepted by fmi2SetDebugLogging.
    let s = Session::<Toy>::new();
    for &(name, _) in LOG_CATEGORIES {
        let name = std::ffi::CString::new(name).expect("no NUL");
        assert_eq!(s.set_debug_logging(true, &[&name]), Fmi2Status::Ok);
    }
}
