//! `capdem verify contacts`: runs the contact-law verification kit and prints its table.

use crate::verify;

/// Which verification kit to run.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Kit {
    /// Every contact law, two-body, against theory.
    Contacts,
}

/// Arguments of `capdem verify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The kit to run.
    pub kit: Kit,
}

/// Prints the table; fails when any check fails.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.kit {
        Kit::Contacts => {
            let table = verify::contacts();
            print!("{}", crate::report::verification::render(&table));
            let failed = table.iter().filter(|r| !r.passed()).count();
            if failed > 0 {
                return Err(format!("{failed} of {} checks failed", table.len()).into());
            }
            println!("all {} checks passed", table.len());
            Ok(())
        }
    }
}
