//! One impact (thesis 3.4): the agglomerate, at rest, is placed just off a glass wall and given
//! the impact velocity as a rigid whole along the wall normal, then run with the stopping rule.
//!
//! Setup: wall through the origin with normal +z; the agglomerate's lowest sphere surface a gap
//! `gap` above it (default 1 µm: far beyond the JKR interaction range of nanometres, and
//! crossed in 0.5 µs at 2 m/s, so the thesis's 10⁵-step approach is not needed), every particle
//! moving at −V ẑ, no spin.
//!
//! Every `sample_every` steps the full analysis ([`crate::analysis::analyse`]) runs and gives a
//! time-series row and a stopping-rule sample; every `dump_every` samples a dump (LAMMPS-style
//! and VTK) is written, every `checkpoint_every` samples a checkpoint. Checkpoints hold the
//! engine state and everything the run loop has accumulated, so `--resume` continues
//! bit-identically: the loop only ever acts at sample boundaries and its decisions depend only on
//! the saved samples.

use crate::agglomerate::formation::AgglomerateFile;
use crate::analysis::{Analysis, AnalysisInput, AnalysisSettings, BondKind, CSV_HEADER, analyse};
use crate::contact::LawKind;
use crate::engine::{
    ExternalForce, SimConfig, Simulation, SimulationState, ViscousIntegration, Wall,
};
use crate::error::{InputError, check};
use crate::impact::bonds_and_wall_contacts;
use crate::impact::stopping::{Sample, StoppingRule, Verdict};
use crate::io::checkpoint;
use crate::io::dump::{DumpMeta, DumpView, write_dump};
use crate::io::vtk::write_vtk;
use crate::material::PairTable;
use crate::scene::Scene;
use crate::state::{Particles, Vec3};
use crate::timestep::hertz_contact_time;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Version of [`ImpactCheckpoint`]'s shape. Numbered from 1001, apart from the agglomerate
/// file's versions ([`crate::agglomerate::formation::AGGLOMERATE_FILE_VERSION`]), so a reader
/// tells the two apart by the first field ([`saved_kind`]).
/// 1004: the energy guard's record, a forced time step and the completion marker.
/// 1005: the resolved scene and the run's provenance.
/// 1006: the fragmented share in each sample and the stopping rule's fragment tolerance.
/// 1007: the conjugate gradients' memory between steps.
pub const IMPACT_CHECKPOINT_VERSION: u32 = 1007;

pub use crate::scene::protocol::IMPACT_STEPS_PER_CONTACT;

/// Impact settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpactSettings {
    /// Impact speed along −wall normal [m/s].
    pub velocity: f64,
    /// Initial gap between the wall and the lowest sphere surface \[m\].
    pub gap: f64,
    /// Fixed time step of the run \[s\].
    pub time_step: f64,
    /// Steps between analysis samples.
    pub sample_every: u64,
    /// Samples between dumps (0: none but the first and last).
    pub dump_every: u64,
    /// Samples between checkpoints (0: none).
    pub checkpoint_every: u64,
    /// When the run has reached its plateau.
    pub stopping: StoppingRule,
    /// Time integration of the viscous lubrication damping (wet laws).
    pub viscous_integration: ViscousIntegration,
    /// Relative residual of the conjugate gradients (`implicit_global_iterative`).
    pub cg_tolerance: f64,
}

/// Default time step \[s\]: dry, 1/50 of the eq-61 Hertz contact time of the stiffest likely
/// contact (the smallest particle on the wall at V, and two smallest at 2V); wet, in addition
/// at most half the engine's stability estimate (the viscous term 2m*/c, when it is
/// integrated explicitly; an implicit treatment leaves the Hertz bound).
pub fn default_time_step(sim: &Simulation, velocity: f64) -> f64 {
    time_step_rule(
        sim,
        velocity,
        IMPACT_STEPS_PER_CONTACT,
        crate::agglomerate::wet::WET_STEP_FRACTION,
    )
}

/// The scene's impact step rule: [`default_time_step`] with `steps_per_contact` in place of
/// 50 and `wet_step_fraction` of the stability estimate in place of one half.
pub fn time_step_rule(
    sim: &Simulation,
    velocity: f64,
    steps_per_contact: f64,
    wet_step_fraction: f64,
) -> f64 {
    let p = &sim.particles;
    let m = &sim.config().materials;
    let table = PairTable::new(m);
    let r = p.radius.iter().cloned().fold(f64::INFINITY, f64::min);
    let mass = m.particles[0].density * 4.0 / 3.0 * PI * r.powi(3);
    let v = velocity.max(0.1);
    let wall = hertz_contact_time(mass, table.particle_wall(0).e_star, r, v);
    let pair = hertz_contact_time(
        0.5 * mass,
        table.particle_particle(0, 0).e_star,
        0.5 * r,
        2.0 * v,
    );
    let dry = wall.min(pair) / steps_per_contact;
    if sim.law().wet() {
        dry.min(wet_step_fraction * sim.stable_time_step_estimate())
    } else {
        dry
    }
}

/// The stopping rule's defaults for an agglomerate of equivalent radius `radius` at speed V:
/// - min_time = (gap + R)/V: the time the rigid agglomerate's centre would need to reach the
///   wall, by which the collision is well under way;
/// - window = max(10 µs, R/(2V)), ratios within 2·10⁻³ (0.2 percentage points: the thesis's
///   capture ratio is read from Fig 4:6 to about 0.5 %), kinetic energy within 1 % of the
///   incident one, the fragmented share within the same 2·10⁻³ (8 of 4000 particles; Table
///   4:1 prints whole particles, its percentages to 0.1);
/// - max_time = 12 (gap + R)/V: spreading on the wall goes on long after the centre arrives
///   (150 particles at 3 m/s settle at 9.5 (gap + R)/V).
pub fn default_stopping(radius: f64, gap: f64, velocity: f64) -> StoppingRule {
    let t = (gap + radius) / velocity;
    StoppingRule {
        min_time: t,
        window: (10e-6f64).max(0.5 * radius / velocity),
        ratio_tolerance: 2e-3,
        kinetic_fraction: 0.01,
        fragment_tolerance: 2e-3,
        max_time: 12.0 * t,
    }
}

/// All a resumed run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactCheckpoint {
    /// File format version ([`IMPACT_CHECKPOINT_VERSION`]).
    pub version: u32,
    /// The impact's settings.
    pub settings: ImpactSettings,
    /// Dry or wet: which bond laws the analysis uses.
    pub kind: BondKind,
    /// Law, conventions, materials, wall and time step of the simulation.
    pub config: SimConfig,
    /// Particles, contacts and clock at the checkpoint.
    pub state: SimulationState,
    /// Bonds at the start of the impact (N0 of eq 63), 0-based particle indices.
    pub initial_bonds: Vec<(u32, u32)>,
    /// Σ ½mv² at the start of the impact (numerator of eq 67) \[J\].
    pub incident_kinetic_energy: f64,
    /// The stopping rule's history of samples so far.
    pub samples: Vec<Sample>,
    /// Time series rows written so far (without header).
    pub rows: Vec<String>,
    /// Samples taken so far.
    pub sample_count: u64,
    /// Liquid content α_s of the agglomerate (0 for dry) [-].
    pub liquid_content: f64,
    /// The resolved scene of the run, as TOML ([`Scene::to_toml`]).
    pub scene: String,
    /// Where the run came from (recorded in summary.json).
    pub provenance: Provenance,
    /// Tracked energy at the start ([`crate::impact::guard::tracked_energy`]) \[J\].
    pub initial_energy: f64,
    /// Largest growth of the tracked energy so far, as a fraction of the incident energy.
    pub max_energy_gain: f64,
    /// Set when the user's step exceeded the engine's stable estimate and was forced.
    pub forced_time_step: Option<ForcedTimeStep>,
    /// The completion marker: set, with the summary as written, in the checkpoint saved
    /// before summary.json. A resumed finished run rewrites that summary and simulates nothing.
    pub finished: Option<FinishedRun>,
    /// The conjugate gradients' memory between steps ([`Simulation::cg_memory`]; empty
    /// without the implicit iterative treatment) \[m/s\].
    pub cg_memory: Vec<crate::state::Vec3>,
}

/// What a run was made from, so that it can be rerun from its output folder:
/// `capdem impact AGGLOMERATE --scene DIR/scene.toml --output NEW` (the flags given are
/// already in the scene).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The agglomerate file as given.
    pub agglomerate: String,
    /// FNV-1a 64 digest of its bytes, in hex.
    pub agglomerate_digest: String,
    /// The scene file given with `--scene` (none: the agglomerate's own scene).
    pub scene_file: Option<String>,
    /// The command-line flags that overrode the scene, as given.
    pub overrides: Vec<String>,
}

/// FNV-1a 64 digest of a file's bytes, in hex (identifies an input; not a cryptographic hash).
pub fn file_digest(path: &Path) -> std::io::Result<String> {
    let bytes = std::fs::read(path).map_err(|e| {
        std::io::Error::new(e.kind(), format!("cannot read {}: {e}", path.display()))
    })?;
    Ok(format!("{:016x}", checkpoint::fnv1a(&bytes)))
}

/// The file name of a run's resolved scene inside its output folder.
pub const SCENE_FILE: &str = "scene.toml";

/// Writes a run's resolved scene (TOML text from [`Scene::to_toml`]) into `dir`, annotated.
pub fn write_scene(dir: &Path, scene: &str) -> Result<(), ImpactError> {
    let scene = Scene::parse(scene)?;
    let path = dir.join(SCENE_FILE);
    crate::io::atomic::write_atomic(&path, crate::scene::reference::annotated(&scene).as_bytes())
        .map_err(ImpactError::io("write", &path))
}

/// Why an impact run stopped without a verdict.
#[derive(Debug, thiserror::Error)]
pub enum ImpactError {
    /// The energy guard found a gain beyond its tolerance (the diagnosis is the guard's).
    #[error(transparent)]
    Guard(#[from] GuardError),
    /// The engine blew up (particle, contact and a stable step, as the engine reports them).
    #[error(transparent)]
    Simulation(#[from] crate::engine::SimulationError),
    /// A checkpoint could not be written.
    #[error(transparent)]
    Checkpoint(#[from] checkpoint::CheckpointError),
    /// The run's scene text could not be read back.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// An output could not be written: the operation and the path.
    #[error("cannot {operation} {}: {source}", path.display())]
    Io {
        /// What was being done ("write", "write dumps into").
        operation: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
}

impl ImpactError {
    /// A `map_err` adapter for an I/O error of `operation` on `path`.
    fn io(operation: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> ImpactError {
        let path = path.to_path_buf();
        move |source| ImpactError::Io {
            operation,
            path,
            source,
        }
    }
}

/// A time step run above the engine's stable estimate on the user's explicit request.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcedTimeStep {
    /// The step that was run \[s\].
    pub time_step: f64,
    /// The engine's stable estimate it exceeded \[s\].
    pub stable_estimate: f64,
}

/// How a finished run ended, kept in its last checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinishedRun {
    /// Why the run stopped.
    pub verdict: Verdict,
    /// summary.json, byte for byte.
    pub summary_json: String,
}

/// A run stopped by a physics guard.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuardError {
    /// The tracked energy grew by more than the tolerance: the step is too large.
    #[error(
        "energy gain at step {step} (t = {time:e} s): the tracked energy (kinetic + contact \
         elastic/adhesive) is {gain:.4} of the incident kinetic energy above its start, beyond \
         the tolerance {tolerance}; the time step {time_step:e} s is too large (engine's stable \
         estimate now {stable_time_step:e} s)"
    )]
    EnergyGain {
        /// Step at which it was found.
        step: u64,
        /// Simulated time then \[s\].
        time: f64,
        /// Growth of the tracked energy since the start, over the incident kinetic energy.
        gain: f64,
        /// The allowed growth, same units.
        tolerance: f64,
        /// The run's time step \[s\].
        time_step: f64,
        /// The engine's stable estimate then \[s\].
        stable_time_step: f64,
    },
}

/// A running impact.
pub struct Impact {
    /// The simulation being stepped.
    pub sim: Simulation,
    /// Everything else a resumed run needs, kept current (saved as the checkpoint).
    pub ck: ImpactCheckpoint,
    analysis: AnalysisSettings,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactOutcome {
    /// Why the run stopped.
    pub verdict: Verdict,
    /// The analysis of the final state (summary.json).
    pub analysis: Analysis,
    /// Particles held by the wall at the end.
    pub wall_contacts: Vec<u32>,
}

/// Places the agglomerate at rest above the wall and gives it the impact velocity.
pub fn place(p: &mut Particles, gap: f64, velocity: f64) {
    let n = p.len();
    let mass = p.total_mass();
    let centre: Vec3 = (0..n).map(|i| p.mass[i] * p.position[i]).sum::<Vec3>() / mass;
    let bottom = (0..n)
        .map(|i| p.position[i].z - p.radius[i])
        .fold(f64::INFINITY, f64::min);
    let shift = Vec3::new(-centre.x, -centre.y, gap - bottom);
    for i in 0..n {
        p.position[i] += shift;
        p.velocity[i] = Vec3::new(0.0, 0.0, -velocity);
        p.angular_velocity[i] = Vec3::zeros();
    }
}

impl Impact {
    /// Sets up an impact of `agg` at `velocity`; `time_step`/`stopping` override the defaults.
    pub fn new(
        agg: &AgglomerateFile,
        velocity: f64,
        time_step: Option<f64>,
        stopping: Option<StoppingRule>,
        gap: f64,
    ) -> Result<Self, InputError> {
        Self::with_integration(
            agg,
            velocity,
            time_step,
            stopping,
            gap,
            ViscousIntegration::Explicit,
        )
    }

    /// [`Self::new`] with the viscous damping integrated by `integration`; the default time
    /// step follows from it. The agglomerate's own scene, with these values in its place.
    pub fn with_integration(
        agg: &AgglomerateFile,
        velocity: f64,
        time_step: Option<f64>,
        stopping: Option<StoppingRule>,
        gap: f64,
        integration: ViscousIntegration,
    ) -> Result<Self, InputError> {
        let mut scene = scene_of(agg)?;
        scene.impact.velocity = Some(velocity);
        scene.impact.time_step = time_step;
        scene.impact.gap = gap;
        scene.impact.viscous_integration = integration;
        Self::from_scene(agg, &scene, stopping)
    }

    /// Strikes `agg`'s geometry (positions, radii, bonds) with `scene`'s materials, law (its
    /// dry or wet one, as `agg` is) and conventions, step rule, stopping rule and output
    /// cadence. `stopping` replaces the scene's rule. The run's scene keeps `agg`'s
    /// `[size_distribution]`, `[formation]` and `[wetting]` (how it was made).
    pub fn from_scene(
        agg: &AgglomerateFile,
        scene: &Scene,
        stopping: Option<StoppingRule>,
    ) -> Result<Self, InputError> {
        validate_agglomerate(agg)?;
        // How the agglomerate was formed and wetted is its own, whatever strikes it.
        let made = scene_of(agg)?;
        let scene = &Scene {
            wetting: made.wetting,
            ..scene.with_geometry_of(&made)
        };
        scene.validate()?;
        let s = &scene.impact;
        let velocity = s.velocity.ok_or_else(|| InputError::Malformed {
            field: "--velocity".into(),
            message: "missing; give the impact speed in m/s, (0, 100), or impact.velocity in \
                      the scene"
                .into(),
        })?;
        check("--velocity", velocity, "(0, 100) m/s", |v| {
            v > 0.0 && v < 100.0
        })?;
        let gap = check("--gap", s.gap, "(0, 1e-3] m", |g| g > 0.0 && g <= 1e-3)?;
        let mut particles = agg.state.particles.clone();
        place(&mut particles, gap, velocity);
        let law = match agg.kind {
            BondKind::Dry => scene.laws.dry,
            BondKind::Wet => scene.laws.wet,
        };
        let mut config = SimConfig::new(law, agg.time_step);
        config.conventions = scene.conventions_for(law);
        config.materials = scene.materials();
        config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z())?);
        // The bonds of the agglomerate at rest carry over: restore its contact history with the
        // new positions (a rigid shift keeps every pair geometry).
        let state = SimulationState {
            particles,
            time: 0.0,
            steps: 0,
            bridge_share: agg.state.bridge_share.clone(),
            contacts: agg.state.contacts.clone(),
            external: ExternalForce::None,
        };
        let mut sim = Simulation::restore(config.clone(), state)?;
        sim.restore_viscous_integration(s.viscous_integration);
        sim.evaluate_forces(false);
        let dt = match s.time_step {
            Some(dt) => check("--time-step", dt, "(0, inf) s", |x| x > 0.0)?,
            None => time_step_rule(&sim, velocity, s.steps_per_contact, s.wet_step_fraction),
        };
        sim.set_time_step(dt)?;
        let analysis = AnalysisSettings::for_materials(agg.kind, &config.materials);
        let radius = crate::agglomerate::characterise::equivalent_radius(&sim.particles);
        let mut stopping = stopping.unwrap_or_else(|| s.stopping.rule(radius, gap, velocity));
        if let Some(t) = s.max_time {
            stopping.max_time = check("--max-time", t, "(0, inf) s", |x| x > 0.0)?;
        }
        let sample_every = ((s.sample_interval / dt).round() as u64).max(1);
        let settings = ImpactSettings {
            velocity,
            gap,
            time_step: dt,
            sample_every,
            dump_every: s.dump_every,
            checkpoint_every: s.checkpoint_every,
            stopping,
            viscous_integration: s.viscous_integration,
            cg_tolerance: sim.cg_tolerance(),
        };
        let (initial_bonds, _) = bonds_and_wall_contacts(&sim);
        let incident = crate::analysis::kinetic_energy(&sim.particles);
        let initial_energy = crate::impact::guard::tracked_energy(&sim);
        let ck = ImpactCheckpoint {
            version: IMPACT_CHECKPOINT_VERSION,
            settings,
            kind: agg.kind,
            config: sim.config().clone(),
            state: sim.state(),
            initial_bonds,
            incident_kinetic_energy: incident,
            samples: Vec::new(),
            rows: Vec::new(),
            sample_count: 0,
            liquid_content: agg.liquid_content,
            scene: scene.to_toml(),
            provenance: Provenance::default(),
            initial_energy,
            max_energy_gain: 0.0,
            forced_time_step: None,
            finished: None,
            cg_memory: Vec::new(),
        };
        let mut impact = Impact { analysis, sim, ck };
        // After the first force evaluation, as `capdem impact --cg-tolerance` always did.
        if s.cg_tolerance != impact.sim.cg_tolerance() {
            impact.set_cg_tolerance(s.cg_tolerance)?;
        }
        Ok(impact)
    }

    /// Continues from a checkpoint.
    pub fn resume(ck: ImpactCheckpoint) -> Result<Self, InputError> {
        validate_checkpoint(&ck)?;
        let mut sim = Simulation::restore(ck.config.clone(), ck.state.clone())?;
        sim.restore_viscous_integration(ck.settings.viscous_integration);
        sim.set_cg_tolerance(ck.settings.cg_tolerance)?;
        sim.set_cg_memory(&ck.cg_memory);
        Ok(Impact {
            analysis: AnalysisSettings::for_materials(ck.kind, &ck.config.materials),
            sim,
            ck,
        })
    }

    /// The stopping rule's judgement of the samples so far, criterion by criterion.
    pub fn assessment(&self) -> crate::impact::stopping::Assessment {
        self.ck
            .settings
            .stopping
            .assess(&self.ck.samples, self.ck.incident_kinetic_energy)
    }

    /// `summary` as summary.json writes it: the analysis, how the stopping rule judged the
    /// last sample (`stopping`: the verdict and every criterion), the digest of the run's
    /// scene, where the run came from, and a forced time step if there was one.
    pub fn summary_json(&self, summary: &crate::analysis::Summary) -> serde_json::Result<String> {
        let mut v = serde_json::to_value(summary)?;
        v["stopping"] = serde_json::to_value(self.assessment())?;
        v["scene_digest"] = format!("{:016x}", checkpoint::fnv1a(self.ck.scene.as_bytes())).into();
        v["provenance"] = serde_json::to_value(&self.ck.provenance)?;
        if let Some(f) = self.ck.forced_time_step {
            v["forced_time_step"] = serde_json::json!({
                "time_step_s": f.time_step,
                "stable_estimate_s": f.stable_estimate,
            });
        }
        serde_json::to_string_pretty(&v)
    }

    /// Refuses a time step above the engine's stable estimate at the start (2√(m*/k) and
    /// 2m*/c of the contacts and of an impact at the current speed,
    /// [`Simulation::stable_time_step_estimate`]) unless `force`; a forced one is recorded.
    pub fn check_time_step(&mut self, force: bool) -> Result<(), InputError> {
        let dt = self.sim.time_step();
        let stable = self.sim.stable_time_step_estimate();
        if dt <= stable {
            return Ok(());
        }
        if !force {
            return Err(InputError::out_of_range(
                "--time-step",
                dt,
                format!(
                    "(0, {stable:e}] s, the engine's stable estimate for this agglomerate at this \
                     speed (--force-time-step runs it anyway, recorded in summary.json)"
                ),
            ));
        }
        self.ck.forced_time_step = Some(ForcedTimeStep {
            time_step: dt,
            stable_estimate: stable,
        });
        Ok(())
    }

    /// The impact's settings.
    pub fn settings(&self) -> &ImpactSettings {
        &self.ck.settings
    }

    /// Sets the conjugate-gradient tolerance of the implicit viscous solve (kept in the
    /// checkpoint). Call before running: the forces at the start were solved with the default.
    pub fn set_cg_tolerance(&mut self, tolerance: f64) -> Result<(), InputError> {
        self.sim.set_cg_tolerance(tolerance)?;
        self.ck.settings.cg_tolerance = tolerance;
        Ok(())
    }

    /// Analysis of the current state.
    pub fn analyse_now(&self) -> (Analysis, Vec<(u32, u32)>, Vec<u32>) {
        let (bonds, wall) = bonds_and_wall_contacts(&self.sim);
        let input = AnalysisInput {
            particles: &self.sim.particles,
            bonds: &bonds,
            initial_bonds: &self.ck.initial_bonds,
            wall_contacts: &wall,
            incident_kinetic_energy: Some(self.ck.incident_kinetic_energy),
        };
        let a = analyse(&input, &self.analysis).expect("engine state is always analysable");
        (a, bonds, wall)
    }

    /// The dump view's metadata.
    pub fn meta(&self) -> DumpMeta {
        DumpMeta {
            model: Some(self.ck.kind),
            incident_kinetic_energy: Some(self.ck.incident_kinetic_energy),
            wall_normal: Some(Vec3::z()),
            wall_point: Some(Vec3::zeros()),
        }
    }

    /// Calls `f` with the dump view of the current state and its wall contacts (what both
    /// [`Self::dump_bytes`] and [`Self::write_dumps`] format).
    fn with_dump_view<R>(&self, analysis: &Analysis, f: impl FnOnce(&DumpView, &[u32]) -> R) -> R {
        let (bonds, wall) = bonds_and_wall_contacts(&self.sim);
        let meta = self.meta();
        let view = DumpView {
            timestep: self.sim.steps(),
            time: Some(self.sim.time()),
            particles: &self.sim.particles,
            fragment: Some(&analysis.clustering.label),
            wall_contacts: &wall,
            bonds: &bonds,
            initial_bonds: &self.ck.initial_bonds,
            meta: &meta,
        };
        f(&view, &wall)
    }

    /// Bytes of one dump pair (text and VTK) of the current state, as [`Self::write_dumps`]
    /// would write them.
    pub fn dump_bytes(&self, analysis: &Analysis) -> usize {
        self.with_dump_view(analysis, |view, wall| {
            let vtk = crate::io::vtk::format_vtk(
                &self.sim.particles,
                Some(&analysis.clustering.label),
                wall,
                "capdem impact",
            );
            crate::io::dump::format_dump(view).len() + vtk.len()
        })
    }

    /// Writes a LAMMPS-style dump and a VTK file of the current state into `dir`.
    pub fn write_dumps(&self, dir: &Path, analysis: &Analysis) -> std::io::Result<()> {
        self.with_dump_view(analysis, |view, wall| {
            let name = format!("dump.{:010}", self.sim.steps());
            write_dump(&dir.join(format!("{name}.txt")), view)?;
            write_vtk(
                &dir.join(format!("{name}.vtk")),
                &self.sim.particles,
                Some(&analysis.clustering.label),
                wall,
                "capdem impact",
            )
        })
    }

    /// The energy guard on the current state, whose tracked energy is `energy` \[J\]: records
    /// the gain, errors beyond the tolerance.
    fn check_energy(&mut self, energy: f64) -> Result<(), GuardError> {
        use crate::impact::guard::ENERGY_GAIN_TOLERANCE;
        let gain = (energy - self.ck.initial_energy) / self.ck.incident_kinetic_energy;
        self.ck.max_energy_gain = self.ck.max_energy_gain.max(gain);
        if gain > ENERGY_GAIN_TOLERANCE || gain.is_nan() {
            return Err(GuardError::EnergyGain {
                step: self.sim.steps(),
                time: self.sim.time(),
                gain,
                tolerance: ENERGY_GAIN_TOLERANCE,
                time_step: self.sim.time_step(),
                stable_time_step: self.sim.stable_time_step_estimate(),
            });
        }
        Ok(())
    }

    /// The energy guard, then one sample (analysis, time-series row) and its verdict. The
    /// guard's energy sum and the analysis run side by side (two pool threads where there
    /// are; each is the same whichever thread runs it).
    fn guard_and_sample(&mut self) -> Result<(Verdict, Analysis, Vec<u32>), GuardError> {
        let (energy, (a, _, wall)) = rayon::join(
            || crate::impact::guard::tracked_energy(&self.sim),
            || self.analyse_now(),
        );
        self.check_energy(energy)?;
        let s = &a.summary;
        self.ck.samples.push(Sample {
            time: self.sim.time(),
            capture_ratio: s.capture_ratio,
            damage_ratio: s.damage_ratio.unwrap_or(0.0),
            kinetic_energy: self.sim.kinetic_energy(),
            fragmented_fraction: s.fragmented_particles as f64 / s.particles.max(1) as f64,
        });
        self.ck.rows.push(s.csv_row(self.sim.time()));
        self.ck.sample_count += 1;
        let verdict = self
            .ck
            .settings
            .stopping
            .verdict(&self.ck.samples, self.ck.incident_kinetic_energy);
        Ok((verdict, a, wall))
    }

    /// Runs to the verdict. `dir`: where dumps and checkpoints go (None: nowhere).
    /// `stop_after_samples`: stop (as if interrupted) after this many samples in total.
    /// `progress` gets (time, steps) after every sample.
    pub fn run(
        &mut self,
        dir: Option<&Path>,
        stop_after_samples: Option<u64>,
        mut progress: impl FnMut(&Simulation),
    ) -> Result<Option<ImpactOutcome>, ImpactError> {
        // The runaway speed: what the step resolves, relative to the incident speed (the
        // engine's fixed 100 m/s refused a valid 99.9 m/s impact).
        let cap = crate::impact::guard::resolved_speed(&self.sim, self.ck.settings.velocity);
        self.sim.set_max_speed(cap);
        if self.ck.sample_count == 0 {
            let (_, a, _) = self.guard_and_sample()?;
            if let Some(dir) = dir {
                self.write_dumps(dir, &a)
                    .map_err(ImpactError::io("write dumps into", dir))?;
            }
        }
        loop {
            if stop_after_samples.is_some_and(|k| self.ck.sample_count >= k) {
                return Ok(None);
            }
            self.sim.run(self.ck.settings.sample_every)?;
            let (verdict, a, wall) = self.guard_and_sample()?;
            progress(&self.sim);
            let k = self.ck.sample_count;
            let st = self.ck.settings;
            if let Some(dir) = dir {
                if verdict != Verdict::Continue || (st.dump_every > 0 && k % st.dump_every == 0) {
                    self.write_dumps(dir, &a)
                        .map_err(ImpactError::io("write dumps into", dir))?;
                }
                if st.checkpoint_every > 0 && k % st.checkpoint_every == 0 {
                    self.save_checkpoint(&checkpoint_path(dir))?;
                    let series = dir.join(SERIES_FILE);
                    self.write_series(&series)
                        .map_err(ImpactError::io("write", &series))?;
                }
            }
            if verdict != Verdict::Continue {
                return Ok(Some(ImpactOutcome {
                    verdict,
                    analysis: a,
                    wall_contacts: wall,
                }));
            }
        }
    }

    /// Writes the final picture (two views, coloured by DBSCAN fragment) with `title`.
    pub fn write_picture(
        &self,
        path: &Path,
        outcome: &ImpactOutcome,
        title: String,
    ) -> Result<(), String> {
        let opts = crate::io::picture::PictureOptions {
            wall_normal: Vec3::z(),
            wall_point: Some(Vec3::zeros()),
            title,
            ..crate::io::picture::PictureOptions::default()
        };
        crate::io::picture::write_svg(
            path,
            &self.sim.particles,
            &outcome.analysis.clustering.label,
            &opts,
        )
    }

    /// Saves the checkpoint (atomically).
    pub fn save_checkpoint(&mut self, path: &Path) -> Result<(), checkpoint::CheckpointError> {
        self.ck.state = self.sim.state();
        self.ck.cg_memory.clear();
        self.ck.cg_memory.extend_from_slice(self.sim.cg_memory());
        checkpoint::save(path, &self.ck)
    }

    /// Writes the time series CSV (atomically).
    pub fn write_series(&self, path: &Path) -> std::io::Result<()> {
        let mut text = String::from(CSV_HEADER);
        text.push('\n');
        for r in &self.ck.rows {
            text.push_str(r);
            text.push('\n');
        }
        crate::io::atomic::write_atomic(path, text.as_bytes())
    }
}

/// Why a saved agglomerate or impact checkpoint was refused.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read or decoded.
    #[error(transparent)]
    Checkpoint(#[from] checkpoint::CheckpointError),
    /// The file is a capdem file of another kind.
    #[error("{path} is {found}, but {expected} is needed here{hint}")]
    WrongKind {
        /// The file.
        path: PathBuf,
        /// What it is.
        found: String,
        /// What was needed.
        expected: String,
        /// What to run instead (empty, or starting with "; ").
        hint: String,
    },
    /// The file decoded, but its content is inconsistent or out of range.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What was refused.
        source: InputError,
    },
}

impl LoadError {
    fn invalid(path: &Path) -> impl FnOnce(InputError) -> LoadError + '_ {
        move |source| LoadError::Invalid {
            path: path.into(),
            source,
        }
    }
}

/// Checks a decoded agglomerate (issue 18: a checksum-valid file with an array one element
/// short panicked in the engine): version, kind and law agree, liquid content, time step,
/// materials, and the state ([`SimulationState::validate`]).
pub fn validate_agglomerate(a: &AgglomerateFile) -> Result<(), InputError> {
    a.check_version()?;
    a.materials.validate()?;
    check("agglomerate.time_step", a.time_step, "(0, inf) s", |t| {
        t > 0.0
    })?;
    check(
        "agglomerate.liquid_content",
        a.liquid_content,
        "[0, 0.1] (0 for dry)",
        |x| (0.0..=0.1).contains(&x),
    )?;
    let wet = a.kind == BondKind::Wet;
    if wet != a.law.wet() || wet != (a.liquid_content > 0.0) {
        return Err(InputError::Malformed {
            field: "agglomerate.kind".into(),
            message: format!(
                "kind {} with law {} and liquid content {}: they disagree",
                a.kind,
                a.law.name(),
                a.liquid_content
            ),
        });
    }
    a.state.validate(&a.materials)?;
    // Where the particles may be: inside twice the insertion sphere about their centre of
    // mass (formation inserts them in that sphere and pulls them to its centre, thesis
    // 3.3.3), and that sphere at most what `capdem form`'s insertion grid allows. Bounds the
    // characterisation's grids (issue 18 fuzzing: a far particle asked for 1e14 bytes).
    let p = &a.state.particles;
    let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
    let limit = 0.5 * crate::agglomerate::formation::MAX_INSERTION_CELLS.cbrt() * 2.0 * r_max;
    check(
        "agglomerate.insertion_radius",
        a.insertion_radius,
        &format!("(0, {limit:e}] m (the insertion grid's bound)"),
        |r| r > 0.0 && r <= limit,
    )?;
    let mass = p.total_mass();
    let centre: crate::state::Vec3 = (0..p.len())
        .map(|i| p.mass[i] * p.position[i])
        .sum::<crate::state::Vec3>()
        / mass;
    for i in 0..p.len() {
        check(
            &format!("particles[{i}].position: distance to the centre of mass"),
            (p.position[i] - centre).norm(),
            &format!(
                "[0, {:e}] m (twice the insertion radius)",
                2.0 * a.insertion_radius
            ),
            |d| d <= 2.0 * a.insertion_radius,
        )?;
    }
    Ok(())
}

/// Checks a decoded impact checkpoint: the state, and the run loop's settings and records.
pub fn validate_checkpoint(ck: &ImpactCheckpoint) -> Result<(), InputError> {
    if ck.version != IMPACT_CHECKPOINT_VERSION {
        return Err(InputError::Malformed {
            field: "checkpoint.version".into(),
            message: format!(
                "impact checkpoint version {}, this capdem reads {}",
                ck.version, IMPACT_CHECKPOINT_VERSION
            ),
        });
    }
    ck.config.materials.validate()?;
    ck.state.validate(&ck.config.materials)?;
    let n = ck.state.particles.len();
    let st = &ck.settings;
    check(
        "checkpoint.settings.velocity",
        st.velocity,
        "(0, 100) m/s",
        |v| v > 0.0 && v < 100.0,
    )?;
    check(
        "checkpoint.settings.time_step",
        st.time_step,
        "(0, inf) s",
        |t| t > 0.0 && t == ck.config.time_step,
    )?;
    check(
        "checkpoint.settings.sample_every",
        st.sample_every as f64,
        "[1, 1e9] steps",
        |k| (1.0..=1e9).contains(&k),
    )?;
    let rule = &st.stopping;
    for (name, v) in [
        ("min_time", rule.min_time),
        ("window", rule.window),
        ("ratio_tolerance", rule.ratio_tolerance),
        ("kinetic_fraction", rule.kinetic_fraction),
        ("max_time", rule.max_time),
    ] {
        check(
            &format!("checkpoint.settings.stopping.{name}"),
            v,
            "[0, inf)",
            |x| x >= 0.0,
        )?;
    }
    check(
        "checkpoint.incident_kinetic_energy",
        ck.incident_kinetic_energy,
        "(0, inf) J",
        |e| e > 0.0,
    )?;
    for (k, &(i, j)) in ck.initial_bonds.iter().enumerate() {
        if i >= j || j as usize >= n {
            return Err(InputError::Malformed {
                field: format!("checkpoint.initial_bonds[{k}]"),
                message: format!("({i}, {j}): ids must satisfy i < j < {n}"),
            });
        }
    }
    if ck.samples.len() as u64 != ck.sample_count || ck.rows.len() != ck.samples.len() {
        return Err(InputError::Malformed {
            field: "checkpoint.samples".into(),
            message: format!(
                "{} samples, {} rows, sample count {}: they must agree",
                ck.samples.len(),
                ck.rows.len(),
                ck.sample_count
            ),
        });
    }
    for (k, s) in ck.samples.iter().enumerate() {
        for (name, v) in [
            ("time", s.time),
            ("capture_ratio", s.capture_ratio),
            ("damage_ratio", s.damage_ratio),
            ("kinetic_energy", s.kinetic_energy),
        ] {
            check(
                &format!("checkpoint.samples[{k}].{name}"),
                v,
                "finite",
                |_| true,
            )?;
        }
    }
    let memory = &ck.cg_memory;
    if !memory.is_empty() && memory.len() != n {
        return Err(InputError::Malformed {
            field: "checkpoint.cg_memory".into(),
            message: format!(
                "holds {} vectors for {n} particles (expected none or one a particle)",
                memory.len()
            ),
        });
    }
    if memory.iter().flatten().any(|c| !c.is_finite()) {
        return Err(InputError::Malformed {
            field: "checkpoint.cg_memory".into(),
            message: "holds a non-finite vector".into(),
        });
    }
    Ok(())
}

/// The head every capdem state file starts with.
fn file_version(path: &Path, bytes: &[u8]) -> Result<u32, LoadError> {
    #[derive(Deserialize)]
    struct Head {
        version: u32,
    }
    let head: Head = checkpoint::decode(path, bytes)?;
    Ok(head.version)
}

fn read(path: &Path) -> Result<Vec<u8>, LoadError> {
    std::fs::read(path).map_err(|source| {
        LoadError::Checkpoint(checkpoint::CheckpointError::Io {
            path: path.into(),
            source,
        })
    })
}

/// Loads and validates an agglomerate (from `capdem form` or `capdem wet`); an impact
/// checkpoint is refused by name, not by a decoder message.
pub fn load_agglomerate(path: &Path) -> Result<AgglomerateFile, LoadError> {
    decode_agglomerate(path, &read(path)?)
}

/// [`load_agglomerate`] of bytes already read; `path` names them in errors.
pub fn decode_agglomerate(path: &Path, bytes: &[u8]) -> Result<AgglomerateFile, LoadError> {
    if file_version(path, bytes)? == IMPACT_CHECKPOINT_VERSION {
        return Err(LoadError::WrongKind {
            path: path.into(),
            found: "an impact checkpoint (from capdem impact)".into(),
            expected: "an agglomerate (from capdem form or capdem wet)".into(),
            hint: "; to continue that impact use `capdem impact --resume --output DIR`".into(),
        });
    }
    let a = AgglomerateFile::decode(path, bytes)?;
    validate_agglomerate(&a).map_err(LoadError::invalid(path))?;
    Ok(a)
}

/// [`load_agglomerate`], refusing an agglomerate of the other kind (a wet one where a dry
/// one is needed, and the reverse).
pub fn load_agglomerate_of(path: &Path, kind: BondKind) -> Result<AgglomerateFile, LoadError> {
    let a = load_agglomerate(path)?;
    if a.kind != kind {
        return Err(LoadError::WrongKind {
            path: path.into(),
            found: format!(
                "a {} agglomerate (liquid content {})",
                a.kind, a.liquid_content
            ),
            expected: format!("a {kind} agglomerate"),
            hint: String::new(),
        });
    }
    Ok(a)
}

/// Loads and validates an impact checkpoint; an agglomerate is refused by name.
pub fn load_checkpoint(path: &Path) -> Result<ImpactCheckpoint, LoadError> {
    decode_checkpoint(path, &read(path)?)
}

/// [`load_checkpoint`] of bytes already read; `path` names them in errors.
pub fn decode_checkpoint(path: &Path, bytes: &[u8]) -> Result<ImpactCheckpoint, LoadError> {
    let version = file_version(path, bytes)?;
    // Agglomerate files are numbered from 1, impact checkpoints from 1001.
    if version <= crate::agglomerate::formation::AGGLOMERATE_FILE_VERSION {
        return Err(LoadError::WrongKind {
            path: path.into(),
            found: "an agglomerate (from capdem form or capdem wet)".into(),
            expected: "an impact checkpoint".into(),
            hint: "; start the impact with `capdem impact FILE --velocity V`".into(),
        });
    }
    let ck: ImpactCheckpoint = checkpoint::decode(path, bytes)?;
    validate_checkpoint(&ck).map_err(LoadError::invalid(path))?;
    Ok(ck)
}

/// What a capdem checkpoint file holds.
#[derive(Debug, Clone)]
pub enum SavedState {
    /// A formed or wetted agglomerate.
    Agglomerate(Box<AgglomerateFile>),
    /// An impact checkpoint.
    Impact(Box<ImpactCheckpoint>),
}

/// Reads an agglomerate file or an impact checkpoint, telling them apart by their version.
pub fn saved_kind(path: &Path) -> Result<SavedState, LoadError> {
    #[derive(Deserialize)]
    struct Head {
        version: u32,
    }
    let head: Head = checkpoint::load(path)?;
    if head.version == IMPACT_CHECKPOINT_VERSION {
        Ok(SavedState::Impact(Box::new(load_checkpoint(path)?)))
    } else {
        Ok(SavedState::Agglomerate(Box::new(load_agglomerate(path)?)))
    }
}

/// The scene `agg` was made with.
pub fn scene_of(agg: &AgglomerateFile) -> Result<Scene, InputError> {
    agg.scene().map_err(|e| InputError::Malformed {
        field: "agglomerate.scene".into(),
        message: e.to_string(),
    })
}

/// Time-series file name inside the output directory.
pub const SERIES_FILE: &str = "timeseries.csv";

/// The checkpoint file inside an output directory.
pub fn checkpoint_path(dir: &Path) -> PathBuf {
    dir.join("checkpoint.ck")
}

/// The law's analysis kind.
pub fn kind_of(law: LawKind) -> BondKind {
    if law.wet() {
        BondKind::Wet
    } else {
        BondKind::Dry
    }
}
