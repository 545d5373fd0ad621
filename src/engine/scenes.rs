//! Deterministic clusters with contacts, for benchmarks and the time-step studies.
//!
//! A *lattice cluster* is a ball of face-centred-cubic sites with nearest-neighbour distance
//! 2 r0, of which a seeded random share is left empty (35 % by default, which puts the
//! solid fraction at 0.74 × 0.65 = 0.48, the thesis's 52 % porosity). Each particle gets a
//! radius r0 (1 + j u), u uniform in [0, 1) and j the radius jitter (0.2 % by default):
//! every pair of occupied neighbouring sites then overlaps by 0 to 2 j r0 (≤ 48 nm at
//! r0 = 12 µm, about the JKR equilibrium overlap and the capillary-loaded Hertz overlap of
//! such pairs), so the cluster starts with contacts and close to rest. It is not a
//! formed agglomerate (its coordination is ≈ 0.65 × 12 ≈ 7.8 and it is monodisperse), it is
//! a reproducible scene with the contact count of one.

use crate::contact::LawKind;
use crate::engine::{SimConfig, Simulation, Wall};
use crate::material::Materials;
use crate::state::{Particles, Vec3};

/// Parameters of a lattice cluster (module doc); [`LatticeCluster::build`] places it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeCluster {
    /// Number of particles (occupied sites).
    pub particles: usize,
    /// Base radius r0 \[m\].
    pub radius: f64,
    /// Relative radius jitter j (radii in [r0, r0 (1 + j))).
    pub radius_jitter: f64,
    /// Share of lattice sites left empty.
    pub vacancy: f64,
    /// Density [kg/m³].
    pub density: f64,
    /// Seed of the vacancies and the radius jitter.
    pub seed: u64,
}

impl LatticeCluster {
    /// `particles` spheres of 12 µm, 0.2 % jitter, 35 % vacancies, 2500 kg/m³, seed 1.
    pub fn new(particles: usize) -> Self {
        LatticeCluster {
            particles,
            radius: 12e-6,
            radius_jitter: 2e-3,
            vacancy: 0.35,
            density: 2500.0,
            seed: 1,
        }
    }

    /// The cluster, centred at the origin, at rest, with no liquid; particles in lattice
    /// order (neighbours in space are close in index).
    pub fn build(&self) -> Particles {
        let mut rng = SplitMix64(self.seed);
        let wanted = ((self.particles as f64) / (1.0 - self.vacancy)).ceil() as usize;
        let wanted = wanted.max(self.particles);
        // FCC: cubic cell a = 2√2 r0 with 4 sites; enough cells for a ball of `wanted` sites.
        let a = 2.0 * std::f64::consts::SQRT_2 * self.radius;
        let half = ((wanted as f64 / 4.0).cbrt() * 0.8).ceil() as i64 + 2;
        let basis = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 0.0, 0.5],
            [0.0, 0.5, 0.5],
        ];
        let mut sites: Vec<(f64, Vec3)> = Vec::new();
        for z in -half..=half {
            for y in -half..=half {
                for x in -half..=half {
                    for b in &basis {
                        let p = Vec3::new(x as f64 + b[0], y as f64 + b[1], z as f64 + b[2]) * a;
                        sites.push((p.norm_squared(), p));
                    }
                }
            }
        }
        assert!(sites.len() >= wanted, "lattice too small");
        // The `wanted` sites nearest the centre (stable sort: ties keep lattice order).
        sites.sort_by(|p, q| p.0.total_cmp(&q.0));
        sites.truncate(wanted);
        // Seeded partial Fisher–Yates: which sites stay occupied.
        let mut order: Vec<usize> = (0..wanted).collect();
        for k in 0..self.particles {
            let pick = k + (rng.next_f64() * (wanted - k) as f64) as usize;
            order.swap(k, pick.min(wanted - 1));
        }
        let mut chosen = order[..self.particles].to_vec();
        // Lattice (z, y, x) order for memory locality.
        chosen.sort_by(|&p, &q| {
            let (u, v) = (sites[p].1, sites[q].1);
            (u.z, u.y, u.x)
                .partial_cmp(&(v.z, v.y, v.x))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let mut particles = Particles::default();
        for &s in &chosen {
            let r = self.radius * (1.0 + self.radius_jitter * rng.next_f64());
            particles.push(sites[s].1, r, self.density, 0);
        }
        particles
    }
}

/// Places `particles` (a cluster centred at the origin) just above a wall z = 0, the lowest
/// particle touching it, moving at `speed` toward the wall [m/s].
pub fn onto_wall(particles: &mut Particles, gap: f64, speed: f64) {
    let lowest = (0..particles.len())
        .map(|i| particles.position[i].z - particles.radius[i])
        .fold(f64::INFINITY, f64::min);
    for i in 0..particles.len() {
        particles.position[i].z += gap - lowest;
        particles.velocity[i] = Vec3::new(0.0, 0.0, -speed);
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, seedable generator.
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e3779b97f4a7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

// Two-body scenes (the contact-law kit, crate::verify; the time-step study; the LAMMPS
// two-body reference).

/// Particle density of the two-body scenes [kg/m³] (Table 3:1).
pub const DENSITY: f64 = 2500.0;

/// Two particles on the x axis, surface gap `gap`, approaching at relative speed `speed`
/// with the centre of mass at rest.
pub fn pair(
    law: LawKind,
    materials: Materials,
    radii: (f64, f64),
    gap: f64,
    speed: f64,
    dt: f64,
) -> Simulation {
    let mut p = Particles::default();
    p.push(Vec3::zeros(), radii.0, DENSITY, 0);
    p.push(
        Vec3::new(radii.0 + radii.1 + gap, 0.0, 0.0),
        radii.1,
        DENSITY,
        0,
    );
    let (m0, m1) = (p.mass[0], p.mass[1]);
    p.velocity[0] = Vec3::new(speed * m1 / (m0 + m1), 0.0, 0.0);
    p.velocity[1] = Vec3::new(-speed * m0 / (m0 + m1), 0.0, 0.0);
    let config = SimConfig {
        materials,
        wall: None,
        law,
        conventions: law.preset_conventions(),
        time_step: dt,
    };
    Simulation::new(config, p).expect("valid verification scene")
}

/// One particle above the wall z = 0, surface gap `gap`, moving towards it at `speed`.
pub fn on_wall(
    law: LawKind,
    materials: Materials,
    radius: f64,
    gap: f64,
    speed: f64,
    dt: f64,
) -> Simulation {
    let mut p = Particles::default();
    p.push(Vec3::new(0.0, 0.0, radius + gap), radius, DENSITY, 0);
    p.velocity[0] = Vec3::new(0.0, 0.0, -speed);
    let config = SimConfig {
        materials,
        wall: Some(Wall {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        }),
        law,
        conventions: law.preset_conventions(),
        time_step: dt,
    };
    Simulation::new(config, p).expect("valid verification scene")
}

/// Normal approach speed (positive approaching) and overlap of body 0 with body 1 or the wall.
pub fn normal_state(sim: &Simulation) -> (f64, f64) {
    let p = &sim.particles;
    match sim.wall() {
        Some(w) => (
            -p.velocity[0].dot(&w.normal),
            p.radius[0] - w.distance(&p.position[0]),
        ),
        None => {
            let d = p.position[1] - p.position[0];
            let n = d / d.norm();
            (
                (p.velocity[0] - p.velocity[1]).dot(&n),
                p.radius[0] + p.radius[1] - d.norm(),
            )
        }
    }
}

/// Runs a head-on collision until the bodies separate (or `max_steps`); returns the
/// rebound-to-impact speed ratio, the contact duration \[s\], and whether they separated.
pub fn collide(sim: &mut Simulation, max_steps: u64) -> (f64, f64, bool) {
    let (v0, _) = normal_state(sim);
    let mut touching_steps = 0u64;
    let mut touched = false;
    for _ in 0..max_steps {
        sim.step().expect("verification collision stays stable");
        let (vn, overlap) = normal_state(sim);
        let engaged = overlap > 0.0;
        if engaged {
            touched = true;
            touching_steps += 1;
        }
        let separated = touched && sim.contacts().next().is_none() && vn < 0.0;
        if separated {
            return (-vn / v0, touching_steps as f64 * sim.time_step(), true);
        }
    }
    let (vn, _) = normal_state(sim);
    (-vn / v0, touching_steps as f64 * sim.time_step(), false)
}

/// Sets the surface gap of body 0 and 1 (or the wall) to −overlap, bodies at rest.
pub fn place(sim: &mut Simulation, overlap: f64) {
    let p = &mut sim.particles;
    if let Some(w) = sim.config.wall {
        p.position[0] = w.point + w.normal * (p.radius[0] - overlap);
    } else {
        p.position[1] = p.position[0] + Vec3::x() * (p.radius[0] + p.radius[1] - overlap);
    }
    for v in p.velocity.iter_mut().chain(p.angular_velocity.iter_mut()) {
        *v = Vec3::zeros();
    }
}

/// Normal force on body 0 from body 1 / the wall, positive repulsive \[N\].
pub fn normal_force(sim: &Simulation) -> f64 {
    match sim.wall() {
        Some(w) => sim.particles.force[0].dot(&w.normal),
        None => -sim.particles.force[0].x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_cluster_has_contacts_no_deep_overlap_and_is_reproducible() {
        let spec = LatticeCluster::new(500);
        let p = spec.build();
        assert_eq!(p.len(), 500);
        assert_eq!(p, spec.build());
        let mut contacts = 0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
                // Overlap ≤ 2 j r0 by construction (plus round-off of the lattice sums).
                assert!(overlap <= 2.0 * spec.radius_jitter * spec.radius * (1.0 + 1e-9));
                if overlap >= 0.0 {
                    contacts += 1;
                }
            }
        }
        // Coordination ≈ 12 (1 − vacancy) inside, less at the surface of a small ball.
        let z = 2.0 * contacts as f64 / p.len() as f64;
        assert!(z > 5.0 && z < 7.8, "coordination {z}");
    }
}
