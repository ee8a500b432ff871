//! The `CueingChain` FMU's shared library: the generic FMI 2.0 functions exported for the
//! composed adapter (motion cueing and MotionSystem in one FMU). Everything else lives in the
//! `pneumatic-platform` crate.

pneumatic_platform::export_fmi2!(pneumatic_platform::fmus::CueingChainFmu);
