//! Section 4.2, elastic: the three-point bending beam hit by 125 g at 1 m/s (Figs. 14-15), at
//! r = 1.0 mm.
//!
//! (c) The bottom-centre y-displacement over 0-5 ms of the four-point model deviates from the FE
//! model by less (RMS) than the surface-centre model does.
//! (d) The averaged stress of Eq. (9) of the DE at the bottom centre peaks within 10% of the FE
//! element in the same cell (the tolerance: two different discretisations sampling the
//! same cell, 10 cells through the height).
//!
//! Supports are fixed in y here: with blocks in contact the beam leaves them after the
//! rebound, and its rigid flight, sensitive to the last contact chatter, would dominate a
//! 0-5 ms RMS. gamma = 1/mm: at r = 1 mm the paper's 0.013/mm leaves the DE zone's vertical
//! interfaces (at 68% of the peak moment) so compliant that the four-point model is 17% more
//! flexible than FE (docs/validation.md); 1/mm is converged (0.5%) and within the paper's time step.

use lg_testkit as common;

use common::run_until;
use laminated_glass::de::stress::von_mises;
use laminated_glass::scene::{Coupling, DeZone, Scene, SupportMode};
use laminated_glass::solver::Model;

struct Run {
    deflection: Vec<f64>,
    peak_von_mises: f64,
}

fn run(de: bool, coupling: Coupling) -> Run {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    s.support_mode = SupportMode::Fixed;
    s.coupling = coupling;
    s.penalty_scale = 1.0;
    if !de {
        s.de_zone = DeZone::None;
    }
    let mut m = Model::new(&s).unwrap();
    let mut out = Run { deflection: vec![], peak_von_mises: 0.0 };
    let mut next = 0.0;
    run_until(&mut m, 5e-3, |m| {
        if m.state.time >= next {
            out.deflection.push(m.deflection());
            out.peak_von_mises = out.peak_von_mises.max(von_mises(&m.probe_stress().unwrap()));
            next += 5e-6;
        }
    });
    out
}

fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    (a.iter().zip(b).take(n).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n as f64).sqrt()
}

#[test]
fn four_point_beats_surface_centre_and_de_stress_matches_fe() {
    let (fe, fp, sc) = std::thread::scope(|s| {
        let fe = s.spawn(|| run(false, Coupling::FourPoint));
        let fp = s.spawn(|| run(true, Coupling::FourPoint));
        let sc = run(true, Coupling::SurfaceCenter);
        (fe.join().unwrap(), fp.join().unwrap(), sc)
    });
    let scale = fe.deflection.iter().map(|d| d.abs()).fold(0.0, f64::max);
    let (rms_fp, rms_sc) =
        (rms_difference(&fp.deflection, &fe.deflection), rms_difference(&sc.deflection, &fe.deflection));
    println!("RMS deviation from FE over 0-5 ms: four-point {rms_fp:.3e} m, surface-centre {rms_sc:.3e} m (peak |u| {scale:.3e} m)");
    assert!(rms_fp < rms_sc, "four-point {rms_fp:e} is not closer to FE than surface-centre {rms_sc:e}");
    let ratio = fp.peak_von_mises / fe.peak_von_mises;
    println!(
        "peak von Mises at the bottom centre: DE {:.4e} Pa, FE {:.4e} Pa (ratio {ratio:.4})",
        fp.peak_von_mises, fe.peak_von_mises
    );
    assert!((ratio - 1.0).abs() < 0.10, "DE stress peak off by {:.1}%", (ratio - 1.0) * 100.0);
}
