//! What each effect costs: wall time per simulated millisecond of the three-point-bending and
//! laminated scenes (section 4.2, 4.3) with the effects switched one at a time, in one run on
//! one machine (ratios are what to read; the machine is shared). Every variant is the preset
//! with one scene field changed, run through `Model::advance` in 10 us communication steps like
//! an FMU importer; "stress output" reads the probe stress (Eq. 9) at every communication point,
//! "VTK" writes a field-output frame at every one.
//!
//!   cargo run --release --example effect_costs -- --duration 120e-6 --markdown costs.md \
//!       --png examples/figures/effect_costs.png
//!
//! Each variant runs `--repeat` times, round robin, and its fastest run is reported.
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
    #[arg(long, default_value_t = 120e-6)]
    duration: f64,
    /// DE radius r, m.
    #[arg(long, default_value_t = 0.5e-3)]
    radius: f64,
    /// Runs of each variant (round robin); the fastest is reported.
    #[arg(long, default_value_t = 3)]
    repeat: usize,
    /// Run only the variants whose label contains this.
    #[arg(long)]
    only: Option<String>,
    /// Also write the table as Markdown to this file.
    #[arg(long)]
    markdown: Option<String>,
    /// Also draw the table as a bar chart (wall time per simulated ms) to this PNG.
    #[arg(long)]
    png: Option<String>,
    /// TTF font for the PNG text.
    #[arg(long, default_value = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")]
    font: String,
}

/// A variant: a label, the scene change and the output options.
struct Variant {
    label: &'static str,
    change: fn(&mut Scene),
    stress_output: bool,
    vtk: bool,
    /// Replace the penalty scale by the step-neutral one
    /// (`StableStep::step_neutral_penalty_scale`).
    neutral_gamma: bool,
}

const fn v(label: &'static str, change: fn(&mut Scene)) -> Variant {
    Variant { label, change, stress_output: false, vtk: false, neutral_gamma: false }
}

fn elastic(s: &mut Scene) {
    s.fracture.enabled = false;
}

/// The auto zone at the preset's gamma, at 0.1/mm and at the step-neutral gamma.
const AUTO_ZONE: [Variant; 3] = [
    v("auto zone, fracture", |s| s.de_zone = DeZone::Auto),
    v("auto zone, gamma 0.1/mm, fracture", |s| {
        s.de_zone = DeZone::Auto;
        s.penalty_scale = 0.1;
    }),
    Variant { neutral_gamma: true, ..v("auto zone, step-neutral gamma, fracture", |s| s.de_zone = DeZone::Auto) },
];

fn variants() -> Vec<(&'static str, Vec<Variant>)> {
    // the rows before the auto zone's, then those after
    let with_auto = |mut head: Vec<Variant>, tail: Vec<Variant>| {
        head.extend(AUTO_ZONE);
        head.extend(tail);
        head
    };
    vec![
        (
            "three_point_bending_fracture",
            with_auto(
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
                ],
                vec![
                    Variant { stress_output: true, ..v("combined, fracture + stress output", |_| {}) },
                    Variant { vtk: true, ..v("combined, fracture + VTK every 10 us", |_| {}) },
                    v("combined, fracture, supports fixed", |s| s.support_mode = SupportMode::Fixed),
                    v("combined, fracture, sphere impactor R = 82.5 mm", |s| {
                        s.impactor.as_mut().unwrap().shape = ImpactorShape::Sphere { radius: 0.0825 }
                    }),
                ],
            ),
        ),
        (
            "laminated_beam",
            with_auto(
                vec![
                    v("FE only, elastic", |s| {
                        s.de_zone = DeZone::None;
                        elastic(s);
                    }),
                    v("combined (preset zone 50-150 mm), elastic", elastic),
                    v("combined, fracture", |_| {}),
                    v("DE only, fracture", |s| s.de_zone = DeZone::Whole),
                ],
                vec![
                    v("combined, fracture, no interlayer (monolithic 24 mm)", |s| {
                        let glass = s.plies[0].material;
                        s.plies = vec![Ply {
                            thickness: 24e-3,
                            material: glass,
                            glass: true,
                            visco_hyperelastic: None,
                            tin_side: Default::default(),
                        }];
                    }),
                    v("combined, fracture, supports fixed", |s| s.support_mode = SupportMode::Fixed),
                ],
            ),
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
    if var.neutral_gamma {
        let mut s = scene.clone();
        s.penalty_scale = m.stable.step_neutral_penalty_scale(s.penalty_scale);
        eprintln!("{}: step-neutral gamma {:.3}/mm", var.label, s.penalty_scale);
        m = Model::new(&s).unwrap();
    }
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
    let t = m.state.timings;
    let total = t.fe + t.bonds + t.links + t.contact + t.integrate;
    let stages = [t.fe, t.bonds, t.links, t.contact, t.integrate].map(|x| 100.0 * x / total);
    Row {
        scene: "",
        label: var.label,
        de: m.disc.counts.de,
        fe: m.disc.counts.glass_fe + m.disc.counts.interlayer_fe + m.disc.counts.support_fe,
        dt: m.dt,
        per_ms: wall / (n as f64 * h / 1e-3),
        ratio: 1.0,
        stages,
        onset: m.state.fracture.as_ref().and_then(|f| f.first_onset()),
        peak_force,
    }
}

fn main() {
    let args = Args::parse();
    let vtk_dir = std::env::temp_dir().join(format!("lg-effect-costs-{}", std::process::id()));
    let all = variants();
    let chosen: Vec<(&str, &Variant)> = all
        .iter()
        .flat_map(|(scene, vars)| vars.iter().map(move |v| (*scene, v)))
        .filter(|(_, v)| args.only.as_ref().is_none_or(|o| v.label.contains(o.as_str())))
        .collect();
    // round robin over the variants, keeping each one's fastest run: a slow phase of the shared
    // machine then hits every variant alike, and the minimum drops it
    let mut rows: Vec<Option<Row>> = chosen.iter().map(|_| None).collect();
    for pass in 0..args.repeat {
        for ((scene_name, var), best) in chosen.iter().zip(rows.iter_mut()) {
            let mut s = Scene::preset(scene_name).unwrap();
            s.de_radius = args.radius;
            (var.change)(&mut s);
            let mut row = run(&s, var, args.duration, &vtk_dir);
            row.scene = scene_name;
            eprintln!("pass {pass}, {scene_name}: {}: {:.2} s per simulated ms", row.label, row.per_ms);
            if best.as_ref().is_none_or(|b| row.per_ms < b.per_ms) {
                *best = Some(row);
            }
        }
    }
    let mut rows: Vec<Row> = rows.into_iter().map(|r| r.expect("run")).collect();
    for i in 0..rows.len() {
        let first = rows.iter().find(|r| r.scene == rows[i].scene).unwrap().per_ms;
        rows[i].ratio = rows[i].per_ms / first;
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
        "wall time per simulated ms, {} us per variant at r = {} mm, 10 us communication steps, fastest of {} runs\n",
        args.duration * 1e6,
        args.radius * 1e3,
        args.repeat
    );
    print!("{md}");
    if let Some(path) = args.markdown {
        std::fs::write(&path, md).unwrap();
    }
    if let Some(path) = args.png {
        chart(&rows, &path, &args.font, args.radius).unwrap();
    }
}

/// Horizontal bars of wall time per simulated ms, one panel per scene.
fn chart(rows: &[Row], path: &str, font: &str, radius: f64) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let font = std::fs::read(font).map_err(|e| format!("font {font}: {e}"))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let scenes: Vec<&str> = rows.iter().map(|r| r.scene).fold(vec![], |mut v, s| {
        if !v.contains(&s) {
            v.push(s);
        }
        v
    });
    let bar = 26u32;
    let heights: Vec<u32> =
        scenes.iter().map(|s| 70 + bar * rows.iter().filter(|r| r.scene == *s).count() as u32).collect();
    let root = BitMapBackend::new(path, (1000, heights.iter().sum())).into_drawing_area();
    root.fill(&WHITE)?;
    let x_max = rows.iter().map(|r| r.per_ms).fold(0.0, f64::max) * 1.15;
    let mut rest = root.clone();
    for (scene, h) in scenes.iter().zip(&heights) {
        let (area, below) = rest.split_vertically(*h);
        rest = below;
        let mine: Vec<&Row> = rows.iter().filter(|r| r.scene == *scene).collect();
        let n = mine.len();
        let mut c = ChartBuilder::on(&area)
            .caption(format!("{scene}, r = {} mm: wall s per simulated ms", radius * 1e3), ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(22)
            .y_label_area_size(340)
            .build_cartesian_2d(0.0..x_max, (0..n).into_segmented())?;
        c.configure_mesh()
            .disable_y_mesh()
            .y_labels(n)
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) if *i < n => mine[n - 1 - *i].label.to_string(),
                _ => String::new(),
            })
            .label_style(("sans-serif", 13))
            .draw()?;
        for (i, r) in mine.iter().enumerate() {
            let y = n - 1 - i;
            let color = if r.de == 0 {
                BLUE.mix(0.6)
            } else if r.fe < r.de / 4 {
                RED.mix(0.6)
            } else {
                GREEN.mix(0.6)
            };
            c.draw_series(std::iter::once(Rectangle::new(
                [(0.0, SegmentValue::Exact(y)), (r.per_ms, SegmentValue::Exact(y + 1))],
                color.filled(),
            )))?;
            c.draw_series(std::iter::once(Text::new(
                format!("{:.1} ({:.2}x)", r.per_ms, r.ratio),
                (r.per_ms + 0.01 * x_max, SegmentValue::CenterOf(y)),
                ("sans-serif", 12),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}
