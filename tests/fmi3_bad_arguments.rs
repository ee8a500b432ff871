//! FMI 3.0 counterpart of tests/abi_bad_arguments.rs: bad arguments on the fmi3 entry points
//! give fmi3Error with one logged reason naming the function, never a crash, and change
//! nothing (the serialized FMU state before and after is byte-identical):
//! a NULL instance on every function (nothing to log through: only the status), NULL arrays
//! with nValueReferences > 0, a wrong `nValues`, unknown value references, a value reference
//! inside an array, NaN and infinities, out-of-range values, NULL output pointers of
//! fmi3DoStep and of the FMU state functions, corrupted serialized states, a wrong
//! instantiation token, and a NULL log callback.
//!
//! Each check runs on every [`Case`]: the MotionSystem and MotionCueing with either
//! `algorithm` (1 the washout, 2 predictive), each warmed up by ten 10 ms steps with an
//! input away from rest, so that the state a refusal must leave alone is one the model
//! computed (and the warm-up asserts the algorithm read back and an output that moved).

#[path = "support/fmi3_calls.rs"]
mod fmi3_calls;
#[path = "support/fmi3_states.rs"]
mod fmi3_states;
mod fmi3_support;

use std::ptr;

use fmi3_calls::{fmi3_vr, snapshot, table, TableModel};
use fmi3_states::StepMode;
use fmi3_support::toy::Toy;
use fmi3_support::{instantiate, token, Capture, Session};
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::shapes::fmi3_variables;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// A model the bad arguments are tried on, and how its session is warmed up.
#[derive(Clone, Copy, Debug)]
struct Case {
    /// A Float64 input (settable in Step Mode), driven to `drive` for the warm-up.
    input: &'static str,
    drive: f64,
    /// A Float64 array of three.
    array: &'static str,
    /// An output the warm-up must move from 0.
    output: &'static str,
    /// MotionCueing's `algorithm`, set in initialization mode (None: left at the default).
    algorithm: Option<i32>,
}

const SYSTEM: Case = Case {
    input: "roll_ref",
    drive: 0.05,
    array: "q",
    output: "roll",
    algorithm: None,
};
const WASHOUT: Case = Case {
    input: "f_x",
    drive: -4.0,
    array: "azimuth",
    output: "pitch_ref",
    algorithm: Some(1),
};
const PREDICTIVE: Case = Case {
    algorithm: Some(2),
    ..WASHOUT
};

/// Runs the generic check `$check` on every case.
macro_rules! on_every_case {
    ($check:ident) => {
        $check::<MotionSystemFmu>(SYSTEM);
        $check::<CueingFmu>(WASHOUT);
        $check::<CueingFmu>(PREDICTIVE);
    };
}

/// The warm-up: steps of [`WARM_UP_STEP`].
const WARM_UP_STEPS: usize = 10;
const WARM_UP_STEP: f64 = 0.01;

/// The FMI 3 value reference and length of `name` (an FMI 3 name: `q`, `roll_ref`, …).
fn variable<M: FmuModel>(name: &str) -> (u32, usize) {
    let v = fmi3_variables(M::variables())
        .unwrap()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no {name}"));
    (v.first as u32, v.len)
}

/// Asserts that `status` is fmi3Error with exactly one logged error naming `function` and
/// containing `text`, and that the instance did not change.
fn assert_refused<M: FmuModel>(
    s: &Session<M>,
    before: &Option<Vec<u8>>,
    status: Fmi3Status,
    function: &str,
    text: &str,
) {
    let lines = s.log.take();
    let what = format!(
        "{} {function} ({text}): {status:?} {lines:?}",
        M::MODEL_IDENTIFIER
    );
    assert_eq!(status, Fmi3Status::Error, "{what}");
    assert_eq!(lines.len(), 1, "{what}");
    assert_eq!(lines[0].status, Fmi3Status::Error, "{what}");
    assert!(
        lines[0].message.starts_with(&format!("{function}: ")),
        "{what}"
    );
    assert!(lines[0].message.contains(text), "{what}");
    assert_eq!(&snapshot_of(s), before, "{what}: the instance changed");
}

fn snapshot_of<M: FmuModel>(s: &Session<M>) -> Option<Vec<u8>> {
    let mut state = s.get_state();
    let bytes = s.serialize(state);
    assert_eq!(s.free_state(&mut state), Fmi3Status::Ok);
    s.log.clear();
    Some(bytes)
}

/// A session of `case`, warmed up in Step Mode; its serialized state; the time it is at.
fn started<M: FmuModel>(case: Case) -> (Session<M>, Option<Vec<u8>>, f64) {
    let s = Session::<M>::new();
    assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
    if let Some(algorithm) = case.algorithm {
        let vr = fmi3_vr::<M>("algorithm");
        assert_eq!(s.set_i32(&[vr], &[algorithm]), Fmi3Status::Ok);
    }
    assert_eq!(s.exit_init(), Fmi3Status::Ok, "{:?}", s.log.lines());
    let (input, _) = variable::<M>(case.input);
    assert_eq!(s.set_f64(&[input], &[case.drive]), Fmi3Status::Ok);
    let mut time = 0.0;
    for _ in 0..WARM_UP_STEPS {
        let step = s.step(time, WARM_UP_STEP);
        assert_eq!(step.status, Fmi3Status::Ok, "{:?}", s.log.lines());
        time = step.last_successful_time;
    }
    assert!((time - WARM_UP_STEPS as f64 * WARM_UP_STEP).abs() < 1e-12);
    if let Some(algorithm) = case.algorithm {
        let vr = fmi3_vr::<M>("algorithm");
        assert_eq!(s.get_i32(&[vr], 1), (Fmi3Status::Ok, vec![algorithm]));
    }
    let (output, _) = variable::<M>(case.output);
    let (status, value) = s.get_f64(&[output], 1);
    assert_eq!(status, Fmi3Status::Ok);
    assert!(
        value[0].is_finite() && value[0] != 0.0,
        "{case:?}: {} = {}",
        case.output,
        value[0]
    );
    s.log.clear();
    let before = snapshot_of(&s);
    (s, before, time)
}

/// Every row of the state table's ([`table`]) on a NULL instance of `M`, next to a live
/// `session` that must not change.
fn null_instance_is_an_error<M: TableModel>(session: impl Fn() -> Session<M>) {
    let bytes = {
        let s = session();
        let state = s.get_state();
        s.serialize(state)
    };
    let rows = table::<M>();
    assert_eq!(rows.len(), 70);
    for row in rows {
        let mut s = session();
        let before = snapshot(&s, StepMode);
        let live = std::mem::replace(&mut s.instance, ptr::null_mut());
        let status = (row.call)(&s, ptr::null_mut(), &bytes);
        s.instance = live;
        let what = format!("{} {} on NULL", M::MODEL_IDENTIFIER, row.function);
        assert_eq!(status, Fmi3Status::Error, "{what}");
        assert_eq!(snapshot(&s, StepMode), before, "{what}");
    }
    // And fmi3FreeInstance(NULL) does nothing.
    unsafe { abi::fmi3FreeInstance::<M>(ptr::null_mut()) };
}

#[test]
fn a_null_instance_is_an_error_on_every_function() {
    null_instance_is_an_error(|| Session::<Toy>::started(0.0));
    null_instance_is_an_error(|| started::<CueingFmu>(WASHOUT).0);
    null_instance_is_an_error(|| started::<CueingFmu>(PREDICTIVE).0);
}

#[test]
fn null_arrays_with_entries_are_refused_on_every_get_and_set() {
    on_every_case!(null_arrays_with_entries_are_refused);
}

fn null_arrays_with_entries_are_refused<M: FmuModel>(case: Case) {
    let (s, before, _) = started::<M>(case);
    let i = s.instance;
    let (roll, _) = variable::<M>(case.input);
    let vrs = [roll, roll];
    macro_rules! check {
        ($get:ident, $set:ident, $t:ty, $name_get:literal, $name_set:literal) => {{
            let mut out: [$t; 2] = Default::default();
            let input: [$t; 2] = Default::default();
            let status = unsafe { abi::$get::<M>(i, ptr::null(), 2, out.as_mut_ptr(), 2) };
            assert_refused(&s, &before, status, $name_get, "valueReferences");
            let status = unsafe { abi::$get::<M>(i, vrs.as_ptr(), 2, ptr::null_mut(), 2) };
            assert_refused(&s, &before, status, $name_get, "values");
            let status = unsafe { abi::$set::<M>(i, ptr::null(), 2, input.as_ptr(), 2) };
            assert_refused(&s, &before, status, $name_set, "valueReferences");
            let status = unsafe { abi::$set::<M>(i, vrs.as_ptr(), 2, ptr::null(), 2) };
            assert_refused(&s, &before, status, $name_set, "values");
        }};
    }
    check!(
        fmi3GetFloat64,
        fmi3SetFloat64,
        f64,
        "fmi3GetFloat64",
        "fmi3SetFloat64"
    );
    check!(
        fmi3GetFloat32,
        fmi3SetFloat32,
        f32,
        "fmi3GetFloat32",
        "fmi3SetFloat32"
    );
    check!(fmi3GetInt8, fmi3SetInt8, i8, "fmi3GetInt8", "fmi3SetInt8");
    check!(
        fmi3GetUInt8,
        fmi3SetUInt8,
        u8,
        "fmi3GetUInt8",
        "fmi3SetUInt8"
    );
    check!(
        fmi3GetInt16,
        fmi3SetInt16,
        i16,
        "fmi3GetInt16",
        "fmi3SetInt16"
    );
    check!(
        fmi3GetUInt16,
        fmi3SetUInt16,
        u16,
        "fmi3GetUInt16",
        "fmi3SetUInt16"
    );
    check!(
        fmi3GetInt32,
        fmi3SetInt32,
        i32,
        "fmi3GetInt32",
        "fmi3SetInt32"
    );
    check!(
        fmi3GetUInt32,
        fmi3SetUInt32,
        u32,
        "fmi3GetUInt32",
        "fmi3SetUInt32"
    );
    check!(
        fmi3GetInt64,
        fmi3SetInt64,
        i64,
        "fmi3GetInt64",
        "fmi3SetInt64"
    );
    check!(
        fmi3GetUInt64,
        fmi3SetUInt64,
        u64,
        "fmi3GetUInt64",
        "fmi3SetUInt64"
    );
    check!(
        fmi3GetBoolean,
        fmi3SetBoolean,
        u8,
        "fmi3GetBoolean",
        "fmi3SetBoolean"
    );
}

#[test]
fn wrong_counts_unknown_references_and_elements_of_arrays_are_refused() {
    on_every_case!(wrong_counts_unknown_references_and_elements_of_arrays);
}

fn wrong_counts_unknown_references_and_elements_of_arrays<M: FmuModel>(case: Case) {
    let (s, before, _) = started::<M>(case);
    let (q, len) = variable::<M>(case.array);
    assert_eq!(len, 3, "{} is an array of three", case.array);
    let (roll, _) = variable::<M>(case.input);
    // nValues must be the sum of the variables' sizes.
    for n in [0, 1, 2, 4] {
        let (status, _) = s.get_f64(&[q], n);
        assert_refused(&s, &before, status, "fmi3GetFloat64", "nValues");
        let (status, _) = s.get_f64(&[roll, q], n + 1);
        if n + 1 != 4 {
            assert_refused(&s, &before, status, "fmi3GetFloat64", "nValues");
        } else {
            assert_eq!(status, Fmi3Status::Ok);
        }
    }
    let status = s.set_f64(&[roll], &[0.0, 0.0]);
    assert_refused(&s, &before, status, "fmi3SetFloat64", "nValues");
    // Unknown value references: past the table and `time`; an element of an array (the
    // FMI 2 value reference of its second or third element) is none either.
    let past = M::variables().len() as u32 + 7;
    for vr in [past, u32::MAX, q + 1, q + 2] {
        let (status, _) = s.get_f64(&[vr], 1);
        assert_refused(&s, &before, status, "fmi3GetFloat64", &vr.to_string());
        let status = s.set_f64(&[vr], &[0.0]);
        assert_refused(&s, &before, status, "fmi3SetFloat64", &vr.to_string());
    }
    // A Float64 variable through another type's function.
    let (status, _) = s.get_i32(&[roll], 1);
    assert_refused(&s, &before, status, "fmi3GetInt32", &roll.to_string());
}

#[test]
fn nan_infinities_and_out_of_range_values_are_refused() {
    on_every_case!(not_finite_values_are_refused);
    // The controller's mode and MotionCueing's algorithm are Int32 parameters with a range
    // (fixed: set before the end of initialization).
    out_of_range_integers_are_refused::<ControllerFmu>("mode", &[0, 99, i32::MIN, i32::MAX]);
    out_of_range_integers_are_refused::<CueingFmu>("algorithm", &[0, 3, i32::MIN, i32::MAX]);
}

fn not_finite_values_are_refused<M: FmuModel>(case: Case) {
    let (s, before, _) = started::<M>(case);
    let (roll, _) = variable::<M>(case.input);
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let status = s.set_f64(&[roll], &[value]);
        assert_refused(&s, &before, status, "fmi3SetFloat64", case.input);
    }
}

/// Each of `values` set on `name` in initialization mode is refused naming it, and the
/// initialization still ends well.
fn out_of_range_integers_are_refused<M: FmuModel>(name: &str, values: &[i32]) {
    let c = Session::<M>::new();
    assert_eq!(c.enter_init(0.0, None), Fmi3Status::Ok);
    let (vr, _) = variable::<M>(name);
    for &value in values {
        assert_eq!(
            c.set_i32(&[vr], &[value]),
            Fmi3Status::Error,
            "{name} {value}"
        );
        let lines = c.log.take();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].message.starts_with("fmi3SetInt32: "), "{lines:?}");
        assert!(lines[0].message.contains(name), "{lines:?}");
    }
    assert_eq!(c.exit_init(), Fmi3Status::Ok, "{:?}", c.log.lines());
}

#[test]
fn do_step_refuses_null_outputs_and_bad_steps() {
    on_every_case!(do_step_refuses_null_outputs_and_bad_steps_of);
}

fn do_step_refuses_null_outputs_and_bad_steps_of<M: FmuModel>(case: Case) {
    let (s, before, now) = started::<M>(case);
    let i = s.instance;
    let (mut a, mut b, mut c, mut t) = (0u8, 0u8, 0u8, 0.0f64);
    let n8 = ptr::null_mut::<u8>();
    let cases: [(*mut u8, *mut u8, *mut u8, *mut f64, &str); 4] = [
        (n8, &mut b, &mut c, &mut t, "eventHandlingNeeded"),
        (&mut a, n8, &mut c, &mut t, "terminateSimulation"),
        (&mut a, &mut b, n8, &mut t, "earlyReturn"),
        (
            &mut a,
            &mut b,
            &mut c,
            ptr::null_mut(),
            "lastSuccessfulTime",
        ),
    ];
    for (e, ts, er, l, name) in cases {
        let status = unsafe { abi::fmi3DoStep::<M>(i, now, 0.01, FMI3_FALSE, e, ts, er, l) };
        assert_refused(&s, &before, status, "fmi3DoStep", name);
    }
    for (t0, h) in [
        (now, 0.0),
        (now, -0.01),
        (now, f64::NAN),
        (now, f64::INFINITY),
        (f64::NAN, 0.01),
        (now + 0.5, 0.01),
    ] {
        let step = s.step(t0, h);
        assert_refused(&s, &before, step.status, "fmi3DoStep", "");
        // The outputs say the truth: nothing happened.
        assert_eq!(step.early_return, FMI3_FALSE);
        assert_eq!(step.last_successful_time, now, "t = {t0}, h = {h}");
    }
}

#[test]
fn fmu_state_functions_refuse_null_pointers_and_corrupted_bytes() {
    on_every_case!(fmu_state_functions_refuse_null_pointers_and_corrupted_bytes_of);
}

fn fmu_state_functions_refuse_null_pointers_and_corrupted_bytes_of<M: FmuModel>(case: Case) {
    let (s, before, _) = started::<M>(case);
    let i = s.instance;
    let status = unsafe { abi::fmi3GetFMUState::<M>(i, ptr::null_mut()) };
    assert_refused(&s, &before, status, "fmi3GetFMUState", "FMUState");
    let mut state = s.get_state();
    let status = unsafe { abi::fmi3SerializedFMUStateSize::<M>(i, state, ptr::null_mut()) };
    assert_refused(&s, &before, status, "fmi3SerializedFMUStateSize", "size");
    let bytes = s.serialize(state);
    let status = unsafe { abi::fmi3SerializeFMUState::<M>(i, state, ptr::null_mut(), bytes.len()) };
    assert_refused(
        &s,
        &before,
        status,
        "fmi3SerializeFMUState",
        "serializedState",
    );
    let mut short = vec![0u8; bytes.len() - 1];
    let status =
        unsafe { abi::fmi3SerializeFMUState::<M>(i, state, short.as_mut_ptr(), short.len()) };
    assert_refused(&s, &before, status, "fmi3SerializeFMUState", "");
    let status = unsafe { abi::fmi3SetFMUState::<M>(i, ptr::null_mut()) };
    assert_refused(&s, &before, status, "fmi3SetFMUState", "FMUState");
    let mut out = ptr::null_mut();
    let status = unsafe { abi::fmi3DeserializeFMUState::<M>(i, ptr::null(), 10, &mut out) };
    assert_refused(
        &s,
        &before,
        status,
        "fmi3DeserializeFMUState",
        "serializedState",
    );
    assert!(out.is_null());
    // Damaged bytes: each of a spread of single bit flips, truncations, nothing, zeros, and
    // another model's state.
    let mut damaged: Vec<Vec<u8>> = (0..bytes.len())
        .step_by((bytes.len() / 61).max(1))
        .map(|at| {
            let mut b = bytes.clone();
            b[at] ^= 0x10;
            b
        })
        .collect();
    damaged.extend([0, 1, 8, bytes.len() / 2, bytes.len() - 1].map(|n| bytes[..n].to_vec()));
    damaged.push(vec![0u8; bytes.len()]);
    damaged.push({
        let p = Session::<PlantFmu>::started(0.0);
        let st = p.get_state();
        p.serialize(st)
    });
    for (k, bad) in damaged.iter().enumerate() {
        let result = s.deserialize(bad);
        assert!(result.is_err(), "damaged bytes {k} accepted");
        let lines = s.log.take();
        assert_eq!(lines.len(), 1, "{k}: {lines:?}");
        assert!(
            lines[0].message.starts_with("fmi3DeserializeFMUState: "),
            "{lines:?}"
        );
        assert_eq!(
            snapshot_of(&s),
            before,
            "damaged bytes {k} changed the instance"
        );
    }
    assert_eq!(s.free_state(&mut state), Fmi3Status::Ok);
}

fn wrong_token_is_refused<N: FmuModel>() {
    let log = Capture::default();
    let wrong = token::<ControllerFmu>();
    let right = token::<N>();
    let wrong = if wrong == right {
        token::<PlantFmu>()
    } else {
        wrong
    };
    let instance = instantiate::<N>(
        c"x".as_ptr(),
        wrong.as_ptr(),
        ptr::null(),
        &log,
        false,
        false,
    );
    assert!(instance.is_null(), "{}", N::MODEL_IDENTIFIER);
    let lines = log.take();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].message.contains("wrong instantiationToken"),
        "{lines:?}"
    );
    assert!(
        lines[0].message.contains(right.to_str().unwrap()),
        "{lines:?}"
    );
}

#[test]
fn every_fmu_refuses_a_wrong_instantiation_token() {
    wrong_token_is_refused::<PlantFmu>();
    wrong_token_is_refused::<ControllerFmu>();
    wrong_token_is_refused::<MotionSystemFmu>();
    wrong_token_is_refused::<CueingFmu>();
    wrong_token_is_refused::<CueingChainFmu>();
}

/// A master may pass no log callback: the FMU then works and refuses bad calls silently.
#[test]
fn a_null_log_callback_is_no_crash() {
    on_every_case!(a_null_log_callback_is_no_crash_for);
}

fn a_null_log_callback_is_no_crash_for<M: FmuModel>(case: Case) {
    let token = token::<M>();
    let i = unsafe {
        abi::fmi3InstantiateCoSimulation::<M>(
            c"quiet".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_TRUE,
            FMI3_FALSE,
            FMI3_FALSE,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(!i.is_null());
    unsafe {
        assert_eq!(abi::fmi3ExitInitializationMode::<M>(i), Fmi3Status::Error);
        assert_eq!(
            abi::fmi3EnterInitializationMode::<M>(i, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0),
            Fmi3Status::Ok
        );
        if let Some(algorithm) = case.algorithm {
            let (vr, value) = ([fmi3_vr::<M>("algorithm")], [algorithm]);
            let status = abi::fmi3SetInt32::<M>(i, vr.as_ptr(), 1, value.as_ptr(), 1);
            assert_eq!(status, Fmi3Status::Ok);
        }
        assert_eq!(abi::fmi3ExitInitializationMode::<M>(i), Fmi3Status::Ok);
        // It computes: a step with the input away from rest moves the output.
        let (input, output) = (
            [variable::<M>(case.input).0],
            [variable::<M>(case.output).0],
        );
        let drive = [case.drive];
        let status = abi::fmi3SetFloat64::<M>(i, input.as_ptr(), 1, drive.as_ptr(), 1);
        assert_eq!(status, Fmi3Status::Ok);
        let (mut e, mut t, mut r, mut last) = (0u8, 0u8, 0u8, 0.0);
        let status = abi::fmi3DoStep::<M>(
            i,
            0.0,
            WARM_UP_STEP,
            FMI3_FALSE,
            &mut e,
            &mut t,
            &mut r,
            &mut last,
        );
        assert_eq!((status, last), (Fmi3Status::Ok, WARM_UP_STEP), "{case:?}");
        let mut moved = [0.0];
        let status = abi::fmi3GetFloat64::<M>(i, output.as_ptr(), 1, moved.as_mut_ptr(), 1);
        assert_eq!(status, Fmi3Status::Ok);
        assert!(
            moved[0].is_finite() && moved[0] != 0.0,
            "{case:?}: {moved:?}"
        );
        let vr = [u32::MAX];
        let mut v = [0.0];
        assert_eq!(
            abi::fmi3GetFloat64::<M>(i, vr.as_ptr(), 1, v.as_mut_ptr(), 1),
            Fmi3Status::Error
        );
        abi::fmi3FreeInstance::<M>(i);
    }
    // And a wrong token without a callback: NULL, nothing else.
    let bad = unsafe {
        abi::fmi3InstantiateCoSimulation::<M>(
            c"quiet".as_ptr(),
            c"{not-the-token}".as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_TRUE,
            FMI3_FALSE,
            FMI3_FALSE,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(bad.is_null());
}
