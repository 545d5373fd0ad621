//! `capdem bridge`: one liquid bridge, exact (Young–Laplace) or closed form, and the
//! accuracy maps of paper/young_laplace.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args as ClapArgs, Subcommand, ValueEnum};
use serde::Serialize;

use crate::capillary::closed_form as cf;
use crate::capillary::table::{CapillaryTable, TableGrid};
use crate::capillary::young_laplace::{self, BridgeSpec, SolverOptions, Stepper};
use crate::error::{InputError, check};

/// Arguments of `capdem bridge`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// What to compute.
    #[command(subcommand)]
    pub command: BridgeCommand,
}

/// `capdem bridge force|rupture|maps|table`.
#[derive(Debug, Subcommand)]
pub enum BridgeCommand {
    /// Static capillary force of one bridge.
    Force(ForceArgs),
    /// Rupture distance of one bridge.
    Rupture(RuptureArgs),
    /// Regenerates the accuracy maps and the work-precision report (paper/young_laplace).
    Maps(MapsArgs),
    /// Builds (or loads) the tabulated exact law and caches it as JSON.
    Table(TableArgs),
}

/// The two solids.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct Pair {
    /// Radius of sphere 1 [m].
    #[arg(long)]
    pub r1: f64,
    /// Radius of sphere 2 [m].
    #[arg(long, conflicts_with = "wall", required_unless_present = "wall")]
    pub r2: Option<f64>,
    /// Sphere 1 against a flat wall.
    #[arg(long)]
    pub wall: bool,
}

/// The static force law of `capdem bridge force`.
#[derive(Debug, Clone, Copy, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForceModel {
    /// The exact solution, solved now (GSL).
    YoungLaplace,
    /// Rabinovich et al. 2005 (eq 43; eq 33 at a wall).
    Rabinovich,
    /// The tabulated exact law (needs --table).
    Table,
}

/// The rupture law of `capdem bridge rupture`.
#[derive(Debug, Clone, Copy, ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RuptureModel {
    /// The exact fold of the constant-volume family, solved now (GSL).
    YoungLaplace,
    /// Willett et al. 2000 (eq 53 equal spheres, eq 52 otherwise).
    Willett,
    /// Lian et al. 1993 (eq 51).
    Lian,
    /// The tabulated exact fold (needs --table).
    Table,
}

/// GSL ODE stepper of the exact solver.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StepperArg {
    /// Runge–Kutta Prince–Dormand (8, 9).
    Rk8pd,
    /// Runge–Kutta–Fehlberg (4, 5).
    Rkf45,
    /// Implicit fourth-order Runge–Kutta (Gauss).
    Rk4imp,
    /// Implicit Bulirsch–Stoer (Bader–Deuflhard).
    Bsimp,
}

impl From<StepperArg> for Stepper {
    fn from(s: StepperArg) -> Self {
        match s {
            StepperArg::Rk8pd => Stepper::Rk8pd,
            StepperArg::Rkf45 => Stepper::Rkf45,
            StepperArg::Rk4imp => Stepper::Rk4imp,
            StepperArg::Bsimp => Stepper::Bsimp,
        }
    }
}

/// Settings of the exact solver.
#[derive(Debug, ClapArgs)]
pub struct Solver {
    /// ODE tolerance of the exact solver.
    #[arg(long, default_value_t = 1e-10)]
    pub tolerance: f64,
    /// GSL stepper of the exact solver.
    #[arg(long, value_enum, default_value = "rk8pd")]
    pub stepper: StepperArg,
    /// Cached table for --model table.
    #[arg(long, default_value = "paper/young_laplace/capillary_table.json")]
    pub table: PathBuf,
}

/// Arguments of `capdem bridge force`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct ForceArgs {
    /// The two solids.
    #[command(flatten)]
    pub pair: Pair,
    /// Liquid volume [m³].
    #[arg(long)]
    pub volume: f64,
    /// Surface separation [m].
    #[arg(long)]
    pub separation: f64,
    /// Contact angle [degrees].
    #[arg(long)]
    pub contact_angle: f64,
    /// Surface tension [N/m].
    #[arg(long, default_value_t = 0.073)]
    pub surface_tension: f64,
    /// Force law.
    #[arg(long, value_enum, default_value = "young-laplace")]
    pub model: ForceModel,
    /// Settings of the exact solver.
    #[command(flatten)]
    pub solver: Solver,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `capdem bridge rupture`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct RuptureArgs {
    /// The two solids.
    #[command(flatten)]
    pub pair: Pair,
    /// Liquid volume [m³].
    #[arg(long)]
    pub volume: f64,
    /// Contact angle [degrees].
    #[arg(long)]
    pub contact_angle: f64,
    /// Rupture law.
    #[arg(long, value_enum, default_value = "young-laplace")]
    pub model: RuptureModel,
    /// Settings of the exact solver.
    #[command(flatten)]
    pub solver: Solver,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `capdem bridge maps`.
#[derive(Debug, ClapArgs)]
pub struct MapsArgs {
    /// Output folder.
    #[arg(long, default_value = "paper/young_laplace")]
    pub output: PathBuf,
    /// Criterion output folder to read bench medians from (work-precision costs).
    #[arg(long, default_value = "target/criterion")]
    pub criterion: PathBuf,
}

/// Arguments of `capdem bridge table`.
#[derive(Debug, ClapArgs)]
pub struct TableArgs {
    /// Where to cache the table.
    #[arg(long, default_value = "paper/young_laplace/capillary_table.json")]
    pub output: PathBuf,
    /// ODE tolerance of the exact solver.
    #[arg(long, default_value_t = 1e-10)]
    pub tolerance: f64,
}

#[allow(non_snake_case)]
#[derive(Debug, Serialize)]
struct ForceReport {
    model: ForceModel,
    force_N: f64,
    filling_angle_1_rad: Option<f64>,
    filling_angle_2_rad: Option<f64>,
    plate_contact_radius_m: Option<f64>,
    pressure_Pa: Option<f64>,
    force_contact_line_N: Option<f64>,
    gorge_minus_contact_line_rel: Option<f64>,
    volume_enclosed_m3: Option<f64>,
    solve_time_s: f64,
}

#[derive(Debug, Serialize)]
struct RuptureReport {
    model: RuptureModel,
    rupture_distance_m: f64,
    solve_time_s: f64,
}

fn validate_common(
    pair: &Pair,
    volume: f64,
    angle_deg: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    check("r1", pair.r1, "(0, inf) m", |v| v > 0.0)?;
    if let Some(r2) = pair.r2 {
        check("r2", r2, "(0, inf) m", |v| v > 0.0)?;
    }
    check("volume", volume, "(0, inf) m^3", |v| v > 0.0)?;
    check("contact-angle", angle_deg, "[0, 90) degrees", |v| {
        (0.0..90.0).contains(&v)
    })?;
    Ok(())
}

/// The exact solver's domain on the command line: a pendular bridge, V/R³ ≤
/// [`cf::PENDULAR_VOLUME_LIMIT`] with R the capillary radius (eq 45), the limit the closed
/// forms use. Beyond it the liquid wets more than a hemisphere at contact (eq 44) and the
/// neck family the solver follows (module doc of `capillary::young_laplace`) is not the
/// bridge: a sphere far smaller than the liquid (issue 18 fuzzing: --r1 3.53e-11 m with
/// --r2 1e-5 m and --volume 9.75e-25 m³, V/R³ = 2.8e6) panicked in the fold search. The
/// error names --r1 with the radius that this volume needs, or --volume when no --r1 is
/// large enough for the other solid.
fn check_pendular(pair: &Pair, volume: f64) -> Result<(), InputError> {
    let limit = cf::PENDULAR_VOLUME_LIMIT;
    let v_star = volume / cf::capillary_radius(pair.r1, pair.r2).powi(3);
    if v_star <= limit {
        return Ok(());
    }
    let why = format!(
        "volume/R^3 at most {limit} (a pendular bridge: half-filling angle at contact below \
         90°, eq 44; R the capillary radius of eq 45)"
    );
    // R = 2 r1 (wall) or 2 r1 r2/(r1 + r2) must reach R_min = (V/limit)^(1/3).
    let r_min = (volume / limit).cbrt();
    let (r1_min, other) = match pair.r2 {
        None => (0.5 * r_min, "--wall".to_string()),
        Some(r2) if 2.0 * r2 > r_min => (r_min * r2 / (2.0 * r2 - r_min), format!("--r2 {r2:e} m")),
        Some(r2) => {
            // Even a sphere 1 of infinite radius (R → 2 r2) cannot hold this volume.
            let v_max = limit * (2.0 * r2).powi(3);
            return Err(InputError::out_of_range(
                "volume",
                volume,
                format!("(0, {v_max:e}] m^3 for --r2 {r2:e} m, whatever --r1: {why}"),
            ));
        }
    };
    Err(InputError::out_of_range(
        "r1",
        pair.r1,
        format!("[{r1_min:e}, inf) m for --volume {volume:e} m^3 and {other}: {why}"),
    ))
}

fn print<T: Serialize>(json: bool, report: &T) -> Result<(), Box<dyn std::error::Error>> {
    if json {
        println!("{}", serde_json::to_string_pretty(report)?);
    } else {
        for (k, v) in serde_json::to_value(report)?
            .as_object()
            .into_iter()
            .flatten()
        {
            if !v.is_null() {
                println!("{k}: {v}");
            }
        }
    }
    Ok(())
}

fn options(s: &Solver) -> SolverOptions {
    SolverOptions {
        stepper: s.stepper.into(),
        tolerance: s.tolerance,
    }
}

fn force(a: ForceArgs) -> Result<(), Box<dyn std::error::Error>> {
    validate_common(&a.pair, a.volume, a.contact_angle)?;
    // Every model needs a number here (issue 18: --model table --separation nan gave a force).
    check("separation", a.separation, "finite m", |_| true)?;
    check("surface-tension", a.surface_tension, "(0, inf) N/m", |v| {
        v > 0.0
    })?;
    let theta = a.contact_angle.to_radians();
    let r2 = a.pair.r2;
    let t0 = Instant::now();
    let mut report = ForceReport {
        model: a.model,
        force_N: 0.0,
        filling_angle_1_rad: None,
        filling_angle_2_rad: None,
        plate_contact_radius_m: None,
        pressure_Pa: None,
        force_contact_line_N: None,
        gorge_minus_contact_line_rel: None,
        volume_enclosed_m3: None,
        solve_time_s: 0.0,
    };
    match a.model {
        ForceModel::YoungLaplace => {
            check_pendular(&a.pair, a.volume)?;
            let spec = BridgeSpec::new(
                a.pair.r1,
                r2,
                a.volume,
                a.separation,
                theta,
                a.surface_tension,
            );
            let b = young_laplace::solve(&spec, options(&a.solver))?;
            report.force_N = b.force;
            report.filling_angle_1_rad = Some(b.filling_angle_1);
            report.filling_angle_2_rad = b.filling_angle_2;
            report.plate_contact_radius_m = b.plate_contact_radius;
            report.pressure_Pa = Some(b.pressure);
            report.force_contact_line_N = Some(b.force_contact_line);
            report.gorge_minus_contact_line_rel = Some((b.force - b.force_contact_line) / b.force);
            report.volume_enclosed_m3 = Some(b.volume_enclosed);
        }
        ForceModel::Rabinovich => {
            let (radius, plate) = match r2 {
                Some(r2) => (cf::capillary_radius(a.pair.r1, Some(r2)), false),
                None => (a.pair.r1, true),
            };
            let (force, alpha) = cf::rabinovich_checked(
                radius,
                plate,
                a.volume,
                a.separation,
                theta,
                a.surface_tension,
            )?;
            report.force_N = force;
            report.filling_angle_1_rad = Some(alpha);
        }
        ForceModel::Table => {
            let table = CapillaryTable::load(&a.solver.table)
                .map_err(|e| format!("{e} (build it with `capdem bridge table`)"))?;
            table.check_domain(a.pair.r1, r2, a.volume, theta)?;
            report.force_N = table.force(
                a.pair.r1,
                r2,
                a.volume,
                a.separation,
                theta,
                a.surface_tension,
            );
        }
    }
    report.solve_time_s = t0.elapsed().as_secs_f64();
    print(a.json, &report)
}

fn rupture(a: RuptureArgs) -> Result<(), Box<dyn std::error::Error>> {
    validate_common(&a.pair, a.volume, a.contact_angle)?;
    let theta = a.contact_angle.to_radians();
    let r2 = a.pair.r2;
    let r = cf::capillary_radius(a.pair.r1, r2);
    let t0 = Instant::now();
    let distance = match a.model {
        RuptureModel::YoungLaplace => {
            check_pendular(&a.pair, a.volume)?;
            let spec = BridgeSpec::new(a.pair.r1, r2, a.volume, 0.0, theta, 0.073);
            young_laplace::rupture(&spec, options(&a.solver))?.distance
        }
        RuptureModel::Willett => cf::rupture_checked("willett", r, a.volume, || {
            cf::willett_rupture(a.pair.r1, r2, a.volume, theta)
        })?,
        RuptureModel::Lian => {
            cf::rupture_checked("lian", r, a.volume, || cf::lian_rupture(r, a.volume, theta))?
        }
        RuptureModel::Table => {
            let table = CapillaryTable::load(&a.solver.table)
                .map_err(|e| format!("{e} (build it with `capdem bridge table`)"))?;
            table.check_domain(a.pair.r1, r2, a.volume, theta)?;
            table.rupture_distance(a.pair.r1, r2, a.volume, theta)
        }
    };
    let report = RuptureReport {
        model: a.model,
        rupture_distance_m: distance,
        solve_time_s: t0.elapsed().as_secs_f64(),
    };
    print(a.json, &report)
}

/// Runs `capdem bridge` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.command {
        BridgeCommand::Force(a) => force(a),
        BridgeCommand::Rupture(a) => rupture(a),
        BridgeCommand::Maps(a) => crate::report::young_laplace_maps::run(&a.output, &a.criterion),
        BridgeCommand::Table(a) => {
            let t0 = Instant::now();
            let opts = SolverOptions {
                tolerance: a.tolerance,
                ..SolverOptions::default()
            };
            let table = CapillaryTable::load_or_build(&a.output, TableGrid::standard(), opts)?;
            println!(
                "table {} ({} force nodes) ready in {:.1} s",
                a.output.display(),
                table.grid.ln_volume.len()
                    * table.grid.separation_fraction.len()
                    * table.grid.contact_angle.len()
                    * table.grid.size_ratio.len(),
                t0.elapsed().as_secs_f64()
            );
            Ok(())
        }
    }
}
