//! Sensitivity of the dry impact to the JKR friction-limit convention: the same agglomerate
//! and impact as the sweep's dry case, once with capdem's Thornton & Yin limits μ|F + 2F_c|
//! (`dry_jkr`) and once with limits on the net normal force μ|F| (`dry_jkr_net_limit`).
//! Run: `RAYON_NUM_THREADS=1 cargo run --release --example jkr_limit_sensitivity --
//! [agglomerate] [velocity] [output dir]`; writes DIR/summary_<law>_v<velocity>.json and
//! appends one row per law to DIR/rows.md.

use capdem::agglomerate::formation::AgglomerateFile;
use capdem::contact::LawKind;
use capdem::engine::ViscousIntegration;
use capdem::impact::run::Impact;
use capdem::io::atomic::write_atomic;
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map_or("paper/sweep/thesis_dry/agglomerates/dry_seed1.agg", |s| {
            s.as_str()
        });
    let velocity: f64 = args.get(2).map_or(2.0, |s| s.parse().unwrap());
    let out = Path::new(
        args.get(3)
            .map_or("paper/agglomerates/jkr_net_limit", |s| s.as_str()),
    );
    let dry = AgglomerateFile::load(Path::new(file)).unwrap();
    dry.check_version().unwrap();
    let laws: Vec<LawKind> = match args.get(4).map(|s| s.as_str()) {
        Some("net") => vec![LawKind::DryJkrNetLimit],
        _ => vec![LawKind::DryJkr, LawKind::DryJkrNetLimit],
    };
    for law in laws {
        let agg = AgglomerateFile { law, ..dry.clone() };
        let mut impact = Impact::with_integration(
            &agg,
            velocity,
            None,
            None,
            1e-6,
            ViscousIntegration::Explicit,
        )
        .unwrap();
        let clock = Instant::now();
        let outcome = impact.run(None, None, |_| {}).unwrap().unwrap();
        let s = &outcome.analysis.summary;
        let name = format!("summary_{}_v{velocity}.json", law.name());
        write_atomic(
            &out.join(&name),
            serde_json::to_string_pretty(s).unwrap().as_bytes(),
        )
        .unwrap();
        let row = format!(
            "| {} | {velocity} | {:?} at {:.1} µs | {} ({:.1} %) | {} | {:.4} | {:.4} | {:.3} | {:.0} s |\n",
            law.name(),
            outcome.verdict,
            impact.sim.time() * 1e6,
            s.fragmented_particles,
            s.fragmented_percent,
            s.fragments,
            s.capture_ratio,
            s.initial_bonds_broken.unwrap_or(f64::NAN),
            s.damage_ratio.unwrap_or(f64::NAN),
            clock.elapsed().as_secs_f64()
        );
        print!("{row}");
        let rows = out.join("rows.md");
        let old = std::fs::read_to_string(&rows).unwrap_or_default();
        write_atomic(&rows, (old + &row).as_bytes()).unwrap();
    }
}
