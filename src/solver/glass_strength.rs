//! The strength of every DE bond and FE glass face at the start: drawn from the Weibull law of
//! the ply face it is at ([`crate::scene::SurfaceStrength`], docs/glass-strength.md), or the
//! scene's `tensile_strength` inside the glass and in the deterministic mode.
//!
//! # Which face
//! A glass ply has two faces in y: its bottom and its top, one the tin side
//! ([`crate::scene::Ply::tin_side`]) and the other the air side. A DE bond is at a face when one
//! of its DEs is in the ply's outer layer of cells there (its cell touches the face); an FE face
//! is at a ply face when its elements reach it. A bond or face at both (a ply one cell or one
//! element thick) is as strong as the weaker of its two draws: either flaw breaks it.
//!
//! # The area a draw stands for
//! The Weibull law's area is the surface under tension: surface flaws do not know how deep a
//! cell or element is. A lattice direction's bonds tile the outer layer of cells one per cell,
//! so a bond stands for one cell's face, (2r)^2; an FE face normal to x (z) stands for its
//! trace on the surface, the elements' width in z (x), times the mean length of its two elements
//! in x (z), the faces of that axis tiling the surface once. Under a stress that pulls one
//! direction's bonds (faces) the draws then give the weakest-link law of the stressed surface;
//! under a biaxial stress that pulls k directions at once they give it for k times the area,
//! strengths lower by k^(-1/m) (at most 4 in-plane directions of the lattice: 18% at m = 7;
//! 2 of the FE mesh: 9%).
//!
//! # Rate
//! With subcritical growth the laws are strengths at their tests' stress rate: each draw is
//! turned into the inert strength of its flaw ([`SubcriticalGrowth::inert_strength`]), which
//! the run lowers by growth where the stress is high ([`crate::de::fracture`],
//! [`super::face_cracks`]).
//!
//! # Draws
//! One uniform number per (bond or face, ply face) from [`crate::material::weibull::uniform`]
//! keyed by the seed, the kind and face (the stream) and the item: a bond by its two DEs, a
//! face by its two elements, so the strengths depend on the seed and the mesh alone (not on the
//! bonds' order, the host's lanes or the thread count).

use super::Discretisation;
use crate::de::Bonds;
use crate::fe::crack_faces::CandidateFace;
use crate::material::subcritical_growth::{GrowthStep, SubcriticalGrowth};
use crate::material::weibull::{uniform, WeibullLaw};
use crate::scene::{Scene, Side, SurfaceStrength};
use crate::Vec3;
use serde::{Deserialize, Serialize};

/// Streams of the draws: the kind of item times 2, plus 0 for a ply's bottom face, 1 for its top.
const BOND_STREAM: u64 = 2;
const FACE_STREAM: u64 = 4;

/// The strength of each item and whether it is a surface flaw's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Strengths {
    /// Strength, Pa.
    pub strength: Vec<f64>,
    /// At a ply face (its strength drawn, its flaw growing with subcritical growth on).
    pub flawed: Vec<bool>,
}

/// The subcritical growth of the FE glass faces' flaws: the law, the flawed faces and the time
/// of the last check.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FaceGrowth {
    /// The law.
    pub law: SubcriticalGrowth,
    /// Whether each candidate face is at a ply face.
    pub flawed: Vec<bool>,
    /// Time of the last growth, s.
    pub time: f64,
}

impl FaceGrowth {
    /// The growth from the last check to `time` (s), None if no time has passed.
    pub fn step(&mut self, time: f64) -> Option<GrowthStep> {
        let dt = time - self.time;
        self.time = time;
        (dt > 0.0).then(|| self.law.step(dt))
    }
}

/// The laws of ply `p`'s bottom and top faces.
fn face_laws(scene: &Scene, s: &SurfaceStrength, p: usize) -> [WeibullLaw; 2] {
    match scene.plies[p].tin_side {
        Side::Below => [s.tin, s.air],
        Side::Above => [s.air, s.tin],
    }
}

/// The y-range of each ply, m.
fn ply_ranges(scene: &Scene) -> Vec<(f64, f64)> {
    let mut y0 = 0.0;
    scene
        .plies
        .iter()
        .map(|p| {
            let r = (y0, y0 + p.thickness);
            y0 = r.1;
            r
        })
        .collect()
}

/// The strength of an item at the faces `at` ([bottom, top]) of ply `p`, of surface `area`
/// (m^2), keyed by `key` in the streams from `stream`: the weaker draw of its faces (inert, with
/// growth), or `tensile_strength` at neither.
fn draw(scene: &Scene, s: &SurfaceStrength, p: usize, at: [bool; 2], stream: u64, key: u64, area: f64) -> f64 {
    let laws = face_laws(scene, s, p);
    let seed = scene.fracture.seed;
    let mut strength = f64::INFINITY;
    for side in 0..2 {
        if at[side] {
            let u = uniform(seed, stream + side as u64, key);
            strength = strength.min(laws[side].quantile(u, area));
        }
    }
    if !strength.is_finite() {
        return scene.fracture.tensile_strength;
    }
    match &s.crack_growth {
        Some(g) => g.inert_strength(strength, s.test_stress_rate),
        None => strength,
    }
}

/// Strengths of the DE `bonds` (DE reference centres `de_x`, plies `de_ply`) of `scene` (its
/// `de_radius` the lattice's).
pub fn bond_strengths(scene: &Scene, bonds: &Bonds, de_x: &[Vec3], de_ply: &[u8]) -> Strengths {
    let n = bonds.len();
    let Some(s) = &scene.fracture.surface_strength else {
        return Strengths { strength: vec![scene.fracture.tensile_strength; n], flawed: vec![false; n] };
    };
    let r = scene.de_radius;
    let ranges = ply_ranges(scene);
    // which faces of its ply a DE's cell touches: its centre r from the face
    let at = |d: usize| {
        let (y0, y1) = ranges[de_ply[d] as usize];
        let y = de_x[d].y;
        [y - y0 < 1.5 * r, y1 - y < 1.5 * r]
    };
    let area = 4.0 * r * r;
    let mut out = Strengths { strength: Vec::with_capacity(n), flawed: Vec::with_capacity(n) };
    for b in 0..n {
        let (i, j) = (bonds.i[b] as usize, bonds.j[b] as usize);
        let (ai, aj) = (at(i), at(j));
        let faces = [ai[0] || aj[0], ai[1] || aj[1]];
        let key = ((i.min(j) as u64) << 32) | i.max(j) as u64;
        out.strength.push(draw(scene, s, de_ply[i] as usize, faces, BOND_STREAM, key, area));
        out.flawed.push(faces[0] || faces[1]);
    }
    out
}

/// Strengths of the candidate `faces` of the FE glass of `disc` (of `scene`).
pub fn face_strengths(scene: &Scene, disc: &Discretisation, faces: &[CandidateFace]) -> Strengths {
    let n = faces.len();
    let Some(s) = &scene.fracture.surface_strength else {
        let fr = &scene.fracture;
        let strength = faces
            .iter()
            .map(|f| if f.is_interface() { fr.delamination.strength } else { fr.tensile_strength })
            .collect();
        return Strengths { strength, flawed: vec![false; n] };
    };
    let ranges = ply_ranges(scene);
    let h = &disc.hexes;
    let tol = 1e-9 * scene.thickness();
    let mut out = Strengths { strength: Vec::with_capacity(n), flawed: Vec::with_capacity(n) };
    for f in faces {
        if f.is_interface() {
            // the glass's bond to the interlayer: its own law, no flaw
            out.strength.push(scene.fracture.delamination.strength);
            out.flawed.push(false);
            continue;
        }
        let [lower, upper] = f.elements.map(|e| e as usize);
        let p = disc.hex_ply[lower] as usize;
        let (y0, y1) = ranges[p];
        // the elements' y-range (the two share it: the face is normal to x or z)
        let (lo, hi) = h.nodes[lower]
            .iter()
            .map(|&n| disc.node_x0[n as usize].y)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
        let at = [(lo - y0).abs() < tol, (hi - y1).abs() < tol];
        let axis = f.axis as usize;
        let size = |e: usize| h.types[h.kind[e] as usize].size[axis];
        let area = f.area / (hi - lo) * 0.5 * (size(lower) + size(upper));
        let key = ((lower as u64) << 32) | upper as u64;
        out.strength.push(draw(scene, s, p, at, FACE_STREAM, key, area));
        out.flawed.push(at[0] || at[1]);
    }
    out
}
