//! Sequential brittle fracture of the DE subdomain (section 2.3): every glass bond is connective,
//! then cohesive, then broken, and each change is recorded with its time; the place is the bond
//! (its two DEs and their midpoint).
//!
//! # Onset, and the equivalent area A
//! A connective bond leaves the connective state when its tensile traction f_n / A reaches the
//! tensile strength sigma_c. We define the equivalent area A of a bond by the uniaxial test that
//! the strength comes from: under a uniaxial stress sigma along the bond's own direction the
//! lattice strain along it is sigma / E, so the bond (length L, normal stiffness k_n) carries
//! f_n = k_n L sigma / E; with A = k_n L / E the traction f_n / A is exactly sigma. The onset
//! criterion f_n / A >= sigma_c is then the bond strain criterion delta_n / L >= sigma_c / E,
//! independent of the kind of the bond and of the surface compensation of its stiffness. At
//! r = 0.5 mm and nu = 0.2, A is 1.48 r^2 for an interior face bond and 1.83 r^2 for an edge
//! bond (half share); a plane normal to a lattice axis is crossed per cell (area 4 r^2) by one
//! face and four edge bonds, sum A = 8.8 r^2, so a fully broken plane dissipates 2.2 G_f per unit
//! area through the cohesive law.
//!
//! Shear alone does not start a crack: glass fails in tension (mode I); once the bond is
//! cohesive, the mixed-mode law of [`crate::material::cohesive`] governs.
//!
//! # Each bond's strength
//! sigma_c is the bond's own ([`Fracture::with_strengths`]: drawn from the Weibull law of the
//! glass surface it is at, [`crate::solver::glass_strength`]), and its cohesive law starts from
//! it. A flawed bond's strength may fall over time by subcritical growth of its flaw
//! ([`crate::material::subcritical_growth`]): at every evaluation, over the time since the last
//! one at the stress it has now (a right-endpoint rule; re-evaluating at one time grows
//! nothing), while the stress is at least K_th / K_IC of the strength; a flaw grown through the
//! stress fails at that stress, which its cohesive law then starts from.
//!
//! # Energy
//! The cohesive separation is measured from the onset (extrinsic law), so the connective spring's
//! energy at onset, 1/2 k_n delta_n^2 + 1/2 k_s |delta_s|^2, is no longer recoverable: it is
//! counted as dissipated at that instant (at r = 0.5 mm it is about 13 G_f A for a face bond,
//! since the critical separation 2 G_f / sigma_c = 0.2 um is far below the elastic stretch
//! sigma_c L / E = 1.35 um at onset: at this mesh size glass is brittle). The cohesive force's
//! work on the separation, W = integral f . d(delta), is integrated with the trapezoidal rule
//! over the steps (second order, like the central-difference step); of it 1/2 f . d is
//! recoverable (the unloading line of Fig. 2) and the rest dissipated. A bond pulled open in pure
//! mode I or pure shear dissipates exactly G_f A in the cohesive law.
//!
//! # Forces
//! The cohesive force f acts on the attached points as a connective bond's does (+f on i, -f on
//! j), with the moments (a_i + R_i delta_0) x f on i and -a_j x f on j: exactly the generalised
//! forces of the work f . d(delta) with delta = gap - R_i delta_0, so the work above is the energy
//! the bond takes from the DEs.

use super::bond::{bond_forces, BondState};
use super::bond_kernel::{LatticeScratch, OnsetArg};
use super::fragment_contact::contact_force;
use super::Bonds;
use crate::exec::parallel::{colour_sum, Scatter, SyncPtr, Team};
use crate::material::cohesive::CohesiveLaw;
use crate::material::subcritical_growth::SubcriticalGrowth;
use crate::{Mat3, Vec3};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

const NONE: u32 = u32::MAX;

/// Energies of the fracture model at one evaluation, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FractureEnergy {
    /// Energy of the connective bonds.
    pub connective: f64,
    /// Recoverable energy of the cohesive bonds (1/2 f . d).
    pub cohesive: f64,
    /// Energy of the contacts between DEs whose bond left the connective state.
    pub contact: f64,
}

/// Fracture state of all bonds of a lattice, struct-of-arrays. The cohesive bonds and the
/// contact pairs are kept in lists reserved for every bond at construction, so no step allocates.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Fracture {
    /// The cohesive law.
    pub law: CohesiveLaw,
    /// State of each bond.
    pub state: Vec<BondState>,
    /// Time each bond became cohesive, s (-1 if it has not).
    pub onset_time: Vec<f64>,
    /// Time each bond broke, s (-1 if it has not).
    pub break_time: Vec<f64>,
    /// Onset stretch sigma_c L / E of each bond at the start, m (sigma_c its strength).
    #[serde(skip)]
    critical_stretch: Arc<Vec<f64>>,
    /// Strength sigma_c of each bond at the start, Pa.
    #[serde(skip)]
    strength: Arc<Vec<f64>>,
    /// Whether each bond's strength is a surface flaw's, which grows subcritically.
    #[serde(skip)]
    flawed: Arc<Vec<bool>>,
    /// Subcritical growth of the flawed bonds (their strengths as they fall), if on.
    growth: Option<BondGrowth>,
    /// Equivalent area A = k_n L / E of each bond, m^2.
    #[serde(skip)]
    area: Arc<Vec<f64>>,
    /// Slot of each bond in the cohesive list (NONE if not cohesive).
    slot: Vec<u32>,
    /// Bonds that reached their onset in the current evaluation (all false between evaluations).
    pending: Vec<bool>,
    /// How many per chunk of the bond schedule (all 0 between evaluations).
    flagged: Vec<u32>,
    // cohesive bonds (SoA)
    coh_bond: Vec<u32>,
    /// The strength the law starts from (the bond's at its onset), Pa.
    coh_strength: Vec<f64>,
    /// Gap at onset in DE i's body frame, m.
    coh_onset_gap: Vec<Vec3>,
    /// History variable delta_eff^max, m.
    coh_max: Vec<f64>,
    /// Force and separation at the last evaluation (for the work integral).
    coh_force: Vec<Vec3>,
    coh_separation: Vec<Vec3>,
    /// Work of the cohesive force so far, J.
    coh_work: Vec<f64>,
    /// Bonds in contact mode (those not connective: cohesive or broken) per chunk of the bond
    /// schedule (the contact pass skips the chunks with none).
    contact_per_chunk: Vec<u32>,
    /// Contact rest distance of each bond, m: the reference distance L_0, or the centre distance
    /// at onset if that was shorter (a pair turned by rotating fragments may start cohesive inside
    /// L_0; the contact must not push it out with energy it never stored).
    contact_rest: Vec<f64>,
    /// Ply of each DE (index into the scene's plies).
    #[serde(skip)]
    de_ply: Arc<Vec<u8>>,
    /// Broken bonds per ply.
    broken_per_ply: Vec<u32>,
    /// Time of the first onset, s.
    first_onset: Option<f64>,
    /// Connective energy of the bonds at their onset, J (dissipated, see the module doc).
    onset_energy: f64,
    /// Cohesive work of the bonds that have broken, J (dissipated).
    broken_work: f64,
}

/// The subcritical growth of the flawed bonds: their strengths and onset stretches now.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct BondGrowth {
    /// The law.
    law: SubcriticalGrowth,
    /// Time of the last growth, s.
    time: f64,
    /// Strength of each bond, Pa.
    strength: Vec<f64>,
    /// Onset stretch of each bond, m.
    critical: Vec<f64>,
}

impl Fracture {
    /// Fracture state for `bonds` (all connective), of DEs with plies `de_ply`; `ply_modulus`
    /// holds the Young's modulus of each ply, Pa. Every bond has the law's strength.
    pub fn new(law: CohesiveLaw, bonds: &Bonds, de_ply: Vec<u8>, ply_modulus: &[f64]) -> Fracture {
        let n = bonds.len();
        Fracture::with_strengths(law, bonds, de_ply, ply_modulus, vec![law.strength; n], vec![false; n], None)
    }

    /// [`Fracture::new`] with the strength of each bond (Pa) in place of the law's, the bonds
    /// whose strength is a surface flaw's (`flawed`), and the subcritical growth of those flaws.
    pub fn with_strengths(
        law: CohesiveLaw,
        bonds: &Bonds,
        de_ply: Vec<u8>,
        ply_modulus: &[f64],
        strength: Vec<f64>,
        flawed: Vec<bool>,
        growth: Option<SubcriticalGrowth>,
    ) -> Fracture {
        let n = bonds.len();
        assert!(strength.len() == n && flawed.len() == n, "a strength and a flaw flag per bond");
        let length: Vec<f64> = bonds.half.iter().map(|h| 2.0 * h.norm()).collect();
        let modulus: Vec<f64> = bonds.i.iter().map(|&i| ply_modulus[de_ply[i as usize] as usize]).collect();
        let critical: Vec<f64> = (0..n).map(|b| strength[b] * length[b] / modulus[b]).collect();
        let growth =
            growth.map(|law| BondGrowth { law, time: 0.0, strength: strength.clone(), critical: critical.clone() });
        Fracture {
            law,
            state: vec![BondState::Connective; n],
            onset_time: vec![-1.0; n],
            break_time: vec![-1.0; n],
            critical_stretch: Arc::new(critical),
            strength: Arc::new(strength),
            flawed: Arc::new(flawed),
            growth,
            area: Arc::new((0..n).map(|b| bonds.normal[b] * length[b] / modulus[b]).collect()),
            slot: vec![NONE; n],
            pending: vec![false; n],
            flagged: vec![0; bonds.schedule.chunks()],
            coh_bond: Vec::with_capacity(n),
            coh_strength: Vec::with_capacity(n),
            coh_onset_gap: Vec::with_capacity(n),
            coh_max: Vec::with_capacity(n),
            coh_force: Vec::with_capacity(n),
            coh_separation: Vec::with_capacity(n),
            coh_work: Vec::with_capacity(n),
            contact_per_chunk: vec![0; bonds.schedule.chunks()],
            contact_rest: length.clone(),
            de_ply: Arc::new(de_ply),
            broken_per_ply: vec![0; ply_modulus.len()],
            first_onset: None,
            onset_energy: 0.0,
            broken_work: 0.0,
        }
    }

    /// Restores the reserved capacity of the lists (lost when a state is deserialised).
    pub fn reserve(&mut self) {
        let n = self.state.len();
        self.coh_bond.reserve(n - self.coh_bond.len());
        let k = n - self.coh_bond.len();
        self.coh_strength.reserve(k);
        self.coh_onset_gap.reserve(k);
        self.coh_max.reserve(k);
        self.coh_force.reserve(k);
        self.coh_separation.reserve(k);
        self.coh_work.reserve(k);
    }

    /// Completes a fracture state read from a saved state with the immutable parts of `base`
    /// (the same bonds).
    pub fn attach(&mut self, base: &Fracture) -> Result<(), String> {
        let n = base.critical_stretch.len();
        let chunks = base.contact_per_chunk.len();
        if self.state.len() != n
            || self.pending.len() != n
            || self.law != base.law
            || self.flagged.len() != chunks
            || self.contact_per_chunk.len() != chunks
            || self.growth.is_some() != base.growth.is_some()
            || self.growth.as_ref().is_some_and(|g| g.strength.len() != n || g.critical.len() != n)
        {
            return Err("the saved fracture state does not match the model's bonds or law".into());
        }
        self.critical_stretch = Arc::clone(&base.critical_stretch);
        self.strength = Arc::clone(&base.strength);
        self.flawed = Arc::clone(&base.flawed);
        self.area = Arc::clone(&base.area);
        self.de_ply = Arc::clone(&base.de_ply);
        self.reserve();
        Ok(())
    }

    /// Equivalent area A of bond `b`, m^2.
    pub fn area(&self, b: usize) -> f64 {
        self.area[b]
    }

    /// Strength of bond `b` at the start, Pa.
    pub fn initial_strength(&self, b: usize) -> f64 {
        self.strength[b]
    }

    /// Strength of bond `b` now (lower than at the start once its flaw has grown), Pa.
    pub fn strength(&self, b: usize) -> f64 {
        self.growth.as_ref().map_or(self.strength[b], |g| g.strength[b])
    }

    /// Whether bond `b`'s strength is a surface flaw's (which grows with subcritical growth on).
    pub fn is_flawed(&self, b: usize) -> bool {
        self.flawed[b]
    }

    /// Time at which the first bond left the connective state, s.
    pub fn first_onset(&self) -> Option<f64> {
        self.first_onset
    }

    /// Number of bonds now cohesive.
    pub fn cohesive_bonds(&self) -> usize {
        self.coh_bond.len()
    }

    /// The crack area of the broken bonds, m^2, and the largest in-plane (x, z) distance from
    /// `centre` of a broken bond's reference midpoint, m. The area is the sum of the broken bonds'
    /// equivalent areas A over 2.2: a plane normal to a lattice axis is crossed per cell (4 r^2) by
    /// bonds of sum A = 8.8 r^2 (module doc), so a fully broken plane of area S counts S.
    pub fn broken_extent(&self, bonds: &Bonds, de_x0: &[Vec3], centre: (f64, f64)) -> (f64, f64) {
        let (mut area, mut radius) = (0.0, 0.0f64);
        for b in 0..self.state.len() {
            if self.state[b] == BondState::Broken {
                area += self.area[b];
                let mid = de_x0[bonds.i[b] as usize] + bonds.half[b];
                radius = radius.max((mid.x - centre.0).hypot(mid.z - centre.1));
            }
        }
        (area / 2.2, radius)
    }

    /// Number of broken bonds.
    pub fn broken_bonds(&self) -> usize {
        self.broken_per_ply.iter().map(|&c| c as usize).sum()
    }

    /// Number of plies with at least one broken bond.
    pub fn cracked_plies(&self) -> usize {
        self.broken_per_ply.iter().filter(|&&c| c > 0).count()
    }

    /// Broken bonds per ply.
    pub fn broken_per_ply(&self) -> &[u32] {
        &self.broken_per_ply
    }

    /// Ply of DE `d`.
    pub fn ply_of(&self, d: usize) -> usize {
        self.de_ply[d] as usize
    }

    /// Connective energy the bonds held at their onset, J (counted as dissipated).
    pub fn onset_energy(&self) -> f64 {
        self.onset_energy
    }

    /// Work of the cohesive forces so far (cohesive and broken bonds), J.
    pub fn cohesive_work(&self) -> f64 {
        self.broken_work + self.coh_work.iter().sum::<f64>()
    }

    /// Energy dissipated by fracture so far, given the recoverable cohesive energy `recoverable`
    /// of the last evaluation, J.
    pub fn dissipated(&self, recoverable: f64) -> f64 {
        self.onset_energy + self.cohesive_work() - recoverable
    }

    /// Contact rest distance of bond `b` (acting once the bond has left the connective state), m.
    pub fn contact_rest(&self, b: usize) -> f64 {
        self.contact_rest[b]
    }

    /// Cohesive force on i's attached point of bond `b` and its arm from i (incl. the onset gap)
    /// at the last evaluation, if the bond is cohesive.
    pub fn cohesive_force(&self, b: usize, rot_i: &Mat3, half: &Vec3) -> Option<(Vec3, Vec3)> {
        let k = self.slot[b];
        (k != NONE).then(|| {
            let k = k as usize;
            (self.coh_force[k], rot_i * half + rot_i * self.coh_onset_gap[k])
        })
    }

    /// Adds the forces and moments of all bonds (connective springs, cohesive law, contact of
    /// separated neighbours) and moves bonds through their states at time `time`; returns the
    /// energies if `ENERGY` (the work integral is kept in any case).
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate<const ENERGY: bool>(
        &mut self,
        bonds: &Bonds,
        x: &[Vec3],
        rot: &[Mat3],
        f: &mut [Vec3],
        m: &mut [Vec3],
        time: f64,
    ) -> FractureEnergy {
        self.accumulate_on::<ENERGY>(None, bonds, x, rot, f, m, time, &mut [], &mut LatticeScratch::default())
    }

    /// [`Fracture::accumulate`] with the connective bonds on a team (the chunks of each colour
    /// concurrently), `partial` holding at least one value per chunk; the state changes and the
    /// cohesive and contact bonds follow on the caller, in bond order. The same result for every
    /// team.
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate_on<const ENERGY: bool>(
        &mut self,
        team: Option<&Team>,
        bonds: &Bonds,
        x: &[Vec3],
        rot: &[Mat3],
        f: &mut [Vec3],
        m: &mut [Vec3],
        time: f64,
        partial: &mut [f64],
        scratch: &mut LatticeScratch,
    ) -> FractureEnergy {
        let mut e = FractureEnergy::default();
        let sched = &bonds.schedule;
        assert!(sched.isa.is_some() || bonds.is_empty(), "Bonds::schedule not called");
        // connective bonds: the vectorised elastic kernel of `Bonds::accumulate`, flagging the
        // bonds that reach their onset stretch (and counting them per chunk); those start their
        // cohesive state afterwards, in bond order, with no force this evaluation
        // the flaws grow over the time since the last evaluation (none at a second evaluation
        // at the same time)
        let critical = match self.growth.as_mut() {
            None => OnsetArg::Fixed(&self.critical_stretch),
            Some(g) => {
                let dt = time - g.time;
                g.time = time;
                if dt > 0.0 {
                    OnsetArg::Growing {
                        critical: &mut g.critical,
                        strength: &mut g.strength,
                        flawed: &self.flawed,
                        step: g.law.step(dt),
                    }
                } else {
                    OnsetArg::Fixed(&g.critical)
                }
            }
        };
        e.connective = super::bond_kernel::accumulate_connective::<ENERGY>(
            bonds,
            team,
            &self.state,
            critical,
            x,
            rot,
            f,
            m,
            &mut self.pending,
            &mut self.flagged,
            partial,
            scratch,
        );
        for k in 0..sched.chunks() {
            if std::mem::take(&mut self.flagged[k]) == 0 {
                continue;
            }
            for b in sched.bond_start[k] as usize..sched.bond_start[k + 1] as usize {
                if std::mem::take(&mut self.pending[b]) {
                    let (i, j) = (bonds.i[b] as usize, bonds.j[b] as usize);
                    let r =
                        bond_forces(&x[i], &x[j], &rot[i], &rot[j], &bonds.half[b], bonds.normal[b], bonds.shear[b]);
                    let gap = (x[j] + r.arm_j) - (x[i] + r.arm_i);
                    self.begin_cohesive(k, b, rot[i].transpose() * gap, (x[j] - x[i]).norm(), r.energy, time);
                }
            }
        }
        // cohesive bonds
        let mut k = 0;
        while k < self.coh_bond.len() {
            let b = self.coh_bond[k] as usize;
            let (i, j) = (bonds.i[b] as usize, bonds.j[b] as usize);
            let arm_i = rot[i] * bonds.half[b];
            let arm_j = -(rot[j] * bonds.half[b]);
            let onset = rot[i] * self.coh_onset_gap[k];
            let sep = (x[j] + arm_j) - (x[i] + arm_i) - onset;
            let dx = x[j] - x[i];
            let n = dx / dx.norm();
            let law = CohesiveLaw { strength: self.coh_strength[k], ..self.law };
            let resp = law.response(&sep, &n, self.area[b], self.coh_max[k]);
            let g = resp.force;
            self.coh_work[k] += 0.5 * (self.coh_force[k] + g).dot(&(sep - self.coh_separation[k]));
            self.coh_force[k] = g;
            self.coh_separation[k] = sep;
            self.coh_max[k] = resp.max_separation;
            f[i] += g;
            f[j] -= g;
            m[i] += (arm_i + onset).cross(&g);
            m[j] -= arm_j.cross(&g);
            if resp.broken {
                self.break_bond(k, b, bonds, time);
                continue;
            }
            if ENERGY {
                e.cohesive += 0.5 * g.dot(&sep);
            }
            k += 1;
        }
        // contact of the DEs whose bond is no longer connective: chunk by chunk of the bond
        // schedule, the chunks of one colour concurrently (they share no DE), each chunk's bonds
        // in bond order (the same sums for every team)
        let (state, rest, per_chunk) = (&self.state, &self.contact_rest, &self.contact_per_chunk);
        let fp = SyncPtr::new(f);
        e.contact = colour_sum(team, &sched.colour_start, partial, &|k| {
            if per_chunk[k] == 0 {
                return 0.0;
            }
            // SAFETY: chunks of one colour write disjoint DEs; colours run one after another
            let f = unsafe { Scatter::from_raw(fp) };
            let mut energy = 0.0;
            for b in sched.bond_start[k] as usize..sched.bond_start[k + 1] as usize {
                if state[b] == BondState::Connective {
                    continue;
                }
                let (i, j) = (bonds.i[b] as usize, bonds.j[b] as usize);
                let (fi, w) = contact_force(&x[i], &x[j], rest[b], bonds.normal[b]);
                f.add(i, fi);
                f.sub(j, fi);
                if ENERGY {
                    energy += w;
                }
            }
            energy
        });
        e
    }

    /// Bond `b`, of chunk `chunk` of the bond schedule, leaves the connective state.
    fn begin_cohesive(&mut self, chunk: usize, b: usize, onset_gap_local: Vec3, distance: f64, energy: f64, time: f64) {
        self.state[b] = BondState::Cohesive;
        self.onset_time[b] = time;
        self.first_onset.get_or_insert(time);
        self.onset_energy += energy;
        self.slot[b] = self.coh_bond.len() as u32;
        self.coh_bond.push(b as u32);
        self.coh_strength.push(self.strength(b));
        self.coh_onset_gap.push(onset_gap_local);
        self.coh_max.push(0.0);
        self.coh_force.push(Vec3::zeros());
        self.coh_separation.push(Vec3::zeros());
        self.coh_work.push(0.0);
        self.contact_per_chunk[chunk] += 1;
        self.contact_rest[b] = self.contact_rest[b].min(distance);
    }

    fn break_bond(&mut self, k: usize, b: usize, bonds: &Bonds, time: f64) {
        self.state[b] = BondState::Broken;
        self.break_time[b] = time;
        self.broken_work += self.coh_work[k];
        self.broken_per_ply[self.de_ply[bonds.i[b] as usize] as usize] += 1;
        self.slot[b] = NONE;
        self.coh_bond.swap_remove(k);
        self.coh_strength.swap_remove(k);
        self.coh_onset_gap.swap_remove(k);
        self.coh_max.swap_remove(k);
        self.coh_force.swap_remove(k);
        self.coh_separation.swap_remove(k);
        self.coh_work.swap_remove(k);
        if k < self.coh_bond.len() {
            self.slot[self.coh_bond[k] as usize] = k as u32;
        }
    }
}
