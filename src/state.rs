//! Particle state, stored as a struct of arrays (one `Vec` per quantity, indexed by
//! particle). All quantities SI: m, m/s, rad/s, N, N·m, kg, m³.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A 3-vector of f64 (nalgebra), SI units.
pub type Vec3 = Vector3<f64>;

/// The spheres of a scene. Every `Vec` has the same length; index `i` is particle `i`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Centre position \[m\].
    pub position: Vec<Vec3>,
    /// Translational velocity [m/s].
    pub velocity: Vec<Vec3>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vec<Vec3>,
    /// Force accumulated in the current step \[N\].
    pub force: Vec<Vec3>,
    /// Torque accumulated in the current step [N·m].
    pub torque: Vec<Vec3>,
    /// Radius \[m\].
    pub radius: Vec<f64>,
    /// Mass \[kg\].
    pub mass: Vec<f64>,
    /// Index into the scene's material table.
    pub material: Vec<u16>,
    /// Free surface liquid not held in any bridge \[m³\].
    pub liquid: Vec<f64>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Appends a particle at rest with zero free liquid; mass from `density` [kg/m³].
    pub fn push(&mut self, position: Vec3, radius: f64, density: f64, material: u16) {
        self.position.push(position);
        self.velocity.push(Vec3::zeros());
        self.angular_velocity.push(Vec3::zeros());
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.radius.push(radius);
        self.mass
            .push(density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3));
        self.material.push(material);
        self.liquid.push(0.0);
    }

    /// Moment of inertia of solid sphere `i`, (2/5) m r² [kg·m²].
    pub fn inertia(&self, i: usize) -> f64 {
        sphere_inertia(self.mass[i], self.radius[i])
    }

    /// Total mass \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}

/// Moment of inertia of a solid sphere of mass `m` and radius `r`, (2/5) m r² [kg·m²].
#[inline]
pub fn sphere_inertia(m: f64, r: f64) -> f64 {
    0.4 * m * r * r
}
