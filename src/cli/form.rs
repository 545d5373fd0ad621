//! `capdem form`: forms a dry agglomerate (thesis 3.3.3) and characterises it.

use crate::agglomerate::characterise::characterise;
use crate::agglomerate::formation::form_scene;
use crate::analysis::{BondKind, BondModel};
use crate::impact::pair_bonds_of_state;
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use crate::scene::Scene;
use clap::Args as ClapArgs;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Arguments of `capdem form`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Scene file (materials, size distribution, formation settings, laws); default the
    /// thesis's. The flags below override it; the agglomerate carries the resolved scene.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Number of particles (default the scene's: 4000).
    #[arg(long)]
    pub particles: Option<usize>,
    /// Random seed of the radii and the insertion (default the scene's: 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Agglomerate file to write (a capdem checkpoint).
    #[arg(long)]
    pub output: PathBuf,
    /// Solid volume fraction of the insertion sphere, (0, 0.35] (default the scene's: 0.30).
    #[arg(long)]
    pub insertion_packing: Option<f64>,
    /// Time step [s]; default 1/50 of the eq-61 contact time of the smallest pair at 1 m/s.
    #[arg(long)]
    pub time_step: Option<f64>,
    /// Cap on each stage's simulated time [s] (default the scene's: 0.02).
    #[arg(long)]
    pub max_stage_time: Option<f64>,
    /// Characterisation JSON (default: OUTPUT with `.json` appended).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

impl Args {
    /// The scene with the flags given in its place, and the flags (recorded in the report).
    fn scene(&self) -> Result<(Scene, Vec<String>), Box<dyn std::error::Error>> {
        let mut scene = match &self.scene {
            Some(path) => crate::scene::read(path)?,
            None => Scene::thesis(),
        };
        let f = &mut scene.formation;
        let mut given = Vec::new();
        if let Some(n) = self.particles {
            f.particles = n;
            given.push(format!("--particles {n}"));
        }
        if let Some(seed) = self.seed {
            f.seed = seed;
            given.push(format!("--seed {seed}"));
        }
        if let Some(x) = self.insertion_packing {
            f.insertion_packing = x;
            given.push(format!("--insertion-packing {x}"));
        }
        if let Some(dt) = self.time_step {
            f.time_step = Some(dt);
            given.push(format!("--time-step {dt}"));
        }
        if let Some(t) = self.max_stage_time {
            f.max_stage_time = t;
            given.push(format!("--max-stage-time {t}"));
        }
        Ok((scene, given))
    }
}

pub(crate) fn spinner() -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
            .expect("valid template"),
    );
    bar
}

/// Runs `capdem form` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let (scene, overrides) = args.scene()?;
    let settings = scene.formation_settings()?;
    let bar = spinner();
    let logging = !std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut next_log = 0.0;
    let mut last_stage = String::new();
    let file = form_scene(&scene, |stage, t, v| {
        let msg = format!("{stage}: t = {:.2} µs, max speed {v:.3e} m/s", t * 1e6);
        if logging {
            // Not a terminal (a log file): a line every 100 µs of stage time.
            if stage != last_stage {
                last_stage = stage.to_string();
                next_log = 0.0;
            }
            if t >= next_log {
                eprintln!("{msg}");
                next_log = t + 100e-6;
            }
        }
        bar.set_message(msg);
        bar.tick();
    })?;
    bar.finish_and_clear();
    for s in &file.stages {
        println!(
            "stage {:11} {:9.2} µs  {:8} steps  at rest {}  peak {:.3e} m/s  final {:.3e} m/s  {} bonds  {:.0} s wall",
            s.name,
            s.duration * 1e6,
            s.steps,
            s.at_rest,
            s.peak_speed,
            s.final_max_speed,
            s.bonds,
            s.wall_seconds
        );
    }
    println!(
        "time step {:.4e} s, insertion sphere radius {:.1} µm at packing {}",
        file.time_step,
        file.insertion_radius * 1e6,
        settings.insertion_packing
    );
    checkpoint::save(&args.output, &file)?;
    let bonds = pair_bonds_of_state(&file.state, file.law);
    let c = characterise(
        &file.state.particles,
        &bonds,
        &BondModel::from_materials(BondKind::Dry, &file.materials),
    )
    .map_err(|e| {
        format!(
            "{} is written, but not characterised: {e}",
            args.output.display()
        )
    })?;
    print!("{}", c.to_text());
    let report = args
        .report
        .unwrap_or_else(|| PathBuf::from(format!("{}.json", args.output.display())));
    let json = serde_json::json!({ "characterisation": c, "stages": file.stages,
        "time_step_s": file.time_step, "insertion_radius_m": file.insertion_radius,
        "formation": file.formation, "scene_digest": scene.digest(), "overrides": overrides });
    write_atomic(&report, serde_json::to_string_pretty(&json)?.as_bytes())?;
    for s in &file.stages {
        if !s.at_rest {
            return Err(format!("stage {} hit the time cap before rest", s.name).into());
        }
    }
    Ok(())
}
