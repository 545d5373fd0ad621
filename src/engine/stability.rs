//! Stability: the stable time step estimate, the per-contact bound, and the blow-up report.

use super::*;

impl Simulation {
    /// The blow-up report of particle `i`: why, its deepest contact, a stable step.
    pub(super) fn blow_up(&self, i: usize) -> SimulationError {
        let p = &self.particles;
        let finite = [p.position[i], p.velocity[i], p.angular_velocity[i]]
            .iter()
            .all(|v| v.iter().all(|c| c.is_finite()));
        let reason = if !finite {
            "non-finite position or velocity".to_string()
        } else {
            format!(
                "runaway kinetic energy: speed {:e} m/s exceeds {:e} m/s",
                p.velocity[i].norm(),
                self.max_speed
            )
        };
        SimulationError::BlowUp {
            step: self.steps,
            time: self.time,
            particle: i,
            reason,
            contact: ContactLabel(self.deepest_contact_of(i)),
            stable_time_step: self.stable_time_step_estimate(),
            time_step: self.config.time_step,
        }
    }

    /// The non-idle contact of particle `i` with the largest overlap.
    fn deepest_contact_of(&self, i: usize) -> Option<ContactId> {
        let p = &self.particles;
        let mut best: Option<(f64, ContactId)> = None;
        for (id, _) in self.contacts() {
            let overlap = match id {
                ContactId::Pair(a, b) if a as usize == i || b as usize == i => {
                    let (a, b) = (a as usize, b as usize);
                    p.radius[a] + p.radius[b] - (p.position[b] - p.position[a]).norm()
                }
                ContactId::Wall(a) if a as usize == i => match self.wall() {
                    Some(w) => p.radius[i] - w.distance(&p.position[i]),
                    None => continue,
                },
                _ => continue,
            };
            let overlap = if overlap.is_finite() {
                overlap
            } else {
                f64::INFINITY
            };
            if best.is_none_or(|(o, _)| overlap > o) {
                best = Some((overlap, id));
            }
        }
        best.map(|(_, id)| id)
    }

    /// Estimate of the largest stable time step \[s\]: the smaller of the per-contact bound of
    /// the last force evaluation (min over contacts of 2√(m*/k) and 2m*/c, the viscous part
    /// of c only with explicit viscous integration) and a bound from
    /// the materials for the smallest particle: Hertz at the peak overlap of an impact at the
    /// current largest speed (at least 1 m/s) and, with lubrication, 2m*/c with
    /// c = 6πμR*²/H_min. The conventions do not move this bound: they switch damping off
    /// (dashpot in tension, viscous force in overlap), never on, and an approaching bridge
    /// still meets H = H_min before contact.
    pub fn stable_time_step_estimate(&self) -> f64 {
        let p = &self.particles;
        let mut best = self.contact_stable_dt;
        if p.is_empty() {
            return best;
        }
        let small = (0..p.len())
            .min_by(|&a, &b| p.radius[a].total_cmp(&p.radius[b]))
            .unwrap();
        let v = p
            .velocity
            .iter()
            .map(|v| v.norm())
            .filter(|s| s.is_finite())
            .fold(1.0, f64::max);
        let (r, m, mat) = (p.radius[small], p.mass[small], p.material[small]);
        let mut cases = vec![(0.5 * r, 0.5 * m, *self.table.particle_particle(mat, mat))];
        if self.config.wall.is_some() {
            cases.push((r, m, *self.table.particle_wall(mat)));
        }
        for (r_eff, m_eff, pm) in cases {
            let peak = (15.0 * m_eff * v * v / (16.0 * pm.e_star * r_eff.sqrt())).powf(0.4);
            let k = 2.0 * pm.e_star * (r_eff * peak).sqrt();
            let mut c = crate::contact::restitution_damping(pm.beta, k, m_eff);
            if self.config.law.viscous() {
                let liq = &self.config.materials.liquid;
                if self.viscous_integration == ViscousIntegration::Explicit {
                    c += 6.0 * PI * liq.viscosity * r_eff / liq.min_separation_ratio;
                }
                // The tangential viscous term (eq 56 at H_min) is explicit under every
                // treatment: 2 m_t/c_t with m_t = 2/7 m* (sliding with rolling). ≈ 57× the
                // normal bound, so it binds only once the normal term is implicit.
                let c_t = crate::contact::NaseViscous::tangential_coefficient(
                    1.0 / liq.min_separation_ratio,
                ) * 6.0
                    * PI
                    * liq.viscosity
                    * r_eff;
                if c_t > 0.0 {
                    best = best.min(2.0 * (2.0 / 7.0) * m_eff / c_t);
                }
            }
            best = best.min(contact_dt(k, c, m_eff));
        }
        best
    }
}

/// A particle is fine while its state is finite and its speed at most `max_speed` (a NaN
/// speed fails the comparison too); otherwise the step is a blow-up.
#[inline(always)]
pub(super) fn particle_fine(x: &Vec3, v: &Vec3, w: &Vec3, max_speed: f64) -> bool {
    [x, v, w].iter().all(|u| u.iter().all(|c| c.is_finite())) && v.norm() <= max_speed
}

/// Damping that bounds the explicit step: all of it, or without the viscous part when that
/// is integrated exponentially or implicitly.
pub(super) fn stability_damping(
    pf: &crate::contact::PairForce,
    integration: ViscousIntegration,
) -> f64 {
    match integration {
        ViscousIntegration::Explicit => pf.damping,
        _ => (pf.damping - pf.viscous_normal).max(0.0),
    }
}

/// Stability bound of one contact under velocity Verlet: undamped spring 2/ω = 2√(m*/k),
/// pure damper 2m*/c (the half-step velocity update is explicit Euler for the damper).
pub(super) fn contact_dt(stiffness: f64, damping: f64, reduced_mass: f64) -> f64 {
    let spring = if stiffness > 0.0 {
        2.0 * (reduced_mass / stiffness).sqrt()
    } else {
        f64::INFINITY
    };
    let damper = if damping > 0.0 {
        2.0 * reduced_mass / damping
    } else {
        f64::INFINITY
    };
    spring.min(damper)
}

/// [`contact_dt`]'s minimum over many contacts, with one square root in all: it keeps the
/// smallest m*/k and m*/c and takes 2√· at the end. The same bits as the minimum of
/// [`contact_dt`]: a correctly rounded √ is monotone, and 2m*/c = 2(m*/c) exactly.
#[derive(Debug, Clone, Copy)]
pub(super) struct StableStep {
    mass_per_stiffness: f64,
    mass_per_damping: f64,
}

impl Default for StableStep {
    fn default() -> Self {
        StableStep::NONE
    }
}

impl StableStep {
    /// No contact yet: an unbounded step.
    pub(super) const NONE: StableStep = StableStep {
        mass_per_stiffness: f64::INFINITY,
        mass_per_damping: f64::INFINITY,
    };

    /// Adds one contact's spring and damper.
    #[inline]
    pub(super) fn add(&mut self, stiffness: f64, damping: f64, reduced_mass: f64) {
        if stiffness > 0.0 {
            self.mass_per_stiffness = self.mass_per_stiffness.min(reduced_mass / stiffness);
        }
        if damping > 0.0 {
            self.mass_per_damping = self.mass_per_damping.min(reduced_mass / damping);
        }
    }

    /// The bounds of both sets of contacts.
    pub(super) fn join(self, other: StableStep) -> StableStep {
        StableStep {
            mass_per_stiffness: self.mass_per_stiffness.min(other.mass_per_stiffness),
            mass_per_damping: self.mass_per_damping.min(other.mass_per_damping),
        }
    }

    /// The stable step \[s\] (infinite without contacts).
    pub(super) fn dt(self) -> f64 {
        (2.0 * self.mass_per_stiffness.sqrt()).min(2.0 * self.mass_per_damping)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::scenes::SplitMix64;

    /// The one-root accumulation is the minimum of the per-contact bounds bit for bit, over
    /// stiffnesses and dampings spanning many decades, zeros (no spring, no damper) included,
    /// and split into two halves joined as the parallel pass does.
    #[test]
    fn stable_step_is_the_minimum_of_contact_dt_bit_for_bit() {
        let mut rng = SplitMix64(11);
        for _ in 0..200 {
            let contacts: Vec<(f64, f64, f64)> = (0..50)
                .map(|_| {
                    let k = if rng.next_f64() < 0.1 {
                        0.0
                    } else {
                        10f64.powf(-2.0 + 8.0 * rng.next_f64())
                    };
                    let c = if rng.next_f64() < 0.3 {
                        0.0
                    } else {
                        10f64.powf(-9.0 + 6.0 * rng.next_f64())
                    };
                    (k, c, 10f64.powf(-15.0 + 4.0 * rng.next_f64()))
                })
                .collect();
            let expected = contacts
                .iter()
                .map(|&(k, c, m)| contact_dt(k, c, m))
                .fold(f64::INFINITY, f64::min);
            let (first, second) = contacts.split_at(17);
            let half = |part: &[(f64, f64, f64)]| {
                let mut s = StableStep::NONE;
                part.iter().for_each(|&(k, c, m)| s.add(k, c, m));
                s
            };
            assert_eq!(
                half(first).join(half(second)).dt().to_bits(),
                expected.to_bits()
            );
        }
        assert_eq!(StableStep::NONE.dt(), f64::INFINITY);
    }
}
