//! `capdem scene thesis|reference|check`: the thesis's scene file, the field reference, and a
//! scene checked and written out resolved.

use crate::io::atomic::write_atomic;
use crate::scene::{Scene, reference};
use clap::{Args as ClapArgs, Subcommand};
use std::path::PathBuf;

/// Arguments of `capdem scene`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// What to write or check.
    #[command(subcommand)]
    pub command: Command,
}

/// `capdem scene thesis|reference|check`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Writes the thesis's scene, every field with its unit, meaning and source.
    Thesis {
        /// Scene file to write (stdout if absent).
        #[arg(long)]
        output: Option<PathBuf>,
    },
    /// Writes the reference of every scene field (Markdown; docs/scene_reference.md).
    Reference {
        /// Markdown file to write (stdout if absent).
        #[arg(long)]
        output: Option<PathBuf>,
    },
    /// Checks a scene file and prints it with every value resolved, its digest, and what its
    /// materials imply (Tabor numbers, pull-off forces, bond energies, time-step candidates).
    Check {
        /// The scene file.
        scene: PathBuf,
    },
}

fn emit(text: &str, output: Option<PathBuf>) -> Result<(), Box<dyn std::error::Error>> {
    match output {
        Some(path) => write_atomic(&path, text.as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()).into()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Runs `capdem scene` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.command {
        Command::Thesis { output } => emit(&reference::annotated(&Scene::thesis()), output),
        Command::Reference { output } => emit(&reference::markdown(), output),
        Command::Check { scene } => {
            let s = crate::scene::read(&scene)?;
            let text = std::fs::read_to_string(&scene)?;
            Scene::check_text(&text)?;
            print!("{}", s.to_toml());
            eprintln!("{}: valid, digest {}", scene.display(), s.digest());
            eprint!(
                "what its materials imply (contact times at impact.velocity or 1 m/s):\n{}",
                crate::scene::derived::to_text(&crate::scene::derived::derived(&s)?)
            );
            Ok(())
        }
    }
}
