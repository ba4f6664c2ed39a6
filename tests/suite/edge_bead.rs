//! The elastic edge bead against the closed form of a rigid body on springs: a stiff square
//! block on beads along its four edges, loaded suddenly at its centre by F, bounces about the
//! static deflection F / K at omega = sqrt(K / M), K = k_n (4 a - 4 w) the beads' total normal
//! stiffness (strips of width w, the corner squares counted once), M the block's mass.
//!
//! The block is made near-rigid (E = 1e13 Pa, 20 mm thick): its own bending under the load
//! adds w_b / (F / K) = K alpha a^2 / D = 2e-4 to the static deflection (alpha = 0.0116,
//! Timoshenko's simply supported coefficient, an upper bound for a block held along its whole
//! edge strips), and its first bending mode is 12x the bounce frequency, which shifts the bounce
//! by about (1/12)^2 / 2 = 0.4% at most. Bounds: 0.5% on the period (that shift), 0.1% on the
//! static deflection (5x the bending; the load rises over 1e-3 of a period, which leaves the
//! mean of the bounce unchanged). Measured: +3.2e-4 and +3.1e-5.

use laminated_glass::scene::{Bead, EdgeSupport, EdgeSupports, FeMesh, ForcePatch, Material, Scene};
use laminated_glass::solver::Model;
use std::f64::consts::PI;

#[test]
fn a_rigid_block_on_beads_bounces_at_the_closed_form_frequency() {
    let (a, t, force) = (0.2, 0.02, 1000.0);
    let glassy = Material { youngs_modulus: 1e13, ..Material::GLASS };
    let mut s = Scene::glass_block("bead_block", [a, t, a], glassy);
    s.fe_mesh = Some(FeMesh { fine_size: Some(0.01), max_size: Some(0.01), ..FeMesh::default() });
    s.edges = EdgeSupports::all(EdgeSupport::Bead);
    s.bead = Bead::DEFAULT;
    s.probe = [0.5 * a, 0.0, 0.5 * a];
    s.stress_probe = s.probe;
    let (k, w) = (s.bead.normal_stiffness, s.bead.width);
    let stiffness = k * (4.0 * a - 4.0 * w);
    let mass = glassy.density * a * a * t;
    let omega = (stiffness / mass).sqrt();
    let period = 2.0 * PI / omega;
    s.force_patch =
        Some(ForcePatch { x: 0.5 * a, z: None, size: Some([0.02, 0.02]), peak: -force, rise_time: 1e-3 * period });
    let mut m = Model::new(&s).unwrap();
    m.set_threads(0).unwrap();
    let total = m.disc.supports.bead.total_stiffness();
    assert!((total.y / stiffness - 1.0).abs() < 1e-12, "bead springs {} N/m, closed form {stiffness}", total.y);

    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    let mut trace = vec![];
    let e0 = {
        m.step_with_energy();
        m.state.energy.balance()
    };
    while m.state.time < 3.0 * period {
        m.step();
        let u = m.deflection();
        (lo, hi) = (lo.min(u), hi.max(u));
        trace.push((m.state.time, u));
    }
    m.step_with_energy();
    let drift = (m.state.energy.balance() - e0).abs();
    let mean = 0.5 * (lo + hi);
    let static_deflection = -force / stiffness;
    println!(
        "K = {stiffness:.4e} N/m, M = {mass} kg: mean deflection {mean:.6e} m against F/K = {static_deflection:.6e} m ({:+.3e})",
        mean / static_deflection - 1.0
    );
    assert!((mean / static_deflection - 1.0).abs() < 1e-3);
    // crossings of the mean at (k - 1/2) T / 2
    let mut crossings = vec![];
    for p in trace.windows(2) {
        let (a0, a1) = (p[0].1 - mean, p[1].1 - mean);
        if (a0 > 0.0) != (a1 > 0.0) {
            crossings.push(p[0].0 + (p[1].0 - p[0].0) * a0 / (a0 - a1));
        }
    }
    assert!(crossings.len() >= 5, "{} crossings", crossings.len());
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    println!(
        "period {:.6e} s against 2 pi sqrt(M/K) = {period:.6e} s ({:+.3e}); energy balance drift {drift:.2e} J of {:.2e} J work",
        2.0 * half,
        2.0 * half / period - 1.0,
        force * 2.0 * static_deflection.abs()
    );
    assert!((2.0 * half / period - 1.0).abs() < 5e-3);
    // the bead's energy is in the balance: a linear run keeps it to round-off of the work
    assert!(drift < 1e-6 * force * static_deflection.abs(), "drift {drift:e} J");
}

/// The edge bead's lumped springs (contact::edge_bead), moved from the library.
mod lumped_areas {
    use laminated_glass::contact::edge_bead::EdgeBead;
    use laminated_glass::Vec3;

    /// The lumped areas of a strip add up to the strip's area, whatever lines cut it, and the
    /// corner square of two strips is counted once.
    #[test]
    fn lumped_areas_sum_to_the_strips() {
        let xs = [0.0, 0.003, 0.01, 0.025, 0.05, 0.1];
        let zs = [0.0, 0.007, 0.02, 0.06];
        let k = Vec3::new(1.0, 2.0, 3.0);
        let w = 0.012;
        let strips = [[0.0, w, 0.0, 0.06], [0.0, 0.1, 0.0, w]];
        let id = |i: usize, k: usize| Some((i * 10 + k) as u32);
        let bead = EdgeBead::build(&xs, &zs, &strips, k, id);
        let area = w * 0.06 + w * 0.1 - w * w;
        let total = bead.total_stiffness();
        for d in 0..3 {
            assert!((total[d] / k[d] - area).abs() < 1e-15, "{} vs {area}", total[d] / k[d]);
        }
        // first moment: a strip's lumped springs carry its centroid (bilinear N reproduce x)
        let one = EdgeBead::build(&xs, &zs, &strips[..1], k, id);
        let moment: f64 = one.nodes.iter().zip(&one.stiffness).map(|(&n, k)| xs[n as usize / 10] * k.x).sum();
        assert!((moment / (w * 0.06) - 0.5 * w).abs() < 1e-15);
    }
}
