//! The FMI 2.0 Co-Simulation state machine of the packaged FMUs, through their C ABI:
//! every one of the 34 exported fmi2 functions called in every state a real instance can be
//! driven to, for `libpneumatic_platform_fmu.so`, `libcascade_controller_fmu.so`,
//! `libmotion_system_fmu.so` and `libmotion_cueing_fmu.so`.
//!
//! The expected results are written from the standard's state table (FMI 2.0.x §4.2.4,
//! "State Machine of Calling Sequence from Master to Slave"; the same sets are the masks of
//! the modelica/Reference-FMUs), not read back from the runtime. An allowed call gives the
//! status the standard gives it with these arguments; a call the table forbids gives fmi2Error,
//! exactly one log line (status fmi2Error, category `logStatusError`) naming the function and
//! saying "illegal call sequence", and leaves the instance in the state it was in. Each
//! instance is freed with fmi2FreeInstance afterwards.
//!
//! How each state is reached with the real models:
//! - Instantiated, InitializationMode, StepComplete (one 1 ms step taken), Terminated: the
//!   normal calling sequence.
//! - Error: an invalid parameter (plant `stroke = -1`, controller `T_outer = 0.0015`, not a
//!   whole multiple of `T_inner`, MotionCueing `guard_knee = 1`), then
//!   fmi2ExitInitializationMode.
//! - StepFailed, plant: a geometry where strokes the actuators reach have no pose
//!   (`base_radius` 1 m, `platform_radius` 0.1 m, `l_min` 0.5 m, all legs starting at
//!   0.45 m), driven with opposite full valve commands until the forward kinematics fails
//!   and fmi2DoStep returns fmi2Discard.
//! - StepFailed, MotionSystem: the plant's geometry above, with roll and pitch references
//!   the controller chases into strokes that have no pose.
//! - StepFailed, controller: not reachable. An initialized controller's step always
//!   completes (workspace clamps are warnings at most), so no input gives fmi2Discard; the
//!   layer's StepFailed column is checked for the plant here and for a toy model in
//!   `tests/fmi2_state_table.rs`.
//! - StepFailed, MotionCueing: not reachable either. Its step only runs the washout, whose
//!   sample has no failure (the workspace guard holds the last reference where it cannot
//!   place a new one), so fmi2DoStep completes for every input the FMI layer accepts;
//!   `motion_cueing_steps_never_fail` checks it with extreme inputs.
//! - Fatal: not reachable. The real FMUs must not panic, and no input found reaches a panic
//!   (`tests/random_sequences.rs`, and the crafted serialized states of
//!   `tests/abi_bad_arguments.rs`, which did reach one before the controller checked
//!   deserialized states). The Fatal column is covered by the toy model only
//!   (`tests/fmi2_state_table.rs`, a model that panics on request).
//! - StepCanceled: not reachable, steps are synchronous (`canRunAsynchronuously="false"`):
//!   fmi2CancelStep is refused in every state.
//!
//! The state an instance is in is not readable through the API, so it is probed: by which
//! of three calls that change nothing the table allows (fmi2GetReal and fmi2SetReal with
//! nvr = 0, fmi2GetRealStatus), by whether a copy of the instance (its serialized FMU state
//! restored into a fresh instance) may call fmi2Terminate, and by the state the refusal of
//! fmi2CancelStep names. All three must agree.

#[path = "support/fmi_host.rs"]
mod fmi_host;

use std::ffi::{c_char, c_int, c_uint, CStr, CString};
use std::ptr;

use fmi_host::{
    capturing_callbacks, status_name, value_references, FmuState, Instance, Library, LogSink,
    Status, CONTROLLER_INPUTS, CUEING_INPUTS, CUEING_OUTPUTS, DISCARD, DO_STEP_STATUS, ERROR,
    LAST_SUCCESSFUL_TIME, OK, PENDING_STATUS, TERMINATED,
};
use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// The communication step size.
const H: f64 = 0.001;

/// The states a real instance can be driven to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

use Reach::*;

/// Column order of the table below.
const STATES: [Reach; 6] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

fn name_of(state: Reach) -> &'static str {
    match state {
        Instantiated => "Instantiated",
        InitializationMode => "InitializationMode",
        StepComplete => "StepComplete",
        StepFailed => "StepFailed",
        Terminated => "Terminated",
        Error => "Error",
    }
}

// ----- the two FMUs ----------------------------------------------------------------------

/// Parameters and inputs that make a plant step fail.
struct StepFailure {
    parameters: Vec<(c_uint, f64)>,
    inputs: Vec<(c_uint, f64)>,
}

/// One packaged FMU and the values its rows and states need.
struct Fmu {
    library: Library,
    guid: CString,
    /// A Real input: settable wherever fmi2SetReal is allowed.
    input: c_uint,
    output: c_uint,
    /// A fixed Integer (or Enumeration) parameter and a valid value of it; `None` for a
    /// model without Integer variables, whose Integer rows then pass nvr = 0 (as the
    /// Boolean rows do), so the fixed-parameter exception of fmi2SetInteger does not apply.
    integer_parameter: Option<(c_uint, c_int)>,
    /// A parameter value that fmi2ExitInitializationMode refuses, and its name: inside the
    /// declared [min, max], which fmi2SetReal would refuse at once.
    invalid_parameter: (c_uint, f64, &'static str),
    step_failure: Option<StepFailure>,
    /// An Integer parameter every session sets in initialization mode (MotionCueing's
    /// `algorithm` = 2: the table holds for predictive cueing too), and so the instance the
    /// serialized state comes from.
    initial: Option<(c_uint, c_int)>,
    /// Serialized state of another instance of the model, taken in StepComplete.
    valid_bytes: Vec<u8>,
}

fn vr<M: FmuModel>(name: &str) -> c_uint {
    value_references::<M>(&[name])[0]
}

fn serialized_state<M: FmuModel>(library: &Library, initial: Option<(c_uint, c_int)>) -> Vec<u8> {
    let source = Instance::initialized::<M>(library, "bytes-source", |i| {
        if let Some((vr, value)) = initial {
            assert_eq!(i.set_integer(&[vr], &[value]), OK);
        }
    });
    assert_eq!(source.do_step(0.0, H), OK);
    let state = source.get_state();
    source.serialize(state)
}

fn plant() -> Fmu {
    type M = PlantFmu;
    let library = Library::plant();
    let valid_bytes = serialized_state::<M>(&library, None);
    let geometry = [
        ("base_radius", 1.0),
        ("platform_radius", 0.1),
        ("l_min", 0.5),
        ("home_stroke", 0.45),
        ("initial_stroke[1]", 0.45),
        ("initial_stroke[2]", 0.45),
        ("initial_stroke[3]", 0.45),
    ];
    let commands = [("u[1]", -5.0), ("u[2]", 5.0), ("u[3]", 5.0)];
    let with_vr = |list: &[(&str, f64)]| list.iter().map(|&(n, v)| (vr::<M>(n), v)).collect();
    Fmu {
        guid: CString::new(model_guid::<M>().unwrap()).unwrap(),
        input: vr::<M>("u[1]"),
        output: vr::<M>("q[1]"),
        integer_parameter: Some((vr::<M>("noise_seed"), 7)),
        invalid_parameter: (vr::<M>("stroke"), 0.0, "stroke"),
        step_failure: Some(StepFailure {
            parameters: with_vr(&geometry),
            inputs: with_vr(&commands),
        }),
        initial: None,
        valid_bytes,
        library,
    }
}

fn controller() -> Fmu {
    type M = ControllerFmu;
    let library = Library::controller();
    let valid_bytes = serialized_state::<M>(&library, None);
    Fmu {
        guid: CString::new(model_guid::<M>().unwrap()).unwrap(),
        input: vr::<M>("roll_ref"),
        output: vr::<M>("u[1]"),
        integer_parameter: Some((vr::<M>("mode"), 3)),
        invalid_parameter: (vr::<M>("T_outer"), 0.0015, "T_outer"),
        step_failure: None,
        initial: None,
        valid_bytes,
        library,
    }
}

fn motion_system() -> Fmu {
    type M = MotionSystemFmu;
    let library = Library::motion_system();
    let valid_bytes = serialized_state::<M>(&library, None);
    // The plant's failing geometry (shared with the controller), and references the
    // controller chases into strokes that have no pose.
    let geometry = [
        ("base_radius", 1.0),
        ("platform_radius", 0.1),
        ("l_min", 0.5),
        ("home_stroke", 0.45),
        ("initial_stroke[1]", 0.45),
        ("initial_stroke[2]", 0.45),
        ("initial_stroke[3]", 0.45),
    ];
    let references = [("roll_ref", 0.6), ("pitch_ref", -0.6)];
    let with_vr = |list: &[(&str, f64)]| list.iter().map(|&(n, v)| (vr::<M>(n), v)).collect();
    Fmu {
        guid: CString::new(model_guid::<M>().unwrap()).unwrap(),
        input: vr::<M>("heave_ref"),
        output: vr::<M>("heave_true"),
        integer_parameter: Some((vr::<M>("mode"), 1)),
        invalid_parameter: (vr::<M>("stroke"), 0.0, "stroke"),
        step_failure: Some(StepFailure {
            parameters: with_vr(&geometry),
            inputs: with_vr(&references),
        }),
        initial: None,
        valid_bytes,
        library,
    }
}

/// MotionCueing with `algorithm` (None: left at its default, and no Integer row sets it).
fn motion_cueing(algorithm: Option<c_int>) -> Fmu {
    type M = CueingFmu;
    let library = Library::motion_cueing();
    let initial = algorithm.map(|a| (vr::<M>("algorithm"), a));
    let valid_bytes = serialized_state::<M>(&library, initial);
    Fmu {
        guid: CString::new(model_guid::<M>().unwrap()).unwrap(),
        input: vr::<M>("f_x"),
        output: vr::<M>("pitch_ref"),
        integer_parameter: initial,
        invalid_parameter: (vr::<M>("omega_heave"), 2000.0, "omega_heave"),
        step_failure: None,
        initial,
        valid_bytes,
        library,
    }
}

/// The cueing chain: StepFailed is out of reach as for MotionCueing (its references stay in
/// the workspace the guard keeps, where every stroke has a pose).
fn cueing_chain() -> Fmu {
    type M = CueingChainFmu;
    let library = Library::cueing_chain();
    let valid_bytes = serialized_state::<M>(&library, None);
    Fmu {
        guid: CString::new(model_guid::<M>().unwrap()).unwrap(),
        input: vr::<M>("f_x"),
        output: vr::<M>("heave_true"),
        integer_parameter: Some((vr::<M>("algorithm"), 2)),
        invalid_parameter: (vr::<M>("stroke"), 0.0, "stroke"),
        step_failure: None,
        initial: None,
        valid_bytes,
        library,
    }
}

// ----- sessions in a given state ---------------------------------------------------------

/// An instance in a known state, with an FMU state it took right after instantiation.
struct Session<'a> {
    fmu: &'a Fmu,
    instance: Instance<'a>,
    saved: FmuState,
    /// The end of the last completed step.
    time: f64,
}

impl Session<'_> {
    fn c(&self) -> fmi_host::Component {
        self.instance.component
    }

    fn lib(&self) -> &Library {
        &self.fmu.library
    }
}

fn error_lines(lines: &[(Status, String, String)]) -> Vec<&String> {
    lines
        .iter()
        .filter(|l| l.0 == ERROR)
        .map(|l| &l.2)
        .collect()
}

/// A session of model `M` in `state`, or `None` if the model cannot reach it.
fn session_in<M: FmuModel>(fmu: &Fmu, state: Reach) -> Option<Session<'_>> {
    if state == StepFailed && fmu.step_failure.is_none() {
        return None;
    }
    let instance = Instance::new::<M>(&fmu.library, &format!("in-{}", name_of(state)));
    let saved = instance.get_state();
    let mut s = Session {
        fmu,
        instance,
        saved,
        time: 0.0,
    };
    let lib = &fmu.library;
    let c = s.c();
    if state != Instantiated {
        unsafe {
            assert_eq!((lib.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((lib.enter_initialization_mode)(c), OK);
        }
        if let Some((vr, value)) = fmu.initial {
            assert_eq!(s.instance.set_integer(&[vr], &[value]), OK);
        }
    }
    match state {
        Instantiated | InitializationMode => {}
        Error => {
            let (vr, value, name) = fmu.invalid_parameter;
            assert_eq!(s.instance.set_real(&[vr], &[value]), OK);
            assert_eq!(unsafe { (lib.exit_initialization_mode)(c) }, ERROR);
            let log = s.instance.take_log();
            assert!(
                error_lines(&log)
                    .iter()
                    .any(|m| m.starts_with("fmi2ExitInitializationMode: ") && m.contains(name)),
                "the refused initialization names {name}: {log:?}"
            );
        }
        StepFailed => {
            let failure = fmu.step_failure.as_ref().expect("checked above");
            let (vrs, values): (Vec<c_uint>, Vec<f64>) = failure.parameters.iter().copied().unzip();
            assert_eq!(s.instance.set_real(&vrs, &values), OK);
            assert_eq!(unsafe { (lib.exit_initialization_mode)(c) }, OK);
            let (vrs, values): (Vec<c_uint>, Vec<f64>) = failure.inputs.iter().copied().unzip();
            assert_eq!(s.instance.set_real(&vrs, &values), OK);
            assert_eq!(
                s.instance.set_debug_logging(true, &["logStatusDiscard"]),
                OK
            );
            let mut status = OK;
            for k in 1..=1000 {
                status = s.instance.do_step(s.time, H);
                if status != OK {
                    break;
                }
                s.time = k as f64 * H;
            }
            assert_eq!(status, DISCARD, "the plant step never failed");
            let log = s.instance.take_log();
            assert!(
                log.iter()
                    .any(|l| l.0 == DISCARD && l.2.contains("kinematic")),
                "the discarded step blames the kinematics: {log:?}"
            );
            assert_eq!(s.instance.set_debug_logging(false, &[]), OK);
        }
        StepComplete | Terminated => {
            assert_eq!(unsafe { (lib.exit_initialization_mode)(c) }, OK);
            assert_eq!(s.instance.do_step(0.0, H), OK);
            s.time = H;
            if state == Terminated {
                assert_eq!(unsafe { (lib.terminate)(c) }, OK);
            }
        }
    }
    s.instance.take_log();
    assert_eq!(probe::<M>(&s), state, "reaching {}", name_of(state));
    Some(s)
}

// ----- the state probe -------------------------------------------------------------------

/// Whether a call that changes nothing was allowed; a refusal must be the state machine's.
fn allowed(s: &Session, function: &str, status: Status) -> bool {
    let log = s.instance.take_log();
    match status {
        OK => {
            assert!(log.is_empty(), "{function}: {log:?}");
            true
        }
        ERROR => {
            assert!(
                log.len() == 1
                    && log[0]
                        .2
                        .starts_with(&format!("{function}: illegal call sequence")),
                "{function} refused for another reason: {log:?}"
            );
            false
        }
        other => panic!("{function}: {}", status_name(other)),
    }
}

/// The state of the session's instance, from what the table allows there.
fn probe<M: FmuModel>(s: &Session) -> Reach {
    let lib = s.lib();
    let c = s.c();
    s.instance.take_log();
    let mut value = 0.0;
    let mut time = 0.0;
    let (readable, writable, status) = unsafe {
        (
            allowed(s, "fmi2GetReal", (lib.get_real)(c, &0, 0, &mut value)),
            allowed(s, "fmi2SetReal", (lib.set_real)(c, &0, 0, &value)),
            allowed(
                s,
                "fmi2GetRealStatus",
                (lib.get_real_status)(c, LAST_SUCCESSFUL_TIME, &mut time),
            ),
        )
    };
    let state = match (readable, writable, status) {
        (false, true, false) => Instantiated,
        (true, true, false) => InitializationMode,
        (true, true, true) => StepComplete,
        (true, false, false) => Error,
        (true, false, true) => {
            if copy_may_terminate::<M>(s) {
                StepFailed
            } else {
                Terminated
            }
        }
        other => panic!("no FMI 2.0 state allows exactly (get, set, status) = {other:?}"),
    };
    assert_eq!(unsafe { (lib.cancel_step)(c) }, ERROR);
    let log = s.instance.take_log();
    let named = format!(
        "fmi2CancelStep: illegal call sequence (state {})",
        name_of(state)
    );
    assert!(
        log.len() == 1 && log[0].2.starts_with(&named),
        "the probe says {}, fmi2CancelStep's refusal: {log:?}",
        name_of(state)
    );
    state
}

/// Whether a copy of the instance (its serialized state in a fresh instance) may terminate:
/// StepFailed allows fmi2Terminate, Terminated does not.
fn copy_may_terminate<M: FmuModel>(s: &Session) -> bool {
    let state = s.instance.get_state();
    let bytes = s.instance.serialize(state);
    s.instance.free_state(state);
    let copy = Instance::new::<M>(s.lib(), "probe-copy");
    let restored = copy.deserialize(&bytes).expect("the instance's own state");
    assert_eq!(copy.set_state(restored), OK);
    let status = unsafe { (s.lib().terminate)(copy.component) };
    let log = copy.take_log();
    match status {
        OK => true,
        ERROR if log.iter().any(|l| l.2.contains("illegal call sequence")) => false,
        other => panic!("fmi2Terminate on the copy: {} {log:?}", status_name(other)),
    }
}

// ----- the table -------------------------------------------------------------------------

/// The state after an allowed call.
#[derive(Clone, Copy, Debug, PartialEq)]
enum After {
    Unchanged,
    Becomes(Reach),
    /// fmi2FreeInstance: there is no instance left to probe.
    Freed,
}

type Call = fn(&mut Session) -> Status;

struct Row {
    function: &'static str,
    /// The standard's table: allowed in Instantiated, InitializationMode, StepComplete,
    /// StepFailed, Terminated, Error.
    allowed: [bool; 6],
    call: Call,
    /// The status of an allowed call with these arguments.
    status: Status,
    after: After,
    /// Text the message of an allowed call that returns fmi2Error must contain.
    needle: &'static str,
    /// States where an allowed call has another outcome: `(state, status, needle)`.
    exceptions: &'static [(Reach, Status, &'static str)],
}

const Y: bool = true;
const N: bool = false;
/// Every state but Fatal (and start-and-end).
const ALIVE: [bool; 6] = [Y, Y, Y, Y, Y, Y];
/// fmi2GetXXX: once initialization has started.
const READABLE: [bool; 6] = [N, Y, Y, Y, Y, Y];
/// fmi2SetXXX: up to StepComplete (Co-Simulation column of the table).
const WRITABLE: [bool; 6] = [Y, Y, Y, N, N, N];
/// fmi2GetXXXStatus: StepComplete, StepFailed, Terminated (and stepInProgress).
const STATUS: [bool; 6] = [N, N, Y, Y, Y, N];

fn row(
    function: &'static str,
    allowed: [bool; 6],
    call: Call,
    status: Status,
    after: After,
) -> Row {
    Row {
        function,
        allowed,
        call,
        status,
        after,
        needle: "",
        exceptions: &[],
    }
}

fn refused(function: &'static str, allowed: [bool; 6], call: Call, needle: &'static str) -> Row {
    Row {
        needle,
        ..row(function, allowed, call, ERROR, After::Unchanged)
    }
}

fn c_str(pointer: *const c_char) -> String {
    assert!(!pointer.is_null());
    unsafe { CStr::from_ptr(pointer) }
        .to_string_lossy()
        .into_owned()
}

/// A buffer large enough for either FMU's serialized state.
const BUFFER: usize = 1 << 16;

fn table() -> Vec<Row> {
    use After::*;
    let mut rows = vec![
        row(
            "fmi2GetTypesPlatform",
            ALIVE,
            |s| {
                assert_eq!(c_str(unsafe { (s.lib().get_types_platform)() }), "default");
                OK
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2GetVersion",
            ALIVE,
            |s| {
                assert_eq!(c_str(unsafe { (s.lib().get_version)() }), "2.0");
                OK
            },
            OK,
            Unchanged,
        ),
        // Another instance of the same FMU, whatever state this one is in.
        row(
            "fmi2Instantiate",
            ALIVE,
            |s| {
                let sink = LogSink::default();
                let callbacks = capturing_callbacks(&sink);
                let other = unsafe {
                    (s.lib().instantiate)(
                        c"second".as_ptr(),
                        1,
                        s.fmu.guid.as_ptr(),
                        c"file:///tmp/".as_ptr(),
                        &callbacks,
                        0,
                        0,
                    )
                };
                assert!(!other.is_null(), "{:?}", sink.lines.lock().unwrap());
                unsafe { (s.lib().free_instance)(other) };
                OK
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2FreeInstance",
            ALIVE,
            |s| {
                s.instance.free();
                OK
            },
            OK,
            Freed,
        ),
        row(
            "fmi2SetDebugLogging",
            ALIVE,
            |s| unsafe { (s.lib().set_debug_logging)(s.c(), 0, 0, ptr::null()) },
            OK,
            Unchanged,
        ),
        row(
            "fmi2SetupExperiment",
            [Y, N, N, N, N, N],
            |s| unsafe { (s.lib().setup_experiment)(s.c(), 0, 0.0, 0.0, 0, 0.0) },
            OK,
            Unchanged,
        ),
        row(
            "fmi2EnterInitializationMode",
            [Y, N, N, N, N, N],
            |s| unsafe { (s.lib().enter_initialization_mode)(s.c()) },
            OK,
            Becomes(InitializationMode),
        ),
        row(
            "fmi2ExitInitializationMode",
            [N, Y, N, N, N, N],
            |s| unsafe { (s.lib().exit_initialization_mode)(s.c()) },
            OK,
            Becomes(StepComplete),
        ),
        row(
            "fmi2Terminate",
            [N, N, Y, Y, N, N],
            |s| unsafe { (s.lib().terminate)(s.c()) },
            OK,
            Becomes(Terminated),
        ),
        row(
            "fmi2Reset",
            ALIVE,
            |s| unsafe { (s.lib().reset)(s.c()) },
            OK,
            Becomes(Instantiated),
        ),
        row(
            "fmi2GetReal",
            READABLE,
            |s| {
                let mut value = f64::NAN;
                let status = unsafe { (s.lib().get_real)(s.c(), &s.fmu.output, 1, &mut value) };
                assert!(status != OK || value.is_finite(), "{value}");
                status
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2GetInteger",
            READABLE,
            |s| {
                let mut value = 0;
                match s.fmu.integer_parameter {
                    Some((vr, _)) => unsafe { (s.lib().get_integer)(s.c(), &vr, 1, &mut value) },
                    None => unsafe { (s.lib().get_integer)(s.c(), &0, 0, &mut value) },
                }
            },
            OK,
            Unchanged,
        ),
        // Neither model has Boolean or String variables: nvr = 0.
        row(
            "fmi2GetBoolean",
            READABLE,
            |s| {
                let mut value = 0;
                unsafe { (s.lib().get_boolean)(s.c(), &0, 0, &mut value) }
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2GetString",
            READABLE,
            |s| {
                let mut value: *const c_char = ptr::null();
                unsafe { (s.lib().get_string)(s.c(), &0, 0, &mut value) }
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2SetReal",
            WRITABLE,
            |s| unsafe { (s.lib().set_real)(s.c(), &s.fmu.input, 1, &0.001) },
            OK,
            Unchanged,
        ),
        // A fixed parameter: the table allows fmi2SetInteger in StepComplete, the variable's
        // variability does not (§4.2.4, footnote of the table; §2.2.7).
        Row {
            exceptions: &[(StepComplete, ERROR, "cannot be set in state StepComplete")],
            ..row(
                "fmi2SetInteger",
                WRITABLE,
                |s| match s.fmu.integer_parameter {
                    Some((vr, value)) => unsafe { (s.lib().set_integer)(s.c(), &vr, 1, &value) },
                    None => unsafe { (s.lib().set_integer)(s.c(), &0, 0, &0) },
                },
                OK,
                Unchanged,
            )
        },
        row(
            "fmi2SetBoolean",
            WRITABLE,
            |s| unsafe { (s.lib().set_boolean)(s.c(), &0, 0, &1) },
            OK,
            Unchanged,
        ),
        row(
            "fmi2SetString",
            WRITABLE,
            |s| unsafe { (s.lib().set_string)(s.c(), &0, 0, &c"x".as_ptr()) },
            OK,
            Unchanged,
        ),
        row(
            "fmi2GetFMUstate",
            ALIVE,
            |s| {
                let mut state: FmuState = ptr::null_mut();
                let status = unsafe { (s.lib().get_fmu_state)(s.c(), &mut state) };
                assert_eq!(status == OK, !state.is_null());
                status
            },
            OK,
            Unchanged,
        ),
        // The saved state was taken in Instantiated: restoring it restores that state.
        row(
            "fmi2SetFMUstate",
            ALIVE,
            |s| unsafe { (s.lib().set_fmu_state)(s.c(), s.saved) },
            OK,
            Becomes(Instantiated),
        ),
        row(
            "fmi2FreeFMUstate",
            ALIVE,
            |s| {
                let status = unsafe { (s.lib().free_fmu_state)(s.c(), &mut s.saved) };
                assert_eq!(status == OK, s.saved.is_null());
                status
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2SerializedFMUstateSize",
            ALIVE,
            |s| {
                let mut size = 0;
                let status = unsafe { (s.lib().serialized_size)(s.c(), s.saved, &mut size) };
                assert!(status != OK || (size > 0 && size <= BUFFER), "{size}");
                status
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2SerializeFMUstate",
            ALIVE,
            |s| {
                let mut bytes = vec![0u8; BUFFER];
                unsafe {
                    (s.lib().serialize)(s.c(), s.saved, bytes.as_mut_ptr().cast(), bytes.len())
                }
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2DeSerializeFMUstate",
            ALIVE,
            |s| {
                let bytes = &s.fmu.valid_bytes;
                let mut state: FmuState = ptr::null_mut();
                let status = unsafe {
                    (s.lib().deserialize)(s.c(), bytes.as_ptr().cast(), bytes.len(), &mut state)
                };
                assert_eq!(status == OK, !state.is_null());
                status
            },
            OK,
            Unchanged,
        ),
        // Capabilities the FMUs declare false: allowed by the table, refused as not provided.
        refused(
            "fmi2GetDirectionalDerivative",
            READABLE,
            |s| unsafe {
                (s.lib().get_directional_derivative)(
                    s.c(),
                    &s.fmu.output,
                    1,
                    &s.fmu.input,
                    1,
                    &1.0,
                    &mut 0.0,
                )
            },
            "providesDirectionalDerivative",
        ),
        refused(
            "fmi2SetRealInputDerivatives",
            WRITABLE,
            |s| unsafe { (s.lib().set_real_input_derivatives)(s.c(), &s.fmu.input, 1, &1, &0.0) },
            "canInterpolateInputs",
        ),
        refused(
            "fmi2GetRealOutputDerivatives",
            [N, N, Y, Y, Y, Y],
            |s| unsafe {
                (s.lib().get_real_output_derivatives)(s.c(), &s.fmu.output, 1, &1, &mut 0.0)
            },
            "maxOutputDerivativeOrder",
        ),
        row(
            "fmi2DoStep",
            [N, N, Y, N, N, N],
            |s| unsafe { (s.lib().do_step)(s.c(), s.time, H, 1) },
            OK,
            Unchanged,
        ),
        // Only allowed in stepInProgress, which synchronous steps never enter.
        row(
            "fmi2CancelStep",
            [N, N, N, N, N, N],
            |s| unsafe { (s.lib().cancel_step)(s.c()) },
            OK,
            Unchanged,
        ),
        // fmi2DoStepStatus and fmi2PendingStatus exist only for an asynchronous step: "if a
        // status is required which cannot be retrieved by the slave it returns fmi2Discard".
        row(
            "fmi2GetStatus",
            STATUS,
            |s| {
                let mut value = OK;
                unsafe { (s.lib().get_status)(s.c(), DO_STEP_STATUS, &mut value) }
            },
            DISCARD,
            Unchanged,
        ),
        row(
            "fmi2GetRealStatus",
            STATUS,
            |s| {
                let mut value = f64::NAN;
                let status =
                    unsafe { (s.lib().get_real_status)(s.c(), LAST_SUCCESSFUL_TIME, &mut value) };
                if status == OK {
                    assert_eq!(value.to_bits(), s.time.to_bits(), "fmi2LastSuccessfulTime");
                }
                status
            },
            OK,
            Unchanged,
        ),
        // FMI 2.0 defines no status kind of type Integer: any kind is a wrong argument.
        refused(
            "fmi2GetIntegerStatus",
            STATUS,
            |s| {
                let mut value = 0;
                unsafe { (s.lib().get_integer_status)(s.c(), DO_STEP_STATUS, &mut value) }
            },
            "not of type fmi2Integer",
        ),
        row(
            "fmi2GetBooleanStatus",
            STATUS,
            |s| {
                let mut value = 7;
                let status = unsafe { (s.lib().get_boolean_status)(s.c(), TERMINATED, &mut value) };
                if status == OK {
                    assert_eq!(value, 0, "fmi2Terminated: the models never ask to stop");
                }
                status
            },
            OK,
            Unchanged,
        ),
        row(
            "fmi2GetStringStatus",
            STATUS,
            |s| {
                let mut value: *const c_char = ptr::null();
                unsafe { (s.lib().get_string_status)(s.c(), PENDING_STATUS, &mut value) }
            },
            DISCARD,
            Unchanged,
        ),
    ];
    rows.sort_by_key(|r| r.function);
    rows
}

/// The standard's 34 fmi2 functions of a Co-Simulation FMU.
const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[test]
fn the_table_has_every_fmi2_function_once() {
    let names: Vec<&str> = table().iter().map(|r| r.function).collect();
    let mut expected = FMI2_FUNCTIONS.to_vec();
    expected.sort_unstable();
    assert_eq!(names, expected);
}

/// One cell: `row.function` called in `state`.
fn check_cell<M: FmuModel>(fmu: &Fmu, row: &Row, state: Reach, column: usize) -> bool {
    let Some(mut s) = session_in::<M>(fmu, state) else {
        return false;
    };
    let status = (row.call)(&mut s);
    let log = s.instance.take_log();
    let context = format!(
        "{} {} in {}: returned {}, log {log:?}",
        M::MODEL_IDENTIFIER,
        row.function,
        name_of(state),
        status_name(status)
    );
    if row.allowed[column] {
        // The exceptions are those of a fixed Integer parameter, which nvr = 0 does not set.
        let exceptions = match fmu.integer_parameter {
            None if row.function == "fmi2SetInteger" => &[][..],
            _ => row.exceptions,
        };
        let (expected, needle) = exceptions
            .iter()
            .find(|e| e.0 == state)
            .map_or((row.status, row.needle), |e| (e.1, e.2));
        assert_eq!(status, expected, "{context}");
        assert!(
            log.iter().all(|l| !l.2.contains("illegal call sequence")),
            "{context}"
        );
        if status == ERROR {
            let prefix = format!("{}: ", row.function);
            assert!(
                error_lines(&log)
                    .iter()
                    .any(|m| m.starts_with(&prefix) && m.contains(needle)),
                "{context}: no error message with {needle:?}"
            );
        } else {
            assert!(error_lines(&log).is_empty(), "{context}");
        }
        let after = match row.after {
            After::Freed => None,
            After::Unchanged => Some(state),
            After::Becomes(next) => Some(next),
        };
        if let Some(after) = after {
            assert_eq!(probe::<M>(&s), after, "{context}");
        }
    } else {
        assert_eq!(status, ERROR, "{context}");
        assert_eq!(log.len(), 1, "{context}");
        let (line_status, category, message) = &log[0];
        assert_eq!(*line_status, ERROR, "{context}");
        assert_eq!(category, "logStatusError", "{context}");
        assert!(
            message.starts_with(&format!("{}: ", row.function))
                && message.contains("illegal call sequence"),
            "{context}"
        );
        assert_eq!(
            probe::<M>(&s),
            state,
            "{context}: a refused call changed the state"
        );
    }
    // Dropping the session calls fmi2FreeInstance (on NULL after the fmi2FreeInstance row).
    true
}

fn check_every_cell<M: FmuModel>(fmu: &Fmu) -> usize {
    let mut checked = 0;
    for row in table() {
        for (column, state) in STATES.into_iter().enumerate() {
            if check_cell::<M>(fmu, &row, state, column) {
                checked += 1;
            }
        }
    }
    checked
}

#[test]
fn plant_follows_the_state_table_in_every_reachable_state() {
    let checked = check_every_cell::<PlantFmu>(&plant());
    assert_eq!(checked, 34 * 6);
}

#[test]
fn controller_follows_the_state_table_in_every_reachable_state() {
    // StepFailed is out of reach for the controller (see the module documentation).
    let checked = check_every_cell::<ControllerFmu>(&controller());
    assert_eq!(checked, 34 * 5);
}

#[test]
fn motion_system_follows_the_state_table_in_every_reachable_state() {
    let checked = check_every_cell::<MotionSystemFmu>(&motion_system());
    assert_eq!(checked, 34 * 6);
}

#[test]
fn controller_steps_never_fail() {
    // The reason the controller's StepFailed column is empty: with extreme but legal inputs
    // (huge references, measurements far outside the workspace) every step completes.
    type M = ControllerFmu;
    let fmu = controller();
    let inputs = value_references::<M>(&CONTROLLER_INPUTS);
    for (i, magnitude) in [0.0, 0.3, 10.0, 1e6, 1e300, f64::MAX]
        .into_iter()
        .enumerate()
    {
        let instance = Instance::initialized::<M>(&fmu.library, "extreme", |_| {});
        for k in 0..200 {
            let sign = if (k + i) % 3 == 0 { -1.0 } else { 1.0 };
            let values: Vec<f64> = (0..inputs.len())
                .map(|j| sign * magnitude * if j % 2 == 0 { 1.0 } else { -0.5 })
                .collect();
            assert_eq!(instance.set_real(&inputs, &values), OK);
            let status = instance.do_step(k as f64 * 0.01, 0.01);
            assert!(
                status == OK || status == fmi_host::WARNING,
                "magnitude {magnitude}, step {k}: {} {:?}",
                status_name(status),
                instance.log_lines()
            );
            let mut u = [f64::NAN; 3];
            let u_vrs = value_references::<M>(&["u[1]", "u[2]", "u[3]"]);
            assert_eq!(instance.get_real(&u_vrs, &mut u), OK);
            assert!(u.iter().all(|v| v.is_finite()), "{u:?}");
        }
    }
}

#[test]
fn motion_cueing_follows_the_state_table_in_every_reachable_state() {
    // StepFailed is out of reach for MotionCueing (see the module documentation and
    // `motion_cueing_steps_never_fail`). The classical washout, set (the default is the
    // planner, below).
    let checked = check_every_cell::<CueingFmu>(&motion_cueing(Some(1)));
    assert_eq!(checked, 34 * 5);
}

#[test]
fn predictive_motion_cueing_follows_the_state_table_in_every_reachable_state() {
    // algorithm = 2 set in every session: the planner's steps and states obey the table as
    // the washout's do.
    let checked = check_every_cell::<CueingFmu>(&motion_cueing(Some(2)));
    assert_eq!(checked, 34 * 5);
}

#[test]
fn cueing_chain_follows_the_state_table_in_every_reachable_state() {
    let checked = check_every_cell::<CueingChainFmu>(&cueing_chain());
    assert_eq!(checked, 34 * 5);
}

#[test]
fn motion_cueing_steps_never_fail() {
    // The reason MotionCueing's StepFailed column is empty: with extreme but legal inputs
    // (specific forces and rates up to the largest finite number, alternating in sign) and
    // communication steps of one sample, of ten and between samples, every step completes
    // and the references stay finite and inside the workspace's range.
    type M = CueingFmu;
    let fmu = motion_cueing(None);
    let inputs = value_references::<M>(&CUEING_INPUTS);
    let references = value_references::<M>(&CUEING_OUTPUTS[..3]);
    for (i, magnitude) in [0.0, 0.3, 10.0, 1e6, 1e300, f64::MAX]
        .into_iter()
        .enumerate()
    {
        for h in [0.001, 0.01, 0.0025] {
            let instance = Instance::initialized::<M>(&fmu.library, "extreme", |_| {});
            for k in 0..200 {
                let sign = if (k + i) % 3 == 0 { -1.0 } else { 1.0 };
                let values: Vec<f64> = (0..inputs.len())
                    .map(|j| sign * magnitude * if j % 2 == 0 { 1.0 } else { -0.5 })
                    .collect();
                assert_eq!(instance.set_real(&inputs, &values), OK);
                let status = instance.do_step(k as f64 * h, h);
                assert_eq!(
                    status,
                    OK,
                    "magnitude {magnitude}, h = {h}, step {k}: {} {:?}",
                    status_name(status),
                    instance.log_lines()
                );
                let mut r = [f64::NAN; 3];
                assert_eq!(instance.get_real(&references, &mut r), OK);
                assert!(
                    r.iter().all(|v| v.is_finite() && v.abs() < 1.0),
                    "magnitude {magnitude}, h = {h}, step {k}: {r:?}"
                );
            }
        }
    }
}
