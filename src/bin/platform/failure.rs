//! How a command fails, and the exit code each failure gives (documented in `--help`):
//! 2 for what the user asked (the command line and the inputs it names), 1 for what failed
//! while running or writing.

use std::io;

/// Why a command stopped.
#[derive(Debug)]
pub enum Failure {
    /// The command line or an input it names is wrong (a reference CSV that breaks the
    /// format, a parameter value the model refuses): exit 2, the message shown with the
    /// command's usage, as clap shows its own usage errors.
    Usage(String),
    /// The run or a write failed: exit 1, the message on one line.
    Runtime(String),
    /// The reader of stdout went away (`platform analyze | head -1`): nothing more to say to
    /// anyone, exit 0 quietly, as a filter whose reader stopped reading.
    ClosedPipe,
}

impl Failure {
    pub fn usage(message: impl Into<String>) -> Self {
        Failure::Usage(message.into())
    }

    pub fn runtime(message: impl Into<String>) -> Self {
        Failure::Runtime(message.into())
    }

    /// A failed write to `what` (a file name, "stdout", "stderr").
    pub fn write(what: &str, error: io::Error) -> Self {
        if error.kind() == io::ErrorKind::BrokenPipe {
            Failure::ClosedPipe
        } else {
            Failure::Runtime(format!("cannot write {what}: {error}"))
        }
    }
}

/// What every command returns.
pub type Outcome = Result<(), Failure>;
