//! The lattice bonds' forces and moments, vectorised across bonds.
//!
//! The same bond as [`super::bond::bond_forces`] (Eq. 1), computed with the structure of the
//! cubic lattice: a bond's half vector s is a lattice direction (one axis for the 6 face
//! neighbours, two for the 12 edge neighbours), so the lever arm R s is one column of the DE's
//! rotation, or the sum of two, scaled by r: 3 or 6 of the 9 entries of each rotation are read,
//! and a block of bonds of one direction shares the scales.
//!
//! # Layout
//! The kernel reads positions and rotations, and adds forces and moments, in struct-of-arrays
//! copies of the DE state ([`LatticeScratch`], filled before and added back after the bonds).
//! DEs are numbered with x slowest, then y, then z, so the bonds of one direction join DE i to
//! DE i + o with the same offset o over a whole slab of the lattice: a *strided* block, whose
//! lane l joins DE i0 + l to DE i0 + l + o, reads each component with one vector load and adds
//! each result with one vector read-modify-write. A lane of a strided block with no bond (the
//! lattice's edge, a ply boundary) has zero stiffness and so adds exactly nothing. Bonds left
//! over (an irregular DE zone) go into *gathered* blocks of up to L arbitrary bonds of one
//! direction, read lane by lane and added bond by bond.
//!
//! # Order
//! [`order`] sorts the bonds once, when the lattice is built, the same way on every host: into
//! chunks of consecutive bonds (a slab of the lattice), within a chunk by *tile* (8 consecutive
//! DEs i0 = 8t.. of the bonds' first DE), direction, offset and DE. The bonds of one tile,
//! direction and offset make a group of 8 lanes (the widest instruction set's): strided if it
//! holds at least [`MIN_STRIDED`] bonds; the other bonds fill gathered groups of one direction
//! after the tiles. [`Schedule::new`] splits each group into blocks of the host's L lanes, a
//! tile's blocks one after another, so the kernel sums a tile's i sides (forces and moments of
//! DEs i0..i0 + L, one term per direction) in registers and adds them once per tile. Chunks
//! that write no common DE (counting every lane of a strided group) share a colour; see
//! [`crate::exec::colouring`] for why the sums are then the same for every thread count.

use super::bond::BondState;
use super::bond::{Block, Bonds, Chunk, Group, Schedule};
use crate::exec::parallel::{Scatter, SyncPtr, Team};
use crate::exec::simd::{isa_variants, Isa, Lanes};
use crate::material::subcritical_growth::GrowthStep;
use crate::{Mat3, Vec3};

/// Target number of bonds per chunk.
const CHUNK_BONDS: usize = 2048;

/// Lanes of a group: the widest instruction set's, so that the bond order and the colouring do
/// not depend on the host.
pub const GROUP_LANES: usize = 8;

/// A tile's bonds of one direction and offset make a strided group when there are at least this
/// many: a strided block of two bonds, its i side summed with the tile's, costs less than two
/// lanes of a gathered block (measured: 4.8 ns per bond-step with 2, 4.9 with 3, 5.3 with 4 at
/// r = 1 mm).
pub const MIN_STRIDED: usize = 2;

/// Entries of the struct-of-arrays copies past the last DE: the lanes of a strided group reach
/// at most 7 past the last DE of a bond.
pub const PAD: usize = GROUP_LANES;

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

/// The bonds of one chunk (bonds in lattice order) in kernel order, and its groups (starts
/// relative to the chunk).
fn chunk_groups(bonds: &Bonds, range: std::ops::Range<usize>) -> (Vec<u32>, Vec<Group>) {
    let lanes = GROUP_LANES as u32;
    // tile (8 DEs i0 = 8 t.. from the first DE), direction, offset, DE
    let key = |b: u32| {
        let b = b as usize;
        (bonds.i[b] / lanes, direction(&bonds.half[b]), bonds.j[b] as i64 - bonds.i[b] as i64, bonds.i[b])
    };
    let mut idx: Vec<u32> = range.map(|b| b as u32).collect();
    idx.sort_by_key(|&b| key(b));
    let (mut out, mut groups) = (Vec::with_capacity(idx.len()), vec![]);
    let mut left = vec![];
    let mut p = 0;
    while p < idx.len() {
        let (tile, dir, offset, _) = key(idx[p]);
        let q = p + idx[p..].iter().take_while(|&&b| key(b).0 == tile && key(b).1 == dir && key(b).2 == offset).count();
        if q - p >= MIN_STRIDED && offset > 0 {
            // one bond per DE and direction: the lanes i - i0 are distinct
            let i0 = tile * lanes;
            let mask = idx[p..q].iter().fold(0u8, |m, &b| m | 1 << (bonds.i[b as usize] - i0));
            groups.push(Group { start: out.len() as u32, count: (q - p) as u8, mask, i0, offset: offset as u32 });
            out.extend_from_slice(&idx[p..q]);
        } else {
            left.extend_from_slice(&idx[p..q]);
        }
        p = q;
    }
    // the rest by direction, in gathered groups after the tiles
    left.sort_by_key(|&b| (key(b).1, bonds.i[b as usize]));
    for dir in left.chunk_by(|&a, &b| key(a).1 == key(b).1) {
        for g in dir.chunks(GROUP_LANES) {
            groups.push(Group { start: out.len() as u32, count: g.len() as u8, ..Default::default() });
            out.extend_from_slice(g);
        }
    }
    (out, groups)
}

/// The DEs a chunk's groups write: every lane of a strided group, the bonds' DEs otherwise.
fn footprint(bonds: &Bonds, order: &[u32], groups: &[Group]) -> Vec<u32> {
    let mut des = vec![];
    for g in groups {
        if g.mask != 0 {
            des.extend((0..GROUP_LANES as u32).flat_map(|l| [g.i0 + l, g.i0 + g.offset + l]));
        } else {
            let bs = &order[g.start as usize..g.start as usize + g.count as usize];
            des.extend(bs.iter().flat_map(|&b| [bonds.i[b as usize], bonds.j[b as usize]]));
        }
    }
    des
}

/// The permutation (new position -> old bond) that sorts bonds built in lattice order into the
/// kernel's order, stored colour by colour; its chunks and its groups (bond starts in the new
/// order).
pub fn order(bonds: &Bonds) -> (Vec<u32>, Vec<Chunk>, Vec<Group>) {
    let local: Vec<(Vec<u32>, Vec<Group>)> =
        chunk_ranges(bonds.len()).into_iter().map(|r| chunk_groups(bonds, r)).collect();
    let colour = crate::exec::colouring::colour_chunks(local.iter().map(|(o, g)| footprint(bonds, o, g)));
    let n_colours = colour.iter().copied().max().map_or(0, |c| c + 1);
    let (mut perm, mut chunks, mut groups) = (Vec::with_capacity(bonds.len()), vec![], vec![]);
    for c in 0..n_colours {
        for (k, (o, g)) in local.iter().enumerate() {
            if colour[k] == c {
                let base = perm.len() as u32;
                perm.extend_from_slice(o);
                groups.extend(g.iter().map(|g| Group { start: g.start + base, ..*g }));
                chunks.push(Chunk { bonds: o.len() as u32, groups: g.len() as u32, colour: c as u32 });
            }
        }
    }
    (perm, chunks, groups)
}

impl Schedule {
    /// The blocks of `isa`'s lanes of bonds already in [`order`] (with its chunks and groups).
    pub fn new(bonds: &Bonds, isa: Isa) -> Schedule {
        let lanes = isa.lanes();
        let mut s = Schedule { isa: Some(isa), ..Default::default() };
        s.chunk_start.push(0);
        s.bond_start.push(0);
        s.colour_start.push(0);
        let (mut group, mut bond) = (0usize, 0u32);
        for (k, chunk) in bonds.chunks.iter().enumerate() {
            // the strided groups of a tile (one i0) sub-block by sub-block, so that consecutive
            // blocks share their i side (see `elastic`)
            let groups = &bonds.groups[group..group + chunk.groups as usize];
            let mut order = vec![];
            for tile in groups.chunk_by(|a, b| a.mask != 0 && b.mask != 0 && a.i0 == b.i0) {
                for sub in 0..GROUP_LANES / lanes {
                    order.extend(tile.iter().map(|g| (g, sub)));
                }
            }
            for (g, sub) in order {
                let dir = direction(&bonds.half[g.start as usize]);
                let axes: Vec<u8> = (0..3u8).filter(|&k| dir[k as usize] != 0).collect();
                let (a0, a1) = (axes[0], *axes.last().expect("a bond has a direction"));
                let h = bonds.half[g.start as usize];
                let first = sub * lanes;
                let (mask, bond0) = if g.mask != 0 {
                    let below = (1u32 << first) - 1;
                    (
                        ((g.mask as u32 >> first) & ((1 << lanes) - 1)) as u8,
                        g.start + (g.mask as u32 & below).count_ones(),
                    )
                } else {
                    let n = (g.count as usize).saturating_sub(first).min(lanes);
                    (((1u32 << n) - 1) as u8, g.start + first as u32)
                };
                if mask == 0 {
                    continue;
                }
                let i0 = g.i0 + first as u32;
                let mut rank = 0;
                for l in 0..lanes {
                    let b = if mask >> l & 1 == 1 {
                        rank += 1;
                        Some((bond0 + rank - 1) as usize)
                    } else {
                        None
                    };
                    let (i, j) = match (b, g.mask != 0) {
                        (_, true) => (i0 + l as u32, i0 + l as u32 + g.offset),
                        (Some(b), false) => (bonds.i[b], bonds.j[b]),
                        (None, false) => {
                            let last = "lane 0 of a gathered block has a bond";
                            (*s.lane_i.last().expect(last), *s.lane_j.last().expect(last))
                        }
                    };
                    debug_assert!(b.is_none_or(|b| (bonds.i[b], bonds.j[b]) == (i, j)));
                    s.lane_bond.push(b.map_or(u32::MAX, |b| b as u32));
                    s.lane_i.push(i);
                    s.lane_j.push(j);
                    s.lane_kn.push(b.map_or(0.0, |b| bonds.normal[b]));
                    s.lane_ks.push(b.map_or(0.0, |b| bonds.shear[b]));
                }
                let lanes_k = |v: &[f64]| {
                    let live: Vec<f64> =
                        (0..lanes).filter(|l| mask >> l & 1 == 1).map(|l| v[v.len() - lanes + l]).collect();
                    live.iter().all(|&k| k == live[0]).then_some(live[0])
                };
                let k = lanes_k(&s.lane_kn).zip(lanes_k(&s.lane_ks));
                s.blocks.push(Block {
                    i0,
                    offset: g.offset,
                    mask,
                    strided: g.mask != 0,
                    edge: axes.len() == 2,
                    axes: [a0, a1],
                    half: [h[a0 as usize], h[a1 as usize]],
                    uniform: k.is_some(),
                    k: k.map_or([0.0; 2], |(n, s)| [n, s]),
                });
            }
            group += chunk.groups as usize;
            bond += chunk.bonds;
            s.chunk_start.push(s.blocks.len() as u32);
            s.bond_start.push(bond);
            if bonds.chunks.get(k + 1).is_none_or(|next| next.colour != chunk.colour) {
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

/// Struct-of-arrays copies of the DE state for the kernel: 3 position components, the 9 entries
/// of the rotation (column-major), 3 force and 3 moment components, each `n + PAD` long (the
/// padding: zero positions, rotations and stiffness-free lanes only). Scratch of a stepper: a
/// clone is empty (and sized again at its first use).
#[derive(Debug, Default)]
pub struct LatticeScratch {
    data: Vec<f64>,
    stride: usize,
    /// Whether forces or moments may be non-zero (a run stopped between the kernel and the
    /// unpacking, which zeroes them as it reads them).
    dirty: bool,
}

impl Clone for LatticeScratch {
    fn clone(&self) -> Self {
        LatticeScratch::default()
    }
}

/// First component of each quantity in [`LatticeScratch`].
const X: usize = 0;
const R: usize = 3;
const F: usize = 12;
const M: usize = 15;
const COMPONENTS: usize = 18;

/// DEs packed or unpacked per task.
const PACK_CHUNK: usize = 2048;

impl LatticeScratch {
    /// Scratch for `n` DEs.
    ///
    /// # Panics
    /// If the memory cannot be had (a panic the FMU reports as an error, where a failed
    /// allocation would abort the host; the model's memory estimate includes this scratch).
    pub fn new(n: usize) -> LatticeScratch {
        let len = COMPONENTS * (n + PAD);
        let mut data = Vec::new();
        if data.try_reserve_exact(len).is_err() {
            panic!("no memory for the bond kernel's scratch ({} bytes)", 8 * len);
        }
        data.resize(len, 0.0);
        LatticeScratch { data, stride: n + PAD, dirty: false }
    }

    /// DEs it holds.
    pub fn len(&self) -> usize {
        self.stride.saturating_sub(PAD)
    }

    /// `true` if it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sized for `n` DEs (allocates only if it was not).
    pub fn fit(&mut self, n: usize) {
        if self.stride != n + PAD || self.data.len() != COMPONENTS * self.stride {
            *self = LatticeScratch::new(n);
        }
    }

    /// Copies positions and rotations in, DE range by DE range on `team` (and zeroes forces and
    /// moments if a run stopped before unpacking them).
    fn pack(&mut self, isa: Isa, team: Option<&Team>, x: &[Vec3], rot: &[Mat3]) {
        let (n, s) = (x.len(), self.stride);
        assert!(n == self.len() && rot.len() == n, "LatticeScratch sized for {} DEs, not {n}", self.len());
        let p = SyncPtr::new(&mut self.data);
        for_ranges(team, n, &|range| {
            let d = Columns { p, stride: s, range: range.clone() };
            let (x, rot) = (&x[range.clone()], &rot[range.clone()]);
            match isa {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: an instruction set the host has
                Isa::Avx512 => unsafe { pack_avx512::<false>(x, rot, &d) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above
                Isa::Avx2 => unsafe { pack_avx2::<false>(x, rot, &d) },
                _ => pack_range::<2, false, false>(x, rot, &d),
            }
        });
        if self.dirty {
            self.data[F * s..].fill(0.0);
        }
        self.dirty = true;
    }

    /// Adds the forces and moments accumulated here to `f` and `m`, and zeroes them (the lines
    /// are at hand: cheaper than zeroing them in `pack`).
    fn unpack(&mut self, isa: Isa, team: Option<&Team>, f: &mut [Vec3], m: &mut [Vec3]) {
        let (n, s) = (f.len(), self.stride);
        assert!(n == self.len() && m.len() == n);
        let (fp, mp, p) = (SyncPtr::new(f), SyncPtr::new(m), SyncPtr::new(&mut self.data));
        for_ranges(team, n, &|range| {
            // SAFETY: each range writes its own DEs (and their entries of each component)
            let (f, m) = unsafe { (fp.slice_mut(range.start, range.len()), mp.slice_mut(range.start, range.len())) };
            let cols = Columns { p, stride: s, range: range.clone() };
            // SAFETY: a distinct component each
            let mut d: [&mut [f64]; 6] = std::array::from_fn(|c| unsafe { cols.get(F + c) });
            match isa {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: an instruction set the host has
                Isa::Avx512 => unsafe { unpack_avx512::<false>(f, m, &mut d) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above
                Isa::Avx2 => unsafe { unpack_avx2::<false>(f, m, &mut d) },
                _ => unpack_range::<2, false, false>(f, m, &mut d),
            }
        });
        self.dirty = false;
    }

    /// The read-only positions and rotations, and write access to forces and moments.
    fn split(&mut self) -> (Pose<'_>, SyncPtr<f64>) {
        let s = self.stride;
        let (read, write) = self.data.split_at_mut(F * s);
        (Pose { data: read, stride: s }, SyncPtr::new(write))
    }
}

/// The entries of a range of DEs in every component of a scratch: one task's share.
struct Columns {
    p: SyncPtr<f64>,
    stride: usize,
    range: std::ops::Range<usize>,
}

impl Columns {
    /// Component `c` of the range.
    ///
    /// # Safety
    /// No other task touches the range, and the caller holds at most one slice of each
    /// component at a time.
    #[allow(clippy::mut_from_ref)]
    unsafe fn get(&self, c: usize) -> &mut [f64] {
        assert!(c < COMPONENTS);
        // SAFETY: by the contract; in bounds (checked by `slice_mut`)
        unsafe { self.p.slice_mut(c * self.stride + self.range.start, self.range.len()) }
    }
}

isa_variants!(pack_avx512, pack_avx2 => pack_range(x: &[Vec3], rot: &[Mat3], d: &Columns) -> ());

/// Component by component, the DEs of `d`'s range (`x.len()` of them) into the scratch.
#[inline(always)]
fn pack_range<const L: usize, const FMA: bool, const ENERGY: bool>(x: &[Vec3], rot: &[Mat3], d: &Columns) {
    // SAFETY (every `get`): the task's own range, a distinct component each
    let cols: [&mut [f64]; 12] = std::array::from_fn(|c| unsafe { d.get(X + c) });
    let [x0, x1, x2, r0, r1, r2, r3, r4, r5, r6, r7, r8] = cols;
    // one pass over the DEs (their rotations are 72 bytes each: a pass per entry would read
    // them all nine times)
    for (i, (p, r)) in x.iter().zip(rot).enumerate() {
        let r = r.as_slice();
        (x0[i], x1[i], x2[i]) = (p.x, p.y, p.z);
        (r0[i], r1[i], r2[i], r3[i], r4[i], r5[i]) = (r[0], r[1], r[2], r[3], r[4], r[5]);
        (r6[i], r7[i], r8[i]) = (r[6], r[7], r[8]);
    }
}

isa_variants!(unpack_avx512, unpack_avx2 => unpack_range(f: &mut [Vec3], m: &mut [Vec3], d: &mut [&mut [f64]; 6]) -> ());

/// f += the forces `d[0..3]`, m += the moments `d[3..6]`, which are zeroed (component by component, of the DEs
/// of `f`).
#[inline(always)]
fn unpack_range<const L: usize, const FMA: bool, const ENERGY: bool>(
    f: &mut [Vec3],
    m: &mut [Vec3],
    d: &mut [&mut [f64]; 6],
) {
    let [f0, f1, f2, m0, m1, m2] = d;
    for (i, v) in f.iter_mut().enumerate() {
        *v += Vec3::new(f0[i], f1[i], f2[i]);
        (f0[i], f1[i], f2[i]) = (0.0, 0.0, 0.0);
    }
    for (i, v) in m.iter_mut().enumerate() {
        *v += Vec3::new(m0[i], m1[i], m2[i]);
        (m0[i], m1[i], m2[i]) = (0.0, 0.0, 0.0);
    }
}

/// `f(range)` for the ranges of `PACK_CHUNK` DEs of `0..n`, on `team` or here.
fn for_ranges(team: Option<&Team>, n: usize, f: &(dyn Fn(std::ops::Range<usize>) + Sync)) {
    let ranges = n.div_ceil(PACK_CHUNK);
    let run = |k: usize| f(k * PACK_CHUNK..((k + 1) * PACK_CHUNK).min(n));
    match team.filter(|t| t.threads() > 1) {
        Some(t) => t.for_each(ranges, &run),
        None => (0..ranges).for_each(run),
    }
}

/// Positions and rotations in struct-of-arrays.
#[derive(Clone, Copy)]
pub(super) struct Pose<'a> {
    data: &'a [f64],
    stride: usize,
}

impl Pose<'_> {
    /// Lanes of component `c` of DEs `i..i + L`.
    ///
    /// # Safety
    /// `c < F` and `i + L <= stride`.
    #[inline(always)]
    unsafe fn load<const L: usize>(&self, c: usize, i: usize) -> Lanes<L> {
        debug_assert!(c < F && i + L <= self.stride);
        // SAFETY: in bounds by the contract (data holds F components of `stride` entries)
        unsafe { Lanes((self.data.as_ptr().add(c * self.stride + i) as *const [f64; L]).read_unaligned()) }
    }
}

type V<const L: usize> = Lanes<L>;

/// What one block of bonds produces.
#[derive(Clone, Copy)]
struct BlockForces<const L: usize> {
    /// Total force on i (attached-point force plus the centre pair); -this on j, N.
    force: [Lanes<L>; 3],
    /// Moment on i, N m.
    moment_i: [Lanes<L>; 3],
    /// Moment on j, N m.
    moment_j: [Lanes<L>; 3],
    /// Energy, J.
    energy: Lanes<L>,
    /// Normal stretch delta . n, m.
    stretch: Lanes<L>,
}

/// Evaluates block `b` with stiffnesses `kn`, `ks` (a lane's are zero where it has no bond).
#[inline(always)]
fn evaluate<const L: usize, const FMA: bool, const EDGE: bool, const STRIDED: bool>(
    s: &Schedule,
    b: usize,
    pose: Pose,
    kn: V<L>,
    ks: V<L>,
) -> BlockForces<L> {
    let blk = &s.blocks[b];
    let (a0, a1) = (blk.axes[0] as usize, blk.axes[1] as usize);
    let [h0, h1] = blk.half;
    let mut xi = [V::<L>::ZERO; 3];
    let mut xj = [V::<L>::ZERO; 3];
    let mut ai = [V::<L>::ZERO; 3];
    let mut aj = [V::<L>::ZERO; 3];
    if STRIDED {
        let (i0, j0) = (blk.i0 as usize, blk.i0 as usize + blk.offset as usize);
        assert!(j0 + L <= pose.stride && a0 < 3 && a1 < 3, "block {b} outside the scratch");
        // SAFETY (every load): components < F, DEs i0 < j0 and j0 + L <= stride, checked above
        for k in 0..3 {
            xi[k] = unsafe { pose.load(X + k, i0) };
            xj[k] = unsafe { pose.load(X + k, j0) };
            // the column(s) of the lattice axes of s: the arm R s
            let (ri0, rj0) = unsafe { (pose.load::<L>(R + 3 * a0 + k, i0), pose.load::<L>(R + 3 * a0 + k, j0)) };
            if EDGE {
                let (ri1, rj1) = unsafe { (pose.load::<L>(R + 3 * a1 + k, i0), pose.load::<L>(R + 3 * a1 + k, j0)) };
                ai[k] = ri0.mul_add::<FMA>(V::splat(h0), ri1 * h1);
                aj[k] = rj0.mul_add::<FMA>(V::splat(-h0), rj1 * (-h1));
            } else {
                ai[k] = ri0 * h0;
                aj[k] = rj0 * (-h0);
            }
        }
    } else {
        let ii = &s.lane_i[b * L..b * L + L];
        let jj = &s.lane_j[b * L..b * L + L];
        let get = |c: usize, i: u32| pose.data[c * pose.stride + i as usize];
        for k in 0..3 {
            xi[k] = V::gather(|l| get(X + k, ii[l]));
            xj[k] = V::gather(|l| get(X + k, jj[l]));
            let (ri0, rj0) = (V::gather(|l| get(R + 3 * a0 + k, ii[l])), V::gather(|l| get(R + 3 * a0 + k, jj[l])));
            if EDGE {
                let (ri1, rj1) = (V::gather(|l| get(R + 3 * a1 + k, ii[l])), V::gather(|l| get(R + 3 * a1 + k, jj[l])));
                ai[k] = ri0.mul_add::<FMA>(V::splat(h0), ri1 * h1);
                aj[k] = rj0.mul_add::<FMA>(V::splat(-h0), rj1 * (-h1));
            } else {
                ai[k] = ri0 * h0;
                aj[k] = rj0 * (-h0);
            }
        }
    }
    let mut d = [V::<L>::ZERO; 3];
    let mut delta = [V::<L>::ZERO; 3];
    for k in 0..3 {
        d[k] = xj[k] - xi[k];
        delta[k] = d[k] + aj[k] - ai[k];
    }
    // a lane with no bond may join two coincident points (padding): its zero stiffness then
    // still gives zero, not 0 / 0
    let len2 = d[2].mul_add::<FMA>(d[2], d[1].mul_add::<FMA>(d[1], d[0] * d[0])).max(V::splat(f64::MIN_POSITIVE));
    let inv = len2.rsqrt::<FMA>();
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

/// The i sides of the open tile (the strided blocks of one i0, one per direction, follow one
/// another): their forces and moments summed in registers and added to the scratch once, when
/// the tile ends, instead of once per block.
struct TileSum<const L: usize> {
    /// DE of lane 0 (`usize::MAX`: none open).
    i0: usize,
    force: [Lanes<L>; 3],
    moment: [Lanes<L>; 3],
}

impl<const L: usize> TileSum<L> {
    #[inline(always)]
    fn new() -> Self {
        TileSum { i0: usize::MAX, force: [Lanes::ZERO; 3], moment: [Lanes::ZERO; 3] }
    }

    /// Makes `i0`'s tile the open one (adding the one open before).
    #[inline(always)]
    fn open(&mut self, i0: usize, out: &Scatter<f64>, stride: usize) {
        if self.i0 != i0 {
            self.close(out, stride);
            self.i0 = i0;
        }
    }

    /// Adds the open tile's sums to the scratch.
    #[inline(always)]
    fn close(&mut self, out: &Scatter<f64>, stride: usize) {
        if self.i0 == usize::MAX {
            return;
        }
        let i0 = self.i0;
        assert!(i0 + L <= stride && out.len() >= 6 * stride, "tile {i0} outside the scratch");
        for k in 0..3 {
            // SAFETY: components < 6 and DEs up to i0 + L <= stride, checked above
            unsafe {
                out.add_lanes_unchecked(k * stride + i0, self.force[k]);
                out.add_lanes_unchecked((M - F + k) * stride + i0, self.moment[k]);
            }
        }
        *self = TileSum::new();
    }
}

/// Adds a block's results: strided, the i side to the open tile's sums and the j side with
/// vector read-modify-writes (a lane with no bond adds zeros); gathered, the lanes of `mask`
/// one by one.
#[inline(always)]
fn add<const L: usize, const STRIDED: bool>(
    s: &Schedule,
    b: usize,
    r: &BlockForces<L>,
    out: &Scatter<f64>,
    stride: usize,
    mask: u8,
    tile: &mut TileSum<L>,
) {
    // `out` starts at the forces: force k at k stride, moment k at (3 + k) stride
    let fo = |k: usize| k * stride;
    let mo = |k: usize| (M - F + k) * stride;
    if STRIDED {
        let blk = &s.blocks[b];
        let (i0, j0) = (blk.i0 as usize, blk.i0 as usize + blk.offset as usize);
        assert!(j0 + L <= stride && out.len() >= 6 * stride, "block {b} outside the scratch");
        tile.open(i0, out, stride);
        for k in 0..3 {
            tile.force[k] = tile.force[k] + r.force[k];
            tile.moment[k] = tile.moment[k] + r.moment_i[k];
            // SAFETY: components < 6 and DEs up to j0 + L <= stride, checked above
            unsafe {
                out.sub_lanes_unchecked(fo(k) + j0, r.force[k]);
                out.add_lanes_unchecked(mo(k) + j0, r.moment_j[k]);
            }
        }
    } else {
        for l in 0..L {
            if mask >> l & 1 == 0 {
                continue;
            }
            let (i, j) = (s.lane_i[b * L + l] as usize, s.lane_j[b * L + l] as usize);
            for k in 0..3 {
                out.add(fo(k) + i, r.force[k].0[l]);
                out.sub(fo(k) + j, r.force[k].0[l]);
                out.add(mo(k) + i, r.moment_i[k].0[l]);
                out.add(mo(k) + j, r.moment_j[k].0[l]);
            }
        }
    }
}

/// The kernel's four variants of a block: (edge, strided).
macro_rules! by_kind {
    ($blk:expr, $f:ident::<$l:ident, $fma:ident>($($arg:expr),*)) => {
        match ($blk.edge, $blk.strided) {
            (true, true) => $f::<$l, $fma, true, true>($($arg),*),
            (true, false) => $f::<$l, $fma, true, false>($($arg),*),
            (false, true) => $f::<$l, $fma, false, true>($($arg),*),
            (false, false) => $f::<$l, $fma, false, false>($($arg),*),
        }
    };
}

/// One block of elastic bonds: adds its forces and moments (the i side to `tile`); returns its
/// energy.
#[inline(always)]
fn elastic_block<const L: usize, const FMA: bool, const EDGE: bool, const STRIDED: bool>(
    s: &Schedule,
    b: usize,
    pose: Pose,
    out: &Scatter<f64>,
    tile: &mut TileSum<L>,
) -> f64 {
    let blk = &s.blocks[b];
    let (kn, ks) = if blk.uniform {
        let on = |k: f64| V::gather(|l| if blk.mask >> l & 1 == 1 { k } else { 0.0 });
        (on(blk.k[0]), on(blk.k[1]))
    } else {
        (V::load(&s.lane_kn[b * L..]), V::load(&s.lane_ks[b * L..]))
    };
    let r = evaluate::<L, FMA, EDGE, STRIDED>(s, b, pose, kn, ks);
    add::<L, STRIDED>(s, b, &r, out, pose.stride, s.blocks[b].mask, tile);
    r.energy.sum(L)
}

isa_variants!(elastic_avx512, elastic_avx2 => elastic(s: &Schedule, k: usize, pose: Pose, out: &Scatter<f64>) -> f64);

#[inline(always)]
fn elastic<const L: usize, const FMA: bool, const ENERGY: bool>(
    s: &Schedule,
    k: usize,
    pose: Pose,
    out: &Scatter<f64>,
) -> f64 {
    let mut energy = 0.0;
    let mut tile = TileSum::new();
    for b in s.chunk_start[k] as usize..s.chunk_start[k + 1] as usize {
        let e = by_kind!(s.blocks[b], elastic_block::<L, FMA>(s, b, pose, out, &mut tile));
        if ENERGY {
            energy += e;
        }
    }
    tile.close(out, pose.stride);
    energy
}

/// The fracture state the connective kernel reads and the onsets it flags.
struct Connective<'a> {
    state: &'a [BondState],
    critical: Onset<'a>,
    pending: &'a Scatter<'a, bool>,
}

/// Where the connective kernel reads each bond's onset stretch: chosen once per chunk, so that
/// each rule's lane loop is compiled for it alone.
enum Onset<'a> {
    /// Fixed onset stretches.
    Fixed(FixedOnset<'a>),
    /// Onset stretches and strengths that fall by subcritical growth over this step.
    Growing(GrowingOnset<'a>),
}

/// How the connective kernel decides a bond's onset.
trait OnsetRule {
    /// Whether bond `b` at the stretch `stretch` reaches its onset (growing its flaw first).
    fn reached(&self, b: usize, stretch: f64) -> bool;
}

/// The bonds' fixed onset stretches, m.
struct FixedOnset<'a>(&'a [f64]);

impl OnsetRule for FixedOnset<'_> {
    #[inline(always)]
    fn reached(&self, b: usize, stretch: f64) -> bool {
        stretch >= self.0[b]
    }
}

/// Onset stretches (m) and strengths (Pa) that fall by subcritical growth over this step
/// ([`crate::material::subcritical_growth`]), the flawed bonds' only.
struct GrowingOnset<'a> {
    critical: Scatter<'a, f64>,
    strength: Scatter<'a, f64>,
    flawed: &'a [bool],
    step: GrowthStep,
}

impl OnsetRule for GrowingOnset<'_> {
    #[inline(always)]
    fn reached(&self, b: usize, stretch: f64) -> bool {
        let c = self.critical.get(b);
        // most bonds are below the threshold: a compare, and no memory read beyond the stretch
        if stretch >= c {
            true
        } else if stretch < self.step.threshold_ratio * c || stretch <= 0.0 {
            false
        } else {
            self.grow(b, stretch, c)
        }
    }
}

impl GrowingOnset<'_> {
    /// Bond `b` at `stretch`, above the threshold but below its onset stretch `c`: a flawed
    /// bond's stress is its strength times stretch / c, its flaw grows, and fails at the stress
    /// reached if it has grown through it (`GrowthStep::grown`).
    #[cold]
    #[inline(never)]
    fn grow(&self, b: usize, stretch: f64, c: f64) -> bool {
        if !self.flawed[b] {
            return false;
        }
        let s = self.strength.get(b);
        let ratio = stretch / c;
        let f = self.step.factor(ratio, s).max(ratio);
        self.critical.set(b, c * f);
        self.strength.set(b, s * f);
        stretch >= c * f
    }
}

/// The onset stretches the connective kernel reads: fixed, or with the strengths and the flawed
/// bonds whose flaws grow over the step ([`accumulate_connective`]).
pub enum OnsetArg<'a> {
    /// The bonds' onset stretches, m.
    Fixed(&'a [f64]),
    /// The onset stretches (m) and strengths (Pa), updated by the step's growth of the flawed
    /// bonds.
    Growing { critical: &'a mut [f64], strength: &'a mut [f64], flawed: &'a [bool], step: GrowthStep },
}

/// A block's connective bonds under fracture; returns (energy, onsets flagged).
#[inline(always)]
fn connective_block<const L: usize, const FMA: bool, const EDGE: bool, const STRIDED: bool>(
    s: &Schedule,
    b: usize,
    pose: Pose,
    out: &Scatter<f64>,
    args: &Connective,
    rule: &impl OnsetRule,
    tile: &mut TileSum<L>,
) -> (f64, usize) {
    let lanes = &s.lane_bond[b * L..b * L + L];
    let mut live = 0u8;
    for (l, &bond) in lanes.iter().enumerate() {
        if bond != u32::MAX && args.state[bond as usize] == BondState::Connective {
            live |= 1 << l;
        }
    }
    if live == 0 {
        return (0.0, 0);
    }
    let on = |l: usize, v: f64| if live >> l & 1 == 1 { v } else { 0.0 };
    let kn = V::gather(|l| on(l, s.lane_kn[b * L + l]));
    let ks = V::gather(|l| on(l, s.lane_ks[b * L + l]));
    let mut r = evaluate::<L, FMA, EDGE, STRIDED>(s, b, pose, kn, ks);
    let mut flagged = 0;
    for l in 0..L {
        if live >> l & 1 == 1 && rule.reached(lanes[l] as usize, r.stretch.0[l]) {
            // the onset: no force this evaluation
            args.pending.set(lanes[l] as usize, true);
            flagged += 1;
            live &= !(1 << l);
            for k in 0..3 {
                r.force[k].0[l] = 0.0;
                r.moment_i[k].0[l] = 0.0;
                r.moment_j[k].0[l] = 0.0;
            }
            r.energy.0[l] = 0.0;
        }
    }
    add::<L, STRIDED>(s, b, &r, out, pose.stride, live, tile);
    (r.energy.sum(L), flagged)
}

isa_variants!(connective_avx512, connective_avx2 => connective_blocks(
    s: &Schedule,
    k: usize,
    pose: Pose,
    out: &Scatter<f64>,
    args: &Connective,
) -> (f64, usize));

#[inline(always)]
fn connective_blocks<const L: usize, const FMA: bool, const ENERGY: bool>(
    s: &Schedule,
    k: usize,
    pose: Pose,
    out: &Scatter<f64>,
    args: &Connective,
) -> (f64, usize) {
    match &args.critical {
        Onset::Fixed(rule) => connective_blocks_with::<L, FMA, ENERGY>(s, k, pose, out, args, rule),
        Onset::Growing(rule) => connective_blocks_with::<L, FMA, ENERGY>(s, k, pose, out, args, rule),
    }
}

/// [`connective_blocks`] with the onset `rule`.
#[inline(always)]
fn connective_blocks_with<const L: usize, const FMA: bool, const ENERGY: bool>(
    s: &Schedule,
    k: usize,
    pose: Pose,
    out: &Scatter<f64>,
    args: &Connective,
    rule: &impl OnsetRule,
) -> (f64, usize) {
    let (mut energy, mut flagged) = (0.0, 0);
    let mut tile = TileSum::new();
    for b in s.chunk_start[k] as usize..s.chunk_start[k + 1] as usize {
        let (e, n) = by_kind!(s.blocks[b], connective_block::<L, FMA>(s, b, pose, out, args, rule, &mut tile));
        if ENERGY {
            energy += e;
        }
        flagged += n;
    }
    tile.close(out, pose.stride);
    (energy, flagged)
}

/// Runs the bonds of every chunk through `chunk(k, pose, out)` (colour after colour, the chunks
/// of a colour concurrently on `team`) between packing `x`, `rot` into `scratch` and adding its
/// forces and moments to `f`, `m`; returns the sum of the chunks' values in chunk order.
#[allow(clippy::too_many_arguments)]
pub(super) fn run(
    s: &Schedule,
    team: Option<&Team>,
    x: &[Vec3],
    rot: &[Mat3],
    f: &mut [Vec3],
    m: &mut [Vec3],
    partial: &mut [f64],
    scratch: &mut LatticeScratch,
    chunk: &(dyn Fn(usize, Pose, &Scatter<f64>) -> f64 + Sync),
) -> f64 {
    if s.blocks.is_empty() {
        return 0.0;
    }
    let isa = s.isa.unwrap_or(Isa::Baseline);
    scratch.fit(x.len());
    scratch.pack(isa, team, x, rot);
    let (pose, out) = scratch.split();
    let sum = crate::exec::parallel::colour_sum(team, &s.colour_start, partial, &|k| {
        // SAFETY: chunks of one colour write disjoint DEs (every lane of their strided blocks);
        // colours run one after another
        let out = unsafe { Scatter::from_raw(out) };
        chunk(k, pose, &out)
    });
    scratch.unpack(isa, team, f, m);
    sum
}

/// Elastic bonds of chunk `k` with the schedule's instruction set; returns the energy if
/// `ENERGY`.
pub(super) fn elastic_chunk<const ENERGY: bool>(s: &Schedule, k: usize, pose: Pose, out: &Scatter<f64>) -> f64 {
    match s.isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the schedule's instruction set is one the host has (`Isa::detect`)
        Some(Isa::Avx512) => unsafe { elastic_avx512::<ENERGY>(s, k, pose, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above
        Some(Isa::Avx2) => unsafe { elastic_avx2::<ENERGY>(s, k, pose, out) },
        _ => elastic::<2, false, ENERGY>(s, k, pose, out),
    }
}

/// The connective bonds under fracture: like [`Bonds::accumulate`] for the bonds in the connective
/// state, except that a bond whose stretch reaches its onset stretch (`critical`, after the
/// step's growth of its flaw if it grows) applies no force and is flagged in `pending` (indexed
/// by bond), and `flagged[k]` counts chunk k's; returns the energy of the bonds applied if
/// `ENERGY`.
#[allow(clippy::too_many_arguments)]
pub fn accumulate_connective<const ENERGY: bool>(
    bonds: &Bonds,
    team: Option<&Team>,
    state: &[BondState],
    critical: OnsetArg,
    x: &[Vec3],
    rot: &[Mat3],
    f: &mut [Vec3],
    m: &mut [Vec3],
    pending: &mut [bool],
    flagged: &mut [u32],
    partial: &mut [f64],
    scratch: &mut LatticeScratch,
) -> f64 {
    let s = &bonds.schedule;
    assert!(s.isa.is_some() || bonds.is_empty(), "Bonds::schedule not called");
    let (pp, cp) = (SyncPtr::new(pending), SyncPtr::new(flagged));
    let onset = match critical {
        OnsetArg::Fixed(c) => Ok(c),
        OnsetArg::Growing { critical, strength, flawed, step } => {
            Err((SyncPtr::new(critical), SyncPtr::new(strength), flawed, step))
        }
    };
    run(s, team, x, rot, f, m, partial, scratch, &|k, pose, out| {
        // SAFETY: a chunk flags its own bonds and counts into its own entry
        let (pending, flagged) = unsafe { (Scatter::from_raw(pp), Scatter::from_raw(cp)) };
        let critical = match onset {
            Ok(c) => Onset::Fixed(FixedOnset(c)),
            // SAFETY: a chunk grows its own bonds' flaws
            Err((c, st, flawed, step)) => unsafe {
                Onset::Growing(GrowingOnset {
                    critical: Scatter::from_raw(c),
                    strength: Scatter::from_raw(st),
                    flawed,
                    step,
                })
            },
        };
        let args = Connective { state, critical, pending: &pending };
        let (energy, n) = match s.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the schedule's instruction set is one the host has (`Isa::detect`)
            Some(Isa::Avx512) => unsafe { connective_avx512::<ENERGY>(s, k, pose, out, &args) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above
            Some(Isa::Avx2) => unsafe { connective_avx2::<ENERGY>(s, k, pose, out, &args) },
            _ => connective_blocks::<2, false, ENERGY>(s, k, pose, out, &args),
        };
        flagged.set(k, n as u32);
        energy
    })
}

/// The kernel's side of [`Bonds`]: their order and layout, and their forces.
impl Bonds {
    /// Puts the bonds in the vectorised kernel's order ([`order`]) and lays them out
    /// for `isa`. Call before anything refers to bonds by index.
    pub fn schedule(&mut self, isa: Isa) {
        let (perm, chunks, groups) = order(self);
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
        run(s, team, x, rot, f, m, partial, scratch, &|k, pose, out| elastic_chunk::<ENERGY>(s, k, pose, out))
    }
}
