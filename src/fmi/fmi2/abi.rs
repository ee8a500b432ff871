//! The FMI 2.0 Co-Simulation C functions, generic over the model. [`crate::export_fmi2!`]
//! exports them under their C names for one model.
//!
//! Each function checks its instance pointer, catches every panic (nothing unwinds into the
//! master: a panic gives fmi2Fatal and the Fatal state), checks the state machine, turns the
//! C arguments into slices and references (NULL, misaligned or oversized arrays are refused),
//! and hands over to the instance, which gives every call its meaning.
//!
//! # Safety (all functions)
//! The master must keep to the FMI 2.0 C API: `c` is NULL or a component returned by
//! [`fmi2_instantiate`] for the same model and not yet freed; strings are NUL-terminated;
//! every array argument points to at least as many elements as its length argument says.
//! Within that, no argument value (NULL pointers, unknown value references, NaN, wrong
//! states, foreign FMU states, damaged serialized bytes) can make a function misbehave.

use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::functions::{Fmi2, Fmi2Function as F};
use super::model_description::model_guid;
use super::resource_location::{resource_directory, ResourceLocationProblem};
use super::types::*;
use crate::fmi::c_calls::{
    self, forget_panic_payload, input_array, optional_c_str, optional_ref, output, output_array,
    panic_message,
};
use crate::fmi::call_error::CallError;
use crate::fmi::instance::{CallResult, Instance};
use crate::fmi::logging::{LogCategory, LogSink, Logger};
use crate::fmi::status::Status;
use crate::fmi::FmuModel;

/// Runs `body` on the instance behind `c` ([`c_calls::with_instance`]), as an fmi2Status.
#[inline]
unsafe fn with_instance<M: FmuModel>(
    c: Fmi2Component,
    function: F,
    body: impl FnOnce(&mut Instance<M, Fmi2>) -> CallResult,
) -> Fmi2Status {
    // SAFETY: forwarded from the caller.
    Fmi2Status::from(unsafe { c_calls::with_instance::<M, Fmi2>(c, function, body) })
}

impl From<Status> for Fmi2Status {
    #[inline]
    fn from(status: Status) -> Fmi2Status {
        match status {
            Status::Ok => Fmi2Status::Ok,
            Status::Warning => Fmi2Status::Warning,
            Status::Discard => Fmi2Status::Discard,
            Status::Error => Fmi2Status::Error,
            Status::Fatal => Fmi2Status::Fatal,
        }
    }
}

/// The master's `fmi2CallbackLogger` and its environment pointer, copied from
/// fmi2CallbackFunctions.
struct Fmi2Sink {
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
}

// SAFETY: the environment pointer is the master's opaque value; the FMU never dereferences it,
// it only hands it back to the master's own logger.
unsafe impl Send for Fmi2Sink {}

impl LogSink for Fmi2Sink {
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the callback is the master's logger (FMI 2.0 fmi2CallbackLogger); every
        // pointer passed is a valid NUL-terminated string that outlives the call, and the
        // format "%s" consumes exactly the one variadic argument, a C string.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                Fmi2Status::from(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The logger of an instance given `callbacks` (NULL or without a logger: one that sends
/// nothing).
fn fmi2_logger(
    callbacks: Option<&Fmi2CallbackFunctions>,
    instance_name: std::ffi::CString,
    logging_on: bool,
) -> Logger {
    let sink = callbacks.and_then(|functions| {
        functions.logger.map(|callback| {
            Box::new(Fmi2Sink {
                callback,
                environment: functions.component_environment,
            }) as Box<dyn LogSink>
        })
    });
    Logger::new(sink, instance_name, logging_on)
}

fn boolean(value: Fmi2Boolean) -> bool {
    value != FMI2_FALSE
}

// ----- functions without an instance ---------------------------------------------------

/// fmi2GetTypesPlatform: `"default"`.
pub extern "C" fn fmi2_get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

/// fmi2GetVersion: `"2.0"`.
pub extern "C" fn fmi2_get_version() -> *const c_char {
    FMI_VERSION.as_ptr()
}

/// fmi2Instantiate. Returns NULL (after logging why, if there is a logger) for a missing
/// instance name, Model Exchange, a missing or wrong GUID. `callbacks` or its logger may be
/// NULL: the instance then never logs. A resource location that is not a usable `file`
/// URI is only worth a warning: only MotionCueing's preview needs resources, and it says so
/// when it initializes.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_instantiate<M: FmuModel>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    callbacks: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let created = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master passes NULL or valid NUL-terminated strings and callbacks.
        unsafe {
            instantiate::<M>(
                instance_name,
                fmu_type,
                fmu_guid,
                fmu_resource_location,
                callbacks,
                boolean(logging_on),
            )
        }
    }));
    created.unwrap_or_else(|payload| {
        forget_panic_payload(payload);
        ptr::null_mut()
    })
}

unsafe fn instantiate<M: FmuModel>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    callbacks: *const Fmi2CallbackFunctions,
    logging_on: bool,
) -> Fmi2Component {
    // SAFETY: the master passes NULL or valid pointers (module safety section).
    let callbacks = unsafe { optional_ref(callbacks) }.copied();
    let name = unsafe { optional_c_str(instance_name) };
    let logger = fmi2_logger(
        callbacks.as_ref(),
        name.map_or_else(|| c"?".to_owned(), CStr::to_owned),
        logging_on,
    );
    if name.is_none_or(|name| name.is_empty()) {
        logger.error(format_args!(
            "fmi2Instantiate: instanceName is NULL or empty"
        ));
        return ptr::null_mut();
    }
    if fmu_type != FMI2_CO_SIMULATION {
        if fmu_type == FMI2_MODEL_EXCHANGE {
            logger.error(format_args!(
                "fmi2Instantiate: this FMU supports Co-Simulation only, not Model Exchange"
            ));
        } else {
            logger.error(format_args!(
                "fmi2Instantiate: fmuType = {fmu_type} is not an fmi2Type"
            ));
        }
        return ptr::null_mut();
    }
    let Some(guid) = (unsafe { optional_c_str(fmu_guid) }) else {
        logger.error(format_args!("fmi2Instantiate: fmuGUID is NULL"));
        return ptr::null_mut();
    };
    let expected = match model_guid::<M>() {
        Ok(expected) => expected,
        Err(e) => {
            logger.error(format_args!(
                "fmi2Instantiate: the model's own description is invalid: {e}"
            ));
            return ptr::null_mut();
        }
    };
    if guid.to_bytes() != expected.as_bytes() {
        logger.error(format_args!(
            "fmi2Instantiate: wrong GUID: expected {expected}, got {}",
            guid.to_string_lossy()
        ));
        return ptr::null_mut();
    }
    let location = unsafe { optional_c_str(fmu_resource_location) };
    let resources = location
        .ok_or(ResourceLocationProblem::Missing)
        .and_then(|uri| uri.to_str().map_err(|_| ResourceLocationProblem::NotUtf8))
        .and_then(resource_directory);
    let resources = match resources {
        Ok(directory) => Some(directory),
        Err(problem) => {
            logger.warning(format_args!(
                "fmi2Instantiate: {problem}; continuing without resources (only MotionCueing's \
                 preview reads them)"
            ));
            None
        }
    };
    let created = catch_unwind(AssertUnwindSafe(|| {
        Box::new(Instance::<M, Fmi2>::new(logger, resources, ()))
    }));
    match created {
        Ok(instance) => {
            instance.log_instantiated(logging_on);
            Box::into_raw(instance).cast()
        }
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let logger = fmi2_logger(
                callbacks.as_ref(),
                name.map(CStr::to_owned).unwrap_or_default(),
                logging_on,
            );
            logger.fatal(format_args!(
                "fmi2Instantiate: internal error while creating the model (panic: {message})"
            ));
            forget_panic_payload(payload);
            ptr::null_mut()
        }
    }
}

/// fmi2FreeInstance: works in every state, Error and Fatal included; NULL is a no-op. Frees
/// the FMU states of the instance that the master did not free.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_free_instance<M: FmuModel>(c: Fmi2Component) {
    // SAFETY: forwarded from the caller.
    unsafe { c_calls::free_instance::<M, Fmi2>(c) }
}

// ----- common functions ------------------------------------------------------------------

/// fmi2SetDebugLogging. Unknown category names are refused (nothing changes).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_debug_logging<M: FmuModel>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SetDebugLogging, |instance| {
            let names = input_array(categories, n_categories, "categories")?;
            // Sized by the categories there are, not by `nCategories`: a garbage count with
            // an unknown first name must give fmi2Error, not a failed allocation (an abort).
            let mut chosen = Vec::with_capacity(LogCategory::ALL.len());
            for &name in names {
                let name = optional_c_str(name).ok_or(CallError::NullArgument("categories[i]"))?;
                let category = LogCategory::from_name(name.to_bytes()).ok_or_else(|| {
                    CallError::UnknownLogCategory(name.to_string_lossy().into_owned())
                })?;
                if !chosen.contains(&category) {
                    chosen.push(category);
                }
            }
            instance.set_debug_logging(boolean(logging_on), &chosen)
        })
    }
}

/// fmi2SetupExperiment. The tolerance is ignored (the models step on fixed sample times); a
/// defined stop time makes fmi2DoStep refuse steps ending after it.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_setup_experiment<M: FmuModel>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SetupExperiment, |instance| {
            instance.setup_experiment(
                boolean(tolerance_defined).then_some(tolerance),
                start_time,
                boolean(stop_time_defined).then_some(stop_time),
            )
        })
    }
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_enter_initialization_mode<M: FmuModel>(
    c: Fmi2Component,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            F::EnterInitializationMode,
            Instance::enter_initialization_mode,
        )
    }
}

/// fmi2ExitInitializationMode: initializes the model; its failure gives fmi2Error and the
/// Error state.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_exit_initialization_mode<M: FmuModel>(
    c: Fmi2Component,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            F::ExitInitializationMode,
            Instance::exit_initialization_mode,
        )
    }
}

/// fmi2Terminate.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_terminate<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance::<M>(c, F::Terminate, Instance::terminate) }
}

/// fmi2Reset: back to Instantiated with default parameters.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_reset<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe { with_instance::<M>(c, F::Reset, Instance::reset) }
}

// ----- getting and setting values --------------------------------------------------------

unsafe fn get<M: FmuModel, T: crate::fmi::variable_access::ScalarType>(
    c: Fmi2Component,
    function: F,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T::C,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, function, |instance| {
            let vrs = input_array(vr, nvr, "vr")?;
            let values = output_array(value, nvr, "value")?;
            instance.get_values::<T>(function.name(), vrs, values)
        })
    }
}

unsafe fn set<M: FmuModel, T: crate::fmi::variable_access::ScalarType>(
    c: Fmi2Component,
    function: F,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T::C,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, function, |instance| {
            let vrs = input_array(vr, nvr, "vr")?;
            let values = input_array(value, nvr, "value")?;
            instance.set_values::<T>(function.name(), vrs, values)
        })
    }
}

/// fmi2GetReal.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe { get::<M, f64>(c, F::GetReal, vr, nvr, value) }
}

/// fmi2GetInteger (Integer and Enumeration variables).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    unsafe { get::<M, i32>(c, F::GetInteger, vr, nvr, value) }
}

/// fmi2GetBoolean.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe { get::<M, bool>(c, F::GetBoolean, vr, nvr, value) }
}

/// fmi2GetString: there are no String variables, so only `nvr == 0` succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetString, |instance| {
            let vrs = input_array(vr, nvr, "vr")?;
            output_array(value, nvr, "value")?;
            instance.string_values(F::GetString, vrs)
        })
    }
}

/// fmi2SetReal.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe { set::<M, f64>(c, F::SetReal, vr, nvr, value) }
}

/// fmi2SetInteger (Integer and Enumeration variables).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    unsafe { set::<M, i32>(c, F::SetInteger, vr, nvr, value) }
}

/// fmi2SetBoolean.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe { set::<M, bool>(c, F::SetBoolean, vr, nvr, value) }
}

/// fmi2SetString: there are no String variables, so only `nvr == 0` succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SetString, |instance| {
            let vrs = input_array(vr, nvr, "vr")?;
            input_array(value, nvr, "value")?;
            instance.string_values(F::SetString, vrs)
        })
    }
}

// ----- FMU states ------------------------------------------------------------------------

/// fmi2GetFMUstate.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetFmuState, |instance| {
            instance.get_fmu_state(output(fmu_state, "FMUstate")?)
        })
    }
}

/// fmi2SetFMUstate: only states this instance created are accepted.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SetFmuState, |instance| {
            instance.set_fmu_state(fmu_state)
        })
    }
}

/// fmi2FreeFMUstate: sets `*FMUstate` to NULL; NULL is a no-op.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_free_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::FreeFmuState, |instance| {
            let slot = if fmu_state.is_null() {
                None
            } else {
                Some(output(fmu_state, "FMUstate")?)
            };
            instance.free_fmu_state(slot)
        })
    }
}

/// fmi2SerializedFMUstateSize: the exact size fmi2SerializeFMUstate writes.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_serialized_fmu_state_size<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SerializedFmuStateSize, |instance| {
            instance.serialized_fmu_state_size(fmu_state, output(size, "size")?)
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    serialized_state: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SerializeFmuState, |instance| {
            let bytes = output_array(serialized_state.cast::<u8>(), size, "serializedState")?;
            instance.serialize_fmu_state(fmu_state, bytes)
        })
    }
}

/// fmi2DeSerializeFMUstate: damaged, truncated or foreign bytes are refused with the reason
/// and leave `*FMUstate` untouched.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_de_serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    serialized_state: *const Fmi2Byte,
    size: usize,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::DeSerializeFmuState, |instance| {
            let bytes = input_array(serialized_state.cast::<u8>(), size, "serializedState")?;
            instance.deserialize_fmu_state(bytes, output(fmu_state, "FMUstate")?)
        })
    }
}

// ----- capabilities the FMUs do not provide -------------------------------------------

/// fmi2GetDirectionalDerivative: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_directional_derivative<M: FmuModel>(
    c: Fmi2Component,
    _v_unknown_ref: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetDirectionalDerivative, |instance| {
            instance.not_provided(
                F::GetDirectionalDerivative,
                "providesDirectionalDerivative=\"false\"",
            )
        })
    }
}

/// fmi2SetRealInputDerivatives: not provided (`canInterpolateInputs="false"`).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_set_real_input_derivatives<M: FmuModel>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::SetRealInputDerivatives, |instance| {
            instance.not_provided(F::SetRealInputDerivatives, "canInterpolateInputs=\"false\"")
        })
    }
}

/// fmi2GetRealOutputDerivatives: not provided (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_real_output_derivatives<M: FmuModel>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetRealOutputDerivatives, |instance| {
            instance.not_provided(
                F::GetRealOutputDerivatives,
                "maxOutputDerivativeOrder=\"0\"",
            )
        })
    }
}

// ----- stepping --------------------------------------------------------------------------

/// fmi2DoStep. `noSetFMUStatePriorToCurrentPoint` is not needed: states are full copies.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_do_step<M: FmuModel>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::DoStep, |instance| {
            instance.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// fmi2CancelStep: never allowed, steps run synchronously (`canRunAsynchronuously="false"`).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_cancel_step<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // The state machine check refuses every call; the body is never reached.
    unsafe {
        with_instance::<M>(c, F::CancelStep, |instance| {
            instance.not_provided(F::CancelStep, "canRunAsynchronuously=\"false\"")
        })
    }
}

/// fmi2GetStatus: fmi2DoStepStatus is defined only for asynchronous steps, so fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_status<M: FmuModel>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetStatus, |instance| {
            output(value, "value")?;
            instance.get_status(kind)
        })
    }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime is the end of the last completed step (after
/// fmi2Discard: the start of the discarded one).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_real_status<M: FmuModel>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetRealStatus, |instance| {
            instance.get_real_status(kind, output(value, "value")?)
        })
    }
}

/// fmi2GetIntegerStatus: FMI 2.0 defines no Integer status.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_integer_status<M: FmuModel>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetIntegerStatus, |instance| {
            output(value, "value")?;
            instance.get_integer_status(kind)
        })
    }
}

/// fmi2GetBooleanStatus: fmi2Terminated is always false.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_boolean_status<M: FmuModel>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetBooleanStatus, |instance| {
            instance.get_boolean_status(kind, output(value, "value")?)
        })
    }
}

/// fmi2GetStringStatus: fmi2PendingStatus is defined only for asynchronous steps, so
/// fmi2Discard.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi2_get_string_status<M: FmuModel>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, F::GetStringStatus, |instance| {
            output(value, "value")?;
            instance.get_string_status(kind)
        })
    }
}
