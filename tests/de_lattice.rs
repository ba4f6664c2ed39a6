//! The 27-sphere lattice with the constants of Eq. (2) reproduces the isotropic continuum, and
//! Eq. (9) gives its stress: under a homogeneous strain the energy of an interior cell is
//! V eps:C:eps/2 and the averaged stress of an interior DE is C:eps, both exactly (the lattice
//! is linear in the strain up to the geometric terms, which are second order: the strain is
//! 1e-7, so the relative tolerance 1e-6 covers them with margin).

use laminated_glass::de::stress::von_mises;
use laminated_glass::scene::{DeZone, Material, Scene, SceneError};
use laminated_glass::solver::Model;
use laminated_glass::{Mat3, Vec3};

fn lattice_block(nu: f64) -> Model {
    let glass = Material { poissons_ratio: nu, ..Material::GLASS };
    let mut s = Scene::glass_block("lattice block", [10e-3, 10e-3, 10e-3], glass);
    s.de_radius = 1e-3;
    s.de_zone = DeZone::Whole;
    s.stress_probe = [5.5e-3, 5.5e-3, 5.5e-3];
    Model::new(&s).unwrap()
}

/// Applies u = eps X to every DE and returns (energy of the bonds, stress of the probe DE).
fn strained(model: &mut Model, eps: &Mat3) -> (f64, Mat3) {
    for d in 0..model.de_x.len() {
        model.de_x[d] = model.de_x0[d] + eps * model.de_x0[d];
    }
    let e = model.bonds.accumulate::<true>(&model.de_x, &model.de_rot, &mut model.de_f, &mut model.de_m);
    (e, model.probe_stress().unwrap())
}

#[test]
fn homogeneous_strain_reproduces_isotropic_elasticity() {
    for nu in [0.0, 0.1, 0.2, 0.24] {
        let mut model = lattice_block(nu);
        let mat = model.scene.plies[0].material;
        let (lambda, mu) = (mat.lame_lambda(), mat.shear_modulus());
        let h = 1e-7;
        let cases = [
            Mat3::new(h, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Mat3::new(h, 0.0, 0.0, 0.0, h, 0.0, 0.0, 0.0, 0.0),
            Mat3::new(0.0, h, 0.0, h, 0.0, 0.0, 0.0, 0.0, 0.0),
            Mat3::new(0.3 * h, -0.2 * h, 0.5 * h, -0.2 * h, -0.7 * h, 0.1 * h, 0.5 * h, 0.1 * h, 0.4 * h),
        ];
        for eps in cases {
            let sigma = Mat3::identity() * (lambda * eps.trace()) + eps * (2.0 * mu);
            let (_, stress) = strained(&mut model, &eps);
            let err = (stress - sigma).norm() / sigma.norm();
            assert!(err < 1e-6, "nu = {nu}: Eq. (9) stress {stress} vs C:eps {sigma} (rel. error {err:e})");
        }
    }
}

#[test]
fn de_material_with_nu_at_least_a_quarter_is_rejected() {
    let mut s = Scene::three_point_bending();
    s.plies[0].material.poissons_ratio = 0.25;
    match s.validate() {
        Err(SceneError::Invalid { field, allowed, .. }) => {
            assert_eq!(field, "plies[0].material.poissons_ratio");
            assert!(allowed.contains("1 - 4 nu"), "message explains why: {allowed}");
        }
        other => panic!("expected a validation error, got {other:?}"),
    }
    let msg = s.validate().unwrap_err().to_string();
    assert!(msg.contains("0.25") || msg.contains("2.5e-1") || msg.contains("2.5000000000000000e-1"), "{msg}");
}

#[test]
fn von_mises_of_uniaxial_stress_is_its_magnitude() {
    let s = Mat3::from_diagonal(&Vec3::new(-3.0e6, 0.0, 0.0));
    assert!((von_mises(&s) - 3.0e6).abs() < 1e-6);
}
