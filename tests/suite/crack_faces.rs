//! Where the FE glass may crack (`fe::crack_faces`, issue 27, docs/crack-growth.md): the
//! candidate faces of a glass block are exactly the grid's interior faces normal to x and z with
//! their areas; the traction read at a face's corners is the closed-form bending stress (the
//! centroid stress is the layer's mid-depth one, which would see half of it); a node's elements
//! split into the groups that the cracked faces around it separate.

use laminated_glass::fe::crack_faces::{candidate_faces, face_traction, node_groups};
use laminated_glass::mesh;
use laminated_glass::scene::{DeZone, Material, Scene};
use laminated_glass::Vec3;

const MM: f64 = 1e-3;

/// A glass block 12 x 4 x 6 mm of 2 mm cubes (6 x 2 x 3 hexahedra), FE only, of `material`.
fn block(material: Material) -> (Scene, mesh::Mesh) {
    let mut s = Scene::glass_block("block", [12.0 * MM, 4.0 * MM, 6.0 * MM], material);
    s.de_radius = 1.0 * MM;
    s.de_zone = DeZone::None;
    let m = mesh::build(&s).unwrap();
    (s, m)
}

#[test]
fn candidates_are_the_interior_faces_normal_to_x_and_z() {
    let (_, m) = block(Material::GLASS);
    let (nx, ny, nz) = (6, 2, 3);
    assert_eq!(m.hexes.nodes.len(), nx * ny * nz);
    let faces = candidate_faces(&m.hexes.nodes, &m.node_x, |_| true);
    let x_faces: Vec<_> = faces.iter().filter(|f| f.axis == 0).collect();
    let z_faces: Vec<_> = faces.iter().filter(|f| f.axis == 2).collect();
    assert_eq!(x_faces.len(), (nx - 1) * ny * nz);
    assert_eq!(z_faces.len(), nx * ny * (nz - 1));
    for f in &faces {
        // 2 x 2 mm faces; the lower element's centre below the face, the upper's above it
        assert!((f.area - 4.0 * MM * MM).abs() < 1e-18, "{f:?}");
        let axis = f.axis as usize;
        let centre = |e: u32| m.hexes.nodes[e as usize].iter().map(|&n| m.node_x[n as usize]).sum::<Vec3>() / 8.0;
        assert!(centre(f.elements[0])[axis] < f.centre[axis] && f.centre[axis] < centre(f.elements[1])[axis]);
        assert!(f.nodes.iter().all(|&n| (m.node_x[n as usize][axis] - f.centre[axis]).abs() < 1e-15));
    }
    // only glass elements count
    assert!(candidate_faces(&m.hexes.nodes, &m.node_x, |_| false).is_empty());
}

/// Saint-Venant's pure bending of the block about z (curvature kappa, nu = 0, so that the field is
/// u_x = kappa x (y - y_c), u_y = -kappa x^2 / 2, bilinear and quadratic in x only): sigma_xx =
/// E kappa (y - y_c) exactly. On a face normal to x the trilinear field gives that at its
/// corners: in the upper layer the largest is E kappa H / 2 at the top; the centroid stress of
/// that layer, at y - y_c = H / 4, is half of it.
#[test]
fn the_traction_at_a_faces_corners_is_the_bending_stress_at_the_surface() {
    let glass0 = Material { poissons_ratio: 0.0, ..Material::GLASS };
    let (s, m) = block(glass0);
    let h = s.plies[0].thickness;
    let yc = 0.5 * h;
    // a small curvature, strains of 1e-8: the field is the small-strain one, whose rotation
    // kappa x (up to 6e-8 here) adds a Green strain (kappa x)^2 / 2 that finite kinematics sees,
    // 1.8e-7 of the bending strain at this curvature (1.3e-5 at strains of 1e-6: measured)
    let kappa = 1e-8 / (0.5 * h);
    let x: Vec<Vec3> =
        m.node_x.iter().map(|p| p + Vec3::new(kappa * p.x * (p.y - yc), -0.5 * kappa * p.x * p.x, 0.0)).collect();
    let e = glass0.youngs_modulus;
    let want = e * kappa * 0.5 * h;
    let faces = candidate_faces(&m.hexes.nodes, &m.node_x, |_| true);
    let mut seen = 0;
    for f in faces.iter().filter(|f| f.axis == 0) {
        let t = face_traction(f, &m.hexes.types, &m.hexes.kind, &m.hexes.nodes, &x);
        // upper layer: its top corners at y = H (E kappa H / 2); lower: its corners at y = H / 2
        // (zero) and 0 (compression)
        let upper = f.centre.y > yc;
        let expect = if upper { want } else { 0.0 };
        assert!((t - expect).abs() <= 1e-5 * want, "face at {:?}: {t:e} Pa, closed form {expect:e}", f.centre);
        if upper {
            let centroid = m.hexes.stress(f.elements[0] as usize, &x)[(0, 0)];
            assert!((centroid / want - 0.5).abs() < 1e-5, "centroid {centroid:e} of {want:e}");
            seen += 1;
        }
    }
    assert_eq!(seen, 5 * 3);
}

/// The 4 quadrants around an interior node form a ring (q0 - q1 - q2 - q3 - q0): a crack tip
/// (one cracked face) leaves it whole, a crack through it (two) splits it in two, a star of
/// four in four. At the plate's edge two quadrants form a path, and one cracked face splits it.
#[test]
fn a_node_splits_into_the_groups_its_cracked_faces_separate() {
    let ring = [(0, 1), (1, 2), (2, 3), (3, 0)];
    let groups = |cracked: &[(u32, u32)], edges: &[(u32, u32)], incident: &[u32]| {
        node_groups(incident, |a, b| {
            let e = (a.min(b), a.max(b));
            edges.iter().any(|&(p, q)| (p.min(q), p.max(q)) == e)
                && !cracked.iter().any(|&(p, q)| (p.min(q), p.max(q)) == e)
        })
    };
    let q = [0, 1, 2, 3];
    assert_eq!(groups(&[], &ring, &q), vec![vec![0, 1, 2, 3]]);
    assert_eq!(groups(&[(0, 1)], &ring, &q), vec![vec![0, 1, 2, 3]]);
    assert_eq!(groups(&[(0, 1), (2, 3)], &ring, &q), vec![vec![0, 3], vec![1, 2]]);
    assert_eq!(groups(&[(0, 1), (1, 2)], &ring, &q), vec![vec![0, 2, 3], vec![1]]);
    assert_eq!(groups(&ring, &ring, &q), vec![vec![0], vec![1], vec![2], vec![3]]);
    assert_eq!(groups(&[(0, 1)], &[(0, 1)], &[0, 1]), vec![vec![0], vec![1]]);
    // two layers: the quadrants of the upper layer (4-7) joined to the lower ones through the
    // faces between the layers, which never crack; a crack through both layers splits both
    let mut two: Vec<(u32, u32)> = ring.to_vec();
    two.extend(ring.iter().map(|&(a, b)| (a + 4, b + 4)));
    two.extend((0..4).map(|k| (k, k + 4)));
    let all: Vec<u32> = (0..8).collect();
    assert_eq!(groups(&[(0, 1), (2, 3), (4, 5), (6, 7)], &two, &all), vec![vec![0, 3, 4, 7], vec![1, 2, 5, 6]]);
    // through the lower layer alone: the upper layer holds the node together
    assert_eq!(groups(&[(0, 1), (2, 3)], &two, &all).len(), 1);
}
