//! Test support for the FMI runtime: a capturing logger and a thin session wrapper that
//! calls the generic C functions exactly as a master would (raw pointers, C types).
//!
//! The logger. FMI's logger is C-variadic, and defining a C-variadic function is not stable
//! Rust. The FMU always calls it as `logger(env, name, status, category, "%s", message)`, so
//! the test logger is a plain six-argument `extern "C"` function, transmuted to the variadic
//! pointer type. That is sound where the first variadic arguments travel like fixed ones:
//! x86_64 System V and Windows x64, and AArch64 Linux; not Apple's AArch64, where variadic
//! arguments go on the stack (the test files are disabled there).

#![allow(dead_code)]

pub mod toy;

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::marker::PhantomData;
use std::ptr;
use std::sync::Mutex;

use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::fmi2::types::*;
use pneumatic_platform::fmi::FmuModel;

use toy::Toy;

/// One message the FMU sent.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub format: String,
    pub message: String,
}

/// Where the test logger writes; its address is the component environment.
#[derive(Default)]
pub struct Capture {
    lines: Mutex<Vec<LogLine>>,
}

impl Capture {
    pub fn lines(&self) -> Vec<LogLine> {
        self.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    pub fn take(&self) -> Vec<LogLine> {
        self.lines
            .lock()
            .map(|mut l| std::mem::take(&mut *l))
            .unwrap_or_default()
    }

    pub fn clear(&self) {
        self.take();
    }

    /// Messages containing `text`.
    pub fn with(&self, text: &str) -> Vec<LogLine> {
        self.lines()
            .into_iter()
            .filter(|line| line.message.contains(text))
            .collect()
    }
}

fn owned(text: *const c_char) -> String {
    if text.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings.
    unsafe { CStr::from_ptr(text) }
        .to_string_lossy()
        .into_owned()
}

unsafe extern "C" fn capture_logger(
    environment: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is the address of a `Capture` the test keeps alive.
    let capture = unsafe { &*(environment as *const Capture) };
    let line = LogLine {
        instance: owned(instance),
        status,
        category: owned(category),
        format: owned(format),
        message: owned(message),
    };
    if let Ok(mut lines) = capture.lines.lock() {
        lines.push(line);
    }
}

type FixedLogger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const c_char,
);

pub fn capturing_callbacks(capture: &Capture) -> Fmi2CallbackFunctions {
    // SAFETY: see the module documentation on calling a fixed-argument function through the
    // variadic pointer type.
    let logger = unsafe { std::mem::transmute::<FixedLogger, Fmi2CallbackLogger>(capture_logger) };
    Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: capture as *const Capture as *mut c_void,
    }
}

/// The communication step of most tests.
pub const H: f64 = 0.01;

pub fn instantiate_toy(
    name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resources: *const c_char,
    callbacks: *const Fmi2CallbackFunctions,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    unsafe {
        abi::fmi2_instantiate::<Toy>(
            name, fmu_type, guid, resources, callbacks, FMI2_FALSE, logging_on,
        )
    }
}

pub fn toy_guid() -> std::ffi::CString {
    std::ffi::CString::new(model_guid::<Toy>().expect("toy description")).expect("no NUL")
}

/// x after `n` steps of the toy with constant u, k = 1, rate = 0.5: an independent
/// recomputation of the toy's Euler sum in the order the toy adds.
pub fn expected_x(u: f64, n: usize) -> f64 {
    let mut x = 0.0;
    for _ in 0..n {
        x += H * (u + 0.5);
    }
    x
}

pub const RESOURCES: &CStr = c"file:///tmp/toy/resources";

/// An instance of `M`, driven through the C functions.
pub struct Session<M: FmuModel> {
    pub c: Fmi2Component,
    pub log: Box<Capture>,
    callbacks: Box<Fmi2CallbackFunctions>,
    model: PhantomData<M>,
}

impl<M: FmuModel> Session<M> {
    pub fn new() -> Session<M> {
        Session::with_logging(false)
    }

    pub fn with_logging(logging_on: bool) -> Session<M> {
        Session::with_resources(logging_on, RESOURCES)
    }

    /// With `resources` as fmi2Instantiate's `fmuResourceLocation`.
    pub fn with_resources(logging_on: bool, resources: &CStr) -> Session<M> {
        let log = Box::<Capture>::default();
        let callbacks = Box::new(capturing_callbacks(&log));
        let guid = CString::new(model_guid::<M>().expect("description")).expect("GUID without NUL");
        // SAFETY: valid strings and callbacks that outlive the session.
        let c = unsafe {
            abi::fmi2_instantiate::<M>(
                c"toy".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        assert!(!c.is_null(), "instantiate failed: {:?}", log.lines());
        Session {
            c,
            log,
            callbacks,
            model: PhantomData,
        }
    }

    /// Instantiated → StepComplete at `start`.
    pub fn started(start: f64) -> Session<M> {
        Self::started_with_integers(start, &[])
    }

    /// As [`Session::started`], the Integer parameters `integers` (value reference, value)
    /// set in Initialization Mode.
    pub fn started_with_integers(start: f64, integers: &[(u32, i32)]) -> Session<M> {
        let session = Session::new();
        assert_eq!(session.setup(start, None), Fmi2Status::Ok);
        assert_eq!(session.enter_init(), Fmi2Status::Ok);
        for &(vr, value) in integers {
            assert_eq!(session.set_integer(vr, value), Fmi2Status::Ok, "vr {vr}");
        }
        assert_eq!(session.exit_init(), Fmi2Status::Ok);
        session
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Fmi2Status {
        let (defined, stop) = match stop {
            Some(stop) => (FMI2_TRUE, stop),
            None => (FMI2_FALSE, 0.0),
        };
        unsafe { abi::fmi2_setup_experiment::<M>(self.c, FMI2_FALSE, 0.0, start, defined, stop) }
    }

    pub fn enter_init(&self) -> Fmi2Status {
        unsafe { abi::fmi2_enter_initialization_mode::<M>(self.c) }
    }

    pub fn exit_init(&self) -> Fmi2Status {
        unsafe { abi::fmi2_exit_initialization_mode::<M>(self.c) }
    }

    pub fn terminate(&self) -> Fmi2Status {
        unsafe { abi::fmi2_terminate::<M>(self.c) }
    }

    pub fn reset(&self) -> Fmi2Status {
        unsafe { abi::fmi2_reset::<M>(self.c) }
    }

    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { abi::fmi2_do_step::<M>(self.c, t, h, FMI2_TRUE) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&CStr]) -> Fmi2Status {
        let pointers: Vec<*const c_char> = categories.iter().map(|c| c.as_ptr()).collect();
        let on = if on { FMI2_TRUE } else { FMI2_FALSE };
        unsafe { abi::fmi2_set_debug_logging::<M>(self.c, on, pointers.len(), pointers.as_ptr()) }
    }

    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { abi::fmi2_set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_real(&self, vr: u32, value: f64) -> Fmi2Status {
        self.set_reals(&[vr], &[value])
    }

    pub fn set_integers(&self, vrs: &[u32], values: &[i32]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { abi::fmi2_set_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&self, vr: u32, value: i32) -> Fmi2Status {
        self.set_integers(&[vr], &[value])
    }

    pub fn set_boolean(&self, vr: u32, value: Fmi2Boolean) -> Fmi2Status {
        unsafe { abi::fmi2_set_boolean::<M>(self.c, &vr, 1, &value) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, Fmi2Status> {
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            abi::fmi2_get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        if status == Fmi2Status::Ok {
            Ok(values)
        } else {
            Err(status)
        }
    }

    pub fn get_real(&self, vr: u32) -> Result<f64, Fmi2Status> {
        self.get_reals(&[vr]).map(|values| values[0])
    }

    pub fn get_integer(&self, vr: u32) -> Result<i32, Fmi2Status> {
        let mut value = -12345;
        let status = unsafe { abi::fmi2_get_integer::<M>(self.c, &vr, 1, &mut value) };
        if status == Fmi2Status::Ok {
            Ok(value)
        } else {
            Err(status)
        }
    }

    pub fn get_boolean(&self, vr: u32) -> Result<Fmi2Boolean, Fmi2Status> {
        let mut value = -12345;
        let status = unsafe { abi::fmi2_get_boolean::<M>(self.c, &vr, 1, &mut value) };
        if status == Fmi2Status::Ok {
            Ok(value)
        } else {
            Err(status)
        }
    }

    pub fn last_successful_time(&self) -> Result<f64, Fmi2Status> {
        let mut value = f64::NAN;
        let status = unsafe {
            abi::fmi2_get_real_status::<M>(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut value)
        };
        if status == Fmi2Status::Ok {
            Ok(value)
        } else {
            Err(status)
        }
    }

    pub fn terminated_status(&self) -> Result<Fmi2Boolean, Fmi2Status> {
        let mut value = -1;
        let status =
            unsafe { abi::fmi2_get_boolean_status::<M>(self.c, FMI2_TERMINATED, &mut value) };
        if status == Fmi2Status::Ok {
            Ok(value)
        } else {
            Err(status)
        }
    }

    pub fn get_state(&self) -> Fmi2FmuState {
        let mut state: Fmi2FmuState = ptr::null_mut();
        let status = unsafe { abi::fmi2_get_fmu_state::<M>(self.c, &mut state) };
        assert_eq!(status, Fmi2Status::Ok, "{:?}", self.log.lines());
        assert!(!state.is_null());
        state
    }

    pub fn set_state(&self, state: Fmi2FmuState) -> Fmi2Status {
        unsafe { abi::fmi2_set_fmu_state::<M>(self.c, state) }
    }

    pub fn free_state(&self, state: &mut Fmi2FmuState) -> Fmi2Status {
        unsafe { abi::fmi2_free_fmu_state::<M>(self.c, state) }
    }

    pub fn serialize(&self, state: Fmi2FmuState) -> Vec<u8> {
        let mut size = 0usize;
        let status = unsafe { abi::fmi2_serialized_fmu_state_size::<M>(self.c, state, &mut size) };
        assert_eq!(status, Fmi2Status::Ok, "{:?}", self.log.lines());
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            abi::fmi2_serialize_fmu_state::<M>(
                self.c,
                state,
                bytes.as_mut_ptr().cast(),
                bytes.len(),
            )
        };
        assert_eq!(status, Fmi2Status::Ok, "{:?}", self.log.lines());
        bytes
    }

    pub fn deserialize_into(&self, bytes: &[u8], state: &mut Fmi2FmuState) -> Fmi2Status {
        unsafe {
            abi::fmi2_de_serialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), state)
        }
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Fmi2FmuState, Fmi2Status> {
        let mut state: Fmi2FmuState = ptr::null_mut();
        match self.deserialize_into(bytes, &mut state) {
            Fmi2Status::Ok => Ok(state),
            status => {
                assert!(
                    state.is_null(),
                    "a refused deserialization wrote the state pointer"
                );
                Err(status)
            }
        }
    }

    pub fn cancel_step(&self) -> Fmi2Status {
        unsafe { abi::fmi2_cancel_step::<M>(self.c) }
    }

    /// The state machine state, as the FMU reports it in its "illegal call sequence" message
    /// for fmi2CancelStep (which is never allowed). Leaves the log as it was.
    pub fn state_name(&self) -> String {
        let before = self.log.lines();
        assert_eq!(self.cancel_step(), Fmi2Status::Error);
        let lines = self.log.lines();
        let line = lines.last().expect("fmi2CancelStep logs");
        let name = line
            .message
            .strip_prefix("fmi2CancelStep: illegal call sequence (state ")
            .and_then(|rest| rest.split(')').next())
            .unwrap_or_else(|| panic!("unexpected message {:?}", line.message))
            .to_owned();
        self.log.clear();
        if let Ok(mut all) = self.log.lines.lock() {
            *all = before;
        }
        name
    }

    pub fn free(mut self) {
        unsafe { abi::fmi2_free_instance::<M>(self.c) };
        self.c = ptr::null_mut();
    }
}

impl<M: FmuModel> Drop for Session<M> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { abi::fmi2_free_instance::<M>(self.c) };
        }
        let _ = &self.callbacks;
    }
}
