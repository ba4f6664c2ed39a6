//! Results are bit-identical for every thread count: the same model stepped on 1, 2 and 3
//! threads (the chunks of each colour spread differently over the threads, the partial sums
//! taken in chunk order) gives the same positions, velocities, rotations, energies and crack
//! history, through fracture (bonds turning cohesive and broken, fragment contact) and through
//! the FMU's `threads` parameter. Equality is exact: any order-dependent sum would show at the
//! last bit within a few steps and grow through the chaotic fracture.

use fmi2_importer as importer;
use lg_testkit as common;

use importer::{Fmu, OK};
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;

#[test]
fn the_model_is_bit_identical_on_one_two_and_three_threads() {
    let mut s = Scene::preset("three_point_bending_fracture").unwrap();
    s.de_radius = 1e-3;
    bit_identical_on_one_two_and_three_threads(&s);
}

/// With the FE far field at twice the step (its hexahedra in a schedule of their own).
#[test]
fn the_multi_rate_model_is_bit_identical_on_one_two_and_three_threads() {
    let mut s = Scene::preset("three_point_bending_fracture").unwrap();
    s.de_radius = 1e-3;
    s.multi_rate.max_ratio = 2;
    assert_eq!(Model::new(&s).unwrap().step_ratio(), 2);
    bit_identical_on_one_two_and_three_threads(&s);
}

fn bit_identical_on_one_two_and_three_threads(s: &Scene) {
    let run = |threads: usize| {
        let mut m = Model::new(s).unwrap();
        m.set_threads(threads).unwrap();
        // through the onset (97 us at r = 1 mm) and the crack's growth
        let n = (120e-6 / m.dt) as usize;
        for k in 0..n {
            if k % 50 == 0 {
                m.step_with_energy();
            } else {
                m.step();
            }
        }
        let fr = m.state.fracture.as_ref().unwrap();
        assert!(fr.broken_bonds() > 0, "the run must fracture to test anything");
        (
            (
                m.state.node_x.clone(),
                m.state.node_v.clone(),
                m.state.de_x.clone(),
                m.state.de_v.clone(),
                m.state.de_q.clone(),
            ),
            (m.state.energy.balance(), m.state.energy.fracture, fr.onset_time.clone(), fr.broken_bonds()),
        )
    };
    let one = run(1);
    for threads in [2, 3] {
        let other = run(threads);
        assert!(one.0 == other.0, "state differs on {threads} threads");
        assert!(one.1 == other.1, "energies or crack history differ on {threads} threads");
    }
}

#[test]
fn the_fmu_is_bit_identical_for_every_threads_value() {
    let dir = common::unpacked_fmu();
    let fmu = Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))
        .unwrap_or_else(|e| panic!("{e}: {}", common::BUILD_FMU_FIRST));
    let run = |threads: i32| {
        let i = fmu.instantiate("t", None).unwrap();
        assert_eq!(i.set_string("scene", "three_point_bending_fracture"), OK);
        assert_eq!(i.set_real("de_radius", 1e-3), OK);
        assert_eq!(i.set_integer("threads", threads), OK);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_initialization(), OK);
        assert_eq!(i.exit_initialization(), OK, "{:?}", i.messages());
        let mut out = vec![];
        for k in 0..12 {
            assert_eq!(i.do_step(k as f64 * 1e-5, 1e-5), OK);
            out.push((i.get_real("deflection"), i.get_real("contact_force"), i.get_real("energy_balance")));
        }
        assert_eq!(i.get_integer("threads"), threads);
        (out, i.get_integer("broken_bonds"))
    };
    let one = run(1);
    assert!(one.1 > 0, "the run must fracture");
    for threads in [0, 2, 3] {
        assert!(run(threads) == one, "threads = {threads} differs from threads = 1");
    }
}

/// The greedy colouring of chunks (exec::colouring), moved from the library: a conflict never shares a colour.
mod colouring {
    use laminated_glass::exec::colouring::colour_chunks;

    #[test]
    fn slabs_take_two_colours_and_conflicts_never_share_one() {
        // a chain of slabs, each sharing its boundary with the next
        let chunks: Vec<Vec<u32>> = (0..10u32).map(|k| (10 * k..10 * k + 11).collect()).collect();
        let c = colour_chunks(chunks.clone());
        assert_eq!(c.iter().max(), Some(&1));
        for a in 0..chunks.len() {
            for b in a + 1..chunks.len() {
                if chunks[a].iter().any(|e| chunks[b].contains(e)) {
                    assert_ne!(c[a], c[b], "chunks {a} and {b} share an entity");
                }
            }
        }
    }
}

/// The thread team (exec::parallel), moved from the library: every item once, a worker's panic reaches the caller.
mod team {
    use laminated_glass::exec::parallel::{Scatter, SyncPtr, Team};
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn every_item_runs_once_on_any_team_and_the_team_joins() {
        for threads in [1, 2, 3] {
            let team = Team::new(threads).unwrap();
            let mut hits = vec![0u32; 1000];
            for _ in 0..50 {
                let p = SyncPtr::new(&mut hits);
                team.for_each(1000, &|k| {
                    // SAFETY: each item writes its own element
                    let s = unsafe { Scatter::from_raw(p) };
                    s.add(k, 1);
                });
            }
            assert!(hits.iter().all(|&h| h == 50), "{threads} threads");
        }
    }

    #[test]
    fn a_panic_in_a_worker_reaches_the_caller_and_the_team_still_works() {
        let team = Team::new(2).unwrap();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            team.for_each(100, &|k| {
                if k == 57 {
                    panic!("boom");
                }
            })
        }));
        assert!(r.is_err());
        let n = AtomicUsize::new(0);
        team.for_each(10, &|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.into_inner(), 10);
    }
}

/// `threads = 0` is `LAMINATED_GLASS_THREADS` when that holds a count in 1..=256 (tests/run.sh
/// sets 1: four test processes share two cores), else the cores available; any other value is
/// ignored. (The variable is set in this test's own process: nextest runs each test alone in
/// one; under plain `cargo test` another test of this file may see it, which changes its thread
/// count and not its results.)
#[test]
fn threads_zero_reads_the_environment_then_the_cores() {
    use laminated_glass::exec::parallel::{default_threads, THREADS_ENV};
    let saved = std::env::var_os(THREADS_ENV);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = Scene::preset("three_point_bending").unwrap();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    for (value, want) in
        [("3", 3), (" 2 ", 2), ("256", 256), ("0", cores), ("257", cores), ("many", cores), ("-1", cores)]
    {
        std::env::set_var(THREADS_ENV, value);
        assert_eq!(default_threads(), want, "{THREADS_ENV}={value:?}");
        if want <= 3 {
            m.set_threads(0).unwrap();
            assert_eq!(m.threads(), want, "{THREADS_ENV}={value:?}");
        }
    }
    std::env::remove_var(THREADS_ENV);
    assert_eq!(default_threads(), cores);
    if let Some(v) = saved {
        std::env::set_var(THREADS_ENV, v);
    }
}
