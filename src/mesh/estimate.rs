//! What a scene's discretisation will hold, counted from the scene's fields before anything is
//! built: the counts the memory estimate ([`crate::solver::budget`]) and the bound on a mesh's
//! size use. The scene describes; the mesher, which grades the FE grid and snaps the lattice,
//! is the one that can count.

use crate::scene::{Scene, SceneError};

/// The most cells a scene may have (beam and supports): about 1.2 kB each as DEs, 12 GB at this
/// bound, half this machine's memory; a finer one is refused before anything is built.
pub const MAX_CELLS: f64 = 1e7;

/// Refuses a scene whose discretisation would exceed [`MAX_CELLS`], naming `de_radius`, before
/// anything is allocated.
pub fn check_size(scene: &Scene) -> Result<(), SceneError> {
    let (cells, _, _) = item_counts(scene);
    if cells > MAX_CELLS {
        return Err(SceneError::Invalid {
            scene: scene.label(),
            field: "de_radius".into(),
            value: format!("{:e}", scene.de_radius),
            unit: "m",
            allowed: format!("large enough for at most {MAX_CELLS:e} cells, beam and supports (this gives {cells:e})"),
        });
    }
    Ok(())
}

/// Counts of a scene's discretisation from its fields alone, upper bounds: (cells, FE nodes, DEs).
pub fn item_counts(scene: &Scene) -> (f64, f64, f64) {
    if let Some(fe) = &scene.fe_mesh {
        return graded_item_counts(scene, &super::grid::in_plane_lines(scene, fe), fe);
    }
    let h = scene.cell_size();
    let n = |len: f64| (len / h).round();
    let (nx, nz) = (n(scene.length), n(scene.width));
    let ny: f64 = scene.plies.iter().map(|p| n(p.thickness)).sum();
    let mut cells = nx * ny * nz;
    let mut nodes = (nx + 1.0) * (ny + 1.0) * (nz + 1.0);
    for s in &scene.supports {
        let (sx, sy) = (n(s.x[1] - s.x[0]), n(s.height));
        cells += sx * sy * nz;
        nodes += (sx + 1.0) * (sy + 1.0) * (nz + 1.0);
    }
    // DE cells: those of each box (overlapping boxes counted twice: an upper bound), at most
    // the glass
    let glass: f64 = scene.plies.iter().filter(|p| p.glass).map(|p| nx * nz * n(p.thickness)).sum();
    let de: f64 = scene.de_boxes().iter().map(|b| scene.cells_in_box(b, None) as f64).sum();
    (cells, nodes, de.min(glass))
}

/// [`item_counts`] of a scene with an `fe_mesh`: its grid's cells and points (a uniform layer
/// of cells of side 2r per support layer), the zone's lattice cells.
pub(crate) fn graded_item_counts(
    scene: &Scene,
    (xs, zs): &(Vec<f64>, Vec<f64>),
    fe: &crate::scene::FeMesh,
) -> (f64, f64, f64) {
    let (nx, nz) = ((xs.len() - 1) as f64, (zs.len() - 1) as f64);
    let ny: f64 = (0..scene.plies.len()).map(|i| scene.fe_layers(fe, i) as f64).sum();
    let mut cells = nx * ny * nz;
    let mut nodes = (nx + 1.0) * (ny + 1.0) * (nz + 1.0);
    let h = scene.cell_size();
    for s in &scene.supports {
        let sx = xs.iter().filter(|&&x| x >= s.x[0] - 1e-9 * h && x <= s.x[1] + 1e-9 * h).count() as f64;
        let sy = (s.height / h).round().max(1.0);
        cells += sx * sy * nz;
        nodes += (sx + 1.0) * (sy + 1.0) * (nz + 1.0);
    }
    let de: f64 = scene.de_boxes().iter().map(|b| scene.cells_in_box(b, None) as f64).sum();
    (cells, nodes, de)
}
