//! The cueing algorithm the parameters choose (`algorithm`: 1 classical washout, 2
//! predictive), behind one interface for the FMU and the in-process chain.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::evaluation::Manoeuvre;
use super::params::{Algorithm, CueingParams};
use super::predictive::PredictiveCueing;
use super::washout::{CueingOutputs, MotionCueing, VehicleCues};
use crate::params::ParamError;

/// A running cueing algorithm. The washout stays inline, as the FMU held it before; the
/// planner is boxed (it allocates at initialisation anyway). The size difference costs
/// nothing: one per FMU instance, never moved on the hot path.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Cueing {
    Classical(MotionCueing),
    Predictive(Box<PredictiveCueing>),
}

impl Cueing {
    pub fn new(params: CueingParams, start_time: f64) -> Result<Cueing, ParamError> {
        Ok(match params.algorithm {
            Algorithm::Classical => Cueing::Classical(MotionCueing::new(params, start_time)?),
            Algorithm::Predictive => {
                Cueing::Predictive(Box::new(PredictiveCueing::new(params, start_time)?))
            }
        })
    }

    pub fn params(&self) -> &CueingParams {
        match self {
            Cueing::Classical(c) => c.params(),
            Cueing::Predictive(p) => p.params(),
        }
    }

    pub fn outputs(&self) -> &CueingOutputs {
        match self {
            Cueing::Classical(c) => c.outputs(),
            Cueing::Predictive(p) => p.outputs(),
        }
    }

    pub fn simulator(&self) -> VehicleCues {
        match self {
            Cueing::Classical(c) => c.simulator(),
            Cueing::Predictive(p) => p.simulator(),
        }
    }

    /// Solves of the predictive planner that gave no plan (0 for the washout).
    pub fn solver_fallbacks(&self) -> u64 {
        match self {
            Cueing::Classical(_) => 0,
            Cueing::Predictive(p) => p.fallbacks(),
        }
    }

    /// Runs `[t, t + h)` with `cues` held; the first solver fallback of the run, described,
    /// if it happened in this step.
    pub fn do_step(&mut self, t: f64, h: f64, cues: &VehicleCues) -> Option<String> {
        match self {
            Cueing::Classical(c) => {
                c.do_step(t, h, cues);
                None
            }
            Cueing::Predictive(p) => p.do_step(t, h, cues).first_fallback,
        }
    }

    /// The predictive planner's preview of the drive (ignored by the washout).
    pub fn set_preview(&mut self, preview: Option<Arc<Manoeuvre>>, start: f64) {
        if let Cueing::Predictive(p) = self {
            p.set_preview(preview, start);
        }
    }

    /// The preview of a planner restored from an FMU state (see
    /// [`PredictiveCueing::restore_preview`]; the washout ignores it).
    pub fn restore_preview(
        &mut self,
        preview: Option<Arc<Manoeuvre>>,
        start: f64,
    ) -> Result<(), String> {
        match self {
            Cueing::Classical(_) => Ok(()),
            Cueing::Predictive(p) => p.restore_preview(preview, start),
        }
    }

    pub fn check_consistent(&self) -> Result<(), String> {
        if self.params().algorithm
            != match self {
                Cueing::Classical(_) => Algorithm::Classical,
                Cueing::Predictive(_) => Algorithm::Predictive,
            }
        {
            return Err("it runs another algorithm than its parameters choose".into());
        }
        match self {
            Cueing::Classical(c) => c.check_consistent(),
            Cueing::Predictive(p) => p.check_consistent(),
        }
    }
}
