//! Test support for the FMI 3.0 functions, in process: a capturing `fmi3LogMessageCallback`
//! and a session that calls the generic C functions of [`pneumatic_platform::fmi::fmi3::abi`]
//! exactly as a master would (raw pointers, C types, `nValues`). Reusable by every FMI 3.0
//! test (state table, bad arguments, random sequences, threads, allocations): the raw handle
//! [`Session::instance`] is public, and [`Session::call`] runs any function on it.
//!
//! Unlike FMI 2.0's, FMI 3.0's logger is not variadic, so the capture is an ordinary
//! `extern "C"` function on every platform.

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::marker::PhantomData;
use std::ptr;
use std::sync::Mutex;

use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::FmuModel;

/// One message the FMU sent.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    pub status: Fmi3Status,
    pub category: String,
    pub message: String,
}

/// Where the test callback writes; its address is the instance environment.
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

    /// The environment pointer that makes the FMU log into this capture.
    pub fn environment(&self) -> Fmi3InstanceEnvironment {
        self as *const Capture as *mut c_void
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

/// The `fmi3LogMessageCallback` of the tests.
pub unsafe extern "C" fn capture_log_message(
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    // SAFETY: the environment is the address of a `Capture` the test keeps alive.
    let capture = unsafe { &*(environment as *const Capture) };
    let line = LogLine {
        status,
        category: owned(category),
        message: owned(message),
    };
    if let Ok(mut lines) = capture.lines.lock() {
        lines.push(line);
    }
}

/// The instantiation token `M`'s FMI 3.0 FMU expects.
pub fn token<M: FmuModel>() -> CString {
    CString::new(abi::instantiation_token::<M>().expect("description")).expect("no NUL")
}

pub fn fmi3_bool(value: bool) -> Fmi3Boolean {
    if value {
        FMI3_TRUE
    } else {
        FMI3_FALSE
    }
}

/// fmi3InstantiateCoSimulation of `M` with the test callback, no resources.
pub fn instantiate<M: FmuModel>(
    name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    capture: &Capture,
    logging_on: bool,
    event_mode_used: bool,
) -> Fmi3Instance {
    // SAFETY: valid or NULL strings; the capture outlives the instance (the caller's duty).
    unsafe {
        abi::fmi3InstantiateCoSimulation::<M>(
            name,
            token,
            resource_path,
            FMI3_FALSE,
            fmi3_bool(logging_on),
            fmi3_bool(event_mode_used),
            FMI3_FALSE,
            ptr::null(),
            0,
            capture.environment(),
            Some(capture_log_message),
            None,
        )
    }
}

/// What fmi3DoStep reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub status: Fmi3Status,
    pub event_handling_needed: Fmi3Boolean,
    pub terminate_simulation: Fmi3Boolean,
    pub early_return: Fmi3Boolean,
    pub last_successful_time: f64,
}

/// An instance of `M`, driven through the FMI 3.0 C functions; freed on drop.
pub struct Session<M: FmuModel> {
    pub instance: Fmi3Instance,
    pub log: Box<Capture>,
    model: PhantomData<M>,
}

impl<M: FmuModel> Session<M> {
    pub fn new() -> Session<M> {
        Session::with(false, false)
    }

    pub fn with(logging_on: bool, event_mode_used: bool) -> Session<M> {
        Session::with_resources(logging_on, event_mode_used, None)
    }

    /// With `resource_path` (None: NULL) as fmi3InstantiateCoSimulation's `resourcePath`.
    pub fn with_resources(
        logging_on: bool,
        event_mode_used: bool,
        resource_path: Option<&CStr>,
    ) -> Session<M> {
        let log = Box::<Capture>::default();
        let token = token::<M>();
        let instance = instantiate::<M>(
            c"test".as_ptr(),
            token.as_ptr(),
            resource_path.map_or(ptr::null(), CStr::as_ptr),
            &log,
            logging_on,
            event_mode_used,
        );
        assert!(!instance.is_null(), "instantiate failed: {:?}", log.lines());
        Session {
            instance,
            log,
            model: PhantomData,
        }
    }

    /// Instantiated → Step Mode at `start`.
    pub fn started(start: f64) -> Session<M> {
        let session = Session::new();
        assert_eq!(session.enter_init(start, None), Fmi3Status::Ok);
        assert_eq!(session.exit_init(), Fmi3Status::Ok);
        session
    }

    /// Runs `f` on the raw instance handle (for functions the session has no method for).
    pub fn call<R>(&self, f: impl FnOnce(Fmi3Instance) -> R) -> R {
        f(self.instance)
    }

    pub fn enter_init(&self, start: f64, stop: Option<f64>) -> Fmi3Status {
        unsafe {
            abi::fmi3EnterInitializationMode::<M>(
                self.instance,
                FMI3_FALSE,
                0.0,
                start,
                fmi3_bool(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_init(&self) -> Fmi3Status {
        unsafe { abi::fmi3ExitInitializationMode::<M>(self.instance) }
    }

    pub fn terminate(&self) -> Fmi3Status {
        unsafe { abi::fmi3Terminate::<M>(self.instance) }
    }

    pub fn reset(&self) -> Fmi3Status {
        unsafe { abi::fmi3Reset::<M>(self.instance) }
    }

    pub fn step(&self, t: f64, h: f64) -> Step {
        // Garbage in every output, so a test sees what the FMU wrote.
        let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let status = unsafe {
            abi::fmi3DoStep::<M>(
                self.instance,
                t,
                h,
                FMI3_FALSE,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        Step {
            status,
            event_handling_needed: event,
            terminate_simulation: terminate,
            early_return: early,
            last_successful_time: last,
        }
    }

    pub fn get_f64(&self, vrs: &[u32], n_values: usize) -> (Fmi3Status, Vec<f64>) {
        let mut values = vec![f64::NAN; n_values];
        let status = unsafe {
            abi::fmi3GetFloat64::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        (status, values)
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Fmi3Status {
        unsafe {
            abi::fmi3SetFloat64::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_i32(&self, vrs: &[u32], n_values: usize) -> (Fmi3Status, Vec<i32>) {
        let mut values = vec![i32::MIN; n_values];
        let status = unsafe {
            abi::fmi3GetInt32::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        (status, values)
    }

    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Fmi3Status {
        unsafe {
            abi::fmi3SetInt32::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_i64(&self, vrs: &[u32], n_values: usize) -> (Fmi3Status, Vec<i64>) {
        let mut values = vec![i64::MIN; n_values];
        let status = unsafe {
            abi::fmi3GetInt64::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        (status, values)
    }

    pub fn set_i64(&self, vrs: &[u32], values: &[i64]) -> Fmi3Status {
        unsafe {
            abi::fmi3SetInt64::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_bool(&self, vrs: &[u32], n_values: usize) -> (Fmi3Status, Vec<Fmi3Boolean>) {
        let mut values = vec![7u8; n_values];
        let status = unsafe {
            abi::fmi3GetBoolean::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        (status, values)
    }

    pub fn set_bool(&self, vrs: &[u32], values: &[Fmi3Boolean]) -> Fmi3Status {
        unsafe {
            abi::fmi3SetBoolean::<M>(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// A new FMU state of the current state.
    pub fn get_state(&self) -> Fmi3FmuState {
        let mut state: Fmi3FmuState = ptr::null_mut();
        let status = unsafe { abi::fmi3GetFMUState::<M>(self.instance, &mut state) };
        assert_eq!(status, Fmi3Status::Ok, "{:?}", self.log.lines());
        assert!(!state.is_null());
        state
    }

    pub fn set_state(&self, state: Fmi3FmuState) -> Fmi3Status {
        unsafe { abi::fmi3SetFMUState::<M>(self.instance, state) }
    }

    pub fn free_state(&self, state: &mut Fmi3FmuState) -> Fmi3Status {
        unsafe { abi::fmi3FreeFMUState::<M>(self.instance, state) }
    }

    pub fn serialize(&self, state: Fmi3FmuState) -> Vec<u8> {
        let mut size = 0usize;
        let status =
            unsafe { abi::fmi3SerializedFMUStateSize::<M>(self.instance, state, &mut size) };
        assert_eq!(status, Fmi3Status::Ok, "{:?}", self.log.lines());
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            abi::fmi3SerializeFMUState::<M>(self.instance, state, bytes.as_mut_ptr(), bytes.len())
        };
        assert_eq!(status, Fmi3Status::Ok, "{:?}", self.log.lines());
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Fmi3FmuState, Fmi3Status> {
        let mut state: Fmi3FmuState = ptr::null_mut();
        let status = unsafe {
            abi::fmi3DeserializeFMUState::<M>(
                self.instance,
                bytes.as_ptr(),
                bytes.len(),
                &mut state,
            )
        };
        if status == Fmi3Status::Ok {
            Ok(state)
        } else {
            assert!(
                state.is_null(),
                "a refused state must leave *FMUState alone"
            );
            Err(status)
        }
    }
}

impl<M: FmuModel> Drop for Session<M> {
    fn drop(&mut self) {
        unsafe { abi::fmi3FreeInstance::<M>(self.instance) };
    }
}

pub mod arrays;
#[path = "../fmi2_support/toy.rs"]
pub mod toy;
