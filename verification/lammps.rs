//! Cross-check against LAMMPS (issue 15): the two-body table of `capdem crosscheck lammps
//! two-body`, and the first microseconds of an impact in both codes.
//!
//! Needs the reference installed by `scripts/ensure-lammps.sh` (`make test` runs it first). A
//! missing or broken library FAILS these tests: the cross-check is not optional.

use capdem::cli::crosscheck::ImpactArgs;
use capdem::reference::two_body::{self, Convention};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// One LAMMPS at a time in this process (the cross-check runs LAMMPS on one thread), and the
/// two-body table computed once for both tests that read it.
static LAMMPS: Mutex<()> = Mutex::new(());

fn report() -> &'static two_body::TwoBodyReport {
    static REPORT: OnceLock<two_body::TwoBodyReport> = OnceLock::new();
    REPORT.get_or_init(|| {
        let _one = LAMMPS.lock().unwrap_or_else(|e| e.into_inner());
        two_body::run().unwrap_or_else(|e| {
            panic!("the LAMMPS reference is needed (run scripts/ensure-lammps.sh): {e}")
        })
    })
}

#[test]
fn two_body_rows_agree_within_their_tolerance() {
    let r = report();
    assert!(r.lammps_version >= 20250000, "LAMMPS {}", r.lammps_version);
    let mut failed = Vec::new();
    for row in &r.rows {
        assert!(
            row.capdem.is_finite() && row.lammps.is_finite(),
            "{}: capdem {} LAMMPS {}",
            row.check,
            row.capdem,
            row.lammps
        );
        assert!(
            row.tolerance > 0.0 && !row.basis.is_empty(),
            "{}",
            row.check
        );
        if !row.passed() {
            failed.push(format!(
                "{}: capdem {:e}, LAMMPS {:e}, rel. diff {:e} > {:e}",
                row.check,
                row.capdem,
                row.lammps,
                row.relative_difference(),
                row.tolerance
            ));
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
    // Every check the issue lists is in the table.
    for what in [
        "restitution",
        "loading branch",
        "pull-off force",
        "break separation",
        "sticking velocity",
        "tangential stiffness",
        "sliding force",
        "rolling torque",
    ] {
        assert!(
            r.rows.iter().any(|row| row.check.contains(what)),
            "no row for {what}"
        );
    }
}

/// The differing conventions really differ, by the amount the equations predict: a LAMMPS
/// that broke JKR at δ_c like capdem would fail the break row (ratio 1 instead of 0.48).
#[test]
fn differing_conventions_differ_as_predicted() {
    let r = report();
    let differs: Vec<_> = r
        .rows
        .iter()
        .filter(|row| row.convention == Convention::Differs)
        .collect();
    assert!(differs.len() >= 5);
    for row in differs {
        let ratio = row.lammps / row.capdem;
        assert!(
            (ratio - 1.0).abs() > 0.2,
            "{}: ratio {ratio} too close to 1",
            row.check
        );
    }
}

/// 3 µs of the end-to-end seed-1 agglomerate at 2 m/s (it reaches the wall at 0.5 µs): both
/// codes run the same mapped JKR law from the same state, so both analyses must agree on the
/// bonds and wall contacts; the kinetic energy to 1e-3 (the viscoelastic damping is matched
/// at a0 only, and few contacts have been loaded yet).
#[test]
fn impact_start_agrees() {
    let _one = LAMMPS.lock().unwrap_or_else(|e| e.into_inner());
    let dir = std::env::temp_dir().join(format!("capdem-lammps-impact-{}", std::process::id()));
    let agg = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("paper/sweep/end_to_end_seed1/agglomerates/dry_seed1.agg");
    capdem::reference::impact::run_cli(ImpactArgs {
        agglomerate: agg,
        velocity: 2.0,
        output: dir.clone(),
        radius_classes: 8,
        end_time: Some(3e-6),
    })
    .unwrap_or_else(|e| panic!("impact cross-check failed: {e}"));
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("comparison.json")).unwrap())
            .unwrap();
    let (a, b) = (&c["capdem"]["summary"], &c["lammps"]["summary"]);
    assert_eq!(a["bond_counts"], b["bond_counts"], "bonds");
    assert_eq!(a["captured_particles"], b["captured_particles"]);
    assert_eq!(a["fragmented_particles"], b["fragmented_particles"]);
    let (ka, kb) = (
        a["kinetic_energy_J"].as_f64().unwrap(),
        b["kinetic_energy_J"].as_f64().unwrap(),
    );
    assert!((kb / ka - 1.0).abs() < 1e-3, "kinetic energy {ka} vs {kb}");
    for f in [
        "capdem_summary.json",
        "lammps_summary.json",
        "comparison.md",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
