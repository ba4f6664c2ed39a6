//! A fuzzer of the exported FMI 2.0 functions (issue 10): proptest draws sequences of calls in
//! random orders with random arguments (fmuType and status kinds outside their enums, unknown
//! value references, NaN/Inf/huge/negative reals, null pointers where the API takes pointers,
//! garbage, non-UTF-8 and very long strings, nonexistent scene files, FMU states freed or never
//! handed out, random, truncated and bit-flipped serialized states, calls after terminate and
//! after errors) and runs them on an instance, in this process.
//!
//! What must hold after every call, whatever it was handed:
//! - the process survives (a crash fails the test binary), no call hangs (a watchdog aborts with
//!   the sequence if one sequence takes more than 60 s of wall time: the FMU's own guards,
//!   `max_internal_steps` and `do_step_time_limit`, bound every step a guarded sequence asks
//!   for, and a step of 1e6 s or more, which no sequence could finish, must be refused at once
//!   also without them: `h = 1e300` once hung the host);
//! - the status is a valid one and never fmi2Fatal (an internal error) or fmi2Pending;
//! - every fmi2Error and fmi2Discard logs a message when a logger was given;
//! - fmi2Instantiate refuses every fmuType but 1 (co-simulation);
//! - no read returns fmi2OK with a non-finite Real output; `crack` and `crack_time` agree;
//! - a serialized state that was corrupted (truncated, a bit flipped) is an fmi2Error.
//!
//! 3,000 sequences in the default suite (every model a sequence builds now measures its
//! stability limit, 20-60 force evaluations, which made a sequence about 10x dearer: 3,000 keep
//! the fuzzer near a minute); `FUZZ_SEQUENCES=1000000 cargo test --release --test fmi_fuzz` is
//! the longer run (docs/robustness.md).

use lg_testkit as common;

use laminated_glass::fmi2::abi::*;
use laminated_glass::fmi2::types::*;
use laminated_glass::fmi2::variables::{VarType, GUID, VARIABLES};
use proptest::prelude::*;
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};

/// The small beam (tests/common: 24 x 4 x 4 mm at r = 1 mm, 384 cells, a DE zone of 128) with
/// fracture on: every effect a preset has, built in well under a millisecond.
fn tiny_scene_path() -> &'static str {
    static PATH: OnceLock<String> = OnceLock::new();
    PATH.get_or_init(|| {
        // the small beam with fracture on
        let mut s = common::small_beam();
        s.name = "fuzz_tiny".into();
        s.penalty_scale = 1.0;
        s.fracture.enabled = true;
        s.validate().unwrap();
        let dir = std::env::temp_dir().join(format!("lg_fuzz_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tiny.toml");
        std::fs::write(&path, s.to_toml()).unwrap();
        path.to_str().unwrap().to_string()
    })
}

// ----- the logger: counts messages per instance

struct Log {
    messages: Mutex<Vec<(i32, String)>>,
}

unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: i32,
    _cat: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let text = if msg.is_null() { String::new() } else { unsafe { CStr::from_ptr(msg) }.to_string_lossy().into() };
    log.messages.lock().unwrap().push((status, text));
}

type FiveArgLogger = unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char);

fn callbacks(log: Option<&Log>) -> fmi2CallbackFunctions {
    // the importer's logger is variadic in the C header; ours takes the five fixed arguments,
    // which is how C importers call it (the FMU passes no variadic arguments)
    let f: FiveArgLogger = logger;
    fmi2CallbackFunctions {
        logger: log.map(|_| unsafe { std::mem::transmute::<FiveArgLogger, _>(f) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log.map_or(std::ptr::null_mut(), |l| l as *const Log as *mut c_void),
    }
}

// ----- the calls

/// Reals that break things: NaN, infinities, huge, tiny, negative, zero, ordinary.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(0.0),
        Just(-0.0),
        Just(-1.0),
        Just(1e7),
        Just(-1e7),
        Just(1e20),
        Just(1e-3),
        Just(1e-5),
        -10.0..10.0f64,
        any::<f64>(),
    ]
}

/// Communication step sizes, s.
fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1e-9),
        Just(1e-7),
        Just(1e-6),
        Just(1e-5),
        Just(1e-3),
        Just(1.0),
        Just(1e6),
        Just(1e7),
        Just(1e300),
        Just(0.0),
        Just(-1e-5),
        Just(f64::NAN),
        Just(f64::INFINITY),
    ]
}

/// Integers that break things.
fn int() -> impl Strategy<Value = i32> {
    prop_oneof![
        Just(0),
        Just(1),
        Just(2),
        Just(3),
        Just(4),
        Just(5),
        Just(7),
        Just(100),
        Just(-1),
        Just(i32::MAX),
        Just(i32::MIN),
        any::<i32>()
    ]
}

/// Value references: the table's, and unknown ones.
fn value_ref() -> impl Strategy<Value = u32> {
    prop_oneof![4 => 0u32..32, 1 => Just(u32::MAX), 1 => any::<u32>()]
}

#[derive(Clone, Debug)]
enum Text {
    Tiny,
    Preset(&'static str),
    Missing,
    Garbage(String),
    Long(usize),
    NotUtf8,
    Null,
    Valid(&'static str),
}

fn text() -> impl Strategy<Value = Text> {
    prop_oneof![
        4 => Just(Text::Tiny),
        1 => prop::sample::select(vec!["three_point_bending", "cantilever", "laminated_beam", "three_point_bending_fracture"]).prop_map(Text::Preset),
        1 => Just(Text::Missing),
        1 => ".{0,40}".prop_map(Text::Garbage),
        1 => prop_oneof![Just(1000usize), Just(100_000usize)].prop_map(Text::Long),
        1 => Just(Text::NotUtf8),
        1 => Just(Text::Null),
        2 => prop::sample::select(vec!["four_point", "surface_center", "draft", "balanced", "scene", "none", "whole", "auto", "", "logEvents", "logProgress", "logStatusError"]).prop_map(Text::Valid),
    ]
}

/// A C string for `t` (kept alive by the caller) and its pointer.
fn c_text(t: &Text) -> (Vec<u8>, bool) {
    let s: Vec<u8> = match t {
        Text::Tiny => tiny_scene_path().as_bytes().to_vec(),
        Text::Preset(p) | Text::Valid(p) => p.as_bytes().to_vec(),
        Text::Missing => b"/nonexistent/dir/scene.toml".to_vec(),
        Text::Garbage(g) => g.replace('\0', "").into_bytes(),
        Text::Long(n) => "x".repeat(*n).into_bytes(),
        Text::NotUtf8 => vec![0xff, 0xfe, b'a', 0xc3],
        Text::Null => return (vec![], true),
    };
    let mut s = s;
    s.push(0);
    (s, false)
}

#[derive(Clone, Debug)]
enum StateRef {
    /// One of the states handed out (by index in the pool, wrapped), possibly freed since.
    Pool(usize),
    Null,
}

#[derive(Clone, Debug)]
enum Bytes {
    /// A serialization of a pool state made on the spot.
    Valid(usize),
    Truncated(usize, usize),
    BitFlip(usize, usize),
    Random(Vec<u8>),
    Empty,
    Null,
}

#[derive(Clone, Debug)]
enum Call {
    SetupExperiment { tol_defined: bool, tol: f64, start: f64, stop_defined: bool, stop: f64 },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetDebugLogging { on: bool, cats: Vec<Text> },
    SetReal { vrs: Vec<u32>, values: Vec<f64>, null: bool },
    SetInteger { vrs: Vec<u32>, values: Vec<i32> },
    SetBoolean { vrs: Vec<u32>, values: Vec<i32> },
    SetString { vrs: Vec<u32>, value: Text },
    SetInput { which: u32, value: f64 },
    Get { ty: u8, vrs: Vec<u32>, null: bool },
    ReadOutputs,
    DoStep { at_time: bool, t: f64, h: f64 },
    GetState(StateRef),
    SetState(StateRef),
    FreeState(StateRef),
    Serialize { state: StateRef, short_buffer: bool },
    Deserialize { bytes: Bytes, into: StateRef },
    Status { which: u8, kind: i32, null: bool },
    Unsupported(u8),
}

fn state_ref() -> impl Strategy<Value = StateRef> {
    prop_oneof![6 => (0usize..8).prop_map(StateRef::Pool), 1 => Just(StateRef::Null)]
}

fn bytes() -> impl Strategy<Value = Bytes> {
    prop_oneof![
        2 => (0usize..8).prop_map(Bytes::Valid),
        2 => (0usize..8, any::<usize>()).prop_map(|(s, n)| Bytes::Truncated(s, n)),
        3 => (0usize..8, any::<usize>()).prop_map(|(s, b)| Bytes::BitFlip(s, b)),
        1 => prop::collection::vec(any::<u8>(), 0..64).prop_map(Bytes::Random),
        1 => Just(Bytes::Empty),
        1 => Just(Bytes::Null),
    ]
}

fn call() -> impl Strategy<Value = Call> {
    let vrs = || prop::collection::vec(value_ref(), 0..4);
    prop_oneof![
        2 => (any::<bool>(), real(), prop_oneof![3 => Just(0.0), 1 => real()], any::<bool>(), real()).prop_map(
            |(tol_defined, tol, start, stop_defined, stop)| Call::SetupExperiment { tol_defined, tol, start, stop_defined, stop }
        ),
        3 => Just(Call::EnterInit),
        3 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        1 => (any::<bool>(), prop::collection::vec(text(), 0..3)).prop_map(|(on, cats)| Call::SetDebugLogging { on, cats }),
        3 => (vrs(), prop::collection::vec(real(), 0..4), prop::bool::weighted(0.05))
            .prop_map(|(vrs, values, null)| Call::SetReal { vrs, values, null }),
        2 => (vrs(), prop::collection::vec(int(), 0..4)).prop_map(|(vrs, values)| Call::SetInteger { vrs, values }),
        1 => (vrs(), prop::collection::vec(int(), 0..4)).prop_map(|(vrs, values)| Call::SetBoolean { vrs, values }),
        3 => (vrs(), text()).prop_map(|(vrs, value)| Call::SetString { vrs, value }),
        4 => (0u32..3, real()).prop_map(|(which, value)| Call::SetInput { which, value }),
        3 => (0u8..4, vrs(), prop::bool::weighted(0.05)).prop_map(|(ty, vrs, null)| Call::Get { ty, vrs, null }),
        3 => Just(Call::ReadOutputs),
        8 => (prop::bool::weighted(0.9), real(), step_size()).prop_map(|(at_time, t, h)| Call::DoStep { at_time, t, h }),
        2 => state_ref().prop_map(Call::GetState),
        2 => state_ref().prop_map(Call::SetState),
        1 => state_ref().prop_map(Call::FreeState),
        1 => (state_ref(), any::<bool>()).prop_map(|(state, short_buffer)| Call::Serialize { state, short_buffer }),
        2 => (bytes(), state_ref()).prop_map(|(bytes, into)| Call::Deserialize { bytes, into }),
        2 => (0u8..5, int(), prop::bool::weighted(0.1)).prop_map(|(which, kind, null)| Call::Status { which, kind, null }),
        1 => (0u8..4).prop_map(Call::Unsupported),
    ]
}

#[derive(Clone, Debug)]
struct Sequence {
    fmu_type: i32,
    good_guid: bool,
    with_logger: bool,
    null_name: bool,
    /// Set the guards before anything else (most sequences: a doStep of 1 s is then refused or
    /// cut short; without them the fuzzer only takes short steps, and steps so long that the FMU
    /// must refuse them at once: 1e6 s and more).
    guards: bool,
    calls: Vec<Call>,
}

fn sequence() -> impl Strategy<Value = Sequence> {
    (
        prop_oneof![12 => Just(1), 1 => int()],
        prop::bool::weighted(0.97),
        prop::bool::weighted(0.9),
        prop::bool::weighted(0.02),
        prop::bool::weighted(0.9),
        prop::collection::vec(call(), 1..40),
    )
        .prop_map(|(fmu_type, good_guid, with_logger, null_name, guards, calls)| Sequence {
            fmu_type,
            good_guid,
            with_logger,
            null_name,
            guards,
            calls,
        })
}

// ----- running a sequence

fn vr_of(name: &str) -> u32 {
    VARIABLES.iter().find(|v| v.name == name).unwrap().vr
}

fn check_status(s: fmi2Status, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        !matches!(s, fmi2Status::fmi2Fatal | fmi2Status::fmi2Pending),
        "{what} returned {s:?} (an internal error)"
    );
    Ok(())
}

struct Runner<'a> {
    c: fmi2Component,
    /// Whether the host sets max_internal_steps (the wall-clock limit it always sets).
    guards: bool,
    log: &'a Log,
    logged: bool,
    pool: Vec<fmi2FMUstate>,
    /// Serialized states, with the time they were taken at.
    serialized: Vec<Vec<u8>>,
    time: f64,
}

impl Runner<'_> {
    /// The host's guards, as an importer sets them after instantiation or a reset: at most 200
    /// internal steps and 50 ms of wall time per fmi2DoStep; none for an unguarded sequence.
    fn set_guards(&self) {
        if self.guards {
            unsafe {
                let _ = fmi2SetInteger(self.c, &vr_of("max_internal_steps"), 1, &200);
                let _ = fmi2SetReal(self.c, &vr_of("do_step_time_limit"), 1, &0.05);
            }
        }
    }

    fn messages(&self) -> usize {
        self.log.messages.lock().unwrap().len()
    }

    fn pool_state(&self, r: &StateRef) -> fmi2FMUstate {
        match r {
            StateRef::Pool(i) if !self.pool.is_empty() => self.pool[i % self.pool.len()],
            _ => std::ptr::null_mut(),
        }
    }

    /// Runs one call; checks the status and that an error was logged.
    fn run(&mut self, call: &Call) -> Result<(), TestCaseError> {
        CALLS.fetch_add(1, Ordering::Relaxed);
        let before = self.messages();
        let c = self.c;
        let mut expect_error = false;
        let status = unsafe {
            match call {
                Call::SetupExperiment { tol_defined, tol, start, stop_defined, stop } => {
                    let s = fmi2SetupExperiment(c, *tol_defined as i32, *tol, *start, *stop_defined as i32, *stop);
                    if s == fmi2Status::fmi2OK {
                        self.time = *start;
                    }
                    s
                }
                Call::EnterInit => fmi2EnterInitializationMode(c),
                Call::ExitInit => fmi2ExitInitializationMode(c),
                Call::Terminate => fmi2Terminate(c),
                Call::Reset => {
                    let s = fmi2Reset(c);
                    if s == fmi2Status::fmi2OK {
                        self.time = 0.0;
                    }
                    s
                }
                Call::SetDebugLogging { on, cats } => {
                    let owned: Vec<(Vec<u8>, bool)> = cats.iter().map(c_text).collect();
                    let ptrs: Vec<fmi2String> = owned
                        .iter()
                        .map(|(b, null)| if *null { std::ptr::null() } else { b.as_ptr() as fmi2String })
                        .collect();
                    fmi2SetDebugLogging(c, *on as i32, ptrs.len(), ptrs.as_ptr())
                }
                Call::SetReal { vrs, values, null } => {
                    let n = vrs.len().min(values.len());
                    let v = if *null { std::ptr::null() } else { values.as_ptr() };
                    expect_error = *null && n > 0;
                    fmi2SetReal(c, vrs.as_ptr(), n, v)
                }
                Call::SetInteger { vrs, values } => {
                    let n = vrs.len().min(values.len());
                    fmi2SetInteger(c, vrs.as_ptr(), n, values.as_ptr())
                }
                Call::SetBoolean { vrs, values } => {
                    let n = vrs.len().min(values.len());
                    fmi2SetBoolean(c, vrs.as_ptr(), n, values.as_ptr())
                }
                Call::SetString { vrs, value } => {
                    let (b, null) = c_text(value);
                    let p: fmi2String = if null { std::ptr::null() } else { b.as_ptr() as fmi2String };
                    let ps = vec![p; vrs.len()];
                    fmi2SetString(c, vrs.as_ptr(), vrs.len(), ps.as_ptr())
                }
                Call::SetInput { which, value } => fmi2SetReal(c, which, 1, value),
                Call::Get { ty, vrs, null } => {
                    let n = vrs.len();
                    expect_error = *null && n > 0;
                    match ty {
                        0 => {
                            let mut out = vec![0.0; n];
                            let p = if *null { std::ptr::null_mut() } else { out.as_mut_ptr() };
                            fmi2GetReal(c, vrs.as_ptr(), n, p)
                        }
                        1 => {
                            let mut out = vec![0; n];
                            let p = if *null { std::ptr::null_mut() } else { out.as_mut_ptr() };
                            fmi2GetInteger(c, vrs.as_ptr(), n, p)
                        }
                        2 => {
                            let mut out = vec![0; n];
                            let p = if *null { std::ptr::null_mut() } else { out.as_mut_ptr() };
                            fmi2GetBoolean(c, vrs.as_ptr(), n, p)
                        }
                        _ => {
                            let mut out = vec![std::ptr::null(); n];
                            let p = if *null { std::ptr::null_mut() } else { out.as_mut_ptr() };
                            let s = fmi2GetString(c, vrs.as_ptr(), n, p);
                            if s == fmi2Status::fmi2OK && !*null {
                                for &q in &out {
                                    prop_assert!(!q.is_null(), "fmi2GetString OK with a null string");
                                    let _ = CStr::from_ptr(q);
                                }
                            }
                            s
                        }
                    }
                }
                Call::ReadOutputs => return self.read_outputs(),
                Call::DoStep { at_time, t, h } => {
                    let t = if *at_time { self.time } else { *t };
                    let s = fmi2DoStep(c, t, *h, 1);
                    if matches!(s, fmi2Status::fmi2OK | fmi2Status::fmi2Warning) {
                        self.time = t + h;
                        self.read_outputs()?;
                    }
                    s
                }
                Call::GetState(r) => {
                    let mut s = self.pool_state(r);
                    let st = fmi2GetFMUstate(c, &mut s);
                    if st == fmi2Status::fmi2OK && !self.pool.contains(&s) {
                        self.pool.push(s);
                    }
                    st
                }
                Call::SetState(r) => {
                    let s = self.pool_state(r);
                    expect_error = s.is_null();
                    fmi2SetFMUstate(c, s)
                }
                Call::FreeState(r) => {
                    // a freed state stays in the pool: using it again must be refused, not crash
                    let mut s = self.pool_state(r);
                    fmi2FreeFMUstate(c, &mut s)
                }
                Call::Serialize { state, short_buffer } => {
                    let s = self.pool_state(state);
                    let mut n = 0usize;
                    let st = fmi2SerializedFMUstateSize(c, s, &mut n);
                    if st != fmi2Status::fmi2OK {
                        st
                    } else {
                        let size = if *short_buffer { n / 2 } else { n };
                        let mut buf = vec![0u8; n];
                        let st = fmi2SerializeFMUstate(c, s, buf.as_mut_ptr() as *mut c_char, size);
                        expect_error = *short_buffer && n > 0;
                        if st == fmi2Status::fmi2OK && !*short_buffer {
                            self.serialized.push(buf);
                        }
                        st
                    }
                }
                Call::Deserialize { bytes, into } => {
                    let valid = |i: usize| -> Option<Vec<u8>> {
                        if self.serialized.is_empty() {
                            None
                        } else {
                            Some(self.serialized[i % self.serialized.len()].clone())
                        }
                    };
                    let data: Option<Vec<u8>> = match bytes {
                        Bytes::Valid(i) => valid(*i),
                        Bytes::Truncated(i, n) => valid(*i).map(|mut b| {
                            b.truncate(n % b.len().max(1));
                            expect_error = true;
                            b
                        }),
                        Bytes::BitFlip(i, bit) => valid(*i).map(|mut b| {
                            let bit = bit % (8 * b.len());
                            b[bit / 8] ^= 1 << (bit % 8);
                            expect_error = true;
                            b
                        }),
                        Bytes::Random(b) => {
                            expect_error = true;
                            Some(b.clone())
                        }
                        Bytes::Empty => {
                            expect_error = true;
                            Some(vec![])
                        }
                        Bytes::Null => None,
                    };
                    let mut s = self.pool_state(into);
                    let st = match &data {
                        Some(b) => fmi2DeSerializeFMUstate(c, b.as_ptr() as *const c_char, b.len(), &mut s),
                        None => {
                            expect_error = true;
                            fmi2DeSerializeFMUstate(c, std::ptr::null(), 16, &mut s)
                        }
                    };
                    if st == fmi2Status::fmi2OK && !self.pool.contains(&s) {
                        self.pool.push(s);
                    }
                    if expect_error {
                        prop_assert_eq!(
                            st,
                            fmi2Status::fmi2Error,
                            "a corrupt serialized state ({:?}) was accepted",
                            bytes
                        );
                    }
                    st
                }
                Call::Status { which, kind, null } => {
                    let mut r = 0.0;
                    let mut b = 0;
                    let mut i = 0;
                    let mut st = fmi2Status::fmi2OK;
                    let mut s: fmi2String = std::ptr::null();
                    match which {
                        0 => fmi2GetRealStatus(c, *kind, if *null { std::ptr::null_mut() } else { &mut r }),
                        1 => fmi2GetBooleanStatus(c, *kind, if *null { std::ptr::null_mut() } else { &mut b }),
                        2 => fmi2GetIntegerStatus(c, *kind, &mut i),
                        3 => fmi2GetStatus(c, *kind, &mut st),
                        _ => fmi2GetStringStatus(c, *kind, &mut s),
                    }
                }
                Call::Unsupported(k) => match k {
                    0 => fmi2CancelStep(c),
                    1 => fmi2GetDirectionalDerivative(
                        c,
                        std::ptr::null(),
                        0,
                        std::ptr::null(),
                        0,
                        std::ptr::null(),
                        std::ptr::null_mut(),
                    ),
                    2 => fmi2SetRealInputDerivatives(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null()),
                    _ => fmi2GetRealOutputDerivatives(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null_mut()),
                },
            }
        };
        let what = format!("{call:?}");
        check_status(status, &what)?;
        // a reset clears the parameters, and a call may have set the guards' own: the host
        // puts its guards back (a preset is run at r = 1 mm, as a host sweeping it would)
        if matches!(call, Call::Reset | Call::SetReal { .. } | Call::SetInteger { .. }) {
            self.set_guards();
        }
        if let Call::SetString { value: Text::Preset(_), .. } = call {
            unsafe {
                let _ = fmi2SetReal(c, &vr_of("de_radius"), 1, &1e-3);
            }
        }
        if expect_error {
            prop_assert_eq!(status, fmi2Status::fmi2Error, "{} was accepted", what);
        }
        if self.logged && matches!(status, fmi2Status::fmi2Error | fmi2Status::fmi2Discard) {
            prop_assert!(self.messages() > before, "{what} returned {status:?} without a message");
        }
        Ok(())
    }

    /// Reads every output: OK means finite, and crack agrees with crack_time.
    fn read_outputs(&mut self) -> Result<(), TestCaseError> {
        let c = self.c;
        for v in VARIABLES.iter().filter(|v| v.ty() == VarType::Real) {
            let mut x = 0.0;
            let s = unsafe { fmi2GetReal(c, &v.vr, 1, &mut x) };
            check_status(s, "fmi2GetReal")?;
            if s == fmi2Status::fmi2OK {
                prop_assert!(x.is_finite(), "fmi2GetReal({}) = {x} with fmi2OK", v.name);
            }
        }
        let (mut crack, mut t) = (0, 0.0);
        let s1 = unsafe { fmi2GetBoolean(c, &vr_of("crack"), 1, &mut crack) };
        let s2 = unsafe { fmi2GetReal(c, &vr_of("crack_time"), 1, &mut t) };
        if s1 == fmi2Status::fmi2OK && s2 == fmi2Status::fmi2OK {
            prop_assert_eq!(crack != 0, t >= 0.0, "crack = {} but crack_time = {}", crack, t);
        }
        Ok(())
    }
}

fn run_sequence(seq: &Sequence) -> Result<(), TestCaseError> {
    let log = Log { messages: Mutex::new(vec![]) };
    let cb = callbacks(seq.with_logger.then_some(&log));
    let name = CString::new("fuzz").unwrap();
    let guid = CString::new(if seq.good_guid { GUID } else { "{not-the-guid}" }).unwrap();
    let res = CString::new("file:///nonexistent/resources").unwrap();
    let c = unsafe {
        fmi2Instantiate(
            if seq.null_name { std::ptr::null() } else { name.as_ptr() },
            seq.fmu_type,
            guid.as_ptr(),
            res.as_ptr(),
            &cb,
            0,
            0,
        )
    };
    let valid = seq.fmu_type == 1 && seq.good_guid && !seq.null_name;
    prop_assert_eq!(
        !c.is_null(),
        valid,
        "fmi2Instantiate(fmuType = {}, good GUID {}, null name {})",
        seq.fmu_type,
        seq.good_guid,
        seq.null_name
    );
    if c.is_null() {
        if seq.with_logger {
            prop_assert!(!log.messages.lock().unwrap().is_empty(), "a refused fmi2Instantiate logged nothing");
        }
        return Ok(());
    }
    let mut r = Runner {
        c,
        guards: seq.guards,
        log: &log,
        logged: seq.with_logger,
        pool: vec![],
        serialized: vec![],
        time: 0.0,
    };
    // the scene is the tiny one unless a call sets another; the guards bound every step
    unsafe {
        let (b, _) = c_text(&Text::Tiny);
        let p = b.as_ptr() as fmi2String;
        let _ = fmi2SetString(c, &vr_of("scene"), 1, &p);
    }
    r.set_guards();
    let result = seq.calls.iter().try_for_each(|call| {
        // without guards, only steps of at most 10 us, and those of 1e6 s and more, which the FMU
        // must refuse before any work (a step it took would hang the sequence: the watchdog)
        if let (false, Call::DoStep { h, .. }) = (seq.guards, call) {
            if *h > 1e-5 && *h < 1e6 {
                return Ok(());
            }
        }
        r.run(call)
    });
    for mut s in r.pool.drain(..) {
        let _ = unsafe { fmi2FreeFMUstate(c, &mut s) };
    }
    unsafe { fmi2FreeInstance(c) };
    result
}

/// Calls made, over all sequences.
static CALLS: AtomicU64 = AtomicU64::new(0);

fn sequences() -> u32 {
    std::env::var("FUZZ_SEQUENCES").ok().and_then(|v| v.parse().ok()).unwrap_or(3_000)
}

#[test]
fn random_call_sequences_never_crash_hang_or_lie() {
    // a random string may become field_output_directory, which the FMU resolves against the
    // host's working directory: the fuzzer's host works in a directory of its own (this test is
    // the only one in its binary, so changing the process's directory disturbs no other)
    let work = std::env::temp_dir().join(format!("lg_fuzz_cwd_{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    std::env::set_current_dir(&work).unwrap();
    // watchdog: a sequence that runs for more than 60 s is a hang
    static STARTED: AtomicU64 = AtomicU64::new(0);
    static CURRENT: Mutex<String> = Mutex::new(String::new());
    let epoch = std::time::Instant::now();
    std::thread::spawn(move || loop {
        std::thread::sleep(std::time::Duration::from_secs(5));
        let started = STARTED.load(Ordering::Relaxed);
        if started > 0 && epoch.elapsed().as_secs() > started + 60 {
            eprintln!("hang: a sequence ran for more than 60 s:\n{}", CURRENT.lock().unwrap());
            std::process::abort();
        }
    });
    let config = ProptestConfig { cases: sequences(), failure_persistence: None, ..ProptestConfig::default() };
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let slowest = Mutex::new((0.0, String::new()));
    let result = runner.run(&sequence(), |seq| {
        *CURRENT.lock().unwrap() = format!("{seq:#?}");
        STARTED.store(epoch.elapsed().as_secs().max(1), Ordering::Relaxed);
        let clock = std::time::Instant::now();
        let r = run_sequence(&seq);
        let wall = clock.elapsed().as_secs_f64();
        STARTED.store(0, Ordering::Relaxed);
        let mut s = slowest.lock().unwrap();
        if wall > s.0 {
            *s = (wall, format!("{seq:?}"));
        }
        r
    });
    let (wall, seq) = slowest.into_inner().unwrap();
    eprintln!(
        "{} sequences, {} calls in {:.1} s; the slowest sequence took {wall:.3} s: {:.2000}",
        sequences(),
        CALLS.load(Ordering::Relaxed),
        epoch.elapsed().as_secs_f64(),
        seq
    );
    let _ = std::fs::remove_dir_all(&work);
    if let Err(e) = result {
        panic!("{e}");
    }
}
