//! Brittle fracture of the paper's beams (issue 4, tests b-f): the three-point bending beam hit by
//! 1 kg at 3.13 m/s (section 4.2, Figs. 18-19) at r = 0.5 and 1 mm, the laminated beam (section
//! 4.3, Fig. 22), the energy balance through fracture, and fracture off = the elastic solver.
//!
//! The paper's times are figures read off its Figs. 19 and 22 ("about 57 us"); our supports,
//! impactor contact and interface penalty are not exactly the paper's (its Fig. 12 and the
//! penalty scale's unit are not fully specified, docs/validation.md), and the onset falls on one of the
//! stress peaks of the beam's flexural response, so a small change of the peak stress moves the
//! onset by a whole peak period (about 40-70 us here: the bottom stress peaks at 86% of sigma_t
//! at 20 us, then rises again at 90 us). Against the paper we therefore assert the order and
//! place of the events and times within a factor 2 of its figures.
//!
//! Our own results are pinned as committed regression values (`Pinned`): onset time, the onset
//! bond's distance from the symmetry plane x = 100 mm (the beam, supports and impactor are
//! symmetric, and a first bond at 96 or 104 mm is the same result), the time the crack runs
//! through the ply and the main crack's distance from the plane. Each tolerance is the larger of
//! 1.5 times the shift measured when the step is cut (time_step_safety 0.5 -> 0.4, and 0.3 at
//! r = 1 mm), 1.5 times the largest deviation of the runs with the other instruction sets
//! (`LAMINATED_GLASS_ISA` = avx2, baseline: the same run with other round-off, which is what CI
//! on a host without AVX-512 would see) and the quantum of the figure (0.5 us for a time; one
//! cell 2r for a place), rounded up to a whole quantum
//! (`cargo run --release --example fracture -- --scene ... --radius R --safety S`).
//! Measured (pins are the AVX-512 runs at the fracture presets' 0.5): 3PB r = 0.5 mm onset
//! 0.08 us (step) / 0 (round-off), place 0 / 0, through 1.14 / 3.15 us, main crack 6 / 6 mm
//! (it falls 0.5 or 6.5 mm from the plane); r = 1 mm onset 0.09 / 0 us, place 0 / 0, through
//! 4.19 / 2.15 us, main crack 2 / 2 mm; laminated upper ply onset 0.05 / 0 us, place 0 / 0,
//! through 5.98 / 6.62 us, main crack 1 / 1 mm; lower ply (loaded through the PVB after the
//! upper ply broke, a broad stress field) onset 2.08 / 3.09 us, place 2 / 4 mm, through 14.5 /
//! 8.0 us, main crack 6 / 8 mm. The onset place is that of
//! the bond nearest the centroid of those that start in the first step of damage (several do:
//! the bottom fibre is loaded nearly uniformly under the block). Refining r (1 -> 0.5 mm) moves
//! the onset by 4%: test c holds the two meshes to 10%, and 8 mm for the main crack's place.

use laminated_glass::de::BondState;
use laminated_glass::scene::Scene;
use laminated_glass::solver::{Model, PlyCracks};
use std::sync::OnceLock;

const MM: f64 = 1e-3;
const US: f64 = 1e-6;

struct Run {
    plies: Vec<PlyCracks>,
    /// Energy at t = 0 (the impactor's kinetic energy), J.
    initial: f64,
    /// Largest |balance - initial| seen, J.
    max_drift: f64,
    /// Fraction of the broken bonds within 5 mm of the main crack or of its mirror image about
    /// the symmetry plane x = 100 mm (the same answer, as for the pins), per cracked ply.
    near_main: Vec<f64>,
    /// Energy dissipated by fracture at the end, J.
    fracture_energy: f64,
    broken: usize,
}

fn run(scene: &Scene, duration: f64) -> Run {
    let mut m = Model::new(scene).unwrap();
    m.step_with_energy();
    let initial = m.state.energy.balance();
    let mut max_drift: f64 = 0.0;
    let mut k = 0u64;
    while m.state.time < duration {
        k += 1;
        if k.is_multiple_of(50) {
            m.step_with_energy();
            max_drift = max_drift.max((m.state.energy.balance() - initial).abs());
        } else {
            m.step();
        }
    }
    m.step_with_energy();
    max_drift = max_drift.max((m.state.energy.balance() - initial).abs());
    let plies = m.crack_report().unwrap();
    let fr = m.state.fracture.as_ref().unwrap();
    let near_main = plies
        .iter()
        .filter_map(|p| {
            let xc = p.main_crack_x?;
            let (mut near, mut all) = (0usize, 0usize);
            for b in 0..m.disc.bonds.len() {
                let i = m.disc.bonds.i[b] as usize;
                if fr.state[b] == BondState::Broken && fr.ply_of(i) == p.ply {
                    all += 1;
                    let x = 0.5 * (m.disc.de_x0[i].x + m.disc.de_x0[m.disc.bonds.j[b] as usize].x);
                    // the beams, supports and impactor are symmetric about x = 100 mm: a crack
                    // and its mirror image are one answer (on an AVX2 host the laminated beam's
                    // lower ply cracks at 92 and 107 mm, a mirror pair, where other round-off
                    // gives one crack at 100 mm)
                    let mirror = 2.0 * 100.0 * MM - xc;
                    near += ((x - xc).abs() <= 5.0 * MM || (x - mirror).abs() <= 5.0 * MM) as usize;
                }
            }
            Some(near as f64 / all as f64)
        })
        .collect();
    Run { plies, initial, max_drift, near_main, fracture_energy: m.state.energy.fracture, broken: fr.broken_bonds() }
}

fn three_point_bending(r: f64) -> &'static Run {
    static FINE: OnceLock<Run> = OnceLock::new();
    static COARSE: OnceLock<Run> = OnceLock::new();
    let cell = if r < 0.75 * MM { &FINE } else { &COARSE };
    cell.get_or_init(|| {
        let mut s = Scene::preset("three_point_bending_fracture").unwrap();
        s.de_radius = r;
        let run = run(&s, 160.0 * US);
        println!(
            "3PB r = {} mm: {:?}; near main crack {:?}; energy drift {:.3e} of {:.4} J; fracture {:.4e} J; broken {}",
            r / MM,
            run.plies,
            run.near_main,
            run.max_drift,
            run.initial,
            run.fracture_energy,
            run.broken
        );
        run
    })
}

/// A ply's crack history pinned to committed values of this code (module doc): (value,
/// tolerance) in s and m.
struct Pinned {
    onset: (f64, f64),
    onset_from_plane: (f64, f64),
    through: (f64, f64),
    main_from_plane: (f64, f64),
}

fn check_pinned(what: &str, p: &PlyCracks, pin: &Pinned) {
    let plane = 100.0 * MM;
    let got = [
        ("onset time (s)", p.onset_time.unwrap(), pin.onset),
        ("onset distance from x = 100 mm (m)", (p.onset_position.unwrap()[0] - plane).abs(), pin.onset_from_plane),
        ("through time (s)", p.through_time.unwrap(), pin.through),
        ("main crack distance from x = 100 mm (m)", (p.main_crack_x.unwrap() - plane).abs(), pin.main_from_plane),
    ];
    for (name, value, (pinned, tol)) in got {
        assert!(
            (value - pinned).abs() <= tol * (1.0 + 1e-9),
            "{what}: {name} = {value:.4e}, pinned {pinned:.4e} +- {tol:.1e}"
        );
    }
}

/// Checks that a ply's damage starts at its bottom face near mid-span and runs through it at
/// the middle, within the time bands of the module doc.
fn check_bending_crack(p: &PlyCracks, bottom: f64, paper_onset: f64, paper_through: f64, cell: f64) {
    let onset = p.onset_time.expect("damage starts");
    let at = p.onset_position.unwrap();
    assert!(
        at[1] - bottom < 2.0 * cell,
        "onset at y = {} mm, not at the ply's bottom ({} mm)",
        at[1] / MM,
        bottom / MM
    );
    assert!((at[0] - 100.0 * MM).abs() <= 10.0 * MM, "onset at x = {} mm, not near mid-span", at[0] / MM);
    let xc = p.main_crack_x.expect("a main crack");
    assert!((xc - 100.0 * MM).abs() <= 15.0 * MM, "main crack at x = {} mm, not in the middle", xc / MM);
    let through = p.through_time.expect("the crack runs through the ply");
    assert!(through > onset, "through {through:e} s before onset {onset:e} s");
    assert!(
        onset >= 0.5 * paper_onset && onset <= 2.0 * paper_onset,
        "onset {} us vs the paper's {} us",
        onset / US,
        paper_onset / US
    );
    assert!(
        through >= 0.5 * paper_through && through <= 2.0 * paper_through,
        "through {} us vs the paper's {} us",
        through / US,
        paper_through / US
    );
}

/// The three-point bending beam's runs at r = 0.5 and 1 mm are shared by three checks; one test
/// makes them once (each test runs in a process of its own under cargo-nextest).
#[test]
fn bce_three_point_bending_crack_mesh_size_and_energy() {
    b_three_point_bending_one_main_crack_from_the_bottom();
    c_mesh_size_onset_and_crack_position_close();
    e_energy_balance_within_two_percent_through_fracture();
}

fn b_three_point_bending_one_main_crack_from_the_bottom() {
    let run = three_point_bending(0.5 * MM);
    assert_eq!(run.plies.len(), 1);
    check_bending_crack(&run.plies[0], 0.0, 57.0 * US, 120.0 * US, 1.0 * MM);
    check_pinned(
        "3PB r = 0.5 mm",
        &run.plies[0],
        &Pinned {
            onset: (93.31 * US, 0.5 * US),
            onset_from_plane: (0.0, 1.0 * MM),
            through: (138.81 * US, 5.0 * US),
            main_from_plane: (6.5 * MM, 9.0 * MM),
        },
    );
    // one main crack: most broken bonds lie within 5 mm of it (the rest is the cohesive /
    // microcrack zone around it, as in Fig. 19)
    assert!(run.near_main[0] >= 0.5, "only {:.0}% of the broken bonds near the main crack", 100.0 * run.near_main[0]);
}

fn c_mesh_size_onset_and_crack_position_close() {
    let fine = three_point_bending(0.5 * MM);
    let coarse = three_point_bending(1.0 * MM);
    let (f, c) = (&fine.plies[0], &coarse.plies[0]);
    check_bending_crack(c, 0.0, 57.0 * US, 120.0 * US, 2.0 * MM);
    check_pinned(
        "3PB r = 1 mm",
        c,
        &Pinned {
            onset: (96.84 * US, 0.5 * US),
            onset_from_plane: (0.0, 2.0 * MM),
            through: (136.87 * US, 6.5 * US),
            main_from_plane: (1.0 * MM, 4.0 * MM),
        },
    );
    let (tf, tc) = (f.onset_time.unwrap(), c.onset_time.unwrap());
    // the onset is a stress peak reaching sigma_t: the peak's time is a property of the beam's
    // flexural response, which both meshes resolve (deflections agree to 2%, docs/validation.md), so the
    // onsets must agree to a fraction of the 40-70 us between peaks: 10%
    assert!((tf - tc).abs() <= 0.1 * tf, "onset r = 0.5 mm {} us, r = 1 mm {} us", tf / US, tc / US);
    // main cracks within 4 coarse cells (8 mm) of each other in their distance from the
    // symmetry plane x = 100 mm: beam, supports, impactor and DE zone are symmetric about it, so
    // a crack and its mirror image are the same answer, and which of two competing cracks
    // either side of the plane gathers more broken bonds (the main one) is round-off (at
    // r = 0.5 mm they lie 5.5-6.5 mm either side, see the pin above)
    let (xf, xc) = (f.main_crack_x.unwrap(), c.main_crack_x.unwrap());
    let (df, dc) = ((xf - 100.0 * MM).abs(), (xc - 100.0 * MM).abs());
    assert!((df - dc).abs() <= 8.0 * MM, "main crack r = 0.5 mm at {} mm, r = 1 mm at {} mm", xf / MM, xc / MM);
}

fn e_energy_balance_within_two_percent_through_fracture() {
    for r in [0.5 * MM, 1.0 * MM] {
        let run = three_point_bending(r);
        assert!(run.broken > 100, "the run must fracture to test anything");
        // balance = kinetic + elastic - work + dissipated (fracture) stays at the initial
        // kinetic energy to 2% (the state switches make the error first order in dt)
        assert!(run.max_drift <= 0.02 * run.initial, "drift {:e} J of {:e} J", run.max_drift, run.initial);
        // and fracture did dissipate energy, more than the balance error
        assert!(
            run.fracture_energy > run.max_drift,
            "fracture {:e} J, drift {:e} J",
            run.fracture_energy,
            run.max_drift
        );
    }
}

#[test]
fn d_laminated_upper_ply_first_then_lower_two_main_cracks() {
    let s = Scene::preset("laminated_beam").unwrap();
    let run = run(&s, 500.0 * US);
    println!(
        "laminated: {:?}; near main crack {:?}; energy drift {:.3e} of {:.4} J; fracture {:.4e} J; broken {}",
        run.plies, run.near_main, run.max_drift, run.initial, run.fracture_energy, run.broken
    );
    let lower = run.plies.iter().find(|p| p.ply == 0).unwrap();
    let upper = run.plies.iter().find(|p| p.ply == 2).unwrap();
    check_bending_crack(upper, 14.0 * MM, 50.0 * US, 80.0 * US, 1.0 * MM);
    check_bending_crack(lower, 0.0, 205.0 * US, 225.0 * US, 1.0 * MM);
    check_pinned(
        "laminated, upper ply",
        upper,
        &Pinned {
            onset: (59.68 * US, 0.5 * US),
            onset_from_plane: (0.0, 1.0 * MM),
            through: (93.24 * US, 10.0 * US),
            main_from_plane: (1.5 * MM, 2.0 * MM),
        },
    );
    check_pinned(
        "laminated, lower ply",
        lower,
        &Pinned {
            onset: (291.84 * US, 5.0 * US),
            onset_from_plane: (4.0 * MM, 6.0 * MM),
            through: (317.81 * US, 22.0 * US),
            main_from_plane: (1.5 * MM, 12.0 * MM),
        },
    );
    // the upper ply cracks through before the lower one starts: the PVB carries the load in
    // between ("after the PVB compressed fully")
    assert!(upper.through_time.unwrap() < lower.onset_time.unwrap());
    // two main cracks by 500 us, one per ply, each holding most of its ply's broken bonds
    assert!(run.near_main.iter().all(|&f| f >= 0.5), "{:?}", run.near_main);
    assert!(run.max_drift <= 0.02 * run.initial, "drift {:e} J of {:e} J", run.max_drift, run.initial);
}

/// Advances both models step by step and returns the number of steps they stayed bit-identical
/// (positions, velocities, rotations of every DOF), up to `steps`.
fn identical_steps(a: &mut Model, b: &mut Model, steps: usize, stop: impl Fn(&Model) -> bool) -> usize {
    for k in 0..steps {
        let same = a.state.node_x == b.state.node_x
            && a.state.node_v == b.state.node_v
            && a.state.de_x == b.state.de_x
            && a.state.de_v == b.state.de_v
            && a.state.de_omega == b.state.de_omega
            && a.state.de_q == b.state.de_q
            && a.state.impactor.as_ref().map(|i| (i.bottom, i.velocity))
                == b.state.impactor.as_ref().map(|i| (i.bottom, i.velocity));
        if !same || stop(b) {
            return k;
        }
        a.step();
        b.step();
    }
    steps
}

#[test]
fn f_fracture_off_is_the_elastic_solver_bit_for_bit() {
    let mut s = Scene::preset("three_point_bending_fracture").unwrap();
    s.de_radius = 1.0 * MM;
    let mut off = s.clone();
    off.fracture.enabled = false;
    // fracture on with an unreachable strength (the top of its range, 1e11 Pa: onset at a bond
    // strain of 1.4) walks the fracture loops and never leaves the connective state: identical
    // to the elastic solver for the whole run
    let mut strong = s.clone();
    strong.fracture.tensile_strength = laminated_glass::scene::ranges::TENSILE_STRENGTH.1;
    let (mut a, mut b) = (Model::new(&off).unwrap(), Model::new(&strong).unwrap());
    assert!(a.state.fracture.is_none() && b.state.fracture.is_some());
    let n = (120.0 * US / a.dt) as usize;
    assert_eq!(identical_steps(&mut a, &mut b, n, |_| false), n);
    // with Table 1's strength: identical until the first bond leaves the connective state,
    // different afterwards
    let (mut a, mut b) = (Model::new(&off).unwrap(), Model::new(&s).unwrap());
    let k = identical_steps(&mut a, &mut b, n, |m| m.state.fracture.as_ref().unwrap().first_onset().is_some());
    let onset = b.state.fracture.as_ref().unwrap().first_onset().expect("cracks within 120 us");
    assert!(k > 0 && k < n);
    // (one step after the onset; t_n + dt - t_n may exceed dt by a rounding)
    assert!((b.state.time - onset).abs() <= b.dt * (1.0 + 1e-9), "stopped at {} s, onset at {} s", b.state.time, onset);
    a.step();
    b.step();
    assert_ne!(a.state.de_x, b.state.de_x, "after the onset the runs must differ");
}
