//! The symbols `export_fmi2!` defines, called by their C names as a master links them.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr;

use fmi2_support::toy::vr;
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::types::*;

// ----- the exported symbols ----------------------------------------------------------------

pneumatic_platform::export_fmi2!(fmi2_support::toy::Toy);

extern "C" {
    fn fmi2GetTypesPlatform() -> *const c_char;
    fn fmi2GetVersion() -> *const c_char;
    fn fmi2SetDebugLogging(
        c: Fmi2Component,
        on: Fmi2Boolean,
        n: usize,
        categories: *const Fmi2String,
    ) -> Fmi2Status;
    fn fmi2Instantiate(
        name: Fmi2String,
        fmu_type: c_int,
        guid: Fmi2String,
        resources: Fmi2String,
        callbacks: *const Fmi2CallbackFunctions,
        visible: Fmi2Boolean,
        logging_on: Fmi2Boolean,
    ) -> Fmi2Component;
    fn fmi2FreeInstance(c: Fmi2Component);
    fn fmi2SetupExperiment(
        c: Fmi2Component,
        td: Fmi2Boolean,
        tol: f64,
        start: f64,
        sd: Fmi2Boolean,
        stop: f64,
    ) -> Fmi2Status;
    fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status;
    fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status;
    fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status;
    fn fmi2Reset(c: Fmi2Component) -> Fmi2Status;
    fn fmi2GetReal(c: Fmi2Component, vr: *const u32, nvr: usize, value: *mut f64) -> Fmi2Status;
    fn fmi2GetInteger(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *mut c_int,
    ) -> Fmi2Status;
    fn fmi2GetBoolean(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *mut c_int,
    ) -> Fmi2Status;
    fn fmi2GetString(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *mut Fmi2String,
    ) -> Fmi2Status;
    fn fmi2SetReal(c: Fmi2Component, vr: *const u32, nvr: usize, value: *const f64) -> Fmi2Status;
    fn fmi2SetInteger(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *const c_int,
    ) -> Fmi2Status;
    fn fmi2SetBoolean(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *const c_int,
    ) -> Fmi2Status;
    fn fmi2SetString(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        value: *const Fmi2String,
    ) -> Fmi2Status;
    fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status;
    fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status;
    fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status;
    fn fmi2SerializedFMUstateSize(
        c: Fmi2Component,
        state: Fmi2FmuState,
        size: *mut usize,
    ) -> Fmi2Status;
    fn fmi2SerializeFMUstate(
        c: Fmi2Component,
        state: Fmi2FmuState,
        bytes: *mut Fmi2Byte,
        size: usize,
    ) -> Fmi2Status;
    fn fmi2DeSerializeFMUstate(
        c: Fmi2Component,
        bytes: *const Fmi2Byte,
        size: usize,
        state: *mut Fmi2FmuState,
    ) -> Fmi2Status;
    fn fmi2GetDirectionalDerivative(
        c: Fmi2Component,
        unknown: *const u32,
        n_unknown: usize,
        known: *const u32,
        n_known: usize,
        dv_known: *const f64,
        dv_unknown: *mut f64,
    ) -> Fmi2Status;
    fn fmi2SetRealInputDerivatives(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        order: *const c_int,
        value: *const f64,
    ) -> Fmi2Status;
    fn fmi2GetRealOutputDerivatives(
        c: Fmi2Component,
        vr: *const u32,
        nvr: usize,
        order: *const c_int,
        value: *mut f64,
    ) -> Fmi2Status;
    fn fmi2DoStep(c: Fmi2Component, t: f64, h: f64, no_set_prior: Fmi2Boolean) -> Fmi2Status;
    fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status;
    fn fmi2GetStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status;
    fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status;
    fn fmi2GetIntegerStatus(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status;
    fn fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status;
    fn fmi2GetStringStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Fmi2Status;
}

#[test]
fn the_macro_exports_every_fmi2_symbol() {
    let symbols: [*const c_void; 34] = [
        fmi2GetTypesPlatform as *const c_void,
        fmi2GetVersion as *const c_void,
        fmi2SetDebugLogging as *const c_void,
        fmi2Instantiate as *const c_void,
        fmi2FreeInstance as *const c_void,
        fmi2SetupExperiment as *const c_void,
        fmi2EnterInitializationMode as *const c_void,
        fmi2ExitInitializationMode as *const c_void,
        fmi2Terminate as *const c_void,
        fmi2Reset as *const c_void,
        fmi2GetReal as *const c_void,
        fmi2GetInteger as *const c_void,
        fmi2GetBoolean as *const c_void,
        fmi2GetString as *const c_void,
        fmi2SetReal as *const c_void,
        fmi2SetInteger as *const c_void,
        fmi2SetBoolean as *const c_void,
        fmi2SetString as *const c_void,
        fmi2GetFMUstate as *const c_void,
        fmi2SetFMUstate as *const c_void,
        fmi2FreeFMUstate as *const c_void,
        fmi2SerializedFMUstateSize as *const c_void,
        fmi2SerializeFMUstate as *const c_void,
        fmi2DeSerializeFMUstate as *const c_void,
        fmi2GetDirectionalDerivative as *const c_void,
        fmi2SetRealInputDerivatives as *const c_void,
        fmi2GetRealOutputDerivatives as *const c_void,
        fmi2DoStep as *const c_void,
        fmi2CancelStep as *const c_void,
        fmi2GetStatus as *const c_void,
        fmi2GetRealStatus as *const c_void,
        fmi2GetIntegerStatus as *const c_void,
        fmi2GetBooleanStatus as *const c_void,
        fmi2GetStringStatus as *const c_void,
    ];
    assert!(symbols.iter().all(|s| !s.is_null()));

    // A short simulation through the exported names, as a master sees them.
    let capture = Capture::default();
    let callbacks = capturing_callbacks(&capture);
    let guid = toy_guid();
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
        let c = fmi2Instantiate(
            c"m".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            RESOURCES.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetDebugLogging(c, 0, 0, ptr::null()), Fmi2Status::Ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2SetReal(c, &vr::U, 1, &2.0), Fmi2Status::Ok);
        assert_eq!(fmi2SetInteger(c, &vr::INCREMENT, 1, &2), Fmi2Status::Ok);
        assert_eq!(
            fmi2SetBoolean(c, &vr::ENABLED, 1, &FMI2_TRUE),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2SetString(c, ptr::null(), 0, ptr::null()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let mut state: Fmi2FmuState = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        let mut size = 0;
        assert_eq!(
            fmi2SerializedFMUstateSize(c, state, &mut size),
            Fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2DoStep(c, 0.0, H, 1), Fmi2Status::Ok);
        let (mut x, mut n, mut enabled) = (0.0, 0, 0);
        assert_eq!(fmi2GetReal(c, &vr::X, 1, &mut x), Fmi2Status::Ok);
        assert_eq!(fmi2GetInteger(c, &vr::STEPS, 1, &mut n), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetBoolean(c, &vr::ENABLED, 1, &mut enabled),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2GetString(c, ptr::null(), 0, ptr::null_mut()),
            Fmi2Status::Ok
        );
        assert_eq!((x, n, enabled), (H * 2.5, 2, FMI2_TRUE));
        let mut restored: Fmi2FmuState = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), size, &mut restored),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(c, restored), Fmi2Status::Ok);
        let mut time = 1.0;
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut time),
            Fmi2Status::Ok
        );
        assert_eq!(time, 0.0);
        let mut terminated = 1;
        assert_eq!(
            fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut terminated),
            Fmi2Status::Ok
        );
        assert_eq!(terminated, FMI2_FALSE);
        let mut status = Fmi2Status::Ok;
        assert_eq!(
            fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut status),
            Fmi2Status::Discard
        );
        assert_eq!(
            fmi2GetIntegerStatus(c, FMI2_DO_STEP_STATUS, &mut n),
            Fmi2Status::Error
        );
        let mut text: Fmi2String = ptr::null();
        assert_eq!(
            fmi2GetStringStatus(c, FMI2_PENDING_STATUS, &mut text),
            Fmi2Status::Discard
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut()
            ),
            Fmi2Status::Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null()),
            Fmi2Status::Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null_mut()),
            Fmi2Status::Error
        );
        assert_eq!(fmi2CancelStep(c), Fmi2Status::Error);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), Fmi2Status::Ok);
        assert_eq!(fmi2FreeFMUstate(c, &mut restored), Fmi2Status::Ok);
        assert_eq!(fmi2Terminate(c), Fmi2Status::Ok);
        assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
    let messages: Vec<String> = capture.take().into_iter().map(|l| l.message).collect();
    let expected = [
        "fmi2GetIntegerStatus: status kind fmi2DoStepStatus is not of type fmi2Integer",
        "fmi2GetDirectionalDerivative: this capability is not provided by the FMU (providesDirectionalDerivative=\"false\")",
        "fmi2SetRealInputDerivatives: this capability is not provided by the FMU (canInterpolateInputs=\"false\")",
        "fmi2GetRealOutputDerivatives: this capability is not provided by the FMU (maxOutputDerivativeOrder=\"0\")",
        "fmi2CancelStep: illegal call sequence (state StepComplete): there is never a step to cancel",
    ];
    assert_eq!(messages.len(), expected.len(), "{messages:?}");
    for (message, expected) in messages.iter().zip(expected) {
        assert!(
            message.starts_with(expected),
            "{message:?} is not {expected:?}"
        );
    }
}
