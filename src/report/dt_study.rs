//! CSV, Markdown and SVG output of the two-body study.

use crate::dt_study::two_body::{CaseResult, Geometry, Model, Outcome, run};
use crate::report::plot::{PlotError, Series, loglog_svg};

/// The time steps the tables show errors at \[s\] (the thesis's 0.1 ns, then the list).
pub const TABLE_DTS: [f64; 6] = [0.1e-9, 0.2e-9, 0.5e-9, 1e-9, 2e-9, 5e-9];

fn ns(x: f64) -> String {
    if x.is_finite() {
        format!("{:.4}", x * 1e9)
    } else {
        "—".into()
    }
}

fn pct(x: f64) -> String {
    if x.is_infinite() {
        "∞".into()
    } else if x.is_nan() {
        "—".into()
    } else if x < 1e-4 {
        format!("{:.1e}", x * 100.0)
    } else {
        format!("{:.3}", x * 100.0)
    }
}

/// Every run of every case, one row each (raw data).
pub fn csv(results: &[CaseResult]) -> String {
    let mut out = String::from(
        "model,geometry,radius_m,speed_m_s,dt_s,outcome,restitution,contact_duration_s,\
         stopping_overlap_m,peak_overlap_m,max_speed_ratio,steps,wall_time_s,err_restitution,\
         err_contact_duration,err_stopping_overlap,err_peak_overlap,err_history,err_max,\
         eq61_contact_time_s,spring_bound_s,restitution_damper_bound_s,viscous_bound_s,\
         damped_bound_s,reason\n",
    );
    for r in results {
        let c = &r.case;
        for (run, e) in r.runs.iter().zip(&r.errors) {
            let reason = match &run.outcome {
                Outcome::Unstable(why) => why.replace(',', ";"),
                _ => String::new(),
            };
            out.push_str(&format!(
                "{},{},{:e},{},{:e},{},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{}\n",
                c.model.label(),
                c.geometry.label(),
                c.radius,
                c.speed,
                run.dt,
                run.outcome.label(),
                run.restitution,
                run.contact_duration,
                run.stopping_overlap,
                run.peak_overlap,
                run.max_speed_ratio,
                run.steps,
                run.wall_time,
                e.restitution,
                e.contact_duration,
                e.stopping_overlap,
                e.peak_overlap,
                e.history,
                e.max(),
                r.scales.hertz_contact_time,
                r.scales.spring_bound,
                r.scales.restitution_damper_bound,
                r.scales
                    .viscous_bound()
                    .map_or(String::new(), |v| format!("{v:e}")),
                r.scales.damped_bound,
                reason
            ));
        }
    }
    out
}

fn error_at(r: &CaseResult, dt: f64) -> f64 {
    r.runs
        .iter()
        .zip(&r.errors)
        .find(|(run, _)| (run.dt / dt - 1.0).abs() < 1e-9)
        .map_or(f64::INFINITY, |(_, e)| e.max())
}

/// A run at an extra dt (the printed candidates), with its errors against the reference.
#[derive(Debug, Clone)]
pub struct CandidateRun {
    /// Which candidate (`printed eq-61 candidate`, `capdem eq 61, 1 %`).
    pub label: String,
    /// Index of the case in the results.
    pub case: usize,
    /// Time step \[s\].
    pub dt: f64,
    /// How the run ended ([`crate::dt_study::two_body::Outcome::label`]).
    pub outcome: String,
    /// The largest relative error against the case's reference run.
    pub error: f64,
}

/// Runs the 11 µm, 5.2 m/s cases at the printed eq-61 candidates (3.75 ns pw, 5.67 ns pp)
/// and at capdem's (1 % of its eq 61).
pub fn candidate_runs(results: &[CaseResult]) -> Vec<CandidateRun> {
    let mut out = Vec::new();
    for (k, r) in results.iter().enumerate() {
        let c = &r.case;
        if c.radius != 11e-6 || c.speed != 5.2 {
            continue;
        }
        let printed = match c.geometry {
            Geometry::ParticleWall => 3.75e-9,
            Geometry::ParticleParticle => 5.67e-9,
        };
        for (label, dt) in [
            ("printed eq-61 candidate", printed),
            ("capdem eq 61, 1 %", 0.01 * r.scales.hertz_contact_time),
        ] {
            let run = run(c, dt);
            let e = crate::dt_study::two_body::errors(&run, &r.runs[0], c.speed);
            out.push(CandidateRun {
                label: label.into(),
                case: k,
                dt,
                outcome: run.outcome.label().into(),
                error: e.max(),
            });
        }
    }
    out
}

/// The Markdown report: physics against eq 61, errors against dt, stability.
pub fn markdown(results: &[CaseResult], candidates: &[CandidateRun], command: &str) -> String {
    let mut s = String::new();
    s.push_str("# Two-body collisions against the time step\n\n");
    s.push_str(&format!(
        "Made by `{command}` (raw data: two_body.csv).\n\n"
    ));
    s.push_str(
        "Head-on collisions starting at touching (δ = 0), Table 3:1 materials (e = 0.25 pp, 0.3 pw), \
         wet: α_s = 1 %, μ = 0.1 Pa·s, H_min = 10⁻³ R*. Reference: dt = 0.01 ns. Error = the largest \
         of the relative errors in restitution, contact duration (δ > 0), peak overlap, and \
         max|v(t) − v_ref(t)|/v0 over [0, 2 t_c]; ∞ = unstable or another outcome than the reference.\n\n",
    );
    s.push_str("## Reference runs against eq 61\n\n");
    s.push_str(
        "| case | outcome | e | t_contact [ns] | eq 61 t_c [ns] | t_contact / t_c | δ_stop [nm] | elastic Hertz δ_max [nm] | δ_peak to cap [nm] | v0 m*/c [nm] | max speed / v0 |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in results {
        let run = &r.runs[0];
        let peak_hertz = crate::timestep::hertz_max_overlap(
            r.scales.reduced_mass,
            r.scales.modulus,
            r.scales.reduced_radius,
            r.case.speed,
        );
        s.push_str(&format!(
            "| {} | {} | {:.4} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {} | {:.6} |\n",
            r.case.label(),
            run.outcome.label(),
            run.restitution,
            ns(run.contact_duration),
            ns(r.scales.hertz_contact_time),
            if run.contact_duration.is_finite() {
                format!("{:.4}", run.contact_duration / r.scales.hertz_contact_time)
            } else {
                "—".into()
            },
            run.stopping_overlap * 1e9,
            peak_hertz * 1e9,
            run.peak_overlap * 1e9,
            r.scales
                .viscous_relaxation
                .map_or("—".into(), |t| format!("{:.3}", t * r.case.speed * 1e9)),
            run.max_speed_ratio
        ));
    }
    s.push_str("\n## Error against dt, stability, and the limiting term\n\n");
    s.push_str("| case |");
    for dt in TABLE_DTS {
        s.push_str(&format!(" err % at {} ns |", dt * 1e9));
    }
    s.push_str(
        " order 0.1→0.2 ns | largest dt < 1 % [ns] | largest stable dt [ns] | spring 2√(m*/k) [ns] | viscous 2m*/c [ns] | damped-spring bound [ns] | limiting term | measured / bound |\n|",
    );
    for _ in 0..TABLE_DTS.len() + 9 {
        s.push_str(" --- |");
    }
    s.push('\n');
    for r in results {
        s.push_str(&format!("| {} |", r.case.label()));
        for dt in TABLE_DTS {
            s.push_str(&format!(" {} |", pct(error_at(r, dt))));
        }
        let (bound, term) = r.scales.limiting();
        let (stable, ratio) = match r.stability {
            Some((lo, hi)) => (
                format!("{}–{}", ns(lo), ns(hi)),
                format!("{:.3}", (lo * hi).sqrt() / bound),
            ),
            None => ("> ladder".into(), "—".into()),
        };
        // Observed order of convergence, log2(err(0.2 ns)/err(0.1 ns)).
        let order = (error_at(r, 0.2e-9) / error_at(r, 0.1e-9)).log2();
        s.push_str(&format!(
            " {} | {} | {} | {} | {} | {} | {term} | {ratio} |\n",
            if order.is_finite() {
                format!("{order:.2}")
            } else {
                "—".into()
            },
            r.largest_accurate_dt(0.01).map_or("< 0.1".into(), ns),
            stable,
            ns(r.scales.spring_bound),
            r.scales.viscous_bound().map_or("—".into(), ns),
            ns(bound),
        ));
    }
    s.push_str("\n## The printed eq-61 candidates in simulation (11 µm, 5.2 m/s)\n\n");
    s.push_str("| case | dt | dt [ns] | outcome | err % |\n| --- | --- | --- | --- | --- |\n");
    for c in candidates {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            results[c.case].case.label(),
            c.label,
            ns(c.dt),
            c.outcome,
            pct(c.error)
        ));
    }
    s
}

/// Error against dt, one curve per case of `model`, as an SVG.
pub fn error_figure(results: &[CaseResult], model: Model) -> Result<String, PlotError> {
    let mut series = Vec::new();
    for r in results.iter().filter(|r| r.case.model == model) {
        let points = r
            .runs
            .iter()
            .zip(&r.errors)
            .skip(1)
            .map(|(run, e)| (run.dt * 1e9, e.max() * 100.0))
            .collect();
        series.push(Series {
            name: r.case.label(),
            points,
            dashed: false,
        });
    }
    let dts: Vec<f64> = results
        .iter()
        .flat_map(|r| r.runs.iter().map(|run| run.dt * 1e9))
        .collect();
    let (lo, hi) = dts
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    series.push(Series {
        name: "1 %".into(),
        points: vec![(lo, 1.0), (hi, 1.0)],
        dashed: true,
    });
    loglog_svg(
        &format!(
            "{} collisions: error vs smallest dt (0.01 ns); a curve ends at its last stable dt",
            model.label()
        ),
        "dt [ns]",
        "error [%]",
        &series,
        (1100, 750),
    )
}
