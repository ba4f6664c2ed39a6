//! What a windshield-sized plate costs per step: the `windshield_headform` preset (1000 x 600 mm,
//! glass 2.1 / PVB 0.76 / glass 2.1 mm, fracture on, a 4.5 kg sphere of R = 82.5 mm at 11.1 m/s)
//! on simply supported edges, with a square DE zone of `--zone` m at the centre on the default
//! graded mesh (fine size 2r unless `--fine`). Builds the model twice, with its FE far field at
//! up to `--multi-rate` times the step and at one step for all, steps both `--steps` times in
//! alternating rounds and prints the counts, the step, the wall time per step by stage for both,
//! their ratio and the wall time 10 ms would take at those rates (before any fracture; the bond
//! states add their cost once cracks run).
//!
//!   cargo run --release --example plate_cost -- --zone 0.1 --steps 300

use clap::Parser;
use laminated_glass::scene::{DeZone, EdgeSupport, EdgeSupports, FeMesh, Scene};
use laminated_glass::solver::Model;

#[derive(Parser)]
struct Args {
    /// Side of the square DE zone, m.
    #[arg(long, default_value_t = 0.1)]
    zone: f64,
    /// Steps to time.
    #[arg(long, default_value_t = 300)]
    steps: usize,
    /// Threads (0: the cores available).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// DE radius asked for, m (rounded to fill the FE layers).
    #[arg(long, default_value_t = 0.5e-3)]
    radius: f64,
    /// In-plane FE size over the fine region, m (rounded to a multiple of 2r); default 2r.
    #[arg(long)]
    fine: Option<f64>,
    /// How far the fine region reaches beyond the zone, m.
    #[arg(long, default_value_t = 0.01)]
    margin: f64,
    /// The multi-rate model's `multi_rate.max_ratio` (the other steps everything at dt).
    #[arg(long, default_value_t = 2)]
    multi_rate: u32,
    /// Alternating rounds the steps are split into.
    #[arg(long, default_value_t = 4)]
    rounds: usize,
}

fn main() {
    let args = Args::parse();
    // the windshield preset (its plies, impactor and fracture) on simply supported edges, with
    // a square zone of `--zone` and the fine size of `--fine` (default 2r)
    let mut s = Scene::windshield_headform();
    s.name = "windshield_sized_plate".into();
    let (l, w, t) = (s.length, s.width, s.thickness());
    s.de_radius = args.radius;
    s.edges = EdgeSupports::all(EdgeSupport::SimplySupported);
    let half = 0.5 * args.zone;
    s.de_zone = DeZone::Box { min: [0.5 * l - half, 0.0, 0.5 * w - half], max: [0.5 * l + half, t, 0.5 * w + half] };
    s.fe_mesh = Some(FeMesh { fine_margin: Some(args.margin), fine_size: args.fine, ..FeMesh::default() });
    // the preset's multi-rate stepping (the far field at up to 2 dt) and one step for all,
    // stepped in alternating rounds so that both see the same machine
    let build = |max_ratio: u32| {
        let mut s = s.clone();
        s.multi_rate.max_ratio = max_ratio;
        let clock = std::time::Instant::now();
        let mut m = Model::new(&s).unwrap_or_else(|e| panic!("{e}"));
        m.set_threads(args.threads).unwrap();
        (m, clock.elapsed().as_secs_f64())
    };
    let (mut one, built) = build(1);
    let (mut multi, _) = build(args.multi_rate);
    let (m, c) = (&multi, multi.disc.counts);
    println!(
        "built in {built:.1} s: {} DEs, {} FE elements ({} kinds), {} nodes, {} bonds, {} links; r = {:.4e} m, dt = {:.3e} s, {} threads; far field: {}",
        c.de,
        c.glass_fe + c.interlayer_fe + c.support_fe,
        m.disc.hexes.types.len(),
        c.nodes,
        c.bonds,
        c.links,
        m.scene.de_radius,
        m.dt,
        m.threads(),
        m.disc.far_field.as_ref().map_or("none".into(), |f| format!("{} hexahedra at {} dt", f.coarse.len(), f.ratio))
    );
    let rounds = args.rounds.max(1);
    let mut wall = [0.0; 2];
    for _ in 0..rounds {
        for (k, m) in [&mut one, &mut multi].into_iter().enumerate() {
            let clock = std::time::Instant::now();
            for _ in 0..args.steps / rounds {
                m.step();
            }
            wall[k] += clock.elapsed().as_secs_f64();
        }
    }
    let n = (args.steps / rounds * rounds) as f64;
    let ratio = multi.step_ratio();
    println!("| stage | ms per step, one step | far field at {ratio} dt |\n| --- | ---: | ---: |");
    let stages = |t: laminated_glass::solver::StageTimes| [t.fe, t.bonds, t.links, t.contact, t.integrate];
    let (a, b) = (stages(one.state.timings), stages(multi.state.timings));
    for (i, name) in ["FE", "bonds", "links", "contact and loads", "integration"].iter().enumerate() {
        println!("| {name} | {:.3} | {:.3} |", 1e3 * a[i] / n, 1e3 * b[i] / n);
    }
    let per = [wall[0] / n, wall[1] / n];
    println!("| whole step | {:.3} | {:.3} ({:.3}x) |", 1e3 * per[0], 1e3 * per[1], per[0] / per[1]);
    println!(
        "10 ms = {:.0} steps = {:.1} min at one step, {:.1} min multi-rate, at these rates",
        1e-2 / multi.dt,
        1e-2 / multi.dt * per[0] / 60.0,
        1e-2 / multi.dt * per[1] / 60.0
    );
}
