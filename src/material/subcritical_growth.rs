//! Subcritical growth of a surface flaw (stress corrosion): why glass is stronger the faster it
//! is loaded, in the structure of Brokmann, Alter & Kolling 2023 (a strength drawn per element
//! becomes an initial crack, which grows until the stress intensity reaches the toughness).
//!
//! # The flaw
//! A surface crack of depth a under the tensile stress sigma normal to it has the stress
//! intensity K_I = Y sigma sqrt(pi a) (Y the geometry factor), and runs when K_I reaches the
//! toughness K_IC: its strength is s = K_IC / (Y sqrt(pi a)). Below K_IC it grows at
//!
//!   da/dt = v0 (K_I / K_IC)^n        while K_I >= K_th,
//!
//! (no growth below the threshold K_th). Written for the strength, with K_I / K_IC = sigma / s,
//!
//!   d(s^(n-2)) / dt = -sigma^n / B,   B = 2 K_IC^2 / ((n - 2) v0 pi Y^2)   (Pa^2 s),
//!
//! so over a step dt at constant sigma the strength falls exactly to
//! s' = s (1 - (sigma / s)^n s^2 dt / B)^(1 / (n - 2)) ([`GrowthStep::factor`]); the flaw fails
//! when sigma reaches s. Only B, n and K_th / K_IC enter: Y and v0 only through B.
//!
//! # Constant stress rate
//! Under sigma = rate t the flaw grows from the time the stress reaches K_th / K_IC of its
//! strength s_I (its inert strength: its strength without growth), and integrating the rate law
//! gives the failure stress sigma_f as the root of
//!
//!   sigma_f^(n-2) = s_I^(n-2) - (sigma_f^(n+1) - (rho s_I)^(n+1)) / ((n + 1) B rate),   rho = K_th / K_IC
//!
//! ([`SubcriticalGrowth::strength_at_rate`]; far from s_I, sigma_f ~ rate^(1/(n+1)): ten times
//! the rate, 15% more strength at n = 16). A Weibull law measured at a test's stress rate gives
//! strengths at that rate; [`SubcriticalGrowth::inert_strength`] turns one into the flaw's s_I.

use serde::{Deserialize, Serialize};

/// The constants of subcritical crack growth in soda-lime glass. Defaults: the handbook's
/// ([`SubcriticalGrowth::HANDBOOK`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SubcriticalGrowth {
    /// Crack velocity exponent n, dimensionless, > 2; default 16.
    pub exponent: f64,
    /// Crack velocity v0 at K_I = K_IC, m/s; default 6e-3.
    pub velocity: f64,
    /// Fracture toughness K_IC, Pa m^0.5; default 0.75e6.
    pub toughness: f64,
    /// Threshold K_th below which a flaw does not grow, Pa m^0.5, in [0, K_IC); default 0.25e6.
    pub threshold: f64,
    /// Geometry factor Y of the flaw, dimensionless; default 1.12.
    pub geometry_factor: f64,
}

impl SubcriticalGrowth {
    /// Soda-lime glass in ambient air: n = 16 and v0 = 6 mm/s (Haldimann, Luible & Overend,
    /// Structural Use of Glass, IABSE 2008, as quoted in shared/reference/glass-strength.md: n
    /// about 16, v0 0.01-6 mm/s, the top taken; not re-read here; Krohn et al. 2002 measured
    /// n = 21.7 (air side) and 21.6 (tin side) by dynamic fatigue of the glass whose Weibull
    /// scales we use), K_IC = 0.75 MPa m^0.5 (same handbook), K_th = 0.25 MPa m^0.5 (the
    /// stress-corrosion limit, Wiederhorn & Bolz, J. Am. Ceram. Soc. 53 (1970) 543-548, the
    /// value Overend & Zammit 2012 take; not re-read), Y = 1.12 (a long straight-fronted surface
    /// crack, the handbook's choice; a semicircular one is about 0.72, which changes B by 2.4).
    pub const HANDBOOK: SubcriticalGrowth = SubcriticalGrowth {
        exponent: 16.0,
        velocity: 6e-3,
        toughness: 0.75e6,
        threshold: 0.25e6,
        geometry_factor: 1.12,
    };

    /// B = 2 K_IC^2 / ((n - 2) v0 pi Y^2), Pa^2 s (module doc).
    pub fn b(&self) -> f64 {
        let y = self.geometry_factor;
        2.0 * self.toughness * self.toughness / ((self.exponent - 2.0) * self.velocity * std::f64::consts::PI * y * y)
    }

    /// K_th / K_IC: the fraction of its strength below which a flaw does not grow.
    pub fn threshold_ratio(&self) -> f64 {
        self.threshold / self.toughness
    }

    /// Depth of the flaw of strength `strength` (Pa), m: a = (K_IC / (Y s))^2 / pi.
    pub fn crack_depth(&self, strength: f64) -> f64 {
        let q = self.toughness / (self.geometry_factor * strength);
        q * q / std::f64::consts::PI
    }

    /// The growth over a step of `dt` (s).
    pub fn step(&self, dt: f64) -> GrowthStep {
        GrowthStep {
            threshold_ratio: self.threshold_ratio(),
            exponent: self.exponent,
            inv_exponent: 1.0 / (self.exponent - 2.0),
            dt_over_b: dt / self.b(),
        }
    }

    /// The stress at which a flaw of inert strength `inert` (Pa) fails under the constant stress
    /// rate `rate` (Pa/s), Pa: the root of the module doc's equation.
    pub fn strength_at_rate(&self, inert: f64, rate: f64) -> f64 {
        // x = sigma_f / s_I in (rho, 1]: x^(n-2) - 1 + c (x^(n+1) - rho^(n+1)) = 0, increasing
        let (n, rho) = (self.exponent, self.threshold_ratio());
        let c = inert.powi(3) / ((n + 1.0) * self.b() * rate);
        let f = |x: f64| x.powf(n - 2.0) - 1.0 + c * (x.powf(n + 1.0) - rho.powf(n + 1.0));
        inert * bisect(f, rho, 1.0)
    }

    /// The inert strength of a flaw that fails at `strength` (Pa) under the constant stress rate
    /// `rate` (Pa/s), Pa: [`SubcriticalGrowth::strength_at_rate`] inverted.
    pub fn inert_strength(&self, strength: f64, rate: f64) -> f64 {
        // x = s_I / sigma_f in [1, 1 / rho): x^(n-2) - 1 - c (1 - (rho x)^(n+1)) = 0, increasing
        let (n, rho) = (self.exponent, self.threshold_ratio());
        let c = strength.powi(3) / ((n + 1.0) * self.b() * rate);
        let f = |x: f64| x.powf(n - 2.0) - 1.0 - c * (1.0 - (rho * x).powf(n + 1.0));
        let hi = if rho > 0.0 { 1.0 / rho } else { (1.0 + c).powf(1.0 / (n - 2.0)) * 2.0 };
        strength * bisect(f, 1.0, hi)
    }
}

impl Default for SubcriticalGrowth {
    fn default() -> SubcriticalGrowth {
        SubcriticalGrowth::HANDBOOK
    }
}

/// The root of the increasing `f` in [lo, hi] (f(lo) <= 0 <= f(hi)) to round-off, by bisection.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// One step of growth: the constants of [`GrowthStep::factor`] for a step of dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrowthStep {
    /// K_th / K_IC.
    pub threshold_ratio: f64,
    /// n.
    pub exponent: f64,
    /// 1 / (n - 2).
    pub inv_exponent: f64,
    /// dt / B, 1 / Pa^2.
    pub dt_over_b: f64,
}

impl GrowthStep {
    /// What a flaw of strength `strength` (Pa) under the stress `ratio` times its strength
    /// (ratio < 1, at or above the threshold) keeps of it after the step, in [0, 1): exactly
    /// (1 - ratio^n s^2 dt / B)^(1 / (n - 2)) (the module doc), 0 once it has failed.
    #[inline]
    pub fn factor(&self, ratio: f64, strength: f64) -> f64 {
        let x = ratio.powf(self.exponent) * strength * strength * self.dt_over_b;
        if x >= 1.0 {
            0.0
        } else {
            (self.inv_exponent * (-x).ln_1p()).exp()
        }
    }

    /// The strength (Pa) of a flaw of strength `strength` after the step under the normal stress
    /// `stress` (Pa): unchanged below the threshold, and `stress` if it has grown through it (it
    /// fails at the stress reached).
    #[inline]
    pub fn grown(&self, strength: f64, stress: f64) -> f64 {
        if stress >= self.threshold_ratio * strength && stress > 0.0 && stress < strength {
            (strength * self.factor(stress / strength, strength)).max(stress)
        } else {
            strength
        }
    }
}
