//! Cantilever of section 4.1 against the Euler-Bernoulli modal solution: deflection of point A
//! at t = 1, 2, 3 ms and its peak over 0-4 ms, for FE only and the four-point combined model with
//! DE layers of w = 2, 4, 6 mm; optionally a sweep of the penalty scale gamma (Fig. 9).
//!
//!   cargo run --release --example cantilever_validation -- --radius 0.5e-3
//!   cargo run --release --example cantilever_validation -- --radius 1e-3 --gamma-sweep

use lg_testkit::euler_bernoulli;

use clap::Parser;
use euler_bernoulli::Cantilever;
use laminated_glass::scene::{Coupling, Scene};
use laminated_glass::solver::Model;

#[derive(Parser)]
struct Args {
    /// DE radius r, m.
    #[arg(long, default_value_t = 0.5e-3)]
    radius: f64,
    /// Sweep gamma over four decades for w = 2 mm instead of the w table.
    #[arg(long)]
    gamma_sweep: bool,
    /// Penalty scale gamma (1/mm) for the w table; default: the scene's (0.015).
    #[arg(long)]
    gamma: Option<f64>,
    /// Write each model's history (time, deflection of A, Euler-Bernoulli) to PREFIX_<model>.csv.
    #[arg(long)]
    csv: Option<String>,
    /// Also run the beam as DE only (the whole glass discretised by the lattice).
    #[arg(long)]
    de_only: bool,
}

/// Deflection of point A at 1, 2, 3 ms and its extreme over 0-4 ms.
fn run(scene: &Scene) -> ([f64; 3], f64, f64) {
    run_with_history(scene, None)
}

fn run_with_history(scene: &Scene, csv: Option<(&str, &Cantilever)>) -> ([f64; 3], f64, f64) {
    let mut writer = csv.map(|(path, _)| {
        let mut w = csv::Writer::from_path(path).expect("writable CSV path");
        w.write_record(["time_s", "deflection_m", "euler_bernoulli_m"]).unwrap();
        w
    });
    let mut next_out = 0.0;
    let mut m = Model::new(scene).expect("valid scene");
    let mut at = [0.0; 3];
    let mut peak: f64 = 0.0;
    let wall = std::time::Instant::now();
    let mut next = 0;
    while m.state.time < 4e-3 - 1e-12 {
        m.step();
        let d = m.deflection();
        if let (Some(w), Some((_, eb))) = (writer.as_mut(), csv) {
            if m.state.time >= next_out {
                w.write_record(
                    [m.state.time, d, eb.deflection(scene.length, m.state.time)].map(|v| format!("{v:.9e}")),
                )
                .unwrap();
                next_out += 10e-6;
            }
        }
        if d.abs() > peak.abs() {
            peak = d;
        }
        if next < 3 && m.state.time >= (next + 1) as f64 * 1e-3 - 0.5 * m.dt {
            at[next] = d;
            next += 1;
        }
    }
    (at, peak, wall.elapsed().as_secs_f64())
}

fn reference() -> (Cantilever, [f64; 3], f64) {
    let s = Scene::cantilever(0.0);
    let eb = Cantilever::of_scene(&s, 10);
    let at = [1e-3, 2e-3, 3e-3].map(|t| eb.deflection(s.length, t));
    let mut peak: f64 = 0.0;
    for i in 0..=4000 {
        let d = eb.deflection(s.length, i as f64 * 1e-6);
        if d.abs() > peak.abs() {
            peak = d;
        }
    }
    (eb, at, peak)
}

fn main() {
    let args = Args::parse();
    let (eb, eb_at, eb_peak) = reference();
    println!(
        "Euler-Bernoulli (10 modes): u_A(1,2,3 ms) = {:.4}, {:.4}, {:.4} mm, peak {:.4} mm",
        eb_at[0] * 1e3,
        eb_at[1] * 1e3,
        eb_at[2] * 1e3,
        eb_peak * 1e3
    );
    println!("r = {} mm", args.radius * 1e3);
    if args.gamma_sweep {
        println!("| gamma (1/mm) | u_A(2 ms) mm | peak mm | vs FE only | steps | wall s |");
        println!("|---|---|---|---|---|---|");
        let mut fe = Scene::cantilever(0.0);
        fe.de_radius = args.radius;
        let (fe_at, fe_peak, _) = run(&fe);
        for gamma in [1e-4, 1e-3, 1e-2, 1e-1, 1.0] {
            let mut s = Scene::cantilever(2e-3);
            s.de_radius = args.radius;
            s.penalty_scale = gamma;
            let steps = (4e-3 / Model::new(&s).unwrap().dt).ceil();
            let (at, peak, wall) = run(&s);
            println!(
                "| {gamma:e} | {:.4} | {:.4} | {:+.2}% | {steps} | {wall:.1} |",
                at[1] * 1e3,
                peak * 1e3,
                (peak / fe_peak - 1.0) * 100.0
            );
        }
        println!("| FE only | {:.4} | {:.4} | 0 | | |", fe_at[1] * 1e3, fe_peak * 1e3);
        return;
    }
    if args.de_only {
        let mut s = Scene::cantilever(0.0);
        s.de_radius = args.radius;
        s.de_zone = laminated_glass::scene::DeZone::Whole;
        let (at, peak, wall) = run(&s);
        println!(
            "DE only: u_A(1,2,3 ms) = {:.4}, {:.4}, {:.4} mm, peak {:.4} mm ({:+.2}% vs EB), {wall:.1} s",
            at[0] * 1e3,
            at[1] * 1e3,
            at[2] * 1e3,
            peak * 1e3,
            (peak / eb_peak - 1.0) * 100.0
        );
        return;
    }
    println!("| model | DE | FE | u_A(1 ms) | u_A(2 ms) | u_A(3 ms) | peak | wall s |");
    println!("|---|---|---|---|---|---|---|---|");
    for w in [0.0, 2e-3, 4e-3, 6e-3] {
        let mut s = Scene::cantilever(w);
        s.de_radius = args.radius;
        s.coupling = Coupling::FourPoint;
        if let Some(g) = args.gamma {
            s.penalty_scale = g;
        }
        let counts = Model::new(&s).unwrap().disc.counts;
        let path = args.csv.as_ref().map(|p| format!("{p}_w{}.csv", (w * 1e3).round()));
        let (at, peak, wall) = run_with_history(&s, path.as_deref().map(|p| (p, &eb)));
        let rel = |a: f64, b: f64| (a / b - 1.0) * 100.0;
        println!(
            "| {} | {} | {} | {:+.2}% | {:+.2}% | {:+.2}% | {:+.2}% ({:.4} mm) | {wall:.1} |",
            if w == 0.0 { "FE only".to_string() } else { format!("four-point w = {} mm", w * 1e3) },
            counts.de,
            counts.glass_fe,
            rel(at[0], eb_at[0]),
            rel(at[1], eb_at[1]),
            rel(at[2], eb_at[2]),
            rel(peak, eb_peak),
            peak * 1e3
        );
    }
}
