//! fmi2Instantiate: what it refuses, callbacks, resource locations.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::ffi::{c_char, c_int};
use std::ptr;

use fmi2_support::toy::{Other, Toy};
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::fmi2::types::*;

// ----- instantiation ---------------------------------------------------------------------

#[test]
fn instantiation_refuses_what_it_cannot_serve() {
    let capture = Capture::default();
    let callbacks = capturing_callbacks(&capture);
    let guid = toy_guid();
    let cases: [(*const c_char, c_int, *const c_char, &str); 6] = [
        (c"a".as_ptr(), FMI2_CO_SIMULATION, c"{wrong}".as_ptr(), ""),
        (
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            ptr::null(),
            "fmi2Instantiate: fmuGUID is NULL",
        ),
        (
            c"a".as_ptr(),
            FMI2_MODEL_EXCHANGE,
            guid.as_ptr(),
            "fmi2Instantiate: this FMU supports Co-Simulation only",
        ),
        (
            c"a".as_ptr(),
            7,
            guid.as_ptr(),
            "fmi2Instantiate: fmuType = 7 is not an fmi2Type",
        ),
        (
            ptr::null(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            "fmi2Instantiate: instanceName is NULL or empty",
        ),
        (
            c"".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            "fmi2Instantiate: instanceName is NULL or empty",
        ),
    ];
    for (name, fmu_type, guid_arg, message) in cases {
        let c = instantiate_toy(
            name,
            fmu_type,
            guid_arg,
            RESOURCES.as_ptr(),
            &callbacks,
            FMI2_FALSE,
        );
        assert!(c.is_null());
        let lines = capture.take();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert_eq!(lines[0].status, Fmi2Status::Error as c_int);
        if message.is_empty() {
            assert_eq!(
                lines[0].message,
                format!(
                    "fmi2Instantiate: wrong GUID: expected {}, got {{wrong}}",
                    model_guid::<Toy>().expect("toy description")
                )
            );
        } else {
            assert!(
                lines[0].message.starts_with(message),
                "{:?}",
                lines[0].message
            );
        }
    }
    // Another model's GUID is wrong too.
    let other =
        std::ffi::CString::new(model_guid::<Other>().expect("other description")).expect("no NUL");
    assert!(instantiate_toy(
        c"a".as_ptr(),
        FMI2_CO_SIMULATION,
        other.as_ptr(),
        RESOURCES.as_ptr(),
        &callbacks,
        0
    )
    .is_null());
}

#[test]
fn instantiation_without_callbacks_or_logger_works_silently() {
    let guid = toy_guid();
    let no_logger = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: ptr::null_mut(),
    };
    for callbacks in [ptr::null(), &no_logger as *const Fmi2CallbackFunctions] {
        let c = instantiate_toy(
            c"quiet".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            ptr::null(),
            callbacks,
            FMI2_TRUE,
        );
        assert!(!c.is_null());
        unsafe {
            assert_eq!(
                abi::fmi2_setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
                Fmi2Status::Ok
            );
            assert_eq!(
                abi::fmi2_enter_initialization_mode::<Toy>(c),
                Fmi2Status::Ok
            );
            assert_eq!(abi::fmi2_exit_initialization_mode::<Toy>(c), Fmi2Status::Ok);
            assert_eq!(abi::fmi2_do_step::<Toy>(c, 0.0, H, 1), Fmi2Status::Ok);
            assert_eq!(abi::fmi2_do_step::<Toy>(c, 5.0, H, 1), Fmi2Status::Error);
            assert_eq!(
                abi::fmi2_enter_initialization_mode::<Toy>(c),
                Fmi2Status::Error
            );
            abi::fmi2_free_instance::<Toy>(c);
        }
    }
    // Instantiation failures without a logger: NULL, no crash.
    assert!(instantiate_toy(
        c"q".as_ptr(),
        FMI2_CO_SIMULATION,
        c"{x}".as_ptr(),
        ptr::null(),
        ptr::null(),
        0
    )
    .is_null());
}

#[test]
fn resource_locations_are_accepted_with_a_warning_at_worst() {
    let guid = toy_guid();
    let cases: [(*const c_char, Option<&str>); 7] = [
        (c"file:///tmp/toy/resources".as_ptr(), None),
        (c"file:///tmp/toy/resources/".as_ptr(), None),
        (c"file://localhost/tmp/my%20toy/resources".as_ptr(), None),
        (c"file:/tmp/toy/resources".as_ptr(), None),
        (
            ptr::null(),
            Some(
                "fmi2Instantiate: no resource location given (NULL); continuing without resources",
            ),
        ),
        (
            c"http://example.org/toy".as_ptr(),
            Some("fmi2Instantiate: the resource location is not a file:// URI"),
        ),
        (
            c"file:///tmp/%zz".as_ptr(),
            Some("fmi2Instantiate: the resource location has an invalid %-escape"),
        ),
    ];
    for (location, warning) in cases {
        let capture = Capture::default();
        let callbacks = capturing_callbacks(&capture);
        let c = instantiate_toy(
            c"r".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            location,
            &callbacks,
            FMI2_TRUE,
        );
        assert!(!c.is_null());
        let lines = capture.take();
        unsafe { abi::fmi2_free_instance::<Toy>(c) };
        match warning {
            None => {
                assert_eq!(lines.len(), 1, "{lines:?}");
                assert!(lines[0].message.contains("resources at /tmp/"), "{lines:?}");
            }
            Some(text) => {
                assert_eq!(lines[0].status, Fmi2Status::Warning as c_int);
                assert!(lines[0].message.starts_with(text), "{:?}", lines[0].message);
                assert!(
                    lines[1].message.ends_with("resources at (none)"),
                    "{:?}",
                    lines[1].message
                );
            }
        }
    }
}
