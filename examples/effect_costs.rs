//! What each effect costs: wall time per simulated millisecond of the three-point-bending and
//! laminated scenes (section 4.2, 4.3) with the effects switched one at a time, in one run on
//! one machine (ratios are what to read; the machine is shared). Every variant is the preset
//! with one scene field changed, run through `Model::advance` in 10 us communication steps like
//! an FMU importer; "stress output" reads the probe stress (Eq. 9) at every communication point,
//! "VTK" writes a field-output frame at every one.
//!
//!   cargo run --release --example effect_costs -- --duration 150e-6 --markdown costs.md
//!
//! Columns: DE and FE counts, the internal step, wall time per simulated ms, the ratio to the
//! scene's first row, where the step time goes (FE / bonds / links / contact / integration, %),
//! and the run's crack onset and peak contact force, to see what a cheaper variant gives up.

use clap::Parser;
use laminated_glass::scene::{DeZone, ImpactorShape, Ply, Scene, SupportMode};
use laminated_glass::solver::{Inputs, Model};
use std::fmt::Write;
use std::time::Instant;

#[derive(Parser)]
struct Args {
    /// Simulated time per variant, s (onset of cracking is at ~60-90 us in both scenes).
    #[arg(long, default_value_t = 150e-6)]
    duration: f64,
    /// DE radius r, m.
    #[arg(long, default_value_t = 0.5e-3)]
    radius: f64,
    /// Run only the variants whose label contains this.
    #[arg(long)]
    only: Option<String>,
    /// Also write the table as Markdown to this file.
    #[arg(long)]
    markdown: Option<String>,
}

/// A variant: a label, the scene change and the output options.
struct Variant {
    label: &'static str,
    change: fn(&mut Scene),
    stress_output: bool,
    vtk: bool,
}

const fn v(label: &'static str, change: fn(&mut Scene)) -> Variant {
    Variant { label, change, stress_output: false, vtk: false }
}

fn elastic(s: &mut Scene) {
    s.fracture.enabled = false;
}

fn variants() -> Vec<(&'static str, Vec<Variant>)> {
    vec![
        (
            "three_point_bending_fracture",
            vec![
                v("FE only, elastic", |s| {
                    s.de_zone = DeZone::None;
                    elastic(s);
                }),
                v("combined (preset zone 70-130 mm), elastic", elastic),
                v("combined, fracture", |_| {}),
                v("DE only, elastic", |s| {
                    s.de_zone = DeZone::Whole;
                    elastic(s);
                }),
                v("DE only, fracture", |s| s.de_zone = DeZone::Whole),
                v("auto zone, fracture", |s| s.de_zone = DeZone::Auto),
                v("auto zone, gamma 0.1/mm, fracture", |s| {
                    s.de_zone = DeZone::Auto;
                    s.penalty_scale = 0.1;
                }),
                Variant { stress_output: true, ..v("combined, fracture + stress output", |_| {}) },
                Variant { vtk: true, ..v("combined, fracture + VTK every 10 us", |_| {}) },
                v("combined, fracture, supports fixed", |s| s.support_mode = SupportMode::Fixed),
                v("combined, fracture, sphere impactor R = 82.5 mm", |s| {
                    s.impactor.as_mut().unwrap().shape = ImpactorShape::Sphere { radius: 0.0825 }
                }),
            ],
        ),
        (
            "laminated_beam",
            vec![
                v("FE only, elastic", |s| {
                    s.de_zone = DeZone::None;
                    elastic(s);
                }),
                v("combined (preset zone 50-150 mm), elastic", elastic),
                v("combined, fracture", |_| {}),
                v("DE only, fracture", |s| s.de_zone = DeZone::Whole),
                v("auto zone, fracture", |s| s.de_zone = DeZone::Auto),
                v("auto zone, gamma 0.1/mm, fracture", |s| {
                    s.de_zone = DeZone::Auto;
                    s.penalty_scale = 0.1;
                }),
                v("combined, fracture, no interlayer (monolithic 24 mm)", |s| {
                    let glass = s.plies[0].material;
                    s.plies = vec![Ply { thickness: 24e-3, material: glass, glass: true }];
                }),
                v("combined, fracture, supports fixed", |s| s.support_mode = SupportMode::Fixed),
            ],
        ),
    ]
}

struct Row {
    scene: &'static str,
    label: &'static str,
    de: usize,
    fe: usize,
    dt: f64,
    per_ms: f64,
    ratio: f64,
    stages: [f64; 5],
    onset: Option<f64>,
    peak_force: f64,
}

fn run(scene: &Scene, var: &Variant, duration: f64, vtk_dir: &std::path::Path) -> Row {
    let mut m = Model::new(scene).unwrap_or_else(|e| panic!("{}: {e}", var.label));
    let h = 10e-6;
    let n = (duration / h).round() as usize;
    let mut peak_force: f64 = 0.0;
    let mut sink = 0.0;
    let clock = Instant::now();
    for k in 0..n {
        m.advance(h, &Inputs::default()).unwrap();
        peak_force = peak_force.max(m.contact_force());
        if var.stress_output {
            sink += m.probe_stress().map_or(0.0, |s| s[(0, 0)]);
        }
        if var.vtk {
            m.write_vtk(vtk_dir, k, true).unwrap();
        }
    }
    let wall = clock.elapsed().as_secs_f64();
    std::hint::black_box(sink);
    let t = m.timings;
    let total = t.fe + t.bonds + t.links + t.contact + t.integrate;
    let stages = [t.fe, t.bonds, t.links, t.contact, t.integrate].map(|x| 100.0 * x / total);
    Row {
        scene: "",
        label: var.label,
        de: m.counts.de,
        fe: m.counts.glass_fe + m.counts.interlayer_fe + m.counts.support_fe,
        dt: m.dt,
        per_ms: wall / (n as f64 * h / 1e-3),
        ratio: 1.0,
        stages,
        onset: m.fracture.as_ref().and_then(|f| f.first_onset()),
        peak_force,
    }
}

fn main() {
    let args = Args::parse();
    let vtk_dir = std::env::temp_dir().join(format!("lg-effect-costs-{}", std::process::id()));
    let mut rows: Vec<Row> = vec![];
    for (scene_name, vars) in variants() {
        let mut first = None;
        for var in vars.iter().filter(|v| args.only.as_ref().is_none_or(|o| v.label.contains(o.as_str()))) {
            let mut s = Scene::preset(scene_name).unwrap();
            s.de_radius = args.radius;
            (var.change)(&mut s);
            let mut row = run(&s, var, args.duration, &vtk_dir);
            row.scene = scene_name;
            let base = *first.get_or_insert(row.per_ms);
            row.ratio = row.per_ms / base;
            eprintln!("{scene_name}: {}: {:.2} s per simulated ms", row.label, row.per_ms);
            rows.push(row);
        }
    }
    let _ = std::fs::remove_dir_all(&vtk_dir);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| scene | variant | DE | FE | dt (ns) | wall s / sim ms | ratio | FE / bonds / links / contact / integr. % | onset (us) | peak force (N) |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---:|---:|---:|---|---:|---:|");
    for r in &rows {
        let s = r.stages;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.1} | {:.2} | {:.2} | {:.0} / {:.0} / {:.0} / {:.0} / {:.0} | {} | {:.0} |",
            r.scene,
            r.label,
            r.de,
            r.fe,
            r.dt * 1e9,
            r.per_ms,
            r.ratio,
            s[0],
            s[1],
            s[2],
            s[3],
            s[4],
            r.onset.map_or("-".to_string(), |t| format!("{:.1}", t * 1e6)),
            r.peak_force
        );
    }
    println!(
        "wall time per simulated ms, {} us per variant at r = {} mm, 10 us communication steps\n",
        args.duration * 1e6,
        args.radius * 1e3
    );
    print!("{md}");
    if let Some(path) = args.markdown {
        std::fs::write(&path, md).unwrap();
    }
}
