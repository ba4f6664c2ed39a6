//! Scene files: the presets round-trip through TOML exactly, unknown fields are rejected with
//! their name, and the FMU's resources/ holds the presets as files.

use laminated_glass::scene::{Scene, SceneError};

#[test]
fn presets_round_trip_through_toml() {
    for name in laminated_glass::scene::Scene::PRESETS {
        let s = Scene::preset(name).unwrap();
        let back: Scene = toml::from_str(&s.to_toml()).unwrap();
        assert_eq!(back, s, "{name}");
    }
}

#[test]
fn unknown_fields_and_bad_files_are_refused_with_a_message() {
    let dir = std::env::temp_dir().join(format!("lg-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("typo.toml");
    let text = Scene::cantilever(2e-3).to_toml().replacen("duration", "durration", 1);
    std::fs::write(&path, text).unwrap();
    match Scene::from_file(&path) {
        Err(SceneError::File { message, .. }) => assert!(message.contains("durration"), "{message}"),
        other => panic!("expected a file error, got {other:?}"),
    }
    let missing = Scene::resolve("no/such/file.toml", Some(&dir)).unwrap_err().to_string();
    assert!(missing.contains("no/such/file.toml"), "{missing}");
    // a file that parses but fails validation reports the field
    let mut s = Scene::cantilever(2e-3);
    s.plies[0].thickness = 12.3e-3;
    std::fs::write(&path, s.to_toml()).unwrap();
    assert!(Scene::from_file(&path).unwrap_err().to_string().contains("plies[0].thickness"));
}

#[test]
fn example_scene_files_parse_validate_and_build() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let mut s = Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            s.de_radius = 1e-3;
            laminated_glass::solver::Model::new(&s).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n > 0);
}

#[test]
fn every_zone_and_shape_variant_reads_from_toml() {
    use laminated_glass::scene::{DeZone, ImpactorShape, ZoneBox};
    let base = Scene::three_point_bending().to_toml();
    let zone = "[de_zone.box]\nmin = [0.07, 0.0, 0.0]\nmax = [0.13, 0.02, 0.01]\n";
    assert!(base.contains(zone), "{base}");
    let with = |z: &str| -> Scene {
        toml::from_str(&base.replace(zone, "").replacen("de_radius", &format!("{z}\nde_radius"), 1)).unwrap()
    };
    assert_eq!(with("de_zone = \"auto\"").de_zone, DeZone::Auto);
    assert_eq!(with("de_zone = \"whole\"").de_zone, DeZone::Whole);
    assert_eq!(with("de_zone = \"none\"").de_zone, DeZone::None);
    let two = with("de_zone = { boxes = [{ min = [0.07, 0.0, 0.0], max = [0.09, 0.02, 0.01] }, { min = [0.11, 0.0, 0.0], max = [0.13, 0.02, 0.01] }] }");
    assert_eq!(
        two.de_zone,
        DeZone::Boxes(vec![
            ZoneBox { min: [0.07, 0.0, 0.0], max: [0.09, 0.02, 0.01] },
            ZoneBox { min: [0.11, 0.0, 0.0], max: [0.13, 0.02, 0.01] }
        ])
    );
    two.validate().unwrap();
    let sphere: Scene = toml::from_str(
        &base
            .replace("[impactor.shape.block]\nsize = [0.004, 0.004, 0.01]", "[impactor.shape.sphere]\nradius = 0.0825"),
    )
    .unwrap();
    assert_eq!(sphere.impactor.unwrap().shape, ImpactorShape::Sphere { radius: 0.0825 });
    // and they round-trip
    assert_eq!(toml::from_str::<Scene>(&two.to_toml()).unwrap(), two);
}
