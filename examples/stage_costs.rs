//! What each part of a step costs per item, on one thread, in the middle of a run: the FE box
//! kernel per lane, a visco-hyperelastic interlayer hexahedron, a cracked face's corners, the
//! FE glass's crack check per candidate face, and the node update, beside the constants of
//! `src/solver/budget.rs` that [`Model::estimated_cost`] uses. A scene is stepped to `--at` and
//! each part is then evaluated `--repeat` times at that configuration (the evaluations are
//! idempotent there).
//!
//!   cargo run --release --example stage_costs -- --scene windshield_headform --accuracy draft --at 5e-3

use clap::Parser;
use laminated_glass::scene::{Accuracy, Scene};
use laminated_glass::solver::{budget::kernel_cost, face_cracks, Model};
use std::time::Instant;

#[derive(Parser)]
struct Args {
    /// Preset or scene file.
    #[arg(long, default_value = "windshield_headform")]
    scene: String,
    /// Accuracy level (draft, balanced, converged); default the scene's.
    #[arg(long)]
    accuracy: Option<String>,
    /// Simulated time to step to before measuring, s.
    #[arg(long, default_value_t = 5e-3)]
    at: f64,
    /// Evaluations of each part.
    #[arg(long, default_value_t = 200)]
    repeat: usize,
}

fn time(repeat: usize, mut f: impl FnMut()) -> f64 {
    f();
    let clock = Instant::now();
    for _ in 0..repeat {
        f();
    }
    clock.elapsed().as_secs_f64() / repeat as f64
}

fn main() {
    let args = Args::parse();
    let mut scene = Scene::resolve(&args.scene, None).expect("a scene");
    if let Some(a) = &args.accuracy {
        scene = scene.at_accuracy(Accuracy::named(a).expect("draft, balanced or converged"));
    }
    let mut m = Model::new(&scene).expect("the scene builds");
    m.set_threads(1).expect("one thread");
    let estimate_at_start = m.estimated_cost();
    let clock = Instant::now();
    while m.state.time < args.at {
        m.step();
    }
    let run = clock.elapsed().as_secs_f64();
    let steps = m.state.steps as f64;
    let k = kernel_cost::of(m.disc.hexes.schedule.isa.expect("scheduled"));
    let h = &m.disc.hexes;
    let lanes = h.schedule.isa.map_or(1, |i| i.lanes());
    let lane_count = (h.schedule.kind.len() * lanes) as f64;
    let x = m.state.node_x.clone();
    let mut f = vec![laminated_glass::Vec3::zeros(); x.len()];
    let t_box = time(args.repeat, || {
        h.accumulate::<false>(&x, &mut f);
    });
    let mut visco = m.state.viscosity.clone();
    visco.reserve();
    let t_visco = time(args.repeat, || {
        let history = visco.history(m.state.prev_dt);
        h.visco_forces::<false>(&x, &mut f, history);
    });
    let (mut cracked, mut t_faces) = (0usize, 0.0);
    if let Some(fc) = &m.state.face_cracks {
        let mut fc = fc.clone();
        cracked = fc.order.len();
        t_faces = time(args.repeat, || {
            fc.accumulate::<false>(&m.disc, &x, &mut f, m.dt);
        });
    }
    let candidates = m.disc.faces.as_ref().map_or(0, |t| t.faces.len());
    let glass = m.disc.faces.as_ref().map_or(0, |t| t.glass.len());
    let t_check = if candidates > 0 {
        let mut probe = m.clone();
        time(args.repeat.min(50), || face_cracks::check_and_insert(&mut probe))
    } else {
        0.0
    };
    let every = m.scene.fracture.check_every as f64;
    let per = |t: f64, n: usize| if n > 0 { t / n as f64 * 1e9 } else { 0.0 };
    println!(
        "{}: {:.0} steps to {:.2} ms in {run:.1} s ({:.3} ms per step), one thread",
        scene.label(),
        steps,
        m.state.time * 1e3,
        run / steps * 1e3
    );
    println!("| part | items | measured, ns per item and evaluation | budget.rs |");
    println!("|---|---:|---:|---:|");
    println!(
        "| FE box kernel, per lane | {:.0} | {:.1} | {:.1} (fe_lane) |",
        lane_count,
        t_box / lane_count * 1e9,
        k.fe_lane * 1e9
    );
    println!(
        "| visco-hyperelastic hexahedron | {} | {:.1} | {:.1} (visco_element) |",
        h.visco.len(),
        per(t_visco, h.visco.len()),
        k.visco_element * 1e9
    );
    println!("| cracked face (its 4 corners) | {cracked} | {:.1} | - |", per(t_faces, cracked));
    println!(
        "| crack check, per candidate face (with its glass hexahedra's corners: {glass}), every {every} steps | {candidates} | {:.1} | - |",
        per(t_check, candidates)
    );
    println!("estimated cost at the start: {estimate_at_start:.3e} wall s per simulated s; now {:.3e}; measured over the run {:.3e}", m.estimated_cost(), run / m.state.time);
}
