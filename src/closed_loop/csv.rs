//! CSV of a closed-loop run, with the FMUs' variable names as column names and every value
//! printed with Rust's shortest round-trip formatting, so a reader gets the exact f64 back.

use std::io::{self, Write};

use super::Record;

pub const CSV_HEADER: &str = "time,roll_ref,pitch_ref,heave_ref,roll,pitch,heave,\
roll_true,pitch_true,heave_true,q[1],q[2],q[3],q_ref[1],q_ref[2],q_ref[3],u[1],u[2],u[3]";

pub fn write_csv(mut out: impl Write, records: &[Record]) -> io::Result<()> {
    writeln!(out, "{CSV_HEADER}")?;
    for r in records {
        write_csv_row(&mut out, r)?;
    }
    out.flush()
}

/// One record as a row of [`CSV_HEADER`]'s columns, newline included.
pub fn write_csv_row(mut out: impl Write, r: &Record) -> io::Result<()> {
    let values = [
        r.time,
        r.reference.roll,
        r.reference.pitch,
        r.reference.heave,
        r.measured.pose.roll,
        r.measured.pose.pitch,
        r.measured.pose.heave,
        r.true_pose.roll,
        r.true_pose.pitch,
        r.true_pose.heave,
        r.measured.strokes[0],
        r.measured.strokes[1],
        r.measured.strokes[2],
        r.q_ref[0],
        r.q_ref[1],
        r.q_ref[2],
        r.u[0],
        r.u[1],
        r.u[2],
    ];
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        write!(out, "{v:?}")?;
    }
    out.write_all(b"\n")
}
