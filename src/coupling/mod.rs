//! DE/FE penalty coupling, section 3.3.
//!
//! The interface penalty of Eq. (12) is alpha = gamma K with K = min(K_d, K_f),
//! K = E / (1 - 2 nu) (Eq. 17). A link spring gets K_c = alpha A_link: for the four-point method
//! each of the four corners of a DE face (2r)^2 carries A_link = r^2, which is the paper's
//! K_c = gamma K r^2.
//!
//! # The unit of gamma
//! K_c must be a stiffness (N/m) while K r^2 is a force (N): gamma carries 1/length, and its
//! value depends on the length unit. The paper's statement that gamma = 0.013-0.015 is "large
//! enough" for the results to converge to FE (Fig. 9) holds with gamma per millimetre: in SI,
//! alpha = 0.015/mm * K = 1.85e12 Pa/m for glass, stiff enough that the interface slip of the
//! cantilever changes its deflection by about 1% (our table in docs/validation.md), whereas read per
//! metre alpha is a thousand times softer and the two FE layers of the cantilever would slide
//! over the DE layer almost freely. So `penalty_scale` is gamma per millimetre:
//! alpha = penalty_scale * K / (1 mm), and the paper's numbers reproduce the paper.
//!
//! * [`four_point`]: four links per interface face, at its corners (Eq. 17-21);
//! * [`face_point`]: a link to a point of an FE face through the face's bilinear shape functions:
//!   the four-point links of a mesh that does not conform to the lattice, and the surface-centre
//!   variant, one link per interface face at its centre (for comparison; the same K_c per link
//!   as the paper uses the same gamma).

pub mod face_point;
pub mod four_point;

use crate::material::Material;

/// The length gamma is measured against: 1 mm.
pub const PENALTY_REFERENCE_LENGTH: f64 = 1e-3;

/// Link stiffness K_c = gamma K r^2 / (1 mm), N/m, Eq. (17).
pub fn link_stiffness(penalty_scale: f64, de: &Material, fe: &Material, r: f64) -> f64 {
    let k = de.penalty_modulus().min(fe.penalty_modulus());
    penalty_scale * k * r * r / PENALTY_REFERENCE_LENGTH
}
