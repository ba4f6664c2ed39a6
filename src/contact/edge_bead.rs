//! The elastic bead under a plate's edge (a windshield's urethane bond, [`crate::scene::Bead`]):
//! a Winkler foundation over a strip of the bottom surface, springs to ground at its nodes.
//!
//! The strip of width w along an edge carries springs of modulus k / w per unit area (k the
//! stiffness per unit length of edge: k_n along y, k_t along x and z). Each bottom face lumps
//! the part of its area inside the strips onto its four nodes by the integrals of its bilinear
//! shape functions over that part, A_a = int N_a dA (exact for a strip edge that cuts a face),
//! so node a carries the spring k A_a / w, force f_a = -k A_a / w (x_a - X_a) and energy
//! 1/2 k A_a / w |x_a - X_a|^2 per direction (X_a the node's reference position). The strips of
//! two adjacent edges overlap in the corner square, which is counted once.

use crate::Vec3;

/// Springs to ground at the bottom nodes of the bead strips.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct EdgeBead {
    /// FE node of each spring.
    pub nodes: Vec<u32>,
    /// Spring stiffness along x, y and z, N/m.
    pub stiffness: Vec<Vec3>,
}

impl EdgeBead {
    /// Springs at the bottom nodes of the grid's faces within the strips `strips` (rectangles
    /// [x0, x1] x [z0, z1] in the bottom plane, which may overlap: their overlap is counted
    /// once), of stiffness `per_area` per unit area along x, y, z in N/m^3. `node` gives the FE
    /// node of grid point (i, k) of the bottom plane (None: not an FE node, skipped), `xs` and
    /// `zs` the grid lines.
    pub fn build(
        xs: &[f64],
        zs: &[f64],
        strips: &[[f64; 4]],
        per_area: Vec3,
        node: impl Fn(usize, usize) -> Option<u32>,
    ) -> EdgeBead {
        let mut at = std::collections::HashMap::<u32, usize>::new();
        let mut bead = EdgeBead::default();
        for i in 0..xs.len().saturating_sub(1) {
            for k in 0..zs.len().saturating_sub(1) {
                let face = [xs[i], xs[i + 1], zs[k], zs[k + 1]];
                // inclusion-exclusion over the strips and their pairwise overlaps (three strips
                // never share a point: each is narrower than half the plate)
                let mut w = [Vec3::zeros(); 4];
                for (a, ra) in strips.iter().enumerate() {
                    add_springs(&mut w, &face, ra, per_area, 1.0);
                    for rb in &strips[a + 1..] {
                        let both = [ra[0].max(rb[0]), ra[1].min(rb[1]), ra[2].max(rb[2]), ra[3].min(rb[3])];
                        add_springs(&mut w, &face, &both, per_area, -1.0);
                    }
                }
                for (c, (di, dk)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                    if w[c] == Vec3::zeros() {
                        continue;
                    }
                    let Some(n) = node(i + di, k + dk) else { continue };
                    let slot = *at.entry(n).or_insert_with(|| {
                        bead.nodes.push(n);
                        bead.stiffness.push(Vec3::zeros());
                        bead.nodes.len() - 1
                    });
                    bead.stiffness[slot] += w[c];
                }
            }
        }
        bead
    }

    /// Adds the spring forces at positions `x` (reference positions `x0`); returns the energy
    /// if `ENERGY`.
    pub fn accumulate<const ENERGY: bool>(&self, x: &[Vec3], x0: &[Vec3], f: &mut [Vec3]) -> f64 {
        let mut energy = 0.0;
        for (&n, k) in self.nodes.iter().zip(&self.stiffness) {
            let u = x[n as usize] - x0[n as usize];
            let force = k.component_mul(&u);
            f[n as usize] -= force;
            if ENERGY {
                energy += 0.5 * force.dot(&u);
            }
        }
        energy
    }

    /// Total stiffness of the springs along x, y and z, N/m (for tests: k times the strips'
    /// area over their width).
    pub fn total_stiffness(&self) -> Vec3 {
        self.stiffness.iter().sum()
    }
}

/// Adds `sign` x `k` x the integrals of the face's four bilinear shape functions (nodes in the
/// order (x0, z0), (x1, z0), (x0, z1), (x1, z1)) over the part of `face` = [x0, x1, z0, z1]
/// inside `rect`.
fn add_springs(w: &mut [Vec3; 4], face: &[f64; 4], rect: &[f64; 4], k: Vec3, sign: f64) {
    let (a0, a1) = (face[0].max(rect[0]), face[1].min(rect[1]));
    let (b0, b1) = (face[2].max(rect[2]), face[3].min(rect[3]));
    if a1 <= a0 || b1 <= b0 {
        return;
    }
    // int over [p, q] of the linear functions that are 1 at one end of [lo, hi] and 0 at the other
    let ends = |lo: f64, hi: f64, p: f64, q: f64| {
        let len = hi - lo;
        let up = ((q - lo).powi(2) - (p - lo).powi(2)) / (2.0 * len);
        (q - p - up, up)
    };
    let (x_lo, x_hi) = ends(face[0], face[1], a0, a1);
    let (z_lo, z_hi) = ends(face[2], face[3], b0, b1);
    for (c, v) in [x_lo * z_lo, x_hi * z_lo, x_lo * z_hi, x_hi * z_hi].into_iter().enumerate() {
        w[c] += k * (sign * v);
    }
}
