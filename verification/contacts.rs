//! The contact-law verification kit (`capdem::verify`), asserted row by row.
//! The same rows are what `capdem verify contacts` prints; each carries its tolerance and
//! the basis of that tolerance. A failing test prints the table rows that failed.

use capdem::report::verification::render;
use capdem::verify::{self, CheckRow as Row};
use std::sync::OnceLock;

fn table() -> &'static [Row] {
    static TABLE: OnceLock<Vec<Row>> = OnceLock::new();
    TABLE.get_or_init(verify::contacts)
}

/// Asserts every row whose law and check contain the given words passes, and that there is
/// at least `min_rows` of them (so a check cannot silently disappear).
fn assert_rows(law: &str, check_contains: &str, min_rows: usize) {
    let rows: Vec<&Row> = table()
        .iter()
        .filter(|r| r.law == law && r.check.contains(check_contains))
        .collect();
    assert!(
        rows.len() >= min_rows,
        "expected ≥ {min_rows} rows for {law}/{check_contains}, found {}",
        rows.len()
    );
    let failed: Vec<Row> = rows
        .iter()
        .filter(|r| !r.passed())
        .map(|r| (*r).clone())
        .collect();
    assert!(failed.is_empty(), "failed rows:\n{}", render(&failed));
}

#[test]
fn restitution_pp_and_pw_at_four_e_and_three_speeds() {
    // 2 contact kinds × 4 e × 3 speeds, plus 2 × 6 dt-convergence rows.
    assert_rows("hertz", "restitution", 36);
}

#[test]
fn restitution_error_shrinks_with_dt() {
    // The dt-convergence series only (e = 0.5, v = 1 m/s, dt = t_c/n), each row found by its
    // full name: the e/v grid's rows at dt = t_c/200 (e = 0.25 first) also end in
    // "dt=t_c/200" and are not part of the series.
    for kind in ["pp", "pw"] {
        let err = |n: u32| {
            let name = format!("restitution {kind} e=0.5 v=1 m/s, dt convergence dt=t_c/{n}");
            let rows: Vec<&Row> = table()
                .iter()
                .filter(|r| r.law == "hertz" && r.check == name)
                .collect();
            assert_eq!(rows.len(), 1, "{name}: {} rows", rows.len());
            (rows[0].measured - rows[0].expected).abs()
        };
        let e: Vec<f64> = [25, 50, 100, 200, 400, 800].map(err).to_vec();
        // First order, not monotone step to step (onset phase): compare over a factor 8 in dt.
        assert!(e[5] < e[2] && e[3] < e[0], "{kind}: errors {e:?}");
        // Over the factor 32 from t_c/25 to t_c/800: the restitution rows' basis measures the
        // error at 0.1–0.8 e dt/t_c, which allows a ratio no smaller than
        // (0.1/25)/(0.8/800) = 4; a dt-independent error (a bias in the damping) gives ~1.
        assert!(e[5] <= e[0] / 4.0, "{kind}: errors {e:?}");
    }
}

#[test]
fn hertz_contact_duration_matches_eq_61() {
    assert_rows("hertz", "contact duration", 4);
}

#[test]
fn energy_is_conserved_at_e_1_without_friction() {
    assert_rows("hertz", "energy conservation", 2);
}

#[test]
fn hertz_load_unload_curve() {
    assert_rows("hertz", "F(δ)", 2);
}

#[test]
fn jkr_load_unload_pull_off_critical_overlap_loop_energy() {
    assert_rows("jkr", "approach", 2);
    assert_rows("jkr", "touching", 2);
    assert_rows("jkr", "eq 13", 2);
    assert_rows("jkr", "pull-off", 2);
    assert_rows("jkr", "critical overlap", 2);
    assert_rows("jkr", "loop energy", 2);
}

#[test]
fn jkr_sticking_velocity_and_rebound_above_it() {
    assert_rows("jkr", "sticking", 1);
    assert_rows("jkr", "rebound", 2);
}

#[test]
fn objectivity_under_rigid_rotation() {
    assert_rows("hertz-mindlin", "objectivity", 2);
}

#[test]
fn coulomb_limit_and_rolling_torque() {
    assert_rows("hertz-mindlin", "Coulomb", 1);
    assert_rows("jkr-mindlin", "Coulomb", 1);
    assert_rows("hertz-mindlin", "stiffness", 1);
    assert_rows("jkr-mindlin", "stiffness", 1);
    assert_rows("hertz-rolling", "torque", 1);
    assert_rows("dry_jkr", "twisting", 1);
    assert_rows("dry_jkr_formation", "twisting", 1);
    assert_rows("hertz-mindlin", "cyclic", 2);
    assert_rows("jkr-mindlin", "cyclic", 2);
}

#[test]
fn liquid_bridge_contact_ranged_rupture_conservation() {
    assert_rows("bridge", "contact force", 3);
    assert_rows("bridge", "bridge volume", 3);
    assert_rows("bridge", "ranged force", 3);
    assert_rows("bridge", "rupture gap", 3);
    assert_rows("bridge", "liquid after", 3);
    assert_rows("bridge", "8 bridges", 3);
}

#[test]
fn viscous_force_eqs_55_56_with_clamping() {
    assert_rows("viscous", "normal eq 55", 4);
    assert_rows("viscous", "tangential eq 56", 3);
}

#[test]
fn stiff_case_stability_limit() {
    assert_rows("viscous", "stiff case", 1);
}

#[test]
fn bad_input_fixtures() {
    assert_rows("input", "bad-input", 1);
    let row = table().iter().find(|r| r.law == "input").unwrap();
    assert!(row.expected >= 30.0, "fixtures missing");
}

#[test]
fn every_row_passes_and_has_a_basis() {
    for r in table() {
        assert!(!r.basis.is_empty(), "{} {}: no basis", r.law, r.check);
    }
    let failed: Vec<Row> = table().iter().filter(|r| !r.passed()).cloned().collect();
    assert!(failed.is_empty(), "failed rows:\n{}", render(&failed));
}
