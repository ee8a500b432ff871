//! The closed-loop cases of `platform_runs.rs` through FMI 3.0 binaries: the same FMUs, the
//! same inputs, the same calls in the same order (get outputs, set inputs, step, get
//! commands), through the fmi3 functions instead of the fmi2 ones (`fmi3_packaged_host.rs`), recording
//! the same columns, so a case's values can be compared bit for bit across the standards.
//!
//! Shared through `#[path]` by `tests/platforms_closed_loop.rs` (in process, against the
//! x86_64-linux binaries) and `examples/closed_loop_rows.rs` (cross-compiled, run under
//! wine against x86_64-windows and under qemu-aarch64 against aarch64-linux).
#![allow(dead_code)]

use std::path::Path;

use crate::fmi3_host::{Access, Fmi3Library, Instance3};
use crate::fmi_host::{CONTROLLER_INPUTS, CONTROL_OUTPUTS, PLANT_OUTPUTS, REFERENCE_INPUTS};
use crate::platform_runs::{vehicle, Case, Lineup, CUEING_DURATION, CUEING_INPUTS, NOISE};
use pneumatic_platform::closed_loop::Run;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};

/// The FMI 3 libraries of one platform.
pub struct Fmi3Libraries {
    pub plant: Fmi3Library,
    pub controller: Fmi3Library,
    pub system: Fmi3Library,
    pub cueing: Fmi3Library,
}

impl Fmi3Libraries {
    /// The libraries in `dir`, named as in an FMU's `binaries/<platform>/` (model identifier
    /// and this platform's suffix), each with its modelDescription.xml beside it as
    /// `<identifier>.xml` (`fmu_files::Standard::unpack_platform` lays them out so).
    pub fn in_fmu_layout(dir: &Path) -> Fmi3Libraries {
        let load = |identifier: &str| {
            Fmi3Library::load_path(
                &dir.join(format!("{identifier}{}", std::env::consts::DLL_SUFFIX)),
                &dir.join(format!("{identifier}.xml")),
            )
        };
        Fmi3Libraries {
            plant: load(PlantFmu::MODEL_IDENTIFIER),
            controller: load(ControllerFmu::MODEL_IDENTIFIER),
            system: load(MotionSystemFmu::MODEL_IDENTIFIER),
            cueing: load(CueingFmu::MODEL_IDENTIFIER),
        }
    }
}

/// Sets the noise parameters of model `M` when `noise` is on.
fn set_noise<M: FmuModel>(instance: &Instance3, noise: bool) {
    if noise {
        let names: Vec<&str> = NOISE.iter().map(|(name, _)| *name).collect();
        let values: Vec<f64> = NOISE.iter().map(|(_, value)| *value).collect();
        instance.set(&Access::new::<M>(&names), &values);
    }
}

/// The values of `case` at every communication point, [`Case::columns`] per point, one point
/// after another, through the FMI 3 `libraries`.
pub fn run_fmi3(case: Case, libraries: &Fmi3Libraries) -> Vec<f64> {
    let h = case.step_size();
    let reference = |k: usize| Run::Pulse.reference(k as f64 * h).to_array();
    let mut values = Vec::new();
    match case.lineup {
        Lineup::TwoFmus => {
            let name = case.name();
            let plant = Instance3::initialized(&libraries.plant, &format!("{name}-plant"), |p| {
                set_noise::<PlantFmu>(p, case.noise)
            });
            let controller =
                Instance3::initialized(&libraries.controller, &format!("{name}-controller"), |c| {
                    c.set_int32::<ControllerFmu>("mode", case.mode)
                });
            let plant_outputs = Access::new::<PlantFmu>(&PLANT_OUTPUTS);
            let plant_inputs = Access::new::<PlantFmu>(&CONTROL_OUTPUTS);
            let controller_inputs = Access::new::<ControllerFmu>(&CONTROLLER_INPUTS);
            let controller_outputs = Access::new::<ControllerFmu>(&CONTROL_OUTPUTS);
            let (mut y, mut u) = ([0.0; 9], [0.0; 3]);
            for k in 0..Run::Pulse.steps(h) {
                let t = k as f64 * h;
                let r = reference(k);
                plant.get(&plant_outputs, &mut y);
                let inputs = [r[0], r[1], r[2], y[0], y[1], y[2], y[3], y[4], y[5]];
                controller.set(&controller_inputs, &inputs);
                controller.do_step(t, h);
                controller.get(&controller_outputs, &mut u);
                plant.set(&plant_inputs, &u);
                plant.do_step(t, h);
                values.extend_from_slice(&y);
                values.extend_from_slice(&u);
            }
        }
        Lineup::MotionSystem => {
            let system = Instance3::initialized(&libraries.system, &case.name(), |s| {
                s.set_int32::<MotionSystemFmu>("mode", case.mode);
                set_noise::<MotionSystemFmu>(s, case.noise);
            });
            let outputs = Access::new::<MotionSystemFmu>(&PLANT_OUTPUTS);
            let references = Access::new::<MotionSystemFmu>(&REFERENCE_INPUTS);
            let commands = Access::new::<MotionSystemFmu>(&CONTROL_OUTPUTS);
            let (mut y, mut u) = ([0.0; 9], [0.0; 3]);
            for k in 0..Run::Pulse.steps(h) {
                let t = k as f64 * h;
                system.get(&outputs, &mut y);
                system.set(&references, &reference(k));
                system.do_step(t, h);
                system.get(&commands, &mut u);
                values.extend_from_slice(&y);
                values.extend_from_slice(&u);
            }
        }
        Lineup::Cueing => {
            let inputs = Access::new::<CueingFmu>(&CUEING_INPUTS);
            let columns = case.columns();
            let outputs = Access::new::<CueingFmu>(&columns);
            let cueing = Instance3::initialized(&libraries.cueing, "cueing", |i| {
                i.set_int32::<CueingFmu>("algorithm", case.mode);
            });
            let steps = (CUEING_DURATION / h).round() as usize;
            let mut point = vec![0.0; columns.len()];
            for k in 0..steps {
                let t = k as f64 * h;
                cueing.set(&inputs, &vehicle(t));
                cueing.do_step(t, h);
                cueing.get(&outputs, &mut point);
                values.extend_from_slice(&point);
            }
        }
    }
    values
}
