//! Output that reports its write errors instead of panicking as `println!` does (on a full
//! disk, `/dev/full`, a closed pipe): every write is checked, every stream flushed.

use std::fs::File;
use std::io::{self, BufWriter, Write};

use crate::failure::{Failure, Outcome};

/// Where a command writes: a file it created, stdout or stderr, with the name its errors use.
pub struct Output {
    name: String,
    writer: Box<dyn Write>,
}

impl Output {
    pub fn stdout() -> Self {
        Self {
            name: "stdout".into(),
            writer: Box::new(BufWriter::new(io::stdout().lock())),
        }
    }

    pub fn stderr() -> Self {
        Self {
            name: "stderr".into(),
            writer: Box::new(io::stderr().lock()),
        }
    }

    /// `path`, created (or truncated) now, before any computation, so a path that cannot be
    /// written fails at once; `-` is stdout.
    pub fn create(path: &str) -> Result<Self, Failure> {
        if path == "-" {
            return Ok(Self::stdout());
        }
        let file = File::create(path)
            .map_err(|e| Failure::runtime(format!("cannot create {path}: {e}")))?;
        Ok(Self {
            name: path.to_owned(),
            writer: Box::new(BufWriter::new(file)),
        })
    }

    /// Writes everything `write` writes, then flushes: any error is the command's failure.
    pub fn write_with(&mut self, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Outcome {
        write(&mut self.writer)
            .and_then(|()| self.writer.flush())
            .map_err(|e| Failure::write(&self.name, e))
    }

    pub fn write_text(&mut self, text: &str) -> Outcome {
        self.write_with(|w| w.write_all(text.as_bytes()))
    }

    /// `value` as pretty JSON and a newline.
    pub fn write_json(&mut self, value: &serde_json::Value) -> Outcome {
        let text = serde_json::to_string_pretty(value)
            .map_err(|e| Failure::runtime(format!("cannot format the JSON: {e}")))?;
        self.write_text(&(text + "\n"))
    }
}

/// A warning on stderr, `platform: warning: ...`. A warning that cannot be written is lost:
/// stderr is where failures would be reported too.
pub fn warn(message: &str) {
    let _ = writeln!(io::stderr(), "platform: warning: {message}");
}

/// `value` (an object) with a `"units"` object added: for each key, the unit of every number
/// under that key, the innermost listed key deciding (`plateau_error.heave` has the unit of
/// `heave`, `joint_plateau_error[2]` that of `joint_plateau_error`; "1" is dimensionless).
/// Every number of a command's JSON falls under a listed key: `tests/cli.rs` checks it.
pub fn with_units(mut value: serde_json::Value, units: &[(&str, &str)]) -> serde_json::Value {
    if let Some(object) = value.as_object_mut() {
        let table: serde_json::Map<String, serde_json::Value> = units
            .iter()
            .map(|(key, unit)| ((*key).to_owned(), (*unit).into()))
            .collect();
        object.insert("units".into(), table.into());
    }
    value
}
