//! The input modes of a co-simulation (force, motion, free) against conservation laws and
//! against the scene's own loading, through `Model::advance`, the step of `fmi2DoStep`: a
//! communication step h is taken as n = ceil(h / dt) equal internal steps of h / n <= dt, and
//! ends exactly at t + h.
//!
//! Momenta after an advance: the central-difference velocities are stored at half steps, so
//! the momentum the stored velocities carry is the impulse up to t - dt_last / 2 (the kicks
//! sum to that: the first is dt / 2, the others (dt_prev + dt) / 2). Round-off of a momentum
//! balance: every internal step rounds each velocity update by eps / 2 of its term, and the
//! internal forces enter as exact opposite pairs, so the balance is off by at most
//! N eps x (the largest momentum in the sum) after N internal steps, 2.6e-13 relative for the
//! 1160 steps of 200 us here (eps = 2.2e-16); an error of the drive (the force applied over one
//! internal step too many or too few, or over the wrong kick) is dt / t = 8.6e-4 of F t. The
//! tolerance 1e-9 of F t lies between the two, over 1e3 from each.

use laminated_glass::scene::Scene;
use laminated_glass::solver::{Drive, DriveError, Inputs, Model};

fn no_supports() -> Scene {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    s.supports.clear();
    s
}

fn impactor_momentum(m: &Model) -> f64 {
    m.state.impactor.as_ref().map_or(0.0, |i| i.mass * i.velocity)
}

/// Conservation law: with no supports the only external force is the input, so the momentum
/// grows by F t (to round-off, 1e-9 of F t: module doc; measured 3.6e-15), whichever points
/// of the footprint carry it.
#[test]
fn force_mode_applies_exactly_the_input_force() {
    let mut m = Model::new(&no_supports()).unwrap();
    m.set_drive(Drive::Force).unwrap();
    assert!(m.state.impactor.is_none());
    let f = -100.0;
    for _ in 0..40 {
        m.advance(5e-6, &Inputs { force: f, ..Default::default() }).unwrap();
    }
    // the stored velocities are the leapfrog's half-step ones, half the last step behind
    let t = m.state.time - 0.5 * m.last_step();
    let p = m.linear_momentum().y;
    println!("force mode: momentum error {:.2e} of F t ({} internal steps)", (p / (f * t) - 1.0).abs(), m.state.steps);
    assert!((p - f * t).abs() < 1e-9 * (f * t).abs(), "momentum {p} vs F t = {}", f * t);
}

/// Reference: the scene's own ramp load. The cantilever driven by its ramp (evaluated at every
/// internal step), and by the same ramp fed as an input every 10 us (zero-order hold, sampled
/// at mid-step): the deflections agree to 0.5% at 2 ms. 0.5%: the hold's load error within a
/// step is at most half a step of the ramp, h / (2 t0) = 0.25% of the peak load, and sampling at
/// mid-step makes the impulse of every step exact, so the difference averages out over the
/// steps; what remains is far smaller (measured 9.0e-5).
#[test]
fn force_mode_reproduces_the_scenes_ramp() {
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
    // The time is the running sum of the 200 communication steps (each advance ends at t + h);
    // each addition rounds by at most half an ulp of 2e-3 s, 2.2e-19 s, so 200 of them stay
    // below 4.4e-17 s. 1e-15 s is 20x that and 1e-8 of an internal step (a run that ended one
    // internal step short or long would be off by 1.7e-7 s).
    assert!((driven.state.time - 2e-3).abs() < 1e-15, "lands on the communication points: {}", driven.state.time);
    let (a, b) = (own.deflection(), driven.deflection());
    println!("ramp: time error {:.1e} s, deflection ratio - 1 = {:.2e}", driven.state.time - 2e-3, a / b - 1.0);
    assert!((a / b - 1.0).abs() < 5e-3, "scene ramp {a} vs input ramp {b}");
}

/// Conservation law: in free mode the input force acts on the integrated impactor, which
/// passes it on to the glass through contact (it pushes); with no supports the momentum of
/// glass and impactor together changes by exactly F t, to round-off (module doc; the largest
/// term is the impactor's 0.125 kg m/s, 12.5 F t, so the worst-case round-off is 3.2e-12 of
/// F t, still far under the tolerance 1e-9 of F t; measured 4.3e-13).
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
    let t = m.state.time - 0.5 * m.last_step();
    assert!(pushed > 0.0, "the impactor pushes on the glass");
    println!("free mode: momentum change error {:.2e} of F t, p0 = {p0:e} kg m/s", ((p1 - p0) / (f * t) - 1.0).abs());
    assert!(((p1 - p0) - f * t).abs() < 1e-9 * (f * t).abs(), "momentum change {} vs F t = {}", p1 - p0, f * t);
}

/// Motion mode: the rigid impactor follows the prescribed position exactly, and the work the
/// prescribed body does on the glass is the energy the glass gains (energy conservation,
/// E_kin + E_pot - W_ext = 0 from rest).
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
        m.advance(h, &Inputs { position: v * m.state.time, velocity: v, force: 0.0 }).unwrap();
        m.step_with_energy();
        worst = worst.max(m.state.energy.balance().abs());
        pushed = pushed.max(m.contact_force());
    }
    let imp = m.state.impactor.as_ref().unwrap();
    // The position is set, not integrated: bottom = y0 + p + v (t - t_input), which is
    // y0 + v t up to the rounding of a few operations on values ~1e-2 m (ulp 3.5e-18 m;
    // measured one ulp).
    // 1e-12 m is far above that and far below the distance the impactor moves in one internal
    // step, |v| dt = 8.7e-8 m (a prescription followed one step late or early).
    let follow = (imp.bottom - (imp.initial_bottom + v * m.state.time)).abs();
    assert!(follow < 1e-12, "the impactor follows the prescription: off by {follow:e} m");
    assert!(pushed > 0.0);
    // Work done by the prescribed body equals the energy it put into the glass. The balance is
    // off by the central-difference scheme's energy error, a fraction O((w dt)^2) of the energy
    // in the modes of frequency w that the contact excites (the balance at a step uses the mean
    // of the two half-step kinetic energies, off by (w dt)^2 / 8 of a mode's energy: at most
    // (0.55 x 2)^2 / 8 = 15% for the stiffest mode at dt = 0.55 of the stability limit, but the
    // impact puts only a small share of the work there). 0.5% of the work, the elastic bound
    // of tests/suite/stability.rs; measured 7.4e-5 of the work.
    let w = m.state.energy.external_work;
    println!("motion mode: followed to {follow:.1e} m; balance {worst:.3e} J of work {w:.3e} J ({:.2e})", worst / w);
    assert!(w > 0.0 && worst < 5e-3 * w, "balance {worst:e} J of work {w:e} J");
}

/// Behaviour: a communication step that is not a finite positive number and an input that is
/// not finite are `DriveError::InvalidInput` and leave time, step count and positions exactly as
/// they were; the drive cannot change once the run has started (`AlreadyRunning`), and a mode
/// the scene cannot support (motion without an impactor, the cantilever) is `Unsupported`.
#[test]
fn bad_steps_and_inputs_are_refused_without_changing_the_state() {
    let s = no_supports();
    let mut m = Model::new(&s).unwrap();
    m.advance(1e-6, &Inputs::default()).unwrap();
    let before = (m.state.time, m.state.steps, m.state.node_x.clone());
    for h in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(m.advance(h, &Inputs::default()), Err(DriveError::InvalidInput { .. })), "h = {h}");
    }
    assert!(matches!(
        m.advance(1e-6, &Inputs { force: f64::NAN, ..Default::default() }),
        Err(DriveError::InvalidInput { .. })
    ));
    assert_eq!((m.state.time, m.state.steps, &m.state.node_x), (before.0, before.1, &before.2));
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
        let imp = m.state.impactor.as_ref().unwrap();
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
