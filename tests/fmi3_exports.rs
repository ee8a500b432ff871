//! The symbols `export_fmi3!` defines: exactly the 75 functions of the FMI 3.0.2
//! `fmi3Functions.h` (the header's list, read from third_party/fmi3/headers, against the
//! macro's), every one linkable by its C name, and a run through them as a master links them.
//! That each shipped library exports these and no others is a check on the binaries
//! (`nm -D --defined-only`).

mod fmi3_support;

use std::collections::BTreeSet;
use std::ffi::c_char;
use std::ptr;

use fmi3_support::arrays::{vr, ArrayToy};
use fmi3_support::{capture_log_message, token, Capture};
use pneumatic_platform::fmi::fmi3::types::*;

pneumatic_platform::export_fmi3!(fmi3_support::arrays::ArrayToy);

#[allow(clippy::too_many_arguments)]
extern "C" {
    fn fmi3GetVersion() -> *const c_char;
    fn fmi3SetDebugLogging(
        instance: Fmi3Instance,
        logging_on: Fmi3Boolean,
        n_categories: usize,
        categories: *const Fmi3String,
    ) -> Fmi3Status;
    fn fmi3InstantiateModelExchange(
        instance_name: Fmi3String,
        instantiation_token: Fmi3String,
        resource_path: Fmi3String,
        visible: Fmi3Boolean,
        logging_on: Fmi3Boolean,
        instance_environment: Fmi3InstanceEnvironment,
        log_message: Option<Fmi3LogMessageCallback>,
    ) -> Fmi3Instance;
    fn fmi3InstantiateCoSimulation(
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
    ) -> Fmi3Instance;
    fn fmi3InstantiateScheduledExecution(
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
    ) -> Fmi3Instance;
    fn fmi3FreeInstance(instance: Fmi3Instance);
    fn fmi3EnterInitializationMode(
        instance: Fmi3Instance,
        tolerance_defined: Fmi3Boolean,
        tolerance: Fmi3Float64,
        start_time: Fmi3Float64,
        stop_time_defined: Fmi3Boolean,
        stop_time: Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3GetFloat32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Float32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetFloat64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Float64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetInt8(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Int8,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetUInt8(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3UInt8,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetInt16(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Int16,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetUInt16(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3UInt16,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetInt32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Int32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetUInt32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3UInt32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetInt64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Int64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetUInt64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3UInt64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetBoolean(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Boolean,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetString(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3String,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetBinary(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        value_sizes: *mut usize,
        values: *mut Fmi3Binary,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3GetClock(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *mut Fmi3Clock,
    ) -> Fmi3Status;
    fn fmi3SetFloat32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Float32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetFloat64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Float64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetInt8(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Int8,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetUInt8(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3UInt8,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetInt16(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Int16,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetUInt16(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3UInt16,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetInt32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Int32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetUInt32(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3UInt32,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetInt64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Int64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetUInt64(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3UInt64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetBoolean(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Boolean,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetString(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3String,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetBinary(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        value_sizes: *const usize,
        values: *const Fmi3Binary,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3SetClock(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        values: *const Fmi3Clock,
    ) -> Fmi3Status;
    fn fmi3GetNumberOfVariableDependencies(
        instance: Fmi3Instance,
        value_reference: Fmi3ValueReference,
        n_dependencies: *mut usize,
    ) -> Fmi3Status;
    fn fmi3GetVariableDependencies(
        instance: Fmi3Instance,
        dependent: Fmi3ValueReference,
        element_indices_of_dependent: *mut usize,
        independents: *mut Fmi3ValueReference,
        element_indices_of_independents: *mut usize,
        dependency_kinds: *mut Fmi3DependencyKind,
        n_dependencies: usize,
    ) -> Fmi3Status;
    fn fmi3GetFMUState(instance: Fmi3Instance, fmu_state: *mut Fmi3FmuState) -> Fmi3Status;
    fn fmi3SetFMUState(instance: Fmi3Instance, fmu_state: Fmi3FmuState) -> Fmi3Status;
    fn fmi3FreeFMUState(instance: Fmi3Instance, fmu_state: *mut Fmi3FmuState) -> Fmi3Status;
    fn fmi3SerializedFMUStateSize(
        instance: Fmi3Instance,
        fmu_state: Fmi3FmuState,
        size: *mut usize,
    ) -> Fmi3Status;
    fn fmi3SerializeFMUState(
        instance: Fmi3Instance,
        fmu_state: Fmi3FmuState,
        serialized_state: *mut Fmi3Byte,
        size: usize,
    ) -> Fmi3Status;
    fn fmi3DeserializeFMUState(
        instance: Fmi3Instance,
        serialized_state: *const Fmi3Byte,
        size: usize,
        fmu_state: *mut Fmi3FmuState,
    ) -> Fmi3Status;
    fn fmi3GetDirectionalDerivative(
        instance: Fmi3Instance,
        unknowns: *const Fmi3ValueReference,
        n_unknowns: usize,
        knowns: *const Fmi3ValueReference,
        n_knowns: usize,
        seed: *const Fmi3Float64,
        n_seed: usize,
        sensitivity: *mut Fmi3Float64,
        n_sensitivity: usize,
    ) -> Fmi3Status;
    fn fmi3GetAdjointDerivative(
        instance: Fmi3Instance,
        unknowns: *const Fmi3ValueReference,
        n_unknowns: usize,
        knowns: *const Fmi3ValueReference,
        n_knowns: usize,
        seed: *const Fmi3Float64,
        n_seed: usize,
        sensitivity: *mut Fmi3Float64,
        n_sensitivity: usize,
    ) -> Fmi3Status;
    fn fmi3EnterConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3ExitConfigurationMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3GetIntervalDecimal(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        intervals: *mut Fmi3Float64,
        qualifiers: *mut Fmi3IntervalQualifier,
    ) -> Fmi3Status;
    fn fmi3GetIntervalFraction(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        counters: *mut Fmi3UInt64,
        resolutions: *mut Fmi3UInt64,
        qualifiers: *mut Fmi3IntervalQualifier,
    ) -> Fmi3Status;
    fn fmi3GetShiftDecimal(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        shifts: *mut Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3GetShiftFraction(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        counters: *mut Fmi3UInt64,
        resolutions: *mut Fmi3UInt64,
    ) -> Fmi3Status;
    fn fmi3SetIntervalDecimal(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        intervals: *const Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3SetIntervalFraction(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        counters: *const Fmi3UInt64,
        resolutions: *const Fmi3UInt64,
    ) -> Fmi3Status;
    fn fmi3SetShiftDecimal(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        shifts: *const Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3SetShiftFraction(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        counters: *const Fmi3UInt64,
        resolutions: *const Fmi3UInt64,
    ) -> Fmi3Status;
    fn fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3UpdateDiscreteStates(
        instance: Fmi3Instance,
        discrete_states_need_update: *mut Fmi3Boolean,
        terminate_simulation: *mut Fmi3Boolean,
        nominals_of_continuous_states_changed: *mut Fmi3Boolean,
        values_of_continuous_states_changed: *mut Fmi3Boolean,
        next_event_time_defined: *mut Fmi3Boolean,
        next_event_time: *mut Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3EnterContinuousTimeMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3CompletedIntegratorStep(
        instance: Fmi3Instance,
        no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
        enter_event_mode: *mut Fmi3Boolean,
        terminate_simulation: *mut Fmi3Boolean,
    ) -> Fmi3Status;
    fn fmi3SetTime(instance: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status;
    fn fmi3SetContinuousStates(
        instance: Fmi3Instance,
        continuous_states: *const Fmi3Float64,
        n_continuous_states: usize,
    ) -> Fmi3Status;
    fn fmi3GetContinuousStateDerivatives(
        instance: Fmi3Instance,
        derivatives: *mut Fmi3Float64,
        n_continuous_states: usize,
    ) -> Fmi3Status;
    fn fmi3GetEventIndicators(
        instance: Fmi3Instance,
        event_indicators: *mut Fmi3Float64,
        n_event_indicators: usize,
    ) -> Fmi3Status;
    fn fmi3GetContinuousStates(
        instance: Fmi3Instance,
        continuous_states: *mut Fmi3Float64,
        n_continuous_states: usize,
    ) -> Fmi3Status;
    fn fmi3GetNominalsOfContinuousStates(
        instance: Fmi3Instance,
        nominals: *mut Fmi3Float64,
        n_continuous_states: usize,
    ) -> Fmi3Status;
    fn fmi3GetNumberOfEventIndicators(
        instance: Fmi3Instance,
        n_event_indicators: *mut usize,
    ) -> Fmi3Status;
    fn fmi3GetNumberOfContinuousStates(
        instance: Fmi3Instance,
        n_continuous_states: *mut usize,
    ) -> Fmi3Status;
    fn fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status;
    fn fmi3GetOutputDerivatives(
        instance: Fmi3Instance,
        value_references: *const Fmi3ValueReference,
        n_value_references: usize,
        orders: *const Fmi3Int32,
        values: *mut Fmi3Float64,
        n_values: usize,
    ) -> Fmi3Status;
    fn fmi3DoStep(
        instance: Fmi3Instance,
        current_communication_point: Fmi3Float64,
        communication_step_size: Fmi3Float64,
        no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
        event_handling_needed: *mut Fmi3Boolean,
        terminate_simulation: *mut Fmi3Boolean,
        early_return: *mut Fmi3Boolean,
        last_successful_time: *mut Fmi3Float64,
    ) -> Fmi3Status;
    fn fmi3ActivateModelPartition(
        instance: Fmi3Instance,
        clock_reference: Fmi3ValueReference,
        activation_time: Fmi3Float64,
    ) -> Fmi3Status;
}

/// The function names `fmi3Functions.h` declares (`FMI3_Export fmi3XxxTYPE fmi3Xxx;`).
fn header_functions() -> BTreeSet<String> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/third_party/fmi3/headers/fmi3Functions.h"
    );
    let header = std::fs::read_to_string(path).expect("the FMI 3.0 header");
    header
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            if words.next()? != "FMI3_Export" {
                return None;
            }
            let (ty, name) = (words.next()?, words.next()?);
            let name = name.strip_suffix(';')?;
            (ty == format!("{name}TYPE") && name.starts_with("fmi3")).then(|| name.to_owned())
        })
        .collect()
}

/// The names `export_fmi3!` defines.
fn exported_functions() -> BTreeSet<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/fmi/fmi3/export.rs");
    let source = std::fs::read_to_string(path).expect("the macro's source");
    source
        .split("extern \"C\" fn ")
        .skip(1)
        .filter_map(|rest| rest.split('(').next())
        .map(str::to_owned)
        .collect()
}

#[test]
fn the_macro_exports_exactly_the_functions_of_the_header() {
    let header = header_functions();
    assert_eq!(header.len(), 75, "{header:?}");
    assert_eq!(exported_functions(), header);
    // And every one is linkable by its C name here.
    let linked: Vec<(&str, *const ())> = vec![
        ("fmi3GetVersion", fmi3GetVersion as *const ()),
        ("fmi3SetDebugLogging", fmi3SetDebugLogging as *const ()),
        (
            "fmi3InstantiateModelExchange",
            fmi3InstantiateModelExchange as *const (),
        ),
        (
            "fmi3InstantiateCoSimulation",
            fmi3InstantiateCoSimulation as *const (),
        ),
        (
            "fmi3InstantiateScheduledExecution",
            fmi3InstantiateScheduledExecution as *const (),
        ),
        ("fmi3FreeInstance", fmi3FreeInstance as *const ()),
        (
            "fmi3EnterInitializationMode",
            fmi3EnterInitializationMode as *const (),
        ),
        (
            "fmi3ExitInitializationMode",
            fmi3ExitInitializationMode as *const (),
        ),
        ("fmi3EnterEventMode", fmi3EnterEventMode as *const ()),
        ("fmi3Terminate", fmi3Terminate as *const ()),
        ("fmi3Reset", fmi3Reset as *const ()),
        ("fmi3GetFloat32", fmi3GetFloat32 as *const ()),
        ("fmi3GetFloat64", fmi3GetFloat64 as *const ()),
        ("fmi3GetInt8", fmi3GetInt8 as *const ()),
        ("fmi3GetUInt8", fmi3GetUInt8 as *const ()),
        ("fmi3GetInt16", fmi3GetInt16 as *const ()),
        ("fmi3GetUInt16", fmi3GetUInt16 as *const ()),
        ("fmi3GetInt32", fmi3GetInt32 as *const ()),
        ("fmi3GetUInt32", fmi3GetUInt32 as *const ()),
        ("fmi3GetInt64", fmi3GetInt64 as *const ()),
        ("fmi3GetUInt64", fmi3GetUInt64 as *const ()),
        ("fmi3GetBoolean", fmi3GetBoolean as *const ()),
        ("fmi3GetString", fmi3GetString as *const ()),
        ("fmi3GetBinary", fmi3GetBinary as *const ()),
        ("fmi3GetClock", fmi3GetClock as *const ()),
        ("fmi3SetFloat32", fmi3SetFloat32 as *const ()),
        ("fmi3SetFloat64", fmi3SetFloat64 as *const ()),
        ("fmi3SetInt8", fmi3SetInt8 as *const ()),
        ("fmi3SetUInt8", fmi3SetUInt8 as *const ()),
        ("fmi3SetInt16", fmi3SetInt16 as *const ()),
        ("fmi3SetUInt16", fmi3SetUInt16 as *const ()),
        ("fmi3SetInt32", fmi3SetInt32 as *const ()),
        ("fmi3SetUInt32", fmi3SetUInt32 as *const ()),
        ("fmi3SetInt64", fmi3SetInt64 as *const ()),
        ("fmi3SetUInt64", fmi3SetUInt64 as *const ()),
        ("fmi3SetBoolean", fmi3SetBoolean as *const ()),
        ("fmi3SetString", fmi3SetString as *const ()),
        ("fmi3SetBinary", fmi3SetBinary as *const ()),
        ("fmi3SetClock", fmi3SetClock as *const ()),
        (
            "fmi3GetNumberOfVariableDependencies",
            fmi3GetNumberOfVariableDependencies as *const (),
        ),
        (
            "fmi3GetVariableDependencies",
            fmi3GetVariableDependencies as *const (),
        ),
        ("fmi3GetFMUState", fmi3GetFMUState as *const ()),
        ("fmi3SetFMUState", fmi3SetFMUState as *const ()),
        ("fmi3FreeFMUState", fmi3FreeFMUState as *const ()),
        (
            "fmi3SerializedFMUStateSize",
            fmi3SerializedFMUStateSize as *const (),
        ),
        ("fmi3SerializeFMUState", fmi3SerializeFMUState as *const ()),
        (
            "fmi3DeserializeFMUState",
            fmi3DeserializeFMUState as *const (),
        ),
        (
            "fmi3GetDirectionalDerivative",
            fmi3GetDirectionalDerivative as *const (),
        ),
        (
            "fmi3GetAdjointDerivative",
            fmi3GetAdjointDerivative as *const (),
        ),
        (
            "fmi3EnterConfigurationMode",
            fmi3EnterConfigurationMode as *const (),
        ),
        (
            "fmi3ExitConfigurationMode",
            fmi3ExitConfigurationMode as *const (),
        ),
        (
            "fmi3GetIntervalDecimal",
            fmi3GetIntervalDecimal as *const (),
        ),
        (
            "fmi3GetIntervalFraction",
            fmi3GetIntervalFraction as *const (),
        ),
        ("fmi3GetShiftDecimal", fmi3GetShiftDecimal as *const ()),
        ("fmi3GetShiftFraction", fmi3GetShiftFraction as *const ()),
        (
            "fmi3SetIntervalDecimal",
            fmi3SetIntervalDecimal as *const (),
        ),
        (
            "fmi3SetIntervalFraction",
            fmi3SetIntervalFraction as *const (),
        ),
        ("fmi3SetShiftDecimal", fmi3SetShiftDecimal as *const ()),
        ("fmi3SetShiftFraction", fmi3SetShiftFraction as *const ()),
        (
            "fmi3EvaluateDiscreteStates",
            fmi3EvaluateDiscreteStates as *const (),
        ),
        (
            "fmi3UpdateDiscreteStates",
            fmi3UpdateDiscreteStates as *const (),
        ),
        (
            "fmi3EnterContinuousTimeMode",
            fmi3EnterContinuousTimeMode as *const (),
        ),
        (
            "fmi3CompletedIntegratorStep",
            fmi3CompletedIntegratorStep as *const (),
        ),
        ("fmi3SetTime", fmi3SetTime as *const ()),
        (
            "fmi3SetContinuousStates",
            fmi3SetContinuousStates as *const (),
        ),
        (
            "fmi3GetContinuousStateDerivatives",
            fmi3GetContinuousStateDerivatives as *const (),
        ),
        (
            "fmi3GetEventIndicators",
            fmi3GetEventIndicators as *const (),
        ),
        (
            "fmi3GetContinuousStates",
            fmi3GetContinuousStates as *const (),
        ),
        (
            "fmi3GetNominalsOfContinuousStates",
            fmi3GetNominalsOfContinuousStates as *const (),
        ),
        (
            "fmi3GetNumberOfEventIndicators",
            fmi3GetNumberOfEventIndicators as *const (),
        ),
        (
            "fmi3GetNumberOfContinuousStates",
            fmi3GetNumberOfContinuousStates as *const (),
        ),
        ("fmi3EnterStepMode", fmi3EnterStepMode as *const ()),
        (
            "fmi3GetOutputDerivatives",
            fmi3GetOutputDerivatives as *const (),
        ),
        ("fmi3DoStep", fmi3DoStep as *const ()),
        (
            "fmi3ActivateModelPartition",
            fmi3ActivateModelPartition as *const (),
        ),
    ];
    let names: BTreeSet<String> = linked.iter().map(|(name, _)| name.to_string()).collect();
    assert_eq!(names, header);
    assert!(linked.iter().all(|(_, address)| !address.is_null()));
}

#[test]
fn a_run_through_the_exported_symbols() {
    let log = Capture::default();
    let token = token::<ArrayToy>();
    unsafe {
        let version = std::ffi::CStr::from_ptr(fmi3GetVersion());
        assert_eq!(version.to_str(), Ok("3.0"));
        let instance = fmi3InstantiateCoSimulation(
            c"exported".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            ptr::null(),
            0,
            log.environment(),
            Some(capture_log_message),
            None,
        );
        assert!(!instance.is_null(), "{:?}", log.lines());
        assert_eq!(
            fmi3EnterInitializationMode(instance, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(instance), Fmi3Status::Ok);
        let u = [1.0, 2.0, 4.0];
        assert_eq!(
            fmi3SetFloat64(instance, &vr::U, 1, u.as_ptr(), 3),
            Fmi3Status::Ok
        );
        let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, 0.0);
        let status = fmi3DoStep(
            instance,
            0.0,
            0.5,
            FMI3_FALSE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        assert_eq!(status, Fmi3Status::Ok);
        assert_eq!((event, terminate, early, last), (0, 0, 0, 0.5));
        let mut y = [0.0; 3];
        assert_eq!(
            fmi3GetFloat64(instance, &vr::Y, 1, y.as_mut_ptr(), 3),
            Fmi3Status::Ok
        );
        // y += gain · u · h with gain 1, h = 0.5.
        assert_eq!(y, [0.5, 1.0, 2.0]);
        assert_eq!(fmi3SetTime(instance, 1.0), Fmi3Status::Error);
        assert_eq!(fmi3Terminate(instance), Fmi3Status::Ok);
        fmi3FreeInstance(instance);
        let no_name: *const c_char = ptr::null();
        assert!(fmi3InstantiateModelExchange(
            no_name,
            token.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            log.environment(),
            Some(capture_log_message),
        )
        .is_null());
    }
    let lines = log.take();
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines[0].message.starts_with("fmi3SetTime: "));
    assert!(lines[1]
        .message
        .starts_with("fmi3InstantiateModelExchange: "));
}
