//! A full closed-loop run through the FMUs' C functions, with FMU-state capture, restore,
//! serialization and frees in several orders, then the error paths (refused arguments,
//! damaged and crafted serialized states, foreign states, failed instantiations, the Error
//! and StepFailed states): the workload `scripts/memcheck` runs under valgrind memcheck
//! (0 errors, 0 bytes definitely lost). Then the same for the MotionSystem FMU (plant and
//! controller inside one instance): the same 26 s closed loop at a 10 ms communication step
//! (10 inner samples per step, so as many model steps as the two-FMU run), a stretch at
//! 2.5 ms (communication points between samples), and its own error paths. Then MotionCueing
//! the same way: the vehicle profile for the same 26 s at 10 ms, a 2.5 ms stretch, its
//! error paths and its Error state; then the CueingChain (MotionCueing and MotionSystem in
//! one FMU) through the same cueing workload. Each cueing workload runs with either
//! `algorithm`, predictive cueing (2) over a tenth of the steps (its QP solves are slow under
//! valgrind).
//!
//! It also checks its own results, so a memcheck run that "passes" on a broken FMU cannot
//! hide it: the restored and deserialized runs must repeat the original bit for bit, and
//! every refused call must be refused.
//!
//! Usage: `abi_memcheck [steps]` (default: the 26 s pulse run at 1 ms, 26,000 steps; the
//! MotionSystem runs the same time in steps / 10 steps of 10 ms).

#[path = "../tests/support/fmi_host.rs"]
mod fmi_host;

use std::ptr;

use fmi_host::{
    assert_cueing_worked, capturing_callbacks, value_references, CoSimulation, CueingRun, FmuState,
    Instance, Library, LogSink, Row, SystemRun, ALGORITHMS, DISCARD, ERROR, OK, WARNING,
};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::fmi::{fnv1a64, FmuModel};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

fn reference(t: f64) -> [f64; 3] {
    Run::Pulse.reference(t).to_array()
}

fn run(sim: &mut CoSimulation, steps: usize) -> Vec<Row> {
    (0..steps)
        .map(|_| {
            let t = sim.step_index as f64 * sim.step_size;
            sim.step(reference(t))
        })
        .collect()
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(Run::Pulse.steps(0.001));
    let plant_library = Library::plant();
    let controller_library = Library::controller();

    // 1. The whole run, with a state captured at one third.
    let mut sim = CoSimulation::new(&plant_library, &controller_library, 2, "memcheck");
    let first = run(&mut sim, steps / 3);
    let plant_state = sim.plant.get_state();
    let controller_state = sim.controller.get_state();
    let original = run(&mut sim, steps - steps / 3);

    // 2. Restore and repeat: bit for bit.
    assert_eq!(sim.plant.set_state(plant_state), OK);
    assert_eq!(sim.controller.set_state(controller_state), OK);
    sim.step_index = (steps / 3) as u64;
    let repeated = run(&mut sim, steps - steps / 3);
    assert!(original == repeated, "restored run differs");

    // 3. Serialize, deserialize into fresh instances, continue: bit for bit.
    let plant_bytes = sim.plant.serialize(plant_state);
    let controller_bytes = sim.controller.serialize(controller_state);
    let mut fresh = CoSimulation::new(&plant_library, &controller_library, 2, "memcheck-fresh");
    let plant_copy = fresh.plant.deserialize(&plant_bytes).expect("plant bytes");
    let controller_copy = fresh
        .controller
        .deserialize(&controller_bytes)
        .expect("bytes");
    assert_eq!(fresh.plant.set_state(plant_copy), OK);
    assert_eq!(fresh.controller.set_state(controller_copy), OK);
    fresh.step_index = (steps / 3) as u64;
    let resumed = run(&mut fresh, steps - steps / 3);
    assert!(original == resumed, "deserialized run differs");

    // 4. Bad bytes are refused.
    assert_eq!(
        fresh
            .plant
            .deserialize(&plant_bytes[..plant_bytes.len() / 2]),
        Err(ERROR)
    );
    assert_eq!(fresh.plant.deserialize(&controller_bytes), Err(ERROR));

    // 5. Frees in several orders: a state freed before its instance, states left for
    //    fmi2FreeInstance to release, an instance freed after an error.
    sim.plant.free_state(plant_state);
    drop(sim); // frees the controller with controller_state still allocated
    fresh.plant.free_state(plant_copy);
    drop(fresh);
    let broken = Instance::new::<PlantFmu>(&plant_library, "after-error");
    let h = broken.do_step(0.0, 0.001); // illegal: not initialized
    assert_eq!(h, ERROR);
    drop(broken);
    let spare = Instance::new::<ControllerFmu>(&controller_library, "unused");
    drop(spare);
    let _ = first;

    // 6. The error paths, each of which formats and logs a message.
    refused_calls(
        &plant_library,
        &controller_library,
        &plant_bytes,
        &controller_bytes,
    );
    error_and_step_failed_states(&plant_library, &controller_library);
    failed_instantiations(&plant_library);
    println!(
        "memcheck workload: {steps} steps, restore and deserialize repeat bit for bit, error \
         paths refused"
    );

    let system_library = Library::motion_system();
    let system_steps = (steps / 10).max(3);
    motion_system(&system_library, &plant_library, system_steps);
    println!(
        "memcheck workload, MotionSystem: {system_steps} steps of 10 ms, restore and \
         deserialize repeat bit for bit, error paths refused"
    );

    let cueing_library = Library::motion_cueing();
    let chain_library = Library::cueing_chain();
    for algorithm in ALGORITHMS {
        // Predictive cueing solves a QP every 10 ms (a few ms natively, ~50 times that under
        // valgrind): a tenth of the washout's steps still re-plan hundreds of times.
        let cueing_steps = match algorithm {
            1 => system_steps,
            _ => (system_steps / 10).max(30),
        };
        motion_cueing::<CueingFmu, 15>(
            &cueing_library,
            &system_library,
            cueing_steps,
            algorithm,
            |library, name, algorithm| CueingRun::with_algorithm(library, name, algorithm),
        );
        println!(
            "memcheck workload, MotionCueing algorithm {algorithm}: {cueing_steps} steps of 10 \
             ms, restore and deserialize repeat bit for bit, error paths refused"
        );
        // The same workload on the CueingChain (MotionCueing and MotionSystem in one FMU).
        motion_cueing::<CueingChainFmu, 21>(
            &chain_library,
            &system_library,
            cueing_steps,
            algorithm,
            |library, name, algorithm| CueingRun::chain(library, name, algorithm),
        );
        println!(
            "memcheck workload, CueingChain algorithm {algorithm}: {cueing_steps} steps of 10 \
             ms, restore and deserialize repeat bit for bit, error paths refused"
        );
    }
}

fn run_cueing<const N: usize>(run: &mut CueingRun<N>, steps: usize) -> Vec<[f64; N]> {
    (0..steps).map(|_| run.step()).collect()
}

/// How a cueing workload makes its runs: MotionCueing's or the CueingChain's, with an
/// algorithm.
type Start<const N: usize> = for<'a> fn(&'a Library, &str, i32) -> CueingRun<'a, N>;

/// The workload of MotionCueing, or of the CueingChain (`M`, its runs made by `start`), with
/// `algorithm` (1 the washout, 2 predictive cueing): the vehicle profile with state capture,
/// restore, serialization, frees in several orders, then its error paths and its Error
/// state.
fn motion_cueing<M: FmuModel, const N: usize>(
    cueing: &Library,
    system: &Library,
    steps: usize,
    algorithm: i32,
    start: Start<N>,
) {
    let model = M::MODEL_IDENTIFIER;
    // 1. The whole run at 10 ms, with a state captured at one third.
    let mut run = start(cueing, "memcheck-cueing", algorithm);
    run.step_size = 0.01;
    run_cueing(&mut run, steps / 3);
    let state = run.cueing.get_state();
    let original = run_cueing(&mut run, steps - steps / 3);
    assert_cueing_worked(algorithm, 2, &original);

    // 2. Restore and repeat: bit for bit.
    assert_eq!(run.cueing.set_state(state), OK);
    run.step_index = (steps / 3) as u64;
    assert!(
        original == run_cueing(&mut run, steps - steps / 3),
        "{model}: restored run differs"
    );

    // 3. Serialize, deserialize into a fresh instance, continue: bit for bit.
    let bytes = run.cueing.serialize(state);
    let mut fresh = start(cueing, "memcheck-cueing-fresh", algorithm);
    fresh.step_size = 0.01;
    let copy = fresh
        .cueing
        .deserialize(&bytes)
        .expect("the serialized bytes");
    assert_eq!(fresh.cueing.set_state(copy), OK);
    fresh.step_index = (steps / 3) as u64;
    assert!(
        original == run_cueing(&mut fresh, steps - steps / 3),
        "{model}: deserialized run differs"
    );

    // 4. Communication points between the samples (2.5 ms), restored and repeated.
    let mut between = start(cueing, "memcheck-cueing-between", algorithm);
    between.step_size = 0.0025;
    between.profile_start = 12.0;
    run_cueing(&mut between, 40);
    let mid = between.cueing.get_state();
    let once = run_cueing(&mut between, 40);
    assert_eq!(between.cueing.set_state(mid), OK);
    between.step_index = 40;
    assert!(
        once == run_cueing(&mut between, 40),
        "{model}: 2.5 ms restore differs"
    );

    // 5. Frees in several orders.
    run.cueing.free_state(state);
    drop(run);
    drop(fresh); // with `copy` still allocated
    between.cueing.free_state(mid);
    drop(between);
    let broken = Instance::new::<M>(cueing, "cueing-after-error");
    refused(broken.do_step(0.0, 0.001), "step before initialization");
    drop(broken);

    // 6. The error paths.
    let mut run = start(cueing, "cueing-errors", algorithm);
    run_cueing(&mut run, 100);
    let s = &run.cueing;
    let t = run.step_index as f64 * run.step_size;
    let f_x = value_references::<M>(&["f_x"]);
    let roll_ref = value_references::<M>(&["roll_ref"]);
    let knee = value_references::<M>(&["guard_knee"]);
    refused(s.set_real(&f_x, &[f64::INFINITY]), "infinite input");
    refused(s.set_real(&roll_ref, &[0.1]), "an output set");
    refused(
        s.set_real(&knee, &[0.5]),
        "fixed parameter after initialization",
    );
    refused(s.set_real(&[10_000], &[0.0]), "unknown value reference");
    refused(s.set_integer(&f_x, &[1]), "Real as Integer");
    refused(
        s.set_debug_logging(true, &["logEvents", "bogus"]),
        "unknown category",
    );
    refused(s.do_step(0.0, 0.001), "wrong communication point");
    refused(s.do_step(t, f64::NAN), "NaN step");
    refused(s.do_step(t, 1e9), "1e9 s step");
    let other = Instance::initialized::<MotionSystemFmu>(system, "cueing-errors-system", |_| {});
    let other_state = other.get_state();
    let other_bytes = other.serialize(other_state);
    let mut slot = s.get_state();
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 4;
    for bad in [
        &bytes[..40],
        &bytes[..bytes.len() - 1],
        &flipped[..],
        &other_bytes,
    ] {
        refused(s.deserialize(bad).err().unwrap_or(OK), "bad bytes");
        let status =
            unsafe { (cueing.deserialize)(s.component, bad.as_ptr().cast(), bad.len(), &mut slot) };
        refused(status, "bad bytes over a state");
    }
    let end = bytes.len() - 8;
    for at in [60, 200, bytes.len() / 2, end - 16] {
        for value in [-1.0f64, f64::NAN, 1e300] {
            let mut crafted = bytes.to_vec();
            crafted[at..at + 8].copy_from_slice(&value.to_le_bytes());
            let checksum = fnv1a64(&crafted[..end]);
            crafted[end..].copy_from_slice(&checksum.to_le_bytes());
            let probe = Instance::new::<M>(cueing, "cueing-crafted");
            if let Ok(restored) = probe.deserialize(&crafted) {
                if probe.set_state(restored) == OK {
                    let time = probe.last_successful_time().unwrap_or(0.0);
                    let _ = probe.do_step(time, 0.01);
                }
                probe.free_state(restored);
            }
            drop(probe);
        }
    }
    refused(s.set_state(other_state), "the MotionSystem's state");
    let freed = s.get_state();
    s.free_state(freed);
    refused(s.set_state(freed), "freed state");
    let component = s.component;
    run_cueing(&mut run, 10);
    let mut again = slot;
    assert_eq!(unsafe { (cueing.get_fmu_state)(component, &mut again) }, OK);
    assert_eq!(again, slot);
    run_cueing(&mut run, 10);
    other.free_state(other_state);
    drop(run); // `slot` is left for fmi2FreeInstance

    // 7. Error: an invalid parameter at fmi2ExitInitializationMode (omega_heave 2000 rad/s:
    // inside its declared max, above the Nyquist rule of the 1 ms period); then reset and run.
    let omega_heave = value_references::<M>(&["omega_heave"]);
    let c = Instance::new::<M>(cueing, "cueing-error-state");
    unsafe {
        assert_eq!((cueing.enter_initialization_mode)(c.component), OK);
        assert_eq!(c.set_real(&omega_heave, &[2000.0]), OK);
        refused(
            (cueing.exit_initialization_mode)(c.component),
            "omega_heave above the Nyquist rule",
        );
        let in_error = c.get_state();
        let error_bytes = c.serialize(in_error);
        assert!(c.deserialize(&error_bytes).is_ok());
        assert_eq!((cueing.reset)(c.component), OK);
        assert_eq!((cueing.enter_initialization_mode)(c.component), OK);
        assert_eq!((cueing.exit_initialization_mode)(c.component), OK);
        assert_eq!(c.do_step(0.0, 0.06), OK, "after reset");
    }
    drop(c);

    // 8. Failed instantiations.
    let sink = LogSink::default();
    let callbacks = capturing_callbacks(&sink);
    let system_guid = std::ffi::CString::new(system.guid_of::<MotionSystemFmu>()).unwrap();
    unsafe {
        for (name, guid) in [
            (c"wrong-guid".as_ptr(), c"{0}".as_ptr()),
            (c"system-guid".as_ptr(), system_guid.as_ptr()),
            (ptr::null(), system_guid.as_ptr()),
        ] {
            let c = (cueing.instantiate)(name, 1, guid, ptr::null(), &callbacks, 0, 1);
            assert!(c.is_null());
        }
    }
    assert_eq!(sink.lines.lock().unwrap().len(), 3);
}

fn run_system(run: &mut SystemRun, steps: usize) -> Vec<Row> {
    (0..steps)
        .map(|_| {
            let t = run.step_index as f64 * run.step_size;
            run.step(reference(t))
        })
        .collect()
}

/// The MotionSystem workload: the closed loop with state capture, restore, serialization,
/// frees in several orders, then its error paths.
fn motion_system(system: &Library, plant: &Library, steps: usize) {
    // 1. The whole run at 10 ms, with a state captured at one third.
    let mut run = SystemRun::new(system, 2, "memcheck-system");
    run.step_size = 0.01;
    let first = run_system(&mut run, steps / 3);
    let state = run.system.get_state();
    let original = run_system(&mut run, steps - steps / 3);

    // 2. Restore and repeat: bit for bit.
    assert_eq!(run.system.set_state(state), OK);
    run.step_index = (steps / 3) as u64;
    let repeated = run_system(&mut run, steps - steps / 3);
    assert!(original == repeated, "MotionSystem: restored run differs");

    // 3. Serialize, deserialize into a fresh instance, continue: bit for bit.
    let bytes = run.system.serialize(state);
    let mut fresh = SystemRun::new(system, 2, "memcheck-system-fresh");
    fresh.step_size = 0.01;
    let copy = fresh
        .system
        .deserialize(&bytes)
        .expect("MotionSystem bytes");
    assert_eq!(fresh.system.set_state(copy), OK);
    fresh.step_index = (steps / 3) as u64;
    let resumed = run_system(&mut fresh, steps - steps / 3);
    assert!(
        original == resumed,
        "MotionSystem: deserialized run differs"
    );

    // 4. Communication points between the inner samples (2.5 ms), restored and repeated.
    let mut between = SystemRun::new(system, 3, "memcheck-system-between");
    between.step_size = 0.0025;
    run_system(&mut between, 40);
    let mid = between.system.get_state();
    let once = run_system(&mut between, 40);
    assert_eq!(between.system.set_state(mid), OK);
    between.step_index = 40;
    assert!(
        once == run_system(&mut between, 40),
        "2.5 ms restore differs"
    );

    // 5. Frees in several orders: a state freed before its instance, states left for
    //    fmi2FreeInstance, an instance freed after an error.
    run.system.free_state(state);
    drop(run);
    drop(fresh); // with `copy` still allocated
    between.system.free_state(mid);
    drop(between);
    let broken = Instance::new::<MotionSystemFmu>(system, "system-after-error");
    refused(broken.do_step(0.0, 0.001), "step before initialization");
    drop(broken);
    let spare = Instance::new::<MotionSystemFmu>(system, "system-unused");
    drop(spare);
    let _ = first;

    // 6. The error paths.
    system_refused_calls(system, plant, &bytes);
    system_error_and_step_failed_states(system);
    let sink = LogSink::default();
    let callbacks = capturing_callbacks(&sink);
    let plant_guid = std::ffi::CString::new(plant.guid_of::<PlantFmu>()).unwrap();
    unsafe {
        for (name, guid) in [
            (c"wrong-guid".as_ptr(), c"{0}".as_ptr()),
            (c"plant-guid".as_ptr(), plant_guid.as_ptr()),
            (ptr::null(), plant_guid.as_ptr()),
        ] {
            let c = (system.instantiate)(name, 1, guid, ptr::null(), &callbacks, 0, 1);
            assert!(c.is_null());
        }
    }
    assert_eq!(sink.lines.lock().unwrap().len(), 3);
}

fn system_refused_calls(system: &Library, plant: &Library, bytes: &[u8]) {
    let mut run = SystemRun::new(system, 1, "system-errors");
    run_system(&mut run, 100);
    let s = &run.system;
    let t = run.step_index as f64 * run.step_size;
    let roll_ref = value_references::<MotionSystemFmu>(&["roll_ref"]);
    let mode = value_references::<MotionSystemFmu>(&["mode"]);
    let q = value_references::<MotionSystemFmu>(&["q[1]"]);
    refused(s.set_real(&roll_ref, &[f64::NAN]), "NaN reference");
    refused(s.set_real(&q, &[0.1]), "an output set");
    refused(s.set_real(&[10_000], &[0.0]), "unknown value reference");
    refused(s.set_integer(&roll_ref, &[1]), "Real as Integer");
    refused(
        s.set_integer(&mode, &[2]),
        "fixed mode after initialization",
    );
    refused(
        s.set_debug_logging(true, &["logEvents", "bogus"]),
        "unknown category",
    );
    refused(s.do_step(0.0, 0.001), "wrong communication point");
    refused(s.do_step(t, f64::NAN), "NaN step");
    refused(s.do_step(t, 1e9), "1e9 s step");
    // Damaged, truncated, foreign and crafted bytes; into a new state and over an old one.
    let other = Instance::initialized::<PlantFmu>(plant, "system-errors-plant", |_| {});
    let plant_state = other.get_state();
    let plant_bytes = other.serialize(plant_state);
    let mut slot = s.get_state();
    let mut flipped = bytes.to_vec();
    flipped[bytes.len() / 2] ^= 4;
    for bad in [
        &bytes[..40],
        &bytes[..bytes.len() - 1],
        &flipped[..],
        &plant_bytes,
    ] {
        refused(s.deserialize(bad).err().unwrap_or(OK), "bad bytes");
        let status =
            unsafe { (system.deserialize)(s.component, bad.as_ptr().cast(), bad.len(), &mut slot) };
        refused(status, "bad bytes over a state");
    }
    // Crafted: payload windows replaced with the checksum recomputed; refused or accepted
    // (and then restored and stepped), never leaked.
    let end = bytes.len() - 8;
    for at in [60, 200, bytes.len() / 2, end - 16] {
        for value in [-1.0f64, f64::NAN, 1e300] {
            let mut crafted = bytes.to_vec();
            crafted[at..at + 8].copy_from_slice(&value.to_le_bytes());
            let checksum = fnv1a64(&crafted[..end]);
            crafted[end..].copy_from_slice(&checksum.to_le_bytes());
            let probe = Instance::new::<MotionSystemFmu>(system, "system-crafted");
            if let Ok(restored) = probe.deserialize(&crafted) {
                if probe.set_state(restored) == OK {
                    let time = probe.last_successful_time().unwrap_or(0.0);
                    let _ = probe.do_step(time, 0.01);
                }
                probe.free_state(restored);
            }
            drop(probe);
        }
    }
    // Foreign states: the plant's state given to the MotionSystem, a freed one.
    refused(s.set_state(plant_state), "the plant's state");
    let freed = s.get_state();
    s.free_state(freed);
    refused(s.set_state(freed), "freed state");
    // A state overwritten in place by fmi2GetFMUstate.
    let component = s.component;
    run_system(&mut run, 10);
    let mut again = slot;
    assert_eq!(unsafe { (system.get_fmu_state)(component, &mut again) }, OK);
    assert_eq!(again, slot);
    run_system(&mut run, 10);
    other.free_state(plant_state);
    // `slot` is left for fmi2FreeInstance.
}

fn system_error_and_step_failed_states(system: &Library) {
    // Error: an invalid parameter at fmi2ExitInitializationMode (stroke 0: inside the declared
    // min = 0, refused by the model's "> 0"); then reset and run.
    let c = Instance::new::<MotionSystemFmu>(system, "system-error-state");
    let stroke = value_references::<MotionSystemFmu>(&["stroke"]);
    let mode = value_references::<MotionSystemFmu>(&["mode"]);
    unsafe {
        assert_eq!((system.enter_initialization_mode)(c.component), OK);
        refused(c.set_integer(&mode, &[4]), "mode 4");
        assert_eq!(c.set_real(&stroke, &[0.0]), OK);
        refused(
            (system.exit_initialization_mode)(c.component),
            "invalid stroke",
        );
        let in_error = c.get_state();
        let bytes = c.serialize(in_error);
        assert!(c.deserialize(&bytes).is_ok());
        assert_eq!((system.reset)(c.component), OK);
        assert_eq!((system.enter_initialization_mode)(c.component), OK);
        assert_eq!((system.exit_initialization_mode)(c.component), OK);
        let status = c.do_step(0.0, 0.06);
        assert!(status == OK || status == WARNING, "after reset: {status}");
    }
    drop(c);
    // StepFailed: the plant's geometry whose strokes have no pose, and references the
    // controller chases into it.
    let geometry = value_references::<MotionSystemFmu>(&[
        "base_radius",
        "platform_radius",
        "l_min",
        "home_stroke",
        "initial_stroke[1]",
        "initial_stroke[2]",
        "initial_stroke[3]",
    ]);
    let references = value_references::<MotionSystemFmu>(&["roll_ref", "pitch_ref"]);
    let s = Instance::initialized::<MotionSystemFmu>(system, "system-step-failed", |s| {
        assert_eq!(
            s.set_real(&geometry, &[1.0, 0.1, 0.5, 0.45, 0.45, 0.45, 0.45]),
            OK
        );
    });
    s.set_debug_logging(true, &[]);
    assert_eq!(s.set_real(&references, &[0.6, -0.6]), OK);
    let mut good: FmuState = ptr::null_mut();
    let mut status = OK;
    let mut k = 0;
    while (status == OK || status == WARNING) && k < 1000 {
        assert_eq!(
            unsafe { (system.get_fmu_state)(s.component, &mut good) },
            OK
        );
        status = s.do_step(k as f64 * 0.01, 0.01);
        k += 1;
    }
    assert_eq!(status, DISCARD, "the MotionSystem step never failed");
    assert_eq!(s.set_state(good), OK);
    assert_eq!(unsafe { (system.terminate)(s.component) }, OK);
    drop(s);
}

fn refused(status: i32, what: &str) {
    assert_eq!(status, ERROR, "{what} was not refused");
}

fn refused_calls(
    plant: &Library,
    controller: &Library,
    plant_bytes: &[u8],
    controller_bytes: &[u8],
) {
    let mut sim = CoSimulation::new(plant, controller, 2, "errors");
    run(&mut sim, 100);
    let p = &sim.plant;
    let u = value_references::<PlantFmu>(&["u[1]"]);
    refused(p.set_real(&u, &[f64::NAN]), "NaN input");
    refused(p.set_real(&[10_000], &[0.0]), "unknown value reference");
    refused(p.set_integer(&u, &[1]), "Real as Integer");
    refused(
        p.set_debug_logging(true, &["logEvents", "bogus"]),
        "unknown category",
    );
    refused(p.do_step(0.0, 0.001), "wrong communication point");
    refused(
        p.do_step(sim.step_index as f64 * 0.001, f64::NAN),
        "NaN step",
    );
    refused(
        sim.controller.do_step(sim.step_index as f64 * 0.001, 1e9),
        "1e9 s controller step",
    );
    // Damaged, truncated, foreign and crafted bytes; into a new state and over an old one.
    let mut slot = p.get_state();
    let mut crafted = controller_bytes.to_vec();
    crafted[200..208].copy_from_slice(&(-1.0f64).to_le_bytes());
    let end = crafted.len() - 8;
    let checksum = fnv1a64(&crafted[..end]);
    crafted[end..].copy_from_slice(&checksum.to_le_bytes());
    let mut flipped = plant_bytes.to_vec();
    flipped[100] ^= 4;
    for bytes in [&plant_bytes[..40], &flipped[..], controller_bytes] {
        refused(p.deserialize(bytes).err().unwrap_or(OK), "bad bytes");
        let status = unsafe {
            (plant.deserialize)(p.component, bytes.as_ptr().cast(), bytes.len(), &mut slot)
        };
        refused(status, "bad bytes over a state");
    }
    let _ = sim
        .controller
        .deserialize(&crafted)
        .map(|s| sim.controller.free_state(s));
    // Foreign states: the controller's state given to the plant, a freed one.
    let foreign = sim.controller.get_state();
    refused(p.set_state(foreign), "foreign state");
    let freed = p.get_state();
    p.free_state(freed);
    refused(p.set_state(freed), "freed state");
    // A state overwritten in place by fmi2GetFMUstate.
    let component = p.component;
    run(&mut sim, 10);
    let mut again = slot;
    assert_eq!(unsafe { (plant.get_fmu_state)(component, &mut again) }, OK);
    assert_eq!(again, slot);
    run(&mut sim, 10);
    sim.controller.free_state(foreign);
    // `slot` is left for fmi2FreeInstance.
}

fn error_and_step_failed_states(plant: &Library, controller: &Library) {
    // Error: an invalid parameter at fmi2ExitInitializationMode; then reset and run.
    let c = Instance::new::<ControllerFmu>(controller, "error-state");
    let t_outer = value_references::<ControllerFmu>(&["T_outer"]);
    unsafe {
        assert_eq!((controller.enter_initialization_mode)(c.component), OK);
        assert_eq!(c.set_real(&t_outer, &[0.0015]), OK);
        refused(
            (controller.exit_initialization_mode)(c.component),
            "invalid T_outer",
        );
        let in_error = c.get_state();
        let bytes = c.serialize(in_error);
        assert!(c.deserialize(&bytes).is_ok());
        assert_eq!((controller.reset)(c.component), OK);
        assert_eq!((controller.enter_initialization_mode)(c.component), OK);
        assert_eq!((controller.exit_initialization_mode)(c.component), OK);
        // A step longer than T_inner warns (once) that the joint loops close through the
        // master.
        let status = c.do_step(0.0, 0.06);
        assert!(status == OK || status == WARNING, "after reset: {status}");
    }
    drop(c);
    // StepFailed: a geometry whose strokes have no pose, full opposite commands.
    let geometry = value_references::<PlantFmu>(&[
        "base_radius",
        "platform_radius",
        "l_min",
        "home_stroke",
        "initial_stroke[1]",
        "initial_stroke[2]",
        "initial_stroke[3]",
    ]);
    let u = value_references::<PlantFmu>(&["u[1]", "u[2]", "u[3]"]);
    let p = Instance::initialized::<PlantFmu>(plant, "step-failed", |p| {
        assert_eq!(
            p.set_real(&geometry, &[1.0, 0.1, 0.5, 0.45, 0.45, 0.45, 0.45]),
            OK
        );
    });
    p.set_debug_logging(true, &[]);
    assert_eq!(p.set_real(&u, &[-5.0, 5.0, 5.0]), OK);
    let mut good: FmuState = ptr::null_mut();
    let mut status = OK;
    let mut k = 0;
    while status == OK && k < 1000 {
        assert_eq!(unsafe { (plant.get_fmu_state)(p.component, &mut good) }, OK);
        status = p.do_step(k as f64 * 0.001, 0.001);
        k += 1;
    }
    assert_eq!(status, DISCARD, "the plant step never failed");
    assert_eq!(p.set_state(good), OK);
    assert_eq!(unsafe { (plant.terminate)(p.component) }, OK);
    drop(p);
}

fn failed_instantiations(plant: &Library) {
    let sink = LogSink::default();
    let callbacks = capturing_callbacks(&sink);
    let guid = plant.guid_of::<PlantFmu>();
    let guid = std::ffi::CString::new(guid).unwrap();
    unsafe {
        for (name, guid) in [
            (c"wrong-guid".as_ptr(), c"{0}".as_ptr()),
            (ptr::null(), guid.as_ptr()),
            (c"no-guid".as_ptr(), ptr::null()),
        ] {
            let c = (plant.instantiate)(name, 1, guid, ptr::null(), &callbacks, 0, 1);
            assert!(c.is_null());
        }
        // No callbacks, no resource location: works, logs nothing.
        let c = (plant.instantiate)(
            c"silent".as_ptr(),
            1,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!((plant.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((plant.enter_initialization_mode)(c), OK);
        assert_eq!((plant.exit_initialization_mode)(c), OK);
        assert_eq!((plant.do_step)(c, 0.0, 0.001, 1), OK);
        (plant.free_instance)(c);
    }
    assert_eq!(sink.lines.lock().unwrap().len(), 3);
}
