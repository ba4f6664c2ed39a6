//! The rigid impactor: a block, moving in y, whose flat bottom face presses on the top surface
//! points under its footprint (FE nodes and DE spheres; a DE touches at its top point, centre +
//! r), or a sphere (a headform), moving in x, y and z, whose surface presses on the top surface
//! points along the line to its centre (a DE as a sphere against a sphere; frictionless, so a
//! sphere striking at an angle keeps its tangential velocity but for the tangential part of the
//! normal forces). A sphere may wear a skin ([`Skin`], the headform's): each point's penalty then
//! acts in series with the skin's column over the point's tributary area ([`skin_contact`]). One
//! loop per kind of point, shape and skin: they are matched once per force evaluation, not per
//! point.

use super::skin_contact;
use crate::material::Skin;
use crate::Vec3;

/// The impactor's contact surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ContactShape {
    /// Flat bottom face (a block): penetration top - bottom, force along y.
    #[default]
    Flat,
    /// A sphere of `radius` (m) centred at (x + lateral x, bottom + radius, z + lateral z) (x, z
    /// its start): penetration R - |p - c|, force along p - c.
    Sphere { radius: f64, x: f64, z: f64 },
}

/// A rigid impactor: a block in y, a sphere in x, y and z.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct RigidImpactor {
    /// Contact surface.
    pub shape: ContactShape,
    /// Mass, kg.
    pub mass: f64,
    /// Height of the lowest point at t = 0, m.
    pub initial_bottom: f64,
    /// Current height of the lowest point, m.
    pub bottom: f64,
    /// y-velocity (at the half step), m/s.
    pub velocity: f64,
    /// FE nodes that may touch it.
    pub nodes: Vec<u32>,
    /// Their penalty stiffness, N/m.
    pub node_stiffness: Vec<f64>,
    /// DEs that may touch it.
    pub des: Vec<u32>,
    /// Their penalty stiffness, N/m.
    pub de_stiffness: Vec<f64>,
    /// DE radius r (a sphere's top is its centre + r), m.
    pub radius: f64,
    /// y-force the glass exerts on the impactor at the last evaluation (positive = up), N.
    pub force: f64,
    /// Offset added to every gap; zero except when the stiffness is probed with all contacts
    /// closed ([`crate::solver::Model::max_frequency`]).
    pub gap_bias: f64,
    /// (x, z) displacement of the sphere from its start, m (zero for a block).
    #[serde(default)]
    pub lateral: [f64; 2],
    /// (x, z) velocity (at the half step), m/s.
    #[serde(default)]
    pub lateral_velocity: [f64; 2],
    /// (x, z) force the glass exerts on the impactor at the last evaluation, N.
    #[serde(default)]
    pub lateral_force: [f64; 2],
    /// A sphere's skin, in series with the penalties; None: the rigid sphere (and a block).
    #[serde(default)]
    pub skin: Option<Skin>,
    /// With a skin: the tributary area of each node in `nodes`, m^2 (empty without one).
    #[serde(default)]
    pub node_area: Vec<f64>,
    /// With a skin: the tributary area of each DE in `des`, m^2 (empty without one).
    #[serde(default)]
    pub de_area: Vec<f64>,
    /// FE nodes under the glass that the impactor cannot reach yet: the uppermost interlayer's
    /// top face within the sphere's radius and the laminate's thickness of its axis. A node
    /// joins `nodes` when a crack of the FE glass splits the glass off it (its hexahedra then all
    /// interlayer, [`crate::solver::face_cracks`]): the head meets the interlayer where the
    /// glass above has broken away. Until then they are no contact points (an intact ply covers
    /// them, and a skin's columns over them would press through the glass).
    #[serde(default)]
    pub buried: Vec<u32>,
    /// Their penalty stiffness once exposed, N/m (bounded at exposure by the node's own mass
    /// and the step).
    #[serde(default)]
    pub buried_stiffness: Vec<f64>,
    /// With a skin: their tributary area, m^2 (empty without one).
    #[serde(default)]
    pub buried_area: Vec<f64>,
}

impl RigidImpactor {
    /// The kick of the (x, z) velocity by the lateral force over `kick` s.
    #[inline]
    pub fn kick_lateral(&mut self, kick: f64) {
        for d in 0..2 {
            self.lateral_velocity[d] += kick * self.lateral_force[d] / self.mass;
        }
    }

    /// Penetration of a point whose top is at height `top` under a flat face, m (positive =
    /// overlapping).
    #[inline(always)]
    pub fn penetration(&self, top: f64) -> f64 {
        (top - self.bottom + self.gap_bias).max(0.0)
    }

    /// Sphere contact of a point at `p` with reach `reach` (0 for a node, r for a DE):
    /// (penetration, unit normal from the sphere's centre to the point).
    #[inline(always)]
    fn sphere_contact(&self, radius: f64, x: f64, z: f64, p: &Vec3, reach: f64) -> (f64, Vec3) {
        let d = p - Vec3::new(x + self.lateral[0], self.bottom + radius, z + self.lateral[1]);
        let len = d.norm();
        let g = (radius + reach - len + self.gap_bias).max(0.0);
        (g, if len > 0.0 { d / len } else { Vec3::y() })
    }

    /// Adds contact forces on the glass, stores the force on the impactor; returns the energy if
    /// `ENERGY`.
    pub fn accumulate<const ENERGY: bool>(
        &mut self,
        node_x: &[Vec3],
        node_f: &mut [Vec3],
        de_x: &[Vec3],
        de_f: &mut [Vec3],
    ) -> f64 {
        let mut force = 0.0;
        let mut energy = 0.0;
        match self.shape {
            ContactShape::Flat => {
                for (&n, &k) in self.nodes.iter().zip(&self.node_stiffness) {
                    let g = self.penetration(node_x[n as usize].y);
                    node_f[n as usize].y -= k * g;
                    force += k * g;
                    if ENERGY {
                        energy += 0.5 * k * g * g;
                    }
                }
                for (&d, &k) in self.des.iter().zip(&self.de_stiffness) {
                    let g = self.penetration(de_x[d as usize].y + self.radius);
                    de_f[d as usize].y -= k * g;
                    force += k * g;
                    if ENERGY {
                        energy += 0.5 * k * g * g;
                    }
                }
            }
            ContactShape::Sphere { radius, x, z } => {
                let skin = self.skin;
                let mut lateral = [0.0; 2];
                // the contact points `ids` (positions `p`, forces `f`, centres `offset` below the
                // surface they touch), each of penalty k: the rigid sphere's k g, or with a skin
                // the series force of the column over the point's area a
                let mut press = |ids: &[u32], k: &[f64], a: &[f64], p: &[Vec3], f: &mut [Vec3], offset: f64| {
                    for (j, (&i, &k)) in ids.iter().zip(k).enumerate() {
                        let (g, normal) = self.sphere_contact(radius, x, z, &p[i as usize], offset);
                        if g <= 0.0 {
                            continue;
                        }
                        let (push, w) = match &skin {
                            Some(skin) => skin_contact::force_and_energy(skin, a[j], k, g),
                            None => (k * g, 0.5 * k * g * g),
                        };
                        f[i as usize] += normal * push;
                        force -= push * normal.y;
                        lateral[0] -= push * normal.x;
                        lateral[1] -= push * normal.z;
                        if ENERGY {
                            energy += w;
                        }
                    }
                };
                press(&self.nodes, &self.node_stiffness, &self.node_area, node_x, node_f, 0.0);
                press(&self.des, &self.de_stiffness, &self.de_area, de_x, de_f, self.radius);
                self.lateral_force = lateral;
            }
        }
        self.force = force;
        energy
    }

    /// Makes buried node `n` (at `p`, of lumped mass `mass` kg) a contact point, its penalty
    /// bounded so that the node alone on it stays stable at step `dt` (k <= m / dt^2: omega dt
    /// <= 1 beside the hexahedra's own omega dt <= 2 x safety, which a fracture scene's safety
    /// of one half keeps at 1, so the sum stays below the central difference's 2). Returns the
    /// contact energy the point holds at once (J, zero unless it is already inside the sphere),
    /// or None if `n` is not buried.
    pub fn expose(&mut self, n: u32, mass: f64, dt: f64, p: &Vec3) -> Option<f64> {
        let i = self.buried.iter().position(|&m| m == n)?;
        self.buried.remove(i);
        let k = self.buried_stiffness.remove(i).min(mass / (dt * dt));
        self.nodes.push(n);
        self.node_stiffness.push(k);
        let a = (!self.buried_area.is_empty()).then(|| self.buried_area.remove(i));
        if let Some(a) = a {
            self.node_area.push(a);
        }
        Some(self.point_energy(k, a.as_ref(), self.gap(p, 0.0)))
    }

    /// The penetration of a point at `p` with reach `reach` (0 for a node, r for a DE), m.
    fn gap(&self, p: &Vec3, reach: f64) -> f64 {
        match self.shape {
            ContactShape::Flat => self.penetration(p.y + reach),
            ContactShape::Sphere { radius, x, z } => self.sphere_contact(radius, x, z, p, reach).0,
        }
    }

    /// The contact energy of a point of penalty `k` (and with a skin its area `a`) at
    /// penetration `g`, J.
    fn point_energy(&self, k: f64, a: Option<&f64>, g: f64) -> f64 {
        match (self.skin, a) {
            (Some(skin), Some(&a)) => skin_contact::force_and_energy(&skin, a, k, g).1,
            _ => 0.5 * k * g * g,
        }
    }

    /// Contact energy at the given glass configuration, J: sum of k g^2 / 2 over the contact
    /// points, or with a skin of their series energy W(g) ([`skin_contact`]):
    /// [`RigidImpactor::accumulate`]'s energy, without touching the forces.
    pub fn energy(&self, node_x: &[Vec3], de_x: &[Vec3]) -> f64 {
        let (gap, point) = (|p: &Vec3, reach: f64| self.gap(p, reach), |k, a, g| self.point_energy(k, a, g));
        let nodes = self
            .nodes
            .iter()
            .zip(&self.node_stiffness)
            .enumerate()
            .map(|(i, (&n, &k))| point(k, self.node_area.get(i), gap(&node_x[n as usize], 0.0)));
        let des = self
            .des
            .iter()
            .zip(&self.de_stiffness)
            .enumerate()
            .map(|(i, (&d, &k))| point(k, self.de_area.get(i), gap(&de_x[d as usize], self.radius)));
        nodes.chain(des).sum()
    }

    /// Contact force on DE `d` and its point of application relative to the DE's centre, if it
    /// may touch the impactor (for its averaged stress): (arm, force), m and N.
    pub fn force_on_de(&self, d: u32, de_x: &[Vec3]) -> Option<(Vec3, Vec3)> {
        let idx = self.des.iter().position(|&e| e == d)?;
        let k = self.de_stiffness[idx];
        Some(match self.shape {
            ContactShape::Flat => {
                let g = self.penetration(de_x[d as usize].y + self.radius);
                (Vec3::new(0.0, self.radius, 0.0), Vec3::new(0.0, -k * g, 0.0))
            }
            ContactShape::Sphere { radius, x, z } => {
                let (g, normal) = self.sphere_contact(radius, x, z, &de_x[d as usize], self.radius);
                let f = match self.skin {
                    Some(skin) => skin_contact::force_and_energy(&skin, self.de_area[idx], k, g).0,
                    None => k * g,
                };
                (-normal * self.radius, normal * f)
            }
        })
    }
}
