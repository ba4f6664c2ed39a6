//! The rectilinear FE grid of the body: node lines xs, ys, zs, the ply of each layer of cells,
//! and which cells the DE lattice replaces.
//!
//! Without an `fe_mesh` the grid is the uniform one of cubes of side h = 2r that the DE lattice
//! shares (every length a multiple of 2r; DE cells are the glass cells whose centre lies in the
//! DE zone). With one, each ply is meshed through its thickness in its own layers and the
//! in-plane lines are graded ([`super::grading`]) with the DE zone's sides among them, so the
//! zone is a box of whole FE cells of its glass plies, which the lattice replaces.

use super::grading::AxisGrading;
use crate::scene::{FeMesh, Scene};
use crate::Vec3;

/// The FE cell grid: nx x ny x nz boxes between the node lines.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Node lines along x, m.
    pub xs: Vec<f64>,
    /// Node lines along y (ply interfaces among them), m.
    pub ys: Vec<f64>,
    /// Node lines along z, m.
    pub zs: Vec<f64>,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cells along z.
    pub nz: usize,
    /// Ply of each layer of cells (index j).
    pub layer_ply: Vec<u16>,
    /// Whether each cell is replaced by DEs.
    pub cell_is_de: Vec<bool>,
    /// The cell size h = 2r of the uniform grid (no `fe_mesh`), whose positions are the exact
    /// multiples i h.
    pub uniform: Option<f64>,
}

impl Grid {
    /// The grid of a validated scene.
    pub fn new(scene: &Scene) -> Grid {
        match &scene.fe_mesh {
            None => Grid::uniform(scene),
            Some(fe) => Grid::graded(scene, fe),
        }
    }

    fn uniform(scene: &Scene) -> Grid {
        let h = scene.cell_size();
        let n = |len: f64| (len / h).round() as usize;
        let (nx, nz) = (n(scene.length), n(scene.width));
        let mut layer_ply = vec![];
        for (p, ply) in scene.plies.iter().enumerate() {
            layer_ply.extend(std::iter::repeat_n(p as u16, n(ply.thickness)));
        }
        let ny = layer_ply.len();
        let lines = |n: usize| (0..=n).map(|i| i as f64 * h).collect::<Vec<f64>>();
        let mut g = Grid {
            xs: lines(nx),
            ys: lines(ny),
            zs: lines(nz),
            nx,
            ny,
            nz,
            layer_ply,
            cell_is_de: vec![false; nx * ny * nz],
            uniform: Some(h),
        };
        let tol = 1e-9 * h;
        let boxes = scene.de_boxes();
        for c in 0..g.cell_count() {
            let (i, j, k) = g.cell_ijk(c);
            let glass = scene.plies[g.layer_ply[j] as usize].glass;
            let center = g.cell_center(i, j, k);
            g.cell_is_de[c] = glass
                && boxes.iter().any(|b| (0..3).all(|d| center[d] >= b.min[d] - tol && center[d] < b.max[d] - tol));
        }
        g
    }

    fn graded(scene: &Scene, fe: &FeMesh) -> Grid {
        let (xs, zs) = in_plane_lines(scene, fe);
        let mut ys = vec![0.0];
        let mut layer_ply = vec![];
        let mut y0 = 0.0;
        for (p, ply) in scene.plies.iter().enumerate() {
            let n = scene.fe_layers(fe, p) as usize;
            ys.extend(
                (1..=n).map(|j| if j == n { y0 + ply.thickness } else { y0 + ply.thickness * j as f64 / n as f64 }),
            );
            layer_ply.extend(std::iter::repeat_n(p as u16, n));
            y0 += ply.thickness;
        }
        let (nx, ny, nz) = (xs.len() - 1, ys.len() - 1, zs.len() - 1);
        let mut g = Grid { xs, ys, zs, nx, ny, nz, layer_ply, cell_is_de: vec![false; nx * ny * nz], uniform: None };
        if let Some(zone) = scene.lattice_zone() {
            let de_plies = scene.de_plies();
            for c in 0..g.cell_count() {
                let (i, j, k) = g.cell_ijk(c);
                let center = g.cell_center(i, j, k);
                let inside = |d: usize| center[d] > zone.min[d] && center[d] < zone.max[d];
                g.cell_is_de[c] = de_plies.contains(&(g.layer_ply[j] as usize)) && inside(0) && inside(2);
            }
        }
        g
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.nx * self.ny * self.nz
    }

    /// Number of grid points.
    pub fn point_count(&self) -> usize {
        (self.nx + 1) * (self.ny + 1) * (self.nz + 1)
    }

    /// Cell index of (i, j, k) (z fastest, then y, then x).
    pub fn cell_index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.ny + j) * self.nz + k
    }

    /// (i, j, k) of a cell index.
    pub fn cell_ijk(&self, c: usize) -> (usize, usize, usize) {
        (c / (self.ny * self.nz), (c / self.nz) % self.ny, c % self.nz)
    }

    /// Ply of cell `c`.
    pub fn cell_ply(&self, c: usize) -> u16 {
        self.layer_ply[(c / self.nz) % self.ny]
    }

    /// Grid point index of (i, j, k).
    pub fn point_index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * (self.ny + 1) + j) * (self.nz + 1) + k
    }

    /// Reference position of a grid point, m.
    pub fn point_position(&self, p: usize) -> Vec3 {
        let k = p % (self.nz + 1);
        let j = (p / (self.nz + 1)) % (self.ny + 1);
        let i = p / ((self.ny + 1) * (self.nz + 1));
        Vec3::new(self.xs[i], self.ys[j], self.zs[k])
    }

    /// Centre of cell (i, j, k), m.
    pub fn cell_center(&self, i: usize, j: usize, k: usize) -> Vec3 {
        match self.uniform {
            Some(h) => Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * h,
            None => Vec3::new(
                0.5 * (self.xs[i] + self.xs[i + 1]),
                0.5 * (self.ys[j] + self.ys[j + 1]),
                0.5 * (self.zs[k] + self.zs[k + 1]),
            ),
        }
    }

    /// Edge lengths (x, y, z) of cell (i, j, k), m.
    pub fn cell_size(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        match self.uniform {
            Some(h) => [h; 3],
            None => [self.xs[i + 1] - self.xs[i], self.ys[j + 1] - self.ys[j], self.zs[k + 1] - self.zs[k]],
        }
    }

    /// The cell at offset `off` from `c`, if inside the grid.
    pub fn neighbour(&self, c: usize, off: [i64; 3]) -> Option<usize> {
        let (i, j, k) = self.cell_ijk(c);
        let (i, j, k) = (i as i64 + off[0], j as i64 + off[1], k as i64 + off[2]);
        if i < 0 || j < 0 || k < 0 || i >= self.nx as i64 || j >= self.ny as i64 || k >= self.nz as i64 {
            return None;
        }
        Some(self.cell_index(i as usize, j as usize, k as usize))
    }

    /// The cell whose open box contains `p` (a point off every node line), if inside the grid.
    pub fn locate(&self, p: &Vec3) -> Option<usize> {
        let find = |lines: &[f64], v: f64| {
            let i = lines.partition_point(|&l| l <= v);
            (i >= 1 && i < lines.len()).then(|| i - 1)
        };
        Some(self.cell_index(find(&self.xs, p.x)?, find(&self.ys, p.y)?, find(&self.zs, p.z)?))
    }

    /// Cells whose closed box contains `p` (up to 8 at a grid point), with a tolerance of 1e-9
    /// of the smallest cell.
    pub fn cells_containing(&self, p: &Vec3) -> Vec<usize> {
        let range = |lines: &[f64], v: f64| -> Vec<usize> {
            let tol = 1e-9 * lines.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
            (0..lines.len() - 1).filter(|&c| v >= lines[c] - tol && v <= lines[c + 1] + tol).collect()
        };
        let mut out = vec![];
        for i in range(&self.xs, p.x) {
            for j in range(&self.ys, p.y) {
                for k in range(&self.zs, p.z) {
                    out.push(self.cell_index(i, j, k));
                }
            }
        }
        out
    }
}

/// The graded node lines along x and z of an `fe_mesh` scene.
pub fn in_plane_lines(scene: &Scene, fe: &FeMesh) -> (Vec<f64>, Vec<f64>) {
    let t = scene.thickness();
    let size = fe.fine_size.unwrap_or(scene.cell_size());
    let margin = fe.fine_margin.unwrap_or(t);
    let max = scene.max_fe_size(fe).max(size);
    // the fine interval: around the DE zone and the impact footprint
    let mut fine = [[f64::INFINITY, f64::NEG_INFINITY]; 2];
    let mut lines = [vec![], vec![]];
    let cover = |fine: &mut [[f64; 2]; 2], d: usize, lo: f64, hi: f64| {
        fine[d][0] = fine[d][0].min(lo);
        fine[d][1] = fine[d][1].max(hi);
    };
    let mut size = size;
    if let Some(z) = scene.lattice_zone() {
        // fine elements of m lattice cells on lattice lines from the zone's sides, through it
        // and a whole number of them beyond
        let h = scene.cell_size();
        let m = (size / h).round().max(1.0);
        size = m * h;
        let beyond = (margin / size - 1e-9).ceil();
        for (d, axis) in [(0, 0), (1, 2)] {
            let (lo, hi) = (z.min[axis], z.max[axis]);
            let n = ((hi - lo) / size - 1e-9).ceil() as usize;
            lines[d].extend((0..n).map(|k| lo + k as f64 * size));
            lines[d].push(hi);
            for k in 1..=beyond as usize {
                lines[d].extend([lo - k as f64 * size, hi + k as f64 * size]);
            }
            cover(&mut fine, d, lo - beyond * size, hi + beyond * size);
        }
    }
    if let Some(imp) = &scene.impactor {
        let (ax, az) = imp.half_footprint();
        let zc = imp.z(scene.width);
        cover(&mut fine, 0, imp.center_x - ax - margin, imp.center_x + ax + margin);
        cover(&mut fine, 1, zc - az - margin, zc + az + margin);
    }
    if let Some(p) = &scene.force_patch {
        let (ax, az) = p.half_footprint(scene.width);
        let zc = p.z(scene.width);
        cover(&mut fine, 0, p.x - ax - margin, p.x + ax + margin);
        cover(&mut fine, 1, zc - az - margin, zc + az + margin);
    }
    for s in &scene.supports {
        lines[0].extend(s.x);
        cover(&mut fine, 0, s.x[0] - margin, s.x[1] + margin);
    }
    let axis = |d: usize, length: f64| {
        let f = if fine[d][0] <= fine[d][1] { fine[d] } else { [0.5 * length; 2] };
        AxisGrading { length, fine: f, lines: lines[d].clone(), size, growth: fe.growth, max }.coordinates()
    };
    (axis(0, scene.length), axis(1, scene.width))
}
