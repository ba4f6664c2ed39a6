//! VTK field output: the files ParaView reads parse back (through vtkio's reader) with the
//! model's point and cell counts and the damage field of the model.

use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use vtkio::model::{Attribute, DataSet, IOBuffer};

#[test]
fn vtk_frames_parse_back_with_the_model_sizes() {
    let mut s = Scene::preset("three_point_bending_fracture").unwrap();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    for _ in 0..20 {
        m.step();
    }
    let dir = std::env::temp_dir().join(format!("lg-vtk-{}", std::process::id()));
    let files = m.write_vtk(&dir, 3, true).unwrap();
    assert_eq!(files.len(), 3);
    let expect = [(m.de_x.len(), m.de_x.len()), (m.de_x.len(), m.bonds.len()), (m.node_x.len(), m.hexes.nodes.len())];
    for (f, (points, cells)) in files.iter().zip(expect) {
        assert!(f.file_name().unwrap().to_string_lossy().ends_with("_00003.vtk"));
        let vtk = vtkio::Vtk::import(f).unwrap_or_else(|e| panic!("{}: {e:?}", f.display()));
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
        let piece = pieces[0].load_piece_data(None).unwrap();
        assert_eq!(piece.num_points(), points, "{}", f.display());
        assert_eq!(piece.cells.types.len(), cells, "{}", f.display());
        if f.file_name().unwrap().to_string_lossy().starts_with("de_") {
            let damage = piece.data.point.iter().find_map(|a| match a {
                Attribute::DataArray(d) if d.name == "damage" => Some(d.data.clone()),
                _ => None,
            });
            let Some(IOBuffer::F64(damage)) = damage else { panic!("no damage field") };
            let expected: Vec<f64> = m.de_damage().iter().map(|&d| d as f64).collect();
            assert_eq!(damage, expected);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
