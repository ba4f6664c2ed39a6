//! The `accuracy` level of a scene: a measured point of the accuracy-cost front (docs/accuracy-cost.md's
//! section *Accuracy and cost*, `examples/accuracy_cost`).
//!
//! A level is a length scale of the discretisation relative to `balanced`: `draft` doubles it,
//! `converged` halves it. It scales the scene's resolution lengths: the DE radius r (with it the
//! lattice and the uniform FE grid of cubes 2r, or an `fe_mesh`'s default fine size 2r) and an
//! `fe_mesh`'s `fine_size` and `max_size` (its default largest size, 4 thicknesses at `balanced`,
//! too) and the graded size between them, h(d) ~ h0 + (growth - 1) d at a distance d from the
//! fine region (so growth - 1 scales too: 1.4, 1.2, 1.1 from the default 1.2); at `draft` an
//! `fe_mesh` meshes a glass ply without DE cells in one layer by default ([`Scene::fe_layers`]). It leaves alone what the study found does not buy accuracy for its
//! cost: the step fraction (the errors agree to 4 digits from 0.9 to 0.225 of the limit), gamma
//! (an optimum at 0.1/mm, not a resolution), more layers per ply (0.33-0.34% from 1 to 8) and
//! the multi-rate ratio; and the physics (zone, materials, loads).
//!
//! Why a factor of 2 per level: at the study's cantilever each halving of r costs 14-21 times
//! the wall time (8 times the cells, about twice the steps), so `draft` is 289 times cheaper
//! than `converged` there (93 times on the plate, 326 on the fracture beam); a finer ratio would
//! leave the levels within the errors' scatter (the DE layer's error of the cantilever moves by
//! 0.1% per halving of r).
//!
//! A scene's fields are its resolution at its own level (`balanced` unless it says otherwise):
//! a stand-alone run takes them as written. The FMU's `accuracy` parameter moves the scene to
//! another level ([`Scene::at_accuracy`]), and its explicit parameters (`de_radius`, ...) are
//! applied after that: explicit fields win.

use super::{FeMesh, Scene};
use serde::{Deserialize, Serialize};

/// How finely a scene is resolved; default `balanced`. In TOML: `accuracy = "draft"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Accuracy {
    /// Twice the `balanced` lengths: a look at the response in a few percent of its time.
    Draft,
    /// The presets' resolution (r = 0.5 mm, the paper's): the default.
    #[default]
    Balanced,
    /// Half the `balanced` lengths: the last digit the study can afford.
    Converged,
}

impl Accuracy {
    /// Every level, coarsest first.
    pub const ALL: [Accuracy; 3] = [Accuracy::Draft, Accuracy::Balanced, Accuracy::Converged];

    /// The level's resolution lengths over `balanced`'s: 2, 1, 1/2.
    pub fn length_factor(self) -> f64 {
        match self {
            Accuracy::Draft => 2.0,
            Accuracy::Balanced => 1.0,
            Accuracy::Converged => 0.5,
        }
    }

    /// The level's name as in TOML and the FMU's `accuracy` parameter.
    pub fn name(self) -> &'static str {
        match self {
            Accuracy::Draft => "draft",
            Accuracy::Balanced => "balanced",
            Accuracy::Converged => "converged",
        }
    }

    /// The level of that name.
    pub fn named(name: &str) -> Option<Accuracy> {
        Accuracy::ALL.into_iter().find(|a| a.name() == name)
    }
}

impl Scene {
    /// The DE radius of a scene file that gives none, at `balanced`, m: 0.5 mm, the paper's
    /// (section 4) and every preset's.
    pub const DEFAULT_DE_RADIUS: f64 = 0.5e-3;

    /// The scene resolved at `level`: its resolution lengths scaled by
    /// `level.length_factor() / self.accuracy.length_factor()` (so levels compose: draft of
    /// converged is draft of balanced), `accuracy` set to `level`.
    pub fn at_accuracy(&self, level: Accuracy) -> Scene {
        let mut s = self.clone();
        let f = level.length_factor() / self.accuracy.length_factor();
        s.accuracy = level;
        s.de_radius *= f;
        if let Some(fe) = s.fe_mesh.as_mut() {
            fe.fine_size = fe.fine_size.map(|v| v * f);
            fe.max_size = fe.max_size.map(|v| v * f);
            // the graded size h(d) ~ h0 + (growth - 1) d at a distance d from the fine region
            // scales by f: so does growth - 1 (up to the largest growth, 2), rounded to 1e-12 so
            // that levels compose exactly
            let g = (1.0 + (fe.growth - 1.0) * f).min(FeMesh::MAX_GROWTH);
            fe.growth = (g * 1e12).round() / 1e12;
        }
        s
    }

    /// The element layers of ply `i` of an `fe_mesh`: `fe.layers[i]`, or by default
    /// [`FeMesh::DEFAULT_GLASS_LAYERS`] per glass ply and [`FeMesh::DEFAULT_INTERLAYER_LAYERS`]
    /// per interlayer; at `draft` one per glass ply without DE cells too (a DE ply keeps its
    /// layers, which its lattice fills: [`Scene::lattice_radius`]). The study's plate errs by
    /// 0.334% with one layer against 0.371% with two, and one layer lengthens its step 1.4-fold:
    /// where the in-plane sizes are larger than the layers, the layers set the step.
    pub fn fe_layers(&self, fe: &FeMesh, i: usize) -> u32 {
        match fe.layers.get(i) {
            Some(&n) => n,
            None if !self.plies[i].glass => FeMesh::DEFAULT_INTERLAYER_LAYERS,
            None if self.accuracy == Accuracy::Draft && !self.de_ply_iter().any(|p| p == i) => 1,
            None => FeMesh::DEFAULT_GLASS_LAYERS,
        }
    }

    /// The scene's name in messages: with its level unless `balanced` (`cantilever at accuracy
    /// draft`), so a refusal says which level's resolution was refused.
    pub fn label(&self) -> String {
        match self.accuracy {
            Accuracy::Balanced => self.name.clone(),
            a => format!("{} at accuracy {}", self.name, a.name()),
        }
    }

    /// An `fe_mesh`'s largest in-plane element size, m: `max_size`, or
    /// [`FeMesh::DEFAULT_MAX_SIZE_PER_THICKNESS`] total thicknesses at `balanced` (scaled by the
    /// level's length factor).
    pub fn max_fe_size(&self, fe: &FeMesh) -> f64 {
        fe.max_size.unwrap_or(FeMesh::DEFAULT_MAX_SIZE_PER_THICKNESS * self.thickness() * self.accuracy.length_factor())
    }
}
