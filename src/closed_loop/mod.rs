//! The in-process closed loop, the paper's experiments (SPEC §6) and runs of a reference of
//! one's own.
//!
//! The loop runs exactly the master order SPEC §6 prescribes for the FMU co-simulation
//! (Gauss-Seidel, controller first), so an fmpy co-simulation of the two FMUs and this loop
//! give the same numbers.

mod csv;
mod experiment;
mod metrics;
mod reference;

pub use csv::{write_csv, write_csv_row, CSV_HEADER};
pub use experiment::{Run, PULSE_PLATEAU_ENDS};
pub use metrics::{AxisErrors, RunMetrics};
pub use reference::{ReferenceCsvError, ReferenceTable, REFERENCE_CSV_HEADER};

use std::fmt;

use crate::control::{CascadeController, CascadeParams, ControllerInputs};
use crate::kinematics::Pose;
use crate::params::ParamError;
use crate::plant::{Plant, PlantError, PlantParams};
use crate::sensors::Measurement;

/// One communication point of the closed loop: what a master records at `t_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    pub time: f64,
    pub reference: Pose,
    /// Plant sensor outputs at `t_k`, as the controller received them.
    pub measured: Measurement,
    pub true_pose: Pose,
    /// Controller outputs computed at `t_k`, applied by the plant over `[t_k, t_k + h]`.
    pub q_ref: [f64; 3],
    pub u: [f64; 3],
}

#[derive(Clone, Debug, PartialEq)]
pub enum ClosedLoopError {
    Controller(ParamError),
    Plant(PlantError),
    StepSize(f64),
}

impl fmt::Display for ClosedLoopError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ClosedLoopError::Controller(e) => write!(f, "controller: {e}"),
            ClosedLoopError::Plant(e) => write!(f, "plant: {e}"),
            ClosedLoopError::StepSize(h) => {
                write!(f, "communication step {h} s must be finite and > 0")
            }
        }
    }
}

impl std::error::Error for ClosedLoopError {}

/// Plant and controller stepped together at a fixed communication step.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    plant: Plant,
    controller: CascadeController,
    step_size: f64,
    step_index: u64,
}

impl ClosedLoop {
    pub fn new(
        plant: PlantParams,
        controller: CascadeParams,
        step_size: f64,
    ) -> Result<Self, ClosedLoopError> {
        if !(step_size.is_finite() && step_size > 0.0) {
            return Err(ClosedLoopError::StepSize(step_size));
        }
        Ok(Self {
            plant: Plant::new(plant, 0.0).map_err(ClosedLoopError::Plant)?,
            controller: CascadeController::new(controller, 0.0)
                .map_err(ClosedLoopError::Controller)?,
            step_size,
            step_index: 0,
        })
    }

    /// The current communication point `t_k = k·h`.
    pub fn time(&self) -> f64 {
        self.step_index as f64 * self.step_size
    }

    /// One communication step from `t_k` with `reference` sampled at `t_k`.
    pub fn step(&mut self, reference: Pose) -> Result<Record, ClosedLoopError> {
        let t = self.time();
        let h = self.step_size;
        let outputs = *self.plant.outputs();
        let inputs = ControllerInputs {
            reference,
            measured_pose: outputs.measured.pose,
            measured_strokes: outputs.measured.strokes,
        };
        self.controller.do_step(t, h, &inputs);
        let command = *self.controller.outputs();
        self.plant
            .step(command.u, t, h)
            .map_err(ClosedLoopError::Plant)?;
        self.step_index += 1;
        Ok(Record {
            time: t,
            reference,
            measured: outputs.measured,
            true_pose: outputs.true_pose,
            q_ref: command.q_ref,
            u: command.u,
        })
    }

    pub fn plant(&self) -> &Plant {
        &self.plant
    }
}

/// Runs `run` to its end and returns one record per communication point `t_0 … t_{N−1}`.
pub fn simulate(
    run: Run,
    plant: PlantParams,
    controller: CascadeParams,
    step_size: f64,
) -> Result<Vec<Record>, ClosedLoopError> {
    simulate_reference(
        |t| run.reference(t),
        run.steps(step_size),
        plant,
        controller,
        step_size,
    )
}

/// Runs `steps` communication steps of size `step_size` with the reference `reference(t_k)`
/// and returns one record per communication point `t_0 … t_{steps−1}`.
pub fn simulate_reference(
    reference: impl Fn(f64) -> Pose,
    steps: usize,
    plant: PlantParams,
    controller: CascadeParams,
    step_size: f64,
) -> Result<Vec<Record>, ClosedLoopError> {
    let mut loop_ = ClosedLoop::new(plant, controller, step_size)?;
    let mut records = Vec::with_capacity(steps);
    for _ in 0..steps {
        let reference = reference(loop_.time());
        records.push(loop_.step(reference)?);
    }
    Ok(records)
}

/// The number of communication steps of size `h` that reach `stop_time`: `stop_time / h`
/// where that is a whole number up to rounding (26 s at 1 ms: 26000, as [`Run::steps`]),
/// otherwise rounded up, so the run covers `stop_time`; at least 1.
pub fn steps_to(stop_time: f64, h: f64) -> usize {
    let n = stop_time / h;
    let whole = n.round();
    let steps = if (n - whole).abs() <= 1e-9 * whole.max(1.0) {
        whole
    } else {
        n.ceil()
    };
    (steps as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_to_counts_whole_steps_and_rounds_partial_ones_up() {
        assert_eq!(steps_to(26.0, 0.001), Run::Pulse.steps(0.001));
        assert_eq!(steps_to(40.0, 0.001), 40000);
        assert_eq!(steps_to(1.0005, 0.001), 1001);
        assert_eq!(steps_to(0.0001, 0.001), 1);
    }

    #[test]
    fn a_reference_run_of_a_paper_run_gives_its_records() {
        let h = 0.001;
        let plant = PlantParams::default();
        let controller = CascadeParams::default();
        let run = simulate(Run::Sine, plant, controller, h).unwrap();
        let own =
            simulate_reference(|t| Run::Sine.reference(t), 500, plant, controller, h).unwrap();
        assert_eq!(own.len(), 500);
        assert_eq!(own[..], run[..500]);
    }
}
