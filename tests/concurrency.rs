//! Eight threads, each co-simulating its own plant and controller through the C functions
//! of the one loaded library, give results bit-identical to a single-threaded run: the FMUs
//! share no state between instances. The same for eight threads each running its own
//! MotionSystem instance (plant and controller inside one FMU) through one loaded library,
//! and for eight threads each running its own MotionCueing instance, or its own CueingChain
//! (MotionCueing and MotionSystem inside one FMU), with either cueing algorithm.

#[path = "support/fmi_host.rs"]
mod fmi_host;

use fmi_host::{
    assert_cueing_worked, ChainRow, CoSimulation, CueingRow, CueingRun, Library, Row, SystemRun,
    ALGORITHMS, CUEING_OUTPUTS,
};

#[path = "support/threads.rs"]
mod threads;

use threads::{references, threads_match_solo, STEPS};

fn run(plant: &Library, controller: &Library, mode: i32, name: &str) -> Vec<Row> {
    let mut sim = CoSimulation::new(plant, controller, mode, name);
    references(mode).map(|r| sim.step(r)).collect()
}

fn run_system(system: &Library, mode: i32, name: &str) -> Vec<Row> {
    let mut run = SystemRun::new(system, mode, name);
    references(mode).map(|r| run.step(r)).collect()
}

#[test]
fn eight_threads_match_a_single_threaded_run_bit_for_bit() {
    let plant = Library::plant();
    let controller = Library::controller();
    threads_match_solo("plant and controller", |mode, name| {
        run(&plant, &controller, mode, name)
    });
}

#[test]
fn eight_motion_system_threads_match_a_single_threaded_run_bit_for_bit() {
    let system = Library::motion_system();
    let solo = threads_match_solo("MotionSystem", |mode, name| run_system(&system, mode, name));
    // And the single-threaded runs are the two-FMU loop's (at h = T_inner the one FMU is
    // that master loop), so the threads did not all go wrong the same way.
    let (plant, controller) = (Library::plant(), Library::controller());
    for (mode, rows) in (1..=3).zip(&solo) {
        assert!(
            rows == &run(&plant, &controller, mode, "pair"),
            "mode {mode}: the MotionSystem differs from the two-FMU loop"
        );
    }
}

/// MotionCueing with `algorithm` over the vehicle profile from 12 s (where the workspace
/// guard starts to work), at a communication step the "mode" picks: 1 ms, 10 ms (ten samples
/// a step) or 2.5 ms (communication points between samples).
fn run_cueing(cueing: &Library, algorithm: i32, mode: i32, name: &str) -> Vec<CueingRow> {
    let mut run = CueingRun::with_algorithm(cueing, name, algorithm);
    run.step_size = [0.001, 0.01, 0.0025][(mode - 1) as usize];
    run.profile_start = 12.0;
    (0..STEPS).map(|_| run.step()).collect()
}

#[test]
fn eight_motion_cueing_threads_match_a_single_threaded_run_bit_for_bit() {
    let cueing = Library::motion_cueing();
    for algorithm in ALGORITHMS {
        let solo = threads_match_solo(
            &format!("MotionCueing, algorithm {algorithm}"),
            |mode, name| run_cueing(&cueing, algorithm, mode, name),
        );
        for (mode, rows) in (1..=3).zip(&solo) {
            assert_cueing_worked(algorithm, mode, rows);
        }
    }
}

/// The CueingChain as [`run_cueing`] runs MotionCueing.
fn run_chain(chain: &Library, algorithm: i32, mode: i32, name: &str) -> Vec<ChainRow> {
    let mut run = CueingRun::chain(chain, name, algorithm);
    run.step_size = [0.001, 0.01, 0.0025][(mode - 1) as usize];
    run.profile_start = 12.0;
    (0..STEPS).map(|_| run.step()).collect()
}

#[test]
fn eight_cueing_chain_threads_match_a_single_threaded_run_bit_for_bit() {
    let chain = Library::cueing_chain();
    let cueing = Library::motion_cueing();
    for algorithm in ALGORITHMS {
        let solo = threads_match_solo(
            &format!("CueingChain, algorithm {algorithm}"),
            |mode, name| run_chain(&chain, algorithm, mode, name),
        );
        for (mode, rows) in (1..=3).zip(&solo) {
            assert_cueing_worked(algorithm, mode, rows);
            // The chain's cueing is MotionCueing's step, its references fed at every sample:
            // its outputs are the MotionCueing FMU's, so the threads did not all go wrong the
            // same way.
            let alone = run_cueing(&cueing, algorithm, mode, "alone");
            let n = CUEING_OUTPUTS.len();
            assert!(
                rows.iter().zip(&alone).all(|(c, m)| c[..n] == m[..]),
                "algorithm {algorithm}, mode {mode}: the chain's cueing differs from MotionCueing"
            );
            // And the platform followed the references.
            assert!(
                rows.iter().any(|r| r[n + 1].abs() > 1e-3),
                "algorithm {algorithm}, mode {mode}: the platform never pitched"
            );
        }
    }
}
