//! Value parsers shared by the commands: clap reports their errors naming the argument,
//! with exit status 2.

/// A time in seconds that must be finite and > 0 (`--step`, `--stop-time`).
pub fn positive_seconds(text: &str) -> Result<f64, String> {
    let v = number(text)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} s: must be finite and > 0"))
    }
}

/// A time in seconds that must be finite and >= 0 (`--metrics-from`).
pub fn non_negative_seconds(text: &str) -> Result<f64, String> {
    let v = number(text)?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} s: must be finite and >= 0"))
    }
}

fn number(text: &str) -> Result<f64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))
}
