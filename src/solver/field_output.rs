//! Field output for ParaView: legacy VTK files (through the `vtkio` crate) of the DE lattice, its
//! bonds and the FE mesh at the current state. Written only when asked for; nothing here runs in
//! the time step.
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
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

/// A failed field output.
#[derive(Debug, thiserror::Error)]
#[error("field output to '{path}': {message}")]
pub struct FieldOutputError {
    path: PathBuf,
    message: String,
}

fn write(path: PathBuf, title: &str, piece: UnstructuredGridPiece) -> Result<PathBuf, FieldOutputError> {
    let vtk = Vtk {
        version: Version::new((4, 2)),
        title: title.to_string(),
        byte_order: ByteOrder::BigEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };
    vtk.export_be(&path).map_err(|e| FieldOutputError { path: path.clone(), message: format!("{e:?}") })?;
    Ok(path)
}

/// An unstructured grid of `x` with cells of one type, each of `per_cell` points listed in
/// `connectivity`.
fn grid(
    x: &[crate::Vec3],
    ty: CellType,
    per_cell: u32,
    connectivity: Vec<u32>,
    data: Attributes,
) -> UnstructuredGridPiece {
    let cells = connectivity.len() / per_cell as usize;
    let vertices = connectivity
        .chunks(per_cell as usize)
        .flat_map(|c| std::iter::once(per_cell).chain(c.iter().copied()))
        .collect();
    UnstructuredGridPiece {
        points: x.iter().flat_map(|p| [p.x, p.y, p.z]).collect::<Vec<f64>>().into(),
        cells: Cells {
            cell_verts: VertexNumbers::Legacy { num_cells: cells as u32, vertices },
            types: vec![ty; cells],
        },
        data,
    }
}

fn vectors(name: &str, v: impl Iterator<Item = crate::Vec3>) -> Attribute {
    Attribute::vectors(name).with_data(v.flat_map(|p| [p.x, p.y, p.z]).collect::<Vec<f64>>())
}

fn scalars(name: &str, v: Vec<f64>) -> Attribute {
    Attribute::scalars(name, 1).with_data(v)
}

impl Model {
    /// Damage of each DE: 0 intact, 1 a bond cohesive, 2 a bond broken (0 without fracture).
    pub fn de_damage(&self) -> Vec<u8> {
        let mut damage = vec![0u8; self.de_x.len()];
        if let Some(fr) = &self.fracture {
            for b in 0..self.bonds.len() {
                let level = fr.state[b] as u8;
                for d in [self.bonds.i[b], self.bonds.j[b]] {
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
        let title = format!("{} t = {:.9e} s", self.scene.name, self.time);
        let mut files = vec![];
        let nd = self.de_x.len();
        if nd > 0 {
            let mut data = Attributes::new();
            data.point.push(vectors("displacement", (0..nd).map(|d| self.de_x[d] - self.de_x0[d])));
            data.point.push(scalars("damage", self.de_damage().iter().map(|&v| v as f64).collect()));
            if let Some(fr) = &self.fracture {
                data.point.push(scalars("ply", (0..nd).map(|d| fr.ply_of(d) as f64).collect()));
            }
            if stress {
                let s: Vec<_> = (0..nd).map(|d| self.de_stress(d)).collect();
                data.point.push(scalars("von_mises", s.iter().map(von_mises).collect()));
                data.point.push(scalars("max_principal", s.iter().map(max_principal).collect()));
            }
            let piece = grid(&self.de_x, CellType::Vertex, 1, (0..nd as u32).collect(), data);
            files.push(write(dir.join(format!("de_{frame:05}.vtk")), &title, piece)?);

            let nb = self.bonds.len();
            let mut data = Attributes::new();
            let (state, onset): (Vec<f64>, Vec<f64>) = match &self.fracture {
                Some(fr) => (0..nb).map(|b| (fr.state[b] as u8 as f64, fr.onset_time[b])).unzip(),
                None => (vec![BondState::Connective as u8 as f64; nb], vec![-1.0; nb]),
            };
            data.cell.push(scalars("state", state));
            data.cell.push(scalars("onset_time", onset));
            let lines = (0..nb).flat_map(|b| [self.bonds.i[b], self.bonds.j[b]]).collect();
            let piece = grid(&self.de_x, CellType::Line, 2, lines, data);
            files.push(write(dir.join(format!("bonds_{frame:05}.vtk")), &title, piece)?);
        }
        let ne = self.hexes.nodes.len();
        if ne > 0 {
            let mut data = Attributes::new();
            data.point.push(vectors("displacement", (0..self.node_x.len()).map(|n| self.node_x[n] - self.node_x0[n])));
            if stress {
                data.cell.push(scalars(
                    "von_mises",
                    (0..ne).map(|e| von_mises(&self.hexes.stress(e, &self.node_x))).collect(),
                ));
            }
            let hexes = self.hexes.nodes.iter().flatten().copied().collect();
            let piece = grid(&self.node_x, CellType::Hexahedron, 8, hexes, data);
            files.push(write(dir.join(format!("fe_{frame:05}.vtk")), &title, piece)?);
        }
        Ok(files)
    }
}
