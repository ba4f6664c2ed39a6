//! How much the lattice and the FE mesh prefer their axes for cracks (issue 27 item 5): the
//! shrunk windshield (`tests/common/src/plates.rs`: 60 x 48 mm, the preset's plies, mesh rules,
//! beads and headform speed, a sphere of R = 10 mm) run with the deterministic strength and with
//! the Weibull strengths of `windshield_headform` over many seeds; for every broken DE bond and
//! cracked FE face in an annulus around the impact point (`--bond-annulus`, `--face-annulus`),
//! the polar angle theta of its place
//! around the impact point (the direction the crack has run in), weighted by its crack area.
//!
//! The lattice and the mesh are square: an isotropic glass would give every direction alike, a
//! preference for the axes puts weight at theta = 0, 90, 180, 270 deg, one for the diagonals at
//! 45 deg off them. Folded by the square's symmetry into [0, 45] deg (0: an axis, 45: a
//! diagonal), the histogram of an isotropic pattern is flat, and the fourfold anisotropy
//! a4 = sum w cos(4 theta) / sum w is 0 (+1 all on the axes, -1 all on the diagonals). Each
//! seed's a4 and their mean with its standard error are printed, for the broken bonds and the
//! cracked faces apart.
//!
//!   cargo run --release --example crack_directions -- --seeds 24 --duration 150e-6
//!
//! (docs/glass-strength.md has the figures.)

use clap::Parser;
use laminated_glass::de::BondState;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use lg_testkit as common;

#[derive(Parser)]
struct Args {
    /// Seeds of the Weibull runs (0..seeds).
    #[arg(long, default_value_t = 24)]
    seeds: u64,
    /// Simulated time of each run, s.
    #[arg(long, default_value_t = 150e-6)]
    duration: f64,
    /// The annulus around the impact point whose broken bonds count, m: from beyond the crushed
    /// contact spot to inside the DE zone's inscribed circle (its square would weigh the
    /// diagonals: a filled square has a4 = 3 - pi = -0.14).
    #[arg(long, num_args = 2, value_delimiter = ',', default_values_t = [2e-3, 9e-3])]
    bond_annulus: Vec<f64>,
    /// The annulus whose cracked FE faces count, m: beyond the DE zone's corners, inside the
    /// plate's inscribed circle.
    #[arg(long, num_args = 2, value_delimiter = ',', default_values_t = [15e-3, 22e-3])]
    face_annulus: Vec<f64>,
    /// Threads per run.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Instead of the preset's laws: both faces one two-parameter law of this median at a
    /// bond's area (2r)^2, Pa, without growth (the deterministic run's strength: the scatter's
    /// effect alone).
    #[arg(long)]
    median: Option<f64>,
    /// The modulus of the `--median` law.
    #[arg(long, default_value_t = 7.0)]
    modulus: f64,
}

/// Histogram bins over the folded angle [0, 45] deg.
const BINS: usize = 9;

/// The folded angles and weights of one run's cracks: (bonds, faces).
#[derive(Default)]
struct Pattern {
    bonds: Vec<(f64, f64)>,
    faces: Vec<(f64, f64)>,
}

/// theta in [0, 360) deg folded into [0, 45] by the square's symmetry.
fn fold(theta: f64) -> f64 {
    let t = theta.rem_euclid(90.0);
    if t > 45.0 {
        90.0 - t
    } else {
        t
    }
}

fn run(s: &Scene, args: &Args) -> Pattern {
    let mut m = Model::new(s).unwrap();
    m.set_threads(args.threads).unwrap();
    while m.state.time < args.duration {
        m.step();
    }
    let (xc, zc) = s.impact_point().unwrap();
    let mut p = Pattern::default();
    let angle = |x: f64, z: f64| ((z - zc).atan2(x - xc).to_degrees(), (x - xc).hypot(z - zc));
    let fr = m.state.fracture.as_ref().unwrap();
    let b = &m.disc.bonds;
    for k in 0..b.len() {
        if fr.state[k] == BondState::Broken {
            let mid = m.disc.de_x0[b.i[k] as usize] + b.half[k];
            let (theta, r) = angle(mid.x, mid.z);
            if r >= args.bond_annulus[0] && r <= args.bond_annulus[1] {
                p.bonds.push((fold(theta), fr.area(k)));
            }
        }
    }
    let (fc, topo) = (m.state.face_cracks.as_ref().unwrap(), m.disc.faces.as_ref().unwrap());
    for &f in fc.order.iter().filter(|&&f| !topo.faces[f as usize].is_interface()) {
        let face = &topo.faces[f as usize];
        let (theta, r) = angle(face.centre.x, face.centre.z);
        if r >= args.face_annulus[0] && r <= args.face_annulus[1] {
            p.faces.push((fold(theta), face.area));
        }
    }
    p
}

/// a4 = sum w cos(4 theta) / sum w of folded angles (deg), and the weight.
fn a4(items: &[(f64, f64)]) -> (f64, f64) {
    let w: f64 = items.iter().map(|i| i.1).sum();
    let c: f64 = items.iter().map(|&(t, wi)| wi * (4.0 * t.to_radians()).cos()).sum();
    (if w > 0.0 { c / w } else { f64::NAN }, w)
}

fn histogram(items: &[(f64, f64)]) -> [f64; BINS] {
    let mut h = [0.0; BINS];
    let w: f64 = items.iter().map(|i| i.1).sum();
    for &(t, wi) in items {
        h[((t / 45.0 * BINS as f64) as usize).min(BINS - 1)] += wi / w;
    }
    h
}

fn row(label: &str, h: &[f64; BINS]) {
    let cells: Vec<String> = h.iter().map(|v| format!("{:5.3}", v)).collect();
    println!("| {label} | {} |", cells.join(" | "));
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, (var / n).sqrt())
}

fn main() {
    let args = Args::parse();
    let mut base = common::plates::shrunk_windshield();
    let mut det = base.clone();
    det.fracture.surface_strength = None;
    if let Some(median) = args.median {
        // sigma_0 (A_0 / A)^(1/m) (ln 2)^(1/m) = median at A = (2r)^2
        let r = base.lattice_radius();
        let ss = base.fracture.surface_strength.as_mut().unwrap();
        let a0 = ss.air.reference_area;
        let m = args.modulus;
        let scale = median / ((a0 / (4.0 * r * r)).powf(1.0 / m) * 2f64.ln().powf(1.0 / m));
        let law = laminated_glass::material::WeibullLaw { scale, modulus: m, threshold: 0.0, reference_area: a0 };
        (ss.air, ss.tin, ss.crack_growth) = (law, law, None);
        det.fracture.tensile_strength = median;
        println!("both faces: scale {:.1} MPa, modulus {m}, median {:.1} MPa at (2r)^2", scale * 1e-6, median * 1e-6);
    }
    let d = run(&det, &args);
    let (da4b, dwb) = a4(&d.bonds);
    let (da4f, dwf) = a4(&d.faces);
    println!(
        "deterministic (sigma_c = {:.0} MPa): {} broken bonds ({:.1} mm^2), {} faces ({:.1} mm^2); a4 bonds {da4b:+.3}, faces {da4f:+.3}",
        det.fracture.tensile_strength * 1e-6,
        d.bonds.len(),
        dwb * 1e6 / 2.2,
        d.faces.len(),
        dwf * 1e6
    );
    let (mut pooled_b, mut pooled_f, mut a4b, mut a4f) = (vec![], vec![], vec![], vec![]);
    for seed in 0..args.seeds {
        let mut s = base.clone();
        s.fracture.seed = seed;
        let p = run(&s, &args);
        let ((ab, wb), (af, wf)) = (a4(&p.bonds), a4(&p.faces));
        println!(
            "seed {seed:2}: {:4} broken bonds ({:.1} mm^2) a4 {ab:+.3}; {:4} faces ({:.1} mm^2) a4 {af:+.3}",
            p.bonds.len(),
            wb * 1e6 / 2.2,
            p.faces.len(),
            wf * 1e6
        );
        if ab.is_finite() {
            a4b.push(ab);
        }
        if af.is_finite() {
            a4f.push(af);
        }
        pooled_b.extend(p.bonds);
        pooled_f.extend(p.faces);
    }
    let ((mb, sb), (mf, sf)) = (mean_se(&a4b), mean_se(&a4f));
    println!(
        "weibull, {} seeds: a4 bonds {mb:+.3} +- {sb:.3} (pooled {:+.3}), faces {mf:+.3} +- {sf:.3} (pooled {:+.3})",
        args.seeds,
        a4(&pooled_b).0,
        a4(&pooled_f).0
    );
    let edges: Vec<String> = (0..BINS).map(|k| format!("{}-{}", k * 45 / BINS, (k + 1) * 45 / BINS)).collect();
    println!("\n| share of crack area, folded angle (deg) | {} |", edges.join(" | "));
    println!("|---|{}|", vec!["---"; BINS].join("|"));
    row("DE bonds, deterministic", &histogram(&d.bonds));
    row(&format!("DE bonds, Weibull ({} seeds)", args.seeds), &histogram(&pooled_b));
    row("FE faces, deterministic", &histogram(&d.faces));
    row(&format!("FE faces, Weibull ({} seeds)", args.seeds), &histogram(&pooled_f));
    row("isotropic", &[1.0 / BINS as f64; BINS]);
}
