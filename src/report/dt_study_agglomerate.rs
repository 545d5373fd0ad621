//! CSV, Markdown and SVG output of the agglomerate impact study.

use crate::dt_study::agglomerate::{ImpactRun, Ladder, impact_errors};
use crate::report::plot::{PlotError, Series, loglog_svg};

fn pct(x: f64) -> String {
    if x.is_infinite() {
        "∞".into()
    } else if x.is_nan() {
        "—".into()
    } else {
        format!("{:.3}", 100.0 * x)
    }
}

/// Every run, one row (raw data).
pub fn csv(ladders: &[Ladder]) -> String {
    let mut s = String::from(
        "agglomerate,role,dt_s,unstable,capture_ratio,initial_bonds_broken,damage_ratio,\
         kinetic_fraction_end,max_kinetic_fraction,steps,wall_time_s,err_capture_ratio,\
         err_initial_bonds_broken,err_damage_ratio,err_kinetic_history,err_max\n",
    );
    for l in ladders {
        let rows = [
            (
                "reference",
                &l.reference,
                impact_errors(&l.reference, &l.reference),
            ),
            ("twin", &l.twin, l.noise_floor()),
        ]
        .into_iter()
        .chain(l.runs.iter().zip(l.errors()).map(|(r, e)| ("ladder", r, e)));
        for (role, r, e) in rows {
            s.push_str(&format!(
                "{},{role},{:e},{},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                l.label,
                r.dt,
                r.unstable.as_deref().unwrap_or("").replace(',', ";"),
                r.end.capture_ratio,
                r.end.initial_bonds_broken,
                r.end.damage_ratio,
                r.end.kinetic_fraction,
                r.max_kinetic_fraction,
                r.steps,
                r.wall_time,
                e.capture_ratio,
                e.initial_bonds_broken,
                e.damage_ratio,
                e.kinetic_history,
                e.max()
            ));
        }
    }
    s
}

/// Kinetic-energy histories: time, then one column per run.
pub fn kinetic_csv(ladders: &[Ladder]) -> String {
    let mut cols: Vec<(String, &ImpactRun)> = Vec::new();
    for l in ladders {
        cols.push((
            format!("{} ref {:e}", l.label, l.reference.dt),
            &l.reference,
        ));
        cols.push((format!("{} twin {:e}", l.label, l.twin.dt), &l.twin));
        for r in &l.runs {
            cols.push((format!("{} {:e}", l.label, r.dt), r));
        }
    }
    let mut s = String::from("time_s");
    for (name, _) in &cols {
        s.push_str(&format!(",{name}"));
    }
    s.push('\n');
    let n = cols.first().map_or(0, |c| c.1.kinetic_history.len());
    let end_time = ladders.first().map_or(0.0, |l| l.end_time);
    for k in 0..n {
        // Every ladder shares the sample count; times are those of the first ladder's horizon,
        // so the column header names the ladder and each ladder has its own file row scale.
        s.push_str(&format!("{:e}", end_time * k as f64 / (n - 1) as f64));
        for (_, r) in &cols {
            s.push_str(&format!(",{:e}", r.kinetic_history[k]));
        }
        s.push('\n');
    }
    s
}

/// The work-precision table.
pub fn markdown(ladders: &[Ladder], setup: &str, command: &str) -> String {
    let mut s = String::from("# Agglomerate impact against the time step\n\n");
    s.push_str(&format!(
        "Made by `{command}` (raw data: agglomerate.csv, agglomerate_kinetic.csv).\n\n{setup}\n\n"
    ));
    for l in ladders {
        s.push_str(&format!(
            "## {}: {} particles, {} initial bonds\n\nIncident kinetic energy {:.4e} J, bond energy of the initial bonds {:.4e} J \
             (Δ = {:.3}); the engine's stable-dt estimate at the start {:.4} ns{}.\n\n",
            l.label,
            l.particles,
            l.initial_bonds,
            l.incident_energy,
            l.bond_energy,
            l.incident_energy / l.bond_energy,
            l.engine_estimate * 1e9,
            l.packing_bound.map_or(String::new(), |(packing, pair)| format!(
                "; viscous bound of the bonded packing 2/λ_max(M⁻¹C) = {:.4} ns against the smallest \
                 two-body 2m*/c of its bonds {:.4} ns",
                packing * 1e9,
                pair * 1e9
            ))
        ));
        s.push_str(
            "| dt [ns] | run | capture ratio | initial bonds broken | damage ratio | KE end / KE0 | err capture % (Δ particles) | err bonds broken % (Δ bonds) | err damage % | err KE history (% of KE0) | steps | run time [s] | ns per particle-step |\n\
             | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        );
        let rows = [
            (
                "reference",
                &l.reference,
                impact_errors(&l.reference, &l.reference),
            ),
            ("twin (noise floor)", &l.twin, l.noise_floor()),
        ]
        .into_iter()
        .chain(l.runs.iter().zip(l.errors()).map(|(r, e)| ("", r, e)));
        for (role, r, e) in rows {
            let role = match &r.unstable {
                Some(why) => format!("**unstable**: {why}"),
                None => role.to_string(),
            };
            s.push_str(&format!(
                "| {} | {role} | {:.4} | {:.4} | {:.4} | {:.4} | {} ({:+}) | {} ({:+}) | {} | {} | {} | {:.1} | {:.0} |\n",
                r.dt * 1e9,
                r.end.capture_ratio,
                r.end.initial_bonds_broken,
                r.end.damage_ratio,
                r.end.kinetic_fraction,
                pct(e.capture_ratio),
                ((r.end.capture_ratio - l.reference.end.capture_ratio) * l.particles as f64).round(),
                pct(e.initial_bonds_broken),
                ((r.end.initial_bonds_broken - l.reference.end.initial_bonds_broken)
                    * l.initial_bonds as f64)
                    .round(),
                pct(e.damage_ratio),
                pct(e.kinetic_history),
                r.steps,
                r.wall_time,
                r.wall_time / (r.steps.max(1) as f64 * l.particles as f64) * 1e9,
            ));
        }
        s.push_str(&format!(
            "\nLargest dt with capture, bonds-broken and KE-history errors all < 1 %: {}; errors are against the {} ns reference; its twin \
             (initial velocities ×(1 ± 10⁻⁹)) shows how far round-off alone moves the observables.\n\n",
            l.largest_accurate_dt(0.01)
                .map_or("none of the ladder".into(), |d| format!("{} ns", d * 1e9)),
            l.reference.dt * 1e9
        ));
    }
    s
}

/// Work-precision figure: error (largest of the four) against run time, one curve per ladder,
/// with each ladder's noise floor dashed.
pub fn work_precision_svg(ladders: &[Ladder]) -> Result<String, PlotError> {
    let mut series = Vec::new();
    for l in ladders {
        let points: Vec<(f64, f64)> = l
            .runs
            .iter()
            .zip(l.errors())
            .map(|(r, e)| (r.wall_time, 100.0 * e.max()))
            .collect();
        let times: Vec<f64> = points.iter().map(|p| p.0).collect();
        series.push(Series {
            name: format!(
                "{} (dt = {} ns)",
                l.label,
                l.runs
                    .iter()
                    .filter(|r| r.unstable.is_none())
                    .map(|r| format!("{}", r.dt * 1e9))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            points,
            dashed: false,
        });
        let (lo, hi) = times
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        series.push(Series {
            name: format!("{}: noise floor (twin reference)", l.label),
            points: vec![
                (lo, 100.0 * l.noise_floor().max()),
                (hi, 100.0 * l.noise_floor().max()),
            ],
            dashed: true,
        });
    }
    loglog_svg(
        "Agglomerate impact: error vs run time (largest of capture ratio, initial bonds broken, KE history)",
        "run time [s]",
        "error vs smallest dt [%]",
        &series,
        (1100, 750),
    )
}

/// Kinetic energy / incident against time for every stable run of `ladder` (µs on the axis).
pub fn kinetic_svg(ladder: &Ladder) -> Result<String, PlotError> {
    let end_time = ladder.end_time;
    let curve = |r: &ImpactRun| -> Vec<(f64, f64)> {
        let n = r.kinetic_history.len();
        r.kinetic_history
            .iter()
            .enumerate()
            .map(|(k, &e)| (end_time * 1e6 * k as f64 / (n - 1) as f64, e))
            .collect()
    };
    let mut series = vec![
        Series {
            name: format!("reference {} ns", ladder.reference.dt * 1e9),
            points: curve(&ladder.reference),
            dashed: false,
        },
        Series {
            name: format!("twin {} ns", ladder.twin.dt * 1e9),
            points: curve(&ladder.twin),
            dashed: true,
        },
    ];
    for r in ladder.runs.iter().filter(|r| r.unstable.is_none()) {
        series.push(Series {
            name: format!("{} ns", r.dt * 1e9),
            points: curve(r),
            dashed: false,
        });
    }
    super::plot::lines_svg(
        &format!("{}: kinetic energy history", ladder.label),
        "time [µs]",
        "KE / KE incident",
        &series,
        (1100, 700),
    )
}
