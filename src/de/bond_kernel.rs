//! The lattice bonds' forces and moments, vectorised across bonds.
//!
//! The same bond as [`super::bond::bond_forces`], computed with the structure of the cubic
//! lattice: a bond's half vector s is a lattice direction (one axis for the 6 face neighbours,
//! two for the 12 edge neighbours), so the lever arm R s is one column of the DE's rotation, or
//! the sum of two, scaled by r: 3 or 6 of the 9 entries of each rotation are read, and a block of
//! bonds of one direction shares the scales.
//!
//! # Schedule
//! [`order`] sorts the bonds once, when the lattice is built: into chunks of consecutive bonds
//! (DEs are numbered with x slowest, so a chunk is a slab of the lattice), and within a chunk by
//! direction. A block is up to L consecutive bonds of one direction; its padding lanes repeat its
//! last bond and are never scattered. Chunks that write no common DE share a colour; see
//! [`crate::solver::colouring`] for why the sums are then the same for every thread count.

use super::bond::Bonds;
use super::fracture::BondState;
use crate::simd::{isa_variants, Isa, Lanes};
use crate::solver::parallel::Scatter;
use crate::{Mat3, Vec3};

/// Target number of bonds per chunk.
const CHUNK_BONDS: usize = 2048;

/// Up to L consecutive bonds of one lattice direction.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Block {
    /// First bond.
    pub start: u32,
    /// Bonds in the block (<= L).
    pub count: u8,
    /// Axes of the half vector's non-zero components (the second repeats the first for a face
    /// bond).
    pub axes: [u8; 2],
    /// Whether the half vector has two non-zero components.
    pub edge: bool,
    /// Whether the block is full and its lanes' DEs are consecutive (i_l = i_0 + l and
    /// j_l = j_0 + l): its positions and rotations are then read as contiguous runs.
    pub contiguous: bool,
}

/// The bonds in blocks, chunks and colours.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Schedule {
    /// Instruction set (and so lanes L).
    pub isa: Option<Isa>,
    /// Blocks, chunk by chunk.
    pub blocks: Vec<Block>,
    /// Blocks of chunk k: `chunk_start[k]..chunk_start[k + 1]`.
    pub chunk_start: Vec<u32>,
    /// Chunks of colour c: `colour_start[c]..colour_start[c + 1]`.
    pub colour_start: Vec<u32>,
    /// Bonds of chunk k: `bond_start[k]..bond_start[k + 1]`.
    pub bond_start: Vec<u32>,
}

/// Chunk ranges of `n` bonds (independent of threads and lanes).
fn chunk_ranges(n: usize) -> Vec<std::ops::Range<usize>> {
    let n_chunks = n.div_ceil(CHUNK_BONDS).max(1);
    (0..n_chunks).map(|k| k * n / n_chunks..(k + 1) * n / n_chunks).collect()
}

/// Lattice direction of a half vector: the sign pattern of its components.
fn direction(half: &Vec3) -> [i8; 3] {
    let scale = half.amax();
    std::array::from_fn(|k| if half[k].abs() < 1e-6 * scale { 0 } else { half[k].signum() as i8 })
}

/// The permutation (new position -> old bond) that sorts bonds built in lattice order into the
/// kernel's order: chunks of consecutive bonds, each sorted by direction, stored colour by
/// colour; and the (length, colour) of each chunk in the new order.
pub fn order(bonds: &Bonds) -> (Vec<u32>, Vec<(u32, u32)>) {
    let ranges = chunk_ranges(bonds.len());
    let colour = crate::solver::colouring::colour_chunks(
        ranges.iter().map(|r| r.clone().flat_map(|b| [bonds.i[b], bonds.j[b]]).collect::<Vec<u32>>()),
    );
    let n_colours = colour.iter().copied().max().map_or(0, |c| c + 1);
    let mut perm = Vec::with_capacity(bonds.len());
    let mut chunks = vec![];
    for c in 0..n_colours {
        for (k, range) in ranges.iter().enumerate() {
            if colour[k] == c {
                let mut chunk: Vec<u32> = range.clone().map(|b| b as u32).collect();
                chunk.sort_by_key(|&b| direction(&bonds.half[b as usize]));
                perm.extend(chunk);
                chunks.push((range.len() as u32, c as u32));
            }
        }
    }
    (perm, chunks)
}

impl Schedule {
    /// The blocks of bonds already in [`order`], whose chunks (length, colour) it returned.
    pub fn new(bonds: &Bonds, chunks: &[(u32, u32)], isa: Isa) -> Schedule {
        let lanes = isa.lanes();
        let mut s = Schedule { isa: Some(isa), ..Default::default() };
        s.chunk_start.push(0);
        s.bond_start.push(0);
        s.colour_start.push(0);
        let mut start = 0usize;
        for (k, &(len, colour)) in chunks.iter().enumerate() {
            let range = start..start + len as usize;
            start = range.end;
            debug_assert!(
                range.clone().is_sorted_by_key(|b| direction(&bonds.half[b])),
                "bonds not in bond_kernel::order"
            );
            let mut b = range.start;
            while b < range.end {
                let dir = direction(&bonds.half[b]);
                let mut e = b + 1;
                while e < range.end && e - b < lanes && direction(&bonds.half[e]) == dir {
                    e += 1;
                }
                let axes: Vec<u8> = (0..3u8).filter(|&k| dir[k as usize] != 0).collect();
                s.blocks.push(Block {
                    start: b as u32,
                    count: (e - b) as u8,
                    axes: [axes[0], *axes.last().expect("a bond has a direction")],
                    edge: axes.len() == 2,
                    contiguous: e - b == lanes
                        && (b..e).all(|k| {
                            bonds.i[k] as usize == bonds.i[b] as usize + (k - b)
                                && bonds.j[k] as usize == bonds.j[b] as usize + (k - b)
                        }),
                });
                b = e;
            }
            s.chunk_start.push(s.blocks.len() as u32);
            s.bond_start.push(range.end as u32);
            if chunks.get(k + 1).is_none_or(|next| next.1 != colour) {
                s.colour_start.push((s.chunk_start.len() - 1) as u32);
            }
        }
        s
    }

    /// Number of chunks.
    pub fn chunks(&self) -> usize {
        self.chunk_start.len().saturating_sub(1)
    }
}

/// What one block of bonds produces.
#[derive(Clone, Copy)]
pub struct BlockForces<const L: usize> {
    /// Total force on i (attached-point force plus the centre pair); -this on j, N.
    pub force: [Lanes<L>; 3],
    /// Moment on i, N m.
    pub moment_i: [Lanes<L>; 3],
    /// Moment on j, N m.
    pub moment_j: [Lanes<L>; 3],
    /// Energy, J.
    pub energy: Lanes<L>,
    /// Normal stretch delta . n, m.
    pub stretch: Lanes<L>,
}

/// Bond index of lane `l` of a block (padding repeats the last).
#[inline(always)]
pub fn lane_bond(block: &Block, l: usize) -> usize {
    block.start as usize + l.min(block.count as usize - 1)
}

/// Evaluates one block.
#[inline(always)]
pub fn block<const L: usize, const FMA: bool>(blk: &Block, bonds: &Bonds, x: &[Vec3], rot: &[Mat3]) -> BlockForces<L> {
    type V<const L: usize> = Lanes<L>;
    let first = blk.start as usize;
    let (a0, a1) = (blk.axes[0] as usize, blk.axes[1] as usize);
    let (h0, h1) = (bonds.half[first][a0], bonds.half[first][a1]);
    let mut ii = [0usize; L];
    let mut jj = [0usize; L];
    let mut bb = [0usize; L];
    for l in 0..L {
        bb[l] = lane_bond(blk, l);
        ii[l] = bonds.i[bb[l]] as usize;
        jj[l] = bonds.j[bb[l]] as usize;
    }
    let kn = V::<L>::gather(|l| bonds.normal[bb[l]]);
    let ks = V::<L>::gather(|l| bonds.shear[bb[l]]);
    let mut xi = [V::<L>::ZERO; 3];
    let mut xj = [V::<L>::ZERO; 3];
    let mut ri0 = [V::<L>::ZERO; 3];
    let mut ri1 = [V::<L>::ZERO; 3];
    let mut rj0 = [V::<L>::ZERO; 3];
    let mut rj1 = [V::<L>::ZERO; 3];
    if blk.contiguous {
        // consecutive DEs: runs of memory the compiler reads with wide loads and shuffles (the
        // same values as the lane-by-lane reads below, so the same results)
        let (xs_i, xs_j) = (&x[ii[0]..ii[0] + L], &x[jj[0]..jj[0] + L]);
        let (rs_i, rs_j) = (&rot[ii[0]..ii[0] + L], &rot[jj[0]..jj[0] + L]);
        for k in 0..3 {
            xi[k] = V::gather(|l| xs_i[l][k]);
            xj[k] = V::gather(|l| xs_j[l][k]);
            ri0[k] = V::gather(|l| rs_i[l][(k, a0)]);
            rj0[k] = V::gather(|l| rs_j[l][(k, a0)]);
        }
        if blk.edge {
            for k in 0..3 {
                ri1[k] = V::gather(|l| rs_i[l][(k, a1)]);
                rj1[k] = V::gather(|l| rs_j[l][(k, a1)]);
            }
        }
    } else {
        for k in 0..3 {
            xi[k] = V::gather(|l| x[ii[l]][k]);
            xj[k] = V::gather(|l| x[jj[l]][k]);
            // the column(s) of the lattice axes of s (column-major storage)
            ri0[k] = V::gather(|l| rot[ii[l]][(k, a0)]);
            rj0[k] = V::gather(|l| rot[jj[l]][(k, a0)]);
        }
        if blk.edge {
            for k in 0..3 {
                ri1[k] = V::gather(|l| rot[ii[l]][(k, a1)]);
                rj1[k] = V::gather(|l| rot[jj[l]][(k, a1)]);
            }
        }
    }
    // arm R s
    let mut ai = [V::<L>::ZERO; 3];
    let mut aj = [V::<L>::ZERO; 3];
    for k in 0..3 {
        if blk.edge {
            ai[k] = ri0[k].mul_add::<FMA>(V::splat(h0), ri1[k] * h1);
            aj[k] = rj0[k].mul_add::<FMA>(V::splat(-h0), rj1[k] * (-h1));
        } else {
            ai[k] = ri0[k] * h0;
            aj[k] = rj0[k] * (-h0);
        }
    }
    let mut d = [V::<L>::ZERO; 3];
    let mut delta = [V::<L>::ZERO; 3];
    for k in 0..3 {
        d[k] = xj[k] - xi[k];
        delta[k] = d[k] + aj[k] - ai[k];
    }
    let len2 = d[2].mul_add::<FMA>(d[2], d[1].mul_add::<FMA>(d[1], d[0] * d[0]));
    let inv = V::<L>::splat(1.0) / len2.sqrt();
    let mut n = [V::<L>::ZERO; 3];
    for k in 0..3 {
        n[k] = d[k] * inv;
    }
    let dn = delta[2].mul_add::<FMA>(n[2], delta[1].mul_add::<FMA>(n[1], delta[0] * n[0]));
    let kd = (kn - ks) * dn;
    // attached-point force g, and the centre pair (h - n (h . n)) / len with h = kd delta
    let mut g = [V::<L>::ZERO; 3];
    let mut h = [V::<L>::ZERO; 3];
    for k in 0..3 {
        g[k] = delta[k].mul_add::<FMA>(ks, n[k] * kd);
        h[k] = delta[k] * kd;
    }
    let hn = h[2].mul_add::<FMA>(n[2], h[1].mul_add::<FMA>(n[1], h[0] * n[0]));
    let mut force = [V::<L>::ZERO; 3];
    for k in 0..3 {
        force[k] = g[k] + (-n[k]).mul_add::<FMA>(hn, h[k]) * inv;
    }
    let moment_i = cross::<L, FMA>(&ai, &g);
    let moment_j = cross::<L, FMA>(&g, &aj);
    let dd = delta[2].mul_add::<FMA>(delta[2], delta[1].mul_add::<FMA>(delta[1], delta[0] * delta[0]));
    let energy = ks.mul_add::<FMA>(dd, kd * dn) * 0.5;
    BlockForces { force, moment_i, moment_j, energy, stretch: dn }
}

/// a x b.
#[inline(always)]
fn cross<const L: usize, const FMA: bool>(a: &[Lanes<L>; 3], b: &[Lanes<L>; 3]) -> [Lanes<L>; 3] {
    [
        a[1].mul_add::<FMA>(b[2], -(a[2] * b[1])),
        a[2].mul_add::<FMA>(b[0], -(a[0] * b[2])),
        a[0].mul_add::<FMA>(b[1], -(a[1] * b[0])),
    ]
}

/// Adds lane `l` of a block's result to DEs i and j.
#[inline(always)]
pub fn scatter<const L: usize>(r: &BlockForces<L>, l: usize, i: usize, j: usize, f: &Scatter<Vec3>, m: &Scatter<Vec3>) {
    let total = Vec3::new(r.force[0].0[l], r.force[1].0[l], r.force[2].0[l]);
    f.add(i, total);
    f.sub(j, total);
    m.add(i, Vec3::new(r.moment_i[0].0[l], r.moment_i[1].0[l], r.moment_i[2].0[l]));
    m.add(j, Vec3::new(r.moment_j[0].0[l], r.moment_j[1].0[l], r.moment_j[2].0[l]));
}

/// Elastic bonds of chunk `k`: adds forces and moments; returns the energy if `ENERGY`.
pub fn chunk_forces<const ENERGY: bool>(
    s: &Schedule,
    bonds: &Bonds,
    k: usize,
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
) -> f64 {
    let blocks = &s.blocks[s.chunk_start[k] as usize..s.chunk_start[k + 1] as usize];
    match s.isa {
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx512) => unsafe { elastic_avx512::<ENERGY>(blocks, bonds, x, rot, f, m) },
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx2) => unsafe { elastic_avx2::<ENERGY>(blocks, bonds, x, rot, f, m) },
        _ => elastic::<2, false, ENERGY>(blocks, bonds, x, rot, f, m),
    }
}

isa_variants!(elastic_avx512, elastic_avx2 => elastic(
    blocks: &[Block],
    bonds: &Bonds,
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
) -> f64);

#[inline(always)]
fn elastic<const L: usize, const FMA: bool, const ENERGY: bool>(
    blocks: &[Block],
    bonds: &Bonds,
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
) -> f64 {
    let mut energy = 0.0;
    for blk in blocks {
        let r = block::<L, FMA>(blk, bonds, x, rot);
        let used = blk.count as usize;
        for l in 0..used {
            let b = blk.start as usize + l;
            scatter(&r, l, bonds.i[b] as usize, bonds.j[b] as usize, f, m);
        }
        if ENERGY {
            energy += r.energy.sum(used);
        }
    }
    energy
}

/// The connective bonds of chunk `k` under fracture: like [`chunk_forces`] for the bonds in the
/// connective state, except that a bond whose stretch reaches its `critical` stretch applies no
/// force and is flagged in `pending` (indexed by bond); returns the
/// energy of the bonds applied (if `ENERGY`) and the number flagged.
#[allow(clippy::too_many_arguments)]
pub fn chunk_connective<const ENERGY: bool>(
    s: &Schedule,
    bonds: &Bonds,
    k: usize,
    state: &[BondState],
    critical: &[f64],
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
    pending: &Scatter<bool>,
) -> (f64, usize) {
    let blocks = &s.blocks[s.chunk_start[k] as usize..s.chunk_start[k + 1] as usize];
    let args = Connective { state, critical, pending };
    match s.isa {
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx512) => unsafe { connective_avx512::<ENERGY>(blocks, bonds, x, rot, f, m, args) },
        #[cfg(target_arch = "x86_64")]
        Some(Isa::Avx2) => unsafe { connective_avx2::<ENERGY>(blocks, bonds, x, rot, f, m, args) },
        _ => connective_blocks::<2, false, ENERGY>(blocks, bonds, x, rot, f, m, args),
    }
}

/// The fracture state the connective kernel reads and the onsets it flags.
struct Connective<'a> {
    state: &'a [BondState],
    critical: &'a [f64],
    pending: &'a Scatter<'a, bool>,
}

isa_variants!(connective_avx512, connective_avx2 => connective_blocks(
    blocks: &[Block],
    bonds: &Bonds,
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
    args: Connective,
) -> (f64, usize));

#[inline(always)]
fn connective_blocks<const L: usize, const FMA: bool, const ENERGY: bool>(
    blocks: &[Block],
    bonds: &Bonds,
    x: &[Vec3],
    rot: &[Mat3],
    f: &Scatter<Vec3>,
    m: &Scatter<Vec3>,
    args: Connective,
) -> (f64, usize) {
    let mut energy = 0.0;
    let mut flagged = 0;
    for blk in blocks {
        let start = blk.start as usize;
        let used = blk.count as usize;
        let states = &args.state[start..start + used];
        if !states.contains(&BondState::Connective) {
            continue;
        }
        let r = block::<L, FMA>(blk, bonds, x, rot);
        for l in 0..used {
            let b = start + l;
            if states[l] != BondState::Connective {
                continue;
            }
            if r.stretch.0[l] >= args.critical[b] {
                args.pending.set(b, true);
                flagged += 1;
                continue;
            }
            scatter(&r, l, bonds.i[b] as usize, bonds.j[b] as usize, f, m);
            if ENERGY {
                energy += r.energy.0[l];
            }
        }
    }
    (energy, flagged)
}
