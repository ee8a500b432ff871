//! Random sequences of fmi2 calls with random arguments against the three packaged
//! libraries (the plant, the controller and the MotionSystem that closes both inside one FMU):
//! no crash, no panic across the ABI (which would surface as fmi2Fatal), no hang, only
//! statuses the standard defines, and no readable Real variable that is not finite.
//!
//! A sequence drives one or two instances of the same FMU (calls go to either), so FMU
//! states of one instance are handed to the other. Besides plausible calls it makes: NULL
//! arrays with nvr > 0, unknown value references, NaN, infinities and huge values on any
//! variable, invalid enumeration values (the controller's `mode`) followed by
//! initialization, fmi2SetupExperiment with random tolerances and start and stop times,
//! steps past the stop time, calls after fmi2Terminate and fmi2Reset, FMU states written
//! into existing ones, and serialized states that are damaged, truncated, random, of the
//! other model, or altered with the checksum recomputed.
//!
//! 100,000 sequences for the plant and controller (`RANDOM_SEQUENCES` overrides) and, in a
//! test of its own that runs alongside, 40,000 for the MotionSystem
//! (`RANDOM_SYSTEM_SEQUENCES` overrides): its steps run both parts and its states hold both,
//! so each of its sequences costs more; and 30,000 for MotionCueing
//! (`RANDOM_CUEING_SEQUENCES` overrides; about 10 s), and 3,000 for MotionCueing with predictive
//! cueing (`algorithm` = 2, `RANDOM_PREDICTIVE_SEQUENCES`). Each sequence is reproducible from its number: a
//! failure prints it (with the model), and a failing sequence becomes a regression test in
//! `REGRESSIONS`, `SYSTEM_REGRESSIONS` or `CUEING_REGRESSIONS` below.

#[path = "support/fmi_host.rs"]
mod fmi_host;
#[path = "support/rng.rs"]
mod rng;

use std::ffi::{c_char, c_int, c_uint, CString};
use std::ptr;

use fmi_host::{Component, FmuState, Instance, Library, FATAL, OK, WARNING};
use pneumatic_platform::fmi::{fnv1a64, FmuModel, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};
use rng::Rng;

/// Sequences found by this test that once failed, run first on every run.
const REGRESSIONS: &[u64] = &[];
/// The same for the MotionSystem's sequences.
const SYSTEM_REGRESSIONS: &[u64] = &[];
/// The same for MotionCueing's sequences.
const CUEING_REGRESSIONS: &[u64] = &[];

/// What every sequence of one model draws from: valid serialized states of this model and
/// of the other one.
struct Fixtures {
    own: Vec<u8>,
    other: Vec<u8>,
    /// Integer parameters the sequences that start from step mode set in initialization
    /// mode, and so the instance of `own` (MotionCueing's `algorithm`); usually none.
    initial: Vec<(c_uint, c_int)>,
}

fn stepped_state_bytes<M: FmuModel>(library: &Library) -> Vec<u8> {
    stepped_state_bytes_with::<M>(library, &[])
}

fn stepped_state_bytes_with<M: FmuModel>(
    library: &Library,
    initial: &[(c_uint, c_int)],
) -> Vec<u8> {
    let instance = Instance::initialized::<M>(library, "fixture", |i| {
        for &(vr, value) in initial {
            assert_eq!(i.set_integer(&[vr], &[value]), OK);
        }
    });
    for k in 0..70 {
        assert_eq!(instance.do_step(k as f64 * 0.001, 0.001), OK);
    }
    let state = instance.get_state();
    instance.serialize(state)
}

/// Everything a sequence tracks to keep its calls plausible often enough to reach deep
/// states (initialised, stepping, with saved states).
struct Sequence<'a> {
    rng: Rng,
    instances: Vec<Instance<'a>>,
    /// The instance the next call goes to.
    current: usize,
    variables: u32,
    real_vrs: Vec<c_uint>,
    integer_vrs: Vec<c_uint>,
    /// The end of the last step each instance completed, as far as the sequence knows.
    times: Vec<f64>,
    /// FMU states and the instance that created them.
    states: Vec<(usize, FmuState)>,
    serialized: Vec<Vec<u8>>,
    fixtures: &'a Fixtures,
}

impl Sequence<'_> {
    fn c(&self) -> Component {
        self.instances[self.current].component
    }

    fn value_references(&mut self) -> Vec<c_uint> {
        let n = self.rng.below(5) as usize;
        (0..n)
            .map(|_| {
                if self.rng.chance(5) {
                    self.variables + self.rng.below(1000) as u32
                } else {
                    self.rng.below(u64::from(self.variables)) as u32
                }
            })
            .collect()
    }

    /// The array pointer, or now and then NULL.
    fn maybe_null<T>(&mut self, array: *const T) -> *const T {
        if self.rng.chance(3) {
            ptr::null()
        } else {
            array
        }
    }

    fn maybe_null_mut<T>(&mut self, array: *mut T) -> *mut T {
        if self.rng.chance(3) {
            ptr::null_mut()
        } else {
            array
        }
    }

    /// A state of any instance (so often a foreign one), NULL if there is none.
    fn any_state(&mut self) -> FmuState {
        if self.states.is_empty() {
            return ptr::null_mut();
        }
        let at = self.rng.below(self.states.len() as u64) as usize;
        self.states[at].1
    }

    /// Bytes to deserialize: own, damaged, random, the other model's, or altered with the
    /// checksum recomputed.
    fn bytes(&mut self) -> Vec<u8> {
        let mut bytes = match self.rng.below(3) {
            0 => self.fixtures.own.clone(),
            1 => self.fixtures.other.clone(),
            _ => self.serialized.last().cloned().unwrap_or_default(),
        };
        match self.rng.below(6) {
            0 if !bytes.is_empty() => {
                let at = self.rng.below(bytes.len() as u64) as usize;
                bytes[at] ^= 1 << self.rng.below(8);
            }
            1 => bytes.truncate(self.rng.below(bytes.len() as u64 + 1) as usize),
            2 => {
                bytes = (0..self.rng.below(200))
                    .map(|_| self.rng.next() as u8)
                    .collect()
            }
            3 if bytes.len() > 64 => {
                // An 8-byte window of the payload replaced, the checksum made to match.
                let at = 40 + self.rng.below(bytes.len() as u64 - 56) as usize;
                let value = self.rng.real();
                bytes[at..at + 8].copy_from_slice(&value.to_le_bytes());
                let end = bytes.len() - 8;
                let checksum = fnv1a64(&bytes[..end]);
                bytes[end..].copy_from_slice(&checksum.to_le_bytes());
            }
            _ => {}
        }
        bytes
    }

    /// The time to step from: mostly the instance's own (fmi2LastSuccessfulTime), as a
    /// master restoring states would.
    fn step_start(&mut self) -> f64 {
        if self.rng.chance(10) {
            return self.rng.real();
        }
        let mut time = f64::NAN;
        let library = self.instances[self.current].library;
        let status = unsafe { (library.get_real_status)(self.c(), 2, &mut time) };
        if status == OK && self.rng.chance(80) {
            time
        } else {
            self.times[self.current]
        }
    }

    fn call(&mut self) -> c_int {
        let lib = self.instances[self.current].library;
        let c = self.c();
        let me = self.current;
        unsafe {
            match self.rng.below(36) {
                0 => (lib.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                1 => {
                    let start = if self.rng.chance(70) {
                        0.0
                    } else {
                        self.rng.real()
                    };
                    let stop = match self.rng.below(4) {
                        0 => 0.05,
                        1 => 0.5,
                        2 => start,
                        _ => self.rng.real(),
                    };
                    let s = (lib.setup_experiment)(
                        c,
                        self.rng.below(2) as c_int,
                        self.rng.real(),
                        start,
                        self.rng.below(2) as c_int,
                        stop,
                    );
                    if s == OK {
                        self.times[me] = start;
                    }
                    s
                }
                2 => (lib.enter_initialization_mode)(c),
                3 | 4 => (lib.exit_initialization_mode)(c),
                5 => (lib.terminate)(c),
                6 => {
                    let s = (lib.reset)(c);
                    self.times[me] = 0.0;
                    s
                }
                7 | 8 => {
                    let vrs = self.value_references();
                    let values: Vec<f64> = vrs.iter().map(|_| self.rng.real()).collect();
                    let (vr, value) = (
                        self.maybe_null(vrs.as_ptr()),
                        self.maybe_null(values.as_ptr()),
                    );
                    (lib.set_real)(c, vr, vrs.len(), value)
                }
                9 => {
                    let vrs = self.value_references();
                    let mut values = vec![0.0; vrs.len()];
                    let (vr, value) = (
                        self.maybe_null(vrs.as_ptr()),
                        self.maybe_null_mut(values.as_mut_ptr()),
                    );
                    (lib.get_real)(c, vr, vrs.len(), value)
                }
                10 => {
                    let vrs = self.value_references();
                    let values: Vec<c_int> = vrs.iter().map(|_| self.rng.integer()).collect();
                    (lib.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                }
                11 => {
                    // The Integer and Enumeration variables (the controller's mode), with
                    // values inside and outside their type.
                    let vrs: Vec<c_uint> = self
                        .integer_vrs
                        .iter()
                        .copied()
                        .filter(|_| self.rng.chance(70))
                        .collect();
                    let values: Vec<c_int> = vrs.iter().map(|_| self.rng.integer()).collect();
                    (lib.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                }
                12 => {
                    let vrs = self.value_references();
                    let mut values = vec![0; vrs.len()];
                    (lib.get_integer)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                }
                13 => {
                    let vrs = self.value_references();
                    let values = vec![1 as c_int; vrs.len()];
                    (lib.set_boolean)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                }
                14 => {
                    let vrs = self.value_references();
                    let mut values = vec![0 as c_int; vrs.len()];
                    (lib.get_boolean)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                }
                15 => {
                    let vrs = self.value_references();
                    let mut values = vec![ptr::null::<c_char>(); vrs.len()];
                    (lib.get_string)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                }
                16 => {
                    let vrs = self.value_references();
                    let values = vec![c"1.0".as_ptr(); vrs.len()];
                    (lib.set_string)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                }
                17..=20 => {
                    let t = self.step_start();
                    let h = self.rng.step_size();
                    let s = (lib.do_step)(c, t, h, 1);
                    if s == OK || s == WARNING {
                        self.times[me] = t + h;
                    }
                    s
                }
                21 => {
                    // Into a new state, or over an existing one (perhaps another's).
                    let mut state = if self.rng.chance(70) {
                        ptr::null_mut()
                    } else {
                        self.any_state()
                    };
                    let was_null = state.is_null();
                    let s = (lib.get_fmu_state)(c, &mut state);
                    if s == OK && was_null {
                        self.states.push((me, state));
                    }
                    s
                }
                22 => {
                    let state = self.any_state();
                    (lib.set_fmu_state)(c, state)
                }
                23 => {
                    if self.states.is_empty() {
                        return (lib.free_fmu_state)(c, ptr::null_mut());
                    }
                    let at = self.rng.below(self.states.len() as u64) as usize;
                    let (owner, mut state) = self.states[at];
                    let s = (lib.free_fmu_state)(c, &mut state);
                    if s == OK {
                        assert_eq!(owner, me, "a foreign state was freed");
                        self.states.swap_remove(at);
                    }
                    s
                }
                24 => {
                    let state = self.any_state();
                    let mut size = 0usize;
                    let s = (lib.serialized_size)(c, state, &mut size);
                    if s != OK || size > 1 << 24 {
                        return s;
                    }
                    // Now and then a buffer one byte short.
                    let size = size - usize::from(self.rng.chance(10));
                    let mut bytes = vec![0u8; size];
                    let s = (lib.serialize)(c, state, bytes.as_mut_ptr().cast(), size);
                    if s == OK {
                        self.serialized.push(bytes);
                    }
                    s
                }
                25 | 26 => {
                    let bytes = self.bytes();
                    let mut state = if self.rng.chance(70) {
                        ptr::null_mut()
                    } else {
                        self.any_state()
                    };
                    let was_null = state.is_null();
                    let s = (lib.deserialize)(c, bytes.as_ptr().cast(), bytes.len(), &mut state);
                    if s == OK && was_null {
                        self.states.push((me, state));
                    }
                    s
                }
                27 => {
                    let category = CString::new(if self.rng.chance(50) {
                        "logEvents"
                    } else {
                        "bogus"
                    })
                    .unwrap();
                    let categories = [category.as_ptr()];
                    (lib.set_debug_logging)(
                        c,
                        self.rng.below(2) as c_int,
                        self.rng.below(2) as usize,
                        categories.as_ptr(),
                    )
                }
                28 => {
                    let mut value = 0.0;
                    (lib.get_real_status)(c, self.rng.status_kind(), &mut value)
                }
                29 => {
                    let mut value = 0;
                    (lib.get_boolean_status)(c, self.rng.status_kind(), &mut value)
                }
                30 => {
                    let mut value = 0;
                    match self.rng.below(3) {
                        0 => (lib.get_status)(c, self.rng.status_kind(), &mut value),
                        1 => (lib.get_integer_status)(c, self.rng.status_kind(), &mut value),
                        _ => {
                            let mut text: *const c_char = ptr::null();
                            (lib.get_string_status)(c, self.rng.status_kind(), &mut text)
                        }
                    }
                }
                31 => (lib.cancel_step)(c),
                32 => {
                    let vrs = self.value_references();
                    let orders = vec![1 as c_int; vrs.len()];
                    let mut values = vec![0.0; vrs.len()];
                    if self.rng.chance(50) {
                        (lib.set_real_input_derivatives)(
                            c,
                            vrs.as_ptr(),
                            vrs.len(),
                            orders.as_ptr(),
                            values.as_ptr(),
                        )
                    } else {
                        (lib.get_real_output_derivatives)(
                            c,
                            vrs.as_ptr(),
                            vrs.len(),
                            orders.as_ptr(),
                            values.as_mut_ptr(),
                        )
                    }
                }
                33 => {
                    let vrs = self.value_references();
                    let mut out = vec![0.0; vrs.len()];
                    (lib.get_directional_derivative)(
                        c,
                        vrs.as_ptr(),
                        vrs.len(),
                        vrs.as_ptr(),
                        vrs.len(),
                        out.as_ptr(),
                        out.as_mut_ptr(),
                    )
                }
                _ => {
                    // The next calls go to the other instance, if there is one.
                    self.current = (self.current + 1) % self.instances.len();
                    OK
                }
            }
        }
    }

    /// Every Real variable that can be read now is finite.
    fn check_finite(&self) -> Result<(), String> {
        let instance = &self.instances[self.current];
        let mut values = vec![0.0; self.real_vrs.len()];
        let status = instance.get_real(&self.real_vrs, &mut values);
        instance.take_log();
        if status != OK {
            return Ok(());
        }
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(at) => Err(format!(
                "value reference {} reads {}",
                self.real_vrs[at], values[at]
            )),
        }
    }
}

fn run_sequence<M: FmuModel>(library: &Library, fixtures: &Fixtures, number: u64) {
    let mut rng = Rng(number.wrapping_mul(0x2545_f491_4f6c_dd1d));
    let length = 1 + rng.below(40);
    let count = if rng.chance(30) { 2 } else { 1 };
    let instances: Vec<Instance> = (0..count)
        .map(|i| Instance::new::<M>(library, &format!("seq-{number}-{i}")))
        .collect();
    let variables = M::variables();
    let of_kind = |real: bool| -> Vec<c_uint> {
        (0..variables.len() as c_uint)
            .filter(|&vr| {
                let kind = &variables[vr as usize].kind;
                match real {
                    true => matches!(kind, VariableKind::Real { .. }),
                    false => matches!(
                        kind,
                        VariableKind::Integer { .. } | VariableKind::Enumeration { .. }
                    ),
                }
            })
            .collect()
    };
    let mut sequence = Sequence {
        rng,
        instances,
        current: 0,
        variables: variables.len() as u32,
        real_vrs: of_kind(true),
        integer_vrs: of_kind(false),
        times: vec![0.0; count],
        states: Vec::new(),
        serialized: Vec::new(),
        fixtures,
    };
    // Half the sequences start from step mode, to reach deep states more often.
    if sequence.rng.chance(50) {
        for instance in &sequence.instances {
            let (l, c) = (instance.library, instance.component);
            unsafe {
                assert_eq!((l.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!((l.enter_initialization_mode)(c), OK);
                for &(vr, value) in &fixtures.initial {
                    assert_eq!((l.set_integer)(c, &vr, 1, &value), OK);
                }
                assert_eq!((l.exit_initialization_mode)(c), OK);
            }
        }
    }
    for call in 0..length {
        let status = sequence.call();
        let instance = &sequence.instances[sequence.current];
        assert!(
            (0..=FATAL - 1).contains(&status),
            "{} sequence {number}, call {call}: status {status}; log: {:?}",
            M::MODEL_IDENTIFIER,
            instance.log_lines().last()
        );
        if let Err(what) = sequence.check_finite() {
            panic!(
                "{} sequence {number}, after call {call}: {what}",
                M::MODEL_IDENTIFIER
            );
        }
        instance.take_log();
    }
    // Some states are freed here (by each instance: the foreign ones are refused), the rest
    // are left to fmi2FreeInstance.
    if sequence.rng.chance(50) {
        for (_, mut state) in sequence.states.drain(..) {
            for instance in &sequence.instances {
                unsafe { (library.free_fmu_state)(instance.component, &mut state) };
            }
        }
    }
}

/// The number of sequences: `variable` from the environment, or `default`.
fn sequence_count(variable: &str, default: u64) -> u64 {
    std::env::var(variable)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

#[test]
fn random_call_sequences_never_crash_panic_or_hang() {
    let total = sequence_count("RANDOM_SEQUENCES", 100_000);
    let plant = Library::plant();
    let controller = Library::controller();
    let plant_bytes = stepped_state_bytes::<PlantFmu>(&plant);
    let controller_bytes = stepped_state_bytes::<ControllerFmu>(&controller);
    let plant_fixtures = Fixtures {
        own: plant_bytes.clone(),
        other: controller_bytes.clone(),
        initial: Vec::new(),
    };
    let controller_fixtures = Fixtures {
        own: controller_bytes,
        other: plant_bytes,
        initial: Vec::new(),
    };
    for number in REGRESSIONS.iter().copied().chain(0..total) {
        if number % 2 == 0 {
            run_sequence::<PlantFmu>(&plant, &plant_fixtures, number);
        } else {
            run_sequence::<ControllerFmu>(&controller, &controller_fixtures, number);
        }
    }
}

#[test]
fn random_call_sequences_never_crash_panic_or_hang_the_motion_system() {
    let total = sequence_count("RANDOM_SYSTEM_SEQUENCES", 40_000);
    let system = Library::motion_system();
    // The other model's bytes are the plant's: the same part, another envelope.
    let fixtures = Fixtures {
        own: stepped_state_bytes::<MotionSystemFmu>(&system),
        other: stepped_state_bytes::<PlantFmu>(&Library::plant()),
        initial: Vec::new(),
    };
    for number in SYSTEM_REGRESSIONS.iter().copied().chain(0..total) {
        run_sequence::<MotionSystemFmu>(&system, &fixtures, number);
    }
}

/// `algorithm` = `value` for `M`'s sessions and state bytes (1 the classical washout; 2 the
/// predictive planner, the default, whose sequences are fewer: each step re-plans).
fn algorithm<M: FmuModel>(value: c_int) -> Vec<(c_uint, c_int)> {
    vec![(fmi_host::value_references::<M>(&["algorithm"])[0], value)]
}

/// MotionCueing's random sequences. They found three model bugs, now fixed: finite extreme
/// parameters (`zeta_heave = 1e300` rounded a Tustin denominator to 0), crafted states with
/// edited filter coefficients or histories that read NaN or infinity after the next step.
#[test]
fn random_call_sequences_never_crash_panic_or_hang_motion_cueing() {
    let total = sequence_count("RANDOM_CUEING_SEQUENCES", 30_000);
    let cueing = Library::motion_cueing();
    // The classical washout (`algorithm` = 1, set: the default is the planner, below). The
    // other model's bytes are the MotionSystem's, its partner in the cueing chain.
    let initial = algorithm::<CueingFmu>(1);
    let fixtures = Fixtures {
        own: stepped_state_bytes_with::<CueingFmu>(&cueing, &initial),
        other: stepped_state_bytes::<MotionSystemFmu>(&Library::motion_system()),
        initial,
    };
    for number in CUEING_REGRESSIONS.iter().copied().chain(0..total) {
        run_sequence::<CueingFmu>(&cueing, &fixtures, number);
    }
}

/// The same with predictive cueing (`algorithm` = 2) in the sequences that start from step
/// mode and in the state bytes they draw from: 3,000 (`RANDOM_PREDICTIVE_SEQUENCES`
/// overrides), each step re-planning every 10 ms; the other model's bytes are the washout's.
#[test]
fn random_call_sequences_never_crash_panic_or_hang_predictive_motion_cueing() {
    let total = sequence_count("RANDOM_PREDICTIVE_SEQUENCES", 3_000);
    let cueing = Library::motion_cueing();
    let initial = algorithm::<CueingFmu>(2);
    let fixtures = Fixtures {
        own: stepped_state_bytes_with::<CueingFmu>(&cueing, &initial),
        other: stepped_state_bytes_with::<CueingFmu>(&cueing, &algorithm::<CueingFmu>(1)),
        initial,
    };
    for number in CUEING_REGRESSIONS.iter().copied().chain(0..total) {
        run_sequence::<CueingFmu>(&cueing, &fixtures, number);
    }
}

/// The cueing chain's random sequences (fewer: each of its steps runs the cueing and the
/// closed loop).
#[test]
fn random_call_sequences_never_crash_panic_or_hang_the_cueing_chain() {
    let total = sequence_count("RANDOM_CHAIN_SEQUENCES", 10_000);
    let chain = Library::cueing_chain();
    // With the classical washout, as MotionCueing's above. The other model's bytes are the
    // MotionSystem's, one of its parts.
    let initial = algorithm::<CueingChainFmu>(1);
    let fixtures = Fixtures {
        own: stepped_state_bytes_with::<CueingChainFmu>(&chain, &initial),
        other: stepped_state_bytes::<MotionSystemFmu>(&Library::motion_system()),
        initial,
    };
    for number in 0..total {
        run_sequence::<CueingChainFmu>(&chain, &fixtures, number);
    }
}
