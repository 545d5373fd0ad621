//! The pipeline end to end on a small agglomerate: formation, wetting, characterisation,
//! checkpoints, and impacts asserting physical sense (issue 5).
//!
//! One 150-particle dry agglomerate (seed 3) and its 0.1 % wet twin are formed once and shared
//! by the tests of this binary.

use capdem::agglomerate::characterise::characterise;
use capdem::agglomerate::formation::{AgglomerateFile, FormationSettings, form};
use capdem::agglomerate::wet::{WetSettings, wet};
use capdem::analysis::{BondKind, BondModel, Summary};
use capdem::engine::ViscousIntegration;
use capdem::impact::pair_bonds_of_state;
use capdem::impact::run::{Impact, ImpactCheckpoint, default_stopping};
use capdem::io::checkpoint::{self, CheckpointError};
use capdem::state::{Particles, Vec3};
use std::sync::OnceLock;

const N: usize = 150;

fn dry() -> &'static AgglomerateFile {
    static DRY: OnceLock<AgglomerateFile> = OnceLock::new();
    DRY.get_or_init(|| {
        let s = FormationSettings {
            particles: N,
            seed: 3,
            insertion_packing: 0.35,
            ..FormationSettings::default()
        };
        form(&s, |_, _, _| {}).expect("formation runs")
    })
}

fn wet_one() -> &'static AgglomerateFile {
    static WET: OnceLock<AgglomerateFile> = OnceLock::new();
    WET.get_or_init(|| wet(dry(), &WetSettings::new(0.001), |_, _| {}).expect("wetting runs"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("capdem-pipeline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Table 3:4's characterisation of a dry agglomerate file, from its bonds.
fn characterise_dry(a: &AgglomerateFile) -> capdem::agglomerate::characterise::Characterisation {
    let bonds = pair_bonds_of_state(&a.state, a.law);
    characterise(
        &a.state.particles,
        &bonds,
        &BondModel::thesis(BondKind::Dry),
    )
    .unwrap()
}

/// An impact run to its verdict with the default rule, its cap at `cap` × (gap + R)/V.
fn impact(agg: &AgglomerateFile, velocity: f64, cap: f64) -> Summary {
    let mut imp = Impact::new(agg, velocity, None, None, 1e-6).unwrap();
    let rule = imp.ck.settings.stopping;
    imp.ck.settings.stopping.max_time = cap * rule.min_time;
    let out = imp.run(None, None, |_| {}).unwrap().unwrap();
    out.analysis.summary
}

/// 300 particles of seed 1 kept a steady 5.7 mm/s for 4 ms of each stage while twisting
/// about single bonds was free (the thesis's rolling torque); with the formation law's
/// twisting torque both stages reach rest. The file numbers them along the Morton curve of
/// their rest positions (formation.rs, Numbering).
#[test]
fn formation_with_dangling_branches_reaches_rest() {
    let s = FormationSettings {
        particles: 300,
        seed: 1,
        max_stage_time: 4e-3,
        ..FormationSettings::default()
    };
    let a = form(&s, |_, _, _| {}).expect("formation runs");
    for s in &a.stages {
        assert!(
            s.at_rest,
            "{}: not at rest after {:e} s",
            s.name, s.duration
        );
    }
    let order = capdem::engine::order::morton_order(&a.state.particles.position);
    assert_eq!(order, (0..300).collect::<Vec<_>>());
}

/// Before the first contact nothing is bonded: a rest criterion over the bonded particles
/// alone saw an empty set and ended compaction at the first window (40 and 150 particles of
/// seed 1 came out with no bond at all). Compaction watches every particle.
#[test]
fn small_agglomerates_are_compacted_and_bonded() {
    for particles in [40, 150] {
        let s = FormationSettings {
            particles,
            seed: 1,
            ..FormationSettings::default()
        };
        let a = form(&s, |_, _, _| {}).expect("formation runs");
        let c = characterise_dry(&a);
        assert!(
            a.stages[0].peak_speed > 0.0,
            "{particles}: {:?}",
            a.stages[0]
        );
        assert_eq!(
            c.coordination_histogram[0], 0,
            "{particles}: unbonded particles {:?}",
            c.coordination_histogram
        );
    }
}

#[test]
fn formation_reaches_rest_and_is_characterised() {
    let a = dry();
    assert_eq!(a.state.particles.len(), N);
    for s in &a.stages {
        assert!(
            s.at_rest,
            "{}: not at rest after {:e} s",
            s.name, s.duration
        );
    }
    assert!(
        a.state
            .particles
            .velocity
            .iter()
            .all(|v| *v == Vec3::zeros())
    );
    let c = characterise_dry(a);
    // A connected agglomerate: every particle bonded (coordination ≥ 1), and the porosity of a
    // sticky random packing (random loose packing 0.40–0.45, ballistic aggregates above).
    assert_eq!(
        c.coordination_histogram[0], 0,
        "{:?}",
        c.coordination_histogram
    );
    assert!(
        c.porosity_gyration > 0.35 && c.porosity_gyration < 0.75,
        "{c:?}"
    );
    assert!(c.radius_min_m >= 11e-6 && c.radius_max_m <= 44e-6);
}

#[test]
fn formation_is_deterministic() {
    let s = FormationSettings {
        particles: 40,
        seed: 9,
        insertion_packing: 0.35,
        ..FormationSettings::default()
    };
    let a = form(&s, |_, _, _| {}).unwrap();
    let b = form(&s, |_, _, _| {}).unwrap();
    assert_eq!(a.state, b.state);
    let c = form(&FormationSettings { seed: 10, ..s }, |_, _, _| {}).unwrap();
    assert_ne!(a.state.particles.position, c.state.particles.position);
}

#[test]
fn characterisation_of_a_simple_cubic_block_by_hand() {
    // 3×3×3 touching spheres of radius r on a cubic lattice of spacing 2r: 54 nearest-neighbour
    // bonds; coordination 3 (8 corners), 4 (12 edges), 5 (6 faces), 6 (the centre); mean 4.
    // R_g² = ⟨|x|²⟩ + (3/5)r² = 3·(2/3)(2r)² + 0.6r² = 8.6r², R = √(5/3 · 8.6) r,
    // porosity = 1 − 27 r³/R³ = 0.50249...
    let r = 20e-6;
    let mut p = Particles::default();
    for a in 0..3 {
        for b in 0..3 {
            for c in 0..3 {
                let x = Vec3::new(a as f64 - 1.0, b as f64 - 1.0, c as f64 - 1.0) * 2.0 * r;
                p.push(x, r, 2500.0, 0);
            }
        }
    }
    let mut bonds = Vec::new();
    for i in 0..27 {
        for j in i + 1..27 {
            if ((p.position[i] - p.position[j]).norm() - 2.0 * r).abs() < 1e-12 {
                bonds.push((i as u32, j as u32));
            }
        }
    }
    assert_eq!(bonds.len(), 54);
    let model = BondModel::thesis(BondKind::Dry);
    let c = characterise(&p, &bonds, &model).unwrap();
    assert_eq!(c.coordination_histogram, vec![0, 0, 0, 8, 12, 6, 1]);
    assert_eq!(c.mean_coordination, 4.0);
    let porosity = 1.0 - 27.0 / (5.0f64 / 3.0 * 8.6).powf(1.5);
    // Sums of 27 terms: a few ulps.
    assert!(
        (c.porosity_gyration - porosity).abs() < 1e-12,
        "{}",
        c.porosity_gyration
    );
    assert!((porosity - 0.5025).abs() < 1e-4);
    let mass = 27.0 * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    assert!((c.mass_kg - mass).abs() < 1e-12 * mass);
    let e = 54.0 * model.bond_energy(r, r);
    assert!((c.bond_energy_j - e).abs() < 1e-12 * e);
    let (v, delta) = c.delta_at_velocity[3];
    assert_eq!(v, 2.0);
    assert!((delta - 0.5 * mass * 4.0 / e).abs() < 1e-12 * delta);
}

/// Runs 30 samples straight and 12 + checkpoint + resume to 30; asserts the same bits.
fn assert_resume_is_bit_identical(
    agg: &AgglomerateFile,
    integration: ViscousIntegration,
    cg_tolerance: Option<f64>,
) {
    let start = || {
        let mut impact = Impact::with_integration(agg, 2.0, None, None, 1e-6, integration).unwrap();
        if let Some(t) = cg_tolerance {
            impact.set_cg_tolerance(t).unwrap();
        }
        impact
    };
    let mut straight = start();
    straight.run(None, Some(30), |_| {}).unwrap();

    let mut first = start();
    first.run(None, Some(12), |_| {}).unwrap();
    let path = tmp(&format!("impact_{}.ck", integration.name()));
    first.save_checkpoint(&path).unwrap();
    let back: ImpactCheckpoint = checkpoint::load(&path).unwrap();
    assert_eq!(back, first.ck, "round trip");
    // A solver memory of the wrong length is refused, naming the field.
    let mut short = back.clone();
    short.cg_memory = vec![capdem::state::Vec3::zeros()];
    let refused = Impact::resume(short)
        .err()
        .expect("a one-vector memory is refused");
    assert!(
        refused.to_string().contains("checkpoint.cg_memory"),
        "{refused}"
    );
    let mut resumed = Impact::resume(back).unwrap();
    assert_eq!(resumed.sim.viscous_integration(), integration);
    assert_eq!(resumed.sim.cg_tolerance(), straight.sim.cg_tolerance());
    resumed.run(None, Some(30), |_| {}).unwrap();
    assert_eq!(resumed.sim.state(), straight.sim.state());
    assert_eq!(resumed.ck.rows, straight.ck.rows);
    assert_eq!(resumed.ck.samples, straight.ck.samples);
    // Bit-identical, not just equal: compare the f64 bits of positions.
    let bits = |i: &Impact| -> Vec<u64> {
        i.sim
            .particles
            .position
            .iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect()
    };
    assert_eq!(bits(&resumed), bits(&straight));
}

#[test]
fn checkpoint_round_trip_and_resume_are_bit_identical() {
    assert_resume_is_bit_identical(dry(), ViscousIntegration::Explicit, None);
    // The viscous treatment and a non-default CG tolerance travel in the checkpoint's
    // settings (a resume at the default 1e-10 would not be bit-identical to 1e-4).
    assert_resume_is_bit_identical(
        wet_one(),
        ViscousIntegration::ImplicitGlobalIterative,
        Some(1e-4),
    );

    // The agglomerate file too.
    let apath = tmp("agg.ck");
    checkpoint::save(&apath, wet_one()).unwrap();
    let a = AgglomerateFile::load(&apath).unwrap();
    assert_eq!(&a, wet_one());
}

#[test]
fn truncated_or_foreign_checkpoint_is_refused() {
    let path = tmp("cut.ck");
    checkpoint::save(&path, dry()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() - 100]).unwrap();
    let err = checkpoint::load::<AgglomerateFile>(&path).unwrap_err();
    assert!(matches!(err, CheckpointError::Truncated { .. }), "{err}");
    std::fs::write(&path, b"ITEM: TIMESTEP\n0\n").unwrap();
    let err = checkpoint::load::<AgglomerateFile>(&path).unwrap_err();
    assert!(matches!(err, CheckpointError::Foreign { .. }), "{err}");
}

#[test]
fn impact_is_deterministic() {
    let a = impact(dry(), 1.5, 1.0);
    let b = impact(dry(), 1.5, 1.0);
    assert_eq!(a, b);
}

#[test]
fn stopping_rule_defaults_scale_with_size_and_speed() {
    let r = default_stopping(100e-6, 1e-6, 2.0);
    assert!((r.min_time - 50.5e-6).abs() < 1e-12);
    assert_eq!(r.window, 25e-6);
    assert!(r.max_time > r.min_time);
}

/// Physical sense (issue 5): no fragmentation at low speed, fragmentation and capture rising
/// with speed, wet fragmenting less than dry at the same speed.
#[test]
fn dry_and_wet_impacts_make_physical_sense() {
    let speeds = [0.5, 1.5, 3.0];
    let dry_runs: Vec<Summary> = speeds.iter().map(|&v| impact(dry(), v, 12.0)).collect();
    for (v, s) in speeds.iter().zip(&dry_runs) {
        eprintln!(
            "dry {v} m/s: fragmented {} capture {:.3} damage {:?}",
            s.fragmented_particles, s.capture_ratio, s.damage_ratio
        );
    }
    // Thesis Table 4:1: 1 particle of 4000 at 0.5 m/s; here ≤ 1 % of the particles.
    assert!(dry_runs[0].fragmented_percent <= 1.0, "{:?}", dry_runs[0]);
    assert!(dry_runs[1].fragmented_particles > dry_runs[0].fragmented_particles);
    assert!(dry_runs[2].fragmented_particles > dry_runs[1].fragmented_particles);
    // Capture rises with speed; between neighbouring speeds it may also stay level (150
    // particles: one footprint of 52 on the wall at both 1.5 and 3 m/s, seed 3), not fall.
    assert!(dry_runs[1].capture_ratio >= dry_runs[0].capture_ratio);
    assert!(dry_runs[2].capture_ratio >= dry_runs[1].capture_ratio);
    assert!(dry_runs[2].capture_ratio > dry_runs[0].capture_ratio);

    let wet_fast = impact(wet_one(), 3.0, 12.0);
    eprintln!(
        "wet 3 m/s: fragmented {} capture {:.3}",
        wet_fast.fragmented_particles, wet_fast.capture_ratio
    );
    assert!(wet_fast.fragmented_particles < dry_runs[2].fragmented_particles);
}

/// `capdem analyse FILE --json --output JSON` with the thesis's DBSCAN settings.
fn analyse_to_json(file: &std::path::Path, json: &std::path::Path) {
    let args = capdem::cli::analyse::Args {
        dump: file.to_path_buf(),
        json: true,
        model: None,
        neighbour_radius: capdem::analysis::THESIS_NEIGHBOUR_RADIUS,
        min_points: capdem::analysis::THESIS_MIN_POINTS,
        frame: None,
        initial: None,
        output: Some(json.to_path_buf()),
        vtk: None,
        picture: None,
        labelled_dump: None,
    };
    capdem::cli::analyse::run(args).unwrap();
}

/// `capdem analyse` on an impact checkpoint gives the summary of the live run at that moment.
#[test]
fn analyse_accepts_checkpoints() {
    let mut imp = Impact::new(dry(), 2.0, None, None, 1e-6).unwrap();
    imp.run(None, Some(40), |_| {}).unwrap();
    let path = tmp("analyse.ck");
    imp.save_checkpoint(&path).unwrap();
    let json = tmp("analyse.json");
    analyse_to_json(&path, &json);
    let text = std::fs::read_to_string(&json).unwrap();
    let (live, _, _) = imp.analyse_now();
    // Compared as written text: serde_json (without float_roundtrip) may parse a float 1 ulp off.
    assert_eq!(text, live.summary.to_json());
    let from_cli: Summary = serde_json::from_str(&text).unwrap();
    assert!(from_cli.captured_particles > 0 && from_cli.delta.is_some());

    // An agglomerate file: its own bonds are the initial ones, nothing broken, nothing on a wall.
    let apath = tmp("analyse_agg.ck");
    checkpoint::save(&apath, dry()).unwrap();
    analyse_to_json(&apath, &json);
    let s: Summary = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(
        s.bond_counts.bonds,
        pair_bonds_of_state(&dry().state, dry().law).len()
    );
    assert_eq!(s.damage_ratio, Some(0.0));
    assert_eq!(s.capture_ratio, 0.0);
    assert_eq!(s.fragmented_particles, 0);
}

/// Every agglomerate file committed under paper/ loads with this capdem and has its version
/// (a layout change without regenerating them would leave files nobody can read).
#[test]
fn committed_agglomerates_load() {
    fn walk(dir: &std::path::Path, found: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, found);
            } else if matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("ck") | Some("agg")
            ) {
                found.push(path);
            }
        }
    }
    let mut found = Vec::new();
    walk(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("paper"),
        &mut found,
    );
    assert!(found.len() >= 3, "{found:?}");
    for path in found {
        let agg =
            AgglomerateFile::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        agg.check_version().unwrap();
        assert!(!agg.state.particles.is_empty(), "{}", path.display());
    }
}

/// `capdem wet --viscosity` reaches the wet file (an impact reads its materials from it).
#[test]
fn wet_viscosity_override_is_kept_in_the_file() {
    let settings = WetSettings {
        viscosity: Some(1e-3),
        max_time: 1e-5,
        ..WetSettings::new(0.001)
    };
    let file = wet(dry(), &settings, |_, _| {}).unwrap();
    assert_eq!(file.materials.liquid.viscosity, 1e-3);
    assert_eq!(wet_one().materials.liquid.viscosity, 0.1);
}

/// Wetting with the implicit viscous treatment takes the Hertz-limited step (the viscous
/// one is ≈ 0.7 ns for 11 µm at 0.1 Pa·s), reaches rest, and keeps every bridge the explicit
/// wetting keeps: wetting puts a bridge on each touching pair and ruptures none at rest.
#[test]
fn implicit_wetting_takes_the_contact_step_and_keeps_the_bridges() {
    let settings = WetSettings {
        viscous_integration: ViscousIntegration::ImplicitGlobalIterative,
        ..WetSettings::new(0.001)
    };
    let implicit = wet(dry(), &settings, |_, _| {}).unwrap();
    let explicit = wet_one();
    let (si, se) = (
        implicit.stages.last().unwrap(),
        explicit.stages.last().unwrap(),
    );
    assert!(si.at_rest && se.at_rest);
    assert!(
        implicit.time_step >= 5.0 * explicit.time_step,
        "{} vs {}",
        implicit.time_step,
        explicit.time_step
    );
    assert_eq!(si.bonds, se.bonds);
    assert_eq!(implicit.materials, explicit.materials);
}
