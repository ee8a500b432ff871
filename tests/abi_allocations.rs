//! The communication steps of the real FMUs allocate nothing: plant and controller in a
//! closed loop through the FMI C functions, and MotionSystem, in every controller mode, and
//! MotionCueing and the CueingChain, logging off.
//!
//! A dlopened FMU library allocates through its own copy of the Rust allocator, which the
//! counting allocator of this test binary cannot see. So the steps call the generic
//! functions of `pneumatic_platform::fmi::fmi2::abi` in process (`abi::fmi2_set_real::<PlantFmu>`
//! and so on): that is the exact code behind the exported symbols, since `export_fmi2!` makes
//! each `fmi2Xxx` symbol a one-line call of its generic function. Counts are kept per
//! thread, so tests running in parallel threads do not see each other's allocations.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmi2_support::Session;
use pneumatic_platform::closed_loop::{ClosedLoop, Run};
use pneumatic_platform::control::{CascadeParams, ControlMode, FineInterpolator};
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::types::{Fmi2Status, FMI2_TRUE};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};
use pneumatic_platform::plant::PlantParams;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

const H: f64 = 0.001;
/// Steps before counting: past the first samples, the task integrator's bumpless start and
/// the actuators' first step-map computation.
const WARM_UP: usize = 500;
const COUNTED: usize = 10_000;

fn value_references<M: FmuModel>(names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .map(|name| {
            M::variables()
                .iter()
                .position(|v| v.name == *name)
                .unwrap_or_else(|| panic!("{} has no {name}", M::MODEL_IDENTIFIER))
                as u32
        })
        .collect()
}

/// A master for the two FMUs in the SPEC §6 order, with every buffer allocated up front.
struct Master {
    plant: Session<PlantFmu>,
    controller: Session<ControllerFmu>,
    plant_inputs: Vec<u32>,
    plant_outputs: Vec<u32>,
    controller_inputs: Vec<u32>,
    controller_outputs: Vec<u32>,
    /// Plant outputs (q, measured pose, true pose) and controller outputs at the last step.
    y: [f64; 9],
    u: [f64; 3],
}

impl Master {
    fn new(mode: ControlMode) -> Self {
        let plant = Session::<PlantFmu>::started(0.0);
        let controller = Session::<ControllerFmu>::new();
        assert_eq!(controller.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(controller.enter_init(), Fmi2Status::Ok);
        let mode_vr = value_references::<ControllerFmu>(&["mode"])[0];
        assert_eq!(
            controller.set_integer(mode_vr, mode.to_fmi()),
            Fmi2Status::Ok
        );
        assert_eq!(controller.exit_init(), Fmi2Status::Ok);
        Master {
            plant,
            controller,
            plant_inputs: value_references::<PlantFmu>(&["u[1]", "u[2]", "u[3]"]),
            plant_outputs: value_references::<PlantFmu>(&[
                "q[1]",
                "q[2]",
                "q[3]",
                "roll",
                "pitch",
                "heave",
                "roll_true",
                "pitch_true",
                "heave_true",
            ]),
            controller_inputs: value_references::<ControllerFmu>(&[
                "roll_ref",
                "pitch_ref",
                "heave_ref",
                "q[1]",
                "q[2]",
                "q[3]",
                "roll",
                "pitch",
                "heave",
            ]),
            controller_outputs: value_references::<ControllerFmu>(&["u[1]", "u[2]", "u[3]"]),
            y: [f64::NAN; 9],
            u: [f64::NAN; 3],
        }
    }

    /// Communication step `k` of the sine run: plant outputs to the controller, controller
    /// step, controller outputs to the plant, plant step. Returns the worst status.
    fn step(&mut self, k: usize) -> Fmi2Status {
        let t = k as f64 * H;
        let r = Run::Sine.reference(t);
        let (p, c) = (self.plant.c, self.controller.c);
        // SAFETY: live instances of their models, and every array holds as many elements as
        // its length argument says.
        unsafe {
            let mut worst = abi::fmi2_get_real::<PlantFmu>(
                p,
                self.plant_outputs.as_ptr(),
                9,
                self.y.as_mut_ptr(),
            );
            let inputs = [
                r.roll, r.pitch, r.heave, self.y[0], self.y[1], self.y[2], self.y[3], self.y[4],
                self.y[5],
            ];
            for status in [
                abi::fmi2_set_real::<ControllerFmu>(
                    c,
                    self.controller_inputs.as_ptr(),
                    9,
                    inputs.as_ptr(),
                ),
                abi::fmi2_do_step::<ControllerFmu>(c, t, H, FMI2_TRUE),
                abi::fmi2_get_real::<ControllerFmu>(
                    c,
                    self.controller_outputs.as_ptr(),
                    3,
                    self.u.as_mut_ptr(),
                ),
                abi::fmi2_set_real::<PlantFmu>(p, self.plant_inputs.as_ptr(), 3, self.u.as_ptr()),
                abi::fmi2_do_step::<PlantFmu>(p, t, H, FMI2_TRUE),
            ] {
                worst = worst.max(status);
            }
            worst
        }
    }
}

#[test]
fn closed_loop_steps_allocate_nothing_in_any_mode() {
    for mode in ControlMode::ALL {
        let mut master = Master::new(mode);
        for k in 0..WARM_UP {
            assert_eq!(master.step(k), Fmi2Status::Ok, "{mode}: warm-up step {k}");
        }
        let before = allocations();
        let mut worst = Fmi2Status::Ok;
        for k in WARM_UP..WARM_UP + COUNTED {
            worst = worst.max(master.step(k));
        }
        let allocated = allocations() - before;
        assert_eq!(worst, Fmi2Status::Ok, "{mode}");
        assert_eq!(
            allocated, 0,
            "{mode}: {COUNTED} communication steps allocated {allocated} times"
        );
        assert!(master.plant.log.lines().is_empty(), "{mode}: plant logged");
        assert!(
            master.controller.log.lines().is_empty(),
            "{mode}: controller logged"
        );

        // The steps did the real work: the in-process loop, which SPEC §6 makes the same
        // computation, ends on the same outputs.
        let controller = CascadeParams::with_mode(mode);
        let mut reference = ClosedLoop::new(PlantParams::default(), controller, H).unwrap();
        let mut last = None;
        for _ in 0..WARM_UP + COUNTED {
            last = Some(
                reference
                    .step(Run::Sine.reference(reference.time()))
                    .unwrap(),
            );
        }
        let last = last.unwrap();
        assert_eq!(master.u, last.u, "{mode}: controller outputs");
        assert_eq!(master.y[..3], last.measured.strokes, "{mode}: strokes");
        assert_eq!(
            master.y[6..],
            last.true_pose.to_array(),
            "{mode}: the true pose read at the last step"
        );
    }
}

/// MotionSystem's steps allocate nothing either, at 1 ms and at a 10 ms step that runs ten
/// samples, and they compute the same loop as the in-process one at 1 ms.
#[test]
fn motion_system_steps_allocate_nothing_in_any_mode() {
    type M = MotionSystemFmu;
    let references = value_references::<M>(&["roll_ref", "pitch_ref", "heave_ref"]);
    let outputs = value_references::<M>(&["q[1]", "q[2]", "q[3]", "u[1]", "u[2]", "u[3]"]);
    for mode in ControlMode::ALL {
        for samples in [1, 10] {
            let h = samples as f64 * H;
            let session = Session::<M>::new();
            assert_eq!(session.setup(0.0, None), Fmi2Status::Ok);
            assert_eq!(session.enter_init(), Fmi2Status::Ok);
            let mode_vr = value_references::<M>(&["mode"])[0];
            assert_eq!(session.set_integer(mode_vr, mode.to_fmi()), Fmi2Status::Ok);
            assert_eq!(session.exit_init(), Fmi2Status::Ok);
            let mut y = [f64::NAN; 6];
            let mut step = |k: usize| unsafe {
                let t = k as f64 * h;
                let r = Run::Sine.reference(t).to_array();
                abi::fmi2_set_real::<M>(session.c, references.as_ptr(), 3, r.as_ptr())
                    .max(abi::fmi2_do_step::<M>(session.c, t, h, FMI2_TRUE))
                    .max(abi::fmi2_get_real::<M>(
                        session.c,
                        outputs.as_ptr(),
                        6,
                        y.as_mut_ptr(),
                    ))
            };
            let steps = WARM_UP / samples;
            for k in 0..steps {
                assert_eq!(step(k), Fmi2Status::Ok, "{mode}: warm-up step {k}");
            }
            let before = allocations();
            let mut worst = Fmi2Status::Ok;
            for k in steps..steps + COUNTED / samples {
                worst = worst.max(step(k));
            }
            let allocated = allocations() - before;
            assert_eq!(worst, Fmi2Status::Ok, "{mode}, h = {h}");
            assert_eq!(allocated, 0, "{mode}, h = {h}: {allocated} allocations");
            assert!(session.log.lines().is_empty(), "{mode}: logged");

            // The same loop at 1 ms with the references held over each step.
            let controller = CascadeParams::with_mode(mode);
            let mut reference = ClosedLoop::new(PlantParams::default(), controller, H).unwrap();
            let mut last = None;
            // What the controller takes at each sample: the held reference, in cascade_ff
            // interpolated across the step.
            let mut hold = FineInterpolator::default();
            for k in 0..steps + COUNTED / samples {
                let held = Run::Sine.reference(k as f64 * h);
                hold.begin(samples as u64);
                for _ in 0..samples {
                    let taken = if mode.interpolates_held_reference() {
                        hold.next(&held)
                    } else {
                        held
                    };
                    last = Some(reference.step(taken).unwrap());
                }
            }
            let last = last.unwrap();
            assert_eq!(y[3..], last.u, "{mode}, h = {h}: valve commands");
            assert_eq!(
                y[..3],
                reference.plant().outputs().measured.strokes,
                "{mode}, h = {h}: strokes"
            );
        }
    }
}

/// A vehicle's cues at `t` (as `tests/support/fmi_host.rs`' `vehicle_cues`): braking, hard
/// weaving and a rough road, so that the guard scales the references back now and then.
fn vehicle_cues(t: f64) -> [f64; 6] {
    let g = 9.80665;
    let (brake, weave) = ((0.7 * t).sin(), (1.3 * t).sin());
    [
        -0.3 * g * brake,
        0.7 * g * weave,
        g + 5.0 * (2.0 * t).sin() * (0.5 * t).cos(),
        0.8 * (1.3 * t + 0.4).cos(),
        0.3 * (0.7 * t).cos(),
        0.25 * weave,
    ]
}

/// MotionCueing's steps with the classical washout (`algorithm` = 1; SetReal of the six cues,
/// DoStep, GetReal of every output) allocate nothing, at 1 ms and at a 10 ms step that runs
/// ten samples, with the guard at work in the counted steps; and they compute the in-process
/// washout.
#[test]
fn motion_cueing_steps_allocate_nothing() {
    use pneumatic_platform::cueing::{CueingParams, MotionCueing, VehicleCues};
    type M = CueingFmu;
    let inputs = value_references::<M>(&["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"]);
    let outputs: Vec<u32> = (0..M::variables().len() as u32)
        .filter(|&vr| {
            M::variables()[vr as usize].causality == pneumatic_platform::fmi::Causality::Output
        })
        .collect();
    let scale_at = value_references::<M>(&["guard_scale"])[0];
    let scale_at = outputs.iter().position(|&vr| vr == scale_at).unwrap();
    for samples in [1, 10] {
        let h = samples as f64 * H;
        // The washout (the default is the planner, counted in tests/fmi3_allocations.rs).
        let algorithm = value_references::<M>(&["algorithm"])[0];
        let session = Session::<M>::started_with_integers(0.0, &[(algorithm, 1)]);
        let mut y = vec![f64::NAN; outputs.len()];
        let mut guarded = 0;
        let mut step = |k: usize, guarded: &mut usize| unsafe {
            let t = k as f64 * h;
            let cues = vehicle_cues(t);
            let status = abi::fmi2_set_real::<M>(session.c, inputs.as_ptr(), 6, cues.as_ptr())
                .max(abi::fmi2_do_step::<M>(session.c, t, h, FMI2_TRUE))
                .max(abi::fmi2_get_real::<M>(
                    session.c,
                    outputs.as_ptr(),
                    outputs.len(),
                    y.as_mut_ptr(),
                ));
            *guarded += usize::from(y[scale_at] < 1.0);
            status
        };
        let steps = WARM_UP / samples;
        for k in 0..steps {
            assert_eq!(step(k, &mut guarded), Fmi2Status::Ok, "warm-up step {k}");
        }
        // 20 s of the profile counted, whatever the step.
        let counted = 20_000 / samples;
        let before = allocations();
        let mut worst = Fmi2Status::Ok;
        for k in steps..steps + counted {
            worst = worst.max(step(k, &mut guarded));
        }
        let allocated = allocations() - before;
        assert_eq!(worst, Fmi2Status::Ok, "h = {h}");
        assert_eq!(allocated, 0, "h = {h}: {allocated} allocations");
        assert!(session.log.lines().is_empty(), "h = {h}: logged");
        assert!(guarded > 0, "h = {h}: the guard never worked");

        // The same washout in process, the cues held over each step.
        let mut washout = MotionCueing::new(CueingParams::default(), 0.0).unwrap();
        for k in 0..steps + counted {
            let t = k as f64 * h;
            let c = vehicle_cues(t);
            let cues = VehicleCues {
                specific_force: [c[0], c[1], c[2]],
                angular_velocity: [c[3], c[4], c[5]],
            };
            assert_eq!(washout.do_step(t, h, &cues), samples as u64);
        }
        let r = washout.outputs().reference;
        assert_eq!(y[..3], [r.roll, r.pitch, r.heave], "h = {h}: references");
    }
}

/// The CueingChain's steps (SetReal of the six cues, DoStep, GetReal of every output: the
/// cueing's and the platform's) allocate nothing either, at 1 ms and at 10 ms, with the
/// guard at work; and its references are the MotionCueing FMU's driven alike. The predictive
/// planner's steps (`algorithm` = 2) are counted through both standards in
/// tests/fmi3_allocations.rs.
#[test]
fn cueing_chain_steps_allocate_nothing() {
    type M = CueingChainFmu;
    let cues = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
    let inputs = value_references::<M>(&cues);
    let outputs: Vec<u32> = (0..M::variables().len() as u32)
        .filter(|&vr| {
            M::variables()[vr as usize].causality == pneumatic_platform::fmi::Causality::Output
        })
        .collect();
    let position = |name: &str| {
        let vr = value_references::<M>(&[name])[0];
        outputs.iter().position(|&o| o == vr).unwrap()
    };
    let (scale_at, pitch_at) = (position("guard_scale"), position("pitch_true"));
    let references = [
        position("roll_ref"),
        position("pitch_ref"),
        position("heave_ref"),
    ];
    let cueing_inputs = value_references::<CueingFmu>(&cues);
    let cueing_references = value_references::<CueingFmu>(&["roll_ref", "pitch_ref", "heave_ref"]);
    for samples in [1, 10] {
        let h = samples as f64 * H;
        let session = Session::<M>::started(0.0);
        let mut y = vec![f64::NAN; outputs.len()];
        let (mut guarded, mut pitched) = (0, 0);
        let mut step = |k: usize, guarded: &mut usize, pitched: &mut usize| unsafe {
            let t = k as f64 * h;
            let cues = vehicle_cues(t);
            let status = abi::fmi2_set_real::<M>(session.c, inputs.as_ptr(), 6, cues.as_ptr())
                .max(abi::fmi2_do_step::<M>(session.c, t, h, FMI2_TRUE))
                .max(abi::fmi2_get_real::<M>(
                    session.c,
                    outputs.as_ptr(),
                    outputs.len(),
                    y.as_mut_ptr(),
                ));
            *guarded += usize::from(y[scale_at] < 1.0);
            *pitched += usize::from(y[pitch_at].abs() > 1e-3);
            status
        };
        let steps = WARM_UP / samples;
        for k in 0..steps {
            let status = step(k, &mut guarded, &mut pitched);
            assert_eq!(status, Fmi2Status::Ok, "warm-up step {k}");
        }
        let counted = 20_000 / samples;
        let before = allocations();
        let mut worst = Fmi2Status::Ok;
        for k in steps..steps + counted {
            worst = worst.max(step(k, &mut guarded, &mut pitched));
        }
        let allocated = allocations() - before;
        assert_eq!(worst, Fmi2Status::Ok, "h = {h}");
        assert_eq!(allocated, 0, "h = {h}: {allocated} allocations");
        assert!(session.log.lines().is_empty(), "h = {h}: logged");
        assert!(guarded > 0, "h = {h}: the guard never worked");
        assert!(pitched > 0, "h = {h}: the platform never pitched");

        // MotionCueing's FMU driven by the same cues gives the same references.
        let cueing = Session::<CueingFmu>::started(0.0);
        let mut r = [f64::NAN; 3];
        for k in 0..steps + counted {
            let t = k as f64 * h;
            let cues = vehicle_cues(t);
            let status = unsafe {
                abi::fmi2_set_real::<CueingFmu>(cueing.c, cueing_inputs.as_ptr(), 6, cues.as_ptr())
                    .max(abi::fmi2_do_step::<CueingFmu>(cueing.c, t, h, FMI2_TRUE))
                    .max(abi::fmi2_get_real::<CueingFmu>(
                        cueing.c,
                        cueing_references.as_ptr(),
                        3,
                        r.as_mut_ptr(),
                    ))
            };
            assert_eq!(status, Fmi2Status::Ok, "MotionCueing step {k}");
        }
        assert_eq!(references.map(|i| y[i]), r, "h = {h}: references");
    }
}
