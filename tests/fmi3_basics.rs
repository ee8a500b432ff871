//! The FMI 3.0 Co-Simulation functions in process: instantiation and its refusals,
//! initialization, stepping and fmi3DoStep's outputs, arrays and `nValues`, `time`, the
//! Int64 view of Enumerations, the functions that do not apply, discarded steps and FMU
//! states.
//!
//! Expected values are recomputed from the toys' equations (tests/fmi3_support/arrays.rs,
//! tests/fmi2_support/toy.rs) and the FMI 3.0 standard, never read back from the runtime.

mod fmi3_support;

use std::ptr;

use fmi3_support::arrays::{vr as avr, ArrayToy};
use fmi3_support::toy::{vr as tvr, Toy};
use fmi3_support::*;
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::shapes::{fmi3_variables, time_value_reference};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::MotionSystemFmu;

const H: f64 = 0.01;

/// Asserts that the last call logged exactly one error containing every one of `texts`.
fn assert_one_error(log: &Capture, what: &str, texts: &[&str]) {
    let lines = log.take();
    assert_eq!(lines.len(), 1, "{what}: {lines:?}");
    assert_eq!(lines[0].status, Fmi3Status::Error, "{what}: {lines:?}");
    assert_eq!(lines[0].category, "logStatusError", "{what}");
    for text in texts {
        assert!(
            lines[0].message.contains(text),
            "{what}: {:?} lacks {text:?}",
            lines[0].message
        );
    }
}

// ----- instantiation ---------------------------------------------------------------------

#[test]
fn instantiates_initializes_steps_and_frees() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_f64(&[tvr::U], &[2.0]), Fmi3Status::Ok);
    let mut t = 0.0;
    let mut x = 0.0;
    for n in 1..=10 {
        let step = s.step(t, H);
        assert_eq!(step.status, Fmi3Status::Ok, "{:?}", s.log.lines());
        assert_eq!(step.event_handling_needed, FMI3_FALSE);
        assert_eq!(step.terminate_simulation, FMI3_FALSE);
        assert_eq!(step.early_return, FMI3_FALSE);
        t += H;
        assert_eq!(step.last_successful_time.to_bits(), t.to_bits());
        // x' = k·u + rate with k = 1, rate = 0.5, in the toy's order of additions.
        x += H * (1.0 * 2.0 + 0.5);
        assert_eq!(s.get_f64(&[tvr::X], 1), (Fmi3Status::Ok, vec![x]));
        assert_eq!(s.get_i32(&[tvr::STEPS], 1), (Fmi3Status::Ok, vec![n]));
    }
    assert_eq!(s.terminate(), Fmi3Status::Ok);
    assert!(s.log.lines().is_empty(), "{:?}", s.log.lines());
}

#[test]
fn a_wrong_or_missing_token_or_name_is_refused_and_logged() {
    let log = Capture::default();
    let good = token::<Toy>();
    let wrong = std::ffi::CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let cases = [
        (c"toy".as_ptr(), wrong.as_ptr(), "wrong instantiationToken"),
        (c"toy".as_ptr(), ptr::null(), "instantiationToken is NULL"),
        (ptr::null(), good.as_ptr(), "instanceName is NULL or empty"),
        (c"".as_ptr(), good.as_ptr(), "instanceName is NULL or empty"),
    ];
    for (name, token, text) in cases {
        let instance = instantiate::<Toy>(name, token, ptr::null(), &log, false, false);
        assert!(instance.is_null(), "{text}");
        assert_one_error(&log, text, &["fmi3InstantiateCoSimulation: ", text]);
    }
    // The wrong token's message names the right one.
    let instance = instantiate::<Toy>(
        c"toy".as_ptr(),
        wrong.as_ptr(),
        ptr::null(),
        &log,
        false,
        false,
    );
    assert!(instance.is_null());
    assert_one_error(&log, "expected token", &[good.to_str().unwrap()]);
    // Another model's token is refused too.
    let other = token::<ArrayToy>();
    let instance = instantiate::<Toy>(
        c"toy".as_ptr(),
        other.as_ptr(),
        ptr::null(),
        &log,
        false,
        false,
    );
    assert!(instance.is_null());
    assert_one_error(&log, "other model's token", &["wrong instantiationToken"]);
}

#[test]
fn a_resource_path_is_optional_and_a_bad_one_only_warned_about() {
    let log = Capture::default();
    let token = token::<Toy>();
    let directory = std::env::temp_dir();
    let directory = std::ffi::CString::new(directory.to_str().unwrap()).unwrap();
    for path in [ptr::null(), directory.as_ptr()] {
        let instance =
            instantiate::<Toy>(c"toy".as_ptr(), token.as_ptr(), path, &log, false, false);
        assert!(!instance.is_null());
        assert!(log.take().is_empty());
        unsafe { abi::fmi3FreeInstance::<Toy>(instance) };
    }
    let missing = c"/nonexistent/fmi3/resources";
    let instance = instantiate::<Toy>(
        c"toy".as_ptr(),
        token.as_ptr(),
        missing.as_ptr(),
        &log,
        false,
        false,
    );
    assert!(!instance.is_null());
    let lines = log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].status, Fmi3Status::Warning);
    assert!(lines[0].message.contains("/nonexistent/fmi3/resources"));
    unsafe { abi::fmi3FreeInstance::<Toy>(instance) };
}

#[test]
fn model_exchange_and_scheduled_execution_are_refused_with_a_reason() {
    let log = Capture::default();
    let token = token::<Toy>();
    let instance = unsafe {
        abi::fmi3InstantiateModelExchange::<Toy>(
            c"toy".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            log.environment(),
            Some(capture_log_message),
        )
    };
    assert!(instance.is_null());
    assert_one_error(
        &log,
        "ME",
        &["fmi3InstantiateModelExchange", "Co-Simulation only"],
    );
    let instance = unsafe {
        abi::fmi3InstantiateScheduledExecution::<Toy>(
            c"toy".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            log.environment(),
            Some(capture_log_message),
            None,
            None,
            None,
        )
    };
    assert!(instance.is_null());
    assert_one_error(
        &log,
        "SE",
        &["fmi3InstantiateScheduledExecution", "Co-Simulation only"],
    );
}

#[test]
fn version_and_null_instances_are_safe() {
    let version = unsafe { std::ffi::CStr::from_ptr(abi::fmi3GetVersion()) };
    assert_eq!(version.to_str(), Ok("3.0"));
    unsafe { abi::fmi3FreeInstance::<Toy>(ptr::null_mut()) };
    assert_eq!(
        unsafe { abi::fmi3Terminate::<Toy>(ptr::null_mut()) },
        Fmi3Status::Error
    );
    assert_eq!(
        unsafe { abi::fmi3Reset::<Toy>(ptr::null_mut()) },
        Fmi3Status::Error
    );
}

#[test]
fn an_fmi2_instance_is_not_an_fmi3_instance() {
    // Both standards' functions live in this process; the magic tells their instances apart.
    let log = Capture::default();
    let s = Session::<Toy>::new();
    let status = unsafe { pneumatic_platform::fmi::fmi2::abi::fmi2_terminate::<Toy>(s.instance) };
    assert_eq!(status as i32, Fmi3Status::Error as i32);
    assert!(log.lines().is_empty());
}

// ----- arrays, nValues and time ----------------------------------------------------------

#[test]
fn the_array_toy_has_the_value_references_the_tests_assume() {
    let variables = fmi3_variables(ArrayToy::variables()).unwrap();
    let names: Vec<(&str, usize, usize)> =
        variables.iter().map(|v| (v.name, v.first, v.len)).collect();
    assert_eq!(
        names,
        [("u", 0, 3), ("y", 3, 3), ("gain", 6, 1), ("count", 7, 1)]
    );
    assert_eq!(
        time_value_reference(ArrayToy::variables()),
        avr::TIME as usize
    );
}

#[test]
fn arrays_are_set_and_got_as_consecutive_values() {
    let s = Session::<ArrayToy>::started(0.0);
    let u = [1.0, -2.0, 0.25];
    assert_eq!(s.set_f64(&[avr::U], &u), Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::U], 3), (Fmi3Status::Ok, u.to_vec()));
    assert_eq!(s.set_f64(&[avr::GAIN], &[3.0]), Fmi3Status::Ok);
    let mut y = [0.0f64; 3];
    let mut t = 0.0;
    for _ in 0..4 {
        assert_eq!(s.step(t, H).status, Fmi3Status::Ok);
        t += H;
        for i in 0..3 {
            y[i] += 3.0 * u[i] * H;
        }
    }
    // Several arrays and scalars in one call, in the order asked, time included.
    let (status, values) = s.get_f64(&[avr::GAIN, avr::Y, avr::TIME, avr::U], 8);
    assert_eq!(status, Fmi3Status::Ok, "{:?}", s.log.lines());
    let expected = [3.0, y[0], y[1], y[2], t, u[0], u[1], u[2]];
    assert_eq!(
        values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        expected.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(s.get_i32(&[avr::COUNT], 1), (Fmi3Status::Ok, vec![4]));
    assert!(s.log.lines().is_empty(), "{:?}", s.log.lines());
}

#[test]
fn a_wrong_value_count_is_refused_and_changes_nothing() {
    let s = Session::<ArrayToy>::started(0.0);
    assert_eq!(s.set_f64(&[avr::U], &[1.0, 2.0, 3.0]), Fmi3Status::Ok);
    for wrong in [&[9.0, 9.0][..], &[9.0, 9.0, 9.0, 9.0][..], &[9.0][..]] {
        assert_eq!(s.set_f64(&[avr::U], wrong), Fmi3Status::Error);
        assert_one_error(
            &s.log,
            "set count",
            &[
                "fmi3SetFloat64",
                &format!("nValues = {}", wrong.len()),
                "hold 3 values",
            ],
        );
    }
    // Two variables: 3 + 1 values.
    assert_eq!(
        s.set_f64(&[avr::U, avr::GAIN], &[9.0; 3]),
        Fmi3Status::Error
    );
    assert_one_error(&s.log, "two variables", &["nValues = 3", "hold 4 values"]);
    assert_eq!(
        s.get_f64(&[avr::U], 3),
        (Fmi3Status::Ok, vec![1.0, 2.0, 3.0])
    );
    assert_eq!(s.get_f64(&[avr::GAIN], 1), (Fmi3Status::Ok, vec![1.0]));
    // Reading with a wrong count writes nothing.
    let (status, values) = s.get_f64(&[avr::Y, avr::TIME], 3);
    assert_eq!(status, Fmi3Status::Error);
    assert!(values.iter().all(|v| v.is_nan()));
    assert_one_error(
        &s.log,
        "get count",
        &["fmi3GetFloat64", "nValues = 3", "hold 4 values"],
    );
}

#[test]
fn an_element_an_unknown_or_another_types_value_reference_is_refused() {
    let s = Session::<ArrayToy>::started(0.0);
    // u[2] is table index 1: inside the array u.
    assert_eq!(s.set_f64(&[1], &[1.0]), Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "element",
        &["value reference 1", "array u", "value reference 0"],
    );
    assert_eq!(s.get_f64(&[4], 1).0, Fmi3Status::Error);
    assert_one_error(&s.log, "element get", &["value reference 4", "array y"]);
    assert_eq!(s.get_f64(&[99], 1).0, Fmi3Status::Error);
    assert_one_error(&s.log, "unknown", &["no variable with value reference 99"]);
    assert_eq!(s.get_f64(&[avr::COUNT], 1).0, Fmi3Status::Error);
    assert_one_error(&s.log, "type", &["count", "an Int32, not a Float64"]);
    assert_eq!(s.get_i32(&[avr::U], 3).0, Fmi3Status::Error);
    assert_one_error(&s.log, "type", &["variable u", "a Float64, not an Int32"]);
    assert_eq!(s.get_i64(&[avr::COUNT], 1).0, Fmi3Status::Error);
    assert_one_error(&s.log, "int64", &["count", "not an Enumeration (Int64)"]);
}

#[test]
fn time_is_readable_and_not_settable() {
    let s = Session::<ArrayToy>::new();
    assert_eq!(s.enter_init(1.5, None), Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::TIME], 1), (Fmi3Status::Ok, vec![1.5]));
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(s.step(1.5, 0.25).status, Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::TIME], 1), (Fmi3Status::Ok, vec![1.75]));
    assert_eq!(s.set_f64(&[avr::TIME], &[0.0]), Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "time",
        &["variable time", "cannot be set in state StepMode"],
    );
    assert_eq!(s.get_f64(&[avr::TIME], 1), (Fmi3Status::Ok, vec![1.75]));
}

#[test]
fn types_without_variables_accept_only_empty_lists() {
    let s = Session::<ArrayToy>::started(0.0);
    let mut f32s = [0f32; 1];
    let status =
        unsafe { abi::fmi3GetFloat32::<ArrayToy>(s.instance, ptr::null(), 0, ptr::null_mut(), 0) };
    assert_eq!(status, Fmi3Status::Ok);
    let status =
        unsafe { abi::fmi3GetFloat32::<ArrayToy>(s.instance, &avr::GAIN, 1, f32s.as_mut_ptr(), 1) };
    assert_eq!(status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "Float32",
        &["fmi3GetFloat32", "gain", "not a Float32"],
    );
    let value = 1u64;
    let status = unsafe { abi::fmi3SetUInt64::<ArrayToy>(s.instance, &avr::COUNT, 1, &value, 1) };
    assert_eq!(status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "UInt64",
        &["fmi3SetUInt64", "count", "not an UInt64"],
    );
    let text = c"x".as_ptr();
    let status = unsafe { abi::fmi3SetString::<ArrayToy>(s.instance, &99, 1, &text, 1) };
    assert_eq!(status, Fmi3Status::Error);
    assert_one_error(&s.log, "String", &["fmi3SetString", "value reference 99"]);
}

#[test]
fn enumerations_are_int64_and_booleans_bytes() {
    let s = Session::<Toy>::new();
    // mode (Direction: up = 1, down = 2) is a fixed parameter: set before initialization.
    assert_eq!(s.get_i64(&[tvr::MODE], 1).0, Fmi3Status::Error);
    s.log.clear();
    assert_eq!(s.set_i64(&[tvr::MODE], &[2]), Fmi3Status::Ok);
    for not_an_item in [3, i64::from(i32::MAX) + 1] {
        assert_eq!(s.set_i64(&[tvr::MODE], &[not_an_item]), Fmi3Status::Error);
        assert_one_error(
            &s.log,
            "item",
            &["mode", "not an item of the enumeration Direction"],
        );
    }
    assert_eq!(s.set_i32(&[tvr::MODE], &[1]), Fmi3Status::Error);
    assert_one_error(&s.log, "Int32 of an enum", &["mode", "not an Int32"]);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.get_i64(&[tvr::MODE], 1), (Fmi3Status::Ok, vec![2]));
    // Any non-zero byte is true; the FMU writes 0 or 1.
    assert_eq!(s.set_bool(&[tvr::ENABLED], &[0x80]), Fmi3Status::Ok);
    assert_eq!(
        s.get_bool(&[tvr::ENABLED], 1),
        (Fmi3Status::Ok, vec![FMI3_TRUE])
    );
    assert_eq!(s.set_bool(&[tvr::ENABLED], &[0]), Fmi3Status::Ok);
    assert_eq!(
        s.get_bool(&[tvr::ENABLED], 1),
        (Fmi3Status::Ok, vec![FMI3_FALSE])
    );
}

// ----- the models' own arrays ------------------------------------------------------------

#[test]
fn motion_system_reads_its_per_leg_arrays_in_one_call() {
    let variables = fmi3_variables(MotionSystemFmu::variables()).unwrap();
    let q = variables
        .iter()
        .find(|v| v.name == "q")
        .expect("an array q");
    assert_eq!(q.len, 3);
    let s = Session::<MotionSystemFmu>::started(0.0);
    assert_eq!(
        s.step(0.0, 0.01).status,
        Fmi3Status::Ok,
        "{:?}",
        s.log.lines()
    );
    let vr = q.first as u32;
    let (status, whole) = s.get_f64(&[vr], 3);
    assert_eq!(status, Fmi3Status::Ok, "{:?}", s.log.lines());
    assert!(whole.iter().all(|v| v.is_finite()), "{whole:?}");
    // One value is not the array; its other elements are no FMI 3.0 value references.
    assert_eq!(s.get_f64(&[vr], 1).0, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "q with one value",
        &["nValues = 1", "hold 3 values"],
    );
    for element in [vr + 1, vr + 2] {
        assert_eq!(s.get_f64(&[element], 1).0, Fmi3Status::Error);
        assert_one_error(&s.log, "q element", &["an element of the array q"]);
    }
    // Twice the array in one call: the same values twice.
    let (status, twice) = s.get_f64(&[vr, vr], 6);
    assert_eq!(status, Fmi3Status::Ok);
    assert_eq!(twice[..3], whole[..]);
    assert_eq!(twice[3..], whole[..]);
}

// ----- functions that do not apply -------------------------------------------------------

#[test]
fn functions_that_do_not_apply_are_refused_with_a_reason() {
    let s = Session::<Toy>::started(0.0);
    type Call<'a> = Box<dyn Fn() -> Fmi3Status + 'a>;
    let n = std::cell::Cell::new(0usize);
    let cases: Vec<(&str, Call, &str)> = vec![
        (
            "fmi3SetTime",
            Box::new(|| unsafe { abi::fmi3SetTime::<Toy>(s.instance, 1.0) }),
            "Model Exchange function",
        ),
        (
            "fmi3GetNumberOfContinuousStates",
            Box::new(|| unsafe {
                abi::fmi3GetNumberOfContinuousStates::<Toy>(s.instance, n.as_ptr())
            }),
            "Model Exchange function",
        ),
        (
            "fmi3EnterContinuousTimeMode",
            Box::new(|| unsafe { abi::fmi3EnterContinuousTimeMode::<Toy>(s.instance) }),
            "Model Exchange function",
        ),
        (
            "fmi3ActivateModelPartition",
            Box::new(|| unsafe { abi::fmi3ActivateModelPartition::<Toy>(s.instance, 0, 0.0) }),
            "Scheduled Execution function",
        ),
        (
            "fmi3SetIntervalDecimal",
            Box::new(|| unsafe {
                abi::fmi3SetIntervalDecimal::<Toy>(s.instance, ptr::null(), 0, ptr::null())
            }),
            "no clocks",
        ),
        (
            "fmi3GetDirectionalDerivative",
            Box::new(|| unsafe {
                abi::fmi3GetDirectionalDerivative::<Toy>(
                    s.instance,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null_mut(),
                    0,
                )
            }),
            "providesDirectionalDerivatives",
        ),
        (
            "fmi3EnterConfigurationMode",
            Box::new(|| unsafe { abi::fmi3EnterConfigurationMode::<Toy>(s.instance) }),
            "no structural parameters",
        ),
        (
            "fmi3EnterEventMode",
            Box::new(|| unsafe { abi::fmi3EnterEventMode::<Toy>(s.instance) }),
            "eventModeUsed = false",
        ),
    ];
    for (name, call, text) in cases {
        assert_eq!(call(), Fmi3Status::Error, "{name}");
        assert_one_error(&s.log, name, &[name, text]);
    }
    // Still usable.
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
}

#[test]
fn event_mode_when_the_master_asks_for_it() {
    let s = Session::<Toy>::with(false, true);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    // In Event Mode: no step until fmi3EnterStepMode.
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "step in event mode",
        &["illegal call sequence (state EventMode)"],
    );
    let mut flags = [7u8; 5];
    let mut next = f64::NAN;
    let [a, b, c, d, e] = &mut flags;
    let status =
        unsafe { abi::fmi3UpdateDiscreteStates::<Toy>(s.instance, a, b, c, d, e, &mut next) };
    assert_eq!(status, Fmi3Status::Ok);
    assert_eq!(flags, [FMI3_FALSE; 5]);
    assert_eq!(
        unsafe { abi::fmi3EnterStepMode::<Toy>(s.instance) },
        Fmi3Status::Ok
    );
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
    assert_eq!(
        unsafe { abi::fmi3EnterEventMode::<Toy>(s.instance) },
        Fmi3Status::Ok
    );
    assert_eq!(
        unsafe { abi::fmi3EnterStepMode::<Toy>(s.instance) },
        Fmi3Status::Ok
    );
    assert!(s.log.lines().is_empty(), "{:?}", s.log.lines());
}

// ----- discarded steps and FMU states ----------------------------------------------------

#[test]
fn a_discarded_step_reports_the_last_good_time() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_f64(&[tvr::U], &[1.0]), Fmi3Status::Ok);
    // x grows by 1.5·H per step; discard once it would pass 2.5·H.
    assert_eq!(
        s.set_f64(&[tvr::DISCARD_ABOVE], &[2.5 * H * 1.5]),
        Fmi3Status::Ok
    );
    let mut t = 0.0;
    for _ in 0..2 {
        assert_eq!(s.step(t, H).status, Fmi3Status::Ok);
        t += H;
    }
    let step = s.step(t, H);
    assert_eq!(step.status, Fmi3Status::Discard);
    assert_eq!(step.last_successful_time.to_bits(), t.to_bits());
    assert_eq!(step.terminate_simulation, FMI3_FALSE);
    assert_eq!(step.early_return, FMI3_FALSE);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].status, Fmi3Status::Discard);
    assert!(lines[0]
        .message
        .starts_with("fmi3DoStep: the step from t = "));
    // StepDiscarded: no more steps, but values can be read and the run terminated.
    assert_eq!(s.step(t, H).status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "after discard",
        &["illegal call sequence (state StepDiscarded)"],
    );
    assert_eq!(
        s.get_f64(&[tvr::X], 1),
        (Fmi3Status::Ok, vec![2.0 * 1.5 * H])
    );
    assert_eq!(s.terminate(), Fmi3Status::Ok);
}

#[test]
fn fmu_states_round_trip_through_bytes_and_refuse_corruption() {
    let s = Session::<ArrayToy>::started(0.0);
    assert_eq!(s.set_f64(&[avr::U], &[1.0, 2.0, 3.0]), Fmi3Status::Ok);
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
    let mut state = s.get_state();
    let bytes = s.serialize(state);
    let (_, y_saved) = s.get_f64(&[avr::Y, avr::TIME], 4);
    for t in [H, 2.0 * H] {
        assert_eq!(s.step(t, H).status, Fmi3Status::Ok);
    }
    assert_ne!(s.get_f64(&[avr::Y, avr::TIME], 4).1, y_saved);
    // Restored from the bytes, in another instance of the same model.
    let other = Session::<ArrayToy>::started(0.0);
    let mut restored = other.deserialize(&bytes).expect("bytes accepted");
    assert_eq!(other.set_state(restored), Fmi3Status::Ok);
    assert_eq!(other.get_f64(&[avr::Y, avr::TIME], 4).1, y_saved);
    // And the original from its handle; both continue alike.
    assert_eq!(s.set_state(state), Fmi3Status::Ok);
    assert_eq!(s.step(H, H).status, Fmi3Status::Ok);
    assert_eq!(other.step(H, H).status, Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::Y], 3), other.get_f64(&[avr::Y], 3));
    // Every single flipped bit is refused, with the reason, and changes nothing.
    for i in 0..bytes.len() {
        let mut damaged = bytes.clone();
        damaged[i] ^= 0x10;
        assert_eq!(
            other.deserialize(&damaged),
            Err(Fmi3Status::Error),
            "byte {i}"
        );
        let lines = other.log.take();
        assert_eq!(lines.len(), 1, "byte {i}: {lines:?}");
        assert!(lines[0].message.starts_with("fmi3DeserializeFMUState: "));
    }
    assert_eq!(s.free_state(&mut state), Fmi3Status::Ok);
    assert!(state.is_null());
    assert_eq!(other.free_state(&mut restored), Fmi3Status::Ok);
}

#[test]
fn reset_returns_to_instantiated() {
    let s = Session::<ArrayToy>::started(0.0);
    assert_eq!(s.set_f64(&[avr::U], &[1.0, 1.0, 1.0]), Fmi3Status::Ok);
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
    assert_eq!(s.reset(), Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::Y], 3).0, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "after reset",
        &["illegal call sequence (state Instantiated)"],
    );
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(s.get_f64(&[avr::Y], 3), (Fmi3Status::Ok, vec![0.0; 3]));
}

#[test]
fn logging_on_reports_calls_through_the_fmi3_callback() {
    let s = Session::<ArrayToy>::with(true, false);
    assert_eq!(s.enter_init(0.0, Some(1.0)), Fmi3Status::Ok);
    let lines = s.log.take();
    assert!(
        lines.iter().any(|l| l.category == "logCalls"
            && l.message
                == "fmi3EnterInitializationMode(tolerance = None, startTime = 0, stopTime = Some(1.0))"),
        "{lines:?}"
    );
    assert!(lines.iter().all(|l| l.status == Fmi3Status::Ok));
}

// ----- the shipped descriptions, panics, the stop time -----------------------------------

/// The token a master reads from the committed FMI 3.0 modelDescription.xml.
fn shipped_token(model_identifier: &str) -> std::ffi::CString {
    let path = format!(
        "{}/modelDescription/fmi3/{model_identifier}.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    let xml = std::fs::read_to_string(&path).expect("committed FMI 3.0 description");
    let start = xml.find("instantiationToken=\"").expect("a token") + 20;
    let end = start + xml[start..].find('"').expect("closing quote");
    std::ffi::CString::new(&xml[start..end]).expect("no NUL")
}

fn starts_with_the_shipped_token<M: FmuModel>() {
    let log = Capture::default();
    let token = shipped_token(M::MODEL_IDENTIFIER);
    let instance = instantiate::<M>(
        c"m".as_ptr(),
        token.as_ptr(),
        ptr::null(),
        &log,
        false,
        false,
    );
    assert!(
        !instance.is_null(),
        "{}: {:?}",
        M::MODEL_IDENTIFIER,
        log.lines()
    );
    unsafe {
        assert_eq!(
            abi::fmi3EnterInitializationMode::<M>(instance, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(
            abi::fmi3ExitInitializationMode::<M>(instance),
            Fmi3Status::Ok
        );
        abi::fmi3FreeInstance::<M>(instance);
    }
    assert!(log.lines().is_empty(), "{:?}", log.lines());
}

#[test]
fn every_fmu_instantiates_with_the_token_of_its_shipped_description() {
    use pneumatic_platform::fmus::{ControllerFmu, CueingChainFmu, CueingFmu, PlantFmu};
    starts_with_the_shipped_token::<PlantFmu>();
    starts_with_the_shipped_token::<ControllerFmu>();
    starts_with_the_shipped_token::<MotionSystemFmu>();
    starts_with_the_shipped_token::<CueingFmu>();
    starts_with_the_shipped_token::<CueingChainFmu>();
}

#[test]
fn a_panic_gives_fatal_and_only_freeing_is_left() {
    let s = Session::<Toy>::new();
    assert_eq!(s.set_i32(&[tvr::PANIC_AT_STEP], &[1]), Fmi3Status::Ok);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
    let step = s.step(H, H);
    assert_eq!(step.status, Fmi3Status::Fatal);
    let lines = s.log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert_eq!(lines[0].status, Fmi3Status::Fatal);
    assert!(lines[0]
        .message
        .starts_with("fmi3DoStep: internal error (panic: toy panic"));
    assert_eq!(s.get_f64(&[tvr::X], 1).0, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "after fatal",
        &["illegal call sequence (state Fatal)"],
    );
    assert_eq!(s.reset(), Fmi3Status::Error);
    s.log.clear();
    // Dropping the session frees it (fmi3FreeInstance works in Fatal).
}

#[test]
fn a_failed_initialization_enters_error_where_fmu_states_still_work() {
    let s = Session::<Toy>::new();
    let mut saved = s.get_state();
    assert_eq!(s.set_f64(&[tvr::K], &[0.0]), Fmi3Status::Ok);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "init",
        &["fmi3ExitInitializationMode", "k must be > 0"],
    );
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "step in error",
        &["illegal call sequence (state Error)"],
    );
    // Back to the stored state (Instantiated, default k) and on.
    assert_eq!(s.set_state(saved), Fmi3Status::Ok);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(s.free_state(&mut saved), Fmi3Status::Ok);
}

#[test]
fn the_stop_time_of_fmi3_enter_initialization_mode_bounds_the_steps() {
    let s = Session::<Toy>::new();
    assert_eq!(s.enter_init(0.0, Some(2.0 * H)), Fmi3Status::Ok);
    assert_eq!(s.exit_init(), Fmi3Status::Ok);
    assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
    let step = s.step(H, 2.0 * H);
    assert_eq!(step.status, Fmi3Status::Error);
    // A refused step reports the unchanged time.
    assert_eq!(step.last_successful_time.to_bits(), H.to_bits());
    assert_one_error(
        &s.log,
        "past stop",
        &["after the stopTime 0.02 set by fmi3EnterInitializationMode"],
    );
    assert_eq!(s.step(H, H).status, Fmi3Status::Ok);
}

#[test]
fn debug_logging_categories_are_chosen_by_name() {
    let s = Session::<ArrayToy>::new();
    let calls = c"logCalls".as_ptr();
    let status = unsafe { abi::fmi3SetDebugLogging::<ArrayToy>(s.instance, FMI3_TRUE, 1, &calls) };
    assert_eq!(status, Fmi3Status::Ok);
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    let lines = s.log.take();
    assert!(
        lines
            .iter()
            .any(|l| l.message.starts_with("fmi3EnterInitializationMode(")),
        "{lines:?}"
    );
    let unknown = c"logEverything".as_ptr();
    let status =
        unsafe { abi::fmi3SetDebugLogging::<ArrayToy>(s.instance, FMI3_TRUE, 1, &unknown) };
    assert_eq!(status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "unknown category",
        &["fmi3SetDebugLogging", "logEverything"],
    );
}

#[test]
fn a_too_small_serialization_buffer_names_the_fmi3_size_function() {
    let s = Session::<ArrayToy>::started(0.0);
    let mut state = s.get_state();
    let size = s.serialize(state).len();
    let mut bytes = vec![0u8; size - 1];
    let status = unsafe {
        abi::fmi3SerializeFMUState::<ArrayToy>(s.instance, state, bytes.as_mut_ptr(), bytes.len())
    };
    assert_eq!(status, Fmi3Status::Error);
    assert_one_error(
        &s.log,
        "small buffer",
        &[
            &format!("holds {} bytes", size - 1),
            "see fmi3SerializedFMUStateSize",
        ],
    );
    assert_eq!(s.free_state(&mut state), Fmi3Status::Ok);
}
