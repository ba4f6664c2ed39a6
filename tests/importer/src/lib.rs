//! A small FMI 2.0 co-simulation importer on libloading + quick-xml: it reads the value
//! references and the model structure from modelDescription.xml as importers do and calls the
//! binary through its C API. Used by `fmu-build --simulate` and by the integration tests.

#![allow(non_snake_case)]

use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

/// Base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
}

/// Status codes.
pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

#[repr(C)]
struct Callbacks {
    logger: Option<Logger>,
    allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    env: *mut c_void,
}

/// Variables by name: base type and value reference.
pub type Variables = HashMap<String, (Kind, u32)>;

/// The parsed model description and the loaded binary.
pub struct Fmu {
    lib: libloading::Library,
    /// resources/ next to modelDescription.xml, passed as fmuResourceLocation.
    pub resources: std::path::PathBuf,
    pub guid: String,
    pub variables: Variables,
    /// The model description's text.
    pub xml: String,
}

/// Reads `valueReference`s, types and the GUID from modelDescription.xml.
pub fn read_model_description(xml: &str) -> Result<(String, Variables), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = String::new();
    let mut vars = HashMap::new();
    let mut current: Option<(String, u32)> = None;
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(e) | Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).to_string();
                let attr = |key: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == key.as_bytes())
                        .map(|a| String::from_utf8_lossy(&a.value).to_string())
                };
                match name.as_str() {
                    "fmiModelDescription" => guid = attr("guid").unwrap_or_default(),
                    "ScalarVariable" => {
                        let vr = attr("valueReference").and_then(|v| v.parse().ok()).ok_or("valueReference missing")?;
                        current = Some((attr("name").ok_or("name missing")?, vr));
                    }
                    "Real" | "Integer" | "Boolean" | "String" => {
                        if let Some((n, vr)) = current.take() {
                            let kind = match name.as_str() {
                                "Real" => Kind::Real,
                                "Integer" => Kind::Integer,
                                "Boolean" => Kind::Boolean,
                                _ => Kind::String,
                            };
                            vars.insert(n, (kind, vr));
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((guid, vars))
}

/// One `<Unknown>` of `<ModelStructure>`: the variable's name and the names of the knowns it
/// depends on (None: no `dependencies` attribute, which in FMI 2.0 means every known).
pub type Unknown = (String, Option<Vec<String>>);

/// `<ModelStructure>`: the `<Outputs>` and the `<InitialUnknowns>`, indices resolved to names.
pub fn model_structure(xml: &str) -> Result<(Vec<Unknown>, Vec<Unknown>), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut names, mut outputs, mut initial) = (vec![], vec![], vec![]);
    let mut section = String::new();
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(e) | Event::Empty(e) => {
                let tag = String::from_utf8_lossy(e.name().as_ref()).to_string();
                let attr = |key: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == key.as_bytes())
                        .map(|a| String::from_utf8_lossy(&a.value).to_string())
                };
                match tag.as_str() {
                    "ScalarVariable" => names.push(attr("name").ok_or("name missing")?),
                    "Outputs" | "InitialUnknowns" | "Derivatives" => section = tag,
                    "Unknown" => {
                        let name = |i: &str| -> Result<String, String> {
                            let k: usize = i.parse().map_err(|_| format!("index '{i}'"))?;
                            names.get(k.wrapping_sub(1)).cloned().ok_or(format!("index {k} out of range"))
                        };
                        let index = name(&attr("index").ok_or("Unknown without index")?)?;
                        let deps = match attr("dependencies") {
                            None => None,
                            Some(d) => Some(d.split_whitespace().map(name).collect::<Result<Vec<_>, _>>()?),
                        };
                        match section.as_str() {
                            "Outputs" => outputs.push((index, deps)),
                            "InitialUnknowns" => initial.push((index, deps)),
                            _ => {}
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((outputs, initial))
}

/// Messages the FMU logged, per instance.
pub struct Log(pub Mutex<Vec<(c_int, String, String)>>);

unsafe extern "C" fn log_message(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().to_string()
        }
    };
    // the FMU passes a printf format with '%' doubled and no arguments
    // the FMU passes a printf format with '%' doubled and no arguments; a lone '%' would be a
    // conversion without an argument
    let raw = s(message);
    let lone = raw.replace("%%", "").contains('%');
    log.0.lock().unwrap().push((
        status,
        s(category),
        if lone { format!("UNESCAPED: {raw}") } else { raw.replace("%%", "%") },
    ));
}

impl Fmu {
    /// Loads `library` with the variables of `model_description`.
    pub fn load(library: &Path, model_description: &Path) -> Result<Fmu, String> {
        let xml =
            std::fs::read_to_string(model_description).map_err(|e| format!("{}: {e}", model_description.display()))?;
        let (guid, variables) = read_model_description(&xml)?;
        let lib = unsafe { libloading::Library::new(library) }.map_err(|e| format!("{}: {e}", library.display()))?;
        let resources = model_description.parent().unwrap_or(Path::new(".")).join("resources");
        Ok(Fmu { lib, resources, guid, variables, xml })
    }

    fn sym<T: Copy>(&self, name: &str) -> T {
        unsafe { *self.lib.get::<T>(name.as_bytes()).unwrap_or_else(|e| panic!("{name}: {e}")) }
    }

    /// Value reference of `name`.
    pub fn vr(&self, name: &str) -> (Kind, u32) {
        *self.variables.get(name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    /// Instantiates a co-simulation slave.
    pub fn instantiate(&self, name: &str, guid: Option<&str>) -> Result<Instance<'_>, Vec<String>> {
        self.instantiate_as(name, guid, 1)
    }

    /// Instantiates with the given fmuType (0 ModelExchange, 1 CoSimulation, or any integer).
    pub fn instantiate_as(&self, name: &str, guid: Option<&str>, fmu_type: c_int) -> Result<Instance<'_>, Vec<String>> {
        let log = Box::new(Log(Mutex::new(vec![])));
        let callbacks = Box::new(Callbacks {
            logger: Some(log_message),
            allocate: None,
            free: None,
            step_finished: None,
            env: &*log as *const Log as *mut c_void,
        });
        let f: unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Callbacks,
            c_int,
            c_int,
        ) -> *mut c_void = self.sym("fmi2Instantiate");
        let n = CString::new(name).unwrap();
        let g = CString::new(guid.unwrap_or(&self.guid)).unwrap();
        let res = CString::new(format!("file://{}", self.resources.display())).unwrap();
        let c = unsafe { f(n.as_ptr(), fmu_type, g.as_ptr(), res.as_ptr(), &*callbacks, 0, 0) };
        if c.is_null() {
            return Err(log.0.lock().unwrap().iter().map(|m| m.2.clone()).collect());
        }
        Ok(Instance { fmu: self, c, log, _callbacks: callbacks })
    }
}

/// One instance.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    pub c: *mut c_void,
    log: Box<Log>,
    _callbacks: Box<Callbacks>,
}

unsafe impl Send for Instance<'_> {}

type Status = c_int;

impl Instance<'_> {
    /// Log messages so far.
    pub fn messages(&self) -> Vec<String> {
        self.log.0.lock().unwrap().iter().map(|m| m.2.clone()).collect()
    }

    /// Log entries so far: (status, category, message).
    pub fn log_entries(&self) -> Vec<(c_int, String, String)> {
        self.log.0.lock().unwrap().clone()
    }

    /// Messages logged as warnings: status fmi2Warning in category logStatusWarning (a function
    /// that logs one returns fmi2OK: the warnings are information).
    pub fn warnings(&self) -> Vec<String> {
        let log = self.log.0.lock().unwrap();
        log.iter().filter(|m| m.0 == WARNING && m.1 == "logStatusWarning").map(|m| m.2.clone()).collect()
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, c_int, usize, *const *const c_char) -> c_int =
            self.fmu.sym("fmi2SetDebugLogging");
        let owned: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { f(self.c, on as c_int, ptrs.len(), ptrs.as_ptr()) }
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int =
            self.fmu.sym("fmi2SetupExperiment");
        unsafe { f(self.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) }
    }

    fn call0(&self, name: &str) -> Status {
        let f: unsafe extern "C" fn(*mut c_void) -> c_int = self.fmu.sym(name);
        unsafe { f(self.c) }
    }

    pub fn enter_initialization(&self) -> Status {
        self.call0("fmi2EnterInitializationMode")
    }

    pub fn exit_initialization(&self) -> Status {
        self.call0("fmi2ExitInitializationMode")
    }

    pub fn terminate(&self) -> Status {
        self.call0("fmi2Terminate")
    }

    pub fn reset(&self) -> Status {
        self.call0("fmi2Reset")
    }

    pub fn do_step(&self, t: f64, h: f64) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int = self.fmu.sym("fmi2DoStep");
        unsafe { f(self.c, t, h, 1) }
    }

    pub fn set_real_vr(&self, vr: u32, v: f64) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int = self.fmu.sym("fmi2SetReal");
        unsafe { f(self.c, &vr, 1, &v) }
    }

    pub fn set_real(&self, name: &str, v: f64) -> Status {
        self.set_real_vr(self.fmu.vr(name).1, v)
    }

    pub fn get_real_vr(&self, vr: u32) -> (Status, f64) {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> c_int = self.fmu.sym("fmi2GetReal");
        let mut v = f64::NAN;
        let s = unsafe { f(self.c, &vr, 1, &mut v) };
        (s, v)
    }

    pub fn get_real(&self, name: &str) -> f64 {
        let (s, v) = self.get_real_vr(self.fmu.vr(name).1);
        assert_eq!(s, OK, "fmi2GetReal({name}): {:?}", self.messages());
        v
    }

    pub fn set_integer(&self, name: &str, v: i32) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int =
            self.fmu.sym("fmi2SetInteger");
        let vr = self.fmu.vr(name).1;
        unsafe { f(self.c, &vr, 1, &v) }
    }

    pub fn get_integer(&self, name: &str) -> i32 {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut c_int) -> c_int =
            self.fmu.sym("fmi2GetInteger");
        let vr = self.fmu.vr(name).1;
        let mut v = -999;
        assert_eq!(unsafe { f(self.c, &vr, 1, &mut v) }, OK);
        v
    }

    pub fn get_boolean(&self, name: &str) -> bool {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut c_int) -> c_int =
            self.fmu.sym("fmi2GetBoolean");
        let vr = self.fmu.vr(name).1;
        let mut v = -1;
        assert_eq!(unsafe { f(self.c, &vr, 1, &mut v) }, OK);
        v != 0
    }

    pub fn set_boolean(&self, name: &str, v: bool) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int =
            self.fmu.sym("fmi2SetBoolean");
        let vr = self.fmu.vr(name).1;
        unsafe { f(self.c, &vr, 1, &(v as c_int)) }
    }

    pub fn set_string(&self, name: &str, v: &str) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *const *const c_char) -> c_int =
            self.fmu.sym("fmi2SetString");
        let vr = self.fmu.vr(name).1;
        let s = CString::new(v).unwrap();
        let p = s.as_ptr();
        unsafe { f(self.c, &vr, 1, &p) }
    }

    pub fn get_string(&self, name: &str) -> String {
        let f: unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut *const c_char) -> c_int =
            self.fmu.sym("fmi2GetString");
        let vr = self.fmu.vr(name).1;
        let mut p: *const c_char = std::ptr::null();
        assert_eq!(unsafe { f(self.c, &vr, 1, &mut p) }, OK, "fmi2GetString({name})");
        assert!(!p.is_null(), "fmi2GetString({name}) gave a null pointer");
        // the FMU owns the text until the next call on the instance: copied now
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }

    pub fn get_state(&self) -> (Status, *mut c_void) {
        let f: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int = self.fmu.sym("fmi2GetFMUstate");
        let mut s = std::ptr::null_mut();
        let st = unsafe { f(self.c, &mut s) };
        (st, s)
    }

    pub fn set_state(&self, s: *mut c_void) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int = self.fmu.sym("fmi2SetFMUstate");
        unsafe { f(self.c, s) }
    }

    pub fn free_state(&self, mut s: *mut c_void) -> Status {
        let f: unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int = self.fmu.sym("fmi2FreeFMUstate");
        unsafe { f(self.c, &mut s) }
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate.
    pub fn serialize_state(&self, s: *mut c_void) -> Result<Vec<u8>, Status> {
        let size_of: unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int =
            self.fmu.sym("fmi2SerializedFMUstateSize");
        let ser: unsafe extern "C" fn(*mut c_void, *mut c_void, *mut c_char, usize) -> c_int =
            self.fmu.sym("fmi2SerializeFMUstate");
        let mut n = 0usize;
        let st = unsafe { size_of(self.c, s, &mut n) };
        if st != OK {
            return Err(st);
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { ser(self.c, s, buf.as_mut_ptr() as *mut c_char, n) };
        if st != OK {
            return Err(st);
        }
        Ok(buf)
    }

    /// fmi2DeSerializeFMUstate into a new state.
    pub fn deserialize_state(&self, bytes: &[u8]) -> (Status, *mut c_void) {
        let de: unsafe extern "C" fn(*mut c_void, *const c_char, usize, *mut *mut c_void) -> c_int =
            self.fmu.sym("fmi2DeSerializeFMUstate");
        let mut s = std::ptr::null_mut();
        let st = unsafe { de(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s) };
        (st, s)
    }

    pub fn last_successful_time(&self) -> (Status, f64) {
        let f: unsafe extern "C" fn(*mut c_void, c_int, *mut f64) -> c_int = self.fmu.sym("fmi2GetRealStatus");
        let mut v = f64::NAN;
        (unsafe { f(self.c, 2, &mut v) }, v)
    }

    pub fn terminated_status(&self) -> (Status, bool) {
        let f: unsafe extern "C" fn(*mut c_void, c_int, *mut c_int) -> c_int = self.fmu.sym("fmi2GetBooleanStatus");
        let mut v = 0;
        (unsafe { f(self.c, 3, &mut v) }, v != 0)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        let f: unsafe extern "C" fn(*mut c_void) = self.fmu.sym("fmi2FreeInstance");
        unsafe { f(self.c) };
    }
}
