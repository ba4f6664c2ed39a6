//! What a scene must satisfy to be discretised and run: each scene struct checks its own fields
//! (`validate`), [`Scene::validate`] checks the scene as a whole (sizes against the cell size 2r,
//! the DE zone against the plies, the probes inside the body) and calls them. Every refusal is a
//! [`SceneError::Invalid`] naming the field (its path in the scene file), its value, its unit and
//! what is allowed; the physical ranges are those of [`super::ranges`].

use super::ranges::*;
use super::{
    Bead, DeZone, EdgeSupport, FeMesh, FieldOutput, ForcePatch, FractureSettings, HicSettings, Impactor, ImpactorShape,
    Material, MultiRate, Ply, Scene, SceneError, Support, SurfaceStrength, ZoneBox,
};

type Res = Result<(), SceneError>;

/// The scene being checked, as the structs' checks see it: its label for the messages and the
/// sizes their fields are checked against.
pub(crate) struct Check<'a> {
    label: String,
    scene: &'a Scene,
    /// Cell size 2r, m.
    h: f64,
    /// Whether the FE mesh is sized on its own (an `fe_mesh`): lengths need not be multiples of
    /// 2r.
    graded: bool,
}

impl Check<'_> {
    /// Checks that `value` lies in its physical range [lo, hi] (lo excluded if `open`).
    fn within(&self, field: &str, value: f64, unit: &'static str, lo: f64, hi: f64, open: bool) -> Res {
        let above = if open { value > lo } else { value >= lo };
        if above && value <= hi {
            Ok(())
        } else {
            let left = if open { "(" } else { "[" };
            Err(self.invalid(field, value, unit, format!("in its physical range {left}{lo:e}, {hi:e}] {unit}")))
        }
    }

    fn invalid(&self, field: &str, value: f64, unit: &'static str, allowed: impl Into<String>) -> SceneError {
        self.invalid_text(field, format!("{value:e}"), unit, allowed)
    }

    fn invalid_text(
        &self,
        field: &str,
        value: impl Into<String>,
        unit: &'static str,
        allowed: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            scene: self.label.clone(),
            field: field.to_string(),
            value: value.into(),
            unit,
            allowed: allowed.into(),
        }
    }

    /// Whether a length is a positive whole number of cells.
    fn divides(&self, len: f64) -> bool {
        let n = len / self.h;
        n.round() >= 1.0 && (n - n.round()).abs() < 1e-6
    }

    fn material(&self, field: &str, m: &Material) -> Res {
        self.within(&format!("{field}.density"), m.density, "kg/m^3", DENSITY.0, DENSITY.1, false)?;
        let (lo, hi) = YOUNGS_MODULUS;
        self.within(&format!("{field}.youngs_modulus"), m.youngs_modulus, "Pa", lo, hi, false)?;
        if !(m.poissons_ratio > -1.0 && m.poissons_ratio < 0.5) {
            return Err(self.invalid(&format!("{field}.poissons_ratio"), m.poissons_ratio, "-", "in (-1, 0.5)"));
        }
        Ok(())
    }
}

fn finite_pos(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

impl Ply {
    /// Thickness (a whole number of cells where the lattice or the uniform grid fills it),
    /// material, and a visco-hyperelastic law only on an interlayer.
    fn validate(&self, c: &Check, i: usize, de_ply: bool) -> Res {
        if !finite_pos(self.thickness) || ((!c.graded || de_ply) && !c.divides(self.thickness)) {
            let h = c.h;
            let what = if c.graded {
                format!(
                    "a positive multiple of the DE cell size 2r = {h:e} m (a DE ply's lattice fills its thickness; the lowest DE ply sets r)"
                )
            } else {
                format!("a positive multiple of the cell size 2r = {h:e} m")
            };
            return Err(c.invalid(&format!("plies[{i}].thickness"), self.thickness, "m", what));
        }
        c.material(&format!("plies[{i}].material"), &self.material)?;
        if let Some(v) = &self.visco_hyperelastic {
            let field = format!("plies[{i}].visco_hyperelastic");
            if self.glass {
                return Err(c.invalid_text(&field, "set", "-", "only on an interlayer (glass = false)"));
            }
            v.law().map_err(|e| c.invalid(&format!("{field}.{}", e.name), e.value, e.unit, e.reason))?;
        }
        Ok(())
    }
}

impl FeMesh {
    /// One layer count per ply (or none), each in [1, FE_LAYERS]; sizes and growth in range.
    fn validate(&self, c: &Check) -> Res {
        let plies = c.scene.plies.len();
        if !self.layers.is_empty() && self.layers.len() != plies {
            return Err(c.invalid_text(
                "fe_mesh.layers",
                format!("{:?}", self.layers),
                "-",
                format!("one count per ply ({plies} plies), or empty for the defaults"),
            ));
        }
        for (i, &n) in self.layers.iter().enumerate() {
            if !(1..=FE_LAYERS).contains(&n) {
                return Err(c.invalid_text(
                    &format!("fe_mesh.layers[{i}]"),
                    n.to_string(),
                    "-",
                    format!("an element count in [1, {FE_LAYERS}]"),
                ));
            }
        }
        if let Some(v) = self.fine_size {
            c.within("fe_mesh.fine_size", v, "m", DE_RADIUS.0, LENGTH, false)?;
        }
        if let Some(v) = self.fine_margin {
            c.within("fe_mesh.fine_margin", v, "m", 0.0, LENGTH, false)?;
        }
        c.within("fe_mesh.growth", self.growth, "-", 1.0, FeMesh::MAX_GROWTH, false)?;
        let fine = self.fine_size.unwrap_or(c.h);
        if let Some(v) = self.max_size {
            if !(v.is_finite() && v >= fine && v <= LENGTH) {
                return Err(c.invalid("fe_mesh.max_size", v, "m", format!("in [fine size {fine:e}, {LENGTH:e}] m")));
            }
        }
        Ok(())
    }
}

impl Bead {
    /// Positive stiffnesses, and a strip narrower than half the plate's length and width, so the
    /// strips of two opposite edges never overlap.
    fn validate(&self, c: &Check) -> Res {
        for (field, v) in
            [("bead.normal_stiffness", self.normal_stiffness), ("bead.tangential_stiffness", self.tangential_stiffness)]
        {
            c.within(field, v, "N/m per m", BEAD_STIFFNESS.0, BEAD_STIFFNESS.1, true)?;
        }
        let half = 0.5 * c.scene.length.min(c.scene.width);
        if !(self.width.is_finite() && self.width > 0.0 && self.width < half) {
            return Err(c.invalid(
                "bead.width",
                self.width,
                "m",
                format!("in (0, {half:e}) m: positive and below half the plate's shorter side"),
            ));
        }
        Ok(())
    }
}

impl MultiRate {
    /// A whole ratio in 1..=MAX_RATIO and a safety in (0, 1].
    fn validate(&self, c: &Check) -> Res {
        if !(1..=MultiRate::MAX_RATIO).contains(&self.max_ratio) {
            return Err(c.invalid_text(
                "multi_rate.max_ratio",
                self.max_ratio.to_string(),
                "-",
                format!("an integer in 1..={} (1: one step for the whole model)", MultiRate::MAX_RATIO),
            ));
        }
        c.within("multi_rate.safety", self.safety, "-", 0.0, 1.0, true)
    }
}

impl HicSettings {
    /// A channel class of a real filter, a sample rate at least ten times it, and a window of
    /// at least two samples up to HIC36's.
    fn validate(&self, c: &Check) -> Res {
        c.within("hic.channel_class", self.channel_class, "Hz", 10.0, 1e4, false)?;
        c.within("hic.sample_rate", self.sample_rate, "Hz", 10.0 * self.channel_class, 1e6, false)?;
        c.within("hic.window", self.window, "s", 0.0, HicSettings::MAX_WINDOW, true)?;
        if self.window * self.sample_rate < 2.0 {
            return Err(c.invalid("hic.window", self.window, "s", "at least two sample periods of hic.sample_rate"));
        }
        Ok(())
    }
}

impl FractureSettings {
    /// The cohesive law's constants in their physical ranges.
    fn validate(&self, c: &Check) -> Res {
        let (lo, hi) = TENSILE_STRENGTH;
        c.within("fracture.tensile_strength", self.tensile_strength, "Pa", lo, hi, false)?;
        let (lo, hi) = FRACTURE_ENERGY;
        c.within("fracture.fracture_energy", self.fracture_energy, "N/m", lo, hi, false)?;
        let (lo, hi) = SHEAR_FACTOR;
        c.within("fracture.shear_factor", self.shear_factor, "-", lo, hi, false)?;
        c.within("fracture.check_every", self.check_every as f64, "steps", 1.0, 1000.0, false)?;
        if self.seed > i64::MAX as u64 {
            return Err(c.invalid_text(
                "fracture.seed",
                self.seed.to_string(),
                "-",
                format!("a whole number in [0, {}] (what a TOML integer holds)", i64::MAX),
            ));
        }
        let front = &self.crack_front;
        c.within("fracture.crack_front.stress_factor", front.stress_factor, "-", 0.01, 100.0, false)?;
        // up to the glass's Rayleigh wave speed, about 3,400 m/s: a crack runs no faster
        c.within("fracture.crack_front.speed", front.speed, "m/s", 1.0, 3400.0, false)?;
        // the adhesions measured on glass span about 0.5-30 MPa and 10-5,000 N/m (peel, shear and
        // through-cracked tensile tests of PVB, EVA and ionomers); a decade either side
        let d = &self.delamination;
        c.within("fracture.delamination.strength", d.strength, "Pa", 0.05e6, 300e6, false)?;
        c.within("fracture.delamination.fracture_energy", d.fracture_energy, "N/m", 1.0, 5e4, false)?;
        c.within("fracture.delamination.shear_factor", d.shear_factor, "-", 0.05, 20.0, false)?;
        match &self.surface_strength {
            Some(s) => s.validate(c),
            None => Ok(()),
        }
    }
}

impl SurfaceStrength {
    /// Each side's Weibull law and the subcritical growth's constants in their physical ranges.
    fn validate(&self, c: &Check) -> Res {
        let f = "fracture.surface_strength";
        for (side, law) in [("air", &self.air), ("tin", &self.tin)] {
            let (lo, hi) = TENSILE_STRENGTH;
            c.within(&format!("{f}.{side}.scale"), law.scale, "Pa", lo, hi, false)?;
            let (lo, hi) = WEIBULL_MODULUS;
            c.within(&format!("{f}.{side}.modulus"), law.modulus, "-", lo, hi, true)?;
            c.within(&format!("{f}.{side}.threshold"), law.threshold, "Pa", 0.0, TENSILE_STRENGTH.1, false)?;
            let (lo, hi) = REFERENCE_AREA;
            c.within(&format!("{f}.{side}.reference_area"), law.reference_area, "m^2", lo, hi, true)?;
        }
        let Some(g) = &self.crack_growth else { return Ok(()) };
        let f = format!("{f}.crack_growth");
        let (lo, hi) = GROWTH_EXPONENT;
        c.within(&format!("{f}.exponent"), g.exponent, "-", lo, hi, true)?;
        let (lo, hi) = GROWTH_VELOCITY;
        c.within(&format!("{f}.velocity"), g.velocity, "m/s", lo, hi, true)?;
        let (lo, hi) = TOUGHNESS;
        c.within(&format!("{f}.toughness"), g.toughness, "Pa m^0.5", lo, hi, false)?;
        if !(g.threshold >= 0.0 && g.threshold < g.toughness) {
            return Err(c.invalid(
                &format!("{f}.threshold"),
                g.threshold,
                "Pa m^0.5",
                format!("in [0, toughness = {:e}) Pa m^0.5", g.toughness),
            ));
        }
        let (lo, hi) = GEOMETRY_FACTOR;
        c.within(&format!("{f}.geometry_factor"), g.geometry_factor, "-", lo, hi, true)?;
        let (lo, hi) = STRESS_RATE;
        c.within("fracture.surface_strength.test_stress_rate", self.test_stress_rate, "Pa/s", lo, hi, true)
    }
}

impl Impactor {
    /// A skin's thickness in [0, R) on a sphere (none on a block) and its modulus in range,
    /// whether or not there is a skin (a NaN or negative constant is an error, not a default).
    fn validate_skin(&self, c: &Check) -> Res {
        let t = self.skin_thickness;
        let hi = YOUNGS_MODULUS.1;
        if !(self.skin_shear_modulus.is_finite() && self.skin_shear_modulus > 0.0 && self.skin_shear_modulus <= hi) {
            return Err(c.invalid(
                "impactor.skin_shear_modulus",
                self.skin_shear_modulus,
                "Pa",
                format!("in (0, {hi:e}] Pa (the skin's neo-Hookean shear modulus; E = 3 mu)"),
            ));
        }
        match self.shape {
            ImpactorShape::Sphere { radius } => {
                if !(t.is_finite() && t >= 0.0 && t < radius) {
                    return Err(c.invalid(
                        "impactor.skin_thickness",
                        t,
                        "m",
                        format!("in [0, {radius:e}) m: 0 (a rigid sphere) or a layer thinner than the sphere's radius R = {radius:e} m (its core has radius R - skin_thickness > 0)"),
                    ));
                }
            }
            ImpactorShape::Block { .. } => {
                if t != 0.0 {
                    return Err(c.invalid("impactor.skin_thickness", t, "m", "0 for a block (a skin is a sphere's)"));
                }
            }
        }
        Ok(())
    }

    /// Mass, velocities, gap and size in range; a block moves in y only; the footprint inside
    /// the body; the skin ([`Impactor::validate_skin`]).
    fn validate(&self, c: &Check) -> Res {
        let (length, width) = (c.scene.length, c.scene.width);
        c.within("impactor.mass", self.mass, "kg", IMPACTOR_MASS.0, IMPACTOR_MASS.1, false)?;
        let v = SPEED;
        c.within("impactor.initial_velocity", self.initial_velocity, "m/s", -v, v, false)?;
        for (d, &vt) in self.initial_tangential_velocity.iter().enumerate() {
            let field = format!("impactor.initial_tangential_velocity[{d}]");
            c.within(&field, vt, "m/s", -v, v, false)?;
            if vt != 0.0 && matches!(self.shape, ImpactorShape::Block { .. }) {
                return Err(c.invalid(
                    &field,
                    vt,
                    "m/s",
                    "0 for a block (it moves in y only; a sphere moves in x, y and z)",
                ));
            }
        }
        if let Some(z) = self.center_z {
            if !(z.is_finite() && (0.0..=width).contains(&z)) {
                return Err(c.invalid("impactor.center_z", z, "m", format!("in [0, width = {width:e}] m")));
            }
        }
        if !(self.gap.is_finite() && self.gap >= 0.0) {
            return Err(c.invalid(
                "impactor.gap",
                self.gap,
                "m",
                "finite and >= 0 (an impactor starts on or above the glass; in motion mode a position input may push it in)",
            ));
        }
        c.within("impactor.gap", self.gap, "m", 0.0, LENGTH, false)?;
        match self.shape {
            ImpactorShape::Block { size } => {
                for (d, axis) in ["x", "y", "z"].iter().enumerate() {
                    if !(finite_pos(size[d]) && size[d] <= LENGTH) {
                        return Err(c.invalid(
                            &format!("impactor.shape.block.size[{d}]"),
                            size[d],
                            "m",
                            format!("in (0, {LENGTH:e}] m (the block's {axis} size)"),
                        ));
                    }
                }
                let zc = self.z(width);
                if zc - 0.5 * size[2] < -1e-12 || zc + 0.5 * size[2] > width * (1.0 + 1e-12) {
                    return Err(c.invalid(
                        "impactor.shape.block.size[2]",
                        size[2],
                        "m",
                        format!("a footprint inside the beam width {width:e} m around z = {zc:e} m"),
                    ));
                }
            }
            ImpactorShape::Sphere { radius } => {
                c.within("impactor.shape.sphere.radius", radius, "m", 0.0, LENGTH, true)?;
            }
        }
        self.validate_skin(c)?;
        let half = self.half_footprint().0;
        if !(self.center_x - half >= -1e-12 && self.center_x + half <= length + 1e-12) {
            return Err(c.invalid(
                "impactor.center_x",
                self.center_x,
                "m",
                format!("footprint inside the beam length [0, {length:e}] m"),
            ));
        }
        Ok(())
    }
}

impl FieldOutput {
    /// An interval in range and a directory.
    fn validate(&self, c: &Check) -> Res {
        c.within("field_output.interval", self.interval, "s", FIELD_OUTPUT_INTERVAL, DURATION, false)?;
        if self.directory.is_empty() {
            return Err(c.invalid_text("field_output.directory", "\"\"", "-", "a directory path"));
        }
        Ok(())
    }
}

impl ForcePatch {
    /// The load inside the body, its size, rise time and peak in range.
    fn validate(&self, c: &Check) -> Res {
        let (length, width) = (c.scene.length, c.scene.width);
        if !(self.x >= 0.0 && self.x <= length) {
            return Err(c.invalid("force_patch.x", self.x, "m", format!("in [0, {length:e}] m")));
        }
        if let Some(z) = self.z {
            if !(z.is_finite() && (0.0..=width).contains(&z)) {
                return Err(c.invalid("force_patch.z", z, "m", format!("in [0, width = {width:e}] m")));
            }
        }
        if let Some(size) = self.size {
            for (d, v) in size.iter().enumerate() {
                c.within(&format!("force_patch.size[{d}]"), *v, "m", 0.0, LENGTH, true)?;
            }
        }
        c.within("force_patch.rise_time", self.rise_time, "s", RISE_TIME, DURATION, false)?;
        c.within("force_patch.peak", self.peak, "N", -FORCE, FORCE, false)
    }
}

impl Support {
    /// A footprint of at least one cell inside the body, on lattice lines without an `fe_mesh`,
    /// and a positive height (a whole number of cells without an `fe_mesh`).
    fn validate(&self, c: &Check, i: usize) -> Res {
        let (h, length) = (c.h, c.scene.length);
        for (e, x) in self.x.iter().enumerate() {
            if !(x.is_finite() && *x >= -1e-12 && *x <= length + 1e-12) || !(c.graded || *x < 1e-12 || c.divides(*x)) {
                return Err(c.invalid(
                    &format!("supports[{i}].x[{e}]"),
                    *x,
                    "m",
                    format!("a multiple of the cell size 2r = {h:e} m in [0, length = {length:e}] m"),
                ));
            }
        }
        if self.x[1] - self.x[0] < h * (1.0 - 1e-9) {
            return Err(c.invalid(
                &format!("supports[{i}].x[1]"),
                self.x[1],
                "m",
                format!("at least one cell (2r = {h:e} m) beyond x[0] = {:e} m", self.x[0]),
            ));
        }
        if !finite_pos(self.height) || !(c.graded || c.divides(self.height)) {
            return Err(c.invalid(&format!("supports[{i}].height"), self.height, "m", "a positive multiple of 2r"));
        }
        Ok(())
    }
}

impl Scene {
    /// Checks what the discretisation and the solver rely on: each struct's own fields, then
    /// what ties them together.
    pub fn validate(&self) -> Res {
        let c = Check { label: self.label(), scene: self, h: self.cell_size(), graded: self.fe_mesh.is_some() };
        c.within("de_radius", self.de_radius, "m", DE_RADIUS.0, DE_RADIUS.1, false)?;
        for (name, v) in [("length", self.length), ("width", self.width)] {
            c.within(name, v, "m", 0.0, LENGTH, true)?;
            if !c.graded && !c.divides(v) {
                return Err(c.invalid(name, v, "m", format!("a positive multiple of the cell size 2r = {:e} m", c.h)));
            }
        }
        for (i, p) in self.plies.iter().enumerate() {
            c.within(&format!("plies[{i}].thickness"), p.thickness, "m", 0.0, THICKNESS, true)?;
        }
        for (i, s) in self.supports.iter().enumerate() {
            c.within(&format!("supports[{i}].height"), s.height, "m", 0.0, LENGTH, true)?;
        }
        if let Some(fe) = &self.fe_mesh {
            fe.validate(&c)?;
        }
        if self.edges.edges().iter().any(|e| e.3 == EdgeSupport::Bead) {
            self.bead.validate(&c)?;
        }
        self.multi_rate.validate(&c)?;
        self.hic.validate(&c)?;
        if self.plies.is_empty() {
            return Err(c.invalid_text("plies", "[]", "-", "at least one ply"));
        }
        let de_plies = self.de_plies();
        for (i, p) in self.plies.iter().enumerate() {
            p.validate(&c, i, de_plies.contains(&i))?;
        }
        c.material("support_material", &self.support_material)?;
        c.within("penalty_scale", self.penalty_scale, "1/mm", PENALTY_SCALE.0, PENALTY_SCALE.1, false)?;
        c.within("time_step_safety", self.time_step_safety, "-", TIME_STEP_SAFETY.0, 1.0, false)?;
        let (lo, hi) = CONTACT_STIFFNESS_SCALE;
        c.within("contact_stiffness_scale", self.contact_stiffness_scale, "-", lo, hi, false)?;
        c.within("mass_damping", self.mass_damping, "1/s", 0.0, MASS_DAMPING, false)?;
        self.fracture.validate(&c)?;
        c.within("duration", self.duration, "s", 0.0, DURATION, true)?;
        if let Some(imp) = &self.impactor {
            imp.validate(&c)?;
        }
        if c.graded {
            self.validate_graded_zone(&c)?;
        }
        self.validate_zone(&c)?;
        let ext = [self.length, self.thickness(), self.width];
        for (name, p) in [("probe", self.probe), ("stress_probe", self.stress_probe)] {
            if (0..3).any(|d| !(p[d] >= -1e-12 && p[d] <= ext[d] + 1e-12)) {
                return Err(c.invalid_text(
                    name,
                    format!("{p:?}"),
                    "m",
                    format!("a point of the beam [0, {:e}] x [0, {:e}] x [0, {:e}] m", ext[0], ext[1], ext[2]),
                ));
            }
        }
        if let Some(f) = &self.field_output {
            f.validate(&c)?;
        }
        if let Some(p) = &self.force_patch {
            p.validate(&c)?;
        }
        for (i, s) in self.supports.iter().enumerate() {
            s.validate(&c, i)?;
        }
        Ok(())
    }

    /// The DE zone: its boxes inside the body and holding glass, `auto` with a load to place it
    /// around, and no DE cell in a ply whose Poisson's ratio the lattice cannot carry.
    fn validate_zone(&self, c: &Check) -> Res {
        match &self.de_zone {
            DeZone::Box { min, max } => self.validate_zone_box(c, "de_zone.box", &ZoneBox { min: *min, max: *max })?,
            DeZone::Boxes(boxes) => {
                if boxes.is_empty() {
                    return Err(c.invalid_text("de_zone.boxes", "[]", "m", "at least one box (or de_zone = \"none\")"));
                }
                for (i, b) in boxes.iter().enumerate() {
                    self.validate_zone_box(c, &format!("de_zone.boxes[{i}]"), b)?;
                }
            }
            DeZone::Auto => {
                if self.clamp_left_end {
                    return Err(c.invalid_text(
                        "de_zone",
                        "auto",
                        "-",
                        "a scene without clamp_left_end (auto places the zone under the load; a clamped beam's peak tension is at the clamp: give a box there)",
                    ));
                }
                let b = self.auto_zone().ok_or_else(|| {
                    c.invalid_text("de_zone", "auto", "-", "an impactor or a force patch to place the auto zone around")
                })?;
                self.validate_zone_box(c, "de_zone (auto)", &b)?;
            }
            DeZone::None | DeZone::Whole => {}
        }
        let boxes = self.de_boxes();
        for (i, p) in self.plies.iter().enumerate() {
            let de = p.glass && boxes.iter().any(|b| self.cells_in_box(b, Some(i)) > 0);
            if de && p.material.poissons_ratio >= 0.25 {
                return Err(c.invalid(
                    &format!("plies[{i}].material.poissons_ratio"),
                    p.material.poissons_ratio,
                    "-",
                    "< 0.25 for a ply with DE cells (the 27-sphere shear spring of Eq. (2) is proportional to 1 - 4 nu)",
                ));
            }
        }
        Ok(())
    }

    /// A DE zone box: ordered, inside the beam and holding at least one glass cell.
    fn validate_zone_box(&self, c: &Check, field: &str, b: &ZoneBox) -> Res {
        let ext = [self.length, self.thickness(), self.width];
        let tol = 1e-9 * c.h;
        let text = format!("{{ min = {:?}, max = {:?} }}", b.min, b.max);
        for d in 0..3 {
            let ok = b.min[d].is_finite() && b.max[d].is_finite() && b.min[d] < b.max[d];
            if !ok || b.min[d] < -tol || b.max[d] > ext[d] + tol {
                return Err(c.invalid_text(
                    field,
                    text,
                    "m",
                    format!(
                        "min < max inside the glass [0, {:e}] x [0, {:e}] x [0, {:e}] m (x, y, z)",
                        ext[0], ext[1], ext[2]
                    ),
                ));
            }
        }
        if self.cells_in_box(b, None) == 0 {
            return Err(c.invalid_text(
                field,
                text,
                "m",
                format!("a box holding the centre of at least one glass cell (cell size 2r = {:e} m)", c.h),
            ));
        }
        Ok(())
    }

    /// The DE zone of an `fe_mesh` scene: one box whose y-range covers each glass ply whole or
    /// not at all (a DE ply's lattice fills its thickness).
    fn validate_graded_zone(&self, c: &Check) -> Res {
        if let DeZone::Boxes(b) = &self.de_zone {
            if b.len() > 1 {
                return Err(c.invalid_text(
                    "de_zone.boxes",
                    format!("{} boxes", b.len()),
                    "m",
                    "one box in a scene with an fe_mesh",
                ));
            }
        }
        let Some((lo, hi)) = self.zone_y_range() else { return Ok(()) };
        let tol = 1e-9 * self.thickness();
        let mut y0 = 0.0;
        for (i, p) in self.plies.iter().enumerate() {
            let y1 = y0 + p.thickness;
            let cuts = |y: f64| y > y0 + tol && y < y1 - tol;
            if p.glass && (cuts(lo) || cuts(hi)) {
                return Err(c.invalid_text(
                    "de_zone",
                    format!("y-range [{lo:e}, {hi:e}]"),
                    "m",
                    format!(
                        "a y-range covering glass ply {i} ([{y0:e}, {y1:e}] m) whole or not at all in a scene with an fe_mesh"
                    ),
                ));
            }
            y0 = y1;
        }
        Ok(())
    }
}
