//! Particle numbering in space: the Morton (Z-order) curve of the positions, and a state
//! renumbered along it. Neighbours in space become neighbours in memory, so a pair's two
//! particles share cache lines, and a contiguous chunk of the pair list touches a compact
//! region (less of the parallel pass's deferred work, paper/performance.md §12).

use super::*;

/// Bits per axis of the Morton code (3 × 21 = 63 bits).
const MORTON_BITS: u32 = 21;

/// Spreads the low 21 bits of `x` to every third bit.
fn spread(x: u64) -> u64 {
    let mut x = x & 0x1f_ffff;
    x = (x | x << 32) & 0x1f_0000_0000_ffff;
    x = (x | x << 16) & 0x1f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// The particle indices in Morton order of `position` over its bounding box (ties and
/// non-finite positions by index): `order[new] = old`.
pub fn morton_order(position: &[Vec3]) -> Vec<usize> {
    let finite = |x: &Vec3| x.iter().all(|c| c.is_finite());
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for x in position.iter().filter(|x| finite(x)) {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    let cells = f64::from(1u32 << MORTON_BITS);
    let code = |x: &Vec3| -> u64 {
        if !finite(x) {
            return u64::MAX;
        }
        (0..3).fold(0, |code, k| {
            let extent = hi[k] - lo[k];
            let cell = if extent > 0.0 {
                ((x[k] - lo[k]) / extent * cells).min(cells - 1.0) as u64
            } else {
                0
            };
            code | spread(cell) << k
        })
    };
    let codes: Vec<u64> = position.iter().map(code).collect();
    let mut order: Vec<usize> = (0..position.len()).collect();
    order.sort_by_key(|&i| (codes[i], i));
    order
}

impl SimulationState {
    /// The same state with particle `order[new]` as particle `new` (`order` a permutation of
    /// the indices): every particle array, the bridge shares and the external force follow,
    /// and each contact gets the new ids. A pair whose ids swap order is seen from its other
    /// body: its tangential spring changes sign and its bridge's shares swap.
    pub fn renumbered(&self, order: &[usize]) -> Result<SimulationState, InputError> {
        self.check_ids()?;
        let n = self.particles.len();
        if order.len() != n {
            return Err(InputError::Malformed {
                field: "order".into(),
                message: format!("{} indices for {n} particles", order.len()),
            });
        }
        let mut new_of_old = vec![usize::MAX; n];
        for (new, &old) in order.iter().enumerate() {
            if old >= n || new_of_old[old] != usize::MAX {
                return Err(InputError::Malformed {
                    field: "order".into(),
                    message: format!("not a permutation of 0..{n}: index {old} at {new}"),
                });
            }
            new_of_old[old] = new;
        }
        // Each new slot takes its old particle's entry; a per-particle list shorter than the
        // particles (zero beyond it, as the external force reads it) keeps its zeros.
        fn pick<T: Copy>(v: &[T], order: &[usize], zero: T) -> Vec<T> {
            order
                .iter()
                .map(|&o| v.get(o).copied().unwrap_or(zero))
                .collect()
        }
        let p = &self.particles;
        let z3 = Vec3::zeros();
        let particles = Particles {
            position: pick(&p.position, order, z3),
            velocity: pick(&p.velocity, order, z3),
            angular_velocity: pick(&p.angular_velocity, order, z3),
            force: pick(&p.force, order, z3),
            torque: pick(&p.torque, order, z3),
            radius: pick(&p.radius, order, 0.0),
            mass: pick(&p.mass, order, 0.0),
            material: pick(&p.material, order, 0),
            liquid: pick(&p.liquid, order, 0.0),
        };
        let external = match &self.external {
            ExternalForce::None => ExternalForce::None,
            ExternalForce::Constant(f) => ExternalForce::Constant(pick(f, order, z3)),
            ExternalForce::TowardPoint { centre, magnitude } => ExternalForce::TowardPoint {
                centre: *centre,
                magnitude: pick(magnitude, order, 0.0),
            },
        };
        let mut contacts: Vec<(ContactId, ContactHistory)> = self
            .contacts
            .iter()
            .map(|&(id, h)| match id {
                ContactId::Wall(i) => (ContactId::Wall(new_of_old[i as usize] as u32), h),
                ContactId::Pair(i, j) => {
                    let (a, b) = (new_of_old[i as usize] as u32, new_of_old[j as usize] as u32);
                    if a < b {
                        (ContactId::Pair(a, b), h)
                    } else {
                        let mut h = h;
                        h.tangential_spring = -h.tangential_spring;
                        if let Some(bridge) = &mut h.bridge {
                            std::mem::swap(&mut bridge.from_i, &mut bridge.from_j);
                        }
                        (ContactId::Pair(b, a), h)
                    }
                }
            })
            .collect();
        contacts.sort_by_key(|&(id, _)| id);
        Ok(SimulationState {
            particles,
            time: self.time,
            steps: self.steps,
            bridge_share: pick(&self.bridge_share, order, 0.0),
            contacts,
            external,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::tests::cloud;

    #[test]
    fn spread_interleaves_bits() {
        assert_eq!(spread(0b1), 0b1);
        assert_eq!(spread(0b11), 0b1001);
        assert_eq!(spread(0x1f_ffff), 0x1249_2492_4924_9249);
        // Three axes fill the 63 bits without overlap.
        assert_eq!(
            spread(0x1f_ffff) | spread(0x1f_ffff) << 1 | spread(0x1f_ffff) << 2,
            (1u64 << 63) - 1
        );
    }

    /// The Z curve of a 4×4×4 lattice visits each octant's 8 points before the next octant,
    /// x fastest.
    #[test]
    fn morton_order_of_a_lattice() {
        let mut points = Vec::new();
        for z in 0..4 {
            for y in 0..4 {
                for x in 0..4 {
                    points.push(Vec3::new(x as f64, y as f64, z as f64));
                }
            }
        }
        // Shuffle by a fixed permutation first.
        let shuffled: Vec<Vec3> = (0..64).map(|k| points[(k * 37) % 64]).collect();
        let order = morton_order(&shuffled);
        let visited: Vec<Vec3> = order.iter().map(|&o| shuffled[o]).collect();
        assert_eq!(visited[0], Vec3::new(0.0, 0.0, 0.0));
        assert_eq!(visited[1], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(visited[2], Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(visited[4], Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(visited[7], Vec3::new(1.0, 1.0, 1.0));
        for octant in visited.chunks(8) {
            let corner = octant[0].map(|c| (c / 2.0).floor());
            assert!(
                octant
                    .iter()
                    .all(|p| p.map(|c| (c / 2.0).floor()) == corner)
            );
        }
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..64).collect::<Vec<_>>());
    }

    /// A renumbered wet cloud on the wall runs the same motion as the original: after 300
    /// steps every particle's position agrees to 1e-12 of its radius (only the order of the
    /// force sums differs), and renumbering back gives the original state bit for bit.
    #[test]
    fn renumbered_state_is_the_same_physics() {
        for law in [LawKind::WetHertzBridge, LawKind::DryJkr] {
            let mut sim = cloud(law);
            sim.run(1500).unwrap();
            let state = sim.state();
            assert!(
                state
                    .contacts
                    .iter()
                    .any(|(id, _)| matches!(id, ContactId::Pair(..)))
            );
            let order = morton_order(&state.particles.position);
            assert_ne!(order, (0..order.len()).collect::<Vec<_>>());
            let renumbered = state.renumbered(&order).unwrap();
            renumbered.check_ids().unwrap();
            let mut inverse = vec![0; order.len()];
            for (new, &old) in order.iter().enumerate() {
                inverse[old] = new;
            }
            // Each particle's liquid, free plus given to its bridges, follows it.
            let given = |s: &SimulationState| {
                let mut held = s.particles.liquid.clone();
                for (id, h) in &s.contacts {
                    match (id, h.bridge) {
                        (ContactId::Pair(i, j), Some(b)) => {
                            held[*i as usize] += b.from_i;
                            held[*j as usize] += b.from_j;
                        }
                        (ContactId::Wall(i), Some(b)) => held[*i as usize] += b.from_i,
                        _ => {}
                    }
                }
                held
            };
            let (before, after) = (given(&state), given(&renumbered));
            for (new, &old) in order.iter().enumerate() {
                // The sums differ only in the order of their terms.
                let off = (before[old] - after[new]).abs();
                assert!(off <= 1e-12 * before[old], "{law:?} {old}");
            }
            let back = renumbered.renumbered(&inverse).unwrap();
            assert_eq!(back, state);

            let mut a = Simulation::restore(sim.config().clone(), state.clone()).unwrap();
            let mut b = Simulation::restore(sim.config().clone(), renumbered).unwrap();
            a.run(300).unwrap();
            b.run(300).unwrap();
            let (pa, pb) = (&a.particles, &b.particles);
            for (new, &old) in order.iter().enumerate() {
                let gap = (pa.position[old] - pb.position[new]).norm();
                assert!(
                    gap <= 1e-12 * pa.radius[old],
                    "{law:?} particle {old}: {gap:e}"
                );
                let held = (pa.liquid[old] - pb.liquid[new]).abs();
                assert!(
                    held <= 1e-12 * pa.liquid[old].abs().max(1e-30),
                    "{law:?} {old}"
                );
            }
        }
        assert!(cloud(LawKind::DryJkr).state().renumbered(&[0, 0]).is_err());
    }
}
