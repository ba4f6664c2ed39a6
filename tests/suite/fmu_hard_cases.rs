//! Hard cases through the packaged binary (issue 10): communication steps from 1e-9 to 1e-2 s,
//! discontinuous and inconsistent motion inputs (warned of, their work in the balance), an
//! impactor starting inside the glass, forces of 1e7 N, the guards a host sets on a long
//! fmi2DoStep (max_internal_steps, do_step_time_limit, progress in the log), crack_time in FMI
//! time, fmuTypes and corrupt serialized states refused. Run with `--nocapture` for the figures.

use fmi2_importer as importer;
use lg_testkit as common;

use importer::{Fmu, DISCARD, ERROR, OK};
use laminated_glass::scene::Scene;

fn fmu() -> Fmu {
    let dir = common::unpacked_fmu();
    Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))
        .unwrap_or_else(|e| panic!("{e}: {}", common::BUILD_FMU_FIRST))
}

/// A 24 x 4 x 4 mm beam at r = 1 mm with a DE zone, supports and a 10 g block, written as a
/// scene file; `fracture` with Table 1's glass.
fn small_beam(name: &str, fracture: bool) -> String {
    let mut s = common::small_beam();
    s.name = name.into();
    s.penalty_scale = 1.0;
    if fracture {
        s.fracture.enabled = true;
        s.impactor.as_mut().unwrap().initial_velocity = -10.0;
    }
    s.validate().unwrap();
    let dir = std::env::temp_dir().join(format!("lg_hard_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, s.to_toml()).unwrap();
    path.to_str().unwrap().to_string()
}

fn start(i: &importer::Instance, start_time: f64) {
    assert_eq!(i.setup(start_time, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
}

/// Runs the small beam in free mode to `t_end` in steps of h; the deflection there.
fn deflection_at(fmu: &Fmu, scene: &str, h: f64, t_end: f64) -> (f64, f64) {
    deflection_at_ratio(fmu, scene, h, t_end, 0)
}

/// [`deflection_at`] with the FMU's `multi_rate` parameter set to `multi_rate` (0: the
/// scene's).
fn deflection_at_ratio(fmu: &Fmu, scene: &str, h: f64, t_end: f64, multi_rate: i32) -> (f64, f64) {
    let i = fmu.instantiate("h", None).unwrap();
    assert_eq!(i.set_string("scene", scene), OK);
    assert_eq!(i.set_integer("multi_rate", multi_rate), OK);
    start(&i, 0.0);
    if multi_rate > 1 {
        assert_eq!(i.get_integer("step_ratio"), multi_rate, "the far field's ratio");
    }
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        assert_eq!(i.do_step(k as f64 * h, h), OK, "h = {h:e}: {:?}", i.messages());
    }
    (i.get_real("deflection"), i.get_real("energy_balance"))
}

/// Communication steps from 1e-9 to 1e-2 s: each lands on its communication points (the last
/// internal step shortened), so the state at 20 us is the same motion sampled differently. The
/// reference is h = 1e-9 s (every internal step 1 ns, below dt = 1.7e-7 s). Shortened steps
/// change the scheme's error only: 1% of the deflection (the scheme's error at dt is (omega
/// dt)^2 ~ 1e-3 of the lowest modes that carry it). Steps of 1e-4 to 1e-2 s run 10 ms in one,
/// ten and a hundred communication steps: finite, balance within 0.5% of the impact energy (the
/// elastic bound of tests/suite/stability.rs: the scheme's energy error at dt = 0.5 of the limit).
#[test]
fn communication_steps_from_1e_9_to_1e_2_seconds() {
    let fmu = fmu();
    let scene = small_beam("comm_steps", false);
    let t = 20e-6;
    let (reference, _) = deflection_at(&fmu, &scene, 1e-9, t);
    assert!(reference < -1e-7, "the beam deflected: {reference:e}");
    for h in [1e-8, 1e-7, 1e-6, 2e-6, 1e-5, 2e-5] {
        let (d, _) = deflection_at(&fmu, &scene, h, t);
        println!(
            "h = {h:e} s: deflection at 20 us {d:.6e} m (h = 1e-9 s: {reference:.6e}), {:.2e} relative",
            (d / reference - 1.0).abs()
        );
        assert!((d / reference - 1.0).abs() < 1e-2, "h = {h:e}: {d:e} vs {reference:e}");
    }
    let impact_energy = 0.5 * 0.01 * 1.0;
    for h in [1e-4, 1e-3, 1e-2] {
        let (d, balance) = deflection_at(&fmu, &scene, h, 1e-2);
        println!("h = {h:e} s to 10 ms: deflection {d:.3e} m, energy balance {balance:.3e} J of {impact_energy:e} J");
        assert!(d.is_finite() && (balance - impact_energy).abs() < 5e-3 * impact_energy, "h = {h:e}: {balance:e}");
    }
}

/// The same communication steps with the FE far field at twice the fine step (the beam at
/// 0.45 of its limit, as a fracture scene steps; multi_rate = 2): a communication step shorter
/// than the far field's cycle, or one that ends inside it, shortens the fine steps, and the far
/// field's next kick is its own central-difference kick over the time since its last one. The
/// same bounds as the single-rate run, against the same h = 1e-9 s reference (itself at ratio
/// 2): 1% of the deflection at 20 us, 0.5% of the impact energy to 10 ms. And multi_rate beyond
/// 1..=16 (or negative) is refused by name.
#[test]
fn communication_steps_with_a_far_field_at_twice_the_step() {
    let fmu = fmu();
    let mut s = common::small_beam();
    s.name = "comm_steps_multi_rate".into();
    s.penalty_scale = 1.0;
    s.time_step_safety = 0.45;
    let dir = std::env::temp_dir().join(format!("lg_hard_mr_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("comm_steps_multi_rate.toml");
    std::fs::write(&path, s.to_toml()).unwrap();
    let scene = path.to_str().unwrap();
    let t = 20e-6;
    let (reference, _) = deflection_at_ratio(&fmu, scene, 1e-9, t, 2);
    let (single, _) = deflection_at_ratio(&fmu, scene, 1e-9, t, 1);
    println!("far field at 2 dt, h = 1e-9 s: deflection at 20 us {reference:.6e} m (single rate {single:.6e})");
    assert!(reference < -1e-7 && (reference / single - 1.0).abs() < 1e-2, "{reference:e} vs {single:e}");
    for h in [1e-8, 1e-7, 1e-6, 2e-6, 1e-5, 2e-5] {
        let (d, _) = deflection_at_ratio(&fmu, scene, h, t, 2);
        println!("far field at 2 dt, h = {h:e} s: {d:.6e} m, {:.2e} relative", (d / reference - 1.0).abs());
        assert!((d / reference - 1.0).abs() < 1e-2, "h = {h:e}: {d:e} vs {reference:e}");
    }
    let impact_energy = 0.5 * 0.01 * 1.0;
    for h in [1e-4, 1e-3, 1e-2] {
        let (d, balance) = deflection_at_ratio(&fmu, scene, h, 1e-2, 2);
        println!("far field at 2 dt, h = {h:e} s to 10 ms: deflection {d:.3e} m, balance {balance:.3e} J");
        assert!(d.is_finite() && (balance - impact_energy).abs() < 5e-3 * impact_energy, "h = {h:e}: {balance:e}");
    }
    let i = fmu.instantiate("bad", None).unwrap();
    for bad in [-1, 17, i32::MAX] {
        assert_eq!(i.set_integer("multi_rate", bad), ERROR, "multi_rate = {bad}");
        let m = i.messages().join(" ");
        assert!(m.contains("multi_rate") && m.contains("0..=16"), "{m}");
    }
    // a refused value changes nothing: the default scene builds, at one rate
    start(&i, 0.0);
    assert_eq!((i.get_integer("multi_rate"), i.get_integer("step_ratio")), (0, 1));
}

/// Runs the default scene (r = 1 mm) in motion mode with the impactor pushed `jump` m into the
/// glass within communication step `at` (velocity 0; before it, at rest touching) and held
/// there to 20 us; returns (status of that step, the warning it logged, work, largest
/// |energy_balance| from that step on, largest change of the balance after it).
fn jump_run(fmu: &Fmu, jump: f64, at: usize) -> (i32, String, f64, f64, f64) {
    let i = fmu.instantiate("jump", None).unwrap();
    assert_eq!(i.set_integer("input_mode", 2), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_real("time_step_safety", JUMP_SAFETY), OK);
    start(&i, 0.0);
    assert_eq!(i.set_real("impactor_velocity", 0.0), OK);
    let h = 1e-6;
    let (mut first, mut msg) = (OK, String::new());
    let (mut worst, mut after, mut change): (f64, Option<f64>, f64) = (0.0, None, 0.0);
    for k in 0..20 {
        if k == at {
            assert_eq!(i.set_real("impactor_position", -jump), OK);
        }
        let warned = i.warnings().len();
        let s = i.do_step(k as f64 * h, h);
        let b = i.get_real("energy_balance");
        let new_warnings = i.warnings()[warned..].to_vec();
        if k == at {
            assert_eq!(new_warnings.len(), 1, "{new_warnings:?}");
            (first, msg) = (s, new_warnings[0].clone());
            after = Some(b);
        } else {
            // held: consistent, no warning
            assert_eq!((s, new_warnings.len()), (OK, 0), "{new_warnings:?}");
        }
        if let Some(a) = after {
            worst = worst.max(b.abs());
            change = change.max((b - a).abs());
        }
    }
    (first, msg, i.get_real("external_work"), worst, change)
}

/// Motion mode, the impactor pushed into the glass within one communication step (velocity 0):
/// the jump is warned of and its work (the contact energy it creates at the glass's
/// configuration, exact for the penalty) enters external_work. In the middle of a run, a jump of
/// 10 um keeps the glass linear and the balance holds to 0.5% of the work (the elastic bound of
/// tests/suite/stability.rs); the 1 mm puts 741 J into the few nodes under the block, which
/// move a cell per step and tear the glass apart: 2% (the bound of tests/suite/fracture.rs, energy
/// released within a step). At t = 0 the scheme starts with a half kick (v_1/2 = v_0 + dt/2
/// a_0) from the loaded state, and its invariant, which the balance measures (K in the form
/// v_{n-1/2} . v_{n+1/2}), starts lower by m (dt a_0)^2 / 8: a fraction (w dt)^2 / 4 of the
/// jump's energy in the contact mode (w dt <= 0.5, so up to 6%), after which it changes by no
/// more than mid-run (the bounds add). A consistent motion (position following its velocities) is not warned of.
/// The bounds are for a step of half the stability limit (`time_step_safety` = 0.5, w dt <= 1,
/// set here): a jump puts its energy into the stiffest modes, where the balance's error grows as
/// (w dt)^2, so at the default 0.9 the same jumps read up to 3.2x further off (measured: 1 mm
/// mid-run 2.9% instead of 1.4% of its work, 0.5 mm at t = 0 12% instead of 5.5%).
/// The step fraction the jump bounds are derived for.
const JUMP_SAFETY: f64 = 0.5;

#[test]
fn position_jumps_are_warned_of_and_their_work_balanced() {
    let fmu = fmu();
    // (jump, step, bound on |balance|, bound on its change after the jump), fractions of the work
    let mut works = vec![];
    for (jump, at, bound, change_bound) in
        [(1e-5, 3, 5e-3, 5e-3), (1e-3, 3, 2e-2, 2e-2), (1e-5, 0, 6e-2 + 5e-3, 5e-3), (1e-3, 0, 6e-2 + 2e-2, 2e-2)]
    {
        let (first, msg, work, worst, change) = jump_run(&fmu, jump, at);
        works.push(work);
        println!(
            "jump of {jump:e} m at step {at}: work {work:.4e} J, |balance| <= {worst:.3e} J ({:.2e} of the work), changes after by {:.2e}",
            worst / work,
            change / work
        );
        // a warning is information: logged under logStatusWarning, the step fmi2OK
        assert_eq!(first, OK);
        assert!(
            msg.contains(&format!("moves the impactor {:.6e} m", -jump)) && msg.contains("enters external_work"),
            "{msg}"
        );
        assert!(worst < bound * work, "jump {jump:e} at {at}: balance {worst:e} J of work {work:e} J");
        assert!(change < change_bound * work, "jump {jump:e} at {at}: the balance moved by {change:e} J after it");
    }
    // the work of a jump is the penalty energy k g^2 / 2 over the points under the flat block,
    // which all overlap by the jump: 100x the jump, 10^4x the work, to round-off
    assert!((works[1] / works[0] / 1e4 - 1.0).abs() < 1e-9, "{works:?}");
    // and the same at t = 0 as at step 3 of a glass at rest (to round-off: the kernels' forces at
    // rest are of the order of the positions' rounding)
    assert!((works[0] / works[2] - 1.0).abs() < 1e-12, "{works:?}");

    // a motion whose positions follow its velocities (decelerating: v = -1 + 2000 t, p = -t +
    // 1000 t^2): no warning
    let h = 1e-6;
    let i = fmu.instantiate("smooth", None).unwrap();
    assert_eq!(i.set_integer("input_mode", 2), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    start(&i, 0.0);
    for k in 0..50 {
        let t = k as f64 * h;
        assert_eq!(i.set_real("impactor_position", -t + 1000.0 * t * t), OK);
        assert_eq!(i.set_real("impactor_velocity", -1.0 + 2000.0 * t), OK);
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.messages().last());
    }
    assert_eq!(i.warnings(), Vec::<String>::new());
}

/// An impactor starting inside the glass: a scene with a negative gap is refused at
/// initialisation naming the field; in motion mode a first position input inside the glass is a
/// jump (warned of, its work balanced to the start-up bound of a jump at t = 0, see above).
#[test]
fn an_impactor_starting_inside_the_glass() {
    let fmu = fmu();
    let mut s = Scene::three_point_bending();
    s.impactor.as_mut().unwrap().gap = -0.5e-3;
    let path = std::env::temp_dir().join(format!("lg_inside_{}.toml", std::process::id()));
    std::fs::write(&path, s.to_toml()).unwrap();
    let i = fmu.instantiate("inside", None).unwrap();
    assert_eq!(i.set_string("scene", path.to_str().unwrap()), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), ERROR);
    assert!(i.messages().last().unwrap().contains("impactor.gap = -5e-4 m is invalid"), "{:?}", i.messages());
    let i = fmu.instantiate("inside_motion", None).unwrap();
    assert_eq!(i.set_integer("input_mode", 2), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_real("time_step_safety", JUMP_SAFETY), OK);
    assert_eq!(i.set_real("impactor_position", -0.5e-3), OK);
    start(&i, 0.0);
    assert_eq!(i.do_step(0.0, 1e-6), OK);
    assert!(i.warnings().last().is_some_and(|w| w.contains("moves the impactor")), "{:?}", i.warnings());
    let work = i.get_real("external_work");
    let balance = i.get_real("energy_balance");
    println!("starting 0.5 mm inside: work {work:.4e} J, balance {balance:.3e} J");
    // the penalty energy of a 0.5 mm overlap under the flat block: a quarter of the 1 mm jump's
    // 740.9 J (k g^2 / 2 over the same points); the balance within the start-up bound of a 1 mm
    // jump at t = 0 (6% + 2%, the test above)
    assert!((work / 185.225 - 1.0).abs() < 1e-4, "{work:e}");
    assert!(balance.abs() < (6e-2 + 2e-2) * work, "{work:e} {balance:e}");
}

/// Forces of 1e7 N in force mode: every step is fmi2OK with finite outputs, or the run ends with
/// fmi2Discard, a message and Terminated; inputs beyond the physical range (1e9 N) are refused.
#[test]
fn forces_of_1e7_newton_through_the_fmu() {
    let fmu = fmu();
    let i = fmu.instantiate("force", None).unwrap();
    assert_eq!(i.set_integer("input_mode", 1), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    start(&i, 0.0);
    assert_eq!(i.set_real("impactor_force", 1e300), ERROR);
    assert!(i.messages().last().unwrap().contains("outside its physical range"), "{:?}", i.messages().last());
    assert_eq!(i.set_real("impactor_velocity", 1e20), ERROR);
    assert_eq!(i.set_real("impactor_force", -1e7), OK);
    let h = 1e-6;
    let mut outcome = "finite to 100 us".to_string();
    for k in 0..100 {
        match i.do_step(k as f64 * h, h) {
            OK => {
                for v in ["deflection", "contact_force", "energy_balance", "kinetic_energy", "elastic_energy"] {
                    assert!(i.get_real(v).is_finite(), "{v} at step {k}");
                }
            }
            DISCARD => {
                assert_eq!(i.terminated_status(), (OK, true));
                outcome = format!("fmi2Discard at step {k}: {}", i.messages().last().unwrap());
                break;
            }
            s => panic!("status {s}: {:?}", i.messages()),
        }
    }
    println!("1e7 N: {outcome}; deflection {:.3e} m", i.get_real("deflection"));
}

/// The host's guards: max_internal_steps refuses a step that needs more before it starts
/// (fmi2Error, nothing computed, the instance usable); do_step_time_limit stops a long step at
/// an internal step (fmi2Discard, fmi2LastSuccessfulTime inside the step, outputs finite there,
/// an FMU state from before restores and the run goes on); with logProgress on, a long step
/// reports its progress every 2 s.
#[test]
fn a_host_bounds_a_long_step() {
    let fmu = fmu();
    let i = fmu.instantiate("guard", None).unwrap();
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_integer("max_internal_steps", 1000), OK);
    start(&i, 0.0);
    assert_eq!(i.do_step(0.0, 1.0), ERROR);
    let msg = i.messages().last().unwrap().clone();
    assert!(msg.contains("more than max_internal_steps = 1000") && msg.contains("nothing was computed"), "{msg}");
    assert_eq!(i.get_real("deflection"), 0.0);
    assert_eq!(i.do_step(0.0, 1e-5), OK, "usable after the refusal");

    let i = fmu.instantiate("time_limit", None).unwrap();
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.set_real("do_step_time_limit", 5.0), OK);
    assert_eq!(i.set_debug_logging(true, &["logProgress"]), OK);
    start(&i, 0.0);
    let (s, before) = i.get_state();
    assert_eq!(s, OK);
    let clock = std::time::Instant::now();
    assert_eq!(i.do_step(0.0, 1e-2), DISCARD);
    let wall = clock.elapsed().as_secs_f64();
    let (st, reached) = i.last_successful_time();
    assert_eq!(st, OK);
    assert!(reached > 0.0 && reached < 1e-2, "{reached:e}");
    assert_eq!(i.terminated_status(), (OK, false));
    assert!(i.get_real("deflection").is_finite());
    let entries = i.log_entries();
    let progress: Vec<&String> = entries.iter().filter(|e| e.1 == "logProgress").map(|e| &e.2).collect();
    println!("time limit 5 s: stopped at {reached:.4e} s after {wall:.2} s wall; progress messages: {progress:?}");
    assert!(progress.len() >= 2, "{progress:?}");
    // logged where a Discard belongs
    let last = entries.last().unwrap();
    assert!(last.2.contains("do_step_time_limit = 5e0 s reached"), "{last:?}");
    assert_eq!((last.0, last.1.as_str()), (DISCARD, "logStatusDiscard"), "{last:?}");
    // the master restores the state from before and goes on in shorter steps
    assert_eq!(i.set_state(before), OK);
    assert_eq!(i.do_step(0.0, 1e-5), OK, "{:?}", i.messages().last());
    assert_eq!(i.free_state(before), OK);
}

/// crack_time is in FMI time: with startTime = 1 ms the first onset is reported after 1 ms,
/// and crack and crack_time agree at every communication point; a negative startTime is refused.
#[test]
fn crack_time_is_reported_in_fmi_time() {
    let fmu = fmu();
    let scene = small_beam("crack_time", true);
    let i = fmu.instantiate("crack", None).unwrap();
    assert_eq!(i.set_string("scene", &scene), OK);
    // a negative start time would make a crack time negative, which reads as "no crack" (-1):
    // refused (the fuzzer found it: startTime -1 s, a crack at -0.9999978 s)
    assert_eq!(i.setup(-1.0, None), ERROR);
    assert!(i.messages().last().unwrap().contains("must be finite and >= 0"), "{:?}", i.messages().last());
    let t0 = 1e-3;
    start(&i, t0);
    let h = 1e-6;
    let mut t = t0;
    let mut onset = None;
    for _ in 0..200 {
        assert_eq!(i.do_step(t, h), OK, "{:?}", i.messages().last());
        t += h;
        let (crack, crack_time) = (i.get_boolean("crack"), i.get_real("crack_time"));
        assert_eq!(crack, crack_time >= 0.0, "crack {crack} but crack_time {crack_time:e}");
        if crack {
            onset = Some(crack_time);
            break;
        }
    }
    let onset = onset.expect("the 10 m/s impact cracked the small beam");
    println!("startTime 1 ms: crack_time {onset:.6e} s at the communication point {t:.6e} s");
    assert!(onset > t0 && onset <= t + 1e-12, "{onset:e} not in ({t0:e}, {t:e}]");
}

/// Only co-simulation is instantiated; a corrupt serialized state is an fmi2Error with the
/// reason; a state pointer from another instance is refused.
#[test]
fn refused_types_corrupt_states_and_foreign_pointers() {
    let fmu = fmu();
    for ty in [0, 2, 3, 7, -1, i32::MAX, i32::MIN] {
        let msgs = fmu.instantiate_as("t", None, ty).err().unwrap_or_else(|| panic!("fmuType {ty} accepted"));
        assert!(msgs.iter().any(|m| m.contains("co-simulation")), "{ty}: {msgs:?}");
    }
    let a = fmu.instantiate("a", None).unwrap();
    let scene = small_beam("states", false);
    assert_eq!(a.set_string("scene", &scene), OK);
    start(&a, 0.0);
    assert_eq!(a.do_step(0.0, 1e-5), OK);
    let (_, s) = a.get_state();
    let bytes = a.serialize_state(s).unwrap();
    let mut refused = 0;
    let flips = (0..bytes.len() * 8).step_by(bytes.len() * 8 / 97 + 1).collect::<Vec<_>>();
    for &bit in &flips {
        let mut b = bytes.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        let (st, p) = a.deserialize_state(&b);
        assert!(p.is_null());
        if st == ERROR {
            refused += 1;
        }
    }
    assert_eq!(refused, flips.len(), "every single-bit flip is refused");
    let (st, _) = a.deserialize_state(&bytes[..bytes.len() - 1]);
    assert_eq!(st, ERROR);
    assert!(a.messages().last().unwrap().contains("truncated"), "{:?}", a.messages().last());
    // another instance's state
    let b = fmu.instantiate("b", None).unwrap();
    assert_eq!(b.set_string("scene", &scene), OK);
    start(&b, 0.0);
    assert_eq!(b.set_state(s), ERROR);
    assert!(b.messages().last().unwrap().contains("not a state of this instance"), "{:?}", b.messages().last());
    assert_eq!(a.free_state(s), OK);
    assert_eq!(a.set_state(s), ERROR, "a freed state is refused");
    println!("{} single-bit flips of a {}-byte state: all refused", flips.len(), bytes.len());
}

/// Fracture on with no DE cells (the fracture preset with `de_zone = none`) cannot crack: said
/// at initialisation (a warning with the reason, under logStatusWarning; the call is fmi2OK:
/// nothing for the caller to act on); the run goes on, FE only.
#[test]
fn fracture_without_de_cells_is_warned_of() {
    let fmu = fmu();
    let i = fmu.instantiate("no_de", None).unwrap();
    assert_eq!(i.set_string("scene", "three_point_bending_fracture"), OK);
    assert_eq!(i.set_string("de_zone", "none"), OK);
    assert_eq!(i.set_real("de_radius", 1e-3), OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert!(i.warnings().iter().any(|w| w.contains("fracture on but no DE cells")), "{:?}", i.messages());
    assert_eq!(i.do_step(0.0, 1e-5), OK);
    assert!(!i.get_boolean("crack"));
}

/// The exported functions called in this process (fmi2::abi), moved from the library: a panic inside one becomes fmi2Fatal, and the resource location's three forms.
mod in_process {
    use laminated_glass::fmi2::abi::*;
    use laminated_glass::fmi2::instance::{state::FATAL, Instance};
    use laminated_glass::fmi2::logging::Logger;
    use laminated_glass::fmi2::types::*;

    use std::path::PathBuf;

    #[test]
    fn a_panic_inside_becomes_fmi2_fatal_and_the_instance_fatal() {
        let logger = Logger::new(None, std::ptr::null_mut(), "p");
        let c = Box::into_raw(Box::new(Instance::new(logger, None))) as fmi2Component;
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(c, &mut state) }, fmi2Status::fmi2OK);
        let status = with_instance(c, "test", ANY, |_| panic!("boom"));
        assert_eq!(status, fmi2Status::fmi2Fatal);
        let inst = unsafe { Box::from_raw(c as *mut Instance) };
        assert_eq!(inst.run.state, FATAL);
        // a fatal instance refuses everything but freeing its states and itself
        let c = Box::into_raw(inst) as fmi2Component;
        assert_eq!(with_instance(c, "test", ANY, |_| Ok(fmi2Status::fmi2OK)), fmi2Status::fmi2Error);
        assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, fmi2Status::fmi2Error);
        assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut state) }, fmi2Status::fmi2OK);
        assert!(state.is_null());
        unsafe { fmi2FreeInstance(c) };
    }

    #[test]
    fn resource_locations_in_all_three_forms() {
        let want = Some(PathBuf::from("/tmp/fmu dir/resources"));
        assert_eq!(resource_dir("file:///tmp/fmu%20dir/resources"), want);
        assert_eq!(resource_dir("file:/tmp/fmu%20dir/resources"), want);
        assert_eq!(resource_dir("file://localhost/tmp/fmu%20dir/resources"), want);
        assert_eq!(resource_dir("http://example.org/resources"), None);
    }
}
