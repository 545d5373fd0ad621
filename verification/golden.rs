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

/// The thesis item a text cites first: "Table 3:1", "Appendix A.2" or "section 3.3.1.1".
fn cited_item(text: &str) -> Option<String> {
    let mut found: Vec<(usize, String)> = Vec::new();
    let run = |rest: &str, allowed: &dyn Fn(char) -> bool| -> String {
        rest.chars().take_while(|&c| allowed(c)).collect::<String>()
    };
    for (i, _) in text.match_indices("Table ") {
        let n = run(&text[i + 6..], &|c| c.is_ascii_digit() || c == ':');
        let parts: Vec<&str> = n.split(':').collect();
        if parts.len() == 2 && parts.iter().all(|p| !p.is_empty()) {
            found.push((i, format!("Table {n}")));
        }
    }
    for (i, _) in text.match_indices("Appendix A.") {
        let n = run(&text[i + 11..], &|c| c.is_ascii_digit());
        if !n.is_empty() {
            found.push((i, format!("Appendix A.{n}")));
        }
    }
    for (i, _) in text.match_indices("section ") {
        let n = run(&text[i + 8..], &|c| c.is_ascii_digit() || c == '.');
        let n = n.trim_end_matches('.');
        if n.contains('.') {
            found.push((i, format!("section {n}")));
        }
    }
    found
        .into_iter()
        .min_by_key(|(i, _)| *i)
        .map(|(_, item)| item)
}

/// Every "line N" and "lines A-B" of a text, as (A, B), in the order they are written.
fn line_ranges(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for word in ["line ", "lines "] {
        for (i, _) in text.match_indices(word) {
            if text[..i]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphabetic())
            {
                continue;
            }
            let rest = &text[i + word.len()..];
            let a: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
            let Ok(first) = a.parse::<usize>() else {
                continue;
            };
            let last = rest[a.len()..]
                .strip_prefix('-')
                .map(|r| {
                    r.chars()
                        .take_while(|c| c.is_ascii_digit())
                        .collect::<String>()
                })
                .and_then(|b| b.parse::<usize>().ok())
                .unwrap_or(first);
            out.push((i, first, last));
        }
    }
    out.sort();
    out.into_iter().map(|(_, a, b)| (a, b)).collect()
}

/// Every equation number cited as "eq N", "eqs N, M", "eqs N/M" or "eqs N-M".
fn cited_equations(text: &str) -> Vec<usize> {
    let mut out = Vec::new();
    for word in ["eq ", "eqs "] {
        for (i, _) in text.match_indices(word) {
            if text[..i]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphabetic())
            {
                continue;
            }
            let mut rest = &text[i + word.len()..];
            loop {
                let n: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
                let Ok(a) = n.parse::<usize>() else { break };
                rest = &rest[n.len()..];
                let mut last = a;
                if let Some(r) = rest.strip_prefix('-') {
                    let m: String = r.chars().take_while(|c| c.is_ascii_digit()).collect();
                    if let Ok(b) = m.parse::<usize>() {
                        last = b;
                        rest = &r[m.len()..];
                    }
                }
                out.extend(a..=last);
                match [", ", "/"].iter().find_map(|sep| rest.strip_prefix(sep)) {
                    Some(r) if r.starts_with(|c: char| c.is_ascii_digit()) => rest = r,
                    _ => break,
                }
            }
        }
    }
    out
}

/// The comment block a golden file opens with, and its `title` and `source` lines: where it
/// says what it holds and where the thesis prints it.
fn header(text: &str) -> String {
    let comments = text.lines().take_while(|l| l.starts_with('#'));
    let fields = text
        .lines()
        .filter(|l| l.starts_with("title = ") || l.starts_with("source = "));
    comments.chain(fields).collect::<Vec<_>>().join("\n")
}

/// The thesis item a golden file's name promises: table_3_1_* is Table 3:1, appendix_a2_* is
/// Appendix A.2, the others (tabor, timestep) a section.
fn item_of_file_name(name: &str) -> Option<String> {
    let parts: Vec<&str> = name.split(['_', '.']).collect();
    match parts.as_slice() {
        ["table", a, b, ..] => Some(format!("Table {a}:{b}")),
        ["appendix", a, ..] => Some(format!("Appendix A.{}", a.trim_start_matches('a'))),
        _ => None,
    }
}

#[test]
fn every_golden_file_loads_and_cites_the_thesis() {
    // Each file names, in its opening comment, the thesis table, appendix or section its
    // numbers come from (the one its file name says) and the thesis.txt lines that print
    // them; a TOML's `source` repeats that citation.
    for (name, text) in FILES {
        let head = header(text);
        let item = cited_item(&head).unwrap_or_else(|| panic!("{name} cites no thesis item"));
        match item_of_file_name(name) {
            Some(expected) => assert_eq!(item, expected, "{name}"),
            None => assert!(item.starts_with("section "), "{name}: {item}"),
        }
        let ranges = line_ranges(&head);
        assert!(
            head.contains("thesis.txt lines") && !ranges.is_empty(),
            "{name} gives no thesis.txt lines"
        );
        for (a, b) in &ranges {
            assert!(0 < *a && a <= b, "{name}: lines {a}-{b}");
        }
        if name.ends_with(".toml") && name != "table_3_3_size_distribution.toml" {
            let f = data::load(name);
            assert!(!f.values.is_empty(), "{name}");
            assert_eq!(
                cited_item(&f.source).as_deref(),
                Some(item.as_str()),
                "{name}"
            );
            assert_eq!(line_ranges(&f.source).first(), ranges.first(), "{name}");
            for v in &f.values {
                v.number(); // every printed value parses
            }
        }
    }
    assert_eq!(data::size_table().classes.len(), 5);
    assert_eq!(data::csv_table("table_4_1_fragmented.csv").rows.len(), 7);
    assert_eq!(data::csv_table("table_4_2_fragments.csv").rows.len(), 7);
}

/// The thesis text, where the README's introduction says it lies (`CAPDEM_THESIS` overrides), if present.
fn thesis_text() -> Option<String> {
    let path = std::env::var_os("CAPDEM_THESIS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/seed/thesis.txt")
        });
    std::fs::read_to_string(path).ok()
}

/// Whether `line` holds `number` as a whole number (not inside a longer one: "65" is not in
/// "1.65", "650" or "65.0").
fn has_number(line: &str, number: &str) -> bool {
    let b = line.as_bytes();
    line.match_indices(number).any(|(i, _)| {
        let before = i.checked_sub(1).map(|k| b[k]);
        let after = b.get(i + number.len()).copied();
        let after_next = b.get(i + number.len() + 1).copied();
        let joined_before = before.is_some_and(|c| c.is_ascii_digit() || c == b'.');
        let joined_after = after.is_some_and(|c| c.is_ascii_digit())
            || (after == Some(b'.') && after_next.is_some_and(|c| c.is_ascii_digit()));
        !(joined_before || joined_after)
    })
}

/// Every printed value of a golden file, as printed.
fn printed_values(name: &str) -> Vec<String> {
    if name == "table_3_3_size_distribution.toml" {
        let t = data::size_table();
        let mut v: Vec<String> = t
            .classes
            .iter()
            .flat_map(|c| {
                [
                    &c.cumulative_percent,
                    &c.range_percent,
                    &c.particles,
                    &c.particles_unshifted,
                ]
            })
            .chain(t.atd_ranges.iter().flat_map(|a| {
                [
                    &a.cumulative_percent,
                    &a.mass_percent,
                    &a.relative_mass_percent,
                ]
            }))
            .cloned()
            .collect();
        v.push(t.share_above.printed_percent.clone());
        v
    } else if name.ends_with(".csv") {
        data::csv_table(name)
            .rows
            .iter()
            .flat_map(|r| r.values().cloned())
            .filter(|c| !c.is_empty() && c != "-" && c != "*")
            .collect()
    } else {
        data::load(name)
            .values
            .iter()
            .map(|v| v.as_printed.clone().unwrap_or_else(|| v.printed.clone()))
            .collect()
    }
}

#[test]
fn golden_citations_point_at_their_table_in_the_thesis_text() {
    let Some(thesis) = thesis_text() else {
        eprintln!("thesis text not found (see the README; or set CAPDEM_THESIS): skipped");
        return;
    };
    let lines: Vec<&str> = thesis.lines().collect();
    // Basis of the window: the files' line numbers are off by up to 10 lines against this
    // copy of the text (the Tabor numbers 60/65 sit on line 1936, cited as 1916–1926; Table
    // 3:1's last rows on 1776–1778, cited to 1775); 12 lines stay inside the cited table.
    const WINDOW: usize = 12;
    let near = |ranges: &[(usize, usize)], hit: &dyn Fn(&str) -> bool| {
        ranges.iter().any(|&(a, b)| {
            let lo = a.saturating_sub(WINDOW).max(1);
            let hi = (b + WINDOW).min(lines.len());
            (lo..=hi).any(|k| hit(lines[k - 1]))
        })
    };
    for (name, text) in FILES {
        let head = header(text);
        let first = &line_ranges(&head)[..1];
        let mut ranges = line_ranges(text);
        ranges.sort();
        ranges.dedup();
        for &(a, b) in &ranges {
            assert!(
                b <= lines.len(),
                "{name}: lines {a}-{b} beyond the thesis's {}",
                lines.len()
            );
        }
        // The table or appendix caption, or the numbered section heading, at the first cited
        // range. The text prints no number for some headings (3.3.2.3, "Simulation time
        // step"): a section whose number it never prints is held by its equations below.
        let item = cited_item(&head).unwrap();
        match item.strip_prefix("section ") {
            None => assert!(
                near(first, &|l: &str| l.contains(item.as_str())),
                "{name}: {item} not printed near lines {first:?}"
            ),
            Some(number) => {
                let heading = |l: &str| {
                    l.trim_start()
                        .strip_prefix(number)
                        .is_some_and(|r| r.starts_with(' '))
                };
                if lines.iter().any(|l| heading(l)) {
                    assert!(
                        near(first, &heading),
                        "{name}: {item} heading not near {first:?}"
                    );
                } else {
                    assert!(
                        !cited_equations(&head).is_empty(),
                        "{name}: {item} unchecked"
                    );
                }
            }
        }
        // Every equation the header cites is labelled "(N)" near the cited lines.
        for n in cited_equations(&head) {
            let label = format!("({n})");
            assert!(
                near(&ranges, &|l: &str| l.contains(label.as_str())),
                "{name}: eq {n} not near its cited lines"
            );
        }
        // Every printed value is printed there.
        for v in printed_values(name) {
            assert!(
                near(&ranges, &|l: &str| has_number(l, &v)),
                "{name}: {v} not printed near lines {ranges:?}"
            );
        }
    }
}

/// The engine's materials are the thesis's Table 3:1 as golden/ holds it: each printed value
/// (times its `si` factor) equals every field of `Materials::table_3_1()` it feeds, and those
/// are what a simulation gets by default; every value of the golden file is either such an
/// input or named as none. A change on either side fails here.
#[test]
fn engine_materials_are_table_3_1_as_golden_prints_it() {
    use capdem::contact::LawKind;
    use capdem::engine::SimConfig;
    use capdem::material::Materials;
    let golden = data::load("table_3_1_materials.toml");
    let m = Materials::table_3_1();
    assert_eq!(SimConfig::new(LawKind::DryJkr, 1e-10).materials, m);
    assert_eq!(Materials::default(), m);
    assert_eq!(m.particles.len(), 1);
    let (p, w, pp, pw, l) = (
        m.particles[0],
        m.wall,
        m.particle_particle,
        m.particle_wall,
        m.liquid,
    );
    let inputs: [(&str, &[f64]); 15] = [
        ("particle_youngs_modulus", &[p.young_modulus]),
        ("wall_youngs_modulus", &[w.young_modulus]),
        ("particle_poisson_ratio", &[p.poisson_ratio]),
        ("wall_poisson_ratio", &[w.poisson_ratio]),
        ("particle_density", &[p.density]),
        ("restitution_particle_particle", &[pp.restitution]),
        ("restitution_particle_wall", &[pw.restitution]),
        ("particle_interface_energy", &[p.surface_energy]),
        ("wall_interface_energy", &[w.surface_energy]),
        ("friction_particle_particle", &[pp.friction]),
        ("friction_particle_wall", &[pw.friction]),
        // Printed for particle–wall; the engine uses it for particle–particle too (its label).
        (
            "rolling_friction",
            &[pp.rolling_friction, pw.rolling_friction],
        ),
        ("contact_angle", &[p.contact_angle, w.contact_angle]),
        ("surface_tension", &[l.surface_tension]),
        ("liquid_viscosity", &[l.viscosity]),
    ];
    // D0 enters only the Tabor number (golden/tabor.toml), not a contact law.
    let not_inputs = ["equilibrium_separation"];
    for v in &golden.values {
        assert!(
            inputs.iter().any(|(k, _)| *k == v.key) || not_inputs.contains(&v.key.as_str()),
            "golden value {} is tied to no engine field",
            v.key
        );
    }
    for (key, fields) in inputs {
        let e = golden.get(key);
        let si = e.si.unwrap_or_else(|| panic!("{key} lacks `si`"));
        let printed = e.number().value * si;
        for &field in fields {
            // Basis: the printed number times its unit factor is rounded twice (parse,
            // product), the engine's literal once (5° through to_radians: one product):
            // within 2 ulp.
            assert!(
                (field - printed).abs() <= 2.0 * f64::EPSILON * printed.abs(),
                "{key}: engine {field}, golden {} {} = {printed}",
                e.printed,
                e.unit
            );
        }
    }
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
