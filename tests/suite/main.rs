//! The integration tests in one binary, a module per topic (`cargo test --test suite plate::`
//! runs one; `cargo nextest run -E 'test(/^plate::/)'` likewise). One binary instead of 31
//! compiles in about a quarter of the time (measured with `cargo build --timings`: 32 s against
//! 112 s of the separate binaries; each of them compiled the same generic code and linked the
//! library again). Three stay binaries of their own: `fmi_fuzz` (it changes its process's working
//! directory), `no_alloc` and `budget` (each installs a counting global allocator).

mod auto_zone;
mod cantilever;
mod cohesive_law;
mod consistency;
mod counts;
mod crack_faces;
mod crack_front;
mod de_lattice;
mod delamination;
mod drive;
mod edge_bead;
mod face_cracks;
mod field_output;
mod fmu_hard_cases;
mod fmu_import;
mod fmu_scenes;
mod fracture;
mod glass_strength;
mod hard_cases;
mod head_injury;
mod headform;
mod interface;
mod kernels;
mod model_description;
mod multi_rate;
mod oblique_impact;
mod plate;
mod pvb;
mod scene_files;
mod scene_validation;
mod soak;
mod stability;
mod threads;
mod three_point_bending;
mod visco_hyperelastic;
mod visco_interlayer;
mod windshield;
