//! LaminatedGlass: the four-point combined discrete/finite element model of laminated glass under
//! impact (Xu & Zang 2014, Int. J. Solids Struct. 51, "Four-point combined DE/FE algorithm for
//! brittle fracture analysis of laminated glass").
//!
//! Data flows one way: [`scene::Scene`] -> [`mesh::build`] -> [`solver::Model`] ->
//! [`solver::Model::step`] -> outputs ([`solver::Model::deflection`], energies, stresses).
//! Nothing in this crate below `fmi2/` knows about FMI.
//!
//! Units are SI throughout (m, kg, s, N, Pa); axes: x along the beam, y up (the impactor moves in
//! -y), z across the width.

// Index loops over struct-of-arrays state are the clearest form of the kernels.
#![allow(clippy::needless_range_loop)]

pub mod contact;
pub mod coupling;
pub mod de;
pub mod exec;
pub mod fe;
pub mod fmi2;
pub mod injury;
pub mod material;
pub mod mesh;
pub mod scene;
pub mod solver;

/// 3-vector of `f64`, the one vector type of the crate.
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3x3 matrix of `f64`.
pub type Mat3 = nalgebra::Matrix3<f64>;
