//! [`export_fmi2!`](crate::export_fmi2): the `fmi2*` C symbols of one model.

/// Defines every FMI 2.0 Co-Simulation function as an unmangled `extern "C"` symbol for the
/// model type `$model`, each a one-line call of the generic function in
/// [`crate::fmi::fmi2::abi`]. A cdylib crate exports an FMU with this single line:
///
/// ```text
/// pneumatic_platform::export_fmi2!(pneumatic_platform::fmus::PlantFmu);
/// ```
///
/// The crate must keep `panic = "unwind"` (the default): the functions catch panics and
/// report them as fmi2Fatal, which `panic = "abort"` would turn into a crash of the master.
/// Invoke it once per binary: the symbol names are fixed by the standard.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[cfg(panic = "abort")]
        compile_error!(
            "an FMU library must be built with panic = \"unwind\": its functions turn a panic \
             into fmi2Fatal, which panic = \"abort\" would make a crash of the master"
        );

        #[allow(non_snake_case, clippy::missing_safety_doc)]
        const _: () = {
            use ::std::ffi::{c_char, c_int};
            use $crate::fmi::fmi2::abi;
            use $crate::fmi::fmi2::types::*;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::fmi2_get_types_platform()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::fmi2_get_version()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                logging_on: Fmi2Boolean,
                n_categories: usize,
                categories: *const Fmi2String,
            ) -> Fmi2Status {
                abi::fmi2_set_debug_logging::<$model>(c, logging_on, n_categories, categories)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: Fmi2String,
                fmu_type: c_int,
                fmu_guid: Fmi2String,
                fmu_resource_location: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                abi::fmi2_instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                abi::fmi2_free_instance::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: Fmi2Real,
                start_time: Fmi2Real,
                stop_time_defined: Fmi2Boolean,
                stop_time: Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_setup_experiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                abi::fmi2_enter_initialization_mode::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                abi::fmi2_exit_initialization_mode::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                abi::fmi2_terminate::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                abi::fmi2_reset::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_get_real::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                abi::fmi2_get_integer::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                abi::fmi2_get_boolean::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                abi::fmi2_get_string::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_set_real::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status {
                abi::fmi2_set_integer::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                abi::fmi2_set_boolean::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2String,
            ) -> Fmi2Status {
                abi::fmi2_set_string::<$model>(c, vr, nvr, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                abi::fmi2_get_fmu_state::<$model>(c, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
            ) -> Fmi2Status {
                abi::fmi2_set_fmu_state::<$model>(c, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                abi::fmi2_free_fmu_state::<$model>(c, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                abi::fmi2_serialized_fmu_state_size::<$model>(c, fmu_state, size)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                fmu_state: Fmi2FmuState,
                serialized_state: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                abi::fmi2_serialize_fmu_state::<$model>(c, fmu_state, serialized_state, size)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                serialized_state: *const Fmi2Byte,
                size: usize,
                fmu_state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                abi::fmi2_de_serialize_fmu_state::<$model>(c, serialized_state, size, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                v_unknown_ref: *const Fmi2ValueReference,
                n_unknown: usize,
                v_known_ref: *const Fmi2ValueReference,
                n_known: usize,
                dv_known: *const Fmi2Real,
                dv_unknown: *mut Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_get_directional_derivative::<$model>(
                    c,
                    v_unknown_ref,
                    n_unknown,
                    v_known_ref,
                    n_known,
                    dv_known,
                    dv_unknown,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                order: *const Fmi2Integer,
                value: *const Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_set_real_input_derivatives::<$model>(c, vr, nvr, order, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                order: *const Fmi2Integer,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_get_real_output_derivatives::<$model>(c, vr, nvr, order, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                current_communication_point: Fmi2Real,
                communication_step_size: Fmi2Real,
                no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
            ) -> Fmi2Status {
                abi::fmi2_do_step::<$model>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                abi::fmi2_cancel_step::<$model>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Status,
            ) -> Fmi2Status {
                abi::fmi2_get_status::<$model>(c, kind, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                abi::fmi2_get_real_status::<$model>(c, kind, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                abi::fmi2_get_integer_status::<$model>(c, kind, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                abi::fmi2_get_boolean_status::<$model>(c, kind, value)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                abi::fmi2_get_string_status::<$model>(c, kind, value)
            }
        };
    };
}
