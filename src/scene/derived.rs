//! What a scene's materials imply, computed from the scene (not from Table 3:1): Tabor
//! numbers, JKR pull-off force and bond energies, the in-contact capillary force and the
//! contact time scales, for the extreme pairs of its size distribution. `capdem scene check`
//! prints them, so that a user sees what a material change does before running it.

use super::Scene;
use crate::analysis::{BondKind, BondModel};
use crate::contact::JkrGeometry;
use crate::error::InputError;
use crate::material::PairTable;
use crate::timestep::TimeScales;
use serde::Serialize;
use std::f64::consts::PI;

/// Equilibrium separation D0 of the Tabor number \[m\] (thesis 3.3.1.1: 1.65 Å).
pub const TABOR_D0: f64 = 1.65e-10;

/// Fraction of the limiting time scale taken as a time-step candidate (thesis 3.3.2.3: 1 %).
pub const DT_FRACTION: f64 = 0.01;

/// The derived quantities of one pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairQuantities {
    /// Which pair: `r_min-r_min`, `r_max-r_max`, `r_min-wall`, `r_max-wall`.
    pub pair: String,
    /// Reduced radius R* \[m\].
    pub reduced_radius_m: f64,
    /// Effective modulus E* (eq 10) \[Pa\].
    pub effective_modulus_pa: f64,
    /// Work of adhesion of the pair W = √(W_i W_j) (eq 58) [J/m²].
    pub work_of_adhesion_j_per_m2: f64,
    /// Tabor number (R*W²/(E*²D0³))^{1/3} [-]: JKR applies above about 3.
    pub tabor_number: f64,
    /// JKR pull-off force (3/2)πWR* (eq 14) \[N\].
    pub pull_off_force_n: f64,
    /// JKR equilibrium contact radius a0 (eq 15, with its cube root) \[m\].
    pub equilibrium_radius_m: f64,
    /// Dry bond energy 0.6πa0²W (eq 68) \[J\]; pairs only.
    pub dry_bond_energy_j: Option<f64>,
    /// In-contact capillary force 2πRγ cos θ (eq 60; wall eq 59) \[N\].
    pub capillary_force_n: f64,
    /// Wet bond energy (eq 69) \[J\]; pairs only.
    pub wet_bond_energy_j: Option<f64>,
    /// Hertz contact time (eq 61) at the reference speed \[s\].
    pub hertz_contact_time_s: f64,
    /// 1 % of the limiting dry time scale (eq 61 or the oscillator period) \[s\].
    pub dt_candidate_dry_s: f64,
    /// 1 % of the limiting wet time scale, the viscous relaxation m*/c included \[s\].
    pub dt_candidate_wet_s: f64,
}

/// The derived quantities of `scene`'s extreme pairs; contact times at `speed` (the scene's
/// impact velocity, or 1 m/s).
pub fn derived(scene: &Scene) -> Result<Vec<PairQuantities>, InputError> {
    scene.validate()?;
    let materials = scene.materials();
    let table = PairTable::new(&materials);
    // The bounds of the distribution: the classes' extreme radii, or the listed ones.
    let radii: Vec<f64> = match &scene.size_distribution.radii {
        Some(r) => r.clone(),
        None => scene
            .classes()?
            .iter()
            .flat_map(|c| [c.r_min, c.r_max])
            .collect(),
    };
    let r_min = radii.iter().cloned().fold(f64::INFINITY, f64::min);
    let r_max = radii.iter().cloned().fold(0.0, f64::max);
    let speed = scene.impact.velocity.unwrap_or(1.0);
    let density = materials.particles[0].density;
    let mass = |r: f64| density * 4.0 / 3.0 * PI * r.powi(3);
    let liquid = materials.liquid;
    let dry = BondModel::from_materials(BondKind::Dry, &materials);
    let wet = BondModel::from_materials(BondKind::Wet, &materials);
    let mut out = Vec::new();
    for (name, r, wall) in [
        ("r_min-r_min", r_min, false),
        ("r_max-r_max", r_max, false),
        ("r_min-wall", r_min, true),
        ("r_max-wall", r_max, true),
    ] {
        let pm = if wall {
            table.particle_wall(0)
        } else {
            table.particle_particle(0, 0)
        };
        let (r_star, m_star, capillary_radius) = if wall {
            (r, mass(r), 2.0 * r)
        } else {
            (0.5 * r, 0.5 * mass(r), r)
        };
        let jkr = JkrGeometry::new(pm, r_star);
        let scales = |viscous| TimeScales::of_contact(m_star, pm.e_star, r_star, speed, viscous);
        let wet_scales = scales(Some((liquid.viscosity, liquid.min_separation_ratio)));
        out.push(PairQuantities {
            pair: name.into(),
            reduced_radius_m: r_star,
            effective_modulus_pa: pm.e_star,
            work_of_adhesion_j_per_m2: pm.surface_energy,
            tabor_number: (r_star * pm.surface_energy.powi(2)
                / (pm.e_star.powi(2) * TABOR_D0.powi(3)))
            .cbrt(),
            pull_off_force_n: jkr.pull_off_force(),
            equilibrium_radius_m: jkr.equilibrium_radius(),
            dry_bond_energy_j: (!wall).then(|| dry.bond_energy(r, r)),
            capillary_force_n: 2.0
                * PI
                * capillary_radius
                * liquid.surface_tension
                * pm.contact_angle.cos(),
            wet_bond_energy_j: (!wall).then(|| wet.bond_energy(r, r)),
            hertz_contact_time_s: wet_scales.hertz_contact_time,
            dt_candidate_dry_s: scales(None).dt_candidate(DT_FRACTION),
            dt_candidate_wet_s: wet_scales.dt_candidate(DT_FRACTION),
        });
    }
    Ok(out)
}

/// A plain-text table of [`derived`].
pub fn to_text(rows: &[PairQuantities]) -> String {
    let mut s = format!(
        "{:12} {:>10} {:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
        "pair",
        "R* [m]",
        "Tabor",
        "F_c [N]",
        "E_dry [J]",
        "F_cap [N]",
        "E_wet [J]",
        "dt dry",
        "dt wet"
    );
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3e}"));
    for r in rows {
        s.push_str(&format!(
            "{:12} {:>10.3e} {:>7.1} {:>10.3e} {:>10} {:>10.3e} {:>10} {:>10.3e} {:>10.3e}\n",
            r.pair,
            r.reduced_radius_m,
            r.tabor_number,
            r.pull_off_force_n,
            opt(r.dry_bond_energy_j),
            r.capillary_force_n,
            opt(r.wet_bond_energy_j),
            r.dt_candidate_dry_s,
            r.dt_candidate_wet_s
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Materials::table_3_1()` is golden/table_3_1_materials.toml: every value the table
    /// prints, to rounding of the unit conversion (1e-12).
    #[test]
    fn table_3_1_is_the_golden_file() {
        let g = crate::golden::data::materials();
        let m = crate::material::Materials::table_3_1();
        let (p, w) = (&m.particles[0], &m.wall);
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        for (name, ours, golden) in [
            ("particle E", p.young_modulus, g.particle_modulus),
            ("wall E", w.young_modulus, g.wall_modulus),
            ("particle nu", p.poisson_ratio, g.particle_poisson),
            ("wall nu", w.poisson_ratio, g.wall_poisson),
            ("density", p.density, g.density),
            ("particle W", p.surface_energy, g.particle_energy),
            ("wall W", w.surface_energy, g.wall_energy),
            ("contact angle", p.contact_angle, g.contact_angle),
            ("wall contact angle", w.contact_angle, g.contact_angle),
            (
                "surface tension",
                m.liquid.surface_tension,
                g.surface_tension,
            ),
            ("viscosity", m.liquid.viscosity, g.viscosity),
            ("D0", TABOR_D0, g.d0),
        ] {
            assert!(
                close(ours, golden),
                "{name}: {ours} against golden {golden}"
            );
        }
    }

    /// The thesis scene's Tabor numbers of the smallest particles are those of the golden
    /// tables' own code (src/golden/compute.rs, from the golden file): 76.6 and 56.7, where the
    /// thesis prints 65 and 60 (paper/tables/tabor.md explains the difference).
    #[test]
    fn thesis_tabor_numbers_are_the_golden_tables() {
        use crate::golden::compute::{Pair, tabor_of_pair};
        let rows = derived(&Scene::thesis()).unwrap();
        let get = |p: &str| rows.iter().find(|r| r.pair == p).unwrap().tabor_number;
        let g = crate::golden::data::materials();
        let r = 11e-6;
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(close(
            get("r_min-r_min"),
            tabor_of_pair(&Pair::particles(r, r), &g)
        ));
        assert!(close(get("r_min-wall"), tabor_of_pair(&Pair::wall(r), &g)));
    }

    /// Halving the work of adhesion: Tabor ∝ W^{2/3}, F_c ∝ W, eq 68 ∝ W^{5/3}; halving γ:
    /// the capillary force ∝ γ; the time scales do not change. Rounding only (1e-12).
    #[test]
    fn derived_quantities_follow_the_materials() {
        let base = derived(&Scene::thesis()).unwrap();
        let mut s = Scene::thesis();
        for m in s.particle_materials.iter_mut() {
            m.work_of_adhesion = m.work_of_adhesion.map(|w| 0.5 * w);
        }
        s.wall_material.work_of_adhesion = s.wall_material.work_of_adhesion.map(|w| 0.5 * w);
        s.liquid.surface_tension = s.liquid.surface_tension.map(|g| 0.5 * g);
        let half = derived(&s).unwrap();
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        for (a, b) in base.iter().zip(&half) {
            assert!(close(a.tabor_number / b.tabor_number, 2f64.powf(2.0 / 3.0)));
            assert!(close(a.pull_off_force_n / b.pull_off_force_n, 2.0));
            assert!(close(a.capillary_force_n / b.capillary_force_n, 2.0));
            if let (Some(x), Some(y)) = (a.dry_bond_energy_j, b.dry_bond_energy_j) {
                assert!(close(x / y, 2f64.powf(5.0 / 3.0)));
            }
            assert_eq!(a.dt_candidate_dry_s, b.dt_candidate_dry_s);
        }
    }
}
