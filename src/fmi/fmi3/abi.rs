//! The FMI 3.0 C functions, all 75 of `fmi3Functions.h`, generic over the model and named as
//! in C. [`crate::export_fmi3!`] exports them under those names for one model.
//!
//! Each function checks its instance pointer, catches every panic (nothing unwinds into the
//! master: a panic gives fmi3Fatal and the Fatal state), checks the state table
//! ([`super::functions`]), turns the C arguments into slices and references (NULL, misaligned
//! or oversized arrays are refused), and hands over to the instance, which gives every call
//! its meaning. The functions that do not apply to these Co-Simulation FMUs (Model Exchange,
//! Scheduled Execution, clocks, derivatives, configuration) return fmi3Error and log why.
//!
//! # Safety (all functions)
//! The master must keep to the FMI 3.0 C API: `instance` is NULL or an instance returned by
//! [`fmi3InstantiateCoSimulation`] for the same model and not yet freed; strings are
//! NUL-terminated; every array argument points to at least as many elements as its length
//! argument says. Within that, no argument value (NULL pointers, unknown value references,
//! wrong counts, NaN, wrong states, foreign FMU states, damaged serialized bytes) can make a
//! function misbehave.
#![allow(non_snake_case)]

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::ptr;

use super::functions::{Fmi3, Fmi3Function as F};
use super::model_description;
use super::modes::StepReport;
use super::types::*;
use super::values::{boolean, Fmi3Data, Fmi3Type};
use crate::fmi::c_calls::{
    self, forget_panic_payload, input_array, optional_c_str, output, output_array, panic_message,
};
use crate::fmi::call_error::{CallError, ScalarValue};
use crate::fmi::instance::{CallResult, Instance};
use crate::fmi::logging::{LogCategory, LogSink, Logger};
use crate::fmi::status::Status;
use crate::fmi::FmuModel;

/// Runs `body` on the instance behind `instance` ([`c_calls::with_instance`]), as an
/// fmi3Status.
#[inline]
unsafe fn with_instance<M: FmuModel>(
    instance: Fmi3Instance,
    function: F,
    body: impl FnOnce(&mut Instance<M, Fmi3>) -> CallResult,
) -> Fmi3Status {
    // SAFETY: forwarded from the caller.
    Fmi3Status::from(unsafe { c_calls::with_instance::<M, Fmi3>(instance, function, body) })
}

/// The master's `fmi3LogMessageCallback` and its instance environment.
struct Fmi3Sink {
    callback: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
}

// SAFETY: the environment pointer is the master's opaque value; the FMU never dereferences it,
// it only hands it back to the master's own callback.
unsafe impl Send for Fmi3Sink {}

impl LogSink for Fmi3Sink {
    /// FMI 3.0's callback has no instance name: the environment tells the master which
    /// instance speaks.
    fn send(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the callback is the master's fmi3LogMessageCallback; both strings are valid,
        // NUL-terminated and outlive the call.
        unsafe {
            (self.callback)(
                self.environment,
                Fmi3Status::from(status),
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

fn fmi3_logger(
    callback: Option<Fmi3LogMessageCallback>,
    environment: Fmi3InstanceEnvironment,
    instance_name: CString,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(Fmi3Sink {
            callback,
            environment,
        }) as Box<dyn LogSink>
    });
    Logger::new(sink, instance_name, logging_on)
}

/// The instantiation token fmi3InstantiateCoSimulation expects: the fingerprint of the FMI 3.0
/// description ([`model_description::try_instantiation_token`]), or why `M` has none.
pub fn instantiation_token<M: FmuModel>() -> Result<String, String> {
    model_description::try_instantiation_token::<M>().map_err(|e| e.to_string())
}

// ----- functions without an instance ---------------------------------------------------

/// fmi3GetVersion: `"3.0"`.
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    FMI_VERSION.as_ptr()
}

/// fmi3InstantiateCoSimulation. Returns NULL (after logging why, if there is a callback) for a
/// missing instance name or a missing or wrong instantiation token. `resourcePath` may be
/// NULL; one that is not an existing directory is only worth a warning (the models need no
/// resources). `eventModeUsed` is honoured (initialization then ends in Event Mode, which the
/// master leaves with fmi3EnterStepMode: the models raise no events); `earlyReturnAllowed`
/// and the required intermediate variables are accepted and unused: steps never return early
/// and the intermediate update callback is never called.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3InstantiateCoSimulation<M: FmuModel>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    let created = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master passes NULL or valid NUL-terminated strings.
        unsafe {
            instantiate::<M>(
                instance_name,
                instantiation_token,
                resource_path,
                boolean(logging_on),
                boolean(event_mode_used),
                instance_environment,
                log_message,
            )
        }
    }));
    created.unwrap_or_else(|payload| {
        forget_panic_payload(payload);
        ptr::null_mut()
    })
}

unsafe fn instantiate<M: FmuModel>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    const NAME: &str = "fmi3InstantiateCoSimulation";
    // SAFETY: the master passes NULL or valid pointers (module safety section).
    let name = unsafe { optional_c_str(instance_name) };
    let logger = fmi3_logger(
        log_message,
        environment,
        name.map_or_else(|| c"?".to_owned(), CStr::to_owned),
        logging_on,
    );
    if name.is_none_or(|name| name.is_empty()) {
        logger.error(format_args!("{NAME}: instanceName is NULL or empty"));
        return ptr::null_mut();
    }
    let Some(token) = (unsafe { optional_c_str(instantiation_token) }) else {
        logger.error(format_args!("{NAME}: instantiationToken is NULL"));
        return ptr::null_mut();
    };
    let expected = match self::instantiation_token::<M>() {
        Ok(expected) => expected,
        Err(e) => {
            logger.error(format_args!(
                "{NAME}: the model's own description is invalid: {e}"
            ));
            return ptr::null_mut();
        }
    };
    if token.to_bytes() != expected.as_bytes() {
        logger.error(format_args!(
            "{NAME}: wrong instantiationToken: expected {expected}, got {}",
            token.to_string_lossy()
        ));
        return ptr::null_mut();
    }
    let resources = match unsafe { optional_c_str(resource_path) } {
        None => None,
        Some(path) => match path.to_str() {
            Ok(path) if Path::new(path).is_dir() => Some(path.to_owned()),
            Ok(path) => {
                logger.warning(format_args!(
                    "{NAME}: resourcePath {path:?} is not an existing directory; continuing \
                     without resources (only MotionCueing's preview reads them)"
                ));
                None
            }
            Err(_) => {
                logger.warning(format_args!(
                    "{NAME}: resourcePath is not UTF-8; continuing without resources (only \
                     MotionCueing's preview reads them)"
                ));
                None
            }
        },
    };
    let data = match Fmi3Data::new::<M>(event_mode_used) {
        Ok(data) => data,
        Err(e) => {
            logger.error(format_args!(
                "{NAME}: the model's variables have no FMI 3.0 form: {e}"
            ));
            return ptr::null_mut();
        }
    };
    let created = catch_unwind(AssertUnwindSafe(|| {
        Box::new(Instance::<M, Fmi3>::new(logger, resources, data))
    }));
    match created {
        Ok(instance) => {
            instance.log_instantiated(logging_on);
            Box::into_raw(instance).cast()
        }
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let logger = fmi3_logger(
                log_message,
                environment,
                name.map(CStr::to_owned).unwrap_or_default(),
                logging_on,
            );
            logger.fatal(format_args!(
                "{NAME}: internal error while creating the model (panic: {message})"
            ));
            forget_panic_payload(payload);
            ptr::null_mut()
        }
    }
}

/// Logs through the master's callback why an interface type these FMUs do not have cannot be
/// instantiated.
unsafe fn refuse_interface(
    function: &str,
    instance_name: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    why: &str,
) -> Fmi3Instance {
    let logged = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or a NUL-terminated string.
        let name = unsafe { optional_c_str(instance_name) };
        let logger = fmi3_logger(
            log_message,
            environment,
            name.map_or_else(|| c"?".to_owned(), CStr::to_owned),
            false,
        );
        logger.error(format_args!("{function}: {why}"));
    }));
    if let Err(payload) = logged {
        forget_panic_payload(payload);
    }
    ptr::null_mut()
}

/// fmi3InstantiateModelExchange: these FMUs are Co-Simulation only; logs why, returns NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3InstantiateModelExchange<M: FmuModel>(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    unsafe {
        refuse_interface(
            "fmi3InstantiateModelExchange",
            instance_name,
            instance_environment,
            log_message,
            "this FMU supports Co-Simulation only, not Model Exchange (its modelDescription.xml \
             declares no <ModelExchange>)",
        )
    }
}

/// fmi3InstantiateScheduledExecution: these FMUs are Co-Simulation only; logs why, returns
/// NULL.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution<M: FmuModel>(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _clock_update: Option<Fmi3ClockUpdateCallback>,
    _lock_preemption: Option<Fmi3LockPreemptionCallback>,
    _unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
) -> Fmi3Instance {
    unsafe {
        refuse_interface(
            "fmi3InstantiateScheduledExecution",
            instance_name,
            instance_environment,
            log_message,
            "this FMU supports Co-Simulation only, not Scheduled Execution (its \
             modelDescription.xml declares no <ScheduledExecution>)",
        )
    }
}

/// fmi3FreeInstance: works in every state, Error and Fatal included; NULL is a no-op. Frees
/// the FMU states of the instance that the master did not free.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3FreeInstance<M: FmuModel>(instance: Fmi3Instance) {
    // SAFETY: forwarded from the caller.
    unsafe { c_calls::free_instance::<M, Fmi3>(instance) }
}

// ----- common functions ------------------------------------------------------------------

/// fmi3SetDebugLogging. Unknown category names are refused (nothing changes).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetDebugLogging<M: FmuModel>(
    instance: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetDebugLogging, |instance| {
            let names = input_array(categories, n_categories, "categories")?;
            // Sized by the categories there are, not by `nCategories` (see FMI 2.0's).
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

/// fmi3EnterInitializationMode: sets up the experiment (the tolerance is ignored: the models
/// step on fixed sample times; a defined stop time makes fmi3DoStep refuse steps ending after
/// it) and enters Initialization Mode.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EnterInitializationMode<M: FmuModel>(
    instance: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start_time: Fmi3Float64,
    stop_time_defined: Fmi3Boolean,
    stop_time: Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::EnterInitializationMode, |instance| {
            instance.enter_initialization_mode_with(
                boolean(tolerance_defined).then_some(tolerance),
                start_time,
                boolean(stop_time_defined).then_some(stop_time),
            )
        })
    }
}

/// fmi3ExitInitializationMode: initializes the model (its failure gives fmi3Error and the
/// Error state); then Step Mode, or Event Mode with `eventModeUsed`.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3ExitInitializationMode<M: FmuModel>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(
            instance,
            F::ExitInitializationMode,
            Instance::exit_initialization_mode_fmi3,
        )
    }
}

/// fmi3EnterEventMode: only for instances created with `eventModeUsed`.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EnterEventMode<M: FmuModel>(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance::<M>(instance, F::EnterEventMode, Instance::enter_event_mode) }
}

/// fmi3Terminate.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3Terminate<M: FmuModel>(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance::<M>(instance, F::Terminate, Instance::terminate) }
}

/// fmi3Reset: back to Instantiated with default parameters.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3Reset<M: FmuModel>(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance::<M>(instance, F::Reset, Instance::reset) }
}

// ----- getting and setting values --------------------------------------------------------

/// fmi3GetFloat64: Float64 variables and `time`; an array's values are consecutive.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetFloat64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetFloat64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = output_array(values, n_values, "values")?;
            instance.get_float64(vrs, values)
        })
    }
}

/// fmi3SetFloat64: every value checked before any is written; `time` cannot be set.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetFloat64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetFloat64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = input_array(values, n_values, "values")?;
            instance.set_float64(vrs, values)
        })
    }
}

/// fmi3GetInt32: Integer variables.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetInt32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetInt32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = output_array(values, n_values, "values")?;
            instance.get_integers::<i32, _>(Fmi3Type::Int32, vrs, values, |v| v)
        })
    }
}

/// fmi3SetInt32: Integer variables.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetInt32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetInt32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = input_array(values, n_values, "values")?;
            instance.set_integers::<i32, _>(
                Fmi3Type::Int32,
                vrs,
                values,
                Some,
                ScalarValue::Integer,
            )
        })
    }
}

/// fmi3GetInt64: Enumeration variables (FMI 3.0 gets and sets Enumerations as Int64).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetInt64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Int64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetInt64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = output_array(values, n_values, "values")?;
            instance.get_integers::<i32, _>(Fmi3Type::Int64, vrs, values, i64::from)
        })
    }
}

/// fmi3SetInt64: Enumeration variables; a value no item has is refused.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetInt64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Int64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetInt64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = input_array(values, n_values, "values")?;
            instance.set_integers::<i32, _>(
                Fmi3Type::Int64,
                vrs,
                values,
                |v| i32::try_from(v).ok(),
                ScalarValue::Int64,
            )
        })
    }
}

/// fmi3GetBoolean: writes 1 for true, 0 for false.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetBoolean<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetBoolean, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = output_array(values, n_values, "values")?;
            instance.get_integers::<bool, _>(Fmi3Type::Boolean, vrs, values, |v| {
                if v != 0 {
                    FMI3_TRUE
                } else {
                    FMI3_FALSE
                }
            })
        })
    }
}

/// fmi3SetBoolean: any non-zero byte is true.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetBoolean<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetBoolean, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            let values = input_array(values, n_values, "values")?;
            instance.set_integers::<bool, _>(
                Fmi3Type::Boolean,
                vrs,
                values,
                |v| Some(std::ffi::c_int::from(boolean(v))),
                |v| ScalarValue::Boolean(boolean(v)),
            )
        })
    }
}

/// fmi3GetFloat32: no variable has type Float32, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetFloat32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Float32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetFloat32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetFloat32", "Float32", vrs)
        })
    }
}

/// fmi3SetFloat32: no variable has type Float32, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetFloat32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Float32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetFloat32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetFloat32", "Float32", vrs)
        })
    }
}

/// fmi3GetInt8: no variable has type Int8, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetInt8<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Int8,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetInt8, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetInt8", "Int8", vrs)
        })
    }
}

/// fmi3SetInt8: no variable has type Int8, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetInt8<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Int8,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetInt8, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetInt8", "Int8", vrs)
        })
    }
}

/// fmi3GetUInt8: no variable has type UInt8, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetUInt8<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3UInt8,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetUInt8, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetUInt8", "UInt8", vrs)
        })
    }
}

/// fmi3SetUInt8: no variable has type UInt8, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetUInt8<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3UInt8,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetUInt8, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetUInt8", "UInt8", vrs)
        })
    }
}

/// fmi3GetInt16: no variable has type Int16, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetInt16<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Int16,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetInt16, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetInt16", "Int16", vrs)
        })
    }
}

/// fmi3SetInt16: no variable has type Int16, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetInt16<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Int16,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetInt16, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetInt16", "Int16", vrs)
        })
    }
}

/// fmi3GetUInt16: no variable has type UInt16, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetUInt16<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3UInt16,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetUInt16, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetUInt16", "UInt16", vrs)
        })
    }
}

/// fmi3SetUInt16: no variable has type UInt16, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetUInt16<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3UInt16,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetUInt16, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetUInt16", "UInt16", vrs)
        })
    }
}

/// fmi3GetUInt32: no variable has type UInt32, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetUInt32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3UInt32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetUInt32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetUInt32", "UInt32", vrs)
        })
    }
}

/// fmi3SetUInt32: no variable has type UInt32, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetUInt32<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3UInt32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetUInt32, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetUInt32", "UInt32", vrs)
        })
    }
}

/// fmi3GetUInt64: no variable has type UInt64, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetUInt64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3UInt64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetUInt64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetUInt64", "UInt64", vrs)
        })
    }
}

/// fmi3SetUInt64: no variable has type UInt64, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetUInt64<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3UInt64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetUInt64, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetUInt64", "UInt64", vrs)
        })
    }
}

/// fmi3GetString: no variable has type String, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetString<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetString, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetString", "String", vrs)
        })
    }
}

/// fmi3SetString: no variable has type String, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetString<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetString, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetString", "String", vrs)
        })
    }
}

/// fmi3GetBinary: no variable has type Binary, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetBinary<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *mut usize,
    values: *mut Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetBinary, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(value_sizes, n_values, "valueSizes")?;
            output_array(values, n_values, "values")?;
            instance.no_values("fmi3GetBinary", "Binary", vrs)
        })
    }
}

/// fmi3SetBinary: no variable has type Binary, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetBinary<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *const usize,
    values: *const Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetBinary, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(value_sizes, n_values, "valueSizes")?;
            input_array(values, n_values, "values")?;
            instance.no_values("fmi3SetBinary", "Binary", vrs)
        })
    }
}

/// fmi3GetClock: the FMUs have no clocks, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetClock<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut Fmi3Clock,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetClock, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            output_array(values, n_value_references, "values")?;
            instance.no_values("fmi3GetClock", "Clock", vrs)
        })
    }
}

/// fmi3SetClock: the FMUs have no clocks, so only an empty list succeeds.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetClock<M: FmuModel>(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const Fmi3Clock,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetClock, |instance| {
            let vrs = input_array(value_references, n_value_references, "valueReferences")?;
            input_array(values, n_value_references, "values")?;
            instance.no_values("fmi3SetClock", "Clock", vrs)
        })
    }
}

// ----- FMU states ------------------------------------------------------------------------

/// fmi3GetFMUState.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetFMUState<M: FmuModel>(
    instance: Fmi3Instance,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetFmuState, |instance| {
            instance.get_fmu_state(output(fmu_state, "FMUState")?)
        })
    }
}

/// fmi3SetFMUState: only states this instance created are accepted.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetFMUState<M: FmuModel>(
    instance: Fmi3Instance,
    fmu_state: Fmi3FmuState,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetFmuState, |instance| {
            instance.set_fmu_state(fmu_state)
        })
    }
}

/// fmi3FreeFMUState: sets `*FMUState` to NULL; NULL is a no-op.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3FreeFMUState<M: FmuModel>(
    instance: Fmi3Instance,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::FreeFmuState, |instance| {
            let slot = if fmu_state.is_null() {
                None
            } else {
                Some(output(fmu_state, "FMUState")?)
            };
            instance.free_fmu_state(slot)
        })
    }
}

/// fmi3SerializedFMUStateSize: the exact size fmi3SerializeFMUState writes.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SerializedFMUStateSize<M: FmuModel>(
    instance: Fmi3Instance,
    fmu_state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SerializedFmuStateSize, |instance| {
            instance.serialized_fmu_state_size(fmu_state, output(size, "size")?)
        })
    }
}

/// fmi3SerializeFMUState.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SerializeFMUState<M: FmuModel>(
    instance: Fmi3Instance,
    fmu_state: Fmi3FmuState,
    serialized_state: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SerializeFmuState, |instance| {
            let bytes = output_array(serialized_state, size, "serializedState")?;
            instance.serialize_fmu_state(fmu_state, bytes)
        })
    }
}

/// fmi3DeserializeFMUState: damaged, truncated or foreign bytes are refused with the reason
/// and leave `*FMUState` untouched.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3DeserializeFMUState<M: FmuModel>(
    instance: Fmi3Instance,
    serialized_state: *const Fmi3Byte,
    size: usize,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::DeserializeFmuState, |instance| {
            let bytes = input_array(serialized_state, size, "serializedState")?;
            instance.deserialize_fmu_state(bytes, output(fmu_state, "FMUState")?)
        })
    }
}

// ----- Co-Simulation ---------------------------------------------------------------------

/// fmi3EnterStepMode: from Event Mode (`eventModeUsed`) back to Step Mode.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EnterStepMode<M: FmuModel>(instance: Fmi3Instance) -> Fmi3Status {
    unsafe { with_instance::<M>(instance, F::EnterStepMode, Instance::enter_step_mode) }
}

/// fmi3UpdateDiscreteStates (in Event Mode): nothing changes, no event is ahead.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3UpdateDiscreteStates<M: FmuModel>(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_of_continuous_states_changed: *mut Fmi3Boolean,
    values_of_continuous_states_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::UpdateDiscreteStates, |instance| {
            let need_update = output(discrete_states_need_update, "discreteStatesNeedUpdate")?;
            let terminate = output(terminate_simulation, "terminateSimulation")?;
            let nominals = output(
                nominals_of_continuous_states_changed,
                "nominalsOfContinuousStatesChanged",
            )?;
            let values = output(
                values_of_continuous_states_changed,
                "valuesOfContinuousStatesChanged",
            )?;
            let defined = output(next_event_time_defined, "nextEventTimeDefined")?;
            let time = output(next_event_time, "nextEventTime")?;
            let report = instance.update_discrete_states()?;
            *need_update = u8::from(report.discrete_states_need_update);
            *terminate = u8::from(report.terminate_simulation);
            *nominals = u8::from(report.nominals_of_continuous_states_changed);
            *values = u8::from(report.values_of_continuous_states_changed);
            *defined = u8::from(report.next_event_time_defined);
            *time = 0.0;
            Ok(Status::Ok)
        })
    }
}

/// fmi3DoStep. `noSetFMUStatePriorToCurrentPoint` is not needed: states are full copies. The
/// outputs are written whenever the arguments were accepted: no event handling needed, no
/// termination requested, no early return, and the last successful time (`t + h` after a
/// completed step, `t` after a discarded one, which returns fmi3Discard and enters
/// StepDiscarded).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3DoStep<M: FmuModel>(
    instance: Fmi3Instance,
    current_communication_point: Fmi3Float64,
    communication_step_size: Fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::DoStep, |instance| {
            let event_handling_needed = output(event_handling_needed, "eventHandlingNeeded")?;
            let terminate_simulation = output(terminate_simulation, "terminateSimulation")?;
            let early_return = output(early_return, "earlyReturn")?;
            let last_successful_time = output(last_successful_time, "lastSuccessfulTime")?;
            let mut report = StepReport {
                event_handling_needed: false,
                terminate_simulation: false,
                early_return: false,
                last_successful_time: 0.0,
            };
            let result = instance.do_step_fmi3(
                current_communication_point,
                communication_step_size,
                &mut report,
            );
            *event_handling_needed = u8::from(report.event_handling_needed);
            *terminate_simulation = u8::from(report.terminate_simulation);
            *early_return = u8::from(report.early_return);
            *last_successful_time = report.last_successful_time;
            result
        })
    }
}

// ----- what these Co-Simulation FMUs do not provide -----------------------------------------

/// fmi3GetNumberOfVariableDependencies: not provided (the FMU does not report variable dependencies at run time; they are declared in modelDescription.xml (ModelStructure)).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies<M: FmuModel>(
    instance: Fmi3Instance,
    _value_reference: Fmi3ValueReference,
    _n_dependencies: *mut usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetNumberOfVariableDependencies, |instance| {
            instance.not_provided(F::GetNumberOfVariableDependencies, "the FMU does not report variable dependencies at run time; they are declared in modelDescription.xml (ModelStructure)")
        })
    }
}

/// fmi3GetVariableDependencies: not provided (the FMU does not report variable dependencies at run time; they are declared in modelDescription.xml (ModelStructure)).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetVariableDependencies<M: FmuModel>(
    instance: Fmi3Instance,
    _dependent: Fmi3ValueReference,
    _element_indices_of_dependent: *mut usize,
    _independents: *mut Fmi3ValueReference,
    _element_indices_of_independents: *mut usize,
    _dependency_kinds: *mut Fmi3DependencyKind,
    _n_dependencies: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetVariableDependencies, |instance| {
            instance.not_provided(F::GetVariableDependencies, "the FMU does not report variable dependencies at run time; they are declared in modelDescription.xml (ModelStructure)")
        })
    }
}

/// fmi3GetDirectionalDerivative: not provided (providesDirectionalDerivatives="false").
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetDirectionalDerivative<M: FmuModel>(
    instance: Fmi3Instance,
    _unknowns: *const Fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const Fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const Fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut Fmi3Float64,
    _n_sensitivity: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetDirectionalDerivative, |instance| {
            instance.not_provided(
                F::GetDirectionalDerivative,
                r#"providesDirectionalDerivatives="false""#,
            )
        })
    }
}

/// fmi3GetAdjointDerivative: not provided (providesAdjointDerivatives="false").
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetAdjointDerivative<M: FmuModel>(
    instance: Fmi3Instance,
    _unknowns: *const Fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const Fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const Fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut Fmi3Float64,
    _n_sensitivity: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetAdjointDerivative, |instance| {
            instance.not_provided(
                F::GetAdjointDerivative,
                r#"providesAdjointDerivatives="false""#,
            )
        })
    }
}

/// fmi3EnterConfigurationMode: not provided (the FMU has no structural parameters, so there is nothing to configure).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EnterConfigurationMode<M: FmuModel>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::EnterConfigurationMode, |instance| {
            instance.not_provided(
                F::EnterConfigurationMode,
                "the FMU has no structural parameters, so there is nothing to configure",
            )
        })
    }
}

/// fmi3ExitConfigurationMode: not provided (the FMU has no structural parameters, so there is nothing to configure).
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3ExitConfigurationMode<M: FmuModel>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::ExitConfigurationMode, |instance| {
            instance.not_provided(
                F::ExitConfigurationMode,
                "the FMU has no structural parameters, so there is nothing to configure",
            )
        })
    }
}

/// fmi3GetIntervalDecimal: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetIntervalDecimal<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *mut Fmi3Float64,
    _qualifiers: *mut Fmi3IntervalQualifier,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetIntervalDecimal, |instance| {
            instance.not_this_interface(
                F::GetIntervalDecimal,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3GetIntervalFraction: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetIntervalFraction<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut Fmi3UInt64,
    _resolutions: *mut Fmi3UInt64,
    _qualifiers: *mut Fmi3IntervalQualifier,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetIntervalFraction, |instance| {
            instance.not_this_interface(
                F::GetIntervalFraction,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3GetShiftDecimal: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetShiftDecimal<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *mut Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetShiftDecimal, |instance| {
            instance.not_this_interface(
                F::GetShiftDecimal,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3GetShiftFraction: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetShiftFraction<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut Fmi3UInt64,
    _resolutions: *mut Fmi3UInt64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetShiftFraction, |instance| {
            instance.not_this_interface(
                F::GetShiftFraction,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3SetIntervalDecimal: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetIntervalDecimal<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *const Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetIntervalDecimal, |instance| {
            instance.not_this_interface(
                F::SetIntervalDecimal,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3SetIntervalFraction: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetIntervalFraction<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const Fmi3UInt64,
    _resolutions: *const Fmi3UInt64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetIntervalFraction, |instance| {
            instance.not_this_interface(
                F::SetIntervalFraction,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3SetShiftDecimal: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetShiftDecimal<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *const Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetShiftDecimal, |instance| {
            instance.not_this_interface(
                F::SetShiftDecimal,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3SetShiftFraction: a clock function; this FMU declares no clocks: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetShiftFraction<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const Fmi3UInt64,
    _resolutions: *const Fmi3UInt64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetShiftFraction, |instance| {
            instance.not_this_interface(
                F::SetShiftFraction,
                "this is a clock function; this FMU declares no clocks",
            )
        })
    }
}

/// fmi3EvaluateDiscreteStates: a Model Exchange and Scheduled Execution function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates<M: FmuModel>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::EvaluateDiscreteStates, |instance| {
            instance.not_this_interface(F::EvaluateDiscreteStates, "this is a Model Exchange and Scheduled Execution function; this FMU supports Co-Simulation only")
        })
    }
}

/// fmi3EnterContinuousTimeMode: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode<M: FmuModel>(
    instance: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::EnterContinuousTimeMode, |instance| {
            instance.not_this_interface(
                F::EnterContinuousTimeMode,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3CompletedIntegratorStep: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3CompletedIntegratorStep<M: FmuModel>(
    instance: Fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    _enter_event_mode: *mut Fmi3Boolean,
    _terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::CompletedIntegratorStep, |instance| {
            instance.not_this_interface(
                F::CompletedIntegratorStep,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3SetTime: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetTime<M: FmuModel>(
    instance: Fmi3Instance,
    _time: Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetTime, |instance| {
            instance.not_this_interface(
                F::SetTime,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3SetContinuousStates: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3SetContinuousStates<M: FmuModel>(
    instance: Fmi3Instance,
    _continuous_states: *const Fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::SetContinuousStates, |instance| {
            instance.not_this_interface(
                F::SetContinuousStates,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetContinuousStateDerivatives: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives<M: FmuModel>(
    instance: Fmi3Instance,
    _derivatives: *mut Fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetContinuousStateDerivatives, |instance| {
            instance.not_this_interface(
                F::GetContinuousStateDerivatives,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetEventIndicators: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetEventIndicators<M: FmuModel>(
    instance: Fmi3Instance,
    _event_indicators: *mut Fmi3Float64,
    _n_event_indicators: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetEventIndicators, |instance| {
            instance.not_this_interface(
                F::GetEventIndicators,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetContinuousStates: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetContinuousStates<M: FmuModel>(
    instance: Fmi3Instance,
    _continuous_states: *mut Fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetContinuousStates, |instance| {
            instance.not_this_interface(
                F::GetContinuousStates,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetNominalsOfContinuousStates: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates<M: FmuModel>(
    instance: Fmi3Instance,
    _nominals: *mut Fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetNominalsOfContinuousStates, |instance| {
            instance.not_this_interface(
                F::GetNominalsOfContinuousStates,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetNumberOfEventIndicators: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators<M: FmuModel>(
    instance: Fmi3Instance,
    _n_event_indicators: *mut usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetNumberOfEventIndicators, |instance| {
            instance.not_this_interface(
                F::GetNumberOfEventIndicators,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetNumberOfContinuousStates: a Model Exchange function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates<M: FmuModel>(
    instance: Fmi3Instance,
    _n_continuous_states: *mut usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetNumberOfContinuousStates, |instance| {
            instance.not_this_interface(
                F::GetNumberOfContinuousStates,
                "this is a Model Exchange function; this FMU supports Co-Simulation only",
            )
        })
    }
}

/// fmi3GetOutputDerivatives: not provided (maxOutputDerivativeOrder="0").
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3GetOutputDerivatives<M: FmuModel>(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _orders: *const Fmi3Int32,
    _values: *mut Fmi3Float64,
    _n_values: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::GetOutputDerivatives, |instance| {
            instance.not_provided(F::GetOutputDerivatives, r#"maxOutputDerivativeOrder="0""#)
        })
    }
}

/// fmi3ActivateModelPartition: a Scheduled Execution function; this FMU supports Co-Simulation only: fmi3Error, logged.
///
/// # Safety
/// See the module documentation.
pub unsafe extern "C" fn fmi3ActivateModelPartition<M: FmuModel>(
    instance: Fmi3Instance,
    _clock_reference: Fmi3ValueReference,
    _activation_time: Fmi3Float64,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(instance, F::ActivateModelPartition, |instance| {
            instance.not_this_interface(
                F::ActivateModelPartition,
                "this is a Scheduled Execution function; this FMU supports Co-Simulation only",
            )
        })
    }
}
