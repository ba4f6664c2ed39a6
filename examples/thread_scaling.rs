//! Wall time per step against the thread count, by stage, on one scene, measured in one run:
//! the same model stepped on 1 and 2 threads (and more with `--threads`), with the parallel
//! efficiency and a check that the runs are bit-identical.
//!
//!   cargo run --release --example thread_scaling [-- --scene three_point_bending --steps 500]

use clap::Parser;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use std::time::Instant;

#[derive(Parser)]
struct Args {
    /// Scene preset.
    #[arg(long, default_value = "three_point_bending")]
    scene: String,
    /// DE radius r, m; default: the scene's.
    #[arg(long)]
    radius: Option<f64>,
    /// Steps timed per thread count (after 20 warm-up steps; every 10th evaluates energies).
    #[arg(long, default_value_t = 500)]
    steps: usize,
    /// Thread counts.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
}

fn main() {
    let args = Args::parse();
    let mut scene = Scene::preset(&args.scene).expect("a preset");
    if let Some(r) = args.radius {
        scene.de_radius = r;
    }
    println!(
        "| threads | ms per step | FE | bonds | links | contact | integration | wall s per simulated ms | efficiency |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut first: Option<(f64, Vec<laminated_glass::Vec3>, Vec<laminated_glass::Vec3>)> = None;
    let mut identical = true;
    for &threads in &args.threads {
        let mut m = Model::new(&scene).expect("the scene builds");
        m.set_threads(threads).expect("threads start");
        for _ in 0..20 {
            m.step();
        }
        m.state.timings = Default::default();
        let clock = Instant::now();
        for i in 0..args.steps {
            if i % 10 == 0 {
                m.step_with_energy();
            } else {
                m.step();
            }
        }
        let per_step = clock.elapsed().as_secs_f64() / args.steps as f64;
        let t = m.state.timings;
        let ms = |v: f64| v / args.steps as f64 * 1e3;
        let base = first.as_ref().map_or(per_step, |f| f.0);
        println!(
            "| {threads} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.0}% |",
            per_step * 1e3,
            ms(t.fe),
            ms(t.bonds),
            ms(t.links),
            ms(t.contact),
            ms(t.integrate),
            per_step * 1e-3 / m.dt,
            100.0 * base / (per_step * threads as f64)
        );
        match &first {
            None => first = Some((per_step, m.state.node_x.clone(), m.state.de_x.clone())),
            Some((_, x, d)) => identical &= *x == m.state.node_x && *d == m.state.de_x,
        }
    }
    let m = Model::new(&scene).expect("the scene builds");
    println!(
        "\n{} (r = {} mm): {:?}; dt = {:.4e} s ({} of the measured limit {:.4e} s); instruction set {:?}; results bit-identical across thread counts: {identical}",
        scene.name,
        scene.de_radius * 1e3,
        m.disc.counts,
        m.dt,
        scene.time_step_safety,
        m.stable.limit,
        m.disc.hexes.schedule.isa.expect("laid out")
    );
}
