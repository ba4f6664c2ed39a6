//! The auto DE zone against whole-glass DE (issue 5, test b), three-point bending with fracture
//! (section 4.2: 1 kg at 3.13 m/s, Table 1), r = 1 mm, 0-150 us (through the onset at ~94 us).
//!
//! Whole-glass DE is the reference: the lattice everywhere, no interface. The auto zone is DE
//! within one thickness of the impact footprint (78-122 mm) and FE outside, coupled by the
//! four-point links at the presets' gamma = 0.1/mm (converged, and nearly step-neutral: the
//! links lower the measured stability limit by 4%, where 1/mm lowers it by 37%; the step is a
//! fixed fraction of that limit, `solver::time_step`). Times are printed, not asserted; what the
//! test asserts about cost is deterministic: the auto run takes at most 5% more steps (the 4% of
//! the links) and has under a third of the DEs (an FE element-step costs less than a DE's
//! bonds: about 30 ns against 9 x 14 ns, `cargo bench --bench kernels`).

use laminated_glass::scene::{DeZone, Scene};
use laminated_glass::solver::{Inputs, Model};
use std::time::Instant;

struct Run {
    /// (deflection, contact force) at every 1 us.
    history: Vec<(f64, f64)>,
    /// x-range of the bonds that left the connective state, m.
    damaged_x: (f64, f64),
    onset: f64,
    onset_x: f64,
    steps: u64,
    de: usize,
    wall: f64,
}

fn run(zone: DeZone) -> Run {
    let mut s = Scene::three_point_bending_fracture();
    s.de_radius = 1e-3;
    s.de_zone = zone;
    println!("{:?}: gamma = {:.3}/mm", s.de_zone, s.penalty_scale);
    let mut m = Model::new(&s).unwrap();
    let clock = Instant::now();
    let mut history = vec![];
    for _ in 0..150 {
        m.advance(1e-6, &Inputs::default()).unwrap();
        history.push((m.deflection(), m.contact_force()));
    }
    let (mut onset, mut onset_x) = (f64::NAN, f64::NAN);
    let mut damaged_x = (f64::INFINITY, f64::NEG_INFINITY);
    if let Some(fr) = m.state.fracture.as_ref() {
        for b in (0..m.disc.bonds.len()).filter(|&b| fr.onset_time[b] >= 0.0) {
            let x = 0.5 * (m.disc.de_x0[m.disc.bonds.i[b] as usize].x + m.disc.de_x0[m.disc.bonds.j[b] as usize].x);
            damaged_x = (damaged_x.0.min(x), damaged_x.1.max(x));
        }
        onset = fr.first_onset().expect("the beam cracks by 150 us");
        // x of the first bond to leave the connective state (of those that left it in the
        // first step of damage, the one nearest their centroid: `Model::crack_report`)
        onset_x = m.crack_report().unwrap()[0].onset_position.unwrap()[0];
    }
    Run {
        history,
        damaged_x,
        onset,
        onset_x,
        steps: m.state.steps,
        de: m.disc.counts.de,
        wall: clock.elapsed().as_secs_f64(),
    }
}

/// RMS of the difference of column `c` over the first `n` samples, relative to the reference's
/// peak |value| over them.
fn rms(a: &Run, b: &Run, n: usize, c: fn(&(f64, f64)) -> f64) -> f64 {
    let peak = b.history[..n].iter().map(|v| c(v).abs()).fold(0.0, f64::max);
    let sum: f64 = a.history[..n].iter().zip(&b.history[..n]).map(|(x, y)| (c(x) - c(y)).powi(2)).sum();
    (sum / n as f64).sqrt() / peak
}

#[test]
fn auto_zone_reproduces_whole_glass_de_and_costs_less() {
    let whole = run(DeZone::Whole);
    let auto = run(DeZone::Auto);
    let fe = run(DeZone::None);
    let n_pre = (whole.onset * 1e6).floor() as usize;
    let defl = |v: &(f64, f64)| v.0;
    let force = |v: &(f64, f64)| v.1;
    let peak = |r: &Run, c: fn(&(f64, f64)) -> f64| r.history[..n_pre].iter().map(|v| c(v).abs()).fold(0.0, f64::max);
    println!(
        "whole-glass DE: {} DE, {} steps, {:.1} s; auto zone: {} DE, {} steps, {:.1} s (wall ratio {:.2})",
        whole.de,
        whole.steps,
        whole.wall,
        auto.de,
        auto.steps,
        auto.wall,
        auto.wall / whole.wall
    );
    println!(
        "onset: whole {:.1} us at x = {:.1} mm, auto {:.1} us at x = {:.1} mm",
        whole.onset * 1e6,
        whole.onset_x * 1e3,
        auto.onset * 1e6,
        auto.onset_x * 1e3
    );
    let (d_auto, f_auto) = (rms(&auto, &whole, n_pre, defl), rms(&auto, &whole, n_pre, force));
    let (d_fe, f_fe) = (rms(&fe, &whole, n_pre, defl), rms(&fe, &whole, n_pre, force));
    println!(
        "before the onset, RMS difference from whole-glass DE / its peak: deflection auto {:.2}% (FE only {:.2}%), contact force auto {:.2}% (FE only {:.2}%)",
        d_auto * 100.0,
        d_fe * 100.0,
        f_auto * 100.0,
        f_fe * 100.0
    );
    println!(
        "peaks before the onset: deflection whole {:.4e} auto {:.4e} m, contact force whole {:.0} auto {:.0} N",
        peak(&whole, defl),
        peak(&auto, defl),
        peak(&whole, force),
        peak(&auto, force)
    );
    // Tolerances. Deflection 1% RMS and peak: FE and lattice discretisations of the same beam at
    // r = 1 mm each sit ~0.5% from Euler-Bernoulli on the cantilever (tests/suite/cantilever.rs, the
    // docs/scenes.md), so two of them may differ by ~1%. Contact force 5% RMS, 2% peak: the penalty
    // contact rings at a period of a few us, sampled here every 1 us, and the ringing's phase
    // differs between discretisations (FE only differs from whole-glass DE by ~2% too). Onset 5%:
    // refining r = 1 -> 0.5 mm moves it by 5% (93.6 -> 89.1 us, tests/suite/fracture.rs), the model's
    // own resolution of that time. Place: the beam is symmetric about x = 100 mm, so the place is
    // the first bond's distance from that plane (a bond at 96 or 104 mm is the same result);
    // refining r = 1 -> 0.5 mm moves it by 3 mm (4 -> 1 mm, tests/suite/fracture.rs) and a place is
    // quantized in cells of 2 mm here: two cells, 4 mm, for each run and between them.
    assert!(d_auto < 0.01, "deflection RMS {d_auto}");
    assert!((peak(&auto, defl) / peak(&whole, defl) - 1.0).abs() < 0.01);
    assert!(f_auto < 0.05, "contact force RMS {f_auto}");
    assert!((peak(&auto, force) / peak(&whole, force) - 1.0).abs() < 0.02);
    assert!((auto.onset / whole.onset - 1.0).abs() < 0.05, "onset {} vs {}", auto.onset, whole.onset);
    let from_plane = |x: f64| (x - 0.1).abs();
    let (da, dw) = (from_plane(auto.onset_x), from_plane(whole.onset_x));
    println!("onset distance from the symmetry plane: whole {:.1} mm, auto {:.1} mm", dw * 1e3, da * 1e3);
    let two_cells = 4e-3 * (1.0 + 1e-9);
    assert!(da <= two_cells && dw <= two_cells, "onset {da} / {dw} m from the plane");
    assert!((da - dw).abs() <= two_cells, "onset {da} vs {dw} m from the plane");
    // the auto rule: every bond that left the connective state in the whole-glass run (the crack
    // is through the beam by 134 us) lies inside the auto zone
    let zone = {
        let mut s = Scene::three_point_bending_fracture();
        s.de_radius = 1e-3;
        s.auto_zone().unwrap()
    };
    println!(
        "whole-glass DE: damaged bonds at x = {:.1}-{:.1} mm; auto zone {:.1}-{:.1} mm",
        whole.damaged_x.0 * 1e3,
        whole.damaged_x.1 * 1e3,
        zone.min[0] * 1e3,
        zone.max[0] * 1e3
    );
    assert!(whole.damaged_x.0 >= zone.min[0] && whole.damaged_x.1 <= zone.max[0]);
    // cost: at most the links' 4% more steps (5%), under a third of the DEs
    assert!(
        auto.steps as f64 <= 1.05 * whole.steps as f64 && auto.de * 3 < whole.de,
        "{} / {} steps, {} / {} DE",
        auto.steps,
        whole.steps,
        auto.de,
        whole.de
    );
}
