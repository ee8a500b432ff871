//! The FMI 3.0 counterpart of `abi_memcheck`: runs through the `*_fmi3` libraries' C
//! functions, with FMU-state capture, restore, serialization and frees in several orders,
//! then error paths (unknown value references, wrong `nValues`, NULL arrays, damaged and
//! foreign serialized states, NULL fmi3DoStep outputs, a wrong instantiation token, a
//! discarded-free Error state): the workload `scripts/memcheck` runs under valgrind memcheck
//! (0 errors, 0 bytes definitely lost). The plant and controller pair at 1 ms, the
//! MotionSystem at 10 ms, MotionCueing and the CueingChain at 10 ms (predictive cueing over a
//! tenth of that time: its QP solves are slow under valgrind).
//!
//! It checks its own results, so a memcheck run that "passes" on a broken FMU cannot hide
//! it: restored and deserialized runs repeat the original bit for bit, every refused call is
//! refused.
//!
//! Usage: `abi3_memcheck [steps]` (default: the 26 s pulse run at 1 ms, 26,000 steps; the
//! 10 ms runs take steps / 10).

#[path = "../tests/support/fmi3_host.rs"]
mod fmi3_host;
#[path = "../tests/support/fmi_host.rs"]
mod fmi_host;

use std::ffi::CString;
use std::ptr;

use fmi3_host::{CoSimulation3, CueingRun3, Instance3, Library3, SystemRun3};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::fmi::fmi3::types::{Fmi3Status, FMI3_FALSE};

fn reference(k: u64, h: f64) -> [f64; 3] {
    Run::Pulse.reference(k as f64 * h).to_array()
}

fn refused(status: Fmi3Status, what: &str) {
    assert_eq!(status, Fmi3Status::Error, "{what} was not refused");
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(Run::Pulse.steps(0.001));
    let (plant, controller) = (Library3::plant(), Library3::controller());

    // 1. The pair: a state at one third, the rest, then restore and repeat bit for bit; the
    //    same from serialized bytes.
    let mut sim = CoSimulation3::new(&plant, &controller, 2, "memcheck3");
    for _ in 0..steps / 3 {
        let k = sim.step_index;
        sim.step(reference(k, 0.001));
    }
    let states = [sim.plant.get_state(), sim.controller.get_state()];
    let at = sim.step_index;
    let run = |sim: &mut CoSimulation3| -> Vec<[f64; 12]> {
        (0..steps - steps / 3)
            .map(|_| {
                let k = sim.step_index;
                sim.step(reference(k, 0.001))
            })
            .collect()
    };
    let original = run(&mut sim);
    assert_eq!(sim.plant.set_state(states[0]), Fmi3Status::Ok);
    assert_eq!(sim.controller.set_state(states[1]), Fmi3Status::Ok);
    sim.step_index = at;
    assert!(run(&mut sim) == original, "restored pair run differs");
    let bytes = [
        sim.plant.serialize(states[0]),
        sim.controller.serialize(states[1]),
    ];
    let mut copies = [
        sim.plant.deserialize(&bytes[0]).expect("plant bytes"),
        sim.controller
            .deserialize(&bytes[1])
            .expect("controller bytes"),
    ];
    assert_eq!(sim.plant.set_state(copies[0]), Fmi3Status::Ok);
    assert_eq!(sim.controller.set_state(copies[1]), Fmi3Status::Ok);
    sim.step_index = at;
    assert!(run(&mut sim) == original, "deserialized pair run differs");
    // Frees in both orders; the plant's original state is left to fmi3FreeInstance.
    assert_eq!(sim.controller.free_state(&mut copies[1]), Fmi3Status::Ok);
    assert_eq!(sim.plant.free_state(&mut copies[0]), Fmi3Status::Ok);
    let mut controller_state = states[1];
    assert_eq!(
        sim.controller.free_state(&mut controller_state),
        Fmi3Status::Ok
    );
    error_paths(&sim.plant, &bytes[1]);
    drop(sim);

    // 2. MotionSystem at 10 ms, with a state held over the free.
    let system = Library3::motion_system();
    let mut run = SystemRun3::new(&system, 2, "memcheck3-system");
    run.step_size = 0.01;
    for _ in 0..steps / 10 {
        let k = run.step_index;
        run.step(reference(k, 0.01));
    }
    let held = run.system.get_state();
    let bytes = run.system.serialize(held);
    assert!(run.system.deserialize(&bytes[..bytes.len() / 2]).is_err());
    drop(run);

    // 3. MotionCueing, then the CueingChain (MotionCueing and MotionSystem in one FMU), at
    // 10 ms, with either algorithm (1 the washout, 2 predictive cueing).
    let cueing = Library3::motion_cueing();
    let chain = Library3::cueing_chain();
    for algorithm in [1, 2] {
        // Predictive cueing: a tenth as many steps (its QP every 10 ms is slow under valgrind).
        let cueing_steps = if algorithm == 1 {
            steps / 10
        } else {
            steps / 100
        };
        let run = CueingRun3::with_algorithm(&cueing, "memcheck3-cueing", algorithm);
        restore_repeats(run, cueing_steps, algorithm);
        let run = CueingRun3::chain(&chain, "memcheck3-chain", algorithm);
        restore_repeats(run, cueing_steps, algorithm);
    }

    // 4. A wrong instantiation token, no log callback: NULL, nothing kept.
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let none = unsafe {
        (system.instantiate)(
            c"wrong".as_ptr(),
            wrong.as_ptr(),
            ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            ptr::null(),
        )
    };
    assert!(none.is_null(), "a wrong token was accepted");
    println!("abi3_memcheck: {steps} pair steps, {} MotionSystem, MotionCueing and CueingChain steps: all checks passed", steps / 10);
}

/// `steps` steps of `run` at 10 ms, then its state captured, serialized, deserialized and
/// restored: five steps from the copy and from the restored state repeat bit for bit; every
/// state freed.
fn restore_repeats<const N: usize>(mut run: CueingRun3<N>, steps: usize, algorithm: i32) {
    run.step_size = 0.01;
    for _ in 0..steps {
        run.step();
    }
    let mut state = run.cueing.get_state();
    let bytes = run.cueing.serialize(state);
    let mut copy = run.cueing.deserialize(&bytes).expect("cueing bytes");
    assert_eq!(run.cueing.set_state(copy), Fmi3Status::Ok);
    let k = run.step_index;
    let after: Vec<_> = (0..5).map(|_| run.step()).collect();
    assert_eq!(run.cueing.set_state(state), Fmi3Status::Ok);
    run.step_index = k;
    let again: Vec<_> = (0..5).map(|_| run.step()).collect();
    assert!(
        after == again,
        "algorithm {algorithm}: restored run differs"
    );
    assert_eq!(run.cueing.free_state(&mut state), Fmi3Status::Ok);
    assert_eq!(run.cueing.free_state(&mut copy), Fmi3Status::Ok);
}

/// Refused calls on a live plant instance: each must be an error and leave nothing behind.
fn error_paths(plant: &Instance3, foreign_bytes: &[u8]) {
    let i = plant.instance;
    let l = plant.library;
    let mut values = [0.0; 4];
    unsafe {
        refused(
            (l.get_float64)(i, [u32::MAX].as_ptr(), 1, values.as_mut_ptr(), 1),
            "unknown vr",
        );
        refused(
            (l.get_float64)(i, [0].as_ptr(), 1, values.as_mut_ptr(), 4),
            "wrong nValues",
        );
        refused(
            (l.set_float64)(i, ptr::null(), 2, values.as_ptr(), 2),
            "NULL valueReferences",
        );
        refused(
            (l.do_step)(
                i,
                0.0,
                0.001,
                FMI3_FALSE,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            "NULL fmi3DoStep outputs",
        );
    }
    assert!(
        plant.deserialize(foreign_bytes).is_err(),
        "the controller's bytes were accepted"
    );
    // A state left to fmi3FreeInstance.
    let mut damaged = plant.serialize(plant.get_state());
    let at = damaged.len() / 3;
    damaged[at] ^= 0x40;
    assert!(
        plant.deserialize(&damaged).is_err(),
        "damaged bytes were accepted"
    );
}
