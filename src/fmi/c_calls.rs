//! What every C function of every backend does around the call itself: check the instance
//! pointer, catch every panic (nothing unwinds into the master: a panic gives Fatal and the
//! Fatal state), check the state machine, and turn C arguments into slices and references
//! (NULL, misaligned or oversized arrays are refused).
//!
//! # Safety (all functions)
//! The caller forwards the master's arguments, and the master keeps to its standard's C API:
//! an instance pointer is NULL or one returned by the same backend's instantiation for the
//! same model and not yet freed; strings are NUL-terminated; every array argument points to
//! at least as many elements as its length argument says.

use std::any::Any;
use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::call_error::CallError;
use super::instance::{CallResult, Instance};
use super::standard::Standard;
use super::status::Status;
use super::FmuModel;

/// The instance behind `c`, if `c` is one of this model's live instances of standard `B`.
pub unsafe fn instance_ptr<M: FmuModel, B: Standard>(
    c: *mut c_void,
) -> Option<*mut Instance<M, B>> {
    let instance = c.cast::<Instance<M, B>>();
    if instance.is_null() || !instance.is_aligned() {
        return None;
    }
    // SAFETY: the caller passes an instance of this FMU (see the module's safety section);
    // the magic is the first field of the repr(C) instance, so reading it is valid for any
    // live instance, and it tells this model's instances from others and from freed ones.
    let magic = unsafe { ptr::read(instance.cast::<u64>()) };
    (magic == Instance::<M, B>::MAGIC).then_some(instance)
}

/// Runs `body` on the instance with the state machine check and panic protection. Inlined
/// into each C function, where `function` is a constant and the check folds to a bit test.
/// `None` when `c` is not a live instance (the backend answers Error, with nobody to log to).
#[inline]
pub unsafe fn with_instance<M: FmuModel, B: Standard>(
    c: *mut c_void,
    function: B::Function,
    body: impl FnOnce(&mut Instance<M, B>) -> CallResult,
) -> Status {
    // SAFETY: forwarded from the caller.
    let Some(instance) = (unsafe { instance_ptr::<M, B>(c) }) else {
        return Status::Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live instance; the master does not call into one instance concurrently
        // (FMI 2.0 §2.1.1, FMI 3.0 §2.2.1), so this is the only reference.
        let instance = unsafe { &mut *instance };
        if let Err(status) = instance.check_state(function) {
            return status;
        }
        match body(instance) {
            Ok(status) => status,
            Err(error) => instance.fail(function, &error),
        }
    }));
    outcome.unwrap_or_else(|payload| {
        let message = panic_message(payload.as_ref());
        // SAFETY: as above; the reference of the panicked closure is gone.
        let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
            (*instance).enter_fatal(function, message)
        }));
        forget_panic_payload(payload);
        Status::Fatal
    })
}

/// Frees an instance: works in every state, Error and Fatal included; NULL (or anything not a
/// live instance) is a no-op.
pub unsafe fn free_instance<M: FmuModel, B: Standard>(c: *mut c_void) {
    // SAFETY: forwarded from the caller.
    let Some(instance) = (unsafe { instance_ptr::<M, B>(c) }) else {
        return;
    };
    let freed = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live instance created by `Box::into_raw` at instantiation; after this the
        // master no longer uses `c`.
        let instance = unsafe { Box::from_raw(instance) };
        instance.log_freed();
        drop(instance);
    }));
    if let Err(payload) = freed {
        forget_panic_payload(payload);
    }
}

pub fn panic_message(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Drops a panic payload, which could itself panic while dropping.
pub fn forget_panic_payload(payload: Box<dyn Any + Send>) {
    if let Err(nested) = catch_unwind(AssertUnwindSafe(move || drop(payload))) {
        std::mem::forget(nested);
    }
}

/// An input array of `len` elements; NULL is fine only for `len == 0`.
pub unsafe fn input_array<'a, T>(
    pointer: *const T,
    len: usize,
    name: &'static str,
) -> Result<&'a [T], CallError> {
    if len == 0 {
        return Ok(&[]);
    }
    check_array(pointer, len, name)?;
    // SAFETY: non-NULL, aligned, not too long; the master guarantees `len` elements.
    Ok(unsafe { std::slice::from_raw_parts(pointer, len) })
}

/// An output array of `len` elements; NULL is fine only for `len == 0`.
pub unsafe fn output_array<'a, T>(
    pointer: *mut T,
    len: usize,
    name: &'static str,
) -> Result<&'a mut [T], CallError> {
    if len == 0 {
        return Ok(&mut []);
    }
    check_array(pointer, len, name)?;
    // SAFETY: as in `input_array`.
    Ok(unsafe { std::slice::from_raw_parts_mut(pointer, len) })
}

fn check_array<T>(pointer: *const T, len: usize, name: &'static str) -> Result<(), CallError> {
    if pointer.is_null() {
        return Err(CallError::NullArgument(name));
    }
    if !pointer.is_aligned() {
        return Err(CallError::MisalignedArgument(name));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(CallError::ArgumentTooLong { name, len });
    }
    Ok(())
}

/// A single output argument.
pub unsafe fn output<'a, T>(pointer: *mut T, name: &'static str) -> Result<&'a mut T, CallError> {
    check_array(pointer, 1, name)?;
    // SAFETY: non-NULL and aligned; the master guarantees it points to a `T`.
    Ok(unsafe { &mut *pointer })
}

pub unsafe fn optional_ref<'a, T>(pointer: *const T) -> Option<&'a T> {
    if pointer.is_null() || !pointer.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL and aligned; the master guarantees a valid `T`.
    Some(unsafe { &*pointer })
}

pub unsafe fn optional_c_str<'a>(pointer: *const c_char) -> Option<&'a CStr> {
    // SAFETY: NULL or a NUL-terminated string (module safety section).
    (!pointer.is_null()).then(|| unsafe { CStr::from_ptr(pointer) })
}
