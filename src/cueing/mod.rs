//! Motion cueing (SPEC §9): the classical washout that turns a vehicle's motion at the
//! driver's head into platform references within the workspace, the vestibular models that
//! measure how a driver perceives cues, and the metrics of a run.

mod algorithm;
pub mod evaluation;
mod guard;
mod head;
pub mod metrics;
mod params;
pub mod predictive;
pub mod random_drive;
mod tilt;
pub mod tuning;
pub mod tustin;
pub mod vestibular;
mod washout;

pub use algorithm::Cueing;
pub use guard::Guard;
pub use head::HeadKinematics;
pub use params::{Algorithm, CueingParams, G};
pub use tilt::{TiltFollower, TiltLimits};
pub use washout::{CueingOutputs, MotionCueing, VehicleCues};

#[cfg(test)]
mod tests;
