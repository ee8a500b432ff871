//! Which loops the controller closes.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The control scheme (SPEC §5). The FMUs declare it as an Integer parameter `mode` with the
/// values of [`ControlMode::to_fmi`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ControlMode {
    /// Joint control only: `q_ref = IK_nominal(y_ref)` every inner sample (the paper's Fig. 5).
    Joint,
    /// The paper's kinematic task-space cascade, Fig. 8 and (16).
    #[default]
    Cascade,
    /// The cascade with the reference followed: every leg follows one reference model with
    /// the actuator's inverse fed forward; the integrator only removes the mismatch.
    CascadeFeedforward,
}

impl ControlMode {
    /// Every mode, in the order of its FMI value.
    pub const ALL: [ControlMode; 3] = [
        ControlMode::Joint,
        ControlMode::Cascade,
        ControlMode::CascadeFeedforward,
    ];

    /// The smallest and largest FMI value, the `min` and `max` of the `mode` variable.
    pub const FMI_RANGE: (i32, i32) = (1, 3);

    /// The mode with FMI value `value` (1, 2, 3), if any.
    pub fn from_fmi(value: i32) -> Option<Self> {
        match value {
            1 => Some(ControlMode::Joint),
            2 => Some(ControlMode::Cascade),
            3 => Some(ControlMode::CascadeFeedforward),
            _ => None,
        }
    }

    /// The FMI value: 1 joint, 2 cascade, 3 cascade_ff.
    pub fn to_fmi(self) -> i32 {
        match self {
            ControlMode::Joint => 1,
            ControlMode::Cascade => 2,
            ControlMode::CascadeFeedforward => 3,
        }
    }

    /// Whether the controller interpolates a reference held over a communication step of
    /// several samples across them (`cascade_ff`, [`FineInterpolator`](super::FineInterpolator)).
    pub fn interpolates_held_reference(self) -> bool {
        self == ControlMode::CascadeFeedforward
    }

    /// The name used by the SPEC, the FMU's `mode` description and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            ControlMode::Joint => "joint",
            ControlMode::Cascade => "cascade",
            ControlMode::CascadeFeedforward => "cascade_ff",
        }
    }
}

impl fmt::Display for ControlMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A mode name that is none of `joint`, `cascade`, `cascade_ff`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownControlMode {
    pub given: String,
}

impl fmt::Display for UnknownControlMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown control mode {:?}; expected one of joint, cascade, cascade_ff",
            self.given
        )
    }
}

impl std::error::Error for UnknownControlMode {}

impl FromStr for ControlMode {
    type Err = UnknownControlMode;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ControlMode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownControlMode {
                given: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi_values_and_names_round_trip() {
        for (value, mode) in (1..=3).zip(ControlMode::ALL) {
            assert_eq!(ControlMode::from_fmi(value), Some(mode));
            assert_eq!(mode.to_fmi(), value);
            assert_eq!(mode.name().parse::<ControlMode>(), Ok(mode));
        }
        assert_eq!(ControlMode::from_fmi(0), None);
        assert_eq!(ControlMode::from_fmi(4), None);
        let (min, max) = ControlMode::FMI_RANGE;
        assert_eq!(
            (min..=max).map(ControlMode::from_fmi).collect::<Vec<_>>(),
            ControlMode::ALL.map(Some).to_vec(),
            "FMI_RANGE is exactly the values of ALL"
        );
        assert_eq!(
            ControlMode::from_fmi(1).map(ControlMode::name),
            Some("joint")
        );
        assert_eq!(ControlMode::CascadeFeedforward.name(), "cascade_ff");
        let err = "Cascade".parse::<ControlMode>().unwrap_err();
        assert!(err.to_string().contains("cascade_ff"), "{err}");
    }
}
