//! A minimal FMI 3.0 Co-Simulation host for the platform tests (`fmi3_host.rs` is the one the
//! reliability tests and benchmarks use, on the host's release libraries; this one also runs
//! cross-compiled under wine and qemu, from the packaged FMUs): it loads a packaged FMI 3
//! binary (dlopen, or LoadLibraryW on Windows) and calls its exported fmi3 functions as an
//! FMI 3 master does, with the instantiation token read from the FMU's own
//! modelDescription.xml.
//!
//! The FMI 3 counterpart of the parts of `fmi_host.rs` that `platform_runs.rs` needs, so the
//! closed-loop cases run through either standard's binaries with the same calls in the same
//! order. Variables are named by their FMI 2 names (`q[2]`, `roll`, …) and mapped to the FMI 3
//! variables through `pneumatic_platform::fmi::shapes`, so both standards' runs record the
//! same columns: an FMI 3 array is read and written whole (`nValues` values at its value
//! reference). Shared through `#[path]` by `tests/platforms_closed_loop.rs` and
//! `examples/closed_loop_rows.rs` (cross-compiled for x86_64-pc-windows-gnu, run under wine,
//! and for aarch64-unknown-linux-gnu, run under qemu-aarch64); each takes what it needs.
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use pneumatic_platform::fmi::shapes::{fmi3_variables, Fmi3Variable};
use pneumatic_platform::fmi::{FmuModel, Variable};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3Status = c_int;
pub type ValueReference = u32;
pub const OK: Fmi3Status = 0;
pub const WARNING: Fmi3Status = 1;

/// `fmi3LogMessageCallback`: not variadic in FMI 3.
type LogMessage = unsafe extern "C" fn(*mut c_void, Fmi3Status, *const c_char, *const c_char);

macro_rules! functions {
    ($($field:ident : $name:literal => $ty:ty),* $(,)?) => {
        /// The fmi3 functions of one loaded FMI 3 library that the platform runs call, and
        /// the instantiation token of its model.
        pub struct Fmi3Library {
            $(pub $field: $ty,)*
            pub instantiation_token: String,
        }
        impl Fmi3Library {
            unsafe fn resolve(handle: *mut c_void, instantiation_token: String) -> Self {
                Self { $($field: symbol(handle, $name),)* instantiation_token }
            }
        }
    };
}

functions! {
    instantiate: "fmi3InstantiateCoSimulation" => unsafe extern "C" fn(
        *const c_char, *const c_char, *const c_char, bool, bool, bool, bool,
        *const ValueReference, usize, *mut c_void, Option<LogMessage>, *const c_void,
    ) -> Fmi3Instance,
    free_instance: "fmi3FreeInstance" => unsafe extern "C" fn(Fmi3Instance),
    enter_initialization_mode: "fmi3EnterInitializationMode" => unsafe extern "C" fn(Fmi3Instance, bool, f64, f64, bool, f64) -> Fmi3Status,
    exit_initialization_mode: "fmi3ExitInitializationMode" => unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status,
    terminate: "fmi3Terminate" => unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status,
    get_float64: "fmi3GetFloat64" => unsafe extern "C" fn(Fmi3Instance, *const ValueReference, usize, *mut f64, usize) -> Fmi3Status,
    set_float64: "fmi3SetFloat64" => unsafe extern "C" fn(Fmi3Instance, *const ValueReference, usize, *const f64, usize) -> Fmi3Status,
    set_int32: "fmi3SetInt32" => unsafe extern "C" fn(Fmi3Instance, *const ValueReference, usize, *const i32, usize) -> Fmi3Status,
    do_step: "fmi3DoStep" => unsafe extern "C" fn(Fmi3Instance, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Fmi3Status,
}

unsafe fn symbol<T: Copy>(handle: *mut c_void, name: &str) -> T {
    let c_name = CString::new(name).expect("symbol name");
    let pointer = os::symbol(handle, &c_name);
    assert!(!pointer.is_null(), "symbol {name} is not exported");
    std::mem::transmute_copy(&pointer)
}

/// dlopen/dlsym.
#[cfg(unix)]
mod os {
    use std::ffi::{c_void, CStr, CString};
    use std::path::Path;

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

/// LoadLibraryW/GetProcAddress.
#[cfg(windows)]
mod os {
    use std::ffi::{c_char, c_void, CStr};
    use std::os::windows::ffi::OsStrExt;
    use std::path::Path;

    #[link(name = "kernel32")]
    extern "system" {
        fn LoadLibraryW(name: *const u16) -> *mut c_void;
        fn GetProcAddress(module: *mut c_void, name: *const c_char) -> *mut c_void;
        fn GetLastError() -> u32;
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

/// The `instantiationToken` attribute of a modelDescription.xml.
pub fn instantiation_token(xml: &str) -> Option<&str> {
    let start = xml.find("instantiationToken=\"")? + "instantiationToken=\"".len();
    let end = xml[start..].find('"')?;
    Some(&xml[start..start + end])
}

impl Fmi3Library {
    /// Loads the FMI 3 binary at `path`, its token from the modelDescription.xml at
    /// `description`.
    pub fn load_path(path: &Path, description: &Path) -> Self {
        let xml = std::fs::read_to_string(description)
            .unwrap_or_else(|e| panic!("{}: {e}", description.display()));
        let token = instantiation_token(&xml)
            .unwrap_or_else(|| panic!("{} has no instantiationToken", description.display()))
            .to_owned();
        unsafe {
            let handle = os::open(path).unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
            Self::resolve(handle, token)
        }
    }
}

/// The messages one instance logged, `status category: message`.
#[derive(Default)]
pub struct Fmi3Log {
    pub lines: Mutex<Vec<String>>,
}

unsafe extern "C" fn capture(
    env: *mut c_void,
    status: Fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let log = &*(env as *const Fmi3Log);
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    if let Ok(mut lines) = log.lines.lock() {
        lines.push(format!("{status} {}: {}", text(category), text(message)));
    }
}

/// How a list of FMI 2 scalar names is read or written through FMI 3: the FMI 3 variables
/// that hold them (each once, in order of first appearance), how many values those carry,
/// and where each name's value is among them.
pub struct Access {
    vrs: Vec<ValueReference>,
    n_values: usize,
    /// `slot[i]`: the position of name `i`'s value in the FMI 3 value array.
    slot: Vec<usize>,
    /// Whether every value of the FMI 3 variables is one of the names (required to set them).
    whole: bool,
}

impl Access {
    /// The access to `names` (FMI 2 names of model `M`'s scalar table).
    pub fn new<M: FmuModel>(names: &[&str]) -> Access {
        let table: &[Variable<M>] = M::variables();
        let variables = fmi3_variables(table)
            .unwrap_or_else(|e| panic!("{}: no FMI 3 view: {e}", M::MODEL_IDENTIFIER));
        let mut used: Vec<Fmi3Variable> = Vec::new();
        let mut offsets: Vec<usize> = Vec::new();
        let mut n_values = 0;
        let mut slot = Vec::with_capacity(names.len());
        for name in names {
            let index = table
                .iter()
                .position(|v| v.name == *name)
                .unwrap_or_else(|| panic!("{} has no variable {name}", M::MODEL_IDENTIFIER));
            let variable = *variables
                .iter()
                .find(|v| v.elements().contains(&index))
                .unwrap_or_else(|| panic!("{name} is in no FMI 3 variable"));
            let k = match used.iter().position(|u| *u == variable) {
                Some(k) => k,
                None => {
                    used.push(variable);
                    offsets.push(n_values);
                    n_values += variable.len;
                    used.len() - 1
                }
            };
            slot.push(offsets[k] + index - variable.first);
        }
        let mut covered = slot.clone();
        covered.sort_unstable();
        covered.dedup();
        Access {
            vrs: used.iter().map(|v| v.first as ValueReference).collect(),
            n_values,
            whole: covered.len() == n_values,
            slot,
        }
    }
}

impl Access {
    /// The FMI 3 value references one call passes.
    pub fn value_references(&self) -> &[ValueReference] {
        &self.vrs
    }

    /// `nValues` of that call.
    pub fn n_values(&self) -> usize {
        self.n_values
    }

    /// Where each name's value is in the call's values.
    pub fn slots(&self) -> &[usize] {
        &self.slot
    }
}

/// One FMI 3 Co-Simulation instance with its own log.
pub struct Instance3<'a> {
    pub library: &'a Fmi3Library,
    pub instance: Fmi3Instance,
    pub log: Box<Fmi3Log>,
}

impl<'a> Instance3<'a> {
    /// fmi3InstantiateCoSimulation (no event mode, no early return), fmi3EnterInitializationMode
    /// at t = 0 without tolerance or stop time, `set` in initialization mode,
    /// fmi3ExitInitializationMode: the calls `fmi_host::Instance::initialized_with` makes
    /// through FMI 2.
    pub fn initialized(library: &'a Fmi3Library, name: &str, set: impl FnOnce(&Self)) -> Self {
        let log = Box::<Fmi3Log>::default();
        let c_name = CString::new(name).expect("name");
        let token = CString::new(library.instantiation_token.as_str()).expect("token");
        let instance = unsafe {
            (library.instantiate)(
                c_name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                &*log as *const Fmi3Log as *mut c_void,
                Some(capture),
                std::ptr::null(),
            )
        };
        assert!(
            !instance.is_null(),
            "fmi3InstantiateCoSimulation of {name} failed: {:?}",
            log.lines.lock().map(|l| l.clone()).unwrap_or_default()
        );
        let this = Self {
            library,
            instance,
            log,
        };
        unsafe {
            this.check(
                (library.enter_initialization_mode)(instance, false, 0.0, 0.0, false, 0.0),
                "fmi3EnterInitializationMode",
            );
            set(&this);
            this.check(
                (library.exit_initialization_mode)(instance),
                "fmi3ExitInitializationMode",
            );
        }
        this
    }

    /// Fails with the instance's log unless `status` is fmi3OK.
    fn check(&self, status: Fmi3Status, what: &str) {
        assert_eq!(status, OK, "{what}: {:?}", self.log_lines());
    }

    pub fn log_lines(&self) -> Vec<String> {
        self.log.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The values of `access`'s names, in its order.
    pub fn get(&self, access: &Access, values: &mut [f64]) {
        assert_eq!(values.len(), access.slot.len());
        let mut all = vec![0.0; access.n_values];
        let status = unsafe {
            (self.library.get_float64)(
                self.instance,
                access.vrs.as_ptr(),
                access.vrs.len(),
                all.as_mut_ptr(),
                all.len(),
            )
        };
        self.check(status, "fmi3GetFloat64");
        for (value, &slot) in values.iter_mut().zip(&access.slot) {
            *value = all[slot];
        }
    }

    /// Sets `access`'s names to `values`; every element of the arrays it touches must be
    /// named.
    pub fn set(&self, access: &Access, values: &[f64]) {
        assert_eq!(values.len(), access.slot.len());
        assert!(access.whole, "an FMI 3 array is set whole");
        let mut all = vec![0.0; access.n_values];
        for (&value, &slot) in values.iter().zip(&access.slot) {
            all[slot] = value;
        }
        let status = unsafe {
            (self.library.set_float64)(
                self.instance,
                access.vrs.as_ptr(),
                access.vrs.len(),
                all.as_ptr(),
                all.len(),
            )
        };
        self.check(status, "fmi3SetFloat64");
    }

    /// Sets the Int32 scalar of FMI 2 name `name` of model `M` (its value reference is the
    /// same in both standards).
    pub fn set_int32<M: FmuModel>(&self, name: &str, value: i32) {
        let table: &[Variable<M>] = M::variables();
        let vr = table
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", M::MODEL_IDENTIFIER))
            as ValueReference;
        let status = unsafe { (self.library.set_int32)(self.instance, &vr, 1, &value, 1) };
        self.check(status, "fmi3SetInt32");
    }

    /// fmi3DoStep from `t` by `h`; the step must complete (fmi3OK or fmi3Warning), with no
    /// event, no termination and no early return, ending at `t + h`.
    pub fn do_step(&self, t: f64, h: f64) -> Fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = unsafe {
            (self.library.do_step)(
                self.instance,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert!(
            status == OK || status == WARNING,
            "fmi3DoStep at {t}: {status} {:?}",
            self.log_lines().last()
        );
        assert!(
            !event && !terminate && !early,
            "fmi3DoStep at {t}: eventHandlingNeeded {event}, terminateSimulation {terminate}, \
             earlyReturn {early}"
        );
        assert_eq!(last, t + h, "fmi3DoStep at {t}: lastSuccessfulTime");
        status
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        unsafe {
            (self.library.terminate)(self.instance);
            (self.library.free_instance)(self.instance);
        }
    }
}
