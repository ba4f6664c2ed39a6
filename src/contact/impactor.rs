//! The rigid impactor: a block moving in y whose bottom face presses on the top surface points
//! under its footprint (FE nodes and DE spheres; a sphere touches at its top point, centre + r).

use crate::Vec3;

/// A rigid block impactor in y.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct RigidImpactor {
    /// Mass, kg.
    pub mass: f64,
    /// Height of the bottom face at t = 0, m.
    pub initial_bottom: f64,
    /// Current height of the bottom face, m.
    pub bottom: f64,
    /// y-velocity (at the half step), m/s.
    pub velocity: f64,
    /// FE nodes under the footprint.
    pub nodes: Vec<u32>,
    /// Their penalty stiffness, N/m.
    pub node_stiffness: Vec<f64>,
    /// DEs under the footprint.
    pub des: Vec<u32>,
    /// Their penalty stiffness, N/m.
    pub de_stiffness: Vec<f64>,
    /// DE radius r (a sphere's top is its centre + r), m.
    pub radius: f64,
    /// y-force the glass exerts on the impactor at the last evaluation (positive = up), N.
    pub force: f64,
    /// Offset added to every gap; zero except when the stiffness is probed with all contacts
    /// closed ([`crate::solver::Model::max_frequency`]).
    pub gap_bias: f64,
}

impl RigidImpactor {
    /// Penetration of a point whose top is at height `top`, m (positive = overlapping).
    #[inline(always)]
    pub fn penetration(&self, top: f64) -> f64 {
        (top - self.bottom + self.gap_bias).max(0.0)
    }

    /// Adds contact forces on the glass, stores the force on the impactor; returns the energy if
    /// `ENERGY`.
    pub fn accumulate<const ENERGY: bool>(
        &mut self,
        node_x: &[Vec3],
        node_f: &mut [Vec3],
        de_x: &[Vec3],
        de_f: &mut [Vec3],
    ) -> f64 {
        let mut force = 0.0;
        let mut energy = 0.0;
        for (&n, &k) in self.nodes.iter().zip(&self.node_stiffness) {
            let g = self.penetration(node_x[n as usize].y);
            node_f[n as usize].y -= k * g;
            force += k * g;
            if ENERGY {
                energy += 0.5 * k * g * g;
            }
        }
        for (&d, &k) in self.des.iter().zip(&self.de_stiffness) {
            let g = self.penetration(de_x[d as usize].y + self.radius);
            de_f[d as usize].y -= k * g;
            force += k * g;
            if ENERGY {
                energy += 0.5 * k * g * g;
            }
        }
        self.force = force;
        energy
    }

    /// Contact force on DE `d` if it is under the footprint (for its averaged stress), N.
    pub fn force_on_de(&self, d: u32, de_x: &[Vec3]) -> Option<Vec3> {
        let idx = self.des.iter().position(|&e| e == d)?;
        let g = self.penetration(de_x[d as usize].y + self.radius);
        Some(Vec3::new(0.0, -self.de_stiffness[idx] * g, 0.0))
    }
}
