//! Where the FE glass may crack: the faces between glass hexahedra, the traction on them, and
//! how a node splits once faces around it have cracked (issue 27; the design and its cost in
//! docs/crack-growth.md).
//!
//! Fracture is inserted into the FE glass extrinsically, with the DE bonds' law
//! ([`crate::material::cohesive`], section 2.3, Eq. 3-7), so that a crack leaving the DE zone
//! meets one material: a face between two glass hexahedra becomes cohesive when the normal
//! traction on it reaches the strength sigma_c (mode I onset, as a DE bond's: shear alone does not
//! start a crack, [`crate::de::fracture`]). Candidates are the faces normal to x and z: a glass
//! ply cracks through its thickness (radial and ring cracks), not parallel to its surface.
//!
//! # The traction
//! A one-point element's stress is its centroid's: in bending, the mid-depth of its layer, half
//! the surface stress of a ply of two layers. The check therefore reads the stress at the face's
//! four corners from each element's trilinear deformation field (exact in pure bending on a box,
//! where the incompatible modes only remove the parasitic shear) and takes the two elements' mean
//! at each corner; the face's traction is the largest of the four.
//!
//! # Node splitting
//! A node is copied when its incident hexahedra (at most 8) fall into several groups that no
//! uncracked face joins ([`node_groups`]): around a node of the plate's interior the 4 in-plane
//! quadrants form a ring, so one cracked face (a crack tip) leaves it whole and two split it in
//! two; at the plate's edge the quadrants form a path, and one cracked face splits it.

use super::incompatible_modes::NODE_SIGNS;
use super::ElementType;
use crate::{Mat3, Vec3};
use std::collections::HashMap;

/// A face shared by two glass hexahedra, normal to x or z, or by a glass hexahedron and an
/// interlayer one, normal to y (the interface, [`interface_faces`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CandidateFace {
    /// The two hexahedra: the one on the face's lower side (smaller x, y or z) first.
    pub elements: [u32; 2],
    /// The face's four nodes.
    pub nodes: [u32; 4],
    /// The face's normal: 0 for x, 2 for z (a crack in the glass), 1 for y (the interface).
    pub axis: u8,
    /// Reference area, m^2.
    pub area: f64,
    /// Reference centre, m.
    pub centre: Vec3,
}

impl CandidateFace {
    /// Whether the face is between glass and interlayer (normal y): its crack is a delamination.
    pub fn is_interface(&self) -> bool {
        self.axis == 1
    }
}

/// The side of element `e` whose nodes have sign `sign` along `axis` ([`NODE_SIGNS`] order).
fn side(nodes: &[[u32; 8]], e: usize, axis: usize, sign: f64) -> [u32; 4] {
    let mut f = [0u32; 4];
    let mut k = 0;
    for (a, s) in NODE_SIGNS.iter().enumerate() {
        if s[axis] == sign {
            f[k] = nodes[e][a];
            k += 1;
        }
    }
    f
}

fn sorted(mut f: [u32; 4]) -> [u32; 4] {
    f.sort_unstable();
    f
}

/// The face `nodes` (reference positions `x0`) between `lower` and `upper`, normal to `axis`.
fn face_between(lower: u32, upper: u32, nodes: [u32; 4], axis: u8, x0: &[Vec3]) -> CandidateFace {
    let p: [Vec3; 4] = nodes.map(|n| x0[n as usize]);
    let (lo, hi) = p.iter().fold((p[0], p[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)));
    let d = hi - lo;
    let area = match axis {
        0 => d.y * d.z,
        1 => d.x * d.z,
        _ => d.x * d.y,
    };
    CandidateFace { elements: [lower, upper], nodes, axis, area, centre: (lo + hi) * 0.5 }
}

/// The faces normal to y between a hexahedron for which `glass(e)` holds and one for which
/// `interlayer(e)` does (in either order), the lower element first, in the order of the lower
/// element: where the glass may debond from the interlayer.
pub fn interface_faces(
    nodes: &[[u32; 8]],
    x0: &[Vec3],
    glass: impl Fn(usize) -> bool,
    interlayer: impl Fn(usize) -> bool,
) -> Vec<CandidateFace> {
    let either = |e: usize| glass(e) || interlayer(e);
    let upper: HashMap<[u32; 4], u32> =
        (0..nodes.len()).filter(|&e| either(e)).map(|e| (sorted(side(nodes, e, 1, 1.0)), e as u32)).collect();
    let mut out = vec![];
    for e in (0..nodes.len()).filter(|&e| either(e)) {
        let lower_side = side(nodes, e, 1, -1.0);
        if let Some(&below) = upper.get(&sorted(lower_side)) {
            let b = below as usize;
            if (glass(e) && interlayer(b)) || (interlayer(e) && glass(b)) {
                out.push(face_between(below, e as u32, lower_side, 1, x0));
            }
        }
    }
    out.sort_by_key(|f| f.elements[0]);
    out
}

/// The faces normal to x or z shared by two hexahedra for which `glass(e)` holds, in the order of
/// their lower element and then of the axis. `nodes` are the hexahedra's nodes in
/// [`NODE_SIGNS`] order, `x0` the reference positions (axis-aligned boxes).
pub fn candidate_faces(nodes: &[[u32; 8]], x0: &[Vec3], glass: impl Fn(usize) -> bool) -> Vec<CandidateFace> {
    // the upper face (+ side) of each glass element along x and z, keyed by its sorted nodes
    let side = |e: usize, axis: usize, sign: f64| side(nodes, e, axis, sign);
    let mut upper: HashMap<([u32; 4], u8), u32> = HashMap::new();
    for e in (0..nodes.len()).filter(|&e| glass(e)) {
        for axis in [0u8, 2] {
            upper.insert((sorted(side(e, axis as usize, 1.0)), axis), e as u32);
        }
    }
    let mut out = vec![];
    for e in (0..nodes.len()).filter(|&e| glass(e)) {
        for axis in [0u8, 2] {
            let lower_side = side(e, axis as usize, -1.0);
            if let Some(&below) = upper.get(&(sorted(lower_side), axis)) {
                out.push(face_between(below, e as u32, lower_side, axis, x0));
            }
        }
    }
    out.sort_by_key(|f| (f.elements[0], f.axis));
    out
}

/// The deformation gradient of a box element of type `ty` with nodal positions `x` at the
/// natural coordinates `xi` in [-1, 1]^3 (trilinear interpolation; at the centroid it is
/// [`ElementType::deformation_gradient`]).
pub fn deformation_gradient_at(ty: &ElementType, x: &[Vec3; 8], xi: [f64; 3]) -> Mat3 {
    let mut f = Mat3::zeros();
    for (a, s) in NODE_SIGNS.iter().enumerate() {
        let n = [1.0 + s[0] * xi[0], 1.0 + s[1] * xi[1], 1.0 + s[2] * xi[2]];
        // dN_a / dX_k = s_k (2 / h_k) prod_{m != k} n_m / 8
        let grad = Vec3::new(
            s[0] * 2.0 / ty.size[0] * n[1] * n[2] / 8.0,
            s[1] * 2.0 / ty.size[1] * n[0] * n[2] / 8.0,
            s[2] * 2.0 / ty.size[2] * n[0] * n[1] / 8.0,
        );
        f += x[a] * grad.transpose();
    }
    f
}

/// The Cauchy stress of a St. Venant-Kirchhoff box element at the natural coordinates `xi`, Pa.
pub fn stress_at(ty: &ElementType, x: &[Vec3; 8], xi: [f64; 3]) -> Mat3 {
    let def = deformation_gradient_at(ty, x, xi);
    let p1 = super::material::svk_energy_and_stress(ty.lambda, ty.mu, &def).1;
    super::material::cauchy_stress(&p1, &def)
}

/// The node of a box element next to node a along axis k ([`NODE_SIGNS`] order): the one whose
/// sign differs in k alone.
pub const NEIGHBOUR: [[usize; 3]; 8] =
    [[1, 3, 4], [0, 2, 5], [3, 1, 6], [2, 0, 7], [5, 7, 0], [4, 6, 1], [7, 5, 2], [6, 4, 3]];

/// The normal stresses S_xx and S_zz (second Piola-Kirchhoff, St. Venant-Kirchhoff, Pa) at the
/// eight corners of a box element of type `ty` with nodal positions `x`: what
/// [`face_traction`] reads, at a fortieth of its cost. At a corner the trilinear field's
/// deformation gradient has for column k the edge from the corner along k over its reference
/// length, so the Green-Lagrange normal strains are E_kk = (|edge_k|^2 / h_k^2 - 1) / 2 and
/// S_ii = lambda tr E + 2 mu E_ii exactly; S differs from the Cauchy normal stress by terms of
/// the order of the strain (1e-3 at the strength of glass), which the check can ignore.
pub fn corner_normal_stress(ty: &ElementType, x: &[Vec3; 8]) -> [[f64; 2]; 8] {
    let inv_h2 = ty.size.map(|h| 1.0 / (h * h));
    // the squared edge lengths along x (from the nodes of sign -1 in x), y and z
    let edge = |a: usize, k: usize| (x[NEIGHBOUR[a][k]] - x[a]).norm_squared() * inv_h2[k];
    let ex = [edge(0, 0), edge(3, 0), edge(4, 0), edge(7, 0)]; // nodes 0, 3, 4, 7 have s_x = -1
    let ey = [edge(0, 1), edge(1, 1), edge(4, 1), edge(5, 1)]; // 0, 1, 4, 5: s_y = -1
    let ez = [edge(0, 2), edge(1, 2), edge(2, 2), edge(3, 2)]; // 0..4: s_z = -1
    let mut out = [[0.0; 2]; 8];
    for (a, s) in NODE_SIGNS.iter().enumerate() {
        // which edge along k passes through node a: indexed by the other two signs
        let xk = match (s[1] > 0.0, s[2] > 0.0) {
            (false, false) => ex[0],
            (true, false) => ex[1],
            (false, true) => ex[2],
            (true, true) => ex[3],
        };
        let yk = match (s[0] > 0.0, s[2] > 0.0) {
            (false, false) => ey[0],
            (true, false) => ey[1],
            (false, true) => ey[2],
            (true, true) => ey[3],
        };
        let zk = match (s[0] > 0.0, s[1] > 0.0) {
            (false, false) => ez[0],
            (true, false) => ez[1],
            (false, true) => ez[3],
            (true, true) => ez[2],
        };
        let (exx, eyy, ezz) = (0.5 * (xk - 1.0), 0.5 * (yk - 1.0), 0.5 * (zk - 1.0));
        let tr = ty.lambda * (exx + eyy + ezz);
        out[a] = [tr + 2.0 * ty.mu * exx, tr + 2.0 * ty.mu * ezz];
    }
    out
}

/// For corner k of `face` (its `nodes[k]`), the local node in the lower element and in the
/// upper one ([`NODE_SIGNS`] order).
pub fn corner_locals(axis: u8) -> [[usize; 2]; 4] {
    let axis = axis as usize;
    let mut out = [[0; 2]; 4];
    let mut k = 0;
    for (a, s) in NODE_SIGNS.iter().enumerate() {
        if s[axis] < 0.0 {
            out[k] = [NEIGHBOUR[a][axis], a];
            k += 1;
        }
    }
    out
}

/// The normal traction on `face`, Pa: at each of its four corners the mean of the two elements'
/// normal stress there, the largest of the four (see the module doc). `types`, `kind` and
/// `nodes` are the hexahedra's, `x` the current positions.
pub fn face_traction(face: &CandidateFace, types: &[ElementType], kind: &[u16], nodes: &[[u32; 8]], x: &[Vec3]) -> f64 {
    let axis = face.axis as usize;
    let (lower, upper) = (face.elements[0] as usize, face.elements[1] as usize);
    let gather = |e: usize| -> [Vec3; 8] { std::array::from_fn(|a| x[nodes[e][a] as usize]) };
    let (xl, xu) = (gather(lower), gather(upper));
    let (tl, tu) = (&types[kind[lower] as usize], &types[kind[upper] as usize]);
    let mut worst = f64::NEG_INFINITY;
    // the face's corners: the lower element's + side, the upper's - side, same other signs
    for s in NODE_SIGNS.iter().filter(|s| s[axis] == 1.0) {
        let mut xi_l = *s;
        let mut xi_u = *s;
        xi_l[axis] = 1.0;
        xi_u[axis] = -1.0;
        let sl = stress_at(tl, &xl, xi_l)[(axis, axis)];
        let su = stress_at(tu, &xu, xi_u)[(axis, axis)];
        worst = worst.max(0.5 * (sl + su));
    }
    worst
}

/// The groups of the elements `incident` to one node that stay joined through uncracked faces:
/// `joined(a, b)` tells whether elements a and b share an uncracked face containing the node.
/// One group: the node stays whole; several: it is copied, one copy per group. Groups are in
/// the order of their first element in `incident`, each in `incident`'s order.
pub fn node_groups(incident: &[u32], joined: impl Fn(u32, u32) -> bool) -> Vec<Vec<u32>> {
    let n = incident.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for a in 0..n {
        for b in a + 1..n {
            if joined(incident[a], incident[b]) {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                if ra != rb {
                    parent[ra.max(rb)] = ra.min(rb);
                }
            }
        }
    }
    let mut groups: Vec<(usize, Vec<u32>)> = vec![];
    for (i, &e) in incident.iter().enumerate() {
        let r = root(&mut parent, i);
        match groups.iter_mut().find(|(g, _)| *g == r) {
            Some((_, members)) => members.push(e),
            None => groups.push((r, vec![e])),
        }
    }
    groups.into_iter().map(|(_, m)| m).collect()
}
