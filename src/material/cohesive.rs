//! The extrinsic cohesive law of section 2.3, Eq. (3)-(7): the traction a bond carries once it has
//! left the connective state, as a function of its separation and its history.
//!
//! # Separation
//! "Extrinsic": the cohesive surface is inserted when the bond's tensile traction first reaches
//! the strength sigma_c; the separation is measured from that moment. With delta the gap vector
//! between the bond's two attached points (see [`super::bond`]) and delta_0 the gap at onset
//! (stored in DE i's body frame, so it turns with the pair and the law is objective), the
//! cohesive separation is d = delta - R_i delta_0, split along the current bond direction n into
//! the normal separation delta_n = d . n and the tangential separation vector
//! delta_s = d - delta_n n (|delta_s| = u_s of Eq. 5-6).
//!
//! # Law
//! Effective separation, Eq. (7): delta_eff = sqrt(delta_n^2 + (eta delta_s)^2) if the normal
//! traction is tensile (delta_n > 0), eta |delta_s| otherwise. With the history variable
//! delta_max = max over time of delta_eff and the critical separation delta_c = 2 G_f / sigma_c
//! (the area under the triangle of Fig. 2 is G_f), the effective traction is
//!
//!   t_eff = sigma_c (1 - delta_eff / delta_c)                         on loading (delta_eff = delta_max),
//!   t_eff = sigma_c (1 - delta_max / delta_c) delta_eff / delta_max    on unloading and reloading,
//!
//! i.e. linear softening, and linear unloading towards the origin and reloading along the same
//! line (Fig. 2). The forces are Eq. (3)-(4), f_n = A t_eff delta_n / delta_eff and
//! f_s = eta A t_eff |delta_s| / delta_eff. On loading this is Eq. (3)-(4) letter for letter;
//! printed literally, Eq. (3) carries a further factor delta_eff / delta_max on unloading, which
//! would unload along a parabola and not along the line of Fig. 2; we follow the figure.
//!
//! # Tangential directions, Eq. (5)-(6)
//! Eq. (5)-(6) split f_s over the two tangential springs in proportion to the two tangential
//! displacements, f_s1 = f_s u_s2 / u_s and f_s2 = f_s u_s3 / u_s: the tangential force is
//! parallel to the tangential separation. We write it as that vector, f_s delta_s / |delta_s|,
//! which needs no choice of the two tangential axes. The total force vector is therefore
//! f = A t_eff (delta_n n + eta delta_s) / delta_eff, and |f| = A t_eff.
//!
//! # Compression
//! When delta_n <= 0 the normal cohesive force is zero: the crack faces push on each other through
//! the contact of [`super::fragment_contact`], which acts once the centres come closer than in the
//! reference lattice. Only the tangential part (with delta_eff = eta |delta_s|) remains.
//!
//! # Broken
//! Once delta_max reaches delta_c the bond is broken for good: no cohesive force, contact only.

use crate::Vec3;
use serde::{Deserialize, Serialize};

/// Parameters of the cohesive law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CohesiveLaw {
    /// Tensile strength sigma_c, Pa (Table 1: 100 MPa).
    pub strength: f64,
    /// Fracture energy (energy release rate) G_f, N/m (Table 1: 10 N/m).
    pub fracture_energy: f64,
    /// Shear stress factor eta of Eq. (4) and (7), dimensionless (the paper gives no value;
    /// default 1).
    pub shear_factor: f64,
}

/// What the law gives for one separation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CohesiveResponse {
    /// Force vector on the bond (the force pulling i's attached point towards j's), N.
    pub force: Vec3,
    /// Effective separation delta_eff, Eq. (7), m.
    pub effective_separation: f64,
    /// The history variable after this evaluation, m.
    pub max_separation: f64,
    /// `true` once delta_max >= delta_c.
    pub broken: bool,
}

impl CohesiveLaw {
    /// Critical separation delta_c = 2 G_f / sigma_c, m (0.2 um for Table 1's glass).
    pub fn critical_separation(&self) -> f64 {
        2.0 * self.fracture_energy / self.strength
    }

    /// Effective separation of Eq. (7), m.
    #[inline]
    pub fn effective_separation(&self, normal: f64, tangential: f64) -> f64 {
        let s = self.shear_factor * tangential;
        if normal > 0.0 {
            (normal * normal + s * s).sqrt()
        } else {
            s.abs()
        }
    }

    /// Effective traction for the effective separation `eff` and the history `max` (already
    /// updated, max >= eff), Pa.
    #[inline]
    pub fn effective_traction(&self, eff: f64, max: f64) -> f64 {
        let dc = self.critical_separation();
        if max >= dc {
            0.0
        } else if max <= 0.0 {
            self.strength
        } else {
            self.strength * (1.0 - max / dc) * eff / max
        }
    }

    /// Eq. (3)-(7) for the cohesive separation `d` along the bond direction `n` (unit), with the
    /// equivalent area `area` (m^2) and the history `max_separation` (m) before this evaluation.
    #[inline]
    pub fn response(&self, d: &Vec3, n: &Vec3, area: f64, max_separation: f64) -> CohesiveResponse {
        let dn = d.dot(n);
        let ds = d - n * dn;
        let eff = self.effective_separation(dn, ds.norm());
        let max = max_separation.max(eff);
        let broken = max >= self.critical_separation();
        let force = if broken {
            Vec3::zeros()
        } else if eff <= 0.0 {
            // at the instant of onset (no separation yet) the traction is the strength, normal
            n * (self.strength * area)
        } else {
            let t = self.effective_traction(eff, max);
            let normal = if dn > 0.0 { n * dn } else { Vec3::zeros() };
            (normal + ds * self.shear_factor) * (area * t / eff)
        };
        CohesiveResponse { force, effective_separation: eff, max_separation: max, broken }
    }
}
