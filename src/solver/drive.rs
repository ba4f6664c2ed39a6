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

use crate::scene::ranges;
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

impl Inputs {
    /// Physical range of the force input, N (as a scene's force patch).
    pub const FORCE_RANGE: (f64, f64) = (-ranges::FORCE, ranges::FORCE);
    /// Of the position input, m (as a scene's lengths).
    pub const POSITION_RANGE: (f64, f64) = (-ranges::LENGTH, ranges::LENGTH);
    /// Of the velocity input, m/s (as a scene's impactor speed).
    pub const VELOCITY_RANGE: (f64, f64) = (-ranges::SPEED, ranges::SPEED);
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
    /// The guard's wall-clock limit stopped the communication step at model time `time`.
    #[error("the wall-clock limit of {limit:e} s per communication step stopped it at model time t = {time:e} s")]
    Interrupted { time: f64, limit: f64 },
}

/// Bounds and reports the wall time of one [`crate::solver::Model::advance_guarded`].
pub struct StepGuard<'a> {
    /// Wall-clock limit of one communication step, s; infinite: none.
    pub wall_limit: f64,
    /// Wall time between two progress reports, s; infinite: none.
    pub report_every: f64,
    /// Called with (model time, end of the communication step, internal steps so far, wall s).
    pub report: Option<&'a mut dyn FnMut(f64, f64, u64, f64)>,
    start: Option<std::time::Instant>,
    next_report: f64,
    steps: u64,
}

impl Default for StepGuard<'_> {
    fn default() -> Self {
        StepGuard {
            wall_limit: f64::INFINITY,
            report_every: f64::INFINITY,
            report: None,
            start: None,
            next_report: f64::INFINITY,
            steps: 0,
        }
    }
}

impl<'a> StepGuard<'a> {
    /// A guard with a wall-clock limit (s, infinite: none) reporting every `report_every` s of
    /// wall time (infinite: never).
    pub fn new(wall_limit: f64, report_every: f64, report: Option<&'a mut dyn FnMut(f64, f64, u64, f64)>) -> Self {
        StepGuard { wall_limit, report_every, report, ..Default::default() }
    }

    /// Whether the guard reads the clock at all (a default guard does not).
    fn active(&self) -> bool {
        self.wall_limit.is_finite() || self.report_every.is_finite()
    }

    pub(crate) fn start(&mut self) {
        self.steps = 0;
        if self.active() {
            self.start = Some(std::time::Instant::now());
            self.next_report = self.report_every;
        }
    }

    /// After an internal step ending at model time `t` of a communication step ending at
    /// `t_end`: reports progress when due; true when the wall-clock limit is reached.
    pub(crate) fn after_step(&mut self, t: f64, t_end: f64) -> bool {
        self.steps += 1;
        let Some(start) = self.start else { return false };
        let wall = start.elapsed().as_secs_f64();
        if wall >= self.next_report {
            if let Some(r) = self.report.as_mut() {
                r(t, t_end, self.steps, wall);
            }
            self.next_report = wall + self.report_every;
        }
        wall >= self.wall_limit
    }
}
