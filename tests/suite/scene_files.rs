//! Scene files: the presets round-trip through TOML exactly, unknown fields are rejected with
//! their name, the example scene files build, every zone and impactor-shape variant reads from
//! TOML, and the FMU's resources/ holds the presets as files (checked in the FMU as
//! `fmu-build --simulate` unpacked it, which `tests/run.sh` runs first).

use lg_testkit as common;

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

/// Every `.toml` in `examples/scenes/` (at least one) reads with `Scene::from_file` (parsed and
/// validated) and builds a model at r = 1 mm: the shipped examples cannot rot.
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

/// The TOML spellings of the DE zone (`"auto"`, `"whole"`, `"none"`, a `[de_zone.box]` table, a
/// `boxes` list) and of the impactor shape (`[impactor.shape.block]`, `[impactor.shape.sphere]`)
/// read into the matching `DeZone` and `ImpactorShape` variants, the two-box zone validates, and
/// the result round-trips. The base text is the preset's own, so the spelling the test edits is
/// the one the writer produces (asserted first).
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

/// The packaged FMU's resources/ holds exactly the presets, one `<name>.toml` each, and each
/// file reads (parsed and validated by `Scene::from_file`) as the built-in preset, field for
/// field: what an importer finds there is what `scene = "<name>"` runs. The directory is the
/// FMU archive unpacked by `fmu-build --simulate` (as for `tests/suite/fmu_import.rs`).
#[test]
fn fmu_resources_hold_the_presets() {
    let dir = common::unpacked_fmu().join("resources");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}: {}", dir.display(), common::BUILD_FMU_FIRST))
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let mut expected: Vec<String> = Scene::PRESETS.iter().map(|n| format!("{n}.toml")).collect();
    expected.sort();
    assert_eq!(names, expected, "the files of {}", dir.display());
    for name in Scene::PRESETS {
        let file = Scene::from_file(&dir.join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(file, Scene::preset(name).unwrap(), "resources/{name}.toml");
    }
}

/// A scene file's `accuracy` (issue 14): absent, `balanced`; a file without `de_radius` takes the
/// paper's 0.5 mm at `balanced` scaled by its level (1 mm at `draft`, 0.25 mm at `converged`);
/// one with `de_radius` keeps it at its own level; an unknown level is refused by name.
#[test]
fn a_scene_files_accuracy_sets_its_default_radius() {
    use laminated_glass::scene::Accuracy;
    let dir = std::env::temp_dir().join(format!("lg-scene-accuracy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("level.toml");
    let preset = Scene::cantilever(2e-3);
    let without = |key: &str| -> String {
        let lines = preset.to_toml();
        let kept: Vec<&str> = lines.lines().filter(|l| !l.starts_with("accuracy") && !l.starts_with(key)).collect();
        let removed = if key == "accuracy" { 1 } else { 2 };
        assert_eq!(kept.len() + removed, lines.lines().count(), "the writer spells `{key} = ...`, `accuracy = ...`");
        kept.iter().map(|l| format!("{l}\n")).collect()
    };
    let without_radius = without("de_radius");
    for (level, r) in [(None, 0.5e-3), (Some("draft"), 1e-3), (Some("balanced"), 0.5e-3), (Some("converged"), 0.25e-3)]
    {
        let head = level.map_or(String::new(), |l| format!("accuracy = \"{l}\"\n"));
        std::fs::write(&path, format!("{head}{without_radius}")).unwrap();
        let s = Scene::from_file(&path).unwrap_or_else(|e| panic!("{level:?}: {e}"));
        assert_eq!((s.de_radius, s.accuracy.name()), (r, level.unwrap_or("balanced")));
        // the file's own radius at its own level, as written
        std::fs::write(&path, format!("{head}{}", without("accuracy"))).unwrap();
        assert_eq!(Scene::from_file(&path).unwrap().de_radius, preset.de_radius, "{level:?}");
    }
    std::fs::write(&path, format!("accuracy = \"fine\"\n{without_radius}")).unwrap();
    let e = Scene::from_file(&path).unwrap_err().to_string();
    assert!(e.contains("fine") && e.contains("draft") && e.contains("converged"), "{e}");
    // a level that no longer divides the beam is refused with the level in the message
    let mut odd = Scene::cantilever(2e-3);
    odd.length = 120.5e-3;
    odd.de_radius = 0.25e-3;
    let e = odd.at_accuracy(Accuracy::Draft).validate().unwrap_err().to_string();
    assert!(e.starts_with("scene 'cantilever at accuracy draft': length = 1.205e-1 m is invalid"), "{e}");
}

/// A minimal scene file (issue 26: the required `length`, `width`, `plies` and what makes the
/// scene, 15 lines) reads with every other field at its default, the defaults that depend on
/// other fields included: the name from the file, the `auto` zone and the lower step safety
/// because fracture is on, the probes under the impactor; it validates and builds. Every preset
/// written by `to_minimal_toml` reads back as the preset, field for field, in fewer lines than
/// with every field written.
#[test]
fn a_minimal_scene_file_takes_the_defaults() {
    use laminated_glass::scene::{Coupling, DeZone, FractureSettings, Material};
    let dir = std::env::temp_dir().join(format!("lg-scene-minimal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("minimal_beam.toml");
    let text = r#"
length = 0.2
width = 0.01
[[plies]]
thickness = 0.01
glass = true
material = { density = 2500.0, youngs_modulus = 7.409e10, poissons_ratio = 0.2 }
[impactor]
center_x = 0.1
mass = 1.0
initial_velocity = -3.0
shape = { sphere = { radius = 0.01 } }
[fracture]
enabled = true
"#;
    std::fs::write(&path, text).unwrap();
    let s = Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "minimal_beam");
    assert_eq!(s.de_zone, DeZone::Auto);
    assert_eq!(s.time_step_safety, Scene::FRACTURE_TIME_STEP_SAFETY);
    assert_eq!((s.probe, s.stress_probe), ([0.1, 0.0, 0.005], [0.1, 0.0, 0.005]));
    assert_eq!((s.coupling, s.penalty_scale, s.de_radius), (Coupling::FourPoint, Scene::DEFAULT_PENALTY_SCALE, 0.5e-3));
    assert_eq!((s.support_material, s.duration, s.contact_stiffness_scale), (Material::SUPPORT, 1e-3, 1.0));
    assert_eq!(s.fracture, FractureSettings { enabled: true, ..FractureSettings::default() });
    let mut coarse = s.clone();
    coarse.de_radius = 1e-3;
    laminated_glass::solver::Model::new(&coarse).unwrap_or_else(|e| panic!("{e}"));
    // without fracture: no DE zone, the intact step safety
    std::fs::write(&path, text.replace("enabled = true", "enabled = false")).unwrap();
    let s = Scene::from_file(&path).unwrap();
    assert_eq!((s.de_zone, s.time_step_safety), (DeZone::None, Scene::DEFAULT_TIME_STEP_SAFETY));
    for name in Scene::PRESETS {
        let preset = Scene::preset(name).unwrap();
        let minimal = preset.to_minimal_toml();
        let back = Scene::from_table(toml::from_str(&minimal).unwrap(), "unused").unwrap();
        assert_eq!(back, preset, "{name}:\n{minimal}");
        assert!(minimal.lines().count() < preset.to_toml().lines().count(), "{name}");
    }
}

/// The accuracy levels (scene::accuracy), moved from the library.
mod accuracy {
    use laminated_glass::scene::{Accuracy, FeMesh, Material, Scene};

    #[test]
    fn levels_scale_the_resolution_and_compose() {
        // the preset with its DE zone: the plies' layering follows the lattice's
        let mut w = Scene::preset("windshield_headform").unwrap();
        w.de_zone = laminated_glass::scene::DeZone::Auto;
        let d = w.at_accuracy(Accuracy::Draft);
        assert_eq!(d.de_radius, 2.0 * w.de_radius);
        let fine = |s: &Scene| s.fe_mesh.as_ref().unwrap().fine_size.unwrap();
        assert_eq!(fine(&d), 2.0 * fine(&w));
        let growth = |s: &Scene| s.fe_mesh.as_ref().unwrap().growth;
        assert_eq!(Accuracy::ALL.map(|a| growth(&w.at_accuracy(a))), [1.4, 1.2, 1.1]);
        assert_eq!(d.max_fe_size(d.fe_mesh.as_ref().unwrap()), 2.0 * w.max_fe_size(w.fe_mesh.as_ref().unwrap()));
        // the step fraction, gamma and the zone are not resolution lengths
        assert_eq!(
            (d.time_step_safety, d.penalty_scale, &d.de_zone),
            (w.time_step_safety, w.penalty_scale, &w.de_zone)
        );
        // the DE plies keep their two layers and so the lattice (two DE layers per ply, r = 0.525
        // mm: the rounding takes at least one DE layer per FE layer); converged halves it
        let fe = d.fe_mesh.clone().unwrap();
        assert_eq!([0, 1, 2].map(|i| d.fe_layers(&fe, i)), [2, 1, 2]);
        assert_eq!(d.lattice_radius(), w.lattice_radius());
        assert_eq!(w.at_accuracy(Accuracy::Converged).lattice_radius(), 0.5 * w.lattice_radius());
        // a glass ply without DE cells is one layer at draft, unless the scene gives its layers
        let mut plate = Scene::glass_block("plate", [0.1, 2e-3, 0.1], Material::GLASS);
        plate.fe_mesh = Some(FeMesh::default());
        let layers = |s: &Scene| s.fe_layers(s.fe_mesh.as_ref().unwrap(), 0);
        assert_eq!(Accuracy::ALL.map(|a| layers(&plate.at_accuracy(a))), [1, 2, 2]);
        plate.fe_mesh.as_mut().unwrap().layers = vec![3];
        assert_eq!(layers(&plate.at_accuracy(Accuracy::Draft)), 3);
        let c = d.at_accuracy(Accuracy::Converged);
        assert_eq!(c, w.at_accuracy(Accuracy::Converged));
        assert_eq!(c.de_radius, 0.5 * w.de_radius);
        assert_eq!(c.at_accuracy(Accuracy::Balanced), w);
    }

    #[test]
    fn names_round_trip() {
        for a in Accuracy::ALL {
            assert_eq!(Accuracy::named(a.name()), Some(a));
            let toml = toml::to_string(&std::collections::BTreeMap::from([("a", a)])).unwrap();
            assert_eq!(toml.trim(), format!("a = \"{}\"", a.name()));
        }
        assert_eq!(Accuracy::named("fine"), None);
    }
}
