//! FMI 3.0 counterpart of tests/abi_allocations.rs and tests/fmi2_hot_path_alloc.rs: the
//! communication steps of every FMU through the fmi3 functions (fmi3SetFloat64, fmi3DoStep,
//! fmi3GetFloat64, arrays with `nValues`) allocate nothing, in every controller mode, at a
//! 1 ms step and at a 10 ms step that runs ten samples; and freeing an instance returns all
//! its memory, in every state.
//!
//! As in the FMI 2.0 test, the steps call the generic functions of
//! `pneumatic_platform::fmi::fmi3::abi` in process (a dlopened library allocates through its
//! own allocator, which this binary cannot count); `export_fmi3!` makes each exported
//! symbol a one-line call of them. Every step is also run through the FMI 2.0 functions of
//! the same model, counted alike, and the outputs must be equal bit for bit: the counted
//! steps did the real work, the same work in both standards. MotionCueing and the CueingChain
//! are counted with both cueing algorithms (the predictive planner's Clarabel solves too).

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
// Both standards' test sessions: each support module brings the toy along.
#![allow(clippy::duplicate_mod)]

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
mod fmi2_support;
#[path = "support/fmi3_host.rs"]
mod fmi3_host;
mod fmi3_support;
#[path = "support/fmi_host.rs"]
mod fmi_host;

use counting_alloc::{allocations, live_bytes, Counting};
use fmi3_host::fmi3_value_references;
use fmi_host::{
    value_references, vehicle_cues, CHAIN_PLATFORM_OUTPUTS, CONTROLLER_INPUTS, CONTROL_OUTPUTS,
    CUEING_INPUTS, CUEING_OUTPUTS, PLANT_OUTPUTS, REFERENCE_INPUTS,
};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::control::ControlMode;
use pneumatic_platform::fmi::fmi2::abi as abi2;
use pneumatic_platform::fmi::fmi2::types::{Fmi2Status, FMI2_TRUE};
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::{Fmi3Status, FMI3_TRUE};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const H: f64 = 0.001;
/// Steps before counting (as in the FMI 2.0 test): past the first samples, the task
/// integrator's bumpless start and the actuators' first step-map computation.
const WARM_UP: usize = 500;
const COUNTED: usize = 10_000;

/// One model in both standards, in Step Mode (StepComplete), the Integer parameters
/// `integers` (name, value) set in Initialization Mode.
struct Both<M: FmuModel> {
    fmi3: fmi3_support::Session<M>,
    fmi2: fmi2_support::Session<M>,
}

impl<M: FmuModel> Both<M> {
    fn new(integers: &[(&str, i32)]) -> Self {
        let fmi3 = fmi3_support::Session::<M>::new();
        assert_eq!(fmi3.enter_init(0.0, None), Fmi3Status::Ok);
        let fmi2 = fmi2_support::Session::<M>::new();
        assert_eq!(fmi2.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(fmi2.enter_init(), Fmi2Status::Ok);
        for &(name, value) in integers {
            let vr3 = fmi3_value_references::<M>(&[name]);
            // An FMI 2.0 Integer is an FMI 3.0 Int32.
            assert_eq!(fmi3.set_i32(&vr3, &[value]), Fmi3Status::Ok, "{name}");
            let vr2 = value_references::<M>(&[name])[0];
            assert_eq!(fmi2.set_integer(vr2, value), Fmi2Status::Ok, "{name}");
        }
        assert_eq!(fmi3.exit_init(), Fmi3Status::Ok, "{:?}", fmi3.log.lines());
        assert_eq!(fmi2.exit_init(), Fmi2Status::Ok);
        Both { fmi3, fmi2 }
    }
}

/// Value references of `names` in both standards.
struct Refs {
    fmi3: Vec<u32>,
    fmi2: Vec<u32>,
    n: usize,
}

fn refs<M: FmuModel>(names: &[&str]) -> Refs {
    Refs {
        fmi3: fmi3_value_references::<M>(names),
        fmi2: value_references::<M>(names),
        n: names.len(),
    }
}

/// fmi3SetFloat64 of `inputs`, fmi3DoStep, fmi3GetFloat64 of `outputs` into `y3`, counting
/// the allocations of these three calls only; then the same through FMI 2.0 into `y2`,
/// counted alike. Returns the allocations of both and the worse status of each standard.
#[allow(clippy::too_many_arguments)]
fn step_both<M: FmuModel>(
    both: &Both<M>,
    inputs: &Refs,
    values: &[f64],
    outputs: &Refs,
    t: f64,
    h: f64,
    y3: &mut [f64],
    y2: &mut [f64],
) -> (usize, Fmi3Status, Fmi2Status) {
    let (i3, i2) = (both.fmi3.instance, both.fmi2.c);
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    let before = allocations();
    // SAFETY: live instances of `M`; every array holds as many elements as its length says.
    let status3 = unsafe {
        let set = abi::fmi3SetFloat64::<M>(
            i3,
            inputs.fmi3.as_ptr(),
            inputs.fmi3.len(),
            values.as_ptr(),
            values.len(),
        );
        let step = abi::fmi3DoStep::<M>(
            i3,
            t,
            h,
            FMI3_TRUE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        let get = abi::fmi3GetFloat64::<M>(
            i3,
            outputs.fmi3.as_ptr(),
            outputs.fmi3.len(),
            y3.as_mut_ptr(),
            y3.len(),
        );
        [set, step, get]
            .into_iter()
            .max_by_key(|s| *s as i32)
            .unwrap_or(Fmi3Status::Ok)
    };
    let allocated3 = allocations() - before;
    assert_eq!((event, terminate, early), (0, 0, 0), "at {t}");
    assert_eq!(last, t + h, "lastSuccessfulTime at {t}");
    let before = allocations();
    let status2 = unsafe {
        abi2::fmi2_set_real::<M>(i2, inputs.fmi2.as_ptr(), inputs.n, values.as_ptr())
            .max(abi2::fmi2_do_step::<M>(i2, t, h, FMI2_TRUE))
            .max(abi2::fmi2_get_real::<M>(
                i2,
                outputs.fmi2.as_ptr(),
                outputs.n,
                y2.as_mut_ptr(),
            ))
    };
    (allocated3 + allocations() - before, status3, status2)
}

/// Runs `steps` warm-up and `counted` counted steps of `both` at `h` with `input(t)`, asserting
/// no allocation in the counted FMI 3 steps and equal outputs in both standards throughout.
/// Returns the outputs of every counted step.
#[allow(clippy::too_many_arguments)]
fn run_counted<M: FmuModel>(
    what: &str,
    both: &Both<M>,
    inputs: &Refs,
    outputs: &Refs,
    h: f64,
    warm_up: usize,
    counted: usize,
    input: impl Fn(f64) -> Vec<f64>,
) -> Vec<Vec<f64>> {
    // Every input vector is computed before counting starts.
    let all: Vec<Vec<f64>> = (0..warm_up + counted)
        .map(|k| input(k as f64 * h))
        .collect();
    let mut y3 = vec![f64::NAN; outputs.n];
    let mut y2 = vec![f64::NAN; outputs.n];
    let mut rows = Vec::with_capacity(counted);
    let mut allocated = 0;
    for (k, values) in all.iter().enumerate() {
        let t = k as f64 * h;
        let (a, s3, s2) = step_both(both, inputs, values, outputs, t, h, &mut y3, &mut y2);
        assert_eq!(
            s3,
            Fmi3Status::Ok,
            "{what}: fmi3 step {k}: {:?}",
            both.fmi3.log.lines()
        );
        assert_eq!(s2, Fmi2Status::Ok, "{what}: fmi2 step {k}");
        assert!(
            y3.iter().zip(&y2).all(|(a, b)| a.to_bits() == b.to_bits()),
            "{what}: step {k}: FMI 3 {y3:?} != FMI 2 {y2:?}"
        );
        if k >= warm_up {
            allocated += a;
            rows.push(y3.clone());
        }
    }
    assert_eq!(
        allocated, 0,
        "{what}: {counted} communication steps in each standard allocated {allocated} times"
    );
    assert!(both.fmi3.log.lines().is_empty(), "{what}: logged");
    rows
}

#[test]
fn motion_system_fmi3_steps_allocate_nothing_in_any_mode() {
    type M = MotionSystemFmu;
    let inputs = refs::<M>(&REFERENCE_INPUTS);
    let mut names = PLANT_OUTPUTS.to_vec();
    names.extend(CONTROL_OUTPUTS);
    let outputs = refs::<M>(&names);
    for mode in ControlMode::ALL {
        for samples in [1, 10] {
            let h = samples as f64 * H;
            let both = Both::<M>::new(&[("mode", mode.to_fmi())]);
            let what = format!("MotionSystem {mode}, h = {h}");
            run_counted(
                &what,
                &both,
                &inputs,
                &outputs,
                h,
                WARM_UP / samples,
                COUNTED / samples,
                |t| Run::Sine.reference(t).to_array().to_vec(),
            );
        }
    }
}

/// MotionCueing's two algorithms, as its Integer parameter `algorithm` takes them.
const WASHOUT: i32 = 1;
const PREDICTIVE: i32 = 2;

/// The vehicle's cues through `M` (a cueing FMU) with cueing `algorithm`, at 1 ms and at
/// 10 ms, every output in `outputs` read after each step: no allocation while counted (in
/// `run_counted`), the references moving, and each output named in `moved` above its
/// threshold at some step. The washout's counted steps must see the guard at work; the
/// planner's must re-plan (every 10 ms, so 2000 solves at 1 ms) with no solve falling back.
fn cueing_steps_allocate_nothing<M: FmuModel>(
    name: &str,
    algorithm: i32,
    outputs: &[&str],
    moved: &[(&str, f64)],
) {
    let mut outputs = outputs.to_vec();
    outputs.push("solver_fallbacks");
    let inputs = refs::<M>(&CUEING_INPUTS);
    let output_refs = refs::<M>(&outputs);
    let at = |wanted: &str| outputs.iter().position(|n| *n == wanted).unwrap();
    let (scale, fallbacks) = (at("guard_scale"), at("solver_fallbacks"));
    let mut moved = moved.to_vec();
    moved.extend([("roll_ref", 1e-3), ("pitch_ref", 1e-3), ("heave_ref", 1e-3)]);
    for samples in [1, 10] {
        let h = samples as f64 * H;
        let both = Both::<M>::new(&[("algorithm", algorithm)]);
        let what = format!("{name}, algorithm {algorithm}, h = {h}");
        let rows = run_counted(
            &what,
            &both,
            &inputs,
            &output_refs,
            h,
            WARM_UP / samples,
            20_000 / samples,
            |t| vehicle_cues(t).to_vec(),
        );
        if algorithm == WASHOUT {
            assert!(
                rows.iter().any(|r| r[scale] < 1.0),
                "{what}: the guard never worked"
            );
        }
        assert_eq!(
            rows.last().unwrap()[fallbacks],
            0.0,
            "{what}: solves fell back"
        );
        for &(output, threshold) in &moved {
            let i = at(output);
            assert!(
                rows.iter().any(|r| r[i].abs() > threshold),
                "{what}: {output} never moved"
            );
        }
    }
}

#[test]
fn motion_cueing_fmi3_steps_allocate_nothing() {
    cueing_steps_allocate_nothing::<CueingFmu>("MotionCueing", WASHOUT, &CUEING_OUTPUTS, &[]);
}

/// The predictive planner's steps too: its Clarabel solver built once, its timers nested so
/// that a solve keeps its tables (src/cueing/predictive/solver.rs), its forecast in fixed
/// arrays.
#[test]
fn predictive_motion_cueing_fmi3_steps_allocate_nothing() {
    cueing_steps_allocate_nothing::<CueingFmu>("MotionCueing", PREDICTIVE, &CUEING_OUTPUTS, &[]);
}

/// The CueingChain (MotionCueing and MotionSystem in one FMU) as MotionCueing above, with
/// both algorithms, the platform's pose read too.
#[test]
fn cueing_chain_fmi3_steps_allocate_nothing() {
    let mut names = CUEING_OUTPUTS.to_vec();
    names.extend(CHAIN_PLATFORM_OUTPUTS);
    for algorithm in [WASHOUT, PREDICTIVE] {
        cueing_steps_allocate_nothing::<CueingChainFmu>(
            "CueingChain",
            algorithm,
            &names,
            &[("pitch_true", 1e-3)],
        );
    }
}

/// The plant and the controller in the closed loop of SPEC §6 (plant outputs to the
/// controller, controller step, its commands to the plant, plant step), every mode.
#[test]
fn plant_and_controller_fmi3_steps_allocate_nothing_in_any_mode() {
    let plant_inputs = refs::<PlantFmu>(&CONTROL_OUTPUTS);
    let plant_outputs = refs::<PlantFmu>(&PLANT_OUTPUTS);
    let controller_inputs = refs::<ControllerFmu>(&CONTROLLER_INPUTS);
    let controller_outputs = refs::<ControllerFmu>(&CONTROL_OUTPUTS);
    for mode in ControlMode::ALL {
        let plant = Both::<PlantFmu>::new(&[]);
        let controller = Both::<ControllerFmu>::new(&[("mode", mode.to_fmi())]);
        let (mut y3, mut y2) = ([f64::NAN; 9], [f64::NAN; 9]);
        assert_eq!(plant.fmi3.get_f64(&plant_outputs.fmi3, 9).0, Fmi3Status::Ok);
        y3.copy_from_slice(&plant.fmi3.get_f64(&plant_outputs.fmi3, 9).1);
        let (mut u3, mut u2) = ([f64::NAN; 3], [f64::NAN; 3]);
        let mut inputs = [0.0; 9];
        let mut allocated = 0;
        for k in 0..WARM_UP + COUNTED {
            let t = k as f64 * H;
            inputs[..3].copy_from_slice(&Run::Sine.reference(t).to_array());
            inputs[3..].copy_from_slice(&y3[..6]);
            let (a, s3, s2) = step_both(
                &controller,
                &controller_inputs,
                &inputs,
                &controller_outputs,
                t,
                H,
                &mut u3,
                &mut u2,
            );
            let (b, p3, p2) = step_both(
                &plant,
                &plant_inputs,
                &u3,
                &plant_outputs,
                t,
                H,
                &mut y3,
                &mut y2,
            );
            assert_eq!(
                (s3, p3),
                (Fmi3Status::Ok, Fmi3Status::Ok),
                "{mode}: step {k}"
            );
            assert_eq!(
                (s2, p2),
                (Fmi2Status::Ok, Fmi2Status::Ok),
                "{mode}: step {k}"
            );
            assert!(
                u3 == u2 && y3 == y2,
                "{mode}: step {k}: FMI 3 differs from FMI 2"
            );
            if k >= WARM_UP {
                allocated += a + b;
            }
        }
        assert_eq!(
            allocated, 0,
            "{mode}: {COUNTED} loop steps in each standard allocated {allocated} times"
        );
        assert!(plant.fmi3.log.lines().is_empty(), "{mode}: plant logged");
        assert!(
            controller.fmi3.log.lines().is_empty(),
            "{mode}: controller logged"
        );
    }
}

/// Freeing an FMI 3.0 instance returns every byte it took, in each state it can be in.
#[test]
fn freeing_an_fmi3_instance_returns_all_its_memory() {
    use fmi3_support::toy::{vr, Toy};
    use fmi3_support::Session;
    // Whatever is built once per process (the instantiation token's description) first.
    drop(Session::<Toy>::started(0.0));
    for stage in 0..4 {
        let log_before = live_bytes();
        {
            let s = Session::<Toy>::new();
            if stage >= 1 {
                assert_eq!(s.enter_init(0.0, None), Fmi3Status::Ok);
            }
            if stage >= 2 {
                assert_eq!(s.exit_init(), Fmi3Status::Ok);
                assert_eq!(s.set_f64(&[vr::U], &[1.0]), Fmi3Status::Ok);
                assert_eq!(s.step(0.0, H).status, Fmi3Status::Ok);
            }
            if stage >= 3 {
                // An FMU state still held when the instance is freed.
                let _state = s.get_state();
            }
        }
        assert_eq!(
            live_bytes(),
            log_before,
            "stage {stage}: memory left behind"
        );
    }
}
