//! FMI 2.0 co-simulation export: the C ABI ([`abi`], thin and panic-safe), the instance's
//! lifecycle ([`instance`]: parameters to a model, initialisation, the communication step), what
//! it carries and an FMU state copies ([`snapshot`]), what it reports and when it writes VTK
//! frames ([`outputs`]), the states it has handed out ([`fmu_states`]), the variable table
//! (one row per variable: it generates modelDescription.xml and serves fmi2Get*/fmi2Set*,
//! [`variables`]), logging ([`logging`]) and the C types ([`types`]). Nothing below this module
//! knows about FMI.
//!
//! Call chain: importer -> `fmi2Xxx` (null check, state mask, `catch_unwind`) -> `Instance`
//! method or a variable's row -> `solver::Model`.

pub mod abi;
pub mod fmu_states;
pub mod instance;
pub mod logging;
pub mod outputs;
pub mod snapshot;
pub mod types;
pub mod variables;

pub use variables::model_description_xml;
