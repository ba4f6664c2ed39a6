//! The C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = u32;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// fmi2Status. Only ever returned to the importer (never received), so a `repr(C)` enum is sound.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// fmi2Type. It arrives from the importer as a C int ([`fmi2TypeRaw`]): a Rust enum holding any
/// other value would be undefined behaviour, so the exported functions take the integer and
/// convert it with [`TryFrom`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2Type {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1,
}

/// fmi2Type as it crosses the C boundary.
pub type fmi2TypeRaw = c_int;

impl TryFrom<fmi2TypeRaw> for fmi2Type {
    type Error = String;
    fn try_from(v: fmi2TypeRaw) -> Result<fmi2Type, String> {
        match v {
            0 => Ok(fmi2Type::fmi2ModelExchange),
            1 => Ok(fmi2Type::fmi2CoSimulation),
            other => Err(format!("fmuType = {other} is not an fmi2Type (0 ModelExchange, 1 CoSimulation)")),
        }
    }
}

/// fmi2StatusKind; received as a C int ([`fmi2StatusKindRaw`]) and converted with [`TryFrom`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2StatusKind {
    fmi2DoStepStatus = 0,
    fmi2PendingStatus = 1,
    fmi2LastSuccessfulTime = 2,
    fmi2Terminated = 3,
}

/// fmi2StatusKind as it crosses the C boundary.
pub type fmi2StatusKindRaw = c_int;

impl TryFrom<fmi2StatusKindRaw> for fmi2StatusKind {
    type Error = String;
    fn try_from(v: fmi2StatusKindRaw) -> Result<fmi2StatusKind, String> {
        match v {
            0 => Ok(fmi2StatusKind::fmi2DoStepStatus),
            1 => Ok(fmi2StatusKind::fmi2PendingStatus),
            2 => Ok(fmi2StatusKind::fmi2LastSuccessfulTime),
            3 => Ok(fmi2StatusKind::fmi2Terminated),
            other => Err(format!(
                "status kind {other} is not an fmi2StatusKind (0 DoStepStatus, 1 PendingStatus, 2 LastSuccessfulTime, 3 Terminated)"
            )),
        }
    }
}

pub type fmi2CallbackLogger =
    Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// fmi2CallbackFunctions.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}
