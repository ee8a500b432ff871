//! The `CueingChain` FMU's FMI 3.0 shared library: the generic FMI 3.0 functions exported for
//! the composed adapter (motion cueing and MotionSystem in one FMU). The FMI 2.0 library of the
//! same model is `fmus/cueing-chain`; everything else lives in the `pneumatic-platform` crate.

pneumatic_platform::export_fmi3!(pneumatic_platform::fmus::CueingChainFmu);
