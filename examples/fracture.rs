//! A fracture run (default: the three-point bending beam of section 4.2 hit by 1 kg at 3.13 m/s):
//! prints the damage history and the crack report per ply, writes a CSV history, optionally a
//! PNG of the crack pattern (side view, damaged DEs in red, as in the paper's Figs. 18-22) at
//! chosen times, and VTK field output for ParaView.
//!
//!   cargo run --release --example fracture -- --scene three_point_bending_fracture \
//!       --snapshots 90e-6,130e-6,300e-6 --png crack.png --vtk vtk --vtk-interval 10e-6
//!
//! Text is drawn with DejaVu Sans from /usr/share/fonts (--font for another TTF).

use clap::Parser;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use plotters::prelude::*;

#[derive(Parser)]
struct Args {
    /// Scene preset or scene file.
    #[arg(long, default_value = "three_point_bending_fracture")]
    scene: String,
    /// DE radius r, m; default: the scene's.
    #[arg(long)]
    radius: Option<f64>,
    /// Penalty scale gamma (1/mm); default: the scene's.
    #[arg(long)]
    gamma: Option<f64>,
    /// Time step safety factor (the fraction of the measured stability limit); default: the scene's (0.9).
    #[arg(long)]
    safety: Option<f64>,
    /// Simulated time, s; default: the scene's.
    #[arg(long)]
    duration: Option<f64>,
    /// Output interval of the CSV and the printed history, s.
    #[arg(long, default_value_t = 10e-6)]
    interval: f64,
    /// CSV file to write.
    #[arg(long, default_value = "fracture.csv")]
    out: String,
    /// Times (s, comma-separated) of the crack-pattern panels; each is taken at the first
    /// output time at or after it.
    #[arg(long, value_delimiter = ',')]
    snapshots: Vec<f64>,
    /// PNG of the crack pattern at the snapshot times (default: at the end).
    #[arg(long)]
    png: Option<String>,
    /// Displacement magnification in the crack pattern.
    #[arg(long, default_value_t = 20.0)]
    magnify: f64,
    /// Directory for VTK field output.
    #[arg(long)]
    vtk: Option<std::path::PathBuf>,
    /// Interval of the VTK frames, s.
    #[arg(long, default_value_t = 10e-6)]
    vtk_interval: f64,
    /// TTF font for the PNG text.
    #[arg(long, default_value = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")]
    font: String,
}

/// One panel: the DEs' deformed side-view positions (x, y, m) and whether damaged.
struct Panel {
    time: f64,
    des: Vec<(f64, f64, u8)>,
}

fn panel(m: &Model, magnify: f64) -> Panel {
    // side view: per (x, y) lattice column the most damaged DE across the width
    let damage = m.de_damage();
    let h = m.scene.cell_size();
    let mut cols = std::collections::BTreeMap::<(i64, i64), (f64, f64, u8)>::new();
    #[allow(clippy::needless_range_loop)]
    for d in 0..m.state.de_x.len() {
        let x0 = m.disc.de_x0[d];
        let key = ((x0.x / h).floor() as i64, (x0.y / h).floor() as i64);
        let u = m.state.de_x[d] - x0;
        let e = cols.entry(key).or_insert((0.0, 0.0, 0));
        if damage[d] >= e.2 || e.0 == 0.0 {
            *e = (x0.x + magnify * u.x, x0.y + magnify * u.y, damage[d].max(e.2));
        }
    }
    Panel { time: m.state.time, des: cols.into_values().collect() }
}

fn draw(args: &Args, scene: &Scene, panels: &[Panel], path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let font = std::fs::read(&args.font).map_err(|e| format!("font {}: {e}", args.font))?;
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| "bad font")?;
    let (x0, x1) = panels
        .iter()
        .flat_map(|p| p.des.iter().map(|d| d.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let (y0, y1) = panels
        .iter()
        .flat_map(|p| p.des.iter().map(|d| d.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    let h = scene.cell_size();
    let (w, ph) = (1000u32, 60 + ((1000.0 - 100.0) * (y1 - y0 + 2.0 * h) / (x1 - x0 + 2.0 * h)) as u32);
    let root = BitMapBackend::new(path, (w, ph * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    for (area, p) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{}: t = {:.0} us (displacements x{})", scene.name, p.time * 1e6, args.magnify),
                ("sans-serif", 18),
            )
            .margin(8)
            .x_label_area_size(25)
            .y_label_area_size(45)
            .build_cartesian_2d((x0 - h) * 1e3..(x1 + h) * 1e3, (y0 - h) * 1e3..(y1 + h) * 1e3)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .label_style(("sans-serif", 12))
            .draw()?;
        let half = 0.45 * h * 1e3;
        chart.draw_series(p.des.iter().map(|&(x, y, d)| {
            let c = if d > 0 { RED } else { RGBColor(170, 170, 170) };
            let (x, y) = (x * 1e3, y * 1e3);
            Rectangle::new([(x - half, y - half), (x + half, y + half)], c.filled())
        }))?;
    }
    root.present()?;
    eprintln!("wrote {path}");
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let mut scene = Scene::resolve(&args.scene, None)?;
    if let Some(r) = args.radius {
        scene.de_radius = r;
    }
    if let Some(g) = args.gamma {
        scene.penalty_scale = g;
    }
    if let Some(s) = args.safety {
        scene.time_step_safety = s;
    }
    scene.fracture.enabled = true;
    let duration = args.duration.unwrap_or(scene.duration);
    let mut model = Model::new(&scene)?;
    let c = model.disc.counts;
    eprintln!(
        "{}: {} DE, {} bonds, {} FE; dt = {:.3e} s",
        scene.name,
        c.de,
        c.bonds,
        c.glass_fe + c.interlayer_fe,
        model.dt
    );
    let mut w = csv::Writer::from_path(&args.out)?;
    w.write_record([
        "time_s",
        "contact_force_N",
        "deflection_m",
        "cohesive",
        "broken",
        "fracture_J",
        "balance_J",
        "kinetic_J",
    ])?;
    let mut panels = vec![];
    let mut snapshots = args.snapshots.clone();
    snapshots.sort_by(f64::total_cmp);
    let mut next_snapshot = 0;
    let (mut vtk_frame, mut next_vtk) = (0, 0.0);
    let clock = std::time::Instant::now();
    // plain steps, the energies evaluated at the output times: the same trajectory as any other
    // run of the scene (tests/suite/fracture.rs), whatever the output interval
    let mut next_out = 0.0;
    while next_out <= duration + 0.5 * model.dt {
        if model.state.time < next_out - 0.5 * model.dt {
            model.step();
            continue;
        }
        model.step_with_energy();
        next_out += args.interval;
        let fr = model.state.fracture.as_ref().unwrap();
        let e = &model.state.energy;
        println!(
            "t = {:7.2} us  F = {:9.1} N  u = {:8.4} mm  cohesive {:5}  broken {:6}  D_frac = {:.4e} J  balance = {:.6} J",
            e.time * 1e6,
            model.contact_force(),
            model.deflection() * 1e3,
            fr.cohesive_bonds(),
            fr.broken_bonds(),
            e.fracture,
            e.balance()
        );
        w.write_record(
            [
                e.time,
                model.contact_force(),
                model.deflection(),
                fr.cohesive_bonds() as f64,
                fr.broken_bonds() as f64,
                e.fracture,
                e.balance(),
                e.kinetic,
            ]
            .map(|v| v.to_string()),
        )?;
        while next_snapshot < snapshots.len() && model.state.time >= snapshots[next_snapshot] - 1e-12 {
            panels.push(panel(&model, args.magnify));
            next_snapshot += 1;
        }
        if let Some(dir) = &args.vtk {
            if model.state.time >= next_vtk - 1e-12 {
                model.write_vtk(dir, vtk_frame, true)?;
                vtk_frame += 1;
                next_vtk += args.vtk_interval;
            }
        }
    }
    w.flush()?;
    eprintln!("wall {:.1} s; stage times {:?}", clock.elapsed().as_secs_f64(), model.state.timings);
    for p in model.crack_report().unwrap() {
        let us = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{:.1} us", t * 1e6));
        println!(
            "ply {}: onset {} at {:?} mm; main crack at x = {} mm; through {}; broken {}, cohesive {}, damaged DEs {}",
            p.ply,
            us(p.onset_time),
            p.onset_position.map(|x| x.map(|v| (v * 1e4).round() / 10.0)),
            p.main_crack_x.map_or("-".into(), |x| format!("{:.1}", x * 1e3)),
            us(p.through_time),
            p.broken,
            p.cohesive,
            p.damaged
        );
    }
    if let Some(path) = &args.png {
        if panels.is_empty() {
            panels.push(panel(&model, args.magnify));
        }
        draw(&args, &scene, &panels, path)?;
    }
    Ok(())
}
