//! Glass strength as it is (issue 27 item 5): a Weibull law per ply face drawn per DE bond and FE
//! face (`material::weibull`, `solver::glass_strength`), and the subcritical growth of the flaws
//! (`material::subcritical_growth`). The references are independent of the library's code paths:
//! the laws' closed-form distribution functions (Kolmogorov-Smirnov), the weakest-link size
//! effect, the rate law integrated by hand at a constant stress rate, and bit-for-bit equality
//! of runs.
//!
//! # The statistical tolerances
//! A Kolmogorov-Smirnov test of n draws against the distribution they should follow rejects a
//! correct sampler with probability alpha when D_n > c(alpha) / sqrt(n), c(alpha) =
//! sqrt(-ln(alpha / 2) / 2); we take alpha = 0.1% (c = 1.949). The draws are a fixed function of
//! the seed, so each test passes or fails for good; a wrong area (a factor 2 moves the strength by
//! 2^(1/7) = 10%), law or side moves D_n to 0.1-0.5, far beyond the bound at these n.

use laminated_glass::de::{lattice, BondState, Bonds, CohesiveLaw, Fracture};
use laminated_glass::material::subcritical_growth::SubcriticalGrowth;
use laminated_glass::material::weibull::{uniform, WeibullLaw};
use laminated_glass::scene::{DeZone, FeMesh, ForcePatch, Material, Scene, SceneError, SurfaceStrength};
use laminated_glass::solver::Model;
use laminated_glass::{Mat3, Vec3};
use lg_testkit as common;

const MM: f64 = 1e-3;

/// c(alpha) of the Kolmogorov-Smirnov bound at alpha = 0.1% (module doc).
const KS_C: f64 = 1.949;

/// The Kolmogorov-Smirnov statistic of `u` against the uniform distribution on (0, 1).
fn ks_uniform(mut u: Vec<f64>) -> f64 {
    u.sort_by(f64::total_cmp);
    let n = u.len() as f64;
    u.iter().enumerate().map(|(i, &x)| (x - i as f64 / n).abs().max(((i + 1) as f64 / n - x).abs())).fold(0.0, f64::max)
}

/// Asserts that `u` (draws put through the distribution function they should follow) is
/// uniform at the module doc's bound.
fn assert_uniform(what: &str, u: Vec<f64>) {
    let n = u.len();
    let d = ks_uniform(u);
    let bound = KS_C / (n as f64).sqrt();
    println!("{what}: D = {d:.4} over {n} draws (bound {bound:.4})");
    assert!(d < bound, "{what}: D = {d} over {n} draws, beyond {bound}");
}

/// The drawn strength put through the law's closed-form distribution function at the
/// strength's area is uniform (the probability integral transform): for the hash alone, and
/// for a three-parameter law.
#[test]
fn draws_follow_the_weibull_law() {
    let area = 1.1e-6;
    for (what, law) in [
        ("air side", WeibullLaw::AIR_SIDE),
        ("tin side, three parameters", WeibullLaw { threshold: 40e6, modulus: 3.5, ..WeibullLaw::TIN_SIDE }),
    ] {
        let u = (0..20_000u64).map(|k| law.cdf(law.quantile(uniform(7, 3, k), area), area)).collect();
        assert_uniform(what, u);
    }
    // and the sorted draws themselves, not through the quantile: the hash's numbers are uniform
    assert_uniform("uniform", (0..20_000u64).map(|k| uniform(11, 0, k)).collect());
}

/// The median of the strength of an area A is sigma_0 (A_0 / A)^(1/m) (ln 2)^(1/m): the
/// weakest-link size effect. Two independent sets of draws (other keys) at A and 16 A; the
/// sample median of n draws has the standard error 1 / (2 f(M) sqrt(n)), which for a Weibull law
/// is M / (m ln 2 sqrt(n)) (f(M) = m ln 2 / (2 M)): 1.5e-3 relative at n = 20,000 and m = 7, so
/// the ratio of the two medians is within 4 standard errors of the ratio of two, 8.3e-3.
#[test]
fn the_median_falls_with_the_area_as_the_weakest_link_says() {
    let law = WeibullLaw::AIR_SIDE;
    let n = 20_000u64;
    let median = |area: f64, keys: std::ops::Range<u64>| {
        let mut s: Vec<f64> = keys.map(|k| law.quantile(uniform(1, 5, k), area)).collect();
        s.sort_by(f64::total_cmp);
        0.5 * (s[s.len() / 2 - 1] + s[s.len() / 2])
    };
    let (a, b) = (1e-6, 16e-6);
    let (ma, mb) = (median(a, 0..n), median(b, n..2 * n));
    let expected = law.scale * (law.reference_area / a).powf(1.0 / law.modulus) * 2f64.ln().powf(1.0 / law.modulus);
    let se = 1.0 / (law.modulus * 2f64.ln() * (n as f64).sqrt());
    println!(
        "median at A: {:.2} MPa (closed form {:.2} MPa); ratio to 16 A {:.5} against {:.5}",
        ma * 1e-6,
        expected * 1e-6,
        ma / mb,
        16f64.powf(1.0 / law.modulus)
    );
    assert!((ma / expected - 1.0).abs() < 4.0 * se, "median {ma:e} against {expected:e}");
    assert!((ma / mb / 16f64.powf(1.0 / law.modulus) - 1.0).abs() < 4.0 * 2f64.sqrt() * se, "ratio {}", ma / mb);
    assert_eq!(law.median(a), law.quantile(0.5, a));
}

/// A glass block of DEs three cells thick, Weibull strengths on (no growth): the bonds in its
/// bottom layer of cells follow the tin side's law (the default `tin_side = below`) and those in
/// its top layer the air side's, each at the area of one cell's face, (2r)^2; the middle layer's
/// keep `tensile_strength`.
#[test]
fn the_lattice_bonds_draw_from_their_faces_laws() {
    let mut s = Scene::glass_block("weibull block", [40.0 * MM, 3.0 * MM, 40.0 * MM], Material::GLASS);
    s.de_zone = DeZone::Whole;
    s.fracture.enabled = true;
    s.fracture.surface_strength = Some(SurfaceStrength::default());
    s.fracture.seed = 3;
    let m = Model::new(&s).unwrap();
    let fr = m.state.fracture.as_ref().unwrap();
    let (r, bonds, x) = (m.scene.de_radius, &m.disc.bonds, &m.disc.de_x0);
    let layer = |d: u32| (x[d as usize].y / (2.0 * r)).floor() as usize;
    let area = 4.0 * r * r;
    let (mut tin, mut air) = (vec![], vec![]);
    for b in 0..bonds.len() {
        let (li, lj) = (layer(bonds.i[b]), layer(bonds.j[b]));
        let st = fr.initial_strength(b);
        match (li, lj) {
            (0, 0) => tin.push(WeibullLaw::TIN_SIDE.cdf(st, area)),
            (2, 2) => air.push(WeibullLaw::AIR_SIDE.cdf(st, area)),
            (1, 1) => assert_eq!(st, s.fracture.tensile_strength, "an interior bond keeps the scene's strength"),
            _ => {}
        }
        assert_eq!(fr.is_flawed(b), li != 1 || lj != 1, "bond {b} joins layers {li} and {lj}");
    }
    assert_uniform("bottom layer's bonds (tin side)", tin);
    assert_uniform("top layer's bonds (air side)", air);
}

/// An FE-only glass block on a graded mesh (2 layers, fine 2 mm growing by 1.2: faces of
/// differing sizes), Weibull strengths on: each candidate face follows its face's law at the
/// surface area it stands for, its trace on the surface (its width along the surface) times
/// the mean length of its two elements along its normal. The tin side up in this one.
#[test]
fn the_fe_faces_draw_from_their_faces_laws_at_their_surface_area() {
    let mut s = Scene::glass_block("weibull fe block", [120.0 * MM, 3.0 * MM, 120.0 * MM], Material::GLASS);
    s.fe_mesh =
        Some(FeMesh { layers: vec![2], fine_size: Some(2.0 * MM), max_size: Some(6.0 * MM), ..FeMesh::default() });
    // a load patch at the centre makes the fine region the mesh grades away from
    s.force_patch =
        Some(ForcePatch { x: 60.0 * MM, z: None, size: Some([2.0 * MM, 2.0 * MM]), peak: -1.0, rise_time: 1e-3 });
    s.fracture.fe_glass = true;
    s.fracture.surface_strength = Some(SurfaceStrength::default());
    s.plies[0].tin_side = laminated_glass::scene::Side::Above;
    s.fracture.seed = 5;
    let m = Model::new(&s).unwrap();
    let (fc, topo) = (m.state.face_cracks.as_ref().unwrap(), m.disc.faces.as_ref().unwrap());
    let h = &m.disc.hexes;
    let x0 = &m.disc.node_x0;
    let extent = |e: u32, d: usize| {
        let c = h.nodes[e as usize].map(|n| x0[n as usize][d]);
        c.iter().copied().fold(f64::NEG_INFINITY, f64::max) - c.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let (mut top, mut bottom, mut areas, mut wrong) = (vec![], vec![], vec![], vec![]);
    for (i, f) in topo.faces.iter().enumerate() {
        let (axis, other) = if f.axis == 0 { (0, 2) } else { (2, 0) };
        let trace = extent(f.elements[0], other);
        let area = trace * 0.5 * (extent(f.elements[0], axis) + extent(f.elements[1], axis));
        areas.push(area);
        let lower_y = h.nodes[f.elements[0] as usize].iter().map(|&n| x0[n as usize].y).fold(f64::INFINITY, f64::min);
        if lower_y < 1e-9 {
            bottom.push(WeibullLaw::AIR_SIDE.cdf(fc.strength[i], area));
        } else {
            top.push(WeibullLaw::TIN_SIDE.cdf(fc.strength[i], area));
            // what the face's own area (through the thickness) would have given
            wrong.push(WeibullLaw::TIN_SIDE.cdf(fc.strength[i], f.area));
        }
    }
    areas.sort_by(f64::total_cmp);
    println!("{} faces, surface areas {:.2} to {:.2} mm^2", areas.len(), areas[0] * 1e6, areas[areas.len() - 1] * 1e6);
    assert!(areas[areas.len() - 1] > 4.0 * areas[0], "the graded mesh gives faces of differing areas");
    assert_uniform("bottom faces (air side)", bottom);
    assert_uniform("top faces (tin side)", top);
    // the test tells the areas apart: at the faces' own areas (1.5 mm deep, 2/3 of the surface
    // area of a fine face) the same strengths are far from uniform
    let (n, d) = (wrong.len(), ks_uniform(wrong));
    println!("top faces at their own areas: D = {d:.4}");
    assert!(d > 2.0 * KS_C / (n as f64).sqrt(), "D = {d}");
}

/// Every preset but `windshield_headform` keeps the deterministic strength (their numbers do
/// not change); the windshield draws from Krohn et al.'s laws with growth.
#[test]
fn only_the_windshield_preset_draws_its_strengths() {
    for name in Scene::PRESETS {
        let s = Scene::preset(name).unwrap();
        let expected = (name == "windshield_headform").then_some(SurfaceStrength::FLOAT_GLASS);
        assert_eq!(s.fracture.surface_strength, expected, "{name}");
    }
}

/// A run of the shrunk windshield (Weibull strengths, subcritical growth) to 30 us, through its
/// first onsets: positions, bond states, onset times and face cracks.
fn windshield_run(seed: u64, threads: usize) -> (Vec<Vec3>, Vec<Vec3>, Vec<f64>, Vec<f64>, Vec<f64>, usize) {
    let mut s = common::plates::shrunk_windshield();
    s.fracture.seed = seed;
    let mut m = Model::new(&s).unwrap();
    m.set_threads(threads).unwrap();
    while m.state.time < 30e-6 {
        m.step();
    }
    let fr = m.state.fracture.as_ref().unwrap();
    let n = m.disc.bonds.len();
    let fc = m.state.face_cracks.as_ref().unwrap();
    assert!(fr.broken_bonds() > 0, "the run must crack to test anything");
    (
        m.state.node_x.clone(),
        m.state.de_x.clone(),
        fr.onset_time.clone(),
        (0..n).map(|b| fr.strength(b)).collect(),
        fc.onset_time.clone(),
        fr.state.iter().filter(|s| **s == BondState::Broken).count(),
    )
}

/// The same seed gives the same run bit for bit; another seed other strengths and another run.
#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let a = windshield_run(0, 1);
    let b = windshield_run(0, 1);
    assert!(a == b, "two runs of seed 0 differ");
    let c = windshield_run(1, 1);
    assert!(a.3 != c.3 && a.2 != c.2, "seeds 0 and 1 gave the same strengths or onsets");
    println!("broken bonds at 30 us: seed 0 {}, seed 1 {}", a.5, c.5);
}

/// The strengths and the run (their growth in the kernel's chunks included) do not depend on
/// the thread count.
#[test]
fn the_run_is_the_same_on_one_and_two_threads() {
    assert!(windshield_run(2, 1) == windshield_run(2, 2), "one and two threads differ");
}

/// A state saved mid-run (the flaws' strengths as they have fallen, the faces' growth clock) and
/// restored onto a fresh model of the scene steps on bit for bit.
#[test]
fn a_restored_state_keeps_the_grown_strengths_and_steps_on_bit_for_bit() {
    let s = common::plates::shrunk_windshield();
    let mut m = Model::new(&s).unwrap();
    while m.state.time < 20e-6 {
        m.step();
    }
    let fr = m.state.fracture.as_ref().unwrap();
    let grown = (0..m.disc.bonds.len()).filter(|&b| fr.strength(b) < fr.initial_strength(b)).count();
    assert!(grown > 0, "some flaws must have grown by now");
    let mut restored = m.held();
    restored.state = postcard::from_bytes(&postcard::to_stdvec(&m.state).unwrap()).unwrap();
    restored.attach(&Model::new(&s).unwrap()).unwrap();
    for _ in 0..150 {
        m.step();
        restored.step();
    }
    let strengths = |m: &Model| {
        let fr = m.state.fracture.as_ref().unwrap();
        (0..m.disc.bonds.len()).map(|b| fr.strength(b)).collect::<Vec<f64>>()
    };
    println!("{grown} flaws grown at 20 us");
    assert_eq!(strengths(&restored), strengths(&m));
    assert_eq!(restored.state.de_x, m.state.de_x);
    assert_eq!(restored.state.face_cracks.as_ref().unwrap().strength, m.state.face_cracks.as_ref().unwrap().strength);
}

/// n = 16, no threshold: a flaw that fails at sigma_f under the constant stress rate `rate` has
/// the inert strength s_I = (sigma_f^(n-2) + sigma_f^(n+1) / ((n + 1) B rate))^(1/(n-2)) (the
/// rate law integrated by hand: d(s^(n-2)) = -sigma^n dt / B with sigma = rate t).
fn inert_by_hand(g: &SubcriticalGrowth, sigma_f: f64, rate: f64) -> f64 {
    let n = g.exponent;
    (sigma_f.powf(n - 2.0) + sigma_f.powf(n + 1.0) / ((n + 1.0) * g.b() * rate)).powf(1.0 / (n - 2.0))
}

/// The rate law stepped at a constant stress rate (`GrowthStep::grown`, what the bonds and faces
/// run) fails where the closed form says. With K_th = 0 the closed form is explicit
/// ([`inert_by_hand`]); with the handbook's K_th the failure stress satisfies the module doc's
/// equation of `material::subcritical_growth`, checked here by its residual. The stepping is
/// exact per step at the step's end stress (a right-endpoint rule): it overestimates the
/// integral of sigma^n by (n + 1) / (2 N) relative over N steps, 8.5e-5 at N = 1e5, which moves
/// sigma_f by less than that; the failure is seen at the first step past it, 1e-5 of the time.
/// Bound 2e-4. And the library's inverse (`inert_strength`) and forward (`strength_at_rate`)
/// closed forms agree with both.
#[test]
fn growth_at_a_constant_stress_rate_fails_where_the_closed_form_says() {
    let step_to_failure = |g: &SubcriticalGrowth, inert: f64, rate: f64, t_guess: f64| {
        let steps = 100_000;
        let dt = 1.5 * t_guess / steps as f64;
        let st = g.step(dt);
        let mut s = inert;
        for k in 1..=steps {
            let sigma = rate * k as f64 * dt;
            s = st.grown(s, sigma);
            if sigma >= s {
                return sigma;
            }
        }
        panic!("no failure");
    };
    let sigma_f = 150e6;
    for rate in [2e6, 1e9, 1e12] {
        // no threshold: the explicit closed form
        let g = SubcriticalGrowth { threshold: 0.0, ..SubcriticalGrowth::HANDBOOK };
        let inert = inert_by_hand(&g, sigma_f, rate);
        let failed = step_to_failure(&g, inert, rate, sigma_f / rate);
        println!(
            "rate {rate:e} Pa/s: inert {:.1} MPa fails at {:.4} MPa by steps (closed form 150)",
            inert * 1e-6,
            failed * 1e-6
        );
        assert!((failed / sigma_f - 1.0).abs() < 2e-4, "{failed:e}");
        assert!((g.inert_strength(sigma_f, rate) / inert - 1.0).abs() < 1e-12);
        assert!((g.strength_at_rate(inert, rate) / sigma_f - 1.0).abs() < 1e-12);
        // the handbook's threshold: the residual of sigma_f^(n-2) = s_I^(n-2) - (sigma_f^(n+1)
        // - (rho s_I)^(n+1)) / ((n + 1) B rate), scaled by s_I^(n-2)
        let g = SubcriticalGrowth::HANDBOOK;
        let inert = g.inert_strength(sigma_f, rate);
        let failed = step_to_failure(&g, inert, rate, sigma_f / rate);
        let (n, rho) = (g.exponent, g.threshold_ratio());
        let residual = |sf: f64| {
            (sf.powf(n - 2.0) - inert.powf(n - 2.0)
                + (sf.powf(n + 1.0) - (rho * inert).powf(n + 1.0)) / ((n + 1.0) * g.b() * rate))
                / inert.powf(n - 2.0)
        };
        assert!(residual(sigma_f).abs() < 1e-12, "the library's inverse: residual {:e}", residual(sigma_f));
        assert!((failed / sigma_f - 1.0).abs() < 2e-4, "with the threshold: {failed:e}");
    }
    // faster is stronger: sigma_f ~ rate^(1/(n+1)) far below the inert strength
    let g = SubcriticalGrowth::HANDBOOK;
    let inert = 600e6;
    let (slow, fast) = (g.strength_at_rate(inert, 2e6), g.strength_at_rate(inert, 2e7));
    println!(
        "inert 600 MPa: {:.1} MPa at 2 MPa/s, {:.1} MPa at 20 MPa/s, {:.1} MPa at 1e13 Pa/s",
        slow * 1e-6,
        fast * 1e-6,
        g.strength_at_rate(inert, 1e13) * 1e-6
    );
    assert!((fast / slow / 10f64.powf(1.0 / 17.0) - 1.0).abs() < 0.02, "{}", fast / slow);
}

/// The kernel's growth: one flawed lattice bond stretched at a constant stress rate (its stress
/// sigma = E stretch / L) starts its cohesive state when sigma reaches the strength the closed
/// form gives, sigma_f, and its cohesive law starts from that stress. Steps of 1e-5 of the time
/// to failure: bound 2e-4 (as above).
#[test]
fn a_flawed_bond_pulled_at_a_constant_stress_rate_fails_at_the_closed_form_strength() {
    let r = 0.5e-3;
    let k = lattice::kind1(&Material::GLASS, r);
    let mut bonds = Bonds {
        i: vec![0],
        j: vec![1],
        half: vec![Vec3::new(r, 0.0, 0.0)],
        normal: vec![k.normal],
        shear: vec![k.shear],
        ..Default::default()
    };
    bonds.schedule(laminated_glass::exec::simd::Isa::detect());
    let g = SubcriticalGrowth { threshold: 0.0, ..SubcriticalGrowth::HANDBOOK };
    let (sigma_f, rate) = (150e6, 1e9);
    let inert = inert_by_hand(&g, sigma_f, rate);
    let law = CohesiveLaw { strength: 100e6, fracture_energy: 10.0, shear_factor: 1.0 };
    let e = Material::GLASS.youngs_modulus;
    let mut fr = Fracture::with_strengths(law, &bonds, vec![0, 0], &[e], vec![inert], vec![true], Some(g));
    let steps = 100_000;
    let dt = 1.5 * sigma_f / rate / steps as f64;
    let rot = [Mat3::identity(); 2];
    let (mut f, mut m) = ([Vec3::zeros(); 2], [Vec3::zeros(); 2]);
    for n in 0..=steps {
        let t = n as f64 * dt;
        let stretch = rate * t * 2.0 * r / e;
        let x = [Vec3::zeros(), Vec3::new(2.0 * r + stretch, 0.0, 0.0)];
        fr.accumulate::<false>(&bonds, &x, &rot, &mut f, &mut m, t);
        // a second evaluation at the same time grows nothing
        fr.accumulate::<false>(&bonds, &x, &rot, &mut f, &mut m, t);
        if fr.state[0] != BondState::Connective {
            let sigma = rate * t;
            println!(
                "onset at {:.4} MPa (closed form 150), its law from {:.4} MPa",
                sigma * 1e-6,
                fr.strength(0) * 1e-6
            );
            assert!((sigma / sigma_f - 1.0).abs() < 2e-4, "onset at {sigma:e} Pa");
            assert!(fr.strength(0) <= sigma && fr.strength(0) > 0.99 * sigma_f, "{:e}", fr.strength(0));
            assert_eq!(fr.initial_strength(0), inert);
            return;
        }
    }
    panic!("no onset");
}

/// Bad strength input is refused when the model is built, naming the field and its range.
#[test]
fn bad_strength_input_is_refused_naming_the_field() {
    let base = {
        let mut s = Scene::preset("three_point_bending_fracture").unwrap();
        s.fracture.surface_strength = Some(SurfaceStrength::FLOAT_GLASS);
        s
    };
    assert!(base.validate().is_ok());
    let refused = |change: &dyn Fn(&mut SurfaceStrength), field: &str| {
        let mut s = base.clone();
        change(s.fracture.surface_strength.as_mut().unwrap());
        match Model::new(&s).map(|_| ()) {
            Err(SceneError::Invalid { field: f, allowed, .. }) => {
                assert_eq!(f, field);
                println!("{f}: {allowed}");
            }
            other => panic!("{field}: {other:?}"),
        }
    };
    refused(&|s| s.air.modulus = 0.0, "fracture.surface_strength.air.modulus");
    refused(&|s| s.tin.modulus = -2.0, "fracture.surface_strength.tin.modulus");
    refused(&|s| s.tin.modulus = f64::NAN, "fracture.surface_strength.tin.modulus");
    refused(&|s| s.air.scale = 0.0, "fracture.surface_strength.air.scale");
    refused(&|s| s.tin.scale = f64::NAN, "fracture.surface_strength.tin.scale");
    refused(&|s| s.air.reference_area = 0.0, "fracture.surface_strength.air.reference_area");
    refused(&|s| s.air.threshold = -1.0, "fracture.surface_strength.air.threshold");
    refused(&|s| s.test_stress_rate = 0.0, "fracture.surface_strength.test_stress_rate");
    fn growth(s: &mut SurfaceStrength) -> &mut SubcriticalGrowth {
        s.crack_growth.as_mut().unwrap()
    }
    refused(&|s| growth(s).exponent = 2.0, "fracture.surface_strength.crack_growth.exponent");
    refused(&|s| growth(s).velocity = 0.0, "fracture.surface_strength.crack_growth.velocity");
    refused(&|s| growth(s).toughness = f64::NAN, "fracture.surface_strength.crack_growth.toughness");
    refused(&|s| growth(s).threshold = 1e6, "fracture.surface_strength.crack_growth.threshold");
    refused(&|s| growth(s).geometry_factor = 0.0, "fracture.surface_strength.crack_growth.geometry_factor");
    let mut s = base.clone();
    s.fracture.seed = u64::MAX;
    assert!(matches!(s.validate(), Err(SceneError::Invalid { field, .. }) if field == "fracture.seed"));
}

/// The FMU's `seed` parameter sets the scene's seed: the shrunk windshield (a scene file) to
/// 30 us gives the same crack history for the same seed and another for another seed; `seed`
/// reads back as set, and -1 (the start value) leaves the scene's.
#[test]
fn the_fmus_seed_parameter_sets_the_scenes_seed() {
    use fmi2_importer::{Fmu, OK};
    let dir = common::unpacked_fmu();
    let fmu = Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))
        .unwrap_or_else(|e| panic!("{e}: {}", common::BUILD_FMU_FIRST));
    let path = std::env::temp_dir().join(format!("lg-glass-strength-{}.toml", std::process::id()));
    std::fs::write(&path, common::plates::shrunk_windshield().to_toml()).unwrap();
    let run = |seed: Option<i32>| {
        let i = fmu.instantiate("seed", None).unwrap();
        assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
        if let Some(s) = seed {
            assert_eq!(i.set_integer("seed", s), OK);
        }
        assert_eq!(i.setup(0.0, Some(30e-6)), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK);
        assert_eq!(i.get_integer("seed"), seed.unwrap_or(-1));
        let mut history = vec![];
        for k in 0..6 {
            assert_eq!(i.do_step(k as f64 * 5e-6, 5e-6), OK);
            history.push((
                i.get_integer("broken_bonds"),
                i.get_real("crack_time").to_bits(),
                i.get_real("deflection").to_bits(),
            ));
        }
        history
    };
    let (scene, zero, four, four_again, five) = (run(None), run(Some(0)), run(Some(4)), run(Some(4)), run(Some(5)));
    std::fs::remove_file(&path).ok();
    println!("broken bonds at 30 us: seed 0 {}, 4 {}, 5 {}", zero[5].0, four[5].0, five[5].0);
    assert_eq!(scene, zero, "the scene's seed is 0");
    assert_eq!(four, four_again);
    assert_ne!(four, five);
    assert_ne!(four, zero);
}
