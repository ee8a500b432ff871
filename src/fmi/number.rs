//! Writing an f64 as an `xs:double` that reads back to the same bits.
//!
//! Rust's `Display` and `LowerExp` for f64 both print the shortest string that round-trips.
//! `Display` never uses an exponent, which makes 1e-300 three hundred characters long, so
//! very small and very large magnitudes use the exponent form instead. Both forms are valid
//! `xs:double` lexical values. NaN and infinities have no place in a start value or a bound,
//! so they are refused rather than written as `NaN`/`INF`.

/// Magnitudes in `[SMALLEST_PLAIN, LARGEST_PLAIN)` are printed without an exponent.
const SMALLEST_PLAIN: f64 = 1e-5;
const LARGEST_PLAIN: f64 = 1e16;

/// The exact, shortest `xs:double` text of a finite value; `None` for NaN and infinities.
pub fn format_f64(value: f64) -> Option<String> {
    if !value.is_finite() {
        return None;
    }
    let magnitude = value.abs();
    if magnitude == 0.0 || (SMALLEST_PLAIN..LARGEST_PLAIN).contains(&magnitude) {
        Some(format!("{value}"))
    } else {
        Some(format!("{value:e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `xs:double` lexical space for finite values (XML Schema Part 2, 3.2.5.1):
    /// an optional sign, a decimal mantissa, an optional exponent.
    fn is_xs_double(text: &str) -> bool {
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(at) => (&text[..at], Some(&text[at + 1..])),
            None => (text, None),
        };
        let unsigned = mantissa.strip_prefix(['+', '-']).unwrap_or(mantissa);
        let (whole, fraction) = match unsigned.split_once('.') {
            Some((whole, fraction)) => (whole, fraction),
            None => (unsigned, ""),
        };
        let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        let mantissa_ok =
            digits(whole) && digits(fraction) && !(whole.is_empty() && fraction.is_empty());
        let exponent_ok = exponent.is_none_or(|e| {
            let e = e.strip_prefix(['+', '-']).unwrap_or(e);
            !e.is_empty() && digits(e)
        });
        mantissa_ok && exponent_ok
    }

    fn assert_exact(value: f64) {
        let text = format_f64(value).expect("finite");
        assert!(is_xs_double(&text), "{text} is not an xs:double");
        let back: f64 = text.parse().expect("parses");
        assert_eq!(
            back.to_bits(),
            value.to_bits(),
            "{value:?} written as {text}"
        );
    }

    #[test]
    fn special_values_round_trip_and_stay_short() {
        for value in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-9,
            -1e-9,
            1e-5,
            9.999999999999999e-6,
            1e16,
            1e300,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            std::f64::consts::PI,
        ] {
            assert_exact(value);
            assert!(format_f64(value).is_some_and(|t| t.len() <= 24));
        }
        assert_eq!(format_f64(1e-9).as_deref(), Some("1e-9"));
        assert_eq!(format_f64(0.25).as_deref(), Some("0.25"));
    }

    #[test]
    fn arbitrary_bit_patterns_round_trip() {
        // Random bit patterns cover every exponent range.
        let mut numbers = crate::test_numbers::Numbers(0x9E37_79B9_7F4A_7C15);
        for _ in 0..20_000 {
            let value = f64::from_bits(numbers.next());
            if value.is_finite() {
                assert_exact(value);
            }
        }
    }

    #[test]
    fn non_finite_values_are_refused() {
        assert_eq!(format_f64(f64::NAN), None);
        assert_eq!(format_f64(f64::INFINITY), None);
        assert_eq!(format_f64(f64::NEG_INFINITY), None);
    }
}
