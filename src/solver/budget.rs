//! What a run costs, known before it runs: the memory a scene's model needs (estimated from the
//! scene alone, before anything is allocated), the floor below which the stable step is refused,
//! and the wall time per simulated second, estimated from the element counts, the step and the
//! measured single-thread cost of each kernel. The FMU refuses a scene above its memory limit
//! and logs a warning for one above [`COST_WARNING`] at initialisation; it refuses a communication
//! step estimated to take more than [`MAX_STEP_WALL`].

use super::Model;
use crate::mesh::estimate::{graded_item_counts, item_counts};
use crate::scene::Scene;

/// The smallest internal step a model may have, s: 0.1 ns, 10^10 steps per simulated second.
/// Every preset steps at 10^-8 s or more; a step below this comes from a parameter out of any
/// physical range (a penalty or contact stiffness 10^6 times too stiff, a density 10^6 times too
/// low, a safety factor of 10^-3) and would make a communication step of 1 ms take 10^7 steps.
pub const MIN_STEP: f64 = 1e-10;

/// Estimated cost (wall seconds per simulated second) above which the FMU warns at
/// initialisation: 100 s per simulated millisecond.
pub const COST_WARNING: f64 = 1e5;

/// The most wall time, on one core, that one communication step may be estimated to take, s
/// (11.6 days): a longer step is refused before it starts, since no host waits that long for a
/// call to return. A 15 ms step of the windshield preset at `converged` is estimated at about
/// 4e4 s.
pub const MAX_STEP_WALL: f64 = 1e6;

/// Measured single-thread cost of one item in one step, s, by instruction set: the stage times
/// of the default scene (three-point bending at r = 0.5 mm: 28,800 hexahedra in full blocks,
/// 12,000 DE, 98,180 bonds, 1,600 links, 34,012 nodes) stepped on one thread, `cargo run
/// --release --example thread_scaling -- --threads 1` (with `LAMINATED_GLASS_ISA=baseline` for
/// that row; `cargo bench --bench kernels` measures the kernels alone), and of an FE-only plate
/// for the node update. The AVX-512 row was measured on the project's earlier 2-core machine,
/// the AVX2 and baseline rows on the current one (AVX2 only), whose speed varies by some 30% over
/// an hour (the same command gave an FE stage of 2.05 and 3.03 ms per step 40 minutes apart:
/// the figures are of its quieter times); the study `examples/accuracy_cost` sets the estimate
/// beside the measured cost of every point.
pub mod kernel_cost {
    use crate::exec::simd::Isa;

    /// The costs of one instruction set, s per item and step.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct KernelCosts {
        /// One lane of a block of hexahedra (a block of one kind holds up to L elements, and a
        /// partly filled block costs as much as a full one: graded meshes fill 5-6 of 8).
        pub fe_lane: f64,
        /// One hexahedron of a visco-hyperelastic ply (the scalar law, [`crate::material::visco_hyperelastic`]).
        pub visco_element: f64,
        /// One DE bond, elastic.
        pub bond: f64,
        /// What fracture adds per bond (its state, the onset criterion, the cohesive law, the
        /// contact of broken neighbours): the fracture preset's bond stage against the elastic
        /// one's, before any bond has broken.
        pub fracture_bond: f64,
        /// One DE/FE link.
        pub link: f64,
        /// The velocity and position update of one FE node.
        pub node: f64,
        /// The velocity, position and rotation update of one DE.
        pub de: f64,
        /// One candidate face of the FE glass's crack check (with its share of the glass
        /// hexahedra's corner stresses and, at the interface, of the interlayer's nodal forces),
        /// per check ([`crate::solver::face_cracks`]).
        pub face_check: f64,
        /// One cracked face's four corners (their cohesive law and contact), per step.
        pub cracked_face: f64,
    }

    /// AVX-512 (8 lanes), on the earlier machine.
    pub const AVX512: KernelCosts = KernelCosts {
        fe_lane: 27e-9,
        visco_element: VISCO_ELEMENT,
        bond: 6e-9,
        // not measured at AVX-512: the AVX2 figure
        fracture_bond: 28e-9,
        link: 7e-9,
        node: 4e-9,
        de: 22e-9,
        face_check: FACE_CHECK,
        cracked_face: CRACKED_FACE,
    };
    /// AVX2 (4 lanes).
    pub const AVX2: KernelCosts = KernelCosts {
        fe_lane: 71e-9,
        visco_element: VISCO_ELEMENT,
        bond: 14.7e-9,
        fracture_bond: 28e-9,
        link: 10.6e-9,
        node: 3.6e-9,
        de: 37e-9,
        face_check: FACE_CHECK,
        cracked_face: CRACKED_FACE,
    };
    /// Baseline (2 lanes).
    pub const BASELINE: KernelCosts = KernelCosts {
        fe_lane: 82.6e-9,
        visco_element: VISCO_ELEMENT,
        bond: 25.5e-9,
        fracture_bond: 25e-9,
        link: 11.2e-9,
        node: 3.6e-9,
        de: 40e-9,
        face_check: FACE_CHECK,
        cracked_face: CRACKED_FACE,
    };
    /// A visco-hyperelastic element, whatever the instruction set (the law is scalar): the
    /// laminated beam's 8,000 PVB elements with a two-term Prony series against the elastic
    /// PVB, on one thread at AVX2 (FE stage 4.72 against 2.15 ms per step).
    const VISCO_ELEMENT: f64 = 0.39e-6;
    /// A candidate face of the crack check, whatever the instruction set (scalar): the windshield
    /// preset at balanced, 3 ms in (26,576 candidates, 7,809 cracked), one thread, `cargo run
    /// --release --example stage_costs -- --accuracy balanced --at 3e-3` (56.3 ns; at draft,
    /// 3,380 candidates whose nodes fit the cache better, 37.5 ns).
    const FACE_CHECK: f64 = 56e-9;
    /// A cracked face's corners per step, scalar: the same run (455 ns; 218 ns at draft). Since
    /// spent corners skip the law and the penalty, the same command gave 187.8 ns, in an hour
    /// when the box kernel too ran 1.6x faster (61.7 against 101.2 ns per lane): the constants stay
    /// those of the hour the whole-pulse runs they are checked against were measured in.
    const CRACKED_FACE: f64 = 455e-9;

    /// The costs of `isa`'s kernels.
    pub fn of(isa: Isa) -> KernelCosts {
        match isa {
            Isa::Avx512 => AVX512,
            Isa::Avx2 => AVX2,
            Isa::Baseline => BASELINE,
        }
    }
}

/// The share of its candidate faces a run that cracks its FE glass is assumed to have cracked, on
/// the mean over the run, for the cost estimate: `windshield_headform`'s (at draft 2,384 of 3,380
/// by the end of the pulse and 1,500 by 3 ms, at balanced 16,255 of 26,576 and 7,809 by 3 ms). A
/// scene whose cracks stay local costs less than estimated by up to that share of the faces'
/// part.
pub const EXPECTED_CRACKED: f64 = 0.5;

/// Memory of a model, bytes per item: the state arrays of the solver, the discretisation's
/// lists, and what the builder holds at once (its grid maps and the mesh moved into the model),
/// from the sizes of the arrays in [`Model`] and [`crate::mesh::Mesh`]; checked against the
/// heap's peak by `tests/budget.rs`.
pub mod item_bytes {
    /// An FE node: 4 vectors and an inverse mass in the model, position, mass and fixity in the mesh.
    pub const NODE: f64 = 4.0 * 24.0 + 8.0 + 24.0 + 24.0 + 8.0 + 3.0 + 9.0;
    /// A hexahedron: 8 node indices and its kind.
    pub const HEX: f64 = 34.0;
    /// A DE: 6 vectors, quaternion, rotation matrix, 4 scalars, bond list start, and the bond
    /// kernel's 18 struct-of-arrays components.
    pub const DE: f64 = 6.0 * 24.0 + 32.0 + 72.0 + 32.0 + 4.0 + 24.0 + 18.0 * 8.0;
    /// A DE bond (kinds 1 and 2, 9 per interior DE): indices, half vector, stiffnesses, two
    /// bond-list entries, and its lane of the kernel's schedule (bond, DEs and stiffnesses, 28
    /// bytes, over a lane use of 0.85-0.93, and an eighth of a 32-byte block).
    pub const BOND: f64 = 8.0 + 24.0 + 16.0 + 8.0 + 28.0 / 0.85 + 4.0;
    /// What fracture adds per bond: state, history, onset data, contact rest length and the
    /// reserved lists (measured: 140 B per bond between the elastic and the fracture preset),
    /// and each bond's strength, flaw flag and the reserved list's strength at onset
    /// ([`crate::solver::glass_strength`]: 17 B).
    pub const FRACTURE_BOND: f64 = 140.0 + 17.0;
    /// What subcritical growth adds per bond: its strength and onset stretch as they fall.
    pub const GROWTH_BOND: f64 = 16.0;
    /// A cell of the builder's grid (ply, DE flag, node and DE maps).
    pub const CELL: f64 = 1.0 + 1.0 + 4.0 + 4.0;
    /// An element kind: its constants (1,872 bytes: the 12 x 12 hourglass stiffness, its 24
    /// non-zeros, gradients, gammas, material, the pointer to a visco-hyperelastic law), its
    /// entry in the builder's map and the 24 x 24 stiffness the stable-step bound assembles per
    /// kind while the model is built (an interlayer's law, 168 bytes, is boxed: one or a few
    /// per scene).
    pub const ELEMENT_KIND: f64 = 1872.0 + 64.0 + 24.0 * 24.0 * 8.0;
    /// What a hexahedron of a visco-hyperelastic interlayer adds: its history (9 matrices of 3 x 3
    /// f64 and its torn flag, padded to 8 bytes), its strain and overstress at the last commit
    /// and the two of the evaluation scratch, and the scratch's tearing (an `Option<f64>`).
    pub const VISCO_HEX: f64 = (9.0 + 4.0) * 72.0 + 8.0 + 16.0;
    /// A link to an FE face point: DE, four nodes and weights, offset, stiffness.
    pub const FACE_LINK: f64 = 4.0 + 16.0 + 32.0 + 24.0 + 8.0;
    /// What multi-rate stepping adds per hexahedron: its connectivity and kind in one of the two
    /// sets, and its lanes in that set's schedule (32 bytes over a lane use of 0.5 at worst).
    pub const MULTI_RATE_HEX: f64 = 34.0 + 32.0 / 0.5;
    /// What it adds per FE node: the far field's forces, and the Lanczos iteration's position,
    /// force and three vectors of 3 dofs at initialisation.
    pub const MULTI_RATE_NODE: f64 = 24.0 + 2.0 * 24.0 + 3.0 * 24.0;
    /// What the FE glass's crack faces add per hexahedron in a scene with fracture
    /// ([`crate::solver::face_cracks`]): its nodes before any split, lanes and far-field home,
    /// glass and ply flags, the check's corner stresses (128 bytes), 1.5 candidate faces of 64
    /// bytes with their map entry, onset time, strength and flaw flag, and the lane index's
    /// scratch at the build.
    pub const FACE_CRACK_HEX: f64 = 32.0 + 28.0 + 8.0 + 2.0 + 128.0 + 1.5 * (64.0 + 32.0 + 8.0 + 9.0) + 56.0;
    /// What they add per FE node: its hexahedra (8 indices), origin, busy and pinned flags.
    pub const FACE_CRACK_NODE: f64 = 32.0 + 4.0 + 2.0;
    /// Factor for vectors grown by pushing (capacity up to twice the length).
    pub const GROWTH: f64 = 2.0;
}

/// What a scene with an `fe_mesh` needs beyond its counts, bytes: its element kinds (at most
/// one per distinct in-plane width pair and ply layer: graded sizes repeat only by symmetry) and
/// the face-point links of its zone's boundary faces (four per DE face, at most).
fn graded_extra_bytes(scene: &Scene, (xs, zs): &(Vec<f64>, Vec<f64>)) -> f64 {
    use item_bytes::*;
    let distinct = |lines: &[f64]| {
        let mut w: Vec<u64> = lines.windows(2).map(|p| (p[1] - p[0]).to_bits()).collect();
        w.sort_unstable();
        w.dedup();
        w.len() as f64
    };
    let kinds = distinct(xs) * distinct(zs) * (scene.plies.len() + scene.supports.len()) as f64;
    let mut faces = 0.0;
    if let Some(z) = scene.lattice_zone() {
        let h = scene.cell_size();
        let (nx, nz) = ((z.max[0] - z.min[0]) / h, (z.max[2] - z.min[2]) / h);
        for p in scene.de_plies() {
            let nj = (scene.plies[p].thickness / h).round();
            faces += 2.0 * (nx * nz + (nx + nz) * nj);
        }
    }
    kinds * ELEMENT_KIND + 4.0 * faces * FACE_LINK
}

/// Memory the model of `scene` needs, bytes: an upper estimate before anything is allocated.
pub fn memory_estimate(scene: &Scene) -> f64 {
    use item_bytes::*;
    // a graded mesh's lines once, for its counts and its extra bytes
    let ((cells, nodes, de), extra) = match &scene.fe_mesh {
        None => (item_counts(scene), 0.0),
        Some(fe) => {
            let lines = crate::mesh::grid::in_plane_lines(scene, fe);
            (graded_item_counts(scene, &lines, fe), graded_extra_bytes(scene, &lines))
        }
    };
    let growth = scene.fracture.surface_strength.is_some_and(|s| s.crack_growth.is_some());
    let bond = BOND + if scene.fracture.enabled { FRACTURE_BOND + if growth { GROWTH_BOND } else { 0.0 } } else { 0.0 };
    // multi-rate: the hexahedra once more in two sets with their schedules, the far field's
    // force array and the Lanczos vectors of the hexahedra's own limit
    let far = if scene.multi_rate.max_ratio > 1 { cells * MULTI_RATE_HEX + nodes * MULTI_RATE_NODE } else { 0.0 };
    // the visco-hyperelastic plies' share of the cells (by thickness: every cell column spans
    // every ply)
    let visco_thickness: f64 = scene.plies.iter().filter(|p| p.visco_hyperelastic.is_some()).map(|p| p.thickness).sum();
    let visco = cells * visco_thickness / scene.thickness().max(f64::MIN_POSITIVE) * VISCO_HEX;
    let fr = &scene.fracture;
    let cracks = if fr.enabled || fr.fe_glass { cells * FACE_CRACK_HEX + nodes * FACE_CRACK_NODE } else { 0.0 };
    GROWTH * (nodes * NODE + cells * HEX + de * (DE + 9.0 * bond) + extra + far + visco + cracks) + cells * CELL
}

impl Model {
    /// Estimated wall seconds per simulated second on one core: the kernel costs of
    /// [`kernel_cost`] for the instruction set the kernels run at, times what they process per
    /// step (the hexahedra's blocks, lanes included, the far field's at its rate; the
    /// visco-hyperelastic elements; bonds, links, nodes and DEs), divided by the step.
    pub fn estimated_cost(&self) -> f64 {
        let isa = self.disc.hexes.schedule.isa.unwrap_or_else(crate::exec::simd::Isa::detect);
        let k = kernel_cost::of(isa);
        let lanes = isa.lanes() as f64;
        let fe = |h: &crate::fe::HexForces| {
            h.schedule.kind.len() as f64 * lanes * k.fe_lane + h.visco.len() as f64 * k.visco_element
        };
        let hexes = match &self.disc.far_field {
            // the visco-hyperelastic elements are in neither set: they step at the fine rate
            Some(ff) => {
                fe(&ff.fine) + fe(&ff.coarse) / ff.ratio as f64 + self.disc.hexes.visco.len() as f64 * k.visco_element
            }
            None => fe(&self.disc.hexes),
        };
        let c = &self.disc.counts;
        let bond = k.bond + if self.state.fracture.is_some() { k.fracture_bond } else { 0.0 };
        // the crack check every `check_every` steps over all candidates, and the cracked faces:
        // those so far, or where cracks are inserted at least EXPECTED_CRACKED of the candidates
        // (the run's mean, which the estimate before the run cannot know; docs/accuracy-cost.md)
        let faces = match (&self.disc.faces, &self.state.face_cracks) {
            (Some(t), Some(fc)) => {
                let n = t.faces.len() as f64;
                let expected = if fc.insert { EXPECTED_CRACKED * n } else { 0.0 };
                n * k.face_check / fc.check_every.max(1) as f64 + (fc.order.len() as f64).max(expected) * k.cracked_face
            }
            _ => 0.0,
        };
        let per_step = hexes
            + c.bonds as f64 * bond
            + c.links as f64 * k.link
            + c.nodes as f64 * k.node
            + c.de as f64 * k.de
            + faces;
        per_step / self.dt
    }
}
