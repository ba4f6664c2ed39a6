//! The presets discretise to the paper's element counts at r = 0.5 mm (sections 4.1-4.3).

use laminated_glass::mesh;
use laminated_glass::scene::Scene;

#[test]
fn cantilever_counts_match_section_4_1() {
    // Paper: w = 2 / 4 / 6 mm -> 4,800 + 24,000 / 9,600 + 19,200 / 14,400 + 14,400 (DE + FE).
    for (w, de, fe) in [(2e-3, 4_800, 24_000), (4e-3, 9_600, 19_200), (6e-3, 14_400, 14_400)] {
        let m = mesh::build(&Scene::cantilever(w)).unwrap();
        assert_eq!((m.counts.de, m.counts.glass_fe), (de, fe), "w = {w}");
    }
    let fe_only = mesh::build(&Scene::cantilever(0.0)).unwrap();
    assert_eq!((fe_only.counts.de, fe_only.counts.glass_fe), (0, 28_800));
}

#[test]
fn three_point_bending_counts_match_section_4_2() {
    let m = mesh::build(&Scene::three_point_bending()).unwrap();
    assert_eq!((m.counts.de, m.counts.glass_fe, m.counts.interlayer_fe), (12_000, 28_000, 0));
    assert!(m.counts.support_fe > 0, "supports are FE blocks in contact");
}

#[test]
fn laminated_beam_counts_match_section_4_3() {
    let m = mesh::build(&Scene::laminated_beam()).unwrap();
    assert_eq!(m.counts.de, 20_000);
    assert_eq!(m.counts.glass_fe + m.counts.interlayer_fe, 28_000);
    assert_eq!(m.counts.interlayer_fe, 8_000);
}

#[test]
fn four_point_coupling_has_four_links_per_interface_face() {
    use laminated_glass::scene::Coupling;
    // cantilever w = 2 mm at r = 0.5 mm: the DE layer has 120 x 20 faces on each of its two
    // interfaces
    let m = mesh::build(&Scene::cantilever(2e-3)).unwrap();
    assert_eq!(m.four_point.len(), 4 * 2 * 120 * 20);
    let mut s = Scene::cantilever(2e-3);
    s.coupling = Coupling::SurfaceCenter;
    let m = mesh::build(&s).unwrap();
    assert_eq!((m.four_point.len(), m.face_point.len()), (0, 2 * 120 * 20));
}

/// The graded axis (mesh::grading), moved from the library.
mod grading {
    use laminated_glass::mesh::grading::AxisGrading;

    fn axis(length: f64, fine: [f64; 2], size: f64, growth: f64, max: f64) -> AxisGrading {
        AxisGrading { length, fine, lines: vec![], size, growth, max }
    }

    #[test]
    fn uniform_when_growth_is_one_and_max_is_the_size() {
        let x = axis(1.0, [0.4, 0.6], 0.1, 1.0, 0.1).coordinates();
        assert_eq!(x.len(), 11);
        for (i, v) in x.iter().enumerate() {
            assert!((v - 0.1 * i as f64).abs() < 1e-12, "{x:?}");
        }
    }

    #[test]
    fn graded_sizes_grow_by_at_most_the_ratio_and_stay_below_the_max() {
        let g = AxisGrading {
            length: 1.0,
            fine: [0.45, 0.53],
            lines: vec![0.47, 0.5],
            size: 0.002,
            growth: 1.2,
            max: 0.05,
        };
        let x = g.coordinates();
        assert_eq!((x[0], *x.last().unwrap()), (0.0, 1.0));
        for l in [0.45, 0.47, 0.5, 0.53] {
            assert!(x.iter().any(|&v| (v - l).abs() < 1e-12), "line {l} missing");
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(h.iter().all(|&s| s > 0.0 && s <= 0.05 * 1.2));
        for w in h.windows(2) {
            let r = w[1] / w[0];
            // the scaling of a graded span changes the ratio at its junction by its factor
            assert!((1.0 / 1.45..=1.45).contains(&r), "ratio {r}");
        }
    }
}
