//! Logging through the importer's callback. Messages are formatted in Rust and passed as the
//! format string with every '%' doubled, since importers hand them to printf.

use super::types::*;
use std::ffi::CString;

/// Log categories, as declared in modelDescription.xml.
/// (The status categories are the standard's, FMI 2.0 section 2.2.4; messages in them always pass:
/// a function logs there with its status, and a warning that needs no action from the caller
/// is logged under logStatusWarning by a function that returns fmi2OK.)
pub const CATEGORIES: [(&str, &str); 6] = [
    ("logStatusError", "Errors: wrong calls, invalid values, steps refused (fmi2Error)"),
    ("logStatusWarning", "Warnings: a costly scene, a scene that cannot crack, inconsistent motion inputs, a field output frame not written; the call itself returns fmi2OK"),
    ("logStatusDiscard", "Steps that could not be completed: do_step_time_limit reached, a diverged solution (fmi2Discard)"),
    ("logStatusFatal", "Internal errors (fmi2Fatal): the instance can only be freed"),
    ("logEvents", "Instance life cycle and communication steps (debug)"),
    ("logProgress", "Progress of a long fmi2DoStep, every 2 s of wall time (debug)"),
];

/// The importer's logger, with the instance name and environment it was instantiated with.
#[derive(Clone)]
pub struct Logger {
    pub(crate) callback: fmi2CallbackLogger,
    pub(crate) environment: fmi2ComponentEnvironment,
    pub(crate) instance_name: CString,
    /// Whether `logEvents` messages are passed on (fmi2SetDebugLogging).
    pub events: bool,
    /// Whether `logProgress` messages are passed on (fmi2SetDebugLogging).
    pub progress: bool,
}

// The environment pointer is the importer's; we only hand it back.
unsafe impl Send for Logger {}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl Logger {
    /// A logger for `callback`.
    pub fn new(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, instance_name: &str) -> Logger {
        Logger { callback, environment, instance_name: c_string(instance_name), events: false, progress: false }
    }

    /// Sends `message` with `status` in `category`.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        if (category == "logEvents" && !self.events) || (category == "logProgress" && !self.progress) {
            return;
        }
        if let Some(cb) = self.callback {
            let msg = c_string(&message.replace('%', "%%"));
            let cat = c_string(category);
            // SAFETY: the importer gave us this function for exactly this call.
            unsafe { cb(self.environment, self.instance_name.as_ptr(), status, cat.as_ptr(), msg.as_ptr()) };
        }
    }

    /// Turns the debug categories named (all of them for none) on or off (fmi2SetDebugLogging);
    /// errors and warnings are always passed on.
    pub fn set_debug(&mut self, on: bool, categories: &[&str]) {
        for c in ["logEvents", "logProgress"] {
            if categories.is_empty() || categories.contains(&c) {
                match c {
                    "logEvents" => self.events = on,
                    _ => self.progress = on,
                }
            }
        }
    }

    /// Logs an error (logStatusError).
    pub fn error(&self, message: &str) {
        self.log(fmi2Status::fmi2Error, "logStatusError", message);
    }

    /// Logs a warning (logStatusWarning), with status fmi2Warning.
    pub fn warning(&self, message: &str) {
        self.log(fmi2Status::fmi2Warning, "logStatusWarning", message);
    }

    /// Logs why a step was discarded (logStatusDiscard).
    pub fn discard(&self, message: &str) {
        self.log(fmi2Status::fmi2Discard, "logStatusDiscard", message);
    }

    /// Logs an internal error (logStatusFatal).
    pub fn fatal(&self, message: &str) {
        self.log(fmi2Status::fmi2Fatal, "logStatusFatal", message);
    }
}
