//! The presets at each `accuracy` level before a run (`--scene presets`): the counts, the step
//! and the FMU's `estimated_cost` of each preset moved by `Scene::at_accuracy`, and the wall time
//! the estimate gives for the preset's duration on one core (the study sets the estimate against
//! the measured cost of 60 single-thread runs: 0.74-1.23). Building a model measures its stability limit, so
//! this takes a minute or two, not the hours some of the runs would.

use super::measured;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use std::fmt::Write as _;

/// Prints and returns the table.
pub fn table(quick: bool) -> String {
    let mut md = String::from(
        "### presets\n\nEach preset at each level, before the run: counts, step, `estimated_cost` (wall s per simulated s on one core) and the wall time it gives for the preset's duration.\n\n| preset | accuracy | r mm | DE | FE | dt s | estimated s/s | duration s | estimated wall s | build s | build MB |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    println!("{md}");
    for name in Scene::PRESETS {
        for &a in super::levels(quick) {
            let s = Scene::preset(name).expect("preset").at_accuracy(a);
            let (m, wall, bytes) = measured(|| Model::new(&s));
            let line = match m {
                Ok(m) => format!(
                    "| {name} | {} | {:.4} | {} | {} | {:.3e} | {:.3e} | {:e} | {:.3e} | {:.1} | {:.0} |",
                    a.name(),
                    s.lattice_radius() * 1e3,
                    m.disc.counts.de,
                    m.disc.counts.glass_fe + m.disc.counts.interlayer_fe + m.disc.counts.support_fe,
                    m.dt,
                    m.estimated_cost(),
                    s.duration,
                    m.estimated_cost() * s.duration,
                    wall,
                    bytes as f64 / 1e6
                ),
                Err(e) => format!("| {name} | {} | {:.4} | refused: {e} |||||||||", a.name(), s.de_radius * 1e3),
            };
            println!("{line}");
            writeln!(md, "{line}").unwrap();
        }
    }
    md
}
