//! Predictive cueing (MotionCueing `algorithm` = 2, issue 22) through the FMI layer and the
//! in-process chain: an FMU state taken mid-manoeuvre continues bit for bit (in the same
//! instance and serialized into a fresh one), and the chain (plant and controller at 1 ms)
//! touches no end stop on the four manoeuvres, with and without preview.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use fmi2_support::*;
use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::cueing::evaluation::{evaluate_with, Chain, Manoeuvre, NoMotion, WARMUP};
use pneumatic_platform::cueing::{Algorithm, CueingParams};
use pneumatic_platform::fmi::fmi2::types::*;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::CueingFmu;
use pneumatic_platform::plant::PlantParams;

const H: f64 = 1e-3;

fn manoeuvre(name: &str) -> Manoeuvre {
    let path = format!(
        "{}/tests/data/vehicle_cues/{name}.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    Manoeuvre::from_csv(name, &std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The value reference of MotionCueing's variable `name` (its place in the table).
fn vr(name: &str) -> u32 {
    CueingFmu::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("MotionCueing has no {name}")) as u32
}

/// Steps `n` samples of `drive` from sample `from`: the bits of the references and the
/// fallback count after each.
fn continue_run(s: &Session<CueingFmu>, drive: &Manoeuvre, from: usize, n: usize) -> Vec<u64> {
    let inputs = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"].map(vr);
    let outputs = ["roll_ref", "pitch_ref", "heave_ref", "solver_fallbacks"].map(vr);
    let mut bits = Vec::new();
    for k in from..from + n {
        let t = k as f64 * H;
        let (_, cue) = drive.samples[(k / 10).min(drive.samples.len() - 1)];
        let values = [
            cue.specific_force[0],
            cue.specific_force[1],
            cue.specific_force[2],
            cue.angular_velocity[0],
            cue.angular_velocity[1],
            cue.angular_velocity[2],
        ];
        assert_eq!(s.set_reals(&inputs, &values), Fmi2Status::Ok);
        assert_eq!(s.step(t, H), Fmi2Status::Ok, "{:?}", s.log.lines());
        bits.extend(s.get_reals(&outputs).unwrap().iter().map(|x| x.to_bits()));
    }
    bits
}

fn predictive_session() -> Session<CueingFmu> {
    let s = Session::<CueingFmu>::new();
    assert_eq!(s.set_integer(vr("algorithm"), 2), Fmi2Status::Ok);
    assert_eq!(s.set_real(vr("gravity"), 9.81), Fmi2Status::Ok);
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
    s
}

#[test]
fn an_fmu_state_mid_manoeuvre_continues_bit_for_bit() {
    let drive = manoeuvre("step_steer");
    let s = predictive_session();
    // Into the step steer (it starts at 1 s), mid-plan (not on a re-plan instant).
    let taken = 2_345;
    continue_run(&s, &drive, 0, taken);
    let state = s.get_state();
    let reference = continue_run(&s, &drive, taken, 1_500);
    // The run moved: the platform rolls in the steer.
    let roll = f64::from_bits(reference[0]);
    assert!(roll.abs() > 1e-3, "{roll}");

    assert_eq!(s.set_state(state), Fmi2Status::Ok);
    assert_eq!(continue_run(&s, &drive, taken, 1_500), reference);

    let bytes = s.serialize(state);
    let fresh = Session::<CueingFmu>::new();
    let restored = fresh.deserialize(&bytes).expect("deserialize");
    assert_eq!(fresh.set_state(restored), Fmi2Status::Ok);
    assert_eq!(fresh.get_integer(vr("algorithm")), Ok(2));
    assert_eq!(continue_run(&fresh, &drive, taken, 1_500), reference);
    assert_eq!(fresh.serialize(restored), bytes);
}

/// The chain at 1 ms (plant and controller in process, what MotionSystem computes): no
/// end-stop contact, no fallback, on the four manoeuvres, with and without preview.
#[test]
fn the_chain_touches_no_end_stop_on_the_four_manoeuvres() {
    let chain = Chain {
        cueing: CueingParams {
            algorithm: Algorithm::Predictive,
            gravity: 9.81,
            ..CueingParams::default()
        },
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    for name in ["braking", "lane_change", "step_steer", "bump"] {
        let drive = manoeuvre(name);
        let still = NoMotion::of(&drive, &chain).unwrap();
        for preview in [false, true] {
            let metrics = evaluate_with(&drive, &chain, &still, preview).unwrap();
            assert_eq!(metrics.end_stop_contacts, 0, "{name}, preview {preview}");
            assert_eq!(metrics.solver_fallbacks, 0, "{name}, preview {preview}");
            assert!(metrics.peak_stroke_fraction < 1.0, "{name}: {metrics:?}");
            let (moving, _) = metrics.summed_error();
            assert!(moving.is_finite());
        }
    }
}
