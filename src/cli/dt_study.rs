//! `capdem dt-study two-body|agglomerate --output DIR`: the time-step study of issue 4
//! (raw CSV, Markdown tables, SVG figures).

use crate::agglomerate::formation::AgglomerateFile;
use crate::analysis::BondKind;
use crate::dt_study::agglomerate::{LadderSettings, study_agglomerate};
use crate::dt_study::two_body::{self, Model};
use crate::impact::run::load_agglomerate_of;
use crate::io::atomic::write_atomic;
use crate::report::{dt_study as report, dt_study_agglomerate as agglomerate_report};
use std::path::PathBuf;

/// Arguments of `capdem dt-study`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which study.
    #[command(subcommand)]
    pub study: Study,
}

/// `capdem dt-study two-body|agglomerate`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Subcommand)]
pub enum Study {
    /// Head-on particle–particle and particle–wall collisions (Hertz, JKR, wet) at
    /// dt = 0.01 ns … until unstable.
    TwoBody {
        /// Output directory.
        #[arg(long, default_value = "paper/timestep")]
        output: PathBuf,
    },
    /// A small agglomerate impact, dry and wet, at the reference dt (and its perturbed twin,
    /// the chaotic noise floor), then a ladder of dts until unstable. The agglomerates come
    /// from `capdem form` and `capdem wet`.
    Agglomerate {
        /// Dry agglomerate file (`capdem form`).
        #[arg(long)]
        dry: PathBuf,
        /// Wet agglomerate file (`capdem wet`).
        #[arg(long)]
        wet: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "paper/timestep")]
        output: PathBuf,
        /// Impact speed [m/s].
        #[arg(long, default_value_t = 3.0)]
        velocity: f64,
        /// Initial gap between the wall and the lowest sphere [m] (as `capdem impact`).
        #[arg(long, default_value_t = 1e-6)]
        gap: f64,
        /// Reference (smallest) time step [ns].
        #[arg(long, default_value_t = 0.1)]
        reference_dt: f64,
        /// Ladder of time steps [ns], run in order until the first unstable one.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "0.2,0.5,0.8,1,2,5,10,20,50,100,200"
        )]
        dts: Vec<f64>,
        /// Simulated time, in units of (gap + R)/V (R: the equivalent radius).
        #[arg(long, default_value_t = 1.5)]
        horizon: f64,
        /// Kinetic-energy samples over the run.
        #[arg(long, default_value_t = 400)]
        samples: usize,
    },
}

fn write(path: PathBuf, text: &str) -> Result<(), Box<dyn std::error::Error>> {
    write_atomic(&path, text.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}

/// Nanoseconds to seconds through decimal text, so that 0.1 ns is the double nearest 1e-10.
fn ns_to_s(ns: f64) -> f64 {
    format!("{ns}e-9")
        .parse()
        .expect("a finite f64 prints as a parsable number")
}

/// Runs `capdem dt-study` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.study {
        Study::Agglomerate {
            dry,
            wet,
            output,
            velocity,
            gap,
            reference_dt,
            dts,
            horizon,
            samples,
        } => {
            crate::error::check("--horizon", horizon, "(0, 100]", |h| h > 0.0 && h <= 100.0)?;
            crate::error::check("--samples", samples as f64, "[1, 1e6]", |n| {
                (1.0..=1e6).contains(&n)
            })?;
            for (k, dt) in std::iter::once(&reference_dt).chain(&dts).enumerate() {
                crate::error::check(&format!("--dts[{k}]"), *dt, "(0, 1e3] ns", |d| {
                    d > 0.0 && d <= 1e3
                })?;
            }
            let settings = LadderSettings {
                velocity,
                gap,
                reference_dt: ns_to_s(reference_dt),
                dts: dts.iter().map(|&d| ns_to_s(d)).collect(),
                horizon,
                samples,
            };
            let start = std::time::Instant::now();
            // The two ladders run on two threads (the build machine has two cores); each run's
            // wall time is its own.
            // Both files are read and checked before either ladder starts: a wet file where
            // the dry one is asked for (or the reverse) is refused, not studied under the
            // wrong label.
            let dry_agg = load_agglomerate_of(&dry, BondKind::Dry)?;
            let wet_agg = load_agglomerate_of(&wet, BondKind::Wet)?;
            let study = |agg: &AgglomerateFile| -> Result<_, String> {
                let label = if agg.liquid_content > 0.0 {
                    format!("wet α_s = {} %", agg.liquid_content * 100.0)
                } else {
                    "dry".to_string()
                };
                study_agglomerate(&label, agg, &settings, |r| {
                    eprintln!(
                        "{label}: dt {} ns: {} capture {:.4} bonds broken {:.4} KE {:.4}, {:.1} s ({:.0} s total)",
                        r.dt * 1e9,
                        r.unstable.as_deref().unwrap_or("stable"),
                        r.end.capture_ratio,
                        r.end.initial_bonds_broken,
                        r.end.kinetic_fraction,
                        r.wall_time,
                        start.elapsed().as_secs_f64()
                    )
                })
                .map_err(|e| e.to_string())
            };
            let (dry_ladder, wet_ladder) = std::thread::scope(|s| {
                let d = s.spawn(|| study(&dry_agg));
                let w = study(&wet_agg);
                (d.join().expect("dry ladder thread"), w)
            });
            let ladders = vec![dry_ladder?, wet_ladder?];
            let command = format!(
                "capdem dt-study agglomerate --dry {} --wet {} --output {} --velocity {velocity} \
                 --gap {gap:e} --reference-dt {reference_dt} --dts {} --horizon {horizon} --samples {samples}",
                dry.display(),
                wet.display(),
                output.display(),
                dts.iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            );
            let setup = format!(
                "Impact at {velocity} m/s from a gap of {gap:e} m (the `capdem impact` setup), every run to \
                 the same simulated time {horizon} (gap + R)/V. Errors: relative for capture ratio (eq 65), \
                 initial bonds broken (eq 64) and damage ratio (eq 63) at the end; the kinetic-energy \
                 history as max |ΔKE(t)| over the incident KE. Unstable: blow-up or KE above 1.05 × incident."
            );
            write(
                output.join("agglomerate.csv"),
                &agglomerate_report::csv(&ladders),
            )?;
            write(
                output.join("agglomerate_kinetic.csv"),
                &agglomerate_report::kinetic_csv(&ladders),
            )?;
            write(
                output.join("agglomerate.md"),
                &agglomerate_report::markdown(&ladders, &setup, &command),
            )?;
            write(
                output.join("agglomerate_work_precision.svg"),
                &agglomerate_report::work_precision_svg(&ladders)?,
            )?;
            for (l, name) in ladders.iter().zip(["dry", "wet"]) {
                write(
                    output.join(format!("agglomerate_kinetic_{name}.svg")),
                    &agglomerate_report::kinetic_svg(l)?,
                )?;
            }
            println!(
                "wrote agglomerate.csv, agglomerate_kinetic.csv, agglomerate.md and 3 figures to {} ({:.0} s)",
                output.display(),
                start.elapsed().as_secs_f64()
            );
        }
        Study::TwoBody { output } => {
            let cases = two_body::cases(&[11e-6, 44e-6], &[0.5, 1.0, 2.0, 3.0, 5.2]);
            let ladder = two_body::ladder();
            let mut results = Vec::new();
            let start = std::time::Instant::now();
            for (k, case) in cases.iter().enumerate() {
                // Stability limit bracketed to 1 %.
                let r = two_body::study_case(case, &ladder, 0.01);
                eprintln!(
                    "[{}/{}] {}: {} runs, stable up to {:?}, {:.1} s",
                    k + 1,
                    cases.len(),
                    case.label(),
                    r.runs.len(),
                    r.stability,
                    start.elapsed().as_secs_f64()
                );
                results.push(r);
            }
            let candidates = report::candidate_runs(&results);
            let command = format!("capdem dt-study two-body --output {}", output.display());
            write(output.join("two_body.csv"), &report::csv(&results))?;
            write(
                output.join("two_body.md"),
                &report::markdown(&results, &candidates, &command),
            )?;
            for model in Model::ALL {
                let svg = report::error_figure(&results, model)?;
                write(
                    output.join(format!("two_body_error_{}.svg", model.label())),
                    &svg,
                )?;
            }
            println!(
                "wrote two_body.csv, two_body.md and 3 figures to {} ({:.1} s)",
                output.display(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
