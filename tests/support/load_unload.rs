//! Load/unload cycles of an FMU library, as a master that simulates one run per load does
//! (fmpy's `simulate_fmu`): dlopen, fmi2Instantiate, one initialized step, fmi2FreeInstance,
//! dlclose. Whatever the library builds at run time and keeps past its last instance stays
//! in the process once the library is gone, so a run of cycles shows it as resident memory
//! that grows with every cycle, and valgrind shows it as lost after one.
//!
//! Shared by `tests/load_unload.rs` (2,000 cycles, resident growth) and
//! `examples/load_unload.rs` (the valgrind run of `scripts/memcheck`) through `#[path]`.
//! Linux only: it reads `/proc/self/statm`.
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};

use super::fmi_host::{capturing_callbacks, library_path, status_name, LogSink, OK};

type Component = *mut c_void;

/// One FMU library and what instantiating its model takes.
pub struct Subject {
    pub model: &'static str,
    pub path: PathBuf,
    guid: CString,
    step_size: f64,
}

impl Subject {
    pub fn of<M: FmuModel>(library: &str) -> Self {
        Subject {
            model: M::MODEL_IDENTIFIER,
            path: library_path(library),
            guid: CString::new(model_guid::<M>().expect("model description")).expect("guid"),
            step_size: M::default_experiment().step_size,
        }
    }
}

/// The four FMU libraries of the host's release build.
pub fn subjects() -> Vec<Subject> {
    vec![
        Subject::of::<PlantFmu>("pneumatic_platform_fmu"),
        Subject::of::<ControllerFmu>("cascade_controller_fmu"),
        Subject::of::<MotionSystemFmu>("motion_system_fmu"),
        Subject::of::<CueingFmu>("motion_cueing_fmu"),
    ]
}

unsafe fn symbol<T: Copy>(handle: *mut c_void, name: &str) -> T {
    let c_name = CString::new(name).expect("symbol name");
    let pointer = libc::dlsym(handle, c_name.as_ptr());
    assert!(!pointer.is_null(), "symbol {name} is not exported");
    std::mem::transmute_copy(&pointer)
}

fn check(subject: &Subject, call: &str, status: c_int, log: &LogSink) {
    assert_eq!(
        status,
        OK,
        "{}: {call} returned {}: {:?}",
        subject.model,
        status_name(status),
        log.lines.lock().map(|l| l.clone()).unwrap_or_default()
    );
}

/// One cycle: load, instantiate, initialize, one step of the default size, terminate,
/// free, unload. Panics on any failed call, and if the library cannot be closed.
pub fn cycle(subject: &Subject) {
    let log = LogSink::default();
    let callbacks = capturing_callbacks(&log);
    let name = CString::new("cycle").expect("name");
    let resources = CString::new("file:///tmp/").expect("uri");
    unsafe {
        let handle = open(&subject.path);
        let instantiate: unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const super::fmi_host::CallbackFunctions,
            c_int,
            c_int,
        ) -> Component = symbol(handle, "fmi2Instantiate");
        let setup: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int =
            symbol(handle, "fmi2SetupExperiment");
        let enter: unsafe extern "C" fn(Component) -> c_int =
            symbol(handle, "fmi2EnterInitializationMode");
        let exit: unsafe extern "C" fn(Component) -> c_int =
            symbol(handle, "fmi2ExitInitializationMode");
        let do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int =
            symbol(handle, "fmi2DoStep");
        let terminate: unsafe extern "C" fn(Component) -> c_int = symbol(handle, "fmi2Terminate");
        let free: unsafe extern "C" fn(Component) = symbol(handle, "fmi2FreeInstance");

        let component = instantiate(
            name.as_ptr(),
            1,
            subject.guid.as_ptr(),
            resources.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(
            !component.is_null(),
            "{}: fmi2Instantiate failed",
            subject.model
        );
        check(
            subject,
            "fmi2SetupExperiment",
            setup(component, 0, 0.0, 0.0, 0, 0.0),
            &log,
        );
        check(
            subject,
            "fmi2EnterInitializationMode",
            enter(component),
            &log,
        );
        check(subject, "fmi2ExitInitializationMode", exit(component), &log);
        check(
            subject,
            "fmi2DoStep",
            do_step(component, 0.0, subject.step_size, 1),
            &log,
        );
        check(subject, "fmi2Terminate", terminate(component), &log);
        free(component);
        assert_eq!(
            libc::dlclose(handle),
            0,
            "{}: dlclose: {:?}",
            subject.model,
            CStr::from_ptr(libc::dlerror())
        );
    }
}

unsafe fn open(path: &Path) -> *mut c_void {
    assert!(
        path.exists(),
        "{} is missing: run `cargo build --release --workspace` first",
        path.display()
    );
    let c_path = CString::new(path.to_str().expect("utf-8 path")).expect("path");
    let handle = libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
    assert!(
        !handle.is_null(),
        "dlopen {}: {:?}",
        path.display(),
        CStr::from_ptr(libc::dlerror())
    );
    handle
}

/// Whether the library is still mapped after its cycle (dlopen with RTLD_NOLOAD finds it
/// only then): a library that cannot be unloaded would hide what it leaves behind.
pub fn is_loaded(path: &Path) -> bool {
    let c_path = CString::new(path.to_str().expect("utf-8 path")).expect("path");
    unsafe {
        let handle = libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD);
        if handle.is_null() {
            false
        } else {
            libc::dlclose(handle);
            true
        }
    }
}

/// This process's resident memory in bytes (`/proc/self/statm`, second field, in pages).
pub fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|field| field.parse().ok())
        .expect("resident pages in /proc/self/statm");
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    pages * page as u64
}

/// Resident growth over `cycles` cycles of `subject`, after a few cycles that let the
/// process reach its steady state (the dynamic loader's and the allocator's own caches).
pub fn resident_growth(subject: &Subject, cycles: usize) -> i64 {
    for _ in 0..20 {
        cycle(subject);
    }
    let before = resident_bytes();
    for _ in 0..cycles {
        cycle(subject);
    }
    resident_bytes() as i64 - before as i64
}
