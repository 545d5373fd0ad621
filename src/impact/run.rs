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
pub const IMPACT_CHECKPOINT_VERSION: u32 = 1004;

/// Steps per Hertz contact time for the dry default step.
pub const IMPACT_STEPS_PER_CONTACT: f64 = 50.0;

/// Impact settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpactSettings {
    /// Impact speed along −wall normal [m/s].
    pub velocity: f64,
    /// Initial gap between the wall and the lowest sphere surface [m].
    pub gap: f64,
    pub time_step: f64,
    /// Steps between analysis samples.
    pub sample_every: u64,
    /// Samples between dumps (0: none but the first and last).
    pub dump_every: u64,
    /// Samples between checkpoints (0: none).
    pub checkpoint_every: u64,
    pub stopping: StoppingRule,
    /// Time integration of the viscous lubrication damping (wet laws).
    pub viscous_integration: ViscousIntegration,
    /// Relative residual of the conjugate gradients (`implicit_global_iterative`).
    pub cg_tolerance: f64,
}

/// Default time step [s]: dry, 1/50 of the eq-61 Hertz contact time of the stiffest likely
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
///   incident one;
/// - max_time = 12 (gap + R)/V: spreading on the wall goes on long after the centre arrives
///   (150 particles at 3 m/s settle at 9.5 (gap + R)/V).
pub fn default_stopping(radius: f64, gap: f64, velocity: f64) -> StoppingRule {
    let t = (gap + radius) / velocity;
    StoppingRule {
        min_time: t,
        window: (10e-6f64).max(0.5 * radius / velocity),
        ratio_tolerance: 2e-3,
        kinetic_fraction: 0.01,
        max_time: 12.0 * t,
    }
}

/// All a resumed run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactCheckpoint {
    pub version: u32,
    pub settings: ImpactSettings,
    pub kind: BondKind,
    pub config: SimConfig,
    pub state: SimulationState,
    pub initial_bonds: Vec<(u32, u32)>,
    pub incident_kinetic_energy: f64,
    pub samples: Vec<Sample>,
    /// Time series rows written so far (without header).
    pub rows: Vec<String>,
    /// Samples taken so far.
    pub sample_count: u64,
    pub liquid_content: f64,
    /// The resolved scene of the run, as TOML ([`Scene::to_toml`]).
    pub scene: String,
    /// Where the run came from (recorded in summary.json).
    pub provenance: Provenance,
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
pub fn write_scene(dir: &Path, scene: &str) -> Result<(), Box<dyn std::error::Error>> {
    let scene = Scene::parse(scene)?;
    let path = dir.join(SCENE_FILE);
    crate::io::atomic::write_atomic(&path, crate::scene::reference::annotated(&scene).as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// A running impact.
pub struct Impact {
    pub sim: Simulation,
    pub ck: ImpactCheckpoint,
    analysis: AnalysisSettings,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactOutcome {
    pub verdict: Verdict,
    pub analysis: Analysis,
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
        let radius =
            crate::agglomerate::characterise::characterise(&sim.particles, &[], &analysis.model)
                .equivalent_radius_m;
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
        if ck.version != IMPACT_CHECKPOINT_VERSION {
            return Err(InputError::Malformed {
                field: "checkpoint.version".into(),
                message: format!(
                    "impact checkpoint version {}, this capdem reads {}",
                    ck.version, IMPACT_CHECKPOINT_VERSION
                ),
            });
        }
        let mut sim = Simulation::restore(ck.config.clone(), ck.state.clone())?;
        sim.restore_viscous_integration(ck.settings.viscous_integration);
        sim.set_cg_tolerance(ck.settings.cg_tolerance)?;
        Ok(Impact {
            analysis: AnalysisSettings::for_materials(ck.kind, &ck.config.materials),
            sim,
            ck,
        })
    }

    /// `summary` as summary.json writes it: the analysis, the digest of the run's scene and
    /// where the run came from.
    pub fn summary_json(&self, summary: &crate::analysis::Summary) -> serde_json::Result<String> {
        let mut v = serde_json::to_value(summary)?;
        v["scene_digest"] = format!("{:016x}", checkpoint::fnv1a(self.ck.scene.as_bytes())).into();
        v["provenance"] = serde_json::to_value(&self.ck.provenance)?;
        serde_json::to_string_pretty(&v)
    }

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

    /// Writes a LAMMPS-style dump and a VTK file of the current state into `dir`.
    pub fn write_dumps(&self, dir: &Path, analysis: &Analysis) -> std::io::Result<()> {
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
        let name = format!("dump.{:010}", self.sim.steps());
        write_dump(&dir.join(format!("{name}.txt")), &view)?;
        write_vtk(
            &dir.join(format!("{name}.vtk")),
            &self.sim.particles,
            Some(&analysis.clustering.label),
            &wall,
            "capdem impact",
        )
    }

    /// Takes one sample (analysis, time-series row) and returns the verdict.
    fn sample(&mut self) -> (Verdict, Analysis, Vec<u32>) {
        let (a, _, wall) = self.analyse_now();
        let s = &a.summary;
        self.ck.samples.push(Sample {
            time: self.sim.time(),
            capture_ratio: s.capture_ratio,
            damage_ratio: s.damage_ratio.unwrap_or(0.0),
            kinetic_energy: self.sim.kinetic_energy(),
        });
        self.ck.rows.push(s.csv_row(self.sim.time()));
        self.ck.sample_count += 1;
        let verdict = self
            .ck
            .settings
            .stopping
            .verdict(&self.ck.samples, self.ck.incident_kinetic_energy);
        (verdict, a, wall)
    }

    /// Runs to the verdict. `dir`: where dumps and checkpoints go (None: nowhere).
    /// `stop_after_samples`: stop (as if interrupted) after this many samples in total.
    /// `progress` gets (time, steps) after every sample.
    pub fn run(
        &mut self,
        dir: Option<&Path>,
        stop_after_samples: Option<u64>,
        mut progress: impl FnMut(&Simulation),
    ) -> Result<Option<ImpactOutcome>, Box<dyn std::error::Error>> {
        if self.ck.sample_count == 0 {
            let (_, a, _) = self.sample();
            if let Some(dir) = dir {
                self.write_dumps(dir, &a)?;
            }
        }
        loop {
            if stop_after_samples.is_some_and(|k| self.ck.sample_count >= k) {
                return Ok(None);
            }
            self.sim.run(self.ck.settings.sample_every)?;
            let (verdict, a, wall) = self.sample();
            progress(&self.sim);
            let k = self.ck.sample_count;
            let st = self.ck.settings;
            if let Some(dir) = dir {
                if verdict != Verdict::Continue || (st.dump_every > 0 && k % st.dump_every == 0) {
                    self.write_dumps(dir, &a)?;
                }
                if st.checkpoint_every > 0 && k % st.checkpoint_every == 0 {
                    self.save_checkpoint(&checkpoint_path(dir))?;
                    self.write_series(&dir.join(SERIES_FILE))?;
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

/// What a capdem checkpoint file holds.
#[derive(Debug, Clone)]
pub enum SavedState {
    Agglomerate(Box<AgglomerateFile>),
    Impact(Box<ImpactCheckpoint>),
}

/// Reads an agglomerate file or an impact checkpoint, telling them apart by their version.
pub fn saved_kind(path: &Path) -> Result<SavedState, Box<dyn std::error::Error>> {
    #[derive(Deserialize)]
    struct Head {
        version: u32,
    }
    let head: Head = checkpoint::load(path)?;
    if head.version == IMPACT_CHECKPOINT_VERSION {
        Ok(SavedState::Impact(Box::new(checkpoint::load(path)?)))
    } else {
        let a = AgglomerateFile::load(path)?;
        a.check_version()?;
        Ok(SavedState::Agglomerate(Box::new(a)))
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
