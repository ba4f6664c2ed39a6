//! The glass's bond to the interlayer (`fracture.delamination`, docs/crack-growth.md): the
//! through-cracked tensile test. A laminate strip with both glass plies cracked at mid-span is
//! pulled apart at its ends; the interlayer bridges the crack and peels off the glass at its four
//! fronts (two interfaces, either side of the crack) at a force where the energy the pull releases
//! per area debonded is the adhesion's: with F per width b, the section that debonds turns from
//! the laminate's compliance 1 / (E_p t_p + 2 E_g t_g) to the interlayer's alone, 1 / (E_p t_p),
//! so 4 Gamma = (F / b)^2 (1 / (E_p t_p) - 1 / (E_p t_p + 2 E_g t_g)) (the energy balance of the
//! TCT, as in Seshadri et al. 2002 and Elziere et al. 2020, here per front). The plateau must not
//! depend on the mesh: without the interface's law the interlayer bridges the crack over one
//! element either side, and its pull E_p t_p delta / 2 h doubles when h halves.

use laminated_glass::material::Material;
use laminated_glass::scene::{CrackFront, DeZone, Delamination, Ply, Scene, Side};
use laminated_glass::solver::{face_cracks, Model};
use laminated_glass::Vec3;
use std::sync::Arc;

const MM: f64 = 1e-3;
const LENGTH: f64 = 40.0 * MM;
const BREADTH: f64 = 1.0 * MM;
const GLASS: f64 = 1.0 * MM;
const PVB: f64 = 0.5 * MM;
/// The interlayer: linear (St. Venant-Kirchhoff), glassy as PVB is at impact rates, nu = 0.3 (so
/// that the bonded part's lateral constraint, which the closed form leaves out, stays small).
const PVB_E: f64 = 1e9;
/// The adhesion: mode I and II alike (eta = 1), so the closed form holds whatever the mix; a
/// strength at which the cohesive zone (about sqrt(E_p t_p delta_c / sigma), 3 mm) spans several
/// elements of either mesh.
const ADHESION: Delamination = Delamination { enabled: true, strength: 2e6, fracture_energy: 50.0, shear_factor: 1.0 };
/// The pull's speed at the end, reached over the first 50 us: the fronts then run at about v / (2
/// epsilon) = 16 m/s, 2% of the interlayer's wave speed (950 m/s): quasi-static.
const PULL: f64 = 0.5;
const RAMP: f64 = 50e-6;

fn strip(h: f64, delamination: Delamination) -> Scene {
    let glass = Material { poissons_ratio: 0.0, ..Material::GLASS };
    let pvb = Material { density: 1100.0, youngs_modulus: PVB_E, poissons_ratio: 0.3 };
    let mut s = Scene::glass_block("tct", [LENGTH, 2.0 * GLASS + PVB, BREADTH], glass);
    let ply = |thickness, material, is_glass| Ply {
        thickness,
        material,
        glass: is_glass,
        visco_hyperelastic: None,
        tin_side: Side::Below,
    };
    s.plies = vec![ply(GLASS, glass, true), ply(PVB, pvb, false), ply(GLASS, glass, true)];
    s.de_radius = 0.5 * h;
    s.de_zone = DeZone::None;
    s.clamp_left_end = true;
    s.fracture.fe_glass = true;
    // the glass does not crack but at the pre-crack
    s.fracture.tensile_strength = 1e11;
    s.fracture.crack_front = CrackFront::OFF;
    s.fracture.delamination = delamination;
    s.time_step_safety = Scene::FRACTURE_TIME_STEP_SAFETY;
    s
}

/// The closed form's force per width at which the fronts run, N/m.
fn plateau(s: &Scene) -> f64 {
    let (eg, ep) = (s.plies[0].material.youngs_modulus, s.plies[1].material.youngs_modulus);
    let gamma = s.fracture.delamination.fracture_energy;
    (4.0 * gamma / (1.0 / (ep * PVB) - 1.0 / (ep * PVB + 2.0 * eg * GLASS))).sqrt()
}

/// What one run gives: the mean pull per width over the second half of the run (N/m), the
/// debonded length per front at the end (m) and the interface's dissipation against Gamma times
/// the area debonded.
struct Run {
    force: f64,
    debonded: f64,
    faces: usize,
}

/// Pulls the strip's right end at PULL for `duration` and reads the force on it.
fn pull(s: &Scene, duration: f64) -> Run {
    let mut m = Model::new(s).unwrap();
    let topo = m.disc.faces.as_ref().unwrap();
    let pre: Vec<u32> = (0..topo.faces.len() as u32)
        .filter(|&i| {
            let f = &topo.faces[i as usize];
            f.axis == 0 && (f.centre.x - 0.5 * LENGTH).abs() < 1e-9
        })
        .collect();
    let h = 2.0 * s.de_radius;
    assert_eq!(pre.len(), (2.0 * GLASS / h * BREADTH / h).round() as usize, "the pre-crack's faces");
    face_cracks::insert(&mut m, &pre);
    let fc = m.state.face_cracks.as_mut().unwrap();
    let spent = s.fracture.law().critical_separation();
    fc.corner_max.iter_mut().for_each(|d| *d = spent);
    fc.corner_force.iter_mut().for_each(|f| *f = Vec3::zeros());
    // the right end's nodes move at the pull's speed in x (no inverse mass in x)
    let end: Vec<usize> = (0..m.disc.node_x0.len()).filter(|&n| (m.disc.node_x0[n].x - LENGTH).abs() < 1e-9).collect();
    let disc = Arc::make_mut(&mut m.disc);
    for &n in &end {
        disc.node_inv_mass[n].x = 0.0;
    }
    let (mut sum, mut samples) = (0.0, 0usize);
    while m.state.time < duration {
        let v = PULL * (m.state.time / RAMP).min(1.0);
        for &n in &end {
            m.state.node_v[n].x = v;
        }
        m.step();
        if m.state.time > 0.5 * duration {
            // the force the strip pulls the end back with
            sum -= end.iter().map(|&n| m.work.node_f[n].x).sum::<f64>();
            samples += 1;
        }
    }
    let fc = m.state.face_cracks.as_ref().unwrap();
    let topo = m.disc.faces.as_ref().unwrap();
    let (faces, area) = fc.delaminated(topo);
    Run { force: sum / samples as f64 / BREADTH, debonded: area / BREADTH / 4.0, faces }
}

/// `cargo test --release --test suite delamination -- --nocapture` (about 25 s): the strip pulled
/// on two meshes (0.5 and 0.25 mm cubes: one interlayer element through its thickness and two),
/// and once without the interface's law.
#[test]
fn a_through_cracked_laminate_peels_at_the_force_the_adhesion_energy_gives_on_two_meshes() {
    let duration = 0.5e-3;
    let mut runs = vec![];
    for h in [0.5 * MM, 0.25 * MM] {
        let s = strip(h, ADHESION);
        let r = pull(&s, duration);
        let f_c = plateau(&s);
        println!(
            "h = {:.2} mm: pull {:.1} N/m over the second half (closed form {:.1} N/m, {:+.2}%), {} interface faces debonded, {:.2} mm per front",
            h / MM,
            r.force,
            f_c,
            100.0 * (r.force / f_c - 1.0),
            r.faces,
            r.debonded / MM
        );
        runs.push((r.force / f_c, r.debonded));
    }
    // 5%: the interlayer's St. Venant-Kirchhoff stiffening at the plateau's 2% strain (+3% in
    // uniaxial nominal stress), the interlayer's lateral constraint in the bonded part and the
    // pull's inertia at 2% of the wave speed
    for (ratio, _) in &runs {
        assert!((ratio - 1.0).abs() < 0.05, "{runs:?}");
    }
    // the mesh does not set the bridge: the two meshes' plateaus within 3%, their debonded
    // lengths within two of the coarse mesh's elements (1 mm of 7)
    assert!((runs[1].0 / runs[0].0 - 1.0).abs() < 0.03, "{runs:?}");
    assert!((runs[1].1 - runs[0].1).abs() < 1.0 * MM, "{runs:?}");
    // without the interface's law the interlayer spans the crack over one element either side
    // and pulls several times as hard (a strain of u / 2h, 24% here, against the plateau's 2%)
    let s = strip(0.5 * MM, Delamination::OFF);
    let off = pull(&s, duration);
    println!("h = 0.50 mm, no interface law: pull {:.1} N/m", off.force);
    assert!(off.force > 3.0 * plateau(&strip(0.5 * MM, ADHESION)), "{}", off.force);
}

/// A state saved while the interface is debonding replays its splits (glass from interlayer
/// included) on the scene's discretisation and steps on bit for bit.
#[test]
fn a_restored_state_replays_the_debonding_and_steps_on_bit_for_bit() {
    let s = strip(0.5 * MM, ADHESION);
    let pulled = |m: &mut Model| {
        let end: Vec<usize> =
            (0..m.disc.node_x0.len()).filter(|&n| (m.disc.node_x0[n].x - LENGTH).abs() < 1e-9).collect();
        let disc = Arc::make_mut(&mut m.disc);
        for &n in &end {
            disc.node_inv_mass[n].x = 0.0;
        }
        end
    };
    let mut m = Model::new(&s).unwrap();
    let topo = m.disc.faces.as_ref().unwrap();
    let pre: Vec<u32> = (0..topo.faces.len() as u32)
        .filter(|&i| topo.faces[i as usize].axis == 0 && (topo.faces[i as usize].centre.x - 0.5 * LENGTH).abs() < 1e-9)
        .collect();
    face_cracks::insert(&mut m, &pre);
    let end = pulled(&mut m);
    let drive = |m: &mut Model| {
        for &n in &end {
            m.state.node_v[n].x = PULL * (m.state.time / RAMP).min(1.0);
        }
        m.step();
    };
    while m.state.time < 0.2e-3 {
        drive(&mut m);
    }
    let (debonded, _) = m.state.face_cracks.as_ref().unwrap().delaminated(m.disc.faces.as_ref().unwrap());
    assert!(debonded > 0, "debonding by now");
    let mut restored = m.held();
    restored.state = postcard::from_bytes(&postcard::to_stdvec(&m.state).unwrap()).unwrap();
    let base = Model::new(&s).unwrap();
    restored.attach(&base).unwrap();
    assert_eq!(restored.disc.hexes.nodes, m.disc.hexes.nodes, "the same node numbers");
    pulled(&mut restored);
    for _ in 0..2000 {
        drive(&mut m);
        drive(&mut restored);
    }
    assert_eq!(restored.state.node_x, m.state.node_x);
    assert_eq!(restored.state.face_cracks.as_ref().unwrap().order, m.state.face_cracks.as_ref().unwrap().order);
}
