//! Isotropic linear-elastic materials (Table 1 of the paper) and the derived constants the
//! kernels need.

use serde::{Deserialize, Serialize};

/// An isotropic elastic material.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Density rho, kg/m^3.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio nu, dimensionless, in (-1, 0.5).
    pub poissons_ratio: f64,
}

impl Material {
    /// Glass, Table 1: rho = 2500 kg/m^3, E = 74.09 GPa, nu = 0.2.
    pub const GLASS: Material = Material { density: 2500.0, youngs_modulus: 74.09e9, poissons_ratio: 0.2 };
    /// PVB interlayer, section 4.3 as printed: rho = 100 kg/m^3, E = 50 MPa, nu = 0.48.
    pub const PVB: Material = Material { density: 100.0, youngs_modulus: 50.0e6, poissons_ratio: 0.48 };
    /// Support blocks, Table 1: rho = 2400 kg/m^3, E = 5 GPa, nu = 0.4.
    pub const SUPPORT: Material = Material { density: 2400.0, youngs_modulus: 5.0e9, poissons_ratio: 0.4 };
    /// Impactor, Table 1 (the impactor is rigid; E enters only the contact stiffness bound):
    /// E = 210 GPa, nu = 0.269.
    pub const IMPACTOR: Material = Material { density: 7850.0, youngs_modulus: 210.0e9, poissons_ratio: 0.269 };

    /// Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)), Pa.
    pub fn lame_lambda(&self) -> f64 {
        let (e, nu) = (self.youngs_modulus, self.poissons_ratio);
        e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// Shear modulus mu = E / (2 (1 + nu)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))
    }

    /// K = E / (1 - 2 nu), the modulus the penalty stiffness of Eq. (17) is scaled with, Pa.
    pub fn penalty_modulus(&self) -> f64 {
        self.youngs_modulus / (1.0 - 2.0 * self.poissons_ratio)
    }

    /// Dilatational wave speed C_f = sqrt(E (1 - nu) / (rho (1 + nu)(1 - 2 nu))) of Eq. (25), m/s.
    pub fn wave_speed(&self) -> f64 {
        let (e, nu) = (self.youngs_modulus, self.poissons_ratio);
        (e * (1.0 - nu) / (self.density * (1.0 + nu) * (1.0 - 2.0 * nu))).sqrt()
    }
}
