//! FMI 2.0's rules for causality, variability and initial (section 2.2.7, the tables of
//! allowed combinations and of `initial`'s defaults), and what they imply for `start`.
//!
//! | causality \ variability | constant | fixed/tunable | discrete/continuous |
//! |---|---|---|---|
//! | parameter           | -        | exact             | -                            |
//! | calculatedParameter | -        | calculated, approx | -                           |
//! | input               | -        | -                 | (no initial; start required) |
//! | output              | exact    | -                 | calculated, exact, approx    |
//! | local               | exact    | calculated, approx | calculated, exact, approx   |
//! | independent         | -        | -                 | continuous only, no initial, no start |
//!
//! The first initial listed is the default when the attribute is absent. Only Real variables
//! may be continuous.
//!
//! FMI 3.0's table is the same for every combination this crate declares; it
//! adds structural parameters (not used here) and gives inputs the implicit initial `exact`,
//! which is what an input without `initial` means in both standards. So the FMI 3.0 writer
//! applies these rules unchanged.

use crate::fmi::{Causality, Initial, Variability};

use super::DescriptionError;

/// What the rules make of one declaration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Classified {
    /// `initial` after applying the default; `None` for inputs and the independent variable.
    pub effective_initial: Option<Initial>,
    /// Whether the `start` attribute is written (required there, forbidden elsewhere).
    pub has_start: bool,
}

impl Classified {
    /// Whether ModelStructure lists the variable as an initial unknown: an output its
    /// initialization computes or approximates, or a calculated parameter (FMI 2.0 section
    /// 2.2.8; the same set in FMI 3.0, where this crate declares no states).
    pub fn is_initial_unknown(&self, causality: Causality) -> bool {
        match causality {
            Causality::Output => matches!(
                self.effective_initial,
                Some(Initial::Calculated | Initial::Approx)
            ),
            Causality::CalculatedParameter => true,
            _ => false,
        }
    }
}

/// Checks one declaration against the tables and derives its effective initial and whether
/// it carries a start value.
pub fn classify(
    variable: &'static str,
    causality: Causality,
    variability: Variability,
    declared_initial: Option<Initial>,
    is_real: bool,
) -> Result<Classified, DescriptionError> {
    use Causality as C;
    use Initial as I;
    use Variability as V;

    let illegal = || DescriptionError::IllegalCausalityVariability {
        variable,
        causality,
        variability,
    };
    let allowed: &[Initial] = match (causality, variability) {
        (C::Parameter, V::Fixed | V::Tunable) => &[I::Exact],
        (C::CalculatedParameter, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Input, V::Discrete | V::Continuous) => &[],
        (C::Output, V::Constant) => &[I::Exact],
        (C::Output, V::Discrete | V::Continuous) => &[I::Calculated, I::Exact, I::Approx],
        (C::Local, V::Constant) => &[I::Exact],
        (C::Local, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Local, V::Discrete | V::Continuous) => &[I::Calculated, I::Exact, I::Approx],
        (C::Independent, V::Continuous) => &[],
        _ => return Err(illegal()),
    };
    if variability == V::Continuous && !is_real {
        return Err(DescriptionError::ContinuousNonReal { variable });
    }
    if causality == C::Independent && !is_real {
        return Err(illegal());
    }

    let effective_initial = match (declared_initial, allowed.first()) {
        (None, default) => default.copied(),
        (Some(_), None) => {
            return Err(DescriptionError::InitialNotAllowed {
                variable,
                causality,
            })
        }
        (Some(initial), Some(_)) if allowed.contains(&initial) => Some(initial),
        (Some(initial), Some(_)) => {
            return Err(DescriptionError::IllegalInitial {
                variable,
                causality,
                variability,
                initial,
            })
        }
    };
    let has_start = causality == C::Input
        || matches!(effective_initial, Some(Initial::Exact | Initial::Approx));
    Ok(Classified {
        effective_initial,
        has_start,
    })
}

#[cfg(test)]
mod tests {
    use super::super::common::{causality_name, initial_name, variability_name};
    use super::*;

    const CAUSALITIES: [Causality; 6] = [
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
        Causality::Independent,
    ];
    const VARIABILITIES: [Variability; 5] = [
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ];
    const INITIALS: [Option<Initial>; 4] = [
        None,
        Some(Initial::Exact),
        Some(Initial::Approx),
        Some(Initial::Calculated),
    ];

    /// The legal effective (causality, variability, initial) triples, transcribed from fmpy's
    /// `legal_combinations` (fmpy/validation.py) as an independent statement of the table.
    /// One deliberate difference: fmpy gives inputs the effective initial `exact` (FMI 3.0's
    /// default); FMI 2.0 forbids `initial` on inputs, so they appear here without one.
    const LEGAL: &[(&str, &str, Option<&str>)] = &[
        ("parameter", "fixed", Some("exact")),
        ("parameter", "tunable", Some("exact")),
        ("calculatedParameter", "fixed", Some("calculated")),
        ("calculatedParameter", "fixed", Some("approx")),
        ("calculatedParameter", "tunable", Some("calculated")),
        ("calculatedParameter", "tunable", Some("approx")),
        ("input", "discrete", None),
        ("input", "continuous", None),
        ("output", "constant", Some("exact")),
        ("output", "discrete", Some("calculated")),
        ("output", "discrete", Some("exact")),
        ("output", "discrete", Some("approx")),
        ("output", "continuous", Some("calculated")),
        ("output", "continuous", Some("exact")),
        ("output", "continuous", Some("approx")),
        ("local", "constant", Some("exact")),
        ("local", "fixed", Some("calculated")),
        ("local", "fixed", Some("approx")),
        ("local", "tunable", Some("calculated")),
        ("local", "tunable", Some("approx")),
        ("local", "discrete", Some("calculated")),
        ("local", "discrete", Some("exact")),
        ("local", "discrete", Some("approx")),
        ("local", "continuous", Some("calculated")),
        ("local", "continuous", Some("exact")),
        ("local", "continuous", Some("approx")),
        ("independent", "continuous", None),
    ];

    #[test]
    fn every_combination_agrees_with_the_transcribed_table() {
        for c in CAUSALITIES {
            for v in VARIABILITIES {
                let (cn, vn) = (causality_name(c), variability_name(v));
                let pair_exists = LEGAL.iter().any(|&(lc, lv, _)| lc == cn && lv == vn);
                for declared in INITIALS {
                    let result = classify("x", c, v, declared, true);
                    let declared_name = declared.map(initial_name);
                    let expected_legal = match declared_name {
                        Some(initial) => LEGAL.contains(&(cn, vn, Some(initial))),
                        None => pair_exists,
                    };
                    match result {
                        Ok(classified) => {
                            assert!(expected_legal, "accepted {cn}/{vn}/{declared_name:?}");
                            let effective = classified.effective_initial.map(initial_name);
                            assert!(
                                LEGAL.contains(&(cn, vn, effective)),
                                "{cn}/{vn}: default initial {effective:?} is not legal"
                            );
                            // Start is required for exact/approx and inputs, and forbidden
                            // for calculated and the independent variable.
                            let start_required =
                                matches!(effective, Some("exact" | "approx")) || cn == "input";
                            assert_eq!(classified.has_start, start_required, "{cn}/{vn}");
                        }
                        Err(error) => assert!(
                            !expected_legal,
                            "rejected the legal {cn}/{vn}/{declared_name:?}: {error}"
                        ),
                    }
                }
            }
        }
    }

    #[test]
    fn defaults_follow_the_standard() {
        let default = |c, v| classify("x", c, v, None, true).map(|k| k.effective_initial);
        assert_eq!(
            default(Causality::Parameter, Variability::Fixed),
            Ok(Some(Initial::Exact))
        );
        assert_eq!(
            default(Causality::CalculatedParameter, Variability::Tunable),
            Ok(Some(Initial::Calculated))
        );
        assert_eq!(
            default(Causality::Output, Variability::Continuous),
            Ok(Some(Initial::Calculated))
        );
        assert_eq!(
            default(Causality::Output, Variability::Constant),
            Ok(Some(Initial::Exact))
        );
        assert_eq!(default(Causality::Input, Variability::Continuous), Ok(None));
    }

    #[test]
    fn continuous_is_for_reals_only() {
        assert_eq!(
            classify("n", Causality::Output, Variability::Continuous, None, false),
            Err(DescriptionError::ContinuousNonReal { variable: "n" })
        );
        assert!(classify("n", Causality::Output, Variability::Discrete, None, false).is_ok());
        assert!(classify(
            "t",
            Causality::Independent,
            Variability::Continuous,
            None,
            false
        )
        .is_err());
    }

    #[test]
    fn input_with_initial_is_named_in_the_error() {
        let error = classify(
            "u[2]",
            Causality::Input,
            Variability::Continuous,
            Some(Initial::Exact),
            true,
        )
        .unwrap_err();
        assert_eq!(
            error,
            DescriptionError::InitialNotAllowed {
                variable: "u[2]",
                causality: Causality::Input
            }
        );
        assert!(error.to_string().contains("u[2]"), "{error}");
    }
}
