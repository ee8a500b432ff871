//! The `PneumaticPlatform` FMU's FMI 3.0 shared library: the generic FMI 3.0 functions exported
//! for its model adapter. The FMI 2.0 library of the same model is `fmus/pneumatic-platform`;
//! everything else lives in the `pneumatic-platform` crate.

pneumatic_platform::export_fmi3!(pneumatic_platform::fmus::PlantFmu);
