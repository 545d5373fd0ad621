//! `capdem crosscheck lammps two-body|impact`: the same scenes in capdem and in LAMMPS
//! (issue 15; LAMMPS loaded at run time, see `scripts/ensure-lammps.sh`).

use crate::contact::ConventionsPreset;
use crate::reference::two_body;
use clap::{Args as ClapArgs, Subcommand};
use std::path::PathBuf;

/// Arguments of `capdem crosscheck`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// The independent code to compare against.
    #[command(subcommand)]
    pub reference: Reference,
}

/// The independent codes capdem is cross-checked against.
#[derive(Debug, Subcommand)]
pub enum Reference {
    /// LAMMPS's GRANULAR package (pair_style granular, fix wall/gran granular).
    Lammps(LammpsArgs),
}

/// Arguments of `capdem crosscheck lammps`.
#[derive(Debug, ClapArgs)]
pub struct LammpsArgs {
    /// Which cross-check to run.
    #[command(subcommand)]
    pub check: LammpsCheck,
}

/// The LAMMPS cross-checks.
#[derive(Debug, Subcommand)]
pub enum LammpsCheck {
    /// Two particles and particle–wall: restitution, JKR loop, pull-off, sticking, Mindlin,
    /// rolling; capdem against LAMMPS with tolerance and basis.
    TwoBody {
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// Also write the table (Markdown) and the JSON into this directory.
        #[arg(long)]
        output: Option<PathBuf>,
    },
    /// One dry impact in both codes: same initial state, step and end time; both summaries.
    Impact(ImpactArgs),
}

/// Arguments of `capdem crosscheck lammps impact`.
// The doc comments below are also the --help text, where "[s]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct ImpactArgs {
    /// Dry agglomerate file (`capdem form`).
    pub agglomerate: PathBuf,
    /// Impact speed [m/s].
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: f64,
    /// Output directory (both summaries, the LAMMPS input, the final states).
    #[arg(long)]
    pub output: PathBuf,
    /// Radius classes for LAMMPS's per-type damping calibration, [1, 64].
    #[arg(long, default_value_t = 8)]
    pub radius_classes: usize,
    /// End time [s] (default: the time at which capdem's stopping rule ends its run).
    #[arg(long, allow_hyphen_values = true)]
    pub end_time: Option<f64>,
    /// capdem's conventions: the agglomerate's own (`as_stated`), or `lammps_matched`, LAMMPS's
    /// JKR break and friction limit in place of the agglomerate's (a scene's
    /// `[conventions] preset`). LAMMPS's side is the same either way.
    #[arg(long, default_value_t = ConventionsPreset::AsStated)]
    pub conventions: ConventionsPreset,
}

/// Runs `capdem crosscheck`: prints (and with `--output` writes) the two-body table, an error
/// if a row is outside its tolerance; or runs one impact in both codes
/// ([`crate::reference::impact::cross_check_impact`]).
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let Reference::Lammps(l) = args.reference;
    match l.check {
        LammpsCheck::TwoBody { json, output } => {
            let report = two_body::run()?;
            let text = serde_json::to_string_pretty(&report)?;
            let table = two_body::render_markdown(&report);
            if let Some(dir) = output {
                crate::io::atomic::write_atomic(&dir.join("two_body.json"), text.as_bytes())?;
                crate::io::atomic::write_atomic(&dir.join("two_body.md"), table.as_bytes())?;
            }
            if json {
                println!("{text}");
            } else {
                print!("{table}");
            }
            let failed = report.rows.iter().filter(|r| !r.passed()).count();
            if failed > 0 {
                return Err(format!(
                    "{failed} of {} rows outside their tolerance",
                    report.rows.len()
                )
                .into());
            }
            Ok(())
        }
        LammpsCheck::Impact(a) => {
            crate::reference::impact::cross_check_impact(crate::reference::impact::ImpactRequest {
                agglomerate: a.agglomerate,
                velocity: a.velocity,
                output: a.output,
                radius_classes: a.radius_classes,
                end_time: a.end_time,
                conventions: a.conventions,
            })
        }
    }
}
