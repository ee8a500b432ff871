//! The same numbers through both standards, in process: each FMU driven through the FMI 2.0
//! functions and through the FMI 3.0 functions with the same inputs gives bit-identical
//! values after every step. FMI 2.0 reads and writes the scalars one value reference each,
//! FMI 3.0 the whole arrays; both end in the one version-neutral instance.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
// Both harnesses include tests/fmi2_support/toy.rs (fmi3_support shares the toy); this test
// uses neither copy.
#![allow(clippy::duplicate_mod)]

mod fmi2_support;
mod fmi3_support;

use pneumatic_platform::fmi::fmi2::types::Fmi2Status;
use pneumatic_platform::fmi::fmi3::types::Fmi3Status;
use pneumatic_platform::fmi::shapes::fmi3_variables;
use pneumatic_platform::fmi::{Causality, FmuModel, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// Table indices of the Real inputs without declared bounds (driven with small sines around
/// their start values, which no bound could refuse), and of every Real.
fn reals<M: FmuModel>() -> (Vec<usize>, Vec<usize>) {
    let mut inputs = Vec::new();
    let mut all = Vec::new();
    for (i, variable) in M::variables().iter().enumerate() {
        if let VariableKind::Real { min, max, .. } = variable.kind {
            all.push(i);
            if variable.causality == Causality::Input && min.is_none() && max.is_none() {
                inputs.push(i);
            }
        }
    }
    (inputs, all)
}

fn same_numbers<M: FmuModel>(h: f64, steps: usize) {
    let (inputs, all) = reals::<M>();
    let fmi3_reals: Vec<_> = fmi3_variables(M::variables())
        .unwrap()
        .into_iter()
        .filter(|v| all.contains(&v.first))
        .collect();
    let fmi3_input_vrs: Vec<u32> = fmi3_reals
        .iter()
        .filter(|v| v.elements().all(|i| inputs.contains(&i)))
        .map(|v| v.first as u32)
        .collect();
    let fmi3_inputs: Vec<usize> = fmi3_reals
        .iter()
        .filter(|v| fmi3_input_vrs.contains(&(v.first as u32)))
        .flat_map(|v| v.elements())
        .collect();
    let fmi3_all_vrs: Vec<u32> = fmi3_reals.iter().map(|v| v.first as u32).collect();
    let fmi3_all: Vec<usize> = fmi3_reals.iter().flat_map(|v| v.elements()).collect();
    let fmi2_all_vrs: Vec<u32> = fmi3_all.iter().map(|&i| i as u32).collect();
    let fmi2_input_vrs: Vec<u32> = fmi3_inputs.iter().map(|&i| i as u32).collect();

    // Something to drive and something to compare (CascadeController: 9 inputs and 90 reals,
    // MotionCueing 6 and 50, MotionSystem 3 and 124, PneumaticPlatform 3 and 53).
    assert!(
        !fmi3_inputs.is_empty(),
        "{}: no input driven",
        M::MODEL_IDENTIFIER
    );
    assert!(fmi3_all.len() > fmi3_inputs.len());
    let two = fmi2_support::Session::<M>::started(0.0);
    let three = fmi3_support::Session::<M>::started(0.0);
    let starts = two.get_reals(&fmi2_input_vrs).expect("start values");
    let mut t = 0.0;
    for n in 0..steps {
        let values: Vec<f64> = starts
            .iter()
            .enumerate()
            .map(|(k, start)| start + 0.01 * ((n as f64) * 0.05 + k as f64).sin())
            .collect();
        assert_eq!(two.set_reals(&fmi2_input_vrs, &values), Fmi2Status::Ok);
        assert_eq!(
            three.set_f64(&fmi3_input_vrs, &values),
            Fmi3Status::Ok,
            "{:?}",
            three.log.lines()
        );
        assert_eq!(two.step(t, h), Fmi2Status::Ok, "{}", M::MODEL_IDENTIFIER);
        let report = three.step(t, h);
        assert_eq!(report.status, Fmi3Status::Ok, "{:?}", three.log.lines());
        t += h;
        assert_eq!(report.last_successful_time.to_bits(), t.to_bits());
        let via_fmi2 = two.get_reals(&fmi2_all_vrs).expect("FMI 2.0 reals");
        let (status, via_fmi3) = three.get_f64(&fmi3_all_vrs, fmi3_all.len());
        assert_eq!(status, Fmi3Status::Ok, "{:?}", three.log.lines());
        for ((&i, a), b) in fmi3_all.iter().zip(&via_fmi2).zip(&via_fmi3) {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{} step {n}: {} is {a} through FMI 2.0, {b} through FMI 3.0",
                M::MODEL_IDENTIFIER,
                M::variables()[i].name
            );
        }
    }
}

#[test]
fn pneumatic_platform_gives_the_same_bits_in_both_standards() {
    same_numbers::<PlantFmu>(0.001, 300);
}

#[test]
fn cascade_controller_gives_the_same_bits_in_both_standards() {
    same_numbers::<ControllerFmu>(0.001, 300);
}

#[test]
fn motion_system_gives_the_same_bits_in_both_standards() {
    same_numbers::<MotionSystemFmu>(0.01, 200);
}

#[test]
fn motion_cueing_gives_the_same_bits_in_both_standards() {
    same_numbers::<CueingFmu>(0.01, 200);
}

#[test]
fn cueing_chain_gives_the_same_bits_in_both_standards() {
    same_numbers::<CueingChainFmu>(0.01, 200);
}
