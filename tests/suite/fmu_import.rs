//! The FMU's C API driven through a real importer (libloading + quick-xml, reading the value
//! references from modelDescription.xml): presets and input modes give exactly what the Rust
//! model gives, instances are independent (interleaved and on threads), reset and FMU-state
//! round trips are bit-identical, and wrong calls return errors with messages instead of
//! crashing.

use fmi2_importer as importer;
use lg_testkit as common;

use importer::{Fmu, DISCARD, ERROR, OK};
use laminated_glass::scene::Scene;
use laminated_glass::solver::{Drive, Inputs, Model};

fn fmu() -> Fmu {
    let dir = common::unpacked_fmu();
    Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))
        .unwrap_or_else(|e| panic!("{e}: {}", common::BUILD_FMU_FIRST))
}

const H: f64 = 1e-5;

/// Inputs (force, position, velocity) as a function of time.
type InputFn = fn(f64) -> (f64, f64, f64);

/// Runs an instance at r = 1 mm for `n` communication steps; returns the deflection history.
fn run_fmu(
    inst: &importer::Instance,
    scene: &str,
    mode: i32,
    n: usize,
    input: impl Fn(f64) -> (f64, f64, f64),
) -> Vec<(f64, f64)> {
    assert_eq!(inst.set_string("scene", scene), OK);
    assert_eq!(inst.set_integer("input_mode", mode), OK);
    assert_eq!(inst.set_real("de_radius", 1e-3), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_initialization(), OK);
    assert_eq!(inst.exit_initialization(), OK, "{:?}", inst.messages());
    let mut out = vec![];
    for k in 0..n {
        let t = k as f64 * H;
        let (f, p, v) = input(t);
        assert_eq!(inst.set_real("impactor_force", f), OK);
        assert_eq!(inst.set_real("impactor_position", p), OK);
        assert_eq!(inst.set_real("impactor_velocity", v), OK);
        assert_eq!(inst.do_step(t, H), OK, "{:?}", inst.messages());
        out.push((inst.get_real("deflection"), inst.get_real("contact_force")));
    }
    out
}

fn run_model(scene: &str, drive: Drive, n: usize, input: impl Fn(f64) -> (f64, f64, f64)) -> Vec<(f64, f64)> {
    let mut s = Scene::preset(scene).unwrap();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    m.set_drive(drive).unwrap();
    let mut out = vec![];
    for k in 0..n {
        let (force, position, velocity) = input(k as f64 * H);
        m.advance(H, &Inputs { force, position, velocity }).unwrap();
        // the FMU evaluates its outputs at the communication point
        m.compute_forces::<false>();
        out.push((m.deflection(), m.contact_force()));
    }
    out
}

#[test]
fn presets_and_input_modes_match_the_rust_model_exactly() {
    let fmu = fmu();
    let cases: [(&str, i32, Drive, InputFn); 4] = [
        ("three_point_bending", 3, Drive::Free, |_| (0.0, 0.0, 0.0)),
        ("laminated_beam", 3, Drive::Free, |_| (-20.0, 0.0, 0.0)),
        ("cantilever", 1, Drive::Force, |t| (-147.0 * (t / 2e-3).min(1.0), 0.0, 0.0)),
        ("three_point_bending", 2, Drive::Motion, |t| (0.0, -0.5 * t, -0.5)),
    ];
    for (scene, mode, drive, input) in cases {
        let inst = fmu.instantiate("a", None).unwrap();
        let a = run_fmu(&inst, scene, mode, 10, input);
        let b = run_model(scene, drive, 10, input);
        assert_eq!(a, b, "{scene} mode {mode}");
        assert!(a.iter().any(|&(d, _)| d != 0.0), "{scene} mode {mode} did move");
    }
    // force mode on an impact scene: the footprint is the patch
    let inst = fmu.instantiate("b", None).unwrap();
    let a = run_fmu(&inst, "three_point_bending", 1, 10, |_| (-500.0, 0.0, 0.0));
    assert_eq!(a, run_model("three_point_bending", Drive::Force, 10, |_| (-500.0, 0.0, 0.0)));
}

#[test]
fn instances_are_independent_interleaved_and_on_threads() {
    let fmu = fmu();
    let single = {
        let i = fmu.instantiate("single", None).unwrap();
        run_fmu(&i, "three_point_bending", 3, 6, |_| (0.0, 0.0, 0.0))
    };
    // interleaved: two instances stepped alternately
    let (a, b) = (fmu.instantiate("a", None).unwrap(), fmu.instantiate("b", None).unwrap());
    for i in [&a, &b] {
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK);
    }
    let mut ra = vec![];
    for k in 0..6 {
        for (n, i) in [&a, &b].into_iter().enumerate() {
            assert_eq!(i.do_step(k as f64 * H, H), OK);
            if n == 0 {
                ra.push((i.get_real("deflection"), i.get_real("contact_force")));
            }
        }
    }
    assert_eq!(ra, single);
    // threads
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|n| {
                let fmu = &fmu;
                s.spawn(move || {
                    let i = fmu.instantiate(&format!("t{n}"), None).unwrap();
                    run_fmu(&i, "three_point_bending", 3, 6, |_| (0.0, 0.0, 0.0))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|r| *r == single));
}

#[test]
fn reset_and_fmu_state_round_trips_are_bit_identical() {
    let fmu = fmu();
    let i = fmu.instantiate("r", None).unwrap();
    let first = run_fmu(&i, "three_point_bending", 3, 4, |_| (0.0, 0.0, 0.0));
    assert_eq!(i.terminate(), OK);
    assert_eq!(i.reset(), OK);
    let again = run_fmu(&i, "three_point_bending", 3, 4, |_| (0.0, 0.0, 0.0));
    assert_eq!(first, again, "rerun after reset");
    // state at t = 4H, run on, restore, run on again
    let (s, state) = i.get_state();
    assert_eq!(s, OK);
    let on = |i: &importer::Instance| {
        (4..7)
            .map(|k| {
                assert_eq!(i.do_step(k as f64 * H, H), OK);
                (i.get_real("deflection"), i.get_real("energy_balance"))
            })
            .collect::<Vec<_>>()
    };
    let a = on(&i);
    assert_eq!(i.set_state(state), OK);
    let b = on(&i);
    assert_eq!(a, b);
    assert_eq!(i.free_state(state), OK);
    let (s, t) = i.last_successful_time();
    assert_eq!((s, t), (OK, 7.0 * H));
}

#[test]
fn wrong_calls_give_errors_with_messages_and_leave_the_instance_usable() {
    let fmu = fmu();
    assert!(fmu.instantiate("g", Some("{not-the-guid}")).is_err_and(|m| m.iter().any(|s| s.contains("GUID"))));
    let i = fmu.instantiate("w", None).unwrap();
    assert_eq!(i.do_step(0.0, H), ERROR, "DoStep before initialization");
    assert!(i.messages().last().unwrap().contains("not allowed in state Instantiated"));
    assert_eq!(i.set_real_vr(9999, 1.0), ERROR);
    assert!(i.messages().last().unwrap().contains("unknown value reference 9999"));
    assert_eq!(i.set_real("de_radius", -1.0), ERROR);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("coupling", "glue"), ERROR);
    // '%' in a message reaches the importer escaped for printf, and reads back as itself
    assert_eq!(i.set_string("coupling", "100%"), ERROR);
    assert!(i.messages().last().unwrap().contains("coupling = '100%'"), "{:?}", i.messages());
    assert!(i.messages().iter().all(|m| !m.starts_with("UNESCAPED")));
    assert_eq!(i.set_string("scene", "no_such_scene"), ERROR);
    assert_eq!(i.setup(0.0, Some(3.0 * H)), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.set_real("deflection", 1.0), ERROR, "outputs cannot be set");
    assert_eq!(i.set_real("de_radius", 2e-3), ERROR, "fixed parameters cannot change after initialization");
    assert_eq!(i.set_real("impactor_force", f64::NAN), ERROR);
    assert!(i.messages().last().unwrap().contains("not finite"));
    assert_eq!(i.do_step(0.0, -H), ERROR);
    assert_eq!(i.do_step(0.0, f64::NAN), ERROR);
    assert_eq!(i.do_step(1.0, H), ERROR, "wrong communication point");
    assert_eq!(i.do_step(0.0, 10.0 * H), ERROR, "past the stop time");
    assert!(i.messages().last().unwrap().contains("stopTime"));
    // after all that, the instance still steps and its outputs are finite
    assert_eq!(i.do_step(0.0, H), OK, "{:?}", i.messages());
    assert!(i.get_real("deflection").is_finite());
    assert_eq!(i.get_integer("broken_bonds"), 0);
    assert!(!i.get_boolean("crack"));
    assert_eq!(i.get_real("crack_time"), -1.0);
    assert_eq!(i.terminated_status(), (OK, false));
}

/// The motion (2) and free (3) input modes act on an impactor: on the cantilever, which has
/// none, they are refused at `fmi2ExitInitializationMode` (when the model is built) with a
/// message naming the mode's need and the scene, and after `fmi2Reset` the same instance
/// initialises in force mode (1), the cantilever's own.
#[test]
fn modes_that_need_an_impactor_are_refused_at_initialization() {
    let fmu = fmu();
    for mode in [2, 3] {
        let i = fmu.instantiate("c", None).unwrap();
        assert_eq!(i.set_string("scene", "cantilever"), OK);
        assert_eq!(i.set_integer("input_mode", mode), OK);
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), ERROR, "input_mode = {mode}");
        let msg = i.messages().last().unwrap().clone();
        assert!(msg.contains("needs an impactor") && msg.contains("'cantilever'"), "input_mode = {mode}: {msg}");
        assert_eq!(i.reset(), OK);
        assert_eq!(i.set_string("scene", "cantilever"), OK);
        assert_eq!(i.set_integer("input_mode", 1), OK);
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    }
}

/// Loading the shared library, instantiating, initialising, one communication step, freeing
/// the instance and unloading the library, twenty times in a row (as a host that reloads the
/// FMU for every run does): no load or unload crashes, and as the library keeps no global state
/// every load gives bit-identical outputs, with the impactor already pushing on the glass.
#[test]
fn load_run_unload_twenty_times() {
    let mut first = None;
    for k in 0..20 {
        let fmu = fmu();
        let i = fmu.instantiate(&format!("l{k}"), None).unwrap();
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK);
        assert_eq!(i.do_step(0.0, H), OK);
        let out = ["deflection", "contact_force", "energy_balance"].map(|v| i.get_real(v));
        assert!(out.iter().all(|v| v.is_finite()) && out[1] > 0.0, "load {k}: {out:?}");
        let first = first.get_or_insert(out.map(f64::to_bits));
        assert_eq!(out.map(f64::to_bits), *first, "load {k}: {out:?}");
        drop(i);
        drop(fmu);
    }
}

#[test]
fn divergence_is_a_discard_with_terminated_set() {
    // A force of 1e9 N (the top of the input range) on the cantilever's load line tears the
    // beam apart within a few steps (no step is above the stability limit any more: the step is
    // at most the measured limit): the run must blow up, and the FMU must say so instead of
    // returning non-finite outputs.
    let fmu = fmu();
    let i = fmu.instantiate("d", None).unwrap();
    assert_eq!(i.set_string("scene", "cantilever"), OK);
    assert_eq!(i.set_integer("input_mode", 1), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.set_real("impactor_force", -1e9), OK);
    let mut discarded = None;
    for k in 0..400 {
        let s = i.do_step(k as f64 * H, H);
        if s == DISCARD {
            discarded = Some(k);
            break;
        }
        assert_eq!(s, OK);
        assert!(i.get_real("deflection").is_finite());
    }
    let k = discarded.expect("the unstable run diverged");
    // logged where a Discard belongs
    assert!(i.log_entries().iter().any(|m| m.0 == DISCARD && m.1 == "logStatusDiscard" && m.2.contains("diverged")));
    assert_eq!(i.terminated_status(), (OK, true));
    assert_eq!(i.last_successful_time(), (OK, k as f64 * H));
    assert_eq!(i.do_step(k as f64 * H, H), ERROR, "no step after a discard");
}

#[test]
fn serialized_state_restores_bit_for_bit_in_another_instance() {
    let fmu = fmu();
    let a = fmu.instantiate("src", None).unwrap();
    run_fmu(&a, "three_point_bending", 3, 3, |_| (0.0, 0.0, 0.0));
    let (s, state) = a.get_state();
    assert_eq!(s, OK);
    let bytes = a.serialize_state(state).unwrap();
    assert_eq!(a.free_state(state), OK);
    let on = |i: &importer::Instance| {
        (3..6)
            .map(|k| {
                assert_eq!(i.do_step(k as f64 * H, H), OK, "{:?}", i.messages());
                (i.get_real("deflection"), i.get_real("contact_force"), i.get_real("energy_balance"))
            })
            .collect::<Vec<_>>()
    };
    let expected = on(&a);
    // a fresh instance, restored from the bytes only
    let b = fmu.instantiate("dst", None).unwrap();
    let (s, restored) = b.deserialize_state(&bytes);
    assert_eq!(s, OK, "{:?}", b.messages());
    assert_eq!(b.set_state(restored), OK);
    assert_eq!(on(&b), expected);
    assert_eq!(b.free_state(restored), OK);
    // corrupt or foreign bytes are refused with a message
    assert_eq!(b.deserialize_state(b"not a state at all").0, ERROR);
    assert!(b.messages().last().unwrap().contains("not a serialized LaminatedGlass FMU state"));
    let mut truncated = bytes.clone();
    truncated.truncate(bytes.len() / 2);
    assert_eq!(b.deserialize_state(&truncated).0, ERROR);
}

#[test]
fn scene_files_absolute_and_relative_to_resources() {
    let fmu = fmu();
    // the packaged presets, by relative path, run exactly like the built-in ones
    let by_name = {
        let i = fmu.instantiate("n", None).unwrap();
        run_fmu(&i, "cantilever", 1, 3, |_| (-147.0, 0.0, 0.0))
    };
    let by_file = {
        let i = fmu.instantiate("f", None).unwrap();
        run_fmu(&i, "cantilever.toml", 1, 3, |_| (-147.0, 0.0, 0.0))
    };
    assert_eq!(by_name, by_file);
    // a scene of other dimensions, by absolute path, matches the Rust model of the same file
    let mut s = Scene::cantilever(4e-3);
    s.name = "long cantilever".into();
    s.length = 160e-3;
    s.force_patch.as_mut().unwrap().x = 158e-3;
    s.probe = [160e-3, 12e-3, 10e-3];
    let path = std::env::temp_dir().join(format!("lg-long-{}.toml", std::process::id()));
    std::fs::write(&path, s.to_toml()).unwrap();
    let i = fmu.instantiate("abs", None).unwrap();
    let a = run_fmu(&i, path.to_str().unwrap(), 1, 3, |_| (-147.0, 0.0, 0.0));
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    m.set_drive(Drive::Force).unwrap();
    let mut b = vec![];
    for _ in 0..3 {
        m.advance(H, &Inputs { force: -147.0, ..Default::default() }).unwrap();
        m.compute_forces::<false>();
        b.push((m.deflection(), m.contact_force()));
    }
    assert_eq!(a, b);
    let bad = fmu.instantiate("bad", None).unwrap();
    assert_eq!(bad.set_string("scene", "missing.toml"), ERROR);
    assert!(bad.messages().last().unwrap().contains("missing.toml"));
}

/// Reads the named outputs, each as bits (a Real's `to_bits`, an Integer, a Boolean as 0 or 1).
fn output_bits(fmu: &Fmu, i: &importer::Instance, names: &[&str]) -> Vec<u64> {
    names
        .iter()
        .map(|&n| match fmu.vr(n).0 {
            importer::Kind::Real => i.get_real(n).to_bits(),
            importer::Kind::Integer => i.get_integer(n) as u32 as u64,
            importer::Kind::Boolean => i.get_boolean(n) as u64,
            importer::Kind::String => unreachable!("no String output"),
        })
        .collect()
}

/// `<ModelStructure>` declares each output's dependencies (FMI 2.0 section 2.2.8), and they are
/// true: after setting each input, in every input mode, at initialisation and between steps,
/// exactly the outputs that declare it move before a step (none do: a declared dependency would
/// make a host see an algebraic loop through the headform coupling, and OMSimulator reported one
/// while no output declared any). The initial values declare the parameters the model is built
/// from and none of the run controls: each run control changed alone leaves every initial
/// value's bits as they were, and each declared parameter moves at least one.
#[test]
fn outputs_move_with_exactly_the_knowns_they_declare() {
    use laminated_glass::fmi2::variables::{Causality, RUN_CONTROLS, VARIABLES};
    let fmu = fmu();
    let (outputs, initial) = importer::model_structure(&fmu.xml).unwrap();
    let declared = VARIABLES.iter().filter(|v| v.causality == Causality::Output).count();
    assert_eq!((outputs.len(), initial.len()), (declared, declared));
    let names: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
    let inputs = ["impactor_force", "impactor_position", "impactor_velocity"];
    let check = |i: &importer::Instance, unknowns: &[importer::Unknown], when: &str| {
        for (input, change) in inputs.iter().zip([-50.0, -1e-5, -1.0]) {
            let before = output_bits(&fmu, i, &names);
            let value = i.get_real(input);
            assert_eq!(i.set_real(input, value + change), OK);
            let after = output_bits(&fmu, i, &names);
            for ((name, deps), (b, a)) in unknowns.iter().zip(before.iter().zip(&after)) {
                let deps = deps.as_ref().unwrap_or_else(|| panic!("{name} declares no dependencies"));
                let listed = deps.iter().any(|d| d == input);
                assert_eq!(a != b, listed, "{name} after {input} changed {when}: declared {deps:?}");
            }
            assert_eq!(i.set_real(input, value), OK);
        }
    };
    for mode in [1, 2, 3] {
        let i = fmu.instantiate("deps", None).unwrap();
        assert_eq!(i.set_integer("input_mode", mode), OK);
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_initialization(), OK);
        check(&i, &initial, &format!("in initialisation mode, input_mode {mode}"));
        assert_eq!(i.exit_initialization(), OK);
        // into contact: a force on the patch, the block moving down at 1 m/s
        for k in 0..3 {
            let t = k as f64 * H;
            assert_eq!(i.set_real("impactor_force", -100.0), OK);
            assert_eq!(i.set_real("impactor_position", -t), OK);
            assert_eq!(i.set_real("impactor_velocity", -1.0), OK);
            assert_eq!(i.do_step(t, H), OK);
        }
        assert!(i.get_real("contact_force") != 0.0 || mode == 1, "input_mode {mode}: in contact");
        check(&i, &outputs, &format!("after 3 steps, input_mode {mode}"));
    }
    // the initial values' parameters: the model's, not the run controls, and no input
    let model_parameters: Vec<&str> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !RUN_CONTROLS.contains(&v.name))
        .map(|v| v.name)
        .collect();
    for (name, deps) in &initial {
        let deps: Option<Vec<&str>> = deps.as_ref().map(|d| d.iter().map(String::as_str).collect());
        assert_eq!(deps.as_ref(), Some(&model_parameters), "{name}");
    }
    let initial_values = |set: &dyn Fn(&importer::Instance)| {
        let i = fmu.instantiate("initial", None).unwrap();
        assert_eq!(i.set_string("accuracy", "draft"), OK);
        set(&i);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_initialization(), OK);
        output_bits(&fmu, &i, &names)
    };
    let base = initial_values(&|_| {});
    let dir = std::env::temp_dir().join(format!("lg_deps_{}", std::process::id()));
    let dir = dir.to_str().unwrap().to_string();
    let run_controls: [(&str, &dyn Fn(&importer::Instance) -> i32); 6] = [
        ("field_output_directory", &|i| i.set_string("field_output_directory", &dir)),
        ("field_output_interval", &|i| i.set_real("field_output_interval", 3e-5)),
        ("do_step_time_limit", &|i| i.set_real("do_step_time_limit", 100.0)),
        ("max_internal_steps", &|i| i.set_integer("max_internal_steps", 7)),
        ("threads", &|i| i.set_integer("threads", 1)),
        ("memory_limit", &|i| i.set_real("memory_limit", 1e10)),
    ];
    assert_eq!(run_controls.map(|r| r.0), RUN_CONTROLS);
    for (name, set) in run_controls {
        assert_eq!(initial_values(&|i| assert_eq!(set(i), OK, "{name}")), base, "{name} moved an initial value");
    }
    let _ = std::fs::remove_dir_all(&dir);
    // each declared parameter moves some initial value (the default scene at draft, r = 1 mm;
    // the far field splits off at a step of 0.45 of the limit, as a fracture scene steps)
    let parameters: [(&str, &dyn Fn(&importer::Instance) -> i32); 12] = [
        ("scene", &|i| i.set_string("scene", "laminated_beam")),
        ("input_mode", &|i| i.set_integer("input_mode", 2)),
        ("de_radius", &|i| i.set_real("de_radius", 0.5e-3)),
        ("penalty_scale", &|i| i.set_real("penalty_scale", 1.0)),
        ("coupling", &|i| i.set_string("coupling", "surface_center")),
        ("fracture", &|i| i.set_boolean("fracture", true)),
        ("de_zone", &|i| i.set_string("de_zone", "none")),
        ("impactor_mass", &|i| i.set_real("impactor_mass", 0.25)),
        ("impactor_initial_velocity", &|i| i.set_real("impactor_initial_velocity", -2.0)),
        ("time_step_safety", &|i| i.set_real("time_step_safety", 0.5)),
        ("multi_rate", &|i| i.set_integer("multi_rate", 4) | i.set_real("time_step_safety", 0.45)),
        ("accuracy", &|i| i.set_string("accuracy", "balanced")),
    ];
    let mut seen = std::collections::BTreeSet::new();
    let slower = initial_values(&|i| assert_eq!(i.set_real("time_step_safety", 0.45), OK));
    for (name, set) in parameters {
        seen.insert(name);
        let against = if name == "multi_rate" { &slower } else { &base };
        assert_ne!(&initial_values(&|i| assert_eq!(set(i), OK, "{name}")), against, "{name} moved no initial value");
    }
    // the seed draws the glass's strengths, which act from the first step on and show in no
    // initial value (its effect on a run: glass_strength::); declared a dependency all the same,
    // as the initial unknowns depend on the scene it seeds
    assert_eq!(initial_values(&|i| assert_eq!(i.set_integer("seed", 7), OK, "seed")), base, "seed");
    seen.insert("seed");
    let mut listed = model_parameters.clone();
    listed.sort();
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), listed, "every declared parameter tried");
}

/// Every output's bits after each of `n` communication steps of the laminated beam at draft in
/// free mode (the upper ply cracks at 77.7 us), starting at `start` s, the communication points
/// as `point(k)` (s from the start; the host's t = start + point(k), h = point(k + 1) - point(k)).
fn beam_draft_run(fmu: &Fmu, start: f64, n: usize, point: impl Fn(usize) -> f64) -> Vec<Vec<u64>> {
    let (outputs, _) = importer::model_structure(&fmu.xml).unwrap();
    let names: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
    let i = fmu.instantiate("host", None).unwrap();
    assert_eq!(i.set_string("scene", "laminated_beam"), OK);
    assert_eq!(i.set_string("accuracy", "draft"), OK);
    assert_eq!(i.set_integer("input_mode", 3), OK);
    assert_eq!(i.setup(start, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    (0..n)
        .map(|k| {
            let t = start + point(k);
            assert_eq!(i.do_step(t, start + point(k + 1) - t), OK, "{:?}", i.messages());
            output_bits(fmu, &i, &names)
        })
        .collect()
}

/// Hosts form their communication times differently (issue 25: fmpy and OMSimulator summed
/// steps of 1e-5 s and gave the laminated beam at draft a peak force of 4044.07 N, libcosim
/// counts nanoseconds and gave 3207.99 N, after the crack at 77.7 us). The FMU snaps each point
/// to its clock of whole nanoseconds: times by repeated addition, as k h, from integer
/// nanoseconds, as fmpy's simulate_fmu forms them (start + k h and h as the difference of two),
/// or off the grid by 0.3 ns give every output's bits alike at every point, and so does the same
/// run started at t = 0.5 s (in FMI time: crack_time, the HIC window and the peak's time are
/// 0.5 s later, the same addition of the start time). A point 2 ns off, past the half-tick, is
/// another run from there on: the comparisons above could fail.
#[test]
fn communication_times_formed_by_every_host_give_the_same_bits() {
    let fmu = fmu();
    let n = 10;
    let sums: Vec<f64> =
        (0..=n).scan(0.0, |t, k| Some(if k == 0 { 0.0 } else { *t + H }).inspect(|v| *t = *v)).collect();
    let reference = beam_draft_run(&fmu, 0.0, n, |k| sums[k]);
    let (outputs, _) = importer::model_structure(&fmu.xml).unwrap();
    let at = |name: &str| outputs.iter().position(|(n, _)| n == name).unwrap();
    let last = &reference[n - 1];
    let (crack_time, peak) = (
        f64::from_bits(last[at("crack_time")]),
        reference.iter().map(|r| f64::from_bits(r[at("contact_force")])).fold(0.0, f64::max),
    );
    println!("laminated beam at draft, 0.1 ms in steps of 1e-5 s: crack at {crack_time:.6e} s, peak force {peak:.6} N, {} broken bonds", last[at("broken_bonds")]);
    assert!(
        crack_time > 0.0 && crack_time < 9e-5,
        "the run cracks, so a last-bit difference would grow: {crack_time:e}"
    );
    // (fmpy's simulate_fmu forms start + k h and h as the difference of two such points, as
    // `beam_draft_run` does with every way here; OMSimulator and scripts sum, as `sums`)
    let ways: [(&str, Box<dyn Fn(usize) -> f64>); 3] = [
        ("k h", Box::new(|k| k as f64 * H)),
        ("integer nanoseconds", Box::new(|k| (k as u64 * 10_000) as f64 / 1e9)),
        ("0.3 ns off", Box::new(|k| k as f64 * H + [0.0, 0.3e-9, -0.3e-9][if k == 0 { 0 } else { 1 + k % 2 }])),
    ];
    for (way, point) in ways {
        assert!(beam_draft_run(&fmu, 0.0, n, point) == reference, "times as {way}: other bits");
    }
    let later = beam_draft_run(&fmu, 0.5, n, |k| k as f64 * H);
    let fmi_times = [at("crack_time"), at("hic_t1"), at("hic_t2"), at("peak_head_acceleration_time")];
    for (k, (a, b)) in later.iter().zip(&reference).enumerate() {
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            let (x, y) = (f64::from_bits(*x), f64::from_bits(*y));
            let want = if fmi_times.contains(&j) && y >= 0.0 { 0.5 + y } else { y };
            assert_eq!(x.to_bits(), want.to_bits(), "start 0.5 s, step {k}, {}: {x:e} vs {want:e}", outputs[j].0);
        }
    }
    let off = beam_draft_run(&fmu, 0.0, n, |k| k as f64 * H + if k == 5 { 2e-9 } else { 0.0 });
    // (the step to point 5 is the fifth: outputs 0..4 are before it)
    assert!(
        off[..4] == reference[..4] && off[n - 1] != reference[n - 1],
        "a point 2 ns off changes the run from there"
    );
}

/// A communication step that could never finish (issue 25: a fuzzer's `fmi2DoStep(t, h =
/// 1e300)` on the default scene without a stop time asked for ~1e307 internal steps and held
/// the host) is refused at the call with fmi2Error, naming h, the step count and the guards,
/// before any work: h beyond the clock's 2^53 ns (104 days), and h whose estimated wall time is
/// above 1e6 s (1e5 s of the default scene: 3e9 s). The instance stays usable: the next step of
/// 1e-5 s is fmi2OK and gives the run an instance that was never refused gives, to the bit. A
/// watchdog fails the test instead of hanging if a call does not return within 120 s.
#[test]
fn a_step_that_cannot_finish_is_refused_at_once() {
    let fmu = fmu();
    let start = |name: &str| {
        let i = fmu.instantiate(name, None).unwrap();
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK);
        i
    };
    let i = start("huge");
    let (done, wait) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        if wait.recv_timeout(std::time::Duration::from_secs(120)).is_err() {
            eprintln!("fmi2DoStep with a huge h did not return within 120 s");
            std::process::abort();
        }
    });
    for h in [1e300, 1e7, 1e5] {
        assert_eq!(i.do_step(0.0, h), ERROR, "h = {h:e}");
        let m = i.messages().last().cloned().unwrap();
        println!("h = {h:e}: {m}");
        for part in [
            format!("communicationStepSize = {h:.6e} s"),
            "internal steps".into(),
            "max_internal_steps".into(),
            "do_step_time_limit".into(),
            "refused before any work".into(),
        ] {
            assert!(m.contains(&part), "h = {h:e}: '{part}' not in {m}");
        }
    }
    done.send(()).unwrap();
    assert_eq!(i.do_step(0.0, H), OK, "usable after the refusals");
    let fresh = start("fresh");
    assert_eq!(fresh.do_step(0.0, H), OK);
    for name in ["deflection", "contact_force", "energy_balance"] {
        assert_eq!(i.get_real(name).to_bits(), fresh.get_real(name).to_bits(), "{name}");
    }
}

/// The users' scene starts in a host that fails on any status but fmi2OK (OMSimulator):
/// windshield_headform with its DE zone (`de_zone = auto`) initialises with fmi2OK, its
/// estimated cost (2.0e5 wall s per simulated s, above the 1e5 that is warned of) logged as a
/// warning under logStatusWarning with status fmi2Warning; as it is (FE only), with no warning.
#[test]
fn the_windshield_initialises_with_ok_and_its_cost_logged() {
    let fmu = fmu();
    let plain = fmu.instantiate("windshield_fe", None).unwrap();
    assert_eq!(plain.set_string("scene", "windshield_headform"), OK);
    assert_eq!(plain.setup(0.0, None), OK);
    assert_eq!(plain.enter_initialization(), OK);
    assert_eq!(plain.exit_initialization(), OK, "{:?}", plain.messages());
    println!("FE only: estimated cost {:.3e}; {:?}", plain.get_real("estimated_cost"), plain.warnings());
    assert!(plain.warnings().iter().all(|w| !w.contains("cannot crack")), "{:?}", plain.warnings());
    let i = fmu.instantiate("windshield", None).unwrap();
    assert_eq!(i.set_string("scene", "windshield_headform"), OK);
    assert_eq!(i.set_string("de_zone", "auto"), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
    let warnings = i.warnings();
    println!("{warnings:?}");
    assert!(
        warnings.iter().any(|w| w.contains("wall s per simulated s") && w.contains("more than 1e5")),
        "{warnings:?}"
    );
    assert!(i.get_real("estimated_cost") > 1e5);
}

/// libcosim sets every start value again in each of its initialisation iterations: a parameter
/// set to the value it has keeps the model built (one "built scene" event), one set to another
/// value builds it anew, and a run control (`do_step_time_limit`) never drops it.
#[test]
fn a_parameter_set_to_its_value_keeps_the_built_model() {
    let fmu = fmu();
    let i = fmu.instantiate("again", None).unwrap();
    assert_eq!(i.set_debug_logging(true, &["logEvents"]), OK);
    let builds = || i.messages().iter().filter(|m| m.starts_with("built scene")).count();
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("scene", "three_point_bending"), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    let cost = i.get_real("estimated_cost");
    assert_eq!(builds(), 1);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_string("scene", "three_point_bending"), OK);
    assert_eq!(i.set_real("do_step_time_limit", 60.0), OK);
    assert_eq!(i.get_real("estimated_cost"), cost);
    assert_eq!(builds(), 1, "{:?}", i.messages());
    assert_eq!(i.set_real("de_radius", 0.5e-3), OK);
    assert!(i.get_real("estimated_cost") > cost);
    assert_eq!(builds(), 2);
}

/// `internal_steps` (the output added as one row of the variable table, issue 26) counts the
/// model's steps: 0 at initialisation, then per communication step of h the ceil(h / dt) steps
/// of at most dt that land on its end (`stable_time_step` is dt; the default scene steps the
/// whole model at dt), and it travels with an FMU state.
#[test]
fn internal_steps_count_the_steps_behind_each_communication_step() {
    let fmu = fmu();
    let i = fmu.instantiate("steps", None).unwrap();
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.get_integer("internal_steps"), 0);
    let dt = i.get_real("stable_time_step");
    assert_eq!(i.get_integer("step_ratio"), 1);
    let (mut t, mut expected) = (0.0, 0);
    for h in [1e-5, 2.5e-6, 1e-5, 3e-7] {
        assert_eq!(i.do_step(t, h), OK);
        t += h;
        expected += (h / dt).ceil() as i32;
        assert_eq!(i.get_integer("internal_steps"), expected, "after h = {h:e} s (dt = {dt:e} s)");
    }
    let (st, state) = i.get_state();
    assert_eq!(st, OK);
    assert_eq!(i.do_step(t, 1e-5), OK);
    assert!(i.get_integer("internal_steps") > expected);
    assert_eq!(i.set_state(state), OK);
    assert_eq!(i.get_integer("internal_steps"), expected);
    assert_eq!(i.free_state(state), OK);
}

/// The clock of communication points (solver::clock), moved from the library.
mod clock {
    use laminated_glass::solver::clock::{seconds, ticks, MAX_TICKS};

    #[test]
    fn the_ways_hosts_form_a_time_land_on_one_tick() {
        let h = 1e-5;
        let mut sum = 0.0;
        for k in 1..=10_000u64 {
            sum += h;
            let from_integers = (k * 10_000) as f64 / 1e9;
            let scaled = k as f64 * h;
            let want = Some(k * 10_000);
            assert_eq!((ticks(sum), ticks(from_integers), ticks(scaled)), (want, want, want), "k = {k}");
        }
        // fmpy's 3 h
        assert_eq!(ticks(3.0000000000000004e-05), Some(30_000));
        assert_eq!(seconds(30_000), 3e-5);
    }

    #[test]
    fn times_off_the_grid_round_to_the_nearest_tick_and_bad_times_to_none() {
        assert_eq!(ticks(1.4e-9), Some(1));
        assert_eq!(ticks(1.6e-9), Some(2));
        assert_eq!(ticks(0.3e-9), Some(0));
        assert_eq!(ticks(-0.4e-9), Some(0));
        assert_eq!(ticks(-1e-9), None);
        for bad in [f64::NAN, f64::INFINITY, 1e300, 1e7] {
            assert_eq!(ticks(bad), None, "{bad:e}");
        }
        assert_eq!(ticks(seconds(MAX_TICKS)), Some(MAX_TICKS));
    }
}
