//! MotionCueing's preview (issue 22, item 2) through the C functions of both standards, in
//! process: the drive in the resources directory the master passes at instantiation
//! (`resources/preview.csv`), read at initialization; a missing or bad file an Error there that
//! names the file and the line; the drive a constant of the instance, not part of the FMU
//! state: a state round trip mid-drive continues with the same bits, a state deserialized into
//! another instance runs with that instance's drive, and one that needs a drive an instance
//! cannot read is refused. fmpy runs the packed FMU files and compares the figures with the
//! in-process chain's (`tests/python/test_cueing_preview_fmu.py`).

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
// Both standards' supports include the FMI 2.0 toy; this test uses neither's.
#![allow(clippy::duplicate_mod)]

mod fmi2_support;
mod fmi3_support;

use std::ffi::CString;
use std::path::{Path, PathBuf};

use pneumatic_platform::fmi::fmi2::types::{Fmi2Status, FMI2_TRUE};
use pneumatic_platform::fmi::fmi3::types::{Fmi3Status, FMI3_TRUE};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{CueingFmu, PREVIEW_FILE, PREVIEW_RESOURCE};

const H: f64 = 1e-3;
/// The simulation time of the drive's time 0.
const PREVIEW_START: f64 = 0.2;
const CUES: [&str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
const OUTPUTS: [&str; 4] = ["roll_ref", "pitch_ref", "heave_ref", "solver_fallbacks"];

fn vr(name: &str) -> u32 {
    CueingFmu::VARIABLES
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}")) as u32
}

fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

/// The committed bump drive: rows of time and the six cues.
fn drive_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/vehicle_cues/bump.csv"),
    )
    .unwrap()
}

fn drive_rows() -> Vec<[f64; 7]> {
    drive_text()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect()
}

/// The drive's cue at simulation time `t` (its first before `PREVIEW_START`), each row held.
fn cue_at(rows: &[[f64; 7]], t: f64) -> [f64; 6] {
    let drive_time = t - PREVIEW_START;
    let row = rows
        .iter()
        .rposition(|r| r[0] <= drive_time + 1e-12)
        .unwrap_or(0);
    rows[row][1..].try_into().unwrap()
}

/// A resources directory of its own (named after the test), with `preview` as its drive.
struct Resources(PathBuf);

impl Resources {
    fn new(name: &str, preview: Option<&str>) -> Resources {
        let dir = std::env::temp_dir()
            .join(format!("cueing-preview-fmu-{}-{name}", std::process::id()))
            .join("resources");
        std::fs::create_dir_all(&dir).unwrap();
        if let Some(text) = preview {
            std::fs::write(dir.join(PREVIEW_FILE), text).unwrap();
        }
        Resources(dir)
    }

    fn uri(&self) -> CString {
        CString::new(format!("file://{}/", self.0.display())).unwrap()
    }

    fn path(&self) -> CString {
        CString::new(self.0.display().to_string()).unwrap()
    }
}

impl Drop for Resources {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(self.0.parent().unwrap());
    }
}

/// One standard's session, as the tests drive it: the calls whose arguments or status types
/// differ between FMI 2.0 and FMI 3.0, with nothing else in them. [`Host`] is written once
/// over it.
trait Session {
    type Status: PartialEq + Copy + std::fmt::Debug;
    const OK: Self::Status;
    /// algorithm = 2, gravity, preview_start and `preview`, in initialization mode.
    fn set_parameters(&self, preview: bool) -> bool;
    fn enter(&self) -> bool;
    fn exit_init(&self) -> Self::Status;
    /// Sets the cues, steps from `t` over [`H`], reads the [`OUTPUTS`].
    fn step_with(&self, t: f64, cues: [f64; 6]) -> (Self::Status, Vec<f64>);
    fn get_state(&self) -> *mut std::ffi::c_void;
    fn set_state(&self, state: *mut std::ffi::c_void) -> Self::Status;
    fn serialize(&self, state: *mut std::ffi::c_void) -> Vec<u8>;
    fn deserialize(&self, bytes: &[u8]) -> Option<*mut std::ffi::c_void>;
    fn reset(&self) -> Self::Status;
    /// The messages logged since the last call, one string.
    fn messages(&self) -> String;

    /// Ok, or the messages the call that gave `status` logged.
    fn result(&self, status: Self::Status) -> Result<(), String> {
        if status == Self::OK {
            Ok(())
        } else {
            Err(self.messages())
        }
    }
}

/// What the tests do with an instance, in either standard.
trait Host {
    fn start(&self, preview: bool) -> Result<(), String>;
    fn step(&self, t: f64, cues: [f64; 6]) -> [f64; 4];
    fn state(&self) -> *mut std::ffi::c_void;
    fn restore(&self, state: *mut std::ffi::c_void) -> Result<(), String>;
    fn bytes(&self, state: *mut std::ffi::c_void) -> Vec<u8>;
    fn deserialized(&self, bytes: &[u8]) -> *mut std::ffi::c_void;
    fn reset(&self) -> bool;
}

impl<S: Session> Host for S {
    /// Initialization with `preview`: Ok, or the messages of fmi2/3ExitInitializationMode's
    /// Error.
    fn start(&self, preview: bool) -> Result<(), String> {
        assert!(self.enter() && self.set_parameters(preview));
        self.result(self.exit_init())
    }
    fn step(&self, t: f64, cues: [f64; 6]) -> [f64; 4] {
        let (status, outputs) = self.step_with(t, cues);
        assert_eq!(status, S::OK, "{}", self.messages());
        outputs.try_into().unwrap()
    }
    fn state(&self) -> *mut std::ffi::c_void {
        self.get_state()
    }
    fn restore(&self, state: *mut std::ffi::c_void) -> Result<(), String> {
        self.result(self.set_state(state))
    }
    fn bytes(&self, state: *mut std::ffi::c_void) -> Vec<u8> {
        self.serialize(state)
    }
    fn deserialized(&self, bytes: &[u8]) -> *mut std::ffi::c_void {
        self.deserialize(bytes).expect("deserialize")
    }
    fn reset(&self) -> bool {
        Session::reset(self) == S::OK
    }
}

type Fmi2 = fmi2_support::Session<CueingFmu>;
type Fmi3 = fmi3_support::Session<CueingFmu>;

fn joined(lines: impl IntoIterator<Item = String>) -> String {
    lines.into_iter().collect::<Vec<_>>().join(" | ")
}

impl Session for Fmi2 {
    type Status = Fmi2Status;
    const OK: Fmi2Status = Fmi2Status::Ok;
    fn set_parameters(&self, preview: bool) -> bool {
        self.set_integer(vr("algorithm"), 2) == Fmi2Status::Ok
            && self.set_real(vr("gravity"), 9.81) == Fmi2Status::Ok
            && self.set_real(vr("preview_start"), PREVIEW_START) == Fmi2Status::Ok
            && self.set_boolean(vr("preview"), if preview { FMI2_TRUE } else { 0 })
                == Fmi2Status::Ok
    }
    fn enter(&self) -> bool {
        self.setup(0.0, None) == Fmi2Status::Ok && self.enter_init() == Fmi2Status::Ok
    }
    fn exit_init(&self) -> Fmi2Status {
        Fmi2::exit_init(self)
    }
    fn step_with(&self, t: f64, cues: [f64; 6]) -> (Fmi2Status, Vec<f64>) {
        assert_eq!(self.set_reals(&vrs(&CUES), &cues), Fmi2Status::Ok);
        let status = Fmi2::step(self, t, H);
        (status, self.get_reals(&vrs(&OUTPUTS)).unwrap_or_default())
    }
    fn get_state(&self) -> *mut std::ffi::c_void {
        Fmi2::get_state(self)
    }
    fn set_state(&self, state: *mut std::ffi::c_void) -> Fmi2Status {
        Fmi2::set_state(self, state)
    }
    fn serialize(&self, state: *mut std::ffi::c_void) -> Vec<u8> {
        Fmi2::serialize(self, state)
    }
    fn deserialize(&self, bytes: &[u8]) -> Option<*mut std::ffi::c_void> {
        Fmi2::deserialize(self, bytes).ok()
    }
    fn reset(&self) -> Fmi2Status {
        Fmi2::reset(self)
    }
    fn messages(&self) -> String {
        joined(self.log.take().into_iter().map(|l| l.message))
    }
}

impl Session for Fmi3 {
    type Status = Fmi3Status;
    const OK: Fmi3Status = Fmi3Status::Ok;
    fn set_parameters(&self, preview: bool) -> bool {
        self.set_i32(&[vr("algorithm")], &[2]) == Fmi3Status::Ok
            && self.set_f64(
                &[vr("gravity"), vr("preview_start")],
                &[9.81, PREVIEW_START],
            ) == Fmi3Status::Ok
            && self.set_bool(&[vr("preview")], &[if preview { FMI3_TRUE } else { 0 }])
                == Fmi3Status::Ok
    }
    fn enter(&self) -> bool {
        self.enter_init(0.0, None) == Fmi3Status::Ok
    }
    fn exit_init(&self) -> Fmi3Status {
        Fmi3::exit_init(self)
    }
    fn step_with(&self, t: f64, cues: [f64; 6]) -> (Fmi3Status, Vec<f64>) {
        assert_eq!(self.set_f64(&vrs(&CUES), &cues), Fmi3Status::Ok);
        let step = Fmi3::step(self, t, H);
        let (status, values) = self.get_f64(&vrs(&OUTPUTS), OUTPUTS.len());
        assert_eq!(status, Fmi3Status::Ok);
        (step.status, values)
    }
    fn get_state(&self) -> *mut std::ffi::c_void {
        Fmi3::get_state(self)
    }
    fn set_state(&self, state: *mut std::ffi::c_void) -> Fmi3Status {
        Fmi3::set_state(self, state)
    }
    fn serialize(&self, state: *mut std::ffi::c_void) -> Vec<u8> {
        Fmi3::serialize(self, state)
    }
    fn deserialize(&self, bytes: &[u8]) -> Option<*mut std::ffi::c_void> {
        Fmi3::deserialize(self, bytes).ok()
    }
    fn reset(&self) -> Fmi3Status {
        Fmi3::reset(self)
    }
    fn messages(&self) -> String {
        joined(self.log.take().into_iter().map(|l| l.message))
    }
}

fn fmi2(resources: Option<&Resources>) -> Fmi2 {
    match resources {
        Some(r) => Fmi2::with_resources(true, &r.uri()),
        None => Fmi2::with_resources(true, c"file:///nonexistent/resources/"),
    }
}

fn fmi3(resources: Option<&Resources>) -> Fmi3 {
    Fmi3::with_resources(true, false, resources.map(|r| r.path()).as_deref())
}

fn start(host: &impl Host, preview: bool) -> Result<(), String> {
    host.start(preview)
}

/// Steps `n` from step `k0`, the bits of the outputs after each.
fn run(host: &impl Host, rows: &[[f64; 7]], k0: usize, n: usize) -> Vec<[u64; 4]> {
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * H;
            host.step(t, cue_at(rows, t)).map(f64::to_bits)
        })
        .collect()
}

/// Panics at the first step where `got` differs from `want` (not with both runs in full).
fn assert_same(got: &[[u64; 4]], want: &[[u64; 4]], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    if let Some(k) = (0..got.len()).find(|&k| got[k] != want[k]) {
        panic!(
            "{what}: step {k} differs: {:?} against {:?}",
            got[k].map(f64::from_bits),
            want[k].map(f64::from_bits)
        );
    }
}

/// Steps: the bump's f_z starts 1 s into the drive; the state is taken in its middle.
const MID: usize = 1_250;
const AFTER: usize = 400;

fn round_trips<S: Host>(name: &str, make: impl Fn(Option<&Resources>) -> S) {
    let rows = drive_rows();
    let text = drive_text();
    let resources = Resources::new(name, Some(&text));
    let a = make(Some(&resources));
    start(&a, true).unwrap();
    run(&a, &rows, 0, MID);
    let state = a.state();
    let reference = run(&a, &rows, MID, AFTER);
    assert!(
        reference.iter().all(|r| r[3] == 0f64.to_bits()),
        "{name}: a solve failed"
    );

    // The preview matters: without it the same inputs give other references.
    let blind = make(Some(&resources));
    start(&blind, false).unwrap();
    assert!(
        run(&blind, &rows, 0, MID + AFTER)[MID..] != reference[..],
        "{name}: the preview changed nothing"
    );

    // Set back into the same instance.
    a.restore(state).unwrap();
    assert_same(
        &run(&a, &rows, MID, AFTER),
        &reference,
        &format!("{name}: set state"),
    );

    // Serialized, then deserialized into a fresh instance with the same drive (its own copy).
    let bytes = a.bytes(state);
    let other = Resources::new(&format!("{name}-other"), Some(&text));
    let b = make(Some(&other));
    let restored = b.deserialized(&bytes);
    b.restore(restored).unwrap();
    assert_same(
        &run(&b, &rows, MID, AFTER),
        &reference,
        &format!("{name}: deserialized"),
    );
    assert_eq!(
        b.bytes(restored),
        bytes,
        "{name}: the bytes of the restored state"
    );

    // Into an instance with another drive (the bump an hour later: at rest throughout), the
    // state runs with that instance's drive.
    let rest: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| match i {
            0 => format!("{l}\n"),
            _ => format!("{},0,0,9.81,0,0,0\n", l.split(',').next().unwrap()),
        })
        .collect();
    let calm = Resources::new(&format!("{name}-calm"), Some(&rest));
    let c = make(Some(&calm));
    let restored = c.deserialized(&bytes);
    c.restore(restored).unwrap();
    assert!(
        run(&c, &rows, MID, AFTER) != reference,
        "{name}: another instance's drive changed nothing"
    );

    // Into an instance without resources: refused, naming the file; the instance unchanged.
    let d = make(None);
    let restored = d.deserialized(&bytes);
    let e = d.restore(restored).unwrap_err();
    assert!(e.contains(PREVIEW_RESOURCE), "{name}: {e}");

    // A reset keeps the instance's drive: the run again from the start gives the same bits.
    let first = {
        let fresh = make(Some(&resources));
        start(&fresh, true).unwrap();
        run(&fresh, &rows, 0, MID + AFTER)
    };
    assert!(a.reset());
    std::fs::remove_file(resources.0.join(PREVIEW_FILE)).unwrap();
    start(&a, true).unwrap();
    assert_same(
        &run(&a, &rows, 0, MID + AFTER),
        &first,
        &format!("{name}: after reset"),
    );
}

#[test]
fn fmi2_a_state_round_trip_mid_drive_with_preview_gives_the_same_bits() {
    round_trips("fmi2", fmi2);
}

#[test]
fn fmi3_a_state_round_trip_mid_drive_with_preview_gives_the_same_bits() {
    round_trips("fmi3", fmi3);
}

fn refusals<S: Host>(name: &str, make: impl Fn(Option<&Resources>) -> S) {
    // No resources at all.
    let e = start(&make(None), true).unwrap_err();
    assert!(
        e.contains(PREVIEW_RESOURCE) && e.contains("ExitInitializationMode"),
        "{name}: {e}"
    );
    // A directory without the file.
    let empty = Resources::new(&format!("{name}-empty"), None);
    let e = start(&make(Some(&empty)), true).unwrap_err();
    assert!(
        e.contains(PREVIEW_RESOURCE) && e.contains("cannot be read"),
        "{name}: {e}"
    );
    // A bad line.
    let mut lines: Vec<String> = drive_text().lines().map(str::to_owned).collect();
    lines[41] = lines[41].replacen(',', ",?", 1);
    let bad = Resources::new(&format!("{name}-bad"), Some(&lines.join("\n")));
    let e = start(&make(Some(&bad)), true).unwrap_err();
    assert!(
        e.contains(PREVIEW_RESOURCE) && e.contains("line 42"),
        "{name}: {e}"
    );
    // Not asked for: the same instance without preview starts.
    start(&make(Some(&bad)), false).unwrap();
}

#[test]
fn fmi2_a_missing_or_bad_drive_is_an_error_at_exit_initialization_naming_file_and_line() {
    refusals("fmi2-refusals", fmi2);
}

#[test]
fn fmi3_a_missing_or_bad_drive_is_an_error_at_exit_initialization_naming_file_and_line() {
    refusals("fmi3-refusals", fmi3);
}
