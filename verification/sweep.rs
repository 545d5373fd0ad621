//! The sweep end to end through the `capdem` binary, on a 40-particle agglomerate: a sweep
//! run in two shards, out of order, collects to exactly the same
//! results as one process and as two tasks at once (`--jobs 2`), and a finished case is
//! never run again (a killed shard resuming
//! is tested in `src/sweep/mod.rs`); collect and `sweep figures` write Figs 4:5–4:7 and the
//! regime borders.

use std::path::{Path, PathBuf};
use std::process::Command;

fn capdem(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_capdem"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "capdem {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn fresh(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capdem-sweep-e2e-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A 40-particle plan reduced to two cases (dry and wet at 2 m/s) to keep CI short.
fn plan(dir: &Path) {
    capdem(&[
        "sweep",
        "plan",
        "--output",
        dir.to_str().unwrap(),
        "--particles",
        "40",
    ]);
    let path = dir.join("plan.json");
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let cases = plan["cases"].as_array_mut().unwrap();
    cases.retain(|c| c["velocity"] == 2.0);
    assert_eq!(cases.len(), 2);
    std::fs::write(&path, serde_json::to_string(&plan).unwrap()).unwrap();
}

#[test]
fn sharded_and_resumed_sweep_collects_like_one_process() {
    let single = fresh("single");
    plan(&single);
    capdem(&["sweep", "run", single.to_str().unwrap()]);
    capdem(&["sweep", "collect", single.to_str().unwrap()]);
    let reference = std::fs::read_to_string(single.join("results.csv")).unwrap();
    assert_eq!(reference.lines().count(), 3, "{reference}");

    let sharded = fresh("sharded");
    plan(&sharded);
    let d = sharded.to_str().unwrap();
    capdem(&["sweep", "run", d, "--shard", "2/2"]);
    // Collecting an unfinished sweep is refused, naming what is missing.
    let early = Command::new(env!("CARGO_BIN_EXE_capdem"))
        .args(["sweep", "collect", d])
        .output()
        .unwrap();
    assert!(!early.status.success());
    assert!(String::from_utf8_lossy(&early.stderr).contains("dry_v2_seed1"));
    capdem(&["sweep", "run", d, "--shard", "1/2"]);
    // Everything is done: a rerun runs nothing.
    let again = capdem(&["sweep", "run", d]);
    assert!(String::from_utf8_lossy(&again.stderr).contains("ran 0"));
    capdem(&["sweep", "collect", d]);
    assert_eq!(
        std::fs::read_to_string(sharded.join("results.csv")).unwrap(),
        reference
    );

    // Two tasks at once in one process: the same table, and the wetting done once.
    let jobs = fresh("jobs");
    plan(&jobs);
    let j = jobs.to_str().unwrap();
    let log = capdem(&["sweep", "run", j, "--jobs", "2"]);
    let log = String::from_utf8_lossy(&log.stderr);
    assert_eq!(log.matches("wetting the").count(), 1, "{log}");
    capdem(&["sweep", "collect", j]);
    assert_eq!(
        std::fs::read_to_string(jobs.join("results.csv")).unwrap(),
        reference
    );
    let zero = Command::new(env!("CARGO_BIN_EXE_capdem"))
        .args(["sweep", "run", j, "--jobs", "0"])
        .output()
        .unwrap();
    assert!(!zero.status.success());
    let zero = String::from_utf8_lossy(&zero.stderr);
    assert!(
        zero.contains("--jobs") && zero.contains("[1, 256]"),
        "{zero}"
    );
    std::fs::remove_dir_all(jobs).unwrap();

    // Collect also drew the figures and the borders into the sweep folder.
    for name in [
        "fig_4_5.svg",
        "fig_4_6.svg",
        "fig_4_7.svg",
        "regime_borders.md",
    ] {
        assert!(sharded.join(name).is_file(), "{name}");
    }
    // Two sweeps holding the same runs are refused, naming the repeated case.
    let twice = Command::new(env!("CARGO_BIN_EXE_capdem"))
        .args(["sweep", "figures", d, single.to_str().unwrap(), "--output"])
        .arg(sharded.join("figures"))
        .output()
        .unwrap();
    assert!(!twice.status.success());
    assert!(String::from_utf8_lossy(&twice.stderr).contains("repeats case dry_v2_seed1"));
    // One sweep: the combined table, the figures and the borders, each naming the command.
    let out = sharded.join("figures");
    capdem(&["sweep", "figures", d, "--output", out.to_str().unwrap()]);
    let table = std::fs::read_to_string(out.join("tables_4_1_4_2.md")).unwrap();
    assert_eq!(
        table
            .lines()
            .filter(|l| l.starts_with("| dry | 2 |"))
            .count(),
        1
    );
    let md = std::fs::read_to_string(out.join("regime_borders.md")).unwrap();
    assert!(md.contains("capdem sweep figures"), "{md}");
    // The thesis's dry critical velocity (1 + 0.2/24.7 m/s, see src/sweep/figures.rs).
    assert!(
        md.contains("| dry | 3 % |") && md.contains("1.008 m/s"),
        "{md}"
    );

    std::fs::remove_dir_all(single).unwrap();
    std::fs::remove_dir_all(sharded).unwrap();
}

/// The plan's scene (`sweep plan --scene`) wets with its own `[wetting]`: integration,
/// CG tolerance and time cap reach the wet agglomerate (the sweep used `capdem wet`'s
/// defaults in their place before, a 5 ms cap among them).
#[test]
fn sweep_wets_with_the_plan_scenes_wetting() {
    let dir = fresh("wetting");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.with_extension("toml");
    std::fs::write(
        &scene,
        "[wetting]\nviscous_integration = \"implicit_global_iterative\"\n\
         cg_tolerance = 1e-4\nmax_time = 2e-7\n",
    )
    .unwrap();
    let d = dir.join("sweep");
    capdem(&[
        "sweep",
        "plan",
        "--output",
        d.to_str().unwrap(),
        "--particles",
        "40",
        "--scene",
        scene.to_str().unwrap(),
    ]);
    let path = d.join("plan.json");
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let cases = plan["cases"].as_array_mut().unwrap();
    cases.retain(|c| c["velocity"] == 2.0 && c["liquid_content"] == 0.001);
    assert_eq!(cases.len(), 1);
    std::fs::write(&path, serde_json::to_string(&plan).unwrap()).unwrap();
    capdem(&["sweep", "run", d.to_str().unwrap()]);
    let wet = capdem::agglomerate::formation::AgglomerateFile::load(
        &d.join("agglomerates/wet0.001_seed1.agg"),
    )
    .unwrap();
    let stage = wet.stages.last().unwrap();
    assert_eq!(stage.name, "wetting");
    let w = wet.scene().unwrap().wetting;
    // Stopped at the cap, which is read between rest checks (a 40-particle wetting takes
    // microseconds to rest): one round of checks.
    assert!(!stage.at_rest);
    assert!(stage.steps <= w.rest.check_every, "{} steps", stage.steps);
    assert_eq!(
        w.viscous_integration,
        capdem::engine::ViscousIntegration::ImplicitGlobalIterative
    );
    assert_eq!(w.cg_tolerance, 1e-4);
    assert_eq!(w.liquid_content, Some(0.001));
    std::fs::remove_dir_all(dir).unwrap();
    std::fs::remove_file(scene).unwrap();
}
