//! Runs one sweep case: forms (or reuses) its agglomerate, wets it, throws it at the wall.
//!
//! Agglomerates are cached under `DIR/agglomerates/` (checkpoint files, written atomically),
//! one dry per seed and one wet per (seed, liquid content), so every velocity of a seed hits
//! the same agglomerate, as in the thesis. Formation is deterministic, so two shards that
//! race to form the same agglomerate write identical files.

use super::{SweepCase, SweepPlan};
use crate::agglomerate::formation::{AgglomerateFile, FormationSettings, form};
use crate::agglomerate::wet::{WetSettings, wet};
use crate::analysis::Summary;
use crate::impact::run::{Impact, SERIES_FILE};
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use std::path::{Path, PathBuf};

/// Gap between the wall and the agglomerate's lowest surface at the start [m] (the
/// `capdem impact` default).
pub const IMPACT_GAP: f64 = 1e-6;

type BoxError = Box<dyn std::error::Error>;

fn agglomerate_path(dir: &Path, case: &SweepCase) -> PathBuf {
    let name = if case.liquid_content == 0.0 {
        format!("dry_seed{}.agg", case.seed)
    } else {
        format!("wet{}_seed{}.agg", case.liquid_content, case.seed)
    };
    dir.join("agglomerates").join(name)
}

/// The dry agglomerate of `seed`, formed once.
fn dry_agglomerate(dir: &Path, plan: &SweepPlan, seed: u64) -> Result<AgglomerateFile, BoxError> {
    let case = SweepCase {
        id: String::new(),
        liquid_content: 0.0,
        velocity: 0.0,
        seed,
    };
    let path = agglomerate_path(dir, &case);
    if path.is_file() {
        let agg: AgglomerateFile = checkpoint::load(&path)?;
        agg.check_version()?;
        return Ok(agg);
    }
    let settings = FormationSettings {
        particles: plan.particles,
        seed,
        ..FormationSettings::default()
    };
    eprintln!(
        "forming dry agglomerate: {} particles, seed {seed}",
        plan.particles
    );
    let agg = form(&settings, |_, _, _| {})?;
    checkpoint::save(&path, &agg)?;
    Ok(agg)
}

/// The agglomerate a case impacts: dry, or the dry one of its seed wetted.
pub fn agglomerate(
    dir: &Path,
    plan: &SweepPlan,
    case: &SweepCase,
) -> Result<AgglomerateFile, BoxError> {
    let dry = dry_agglomerate(dir, plan, case.seed)?;
    if case.liquid_content == 0.0 {
        return Ok(dry);
    }
    let path = agglomerate_path(dir, case);
    if path.is_file() {
        let agg: AgglomerateFile = checkpoint::load(&path)?;
        agg.check_version()?;
        return Ok(agg);
    }
    eprintln!(
        "wetting seed {} at liquid content {}",
        case.seed, case.liquid_content
    );
    let agg = wet(&dry, &WetSettings::new(case.liquid_content), |_, _| {})?;
    checkpoint::save(&path, &agg)?;
    Ok(agg)
}

/// Runs the impact of one case into `out` (time series, settings, final picture) and
/// returns its summary. The time step and stopping rule are `capdem impact`'s defaults and
/// are written to `out/settings.json`.
pub fn run_case(
    dir: &Path,
    plan: &SweepPlan,
    case: &SweepCase,
    out: &Path,
) -> Result<Summary, BoxError> {
    let agg = agglomerate(dir, plan, case)?;
    let mut impact = Impact::with_integration(
        &agg,
        case.velocity,
        None,
        None,
        IMPACT_GAP,
        plan.viscous_integration,
    )?;
    if let Some(t) = plan.cg_tolerance {
        impact.set_cg_tolerance(t)?;
    }
    impact.ck.settings.dump_every = 0;
    impact.ck.settings.checkpoint_every = 0;
    let settings = serde_json::to_string_pretty(impact.settings())?;
    write_atomic(&out.join("settings.json"), settings.as_bytes())?;
    let clock = std::time::Instant::now();
    let outcome = impact
        .run(None, None, |_| {})?
        .ok_or("impact stopped without a verdict")?;
    impact.write_series(&out.join(SERIES_FILE))?;
    let s = outcome.analysis.summary.clone();
    let title = format!(
        "{}: {} fragmented, {} fragments",
        case.id, s.fragmented_particles, s.fragments
    );
    impact.write_picture(&out.join("final.svg"), &outcome, title)?;
    eprintln!(
        "{}: {:?} after {:.1} µs simulated, {:.1} s wall; {} fragmented",
        case.id,
        outcome.verdict,
        impact.sim.time() * 1e6,
        clock.elapsed().as_secs_f64(),
        s.fragmented_particles
    );
    Ok(s)
}
