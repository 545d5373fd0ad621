//! Normal force curves: Hertz (eq 4) and JKR load/unload, pull-off, break, loop energy; JKR sticking velocity.

use super::*;

/// Hertz F(δ) load and unload against eq 4.
pub(super) fn hertz_curve(rows: &mut Vec<CheckRow>) {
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
pub(super) fn jkr_curve(rows: &mut Vec<CheckRow>) {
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
pub(super) fn jkr_sticking(rows: &mut Vec<CheckRow>) -> f64 {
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
