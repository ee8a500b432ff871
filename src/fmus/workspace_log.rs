//! Turns the controller's workspace events into log lines: one warning when a leg's set-point
//! starts being clamped to the stroke, one event line when it is back inside. Nothing is
//! formatted on a step without events.

use crate::control::StepEvents;
use crate::fmi::{StepLog, StepOutcome};

#[inline]
pub fn report(events: &StepEvents, log: &mut dyn StepLog) -> StepOutcome {
    if !(events.non_finite_input || events.has_workspace_event()) {
        return StepOutcome::Completed;
    }
    report_events(events, log)
}

#[cold]
#[inline(never)]
fn report_events(events: &StepEvents, log: &mut dyn StepLog) -> StepOutcome {
    let mut outcome = StepOutcome::Completed;
    if events.non_finite_input {
        log.warning(format_args!(
            "non-finite controller input or time: the samples of this step were skipped and \
             the outputs held"
        ));
        outcome = StepOutcome::CompletedWithWarning;
    }
    for leg in 0..3 {
        if let Some(t) = events.clamp_started[leg] {
            log.warning(format_args!(
                "t = {t} s: the command leaves the workspace; stroke set-point q_ref[{}] is \
                 clamped to the stroke range and the task integrator stops winding up",
                leg + 1
            ));
            outcome = StepOutcome::CompletedWithWarning;
        }
        if let Some(t) = events.clamp_ended[leg] {
            log.event(format_args!(
                "t = {t} s: stroke set-point q_ref[{}] is back inside the workspace",
                leg + 1
            ));
        }
    }
    outcome
}
