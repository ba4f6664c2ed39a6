//! Load/unload soak: 1,000 cycles of dlopen, instantiate, 10 doSteps on 2 threads, free,
//! dlclose in one process (through libloading, as a host that loads the FMU per run would). No
//! crash, and the resident memory grows by less than 20 MB from the 10th cycle to the last: an
//! instance that left a thread running past fmi2FreeInstance would crash at dlclose (its code
//! unmapped under it), and one that leaked its model (a small beam: about 150 kB) or its team
//! would grow the process by 150 MB over the run.

use fmi2_importer as importer;
use lg_testkit as common;

use importer::{Fmu, OK};

/// Resident set size of this process, bytes (Linux).
fn resident() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: f64 = statm.split_whitespace().nth(1).and_then(|v| v.parse().ok()).expect("resident pages");
    pages * 4096.0
}

#[test]
fn a_thousand_load_run_unload_cycles_neither_crash_nor_grow() {
    let dir = common::unpacked_fmu();
    let (lib, xml) = (dir.join("binaries/linux64/LaminatedGlass.so"), dir.join("modelDescription.xml"));
    assert!(lib.exists(), "{}", common::BUILD_FMU_FIRST);
    let scene_dir = std::env::temp_dir().join(format!("lg_soak_{}", std::process::id()));
    std::fs::create_dir_all(&scene_dir).unwrap();
    let scene = scene_dir.join("small_beam.toml");
    std::fs::write(&scene, common::small_beam().to_toml()).unwrap();
    let scene = scene.to_str().unwrap().to_string();
    let cycles = 1000;
    let mut at_10 = 0.0;
    let t0 = std::time::Instant::now();
    for cycle in 0..cycles {
        let fmu = Fmu::load(&lib, &xml).unwrap_or_else(|e| panic!("cycle {cycle}: {e}"));
        {
            let inst = fmu.instantiate("soak", None).unwrap_or_else(|m| panic!("cycle {cycle}: {m:?}"));
            assert_eq!(inst.set_string("scene", &scene), OK);
            assert_eq!(inst.set_integer("threads", 2), OK);
            assert_eq!(inst.setup(0.0, None), OK);
            assert_eq!(inst.enter_initialization(), OK);
            assert_eq!(inst.exit_initialization(), OK, "cycle {cycle}: {:?}", inst.messages());
            for k in 0..10 {
                assert_eq!(inst.do_step(k as f64 * 1e-6, 1e-6), OK, "cycle {cycle}: {:?}", inst.messages());
            }
            assert!(inst.get_real("deflection").is_finite());
            // the instance is freed here, its threads joined
        }
        drop(fmu); // dlclose
        if cycle == 9 {
            at_10 = resident();
        }
    }
    let growth = resident() - at_10;
    println!(
        "{cycles} cycles in {:.1} s; resident memory {:.1} MB after 10 cycles, growth {:.2} MB to the end",
        t0.elapsed().as_secs_f64(),
        at_10 / 1e6,
        growth / 1e6
    );
    std::fs::remove_dir_all(&scene_dir).ok();
    assert!(growth < 20e6, "resident memory grew by {:.1} MB over {} cycles", growth / 1e6, cycles - 10);
}
