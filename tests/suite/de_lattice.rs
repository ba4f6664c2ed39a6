//! The 27-sphere lattice with the constants of Eq. (2) reproduces the isotropic continuum, and
//! Eq. (9) gives its stress: under a homogeneous strain eps the energy of the bonds of an
//! interior DE (each bond shared by its two DEs, so counted half) is the energy of its cell,
//! V eps:C:eps/2 with V = 8 r^3, and the averaged stress of an interior DE is C:eps.
//!
//! Tolerance 1e-6 relative, for both: the lattice is linear in the strain up to the geometric
//! terms (the bond direction n = d / |d| turns with the strain), which are a relative
//! correction of the order of the strain, 1e-7 here; the round-off is that of the gaps, 2e-10 m
//! (the strain times the 2 mm bond length) formed from positions ~5e-3 m, i.e.
//! eps |x| / gap = 2.2e-16 x 5e-3 / 2e-10 = 5.5e-9 relative (twice that for the energy,
//! quadratic in the gaps). Measured (printed): energy 6.0e-8, stress 1.1e-7, the geometric
//! terms. A wrong constant of Eq. (2) (or the kind-2 constant not shared
//! among the diagonals of an edge, 5/3 too stiff at nu = 0, see `de::lattice`) is an error of
//! order 1.

use laminated_glass::de::bond::bond_forces;
use laminated_glass::de::stress::von_mises;
use laminated_glass::scene::{DeZone, Material, Scene, SceneError};
use laminated_glass::solver::Model;
use laminated_glass::{Mat3, Vec3};

const R: f64 = 1e-3;

fn lattice_block(nu: f64) -> Model {
    let glass = Material { poissons_ratio: nu, ..Material::GLASS };
    let mut s = Scene::glass_block("lattice block", [10e-3, 10e-3, 10e-3], glass);
    s.de_radius = R;
    s.de_zone = DeZone::Whole;
    s.stress_probe = [5.5e-3, 5.5e-3, 5.5e-3];
    Model::new(&s).unwrap()
}

/// The DE at the centre of the block (5 mm, two cells from every face: none of its bonds is
/// on a surface, where `de::lattice::surface_compensation` changes the constants).
fn central_de(model: &Model) -> usize {
    let c = Vec3::new(5e-3, 5e-3, 5e-3);
    (0..model.disc.de_x0.len())
        .min_by(|&a, &b| (model.disc.de_x0[a] - c).norm().total_cmp(&(model.disc.de_x0[b] - c).norm()))
        .unwrap()
}

/// Applies u = eps X to every DE and returns (energy of the central DE's bonds, each counted
/// half; stress of the probe DE).
fn strained(model: &mut Model, eps: &Mat3) -> (f64, Mat3) {
    for d in 0..model.state.de_x.len() {
        model.state.de_x[d] = model.disc.de_x0[d] + eps * model.disc.de_x0[d];
    }
    model.disc.bonds.accumulate::<true>(
        &model.state.de_x,
        &model.work.de_rot,
        &mut model.work.de_f,
        &mut model.work.de_m,
    );
    let (c, b, x, rot) = (central_de(model), &model.disc.bonds, &model.state.de_x, &model.work.de_rot);
    let mut energy = 0.0;
    let mut count = 0;
    for k in 0..b.len() {
        let (i, j) = (b.i[k] as usize, b.j[k] as usize);
        if i == c || j == c {
            energy += 0.5 * bond_forces(&x[i], &x[j], &rot[i], &rot[j], &b.half[k], b.normal[k], b.shear[k]).energy;
            count += 1;
        }
    }
    // an interior DE has its 6 face (kind 1) and 12 edge (kind 2) neighbours
    assert_eq!(count, 18, "bonds of the central DE");
    (energy, model.probe_stress().unwrap())
}

#[test]
fn homogeneous_strain_reproduces_isotropic_elasticity() {
    let (mut worst_e, mut worst_s): (f64, f64) = (0.0, 0.0);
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
            // V eps:C:eps / 2 = V (lambda tr(eps)^2 + 2 mu eps:eps) / 2
            let cell = 8.0 * R * R * R * 0.5 * sigma.dot(&eps);
            let (energy, stress) = strained(&mut model, &eps);
            let err_e = (energy / cell - 1.0).abs();
            let err_s = (stress - sigma).norm() / sigma.norm();
            worst_e = worst_e.max(err_e);
            worst_s = worst_s.max(err_s);
            assert!(
                err_e < 1e-6,
                "nu = {nu}: bond energy {energy:e} J vs V eps:C:eps/2 {cell:e} J (rel. error {err_e:e})"
            );
            assert!(err_s < 1e-6, "nu = {nu}: Eq. (9) stress {stress} vs C:eps {sigma} (rel. error {err_s:e})");
        }
    }
    println!("worst relative error: energy {worst_e:.2e}, stress {worst_s:.2e}");
}

/// The kind-1 and kind-2 shear springs of Eq. (2) are proportional to 1 - 4 nu: from nu = 0.25
/// on they vanish or turn negative and the lattice loses its shear stiffness, so a scene whose
/// DE ply has nu >= 1/4 is refused by validation, naming the field, the reason and the value.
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

/// Closed form: for a uniaxial stress diag(s, 0, 0) the von Mises stress
/// sqrt(((s1 - s2)^2 + (s2 - s3)^2 + (s3 - s1)^2) / 2 + 3 (shear^2)) is |s|, here for a
/// compression of 3 MPa (the sign must not matter). Tolerance 1e-15 relative, a few ulp
/// (eps = 2.2e-16): the formula is a handful of sums and products and one correctly rounded
/// square root (here every intermediate, 3e6^2 = 9e12 included, is even exactly representable).
#[test]
fn von_mises_of_uniaxial_stress_is_its_magnitude() {
    let s = Mat3::from_diagonal(&Vec3::new(-3.0e6, 0.0, 0.0));
    let vm = von_mises(&s);
    assert!((vm / 3.0e6 - 1.0).abs() < 1e-15, "von Mises {vm:e} Pa of a 3 MPa uniaxial stress");
}

/// The DE rotation's exponential (de::rotation, Eq. 1), moved from the library.
mod rotation {
    use laminated_glass::de::rotation::exp;
    use laminated_glass::Vec3;
    use nalgebra::UnitQuaternion;

    #[test]
    fn the_series_is_the_exponential_to_rounding() {
        for &theta in &[1e-9, 1e-6, 1e-4, 1e-3, 0.999e-2] {
            for axis in [Vec3::x(), Vec3::new(0.3, -0.5, 0.8).normalize()] {
                let w = axis * theta;
                let a = exp(&w);
                let b = UnitQuaternion::from_scaled_axis(w);
                let d = (a.into_inner().coords - b.into_inner().coords).amax();
                assert!(d <= 4.0 * f64::EPSILON, "theta {theta}: differs by {d:e}");
            }
        }
    }
}
