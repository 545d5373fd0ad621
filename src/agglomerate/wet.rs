//! Wet agglomerates (thesis 3.3.3): restart from a dry one at rest with Hertz contacts and
//! pendular liquid bridges (`LawKind::WetHertzBridge`), at a liquid content α_s (a volume
//! fraction of each particle: 0.001 = 0.1 %), and run to rest.
//!
//! The restart keeps positions and drops the velocities (the dry state is at rest, below 1 mm/s)
//! and the JKR contact history: Hertz contacts start fresh from the geometry, and bridges form
//! on every touching pair (overlap ≥ 0) when the liquid is given
//! ([`Simulation::set_liquid_content`]).
//!
//! # Time step
//! The viscous bridge force limits the step (docs/model.md §3.6: m*/c ≈ 0.7 ns for 11 µm at
//! 0.1 Pa·s): the default is half the engine's stability estimate
//! ([`Simulation::stable_time_step_estimate`], which holds 2m*/c and the Hertz bound), so a
//! velocity-Verlet step stays well inside its stability region. With an implicit viscous
//! treatment ([`WetSettings::viscous_integration`]) the estimate drops the viscous term and
//! the step is contact-limited (41 ns against 0.67 ns at 4000 particles; paper/performance.md).

use super::StageError;
use crate::agglomerate::formation::{AgglomerateFile, RestCriterion, StageReport, run_to_rest};
use crate::analysis::BondKind;
use crate::engine::{SimConfig, Simulation, ViscousIntegration};
use crate::error::{InputError, check};
use crate::scene::Scene;
use crate::state::Vec3;

pub use crate::scene::protocol::WET_STEP_FRACTION;

/// Wetting settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WetSettings {
    /// α_s, liquid volume per particle volume.
    pub liquid_content: f64,
    /// `None`: [`WET_STEP_FRACTION`] × the engine's estimate.
    pub time_step: Option<f64>,
    /// When the wetted agglomerate counts as at rest.
    pub rest: RestCriterion,
    /// Cap on simulated time \[s\].
    pub max_time: f64,
    /// Liquid viscosity μ [Pa·s]; `None`: the dry file's (Table 3:1: 0.1).
    pub viscosity: Option<f64>,
    /// Time integration of the viscous damping while wetting (default explicit).
    pub viscous_integration: ViscousIntegration,
    /// Relative residual of the conjugate gradients (`implicit_global_iterative`).
    pub cg_tolerance: f64,
    /// Bound on the projected steps, max_time / dt (refused above).
    pub max_steps: f64,
}

/// Default [`WetSettings::max_steps`]. Basis: the committed wettings project at most 7.5e6
/// steps (cap 5 ms at dt 0.67 ns, paper/sweep); 1e8 leaves a factor 13.
pub const WET_MAX_STEPS: f64 = 1e8;

impl WetSettings {
    /// The defaults (the scene's `[wetting]`) at liquid content α_s.
    pub fn new(liquid_content: f64) -> Self {
        let w = crate::scene::WettingSpec::default();
        WetSettings {
            liquid_content,
            time_step: w.time_step,
            rest: w.rest,
            max_time: w.max_time,
            viscosity: None,
            viscous_integration: w.viscous_integration,
            cg_tolerance: w.cg_tolerance,
            max_steps: WET_MAX_STEPS,
        }
    }
}

impl WetSettings {
    /// Puts these settings into `scene` (`[wetting]`, and the viscosity into `[liquid]`).
    pub fn apply_to(&self, scene: &mut Scene) {
        let w = &mut scene.wetting;
        w.liquid_content = Some(self.liquid_content);
        w.time_step = self.time_step;
        w.max_time = self.max_time;
        w.viscous_integration = self.viscous_integration;
        w.cg_tolerance = self.cg_tolerance;
        w.rest = self.rest;
        if let Some(mu) = self.viscosity {
            scene.liquid.viscosity = Some(mu);
        }
    }
}

/// A wet simulation of `dry`'s geometry with `scene`'s materials, wet law, conventions and
/// `[wetting]` settings (no stepping yet).
pub fn wet_simulation_of(dry: &AgglomerateFile, scene: &Scene) -> Result<Simulation, InputError> {
    let w = &scene.wetting;
    let liquid_content = w.liquid_content.ok_or_else(|| InputError::Malformed {
        field: "--liquid-content".into(),
        message: "missing; give the liquid volume per particle volume, (0, 0.1], \
                  or wetting.liquid_content in the scene"
            .into(),
    })?;
    check("--liquid-content", liquid_content, "(0, 0.1]", |x| {
        x > 0.0 && x <= 0.1
    })?;
    if dry.kind != BondKind::Dry {
        return Err(InputError::Malformed {
            field: "agglomerate".into(),
            message: "is already wet: wet a dry agglomerate (from capdem form)".into(),
        });
    }
    let mut particles = dry.state.particles.clone();
    for i in 0..particles.len() {
        particles.velocity[i] = Vec3::zeros();
        particles.angular_velocity[i] = Vec3::zeros();
        particles.liquid[i] = 0.0;
    }
    let law = scene.laws.wet;
    let mut config = SimConfig::new(law, dry.time_step);
    config.conventions = scene.conventions_for(law);
    config.materials = scene.materials();
    check(
        "--viscosity",
        config.materials.liquid.viscosity,
        "[0, inf) Pa s",
        |v| v >= 0.0,
    )?;
    let mut sim = Simulation::new(config, particles)?;
    sim.set_liquid_content(liquid_content)?;
    sim.set_viscous_integration(w.viscous_integration);
    sim.set_cg_tolerance(w.cg_tolerance)?;
    let dt = match w.time_step {
        Some(dt) => check("--time-step", dt, "(0, inf) s", |x| x > 0.0)?,
        None => w.step_fraction * sim.stable_time_step_estimate(),
    };
    sim.set_time_step(dt)?;
    Ok(sim)
}

/// Wets `dry` with its own scene and `settings` in its place, and runs it to rest.
/// `progress` gets (stage time, max speed).
pub fn wet(
    dry: &AgglomerateFile,
    settings: &WetSettings,
    progress: impl FnMut(f64, f64),
) -> Result<AgglomerateFile, StageError> {
    let mut scene = dry.scene()?;
    settings.apply_to(&mut scene);
    wet_scene(dry, &scene, settings.max_steps, progress)
}

/// Wets `dry`'s geometry as `scene` says (materials, wet law and conventions, `[wetting]`) and
/// runs it to rest, refusing first a run projected above `max_steps` steps. The wet file
/// carries `scene`.
pub fn wet_scene(
    dry: &AgglomerateFile,
    scene: &Scene,
    max_steps: f64,
    progress: impl FnMut(f64, f64),
) -> Result<AgglomerateFile, StageError> {
    let scene = &scene.with_geometry_of(&dry.scene()?);
    scene.validate()?;
    let mut sim = wet_simulation_of(dry, scene)?;
    let w = &scene.wetting;
    check("--max-time", w.max_time, "(0, inf) s", |t| t > 0.0)?;
    check("--max-steps", max_steps, "(0, inf)", |x| x > 0.0)?;
    // Bounded before the run (issue 18: --viscosity 1e300 gave a step of 1.4e-310 s).
    let steps = w.max_time / sim.time_step();
    if !(steps <= max_steps) {
        return Err(InputError::Malformed {
            field: "projected steps".into(),
            message: format!(
                "the time cap {:e} s at dt {:e} s projects {steps:.3e} steps, above the bound {:e} \
                 (raise it with --max-steps, shorten --max-time, or check --viscosity and \
                 --time-step)",
                w.max_time,
                sim.time_step(),
                max_steps
            ),
        }
        .into());
    }
    let report: StageReport = run_to_rest(
        &mut sim,
        "wetting",
        w.rest.checked("wetting.rest")?,
        w.max_time,
        crate::agglomerate::formation::Watched::Bonded,
        progress,
    )?;
    crate::agglomerate::formation::stop_all(&mut sim.particles);
    sim.evaluate_forces(false);
    let mut stages = dry.stages.clone();
    stages.push(report);
    Ok(AgglomerateFile {
        kind: BondKind::Wet,
        law: sim.law(),
        liquid_content: scene.wetting.liquid_content.unwrap_or(0.0),
        time_step: sim.time_step(),
        stages,
        state: sim.state(),
        // The wet scene's materials (a --viscosity override included).
        materials: sim.config().materials.clone(),
        conventions: sim.config().conventions,
        scene: scene.to_toml(),
        ..dry.clone()
    })
}
