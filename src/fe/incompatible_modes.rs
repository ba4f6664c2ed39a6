//! The hourglass stiffness of a rectangular hexahedron, from the incompatible-mode element.
//!
//! For a parallelepiped the trilinear displacement space splits, orthogonally with respect to
//! the element stiffness, into rigid and constant-strain modes (what one-point quadrature sees)
//! and the four hourglass modes h1 = xi eta, h2 = eta zeta, h3 = zeta xi, h4 = xi eta zeta per
//! direction. One-point quadrature gives those 12 modes no stiffness; full quadrature gives them
//! too much (parasitic shear: shear locking in bending; parasitic dilatation: volumetric
//! locking as nu -> 0.5). Wilson's incompatible modes (1 - xi^2, 1 - eta^2, 1 - zeta^2 per
//! component, condensed out; Taylor's patch-test form, which for a parallelepiped is Wilson's)
//! relax exactly those parasitic strains: the element reproduces pure bending exactly and stays
//! locking-free for nu -> 0.5. We compute the condensed 24x24 stiffness once per element shape
//! and material (2x2x2 Gauss is exact for these polynomials), and keep its 12x12 hourglass block
//! H. The element kernel then costs one point plus a 12x12 product and is exactly the
//! incompatible-mode element for small strains.

use nalgebra::{DMatrix, SMatrix};

/// Natural coordinates of the 8 nodes (the usual hexahedron ordering).
pub const NODE_SIGNS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Nodal values of the hourglass base vectors h1 = xi eta, h2 = eta zeta, h3 = zeta xi,
/// h4 = xi eta zeta.
pub fn hourglass_vectors() -> [[f64; 8]; 4] {
    let mut h = [[0.0; 8]; 4];
    for (a, s) in NODE_SIGNS.iter().enumerate() {
        h[0][a] = s[0] * s[1];
        h[1][a] = s[1] * s[2];
        h[2][a] = s[2] * s[0];
        h[3][a] = s[0] * s[1] * s[2];
    }
    h
}

/// Isotropic elasticity in Voigt form (xx, yy, zz, xy, yz, zx; engineering shears).
fn elasticity(lambda: f64, mu: f64) -> SMatrix<f64, 6, 6> {
    let mut c = SMatrix::<f64, 6, 6>::zeros();
    for i in 0..3 {
        for j in 0..3 {
            c[(i, j)] = lambda;
        }
        c[(i, i)] += 2.0 * mu;
        c[(i + 3, i + 3)] = mu;
    }
    c
}

/// Strain-displacement rows for a displacement gradient column `g` of component `comp`.
fn put_gradient(b: &mut DMatrix<f64>, col: usize, comp: usize, g: [f64; 3]) {
    // eps_xx = u_x,x ; eps_yy = u_y,y ; eps_zz = u_z,z ; g_xy = u_x,y + u_y,x ; g_yz ; g_zx
    match comp {
        0 => {
            b[(0, col)] = g[0];
            b[(3, col)] = g[1];
            b[(5, col)] = g[2];
        }
        1 => {
            b[(1, col)] = g[1];
            b[(3, col)] = g[0];
            b[(4, col)] = g[2];
        }
        _ => {
            b[(2, col)] = g[2];
            b[(4, col)] = g[1];
            b[(5, col)] = g[0];
        }
    }
}

/// Condensed 24x24 stiffness of the incompatible-mode hexahedron with edge lengths `size`
/// (x, y, z), dofs ordered node-major (u0x, u0y, u0z, u1x, ...).
pub fn incompatible_mode_stiffness(size: [f64; 3], lambda: f64, mu: f64) -> DMatrix<f64> {
    let half = [0.5 * size[0], 0.5 * size[1], 0.5 * size[2]];
    let c = elasticity(lambda, mu);
    let c = DMatrix::from_iterator(6, 6, c.iter().copied());
    let gp = 1.0 / 3f64.sqrt();
    let det_j = half[0] * half[1] * half[2];
    let mut kuu = DMatrix::<f64>::zeros(24, 24);
    let mut kua = DMatrix::<f64>::zeros(24, 9);
    let mut kaa = DMatrix::<f64>::zeros(9, 9);
    for &gx in &[-gp, gp] {
        for &gy in &[-gp, gp] {
            for &gz in &[-gp, gp] {
                let xi = [gx, gy, gz];
                let mut b = DMatrix::<f64>::zeros(6, 24);
                for (a, s) in NODE_SIGNS.iter().enumerate() {
                    let dn = [
                        0.125 * s[0] * (1.0 + s[1] * xi[1]) * (1.0 + s[2] * xi[2]) / half[0],
                        0.125 * s[1] * (1.0 + s[0] * xi[0]) * (1.0 + s[2] * xi[2]) / half[1],
                        0.125 * s[2] * (1.0 + s[0] * xi[0]) * (1.0 + s[1] * xi[1]) / half[2],
                    ];
                    for comp in 0..3 {
                        put_gradient(&mut b, 3 * a + comp, comp, dn);
                    }
                }
                let mut g = DMatrix::<f64>::zeros(6, 9);
                for m in 0..3 {
                    // mode P_m = 1 - xi_m^2, gradient along axis m only
                    let mut dp = [0.0; 3];
                    dp[m] = -2.0 * xi[m] / half[m];
                    for comp in 0..3 {
                        put_gradient(&mut g, 3 * m + comp, comp, dp);
                    }
                }
                let w = det_j; // Gauss weights are 1
                kuu += b.transpose() * &c * &b * w;
                kua += b.transpose() * &c * &g * w;
                kaa += g.transpose() * &c * &g * w;
            }
        }
    }
    let kaa_inv = kaa.try_inverse().expect("incompatible-mode block is positive definite");
    kuu - &kua * kaa_inv * kua.transpose()
}

/// The 12x12 hourglass stiffness H, indexed (3 alpha + i, 3 beta + j) for mode alpha in direction
/// i: W_hg = 1/2 sum q_(alpha i) H q_(beta j), where q_alpha = sum_a h_alpha,a x_a / 8 is the
/// amplitude of mode alpha.
pub fn hourglass_stiffness(size: [f64; 3], lambda: f64, mu: f64) -> SMatrix<f64, 12, 12> {
    let k = incompatible_mode_stiffness(size, lambda, mu);
    let h = hourglass_vectors();
    // Displacement u_a = h_alpha,a e_i has amplitude q_alpha = e_i (since |h|^2 = 8).
    let mut u = DMatrix::<f64>::zeros(24, 12);
    for alpha in 0..4 {
        for i in 0..3 {
            for a in 0..8 {
                u[(3 * a + i, 3 * alpha + i)] = h[alpha][a];
            }
        }
    }
    let hk = u.transpose() * k * u;
    let mut out = SMatrix::<f64, 12, 12>::zeros();
    for r in 0..12 {
        for c in 0..12 {
            out[(r, c)] = 0.5 * (hk[(r, c)] + hk[(c, r)]);
        }
    }
    out
}
