//! A minimal FMI 3.0 host for tests, benchmarks and the memcheck run, beside the FMI 2.0 one
//! (`fmi_host.rs`): it loads an FMI 3.0 FMU library (`lib*_fmi3.so`) and calls its exported
//! fmi3 functions, as an FMI 3.0 master does (value references of arrays with `nValues`,
//! Integers through fmi3SetInt32, fmi3DoStep's four outputs).
//!
//! It shares the FMI 2.0 host's loading (`os`, `library_path`), its signals and its row
//! layouts, so a test can compare the two standards row for row: include both,
//! `#[path = "support/fmi_host.rs"] mod fmi_host;` and
//! `#[path = "support/fmi3_host.rs"] mod fmi3_host;`, side by side in the crate root.
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use pneumatic_platform::fmi::fmi3::types::{
    Fmi3Boolean, Fmi3FmuState, Fmi3Instance, Fmi3InstanceEnvironment, Fmi3LogMessageCallback,
    Fmi3Status, FMI3_FALSE, FMI3_TRUE,
};
use pneumatic_platform::fmi::shapes::fmi3_variables;
use pneumatic_platform::fmi::{FmuModel, Variable};

use super::fmi_host::{
    library_path, os, symbol, vehicle_cues, Row, CHAIN_PLATFORM_OUTPUTS, CONTROLLER_INPUTS,
    CONTROL_OUTPUTS, CUEING_INPUTS, CUEING_OUTPUTS, PLANT_OUTPUTS, REFERENCE_INPUTS,
};

/// What the FMU logged: `(status, category, message)`.
#[derive(Default)]
pub struct Log3 {
    pub lines: Mutex<Vec<(Fmi3Status, String, String)>>,
}

unsafe extern "C" fn capture3(
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    let log = unsafe { &*(environment as *const Log3) };
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if let Ok(mut lines) = log.lines.lock() {
        lines.push((status, text(category), text(message)));
    }
}

type Vr = u32;

macro_rules! functions3 {
    ($($field:ident : $name:literal => $ty:ty),* $(,)?) => {
        /// The fmi3 functions of one loaded FMI 3.0 FMU library.
        pub struct Library3 {
            $(pub $field: $ty,)*
            pub handle: *mut c_void,
        }
        // SAFETY: the handle is only a token for dlclose; the functions are thread-safe per
        // instance (the FMUs share no state between instances).
        unsafe impl Send for Library3 {}
        unsafe impl Sync for Library3 {}
        impl Library3 {
            unsafe fn resolve(handle: *mut c_void) -> Self {
                Self { $($field: unsafe { symbol(handle, $name) },)* handle }
            }
        }
    };
}

functions3! {
    get_version: "fmi3GetVersion" => unsafe extern "C" fn() -> *const c_char,
    instantiate: "fmi3InstantiateCoSimulation" => unsafe extern "C" fn(
        *const c_char, *const c_char, *const c_char, Fmi3Boolean, Fmi3Boolean, Fmi3Boolean,
        Fmi3Boolean, *const Vr, usize, Fmi3InstanceEnvironment, Option<Fmi3LogMessageCallback>,
        *const c_void) -> Fmi3Instance,
    free_instance: "fmi3FreeInstance" => unsafe extern "C" fn(Fmi3Instance),
    enter_initialization_mode: "fmi3EnterInitializationMode" => unsafe extern "C" fn(
        Fmi3Instance, Fmi3Boolean, f64, f64, Fmi3Boolean, f64) -> Fmi3Status,
    exit_initialization_mode: "fmi3ExitInitializationMode" => unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status,
    terminate: "fmi3Terminate" => unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status,
    reset: "fmi3Reset" => unsafe extern "C" fn(Fmi3Instance) -> Fmi3Status,
    get_float64: "fmi3GetFloat64" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *mut f64, usize) -> Fmi3Status,
    set_float64: "fmi3SetFloat64" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *const f64, usize) -> Fmi3Status,
    get_int32: "fmi3GetInt32" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *mut i32, usize) -> Fmi3Status,
    set_int32: "fmi3SetInt32" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *const i32, usize) -> Fmi3Status,
    get_int64: "fmi3GetInt64" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *mut i64, usize) -> Fmi3Status,
    set_int64: "fmi3SetInt64" => unsafe extern "C" fn(Fmi3Instance, *const Vr, usize, *const i64, usize) -> Fmi3Status,
    do_step: "fmi3DoStep" => unsafe extern "C" fn(Fmi3Instance, f64, f64, Fmi3Boolean,
        *mut Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean, *mut f64) -> Fmi3Status,
    get_fmu_state: "fmi3GetFMUState" => unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status,
    set_fmu_state: "fmi3SetFMUState" => unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState) -> Fmi3Status,
    free_fmu_state: "fmi3FreeFMUState" => unsafe extern "C" fn(Fmi3Instance, *mut Fmi3FmuState) -> Fmi3Status,
    serialized_size: "fmi3SerializedFMUStateSize" => unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut usize) -> Fmi3Status,
    serialize: "fmi3SerializeFMUState" => unsafe extern "C" fn(Fmi3Instance, Fmi3FmuState, *mut u8, usize) -> Fmi3Status,
    deserialize: "fmi3DeserializeFMUState" => unsafe extern "C" fn(Fmi3Instance, *const u8, usize, *mut Fmi3FmuState) -> Fmi3Status,
}

impl Library3 {
    /// Loads FMI 3.0 cdylib `name` (`motion_system_fmi3`, …) from the build these tests use.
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

    /// Loads the FMI 3.0 FMU library at `path`.
    pub fn load_path(path: &Path) -> Self {
        unsafe {
            let handle = os::open(path).unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
            Self::resolve(handle)
        }
    }

    pub fn plant() -> Self {
        Self::load("pneumatic_platform_fmi3")
    }

    pub fn controller() -> Self {
        Self::load("cascade_controller_fmi3")
    }

    pub fn motion_system() -> Self {
        Self::load("motion_system_fmi3")
    }

    pub fn motion_cueing() -> Self {
        Self::load("motion_cueing_fmi3")
    }

    pub fn cueing_chain() -> Self {
        Self::load("cueing_chain_fmi3")
    }
}

/// The FMI 3.0 value references that read or write the FMI 2.0 variables `names`, in that
/// order: an array's (its first element's) once for all its elements, which `names` must
/// list completely and in order. With `names.len()` as `nValues`.
pub fn fmi3_value_references<M: FmuModel>(names: &[&str]) -> Vec<Vr> {
    let table: &[Variable<M>] = M::variables();
    let variables = fmi3_variables(table).expect("FMI 3 view of the table");
    let index = |name: &str| {
        table
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", M::MODEL_IDENTIFIER))
    };
    let mut vrs = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let element = index(names[i]);
        let variable = variables
            .iter()
            .find(|v| v.elements().contains(&element))
            .expect("every table entry is in one FMI 3 variable");
        for (k, expected) in variable.elements().enumerate() {
            assert_eq!(
                names.get(i + k).map(|n| index(n)),
                Some(expected),
                "{}: {} must be listed whole and in order",
                M::MODEL_IDENTIFIER,
                variable.name
            );
        }
        vrs.push(variable.first as Vr);
        i += variable.len;
    }
    vrs
}

/// What fmi3DoStep reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step3 {
    pub status: Fmi3Status,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One FMI 3.0 instance with its own log.
pub struct Instance3<'a> {
    pub library: &'a Library3,
    pub instance: Fmi3Instance,
    pub log: Box<Log3>,
}

impl<'a> Instance3<'a> {
    /// fmi3InstantiateCoSimulation with `M`'s instantiation token and a capturing logger.
    pub fn new<M: FmuModel>(library: &'a Library3, name: &str) -> Self {
        let log = Box::<Log3>::default();
        let name = CString::new(name).expect("name");
        let token = CString::new(
            pneumatic_platform::fmi::fmi3::abi::instantiation_token::<M>().expect("token"),
        )
        .expect("token");
        let instance = unsafe {
            (library.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                c"file:///tmp/".as_ptr(),
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                std::ptr::null(),
                0,
                &*log as *const Log3 as *mut c_void,
                Some(capture3),
                std::ptr::null(),
            )
        };
        assert!(
            !instance.is_null(),
            "fmi3InstantiateCoSimulation of {} failed: {:?}",
            M::MODEL_IDENTIFIER,
            log.lines.lock().map(|l| l.clone()).unwrap_or_default()
        );
        Self {
            library,
            instance,
            log,
        }
    }

    /// Instantiated → initialization mode at t = 0 → `setup` → step mode.
    pub fn initialized<M: FmuModel>(
        library: &'a Library3,
        name: &str,
        setup: impl FnOnce(&Self),
    ) -> Self {
        let instance = Self::new::<M>(library, name);
        unsafe {
            assert_eq!(
                (library.enter_initialization_mode)(
                    instance.instance,
                    FMI3_FALSE,
                    0.0,
                    0.0,
                    FMI3_FALSE,
                    0.0
                ),
                Fmi3Status::Ok
            );
            setup(&instance);
            assert_eq!(
                (library.exit_initialization_mode)(instance.instance),
                Fmi3Status::Ok,
                "fmi3ExitInitializationMode: {:?}",
                instance.log_lines()
            );
        }
        instance
    }

    pub fn log_lines(&self) -> Vec<(Fmi3Status, String, String)> {
        self.log.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    pub fn get_f64(&self, vrs: &[Vr], values: &mut [f64]) -> Fmi3Status {
        unsafe {
            (self.library.get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        }
    }

    pub fn set_f64(&self, vrs: &[Vr], values: &[f64]) -> Fmi3Status {
        unsafe {
            (self.library.set_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn set_i32(&self, vrs: &[Vr], values: &[i32]) -> Fmi3Status {
        unsafe {
            (self.library.set_int32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn set_i64(&self, vrs: &[Vr], values: &[i64]) -> Fmi3Status {
        unsafe {
            (self.library.set_int64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Step3 {
        let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let status = unsafe {
            (self.library.do_step)(
                self.instance,
                t,
                h,
                FMI3_TRUE,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        Step3 {
            status,
            event_handling_needed: event == FMI3_TRUE,
            terminate_simulation: terminate == FMI3_TRUE,
            early_return: early == FMI3_TRUE,
            last_successful_time: last,
        }
    }

    /// A new FMU state of the instance's current state.
    pub fn get_state(&self) -> Fmi3FmuState {
        let mut state = std::ptr::null_mut();
        let status = unsafe { (self.library.get_fmu_state)(self.instance, &mut state) };
        assert_eq!(
            status,
            Fmi3Status::Ok,
            "fmi3GetFMUState: {:?}",
            self.log_lines()
        );
        state
    }

    pub fn set_state(&self, state: Fmi3FmuState) -> Fmi3Status {
        unsafe { (self.library.set_fmu_state)(self.instance, state) }
    }

    pub fn free_state(&self, state: &mut Fmi3FmuState) -> Fmi3Status {
        unsafe { (self.library.free_fmu_state)(self.instance, state) }
    }

    /// The serialized bytes of `state`.
    pub fn serialize(&self, state: Fmi3FmuState) -> Vec<u8> {
        let mut size = 0;
        let status = unsafe { (self.library.serialized_size)(self.instance, state, &mut size) };
        assert_eq!(status, Fmi3Status::Ok, "fmi3SerializedFMUStateSize");
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            (self.library.serialize)(self.instance, state, bytes.as_mut_ptr(), bytes.len())
        };
        assert_eq!(status, Fmi3Status::Ok, "fmi3SerializeFMUState");
        bytes
    }

    /// A new FMU state from `bytes`, or the status of the refusal.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Fmi3FmuState, Fmi3Status> {
        let mut state = std::ptr::null_mut();
        let status = unsafe {
            (self.library.deserialize)(self.instance, bytes.as_ptr(), bytes.len(), &mut state)
        };
        if status == Fmi3Status::Ok {
            Ok(state)
        } else {
            assert!(state.is_null(), "a refused state was written");
            Err(status)
        }
    }

    /// fmi3FreeInstance now; the later drop then frees NULL, which is a no-op.
    pub fn free(&mut self) {
        let instance = std::mem::replace(&mut self.instance, std::ptr::null_mut());
        unsafe { (self.library.free_instance)(instance) };
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        self.free();
    }
}

/// Panics unless a step completed (fmi3OK or fmi3Warning) at `t + h`, with no event, no
/// termination and no early return.
fn assert_completed(step: Step3, t: f64, h: f64, what: &str, log: &[(Fmi3Status, String, String)]) {
    assert!(
        matches!(step.status, Fmi3Status::Ok | Fmi3Status::Warning),
        "{what} fmi3DoStep at {t}: {step:?} {:?}",
        log.last()
    );
    assert!(
        !step.event_handling_needed && !step.terminate_simulation && !step.early_return,
        "{what} at {t}: {step:?}"
    );
    assert_eq!(step.last_successful_time, t + h, "{what} at {t}");
}

/// The FMI 3.0 plant and controller in a loop, as [`super::fmi_host::CoSimulation`] (same
/// order of calls, same rows).
pub struct CoSimulation3<'a> {
    pub plant: Instance3<'a>,
    pub controller: Instance3<'a>,
    plant_outputs: Vec<Vr>,
    plant_inputs: Vec<Vr>,
    controller_inputs: Vec<Vr>,
    controller_outputs: Vec<Vr>,
    pub step_size: f64,
    pub step_index: u64,
}

impl<'a> CoSimulation3<'a> {
    pub fn new(plant: &'a Library3, controller: &'a Library3, mode: i32, name: &str) -> Self {
        use pneumatic_platform::fmus::{ControllerFmu, PlantFmu};
        let mode_vr = fmi3_value_references::<ControllerFmu>(&["mode"]);
        Self {
            plant: Instance3::initialized::<PlantFmu>(plant, &format!("{name}-plant"), |_| {}),
            controller: Instance3::initialized::<ControllerFmu>(
                controller,
                &format!("{name}-controller"),
                |c| assert_eq!(c.set_i32(&mode_vr, &[mode]), Fmi3Status::Ok),
            ),
            plant_outputs: fmi3_value_references::<PlantFmu>(&PLANT_OUTPUTS),
            plant_inputs: fmi3_value_references::<PlantFmu>(&CONTROL_OUTPUTS),
            controller_inputs: fmi3_value_references::<ControllerFmu>(&CONTROLLER_INPUTS),
            controller_outputs: fmi3_value_references::<ControllerFmu>(&CONTROL_OUTPUTS),
            step_size: 0.001,
            step_index: 0,
        }
    }

    /// One communication step with `reference` = (roll, pitch, heave) at `t_k`.
    pub fn step(&mut self, reference: [f64; 3]) -> Row {
        let t = self.step_index as f64 * self.step_size;
        let h = self.step_size;
        let mut y = [0.0; 9];
        assert_eq!(
            self.plant.get_f64(&self.plant_outputs, &mut y),
            Fmi3Status::Ok
        );
        let mut inputs = [0.0; 9];
        inputs[..3].copy_from_slice(&reference);
        inputs[3..].copy_from_slice(&y[..6]);
        assert_eq!(
            self.controller.set_f64(&self.controller_inputs, &inputs),
            Fmi3Status::Ok
        );
        let step = self.controller.do_step(t, h);
        assert_completed(step, t, h, "controller", &self.controller.log_lines());
        let mut u = [0.0; 3];
        assert_eq!(
            self.controller.get_f64(&self.controller_outputs, &mut u),
            Fmi3Status::Ok
        );
        assert_eq!(self.plant.set_f64(&self.plant_inputs, &u), Fmi3Status::Ok);
        let step = self.plant.do_step(t, h);
        assert_completed(step, t, h, "plant", &self.plant.log_lines());
        self.step_index += 1;
        let mut row = [0.0; 12];
        row[..9].copy_from_slice(&y);
        row[9..].copy_from_slice(&u);
        row
    }
}

/// The FMI 3.0 MotionSystem, as [`super::fmi_host::SystemRun`] (same rows).
pub struct SystemRun3<'a> {
    pub system: Instance3<'a>,
    outputs: Vec<Vr>,
    references: Vec<Vr>,
    commands: Vec<Vr>,
    pub step_size: f64,
    pub step_index: u64,
}

impl<'a> SystemRun3<'a> {
    pub fn new(library: &'a Library3, mode: i32, name: &str) -> Self {
        use pneumatic_platform::fmus::MotionSystemFmu;
        let mode_vr = fmi3_value_references::<MotionSystemFmu>(&["mode"]);
        Self {
            system: Instance3::initialized::<MotionSystemFmu>(library, name, |s| {
                assert_eq!(s.set_i32(&mode_vr, &[mode]), Fmi3Status::Ok)
            }),
            outputs: fmi3_value_references::<MotionSystemFmu>(&PLANT_OUTPUTS),
            references: fmi3_value_references::<MotionSystemFmu>(&REFERENCE_INPUTS),
            commands: fmi3_value_references::<MotionSystemFmu>(&CONTROL_OUTPUTS),
            step_size: 0.001,
            step_index: 0,
        }
    }

    /// One communication step with `reference` = (roll, pitch, heave) at `t_k`.
    pub fn step(&mut self, reference: [f64; 3]) -> Row {
        let t = self.step_index as f64 * self.step_size;
        let h = self.step_size;
        let mut y = [0.0; 9];
        assert_eq!(self.system.get_f64(&self.outputs, &mut y), Fmi3Status::Ok);
        assert_eq!(
            self.system.set_f64(&self.references, &reference),
            Fmi3Status::Ok
        );
        let step = self.system.do_step(t, h);
        assert_completed(step, t, h, "MotionSystem", &self.system.log_lines());
        let mut u = [0.0; 3];
        assert_eq!(self.system.get_f64(&self.commands, &mut u), Fmi3Status::Ok);
        self.step_index += 1;
        let mut row = [0.0; 12];
        row[..9].copy_from_slice(&y);
        row[9..].copy_from_slice(&u);
        row
    }
}

/// The FMI 3.0 MotionCueing (or CueingChain), as [`super::fmi_host::CueingRun`] (same rows).
pub struct CueingRun3<'a, const N: usize = 15> {
    pub cueing: Instance3<'a>,
    inputs: Vec<Vr>,
    outputs: Vec<Vr>,
    pub step_size: f64,
    pub step_index: u64,
    /// Where in the vehicle profile the run starts, s (0 unless set).
    pub profile_start: f64,
    model: &'static str,
}

impl<'a> CueingRun3<'a> {
    pub fn new(library: &'a Library3, name: &str) -> Self {
        Self::with_algorithm(library, name, 1)
    }

    /// As [`CueingRun3::new`] (which sets the classical washout), with `algorithm` (1 the
    /// classical washout; 2 predictive cueing, the default) set in initialization mode.
    pub fn with_algorithm(library: &'a Library3, name: &str, algorithm: i32) -> Self {
        Self::of::<pneumatic_platform::fmus::CueingFmu>(library, name, algorithm)
    }
}

impl<'a> CueingRun3<'a, 21> {
    /// The FMI 3.0 CueingChain with `algorithm` set in initialization mode.
    pub fn chain(library: &'a Library3, name: &str, algorithm: i32) -> Self {
        Self::of::<pneumatic_platform::fmus::CueingChainFmu>(library, name, algorithm)
    }
}

impl<'a, const N: usize> CueingRun3<'a, N> {
    /// `M` with `algorithm`; rows of `CUEING_OUTPUTS`, then for `N` past them the
    /// `CHAIN_PLATFORM_OUTPUTS`.
    fn of<M: FmuModel>(library: &'a Library3, name: &str, algorithm: i32) -> Self {
        let vr = fmi3_value_references::<M>(&["algorithm"]);
        let mut outputs = CUEING_OUTPUTS.to_vec();
        outputs.extend(&CHAIN_PLATFORM_OUTPUTS[..N - CUEING_OUTPUTS.len()]);
        Self {
            cueing: Instance3::initialized::<M>(library, name, |instance| {
                assert_eq!(instance.set_i32(&vr, &[algorithm]), Fmi3Status::Ok);
            }),
            inputs: fmi3_value_references::<M>(&CUEING_INPUTS),
            outputs: fmi3_value_references::<M>(&outputs),
            step_size: 0.001,
            step_index: 0,
            profile_start: 0.0,
            model: M::MODEL_IDENTIFIER,
        }
    }

    /// One communication step with the vehicle cues of `profile_start + t_k`.
    pub fn step(&mut self) -> [f64; N] {
        let t = self.step_index as f64 * self.step_size;
        let h = self.step_size;
        assert_eq!(
            self.cueing
                .set_f64(&self.inputs, &vehicle_cues(self.profile_start + t)),
            Fmi3Status::Ok
        );
        let step = self.cueing.do_step(t, h);
        assert_completed(step, t, h, self.model, &self.cueing.log_lines());
        let mut row = [0.0; N];
        assert_eq!(self.cueing.get_f64(&self.outputs, &mut row), Fmi3Status::Ok);
        self.step_index += 1;
        row
    }
}
