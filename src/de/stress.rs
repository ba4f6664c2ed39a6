//! The averaged stress tensor of a DE, Eq. (9) (Fortin et al. 2003, de Saxce et al. 2004):
//!
//!   sigma = -1/V int_V r (rho u_dd)^T dV + 1/V sum_c r_c f_c^T,
//!
//! summed over the bond (connect and cohesive), interface (link) and contact forces f_c acting
//! on the DE at arms r_c from its mass centre. For a rigid sphere the inertia integral is
//! J (alpha x)^T + J (omega omega^T - |omega|^2 I) with J = I/2 per axis; its antisymmetric part
//! equals that of the force sum (the moment balance of Eq. 1), so the tensor is symmetric; we
//! return the symmetric part.

use crate::{Mat3, Vec3};

/// Accumulates r_c f_c^T over the forces acting on one DE.
#[derive(Clone, Copy, Debug, Default)]
pub struct StressSum {
    sum: Mat3,
}

impl StressSum {
    /// Adds a force `force` acting at `arm` from the centre.
    #[inline]
    pub fn add(&mut self, arm: &Vec3, force: &Vec3) {
        self.sum += arm * force.transpose();
    }

    /// The symmetric averaged stress, Pa, for cell volume `volume`, sphere inertia `inertia` and
    /// angular velocity `omega` (the centripetal part of the inertia term).
    pub fn finish(&self, volume: f64, inertia: f64, omega: &Vec3) -> Mat3 {
        let j = 0.5 * inertia;
        let centripetal = (omega * omega.transpose() - Mat3::identity() * omega.norm_squared()) * j;
        let s = (self.sum - centripetal) / volume;
        (s + s.transpose()) * 0.5
    }
}

/// Von Mises equivalent stress of a symmetric tensor, Pa.
pub fn von_mises(s: &Mat3) -> f64 {
    let d = [s[(0, 0)] - s[(1, 1)], s[(1, 1)] - s[(2, 2)], s[(2, 2)] - s[(0, 0)]];
    (0.5 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        + 3.0 * (s[(0, 1)].powi(2) + s[(1, 2)].powi(2) + s[(2, 0)].powi(2)))
    .sqrt()
}

/// Largest principal value of a symmetric tensor, Pa.
pub fn max_principal(s: &Mat3) -> f64 {
    let sym = (s + s.transpose()) * 0.5;
    sym.symmetric_eigenvalues().max()
}
