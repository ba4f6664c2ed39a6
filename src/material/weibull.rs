//! The strength of a glass surface as a Weibull law of its flaws (weakest link), and the draw of
//! one strength per bond or face from it.
//!
//! # Law
//! Glass breaks from its surface flaws, the deepest one under tension first. With the flaws
//! scattered independently over the surface, a surface of area A under a uniform tensile stress
//! sigma fails with the probability of the weakest link,
//!
//!   P_f(sigma; A) = 1 - exp(-(A / A_0) ((sigma - sigma_u) / sigma_0)^m)    for sigma > sigma_u,
//!
//! (0 below sigma_u): scale sigma_0 (the characteristic strength of the reference area A_0, which
//! 63.2% of surfaces of that area fail below), modulus m, threshold sigma_u (0: the
//! two-parameter law). Its quantile is
//!
//!   sigma(u; A) = sigma_u + sigma_0 (A_0 / A)^(1/m) (-ln(1 - u))^(1/m),
//!
//! so a draw is u uniform in (0, 1) put through it, and the size effect is the factor
//! (A_0 / A)^(1/m): a smaller surface is stronger, its median by exactly that factor (above the
//! threshold).
//!
//! # Draw
//! u is a counter-based hash of (seed, stream, key) ([`uniform`]): the same bond or face draws
//! the same strength whatever the order, the thread count or the other bonds, with no state.

use serde::{Deserialize, Serialize};

/// A Weibull law of a surface's strength.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeibullLaw {
    /// Scale sigma_0: the characteristic strength of a surface of `reference_area`, Pa; no
    /// default (see [`WeibullLaw::AIR_SIDE`]).
    pub scale: f64,
    /// Modulus m, dimensionless, > 0: larger is less scatter.
    pub modulus: f64,
    /// Threshold sigma_u, Pa, >= 0 (0: the two-parameter law); default 0.
    #[serde(default)]
    pub threshold: f64,
    /// Reference area A_0 the scale belongs to, m^2.
    pub reference_area: f64,
}

impl WeibullLaw {
    /// Weibull modulus of as-received float glass assumed for both sides: 7, dimensionless.
    /// Krohn et al. 2002 fit a two-parameter law to their ring-on-ring tests, but we have read
    /// their abstract only (the scales below), not the moduli; ring-on-ring fits of as-received
    /// float glass span about 4 to 10 (Veer 2024, Glass Struct. Eng. 9: 77-98, finds one law only
    /// above a critical stress, steeper below). Uncertain: docs/glass-strength.md shows how the
    /// strengths move with it.
    pub const FLOAT_MODULUS: f64 = 7.0;
    /// Reference area of the fits, m^2: 2.54e-4, the area inside the loading ring of the
    /// coaxial double-ring test of EN 1288-5 (R45: loading ring of radius 9 mm), assumed for
    /// Krohn et al.'s ring-on-ring tests, whose rings we have not read (ASTM C1499 rings put it
    /// between about 1.3e-4 and 4.9e-4 m^2: a factor 2 in A_0 moves the strengths by
    /// 2^(1/m) = 10% at m = 7).
    pub const RING_ON_RING_AREA: f64 = std::f64::consts::PI * 9e-3 * 9e-3;

    /// The air side of as-received soda-lime float glass: scale 243 MPa (Krohn, Hellmann,
    /// Shelleman, Pantano & Sakoske, J. Am. Ceram. Soc. 85 (2002) 1777-1782, ring-on-ring,
    /// two-parameter fit), modulus [`WeibullLaw::FLOAT_MODULUS`] and reference area
    /// [`WeibullLaw::RING_ON_RING_AREA`] assumed.
    pub const AIR_SIDE: WeibullLaw = WeibullLaw {
        scale: 243e6,
        modulus: WeibullLaw::FLOAT_MODULUS,
        threshold: 0.0,
        reference_area: WeibullLaw::RING_ON_RING_AREA,
    };

    /// The tin side (the side on the float bath, with the larger flaws of the rollers' contact):
    /// scale 114 MPa (Krohn et al. 2002), modulus and reference area as [`WeibullLaw::AIR_SIDE`].
    pub const TIN_SIDE: WeibullLaw = WeibullLaw { scale: 114e6, ..WeibullLaw::AIR_SIDE };

    /// Probability that a surface of `area` (m^2) fails at or below the uniform stress `sigma`
    /// (Pa): P_f(sigma; A) of the module doc.
    pub fn cdf(&self, sigma: f64, area: f64) -> f64 {
        if sigma <= self.threshold {
            return 0.0;
        }
        let z = (sigma - self.threshold) / self.scale;
        -(-(area / self.reference_area) * z.powf(self.modulus)).exp_m1()
    }

    /// The strength of a surface of `area` (m^2) at the probability `u` in (0, 1), Pa: the
    /// quantile of the module doc.
    pub fn quantile(&self, u: f64, area: f64) -> f64 {
        let inv_m = 1.0 / self.modulus;
        self.threshold + self.scale * (self.reference_area / area).powf(inv_m) * (-(-u).ln_1p()).powf(inv_m)
    }

    /// Median strength of a surface of `area` (m^2), Pa.
    pub fn median(&self, area: f64) -> f64 {
        self.quantile(0.5, area)
    }
}

/// The SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a bijection of u64 whose output bits each depend on every input
/// bit.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A number uniform in (0, 1) (both ends excluded) determined by `seed`, the `stream` (what is
/// drawn: a kind of item and a surface) and the item's `key`: the SplitMix64 finaliser chained
/// over the three words (each step adds the golden-ratio increment of SplitMix64 so that zero
/// words still mix), its top 53 bits as the mantissa of a midpoint of [0, 1).
pub fn uniform(seed: u64, stream: u64, key: u64) -> f64 {
    const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut h = mix(seed.wrapping_add(GOLDEN));
    h = mix(h ^ stream.wrapping_add(GOLDEN));
    h = mix(h ^ key.wrapping_add(GOLDEN));
    ((h >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}
