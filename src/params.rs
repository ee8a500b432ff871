//! Parameter validation errors shared by every model.
//!
//! Parameters are validated once, when a model is built, so that the per-step code can trust
//! them. The error names the parameter exactly as the FMU declares it, so a user reading the
//! FMI log knows which start value to fix.

use std::fmt;

/// A parameter value that a model refuses.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name as the FMU declares it, for example `stroke` or `azimuth[2]`.
    pub parameter: String,
    /// The value that was refused.
    pub value: f64,
    /// What the value must satisfy, for example `must be > 0`.
    pub requirement: String,
}

impl ParamError {
    pub fn new(parameter: impl Into<String>, value: f64, requirement: impl Into<String>) -> Self {
        Self {
            parameter: parameter.into(),
            value,
            requirement: requirement.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter {} = {}: {}",
            self.parameter, self.value, self.requirement
        )
    }
}

impl std::error::Error for ParamError {}

/// The values a single parameter may take, whatever the others are: the one place a range is
/// written down. The model validates with [`Range::check`] and the FMU declares the same
/// bounds as `min`/`max` in modelDescription.xml (`crate::fmus::declare::within`), so the
/// two cannot disagree. Every range also requires a finite value.
///
/// FMI 2.0 bounds are inclusive; a strict lower bound (`> 0`) is declared as `min = 0` and
/// refused by the model at exactly 0 (the documentation page says `> 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The lower bound, if any.
    pub min: Option<f64>,
    /// The upper bound (inclusive), if any.
    pub max: Option<f64>,
    /// Whether `min` itself is refused (`> min` rather than `>= min`).
    pub min_exclusive: bool,
}

impl Range {
    /// Any finite value.
    pub const FINITE: Range = Range {
        min: None,
        max: None,
        min_exclusive: false,
    };
    /// Finite and `> 0`: lengths, gains, periods, limits.
    pub const POSITIVE: Range = Range {
        min: Some(0.0),
        max: None,
        min_exclusive: true,
    };
    /// Finite and `>= 0`: standard deviations, gains that 0 switches off.
    pub const NON_NEGATIVE: Range = Range {
        min: Some(0.0),
        max: None,
        min_exclusive: false,
    };

    /// `[min, max]`, both inclusive.
    pub const fn closed(min: f64, max: f64) -> Range {
        Range {
            min: Some(min),
            max: Some(max),
            min_exclusive: false,
        }
    }

    /// Whether `value` is finite and inside the range.
    pub fn contains(&self, value: f64) -> bool {
        let above_min = match self.min {
            Some(min) if self.min_exclusive => value > min,
            Some(min) => value >= min,
            None => true,
        };
        value.is_finite() && above_min && self.max.is_none_or(|max| value <= max)
    }

    /// What a value must satisfy, as the error says it: `must be finite and > 0`.
    pub fn requirement(&self) -> String {
        match (self.min, self.max) {
            (Some(min), Some(max)) => format!("must lie in [{min}, {max}]"),
            (Some(min), None) if self.min_exclusive => format!("must be finite and > {min}"),
            (Some(min), None) => format!("must be finite and >= {min}"),
            (None, Some(max)) => format!("must be finite and <= {max}"),
            (None, None) => "must be finite".into(),
        }
    }

    /// Refuses `value` outside the range, naming `parameter`.
    pub fn check(&self, parameter: impl Into<String>, value: f64) -> Result<(), ParamError> {
        if self.contains(value) {
            Ok(())
        } else {
            Err(ParamError::new(parameter, value, self.requirement()))
        }
    }
}

/// Checks that `value` is finite and strictly positive ([`Range::POSITIVE`]).
pub fn require_positive(parameter: impl Into<String>, value: f64) -> Result<(), ParamError> {
    Range::POSITIVE.check(parameter, value)
}

/// Checks that `value` is finite ([`Range::FINITE`]).
pub fn require_finite(parameter: impl Into<String>, value: f64) -> Result<(), ParamError> {
    Range::FINITE.check(parameter, value)
}

/// Checks that `value` is finite and not negative ([`Range::NON_NEGATIVE`]).
pub fn require_non_negative(parameter: impl Into<String>, value: f64) -> Result<(), ParamError> {
    Range::NON_NEGATIVE.check(parameter, value)
}

/// The FMI name of element `index` (0-based) of an array parameter: `name[index + 1]`.
pub fn element_name(name: &str, index: usize) -> String {
    format!("{}[{}]", name, index + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_check_their_bounds_and_say_them() {
        let positive = Range::POSITIVE.check("x", 0.0).unwrap_err();
        assert_eq!(
            positive.to_string(),
            "invalid parameter x = 0: must be finite and > 0"
        );
        assert!(Range::POSITIVE.contains(1e-300));
        assert!(Range::NON_NEGATIVE.contains(0.0));
        assert!(!Range::NON_NEGATIVE.contains(-1e-300));
        let closed = Range::closed(0.5, 2.0);
        assert!(closed.contains(0.5) && closed.contains(2.0));
        assert!(!closed.contains(2.0000001) && !closed.contains(f64::NAN));
        assert_eq!(closed.requirement(), "must lie in [0.5, 2]");
        assert!(!Range::FINITE.contains(f64::INFINITY));
        assert_eq!(
            Range::NON_NEGATIVE
                .check("s", -1.0)
                .unwrap_err()
                .requirement,
            "must be finite and >= 0"
        );
    }
}
