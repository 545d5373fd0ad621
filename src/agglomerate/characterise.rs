//! Characterisation of an agglomerate at rest (thesis 3.3.3, Table 3:4, Fig 3:4).
//!
//! # Porosity
//! Two measures, both printed:
//! - **gyration**: the mass-weighted radius of gyration of the solid,
//!   R_g² = Σ m_i (|x_i − x_c|² + (3/5) r_i²) / Σ m_i (each sphere's own (3/5)r² about its
//!   centre), gives the radius of the equivalent uniform sphere R = √(5/3) R_g (a uniform ball
//!   has R_g² = (3/5)R²); porosity = 1 − ΣV_p / (4/3 π R³). This is the whole-agglomerate
//!   measure, comparable with Table 3:4's 52 %.
//! - **core**: the void fraction of the ball of radius R/2 about the centre of mass, by
//!   counting grid points (spacing r_min/4) inside a particle; free of the rough surface.
//!   The grid is bounded ([`MAX_POROSITY_POINTS`]): a state whose ball holds more points is
//!   refused, never sampled.
//!
//! # Coordination number
//! The number of bonds of each particle (attached JKR contacts for dry, liquid bridges for wet:
//! the analysis's definition, [`crate::analysis`]), as a histogram and a mean.
//!
//! # Bond energy
//! Σ E_bond over all bonds (eq 68 dry, eq 69 wet: the Δ denominator, eq 67), and Δ at the
//! Table 4:1 velocities, Δ(V) = ½ M V² / ΣE_bond.

use crate::analysis::{BondKind, BondModel, total_bond_energy};
use crate::error::{InputError, check};
use crate::state::{Particles, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Table 3:4 and Fig 3:4 quantities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Characterisation {
    /// Dry or wet: which bonds and bond energies are counted.
    pub model: BondKind,
    /// Number of particles.
    pub particles: usize,
    /// Total mass \[kg\] (Table 3:4: 0.302 mg).
    pub mass_kg: f64,
    /// Smallest particle radius \[m\].
    pub radius_min_m: f64,
    /// Largest particle radius \[m\].
    pub radius_max_m: f64,
    /// Σ particle volume \[m³\].
    pub solid_volume_m3: f64,
    /// Mass-weighted radius of gyration of the solid \[m\].
    pub radius_of_gyration_m: f64,
    /// √(5/3) R_g \[m\].
    pub equivalent_radius_m: f64,
    /// 1 − ΣV_p / (4/3 π R³), R = √(5/3) R_g.
    pub porosity_gyration: f64,
    /// Void fraction of the ball of radius R/2 about the centre of mass.
    pub porosity_core: f64,
    /// Bonds (pairs).
    pub bonds: usize,
    /// `coordination_histogram[k]` = particles with k bonds.
    pub coordination_histogram: Vec<usize>,
    /// Mean coordination number, 2 × bonds / particles.
    pub mean_coordination: f64,
    /// Σ E_bond over the bonds \[J\].
    #[serde(rename = "bond_energy_J")]
    pub bond_energy_j: f64,
    /// (V [m/s], Δ = ½ M V² / ΣE_bond) at the Table 4:1 velocities.
    pub delta_at_velocity: Vec<(f64, f64)>,
}

/// Velocities of Table 4:1 [m/s].
pub const TABLE_4_1_VELOCITIES: [f64; 7] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.2];

/// Characterises `p` with bonds `bonds` (0-based pairs) under `model`. Refused (the error
/// names the grid's point count and its bound) when the core-porosity grid would exceed
/// [`MAX_POROSITY_POINTS`].
pub fn characterise(
    p: &Particles,
    bonds: &[(u32, u32)],
    model: &BondModel,
) -> Result<Characterisation, InputError> {
    let n = p.len();
    let mass = p.total_mass();
    let (centre, rg) = gyration(p);
    let r_eq = (5.0f64 / 3.0).sqrt() * rg;
    let solid: f64 = p.radius.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).sum();
    let porosity_gyration = 1.0 - solid / (4.0 / 3.0 * PI * r_eq.powi(3));
    let r_min = p.radius.iter().cloned().fold(f64::INFINITY, f64::min);
    let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
    let porosity_core = core_porosity(p, centre, 0.5 * r_eq, 0.25 * r_min)?;
    let mut degree = vec![0usize; n];
    for &(i, j) in bonds {
        degree[i as usize] += 1;
        degree[j as usize] += 1;
    }
    let kmax = degree.iter().cloned().max().unwrap_or(0);
    let mut hist = vec![0usize; kmax + 1];
    for &d in &degree {
        hist[d] += 1;
    }
    let bond_energy = total_bond_energy(p, bonds, model);
    Ok(Characterisation {
        model: model.kind(),
        particles: n,
        mass_kg: mass,
        radius_min_m: r_min,
        radius_max_m: r_max,
        solid_volume_m3: solid,
        radius_of_gyration_m: rg,
        equivalent_radius_m: r_eq,
        porosity_gyration,
        porosity_core,
        bonds: bonds.len(),
        coordination_histogram: hist,
        mean_coordination: 2.0 * bonds.len() as f64 / n as f64,
        bond_energy_j: bond_energy,
        delta_at_velocity: TABLE_4_1_VELOCITIES
            .iter()
            .map(|&v| (v, 0.5 * mass * v * v / bond_energy))
            .collect(),
    })
}

/// Centre of mass and radius of gyration (the spheres' own (3/5)r² included) [m].
fn gyration(p: &Particles) -> (Vec3, f64) {
    let n = p.len();
    let mass = p.total_mass();
    let centre: Vec3 = (0..n).map(|i| p.mass[i] * p.position[i]).sum::<Vec3>() / mass;
    let rg2 = (0..n)
        .map(|i| p.mass[i] * ((p.position[i] - centre).norm_squared() + 0.6 * p.radius[i].powi(2)))
        .sum::<f64>()
        / mass;
    (centre, rg2.sqrt())
}

/// Equivalent radius √(5/3) R_g \[m\], as [`characterise`] gives it, without the rest (the
/// core porosity's grid among it).
pub fn equivalent_radius(p: &Particles) -> f64 {
    (5.0f64 / 3.0).sqrt() * gyration(p).1
}

/// Most points the core-porosity grid may sample (the cube of side 2⌊radius/spacing⌋ + 1
/// that holds the ball). The thesis's 4000-particle agglomerates (Table 3:4;
/// paper/agglomerates/dry4000.ck.json: R/2 = 196 µm at r_min/4 = 2.75 µm) sample 143³ =
/// 2.9e6 (under 1 s on the 2-core build machine); the bound is 34 times that, about 1.4e5
/// particles of the thesis's sizes (the points grow as the particle count) and under 30 s.
/// Without it a scattered state (one particle far away, or a wetting blown apart by its
/// step) asked for 5.4e12 bytes or looped for days (issue 18 fuzzing).
pub const MAX_POROSITY_POINTS: f64 = 1e8;

/// Void fraction of the ball (`centre`, `radius`), sampled on a cubic grid of `spacing`.
/// Refused when the grid has more than [`MAX_POROSITY_POINTS`] points, or a radius or
/// spacing that is not a finite positive number gives none.
pub fn core_porosity(
    p: &Particles,
    centre: Vec3,
    radius: f64,
    spacing: f64,
) -> Result<f64, InputError> {
    let steps = (radius / spacing).floor();
    check(
        "core porosity grid points",
        (2.0 * steps + 1.0).powi(3),
        &format!(
            "[1, {MAX_POROSITY_POINTS:e}] (the ball of radius {radius:e} m about the centre of \
             mass sampled every {spacing:e} m)"
        ),
        |n| (1.0..=MAX_POROSITY_POINTS).contains(&n),
    )?;
    let steps = steps as i64;
    // Cell list of the particles near the ball: cells of a diameter, or of radius/32 where
    // that is larger, so the list has at most 66³ cells. Any cell of at least a radius finds
    // every sphere that holds a point in the 27 cells about it: the hits are the same. Within
    // the point bound and with characterise's spacing r_min/4, radius ≤ 58 r_min < 64 r_max:
    // the cells are the diameter.
    let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
    let cell = (2.0 * r_max).max(radius / 32.0);
    let lo = centre - Vec3::repeat(radius + cell);
    let dim = ((2.0 * (radius + cell) / cell).ceil() as usize).max(1);
    let key = |x: &Vec3| -> Option<[usize; 3]> {
        let mut c = [0; 3];
        for k in 0..3 {
            let f = ((x[k] - lo[k]) / cell).floor();
            if f < 0.0 || f >= dim as f64 {
                return None;
            }
            c[k] = f as usize;
        }
        Some(c)
    };
    let mut grid = vec![Vec::new(); dim * dim * dim];
    for i in 0..p.len() {
        if let Some(c) = key(&p.position[i]) {
            grid[(c[0] * dim + c[1]) * dim + c[2]].push(i);
        }
    }
    let (mut inside, mut solid) = (0u64, 0u64);
    for a in -steps..=steps {
        for b in -steps..=steps {
            for c in -steps..=steps {
                let off = Vec3::new(a as f64, b as f64, c as f64) * spacing;
                if off.norm() > radius {
                    continue;
                }
                inside += 1;
                let x = centre + off;
                let Some(k) = key(&x) else { continue };
                let mut hit = false;
                'n: for i0 in k[0].saturating_sub(1)..(k[0] + 2).min(dim) {
                    for i1 in k[1].saturating_sub(1)..(k[1] + 2).min(dim) {
                        for i2 in k[2].saturating_sub(1)..(k[2] + 2).min(dim) {
                            for &i in &grid[(i0 * dim + i1) * dim + i2] {
                                if (p.position[i] - x).norm() <= p.radius[i] {
                                    hit = true;
                                    break 'n;
                                }
                            }
                        }
                    }
                }
                solid += hit as u64;
            }
        }
    }
    if inside == 0 {
        return Ok(f64::NAN);
    }
    Ok(1.0 - solid as f64 / inside as f64)
}

impl Characterisation {
    /// Human-readable table, with Table 3:4's values beside.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        use std::fmt::Write as _;
        let _ = writeln!(
            s,
            "{} agglomerate                       capdem      Table 3:4",
            self.model
        );
        let _ = writeln!(
            s,
            "porosity (R_g, sqrt(5/3)) [%]      {:10.2}   52",
            100.0 * self.porosity_gyration
        );
        let _ = writeln!(
            s,
            "porosity (core ball R/2) [%]       {:10.2}   -",
            100.0 * self.porosity_core
        );
        let _ = writeln!(
            s,
            "mass [mg]                          {:10.4}   0.302",
            self.mass_kg * 1e6
        );
        let _ = writeln!(
            s,
            "particles                          {:10}   4000",
            self.particles
        );
        let _ = writeln!(
            s,
            "radius [um]                   {:7.2} - {:5.2}   11 - 43.94",
            self.radius_min_m * 1e6,
            self.radius_max_m * 1e6
        );
        let _ = writeln!(
            s,
            "equivalent radius [um]             {:10.1}",
            self.equivalent_radius_m * 1e6
        );
        let _ = writeln!(
            s,
            "bonds / mean coordination     {:8} / {:5.3}",
            self.bonds, self.mean_coordination
        );
        let _ = writeln!(s, "coordination histogram (k: particles):");
        for (k, c) in self.coordination_histogram.iter().enumerate() {
            let _ = writeln!(s, "  {k:2}: {c}");
        }
        let _ = writeln!(
            s,
            "bond energy sum [J]                {:10.4e}",
            self.bond_energy_j
        );
        for (v, d) in &self.delta_at_velocity {
            let _ = writeln!(s, "  delta at {v:3.1} m/s: {d:.4e}");
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn core_porosity_of_one_big_sphere_is_zero_and_of_empty_space_one() {
        let mut p = Particles::default();
        p.push(Vec3::zeros(), 1.0, 1.0, 0);
        assert_eq!(core_porosity(&p, Vec3::zeros(), 0.5, 0.05), Ok(0.0));
        assert_eq!(
            core_porosity(&p, Vec3::new(10.0, 0.0, 0.0), 0.5, 0.05),
            Ok(1.0)
        );
    }
}
