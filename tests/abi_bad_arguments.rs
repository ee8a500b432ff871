//! Bad arguments to every entry point of the four packaged FMUs (the plant, the controller,
//! the MotionSystem that closes both inside one FMU, and MotionCueing), through their C ABI: NULL
//! pointers, empty and impossible lengths, unknown value references, NaN and infinities on
//! every Real input and parameter, nonsense step sizes, bad instantiation arguments, foreign
//! FMU states and damaged serialized states.
//!
//! Two property checks go beyond refusals: serialized states altered with the checksum
//! recomputed (every 8-byte window of the payload, nine special values) are refused or run
//! without fmi2Fatal, a hang or a non-finite reading; and extreme but finite values on every
//! Real parameter and input never make any Real variable read NaN or infinity.
//!
//! Each bad call must give fmi2Error (or the status the FMUs document for it) with a log line
//! that starts with the function's name and names the argument or variable, and must leave
//! the instance exactly in its last good state. That is checked the hard way: the closed loop
//! of both FMUs (mode 2, the sine run) is co-simulated for 400 steps with the bad call made in
//! the middle of step 200, and every row of outputs must equal an undisturbed run's bit for
//! bit. For the MotionSystem the same references drive the one FMU (at h = T_inner its rows
//! are the two-FMU loop's, which is checked too), the bad call made with the references of
//! step 200 set.
//! MotionCueing is driven by a vehicle profile ([`fmi_host::vehicle_cues`], from 12.5 s, where
//! its workspace guard is at work), the bad call made with the cues of step 200 set; its
//! undisturbed run is the in-process washout's, and invalid parameters are refused at
//! fmi2ExitInitializationMode naming the parameter.
//!
//! What the FMUs cannot detect is not tested, since it is undefined behaviour of the master:
//! an array shorter than its length argument says (beyond what the first unknown value
//! reference stops), a freed or foreign component pointer, a string without its NUL.

#[path = "support/fmi_host.rs"]
mod fmi_host;

use std::ffi::{c_char, c_int, c_uint, CString};
use std::ptr;
use std::sync::mpsc;
use std::time::Duration;

use fmi_host::{
    capturing_callbacks, status_name, value_references, CoSimulation, Component, CueingRow,
    CueingRun, FmuState, InitPhase, Instance, Library, LogSink, Row, Side, Stage, Status,
    SystemRun, DISCARD, DO_STEP_STATUS, ERROR, FATAL, LAST_SUCCESSFUL_TIME, OK, PENDING_STATUS,
    TERMINATED, WARNING,
};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::fmi::fmi2::model_description::model_guid;
use pneumatic_platform::fmi::{fnv1a64, Causality, FmuModel, Variability, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

const H: f64 = 0.001;
const STEPS: usize = 400;
/// The step in whose middle the bad call is made.
const MIDDLE: usize = 200;
/// The controller mode of the runs: the paper's cascade.
const MODE: c_int = 2;

fn reference(step: usize) -> [f64; 3] {
    Run::Sine.reference(step as f64 * H).to_array()
}

/// Where in the vehicle profile ([`fmi_host::vehicle_cues`]) the MotionCueing runs start: the
/// workspace guard scales the references back from the first step to step 218 (with the
/// default gains), so the bad calls of step [`MIDDLE`] meet the guard at work and the run
/// crosses its release.
const CUEING_PROFILE_START: f64 = 19.0;

// ----- the disturbed closed loop ---------------------------------------------------------

/// The four libraries and the undisturbed runs to compare with: the two-FMU loop, the
/// MotionSystem FMU driven by the same references, and MotionCueing driven by a vehicle
/// profile.
struct Harness {
    plant: Library,
    controller: Library,
    system: Library,
    cueing: Library,
    undisturbed: Vec<Row>,
    undisturbed_system: Vec<Row>,
    undisturbed_cueing: Vec<CueingRow>,
    /// MotionCueing's `algorithm` in every cueing run (1 the washout, the default; 2
    /// predictive cueing).
    cueing_algorithm: c_int,
}

/// The harness of the defaults, then one whose MotionCueing runs predictive cueing
/// (`algorithm` = 2): the guarantees hold with either algorithm.
fn harnesses() -> [Harness; 2] {
    [Harness::new(), Harness::with_cueing_algorithm(2)]
}

/// Every side of the first harness, and the sides the later ones change (MotionCueing's).
fn each_side(harnesses: &[Harness]) -> Vec<(&Harness, Side)> {
    harnesses
        .iter()
        .flat_map(|h| h.sides().into_iter().map(move |side| (h, side)))
        .collect()
}

impl Harness {
    fn new() -> Harness {
        Harness::with_cueing_algorithm(1)
    }

    fn with_cueing_algorithm(cueing_algorithm: c_int) -> Harness {
        let mut harness = Harness {
            plant: Library::plant(),
            controller: Library::controller(),
            system: Library::motion_system(),
            cueing: Library::motion_cueing(),
            undisturbed: Vec::new(),
            undisturbed_system: Vec::new(),
            undisturbed_cueing: Vec::new(),
            cueing_algorithm,
        };
        harness.undisturbed = harness.run("undisturbed", |_, _, _| {}, |_, _| {});
        harness.undisturbed_system = harness.run_system("undisturbed", |_, _| {}, |_| {});
        harness.undisturbed_cueing = harness.run_cueing("undisturbed", |_, _| {}, |_| {});
        harness
    }

    /// The sides this harness is for: all with the defaults, MotionCueing alone else.
    fn sides(&self) -> Vec<Side> {
        match self.cueing_algorithm {
            1 => all_sides().to_vec(),
            _ => vec![Side::Cueing],
        }
    }

    fn library(&self, side: Side) -> &Library {
        match side {
            Side::Plant => &self.plant,
            Side::Controller => &self.controller,
            Side::System => &self.system,
            Side::Cueing => &self.cueing,
        }
    }

    fn undisturbed(&self, side: Side) -> &[Row] {
        match side {
            Side::Plant | Side::Controller => &self.undisturbed,
            Side::System => &self.undisturbed_system,
            Side::Cueing => panic!("MotionCueing rows are compared by assert_undisturbed_cueing"),
        }
    }

    fn run(
        &self,
        name: &str,
        setup: impl FnMut(Side, &Instance, InitPhase),
        mut disturb: impl FnMut(&CoSimulation, Stage),
    ) -> Vec<Row> {
        let mut sim = CoSimulation::with_setup(&self.plant, &self.controller, MODE, name, setup);
        (0..STEPS)
            .map(|k| {
                if k == MIDDLE {
                    sim.step_with(reference(k), &mut disturb)
                } else {
                    sim.step(reference(k))
                }
            })
            .collect()
    }

    /// The MotionSystem FMU over the same references, `disturb` called in the middle of
    /// step [`MIDDLE`] with the references set.
    fn run_system(
        &self,
        name: &str,
        setup: impl FnMut(&Instance, InitPhase),
        mut disturb: impl FnMut(&SystemRun),
    ) -> Vec<Row> {
        let mut run = SystemRun::with_setup(&self.system, MODE, name, setup);
        (0..STEPS)
            .map(|k| {
                if k == MIDDLE {
                    run.step_with(reference(k), &mut disturb)
                } else {
                    run.step(reference(k))
                }
            })
            .collect()
    }

    /// MotionCueing over the vehicle profile from [`CUEING_PROFILE_START`], `disturb` called
    /// in the middle of step [`MIDDLE`] with the cues set.
    fn run_cueing(
        &self,
        name: &str,
        mut setup: impl FnMut(&Instance, InitPhase),
        mut disturb: impl FnMut(&CueingRun),
    ) -> Vec<CueingRow> {
        let algorithm = value_references::<CueingFmu>(&["algorithm"]);
        let mut run = CueingRun::with_setup(&self.cueing, name, |instance, phase| {
            if phase == InitPhase::InitializationMode && self.cueing_algorithm != 1 {
                assert_eq!(
                    instance.set_integer(&algorithm, &[self.cueing_algorithm]),
                    OK
                );
                instance.take_log();
            }
            setup(instance, phase);
        });
        run.profile_start = CUEING_PROFILE_START;
        (0..STEPS)
            .map(|k| {
                if k == MIDDLE {
                    run.step_with(&mut disturb)
                } else {
                    run.step()
                }
            })
            .collect()
    }

    fn assert_undisturbed(&self, case: &str, side: Side, rows: &[Row]) {
        let undisturbed = self.undisturbed(side);
        assert_same_rows(case, rows, undisturbed);
    }

    fn assert_undisturbed_cueing(&self, case: &str, rows: &[CueingRow]) {
        assert_same_rows(case, rows, &self.undisturbed_cueing);
    }

    /// `bad` made on `side`'s instance in the middle of step [`MIDDLE`], just before that
    /// instance's fmi2DoStep; the run must not notice. `bad` is also given an initialized
    /// instance of another FMU: the other one of the pair, a plant next to the
    /// MotionSystem, a MotionSystem next to MotionCueing.
    fn mid_run(&self, case: &str, side: Side, bad: impl FnOnce(&Instance, &Instance)) {
        let mut bad = Some(bad);
        if side == Side::Cueing {
            let other = Instance::initialized::<MotionSystemFmu>(&self.system, "other", |_| {});
            let rows = self.run_cueing(
                case,
                |_, _| {},
                |run| {
                    run.cueing.take_log();
                    if let Some(bad) = bad.take() {
                        bad(&run.cueing, &other);
                    }
                },
            );
            assert!(bad.is_none(), "{case}: never applied");
            self.assert_undisturbed_cueing(case, &rows);
            return;
        }
        let rows = if side == Side::System {
            let other = Instance::initialized::<PlantFmu>(&self.plant, "other", |_| {});
            self.run_system(
                case,
                |_, _| {},
                |run| {
                    run.system.take_log();
                    if let Some(bad) = bad.take() {
                        bad(&run.system, &other);
                    }
                },
            )
        } else {
            let wanted = match side {
                Side::Plant => Stage::PlantInputsSet,
                _ => Stage::ControllerInputsSet,
            };
            self.run(
                case,
                |_, _, _| {},
                |sim, stage| {
                    if stage != wanted {
                        return;
                    }
                    let (instance, other) = match side {
                        Side::Plant => (&sim.plant, &sim.controller),
                        _ => (&sim.controller, &sim.plant),
                    };
                    instance.take_log();
                    if let Some(bad) = bad.take() {
                        bad(instance, other);
                    }
                },
            )
        };
        assert!(bad.is_none(), "{case}: never applied");
        self.assert_undisturbed(case, side, &rows);
    }

    /// `bad` made on `side`'s instance in Instantiated and in initialization mode.
    fn during_setup(&self, case: &str, side: Side, mut bad: impl FnMut(&Instance, InitPhase)) {
        let mut calls = 0;
        let mut apply = |instance: &Instance, phase: InitPhase| {
            instance.take_log();
            bad(instance, phase);
            calls += 1;
        };
        if side == Side::Cueing {
            let rows = self.run_cueing(case, &mut apply, |_| {});
            assert_eq!(calls, 2, "{case}");
            self.assert_undisturbed_cueing(case, &rows);
            return;
        }
        let rows = if side == Side::System {
            self.run_system(case, &mut apply, |_| {})
        } else {
            self.run(
                case,
                |s, instance, phase| {
                    if s == side {
                        apply(instance, phase);
                    }
                },
                |_, _| {},
            )
        };
        assert_eq!(calls, 2, "{case}");
        self.assert_undisturbed(case, side, &rows);
    }
}

/// `rows` equal `undisturbed` bit for bit.
fn assert_same_rows<const N: usize>(case: &str, rows: &[[f64; N]], undisturbed: &[[f64; N]]) {
    assert_eq!(rows.len(), undisturbed.len());
    let differs = rows.iter().zip(undisturbed).position(|(a, b)| {
        a.iter()
            .zip(b.iter())
            .any(|(x, y)| x.to_bits() != y.to_bits())
    });
    if let Some(step) = differs {
        panic!(
            "{case}: the run differs from the undisturbed one from step {step} on: {:?} vs {:?}",
            rows[step], undisturbed[step]
        );
    }
}

/// The call returned fmi2Error and logged an error starting with `function` that contains
/// every one of `names`.
fn assert_refused(instance: &Instance, function: &str, status: Status, names: &[&str]) {
    let log = instance.take_log();
    assert_eq!(
        status,
        ERROR,
        "{function} {names:?} returned {}: {log:?}",
        status_name(status)
    );
    let prefix = format!("{function}: ");
    assert!(
        log.iter()
            .any(|(status, category, message)| *status == ERROR
                && category == "logStatusError"
                && message.starts_with(&prefix)
                && names.iter().all(|n| message.contains(n))),
        "{function}: no error line naming {names:?}: {log:?}"
    );
}

/// The call returned `expected` without any error line.
fn assert_status(instance: &Instance, function: &str, status: Status, expected: Status) {
    let log = instance.take_log();
    assert_eq!(
        status,
        expected,
        "{function}: {} instead of {}: {log:?}",
        status_name(status),
        status_name(expected)
    );
    assert!(log.iter().all(|l| l.0 != ERROR), "{function}: {log:?}");
}

/// The plant and the controller of the two-FMU loop, the MotionSystem FMU and MotionCueing.
fn all_sides() -> [Side; 4] {
    [Side::Plant, Side::Controller, Side::System, Side::Cueing]
}

/// A Real output and a Real input of each side.
fn output_and_input(side: Side) -> (c_uint, c_uint) {
    match side {
        Side::Plant => (
            value_references::<PlantFmu>(&["q[1]"])[0],
            value_references::<PlantFmu>(&["u[1]"])[0],
        ),
        Side::Controller => (
            value_references::<ControllerFmu>(&["u[1]"])[0],
            value_references::<ControllerFmu>(&["roll_ref"])[0],
        ),
        Side::System => (
            value_references::<MotionSystemFmu>(&["q[1]"])[0],
            value_references::<MotionSystemFmu>(&["roll_ref"])[0],
        ),
        Side::Cueing => (
            value_references::<CueingFmu>(&["roll_ref"])[0],
            value_references::<CueingFmu>(&["f_x"])[0],
        ),
    }
}

/// The value reference of `name` in `side`'s model.
fn vr_of(side: Side, name: &str) -> c_uint {
    match side {
        Side::Plant => value_references::<PlantFmu>(&[name])[0],
        Side::Controller => value_references::<ControllerFmu>(&[name])[0],
        Side::System => value_references::<MotionSystemFmu>(&[name])[0],
        Side::Cueing => value_references::<CueingFmu>(&[name])[0],
    }
}

fn guid_of(side: Side) -> String {
    match side {
        Side::Plant => model_guid::<PlantFmu>(),
        Side::Controller => model_guid::<ControllerFmu>(),
        Side::System => model_guid::<MotionSystemFmu>(),
        Side::Cueing => model_guid::<CueingFmu>(),
    }
    .unwrap()
}

/// The FMU of the instance [`Harness::mid_run`] gives next to `side`'s.
fn other_side(side: Side) -> Side {
    match side {
        Side::Plant => Side::Controller,
        Side::Controller | Side::System => Side::Plant,
        Side::Cueing => Side::System,
    }
}

fn model_identifier(side: Side) -> &'static str {
    match side {
        Side::Plant => PlantFmu::MODEL_IDENTIFIER,
        Side::Controller => ControllerFmu::MODEL_IDENTIFIER,
        Side::System => MotionSystemFmu::MODEL_IDENTIFIER,
        Side::Cueing => CueingFmu::MODEL_IDENTIFIER,
    }
}

fn variable_count(side: Side) -> usize {
    match side {
        Side::Plant => PlantFmu::variables().len(),
        Side::Controller => ControllerFmu::variables().len(),
        Side::System => MotionSystemFmu::variables().len(),
        Side::Cueing => CueingFmu::variables().len(),
    }
}

/// Makes each `(function, call)` in turn and runs the check on its status right after it,
/// so that each check sees the log lines of its own call.
macro_rules! each_call {
    (|$function:ident, $status:ident| $check:expr; $(($name:expr, $call:expr)),* $(,)?) => {
        $({
            let $function: &str = $name;
            #[allow(unused_unsafe)]
            let $status: Status = unsafe { $call };
            $check;
        })*
    };
}

// ----- NULL pointers -------------------------------------------------------------------

#[test]
fn null_pointer_arguments_are_refused_by_name() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let (output, input) = output_and_input(side);
        type Case = (
            &'static str,
            &'static str,
            fn(&Instance, c_uint, c_uint) -> Status,
        );
        let cases: &[Case] = &[
            (
                "fmi2SetDebugLogging",
                "argument categories is NULL",
                |i, _, _| unsafe { (i.library.set_debug_logging)(i.component, 1, 1, ptr::null()) },
            ),
            (
                "fmi2SetDebugLogging",
                "argument categories[i] is NULL",
                |i, _, _| unsafe {
                    let names = [c"logEvents".as_ptr(), ptr::null()];
                    (i.library.set_debug_logging)(i.component, 1, 2, names.as_ptr())
                },
            ),
            ("fmi2GetReal", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.get_real)(i.component, ptr::null(), 1, &mut 0.0)
            }),
            ("fmi2GetReal", "argument value is NULL", |i, o, _| unsafe {
                (i.library.get_real)(i.component, &o, 1, ptr::null_mut())
            }),
            ("fmi2GetInteger", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.get_integer)(i.component, ptr::null(), 1, &mut 0)
            }),
            (
                "fmi2GetInteger",
                "argument value is NULL",
                |i, o, _| unsafe { (i.library.get_integer)(i.component, &o, 1, ptr::null_mut()) },
            ),
            ("fmi2GetBoolean", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.get_boolean)(i.component, ptr::null(), 1, &mut 0)
            }),
            (
                "fmi2GetBoolean",
                "argument value is NULL",
                |i, o, _| unsafe { (i.library.get_boolean)(i.component, &o, 1, ptr::null_mut()) },
            ),
            ("fmi2GetString", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.get_string)(i.component, ptr::null(), 1, &mut ptr::null())
            }),
            (
                "fmi2GetString",
                "argument value is NULL",
                |i, o, _| unsafe { (i.library.get_string)(i.component, &o, 1, ptr::null_mut()) },
            ),
            ("fmi2SetReal", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.set_real)(i.component, ptr::null(), 1, &0.0)
            }),
            ("fmi2SetReal", "argument value is NULL", |i, _, u| unsafe {
                (i.library.set_real)(i.component, &u, 1, ptr::null())
            }),
            ("fmi2SetInteger", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.set_integer)(i.component, ptr::null(), 1, &0)
            }),
            (
                "fmi2SetInteger",
                "argument value is NULL",
                |i, _, u| unsafe { (i.library.set_integer)(i.component, &u, 1, ptr::null()) },
            ),
            ("fmi2SetBoolean", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.set_boolean)(i.component, ptr::null(), 1, &1)
            }),
            (
                "fmi2SetBoolean",
                "argument value is NULL",
                |i, _, u| unsafe { (i.library.set_boolean)(i.component, &u, 1, ptr::null()) },
            ),
            ("fmi2SetString", "argument vr is NULL", |i, _, _| unsafe {
                (i.library.set_string)(i.component, ptr::null(), 1, &c"x".as_ptr())
            }),
            (
                "fmi2SetString",
                "argument value is NULL",
                |i, _, u| unsafe { (i.library.set_string)(i.component, &u, 1, ptr::null()) },
            ),
            (
                "fmi2GetFMUstate",
                "argument FMUstate is NULL",
                |i, _, _| unsafe { (i.library.get_fmu_state)(i.component, ptr::null_mut()) },
            ),
            (
                "fmi2SetFMUstate",
                "argument FMUstate is NULL",
                |i, _, _| unsafe { (i.library.set_fmu_state)(i.component, ptr::null_mut()) },
            ),
            (
                "fmi2SerializedFMUstateSize",
                "FMUstate 0x0",
                |i, _, _| unsafe {
                    (i.library.serialized_size)(i.component, ptr::null_mut(), &mut 0)
                },
            ),
            (
                "fmi2SerializedFMUstateSize",
                "argument size is NULL",
                |i, _, _| {
                    let state = i.get_state();
                    let status =
                        unsafe { (i.library.serialized_size)(i.component, state, ptr::null_mut()) };
                    i.free_state(state);
                    status
                },
            ),
            ("fmi2SerializeFMUstate", "FMUstate 0x0", |i, _, _| unsafe {
                let mut bytes = [0u8; 64];
                (i.library.serialize)(i.component, ptr::null_mut(), bytes.as_mut_ptr().cast(), 64)
            }),
            (
                "fmi2SerializeFMUstate",
                "argument serializedState is NULL",
                |i, _, _| {
                    let state = i.get_state();
                    let status =
                        unsafe { (i.library.serialize)(i.component, state, ptr::null_mut(), 4096) };
                    i.free_state(state);
                    status
                },
            ),
            (
                "fmi2DeSerializeFMUstate",
                "argument serializedState is NULL",
                |i, _, _| unsafe {
                    (i.library.deserialize)(i.component, ptr::null(), 4096, &mut ptr::null_mut())
                },
            ),
            (
                "fmi2DeSerializeFMUstate",
                "argument FMUstate is NULL",
                |i, _, _| {
                    let state = i.get_state();
                    let bytes = i.serialize(state);
                    i.free_state(state);
                    unsafe {
                        (i.library.deserialize)(
                            i.component,
                            bytes.as_ptr().cast(),
                            bytes.len(),
                            ptr::null_mut(),
                        )
                    }
                },
            ),
            // Not provided: refused before any argument is looked at.
            (
                "fmi2GetDirectionalDerivative",
                "providesDirectionalDerivative",
                |i, _, _| unsafe {
                    (i.library.get_directional_derivative)(
                        i.component,
                        ptr::null(),
                        3,
                        ptr::null(),
                        3,
                        ptr::null(),
                        ptr::null_mut(),
                    )
                },
            ),
            (
                "fmi2SetRealInputDerivatives",
                "canInterpolateInputs",
                |i, _, _| unsafe {
                    (i.library.set_real_input_derivatives)(
                        i.component,
                        ptr::null(),
                        3,
                        ptr::null(),
                        ptr::null(),
                    )
                },
            ),
            (
                "fmi2GetRealOutputDerivatives",
                "maxOutputDerivativeOrder",
                |i, _, _| unsafe {
                    (i.library.get_real_output_derivatives)(
                        i.component,
                        ptr::null(),
                        3,
                        ptr::null(),
                        ptr::null_mut(),
                    )
                },
            ),
            (
                "fmi2GetStatus",
                "argument value is NULL",
                |i, _, _| unsafe {
                    (i.library.get_status)(i.component, DO_STEP_STATUS, ptr::null_mut())
                },
            ),
            (
                "fmi2GetRealStatus",
                "argument value is NULL",
                |i, _, _| unsafe {
                    (i.library.get_real_status)(i.component, LAST_SUCCESSFUL_TIME, ptr::null_mut())
                },
            ),
            (
                "fmi2GetIntegerStatus",
                "argument value is NULL",
                |i, _, _| unsafe {
                    (i.library.get_integer_status)(i.component, DO_STEP_STATUS, ptr::null_mut())
                },
            ),
            (
                "fmi2GetBooleanStatus",
                "argument value is NULL",
                |i, _, _| unsafe {
                    (i.library.get_boolean_status)(i.component, TERMINATED, ptr::null_mut())
                },
            ),
            (
                "fmi2GetStringStatus",
                "argument value is NULL",
                |i, _, _| unsafe {
                    (i.library.get_string_status)(i.component, PENDING_STATUS, ptr::null_mut())
                },
            ),
        ];
        for &(function, named, call) in cases {
            h.mid_run(&format!("{side:?} {function} {named}"), side, |i, _| {
                let status = call(i, output, input);
                assert_refused(i, function, status, &[named]);
            });
        }
        // fmi2FreeFMUstate documents NULL (and a pointer to NULL) as a no-op.
        h.mid_run(&format!("{side:?} fmi2FreeFMUstate NULL"), side, |i, _| {
            let status = unsafe { (i.library.free_fmu_state)(i.component, ptr::null_mut()) };
            assert_status(i, "fmi2FreeFMUstate", status, OK);
            let status = unsafe { (i.library.free_fmu_state)(i.component, &mut ptr::null_mut()) };
            assert_status(i, "fmi2FreeFMUstate", status, OK);
        });
    }
}

/// Every function that takes a component, called with `c`; FreeInstance last.
fn call_every_function(library: &Library, c: Component) -> Vec<(&'static str, Status)> {
    let vr = 0;
    let mut real = 0.0;
    let mut int = 0;
    let mut string: *const c_char = ptr::null();
    let mut state: FmuState = ptr::null_mut();
    let mut bytes = [0u8; 64];
    let name = c"logEvents".as_ptr();
    unsafe {
        let l = library;
        let statuses = vec![
            ("fmi2SetDebugLogging", (l.set_debug_logging)(c, 1, 1, &name)),
            (
                "fmi2SetupExperiment",
                (l.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                "fmi2EnterInitializationMode",
                (l.enter_initialization_mode)(c),
            ),
            (
                "fmi2ExitInitializationMode",
                (l.exit_initialization_mode)(c),
            ),
            ("fmi2Terminate", (l.terminate)(c)),
            ("fmi2Reset", (l.reset)(c)),
            ("fmi2GetReal", (l.get_real)(c, &vr, 1, &mut real)),
            ("fmi2GetInteger", (l.get_integer)(c, &vr, 1, &mut int)),
            ("fmi2GetBoolean", (l.get_boolean)(c, &vr, 1, &mut int)),
            ("fmi2GetString", (l.get_string)(c, &vr, 1, &mut string)),
            ("fmi2SetReal", (l.set_real)(c, &vr, 1, &real)),
            ("fmi2SetInteger", (l.set_integer)(c, &vr, 1, &int)),
            ("fmi2SetBoolean", (l.set_boolean)(c, &vr, 1, &int)),
            ("fmi2SetString", (l.set_string)(c, &vr, 1, &name)),
            ("fmi2GetFMUstate", (l.get_fmu_state)(c, &mut state)),
            ("fmi2SetFMUstate", (l.set_fmu_state)(c, state)),
            ("fmi2FreeFMUstate", (l.free_fmu_state)(c, &mut state)),
            (
                "fmi2SerializedFMUstateSize",
                (l.serialized_size)(c, state, &mut 0),
            ),
            (
                "fmi2SerializeFMUstate",
                (l.serialize)(c, state, bytes.as_mut_ptr().cast(), 64),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (l.deserialize)(c, bytes.as_ptr().cast(), 64, &mut state),
            ),
            (
                "fmi2GetDirectionalDerivative",
                (l.get_directional_derivative)(c, &vr, 1, &vr, 1, &real, &mut real),
            ),
            (
                "fmi2SetRealInputDerivatives",
                (l.set_real_input_derivatives)(c, &vr, 1, &int, &real),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                (l.get_real_output_derivatives)(c, &vr, 1, &int, &mut real),
            ),
            ("fmi2DoStep", (l.do_step)(c, 0.0, H, 1)),
            ("fmi2CancelStep", (l.cancel_step)(c)),
            ("fmi2GetStatus", (l.get_status)(c, DO_STEP_STATUS, &mut int)),
            (
                "fmi2GetRealStatus",
                (l.get_real_status)(c, LAST_SUCCESSFUL_TIME, &mut real),
            ),
            (
                "fmi2GetIntegerStatus",
                (l.get_integer_status)(c, DO_STEP_STATUS, &mut int),
            ),
            (
                "fmi2GetBooleanStatus",
                (l.get_boolean_status)(c, TERMINATED, &mut int),
            ),
            (
                "fmi2GetStringStatus",
                (l.get_string_status)(c, PENDING_STATUS, &mut string),
            ),
        ];
        (l.free_instance)(c);
        assert!(state.is_null(), "no FMU state was handed out");
        statuses
    }
}

#[test]
fn a_null_foreign_or_bogus_component_is_refused_by_every_function() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(
            &format!("{side:?} bad components"),
            side,
            |instance, other_instance| {
                let library = instance.library;
                // Zeroed memory, aligned and readable: no instance's magic number.
                let zeroes = vec![0u64; 64];
                let components: [(&str, Component); 3] = [
                    ("NULL", ptr::null_mut()),
                    ("the other FMU's instance", other_instance.component),
                    ("zeroed memory", zeroes.as_ptr() as Component),
                ];
                for (what, c) in components {
                    for (function, status) in call_every_function(library, c) {
                        assert_eq!(status, ERROR, "{side:?} {function} on {what}");
                    }
                }
                // Neither the instance nor the other one heard of it.
                assert!(instance.take_log().is_empty());
                assert!(other_instance.take_log().is_empty());
            },
        );
    }
}

// ----- array lengths -------------------------------------------------------------------

#[test]
fn zero_length_arrays_may_be_null() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(&format!("{side:?} nvr = 0"), side, |i, _| {
            let c = i.component;
            let l = i.library;
            each_call!(|function, status| assert_status(i, function, status, OK);
                    ("fmi2GetReal", (l.get_real)(c, ptr::null(), 0, ptr::null_mut())),
                    ("fmi2GetInteger", (l.get_integer)(c, ptr::null(), 0, ptr::null_mut())),
                    ("fmi2GetBoolean", (l.get_boolean)(c, ptr::null(), 0, ptr::null_mut())),
                    ("fmi2GetString", (l.get_string)(c, ptr::null(), 0, ptr::null_mut())),
                    ("fmi2SetReal", (l.set_real)(c, ptr::null(), 0, ptr::null())),
                    ("fmi2SetInteger", (l.set_integer)(c, ptr::null(), 0, ptr::null())),
                    ("fmi2SetBoolean", (l.set_boolean)(c, ptr::null(), 0, ptr::null())),
                    ("fmi2SetString", (l.set_string)(c, ptr::null(), 0, ptr::null())),
                    // loggingOn = false with no categories: every debug category off, as
                    // they already are.
                    ("fmi2SetDebugLogging", (l.set_debug_logging)(c, 0, 0, ptr::null())),
            );
        });
    }
}

#[test]
fn lengths_no_array_can_have_are_refused_before_any_element_is_read() {
    let h = Harness::new();
    // More u32 value references than fit in the address space; more f64 values than fit.
    let too_many_vrs = isize::MAX as usize / 4 + 1;
    let too_many_reals = isize::MAX as usize / 8 + 1;
    for side in all_sides() {
        let (output, input) = output_and_input(side);
        h.mid_run(&format!("{side:?} huge nvr"), side, |i, _| {
            let c = i.component;
            let l = i.library;
            for n in [usize::MAX, too_many_vrs] {
                let mut value = [0.0f64; 1];
                let mut int = [0; 1];
                each_call!(|function, status| assert_refused(i, function, status, &["argument vr cannot hold"]);
                        ("fmi2GetReal", (l.get_real)(c, &output, n, value.as_mut_ptr())),
                        ("fmi2GetInteger", (l.get_integer)(c, &output, n, int.as_mut_ptr())),
                        ("fmi2GetBoolean", (l.get_boolean)(c, &output, n, int.as_mut_ptr())),
                        ("fmi2SetReal", (l.set_real)(c, &input, n, value.as_ptr())),
                        ("fmi2SetInteger", (l.set_integer)(c, &input, n, int.as_ptr())),
                        ("fmi2SetBoolean", (l.set_boolean)(c, &input, n, int.as_ptr())),
                );
                let names = [c"logEvents".as_ptr()];
                let status = unsafe { (l.set_debug_logging)(c, 1, n, names.as_ptr()) };
                assert_refused(i, "fmi2SetDebugLogging", status, &["argument categories"]);
            }
            // The value references fit, the Reals do not: refused before vr is read.
            let mut value = [0.0f64; 1];
            let status = unsafe { (l.get_real)(c, &output, too_many_reals, value.as_mut_ptr()) };
            assert_refused(i, "fmi2GetReal", status, &["argument value cannot hold"]);
            let status = unsafe { (l.set_real)(c, &input, too_many_reals, value.as_ptr()) };
            assert_refused(i, "fmi2SetReal", status, &["argument value cannot hold"]);
            // A garbage count just below the limit whose first name is already unknown:
            // refused at that name (this once aborted the process in a failed allocation).
            let names = [c"bogus".as_ptr()];
            let status = unsafe { (l.set_debug_logging)(c, 1, too_many_reals - 1, names.as_ptr()) };
            assert_refused(i, "fmi2SetDebugLogging", status, &["unknown log category \"bogus\""]);
        });
    }
}

#[test]
fn more_value_references_than_variables() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let (output, input) = output_and_input(side);
        let n = 3 * variable_count(side);
        // Repeated value references are legal: every element is served.
        h.mid_run(&format!("{side:?} repeated vrs"), side, |i, _| {
            let vrs = vec![output; n];
            let mut values = vec![f64::NAN; n];
            assert_status(i, "fmi2GetReal", i.get_real(&vrs, &mut values), OK);
            let mut one = [f64::NAN];
            assert_eq!(i.get_real(&[output], &mut one), OK);
            assert!(values.iter().all(|v| v.to_bits() == one[0].to_bits()));
            // Setting the input to its current value n times changes nothing.
            let mut current = [f64::NAN];
            assert_eq!(i.get_real(&[input], &mut current), OK);
            let status = i.set_real(&vec![input; n], &vec![current[0]; n]);
            assert_status(i, "fmi2SetReal", status, OK);
        });
        // One unknown reference at the end: refused, nothing read into or written.
        h.mid_run(
            &format!("{side:?} long arrays, last vr unknown"),
            side,
            |i, _| {
                let unknown = variable_count(side) as c_uint;
                let mut vrs = vec![output; n];
                vrs[n - 1] = unknown;
                let mut values = vec![-7.0; n];
                let status = i.get_real(&vrs, &mut values);
                assert_refused(
                    i,
                    "fmi2GetReal",
                    status,
                    &[&format!("value reference {unknown}")],
                );
                assert!(
                    values.iter().all(|&v| v == -7.0),
                    "written before the refusal"
                );
                vrs.fill(input);
                vrs[n - 1] = unknown;
                let status = i.set_real(&vrs, &vec![0.123; n]);
                assert_refused(
                    i,
                    "fmi2SetReal",
                    status,
                    &[&format!("value reference {unknown}")],
                );
            },
        );
        // A huge count whose array ends in an unknown reference: the count is only known to
        // be wrong once that element is read, and nothing past it is.
        h.mid_run(&format!("{side:?} huge nvr, short array"), side, |i, _| {
            let huge = isize::MAX as usize / 8;
            let unknown = u32::MAX;
            let vrs = [output, unknown];
            let mut values = [-7.0f64; 2];
            let status = unsafe {
                (i.library.get_real)(i.component, vrs.as_ptr(), huge, values.as_mut_ptr())
            };
            assert_refused(
                i,
                "fmi2GetReal",
                status,
                &[&format!("value reference {unknown}")],
            );
            assert_eq!(values, [-7.0; 2]);
            let vrs = [input, unknown];
            let values = [0.5f64; 2];
            let status =
                unsafe { (i.library.set_real)(i.component, vrs.as_ptr(), huge, values.as_ptr()) };
            assert_refused(
                i,
                "fmi2SetReal",
                status,
                &[&format!("value reference {unknown}")],
            );
        });
    }
}

#[test]
fn misaligned_arrays_are_refused() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let (output, _) = output_and_input(side);
        h.mid_run(&format!("{side:?} misaligned"), side, |i, _| {
            // 8-byte aligned, so one byte further is aligned for neither u32 nor f64.
            let mut raw = [0u64; 8];
            let odd = unsafe { raw.as_mut_ptr().cast::<u8>().add(1) };
            let status = unsafe { (i.library.get_real)(i.component, odd.cast(), 1, &mut 0.0) };
            assert_refused(i, "fmi2GetReal", status, &["argument vr is not aligned"]);
            let status = unsafe { (i.library.get_real)(i.component, &output, 1, odd.cast()) };
            assert_refused(i, "fmi2GetReal", status, &["argument value is not aligned"]);
        });
    }
}

// ----- value references and values -----------------------------------------------------

#[test]
fn unknown_and_wrongly_typed_value_references_are_refused_by_number_and_name() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let (output, input) = output_and_input(side);
        let count = variable_count(side) as c_uint;
        h.mid_run(&format!("{side:?} unknown vrs"), side, |i, _| {
            for unknown in [count, count + 1, 1 << 20, u32::MAX] {
                let number = format!("value reference {unknown}");
                let mut real = 0.0;
                let mut int = 0;
                let mut string: *const c_char = ptr::null();
                let l = i.library;
                let c = i.component;
                each_call!(|function, status| assert_refused(i, function, status, &[&number]);
                        ("fmi2GetReal", (l.get_real)(c, &unknown, 1, &mut real)),
                        ("fmi2GetInteger", (l.get_integer)(c, &unknown, 1, &mut int)),
                        ("fmi2GetBoolean", (l.get_boolean)(c, &unknown, 1, &mut int)),
                        ("fmi2GetString", (l.get_string)(c, &unknown, 1, &mut string)),
                        ("fmi2SetReal", (l.set_real)(c, &unknown, 1, &real)),
                        ("fmi2SetInteger", (l.set_integer)(c, &unknown, 1, &int)),
                        ("fmi2SetBoolean", (l.set_boolean)(c, &unknown, 1, &int)),
                        ("fmi2SetString", (l.set_string)(c, &unknown, 1, &c"x".as_ptr())),
                );
            }
            // A Real read or written as another type.
            let mut int = 0;
            let status = unsafe { (i.library.get_integer)(i.component, &output, 1, &mut int) };
            assert_refused(i, "fmi2GetInteger", status, &["is a Real, not an Integer"]);
            let status = unsafe { (i.library.set_boolean)(i.component, &input, 1, &1) };
            assert_refused(i, "fmi2SetBoolean", status, &["is a Real, not a Boolean"]);
            let status =
                unsafe { (i.library.set_string)(i.component, &input, 1, &c"0.1".as_ptr()) };
            assert_refused(i, "fmi2SetString", status, &["is a Real, not a String"]);
            // An output cannot be set.
            let status = i.set_real(&[output], &[0.0]);
            assert_refused(i, "fmi2SetReal", status, &["the model computes it"]);
            // The MotionSystem's mode is an Integer: not read or written as a Real.
            if side == Side::System {
                let mode = vr_of(side, "mode");
                let named = ["variable mode ", "is an Integer, not a Real"];
                let status = i.set_real(&[mode], &[2.0]);
                assert_refused(i, "fmi2SetReal", status, &named);
                let mut real = [0.0];
                let status = i.get_real(&[mode], &mut real);
                assert_refused(i, "fmi2GetReal", status, &named);
            }
        });
    }
}

/// `(vr, name, causality, variability)` of every Real input and Real parameter of `M`.
fn settable_reals<M: FmuModel>() -> Vec<(c_uint, &'static str, Causality, Variability)> {
    M::variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.kind, VariableKind::Real { .. }))
        .filter(|(_, v)| matches!(v.causality, Causality::Input | Causality::Parameter))
        .map(|(vr, v)| (vr as c_uint, v.name, v.causality, v.variability))
        .collect()
}

fn settable_reals_of(side: Side) -> Vec<(c_uint, &'static str, Causality, Variability)> {
    match side {
        Side::Plant => settable_reals::<PlantFmu>(),
        Side::Controller => settable_reals::<ControllerFmu>(),
        Side::System => settable_reals::<MotionSystemFmu>(),
        Side::Cueing => settable_reals::<CueingFmu>(),
    }
}

/// Whether `value` lies inside the `[min, max]` variable `vr` of `M` declares (FMI 2.0
/// bounds are inclusive): outside it the FMI layer refuses fmi2SetReal before the model
/// sees the value.
fn within_declared<M: FmuModel>(vr: c_uint, value: f64) -> bool {
    match M::variables()[vr as usize].kind {
        VariableKind::Real { min, max, .. } => {
            min.is_none_or(|m| value >= m) && max.is_none_or(|m| value <= m)
        }
        _ => true,
    }
}

const NOT_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// Sets `value` on `vr` and checks the refusal names the variable and that the variable kept
/// its value, bit for bit.
fn refuse_value(i: &Instance, vr: c_uint, name: &str, value: f64, why: &str) {
    let mut before = [f64::NAN];
    let readable = i.get_real(&[vr], &mut before) == OK;
    i.take_log();
    let status = i.set_real(&[vr], &[value]);
    assert_refused(
        i,
        "fmi2SetReal",
        status,
        &[&format!("variable {name} "), why],
    );
    if readable {
        let mut after = [f64::NAN];
        assert_eq!(i.get_real(&[vr], &mut after), OK);
        assert_eq!(after[0].to_bits(), before[0].to_bits(), "{name} changed");
    }
}

#[test]
fn nan_and_infinities_are_refused_on_every_real_input_and_parameter() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let variables = settable_reals_of(side);
        assert!(variables.len() > 10, "{side:?}: {}", variables.len());
        // Before and during initialization every one of them can be set, so each refusal
        // is the value's.
        h.during_setup(
            &format!("{side:?} non-finite before initialization"),
            side,
            |i, _| {
                for &(vr, name, _, _) in &variables {
                    for value in NOT_FINITE {
                        refuse_value(i, vr, name, value, "not a finite number");
                    }
                }
            },
        );
        // Between steps: inputs and tunable parameters refuse the value; fixed parameters
        // refuse any value.
        h.mid_run(
            &format!("{side:?} non-finite between steps"),
            side,
            |i, _| {
                for &(vr, name, causality, variability) in &variables {
                    let why =
                        if causality == Causality::Input || variability == Variability::Tunable {
                            "not a finite number"
                        } else {
                            "cannot be set in state StepComplete"
                        };
                    for value in NOT_FINITE {
                        refuse_value(i, vr, name, value, why);
                    }
                }
            },
        );
        // All or nothing: a good value next to a bad one is not written either.
        let (_, input) = output_and_input(side);
        let &(_, first_name, _, _) = variables.iter().find(|v| v.0 == input).unwrap();
        h.mid_run(
            &format!("{side:?} one bad value among good ones"),
            side,
            |i, _| {
                let mut before = [f64::NAN];
                assert_eq!(i.get_real(&[input], &mut before), OK);
                let bad = variables
                    .iter()
                    .find(|v| v.2 == Causality::Input && v.0 != input)
                    .unwrap();
                let status = i.set_real(&[input, bad.0], &[before[0] + 1.0, f64::NAN]);
                assert_refused(i, "fmi2SetReal", status, &[bad.1]);
                let mut after = [f64::NAN];
                assert_eq!(i.get_real(&[input], &mut after), OK);
                assert_eq!(
                    after[0].to_bits(),
                    before[0].to_bits(),
                    "{first_name} was written"
                );
            },
        );
    }
}

#[test]
fn invalid_tunable_values_are_refused_and_the_previous_ones_kept() {
    let h = Harness::new();
    let cases: [(Side, &str, f64); 8] = [
        (Side::Plant, "sigma_q", -1.0),
        (Side::Plant, "sigma_roll", -1e-9),
        (Side::Controller, "K_I[1]", -1.0),
        (Side::Controller, "K_I[3]", -1e-300),
        // The MotionSystem's tunables of either part.
        (Side::System, "sigma_q", -1.0),
        (Side::System, "sigma_roll", -1e-9),
        (Side::System, "K_I[1]", -1.0),
        (Side::System, "K_I[3]", -1e-300),
    ];
    for (side, name, value) in cases {
        let vr = vr_of(side, name);
        h.mid_run(&format!("{side:?} {name} = {value}"), side, |i, _| {
            let mut before = [f64::NAN];
            assert_eq!(i.get_real(&[vr], &mut before), OK);
            // Refused against the declared min (0) by the FMI layer, or by the model's own
            // check of tunables ("rejected, the previous ones are kept"): named either way.
            let status = i.set_real(&[vr], &[value]);
            assert_refused(i, "fmi2SetReal", status, &[name]);
            let mut after = [f64::NAN];
            assert_eq!(i.get_real(&[vr], &mut after), OK);
            assert_eq!(after[0].to_bits(), before[0].to_bits());
        });
    }
    // The MotionSystem checks its plant's tunables before its controller's: a good plant
    // value set with a bad controller value is not kept either.
    let vrs = [
        vr_of(Side::System, "sigma_q"),
        vr_of(Side::System, "K_I[2]"),
    ];
    h.mid_run("System sigma_q good, K_I[2] bad", Side::System, |i, _| {
        let mut before = [f64::NAN; 2];
        assert_eq!(i.get_real(&vrs, &mut before), OK);
        let status = i.set_real(&vrs, &[2.0 * before[0] + 1e-4, -1.0]);
        assert_refused(i, "fmi2SetReal", status, &["K_I[2]"]);
        let mut after = [f64::NAN; 2];
        assert_eq!(i.get_real(&vrs, &mut after), OK);
        assert_eq!(after.map(f64::to_bits), before.map(f64::to_bits));
    });
}

#[test]
fn integer_values_outside_their_range_are_refused() {
    let h = Harness::new();
    // The controller's mode is an Enumeration, the MotionSystem's an Integer.
    for side in [Side::Controller, Side::System] {
        let mode = vr_of(side, "mode");
        h.during_setup(
            &format!("{side:?} mode outside [1, 3]"),
            side,
            |i, phase| {
                for value in [0, 4, -1, i32::MIN, i32::MAX] {
                    let status = i.set_integer(&[mode], &[value]);
                    assert_refused(
                        i,
                        "fmi2SetInteger",
                        status,
                        &[
                            "variable mode ",
                            if value < 1 {
                                "below min = 1"
                            } else {
                                "above max = 3"
                            },
                        ],
                    );
                }
                if phase == InitPhase::InitializationMode {
                    let mut mode_now = [0];
                    assert_eq!(i.get_integer(&[mode], &mut mode_now), OK);
                    assert_eq!(mode_now, [MODE], "the refused values changed the mode");
                }
            },
        );
        // After initialization the mode is fixed: refused whatever the value.
        h.mid_run(
            &format!("{side:?} mode after initialization"),
            side,
            |i, _| {
                for value in [1, 2, 3, 0, 4] {
                    let status = i.set_integer(&[mode], &[value]);
                    assert_refused(
                        i,
                        "fmi2SetInteger",
                        status,
                        &["variable mode ", "cannot be set in state StepComplete"],
                    );
                }
            },
        );
    }
    for side in [Side::Plant, Side::System] {
        let seed = vr_of(side, "noise_seed");
        h.mid_run(
            &format!("{side:?} noise_seed after initialization"),
            side,
            |i, _| {
                let status = i.set_integer(&[seed], &[1]);
                assert_refused(
                    i,
                    "fmi2SetInteger",
                    status,
                    &[
                        "variable noise_seed ",
                        "cannot be set in state StepComplete",
                    ],
                );
            },
        );
    }
}

/// Every Real variable of `M` readable now is finite (an error reading them is fine).
fn assert_readable_reals_finite<M: FmuModel>(i: &Instance, context: &str) {
    let vrs: Vec<c_uint> = (0..M::variables().len() as c_uint)
        .filter(|&vr| matches!(M::variables()[vr as usize].kind, VariableKind::Real { .. }))
        .collect();
    let mut values = vec![0.0; vrs.len()];
    if i.get_real(&vrs, &mut values) == OK {
        for (vr, value) in vrs.iter().zip(&values) {
            let name = M::variables()[*vr as usize].name;
            assert!(value.is_finite(), "{context}: {name} reads {value}");
        }
    }
    i.take_log();
}

/// Huge and tiny, but finite, values on one Real parameter or input at a time: whatever
/// initialization and stepping then say, no Real variable ever reads NaN or infinity.
/// `integers` (name, value) are set first in initialization mode (the cueing's `algorithm`).
fn extreme_finite_values<M: FmuModel>(library: &Library, integers: &[(&str, c_int)]) {
    let extremes = [f64::MAX, -f64::MAX, 1e300, -1e300, 1e-300, -1e-300, 1e12];
    for (vr, name, _, _) in settable_reals::<M>() {
        for value in extremes {
            let context = format!("{} {name} = {value}", M::MODEL_IDENTIFIER);
            let i = Instance::new::<M>(library, "extreme");
            unsafe {
                assert_eq!(
                    (library.setup_experiment)(i.component, 0, 0.0, 0.0, 0, 0.0),
                    OK
                );
                assert_eq!((library.enter_initialization_mode)(i.component), OK);
            }
            for &(integer, set) in integers {
                let vr = value_references::<M>(&[integer]);
                assert_eq!(i.set_integer(&vr, &[set]), OK, "{context}: {integer}");
            }
            if !within_declared::<M>(vr, value) {
                // Refused against the declared range, naming the variable; nothing changed.
                let status = i.set_real(&[vr], &[value]);
                assert_refused(&i, "fmi2SetReal", status, &[&format!("variable {name} ")]);
                continue;
            }
            assert_eq!(i.set_real(&[vr], &[value]), OK, "{context}");
            assert_readable_reals_finite::<M>(&i, &context);
            let status = unsafe { (library.exit_initialization_mode)(i.component) };
            assert!(
                status == OK || status == ERROR,
                "{context}: {}",
                status_name(status)
            );
            assert_readable_reals_finite::<M>(&i, &context);
            if status == OK {
                for k in 0..20 {
                    let status = i.do_step(k as f64 * 0.003, 0.003);
                    assert!(status != FATAL, "{context}: fmi2Fatal");
                    assert_readable_reals_finite::<M>(&i, &format!("{context}, step {k}"));
                    if status != OK && status != WARNING {
                        break;
                    }
                }
            }
        }
    }
}

#[test]
fn extreme_finite_parameters_never_make_a_variable_read_nan_or_infinity() {
    extreme_finite_values::<PlantFmu>(&Library::plant(), &[]);
    extreme_finite_values::<ControllerFmu>(&Library::controller(), &[]);
    extreme_finite_values::<MotionSystemFmu>(&Library::motion_system(), &[]);
}

// ----- steps -----------------------------------------------------------------------------

#[test]
fn nonsense_step_sizes_and_communication_points_are_refused() {
    let harnesses = harnesses();
    let h = &harnesses[0];
    let t = MIDDLE as f64 * H;
    for (h, side) in each_side(&harnesses) {
        for step in [0.0, -0.0, -H, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            h.mid_run(&format!("{side:?} h = {step}"), side, |i, _| {
                let status = i.do_step(t, step);
                assert_refused(i, "fmi2DoStep", status, &["communicationStepSize"]);
            });
        }
        for point in [t + 0.5, t - H, t + 2.0 * H, 0.0, f64::NAN, f64::INFINITY] {
            h.mid_run(&format!("{side:?} t = {point}"), side, |i, _| {
                let status = i.do_step(point, H);
                assert_refused(i, "fmi2DoStep", status, &["currentCommunicationPoint"]);
            });
        }
    }
    // The controller, and the MotionSystem with it, refuse steps that need more than 1e7
    // samples (T_inner = 1 ms); so does MotionCueing (T_cueing = 1 ms).
    for side in [Side::Controller, Side::System, Side::Cueing] {
        for step in [1e9, 1.0001e4, f64::MAX] {
            h.mid_run(&format!("{side:?} h = {step}"), side, |i, _| {
                let status = i.do_step(t, step);
                assert_refused(i, "fmi2DoStep", status, &["communicationStepSize refused"]);
            });
        }
    }
    // Predictive cueing re-plans every 10 ms: it refuses steps of more than 1e5 samples
    // (100 s at T_cueing = 1 ms), and takes a step of 1 s (100 re-plans).
    let predictive = &harnesses[1];
    for step in [100.0 + 10.0 * H, 1e4] {
        predictive.mid_run(&format!("predictive h = {step}"), Side::Cueing, |i, _| {
            let status = i.do_step(t, step);
            assert_refused(
                i,
                "fmi2DoStep",
                status,
                &["communicationStepSize refused", "predictive cueing", "1e5"],
            );
        });
    }
    let mut run = CueingRun::with_algorithm(&predictive.cueing, "predictive long step", 2);
    run.step_size = 1.0;
    run.step();
}

#[test]
fn the_plant_computes_huge_steps_and_ends_cleanly() {
    let h = Harness::new();
    let t = MIDDLE as f64 * H;
    let outputs = value_references::<PlantFmu>(&fmi_host::PLANT_OUTPUTS);
    for step in [1e3, 1e9, 1e300, f64::MAX] {
        h.mid_run(&format!("plant h = {step}"), Side::Plant, |i, _| {
            let saved = i.get_state();
            let status = i.do_step(t, step);
            let log = i.take_log();
            assert!(
                status == OK || status == DISCARD,
                "h = {step}: {} {log:?}",
                status_name(status)
            );
            let time = i.last_successful_time().expect("fmi2LastSuccessfulTime");
            let mut y = [f64::NAN; 9];
            assert_eq!(i.get_real(&outputs, &mut y), OK);
            assert!(y.iter().all(|v| v.is_finite()), "h = {step}: {y:?}");
            if status == OK {
                assert_eq!(time, t + step);
                // Strokes within the end stops (plus sensor noise).
                assert!(y[..3].iter().all(|q| (-0.01..=0.51).contains(q)), "{y:?}");
            } else {
                assert_eq!(time, t, "a discarded step keeps the time");
            }
            // The run then goes on from the state before the huge step.
            assert_eq!(i.set_state(saved), OK);
            i.free_state(saved);
        });
    }
}

#[test]
fn steps_past_the_stop_time_and_bad_experiments_are_refused() {
    for (library, side) in [
        (Library::plant(), Side::Plant),
        (Library::controller(), Side::Controller),
        (Library::motion_system(), Side::System),
        (Library::motion_cueing(), Side::Cueing),
    ] {
        let instance = match side {
            Side::Plant => Instance::new::<PlantFmu>(&library, "stop"),
            Side::Controller => Instance::new::<ControllerFmu>(&library, "stop"),
            Side::System => Instance::new::<MotionSystemFmu>(&library, "stop"),
            Side::Cueing => Instance::new::<CueingFmu>(&library, "stop"),
        };
        let c = instance.component;
        let l = &library;
        // (toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime), the named value.
        type Experiment = (c_int, f64, f64, c_int, f64);
        let bad: [(Experiment, &str); 5] = [
            ((0, 0.0, f64::NAN, 0, 0.0), "startTime = NaN"),
            ((0, 0.0, f64::INFINITY, 0, 0.0), "startTime = inf"),
            ((0, 0.0, 1.0, 1, 0.5), "stopTime = 0.5"),
            ((0, 0.0, 0.0, 1, f64::NAN), "stopTime = NaN"),
            ((0, 0.0, 0.0, 1, f64::INFINITY), "stopTime = inf"),
        ];
        for ((tol_defined, tol, start, stop_defined, stop), named) in bad {
            let status =
                unsafe { (l.setup_experiment)(c, tol_defined, tol, start, stop_defined, stop) };
            assert_refused(&instance, "fmi2SetupExperiment", status, &[named]);
        }
        // The tolerance is not used, whatever it is.
        let status = unsafe { (l.setup_experiment)(c, 1, f64::NAN, 0.0, 1, 0.1) };
        assert_status(&instance, "fmi2SetupExperiment", status, OK);
        unsafe {
            assert_eq!((l.enter_initialization_mode)(c), OK);
            assert_eq!((l.exit_initialization_mode)(c), OK);
        }
        for k in 0..100 {
            assert_eq!(instance.do_step(k as f64 * H, H), OK, "step {k}");
        }
        let status = instance.do_step(100.0 * H, H);
        assert_refused(&instance, "fmi2DoStep", status, &["stopTime 0.1"]);
        let time = instance
            .last_successful_time()
            .expect("fmi2LastSuccessfulTime");
        assert!((time - 0.1).abs() < 1e-15, "{time}");
        // A step ending within rounding of the stop time is accepted.
        assert_status(&instance, "fmi2DoStep", instance.do_step(time, 1e-12), OK);
        assert_eq!(unsafe { (l.terminate)(c) }, OK);
    }
}

#[test]
fn status_kinds_of_another_type_or_none_are_refused() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(&format!("{side:?} status kinds"), side, |i, _| {
            let l = i.library;
            let c = i.component;
            let mut int = 0;
            let mut real = 0.0;
            let mut string: *const c_char = ptr::null();
            for kind in [-1, 4, 99, c_int::MIN] {
                each_call!(|function, status| assert_refused(i, function, status, &[&format!("{kind} is not an fmi2StatusKind")]);
                        ("fmi2GetStatus", (l.get_status)(c, kind, &mut int)),
                        ("fmi2GetRealStatus", (l.get_real_status)(c, kind, &mut real)),
                        ("fmi2GetIntegerStatus", (l.get_integer_status)(c, kind, &mut int)),
                        ("fmi2GetBooleanStatus", (l.get_boolean_status)(c, kind, &mut int)),
                        ("fmi2GetStringStatus", (l.get_string_status)(c, kind, &mut string)),
                );
            }
            each_call!(|function, status| assert_refused(i, function, status, &["is not of type"]);
                    ("fmi2GetStatus", (l.get_status)(c, LAST_SUCCESSFUL_TIME, &mut int)),
                    ("fmi2GetRealStatus", (l.get_real_status)(c, TERMINATED, &mut real)),
                    ("fmi2GetBooleanStatus", (l.get_boolean_status)(c, PENDING_STATUS, &mut int)),
            );
        });
    }
}

#[test]
fn unknown_log_categories_are_refused_and_change_nothing() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(&format!("{side:?} log categories"), side, |i, _| {
            // One known name before the unknown one: still nothing is switched on.
            let status = i.set_debug_logging(true, &["logCalls", "logEverything"]);
            assert_refused(i, "fmi2SetDebugLogging", status, &["\"logEverything\""]);
            let status = i.set_debug_logging(true, &[""]);
            assert_refused(
                i,
                "fmi2SetDebugLogging",
                status,
                &["unknown log category \"\""],
            );
            // logCalls is still off: an allowed call logs nothing.
            assert_eq!(i.get_real(&[], &mut []), OK);
            assert!(i.take_log().is_empty());
        });
    }
}

// ----- instantiation ---------------------------------------------------------------------

/// fmi2Instantiate with the given arguments and a capturing logger (unless `callbacks` is
/// false); frees what it creates.
struct Attempt<'a> {
    library: &'a Library,
    name: Option<&'a str>,
    fmu_type: c_int,
    guid: Option<&'a str>,
    resources: Option<&'a str>,
    callbacks: bool,
    logger: bool,
}

impl Attempt<'_> {
    /// The component (non-NULL or NULL) and the log lines, and for a created instance
    /// whether it co-simulates like a regular one.
    fn run(&self, check: impl FnOnce(Component)) -> (bool, Vec<(Status, String, String)>) {
        let sink = LogSink::default();
        let mut callbacks = capturing_callbacks(&sink);
        if !self.logger {
            callbacks.logger = None;
        }
        let name = self.name.map(|n| CString::new(n).unwrap());
        let guid = self.guid.map(|g| CString::new(g).unwrap());
        let resources = self.resources.map(|r| CString::new(r).unwrap());
        let pointer = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        let c = unsafe {
            (self.library.instantiate)(
                pointer(&name),
                self.fmu_type,
                pointer(&guid),
                pointer(&resources),
                if self.callbacks {
                    &callbacks
                } else {
                    ptr::null()
                },
                1,
                0,
            )
        };
        let created = !c.is_null();
        if created {
            check(c);
            unsafe { (self.library.free_instance)(c) };
        }
        let lines = sink.lines.lock().unwrap().clone();
        (created, lines)
    }
}

/// A created instance works: it initializes and steps with fmi2OK.
fn works(library: &Library, c: Component) {
    unsafe {
        assert_eq!((library.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((library.enter_initialization_mode)(c), OK);
        assert_eq!((library.exit_initialization_mode)(c), OK);
        for k in 0..10 {
            assert_eq!((library.do_step)(c, k as f64 * H, H, 1), OK);
        }
    }
}

#[test]
fn bad_instantiation_arguments() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        let library = h.library(side);
        let guid = guid_of(side);
        let other_guid = guid_of(other_side(side));
        let good = Attempt {
            library,
            name: Some("attempt"),
            fmu_type: 1,
            guid: Some(&guid),
            resources: Some("file:///tmp/"),
            callbacks: true,
            logger: true,
        };
        // Refused: NULL, with the reason logged.
        let refusals: [(Attempt, &str); 7] = [
            (
                Attempt { name: None, ..good },
                "instanceName is NULL or empty",
            ),
            (
                Attempt {
                    name: Some(""),
                    ..good
                },
                "instanceName is NULL or empty",
            ),
            (Attempt { guid: None, ..good }, "fmuGUID is NULL"),
            (
                Attempt {
                    guid: Some("{00000000-0000-0000-0000-000000000000}"),
                    ..good
                },
                "wrong GUID",
            ),
            (
                Attempt {
                    guid: Some(&other_guid),
                    ..good
                },
                "wrong GUID",
            ),
            (
                Attempt {
                    fmu_type: 0,
                    ..good
                },
                "Model Exchange",
            ),
            (
                Attempt {
                    fmu_type: 7,
                    ..good
                },
                "fmuType = 7",
            ),
        ];
        // Accepted with a warning: the FMUs need no resources.
        let warned: [(Attempt, &str); 5] = [
            (
                Attempt {
                    resources: None,
                    ..good
                },
                "resource location",
            ),
            (
                Attempt {
                    resources: Some("garbage \u{1} not a URI"),
                    ..good
                },
                "fmi2Instantiate",
            ),
            (
                Attempt {
                    resources: Some("http://example.com/r/"),
                    ..good
                },
                "fmi2Instantiate",
            ),
            (
                Attempt {
                    resources: Some("file://remote-host/r/"),
                    ..good
                },
                "remote-host",
            ),
            (
                Attempt {
                    resources: Some("file:///tmp/%zz"),
                    ..good
                },
                "fmi2Instantiate",
            ),
        ];
        h.mid_run(&format!("{side:?} instantiation"), side, |_, _| {
            for (attempt, named) in &refusals {
                let (created, log) = attempt.run(|_| {});
                assert!(!created, "{side:?} {named}: an instance was created");
                assert!(
                    log.iter().any(|l| l.0 == ERROR
                        && l.2.starts_with("fmi2Instantiate: ")
                        && l.2.contains(named)),
                    "{side:?} {named}: {log:?}"
                );
            }
            let (created, log) = good.run(|c| works(library, c));
            assert!(created && log.is_empty(), "{log:?}");
            // The wrong-GUID message names the expected one.
            let (_, log) = refusals[3].0.run(|_| {});
            assert!(log.iter().any(|l| l.2.contains(guid.as_str())), "{log:?}");
            for (attempt, named) in &warned {
                let (created, log) = attempt.run(|c| works(library, c));
                assert!(created, "{side:?} {named}: {log:?}");
                assert!(
                    log.iter().any(|l| l.0 == WARNING
                        && l.2.starts_with("fmi2Instantiate: ")
                        && l.2.contains(named)),
                    "{side:?} {named}: {log:?}"
                );
                assert!(log.iter().all(|l| l.0 != ERROR), "{log:?}");
            }
            // No callbacks at all, or no logger: the instance works and never logs.
            for attempt in [
                Attempt {
                    callbacks: false,
                    ..good
                },
                Attempt {
                    logger: false,
                    ..good
                },
                Attempt {
                    callbacks: false,
                    name: None,
                    ..good
                },
            ] {
                let expect_created = attempt.name.is_some();
                let (created, log) = attempt.run(|c| works(library, c));
                assert_eq!(created, expect_created);
                assert!(log.is_empty(), "{log:?}");
            }
        });
    }
}

// ----- FMU states ------------------------------------------------------------------------

#[test]
fn foreign_and_freed_fmu_states_are_refused() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(
            &format!("{side:?} foreign states"),
            side,
            |i, other_model| {
                // A second instance of the same model, and a state of it.
                let twin = match side {
                    Side::Plant => Instance::initialized::<PlantFmu>(i.library, "twin", |_| {}),
                    Side::Controller => {
                        Instance::initialized::<ControllerFmu>(i.library, "twin", |_| {})
                    }
                    Side::System => {
                        Instance::initialized::<MotionSystemFmu>(i.library, "twin", |_| {})
                    }
                    Side::Cueing => Instance::initialized::<CueingFmu>(i.library, "twin", |_| {}),
                };
                let twin_state = twin.get_state();
                let other_model_state = other_model.get_state();
                let freed = i.get_state();
                i.free_state(freed);
                let mut local = 0u64;
                let bogus = &mut local as *mut u64 as FmuState;
                for (what, state) in [
                    ("another instance's", twin_state),
                    ("the other FMU's", other_model_state),
                    ("a freed", freed),
                    ("a bogus", bogus),
                ] {
                    let named = "was not created by this instance";
                    let status = i.set_state(state);
                    assert_refused(i, "fmi2SetFMUstate", status, &[named]);
                    let mut slot = state;
                    let status = unsafe { (i.library.free_fmu_state)(i.component, &mut slot) };
                    assert_refused(i, "fmi2FreeFMUstate", status, &[named]);
                    assert_eq!(slot, state, "{what}: the slot was cleared");
                    let status = unsafe { (i.library.serialized_size)(i.component, state, &mut 0) };
                    assert_refused(i, "fmi2SerializedFMUstateSize", status, &[named]);
                    let mut bytes = vec![0u8; 1 << 16];
                    let status = unsafe {
                        (i.library.serialize)(
                            i.component,
                            state,
                            bytes.as_mut_ptr().cast(),
                            bytes.len(),
                        )
                    };
                    assert_refused(i, "fmi2SerializeFMUstate", status, &[named]);
                    let mut slot = state;
                    let status = unsafe { (i.library.get_fmu_state)(i.component, &mut slot) };
                    assert_refused(i, "fmi2GetFMUstate", status, &[named]);
                    let valid = twin.serialize(twin_state);
                    let mut slot = state;
                    let status = unsafe {
                        (i.library.deserialize)(
                            i.component,
                            valid.as_ptr().cast(),
                            valid.len(),
                            &mut slot,
                        )
                    };
                    assert_refused(i, "fmi2DeSerializeFMUstate", status, &[named]);
                    assert_eq!(slot, state, "{what}");
                }
                // The foreign states still work for their owners.
                assert_eq!(twin.set_state(twin_state), OK);
                twin.free_state(twin_state);
                assert_eq!(other_model.set_state(other_model_state), OK);
                other_model.free_state(other_model_state);
                assert!(other_model.take_log().is_empty());
            },
        );
    }
}

/// The serialized current state of `i`, and the state itself.
fn current_bytes(i: &Instance) -> (FmuState, Vec<u8>) {
    let state = i.get_state();
    (state, i.serialize(state))
}

#[test]
fn too_small_serialization_buffers_are_refused_untouched() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        h.mid_run(&format!("{side:?} small buffer"), side, |i, _| {
            let (state, bytes) = current_bytes(i);
            for size in [0, 1, bytes.len() / 2, bytes.len() - 1] {
                let mut buffer = vec![0xA5u8; size];
                let status = unsafe {
                    (i.library.serialize)(i.component, state, buffer.as_mut_ptr().cast(), size)
                };
                assert_refused(i, "fmi2SerializeFMUstate", status, &["the buffer holds"]);
                assert!(buffer.iter().all(|&b| b == 0xA5), "written to");
            }
            i.free_state(state);
        });
    }
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Deserializing `bytes` into a new state and into `slot` is refused naming `why`, and
/// leaves `slot` as it was.
fn refuse_bytes(i: &Instance, bytes: &[u8], slot: FmuState, why: &[&str]) {
    let mut fresh: FmuState = ptr::null_mut();
    let status = unsafe {
        (i.library.deserialize)(i.component, bytes.as_ptr().cast(), bytes.len(), &mut fresh)
    };
    assert_refused(i, "fmi2DeSerializeFMUstate", status, why);
    assert!(fresh.is_null(), "a state was handed out");
    let mut into = slot;
    let status = unsafe {
        (i.library.deserialize)(i.component, bytes.as_ptr().cast(), bytes.len(), &mut into)
    };
    assert_refused(i, "fmi2DeSerializeFMUstate", status, why);
    assert_eq!(into, slot);
}

#[test]
fn damaged_serialized_states_are_refused_and_leave_the_target_state_alone() {
    let harnesses = harnesses();
    for (h, side) in each_side(&harnesses) {
        // Truncated at every length, every single bit flipped, random bytes, trailing bytes.
        h.mid_run(&format!("{side:?} damaged bytes"), side, |i, _| {
            let (slot, bytes) = current_bytes(i);
            for length in 0..bytes.len() {
                refuse_bytes(i, &bytes[..length], slot, &["truncated"]);
            }
            for bit in 0..8 * bytes.len() {
                let mut flipped = bytes.clone();
                flipped[bit / 8] ^= 1 << (bit % 8);
                refuse_bytes(i, &flipped, slot, &["serialized"]);
            }
            let mut rng = Rng(bytes.len() as u64);
            for _ in 0..500 {
                let random: Vec<u8> = (0..rng.below(2 * bytes.len()))
                    .map(|_| rng.next() as u8)
                    .collect();
                refuse_bytes(i, &random, slot, &[]);
                // The right header over random content: caught by the checksum.
                let mut forged = bytes.clone();
                for b in &mut forged[40..] {
                    *b = rng.next() as u8;
                }
                refuse_bytes(i, &forged, slot, &[]);
            }
            let mut trailing = bytes.clone();
            trailing.extend_from_slice(&[0, 0, 1, 0]);
            refuse_bytes(i, &trailing, slot, &["1 unexpected non-zero bytes"]);
            // Trailing zeros are accepted (some masters pass a C string's buffer).
            let mut zeros = bytes.clone();
            zeros.extend_from_slice(&[0; 3]);
            let mut into = slot;
            let status = unsafe {
                (i.library.deserialize)(i.component, zeros.as_ptr().cast(), zeros.len(), &mut into)
            };
            assert_status(i, "fmi2DeSerializeFMUstate", status, OK);
            assert_eq!(into, slot, "deserialized into the given state");
            // The slot still holds the current state: restoring it changes nothing.
            assert_eq!(i.set_state(slot), OK);
            i.free_state(slot);
        });
        // The other model's bytes.
        h.mid_run(
            &format!("{side:?} the other model's bytes"),
            side,
            |i, other| {
                let (other_state, other_bytes) = current_bytes(other);
                other.free_state(other_state);
                let other_name = model_identifier(other_side(side));
                let (slot, _) = current_bytes(i);
                refuse_bytes(i, &other_bytes, slot, &["another model", other_name]);
                assert_eq!(i.set_state(slot), OK);
                i.free_state(slot);
            },
        );
    }
}

/// Header length of a serialized state: magic, versions, identifier, payload length.
fn payload_range(bytes: &[u8]) -> std::ops::Range<usize> {
    let identifier_len = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    let header = 12 + identifier_len + 8;
    header..bytes.len() - 8
}

fn with_checksum(mut bytes: Vec<u8>) -> Vec<u8> {
    let end = bytes.len() - 8;
    let checksum = fnv1a64(&bytes[..end]);
    bytes[end..].copy_from_slice(&checksum.to_le_bytes());
    bytes
}

/// What a restored state did: every status of a few calls on it.
fn exercise(library: &Library, c: Component, t: f64) -> Vec<Status> {
    let mut values = vec![0.0; 64];
    let vrs: Vec<c_uint> = (0..64).collect();
    unsafe {
        vec![
            (library.get_real)(c, vrs.as_ptr(), 12, values.as_mut_ptr()),
            (library.do_step)(c, t, H, 1),
            (library.do_step)(c, t + H, 0.06, 1),
            (library.exit_initialization_mode)(c),
            (library.terminate)(c),
            (library.reset)(c),
        ]
    }
}

/// Every 8-byte window of the payload replaced by each special value, the checksum
/// recomputed: the FMU must refuse the state or run it without a panic (fmi2Fatal) or an
/// unbounded step. Bytes like these come from a build whose state layout changed without a
/// new STATE_VERSION, or from an edited file. `integers` (name, value) are set on the source
/// in initialization mode: the cueing FMUs' states are crafted from the classical washout's
/// (`algorithm` = 1). Crafted from the planner's (the default since session 28), every
/// accepted state re-plans in its steps, and MotionCueing alone ran past the 120 s limit.
fn crafted_states<M: FmuModel>(library: &Library, integers: &[(&str, c_int)]) -> (usize, usize) {
    let source = Instance::initialized::<M>(library, "crafted-source", |instance| {
        for &(name, value) in integers {
            let vr = value_references::<M>(&[name]);
            assert_eq!(instance.set_integer(&vr, &[value]), OK, "{name}");
        }
    });
    for k in 0..50 {
        assert_eq!(source.do_step(k as f64 * H, H), OK);
    }
    let (state, bytes) = current_bytes(&source);
    source.free_state(state);
    let t = 50.0 * H;
    let specials = [
        -1.0,
        -5.0,
        0.0,
        1e-11,
        1e-300,
        1e300,
        f64::NAN,
        f64::INFINITY,
        f64::MIN_POSITIVE,
    ];
    let payload = payload_range(&bytes);
    let (mut accepted, mut refused) = (0, 0);
    let target = Instance::new::<M>(library, "crafted-target");
    for at in payload.start..payload.end - 8 {
        for special in specials {
            let mut crafted = bytes.clone();
            crafted[at..at + 8].copy_from_slice(&special.to_le_bytes());
            let crafted = with_checksum(crafted);
            let Ok(restored) = target.deserialize(&crafted) else {
                refused += 1;
                target.take_log();
                continue;
            };
            // Setting it may still be refused: a MotionCueing state that asks for a preview
            // this instance has no drive for (the FMU state holds no drive, see
            // src/fmus/cueing_preview.rs).
            let status = target.set_state(restored);
            target.free_state(restored);
            if status != OK {
                let log = target.take_log();
                assert!(
                    status == ERROR
                        && log
                            .iter()
                            .any(|l| l.2.contains("cannot run with this instance's resources")),
                    "{} byte {at} = {special}: fmi2SetFMUstate {}: {log:?}",
                    M::MODEL_IDENTIFIER,
                    status_name(status)
                );
                refused += 1;
                continue;
            }
            accepted += 1;
            assert_readable_reals_finite::<M>(&target, &format!("byte {at} = {special}"));
            let statuses = exercise(library, target.component, t);
            assert_readable_reals_finite::<M>(&target, &format!("byte {at} = {special}"));
            assert!(
                statuses.iter().all(|s| (OK..FATAL).contains(s)),
                "{} byte {at} = {special}: {statuses:?} {:?}",
                M::MODEL_IDENTIFIER,
                target.take_log()
            );
            target.take_log();
        }
    }
    (accepted, refused)
}

/// Runs `work` on another thread and fails if it takes longer than `limit` (a step that
/// does not end would otherwise hang the test).
fn within<T: Send + 'static>(limit: Duration, work: impl FnOnce() -> T + Send + 'static) -> T {
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
        let _ = sender.send(result);
    });
    match receiver.recv_timeout(limit) {
        Ok(Ok(value)) => value,
        Ok(Err(panic)) => std::panic::resume_unwind(panic),
        Err(_) => panic!("did not finish within {limit:?}: a step ran (practically) forever"),
    }
}

#[test]
fn crafted_states_with_a_valid_checksum_never_panic_or_hang() {
    let limit = Duration::from_secs(120);
    let (accepted, refused) = within(limit, || crafted_states::<PlantFmu>(&Library::plant(), &[]));
    assert!(
        accepted > 0 && refused > 0,
        "plant: {accepted} accepted, {refused} refused"
    );
    let (accepted, refused) = within(limit, || {
        crafted_states::<ControllerFmu>(&Library::controller(), &[])
    });
    assert!(
        accepted > 0 && refused > 0,
        "controller: {accepted} accepted, {refused} refused"
    );
    let (accepted, refused) = within(limit, || {
        crafted_states::<MotionSystemFmu>(&Library::motion_system(), &[])
    });
    assert!(
        accepted > 0 && refused > 0,
        "MotionSystem: {accepted} accepted, {refused} refused"
    );
    let (accepted, refused) = within(limit, || {
        crafted_states::<CueingFmu>(&Library::motion_cueing(), &[("algorithm", 1)])
    });
    assert!(
        accepted > 0 && refused > 0,
        "MotionCueing: {accepted} accepted, {refused} refused"
    );
    let (accepted, refused) = within(limit, || {
        crafted_states::<CueingChainFmu>(&Library::cueing_chain(), &[("algorithm", 1)])
    });
    assert!(
        accepted > 0 && refused > 0,
        "CueingChain: {accepted} accepted, {refused} refused"
    );
}

#[test]
fn a_state_deserialized_into_a_fresh_instance_continues_bit_for_bit() {
    // The positive counterpart of the refusals above: the same bytes, undamaged.
    let h = Harness::new();
    let mut sim = CoSimulation::new(&h.plant, &h.controller, MODE, "source");
    let mut rows: Vec<Row> = (0..MIDDLE).map(|k| sim.step(reference(k))).collect();
    let (plant_state, plant_bytes) = current_bytes(&sim.plant);
    let (controller_state, controller_bytes) = current_bytes(&sim.controller);
    sim.plant.free_state(plant_state);
    sim.controller.free_state(controller_state);
    drop(sim);
    let mut fresh = CoSimulation::new(&h.plant, &h.controller, MODE, "fresh");
    let plant_copy = fresh.plant.deserialize(&plant_bytes).expect("plant bytes");
    let controller_copy = fresh
        .controller
        .deserialize(&controller_bytes)
        .expect("controller");
    assert_eq!(fresh.plant.set_state(plant_copy), OK);
    assert_eq!(fresh.controller.set_state(controller_copy), OK);
    fresh.step_index = MIDDLE as u64;
    rows.extend((MIDDLE..STEPS).map(|k| fresh.step(reference(k))));
    h.assert_undisturbed("deserialized into fresh instances", Side::Plant, &rows);

    // The MotionSystem's state, into an instance initialized with another mode: the state
    // carries the parameters too.
    let mut run = SystemRun::new(&h.system, MODE, "source");
    let mut rows: Vec<Row> = (0..MIDDLE).map(|k| run.step(reference(k))).collect();
    let (state, bytes) = current_bytes(&run.system);
    run.system.free_state(state);
    drop(run);
    let mut fresh = SystemRun::new(&h.system, 1, "fresh");
    let copy = fresh
        .system
        .deserialize(&bytes)
        .expect("MotionSystem bytes");
    assert_eq!(fresh.system.set_state(copy), OK);
    fresh.system.free_state(copy);
    fresh.step_index = MIDDLE as u64;
    rows.extend((MIDDLE..STEPS).map(|k| fresh.step(reference(k))));
    h.assert_undisturbed(
        "deserialized into a fresh MotionSystem",
        Side::System,
        &rows,
    );

    // MotionCueing's state, into an instance initialized with other scales and another
    // guard knee: the state carries the parameters too.
    let mut run = CueingRun::new(&h.cueing, "source");
    run.profile_start = CUEING_PROFILE_START;
    let mut rows: Vec<CueingRow> = (0..MIDDLE).map(|_| run.step()).collect();
    let (state, bytes) = current_bytes(&run.cueing);
    run.cueing.free_state(state);
    drop(run);
    let others = value_references::<CueingFmu>(&["k_f", "k_omega", "guard_knee"]);
    let mut fresh = CueingRun::with_setup(&h.cueing, "fresh", |i, phase| {
        if phase == InitPhase::InitializationMode {
            assert_eq!(i.set_real(&others, &[0.3, 0.2, 0.5]), OK);
        }
    });
    fresh.profile_start = CUEING_PROFILE_START;
    let copy = fresh
        .cueing
        .deserialize(&bytes)
        .expect("MotionCueing bytes");
    assert_eq!(fresh.cueing.set_state(copy), OK);
    fresh.cueing.free_state(copy);
    fresh.step_index = MIDDLE as u64;
    rows.extend((MIDDLE..STEPS).map(|_| fresh.step()));
    h.assert_undisturbed_cueing("deserialized into a fresh MotionCueing", &rows);
}

#[test]
fn the_motion_system_repeats_the_two_fmu_loop_bit_for_bit() {
    // What makes its undisturbed run the right reference: at h = T_inner the one FMU is
    // the two-FMU master loop.
    let h = Harness::new();
    h.assert_undisturbed("the MotionSystem", Side::Plant, &h.undisturbed_system);
}

#[test]
fn the_motion_cueing_fmu_repeats_the_in_process_washout_bit_for_bit() {
    // What makes its undisturbed run the right reference: the FMU's rows are the washout's
    // outputs for the same cues, and the run has the guard at work (scale < 1).
    use pneumatic_platform::cueing::{CueingParams, MotionCueing, VehicleCues};
    let h = Harness::new();
    let mut washout = MotionCueing::new(CueingParams::default(), 0.0).unwrap();
    let rows: Vec<CueingRow> = (0..STEPS)
        .map(|k| {
            let t = k as f64 * H;
            let c = fmi_host::vehicle_cues(CUEING_PROFILE_START + t);
            let cues = VehicleCues {
                specific_force: [c[0], c[1], c[2]],
                angular_velocity: [c[3], c[4], c[5]],
            };
            assert_eq!(washout.do_step(t, H, &cues), 1);
            let o = washout.outputs();
            let simulator = washout.simulator();
            let (f, w) = (simulator.specific_force, simulator.angular_velocity);
            [
                o.reference.roll,
                o.reference.pitch,
                o.reference.heave,
                o.tilt[0],
                o.tilt[1],
                o.rotation[0],
                o.rotation[1],
                o.heave,
                o.guard_scale,
                f[0],
                f[1],
                f[2],
                w[0],
                w[1],
                w[2],
            ]
        })
        .collect();
    h.assert_undisturbed_cueing("the in-process washout", &rows);
    // Since issue 22 the guard also limits the references' stroke acceleration: over this
    // window of the profile (0.7 g lateral, ±5 m/s² heave) it shapes every step (it was
    // released in about half of them before), so the run compares the guard's limited path.
    let guarded = rows.iter().filter(|r| r[8] < 1.0).count();
    assert!(guarded > 100, "the guard scaled {guarded} of {STEPS} steps");
    assert!(
        rows[MIDDLE][8] < 1.0,
        "the guard is at work at step {MIDDLE}"
    );
}

#[test]
fn invalid_motion_cueing_parameters_are_refused_at_initialization_by_name() {
    // Each value breaks one rule of the washout's parameters: outside the declared
    // [min, max] fmi2SetReal refuses it, else fmi2ExitInitializationMode does, naming the
    // parameter, and enters Error; fmi2Reset brings back the defaults, which initialize and
    // step.
    type M = CueingFmu;
    let library = Library::motion_cueing();
    let cases: &[(&str, f64, &[&str])] = &[
        ("k_f", -1.0, &["k_f"]),
        ("k_z", -0.5, &["k_z"]),
        ("k_omega", -1e-9, &["k_omega"]),
        ("omega_tilt", 0.0, &["omega_tilt"]),
        ("zeta_tilt", -1.0, &["zeta_tilt"]),
        ("tilt_rate_max", 0.0, &["tilt_rate_max"]),
        ("tilt_acceleration_max", -1.0, &["tilt_acceleration_max"]),
        ("tilt_max", 0.0, &["tilt_max"]),
        ("tilt_max", 1.0, &["tilt_max"]),
        ("omega_roll", 0.0, &["omega_roll"]),
        ("omega_pitch", -0.8, &["omega_pitch"]),
        ("zeta_rotation", 0.0, &["zeta_rotation"]),
        (
            "omega_heave",
            2000.0,
            &["omega_heave", "Nyquist", "T_cueing"],
        ),
        ("zeta_heave", 0.0, &["zeta_heave"]),
        ("omega_heave_break", 0.0, &["omega_heave_break"]),
        ("T_cueing", 0.0, &["T_cueing"]),
        ("T_cueing", -1e-3, &["T_cueing"]),
        // A long period puts the filters' frequencies above its half Nyquist frequency: the
        // first of them is named, with T_cueing.
        ("T_cueing", 1.0, &["omega_tilt", "T_cueing"]),
        ("stroke_margin", -0.01, &["stroke_margin"]),
        ("stroke_margin", 0.3, &["stroke_margin", "home stroke"]),
        ("v_max", 0.0, &["v_max"]),
        ("rate_fraction", 0.0, &["rate_fraction"]),
        ("rate_fraction", 1.5, &["rate_fraction"]),
        ("guard_knee", 0.0, &["guard_knee"]),
        ("guard_knee", 1.0, &["guard_knee"]),
        ("base_radius", -1.0, &["base_radius"]),
        ("platform_radius", 0.0, &["platform_radius"]),
        ("l_min", -0.5, &["l_min"]),
        ("stroke", -1.0, &["stroke"]),
        ("home_stroke", 2.0, &["home_stroke"]),
        ("gravity", 5.0, &["gravity"]),
    ];
    let f_x = value_references::<M>(&["f_x"]);
    for &(name, value, named) in cases {
        let i = Instance::new::<M>(&library, "invalid");
        let vr = value_references::<M>(&[name]);
        unsafe {
            assert_eq!(
                (library.setup_experiment)(i.component, 0, 0.0, 0.0, 0, 0.0),
                OK
            );
            assert_eq!((library.enter_initialization_mode)(i.component), OK);
            if !within_declared::<M>(vr[0], value) {
                // Outside the declared [min, max]: refused at once, naming the parameter.
                let status = i.set_real(&vr, &[value]);
                assert_refused(&i, "fmi2SetReal", status, &[name]);
                continue;
            }
            assert_eq!(i.set_real(&vr, &[value]), OK, "{name} = {value}");
            let status = (library.exit_initialization_mode)(i.component);
            assert_refused(&i, "fmi2ExitInitializationMode", status, named);
            // In Error: no input is taken and no step is made.
            assert_eq!(i.set_real(&f_x, &[0.0]), ERROR, "{name} = {value}");
            assert_eq!(i.do_step(0.0, H), ERROR, "{name} = {value}");
            i.take_log();
            assert_eq!((library.reset)(i.component), OK);
            assert_eq!((library.enter_initialization_mode)(i.component), OK);
            assert_eq!((library.exit_initialization_mode)(i.component), OK);
            assert_eq!(i.do_step(0.0, H), OK, "{name} = {value}: after reset");
        }
    }
}

/// An input of f64::MAX (finite, so fmi2SetReal accepts it) once overflowed the washout's
/// filters to infinities whose difference is NaN, for good; the washout now holds its cues
/// within 1e3 m/s² and 1e2 rad/s. Both algorithms: the washout, and the planner (the default).
#[test]
fn extreme_finite_motion_cueing_values_never_make_a_variable_read_nan_or_infinity() {
    for algorithm in [1, 2] {
        extreme_finite_values::<CueingFmu>(&Library::motion_cueing(), &[("algorithm", algorithm)]);
    }
}

/// The same for the cueing chain: every settable Real at its extremes, through both parts.
#[test]
fn extreme_finite_cueing_chain_values_never_make_a_variable_read_nan_or_infinity() {
    for algorithm in [1, 2] {
        extreme_finite_values::<CueingChainFmu>(
            &Library::cueing_chain(),
            &[("algorithm", algorithm)],
        );
    }
}
