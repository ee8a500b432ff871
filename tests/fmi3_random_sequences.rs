//! FMI 3.0 counterpart of tests/random_sequences.rs: seeded random sequences of fmi3 calls
//! with random arguments against the four models, through the generic fmi3 functions in
//! process (the code behind every exported symbol). After every call:
//! - the status is one the standard defines, and never fmi3Fatal (no panic reached the ABI);
//! - the instance is consistent with the standard's state machine
//!   (tests/support/fmi3_states.rs): a call the state does not allow returned fmi3Error and
//!   changed no state; an allowed call that succeeded moved to the state the standard names;
//!   fmi3Discard only from fmi3DoStep, into Step Discarded; an fmi3Error left the state or
//!   entered Error;
//! - where values can be read, every Float64 variable (arrays whole) reads finite.
//!
//! At the end of each sequence that initialized the instance, its own FMU state survives a
//! serialize → deserialize → set → serialize round trip byte for byte.
//!
//! Besides plausible calls a sequence makes: wrong `nValues`, unknown value references, NULL
//! arrays with nValueReferences > 0, NaN, infinities and huge values, invalid Enumeration
//! values, random start and stop times, steps of every bad size and at wrong times, calls
//! after fmi3Terminate and fmi3Reset, Event Mode with and without `eventModeUsed`, damaged
//! and truncated serialized states. 2,500 sequences per model (`FMI3_RANDOM_SEQUENCES`
//! overrides); each is reproducible from its number, which a failure prints.

#[path = "support/fmi3_states.rs"]
mod fmi3_states;
mod fmi3_support;
#[path = "support/rng.rs"]
mod rng;

use std::ptr;

use fmi3_states::*;
use fmi3_support::Session;
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::shapes::fmi3_variables;
use pneumatic_platform::fmi::{FmuModel, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};
use rng::Rng;

/// The FMI 3 variables of `M` by type: (value reference, number of elements).
struct Vars {
    float64: Vec<(u32, usize)>,
    int32: Vec<(u32, usize)>,
    int64: Vec<(u32, usize)>,
    boolean: Vec<(u32, usize)>,
    /// One past the largest value reference (`time`'s is the last).
    end: u32,
}

fn vars<M: FmuModel>() -> Vars {
    let table = M::variables();
    let all = fmi3_variables(table).expect("FMI 3 view");
    let of = |f: fn(&VariableKind<M>) -> bool| -> Vec<(u32, usize)> {
        all.iter()
            .filter(|v| f(&table[v.first].kind))
            .map(|v| (v.first as u32, v.len))
            .collect()
    };
    Vars {
        float64: of(|k| matches!(k, VariableKind::Real { .. })),
        int32: of(|k| matches!(k, VariableKind::Integer { .. })),
        int64: of(|k| matches!(k, VariableKind::Enumeration { .. })),
        boolean: of(|k| matches!(k, VariableKind::Boolean { .. })),
        end: table.len() as u32 + 1,
    }
}

/// What a call was, for the state machine check.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    EnterInit,
    ExitInit,
    Step,
    Set,
    Get,
    Terminate,
    Reset,
    /// An FMU state function that leaves the state alone.
    StateFunction,
    /// fmi3SetFMUState of a state saved in `Reach`.
    SetState(Reach),
    EnterEventMode,
    EnterStepMode,
}

/// The states where the standard allows `kind`, and where a success leads (`None`: stays).
fn rule(kind: Kind, event_mode_used: bool) -> (&'static [Reach], Option<Reach>) {
    match kind {
        Kind::EnterInit => (&[Instantiated], Some(InitializationMode)),
        Kind::ExitInit if event_mode_used => (&[InitializationMode], Some(EventMode)),
        Kind::ExitInit => (&[InitializationMode], Some(StepMode)),
        Kind::Step => (&[StepMode], None),
        Kind::Set => (SET, None),
        Kind::Get => (GET, None),
        Kind::Terminate => (INITIALIZED, Some(Terminated)),
        Kind::Reset => (SETABLE, Some(Instantiated)),
        Kind::StateFunction => (SETABLE, None),
        Kind::SetState(saved) => (SETABLE, Some(saved)),
        Kind::EnterEventMode if event_mode_used => (&[StepMode], Some(EventMode)),
        Kind::EnterEventMode => (&[], None),
        Kind::EnterStepMode => (&[EventMode], Some(StepMode)),
    }
}

struct Sequence<M: FmuModel> {
    rng: Rng,
    s: Session<M>,
    vars: Vars,
    event_mode_used: bool,
    /// The state the test believes the instance is in.
    state: Reach,
    /// The end of the last completed step, as far as the sequence knows.
    time: f64,
    /// FMU states held, with the state the instance was in when each was taken.
    saved: Vec<(Fmi3FmuState, Reach)>,
    /// Serialized states of this model.
    serialized: Vec<Vec<u8>>,
}

impl<M: FmuModel> Sequence<M> {
    /// Random value references of a list: mostly real ones, sometimes unknown ones; and the
    /// `nValues` they need (sometimes off by one).
    fn pick(&mut self, pool: &[(u32, usize)]) -> (Vec<u32>, usize) {
        let n = 1 + self.rng.below(4) as usize;
        let mut vrs = Vec::new();
        let mut values = 0;
        for _ in 0..n {
            if pool.is_empty() || self.rng.chance(5) {
                vrs.push(self.rng.below(u64::from(self.vars.end) + 3) as u32);
                values += 1;
            } else {
                let (vr, len) = pool[self.rng.below(pool.len() as u64) as usize];
                vrs.push(vr);
                values += len;
            }
        }
        if self.rng.chance(8) {
            values = if self.rng.chance(50) {
                values + 1
            } else {
                values.saturating_sub(1)
            };
        }
        (vrs, values)
    }

    fn call(&mut self) -> (Fmi3Status, Kind) {
        let i = self.s.instance;
        match self.rng.below(20) {
            0 | 1 => {
                let start = if self.rng.chance(80) {
                    0.0
                } else {
                    self.rng.real()
                };
                let stop = self.rng.chance(30).then(|| self.rng.real());
                self.time = start;
                (self.s.enter_init(start, stop), Kind::EnterInit)
            }
            2 | 3 => (self.s.exit_init(), Kind::ExitInit),
            4..=7 => {
                let t = if self.rng.chance(90) {
                    self.time
                } else {
                    self.rng.real()
                };
                let h = self.rng.step_size();
                let step = self.s.step(t, h);
                if step.status == Fmi3Status::Ok {
                    self.time = step.last_successful_time;
                }
                (step.status, Kind::Step)
            }
            8 | 9 => {
                let pool = std::mem::take(&mut self.vars.float64);
                let (vrs, n) = self.pick(&pool);
                self.vars.float64 = pool;
                let values: Vec<f64> = (0..n).map(|_| self.rng.real()).collect();
                (self.s.set_f64(&vrs, &values), Kind::Set)
            }
            10 => {
                let pool = std::mem::take(&mut self.vars.int64);
                let (vrs, n) = self.pick(&pool);
                self.vars.int64 = pool;
                let values: Vec<i64> = (0..n).map(|_| i64::from(self.rng.integer())).collect();
                (self.s.set_i64(&vrs, &values), Kind::Set)
            }
            11 => {
                let pool = std::mem::take(&mut self.vars.int32);
                let (vrs, n) = self.pick(&pool);
                self.vars.int32 = pool;
                let values: Vec<i32> = (0..n).map(|_| self.rng.integer()).collect();
                (self.s.set_i32(&vrs, &values), Kind::Set)
            }
            12 => {
                let pool = std::mem::take(&mut self.vars.boolean);
                let (vrs, n) = self.pick(&pool);
                self.vars.boolean = pool;
                let values: Vec<u8> = (0..n).map(|_| self.rng.below(3) as u8).collect();
                (self.s.set_bool(&vrs, &values), Kind::Set)
            }
            13 => {
                let pool = std::mem::take(&mut self.vars.float64);
                let (vrs, n) = self.pick(&pool);
                self.vars.float64 = pool;
                (self.s.get_f64(&vrs, n).0, Kind::Get)
            }
            14 => {
                // NULL arrays with nValueReferences > 0.
                if self.rng.chance(50) {
                    let status =
                        unsafe { abi::fmi3SetFloat64::<M>(i, ptr::null(), 2, ptr::null(), 2) };
                    (status, Kind::Set)
                } else {
                    let status =
                        unsafe { abi::fmi3GetFloat64::<M>(i, ptr::null(), 2, ptr::null_mut(), 2) };
                    (status, Kind::Get)
                }
            }
            15 => match self.rng.below(3) {
                0 => (self.s.terminate(), Kind::Terminate),
                1 => (self.s.reset(), Kind::Reset),
                _ => {
                    if self.rng.chance(50) {
                        (
                            unsafe { abi::fmi3EnterEventMode::<M>(i) },
                            Kind::EnterEventMode,
                        )
                    } else {
                        (
                            unsafe { abi::fmi3EnterStepMode::<M>(i) },
                            Kind::EnterStepMode,
                        )
                    }
                }
            },
            16 => {
                let mut state = ptr::null_mut();
                let status = unsafe { abi::fmi3GetFMUState::<M>(i, &mut state) };
                if !state.is_null() {
                    self.saved.push((state, self.state));
                }
                (status, Kind::StateFunction)
            }
            17 if !self.saved.is_empty() => {
                let k = self.rng.below(self.saved.len() as u64) as usize;
                let (state, reach) = self.saved[k];
                if self.rng.chance(30) {
                    let mut state = state;
                    self.saved.swap_remove(k);
                    (self.s.free_state(&mut state), Kind::StateFunction)
                } else {
                    (self.s.set_state(state), Kind::SetState(reach))
                }
            }
            18 if !self.saved.is_empty() => {
                let k = self.rng.below(self.saved.len() as u64) as usize;
                let (state, _) = self.saved[k];
                let mut size = 0;
                let status = unsafe { abi::fmi3SerializedFMUStateSize::<M>(i, state, &mut size) };
                if status == Fmi3Status::Ok {
                    let mut bytes = vec![0u8; size];
                    let status = unsafe {
                        abi::fmi3SerializeFMUState::<M>(i, state, bytes.as_mut_ptr(), size)
                    };
                    assert_eq!(status, Fmi3Status::Ok);
                    self.serialized.push(bytes);
                }
                (status, Kind::StateFunction)
            }
            _ if !self.serialized.is_empty() => {
                let k = self.rng.below(self.serialized.len() as u64) as usize;
                let mut bytes = self.serialized[k].clone();
                match self.rng.below(4) {
                    0 => {
                        let at = self.rng.below(bytes.len() as u64) as usize;
                        bytes[at] ^= 1 << self.rng.below(8);
                    }
                    1 => bytes.truncate(self.rng.below(bytes.len() as u64) as usize),
                    _ => {}
                }
                let mut state = ptr::null_mut();
                let status = unsafe {
                    abi::fmi3DeserializeFMUState::<M>(i, bytes.as_ptr(), bytes.len(), &mut state)
                };
                if status == Fmi3Status::Ok {
                    // The state it holds is not known here: only freed again.
                    assert_eq!(self.s.free_state(&mut state), Fmi3Status::Ok);
                } else {
                    assert!(state.is_null(), "a refused state was written");
                }
                (status, Kind::StateFunction)
            }
            _ => (self.s.get_f64(&[], 0).0, Kind::Get),
        }
    }

    /// The checks after every call; `Err` says what is wrong.
    fn check(&mut self, status: Fmi3Status, kind: Kind, before: Reach) -> Result<(), String> {
        if status == Fmi3Status::Fatal {
            return Err(format!("fmi3Fatal: {:?}", self.s.log.lines().last()));
        }
        self.s.log.clear();
        let now = reach(&state_name(&self.s));
        let (states, next) = rule(kind, self.event_mode_used);
        let expected: Vec<Reach> = if !states.contains(&before) {
            if status != Fmi3Status::Error {
                return Err(format!("{kind:?} in {before:?} not refused: {status:?}"));
            }
            vec![before]
        } else {
            match status {
                Fmi3Status::Ok | Fmi3Status::Warning => vec![next.unwrap_or(before)],
                Fmi3Status::Discard if kind == Kind::Step => vec![StepDiscarded],
                Fmi3Status::Error => vec![before, Error],
                _ => return Err(format!("{kind:?} in {before:?} returned {status:?}")),
            }
        };
        if !expected.contains(&now) {
            return Err(format!(
                "{kind:?} in {before:?} returned {status:?} and left {now:?}, not {expected:?}"
            ));
        }
        self.state = now;
        if GET.contains(&now) {
            for &(vr, len) in &self.vars.float64 {
                // As in FMI 2.0's test: a value that cannot be computed (initial values from
                // refused parameters) is an error with a reason, never a number that is not
                // finite.
                let (status, values) = self.s.get_f64(&[vr], len);
                let log = self.s.log.take();
                match status {
                    Fmi3Status::Ok if values.iter().all(|v| v.is_finite()) => {}
                    Fmi3Status::Error
                        if log
                            .iter()
                            .any(|l| l.message.starts_with("fmi3GetFloat64: ")) => {}
                    _ => {
                        return Err(format!(
                            "vr {vr} reads {status:?} {values:?} in {now:?}: {log:?}"
                        ))
                    }
                }
            }
        }
        Ok(())
    }
}

fn reach(name: &str) -> Reach {
    *REACHABLE
        .iter()
        .find(|&&r| name_of(r) == name)
        .unwrap_or_else(|| panic!("unknown state {name}"))
}

fn run_sequence<M: FmuModel>(number: u64) {
    run_sequence_with::<M>(number, &[]);
}

/// [`run_sequence`], with `initial` (Int32 value references and values) set in initialization
/// mode by the sequences that start from Step Mode (MotionCueing's `algorithm` = 2).
fn run_sequence_with<M: FmuModel>(number: u64, initial: &[(u32, i32)]) {
    let mut rng = Rng(number.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x3f3);
    let length = 1 + rng.below(40);
    let event_mode_used = rng.chance(30);
    let s = Session::<M>::with(false, event_mode_used);
    let mut sequence = Sequence {
        rng,
        s,
        vars: vars::<M>(),
        event_mode_used,
        state: Instantiated,
        time: 0.0,
        saved: Vec::new(),
        serialized: Vec::new(),
    };
    // Half the sequences start from Step Mode, to reach deep states more often.
    if sequence.rng.chance(50) {
        assert_eq!(sequence.s.enter_init(0.0, None), Fmi3Status::Ok);
        for &(vr, value) in initial {
            assert_eq!(sequence.s.set_i32(&[vr], &[value]), Fmi3Status::Ok);
        }
        assert_eq!(sequence.s.exit_init(), Fmi3Status::Ok);
        if event_mode_used {
            assert_eq!(
                unsafe { abi::fmi3EnterStepMode::<M>(sequence.s.instance) },
                Fmi3Status::Ok
            );
        }
        sequence.state = StepMode;
    }
    for call in 0..length {
        let before = sequence.state;
        let (status, kind) = sequence.call();
        if let Err(what) = sequence.check(status, kind, before) {
            panic!(
                "{} sequence {number}, call {call}: {what}",
                M::MODEL_IDENTIFIER
            );
        }
    }
    // The round trip from states after a successful initialization: before it (and in Error)
    // the parameters set are not checked yet, and the FMU refuses bytes whose model does not
    // run ("the model in it is inconsistent"), its own included.
    if matches!(
        sequence.state,
        EventMode | StepMode | StepDiscarded | Terminated
    ) {
        let s = &sequence.s;
        let state = s.get_state();
        let bytes = s.serialize(state);
        let copy = s.deserialize(&bytes).unwrap_or_else(|e| {
            panic!(
                "sequence {number}: own bytes {e:?} in {:?}: {:?}",
                sequence.state,
                s.log.lines()
            )
        });
        assert_eq!(s.set_state(copy), Fmi3Status::Ok);
        let again = s.get_state();
        assert_eq!(
            s.serialize(again),
            bytes,
            "{} sequence {number}: round trip",
            M::MODEL_IDENTIFIER
        );
        for mut st in [state, copy, again] {
            assert_eq!(s.free_state(&mut st), Fmi3Status::Ok);
        }
    }
    // Half the held states are freed here, the rest are left to fmi3FreeInstance.
    if sequence.rng.chance(50) {
        for (mut state, _) in sequence.saved.drain(..) {
            assert_eq!(sequence.s.free_state(&mut state), Fmi3Status::Ok);
        }
    }
}

fn count() -> u64 {
    std::env::var("FMI3_RANDOM_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_500)
}

#[test]
fn random_fmi3_sequences_keep_the_plant_consistent() {
    (0..count()).for_each(run_sequence::<PlantFmu>);
}

#[test]
fn random_fmi3_sequences_keep_the_controller_consistent() {
    (0..count()).for_each(run_sequence::<ControllerFmu>);
}

#[test]
fn random_fmi3_sequences_keep_the_motion_system_consistent() {
    (0..count()).for_each(run_sequence::<MotionSystemFmu>);
}

/// `M`'s `algorithm` parameter set to `value` (1 the classical washout, 2 the planner, the
/// default, whose sequences are fewer: below).
fn algorithm<M: FmuModel>(value: i32) -> [(u32, i32); 1] {
    let algorithm = M::variables()
        .iter()
        .position(|v| v.name == "algorithm")
        .expect("algorithm") as u32;
    [(algorithm, value)]
}

#[test]
fn random_fmi3_sequences_keep_motion_cueing_consistent() {
    let (cueing, chain) = (algorithm::<CueingFmu>(1), algorithm::<CueingChainFmu>(1));
    (0..count()).for_each(|number| run_sequence_with::<CueingFmu>(number, &cueing));
    (0..count()).for_each(|number| run_sequence_with::<CueingChainFmu>(number, &chain));
}

/// The same with predictive cueing (`algorithm` = 2) in the sequences that start from Step
/// Mode: a fifth as many (`FMI3_RANDOM_SEQUENCES` / 5), each step re-planning every 10 ms.
#[test]
fn random_fmi3_sequences_keep_predictive_motion_cueing_consistent() {
    let predictive = algorithm::<CueingFmu>(2);
    (0..count() / 5).for_each(|number| run_sequence_with::<CueingFmu>(number, &predictive));
}
