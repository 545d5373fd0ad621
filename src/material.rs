//! Materials (thesis Table 3:1) and the effective quantities of a contact pair
//! (eqs 10, 11 with its typo corrected, eq 58; docs/model.md §1). SI units throughout; the contact
//! angle is stored in radians (scene files give it in degrees, see [`crate::scene`]).
//!
//! Material parameters are kept apart from per-contact history ([`crate::contact::ContactHistory`]),
//! as MercuryDPM keeps Species apart from Interaction.

use crate::error::{InputError, check};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Elastic and surface properties of one solid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Young's modulus E \[Pa\].
    pub young_modulus: f64,
    /// Poisson's ratio ν [-].
    pub poisson_ratio: f64,
    /// Density [kg/m³] (unused for the wall).
    pub density: f64,
    /// Interface (surface) energy W used by JKR [J/m²].
    pub surface_energy: f64,
    /// Contact angle θ of the liquid on this solid \[rad\].
    pub contact_angle: f64,
}

impl Material {
    /// Table 3:1 particle: E = 0.3 GPa, ν = 0.3, 2500 kg/m³, W = 0.09995 J/m², θ = 5°.
    pub fn table_3_1_particle() -> Self {
        Material {
            young_modulus: 0.3e9,
            poisson_ratio: 0.3,
            density: 2500.0,
            surface_energy: 0.09995,
            contact_angle: 5f64.to_radians(),
        }
    }

    /// Table 3:1 wall (glass): E = 70 GPa, ν = 0.3, W = 0.0803 J/m², θ = 5°.
    pub fn table_3_1_wall() -> Self {
        Material {
            young_modulus: 70e9,
            poisson_ratio: 0.3,
            density: 2500.0,
            surface_energy: 0.0803,
            contact_angle: 5f64.to_radians(),
        }
    }

    /// Checks every field; `prefix` names the material in the error (e.g. `particle_material`).
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        check(
            &format!("{prefix}.young_modulus"),
            self.young_modulus,
            "(0, inf) Pa",
            |v| v > 0.0,
        )?;
        check(
            &format!("{prefix}.poisson_ratio"),
            self.poisson_ratio,
            "(-1, 0.5)",
            |v| v > -1.0 && v < 0.5,
        )?;
        check(
            &format!("{prefix}.density"),
            self.density,
            "(0, inf) kg/m^3",
            |v| v > 0.0,
        )?;
        check(
            &format!("{prefix}.work_of_adhesion"),
            self.surface_energy,
            "[0, inf) J/m^2",
            |v| v >= 0.0,
        )?;
        let deg = self.contact_angle.to_degrees();
        check(
            &format!("{prefix}.contact_angle_deg"),
            deg,
            "[0, 90) deg",
            |v| (0.0..90.0).contains(&v),
        )?;
        Ok(())
    }
}

/// Parameters of one kind of interaction (particle–particle or particle–wall).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interaction {
    /// Coefficient of restitution e, 0 < e ≤ 1 [-].
    pub restitution: f64,
    /// Sliding friction coefficient μ ≥ 0 [-].
    pub friction: f64,
    /// Rolling friction coefficient μ_r ≥ 0 [-].
    pub rolling_friction: f64,
}

impl Interaction {
    /// Table 3:1 particle–particle: e = 0.25, μ = 0.17, μ_r = 0.02 (the table gives μ_r for the
    /// wall only; capdem uses it for particle–particle too, docs/model.md §8).
    pub fn table_3_1_particle_particle() -> Self {
        Interaction {
            restitution: 0.25,
            friction: 0.17,
            rolling_friction: 0.02,
        }
    }

    /// Table 3:1 particle–wall: e = 0.3, μ = 0.35, μ_r = 0.02.
    pub fn table_3_1_particle_wall() -> Self {
        Interaction {
            restitution: 0.3,
            friction: 0.35,
            rolling_friction: 0.02,
        }
    }

    /// Checks every field; `prefix` names the interaction in the error (e.g. `particle_wall`).
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        check(
            &format!("{prefix}.restitution"),
            self.restitution,
            "(0, 1]",
            |v| v > 0.0 && v <= 1.0,
        )?;
        check(
            &format!("{prefix}.friction"),
            self.friction,
            "[0, inf)",
            |v| v >= 0.0,
        )?;
        check(
            &format!("{prefix}.rolling_friction"),
            self.rolling_friction,
            "[0, inf)",
            |v| v >= 0.0,
        )?;
        Ok(())
    }

    /// β = ln e / √(ln²e + π²) (eq 6), ≤ 0; 0 for e = 1.
    pub fn beta(&self) -> f64 {
        let ln_e = self.restitution.ln();
        ln_e / (ln_e * ln_e + PI * PI).sqrt()
    }
}

/// The interstitial liquid of wet scenes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Liquid {
    /// Surface tension γ [N/m] (Table 3:1: 0.073).
    pub surface_tension: f64,
    /// Dynamic viscosity μ [Pa·s] (Table 3:1 prints 100 mPa·s; kept as default).
    pub viscosity: f64,
    /// Fraction of a particle's initial surface liquid given to each bridge (thesis: 16 %).
    pub bridge_share: f64,
    /// Minimum lubrication gap over R*: H_min = ratio · R* (thesis 3.3.2.2: 10⁻³).
    pub min_separation_ratio: f64,
}

impl Liquid {
    /// Table 3:1's liquid: γ = 0.073 N/m, μ = 0.1 Pa·s as printed; 16 % per bridge and
    /// H_min = 10⁻³ R* (thesis 3.3.2.1, 3.3.2.2).
    pub fn table_3_1() -> Self {
        Liquid {
            surface_tension: 0.073,
            viscosity: 0.1,
            bridge_share: 0.16,
            min_separation_ratio: 1e-3,
        }
    }

    /// Checks every field; `prefix` names the liquid in the error.
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        check(
            &format!("{prefix}.surface_tension"),
            self.surface_tension,
            "[0, inf) N/m",
            |v| v >= 0.0,
        )?;
        check(
            &format!("{prefix}.viscosity"),
            self.viscosity,
            "[0, inf) Pa s",
            |v| v >= 0.0,
        )?;
        check(
            &format!("{prefix}.bridge_share"),
            self.bridge_share,
            "(0, 1]",
            |v| v > 0.0 && v <= 1.0,
        )?;
        check(
            &format!("{prefix}.min_separation_ratio"),
            self.min_separation_ratio,
            "(0, 1)",
            |v| v > 0.0 && v < 1.0,
        )?;
        Ok(())
    }
}

/// Every material parameter of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Materials {
    /// Particle materials, indexed by `Particles::material`.
    pub particles: Vec<Material>,
    /// The wall's solid.
    pub wall: Material,
    /// Restitution and friction of particle–particle contacts.
    pub particle_particle: Interaction,
    /// Restitution and friction of particle–wall contacts.
    pub particle_wall: Interaction,
    /// The liquid of wet scenes.
    pub liquid: Liquid,
}

impl Default for Materials {
    fn default() -> Self {
        Self::table_3_1()
    }
}

impl Materials {
    /// Thesis Table 3:1, one particle material.
    pub fn table_3_1() -> Self {
        Materials {
            particles: vec![Material::table_3_1_particle()],
            wall: Material::table_3_1_wall(),
            particle_particle: Interaction::table_3_1_particle_particle(),
            particle_wall: Interaction::table_3_1_particle_wall(),
            liquid: Liquid::table_3_1(),
        }
    }

    /// Checks every material, interaction and the liquid (1 to 65535 particle materials).
    pub fn validate(&self) -> Result<(), InputError> {
        if self.particles.is_empty() || self.particles.len() > u16::MAX as usize {
            return Err(InputError::out_of_range(
                "particle_materials.len",
                self.particles.len() as f64,
                "[1, 65535]",
            ));
        }
        for (k, m) in self.particles.iter().enumerate() {
            m.validate(&format!("particle_materials[{k}]"))?;
        }
        self.wall.validate("wall_material")?;
        self.particle_particle.validate("particle_particle")?;
        self.particle_wall.validate("particle_wall")?;
        self.liquid.validate("liquid")?;
        Ok(())
    }
}

/// Material part of a pair's effective quantities (radius- and mass-free), precomputed per
/// material pair so the pair loop does no divisions of moduli.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairMaterial {
    /// E*, eq 10: 1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j \[Pa\].
    pub e_star: f64,
    /// G*, eq 11 corrected (docs/model.md §1): 1/G* = 2(2−ν_i)(1+ν_i)/E_i + 2(2−ν_j)(1+ν_j)/E_j \[Pa\].
    pub g_star: f64,
    /// Interface energy of the pair, eq 58: W = √(W_i W_j) [J/m²].
    pub surface_energy: f64,
    /// Effective contact angle (θ_i + θ_j)/2 \[rad\].
    pub contact_angle: f64,
    /// cos of `contact_angle`, once per material pair (the bridge force's cos θ) [-].
    /// Derived by [`PairMaterial::new`], so not public: an edited copy cannot go stale.
    #[serde(skip_serializing)]
    pub(crate) cos_contact_angle: f64,
    /// Restitution coefficient e [-].
    pub restitution: f64,
    /// β = ln e/√(ln²e + π²) ≤ 0 (eq 6) [-].
    pub beta: f64,
    /// Sliding friction coefficient μ [-].
    pub friction: f64,
    /// Rolling friction coefficient μ_r [-].
    pub rolling_friction: f64,
    /// JKR's c = √(2πW/E*) in δ(a) = a²/R* − c√a [m^{1/2}], once per material pair
    /// (derived by [`PairMaterial::new`], as `cos_contact_angle`).
    #[serde(skip_serializing)]
    pub(crate) jkr_adhesion: f64,
}

impl PairMaterial {
    /// The pair of solids `a` and `b` with `interaction`'s coefficients.
    pub fn new(a: &Material, b: &Material, interaction: &Interaction) -> Self {
        let (e_a, nu_a, e_b, nu_b) = (
            a.young_modulus,
            a.poisson_ratio,
            b.young_modulus,
            b.poisson_ratio,
        );
        let e_star = crate::formulas::effective_modulus(e_a, nu_a, e_b, nu_b);
        let g_star = crate::formulas::effective_shear_modulus(e_a, nu_a, e_b, nu_b);
        let surface_energy = (a.surface_energy * b.surface_energy).sqrt();
        let contact_angle = 0.5 * (a.contact_angle + b.contact_angle);
        PairMaterial {
            e_star,
            g_star,
            surface_energy,
            contact_angle,
            cos_contact_angle: contact_angle.cos(),
            restitution: interaction.restitution,
            beta: interaction.beta(),
            friction: interaction.friction,
            rolling_friction: interaction.rolling_friction,
            jkr_adhesion: (2.0 * PI * surface_energy / e_star).sqrt(),
        }
    }
}

/// Precomputed [`PairMaterial`] for every particle–particle and particle–wall material pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairTable {
    count: usize,
    particle_particle: Vec<PairMaterial>,
    particle_wall: Vec<PairMaterial>,
}

impl PairTable {
    /// Every pair of `m`'s particle materials, and each with the wall.
    pub fn new(m: &Materials) -> Self {
        let count = m.particles.len();
        let mut particle_particle = Vec::with_capacity(count * count);
        for a in &m.particles {
            for b in &m.particles {
                particle_particle.push(PairMaterial::new(a, b, &m.particle_particle));
            }
        }
        let particle_wall = m
            .particles
            .iter()
            .map(|a| PairMaterial::new(a, &m.wall, &m.particle_wall))
            .collect();
        PairTable {
            count,
            particle_particle,
            particle_wall,
        }
    }

    /// The pair of particle materials `a` and `b`.
    pub fn particle_particle(&self, a: u16, b: u16) -> &PairMaterial {
        &self.particle_particle[a as usize * self.count + b as usize]
    }

    /// Particle material `a` against the wall.
    pub fn particle_wall(&self, a: u16) -> &PairMaterial {
        &self.particle_wall[a as usize]
    }
}

/// Reduced radius R*: 1/R* = 1/R_i + 1/R_j; wall (`None`): R_i \[m\].
pub fn reduced_radius(r_i: f64, r_j: Option<f64>) -> f64 {
    match r_j {
        Some(r_j) => r_i * r_j / (r_i + r_j),
        None => r_i,
    }
}

/// Reduced mass m* = m_i m_j/(m_i + m_j); wall (`None`): m_i \[kg\].
pub fn reduced_mass(m_i: f64, m_j: Option<f64>) -> f64 {
    match m_j {
        Some(m_j) => m_i * m_j / (m_i + m_j),
        None => m_i,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn effective_moduli_of_equal_materials() {
        let p = Material::table_3_1_particle();
        let pm = PairMaterial::new(&p, &p, &Interaction::table_3_1_particle_particle());
        assert_relative_eq!(
            pm.e_star,
            0.3e9 / (2.0 * (1.0 - 0.09)),
            max_relative = 1e-14
        );
        // Mindlin: G* = G/(2(2−ν)) with G = E/(2(1+ν)).
        let g = 0.3e9 / (2.0 * 1.3);
        assert_relative_eq!(pm.g_star, g / (2.0 * 1.7), max_relative = 1e-14);
    }

    #[test]
    fn wall_pair_uses_geometric_mean_energy() {
        let m = Materials::table_3_1();
        let t = PairTable::new(&m);
        assert_relative_eq!(
            t.particle_wall(0).surface_energy,
            (0.09995f64 * 0.0803).sqrt(),
            max_relative = 1e-14
        );
    }

    #[test]
    fn beta_limits() {
        let mut i = Interaction::table_3_1_particle_particle();
        i.restitution = 1.0;
        assert_eq!(i.beta(), 0.0);
        i.restitution = 0.25;
        assert!(i.beta() < 0.0);
    }

    #[test]
    fn table_is_valid_and_bad_values_are_named() {
        Materials::table_3_1().validate().unwrap();
        let mut m = Materials::table_3_1();
        m.particles[0].poisson_ratio = 0.5;
        let err = m.validate().unwrap_err().to_string();
        assert_eq!(
            err,
            "invalid particle_materials[0].poisson_ratio: 0.5 is outside the valid range (-1, 0.5)"
        );
    }
}
