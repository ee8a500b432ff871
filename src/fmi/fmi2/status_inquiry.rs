//! The FMI 2.0 status inquiry functions (fmi2GetStatus, fmi2GetRealStatus, ...), which FMI 3.0
//! replaced by fmi3DoStep's output arguments: only the FMI 2.0 backend has them.

use std::ffi::c_int;

use super::functions::{Fmi2, Fmi2Function as F};
use super::types::{
    FMI2_DO_STEP_STATUS, FMI2_FALSE, FMI2_LAST_SUCCESSFUL_TIME, FMI2_PENDING_STATUS,
    FMI2_TERMINATED,
};
use crate::fmi::call_error::CallError;
use crate::fmi::instance::{CallResult, Instance};
use crate::fmi::status::Status;
use crate::fmi::FmuModel;

impl<M: FmuModel> Instance<M, Fmi2> {
    pub fn get_status(&self, kind: c_int) -> CallResult {
        self.log_call(format_args!(
            "fmi2GetStatus(s = {})",
            status_kind_name(kind)
        ));
        match kind {
            FMI2_DO_STEP_STATUS => Ok(self.no_pending_step(F::GetStatus)),
            _ => Err(wrong_status_kind(kind, "fmi2Status")),
        }
    }

    pub fn get_real_status(&self, kind: c_int, value: &mut f64) -> CallResult {
        self.log_call(format_args!(
            "fmi2GetRealStatus(s = {})",
            status_kind_name(kind)
        ));
        match kind {
            FMI2_LAST_SUCCESSFUL_TIME => {
                *value = self.run.time;
                Ok(Status::Ok)
            }
            _ => Err(wrong_status_kind(kind, "fmi2Real")),
        }
    }

    pub fn get_integer_status(&self, kind: c_int) -> CallResult {
        self.log_call(format_args!(
            "fmi2GetIntegerStatus(s = {})",
            status_kind_name(kind)
        ));
        Err(wrong_status_kind(kind, "fmi2Integer"))
    }

    /// fmi2Terminated: the models never ask to end the simulation.
    pub fn get_boolean_status(&self, kind: c_int, value: &mut c_int) -> CallResult {
        self.log_call(format_args!(
            "fmi2GetBooleanStatus(s = {})",
            status_kind_name(kind)
        ));
        match kind {
            FMI2_TERMINATED => {
                *value = FMI2_FALSE;
                Ok(Status::Ok)
            }
            _ => Err(wrong_status_kind(kind, "fmi2Boolean")),
        }
    }

    pub fn get_string_status(&self, kind: c_int) -> CallResult {
        self.log_call(format_args!(
            "fmi2GetStringStatus(s = {})",
            status_kind_name(kind)
        ));
        match kind {
            FMI2_PENDING_STATUS => Ok(self.no_pending_step(F::GetStringStatus)),
            _ => Err(wrong_status_kind(kind, "fmi2String")),
        }
    }

    /// The standard's answer when the status cannot be given: fmi2Discard.
    fn no_pending_step(&self, function: F) -> Status {
        self.logger.discard(format_args!(
            "{}: no asynchronous step is pending; steps run synchronously \
             (canRunAsynchronuously=\"false\")",
            function.name()
        ));
        Status::Discard
    }
}

fn status_kind_name(kind: c_int) -> &'static str {
    match kind {
        FMI2_DO_STEP_STATUS => "fmi2DoStepStatus",
        FMI2_PENDING_STATUS => "fmi2PendingStatus",
        FMI2_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime",
        FMI2_TERMINATED => "fmi2Terminated",
        _ => "(unknown)",
    }
}

fn wrong_status_kind(kind: c_int, function_type: &'static str) -> CallError {
    match status_kind_name(kind) {
        "(unknown)" => CallError::UnknownStatusKind(kind),
        name => CallError::WrongStatusType {
            kind: name,
            function_type,
        },
    }
}
