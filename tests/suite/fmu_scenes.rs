//! Scenes through the packaged FMU (issue 5): a scene file of other dimensions and material
//! against Euler-Bernoulli (c), validation errors reaching the logger as fmi2Error (d; a scene
//! file is parsed when set and validated with the overrides applied, when the model is built), the
//! stress output leaving the trajectory untouched (a), the `de_zone` override and VTK field
//! output written at communication points (a frame that cannot be written is fmi2Warning).

use fmi2_importer as importer;
use lg_testkit as common;

use common::euler_bernoulli::Cantilever;
use importer::{Fmu, ERROR, OK};
use laminated_glass::scene::{DeZone, Material, Scene};
use std::path::PathBuf;

fn fmu() -> Fmu {
    let dir = common::unpacked_fmu();
    Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))
        .unwrap_or_else(|e| panic!("{e}: {}", common::BUILD_FMU_FIRST))
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("lg-fmu-scenes-{}-{name}", std::process::id()))
}

/// An 80 x 8 x 10 mm cantilever of aluminosilicate glass (E = 85 GPa, nu = 0.22, rho = 2460
/// kg/m^3; none of the presets' sizes or materials), clamped at x = 0, a 2 mm DE layer at
/// mid-height, 40 N ramped over 2 ms on a line 2 mm from the free end, r = 1 mm.
fn other_cantilever() -> Scene {
    let (l, h, b) = (80e-3, 8e-3, 10e-3);
    let glass = Material { density: 2460.0, youngs_modulus: 85e9, poissons_ratio: 0.22 };
    let mut s = Scene::glass_block("aluminosilicate cantilever", [l, h, b], glass);
    s.de_radius = 1e-3;
    s.de_zone = DeZone::Box { min: [0.0, 3e-3, 0.0], max: [l, 5e-3, b] };
    // converged at r = 1 mm (tests/suite/cantilever.rs, the penalty-scale sweep)
    s.penalty_scale = 0.1;
    s.clamp_left_end = true;
    s.force_patch =
        Some(laminated_glass::scene::ForcePatch { x: l - 2e-3, z: None, size: None, peak: -40.0, rise_time: 2e-3 });
    s.probe = [l, h, 0.5 * b];
    s.stress_probe = [1e-3, 0.0, 0.5 * b];
    s.duration = 3e-3;
    // the importer applies the ramp as impactor_force
    s.input_mode = laminated_glass::scene::InputMode::Force;
    s
}

#[test]
fn cantilever_of_another_size_and_material_matches_euler_bernoulli() {
    let s = other_cantilever();
    let path = temp("cantilever.toml");
    std::fs::write(&path, s.to_toml()).unwrap();
    let fmu = fmu();
    let i = fmu.instantiate("c", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK, "{:?}", i.messages());
    // the file's force mode: the importer applies the ramp, sampled at each step's midpoint (the
    // impulse of the ramp over every step exactly)
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    let patch = s.force_patch.clone().unwrap();
    let h = 10e-6;
    let mut history = vec![];
    for k in 0..300 {
        let t = k as f64 * h;
        assert_eq!(i.set_real("impactor_force", patch.force(t + 0.5 * h)), OK);
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.messages());
        history.push((t + h, i.get_real("deflection")));
    }
    let m = s.plies[0].material;
    let eb = Cantilever {
        length: s.length,
        height: s.thickness(),
        width: s.width,
        youngs_modulus: m.youngs_modulus,
        density: m.density,
        load_position: patch.x,
        peak_load: patch.peak,
        rise_time: patch.rise_time,
        modes: 10,
    };
    let mut peak = (0.0f64, 0.0f64);
    for &(t, d) in &history {
        if d.abs() > peak.0.abs() {
            peak.0 = d;
        }
        let e = eb.deflection(s.length, t);
        if e.abs() > peak.1.abs() {
            peak.1 = e;
        }
    }
    let at = |t: f64| history.iter().find(|(tt, _)| (tt - t).abs() < 1e-9).unwrap().1;
    let errs = [1e-3, 2e-3, 3e-3].map(|t| at(t) / eb.deflection(s.length, t) - 1.0);
    println!(
        "80 x 8 x 10 mm, E = 85 GPa: u_A / u_EB - 1 at 1, 2, 3 ms: {:+.2}% {:+.2}% {:+.2}%, peak {:+.2}% ({:.4e} m vs {:.4e} m)",
        errs[0] * 100.0,
        errs[1] * 100.0,
        errs[2] * 100.0,
        (peak.0 / peak.1 - 1.0) * 100.0,
        peak.0,
        peak.1
    );
    // 3%, the reasons of tests/suite/cantilever.rs (same h/L = 0.1: shear deformation 0.7%, the clamp's
    // Poisson restraint, the load offset; the rest discretisation and interface)
    for e in errs.into_iter().chain([peak.0 / peak.1 - 1.0]) {
        assert!(e.abs() < 0.03, "{errs:?}, peak {peak:?}");
    }
}

#[test]
fn validation_errors_reach_the_logger_as_fmi2_error() {
    let fmu = fmu();
    // a scene file with a negative mass: parsed when the parameter is set, refused when the model
    // is built (after the overrides), at exitInitializationMode
    let mut s = Scene::three_point_bending();
    s.impactor.as_mut().unwrap().mass = -1.0;
    let path = temp("negative_mass.toml");
    std::fs::write(&path, s.to_toml()).unwrap();
    let i = fmu.instantiate("v", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), ERROR);
    let msg = i.messages().last().unwrap().clone();
    assert!(msg.contains("impactor.mass = -1e0 kg is invalid: in its physical range [1e-6, 1e5] kg"), "{msg}");
    // the override fixes it: impactor_mass set
    assert_eq!(i.reset(), OK);
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(i.set_real("impactor_mass", 0.125), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    // a DE material of nu = 0.3: refused with the scene's zone, valid with de_zone = none
    let mut s = Scene::three_point_bending();
    s.plies[0].material.poissons_ratio = 0.3;
    std::fs::write(&path, s.to_toml()).unwrap();
    let i = fmu.instantiate("n", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), ERROR);
    let msg = i.messages().last().unwrap().clone();
    assert!(msg.contains("plies[0].material.poissons_ratio = 3e-1 - is invalid: < 0.25"), "{msg}");
    assert_eq!(i.reset(), OK);
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("de_zone", "none"), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    // a file that does not parse is refused when set
    std::fs::write(&path, "length = 'long'").unwrap();
    let i = fmu.instantiate("p", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), ERROR);
    assert!(i.messages().last().unwrap().contains("negative_mass.toml"), "{:?}", i.messages());
    // an override that makes the preset invalid: r = 0.3 mm does not divide the 10 mm width;
    // found when the model is built, at exitInitializationMode
    assert_eq!(i.reset(), OK);
    assert_eq!(i.set_real("de_radius", 0.3e-3), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), ERROR);
    let msg = i.messages().last().unwrap().clone();
    assert!(msg.contains("length = 2e-1 m is invalid: a positive multiple of the cell size 2r = 6e-4 m"), "{msg}");
    // after a reset the instance works again
    assert_eq!(i.reset(), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("de_zone", "auto"), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    assert_eq!(i.do_step(0.0, 1e-5), OK);
    // unknown values of the string parameters
    let j = fmu.instantiate("w", None).unwrap();
    assert_eq!(j.set_string("de_zone", "everywhere"), ERROR);
    assert!(j.messages().last().unwrap().contains("de_zone = 'everywhere' is not scene, none, whole or auto"));
    assert_eq!(j.set_real("field_output_interval", -1e-5), ERROR);
    // the auto zone around nothing: a free block without impactor or force patch
    let s = Scene::glass_block("block", [10e-3, 4e-3, 4e-3], Material::GLASS);
    std::fs::write(&path, s.to_toml()).unwrap();
    assert_eq!(j.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(j.set_string("de_zone", "auto"), OK);
    assert_eq!(j.enter_initialization(), OK);
    assert_eq!(j.exit_initialization(), ERROR);
    let msg = j.messages().last().unwrap().clone();
    assert!(msg.contains("de_zone = auto - is invalid: an impactor or a force patch"), "{msg}");
}

/// Deflection, contact force and energy balance bits over `n` steps at r = 1 mm, reading the
/// stress outputs (von Mises, max principal) after every step or never; returns them too.
fn trajectory(fmu: &Fmu, scene: &str, read_stress: bool, n: usize) -> (Vec<[u64; 3]>, Vec<(f64, f64)>) {
    let i = fmu.instantiate("s", None).unwrap();
    assert_eq!(i.set_string("scene", scene), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    let (mut out, mut stress) = (vec![], vec![]);
    for k in 0..n {
        assert_eq!(i.do_step(k as f64 * 1e-5, 1e-5), OK);
        if read_stress {
            let (vm, mp) = (i.get_real("von_mises_stress"), i.get_real("max_principal_stress"));
            assert!(vm > 0.0 && mp.is_finite(), "{scene} step {k}: von Mises {vm:e}, max principal {mp:e}");
            stress.push((vm, mp));
        }
        out.push(["deflection", "contact_force", "energy_balance"].map(|v| i.get_real(v).to_bits()));
    }
    (out, stress)
}

/// The DE stress of Eq. (9) is evaluated only when asked for and reads the state only: reading
/// the stress outputs after every step leaves deflection, contact force and energy balance bit
/// for bit as they are without, elastic and with fracture on past the onset (~94 us at r = 1 mm)
/// too; and what is read is the stress of the impact at the probe.
#[test]
fn stress_output_on_or_off_gives_bit_identical_trajectories() {
    let fmu = fmu();
    for (scene, n) in [("three_point_bending", 10), ("three_point_bending_fracture", 12)] {
        let (with, stress) = trajectory(&fmu, scene, true, n);
        assert_eq!(with, trajectory(&fmu, scene, false, n).0, "{scene}");
        // What was read is the stress of the impact: the stress probe is the DE at the bottom
        // centre, under the impactor, where the impact bends the beam. There the stress is
        // uniaxial tension along the beam (the bottom face is traction-free, and the DE centre
        // r = 1 mm inside a 20 mm beam sees a transverse stress of a few per cent of the bending
        // stress), so at the step of the largest von Mises stress the largest principal stress
        // is positive and equal to it within 10% (measured +0.3% elastic, +2.3% fracture; a
        // compressive uniaxial state would give about 0, a sign error -1). And it is tens of
        // MPa (measured 22 and 87 MPa within 100 us; docs/validation.md's elastic peak at the probe over
        // 5 ms is 47 MPa, and the fracture preset reaches the 100 MPa strength at the onset):
        // above 1e7 Pa, which a stress in MPa or that of a beam the impact has not loaded would
        // not reach.
        let &(vm, mp) = stress.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap();
        println!("{scene}: largest von Mises stress {vm:.4e} Pa, max principal there {mp:.4e} Pa");
        assert!(vm > 1e7, "{scene}: von Mises stress peaks at {vm:e} Pa only");
        assert!((mp / vm - 1.0).abs() < 0.1, "{scene}: max principal {mp:e} Pa vs von Mises {vm:e} Pa");
    }
}

#[test]
fn field_output_writes_frames_at_the_interval_and_refuses_a_bad_directory() {
    let fmu = fmu();
    let dir = temp("vtk");
    let _ = std::fs::remove_dir_all(&dir);
    let i = fmu.instantiate("f", None).unwrap();
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("field_output_directory", dir.to_str().unwrap()), OK);
    assert_eq!(i.set_real("field_output_interval", 2e-5), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    for k in 0..5 {
        assert_eq!(i.do_step(k as f64 * 1e-5, 1e-5), OK, "{:?}", i.messages());
    }
    // frames at t = 0, 20 and 40 us
    let mut names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    let expected: Vec<String> =
        ["bonds", "de", "fe"].iter().flat_map(|k| (0..3).map(move |f| format!("{k}_{f:05}.vtk"))).collect();
    assert_eq!(names, expected);
    // a frame that cannot be written (the directory replaced by a file) is a warning, logged
    // under logStatusWarning: the step itself is done (fmi2OK), the time advances, and the frame
    // is written at the next step that can
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::write(&dir, "not a directory").unwrap();
    assert_eq!(i.do_step(5e-5, 1e-5), OK);
    assert!(i.warnings().last().is_some_and(|w| w.contains("field output to")), "{:?}", i.messages());
    std::fs::remove_file(&dir).unwrap();
    assert_eq!(i.do_step(6e-5, 1e-5), OK, "{:?}", i.messages());
    assert!(dir.join("de_00003.vtk").exists());
    // a directory that cannot be created (under a regular file)
    let file = temp("plain-file");
    std::fs::write(&file, "x").unwrap();
    let j = fmu.instantiate("g", None).unwrap();
    assert_eq!(j.set_real("de_radius", 1e-3), OK);
    assert_eq!(j.set_string("field_output_directory", file.join("vtk").to_str().unwrap()), OK);
    assert_eq!(j.enter_initialization(), OK);
    assert_eq!(j.exit_initialization(), ERROR);
    assert!(j.messages().last().unwrap().contains("field output to"), "{:?}", j.messages());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A laminated plate (issue 12) through the FMU: a scene file with an `fe_mesh`, simply
/// supported edges and a sphere striking at an angle; the FMU reads back the DE radius it
/// rounded and gives the impactor's in-plane force and motion.
#[test]
fn a_graded_plate_struck_at_an_angle_runs_through_the_fmu() {
    use laminated_glass::scene::{EdgeSupport, EdgeSupports, FeMesh, Impactor, Ply};
    let mut s = Scene::glass_block("plate", [0.1, 4.96e-3, 0.08], Material::GLASS);
    s.plies = vec![
        Ply {
            thickness: 2.1e-3,
            material: Material::GLASS,
            glass: true,
            visco_hyperelastic: None,
            tin_side: Default::default(),
        },
        Ply {
            thickness: 0.76e-3,
            material: Material::PVB,
            glass: false,
            visco_hyperelastic: None,
            tin_side: Default::default(),
        },
        Ply {
            thickness: 2.1e-3,
            material: Material::GLASS,
            glass: true,
            visco_hyperelastic: None,
            tin_side: Default::default(),
        },
    ];
    s.de_radius = 0.5e-3;
    s.fe_mesh = Some(FeMesh::default());
    s.edges = EdgeSupports::all(EdgeSupport::SimplySupported);
    // a 10 mm zone under the impact (a headform's `auto` zone, 93 mm, would reach the simply
    // supported edges of this 100 x 80 mm plate)
    s.de_zone = DeZone::Box { min: [0.045, 0.0, 0.035], max: [0.055, 4.96e-3, 0.045] };
    let (vx, vy) = (3.0, -5.0);
    s.impactor = Some(Impactor {
        center_z: Some(0.04),
        initial_velocity: vy,
        initial_tangential_velocity: [vx, 0.0],
        ..Impactor::rigid_headform(0.05)
    });
    s.probe = [0.05, 0.0, 0.04];
    s.stress_probe = s.probe;
    let path = temp("plate.toml");
    std::fs::write(&path, s.to_toml()).unwrap();
    let fmu = fmu();
    let i = fmu.instantiate("p", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK, "{:?}", i.messages());
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    // 2 FE layers per 2.1 mm glass ply, r = 0.5 mm asked: one lattice layer of 1.05 mm per FE
    // layer, r = 0.525 mm
    assert!((i.get_real("de_radius") - 0.525e-3).abs() < 1e-12, "{}", i.get_real("de_radius"));
    let h = 1e-5;
    let mut peak = 0.0f64;
    for k in 0..10 {
        assert_eq!(i.do_step(k as f64 * h, h), OK, "{:?}", i.messages());
        peak = peak.max(i.get_real("contact_force"));
    }
    let (x, fx) = (i.get_real("impactor_displacement_x"), i.get_real("contact_force_x"));
    println!("plate through the FMU: peak contact force {peak:.0} N, lateral {fx:.2} N, impactor moved {x:.4e} m in x");
    assert!(peak > 0.0);
    // frictionless: the tangential velocity changes only through the tilt of the normals, a
    // fraction of a per cent over 0.1 ms at these forces
    assert!((x / (vx * 10.0 * h) - 1.0).abs() < 0.01, "{x:e}");
    // no z-velocity: only the zone's asymmetry about z = 40 mm (its lattice is snapped to
    // multiples of 2r from the plate's corner) pushes it in z
    let z = i.get_real("impactor_displacement_z");
    assert!(z.abs() < 1e-3 * x.abs(), "{z:e}");
    std::fs::remove_file(&path).ok();
}

/// The `accuracy` parameter (issue 14) on the cantilever preset: unset, the scene's level
/// (`balanced`, r = 0.5 mm); `draft` doubles r, and with it the step and the lattice's cell; an
/// explicit `de_radius` wins over the level; an unknown level is refused by name and the instance
/// keeps its parameters; a scene file's own level is read back unless the parameter moves it.
#[test]
fn accuracy_picks_the_resolution_and_explicit_parameters_win() {
    let fmu = fmu();
    let run = |scene: &str, level: Option<&str>, r: Option<f64>| {
        let i = fmu.instantiate("a", None).unwrap();
        assert_eq!(i.set_string("scene", scene), OK, "{:?}", i.messages());
        if let Some(l) = level {
            assert_eq!(i.set_string("accuracy", l), OK);
        }
        if let Some(r) = r {
            assert_eq!(i.set_real("de_radius", r), OK);
        }
        assert_eq!(i.set_string("accuracy", "fine"), ERROR);
        let msg = i.messages().last().unwrap().clone();
        assert!(msg.contains("accuracy = 'fine' is not draft, balanced or converged"), "{msg}");
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
        let out = (i.get_string("accuracy"), i.get_real("de_radius"), i.get_real("stable_time_step"));
        (out, i.get_real("estimated_cost"))
    };
    let ((level, r, dt), cost) = run("cantilever", None, None);
    assert_eq!((level.as_str(), r), ("balanced", 0.5e-3));
    let ((level_d, r_d, dt_d), cost_d) = run("cantilever", Some("draft"), None);
    assert_eq!((level_d.as_str(), r_d), ("draft", 1e-3));
    // the stability limit of the lattice and the grid scales with the cell size r, that of the
    // links (K_c = alpha r^2 on masses ~ r^3, alpha fixed per mm) with r^(1/2): the step at twice
    // r grows by a factor between sqrt(2) and 2 (3% for the limit's measurement, a Lanczos
    // estimate capped by a bound)
    let grew = dt_d / dt;
    assert!(grew > 2f64.sqrt() * 0.97 && grew < 2.0 * 1.03, "step {dt_d:e} at draft against {dt:e}");
    // 1/8 of the cells at 1.7 times the step
    assert!(cost / cost_d > 10.0, "estimated cost {cost_d:e} at draft against {cost:e}");
    // explicit wins: the same scene as balanced, labelled draft
    let ((level_x, r_x, dt_x), _) = run("cantilever", Some("draft"), Some(0.5e-3));
    assert_eq!((level_x.as_str(), r_x, dt_x), ("draft", 0.5e-3, dt));
    // a file at draft that gives no radius, read back as the file has it, and moved by the parameter
    let text = Scene::cantilever(2e-3).to_toml();
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with("de_radius") && !l.starts_with("accuracy"))
        .map(|l| format!("{l}\n"))
        .collect();
    let path = temp("draft.toml");
    std::fs::write(&path, format!("accuracy = \"draft\"\n{body}")).unwrap();
    let file = path.to_str().unwrap();
    let ((level_f, r_f, dt_f), _) = run(file, None, None);
    assert_eq!((level_f.as_str(), r_f, dt_f), ("draft", 1e-3, dt_d));
    let ((level_b, r_b, dt_b), _) = run(file, Some("balanced"), None);
    assert_eq!((level_b.as_str(), r_b, dt_b), ("balanced", 0.5e-3, dt));
}
