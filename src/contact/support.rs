//! Support blocks against the beam: node-to-node penalty pairs (the support grids share the
//! beam's x-z spacing, so each support surface node faces one beam node).

use crate::Vec3;

/// Contact pairs, each a lower and an upper node.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SupportContacts {
    /// Node below the interface (support top for a support underneath, beam top for one above).
    pub lower: Vec<u32>,
    /// Node above the interface.
    pub upper: Vec<u32>,
    /// Penalty stiffness, N/m.
    pub stiffness: Vec<f64>,
    /// Offset added to every gap (see [`super::RigidImpactor::gap_bias`]).
    pub gap_bias: f64,
}

impl SupportContacts {
    /// Adds the contact forces; returns the energy if `ENERGY`.
    pub fn accumulate<const ENERGY: bool>(&self, x: &[Vec3], f: &mut [Vec3]) -> f64 {
        let mut energy = 0.0;
        for p in 0..self.lower.len() {
            let (lo, up) = (self.lower[p] as usize, self.upper[p] as usize);
            let g = (x[lo].y - x[up].y + self.gap_bias).max(0.0);
            let fy = self.stiffness[p] * g;
            f[lo].y -= fy;
            f[up].y += fy;
            if ENERGY {
                energy += 0.5 * fy * g;
            }
        }
        energy
    }
}
