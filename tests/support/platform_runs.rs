//! The closed-loop runs whose results must be the same bits on every platform an FMU runs on
//! (SPEC §10): the pulse run through the two-FMU loop at 1 ms and through the MotionSystem
//! FMU at 10 ms, in every controller mode, with and without sensor noise; and MotionCueing
//! driven by a braking, cornering and bump profile, with each of its algorithms (the
//! classical washout and the predictive planner, whose interior-point solver must give the
//! same bits everywhere too).
//!
//! Shared through `#[path]` by `examples/closed_loop_rows.rs` (cross-compiled for
//! x86_64-pc-windows-gnu and run under wine against the win64 DLLs) and
//! `tests/platforms_closed_loop.rs` (which runs the same cases in process against the
//! linux64 libraries and compares). Every input is piecewise constant, built from
//! comparisons and `%`, which are exact on every platform: the sine run's reference would
//! be computed by the host program's own C library and differ by design.
#![allow(dead_code)]

use std::path::Path;

use crate::fmi_host::{
    value_references, CoSimulation, InitPhase, Instance, Library, Side, SystemRun, CONTROL_OUTPUTS,
    OK, PLANT_OUTPUTS,
};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::fmi::{Causality, FmuModel};
use pneumatic_platform::fmus::{CueingFmu, MotionSystemFmu, PlantFmu};

/// The FMUs a case runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lineup {
    /// PneumaticPlatform and CascadeController, stepped by the host at 1 ms.
    TwoFmus,
    /// MotionSystem alone at a 10 ms communication step.
    MotionSystem,
    /// MotionCueing alone at a 10 ms communication step.
    Cueing,
}

/// One run: FMUs, controller mode (1 joint, 2 cascade, 3 cascade_ff; for MotionCueing its
/// `algorithm`, 1 classical washout, 2 predictive), sensor noise on or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    pub lineup: Lineup,
    pub mode: i32,
    pub noise: bool,
}

/// Sensor noise of the noisy cases: the plant's `sigma_roll`, `sigma_pitch`, `sigma_heave`
/// and `sigma_q`, a few times what an IMU, an encoder and a potentiometer of this platform
/// read, so every channel goes through `log` and `cos` every sample.
pub const NOISE: [(&str, f64); 4] = [
    ("sigma_roll", 5e-4),
    ("sigma_pitch", 5e-4),
    ("sigma_heave", 2e-4),
    ("sigma_q", 5e-5),
];

/// MotionCueing's inputs, and its run's length.
pub const CUEING_INPUTS: [&str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
pub const CUEING_DURATION: f64 = 15.0;

impl Case {
    /// Every case: both platform loops × three modes × noise off and on, and MotionCueing with
    /// each algorithm.
    pub fn all() -> Vec<Case> {
        let mut cases = Vec::new();
        for lineup in [Lineup::TwoFmus, Lineup::MotionSystem] {
            for mode in 1..=3 {
                for noise in [false, true] {
                    cases.push(Case {
                        lineup,
                        mode,
                        noise,
                    });
                }
            }
        }
        for algorithm in 1..=2 {
            cases.push(Case {
                lineup: Lineup::Cueing,
                mode: algorithm,
                noise: false,
            });
        }
        cases
    }

    /// A file-name-safe name, e.g. `two_fmus-mode2-noise`.
    pub fn name(&self) -> String {
        let noise = if self.noise { "noise" } else { "quiet" };
        match self.lineup {
            Lineup::TwoFmus => format!("two_fmus-mode{}-{noise}", self.mode),
            Lineup::MotionSystem => format!("motion_system-mode{}-{noise}", self.mode),
            Lineup::Cueing => format!("motion_cueing-algorithm{}", self.mode),
        }
    }

    pub fn step_size(&self) -> f64 {
        match self.lineup {
            Lineup::TwoFmus => 1e-3,
            Lineup::MotionSystem | Lineup::Cueing => 10e-3,
        }
    }

    /// The values recorded at every communication point, by name.
    pub fn columns(&self) -> Vec<&'static str> {
        match self.lineup {
            Lineup::TwoFmus | Lineup::MotionSystem => PLANT_OUTPUTS
                .iter()
                .chain(&CONTROL_OUTPUTS)
                .copied()
                .collect(),
            Lineup::Cueing => CueingFmu::variables()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.name)
                .collect(),
        }
    }
}

/// The FMU libraries of one platform.
pub struct Libraries {
    pub plant: Library,
    pub controller: Library,
    pub system: Library,
    pub cueing: Library,
}

impl Libraries {
    /// The libraries in `dir`, named as in an FMU's `binaries/<platform>/` (model
    /// identifier and this platform's suffix).
    pub fn in_fmu_layout(dir: &Path) -> Libraries {
        let load = |identifier: &str| {
            Library::load_path(&dir.join(format!("{identifier}{}", std::env::consts::DLL_SUFFIX)))
        };
        Libraries {
            plant: load("PneumaticPlatform"),
            controller: load("CascadeController"),
            system: load("MotionSystem"),
            cueing: load("MotionCueing"),
        }
    }

    /// The libraries of the build the Rust tests use (`fmi_host::library_path`).
    pub fn of_this_build() -> Libraries {
        Libraries {
            plant: Library::plant(),
            controller: Library::controller(),
            system: Library::motion_system(),
            cueing: Library::load("motion_cueing_fmu"),
        }
    }
}

/// Sets the noise parameters of model `M` on `instance` when `noise` is on.
fn set_noise<M: FmuModel>(instance: &Instance, noise: bool) {
    if noise {
        let names: Vec<&str> = NOISE.iter().map(|(name, _)| *name).collect();
        let values: Vec<f64> = NOISE.iter().map(|(_, value)| *value).collect();
        assert_eq!(
            instance.set_real(&value_references::<M>(&names), &values),
            OK
        );
    }
}

/// The vehicle at `t` for the MotionCueing case, ISO 8855 axes: braking at 3 m/s² from 1 to
/// 4 s, a left curve at 2 m/s² with a yaw rate from 5 to 8 s, a bump of 1 m/s² upwards from
/// 9 to 10 s, a roll-rate and a pitch-rate pulse after it.
pub fn vehicle(t: f64) -> [f64; 6] {
    let within = |from: f64, to: f64| (from..to).contains(&t);
    let pick = |on: bool, value: f64| if on { value } else { 0.0 };
    [
        pick(within(1.0, 4.0), -3.0),
        pick(within(5.0, 8.0), 2.0),
        9.81 + pick(within(9.0, 10.0), 1.0),
        pick(within(11.0, 11.5), 0.1),
        pick(within(12.0, 12.5), -0.05),
        pick(within(5.0, 8.0), 0.2),
    ]
}

/// The values of `case` at every communication point, [`Case::columns`] per point, one
/// point after another, through `libraries`.
pub fn run(case: Case, libraries: &Libraries) -> Vec<f64> {
    let h = case.step_size();
    let reference = |k: usize| Run::Pulse.reference(k as f64 * h).to_array();
    match case.lineup {
        Lineup::TwoFmus => {
            let mut sim = CoSimulation::with_setup(
                &libraries.plant,
                &libraries.controller,
                case.mode,
                &case.name(),
                |side, instance, phase| {
                    if side == Side::Plant && phase == InitPhase::InitializationMode {
                        set_noise::<PlantFmu>(instance, case.noise);
                    }
                },
            );
            sim.step_size = h;
            (0..Run::Pulse.steps(h))
                .flat_map(|k| sim.step(reference(k)))
                .collect()
        }
        Lineup::MotionSystem => {
            let mut run =
                SystemRun::with_setup(&libraries.system, case.mode, &case.name(), |s, phase| {
                    if phase == InitPhase::InitializationMode {
                        set_noise::<MotionSystemFmu>(s, case.noise);
                    }
                });
            run.step_size = h;
            (0..Run::Pulse.steps(h))
                .flat_map(|k| run.step(reference(k)))
                .collect()
        }
        Lineup::Cueing => {
            let inputs = value_references::<CueingFmu>(&CUEING_INPUTS);
            let outputs = value_references::<CueingFmu>(&case.columns());
            let algorithm = value_references::<CueingFmu>(&["algorithm"]);
            let cueing = Instance::initialized::<CueingFmu>(&libraries.cueing, "cueing", |i| {
                assert_eq!(i.set_integer(&algorithm, &[case.mode]), OK);
            });
            let steps = (CUEING_DURATION / h).round() as usize;
            let mut values = Vec::with_capacity(steps * outputs.len());
            let mut point = vec![0.0; outputs.len()];
            for k in 0..steps {
                let t = k as f64 * h;
                assert_eq!(cueing.set_real(&inputs, &vehicle(t)), OK);
                assert_eq!(cueing.do_step(t, h), OK, "MotionCueing doStep at {t}");
                assert_eq!(cueing.get_real(&outputs, &mut point), OK);
                values.extend_from_slice(&point);
            }
            values
        }
    }
}

/// Values as little-endian f64 bytes: what the win64 run writes for the comparison (bits,
/// not decimal text, so nothing is lost on the way).
pub fn encode(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The inverse of [`encode`]; `None` unless the length is a whole number of f64.
pub fn decode(bytes: &[u8]) -> Option<Vec<f64>> {
    if !bytes.len().is_multiple_of(8) {
        return None;
    }
    Some(
        bytes
            .chunks_exact(8)
            .map(|chunk| f64::from_le_bytes(chunk.try_into().expect("8 bytes")))
            .collect(),
    )
}
