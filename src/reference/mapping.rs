//! capdem's contact laws and materials as LAMMPS GRANULAR commands (issue 15), written once.
//!
//! LAMMPS side: `pair_style granular` and `fix wall/gran granular` (LAMMPS manual, "pair_style
//! granular": normal `hertz/material` and `jkr`, damping `coeff_restitution` and
//! `viscoelastic`, tangential `mindlin`, rolling `sds`). What maps exactly and what only
//! approximately:
//!
//! | quantity | capdem | LAMMPS | mapping |
//! | --- | --- | --- | --- |
//! | E* particle–particle | 1/E* = Σ(1−ν²)/E (material.rs) | E/(2(1−ν²)) for two equal materials | exact: the particle's E, ν |
//! | E* particle–wall | particle and glass (Table 3:1) | the wall's E/(2(1−ν²)): the wall is one material | exact: E_wall = 2(1−ν²) E*_pw ([`wall_modulus`]) |
//! | G* (Mindlin k_t = 8G*a) | corrected eq 11 | 1/G* = Σ2(2−ν)(1+ν)/E; wall E/(4(2−ν)(1+ν)) | exact while both ν are equal (G*/E* = (1−ν)/(2(2−ν)) in both) |
//! | JKR | F_c = 3/2 πWR* (normal.rs, eq 14) | F_pulloff = 3πγR*, γ = cohesion | exact: γ = W/2 ([`jkr_cohesion`]) |
//! | JKR break | at δ_c (dδ/da = 0, F = −5/9 F_c) as stated | at the force minimum F = −F_c, separation (3π²/16)^{1/3}(R*γ²/E*²)^{1/3} | as stated: differs, LAMMPS breaks at 0.4807 δ_c ([`LAMMPS_BREAK_RATIO`]) and its loop lacks the necking tail; `lammps_matched` (`jkr_break = max_tension`): exact |
//! | Hertz damping | γ = 2√(5/6)|β|√(2E*a m*) (eqs 6–8) | coeff_restitution: √5|β| √(m* F/δ), F/δ = 4/3 E*a | exact (same expression) |
//! | JKR damping | the same γ on S_n = 2E*a | coeff_restitution is refused with JKR; viscoelastic η = η₀ a m* | approximate: η₀ per radius class so that η = γ at a = a0 ([`viscoelastic_eta0`]); ratio √(a0/a) elsewhere |
//! | tangential damping | γ_t = 2√(5/6)|β|√(k_t m*) = γ_n·2√(G*/E*) | η_t × the normal damping | exact relative to the normal damping: η_t = 2√(G*/E*) |
//! | Coulomb limit | μ(F + 2F_c) JKR as stated, μ|F| Hertz (total force) | μ|F_ne + 2F_pulloff| JKR (F_ne without damping), μ|F| Hertz | as stated: JKR equal without damping, the damping part differs; `lammps_matched` (`friction_limit = elastic_plus_pull_off`): exact |
//! | rolling | constant torque μ_r R* F_lim from any ω ≠ 0 (tangential.rs) | SDS spring k_roll, slider at μ_roll F_crit, torque R* F_roll | limit exact (μ_roll = μ_r); the approach differs: a spring of k_roll = 2.25 μ_r² k_n(a0) (Ai et al. 2011) |
//! | twisting | not resisted (dry_jkr) | `twisting` not given: none | exact |
//!
//! [`LAMMPS_MATCHED`] is the "LAMMPS-matched" choice of capdem's conventions
//! ([`crate::contact::ConventionsPreset::LammpsMatched`], a scene's `[conventions] preset =
//! "lammps_matched"`, `capdem crosscheck lammps impact --conventions lammps_matched`): break at
//! maximum tension, limits on the elastic force + 2F_c. A `dry_jkr` run with it differs from
//! LAMMPS only in the damping of a JKR contact away from a = a0 and in the rolling spring's
//! approach to its limit (the two rows no convention can match).

use crate::contact::conventions::Conventions;
use crate::contact::{JkrGeometry, LawKind};
use crate::material::{Materials, PairMaterial, PairTable, reduced_mass, reduced_radius};
use std::f64::consts::PI;
use std::fmt::Write as _;
use thiserror::Error;

/// Why a capdem scene cannot be mapped onto LAMMPS's GRANULAR package.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MappingError {
    /// The law has a part LAMMPS cannot run (named, with the reason).
    #[error("{law}: {reason}")]
    UnsupportedLaw {
        /// The law's scene name.
        law: &'static str,
        /// What LAMMPS lacks.
        reason: &'static str,
    },
    /// More than one particle material (the mapping calibrates one).
    #[error("particle_materials.len: {0} materials; the LAMMPS mapping takes exactly 1")]
    Materials(usize),
}

/// LAMMPS's JKR break separation over capdem's |δ_c|: (3/16)^{1/3} / ((3/4)·4^{1/3}) with γ = W/2,
/// i.e. the separation of the JKR force minimum a = a0/2^{2/3} over that of a = a0/6^{2/3}.
pub const LAMMPS_BREAK_RATIO: f64 = 0.480_749_856_769_136_2;

/// capdem's conventions as LAMMPS's granular `jkr` has them: break at the force minimum, Coulomb
/// and rolling limits on |F_elastic + 2F_c|; dashpot, spring and rolling torque act in tension
/// (LAMMPS computes them for every touching pair, necking included), as in the thesis.
pub const LAMMPS_MATCHED: Conventions = Conventions::LAMMPS_MATCHED;

/// LAMMPS's JKR `cohesion` (surface energy γ) for capdem's work of adhesion W: γ = W/2.
pub fn jkr_cohesion(work_of_adhesion: f64) -> f64 {
    0.5 * work_of_adhesion
}

/// LAMMPS wall modulus that gives capdem's particle–wall E* (LAMMPS's wall E* is
/// E/(2(1−ν²)) with the wall's own E and ν).
pub fn wall_modulus(e_star: f64, poisson_ratio: f64) -> f64 {
    2.0 * (1.0 - poisson_ratio * poisson_ratio) * e_star
}

/// LAMMPS's break separation of a JKR contact (positive) \[m\].
pub fn lammps_break_separation(p: &PairMaterial, reduced_radius: f64) -> f64 {
    let gamma = jkr_cohesion(p.surface_energy);
    (3.0 * PI * PI / 16.0 * reduced_radius * gamma * gamma / (p.e_star * p.e_star)).cbrt()
}

/// Viscoelastic η₀ [1/(m s)] so that LAMMPS's η = η₀ a m* equals capdem's restitution damping
/// γ = 2√(5/6)|β|√(2E* a m*) at the JKR equilibrium contact radius a = a0 of this R*, m*.
pub fn viscoelastic_eta0(p: &PairMaterial, reduced_radius: f64, reduced_mass: f64) -> f64 {
    let a0 = JkrGeometry::new(p, reduced_radius).equilibrium_radius();
    let gamma = crate::contact::restitution_damping(p.beta, 2.0 * p.e_star * a0, reduced_mass);
    gamma / (a0 * reduced_mass)
}

/// LAMMPS's tangential damping factor η_t (tangential damping = η_t × normal damping).
pub fn tangential_damping_factor(p: &PairMaterial) -> f64 {
    2.0 * (p.g_star / p.e_star).sqrt()
}

/// SDS rolling stiffness k_roll [N/m]: 2.25 μ_r² k_n with k_n = 2E*a0 (Ai et al. 2011's
/// rolling stiffness k_r = 2.25 μ_r² k_n R*², as LAMMPS's force-per-displacement form).
pub fn rolling_stiffness(p: &PairMaterial, reduced_radius: f64) -> f64 {
    let a0 = if p.surface_energy > 0.0 {
        JkrGeometry::new(p, reduced_radius).equilibrium_radius()
    } else {
        // Hertz: a at an overlap of 1e-3 R* (no equilibrium radius without adhesion).
        (reduced_radius * 1e-3 * reduced_radius).sqrt()
    };
    2.25 * p.rolling_friction.powi(2) * 2.0 * p.e_star * a0
}

/// The capdem laws LAMMPS can run.
pub fn supported(law: LawKind) -> Result<(), MappingError> {
    let reason = match law {
        LawKind::Hertz
        | LawKind::HertzFrictionless
        | LawKind::DryJkr
        | LawKind::JkrFrictionless => return Ok(()),
        LawKind::DryJkrFormation => {
            "LAMMPS's twisting models (marshall, sds) are not capdem's torque on the whole relative rotation"
        }
        LawKind::DryJkrNetLimit => {
            "LAMMPS's JKR friction limit is |F_ne + 2F_pulloff|, not the net force"
        }
        LawKind::WetHertzBridge | LawKind::WetHertzBridgeStatic | LawKind::WetHertzExactBridge => {
            "LAMMPS's GRANULAR package has no liquid bridge (no pendular capillary force with liquid transfer, no Willett rupture, no Nase lubrication); wet impacts cannot be cross-checked"
        }
    };
    Err(MappingError::UnsupportedLaw {
        law: law.name(),
        reason,
    })
}

/// Radius classes: atom types whose pair coefficients are calibrated at one radius each.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiusClasses {
    /// Representative radius of each class (type k + 1) \[m\].
    pub radius: Vec<f64>,
    /// Class of each particle (0-based).
    pub of_particle: Vec<usize>,
}

impl RadiusClasses {
    /// `count` classes equal in log radius between the smallest and largest radius; each
    /// class is represented by the geometric mean of its bounds.
    pub fn log_spaced(radii: &[f64], count: usize) -> Self {
        let lo = radii.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = radii.iter().cloned().fold(0.0, f64::max);
        if !(hi > lo * (1.0 + 1e-12)) || count <= 1 {
            return RadiusClasses {
                radius: vec![lo],
                of_particle: vec![0; radii.len()],
            };
        }
        let span = (hi / lo).ln();
        let of_particle = radii
            .iter()
            .map(|r| (((r / lo).ln() / span * count as f64) as usize).min(count - 1))
            .collect();
        let radius = (0..count)
            .map(|k| lo * (span * (k as f64 + 0.5) / count as f64).exp())
            .collect();
        RadiusClasses {
            radius,
            of_particle,
        }
    }

    /// Number of classes (LAMMPS atom types).
    pub fn count(&self) -> usize {
        self.radius.len()
    }
}

/// The LAMMPS input lines of one capdem law and material set.
#[derive(Debug, Clone)]
pub struct Mapping {
    /// capdem's law.
    pub law: LawKind,
    /// capdem's materials (one particle material).
    pub materials: Materials,
    /// The atom types and the radius each is calibrated at.
    pub classes: RadiusClasses,
    /// Particle density [kg/m³].
    pub density: f64,
}

impl Mapping {
    /// The mapping of `law` and `materials`; refuses a law LAMMPS cannot run or more than
    /// one particle material.
    pub fn new(
        law: LawKind,
        materials: Materials,
        classes: RadiusClasses,
    ) -> Result<Self, MappingError> {
        supported(law)?;
        if materials.particles.len() != 1 {
            return Err(MappingError::Materials(materials.particles.len()));
        }
        let density = materials.particles[0].density;
        Ok(Mapping {
            law,
            materials,
            classes,
            density,
        })
    }

    fn adhesive(&self) -> bool {
        self.law.adhesive()
    }

    fn friction(&self) -> bool {
        matches!(self.law, LawKind::Hertz | LawKind::DryJkr)
    }

    fn mass(&self, r: f64) -> f64 {
        self.density * 4.0 / 3.0 * PI * r.powi(3)
    }

    /// The model part of a `pair_coeff` or `fix wall/gran granular` line for one pair of
    /// classes (`j` None: the wall), with LAMMPS's modulus `modulus`.
    fn model(&self, p: &PairMaterial, r_star: f64, m_star: f64, modulus: f64) -> String {
        let nu = self.materials.particles[0].poisson_ratio;
        let mut s = String::new();
        if self.adhesive() {
            let _ = write!(
                s,
                "jkr {modulus:.17e} {:.17e} {nu} {:.17e} damping viscoelastic",
                viscoelastic_eta0(p, r_star, m_star),
                jkr_cohesion(p.surface_energy)
            );
        } else {
            let _ = write!(
                s,
                "hertz/material {modulus:.17e} {:.17e} {nu} damping coeff_restitution",
                p.restitution
            );
        }
        if self.friction() {
            let _ = write!(
                s,
                " tangential mindlin NULL {:.17e} {:.17e} rolling sds {:.17e} 0.0 {:.17e}",
                tangential_damping_factor(p),
                p.friction,
                rolling_stiffness(p, r_star),
                p.rolling_friction
            );
        } else {
            s.push_str(" tangential linear_nohistory 0.0 0.0");
        }
        s
    }

    /// `pair_style` and every `pair_coeff` line.
    pub fn pair_commands(&self) -> String {
        let table = PairTable::new(&self.materials);
        let p = table.particle_particle(0, 0);
        let e = self.materials.particles[0].young_modulus;
        let mut out = String::from("pair_style granular\n");
        let n = self.classes.count();
        for i in 0..n {
            for j in i..n {
                let (ri, rj) = (self.classes.radius[i], self.classes.radius[j]);
                let r_star = reduced_radius(ri, Some(rj));
                let m_star = reduced_mass(self.mass(ri), Some(self.mass(rj)));
                let _ = writeln!(
                    out,
                    "pair_coeff {} {} {}",
                    i + 1,
                    j + 1,
                    self.model(p, r_star, m_star, e)
                );
            }
        }
        out
    }

    /// One `fix wall/gran granular` per class (LAMMPS's wall model has one coefficient set),
    /// with per-atom contact output; groups `c1`, `c2`, … must exist ([`Self::group_commands`]).
    pub fn wall_commands(&self, z: f64) -> String {
        let table = PairTable::new(&self.materials);
        let p = table.particle_wall(0);
        let nu = self.materials.particles[0].poisson_ratio;
        let modulus = wall_modulus(p.e_star, nu);
        let mut out = String::new();
        for (k, &r) in self.classes.radius.iter().enumerate() {
            let _ = writeln!(
                out,
                "fix wall{k} c{k} wall/gran granular {} zplane {z:.17e} NULL contacts",
                self.model(p, r, self.mass(r), modulus),
                k = k + 1
            );
        }
        out
    }

    /// `group cK type K` for every class.
    pub fn group_commands(&self) -> String {
        let mut out = String::new();
        for k in 1..=self.classes.count() {
            let _ = writeln!(out, "group c{k} type {k}");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Interaction;
    use approx::assert_relative_eq;

    #[test]
    fn break_ratio_is_the_force_minimum_over_the_critical_overlap() {
        // δ(u)/(a0²/R*) = u² − (2/3)√u at u = 2^{−2/3} (force minimum) and 6^{−2/3} (δ_c).
        let d = |u: f64| u * u - 2.0 / 3.0 * u.sqrt();
        let ratio = d(2f64.powf(-2.0 / 3.0)) / d(6f64.powf(-2.0 / 3.0));
        assert_relative_eq!(ratio, LAMMPS_BREAK_RATIO, max_relative = 1e-14);
        let m = Materials::table_3_1();
        let p = PairTable::new(&m).particle_particle(0, 0).clone();
        let r = 5.5e-6;
        let dc = JkrGeometry::new(&p, r).critical_overlap();
        assert_relative_eq!(
            lammps_break_separation(&p, r) / -dc,
            LAMMPS_BREAK_RATIO,
            max_relative = 1e-12
        );
    }

    #[test]
    fn wall_modulus_reproduces_the_pair_e_star() {
        let m = Materials::table_3_1();
        let p = *PairTable::new(&m).particle_wall(0);
        let nu = 0.3;
        let e = wall_modulus(p.e_star, nu);
        assert_relative_eq!(e / (2.0 * (1.0 - nu * nu)), p.e_star, max_relative = 1e-15);
        // G* follows: LAMMPS's wall G* = E/(4(2−ν)(1+ν)).
        assert_relative_eq!(
            e / (4.0 * (2.0 - nu) * (1.0 + nu)),
            p.g_star,
            max_relative = 1e-14
        );
    }

    #[test]
    fn viscoelastic_damping_equals_restitution_damping_at_a0() {
        let m = Materials::table_3_1();
        let p = PairMaterial::new(
            &m.particles[0],
            &m.particles[0],
            &Interaction::table_3_1_particle_particle(),
        );
        let (r, mass) = (5.5e-6, 1e-12);
        let a0 = JkrGeometry::new(&p, r).equilibrium_radius();
        let eta = viscoelastic_eta0(&p, r, mass) * a0 * mass;
        let gamma = crate::contact::restitution_damping(p.beta, 2.0 * p.e_star * a0, mass);
        assert_relative_eq!(eta, gamma, max_relative = 1e-14);
    }

    #[test]
    fn wet_laws_are_refused_with_what_lammps_lacks() {
        let err = supported(LawKind::WetHertzBridge).unwrap_err();
        assert!(err.to_string().contains("no liquid bridge"), "{err}");
        assert!(matches!(
            err,
            MappingError::UnsupportedLaw {
                law: "wet_hertz_bridge",
                ..
            }
        ));
    }

    #[test]
    fn classes_cover_every_particle() {
        let radii = [5e-6, 6e-6, 9e-6, 20e-6];
        let c = RadiusClasses::log_spaced(&radii, 4);
        assert_eq!(c.of_particle, vec![0, 0, 1, 3]);
        assert!(c.radius[0] > 5e-6 && c.radius[3] < 20e-6);
    }
}
