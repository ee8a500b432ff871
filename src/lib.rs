//! SIMPRO 3-DOF pneumatic motion platform (RPSU-2SPS: roll, pitch, heave) and the kinematic
//! task-space cascade controller of Izaguirre, Hernández and Urquijo, exported as FMI 2.0
//! Co-Simulation FMUs.
//!
//! The physics and control modules know nothing of FMI; `fmi` is a generic FMI layer (with its FMI 2.0
//! backend `fmi::fmi2`) and
//! `fmus` holds the two thin adapters that declare each FMU's variables once.

pub mod actuator;
pub mod analysis;
pub mod closed_loop;
pub mod control;
pub mod cueing;
pub mod fmi;
pub mod fmus;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod sampling;
pub mod sensors;
#[cfg(test)]
mod test_numbers;
