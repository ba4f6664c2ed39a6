//! The FE glass's crack front (`fracture.crack_front`, docs/crack-growth.md): a pre-cracked glass
//! beam in bending grows its crack when the edge crack's stress intensity reaches the toughness of
//! the cohesive law, K_c = sqrt(E G_f / (1 - nu^2)) (Griffith), on two meshes alike; with the
//! front off it needs the face strength at the element's scale instead, and that is several
//! times the load.

use laminated_glass::material::Material;
use laminated_glass::scene::{CrackFront, DeZone, ForcePatch, InputMode, Scene};
use laminated_glass::solver::{face_cracks, Model};

const MM: f64 = 1e-3;
const LENGTH: f64 = 16.0 * MM;
const DEPTH: f64 = 4.0 * MM;
const BREADTH: f64 = 1.0 * MM;
const CRACK_X: f64 = 8.0 * MM;
const LOAD_X: f64 = 15.5 * MM;
const PEAK: f64 = 10.0;
const RISE: f64 = 2e-3;

/// A glass cantilever 16 x 4 x 1 mm (x, y, z) of cubes of side `h`, nu = 0, clamped at x = 0,
/// loaded down on a line across its top at x = 15.5 mm by a force ramped to 10 N over 2 ms (its
/// first bending period is 73 us: quasi-static within 1 / (omega t) = 2% at 0.6 ms), of
/// `strength`.
fn beam(h: f64, front: CrackFront, strength: f64) -> Scene {
    let glass = Material { poissons_ratio: 0.0, ..Material::GLASS };
    let mut s = Scene::glass_block("precracked_beam", [LENGTH, DEPTH, BREADTH], glass);
    s.de_radius = 0.5 * h;
    s.de_zone = DeZone::None;
    s.clamp_left_end = true;
    s.force_patch = Some(ForcePatch { x: LOAD_X, z: None, size: None, peak: -PEAK, rise_time: RISE });
    s.input_mode = InputMode::Force;
    s.fracture.fe_glass = true;
    s.fracture.tensile_strength = strength;
    s.fracture.crack_front = front;
    s.time_step_safety = Scene::FRACTURE_TIME_STEP_SAFETY;
    s
}

/// The load at which an edge crack of depth `a` at x = 8 mm grows by LEFM, N: K_I = sigma_b sqrt(pi a)
/// F(a / W) with the bending stress sigma_b = 6 M / (b W^2), M = P (x_load - x_crack), and Tada,
/// Paris & Irwin's F for pure bending (The Stress Analysis of Cracks Handbook, 3rd ed., 2.13:
/// 1.122 - 1.40 a + 7.33 a^2 - 13.08 a^3 + 14.0 a^4, 0.2% for a / W <= 0.6), at K_I = K_c.
fn griffith_load(s: &Scene, a: f64) -> f64 {
    let mat = &s.plies[0].material;
    let k_c = (mat.youngs_modulus * s.fracture.fracture_energy / (1.0 - mat.poissons_ratio.powi(2))).sqrt();
    let r = a / DEPTH;
    let f = 1.122 - 1.40 * r + 7.33 * r * r - 13.08 * r.powi(3) + 14.0 * r.powi(4);
    let sigma = k_c / ((std::f64::consts::PI * a).sqrt() * f);
    sigma * BREADTH * DEPTH * DEPTH / 6.0 / (LOAD_X - CRACK_X)
}

/// Runs the beam with a pre-crack of depth `a` from its top face at x = 8 mm until the crack
/// grows (or the ramp's end); the load then, N.
fn growth_load(s: &Scene, a: f64) -> Option<f64> {
    let mut m = Model::new(s).unwrap();
    let topo = m.disc.faces.as_ref().unwrap();
    let pre: Vec<u32> = (0..topo.faces.len() as u32)
        .filter(|&i| {
            let f = &topo.faces[i as usize];
            f.axis == 0 && (f.centre.x - CRACK_X).abs() < 1e-9 && f.centre.y > DEPTH - a
        })
        .collect();
    let h = 2.0 * s.de_radius;
    assert_eq!(pre.len(), ((a / h).round() * (BREADTH / h).round()) as usize, "the pre-crack's faces");
    face_cracks::insert(&mut m, &pre);
    // the pre-crack is open: its corners spent, carried by the contact alone
    let fc = m.state.face_cracks.as_mut().unwrap();
    let spent = s.fracture.law().critical_separation();
    fc.corner_max.iter_mut().for_each(|d| *d = spent);
    fc.corner_force.iter_mut().for_each(|f| *f = laminated_glass::Vec3::zeros());
    let n0 = fc.order.len();
    while m.state.time < RISE {
        m.step();
        if m.state.face_cracks.as_ref().unwrap().order.len() > n0 {
            return Some(PEAK * m.state.time / RISE);
        }
    }
    None
}

/// `cargo test --release --test suite crack_front -- --nocapture` (about 30 s): the load at
/// which the pre-crack grows against Griffith's, on cubes of 0.5 and 0.25 mm (the crack 3 and 6
/// elements deep) and for a second crack depth (1 mm, 4 elements).
#[test]
fn a_precracked_beam_grows_its_crack_at_the_toughness_on_two_meshes() {
    let mut ratio = vec![];
    for (h, a) in [(0.5 * MM, 1.5 * MM), (0.25 * MM, 1.5 * MM), (0.25 * MM, 1.0 * MM)] {
        let s = beam(h, CrackFront::GLASS, 1e9);
        let p_c = griffith_load(&s, a);
        let p = growth_load(&s, a).expect("the crack grows within the ramp");
        println!(
            "h = {:.2} mm, a = {:.1} mm: grows at {p:.4} N, Griffith {p_c:.4} N ({:+.2}%)",
            h / MM,
            a / MM,
            100.0 * (p / p_c - 1.0)
        );
        ratio.push(p / p_c);
    }
    // `CrackFront::GLASS.stress_factor` (0.66) is the inverse of the geometric mean of the first
    // two cases' readings at a factor of 1 (1.588 and 1.455 times Griffith's load): each lies
    // within 5% of it; the third case is a prediction. 6%: that spread, the ramp's quasi-static lag (up to 2%,
    // above) and the shear force the bending formula leaves out
    for r in &ratio {
        assert!((r - 1.0).abs() < 0.06, "{ratio:?}");
    }
    // the front's reading converges with the mesh as K / sqrt(h) does: a strength read on the
    // element instead scales by sqrt(2) = 1.41 from one mesh to the other
    assert!((ratio[1] / ratio[0] - 1.0).abs() < 0.1, "{ratio:?}");
    // the front off, the tip face must reach the strength (100 MPa) on its own: on the 0.5 mm
    // mesh not within the ramp's 10 N, 2.7 times Griffith's load
    let s = beam(0.5 * MM, CrackFront::OFF, 100e6);
    assert_eq!(growth_load(&s, 1.5 * MM), None);
}
