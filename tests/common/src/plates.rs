//! Square plates on the graded mesh and how they are measured (shared by `tests/suite/plate.rs` and
//! `examples/plate_grading.rs`): a static deflection by dynamic relaxation, a first natural
//! frequency from free vibration.
#![allow(dead_code)]

use laminated_glass::scene::{DeZone, EdgeSupport, EdgeSupports, FeMesh, ForcePatch, Material, Scene};
use laminated_glass::solver::Model;
use std::f64::consts::PI;

const MM: f64 = 1e-3;

/// Runs `model` to `t_end`, calling `sample(model)` after every step.
fn run_until(model: &mut Model, t_end: f64, mut sample: impl FnMut(&Model)) {
    while model.state.time < t_end - 0.5 * model.dt {
        model.step();
        sample(model);
    }
}

/// A square glass plate a x t x a on a graded mesh (2 layers, fine size 1 mm, growth 1.2, at
/// most `max_size`), its edges held by `edges`, probed at the centre of its mid-surface.
pub fn plate(a: f64, t: f64, max_size: f64, edges: EdgeSupport) -> Scene {
    let mut s = Scene::glass_block("plate", [a, t, a], Material::GLASS);
    s.fe_mesh = Some(FeMesh { max_size: Some(max_size), ..FeMesh::default() });
    s.edges = EdgeSupports::all(edges);
    s.probe = [0.5 * a, 0.5 * t, 0.5 * a];
    s.stress_probe = s.probe;
    s
}

/// `s` with a central c x c load of `p` (N, down), ramped over 1 ms.
pub fn central_load(mut s: Scene, p: f64, c: f64) -> Scene {
    s.force_patch = Some(ForcePatch { x: 0.5 * s.length, z: None, size: Some([c, c]), peak: -p, rise_time: 1e-3 });
    s
}

/// The static deflection of `s` under its load, by dynamic relaxation: mass damping critical
/// for the first mode (2 omega_1, `omega1` rad/s), run until the deflection changes by less
/// than 1e-5 per ms.
pub fn static_deflection(mut s: Scene, omega1: f64) -> f64 {
    s.mass_damping = 2.0 * omega1;
    let mut m = Model::new(&s).unwrap();
    m.set_threads(0).unwrap();
    let (mut last, mut t) = (0.0, 0.0);
    loop {
        t += 1e-3;
        m.advance_to(t);
        let w = m.deflection();
        if t > 4e-3 && ((w - last) / w).abs() < 1e-5 {
            return w;
        }
        assert!(t < 40e-3, "not settled: {w:e} after {last:e}");
        last = w;
    }
}

/// The first natural frequency of `s`, rad/s: free vibration from an initial velocity in
/// `shape(x / a, z / a)` (a close guess of the first mode), the period from the zero crossings of
/// the centre deflection over `periods` periods of `omega_guess`. DEs start with the same velocity field.
pub fn first_frequency(s: &Scene, shape: impl Fn(f64, f64) -> f64, omega_guess: f64, periods: f64) -> f64 {
    let mut m = Model::new(s).unwrap();
    m.set_threads(0).unwrap();
    first_frequency_of(&mut m, shape, omega_guess, periods)
}

/// [`first_frequency`] of a model built and threaded by the caller (at rest, time 0).
pub fn first_frequency_of(m: &mut Model, shape: impl Fn(f64, f64) -> f64, omega_guess: f64, periods: f64) -> f64 {
    let a = m.scene.length;
    for n in 0..m.state.node_x.len() {
        if m.disc.node_inv_mass[n][1] > 0.0 {
            m.state.node_v[n].y = 1e-3 * shape(m.state.node_x[n].x / a, m.state.node_x[n].z / a);
        }
    }
    // a DE zone moves with the plate (at rest, its DEs would ring against their links and cross
    // zero within the first microseconds)
    for d in 0..m.state.de_x.len() {
        m.state.de_v[d].y = 1e-3 * shape(m.state.de_x[d].x / a, m.state.de_x[d].z / a);
    }
    let t_end = periods * 2.0 * PI / omega_guess;
    let mut crossings = vec![];
    let (mut t_prev, mut w_prev) = (0.0, 0.0);
    run_until(m, t_end, |m| {
        let w = m.deflection();
        if t_prev > 0.0 && w_prev != 0.0 && (w > 0.0) != (w_prev > 0.0) {
            crossings.push(t_prev + (m.state.time - t_prev) * w_prev / (w_prev - w));
        }
        (t_prev, w_prev) = (m.state.time, w);
    });
    assert!(crossings.len() >= 4, "{} zero crossings", crossings.len());
    // crossings at k T / 2, k = 1, 2, ...: the least-squares slope over k
    let n = crossings.len() as f64;
    let (sk, st) = (n * (n + 1.0) / 2.0, crossings.iter().sum::<f64>());
    let skk = n * (n + 1.0) * (2.0 * n + 1.0) / 6.0;
    let skt: f64 = crossings.iter().enumerate().map(|(k, t)| (k + 1) as f64 * t).sum();
    let half_period = (n * skt - sk * st) / (n * skk - sk * sk);
    PI / half_period
}

/// A free 30 x 24 mm laminated plate, glass 2 / PVB 0.76 / glass 2 mm, one FE layer per ply,
/// with a non-conforming DE zone of 10 x 8 mm in both glass plies (r = 1/3 mm, fine elements of
/// 4/3 mm): links on the zone's four sides and against the PVB.
pub fn laminated_plate() -> Scene {
    let mut s = Scene::laminated_beam();
    s.fracture.enabled = false;
    s.supports.clear();
    s.impactor = None;
    s.length = 30.0 * MM;
    s.width = 24.0 * MM;
    for p in &mut s.plies {
        p.thickness = if p.glass { 2.0 * MM } else { 0.76 * MM };
    }
    s.de_radius = 0.34 * MM;
    s.fe_mesh = Some(FeMesh { layers: vec![1, 1, 1], fine_size: Some(1.0 * MM), ..FeMesh::default() });
    s.de_zone = DeZone::Box { min: [10.0 * MM, 0.0, 8.0 * MM], max: [20.0 * MM, 4.76 * MM, 16.0 * MM] };
    s.probe = [15.0 * MM, 0.0, 12.0 * MM];
    s.stress_probe = s.probe;
    s
}

/// The `windshield_headform` preset with the DE zone at the impact point (`de_zone = "auto"`) and
/// its FE glass unbreakable, as the preset was until its FE glass cracked everywhere (issue 27,
/// docs/crack-growth.md): the scene of the DE zone's tests and their regression values.
pub fn windshield_with_de_zone() -> Scene {
    let mut s = Scene::preset("windshield_headform").unwrap();
    s.de_zone = DeZone::Auto;
    s.fracture.fe_glass = false;
    s
}

/// The `windshield_headform` preset with its DE zone ([`windshield_with_de_zone`]) shrunk for
/// suites that run every preset many steps: a 60 x
/// 48 mm plate struck at its centre by a sphere of R = 10 mm (its auto zone 21 mm square, clear
/// of the 12 mm bead strips), the plies, mesh rules, beads, impactor mass and speed and fracture
/// of the preset kept; the sphere rigid (the headform's 14 mm skin is thicker than R = 10 mm).
pub fn shrunk_windshield() -> Scene {
    let mut s = windshield_with_de_zone();
    s.length = 60.0 * MM;
    s.width = 48.0 * MM;
    let imp = s.impactor.as_mut().unwrap();
    imp.shape = laminated_glass::scene::ImpactorShape::Sphere { radius: 10.0 * MM };
    imp.skin_thickness = 0.0;
    imp.center_x = 0.5 * s.length;
    s.probe = [0.5 * s.length, 0.0, 0.5 * s.width];
    s.stress_probe = s.probe;
    s
}
