//! Four-point links, Eq. (18)-(21): the linked point L = x_d + R_d s (rigidly attached to the DE
//! and turning with it) is tied to FE node n by a spring K_c:
//!
//!   W = 1/2 K_c |x_n - L|^2,  f_d = K_c (x_n - L) (Eq. 19), M_d = (R_d s) x f_d (Eq. 20),
//!   f_n = -f_d (Eq. 21).

use crate::{Mat3, Vec3};

/// All four-point links.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct FourPointLinks {
    /// DE index.
    pub de: Vec<u32>,
    /// FE node index.
    pub node: Vec<u32>,
    /// Reference offset s of the linked point from the DE centre, m.
    pub offset: Vec<Vec3>,
    /// K_c, N/m.
    pub stiffness: Vec<f64>,
}

/// Force on the DE's linked point, its arm, and the energy of one link.
#[inline(always)]
pub fn link_force(xd: &Vec3, rd: &Mat3, offset: &Vec3, xn: &Vec3, k: f64) -> (Vec3, Vec3, f64) {
    let arm = rd * offset;
    let delta = xn - (xd + arm);
    (delta * k, arm, 0.5 * k * delta.norm_squared())
}

impl FourPointLinks {
    /// Number of links.
    pub fn len(&self) -> usize {
        self.de.len()
    }

    /// `true` if there are none.
    pub fn is_empty(&self) -> bool {
        self.de.is_empty()
    }

    /// Adds link forces to DEs (force, moment) and nodes; returns the energy if `ENERGY`.
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate<const ENERGY: bool>(
        &self,
        de_x: &[Vec3],
        de_rot: &[Mat3],
        node_x: &[Vec3],
        de_f: &mut [Vec3],
        de_m: &mut [Vec3],
        node_f: &mut [Vec3],
    ) -> f64 {
        let mut energy = 0.0;
        for l in 0..self.de.len() {
            let (d, n) = (self.de[l] as usize, self.node[l] as usize);
            let (f, arm, e) = link_force(&de_x[d], &de_rot[d], &self.offset[l], &node_x[n], self.stiffness[l]);
            de_f[d] += f;
            de_m[d] += arm.cross(&f);
            node_f[n] -= f;
            if ENERGY {
                energy += e;
            }
        }
        energy
    }
}
