//! One bond pulled apart at constant speed (issue 4, test a): the traction-separation curve of
//! Eq. (3), the dissipated energy G_f A, unloading and reloading along the history line, the
//! mixed mode of Eq. (7), and contact once the bond has let go. The reference is the law as
//! written in the paper, evaluated by hand here from the positions the test imposes.

use approx::assert_relative_eq;
use laminated_glass::de::{lattice, BondState, Bonds, CohesiveLaw, Fracture};
use laminated_glass::scene::Material;
use laminated_glass::{Mat3, Vec3};

const R: f64 = 0.5e-3;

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
        let bonds = Bonds {
            i: vec![0],
            j: vec![1],
            half: vec![Vec3::new(R, 0.0, 0.0)],
            normal: vec![k.normal],
            shear: vec![k.shear],
        };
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

#[test]
fn onset_at_the_tensile_strength() {
    let mut p = Pair::new(1.0);
    let steps = 100_000;
    let onset = p.pull_to_onset(steps);
    // the connective force just before onset over A is the strength (to one increment)
    let k = p.bonds.normal[0];
    let traction = k * onset.x / p.fracture.area(0);
    let increment = 1.5e-5;
    assert!(traction >= 100e6 && traction <= 100e6 * (1.0 + increment), "onset traction {traction:e} Pa");
    // A = k_n L / E: uniaxial tension sigma along the bond gives traction sigma
    assert_relative_eq!(p.fracture.area(0), k * 2.0 * R / Material::GLASS.youngs_modulus, max_relative = 1e-15);
}

#[test]
fn pure_mode_one_follows_eq3_and_dissipates_gf_a() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let law = p.law();
    let (dc, a) = (law.critical_separation(), p.fracture.area(0));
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
    assert!(max_dev <= 1e-9 * 100e6 * a, "deviation from Eq. (3): {max_dev:e} N");
    assert_eq!(p.fracture.state[0], BondState::Broken);
    // dissipated in the cohesive law: G_f A within 1% (trapezoid rule; exact but for the step
    // straddling delta_c, at most 1/steps = 0.05% of G_f A)
    let w = p.fracture.cohesive_work();
    assert_relative_eq!(w, 10.0 * a, max_relative = 0.01);
    println!("cohesive work {w:.6e} J, G_f A = {:.6e} J", 10.0 * a);
}

#[test]
fn force_on_de0_points_to_de1_while_cohesive() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let dc = p.law().critical_separation();
    let f = p.at(onset + Vec3::new(0.5 * dc, 0.0, 0.0));
    assert!(f.x > 0.0, "cohesive force on DE 0 {f:?} must pull it towards DE 1");
    assert_relative_eq!(f.x, 0.5 * 100e6 * p.fracture.area(0), max_relative = 1e-9);
}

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
    for k in (0..n).rev() {
        let d = 0.1 * dc + 0.3 * dc * k as f64 / n as f64;
        let f = at(&mut p, d);
        assert_relative_eq!(f, t_max * a * d / (0.4 * dc), max_relative = 1e-9);
    }
    for k in 1..=n {
        let d = 0.1 * dc + 0.3 * dc * k as f64 / n as f64;
        let f = at(&mut p, d);
        assert_relative_eq!(f, t_max * a * d / (0.4 * dc), max_relative = 1e-9);
    }
    // the work of the closed loop is zero (the trapezoid rule is exact on a line)
    assert_relative_eq!(p.fracture.cohesive_work(), w_peak, max_relative = 1e-9);
    // beyond the history it softens again along Eq. (3)
    let f = at(&mut p, 0.6 * dc);
    assert_relative_eq!(f, 100e6 * a * 0.4, max_relative = 1e-9);
    assert_eq!(p.fracture.state[0], BondState::Cohesive);
}

#[test]
fn mixed_mode_follows_eq7() {
    let eta = 2.0;
    let mut p = Pair::new(eta);
    let onset = p.pull_to_onset(10_000);
    let (dc, a) = (p.law().critical_separation(), p.fracture.area(0));
    // open along a fixed mixed direction: delta_n = s, delta_s = s in y
    let n = 1000;
    let mut broke_at = None;
    for k in 1..=n {
        let s = 0.5 * dc * k as f64 / n as f64;
        let sep = Vec3::new(s, s, 0.0);
        let f = -p.at(onset + sep); // force pulling DE 1's point back, as the bond does on DE 1
                                    // Eq. (7) with the bond direction of the current centres
        let d = p.x[1] - p.x[0];
        let nrm = d / d.norm();
        let dn = sep.dot(&nrm);
        let ds = sep - nrm * dn;
        let eff = (dn * dn + (eta * ds.norm()).powi(2)).sqrt();
        if eff >= dc {
            broke_at.get_or_insert(eff);
            assert_eq!(f, Vec3::zeros());
            continue;
        }
        let t = 100e6 * (1.0 - eff / dc);
        let expected = (nrm * dn + ds * eta) * (a * t / eff);
        assert_relative_eq!((-f - expected).norm(), 0.0, epsilon = 1e-9 * 100e6 * a);
        assert_relative_eq!((-f).norm(), a * t, max_relative = 1e-9);
    }
    // broken once delta_eff = sqrt(dn^2 + eta^2 ds^2) ~ sqrt(5) s reached dc: s ~ dc / sqrt(5)
    assert!(broke_at.is_some());
    assert_eq!(p.fracture.state[0], BondState::Broken);
}

#[test]
fn compression_only_contact_after_breaking() {
    let mut p = Pair::new(1.0);
    let onset = p.pull_to_onset(10_000);
    let dc = p.law().critical_separation();
    p.at(onset + Vec3::new(2.0 * dc, 0.0, 0.0));
    assert_eq!(p.fracture.state[0], BondState::Broken);
    // in tension: nothing
    assert_eq!(p.at(Vec3::new(1e-6, 0.0, 0.0)), Vec3::zeros());
    // overlap of 1 um: k_n times the overlap, pushing DE 0 away (-x)
    let f = p.at(Vec3::new(-1e-6, 0.0, 0.0));
    assert_relative_eq!(f.x, -p.bonds.normal[0] * 1e-6, max_relative = 1e-6);
}
