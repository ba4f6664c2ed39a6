//! Surface-centre links (Yu et al. 2010): one linked point at the centre of the DE face, tied to
//! the centre of the FE face, x_c = (x_1 + x_2 + x_3 + x_4)/4:
//!
//!   W = 1/2 K_c |x_c - L|^2,  f_d = K_c (x_c - L),  f_nk = -f_d / 4.
//!
//! The DE can turn about this single point with no interface force (the zero-energy mode the
//! four-point method removes).

use crate::{Mat3, Vec3};

/// All surface-centre links.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct SurfaceCenterLinks {
    /// DE index.
    pub de: Vec<u32>,
    /// The four FE nodes of the face.
    pub nodes: Vec<[u32; 4]>,
    /// Reference offset of the face centre from the DE centre, m.
    pub offset: Vec<Vec3>,
    /// K_c, N/m.
    pub stiffness: Vec<f64>,
}

impl SurfaceCenterLinks {
    /// Number of links.
    pub fn len(&self) -> usize {
        self.de.len()
    }

    /// `true` if there are none.
    pub fn is_empty(&self) -> bool {
        self.de.is_empty()
    }

    /// Force on the DE's linked point, its arm and the energy of link `l`.
    #[inline(always)]
    pub fn link_force(&self, l: usize, de_x: &[Vec3], de_rot: &[Mat3], node_x: &[Vec3]) -> (Vec3, Vec3, f64) {
        let d = self.de[l] as usize;
        let nodes = &self.nodes[l];
        let center = (node_x[nodes[0] as usize]
            + node_x[nodes[1] as usize]
            + node_x[nodes[2] as usize]
            + node_x[nodes[3] as usize])
            * 0.25;
        super::four_point::link_force(&de_x[d], &de_rot[d], &self.offset[l], &center, self.stiffness[l])
    }

    /// Adds link forces to DEs and nodes; returns the energy if `ENERGY`.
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
            let (f, arm, e) = self.link_force(l, de_x, de_rot, node_x);
            let d = self.de[l] as usize;
            de_f[d] += f;
            de_m[d] += arm.cross(&f);
            for &n in &self.nodes[l] {
                node_f[n as usize] -= f * 0.25;
            }
            if ENERGY {
                energy += e;
            }
        }
        energy
    }
}
