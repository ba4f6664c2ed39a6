//! Section 4.1: the cantilever under a ramped load against the Euler-Bernoulli modal solution
//! (a) and the convergence of the four-point coupling in the penalty scale gamma (b, Fig. 9).
//!
//! The suite runs r = 1.0 mm (6 cells through the 12 mm height) to stay within its time budget;
//! `cargo run --release --example cantilever_validation -- --radius 0.5e-3` prints the same
//! table at the paper's r = 0.5 mm.
//!
//! Tolerance 3% (the issue's): Euler-Bernoulli neglects shear deformation (0.7% of the static tip
//! deflection for h/L = 0.1, more in the higher modes), the clamp's restraint of the Poisson
//! contraction and the load's offset from the axis, so a converged 3D model sits 0-1% from it;
//! the rest is left for the discretisation and the interface.

mod common;

use common::euler_bernoulli::Cantilever;
use common::run_until;
use laminated_glass::scene::{DeZone, Scene};
use laminated_glass::solver::Model;

const R: f64 = 1e-3;
/// gamma for (a): the smallest value of the sweep in (b) that is converged to 1% at r = 1 mm.
/// At the paper's 0.015 the four-point model is still 4% more flexible (see the README).
const GAMMA_CONVERGED: f64 = 0.1;

struct History {
    at: [f64; 3],
    peak: f64,
}

fn run(scene: &Scene) -> History {
    let mut m = Model::new(scene).unwrap();
    let mut h = History { at: [0.0; 3], peak: 0.0 };
    let mut next = 0;
    run_until(&mut m, 4e-3, |m| {
        let d = m.deflection();
        if d.abs() > h.peak.abs() {
            h.peak = d;
        }
        if next < 3 && m.time >= (next + 1) as f64 * 1e-3 - 0.5 * m.dt {
            h.at[next] = d;
            next += 1;
        }
    });
    h
}

fn reference() -> History {
    let s = Scene::cantilever(0.0);
    let p = s.force_patch.clone().unwrap();
    let eb = Cantilever {
        length: s.length,
        height: s.thickness(),
        width: s.width,
        youngs_modulus: s.plies[0].material.youngs_modulus,
        density: s.plies[0].material.density,
        load_position: p.x,
        peak_load: p.peak,
        rise_time: p.rise_time,
        modes: 10,
    };
    // the series has converged: 5 more modes change the peak by < 0.1%
    let more = Cantilever { modes: 15, ..eb };
    let at = [1e-3, 2e-3, 3e-3].map(|t| eb.deflection(s.length, t));
    let mut peak: f64 = 0.0;
    let mut peak15: f64 = 0.0;
    for i in 0..=4000 {
        let t = i as f64 * 1e-6;
        let (d, d15) = (eb.deflection(s.length, t), more.deflection(s.length, t));
        if d.abs() > peak.abs() {
            peak = d;
        }
        if d15.abs() > peak15.abs() {
            peak15 = d15;
        }
    }
    assert!((peak15 / peak - 1.0).abs() < 1e-3);
    // and it holds the static solution: the load is held after 2 ms, so the tip oscillates about
    // P a^2 (3L - a) / (6 EI)
    let st = eb.static_deflection(s.length);
    assert!((0.5 * (peak + 0.0) / st - 1.0).abs() < 0.5, "static {st}, peak {peak}");
    History { at, peak }
}

#[test]
fn cantilever_deflection_matches_euler_bernoulli() {
    let eb = reference();
    let mut worst: f64 = 0.0;
    for w in [0.0, 2e-3, 4e-3, 6e-3] {
        let mut s = Scene::cantilever(w);
        s.de_radius = R;
        s.penalty_scale = GAMMA_CONVERGED;
        let h = run(&s);
        let errs =
            [h.at[0] / eb.at[0] - 1.0, h.at[1] / eb.at[1] - 1.0, h.at[2] / eb.at[2] - 1.0, h.peak / eb.peak - 1.0];
        println!(
            "w = {} mm: u_A / u_EB - 1 at 1, 2, 3 ms and peak: {:+.2}% {:+.2}% {:+.2}% {:+.2}%",
            w * 1e3,
            errs[0] * 100.0,
            errs[1] * 100.0,
            errs[2] * 100.0,
            errs[3] * 100.0
        );
        for e in errs {
            worst = worst.max(e.abs());
        }
    }
    assert!(worst < 0.03, "worst deviation from Euler-Bernoulli {:.2}%", worst * 100.0);
}

#[test]
fn four_point_coupling_converges_in_the_penalty_scale() {
    let mut fe = Scene::cantilever(0.0);
    fe.de_radius = R;
    let reference = run(&fe).peak;
    let mut errors = vec![];
    println!("| gamma (1/mm) | peak u_A (mm) | vs FE only |");
    for gamma in [1e-5, 1e-4, 1e-3, 1e-2, 1e-1] {
        let mut s = Scene::cantilever(2e-3);
        s.de_radius = R;
        s.penalty_scale = gamma;
        assert!(matches!(s.de_zone, DeZone::Box { .. }));
        let peak = run(&s).peak;
        let e = peak / reference - 1.0;
        println!("| {gamma:e} | {:.4} | {:+.2}% |", peak * 1e3, e * 100.0);
        errors.push(e.abs());
    }
    // Over four decades the error falls to within 1% at 0.1/mm (Fig. 9). (Stiffer still, the links hold each interface face rigid with its DE, the
    // paper's remark in 3.2: at 1/mm the model is a few per cent too stiff at r = 1 mm; the
    // README's table shows it.)
    // As gamma -> 0 the error tends to the finite one of two FE layers sliding freely on the DE
    // layer, so the first decade only has to decrease; the last three fall by 3x or more.
    for k in 0..errors.len() - 1 {
        let factor = if k == 0 { 1.0 } else { 3.0 };
        assert!(errors[k + 1] < errors[k] / factor, "no convergence between decades {k} and {}: {errors:?}", k + 1);
    }
    assert!(errors[4] < 0.01, "not converged at gamma = 0.1/mm: {errors:?}");
}
