//! The eight-threads check shared by the FMI 2.0 and FMI 3.0 concurrency tests: a run per
//! mode on this thread, then eight runs at once on eight threads, each of which must equal
//! the single-threaded run of its mode bit for bit.
#![allow(dead_code)]

use pneumatic_platform::closed_loop::Run;

/// Communication steps per run.
pub const STEPS: usize = 3000;
/// The mode of each of the eight threads.
pub const MODES: [i32; 8] = [1, 2, 3, 2, 1, 3, 2, 3];

/// The platform references of `mode`'s run at 1 ms (the sine in mode 3, the pulse else).
pub fn references(mode: i32) -> impl Iterator<Item = [f64; 3]> {
    let run = if mode == 3 { Run::Sine } else { Run::Pulse };
    (0..STEPS).map(move |k| run.reference(k as f64 * 0.001).to_array())
}

/// `run(mode, name)` once per mode on this thread, then on eight threads at once: each
/// thread's rows equal the single-threaded ones of its mode. Returns the single-threaded
/// runs of modes 1, 2 and 3.
pub fn threads_match_solo<T: PartialEq + Send>(
    what: &str,
    run: impl Fn(i32, &str) -> Vec<T> + Sync,
) -> Vec<Vec<T>> {
    let solo: Vec<Vec<T>> = [1, 2, 3].iter().map(|&m| run(m, "solo")).collect();
    let threaded: Vec<Vec<T>> = std::thread::scope(|scope| {
        let handles: Vec<_> = MODES
            .iter()
            .enumerate()
            .map(|(i, &mode)| {
                let run = &run;
                scope.spawn(move || run(mode, &format!("thread-{i}")))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, rows) in threaded.iter().enumerate() {
        let expected = &solo[(MODES[i] - 1) as usize];
        assert!(
            rows == expected,
            "{what}: thread {i} (mode {}) differs from the single-threaded run",
            MODES[i]
        );
    }
    solo
}
