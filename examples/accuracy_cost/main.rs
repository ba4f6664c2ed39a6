//! The accuracy-cost study (issue 14, item 1): error against an independent reference and the
//! cost of the run, for every accuracy knob a scene has, one knob changed at a time from the
//! scene's base point; the Pareto front of error against wall time; the observed order of
//! convergence of each resolution knob.
//!
//! Scenes and their references, each a 3D solid computed by CalculiX (`calculix.rs`: C3D20R
//! hexahedra at two meshes, the finer the reference, their difference printed as its own
//! error), with the closed form of a thin-body theory beside it (`error_2` in the CSV):
//! * `cantilever`: the section 4.1 beam (120 x 12 x 20 mm glass, clamped, 147 N ramped over
//!   2 ms near the free end), four-point coupling, a DE layer w = 4 mm high through the middle,
//!   0-4 ms. Error: the largest deviation of the tip deflection from the 3D solid's (CalculiX's
//!   modal superposition) over the record, over its peak; beside it the same against the
//!   Euler-Bernoulli modal solution (10 modes), which leaves out shear deformation and rotary
//!   inertia (of relative order (h / L)^2 = 1%, and growing with the phase they shift).
//! * `plate`: the 100 x 2 x 100 mm simply supported glass plate of `tests/suite/plate.rs` on the
//!   graded mesh, its first natural frequency from free vibration. Error: against the 3D
//!   solid's first eigenfrequency; beside it against Mindlin's plate (shear factor 5/6).
//!
//! * `fracture` (`fracture.rs`): the three-point bending beam's crack onset, through time, place
//!   and fracture energy at three DE radii against the finest affordable run, with each
//!   figure's spread over step sequences and round-off.
//!
//! Knobs (each at four levels or more where it is a resolution): DE radius, DE zone extent,
//! penalty scale gamma, coupling variant, stable-step fraction and threads on the cantilever;
//! the FE mesh's largest size, growth ratio, layers per ply, a DE zone's extent, the multi-rate
//! ratio, the stable-step fraction and threads on the plate.
//!
//! The `accuracy` levels (`Scene::at_accuracy` of the study's scene at the presets' resolution,
//! r = 0.5 mm) are marked in the tables and plots, with a table of their own per scene;
//! `--scene presets` gives every preset's counts, step and estimated cost at each level
//! (`presets.rs`).
//!
//! For each point: error, wall time (model construction and stepping, not the reference's
//! evaluation), steps, peak heap bytes
//! (a counting global allocator, reset per run), and the FMU's `estimated_cost` (wall s per
//! simulated s on one core) beside the measured one (stepping only; single-thread rows are the
//! ones to compare). Every point is one run; the machine may be shared, so wall times carry its
//! noise (a few %).
//!
//!   cargo run --release --example accuracy_cost -- --csv target/accuracy \
//!       --markdown target/accuracy.md --png-dir examples/figures
//!   cargo run --release --example accuracy_cost -- --quick        # coarse levels, two minutes
//!
//! CalculiX must be installed (`examples/benches/calculix.sh` installs it).

use lg_testkit::{euler_bernoulli, plate_theory, plates};

mod calculix;
mod fracture;
mod presets;

use clap::{Parser, ValueEnum};
use euler_bernoulli::Cantilever;
use laminated_glass::scene::{Accuracy, Coupling, DeZone, EdgeSupport, Material, Scene};
use laminated_glass::solver::{Model, StageTimes};
use std::alloc::{GlobalAlloc, Layout, System};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The system allocator, counting the bytes live and their high-water mark.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let live = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(live, Ordering::Relaxed);
}

// SAFETY: every call is forwarded to `System` unchanged; the counters are only arithmetic.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Which {
    Cantilever,
    Plate,
    Fracture,
    /// Each preset at each `accuracy` level before the run: counts, step, estimated cost.
    Presets,
    All,
}

#[derive(Parser)]
struct Args {
    /// Which scene's study to run.
    #[arg(long, value_enum, default_value_t = Which::All)]
    scene: Which,
    /// Coarse levels only (a smoke run of the program, about a minute).
    #[arg(long)]
    quick: bool,
    /// Write PREFIX_<scene>.csv.
    #[arg(long)]
    csv: Option<String>,
    /// Write the tables as Markdown to this file.
    #[arg(long)]
    markdown: Option<String>,
    /// Write accuracy_cost_<scene>.png (error against wall time, log-log) to this directory.
    #[arg(long)]
    png_dir: Option<String>,
    /// Make the fracture table and plot from the CSV of an earlier run instead of running.
    #[arg(long)]
    replot_fracture: Option<String>,
    /// TTF font for the PNG text.
    #[arg(long, default_value = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")]
    font: String,
}

/// One point of a study: a knob at a level, the scene it makes and the threads it runs on.
struct Point {
    knob: &'static str,
    level: String,
    /// The level as a number (for the order of convergence), where it is one.
    value: f64,
    scene: Scene,
    threads: usize,
    /// The `accuracy` level this point is (the study's scene at the presets' resolution moved by
    /// `Scene::at_accuracy`), if it is one.
    accuracy: Option<Accuracy>,
}

/// What one run gave.
struct Row {
    knob: &'static str,
    level: String,
    value: f64,
    accuracy: Option<Accuracy>,
    de: usize,
    fe: usize,
    /// Relative error against the reference.
    error: f64,
    /// The run's figure (peak tip deflection, m; or frequency, rad/s).
    figure: f64,
    /// Against the thin-body closed form, where the scene has one (Euler-Bernoulli's
    /// deflection, Mindlin's frequency).
    error_2: Option<f64>,
    wall: f64,
    steps: u64,
    dt: f64,
    peak_bytes: usize,
    threads: usize,
    /// `Model::estimated_cost`, wall s per simulated s on one core.
    estimated: f64,
    /// Stepping wall time per simulated second.
    measured: f64,
    /// Where the stepping's time went.
    stages: StageTimes,
    pareto: bool,
}

/// Runs `f` with the heap's high-water mark reset: its result, wall seconds, peak bytes above
/// what was live before.
fn measured<T>(f: impl FnOnce() -> T) -> (T, f64, usize) {
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let clock = Instant::now();
    let out = f();
    let wall = clock.elapsed().as_secs_f64();
    (out, wall, PEAK.load(Ordering::Relaxed).saturating_sub(base))
}

/// A study: its name, the reference's description, the points and how a point is run.
struct Study {
    name: &'static str,
    figure: &'static str,
    error: &'static str,
    points: Vec<Point>,
    /// Resolution knobs and the three levels, finest last, in a constant ratio, from which their
    /// observed order is taken.
    orders: Vec<(&'static str, [f64; 3])>,
    /// The base point's level of each knob (for the orders).
    base_levels: Vec<(&'static str, f64)>,
    /// The reference's own error: the coarser CalculiX mesh against the finer.
    reference_error: f64,
    /// The reference's figure (as the runs' `figure`).
    reference_figure: f64,
    run: Box<dyn Fn(&Point) -> Row>,
}

fn base_row(p: &Point, m: &Model) -> Row {
    Row {
        knob: p.knob,
        level: p.level.clone(),
        value: p.value,
        accuracy: p.accuracy,
        de: m.disc.counts.de,
        fe: m.disc.counts.glass_fe + m.disc.counts.interlayer_fe,
        error: 0.0,
        figure: 0.0,
        error_2: None,
        wall: 0.0,
        steps: 0,
        dt: m.dt,
        peak_bytes: 0,
        threads: p.threads,
        estimated: m.estimated_cost(),
        measured: 0.0,
        stages: StageTimes::default(),
        pareto: false,
    }
}

/// The point of `base` changed by `change`, on one thread.
fn variant(base: &Scene, knob: &'static str, level: String, value: f64, change: &dyn Fn(&mut Scene)) -> Point {
    let mut scene = base.clone();
    change(&mut scene);
    Point { knob, level, value, scene, threads: 1, accuracy: None }
}

/// Tags the single-thread points that are `balanced` (the study's scene at the presets'
/// resolution) moved to each of `levels` by `Scene::at_accuracy`, and adds the levels no knob
/// already gives.
fn tag_levels(points: &mut Vec<Point>, balanced: &Scene, levels: &[Accuracy]) {
    for &a in levels {
        let s = balanced.at_accuracy(a);
        let same = |p: &Point| p.threads == 1 && Scene { accuracy: a, ..p.scene.clone() } == s;
        match points.iter_mut().find(|p| same(p)) {
            Some(p) => p.accuracy = Some(a),
            None => points.push(Point {
                accuracy: Some(a),
                ..variant(&s, "accuracy", a.name().into(), a.length_factor(), &|_| ())
            }),
        }
    }
}

/// The levels a study tags: all three, or in quick mode `draft` alone.
fn levels(quick: bool) -> &'static [Accuracy] {
    if quick {
        &[Accuracy::Draft]
    } else {
        &Accuracy::ALL
    }
}

/// The knobs every scene has: the step fraction (from its base 0.9) and two threads.
fn step_and_threads(points: &mut Vec<Point>, base: &Scene, quick: bool) {
    let safeties: &[f64] = if quick { &[0.45] } else { &[0.6, 0.45, 0.225] };
    for &f in safeties {
        points.push(variant(base, "step fraction", format!("{f} x limit"), f, &|s| s.time_step_safety = f));
    }
    points.push(Point { threads: 2, ..variant(base, "threads", "2 threads".into(), 2.0, &|_| ()) });
}

// ---- the cantilever ----

const CANTILEVER_END: f64 = 4e-3;

fn cantilever_base(r: f64) -> Scene {
    let mut s = Scene::cantilever(4e-3);
    s.de_radius = r;
    s.coupling = Coupling::FourPoint;
    s
}

fn cantilever_study(quick: bool) -> Study {
    let mm = 1e-3;
    let r0 = if quick { 2.0 * mm } else { 1.0 * mm };
    let base = cantilever_base(r0);
    // the base point's levels are in the study's `base_levels`
    let mut points = vec![variant(&base, "base", "base".into(), 0.0, &|_| ())];
    let with = |knob, level, value, change: &dyn Fn(&mut Scene)| variant(&base, knob, level, value, change);
    let radii: &[f64] = if quick { &[1.0] } else { &[2.0, 2.0 / 3.0, 0.5] };
    for &r in radii {
        points.push(with("DE radius", format!("r = {r:.3} mm"), r * mm, &|s| s.de_radius = r * mm));
    }
    let zones: &[f64] = if quick { &[0.0] } else { &[0.0, 8.0, 12.0] };
    for &w in zones {
        points.push(with("DE zone", format!("w = {w} mm"), w * mm, &|s| {
            let l = s.length;
            let b = s.width;
            let h = s.thickness();
            s.de_zone = match w {
                0.0 => DeZone::None,
                w if w >= h / mm => DeZone::Whole,
                w => DeZone::Box { min: [0.0, 0.5 * (h - w * mm), 0.0], max: [l, 0.5 * (h + w * mm), b] },
            };
        }));
    }
    let gammas: &[f64] = if quick { &[1.0] } else { &[0.01, 0.03, 0.3, 1.0] };
    for &g in gammas {
        points.push(with("gamma", format!("gamma = {g}/mm"), g, &|s| s.penalty_scale = g));
    }
    points.push(with("coupling", "surface-centre".into(), 0.0, &|s| s.coupling = Coupling::SurfaceCenter));
    step_and_threads(&mut points, &base, quick);
    // the levels of the presets' r = 0.5 mm: 1 mm (the base), 0.5 mm and 0.25 mm (some 25 min)
    tag_levels(&mut points, &cantilever_base(Scene::DEFAULT_DE_RADIUS), levels(quick));
    let orders = if quick {
        vec![]
    } else {
        vec![("DE radius", [2.0 * mm, 1.0 * mm, 0.5 * mm]), ("step fraction", [0.9, 0.45, 0.225])]
    };
    // the 3D reference: CalculiX's C3D20R at 2 and 1 mm (half the width: 1,800 and 14,400
    // elements; in quick mode 2 x 4 x 5 and 2 mm; the load line x = 118 mm must be an element
    // boundary, so 60 or 120 elements along x)
    let g = base.plies[0].material;
    let load = base.force_patch.clone().expect("the cantilever's load");
    let solve = |n: [usize; 3]| {
        calculix::cantilever(
            &calculix::workdir(),
            [base.length, base.thickness(), base.width],
            [g.youngs_modulus, g.poissons_ratio, g.density],
            load.x,
            load.peak,
            load.rise_time,
            n,
        )
    };
    let (coarse, fine) =
        if quick { (solve([60, 3, 2]), solve([60, 6, 5])) } else { (solve([60, 6, 5]), solve([120, 12, 10])) };
    let peak = |u: &[f64]| u.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let reference_error = coarse.iter().zip(&fine).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak(&fine);
    Study {
        name: "cantilever",
        figure: "peak tip deflection, mm",
        error: "max |u_A - u_3D| / max |u_3D| over 0-4 ms",
        points,
        orders,
        base_levels: vec![("DE radius", r0), ("step fraction", 0.9)],
        reference_error,
        reference_figure: fine.iter().copied().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a }),
        run: Box::new(move |p| run_cantilever(p, &fine)),
    }
}

/// The reference's deflection at t (linear between its 1 us samples).
fn sampled(u: &[f64], t: f64) -> f64 {
    let x = t / 1e-6;
    let i = (x.floor() as usize).min(u.len() - 2);
    u[i] + (x - i as f64) * (u[i + 1] - u[i])
}

fn run_cantilever(p: &Point, reference: &[f64]) -> Row {
    let eb = Cantilever::of_scene(&p.scene, 10);
    let eb_peak = (0..=4000).map(|i| eb.deflection(p.scene.length, i as f64 * 1e-6).abs()).fold(0.0, f64::max);
    let ref_peak = reference.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let ((row, build, step_wall), _, bytes) = measured(|| {
        let clock = Instant::now();
        let mut m = Model::new(&p.scene).expect("valid scene");
        m.set_threads(p.threads).expect("threads");
        let build = clock.elapsed().as_secs_f64();
        let mut row = base_row(p, &m);
        let (mut worst, mut worst_eb, mut peak) = (0.0f64, 0.0f64, 0.0f64);
        // the stepping alone is timed: the reference's modal sum at every step is not the model's
        let mut step_wall = 0.0;
        while m.state.time < CANTILEVER_END - 0.5 * m.dt {
            let clock = Instant::now();
            m.step();
            step_wall += clock.elapsed().as_secs_f64();
            let d = m.deflection();
            worst = worst.max((d - sampled(reference, m.state.time)).abs());
            worst_eb = worst_eb.max((d - eb.deflection(p.scene.length, m.state.time)).abs());
            if d.abs() > peak.abs() {
                peak = d;
            }
        }
        row.steps = m.state.steps;
        row.stages = m.state.timings;
        row.error = worst / ref_peak;
        row.error_2 = Some(worst_eb / eb_peak);
        row.figure = peak;
        (row, build, step_wall)
    });
    Row { wall: build + step_wall, peak_bytes: bytes, measured: step_wall / CANTILEVER_END, ..row }
}

// ---- the plate ----

const PLATE_SIDE: f64 = 0.1;
const PLATE_THICKNESS: f64 = 2e-3;

/// A DE zone through the plate's thickness, a `side` square at its centre.
fn centre_zone(side: f64) -> DeZone {
    let (c, half) = (0.5 * PLATE_SIDE, 0.5 * side);
    DeZone::Box { min: [c - half, 0.0, c - half], max: [c + half, PLATE_THICKNESS, c + half] }
}

fn plate_base() -> Scene {
    plates::plate(PLATE_SIDE, PLATE_THICKNESS, 8e-3, EdgeSupport::SimplySupported)
}

fn plate_study(quick: bool) -> Study {
    let mm = 1e-3;
    let base = plate_base();
    // the base point's levels are in the study's `base_levels`
    let mut points = vec![variant(&base, "base", "base".into(), 0.0, &|_| ())];
    let with = |knob, level, value, change: &dyn Fn(&mut Scene)| variant(&base, knob, level, value, change);
    let sizes: &[f64] = if quick { &[16.0] } else { &[16.0, 4.0, 2.0] };
    for &h in sizes {
        points.push(with("largest size", format!("max {h} mm"), h * mm, &|s| {
            s.fe_mesh.as_mut().unwrap().max_size = Some(h * mm)
        }));
    }
    // a uniform mesh of in-plane size h (no grading): the resolution knob whose order is clean
    let uniform: &[f64] = if quick { &[10.0] } else { &[10.0, 5.0, 2.5, 1.25] };
    for &h in uniform {
        points.push(with("uniform size", format!("uniform {h} mm"), h * mm, &|s| {
            let fe = s.fe_mesh.as_mut().unwrap();
            fe.fine_size = Some(h * mm);
            fe.max_size = Some(h * mm);
            fe.growth = 1.0;
        }));
    }
    let growths: &[f64] = if quick { &[2.0] } else { &[1.1, 1.5, 2.0] };
    for &g in growths {
        points.push(with("growth", format!("growth {g}"), g, &|s| s.fe_mesh.as_mut().unwrap().growth = g));
    }
    let layers: &[u32] = if quick { &[1] } else { &[1, 4, 8] };
    for &n in layers {
        points.push(with("layers", format!("{n} layers"), n as f64, &|s| s.fe_mesh.as_mut().unwrap().layers = vec![n]));
    }
    let zones: &[f64] = if quick { &[10.0] } else { &[10.0, 20.0, 40.0] };
    for &z in zones {
        points.push(with("DE zone", format!("{z} mm square"), z * mm, &|s| {
            s.de_zone = centre_zone(z * mm);
        }));
    }
    // the far field steps slower only where something else sets the step: the 20 mm zone's DEs
    // at the fracture presets' 0.5 of the limit (at 0.9 the plate's own hexahedra leave no room
    // for a ratio of 2); ratio 1 is the same run at one step
    let ratios: &[u32] = if quick { &[1, 4] } else { &[1, 2, 4, 8] };
    for &k in ratios {
        points.push(with("multi-rate", format!("20 mm zone at 0.5, ratio <= {k}"), k as f64, &|s| {
            s.de_zone = centre_zone(20.0 * mm);
            s.time_step_safety = 0.5;
            s.multi_rate.max_ratio = k;
        }));
    }
    step_and_threads(&mut points, &base, quick);
    // the base is at the presets' resolution (r = 0.5 mm, the default largest size 8 mm)
    tag_levels(&mut points, &base, levels(quick));
    let orders = if quick {
        vec![]
    } else {
        vec![
            ("uniform size", [10.0 * mm, 5.0 * mm, 2.5 * mm]),
            ("uniform size", [5.0 * mm, 2.5 * mm, 1.25 * mm]),
            ("largest size", [16.0 * mm, 8.0 * mm, 4.0 * mm]),
            ("layers", [2.0, 4.0, 8.0]),
            ("step fraction", [0.9, 0.45, 0.225]),
        ]
    };
    // the 3D reference: CalculiX's C3D20R on a quarter plate, 2 x 1 mm and 1 x 0.5 mm (1,250
    // and 10,000 elements; in quick mode 4 x 1 and 2 x 1 mm)
    let g = Material::GLASS;
    let solve = |size: f64, layers: usize| {
        let quarter = (0.5 * PLATE_SIDE / (size * mm)).round() as usize;
        calculix::plate_frequency(
            &calculix::workdir(),
            PLATE_SIDE,
            PLATE_THICKNESS,
            [g.youngs_modulus, g.poissons_ratio, g.density],
            [quarter, layers, quarter],
        )
    };
    let (coarse, fine) = if quick { (solve(4.0, 2), solve(2.0, 2)) } else { (solve(2.0, 2), solve(1.0, 4)) };
    Study {
        name: "plate",
        figure: "first frequency, rad/s",
        error: "|omega_1 / omega_3D - 1|",
        points,
        orders,
        base_levels: vec![("largest size", 8.0 * mm), ("layers", 2.0), ("growth", 1.2), ("step fraction", 0.9)],
        reference_error: (coarse / fine - 1.0).abs(),
        reference_figure: fine,
        run: Box::new(move |p| run_plate(p, fine)),
    }
}

fn run_plate(p: &Point, reference: f64) -> Row {
    let glass = Material::GLASS;
    let d = plate_theory::rigidity(glass.youngs_modulus, glass.poissons_ratio, PLATE_THICKNESS);
    let kirchhoff = plate_theory::first_frequency(
        plate_theory::SIMPLY_SUPPORTED_LAMBDA2,
        PLATE_SIDE,
        d,
        glass.density,
        PLATE_THICKNESS,
    );
    let mindlin =
        plate_theory::mindlin_first_frequency(PLATE_SIDE, d, glass.shear_modulus(), glass.density, PLATE_THICKNESS);
    let periods = 3.0;
    let shape = |x: f64, z: f64| (std::f64::consts::PI * x).sin() * (std::f64::consts::PI * z).sin();
    let ((row, step_wall), wall, bytes) = measured(|| {
        let mut m = Model::new(&p.scene).expect("valid scene");
        m.set_threads(p.threads).expect("threads");
        let mut row = base_row(p, &m);
        let t_end = periods * 2.0 * std::f64::consts::PI / kirchhoff;
        row.steps = (t_end / m.dt).ceil() as u64;
        let clock = Instant::now();
        let omega = plates::first_frequency_of(&mut m, shape, kirchhoff, periods);
        let step_wall = clock.elapsed().as_secs_f64();
        row.stages = m.state.timings;
        row.figure = omega;
        row.error = (omega / reference - 1.0).abs();
        row.error_2 = Some(omega / mindlin - 1.0);
        (row, step_wall / t_end)
    });
    Row { wall, peak_bytes: bytes, measured: step_wall, ..row }
}

// ---- the front, the orders, the tables ----

/// Marks the rows no other row beats in both error and wall time.
fn mark_front(rows: &mut [Row]) {
    for i in 0..rows.len() {
        let dominated =
            (0..rows.len()).any(|j| j != i && rows[j].wall <= rows[i].wall && rows[j].error < rows[i].error);
        rows[i].pareto = !dominated;
    }
}

/// The observed order of a knob from its figures at three levels in a constant ratio (finest
/// last) and the Richardson extrapolation of the figure.
fn order(study: &Study, rows: &[Row], knob: &str, levels: [f64; 3]) -> Option<(f64, f64)> {
    let same = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    let base = study.base_levels.iter().find(|(k, _)| *k == knob).map(|(_, v)| *v);
    let figure = |v: f64| {
        rows.iter()
            .find(|r| (r.knob == knob && same(r.value, v)) || (r.knob == "base" && base.is_some_and(|b| same(b, v))))
            .map(|r| r.figure)
    };
    let (a, b, c) = (figure(levels[0])?, figure(levels[1])?, figure(levels[2])?);
    // a knob that moves the figure by round-off only has no order
    if (a - b).abs().max((b - c).abs()) < 1e-9 * c.abs() {
        return Some((f64::NAN, c));
    }
    let ratio = levels[0] / levels[1];
    let p = ((a - b) / (b - c)).abs().ln() / ratio.ln();
    Some((p, c + (c - b) / (ratio.powf(p) - 1.0)))
}

const HEADER: &str = "| knob | level | DE | FE | steps | wall s | peak MB | error | estimated s/s | measured s/s | front |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | :---: |";

fn line(r: &Row) -> String {
    format!(
        "| {} | {}{} | {} | {} | {} | {:.2} | {:.1} | {:.3e} | {:.3e} | {:.3e}{} | {} |",
        r.knob,
        r.level,
        r.accuracy.map_or(String::new(), |a| format!(" (**{}**)", a.name())),
        r.de,
        r.fe,
        r.steps,
        r.wall,
        r.peak_bytes as f64 / 1e6,
        r.error,
        r.estimated,
        r.measured,
        if r.threads > 1 { format!(" ({} threads)", r.threads) } else { String::new() },
        if r.pareto { "*" } else { "" }
    )
}

fn main() {
    let args = Args::parse();
    let mut studies = vec![];
    if matches!(args.scene, Which::Cantilever | Which::All) {
        studies.push(cantilever_study(args.quick));
    }
    if matches!(args.scene, Which::Plate | Which::All) {
        studies.push(plate_study(args.quick));
    }
    let mut md = String::new();
    for study in &studies {
        println!(
            "## {}: error = {} (the 3D reference's own error, its coarser mesh against it: {:.2e})\n\n{HEADER}",
            study.name, study.error, study.reference_error
        );
        let mut rows = vec![];
        for p in &study.points {
            let row = (study.run)(p);
            println!("{}", line(&row));
            rows.push(row);
        }
        mark_front(&mut rows);
        writeln!(
            md,
            "### {}\n\nerror = {} (the reference's own error: {:.2e}); `*`: on the Pareto front.\n\n{HEADER}",
            study.name, study.error, study.reference_error
        )
        .unwrap();
        for r in &rows {
            writeln!(md, "{}", line(r)).unwrap();
        }
        let mut orders = String::new();
        for (knob, levels) in &study.orders {
            if let Some((p, extrapolated)) = order(study, &rows, knob, *levels) {
                writeln!(
                    orders,
                    "| {} | {} ({}) | {} | {:.6e} |",
                    study.name,
                    knob,
                    levels.map(|v| format!("{v}")).join(", "),
                    if p.is_nan() { "none (round-off only)".to_string() } else { format!("{p:.2}") },
                    extrapolated * if study.name == "cantilever" { 1e3 } else { 1.0 }
                )
                .unwrap();
            }
        }
        if !orders.is_empty() {
            let head = format!(
                "\n| scene | knob | observed order | extrapolated {} (3D reference: {:.6e}) |\n| --- | --- | ---: | ---: |\n",
                study.figure,
                study.reference_figure * if study.name == "cantilever" { 1e3 } else { 1.0 }
            );
            println!("{head}{orders}");
            writeln!(md, "{head}{orders}").unwrap();
        }
        println!(
            "front: {}",
            rows.iter().filter(|r| r.pareto).map(|r| r.level.as_str()).collect::<Vec<_>>().join(", ")
        );
        let summary = level_summary(study.name, &rows);
        println!("{summary}");
        writeln!(md, "{summary}").unwrap();
        if let Some(prefix) = &args.csv {
            let path = format!("{prefix}_{}.csv", study.name);
            write_csv(&path, &rows).expect("writable CSV");
            println!("wrote {path}");
        }
        if let Some(dir) = &args.png_dir {
            let path = format!("{dir}/accuracy_cost_{}.png", study.name);
            chart(study, &rows, &path, &args.font).expect("PNG");
            println!("wrote {path}");
        }
    }
    if matches!(args.scene, Which::Fracture | Which::All) {
        md += &fracture::study(
            args.quick,
            args.replot_fracture.as_deref(),
            args.csv.as_deref(),
            args.png_dir.as_deref(),
            &args.font,
        );
    }
    if matches!(args.scene, Which::Presets | Which::All) {
        md += &presets::table(args.quick);
    }
    if let Some(path) = &args.markdown {
        std::fs::write(path, md).expect("writable Markdown");
    }
}

/// The `accuracy` levels' rows side by side: error, wall time, estimated cost, and draft's wall
/// time against converged's.
fn level_summary(name: &str, rows: &[Row]) -> String {
    let mut out = format!("\n| {name}: accuracy | error | wall s | estimated s/s |\n| --- | ---: | ---: | ---: |\n");
    let of = |a: Accuracy| rows.iter().find(|r| r.accuracy == Some(a));
    for a in Accuracy::ALL {
        if let Some(r) = of(a) {
            writeln!(out, "| {} | {:.3e} | {:.2} | {:.3e} |", a.name(), r.error, r.wall, r.estimated).unwrap();
        }
    }
    if let (Some(d), Some(c)) = (of(Accuracy::Draft), of(Accuracy::Converged)) {
        writeln!(
            out,
            "\nconverged / draft: {:.0} x the wall time, {:.0} x the estimated cost",
            c.wall / d.wall,
            c.estimated / d.estimated
        )
        .unwrap();
    }
    out
}

fn write_csv(path: &str, rows: &[Row]) -> Result<(), Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "knob",
        "level",
        "value",
        "accuracy",
        "de",
        "fe",
        "error",
        "figure",
        "error_2",
        "wall_s",
        "steps",
        "dt_s",
        "peak_bytes",
        "threads",
        "estimated_cost",
        "measured_cost",
        "fe_s",
        "bonds_s",
        "links_s",
        "contact_s",
        "integrate_s",
        "pareto",
    ])?;
    for r in rows {
        w.write_record([
            r.knob.to_string(),
            r.level.clone(),
            format!("{:e}", r.value),
            r.accuracy.map_or("", |a| a.name()).to_string(),
            r.de.to_string(),
            r.fe.to_string(),
            format!("{:e}", r.error),
            format!("{:e}", r.figure),
            r.error_2.map_or(String::new(), |e| format!("{e:e}")),
            format!("{:.4}", r.wall),
            r.steps.to_string(),
            format!("{:e}", r.dt),
            r.peak_bytes.to_string(),
            r.threads.to_string(),
            format!("{:e}", r.estimated),
            format!("{:e}", r.measured),
            format!("{:.4}", r.stages.fe),
            format!("{:.4}", r.stages.bonds),
            format!("{:.4}", r.stages.links),
            format!("{:.4}", r.stages.contact),
            format!("{:.4}", r.stages.integrate),
            r.pareto.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn chart(study: &Study, rows: &[Row], path: &str, font: &str) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let font = std::fs::read(font).map_err(|e| format!("font {font}: {e}"))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let root = BitMapBackend::new(path, (1000, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let (w_lo, w_hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r.wall), hi.max(r.wall)));
    let (e_lo, e_hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r.error), hi.max(r.error)));
    let mut c = ChartBuilder::on(&root)
        .caption(format!("{}: error ({}) against wall time", study.name, study.error), ("sans-serif", 18))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        // headroom above the points for the legend
        .build_cartesian_2d((w_lo * 0.7..w_hi * 1.6).log_scale(), (e_lo * 0.7..e_hi * 20.0).log_scale())?;
    c.configure_mesh()
        .x_desc("wall s (construction and stepping, one run each)")
        .y_desc("relative error")
        .x_labels(8)
        .y_labels(8)
        .light_line_style(WHITE)
        .y_label_formatter(&|e| format!("{e:.0e}"))
        .label_style(("sans-serif", 13))
        .draw()?;
    // the front as a staircase: from each front point the error holds until the next, cheaper
    // to more expensive
    let mut front: Vec<(f64, f64)> = rows.iter().filter(|r| r.pareto).map(|r| (r.wall, r.error)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut stairs = vec![];
    for (i, &(w, e)) in front.iter().enumerate() {
        stairs.push((w, e));
        stairs.push((front.get(i + 1).map_or(w_hi * 1.5, |n| n.0), e));
    }
    c.draw_series(LineSeries::new(stairs, BLACK.stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
    c.draw_series(front.iter().map(|&p| Circle::new(p, 9, BLACK.stroke_width(2))))?;
    let mut knobs: Vec<&str> = vec![];
    for r in rows {
        if !knobs.contains(&r.knob) {
            knobs.push(r.knob);
        }
    }
    for (i, knob) in knobs.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let pts: Vec<&Row> = rows.iter().filter(|r| r.knob == *knob).collect();
        c.draw_series(pts.iter().map(|r| Circle::new((r.wall, r.error), 5, color.filled())))?
            .label(*knob)
            .legend(move |(x, y)| Circle::new((x + 9, y), 5, color.filled()));
        for r in pts {
            c.draw_series(std::iter::once(Text::new(r.level.clone(), (r.wall * 1.06, r.error), ("sans-serif", 11))))?;
        }
    }
    // the accuracy levels: a square around each, its name below
    let marked: Vec<&Row> = rows.iter().filter(|r| r.accuracy.is_some()).collect();
    let red = RGBColor(200, 0, 0);
    c.draw_series(marked.iter().map(|r| {
        EmptyElement::at((r.wall, r.error))
            + Rectangle::new([(-10, -10), (10, 10)], red.stroke_width(3))
            + Text::new(r.accuracy.map_or("", |a| a.name()), (-24, 14), ("sans-serif", 14).into_font().color(&red))
    }))?
    .label("accuracy levels")
    .legend(move |(x, y)| Rectangle::new([(x + 2, y - 6), (x + 14, y + 6)], red.stroke_width(3)));
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    root.present()?;
    Ok(())
}
