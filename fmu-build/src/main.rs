//! Packager for `LaminatedGlass.fmu`.
//!
//! The FMI 2.0 export ABI and the archive layout are the subject of the FMU issue; until then this
//! binary only states that, so nobody mistakes it for a working packager.

fn main() {
    eprintln!("fmu-build: packaging is not implemented yet (see the FMU issue); nothing was written");
    std::process::exit(2);
}
