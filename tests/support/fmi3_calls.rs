//! Every fmi3 function that takes an instance, as one call with valid arguments on a toy
//! instance, and what the FMI 3.0.2 standard says about it in each state (the table and its
//! sources: tests/fmi3_state_table.rs). Shared by the state-table test, which runs each call
//! in every state, and the bad-arguments test, which runs each on a NULL instance.
#![allow(dead_code)]

use std::ptr;

use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;

use super::fmi3_states::*;
use super::fmi3_support::toy::{vr, Toy};
use super::fmi3_support::Session;

pub const H: f64 = 0.01;

pub fn enter_event_mode(s: &Session<Toy>) -> Fmi3Status {
    unsafe { abi::fmi3EnterEventMode::<Toy>(s.instance) }
}

pub fn enter_step_mode(s: &Session<Toy>) -> Fmi3Status {
    unsafe { abi::fmi3EnterStepMode::<Toy>(s.instance) }
}

/// Valid serialized bytes of a toy state.
pub fn valid_bytes() -> Vec<u8> {
    let s = Session::<Toy>::started(0.0);
    let state = s.get_state();
    s.serialize(state)
}

/// The serialized form of the instance's current state (`None` in Fatal, where nothing but
/// freeing is allowed).
pub fn snapshot(s: &Session<Toy>, state: Reach) -> Option<Vec<u8>> {
    (state != Fatal).then(|| {
        let mut current = s.get_state();
        let bytes = s.serialize(current);
        assert_eq!(s.free_state(&mut current), Fmi3Status::Ok);
        s.log.clear();
        bytes
    })
}

pub type Call = fn(&Session<Toy>, Fmi3FmuState, &[u8]) -> Fmi3Status;

/// What the standard says about one function.
#[derive(Clone, Copy)]
pub enum Expect {
    /// Allowed in these states, with this status, leaving the instance in `next` (`None`:
    /// unchanged); refused as an illegal call sequence elsewhere.
    Allowed {
        states: &'static [Reach],
        status: Fmi3Status,
        next: Option<Reach>,
    },
    /// Does not apply to these FMUs: refused with a reason in every state.
    NotProvided,
}

pub struct Row {
    pub function: &'static str,
    pub call: Call,
    pub expect: Expect,
}

pub fn allowed(states: &'static [Reach], status: Fmi3Status, next: Option<Reach>) -> Expect {
    Expect::Allowed {
        states,
        status,
        next,
    }
}

pub fn ok_in(states: &'static [Reach]) -> Expect {
    allowed(states, Fmi3Status::Ok, None)
}

pub fn row(function: &'static str, call: Call, expect: Expect) -> Row {
    Row {
        function,
        call,
        expect,
    }
}

/// fmi3Get/Set{VariableType} with an empty list, for the types the toy has no variable of.
macro_rules! empty_get {
    ($name:literal, $f:ident, $t:ty, $zero:expr) => {
        row(
            $name,
            |s, _, _| {
                let mut value: [$t; 1] = [$zero];
                unsafe { abi::$f::<Toy>(s.instance, ptr::null(), 0, value.as_mut_ptr(), 0) }
            },
            ok_in(GET),
        )
    };
}
macro_rules! empty_set {
    ($name:literal, $f:ident, $t:ty, $zero:expr) => {
        row(
            $name,
            |s, _, _| {
                let value: [$t; 1] = [$zero];
                unsafe { abi::$f::<Toy>(s.instance, ptr::null(), 0, value.as_ptr(), 0) }
            },
            ok_in(SET),
        )
    };
}

pub fn table() -> Vec<Row> {
    use Fmi3Status as S;
    let mut rows = vec![
        row(
            "fmi3SetDebugLogging",
            |s, _, _| unsafe {
                abi::fmi3SetDebugLogging::<Toy>(s.instance, FMI3_FALSE, 0, ptr::null())
            },
            ok_in(SETABLE),
        ),
        row(
            "fmi3EnterInitializationMode",
            |s, _, _| s.enter_init(0.0, None),
            allowed(&[Instantiated], S::Ok, Some(InitializationMode)),
        ),
        row(
            "fmi3ExitInitializationMode",
            |s, _, _| s.exit_init(),
            // The sessions are instantiated with eventModeUsed.
            allowed(&[InitializationMode], S::Ok, Some(EventMode)),
        ),
        row(
            "fmi3EnterEventMode",
            |s, _, _| enter_event_mode(s),
            allowed(&[StepMode], S::Ok, Some(EventMode)),
        ),
        row(
            "fmi3EnterStepMode",
            |s, _, _| enter_step_mode(s),
            allowed(&[EventMode], S::Ok, Some(StepMode)),
        ),
        row(
            "fmi3UpdateDiscreteStates",
            |s, _, _| {
                let (mut a, mut b, mut c, mut d, mut e) = (0u8, 0u8, 0u8, 0u8, 0u8);
                let mut next = 0.0;
                unsafe {
                    abi::fmi3UpdateDiscreteStates::<Toy>(
                        s.instance, &mut a, &mut b, &mut c, &mut d, &mut e, &mut next,
                    )
                }
            },
            ok_in(&[EventMode]),
        ),
        row(
            "fmi3Terminate",
            |s, _, _| s.terminate(),
            allowed(INITIALIZED, S::Ok, Some(Terminated)),
        ),
        row(
            "fmi3Reset",
            |s, _, _| s.reset(),
            allowed(SETABLE, S::Ok, Some(Instantiated)),
        ),
        row(
            "fmi3DoStep",
            |s, _, _| s.step(0.0, H).status,
            ok_in(&[StepMode]),
        ),
        row(
            "fmi3GetFloat64",
            |s, _, _| s.get_f64(&[vr::X], 1).0,
            ok_in(GET),
        ),
        row(
            "fmi3GetInt32",
            |s, _, _| s.get_i32(&[vr::STEPS], 1).0,
            ok_in(GET),
        ),
        // An Enumeration is read and written through the Int64 functions.
        row(
            "fmi3GetInt64",
            |s, _, _| s.get_i64(&[vr::MODE], 1).0,
            ok_in(GET),
        ),
        row(
            "fmi3GetBoolean",
            |s, _, _| s.get_bool(&[vr::ENABLED], 1).0,
            ok_in(GET),
        ),
        row(
            "fmi3SetFloat64",
            |s, _, _| s.set_f64(&[vr::U], &[1.0]),
            ok_in(SET),
        ),
        row(
            "fmi3SetInt32",
            |s, _, _| s.set_i32(&[vr::INCREMENT], &[2]),
            ok_in(SET),
        ),
        row(
            "fmi3SetBoolean",
            |s, _, _| s.set_bool(&[vr::ENABLED], &[FMI3_TRUE]),
            ok_in(SET),
        ),
        empty_get!("fmi3GetFloat32", fmi3GetFloat32, f32, 0.0),
        empty_get!("fmi3GetInt8", fmi3GetInt8, i8, 0),
        empty_get!("fmi3GetUInt8", fmi3GetUInt8, u8, 0),
        empty_get!("fmi3GetInt16", fmi3GetInt16, i16, 0),
        empty_get!("fmi3GetUInt16", fmi3GetUInt16, u16, 0),
        empty_get!("fmi3GetUInt32", fmi3GetUInt32, u32, 0),
        empty_get!("fmi3GetUInt64", fmi3GetUInt64, u64, 0),
        empty_get!("fmi3GetString", fmi3GetString, Fmi3String, ptr::null()),
        empty_set!("fmi3SetFloat32", fmi3SetFloat32, f32, 0.0),
        empty_set!("fmi3SetInt8", fmi3SetInt8, i8, 0),
        empty_set!("fmi3SetUInt8", fmi3SetUInt8, u8, 0),
        empty_set!("fmi3SetInt16", fmi3SetInt16, i16, 0),
        empty_set!("fmi3SetUInt16", fmi3SetUInt16, u16, 0),
        empty_set!("fmi3SetUInt32", fmi3SetUInt32, u32, 0),
        empty_set!("fmi3SetInt64", fmi3SetInt64, i64, 0),
        empty_set!("fmi3SetUInt64", fmi3SetUInt64, u64, 0),
        empty_set!("fmi3SetString", fmi3SetString, Fmi3String, ptr::null()),
        row(
            "fmi3GetBinary",
            |s, _, _| {
                let mut sizes = [0usize; 1];
                let mut values: [Fmi3Binary; 1] = [ptr::null()];
                unsafe {
                    abi::fmi3GetBinary::<Toy>(
                        s.instance,
                        ptr::null(),
                        0,
                        sizes.as_mut_ptr(),
                        values.as_mut_ptr(),
                        0,
                    )
                }
            },
            ok_in(GET),
        ),
        row(
            "fmi3SetBinary",
            |s, _, _| {
                let sizes = [0usize; 1];
                let values: [Fmi3Binary; 1] = [ptr::null()];
                unsafe {
                    abi::fmi3SetBinary::<Toy>(
                        s.instance,
                        ptr::null(),
                        0,
                        sizes.as_ptr(),
                        values.as_ptr(),
                        0,
                    )
                }
            },
            ok_in(SET),
        ),
        // §2.3 Event Mode: clocks are set and read in Event Mode only (§4.2: "During Step
        // Mode, clocked variables can not be set or get"). The toy has no clock: a value
        // reference that is none is refused everywhere.
        row(
            "fmi3GetClock",
            |s, _, _| {
                let (v, mut values) = ([vr::X], [FMI3_FALSE; 1]);
                unsafe { abi::fmi3GetClock::<Toy>(s.instance, v.as_ptr(), 1, values.as_mut_ptr()) }
            },
            Expect::NotProvided,
        ),
        row(
            "fmi3SetClock",
            |s, _, _| {
                let (v, values) = ([vr::X], [FMI3_TRUE; 1]);
                unsafe { abi::fmi3SetClock::<Toy>(s.instance, v.as_ptr(), 1, values.as_ptr()) }
            },
            Expect::NotProvided,
        ),
        row(
            "fmi3GetFMUState",
            |s, _, _| {
                let mut state = ptr::null_mut();
                let status = unsafe { abi::fmi3GetFMUState::<Toy>(s.instance, &mut state) };
                if !state.is_null() {
                    unsafe { abi::fmi3FreeFMUState::<Toy>(s.instance, &mut state) };
                }
                status
            },
            ok_in(SETABLE),
        ),
        // The saved state was taken in Instantiated: restoring it restores that state.
        row(
            "fmi3SetFMUState",
            |s, saved, _| s.set_state(saved),
            allowed(SETABLE, S::Ok, Some(Instantiated)),
        ),
        row(
            "fmi3FreeFMUState",
            |s, saved, _| {
                let mut state = saved;
                s.free_state(&mut state)
            },
            ok_in(SETABLE),
        ),
        row(
            "fmi3SerializedFMUStateSize",
            |s, saved, _| {
                let mut size = 0;
                unsafe { abi::fmi3SerializedFMUStateSize::<Toy>(s.instance, saved, &mut size) }
            },
            ok_in(SETABLE),
        ),
        row(
            "fmi3SerializeFMUState",
            |s, saved, _| {
                let mut bytes = vec![0u8; 1 << 16];
                unsafe {
                    abi::fmi3SerializeFMUState::<Toy>(
                        s.instance,
                        saved,
                        bytes.as_mut_ptr(),
                        bytes.len(),
                    )
                }
            },
            ok_in(SETABLE),
        ),
        row(
            "fmi3DeserializeFMUState",
            |s, _, bytes| {
                let mut state = ptr::null_mut();
                let status = unsafe {
                    abi::fmi3DeserializeFMUState::<Toy>(
                        s.instance,
                        bytes.as_ptr(),
                        bytes.len(),
                        &mut state,
                    )
                };
                if !state.is_null() {
                    unsafe { abi::fmi3FreeFMUState::<Toy>(s.instance, &mut state) };
                }
                status
            },
            ok_in(SETABLE),
        ),
    ];
    rows.extend(not_provided_rows());
    rows
}

/// The functions that do not apply to a Co-Simulation FMU without clocks, structural
/// parameters, dependencies or derivatives.
pub fn not_provided_rows() -> Vec<Row> {
    let not = |function, call: Call| row(function, call, Expect::NotProvided);
    vec![
        not("fmi3GetNumberOfVariableDependencies", |s, _, _| {
            let mut n = 0usize;
            unsafe { abi::fmi3GetNumberOfVariableDependencies::<Toy>(s.instance, vr::X, &mut n) }
        }),
        not("fmi3GetVariableDependencies", |s, _, _| {
            let (mut a, mut b, mut c, mut d) = ([0usize; 1], [0u32; 1], [0usize; 1], [0i32; 1]);
            unsafe {
                abi::fmi3GetVariableDependencies::<Toy>(
                    s.instance,
                    vr::X,
                    a.as_mut_ptr(),
                    b.as_mut_ptr(),
                    c.as_mut_ptr(),
                    d.as_mut_ptr().cast(),
                    0,
                )
            }
        }),
        not("fmi3GetDirectionalDerivative", |s, _, _| {
            let (u, k, seed, mut out) = ([vr::X], [vr::U], [1.0], [0.0]);
            unsafe {
                abi::fmi3GetDirectionalDerivative::<Toy>(
                    s.instance,
                    u.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    1,
                )
            }
        }),
        not("fmi3GetAdjointDerivative", |s, _, _| {
            let (u, k, seed, mut out) = ([vr::X], [vr::U], [1.0], [0.0]);
            unsafe {
                abi::fmi3GetAdjointDerivative::<Toy>(
                    s.instance,
                    u.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    1,
                )
            }
        }),
        not("fmi3EnterConfigurationMode", |s, _, _| unsafe {
            abi::fmi3EnterConfigurationMode::<Toy>(s.instance)
        }),
        not("fmi3ExitConfigurationMode", |s, _, _| unsafe {
            abi::fmi3ExitConfigurationMode::<Toy>(s.instance)
        }),
        not("fmi3GetIntervalDecimal", |s, _, _| {
            let (v, mut i, mut q) = ([vr::X], [0.0], [0i32]);
            unsafe {
                abi::fmi3GetIntervalDecimal::<Toy>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    i.as_mut_ptr(),
                    q.as_mut_ptr().cast(),
                )
            }
        }),
        not("fmi3GetIntervalFraction", |s, _, _| {
            let (v, mut c, mut r, mut q) = ([vr::X], [0u64], [0u64], [0i32]);
            unsafe {
                abi::fmi3GetIntervalFraction::<Toy>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    c.as_mut_ptr(),
                    r.as_mut_ptr(),
                    q.as_mut_ptr().cast(),
                )
            }
        }),
        not("fmi3GetShiftDecimal", |s, _, _| {
            let (v, mut i) = ([vr::X], [0.0]);
            unsafe { abi::fmi3GetShiftDecimal::<Toy>(s.instance, v.as_ptr(), 1, i.as_mut_ptr()) }
        }),
        not("fmi3GetShiftFraction", |s, _, _| {
            let (v, mut c, mut r) = ([vr::X], [0u64], [0u64]);
            unsafe {
                abi::fmi3GetShiftFraction::<Toy>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    c.as_mut_ptr(),
                    r.as_mut_ptr(),
                )
            }
        }),
        not("fmi3SetIntervalDecimal", |s, _, _| {
            let (v, i) = ([vr::X], [1.0]);
            unsafe { abi::fmi3SetIntervalDecimal::<Toy>(s.instance, v.as_ptr(), 1, i.as_ptr()) }
        }),
        not("fmi3SetIntervalFraction", |s, _, _| {
            let (v, c, r) = ([vr::X], [1u64], [1u64]);
            unsafe {
                abi::fmi3SetIntervalFraction::<Toy>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    c.as_ptr(),
                    r.as_ptr(),
                )
            }
        }),
        not("fmi3SetShiftDecimal", |s, _, _| {
            let (v, i) = ([vr::X], [1.0]);
            unsafe { abi::fmi3SetShiftDecimal::<Toy>(s.instance, v.as_ptr(), 1, i.as_ptr()) }
        }),
        not("fmi3SetShiftFraction", |s, _, _| {
            let (v, c, r) = ([vr::X], [1u64], [1u64]);
            unsafe {
                abi::fmi3SetShiftFraction::<Toy>(s.instance, v.as_ptr(), 1, c.as_ptr(), r.as_ptr())
            }
        }),
        not("fmi3EvaluateDiscreteStates", |s, _, _| unsafe {
            abi::fmi3EvaluateDiscreteStates::<Toy>(s.instance)
        }),
        not("fmi3EnterContinuousTimeMode", |s, _, _| unsafe {
            abi::fmi3EnterContinuousTimeMode::<Toy>(s.instance)
        }),
        not("fmi3CompletedIntegratorStep", |s, _, _| {
            let (mut a, mut b) = (0u8, 0u8);
            unsafe {
                abi::fmi3CompletedIntegratorStep::<Toy>(s.instance, FMI3_TRUE, &mut a, &mut b)
            }
        }),
        not("fmi3SetTime", |s, _, _| unsafe {
            abi::fmi3SetTime::<Toy>(s.instance, 0.5)
        }),
        not("fmi3SetContinuousStates", |s, _, _| {
            let x = [0.0];
            unsafe { abi::fmi3SetContinuousStates::<Toy>(s.instance, x.as_ptr(), 1) }
        }),
        not("fmi3GetContinuousStateDerivatives", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetContinuousStateDerivatives::<Toy>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetEventIndicators", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetEventIndicators::<Toy>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetContinuousStates", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetContinuousStates::<Toy>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetNominalsOfContinuousStates", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetNominalsOfContinuousStates::<Toy>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetNumberOfEventIndicators", |s, _, _| {
            let mut n = 0usize;
            unsafe { abi::fmi3GetNumberOfEventIndicators::<Toy>(s.instance, &mut n) }
        }),
        not("fmi3GetNumberOfContinuousStates", |s, _, _| {
            let mut n = 0usize;
            unsafe { abi::fmi3GetNumberOfContinuousStates::<Toy>(s.instance, &mut n) }
        }),
        not("fmi3GetOutputDerivatives", |s, _, _| {
            let (v, o, mut x) = ([vr::X], [1i32], [0.0]);
            unsafe {
                abi::fmi3GetOutputDerivatives::<Toy>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    o.as_ptr(),
                    x.as_mut_ptr(),
                    1,
                )
            }
        }),
        not("fmi3ActivateModelPartition", |s, _, _| unsafe {
            abi::fmi3ActivateModelPartition::<Toy>(s.instance, vr::X, 0.0)
        }),
    ]
}
