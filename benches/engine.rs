//! Engine cost: contact-law kernels on a fixed pair sample, the neighbour-list build, and a
//! full step of a 4000-particle cluster pressed on the wall at 2 m/s (dry JKR, dry Hertz,
//! the wet law with zero liquid, wet at 1 % liquid), and a step of a wet impact with the
//! implicit conjugate gradients. Scenes: `capdem::engine::scenes`
//! (seeded FCC-lattice cluster with contacts; see its module doc).
//! Run: `cargo bench --bench engine -- --warm-up-time 1 --measurement-time 5`.
//! Results and ns per particle-step / per contact: paper/performance.md.

use std::hint::black_box;

use capdem::contact::{
    Bridge, ContactHistory, DryJkrLaw, HertzLaw, Kinematics, LawKind, PairLaw, WetHertzBridgeLaw,
};
use capdem::engine::scenes::{LatticeCluster, SplitMix64, onto_wall};
use capdem::engine::{SimConfig, Simulation, ViscousIntegration, Wall};
use capdem::material::{Materials, PairTable, reduced_mass, reduced_radius};
use capdem::neighbors::NeighborList;
use capdem::state::Vec3;
use criterion::{Criterion, criterion_group, criterion_main};

/// Pairs in the kernel sample.
const SAMPLE: usize = 1024;

/// A seeded sample of particle pairs (radii 11–44 µm, overlaps 0–50 nm, speeds ≤ 0.5 m/s).
fn pair_sample() -> Vec<Kinematics> {
    let mut rng = SplitMix64(42);
    (0..SAMPLE)
        .map(|_| {
            let (ri, rj) = (
                11e-6 + 33e-6 * rng.next_f64(),
                11e-6 + 33e-6 * rng.next_f64(),
            );
            let mut unit = || 2.0 * rng.next_f64() - 1.0;
            let n = Vec3::new(unit(), unit(), unit()).normalize();
            let v = Vec3::new(unit(), unit(), unit()) * 0.3;
            let w = Vec3::new(unit(), unit(), unit()) * 1e4;
            let mi = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * ri.powi(3);
            let mj = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * rj.powi(3);
            Kinematics {
                normal: n,
                overlap: 50e-9 * rng.next_f64(),
                relative_velocity: v,
                relative_angular_velocity: w,
                reduced_radius: reduced_radius(ri, Some(rj)),
                reduced_mass: reduced_mass(mi, Some(mj)),
                radius_i: ri,
                radius_j: Some(rj),
                dt: 1e-10,
            }
        })
        .collect()
}

fn kernel<L: PairLaw>(c: &mut Criterion, name: &str, law: L, wet: bool) {
    let materials = Materials::table_3_1();
    let table = PairTable::new(&materials);
    let pm = *table.particle_particle(0, 0);
    let sample = pair_sample();
    let history0: Vec<ContactHistory> = sample
        .iter()
        .map(|_| ContactHistory {
            attached: true,
            bridge: wet.then_some(Bridge {
                volume: 1e-17,
                from_i: 5e-18,
                from_j: 5e-18,
                rupture_distance: 2e-6,
            }),
            ..Default::default()
        })
        .collect();
    let mut history = history0.clone();
    c.bench_function(&format!("pairs{SAMPLE}::{name}"), |b| {
        b.iter(|| {
            history.copy_from_slice(&history0);
            let mut sum = Vec3::zeros();
            for (k, h) in sample.iter().zip(history.iter_mut()) {
                sum += law.pair(black_box(k), &pm, &materials.liquid, h).force;
            }
            sum
        })
    });
}

/// The 4000-particle cluster on the wall, 2 m/s toward it, under `law`, liquid content α_s.
pub fn cluster_on_wall(n: usize, law: LawKind, liquid: f64, dt: f64) -> Simulation {
    let mut p = LatticeCluster::new(n).build();
    onto_wall(&mut p, 0.0, 2.0);
    let mut config = SimConfig::new(law, dt);
    config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
    let mut sim = Simulation::new(config, p).unwrap();
    if liquid > 0.0 {
        sim.set_liquid_content(liquid).unwrap();
    }
    sim
}

fn steps(c: &mut Criterion) {
    let n = 4000;
    let cases = [
        (
            "agglomerate4000_dry",
            LawKind::DryJkr,
            0.0,
            ViscousIntegration::Explicit,
        ),
        (
            "agglomerate4000_hertz",
            LawKind::Hertz,
            0.0,
            ViscousIntegration::Explicit,
        ),
        (
            "agglomerate4000_wet0",
            LawKind::WetHertzBridge,
            0.0,
            ViscousIntegration::Explicit,
        ),
        (
            "agglomerate4000_wet",
            LawKind::WetHertzBridge,
            0.01,
            ViscousIntegration::Explicit,
        ),
        (
            "agglomerate4000_wet_exponential",
            LawKind::WetHertzBridge,
            0.01,
            ViscousIntegration::ExponentialPerContact,
        ),
        (
            "agglomerate4000_wet_implicit",
            LawKind::WetHertzBridge,
            0.01,
            ViscousIntegration::ImplicitGlobal,
        ),
    ];
    for (name, law, liquid, integration) in cases {
        let mut sim = cluster_on_wall(n, law, liquid, 1e-10);
        sim.set_viscous_integration(integration);
        sim.run(10).unwrap();
        eprintln!(
            "{name}: {} particles, {} active contacts, {} candidate pairs, {} threads",
            sim.particles.len(),
            sim.contacts().count(),
            sim.candidate_pairs(),
            rayon::current_num_threads()
        );
        c.bench_function(&format!("{name}::step"), |b| b.iter(|| sim.step().unwrap()));
    }
    let sim = cluster_on_wall(n, LawKind::DryJkr, 0.0, 1e-10);
    let (pos, rad) = (sim.particles.position.clone(), sim.particles.radius.clone());
    let range = sim.interaction_range();
    let skin = 0.1 * 12e-6;
    c.bench_function("agglomerate4000_dry::neighbor_build", |b| {
        let mut list = NeighborList::default();
        b.iter(|| {
            list.build(black_box(&pos), &rad, range, skin);
            list.pairs.len()
        })
    });
}

/// A step of the thesis grid's wet impact: the committed 1 % agglomerate of seed 1 at 2 m/s,
/// the impact step (8.7 ns), the viscous damping by conjugate gradients at 10⁻⁴, stepped
/// from 5 µs (in the crash) on.
fn wet_impact(c: &mut Criterion) {
    let path = "paper/sweep/thesis_wet_iterative/agglomerates/wet0.01_seed1.agg";
    let agg = capdem::impact::run::load_agglomerate(std::path::Path::new(path)).unwrap();
    let mut impact = capdem::impact::run::Impact::with_integration(
        &agg,
        2.0,
        None,
        None,
        1e-6,
        ViscousIntegration::ImplicitGlobalIterative,
    )
    .unwrap();
    impact.set_cg_tolerance(1e-4).unwrap();
    impact.run(None, Some(10), |_| {}).unwrap();
    c.bench_function("wet_impact4000_cg::step", |b| {
        b.iter(|| impact.sim.step().unwrap())
    });
}

fn kernels(c: &mut Criterion) {
    kernel(c, "hertz_mindlin", HertzLaw::default(), false);
    kernel(c, "jkr_mindlin", DryJkrLaw::default(), false);
    kernel(
        c,
        "hertz_bridge_viscous",
        WetHertzBridgeLaw::default(),
        true,
    );
}

criterion_group!(benches, kernels, steps, wet_impact);
criterion_main!(benches);
