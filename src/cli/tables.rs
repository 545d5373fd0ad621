//! `capdem tables [--output DIR]`: writes the golden tables (printed against computed) as
//! Markdown and CSV, plus a README listing every disagreement.

use crate::golden::tables::{all_tables, readme};
use crate::io::atomic::write_atomic;
use std::path::PathBuf;

/// Arguments of `capdem tables`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "paper/tables")]
    pub output: PathBuf,
}

/// Runs `capdem tables` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let tables = all_tables();
    for t in &tables {
        write_atomic(
            &args.output.join(format!("{}.md", t.id)),
            t.to_markdown().as_bytes(),
        )?;
        write_atomic(
            &args.output.join(format!("{}.csv", t.id)),
            t.to_csv().as_bytes(),
        )?;
    }
    write_atomic(&args.output.join("README.md"), readme(&tables).as_bytes())?;
    let n: usize = tables.iter().map(|t| t.disagreements().len()).sum();
    println!(
        "wrote {} tables to {} ({n} printed values disagree; see README.md)",
        tables.len(),
        args.output.display()
    );
    Ok(())
}
