//! `capdem reproduce [--preset quick|thesis] [--output DIR]`: the paper, regenerated.
//!
//! Writes, under DIR: the contact-law verification table, the golden tables (printed against
//! computed), the Young–Laplace accuracy maps, and the impact sweep with Tables 4:1/4:2.
//! `quick` (the default) uses 300-particle agglomerates on a coarse grid and finishes in
//! minutes on two cores; `thesis` runs the thesis's 4000-particle grid with three seeds
//! (hours; resumable: run it again to continue).

use crate::capillary::table::CapillaryTable;
use crate::cli::sweep::{Preset, preset_plan, run_all, write_collected};
use crate::golden::tables::{all_tables, readme};
use crate::io::atomic::write_atomic;
use crate::sweep;
use crate::verify;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `capdem reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep grid: quick (300 particles, minutes) or thesis (4000 particles, hours).
    #[arg(long, value_enum, default_value_t = Preset::Quick)]
    pub preset: Preset,
    /// Output folder (a small paper/).
    #[arg(long, default_value = "reproduction")]
    pub output: PathBuf,
}

/// Runs `capdem reproduce` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let out = &args.output;
    let mut index = format!(
        "# capdem reproduction ({:?} preset)\n\nWritten by `capdem reproduce --preset {} --output {}`.\n\n| part | files | wall time [s] |\n| --- | --- | --- |\n",
        args.preset,
        format!("{:?}", args.preset).to_lowercase(),
        out.display()
    );
    let clock = Instant::now();

    let t = Instant::now();
    let table = verify::contacts();
    write_atomic(
        &out.join("verification_contacts.txt"),
        crate::report::verification::render(&table).as_bytes(),
    )?;
    let failed = table.iter().filter(|r| !r.passed()).count();
    if failed > 0 {
        return Err(format!(
            "contact verification: {failed} of {} checks failed",
            table.len()
        )
        .into());
    }
    let _ = writeln!(
        index,
        "| contact-law verification kit ({} checks, all pass) | verification_contacts.txt | {:.1} |",
        table.len(),
        t.elapsed().as_secs_f64()
    );
    eprintln!("verification kit: {} checks pass", table.len());

    let t = Instant::now();
    let tables = all_tables();
    for tab in &tables {
        write_atomic(
            &out.join("tables").join(format!("{}.md", tab.id)),
            tab.to_markdown().as_bytes(),
        )?;
        write_atomic(
            &out.join("tables").join(format!("{}.csv", tab.id)),
            tab.to_csv().as_bytes(),
        )?;
    }
    write_atomic(&out.join("tables/README.md"), readme(&tables).as_bytes())?;
    let _ = writeln!(
        index,
        "| golden tables, printed against computed | tables/README.md | {:.1} |",
        t.elapsed().as_secs_f64()
    );
    eprintln!("golden tables written");

    let t = Instant::now();
    let yl = out.join("young_laplace");
    let table_path = yl.join("capillary_table.json");
    if args.preset == Preset::Quick && !table_path.exists() {
        // The shipped table (built by `capdem bridge table`); the thesis preset rebuilds it.
        CapillaryTable::builtin().save(&table_path)?;
    }
    crate::report::young_laplace_maps::run(&yl, std::path::Path::new("target/criterion"))?;
    let _ = writeln!(
        index,
        "| Young–Laplace accuracy of the closed forms | young_laplace/README.md | {:.1} |",
        t.elapsed().as_secs_f64()
    );
    eprintln!("Young–Laplace maps written");

    let t = Instant::now();
    let dir = out.join("sweep");
    let plan = if dir.join("plan.json").is_file() {
        sweep::SweepPlan::load(&dir)?
    } else {
        let plan = preset_plan(args.preset);
        plan.save(&dir)?;
        plan
    };
    eprintln!(
        "sweep: {} runs ({} particles)",
        plan.cases.len(),
        plan.particles
    );
    // One task per core: the cases are independent and each is deterministic.
    run_all(&dir, &plan, (1, 1), sweep::Workers::one_per_core())?;
    write_collected(&dir, &plan)?;
    let _ = writeln!(
        index,
        "| impact sweep, {} runs of {} particles, Tables 4:1/4:2, Figs 4:5–4:7, regime borders | sweep/tables_4_1_4_2.md, sweep/results.csv, sweep/fig_4_5.svg, sweep/fig_4_6.svg, sweep/fig_4_7.svg, sweep/regime_borders.md | {:.1} |",
        plan.cases.len(),
        plan.particles,
        t.elapsed().as_secs_f64()
    );
    let _ = writeln!(
        index,
        "\nTotal wall time: {:.1} s.",
        clock.elapsed().as_secs_f64()
    );
    write_atomic(&out.join("README.md"), index.as_bytes())?;
    print!("{index}");
    Ok(())
}
