//! Load/unload cycles of the eight FMU libraries, four FMI 2.0 and four FMI 3.0 (dlopen,
//! fmi2Instantiate or fmi3InstantiateCoSimulation, one initialized step, free, dlclose), as a master that loads an FMU once per run does: the
//! workload `scripts/memcheck` runs under valgrind with one cycle each, where everything a
//! library allocated must be freed by the time it is closed (0 bytes definitely or
//! indirectly lost). `tests/load_unload.rs` runs 2,000 cycles of each and bounds the
//! resident growth.
//!
//! Usage: `load_unload [cycles]` (default 1); prints each library's resident growth over
//! its cycles after the first.

#[cfg(target_os = "linux")]
#[path = "../tests/support/fmi_host.rs"]
mod fmi_host;
#[cfg(target_os = "linux")]
#[path = "../tests/support/load_unload.rs"]
mod load_unload;

#[cfg(target_os = "linux")]
fn main() {
    let cycles: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("cycles: a whole number"))
        .unwrap_or(1);
    for subject in load_unload::subjects() {
        // The first cycle fills the loader's and the allocator's caches: the growth is
        // counted from after it.
        load_unload::cycle(&subject);
        let before = load_unload::resident_bytes();
        for _ in 1..cycles {
            load_unload::cycle(&subject);
        }
        let growth = load_unload::resident_bytes() as i64 - before as i64;
        assert!(
            !load_unload::is_loaded(&subject.path),
            "{} stays mapped after dlclose",
            subject.model
        );
        if cycles > 1 {
            println!(
                "{}: {cycles} load/unload cycles, resident growth after the first {growth} bytes",
                subject.model
            );
        } else {
            println!("{}: one load/unload cycle", subject.model);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn main() {
    eprintln!("load_unload runs on Linux only (dlclose, /proc/self/statm)");
}
