//! [`export_fmi3!`](crate::export_fmi3): the `fmi3*` C symbols of one model.

/// Defines every function of the FMI 3.0.2 `fmi3Functions.h` (75) as an unmangled
/// `extern "C"` symbol for the model type `$model`, each a one-line call of the generic
/// function of the same name in [`crate::fmi::fmi3::abi`]. A cdylib crate exports an FMI 3.0
/// FMU with this single line:
///
/// ```text
/// pneumatic_platform::export_fmi3!(pneumatic_platform::fmus::PlantFmu);
/// ```
///
/// The crate must keep `panic = "unwind"` (the default): the functions catch panics and
/// report them as fmi3Fatal, which `panic = "abort"` would turn into a crash of the master.
/// Invoke it once per binary, and not beside [`export_fmi2!`](crate::export_fmi2) (an FMU's
/// binary implements one version of the standard).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[cfg(panic = "abort")]
        compile_error!(
            "an FMU library must be built with panic = \"unwind\": its functions turn a panic \
             into fmi3Fatal, which panic = \"abort\" would make a crash of the master"
        );

        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::fmi::fmi3::abi;
            use $crate::fmi::fmi3::types::*;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                abi::fmi3GetVersion()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: Fmi3Instance,
                logging_on: Fmi3Boolean,
                n_categories: usize,
                categories: *const Fmi3String,
            ) -> Fmi3Status {
                abi::fmi3SetDebugLogging::<$model>(instance, logging_on, n_categories, categories)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                abi::fmi3InstantiateModelExchange::<$model>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    instance_environment,
                    log_message,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required_intermediate_variables: *const Fmi3ValueReference,
                n_required_intermediate_variables: usize,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                abi::fmi3InstantiateCoSimulation::<$model>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required_intermediate_variables,
                    n_required_intermediate_variables,
                    instance_environment,
                    log_message,
                    intermediate_update,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                instance_environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                clock_update: Option<Fmi3ClockUpdateCallback>,
                lock_preemption: Option<Fmi3LockPreemptionCallback>,
                unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
            ) -> Fmi3Instance {
                abi::fmi3InstantiateScheduledExecution::<$model>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    instance_environment,
                    log_message,
                    clock_update,
                    lock_preemption,
                    unlock_preemption,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
                abi::fmi3FreeInstance::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: Fmi3Instance,
                tolerance_defined: Fmi3Boolean,
                tolerance: Fmi3Float64,
                start_time: Fmi3Float64,
                stop_time_defined: Fmi3Boolean,
                stop_time: Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3EnterInitializationMode::<$model>(
                    instance,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(
                instance: Fmi3Instance,
            ) -> Fmi3Status {
                abi::fmi3ExitInitializationMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status {
                abi::fmi3EnterEventMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status {
                abi::fmi3Terminate::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status {
                abi::fmi3Reset::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Float32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetFloat32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetFloat64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int8,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetInt8::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt8,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetUInt8::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int16,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetInt16::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt16,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetUInt16::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetInt32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetUInt32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Int64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetInt64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3UInt64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetUInt64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetBoolean::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3String,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetString::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                value_sizes: *mut usize,
                values: *mut Fmi3Binary,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetBinary::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    value_sizes,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *mut Fmi3Clock,
            ) -> Fmi3Status {
                abi::fmi3GetClock::<$model>(instance, value_references, n_value_references, values)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Float32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetFloat32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetFloat64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int8,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetInt8::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt8,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetUInt8::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int16,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetInt16::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt16,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetUInt16::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetInt32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt32,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetUInt32::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Int64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetInt64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3UInt64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetUInt64::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetBoolean::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3String,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetString::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                value_sizes: *const usize,
                values: *const Fmi3Binary,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3SetBinary::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    value_sizes,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                values: *const Fmi3Clock,
            ) -> Fmi3Status {
                abi::fmi3SetClock::<$model>(instance, value_references, n_value_references, values)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: Fmi3Instance,
                value_reference: Fmi3ValueReference,
                n_dependencies: *mut usize,
            ) -> Fmi3Status {
                abi::fmi3GetNumberOfVariableDependencies::<$model>(
                    instance,
                    value_reference,
                    n_dependencies,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: Fmi3Instance,
                dependent: Fmi3ValueReference,
                element_indices_of_dependent: *mut usize,
                independents: *mut Fmi3ValueReference,
                element_indices_of_independents: *mut usize,
                dependency_kinds: *mut Fmi3DependencyKind,
                n_dependencies: usize,
            ) -> Fmi3Status {
                abi::fmi3GetVariableDependencies::<$model>(
                    instance,
                    dependent,
                    element_indices_of_dependent,
                    independents,
                    element_indices_of_independents,
                    dependency_kinds,
                    n_dependencies,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: Fmi3Instance,
                fmu_state: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                abi::fmi3GetFMUState::<$model>(instance, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: Fmi3Instance,
                fmu_state: Fmi3FmuState,
            ) -> Fmi3Status {
                abi::fmi3SetFMUState::<$model>(instance, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: Fmi3Instance,
                fmu_state: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                abi::fmi3FreeFMUState::<$model>(instance, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: Fmi3Instance,
                fmu_state: Fmi3FmuState,
                size: *mut usize,
            ) -> Fmi3Status {
                abi::fmi3SerializedFMUStateSize::<$model>(instance, fmu_state, size)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: Fmi3Instance,
                fmu_state: Fmi3FmuState,
                serialized_state: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status {
                abi::fmi3SerializeFMUState::<$model>(instance, fmu_state, serialized_state, size)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: Fmi3Instance,
                serialized_state: *const Fmi3Byte,
                size: usize,
                fmu_state: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                abi::fmi3DeserializeFMUState::<$model>(instance, serialized_state, size, fmu_state)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                instance: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const Fmi3Float64,
                n_seed: usize,
                sensitivity: *mut Fmi3Float64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                abi::fmi3GetDirectionalDerivative::<$model>(
                    instance,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                instance: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const Fmi3Float64,
                n_seed: usize,
                sensitivity: *mut Fmi3Float64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                abi::fmi3GetAdjointDerivative::<$model>(
                    instance,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(
                instance: Fmi3Instance,
            ) -> Fmi3Status {
                abi::fmi3EnterConfigurationMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(
                instance: Fmi3Instance,
            ) -> Fmi3Status {
                abi::fmi3ExitConfigurationMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                intervals: *mut Fmi3Float64,
                qualifiers: *mut Fmi3IntervalQualifier,
            ) -> Fmi3Status {
                abi::fmi3GetIntervalDecimal::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    intervals,
                    qualifiers,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *mut Fmi3UInt64,
                resolutions: *mut Fmi3UInt64,
                qualifiers: *mut Fmi3IntervalQualifier,
            ) -> Fmi3Status {
                abi::fmi3GetIntervalFraction::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                    qualifiers,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                shifts: *mut Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3GetShiftDecimal::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    shifts,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *mut Fmi3UInt64,
                resolutions: *mut Fmi3UInt64,
            ) -> Fmi3Status {
                abi::fmi3GetShiftFraction::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                intervals: *const Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3SetIntervalDecimal::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    intervals,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *const Fmi3UInt64,
                resolutions: *const Fmi3UInt64,
            ) -> Fmi3Status {
                abi::fmi3SetIntervalFraction::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                shifts: *const Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3SetShiftDecimal::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    shifts,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                counters: *const Fmi3UInt64,
                resolutions: *const Fmi3UInt64,
            ) -> Fmi3Status {
                abi::fmi3SetShiftFraction::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
                instance: Fmi3Instance,
            ) -> Fmi3Status {
                abi::fmi3EvaluateDiscreteStates::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: Fmi3Instance,
                discrete_states_need_update: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                nominals_of_continuous_states_changed: *mut Fmi3Boolean,
                values_of_continuous_states_changed: *mut Fmi3Boolean,
                next_event_time_defined: *mut Fmi3Boolean,
                next_event_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3UpdateDiscreteStates::<$model>(
                    instance,
                    discrete_states_need_update,
                    terminate_simulation,
                    nominals_of_continuous_states_changed,
                    values_of_continuous_states_changed,
                    next_event_time_defined,
                    next_event_time,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
                instance: Fmi3Instance,
            ) -> Fmi3Status {
                abi::fmi3EnterContinuousTimeMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: Fmi3Instance,
                no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                enter_event_mode: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                abi::fmi3CompletedIntegratorStep::<$model>(
                    instance,
                    no_set_fmu_state_prior_to_current_point,
                    enter_event_mode,
                    terminate_simulation,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(
                instance: Fmi3Instance,
                time: Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3SetTime::<$model>(instance, time)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: Fmi3Instance,
                continuous_states: *const Fmi3Float64,
                n_continuous_states: usize,
            ) -> Fmi3Status {
                abi::fmi3SetContinuousStates::<$model>(
                    instance,
                    continuous_states,
                    n_continuous_states,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: Fmi3Instance,
                derivatives: *mut Fmi3Float64,
                n_continuous_states: usize,
            ) -> Fmi3Status {
                abi::fmi3GetContinuousStateDerivatives::<$model>(
                    instance,
                    derivatives,
                    n_continuous_states,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: Fmi3Instance,
                event_indicators: *mut Fmi3Float64,
                n_event_indicators: usize,
            ) -> Fmi3Status {
                abi::fmi3GetEventIndicators::<$model>(
                    instance,
                    event_indicators,
                    n_event_indicators,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: Fmi3Instance,
                continuous_states: *mut Fmi3Float64,
                n_continuous_states: usize,
            ) -> Fmi3Status {
                abi::fmi3GetContinuousStates::<$model>(
                    instance,
                    continuous_states,
                    n_continuous_states,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: Fmi3Instance,
                nominals: *mut Fmi3Float64,
                n_continuous_states: usize,
            ) -> Fmi3Status {
                abi::fmi3GetNominalsOfContinuousStates::<$model>(
                    instance,
                    nominals,
                    n_continuous_states,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: Fmi3Instance,
                n_event_indicators: *mut usize,
            ) -> Fmi3Status {
                abi::fmi3GetNumberOfEventIndicators::<$model>(instance, n_event_indicators)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: Fmi3Instance,
                n_continuous_states: *mut usize,
            ) -> Fmi3Status {
                abi::fmi3GetNumberOfContinuousStates::<$model>(instance, n_continuous_states)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status {
                abi::fmi3EnterStepMode::<$model>(instance)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: Fmi3Instance,
                value_references: *const Fmi3ValueReference,
                n_value_references: usize,
                orders: *const Fmi3Int32,
                values: *mut Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status {
                abi::fmi3GetOutputDerivatives::<$model>(
                    instance,
                    value_references,
                    n_value_references,
                    orders,
                    values,
                    n_values,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: Fmi3Instance,
                current_communication_point: Fmi3Float64,
                communication_step_size: Fmi3Float64,
                no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3DoStep::<$model>(
                    instance,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: Fmi3Instance,
                clock_reference: Fmi3ValueReference,
                activation_time: Fmi3Float64,
            ) -> Fmi3Status {
                abi::fmi3ActivateModelPartition::<$model>(
                    instance,
                    clock_reference,
                    activation_time,
                )
            }
        };
    };
}
