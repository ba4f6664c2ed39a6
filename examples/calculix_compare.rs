//! Cost per element-step of our explicit FE against CalculiX's explicit dynamics (`ccx`, element
//! C3D8R) on the same FE-only cantilever mesh, as a ratio.
//!
//!   bash examples/benches/calculix.sh                       # installs ccx if missing, runs this
//!   cargo run --release --example calculix_compare -- --steps 200 --extra 200 --repeat 2
//!
//! At the defaults a run takes some 7 minutes, two thirds of it the mass-scaled variant;
//! `--modes linear,nlgeom` takes some 2.5.
//!
//! The mesh is `Scene::cantilever(0.0)` (no DE layer: hexahedra only, cubes of side 2r; at the
//! default r = 0.5 mm 120 x 12 x 20 = 28,800 elements), clamped at x = 0 and loaded by the
//! scene's own force patch (147 N ramped over 2 ms on a line across the top, 2 mm from the free
//! end). The same nodes, connectivity (converted to CalculiX's C3D8 node order, checked against
//! the geometry of every element), clamped dofs, nodal loads with their ramp and material (the
//! fields of `Material::GLASS`) go into a CalculiX deck with `*DYNAMIC, DIRECT, EXPLICIT`: lumped
//! mass, fixed increment, no equations solved, and no output but the displacements and
//! velocities of the last increment.
//!
//! # The increment
//! ccx 2.20 does not take the increment of the deck in an explicit step: it uses its own Courant
//! estimate (for C3D8R 0.8 * 0.98 * 2 * 0.5 h / (2 c) = 0.392 h/c at alpha = 0, c the
//! dilatational wave speed, h the element height), capped by the maximum increment (4th value of
//! the *DYNAMIC data line); only a minimum increment (3rd value) above its estimate makes it take
//! a larger one, by selective mass scaling, which makes the mass matrix non-diagonal (factorised
//! once, then solved with at every increment). Our step (printed in units of h/c) is above that
//! estimate. So:
//! * `linear`, `nlgeom`: small strains, or geometrically nonlinear like our St. Venant-Kirchhoff
//!   kernel, at ccx's largest increment without mass scaling, found by a short probe run and then
//!   imposed exactly (as the maximum increment, just below ccx's estimate);
//! * `linear-mass-scaled`: small strains at exactly our dt, by ccx's mass scaling.
//!
//! The cost of an increment does not depend on its size; the last column of the table adds that
//! ccx needs more increments for the same simulated time.
//!
//! # What is measured, on one thread
//! * CalculiX: the CPU time (user + system, from bash's `times`) and the wall time of `ccx` for
//!   N1 and for N2 = N1 + extra increments. A run also reads the deck, sets up (mass matrix,
//!   stable-increment estimate, the mesh written to the .frd file), computes the initial
//!   accelerations and writes the output; none of that depends on the number of increments, so
//!   (t2 - t1) / (N2 - N1) / elements is the cost of one increment per element, with everything a
//!   ccx increment does (stresses and internal forces of every element, hourglass forces, the
//!   explicit update, its bookkeeping). OMP_NUM_THREADS and the CCX_NPROC_* variables are 1; the
//!   threads ccx reports are printed. That a run took exactly N increments of the intended size
//!   is checked (in explicit steps ccx writes no increments to its .sta and .cvg files): the *STEP
//!   allows at most N increments (ccx stops with an error beyond), the step is N increments long,
//!   ccx's log shows the increment it selected, and the final output is at the end of the step.
//! * Ours: `model.step()` (all forces and the integration) over `extra` steps after a warm-up of
//!   N1 steps, and the FE kernel alone, `hexes.accumulate::<false>`, as often; per element, CPU
//!   time of the thread (/proc/thread-self/schedstat) and wall time; the threads of the process
//!   are printed (the model must not have started workers of its own).
//!
//! The machine may be shared: CPU times are what the table uses; `--repeat` takes the fastest.
//! In brackets, the system part of ccx's time: on large meshes ccx allocates and frees arrays
//! above glibc's mmap threshold at every increment, and faulting their pages in again is kernel
//! time (GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432 removes most of it).
//!
//! # Same problem?
//! After N2 increments of ccx's size, against our model run N2 steps of the same size
//! (`model.dt` set to it): the tip deflection (the scene's probe point, top of the free end at
//! mid-width), the deflection of the load line (its nodes weighted by their shares of the load:
//! the displacement the load works on) and the kinetic energy (ccx's nodal velocities with our
//! lumped masses; ours by central differences of the positions). The elements differ: ccx's
//! C3D8R has Flanagan-Belytschko hourglass control with a fixed stiffness (a = 0.0005 sum|B|^2 / V
//! times the modulus, shape8hr.f and hgforce.f); ours has the hourglass stiffness of the
//! incompatible-mode element. Early on the response is local to the load, where the hourglass
//! control matters most; once the beam bends (some 100 us) the two agree closely.

use clap::{Parser, ValueEnum};
use laminated_glass::fe::incompatible_modes::NODE_SIGNS;
use laminated_glass::scene::{Material, Scene};
use laminated_glass::solver::Model;
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

type Vec3 = Vector3<f64>;

#[derive(Parser)]
struct Args {
    /// DE radius r, m; the hexahedra are cubes of side 2r.
    #[arg(long, default_value_t = 0.5e-3)]
    de_radius: f64,
    /// N1: increments of the first ccx run, and our warm-up steps.
    #[arg(long, default_value_t = 200)]
    steps: usize,
    /// N2 - N1: the extra increments of the second ccx run, and the steps we time.
    #[arg(long, default_value_t = 200)]
    extra: usize,
    /// Runs of each ccx job (and of each of our timings, at least 3); the fastest is taken.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// CalculiX variants to run.
    #[arg(long, value_enum, value_delimiter = ',',
          default_values_t = [CcxMode::Linear, CcxMode::Nlgeom, CcxMode::LinearMassScaled])]
    modes: Vec<CcxMode>,
    /// alpha of ccx's explicit alpha-method (Hilber-Hughes-Taylor); 0 is the undamped central
    /// difference scheme, like ours; ccx's own default is -0.05.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    alpha: f64,
    /// The CalculiX executable.
    #[arg(long, default_value = "ccx")]
    ccx: String,
    /// Where the decks and ccx's output go.
    #[arg(long, default_value = "target/calculix_compare")]
    workdir: PathBuf,
    /// The table as CSV.
    #[arg(long, default_value = "target/calculix_compare.csv")]
    csv: PathBuf,
}

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum CcxMode {
    /// Small strains, at ccx's largest increment without mass scaling.
    Linear,
    /// Geometrically nonlinear (*STEP, NLGEOM), likewise.
    Nlgeom,
    /// Small strains at our dt, reached by ccx's selective mass scaling.
    LinearMassScaled,
}

impl CcxMode {
    fn label(self) -> &'static str {
        match self {
            CcxMode::Linear => "linear",
            CcxMode::Nlgeom => "nlgeom",
            CcxMode::LinearMassScaled => "linear-mass-scaled",
        }
    }
}

/// Natural coordinates of the nodes of CalculiX's (Abaqus's) C3D8/C3D8R, in their order.
const C3D8_SIGNS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Output frequency that leaves only the last increment's output.
const FINAL_ONLY: usize = 100_000_000;

/// The FE problem as CalculiX gets it. Node indices are 0-based here, 1-based in the deck.
struct Problem {
    nodes: Vec<Vec3>,
    /// Node indices in C3D8 order.
    elements: Vec<[usize; 8]>,
    /// Node and its fixed dofs.
    fixed: Vec<(usize, [bool; 3])>,
    /// Node and its share of the patch force (in y).
    loads: Vec<(usize, f64)>,
    /// Lumped mass per dof, kg (0 for fixed dofs).
    mass: Vec<Vec3>,
    /// The node at the probe point.
    tip: usize,
    material: Material,
    /// Patch force at the end of the ramp, N, and the ramp time, s.
    peak: f64,
    rise_time: f64,
    /// Whether our node order is C3D8's already.
    identity_order: bool,
}

/// What the sanity check compares.
#[derive(Clone, Copy)]
struct State {
    /// y-displacement of the tip node, m.
    tip: f64,
    /// y-displacement of the load line (load-share weighted), m.
    load_line: f64,
    /// Kinetic energy, J.
    kinetic: f64,
}

impl Problem {
    fn new(scene: &Scene, model: &Model) -> Problem {
        let x = &model.state.node_x;
        // our order -> C3D8 order, from the element geometry (natural axes = x, y, z)
        let mut identity_order = true;
        let elements = model
            .disc
            .hexes
            .nodes
            .iter()
            .map(|conn| {
                let c = conn.iter().map(|&n| x[n as usize]).sum::<Vec3>() / 8.0;
                std::array::from_fn(|k| {
                    let want = C3D8_SIGNS[k];
                    let a = (0..8)
                        .find(|&a| (0..3).all(|d| (x[conn[a] as usize][d] - c[d]).signum() == want[d]))
                        .expect("every element is an axis-aligned box");
                    assert_eq!(NODE_SIGNS[a], want, "our node order disagrees with NODE_SIGNS");
                    identity_order &= a == k;
                    conn[a] as usize
                })
            })
            .collect();
        let fixed = model
            .disc
            .node_inv_mass
            .iter()
            .enumerate()
            .filter(|(_, w)| w.iter().any(|&v| v == 0.0))
            .map(|(n, w)| (n, [w.x == 0.0, w.y == 0.0, w.z == 0.0]))
            .collect();
        let mass = model.disc.node_inv_mass.iter().map(|w| w.map(|v| if v > 0.0 { 1.0 / v } else { 0.0 })).collect();
        let patch = scene.force_patch.as_ref().expect("the cantilever has a force patch");
        let loads = patch_loads(scene, x, patch.x);
        let total: f64 = loads.iter().map(|l| l.1).sum();
        assert!((total - 1.0).abs() < 1e-9, "patch shares sum to {total}");
        // the node nearest to the probe point (the point itself at even cell counts)
        let probe = Vec3::from(scene.probe);
        let dist = |n: usize| (x[n] - probe).norm();
        let tip = (0..x.len()).min_by(|&a, &b| dist(a).total_cmp(&dist(b))).expect("nodes");
        Problem {
            nodes: x.clone(),
            elements,
            fixed,
            loads,
            mass,
            tip,
            material: scene.plies[0].material,
            peak: patch.peak,
            rise_time: patch.rise_time,
            identity_order,
        }
    }

    /// The compared quantities of nodal displacements `u` and velocities `v`.
    fn state(&self, u: &[Vec3], v: &[Vec3]) -> State {
        let kinetic = v.iter().zip(&self.mass).map(|(v, m)| 0.5 * m.dot(&v.component_mul(v))).sum();
        State { tip: u[self.tip].y, load_line: self.loads.iter().map(|&(n, share)| share * u[n].y).sum(), kinetic }
    }

    /// The deck for `n` explicit increments of `inc` (s), allowing at most `max_inc` increments;
    /// `t_min` is the minimum increment, which triggers ccx's mass scaling where its own estimate
    /// is below.
    fn deck(&self, mode: CcxMode, n: usize, max_inc: usize, inc: f64, t_min: f64, alpha: f64) -> String {
        let mut s = String::new();
        let m = &self.material;
        let _ = writeln!(s, "** examples/calculix_compare.rs: FE-only cantilever, {n} explicit increments");
        let _ = writeln!(s, "*HEADING\nlaminated_glass cantilever, C3D8R, {}", mode.label());
        s.push_str("*NODE, NSET=NALL\n");
        for (i, p) in self.nodes.iter().enumerate() {
            let _ = writeln!(s, "{}, {}, {}, {}", i + 1, num(p.x), num(p.y), num(p.z));
        }
        s.push_str("*ELEMENT, TYPE=C3D8R, ELSET=EALL\n");
        for (e, c) in self.elements.iter().enumerate() {
            let _ = write!(s, "{}", e + 1);
            for node in c {
                let _ = write!(s, ", {}", node + 1);
            }
            s.push('\n');
        }
        s.push_str("*BOUNDARY\n");
        for &(node, f) in &self.fixed {
            if f == [true; 3] {
                let _ = writeln!(s, "{}, 1, 3", node + 1);
            } else {
                for d in (1..=3).filter(|&d| f[d - 1]) {
                    let _ = writeln!(s, "{}, {d}, {d}", node + 1);
                }
            }
        }
        let _ = writeln!(s, "*MATERIAL, NAME=GLASS\n*ELASTIC\n{}, {}", num(m.youngs_modulus), num(m.poissons_ratio));
        let _ = writeln!(s, "*DENSITY\n{}", num(m.density));
        s.push_str("*SOLID SECTION, ELSET=EALL, MATERIAL=GLASS\n");
        let _ = writeln!(s, "*AMPLITUDE, NAME=RAMP\n0., 0., {}, 1.", num(self.rise_time));
        // ccx stops with an error if it needs more than max_inc increments
        let nlgeom = if mode == CcxMode::Nlgeom { ", NLGEOM" } else { "" };
        let _ = writeln!(s, "*STEP, INC={max_inc}{nlgeom}");
        // initial increment, step time, minimum and maximum increment
        let _ = writeln!(
            s,
            "*DYNAMIC, DIRECT, EXPLICIT, ALPHA={alpha}\n{}, {}, {}, {}",
            num(inc),
            num(n as f64 * inc),
            num(t_min),
            num(inc)
        );
        s.push_str("*CLOAD, AMPLITUDE=RAMP\n");
        for &(node, share) in &self.loads {
            let _ = writeln!(s, "{}, 2, {}", node + 1, num(self.peak * share));
        }
        // element output (even ELKE) makes ccx compute energies at every increment: nodal only
        let _ = writeln!(s, "*NODE PRINT, NSET=NALL, FREQUENCY={FINAL_ONLY}\nU, V");
        s.push_str("*END STEP\n");
        s
    }
}

/// A number as ccx reads it (its fields are at most 20 characters).
fn num(v: f64) -> String {
    format!("{v:.12e}")
}

/// The nodes of the scene's force patch and their shares of its force, as the mesh builder
/// distributes them: the load line at x across the top surface, split linearly between the two
/// node columns around x and uniformly over the width (half shares at the two side faces).
fn patch_loads(scene: &Scene, x: &[Vec3], line_x: f64) -> Vec<(usize, f64)> {
    let h = scene.cell_size();
    let top = x.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let nx = (scene.length / h).round() as i64;
    let nz = (scene.width / h).round() as i64;
    let s = line_x / h;
    let i0 = (s.floor() as i64).min(nx - 1);
    let t = s - i0 as f64;
    let mut loads = vec![];
    for (n, p) in x.iter().enumerate() {
        if (p.y - top).abs() > 1e-6 * h {
            continue;
        }
        let (i, k) = ((p.x / h).round() as i64, (p.z / h).round() as i64);
        let wx = if i == i0 {
            1.0 - t
        } else if i == i0 + 1 {
            t
        } else {
            0.0
        };
        let wz = (if k > 0 { 0.5 } else { 0.0 } + if k < nz { 0.5 } else { 0.0 }) * h / scene.width;
        if wx * wz > 0.0 {
            loads.push((n, wx * wz));
        }
    }
    loads
}

/// CPU and wall time, s.
#[derive(Clone, Copy)]
struct Times {
    cpu: f64,
    wall: f64,
}

impl Times {
    fn min(self, o: Times) -> Times {
        Times { cpu: self.cpu.min(o.cpu), wall: self.wall.min(o.wall) }
    }

    /// CPU time where it could be read, else wall time.
    fn best(self) -> f64 {
        if self.cpu.is_finite() {
            self.cpu
        } else {
            self.wall
        }
    }
}

/// CPU time of this thread, s (NaN where /proc has no schedstat).
fn thread_cpu() -> f64 {
    fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse::<f64>().ok()))
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// Times `f`.
fn timed(f: impl FnOnce()) -> Times {
    let (c, t) = (thread_cpu(), Instant::now());
    f();
    Times { cpu: thread_cpu() - c, wall: t.elapsed().as_secs_f64() }
}

/// What one ccx run gave.
struct CcxRun {
    /// The fastest repeat (CPU = user + system).
    times: Times,
    /// System CPU time of that repeat, s.
    sys: f64,
    /// ccx's Courant estimate and the increment it selected, s (from its log).
    courant: f64,
    selected: f64,
    /// Whether ccx mass-scaled.
    mass_scaled: bool,
    /// Time of the final output, s.
    final_time: f64,
    /// ccx's lines about cpus, increments, mass scaling and warnings.
    notes: Vec<String>,
    state: State,
}

fn run_ccx(args: &Args, problem: &Problem, job: &str, deck: &str) -> CcxRun {
    let dir = &args.workdir;
    let file = |ext: &str| dir.join(format!("{job}.{ext}"));
    fs::write(file("inp"), deck).expect("write deck");
    let mut times = Times { cpu: f64::INFINITY, wall: f64::INFINITY };
    let mut sys = f64::NAN;
    for _ in 0..args.repeat {
        for ext in ["sta", "dat", "frd", "cvg", "12d", "log"] {
            let _ = fs::remove_file(file(ext));
        }
        // bash's `times` gives the CPU time of ccx (its children)
        let t = Instant::now();
        let out = Command::new("bash")
            .arg("-c")
            .arg(r#""$0" -i "$1" > "$1.log" 2>&1; s=$?; times; exit $s"#)
            .arg(&args.ccx)
            .arg(job)
            .current_dir(dir)
            .env("OMP_NUM_THREADS", "1")
            .env("CCX_NPROC_RESULTS", "1")
            .env("CCX_NPROC_STIFFNESS", "1")
            .env("CCX_NPROC_EQUATION_SOLVER", "1")
            .env("NUMBER_OF_CPUS", "1")
            .stdin(Stdio::null())
            .output()
            .unwrap_or_else(|e| panic!("cannot run bash: {e}"));
        let wall = t.elapsed().as_secs_f64();
        let log = fs::read_to_string(file("log")).unwrap_or_default();
        // ccx exits 0 after some fatal errors; "max. # of increments" means it needed more than n
        assert!(
            out.status.success() && !log.contains("*ERROR"),
            "ccx failed on {job} ({}); see {}",
            out.status,
            file("log").display()
        );
        let children = String::from_utf8_lossy(&out.stdout).lines().nth(1).map(String::from).unwrap_or_default();
        let user_sys: Vec<f64> = children.split_whitespace().map(bash_seconds).collect();
        let cpu = user_sys.iter().sum::<f64>();
        if sys.is_nan() || cpu < times.cpu {
            sys = user_sys.get(1).copied().unwrap_or(f64::NAN);
        }
        times = times.min(Times { cpu, wall });
    }
    let log = fs::read_to_string(file("log")).unwrap_or_default();
    let value_after = |key: &str| {
        log.lines().find_map(|l| l.split_once(key)).and_then(|(_, v)| v.trim().parse::<f64>().ok()).unwrap_or(f64::NAN)
    };
    let notes = log
        .lines()
        .map(str::trim)
        .filter(|l| {
            let l = l.to_lowercase();
            ["cpu", "mass scaling", "warning", "scaling factor", "time increment", "beta", "were scaled"]
                .iter()
                .any(|k| l.contains(k))
        })
        .map(String::from)
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let dat = fs::read_to_string(file("dat")).unwrap_or_else(|e| panic!("{}: {e}", file("dat").display()));
    let (final_time, u, v) = read_dat(&dat, problem.nodes.len());
    CcxRun {
        times,
        sys,
        courant: value_after("stable time increment:"),
        selected: value_after("SELECTED time increment:"),
        mass_scaled: log.contains("Selective Mass Scaling is active"),
        final_time,
        notes,
        state: problem.state(&u, &v),
    }
}

/// Seconds of a bash `times` field such as `1m2.345s` (NaN if it is not one).
fn bash_seconds(field: &str) -> f64 {
    let parse = || -> Option<f64> {
        let (m, s) = field.strip_suffix('s')?.split_once('m')?;
        Some(m.parse::<f64>().ok()? * 60.0 + s.parse::<f64>().ok()?)
    };
    parse().unwrap_or(f64::NAN)
}

/// The time and the nodal displacements and velocities (0-based) of the last output of a .dat
/// file: blocks `displacements (vx,vy,vz) for set NALL and time t` / `velocities ...`, then lines
/// `node x y z`.
fn read_dat(text: &str, nodes: usize) -> (f64, Vec<Vec3>, Vec<Vec3>) {
    let mut fields = [vec![Vec3::repeat(f64::NAN); nodes], vec![Vec3::repeat(f64::NAN); nodes]];
    let mut time = f64::NAN;
    // which of `fields` the lines go to
    let mut target = None;
    for line in text.lines() {
        if line.contains(" for set ") {
            time = line.rsplit("time").next().and_then(|t| t.trim().parse().ok()).unwrap_or(f64::NAN);
            target = ["displacements", "velocities"].iter().position(|k| line.contains(k));
            continue;
        }
        let f: Vec<f64> = line.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        if let (Some(t), [node, x, y, z]) = (target, f.as_slice()) {
            let node = *node as usize;
            if (1..=nodes).contains(&node) {
                fields[t][node - 1] = Vec3::new(*x, *y, *z);
            }
        }
    }
    let [u, v] = fields;
    (time, u, v)
}

/// Threads of this process (from /proc).
fn process_threads() -> String {
    fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find_map(|l| l.strip_prefix("Threads:").map(|v| v.trim().to_string())))
        .unwrap_or_else(|| "?".into())
}

/// Our cost per element, ns: a whole step, and the FE kernel alone; and the threads of the
/// process while the model lives.
fn time_ours(scene: &Scene, n1: usize, extra: usize, repeat: usize) -> (Times, Times, String) {
    let mut model = Model::new(scene).expect("cantilever model");
    let elements = model.disc.hexes.len() as f64;
    for _ in 0..n1 {
        model.step();
    }
    let inf = Times { cpu: f64::INFINITY, wall: f64::INFINITY };
    let (mut step, mut kernel) = (inf, inf);
    // cheap next to ccx: at least three tries
    for _ in 0..repeat.max(3) {
        step = step.min(timed(|| {
            for _ in 0..extra {
                model.step();
            }
        }));
        kernel = kernel.min(timed(|| {
            for _ in 0..extra {
                std::hint::black_box(model.disc.hexes.accumulate::<false>(&model.state.node_x, &mut model.work.node_f));
            }
        }));
    }
    let per =
        |t: Times| Times { cpu: t.cpu / extra as f64 / elements * 1e9, wall: t.wall / extra as f64 / elements * 1e9 };
    (per(step), per(kernel), process_threads())
}

/// Our state after `n` steps of `dt`.
fn ours_state(scene: &Scene, problem: &Problem, dt: f64, n: usize) -> State {
    let mut model = Model::new(scene).expect("cantilever model");
    model.dt = dt;
    let x_ref = model.state.node_x.clone();
    for _ in 1..n {
        model.step();
    }
    let before = model.state.node_x.clone();
    model.step();
    let u: Vec<Vec3> = model.state.node_x.iter().zip(&x_ref).map(|(x, x0)| x - x0).collect();
    model.step();
    // v_n = (x_n+1 - x_n-1) / 2 dt
    let v: Vec<Vec3> = model.state.node_x.iter().zip(&before).map(|(x1, x0)| (x1 - x0) / (2.0 * dt)).collect();
    problem.state(&u, &v)
}

fn ccx_version(ccx: &str) -> String {
    let out = Command::new(ccx).arg("-v").output().map(|o| String::from_utf8_lossy(&o.stdout).into_owned());
    out.ok()
        .and_then(|s| s.lines().map(str::trim).find(|l| !l.is_empty()).map(|l| l.replace("This is Version", "ccx")))
        .unwrap_or_else(|| "ccx (version unknown)".into())
}

/// One ccx variant: its increment, the two runs, the cost per element-increment (CPU and wall,
/// ns) and our state at its increment.
struct Row {
    mode: CcxMode,
    inc: f64,
    runs: [CcxRun; 2],
    ns: Times,
    /// Of `ns.cpu`, the system time (ccx's page faults), ns.
    sys_ns: f64,
    ours: State,
}

fn main() {
    let args = Args::parse();
    assert!(args.steps >= 1 && args.extra >= 1 && args.repeat >= 1, "need --steps, --extra, --repeat >= 1");
    let mut scene = Scene::cantilever(0.0);
    scene.de_radius = args.de_radius;
    let model = Model::new(&scene).expect("cantilever model");
    let problem = Problem::new(&scene, &model);
    let (elements, nodes, dt) = (model.disc.hexes.len(), model.state.node_x.len(), model.dt);
    drop(model);
    let (n1, n2) = (args.steps, args.steps + args.extra);
    let m = problem.material;
    let (c, h) = (m.wave_speed(), scene.cell_size());
    let tip = problem.nodes[problem.tip] * 1e3;
    println!(
        "mesh: {elements} hexahedra, {nodes} nodes ({} clamped, {} loaded), cubes of {:.3} mm, node order {}",
        problem.fixed.len(),
        problem.loads.len(),
        h * 1e3,
        if problem.identity_order { "identical to C3D8's" } else { "permuted to C3D8's" }
    );
    println!(
        "glass: E = {:e} Pa, nu = {}, rho = {} kg/m^3, c = {c:.1} m/s; our dt = {dt:.6e} s = {:.3} h/c",
        m.youngs_modulus,
        m.poissons_ratio,
        m.density,
        dt * c / h
    );
    println!("tip node {} at ({:.2}, {:.2}, {:.2}) mm; N1 = {n1}, N2 = {n2}", problem.tip + 1, tip.x, tip.y, tip.z);
    let version = ccx_version(&args.ccx);
    println!("CalculiX: {version} ({})", args.ccx);
    fs::create_dir_all(&args.workdir).expect("workdir");

    let (step_ns, kernel_ns, threads) = time_ours(&scene, n1, args.extra, args.repeat);
    println!(
        "ours: step {:.1} ns per element (wall {:.1}), FE kernel {:.1} ns per element (wall {:.1}); {threads} thread(s)",
        step_ns.cpu, step_ns.wall, kernel_ns.cpu, kernel_ns.wall
    );
    if threads != "1" {
        println!("    WARNING: the process has {threads} threads; our timings are of the calling thread only");
    }

    // ccx's largest increment without mass scaling, from a two-increment probe
    let mut free_inc = None;
    let mut rows: Vec<Row> = vec![];
    for &mode in &args.modes {
        let (inc, t_min) = if mode == CcxMode::LinearMassScaled {
            (dt, dt)
        } else {
            let inc = *free_inc.get_or_insert_with(|| {
                let deck = problem.deck(CcxMode::Linear, 2, 100, dt, 1e-6 * dt, args.alpha);
                let probe = run_ccx(&args, &problem, "probe", &deck);
                println!(
                    "ccx probe: Courant estimate {:.6e} s = {:.3} h/c = {:.4} x our dt; selected {:.6e} s",
                    probe.courant,
                    probe.courant * c / h,
                    probe.courant / dt,
                    probe.selected
                );
                // just below the estimate, so that ccx takes exactly this (the maximum) increment
                dt.min(probe.courant * (1.0 - 1e-5))
            });
            (inc, 1e-6 * inc)
        };
        let runs = [n1, n2].map(|n| {
            let job = format!("cantilever_{}_{n}", mode.label());
            let run = run_ccx(&args, &problem, &job, &problem.deck(mode, n, n, inc, t_min, args.alpha));
            println!(
                "ccx {job}: {:.2} s CPU ({:.2} s system), {:.2} s wall; selected increment {:.6e} s, \
                 {}mass-scaled, final output at {:.6e} s = {:.4} increments",
                run.times.cpu,
                run.sys,
                run.times.wall,
                run.selected,
                if run.mass_scaled { "" } else { "not " },
                run.final_time,
                run.final_time / inc
            );
            let ok = (run.selected / inc - 1.0).abs() < 1e-5 && (run.final_time / (n as f64 * inc) - 1.0).abs() < 1e-5;
            if !ok {
                println!("    WARNING: ccx did not run {n} increments of {inc:.6e} s");
            }
            if n == n1 {
                for note in &run.notes {
                    println!("    ccx: {note}");
                }
            }
            run
        });
        let per = |t1: f64, t2: f64| (t2 - t1) / args.extra as f64 / elements as f64 * 1e9;
        let ns =
            Times { cpu: per(runs[0].times.cpu, runs[1].times.cpu), wall: per(runs[0].times.wall, runs[1].times.wall) };
        let sys_ns = per(runs[0].sys, runs[1].sys);
        let ours =
            rows.iter().find(|r| r.inc == inc).map(|r| r.ours).unwrap_or_else(|| ours_state(&scene, &problem, inc, n2));
        rows.push(Row { mode, inc, runs, ns, sys_ns, ours });
    }

    let (step, kernel) = (step_ns.best(), kernel_ns.best());
    let mut md = String::new();
    let _ = writeln!(
        md,
        "\nCPU time per element-step, one thread: {version} (C3D8R: one point, Flanagan-Belytschko hourglass \
         stiffness with ccx's fixed coefficient; explicit alpha-method, alpha = {}) against ours (one point + the \
         incompatible-mode hourglass stiffness, central differences); ccx from runs of {n1} and {n2} increments:\n",
        args.alpha
    );
    md.push_str(
        "| mesh (elements, nodes) | ccx variant | ccx increment (s) | ccx ns/element-step (system) | ours step ns/element-step \
         | ours FE kernel ns/element-step | ccx / ours step | ccx / ours FE kernel | ccx / ours step, same simulated time |\n",
    );
    md.push_str("|---|---|---|---|---|---|---|---|---|\n");
    for r in &rows {
        let ns = r.ns.best();
        let _ = writeln!(
            md,
            "| {elements}, {nodes} | {} | {:.4e} ({:.3} x our {dt:.4e}) | {ns:.1} ({:.0}) | {step:.1} | {kernel:.1} | {:.1} | {:.1} | {:.1} |",
            r.mode.label(),
            r.inc,
            r.inc / dt,
            r.sys_ns,
            ns / step,
            ns / kernel,
            ns / step * dt / r.inc
        );
    }
    let _ = writeln!(md, "\nSame problem? After N2 = {n2} increments, ours at ccx's increment:\n");
    md.push_str(
        "| run | increment (s) | time (s) | tip u_y (m) | load-line u_y (m) | kinetic energy (J) | tip ccx/ours \
         | load line ccx/ours | KE ccx/ours |\n",
    );
    md.push_str("|---|---|---|---|---|---|---|---|---|\n");
    for (i, r) in rows.iter().enumerate() {
        let (b, o) = (&r.runs[1].state, &r.ours);
        if !rows[..i].iter().any(|q| q.inc == r.inc) {
            let t = n2 as f64 * r.inc;
            let _ = writeln!(
                md,
                "| ours | {:.4e} | {t:.4e} | {:.4e} | {:.4e} | {:.4e} | | | |",
                r.inc, o.tip, o.load_line, o.kinetic
            );
        }
        let _ = writeln!(
            md,
            "| ccx {} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.3} | {:.3} | {:.3} |",
            r.mode.label(),
            r.inc,
            r.runs[1].final_time,
            b.tip,
            b.load_line,
            b.kinetic,
            b.tip / o.tip,
            b.load_line / o.load_line,
            b.kinetic / o.kinetic
        );
    }
    print!("{md}");

    if let Some(parent) = args.csv.parent() {
        fs::create_dir_all(parent).expect("csv directory");
    }
    let mut csv = BufWriter::new(File::create(&args.csv).expect("csv file"));
    let _ = writeln!(
        csv,
        "elements,nodes,ours_dt_s,ccx_version,ccx_variant,alpha,ccx_increment_s,mass_scaled,n1,n2,\
         ccx_cpu_n1_s,ccx_cpu_n2_s,ccx_sys_n1_s,ccx_sys_n2_s,ccx_wall_n1_s,ccx_wall_n2_s,ccx_ns_per_element_step,\
         ccx_sys_ns_per_element_step,ccx_wall_ns_per_element_step,\
         ours_step_ns_per_element_step,ours_step_wall_ns,ours_fe_kernel_ns_per_element_step,ours_fe_kernel_wall_ns,\
         ratio_ccx_ours_step,ratio_ccx_ours_fe_kernel,ratio_ccx_ours_step_same_simulated_time,\
         ours_tip_uy_m,ccx_tip_uy_m,ours_load_line_uy_m,ccx_load_line_uy_m,ours_kinetic_j,ccx_kinetic_j"
    );
    for r in &rows {
        let (a, b) = (&r.runs[0], &r.runs[1]);
        let ns = r.ns.best();
        let _ = writeln!(
            csv,
            "{elements},{nodes},{dt:e},{version},{},{},{:e},{},{n1},{n2},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:e},{:e},{:e},{:e},{:e},{:e}",
            r.mode.label(),
            args.alpha,
            r.inc,
            b.mass_scaled,
            a.times.cpu,
            b.times.cpu,
            a.sys,
            b.sys,
            a.times.wall,
            b.times.wall,
            ns,
            r.sys_ns,
            r.ns.wall,
            step,
            step_ns.wall,
            kernel,
            kernel_ns.wall,
            ns / step,
            ns / kernel,
            ns / step * dt / r.inc,
            r.ours.tip,
            b.state.tip,
            r.ours.load_line,
            b.state.load_line,
            r.ours.kinetic,
            b.state.kinetic
        );
    }
    csv.flush().expect("csv");
    println!("\nCSV: {}; decks and ccx output: {}", args.csv.display(), args.workdir.display());
}
