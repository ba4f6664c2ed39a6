//! One kind of hexahedron: its shape, material and the constants every element of the kind
//! shares (shape-function gradients at the centroid, the incompatible-mode hourglass stiffness
//! and its sparsity, the visco-hyperelastic law if it has one), and the element's forces and
//! stress computed one element at a time (the reference the vectorised box kernel is tested
//! against).

use super::incompatible_modes::{hourglass_stiffness, hourglass_vectors, NODE_SIGNS};
use super::material::svk_energy_and_stress;
use crate::material::visco_hyperelastic::ViscoHyperelastic;
use crate::material::Material;
use crate::{Mat3, Vec3};
use nalgebra::{SMatrix, SVector};

/// Non-zeros (row, column) of a box's 12 x 12 hourglass stiffness, indexed 3 alpha + i for mode
/// alpha in direction i; every other entry vanishes by symmetry (checked when an element kind is
/// built).
pub const HOURGLASS_PATTERN: [(u8, u8); 24] = [
    (0, 0),
    (0, 5),
    (1, 1),
    (1, 8),
    (2, 2),
    (2, 3),
    (2, 7),
    (3, 2),
    (3, 3),
    (3, 7),
    (4, 4),
    (4, 6),
    (5, 0),
    (5, 5),
    (6, 4),
    (6, 6),
    (7, 2),
    (7, 3),
    (7, 7),
    (8, 1),
    (8, 8),
    (9, 9),
    (10, 10),
    (11, 11),
];

/// Everything the kernel needs about one shape and material of element; shared by all elements
/// of that kind.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ElementType {
    /// Edge lengths (x, y, z), m.
    pub size: [f64; 3],
    /// Reference volume V, m^3.
    pub volume: f64,
    /// Material.
    pub material: Material,
    /// Lame lambda, Pa.
    pub lambda: f64,
    /// Shear modulus mu, Pa.
    pub mu: f64,
    /// Shape-function gradients at the centroid, 1/m.
    pub grad: [Vec3; 8],
    /// Hourglass stiffness H (12x12), N/m.
    pub hourglass: SMatrix<f64, 12, 12>,
    /// gamma_alpha,a = h_alpha,a / 8.
    pub gamma: [[f64; 8]; 4],
    /// The non-zeros of `hourglass`, in [`HOURGLASS_PATTERN`] order, N/m.
    pub hourglass_values: [f64; 24],
    /// A finite-strain viscoelastic law in place of St. Venant-Kirchhoff (then `material`'s E
    /// and nu are the law's small-strain tangent, for the hourglass stiffness and the stable
    /// step); such elements are stepped by [`HexForces::visco_forces`], not the box kernel.
    #[serde(default)]
    pub law: Option<Box<ViscoHyperelastic>>,
}

impl ElementType {
    /// An axis-aligned box of edge lengths `size` (m) of `material`.
    pub fn new(size: [f64; 3], material: Material) -> ElementType {
        let lambda = material.lame_lambda();
        let mu = material.shear_modulus();
        let mut grad = [Vec3::zeros(); 8];
        for (a, s) in NODE_SIGNS.iter().enumerate() {
            grad[a] = Vec3::new(s[0] / (4.0 * size[0]), s[1] / (4.0 * size[1]), s[2] / (4.0 * size[2]));
        }
        let h = hourglass_vectors();
        let mut gamma = [[0.0; 8]; 4];
        for alpha in 0..4 {
            for a in 0..8 {
                gamma[alpha][a] = 0.125 * h[alpha][a];
            }
        }
        // a box's hourglass stiffness has 24 non-zeros; the rest is round-off, set to zero so
        // that the scalar and the vectorised kernels compute the same element
        let mut hourglass = hourglass_stiffness(size, lambda, mu);
        let scale = hourglass.amax();
        let mut hourglass_values = [0.0; 24];
        for r in 0..12 {
            for c in 0..12 {
                match HOURGLASS_PATTERN.iter().position(|&(pr, pc)| (pr as usize, pc as usize) == (r, c)) {
                    Some(k) => hourglass_values[k] = hourglass[(r, c)],
                    None => {
                        debug_assert!(hourglass[(r, c)].abs() <= 1e-9 * scale, "H[{r}][{c}] off the box pattern");
                        hourglass[(r, c)] = 0.0;
                    }
                }
            }
        }
        ElementType {
            size,
            volume: size[0] * size[1] * size[2],
            material,
            lambda,
            mu,
            grad,
            hourglass,
            gamma,
            hourglass_values,
            law: None,
        }
    }

    /// Mass lumped to each node, kg.
    pub fn nodal_mass(&self) -> f64 {
        self.material.density * self.volume / 8.0
    }

    /// Deformation gradient at the centroid.
    #[inline(always)]
    pub fn deformation_gradient(&self, x: &[Vec3; 8]) -> Mat3 {
        let mut f = Mat3::zeros();
        for a in 0..8 {
            f += x[a] * self.grad[a].transpose();
        }
        f
    }

    /// Internal forces `f` (overwritten) of the element with nodal positions `x`; returns the
    /// strain energy W if `ENERGY`, else 0.
    #[inline(always)]
    pub fn forces<const ENERGY: bool>(&self, x: &[Vec3; 8], f: &mut [Vec3; 8]) -> f64 {
        let def = self.deformation_gradient(x);
        let (psi, p1) = svk_energy_and_stress(self.lambda, self.mu, &def);
        self.assemble::<ENERGY>(x, &def, &p1, psi, f)
    }

    /// The nodal forces `f` (overwritten) of the element at `x` whose centroid has deformation
    /// gradient `def`, first Piola-Kirchhoff stress `p1` and energy density `psi` (J/m^3), plus
    /// the hourglass forces; the energy V psi + hourglass energy if `ENERGY`, else 0.
    #[inline(always)]
    pub fn assemble<const ENERGY: bool>(
        &self,
        x: &[Vec3; 8],
        def: &Mat3,
        p1: &Mat3,
        psi: f64,
        f: &mut [Vec3; 8],
    ) -> f64 {
        let mut q = [Vec3::zeros(); 4];
        for alpha in 0..4 {
            let g = &self.gamma[alpha];
            let mut acc = Vec3::zeros();
            for a in 0..8 {
                acc += x[a] * g[a];
            }
            q[alpha] = acc;
        }
        let dt = def.transpose();
        let mut p = SVector::<f64, 12>::zeros();
        for alpha in 0..4 {
            let pa = dt * q[alpha];
            p.fixed_rows_mut::<3>(3 * alpha).copy_from(&pa);
        }
        let s = self.hourglass * p;
        let mut m = *p1 * self.volume;
        let mut w = [Vec3::zeros(); 4];
        for alpha in 0..4 {
            let sa: Vec3 = s.fixed_rows::<3>(3 * alpha).into_owned();
            m += q[alpha] * sa.transpose();
            w[alpha] = def * sa;
        }
        for a in 0..8 {
            let mut fa = m * self.grad[a];
            for alpha in 0..4 {
                fa += w[alpha] * self.gamma[alpha][a];
            }
            f[a] = -fa;
        }
        if ENERGY {
            self.volume * psi + 0.5 * p.dot(&s)
        } else {
            0.0
        }
    }

    /// Strain energy of the element, J.
    pub fn energy(&self, x: &[Vec3; 8]) -> f64 {
        let mut f = [Vec3::zeros(); 8];
        self.forces::<true>(x, &mut f)
    }
}
