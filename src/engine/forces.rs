//! The force pass: bridge life cycle, pair and wall forces, and their accumulation in a
//! fixed order (the same bits whatever the thread count).

use super::chunks::PairChunks;
use super::stability::{StableStep, stability_damping};
use super::*;
use crate::contact::PairForce;
use crate::material::Liquid;

impl Simulation {
    /// Computes forces and torques at the current state. With `advance_history` the
    /// tangential springs advance by v_t·dt (as in a step); without, they are only read.
    /// Bridges form and rupture either way.
    pub fn evaluate_forces(&mut self, advance_history: bool) {
        if self.range_stale
            || self
                .neighbors
                .needs_rebuild(&self.particles.position, self.neighbors.range)
        {
            self.rebuild_neighbors();
            self.range_stale = false;
        }
        struct Pass<'a> {
            sim: &'a mut Simulation,
            dt: f64,
        }
        impl LawVisitor for Pass<'_> {
            type Output = ();
            fn visit<L: PairLaw>(self, law: &L) {
                self.sim.accumulate(law, self.dt);
            }
        }
        let dt = if advance_history {
            self.config.time_step
        } else {
            0.0
        };
        let conventions = self.config.conventions;
        dispatch(self.config.law, &conventions, Pass { sim: self, dt });
    }

    /// The pair loop, monomorphised once per law of [`LawKind`]. Three passes:
    /// 1. bridge life cycle, applied in (i, j) order then wall contacts in particle order
    ///    (liquid moves between bodies here, so the order is fixed); in parallel, the
    ///    contacts with an event are found first, from their gap;
    /// 2. pair forces, each pair touching only its own history (in parallel above
    ///    [`PARALLEL_MIN_PAIRS`] candidate pairs and more than one thread);
    /// 3. accumulation into the particles in (i, j) order, then the wall contacts.
    ///
    /// On one thread the three are one loop over the pairs (a pair's force reads only its
    /// own bridge, so its life cycle can run just before it), then the wall's life cycle
    /// and contacts: the same events in the same order. In parallel, 2 and 3 are that loop
    /// over contiguous chunks of the pairs, one per thread, and each particle's sum is
    /// completed in pair order after them ([`super::chunks`]).
    ///
    /// The result is the same bit for bit whatever the thread count.
    fn accumulate<L: PairLaw>(&mut self, law: &L, dt: f64) {
        use rayon::prelude::*;
        // One thread: the sequential path (the same bits, see the determinism note above).
        let parallel = self.parallel();
        self.parallel_passes += u64::from(parallel);
        let Simulation {
            particles,
            table,
            config,
            neighbors,
            pair_history,
            pair_results,
            pair_chunks,
            bridge_events,
            wall_history,
            bridge_share,
            external,
            contact_stable_dt,
            viscous_integration,
            implicit,
            wall_results,
            viscous_count,
            viscous_load,
            dampers,
            previous_force,
            cg_tolerance,
            pair_reduced,
            ..
        } = self;
        let integration = *viscous_integration;
        let step_dt = config.time_step;
        let n = particles.len();
        let Particles {
            position,
            velocity,
            angular_velocity,
            force,
            torque,
            radius,
            mass,
            material,
            liquid,
        } = particles;
        let liquid_params = config.materials.liquid;
        let bodies = Bodies {
            position,
            velocity,
            angular_velocity,
            radius,
            mass,
            material,
            table,
            liquid: &liquid_params,
            reduced: pair_reduced,
        };
        let wall = config.wall;

        let exponential = integration == ViscousIntegration::ExponentialPerContact;
        // One thread without the per-contact exponential update: the pair loop below runs
        // each pair's life cycle just before its force (the same order of events).
        let fused = !parallel && !exponential;
        // 1. Bridge life cycle. In parallel, the pairs with an event (formation, rupture)
        //    are found first; `update_bridge` is a no-op on the others.
        if L::WET && !fused {
            bridge_events.clear();
            if parallel {
                bridge_events.par_extend(
                    neighbors
                        .pairs
                        .par_iter()
                        .zip(pair_history.par_iter())
                        .enumerate()
                        .with_min_len(PARALLEL_CHUNK)
                        .filter(|&(_, (&(i, j), history))| {
                            law.bridge_pending(bodies.gap(i as usize, j as usize), history)
                        })
                        .map(|(k, _)| k as u32),
                );
            }
            let mut update_pair = |k: usize| {
                let (i, j) = neighbors.pairs[k];
                let account = (&mut **liquid, &**bridge_share);
                bodies.life_cycle(
                    law,
                    k,
                    i as usize,
                    j as usize,
                    &mut pair_history[k],
                    account,
                    dt,
                );
            };
            if parallel {
                bridge_events.iter().for_each(|&k| update_pair(k as usize));
            } else {
                (0..neighbors.pairs.len()).for_each(update_pair);
            }
        }

        if integration == ViscousIntegration::ImplicitGlobalIterative {
            previous_force.clear();
            previous_force.extend_from_slice(force);
        }
        // In parallel (without the per-contact exponential update, which needs every
        // particle's load first): the one-thread loop over contiguous chunks of the pairs, one
        // per thread ([`super::chunks`], the same bits), which starts the sums itself.
        let chunked = parallel && !exponential;
        // Forces start from the external force.
        if !chunked {
            for i in 0..n {
                force[i] = external.on(i, &position[i]);
                torque[i] = Vec3::zeros();
            }
        }
        let result_of = |c: ContactGeometry, force: PairForce| PairResult {
            force,
            lever_i: c.lever_i,
            lever_j: c.lever_j,
            normal: c.kin.normal,
            reduced_mass: c.kin.reduced_mass,
            normal_velocity: c.kin.normal_velocity(),
            tangential_velocity: c.kin.tangential_velocity(),
        };
        let implicit_on = integration.is_implicit();
        // 2. Pair forces, each pair touching only its own history.
        let fill = |(k, ((&(i, j), history), out)): (
            usize,
            ((&(u32, u32), &mut ContactHistory), &mut Option<PairResult>),
        )| {
            *out = bodies
                .pair_force(law, k, i as usize, j as usize, history, dt)
                .map(|(c, f)| result_of(c, f));
        };
        // 3. Accumulation, always in the fixed order: each particle's pairs in (i, j) order,
        //    then its wall contact.
        dampers.clear();
        let mut stable = StableStep::NONE;
        let add_stable = |stable: &mut StableStep, pf: &PairForce, reduced_mass: f64| {
            stable.add(
                pf.stiffness,
                stability_damping(pf, integration),
                reduced_mass,
            );
        };
        if chunked {
            let count = rayon::current_num_threads();
            pair_chunks.update(n, neighbors, pair_history, count);
            let PairChunks {
                bounds,
                owner,
                chunks,
                range_len,
                ..
            } = &mut *pair_chunks;
            let range_len = *range_len;
            let (owner, pairs, external) = (&*owner, &neighbors.pairs, &*external);
            let mut histories = Vec::with_capacity(count);
            let mut rest = &mut pair_history[..];
            for c in 0..count {
                let (this, after) = rest.split_at_mut(bounds[c + 1] - bounds[c]);
                histories.push(this);
                rest = after;
            }
            chunks.par_iter_mut().zip(histories).enumerate().for_each(
                |(chunk, (sums, histories))| {
                    sums.start(|p| external.on(p, &position[p]));
                    let me = chunk as u32;
                    let first = bounds[chunk];
                    for (off, history) in histories.iter_mut().enumerate() {
                        let k = first + off;
                        let (i, j) = (pairs[k].0 as usize, pairs[k].1 as usize);
                        let Some((c, pf)) = bodies.pair_force(law, k, i, j, history, dt) else {
                            continue;
                        };
                        // `add_contact`'s sums (force[j] −= F is force[j] += (−F)).
                        let levers = (c.lever_i, c.lever_j);
                        let (torque_i, torque_j) = contact_torques(&c.kin.normal, levers, &pf);
                        sums.add(owner, me, i, pf.force, torque_i, range_len);
                        sums.add(owner, me, j, -pf.force, torque_j, range_len);
                        add_stable(&mut sums.stable, &pf, c.kin.reduced_mass);
                        let ij = (i, Some(j));
                        if let Some(d) = lubrication_damper(implicit_on, ij, &pf, c.kin.normal) {
                            sums.dampers.push(d);
                        }
                    }
                },
            );
            for sums in chunks.iter() {
                stable = stable.join(sums.stable);
                dampers.extend_from_slice(&sums.dampers);
            }
        }
        if fused {
            // Sequential: each pair's life cycle, then its force, accumulated as soon as it
            // is computed (same order, same bits as the buffered path, without the buffer's
            // memory traffic, and without a second pass over the pairs for their events).
            // `apply`'s steps in its order, without it: handing each result to it through
            // memory stalled on the stores just made (store forwarding; 0.80× the step).
            let pairs = neighbors.pairs.iter().zip(pair_history.iter_mut());
            for (k, (&(i, j), history)) in pairs.enumerate() {
                let (i, j) = (i as usize, j as usize);
                if L::WET {
                    let account = (&mut **liquid, &**bridge_share);
                    bodies.life_cycle(law, k, i, j, history, account, dt);
                }
                let Some((c, pf)) = bodies.pair_force(law, k, i, j, history, dt) else {
                    continue;
                };
                let ij = (i, Some(j));
                if let Some(d) = lubrication_damper(implicit_on, ij, &pf, c.kin.normal) {
                    dampers.push(d);
                }
                let levers = (c.lever_i, c.lever_j);
                add_contact(force, torque, ij, &c.kin.normal, levers, &pf);
                add_stable(&mut stable, &pf, c.kin.reduced_mass);
            }
        }
        // The wall's life cycle after every pair's (liquid moves between bodies in that
        // order), then its contacts.
        if L::WET {
            if let Some(w) = &wall {
                if parallel {
                    bridge_events.clear();
                    bridge_events.par_extend(
                        wall_history
                            .par_iter()
                            .enumerate()
                            .with_min_len(PARALLEL_CHUNK)
                            .filter(|&(i, history)| {
                                bodies
                                    .wall(i, w, history.bridge.is_none(), dt)
                                    .is_some_and(|c| law.bridge_pending(c.kin.gap(), history))
                            })
                            .map(|(i, _)| i as u32),
                    );
                }
                let mut update_wall = |i: usize| {
                    let history = &mut wall_history[i];
                    if let Some(c) = bodies.wall(i, w, history.bridge.is_none(), dt) {
                        let mut account = LiquidAccount {
                            free: liquid,
                            share: bridge_share,
                            i,
                            j: None,
                        };
                        law.update_bridge(
                            &c.kin,
                            bodies.material_of(i, None),
                            history,
                            &mut account,
                        );
                    }
                };
                if parallel {
                    bridge_events.iter().for_each(|&i| update_wall(i as usize));
                } else {
                    (0..n).for_each(update_wall);
                }
            }
        }
        // In parallel: each particle range's sums completed in pair order (its owners' sums,
        // then the later chunks' contributions, chunk after chunk), then its wall contacts
        // in particle order ([`super::chunks`]).
        if chunked {
            let PairChunks {
                owner,
                chunks,
                ranges,
                range_len,
                ..
            } = &mut *pair_chunks;
            let (owner, chunks, len) = (&*owner, &*chunks, *range_len);
            force
                .par_chunks_mut(len)
                .zip(torque.par_chunks_mut(len))
                .zip(wall_history.par_chunks_mut(len))
                .zip(ranges.par_iter_mut())
                .enumerate()
                .for_each(|(r, (((force, torque), walls), range))| {
                    let first = r * len;
                    for (o, (f, t)) in force.iter_mut().zip(torque.iter_mut()).enumerate() {
                        let p = first + o;
                        (*f, *t) = match chunks.get(owner[p] as usize) {
                            Some(sums) => (sums.force[p], sums.torque[p]),
                            None => (external.on(p, &position[p]), Vec3::zeros()),
                        };
                    }
                    for sums in chunks {
                        for &(p, f, t) in &sums.deferred[r] {
                            force[p as usize - first] += f;
                            torque[p as usize - first] += t;
                        }
                    }
                    range.start();
                    let Some(w) = &wall else {
                        return;
                    };
                    for (o, history) in walls.iter_mut().enumerate() {
                        let i = first + o;
                        let Some((c, pf)) = bodies.wall_force(law, i, w, history, dt) else {
                            continue;
                        };
                        let wall_ij = (i, None);
                        if let Some(d) = lubrication_damper(implicit_on, wall_ij, &pf, c.kin.normal)
                        {
                            range.dampers.push(d);
                        }
                        let levers = (c.lever_i, c.lever_j);
                        add_contact(force, torque, (o, None), &c.kin.normal, levers, &pf);
                        add_stable(&mut range.stable, &pf, c.kin.reduced_mass);
                    }
                });
            for range in ranges.iter() {
                stable = stable.join(range.stable);
                dampers.extend_from_slice(&range.dampers);
            }
        }
        // Otherwise, wall contacts, each touching only its own history (kept in particle order;
        // accumulated after the pairs).
        wall_results.clear();
        if !chunked && let Some(w) = &wall {
            let contact = |(i, history): (usize, &mut ContactHistory)| {
                let (c, f) = bodies.wall_force(law, i, w, history, dt)?;
                Some((i as u32, result_of(c, f)))
            };
            if parallel {
                wall_results.par_extend(
                    wall_history
                        .par_iter_mut()
                        .enumerate()
                        .with_min_len(PARALLEL_CHUNK)
                        .filter_map(contact),
                );
            } else {
                wall_results.extend(wall_history.iter_mut().enumerate().filter_map(contact));
            }
        }
        // One contact (j = None: the wall) at a time.
        let mut apply =
            |i: usize, j: Option<usize>, r: &mut PairResult, counts: &[u32], loads: &[f64]| {
                if r.force.viscous_normal > 0.0 {
                    if exponential {
                        // Normal: exact decay on m*, scaled down where a particle's lubricated
                        // contacts together would overshoot (Gershgorin load > 1).
                        let mut load = loads[i];
                        let mut m_lim = r.reduced_mass.min(mass[i] / counts[i] as f64);
                        if let Some(j) = j {
                            load = load.max(loads[j]);
                            m_lim = m_lim.min(mass[j] / counts[j] as f64);
                        }
                        let c_n =
                            exponential_damping(r.force.viscous_normal, r.reduced_mass, step_dt)
                                / load.max(1.0);
                        exponential_viscous(r, c_n, 2.0 / 7.0 * m_lim, step_dt);
                    } else if let Some(d) =
                        lubrication_damper(implicit_on, (i, j), &r.force, r.normal)
                    {
                        dampers.push(d);
                    }
                }
                let levers = (r.lever_i, r.lever_j);
                add_contact(force, torque, (i, j), &r.normal, levers, &r.force);
                add_stable(&mut stable, &r.force, r.reduced_mass);
            };
        // The per-contact exponential update (sequential or not) needs every load first.
        if exponential {
            pair_results.clear();
            pair_results.resize(neighbors.pairs.len(), None);
            if parallel {
                neighbors
                    .pairs
                    .par_iter()
                    .zip(pair_history.par_iter_mut())
                    .zip(pair_results.par_iter_mut())
                    .enumerate()
                    .for_each(fill);
            } else {
                neighbors
                    .pairs
                    .iter()
                    .zip(pair_history.iter_mut())
                    .zip(pair_results.iter_mut())
                    .enumerate()
                    .for_each(fill);
            }
            // Lubricated contacts per particle z_i, and the Gershgorin load of the effective
            // dampers on each particle, ℓ_i = Σ (c_eff dt/2)(1/m_i + 1/√(m_i m_j)) (wall:
            // 1/m_i twice); the velocity update of the damper network cannot overshoot
            // while every ℓ_i ≤ 1 (eigenvalues of M⁻¹C_eff dt ≤ 2).
            if exponential {
                viscous_count.clear();
                viscous_count.resize(n, 0);
                viscous_load.clear();
                viscous_load.resize(n, 0.0);
                for (&(i, j), result) in neighbors.pairs.iter().zip(pair_results.iter()) {
                    if let Some(r) = result.filter(|r| r.force.viscous_normal > 0.0) {
                        let (i, j) = (i as usize, j as usize);
                        viscous_count[i] += 1;
                        viscous_count[j] += 1;
                        let half = 0.5
                            * step_dt
                            * exponential_damping(r.force.viscous_normal, r.reduced_mass, step_dt);
                        let cross = 1.0 / (mass[i] * mass[j]).sqrt();
                        viscous_load[i] += half * (1.0 / mass[i] + cross);
                        viscous_load[j] += half * (1.0 / mass[j] + cross);
                    }
                }
                for (i, r) in wall_results.iter() {
                    if r.force.viscous_normal > 0.0 {
                        let i = *i as usize;
                        viscous_count[i] += 1;
                        viscous_load[i] += step_dt
                            * exponential_damping(r.force.viscous_normal, r.reduced_mass, step_dt)
                            / mass[i];
                    }
                }
            }
            for (&(i, j), result) in neighbors.pairs.iter().zip(pair_results.iter_mut()) {
                if let Some(r) = result {
                    apply(i as usize, Some(j as usize), r, viscous_count, viscous_load);
                }
            }
        }
        for (i, r) in wall_results.iter_mut() {
            apply(*i as usize, None, r, viscous_count, viscous_load);
        }
        if implicit_on && !dampers.is_empty() {
            // A failed factorisation (not SPD: cannot happen for m > 0, c ≥ 0) leaves the
            // explicit forces, which the blow-up check then reports.
            if integration == ViscousIntegration::ImplicitGlobalIterative {
                implicit.apply_iterative(
                    force,
                    mass,
                    dampers,
                    step_dt,
                    previous_force,
                    *cg_tolerance,
                );
            } else {
                implicit.apply(force, mass, dampers, step_dt);
            }
        }
        *contact_stable_dt = stable.dt();
    }

    /// Whether the passes run on the rayon pool (results do not depend on it).
    pub(super) fn parallel(&self) -> bool {
        self.neighbors.pairs.len() >= self.parallel_min_pairs && rayon::current_num_threads() > 1
    }
}

/// Adds one contact's force and torques to bodies i and j (`None`: the wall): the force on i
/// and its opposite on j, and [`contact_torques`].
#[inline(always)]
fn add_contact(
    force: &mut [Vec3],
    torque: &mut [Vec3],
    (i, j): (usize, Option<usize>),
    normal: &Vec3,
    levers: (f64, f64),
    pf: &PairForce,
) {
    let (torque_i, torque_j) = contact_torques(normal, levers, pf);
    force[i] += pf.force;
    torque[i] += torque_i;
    if let Some(j) = j {
        force[j] -= pf.force;
        torque[j] += torque_j;
    }
}

/// The torques of one contact on i and on j, every force pass's one expression: each body's
/// lever arm (`levers` = (i's, j's)) times n × F_t, and the rolling torque (−it on j).
#[inline(always)]
fn contact_torques(normal: &Vec3, (lever_i, lever_j): (f64, f64), pf: &PairForce) -> (Vec3, Vec3) {
    let lever = normal.cross(&pf.tangential);
    (
        lever_i * lever + pf.rolling_torque,
        lever_j * lever - pf.rolling_torque,
    )
}

/// The lubrication damper of contact (i, j) (`None`: the wall) for the implicit solve, of
/// coefficient `pf.viscous_normal` along `normal` (`None`: explicit damping, or no viscous
/// force).
#[inline(always)]
fn lubrication_damper(
    implicit: bool,
    (i, j): (usize, Option<usize>),
    pf: &PairForce,
    normal: Vec3,
) -> Option<Damper> {
    (implicit && pf.viscous_normal > 0.0).then(|| Damper {
        i: i as u32,
        j: j.map(|j| j as u32),
        c: pf.viscous_normal,
        normal,
    })
}

/// Candidate-pair count above which the force pass runs on the rayon thread pool.
pub const PARALLEL_MIN_PAIRS: usize = 4096;

/// What the force pass hands to the accumulation pass for one pair.
#[derive(Debug, Clone, Copy)]
pub(super) struct PairResult {
    force: PairForce,
    lever_i: f64,
    lever_j: f64,
    normal: Vec3,
    reduced_mass: f64,
    /// Normal and tangential relative velocity (for the viscous integration) [m/s].
    normal_velocity: f64,
    tangential_velocity: Vec3,
}

/// Items per rayon task in the parallel passes (enough work to amortise a task).
pub(super) const PARALLEL_CHUNK: usize = 512;

/// Kinematics of one contact and the lever arms from each centre to the contact point.
struct ContactGeometry {
    kin: Kinematics,
    lever_i: f64,
    lever_j: f64,
}

/// R* and m* of a candidate pair \[m, kg\] (`material::reduced_radius`/`reduced_mass`, the
/// same bits), formed when the neighbour list is built instead of at every step.
#[derive(Debug, Clone, Copy)]
pub(super) struct Reduced {
    pub radius: f64,
    pub mass: f64,
}

/// Read-only particle arrays and pair materials for building contacts and their forces.
struct Bodies<'a> {
    position: &'a [Vec3],
    velocity: &'a [Vec3],
    angular_velocity: &'a [Vec3],
    radius: &'a [f64],
    mass: &'a [f64],
    material: &'a [u16],
    table: &'a PairTable,
    liquid: &'a Liquid,
    /// R* and m* of each candidate pair, in the pair list's order.
    reduced: &'a [Reduced],
}

impl Bodies<'_> {
    /// The material of the pair (i, j), or of i and the wall (`j = None`).
    #[inline]
    fn material_of(&self, i: usize, j: Option<usize>) -> &PairMaterial {
        match j {
            Some(j) => self
                .table
                .particle_particle(self.material[i], self.material[j]),
            None => self.table.particle_wall(self.material[i]),
        }
    }

    /// The contact of pair (i, j) and its force under `law` (`None` while idle and apart):
    /// the one place a pair force is built, for every path of the force pass.
    #[inline(always)]
    fn pair_force<L: PairLaw>(
        &self,
        law: &L,
        k: usize,
        i: usize,
        j: usize,
        history: &mut ContactHistory,
        dt: f64,
    ) -> Option<(ContactGeometry, PairForce)> {
        let c = self.pair(k, i, j, history.is_idle(), dt)?;
        let f = law.pair(&c.kin, self.material_of(i, Some(j)), self.liquid, history);
        Some((c, f))
    }

    /// The bridge life cycle of pair (i, j) (formation, rupture) with the free liquid and
    /// each body's share; a no-op on a pair without an event, the most of them, whose
    /// kinematics are then not built.
    #[inline(always)]
    fn life_cycle<L: PairLaw>(
        &self,
        law: &L,
        k: usize,
        i: usize,
        j: usize,
        history: &mut ContactHistory,
        (free, share): (&mut [f64], &[f64]),
        dt: f64,
    ) {
        if !law.bridge_pending(self.gap(i, j), history) {
            return;
        }
        if let Some(c) = self.pair(k, i, j, history.bridge.is_none(), dt) {
            let mut account = LiquidAccount {
                free,
                share,
                i,
                j: Some(j),
            };
            law.update_bridge(&c.kin, self.material_of(i, Some(j)), history, &mut account);
        }
    }

    /// The wall contact of particle i and its force under `law` (`None` while idle and apart).
    #[inline(always)]
    fn wall_force<L: PairLaw>(
        &self,
        law: &L,
        i: usize,
        wall: &Wall,
        history: &mut ContactHistory,
        dt: f64,
    ) -> Option<(ContactGeometry, PairForce)> {
        let c = self.wall(i, wall, history.is_idle(), dt)?;
        let f = law.pair(&c.kin, self.material_of(i, None), self.liquid, history);
        Some((c, f))
    }

    /// Surface gap of particles i and j [m], with the arithmetic of [`Self::pair`] (the same
    /// bits as its `kin.gap()`).
    #[inline]
    fn gap(&self, i: usize, j: usize) -> f64 {
        let d = self.position[j] - self.position[i];
        let touch = self.radius[i] + self.radius[j];
        -(touch - d.norm())
    }

    /// Contact of particles i and j; `None` when `idle` and the surfaces are apart. Lever arms
    /// r − δ/2 put the contact point mid-overlap, so a rigid rotation gives v_rel = 0.
    #[inline(always)]
    fn pair(&self, k: usize, i: usize, j: usize, idle: bool, dt: f64) -> Option<ContactGeometry> {
        let d = self.position[j] - self.position[i];
        let touch = self.radius[i] + self.radius[j];
        // Cheap reject of idle pairs clearly apart (margin covers the rounding of √).
        if idle && d.norm_squared() > touch * touch * (1.0 + 1e-12) {
            return None;
        }
        let dist = d.norm();
        let overlap = touch - dist;
        if idle && overlap < 0.0 {
            return None;
        }
        let normal = d / dist;
        let lever_i = self.radius[i] - 0.5 * overlap;
        let lever_j = self.radius[j] - 0.5 * overlap;
        let w = self.angular_velocity;
        Some(ContactGeometry {
            kin: Kinematics {
                normal,
                overlap,
                relative_velocity: self.velocity[i] - self.velocity[j]
                    + (lever_i * w[i] + lever_j * w[j]).cross(&normal),
                relative_angular_velocity: w[i] - w[j],
                reduced_radius: self.reduced[k].radius,
                reduced_mass: self.reduced[k].mass,
                radius_i: self.radius[i],
                radius_j: Some(self.radius[j]),
                dt,
            },
            lever_i,
            lever_j,
        })
    }

    /// Contact of particle i with the wall; `None` when `idle` and apart.
    #[inline(always)]
    fn wall(&self, i: usize, wall: &Wall, idle: bool, dt: f64) -> Option<ContactGeometry> {
        let overlap = self.radius[i] - wall.distance(&self.position[i]);
        if idle && overlap < 0.0 {
            return None;
        }
        let normal = -wall.normal;
        let lever_i = self.radius[i] - overlap;
        Some(ContactGeometry {
            kin: Kinematics {
                normal,
                overlap,
                relative_velocity: self.velocity[i]
                    + (lever_i * self.angular_velocity[i]).cross(&normal),
                relative_angular_velocity: self.angular_velocity[i],
                reduced_radius: self.radius[i],
                reduced_mass: self.mass[i],
                radius_i: self.radius[i],
                radius_j: None,
                dt,
            },
            lever_i,
            lever_j: 0.0,
        })
    }
}

/// Replaces the explicit viscous force −c v (normal and tangential) of one contact by the
/// impulse-limited −c_eff v of [`ViscousIntegration::ExponentialPerContact`]: `c_n` the
/// effective normal coefficient, the tangential one exact decay on the mass `m_t`.
fn exponential_viscous(r: &mut PairResult, c_n: f64, m_t: f64, dt: f64) {
    let pf = &mut r.force;
    let c_t = exponential_damping(pf.viscous_tangential, m_t, dt);
    // The explicit force on i was −c v_n n − c_t v_t.
    let dn = (pf.viscous_normal - c_n) * r.normal_velocity * r.normal;
    let dt_force = (pf.viscous_tangential - c_t) * r.tangential_velocity;
    pf.force += dn + dt_force;
    pf.tangential += dt_force;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::tests::cloud;

    /// Each candidate pair's R* and m*, formed at the rebuild, are the per-step formulas' bits,
    /// and a rebuild asked for after a radius and a mass change by hand forms them again.
    #[test]
    fn reduced_radius_and_mass_follow_the_pair_list() {
        let mut sim = cloud(LawKind::WetHertzBridge);
        let check = |sim: &Simulation| {
            let p = &sim.particles;
            assert_eq!(sim.pair_reduced.len(), sim.neighbors.pairs.len());
            assert!(!sim.pair_reduced.is_empty());
            for (&(i, j), r) in sim.neighbors.pairs.iter().zip(&sim.pair_reduced) {
                let (i, j) = (i as usize, j as usize);
                let radius = reduced_radius(p.radius[i], Some(p.radius[j]));
                assert_eq!(r.radius.to_bits(), radius.to_bits(), "{i} {j}");
                assert_eq!(
                    r.mass.to_bits(),
                    reduced_mass(p.mass[i], Some(p.mass[j])).to_bits()
                );
            }
        };
        sim.evaluate_forces(false);
        check(&sim);
        sim.particles.radius[0] *= 1.01;
        sim.particles.mass[0] *= 1.03;
        sim.invalidate_neighbors();
        sim.evaluate_forces(false);
        check(&sim);
    }

    /// The bridge pass skips pairs by `Bodies::gap`; it must be the kinematics' gap bit for
    /// bit, or an event could be missed or delayed.
    #[test]
    fn gap_is_the_pair_kinematics_gap() {
        let sim = cloud(LawKind::WetHertzBridge);
        let p = &sim.particles;
        let n = p.len();
        let all: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect();
        let reduced: Vec<Reduced> = all
            .iter()
            .map(|&(i, j)| Reduced {
                radius: reduced_radius(p.radius[i], Some(p.radius[j])),
                mass: reduced_mass(p.mass[i], Some(p.mass[j])),
            })
            .collect();
        let bodies = Bodies {
            position: &p.position,
            velocity: &p.velocity,
            angular_velocity: &p.angular_velocity,
            radius: &p.radius,
            mass: &p.mass,
            material: &p.material,
            table: &sim.table,
            liquid: &sim.config.materials.liquid,
            reduced: &reduced,
        };
        for (k, &(i, j)) in all.iter().enumerate() {
            let c = bodies.pair(k, i, j, false, 1e-10).unwrap();
            assert_eq!(bodies.gap(i, j).to_bits(), c.kin.gap().to_bits(), "{i} {j}");
        }
    }
}
