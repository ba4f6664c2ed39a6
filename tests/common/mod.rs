//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod euler_bernoulli;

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
    while model.time < t_end - 0.5 * model.dt {
        model.step();
        sample(model);
    }
}
