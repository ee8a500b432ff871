//! A minimal FMI 2.0 host for tests, benchmarks and the memcheck run: it loads a packaged
//! FMU library (dlopen, or LoadLibraryW on Windows) and calls its exported C functions, as
//! an FMI master does.
//!
//! Shared by `tests/`, `benches/` and `examples/` through `#[path]`; each user takes what it
//! needs, so unused items are allowed. It also compiles for `x86_64-pc-windows-gnu`, so the
//! C-ABI tests run against the win64 DLLs under wine (`scripts/test-platforms`).
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::{FmuModel, Variable};

pub type Component = *mut c_void;
pub type FmuState = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// The logger as our FMUs call it: always with format "%s" and the message as the one
/// vararg. A fixed-argument function called through the variadic pointer type receives its
/// arguments where it looks for them on both x86-64 conventions these tests run on: System V
/// (six integer registers) and Windows x64 (four registers, the rest in the same stack
/// slots as a variadic call's).
type FixedLogger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<FixedLogger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

/// Messages one instance logged, as `(status, category, message)`.
#[derive(Default)]
pub struct LogSink {
    pub lines: Mutex<Vec<(Status, String, String)>>,
}

unsafe extern "C" fn capture(
    env: *mut c_void,
    _instance: *const c_char,
    status: Status,
    category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let sink = &*(env as *const LogSink);
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    if let Ok(mut lines) = sink.lines.lock() {
        lines.push((status, text(category), text(message)));
    }
}

unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    libc::calloc(n, size)
}

unsafe extern "C" fn free(p: *mut c_void) {
    libc::free(p)
}

macro_rules! functions {
    ($($field:ident : $name:literal => $ty:ty),* $(,)?) => {
        /// The fmi2 functions of one loaded FMU library.
        pub struct Library {
            $(pub $field: $ty,)*
            /// `(modelIdentifier, GUID)` once computed: rendering the description for the
            /// GUID costs more than instantiating.
            guid: std::sync::OnceLock<(&'static str, String)>,
        }
        impl Library {
            unsafe fn resolve(handle: *mut c_void) -> Self {
                Self { $($field: symbol(handle, $name),)* guid: std::sync::OnceLock::new() }
            }
        }
    };
}

functions! {
    get_types_platform: "fmi2GetTypesPlatform" => unsafe extern "C" fn() -> *const c_char,
    get_version: "fmi2GetVersion" => unsafe extern "C" fn() -> *const c_char,
    set_debug_logging: "fmi2SetDebugLogging" => unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status,
    get_boolean: "fmi2GetBoolean" => unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    set_boolean: "fmi2SetBoolean" => unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    get_string: "fmi2GetString" => unsafe extern "C" fn(Component, *const c_uint, usize, *mut *const c_char) -> Status,
    set_string: "fmi2SetString" => unsafe extern "C" fn(Component, *const c_uint, usize, *const *const c_char) -> Status,
    get_directional_derivative: "fmi2GetDirectionalDerivative" => unsafe extern "C" fn(Component, *const c_uint, usize, *const c_uint, usize, *const f64, *mut f64) -> Status,
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int, *const f64) -> Status,
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int, *mut f64) -> Status,
    cancel_step: "fmi2CancelStep" => unsafe extern "C" fn(Component) -> Status,
    get_status: "fmi2GetStatus" => unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    get_real_status: "fmi2GetRealStatus" => unsafe extern "C" fn(Component, c_int, *mut f64) -> Status,
    get_integer_status: "fmi2GetIntegerStatus" => unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    get_boolean_status: "fmi2GetBooleanStatus" => unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status,
    get_string_status: "fmi2GetStringStatus" => unsafe extern "C" fn(Component, c_int, *mut *const c_char) -> Status,
    instantiate: "fmi2Instantiate" => unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component,
    free_instance: "fmi2FreeInstance" => unsafe extern "C" fn(Component),
    setup_experiment: "fmi2SetupExperiment" => unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    enter_initialization_mode: "fmi2EnterInitializationMode" => unsafe extern "C" fn(Component) -> Status,
    exit_initialization_mode: "fmi2ExitInitializationMode" => unsafe extern "C" fn(Component) -> Status,
    terminate: "fmi2Terminate" => unsafe extern "C" fn(Component) -> Status,
    reset: "fmi2Reset" => unsafe extern "C" fn(Component) -> Status,
    get_real: "fmi2GetReal" => unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status,
    set_real: "fmi2SetReal" => unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status,
    get_integer: "fmi2GetInteger" => unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    set_integer: "fmi2SetInteger" => unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    do_step: "fmi2DoStep" => unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    get_fmu_state: "fmi2GetFMUstate" => unsafe extern "C" fn(Component, *mut FmuState) -> Status,
    set_fmu_state: "fmi2SetFMUstate" => unsafe extern "C" fn(Component, FmuState) -> Status,
    free_fmu_state: "fmi2FreeFMUstate" => unsafe extern "C" fn(Component, *mut FmuState) -> Status,
    serialized_size: "fmi2SerializedFMUstateSize" => unsafe extern "C" fn(Component, FmuState, *mut usize) -> Status,
    serialize: "fmi2SerializeFMUstate" => unsafe extern "C" fn(Component, FmuState, *mut c_char, usize) -> Status,
    deserialize: "fmi2DeSerializeFMUstate" => unsafe extern "C" fn(Component, *const c_char, usize, *mut FmuState) -> Status,
}

/// The exported function `name` of the library at `handle` (also used by `fmi3_host.rs`).
pub unsafe fn symbol<T: Copy>(handle: *mut c_void, name: &str) -> T {
    let c_name = CString::new(name).expect("symbol name");
    let pointer = os::symbol(handle, &c_name);
    assert!(!pointer.is_null(), "symbol {name} is not exported");
    std::mem::transmute_copy(&pointer)
}

/// Loading a shared library and finding its symbols: dlopen/dlsym.
#[cfg(unix)]
pub mod os {
    use std::ffi::{c_void, CStr, CString};
    use std::path::Path;

    pub const LIBRARY_PREFIX: &str = "lib";
    pub const LIBRARY_SUFFIX: &str = ".so";
    pub const BUILD_FIRST: &str = "run `cargo build --release --workspace` first";

    /// The cdylibs of the host's release build, the ones the Rust tests share.
    pub fn library_dir() -> std::path::PathBuf {
        super::target_dir().join("release")
    }

    pub unsafe fn open(path: &Path) -> Result<*mut c_void, String> {
        let c_path = CString::new(path.to_str().expect("utf-8 path")).expect("path");
        let handle = libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
        if handle.is_null() {
            Err(format!("{:?}", CStr::from_ptr(libc::dlerror())))
        } else {
            Ok(handle)
        }
    }

    pub unsafe fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        libc::dlsym(handle, name.as_ptr())
    }
}

/// Loading a DLL and finding its exports: LoadLibraryW/GetProcAddress.
#[cfg(windows)]
pub mod os {
    use std::ffi::{c_char, c_void, CStr};
    use std::os::windows::ffi::OsStrExt;
    use std::path::{Path, PathBuf};

    pub const LIBRARY_PREFIX: &str = "";
    pub const LIBRARY_SUFFIX: &str = ".dll";
    pub const BUILD_FIRST: &str = "build the win64 DLLs first: `cargo run --release -p fmu-build`";

    #[link(name = "kernel32")]
    extern "system" {
        fn LoadLibraryW(name: *const u16) -> *mut c_void;
        fn GetProcAddress(module: *mut c_void, name: *const c_char) -> *mut c_void;
        fn GetLastError() -> u32;
    }

    /// The DLLs built beside this executable: cargo puts a test or an example in
    /// `<target>/<triple>/<profile>/deps` (or `examples`), and the cdylibs of the same build
    /// in `<target>/<triple>/<profile>`. The target directory the test was compiled in is a
    /// Linux path, which this process (under wine) would have to translate.
    pub fn library_dir() -> PathBuf {
        let exe = std::env::current_exe().expect("current_exe");
        exe.parent()
            .and_then(Path::parent)
            .expect("the executable is two levels below its build directory")
            .to_path_buf()
    }

    pub unsafe fn open(path: &Path) -> Result<*mut c_void, String> {
        let wide: Vec<u16> = path.as_os_str().encode_wide().chain([0]).collect();
        let handle = LoadLibraryW(wide.as_ptr());
        if handle.is_null() {
            Err(format!("LoadLibraryW failed, error {}", GetLastError()))
        } else {
            Ok(handle)
        }
    }

    pub unsafe fn symbol(handle: *mut c_void, name: &CStr) -> *mut c_void {
        GetProcAddress(handle, name.as_ptr())
    }
}

pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// The file of cdylib `name` (`pneumatic_platform_fmu`, …) in the build these tests use: on
/// Linux `lib<name>.so` of the host's release build, on Windows `<name>.dll` beside the
/// test executable.
pub fn library_path(name: &str) -> PathBuf {
    os::library_dir().join(format!(
        "{}{name}{}",
        os::LIBRARY_PREFIX,
        os::LIBRARY_SUFFIX
    ))
}

impl Library {
    /// Loads cdylib `name` from the build these tests use ([`library_path`]).
    pub fn load(name: &str) -> Self {
        let path = library_path(name);
        assert!(
            path.exists(),
            "{} is missing: {}",
            path.display(),
            os::BUILD_FIRST
        );
        Self::load_path(&path)
    }

    /// Loads the FMU library at `path` (for instance a binary unpacked from an FMU).
    pub fn load_path(path: &Path) -> Self {
        unsafe {
            let handle = os::open(path).unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
            Self::resolve(handle)
        }
    }

    /// The GUID of model `M`, the model of this library.
    pub fn guid_of<M: FmuModel>(&self) -> String {
        let (identifier, guid) = self.guid.get_or_init(|| {
            let guid = model_guid::<M>().expect("model description");
            (M::MODEL_IDENTIFIER, guid)
        });
        if *identifier == M::MODEL_IDENTIFIER {
            guid.clone()
        } else {
            model_guid::<M>().expect("model description")
        }
    }

    pub fn plant() -> Self {
        Self::load("pneumatic_platform_fmu")
    }

    pub fn controller() -> Self {
        Self::load("cascade_controller_fmu")
    }

    pub fn motion_system() -> Self {
        Self::load("motion_system_fmu")
    }
}

/// Value references of `names` in model `M`.
pub fn value_references<M: FmuModel>(names: &[&str]) -> Vec<c_uint> {
    let variables: &[Variable<M>] = M::variables();
    names
        .iter()
        .map(|name| {
            variables
                .iter()
                .position(|v| v.name == *name)
                .unwrap_or_else(|| panic!("{} has no variable {name}", M::MODEL_IDENTIFIER))
                as c_uint
        })
        .collect()
}

/// One FMU instance with its own log sink.
pub struct Instance<'a> {
    pub library: &'a Library,
    pub component: Component,
    pub log: Box<LogSink>,
    callbacks: Box<CallbackFunctions>,
}

/// Callbacks whose logger appends to `sink`, which must outlive every instance given them.
pub fn capturing_callbacks(sink: &LogSink) -> CallbackFunctions {
    CallbackFunctions {
        logger: Some(capture),
        allocate_memory: Some(calloc),
        free_memory: Some(free),
        step_finished: None,
        component_environment: sink as *const LogSink as *mut c_void,
    }
}

/// fmi2Status values named, for messages.
pub fn status_name(status: Status) -> &'static str {
    match status {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        _ => "(not an fmi2Status)",
    }
}

/// fmi2StatusKind values.
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

impl<'a> Instance<'a> {
    /// fmi2Instantiate with the model's GUID and a capturing logger.
    pub fn new<M: FmuModel>(library: &'a Library, name: &str) -> Self {
        let log = Box::<LogSink>::default();
        let callbacks = Box::new(capturing_callbacks(&log));
        let name = CString::new(name).expect("name");
        let guid = CString::new(library.guid_of::<M>()).expect("guid");
        let resources = CString::new("file:///tmp/").expect("uri");
        let component = unsafe {
            (library.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(
            !component.is_null(),
            "fmi2Instantiate of {} failed",
            M::MODEL_IDENTIFIER
        );
        Self {
            library,
            component,
            log,
            callbacks,
        }
    }

    /// Instantiated → setup at t = 0 → initialization mode → `set` → step mode.
    pub fn initialized<M: FmuModel>(
        library: &'a Library,
        name: &str,
        set: impl FnOnce(&Self),
    ) -> Self {
        let mut set = Some(set);
        Self::initialized_with::<M>(library, name, |instance, phase| {
            if phase == InitPhase::InitializationMode {
                if let Some(set) = set.take() {
                    set(instance);
                }
            }
        })
    }

    /// As [`Instance::initialized`], with `setup` called once in Instantiated (after
    /// fmi2SetupExperiment) and once in initialization mode.
    pub fn initialized_with<M: FmuModel>(
        library: &'a Library,
        name: &str,
        mut setup: impl FnMut(&Self, InitPhase),
    ) -> Self {
        let instance = Self::new::<M>(library, name);
        unsafe {
            assert_eq!(
                (library.setup_experiment)(instance.component, 0, 0.0, 0.0, 0, 0.0),
                OK
            );
            setup(&instance, InitPhase::Instantiated);
            assert_eq!((library.enter_initialization_mode)(instance.component), OK);
            setup(&instance, InitPhase::InitializationMode);
            assert_eq!(
                (library.exit_initialization_mode)(instance.component),
                OK,
                "fmi2ExitInitializationMode: {:?}",
                instance.log_lines()
            );
        }
        instance
    }

    /// fmi2FreeInstance now; the later drop then frees NULL, which is a no-op.
    pub fn free(&mut self) {
        let component = std::mem::replace(&mut self.component, std::ptr::null_mut());
        unsafe { (self.library.free_instance)(component) };
    }

    pub fn get_integer(&self, vrs: &[c_uint], values: &mut [c_int]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            (self.library.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        }
    }

    /// fmi2SetDebugLogging with the named categories.
    pub fn set_debug_logging(&self, logging_on: bool, categories: &[&str]) -> Status {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("category"))
            .collect();
        let pointers: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            (self.library.set_debug_logging)(
                self.component,
                c_int::from(logging_on),
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, Status> {
        let mut time = f64::NAN;
        let status = unsafe {
            (self.library.get_real_status)(self.component, LAST_SUCCESSFUL_TIME, &mut time)
        };
        if status == OK {
            Ok(time)
        } else {
            Err(status)
        }
    }

    pub fn set_real(&self, vrs: &[c_uint], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.library.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[c_uint], values: &mut [f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            (self.library.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        }
    }

    pub fn set_integer(&self, vrs: &[c_uint], values: &[c_int]) -> Status {
        unsafe {
            (self.library.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Status {
        unsafe { (self.library.do_step)(self.component, t, h, 1) }
    }

    pub fn get_state(&self) -> FmuState {
        let mut state: FmuState = std::ptr::null_mut();
        let status = unsafe { (self.library.get_fmu_state)(self.component, &mut state) };
        assert_eq!(status, OK, "fmi2GetFMUstate");
        state
    }

    pub fn set_state(&self, state: FmuState) -> Status {
        unsafe { (self.library.set_fmu_state)(self.component, state) }
    }

    pub fn free_state(&self, mut state: FmuState) {
        unsafe { (self.library.free_fmu_state)(self.component, &mut state) };
    }

    pub fn serialize(&self, state: FmuState) -> Vec<u8> {
        let mut size = 0usize;
        unsafe {
            assert_eq!(
                (self.library.serialized_size)(self.component, state, &mut size),
                OK
            );
            let mut bytes = vec![0u8; size];
            assert_eq!(
                (self.library.serialize)(self.component, state, bytes.as_mut_ptr().cast(), size),
                OK
            );
            bytes
        }
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuState, Status> {
        let mut state: FmuState = std::ptr::null_mut();
        let status = unsafe {
            (self.library.deserialize)(
                self.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        };
        if status == OK {
            Ok(state)
        } else {
            Err(status)
        }
    }

    /// Log lines captured so far, as `(status, category, message)`.
    pub fn log_lines(&self) -> Vec<(Status, String, String)> {
        self.log.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The log lines captured so far, leaving the sink empty.
    pub fn take_log(&self) -> Vec<(Status, String, String)> {
        self.log
            .lines
            .lock()
            .map(|mut l| std::mem::take(&mut *l))
            .unwrap_or_default()
    }
}

/// Where [`Instance::initialized_with`] calls its setup.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitPhase {
    Instantiated,
    InitializationMode,
}

/// Where [`CoSimulation::step_with`] calls its hook: with the controller's inputs set, just
/// before its fmi2DoStep; with the plant's inputs set, just before its fmi2DoStep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    ControllerInputsSet,
    PlantInputsSet,
}

/// Which instance a setup call is for: of a [`CoSimulation`] the plant or the controller,
/// of a [`SystemRun`] the MotionSystem, of a [`CueingRun`] the MotionCueing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
    System,
    Cueing,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { (self.library.free_instance)(self.component) };
        let _ = &self.callbacks;
    }
}

/// A plant and controller co-simulated through their C functions in the SPEC §6 master
/// order, at `t_k = k·h`.
pub struct CoSimulation<'a> {
    pub plant: Instance<'a>,
    pub controller: Instance<'a>,
    plant_outputs: Vec<c_uint>,
    plant_inputs: Vec<c_uint>,
    controller_inputs: Vec<c_uint>,
    controller_outputs: Vec<c_uint>,
    pub step_size: f64,
    pub step_index: u64,
}

pub const PLANT_OUTPUTS: [&str; 9] = [
    "q[1]",
    "q[2]",
    "q[3]",
    "roll",
    "pitch",
    "heave",
    "roll_true",
    "pitch_true",
    "heave_true",
];
pub const CONTROLLER_INPUTS: [&str; 9] = [
    "roll_ref",
    "pitch_ref",
    "heave_ref",
    "q[1]",
    "q[2]",
    "q[3]",
    "roll",
    "pitch",
    "heave",
];
pub const CONTROL_OUTPUTS: [&str; 3] = ["u[1]", "u[2]", "u[3]"];

/// What one communication point records: plant outputs (9) and controller outputs (3).
pub type Row = [f64; 12];

impl<'a> CoSimulation<'a> {
    pub fn new(
        plant_library: &'a Library,
        controller_library: &'a Library,
        mode: c_int,
        name: &str,
    ) -> Self {
        Self::with_setup(plant_library, controller_library, mode, name, |_, _, _| {})
    }

    /// As [`CoSimulation::new`], with `setup` called for each instance in Instantiated and
    /// in initialization mode (after the controller's mode is set).
    pub fn with_setup(
        plant_library: &'a Library,
        controller_library: &'a Library,
        mode: c_int,
        name: &str,
        mut setup: impl FnMut(Side, &Instance, InitPhase),
    ) -> Self {
        use pneumatic_platform::fmus::{ControllerFmu, PlantFmu};
        let plant = Instance::initialized_with::<PlantFmu>(
            plant_library,
            &format!("{name}-plant"),
            |p, phase| setup(Side::Plant, p, phase),
        );
        let mode_vr = value_references::<ControllerFmu>(&["mode"]);
        let controller = Instance::initialized_with::<ControllerFmu>(
            controller_library,
            &format!("{name}-controller"),
            |c, phase| {
                if phase == InitPhase::InitializationMode {
                    assert_eq!(c.set_integer(&mode_vr, &[mode]), OK);
                }
                setup(Side::Controller, c, phase)
            },
        );
        Self {
            plant,
            controller,
            plant_outputs: value_references::<PlantFmu>(&PLANT_OUTPUTS),
            plant_inputs: value_references::<PlantFmu>(&CONTROL_OUTPUTS),
            controller_inputs: value_references::<ControllerFmu>(&CONTROLLER_INPUTS),
            controller_outputs: value_references::<ControllerFmu>(&CONTROL_OUTPUTS),
            step_size: 0.001,
            step_index: 0,
        }
    }

    /// One communication step with `reference` = (roll, pitch, heave) at `t_k`.
    pub fn step(&mut self, reference: [f64; 3]) -> Row {
        self.step_with(reference, |_, _| {})
    }

    /// [`CoSimulation::step`], calling `hook` at each [`Stage`] of the step.
    pub fn step_with(&mut self, reference: [f64; 3], mut hook: impl FnMut(&Self, Stage)) -> Row {
        let t = self.step_index as f64 * self.step_size;
        let mut y = [0.0; 9];
        assert_eq!(self.plant.get_real(&self.plant_outputs, &mut y), OK);
        let inputs = [
            reference[0],
            reference[1],
            reference[2],
            y[0],
            y[1],
            y[2],
            y[3],
            y[4],
            y[5],
        ];
        assert_eq!(
            self.controller.set_real(&self.controller_inputs, &inputs),
            OK
        );
        hook(self, Stage::ControllerInputsSet);
        let status = self.controller.do_step(t, self.step_size);
        assert!(
            status == OK || status == WARNING,
            "controller doStep: {status}"
        );
        let mut u = [0.0; 3];
        assert_eq!(
            self.controller.get_real(&self.controller_outputs, &mut u),
            OK
        );
        assert_eq!(self.plant.set_real(&self.plant_inputs, &u), OK);
        hook(self, Stage::PlantInputsSet);
        assert_eq!(
            self.plant.do_step(t, self.step_size),
            OK,
            "plant doStep at {t}"
        );
        self.step_index += 1;
        let mut row = [0.0; 12];
        row[..9].copy_from_slice(&y);
        row[9..].copy_from_slice(&u);
        row
    }
}

/// The reference inputs of the MotionSystem FMU.
pub const REFERENCE_INPUTS: [&str; 3] = ["roll_ref", "pitch_ref", "heave_ref"];

/// The MotionSystem FMU (plant and controller closed inside one instance) driven by
/// references at `t_k = k·h`: the one-FMU counterpart of [`CoSimulation`]. Its rows are
/// those of [`CoSimulation`]: the plant's outputs at `t_k` and the command computed there.
pub struct SystemRun<'a> {
    pub system: Instance<'a>,
    outputs: Vec<c_uint>,
    references: Vec<c_uint>,
    commands: Vec<c_uint>,
    pub step_size: f64,
    pub step_index: u64,
}

impl<'a> SystemRun<'a> {
    pub fn new(library: &'a Library, mode: c_int, name: &str) -> Self {
        Self::with_setup(library, mode, name, |_, _| {})
    }

    /// As [`SystemRun::new`], with `setup` called in Instantiated and in initialization
    /// mode (after the mode is set).
    pub fn with_setup(
        library: &'a Library,
        mode: c_int,
        name: &str,
        mut setup: impl FnMut(&Instance, InitPhase),
    ) -> Self {
        use pneumatic_platform::fmus::MotionSystemFmu;
        let mode_vr = value_references::<MotionSystemFmu>(&["mode"]);
        let system = Instance::initialized_with::<MotionSystemFmu>(library, name, |s, phase| {
            if phase == InitPhase::InitializationMode {
                assert_eq!(s.set_integer(&mode_vr, &[mode]), OK);
            }
            setup(s, phase)
        });
        Self {
            system,
            outputs: value_references::<MotionSystemFmu>(&PLANT_OUTPUTS),
            references: value_references::<MotionSystemFmu>(&REFERENCE_INPUTS),
            commands: value_references::<MotionSystemFmu>(&CONTROL_OUTPUTS),
            step_size: 0.001,
            step_index: 0,
        }
    }

    /// One communication step with `reference` = (roll, pitch, heave) at `t_k`.
    pub fn step(&mut self, reference: [f64; 3]) -> Row {
        self.step_with(reference, |_| {})
    }

    /// [`SystemRun::step`], calling `hook` with the references set, just before
    /// fmi2DoStep.
    pub fn step_with(&mut self, reference: [f64; 3], hook: impl FnOnce(&Self)) -> Row {
        let t = self.step_index as f64 * self.step_size;
        let mut y = [0.0; 9];
        assert_eq!(self.system.get_real(&self.outputs, &mut y), OK);
        assert_eq!(self.system.set_real(&self.references, &reference), OK);
        hook(self);
        let status = self.system.do_step(t, self.step_size);
        assert!(
            status == OK || status == WARNING,
            "MotionSystem doStep at {t}: {status} {:?}",
            self.system.log_lines().last()
        );
        let mut u = [0.0; 3];
        assert_eq!(self.system.get_real(&self.commands, &mut u), OK);
        self.step_index += 1;
        let mut row = [0.0; 12];
        row[..9].copy_from_slice(&y);
        row[9..].copy_from_slice(&u);
        row
    }
}

impl Library {
    pub fn motion_cueing() -> Self {
        Self::load("motion_cueing_fmu")
    }

    pub fn cueing_chain() -> Self {
        Self::load("cueing_chain_fmu")
    }
}

/// The inputs of the MotionCueing FMU: the vehicle's specific force and angular velocity
/// at the driver's head.
pub const CUEING_INPUTS: [&str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
/// Every output of the MotionCueing FMU: the references, then the diagnostics.
pub const CUEING_OUTPUTS: [&str; 15] = [
    "roll_ref",
    "pitch_ref",
    "heave_ref",
    "roll_tilt",
    "pitch_tilt",
    "roll_rot",
    "pitch_rot",
    "heave_washout",
    "guard_scale",
    "f_sim_x",
    "f_sim_y",
    "f_sim_z",
    "omega_sim_x",
    "omega_sim_y",
    "omega_sim_z",
];

/// What one MotionCueing communication step records: every output after the step.
pub type CueingRow = [f64; 15];

/// A vehicle's cues at the driver's head at `t` (the [`CUEING_INPUTS`]): braking and
/// accelerating at up to 0.3 g, hard weaving at up to 0.7 g lateral with its yaw, roll and
/// pitch rates, and a rough road (up to 5 m/s² vertical). Strong enough that the workspace
/// guard scales the references back (3.6 % of the samples of the first 40 s with issue 11's
/// gains; 99 % with the defaults, whose heave channel asks metres of heave of this slow
/// road, and releases them now and then), so filters, tilt limits and guard all do their
/// work.
pub fn vehicle_cues(t: f64) -> [f64; 6] {
    let g = 9.80665;
    let brake = (0.7 * t).sin();
    let weave = (1.3 * t).sin();
    [
        -0.3 * g * brake,
        0.7 * g * weave,
        g + 5.0 * (2.0 * t).sin() * (0.5 * t).cos(),
        0.8 * (1.3 * t + 0.4).cos(),
        0.3 * (0.7 * t).cos(),
        0.25 * weave,
    ]
}

/// The MotionCueing FMU (or the CueingChain, whose rows add the platform's
/// [`CHAIN_PLATFORM_OUTPUTS`]) driven at `t_k = k·h` by the [`vehicle_cues`] of
/// `profile_start + t_k`; its rows hold `N` outputs.
pub struct CueingRun<'a, const N: usize = 15> {
    pub cueing: Instance<'a>,
    inputs: Vec<c_uint>,
    outputs: Vec<c_uint>,
    pub step_size: f64,
    pub step_index: u64,
    /// Where in the vehicle profile the run starts, s (0 unless set).
    pub profile_start: f64,
    model: &'static str,
}

/// MotionCueing's algorithms (`algorithm`: 1 the classical washout; 2 predictive cueing, the
/// default), for the guarantees that must hold with either.
pub const ALGORITHMS: [c_int; 2] = [1, 2];

/// The CueingChain's outputs past MotionCueing's [`CUEING_OUTPUTS`]: the platform's true and
/// measured pose.
pub const CHAIN_PLATFORM_OUTPUTS: [&str; 6] = [
    "roll_true",
    "pitch_true",
    "heave_true",
    "roll",
    "pitch",
    "heave",
];

/// What one CueingChain communication step records: MotionCueing's outputs, then the
/// [`CHAIN_PLATFORM_OUTPUTS`].
pub type ChainRow = [f64; 21];

impl<'a> CueingRun<'a> {
    /// MotionCueing with the classical washout (`algorithm` = 1, set: the default is the
    /// predictive planner, which [`CueingRun::with_algorithm`] runs).
    pub fn new(library: &'a Library, name: &str) -> Self {
        Self::with_setup(library, name, |_, _| {})
    }

    /// As [`CueingRun::new`], with `algorithm` set in initialization mode.
    pub fn with_algorithm(library: &'a Library, name: &str, algorithm: c_int) -> Self {
        use pneumatic_platform::fmus::CueingFmu;
        Self::of::<CueingFmu>(library, name, algorithm_setup::<CueingFmu>(algorithm))
    }

    /// As [`CueingRun::new`] (the classical washout), with `setup` called in Instantiated
    /// and in initialization mode, after the algorithm is set (so `setup` may set another).
    pub fn with_setup(
        library: &'a Library,
        name: &str,
        mut setup: impl FnMut(&Instance, InitPhase),
    ) -> Self {
        use pneumatic_platform::fmus::CueingFmu;
        let mut washout = algorithm_setup::<CueingFmu>(1);
        Self::of::<CueingFmu>(library, name, move |instance, phase| {
            washout(instance, phase);
            setup(instance, phase);
        })
    }
}

impl<'a> CueingRun<'a, 21> {
    /// The CueingChain FMU with `algorithm` set in initialization mode.
    pub fn chain(library: &'a Library, name: &str, algorithm: c_int) -> Self {
        use pneumatic_platform::fmus::CueingChainFmu;
        Self::of::<CueingChainFmu>(library, name, algorithm_setup::<CueingChainFmu>(algorithm))
    }
}

/// A setup that sets `M`'s `algorithm` in initialization mode.
fn algorithm_setup<M: FmuModel>(algorithm: c_int) -> impl FnMut(&Instance, InitPhase) {
    let vr = value_references::<M>(&["algorithm"]);
    move |instance, phase| {
        if phase == InitPhase::InitializationMode {
            assert_eq!(instance.set_integer(&vr, &[algorithm]), OK);
        }
    }
}

impl<'a, const N: usize> CueingRun<'a, N> {
    /// `M` (MotionCueing, or a model with its inputs and outputs first), `setup` called in
    /// Instantiated and in initialization mode; rows of [`CUEING_OUTPUTS`], then for `N` past
    /// them the [`CHAIN_PLATFORM_OUTPUTS`].
    fn of<M: FmuModel>(
        library: &'a Library,
        name: &str,
        setup: impl FnMut(&Instance, InitPhase),
    ) -> Self {
        let mut outputs = CUEING_OUTPUTS.to_vec();
        outputs.extend(&CHAIN_PLATFORM_OUTPUTS[..N - CUEING_OUTPUTS.len()]);
        Self {
            cueing: Instance::initialized_with::<M>(library, name, setup),
            inputs: value_references::<M>(&CUEING_INPUTS),
            outputs: value_references::<M>(&outputs),
            step_size: 0.001,
            step_index: 0,
            profile_start: 0.0,
            model: M::MODEL_IDENTIFIER,
        }
    }

    /// One communication step with the [`vehicle_cues`] of `profile_start + t_k`.
    pub fn step(&mut self) -> [f64; N] {
        self.step_with(|_| {})
    }

    /// [`CueingRun::step`], calling `hook` with the cues set, just before fmi2DoStep.
    pub fn step_with(&mut self, hook: impl FnOnce(&Self)) -> [f64; N] {
        let t = self.step_index as f64 * self.step_size;
        assert_eq!(
            self.cueing
                .set_real(&self.inputs, &vehicle_cues(self.profile_start + t)),
            OK
        );
        hook(self);
        let status = self.cueing.do_step(t, self.step_size);
        assert_eq!(
            status,
            OK,
            "{} doStep at {t}: {:?}",
            self.model,
            self.cueing.log_lines().last()
        );
        let mut row = [0.0; N];
        assert_eq!(self.cueing.get_real(&self.outputs, &mut row), OK);
        self.step_index += 1;
        row
    }
}

/// The runs did work: the washout's guard scaled the references back in each of them; the
/// planner moved the platform in each. (MotionCueing's rows or the CueingChain's, which
/// begin with them.)
pub fn assert_cueing_worked<const N: usize>(algorithm: i32, mode: i32, rows: &[[f64; N]]) {
    if algorithm == 1 {
        assert!(
            rows.iter().any(|r| r[8] < 1.0),
            "mode {mode}: the guard never worked"
        );
    } else {
        assert!(
            rows.iter().any(|r| r[0].abs() > 0.01 && r[2].abs() > 1e-3),
            "algorithm {algorithm}, mode {mode}: the planner never rolled and heaved"
        );
    }
}
