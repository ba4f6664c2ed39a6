//! Scene -> discretisation: the cubic cell grid (cell size 2r), split into DE cells (glass inside
//! the DE zone) and FE hexahedra (everything else), the DE/FE interface links, the support
//! blocks, the contact and load points and the probes.
//!
//! The beam occupies [0, L] x [0, H] x [0, W]; cell (i, j, k) spans
//! [i h, (i+1) h] x [j h, (j+1) h] x [k h, (k+1) h], h = 2r. FE nodes sit on the grid points
//! that touch an FE cell; a DE sits at the centre of its cell. Interface faces between a DE
//! cell and an FE cell get the links of the chosen coupling variant.

mod grid;

use crate::contact::{point_stiffness, ContactShape, RigidImpactor, SupportContacts};
use crate::coupling::four_point::FourPointLinks;
use crate::coupling::link_stiffness;
use crate::coupling::surface_center::SurfaceCenterLinks;
use crate::de::{lattice, Bonds};
use crate::fe::{ElementType, HexForces};
use crate::scene::{Coupling, ImpactorShape, Scene, SceneError, Side, SupportMode};
use crate::Vec3;
pub use grid::Grid;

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
    /// Four-point links (empty for the surface-centre variant).
    pub four_point: FourPointLinks,
    /// Surface-centre links (empty for the four-point variant).
    pub surface_center: SurfaceCenterLinks,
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

/// Discretises a scene.
pub fn build(scene: &Scene) -> Result<Mesh, SceneError> {
    scene.validate()?;
    let grid = Grid::new(scene);
    let h = grid.h;
    let r = scene.de_radius;
    let mut mesh = Mesh { cell: h, radius: r, ..Default::default() };

    // --- cells -> FE nodes and elements of the beam
    let mut node_id = vec![u32::MAX; grid.point_count()];
    let mut types: Vec<ElementType> = vec![];
    let type_of = |mat: &crate::scene::Material, types: &mut Vec<ElementType>| -> u16 {
        if let Some(t) = types.iter().position(|t| t.material == *mat) {
            return t as u16;
        }
        types.push(ElementType::new([h, h, h], *mat));
        (types.len() - 1) as u16
    };
    let mut de_id = vec![u32::MAX; grid.cell_count()];
    for c in 0..grid.cell_count() {
        let (i, j, k) = grid.cell_ijk(c);
        let ply = grid.cell_ply[c] as usize;
        if grid.cell_is_de[c] {
            de_id[c] = mesh.de_x.len() as u32;
            let mat = &scene.plies[ply].material;
            mesh.de_x.push(grid.cell_center(i, j, k));
            mesh.de_mass.push(lattice::de_mass(mat, r));
            mesh.de_inertia.push(lattice::de_inertia(mat, r));
            mesh.de_fixed.push(scene.clamp_left_end && i == 0);
            mesh.de_ply.push(ply as u8);
            continue;
        }
        let mat = scene.plies[ply].material;
        let kind = type_of(&mat, &mut types);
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
        let m = types[kind as usize].nodal_mass();
        for &n in &conn {
            mesh.node_mass[n as usize] += m;
        }
        mesh.hexes.nodes.push(conn);
        mesh.hexes.kind.push(kind);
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

    build_bonds(&grid, &de_id, scene, &mut mesh);
    build_links(&grid, &de_id, &node_id, scene, &mut mesh);
    build_supports(&grid, &de_id, &node_id, scene, &mut mesh, &mut types)?;
    mesh.hexes.types = types;
    mesh.hexes.schedule(crate::simd::Isa::detect());
    build_impactor(&grid, &de_id, &node_id, scene, &mut mesh);
    build_patch(&grid, &de_id, &node_id, scene, &mut mesh);
    mesh.probe = point_probe(&grid, &de_id, &node_id, &mesh, Vec3::from(scene.probe));
    mesh.stress_probe = stress_cell(&grid, &de_id, &mesh, Vec3::from(scene.stress_probe));

    mesh.counts.de = mesh.de_x.len();
    mesh.counts.nodes = mesh.node_x.len();
    mesh.counts.bonds = mesh.bonds.len();
    mesh.counts.links = mesh.four_point.len() + mesh.surface_center.len();
    Ok(mesh)
}

/// The 9 "forward" neighbour offsets: 3 faces (kind 1), 6 edges (kind 2).
const FORWARD: [[i64; 3]; 9] =
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 0], [1, 0, 1], [1, 0, -1], [0, 1, 1], [0, 1, -1]];

fn build_bonds(grid: &Grid, de_id: &[u32], scene: &Scene, mesh: &mut Mesh) {
    let r = scene.de_radius;
    let same_ply_de =
        |a: usize, b: Option<usize>| b.is_some_and(|b| grid.cell_is_de[b] && grid.cell_ply[b] == grid.cell_ply[a]);
    for c in 0..grid.cell_count() {
        if !grid.cell_is_de[c] {
            continue;
        }
        let mat = &scene.plies[grid.cell_ply[c] as usize].material;
        let (k1, k2) = (lattice::kind1(mat, r), lattice::kind2(mat, r));
        for (o, off) in FORWARD.iter().enumerate() {
            let nb = grid.neighbour(c, *off);
            if !same_ply_de(c, nb) {
                continue;
            }
            let nb = nb.unwrap();
            let (kn, ks) = if o < 3 {
                // Each edge of the shared face with no diagonal through it (a free surface or a
                // DE/FE interface: the two cells beyond are not DE) leaves this pair without its
                // share of that edge; the face bond takes it over for the strains in the surface
                // plane (see `lattice::surface_compensation`).
                let axis = o;
                let mut missing = 0;
                for d in (0..3).filter(|&d| d != axis) {
                    for sign in [-1i64, 1] {
                        let mut side = [0i64; 3];
                        side[d] = sign;
                        let mut beyond = side;
                        beyond[axis] = 1;
                        if !same_ply_de(c, grid.neighbour(c, side)) && !same_ply_de(c, grid.neighbour(c, beyond)) {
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
                let nz: Vec<usize> = (0..3).filter(|&d| off[d] != 0).collect();
                a[nz[1]] = 0;
                b[nz[0]] = 0;
                let other = same_ply_de(c, grid.neighbour(c, a)) && same_ply_de(c, grid.neighbour(c, b));
                let share = if other { 0.5 } else { 1.0 };
                (k2.normal * share, k2.shear * share)
            };
            let (i, j) = (de_id[c], de_id[nb]);
            mesh.bonds.i.push(i);
            mesh.bonds.j.push(j);
            mesh.bonds.half.push((mesh.de_x[j as usize] - mesh.de_x[i as usize]) * 0.5);
            mesh.bonds.normal.push(kn);
            mesh.bonds.shear.push(ks);
        }
    }
    mesh.bonds.schedule(crate::simd::Isa::detect());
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

fn build_links(grid: &Grid, de_id: &[u32], node_id: &[u32], scene: &Scene, mesh: &mut Mesh) {
    let r = scene.de_radius;
    for c in 0..grid.cell_count() {
        if !grid.cell_is_de[c] {
            continue;
        }
        let (i, j, k) = grid.cell_ijk(c);
        let de_mat = &scene.plies[grid.cell_ply[c] as usize].material;
        let d = de_id[c];
        for axis in 0..3 {
            for dir in [-1i64, 1] {
                let mut off = [0i64; 3];
                off[axis] = dir;
                let Some(nb) = grid.neighbour(c, off) else {
                    continue;
                };
                if grid.cell_is_de[nb] {
                    continue;
                }
                let fe_mat = &scene.plies[grid.cell_ply[nb] as usize].material;
                let kc = link_stiffness(scene.penalty_scale, de_mat, fe_mat, r);
                // the face's 4 corner grid points
                let mut corners = [0usize; 4];
                let mut n = 0;
                for a in 0..2 {
                    for b in 0..2 {
                        let mut p = [i, j, k];
                        p[axis] += (dir > 0) as usize;
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        p[u] += a;
                        p[v] += b;
                        corners[n] = grid.point_index(p[0], p[1], p[2]);
                        n += 1;
                    }
                }
                let center = mesh.de_x[d as usize];
                match scene.coupling {
                    Coupling::FourPoint => {
                        for &p in &corners {
                            mesh.four_point.de.push(d);
                            mesh.four_point.node.push(node_id[p]);
                            mesh.four_point.offset.push(grid.point_position(p) - center);
                            mesh.four_point.stiffness.push(kc);
                        }
                    }
                    Coupling::SurfaceCenter => {
                        let face_center = corners.iter().map(|&p| grid.point_position(p)).sum::<Vec3>() * 0.25;
                        mesh.surface_center.de.push(d);
                        mesh.surface_center.nodes.push(corners.map(|p| node_id[p]));
                        mesh.surface_center.offset.push(face_center - center);
                        mesh.surface_center.stiffness.push(kc);
                    }
                }
            }
        }
    }
}

fn build_supports(
    grid: &Grid,
    de_id: &[u32],
    node_id: &[u32],
    scene: &Scene,
    mesh: &mut Mesh,
    types: &mut Vec<ElementType>,
) -> Result<(), SceneError> {
    let h = grid.h;
    for (si, s) in scene.supports.iter().enumerate() {
        let i0 = (s.x[0] / h).round() as usize;
        let i1 = (s.x[1] / h).round() as usize;
        let beam_j = match s.side {
            Side::Below => 0,
            Side::Above => grid.ny,
        };
        let cell_j = if beam_j == 0 { 0 } else { grid.ny - 1 };
        let touches_de = (i0..i1).any(|i| (0..grid.nz).any(|k| grid.cell_is_de[grid.cell_index(i, cell_j, k)]));
        if touches_de && scene.support_mode == SupportMode::Fixed {
            // a DE has one inverse mass for its three translations: it cannot be fixed in y only
            return Err(SceneError::Invalid {
                scene: scene.name.clone(),
                field: format!("supports[{si}].x"),
                value: format!("[{:e}, {:e}]", s.x[0], s.x[1]),
                unit: "m",
                allowed: "a footprint over FE cells for support_mode = \"fixed\" (use \"contact\" against DE cells)"
                    .into(),
            });
        }
        let beam_mat = &scene.plies[if beam_j == 0 { 0 } else { scene.plies.len() - 1 }].material;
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
                let nyl = (s.height / h).round() as usize;
                let nxl = i1 - i0;
                let base_y = match s.side {
                    Side::Below => -s.height,
                    Side::Above => grid.ny as f64 * h,
                };
                let kind = match types.iter().position(|t| t.material == scene.support_material) {
                    Some(t) => t as u16,
                    None => {
                        types.push(ElementType::new([h, h, h], scene.support_material));
                        (types.len() - 1) as u16
                    }
                };
                let first = mesh.node_x.len() as u32;
                let local = |a: usize, b: usize, c: usize| first + ((a * (nyl + 1) + b) * (grid.nz + 1) + c) as u32;
                for a in 0..=nxl {
                    for b in 0..=nyl {
                        for c in 0..=grid.nz {
                            mesh.node_x.push(Vec3::new((i0 + a) as f64 * h, base_y + b as f64 * h, c as f64 * h));
                            mesh.node_mass.push(0.0);
                            let far = match s.side {
                                Side::Below => b == 0,
                                Side::Above => b == nyl,
                            };
                            mesh.node_fixed.push([far; 3]);
                        }
                    }
                }
                let m = types[kind as usize].nodal_mass();
                for a in 0..nxl {
                    for b in 0..nyl {
                        for c in 0..grid.nz {
                            let mut conn = [0u32; 8];
                            for (q, sg) in crate::fe::incompatible_modes::NODE_SIGNS.iter().enumerate() {
                                conn[q] = local(
                                    a + (sg[0] > 0.0) as usize,
                                    b + (sg[1] > 0.0) as usize,
                                    c + (sg[2] > 0.0) as usize,
                                );
                            }
                            for &n in &conn {
                                mesh.node_mass[n as usize] += m;
                            }
                            mesh.hexes.nodes.push(conn);
                            mesh.hexes.kind.push(kind);
                            mesh.counts.support_fe += 1;
                        }
                    }
                }
                mesh.supports.radius = scene.de_radius;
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
                        // the cell beyond is FE, to the DE where it is DE
                        let mut fe_quarters = 0;
                        for qa in [a.wrapping_sub(1), a] {
                            for qc in [c.wrapping_sub(1), c] {
                                if qa >= nxl || qc >= grid.nz {
                                    continue;
                                }
                                let cell = grid.cell_index(i0 + qa, cell_j, qc);
                                if grid.cell_is_de[cell] {
                                    mesh.supports.de_node.push(support_node);
                                    mesh.supports.de.push(de_id[cell]);
                                    mesh.supports.de_side.push(side);
                                    mesh.supports.de_stiffness.push(quarter);
                                } else {
                                    fe_quarters += 1;
                                }
                            }
                        }
                        if fe_quarters == 0 {
                            continue;
                        }
                        let k =
                            point_stiffness(scene.contact_stiffness_scale, e_min, fe_quarters as f64 * 0.25 * h * h, h);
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

fn build_impactor(grid: &Grid, de_id: &[u32], node_id: &[u32], scene: &Scene, mesh: &mut Mesh) {
    let Some(imp) = &scene.impactor else { return };
    let h = grid.h;
    let top = grid.ny as f64 * h;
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
            // every surface patch whose centre is within R of the sphere's axis may be touched
            let cx = imp.center_x;
            (
                ContactShape::Sphere { radius, x: cx, z: zc },
                Box::new(move |x0, wx, z0, wz| {
                    let (dx, dz) = (x0 + 0.5 * wx - cx, z0 + 0.5 * wz - zc);
                    if dx * dx + dz * dz < radius * radius {
                        wx * wz
                    } else {
                        0.0
                    }
                }),
            )
        }
    };
    let ply = &scene.plies[scene.plies.len() - 1].material;
    let e_min = ply.youngs_modulus.min(crate::scene::Material::IMPACTOR.youngs_modulus);
    let mut node_area = vec![0.0; mesh.node_x.len()];
    let mut out = RigidImpactor {
        shape,
        mass: imp.mass,
        initial_bottom: top + imp.gap,
        bottom: top + imp.gap,
        velocity: imp.initial_velocity,
        radius: scene.de_radius,
        ..Default::default()
    };
    let j = grid.ny - 1;
    for i in 0..grid.nx {
        for k in 0..grid.nz {
            let (x0, z0) = (i as f64 * h, k as f64 * h);
            let c = grid.cell_index(i, j, k);
            if grid.cell_is_de[c] {
                let a = touch(x0, h, z0, h);
                if a > 0.0 {
                    out.des.push(de_id[c]);
                    out.de_stiffness.push(point_stiffness(scene.contact_stiffness_scale, e_min, a, h));
                }
            } else {
                // each quarter of the FE top face goes to its corner node
                for a in 0..2 {
                    for b in 0..2 {
                        let qx = x0 + 0.5 * h * a as f64;
                        let qz = z0 + 0.5 * h * b as f64;
                        let area = touch(qx, 0.5 * h, qz, 0.5 * h);
                        if area > 0.0 {
                            let n = node_id[grid.point_index(i + a, grid.ny, k + b)];
                            node_area[n as usize] += area;
                        }
                    }
                }
            }
        }
    }
    for (n, &a) in node_area.iter().enumerate() {
        if a > 0.0 {
            out.nodes.push(n as u32);
            out.node_stiffness.push(point_stiffness(scene.contact_stiffness_scale, e_min, a, h));
        }
    }
    mesh.impactor = Some(out);
}

fn build_patch(grid: &Grid, de_id: &[u32], node_id: &[u32], scene: &Scene, mesh: &mut Mesh) {
    let Some(p) = &scene.force_patch else { return };
    let h = grid.h;
    let s = p.x / h;
    let i0 = (s.floor() as usize).min(grid.nx - 1);
    let t = s - i0 as f64; // position within cell i0
    let j = grid.ny - 1;
    let w = scene.width;
    let mut node_share = vec![0.0; mesh.node_x.len()];
    for k in 0..grid.nz {
        let c = grid.cell_index(i0, j, k);
        let zshare = h / w;
        if grid.cell_is_de[c] {
            mesh.patch_des.push((de_id[c], zshare));
        } else {
            for (a, wa) in [(0usize, 1.0 - t), (1, t)] {
                for b in 0..2 {
                    let n = node_id[grid.point_index(i0 + a, grid.ny, k + b)];
                    node_share[n as usize] += wa * 0.5 * zshare;
                }
            }
        }
    }
    for (n, &sh) in node_share.iter().enumerate() {
        if sh > 0.0 {
            mesh.patch_nodes.push((n as u32, sh));
        }
    }
}

fn point_probe(grid: &Grid, de_id: &[u32], node_id: &[u32], mesh: &Mesh, p: Vec3) -> PointProbe {
    let mut probe = PointProbe { position: p, ..Default::default() };
    let cells = grid.cells_containing(&p);
    if let Some(&c) = cells.iter().find(|&&c| !grid.cell_is_de[c]) {
        let (i, j, k) = grid.cell_ijk(c);
        let origin = grid.point_position(grid.point_index(i, j, k));
        let t = (p - origin) / grid.h;
        for a in 0..2 {
            for b in 0..2 {
                for cc in 0..2 {
                    let w = (if a == 0 { 1.0 - t.x } else { t.x })
                        * (if b == 0 { 1.0 - t.y } else { t.y })
                        * (if cc == 0 { 1.0 - t.z } else { t.z });
                    if w > 1e-12 {
                        probe.nodes.push((node_id[grid.point_index(i + a, j + b, k + cc)], w));
                    }
                }
            }
        }
    } else {
        let des: Vec<usize> = cells.iter().copied().filter(|&c| grid.cell_is_de[c]).collect();
        for &c in &des {
            let d = de_id[c];
            probe.des.push((d, p - mesh.de_x[d as usize], 1.0 / des.len() as f64));
        }
    }
    probe
}

fn stress_cell(grid: &Grid, de_id: &[u32], mesh: &Mesh, p: Vec3) -> Option<CellRef> {
    let cells = grid.cells_containing(&p);
    let best = cells.into_iter().min_by(|&a, &b| {
        let (ia, ja, ka) = grid.cell_ijk(a);
        let (ib, jb, kb) = grid.cell_ijk(b);
        let da = (grid.cell_center(ia, ja, ka) - p).norm();
        let db = (grid.cell_center(ib, jb, kb) - p).norm();
        da.partial_cmp(&db).unwrap().then(a.cmp(&b))
    })?;
    if grid.cell_is_de[best] {
        return Some(CellRef::De(de_id[best]));
    }
    // FE element index: elements are numbered in cell order over the FE cells
    let e = (0..best).filter(|&c| !grid.cell_is_de[c]).count();
    debug_assert!(e < mesh.hexes.len());
    Some(CellRef::Fe(e as u32))
}
