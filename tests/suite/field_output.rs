//! VTK field output against the model it was written from: the three files of a frame carry the
//! model's point and cell counts and the DE damage field, read back by a reader of the legacy
//! format written here from VTK's "VTK file formats" (version 4.2, BINARY: big-endian f64 and
//! i32 after a line of header per section). VTK's own reader reads the FMU's frames in
//! `tests/python/test_fmu.py` (cell types, finite arrays, broken bonds against the FMU's
//! output); this test compares with the model itself, which the FMU does not expose.

use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use std::collections::HashMap;

/// A legacy VTK unstructured grid as read back: point and cell counts, and every data array.
struct Read {
    points: usize,
    cells: usize,
    arrays: HashMap<String, Vec<f64>>,
}

/// A cursor over a file's bytes: text lines and binary sections.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn line(&mut self) -> String {
        let end = self.at + self.bytes[self.at..].iter().position(|&b| b == b'\n').expect("a header line");
        let l = String::from_utf8(self.bytes[self.at..end].to_vec()).expect("a text header line");
        self.at = end + 1;
        l
    }

    /// `n` bytes of binary data, which end their line.
    fn binary(&mut self, n: usize) -> &[u8] {
        let data = &self.bytes[self.at..self.at + n];
        assert_eq!(self.bytes[self.at + n], b'\n', "a section of {n} bytes ends its line");
        self.at += n + 1;
        data
    }
}

/// The `k`-th word of a header line that starts with `key`, as a count.
fn count(l: &str, key: &str, k: usize) -> usize {
    let w: Vec<&str> = l.split_whitespace().collect();
    assert_eq!(w[0], key, "{l}");
    w[k].parse().unwrap()
}

fn read(bytes: &[u8]) -> Read {
    let mut c = Cursor { bytes, at: 0 };
    let head: Vec<String> = (0..4).map(|_| c.line()).collect();
    assert_eq!(head[0], "# vtk DataFile Version 4.2");
    assert_eq!((head[2].as_str(), head[3].as_str()), ("BINARY", "DATASET UNSTRUCTURED_GRID"));
    let points = count(&c.line(), "POINTS", 1);
    c.binary(24 * points);
    let l = c.line();
    let (cells, size) = (count(&l, "CELLS", 1), count(&l, "CELLS", 2));
    c.binary(4 * size);
    assert_eq!(count(&c.line(), "CELL_TYPES", 1), cells);
    c.binary(4 * cells);
    let mut arrays = HashMap::new();
    let mut n = 0;
    while c.at < bytes.len() {
        let l = c.line();
        let w: Vec<&str> = l.split_whitespace().collect();
        let per = match w[0] {
            "POINT_DATA" | "CELL_DATA" => {
                n = w[1].parse().unwrap();
                continue;
            }
            "VECTORS" => 3,
            "SCALARS" => {
                assert_eq!(c.line(), "LOOKUP_TABLE default");
                1
            }
            other => panic!("unknown section {other}"),
        };
        let data = c.binary(8 * per * n).chunks(8).map(|b| f64::from_be_bytes(b.try_into().unwrap())).collect();
        arrays.insert(w[1].to_string(), data);
    }
    Read { points, cells, arrays }
}

/// A frame of the fracture preset at r = 1 mm after 20 steps: the three files, named by the
/// frame's number, hold the DEs (as many vertices as DEs), the bonds (lines between the DE
/// centres, one per bond) and the hexahedra (the FE nodes, one cell per element), and the DE
/// file's damage is the model's, value for value.
#[test]
fn vtk_frames_read_back_with_the_model_sizes_and_damage() {
    let mut s = Scene::preset("three_point_bending_fracture").unwrap();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    for _ in 0..20 {
        m.step();
    }
    let dir = std::env::temp_dir().join(format!("lg-vtk-{}", std::process::id()));
    let files = m.write_vtk(&dir, 3, true).unwrap();
    assert_eq!(files.len(), 3);
    let (des, nodes) = (m.state.de_x.len(), m.state.node_x.len());
    let expect = [("de_", des, des), ("bonds_", des, m.disc.bonds.len()), ("fe_", nodes, m.disc.hexes.nodes.len())];
    for (f, (kind, points, cells)) in files.iter().zip(expect) {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(kind) && name.ends_with("_00003.vtk"), "{name}");
        let grid = read(&std::fs::read(f).unwrap());
        assert_eq!((grid.points, grid.cells), (points, cells), "{name}");
        if kind == "de_" {
            let expected: Vec<f64> = m.de_damage().iter().map(|&d| d as f64).collect();
            assert_eq!(grid.arrays["damage"], expected);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
