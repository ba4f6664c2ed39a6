//! The interlayer's viscosity in the step: the histories of the visco-hyperelastic hexahedra
//! ([`crate::material::visco_hyperelastic`]), committed once per step, and the energy their
//! viscosity takes out of the balance.
//!
//! Each step evaluates the forces at x_n with the histories from t_{n-1} and dt_prev (the law's
//! recurrence over the step just ended, [`HexForces::visco_forces`]); the commit then advances
//! each history to t_n with the instantaneous isochoric stress that evaluation left. What the
//! elements report as energy is the long-term elastic part; the overstress
//! Q = sum_i g_i H_i does the rest of the work, counted here as viscous (the trapezoidal
//! V (Q_n + Q_{n-1}) / 2 : (E_n - E_{n-1}), E the Green-Lagrange strain): it includes what the
//! Maxwell branches still hold, which relaxation dissipates later.
use crate::fe::hexahedron::{HexForces, StepWeights, ViscoHistory};
use crate::material::visco_hyperelastic::ViscoState;
use crate::Mat3;

/// The histories and the viscous dissipation of a model's visco-hyperelastic hexahedra (in
/// [`HexForces::visco`] order).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Viscosity {
    /// Each element's history at the last commit.
    pub states: Vec<ViscoState>,
    /// Each element's Green-Lagrange strain at the last commit.
    pub strain: Vec<Mat3>,
    /// Each element's overstress sum_i g_i H_i at the last commit, Pa.
    pub overstress: Vec<Mat3>,
    /// The overstress's work so far, J.
    pub dissipated: f64,
    /// The last evaluation's S_iso,0 and strain per element (scratch: [`Viscosity::reserve`]
    /// restores it in a clone or a deserialised state).
    #[serde(skip)]
    eval_s_iso0: Vec<Mat3>,
    #[serde(skip)]
    eval_strain: Vec<Mat3>,
}

impl Viscosity {
    /// Virgin histories for `elements` elements.
    pub fn new(elements: usize) -> Viscosity {
        let mut v = Viscosity {
            states: vec![ViscoState::default(); elements],
            strain: vec![Mat3::zeros(); elements],
            overstress: vec![Mat3::zeros(); elements],
            ..Default::default()
        };
        v.reserve();
        v
    }

    /// Sizes the evaluation scratch (allocates only when it was not: after a deserialisation).
    pub fn reserve(&mut self) {
        let n = self.states.len();
        self.eval_s_iso0.resize(n, Mat3::zeros());
        self.eval_strain.resize(n, Mat3::zeros());
    }

    /// The histories for an evaluation `dt` after the last commit, s.
    pub fn history(&mut self, dt: f64) -> Option<ViscoHistory<'_>> {
        if self.states.is_empty() {
            return None;
        }
        Some(ViscoHistory { states: &self.states, dt, s_iso0: &mut self.eval_s_iso0, strain: &mut self.eval_strain })
    }

    /// Advances every history by dt (s) to the last evaluation and adds the overstress's work.
    pub fn commit(&mut self, hexes: &HexForces, dt: f64) {
        let mut work = 0.0;
        let mut weights = StepWeights::new(dt);
        for (i, &e) in hexes.visco.iter().enumerate() {
            let ty = &hexes.types[hexes.kind[e as usize] as usize];
            let law = ty.law.as_ref().expect("a visco element's kind has a law");
            law.advance_with(&self.eval_s_iso0[i], &mut self.states[i], weights.of(law));
            let q = law.overstress(&self.states[i]);
            let de = self.eval_strain[i] - self.strain[i];
            work += ty.volume * 0.5 * (q + self.overstress[i]).component_mul(&de).sum();
            self.overstress[i] = q;
            self.strain[i] = self.eval_strain[i];
        }
        self.dissipated += work;
    }
}
