//! Messages to the master through its logger callback, whichever standard's it is: the
//! instance writes to a [`LogSink`], and each backend implements one over its callback
//! (FMI 2.0's variadic `fmi2CallbackLogger`, FMI 3.0's `fmi3LogMessageCallback`).
//!
//! Errors, warnings and fatal messages are always sent: the master must learn why a call
//! failed. The debug categories (events, discards, one line per call) are sent only where
//! the instantiation's `loggingOn` or SetDebugLogging enabled them. A message is formatted
//! only once it is known to be sent, so a call that logs nothing costs neither a format nor an
//! allocation.

use std::ffi::{CStr, CString};
use std::fmt;

use super::model::StepLog;
use super::status::Status;

/// The log categories the FMUs declare in modelDescription.xml (`LogCategories`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogCategory {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Calls,
}

/// `(name, description)` of every log category, in declaration order, for the
/// modelDescription.xml generator.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Events inside the model worth a line, such as a command clamped to the workspace",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal"),
    (
        "logCalls",
        "One line per FMI function call, with its arguments",
    ),
];

impl LogCategory {
    pub const ALL: [LogCategory; 6] = [
        LogCategory::Events,
        LogCategory::StatusWarning,
        LogCategory::StatusDiscard,
        LogCategory::StatusError,
        LogCategory::StatusFatal,
        LogCategory::Calls,
    ];

    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    pub fn description(self) -> &'static str {
        LOG_CATEGORIES[self as usize].1
    }

    fn c_name(self) -> &'static CStr {
        match self {
            LogCategory::Events => c"logEvents",
            LogCategory::StatusWarning => c"logStatusWarning",
            LogCategory::StatusDiscard => c"logStatusDiscard",
            LogCategory::StatusError => c"logStatusError",
            LogCategory::StatusFatal => c"logStatusFatal",
            LogCategory::Calls => c"logCalls",
        }
    }

    pub fn from_name(name: &[u8]) -> Option<LogCategory> {
        LogCategory::ALL
            .into_iter()
            .find(|category| category.name().as_bytes() == name)
    }

    /// Warnings, errors and fatal messages reach the master whatever the debug settings
    /// (FMI 2.0 §2.1.3: the logger "was called"). Discard messages are debug messages: the
    /// standard wants them shown only in debug mode.
    pub fn always_sent(self) -> bool {
        matches!(
            self,
            LogCategory::StatusWarning | LogCategory::StatusError | LogCategory::StatusFatal
        )
    }
}

/// Where an instance's messages go: the master's callback, called the way its standard
/// defines.
pub trait LogSink: Send {
    /// Hands one finished message to the master.
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

/// One instance's logging: where messages go and which debug categories are on.
pub struct Logger {
    sink: Option<Box<dyn LogSink>>,
    instance_name: CString,
    debug_enabled: [bool; LogCategory::ALL.len()],
}

impl Logger {
    /// No sink (the master gave no callback) gives a logger that sends nothing.
    pub fn new(sink: Option<Box<dyn LogSink>>, instance_name: CString, logging_on: bool) -> Logger {
        Logger {
            sink,
            instance_name,
            debug_enabled: [logging_on; LogCategory::ALL.len()],
        }
    }

    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// Whether a message of this category would reach the master.
    #[inline]
    pub fn will_send(&self, category: LogCategory) -> bool {
        self.sink.is_some() && (category.always_sent() || self.debug_enabled[category as usize])
    }

    /// SetDebugLogging, with the categories already checked: `loggingOn = false` turns
    /// every debug category off; `true` with no categories turns all on, with categories
    /// exactly those.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[LogCategory]) {
        for category in LogCategory::ALL {
            self.debug_enabled[category as usize] =
                logging_on && (categories.is_empty() || categories.contains(&category));
        }
    }

    /// Inlined down to the category test, so a message that is not sent costs a branch (the
    /// arguments are never even assembled).
    #[inline]
    pub fn log(&self, status: Status, category: LogCategory, message: fmt::Arguments<'_>) {
        if self.will_send(category) {
            self.send(status, category, message);
        }
    }

    /// Sends whatever the debug settings: for messages a user must see, like the reason of a
    /// discarded step (a bare fmi2Discard leaves them guessing which leg or pose failed).
    #[cold]
    #[inline(never)]
    fn send(&self, status: Status, category: LogCategory, message: fmt::Arguments<'_>) {
        let Some(sink) = &self.sink else { return };
        let text = c_message(message);
        sink.send(&self.instance_name, status, category.c_name(), &text);
    }

    #[inline]
    pub fn error(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Error, LogCategory::StatusError, message);
    }

    #[inline]
    pub fn warning(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Warning, LogCategory::StatusWarning, message);
    }

    #[inline]
    pub fn discard(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Discard, LogCategory::StatusDiscard, message);
    }

    /// The reason of a discarded step, sent even with debug logging off.
    pub fn step_discarded(&self, message: fmt::Arguments<'_>) {
        self.send(Status::Discard, LogCategory::StatusDiscard, message);
    }

    #[inline]
    pub fn fatal(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Fatal, LogCategory::StatusFatal, message);
    }

    #[inline]
    pub fn event(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Ok, LogCategory::Events, message);
    }

    /// The `logCalls` line of a call; check [`Logger::will_send`] first where building the
    /// arguments costs anything.
    #[inline]
    pub fn call(&self, message: fmt::Arguments<'_>) {
        self.log(Status::Ok, LogCategory::Calls, message);
    }
}

/// The message as a C string; a NUL inside it (which C cannot carry) becomes a space.
fn c_message(message: fmt::Arguments<'_>) -> CString {
    let mut bytes = fmt::format(message).into_bytes();
    for byte in bytes.iter_mut().filter(|b| **b == 0) {
        *byte = b' ';
    }
    CString::new(bytes).unwrap_or_default()
}

/// The [`StepLog`] a model writes to during a step.
pub struct StepLogger<'a> {
    pub logger: &'a Logger,
    /// The C name of the step function (fmi2DoStep, fmi3DoStep), which begins every message.
    pub function: &'static str,
    /// The communication point the step starts at, named in every message.
    pub time: f64,
}

impl StepLog for StepLogger<'_> {
    fn event(&mut self, message: fmt::Arguments<'_>) {
        self.logger.event(format_args!(
            "{} at t = {}: {}",
            self.function, self.time, message
        ));
    }

    fn warning(&mut self, message: fmt::Arguments<'_>) {
        self.logger.warning(format_args!(
            "{} at t = {}: {}",
            self.function, self.time, message
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_table_matches_the_enum() {
        assert_eq!(LOG_CATEGORIES.len(), LogCategory::ALL.len());
        for category in LogCategory::ALL {
            assert_eq!(category.c_name().to_str(), Ok(category.name()));
            assert_eq!(
                LogCategory::from_name(category.name().as_bytes()),
                Some(category)
            );
            assert!(!category.description().is_empty());
        }
        assert_eq!(LogCategory::from_name(b"logAll"), None);
    }

    #[test]
    fn debug_settings_follow_set_debug_logging() {
        let mut logger = Logger::new(None, CString::default(), false);
        logger.set_debug_logging(true, &[LogCategory::Calls]);
        assert_eq!(
            logger.debug_enabled,
            [false, false, false, false, false, true]
        );
        logger.set_debug_logging(true, &[]);
        assert_eq!(logger.debug_enabled, [true; 6]);
        logger.set_debug_logging(false, &[LogCategory::Calls]);
        assert_eq!(logger.debug_enabled, [false; 6]);
        // Without a logger callback nothing is ever sent.
        assert!(!logger.will_send(LogCategory::StatusError));
    }

    #[test]
    fn nul_bytes_cannot_cut_a_message() {
        let message = c_message(format_args!("a{}b", '\0'));
        assert_eq!(message.as_bytes(), b"a b");
    }
}
