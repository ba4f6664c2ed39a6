//! Scene -> discretisation: the FE grid ([`grid`]: uniform cubes of side 2r, or plies meshed
//! through their thickness and graded in-plane, [`grading`]), the DE lattice cells that replace
//! the glass of the DE zone ([`lattice_cells`]), the lattice bonds, the DE/FE interface links,
//! the support blocks, the contact and load points and the probes.
//!
//! The body occupies [0, L] x [0, H] x [0, W]. FE nodes sit on the grid points that touch an FE
//! cell; a DE sits at the centre of its lattice cell. Each corner of a DE face on the zone's
//! boundary (the four-point method) is linked to the FE face it lies on: to the FE node where it
//! falls on one (always, on the uniform grid), else to the face's bilinear interpolation
//! ([`crate::coupling::face_point`]).

pub mod estimate;
pub mod grading;
pub mod grid;
pub mod lattice_cells;

use crate::contact::{point_stiffness, ContactShape, RigidImpactor, SupportContacts};
use crate::coupling::face_point::FacePointLinks;
use crate::coupling::four_point::FourPointLinks;
use crate::coupling::link_stiffness;
use crate::de::{lattice, Bonds};
use crate::fe::{ElementType, HexForces};
use crate::material::visco_hyperelastic::ViscoHyperelastic;
use crate::scene::{Coupling, EdgeSupport, ImpactorShape, Material, Scene, SceneError, Side, SupportMode};
use crate::Vec3;
pub use grid::Grid;
pub use lattice_cells::LatticeCells;
/// A material point read as a weighted sum of FE nodes or of points attached to DEs.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PointProbe {
    /// FE nodes and their (trilinear) weights.
    pub nodes: Vec<(u32, f64)>,
    /// DEs, the point's reference offset from each centre, and weights.
    pub des: Vec<(u32, Vec3, f64)>,
    /// Reference position of the point, m.
    pub position: Vec3,
}

/// The cell a stress probe reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CellRef {
    /// FE element index.
    Fe(u32),
    /// DE index.
    De(u32),
}

/// Element counts of a discretisation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Counts {
    /// Discrete elements.
    pub de: usize,
    /// FE hexahedra in glass plies.
    pub glass_fe: usize,
    /// FE hexahedra in interlayer plies.
    pub interlayer_fe: usize,
    /// FE hexahedra of the supports.
    pub support_fe: usize,
    /// FE nodes.
    pub nodes: usize,
    /// DE bonds.
    pub bonds: usize,
    /// DE/FE links.
    pub links: usize,
}

/// Everything the solver needs, in reference configuration.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Cell size 2r, m.
    pub cell: f64,
    /// DE radius r, m.
    pub radius: f64,
    /// Reference node positions, m.
    pub node_x: Vec<Vec3>,
    /// Lumped node masses, kg.
    pub node_mass: Vec<f64>,
    /// Per-dof fixity of nodes (true = fixed).
    pub node_fixed: Vec<[bool; 3]>,
    /// Hexahedra.
    pub hexes: HexForces,
    /// Whether each hexahedron is of a glass ply (not the interlayer, not a support block).
    pub hex_glass: Vec<bool>,
    /// Ply of each hexahedron (index into the scene's plies; `u8::MAX` for a support block).
    pub hex_ply: Vec<u8>,
    /// DE centres, m.
    pub de_x: Vec<Vec3>,
    /// DE masses, kg.
    pub de_mass: Vec<f64>,
    /// DE rotary inertias, kg m^2.
    pub de_inertia: Vec<f64>,
    /// Fully fixed DEs (translation and rotation).
    pub de_fixed: Vec<bool>,
    /// Ply of each DE (index into the scene's plies).
    pub de_ply: Vec<u8>,
    /// Lattice bonds.
    pub bonds: Bonds,
    /// Bonds of each DE (CSR offsets into `de_bond_list`).
    pub de_bond_start: Vec<u32>,
    /// Bond indices, grouped by DE.
    pub de_bond_list: Vec<u32>,
    /// Four-point links to an FE node (empty for the surface-centre variant).
    pub four_point: FourPointLinks,
    /// Links to a point of an FE face: four-point links off the FE nodes, surface-centre links.
    pub face_point: FacePointLinks,
    /// The impactor, if the scene has one.
    pub impactor: Option<RigidImpactor>,
    /// Support contact pairs.
    pub supports: SupportContacts,
    /// Force patch: nodes and DEs with their share of the total force.
    pub patch_nodes: Vec<(u32, f64)>,
    /// DEs of the force patch and their share.
    pub patch_des: Vec<(u32, f64)>,
    /// Deflection probe.
    pub probe: PointProbe,
    /// Stress probe cell.
    pub stress_probe: Option<CellRef>,
    /// Element counts.
    pub counts: Counts,
}

/// Element kinds by shape and material: one [`ElementType`] each, in order of first use.
#[derive(Default)]
struct Kinds {
    types: Vec<ElementType>,
    index: std::collections::HashMap<Vec<u64>, u16>,
}

impl Kinds {
    /// The kind of a box of `size` (m) of `mat`, with the visco-hyperelastic `law` if any.
    fn of(&mut self, size: [f64; 3], mat: &Material, law: Option<ViscoHyperelastic>) -> u16 {
        let mut key: Vec<u64> =
            [size[0], size[1], size[2], mat.density, mat.youngs_modulus, mat.poissons_ratio].map(f64::to_bits).to_vec();
        if let Some(l) = &law {
            key.extend([l.c10, l.c01, l.bulk_modulus].map(f64::to_bits));
            key.extend(l.terms().iter().flat_map(|t| [t.g.to_bits(), t.tau.to_bits()]));
        }
        *self.index.entry(key).or_insert_with(|| {
            self.types.push(ElementType { law: law.map(Box::new), ..ElementType::new(size, *mat) });
            assert!(self.types.len() <= u16::MAX as usize, "more than 65535 element kinds");
            (self.types.len() - 1) as u16
        })
    }
}

/// Checks a scene before it is discretised: its fields ([`Scene::validate`]) and what only the
/// discretisation can see before building, its size ([`estimate::check_size`]).
pub fn check(scene: &Scene) -> Result<(), SceneError> {
    scene.validate()?;
    estimate::check_size(scene)
}

/// Discretises a scene (checked here by [`check`]; its `de_radius` is taken as the
/// [`Scene::lattice_radius`]).
pub fn build(scene: &Scene) -> Result<Mesh, SceneError> {
    check(scene)?;
    let grid = Grid::new(scene);
    let cells = LatticeCells::new(scene, &grid);
    let h = cells.h;
    let r = 0.5 * h;
    let mut mesh = Mesh { cell: h, radius: r, ..Default::default() };

    // --- FE cells -> nodes and elements
    let mut node_id = vec![u32::MAX; grid.point_count()];
    let mut kinds = Kinds::default();
    let mut element_of_cell = vec![u32::MAX; grid.cell_count()];
    for c in 0..grid.cell_count() {
        if grid.cell_is_de[c] {
            continue;
        }
        let (i, j, k) = grid.cell_ijk(c);
        let ply = grid.cell_ply(c) as usize;
        let p = &scene.plies[ply];
        let law = p.visco_hyperelastic.as_ref().map(|v| v.law().expect("validated with the scene"));
        let kind = kinds.of(grid.cell_size(i, j, k), &p.effective_material(), law);
        let mut conn = [0u32; 8];
        for (a, s) in crate::fe::incompatible_modes::NODE_SIGNS.iter().enumerate() {
            let p = grid.point_index(i + (s[0] > 0.0) as usize, j + (s[1] > 0.0) as usize, k + (s[2] > 0.0) as usize);
            if node_id[p] == u32::MAX {
                node_id[p] = mesh.node_x.len() as u32;
                mesh.node_x.push(grid.point_position(p));
                mesh.node_mass.push(0.0);
                mesh.node_fixed.push([false; 3]);
            }
            conn[a] = node_id[p];
        }
        let m = kinds.types[kind as usize].nodal_mass();
        for &n in &conn {
            mesh.node_mass[n as usize] += m;
        }
        element_of_cell[c] = mesh.hexes.nodes.len() as u32;
        mesh.hexes.nodes.push(conn);
        mesh.hexes.kind.push(kind);
        mesh.hex_glass.push(scene.plies[ply].glass);
        mesh.hex_ply.push(ply as u8);
        if scene.plies[ply].glass {
            mesh.counts.glass_fe += 1;
        } else {
            mesh.counts.interlayer_fe += 1;
        }
    }
    if scene.clamp_left_end {
        for j in 0..=grid.ny {
            for k in 0..=grid.nz {
                let n = node_id[grid.point_index(0, j, k)];
                if n != u32::MAX {
                    mesh.node_fixed[n as usize] = [true; 3];
                }
            }
        }
    }
    hold_edges(scene, &grid, &node_id, &mut mesh);
    // --- DEs
    for d in 0..cells.len() {
        let mat = &scene.plies[cells.ply(d)].effective_material();
        let c = cells.center(d);
        let mut clamped = scene.clamp_left_end && cells.cells[d].1 == 0;
        for (name, axis, upper, support) in scene.edges.edges() {
            let edge = if upper { [scene.length, 0.0, scene.width][axis] } else { 0.0 };
            if (c[axis] - edge).abs() > r * (1.0 + 1e-9) {
                continue;
            }
            match support {
                EdgeSupport::Free | EdgeSupport::Bead => {}
                EdgeSupport::Clamped => clamped = true,
                EdgeSupport::SimplySupported => {
                    // a DE has one inverse mass for its three translations: it cannot be held in y only
                    return Err(SceneError::Invalid {
                        scene: scene.label(),
                        field: format!("edges.{name}"),
                        value: "simply_supported".into(),
                        unit: "-",
                        allowed: "free or clamped where the DE zone reaches the edge (keep the zone off a simply supported edge)".into(),
                    });
                }
            }
        }
        mesh.de_x.push(c);
        mesh.de_mass.push(lattice::de_mass(mat, r));
        mesh.de_inertia.push(lattice::de_inertia(mat, r));
        mesh.de_fixed.push(clamped);
        mesh.de_ply.push(cells.ply(d) as u8);
    }

    let ctx = Context { scene, grid: &grid, cells: &cells, node_id: &node_id };
    build_bonds(&ctx, &mut mesh);
    build_links(&ctx, &mut mesh);
    build_supports(&ctx, &mut mesh, &mut kinds)?;
    build_bead(&ctx, &mut mesh)?;
    mesh.hexes.types = kinds.types;
    mesh.hexes.schedule(crate::exec::simd::Isa::detect());
    build_impactor(&ctx, &mut mesh);
    build_patch(&ctx, &mut mesh);
    mesh.probe = point_probe(&ctx, &mesh, Vec3::from(scene.probe));
    mesh.stress_probe = stress_cell(&ctx, &element_of_cell, Vec3::from(scene.stress_probe));

    mesh.counts.de = mesh.de_x.len();
    mesh.counts.nodes = mesh.node_x.len();
    mesh.counts.bonds = mesh.bonds.len();
    mesh.counts.links = mesh.four_point.len() + mesh.face_point.len();
    Ok(mesh)
}

/// The springs of the `bead` edges ([`crate::contact::EdgeBead`]) at the bottom FE nodes of
/// their strips; refused where a strip lies under DE cells (a DE has no bottom nodes).
fn build_bead(ctx: &Context, mesh: &mut Mesh) -> Result<(), SceneError> {
    let (scene, grid) = (ctx.scene, ctx.grid);
    let b = &scene.bead;
    let per_area = Vec3::new(b.tangential_stiffness, b.normal_stiffness, b.tangential_stiffness) / b.width;
    let (l, w, bw) = (scene.length, scene.width, b.width);
    let mut strips = Vec::new();
    let mut names = Vec::new();
    for (name, axis, upper, support) in scene.edges.edges() {
        if support != EdgeSupport::Bead {
            continue;
        }
        let r = match (axis, upper) {
            (0, false) => [0.0, bw, 0.0, w],
            (0, true) => [l - bw, l, 0.0, w],
            (_, false) => [0.0, l, 0.0, bw],
            (_, true) => [0.0, l, w - bw, w],
        };
        strips.push(r);
        names.push(name);
    }
    if strips.is_empty() {
        return Ok(());
    }
    let missed = std::cell::Cell::new(false);
    let bead = crate::contact::EdgeBead::build(&grid.xs, &grid.zs, &strips, per_area, |i, k| {
        let n = ctx.node_id[grid.point_index(i, 0, k)];
        if n == u32::MAX {
            missed.set(true);
            return None;
        }
        Some(n)
    });
    if missed.get() {
        return Err(SceneError::Invalid {
            scene: scene.label(),
            field: format!("edges.{}", names.join("/")),
            value: "bead".into(),
            unit: "-",
            allowed: format!(
                "a bead strip (bead.width = {bw:e} m from the edge) clear of the DE zone's bottom cells (keep the zone off the bead)"
            ),
        });
    }
    mesh.supports.bead = bead;
    Ok(())
}

/// Fixes the FE nodes of the supported edge faces: y for a simple support, every direction for
/// a clamped edge.
fn hold_edges(scene: &Scene, grid: &Grid, node_id: &[u32], mesh: &mut Mesh) {
    for (_, axis, upper, support) in scene.edges.edges() {
        let fixed = match support {
            EdgeSupport::Free | EdgeSupport::Bead => continue,
            EdgeSupport::SimplySupported => [false, true, false],
            EdgeSupport::Clamped => [true; 3],
        };
        let (n_along, n_across) = if axis == 0 { (grid.nx, grid.nz) } else { (grid.nz, grid.nx) };
        let at = if upper { n_along } else { 0 };
        for j in 0..=grid.ny {
            for c in 0..=n_across {
                let p = if axis == 0 { grid.point_index(at, j, c) } else { grid.point_index(c, j, at) };
                let n = node_id[p];
                if n != u32::MAX {
                    let f = &mut mesh.node_fixed[n as usize];
                    for d in 0..3 {
                        f[d] |= fixed[d];
                    }
                }
            }
        }
    }
}

/// What the builders share: the scene, its grid and lattice, and the FE node of each grid point.
struct Context<'a> {
    scene: &'a Scene,
    grid: &'a Grid,
    cells: &'a LatticeCells,
    node_id: &'a [u32],
}

impl Context<'_> {
    /// The lattice ply slot of scene ply `ply`, if it has DEs.
    fn slot(&self, ply: usize) -> Option<usize> {
        self.cells.plies.iter().position(|p| p.ply == ply)
    }

    /// The FE cell on the far side of a DE face, at point `p` of the face (nudged off the node
    /// lines: along the outward normal `n` and towards the face's centre `c`), if it is FE.
    fn fe_cell_beyond(&self, p: &Vec3, n: &Vec3, c: &Vec3) -> Option<usize> {
        let eps = 1e-6 * self.cells.h;
        let q = p + n * eps + (c - p) * (eps / self.cells.h);
        self.grid.locate(&q).filter(|&cell| !self.grid.cell_is_de[cell])
    }

    /// The four nodes of the face of FE cell `cell` normal to `axis` on side `high` (its upper
    /// face along the axis if true), ordered (a, b) over the axes (axis + 1, axis + 2), and
    /// their bilinear shape functions at point `p` of the face.
    fn face_weights(&self, cell: usize, axis: usize, high: bool, p: &Vec3) -> ([u32; 4], [f64; 4]) {
        let g = self.grid;
        let (i, j, k) = g.cell_ijk(cell);
        let lo = [i, j, k];
        let lines = [&g.xs, &g.ys, &g.zs];
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let t = |d: usize| ((p[d] - lines[d][lo[d]]) / (lines[d][lo[d] + 1] - lines[d][lo[d]])).clamp(0.0, 1.0);
        let (tu, tv) = (t(u), t(v));
        let mut nodes = [0u32; 4];
        let mut weights = [0.0; 4];
        let mut m = 0;
        for a in 0..2 {
            for b in 0..2 {
                let mut q = lo;
                q[axis] += high as usize;
                q[u] += a;
                q[v] += b;
                nodes[m] = self.node_id[g.point_index(q[0], q[1], q[2])];
                weights[m] = (if a == 0 { 1.0 - tu } else { tu }) * (if b == 0 { 1.0 - tv } else { tv });
                m += 1;
            }
        }
        (nodes, weights)
    }
}

/// The 9 "forward" neighbour offsets: 3 faces (kind 1), 6 edges (kind 2).
const FORWARD: [[i64; 3]; 9] =
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 0], [1, 0, 1], [1, 0, -1], [0, 1, 1], [0, 1, -1]];

fn build_bonds(ctx: &Context, mesh: &mut Mesh) {
    let (scene, cells) = (ctx.scene, ctx.cells);
    let r = 0.5 * cells.h;
    for d in 0..cells.len() {
        let (s, i, j, k) = cells.cells[d];
        let at = |off: [i64; 3]| cells.id(s, i as i64 + off[0], j as i64 + off[1], k as i64 + off[2]);
        let has = |off: [i64; 3]| at(off).is_some();
        let mat = &scene.plies[cells.ply(d)].effective_material();
        let (k1, k2) = (lattice::kind1(mat, r), lattice::kind2(mat, r));
        for (o, off) in FORWARD.iter().enumerate() {
            let Some(nb) = at(*off) else { continue };
            let (kn, ks) = if o < 3 {
                // Each edge of the shared face with no diagonal through it (a free surface or a
                // DE/FE interface: the two cells beyond are not DE) leaves this pair without its
                // share of that edge; the face bond takes it over for the strains in the surface
                // plane (see `lattice::surface_compensation`).
                let axis = o;
                let mut missing = 0;
                for dd in (0..3).filter(|&dd| dd != axis) {
                    for sign in [-1i64, 1] {
                        let mut side = [0i64; 3];
                        side[dd] = sign;
                        let mut beyond = side;
                        beyond[axis] = 1;
                        if !has(side) && !has(beyond) {
                            missing += 1;
                        }
                    }
                }
                let extra = lattice::surface_compensation(&k2, missing);
                (k1.normal + extra.normal, k1.shear + extra.shear)
            } else {
                // The edge crossed by this diagonal is shared with the diagonal joining the two
                // other cells around it; Eq. (2)'s constant is split among those that exist.
                let mut a = *off;
                let mut b = *off;
                let nz: Vec<usize> = (0..3).filter(|&dd| off[dd] != 0).collect();
                a[nz[1]] = 0;
                b[nz[0]] = 0;
                let share = if has(a) && has(b) { 0.5 } else { 1.0 };
                (k2.normal * share, k2.shear * share)
            };
            let (i, j) = (d as u32, nb);
            mesh.bonds.i.push(i);
            mesh.bonds.j.push(j);
            mesh.bonds.half.push((mesh.de_x[j as usize] - mesh.de_x[i as usize]) * 0.5);
            mesh.bonds.normal.push(kn);
            mesh.bonds.shear.push(ks);
        }
    }
    mesh.bonds.schedule(crate::exec::simd::Isa::detect());
    // CSR adjacency DE -> bonds
    let n = mesh.de_x.len();
    let mut count = vec![0u32; n + 1];
    for b in 0..mesh.bonds.len() {
        count[mesh.bonds.i[b] as usize + 1] += 1;
        count[mesh.bonds.j[b] as usize + 1] += 1;
    }
    for d in 0..n {
        count[d + 1] += count[d];
    }
    let mut list = vec![0u32; count[n] as usize];
    let mut fill = count.clone();
    for b in 0..mesh.bonds.len() {
        for d in [mesh.bonds.i[b], mesh.bonds.j[b]] {
            list[fill[d as usize] as usize] = b as u32;
            fill[d as usize] += 1;
        }
    }
    mesh.de_bond_start = count;
    mesh.de_bond_list = list;
}

/// A weight this close to 1 puts a link point on an FE node (the round-off of graded node
/// lines against lattice points).
const ON_NODE: f64 = 1.0 - 1e-9;

fn build_links(ctx: &Context, mesh: &mut Mesh) {
    let (scene, cells) = (ctx.scene, ctx.cells);
    let r = 0.5 * cells.h;
    for d in 0..cells.len() {
        let (s, i, j, k) = cells.cells[d];
        let de_mat = &scene.plies[cells.ply(d)].effective_material();
        let center = mesh.de_x[d];
        for axis in 0..3 {
            for dir in [-1i64, 1] {
                let mut off = [i as i64, j as i64, k as i64];
                off[axis] += dir;
                if cells.id(s, off[0], off[1], off[2]).is_some() {
                    continue;
                }
                let mut normal = Vec3::zeros();
                normal[axis] = dir as f64;
                let face_center = center + normal * r;
                let Some(behind) = ctx.fe_cell_beyond(&face_center, &normal, &face_center) else {
                    // a free surface, or the DEs of another ply
                    continue;
                };
                let fe_mat = &scene.plies[ctx.grid.cell_ply(behind) as usize].effective_material();
                let kc = link_stiffness(scene.penalty_scale, de_mat, fe_mat, r);
                let high = dir < 0; // the FE cell's face towards the DE
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                // the face's 4 corners, (a, b) over the axes (u, v)
                let corners: [Vec3; 4] = std::array::from_fn(|m| {
                    let mut q = [i as f64, j as f64, k as f64];
                    q[axis] += (dir > 0) as u8 as f64;
                    q[u] += (m / 2) as f64;
                    q[v] += (m % 2) as f64;
                    cells.point(s, q[0], q[1], q[2])
                });
                match scene.coupling {
                    Coupling::FourPoint => {
                        for p in corners {
                            let cell = ctx.fe_cell_beyond(&p, &normal, &face_center).unwrap_or(behind);
                            let (nodes, w) = ctx.face_weights(cell, axis, high, &p);
                            let offset = p - center;
                            match w.iter().position(|&w| w >= ON_NODE) {
                                Some(m) => {
                                    mesh.four_point.de.push(d as u32);
                                    mesh.four_point.node.push(nodes[m]);
                                    mesh.four_point.offset.push(offset);
                                    mesh.four_point.stiffness.push(kc);
                                }
                                None => push_face_point(&mut mesh.face_point, d, nodes, w, offset, kc),
                            }
                        }
                    }
                    Coupling::SurfaceCenter => {
                        let mid = corners.iter().sum::<Vec3>() * 0.25;
                        let (nodes, w) = ctx.face_weights(behind, axis, high, &mid);
                        push_face_point(&mut mesh.face_point, d, nodes, w, mid - center, kc);
                    }
                }
            }
        }
    }
}

fn push_face_point(links: &mut FacePointLinks, d: usize, nodes: [u32; 4], w: [f64; 4], offset: Vec3, kc: f64) {
    links.de.push(d as u32);
    links.nodes.push(nodes);
    links.weights.push(w);
    links.offset.push(offset);
    links.stiffness.push(kc);
}

fn build_supports(ctx: &Context, mesh: &mut Mesh, kinds: &mut Kinds) -> Result<(), SceneError> {
    let (scene, grid, cells, node_id) = (ctx.scene, ctx.grid, ctx.cells, ctx.node_id);
    let h = cells.h;
    let line = |x: f64| {
        grid.xs.iter().enumerate().min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs())).map_or(0, |(i, _)| i)
    };
    for (si, s) in scene.supports.iter().enumerate() {
        let (i0, i1) = match grid.uniform {
            Some(h) => ((s.x[0] / h).round() as usize, (s.x[1] / h).round() as usize),
            None => (line(s.x[0]), line(s.x[1])),
        };
        let beam_j = match s.side {
            Side::Below => 0,
            Side::Above => grid.ny,
        };
        let cell_j = if beam_j == 0 { 0 } else { grid.ny - 1 };
        let touches_de = (i0..i1).any(|i| (0..grid.nz).any(|k| grid.cell_is_de[grid.cell_index(i, cell_j, k)]));
        let refuse = |allowed: &str| SceneError::Invalid {
            scene: scene.label(),
            field: format!("supports[{si}].x"),
            value: format!("[{:e}, {:e}]", s.x[0], s.x[1]),
            unit: "m",
            allowed: allowed.into(),
        };
        if touches_de && scene.support_mode == SupportMode::Fixed {
            // a DE has one inverse mass for its three translations: it cannot be fixed in y only
            return Err(refuse(
                "a footprint over FE cells for support_mode = \"fixed\" (use \"contact\" against DE cells)",
            ));
        }
        if touches_de && grid.uniform.is_none() {
            return Err(refuse("a footprint over FE cells in a scene with an fe_mesh (support blocks face FE nodes)"));
        }
        let beam_mat = &scene.plies[if beam_j == 0 { 0 } else { scene.plies.len() - 1 }].effective_material();
        let e_min = beam_mat.youngs_modulus.min(scene.support_material.youngs_modulus);
        match scene.support_mode {
            SupportMode::Fixed => {
                for i in i0..=i1 {
                    for k in 0..=grid.nz {
                        mesh.node_fixed[node_id[grid.point_index(i, beam_j, k)] as usize][1] = true;
                    }
                }
            }
            SupportMode::Contact => {
                let nyl = ((s.height / h).round() as usize).max(1);
                // the uniform grid's support layers are cubes of side h
                let hy = grid.uniform.unwrap_or(s.height / nyl as f64);
                let nxl = i1 - i0;
                let base_y = match s.side {
                    Side::Below => -s.height,
                    Side::Above => grid.ys[grid.ny],
                };
                let first = mesh.node_x.len() as u32;
                let local = |a: usize, b: usize, c: usize| first + ((a * (nyl + 1) + b) * (grid.nz + 1) + c) as u32;
                for a in 0..=nxl {
                    for b in 0..=nyl {
                        for c in 0..=grid.nz {
                            mesh.node_x.push(Vec3::new(grid.xs[i0 + a], base_y + b as f64 * hy, grid.zs[c]));
                            mesh.node_mass.push(0.0);
                            let far = match s.side {
                                Side::Below => b == 0,
                                Side::Above => b == nyl,
                            };
                            mesh.node_fixed.push([far; 3]);
                        }
                    }
                }
                for a in 0..nxl {
                    for b in 0..nyl {
                        for c in 0..grid.nz {
                            let size = match grid.uniform {
                                Some(h) => [h; 3],
                                None => [grid.xs[i0 + a + 1] - grid.xs[i0 + a], hy, grid.zs[c + 1] - grid.zs[c]],
                            };
                            let kind = kinds.of(size, &scene.support_material, None);
                            let mut conn = [0u32; 8];
                            for (q, sg) in crate::fe::incompatible_modes::NODE_SIGNS.iter().enumerate() {
                                conn[q] = local(
                                    a + (sg[0] > 0.0) as usize,
                                    b + (sg[1] > 0.0) as usize,
                                    c + (sg[2] > 0.0) as usize,
                                );
                            }
                            let m = kinds.types[kind as usize].nodal_mass();
                            for &n in &conn {
                                mesh.node_mass[n as usize] += m;
                            }
                            mesh.hexes.nodes.push(conn);
                            mesh.hexes.kind.push(kind);
                            mesh.hex_glass.push(false);
                            mesh.hex_ply.push(u8::MAX);
                            mesh.counts.support_fe += 1;
                        }
                    }
                }
                mesh.supports.radius = 0.5 * h;
                // the support's surface layer facing the beam, and the sign of the gap
                let (surface, side) = match s.side {
                    Side::Below => (nyl, 1.0),
                    Side::Above => (0, -1.0),
                };
                let quarter = point_stiffness(scene.contact_stiffness_scale, e_min, 0.25 * h * h, h);
                for a in 0..=nxl {
                    for c in 0..=grid.nz {
                        let support_node = local(a, surface, c);
                        // the node's tributary area, quarter by quarter: to the beam node where
                        // the cell beyond is FE, to the DE where it is DE (uniform grid only)
                        let mut fe_quarters = 0;
                        let mut fe_area = 0.0;
                        for qa in [a.wrapping_sub(1), a] {
                            for qc in [c.wrapping_sub(1), c] {
                                if qa >= nxl || qc >= grid.nz {
                                    continue;
                                }
                                let cell = grid.cell_index(i0 + qa, cell_j, qc);
                                if grid.cell_is_de[cell] {
                                    let slot = ctx.slot(grid.cell_ply(cell) as usize).expect("a DE cell's ply");
                                    let jl = if beam_j == 0 { 0 } else { cells.plies[slot].nj as i64 - 1 };
                                    let d = cells.id(slot, (i0 + qa) as i64, jl, qc as i64).expect("a DE cell");
                                    mesh.supports.de_node.push(support_node);
                                    mesh.supports.de.push(d);
                                    mesh.supports.de_side.push(side);
                                    mesh.supports.de_stiffness.push(quarter);
                                } else {
                                    fe_quarters += 1;
                                    let sz = grid.cell_size(i0 + qa, cell_j, qc);
                                    fe_area += 0.25 * sz[0] * sz[2];
                                }
                            }
                        }
                        if fe_quarters == 0 {
                            continue;
                        }
                        // (the uniform grid's area as the count of quarters, as it always was)
                        let area = grid.uniform.map_or(fe_area, |h| fe_quarters as f64 * 0.25 * h * h);
                        let k = point_stiffness(scene.contact_stiffness_scale, e_min, area, h);
                        let beam = node_id[grid.point_index(i0 + a, beam_j, c)];
                        let (lower, upper) = match s.side {
                            Side::Below => (support_node, beam),
                            Side::Above => (beam, support_node),
                        };
                        mesh.supports.lower.push(lower);
                        mesh.supports.upper.push(upper);
                        mesh.supports.stiffness.push(k);
                    }
                }
            }
        }
    }
    Ok(())
}

/// Overlap length of [a0, a1] and [b0, b1].
fn overlap(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    (a1.min(b1) - a0.max(b0)).max(0.0)
}

/// The DEs of the top (or bottom) layer of the lattice, if that face of the body is DE there:
/// (DE, x and z of its cell's low corner), in lattice order.
fn surface_des(ctx: &Context, top: bool) -> Vec<(u32, f64, f64)> {
    let ply = if top { ctx.scene.plies.len() - 1 } else { 0 };
    let Some(slot) = ctx.slot(ply) else { return vec![] };
    let cells = ctx.cells;
    let j = if top { cells.plies[slot].nj - 1 } else { 0 };
    let mut out = vec![];
    for i in cells.i0..cells.i0 + cells.nx {
        for k in cells.k0..cells.k0 + cells.nz {
            if let Some(d) = cells.id(slot, i as i64, j as i64, k as i64) {
                out.push((d, i as f64 * cells.h, k as f64 * cells.h));
            }
        }
    }
    out
}

fn build_impactor(ctx: &Context, mesh: &mut Mesh) {
    let (scene, grid) = (ctx.scene, ctx.grid);
    let Some(imp) = &scene.impactor else { return };
    let h = ctx.cells.h;
    let top = grid.ys[grid.ny];
    let zc = imp.z(scene.width);
    // the area of [x0, x0 + wx] x [z0, z0 + wz] that may touch the impactor
    type Touch = Box<dyn Fn(f64, f64, f64, f64) -> f64>;
    let (shape, touch): (ContactShape, Touch) = match imp.shape {
        ImpactorShape::Block { size } => {
            let (fx0, fx1) = (imp.center_x - 0.5 * size[0], imp.center_x + 0.5 * size[0]);
            let (fz0, fz1) = (zc - 0.5 * size[2], zc + 0.5 * size[2]);
            (
                ContactShape::Flat,
                Box::new(move |x0, wx, z0, wz| overlap(x0, x0 + wx, fx0, fx1) * overlap(z0, z0 + wz, fz0, fz1)),
            )
        }
        ImpactorShape::Sphere { radius } => {
            // a sphere moves in x and z too: every top surface patch may be touched (one that the
            // sphere does not reach costs a distance per step)
            (ContactShape::Sphere { radius, x: imp.center_x, z: zc }, Box::new(move |_, wx, _, wz| wx * wz))
        }
    };
    let ply = &scene.plies[scene.plies.len() - 1].effective_material();
    let e_min = ply.youngs_modulus.min(Material::IMPACTOR.youngs_modulus);
    let mut out = RigidImpactor {
        shape,
        mass: imp.mass,
        initial_bottom: top + imp.gap,
        bottom: top + imp.gap,
        velocity: imp.initial_velocity,
        lateral_velocity: imp.initial_tangential_velocity,
        radius: 0.5 * h,
        skin: imp.skin(),
        ..Default::default()
    };
    // a skin's column over a point spans the point's tributary area
    let skin = out.skin.is_some();
    let (des, node_area) = top_surface_areas(ctx, mesh.node_x.len(), &*touch);
    // the uppermost interlayer's top face under a glass ply that may crack: the head meets it
    // where the glass above has broken away, within the sphere's radius and the laminate's
    // thickness of its axis (buried until a crack exposes a node: `RigidImpactor::buried`)
    let mut buried_area = vec![0.0; mesh.node_x.len()];
    let top_ply = grid.layer_ply[grid.ny - 1] as usize;
    let interlayer = (0..grid.ny).rev().find(|&j| !scene.plies[grid.layer_ply[j] as usize].glass);
    if let (true, true, Some(j), ImpactorShape::Sphere { radius }) =
        (scene.fracture.fe_glass, scene.plies[top_ply].glass, interlayer, imp.shape)
    {
        let reach = radius + scene.thickness();
        let xc = imp.center_x;
        let near = |x0: f64, wx: f64, z0: f64, wz: f64| {
            let (x, z) = (x0 + 0.5 * wx, z0 + 0.5 * wz);
            if (x - xc).hypot(z - zc) <= reach {
                touch(x0, wx, z0, wz)
            } else {
                0.0
            }
        };
        plane_node_areas(ctx, &mut buried_area, j, &near);
    }
    for (d, a) in des {
        out.des.push(d);
        out.de_stiffness.push(point_stiffness(scene.contact_stiffness_scale, e_min, a, h));
        if skin {
            out.de_area.push(a);
        }
    }
    // the nodes of some area: their ids, penalties and (with a skin) areas
    let push_nodes = |area: &[f64], ids: &mut Vec<u32>, k: &mut Vec<f64>, areas: &mut Vec<f64>| {
        for (n, &a) in area.iter().enumerate().filter(|(_, &a)| a > 0.0) {
            ids.push(n as u32);
            k.push(point_stiffness(scene.contact_stiffness_scale, e_min, a, h));
            if skin {
                areas.push(a);
            }
        }
    };
    push_nodes(&node_area, &mut out.nodes, &mut out.node_stiffness, &mut out.node_area);
    push_nodes(&buried_area, &mut out.buried, &mut out.buried_stiffness, &mut out.buried_area);
    mesh.impactor = Some(out);
}

fn build_patch(ctx: &Context, mesh: &mut Mesh) {
    let (scene, grid) = (ctx.scene, ctx.grid);
    let Some(p) = &scene.force_patch else { return };
    if let Some(size) = p.size {
        return build_rectangle_patch(ctx, mesh, p.x, p.z(scene.width), size);
    }
    let w = scene.width;
    // the column of cells holding the line and the line's place in it
    let (i0, t) = match grid.uniform {
        Some(h) => {
            let s = p.x / h;
            let i0 = (s.floor() as usize).min(grid.nx - 1);
            (i0, s - i0 as f64)
        }
        None => {
            let i0 = grid.xs.partition_point(|&x| x <= p.x).clamp(1, grid.nx) - 1;
            (i0, (p.x - grid.xs[i0]) / (grid.xs[i0 + 1] - grid.xs[i0]))
        }
    };
    let j = grid.ny - 1;
    let mut node_share = vec![0.0; mesh.node_x.len()];
    for k in 0..grid.nz {
        if grid.cell_is_de[grid.cell_index(i0, j, k)] {
            continue;
        }
        let zshare = grid.cell_size(i0, j, k)[2] / w;
        for (a, wa) in [(0usize, 1.0 - t), (1, t)] {
            for b in 0..2 {
                let n = ctx.node_id[grid.point_index(i0 + a, grid.ny, k + b)];
                node_share[n as usize] += wa * 0.5 * zshare;
            }
        }
    }
    // DEs: those of the top layer in the lattice column holding the line
    let h = ctx.cells.h;
    let column = ((p.x / h).floor() * h).min(scene.length - h);
    for (d, x0, _) in surface_des(ctx, true) {
        if (x0 - column).abs() < 1e-9 * h {
            mesh.patch_des.push((d, h / w));
        }
    }
    for (n, &sh) in node_share.iter().enumerate() {
        if sh > 0.0 {
            mesh.patch_nodes.push((n as u32, sh));
        }
    }
}

/// A rectangle load of `size` (x, z) centred on (x, z): each top surface point (an FE node for
/// the quarters of the faces around it, a DE for its top face) carries the share of the force
/// that its area of the rectangle has.
fn build_rectangle_patch(ctx: &Context, mesh: &mut Mesh, x: f64, z: f64, size: [f64; 2]) {
    let (x0, x1, z0, z1) = (x - 0.5 * size[0], x + 0.5 * size[0], z - 0.5 * size[1], z + 0.5 * size[1]);
    let area_of = |ax: f64, wx: f64, az: f64, wz: f64| overlap(ax, ax + wx, x0, x1) * overlap(az, az + wz, z0, z1);
    let (des, node_area) = top_surface_areas(ctx, mesh.node_x.len(), &area_of);
    let total: f64 = des.iter().map(|d| d.1).sum::<f64>() + node_area.iter().sum::<f64>();
    mesh.patch_des = des.into_iter().map(|(d, a)| (d, a / total)).collect();
    mesh.patch_nodes =
        node_area.iter().enumerate().filter(|(_, &a)| a > 0.0).map(|(n, &a)| (n as u32, a / total)).collect();
}

/// The top surface's share of a footprint: `area(x0, wx, z0, wz)` of each DE's top face
/// (DE, area; those with some) and, node by node, of the quarters of the FE top faces around each
/// node (in node order).
fn top_surface_areas(
    ctx: &Context,
    nodes: usize,
    area: &dyn Fn(f64, f64, f64, f64) -> f64,
) -> (Vec<(u32, f64)>, Vec<f64>) {
    let (grid, h) = (ctx.grid, ctx.cells.h);
    let mut des = vec![];
    for (d, x0, z0) in surface_des(ctx, true) {
        let a = area(x0, h, z0, h);
        if a > 0.0 {
            des.push((d, a));
        }
    }
    let mut node_area = vec![0.0; nodes];
    plane_node_areas(ctx, &mut node_area, grid.ny - 1, area);
    (des, node_area)
}

/// Adds to `node_area` the tributary areas (of `area`) of the FE nodes on the top face of cell
/// layer `j`, its DE cells skipped.
fn plane_node_areas(ctx: &Context, node_area: &mut [f64], j: usize, area: &dyn Fn(f64, f64, f64, f64) -> f64) {
    let grid = ctx.grid;
    for i in 0..grid.nx {
        for k in 0..grid.nz {
            if grid.cell_is_de[grid.cell_index(i, j, k)] {
                continue;
            }
            let size = grid.cell_size(i, j, k);
            for a in 0..2 {
                for b in 0..2 {
                    let qx = grid.xs[i] + 0.5 * size[0] * a as f64;
                    let qz = grid.zs[k] + 0.5 * size[2] * b as f64;
                    let part = area(qx, 0.5 * size[0], qz, 0.5 * size[2]);
                    if part > 0.0 {
                        node_area[ctx.node_id[grid.point_index(i + a, j + 1, k + b)] as usize] += part;
                    }
                }
            }
        }
    }
}

/// DEs whose closed cell contains `p` (tolerance 1e-9 h), by index.
fn des_containing(cells: &LatticeCells, p: &Vec3) -> Vec<u32> {
    let h = cells.h;
    let tol = 1e-9;
    let range = |v: f64| {
        let s = v / h;
        ((s - tol).floor() as i64..=(s + tol).floor() as i64)
            .filter(move |&c| s >= c as f64 - tol && s <= (c + 1) as f64 + tol)
    };
    let mut out = vec![];
    for (slot, ply) in cells.plies.iter().enumerate() {
        let sy = p.y / h - ply.base;
        for i in range(p.x) {
            for j in ((sy - tol).floor() as i64..=(sy + tol).floor() as i64)
                .filter(|&c| sy >= c as f64 - tol && sy <= (c + 1) as f64 + tol)
            {
                for k in range(p.z) {
                    out.extend(cells.id(slot, i, j, k));
                }
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn point_probe(ctx: &Context, mesh: &Mesh, p: Vec3) -> PointProbe {
    let grid = ctx.grid;
    let mut probe = PointProbe { position: p, ..Default::default() };
    let cells = grid.cells_containing(&p);
    if let Some(&c) = cells.iter().find(|&&c| !grid.cell_is_de[c]) {
        let (i, j, k) = grid.cell_ijk(c);
        let origin = grid.point_position(grid.point_index(i, j, k));
        let t = (p - origin).component_div(&Vec3::from(grid.cell_size(i, j, k)));
        for a in 0..2 {
            for b in 0..2 {
                for cc in 0..2 {
                    let w = (if a == 0 { 1.0 - t.x } else { t.x })
                        * (if b == 0 { 1.0 - t.y } else { t.y })
                        * (if cc == 0 { 1.0 - t.z } else { t.z });
                    if w > 1e-12 {
                        probe.nodes.push((ctx.node_id[grid.point_index(i + a, j + b, k + cc)], w));
                    }
                }
            }
        }
    } else {
        let des = des_containing(ctx.cells, &p);
        for &d in &des {
            probe.des.push((d, p - mesh.de_x[d as usize], 1.0 / des.len() as f64));
        }
    }
    probe
}

fn stress_cell(ctx: &Context, element_of_cell: &[u32], p: Vec3) -> Option<CellRef> {
    let grid = ctx.grid;
    // candidates: (distance from the centre, rank, the cell); on the uniform grid the rank is
    // the grid cell index (DE cells are grid cells), else FE cells first
    let mut best: Option<(f64, usize, CellRef)> = None;
    let mut consider = |dist: f64, rank: usize, cell: CellRef| {
        if best.as_ref().is_none_or(|b| dist.partial_cmp(&b.0).unwrap().then(rank.cmp(&b.1)).is_lt()) {
            best = Some((dist, rank, cell));
        }
    };
    for c in grid.cells_containing(&p) {
        let (i, j, k) = grid.cell_ijk(c);
        let dist = (grid.cell_center(i, j, k) - p).norm();
        if !grid.cell_is_de[c] {
            consider(dist, c, CellRef::Fe(element_of_cell[c]));
        } else if grid.uniform.is_some() {
            let slot = ctx.slot(grid.cell_ply(c) as usize).expect("a DE cell's ply");
            let jl = j as i64 - ctx.cells.plies[slot].base as i64;
            let d = ctx.cells.id(slot, i as i64, jl, k as i64).expect("a DE cell");
            consider(dist, c, CellRef::De(d));
        }
    }
    if grid.uniform.is_none() {
        for d in des_containing(ctx.cells, &p) {
            let dist = (ctx.cells.center(d as usize) - p).norm();
            consider(dist, grid.cell_count() + d as usize, CellRef::De(d));
        }
    }
    best.map(|b| b.2)
}
