//! Discrete elements: rigid spheres on a cubic lattice (spacing 2r, each filling a cube of
//! volume V = 8 r^3) joined by the springs of the 27-sphere model (section 2.2).
//!
//! * [`lattice`]: the spring constants of Eq. (2);
//! * [`bond`]: one bond's energy, forces and moments (Eq. 1);
//! * [`bond_kernel`]: the same, vectorised across bonds of one lattice direction;
//! * [`cohesive`]: the extrinsic cohesive law, Eq. (3)-(7);
//! * [`fracture`]: each bond's state (connective, cohesive, broken), onset, energy;
//! * [`fragment_contact`]: contact of DEs whose bond has broken;
//! * [`rotation`]: the rotational update of Eq. (1);
//! * [`stress`]: the averaged stress tensor of Eq. (9).

pub mod bond;
pub mod bond_kernel;
pub mod fracture;
pub mod fragment_contact;
pub mod lattice;
pub mod rotation;
pub mod stress;

pub use crate::material::CohesiveLaw;
pub use bond::{BondState, Bonds};
pub use fracture::Fracture;
