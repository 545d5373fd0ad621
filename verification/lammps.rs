//! Cross-check against LAMMPS (issue 15): the two-body table of `capdem crosscheck lammps
//! two-body`, and the first microseconds of an impact in both codes.
//!
//! Needs the reference installed by `scripts/ensure-lammps.sh` (`make test` runs it first). A
//! missing or broken library FAILS these tests: the cross-check is not optional.

use capdem::contact::{Conventions, ConventionsPreset};
use capdem::reference::impact::ImpactRequest;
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
    assert!(
        differs
            .iter()
            .all(|row| row.capdem_conventions == ConventionsPreset::AsStated)
    );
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

/// The `lammps_matched` preset closes the rows whose conventions differ: every row that differs
/// under capdem's as-stated conventions (JKR break separation 0.48, loop energy 0.49, sticking
/// velocity 0.70, the Coulomb limit of a damped contact 0.6) is run again with the preset on
/// capdem's side, and there LAMMPS/capdem must be 1 within the row's tolerance, its basis the
/// integration or round-off error of the same equations (break located within h = |δ_c|/2000:
/// 1e-3; loop energy 4e-3; sticking velocity 8e-3 at t_c/1000 plus the bisection widths;
/// sliding force 1e-6). Each tolerance is at least 30 times smaller than the as-stated
/// difference, so a preset that did not reach the run fails here.
#[test]
fn lammps_matched_preset_closes_the_differing_rows() {
    let r = report();
    let differs: Vec<_> = r
        .rows
        .iter()
        .filter(|row| row.convention == Convention::Differs)
        .collect();
    for what in [
        "break separation",
        "loop energy",
        "sticking velocity",
        "Coulomb limit of a damped contact",
    ] {
        assert!(
            differs.iter().any(|row| row.check.contains(what)),
            "no as-stated row for {what}"
        );
    }
    for stated in differs {
        let matched = r
            .rows
            .iter()
            .find(|row| {
                row.check == stated.check
                    && row.capdem_conventions == ConventionsPreset::LammpsMatched
            })
            .unwrap_or_else(|| panic!("{}: no lammps_matched row", stated.check));
        assert_eq!(matched.convention, Convention::Matched, "{}", matched.check);
        assert_eq!(matched.expected_ratio, 1.0, "{}", matched.check);
        let d = matched.lammps / matched.capdem - 1.0;
        assert!(
            d.abs() <= matched.tolerance,
            "{}: LAMMPS/capdem − 1 = {d:e} under lammps_matched, tolerance {:e}",
            matched.check,
            matched.tolerance
        );
        let stated_d = (stated.lammps / stated.capdem - 1.0).abs();
        assert!(
            stated_d > 30.0 * matched.tolerance,
            "{}: as stated {stated_d:e} against tolerance {:e}",
            matched.check,
            matched.tolerance
        );
        // LAMMPS's side is the same run either way.
        assert_eq!(matched.lammps, stated.lammps, "{}", matched.check);
    }
}

/// Runs the first 3 µs of the seed-1 agglomerate's 2 m/s impact in both codes, capdem with
/// `conventions`, and returns the output folder and its comparison.json.
fn impact_start(tag: &str, conventions: ConventionsPreset) -> (PathBuf, serde_json::Value) {
    let dir =
        std::env::temp_dir().join(format!("capdem-lammps-impact-{tag}-{}", std::process::id()));
    let agg = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("paper/sweep/end_to_end_seed1/agglomerates/dry_seed1.agg");
    capdem::reference::impact::cross_check_impact(ImpactRequest {
        agglomerate: agg,
        velocity: 2.0,
        output: dir.clone(),
        radius_classes: 8,
        end_time: Some(3e-6),
        conventions,
    })
    .unwrap_or_else(|e| panic!("impact cross-check failed: {e}"));
    let c = serde_json::from_str(&std::fs::read_to_string(dir.join("comparison.json")).unwrap())
        .unwrap();
    (dir, c)
}

/// 3 µs of the end-to-end seed-1 agglomerate at 2 m/s (it reaches the wall at 0.5 µs): both
/// codes run the same mapped JKR law from the same state, so both analyses must agree on the
/// bonds and wall contacts; the kinetic energy to 1e-3 (the viscoelastic damping is matched
/// at a0 only, and few contacts have been loaded yet).
#[test]
fn impact_start_agrees() {
    let _one = LAMMPS.lock().unwrap_or_else(|e| e.into_inner());
    let (dir, c) = impact_start("as-stated", ConventionsPreset::AsStated);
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

/// `crosscheck lammps impact --conventions lammps_matched` runs capdem with the preset (and
/// says so in comparison.json) from the same state: over the first 3 µs no contact has
/// reached its break yet, so the two conventions give the same bonds and wall contacts, and
/// the kinetic energy within the 1e-3 of the as-stated test.
#[test]
fn impact_runs_capdem_with_the_matched_conventions() {
    let _one = LAMMPS.lock().unwrap_or_else(|e| e.into_inner());
    let (dir, c) = impact_start("matched", ConventionsPreset::LammpsMatched);
    assert_eq!(c["capdem_conventions_preset"], "lammps_matched");
    assert_eq!(
        c["capdem_conventions"],
        serde_json::to_value(Conventions::LAMMPS_MATCHED).unwrap()
    );
    let (a, b) = (&c["capdem"]["summary"], &c["lammps"]["summary"]);
    assert_eq!(a["bond_counts"], b["bond_counts"], "bonds");
    assert_eq!(a["captured_particles"], b["captured_particles"]);
    let (ka, kb) = (
        a["kinetic_energy_J"].as_f64().unwrap(),
        b["kinetic_energy_J"].as_f64().unwrap(),
    );
    assert!((kb / ka - 1.0).abs() < 1e-3, "kinetic energy {ka} vs {kb}");
    std::fs::remove_dir_all(&dir).ok();
}
