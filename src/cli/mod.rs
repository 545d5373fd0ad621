//! Command-line interface. Each subcommand lives in its own file with its `Args` and `run`.

pub mod analyse;
pub mod crosscheck;
pub mod dt_study;
pub mod form;
pub mod impact;
pub mod reproduce;
pub mod scene;
pub mod sweep;
pub mod verify;
pub mod wet;

use clap::{Parser, Subcommand};

pub mod bridge;
pub mod export;
pub mod tables;

/// capdem: DEM of wet and dry agglomerates impacting a wall, verification-first.
#[derive(Debug, Parser)]
#[command(name = "capdem", version, about)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// capdem's subcommands, each with its `Args` and `run` in the file of its name.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Writes the thesis's printed tables against capdem's values (paper/tables).
    Tables(tables::Args),
    /// Post-impact summary (damage, capture, fragments, Δ, regime) of a saved state.
    Analyse(analyse::Args),
    /// Forms a dry agglomerate (Table 3:3 radii, centripetal force, JKR) and characterises it.
    Form(form::Args),
    /// Wets a dry agglomerate (Hertz + liquid bridges) and runs it to rest.
    Wet(wet::Args),
    /// Throws an agglomerate at the wall and analyses the outcome (thesis 3.4, 3.5).
    Impact(impact::Args),
    /// Runs a verification kit and prints its table.
    Verify(verify::Args),
    /// Time-step study: error against dt, run time, stability (paper/timestep).
    DtStudy(dt_study::Args),
    /// One liquid bridge: exact Young–Laplace force and rupture, closed forms, maps.
    Bridge(bridge::Args),
    /// The regime-map sweep: plan, run (resumable, --shard K/N), collect, figures.
    Sweep(sweep::Args),
    /// Regenerates the paper: verification, golden tables, Young–Laplace maps, impact sweep.
    Reproduce(reproduce::Args),
    /// Writes the benchmark scene for another DEM code (LIGGGHTS data file + input script).
    Export(export::Args),
    /// Scene files: the thesis's (`scene thesis`), the field reference, a file checked.
    Scene(scene::Args),
    /// Runs the same scenes in capdem and in an independent code (LAMMPS) and compares.
    Crosscheck(crosscheck::Args),
}

/// Runs the parsed command; errors are printed by `main`.
pub fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Tables(args) => tables::run(args),
        Command::Analyse(args) => analyse::run(args),
        Command::Verify(args) => verify::run(args),
        Command::DtStudy(args) => dt_study::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Bridge(args) => bridge::run(args),
        Command::Form(args) => form::run(args),
        Command::Wet(args) => wet::run(args),
        Command::Impact(args) => impact::run(args),
        Command::Export(args) => export::run(args),
        Command::Scene(args) => scene::run(args),
        Command::Crosscheck(args) => crosscheck::run(args),
    }
}
