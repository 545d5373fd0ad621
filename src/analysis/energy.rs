//! Wall adhesion (eqs 66, 59) and bond energies for the Δ number (eqs 67–69).
//!
//! The material parameters are passed in explicitly through [`BondModel`], so the analysis
//! needs nothing from the engine. All particles share one material (as in the thesis).

use crate::error::{InputError, check};
use crate::material::{Materials, PairTable};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Dry (JKR contacts) or wet (Hertz contacts + pendular bridges) agglomerate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BondKind {
    /// JKR contacts are the bonds (eqs 66, 68).
    Dry,
    /// Liquid bridges are the bonds (eqs 59, 69).
    Wet,
}

impl std::fmt::Display for BondKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            BondKind::Dry => "dry",
            BondKind::Wet => "wet",
        })
    }
}

impl std::str::FromStr for BondKind {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, InputError> {
        match s {
            "dry" => Ok(BondKind::Dry),
            "wet" => Ok(BondKind::Wet),
            other => Err(InputError::Malformed {
                field: "model".into(),
                message: format!("'{other}' is neither 'dry' nor 'wet'"),
            }),
        }
    }
}

/// The material parameters the adhesion and bond-energy laws need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BondModel {
    /// JKR: wall pull-off (3/2)πR*W_pw (eq 66, R* = R_i at a wall); bond energy 0.6πa0²W_pp (eq 68).
    Dry {
        /// Particle–particle interface energy W_pp [J/m²].
        interface_energy_pp: f64,
        /// Particle–wall interface energy W_pw = √(W_p W_w) (eq 58) [J/m²].
        interface_energy_pw: f64,
        /// Particle–particle effective modulus E* (eq 10) \[Pa\].
        effective_modulus_pp: f64,
    },
    /// Pendular bridges: wall force 4πR_iγ cos θ (eq 59); bond energy 2πRγ cos θ δ_eq (eq 69).
    Wet {
        /// Liquid surface tension γ [N/m].
        surface_tension: f64,
        /// Effective particle–particle contact angle θ \[rad\].
        contact_angle_pp: f64,
        /// Effective particle–wall contact angle (θ_p + θ_w)/2 \[rad\].
        contact_angle_pw: f64,
        /// Particle–particle effective modulus E* (eq 10) \[Pa\], for the Hertz overlap δ_eq.
        effective_modulus_pp: f64,
    },
}

/// Effective modulus of a pair, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ (eq 10) \[Pa\].
pub fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    crate::formulas::effective_modulus(e1, nu1, e2, nu2)
}

impl BondModel {
    /// The bond model of a `kind` agglomerate of `materials` (its first particle material):
    /// E* of eq 10, W_pp and W_pw of eq 58, the effective contact angles (θ_i + θ_j)/2, γ.
    pub fn from_materials(kind: BondKind, materials: &Materials) -> Self {
        let table = PairTable::new(materials);
        let (pp, pw) = (table.particle_particle(0, 0), table.particle_wall(0));
        match kind {
            BondKind::Dry => BondModel::Dry {
                interface_energy_pp: pp.surface_energy,
                interface_energy_pw: pw.surface_energy,
                effective_modulus_pp: pp.e_star,
            },
            BondKind::Wet => BondModel::Wet {
                surface_tension: materials.liquid.surface_tension,
                contact_angle_pp: pp.contact_angle,
                contact_angle_pw: pw.contact_angle,
                effective_modulus_pp: pp.e_star,
            },
        }
    }

    /// The thesis's dry agglomerate (Table 3:1; W_pw by eq 58).
    pub fn thesis_dry() -> Self {
        Self::from_materials(BondKind::Dry, &Materials::table_3_1())
    }

    /// The thesis's wet agglomerates (Table 3:1: γ = 0.073 N/m, θ = 5° on particle and wall).
    pub fn thesis_wet() -> Self {
        Self::from_materials(BondKind::Wet, &Materials::table_3_1())
    }

    /// The thesis model of that kind.
    pub fn thesis(kind: BondKind) -> Self {
        match kind {
            BondKind::Dry => Self::thesis_dry(),
            BondKind::Wet => Self::thesis_wet(),
        }
    }

    /// Dry or wet.
    pub fn kind(&self) -> BondKind {
        match self {
            BondModel::Dry { .. } => BondKind::Dry,
            BondModel::Wet { .. } => BondKind::Wet,
        }
    }

    /// Refuses non-physical parameters, naming the field, the value and the range.
    pub fn validate(&self) -> Result<(), InputError> {
        let positive = |x: f64| x > 0.0;
        let angle = |x: f64| (0.0..PI / 2.0).contains(&x);
        match *self {
            BondModel::Dry {
                interface_energy_pp,
                interface_energy_pw,
                effective_modulus_pp,
            } => {
                check(
                    "interface_energy_pp",
                    interface_energy_pp,
                    "> 0 J/m²",
                    positive,
                )?;
                check(
                    "interface_energy_pw",
                    interface_energy_pw,
                    "> 0 J/m²",
                    positive,
                )?;
                check(
                    "effective_modulus_pp",
                    effective_modulus_pp,
                    "> 0 Pa",
                    positive,
                )?;
            }
            BondModel::Wet {
                surface_tension,
                contact_angle_pp,
                contact_angle_pw,
                effective_modulus_pp,
            } => {
                check("surface_tension", surface_tension, "> 0 N/m", positive)?;
                check("contact_angle_pp", contact_angle_pp, "[0, π/2) rad", angle)?;
                check("contact_angle_pw", contact_angle_pw, "[0, π/2) rad", angle)?;
                check(
                    "effective_modulus_pp",
                    effective_modulus_pp,
                    "> 0 Pa",
                    positive,
                )?;
            }
        }
        Ok(())
    }

    /// Force needed to pull a particle of radius `r` \[m\] off the wall \[N\], positive:
    /// dry (3/2)πR*W_pw with R* = r (eq 66, the JKR pull-off force eq 14 at a wall);
    /// wet 4πrγ cos θ_pw (eq 59, the in-contact capillary force at a wall).
    pub fn wall_pull_off_force(&self, r: f64) -> f64 {
        match *self {
            BondModel::Dry {
                interface_energy_pw,
                ..
            } => crate::formulas::jkr_pull_off_force(interface_energy_pw, r),
            BondModel::Wet {
                surface_tension,
                contact_angle_pw,
                ..
            } => 4.0 * PI * r * surface_tension * contact_angle_pw.cos(),
        }
    }

    /// Energy of one particle–particle bond of radii `r1`, `r2` \[J\], positive (eqs 68, 69).
    pub fn bond_energy(&self, r1: f64, r2: f64) -> f64 {
        let r_star = r1 * r2 / (r1 + r2);
        match *self {
            BondModel::Dry {
                interface_energy_pp,
                effective_modulus_pp,
                ..
            } => jkr_bond_energy(r_star, interface_energy_pp, effective_modulus_pp),
            BondModel::Wet {
                surface_tension,
                contact_angle_pp,
                effective_modulus_pp,
                ..
            } => {
                // Capillary radius: harmonic mean, eq 45 (not R*).
                let capillary_radius = 2.0 * r1 * r2 / (r1 + r2);
                wet_bond_energy(
                    capillary_radius,
                    surface_tension,
                    contact_angle_pp,
                    r_star,
                    effective_modulus_pp,
                )
            }
        }
    }
}

/// JKR equilibrium contact radius a0 = (9πWR*²/(2E*))^{1/3} (eq 15, cube root restored) \[m\].
pub fn jkr_equilibrium_radius(r_star: f64, w: f64, e_star: f64) -> f64 {
    crate::formulas::jkr_equilibrium_radius(w, r_star, e_star)
}

/// Dry bond energy |E_bond| = 0.6πa0²W (eq 68, Israelachvili 2011) \[J\]; the thesis prints it
/// with a minus sign (a bound state); Δ uses its magnitude.
pub fn jkr_bond_energy(r_star: f64, w: f64, e_star: f64) -> f64 {
    let a0 = jkr_equilibrium_radius(r_star, w, e_star);
    0.6 * PI * a0 * a0 * w
}

/// Hertz overlap at which the elastic repulsion (4/3)E*√R* δ^{3/2} (eq 4) balances a constant
/// attraction `force` \[N\]: δ_eq = (3F/(4E*√R*))^{2/3} \[m\].
pub fn hertz_equilibrium_overlap(force: f64, r_star: f64, e_star: f64) -> f64 {
    (3.0 * force / (4.0 * e_star * r_star.sqrt())).powf(2.0 / 3.0)
}

/// Wet bond energy E_bond = ∫₀^δ_eq 2πRγ cos θ dδ = 2πRγ cos θ δ_eq (eq 69) \[J\]: the overlap-
/// independent contact force (eq 60) times the equilibrium overlap. The thesis does not say how
/// δ_eq was found; here it is the Hertz overlap under that same capillary force
/// ([`hertz_equilibrium_overlap`]), the rest state of a wet pair with no other load.
pub fn wet_bond_energy(
    capillary_radius: f64,
    surface_tension: f64,
    contact_angle: f64,
    r_star: f64,
    e_star: f64,
) -> f64 {
    let force = 2.0 * PI * capillary_radius * surface_tension * contact_angle.cos();
    force * hertz_equilibrium_overlap(force, r_star, e_star)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_overlap_balances_the_force() {
        let (f, r, e) = (6.85e-6, 7.5e-6, 1.648e8);
        let d = hertz_equilibrium_overlap(f, r, e);
        // Round trip through eq 4: agreement to f64 rounding of a few operations.
        let back = 4.0 / 3.0 * e * (r * d).sqrt() * d;
        assert!((back - f).abs() < 1e-12 * f);
    }

    /// The thesis model is Table 3:1 by hand: W_pp, W_pw = √(W_p W_w) (eq 58), E* of two
    /// equal solids E/(2(1 − ν²)) (eq 10), θ = 5° on both.
    #[test]
    fn thesis_models_are_table_3_1() {
        let BondModel::Dry {
            interface_energy_pp,
            interface_energy_pw,
            effective_modulus_pp,
        } = BondModel::thesis_dry()
        else {
            panic!("dry")
        };
        assert_eq!(interface_energy_pp, 0.09995);
        assert!((interface_energy_pw / (0.09995f64 * 0.0803).sqrt() - 1.0).abs() < 1e-15);
        assert!((effective_modulus_pp / (0.3e9 / (2.0 * 0.91)) - 1.0).abs() < 1e-15);
        let BondModel::Wet {
            surface_tension,
            contact_angle_pp,
            contact_angle_pw,
            ..
        } = BondModel::thesis_wet()
        else {
            panic!("wet")
        };
        assert_eq!(surface_tension, 0.073);
        assert!((contact_angle_pp - 5f64.to_radians()).abs() < 1e-15);
        assert!((contact_angle_pw - 5f64.to_radians()).abs() < 1e-15);
    }

    /// The bond energies follow the materials: eq 68 scales as W^{5/3} (a0² W with
    /// a0 ∝ W^{1/3}), eq 69 as γ.
    #[test]
    fn bond_energies_follow_the_materials() {
        let mut m = Materials::table_3_1();
        let (r1, r2) = (15e-6, 20e-6);
        let dry = BondModel::from_materials(BondKind::Dry, &m).bond_energy(r1, r2);
        let wet = BondModel::from_materials(BondKind::Wet, &m).bond_energy(r1, r2);
        m.particles[0].surface_energy *= 0.5;
        m.liquid.surface_tension *= 0.5;
        let dry_half = BondModel::from_materials(BondKind::Dry, &m).bond_energy(r1, r2);
        let wet_half = BondModel::from_materials(BondKind::Wet, &m).bond_energy(r1, r2);
        assert!((dry / dry_half / 2f64.powf(5.0 / 3.0) - 1.0).abs() < 1e-12);
        // Eq 69's δ_eq is the Hertz overlap under the capillary force, itself ∝ γ:
        // E_bond ∝ γ · γ^{2/3}.
        assert!(
            (wet / wet_half / 2f64.powf(5.0 / 3.0) - 1.0).abs() < 1e-12,
            "{}",
            wet / wet_half
        );
    }

    #[test]
    fn model_names_parse_and_bad_ones_are_refused() {
        assert_eq!("dry".parse::<BondKind>().unwrap(), BondKind::Dry);
        assert_eq!("wet".parse::<BondKind>().unwrap(), BondKind::Wet);
        let err = "damp".parse::<BondKind>().unwrap_err().to_string();
        assert!(err.contains("model") && err.contains("damp"), "{err}");
        let bad = BondModel::Wet {
            surface_tension: -1.0,
            contact_angle_pp: 0.1,
            contact_angle_pw: 0.1,
            effective_modulus_pp: 1e8,
        };
        let err = bad.validate().unwrap_err().to_string();
        assert!(
            err.contains("surface_tension") && err.contains("-1"),
            "{err}"
        );
    }
}
