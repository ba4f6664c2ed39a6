//! Closed forms of plate theory for square plates (shared by `tests/suite/plate.rs` and
//! `examples/plate_grading.rs`): Kirchhoff's (thin plates), which the validation bounds
//! refer to, and Mindlin's (transverse shear and rotary inertia, shear factor 5/6), which the
//! 3D solid tends to as the mesh is refined and which the grading study measures errors against.
#![allow(dead_code)]

use std::f64::consts::PI;

/// Flexural rigidity D = E t^3 / 12 (1 - nu^2), N m.
pub fn rigidity(e: f64, nu: f64, t: f64) -> f64 {
    e * t * t * t / (12.0 * (1.0 - nu * nu))
}

/// Navier's solution for the centre deflection of a simply supported a x a plate under a force
/// P spread uniformly over a central c x c square (Timoshenko & Woinowsky-Krieger, Theory of
/// Plates and Shells, 2nd ed., section 30), m: w = sum over odd m, n of q_mn sin(m pi / 2)
/// sin(n pi / 2) / (pi^4 D (m^2 + n^2)^2 / a^4), with q_mn = 16 P / (pi^2 m n c^2) sin(m pi / 2)
/// sin(n pi / 2) sin(m pi c / 2a) sin(n pi c / 2a). Summed to m, n < 800 (the terms fall as
/// (m n)^-1 (m^2 + n^2)^-2).
pub fn navier_centre_deflection(p: f64, a: f64, c: f64, d: f64) -> f64 {
    centre_deflection_series(p, a, c, d, 0.0)
}

/// The centre deflection of [`navier_centre_deflection`] in Mindlin's theory, m: each term of the
/// series gains the shear deflection q_mn / (kappa G t k^2), k^2 = (m^2 + n^2) pi^2 / a^2,
/// kappa = 5/6 (Reissner's), G the shear modulus.
pub fn mindlin_centre_deflection(p: f64, a: f64, c: f64, d: f64, g: f64, t: f64) -> f64 {
    centre_deflection_series(p, a, c, d, 1.0 / (5.0 / 6.0 * g * t))
}

/// The Navier series of the centre deflection with a transverse shear compliance
/// `shear` = 1 / (kappa G t) (0: Kirchhoff), m.
fn centre_deflection_series(p: f64, a: f64, c: f64, d: f64, shear: f64) -> f64 {
    let mut w = 0.0;
    for m in (1..800).step_by(2) {
        for n in (1..800).step_by(2) {
            let (m, n) = (m as f64, n as f64);
            let s = (m * PI / 2.0).sin() * (n * PI / 2.0).sin();
            let q = 16.0 * p / (PI * PI * m * n * c * c)
                * s
                * (m * PI * c / (2.0 * a)).sin()
                * (n * PI * c / (2.0 * a)).sin();
            let k2 = (m * m + n * n) * PI * PI / (a * a);
            w += q * s * (1.0 / (d * k2 * k2) + shear / k2);
        }
    }
    w
}

/// The first natural frequency of a simply supported square plate in Mindlin's theory, rad/s:
/// the lower root omega^2 of det [[kappa G t k^2 - rho t omega^2, kappa G t k], [kappa G t k,
/// D k^2 + kappa G t - rho t^3 omega^2 / 12]] = 0, k^2 = 2 pi^2 / a^2 (Mindlin, J. Appl. Mech.
/// 18 (1951) 31-38; the simply supported plate's modes are sin(pi x / a) sin(pi z / a)).
pub fn mindlin_first_frequency(a: f64, d: f64, g: f64, density: f64, t: f64) -> f64 {
    let kappa = 5.0 / 6.0;
    let k2 = 2.0 * PI * PI / (a * a);
    let s = kappa * g * t;
    // (s k2 - rho t w2)(D k2 + s - rho t^3 w2 / 12) - s^2 k2 = 0: A w2^2 + B w2 + C = 0
    let (m1, m2) = (density * t, density * t * t * t / 12.0);
    let qa = m1 * m2;
    let qb = -(s * k2 * m2 + m1 * (d * k2 + s));
    let qc = s * k2 * (d * k2 + s) - s * s * k2;
    let w2 = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    w2.sqrt()
}

/// Timoshenko's coefficient alpha of the centre deflection w = alpha P a^2 / D of a simply
/// supported square plate under a central point load (Theory of Plates and Shells, Table 23,
/// b/a = 1).
pub const POINT_LOAD_ALPHA: f64 = 0.01160;

/// lambda^2 of the first mode, omega_1 = lambda^2 / a^2 sqrt(D / rho t), of the simply supported
/// square plate: 2 pi^2 exactly.
pub const SIMPLY_SUPPORTED_LAMBDA2: f64 = 2.0 * PI * PI;

/// lambda^2 of the first mode of the clamped square plate: 35.992 (Leissa, The free vibration of
/// rectangular plates, J. Sound Vib. 31 (1973) 257-293, C-C-C-C at a/b = 1).
pub const CLAMPED_LAMBDA2: f64 = 35.992;

/// omega_1 = lambda^2 / a^2 sqrt(D / (rho t)) of a square plate, rad/s.
pub fn first_frequency(lambda2: f64, a: f64, d: f64, density: f64, t: f64) -> f64 {
    lambda2 / (a * a) * (d / (density * t)).sqrt()
}
