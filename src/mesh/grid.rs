//! The structured cell grid of the beam and which cells are DE.

use crate::scene::Scene;
use crate::Vec3;

/// Cell grid of the beam: nx x ny x nz cells of size h.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Cell size 2r, m.
    pub h: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cells along z.
    pub nz: usize,
    /// Ply of each cell.
    pub cell_ply: Vec<u16>,
    /// Whether each cell is a DE.
    pub cell_is_de: Vec<bool>,
}

impl Grid {
    /// The grid of a validated scene.
    pub fn new(scene: &Scene) -> Grid {
        let h = scene.cell_size();
        let n = |len: f64| (len / h).round() as usize;
        let (nx, nz) = (n(scene.length), n(scene.width));
        let mut ply_of_layer = vec![];
        for (p, ply) in scene.plies.iter().enumerate() {
            ply_of_layer.extend(std::iter::repeat_n(p as u16, n(ply.thickness)));
        }
        let ny = ply_of_layer.len();
        let mut g = Grid { h, nx, ny, nz, cell_ply: vec![0; nx * ny * nz], cell_is_de: vec![false; nx * ny * nz] };
        let tol = 1e-9 * h;
        let boxes = scene.de_boxes();
        for c in 0..g.cell_count() {
            let (i, j, k) = g.cell_ijk(c);
            let ply = ply_of_layer[j];
            g.cell_ply[c] = ply;
            let glass = scene.plies[ply as usize].glass;
            let center = g.cell_center(i, j, k);
            g.cell_is_de[c] = glass
                && boxes.iter().any(|b| (0..3).all(|d| center[d] >= b.min[d] - tol && center[d] < b.max[d] - tol));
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

    /// Grid point index of (i, j, k).
    pub fn point_index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * (self.ny + 1) + j) * (self.nz + 1) + k
    }

    /// Reference position of a grid point, m.
    pub fn point_position(&self, p: usize) -> Vec3 {
        let k = p % (self.nz + 1);
        let j = (p / (self.nz + 1)) % (self.ny + 1);
        let i = p / ((self.ny + 1) * (self.nz + 1));
        Vec3::new(i as f64, j as f64, k as f64) * self.h
    }

    /// Centre of cell (i, j, k), m.
    pub fn cell_center(&self, i: usize, j: usize, k: usize) -> Vec3 {
        Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * self.h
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

    /// Cells whose closed box contains `p` (up to 8 at a grid point).
    pub fn cells_containing(&self, p: &Vec3) -> Vec<usize> {
        let tol = 1e-9;
        let range = |x: f64, n: usize| -> Vec<usize> {
            let s = x / self.h;
            let lo = (s - tol).floor().max(0.0) as usize;
            let hi = ((s + tol).ceil() as usize).min(n);
            (lo..hi).filter(|&c| s >= c as f64 - tol && s <= (c + 1) as f64 + tol).collect()
        };
        let mut out = vec![];
        for i in range(p.x, self.nx) {
            for j in range(p.y, self.ny) {
                for k in range(p.z, self.nz) {
                    out.push(self.cell_index(i, j, k));
                }
            }
        }
        out
    }
}
