//! The paper's cascade: decoupled joint controllers at 1 ms inside a task-space loop at 60 ms.
//!
//! - [`JointController`]: one joint loop, (7) or (8) discretised by Tustin, output limited to
//!   the valve range with conditional-integration anti-windup.
//! - [`CascadeController`]: the whole controller of SPEC §5, the struct the FMU adapter wraps.
//!   It keeps its own inner and outer sample clocks, so any communication step gives the same
//!   samples, and it only uses the nominal inverse kinematics (never forward kinematics): the
//!   task loop closes on the measured pose.
//! - [`CascadeParams`], [`ControlMode`]: its configuration, validated once.

mod cascade;
mod cascade_params;
mod design;
mod fine_interpolator;
mod joint_controller;
mod joint_params;
mod mode;
mod reference_model;
mod sample_clock;
mod shaper;
mod task_shaper;
mod workspace;

pub use cascade::{
    CascadeController, ControllerInputs, ControllerMotion, ControllerOutputs, StepEvents,
};
pub use cascade_params::{
    CascadeParams, FF_GAIN, REFERENCE_ACCELERATION_LIMIT, REFERENCE_BANDWIDTH,
    REFERENCE_BANDWIDTH_RANGE, REFERENCE_JERK_LIMIT, REFERENCE_LIMIT, REFERENCE_SPEED_LIMIT,
};
pub use design::{JointDesign, UnknownJointDesign};
pub use fine_interpolator::FineInterpolator;
pub use joint_controller::{JointController, ERROR_LIMIT};
pub use joint_params::{JointControllerParams, PAPER_PREFIX, ROBUST_PREFIX};
pub use mode::{ControlMode, UnknownControlMode};
pub use reference_model::{InverseGains, ModelSample, ReferenceModel, ReferenceModelCoefficients};
pub(crate) use sample_clock::SampleClock;
pub use sample_clock::SampleInstants;
pub use shaper::SetPointShaper;
pub use task_shaper::{ShaperCoefficients, ShaperLimits, TaskShaper};
