//! FMI 3.0 counterpart of tests/concurrency.rs: eight threads, each running its own FMI 3.0
//! instance(s) through the C functions of the one loaded `*_fmi3` library, give results
//! bit-identical to a single-threaded run (the FMUs share no state between instances); for
//! the plant and controller pair, MotionSystem, MotionCueing and CueingChain. And the single-threaded
//! FMI 3.0 runs equal the FMI 2.0 libraries' runs of the same models bit for bit, so the
//! threads did not all go wrong the same way, and both standards compute the same numbers.

#[path = "support/fmi3_host.rs"]
mod fmi3_host;
#[path = "support/fmi_host.rs"]
mod fmi_host;
#[path = "support/threads.rs"]
mod threads;

use fmi3_host::{CoSimulation3, CueingRun3, Library3, SystemRun3};
use fmi_host::{
    assert_cueing_worked, ChainRow, CoSimulation, CueingRow, CueingRun, Library, Row, SystemRun,
    ALGORITHMS,
};
use threads::{references, threads_match_solo, STEPS};

fn run_pair(plant: &Library3, controller: &Library3, mode: i32, name: &str) -> Vec<Row> {
    let mut sim = CoSimulation3::new(plant, controller, mode, name);
    references(mode).map(|r| sim.step(r)).collect()
}

fn run_system(system: &Library3, mode: i32, name: &str) -> Vec<Row> {
    let mut run = SystemRun3::new(system, mode, name);
    references(mode).map(|r| run.step(r)).collect()
}

/// As tests/concurrency.rs: from 12 s of the vehicle profile, at 1 ms, 10 ms or 2.5 ms.
const CUEING_STEPS: [f64; 3] = [0.001, 0.01, 0.0025];

fn run_cueing(cueing: &Library3, algorithm: i32, mode: i32, name: &str) -> Vec<CueingRow> {
    let mut run = CueingRun3::with_algorithm(cueing, name, algorithm);
    run.step_size = CUEING_STEPS[(mode - 1) as usize];
    run.profile_start = 12.0;
    (0..STEPS).map(|_| run.step()).collect()
}

#[test]
fn eight_fmi3_pair_threads_match_a_single_threaded_run_and_fmi2() {
    let (plant, controller) = (Library3::plant(), Library3::controller());
    let solo = threads_match_solo("FMI 3 plant and controller", |mode, name| {
        run_pair(&plant, &controller, mode, name)
    });
    let (plant2, controller2) = (Library::plant(), Library::controller());
    for (mode, rows) in (1..=3).zip(&solo) {
        let mut sim = CoSimulation::new(&plant2, &controller2, mode, "fmi2");
        let fmi2: Vec<Row> = references(mode).map(|r| sim.step(r)).collect();
        assert!(rows == &fmi2, "mode {mode}: FMI 3 pair differs from FMI 2");
    }
}

#[test]
fn eight_fmi3_motion_system_threads_match_a_single_threaded_run_and_fmi2() {
    let system = Library3::motion_system();
    let solo = threads_match_solo("FMI 3 MotionSystem", |mode, name| {
        run_system(&system, mode, name)
    });
    let system2 = Library::motion_system();
    for (mode, rows) in (1..=3).zip(&solo) {
        let mut run = SystemRun::new(&system2, mode, "fmi2");
        let fmi2: Vec<Row> = references(mode).map(|r| run.step(r)).collect();
        assert!(
            rows == &fmi2,
            "mode {mode}: FMI 3 MotionSystem differs from FMI 2"
        );
    }
}

#[test]
fn eight_fmi3_motion_cueing_threads_match_a_single_threaded_run_and_fmi2() {
    let cueing = Library3::motion_cueing();
    let cueing2 = Library::motion_cueing();
    for algorithm in ALGORITHMS {
        let solo = threads_match_solo(
            &format!("FMI 3 MotionCueing, algorithm {algorithm}"),
            |mode, name| run_cueing(&cueing, algorithm, mode, name),
        );
        for (mode, rows) in (1..=3).zip(&solo) {
            assert_cueing_worked(algorithm, mode, rows);
            let mut run = CueingRun::with_algorithm(&cueing2, "fmi2", algorithm);
            run.step_size = CUEING_STEPS[(mode - 1) as usize];
            run.profile_start = 12.0;
            let fmi2: Vec<CueingRow> = (0..STEPS).map(|_| run.step()).collect();
            assert!(
                rows == &fmi2,
                "algorithm {algorithm}, mode {mode}: FMI 3 MotionCueing differs from FMI 2"
            );
        }
    }
}

fn run_chain(chain: &Library3, algorithm: i32, mode: i32, name: &str) -> Vec<ChainRow> {
    let mut run = CueingRun3::chain(chain, name, algorithm);
    run.step_size = CUEING_STEPS[(mode - 1) as usize];
    run.profile_start = 12.0;
    (0..STEPS).map(|_| run.step()).collect()
}

#[test]
fn eight_fmi3_cueing_chain_threads_match_a_single_threaded_run_and_fmi2() {
    let chain = Library3::cueing_chain();
    let chain2 = Library::cueing_chain();
    for algorithm in ALGORITHMS {
        let solo = threads_match_solo(
            &format!("FMI 3 CueingChain, algorithm {algorithm}"),
            |mode, name| run_chain(&chain, algorithm, mode, name),
        );
        for (mode, rows) in (1..=3).zip(&solo) {
            assert_cueing_worked(algorithm, mode, rows);
            let mut run = CueingRun::chain(&chain2, "fmi2", algorithm);
            run.step_size = CUEING_STEPS[(mode - 1) as usize];
            run.profile_start = 12.0;
            let fmi2: Vec<ChainRow> = (0..STEPS).map(|_| run.step()).collect();
            assert!(
                rows == &fmi2,
                "algorithm {algorithm}, mode {mode}: FMI 3 CueingChain differs from FMI 2"
            );
        }
    }
}
