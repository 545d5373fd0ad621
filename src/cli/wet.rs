//! `capdem wet FILE --liquid-content FRACTION --output FILE`: a wet agglomerate from a dry one.

use crate::agglomerate::characterise::characterise;
use crate::agglomerate::formation::AgglomerateFile;
use crate::agglomerate::wet::wet_scene;
use crate::analysis::{BondKind, BondModel};
use crate::impact::pair_bonds_of_state;
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use crate::scene::Scene;
use clap::Args as ClapArgs;
use std::path::PathBuf;

/// Arguments of `capdem wet`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Dry agglomerate file from `capdem form`.
    pub dry: PathBuf,
    /// Scene file whose materials, wet law, conventions and `[wetting]` settings wet the dry
    /// geometry (default: the scene the dry agglomerate was made with). The flags below
    /// override it; the wet agglomerate carries the resolved scene.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Liquid volume per particle volume (0.001 = 0.1 %), (0, 0.1] (or
    /// wetting.liquid_content in the scene).
    #[arg(long, allow_hyphen_values = true)]
    pub liquid_content: Option<f64>,
    /// Wet agglomerate file to write.
    #[arg(long)]
    pub output: PathBuf,
    /// Time step [s]; default half the engine's stability estimate (viscous term).
    #[arg(long, allow_hyphen_values = true)]
    pub time_step: Option<f64>,
    /// Liquid viscosity [Pa·s] (default: the scene's; Table 3:1's 100 mPa·s, as printed;
    /// water is 1e-3).
    #[arg(long, allow_hyphen_values = true)]
    pub viscosity: Option<f64>,
    /// Time integration of the viscous damping while wetting (see `capdem impact --help`):
    /// the implicit ones take the Hertz-limited step instead of the viscous one. Measured at
    /// 4000 particles (paper/performance.md §2, §14): at that step (41 ns) and at 10 ns a
    /// particle on a single bond kept rolling and the wetting did not come to rest within
    /// 1 ms; at 5 and 3 ns it did. Give --time-step 5e-9 or less. Explicit stays the default.
    #[arg(long, value_parser = crate::cli::impact::parse_integration)]
    pub viscous_integration: Option<crate::engine::ViscousIntegration>,
    /// Relative residual of the conjugate gradients of implicit_global_iterative, (0, 1e-2]
    /// (default the scene's, 1e-10).
    #[arg(long)]
    pub cg_tolerance: Option<f64>,
    /// Cap on simulated time [s] (default the scene's: 5e-3).
    #[arg(long)]
    pub max_time: Option<f64>,
    /// Characterisation JSON (default: OUTPUT with `.json` appended).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Refuse a wetting whose projected step count (--max-time / step) exceeds this.
    #[arg(long, default_value_t = crate::agglomerate::wet::WET_MAX_STEPS)]
    pub max_steps: f64,
}

impl Args {
    /// `scene` with the flags given in its place, and the flags (recorded in the report).
    fn override_scene(&self, scene: &mut Scene) -> Vec<String> {
        let w = &mut scene.wetting;
        let mut given = Vec::new();
        if let Some(a) = self.liquid_content {
            w.liquid_content = Some(a);
            given.push(format!("--liquid-content {a}"));
        }
        if let Some(dt) = self.time_step {
            w.time_step = Some(dt);
            given.push(format!("--time-step {dt}"));
        }
        if let Some(v) = self.viscous_integration {
            w.viscous_integration = v;
            given.push(format!("--viscous-integration {}", v.name()));
        }
        if let Some(t) = self.cg_tolerance {
            w.cg_tolerance = t;
            given.push(format!("--cg-tolerance {t}"));
        }
        if let Some(t) = self.max_time {
            w.max_time = t;
            given.push(format!("--max-time {t}"));
        }
        if let Some(mu) = self.viscosity {
            scene.liquid.viscosity = Some(mu);
            given.push(format!("--viscosity {mu}"));
        }
        given
    }
}

/// Runs `capdem wet` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let dry: AgglomerateFile = crate::impact::run::load_agglomerate_of(&args.dry, BondKind::Dry)?;
    let mut scene = match &args.scene {
        Some(path) => crate::scene::read(path)?,
        None => crate::impact::run::scene_of(&dry)?,
    };
    let overrides = args.override_scene(&mut scene);
    let bar = crate::cli::form::spinner();
    let file = wet_scene(&dry, &scene, args.max_steps, |t, v| {
        bar.set_message(format!(
            "wetting: t = {:.2} µs, max speed {v:.3e} m/s",
            t * 1e6
        ));
        bar.tick();
    })?;
    bar.finish_and_clear();
    let s = file.stages.last().expect("wet adds a stage");
    println!(
        "wetting {:.2} µs, {} steps, dt {:.4e} s, at rest {}, {} bonds, {:.0} s wall",
        s.duration * 1e6,
        s.steps,
        file.time_step,
        s.at_rest,
        s.bonds,
        s.wall_seconds
    );
    checkpoint::save(&args.output, &file)?;
    let bonds = pair_bonds_of_state(&file.state, file.law);
    let c = characterise(
        &file.state.particles,
        &bonds,
        &BondModel::from_materials(BondKind::Wet, &file.materials),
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
        "time_step_s": file.time_step, "liquid_content": file.liquid_content,
        "scene_digest": scene.digest(), "overrides": overrides });
    write_atomic(&report, serde_json::to_string_pretty(&json)?.as_bytes())?;
    if !s.at_rest {
        return Err("wetting hit the time cap before rest".into());
    }
    Ok(())
}
