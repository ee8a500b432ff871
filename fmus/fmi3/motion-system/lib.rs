//! The `MotionSystem` FMU's FMI 3.0 shared library: the generic FMI 3.0 functions exported for
//! the closed-loop adapter (plant and controller in one FMU). The FMI 2.0 library of the same
//! model is `fmus/motion-system`; everything else lives in the `pneumatic-platform` crate.

pneumatic_platform::export_fmi3!(pneumatic_platform::fmus::MotionSystemFmu);
