//! The model's clock: communication points on a grid of whole nanoseconds.
//!
//! Co-simulation hosts form the times they pass to `fmi2DoStep` in different ways: fmpy's
//! `simulate_fmu` as start + (n + 1) h, a script by repeated addition, libcosim from integer
//! nanoseconds (k 10000 / 1e9). The same communication point then differs in its last bits from
//! host to host, and so would an internal step derived from it: in a chaotic run (glass that
//! cracks) such a difference grows into another answer. So a communication point is snapped to
//! the nearest whole [`TICK`] (1 ns, libcosim's own resolution) from the start, and the internal
//! steps of a communication step, their length and the model time at its end are functions of
//! the integer tick counts alone. Two hosts whose times for one point lie within half a tick of
//! the same whole nanosecond take bit-identical steps; repeated addition drifts far less than
//! that (h = 1e-7 s added 1e7 times, to 1 s: 2.5e-10 s).

/// One tick of the clock, s.
pub const TICK: f64 = 1e-9;

/// Ticks per second (the exact inverse of [`TICK`]).
const TICKS_PER_SECOND: f64 = 1e9;

/// The largest tick count, 2^53 (104 days): every count up to it is exact as an `f64`.
pub const MAX_TICKS: u64 = 1 << 53;

/// The whole number of ticks nearest to `t` (s from the start), or None when `t` is not finite,
/// before the start by half a tick or more, or beyond [`MAX_TICKS`].
pub fn ticks(t: f64) -> Option<u64> {
    let k = (t * TICKS_PER_SECOND).round();
    (k.is_finite() && k >= 0.0 && k <= MAX_TICKS as f64).then_some(k as u64)
}

/// The time of `ticks` ticks from the start, s: the `f64` nearest to it (both operands of the
/// division are exact).
pub fn seconds(ticks: u64) -> f64 {
    ticks as f64 / TICKS_PER_SECOND
}
