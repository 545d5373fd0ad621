//! `capdem sweep plan|run|collect|figures`: the regime-map sweep, resumable and shardable
//! (see [`crate::sweep`]), and its figures ([`crate::sweep::figures`]).

use crate::error::{InputError, check};
use crate::io::atomic::write_atomic;
use crate::report::sweep_figures::write_figures;
pub use crate::sweep::figures::mean_and_spread;
use crate::sweep::figures::{liquid_label, thesis_column};
use crate::sweep::{
    self, CollectedRun, SweepPlan, THESIS_LIQUID_CONTENTS, THESIS_VELOCITIES, Workers, parse_shard,
    runner::{agglomerate, run_case},
};
use clap::{Args as ClapArgs, Subcommand, ValueEnum};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `capdem sweep`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// What to do with the sweep.
    #[command(subcommand)]
    pub action: Action,
}

/// A named grid of runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// 300 particles, dry and 0.1 %, 0.5 / 2 / 5.2 m/s, one seed: minutes.
    Quick,
    /// The thesis's grid: 4000 particles, dry, 0.01 %, 0.1 %, 1 % × 0.5–5.2 m/s, seeds 1–3.
    Thesis,
}

/// `capdem sweep plan|run|collect|figures`.
#[derive(Debug, Subcommand)]
pub enum Action {
    /// Writes DIR/plan.json: the list of runs.
    Plan {
        /// The sweep's folder DIR.
        #[arg(long)]
        output: PathBuf,
        /// The grid the overrides below start from.
        #[arg(long, value_enum, default_value_t = Preset::Quick)]
        preset: Preset,
        /// Overrides the preset's particle count.
        #[arg(long)]
        particles: Option<usize>,
        /// Overrides the preset's seeds (comma separated).
        #[arg(long, value_delimiter = ',')]
        seeds: Option<Vec<u64>>,
        /// Overrides the preset's liquid contents (volume fractions, comma separated; 0 = dry).
        #[arg(long, value_delimiter = ',')]
        liquid_contents: Option<Vec<f64>>,
        /// Overrides the preset's impact velocities [m/s] (comma separated).
        #[arg(long, value_delimiter = ',')]
        velocities: Option<Vec<f64>>,
        /// Viscous damping integration of the wet impacts (see `capdem impact --help`).
        #[arg(long, default_value = "explicit", value_parser = crate::cli::impact::parse_integration)]
        viscous_integration: crate::engine::ViscousIntegration,
        /// Relative residual of the conjugate gradients of implicit_global_iterative, (0, 1e-2]
        /// (default 1e-10; see `capdem impact --help`).
        #[arg(long)]
        cg_tolerance: Option<f64>,
        /// Scene file of every run (materials, laws, conventions, rules); the plan's particle
        /// count, seeds, liquid contents and velocities take the place of the scene's. Written
        /// to DIR/scene.toml, and into each case folder resolved.
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Runs the undone cases of one shard (K/N, 1-based; default all of them).
    Run {
        /// The sweep's folder (holding plan.json).
        dir: PathBuf,
        /// The shard K/N to run: every N-th case from the K-th.
        #[arg(long, default_value = "1/1")]
        shard: String,
        /// Tasks at once (formations, wettings, impacts), sharing the cores; each
        /// agglomerate is made once, before its impacts. 1 (default) runs one task at a time
        /// on all threads. Results do not depend on it.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
    },
    /// Gathers every case's summary into DIR/results.csv, the Table 4:1/4:2 comparisons,
    /// Figs 4:5–4:7 and the regime borders.
    Collect {
        /// The sweep's folder.
        dir: PathBuf,
    },
    /// Figs 4:5–4:7, the regime borders and Tables 4:1/4:2 of one or more sweeps (e.g. a dry
    /// and a wet sweep planned apart), written into OUTPUT; cases not finished yet are left
    /// out and counted in the table's list of sources.
    Figures {
        /// The sweeps' folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Folder to write the figures and tables into.
        #[arg(long)]
        output: PathBuf,
    },
}

/// The plan of a preset.
pub fn preset_plan(preset: Preset) -> SweepPlan {
    match preset {
        Preset::Quick => SweepPlan::grid(300, &[0.0, 1e-3], &[0.5, 2.0, 5.2], &[1]),
        Preset::Thesis => SweepPlan::grid(
            4000,
            &THESIS_LIQUID_CONTENTS,
            &THESIS_VELOCITIES,
            &[1, 2, 3],
        ),
    }
}

/// Runs `capdem sweep` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.action {
        Action::Plan {
            output,
            preset,
            particles,
            seeds,
            liquid_contents,
            velocities,
            viscous_integration,
            cg_tolerance,
            scene,
        } => {
            let mut plan = preset_plan(preset);
            let overridden = particles.is_some()
                || seeds.is_some()
                || liquid_contents.is_some()
                || velocities.is_some();
            if overridden {
                let n = particles.unwrap_or(plan.particles);
                if n < 10 {
                    return Err(
                        InputError::out_of_range("--particles", n as f64, "[10, inf)").into(),
                    );
                }
                for &l in liquid_contents.iter().flatten() {
                    check("--liquid-contents", l, "[0, 0.5]", |l| {
                        (0.0..=0.5).contains(&l)
                    })?;
                }
                for &v in velocities.iter().flatten() {
                    check("--velocities", v, "[0.001, 100] m/s", |v| {
                        (1e-3..=100.0).contains(&v)
                    })?;
                }
                let mut old_liquids: Vec<f64> =
                    plan.cases.iter().map(|c| c.liquid_content).collect();
                old_liquids.dedup();
                let mut old_velocities: Vec<f64> = plan.cases.iter().map(|c| c.velocity).collect();
                old_velocities.sort_by(f64::total_cmp);
                old_velocities.dedup();
                let mut old_seeds: Vec<u64> = plan.cases.iter().map(|c| c.seed).collect();
                old_seeds.sort();
                old_seeds.dedup();
                plan = SweepPlan::grid(
                    n,
                    &liquid_contents.unwrap_or(old_liquids),
                    &velocities.unwrap_or(old_velocities),
                    &seeds.unwrap_or(old_seeds),
                );
            }
            plan.viscous_integration = viscous_integration;
            plan.cg_tolerance = cg_tolerance
                .map(|t| crate::engine::viscous::check_cg_tolerance("--cg-tolerance", t))
                .transpose()?;
            if let Some(path) = &scene {
                let scene = crate::scene::read(path)?;
                plan.scene = Some(scene.to_toml());
                std::fs::create_dir_all(&output)?;
                crate::impact::run::write_scene(&output, &scene.to_toml())?;
            }
            plan.save(&output)?;
            println!(
                "{} runs planned in {}",
                plan.cases.len(),
                output.join("plan.json").display()
            );
            Ok(())
        }
        Action::Run { dir, shard, jobs } => {
            let (k, n) = parse_shard(&shard)?;
            if !(1..=256).contains(&jobs) {
                return Err(InputError::out_of_range("--jobs", jobs as f64, "[1, 256]").into());
            }
            let plan = SweepPlan::load(&dir)?;
            let todo = plan
                .shard(k, n)
                .filter(|c| !sweep::is_done(&dir, c))
                .count();
            eprintln!("shard {k}/{n}: {todo} run(s) to do, {jobs} at once");
            let clock = std::time::Instant::now();
            let workers = if jobs == 1 {
                Workers::SEQUENTIAL
            } else {
                Workers::sharing_cores(jobs)
            };
            let ran = run_all(&dir, &plan, (k, n), workers)?;
            eprintln!(
                "shard {k}/{n}: ran {} in {:.1} s wall",
                ran.len(),
                clock.elapsed().as_secs_f64()
            );
            Ok(())
        }
        Action::Collect { dir } => {
            let plan = SweepPlan::load(&dir)?;
            print!("{}", write_collected(&dir, &plan)?);
            Ok(())
        }
        Action::Figures { dirs, output } => {
            let runs = gather(&dirs)?;
            write_atomic(&output.join("results.csv"), results_csv(&runs).as_bytes())?;
            let table = fragmentation_table(&runs) + &sources_md(&dirs, &runs)?;
            write_atomic(&output.join("tables_4_1_4_2.md"), table.as_bytes())?;
            let report = write_figures(&runs, &output, &invoked_command())?;
            print!("{table}");
            for f in &report.files {
                println!("wrote {}", f.display());
            }
            Ok(())
        }
    }
}

/// Runs the undone cases of a shard with the sweep's own agglomerates and impacts.
pub fn run_all(
    dir: &Path,
    plan: &SweepPlan,
    shard: (usize, usize),
    workers: Workers,
) -> Result<Vec<String>, sweep::SweepError> {
    sweep::run_shard(
        dir,
        plan,
        shard,
        workers,
        |key| {
            agglomerate(dir, plan, key)
                .map(|_| ())
                .map_err(|e| e.to_string())
        },
        |case, out| run_case(dir, plan, case, out).map_err(|e| e.to_string()),
    )
}

/// The command line of this process, as "capdem ARGS".
pub fn invoked_command() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    format!("capdem {}", args.join(" "))
}

/// The sweeps a combined table was gathered from, each with the settings of its wet
/// impacts (the time step of every case is in its settings.json).
fn sources_md(
    dirs: &[PathBuf],
    runs: &[CollectedRun],
) -> Result<String, Box<dyn std::error::Error>> {
    let mut out = format!("\nGathered by `{}` from:\n\n", invoked_command());
    for dir in dirs {
        let plan = SweepPlan::load(dir)?;
        let done = runs
            .iter()
            // Case ids name liquid content, velocity and seed, unique across the sweeps.
            .filter(|r| plan.cases.iter().any(|c| c.id == r.case.id))
            .count();
        let tolerance = plan
            .cg_tolerance
            .unwrap_or(crate::engine::viscous::CG_TOLERANCE);
        let wet = if plan.cases.iter().all(|c| c.liquid_content == 0.0) {
            "dry impacts only".to_string()
        } else if plan.viscous_integration
            == crate::engine::ViscousIntegration::ImplicitGlobalIterative
        {
            format!(
                "wet viscous integration {}, CG tolerance {tolerance:e}",
                plan.viscous_integration.name()
            )
        } else {
            format!(
                "wet viscous integration {}",
                plan.viscous_integration.name()
            )
        };
        out += &format!(
            "- `{}`: {done} of {} cases finished; {} particles; {wet}\n",
            dir.display(),
            plan.cases.len(),
            plan.particles,
        );
    }
    Ok(out)
}

/// The finished runs of several sweeps. Refuses sweeps of different particle counts and a
/// (liquid content, velocity, seed) run twice.
pub fn gather(dirs: &[PathBuf]) -> Result<Vec<CollectedRun>, Box<dyn std::error::Error>> {
    let mut runs: Vec<CollectedRun> = Vec::new();
    let mut particles = None;
    for dir in dirs {
        let plan = SweepPlan::load(dir)?;
        if *particles.get_or_insert(plan.particles) != plan.particles {
            return Err(format!(
                "{}: particles = {}, but {} was planned with {}: sweeps of one figure must share the particle count",
                dir.display(),
                plan.particles,
                dirs[0].display(),
                particles.unwrap_or(0)
            )
            .into());
        }
        // Unfinished cases are left out and counted in the table's source list.
        for run in sweep::collect_finished(dir, &plan)? {
            let same = |r: &CollectedRun| {
                r.case.liquid_content == run.case.liquid_content
                    && r.case.velocity == run.case.velocity
                    && r.case.seed == run.case.seed
            };
            if let Some(other) = runs.iter().find(|r| same(r)) {
                return Err(format!(
                    "{}: case {} repeats case {} of an earlier sweep (same liquid content, velocity and seed)",
                    dir.display(),
                    run.case.id,
                    other.case.id
                )
                .into());
            }
            runs.push(run);
        }
    }
    Ok(runs)
}

/// Collects a finished sweep into DIR/results.csv, DIR/tables_4_1_4_2.md, Figs 4:5–4:7 and the
/// regime borders (see [`write_figures`]); returns the table.
pub fn write_collected(dir: &Path, plan: &SweepPlan) -> Result<String, Box<dyn std::error::Error>> {
    let runs = sweep::collect(dir, plan)?;
    write_atomic(&dir.join("results.csv"), results_csv(&runs).as_bytes())?;
    let table = fragmentation_table(&runs);
    write_atomic(&dir.join("tables_4_1_4_2.md"), table.as_bytes())?;
    write_figures(&runs, dir, &invoked_command())?;
    Ok(table)
}

/// One row per run, in plan order.
pub fn results_csv(runs: &[CollectedRun]) -> String {
    let mut out = String::from(
        "id,liquid_content,velocity_m_per_s,seed,particles,damage_ratio,initial_bonds_broken,capture_ratio,\
         adhesive_force_N_per_g,fragmented_particles,fragmented_percent,fragments,singles_and_binaries,delta,regime\n",
    );
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for r in runs {
        let s = &r.summary;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:?}",
            r.case.id,
            r.case.liquid_content,
            r.case.velocity,
            r.case.seed,
            s.particles,
            opt(s.damage_ratio),
            opt(s.initial_bonds_broken),
            s.capture_ratio,
            s.adhesive_force_n_per_g,
            s.fragmented_particles,
            s.fragmented_percent,
            s.fragments,
            s.singles_and_binaries,
            opt(s.delta),
            s.regime
        );
    }
    out
}

/// "main (inner unit)" as the thesis prints it, without an empty parenthesis.
fn with_parenthesis(main: String, inner: String, unit: &str) -> String {
    if inner.is_empty() {
        main
    } else {
        format!("{main} ({inner}{unit})")
    }
}

/// Tables 4:1 and 4:2: capdem's mean ± spread over seeds beside the thesis's printed value.
pub fn fragmentation_table(runs: &[CollectedRun]) -> String {
    let t41 = crate::golden::data::csv_table("table_4_1_fragmented.csv");
    let t42 = crate::golden::data::csv_table("table_4_2_fragments.csv");
    let printed = |table: &crate::golden::data::CsvTable, velocity: f64, column: &str| -> String {
        table
            .rows
            .iter()
            .find(|row| row["velocity_m_per_s"].parse::<f64>().ok() == Some(velocity))
            .and_then(|row| row.get(column).cloned())
            .unwrap_or_else(|| "not printed".into())
    };
    let mut conditions: Vec<(f64, f64)> = runs
        .iter()
        .map(|r| (r.case.liquid_content, r.case.velocity))
        .collect();
    // Plans run liquid → seed → velocity: sort so each condition is one row, whatever the seeds.
    conditions.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    conditions.dedup();
    let mut out = String::from(
        "# Tables 4:1 and 4:2 regenerated (capdem mean ± sample standard deviation over seeds, n seeds)\n\n\
         | liquid content | velocity [m/s] | n | fragmented particles | fragmented [%] | thesis Table 4:1 | fragments | singles + binaries | thesis Table 4:2 fragments (singles + binaries) |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for (liquid, velocity) in conditions {
        let group: Vec<&CollectedRun> = runs
            .iter()
            .filter(|r| r.case.liquid_content == liquid && r.case.velocity == velocity)
            .collect();
        let stat = |f: fn(&CollectedRun) -> f64| {
            let (m, s) = mean_and_spread(&group.iter().map(|r| f(r)).collect::<Vec<_>>());
            format!("{m:.1} ± {s:.1}")
        };
        let (p41, p42) = match thesis_column(liquid) {
            Some(c) => (
                with_parenthesis(
                    printed(&t41, velocity, c),
                    printed(&t41, velocity, &format!("{c}_percent")),
                    " %",
                ),
                with_parenthesis(
                    printed(&t42, velocity, c),
                    printed(&t42, velocity, &format!("{c}_singles_binaries")),
                    "",
                ),
            ),
            None => ("not in the thesis".into(), "not in the thesis".into()),
        };
        let label = liquid_label(liquid);
        let _ = writeln!(
            out,
            "| {label} | {velocity} | {} | {} | {} | {p41} | {} | {} | {p42} |",
            group.len(),
            stat(|r| r.summary.fragmented_particles as f64),
            stat(|r| r.summary.fragmented_percent),
            stat(|r| r.summary.fragments as f64),
            stat(|r| r.summary.singles_and_binaries as f64),
        );
    }
    out.push_str(
        "\nThesis values as printed in golden/table_4_1_fragmented.csv and golden/table_4_2_fragments.csv \
         (\"-\": none reported, \"*\": not simulated). The thesis ran one 4000-particle agglomerate per condition.\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_is_the_sample_standard_deviation() {
        let (m, s) = mean_and_spread(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((s - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_and_spread(&[7.0]), (7.0, 0.0));
    }

    #[test]
    fn empty_printed_parenthesis_is_omitted() {
        assert_eq!(
            with_parenthesis("1541".into(), "38.5".into(), " %"),
            "1541 (38.5 %)"
        );
        assert_eq!(with_parenthesis("1".into(), String::new(), " %"), "1");
    }

    /// Two seeds in plan order (seed 1 at 1, 2 m/s, then seed 2 at 1, 2 m/s): one row per
    /// (liquid content, velocity), each over both seeds.
    #[test]
    fn fragmentation_table_has_one_row_per_condition_over_seeds() {
        use crate::sweep::figures::testing::{numbers, run};
        let runs = vec![
            run(0.0, 1.0, 1, numbers(2.0, 1.0)),
            run(0.0, 2.0, 1, numbers(30.0, 4.0)),
            run(0.0, 1.0, 2, numbers(4.0, 1.0)),
            run(0.0, 2.0, 2, numbers(50.0, 4.0)),
        ];
        let table = fragmentation_table(&runs);
        let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| dry")).collect();
        assert_eq!(rows.len(), 2, "{table}");
        // 1 m/s: 2 and 4 % → 3.0 ± √2 = 1.4 %; 20 and 40 particles → 30.0 ± 14.1.
        assert!(
            rows[0].starts_with("| dry | 1 | 2 | 30.0 ± 14.1 | 3.0 ± 1.4 |"),
            "{}",
            rows[0]
        );
        assert!(
            rows[1].starts_with("| dry | 2 | 2 | 400.0 ± 141.4 | 40.0 ± 14.1 |"),
            "{}",
            rows[1]
        );
    }

    #[test]
    fn thesis_columns_cover_the_thesis_liquid_contents() {
        for l in THESIS_LIQUID_CONTENTS {
            assert!(thesis_column(l).is_some());
        }
        assert!(thesis_column(0.05).is_none());
    }
}
