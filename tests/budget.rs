//! The memory estimate (`solver::budget::memory_estimate`, computed from a scene's fields before
//! anything is allocated, which the FMU compares with its `memory_limit`) is an upper bound of
//! the heap a model's build really takes, and not a wild one: a peak-tracking global allocator
//! measures the heap's high-water mark while `Model::new` runs, for every preset and for the
//! variants that change the counts most (whole-glass DE, FE only, fracture). The estimate must
//! lie between 1x and 4x the peak: below 1x the FMU could accept a scene that aborts the host,
//! above 4x it would refuse scenes that fit (the estimate's growth factor 2 for vectors grown
//! by pushing is the main margin).
//!
//! The cost estimate (`Model::estimated_cost`, the `estimated_cost` output) is a product of
//! counts and kernel costs; here it is checked only to scale with what it counts (twice the DE
//! zone, more cost), not against wall time: speed is measured by benchmarks, not tests.

use laminated_glass::scene::{DeZone, Scene};
use laminated_glass::solver::{budget, Model};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

struct Peak;
static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// One measurement at a time (tests run on threads).
static MEASURING: Mutex<()> = Mutex::new(());

unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = CURRENT.fetch_add(layout.size(), Ordering::SeqCst) + layout.size();
        PEAK.fetch_max(now, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        CURRENT.fetch_sub(layout.size(), Ordering::SeqCst);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > layout.size() {
            let now = CURRENT.fetch_add(new_size - layout.size(), Ordering::SeqCst) + new_size - layout.size();
            // a moving realloc holds both blocks for a moment
            PEAK.fetch_max(now + layout.size(), Ordering::SeqCst);
        } else {
            CURRENT.fetch_sub(layout.size() - new_size, Ordering::SeqCst);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// Heap growth at the high-water mark of building `scene`, bytes.
fn build_peak(scene: &Scene) -> usize {
    let _one = MEASURING.lock().unwrap();
    let base = CURRENT.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    let m = Model::new(scene).unwrap();
    let peak = PEAK.load(Ordering::SeqCst) - base;
    drop(m);
    peak
}

#[test]
fn the_memory_estimate_bounds_the_heap_of_a_build() {
    let mut cases = vec![];
    for name in Scene::PRESETS {
        let s = Scene::preset(name).unwrap();
        cases.push((name.to_string(), s.clone()));
        let mut whole = s.clone();
        whole.de_zone = DeZone::Whole;
        if whole.validate().is_ok() {
            cases.push((format!("{name}, whole DE"), whole));
        }
        let mut fe = s;
        fe.de_zone = DeZone::None;
        cases.push((format!("{name}, FE only"), fe));
    }
    for (name, s) in cases {
        let peak = build_peak(&s) as f64;
        let estimate = budget::memory_estimate(&s);
        println!("{name}: estimate {estimate:.3e} bytes, build peak {peak:.3e} bytes ({:.2}x)", estimate / peak);
        assert!(estimate >= peak, "{name}: estimate {estimate:e} below the peak {peak:e}");
        assert!(estimate <= 4.0 * peak, "{name}: estimate {estimate:e} over 4x the peak {peak:e}");
    }
}

#[test]
fn the_cost_estimate_grows_with_what_it_counts() {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    let fe = {
        let mut f = s.clone();
        f.de_zone = DeZone::None;
        Model::new(&f).unwrap()
    };
    let combined = Model::new(&s).unwrap();
    s.de_zone = DeZone::Whole;
    let whole = Model::new(&s).unwrap();
    let (a, b, c) = (fe.estimated_cost(), combined.estimated_cost(), whole.estimated_cost());
    println!("estimated cost, wall s per simulated s: FE only {a:.3e}, combined {b:.3e}, whole DE {c:.3e}");
    assert!(a > 0.0 && a.is_finite());
    // the per-step cost adds up what is built: every cost is positive, so the combined model
    // (FE elements replaced by DEs with 9 bonds each, plus links) costs more per step
    assert!(b * combined.dt > a * fe.dt, "{b:e} x {:e} vs {a:e} x {:e}", combined.dt, fe.dt);
    assert!(c.is_finite() && c > 0.0);
}
