//! Cracks in the FE glass (`solver::face_cracks`, issue 27, docs/crack-growth.md): a glass
//! cantilever without DEs cracks at its root when M c / I reaches the strength, through its
//! thickness, and its end falls free; a face pulled open in mode I dissipates G_f times its area;
//! a split keeps mass and momentum; a restored state steps on as the original.

use lg_testkit as common;

use common::run_until;
use laminated_glass::contact::impactor::RigidImpactor;
use laminated_glass::material::Material;
use laminated_glass::scene::{DeZone, ForcePatch, InputMode, Scene};
use laminated_glass::solver::{face_cracks, Model};
use laminated_glass::Vec3;

const MM: f64 = 1e-3;

/// A glass cantilever 40 x 4 x 4 mm of 1 mm cubes, FE only, nu = 0 (so that the clamp's restraint
/// of the Poisson contraction adds no stress at the root), the load ramped on a line across the
/// top 1 mm from the free end: onset quasi-static (first bending period 0.47 ms against a 5 ms
/// ramp: the dynamic part of a ramp response is 1 / (omega T) = 1.5% of the static).
fn cantilever(peak: f64) -> Scene {
    let glass = Material { poissons_ratio: 0.0, ..Material::GLASS };
    let mut s = Scene::glass_block("cracking_cantilever", [40.0 * MM, 4.0 * MM, 4.0 * MM], glass);
    s.de_zone = DeZone::None;
    s.clamp_left_end = true;
    s.force_patch = Some(ForcePatch { x: 39.0 * MM, z: None, size: None, peak: -peak, rise_time: 5e-3 });
    s.input_mode = InputMode::Force;
    s.fracture.fe_glass = true;
    s.fracture.check_every = 1;
    s.time_step_safety = Scene::FRACTURE_TIME_STEP_SAFETY;
    s
}

/// Euler-Bernoulli's quasi-static onset of [`cantilever`]: the time the moment at the first
/// candidate face (x_f = 1 mm from the clamp) makes M c / I = sigma_c, s, and the first bending
/// frequency omega_1 = 1.875^2 sqrt(E I / (rho A L^4)), rad/s.
fn onset_closed_form(s: &Scene, peak: f64) -> (f64, f64) {
    let (l, b, h, x_f, x_load) = (40.0 * MM, 4.0 * MM, 4.0 * MM, 1.0 * MM, 39.0 * MM);
    let f_c = s.fracture.tensile_strength * b * h * h / (6.0 * (x_load - x_f));
    let mat = &s.plies[0].material;
    let omega = 1.875f64.powi(2) * (mat.youngs_modulus * h * h / 12.0 / (mat.density * l.powi(4))).sqrt();
    (f_c / peak * 5e-3, omega)
}

#[test]
fn a_cantilever_cracks_through_at_its_root_where_m_c_over_i_reaches_the_strength() {
    let peak = 60.0;
    let s = cantilever(peak);
    let mut m = Model::new(&s).unwrap();
    let mass0: f64 = m.disc.node_mass.iter().sum();
    let mut onset = None;
    // the balance's worst excursion before the first crack and after it
    let mut worst = [0.0f64; 2];
    let mut scale: f64 = 1e-30;
    let mut i = 0u64;
    while m.state.time < 3e-3 {
        if i % 20 == 0 {
            m.step_with_energy();
            let e = &m.state.energy;
            scale = scale.max(e.external_work.abs());
            let after = onset.is_some() as usize;
            worst[after] = worst[after].max(e.balance().abs());
        } else {
            m.step();
        }
        i += 1;
        if onset.is_none() && !m.state.face_cracks.as_ref().unwrap().order.is_empty() {
            onset = Some(m.state.time);
        }
    }
    let fc = m.state.face_cracks.as_ref().unwrap();
    let topo = m.disc.faces.as_ref().unwrap();
    let t = onset.expect("the cantilever cracks");
    let (t_c, omega) = onset_closed_form(&s, peak);
    // the dynamic part of a ramp response lags the static by at most 1 / (omega t) of it; the
    // element reads pure bending exactly (incompatible modes, the corner stress), so the onset lies
    // within [-0.5%, lag + 0.5%] of the quasi-static one (0.5%: the shear force's share near the
    // clamp, the Green-Lagrange strain's O(strain) terms)
    let lag = 1.0 / (omega * t_c);
    let rel = t / t_c - 1.0;
    println!("onset {t:.5e} s, Euler-Bernoulli {t_c:.5e} s ({:+.2}%, lag bound {:.2}%)", rel * 100.0, lag * 100.0);
    assert!((-0.005..=lag + 0.005).contains(&rel), "onset {t:e} s against {t_c:e} s");
    // the first crack: at the root, at the top (the tensile side), normal to x
    let first = &topo.faces[fc.order[0] as usize];
    println!("first face at {:?} mm, axis {}", first.centre / MM, first.axis);
    assert_eq!(first.axis, 0);
    assert!((first.centre.x - 1.0 * MM).abs() < 1e-9 && first.centre.y > 3.0 * MM, "{:?}", first.centre);
    // through the thickness: the 16 faces of the root section cracked and fully open
    let dc = s.fracture.law().critical_separation();
    let root: Vec<usize> = (0..fc.order.len())
        .filter(|&k| {
            let f = &topo.faces[fc.order[k] as usize];
            f.axis == 0 && (f.centre.x - 1.0 * MM).abs() < 1e-9
        })
        .collect();
    assert_eq!(root.len(), 16, "the root section's faces");
    let open = root.iter().flat_map(|&k| 4 * k..4 * k + 4).filter(|&c| fc.corner_max[c] >= dc).count();
    println!("{} faces cracked, {} copies; root corners open: {open} of 64", fc.order.len(), fc.copies);
    assert!(open >= 60, "{open} of the root's 64 corners open beyond delta_c");
    // the splits keep the mass (sums of the elements' shares)
    let mass: f64 = m.disc.node_mass.iter().sum();
    assert!((mass / mass0 - 1.0).abs() < 1e-12, "{mass} kg against {mass0} kg");
    println!(
        "balance within {:.2e} before the crack, {:.2e} after, of {scale:.3e} J",
        worst[0] / scale,
        worst[1] / scale
    );
    // the energy balance through the cracking: within 1% of the work done (the central
    // differences resolve the brittle release of a face's strain energy, 0.2 um of opening, in
    // one or two steps; the splits themselves change no energy)
    assert!(worst[1] / scale < 1e-2);
}

#[test]
fn a_face_pulled_open_dissipates_the_fracture_energy_times_its_area() {
    // two 1 mm glass cubes side by side in x, the face between them cracked by hand
    for shear in [false, true] {
        let mut s = Scene::glass_block("pair", [2.0 * MM, 1.0 * MM, 1.0 * MM], Material::GLASS);
        s.de_zone = DeZone::None;
        s.fracture.fe_glass = true;
        let mut m = Model::new(&s).unwrap();
        assert_eq!(m.disc.hexes.len(), 2);
        face_cracks::insert(&mut m, &[0]);
        let fc = m.state.face_cracks.as_ref().unwrap();
        assert_eq!(fc.copies, 4, "each of the face's 4 nodes splits");
        let face = m.disc.faces.as_ref().unwrap().faces[0];
        let upper = m.disc.hexes.nodes[face.elements[1] as usize];
        let x0: Vec<Vec3> = m.state.node_x.clone();
        let dc = s.fracture.law().critical_separation();
        // the upper cube moves rigidly (no strain) by up to 2 delta_c in steps of delta_c / 997
        let dir = if shear { Vec3::y() } else { Vec3::x() };
        for k in 1..=2 * 997 {
            for &n in &upper {
                m.state.node_x[n as usize] = x0[n as usize] + dir * (k as f64 * dc / 997.0);
            }
            m.compute_forces::<true>();
        }
        let fc = m.state.face_cracks.as_ref().unwrap();
        // G_f A; in shear less the first step's half: the law's traction at zero separation is
        // sigma_c along the normal, so the trapezoid over the first step sees only the second
        // end's shear traction (a first-order deficit of sigma_c A Delta / 2 the dynamic balance
        // shares, being the work of the forces actually applied)
        let delta = dc / 997.0;
        let sigma = s.fracture.tensile_strength;
        let first = if shear { 0.5 * sigma * face.area * (1.0 - 1.0 / 997.0) * delta } else { 0.0 };
        let expect = s.fracture.fracture_energy * face.area - first;
        println!("shear {shear}: {:.8e} J against {expect:.8e} J", fc.work);
        // the trapezoidal rule is exact on the linear softening but for the step that crosses
        // delta_c, which adds at most sigma_c A (Delta / delta_c) Delta / 2 = 2 G_f A / 997^2
        assert!((fc.work / expect - 1.0).abs() < 3e-6);
        assert!(fc.corner_max.iter().all(|&d| d >= dc));
    }
}

#[test]
fn a_restored_state_replays_its_splits_and_steps_on_bit_for_bit() {
    let s = cantilever(60.0);
    let mut m = Model::new(&s).unwrap();
    run_until(&mut m, 2.415e-3, |_| {});
    let fc = m.state.face_cracks.as_ref().unwrap();
    assert!(fc.copies > 0 && fc.batch_end.len() > 1, "cracked in several batches by now");
    let mut restored = m.held();
    restored.state = postcard::from_bytes(&postcard::to_stdvec(&m.state).unwrap()).unwrap();
    let base = Model::new(&s).unwrap();
    restored.attach(&base).unwrap();
    assert_eq!(restored.disc.hexes.nodes, m.disc.hexes.nodes, "the same node numbers");
    for _ in 0..2000 {
        m.step();
        restored.step();
    }
    assert_eq!(restored.state.node_x, m.state.node_x);
    assert_eq!(restored.state.face_cracks.as_ref().unwrap().order, m.state.face_cracks.as_ref().unwrap().order);
    // a cracked model is no base for another state
    assert!(restored.attach(&m).is_err());
}

/// A split node's copies share its contact with the headform: the copies join the impactor's
/// contact list with their mass share of its stiffness and of its skin's area, which both sum to
/// what the node had (the skin's force is a function of each point's area: a copy left without
/// one would not touch the head). The shrunk windshield with its FE glass cracking and a 3 mm skin
/// on its R = 10 mm sphere (the headform's 14 mm would not fit), until a node under the head has
/// split.
#[test]
fn the_copies_of_a_node_under_the_head_share_its_contact() {
    let mut s = common::plates::shrunk_windshield();
    s.fracture.fe_glass = true;
    // one strength (Table 1's): with the preset's drawn ones no node under the head splits in 1 ms
    s.fracture.surface_strength = None;
    s.impactor.as_mut().unwrap().skin_thickness = 3.0 * MM;
    let mut m = Model::new(&s).unwrap();
    let imp0 = m.state.impactor.clone().unwrap();
    assert!(!imp0.node_area.is_empty(), "a skinned sphere keeps its points' areas");
    // the top surface's points and their copies (not the interlayer's nodes a crack exposes,
    // `the_interlayer_bared_by_a_crack_joins_the_heads_contact`): (count, stiffness, area)
    let top = |imp: &RigidImpactor| {
        let own: Vec<usize> = (0..imp.nodes.len()).filter(|&i| !imp0.buried.contains(&imp.nodes[i])).collect();
        let sum = |v: &[f64]| own.iter().map(|&i| v[i]).sum::<f64>();
        (own.len(), sum(&imp.node_stiffness), sum(&imp.node_area))
    };
    let start = top(&imp0);
    while top(m.state.impactor.as_ref().unwrap()).0 == start.0 && m.state.time < 1e-3 {
        m.step();
    }
    let imp = m.state.impactor.as_ref().unwrap();
    let now = top(imp);
    println!("{} of the head's {} contact nodes copied by {:.1} us", now.0 - start.0, start.0, m.state.time * 1e6);
    assert!(now.0 > start.0, "no node under the head split within 1 ms");
    assert_eq!((imp.node_stiffness.len(), imp.node_area.len()), (imp.nodes.len(), imp.nodes.len()));
    // round-off of the shares' products
    assert!((now.1 / start.1 - 1.0).abs() < 1e-12);
    assert!((now.2 / start.2 - 1.0).abs() < 1e-12);
}

/// The interlayer's nodes under the head join its contact when a crack bares them, and not
/// before: the head met only the top surface's nodes, and once the struck ply's pieces moved
/// aside it passed through the laminate (docs/crack-growth.md). The shrunk windshield with its
/// glass cracking at one strength, at the preset's two rates (a DE zone in a corner, away from
/// the head, sets the fine step: FE only, the hexahedra's step is the model's and there is no
/// far field). Before any crack: the
/// interlayer's top nodes within reach are buried (no contact points, and not busy: the far field
/// is that of the same scene with the glass unbreakable, which has none). Once cracks have bared
/// some: each exposed node holds interlayer hexahedra only, steps at the fine rate (its crack's
/// split made it busy) and has a penalty within its own stability bound m / dt^2; the deflection
/// probe at a bared node stays with the interlayer; a restored state replays them.
#[test]
fn the_interlayer_bared_by_a_crack_joins_the_heads_contact() {
    let mut s = common::plates::shrunk_windshield();
    s.de_zone = DeZone::Box { min: [12.5 * MM, 2.86 * MM, 12.5 * MM], max: [16.5 * MM, 4.96 * MM, 16.5 * MM] };
    s.fracture.fe_glass = true;
    s.fracture.surface_strength = None;
    // a small-strain interlayer (Shetty's instantaneous moduli): a visco-hyperelastic element
    // steps at the fine rate whatever its nodes, which would leave the far-field check empty
    for p in s.plies.iter_mut().filter(|p| !p.glass) {
        p.material = p.effective_material();
        p.visco_hyperelastic = None;
    }
    s.probe = [0.5 * s.length, s.plies[0].thickness + s.plies[1].thickness, 0.5 * s.width];
    let mut m = Model::new(&s).unwrap();
    let imp0 = m.state.impactor.clone().unwrap();
    assert!(!imp0.buried.is_empty());
    assert!(imp0.buried.iter().all(|n| !imp0.nodes.contains(n)));
    let mut off = s.clone();
    off.fracture.fe_glass = false;
    let unbreakable = Model::new(&off).unwrap();
    let coarse = |m: &Model| m.disc.far_field.as_ref().map(|f| f.coarse_elements.clone());
    assert!(coarse(&m).is_some_and(|c| !c.is_empty()), "the preset's far field");
    assert_eq!(coarse(&m), coarse(&unbreakable), "buried nodes are not busy");
    let far0 = m.disc.far_field.as_ref().unwrap();
    let in_far = imp0.buried.iter().filter(|n| far0.coarse.nodes.iter().any(|c| c.contains(n))).count();
    assert!(in_far > 0, "the far field starts at some buried node (else the check below is empty)");
    let exposed = |m: &Model| m.state.face_cracks.as_ref().unwrap().exposed;
    // the deflection probe on the interlayer's top face under the head (set above)
    let probe_bared = |m: &Model| {
        let topo = m.disc.faces.as_ref().unwrap();
        m.disc.probe.nodes.iter().any(|&(n, _)| topo.is_exposed(n as usize))
    };
    while (exposed(&m) < 20 || !probe_bared(&m)) && m.state.time < 0.6e-3 {
        m.step();
    }
    // a bared probe node keeps its weight (the interlayer's): none moved to the glass's copies
    assert!(probe_bared(&m), "a crack bared a node of the probe within 0.6 ms");
    let mesh_nodes = unbreakable.disc.node_x0.len();
    assert!(m.disc.probe.nodes.iter().all(|&(n, _)| (n as usize) < mesh_nodes), "{:?}", m.disc.probe.nodes);
    let imp = m.state.impactor.as_ref().unwrap();
    let bared: Vec<u32> = imp.nodes.iter().copied().filter(|n| imp0.buried.contains(n)).collect();
    println!("{} interlayer nodes exposed by {:.1} us", bared.len(), m.state.time * 1e6);
    assert_eq!(bared.len() as u32, exposed(&m));
    assert!(bared.len() >= 20, "cracks bared the interlayer within 0.6 ms");
    assert!(bared.iter().all(|n| !imp.buried.contains(n)));
    let topo = m.disc.faces.as_ref().unwrap();
    let far = m.disc.far_field.as_ref().unwrap();
    for &n in &bared {
        assert!(topo.is_exposed(n as usize));
        assert!(topo.incident(n as usize).all(|e| !m.disc.hex_glass[e as usize]), "node {n} holds glass");
        assert!(far.coarse.nodes.iter().all(|c| !c.contains(&n)), "node {n} in the far field");
        let i = imp.nodes.iter().position(|&c| c == n).unwrap();
        assert!(imp.node_stiffness[i] <= m.disc.node_mass[n as usize] / (m.dt * m.dt) * (1.0 + 1e-12));
    }
    // a restored state replays the splits to the same far field (the exposures follow from the
    // discretisation alone) and steps on bit for bit
    let mut restored = m.held();
    restored.state = postcard::from_bytes(&postcard::to_stdvec(&m.state).unwrap()).unwrap();
    restored.attach(&Model::new(&s).unwrap()).unwrap();
    assert_eq!(coarse(&restored), coarse(&m));
    for _ in 0..200 {
        m.step();
        restored.step();
    }
    assert_eq!(restored.state.node_x, m.state.node_x);
}

/// A closed corner's penalty is the gradient of its contact energy, with the normal turning with
/// the lower element's edge and the taper in the tangential offset (docs/crack-growth.md): the
/// face between two 1 mm glass cubes cracked and opened past delta_c (its cohesive law spent),
/// then pressed shut by an overlap and slid, the lower cube turned by 0.03 rad so that the normal
/// turns; the forces on the 16 nodes against central differences of the potential (h = 1 nm: the
/// truncation is h^2 U''' ~ 1e-12 of the forces, the round-off eps U / h ~ 1e-8 N against forces
/// of ~100 N; bound 1e-6 of the largest force). The cases sit inside each branch: overlaps of
/// 0.05 and 0.15 mm (reach 0.1 mm), offsets of 0 and 0.1 mm (untapered; s0 = 0.25 mm) and 0.35
/// mm (tapered; s1 = 0.5 mm).
#[test]
fn a_closed_corners_forces_are_the_gradient_of_its_contact_energy() {
    let mut s = Scene::glass_block("pair", [2.0 * MM, 1.0 * MM, 1.0 * MM], Material::GLASS);
    s.de_zone = DeZone::None;
    s.fracture.fe_glass = true;
    let mut m = Model::new(&s).unwrap();
    face_cracks::insert(&mut m, &[0]);
    let face = m.disc.faces.as_ref().unwrap().faces[0];
    let upper = m.disc.hexes.nodes[face.elements[1] as usize].map(|n| n as usize);
    let lower = m.disc.hexes.nodes[face.elements[0] as usize].map(|n| n as usize);
    let x0: Vec<Vec3> = m.state.node_x.clone();
    let dc = s.fracture.law().critical_separation();
    for &n in &upper {
        m.state.node_x[n] = x0[n] + Vec3::x() * (2.0 * dc);
    }
    m.compute_forces::<true>();
    assert!(m.state.face_cracks.as_ref().unwrap().corner_max.iter().all(|&d| d >= dc), "the law spent");
    let centre = face.centre;
    let (c, sn) = (0.03f64.cos(), 0.03f64.sin());
    let mut pressed = 0;
    for (overlap, slide) in [(0.05, 0.0), (0.05, 0.35), (0.15, 0.1), (0.15, 0.35)] {
        for &n in &lower {
            let r = x0[n] - centre;
            m.state.node_x[n] = centre + Vec3::new(c * r.x - sn * r.y, sn * r.x + c * r.y, r.z);
        }
        for &n in &upper {
            m.state.node_x[n] = x0[n] + Vec3::new(-overlap * MM, slide * MM, 0.5 * slide * MM);
        }
        let u = |m: &mut Model| m.compute_forces::<true>().total();
        u(&mut m);
        let f = m.work.node_f.clone();
        let fmax = lower.iter().chain(&upper).map(|&n| f[n].norm()).fold(0.0, f64::max);
        let h = 1e-9;
        let mut worst: f64 = 0.0;
        for &n in lower.iter().chain(&upper) {
            for d in 0..3 {
                let x = m.state.node_x[n][d];
                m.state.node_x[n][d] = x + h;
                let up = u(&mut m);
                m.state.node_x[n][d] = x - h;
                let down = u(&mut m);
                m.state.node_x[n][d] = x;
                worst = worst.max((-(up - down) / (2.0 * h) - f[n][d]).abs());
            }
        }
        let e = m.compute_forces::<true>();
        println!("overlap {overlap} mm, slide {slide} mm: contact {:.4e} J, largest force {fmax:.3e} N, gradient error {worst:.2e} N", e.contact);
        assert!(worst < 1e-6 * fmax, "overlap {overlap} mm, slide {slide} mm: {worst:e} N of {fmax:e} N");
        pressed += (e.contact > 0.0) as u32;
    }
    assert_eq!(pressed, 4, "every case presses");
    assert!(!m.state.face_cracks.as_ref().unwrap().corner_released.iter().any(|&r| r), "none released");
}

/// The shrunk windshield (`tests/common`, 60 x 48 mm under the 4.5 kg head at 11.1 m/s, R = 10
/// mm) with its FE glass cracking, at one rate and one strength: a fragment of one hexahedron at
/// the head ran away at 1.05 ms here before the closed corners' penalty was bounded by the step
/// and tapered with the tangential offset, and released once the pieces passed (its lever on
/// pieces centimetres apart gave tens of kN: docs/crack-growth.md). To 1.2 ms: every state
/// finite, the head's speed and every node's bounded (measured: the fastest node under 100 m/s;
/// the runaway reached 5 km/s), the balance within 1e-3 of the 277 J put in (measured 0.07 J).
#[test]
fn the_shrunk_windshield_cracking_its_fe_glass_stays_stable_past_the_old_runaway() {
    let mut s = common::plates::shrunk_windshield();
    s.fracture.fe_glass = true;
    s.fracture.surface_strength = None;
    s.multi_rate.max_ratio = 1;
    let mut m = Model::new(&s).unwrap();
    m.set_threads(0).unwrap();
    m.step_with_energy();
    let e0 = m.state.energy.balance();
    let mut fastest: f64 = 0.0;
    while m.state.time < 1.2e-3 {
        m.step();
        if m.state.steps % 500 == 0 {
            fastest = fastest.max(m.state.node_v.iter().map(|v| v.norm()).fold(0.0, f64::max));
        }
    }
    m.step_with_energy();
    let drift = (m.state.energy.balance() - e0).abs();
    let faces = m.cracks().faces;
    println!(
        "to {:.3} ms: {faces} faces cracked, fastest node {fastest:.1} m/s, balance drift {drift:.3e} J",
        m.state.time * 1e3
    );
    assert!(m.state_is_finite());
    assert!(faces > 1000, "the glass at the head cracked: {faces} faces");
    assert!(fastest < 300.0, "a node at {fastest} m/s");
    assert!(drift < 1e-3 * 277.0, "balance drift {drift:e} J");
}
