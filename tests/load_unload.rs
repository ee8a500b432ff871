//! Nothing an FMU library builds at run time outlives it: 2,000 load/unload cycles of each
//! of the eight libraries (four FMI 2.0, four FMI 3.0) in one process leave the resident memory within 1 MB (a table
//! built into a static once per load grew it by ~21 KB per cycle, 43 MB over 2,000, for
//! MotionSystem). `scripts/memcheck` runs one cycle of each under valgrind, which must
//! report nothing lost.
#![cfg(target_os = "linux")]

#[path = "support/fmi_host.rs"]
mod fmi_host;
#[path = "support/load_unload.rs"]
mod load_unload;

use load_unload::{cycle, is_loaded, resident_growth, subjects};

const CYCLES: usize = 2_000;
const LIMIT: i64 = 1 << 20;

/// One test, not two: a test running beside it in the same process would move its
/// resident memory.
#[test]
fn two_thousand_load_unload_cycles_leave_less_than_a_megabyte() {
    let subjects = subjects();
    for subject in &subjects {
        cycle(subject);
        assert!(
            !is_loaded(&subject.path),
            "{} stays mapped after dlclose, so its cycles would show nothing it leaves",
            subject.model
        );
    }
    let growths: Vec<(&str, i64)> = subjects
        .iter()
        .map(|subject| (subject.model.as_str(), resident_growth(subject, CYCLES)))
        .collect();
    for (model, growth) in &growths {
        eprintln!(
            "{model}: {CYCLES} cycles, resident growth {growth} bytes ({:.1} bytes/cycle)",
            *growth as f64 / CYCLES as f64
        );
    }
    for (model, growth) in growths {
        assert!(
            growth < LIMIT,
            "{model}: {CYCLES} load/unload cycles grew the resident memory by {growth} bytes"
        );
    }
}
