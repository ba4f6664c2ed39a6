//! Spring constants of the twenty-seven-sphere model, Eq. (2):
//!
//!   k_n1 = E (1 - nu) V / (12 r^2 (1 + nu)(1 - 2 nu)),
//!   k_n2 = E (1 + 2 nu) V / (12 r^2 (1 + nu)(1 - 2 nu)),
//!   k_s1 = k_s2 = E (1 - 4 nu) V / (12 r^2 (1 + nu)(1 - 2 nu)),  k_n3 = k_s3 = 0,  V = 8 r^3,
//!
//! for the 6 face neighbours (kind 1, distance 2r) and the 12 edge neighbours (kind 2, distance
//! 2 sqrt(2) r); the 8 corner neighbours (kind 3) carry nothing.
//!
//! # How the kind-2 constants enter
//! Eq. (2) comes from equating the strain energy of one cell with its springs' energy, a kind-1
//! spring being shared by the two cells of its face and a kind-2 spring by the four cells around
//! the edge it crosses. Two kind-2 springs cross every interior edge, so in a network in which
//! each spring acts on the two spheres it joins, each carries half of Eq. (2)'s kind-2
//! constant; in general the edge's constant is split among the diagonals that exist through it.
//! Only then does the lattice reproduce the isotropic continuum: C11 = lambda + 2 mu,
//! C12 = lambda, C44 = mu exactly (see `tests/suite/de_lattice.rs`). With the full constant on every
//! kind-2 spring the lattice would be 5/3 too stiff at nu = 0 and anisotropic otherwise.

use crate::material::Material;

/// Normal and tangential stiffness of one spring, N/m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringConstants {
    /// Normal spring k_n.
    pub normal: f64,
    /// Each of the two tangential springs, k_s.
    pub shear: f64,
}

/// Eq. (2) for kind 1 (face neighbours).
pub fn kind1(material: &Material, r: f64) -> SpringConstants {
    let c = prefactor(material, r);
    let nu = material.poissons_ratio;
    SpringConstants { normal: c * (1.0 - nu), shear: c * (1.0 - 4.0 * nu) }
}

/// Eq. (2) for kind 2 (edge neighbours), before the share among the diagonals of an edge.
pub fn kind2(material: &Material, r: f64) -> SpringConstants {
    let c = prefactor(material, r);
    let nu = material.poissons_ratio;
    SpringConstants { normal: c * (1.0 + 2.0 * nu), shear: c * (1.0 - 4.0 * nu) }
}

/// What a kind-1 bond adds for `missing` edges of its face that no diagonal crosses.
///
/// In the interior each lattice edge is crossed by two kind-2 springs, whose energy the four
/// faces around the edge share; at a free surface or a DE/FE interface the edges of the outer
/// faces are crossed by none, so the cells there are softer (at r = 1 mm a 6-cell-thick DE
/// cantilever was 20% too flexible). For strains in the plane of the surface (the stretching
/// and in-plane shear that carry bending) the missing share of one edge is exactly that of a
/// kind-1 spring of normal stiffness (k_n2 + k_s2) / 4 and tangential stiffness k_s2 / 2 (k
/// of Eq. (2), unshared); the face bond takes it over. Out-of-plane strains (which the traction-
/// free surface leaves unloaded) are compensated only in part.
pub fn surface_compensation(kind2: &SpringConstants, missing: u32) -> SpringConstants {
    let m = missing as f64;
    SpringConstants { normal: m * 0.25 * (kind2.normal + kind2.shear), shear: m * 0.5 * kind2.shear }
}

/// E V / (12 r^2 (1 + nu)(1 - 2 nu)) with V = 8 r^3.
fn prefactor(material: &Material, r: f64) -> f64 {
    let (e, nu) = (material.youngs_modulus, material.poissons_ratio);
    e * 8.0 * r * r * r / (12.0 * r * r * (1.0 + nu) * (1.0 - 2.0 * nu))
}

/// Mass of one DE, kg: the cube of side 2r it fills.
pub fn de_mass(material: &Material, r: f64) -> f64 {
    material.density * 8.0 * r * r * r
}

/// Rotary inertia of one DE, kg m^2: the sphere's, 2/5 m r^2.
pub fn de_inertia(material: &Material, r: f64) -> f64 {
    0.4 * de_mass(material, r) * r * r
}
