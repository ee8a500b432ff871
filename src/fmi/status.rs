//! The outcome of a call, as every standard reports it: FMI 2.0's `fmi2Status` and FMI 3.0's
//! `fmi3Status` both begin with these five values (FMI 2.0 adds `fmi2Pending`, which only
//! asynchronous steps use and these FMUs never return). The instance speaks this neutral
//! status; each backend turns it into its C enum at the boundary.

/// The status of a call or of a logged message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}
