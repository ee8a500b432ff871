//! Kinematics of the RPSU-2SPS mechanism: pose, geometry, inverse and forward kinematics.
//!
//! The central passive RPSU chain suppresses x, y and yaw, so a pose is (roll, pitch, heave)
//! and the platform centre is at `(0, 0, z0 + heave)` (SPEC §2).

mod error;
mod forward;
mod geometry;
mod pose;
mod trig;

pub use error::KinematicsError;
pub use forward::{
    forward_kinematics, forward_kinematics_from, FkSolution, FK_MAX_ITERATIONS,
    FK_RESIDUAL_TOLERANCE,
};
pub use geometry::{Geometry, GeometryParams, LegEvaluation};
pub use pose::Pose;
pub use trig::sin_cos;
