//! Stiff lubrication without a tiny step: each `ViscousIntegration` treatment on a wet
//! 11 µm pair at 0.1 Pa·s (explicit limit 2m*/c = 1.344 ns, c = 6πμR*²/H_min), stable at
//! ≥ 10× that limit and converging to the explicit solution as dt → 0.

use capdem::contact::LawKind;
use capdem::engine::scenes::pair;
use capdem::engine::{Simulation, ViscousIntegration};
use capdem::material::{Liquid, Materials};
use std::f64::consts::PI;

const R: f64 = 11e-6;
/// Approach speed at first contact [m/s] (the bridge forms then and the damper engages).
const SPEED: f64 = 0.1;

/// Explicit stability limit of the lubricated contact, 2m*/c (docs/model.md §3.6, §6).
fn explicit_limit() -> f64 {
    let liquid = Liquid::table_3_1();
    let m_eff = 0.5 * 2500.0 * 4.0 / 3.0 * PI * R.powi(3);
    let r_eff = 0.5 * R;
    let c = 6.0 * PI * liquid.viscosity * r_eff * r_eff / (liquid.min_separation_ratio * r_eff);
    2.0 * m_eff / c
}

fn wet_pair(integration: ViscousIntegration, dt: f64) -> Simulation {
    let mut sim = pair(
        LawKind::WetHertzBridge,
        Materials::table_3_1(),
        (R, R),
        0.0,
        SPEED,
        dt,
    );
    sim.set_liquid_content(0.01).unwrap();
    sim.set_viscous_integration(integration);
    sim
}

/// (overlap [m], approach speed v0 − v1 along x [m/s]).
fn state(sim: &Simulation) -> (f64, f64) {
    let p = &sim.particles;
    (
        p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).norm(),
        p.velocity[0].x - p.velocity[1].x,
    )
}

/// Stable: no blow-up, the capillary force keeps the pair in contact with its bridge, and
/// no step-to-step velocity alternation survives (the explicit instability is a growing
/// period-2 mode that opens the gap, see the kit's stiff case).
fn stable(integration: ViscousIntegration, dt: f64, duration: f64) -> Result<(), String> {
    let mut sim = wet_pair(integration, dt);
    let steps = (duration / dt).ceil() as usize;
    let mut v = Vec::with_capacity(steps);
    for k in 0..steps {
        sim.step().map_err(|e| e.to_string())?;
        let (overlap, speed) = state(&sim);
        v.push(speed);
        if k >= 2 && overlap <= 0.0 {
            return Err(format!("gap opened at step {k}"));
        }
    }
    if sim.bonds().len() != 1 {
        return Err("bridge lost".into());
    }
    let alternation = |k: usize| (v[k + 1] - 2.0 * v[k] + v[k - 1]).abs();
    let early = (3..13).map(alternation).fold(0.0, f64::max);
    let late = (steps - 20..steps - 1).map(alternation).fold(0.0, f64::max);
    // The second difference of v has decayed since the bridge formed (an unstable mode
    // grows; the kit's stiff-case criterion).
    if late >= early {
        return Err(format!(
            "velocity alternation {late:e} m/s at the end vs {early:e} early"
        ));
    }
    Ok(())
}

#[test]
fn implicit_treatments_are_stable_at_ten_and_twenty_times_the_explicit_limit() {
    let limit = explicit_limit();
    // The kit's stiff case: 1.344 ns printed to 4 digits.
    assert!((limit - 1.344e-9).abs() < 1e-12, "{limit:e}");
    for factor in [10.0, 20.0] {
        let dt = factor * limit;
        // The explicit scheme fails the same criterion there (so the check can fail).
        assert!(
            stable(ViscousIntegration::Explicit, dt, 4e-6).is_err(),
            "explicit at {factor}× passed"
        );
        for integration in [
            ViscousIntegration::ExponentialPerContact,
            ViscousIntegration::ImplicitGlobal,
            ViscousIntegration::ImplicitGlobalIterative,
        ] {
            if let Err(e) = stable(integration, dt, 4e-6) {
                panic!("{integration:?} at {factor}× the explicit limit: {e}");
            }
        }
    }
    // And explicit is stable below its limit.
    stable(ViscousIntegration::Explicit, 0.5 * limit, 4e-6).unwrap();
}

/// Overlap and approach speed at T = 1 µs, relative to an explicit run at 0.02 ns.
fn errors(integration: ViscousIntegration, dts: &[f64]) -> Vec<f64> {
    let t = 1e-6;
    let run = |integration, dt: f64| {
        let mut sim = wet_pair(integration, dt);
        sim.run((t / dt).round() as u64).unwrap();
        state(&sim)
    };
    let (d_ref, v_ref) = run(ViscousIntegration::Explicit, 2e-11);
    dts.iter()
        .map(|&dt| {
            let (d, v) = run(integration, dt);
            ((d - d_ref) / d_ref).abs().max(((v - v_ref) / v_ref).abs())
        })
        .collect()
}

#[test]
fn each_treatment_converges_to_the_explicit_solution() {
    let dts = [4e-9, 2e-9, 1e-9, 5e-10, 2.5e-10, 1.25e-10];
    for integration in [
        ViscousIntegration::ExponentialPerContact,
        ViscousIntegration::ImplicitGlobal,
        ViscousIntegration::ImplicitGlobalIterative,
    ] {
        let e = errors(integration, &dts);
        eprintln!("{integration:?}: {e:?}");
        // Both are first order in dt: halving dt at least shrinks the error by 1/4
        // (first order gives 1/2; the slack covers the higher-order terms at large dt).
        for k in 1..e.len() {
            assert!(
                e[k] < 0.75 * e[k - 1],
                "{integration:?}: error {:.3e} at {:e} s vs {:.3e} at {:e} s",
                e[k],
                dts[k],
                e[k - 1],
                dts[k - 1]
            );
        }
    }
}
