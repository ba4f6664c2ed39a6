//! How a run is driven from outside: the co-simulation's input modes.
//!
//! * [`Drive::Scene`]: the scene's own loading (its force patch's ramp, its free impactor);
//! * [`Drive::Force`]: the input force (N, y; negative pushes down) acts over the load patch: the
//!   scene's force patch, or else the impactor's contact points (weighted by area: a block's
//!   footprint; for a sphere every top point within R of its axis, so give a sphere scene a force
//!   patch for a concentrated load); no impactor body;
//! * [`Drive::Motion`]: the rigid impactor follows the inputs: within a communication step from
//!   t_c its bottom face is at y_0 + position + velocity (t - t_c);
//! * [`Drive::Free`]: the impactor is integrated from its mass and initial velocity, with the
//!   input force as an extra external force on it.

use thiserror::Error;

/// The input mode of a run (the scene's `input_mode`).
pub use crate::scene::InputMode as Drive;

/// Input values, held constant over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    /// y-force, N (force: on the patch; free: on the impactor).
    pub force: f64,
    /// y-displacement of the impactor from its start, m (motion).
    pub position: f64,
    /// y-velocity of the impactor, m/s (motion).
    pub velocity: f64,
}

/// Why a drive or a step was refused.
#[derive(Debug, Error, PartialEq)]
pub enum DriveError {
    /// The scene has nothing the mode can act on.
    #[error("input mode {mode:?} needs {needs}, which scene '{scene}' does not have")]
    Unsupported { mode: Drive, needs: &'static str, scene: String },
    /// The drive can only be chosen before the first step.
    #[error("the input mode can only be set before the first step (t = {time:e} s)")]
    AlreadyRunning { time: f64 },
    /// A non-finite input or a bad step size.
    #[error("invalid {what}: {value:e}")]
    InvalidInput { what: &'static str, value: f64 },
    /// The state became non-finite.
    #[error("the solution diverged (non-finite state) at t = {time:e} s")]
    Diverged { time: f64 },
}
