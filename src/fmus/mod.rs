//! The FMUs: thin adapters that declare each variable once over the model core, and the
//! closed loop composed of two of them, and the cueing chain composed of the cueing and
//! that loop.

mod controller_fmu;
mod cueing_chain_fmu;
mod cueing_fmu;
mod cueing_preview;
mod declare;
mod motion_system_fmu;
mod pages;
mod plant_fmu;
mod workspace_log;

pub use controller_fmu::{ControllerFmu, LARGEST_STABLE_STEP};
pub use cueing_chain_fmu::CueingChainFmu;
pub use cueing_fmu::CueingFmu;
pub use cueing_preview::{PREVIEW_FILE, PREVIEW_RESOURCE};
pub use motion_system_fmu::MotionSystemFmu;
pub use plant_fmu::PlantFmu;
