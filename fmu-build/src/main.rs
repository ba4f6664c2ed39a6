//! Builds the LaminatedGlass cdylib in release and writes `target/fmu/LaminatedGlass.fmu`:
//! `modelDescription.xml`, `binaries/linux64/LaminatedGlass.so`, `resources/` and
//! `documentation/index.html`. It checks that the committed modelDescription.xml is the one the
//! variable table generates and that the library needs nothing beyond libc, libm, libpthread,
//! libdl and libgcc_s (and the loader). With `--simulate` it then unpacks the archive, loads the
//! binary from it and runs the default experiment through the FMI API.
//!
//!   cargo run --release -p fmu-build -- --simulate

mod importer;

use clap::Parser;
use laminated_glass::fmi2::model_description_xml;
use laminated_glass::fmi2::variables::{Causality, VARIABLES};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Parser)]
struct Args {
    /// Rewrite modelDescription/modelDescription.xml from the variable table first.
    #[arg(long)]
    update_model_description: bool,
    /// After packaging, run the default experiment through the packaged FMU.
    #[arg(long)]
    simulate: bool,
    /// Stop time of the simulation, s (default 1 ms: the impact and the rebound; the
    /// DefaultExperiment runs 5 ms).
    #[arg(long, default_value_t = 0.001)]
    stop_time: f64,
    /// Communication step, s.
    #[arg(long, default_value_t = 1e-5)]
    step: f64,
}

const ALLOWED: [&str; 7] =
    ["libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "librt.so.1"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"))
}

/// DT_NEEDED entries of an ELF shared object.
fn needed_libraries(data: &[u8]) -> Result<Vec<String>, String> {
    use object::read::elf::{Dyn, FileHeader, SectionHeader};
    use object::Endianness;
    let header = object::elf::FileHeader64::<Endianness>::parse(data).map_err(|e| e.to_string())?;
    let endian = header.endian().map_err(|e| e.to_string())?;
    let sections = header.sections(endian, data).map_err(|e| e.to_string())?;
    let mut out = vec![];
    for section in sections.iter() {
        if let Some((entries, link)) = section.dynamic(endian, data).map_err(|e| e.to_string())? {
            let strings = sections.strings(endian, data, link).map_err(|e| e.to_string())?;
            for d in entries {
                if d.tag32(endian) == Some(object::elf::DT_NEEDED) {
                    let name = d.string(endian, strings).map_err(|e| e.to_string())?;
                    out.push(String::from_utf8_lossy(name).to_string());
                }
            }
        }
    }
    Ok(out)
}

fn documentation() -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let caus = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{caus}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.ty,
            v.unit.unwrap_or("-"),
            v.start.unwrap_or(""),
            v.description.replace('<', "&lt;")
        ));
    }
    format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>LaminatedGlass</title></head><body>\n\
         <h1>LaminatedGlass</h1><p>FMI 2.0 co-simulation FMU of laminated glass under impact: the four-point combined \
         DE/FE model of Xu &amp; Zang (2014). Elastic solver; see the project README for its validation.</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table></body></html>\n"
    )
}

fn package(so: &Path, xml: &str, out: &Path) -> Result<(), String> {
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut add = |name: &str, data: &[u8]| -> Result<(), String> {
        zip.start_file(name, opts).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())
    };
    add("modelDescription.xml", xml.as_bytes())?;
    add("binaries/linux64/LaminatedGlass.so", &std::fs::read(so).map_err(|e| e.to_string())?)?;
    for name in laminated_glass::scene::Scene::PRESETS {
        let scene = laminated_glass::scene::Scene::preset(name).map_err(|e| e.to_string())?;
        add(&format!("resources/{name}.toml"), scene.to_toml().as_bytes())?;
    }
    add("documentation/index.html", documentation().as_bytes())?;
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

fn simulate(fmu_path: &Path, stop: f64, h: f64) -> Result<(), String> {
    let dir = target_dir().join("fmu").join("unpacked");
    let _ = std::fs::remove_dir_all(&dir);
    let file = std::fs::File::open(fmu_path).map_err(|e| e.to_string())?;
    zip::ZipArchive::new(file).map_err(|e| e.to_string())?.extract(&dir).map_err(|e| e.to_string())?;
    let fmu = importer::Fmu::load(&dir.join("binaries/linux64/LaminatedGlass.so"), &dir.join("modelDescription.xml"))?;
    let inst = fmu.instantiate("default", None).map_err(|m| m.join("; "))?;
    let check = |s: i32, what: &str| {
        if s == importer::OK {
            Ok(())
        } else {
            Err(format!("{what} returned {s}: {:?}", inst.messages()))
        }
    };
    check(inst.setup(0.0, Some(stop)), "fmi2SetupExperiment")?;
    check(inst.enter_initialization(), "fmi2EnterInitializationMode")?;
    check(inst.exit_initialization(), "fmi2ExitInitializationMode")?;
    let csv_path = target_dir().join("fmu").join("default_run.csv");
    let mut csv = std::fs::File::create(&csv_path).map_err(|e| e.to_string())?;
    writeln!(csv, "time_s,contact_force_N,deflection_m").map_err(|e| e.to_string())?;
    let wall = std::time::Instant::now();
    let n = (stop / h).round() as usize;
    let (mut peak_d, mut peak_f): (f64, f64) = (0.0, 0.0);
    for k in 0..n {
        let t = k as f64 * h;
        check(inst.do_step(t, h), "fmi2DoStep")?;
        let (d, f) = (inst.get_real("deflection"), inst.get_real("contact_force"));
        peak_d = peak_d.min(d);
        peak_f = peak_f.max(f);
        writeln!(csv, "{:.9e},{f:.9e},{d:.9e}", t + h).map_err(|e| e.to_string())?;
    }
    check(inst.terminate(), "fmi2Terminate")?;
    println!(
        "default scene through the FMU: {n} steps of {h:e} s to {stop:e} s in {:.1} s wall; peak deflection {:.4e} m, peak contact force {:.1} N; wrote {}",
        wall.elapsed().as_secs_f64(),
        peak_d,
        peak_f,
        csv_path.display()
    );
    Ok(())
}

fn main() {
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("fmu-build: {e}");
        std::process::exit(1);
    }
}

fn run(args: &Args) -> Result<(), String> {
    let xml = model_description_xml();
    let md_path = root().join("modelDescription").join("modelDescription.xml");
    if args.update_model_description {
        std::fs::write(&md_path, &xml).map_err(|e| e.to_string())?;
        println!("wrote {}", md_path.display());
    }
    let committed = std::fs::read_to_string(&md_path).map_err(|e| format!("{}: {e}", md_path.display()))?;
    if committed != xml {
        return Err(format!(
            "{} differs from the variable table; rerun with --update-model-description",
            md_path.display()
        ));
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // with fmu-build in the set, features unify as in the build that runs us, so the
    // dependencies are reused and only the cdylib is linked
    let status = Command::new(cargo)
        .args(["build", "--release", "-p", "laminated-glass", "-p", "fmu-build"])
        .current_dir(root())
        .status()
        .map_err(|e| e.to_string())?;
    if !status.success() {
        return Err("cargo build of the cdylib failed".into());
    }
    let so = target_dir().join("release").join("liblaminated_glass.so");
    let data = std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;
    let needed = needed_libraries(&data)?;
    let foreign: Vec<&String> = needed.iter().filter(|n| !ALLOWED.contains(&n.as_str())).collect();
    if !foreign.is_empty() {
        return Err(format!("{} needs {foreign:?} beyond libc, libm, libpthread, libdl and libgcc_s", so.display()));
    }
    let out_dir = target_dir().join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let out = out_dir.join("LaminatedGlass.fmu");
    package(&so, &xml, &out)?;
    let size = std::fs::metadata(&out).map_err(|e| e.to_string())?.len();
    println!("wrote {} ({size} bytes; the library needs {needed:?})", out.display());
    if args.simulate {
        simulate(&out, args.stop_time, args.step)?;
    }
    Ok(())
}
