//! The C types of the FMI 3.0 headers (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`,
//! third_party/fmi3/headers).
//!
//! `fmi3Boolean` is C's `bool`, one byte. Where the *master* passes one in, it is a `u8` here
//! ([`Fmi3Boolean`]): a C caller may pass any byte, and a Rust `bool` holding 2 would be
//! undefined behaviour; any non-zero byte reads as true, and the FMU only ever writes 0 or 1.
//! Enumerations the master passes in are plain integers for the same reason; `Fmi3Status` is
//! a Rust enum because the FMU only ever produces it.

use std::ffi::{c_char, c_int, c_void, CStr};

use crate::fmi::status::Status;

/// `fmi3Instance`: the opaque instance handle returned by fmi3InstantiateCoSimulation.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the master's pointer, handed back to its callbacks untouched.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque FMU state handle (fmi3GetFMUState).
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
pub type Fmi3Float32 = f32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int8 = i8;
pub type Fmi3UInt8 = u8;
pub type Fmi3Int16 = i16;
pub type Fmi3UInt16 = u16;
pub type Fmi3Int32 = i32;
pub type Fmi3UInt32 = u32;
pub type Fmi3Int64 = i64;
pub type Fmi3UInt64 = u64;
/// `fmi3Boolean` (C `bool`), read as a byte: see the module documentation.
pub type Fmi3Boolean = u8;
/// `fmi3Char`.
pub type Fmi3Char = c_char;
/// `fmi3String`.
pub type Fmi3String = *const Fmi3Char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`.
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Clock` (C `bool`), read as a byte like [`Fmi3Boolean`].
pub type Fmi3Clock = u8;
/// `fmi3DependencyKind`, a C enum: an `int` at the ABI.
pub type Fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier`, a C enum: an `int` at the ABI.
pub type Fmi3IntervalQualifier = c_int;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// `fmi3Status`, the result of every FMI 3.0 function.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Fmi3Status {
    /// The name the standard uses, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Fmi3Status::Ok => "fmi3OK",
            Fmi3Status::Warning => "fmi3Warning",
            Fmi3Status::Discard => "fmi3Discard",
            Fmi3Status::Error => "fmi3Error",
            Fmi3Status::Fatal => "fmi3Fatal",
        }
    }
}

impl From<Status> for Fmi3Status {
    #[inline]
    fn from(status: Status) -> Fmi3Status {
        match status {
            Status::Ok => Fmi3Status::Ok,
            Status::Warning => Fmi3Status::Warning,
            Status::Discard => Fmi3Status::Discard,
            Status::Error => Fmi3Status::Error,
            Status::Fatal => Fmi3Status::Fatal,
        }
    }
}

/// `fmi3LogMessageCallback`: not variadic, the message is finished text.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Status,
    Fmi3String, // category
    Fmi3String, // message
);
/// `fmi3IntermediateUpdateCallback` (never called: no intermediate updates, no early return).
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
);
/// `fmi3ClockUpdateCallback` (Scheduled Execution, not supported).
pub type Fmi3ClockUpdateCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment);
/// `fmi3LockPreemptionCallback` (Scheduled Execution, not supported).
pub type Fmi3LockPreemptionCallback = unsafe extern "C" fn();
/// `fmi3UnlockPreemptionCallback` (Scheduled Execution, not supported).
pub type Fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

/// What fmi3GetVersion returns.
pub const FMI_VERSION: &CStr = c"3.0";

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::size_of;

    #[test]
    fn status_is_a_c_int_with_the_header_values() {
        assert_eq!(size_of::<Fmi3Status>(), size_of::<c_int>());
        let values = [
            Fmi3Status::Ok,
            Fmi3Status::Warning,
            Fmi3Status::Discard,
            Fmi3Status::Error,
            Fmi3Status::Fatal,
        ];
        for (expected, status) in values.into_iter().enumerate() {
            assert_eq!(status as c_int, expected as c_int);
        }
    }

    #[test]
    fn booleans_and_clocks_are_one_byte_as_c_bool() {
        assert_eq!(size_of::<Fmi3Boolean>(), size_of::<bool>());
        assert_eq!(size_of::<Fmi3Clock>(), 1);
    }
}
