//! The input modes of a co-simulation (force, motion, free) against conservation laws and
//! against the scene's own loading.

use laminated_glass::scene::Scene;
use laminated_glass::solver::{Drive, DriveError, Inputs, Model};

fn no_supports() -> Scene {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    s.supports.clear();
    s
}

fn impactor_momentum(m: &Model) -> f64 {
    m.impactor.as_ref().map_or(0.0, |i| i.mass * i.velocity)
}

#[test]
fn force_mode_applies_exactly_the_input_force() {
    // No supports: the only external force is the input, so the momentum grows by F t (to
    // round-off), whichever points of the footprint carry it.
    let mut m = Model::new(&no_supports()).unwrap();
    m.set_drive(Drive::Force).unwrap();
    assert!(m.impactor.is_none());
    let f = -100.0;
    for _ in 0..40 {
        m.advance(5e-6, &Inputs { force: f, ..Default::default() }).unwrap();
    }
    // the stored velocities are the leapfrog's half-step ones, half the last step behind
    let t = m.time - 0.5 * m.last_step();
    let p = m.linear_momentum().y;
    assert!((p - f * t).abs() < 1e-9 * (f * t).abs(), "momentum {p} vs F t = {}", f * t);
}

#[test]
fn force_mode_reproduces_the_scenes_ramp() {
    // The cantilever driven by its ramp, and by the same ramp fed as an input every 10 us
    // (zero-order hold, sampled at mid-step): deflections agree to 0.5% at 2 ms (the hold
    // error is h/t0 ~ 0.5% of the load at most and averages out at mid-step sampling).
    let mut s = Scene::cantilever(2e-3);
    s.de_radius = 1e-3;
    let patch = s.force_patch.clone().unwrap();
    let mut own = Model::new(&s).unwrap();
    own.advance_to(2e-3);
    let mut driven = Model::new(&s).unwrap();
    driven.set_drive(Drive::Force).unwrap();
    let h = 1e-5;
    for k in 0..200 {
        let t_mid = (k as f64 + 0.5) * h;
        driven.advance(h, &Inputs { force: patch.force(t_mid), ..Default::default() }).unwrap();
    }
    assert!((driven.time - 2e-3).abs() < 1e-15, "lands on the communication points: {}", driven.time);
    let (a, b) = (own.deflection(), driven.deflection());
    assert!((a / b - 1.0).abs() < 5e-3, "scene ramp {a} vs input ramp {b}");
}

#[test]
fn free_mode_adds_the_input_force_to_the_impactor() {
    let mut m = Model::new(&no_supports()).unwrap();
    m.set_drive(Drive::Free).unwrap();
    let p0 = m.linear_momentum().y + impactor_momentum(&m);
    let f = -50.0;
    let mut pushed: f64 = 0.0;
    for _ in 0..40 {
        m.advance(5e-6, &Inputs { force: f, ..Default::default() }).unwrap();
        pushed = pushed.max(m.contact_force());
    }
    let p1 = m.linear_momentum().y + impactor_momentum(&m);
    let t = m.time - 0.5 * m.last_step();
    assert!(pushed > 0.0, "the impactor pushes on the glass");
    assert!(((p1 - p0) - f * t).abs() < 1e-9 * p0.abs(), "momentum change {} vs F t = {}", p1 - p0, f * t);
}

#[test]
fn motion_mode_follows_the_inputs_and_balances_energy() {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    m.set_drive(Drive::Motion).unwrap();
    let v = -0.5;
    let h = 1e-5;
    let (mut worst, mut pushed): (f64, f64) = (0.0, 0.0);
    for _ in 0..30 {
        m.advance(h, &Inputs { position: v * m.time, velocity: v, force: 0.0 }).unwrap();
        m.step_with_energy();
        worst = worst.max(m.energy.balance().abs());
        pushed = pushed.max(m.contact_force());
    }
    let imp = m.impactor.as_ref().unwrap();
    assert!((imp.bottom - (imp.initial_bottom + v * m.time)).abs() < 1e-12, "the impactor follows the prescription");
    assert!(pushed > 0.0);
    // work done by the prescribed body equals the energy it put into the glass
    let w = m.energy.external_work;
    assert!(w > 0.0 && worst < 5e-3 * w, "balance {worst:e} J of work {w:e} J");
}

#[test]
fn bad_steps_and_inputs_are_refused_without_changing_the_state() {
    let s = no_supports();
    let mut m = Model::new(&s).unwrap();
    m.advance(1e-6, &Inputs::default()).unwrap();
    let before = (m.time, m.steps, m.node_x.clone());
    for h in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(m.advance(h, &Inputs::default()), Err(DriveError::InvalidInput { .. })), "h = {h}");
    }
    assert!(matches!(
        m.advance(1e-6, &Inputs { force: f64::NAN, ..Default::default() }),
        Err(DriveError::InvalidInput { .. })
    ));
    assert_eq!((m.time, m.steps, &m.node_x), (before.0, before.1, &before.2));
    assert!(matches!(m.set_drive(Drive::Force), Err(DriveError::AlreadyRunning { .. })));
    let mut c = Scene::cantilever(2e-3);
    c.de_radius = 1e-3;
    assert!(matches!(Model::new(&c).unwrap().set_drive(Drive::Motion), Err(DriveError::Unsupported { .. })));
}

#[test]
fn an_impactor_released_above_the_glass_flies_freely_until_it_touches() {
    // 0.1 mm above the top at 1 m/s down: no contact force, the glass at rest and the impactor at
    // y = v0 t exactly until t = gap / |v0| = 100 us; then it strikes
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    s.impactor.as_mut().unwrap().gap = 1e-4;
    let mut m = Model::new(&s).unwrap();
    m.set_drive(Drive::Free).unwrap();
    let h = 1e-5;
    for k in 0..10 {
        m.advance(h, &Inputs::default()).unwrap();
        let t = (k + 1) as f64 * h;
        let imp = m.impactor.as_ref().unwrap();
        assert_eq!(imp.force, 0.0, "t = {t:e}");
        // free flight: bottom = y0 + v0 t, to round-off of the summed steps
        assert!((imp.bottom - (imp.initial_bottom - t)).abs() < 1e-15, "t = {t:e}");
        // the lattice at rest: residual bond forces of round-off size only
        assert!(m.deflection().abs() < 1e-15, "t = {t:e}: {}", m.deflection());
    }
    for _ in 0..2 {
        m.advance(h, &Inputs::default()).unwrap();
    }
    assert!(m.contact_force() > 0.0 && m.deflection() < 0.0, "it struck by 120 us");
}
