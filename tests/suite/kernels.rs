//! The vectorised kernels against the scalar reference kernels they replace, on every
//! instruction set this host runs: the FE box kernel against the element-by-element hexahedron,
//! the bond kernel (strided and gathered blocks, struct-of-arrays copies) against
//! `bond::bond_forces` bond by bond, on a lattice that is deformed and whose DEs are turned by
//! different rotations (so that every column of every rotation enters), with the zone's surface
//! and the DE/FE interface in it; the FE kernel also on a graded laminated plate, whose thousands
//! of element kinds make the schedule's large chunks and partly filled blocks.
//!
//! Tolerance: both evaluate the same expressions from the same positions, in another order and
//! with fused multiply-adds, so their strains (differences of positions |x| ~ 0.1 m) differ by
//! a few roundings of a position, eps |x| (eps = 2.2e-16), and their forces by the stiffness
//! of a cell times that, k eps |x| with k = E h (E of the glass, h = 2r: the bond's k_n and the
//! element's stiffness are of that order), 1.5e-9 N here; allowed: 100 such roundings,
//! 1.5e-7 N (measured, printed: ~1). Energies: 1e-11 relative (a sum of positive terms;
//! measured ~1e-14). A lane read from the wrong DE, a wrong rotation column or a force added
//! twice is an error of the order of the forces themselves, 1-1e4 N.

use laminated_glass::de::bond_kernel::LatticeScratch;
use laminated_glass::exec::simd::Isa;
use laminated_glass::scene::Scene;
use lg_testkit as common;

use laminated_glass::solver::Model;
use laminated_glass::Vec3;
use nalgebra::Rotation3;

/// A deformed three-point bending model at r = 1 mm (after 300 steps of the impact), its DEs
/// turned by rotations up to 0.05 rad about varying axes.
fn deformed() -> Model {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    for _ in 0..300 {
        m.step();
    }
    for (d, r) in m.work.de_rot.iter_mut().enumerate() {
        let a = d as f64;
        let axis = Vec3::new((0.37 * a).sin(), (0.71 * a).cos(), (1.3 * a).sin() + 0.2);
        *r = Rotation3::from_scaled_axis(axis * 0.05 / axis.norm().max(1e-3)).into_inner() * *r;
    }
    m
}

/// Largest difference, N (or N m), and the largest reference value.
fn worst(a: &[Vec3], b: &[Vec3]) -> (f64, f64) {
    let scale = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let err = a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
    (err, scale)
}

/// The forces of a few roundings of a position: k eps |x|, N, with k = E h (see the module doc).
fn rounding_force(m: &Model, x: &[Vec3]) -> f64 {
    let glass = m.scene.plies[0].material.youngs_modulus;
    let far = x.iter().map(|v| v.amax()).fold(0.0, f64::max);
    glass * 2.0 * m.scene.de_radius * f64::EPSILON * far
}

#[test]
fn bond_kernel_matches_the_bond_by_bond_reference_on_every_instruction_set() {
    let m = deformed();
    for isa in Isa::available() {
        let mut bonds = m.disc.bonds.clone();
        bonds.schedule(isa);
        let s = &bonds.schedule;
        let strided = s.blocks.iter().filter(|b| b.strided).count();
        assert!(strided > 0 && strided < s.blocks.len(), "{isa:?}: both kinds of block are exercised");
        let n = m.state.de_x.len();
        let (mut f, mut mo, mut fr, mut mr) =
            (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n], vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
        let mut scratch = LatticeScratch::default();
        let e =
            bonds.accumulate_on::<true>(None, &m.state.de_x, &m.work.de_rot, &mut f, &mut mo, &mut [], &mut scratch);
        let er = bonds.accumulate_reference::<true>(&m.state.de_x, &m.work.de_rot, &mut fr, &mut mr);
        let (ef, sf) = worst(&f, &fr);
        let (em, sm) = worst(&mo, &mr);
        let tol = 100.0 * rounding_force(&m, &m.state.de_x);
        println!(
            "{isa:?}: {strided} of {} blocks strided; force {:.1} roundings (of forces up to {sf:.2e} N), moment {:.1} (x r; up to {sm:.2e} N m), energy {:.1e}",
            s.blocks.len(),
            100.0 * ef / tol,
            100.0 * em / (tol * m.scene.de_radius),
            (e - er).abs() / er
        );
        assert!(sf > 1.0 && ef < tol && em < tol * m.scene.de_radius, "{isa:?}: force {ef:.1e} N, moment {em:.1e} N m");
        assert!((e - er).abs() <= 1e-11 * er, "{isa:?}: energy {e} vs {er}");
        // a second evaluation into the same scratch adds the same again
        bonds.accumulate_on::<false>(None, &m.state.de_x, &m.work.de_rot, &mut f, &mut mo, &mut [], &mut scratch);
        let twice: Vec<Vec3> = fr.iter().map(|v| v * 2.0).collect();
        assert!(worst(&f, &twice).0 < 2.0 * tol, "{isa:?}: the scratch is zeroed between evaluations");
    }
}

/// A graded laminated plate (30 x 24 mm, a non-conforming DE zone, one layer per ply: many
/// element kinds, so the FE schedule's large chunks and partly filled blocks), its nodes moved
/// off the reference by a smooth field of 1e-4 of the plate's size.
fn graded() -> Model {
    let mut m = Model::new(&common::plates::laminated_plate()).unwrap();
    for x in &mut m.state.node_x {
        let d = Vec3::new((97.0 * x.y).sin(), (131.0 * x.z).cos(), (173.0 * x.x).sin()) * 3e-6;
        *x += d;
    }
    m
}

#[test]
fn fe_kernel_matches_the_element_by_element_reference_on_every_instruction_set() {
    for (name, m) in [("three-point bending", deformed()), ("graded plate", graded())] {
        fe_kernel_against_the_reference(name, &m);
    }
}

fn fe_kernel_against_the_reference(name: &str, m: &Model) {
    let n = m.state.node_x.len();
    for isa in Isa::available() {
        let mut hexes = m.disc.hexes.clone();
        hexes.schedule(isa);
        let (mut f, mut fr) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
        let e = hexes.accumulate::<true>(&m.state.node_x, &mut f);
        let er = hexes.accumulate_reference::<true>(&m.state.node_x, &mut fr);
        let (ef, sf) = worst(&f, &fr);
        let tol = 100.0 * rounding_force(m, &m.state.node_x);
        println!(
            "{name}, {isa:?}: force {:.1} roundings (of forces up to {sf:.2e} N), energy {:.1e}",
            100.0 * ef / tol,
            (e - er).abs() / er
        );
        assert!(sf > 1.0 && ef < tol, "{name}, {isa:?}: force {ef:.1e} N");
        assert!((e - er).abs() <= 1e-11 * er, "{name}, {isa:?}: energy {e} vs {er}");
    }
}
