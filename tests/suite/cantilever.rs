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

use lg_testkit as common;

use common::euler_bernoulli::Cantilever;
use common::run_until;
use laminated_glass::scene::{DeZone, Scene};
use laminated_glass::solver::Model;

const R: f64 = 1e-3;
/// gamma for (a): the smallest value of the sweep in (b) that is converged to 1% at r = 1 mm.
/// At the paper's 0.015 the four-point model is still 4% more flexible (see docs/validation.md).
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
        if next < 3 && m.state.time >= (next + 1) as f64 * 1e-3 - 0.5 * m.dt {
            h.at[next] = d;
            next += 1;
        }
    });
    h
}

/// The Euler-Bernoulli modal reference (`common::euler_bernoulli`), itself checked against
/// closed forms before it is used.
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
    // the series has converged: 5 more modes change the peak by < 0.1% (the static parts of
    // the modal terms fall as 1 / (beta_n L)^4, the whole tail beyond 10 modes is 4e-5 of the
    // sum, below)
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
    // The series holds the static solution: a ramp slow against every period (t0 = 100 s,
    // 1/(w_1 t0) = 2e-6) ends at the static deflection, P a^2 (3L - a) / (6 EI) at the tip for
    // the load at a, and P L^3 / (3 EI) for the load at the tip (written out here). Tolerance
    // 1e-4: the 10-mode truncation of the static series, whose tail for the tip load is
    // sum_{n > 10} 4 / (beta_n L)^4 = 1.4e-5 against the sum 1/3, i.e. 4.1e-5 (measured -4.0e-5
    // at the tip, -1.0e-5 for the load at a), plus the dynamic remainder sin(w t0) / (w t0)
    // <= 2e-6. A wrong mode shape, root or normalisation is an error of order 1.
    let st = eb.static_deflection(s.length);
    let slow = Cantilever { rise_time: 100.0, ..eb };
    let quasi_static = slow.deflection(s.length, 100.0);
    let ei = eb.youngs_modulus * eb.width * eb.height.powi(3) / 12.0;
    let tip = Cantilever { load_position: s.length, ..slow };
    let tip_formula = p.peak * s.length.powi(3) / (3.0 * ei);
    println!(
        "modal series, slow ramp: load at a {:+.2e}, at the tip {:+.2e} from the static formulas",
        quasi_static / st - 1.0,
        tip.deflection(s.length, 100.0) / tip_formula - 1.0
    );
    assert!((quasi_static / st - 1.0).abs() < 1e-4, "static {st}, slow ramp {quasi_static}");
    assert!((tip.deflection(s.length, 100.0) / tip_formula - 1.0).abs() < 1e-4, "P L^3 / 3EI = {tip_formula}");
    // The dynamic peak of the 2 ms ramp: after a ramp of rise time t0 a mode of frequency w
    // oscillates about its static value with the amplitude |sin(w t0 / 2)| / (w t0 / 2) of it
    // (the ramp's dynamic load factor), and the 2 ms after the ramp are more than the first
    // period, so the peak lies between the static value and (1 + 2 / (w_1 t0)) times it (the
    // tip's modal contributions all share the sign of the first, whose bound is the largest):
    // 1.2172 for w_1 t0 = 9.2; measured 1.2100, the first mode's own factor being 1.216.
    let bound = 1.0 + 2.0 / (eb.omega(1) * p.rise_time);
    println!("dynamic peak {peak:.4e} m = {:.4} x static, bound {bound:.4}", peak / st);
    assert!(peak / st >= 1.0 && peak / st <= bound, "static {st}, peak {peak}, bound {bound} x static");
    History { at, peak }
}

/// (a) The tip deflection at 1, 2 and 3 ms and its peak, for DE layers of 0 (FE only) to 6 mm
/// at the converged gamma, against the Euler-Bernoulli modal solution: within 3% (module doc;
/// measured 1.5% at worst).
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

/// Fig. 9: the peak tip deflection of the cantilever with a 2 mm DE layer converges, as the
/// penalty scale gamma of the four-point links grows, to that of the same beam in FE only (the
/// reference: the same mesh without the coupling), to within 1% at gamma = 0.1/mm.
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
    // Over four decades the error falls to within 1% at 0.1/mm (Fig. 9; measured 0.41%).
    // (Stiffer still, the links hold each interface face rigid with its DE, the paper's remark
    // in 3.2: at 1/mm the model is a few per cent too stiff at r = 1 mm; the table of docs/validation.md
    // `Convergence in gamma` shows it.)
    // Rate: the links are springs in series with the beam, so their extra compliance, and with
    // it the error, is proportional to 1/gamma once it is small: 10x per decade. The measured
    // factors (docs/validation.md's table, printed here) are 2.4x (1e-5 -> 1e-4), 7.3x, 6.4x and 12.8x. As
    // gamma -> 0 the error tends to the finite one of two FE layers sliding freely on the DE
    // layer, so the first decade only has to decrease; the last three must fall by 3x or more,
    // i.e. at least half the asymptotic order 1 on the log scale (10^0.5 = 3.2), which leaves the
    // pre-asymptotic decades (6.4x) a factor 2 of margin and fails if the coupling stops
    // converging.
    for k in 0..errors.len() - 1 {
        let factor = if k == 0 { 1.0 } else { 3.0 };
        assert!(errors[k + 1] < errors[k] / factor, "no convergence between decades {k} and {}: {errors:?}", k + 1);
    }
    assert!(errors[4] < 0.01, "not converged at gamma = 0.1/mm: {errors:?}");
}
