//! FMI 2.0 co-simulation export: the C ABI ([`abi`], thin and panic-safe), the instance state
//! machine ([`instance`]), what it carries and an FMU state copies ([`snapshot`]), the states it
//! has handed out ([`fmu_states`]), the variable table that generates modelDescription.xml
//! ([`variables`]), logging ([`logging`]) and the C types ([`types`]). Nothing below this module
//! knows about FMI.
//!
//! Call chain: importer -> `fmi2Xxx` (null check, state mask, `catch_unwind`) -> `Instance`
//! method -> `solver::Model`.

pub mod abi;
pub mod fmu_states;
pub mod instance;
pub mod logging;
pub mod snapshot;
pub mod types;
pub mod variables;

pub use variables::model_description_xml;
