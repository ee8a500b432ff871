//! Getting and setting values, arguments, initialization, and refusals that change nothing.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::ffi::c_char;
use std::ptr;

use fmi2_support::toy::{vr, Other, Toy};
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::types::*;

// ----- refusals change nothing -----------------------------------------------------------

/// Runs 60 steps with u = sin(i); `disturb` is called before step 30.
fn trajectory(disturb: impl Fn(&Session<Toy>, f64)) -> Vec<u64> {
    let s = Session::<Toy>::started(0.0);
    let mut t = 0.0;
    let mut xs = Vec::new();
    for i in 0..60 {
        assert_eq!(s.set_real(vr::U, (i as f64).sin()), Fmi2Status::Ok);
        if i == 30 {
            disturb(&s, t);
        }
        assert_eq!(s.step(t, H), Fmi2Status::Ok);
        t += H;
        xs.push(s.get_real(vr::X).expect("x").to_bits());
        xs.push(s.get_integer(vr::STEPS).expect("steps") as u64);
    }
    xs
}

#[test]
fn refused_calls_change_nothing_and_the_run_continues() {
    let undisturbed = trajectory(|_, _| {});
    let refusals = std::cell::Cell::new(0);
    let disturbed = trajectory(|s, t| {
        let u = s.get_real(vr::U).expect("u");
        let expect_error = |status: Fmi2Status, what: &str, text: &str| {
            let lines = s.log.take();
            assert_eq!(status, Fmi2Status::Error, "{what}");
            assert_eq!(lines.len(), 1, "{what}: {lines:?}");
            assert!(
                lines[0].message.contains(text),
                "{what}: {:?} lacks {text:?}",
                lines[0].message
            );
            assert_eq!(lines[0].category, "logStatusError", "{what}");
            refusals.set(refusals.get() + 1);
        };
        expect_error(
            s.set_real(vr::U, f64::NAN),
            "NaN",
            "u (value reference 2) cannot be set to NaN",
        );
        expect_error(
            s.set_real(vr::U, f64::NEG_INFINITY),
            "-inf",
            "not a finite number",
        );
        expect_error(
            s.set_reals(&[vr::U, vr::X], &[7.0, 1.0]),
            "output in the list",
            "variable x (value reference 3) cannot be set",
        );
        expect_error(
            s.set_reals(&[vr::U, 999], &[7.0, 1.0]),
            "unknown vr",
            "no variable with value reference 999",
        );
        expect_error(
            s.set_real(vr::K, 2.0),
            "fixed parameter",
            "cannot be set in state StepComplete",
        );
        expect_error(
            s.set_real(vr::OFFSET, 2.0),
            "calculated parameter",
            "CalculatedParameter",
        );
        expect_error(
            s.set_integer(vr::U, 2),
            "Real as Integer",
            "is a Real, not an Integer",
        );
        expect_error(
            s.set_integer(vr::INCREMENT, 11),
            "above max",
            "above max = 10",
        );
        expect_error(
            s.set_integer(vr::MODE, 2),
            "enumeration parameter",
            "cannot be set in state StepComplete",
        );
        expect_error(
            s.set_boolean(vr::U, FMI2_TRUE),
            "Real as Boolean",
            "not a Boolean",
        );
        expect_error(
            s.set_reals(&[vr::U, vr::RATE], &[7.0, 20.0]),
            "rejected tunable",
            "rate = 20 exceeds 10",
        );
        expect_error(
            s.get_integer(vr::X)
                .map(|_| Fmi2Status::Ok)
                .unwrap_or_else(|e| e),
            "get Real as Integer",
            "is a Real",
        );
        expect_error(
            unsafe { abi::fmi2_get_real::<Toy>(s.c, &vr::X, 1, ptr::null_mut()) },
            "NULL value",
            "argument value is NULL",
        );
        expect_error(s.step(t, 0.0), "h = 0", "communicationStepSize = 0");
        expect_error(s.step(t, -H), "h < 0", "communicationStepSize = -0.01");
        expect_error(s.step(t, f64::NAN), "h NaN", "communicationStepSize = NaN");
        expect_error(
            s.step(t, f64::INFINITY),
            "h inf",
            "communicationStepSize = inf",
        );
        expect_error(
            s.step(f64::NAN, H),
            "t NaN",
            "currentCommunicationPoint = NaN",
        );
        expect_error(
            s.step(t + 1e-6, H),
            "t mismatch",
            &format!("does not match the FMU's time {t}"),
        );
        expect_error(s.step(f64::MAX, f64::MAX), "t overflow", "does not match");
        expect_error(
            s.enter_init(),
            "illegal call",
            "illegal call sequence (state StepComplete)",
        );
        expect_error(
            s.set_state(ptr::null_mut()),
            "NULL FMU state",
            "argument FMUstate is NULL",
        );
        expect_error(
            s.set_state(0x1000 as Fmi2FmuState),
            "bogus FMU state",
            "was not created by this instance",
        );
        let mut bogus = 0x1000 as Fmi2FmuState;
        expect_error(
            s.free_state(&mut bogus),
            "bogus free",
            "was not created by this instance",
        );
        assert_eq!(bogus, 0x1000 as Fmi2FmuState);
        expect_error(
            s.deserialize(&[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13])
                .unwrap_err(),
            "random bytes",
            "wrong magic",
        );
        expect_error(
            s.set_debug_logging(true, &[c"logAll"]),
            "unknown category",
            "unknown log category \"logAll\"",
        );
        expect_error(
            s.set_debug_logging(true, &[c"logCalls", c"nonsense"]),
            "one unknown category",
            "\"nonsense\"",
        );
        // The unknown category must not have half-applied logCalls:
        assert_eq!(s.get_real(vr::X).map(|_| ()), Ok(()));
        assert!(
            s.log.take().is_empty(),
            "logCalls was switched on by a refused call"
        );
        assert_eq!(s.get_real(vr::U), Ok(u), "a refused call changed u");
    });
    assert_eq!(refusals.get(), 27);
    assert_eq!(disturbed, undisturbed);
}

#[test]
fn the_trajectory_is_the_toys_equation() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_real(vr::U, 2.0), Fmi2Status::Ok);
    let mut t = 0.0;
    for _ in 0..25 {
        assert_eq!(s.step(t, H), Fmi2Status::Ok);
        t += H;
    }
    assert_eq!(
        s.get_real(vr::X).map(f64::to_bits),
        Ok(expected_x(2.0, 25).to_bits())
    );
    assert_eq!(s.get_integer(vr::STEPS), Ok(25));
    assert_eq!(s.last_successful_time(), Ok(t));
}

#[test]
fn time_follows_the_masters_communication_points() {
    // A master computing t = n·h: 0.1 · 3 ≠ 0.1 + 0.1 + 0.1 in floating point; the FMU takes
    // the master's value within the tolerance and ends each step at exactly t + h.
    let s = Session::<Toy>::started(0.0);
    for n in 0..100 {
        let t = n as f64 * 0.1;
        assert_eq!(s.step(t, 0.1), Fmi2Status::Ok, "{n}: {:?}", s.log.lines());
        assert_eq!(s.last_successful_time(), Ok(t + 0.1));
    }
}

// ----- arguments ---------------------------------------------------------------------------

#[test]
fn null_component_is_refused_by_every_function() {
    let null = ptr::null_mut();
    let mut real = 0.0;
    let mut int = 0;
    let mut state: Fmi2FmuState = ptr::null_mut();
    let mut size = 0;
    let v = 0u32;
    unsafe {
        let statuses = [
            abi::fmi2_set_debug_logging::<Toy>(null, FMI2_TRUE, 0, ptr::null()),
            abi::fmi2_setup_experiment::<Toy>(null, 0, 0.0, 0.0, 0, 0.0),
            abi::fmi2_enter_initialization_mode::<Toy>(null),
            abi::fmi2_exit_initialization_mode::<Toy>(null),
            abi::fmi2_terminate::<Toy>(null),
            abi::fmi2_reset::<Toy>(null),
            abi::fmi2_get_real::<Toy>(null, &v, 1, &mut real),
            abi::fmi2_get_integer::<Toy>(null, &v, 1, &mut int),
            abi::fmi2_get_boolean::<Toy>(null, &v, 1, &mut int),
            abi::fmi2_get_string::<Toy>(null, &v, 0, ptr::null_mut()),
            abi::fmi2_set_real::<Toy>(null, &v, 1, &real),
            abi::fmi2_set_integer::<Toy>(null, &v, 1, &int),
            abi::fmi2_set_boolean::<Toy>(null, &v, 1, &int),
            abi::fmi2_set_string::<Toy>(null, &v, 0, ptr::null()),
            abi::fmi2_get_fmu_state::<Toy>(null, &mut state),
            abi::fmi2_set_fmu_state::<Toy>(null, state),
            abi::fmi2_free_fmu_state::<Toy>(null, &mut state),
            abi::fmi2_serialized_fmu_state_size::<Toy>(null, state, &mut size),
            abi::fmi2_serialize_fmu_state::<Toy>(null, state, ptr::null_mut(), 0),
            abi::fmi2_de_serialize_fmu_state::<Toy>(null, ptr::null(), 0, &mut state),
            abi::fmi2_get_directional_derivative::<Toy>(
                null,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            abi::fmi2_set_real_input_derivatives::<Toy>(
                null,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null(),
            ),
            abi::fmi2_get_real_output_derivatives::<Toy>(
                null,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            abi::fmi2_do_step::<Toy>(null, 0.0, H, FMI2_TRUE),
            abi::fmi2_cancel_step::<Toy>(null),
            abi::fmi2_get_status::<Toy>(null, FMI2_DO_STEP_STATUS, ptr::null_mut()),
            abi::fmi2_get_real_status::<Toy>(null, FMI2_LAST_SUCCESSFUL_TIME, &mut real),
            abi::fmi2_get_integer_status::<Toy>(null, FMI2_LAST_SUCCESSFUL_TIME, &mut int),
            abi::fmi2_get_boolean_status::<Toy>(null, FMI2_TERMINATED, &mut int),
            abi::fmi2_get_string_status::<Toy>(null, FMI2_PENDING_STATUS, ptr::null_mut()),
        ];
        assert!(
            statuses.iter().all(|&s| s == Fmi2Status::Error),
            "{statuses:?}"
        );
    }
}

#[test]
fn an_instance_of_another_model_is_refused() {
    let other = Session::<Other>::started(0.0);
    let mut real = 0.0;
    let status = unsafe { abi::fmi2_get_real::<Toy>(other.c, &vr::K, 1, &mut real) };
    assert_eq!(status, Fmi2Status::Error);
    assert_eq!(
        unsafe { abi::fmi2_do_step::<Toy>(other.c, 0.0, H, FMI2_TRUE) },
        Fmi2Status::Error
    );
    // The foreign call touched nothing: Other still steps from 0.
    assert_eq!(other.step(0.0, 0.1), Fmi2Status::Ok);
}

#[test]
fn null_arrays_are_refused_when_elements_are_expected() {
    let s = Session::<Toy>::started(0.0);
    let v = vr::U;
    let real = std::cell::Cell::new(1.0);
    let int = std::cell::Cell::new(1);
    let string = std::cell::Cell::new(ptr::null::<c_char>());
    type Case<'a> = (Box<dyn Fn() -> Fmi2Status + 'a>, &'static str);
    let cases: Vec<Case> = vec![
        (
            Box::new(|| unsafe { abi::fmi2_get_real::<Toy>(s.c, ptr::null(), 1, real.as_ptr()) }),
            "fmi2GetReal: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_real::<Toy>(s.c, &v, 1, ptr::null_mut()) }),
            "fmi2GetReal: argument value is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_integer::<Toy>(s.c, ptr::null(), 1, int.as_ptr()) }),
            "fmi2GetInteger: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_integer::<Toy>(s.c, &v, 1, ptr::null_mut()) }),
            "fmi2GetInteger: argument value is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_boolean::<Toy>(s.c, ptr::null(), 1, int.as_ptr()) }),
            "fmi2GetBoolean: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_boolean::<Toy>(s.c, &v, 1, ptr::null_mut()) }),
            "fmi2GetBoolean: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_string::<Toy>(s.c, ptr::null(), 1, string.as_ptr())
            }),
            "fmi2GetString: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_string::<Toy>(s.c, &v, 1, ptr::null_mut()) }),
            "fmi2GetString: argument value is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_real::<Toy>(s.c, ptr::null(), 1, real.as_ptr()) }),
            "fmi2SetReal: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_real::<Toy>(s.c, &v, 1, ptr::null()) }),
            "fmi2SetReal: argument value is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_integer::<Toy>(s.c, ptr::null(), 1, int.as_ptr()) }),
            "fmi2SetInteger: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_integer::<Toy>(s.c, &v, 1, ptr::null()) }),
            "fmi2SetInteger: argument value is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_boolean::<Toy>(s.c, ptr::null(), 1, int.as_ptr()) }),
            "fmi2SetBoolean: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_boolean::<Toy>(s.c, &v, 1, ptr::null()) }),
            "fmi2SetBoolean: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_set_string::<Toy>(s.c, ptr::null(), 1, string.as_ptr())
            }),
            "fmi2SetString: argument vr is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_string::<Toy>(s.c, &v, 1, ptr::null()) }),
            "fmi2SetString: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_set_debug_logging::<Toy>(s.c, FMI2_TRUE, 1, ptr::null())
            }),
            "fmi2SetDebugLogging: argument categories is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_set_debug_logging::<Toy>(s.c, FMI2_TRUE, 1, [ptr::null()].as_ptr())
            }),
            "fmi2SetDebugLogging: argument categories[i] is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_get_fmu_state::<Toy>(s.c, ptr::null_mut()) }),
            "fmi2GetFMUstate: argument FMUstate is NULL",
        ),
        (
            Box::new(|| unsafe { abi::fmi2_set_fmu_state::<Toy>(s.c, ptr::null_mut()) }),
            "fmi2SetFMUstate: argument FMUstate is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_serialized_fmu_state_size::<Toy>(s.c, s.get_state(), ptr::null_mut())
            }),
            "fmi2SerializedFMUstateSize: argument size is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_serialized_fmu_state_size::<Toy>(s.c, ptr::null_mut(), &mut 0)
            }),
            "fmi2SerializedFMUstateSize: FMUstate 0x0 was not created by this instance",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_serialize_fmu_state::<Toy>(s.c, s.get_state(), ptr::null_mut(), 100)
            }),
            "fmi2SerializeFMUstate: argument serializedState is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_serialize_fmu_state::<Toy>(
                    s.c,
                    ptr::null_mut(),
                    [0 as c_char; 8].as_mut_ptr(),
                    8,
                )
            }),
            "fmi2SerializeFMUstate: FMUstate 0x0 was not created",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_de_serialize_fmu_state::<Toy>(s.c, ptr::null(), 100, &mut ptr::null_mut())
            }),
            "fmi2DeSerializeFMUstate: argument serializedState is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_de_serialize_fmu_state::<Toy>(
                    s.c,
                    [0 as c_char; 8].as_ptr(),
                    8,
                    ptr::null_mut(),
                )
            }),
            "fmi2DeSerializeFMUstate: argument FMUstate is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_status::<Toy>(s.c, FMI2_DO_STEP_STATUS, ptr::null_mut())
            }),
            "fmi2GetStatus: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_real_status::<Toy>(s.c, FMI2_LAST_SUCCESSFUL_TIME, ptr::null_mut())
            }),
            "fmi2GetRealStatus: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_integer_status::<Toy>(s.c, FMI2_LAST_SUCCESSFUL_TIME, ptr::null_mut())
            }),
            "fmi2GetIntegerStatus: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_boolean_status::<Toy>(s.c, FMI2_TERMINATED, ptr::null_mut())
            }),
            "fmi2GetBooleanStatus: argument value is NULL",
        ),
        (
            Box::new(|| unsafe {
                abi::fmi2_get_string_status::<Toy>(s.c, FMI2_PENDING_STATUS, ptr::null_mut())
            }),
            "fmi2GetStringStatus: argument value is NULL",
        ),
    ];
    for (call, message) in cases {
        let status = call();
        let lines = s.log.take();
        assert_eq!(status, Fmi2Status::Error, "{message}");
        assert_eq!(lines.len(), 1, "{message}: {lines:?}");
        assert!(
            lines[0].message.starts_with(message),
            "{:?} is not {message:?}",
            lines[0].message
        );
    }
    // FreeFMUstate with NULL is a no-op, both ways.
    assert_eq!(
        unsafe { abi::fmi2_free_fmu_state::<Toy>(s.c, ptr::null_mut()) },
        Fmi2Status::Ok
    );
    let mut null_state: Fmi2FmuState = ptr::null_mut();
    assert_eq!(s.free_state(&mut null_state), Fmi2Status::Ok);
    // The run continues as if nothing happened.
    assert_eq!(s.step(0.0, H), Fmi2Status::Ok);
    assert_eq!(
        s.get_real(vr::X).map(f64::to_bits),
        Ok(expected_x(0.0, 1).to_bits())
    );
}

#[test]
fn zero_elements_need_no_arrays() {
    let s = Session::<Toy>::new();
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    let null_vr: *const u32 = ptr::null();
    unsafe {
        assert_eq!(
            abi::fmi2_set_real::<Toy>(s.c, null_vr, 0, ptr::null()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_set_integer::<Toy>(s.c, null_vr, 0, ptr::null()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_set_boolean::<Toy>(s.c, null_vr, 0, ptr::null()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_get_real::<Toy>(s.c, null_vr, 0, ptr::null_mut()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_get_integer::<Toy>(s.c, null_vr, 0, ptr::null_mut()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_get_boolean::<Toy>(s.c, null_vr, 0, ptr::null_mut()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_get_string::<Toy>(s.c, null_vr, 0, ptr::null_mut()),
            Fmi2Status::Ok
        );
        assert_eq!(
            abi::fmi2_set_string::<Toy>(s.c, null_vr, 0, ptr::null()),
            Fmi2Status::Ok
        );
    }
    assert!(s.log.lines().is_empty(), "{:?}", s.log.lines());
}

#[test]
fn strings_do_not_exist() {
    let s = Session::<Toy>::started(0.0);
    let mut string: Fmi2String = ptr::null();
    let text = c"hello".as_ptr();
    unsafe {
        assert_eq!(
            abi::fmi2_get_string::<Toy>(s.c, &vr::U, 1, &mut string),
            Fmi2Status::Error
        );
        assert_eq!(
            abi::fmi2_set_string::<Toy>(s.c, &vr::U, 1, &text),
            Fmi2Status::Error
        );
        assert_eq!(
            abi::fmi2_set_string::<Toy>(s.c, &500u32, 1, &text),
            Fmi2Status::Error
        );
    }
    let messages: Vec<String> = s.log.take().into_iter().map(|l| l.message).collect();
    assert_eq!(
        messages,
        [
            "fmi2GetString: variable u (value reference 2) is a Real, not a String",
            "fmi2SetString: variable u (value reference 2) is a Real, not a String",
            "fmi2SetString: there is no variable with value reference 500",
        ]
    );
    assert!(string.is_null());
}

#[test]
fn every_variable_type_reads_and_writes() {
    let s = Session::<Toy>::new();
    assert_eq!(s.set_integer(vr::MODE, 2), Fmi2Status::Ok);
    assert_eq!(
        s.set_integer(vr::MODE, 3),
        Fmi2Status::Error,
        "3 is not a Direction item"
    );
    assert!(s.log.take()[0]
        .message
        .contains("not an item of the enumeration Direction"));
    assert_eq!(
        s.set_boolean(vr::ENABLED, 7),
        Fmi2Status::Ok,
        "C truth: non-zero is true"
    );
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    assert_eq!(s.get_integer(vr::MODE), Ok(2));
    assert_eq!(s.get_boolean(vr::ENABLED), Ok(FMI2_TRUE));
    assert_eq!(s.set_real(vr::U, 1.0), Fmi2Status::Ok);
    assert_eq!(s.step(0.0, H), Fmi2Status::Ok);
    // mode 2 = down: x' = -k·u + rate = -0.5
    assert_eq!(s.get_real(vr::X), Ok(H * -0.5));
    assert_eq!(s.set_boolean(vr::ENABLED, FMI2_FALSE), Fmi2Status::Ok);
    assert_eq!(s.get_boolean(vr::ENABLED), Ok(FMI2_FALSE));
    assert_eq!(s.step(H, H), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::X), Ok(H * -0.5), "disabled: x holds");
    assert_eq!(s.set_integer(vr::INCREMENT, -10), Fmi2Status::Ok);
    assert_eq!(s.step(2.0 * H, H), Fmi2Status::Ok);
    assert_eq!(s.get_integer(vr::STEPS), Ok(2 - 10));
    // Several values in one call, in the order given.
    assert_eq!(s.get_reals(&[vr::U, vr::K, vr::U]), Ok(vec![1.0, 1.0, 1.0]));
}

#[test]
fn what_may_be_set_depends_on_the_state() {
    let s = Session::<Toy>::new();
    // Instantiated: parameters, inputs, an approx local; not outputs or calculated ones.
    assert_eq!(s.set_real(vr::K, 3.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::GUESS, 0.25), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::RATE, 1.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::U, 1.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::X, 1.0), Fmi2Status::Error);
    assert_eq!(s.set_real(vr::OFFSET, 1.0), Fmi2Status::Error);
    assert_eq!(
        s.set_real(vr::K, 101.0),
        Fmi2Status::Error,
        "k has max = 100"
    );
    assert_eq!(s.set_real(vr::K, -1.0), Fmi2Status::Error, "k has min = 0");
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    // InitializationMode: initial exact and inputs, no longer the approx local.
    assert_eq!(s.set_real(vr::K, 4.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::GUESS, 0.5), Fmi2Status::Error);
    assert_eq!(s.set_real(vr::U, 2.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::X, 1.0), Fmi2Status::Error);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    // StepComplete: inputs and tunable parameters only.
    assert_eq!(s.set_real(vr::U, 3.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::RATE, 2.0), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::K, 5.0), Fmi2Status::Error);
    assert_eq!(s.set_real(vr::X0, 5.0), Fmi2Status::Error);
    assert_eq!(s.set_integer(vr::PANIC_AT_STEP, 5), Fmi2Status::Error);
    let refused: Vec<String> = s.log.take().into_iter().map(|l| l.message).collect();
    assert_eq!(refused.len(), 9, "{refused:?}");
    assert!(refused[0].starts_with(
        "fmi2SetReal: variable x (value reference 3) cannot be set in state Instantiated"
    ));
    assert!(
        refused[4].contains("guess") && refused[4].contains("initial=\"approx\""),
        "{}",
        refused[4]
    );
    assert!(
        refused[6].contains("variable k (value reference 0) cannot be set in state StepComplete")
    );
    assert_eq!(
        s.get_reals(&[vr::K, vr::GUESS, vr::U, vr::RATE]),
        Ok(vec![4.0, 0.25, 3.0, 2.0])
    );
}

#[test]
fn a_rejected_tunable_parameter_restores_everything_set_with_it() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(
        s.set_reals(&[vr::U, vr::RATE, vr::DISCARD_ABOVE], &[4.0, 11.0, 5.0]),
        Fmi2Status::Error
    );
    let lines = s.log.take();
    assert_eq!(lines.len(), 1);
    assert_eq!(
        lines[0].message,
        "fmi2SetReal: the new parameter values were rejected, the previous ones are kept: rate = 11 exceeds 10"
    );
    assert_eq!(
        s.get_reals(&[vr::U, vr::RATE, vr::DISCARD_ABOVE]),
        Ok(vec![0.0, 0.5, 1e9])
    );
    assert_eq!(s.set_reals(&[vr::U, vr::RATE], &[4.0, 9.0]), Fmi2Status::Ok);
    assert_eq!(s.get_reals(&[vr::U, vr::RATE]), Ok(vec![4.0, 9.0]));
}

// ----- lists set again (the layer checks a repeated list once) ---------------------------

/// The message of the one refusal logged since the last call.
fn refusal(s: &Session<Toy>) -> String {
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    lines[0].message.clone()
}

#[test]
fn a_list_accepted_before_is_checked_again_in_another_state() {
    let s = Session::<Toy>::new();
    for value in [1.0, 2.0] {
        assert_eq!(
            s.set_reals(&[vr::K, vr::U], &[value, value]),
            Fmi2Status::Ok
        );
    }
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.set_reals(&[vr::K, vr::U], &[3.0, 3.0]), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    // k is fixed after initialization, however often the list was accepted before.
    assert_eq!(s.set_reals(&[vr::K, vr::U], &[4.0, 4.0]), Fmi2Status::Error);
    assert!(
        refusal(&s).contains("variable k (value reference 0) cannot be set in state StepComplete")
    );
    assert_eq!(s.get_reals(&[vr::K, vr::U]), Ok(vec![3.0, 3.0]));
}

#[test]
fn a_repeated_list_still_refuses_bad_values_and_changes_nothing() {
    let s = Session::<Toy>::new();
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    // Bounded (k has min 0, max 100): each value is checked against its own limits.
    for value in [1.0, 2.0] {
        assert_eq!(
            s.set_reals(&[vr::U, vr::K], &[value, value]),
            Fmi2Status::Ok
        );
    }
    assert_eq!(
        s.set_reals(&[vr::U, vr::K], &[5.0, 101.0]),
        Fmi2Status::Error
    );
    assert!(refusal(&s).contains("the value is above max = 100"));
    assert_eq!(s.get_reals(&[vr::U, vr::K]), Ok(vec![2.0, 2.0]));
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    // Unbounded: any finite value, nothing else, in any position.
    for value in [1.0, 2.0] {
        assert_eq!(
            s.set_reals(&[vr::U, vr::U], &[value, value]),
            Fmi2Status::Ok
        );
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for values in [[5.0, bad], [bad, 5.0]] {
            assert_eq!(s.set_reals(&[vr::U, vr::U], &values), Fmi2Status::Error);
            assert!(refusal(&s).contains("the value is not a finite number"));
            assert_eq!(s.get_real(vr::U), Ok(2.0));
        }
    }
    assert_eq!(s.set_reals(&[vr::U, vr::U], &[6.0, 7.0]), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::U), Ok(7.0));
}

#[test]
fn a_list_differing_in_one_reference_is_checked_in_full() {
    let s = Session::<Toy>::started(0.0);
    for value in [1.0, 2.0] {
        assert_eq!(
            s.set_reals(&[vr::U, vr::U, vr::U], &[value; 3]),
            Fmi2Status::Ok
        );
    }
    for list in [
        [vr::X, vr::U, vr::U],
        [vr::U, vr::X, vr::U],
        [vr::U, vr::U, vr::X],
    ] {
        assert_eq!(s.set_reals(&list, &[3.0; 3]), Fmi2Status::Error);
        assert!(refusal(&s).contains("variable x (value reference 3) cannot be set"));
    }
    assert_eq!(
        s.set_reals(&[vr::U, vr::U, vr::COUNT], &[3.0; 3]),
        Fmi2Status::Error
    );
    assert!(refusal(&s).contains("there is no variable with value reference 14"));
    assert_eq!(s.set_reals(&[vr::U, vr::U], &[3.0; 2]), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::U), Ok(3.0));
}

#[test]
fn tunable_parameters_reach_the_model_however_often_they_are_set() {
    let s = Session::<Toy>::started(0.0);
    for rate in [1.0, 2.0, 3.0] {
        assert_eq!(
            s.set_reals(&[vr::U, vr::RATE], &[rate, rate]),
            Fmi2Status::Ok
        );
    }
    assert_eq!(
        s.set_reals(&[vr::U, vr::RATE], &[4.0, 11.0]),
        Fmi2Status::Error
    );
    assert!(refusal(&s).contains("rate = 11 exceeds 10"));
    assert_eq!(s.get_reals(&[vr::U, vr::RATE]), Ok(vec![3.0, 3.0]));
}

// ----- initialization ----------------------------------------------------------------------

#[test]
fn gets_in_initialization_mode_see_initialized_values() {
    let s = Session::<Toy>::new();
    assert_eq!(s.setup(2.5, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr::K, 3.0), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Ok(6.0));
    assert_eq!(s.set_real(vr::K, 4.0), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Ok(8.0));
    assert_eq!(s.get_real(vr::INITIALIZED_AT), Ok(2.5));
    // A failing initialization on a get: fmi2Error from the get, the mode stays.
    assert_eq!(s.set_real(vr::K, 0.0), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Err(Fmi2Status::Error));
    let lines = s.log.take();
    assert_eq!(
        lines[0].message,
        "fmi2GetReal: the model could not be initialized: k must be > 0 (k = 0)"
    );
    assert_eq!(s.state_name(), "InitializationMode");
    assert_eq!(
        s.get_real(vr::OFFSET),
        Err(Fmi2Status::Error),
        "still failing, nothing was half-applied"
    );
    assert_eq!(s.set_real(vr::K, 2.0), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Ok(4.0));
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    assert_eq!(s.last_successful_time(), Ok(2.5));
    assert_eq!(s.step(0.0, H), Fmi2Status::Error, "the run starts at 2.5");
    assert_eq!(s.step(2.5, H), Fmi2Status::Ok);
}

#[test]
fn a_failed_initialization_enters_error_and_reset_recovers() {
    let s = Session::<Toy>::new();
    assert_eq!(s.set_real(vr::K, 0.0), Fmi2Status::Ok);
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Error);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1);
    assert_eq!(
        lines[0].message,
        "fmi2ExitInitializationMode: the model could not be initialized: k must be > 0 (k = 0)"
    );
    assert_eq!(s.state_name(), "Error");
    assert_eq!(s.get_real(vr::K), Ok(0.0), "values can still be read");
    assert_eq!(s.step(0.0, H), Fmi2Status::Error);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(s.state_name(), "Instantiated");
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::K), Ok(1.0), "reset restored the default k");
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    assert_eq!(s.get_real(vr::OFFSET), Ok(2.0));
}

#[test]
fn reset_gives_the_same_run_as_a_new_instance() {
    let run = |s: &Session<Toy>| -> Vec<u64> {
        assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_init(), Fmi2Status::Ok);
        assert_eq!(s.exit_init(), Fmi2Status::Ok);
        (0..10)
            .map(|i| {
                assert_eq!(s.step(i as f64 * H, H), Fmi2Status::Ok);
                s.get_real(vr::X).expect("x").to_bits()
            })
            .collect()
    };
    let fresh = run(&Session::<Toy>::new());
    let s = Session::<Toy>::new();
    assert_eq!(s.set_real(vr::RATE, 3.0), Fmi2Status::Ok);
    let changed = run(&s);
    assert_ne!(changed, fresh);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(run(&s), fresh);
}

#[test]
fn setup_experiment_checks_its_times_and_the_stop_time_holds() {
    let s = Session::<Toy>::new();
    assert_eq!(s.setup(f64::NAN, None), Fmi2Status::Error);
    assert_eq!(s.setup(1.0, Some(0.5)), Fmi2Status::Error);
    assert_eq!(s.setup(0.0, Some(f64::INFINITY)), Fmi2Status::Error);
    assert_eq!(s.log.take().len(), 3);
    assert_eq!(s.setup(0.0, Some(0.03)), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(s.step(t, H), Fmi2Status::Ok);
        t += H;
    }
    assert_eq!(s.step(t, H), Fmi2Status::Error);
    let message = &s.log.take()[0].message;
    assert!(message.contains("after the stopTime 0.03"), "{message}");
    assert_eq!(s.state_name(), "StepComplete");
}

// ----- instances are independent -----------------------------------------------------------

fn solo_run(u: f64, n: usize) -> Vec<u64> {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_real(vr::U, u), Fmi2Status::Ok);
    (0..n)
        .map(|i| {
            assert_eq!(s.step(i as f64 * H, H), Fmi2Status::Ok);
            s.get_real(vr::X).expect("x").to_bits()
        })
        .collect()
}

#[test]
fn two_instances_do_not_see_each_other() {
    let a = Session::<Toy>::started(0.0);
    let b = Session::<Toy>::started(0.0);
    assert_eq!(a.set_real(vr::U, 1.0), Fmi2Status::Ok);
    assert_eq!(b.set_real(vr::U, -2.0), Fmi2Status::Ok);
    assert_eq!(b.set_debug_logging(true, &[c"logCalls"]), Fmi2Status::Ok);
    b.log.clear();
    let (mut xa, mut xb) = (Vec::new(), Vec::new());
    for i in 0..40 {
        assert_eq!(a.step(i as f64 * H, H), Fmi2Status::Ok);
        xa.push(a.get_real(vr::X).expect("x").to_bits());
        if i % 2 == 0 {
            let j = (i / 2) as f64;
            assert_eq!(b.step(j * H, H), Fmi2Status::Ok);
            xb.push(b.get_real(vr::X).expect("x").to_bits());
        }
    }
    assert_eq!(xa, solo_run(1.0, 40));
    assert_eq!(xb, solo_run(-2.0, 20));
    assert!(a.log.lines().is_empty(), "a's logging is its own");
    assert_eq!(b.log.lines().len(), 40);
    assert!(expected_x(1.0, 40) == f64::from_bits(xa[39]));
}

#[test]
fn instances_run_on_other_threads() {
    let handles: Vec<_> = [1.0, -0.5]
        .into_iter()
        .map(|u| {
            let s = Session::<Toy>::started(0.0);
            let c = s.c as usize;
            // The component moves to the worker thread as a plain address.
            let handle = std::thread::spawn(move || {
                let c = c as Fmi2Component;
                unsafe { abi::fmi2_set_real::<Toy>(c, &vr::U, 1, &u) };
                (0..50)
                    .map(|i| {
                        let mut x = 0.0;
                        unsafe {
                            assert_eq!(
                                abi::fmi2_do_step::<Toy>(c, i as f64 * H, H, 1),
                                Fmi2Status::Ok
                            );
                            assert_eq!(
                                abi::fmi2_get_real::<Toy>(c, &vr::X, 1, &mut x),
                                Fmi2Status::Ok
                            );
                        }
                        x.to_bits()
                    })
                    .collect::<Vec<u64>>()
            });
            (s, u, handle)
        })
        .collect();
    for (s, u, handle) in handles {
        let xs = handle.join().expect("worker");
        assert_eq!(xs, solo_run(u, 50));
        s.free();
    }
}
