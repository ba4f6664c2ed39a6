//! What a fracture run did, ply by ply, in the terms of the paper's section 4.2-4.3: when and
//! where damage began, where the main crack is and when it ran through the ply.
//!
//! * Damage: a DE is damaged once one of its bonds has left the connective state (the red DEs of
//!   Figs. 18-22).
//! * Onset: the first bond of the ply to become cohesive (time, reference midpoint).
//! * Main crack: the lattice column (x cell) holding the most broken bonds at the end of the run;
//!   its band is that column and `BAND` columns on either side.
//! * Through: the first time at which every cell layer of the ply has a damaged DE in the band, i.e.
//!   damage spans the ply's thickness at the main crack ("the fracture reaches the opposite side").

use super::Model;
use crate::de::BondState;

/// Columns on each side of the main crack's column that count as the crack band.
pub const BAND: i64 = 2;

/// The fracture history of one glass ply.
#[derive(Clone, Debug, PartialEq)]
pub struct PlyCracks {
    /// Index of the ply in the scene.
    pub ply: usize,
    /// Time of the first bond onset, s.
    pub onset_time: Option<f64>,
    /// Reference midpoint of that bond, m.
    pub onset_position: Option<[f64; 3]>,
    /// x of the main crack's column centre, m.
    pub main_crack_x: Option<f64>,
    /// Time at which damage first spanned the ply's thickness in a column's band (the main
    /// crack's or a competing one), s.
    pub through_time: Option<f64>,
    /// Bonds broken and cohesive now.
    pub broken: usize,
    /// Bonds cohesive now.
    pub cohesive: usize,
    /// Damaged DEs now.
    pub damaged: usize,
}

impl Model {
    /// Per glass ply that has DEs: the crack history (None without fracture).
    pub fn crack_report(&self) -> Option<Vec<PlyCracks>> {
        let fr = self.state.fracture.as_ref()?;
        let h = self.scene.cell_size();
        let cell = |x: f64| (x / h).floor() as i64;
        let n_plies = self.scene.plies.len();
        let mut out = vec![];
        for ply in 0..n_plies {
            let y0: f64 = self.scene.plies[..ply].iter().map(|p| p.thickness).sum();
            let layers = (self.scene.plies[ply].thickness / h).round() as usize;
            let in_ply: Vec<usize> =
                (0..self.disc.bonds.len()).filter(|&b| fr.ply_of(self.disc.bonds.i[b] as usize) == ply).collect();
            if in_ply.is_empty() {
                continue;
            }
            let mid = |b: usize| {
                (self.disc.de_x0[self.disc.bonds.i[b] as usize] + self.disc.de_x0[self.disc.bonds.j[b] as usize]) * 0.5
            };
            let mut report = PlyCracks {
                ply,
                onset_time: None,
                onset_position: None,
                main_crack_x: None,
                through_time: None,
                broken: 0,
                cohesive: 0,
                damaged: 0,
            };
            // onset: the earliest time; where several bonds start in that step, the one nearest
            // their centroid (a place that does not depend on how the bonds are numbered)
            report.onset_time = in_ply.iter().map(|&b| fr.onset_time[b]).filter(|&t| t >= 0.0).min_by(f64::total_cmp);
            if let Some(t0) = report.onset_time {
                let tied: Vec<usize> = in_ply.iter().copied().filter(|&b| fr.onset_time[b] == t0).collect();
                let centroid = tied.iter().map(|&b| mid(b)).sum::<crate::Vec3>() / tied.len() as f64;
                // (ties in distance broken by position, lexicographically)
                let key = |b: usize| {
                    let p = mid(b);
                    [(p - centroid).norm(), p.x, p.y, p.z]
                };
                let nearest = tied
                    .iter()
                    .copied()
                    .min_by(|&a, &b| {
                        key(a)
                            .iter()
                            .zip(key(b))
                            .map(|(u, v)| u.total_cmp(&v))
                            .find(|o| o.is_ne())
                            .unwrap_or(std::cmp::Ordering::Equal)
                    })
                    .expect("a tied bond");
                report.onset_position = Some(mid(nearest).into());
            }
            for &b in &in_ply {
                match fr.state[b] {
                    BondState::Broken => report.broken += 1,
                    BondState::Cohesive => report.cohesive += 1,
                    BondState::Connective => {}
                }
            }
            let mut damaged = vec![f64::INFINITY; self.disc.de_x0.len()];
            for &b in &in_ply {
                let t = fr.onset_time[b];
                if t >= 0.0 {
                    for d in [self.disc.bonds.i[b], self.disc.bonds.j[b]] {
                        damaged[d as usize] = damaged[d as usize].min(t);
                    }
                }
            }
            report.damaged = damaged.iter().filter(|t| t.is_finite()).count();
            // main crack column: most broken bonds (by midpoint column)
            let mut columns = std::collections::BTreeMap::<i64, usize>::new();
            for &b in in_ply.iter().filter(|&&b| fr.state[b] == BondState::Broken) {
                *columns.entry(cell(mid(b).x)).or_default() += 1;
            }
            if let Some((&col, _)) = columns.iter().max_by_key(|(_, &n)| n) {
                report.main_crack_x = Some((col as f64 + 0.5) * h);
            }
            // through: the first time the damage in some column's band spans the thickness (the
            // main crack's, or a competing one that got there first)
            let cols: Vec<i64> = damaged
                .iter()
                .enumerate()
                .filter(|(_, t)| t.is_finite())
                .map(|(d, _)| cell(self.disc.de_x0[d].x))
                .collect::<std::collections::BTreeSet<i64>>()
                .into_iter()
                .collect();
            let mut first = vec![f64::INFINITY; layers];
            for &c in &cols {
                first.fill(f64::INFINITY);
                for (d, &t) in damaged.iter().enumerate() {
                    let x = self.disc.de_x0[d];
                    if t.is_finite() && (cell(x.x) - c).abs() <= BAND {
                        let layer = (((x.y - y0) / h).floor() as usize).min(layers - 1);
                        first[layer] = first[layer].min(t);
                    }
                }
                let through = first.iter().cloned().fold(0.0, f64::max);
                if through.is_finite() && report.through_time.is_none_or(|t| through < t) {
                    report.through_time = Some(through);
                }
            }
            out.push(report);
        }
        Some(out)
    }
}
