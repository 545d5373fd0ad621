//! The neighbour range: how far the scene's law reaches, the neighbour-list rebuild that
//! carries contact history over, and the bridge rupture distance the range is built from.

use super::*;

impl Simulation {
    /// Longest surface gap at which the scene's law can act \[m\]: its normal model's range
    /// (JKR: the break overlap of its `jkr_break` convention, |δ_c| by default) for the largest
    /// reduced radius, and its bridge model's bound of the rupture distance
    /// ([`crate::contact::BridgeModel::range`]) over the largest bridge the scene's liquid
    /// allows, the largest contact angle and the smallest radius.
    pub fn interaction_range(&self) -> f64 {
        let p = &self.particles;
        if p.is_empty() {
            return 0.0;
        }
        let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
        let r_min = p.radius.iter().cloned().fold(f64::INFINITY, f64::min);
        let nm = self.config.materials.particles.len() as u16;
        let mut theta: f64 = 0.0;
        for a in 0..nm {
            for b in 0..nm {
                theta = theta.max(self.table.particle_particle(a, b).contact_angle);
            }
            theta = theta.max(self.table.particle_wall(a).contact_angle);
        }
        let share = self.bridge_share.iter().cloned().fold(0.0, f64::max);
        let existing = self
            .contacts()
            .filter_map(|(_, h)| h.bridge.map(|b| b.volume))
            .fold(0.0, f64::max);
        let volume = (2.0 * share).max(existing);
        struct Range<'a> {
            sim: &'a Simulation,
            nm: u16,
            r_max: f64,
            r_min: f64,
            volume: f64,
            theta: f64,
        }
        impl LawVisitor for Range<'_> {
            type Output = f64;
            fn visit<L: PairLaw>(self, law: &L) -> f64 {
                let table = &self.sim.table;
                let mut range: f64 = 0.0;
                if L::BEYOND_CONTACT {
                    for a in 0..self.nm {
                        for b in 0..self.nm {
                            let pm = table.particle_particle(a, b);
                            range = range.max(law.dry_range(pm, 0.5 * self.r_max));
                        }
                        range = range.max(law.dry_range(table.particle_wall(a), self.r_max));
                    }
                }
                if L::WET && self.volume > 0.0 {
                    range = range.max(law.bridge_range(self.volume, self.theta, self.r_min));
                }
                range
            }
        }
        let range = Range {
            sim: self,
            nm,
            r_max,
            r_min,
            volume,
            theta,
        };
        dispatch(self.config.law, &self.config.conventions, range)
    }

    pub(super) fn rebuild_neighbors(&mut self) {
        let range = self.interaction_range();
        let r_min = self
            .particles
            .radius
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        // Half the smallest radius: a wider skin lists more idle pairs (cheap to reject) but
        // rebuilds less often; 0.5 r_min ran a dry and a wet impact in 0.83× and 0.85× the
        // time of 0.1 r_min, with the same bits (paper/performance.md §7).
        let skin = 0.5 * r_min.min(1.0);
        let old_pairs = std::mem::take(&mut self.neighbors.pairs);
        let old_history = std::mem::take(&mut self.pair_history);
        self.neighbors.build(
            &self.particles.position,
            &self.particles.radius,
            range,
            skin,
        );
        let (radius, mass) = (&self.particles.radius, &self.particles.mass);
        self.pair_reduced.clear();
        self.pair_reduced
            .extend(self.neighbors.pairs.iter().map(|&(i, j)| {
                let (i, j) = (i as usize, j as usize);
                Reduced {
                    radius: reduced_radius(radius[i], Some(radius[j])),
                    mass: reduced_mass(mass[i], Some(mass[j])),
                }
            }));
        // Carry history over: both lists are sorted by (i, j).
        self.pair_history = vec![ContactHistory::default(); self.neighbors.pairs.len()];
        let mut k = 0;
        for (pair, h) in old_pairs.iter().zip(old_history) {
            if h.is_idle() {
                continue;
            }
            while k < self.neighbors.pairs.len() && self.neighbors.pairs[k] < *pair {
                k += 1;
            }
            if k < self.neighbors.pairs.len() && self.neighbors.pairs[k] == *pair {
                self.pair_history[k] = h;
            } else {
                // Out of range: cannot happen while the range covers every law. Keep the
                // liquid conserved anyway and count it.
                self.lost_contacts += 1;
                if let Some(b) = h.bridge {
                    self.particles.liquid[pair.0 as usize] += b.from_i;
                    self.particles.liquid[pair.1 as usize] += b.from_j;
                }
            }
        }
    }

    /// Liquid-bridge rupture distance this engine's law (its `bridge_rupture` convention)
    /// would give a bridge of `volume` between particles i and j (`None`: the wall) \[m\];
    /// Willett's (eqs 52/53) for a dry law.
    pub fn rupture_distance(&self, i: usize, j: Option<usize>, volume: f64) -> f64 {
        let p = &self.particles;
        let theta = match j {
            Some(j) => {
                self.table
                    .particle_particle(p.material[i], p.material[j])
                    .contact_angle
            }
            None => self.table.particle_wall(p.material[i]).contact_angle,
        };
        struct Rupture {
            r_i: f64,
            r_j: Option<f64>,
            volume: f64,
            theta: f64,
        }
        impl LawVisitor for Rupture {
            type Output = f64;
            fn visit<L: PairLaw>(self, law: &L) -> f64 {
                law.rupture_distance(self.r_i, self.r_j, self.volume, self.theta)
                    .unwrap_or_else(|| {
                        PendularBridge::willett_rupture_distance(
                            self.r_i,
                            self.r_j,
                            self.volume,
                            self.theta,
                        )
                    })
            }
        }
        let rupture = Rupture {
            r_i: p.radius[i],
            r_j: j.map(|j| p.radius[j]),
            volume,
            theta,
        };
        dispatch(self.config.law, &self.config.conventions, rupture)
    }
}
