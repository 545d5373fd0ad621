//! Tangential and rolling: objectivity under rigid rotation, the Coulomb and rolling limits.

use super::*;

pub(super) fn rotation(axis: Vec3, angle: f64) -> nalgebra::Rotation3<f64> {
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

/// Objectivity: static rigid rotation of a loaded contact with spring history, and a
/// steady rigid rotation of a loaded contact.
pub(super) fn objectivity(rows: &mut Vec<CheckRow>) {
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
pub(super) fn coulomb(rows: &mut Vec<CheckRow>) {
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
