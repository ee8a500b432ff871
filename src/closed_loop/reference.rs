//! A reference trajectory of one's own: samples of the task-space reference read from a CSV
//! file, linearly interpolated between rows.
//!
//! The format (the `platform simulate --reference` file; Python's
//! `platform_cosim.experiments.references.read_reference_csv` reads it by the same rules, and both are
//! tested on every file of `tests/data/reference_csv/`):
//! - UTF-8 text; one leading byte-order mark is ignored (spreadsheets write one).
//! - Lines end with LF or CRLF (one `\r` before the `\n` is dropped; a `\r` elsewhere is
//!   part of the line). Line numbers in errors are physical lines from 1, blank ones counted.
//! - Only spaces and tabs are trimmed: around each value, and a line of nothing else is blank.
//!   Blank lines are ignored anywhere (before the header, between rows, at the end).
//! - The first non-blank line is the header `time,roll,pitch,heave`, exactly these names in
//!   this order (s, rad, rad, m: the FMUs' units and names without the `_ref` suffix).
//! - Every other non-blank line is a row of exactly 4 comma-separated values. No quoting:
//!   a value is a plain decimal number, `[+-]?(digits[.digits?] | .digits)([eE][+-]?digits)?`
//!   with ASCII digits (`1e-3`, `+2.5E+1`, `.5`, `5.` are numbers; `"0"`, `1_0`, `0x10`,
//!   `1,5`, an empty value are not). `nan`, `inf` and values that overflow are refused as not
//!   finite.
//! - The first row is at time 0 (the loop starts there, so a file that starts later would
//!   leave the start undefined); times increase strictly; at least two rows.
//! - Checks run in file order and the first failure is reported; within a row: the number of
//!   values, then each value in column order, then its time. Too few rows is reported at the
//!   last non-blank line.
//!
//! These rules are strict where a mistake would otherwise change the trajectory silently (a
//! quoted or grouped number, a missing value read as 0) and lenient where the meaning is
//! unambiguous (line endings, spaces, blank lines, a byte-order mark).
//!
//! Between two rows the reference moves linearly, after the last row it holds the last row's
//! value. Linear rather than held between rows: a trajectory sampled from a smooth motion
//! (a vehicle's recorded cues, a planner's output) then stays smooth whatever the sampling,
//! and a step is written as two rows a short time apart. Held after the last row, so that a
//! run longer than the file ends at rest on the final pose instead of extrapolating.

use std::fmt;

use crate::kinematics::Pose;

/// The header a reference CSV starts with.
pub const REFERENCE_CSV_HEADER: &str = "time,roll,pitch,heave";

/// What is wrong with a reference CSV, and on which line (1-based, the header is line 1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReferenceCsvError {
    pub line: usize,
    pub message: String,
}

impl fmt::Display for ReferenceCsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for ReferenceCsvError {}

/// The rows of a reference CSV: times (s) and poses, checked as the module describes.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceTable {
    times: Vec<f64>,
    poses: Vec<Pose>,
}

impl ReferenceTable {
    /// The table of `(time, pose)` rows, checked like a file's rows (line numbers count the
    /// rows from 2, as if a header preceded them).
    pub fn new(rows: &[(f64, Pose)]) -> Result<Self, ReferenceCsvError> {
        let mut table = Self {
            times: Vec::with_capacity(rows.len()),
            poses: Vec::with_capacity(rows.len()),
        };
        for (i, (time, pose)) in rows.iter().enumerate() {
            table.push(i + 2, *time, *pose)?;
        }
        table.check_complete(rows.len() + 1)?;
        Ok(table)
    }

    /// Parses the text of a reference CSV by the rules of the module documentation.
    pub fn parse_csv(text: &str) -> Result<Self, ReferenceCsvError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .split('\n')
            .enumerate()
            .map(|(i, line)| (i + 1, trim(line.strip_suffix('\r').unwrap_or(line))))
            .filter(|(_, line)| !line.is_empty());
        let Some((header_line, header)) = lines.next() else {
            return Err(error(
                1,
                format!("empty file; expected the header {REFERENCE_CSV_HEADER}"),
            ));
        };
        let columns: Vec<&str> = header.split(',').map(trim).collect();
        if columns.join(",") != REFERENCE_CSV_HEADER {
            return Err(error(
                header_line,
                format!("header is {header:?}; expected {REFERENCE_CSV_HEADER} (s, rad, rad, m)"),
            ));
        }
        let mut table = Self {
            times: Vec::new(),
            poses: Vec::new(),
        };
        let mut last_line = header_line;
        for (line, text) in lines {
            let fields: Vec<&str> = text.split(',').map(trim).collect();
            if fields.len() != 4 {
                return Err(error(
                    line,
                    format!(
                        "{} values; expected 4 ({REFERENCE_CSV_HEADER})",
                        fields.len()
                    ),
                ));
            }
            let mut values = [0.0; 4];
            for (k, (field, value)) in fields.iter().zip(values.iter_mut()).enumerate() {
                *value = parse_value(field).map_err(|problem| {
                    let shown = if field.is_empty() {
                        String::new()
                    } else {
                        format!(" {field:?}")
                    };
                    error(line, format!("{}{shown} {problem}", column_name(k)))
                })?;
            }
            table.push(line, values[0], Pose::new(values[1], values[2], values[3]))?;
            last_line = line;
        }
        table.check_complete(last_line)?;
        Ok(table)
    }

    fn push(&mut self, line: usize, time: f64, pose: Pose) -> Result<(), ReferenceCsvError> {
        let values = [time, pose.roll, pose.pitch, pose.heave];
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(error(
                line,
                format!("{} = {} is not finite", column_name(k), values[k]),
            ));
        }
        match self.times.last() {
            None if time != 0.0 => {
                return Err(error(
                    line,
                    format!("the first time is {time} s; the reference must start at time 0"),
                ))
            }
            Some(&previous) if time <= previous => {
                return Err(error(
                    line,
                    format!(
                        "time {time} s is not after the previous row's {previous} s; times must \
                         increase strictly"
                    ),
                ))
            }
            _ => {}
        }
        self.times.push(time);
        self.poses.push(pose);
        Ok(())
    }

    fn check_complete(&self, last_line: usize) -> Result<(), ReferenceCsvError> {
        if self.times.len() < 2 {
            return Err(error(
                last_line,
                format!(
                    "{} data row{}; a reference needs at least 2 (the first at time 0)",
                    self.times.len(),
                    if self.times.len() == 1 { "" } else { "s" }
                ),
            ));
        }
        Ok(())
    }

    /// The time of the last row, s: the default length of a run of this reference.
    pub fn last_time(&self) -> f64 {
        *self.times.last().unwrap_or(&0.0)
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The reference at `t`: linear between rows, the first row before it, the last after it.
    pub fn at(&self, t: f64) -> Pose {
        // The first row whose time is after t.
        let next = self.times.partition_point(|&time| time <= t);
        if next == 0 {
            return self.poses[0];
        }
        if next == self.times.len() {
            return self.poses[next - 1];
        }
        let (t0, t1) = (self.times[next - 1], self.times[next]);
        let (a, b) = (self.poses[next - 1], self.poses[next]);
        let s = (t - t0) / (t1 - t0);
        Pose::new(
            a.roll + (b.roll - a.roll) * s,
            a.pitch + (b.pitch - a.pitch) * s,
            a.heave + (b.heave - a.heave) * s,
        )
    }
}

/// Spaces and tabs only: any other character (a no-break space, a lone `\r`) is kept, so
/// that it makes the value not a number instead of being accepted by one reader and refused
/// by another.
fn trim(text: &str) -> &str {
    text.trim_matches(|c| c == ' ' || c == '\t')
}

/// One value of a row: a plain decimal number (see the module documentation), finite.
fn parse_value(field: &str) -> Result<f64, &'static str> {
    if field.is_empty() {
        return Err("is empty; every row needs 4 values");
    }
    let unsigned = field.strip_prefix(['+', '-']).unwrap_or(field);
    if ["nan", "inf", "infinity"]
        .iter()
        .any(|word| unsigned.eq_ignore_ascii_case(word))
    {
        return Err("is not finite");
    }
    if !is_plain_decimal(unsigned) {
        return Err(
            "is not a number (plain decimal such as -0.25 or 1e-3; no quotes, no '_' or ',' in \
             a number)",
        );
    }
    // The grammar is a subset of what `f64::from_str` accepts, so this cannot fail.
    let value: f64 = field.parse().map_err(|_| "is not a number")?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err("is not finite (too large for a 64-bit float)")
    }
}

/// `(digits [. digits?] | . digits) ([eE] [+-]? digits)?` with ASCII digits, no sign.
fn is_plain_decimal(text: &str) -> bool {
    fn digits(s: &str) -> (&str, &str) {
        let n = s.bytes().take_while(u8::is_ascii_digit).count();
        s.split_at(n)
    }
    let (whole, rest) = digits(text);
    let (fraction, rest) = match rest.strip_prefix('.') {
        Some(after) => digits(after),
        None => ("", rest),
    };
    if whole.is_empty() && fraction.is_empty() {
        return false;
    }
    match rest.strip_prefix(['e', 'E']) {
        None => rest.is_empty(),
        Some(exponent) => {
            let exponent = exponent.strip_prefix(['+', '-']).unwrap_or(exponent);
            let (exponent_digits, rest) = digits(exponent);
            !exponent_digits.is_empty() && rest.is_empty()
        }
    }
}

fn column_name(k: usize) -> &'static str {
    ["time", "roll", "pitch", "heave"][k]
}

fn error(line: usize, message: String) -> ReferenceCsvError {
    ReferenceCsvError { line, message }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_error(text: &str) -> ReferenceCsvError {
        ReferenceTable::parse_csv(text).unwrap_err()
    }

    #[test]
    fn rows_are_interpolated_linearly_and_held_after_the_last() {
        let table =
            ReferenceTable::parse_csv("time,roll,pitch,heave\n0,0,0,0\n2,0.1,-0.2,0.04\n").unwrap();
        let mid = table.at(0.5);
        assert!((mid.roll - 0.025).abs() < 1e-15, "{mid:?}");
        assert!((mid.pitch + 0.05).abs() < 1e-15, "{mid:?}");
        assert!((mid.heave - 0.01).abs() < 1e-15, "{mid:?}");
        assert_eq!(table.at(2.0), Pose::new(0.1, -0.2, 0.04));
        assert_eq!(table.at(7.0), Pose::new(0.1, -0.2, 0.04));
        assert_eq!(table.last_time(), 2.0);
        assert_eq!(table.len(), 2);
    }

    #[test]
    fn every_bad_file_names_its_line() {
        let cases = [
            ("time,roll,pitch\n0,0,0\n1,0,0\n", 1, "header"),
            (
                "time,roll,pitch,heave\n0,0,0,0\n1,0,x,0\n",
                3,
                "pitch \"x\" is not a number",
            ),
            (
                "time,roll,pitch,heave\n0,0,0,0\n0,0,0,0\n",
                3,
                "increase strictly",
            ),
            (
                "time,roll,pitch,heave\n0,0,0,0\n1,NaN,0,0\n",
                3,
                "roll \"NaN\" is not finite",
            ),
            (
                "time,roll,pitch,heave\n0.5,0,0,0\n1,0,0,0\n",
                2,
                "start at time 0",
            ),
            ("time,roll,pitch,heave\n0,0,0,0\n", 2, "at least 2"),
            ("time,roll,pitch,heave\n0,0,0,0\n\n1,0,0\n", 4, "3 values"),
            ("", 1, "empty"),
        ];
        for (text, line, needle) in cases {
            let e = parse_error(text);
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.to_string().contains(needle), "{text:?}: {e}");
        }
    }

    /// Every case of `tests/data/reference_csv/`, the files Python's reader is tested on too:
    /// each accepted with its row count and last row, or refused at its line.
    #[test]
    fn the_shared_reference_csv_cases_have_their_outcomes() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference_csv");
        let cases: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("cases.json")).unwrap())
                .unwrap();
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|name| name.ends_with(".csv"))
            .collect();
        files.sort();
        assert!(files.len() >= 30, "{files:?}");
        for name in &files {
            let text = String::from_utf8(std::fs::read(dir.join(name)).unwrap()).unwrap();
            let parsed = ReferenceTable::parse_csv(&text);
            if let Some(ok) = cases["ok"].get(name) {
                assert!(name.starts_with("ok_"), "{name}");
                let table = parsed.unwrap_or_else(|e| panic!("{name}: {e}"));
                assert_eq!(table.len() as u64, ok["rows"].as_u64().unwrap(), "{name}");
                let last: Vec<f64> = ok["last"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let pose = table.at(table.last_time());
                assert_eq!(
                    vec![table.last_time(), pose.roll, pose.pitch, pose.heave],
                    last,
                    "{name}"
                );
            } else if let Some(bad) = cases["bad"].get(name) {
                assert!(name.starts_with("bad_"), "{name}");
                let e = parsed.expect_err(name);
                assert_eq!(e.line as u64, bad["line"].as_u64().unwrap(), "{name}: {e}");
                let needle = bad["contains"].as_str().unwrap();
                assert!(
                    e.message.to_lowercase().contains(needle),
                    "{name}: {e:?} lacks {needle:?}"
                );
            } else {
                panic!("{name} is not listed in cases.json");
            }
        }
        let listed =
            cases["ok"].as_object().unwrap().len() + cases["bad"].as_object().unwrap().len();
        assert_eq!(
            listed,
            files.len(),
            "cases.json lists a file that does not exist"
        );
    }

    #[test]
    fn values_are_plain_decimals() {
        for good in [
            "0",
            "-0.0",
            "1e-3",
            "+2.5E+1",
            ".5",
            "5.",
            "12.25e-02",
            "1E5",
        ] {
            assert!(parse_value(good).is_ok(), "{good}");
        }
        for bad in [
            "", "\"0\"", "1_0", "0x10", "1.5.0", ".", "e5", "1e", "1e+", "++1", "1 0", "\u{a0}1",
            "NaN", "-inf", "Infinity", "1e400", "١",
        ] {
            assert!(parse_value(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn rows_given_in_code_are_checked_like_a_file() {
        let e = ReferenceTable::new(&[(0.0, Pose::HOME), (-1.0, Pose::HOME)]).unwrap_err();
        assert_eq!(e.line, 3);
        assert!(ReferenceTable::new(&[(0.0, Pose::HOME), (1.0, Pose::HOME)]).is_ok());
    }
}
