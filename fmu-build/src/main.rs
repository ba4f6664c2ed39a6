//! Builds the LaminatedGlass cdylib in release and writes `target/fmu/LaminatedGlass.fmu`:
//! `modelDescription.xml`, `binaries/linux64/LaminatedGlass.so`, `resources/` and
//! `documentation/index.html`. It checks that the committed modelDescription.xml is the one the
//! variable table generates and that the library needs nothing beyond libc, libm, libpthread,
//! libdl and libgcc_s (and the loader), none of them newer than glibc 2.17. With `--simulate` it
//! then unpacks the archive, loads the binary from it and runs the default experiment through
//! the FMI API.
//!
//! Old hosts: the binary is linked against glibc 2.17 (RHEL/CentOS 7; RHEL 8 has 2.28, Ubuntu
//! 20.04 2.31) by cargo-zigbuild with zig as the linker, both from PyPI, which fmu-build installs
//! itself into a venv under target/ on first use. `--native` links with the host's toolchain
//! instead (the binary then needs the host's glibc).
//!
//!   cargo run --release -p fmu-build -- --simulate

use clap::Parser;
use fmi2_importer as importer;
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
    /// Link with the host's toolchain instead of cargo-zigbuild against glibc 2.17.
    #[arg(long)]
    native: bool,
}

/// The newest glibc symbol version the linux64 binary may need.
const GLIBC_FLOOR: (u32, u32) = (2, 17);
/// The zigbuild target: the host's triple with the glibc version to link against.
const ZIG_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";
/// The PyPI packages of the old-host build, pinned to the versions it was checked with, one per
/// line (a pip requirements file: tests/run.sh installs them ahead, while cargo compiles).
const ZIG_REQUIREMENTS: &str = include_str!("../zig-tools.txt");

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

/// (library, version) of every symbol version the ELF shared object needs (SHT_GNU_VERNEED).
fn needed_versions(data: &[u8]) -> Result<Vec<(String, String)>, String> {
    use object::read::elf::{FileHeader, SectionHeader};
    use object::Endianness;
    let header = object::elf::FileHeader64::<Endianness>::parse(data).map_err(|e| e.to_string())?;
    let endian = header.endian().map_err(|e| e.to_string())?;
    let sections = header.sections(endian, data).map_err(|e| e.to_string())?;
    let mut out = vec![];
    let Some((mut needs, link)) = sections.gnu_verneed(endian, data).map_err(|e| e.to_string())? else {
        return Ok(out);
    };
    let strings = sections.section(link).and_then(|s| s.strings(endian, data)).map_err(|e| e.to_string())?;
    let strings = strings.ok_or("SHT_GNU_VERNEED without a string table")?;
    while let Some((need, mut aux)) = needs.next().map_err(|e| e.to_string())? {
        let lib = String::from_utf8_lossy(need.file(endian, strings).map_err(|e| e.to_string())?).to_string();
        while let Some(a) = aux.next().map_err(|e| e.to_string())? {
            let v = String::from_utf8_lossy(a.name(endian, strings).map_err(|e| e.to_string())?).to_string();
            out.push((lib.clone(), v));
        }
    }
    Ok(out)
}

/// The glibc versions above [`GLIBC_FLOOR`] among `versions`, and the newest one.
fn glibc_beyond_floor(versions: &[(String, String)]) -> (Vec<String>, Option<(u32, u32)>) {
    let parse = |v: &str| -> Option<(u32, u32)> {
        let rest = v.strip_prefix("GLIBC_")?;
        let mut it = rest.split('.').map(|x| x.parse::<u32>().ok());
        Some((it.next()??, it.next().flatten().unwrap_or(0)))
    };
    let mut newest = None;
    let mut beyond = vec![];
    for (lib, v) in versions {
        if let Some(ver) = parse(v) {
            newest = newest.max(Some(ver));
            if ver > GLIBC_FLOOR {
                beyond.push(format!("{v} ({lib})"));
            }
        }
    }
    (beyond, newest)
}

/// A venv under target/ with cargo-zigbuild and ziglang from PyPI; returns its bin directory.
fn zig_tools() -> Result<PathBuf, String> {
    let venv = target_dir().join("zigbuild-venv");
    let bin = venv.join("bin");
    // the stamp is the requirements file as this function installed it (tests/run.sh installs the
    // packages ahead, without a stamp: the pip install below then finds them in place)
    let stamp = venv.join("installed.txt");
    let packages: Vec<&str> = ZIG_REQUIREMENTS.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    let want = packages.join(" ");
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(ZIG_REQUIREMENTS) && bin.join("cargo-zigbuild").exists()
    {
        return Ok(bin);
    }
    let run = |cmd: &mut Command, what: &str| -> Result<(), String> {
        let st = cmd.status().map_err(|e| format!("{what}: {e}"))?;
        if st.success() {
            Ok(())
        } else {
            Err(format!("{what} failed ({st}); `--native` builds without the glibc 2.17 floor"))
        }
    };
    if !bin.join("python").exists() {
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv), "python3 -m venv")?;
    }
    println!("fmu-build: installing {want} into {}", venv.display());
    run(Command::new(bin.join("pip")).args(["install", "-q"]).args(&packages), "pip install")?;
    std::fs::write(&stamp, ZIG_REQUIREMENTS).map_err(|e| e.to_string())?;
    Ok(bin)
}

/// Builds the cdylib; returns the path of the .so.
fn build_library(native: bool) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    if native {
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
        return Ok(target_dir().join("release").join("liblaminated_glass.so"));
    }
    let bin = zig_tools()?;
    let path = std::env::join_paths(
        std::iter::once(bin.clone()).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .map_err(|e| e.to_string())?;
    let status = Command::new(bin.join("cargo-zigbuild"))
        .args(["zigbuild", "--release", "-p", "laminated-glass", "--target", ZIG_TARGET])
        .env("PATH", path)
        .env("CARGO", &cargo)
        .current_dir(root())
        .status()
        .map_err(|e| format!("cargo-zigbuild: {e}"))?;
    if !status.success() {
        return Err(format!("cargo zigbuild --target {ZIG_TARGET} failed; `--native` builds without the glibc floor"));
    }
    Ok(target_dir().join("x86_64-unknown-linux-gnu").join("release").join("liblaminated_glass.so"))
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
            v.ty(),
            v.unit.unwrap_or("-"),
            v.start.unwrap_or(""),
            v.description.replace('<', "&lt;")
        ));
    }
    format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>LaminatedGlass</title></head><body>\n\
         <h1>LaminatedGlass</h1><p>FMI 2.0 co-simulation FMU of laminated glass under impact: the four-point combined \
         DE/FE model of Xu &amp; Zang (2014). See the project's README and docs/ for its validation.</p>\n\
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
        add(&format!("resources/{name}.toml"), scene.to_minimal_toml().as_bytes())?;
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
    let wall = wall.elapsed().as_secs_f64();
    let estimated = inst.get_real("estimated_cost");
    check(inst.terminate(), "fmi2Terminate")?;
    println!(
        "default scene through the FMU: {n} steps of {h:e} s to {stop:e} s in {wall:.1} s wall ({:.3e} wall s per simulated s; estimated_cost {estimated:.3e}); peak deflection {:.4e} m, peak contact force {:.1} N; wrote {}",
        wall / stop,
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
    let doc_path = root().join("docs").join("fmu.md");
    let doc = std::fs::read_to_string(&doc_path).map_err(|e| format!("{}: {e}", doc_path.display()))?;
    let generated = laminated_glass::fmi2::variables::with_markdown_table(&doc)
        .ok_or_else(|| format!("{}: the markers of the variable table are missing", doc_path.display()))?;
    if args.update_model_description {
        std::fs::write(&md_path, &xml).map_err(|e| e.to_string())?;
        std::fs::write(&doc_path, &generated).map_err(|e| e.to_string())?;
        println!("wrote {} and the variable table of {}", md_path.display(), doc_path.display());
    }
    let committed = std::fs::read_to_string(&md_path).map_err(|e| format!("{}: {e}", md_path.display()))?;
    if committed != xml {
        return Err(format!(
            "{} differs from the variable table; rerun with --update-model-description",
            md_path.display()
        ));
    }
    let so = build_library(args.native)?;
    let data = std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;
    let needed = needed_libraries(&data)?;
    let foreign: Vec<&String> = needed.iter().filter(|n| !ALLOWED.contains(&n.as_str())).collect();
    if !foreign.is_empty() {
        return Err(format!("{} needs {foreign:?} beyond libc, libm, libpthread, libdl and libgcc_s", so.display()));
    }
    let (beyond, newest) = glibc_beyond_floor(&needed_versions(&data)?);
    if !args.native && !beyond.is_empty() {
        return Err(format!("{} needs {beyond:?}, newer than glibc {}.{}", so.display(), GLIBC_FLOOR.0, GLIBC_FLOOR.1));
    }
    let newest = newest.map_or("none".to_string(), |(a, b)| format!("GLIBC_{a}.{b}"));
    let out_dir = target_dir().join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let out = out_dir.join("LaminatedGlass.fmu");
    package(&so, &xml, &out)?;
    let size = std::fs::metadata(&out).map_err(|e| e.to_string())?.len();
    println!("wrote {} ({size} bytes; the library needs {needed:?}, glibc symbols up to {newest})", out.display());
    if args.simulate {
        simulate(&out, args.stop_time, args.step)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glibc_versions_beyond_the_floor_are_found() {
        let v = |lib: &str, ver: &str| (lib.to_string(), ver.to_string());
        let (beyond, newest) = glibc_beyond_floor(&[
            v("libc.so.6", "GLIBC_2.2.5"),
            v("libc.so.6", "GLIBC_2.17"),
            v("libgcc_s.so.1", "GCC_3.0"),
        ]);
        assert!(beyond.is_empty());
        assert_eq!(newest, Some((2, 17)));
        let (beyond, newest) = glibc_beyond_floor(&[v("libc.so.6", "GLIBC_2.34"), v("libm.so.6", "GLIBC_2.29")]);
        assert_eq!(beyond, ["GLIBC_2.34 (libc.so.6)", "GLIBC_2.29 (libm.so.6)"]);
        assert_eq!(newest, Some((2, 34)));
    }

    /// The packaged binary (`fmu-build --simulate`, run first by tests/run.sh) needs no glibc
    /// symbol newer than 2.17, read from its SHT_GNU_VERNEED section.
    #[test]
    fn the_packaged_binary_loads_on_glibc_2_17() {
        let so = target_dir().join("fmu/unpacked/binaries/linux64/LaminatedGlass.so");
        let data = std::fs::read(&so).unwrap_or_else(|e| panic!("{}: {e}: run fmu-build first", so.display()));
        let versions = needed_versions(&data).unwrap();
        assert!(versions.iter().any(|(lib, _)| lib == "libc.so.6"), "{versions:?}");
        let (beyond, newest) = glibc_beyond_floor(&versions);
        assert!(beyond.is_empty(), "{beyond:?}");
        assert!(newest.is_some_and(|v| v <= GLIBC_FLOOR), "{newest:?}");
    }
}
