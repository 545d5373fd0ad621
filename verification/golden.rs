//! Golden numbers: the thesis's printed values against capdem's counterparts.
//!
//! Each table's computed values are pinned by an insta snapshot (verification/snapshots/
//! golden__*.snap) together with the printed value, its tolerance (half a unit in the last
//! printed digit: the printed precision) and the agreement mark. Snapshot values are rounded
//! to 9 significant digits (basis: libm may differ in the last bits across platforms; every
//! comparison with the thesis needs at most 5 digits). The tests below also check the
//! published numbers directly, so they fail if the physics drifts.

use capdem::golden::conventions;
use capdem::golden::data::{self, FILES};
use capdem::golden::table::{Mark, Table};
use capdem::golden::tables::all_tables;
use serde::Serialize;

fn round9(x: f64) -> f64 {
    format!("{x:.8e}").parse().unwrap()
}

#[derive(Serialize)]
struct SnapRow {
    key: String,
    printed: Option<String>,
    /// Agreement means |capdem − printed| ≤ this (half a unit in the last printed digit).
    tolerance: Option<f64>,
    capdem: Option<f64>,
    thesis_reading: Option<f64>,
    mark: Mark,
    extras: Vec<Option<f64>>,
}

#[derive(Serialize)]
struct Snap {
    table: String,
    tolerance_basis: &'static str,
    rows: Vec<SnapRow>,
}

fn snap(t: &Table) -> Snap {
    Snap {
        table: t.title.clone(),
        tolerance_basis: "agreement: half a unit in the last printed digit; values rounded to 9 significant digits",
        rows: t
            .rows
            .iter()
            .map(|r| SnapRow {
                key: r.key.clone(),
                printed: r.printed.as_ref().map(|p| p.text.clone()),
                tolerance: r.printed.as_ref().map(|p| round9(0.5 * p.last_digit)),
                capdem: r.capdem.map(round9),
                thesis_reading: r.thesis_reading.map(round9),
                mark: r.mark(),
                extras: r.extras.iter().map(|x| x.map(round9)).collect(),
            })
            .collect(),
    }
}

fn table(id: &str) -> Table {
    all_tables()
        .into_iter()
        .find(|t| t.id == id)
        .unwrap_or_else(|| panic!("table {id}"))
}

fn row<'a>(t: &'a Table, key: &str) -> &'a capdem::golden::table::Row {
    t.rows
        .iter()
        .find(|r| r.key == key)
        .unwrap_or_else(|| panic!("row {key}"))
}

#[test]
fn every_golden_file_loads_and_cites_the_thesis() {
    for (name, text) in FILES {
        assert!(text.contains("thesis"), "{name} names no source");
        if name.ends_with(".toml") && name != "table_3_3_size_distribution.toml" {
            let f = data::load(name);
            assert!(
                !f.values.is_empty() && f.source.contains("thesis"),
                "{name}"
            );
            for v in &f.values {
                v.number(); // every printed value parses
            }
        }
    }
    assert_eq!(data::size_table().classes.len(), 5);
    assert_eq!(data::csv_table("table_4_1_fragmented.csv").rows.len(), 7);
    assert_eq!(data::csv_table("table_4_2_fragments.csv").rows.len(), 7);
}

#[test]
fn snapshots_of_every_table() {
    for t in all_tables() {
        insta::assert_json_snapshot!(t.id.clone(), snap(&t));
    }
}

#[test]
fn appendix_rupture_distances_follow_willett_with_the_eq45_radius() {
    // Published numbers (Appendix A.2/A.3) reproduced by Willett eqs 52/53, 16 % shares.
    let a3 = table("appendix_a3_rupture_pair");
    for lc in ["0.01", "0.1", "1"] {
        for pair in ["11-11", "44-44"] {
            assert_eq!(
                row(&a3, &format!("rupture_over_r/{lc}%/{pair}")).mark(),
                Mark::Agrees,
                "{lc} {pair}"
            );
        }
    }
    assert_eq!(row(&a3, "rupture_over_r/0.1%/44-11").mark(), Mark::Agrees);
    // The printed 88 % is not reproduced (capdem 67.7 %, within 0.1 % of 68).
    let big = row(&a3, "rupture_over_r/1%/44-11").capdem.unwrap();
    assert!((big - 67.73).abs() < 0.01, "{big}");
    let a2 = table("appendix_a2_rupture_wall");
    for k in [
        "rupture_over_r/0.01%/11-wall",
        "rupture_over_r/0.1%/44-wall",
    ] {
        assert_eq!(row(&a2, k).mark(), Mark::Agrees, "{k}");
    }
}

#[test]
fn formation_distances_match_appendix_a1_up_to_its_rounding() {
    let a1 = table("appendix_a1_formation");
    for r in &a1.rows {
        let p = r.printed.as_ref().unwrap();
        // Basis: the appendix sums rounded values and truncates; 0.25 % covers both.
        let c = r.capdem.unwrap();
        assert!(
            p.agrees_rounded(c) || (c / p.value - 1.0).abs() < 2.5e-3,
            "{} {c}",
            r.key
        );
    }
}

#[test]
fn tabor_and_eq61_prints_have_one_reading_each() {
    let t = table("tabor");
    assert!(t.rows.iter().all(|r| r.reading_mark() == Mark::Agrees));
    assert!(
        t.notes
            .iter()
            .any(|n| n.contains("1 reproduce every printed value")
                && n.contains("radius of the particle; E of the particle"))
    );
    let dt = table("timestep");
    assert_eq!(
        row(&dt, "dt_eq61/particle-wall").reading_mark(),
        Mark::Agrees
    );
    assert_eq!(
        row(&dt, "dt_eq61/particle-particle").reading_mark(),
        Mark::Agrees
    );
    assert!(dt.notes.iter().any(|n| n.contains(
        "eq 10 without the (1-nu^2) factors; R* (reduced radius); mass of one particle; v = 5.2 m/s"
    )));
    // capdem's own eq-61 candidates with m*, E*, R*: 3.61 ns and 4.14 ns (3 digits).
    assert!((row(&dt, "dt_eq61/particle-wall").capdem.unwrap() - 3.608).abs() < 1e-3);
    assert!((row(&dt, "dt_eq61/particle-particle").capdem.unwrap() - 4.138).abs() < 1e-3);
}

#[test]
fn size_distribution_counts_and_mass_match_tables_3_3_and_3_4() {
    let t = table("table_3_3_size_distribution");
    let mut off = 0.0;
    for r in t.rows.iter().filter(|r| r.key.starts_with("particles/")) {
        off += (r.capdem.unwrap() - r.printed.as_ref().unwrap().value).abs();
    }
    assert_eq!(off, 2.0, "one particle moved between two classes, no more");
    let a = table("table_3_4_agglomerate");
    let mass = row(&a, "mass");
    let sigma = mass.extras[0].unwrap();
    // Basis: the printed mass is one random draw; it must lie within 2σ of the expectation.
    assert!((mass.capdem.unwrap() - 0.302).abs() < 2.0 * sigma);
    assert_eq!(row(&a, "particles").mark(), Mark::Agrees);
}

#[test]
fn search_reports_when_nothing_reproduces() {
    let res = conventions::search(
        vec![conventions::Reading {
            name: "x".into(),
            values: vec![1.0, 2.0],
        }],
        &[
            data::Printed::parse("1.0").unwrap(),
            data::Printed::parse("3").unwrap(),
        ],
    );
    assert!(!res.reproduces_all());
    assert_eq!(res.missed_rows, vec![1]);
}

#[test]
fn tables_command_writes_markdown_csv_and_readme() {
    let dir = std::env::temp_dir().join(format!("capdem-golden-{}", std::process::id()));
    capdem::cli::tables::run(capdem::cli::tables::Args {
        output: dir.clone(),
    })
    .unwrap();
    for t in all_tables() {
        let md = std::fs::read_to_string(dir.join(format!("{}.md", t.id))).unwrap();
        assert!(md.contains(&t.title));
        let csv = std::fs::read_to_string(dir.join(format!("{}.csv", t.id))).unwrap();
        assert_eq!(csv.lines().count(), t.rows.len() + 1);
    }
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(readme.contains("88") && readme.contains("Tabor"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn committed_paper_tables_are_current() {
    // paper/tables/ is what `capdem tables` writes; regenerate it after changing src/golden/.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("paper/tables");
    let tables = all_tables();
    for t in &tables {
        let md = std::fs::read_to_string(dir.join(format!("{}.md", t.id))).unwrap();
        assert_eq!(
            md,
            t.to_markdown(),
            "paper/tables/{}.md is stale: run `capdem tables`",
            t.id
        );
    }
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert_eq!(
        readme,
        capdem::golden::tables::readme(&tables),
        "paper/tables/README.md is stale"
    );
}
