//! The exact (Young–Laplace table) capillary law inside a DEM scene, `wet_hertz_exact_bridge`:
//! along a quasi-static separation of a particle pair and of a particle and the wall, the
//! engine's force equals the tabulated exact force, the bridge ruptures at the exact fold
//! distance (within one separation increment), and the liquid comes back whole; and both DEM
//! laws (exact and Rabinovich) against the exact Young–Laplace bridge solved directly.

use capdem::capillary::closed_form as cf;
use capdem::capillary::table::CapillaryTable;
use capdem::capillary::young_laplace::{BridgeSpec, SolverOptions, rupture, solve};
use capdem::contact::LawKind;
use capdem::engine::{SimConfig, Simulation, Wall};
use capdem::state::{Particles, Vec3};

const LIQUID: f64 = 0.01; // 1 %, the thesis's wettest
const INCREMENT: f64 = 2e-9; // separation step [m]

/// Separates body 1 (or the wall) from particle 0 in steps, at rest; returns the worst
/// relative force error against the table and the gap at which the bridge vanished.
fn separate(r0: f64, r1: Option<f64>) -> (f64, f64, f64) {
    let mut p = Particles::default();
    // Start slightly overlapped so the bridge forms at contact.
    let start = -1e-9;
    p.push(Vec3::new(0.0, 0.0, r0 + start), r0, 2500.0, 0);
    if let Some(r1) = r1 {
        p.push(Vec3::new(0.0, 0.0, -r1), r1, 2500.0, 0);
    }
    let mut config = SimConfig::new(LawKind::WetHertzExactBridge, 1e-10);
    if r1.is_none() {
        config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
    }
    let mut sim = Simulation::new(config, p).unwrap();
    sim.set_liquid_content(LIQUID).unwrap();
    let liquid_before = sim.total_liquid();
    let bridge = sim
        .contacts()
        .find_map(|(_, h)| h.bridge)
        .expect("bridge formed at contact");
    let table = CapillaryTable::builtin();
    let material = &sim.config().materials;
    let (theta, gamma) = (
        material.particles[0].contact_angle,
        material.liquid.surface_tension,
    );
    let rupture = table.rupture_distance(r0, r1, bridge.volume, theta);
    let mut worst: f64 = 0.0;
    let mut gap = INCREMENT;
    loop {
        sim.particles.position[0].z = r0 + gap;
        sim.evaluate_forces(false);
        if !sim.contacts().any(|(_, h)| h.bridge.is_some()) {
            break;
        }
        // At rest and apart: the only force on particle 0 is the capillary attraction (−z).
        let engine = -sim.particles.force[0].z;
        let exact = table.force(r0, r1, bridge.volume, gap, theta, gamma);
        worst = worst.max((engine - exact).abs() / exact);
        gap += INCREMENT;
        assert!(gap < 2.0 * rupture, "bridge never ruptured");
    }
    let liquid_error = (sim.total_liquid() - liquid_before).abs() / liquid_before;
    (worst, gap - rupture, liquid_error)
}

#[test]
fn exact_law_follows_the_table_and_ruptures_at_the_exact_fold() {
    for (r0, r1) in [(11e-6, Some(11e-6)), (11e-6, Some(44e-6)), (20e-6, None)] {
        let (worst, overshoot, liquid_error) = separate(r0, r1);
        // Same table, same inputs: round-off only.
        assert!(
            worst < 1e-12,
            "{r0} {r1:?}: force differs from the table by {worst}"
        );
        // Ruptures in the first increment past the fold.
        assert!(
            (0.0..=INCREMENT).contains(&overshoot),
            "{r0} {r1:?}: ruptured {overshoot} m past the exact fold"
        );
        // One subtraction and one addition per body: round-off.
        assert!(
            liquid_error < 1e-14,
            "{r0} {r1:?}: liquid error {liquid_error}"
        );
    }
}

/// The engine's force on particle 0 under `law` with its bridge at `gap` (formed at contact,
/// the bodies at rest, so no viscous force), with the bridge's volume and contact angle.
fn engine_force(law: LawKind, r0: f64, r1: Option<f64>, gap: f64) -> (f64, f64, f64) {
    let mut p = Particles::default();
    p.push(Vec3::new(0.0, 0.0, r0 - 1e-9), r0, 2500.0, 0);
    if let Some(r1) = r1 {
        p.push(Vec3::new(0.0, 0.0, -r1), r1, 2500.0, 0);
    }
    let mut config = SimConfig::new(law, 1e-10);
    if r1.is_none() {
        config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
    }
    let mut sim = Simulation::new(config, p).unwrap();
    sim.set_liquid_content(LIQUID).unwrap();
    let (id, bridge) = sim
        .contacts()
        .find_map(|(id, h)| h.bridge.map(|b| (id, b)))
        .expect("bridge formed at contact");
    let theta = sim.pair_material(id).contact_angle;
    sim.particles.position[0].z = r0 + gap;
    sim.evaluate_forces(false);
    assert!(
        sim.contacts().any(|(_, h)| h.bridge.is_some()),
        "{law:?} {r1:?}: bridge ruptured at {gap} m"
    );
    // Apart and at rest: the capillary attraction alone, towards −z.
    (-sim.particles.force[0].z, bridge.volume, theta)
}

#[test]
fn exact_law_differs_from_rabinovich_where_the_maps_say() {
    // Both DEM laws in the same two-body scene, against the exact Young–Laplace bridge solved
    // here (capillary::young_laplace, not the table), same volume, angle and gap: the exact
    // law reproduces it, the Rabinovich law (eq 43 pair, eq 33 plate) is its closed form. For
    // 11 µm with 44 µm at 1 % liquid the maps (paper/young_laplace/) report eq 43 tens of
    // percent too strong; the DEM Rabinovich law must show it.
    let gamma = capdem::material::Materials::table_3_1()
        .liquid
        .surface_tension;
    for (r0, r1) in [(11e-6, Some(44e-6)), (11e-6, Some(11e-6)), (20e-6, None)] {
        let (_, volume, theta) = engine_force(LawKind::WetHertzBridge, r0, r1, 0.0);
        // The bridge holds 16 % of each particle's liquid α_s V_p (thesis 3.3.2.1).
        let expected = 0.16 * LIQUID * 4.0 / 3.0
            * std::f64::consts::PI
            * (r0.powi(3) + r1.map_or(0.0, |r: f64| r.powi(3)));
        assert!(
            (volume / expected - 1.0).abs() < 1e-15,
            "{r1:?}: volume {volume}"
        );
        let spec = BridgeSpec::new(r0, r1, volume, 0.0, theta, gamma);
        let fold = rupture(&spec, SolverOptions::default()).unwrap().distance;
        for frac in [0.25, 0.5, 0.75] {
            let gap = frac * fold;
            let exact = solve(
                &BridgeSpec {
                    separation: gap,
                    ..spec
                },
                SolverOptions::default(),
            )
            .unwrap()
            .force;
            let (tabulated, v, _) = engine_force(LawKind::WetHertzExactBridge, r0, r1, gap);
            let (rabinovich, _, _) = engine_force(LawKind::WetHertzBridge, r0, r1, gap);
            assert_eq!(v, volume);
            // The exact law: the table's interpolation error. Basis: its 1 % target
            // (verification/young_laplace.rs, tabulated_law_matches_exact_off_grid; the
            // work-precision points measure 3e-3 at worst); the solver's own error, a few
            // times its 1e-10 tolerance, is negligible.
            let table_err = tabulated / exact - 1.0;
            assert!(
                table_err.abs() < 0.01,
                "{r0} {r1:?} S/S_c {frac}: exact law / Young–Laplace − 1 = {table_err}"
            );
            // The Rabinovich law is eq 43 (eq 45's radius) or eq 33 (the sphere's radius) of
            // the bridge's volume at this gap. Basis: the same closed form, round-off.
            let closed = match r1 {
                Some(r1) => cf::rabinovich_sphere_sphere(
                    cf::capillary_radius(r0, Some(r1)),
                    volume,
                    gap,
                    theta,
                    gamma,
                ),
                None => cf::rabinovich_sphere_plate(r0, volume, gap, theta, gamma),
            };
            assert!(
                (rabinovich / closed - 1.0).abs() < 1e-12,
                "{r0} {r1:?} S/S_c {frac}: engine {rabinovich}, eq 43/33 {closed}"
            );
            let excess = rabinovich / exact - 1.0;
            eprintln!(
                "{r0} {r1:?} S/S_c {frac}: Rabinovich law / exact − 1 = {excess:+.4}, \
                 exact law {table_err:+.1e}"
            );
            if r1 == Some(44e-6) {
                // "Tens of percent": at least 10 %, at every gap.
                assert!(
                    excess > 0.1,
                    "S/S_c {frac}: Rabinovich / exact − 1 = {excess}"
                );
            }
        }
    }
}
