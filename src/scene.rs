//! Scene files (TOML). Every key is optional except `time_step` and `law`; missing material
//! keys take Table 3:1 values. Unknown keys are refused (`deny_unknown_fields`), and every
//! value is checked with an error naming the field, the value and the valid range.
//!
//! ```toml
//! time_step = 1e-10            # s
//! law = "wet_hertz_bridge"     # hertz_frictionless | hertz | dry_jkr | jkr_frictionless
//!                              # | wet_hertz_bridge | wet_hertz_bridge_static
//! liquid_content = 0.001       # surface liquid as a fraction of particle volume
//! [wall]
//! point = [0.0, 0.0, 0.0]      # m
//! normal = [0.0, 0.0, 1.0]     # towards the particles
//! [[particle_materials]]
//! young_modulus = 0.3e9        # Pa; also poisson_ratio, density, surface_energy, contact_angle_deg
//! [wall_material]              # same keys
//! [particle_particle]          # restitution, friction, rolling_friction
//! [particle_wall]
//! [liquid]                     # surface_tension, viscosity, bridge_share, min_separation_ratio
//! [[particles]]
//! position = [0.0, 0.0, 20e-6] # m
//! velocity = [0.0, 0.0, -1.0]  # m/s (optional)
//! radius = 11e-6               # m
//! ```

use crate::contact::LawKind;
use crate::engine::{SimConfig, Simulation, Wall};
use crate::error::{InputError, check};
use crate::material::{Interaction, Liquid, Material, Materials};
use crate::state::{Particles, Vec3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a scene was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// Not valid TOML, a wrong type, a missing key or an unknown key.
    #[error("scene file: {0}")]
    Parse(String),
    #[error(transparent)]
    Input(#[from] InputError),
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub young_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub density: Option<f64>,
    pub surface_energy: Option<f64>,
    pub contact_angle_deg: Option<f64>,
}

impl MaterialSpec {
    fn over(&self, d: Material) -> Material {
        Material {
            young_modulus: self.young_modulus.unwrap_or(d.young_modulus),
            poisson_ratio: self.poisson_ratio.unwrap_or(d.poisson_ratio),
            density: self.density.unwrap_or(d.density),
            surface_energy: self.surface_energy.unwrap_or(d.surface_energy),
            contact_angle: self
                .contact_angle_deg
                .map(f64::to_radians)
                .unwrap_or(d.contact_angle),
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
    pub rolling_friction: Option<f64>,
}

impl InteractionSpec {
    fn over(&self, d: Interaction) -> Interaction {
        Interaction {
            restitution: self.restitution.unwrap_or(d.restitution),
            friction: self.friction.unwrap_or(d.friction),
            rolling_friction: self.rolling_friction.unwrap_or(d.rolling_friction),
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiquidSpec {
    pub surface_tension: Option<f64>,
    pub viscosity: Option<f64>,
    pub bridge_share: Option<f64>,
    pub min_separation_ratio: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub point: [f64; 3],
    pub normal: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    pub position: [f64; 3],
    #[serde(default)]
    pub velocity: [f64; 3],
    #[serde(default)]
    pub angular_velocity: [f64; 3],
    pub radius: f64,
    #[serde(default)]
    pub material: u16,
}

/// A scene file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Fixed time step [s].
    pub time_step: f64,
    pub law: LawKind,
    /// Initial surface liquid α_s, a fraction of each particle's volume.
    #[serde(default)]
    pub liquid_content: f64,
    #[serde(default)]
    pub wall: Option<WallSpec>,
    #[serde(default)]
    pub particle_materials: Vec<MaterialSpec>,
    #[serde(default)]
    pub wall_material: MaterialSpec,
    #[serde(default)]
    pub particle_particle: InteractionSpec,
    #[serde(default)]
    pub particle_wall: InteractionSpec,
    #[serde(default)]
    pub liquid: LiquidSpec,
    #[serde(default)]
    pub particles: Vec<ParticleSpec>,
}

impl Scene {
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        toml::from_str(text).map_err(|e| SceneError::Parse(e.message().to_string()))
    }

    /// The materials, Table 3:1 where the file is silent (one particle material if none given).
    pub fn materials(&self) -> Materials {
        let d = Materials::table_3_1();
        let particles = if self.particle_materials.is_empty() {
            d.particles.clone()
        } else {
            self.particle_materials
                .iter()
                .map(|m| m.over(Material::table_3_1_particle()))
                .collect()
        };
        let dl = d.liquid;
        let l = &self.liquid;
        Materials {
            particles,
            wall: self.wall_material.over(d.wall),
            particle_particle: self.particle_particle.over(d.particle_particle),
            particle_wall: self.particle_wall.over(d.particle_wall),
            liquid: Liquid {
                surface_tension: l.surface_tension.unwrap_or(dl.surface_tension),
                viscosity: l.viscosity.unwrap_or(dl.viscosity),
                bridge_share: l.bridge_share.unwrap_or(dl.bridge_share),
                min_separation_ratio: l.min_separation_ratio.unwrap_or(dl.min_separation_ratio),
            },
        }
    }

    /// Checks every value and builds the simulation.
    pub fn into_simulation(&self) -> Result<Simulation, SceneError> {
        let materials = self.materials();
        materials.validate()?;
        check("liquid_content", self.liquid_content, "[0, inf)", |v| {
            v >= 0.0
        })?;
        let wall = match &self.wall {
            Some(w) => Some(Wall::new(Vec3::from(w.point), Vec3::from(w.normal))?),
            None => None,
        };
        let mut particles = Particles::default();
        for (k, p) in self.particles.iter().enumerate() {
            check(
                &format!("particles[{k}].radius"),
                p.radius,
                "(0, inf) m",
                |v| v > 0.0,
            )?;
            let m = p.material as usize;
            if m >= materials.particles.len() {
                return Err(InputError::out_of_range(
                    format!("particles[{k}].material"),
                    m as f64,
                    format!("[0, {}]", materials.particles.len() - 1),
                )
                .into());
            }
            particles.push(
                Vec3::from(p.position),
                p.radius,
                materials.particles[m].density,
                p.material,
            );
            particles.velocity[k] = Vec3::from(p.velocity);
            particles.angular_velocity[k] = Vec3::from(p.angular_velocity);
        }
        let config = SimConfig {
            materials,
            wall,
            law: self.law,
            conventions: self.law.preset_conventions(),
            time_step: self.time_step,
        };
        let mut sim = Simulation::new(config, particles)?;
        sim.set_liquid_content(self.liquid_content)?;
        Ok(sim)
    }
}

/// Reads, parses and builds a scene file.
pub fn load(path: &std::path::Path) -> Result<Simulation, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::Parse(format!("cannot read {}: {e}", path.display())))?;
    Scene::from_toml(&text)?.into_simulation()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_scene_uses_table_3_1() {
        let s = Scene::from_toml(
            "time_step = 1e-10\nlaw = \"dry_jkr\"\n[[particles]]\nposition = [0,0,0]\nradius = 11e-6\n",
        )
        .unwrap();
        assert_eq!(s.materials(), Materials::table_3_1());
        let sim = s.into_simulation().unwrap();
        assert_eq!(sim.particles.len(), 1);
    }

    #[test]
    fn unknown_keys_are_refused() {
        let err =
            Scene::from_toml("time_step = 1e-10\nlaw = \"hertz\"\ntimestep = 1\n").unwrap_err();
        assert!(
            err.to_string().contains("unknown field `timestep`"),
            "{err}"
        );
    }
}
