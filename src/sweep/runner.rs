//! Makes a sweep's agglomerates and runs its impacts.
//!
//! Agglomerates are cached under `DIR/agglomerates/` (checkpoint files, written atomically),
//! one dry per seed and one wet per (seed, liquid content), so every velocity of a seed hits
//! the same agglomerate, as in the thesis. Within one `sweep run` each is made once, before
//! its impacts ([`super::run_shard`]); formation and wetting are deterministic, so separate
//! shards that race to make the same agglomerate write identical files.

use super::{AgglomerateKey, SweepCase, SweepPlan};
use crate::agglomerate::formation::{AgglomerateFile, form_scene};
use crate::agglomerate::wet::{WET_MAX_STEPS, wet_scene};
use crate::impact::run::{Impact, SERIES_FILE, scene_of, write_scene};
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// Why making a sweep's agglomerate or running one of its impacts stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The plan's scene could not be read.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// A cached agglomerate could not be read.
    #[error(transparent)]
    Load(#[from] crate::impact::run::LoadError),
    /// Forming or wetting failed.
    #[error(transparent)]
    Stage(#[from] crate::agglomerate::StageError),
    /// An agglomerate could not be saved.
    #[error(transparent)]
    Checkpoint(#[from] checkpoint::CheckpointError),
    /// A value out of range.
    #[error(transparent)]
    Input(#[from] crate::error::InputError),
    /// The impact run failed.
    #[error(transparent)]
    Impact(#[from] crate::impact::run::ImpactError),
    /// The settings or the summary could not be written as JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// An output could not be written: the path and the system's error.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// The final picture could not be drawn.
    #[error("{0}")]
    Picture(String),
    /// The impact ended without a verdict (cannot happen without a sample limit).
    #[error("impact stopped without a verdict")]
    NoVerdict,
}

/// A `map_err` adapter for a failed write of `path`.
fn write_error(path: PathBuf) -> impl FnOnce(std::io::Error) -> RunError {
    move |source| RunError::Write { path, source }
}

/// The plan's scene (the thesis's if it has none).
pub fn plan_scene(plan: &SweepPlan) -> Result<Scene, RunError> {
    Ok(match &plan.scene {
        Some(text) => Scene::parse(text)?,
        None => Scene::thesis(),
    })
}

fn agglomerate_path(dir: &Path, key: AgglomerateKey) -> PathBuf {
    let name = if key.liquid_content == 0.0 {
        format!("dry_seed{}.agg", key.seed)
    } else {
        format!("wet{}_seed{}.agg", key.liquid_content, key.seed)
    };
    dir.join("agglomerates").join(name)
}

/// The agglomerate of `key`, loaded if it exists, otherwise formed (dry) or wetted from
/// the dry one of its seed, and saved.
pub fn agglomerate(
    dir: &Path,
    plan: &SweepPlan,
    key: AgglomerateKey,
) -> Result<AgglomerateFile, RunError> {
    let path = agglomerate_path(dir, key);
    if path.is_file() {
        return Ok(crate::impact::run::load_agglomerate(&path)?);
    }
    let clock = std::time::Instant::now();
    let agg = match key.source() {
        None => {
            eprintln!("forming the {key}: {} particles", plan.particles);
            let mut scene = plan_scene(plan)?;
            scene.formation.particles = plan.particles;
            scene.formation.seed = key.seed;
            form_scene(&scene, |_, _, _| {})?
        }
        Some(source) => {
            let dry = agglomerate(dir, plan, source)?;
            eprintln!(
                "wetting the {source} at liquid content {}",
                key.liquid_content
            );
            // The dry file's scene (the plan's) with the plan scene's `[wetting]`: its
            // integration, step and rest criterion (the thesis scene's are `capdem wet`'s
            // defaults).
            let mut scene = dry.scene()?;
            scene.wetting = plan_scene(plan)?.wetting;
            scene.wetting.liquid_content = Some(key.liquid_content);
            wet_scene(&dry, &scene, WET_MAX_STEPS, |_, _| {})?
        }
    };
    checkpoint::save(&path, &agg)?;
    eprintln!("{key}: made in {:.1} s wall", clock.elapsed().as_secs_f64());
    Ok(agg)
}

/// Runs the impact of one case into `out` (time series, settings, final picture) and
/// returns its summary.json text ([`Impact::summary_json`]: the summary and the stopping
/// rule's criteria). The time step and stopping rule are `capdem impact`'s defaults and
/// are written to `out/settings.json`.
pub fn run_case(
    dir: &Path,
    plan: &SweepPlan,
    case: &SweepCase,
    out: &Path,
) -> Result<String, RunError> {
    let agg = agglomerate(dir, plan, AgglomerateKey::of(case))?;
    // The agglomerate's scene is the plan's (it was made with it).
    let mut scene = scene_of(&agg)?;
    scene.impact.velocity = Some(case.velocity);
    scene.impact.viscous_integration = plan.viscous_integration;
    let mut impact = Impact::from_scene(&agg, &scene, None)?;
    write_scene(out, &impact.ck.scene)?;
    if let Some(t) = plan.cg_tolerance {
        impact.set_cg_tolerance(t)?;
    }
    impact.ck.settings.dump_every = 0;
    impact.ck.settings.checkpoint_every = 0;
    let settings = serde_json::to_string_pretty(impact.settings())?;
    let settings_path = out.join("settings.json");
    write_atomic(&settings_path, settings.as_bytes()).map_err(write_error(settings_path))?;
    let clock = std::time::Instant::now();
    let outcome = impact.run(None, None, |_| {})?.ok_or(RunError::NoVerdict)?;
    let series = out.join(SERIES_FILE);
    impact.write_series(&series).map_err(write_error(series))?;
    let s = outcome.analysis.summary.clone();
    let title = format!(
        "{}: {} fragmented, {} fragments",
        case.id, s.fragmented_particles, s.fragments
    );
    impact
        .write_picture(&out.join("final.svg"), &outcome, title)
        .map_err(RunError::Picture)?;
    let unmet = impact.assessment().unmet().join(", ");
    eprintln!(
        "{}: {:?}{} after {:.1} µs simulated, {:.1} s wall; {} fragmented",
        case.id,
        outcome.verdict,
        if unmet.is_empty() {
            String::new()
        } else {
            format!(" (still moving: {unmet})")
        },
        impact.sim.time() * 1e6,
        clock.elapsed().as_secs_f64(),
        s.fragmented_particles
    );
    Ok(impact.summary_json(&s)?)
}
