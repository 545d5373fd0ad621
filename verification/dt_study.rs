//! The time step validated by simulation (issue 4): a small subset of the two-body study of
//! `capdem dt-study two-body` (the full study is in paper/timestep/). Each check compares a
//! simulated number with theory; the tolerance's basis is beside it.

use capdem::dt_study::two_body::{Case, Geometry, Model, Outcome, errors, run, stability_limit};

fn case(geometry: Geometry, model: Model, radius: f64, speed: f64) -> Case {
    Case {
        geometry,
        model,
        radius,
        speed,
    }
}

/// The wet contact's largest stable step is the explicit-damper bound 2m*/c of the Nase
/// lubrication term at H_min (c = 6πμR*²/H_min), not the Hertz time: ≈ 1.34 ns for 11 µm.
#[test]
fn wet_stability_limit_is_the_viscous_damper_bound() {
    for geometry in [Geometry::ParticleParticle, Geometry::ParticleWall] {
        let c = case(geometry, Model::Wet, 11e-6, 2.0);
        let bound = c.scales().viscous_bound().unwrap();
        assert!(!run(&c, 0.9 * bound).outcome.is_unstable());
        assert!(run(&c, 1.1 * bound).outcome.is_unstable());
        let (lo, hi) = stability_limit(&c, 0.9 * bound, 1.1 * bound, 0.005);
        let measured = (lo * hi).sqrt();
        // Basis: bisection to 0.5 %; the Hertz spring and restitution damping lower the
        // linear bound by < 0.5 % (damped-spring bound 1.3391 vs 2m*/c = 1.3444 ns); the
        // growth detector needs 10 growing steps (a bound within 1 % cannot hide).
        assert!(
            (measured / bound - 1.0).abs() < 0.015,
            "{geometry:?}: measured {measured:e} s, 2m*/c = {bound:e} s"
        );
    }
}

/// The viscous stop of a wet impact: the approach speed decays in m*/c, so the overlap when
/// it has fallen to 1 % of v0 is v0 m*/c (1 − 0.01) — nanometres, far below the Hertz
/// peak overlap. Integrated at the reference step 0.01 ns.
#[test]
fn wet_stop_distance_is_v0_times_relaxation_time() {
    let c = case(Geometry::ParticleWall, Model::Wet, 11e-6, 2.0);
    let tau = c.scales().viscous_relaxation.unwrap();
    let r = run(&c, 1e-11);
    assert_eq!(r.outcome, Outcome::Stuck);
    let expected = c.speed * tau * (1.0 - 0.01);
    // Basis: first-order damper error −dt c/(2m*) = −0.74 % at 0.01 ns; the Hertz and
    // capillary forces over the 3 ns stop (Hertz at 1.3 nm ≈ 10⁻⁸ N, capillary 5·10⁻⁶ N,
    // against c v ≈ 4·10⁻² N) < 0.5 %.
    let rel = r.stopping_overlap / expected - 1.0;
    assert!(
        rel < 0.0 && rel > -0.0125,
        "stop {:e} m vs {expected:e} m",
        r.stopping_overlap
    );
}

/// The wet stop is first order in dt: with the 0.01 ns reference, the error ratio of 0.2 ns
/// and 0.1 ns is (0.2 − 0.01)/(0.1 − 0.01), an observed order log2(19/9) = 1.078.
#[test]
fn wet_error_is_first_order_in_dt() {
    let c = case(Geometry::ParticleParticle, Model::Wet, 11e-6, 1.0);
    let reference = run(&c, 1e-11);
    let e1 = errors(&run(&c, 1e-10), &reference, c.speed).max();
    let e2 = errors(&run(&c, 2e-10), &reference, c.speed).max();
    let order = (e2 / e1).log2();
    // Basis: the second-order remainder is O(dt c/m*) ≈ 0.15 of the first-order term at
    // 0.1 ns; it changes the ratio by a few per cent, the order by < 0.05.
    assert!(
        (order - (19.0f64 / 9.0).log2()).abs() < 0.05,
        "order {order}, errors {e1} {e2}"
    );
    // The thesis's 0.1 ns: about dt c/(2m*) = 7.4 % (minus the reference's own 0.7 %).
    let tau = c.scales().viscous_relaxation.unwrap();
    let expected = (1e-10 - 1e-11) / (2.0 * tau);
    assert!(
        (e1 / expected - 1.0).abs() < 0.15,
        "error {e1} vs {expected}"
    );
}

/// Dry Hertz: the eq-61 rule (dt = 1 % of t_c) keeps the collision error under 1 %, and the
/// thesis's 0.1 ns is 40 times more accurate than needed. The restitution is Table 3:1's.
#[test]
fn hertz_eq61_rule_keeps_error_under_one_percent() {
    for (geometry, e) in [
        (Geometry::ParticleParticle, 0.25),
        (Geometry::ParticleWall, 0.3),
    ] {
        let c = case(geometry, Model::Hertz, 11e-6, 5.2);
        let reference = run(&c, 1e-11);
        assert_eq!(reference.outcome, Outcome::Rebound);
        // Basis: restitution damping reproduces e exactly (docs/model.md §2.2); the release
        // inside a step is interpolated, so 1e-3 covers the 0.01 ns discretisation.
        assert!((reference.restitution - e).abs() < 1e-3, "{geometry:?}");
        let tc = c.scales().hertz_contact_time;
        let at_rule = errors(&run(&c, 0.01 * tc), &reference, c.speed).max();
        let at_thesis = errors(&run(&c, 1e-10), &reference, c.speed).max();
        assert!(at_rule < 0.01, "{geometry:?}: {at_rule}");
        // First order in dt (release within a step): 1/36 of the rule's error, ×2 margin.
        assert!(
            at_thesis < 2.0 * at_rule * 1e-10 / (0.01 * tc),
            "{geometry:?}"
        );
    }
}

/// Σ ½ m |v − v_cm|² + ½ I ω²: the kinetic energy of motion inside the agglomerate [J].
fn internal_kinetic_energy(p: &capdem::state::Particles) -> f64 {
    let mass = p.total_mass();
    let v_cm = (0..p.len())
        .map(|i| p.mass[i] * p.velocity[i])
        .sum::<capdem::state::Vec3>()
        / mass;
    (0..p.len())
        .map(|i| {
            0.5 * p.mass[i] * (p.velocity[i] - v_cm).norm_squared()
                + 0.5 * p.inertia(i) * p.angular_velocity[i].norm_squared()
        })
        .sum()
}

/// A wet agglomerate at rest has every bridge in contact (H = H_min), so each bonded pair's
/// viscous damper acts from t = 0. In free flight towards the wall (before touching it), a
/// step 10 % below the packing's damper bound 2/λ_max(M⁻¹C) keeps the agglomerate rigid; a
/// step 10 % above it lets the step-to-step mode grow from round-off. The bound comes from
/// the bonds' radii, masses and normals, independently of the engine's estimate.
#[test]
fn wet_agglomerate_is_stable_below_and_unstable_above_the_viscous_bound() {
    use capdem::agglomerate::formation::AgglomerateFile;
    use capdem::impact::run::Impact;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("paper/timestep/agglomerates/wet300.ck");
    let agg = AgglomerateFile::load(&path).unwrap();
    let liquid = agg.materials.liquid;
    let bonds = capdem::impact::pair_bonds_of_state(&agg.state, agg.law);
    assert!(bonds.len() > 100, "{} bonds", bonds.len());
    let (bound, pair_bound) = capdem::dt_study::agglomerate::viscous_bound_of_packing(
        &agg.state.particles,
        &bonds,
        &liquid,
    );
    // Several bonds damp one particle at once: the packing's bound lies below the two-body one.
    assert!(bound < pair_bound, "{bound:e} vs {pair_bound:e}");
    eprintln!("packing bound {bound:e} s, two-body bound {pair_bound:e} s");
    // 30 µm from the wall at 3 m/s: 10 µs of free flight; run 8 µs of it.
    let internal_after = |dt: f64| {
        let mut impact = Impact::new(&agg, 3.0, Some(dt), None, 30e-6).unwrap();
        let ke0 = capdem::analysis::kinetic_energy(&impact.sim.particles);
        let steps = (8e-6 / dt) as u64;
        for _ in 0..steps {
            if impact.sim.step().is_err() {
                return (f64::INFINITY, 0);
            }
        }
        let walls = impact
            .sim
            .contacts()
            .filter(|(id, _)| matches!(id, capdem::engine::ContactId::Wall(_)))
            .count();
        (internal_kinetic_energy(&impact.sim.particles) / ke0, walls)
    };
    // Basis: at rest the bridges still creep (≤ 1 mm/s, the formation's rest criterion), an
    // internal energy ≤ (1 mm/s / 3 m/s)² ≈ 1e-7 of the incident one; an unstable mode grows
    // by ≥ 1.2 a step over ~6000 steps and saturates near the m/s scale (≫ 1e-3).
    let (stable, walls) = internal_after(0.9 * bound);
    // Still in free flight: nothing touches the wall (an unstable run may throw a particle
    // ahead onto it).
    assert_eq!(walls, 0, "stable run: {walls} wall contacts");
    let (unstable, _) = internal_after(1.1 * bound);
    assert!(
        stable < 1e-6,
        "0.9 × bound {bound:e} s: internal KE {stable:e} of incident"
    );
    assert!(
        unstable > 1e-3,
        "1.1 × bound {bound:e} s: internal KE {unstable:e} of incident"
    );
}
