//! Liquid bridges: force at contact and with separation, rupture, liquid conservation, the Nase viscous force, and the stiff wet step.

use super::*;

/// Liquid content of the bridge checks (1 %, the thesis's wettest case).
pub(super) const ALPHA: f64 = 0.01;

pub(super) fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// A wet pair (radii `radii`, or a particle on the wall when `radii.1` is `None`) touching.
pub(super) fn wet(law: LawKind, restitution: f64, radii: (f64, Option<f64>)) -> Simulation {
    let m = materials_with(Some(restitution), None);
    let mut sim = match radii.1 {
        Some(r1) => pair(law, m, (radii.0, r1), 0.0, 0.0, 1e-10),
        None => on_wall(law, m, radii.0, 0.0, 0.0, 1e-10),
    };
    sim.set_liquid_content(ALPHA).unwrap();
    sim
}

pub(super) fn bridge_cases() -> [(&'static str, (f64, Option<f64>)); 3] {
    [
        ("pp equal 11 µm", (11e-6, Some(11e-6))),
        ("pp unequal 11/33 µm", (11e-6, Some(33e-6))),
        ("pw 11 µm", (11e-6, None)),
    ]
}

/// Liquid bridge: force at contact, ranged force, rupture, conservation, many bridges.
pub(super) fn bridges(rows: &mut Vec<CheckRow>) {
    use crate::capillary::closed_form as cf;
    let liquid = crate::material::Liquid::table_3_1();
    let gamma = liquid.surface_tension;
    let theta = 5f64.to_radians();
    for (name, radii) in bridge_cases() {
        let mut sim = wet(LawKind::WetHertzBridgeStatic, 1.0, radii);
        let (r0, r1) = radii;
        // Initial surface liquid α_s V_p of each particle, computed independently.
        let free0: Vec<f64> = std::iter::once(r0)
            .chain(r1)
            .map(|r| ALPHA * sphere_volume(r))
            .collect();
        let total0: f64 = free0.iter().sum();
        // Independent expectations: V = 16 % α_s V_p of each particle; R of eq 45.
        let volume = 0.16 * ALPHA * (sphere_volume(r0) + r1.map_or(0.0, sphere_volume));
        let r_cap = match r1 {
            Some(r1) => 2.0 * r0 * r1 / (r0 + r1),
            None => 2.0 * r0,
        };
        let r_eff = r1.map_or(r0, |r1| r0 * r1 / (r0 + r1));
        let e_star = if r1.is_some() {
            crate::material::PairTable::new(&Materials::table_3_1())
                .particle_particle(0, 0)
                .e_star
        } else {
            crate::material::PairTable::new(&Materials::table_3_1())
                .particle_wall(0)
                .e_star
        };
        // In contact: eq 60 / eq 59, independent of the overlap.
        let mut worst: f64 = 0.0;
        for &d in &[0.0, 1e-9, 1e-8] {
            place(&mut sim, d);
            sim.evaluate_forces(false);
            let hertz = 4.0 / 3.0 * e_star * (r_eff * d).sqrt() * d;
            let capillary = hertz - normal_force(&sim);
            let expected = 2.0 * std::f64::consts::PI * r_cap * gamma * theta.cos();
            worst = worst.max((capillary - expected).abs() / expected);
        }
        rows.push(row(
            "bridge",
            format!(
                "{name}: contact force at δ = 0, 1, 10 nm vs eq {}",
                if r1.is_some() { "60" } else { "59" }
            ),
            worst,
            0.0,
            1e-12,
            "",
            "round-off",
        ));
        let bridge = sim.contacts().next().and_then(|(_, h)| h.bridge);
        let measured_volume = bridge.map_or(f64::NAN, |b| b.volume);
        rows.push(row(
            "bridge",
            format!("{name}: bridge volume vs 16 % α_s (V_i + V_j)"),
            measured_volume,
            volume,
            1e-14 * volume,
            "m³",
            "round-off",
        ));
        // Rupture distance: eq 53 (equal), eq 52 (ρ = R_small/R_large; wall ρ = 0, R = 2R_i).
        let (rupture, eq) = match r1 {
            Some(r1) if r1 == r0 => (cf::willett_rupture_equal(r_cap, volume, theta), "eq 53"),
            Some(r1) => (
                cf::willett_rupture_unequal(r_cap, volume, theta, r0.min(r1) / r0.max(r1)),
                "eq 52",
            ),
            None => (
                cf::willett_rupture_unequal(r_cap, volume, theta, 0.0),
                "eq 52 ρ=0",
            ),
        };
        // Slow separation: ranged force against Rabinovich, then rupture.
        let step = rupture / 1999.5; // S_c off the sampling grid
        let mut worst: f64 = 0.0;
        let mut ruptured_at = f64::NAN;
        for k in 1..3000 {
            let gap = k as f64 * step;
            place(&mut sim, -gap);
            sim.evaluate_forces(false);
            if sim.contacts().next().is_none() {
                ruptured_at = gap;
                break;
            }
            let expected = match r1 {
                Some(_) => cf::rabinovich_sphere_sphere(r_cap, volume, gap, theta, gamma),
                None => cf::rabinovich_sphere_plate(r0, volume, gap, theta, gamma),
            };
            worst = worst.max((-normal_force(&sim) - expected).abs() / expected);
        }
        rows.push(row(
            "bridge",
            format!(
                "{name}: ranged force along slow separation vs eq {}",
                if r1.is_some() { "43" } else { "33" }
            ),
            worst,
            0.0,
            1e-12,
            "",
            "round-off",
        ));
        rows.push(row(
            "bridge",
            format!("{name}: rupture gap vs Willett {eq} (+ half a step)"),
            ruptured_at,
            rupture + 0.5 * step,
            0.5 * step,
            "m",
            "one step's travel (ruptures in the first step past S_c)",
        ));
        let free_err = sim
            .particles
            .liquid
            .iter()
            .zip(&free0)
            .map(|(a, b)| (a - b).abs() / b)
            .fold(0.0, f64::max);
        rows.push(row(
            "bridge",
            format!("{name}: liquid after formation+rupture, max |ΔV_i|/V_i and total"),
            free_err.max((sim.total_liquid() - total0).abs() / total0),
            0.0,
            4.0 * f64::EPSILON,
            "",
            "round-off (one subtraction and one addition per body)",
        ));
    }

    // Many bridges: a 22 µm particle touched by eight 11 µm ones at once.
    let mut p = Particles::default();
    let (rc, rn) = (22e-6, 11e-6);
    p.push(Vec3::zeros(), rc, DENSITY, 0);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let dirs = [
        Vec3::x(),
        -Vec3::x(),
        Vec3::y(),
        -Vec3::y(),
        Vec3::z(),
        -Vec3::z(),
        Vec3::new(s, s, 0.0),
        Vec3::new(-s, -s, 0.0),
    ];
    for d in dirs {
        p.push(d * (rc + rn), rn, DENSITY, 0);
    }
    let config = SimConfig {
        materials: Materials::table_3_1(),
        wall: None,
        law: LawKind::WetHertzBridgeStatic,
        conventions: LawKind::WetHertzBridgeStatic.preset_conventions(),
        time_step: 1e-10,
    };
    let mut sim = Simulation::new(config, p).unwrap();
    sim.set_liquid_content(ALPHA).unwrap(); // the eight bridges form here
    let held = ALPHA * sphere_volume(rc);
    let total0 = ALPHA * (sphere_volume(rc) + 8.0 * sphere_volume(rn));
    // The centre's shares in the engine's (i, j) order: 16 % of what it held to each of the
    // first six bridges, the 4 % left to the seventh, nothing to the eighth (docs/model.md §3.1).
    let shares: Vec<(f64, f64)> = sim
        .contacts()
        .filter_map(|(id, h)| match (id, h.bridge) {
            (crate::engine::ContactId::Pair(0, _), Some(b)) => Some((b.from_i, b.from_j)),
            _ => None,
        })
        .collect();
    let expected_share = |k: usize| match k {
        0..6 => 0.16,
        6 => 0.04,
        _ => 0.0,
    };
    let share_err = if shares.len() == 8 {
        shares
            .iter()
            .enumerate()
            .map(|(k, (from_i, _))| (from_i / held - expected_share(k)).abs())
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };
    rows.push(row(
        "bridge",
        "8 bridges on one particle: centre's share of each, max |given/held − (16 % × 6, 4 %, 0)|",
        share_err,
        0.0,
        8.0 * f64::EPSILON,
        "",
        "the seventh is held minus six shares (six subtractions); the others copy the share",
    ));
    let given: f64 = shares.iter().map(|(from_i, _)| from_i).sum();
    rows.push(row(
        "bridge",
        "8 bridges on one particle: liquid given / liquid held",
        given / held,
        1.0,
        8.0 * f64::EPSILON,
        "",
        "all it held, given out; round-off of the eight-term sum",
    ));
    rows.push(row(
        "bridge",
        "8 bridges on one particle: centre's free liquid after formation / held",
        sim.particles.liquid[0] / held,
        0.0,
        8.0 * f64::EPSILON,
        "",
        "held minus all shares (round-off of seven subtractions)",
    ));
    let neighbour_share = 0.16 * ALPHA * sphere_volume(rn);
    let neighbour_err = shares
        .iter()
        .map(|(_, from_j)| (from_j / neighbour_share - 1.0).abs())
        .fold(
            if shares.is_empty() {
                f64::INFINITY
            } else {
                0.0
            },
            f64::max,
        );
    rows.push(row(
        "bridge",
        "8 bridges on one particle: each neighbour's share, max |given/(16 % α_s V_n) − 1|",
        neighbour_err,
        0.0,
        2.0 * f64::EPSILON,
        "",
        "one product per share",
    ));
    let bridges = sim.bonds().len();
    rows.push(row(
        "bridge",
        "8 bridges on one particle: bridges formed (neighbours still give)",
        bridges as f64,
        8.0,
        0.0,
        "",
        "exact count",
    ));
    rows.push(row(
        "bridge",
        "8 bridges on one particle: total liquid conserved, |ΔV|/V",
        (sim.total_liquid() - total0).abs() / total0,
        0.0,
        16.0 * f64::EPSILON,
        "",
        "round-off of sums over 9 particles and 8 bridges",
    ));
}

/// Nase viscous force, eqs 55/56 with R* and H clamped at H_min = 1e-3 R*.
pub(super) fn viscous(rows: &mut Vec<CheckRow>) {
    use crate::capillary::closed_form as cf;
    let liquid = crate::material::Liquid::table_3_1();
    let (mu, gamma, theta) = (liquid.viscosity, liquid.surface_tension, 5f64.to_radians());
    let r = 11e-6;
    let r_eff = 0.5 * r;
    let h_min = 1e-3 * r_eff;
    let e_star = crate::material::PairTable::new(&Materials::table_3_1())
        .particle_particle(0, 0)
        .e_star;
    let volume = 0.16 * ALPHA * 2.0 * sphere_volume(r);
    let six_pi = 6.0 * std::f64::consts::PI;
    for &(label, gap) in &[
        ("H = 10 H_min", 10.0 * h_min),
        ("H = 2 H_min", 2.0 * h_min),
        ("H = 0.5 H_min (clamped)", 0.5 * h_min),
        ("in contact δ = 5 nm (clamped)", -5e-9),
    ] {
        let mut sim = wet(LawKind::WetHertzBridge, 1.0, (r, Some(r)));
        place(&mut sim, 0.0);
        sim.evaluate_forces(false); // forms the bridge
        place(&mut sim, -gap);
        let (vn, vt) = (0.01, 0.02);
        sim.particles.velocity[0] = Vec3::new(0.5 * vn, 0.5 * vt, 0.0);
        sim.particles.velocity[1] = Vec3::new(-0.5 * vn, -0.5 * vt, 0.0);
        sim.evaluate_forces(false);
        let h = gap.max(h_min);
        let capillary = if gap > 0.0 {
            cf::rabinovich_sphere_sphere(r, volume, gap, theta, gamma)
        } else {
            cf::contact_force(r, theta, gamma)
        };
        let hertz = if gap < 0.0 {
            4.0 / 3.0 * e_star * (r_eff * -gap).sqrt() * -gap
        } else {
            0.0
        };
        let viscous_n = normal_force(&sim) + capillary - hertz;
        let expected_n = six_pi * mu * r_eff * vn * r_eff / h;
        rows.push(row(
            "viscous",
            format!("normal eq 55 at {label}"),
            viscous_n,
            expected_n,
            1e-10 * expected_n,
            "N",
            "round-off (minus the capillary and Hertz parts)",
        ));
        if gap > 0.0 {
            let expected_t = -(8.0 / 15.0 * (r_eff / h).ln() + 0.9588) * six_pi * mu * r_eff * vt;
            rows.push(row(
                "viscous",
                format!("tangential eq 56 at {label}"),
                sim.particles.force[0].y,
                expected_t,
                1e-12 * expected_t.abs(),
                "N",
                "round-off",
            ));
        }
    }
}

/// Stiff case: largest stable dt of a wet 11 µm pair at 0.1 Pa·s, against 2m*/c with
/// c = 6πμR*²/H_min. Returns (measured, expected) \[s\].
pub fn stiff_case() -> (f64, f64) {
    let r = 11e-6;
    let liquid = crate::material::Liquid::table_3_1();
    let m = DENSITY * sphere_volume(r);
    let (m_eff, r_eff) = (0.5 * m, 0.5 * r);
    let c = 6.0 * std::f64::consts::PI * liquid.viscosity * r_eff * r_eff / (1e-3 * r_eff);
    let expected = 2.0 * m_eff / c;
    // Stable: the step-to-step velocity alternation excited when the bridge forms decays.
    // Above the limit it grows until the gap opens past H_min, where c ∝ 1/H drops and the
    // growth saturates (a bounded but unphysical jitter), so a blow-up test would miss it.
    let stable = |dt: f64| {
        let mut sim = wet(LawKind::WetHertzBridge, 0.25, (r, Some(r)));
        sim.set_time_step(dt).unwrap();
        let mut v = Vec::with_capacity(1201);
        for k in 0..1201 {
            if sim.step().is_err() {
                return false;
            }
            let p = &sim.particles;
            v.push(p.velocity[0].x - p.velocity[1].x);
            let overlap = p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).norm();
            // The capillary force holds the pair in contact; a gap opening is the saturated
            // instability (the gap grows past H_min until c ∝ 1/H is small enough).
            if k >= 100 && overlap <= 0.0 {
                return false;
            }
        }
        // Period-2 (step-to-step alternating) component of the relative velocity.
        let alternation = |k: usize| (v[k + 1] - 2.0 * v[k] + v[k - 1]).abs();
        let early = (5..15).map(alternation).fold(0.0, f64::max);
        let late = (1100..1200).map(alternation).fold(0.0, f64::max);
        late < early && sim.bonds().len() == 1
    };
    let (mut lo, mut hi) = (0.1 * expected, 10.0 * expected);
    if !stable(lo) || stable(hi) {
        eprintln!(
            "stiff case: bracket failed: stable(lo) {} stable(hi) {}",
            stable(lo),
            stable(hi)
        );
        return (f64::NAN, expected);
    }
    for _ in 0..14 {
        let mid = (lo * hi).sqrt();
        if stable(mid) { lo = mid } else { hi = mid }
    }
    (lo, expected)
}

pub(super) fn stiff(rows: &mut Vec<CheckRow>) {
    let (measured, expected) = stiff_case();
    rows.push(row(
        "viscous",
        "stiff case: largest stable dt, wet 11 µm pair, μ = 0.1 Pa·s, vs 2m*/c",
        measured,
        expected,
        0.01 * expected,
        "s",
        "half-step velocity update is explicit Euler on the damper: bound 2m*/c; restitution \
         damping (−0.24 %), Hertz spring (4e-5), growth detection over 1100 steps (~0.1 %) < 1 %",
    ));
}
