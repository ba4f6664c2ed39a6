//! Contact between two DEs whose bond has left the connective state (section 2.3: the contact
//! model that follows the cohesive model), so that fragments do not pass through each other.
//!
//! A penalty in compression only, along the line of centres: with L_0 the reference distance of
//! the pair (2r for face neighbours, 2 sqrt(2) r for edge neighbours; or the centre distance at
//! onset if that was shorter, see [`super::fracture`]), d = |x_j - x_i| and
//! n = (x_j - x_i) / d,
//!
//!   W = 1/2 k (L_0 - d)^2 if d < L_0, else 0;   force on i = -k (L_0 - d) n, on j the opposite,
//!
//! with k the bond's own normal stiffness k_n: closed crack faces push back as the intact lattice
//! would in compression. Nothing in tension; no friction. The force acts through the centres, so
//! it conserves linear and angular momentum and derives from W.

use crate::Vec3;

/// Force on DE i (N) and energy (J) of the contact of a pair at centres `xi`, `xj` with reference
/// distance `rest` (m) and stiffness `k` (N/m).
#[inline]
pub fn contact_force(xi: &Vec3, xj: &Vec3, rest: f64, k: f64) -> (Vec3, f64) {
    let d = xj - xi;
    let len = d.norm();
    let overlap = rest - len;
    if overlap > 0.0 && len > 0.0 {
        (d * (-k * overlap / len), 0.5 * k * overlap * overlap)
    } else {
        (Vec3::zeros(), 0.0)
    }
}
