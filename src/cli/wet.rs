//! `capdem wet FILE --liquid-content FRACTION --output FILE`: a wet agglomerate from a dry one.

use crate::agglomerate::characterise::characterise;
use crate::agglomerate::formation::AgglomerateFile;
use crate::agglomerate::wet::{WetSettings, wet};
use crate::analysis::{BondKind, BondModel};
use crate::impact::pair_bonds_of_state;
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use clap::Args as ClapArgs;
use std::path::PathBuf;

#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Dry agglomerate file from `capdem form`.
    pub dry: PathBuf,
    /// Liquid volume per particle volume (0.001 = 0.1 %), (0, 0.1].
    #[arg(long, allow_hyphen_values = true)]
    pub liquid_content: f64,
    /// Wet agglomerate file to write.
    #[arg(long)]
    pub output: PathBuf,
    /// Time step [s]; default half the engine's stability estimate (viscous term).
    #[arg(long, allow_hyphen_values = true)]
    pub time_step: Option<f64>,
    /// Liquid viscosity [Pa·s] (default: Table 3:1's 100 mPa·s, as printed; water is 1e-3).
    #[arg(long, allow_hyphen_values = true)]
    pub viscosity: Option<f64>,
    /// Time integration of the viscous damping while wetting (see `capdem impact --help`):
    /// the implicit ones take the Hertz-limited step instead of the viscous one. Measured at
    /// 4000 particles (paper/performance.md): not faster to rest than explicit, which stays
    /// the default.
    #[arg(long, default_value = "explicit", value_parser = crate::cli::impact::parse_integration)]
    pub viscous_integration: crate::engine::ViscousIntegration,
    /// Cap on simulated time [s].
    #[arg(long, default_value_t = 5e-3, allow_hyphen_values = true)]
    pub max_time: f64,
    /// Characterisation JSON (default: OUTPUT with `.json` appended).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Refuse a wetting whose projected step count (--max-time / step) exceeds this.
    #[arg(long, default_value_t = crate::agglomerate::wet::WET_MAX_STEPS)]
    pub max_steps: f64,
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let dry: AgglomerateFile = crate::impact::run::load_agglomerate_of(&args.dry, BondKind::Dry)?;
    let settings = WetSettings {
        time_step: args.time_step,
        max_time: args.max_time,
        viscosity: args.viscosity,
        viscous_integration: args.viscous_integration,
        max_steps: args.max_steps,
        ..WetSettings::new(args.liquid_content)
    };
    let bar = crate::cli::form::spinner();
    let file = wet(&dry, &settings, |t, v| {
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
        &BondModel::thesis(BondKind::Wet),
    );
    print!("{}", c.to_text());
    let report = args
        .report
        .unwrap_or_else(|| PathBuf::from(format!("{}.json", args.output.display())));
    let json = serde_json::json!({ "characterisation": c, "stages": file.stages,
        "time_step_s": file.time_step, "liquid_content": file.liquid_content });
    write_atomic(&report, serde_json::to_string_pretty(&json)?.as_bytes())?;
    if !s.at_rest {
        return Err("wetting hit the time cap before rest".into());
    }
    Ok(())
}
