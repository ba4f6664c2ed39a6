//! Materials, below the physics: the isotropic elastic constants of Table 1 ([`elastic`]), the
//! extrinsic cohesive law of Eq. (3)-(7) ([`cohesive`]), the interlayer's finite-strain
//! viscoelastic law ([`visco_hyperelastic`]), published parameters of PVB for it ([`pvb`]), the
//! headform skin's law ([`skin`]), the Weibull law of a glass surface's strength ([`weibull`]) and
//! the subcritical growth of its flaws ([`subcritical_growth`]). The physics rooms (`de`, `fe`,
//! `coupling`, `contact`) and the scene take their laws and constants from
//! here; nothing here depends on them.

pub mod cohesive;
pub mod elastic;
pub mod pvb;
pub mod skin;
pub mod subcritical_growth;
pub mod visco_hyperelastic;
pub mod weibull;

pub use cohesive::CohesiveLaw;
pub use elastic::Material;
pub use skin::Skin;
pub use subcritical_growth::SubcriticalGrowth;
pub use weibull::WeibullLaw;
