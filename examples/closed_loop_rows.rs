//! Runs the cross-platform cases (`tests/support/platform_runs.rs`: the pulse run through
//! the two-FMU loop and MotionSystem, every mode, with and without noise, and MotionCueing)
//! against the FMU libraries in one directory and writes each case's values, as raw f64
//! bits, to `<out>/<case>.bin`.
//!
//! It exists for the binaries that cannot be loaded into the test process: cross-compiled
//! for x86_64-pc-windows-gnu and run under wine (FMI 2 win64, FMI 3 x86_64-windows), and for
//! aarch64-unknown-linux-gnu and run under qemu-aarch64 (FMI 3 aarch64-linux), by
//! `tests/platforms_closed_loop.rs`, which compares the files with the same cases run in
//! process against x86_64 Linux. A program of its own rather than a cross-compiled test,
//! because the comparison needs both platforms' results in one place.
//!
//! Usage: `closed_loop_rows [--fmi3] <binaries dir> <out dir>`, the binaries named as in an
//! FMU (`PneumaticPlatform.dll`, …); with `--fmi3` they are FMI 3 binaries, each with its
//! modelDescription.xml beside it as `<identifier>.xml` (for the instantiation token). A
//! failed run panics, naming the case.

#[path = "../tests/support/fmi3_packaged_host.rs"]
mod fmi3_host;
#[path = "../tests/support/fmi_host.rs"]
mod fmi_host;
#[path = "../tests/support/platform_runs.rs"]
mod platform_runs;
#[path = "../tests/support/platform_runs_fmi3.rs"]
mod platform_runs_fmi3;

use std::path::PathBuf;

use platform_runs::{encode, run, Case, Libraries};
use platform_runs_fmi3::{run_fmi3, Fmi3Libraries};

fn main() {
    let mut args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let fmi3 = args.first().is_some_and(|a| a.as_os_str() == "--fmi3");
    if fmi3 {
        args.remove(0);
    }
    let [binaries, out] = args.as_slice() else {
        eprintln!("usage: closed_loop_rows [--fmi3] <binaries dir> <out dir>");
        std::process::exit(2);
    };
    if let Err(e) = std::fs::create_dir_all(out) {
        eprintln!("closed_loop_rows: cannot create {}: {e}", out.display());
        std::process::exit(1);
    }
    let mut runner: Box<dyn FnMut(Case) -> Vec<f64>> = if fmi3 {
        let libraries = Fmi3Libraries::in_fmu_layout(binaries);
        Box::new(move |case| run_fmi3(case, &libraries))
    } else {
        let libraries = Libraries::in_fmu_layout(binaries);
        Box::new(move |case| run(case, &libraries))
    };
    for case in Case::all() {
        let values = runner(case);
        let path = out.join(format!("{}.bin", case.name()));
        if let Err(e) = std::fs::write(&path, encode(&values)) {
            eprintln!("closed_loop_rows: cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
        println!(
            "{}: {} communication points",
            case.name(),
            values.len() / case.columns().len()
        );
    }
}
