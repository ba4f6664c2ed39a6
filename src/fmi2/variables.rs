//! The variable table: the one source of the FMU's interface. `modelDescription.xml` is
//! generated from it ([`model_description_xml`]) and a test checks the committed file against
//! it, so the two cannot drift. Names are the contract of `ARCHITECTURE.md`.

use std::fmt::Write;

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

/// One scalar variable.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    /// Unit (declared in UnitDefinitions), if any.
    pub unit: Option<&'static str>,
    /// Start value (parameters and inputs).
    pub start: Option<&'static str>,
    pub description: &'static str,
}

macro_rules! var {
    ($name:literal, $vr:expr, $ty:ident, $caus:ident, $unit:expr, $start:expr, $desc:literal) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::$ty,
            causality: Causality::$caus,
            unit: $unit,
            start: $start,
            description: $desc,
        }
    };
}

/// Value references (per type, as FMI 2.0 allows).
pub mod vr {
    // Real
    pub const IMPACTOR_FORCE: u32 = 0;
    pub const IMPACTOR_POSITION: u32 = 1;
    pub const IMPACTOR_VELOCITY: u32 = 2;
    pub const CONTACT_FORCE: u32 = 3;
    pub const DEFLECTION: u32 = 4;
    pub const CRACK_TIME: u32 = 5;
    pub const DE_RADIUS: u32 = 6;
    pub const PENALTY_SCALE: u32 = 7;
    pub const IMPACTOR_MASS: u32 = 8;
    pub const IMPACTOR_INITIAL_VELOCITY: u32 = 9;
    pub const VON_MISES_STRESS: u32 = 10;
    pub const MAX_PRINCIPAL_STRESS: u32 = 11;
    pub const KINETIC_ENERGY: u32 = 12;
    pub const ELASTIC_ENERGY: u32 = 13;
    pub const EXTERNAL_WORK: u32 = 14;
    pub const ENERGY_BALANCE: u32 = 15;
    pub const STABLE_TIME_STEP: u32 = 16;
    pub const IMPACTOR_DISPLACEMENT: u32 = 17;
    pub const TIME_STEP_SAFETY: u32 = 18;
    pub const FRACTURE_ENERGY: u32 = 19;
    pub const FIELD_OUTPUT_INTERVAL: u32 = 20;
    pub const DO_STEP_TIME_LIMIT: u32 = 21;
    pub const MEMORY_LIMIT: u32 = 22;
    pub const ESTIMATED_COST: u32 = 23;
    pub const CONTACT_FORCE_X: u32 = 24;
    pub const CONTACT_FORCE_Z: u32 = 25;
    pub const IMPACTOR_DISPLACEMENT_X: u32 = 26;
    pub const IMPACTOR_DISPLACEMENT_Z: u32 = 27;
    pub const IMPACTOR_ACCELERATION: u32 = 28;
    pub const HIC15: u32 = 29;
    pub const HIC_T1: u32 = 30;
    pub const HIC_T2: u32 = 31;
    pub const MEAN_CONTACT_FORCE: u32 = 32;
    // Integer
    pub const INPUT_MODE: u32 = 0;
    pub const CRACKED_PLIES: u32 = 1;
    pub const BROKEN_BONDS: u32 = 2;
    pub const MAX_INTERNAL_STEPS: u32 = 3;
    pub const THREADS: u32 = 4;
    pub const MULTI_RATE: u32 = 5;
    pub const STEP_RATIO: u32 = 6;
    // Boolean
    pub const CRACK: u32 = 0;
    pub const FRACTURE: u32 = 1;
    // String
    pub const SCENE: u32 = 0;
    pub const COUPLING: u32 = 1;
    pub const DE_ZONE: u32 = 2;
    pub const FIELD_OUTPUT_DIRECTORY: u32 = 3;
    pub const ACCURACY: u32 = 4;
}

/// All variables, in the order of ModelVariables.
pub const VARIABLES: &[Variable] = &[
    var!("scene", vr::SCENE, String, Parameter, None, Some("three_point_bending"), "Scene preset (three_point_bending, three_point_bending_fracture, laminated_beam, cantilever, windshield_headform) or a scene file (.toml), absolute or relative to resources/ (which holds the presets as files)"),
    var!("input_mode", vr::INPUT_MODE, Integer, Parameter, None, Some("0"), "0: the scene's input_mode (3 for the default scene, 1 for the cantilever); 1 force: impactor_force acts over the load patch; 2 motion: the rigid impactor follows impactor_position and impactor_velocity; 3 free: the impactor is integrated from impactor_mass and impactor_initial_velocity, impactor_force acting on it too"),
    var!("impactor_force", vr::IMPACTOR_FORCE, Real, Input, Some("N"), Some("0"), "y-force: on the load patch (force mode) or on the impactor (free mode); negative pushes down"),
    var!("impactor_position", vr::IMPACTOR_POSITION, Real, Input, Some("m"), Some("0"), "y-displacement of the impactor from its start position (motion mode)"),
    var!("impactor_velocity", vr::IMPACTOR_VELOCITY, Real, Input, Some("m/s"), Some("0"), "y-velocity of the impactor (motion mode)"),
    var!("contact_force", vr::CONTACT_FORCE, Real, Output, Some("N"), None, "y-force the glass exerts on the impactor (positive pushes it up)"),
    var!("deflection", vr::DEFLECTION, Real, Output, Some("m"), None, "y-displacement of the scene's probe point (negative = downward)"),
    var!("crack", vr::CRACK, Boolean, Output, None, None, "true once any glass bond has left the intact (connective) state"),
    var!("crack_time", vr::CRACK_TIME, Real, Output, Some("s"), None, "time at which crack first became true, in FMI time (startTime must be >= 0); -1 before that"),
    var!("cracked_plies", vr::CRACKED_PLIES, Integer, Output, None, None, "number of glass plies with at least one fully broken bond"),
    var!("broken_bonds", vr::BROKEN_BONDS, Integer, Output, None, None, "number of fully broken DE bonds"),
    var!("de_radius", vr::DE_RADIUS, Real, Parameter, Some("m"), Some("0.0005"), "DE sphere radius r (cell and FE size 2r); overrides the scene's"),
    var!("penalty_scale", vr::PENALTY_SCALE, Real, Parameter, Some("1/mm"), Some("0.1"), "gamma of Eq. (17) per mm: alpha = gamma K / 1 mm; overrides the scene's (presets: 0.1, converged and nearly step-neutral; the paper's 0.015 and 0.013 reproduce its runs)"),
    var!("coupling", vr::COUPLING, String, Parameter, None, Some("four_point"), "DE/FE coupling: four_point or surface_center; when not set, the scene's (four_point for every preset)"),
    var!("fracture", vr::FRACTURE, Boolean, Parameter, None, Some("false"), "cohesive fracture of the DE bonds (Eq. 3-7, with contact of fragments) or elastic bonds only; when not set, the scene's own setting applies (the start value is the default scene's)"),
    var!("de_zone", vr::DE_ZONE, String, Parameter, None, Some("scene"), "where glass is DE: scene (the scene's zone), none (FE only), whole (DE only) or auto (a box around the impact point, one thickness beyond the footprint)"),
    var!("field_output_directory", vr::FIELD_OUTPUT_DIRECTORY, String, Parameter, None, Some(""), "directory for VTK frames (DEs with Eq. 9 stress, bonds, FE mesh), written at communication points; empty: the scene's field output (none for the presets)"),
    var!("field_output_interval", vr::FIELD_OUTPUT_INTERVAL, Real, Parameter, Some("s"), Some("0"), "simulated time between VTK frames; 0: the scene's (1e-5 s if the scene has no field output)"),
    var!("impactor_mass", vr::IMPACTOR_MASS, Real, Parameter, Some("kg"), Some("0.125"), "rigid impactor mass; overrides the scene's"),
    var!("impactor_initial_velocity", vr::IMPACTOR_INITIAL_VELOCITY, Real, Parameter, Some("m/s"), Some("-1"), "impactor y-velocity at t = 0 (negative = downward); overrides the scene's"),
    var!("time_step_safety", vr::TIME_STEP_SAFETY, Real, Parameter, None, Some("0.9"), "the internal step as a fraction of the stability limit 2 / omega_max measured at initialisation (Lanczos, capped by a Gershgorin bound), in (0, 1]; overrides the scene's (presets: 0.9, 0.5 with fracture)"),
    var!("do_step_time_limit", vr::DO_STEP_TIME_LIMIT, Real, Parameter, Some("s"), Some("0"), "wall-clock limit of one fmi2DoStep: reached, the step stops at the last internal step (fmi2Discard, fmi2LastSuccessfulTime); 0: no limit (progress is logged every 2 s in category logProgress)"),
    var!("max_internal_steps", vr::MAX_INTERNAL_STEPS, Integer, Parameter, None, Some("0"), "the most internal steps one fmi2DoStep may take: a longer communication step is refused before it starts (fmi2Error, nothing computed); 0: no limit"),
    var!("multi_rate", vr::MULTI_RATE, Integer, Parameter, None, Some("0"), "0: the scene's multi_rate.max_ratio (presets: 1); 1: one step for the whole model; 2..16: the largest ratio of the FE far field's step (hexahedra with nothing but hexahedra on their nodes) to the fine step, taken as far as the hexahedra's own stability limit allows (the impulse method: symplectic, momentum exact)"),
    var!("step_ratio", vr::STEP_RATIO, Integer, Output, None, None, "fine steps per step of the FE far field (1: one step for the whole model); stable_time_step is the fine step"),
    var!("threads", vr::THREADS, Integer, Parameter, None, Some("0"), "worker threads of this instance, started at initialisation and joined by fmi2FreeInstance; 0: the cores available; 1 for sweeps that run many instances side by side; results are bit-identical for every count (at most 256)"),
    var!("memory_limit", vr::MEMORY_LIMIT, Real, Parameter, Some("byte"), Some("0"), "a scene whose model would need more memory is refused at initialisation with the estimate; 0: a quarter of the machine's physical memory"),
    var!("accuracy", vr::ACCURACY, String, Parameter, None, Some("balanced"), "draft, balanced or converged: a measured point of the accuracy-cost front (docs/accuracy-cost.md): the scene's resolution lengths (DE radius, FE sizes) at 2, 1 or 1/2 times balanced's (the presets' r = 0.5 mm), a scene file's fields taken as its own level's; the explicit parameters (de_radius, ...) are applied after the level and win; when not set, the scene's level (balanced for every preset)"),
    var!("estimated_cost", vr::ESTIMATED_COST, Real, Output, None, None, "wall seconds per simulated second on one core, estimated at initialisation from the element counts, the step and measured kernel costs (a scene above 1e5 is warned of, at fmi2OK)"),
    var!("von_mises_stress", vr::VON_MISES_STRESS, Real, Output, Some("Pa"), None, "von Mises stress of the scene's stress-probe cell (Eq. 9 for a DE)"),
    var!("max_principal_stress", vr::MAX_PRINCIPAL_STRESS, Real, Output, Some("Pa"), None, "largest principal stress of the stress-probe cell"),
    var!("kinetic_energy", vr::KINETIC_ENERGY, Real, Output, Some("J"), None, "kinetic energy (translation and DE rotation; the impactor unless prescribed)"),
    var!("elastic_energy", vr::ELASTIC_ENERGY, Real, Output, Some("J"), None, "elastic energy of hexahedra, bonds (incl. the recoverable cohesive part), links and contacts"),
    var!("external_work", vr::EXTERNAL_WORK, Real, Output, Some("J"), None, "work done by the inputs on the model"),
    var!("energy_balance", vr::ENERGY_BALANCE, Real, Output, Some("J"), None, "kinetic + elastic - external work + damping + fracture_energy: constant in a correct run"),
    var!("stable_time_step", vr::STABLE_TIME_STEP, Real, Output, Some("s"), None, "internal step: time_step_safety x the measured stability limit 2 / omega_max"),
    var!("fracture_energy", vr::FRACTURE_ENERGY, Real, Output, Some("J"), None, "energy dissipated by fracture: connective bond energy at onset and irrecoverable cohesive work (Eq. 3-7)"),
    var!("impactor_displacement", vr::IMPACTOR_DISPLACEMENT, Real, Output, Some("m"), None, "y-displacement of the impactor from its start position"),
    var!("contact_force_x", vr::CONTACT_FORCE_X, Real, Output, Some("N"), None, "x-force the glass exerts on the impactor (a sphere's; 0 for a block)"),
    var!("contact_force_z", vr::CONTACT_FORCE_Z, Real, Output, Some("N"), None, "z-force the glass exerts on the impactor (a sphere's; 0 for a block)"),
    var!("impactor_displacement_x", vr::IMPACTOR_DISPLACEMENT_X, Real, Output, Some("m"), None, "x-displacement of the impactor from its start position (a sphere moves in x, y and z)"),
    var!("impactor_displacement_z", vr::IMPACTOR_DISPLACEMENT_Z, Real, Output, Some("m"), None, "z-displacement of the impactor from its start position"),
    var!("impactor_acceleration", vr::IMPACTOR_ACCELERATION, Real, Output, Some("m/s2"), None, "y-acceleration of the impactor, unfiltered, at the instant of contact_force (positive = up, the glass decelerating a falling head): contact_force (free mode: plus impactor_force) over impactor_mass; force mode: -impactor_force over the scene's impactor mass; 0 without an impactor"),
    var!("mean_contact_force", vr::MEAN_CONTACT_FORCE, Real, Output, Some("N"), None, "mean y-force of the glass on the impactor over the last communication step: its impulse (the contact forces times the scheme's kicks) over the step's length; the momentum-exact force for a partner that holds its force input over a step (0 before the first step)"),
    var!("hic15", vr::HIC15, Real, Output, None, None, "head injury criterion of the impactor's resultant acceleration (in g) over the record so far (filtered as a record ending now: later samples may still change its last ~4 ms), sampled at the scene's hic.sample_rate (1e5 Hz) at every internal step and filtered CFC 1000 (SAE J211-1 / ISO 6487, phaseless), over windows up to the scene's hic.window (15 ms); 0 without an impactor or before contact"),
    var!("hic_t1", vr::HIC_T1, Real, Output, Some("s"), None, "start of the window of hic15, FMI time; -1 while hic15 is 0"),
    var!("hic_t2", vr::HIC_T2, Real, Output, Some("s"), None, "end of the window of hic15, FMI time; -1 while hic15 is 0"),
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
    VARIABLES.iter().find(|v| v.ty == ty && v.vr == vr)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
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
        let (causality, variability, initial) = match (v.causality, v.ty) {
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
        let ty = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        };
        let mut attrs = String::new();
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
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
