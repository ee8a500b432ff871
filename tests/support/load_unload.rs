//! Load/unload cycles of an FMU library, as a master that simulates one run per load does
//! (fmpy's `simulate_fmu`): dlopen, fmi2Instantiate (fmi3InstantiateCoSimulation for an
//! FMI 3.0 library), one initialized step, fmi2FreeInstance (fmi3FreeInstance), dlclose. Whatever the library builds at run time and keeps past its last instance stays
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
use pneumatic_platform::fmi::fmi3::abi::instantiation_token;
use pneumatic_platform::fmi::fmi3::types::{Fmi3LogMessageCallback, Fmi3Status};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

use super::fmi_host::{capturing_callbacks, library_path, status_name, LogSink, OK};

type Component = *mut c_void;

/// Which standard's functions a library exports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// One FMU library and what instantiating its model takes.
pub struct Subject {
    /// The model identifier, with " (FMI 3.0)" for an FMI 3.0 library.
    pub model: String,
    pub path: PathBuf,
    pub standard: Standard,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0).
    guid: CString,
    step_size: f64,
}

impl Subject {
    pub fn of<M: FmuModel>(library: &str) -> Self {
        Subject {
            model: M::MODEL_IDENTIFIER.to_owned(),
            path: library_path(library),
            standard: Standard::Fmi2,
            guid: CString::new(model_guid::<M>().expect("model description")).expect("guid"),
            step_size: M::default_experiment().step_size,
        }
    }

    /// The FMI 3.0 library `library` of model `M`.
    pub fn of_fmi3<M: FmuModel>(library: &str) -> Self {
        Subject {
            model: format!("{} (FMI 3.0)", M::MODEL_IDENTIFIER),
            path: library_path(library),
            standard: Standard::Fmi3,
            guid: CString::new(instantiation_token::<M>().expect("token")).expect("token"),
            step_size: M::default_experiment().step_size,
        }
    }
}

/// The ten FMU libraries of the host's release build: five FMI 2.0, five FMI 3.0.
pub fn subjects() -> Vec<Subject> {
    vec![
        Subject::of::<PlantFmu>("pneumatic_platform_fmu"),
        Subject::of::<ControllerFmu>("cascade_controller_fmu"),
        Subject::of::<MotionSystemFmu>("motion_system_fmu"),
        Subject::of::<CueingFmu>("motion_cueing_fmu"),
        Subject::of::<CueingChainFmu>("cueing_chain_fmu"),
        Subject::of_fmi3::<PlantFmu>("pneumatic_platform_fmi3"),
        Subject::of_fmi3::<ControllerFmu>("cascade_controller_fmi3"),
        Subject::of_fmi3::<MotionSystemFmu>("motion_system_fmi3"),
        Subject::of_fmi3::<CueingFmu>("motion_cueing_fmi3"),
        Subject::of_fmi3::<CueingChainFmu>("cueing_chain_fmi3"),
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
    match subject.standard {
        Standard::Fmi2 => cycle_fmi2(subject),
        Standard::Fmi3 => cycle_fmi3(subject),
    }
}

fn cycle_fmi2(subject: &Subject) {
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

/// The FMI 3.0 log callback of the cycles: discards (the statuses say what failed).
unsafe extern "C" fn ignore_log(
    _environment: *mut c_void,
    _status: Fmi3Status,
    _category: *const c_char,
    _message: *const c_char,
) {
}

fn check3(subject: &Subject, call: &str, status: Fmi3Status) {
    assert_eq!(
        status,
        Fmi3Status::Ok,
        "{}: {call} returned {status:?}",
        subject.model
    );
}

/// [`cycle`] of an FMI 3.0 library.
fn cycle_fmi3(subject: &Subject) {
    type Instance = *mut c_void;
    unsafe {
        let handle = open(&subject.path);
        let instantiate: unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            u8,
            u8,
            u8,
            u8,
            *const u32,
            usize,
            *mut c_void,
            Option<Fmi3LogMessageCallback>,
            *const c_void,
        ) -> Instance = symbol(handle, "fmi3InstantiateCoSimulation");
        let enter: unsafe extern "C" fn(Instance, u8, f64, f64, u8, f64) -> Fmi3Status =
            symbol(handle, "fmi3EnterInitializationMode");
        let exit: unsafe extern "C" fn(Instance) -> Fmi3Status =
            symbol(handle, "fmi3ExitInitializationMode");
        #[allow(clippy::type_complexity)]
        let do_step: unsafe extern "C" fn(
            Instance,
            f64,
            f64,
            u8,
            *mut u8,
            *mut u8,
            *mut u8,
            *mut f64,
        ) -> Fmi3Status = symbol(handle, "fmi3DoStep");
        let terminate: unsafe extern "C" fn(Instance) -> Fmi3Status =
            symbol(handle, "fmi3Terminate");
        let free: unsafe extern "C" fn(Instance) = symbol(handle, "fmi3FreeInstance");

        let instance = instantiate(
            c"cycle".as_ptr(),
            subject.guid.as_ptr(),
            c"file:///tmp/".as_ptr(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(ignore_log),
            std::ptr::null(),
        );
        assert!(
            !instance.is_null(),
            "{}: fmi3InstantiateCoSimulation failed",
            subject.model
        );
        check3(
            subject,
            "fmi3EnterInitializationMode",
            enter(instance, 0, 0.0, 0.0, 0, 0.0),
        );
        check3(subject, "fmi3ExitInitializationMode", exit(instance));
        let (mut event, mut stop, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
        check3(
            subject,
            "fmi3DoStep",
            do_step(
                instance,
                0.0,
                subject.step_size,
                1,
                &mut event,
                &mut stop,
                &mut early,
                &mut last,
            ),
        );
        check3(subject, "fmi3Terminate", terminate(instance));
        free(instance);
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
