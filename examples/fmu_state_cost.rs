//! What an FMU state costs on the default scene (three-point bending, r = 0.5 mm) after 20
//! communication steps of 1 us: bytes and wall time of fmi2GetFMUstate, fmi2SetFMUstate,
//! fmi2SerializeFMUstate and fmi2DeSerializeFMUstate, through the exported functions in-process
//! (median of `--repeat` calls; the heap growth of one held state is read from the allocator).
//! Then the heap a model holds per item: an FE-only and a DE-only glass block of 20 x 10 x 5
//! cells (r = 0.5 mm), built and stepped once, live bytes over elements (with their nodes) and
//! over DEs (with their bonds), with and without fracture.
//!
//!   cargo run --release --example fmu_state_cost [-- --repeat 20 --scene three_point_bending]

use clap::Parser;
use laminated_glass::fmi2::abi::*;
use laminated_glass::fmi2::types::*;
use laminated_glass::fmi2::variables::GUID;
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::CString;
use std::sync::atomic::{AtomicIsize, Ordering};
use std::time::Instant;

/// Counts live heap bytes, to measure what one held FMU state takes.
struct Counting;
static LIVE: AtomicIsize = AtomicIsize::new(0);
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE.fetch_add(l.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        LIVE.fetch_add(n as isize - l.size() as isize, Ordering::Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

#[derive(Parser)]
struct Args {
    /// Calls timed per function (the median is printed).
    #[arg(long, default_value_t = 20)]
    repeat: usize,
    /// Scene preset.
    #[arg(long, default_value = "three_point_bending")]
    scene: String,
}

fn median_us(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2] * 1e6
}

fn main() {
    let args = Args::parse();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let (name, guid) = (CString::new("cost").unwrap(), CString::new(GUID).unwrap());
    let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(!c.is_null());
    let scene = CString::new(args.scene.clone()).unwrap();
    let vr_scene = laminated_glass::fmi2::variables::named("scene").expect("declared").vr;
    let ok = fmi2Status::fmi2OK;
    unsafe {
        assert_eq!(fmi2SetString(c, &vr_scene, 1, &scene.as_ptr()), ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), ok);
        assert_eq!(fmi2EnterInitializationMode(c), ok);
        let st = fmi2ExitInitializationMode(c);
        assert!(st == ok || st == fmi2Status::fmi2Warning);
        for k in 0..20 {
            assert_eq!(fmi2DoStep(c, k as f64 * 1e-6, 1e-6, 1), ok);
        }
    }
    let (mut get, mut set, mut ser, mut de) = (vec![], vec![], vec![], vec![]);
    let mut size = 0usize;
    let mut held = 0isize;
    for _ in 0..args.repeat {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let before = LIVE.load(Ordering::Relaxed);
        let t = Instant::now();
        assert_eq!(unsafe { fmi2GetFMUstate(c, &mut s) }, ok);
        get.push(t.elapsed().as_secs_f64());
        held = LIVE.load(Ordering::Relaxed) - before;
        let t = Instant::now();
        assert_eq!(unsafe { fmi2SetFMUstate(c, s) }, ok);
        set.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(c, s, &mut size) }, ok);
        let mut buf = vec![0u8; size];
        assert_eq!(unsafe { fmi2SerializeFMUstate(c, s, buf.as_mut_ptr() as *mut _, size) }, ok);
        ser.push(t.elapsed().as_secs_f64());
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        let t = Instant::now();
        assert_eq!(unsafe { fmi2DeSerializeFMUstate(c, buf.as_ptr() as *const _, size, &mut s2) }, ok);
        de.push(t.elapsed().as_secs_f64());
        unsafe {
            assert_eq!(fmi2FreeFMUstate(c, &mut s), ok);
            assert_eq!(fmi2FreeFMUstate(c, &mut s2), ok);
        }
    }
    println!("| scene | held state (bytes) | serialized (bytes) | GetFMUstate (us) | SetFMUstate (us) | size + serialize (us) | DeSerializeFMUstate (us) |");
    println!("|---|---|---|---|---|---|---|");
    println!(
        "| {} | {held} | {size} | {:.0} | {:.0} | {:.0} | {:.0} |",
        args.scene,
        median_us(get),
        median_us(set),
        median_us(ser),
        median_us(de)
    );
    unsafe { fmi2FreeInstance(c) };
    use laminated_glass::scene::{DeZone, Material, Scene};
    use laminated_glass::solver::Model;
    println!();
    println!("| model (20 x 10 x 5 cells, r = 0.5 mm) | live heap (bytes) | per item |");
    println!("|---|---|---|");
    for (what, zone, fracture) in [
        ("FE only: per element", DeZone::None, false),
        ("DE only: per DE", DeZone::Whole, false),
        ("DE only, fracture: per DE", DeZone::Whole, true),
    ] {
        let mut s = Scene::glass_block("block", [20e-3, 10e-3, 5e-3], Material::GLASS);
        let fe_only = zone == DeZone::None;
        s.de_zone = zone;
        s.fracture.enabled = fracture;
        let before = LIVE.load(Ordering::Relaxed);
        let mut m = Model::new(&s).unwrap();
        m.step();
        let bytes = LIVE.load(Ordering::Relaxed) - before;
        let items = if fe_only { m.disc.counts.glass_fe } else { m.disc.counts.de };
        println!("| {what} ({items} items) | {bytes} | {:.0} |", bytes as f64 / items as f64);
        drop(m);
    }
}
