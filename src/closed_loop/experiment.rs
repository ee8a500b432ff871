//! The paper's two acceptance runs (SPEC §6), as reference signals.
//!
//! The formulas are written with the exact float operations the Python master uses, so the
//! FMU co-simulation and the in-process loop see bit-identical references.

use std::fmt;
use std::str::FromStr;

use crate::kinematics::Pose;

/// Heave pulse amplitude, m.
pub const PULSE_AMPLITUDE: f64 = 0.03;
/// Sine amplitudes: roll and pitch 4°, heave 0.04 m; frequency 0.82 rad/s.
pub const SINE_ANGLE_AMPLITUDE_DEG: f64 = 4.0;
pub const SINE_HEAVE_AMPLITUDE: f64 = 0.04;
pub const SINE_FREQUENCY: f64 = 0.82;
/// Ends of the six pulse plateaus (high, low, high, low, high, low), s.
pub const PULSE_PLATEAU_ENDS: [f64; 6] = [6.0, 10.0, 14.0, 18.0, 22.0, 26.0];
/// The sine run's RMS and largest errors skip its first 10 s (the start-up transient).
pub const SINE_METRICS_FROM: f64 = 10.0;
/// The pulse run's RMS and largest errors cover every record: its steps are what it tests,
/// and a transient is all a step response is.
pub const PULSE_METRICS_FROM: f64 = 0.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Run {
    /// Heave pulses of +0.03 m, period 8 s, 50 % duty, first rising edge at 2 s, 3 pulses.
    Pulse,
    /// Roll and pitch 4°·sin(0.82 t), heave 0.04 m·sin(0.82 t).
    Sine,
}

impl Run {
    pub const ALL: [Run; 2] = [Run::Pulse, Run::Sine];

    pub fn name(self) -> &'static str {
        match self {
            Run::Pulse => "pulse",
            Run::Sine => "sine",
        }
    }

    /// Length of the run, s.
    pub fn duration(self) -> f64 {
        match self {
            Run::Pulse => 26.0,
            Run::Sine => 40.0,
        }
    }

    /// Number of communication steps of size `h` in the run.
    pub fn steps(self, h: f64) -> usize {
        (self.duration() / h).round() as usize
    }

    /// The task-space reference at `t`.
    pub fn reference(self, t: f64) -> Pose {
        match self {
            Run::Pulse => {
                let phase = t - 2.0;
                let high = (0.0..24.0).contains(&phase) && phase % 8.0 < 4.0;
                Pose::new(0.0, 0.0, if high { PULSE_AMPLITUDE } else { 0.0 })
            }
            Run::Sine => {
                let a = SINE_ANGLE_AMPLITUDE_DEG.to_radians();
                let s = (SINE_FREQUENCY * t).sin();
                Pose::new(a * s, a * s, SINE_HEAVE_AMPLITUDE * s)
            }
        }
    }

    /// Amplitude of the reference on each axis (roll, pitch, heave), for relative errors.
    pub fn amplitude(self) -> [f64; 3] {
        match self {
            Run::Pulse => [0.0, 0.0, PULSE_AMPLITUDE],
            Run::Sine => {
                let a = SINE_ANGLE_AMPLITUDE_DEG.to_radians();
                [a, a, SINE_HEAVE_AMPLITUDE]
            }
        }
    }
}

impl fmt::Display for Run {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Run {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "pulse" => Ok(Run::Pulse),
            "sine" => Ok(Run::Sine),
            _ => Err(format!("unknown run '{s}': expected pulse or sine")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulse_has_three_pulses_with_edges_at_the_stated_times() {
        let h = 0.001;
        let heave: Vec<f64> = (0..Run::Pulse.steps(h))
            .map(|k| Run::Pulse.reference(k as f64 * h).heave)
            .collect();
        let rising: Vec<usize> = (1..heave.len())
            .filter(|&k| heave[k] > heave[k - 1])
            .collect();
        let falling: Vec<usize> = (1..heave.len())
            .filter(|&k| heave[k] < heave[k - 1])
            .collect();
        assert_eq!(rising, vec![2000, 10000, 18000]);
        assert_eq!(falling, vec![6000, 14000, 22000]);
        assert_eq!(heave.len(), 26000);
    }
}
