//! What the integration tests and the validation examples share: closed-form references, the
//! plate scenes, the small beam, the unpacked FMU.

pub mod euler_bernoulli;
pub mod plate_theory;
pub mod plates;

use laminated_glass::solver::Model;

/// Small deterministic pseudo-random numbers in [-0.5, 0.5) (xorshift).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Runs `model` to `t_end`, calling `sample(model)` after every step.
pub fn run_until(model: &mut Model, t_end: f64, mut sample: impl FnMut(&Model)) {
    while model.state.time < t_end - 0.5 * model.dt {
        model.step();
        sample(model);
    }
}

/// A small beam for hard cases and fuzzing: the three-point bending preset shrunk to 24 x 4 x 4
/// mm at r = 1 mm (384 cells), a DE zone over 8-16 mm, 2 mm supports at the ends and a 10 g,
/// 2 x 2 x 4 mm block at mid-span at the preset's 1 m/s.
pub fn small_beam() -> laminated_glass::scene::Scene {
    use laminated_glass::scene::{DeZone, ImpactorShape, Scene};
    const MM: f64 = 1e-3;
    let mut s = Scene::three_point_bending();
    s.name = "small_beam".into();
    s.de_radius = 1.0 * MM;
    s.length = 24.0 * MM;
    s.width = 4.0 * MM;
    s.plies[0].thickness = 4.0 * MM;
    s.de_zone = DeZone::Box { min: [8.0 * MM, 0.0, 0.0], max: [16.0 * MM, 4.0 * MM, 4.0 * MM] };
    for (sup, x) in s.supports.iter_mut().zip([[0.0, 2.0 * MM], [22.0 * MM, 24.0 * MM]]) {
        sup.x = x;
        sup.height = 2.0 * MM;
    }
    let imp = s.impactor.as_mut().unwrap();
    imp.center_x = 12.0 * MM;
    imp.mass = 0.01;
    imp.shape = ImpactorShape::Block { size: [2.0 * MM, 2.0 * MM, 4.0 * MM] };
    s.probe = [12.0 * MM, 0.0, 2.0 * MM];
    s.stress_probe = [12.5 * MM, 0.5 * MM, 2.0 * MM];
    s
}

/// The FMU archive as `fmu-build --simulate` unpacked it (`tests/run.sh` runs that first):
/// `target/fmu/unpacked`, with `binaries/linux64/LaminatedGlass.so`, `modelDescription.xml` and
/// `resources/`.
pub fn unpacked_fmu() -> std::path::PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    target.join("fmu/unpacked")
}

/// What to do when the unpacked FMU is missing.
pub const BUILD_FMU_FIRST: &str =
    "build and unpack the FMU first (bash tests/run.sh does: cargo run --release -p fmu-build -- --simulate)";
