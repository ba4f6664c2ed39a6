//! The ground floor: how the physics is executed, none of the physics. Threads that an instance
//! owns ([`parallel`]), the colouring of scatter chunks that makes sums independent of the thread
//! count ([`colouring`]), and the SIMD lanes the kernels are written over ([`simd`]). The physics
//! rooms depend on it; it depends on nothing of the crate.

pub mod colouring;
pub mod parallel;
pub mod simd;
