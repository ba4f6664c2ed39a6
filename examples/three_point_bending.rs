//! The elastic three-point bending beam of section 4.2 (125 g at 1 m/s), or another preset with
//! `--scene`: runs the scene with a progress bar and writes a CSV of time, contact force,
//! deflection (the probe's y-displacement), probe stress and energies by effect.
//!
//!   cargo run --release --example three_point_bending -- --radius 1e-3 --coupling four_point
//!   cargo run --release --example three_point_bending -- --fe-only --out fe.csv

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use laminated_glass::de::stress::{max_principal, von_mises};
use laminated_glass::scene::{Coupling, DeZone, Scene};
use laminated_glass::solver::Model;

#[derive(Parser)]
struct Args {
    /// Scene preset (three_point_bending, laminated_beam, cantilever).
    #[arg(long, default_value = "three_point_bending")]
    scene: String,
    /// DE radius r, m (the paper: 0.5e-3).
    #[arg(long, default_value_t = 0.5e-3)]
    radius: f64,
    /// Coupling variant: four_point or surface_center.
    #[arg(long, default_value = "four_point")]
    coupling: String,
    /// Penalty scale gamma (1/mm); default: the scene's (0.013).
    #[arg(long)]
    gamma: Option<f64>,
    /// FE only (no DE zone).
    #[arg(long)]
    fe_only: bool,
    /// Supports fixed in y instead of FE blocks in contact.
    #[arg(long)]
    fixed_supports: bool,
    /// Simulated time, s; default: the scene's (5 ms for three_point_bending).
    #[arg(long)]
    duration: Option<f64>,
    /// Output interval, s.
    #[arg(long, default_value_t = 5e-6)]
    interval: f64,
    /// CSV file to write.
    #[arg(long, default_value = "three_point_bending.csv")]
    out: String,
    /// Threads (0: the cores available).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let mut scene = Scene::preset(&args.scene)?;
    scene.de_radius = args.radius;
    scene.coupling = match args.coupling.as_str() {
        "four_point" => Coupling::FourPoint,
        "surface_center" => Coupling::SurfaceCenter,
        other => return Err(format!("unknown coupling '{other}'").into()),
    };
    if let Some(g) = args.gamma {
        scene.penalty_scale = g;
    }
    if args.fixed_supports {
        scene.support_mode = laminated_glass::scene::SupportMode::Fixed;
    }
    if args.fe_only {
        scene.de_zone = DeZone::None;
    }
    let build = std::time::Instant::now();
    let mut model = Model::new(&scene)?;
    model.set_threads(args.threads)?;
    let c = model.disc.counts;
    eprintln!(
        "{}: {} DE, {} glass FE, {} support FE, {} bonds, {} links; built in {:.2} s; dt = {:.3e} s = {} of the measured limit {:.3e} s (Eq. 22 terms: FE {:.3e}, DE {:.3e}, link {:.3e}, contact {:.3e}); {} threads",
        scene.name, c.de, c.glass_fe, c.support_fe, c.bonds, c.links, build.elapsed().as_secs_f64(), model.dt, scene.time_step_safety, model.stable.limit, model.stable.fe, model.stable.de, model.stable.coupling, model.stable.contact, model.threads()
    );
    let mut w = csv::Writer::from_path(&args.out)?;
    w.write_record([
        "time_s",
        "contact_force_N",
        "deflection_m",
        "von_mises_Pa",
        "max_principal_Pa",
        "kinetic_J",
        "fe_strain_J",
        "bond_J",
        "link_J",
        "contact_J",
        "external_work_J",
        "balance_J",
    ])?;
    let duration = args.duration.unwrap_or(scene.duration);
    let total = (duration / model.dt).ceil() as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} elapsed, eta {eta}")?);
    let wall = std::time::Instant::now();
    let mut next_out = 0.0;
    while model.state.time < duration - 0.5 * model.dt {
        if model.state.time >= next_out - 0.5 * model.dt {
            model.step_with_energy();
            let e = model.state.energy;
            let s = model.probe_stress().unwrap_or_default();
            w.write_record(
                [
                    e.time,
                    model.contact_force(),
                    model.deflection(),
                    von_mises(&s),
                    max_principal(&s),
                    e.kinetic,
                    e.potential.fe,
                    e.potential.bonds,
                    e.potential.links,
                    e.potential.contact,
                    e.external_work,
                    e.balance(),
                ]
                .map(|v| format!("{v:.9e}")),
            )?;
            next_out += args.interval;
        } else {
            model.step();
        }
        if model.state.steps % 256 == 0 {
            bar.set_position(model.state.steps);
        }
    }
    bar.finish_and_clear();
    w.flush()?;
    eprintln!("{} steps in {:.1} s; wrote {}", model.state.steps, wall.elapsed().as_secs_f64(), args.out);
    let t = model.state.timings;
    eprintln!(
        "step time: FE {:.2} s, bonds {:.2} s, links {:.2} s, contact and loads {:.2} s, integration {:.2} s",
        t.fe, t.bonds, t.links, t.contact, t.integrate
    );
    Ok(())
}
