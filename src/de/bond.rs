//! A lattice bond: one normal and two tangential springs between the attached points of two
//! DEs (section 2.2), producing forces and moments on both (Eq. 1).
//!
//! Each bond joins DE i and DE j at the midpoint of their reference centres; the point is
//! attached rigidly to both spheres, at arm a_i = R_i s from i and a_j = -R_j s from j
//! (s = (X_j - X_i)/2). With the gap vector between the two attached points
//! delta = (x_j + a_j) - (x_i + a_i) and the current bond direction n = (x_j - x_i)/|x_j - x_i|,
//!
//!   W = 1/2 k_n (delta . n)^2 + 1/2 k_s |delta - (delta . n) n|^2.
//!
//! W is unchanged by rigid motions, so forces and moments are its exact gradient and conserve
//! linear and angular momentum. The force on i's attached point is g = dW/d delta, giving the
//! moment a_i x g (the r_in x f_in of Eq. 1); the direction change of n adds a small force pair
//! at the centres.

use super::bond_kernel::{self, Chunk, Group, LatticeScratch, Schedule};
use crate::exec::parallel::Team;
use crate::exec::simd::Isa;
use crate::{Mat3, Vec3};

/// All bonds of a lattice, struct-of-arrays.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Bonds {
    /// First DE.
    pub i: Vec<u32>,
    /// Second DE.
    pub j: Vec<u32>,
    /// Half the reference vector from i to j, m.
    pub half: Vec<Vec3>,
    /// Normal stiffness k_n, N/m.
    pub normal: Vec<f64>,
    /// Tangential stiffness k_s, N/m.
    pub shear: Vec<f64>,
    /// The chunks of the kernel's order ([`bond_kernel::order`]).
    pub chunks: Vec<Chunk>,
    /// Its groups of up to 8 bonds of one direction, chunk by chunk.
    pub groups: Vec<Group>,
    /// The bonds in blocks, chunks and colours for the vectorised kernel (built by
    /// [`Bonds::schedule`]; not part of a saved state).
    #[serde(skip)]
    pub schedule: Schedule,
}

/// Result of one bond evaluation.
#[derive(Clone, Copy, Debug)]
pub struct BondForces {
    /// Force on i at its attached point, N (the force on j's attached point is -this).
    pub attached: Vec3,
    /// Force pair at the centres from the turning of n: +this on i, -this on j, N.
    pub center: Vec3,
    /// Moment on i, N m.
    pub moment_i: Vec3,
    /// Moment on j, N m.
    pub moment_j: Vec3,
    /// Arm of the attached point from i, m.
    pub arm_i: Vec3,
    /// Arm of the attached point from j, m.
    pub arm_j: Vec3,
    /// Energy, J.
    pub energy: f64,
    /// Normal stretch delta . n of the attached points, m (positive = tension).
    pub stretch: f64,
}

/// Evaluates one bond.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn bond_forces(xi: &Vec3, xj: &Vec3, ri: &Mat3, rj: &Mat3, half: &Vec3, kn: f64, ks: f64) -> BondForces {
    let arm_i = ri * half;
    let arm_j = -(rj * half);
    let d = xj - xi;
    let len = d.norm();
    let n = d / len;
    let delta = (xj + arm_j) - (xi + arm_i);
    let dn = delta.dot(&n);
    let g = delta * ks + n * ((kn - ks) * dn);
    let h = delta * ((kn - ks) * dn);
    let geo = (h - n * h.dot(&n)) / len;
    BondForces {
        attached: g,
        center: geo,
        moment_i: arm_i.cross(&g),
        moment_j: -arm_j.cross(&g),
        arm_i,
        arm_j,
        energy: 0.5 * ks * delta.norm_squared() + 0.5 * (kn - ks) * dn * dn,
        stretch: dn,
    }
}

impl BondForces {
    /// Adds these forces and moments to DEs i and j.
    #[inline(always)]
    pub fn apply(&self, i: usize, j: usize, f: &mut [Vec3], m: &mut [Vec3]) {
        let total = self.attached + self.center;
        f[i] += total;
        f[j] -= total;
        m[i] += self.moment_i;
        m[j] += self.moment_j;
    }
}

impl Bonds {
    /// Number of bonds.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// `true` if there are none.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// Puts the bonds in the vectorised kernel's order ([`bond_kernel::order`]) and lays them out
    /// for `isa`. Call before anything refers to bonds by index.
    pub fn schedule(&mut self, isa: Isa) {
        let (perm, chunks, groups) = bond_kernel::order(self);
        self.chunks = chunks;
        self.groups = groups;
        let take = |v: &[u32]| perm.iter().map(|&b| v[b as usize]).collect::<Vec<u32>>();
        let (i, j) = (take(&self.i), take(&self.j));
        self.i = i;
        self.j = j;
        self.half = perm.iter().map(|&b| self.half[b as usize]).collect();
        self.normal = perm.iter().map(|&b| self.normal[b as usize]).collect();
        self.shear = perm.iter().map(|&b| self.shear[b as usize]).collect();
        self.schedule = Schedule::new(self, isa);
    }

    /// Adds all bond forces and moments (the vectorised kernel, chunk by chunk); returns the
    /// energy if `ENERGY`. Allocates its scratch: steppers call [`Bonds::accumulate_on`].
    pub fn accumulate<const ENERGY: bool>(&self, x: &[Vec3], rot: &[Mat3], f: &mut [Vec3], m: &mut [Vec3]) -> f64 {
        self.accumulate_on::<ENERGY>(None, x, rot, f, m, &mut [], &mut LatticeScratch::default())
    }

    /// [`Bonds::accumulate`] on a team (the chunks of each colour concurrently), `partial`
    /// holding at least one value per chunk, `scratch` the kernel's copies of the DE state (sized
    /// here if it is not). The same result for every team.
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate_on<const ENERGY: bool>(
        &self,
        team: Option<&Team>,
        x: &[Vec3],
        rot: &[Mat3],
        f: &mut [Vec3],
        m: &mut [Vec3],
        partial: &mut [f64],
        scratch: &mut LatticeScratch,
    ) -> f64 {
        let s = &self.schedule;
        assert!(s.isa.is_some() || self.is_empty(), "Bonds::schedule not called");
        bond_kernel::run(s, team, x, rot, f, m, partial, scratch, &|k, pose, out| {
            bond_kernel::elastic_chunk::<ENERGY>(s, k, pose, out)
        })
    }

    /// [`Bonds::accumulate`] bond by bond with [`bond_forces`]: the reference the vectorised
    /// kernel is tested against.
    pub fn accumulate_reference<const ENERGY: bool>(
        &self,
        x: &[Vec3],
        rot: &[Mat3],
        f: &mut [Vec3],
        m: &mut [Vec3],
    ) -> f64 {
        let mut energy = 0.0;
        for b in 0..self.i.len() {
            let (i, j) = (self.i[b] as usize, self.j[b] as usize);
            let r = bond_forces(&x[i], &x[j], &rot[i], &rot[j], &self.half[b], self.normal[b], self.shear[b]);
            r.apply(i, j, f, m);
            if ENERGY {
                energy += r.energy;
            }
        }
        energy
    }
}
