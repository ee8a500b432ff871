//! Every fmi3 function that takes an instance, as one call with valid arguments on an
//! instance of a [`TableModel`] (the toy, MotionCueing), and what the FMI 3.0.2 standard says
//! about it in each state (the table and its sources: tests/fmi3_state_table.rs). Shared by
//! the state-table test, which runs each call in every state, and the bad-arguments test,
//! which runs each on a NULL instance.
#![allow(dead_code)]

use std::ptr;

use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;

use pneumatic_platform::fmi::shapes::fmi3_variables;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::CueingFmu;

use super::fmi3_states::*;
use super::fmi3_support::toy::{vr, Toy};
use super::fmi3_support::{fmi3_bool, Session};

pub const H: f64 = 0.01;

/// The variables the rows read and write, each model's own, so that the one table runs on
/// the toy and on the packaged models alike. A type the model has no variable of (or none
/// settable in every state of [`SET`]) is `None`: its row passes an empty list (nvr = 0),
/// which the table allows or refuses exactly as a list with entries.
pub struct TableVariables {
    /// A Float64 readable wherever fmi3GetFloat64 is allowed.
    pub float64_get: u32,
    /// A Float64 input (or tunable parameter) and a valid value of it: settable in every
    /// state of [`SET`].
    pub float64_set: (u32, f64),
    pub int32_get: Option<u32>,
    /// An Int32 settable in every state of [`SET`] and a valid value of it.
    pub int32_set: Option<(u32, i32)>,
    /// An Enumeration (read through fmi3GetInt64).
    pub int64_get: Option<u32>,
    pub boolean_get: Option<u32>,
    /// A Boolean settable in every state of [`SET`] and a valid value of it.
    pub boolean_set: Option<(u32, bool)>,
}

/// A model the table runs on.
pub trait TableModel: FmuModel {
    fn table_variables() -> TableVariables;
}

/// The FMI 3 value reference of `M`'s variable `name` (an FMI 3 name: `q`, `roll_ref`, …).
pub fn fmi3_vr<M: FmuModel>(name: &str) -> u32 {
    fmi3_variables(M::variables())
        .expect("FMI 3 variables")
        .into_iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no {name}", M::MODEL_IDENTIFIER))
        .first as u32
}

impl TableModel for Toy {
    fn table_variables() -> TableVariables {
        TableVariables {
            float64_get: vr::X,
            float64_set: (vr::U, 1.0),
            int32_get: Some(vr::STEPS),
            int32_set: Some((vr::INCREMENT, 2)),
            int64_get: Some(vr::MODE),
            boolean_get: Some(vr::ENABLED),
            boolean_set: Some((vr::ENABLED, true)),
        }
    }
}

/// MotionCueing: its Int32 (`algorithm`) and Boolean (`preview`) are fixed parameters, not
/// settable in Event or Step Mode, so those set rows pass empty lists; it has no
/// Enumeration.
impl TableModel for CueingFmu {
    fn table_variables() -> TableVariables {
        TableVariables {
            float64_get: fmi3_vr::<Self>("pitch_ref"),
            float64_set: (fmi3_vr::<Self>("f_x"), 3.0),
            int32_get: Some(fmi3_vr::<Self>("algorithm")),
            int32_set: None,
            int64_get: None,
            boolean_get: Some(fmi3_vr::<Self>("preview")),
            boolean_set: None,
        }
    }
}

pub fn enter_event_mode<M: FmuModel>(s: &Session<M>) -> Fmi3Status {
    unsafe { abi::fmi3EnterEventMode::<M>(s.instance) }
}

pub fn enter_step_mode<M: FmuModel>(s: &Session<M>) -> Fmi3Status {
    unsafe { abi::fmi3EnterStepMode::<M>(s.instance) }
}

/// Valid serialized bytes of a state of `M`.
pub fn valid_bytes<M: FmuModel>() -> Vec<u8> {
    let s = Session::<M>::started(0.0);
    let state = s.get_state();
    s.serialize(state)
}

/// The serialized form of the instance's current state (`None` in Fatal, where nothing but
/// freeing is allowed).
pub fn snapshot<M: FmuModel>(s: &Session<M>, state: Reach) -> Option<Vec<u8>> {
    (state != Fatal).then(|| {
        let mut current = s.get_state();
        let bytes = s.serialize(current);
        assert_eq!(s.free_state(&mut current), Fmi3Status::Ok);
        s.log.clear();
        bytes
    })
}

pub type Call<M> = fn(&Session<M>, Fmi3FmuState, &[u8]) -> Fmi3Status;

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

pub struct Row<M: FmuModel> {
    pub function: &'static str,
    pub call: Call<M>,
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

pub fn row<M: FmuModel>(function: &'static str, call: Call<M>, expect: Expect) -> Row<M> {
    Row {
        function,
        call,
        expect,
    }
}

/// fmi3Get/Set{VariableType} with an empty list, for the types the rows use no variable of.
macro_rules! empty_get {
    ($name:literal, $f:ident, $t:ty, $zero:expr) => {
        row(
            $name,
            |s, _, _| {
                let mut value: [$t; 1] = [$zero];
                unsafe { abi::$f::<M>(s.instance, ptr::null(), 0, value.as_mut_ptr(), 0) }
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
                unsafe { abi::$f::<M>(s.instance, ptr::null(), 0, value.as_ptr(), 0) }
            },
            ok_in(SET),
        )
    };
}

pub fn table<M: TableModel>() -> Vec<Row<M>> {
    use Fmi3Status as S;
    let mut rows = vec![
        row(
            "fmi3SetDebugLogging",
            |s, _, _| unsafe {
                abi::fmi3SetDebugLogging::<M>(s.instance, FMI3_FALSE, 0, ptr::null())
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
                    abi::fmi3UpdateDiscreteStates::<M>(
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
            |s, _, _| s.get_f64(&[M::table_variables().float64_get], 1).0,
            ok_in(GET),
        ),
        row(
            "fmi3GetInt32",
            |s, _, _| {
                let vrs = Vec::from_iter(M::table_variables().int32_get);
                s.get_i32(&vrs, vrs.len()).0
            },
            ok_in(GET),
        ),
        // An Enumeration is read and written through the Int64 functions.
        row(
            "fmi3GetInt64",
            |s, _, _| {
                let vrs = Vec::from_iter(M::table_variables().int64_get);
                s.get_i64(&vrs, vrs.len()).0
            },
            ok_in(GET),
        ),
        row(
            "fmi3GetBoolean",
            |s, _, _| {
                let vrs = Vec::from_iter(M::table_variables().boolean_get);
                s.get_bool(&vrs, vrs.len()).0
            },
            ok_in(GET),
        ),
        row(
            "fmi3SetFloat64",
            |s, _, _| {
                let (vr, value) = M::table_variables().float64_set;
                s.set_f64(&[vr], &[value])
            },
            ok_in(SET),
        ),
        row(
            "fmi3SetInt32",
            |s, _, _| {
                let (vrs, values): (Vec<u32>, Vec<i32>) =
                    M::table_variables().int32_set.into_iter().unzip();
                s.set_i32(&vrs, &values)
            },
            ok_in(SET),
        ),
        row(
            "fmi3SetBoolean",
            |s, _, _| {
                let (vrs, values): (Vec<u32>, Vec<Fmi3Boolean>) = M::table_variables()
                    .boolean_set
                    .into_iter()
                    .map(|(vr, value)| (vr, fmi3_bool(value)))
                    .unzip();
                s.set_bool(&vrs, &values)
            },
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
                    abi::fmi3GetBinary::<M>(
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
                    abi::fmi3SetBinary::<M>(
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
                let (v, mut values) = ([M::table_variables().float64_get], [FMI3_FALSE; 1]);
                unsafe { abi::fmi3GetClock::<M>(s.instance, v.as_ptr(), 1, values.as_mut_ptr()) }
            },
            Expect::NotProvided,
        ),
        row(
            "fmi3SetClock",
            |s, _, _| {
                let (v, values) = ([M::table_variables().float64_get], [FMI3_TRUE; 1]);
                unsafe { abi::fmi3SetClock::<M>(s.instance, v.as_ptr(), 1, values.as_ptr()) }
            },
            Expect::NotProvided,
        ),
        row(
            "fmi3GetFMUState",
            |s, _, _| {
                let mut state = ptr::null_mut();
                let status = unsafe { abi::fmi3GetFMUState::<M>(s.instance, &mut state) };
                if !state.is_null() {
                    unsafe { abi::fmi3FreeFMUState::<M>(s.instance, &mut state) };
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
                unsafe { abi::fmi3SerializedFMUStateSize::<M>(s.instance, saved, &mut size) }
            },
            ok_in(SETABLE),
        ),
        row(
            "fmi3SerializeFMUState",
            |s, saved, _| {
                let mut bytes = vec![0u8; 1 << 16];
                unsafe {
                    abi::fmi3SerializeFMUState::<M>(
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
                    abi::fmi3DeserializeFMUState::<M>(
                        s.instance,
                        bytes.as_ptr(),
                        bytes.len(),
                        &mut state,
                    )
                };
                if !state.is_null() {
                    unsafe { abi::fmi3FreeFMUState::<M>(s.instance, &mut state) };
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
pub fn not_provided_rows<M: TableModel>() -> Vec<Row<M>> {
    let not = |function, call: Call<M>| row(function, call, Expect::NotProvided);
    vec![
        not("fmi3GetNumberOfVariableDependencies", |s, _, _| {
            let mut n = 0usize;
            unsafe {
                abi::fmi3GetNumberOfVariableDependencies::<M>(
                    s.instance,
                    M::table_variables().float64_get,
                    &mut n,
                )
            }
        }),
        not("fmi3GetVariableDependencies", |s, _, _| {
            let (mut a, mut b, mut c, mut d) = ([0usize; 1], [0u32; 1], [0usize; 1], [0i32; 1]);
            unsafe {
                abi::fmi3GetVariableDependencies::<M>(
                    s.instance,
                    M::table_variables().float64_get,
                    a.as_mut_ptr(),
                    b.as_mut_ptr(),
                    c.as_mut_ptr(),
                    d.as_mut_ptr().cast(),
                    0,
                )
            }
        }),
        not("fmi3GetDirectionalDerivative", |s, _, _| {
            let (u, k, seed, mut out) = (
                [M::table_variables().float64_get],
                [M::table_variables().float64_set.0],
                [1.0],
                [0.0],
            );
            unsafe {
                abi::fmi3GetDirectionalDerivative::<M>(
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
            let (u, k, seed, mut out) = (
                [M::table_variables().float64_get],
                [M::table_variables().float64_set.0],
                [1.0],
                [0.0],
            );
            unsafe {
                abi::fmi3GetAdjointDerivative::<M>(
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
            abi::fmi3EnterConfigurationMode::<M>(s.instance)
        }),
        not("fmi3ExitConfigurationMode", |s, _, _| unsafe {
            abi::fmi3ExitConfigurationMode::<M>(s.instance)
        }),
        not("fmi3GetIntervalDecimal", |s, _, _| {
            let (v, mut i, mut q) = ([M::table_variables().float64_get], [0.0], [0i32]);
            unsafe {
                abi::fmi3GetIntervalDecimal::<M>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    i.as_mut_ptr(),
                    q.as_mut_ptr().cast(),
                )
            }
        }),
        not("fmi3GetIntervalFraction", |s, _, _| {
            let (v, mut c, mut r, mut q) =
                ([M::table_variables().float64_get], [0u64], [0u64], [0i32]);
            unsafe {
                abi::fmi3GetIntervalFraction::<M>(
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
            let (v, mut i) = ([M::table_variables().float64_get], [0.0]);
            unsafe { abi::fmi3GetShiftDecimal::<M>(s.instance, v.as_ptr(), 1, i.as_mut_ptr()) }
        }),
        not("fmi3GetShiftFraction", |s, _, _| {
            let (v, mut c, mut r) = ([M::table_variables().float64_get], [0u64], [0u64]);
            unsafe {
                abi::fmi3GetShiftFraction::<M>(
                    s.instance,
                    v.as_ptr(),
                    1,
                    c.as_mut_ptr(),
                    r.as_mut_ptr(),
                )
            }
        }),
        not("fmi3SetIntervalDecimal", |s, _, _| {
            let (v, i) = ([M::table_variables().float64_get], [1.0]);
            unsafe { abi::fmi3SetIntervalDecimal::<M>(s.instance, v.as_ptr(), 1, i.as_ptr()) }
        }),
        not("fmi3SetIntervalFraction", |s, _, _| {
            let (v, c, r) = ([M::table_variables().float64_get], [1u64], [1u64]);
            unsafe {
                abi::fmi3SetIntervalFraction::<M>(s.instance, v.as_ptr(), 1, c.as_ptr(), r.as_ptr())
            }
        }),
        not("fmi3SetShiftDecimal", |s, _, _| {
            let (v, i) = ([M::table_variables().float64_get], [1.0]);
            unsafe { abi::fmi3SetShiftDecimal::<M>(s.instance, v.as_ptr(), 1, i.as_ptr()) }
        }),
        not("fmi3SetShiftFraction", |s, _, _| {
            let (v, c, r) = ([M::table_variables().float64_get], [1u64], [1u64]);
            unsafe {
                abi::fmi3SetShiftFraction::<M>(s.instance, v.as_ptr(), 1, c.as_ptr(), r.as_ptr())
            }
        }),
        not("fmi3EvaluateDiscreteStates", |s, _, _| unsafe {
            abi::fmi3EvaluateDiscreteStates::<M>(s.instance)
        }),
        not("fmi3EnterContinuousTimeMode", |s, _, _| unsafe {
            abi::fmi3EnterContinuousTimeMode::<M>(s.instance)
        }),
        not("fmi3CompletedIntegratorStep", |s, _, _| {
            let (mut a, mut b) = (0u8, 0u8);
            unsafe { abi::fmi3CompletedIntegratorStep::<M>(s.instance, FMI3_TRUE, &mut a, &mut b) }
        }),
        not("fmi3SetTime", |s, _, _| unsafe {
            abi::fmi3SetTime::<M>(s.instance, 0.5)
        }),
        not("fmi3SetContinuousStates", |s, _, _| {
            let x = [0.0];
            unsafe { abi::fmi3SetContinuousStates::<M>(s.instance, x.as_ptr(), 1) }
        }),
        not("fmi3GetContinuousStateDerivatives", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetContinuousStateDerivatives::<M>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetEventIndicators", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetEventIndicators::<M>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetContinuousStates", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetContinuousStates::<M>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetNominalsOfContinuousStates", |s, _, _| {
            let mut x = [0.0];
            unsafe { abi::fmi3GetNominalsOfContinuousStates::<M>(s.instance, x.as_mut_ptr(), 1) }
        }),
        not("fmi3GetNumberOfEventIndicators", |s, _, _| {
            let mut n = 0usize;
            unsafe { abi::fmi3GetNumberOfEventIndicators::<M>(s.instance, &mut n) }
        }),
        not("fmi3GetNumberOfContinuousStates", |s, _, _| {
            let mut n = 0usize;
            unsafe { abi::fmi3GetNumberOfContinuousStates::<M>(s.instance, &mut n) }
        }),
        not("fmi3GetOutputDerivatives", |s, _, _| {
            let (v, o, mut x) = ([M::table_variables().float64_get], [1i32], [0.0]);
            unsafe {
                abi::fmi3GetOutputDerivatives::<M>(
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
            abi::fmi3ActivateModelPartition::<M>(s.instance, M::table_variables().float64_get, 0.0)
        }),
    ]
}
