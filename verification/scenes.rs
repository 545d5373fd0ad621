//! Scenes end to end (issue 13): the thesis's scene file round-trips and gives the same bits
//! as no scene at every stage; a scene's materials move Δ as eqs 67–69 predict; a scene's
//! file travels with every result.

use capdem::agglomerate::formation::{AgglomerateFile, FormationSettings, form, form_scene};
use capdem::agglomerate::wet::{WetSettings, wet, wet_scene};
use capdem::impact::run::Impact;
use capdem::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn settings(particles: usize) -> FormationSettings {
    FormationSettings {
        particles,
        seed: 1,
        insertion_packing: 0.35,
        ..FormationSettings::default()
    }
}

/// The 300-particle dry agglomerate of the Δ check, formed once.
fn dry300() -> &'static AgglomerateFile {
    static DRY: OnceLock<AgglomerateFile> = OnceLock::new();
    DRY.get_or_init(|| form(&settings(300), |_, _, _| {}).expect("formation runs"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("capdem-scenes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The thesis's scene as `capdem scene thesis` writes it, parsed back.
fn thesis_file() -> Scene {
    let path = tmp("thesis.toml");
    capdem_ok(&["scene", "thesis", "--output", path.to_str().unwrap()]);
    capdem::scene::read(&path).unwrap()
}

fn capdem_ok(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_capdem"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "capdem {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn bits<T: serde::Serialize>(x: &T) -> Vec<u8> {
    bincode::serde::encode_to_vec(x, bincode::config::standard()).unwrap()
}

#[test]
fn thesis_scene_file_round_trips() {
    let read = thesis_file();
    assert_eq!(read, Scene::thesis());
    let again = Scene::parse(&read.to_toml()).unwrap();
    assert_eq!(again, read);
}

/// Formation, wetting and a stretch of impact with the thesis's scene file: bit for bit the
/// runs without a scene.
#[test]
fn the_thesis_scene_file_gives_the_same_bits_at_every_stage() {
    let file = thesis_file();
    let plain = dry300();
    let mut scene = file.clone();
    scene.set_formation(&settings(300));
    let with = form_scene(&scene, |_, _, _| {}).unwrap();
    // The whole file but the stages' wall-clock seconds.
    assert!(bits(&with.state) == bits(&plain.state), "formation state");
    assert_eq!(with.scene, plain.scene);
    assert_eq!((with.law, with.conventions), (plain.law, plain.conventions));
    assert_eq!(bits(&with.materials), bits(&plain.materials));

    let wet_plain = wet(plain, &WetSettings::new(0.001), |_, _| {}).unwrap();
    let mut scene = file.clone();
    scene.wetting.liquid_content = Some(0.001);
    let wet_with = wet_scene(
        plain,
        &scene,
        capdem::agglomerate::wet::WET_MAX_STEPS,
        |_, _| {},
    )
    .unwrap();
    assert!(
        bits(&wet_with.state) == bits(&wet_plain.state),
        "wetting state"
    );
    assert_eq!(wet_with.scene, wet_plain.scene);

    for agg in [plain, &wet_plain] {
        let mut a = Impact::new(agg, 2.0, None, None, 1e-6).unwrap();
        let mut scene = file.clone();
        scene.impact.velocity = Some(2.0);
        let mut b = Impact::from_scene(agg, &scene, None).unwrap();
        assert_eq!(a.ck.settings, b.ck.settings);
        a.sim.run(300).unwrap();
        b.sim.run(300).unwrap();
        assert!(
            bits(&a.sim.state()) == bits(&b.sim.state()),
            "{} impact state",
            agg.kind
        );
    }
}

/// Δ of one impact (eq 67: incident kinetic energy over the initial bonds' energy) and the
/// initial bonds, at the start of the run (neither changes after it).
fn delta(agg: &AgglomerateFile, scene: &Scene) -> (f64, Vec<(u32, u32)>) {
    let imp = Impact::from_scene(agg, scene, None).unwrap();
    let (a, _, _) = imp.analyse_now();
    (a.summary.delta.unwrap(), imp.ck.initial_bonds.clone())
}

/// Halving the particle's and the wall's work of adhesion halves W_pp and W_pw (eq 58), so the
/// eq-68 bond energy 0.6πa0²W (a0 ∝ W^{1/3}, eq 15) falls by 2^{5/3}: Δ of the same impact
/// rises by 2^{5/3}, with the same initial bonds. Tolerance 1e-12: a sum of 10³ bond energies
/// in the same order, rounding only.
#[test]
fn halving_the_work_of_adhesion_raises_dry_delta_by_two_to_the_five_thirds() {
    let agg = dry300();
    let mut scene = agg.scene().unwrap();
    scene.impact.velocity = Some(2.0);
    let (d1, bonds1) = delta(agg, &scene);
    for m in scene.particle_materials.iter_mut() {
        m.work_of_adhesion = m.work_of_adhesion.map(|w| 0.5 * w);
    }
    scene.wall_material.work_of_adhesion = scene.wall_material.work_of_adhesion.map(|w| 0.5 * w);
    let (d2, bonds2) = delta(agg, &scene);
    assert_eq!(bonds1, bonds2, "the same initial bonds");
    let ratio = d2 / d1;
    assert!(
        (ratio / 2f64.powf(5.0 / 3.0) - 1.0).abs() < 1e-12,
        "Δ ratio {ratio}, expected 2^(5/3) = {}",
        2f64.powf(5.0 / 3.0)
    );
}

/// The wet bond energy 2πRγ cos θ δ_eq (eq 69), δ_eq the Hertz overlap under that force
/// (∝ F^{2/3}), scales as γ^{5/3}: halving γ raises Δ by 2^{5/3}; bridges (the initial bonds)
/// do not depend on γ.
#[test]
fn halving_the_surface_tension_raises_wet_delta_by_two_to_the_five_thirds() {
    let wet_agg = wet(dry300(), &WetSettings::new(0.001), |_, _| {}).unwrap();
    let mut scene = wet_agg.scene().unwrap();
    scene.impact.velocity = Some(3.0);
    let (d1, bonds1) = delta(&wet_agg, &scene);
    scene.liquid.surface_tension = scene.liquid.surface_tension.map(|g| 0.5 * g);
    let (d2, bonds2) = delta(&wet_agg, &scene);
    assert_eq!(bonds1, bonds2);
    assert!(
        (d2 / d1 / 2f64.powf(5.0 / 3.0) - 1.0).abs() < 1e-12,
        "{}",
        d2 / d1
    );
}

fn run(dir: &Path, args: &[&str]) {
    let mut all = args.to_vec();
    all.push("--output");
    all.push(dir.to_str().unwrap());
    capdem_ok(&all);
}

/// Through the CLI: `form`, `wet` and `impact` with `--scene` of the thesis's file write the
/// same agglomerates and time series as without; the output folder holds the resolved scene
/// and summary.json its digest; the agglomerate carries its scene.
#[test]
fn cli_runs_with_the_thesis_scene_file_match_and_carry_their_scene() {
    let scene = tmp("cli_thesis.toml");
    capdem_ok(&["scene", "thesis", "--output", scene.to_str().unwrap()]);
    let scene = scene.to_str().unwrap();
    let (a, b) = (tmp("a.agg"), tmp("b.agg"));
    let form = [
        "form",
        "--particles",
        "60",
        "--seed",
        "2",
        "--insertion-packing",
        "0.35",
    ];
    run(&a, &form);
    let mut with = form.to_vec();
    with.extend(["--scene", scene]);
    run(&b, &with);
    // Same state, scene and materials (the stages' wall-clock seconds differ).
    let same = |x: &Path, y: &Path, what: &str| {
        let (x, y) = (
            AgglomerateFile::load(x).unwrap(),
            AgglomerateFile::load(y).unwrap(),
        );
        assert!(bits(&x.state) == bits(&y.state), "{what} state");
        assert_eq!(x.scene, y.scene, "{what} scene");
        assert!(bits(&x.materials) == bits(&y.materials), "{what} materials");
    };
    same(&a, &b, "form");
    let (wa, wb) = (tmp("wa.agg"), tmp("wb.agg"));
    run(
        &wa,
        &["wet", a.to_str().unwrap(), "--liquid-content", "0.001"],
    );
    run(
        &wb,
        &[
            "wet",
            b.to_str().unwrap(),
            "--liquid-content",
            "0.001",
            "--scene",
            scene,
        ],
    );
    same(&wa, &wb, "wet");
    for agg in [&a, &wa] {
        let (da, db) = (tmp("impact_a"), tmp("impact_b"));
        let common = [
            agg.to_str().unwrap(),
            "--velocity",
            "2",
            "--max-time",
            "4e-6",
        ];
        let mut x = vec!["impact"];
        x.extend(common);
        run(&da, &x);
        x.extend(["--scene", scene]);
        run(&db, &x);
        let series = |d: &Path| std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
        assert_eq!(series(&da), series(&db), "impact");
        let summary = |d: &Path| -> serde_json::Value {
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
        };
        let (sa, sb) = (summary(&da), summary(&db));
        assert_eq!(sa["scene_digest"], sb["scene_digest"]);
        assert_eq!(sa["delta"], sb["delta"]);
        // The folder's scene is the run's: read back, its digest is summary.json's.
        let resolved = capdem::scene::read(&db.join("scene.toml")).unwrap();
        assert_eq!(sb["scene_digest"], resolved.digest());
        assert_eq!(resolved.impact.velocity, Some(2.0));
        assert_eq!(sb["provenance"]["overrides"][0], "--velocity 2");
    }
    let agg = AgglomerateFile::load(&a).unwrap();
    assert_eq!(agg.scene().unwrap().formation.particles, 60);
}
