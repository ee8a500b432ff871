//! The C types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), with
//! the "default" platform's layout.
//!
//! Enumerations that the *master* passes in (`fmi2Type`, `fmi2StatusKind`) are plain `c_int`s
//! here: a C caller may pass any integer, and a Rust enum holding an undeclared value would be
//! undefined behaviour. `Fmi2Status` is a Rust enum because the FMU only ever produces it.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the opaque instance handle returned by fmi2Instantiate.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the master's pointer, handed back to its logger untouched.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque FMU state handle (fmi2GetFMUstate).
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`: an `int` at the ABI, [`FMI2_TRUE`] or [`FMI2_FALSE`].
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Type` value for Model Exchange (not supported by these FMUs).
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` value for Co-Simulation.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

/// `fmi2Status`, the result of every FMI function.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Fmi2Status {
    /// The name the standard uses, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Fmi2Status::Ok => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2CallbackLogger`. C-variadic: the FMU always calls it with the format `"%s"` and the
/// finished message as the only variadic argument, so no user text is ever read as a format.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory` (not used: the FMU allocates with Rust's allocator).
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory` (not used, see above).
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished` (only for asynchronous steps, which these FMUs do not run).
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status);

/// `fmi2CallbackFunctions`. Every function pointer may be NULL (`None`): the FMU then simply
/// does not log.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// What fmi2GetTypesPlatform returns.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// What fmi2GetVersion returns.
pub const FMI_VERSION: &std::ffi::CStr = c"2.0";

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{align_of, offset_of, size_of};

    #[test]
    fn status_is_a_c_int_with_the_header_values() {
        assert_eq!(size_of::<Fmi2Status>(), size_of::<c_int>());
        let values = [
            Fmi2Status::Ok,
            Fmi2Status::Warning,
            Fmi2Status::Discard,
            Fmi2Status::Error,
            Fmi2Status::Fatal,
            Fmi2Status::Pending,
        ];
        for (expected, status) in values.into_iter().enumerate() {
            assert_eq!(status as c_int, expected as c_int);
        }
    }

    #[test]
    fn callback_struct_has_the_c_layout() {
        // Five pointer-sized members in header order, as fmpy's ctypes Structure declares them.
        let p = size_of::<*const c_void>();
        assert_eq!(size_of::<Fmi2CallbackFunctions>(), 5 * p);
        assert_eq!(
            align_of::<Fmi2CallbackFunctions>(),
            align_of::<*const c_void>()
        );
        assert_eq!(offset_of!(Fmi2CallbackFunctions, logger), 0);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, allocate_memory), p);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, free_memory), 2 * p);
        assert_eq!(offset_of!(Fmi2CallbackFunctions, step_finished), 3 * p);
        assert_eq!(
            offset_of!(Fmi2CallbackFunctions, component_environment),
            4 * p
        );
    }
}
