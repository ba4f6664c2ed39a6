//! The stable time step of the central-difference scheme, Eq. (22)-(25):
//!
//!   dt_cr <= min(dt_dcr, dt_ccr, dt_fcr)                       (22)
//!   dt_dcr = sqrt(m_d / k_n)                                   (23)  DE lattice
//!   dt_ccr = min sqrt(2 m_n m_d / (n_i k_c (m_n + m_d)))        (24)  DE/FE links
//!   dt_fcr = L_min / C_f                                        (25)  hexahedra
//!
//! plus the same form as (23) for every contact penalty (point mass against its spring). In (23)
//! k_n is the stiffest normal spring of the DE; in (24) n_i is the number of links at node i
//! (the paper says the number of FEs containing it; the links are what the node's penalty
//! stiffness adds up over).
//!
//! The step used is `time_step_safety` (default 0.5) times this minimum. Eq. (23)-(25) are
//! single-element estimates, not bounds for the assembled lattice: the highest mode of the
//! 27-sphere lattice (neighbours moving in opposition, spheres spinning) and the dilatational
//! checkerboard of one-point hexahedra lie above them. [`max_frequency`] measures the highest
//! frequency of the assembled model by power iteration; `tests/stability.rs` checks for every
//! preset and variant that the default step stays below 0.9 of the true limit 2 / omega_max.

use super::Model;
use crate::Vec3;

/// The terms of Eq. (22), s.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StableStep {
    /// Eq. (25), hexahedra.
    pub fe: f64,
    /// Eq. (23), DE lattice.
    pub de: f64,
    /// Eq. (24), DE/FE links.
    pub coupling: f64,
    /// Contact penalties.
    pub contact: f64,
}

impl StableStep {
    /// Eq. (22): the smallest term, s.
    pub fn min(&self) -> f64 {
        self.fe.min(self.de).min(self.coupling).min(self.contact)
    }

    /// The stiffest penalty scale gamma (1/mm) whose links do not shorten the step, for a model
    /// built with `gamma`: K_c is linear in gamma, so Eq. (24) scales as gamma^(-1/2) and equals
    /// the smallest other term at gamma (dt_ccr / min(dt_dcr, dt_fcr, contact))^2. Below it the
    /// coupling costs no steps; above it every doubling of gamma costs sqrt(2) in steps. `gamma`
    /// itself if there are no links.
    pub fn step_neutral_penalty_scale(&self, gamma: f64) -> f64 {
        let other = self.fe.min(self.de).min(self.contact);
        if self.coupling.is_finite() && other.is_finite() {
            gamma * (self.coupling / other).powi(2)
        } else {
            gamma
        }
    }
}

/// Evaluates Eq. (23)-(25) and the contact terms for a model.
pub fn stable_step(m: &Model) -> StableStep {
    let mut s = StableStep { fe: f64::INFINITY, de: f64::INFINITY, coupling: f64::INFINITY, contact: f64::INFINITY };
    for t in &m.hexes.types {
        let l_min = t.size.iter().copied().fold(f64::INFINITY, f64::min);
        s.fe = s.fe.min(l_min / t.material.wave_speed());
    }
    for b in 0..m.bonds.len() {
        let (i, j) = (m.bonds.i[b] as usize, m.bonds.j[b] as usize);
        let md = m.de_mass[i].min(m.de_mass[j]);
        let k = m.bonds.normal[b].max(m.bonds.shear[b]);
        s.de = s.de.min((md / k).sqrt());
    }
    let mut links_at_node = vec![0u32; m.node_x.len()];
    for &n in &m.four_point.node {
        links_at_node[n as usize] += 1;
    }
    for nodes in &m.surface_center.nodes {
        for &n in nodes {
            links_at_node[n as usize] += 1;
        }
    }
    let eq24 = |mn: f64, md: f64, ni: u32, kc: f64| (2.0 * mn * md / (ni as f64 * kc * (mn + md))).sqrt();
    for l in 0..m.four_point.len() {
        let n = m.four_point.node[l] as usize;
        let d = m.four_point.de[l] as usize;
        s.coupling = s.coupling.min(eq24(m.node_mass[n], m.de_mass[d], links_at_node[n], m.four_point.stiffness[l]));
    }
    for l in 0..m.surface_center.len() {
        let d = m.surface_center.de[l] as usize;
        for &n in &m.surface_center.nodes[l] {
            let n = n as usize;
            // a quarter of the link acts on each node
            s.coupling = s.coupling.min(eq24(
                m.node_mass[n],
                m.de_mass[d],
                links_at_node[n],
                0.25 * m.surface_center.stiffness[l],
            ));
        }
    }
    if let Some(imp) = &m.impactor {
        for (&n, &k) in imp.nodes.iter().zip(&imp.node_stiffness) {
            s.contact = s.contact.min((m.node_mass[n as usize] / k).sqrt());
        }
        for (&d, &k) in imp.des.iter().zip(&imp.de_stiffness) {
            s.contact = s.contact.min((m.de_mass[d as usize] / k).sqrt());
        }
    }
    // support pairs: a node or a DE may carry several (a DE up to four quarter pairs, a support
    // node at a DE zone's edge a node pair and DE pairs), whose springs add up
    let sup = &m.supports;
    let mut k_node = vec![0.0; m.node_x.len()];
    let mut k_de = vec![0.0; m.de_x.len()];
    for p in 0..sup.lower.len() {
        k_node[sup.lower[p] as usize] += sup.stiffness[p];
        k_node[sup.upper[p] as usize] += sup.stiffness[p];
    }
    for p in 0..sup.de.len() {
        k_node[sup.de_node[p] as usize] += sup.de_stiffness[p];
        k_de[sup.de[p] as usize] += sup.de_stiffness[p];
    }
    for (mass, k) in m.node_mass.iter().zip(&k_node).chain(m.de_mass.iter().zip(&k_de)) {
        if *k > 0.0 {
            s.contact = s.contact.min((mass / k).sqrt());
        }
    }
    s
}

/// Highest natural frequency omega_max (rad/s) of the model linearised about its current
/// configuration, with every contact held closed, by `iterations` power iterations on
/// M^-1 K (translations and DE rotations; fixed dofs excluded). The estimate (a Rayleigh
/// quotient) approaches omega_max from below.
pub fn max_frequency(model: &Model, iterations: usize) -> f64 {
    let mut m = model.clone();
    let bias = 1e-3 * m.scene.cell_size();
    if let Some(imp) = &mut m.impactor {
        imp.gap_bias = bias;
    }
    m.supports.gap_bias = bias;
    m.patch = None;
    let (x0, d0, q0) = (m.node_x.clone(), m.de_x.clone(), m.de_q.clone());
    m.compute_forces::<false>();
    let (f0, g0, t0) = (m.node_f.clone(), m.de_f.clone(), m.de_m.clone());
    let (nn, nd) = (x0.len(), d0.len());
    // deterministic pseudo-random start
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut zn: Vec<Vec3> = (0..nn)
        .map(|n| Vec3::new(rnd(), rnd(), rnd()).component_mul(&m.node_inv_mass[n].map(|v| (v > 0.0) as u8 as f64)))
        .collect();
    let mut zd: Vec<Vec3> =
        (0..nd).map(|d| Vec3::new(rnd(), rnd(), rnd()) * (m.de_inv_mass[d] > 0.0) as u8 as f64).collect();
    let mut zr: Vec<Vec3> = (0..nd)
        .map(|d| Vec3::new(rnd(), rnd(), rnd()) * (m.de_inv_inertia[d] > 0.0) as u8 as f64 / m.scene.de_radius)
        .collect();
    let mut lambda = 0.0;
    for _ in 0..iterations {
        // M-normalise
        let mut norm = 0.0;
        for n in 0..nn {
            norm += m.node_mass[n] * zn[n].norm_squared();
        }
        for d in 0..nd {
            norm += m.de_mass[d] * zd[d].norm_squared() + m.de_inertia[d] * zr[d].norm_squared();
        }
        let s = 1.0 / norm.sqrt();
        zn.iter_mut().chain(zd.iter_mut()).chain(zr.iter_mut()).for_each(|z| *z *= s);
        // K z by a finite difference of the forces
        let eps = 1e-9 * m.scene.cell_size()
            / zn.iter().chain(zd.iter()).map(|z| z.amax()).fold(1e-300, f64::max).max(1e-300);
        for n in 0..nn {
            m.node_x[n] = x0[n] + zn[n] * eps;
        }
        for d in 0..nd {
            m.de_x[d] = d0[d] + zd[d] * eps;
            m.de_rot[d] = crate::de::rotation::advance(&mut q0[d].clone(), &zr[d], eps);
        }
        m.compute_forces::<false>();
        let mut rq = 0.0;
        for n in 0..nn {
            let kz = -(m.node_f[n] - f0[n]) / eps;
            rq += zn[n].dot(&kz);
            zn[n] = kz.component_mul(&m.node_inv_mass[n]);
        }
        for d in 0..nd {
            let kz = -(m.de_f[d] - g0[d]) / eps;
            let kr = -(m.de_m[d] - t0[d]) / eps;
            rq += zd[d].dot(&kz) + zr[d].dot(&kr);
            zd[d] = kz * m.de_inv_mass[d];
            zr[d] = kr * m.de_inv_inertia[d];
        }
        lambda = rq;
    }
    lambda.max(0.0).sqrt()
}
