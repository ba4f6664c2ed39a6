//! One FMU instance: its state machine, parameters, inputs and the model, with safe methods the
//! C ABI ([`super::abi`]) calls. Nothing here is global: every instance owns all it uses.

use super::fmu_states::FmuStates;
use super::logging::Logger;
pub use super::snapshot::{state, Outputs, Parameters, Snapshot};
use super::types::fmi2Status;
use crate::scene::{Accuracy, Coupling, DeZone, FieldOutput, Scene};
use crate::solver::{budget, clock, Drive, DriveError, Model, StepGuard};
use std::ffi::CString;
use std::path::PathBuf;

/// Wall time between two progress messages of a long fmi2DoStep (category `logProgress`), s.
pub const PROGRESS_EVERY: f64 = 2.0;

/// An FMU instance.
pub struct Instance {
    /// The importer's logger.
    pub logger: Logger,
    /// Directory of resources/, if the importer gave one.
    pub resources: Option<PathBuf>,
    /// The evolving part.
    pub run: Snapshot,
    /// Strings handed out by fmi2GetString, valid until the next call.
    pub(crate) string_buffer: Vec<CString>,
    /// The FMU states handed out.
    pub(crate) states: FmuStates,
}

type Res<T = ()> = Result<T, String>;

/// A quarter of the machine's physical memory (MemTotal of /proc/meminfo), bytes; 4 GiB where that
/// cannot be read.
fn default_memory_limit() -> f64 {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemTotal:"))?;
        line.split_whitespace().nth(1)?.parse::<f64>().ok()
    });
    total.map_or(4.0 * 1024f64.powi(3), |kib| 0.25 * kib * 1024.0)
}

/// The `coupling` parameter's values.
pub(crate) fn coupling_named(v: &str) -> Res<Coupling> {
    match v {
        "four_point" => Ok(Coupling::FourPoint),
        "surface_center" => Ok(Coupling::SurfaceCenter),
        other => Err(format!("coupling = '{other}' is not four_point or surface_center")),
    }
}

pub(crate) fn accuracy_named(v: &str) -> Res<Accuracy> {
    Accuracy::named(v).ok_or_else(|| format!("accuracy = '{v}' is not draft, balanced or converged"))
}

pub(crate) fn coupling_name(c: Coupling) -> &'static str {
    match c {
        Coupling::FourPoint => "four_point",
        Coupling::SurfaceCenter => "surface_center",
    }
}

/// The `de_zone` parameter's values; None for `scene` (the scene's own zone).
pub(crate) fn de_zone_named(v: &str) -> Res<Option<DeZone>> {
    match v {
        "scene" => Ok(None),
        "none" => Ok(Some(DeZone::None)),
        "whole" => Ok(Some(DeZone::Whole)),
        "auto" => Ok(Some(DeZone::Auto)),
        other => Err(format!("de_zone = '{other}' is not scene, none, whole or auto")),
    }
}

impl Instance {
    /// A fresh instance.
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Instance {
        Instance { logger, resources, run: Snapshot::new(), string_buffer: vec![], states: FmuStates::default() }
    }

    /// Back to the just-instantiated state (fmi2Reset).
    pub fn reset(&mut self) {
        self.run = Snapshot::new();
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Res {
        if !(start.is_finite() && start >= 0.0) {
            // crack_time reports -1 for "no crack yet": FMI times must not be negative
            return Err(format!(
                "startTime = {start:.16e} s must be finite and >= 0 (crack_time is -1 before a crack)"
            ));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(format!("stopTime = {s:.16e} s must be finite and >= startTime = {start:.16e} s"));
            }
        }
        self.run.start_time = start;
        self.run.time = start;
        self.run.stop_time = stop;
        Ok(())
    }

    /// The scene the parameters describe.
    fn scene(&self) -> Res<Scene> {
        let p = &self.run.params;
        let scene = Scene::resolve(&p.scene, self.resources.as_deref())
            .map_err(|e| format!("parameter scene = '{}': {e}", p.scene))?;
        // the level first: the explicit parameters below win over it
        let mut scene = scene.at_accuracy(p.accuracy.unwrap_or(scene.accuracy));
        if let Some(r) = p.de_radius {
            scene.de_radius = r;
        }
        if let Some(g) = p.penalty_scale {
            scene.penalty_scale = g;
        }
        if let Some(s) = p.time_step_safety {
            scene.time_step_safety = s;
        }
        if let Some(r) = p.multi_rate {
            scene.multi_rate.max_ratio = r;
        }
        if let Some(c) = &p.coupling {
            scene.coupling = coupling_named(c).map_err(|e| format!("parameter {e}"))?;
        }
        if let Some(f) = p.fracture {
            scene.fracture.enabled = f;
        }
        if let Some(seed) = p.seed {
            scene.fracture.seed = seed as u64;
        }
        if let Some(z) = de_zone_named(&p.de_zone).map_err(|e| format!("parameter {e}"))? {
            scene.de_zone = z;
        }
        if !p.field_output_directory.is_empty() {
            let (interval, stress) =
                scene.field_output.as_ref().map_or((FieldOutput::DEFAULT_INTERVAL, true), |f| (f.interval, f.stress));
            scene.field_output = Some(FieldOutput { directory: p.field_output_directory.clone(), interval, stress });
        }
        if let (Some(dt), Some(f)) = (p.field_output_interval, scene.field_output.as_mut()) {
            f.interval = dt;
        }
        if p.impactor_mass.is_some() || p.impactor_initial_velocity.is_some() {
            let imp = scene.impactor.as_mut().ok_or_else(|| {
                format!("impactor_mass / impactor_initial_velocity were set but scene '{}' has no impactor", p.scene)
            })?;
            if let Some(m) = p.impactor_mass {
                imp.mass = m;
            }
            if let Some(v) = p.impactor_initial_velocity {
                imp.initial_velocity = v;
            }
        }
        Ok(scene)
    }

    fn drive(&self, scene: &Scene) -> Res<Drive> {
        match self.run.params.input_mode {
            None => Ok(scene.input_mode),
            Some(1) => Ok(Drive::Force),
            Some(2) => Ok(Drive::Motion),
            Some(3) => Ok(Drive::Free),
            Some(m) => Err(format!("parameter input_mode = {m} is not 1 (force), 2 (motion) or 3 (free)")),
        }
    }

    /// Builds the model from the parameters if it is not built yet.
    fn model(&mut self) -> Res<&mut Model> {
        if self.run.model.is_none() {
            let scene = self.scene()?;
            crate::mesh::check(&scene).map_err(|e| e.to_string())?;
            self.reserve_memory(&scene)?;
            let mut m = Model::new(&scene).map_err(|e| e.to_string())?;
            m.set_drive(self.drive(&scene)?).map_err(|e| e.to_string())?;
            Self::start_threads(&mut m, self.run.params.threads)?;
            self.logger.log(
                fmi2Status::fmi2OK,
                "logEvents",
                &format!(
                    "built scene '{}' at accuracy {} (r = {:.4e} m): {:?}, dt = {:.6e} s, far field at {} dt",
                    scene.name,
                    scene.accuracy.name(),
                    scene.lattice_radius(),
                    m.disc.counts,
                    m.dt,
                    m.step_ratio()
                ),
            );
            self.run.model = Some(Box::new(m));
            self.run.next_frame = (0, self.run.time);
            self.refresh_outputs();
        }
        Ok(self.run.model.as_mut().unwrap())
    }

    /// The built model (built from the parameters on first need).
    pub(crate) fn built(&mut self) -> Res<&Model> {
        Ok(self.model()?)
    }

    /// The outputs at the last communication point (the model built on first need).
    pub(crate) fn outputs(&mut self) -> Res<&Outputs> {
        self.model()?;
        Ok(&self.run.outputs)
    }

    /// Starts the model's threads (0: the cores available) unless it has them already.
    pub(crate) fn start_threads(m: &mut Model, threads: i32) -> Res {
        let want = if threads == 0 { crate::exec::parallel::default_threads() } else { threads as usize };
        if m.threads() != want {
            m.set_threads(want).map_err(|e| format!("could not start {want} threads (threads = {threads}): {e}"))?;
        }
        Ok(())
    }

    /// After fmi2SetFMUstate: a state read from bytes has no threads; give it this instance's.
    pub fn restore_threads(&mut self) -> Res {
        let threads = self.run.params.threads;
        match self.run.model.as_mut() {
            Some(m) => Self::start_threads(m, threads),
            None => Ok(()),
        }
    }

    /// Refuses a scene whose model would need more than `memory_limit`, and reserves its
    /// estimated size once, fallibly: an allocator that cannot give it is an error here rather
    /// than an abort of the host in the middle of the build.
    fn reserve_memory(&self, scene: &Scene) -> Res {
        let need = budget::memory_estimate(scene);
        let (limit, what) = match self.run.params.memory_limit {
            Some(l) => (l, "memory_limit"),
            None => (default_memory_limit(), "a quarter of the machine's memory (memory_limit = 0)"),
        };
        if need > limit {
            return Err(format!(
                "scene '{}' needs about {need:.3e} bytes (estimated from its cell counts), more than {what} = {limit:.3e} bytes: a coarser accuracy, a larger de_radius, a smaller DE zone or a higher memory_limit",
                scene.label()
            ));
        }
        let mut probe: Vec<u8> = Vec::new();
        probe.try_reserve_exact(need as usize).map_err(|e| {
            format!("scene '{}' needs about {need:.3e} bytes, which could not be reserved: {e}", scene.label())
        })?;
        Ok(())
    }

    /// fmi2ExitInitializationMode: the model is built here at the latest. A scene with fracture
    /// on, no DE cells and its FE glass unbreakable (nothing can crack) and one whose estimated cost is above
    /// [`budget::COST_WARNING`] are logged as warnings (logStatusWarning); the call returns
    /// fmi2OK for them: the caller has nothing to act on, and hosts such as OMSimulator treat
    /// any other status as a failure.
    pub fn exit_initialization(&mut self) -> Res {
        let m = self.model()?;
        let (cost, dt, name) = (m.estimated_cost(), m.dt, m.scene.name.clone());
        let fracture_without_de = m.scene.fracture.enabled && m.state.fracture.is_none() && !m.scene.fracture.fe_glass;
        self.field_output()?;
        if fracture_without_de {
            self.logger.warning(&format!(
                "scene '{name}' has fracture on but no DE cells (de_zone = none, or a zone holding no glass) and fracture.fe_glass off: the glass cannot crack"
            ));
        }
        self.logger.log(
            fmi2Status::fmi2OK,
            "logEvents",
            &format!("estimated cost {cost:.3e} wall s per simulated s on one core (dt = {dt:.3e} s)"),
        );
        if cost > budget::COST_WARNING {
            self.logger.warning(&format!(
                "scene '{name}' will take about {cost:.3e} wall s per simulated s ({:.3e} s per simulated ms) on one core, more than {:.0e}: set do_step_time_limit or max_internal_steps to bound a communication step",
                cost * 1e-3,
                budget::COST_WARNING
            ));
        }
        Ok(())
    }

    /// fmi2DoStep, to the whole nanosecond nearest to t + h from the start time on the model's
    /// clock ([`clock`]). Refused before any work (fmi2Error, the instance as it was): h <= 0, a
    /// t that is not the instance's time, a step past the stop time, beyond the clock's range or
    /// estimated above [`budget::MAX_STEP_WALL`], or one that would take more than
    /// `max_internal_steps`. Stopped by `do_step_time_limit` (fmi2Discard at the last internal
    /// step reached, fmi2LastSuccessfulTime); a state or output that is no longer finite is
    /// fmi2Discard and Terminated. A motion input whose position jumps beyond what its velocities
    /// explain is logged as a warning (the jump's work enters `external_work`); the step returns
    /// fmi2OK.
    pub fn do_step(&mut self, t: f64, h: f64) -> Res<fmi2Status> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize = {h:.16e} s must be finite and > 0"));
        }
        let tol = 1e-9 * self.run.time.abs().max(h).max(1e-12);
        if !t.is_finite() || (t - self.run.time).abs() > tol {
            return Err(format!(
                "currentCommunicationPoint = {t:.16e} s does not match the instance's time {:.16e} s",
                self.run.time
            ));
        }
        if let Some(stop) = self.run.stop_time {
            if t + h > stop + tol {
                return Err(format!("the step to {:.16e} s passes stopTime = {stop:.16e} s", t + h));
            }
        }
        let inputs = self.run.inputs;
        let (limit, max_steps) = (self.run.params.do_step_time_limit, self.run.params.max_internal_steps);
        self.model()?;
        // disjoint borrows: the logger reports progress while the model steps
        let (logger, model) = (&self.logger, self.run.model.as_mut().expect("built above"));
        // the step's end on the model's clock: the nearest whole nanosecond from the start,
        // however the host formed t and h
        let end = clock::ticks(t + h - self.run.start_time);
        let steps = end.map_or(h / model.dt, |e| model.steps_until(e));
        let wall = model.estimated_cost() * h;
        if end.is_none() || steps > clock::MAX_TICKS as f64 || wall > budget::MAX_STEP_WALL {
            return Err(format!(
                "communicationStepSize = {h:.6e} s would take about {steps:.3e} internal steps of {:.6e} s, estimated at {wall:.3e} s of wall time on one core: refused before any work (a step must end within {:.3e} s of the start and is estimated to take at most {:.0e} s; max_internal_steps and do_step_time_limit bound a step further); take shorter communication steps",
                model.dt,
                clock::seconds(clock::MAX_TICKS),
                budget::MAX_STEP_WALL
            ));
        }
        let end = end.expect("checked above");
        if let Some(n) = max_steps {
            if steps > n as f64 {
                return Err(format!(
                    "a communication step of {h:.6e} s takes {steps:.0} internal steps of {:.6e} s, more than max_internal_steps = {n}: take shorter communication steps or raise the limit (nothing was computed)",
                    model.dt
                ));
            }
        }
        let t0 = model.state.time;
        let impulse0 = model.state.contact_impulse[1];
        let mut report = |tm: f64, t_end: f64, n: u64, wall: f64| {
            let done = (tm - t0) / (t_end - t0);
            logger.log(
                fmi2Status::fmi2OK,
                "logProgress",
                &format!(
                    "fmi2DoStep from {t:.6e} s: {:.1}% of the step, {n} internal steps in {wall:.1} s wall, about {:.0} s to go",
                    100.0 * done,
                    wall * (1.0 - done) / done.max(1e-12)
                ),
            );
        };
        let every = if logger.progress { PROGRESS_EVERY } else { f64::INFINITY };
        let mut guard = StepGuard::new(limit.unwrap_or(f64::INFINITY), every, Some(&mut report));
        let result = model.advance_until(end, &inputs, &mut guard);
        let jump = model.state.position_jump;
        let span = model.state.time - t0;
        let mean_force = if span > 0.0 { (model.state.contact_impulse[1] - impulse0) / span } else { 0.0 };
        self.run.outputs.mean_contact_force = mean_force;
        match result {
            Ok(()) => {
                self.run.time = t + h;
                self.refresh_outputs();
                if let Some(name) = self.run.outputs.non_finite() {
                    return Ok(self.discard(&format!(
                        "fmi2DoStep: output {name} is no longer finite at {:.16e} s (the state overflowed)",
                        self.run.time
                    )));
                }
                // what follows is information: the step succeeded, and the caller has nothing
                // to act on (hosts such as OMSimulator treat any status but fmi2OK as failure)
                if jump.0 != 0.0 {
                    self.logger.warning(&format!(
                        "fmi2DoStep: impactor_position = {:.6e} m moves the impactor {:.6e} m at {t:.6e} s beyond where the previous position and velocity inputs had it (position and velocity inputs disagree, or the motion jumps); the work of the jump, {:.6e} J, enters external_work",
                        inputs.position, jump.0, jump.1
                    ));
                }
                if let Err(e) = self.field_output() {
                    self.logger.warning(&format!("fmi2DoStep: field output not written: {e}"));
                }
                let cracks = self.run.model.as_mut().and_then(|m| m.state.face_cracks.as_mut());
                if let Some(fc) = cracks.filter(|fc| !fc.exceedance_reported) {
                    if let Some(e) = fc.first_exceedance {
                        fc.exceedance_reported = true;
                        self.logger.warning(&format!(
                            "fmi2DoStep: the FE glass, which cannot crack (fracture.fe_glass = false), carries {:.1} MPa, above the strength, at (x, y, z) = ({:.1}, {:.2}, {:.1}) mm at t = {:.6e} s: its cracks would run past the DE zone; widen the zone or set fracture.fe_glass",
                            e.traction * 1e-6,
                            e.place.x * 1e3,
                            e.place.y * 1e3,
                            e.place.z * 1e3,
                            self.run.start_time + e.time
                        ));
                    }
                }
                Ok(fmi2Status::fmi2OK)
            }
            Err(DriveError::Interrupted { time, limit }) => {
                self.run.time = t + (time - t0);
                self.refresh_outputs();
                self.run.state = state::STEP_FAILED;
                self.logger.discard(&format!(
                    "fmi2DoStep: do_step_time_limit = {limit:e} s reached at {:.16e} s of the step to {:.16e} s (fmi2LastSuccessfulTime); restore an FMU state and take shorter steps, or raise the limit",
                    self.run.time,
                    t + h
                ));
                Ok(fmi2Status::fmi2Discard)
            }
            Err(DriveError::Diverged { time }) => {
                // the state is not finite: the last successful time stays the step's start
                Ok(self.discard(&format!(
                    "fmi2DoStep: the solution diverged (non-finite state) at {:.16e} s",
                    t + (time - t0)
                )))
            }
            Err(e) => Err(e.to_string()),
        }
    }

    /// Ends the run after a non-finite state: fmi2Discard, Terminated.
    fn discard(&mut self, message: &str) -> fmi2Status {
        self.run.terminated = true;
        self.run.state = state::STEP_FAILED;
        self.logger.discard(&format!("{message}; the simulation cannot continue (Terminated)"));
        fmi2Status::fmi2Discard
    }

    /// Time of the last completed communication point, s.
    pub fn time(&self) -> f64 {
        self.run.time
    }

    /// Whether the simulation cannot go on (fmi2Terminated status).
    pub fn terminated(&self) -> bool {
        self.run.terminated
    }

    /// After parameters were set: drops the built model if they describe another one.
    pub(crate) fn parameters_set(&mut self, before: &Parameters) {
        if !self.run.params.same_model(before) {
            self.run.model = None;
        }
    }
}
