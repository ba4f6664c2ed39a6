//! A fracture run (default: the three-point bending beam of section 4.2 hit by 1 kg at 3.13 m/s):
//! prints the damage history and the crack report, writes a CSV history.
//!
//!   cargo run --release --example fracture -- --scene three_point_bending_fracture --radius 0.5e-3

use clap::Parser;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;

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
    /// Time step safety factor; default: the scene's (0.5).
    #[arg(long)]
    safety: Option<f64>,
    /// Simulated time, s; default: the scene's.
    #[arg(long)]
    duration: Option<f64>,
    /// Output interval, s.
    #[arg(long, default_value_t = 5e-6)]
    interval: f64,
    /// CSV file to write.
    #[arg(long, default_value = "fracture.csv")]
    out: String,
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
    let c = model.counts;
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
        "work_J",
    ])?;
    let n = (duration / args.interval).round() as usize;
    let clock = std::time::Instant::now();
    for k in 0..=n {
        if k > 0 {
            let t_end = k as f64 * args.interval;
            while model.time < t_end - 1e-9 * model.dt {
                let last = t_end - model.time <= model.dt;
                let dt = model.dt;
                if last {
                    model.dt = t_end - model.time;
                    model.step_with_energy();
                    model.dt = dt;
                } else {
                    model.step();
                }
            }
        } else {
            model.step_with_energy();
        }
        let fr = model.fracture.as_ref().unwrap();
        let e = &model.energy;
        let sp = laminated_glass::de::stress::max_principal(&model.probe_stress().unwrap_or_default());
        let mut smax: f64 = 0.0;
        for b in 0..model.bonds.len() {
            let (i, j) = (model.bonds.i[b] as usize, model.bonds.j[b] as usize);
            let r = laminated_glass::de::bond::bond_forces(
                &model.de_x[i],
                &model.de_x[j],
                &model.de_rot[i],
                &model.de_rot[j],
                &model.bonds.half[b],
                model.bonds.normal[b],
                model.bonds.shear[b],
            );
            smax = smax.max(r.stretch / (2.0 * model.bonds.half[b].norm()) * 74.09e9);
        }
        print!("probe s1 {:6.1} MPa  max bond {:6.1} MPa ", sp / 1e6, smax / 1e6);
        println!(
            "t = {:7.2} us  F = {:9.1} N  u = {:8.4} mm  cohesive {:6}  broken {:6}  D_frac = {:.4e} J  balance = {:+.4e} J  (E_kin {:.4e}, W {:.4e})",
            model.time * 1e6, model.contact_force(), model.deflection() * 1e3, fr.cohesive_bonds(), fr.broken_bonds(), e.fracture, e.balance(), e.kinetic, e.external_work
        );
        w.write_record(
            [
                model.time,
                model.contact_force(),
                model.deflection(),
                fr.cohesive_bonds() as f64,
                fr.broken_bonds() as f64,
                e.fracture,
                e.balance(),
                e.kinetic,
                e.external_work,
            ]
            .map(|v| v.to_string()),
        )?;
    }
    w.flush()?;
    eprintln!("wall {:.1} s", clock.elapsed().as_secs_f64());
    for p in model.crack_report().unwrap() {
        println!("{p:?}");
    }
    Ok(())
}
