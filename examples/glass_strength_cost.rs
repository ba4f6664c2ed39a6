//! What the drawn strengths and their growth cost the bond stage of `windshield_headform`: the
//! preset with one strength (Table 1), with its drawn strengths and subcritical growth, and with
//! the drawn strengths alone, stepped in turns of 10 steps on one thread; the best of 15 turns
//! of each (the least disturbed by other load on the machine).
//!
//!   cargo run --release --example glass_strength_cost

use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;

fn main() {
    let mut models: Vec<Model> = [0, 1, 2]
        .iter()
        .map(|&v| {
            let mut s = Scene::preset("windshield_headform").unwrap();
            if v == 0 {
                s.fracture.surface_strength = None;
            }
            if v == 2 {
                s.fracture.surface_strength.as_mut().unwrap().crack_growth = None;
            }
            let mut m = Model::new(&s).unwrap();
            m.set_threads(1).unwrap();
            m
        })
        .collect();
    let mut best = [f64::INFINITY; 3];
    for _ in 0..15 {
        for (k, m) in models.iter_mut().enumerate() {
            let before = m.state.timings.bonds;
            for _ in 0..10 {
                m.step();
            }
            best[k] = best[k].min((m.state.timings.bonds - before) / 10.0);
        }
    }
    let f = models[1].state.fracture.as_ref().unwrap();
    let grown = (0..models[1].disc.bonds.len()).filter(|&b| f.strength(b) < f.initial_strength(b)).count();
    println!(
        "bond stage per step to {:.1} us: one strength {:.2} ms, drawn with growth {:.2} ms ({grown} flaws grown), drawn without growth {:.2} ms",
        models[1].state.time * 1e6,
        best[0] * 1e3,
        best[1] * 1e3,
        best[2] * 1e3
    );
}
