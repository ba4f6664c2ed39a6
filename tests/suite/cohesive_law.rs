//! One bond pulled apart at constant speed (issue 4, test a): the traction-separation curve of
//! Eq. (3), the dissipated energy G_f A, unloading and reloading along the history line, the
//! mixed mode of Eq. (7), and contact once the bond has let go. The reference is the law as
//! written in the paper, evaluated by hand here from the positions the test imposes.
//!
//! # Round-off, the scale of the tight tolerances
//! The law is evaluated from the DE centres, which sit at x ~ 2R = 1e-3 m, so the imposed
//! position x_1 = 2R + gap is rounded to half an ulp(1e-3 m) = 1.1e-19 m, the library's
//! x_1 - R adds half an ulp(5e-4 m), and the gap stored at onset carries the same two roundings;
//! the remaining subtractions are exact (Sterbenz). The separation d is therefore off by at most
//! 3.3e-19 m in x (nothing in y or z, which carry no offset). The forces are linear in d on
//! every branch of Eq. (3)-(7), so this is a relative error of the force of 3.3e-19 m / d on the
//! unloading line (d >= 0.1 delta_c = 2e-8 m: 1.6e-11; measured 8.3e-12), of 3.3e-19 m /
//! (delta_c - d) on the softening branch (1.6e-12 of sigma_c A at worst, measured 8.7e-13;
//! 3.3e-12 at delta_c / 2, measured 5.7e-13) and of 3.3e-19 m / 1 um = 3.3e-13 for the contact
//! (measured 8.4e-14). The mixed-mode test comes closest to the tolerance: its first samples
//! are only 1e-10 m open, so the direction of the force is off by up to 3.3e-19 m / delta_eff
//! (measured 1.4e-10 of sigma_c A), and its last sample before the break is 1.1e-10 m short of
//! delta_c, where t_eff = sigma_c (1 - delta_eff / delta_c) is off by delta(delta_eff) /
//! (delta_c - delta_eff) relative (measured 5.4e-10; IEEE arithmetic without fused operations is
//! deterministic, so these values are reproducible). The tolerance ROUND_OFF = 1e-9 lies above
//! every one of these and far below any error of the law itself (a wrong factor, branch or
//! history is a relative error of order 1). Each test prints its worst error. Quantities the
//! library computes with the same formula as the test (A, delta_c) agree to a few ulp
//! (eps = 2.2e-16): 1e-15.

use approx::assert_relative_eq;
use laminated_glass::de::{lattice, BondState, Bonds, CohesiveLaw, Fracture};
use laminated_glass::scene::Material;
use laminated_glass::{Mat3, Vec3};

const R: f64 = 0.5e-3;

/// Round-off tolerance of the force checks, relative (see the module doc).
const ROUND_OFF: f64 = 1e-9;

struct Pair {
    bonds: Bonds,
    fracture: Fracture,
    x: [Vec3; 2],
    rot: [Mat3; 2],
    time: f64,
}

impl Pair {
    fn new(shear_factor: f64) -> Pair {
        let k = lattice::kind1(&Material::GLASS, R);
        let mut bonds = Bonds {
            i: vec![0],
            j: vec![1],
            half: vec![Vec3::new(R, 0.0, 0.0)],
            normal: vec![k.normal],
            shear: vec![k.shear],
            ..Default::default()
        };
        bonds.schedule(laminated_glass::exec::simd::Isa::detect());
        let law = CohesiveLaw { strength: 100e6, fracture_energy: 10.0, shear_factor };
        let fracture = Fracture::new(law, &bonds, vec![0, 0], &[Material::GLASS.youngs_modulus]);
        Pair {
            bonds,
            fracture,
            x: [Vec3::zeros(), Vec3::new(2.0 * R, 0.0, 0.0)],
            rot: [Mat3::identity(); 2],
            time: 0.0,
        }
    }

    /// Moves DE 1 to `gap` (its attached-point gap from DE 0's) and returns the force on DE 0.
    fn at(&mut self, gap: Vec3) -> Vec3 {
        self.x[1] = Vec3::new(2.0 * R, 0.0, 0.0) + gap;
        let mut f = [Vec3::zeros(); 2];
        let mut m = [Vec3::zeros(); 2];
        self.time += 1e-9;
        self.fracture.accumulate::<true>(&self.bonds, &self.x, &self.rot, &mut f, &mut m, self.time);
        f[0]
    }

    fn law(&self) -> CohesiveLaw {
        self.fracture.law
    }

    /// Pulls along x in `steps` equal increments until the bond leaves the connective state;
    /// returns the gap at onset.
    fn pull_to_onset(&mut self, steps: usize) -> Vec3 {
        let law = self.law();
        let onset_stretch = law.strength * 2.0 * R / Material::GLASS.youngs_modulus;
        for k in 1..=steps {
            let gap = Vec3::new(1.5 * onset_stretch * k as f64 / steps as f64, 0.0, 0.0);
            self.at(gap);
            if self.fracture.state[0] != BondState::Connective {
                return gap;
            }
        }
        panic!("no onset");
    }
}

/// |a / b - 1|.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The bond leaves the connective state when its traction f_n / A first reaches sigma_c
/// (section 2.3), and A = k_n L / E (the uniaxial-stress definition of `de::fracture`).
#[test]
fn onset_at_the_tensile_strength() {
    let mut p = Pair::new(1.0);
    let steps = 100_000;
    let onset = p.pull_to_onset(steps);
    // The connective force at onset over A is the strength, to one pull increment: the pull
    // reaches 1.5 x the onset stretch in `steps` increments, so the first increment at or past
    // the onset overshoots it by at most 1.5 / steps = 1.5e-5 relative.
    let k = p.bonds.normal[0];
    let traction = k * onset.x / p.fracture.area(0);
    let increment = 1.5 / steps as f64;
    assert!(traction >= 100e6 && traction <= 100e6 * (1.0 + increment), "onset traction {traction:e} Pa");
    // A = k_n L / E: uniaxial tension sigma along the bond gives traction sigma. The library
    // computes the same product of three rounded operations (L = 2 |half| = 2R exactly, as
    // sqrt(R^2) = R in IEEE arithmetic), so the two agree to a few ulp: 1e-15 = 4.5 eps.
    assert_relative_eq!(p.fracture.area(0), k * 2.0 * R / Material::GLASS.youngs_modulus, max_relative = 1e-15);
}

/// Loading in pure mode I from the onset to beyond delta_c: the force is Eq. (3),
/// sigma_c A (1 - delta / delta_c), zero from delta_c on, the bond ends broken, and the work of
/// the cohesive force is the area of the triangle of Fig. 2, G_f A.
#[test]
fn pure_mode_one_follows_eq3_and_dissipates_gf_a() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let law = p.law();
    let (dc, a) = (law.critical_separation(), p.fracture.area(0));
    // delta_c = 2 G_f / sigma_c, the same two rounded operations as the library: 1e-15
    assert_relative_eq!(dc, 2.0 * 10.0 / 100e6, max_relative = 1e-15);
    let steps = 2000;
    let mut max_dev: f64 = 0.0;
    for k in 1..=steps + 10 {
        let d = 1.005 * dc * k as f64 / steps as f64;
        // the force on DE 0 pulls it towards DE 1 (+x) with f_n of Eq. (3)
        let f = p.at(onset + Vec3::new(d, 0.0, 0.0)).x;
        let expected = if d < dc { 100e6 * a * (1.0 - d / dc) } else { 0.0 };
        max_dev = max_dev.max((f - expected).abs());
    }
    println!("Eq. (3): worst deviation {:.2e} of sigma_c A", max_dev / (100e6 * a));
    // absolute, in units of sigma_c A: the round-off of the module doc
    assert!(max_dev <= ROUND_OFF * 100e6 * a, "deviation from Eq. (3): {max_dev:e} N");
    assert_eq!(p.fracture.state[0], BondState::Broken);
    // Dissipated in the cohesive law: G_f A. The trapezoid rule of the work integral is exact on
    // the linear softening branch; only the step that straddles delta_c (from d_k < delta_c to
    // d_k + h, where the force has dropped to 0) overestimates, by 1/2 f_k (d_k + h - delta_c)
    // <= 1/2 sigma_c A h^2 / delta_c = (h / delta_c)^2 G_f A, with h / delta_c = 1.005 / 2000:
    // 2.5e-7 of G_f A. Tolerance 1e-6, 4x that bound (round-off adds 1e-11).
    let w = p.fracture.cohesive_work();
    println!("cohesive work {w:.9e} J, G_f A = {:.9e} J, relative error {:.2e}", 10.0 * a, rel(w, 10.0 * a));
    assert_relative_eq!(w, 10.0 * a, max_relative = 1e-6);
}

/// Half way down the softening branch the force on DE 0 points to DE 1 (the bond pulls the
/// pair together) with half the strength, Eq. (3) at delta = delta_c / 2.
#[test]
fn force_on_de0_points_to_de1_while_cohesive() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let dc = p.law().critical_separation();
    let f = p.at(onset + Vec3::new(0.5 * dc, 0.0, 0.0));
    assert!(f.x > 0.0, "cohesive force on DE 0 {f:?} must pull it towards DE 1");
    println!("at delta_c / 2: relative error {:.2e}", rel(f.x, 0.5 * 100e6 * p.fracture.area(0)));
    assert_relative_eq!(f.x, 0.5 * 100e6 * p.fracture.area(0), max_relative = ROUND_OFF);
}

/// Fig. 2: from a history delta_max = 0.4 delta_c the bond unloads and reloads along the line
/// to the origin (t = sigma_c (1 - 0.4) delta / (0.4 delta_c)), the closed loop dissipates
/// nothing, and beyond delta_max it softens again along Eq. (3).
#[test]
fn unloading_and_reloading_follow_the_line_to_the_origin() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let (dc, a) = (p.law().critical_separation(), p.fracture.area(0));
    let at = |p: &mut Pair, d: f64| p.at(onset + Vec3::new(d, 0.0, 0.0)).x;
    let n = 400;
    for k in 1..=n {
        at(&mut p, 0.4 * dc * k as f64 / n as f64);
    }
    let t_max = 100e6 * (1.0 - 0.4);
    let w_peak = p.fracture.cohesive_work();
    // unload to 0.1 dc and back: linear, through the origin, no dissipation in the loop
    // (relative round-off: delta >= 0.1 delta_c, see the module doc)
    let mut worst: f64 = 0.0;
    for k in (0..n).rev() {
        let d = 0.1 * dc + 0.3 * dc * k as f64 / n as f64;
        let f = at(&mut p, d);
        worst = worst.max(rel(f, t_max * a * d / (0.4 * dc)));
        assert_relative_eq!(f, t_max * a * d / (0.4 * dc), max_relative = ROUND_OFF);
    }
    for k in 1..=n {
        let d = 0.1 * dc + 0.3 * dc * k as f64 / n as f64;
        let f = at(&mut p, d);
        worst = worst.max(rel(f, t_max * a * d / (0.4 * dc)));
        assert_relative_eq!(f, t_max * a * d / (0.4 * dc), max_relative = ROUND_OFF);
    }
    // The work of the closed loop is zero: the trapezoid rule on a line through the origin
    // telescopes to 1/2 c (d_end^2 - d_start^2), and the loop ends at the position it started
    // from (the same rounded d); what remains is the rounding of 800 sums, ~800 eps = 2e-13.
    let loop_work = rel(p.fracture.cohesive_work(), w_peak);
    println!("unloading line: worst relative error {worst:.2e}; closed loop work {loop_work:.2e} of the work so far");
    assert_relative_eq!(p.fracture.cohesive_work(), w_peak, max_relative = ROUND_OFF);
    // beyond the history it softens again along Eq. (3)
    let f = at(&mut p, 0.6 * dc);
    assert_relative_eq!(f, 100e6 * a * 0.4, max_relative = ROUND_OFF);
    assert_eq!(p.fracture.state[0], BondState::Cohesive);
}

/// Opening along a fixed mixed direction (delta_n = delta_s = s, eta = 2): the force is
/// f = A t_eff (delta_n n + eta delta_s) / delta_eff with delta_eff of Eq. (7), its magnitude is
/// A t_eff, and the bond breaks when delta_eff reaches delta_c.
#[test]
fn mixed_mode_follows_eq7() {
    let eta = 2.0;
    let mut p = Pair::new(eta);
    let onset = p.pull_to_onset(10_000);
    let (dc, a) = (p.law().critical_separation(), p.fracture.area(0));
    // open along a fixed mixed direction: delta_n = s, delta_s = s in y
    let n = 1000;
    let ds_step = 0.5 * dc / n as f64;
    let mut broke_at = None;
    let (mut worst_vec, mut worst_norm): (f64, f64) = (0.0, 0.0);
    for k in 1..=n {
        let s = ds_step * k as f64;
        let sep = Vec3::new(s, s, 0.0);
        // the force pulling DE 1's point back, as the bond does on DE 1
        let f = -p.at(onset + sep);
        // Eq. (7) with the bond direction of the current centres
        let d = p.x[1] - p.x[0];
        let nrm = d / d.norm();
        let dn = sep.dot(&nrm);
        let ds = sep - nrm * dn;
        let eff = (dn * dn + (eta * ds.norm()).powi(2)).sqrt();
        if eff >= dc {
            broke_at.get_or_insert(s);
            assert_eq!(f, Vec3::zeros());
            continue;
        }
        let t = 100e6 * (1.0 - eff / dc);
        let expected = (nrm * dn + ds * eta) * (a * t / eff);
        // absolute in sigma_c A, and relative for |f| = A t_eff (module doc)
        worst_vec = worst_vec.max((-f - expected).norm() / (100e6 * a));
        worst_norm = worst_norm.max(rel((-f).norm(), a * t));
        assert_relative_eq!((-f - expected).norm(), 0.0, epsilon = ROUND_OFF * 100e6 * a);
        assert_relative_eq!((-f).norm(), a * t, max_relative = ROUND_OFF);
    }
    println!("Eq. (7): worst force error {worst_vec:.2e} of sigma_c A, worst |f| error {worst_norm:.2e}");
    // Broken once delta_eff = sqrt(dn^2 + eta^2 ds^2) reached delta_c. For sep = (s, s) along
    // the centre line, delta_eff = sqrt(5) s, so the bond breaks at the first s_k >= s* =
    // delta_c / sqrt(5), i.e. within one increment of s* (from above). The centre line is
    // tilted by theta = s / 2R <= 1e-4 rad by the opening in y itself, which makes
    // delta_eff = sqrt(5) s (1 - 0.6 theta) and moves s* up by 0.6 theta < 1e-4 relative.
    let s_break = broke_at.expect("the bond broke");
    let s_star = dc / 5f64.sqrt();
    println!("broke at s = {s_break:.6e} m, delta_c / sqrt(5) = {s_star:.6e} m, increment {ds_step:.1e} m");
    assert!(
        s_break >= s_star && s_break < s_star * (1.0 + 1e-4) + ds_step,
        "broke at s = {s_break:e} m, not within one increment ({ds_step:e} m) above delta_c / sqrt(5) = {s_star:e} m"
    );
    assert_eq!(p.fracture.state[0], BondState::Broken);
}

/// A broken bond carries nothing in tension and pushes back in compression with its own normal
/// stiffness k_n times the overlap (the contact of `de::fragment_contact`).
#[test]
fn compression_only_contact_after_breaking() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let dc = p.law().critical_separation();
    p.at(onset + Vec3::new(2.0 * dc, 0.0, 0.0));
    assert_eq!(p.fracture.state[0], BondState::Broken);
    // in tension: nothing
    assert_eq!(p.at(Vec3::new(1e-6, 0.0, 0.0)), Vec3::zeros());
    // Overlap of 1 um: k_n times the overlap, pushing DE 0 away (-x). The overlap is
    // 2R - |x_1 - x_0| with positions ~1e-3 m: off by less than 3.3e-19 m, 3.3e-13 of the 1 um
    // (module doc), so ROUND_OFF as in the other tests.
    let f = p.at(Vec3::new(-1e-6, 0.0, 0.0));
    println!("contact: relative error {:.2e}", rel(f.x, -p.bonds.normal[0] * 1e-6));
    assert_relative_eq!(f.x, -p.bonds.normal[0] * 1e-6, max_relative = ROUND_OFF);
}
