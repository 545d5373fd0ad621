//! The physics guards of an impact run (issue 18, item 1): the tracked total energy must not
//! grow, no particle may outrun what the time step resolves, and a user step above the
//! engine's stable estimate is refused unless forced.
//!
//! Tracked energy: kinetic (translation and rotation) plus the normal potential of every
//! engaged contact, Hertz (8/15) E*√R* δ^{5/2} (the integral of eq 4) or, for the JKR laws,
//! the work along the JKR curve from first touch (eqs 11–13, below). Not tracked: the
//! tangential and rolling springs and the capillary potential of the bridges, whose laws
//! (Rabinovich eq 43) have no closed-form integral. All three store only what the motion gave
//! them, so leaving them out can hide energy (the tracked sum falls) but never makes it rise
//! by more than they took.

use crate::contact::JkrGeometry;
use crate::engine::{ContactId, Simulation};
use crate::timestep::hertz_contact_time;
use std::f64::consts::PI;

/// Largest growth of the tracked energy over its value at the start, as a fraction of the
/// incident kinetic energy, before a run is stopped as unstable. Basis: the time-step study's
/// instability threshold (kinetic energy above 1.05 × incident, paper/timestep/agglomerate.md)
/// applied to the tracked total; the default-step impacts measured in paper/reliability.md
/// ("Energy guard") stay more than an order of magnitude below it.
pub const ENERGY_GAIN_TOLERANCE: f64 = 0.05;

/// Fewest steps per Hertz contact a particle's speed may leave before the run is stopped as
/// unresolved. Basis: paper/timestep/two_body.md, the largest stable step is about a third of
/// the contact time (e.g. 167 ns against 500 ns, plate at 1 m/s); 10 steps keeps a factor 3.
pub const MIN_STEPS_PER_CONTACT: f64 = 10.0;

/// Potential energy of a JKR contact of radius a, relative to separated surfaces: the work
/// ∫F dδ along F(a) = 4E*a³/(3R*) − √(8πWE*a³), δ(a) = a²/R* − √(2πWa/E*) from a = 0:
/// U = 8E*a⁵/(15R*²) − (4/3)√(2πWE*) a^{7/2}/R* + πWa² \[J\].
pub fn jkr_energy(g: &JkrGeometry, a: f64) -> f64 {
    let (r, e, w) = (g.reduced_radius, g.e_star, g.surface_energy);
    8.0 * e * a.powi(5) / (15.0 * r * r) - 4.0 / 3.0 * (2.0 * PI * w * e).sqrt() * a.powf(3.5) / r
        + PI * w * a * a
}

/// Hertz elastic energy (8/15) E*√R* δ^{5/2} at overlap δ > 0 (0 otherwise) \[J\].
pub fn hertz_energy(e_star: f64, reduced_radius: f64, overlap: f64) -> f64 {
    if overlap > 0.0 {
        8.0 / 15.0 * e_star * reduced_radius.sqrt() * overlap.powf(2.5)
    } else {
        0.0
    }
}

/// The tracked energy of `sim` (module doc) \[J\].
pub fn tracked_energy(sim: &Simulation) -> f64 {
    let p = &sim.particles;
    let adhesive = sim.law().adhesive();
    let mut total = sim.kinetic_energy();
    for (id, h) in sim.contacts() {
        let overlap = match id {
            ContactId::Pair(i, j) => {
                let (i, j) = (i as usize, j as usize);
                p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm()
            }
            ContactId::Wall(i) => match sim.wall() {
                Some(w) => p.radius[i as usize] - w.distance(&p.position[i as usize]),
                None => continue,
            },
        };
        let r_star = sim.contact_reduced_radius(id);
        let pm = sim.pair_material(id);
        total += if adhesive {
            if !h.attached {
                continue;
            }
            let g = JkrGeometry::new(pm, r_star);
            if overlap < g.critical_overlap() {
                continue;
            }
            jkr_energy(&g, g.contact_radius(overlap, h.contact_radius))
        } else {
            hertz_energy(pm.e_star, r_star, overlap)
        };
    }
    total
}

/// Speed above which a particle counts as runaway [m/s]: the speed at which a Hertz
/// collision of the smallest particle on the wall lasts only [`MIN_STEPS_PER_CONTACT`] steps
/// (t_c ∝ v^{-1/5}, eq 61), and never below the engine's default cap
/// ([`crate::engine::DEFAULT_MAX_SPEED`], so every run that passed before passes now).
pub fn resolved_speed(sim: &Simulation, velocity: f64) -> f64 {
    let p = &sim.particles;
    let Some(small) = (0..p.len()).min_by(|&a, &b| p.radius[a].total_cmp(&p.radius[b])) else {
        return crate::engine::DEFAULT_MAX_SPEED;
    };
    let table = crate::material::PairTable::new(&sim.config().materials);
    let e_star = table.particle_wall(p.material[small]).e_star;
    let v = velocity.max(0.1);
    let t_c = hertz_contact_time(p.mass[small], e_star, p.radius[small], v);
    let cap = v * (t_c / (MIN_STEPS_PER_CONTACT * sim.time_step())).powi(5);
    if cap.is_finite() {
        cap.max(crate::engine::DEFAULT_MAX_SPEED)
    } else {
        f64::MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Materials, PairTable};

    /// dU/dδ of the JKR energy equals the JKR force (central differences along a(δ)), on
    /// both sides of zero force: the closed form is the integral it claims to be.
    #[test]
    fn jkr_energy_derivative_is_the_force() {
        let m = Materials::table_3_1();
        let pm = *PairTable::new(&m).particle_particle(0, 0);
        let g = JkrGeometry::new(&pm, 5.5e-6);
        let a0 = g.equilibrium_radius();
        for f in [0.7, 1.0, 1.5, 3.0] {
            let a = f * a0;
            let h = 1e-4 * a;
            let du = jkr_energy(&g, a + h) - jkr_energy(&g, a - h);
            let dd = g.overlap(a + h) - g.overlap(a - h);
            let force = g.force(a);
            let rel = (du / dd - force).abs() / force.abs().max(g.pull_off_force());
            assert!(
                rel < 1e-6,
                "a = {f} a0: dU/dδ {} against F {force}",
                du / dd
            );
        }
        // Bound at rest: the equilibrium contact holds negative energy.
        assert!(jkr_energy(&g, a0) < 0.0);
    }

    #[test]
    fn hertz_energy_derivative_is_the_force() {
        let (e, r, d) = (1.6e8, 5.5e-6, 2e-8);
        let h = 1e-6 * d;
        let du = (hertz_energy(e, r, d + h) - hertz_energy(e, r, d - h)) / (2.0 * h);
        let force = 4.0 / 3.0 * e * r.sqrt() * d.powf(1.5);
        assert!((du / force - 1.0).abs() < 1e-8);
        assert_eq!(hertz_energy(e, r, -1e-9), 0.0);
    }
}
