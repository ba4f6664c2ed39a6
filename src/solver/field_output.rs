//! Field output for ParaView: legacy VTK files of the DE lattice, its bonds and the FE mesh at the
//! current state (binary, written here: the format is a line of header per section, and the
//! vtkio crate we used pulled a parser the compiler will reject; `tests/python/test_fmu.py` reads
//! the files with VTK's own reader). Written only when asked for; nothing here runs in the time
//! step.
//!
//! Per frame `k`, in the directory given:
//! * `de_k.vtk`: DE centres as vertices; point data `displacement` (m), `damage` (0 intact,
//!   1 a bond cohesive, 2 a bond broken), `ply`, and with `stress` the averaged stress of Eq. (9):
//!   `von_mises` and `max_principal` (Pa);
//! * `bonds_k.vtk`: the bonds as lines between DE centres; cell data `state` (0 connective,
//!   1 cohesive, 2 broken) and `onset_time` (s, -1 if intact);
//! * `fe_k.vtk`: the hexahedra; point data `displacement` (m), cell data `von_mises` (Pa) with
//!   `stress`.

use super::Model;
use crate::de::stress::{max_principal, von_mises};
use crate::de::BondState;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A failed field output.
#[derive(Debug, thiserror::Error)]
#[error("field output to '{path}': {message}")]
pub struct FieldOutputError {
    path: PathBuf,
    message: String,
}

/// VTK cell types (VTK's `vtkCellType.h`).
#[derive(Clone, Copy)]
enum CellType {
    Vertex = 1,
    Line = 3,
    Hexahedron = 12,
}

/// One data array of a legacy VTK file: a vector (3 values per item) or a scalar field.
enum Field {
    Vectors(&'static str, Vec<f64>),
    Scalars(&'static str, Vec<f64>),
}

fn vectors(name: &'static str, v: impl Iterator<Item = crate::Vec3>) -> Field {
    Field::Vectors(name, v.flat_map(|p| [p.x, p.y, p.z]).collect())
}

/// An unstructured grid as a legacy VTK file (the "VTK file formats" of VTK's documentation,
/// version 4.2, BINARY: big-endian f64 and i32): the points `x`, cells of one type of
/// `per_cell` points each listed in `connectivity`, and point and cell data.
struct Grid<'a> {
    x: &'a [crate::Vec3],
    ty: CellType,
    per_cell: usize,
    connectivity: Vec<u32>,
    point_data: Vec<Field>,
    cell_data: Vec<Field>,
}

impl Grid<'_> {
    fn write_to(&self, out: &mut impl Write, title: &str) -> std::io::Result<()> {
        let cells = self.connectivity.len() / self.per_cell;
        // a title is one line of at most 256 characters
        let title: String = title.chars().filter(|c| *c != '\n').take(255).collect();
        write!(out, "# vtk DataFile Version 4.2\n{title}\nBINARY\nDATASET UNSTRUCTURED_GRID\n")?;
        write!(out, "POINTS {} double\n", self.x.len())?;
        for p in self.x {
            for v in [p.x, p.y, p.z] {
                out.write_all(&v.to_be_bytes())?;
            }
        }
        write!(out, "\nCELLS {cells} {}\n", cells * (self.per_cell + 1))?;
        for c in self.connectivity.chunks(self.per_cell) {
            out.write_all(&(self.per_cell as i32).to_be_bytes())?;
            for &i in c {
                out.write_all(&(i as i32).to_be_bytes())?;
            }
        }
        write!(out, "\nCELL_TYPES {cells}\n")?;
        for _ in 0..cells {
            out.write_all(&(self.ty as i32).to_be_bytes())?;
        }
        out.write_all(b"\n")?;
        for (section, n, fields) in
            [("POINT_DATA", self.x.len(), &self.point_data), ("CELL_DATA", cells, &self.cell_data)]
        {
            if fields.is_empty() {
                continue;
            }
            write!(out, "{section} {n}\n")?;
            for f in fields {
                let data = match f {
                    Field::Vectors(name, d) => {
                        write!(out, "VECTORS {name} double\n")?;
                        d
                    }
                    Field::Scalars(name, d) => {
                        write!(out, "SCALARS {name} double 1\nLOOKUP_TABLE default\n")?;
                        d
                    }
                };
                for v in data {
                    out.write_all(&v.to_be_bytes())?;
                }
                out.write_all(b"\n")?;
            }
        }
        Ok(())
    }

    fn write(&self, path: PathBuf, title: &str) -> Result<PathBuf, FieldOutputError> {
        let fail = |e: std::io::Error| FieldOutputError { path: path.clone(), message: e.to_string() };
        let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(fail)?);
        self.write_to(&mut out, title).and_then(|_| out.flush()).map_err(fail)?;
        Ok(path)
    }
}

impl Model {
    /// Damage of each DE: 0 intact, 1 a bond cohesive, 2 a bond broken (0 without fracture).
    pub fn de_damage(&self) -> Vec<u8> {
        let mut damage = vec![0u8; self.state.de_x.len()];
        if let Some(fr) = &self.state.fracture {
            for b in 0..self.disc.bonds.len() {
                let level = fr.state[b] as u8;
                for d in [self.disc.bonds.i[b], self.disc.bonds.j[b]] {
                    damage[d as usize] = damage[d as usize].max(level);
                }
            }
        }
        damage
    }

    /// Writes frame `frame` into `dir` (created if missing); with `stress` the Eq. (9) and FE
    /// stresses too. Returns the files written.
    pub fn write_vtk(&self, dir: &Path, frame: usize, stress: bool) -> Result<Vec<PathBuf>, FieldOutputError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| FieldOutputError { path: dir.to_path_buf(), message: e.to_string() })?;
        let title = format!("{} t = {:.9e} s", self.scene.name, self.state.time);
        let mut files = vec![];
        let nd = self.state.de_x.len();
        if nd > 0 {
            let mut data = vec![
                vectors("displacement", (0..nd).map(|d| self.state.de_x[d] - self.disc.de_x0[d])),
                Field::Scalars("damage", self.de_damage().iter().map(|&v| v as f64).collect()),
            ];
            if let Some(fr) = &self.state.fracture {
                data.push(Field::Scalars("ply", (0..nd).map(|d| fr.ply_of(d) as f64).collect()));
            }
            if stress {
                let s: Vec<_> = (0..nd).map(|d| self.de_stress(d)).collect();
                data.push(Field::Scalars("von_mises", s.iter().map(von_mises).collect()));
                data.push(Field::Scalars("max_principal", s.iter().map(max_principal).collect()));
            }
            let des = Grid {
                x: &self.state.de_x,
                ty: CellType::Vertex,
                per_cell: 1,
                connectivity: (0..nd as u32).collect(),
                point_data: data,
                cell_data: vec![],
            };
            files.push(des.write(dir.join(format!("de_{frame:05}.vtk")), &title)?);

            let nb = self.disc.bonds.len();
            let (state, onset): (Vec<f64>, Vec<f64>) = match &self.state.fracture {
                Some(fr) => (0..nb).map(|b| (fr.state[b] as u8 as f64, fr.onset_time[b])).unzip(),
                None => (vec![BondState::Connective as u8 as f64; nb], vec![-1.0; nb]),
            };
            let bonds = Grid {
                x: &self.state.de_x,
                ty: CellType::Line,
                per_cell: 2,
                connectivity: (0..nb).flat_map(|b| [self.disc.bonds.i[b], self.disc.bonds.j[b]]).collect(),
                point_data: vec![],
                cell_data: vec![Field::Scalars("state", state), Field::Scalars("onset_time", onset)],
            };
            files.push(bonds.write(dir.join(format!("bonds_{frame:05}.vtk")), &title)?);
        }
        let ne = self.disc.hexes.nodes.len();
        if ne > 0 {
            let mut cell_data = vec![];
            if stress {
                let s = (0..ne).map(|e| von_mises(&self.disc.hexes.stress(e, &self.state.node_x))).collect();
                cell_data.push(Field::Scalars("von_mises", s));
            }
            let fe = Grid {
                x: &self.state.node_x,
                ty: CellType::Hexahedron,
                per_cell: 8,
                connectivity: self.disc.hexes.nodes.iter().flatten().copied().collect(),
                point_data: vec![vectors(
                    "displacement",
                    (0..self.state.node_x.len()).map(|n| self.state.node_x[n] - self.disc.node_x0[n]),
                )],
                cell_data,
            };
            files.push(fe.write(dir.join(format!("fe_{frame:05}.vtk")), &title)?);
        }
        Ok(files)
    }
}
