//! Discrete elements: rigid spheres on a cubic lattice (spacing 2r, each filling a cube of
//! volume V = 8 r^3) joined by the springs of the 27-sphere model (section 2.2).
//!
//! * [`lattice`]: the spring constants of Eq. (2);
//! * [`bond`]: one bond's energy, forces and moments (Eq. 1);
//! * [`rotation`]: the rotational update of Eq. (1);
//! * [`stress`]: the averaged stress tensor of Eq. (9).

pub mod bond;
pub mod lattice;
pub mod rotation;
pub mod stress;

pub use bond::Bonds;
