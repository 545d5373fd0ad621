//! Restitution, contact duration and energy: head-on collisions of two bodies.

use super::*;

pub(super) struct PairSpec {
    pub(super) wall: bool,
    pub(super) r_eff: f64,
    pub(super) m_eff: f64,
    pub(super) e_star: f64,
}

pub(super) fn spec(materials: &Materials, wall: bool, radius: f64) -> PairSpec {
    let m = DENSITY * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    let table = crate::material::PairTable::new(materials);
    if wall {
        PairSpec {
            wall,
            r_eff: radius,
            m_eff: m,
            e_star: table.particle_wall(0).e_star,
        }
    } else {
        PairSpec {
            wall,
            r_eff: reduced_radius(radius, Some(radius)),
            m_eff: reduced_mass(m, Some(m)),
            e_star: table.particle_particle(0, 0).e_star,
        }
    }
}

pub(super) fn run_collision(
    law: LawKind,
    materials: Materials,
    wall: bool,
    radius: f64,
    speed: f64,
    steps_per_contact: f64,
) -> (f64, f64, bool, f64) {
    let s = spec(&materials, wall, radius);
    let tc = hertz_contact_time(s.m_eff, s.e_star, s.r_eff, speed);
    let dt = tc / steps_per_contact;
    // Start half a step's travel from touching.
    let gap = 0.5 * speed * dt;
    let mut sim = if s.wall {
        on_wall(law, materials, radius, gap, speed, dt)
    } else {
        pair(law, materials, (radius, radius), gap, speed, dt)
    };
    let (e, duration, separated) = collide(&mut sim, (20.0 * steps_per_contact) as u64);
    (e, duration, separated, tc)
}

/// Restitution: head-on collisions, frictionless Hertz with restitution damping.
pub(super) fn restitution(rows: &mut Vec<CheckRow>) {
    let radius = 11e-6;
    // Basis of the tolerance: contact onset and release fall inside a step, a first-order
    // error in dt/t_c; the convergence rows below show it (≈ 0.1–0.8 e dt/t_c measured),
    // so 2 e dt/t_c bounds it.
    let basis = "first order in dt/t_c (onset/release inside a step): 2 e dt/t_c";
    for &wall in &[false, true] {
        let kind = if wall { "pw" } else { "pp" };
        for &e in &[0.25, 0.3, 0.5, 0.9] {
            for &v in &[0.5, 2.0, 5.0] {
                let n = 200.0;
                let m = materials_with(Some(e), None);
                let (measured, _, separated, _) =
                    run_collision(LawKind::HertzFrictionless, m, wall, radius, v, n);
                rows.push(row(
                    "hertz",
                    format!("restitution {kind} e={e} v={v} m/s, dt=t_c/{n}"),
                    if separated { measured } else { f64::NAN },
                    e,
                    2.0 * e / n,
                    "",
                    basis,
                ));
            }
        }
        for &n in &[25.0, 50.0, 100.0, 200.0, 400.0, 800.0] {
            let e = 0.5;
            let m = materials_with(Some(e), None);
            let (measured, _, _, _) =
                run_collision(LawKind::HertzFrictionless, m, wall, radius, 1.0, n);
            rows.push(row(
                "hertz",
                format!("restitution {kind} e={e} v=1 m/s, dt convergence dt=t_c/{n}"),
                measured,
                e,
                2.0 * e / n,
                "",
                basis,
            ));
        }
    }
}

/// Contact duration against eq 61 (e = 1), and energy conservation (e = 1, no friction).
pub(super) fn duration_and_energy(rows: &mut Vec<CheckRow>) {
    let radius = 11e-6;
    for &wall in &[false, true] {
        let kind = if wall { "pw" } else { "pp" };
        for &v in &[0.5, 5.0] {
            let n = 20000.0;
            let m = materials_with(Some(1.0), None);
            let (_, duration, _, tc) =
                run_collision(LawKind::HertzFrictionless, m, wall, radius, v, n);
            rows.push(row(
                "hertz",
                format!("contact duration {kind} e=1 v={v} m/s vs eq 61"),
                duration,
                tc,
                tc * (2.0 / n + 2e-4),
                "s",
                "two steps (onset/release) + 2e-4 rel (2.868 printed to 4 digits; exact 2.8683)",
            ));
        }
        let n = 200.0;
        let m = materials_with(Some(1.0), None);
        let (e, _, _, _) = run_collision(LawKind::HertzFrictionless, m, wall, radius, 2.0, n);
        rows.push(row(
            "hertz",
            format!("energy conservation {kind} e=1 no friction: KE_after/KE_before − 1"),
            e * e - 1.0,
            0.0,
            1.0 / (n * n),
            "",
            "velocity Verlet second order, force continuous at touching: (dt/t_c)²",
        ));
    }
}
