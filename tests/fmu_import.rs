//! The FMU's C API driven through a real importer (libloading + quick-xml, reading the value
//! references from modelDescription.xml): presets and input modes give exactly what the Rust
//! model gives, instances are independent (interleaved and on threads), reset and FMU-state
//! round trips are bit-identical, and wrong calls return errors with messages instead of
//! crashing.

mod common;
#[path = "../fmu-build/src/importer.rs"]
mod importer;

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
    assert!(i.messages().iter().any(|m| m.contains("diverged")));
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
