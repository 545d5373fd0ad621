#![allow(missing_docs)]
#![allow(rustdoc::broken_intra_doc_links)]
//! The contact-law verification kit: two-body checks of every law against theory. The same
//! code computes the table that `capdem verify contacts` prints and that the
//! `verification/contacts.rs` tests assert on. Every row carries its tolerance and the basis
//! of that tolerance.

use crate::contact::LawKind;
use crate::engine::{SimConfig, Simulation, Wall};
use crate::material::{Materials, reduced_mass, reduced_radius};
use crate::state::{Particles, Vec3};

/// How measured and expected compare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relation {
    /// |measured − expected| ≤ tolerance.
    Equal,
    /// measured ≤ expected + tolerance.
    AtMost,
}

/// One row of the verification table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub law: String,
    pub check: String,
    pub measured: f64,
    pub expected: f64,
    /// Absolute tolerance, in the unit of `measured`.
    pub tolerance: f64,
    pub relation: Relation,
    pub unit: &'static str,
    pub basis: String,
}

impl Row {
    pub fn passed(&self) -> bool {
        let d = self.measured - self.expected;
        self.measured.is_finite()
            && match self.relation {
                Relation::Equal => d.abs() <= self.tolerance,
                Relation::AtMost => d <= self.tolerance,
            }
    }
}

fn row(
    law: &str,
    check: impl Into<String>,
    measured: f64,
    expected: f64,
    tolerance: f64,
    unit: &'static str,
    basis: impl Into<String>,
) -> Row {
    Row {
        law: law.to_string(),
        check: check.into(),
        measured,
        expected,
        tolerance,
        relation: Relation::Equal,
        unit,
        basis: basis.into(),
    }
}

/// Renders the table as aligned text.
pub fn render(rows: &[Row]) -> String {
    let cells: Vec<[String; 7]> = rows
        .iter()
        .map(|r| {
            let rel = match r.relation {
                Relation::Equal => "±",
                Relation::AtMost => "≤ +",
            };
            [
                r.law.clone(),
                r.check.clone(),
                format!("{:.6e} {}", r.measured, r.unit),
                format!("{:.6e}", r.expected),
                format!("{rel}{:.2e}", r.tolerance),
                if r.passed() { "ok" } else { "FAIL" }.to_string(),
                r.basis.clone(),
            ]
        })
        .collect();
    let header = [
        "law",
        "check",
        "measured",
        "expected",
        "tolerance",
        "",
        "basis",
    ]
    .map(String::from);
    let mut width = [0usize; 7];
    for c in std::iter::once(&header).chain(&cells) {
        for k in 0..7 {
            width[k] = width[k].max(c[k].chars().count());
        }
    }
    let mut out = String::new();
    for c in std::iter::once(&header).chain(&cells) {
        let mut line = String::new();
        for k in 0..7 {
            let pad = width[k] - c[k].chars().count();
            line.push_str(&c[k]);
            if k < 6 {
                line.push_str(&" ".repeat(pad + 2));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Table 3:1 materials with one interaction's restitution replaced.
fn materials_with(restitution: Option<f64>, friction: Option<f64>) -> Materials {
    let mut m = Materials::table_3_1();
    if let Some(e) = restitution {
        m.particle_particle.restitution = e;
        m.particle_wall.restitution = e;
    }
    if let Some(mu) = friction {
        m.particle_particle.friction = mu;
        m.particle_wall.friction = mu;
    }
    m
}

const DENSITY: f64 = 2500.0;

/// Two particles on the x axis, surface gap `gap`, approaching at relative speed `speed`
/// with the centre of mass at rest.
pub fn pair(
    law: LawKind,
    materials: Materials,
    radii: (f64, f64),
    gap: f64,
    speed: f64,
    dt: f64,
) -> Simulation {
    let mut p = Particles::default();
    p.push(Vec3::zeros(), radii.0, DENSITY, 0);
    p.push(
        Vec3::new(radii.0 + radii.1 + gap, 0.0, 0.0),
        radii.1,
        DENSITY,
        0,
    );
    let (m0, m1) = (p.mass[0], p.mass[1]);
    p.velocity[0] = Vec3::new(speed * m1 / (m0 + m1), 0.0, 0.0);
    p.velocity[1] = Vec3::new(-speed * m0 / (m0 + m1), 0.0, 0.0);
    let config = SimConfig {
        materials,
        wall: None,
        law,
        conventions: law.preset_conventions(),
        time_step: dt,
    };
    Simulation::new(config, p).expect("valid verification scene")
}

/// One particle above the wall z = 0, surface gap `gap`, moving towards it at `speed`.
pub fn on_wall(
    law: LawKind,
    materials: Materials,
    radius: f64,
    gap: f64,
    speed: f64,
    dt: f64,
) -> Simulation {
    let mut p = Particles::default();
    p.push(Vec3::new(0.0, 0.0, radius + gap), radius, DENSITY, 0);
    p.velocity[0] = Vec3::new(0.0, 0.0, -speed);
    let config = SimConfig {
        materials,
        wall: Some(Wall {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        }),
        law,
        conventions: law.preset_conventions(),
        time_step: dt,
    };
    Simulation::new(config, p).expect("valid verification scene")
}

/// Normal approach speed (positive approaching) and overlap of body 0 with body 1 or the wall.
pub fn normal_state(sim: &Simulation) -> (f64, f64) {
    let p = &sim.particles;
    match sim.wall() {
        Some(w) => (
            -p.velocity[0].dot(&w.normal),
            p.radius[0] - w.distance(&p.position[0]),
        ),
        None => {
            let d = p.position[1] - p.position[0];
            let n = d / d.norm();
            (
                (p.velocity[0] - p.velocity[1]).dot(&n),
                p.radius[0] + p.radius[1] - d.norm(),
            )
        }
    }
}

/// Runs a head-on collision until the bodies separate (or `max_steps`); returns the
/// rebound-to-impact speed ratio, the contact duration [s], and whether they separated.
pub fn collide(sim: &mut Simulation, max_steps: u64) -> (f64, f64, bool) {
    let (v0, _) = normal_state(sim);
    let mut touching_steps = 0u64;
    let mut touched = false;
    for _ in 0..max_steps {
        sim.step().expect("verification collision stays stable");
        let (vn, overlap) = normal_state(sim);
        let engaged = overlap > 0.0;
        if engaged {
            touched = true;
            touching_steps += 1;
        }
        let separated = touched && sim.contacts().next().is_none() && vn < 0.0;
        if separated {
            return (-vn / v0, touching_steps as f64 * sim.time_step(), true);
        }
    }
    let (vn, _) = normal_state(sim);
    (-vn / v0, touching_steps as f64 * sim.time_step(), false)
}

/// Hertz contact time of eq 61 (Marshall & Li): t_c = 2.868 (m*²/(E*² R* v))^{1/5} [s].
pub fn hertz_contact_time(m_eff: f64, e_star: f64, r_eff: f64, speed: f64) -> f64 {
    2.868 * (m_eff * m_eff / (e_star * e_star * r_eff * speed)).powf(0.2)
}

struct PairSpec {
    wall: bool,
    r_eff: f64,
    m_eff: f64,
    e_star: f64,
}

fn spec(materials: &Materials, wall: bool, radius: f64) -> PairSpec {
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

fn run_collision(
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
fn restitution(rows: &mut Vec<Row>) {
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
fn duration_and_energy(rows: &mut Vec<Row>) {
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

/// Sets the surface gap of body 0 and 1 (or the wall) to −overlap, bodies at rest.
pub fn place(sim: &mut Simulation, overlap: f64) {
    let p = &mut sim.particles;
    if let Some(w) = sim.config.wall {
        p.position[0] = w.point + w.normal * (p.radius[0] - overlap);
    } else {
        p.position[1] = p.position[0] + Vec3::x() * (p.radius[0] + p.radius[1] - overlap);
    }
    for v in p.velocity.iter_mut().chain(p.angular_velocity.iter_mut()) {
        *v = Vec3::zeros();
    }
}

/// Normal force on body 0 from body 1 / the wall, positive repulsive [N].
pub fn normal_force(sim: &Simulation) -> f64 {
    match sim.wall() {
        Some(w) => sim.particles.force[0].dot(&w.normal),
        None => -sim.particles.force[0].x,
    }
}

fn max_rel(pairs: impl Iterator<Item = (f64, f64)>, scale: f64) -> f64 {
    pairs
        .map(|(m, e)| (m - e).abs() / scale)
        .fold(0.0, f64::max)
}

/// Hertz F(δ) load and unload against eq 4.
fn hertz_curve(rows: &mut Vec<Row>) {
    let radius = 11e-6;
    for &wall in &[false, true] {
        let kind = if wall { "pw" } else { "pp" };
        let m = materials_with(Some(1.0), None);
        let s = spec(&m, wall, radius);
        let mut sim = if wall {
            on_wall(LawKind::HertzFrictionless, m, radius, 0.0, 0.0, 1e-10)
        } else {
            pair(
                LawKind::HertzFrictionless,
                m,
                (radius, radius),
                0.0,
                0.0,
                1e-10,
            )
        };
        // Peak overlap of a 5 m/s impact: δ_max = (15 m* v²/(16 E* √R*))^{2/5}.
        let peak = (15.0 * s.m_eff * 25.0 / (16.0 * s.e_star * s.r_eff.sqrt())).powf(0.4);
        let path: Vec<f64> = (0..=100)
            .chain((0..100).rev())
            .map(|k| peak * k as f64 / 100.0)
            .collect();
        let mut samples = Vec::new();
        for &d in &path {
            place(&mut sim, d);
            sim.evaluate_forces(false);
            let expected = 4.0 / 3.0 * s.e_star * (s.r_eff * d).sqrt() * d;
            samples.push((normal_force(&sim), expected));
        }
        let f_max = 4.0 / 3.0 * s.e_star * (s.r_eff * peak).sqrt() * peak;
        rows.push(row(
            "hertz",
            format!("F(δ) load+unload {kind} vs eq 4: max |ΔF|/F_max"),
            max_rel(samples.into_iter(), f_max),
            0.0,
            1e-13,
            "",
            "round-off (same closed form, ~10 flops)",
        ));
    }
}

/// JKR F(δ) load/unload: pull-off force, critical overlap, loop energy.
fn jkr_curve(rows: &mut Vec<Row>) {
    use crate::contact::JkrGeometry;
    let radius = 11e-6;
    for &wall in &[false, true] {
        let kind = if wall { "pw" } else { "pp" };
        let m = materials_with(Some(1.0), None);
        let s = spec(&m, wall, radius);
        let table = crate::material::PairTable::new(&m);
        let pm = if wall {
            *table.particle_wall(0)
        } else {
            *table.particle_particle(0, 0)
        };
        let jkr = JkrGeometry::new(&pm, s.r_eff);
        let (fc, a0, dc) = (
            jkr.pull_off_force(),
            jkr.equilibrium_radius(),
            jkr.critical_overlap(),
        );
        let mut sim = if wall {
            on_wall(LawKind::JkrFrictionless, m, radius, -dc, 0.0, 1e-10)
        } else {
            pair(
                LawKind::JkrFrictionless,
                m,
                (radius, radius),
                -dc,
                0.0,
                1e-10,
            )
        };
        // Approach from a gap of |δ_c|: no force until touching.
        let mut before = 0.0f64;
        for k in 0..100 {
            place(&mut sim, dc * (1.0 - k as f64 / 100.0));
            sim.evaluate_forces(false);
            before = before.max(normal_force(&sim).abs());
        }
        rows.push(row(
            "jkr",
            format!("{kind} approach: |F| before touching"),
            before,
            0.0,
            0.0,
            "N",
            "exact: a contact forms only at δ ≥ 0",
        ));
        place(&mut sim, 0.0);
        sim.evaluate_forces(false);
        rows.push(row(
            "jkr",
            format!("{kind} F at touching / F_c"),
            normal_force(&sim) / fc,
            -8.0 / 9.0,
            1e-9,
            "",
            "Newton solve of δ(a) to 1e-15 in √a: round-off",
        ));
        // Loaded branch against the parametric closed form (a → δ(a), F(a)).
        let mut samples = Vec::new();
        for k in 0..=200 {
            let a = a0 * (0.31 + 3.0 * k as f64 / 200.0);
            place(&mut sim, jkr.overlap(a));
            sim.evaluate_forces(false);
            let u = a / a0;
            samples.push((normal_force(&sim), 4.0 * fc * (u.powi(3) - u.powf(1.5))));
        }
        rows.push(row(
            "jkr",
            format!("{kind} F(δ) vs eq 13 (a from 0.31 a0 to 3.3 a0): max |ΔF|/F_c"),
            max_rel(samples.into_iter(), fc),
            0.0,
            1e-9,
            "",
            "Newton solve of δ(a) to 1e-15 in √a, near-vertical F(δ) at a_c: 1e-9",
        ));
        // Unload in steps h (δ_i = (K − i) h, so δ = 0 is a sample) to past δ_c.
        let h = -dc / 4000.0;
        let top = (jkr.overlap(3.3 * a0) / h).ceil() as i64;
        let mut f_min = f64::INFINITY;
        let mut unload: Vec<(f64, f64)> = Vec::new(); // (δ, F) for δ ≤ 0 while attached
        let mut break_at = f64::NAN;
        for i in 0.. {
            let d = (top - i) as f64 * h;
            if d < 2.0 * dc {
                break;
            }
            place(&mut sim, d);
            sim.evaluate_forces(false);
            if sim.contacts().next().is_none() {
                break_at = d + 0.5 * h;
                break;
            }
            let f = normal_force(&sim);
            f_min = f_min.min(f);
            if d <= 0.0 {
                unload.push((d, f));
            }
        }
        // ∫ F dδ from the break to 0: trapezoid, plus the last force held down to the break.
        let mut work: f64 = unload
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[0].0 - w[1].0))
            .sum();
        if let Some(&(d_last, f_last)) = unload.last() {
            work += f_last * (d_last - break_at);
        }
        rows.push(row(
            "jkr",
            format!("{kind} pull-off force: min F / F_c (F_c = 3/2 πWR*)"),
            f_min / fc,
            -1.0,
            1e-6,
            "",
            "sampling a quadratic minimum at h = |δ_c|/4000: O(h²) ≪ 1e-6",
        ));
        rows.push(row(
            "jkr",
            format!("{kind} critical overlap δ_c = −3/4 (π²W²R*/E*²)^{{1/3}}"),
            break_at,
            dc,
            h,
            "m",
            "break located within one unloading increment h",
        ));
        // Loop energy: −∫_{δ_c}^0 F dδ = 4 F_c a0²/R* [G(u0) − G(uc)],
        // G(u) = 2u⁵/5 − 2u^{7/2}/3 + u²/6, u0 = (2/3)^{2/3}, uc = 6^{−2/3}.
        let g = |u: f64| 0.4 * u.powi(5) - 2.0 / 3.0 * u.powf(3.5) + u * u / 6.0;
        let (u0, uc) = ((2.0f64 / 3.0).powf(2.0 / 3.0), 6f64.powf(-2.0 / 3.0));
        let loop_energy = -4.0 * fc * a0 * a0 / s.r_eff * (g(u0) - g(uc));
        rows.push(row(
            "jkr",
            format!("{kind} loop energy −∫F dδ (closed form ≈ 0.9356 F_c |δ_c|)"),
            -work,
            loop_energy,
            2.0 * fc * h,
            "J",
            "trapezoid with a √-singular slope at δ_c, break within h: 2 F_c h",
        ));
        // Thornton & Ning (1998): work of separation W_s = 7.09 (W⁵R*⁴/E*²)^{1/3}.
        let scale = (pm.surface_energy.powi(5) * s.r_eff.powi(4) / s.e_star.powi(2)).cbrt();
        rows.push(row(
            "jkr",
            format!("{kind} loop energy / (W⁵R*⁴/E*²)^{{1/3}} vs Thornton & Ning 1998"),
            -work / scale,
            7.09,
            0.005 + 2.0 * fc * h / scale,
            "",
            "7.09 printed to 3 digits (±0.005) + the trapezoid bound above",
        ));
    }
}

/// JKR sticking velocity by bisection against the elastic energy balance.
fn jkr_sticking(rows: &mut Vec<Row>) -> f64 {
    use crate::contact::JkrGeometry;
    let radius = 11e-6;
    let m = materials_with(Some(1.0), None);
    let s = spec(&m, false, radius);
    let pm = *crate::material::PairTable::new(&m).particle_particle(0, 0);
    let jkr = JkrGeometry::new(&pm, s.r_eff);
    let (fc, a0) = (jkr.pull_off_force(), jkr.equilibrium_radius());
    let g = |u: f64| 0.4 * u.powi(5) - 2.0 / 3.0 * u.powf(3.5) + u * u / 6.0;
    let (u0, uc) = ((2.0f64 / 3.0).powf(2.0 / 3.0), 6f64.powf(-2.0 / 3.0));
    let loop_energy = -4.0 * fc * a0 * a0 / s.r_eff * (g(u0) - g(uc));
    // Elastic JKR without damping: the pair sticks when ½ m* v² ≤ the work of separation,
    // W_s = 7.09 (W⁵R*⁴/E*²)^{1/3} (Thornton & Ning 1998; the closed form above gives 7.093).
    let w_s = 7.09 * (pm.surface_energy.powi(5) * s.r_eff.powi(4) / s.e_star.powi(2)).cbrt();
    let expected = (2.0 * w_s / s.m_eff).sqrt();
    let _ = loop_energy;
    let tc = hertz_contact_time(s.m_eff, s.e_star, s.r_eff, expected);
    let n = 1000.0;
    let dt = tc / n;
    let sticks = |v: f64| {
        let mut sim = pair(
            LawKind::JkrFrictionless,
            m.clone(),
            (radius, radius),
            0.5 * v * dt,
            v,
            dt,
        );
        let (_, _, separated) = collide(&mut sim, (30.0 * n) as u64);
        !separated
    };
    let (mut lo, mut hi) = (0.5 * expected, 2.0 * expected);
    assert!(sticks(lo) && !sticks(hi), "sticking bracket");
    for _ in 0..20 {
        let mid = 0.5 * (lo + hi);
        if sticks(mid) { lo = mid } else { hi = mid }
    }
    // Above sticking the pair rebounds with what the loop did not take:
    // e² = 1 − (v_s/v)² (elastic JKR, energy balance).
    for factor in [1.5, 3.0] {
        let v = factor * expected;
        let mut sim = pair(
            LawKind::JkrFrictionless,
            m.clone(),
            (radius, radius),
            0.5 * v * dt,
            v,
            dt,
        );
        let (e, _, _) = collide(&mut sim, (30.0 * n) as u64);
        let e_expected = (1.0 - (expected / v).powi(2)).sqrt();
        rows.push(row(
            "jkr",
            format!("pp rebound e at v = {factor} v_s vs √(1 − (v_s/v)²)"),
            e,
            e_expected,
            (4.0 / n + 0.005 / 7.09) / (2.0 * e_expected * factor * factor),
            "",
            "e² = 1 − W_s/KE: a relative error ε in W_s (4 dt/t_c + 7.09's print) gives ε/(2e f²)",
        ));
    }
    rows.push(row(
        "jkr",
        "pp sticking velocity (elastic, e=1) vs √(2 W_s/m*), W_s of Thornton & Ning 1998",
        0.5 * (lo + hi),
        expected,
        expected * (4.0 / n + 0.5 * 0.005 / 7.09) + (hi - lo),
        "m/s",
        "break inside a step at dt = t_c/1000 (×4) + half the 7.09 print precision + bisection",
    ));
    expected
}

fn rotation(axis: Vec3, angle: f64) -> nalgebra::Rotation3<f64> {
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

/// Objectivity: static rigid rotation of a loaded contact with spring history, and a
/// steady rigid rotation of a loaded contact.
fn objectivity(rows: &mut Vec<Row>) {
    let radius = 11e-6;
    let load = |rot: nalgebra::Rotation3<f64>| {
        let m = materials_with(Some(0.5), None);
        let mut sim = pair(LawKind::Hertz, m, (radius, 1.3 * radius), 0.0, 0.0, 1e-10);
        place(&mut sim, 20e-9);
        let p = &mut sim.particles;
        p.velocity[0] = Vec3::new(0.01, 0.02, -0.005);
        p.velocity[1] = Vec3::new(-0.01, -0.01, 0.004);
        p.angular_velocity[0] = Vec3::new(300.0, -200.0, 500.0);
        p.angular_velocity[1] = Vec3::new(-100.0, 400.0, 50.0);
        for v in p
            .position
            .iter_mut()
            .chain(p.velocity.iter_mut())
            .chain(p.angular_velocity.iter_mut())
        {
            *v = rot * *v;
        }
        for _ in 0..20 {
            sim.evaluate_forces(true);
        }
        let p = &sim.particles;
        [p.force[0], p.torque[0], p.torque[1]]
    };
    let rot = rotation(Vec3::new(0.3, -1.0, 0.7), 1.234);
    let a = load(nalgebra::Rotation3::identity());
    let b = load(rot);
    let err = (0..3)
        .map(|k| (b[k] - rot * a[k]).norm() / a[k].norm())
        .fold(0.0, f64::max);
    rows.push(row(
        "hertz-mindlin",
        "objectivity: rotated loaded contact (spring history, rolling), max |F'−RF|/|F|",
        err,
        0.0,
        1e-10,
        "",
        "round-off of ~20 history updates",
    ));

    // Steady rigid rotation about z of a pair along x with a stuck tangential spring.
    let m = materials_with(Some(1.0), None);
    let mut sim = pair(LawKind::Hertz, m, (radius, radius), 0.0, 0.0, 1e-10);
    let overlap = 20e-9;
    place(&mut sim, overlap);
    let half = 0.5 * (2.0 * radius - overlap);
    sim.particles.position[0] = Vec3::new(-half, 0.0, 0.0);
    sim.particles.position[1] = Vec3::new(half, 0.0, 0.0);
    sim.particles.velocity[0] = Vec3::new(0.0, 1e-3, 0.0);
    sim.particles.velocity[1] = Vec3::new(0.0, -1e-3, 0.0);
    for _ in 0..5 {
        sim.evaluate_forces(true);
    }
    let tangential = |sim: &Simulation| {
        let p = &sim.particles;
        let n = (p.position[1] - p.position[0]).normalize();
        let f = p.force[0];
        f - f.dot(&n) * n
    };
    let ft0 = tangential(&sim);
    let x0 = [sim.particles.position[0], sim.particles.position[1]];
    let omega = Vec3::new(0.0, 0.0, 2e4);
    let steps = 2000;
    let dt = std::f64::consts::FRAC_PI_2 / (omega.z * steps as f64);
    sim.set_time_step(dt).unwrap();
    for k in 1..=steps {
        let r = rotation(Vec3::z(), omega.z * dt * k as f64);
        for (i, x0) in x0.iter().enumerate() {
            let x = r * x0;
            sim.particles.position[i] = x;
            sim.particles.velocity[i] = omega.cross(&x);
            sim.particles.angular_velocity[i] = omega;
        }
        sim.evaluate_forces(true);
    }
    let ft = tangential(&sim);
    let expected = rotation(Vec3::z(), std::f64::consts::FRAC_PI_2) * ft0;
    rows.push(row(
        "hertz-mindlin",
        "objectivity: quarter turn of a rigidly rotating loaded pair, |F_t − R F_t0|/|F_t0|",
        (ft - expected).norm() / ft0.norm(),
        0.0,
        1e-9,
        "",
        "spring projected and rescaled each step: exact for rotation ⟂ n, round-off × 2000 steps",
    ));
}

/// Coulomb limit (Mindlin spring, μ|F_n|; JKR μ(F_n + 2F_c)) and rolling torque.
fn coulomb(rows: &mut Vec<Row>) {
    let radius = 11e-6;
    for &law in &[LawKind::Hertz, LawKind::DryJkr] {
        let m = materials_with(Some(1.0), None);
        let mut sim = on_wall(law, m.clone(), radius, 0.0, 0.0, 1e-10);
        let overlap = 30e-9;
        place(&mut sim, 0.0);
        sim.evaluate_forces(false); // JKR: form at touching
        place(&mut sim, overlap);
        let v = 0.1;
        let dt = sim.time_step();
        sim.particles.velocity[0] = Vec3::new(v, 0.0, 0.0);
        let pm = *crate::material::PairTable::new(&m).particle_wall(0);
        let mut first = f64::NAN;
        let mut last = Vec3::zeros();
        let mut f_n = 0.0;
        for k in 0..4000 {
            sim.particles.position[0].x += v * dt;
            sim.evaluate_forces(true);
            let f = sim.particles.force[0];
            if k == 0 {
                first = -f.x / (v * dt);
            }
            last = f;
            f_n = f.z;
        }
        let (name, a, limit_force, basis) = if law == LawKind::Hertz {
            let a = (radius * overlap).sqrt();
            (
                "hertz-mindlin",
                a,
                4.0 / 3.0 * pm.e_star * a * overlap,
                "round-off; limit μ|F_n|",
            )
        } else {
            let jkr = crate::contact::JkrGeometry::new(&pm, radius);
            let a = jkr.contact_radius(overlap, 0.0);
            (
                "jkr-mindlin",
                a,
                jkr.force(a) + 2.0 * jkr.pull_off_force(),
                "round-off; limit μ(F_n + 2F_c) (Thornton & Yin 1991)",
            )
        };
        rows.push(row(
            name,
            "tangential stiffness dF_t/ds at s=v·dt vs 8G*a",
            first,
            8.0 * pm.g_star * a,
            1e-9 * 8.0 * pm.g_star * a,
            "N/m",
            "round-off (JKR a from Newton solve)",
        ));
        rows.push(row(
            name,
            "Coulomb limit: sliding |F_t| / limit force vs μ_pw",
            last.x.abs() / limit_force,
            pm.friction,
            1e-9,
            "",
            basis,
        ));
        // Reverse the motion: the spring unloads with slope k_t, then slides the other way.
        sim.particles.velocity[0] = Vec3::new(-v, 0.0, 0.0);
        let mut reverse_slope = f64::NAN;
        for k in 0..8000 {
            let before = sim.particles.force[0].x;
            sim.particles.position[0].x -= v * dt;
            sim.evaluate_forces(true);
            if k == 0 {
                reverse_slope = (sim.particles.force[0].x - before) / (v * dt);
            }
        }
        rows.push(row(
            name,
            "cyclic loading: unloading slope after reversal vs 8G*a",
            reverse_slope,
            8.0 * pm.g_star * a,
            1e-6 * 8.0 * pm.g_star * a,
            "N/m",
            "round-off of a difference of two near-limit forces (~1e-10 relative each)",
        ));
        rows.push(row(
            name,
            "cyclic loading: reversed sliding F_t / limit force vs +μ_pw",
            sim.particles.force[0].x / limit_force,
            pm.friction,
            1e-9,
            "",
            basis,
        ));
        let _ = f_n;
    }
    // Rolling: a particle rolling without slip on the wall feels −μ_r R* F_n ω̂.
    let m = materials_with(Some(1.0), None);
    let pm = *crate::material::PairTable::new(&m).particle_wall(0);
    let mut sim = on_wall(LawKind::Hertz, m.clone(), radius, 0.0, 0.0, 1e-10);
    let overlap = 30e-9;
    place(&mut sim, overlap);
    let w = 100.0;
    let lever = radius - overlap;
    sim.particles.angular_velocity[0] = Vec3::new(0.0, w, 0.0);
    sim.particles.velocity[0] = Vec3::new(w * lever, 0.0, 0.0); // contact point at rest
    sim.evaluate_forces(true);
    let f_n = 4.0 / 3.0 * pm.e_star * (radius * overlap).sqrt() * overlap;
    rows.push(row(
        "hertz-rolling",
        "constant directional torque, rolling without slip: M_r/(R* F_n) vs μ_r",
        -sim.particles.torque[0].y / (radius * f_n),
        pm.rolling_friction,
        1e-9,
        "",
        "round-off (no slip: v_t = 0, no Mindlin torque)",
    ));
    // Twisting about the contact normal: free with the thesis's torque (dry_jkr), resisted by
    // the same magnitude μ_r R* F_lim with the formation law's (dry_jkr_formation). Reference:
    // dry_jkr's torque on the same contact rolling without slip.
    let torque_of = &|law: LawKind, spin: Vec3, slide: Vec3| {
        let mut sim = on_wall(law, m.clone(), radius, 0.0, 0.0, 1e-10);
        place(&mut sim, overlap);
        sim.particles.angular_velocity[0] = spin;
        sim.particles.velocity[0] = slide;
        sim.evaluate_forces(true);
        sim.particles.torque[0].norm()
    };
    let rolling = torque_of(
        LawKind::DryJkr,
        Vec3::new(0.0, w, 0.0),
        Vec3::new(w * lever, 0.0, 0.0),
    );
    let twist = Vec3::new(0.0, 0.0, w);
    for (law, expected, what) in [
        (LawKind::DryJkr, 0.0, "free"),
        (LawKind::DryJkrFormation, 1.0, "resisted"),
    ] {
        rows.push(row(
            law.name(),
            &format!("twisting about the normal {what}: |M| / M_rolling(dry_jkr)"),
            torque_of(law, twist, Vec3::zeros()) / rolling,
            expected,
            1e-9,
            "",
            "round-off (a twist moves no contact point: no Mindlin torque)",
        ));
    }
}

/// Liquid content of the bridge checks (1 %, the thesis's wettest case).
const ALPHA: f64 = 0.01;

fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// A wet pair (radii `radii`, or a particle on the wall when `radii.1` is `None`) touching.
fn wet(law: LawKind, restitution: f64, radii: (f64, Option<f64>)) -> Simulation {
    let m = materials_with(Some(restitution), None);
    let mut sim = match radii.1 {
        Some(r1) => pair(law, m, (radii.0, r1), 0.0, 0.0, 1e-10),
        None => on_wall(law, m, radii.0, 0.0, 0.0, 1e-10),
    };
    sim.set_liquid_content(ALPHA).unwrap();
    sim
}

fn bridge_cases() -> [(&'static str, (f64, Option<f64>)); 3] {
    [
        ("pp equal 11 µm", (11e-6, Some(11e-6))),
        ("pp unequal 11/33 µm", (11e-6, Some(33e-6))),
        ("pw 11 µm", (11e-6, None)),
    ]
}

/// Liquid bridge: force at contact, ranged force, rupture, conservation, many bridges.
fn bridges(rows: &mut Vec<Row>) {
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
    let given: f64 = sim
        .contacts()
        .filter_map(|(id, h)| match (id, h.bridge) {
            (crate::engine::ContactId::Pair(0, _), Some(b)) => Some(b.from_i),
            _ => None,
        })
        .sum();
    let bridges = sim.bonds().len();
    rows.push(Row {
        relation: Relation::AtMost,
        ..row(
            "bridge",
            "8 bridges on one particle: liquid given / liquid held (16 % to six, 4 % to the 7th)",
            given / held,
            1.0,
            2.0 * f64::EPSILON,
            "",
            "never more than held; round-off of the sum",
        )
    });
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
fn viscous(rows: &mut Vec<Row>) {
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
/// c = 6πμR*²/H_min. Returns (measured, expected) [s].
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

fn stiff(rows: &mut Vec<Row>) {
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

/// Bad-input fixtures: verification/fixtures/bad_input/*.toml, each starting with
/// `# error: <the exact error text>`.
fn bad_input(rows: &mut Vec<Row>) {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/fixtures/bad_input");
    let mut files: Vec<_> = match std::fs::read_dir(&dir) {
        Ok(d) => d.filter_map(|e| e.ok()).map(|e| e.path()).collect(),
        Err(_) => Vec::new(),
    };
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    let mut matched = 0usize;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# error: "))
            .unwrap_or("<missing # error: line>")
            .to_string();
        let got = match crate::scene::Scene::check_text(&text) {
            Ok(_) => "<accepted>".to_string(),
            Err(e) => e.to_string(),
        };
        if got == expected {
            matched += 1;
        } else {
            eprintln!(
                "bad-input fixture {}: expected `{expected}`, got `{got}`",
                f.display()
            );
        }
    }
    rows.push(row(
        "input",
        format!(
            "bad-input fixtures refused with their exact error text ({} files)",
            files.len()
        ),
        matched as f64,
        files.len().max(1) as f64,
        0.0,
        "",
        "exact text match",
    ));
}

/// The whole kit.
pub fn contacts() -> Vec<Row> {
    let mut rows = Vec::new();
    restitution(&mut rows);
    duration_and_energy(&mut rows);
    hertz_curve(&mut rows);
    jkr_curve(&mut rows);
    jkr_sticking(&mut rows);
    objectivity(&mut rows);
    coulomb(&mut rows);
    bridges(&mut rows);
    viscous(&mut rows);
    stiff(&mut rows);
    bad_input(&mut rows);
    rows
}
