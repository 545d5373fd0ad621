//! Reliability (issue 18): every bad or extreme command line of
//! verification/fixtures/cli/*.txt exits with status 2 and its message (or runs, for `# ok`),
//! with no panic (101), abort (134) or hang; decoded data is validated; a finished run stays
//! finished.
//!
//! A fixture is two lines: `# error: MESSAGE` (a part of stderr's last line) or `# ok`, then
//! the arguments, with `{dry}`, `{wet}` (paper/timestep/agglomerates), `{tmp}`, `{fixtures}`
//! and the generated bad files (`{short}`, `{ck}`, `{table_*}`, ...) substituted.

use capdem::agglomerate::formation::AgglomerateFile;
use capdem::engine::ContactId;
use capdem::io::checkpoint;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const BIN: &str = env!("CARGO_BIN_EXE_capdem");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn dry_path() -> PathBuf {
    root().join("paper/timestep/agglomerates/dry300.ck")
}

fn wet_path() -> PathBuf {
    root().join("paper/timestep/agglomerates/wet300.ck")
}

fn tmp() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("capdem-reliability-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    })
}

fn run(args: &[String]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().expect("capdem runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// An agglomerate edited after decoding and saved with a valid checksum.
fn edited(name: &str, edit: impl FnOnce(&mut AgglomerateFile)) -> PathBuf {
    let mut a = AgglomerateFile::load(&dry_path()).unwrap();
    edit(&mut a);
    let path = tmp().join(name);
    checkpoint::save(&path, &a).unwrap();
    path
}

/// The shipped capillary table with one JSON edit.
fn edited_table(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("paper/young_laplace/capillary_table.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    edit(&mut v);
    let path = tmp().join(name);
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    path
}

/// The placeholders of the fixtures, generated once.
fn placeholders() -> &'static Vec<(String, String)> {
    static P: OnceLock<Vec<(String, String)>> = OnceLock::new();
    P.get_or_init(|| {
        let t = tmp();
        std::fs::write(t.join("a_file"), b"not a directory").unwrap();
        // An impact checkpoint: the setup and its first sample only.
        let ck_dir = t.join("ck_source");
        let (code, _, err) = run(&[
            "impact".into(),
            dry_path().display().to_string(),
            "--velocity".into(),
            "3".into(),
            "--stop-after-samples".into(),
            "0".into(),
            "--output".into(),
            ck_dir.display().to_string(),
        ]);
        assert_eq!(code, 0, "{err}");
        let short = edited("short.agg", |a| {
            a.state.particles.mass.pop();
        });
        let bad_bond = edited("bad_bond.agg", |a| {
            let h = a.state.contacts[0].1.clone();
            a.state.contacts.insert(0, (ContactId::Pair(0, 300), h));
        });
        let bad_radius = edited("bad_radius.agg", |a| {
            a.state.particles.radius[7] = -1e-5;
        });
        // The agglomerate fuzz target's first crash (an abort: 1e14 bytes asked by the
        // characterisation's grid): one particle far from the others.
        let far = edited("far_particle.agg", |a| {
            a.state.particles.position[5] = capdem::state::Vec3::new(1.0, 0.0, 0.0);
        });
        let short_grid = edited_table("short_grid.json", |v| {
            v["grid"]["size_ratio"].as_array_mut().unwrap().pop();
            v["grid"]["ln_volume"].as_array_mut().unwrap().pop();
        });
        let huge = edited_table("huge.json", |v| v["force_ratio"][17] = 1e308.into());
        let negative = edited_table("negative.json", |v| v["rupture_ratio"][3] = (-0.9).into());
        let not_monotone = edited_table("not_monotone.json", |v| {
            v["grid"]["contact_angle"][2] = 0.1.into()
        });
        let p = |k: &str, v: &Path| (format!("{{{k}}}"), v.display().to_string());
        vec![
            p("dry", &dry_path()),
            p("wet", &wet_path()),
            p("tmp", t),
            p("fixtures", &root().join("verification/fixtures")),
            p("ck", &ck_dir.join("checkpoint.ck")),
            p("short", &short),
            p("bad_bond", &bad_bond),
            p("bad_radius", &bad_radius),
            p("far", &far),
            p("table_short_grid", &short_grid),
            p("table_huge", &huge),
            p("table_negative", &negative),
            p("table_not_monotone", &not_monotone),
        ]
    })
}

fn substitute(s: &str) -> String {
    placeholders()
        .iter()
        .fold(s.to_string(), |s, (k, v)| s.replace(k, v))
}

#[test]
fn cli_fixtures_refuse_clearly_or_run() {
    let dir = root().join("verification/fixtures/cli");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    names.sort();
    assert!(names.len() >= 30, "{} fixtures", names.len());
    let mut failures = Vec::new();
    for path in &names {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let expect = lines.next().unwrap();
        let args: Vec<String> = substitute(lines.next().unwrap())
            .split_whitespace()
            .map(String::from)
            .collect();
        let (code, _, err) = run(&args);
        let last = err.lines().last().unwrap_or("").to_string();
        let name = path.file_name().unwrap().to_string_lossy();
        let ok = match expect.strip_prefix("# error: ") {
            Some(msg) => code == 2 && last.contains(&substitute(msg)),
            None => {
                assert_eq!(expect, "# ok", "{name}: first line");
                code == 0
            }
        };
        if !ok {
            failures.push(format!("{name}: exit {code}, stderr ends '{last}'"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// 30 µs at 3 m/s: past the stopping rule's window (max(10 µs, R/(2V)) = 26 µs for dry300),
/// so summary.json judges every criterion (none before the first window), 61 samples.
fn impact_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = vec![
        "impact".into(),
        dry_path().display().to_string(),
        "--velocity".into(),
        "3".into(),
        "--max-time".into(),
        "3e-5".into(),
        "--checkpoint-every".into(),
        "2".into(),
        "--output".into(),
        out.display().to_string(),
    ];
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn resume_args(out: &Path) -> Vec<String> {
    vec![
        "impact".into(),
        "--resume".into(),
        "--output".into(),
        out.display().to_string(),
    ]
}

/// `--resume` of a finished impact: summary.json byte-identical, nothing simulated (no new
/// dump, the checkpoint untouched). A run interrupted before its completion marker (after
/// 3 samples, and after 57 of its 61) resumes to the same summary.
#[test]
fn a_finished_run_stays_finished() {
    let full = tmp().join("resume_full");
    let (code, _, err) = run(&impact_args(&full, &[]));
    assert_eq!(code, 0, "{err}");
    let summary = std::fs::read(full.join("summary.json")).unwrap();
    // summary.json says how the rule judged the last sample, criterion by criterion.
    let v: serde_json::Value = serde_json::from_slice(&summary).unwrap();
    let criteria = v["stopping"]["criteria"].as_array().unwrap();
    let names: Vec<&str> = criteria
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "min_time",
            "capture_ratio",
            "damage_ratio",
            "kinetic_energy",
            "fragmented"
        ]
    );
    let all_met = criteria.iter().all(|c| c["met"] == true);
    match v["stopping"]["verdict"].as_str().unwrap() {
        "Converged" => assert!(all_met, "{}", v["stopping"]),
        "TimeCap" => assert!(!all_met, "{}", v["stopping"]),
        other => panic!("verdict {other}"),
    }
    let ck = std::fs::read(full.join("checkpoint.ck")).unwrap();
    let files = |d: &Path| {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        v.sort();
        v
    };
    let before = files(&full);
    let (code, _, err) = run(&resume_args(&full));
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("nothing simulated"), "{err}");
    assert_eq!(std::fs::read(full.join("summary.json")).unwrap(), summary);
    assert_eq!(std::fs::read(full.join("checkpoint.ck")).unwrap(), ck);
    assert_eq!(files(&full), before);
    for k in ["3", "57"] {
        let cut = tmp().join(format!("resume_cut{k}"));
        let (code, _, err) = run(&impact_args(&cut, &["--stop-after-samples", k]));
        assert_eq!(code, 0, "{err}");
        assert!(!cut.join("summary.json").exists());
        let (code, _, err) = run(&resume_args(&cut));
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            std::fs::read(cut.join("summary.json")).unwrap(),
            summary,
            "cut after {k} samples"
        );
    }
}

/// A forced step above the stable estimate runs (here in free flight, 1 mm off the wall) and
/// is recorded in summary.json with the estimate.
#[test]
fn a_forced_time_step_is_recorded() {
    let out = tmp().join("forced");
    let args: Vec<String> = [
        "impact",
        &dry_path().display().to_string(),
        "--velocity",
        "3",
        "--gap",
        "1e-3",
        "--time-step",
        "1e-6",
        "--force-time-step",
        "--max-time",
        "3e-6",
        "--dump-every",
        "0",
        "--output",
        &out.display().to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let f = &s["forced_time_step"];
    assert_eq!(f["time_step_s"], 1e-6);
    assert!(f["stable_estimate_s"].as_f64().unwrap() < 1e-6);
    // Without the flag the same line is refused.
    let refused: Vec<String> = args
        .into_iter()
        .filter(|a| a != "--force-time-step")
        .collect();
    let (code, _, err) = run(&refused);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--force-time-step runs it anyway"), "{err}");
}

/// The core-porosity grid is bounded (issue 18 fuzzing: `wet` of a state blown apart by its
/// step asked `characterise::core_porosity` for 5.4e12 bytes; a tiny radius made its loop
/// endless). A scattered state is refused naming the grid's points and the bound, and the
/// committed 4000-particle agglomerate keeps its characterisation bit for bit.
#[test]
fn regression_core_porosity_grid_asked_5e12_bytes_and_looped_forever() {
    use capdem::agglomerate::characterise::{MAX_POROSITY_POINTS, characterise};
    use capdem::analysis::{BondKind, BondModel};
    let model = BondModel::thesis(BondKind::Dry);
    // The thesis-size agglomerate: the values of its committed report (written by `capdem
    // form`), exactly.
    let a = AgglomerateFile::load(&root().join("paper/agglomerates/dry4000.ck")).unwrap();
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("paper/agglomerates/dry4000.ck.json")).unwrap(),
    )
    .unwrap();
    let c = characterise(&a.state.particles, &[], &model).unwrap();
    let r = &report["characterisation"];
    assert_eq!(c.particles, 4000);
    assert_eq!(c.porosity_core, r["porosity_core"].as_f64().unwrap());
    assert_eq!(
        c.porosity_gyration,
        r["porosity_gyration"].as_f64().unwrap()
    );
    assert_eq!(
        c.equivalent_radius_m,
        r["equivalent_radius_m"].as_f64().unwrap()
    );
    // Its grid, (2⌊(R/2)/(r_min/4)⌋ + 1)³ points, is well inside the bound.
    let points = (2.0 * (2.0 * c.equivalent_radius_m / c.radius_min_m).floor() + 1.0).powi(3);
    assert_eq!(points, 143f64.powi(3));
    assert!(points * 30.0 < MAX_POROSITY_POINTS);
    // Scattered: one particle of dry300's first 20 moved 1 m away (5.4e12 bytes before), a
    // radius of 1e-300 m (an endless loop), a position that is not a number.
    let d = AgglomerateFile::load(&dry_path()).unwrap();
    let mut p = capdem::state::Particles::default();
    for i in 0..20 {
        let s = &d.state.particles;
        p.push(s.position[i], s.radius[i], 2500.0, 0);
    }
    let mut far = p.clone();
    far.position[3] = capdem::state::Vec3::new(1.0, 0.0, 0.0);
    let e = characterise(&far, &[], &model).unwrap_err().to_string();
    assert!(
        e.starts_with("invalid core porosity grid points: ")
            && e.contains("is outside the valid range [1, 1e8] (the ball of radius"),
        "{e}"
    );
    let mut tiny = p.clone();
    tiny.radius[7] = 1e-300;
    let e = characterise(&tiny, &[], &model).unwrap_err().to_string();
    assert!(e.contains("sampled every 2.5e-301 m"), "{e}");
    let mut nan = p.clone();
    nan.position[0] = capdem::state::Vec3::new(f64::NAN, 0.0, 0.0);
    let e = characterise(&nan, &[], &model).unwrap_err().to_string();
    assert!(e.contains("NaN is outside the valid range [1, 1e8]"), "{e}");
    // The 20 particles as they are: characterised.
    assert!(characterise(&p, &[], &model).unwrap().porosity_core < 1.0);
}

/// The exact solver's fold search after the first thinner neck fails (issue 18 fuzzing:
/// `bridge rupture --model young-laplace` indexed a 2-point history at n − 3 and panicked;
/// the command line now refuses these volumes by the pendular limit, the library returns).
#[test]
fn regression_young_laplace_fold_search_panicked_after_a_failed_first_thinning() {
    use capdem::capillary::young_laplace::{BridgeSpec, SolverOptions, rupture};
    for (r1, r2, volume) in [(1e-5, None, 2.2e-8), (3.53e-11, Some(1e-5), 9.75e-25)] {
        let spec = BridgeSpec::new(r1, r2, volume, 0.0, 0.0, 0.073);
        // Before the fix: index out of bounds; now a result or a typed error.
        let r = std::panic::catch_unwind(|| rupture(&spec, SolverOptions::default()));
        assert!(r.is_ok(), "{spec}: panicked");
    }
}
