//! St. Venant-Kirchhoff hyperelasticity: psi(E) = lambda/2 (tr E)^2 + mu E:E, with the
//! Green-Lagrange strain E = (F^T F - I)/2 and the second Piola-Kirchhoff stress
//! S = lambda tr(E) I + 2 mu E. For the small strains of glass it is linear elasticity; unlike
//! the linearised law it is invariant under rigid rotations, so a free body keeps its angular
//! momentum.

use crate::Mat3;

/// Strain energy density psi(F), J/m^3, and the first Piola-Kirchhoff stress P = F S, Pa.
#[inline(always)]
pub fn svk_energy_and_stress(lambda: f64, mu: f64, f: &Mat3) -> (f64, Mat3) {
    let c = f.transpose() * f;
    let e = (c - Mat3::identity()) * 0.5;
    let tr = e.trace();
    let s = e * (2.0 * mu) + Mat3::identity() * (lambda * tr);
    let psi = 0.5 * lambda * tr * tr + mu * e.component_mul(&e).sum();
    (psi, f * s)
}

/// Cauchy stress sigma = P F^T / det F, Pa.
pub fn cauchy_stress(p: &Mat3, f: &Mat3) -> Mat3 {
    p * f.transpose() / f.determinant()
}
