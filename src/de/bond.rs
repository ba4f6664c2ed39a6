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

use crate::exec::simd::Isa;
use crate::{Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// The joint model a bond is in (section 2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum BondState {
    /// Intact: the linear springs of Eq. (2).
    Connective = 0,
    /// Softening by the cohesive law, Eq. (3)-(7).
    Cohesive = 1,
    /// Separated beyond delta_c: contact only.
    Broken = 2,
}

/// Up to 8 bonds of one lattice direction (host-independent; see [`super::bond_kernel::order`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Group {
    /// First bond.
    pub start: u32,
    /// Bonds in the group (<= 8).
    pub count: u8,
    /// Strided: the lanes with a bond (bit l: DE i0 + l to DE i0 + l + offset, the group's bonds
    /// in lane order); 0 for a gathered group.
    pub mask: u8,
    /// Strided: DE of lane 0.
    pub i0: u32,
    /// Strided: j - i of every lane.
    pub offset: u32,
}

/// A chunk of the kernel's order.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Chunk {
    /// Bonds.
    pub bonds: u32,
    /// Groups.
    pub groups: u32,
    /// Colour.
    pub colour: u32,
}

/// L lanes of a group: up to L bonds of one lattice direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Block {
    /// Strided: DE of lane 0 (lane l joins i0 + l to i0 + l + offset).
    pub i0: u32,
    /// Strided: j - i.
    pub offset: u32,
    /// Lanes with a bond.
    pub mask: u8,
    /// Whether the lanes are strided (else gathered, the bonds in lanes 0..count).
    pub strided: bool,
    /// Whether the half vector has two non-zero components.
    pub edge: bool,
    /// Axes of the half vector's non-zero components (the second repeats the first for a face
    /// bond).
    pub axes: [u8; 2],
    /// The half vector's components along `axes`, m.
    pub half: [f64; 2],
    /// Whether every bond of the block has the stiffnesses `k`: its lanes' are then not read
    /// (an interior block: 3 of 4 at r = 0.5 mm), which halves the memory the kernel streams.
    pub uniform: bool,
    /// k_n and k_s of every bond if `uniform`, N/m.
    pub k: [f64; 2],
}

/// The bonds in blocks, chunks and colours, and their per-lane data.
#[derive(Clone, Debug, Default)]
pub struct Schedule {
    /// Instruction set (and so lanes L).
    pub isa: Option<Isa>,
    /// Blocks, chunk by chunk.
    pub blocks: Vec<Block>,
    /// Bond of each lane (block b's lanes at `b L..(b + 1) L`; `u32::MAX`: none).
    pub lane_bond: Vec<u32>,
    /// DEs i and j of each lane (a lane with no bond repeats a neighbour's).
    pub lane_i: Vec<u32>,
    /// See `lane_i`.
    pub lane_j: Vec<u32>,
    /// Normal stiffness of each lane (0 where no bond), N/m.
    pub lane_kn: Vec<f64>,
    /// Tangential stiffness of each lane (0 where no bond), N/m.
    pub lane_ks: Vec<f64>,
    /// Blocks of chunk k: `chunk_start[k]..chunk_start[k + 1]`.
    pub chunk_start: Vec<u32>,
    /// Chunks of colour c: `colour_start[c]..colour_start[c + 1]`.
    pub colour_start: Vec<u32>,
    /// Bonds of chunk k: `bond_start[k]..bond_start[k + 1]`.
    pub bond_start: Vec<u32>,
}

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
    /// The chunks of the kernel's order ([`super::bond_kernel::order`]).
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
