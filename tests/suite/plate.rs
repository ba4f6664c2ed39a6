//! Plates on the graded, layered FE mesh against closed forms of Kirchhoff plate theory (issue
//! 12, item 5): the centre deflection of a simply supported square plate under a central load
//! (Navier's double series, which gives Timoshenko's tabulated coefficient), and the first
//! natural frequencies of a simply supported and of a clamped square plate. The plates are thin
//! (a / t = 50-100), so the 3D solid's transverse shear and rotary inertia, which Kirchhoff's
//! theory leaves out, move the results by (t / a)^2-order amounts, a few 0.1% at most.

use lg_testkit as common;

use common::plate_theory::{self, navier_centre_deflection};
use common::plates::{central_load, first_frequency, plate, static_deflection};

use laminated_glass::scene::{DeZone, EdgeSupport, Material, Ply};
use laminated_glass::solver::Model;
use std::f64::consts::PI;

const GLASS: Material = Material::GLASS;

fn rigidity(t: f64) -> f64 {
    plate_theory::rigidity(GLASS.youngs_modulus, GLASS.poissons_ratio, t)
}

#[test]
fn a_simply_supported_plate_central_load_within_2_percent_of_navier() {
    let (a, t, c, p) = (0.2, 2e-3, 2e-3, 1.0);
    let d = rigidity(t);
    let exact = navier_centre_deflection(p, a, c, d);
    // the series for a small patch tends to Timoshenko's point-load coefficient 0.01160 (Table
    // 23, b/a = 1): the check that it is summed right (the patch lowers it by ~(c/a)^2 log)
    let alpha = exact * d / (p * a * a);
    assert!((alpha - plate_theory::POINT_LOAD_ALPHA).abs() < 0.0002, "alpha = {alpha}");
    let omega1 = plate_theory::first_frequency(plate_theory::SIMPLY_SUPPORTED_LAMBDA2, a, d, GLASS.density, t);
    let w = -static_deflection(central_load(plate(a, t, 8e-3, EdgeSupport::SimplySupported), p, c), omega1);
    println!("SS plate, FE: w = {w:.5e} m, Navier {exact:.5e} m: {:+.3}%", 100.0 * (w / exact - 1.0));
    // 2%: the bound; the 3D solid's shear deflection adds ~0.1% at a / t = 100
    assert!((w / exact - 1.0).abs() < 0.02);
}

#[test]
fn b_simply_supported_plate_with_a_non_conforming_de_zone_within_2_percent() {
    // one FE layer; r = 0.34 mm rounds to 1/3 mm (3 DE layers fill it) and the 1 mm fine size to
    // 4/3 mm (2 DE cells): every FE face against the zone holds 2 x 3 or 2 x 2 DE faces, and most
    // DE face corners lie inside an FE face or edge
    let (a, t, c, p) = (0.2, 2e-3, 2e-3, 1.0);
    let d = rigidity(t);
    let exact = navier_centre_deflection(p, a, c, d);
    let mut s = central_load(plate(a, t, 8e-3, EdgeSupport::SimplySupported), p, c);
    s.de_radius = 0.34e-3;
    let fe = s.fe_mesh.as_mut().unwrap();
    fe.fine_size = Some(1e-3);
    fe.layers = vec![1];
    s.de_zone = DeZone::Auto;
    let m = Model::new(&s).unwrap();
    assert!((m.scene.de_radius - t / 6.0).abs() < 1e-15, "r = {:e}", m.scene.de_radius);
    assert!(m.disc.face_point.len() > m.disc.four_point.len(), "{} face-point links", m.disc.face_point.len());
    let omega1 = plate_theory::first_frequency(plate_theory::SIMPLY_SUPPORTED_LAMBDA2, a, d, GLASS.density, t);
    let w = -static_deflection(s, omega1);
    println!(
        "SS plate, DE zone of {} DEs, {} face-point and {} node links: w = {w:.5e} m, Navier {exact:.5e} m: {:+.3}%",
        m.disc.counts.de,
        m.disc.face_point.len(),
        m.disc.four_point.len(),
        100.0 * (w / exact - 1.0)
    );
    assert!((w / exact - 1.0).abs() < 0.02);
}

#[test]
fn c_first_frequencies_of_simply_supported_and_clamped_plates_within_1_percent() {
    let (a, t) = (0.1, 2e-3);
    let d = rigidity(t);
    // Kirchhoff: lambda^2 = 2 pi^2 exactly for the simply supported square plate, 35.992 for the
    // clamped one (Leissa 1973)
    for (edges, lambda2, shape) in [
        (
            EdgeSupport::SimplySupported,
            plate_theory::SIMPLY_SUPPORTED_LAMBDA2,
            &(|x: f64, z: f64| (PI * x).sin() * (PI * z).sin()) as &dyn Fn(f64, f64) -> f64,
        ),
        (EdgeSupport::Clamped, plate_theory::CLAMPED_LAMBDA2, &|x: f64, z: f64| {
            (1.0 - (2.0 * PI * x).cos()) * (1.0 - (2.0 * PI * z).cos())
        }),
    ] {
        let exact = plate_theory::first_frequency(lambda2, a, d, GLASS.density, t);
        let s = plate(a, t, 4e-3, edges);
        let omega = first_frequency(&s, shape, exact, 3.0);
        println!("{edges:?}: omega_1 = {omega:.1} rad/s, Kirchhoff {exact:.1}: {:+.3}%", 100.0 * (omega / exact - 1.0));
        // 1%: the bound; shear and rotary inertia lower the 3D plate's by ~0.13% at
        // a/t = 50 (Mindlin's first-order correction), lumped masses and 4 mm elements by ~0.5%
        assert!((omega / exact - 1.0).abs() < 0.01);
    }
}

#[test]
fn d_laminated_plate_between_its_two_exact_limits_within_2_percent() {
    // glass 2.1 / interlayer 0.76 / glass 2.1 mm, 200 mm square, simply supported, 1 N on the
    // central 2 x 2 mm of the top ply:
    // * shear modulus -> 0 (G = 1 kPa, bulk modulus 1 GPa: the interlayer keeps the plies
    //   together through the thickness and couples nothing in shear): two plies bending alone
    //   under a shared load, w = Navier with 2 D(2.1 mm);
    // * shear modulus as large as the glass's (the interlayer of glass): one 4.96 mm plate.
    let (a, c, p) = (0.2, 2e-3, 1.0);
    let (tg, ti) = (2.1e-3, 0.76e-3);
    let (g, k) = (1e3, 1e9);
    let soft = Material {
        density: Material::PVB.density,
        youngs_modulus: 9.0 * k * g / (3.0 * k + g),
        poissons_ratio: (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g)),
    };
    for (name, interlayer, d) in
        [("G -> 0: two plies", soft, 2.0 * rigidity(tg)), ("G -> G_glass: monolithic", GLASS, rigidity(2.0 * tg + ti))]
    {
        let mut s = plate(a, 2.0 * tg + ti, 8e-3, EdgeSupport::SimplySupported);
        s.plies = vec![
            Ply { thickness: tg, material: GLASS, glass: true, visco_hyperelastic: None, tin_side: Default::default() },
            Ply {
                thickness: ti,
                material: interlayer,
                glass: false,
                visco_hyperelastic: None,
                tin_side: Default::default(),
            },
            Ply { thickness: tg, material: GLASS, glass: true, visco_hyperelastic: None, tin_side: Default::default() },
        ];
        s.probe = [0.5 * a, 0.5 * tg, 0.5 * a];
        let exact = navier_centre_deflection(p, a, c, d);
        let mass = GLASS.density * 2.0 * tg + interlayer.density * ti;
        let omega1 = 2.0 * PI * PI / (a * a) * (d / mass).sqrt();
        let w = -static_deflection(central_load(s, p, c), omega1);
        println!(
            "laminated, {name}: w = {w:.5e} m (lower ply's mid-plane), Navier {exact:.5e} m: {:+.3}%",
            100.0 * (w / exact - 1.0)
        );
        // 2%: the bound (the FE plate alone is 0.14% from Navier, test a)
        assert!((w / exact - 1.0).abs() < 0.02, "{name}");
    }
}
