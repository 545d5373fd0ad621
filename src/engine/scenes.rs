#![allow(missing_docs)]
#![allow(rustdoc::broken_intra_doc_links)]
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

use crate::state::{Particles, Vec3};

/// Parameters of [`lattice_cluster`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeCluster {
    pub particles: usize,
    /// Base radius r0 [m].
    pub radius: f64,
    /// Relative radius jitter j (radii in [r0, r0 (1 + j))).
    pub radius_jitter: f64,
    /// Share of lattice sites left empty.
    pub vacancy: f64,
    /// Density [kg/m³].
    pub density: f64,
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
