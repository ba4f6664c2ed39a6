//! The variable table: the one declaration of each FMU variable. A row holds the variable's
//! name, value reference, causality, unit, start value, range, description, and how it reads
//! and writes the instance ([`Access`]); `modelDescription.xml` is generated from the table
//! ([`model_description_xml`], a test checks the committed file against it) and `fmi2Get*` /
//! `fmi2Set*` go through it ([`get_real`], [`set_real`], ...). Adding a variable is adding a row.
//! Names are the contract of `ARCHITECTURE.md`.

use super::instance::{accuracy_named, coupling_name, coupling_named, de_zone_named, state, Instance};
use crate::scene::{MultiRate, Scene};
use crate::solver::Inputs;
use std::borrow::Borrow;
use std::fmt::Write;

type Res<T = ()> = Result<T, String>;

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// The values a Real or Integer variable may be set to (checked before anything is set; the
/// bounds appear as `min` / `max` in modelDescription.xml where FMI can say them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Any finite value.
    Any,
    /// [lo, hi], with what the values mean (Integers).
    Within(f64, f64, &'static str),
    /// Above 0.
    Positive,
    /// In (0, hi].
    PositiveAtMost(f64),
    /// 0 or more, with what 0 means.
    ZeroOrMore(&'static str),
}

/// What checks and then applies a new value of a variable (all values of a call are checked
/// before any is applied: a call is all or nothing).
pub struct Setter<T: ?Sized + 'static> {
    /// Refuses a value beyond what [`Range`] says (a scene that does not resolve, an unknown
    /// name), without changing the instance.
    pub check: fn(&Instance, &T) -> Res,
    /// Sets the value.
    pub apply: fn(&mut Instance, &T) -> Res,
}

impl<T: ?Sized> Setter<T> {
    /// A setter whose values need no check beyond the variable's [`Range`].
    pub const fn unchecked(apply: fn(&mut Instance, &T) -> Res) -> Setter<T> {
        Setter { check: |_, _| Ok(()), apply }
    }
}

/// How a variable reads and writes the instance: its FMI type and, for parameters and inputs,
/// its setter.
pub enum Access {
    Real { get: fn(&mut Instance) -> Res<f64>, set: Option<Setter<f64>> },
    Integer { get: fn(&mut Instance) -> Res<i32>, set: Option<Setter<i32>> },
    Boolean { get: fn(&mut Instance) -> Res<bool>, set: Option<Setter<bool>> },
    String { get: fn(&mut Instance) -> Res<String>, set: Option<Setter<str>> },
}

/// One scalar variable.
pub struct Variable {
    pub name: &'static str,
    /// Value reference (per type, as FMI 2.0 allows).
    pub vr: u32,
    pub causality: Causality,
    /// Unit (declared in UnitDefinitions), if any.
    pub unit: Option<&'static str>,
    /// Start value (parameters and inputs).
    pub start: Option<&'static str>,
    pub range: Range,
    pub description: &'static str,
    pub access: Access,
}

impl Variable {
    /// Its FMI base type.
    pub fn ty(&self) -> VarType {
        match self.access {
            Access::Real { .. } => VarType::Real,
            Access::Integer { .. } => VarType::Integer,
            Access::Boolean { .. } => VarType::Boolean,
            Access::String { .. } => VarType::String,
        }
    }
}

/// All variables, in the order of ModelVariables. Parameters read back as the built model's
/// scene has them (the model is built on the first read that needs it); a String parameter left
/// unset reads the scene's value.
pub static VARIABLES: &[Variable] = &[
    Variable {
        name: "scene",
        vr: 0,
        causality: Causality::Parameter,
        unit: None,
        start: Some("three_point_bending"),
        range: Range::Any,
        description: "Scene preset (three_point_bending, three_point_bending_fracture, laminated_beam, cantilever, windshield_headform, headform_certification, headform_certification_child) or a scene file (.toml), absolute or relative to resources/ (which holds the presets as files)",
        access: Access::String { get: |i| Ok(i.run.params.scene.clone()), set: Some(Setter { check: |i, v| Scene::resolve(v, i.resources.as_deref()).map(|_| ()).map_err(|e| format!("scene = '{v}': {e}")), apply: |i, v| { i.run.params.scene = v.to_string(); Ok(()) } }) },
    },
    Variable {
        name: "input_mode",
        vr: 0,
        causality: Causality::Parameter,
        unit: None,
        start: Some("0"),
        range: Range::Within(0.0, 3.0, "0: the scene's, 1: force, 2: motion, 3: free"),
        description: "0: the scene's input_mode (3 for the default scene, 1 for the cantilever); 1 force: impactor_force acts over the load patch; 2 motion: the rigid impactor follows impactor_position and impactor_velocity; 3 free: the impactor is integrated from impactor_mass and impactor_initial_velocity, impactor_force acting on it too",
        access: Access::Integer { get: |i| { i.built()?; Ok(i.run.params.input_mode.unwrap_or(0)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.input_mode = (v != 0).then_some(v); Ok(()) })) },
    },
    Variable {
        name: "impactor_force",
        vr: 0,
        causality: Causality::Input,
        unit: Some("N"),
        start: Some("0"),
        range: Range::Within(Inputs::FORCE_RANGE.0, Inputs::FORCE_RANGE.1, ""),
        description: "y-force: on the load patch (force mode) or on the impactor (free mode); negative pushes down",
        access: Access::Real { get: |i| Ok(i.run.inputs.force), set: Some(Setter::unchecked(|i, &v| { i.run.inputs.force = v; Ok(()) })) },
    },
    Variable {
        name: "impactor_position",
        vr: 1,
        causality: Causality::Input,
        unit: Some("m"),
        start: Some("0"),
        range: Range::Within(Inputs::POSITION_RANGE.0, Inputs::POSITION_RANGE.1, ""),
        description: "y-displacement of the impactor from its start position (motion mode)",
        access: Access::Real { get: |i| Ok(i.run.inputs.position), set: Some(Setter::unchecked(|i, &v| { i.run.inputs.position = v; Ok(()) })) },
    },
    Variable {
        name: "impactor_velocity",
        vr: 2,
        causality: Causality::Input,
        unit: Some("m/s"),
        start: Some("0"),
        range: Range::Within(Inputs::VELOCITY_RANGE.0, Inputs::VELOCITY_RANGE.1, ""),
        description: "y-velocity of the impactor (motion mode)",
        access: Access::Real { get: |i| Ok(i.run.inputs.velocity), set: Some(Setter::unchecked(|i, &v| { i.run.inputs.velocity = v; Ok(()) })) },
    },
    Variable {
        name: "contact_force",
        vr: 3,
        causality: Causality::Output,
        unit: Some("N"),
        start: None,
        range: Range::Any,
        description: "y-force the glass exerts on the impactor (positive pushes it up)",
        access: Access::Real { get: |i| Ok(i.outputs()?.contact_force), set: None },
    },
    Variable {
        name: "deflection",
        vr: 4,
        causality: Causality::Output,
        unit: Some("m"),
        start: None,
        range: Range::Any,
        description: "y-displacement of the scene's probe point (negative = downward)",
        access: Access::Real { get: |i| Ok(i.outputs()?.deflection), set: None },
    },
    Variable {
        name: "crack",
        vr: 0,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "true once any glass bond has left the intact (connective) state or an FE glass face has cracked",
        access: Access::Boolean { get: |i| Ok(i.outputs()?.crack), set: None },
    },
    Variable {
        name: "impact_over",
        vr: 2,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "true once the impactor moves away from the glass and has touched nothing for 1 ms (the whole pulse is in the HIC from then on: a scene with end_at_separation ends its stand-alone run there)",
        access: Access::Boolean { get: |i| Ok(i.outputs()?.impact_over), set: None },
    },
    Variable {
        name: "crack_time",
        vr: 5,
        causality: Causality::Output,
        unit: Some("s"),
        start: None,
        range: Range::Any,
        description: "time at which crack first became true, in FMI time (startTime must be >= 0); -1 before that",
        access: Access::Real { get: |i| Ok(i.outputs()?.crack_time), set: None },
    },
    Variable {
        name: "cracked_plies",
        vr: 1,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "number of glass plies with at least one fully broken bond or cracked FE face",
        access: Access::Integer { get: |i| Ok(i.outputs()?.cracked_plies), set: None },
    },
    Variable {
        name: "broken_bonds",
        vr: 2,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "number of fully broken DE bonds",
        access: Access::Integer { get: |i| Ok(i.outputs()?.broken_bonds), set: None },
    },
    Variable {
        name: "crack_radius",
        vr: 35,
        causality: Causality::Output,
        unit: Some("m"),
        start: None,
        range: Range::Any,
        description: "largest in-plane distance from the impact point to a broken DE bond or a cracked FE glass face (0 before any)",
        access: Access::Real { get: |i| Ok(i.outputs()?.crack_radius), set: None },
    },
    Variable {
        name: "cracked_area",
        vr: 36,
        causality: Causality::Output,
        unit: Some("m2"),
        start: None,
        range: Range::Any,
        description: "crack surface: the cracked FE glass faces' area and the broken DE bonds' (their equivalent areas over 2.2, a fully broken lattice plane counting its area)",
        access: Access::Real { get: |i| Ok(i.outputs()?.cracked_area), set: None },
    },
    Variable {
        name: "de_radius",
        vr: 6,
        causality: Causality::Parameter,
        unit: Some("m"),
        start: Some("0.0005"),
        range: Range::Positive,
        description: "DE sphere radius r (cell and FE size 2r); overrides the scene's",
        access: Access::Real { get: |i| Ok(i.built()?.scene.de_radius), set: Some(Setter::unchecked(|i, &v| { i.run.params.de_radius = Some(v); Ok(()) })) },
    },
    Variable {
        name: "penalty_scale",
        vr: 7,
        causality: Causality::Parameter,
        unit: Some("1/mm"),
        start: Some("0.1"),
        range: Range::Positive,
        description: "gamma of Eq. (17) per mm: alpha = gamma K / 1 mm; overrides the scene's (presets: 0.1, converged and nearly step-neutral; the paper's 0.015 and 0.013 reproduce its runs)",
        access: Access::Real { get: |i| Ok(i.built()?.scene.penalty_scale), set: Some(Setter::unchecked(|i, &v| { i.run.params.penalty_scale = Some(v); Ok(()) })) },
    },
    Variable {
        name: "coupling",
        vr: 1,
        causality: Causality::Parameter,
        unit: None,
        start: Some("four_point"),
        range: Range::Any,
        description: "DE/FE coupling: four_point or surface_center; when not set, the scene's (four_point for every preset)",
        access: Access::String { get: |i| match &i.run.params.coupling { Some(c) => Ok(c.clone()), None => Ok(coupling_name(i.built()?.scene.coupling).to_string()) }, set: Some(Setter { check: |_, v| coupling_named(v).map(|_| ()), apply: |i, v| { i.run.params.coupling = Some(v.to_string()); Ok(()) } }) },
    },
    Variable {
        name: "fracture",
        vr: 1,
        causality: Causality::Parameter,
        unit: None,
        start: Some("false"),
        range: Range::Any,
        description: "cohesive fracture of the DE bonds (Eq. 3-7, with contact of fragments) or elastic bonds only; when not set, the scene's own setting applies (the start value is the default scene's)",
        access: Access::Boolean { get: |i| Ok(i.built()?.scene.fracture.enabled), set: Some(Setter::unchecked(|i, &v| { i.run.params.fracture = Some(v); Ok(()) })) },
    },
    Variable {
        name: "seed",
        vr: 8,
        causality: Causality::Parameter,
        unit: None,
        start: Some("-1"),
        range: Range::Within(-1.0, i32::MAX as f64, "-1: the scene's"),
        description: "seed of the glass's random strengths (a scene's fracture.surface_strength, windshield_headform's: a Weibull law per ply face drawn per DE bond and FE face, docs/glass-strength.md): the same seed gives the same run bit for bit on any thread count; -1: the scene's fracture.seed (0 for every preset)",
        access: Access::Integer { get: |i| { i.built()?; Ok(i.run.params.seed.map_or(-1, |s| s as i32)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.seed = (v >= 0).then_some(v as u32); Ok(()) })) },
    },
    Variable {
        name: "de_zone",
        vr: 2,
        causality: Causality::Parameter,
        unit: None,
        start: Some("scene"),
        range: Range::Any,
        description: "where glass is DE: scene (the scene's zone), none (FE only), whole (DE only) or auto (a box around the impact point, one thickness beyond the footprint)",
        access: Access::String { get: |i| Ok(i.run.params.de_zone.clone()), set: Some(Setter { check: |_, v| de_zone_named(v).map(|_| ()), apply: |i, v| { i.run.params.de_zone = v.to_string(); Ok(()) } }) },
    },
    Variable {
        name: "field_output_directory",
        vr: 3,
        causality: Causality::Parameter,
        unit: None,
        start: Some(""),
        range: Range::Any,
        description: "directory for VTK frames (DEs with Eq. 9 stress, bonds, FE mesh), written at communication points; empty: the scene's field output (none for the presets)",
        access: Access::String { get: |i| Ok(i.run.params.field_output_directory.clone()), set: Some(Setter::unchecked(|i, v| { i.run.params.field_output_directory = v.to_string(); Ok(()) })) },
    },
    Variable {
        name: "field_output_interval",
        vr: 20,
        causality: Causality::Parameter,
        unit: Some("s"),
        start: Some("0"),
        range: Range::ZeroOrMore("0: the default"),
        description: "simulated time between VTK frames; 0: the scene's (1e-5 s if the scene has no field output)",
        access: Access::Real { get: |i| { i.built()?; Ok(i.run.params.field_output_interval.unwrap_or(0.0)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.field_output_interval = (v > 0.0).then_some(v); Ok(()) })) },
    },
    Variable {
        name: "impactor_mass",
        vr: 8,
        causality: Causality::Parameter,
        unit: Some("kg"),
        start: Some("0.125"),
        range: Range::Positive,
        description: "rigid impactor mass; overrides the scene's",
        access: Access::Real { get: |i| Ok(i.built()?.scene.impactor.as_ref().map_or(0.0, |m| m.mass)), set: Some(Setter::unchecked(|i, &v| { i.run.params.impactor_mass = Some(v); Ok(()) })) },
    },
    Variable {
        name: "impactor_initial_velocity",
        vr: 9,
        causality: Causality::Parameter,
        unit: Some("m/s"),
        start: Some("-1"),
        range: Range::Any,
        description: "impactor y-velocity at t = 0 (negative = downward); overrides the scene's",
        access: Access::Real { get: |i| Ok(i.built()?.scene.impactor.as_ref().map_or(0.0, |m| m.initial_velocity)), set: Some(Setter::unchecked(|i, &v| { i.run.params.impactor_initial_velocity = Some(v); Ok(()) })) },
    },
    Variable {
        name: "time_step_safety",
        vr: 18,
        causality: Causality::Parameter,
        unit: None,
        start: Some("0.9"),
        range: Range::PositiveAtMost(1.0),
        description: "the internal step as a fraction of the stability limit 2 / omega_max measured at initialisation (Lanczos, capped by a Gershgorin bound), in (0, 1]; overrides the scene's (presets: 0.9, 0.5 with fracture)",
        access: Access::Real { get: |i| Ok(i.built()?.scene.time_step_safety), set: Some(Setter::unchecked(|i, &v| { i.run.params.time_step_safety = Some(v); Ok(()) })) },
    },
    Variable {
        name: "do_step_time_limit",
        vr: 21,
        causality: Causality::Parameter,
        unit: Some("s"),
        start: Some("0"),
        range: Range::ZeroOrMore("0: the default"),
        description: "wall-clock limit of one fmi2DoStep: reached, the step stops at the last internal step (fmi2Discard, fmi2LastSuccessfulTime); 0: no limit (progress is logged every 2 s in category logProgress)",
        access: Access::Real { get: |i| { i.built()?; Ok(i.run.params.do_step_time_limit.unwrap_or(0.0)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.do_step_time_limit = (v > 0.0).then_some(v); Ok(()) })) },
    },
    Variable {
        name: "max_internal_steps",
        vr: 3,
        causality: Causality::Parameter,
        unit: None,
        start: Some("0"),
        range: Range::ZeroOrMore("0: no limit"),
        description: "the most internal steps one fmi2DoStep may take: a longer communication step is refused before it starts (fmi2Error, nothing computed); 0: no limit",
        access: Access::Integer { get: |i| { i.built()?; Ok(i.run.params.max_internal_steps.unwrap_or(0)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.max_internal_steps = (v != 0).then_some(v); Ok(()) })) },
    },
    Variable {
        name: "multi_rate",
        vr: 5,
        causality: Causality::Parameter,
        unit: None,
        start: Some("0"),
        range: Range::Within(0.0, MultiRate::MAX_RATIO as f64, "0: the scene's, 1: one step for the whole model"),
        description: "0: the scene's multi_rate.max_ratio (presets: 1); 1: one step for the whole model; 2..16: the largest ratio of the FE far field's step (hexahedra with nothing but hexahedra on their nodes) to the fine step, taken as far as the hexahedra's own stability limit allows (the impulse method: symplectic, momentum exact)",
        access: Access::Integer { get: |i| { i.built()?; Ok(i.run.params.multi_rate.map_or(0, |r| r as i32)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.multi_rate = (v != 0).then_some(v as u32); Ok(()) })) },
    },
    Variable {
        name: "step_ratio",
        vr: 6,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "fine steps per step of the FE far field (1: one step for the whole model); stable_time_step is the fine step",
        access: Access::Integer { get: |i| Ok(i.built()?.step_ratio() as i32), set: None },
    },
    Variable {
        name: "internal_steps",
        vr: 7,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "internal (fine) steps taken since the start, the work behind the outputs: wall time per step x this is the run's cost (saturates at 2147483647)",
        access: Access::Integer { get: |i| Ok(i.built()?.state.steps.min(i32::MAX as u64) as i32), set: None },
    },
    Variable {
        name: "threads",
        vr: 4,
        causality: Causality::Parameter,
        unit: None,
        start: Some("0"),
        range: Range::Within(0.0, 256.0, "0: the cores available"),
        description: "worker threads of this instance, started at initialisation and joined by fmi2FreeInstance; 0: the cores available (or the environment's LAMINATED_GLASS_THREADS, 1-256); 1 for sweeps that run many instances side by side; results are bit-identical for every count (at most 256)",
        access: Access::Integer { get: |i| { i.built()?; Ok(i.run.params.threads) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.threads = v; match i.run.model.as_mut() { Some(m) => Instance::start_threads(m, v), None => Ok(()) } })) },
    },
    Variable {
        name: "memory_limit",
        vr: 22,
        causality: Causality::Parameter,
        unit: Some("byte"),
        start: Some("0"),
        range: Range::ZeroOrMore("0: the default"),
        description: "a scene whose model would need more memory is refused at initialisation with the estimate; 0: a quarter of the machine's physical memory",
        access: Access::Real { get: |i| { i.built()?; Ok(i.run.params.memory_limit.unwrap_or(0.0)) }, set: Some(Setter::unchecked(|i, &v| { i.run.params.memory_limit = (v > 0.0).then_some(v); Ok(()) })) },
    },
    Variable {
        name: "accuracy",
        vr: 4,
        causality: Causality::Parameter,
        unit: None,
        start: Some("balanced"),
        range: Range::Any,
        description: "draft, balanced or converged: a measured point of the accuracy-cost front (docs/accuracy-cost.md): the scene's resolution lengths (DE radius, FE sizes) at 2, 1 or 1/2 times balanced's (the presets' r = 0.5 mm), a scene file's fields taken as its own level's; the explicit parameters (de_radius, ...) are applied after the level and win; when not set, the scene's level (balanced for every preset)",
        access: Access::String { get: |i| match i.run.params.accuracy { Some(a) => Ok(a.name().to_string()), None => Ok(i.built()?.scene.accuracy.name().to_string()) }, set: Some(Setter { check: |_, v| accuracy_named(v).map(|_| ()), apply: |i, v| { i.run.params.accuracy = Some(accuracy_named(v)?); Ok(()) } }) },
    },
    Variable {
        name: "estimated_cost",
        vr: 23,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "wall seconds per simulated second on one core, estimated at initialisation from the element counts, the step and measured kernel costs (a scene above 1e5 is warned of, at fmi2OK)",
        access: Access::Real { get: |i| Ok(i.built()?.estimated_cost()), set: None },
    },
    Variable {
        name: "von_mises_stress",
        vr: 10,
        causality: Causality::Output,
        unit: Some("Pa"),
        start: None,
        range: Range::Any,
        description: "von Mises stress of the scene's stress-probe cell (Eq. 9 for a DE)",
        access: Access::Real { get: |i| { i.built()?; Ok(i.stress().0) }, set: None },
    },
    Variable {
        name: "max_principal_stress",
        vr: 11,
        causality: Causality::Output,
        unit: Some("Pa"),
        start: None,
        range: Range::Any,
        description: "largest principal stress of the stress-probe cell",
        access: Access::Real { get: |i| { i.built()?; Ok(i.stress().1) }, set: None },
    },
    Variable {
        name: "kinetic_energy",
        vr: 12,
        causality: Causality::Output,
        unit: Some("J"),
        start: None,
        range: Range::Any,
        description: "kinetic energy (translation and DE rotation; the impactor unless prescribed)",
        access: Access::Real { get: |i| Ok(i.outputs()?.kinetic), set: None },
    },
    Variable {
        name: "elastic_energy",
        vr: 13,
        causality: Causality::Output,
        unit: Some("J"),
        start: None,
        range: Range::Any,
        description: "elastic energy of hexahedra, bonds (incl. the recoverable cohesive part), links and contacts",
        access: Access::Real { get: |i| Ok(i.outputs()?.elastic), set: None },
    },
    Variable {
        name: "external_work",
        vr: 14,
        causality: Causality::Output,
        unit: Some("J"),
        start: None,
        range: Range::Any,
        description: "work done by the inputs on the model",
        access: Access::Real { get: |i| Ok(i.outputs()?.external_work), set: None },
    },
    Variable {
        name: "energy_balance",
        vr: 15,
        causality: Causality::Output,
        unit: Some("J"),
        start: None,
        range: Range::Any,
        description: "kinetic + elastic - external work + damping + fracture_energy: constant in a correct run",
        access: Access::Real { get: |i| Ok(i.outputs()?.balance), set: None },
    },
    Variable {
        name: "stable_time_step",
        vr: 16,
        causality: Causality::Output,
        unit: Some("s"),
        start: None,
        range: Range::Any,
        description: "internal step: time_step_safety x the measured stability limit 2 / omega_max",
        access: Access::Real { get: |i| Ok(i.outputs()?.stable_time_step), set: None },
    },
    Variable {
        name: "fracture_energy",
        vr: 19,
        causality: Causality::Output,
        unit: Some("J"),
        start: None,
        range: Range::Any,
        description: "energy dissipated by fracture: connective bond energy at onset and irrecoverable cohesive work (Eq. 3-7)",
        access: Access::Real { get: |i| Ok(i.outputs()?.fracture_energy), set: None },
    },
    Variable {
        name: "impactor_displacement",
        vr: 17,
        causality: Causality::Output,
        unit: Some("m"),
        start: None,
        range: Range::Any,
        description: "y-displacement of the impactor from its start position",
        access: Access::Real { get: |i| Ok(i.outputs()?.impactor_displacement), set: None },
    },
    Variable {
        name: "contact_force_x",
        vr: 24,
        causality: Causality::Output,
        unit: Some("N"),
        start: None,
        range: Range::Any,
        description: "x-force the glass exerts on the impactor (a sphere's; 0 for a block)",
        access: Access::Real { get: |i| Ok(i.outputs()?.contact_force_xz[0]), set: None },
    },
    Variable {
        name: "contact_force_z",
        vr: 25,
        causality: Causality::Output,
        unit: Some("N"),
        start: None,
        range: Range::Any,
        description: "z-force the glass exerts on the impactor (a sphere's; 0 for a block)",
        access: Access::Real { get: |i| Ok(i.outputs()?.contact_force_xz[1]), set: None },
    },
    Variable {
        name: "impactor_displacement_x",
        vr: 26,
        causality: Causality::Output,
        unit: Some("m"),
        start: None,
        range: Range::Any,
        description: "x-displacement of the impactor from its start position (a sphere moves in x, y and z)",
        access: Access::Real { get: |i| Ok(i.outputs()?.impactor_displacement_xz[0]), set: None },
    },
    Variable {
        name: "impactor_displacement_z",
        vr: 27,
        causality: Causality::Output,
        unit: Some("m"),
        start: None,
        range: Range::Any,
        description: "z-displacement of the impactor from its start position",
        access: Access::Real { get: |i| Ok(i.outputs()?.impactor_displacement_xz[1]), set: None },
    },
    Variable {
        name: "impactor_acceleration",
        vr: 28,
        causality: Causality::Output,
        unit: Some("m/s2"),
        start: None,
        range: Range::Any,
        description: "y-acceleration of the impactor, unfiltered, at the instant of contact_force (positive = up, the glass decelerating a falling head): contact_force (free mode: plus impactor_force) over impactor_mass; force mode: -impactor_force over the scene's impactor mass; 0 without an impactor",
        access: Access::Real { get: |i| Ok(i.outputs()?.impactor_acceleration), set: None },
    },
    Variable {
        name: "mean_contact_force",
        vr: 32,
        causality: Causality::Output,
        unit: Some("N"),
        start: None,
        range: Range::Any,
        description: "mean y-force of the glass on the impactor over the last communication step: its impulse (the contact forces times the scheme's kicks) over the step's length; the momentum-exact force for a partner that holds its force input over a step (0 before the first step)",
        access: Access::Real { get: |i| Ok(i.outputs()?.mean_contact_force), set: None },
    },
    Variable {
        name: "hic15",
        vr: 29,
        causality: Causality::Output,
        unit: None,
        start: None,
        range: Range::Any,
        description: "head injury criterion of the impactor's resultant acceleration (in g) over the record so far (filtered as a record ending now: later samples may still change its last ~4 ms), sampled at the scene's hic.sample_rate (1e5 Hz) at every internal step and filtered CFC 1000 (SAE J211-1 / ISO 6487, phaseless), over windows up to the scene's hic.window (15 ms); 0 without an impactor or before contact",
        access: Access::Real { get: |i| { i.built()?; Ok(i.hic().value) }, set: None },
    },
    Variable {
        name: "hic_t1",
        vr: 30,
        causality: Causality::Output,
        unit: Some("s"),
        start: None,
        range: Range::Any,
        description: "start of the window of hic15, FMI time; -1 while hic15 is 0",
        access: Access::Real { get: |i| { i.built()?; Ok(i.hic().t1) }, set: None },
    },
    Variable {
        name: "hic_t2",
        vr: 31,
        causality: Causality::Output,
        unit: Some("s"),
        start: None,
        range: Range::Any,
        description: "end of the window of hic15, FMI time; -1 while hic15 is 0",
        access: Access::Real { get: |i| { i.built()?; Ok(i.hic().t2) }, set: None },
    },
    Variable {
        name: "peak_head_acceleration",
        vr: 33,
        causality: Causality::Output,
        unit: Some("m/s2"),
        start: None,
        range: Range::Any,
        description: "largest resultant of the impactor's acceleration channel so far, filtered CFC 1000 as hic15's (the figure of a headform's certification drop: divide by 9.80665 for g; filtered as a record ending now, so its last ~4 ms may still change); 0 without an impactor or before contact",
        access: Access::Real { get: |i| { i.built()?; Ok(i.peak_head_acceleration().value * crate::injury::hic::G) }, set: None },
    },
    Variable {
        name: "peak_head_acceleration_time",
        vr: 34,
        causality: Causality::Output,
        unit: Some("s"),
        start: None,
        range: Range::Any,
        description: "time of peak_head_acceleration (its sample's centre), FMI time; -1 while it is 0",
        access: Access::Real { get: |i| { i.built()?; Ok(i.peak_head_acceleration().time) }, set: None },
    },
];

/// Parameters that bound, place or spread a run without changing any value it computes: how
/// long a step may take, how many threads compute it, where its VTK frames go. The outputs'
/// initial values depend on the other parameters (those the model is built from), on none of
/// these and on no input (`<InitialUnknowns>`); a test changes each of these and finds no output
/// moved.
pub const RUN_CONTROLS: [&str; 6] = [
    "field_output_directory",
    "field_output_interval",
    "do_step_time_limit",
    "max_internal_steps",
    "threads",
    "memory_limit",
];

/// Units: name, exponents of (kg, m, s), factor.
const UNITS: &[(&str, [i32; 3], f64)] = &[
    ("N", [1, 1, -2], 1.0),
    ("m", [0, 1, 0], 1.0),
    ("m2", [0, 2, 0], 1.0),
    ("m/s", [0, 1, -1], 1.0),
    ("m/s2", [0, 1, -2], 1.0),
    ("s", [0, 0, 1], 1.0),
    ("kg", [1, 0, 0], 1.0),
    ("Pa", [1, -1, -2], 1.0),
    ("J", [1, 2, -2], 1.0),
    ("1/mm", [0, -1, 0], 1000.0),
    ("byte", [0, 0, 0], 1.0),
];

/// The model's GUID; change it with the interface.
pub const GUID: &str = "{7c1e5b1a-9f0e-4d3a-8c55-2a6f3e0b1d06}";

/// Looks up a variable by type and value reference.
pub fn find(ty: VarType, vr: u32) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.ty() == ty && v.vr == vr)
}

/// Looks up a variable by name.
pub fn named(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

fn variable(ty: VarType, r: u32) -> Res<&'static Variable> {
    find(ty, r).ok_or_else(|| format!("unknown value reference {r} for type {ty:?}"))
}

/// Whether the instance's state lets `v` be set (FMI 2.0 section 4.2.4 table: parameters in
/// Instantiated and InitializationMode, inputs also in StepComplete, outputs never).
fn settable(inst: &Instance, v: &Variable) -> Res {
    let s = inst.run.state;
    let ok = match v.causality {
        Causality::Parameter => s & (state::INSTANTIATED | state::INITIALIZATION_MODE) != 0,
        Causality::Input => s & (state::INSTANTIATED | state::INITIALIZATION_MODE | state::STEP_COMPLETE) != 0,
        Causality::Output => return Err(format!("variable {} is an output and cannot be set", v.name)),
    };
    if ok {
        Ok(())
    } else {
        Err(format!("variable {} ({:?}) cannot be set in state {}", v.name, v.causality, state::name(s)))
    }
}

impl Range {
    /// Refuses a Real outside the range, naming the variable, its value, unit and range.
    fn check_real(&self, v: &Variable, x: f64) -> Res {
        let (name, unit) = (v.name, v.unit.unwrap_or(""));
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
        match *self {
            Range::Any => Ok(()),
            Range::Within(lo, hi, _) if !(lo..=hi).contains(&x) => {
                Err(format!("{name} = {x:.16e} {unit} is outside its physical range [{lo:e}, {hi:e}]"))
            }
            Range::Positive if x <= 0.0 => Err(format!("{name} = {x:.16e} {unit} must be > 0")),
            Range::PositiveAtMost(hi) if !(x > 0.0 && x <= hi) => {
                Err(format!("{name} = {x:.16e} {unit} must be in (0, {hi}]"))
            }
            Range::ZeroOrMore(zero) if x < 0.0 => Err(format!("{name} = {x:.16e} {unit} must be >= 0 ({zero})")),
            _ => Ok(()),
        }
    }

    /// Refuses an Integer outside the range, naming the variable, its value and range.
    fn check_integer(&self, v: &Variable, x: i32) -> Res {
        let name = v.name;
        match *self {
            Range::Within(lo, hi, meaning) if !(lo..=hi).contains(&(x as f64)) => {
                Err(format!("{name} = {x} must be in {lo}..={hi} ({meaning})"))
            }
            Range::Positive if x <= 0 => Err(format!("{name} = {x} must be > 0")),
            Range::PositiveAtMost(hi) if !(x > 0 && x as f64 <= hi) => Err(format!("{name} = {x} must be in 1..={hi}")),
            Range::ZeroOrMore(zero) if x < 0 => Err(format!("{name} = {x} must be >= 0 ({zero})")),
            _ => Ok(()),
        }
    }

    /// The bounds as modelDescription attributes.
    fn attributes(&self) -> String {
        match *self {
            Range::Within(lo, hi, _) => format!(r#" min="{lo}" max="{hi}""#),
            Range::ZeroOrMore(_) => r#" min="0""#.to_string(),
            Range::PositiveAtMost(hi) => format!(r#" max="{hi}""#),
            Range::Any | Range::Positive => String::new(),
        }
    }
}

/// Sets variables of one type, all or nothing: every value is checked (the state allows it,
/// finite, in range, the setter's own check) before any is applied; the built model is dropped
/// only if the parameters now describe another one.
fn set_all<T: ?Sized + 'static, V: Borrow<T>>(
    inst: &mut Instance,
    ty: VarType,
    vrs: &[u32],
    values: &[V],
    setter: fn(&'static Access) -> Option<&'static Setter<T>>,
    in_range: fn(&Variable, &T) -> Res,
) -> Res {
    for (&r, x) in vrs.iter().zip(values) {
        let var = variable(ty, r)?;
        settable(inst, var)?;
        let s = setter(&var.access).ok_or_else(|| format!("variable {} cannot be set", var.name))?;
        in_range(var, x.borrow())?;
        (s.check)(inst, x.borrow())?;
    }
    let before = inst.run.params.clone();
    let mut result = Ok(());
    for (&r, x) in vrs.iter().zip(values) {
        let s = setter(&variable(ty, r)?.access).expect("checked above");
        result = (s.apply)(inst, x.borrow());
        if result.is_err() {
            break;
        }
    }
    inst.parameters_set(&before);
    result
}

/// fmi2SetReal.
pub fn set_real(inst: &mut Instance, vrs: &[u32], values: &[f64]) -> Res {
    let setter = |a: &'static Access| match a {
        Access::Real { set, .. } => set.as_ref(),
        _ => None,
    };
    set_all(inst, VarType::Real, vrs, values, setter, |v, &x| v.range.check_real(v, x))
}

/// fmi2SetInteger.
pub fn set_integer(inst: &mut Instance, vrs: &[u32], values: &[i32]) -> Res {
    let setter = |a: &'static Access| match a {
        Access::Integer { set, .. } => set.as_ref(),
        _ => None,
    };
    set_all(inst, VarType::Integer, vrs, values, setter, |v, &x| v.range.check_integer(v, x))
}

/// fmi2SetBoolean.
pub fn set_boolean(inst: &mut Instance, vrs: &[u32], values: &[bool]) -> Res {
    let setter = |a: &'static Access| match a {
        Access::Boolean { set, .. } => set.as_ref(),
        _ => None,
    };
    set_all(inst, VarType::Boolean, vrs, values, setter, |_, _| Ok(()))
}

/// fmi2SetString.
pub fn set_string(inst: &mut Instance, vrs: &[u32], values: &[String]) -> Res {
    let setter = |a: &'static Access| match a {
        Access::String { set, .. } => set.as_ref(),
        _ => None,
    };
    set_all::<str, String>(inst, VarType::String, vrs, values, setter, |_, _| Ok(()))
}

/// Reads variables of one type through their rows' getters.
fn get_all<T>(
    inst: &mut Instance,
    ty: VarType,
    vrs: &[u32],
    values: &mut [T],
    getter: fn(&Access) -> Option<fn(&mut Instance) -> Res<T>>,
) -> Res {
    for (&r, x) in vrs.iter().zip(values.iter_mut()) {
        let get = getter(&variable(ty, r)?.access).expect("found by its type");
        *x = get(inst)?;
    }
    Ok(())
}

/// fmi2GetReal.
pub fn get_real(inst: &mut Instance, vrs: &[u32], values: &mut [f64]) -> Res {
    get_all(inst, VarType::Real, vrs, values, |a| match a {
        Access::Real { get, .. } => Some(*get),
        _ => None,
    })
}

/// fmi2GetInteger.
pub fn get_integer(inst: &mut Instance, vrs: &[u32], values: &mut [i32]) -> Res {
    get_all(inst, VarType::Integer, vrs, values, |a| match a {
        Access::Integer { get, .. } => Some(*get),
        _ => None,
    })
}

/// fmi2GetBoolean.
pub fn get_boolean(inst: &mut Instance, vrs: &[u32], values: &mut [bool]) -> Res {
    get_all(inst, VarType::Boolean, vrs, values, |a| match a {
        Access::Boolean { get, .. } => Some(*get),
        _ => None,
    })
}

/// fmi2GetString.
pub fn get_string(inst: &mut Instance, vrs: &[u32]) -> Res<Vec<String>> {
    let mut values = vec![String::new(); vrs.len()];
    get_all(inst, VarType::String, vrs, &mut values, |a| match a {
        Access::String { get, .. } => Some(*get),
        _ => None,
    })?;
    Ok(values)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Markers of the variable table in docs/fmu.md, which `fmu-build --update-model-description`
/// rewrites from [`VARIABLES`] (a test checks it is current).
pub const DOC_TABLE_MARKERS: (&str, &str) =
    ("<!-- variables: generated from src/fmi2/variables.rs -->", "<!-- end of the generated variables -->");

/// The variable table as Markdown: one row per variable, in the order of ModelVariables.
pub fn markdown_table() -> String {
    let mut x = String::from(
        "| name | causality | type | unit | start | range | description |\n|---|---|---|---|---|---|---|\n",
    );
    for v in VARIABLES {
        let range = match v.range {
            Range::Any => String::new(),
            Range::Within(lo, hi, meaning) if meaning.is_empty() => format!("[{lo:e}, {hi:e}]"),
            Range::Within(lo, hi, meaning) => format!("{lo}..={hi} ({meaning})"),
            Range::Positive => "> 0".to_string(),
            Range::PositiveAtMost(hi) => format!("(0, {hi}]"),
            Range::ZeroOrMore(zero) => format!(">= 0 ({zero})"),
        };
        let _ = writeln!(
            x,
            "| `{}` | {} | {:?} | {} | {} | {range} | {} |",
            v.name,
            format!("{:?}", v.causality).to_lowercase(),
            v.ty(),
            v.unit.unwrap_or("-"),
            v.start.map_or(String::new(), |s| format!("`{s}`")),
            v.description.replace('|', "\\|")
        );
    }
    x
}

/// `doc` with the text between [`DOC_TABLE_MARKERS`] replaced by [`markdown_table`]; None if
/// the markers are missing.
pub fn with_markdown_table(doc: &str) -> Option<String> {
    let (open, close) = DOC_TABLE_MARKERS;
    let a = doc.find(open)? + open.len();
    let b = a + doc[a..].find(close)?;
    Some(format!("{}\n{}{}", &doc[..a], markdown_table(), &doc[b..]))
}

/// modelDescription.xml for this build.
pub fn model_description_xml() -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="LaminatedGlass" guid="{GUID}" description="Laminated glass under impact: four-point combined DE/FE model of Xu &amp; Zang (2014)" generationTool="laminated-glass {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="LaminatedGlass" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (name, e, factor) in UNITS {
        let mut base = String::new();
        for (k, sym) in ["kg", "m", "s"].iter().enumerate() {
            if e[k] != 0 {
                let _ = write!(base, r#" {sym}="{}""#, e[k]);
            }
        }
        if *factor != 1.0 {
            let _ = write!(base, r#" factor="{factor}""#);
        }
        let _ = writeln!(x, r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#, escape(name));
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, desc) in super::logging::CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{}"/>"#, escape(desc));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(x, r#"  <DefaultExperiment startTime="0" stopTime="0.005" stepSize="1e-05"/>"#);
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in VARIABLES.iter().enumerate() {
        let (causality, variability, initial) = match (v.causality, v.ty()) {
            (Causality::Parameter, _) => ("parameter", "fixed", r#" initial="exact""#),
            (Causality::Input, VarType::Real) => ("input", "continuous", ""),
            (Causality::Input, _) => ("input", "discrete", ""),
            (Causality::Output, VarType::Real) => ("output", "continuous", r#" initial="calculated""#),
            (Causality::Output, _) => ("output", "discrete", r#" initial="calculated""#),
        };
        let _ = writeln!(x, "    <!-- {} -->", i + 1);
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}">"#,
            v.name,
            v.vr,
            escape(v.description)
        );
        let ty = match v.ty() {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        };
        let mut attrs = String::new();
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
        }
        if v.causality != Causality::Output {
            attrs.push_str(&v.range.attributes());
        }
        if let Some(s) = v.start {
            let _ = write!(attrs, r#" start="{}""#, escape(s));
        }
        let _ = writeln!(x, "      <{ty}{attrs}/>");
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    // Dependencies (FMI 2.0 section 2.2.8). No output depends on an input directly: the
    // outputs are computed by fmi2DoStep from the state it reaches, and setting an input changes
    // none of them until the next step, so every output lists none (an importer then sees no
    // algebraic loop through this FMU). At initialisation they depend on the parameters the model
    // is built from (not on RUN_CONTROLS) and on no input: the inputs act from the first step.
    let _ = writeln!(x, "  <ModelStructure>");
    // 1-based indices in ModelVariables
    let indexed = || VARIABLES.iter().enumerate().map(|(i, v)| (i + 1, v));
    let outputs: Vec<usize> = indexed().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i).collect();
    let model_parameters: Vec<String> = indexed()
        .filter(|(_, v)| v.causality == Causality::Parameter && !RUN_CONTROLS.contains(&v.name))
        .map(|(i, _)| i.to_string())
        .collect();
    let _ = writeln!(x, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies=""/>"#);
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    let initial = model_parameters.join(" ");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies="{initial}"/>"#);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
