//! The exported C functions of FMI 2.0 co-simulation. Each is a short wrapper: a null check, an
//! allowed-state check (per-function masks, as in the Reference FMUs' fmi2Functions.c) and one
//! call into a safe [`Instance`] method inside `catch_unwind`; a panic becomes fmi2Fatal with a
//! logged message, never an unwind into the host. What we do not support logs a message and
//! returns fmi2Error.

#![allow(non_snake_case, clippy::missing_safety_doc)]

use super::instance::{state::*, Instance, Snapshot};
use super::logging::Logger;
use super::types::*;
use super::variables::{self, GUID};
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// Every state but fmi2Fatal's.
pub const ANY: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
const SETUP: u32 = INSTANTIATED;
const ENTER_INIT: u32 = INSTANTIATED;
const EXIT_INIT: u32 = INITIALIZATION_MODE;
const TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED | ERROR;
const RESET: u32 = ANY;
const GET: u32 = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
const SET: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
const DO_STEP: u32 = STEP_COMPLETE;
const STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED;
const FMU_STATE: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
/// Freeing an FMU state is allowed even after fmi2Fatal, so that no state leaks.
const FREE_FMU_STATE: u32 = FMU_STATE | FATAL;
/// The most elements an array argument may have: far above any real call (the model has a few
/// dozen variables), far below what would overflow a byte count.
const MAX_ARRAY: usize = 1 << 24;

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c` if its state is in `mask` (public for the tests that
/// call it in their own process, tests/suite/fmu_hard_cases.rs).
pub fn with_instance(
    c: fmi2Component,
    func: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance) -> Result<fmi2Status, String>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    // SAFETY: a non-null component is one we returned from fmi2Instantiate.
    let inst = unsafe { &mut *(c as *mut Instance) };
    if inst.run.state & mask == 0 {
        inst.logger.error(&format!("{func}: not allowed in state {}", super::instance::state::name(inst.run.state)));
        return fmi2Status::fmi2Error;
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(msg)) => {
            inst.logger.error(&format!("{func}: {msg}"));
            fmi2Status::fmi2Error
        }
        Err(p) => {
            let msg = panic_message(p.as_ref());
            inst.run.state = FATAL;
            inst.logger.fatal(&format!("{func}: internal error: {msg}"));
            fmi2Status::fmi2Fatal
        }
    }
}

/// Checks an array argument (ptr, n): null with n > 0, or n beyond [`MAX_ARRAY`].
fn check_array<T>(ptr: *const T, n: usize, what: &str, max: usize) -> Result<(), String> {
    if n > max {
        return Err(format!("{what}: {n} elements is more than the {max} this FMU accepts in one call"));
    }
    if n > 0 && ptr.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    Ok(())
}

/// The slice behind (ptr, n), or an error for a null pointer with n > 0 or an absurd n.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    check_array(ptr, n, what, MAX_ARRAY)?;
    if n == 0 {
        return Ok(&[]);
    }
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    check_array(ptr, n, what, MAX_ARRAY)?;
    if n == 0 {
        return Ok(&mut []);
    }
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The bytes of a serialized state: any length the address space allows.
unsafe fn bytes<'a>(ptr: *const fmi2Byte, n: usize) -> Result<&'a [u8], String> {
    check_array(ptr, n, "serializedState", isize::MAX as usize)?;
    if n == 0 {
        return Ok(&[]);
    }
    Ok(unsafe { std::slice::from_raw_parts(ptr as *const u8, n) })
}

unsafe fn string<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// resources/ from fmuResourceLocation (file:/, file:///, percent-encoded).
pub fn resource_dir(location: &str) -> Option<PathBuf> {
    let url = url::Url::parse(location).ok()?;
    if url.scheme() != "file" {
        return None;
    }
    url.to_file_path().ok()
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2TypeRaw,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: checked non-null; the importer owns it for the call.
        let f = unsafe { *functions };
        let name = unsafe { string(instance_name) }.unwrap_or("");
        let mut logger = Logger::new(f.logger, f.componentEnvironment, name);
        logger.set_debug(logging_on != 0, &[]);
        if instance_name.is_null() || name.is_empty() {
            logger.error("fmi2Instantiate: instanceName is missing or empty");
            return std::ptr::null_mut();
        }
        match fmi2Type::try_from(fmu_type) {
            Ok(fmi2Type::fmi2CoSimulation) => {}
            Ok(fmi2Type::fmi2ModelExchange) => {
                logger.error("fmi2Instantiate: LaminatedGlass is a co-simulation FMU only (fmuType = 0, ModelExchange, is not supported; 1 is CoSimulation)");
                return std::ptr::null_mut();
            }
            Err(e) => {
                logger.error(&format!("fmi2Instantiate: {e}; LaminatedGlass is a co-simulation FMU (1)"));
                return std::ptr::null_mut();
            }
        }
        match unsafe { string(guid) } {
            Some(g) if g == GUID => {}
            g => {
                logger.error(&format!("fmi2Instantiate: GUID {g:?} does not match this binary's {GUID}"));
                return std::ptr::null_mut();
            }
        }
        let resources = unsafe { string(resource_location) }.and_then(resource_dir);
        logger.log(fmi2Status::fmi2OK, "logEvents", &format!("fmi2Instantiate: resources at {resources:?}"));
        Box::into_raw(Box::new(Instance::new(logger, resources))) as fmi2Component
    });
    result.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: the component came from fmi2Instantiate and is not used after this.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", ANY, |inst| {
        let cats = unsafe { slice(categories, n, "categories") }?;
        let mut names = Vec::with_capacity(cats.len());
        for &cat in cats {
            let name = unsafe { string(cat) }.ok_or("a category is null or not UTF-8")?;
            if !super::logging::CATEGORIES.iter().any(|(c, _)| *c == name) {
                return Err(format!("unknown log category '{name}'"));
            }
            names.push(name);
        }
        inst.logger.set_debug(logging_on != 0, &names);
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", SETUP, |inst| {
        inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2EnterInitializationMode", ENTER_INIT, |inst| {
        inst.run.state = INITIALIZATION_MODE;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", EXIT_INIT, |inst| {
        inst.exit_initialization()?;
        inst.run.state = STEP_COMPLETE;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", TERMINATE, |inst| {
        inst.run.state = TERMINATED;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", RESET, |inst| {
        inst.reset();
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetReal", GET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        variables::get_real(inst, vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2GetInteger", GET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        variables::get_integer(inst, vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2GetBoolean", GET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        let mut b = vec![false; n];
        variables::get_boolean(inst, vr, &mut b)?;
        for (o, v) in value.iter_mut().zip(b) {
            *o = if v { fmi2True } else { fmi2False };
        }
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2GetString", GET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice_mut(value, n, "value")?) };
        let strings = variables::get_string(inst, vr)?;
        inst.string_buffer = strings.into_iter().map(|s| std::ffi::CString::new(s).unwrap_or_default()).collect();
        for (o, s) in value.iter_mut().zip(&inst.string_buffer) {
            *o = s.as_ptr();
        }
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetReal", SET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        variables::set_real(inst, vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2SetInteger", SET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        variables::set_integer(inst, vr, value)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2SetBoolean", SET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        let b: Vec<bool> = value.iter().map(|&v| v != 0).collect();
        variables::set_boolean(inst, vr, &b)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetString", SET, |inst| {
        let (vr, value) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        let mut s = Vec::with_capacity(n);
        for &p in value {
            s.push(unsafe { string(p) }.ok_or("a string value is null or not UTF-8")?.to_string());
        }
        variables::set_string(inst, vr, &s)?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, out: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2GetFMUstate", FMU_STATE, |inst| {
        if out.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        let snap = inst.run.held();
        // SAFETY: checked non-null; an existing state must be one this instance handed out, and
        // is overwritten in place.
        unsafe { *out = inst.states.store(*out, snap)? };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2SetFMUstate", FMU_STATE, |inst| {
        // the live model's threads carry over (a held state has none)
        let team = inst.run.model.as_ref().map(|m| m.work.team.clone());
        inst.run = inst.states.get(s)?.restore();
        if let (Some(m), Some(team)) = (inst.run.model.as_mut(), team) {
            m.work.team = team;
        }
        inst.restore_threads()?;
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", FREE_FMU_STATE, |inst| {
        if s.is_null() {
            return Ok(fmi2Status::fmi2OK);
        }
        // SAFETY: checked non-null; the state is cleared so that it is not freed twice.
        unsafe {
            inst.states.free(*s)?;
            *s = std::ptr::null_mut();
        }
        Ok(fmi2Status::fmi2OK)
    })
}

fn unsupported(c: fmi2Component, func: &str, what: &str) -> fmi2Status {
    with_instance(c, func, ANY | FATAL, |_| Err(format!("{what} is not supported by this FMU")))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", FMU_STATE, |inst| {
        if size.is_null() {
            return Err("size is a null pointer".into());
        }
        let n = inst.states.get(s)?.to_bytes()?.len();
        unsafe { *size = n };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    s: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", FMU_STATE, |inst| {
        let data = inst.states.get(s)?.to_bytes()?;
        if data.len() > size {
            return Err(format!(
                "the buffer holds {size} bytes, the state needs {} (fmi2SerializedFMUstateSize)",
                data.len()
            ));
        }
        let out = unsafe { slice_mut(bytes as *mut u8, data.len(), "serializedState") }?;
        out.copy_from_slice(&data);
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", FMU_STATE, |inst| {
        if s.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        let data = unsafe { self::bytes(bytes, size) }?;
        let snap = Snapshot::from_bytes(data, inst.run.model.as_deref())?;
        // SAFETY: checked non-null; as in fmi2GetFMUstate.
        unsafe { *s = inst.states.store(*s, snap)? };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _nu: usize,
    _known: *const fmi2ValueReference,
    _nk: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2GetDirectionalDerivative", "directional derivatives (providesDirectionalDerivative = false)")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2SetRealInputDerivatives", "input derivatives (canInterpolateInputs = false)")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2GetRealOutputDerivatives", "output derivatives (maxOutputDerivativeOrder = 0)")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", DO_STEP, |inst| inst.do_step(t, h))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsupported(c, "fmi2CancelStep", "cancelling a step (fmi2DoStep never returns fmi2Pending)")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _kind: fmi2StatusKindRaw,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsupported(c, "fmi2GetStatus", "fmi2GetStatus (no asynchronous steps)")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKindRaw,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetRealStatus", STATUS, |inst| {
        if value.is_null() {
            return Err("value is a null pointer".into());
        }
        let kind = fmi2StatusKind::try_from(kind)?;
        if kind != fmi2StatusKind::fmi2LastSuccessfulTime {
            return Err(format!("status kind {kind:?} is not a Real status (2, LastSuccessfulTime, is)"));
        }
        unsafe { *value = inst.time() };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _kind: fmi2StatusKindRaw,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsupported(c, "fmi2GetIntegerStatus", "Integer status values")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKindRaw,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2GetBooleanStatus", STATUS, |inst| {
        if value.is_null() {
            return Err("value is a null pointer".into());
        }
        let kind = fmi2StatusKind::try_from(kind)?;
        if kind != fmi2StatusKind::fmi2Terminated {
            return Err(format!("status kind {kind:?} is not a Boolean status (3, Terminated, is)"));
        }
        unsafe { *value = if inst.terminated() { fmi2True } else { fmi2False } };
        Ok(fmi2Status::fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _kind: fmi2StatusKindRaw,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsupported(c, "fmi2GetStringStatus", "String status values")
}
