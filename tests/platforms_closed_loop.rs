//! The shipped binaries compute the same bits on every platform that can run here, in both
//! standards (SPEC §10):
//!
//! - FMI 2 linux64 (the glibc-2.17 build in `dist/*.fmu`) equals the host's release build,
//!   which the other Rust tests check;
//! - FMI 2 win64 (the DLLs in `dist/*.fmu`, run under wine by the cross-compiled
//!   `examples/closed_loop_rows.rs`) equals linux64;
//! - FMI 3 x86_64-linux (`dist/fmi3/*.fmu`, through the fmi3 functions) equals FMI 2 linux64;
//! - FMI 3 x86_64-windows (under wine) and FMI 3 aarch64-linux (under `qemu-aarch64`, the
//!   example cross-compiled for aarch64-unknown-linux-gnu against glibc 2.17, Debian's
//!   aarch64 glibc as qemu's `-L` root) equal FMI 3 x86_64-linux.
//!
//! The cases (`tests/support/platform_runs.rs`) are the pulse run through the two-FMU loop
//! and MotionSystem in every mode, with and without sensor noise, and MotionCueing with each
//! of its algorithms. Equal means equal bits, except that any NaN equals any NaN (which NaN
//! an operation returns is not portable; none is expected). The darwin binaries cannot run
//! here: no Mach-O loader exists for Linux, so `tests/platform_binaries.rs` is all that
//! checks them.
//!
//! Ignored by plain `cargo test`: they need the FMUs with every platform, wine, qemu-aarch64
//! and the cross builds of the example; `scripts/test-platforms` (part of
//! `scripts/run-tests`) provides them and runs them. Wine's output never reaches the test log: `scripts/wine-run`
//! sets WINEDEBUG=-all and writes wine's stdout and stderr to files (a pipe would be held
//! open by wineserver, which outlives the program).
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

#[path = "support/fmi3_packaged_host.rs"]
mod fmi3_host;
#[path = "support/fmi_host.rs"]
mod fmi_host;
#[path = "support/fmu_files.rs"]
mod fmu_files;
#[path = "support/platform_runs.rs"]
mod platform_runs;
#[path = "support/platform_runs_fmi3.rs"]
mod platform_runs_fmi3;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use fmi_host::target_dir;
use fmu_files::Standard;
use platform_runs::{decode, run, Case, Libraries, Lineup};
use platform_runs_fmi3::{run_fmi3, Fmi3Libraries};

/// Where the unpacked binaries and the win64 results go.
fn work_dir() -> PathBuf {
    target_dir().join("platform-tests")
}

/// `a` and `b` are the same value: the same bits, or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Fails, naming the first difference (communication point and column), unless `got` and
/// `want` are the same values.
fn assert_same(case: Case, what: &str, got: &[f64], want: &[f64]) {
    let columns = case.columns();
    assert_eq!(
        got.len(),
        want.len(),
        "{}: {what}: {} values, expected {}",
        case.name(),
        got.len(),
        want.len()
    );
    if let Some(i) = (0..got.len()).find(|&i| !same(got[i], want[i])) {
        let point = i / columns.len();
        panic!(
            "{}: {what}: {} at t = {} s is {:e} ({:#018x}), expected {:e} ({:#018x})",
            case.name(),
            columns[i % columns.len()],
            point as f64 * case.step_size(),
            got[i],
            got[i].to_bits(),
            want[i],
            want[i].to_bits()
        );
    }
}

/// `value` of `column` at communication point `point`.
fn at(case: Case, values: &[f64], point: usize, column: &str) -> f64 {
    let columns = case.columns();
    let c = columns
        .iter()
        .position(|n| *n == column)
        .unwrap_or_else(|| panic!("no column {column}"));
    values[point * columns.len() + c]
}

/// The results are the runs they claim to be, so equal bits compare something: every value
/// is finite, the pulse is followed where the mode promises it (SPEC §6), noise moves the
/// measurements, and the washout answers the braking with a pitch.
fn assert_plausible(case: Case, values: &[f64], quiet: Option<&[f64]>) {
    let name = case.name();
    assert!(
        values.iter().all(|v| v.is_finite()),
        "{name}: a non-finite value"
    );
    if case.lineup == Lineup::Cueing {
        // Braking (1–4 s) tilts the platform nose-down: tilt coordination's pitch is negative.
        let braking = (3.5 / case.step_size()) as usize;
        let pitch = at(case, values, braking, "pitch_ref");
        assert!(pitch < -0.01, "{name}: pitch_ref {pitch} while braking");
        return;
    }
    // End of the first high plateau (2–6 s): heave 0.03 m. The joint mode misses it by the
    // mechanism's offsets (about 4 mm), the cascades follow it to well under a millimetre.
    let point = (5.9 / case.step_size()).round() as usize;
    let error = (at(case, values, point, "heave_true") - 0.03).abs();
    let bound = if case.mode == 1 { 0.01 } else { 1e-3 };
    assert!(error < bound, "{name}: heave error {error} m at 5.9 s");
    if let Some(quiet) = quiet {
        let differs = (0..values.len() / case.columns().len())
            .filter(|&k| at(case, values, k, "roll") != at(case, quiet, k, "roll"))
            .count();
        assert!(differs > 0, "{name}: the noise changed no roll reading");
    }
}

/// Runs `exe` under wine (through `scripts/wine-run`) with `args`; fails with the program's
/// output unless it succeeds. Its output goes to files, never a pipe.
fn run_under_wine(exe: &Path, args: &[String], log_dir: &Path) {
    let wine_run = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/wine-run");
    let mut command = Command::new(&wine_run);
    command.arg(exe).args(args);
    run_logged(&mut command, exe, "wine", log_dir);
}

/// The root qemu-aarch64 finds the aarch64 dynamic loader and glibc under (`-L`): Debian's
/// `libc6-arm64-cross`, which `scripts/setup-cross --qemu` installs; `QEMU_LD_PREFIX` if set.
fn aarch64_sysroot() -> PathBuf {
    std::env::var_os("QEMU_LD_PREFIX")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/aarch64-linux-gnu"))
}

/// Runs the aarch64 Linux program `exe` under qemu-aarch64 with `args`; fails with the
/// program's output unless it succeeds.
fn run_under_qemu(exe: &Path, args: &[String], log_dir: &Path) {
    let sysroot = aarch64_sysroot();
    assert!(
        sysroot.join("lib/ld-linux-aarch64.so.1").exists(),
        "{} has no aarch64 glibc: scripts/setup-cross --qemu",
        sysroot.display()
    );
    let mut command = Command::new("qemu-aarch64");
    command.arg("-L").arg(&sysroot).arg(exe).args(args);
    run_logged(&mut command, exe, "qemu-aarch64", log_dir);
}

/// Runs `command` (which runs `exe` under `emulator`) with its output in files in `log_dir`;
/// fails with that output unless it succeeds.
fn run_logged(command: &mut Command, exe: &Path, emulator: &str, log_dir: &Path) {
    let stdout = log_dir.join(format!("{emulator}-stdout.txt"));
    let stderr = log_dir.join(format!("{emulator}-stderr.txt"));
    let file =
        |p: &Path| std::fs::File::create(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let status = command
        .stdin(Stdio::null())
        .stdout(file(&stdout))
        .stderr(file(&stderr))
        .status()
        .unwrap_or_else(|e| panic!("cannot run {emulator}: {e}"));
    let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_default();
    assert!(
        status.success(),
        "{} under {emulator} failed ({status}):\n{}\n{}",
        exe.display(),
        read(&stdout),
        read(&stderr)
    );
}

/// A Linux path as the Windows program sees it: wine maps `/` to drive Z:.
fn windows_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

#[test]
#[ignore = "needs dist/*.fmu with every platform, wine and the win64 example; run by scripts/test-platforms"]
fn linux64_equals_the_tested_build_and_win64_equals_linux64_bit_for_bit() {
    let work = work_dir();
    let _ = std::fs::remove_dir_all(&work);
    let (linux64, win64, out) = (
        work.join("linux64"),
        work.join("win64"),
        work.join("win64-out"),
    );
    fmu_files::unpack_platform("linux64", &linux64);
    fmu_files::unpack_platform("win64", &win64);
    std::fs::create_dir_all(&out).expect("out dir");

    let exe = target_dir().join("x86_64-pc-windows-gnu/dist/examples/closed_loop_rows.exe");
    assert!(
        exe.is_file(),
        "{} is missing: cargo build --profile dist --target x86_64-pc-windows-gnu --example closed_loop_rows",
        exe.display()
    );
    run_under_wine(&exe, &[windows_path(&win64), windows_path(&out)], &work);

    let shipped = Libraries::in_fmu_layout(&linux64);
    let tested = Libraries::of_this_build();
    let mut quiet_runs: Vec<(Case, Vec<f64>)> = Vec::new();
    for case in Case::all() {
        let linux = run(case, &shipped);
        let quiet = quiet_runs
            .iter()
            .find(|(c, _)| c.lineup == case.lineup && c.mode == case.mode && !c.noise)
            .filter(|_| case.noise)
            .map(|(_, v)| v.as_slice());
        assert_plausible(case, &linux, quiet);
        assert_same(
            case,
            "linux64 vs the host build",
            &linux,
            &run(case, &tested),
        );
        let path = out.join(format!("{}.bin", case.name()));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let windows =
            decode(&bytes).unwrap_or_else(|| panic!("{}: not whole f64s", path.display()));
        assert_same(case, "win64 (wine) vs linux64", &windows, &linux);
        if !case.noise {
            quiet_runs.push((case, linux));
        }
    }
}

/// The values a cross-compiled run of `case` wrote into `out`.
fn written(out: &Path, case: Case) -> Vec<f64> {
    let path = out.join(format!("{}.bin", case.name()));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    decode(&bytes).unwrap_or_else(|| panic!("{}: not whole f64s", path.display()))
}

/// The example `closed_loop_rows` cross-built for `triple` (`dist` profile), which must exist.
fn example(triple: &str, file: &str, build: &str) -> PathBuf {
    let exe = target_dir().join(triple).join("dist/examples").join(file);
    assert!(exe.is_file(), "{} is missing: {build}", exe.display());
    exe
}

#[test]
#[ignore = "needs dist/*.fmu and dist/fmi3/*.fmu with every platform, wine, qemu-aarch64 and the cross-built example; run by scripts/test-platforms"]
fn fmi3_equals_fmi2_and_every_fmi3_platform_equals_x86_64_linux_bit_for_bit() {
    // Beside the FMI 2 test's directory, not in it: that test, running at the same time,
    // empties its own first.
    let work = target_dir().join("platform-tests-fmi3");
    let _ = std::fs::remove_dir_all(&work);
    let fmi2_linux = work.join("fmi2-linux64");
    fmu_files::unpack_platform("linux64", &fmi2_linux);
    let dir = |platform: &str| {
        let dir = work.join(platform);
        Standard::Fmi3.unpack_platform(platform, &dir);
        dir
    };
    let (linux, windows, aarch64) = (
        dir("x86_64-linux"),
        dir("x86_64-windows"),
        dir("aarch64-linux"),
    );
    let (windows_out, aarch64_out) = (work.join("windows-out"), work.join("aarch64-out"));

    let exe = example(
        "x86_64-pc-windows-gnu",
        "closed_loop_rows.exe",
        "cargo build --profile dist --target x86_64-pc-windows-gnu --example closed_loop_rows",
    );
    let args = vec![
        "--fmi3".to_owned(),
        windows_path(&windows),
        windows_path(&windows_out),
    ];
    run_under_wine(&exe, &args, &work);
    let exe = example(
        "aarch64-unknown-linux-gnu",
        "closed_loop_rows",
        "cargo zigbuild --profile dist --target aarch64-unknown-linux-gnu.2.17 --example closed_loop_rows",
    );
    let args = vec![
        "--fmi3".to_owned(),
        aarch64.display().to_string(),
        aarch64_out.display().to_string(),
    ];
    run_under_qemu(&exe, &args, &work);

    let fmi2 = Libraries::in_fmu_layout(&fmi2_linux);
    let fmi3 = Fmi3Libraries::in_fmu_layout(&linux);
    let mut quiet_runs: Vec<(Case, Vec<f64>)> = Vec::new();
    for case in Case::all() {
        let values = run_fmi3(case, &fmi3);
        let quiet = quiet_runs
            .iter()
            .find(|(c, _)| c.lineup == case.lineup && c.mode == case.mode && !c.noise)
            .filter(|_| case.noise)
            .map(|(_, v)| v.as_slice());
        assert_plausible(case, &values, quiet);
        assert_same(
            case,
            "FMI 3 x86_64-linux vs FMI 2 linux64",
            &values,
            &run(case, &fmi2),
        );
        assert_same(
            case,
            "FMI 3 x86_64-windows (wine) vs x86_64-linux",
            &written(&windows_out, case),
            &values,
        );
        assert_same(
            case,
            "FMI 3 aarch64-linux (qemu-aarch64) vs x86_64-linux",
            &written(&aarch64_out, case),
            &values,
        );
        if !case.noise {
            quiet_runs.push((case, values));
        }
    }
}

#[test]
fn fmi2_names_are_read_through_whole_fmi3_arrays() {
    use fmi3_host::Access;
    use fmi_host::{value_references, CONTROLLER_INPUTS, PLANT_OUTPUTS};
    use pneumatic_platform::fmus::{ControllerFmu, PlantFmu};
    // q[1..3] is one FMI 3 array at q[1]'s value reference; the scalars keep theirs.
    let plant = Access::new::<PlantFmu>(&PLANT_OUTPUTS);
    let fmi2 = value_references::<PlantFmu>(&PLANT_OUTPUTS);
    let mut expected = vec![fmi2[0]];
    expected.extend_from_slice(&fmi2[3..]);
    assert_eq!(plant.value_references(), expected.as_slice());
    assert_eq!(plant.n_values(), 9);
    assert_eq!(plant.slots(), (0..9).collect::<Vec<_>>().as_slice());
    // A name list that starts with scalars: the array's values sit where the array does.
    let controller = Access::new::<ControllerFmu>(&CONTROLLER_INPUTS);
    assert_eq!(controller.value_references().len(), 7);
    assert_eq!(controller.n_values(), 9);
    assert_eq!(controller.slots(), (0..9).collect::<Vec<_>>().as_slice());
    // Out of order: each name finds its value.
    let shuffled = Access::new::<PlantFmu>(&["roll", "q[3]", "q[1]"]);
    assert_eq!(shuffled.n_values(), 4);
    assert_eq!(shuffled.slots(), [0, 3, 1]);
}

#[test]
fn the_instantiation_token_is_read_from_the_description() {
    let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M"
        instantiationToken="{0a1b2c3d-0000-4000-8000-00000000abcd}" description="x">"#;
    assert_eq!(
        fmi3_host::instantiation_token(xml),
        Some("{0a1b2c3d-0000-4000-8000-00000000abcd}")
    );
    assert_eq!(
        fmi3_host::instantiation_token("<fmiModelDescription guid=\"x\">"),
        None
    );
}

#[test]
fn same_is_bits_except_for_nan() {
    assert!(same(1.0, 1.0));
    assert!(!same(0.0, -0.0));
    assert!(!same(1.0, f64::from_bits(1.0f64.to_bits() + 1)));
    // cos(inf) is a NaN whose sign and payload differ between maths libraries.
    assert!(same(f64::NAN, -f64::NAN));
    assert!(same(f64::NAN, f64::from_bits(0x7ff8_0000_0000_0001)));
    assert!(!same(f64::NAN, 0.0));
}
