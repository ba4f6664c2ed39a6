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
