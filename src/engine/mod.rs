//! The DEM engine: spheres and an optional flat wall, velocity Verlet with rotation at a
//! fixed time step, a Verlet neighbour list, and the scene's contact law.
//!
//! Determinism: pairs are visited in (i, j) order of the sorted neighbour list, then the wall
//! contacts in particle order, and forces are accumulated in that fixed order, so results do
//! not depend on how the list was built or on thread count.
//!
//! Velocity-dependent forces (damping, lubrication, friction) see the half-step velocity
//! v(t + dt/2), as in LAMMPS and LIGGGHTS.
//!
//! ```
//! use capdem::contact::LawKind;
//! use capdem::engine::{ExternalForce, SimConfig, Simulation, Wall};
//! use capdem::state::{Particles, Vec3};
//!
//! let mut particles = Particles::default();
//! particles.push(Vec3::new(0.0, 0.0, 11.05e-6), 11e-6, 2500.0, 0); // position [m], radius, density, material
//! particles.velocity[0] = Vec3::new(0.0, 0.0, -0.1); // [m/s]
//! let mut config = SimConfig::new(LawKind::DryJkr, 1e-10); // Table 3:1 materials, dt [s]
//! config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
//! let mut sim = Simulation::new(config, particles).unwrap();
//! sim.set_external_force(ExternalForce::None);
//! sim.run(20_000).unwrap(); // a typed error names particle, contact and a stable dt on blow-up
//! assert_eq!(sim.bonds().len(), 1); // captured by the wall: one attached JKR contact
//! assert!(sim.kinetic_energy() < 0.01 * 0.5 * sim.particles.mass[0] * 0.1f64.powi(2));
//! ```

mod chunks;
mod forces;
pub mod order;
mod range;
#[cfg(test)]
mod same_bits;
pub mod scenes;
mod stability;
mod types;

pub mod viscous;

pub use forces::PARALLEL_MIN_PAIRS;
use forces::{PARALLEL_CHUNK, PairResult, Reduced};
use stability::particle_fine;
pub use types::*;

pub use viscous::ViscousIntegration;
use viscous::{Damper, ImplicitSolver, exponential_damping};

use crate::contact::{
    ContactHistory, Conventions, Kinematics, LawKind, LawVisitor, LiquidAccount, PairLaw,
    PendularBridge, dispatch,
};
use crate::error::{InputError, check};
use crate::material::{Materials, PairMaterial, PairTable, reduced_mass, reduced_radius};
use crate::neighbors::NeighborList;
use crate::state::{Particles, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use thiserror::Error;

/// A DEM simulation: particles, materials, wall, contact law, contact and bridge history,
/// time and time step.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The particles. After changing positions or velocities by hand, call
    /// [`Simulation::evaluate_forces`] (with `false`) before stepping again; after changing
    /// radii, masses or free liquid, call [`Simulation::invalidate_neighbors`] first.
    pub particles: Particles,
    config: SimConfig,
    table: PairTable,
    time: f64,
    steps: u64,
    neighbors: NeighborList,
    /// History of `neighbors.pairs[k]`, same index.
    pair_history: Vec<ContactHistory>,
    /// R* and m* of `neighbors.pairs[k]`, same index (formed at each rebuild, not per step).
    pair_reduced: Vec<Reduced>,
    /// Force pass results of `neighbors.pairs[k]` (a reused buffer).
    pair_results: Vec<Option<PairResult>>,
    /// The cut of the pair list for the parallel force pass, and each chunk's sums (rebuilt
    /// after the neighbour list, when that path runs).
    pair_chunks: chunks::PairChunks,
    /// Pairs whose bridge forms or ruptures this pass (a reused buffer).
    bridge_events: Vec<u32>,
    /// History of each particle's wall contact.
    wall_history: Vec<ContactHistory>,
    bridge_share: Vec<f64>,
    external: ExternalForce,
    max_speed: f64,
    /// Smallest per-contact stable-dt estimate of the last force evaluation [s].
    contact_stable_dt: f64,
    /// Non-idle contacts that fell out of the neighbour list (must stay 0).
    lost_contacts: u64,
    /// The interaction range must be recomputed (radii or liquid shares changed).
    range_stale: bool,
    /// Candidate pairs above which the force pass runs in parallel.
    parallel_min_pairs: usize,
    /// Force passes that took the parallel path (not saved: a run's diagnostic).
    parallel_passes: u64,
    /// Time integration of the viscous damping.
    viscous_integration: ViscousIntegration,
    /// Sparse solver of [`ViscousIntegration::ImplicitGlobal`].
    implicit: ImplicitSolver,
    /// Reused buffers: wall-contact results, lubricated contacts per particle, dampers.
    wall_results: Vec<(u32, PairResult)>,
    viscous_count: Vec<u32>,
    viscous_load: Vec<f64>,
    dampers: Vec<Damper>,
    /// The forces of the previous pass: the conjugate gradients' warm start (they hold
    /// m Δv/dt of the last implicit solve, and are checkpointed with the state).
    previous_force: Vec<Vec3>,
    /// Relative residual of [`ViscousIntegration::ImplicitGlobalIterative`].
    cg_tolerance: f64,
}

/// Default speed above which a particle counts as runaway [m/s] (impacts are ≤ 5.2 m/s).
pub const DEFAULT_MAX_SPEED: f64 = 100.0;

impl Simulation {
    /// Checks the input and sets up. Each particle's free liquid at this moment is its
    /// initial surface liquid; it gives `materials.liquid.bridge_share` of it to each bridge.
    pub fn new(config: SimConfig, particles: Particles) -> Result<Self, InputError> {
        let mut sim = Self::build(config, particles)?;
        sim.evaluate_forces(false);
        Ok(sim)
    }

    /// Checks the input and sets up, without evaluating forces.
    fn build(config: SimConfig, particles: Particles) -> Result<Self, InputError> {
        config.materials.validate()?;
        check("time_step", config.time_step, "(0, inf) s", |v| v > 0.0)?;
        let config = SimConfig {
            wall: match config.wall {
                Some(w) => Some(Wall::new(w.point, w.normal)?),
                None => None,
            },
            ..config
        };
        let n = check_particles(&particles, &config.materials)?;
        let share = config.materials.liquid.bridge_share;
        let bridge_share = particles.liquid.iter().map(|l| share * l).collect();
        let sim = Simulation {
            table: PairTable::new(&config.materials),
            config,
            time: 0.0,
            steps: 0,
            neighbors: NeighborList::default(),
            pair_history: Vec::new(),
            pair_reduced: Vec::new(),
            pair_results: Vec::new(),
            pair_chunks: chunks::PairChunks::default(),
            bridge_events: Vec::new(),
            wall_history: vec![ContactHistory::default(); n],
            bridge_share,
            external: ExternalForce::None,
            max_speed: DEFAULT_MAX_SPEED,
            contact_stable_dt: f64::INFINITY,
            lost_contacts: 0,
            range_stale: true,
            parallel_min_pairs: PARALLEL_MIN_PAIRS,
            parallel_passes: 0,
            viscous_integration: ViscousIntegration::Explicit,
            implicit: ImplicitSolver::default(),
            wall_results: Vec::new(),
            viscous_count: Vec::new(),
            viscous_load: Vec::new(),
            dampers: Vec::new(),
            previous_force: Vec::new(),
            cg_tolerance: viscous::CG_TOLERANCE,
            particles,
        };
        Ok(sim)
    }

    /// Restores a checkpoint taken with [`Simulation::state`]. Forces and torques come from
    /// the checkpoint (they were computed with half-step velocities), so a restored run
    /// continues bit for bit like the uninterrupted one.
    pub fn restore(config: SimConfig, state: SimulationState) -> Result<Self, InputError> {
        state.check_ids()?;
        let mut sim = Simulation::build(config, state.particles)?;
        sim.time = state.time;
        sim.steps = state.steps;
        sim.bridge_share = state.bridge_share;
        sim.external = state.external;
        sim.rebuild_neighbors();
        for (id, h) in state.contacts {
            match id {
                ContactId::Wall(i) => sim.wall_history[i as usize] = h,
                ContactId::Pair(i, j) => match sim.neighbors.pairs.binary_search(&(i, j)) {
                    Ok(k) => sim.pair_history[k] = h,
                    Err(_) => {
                        return Err(InputError::Malformed {
                            field: format!("contacts[{i}, {j}]"),
                            message: "contact history of a pair out of interaction range".into(),
                        });
                    }
                },
            }
        }
        Ok(sim)
    }

    /// The dynamic state, for a checkpoint.
    pub fn state(&self) -> SimulationState {
        SimulationState {
            particles: self.particles.clone(),
            time: self.time,
            steps: self.steps,
            bridge_share: self.bridge_share.clone(),
            contacts: self.contacts().map(|(id, h)| (id, *h)).collect(),
            external: self.external.clone(),
        }
    }

    /// The configuration it runs with (materials, wall, law, time step, conventions).
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    /// The contact law of the scene.
    pub fn law(&self) -> LawKind {
        self.config.law
    }
    /// The flat wall, if the scene has one.
    pub fn wall(&self) -> Option<&Wall> {
        self.config.wall.as_ref()
    }
    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Time step \[s\].
    pub fn time_step(&self) -> f64 {
        self.config.time_step
    }
    /// Changes the time step (must be > 0) \[s\].
    pub fn set_time_step(&mut self, dt: f64) -> Result<(), InputError> {
        self.config.time_step = check("time_step", dt, "(0, inf) s", |v| v > 0.0)?;
        Ok(())
    }
    /// Sets the per-particle external force.
    pub fn set_external_force(&mut self, external: ExternalForce) {
        self.external = external;
    }
    /// Speed above which [`Simulation::step`] reports a blow-up [m/s].
    pub fn set_max_speed(&mut self, max_speed: f64) {
        self.max_speed = max_speed;
    }
    /// Liquid each particle gives to one bridge \[m³\].
    pub fn bridge_share(&self) -> &[f64] {
        &self.bridge_share
    }
    /// Candidate-pair count above which the force pass runs on the rayon pool (default
    /// [`PARALLEL_MIN_PAIRS`]); results do not depend on it.
    pub fn set_parallel_min_pairs(&mut self, pairs: usize) {
        self.parallel_min_pairs = pairs;
    }

    /// Chooses how the viscous damping is integrated (default explicit) and re-evaluates
    /// the forces at the current state with it.
    pub fn set_viscous_integration(&mut self, integration: ViscousIntegration) {
        self.viscous_integration = integration;
        self.evaluate_forces(false);
    }
    /// Sets the treatment without evaluating forces: for a state restored from a checkpoint
    /// whose forces were computed with it (re-evaluating would change the JKR warm starts
    /// and the half-step forces, and a resumed run would no longer be bit-identical).
    pub fn restore_viscous_integration(&mut self, integration: ViscousIntegration) {
        self.viscous_integration = integration;
    }
    /// How the viscous damping is integrated.
    pub fn viscous_integration(&self) -> ViscousIntegration {
        self.viscous_integration
    }
    /// Relative residual at which the conjugate gradients stop (default
    /// [`viscous::CG_TOLERANCE`]; paper/performance.md measures the error against it).
    /// Takes effect at the next force evaluation.
    pub fn set_cg_tolerance(&mut self, tolerance: f64) -> Result<(), InputError> {
        self.cg_tolerance = viscous::check_cg_tolerance("--cg-tolerance", tolerance)?;
        Ok(())
    }
    /// Relative residual at which the conjugate gradients stop.
    pub fn cg_tolerance(&self) -> f64 {
        self.cg_tolerance
    }
    /// The conjugate gradients' memory between steps (see `ImplicitSolver::memory`): part
    /// of the state a resumed implicit run needs, beside [`Self::state`].
    pub fn cg_memory(&self) -> &[Vec3] {
        self.implicit.memory()
    }

    /// Restores [`Self::cg_memory`] (from a checkpoint, which `impact::run`'s
    /// `validate_checkpoint` has checked: empty or one finite vector a particle).
    pub fn set_cg_memory(&mut self, memory: &[Vec3]) {
        self.implicit.set_memory(memory);
    }

    /// Conjugate-gradient iterations and solves so far.
    pub fn cg_iterations(&self) -> (u64, u64) {
        (self.implicit.iterations, self.implicit.solves)
    }
    /// Candidate pairs of the current neighbour list.
    pub fn candidate_pairs(&self) -> usize {
        self.neighbors.pairs.len()
    }
    /// Sparse factorisations of the implicit viscous solve so far: (symbolic, numeric).
    pub fn implicit_factorisations(&self) -> (u64, u64) {
        (self.implicit.symbolic_builds, self.implicit.solves)
    }

    /// Forces a neighbour-list rebuild, with a fresh interaction range, at the next force
    /// evaluation: call it after changing radii, masses or free liquid by hand.
    pub fn invalidate_neighbors(&mut self) {
        self.range_stale = true;
    }

    /// Non-idle contacts lost by the neighbour list (a bug if ever > 0).
    pub fn lost_contacts(&self) -> u64 {
        self.lost_contacts
    }
    /// Force passes so far that ran on the parallel path (paper/reliability.md, Threads:
    /// the thread test checks that it ran).
    pub fn parallel_passes(&self) -> u64 {
        self.parallel_passes
    }
    /// Neighbour-list builds so far.
    pub fn neighbor_builds(&self) -> u64 {
        self.neighbors.builds
    }

    /// Gives every particle free surface liquid α_s·V_p (`liquid_content` = α_s, a fraction of
    /// particle volume) and resets its bridge share, then re-evaluates forces (bridges of
    /// touching pairs form now). Refused while bridges exist.
    pub fn set_liquid_content(&mut self, liquid_content: f64) -> Result<(), InputError> {
        check("liquid_content", liquid_content, "[0, inf)", |v| v >= 0.0)?;
        if self.contacts().any(|(_, h)| h.bridge.is_some()) {
            return Err(InputError::Malformed {
                field: "liquid_content".into(),
                message: "cannot be changed while liquid bridges exist".into(),
            });
        }
        let share = self.config.materials.liquid.bridge_share;
        for i in 0..self.particles.len() {
            let v = liquid_content * 4.0 / 3.0 * PI * self.particles.radius[i].powi(3);
            self.particles.liquid[i] = v;
            self.bridge_share[i] = share * v;
        }
        self.range_stale = true;
        self.evaluate_forces(false);
        Ok(())
    }

    /// Every non-idle contact: pairs in (i, j) order, then wall contacts.
    pub fn contacts(&self) -> impl Iterator<Item = (ContactId, &ContactHistory)> {
        let pairs = self
            .neighbors
            .pairs
            .iter()
            .zip(&self.pair_history)
            .filter(|(_, h)| !h.is_idle())
            .map(|(&(i, j), h)| (ContactId::Pair(i, j), h));
        let walls = self
            .wall_history
            .iter()
            .enumerate()
            .filter(|(_, h)| !h.is_idle())
            .map(|(i, h)| (ContactId::Wall(i as u32), h));
        pairs.chain(walls)
    }

    /// History of the contact between particles i and j (either order), if it is not idle.
    pub fn pair_history(&self, i: usize, j: usize) -> Option<&ContactHistory> {
        let key = (i.min(j) as u32, i.max(j) as u32);
        let k = self.neighbors.pairs.binary_search(&key).ok()?;
        Some(&self.pair_history[k]).filter(|h| !h.is_idle())
    }

    /// History of particle i's wall contact, if it is not idle.
    pub fn wall_history(&self, i: usize) -> Option<&ContactHistory> {
        self.wall_history.get(i).filter(|h| !h.is_idle())
    }

    /// Current bonds: attached JKR contacts (adhesive laws) and liquid bridges.
    pub fn bonds(&self) -> Vec<Bond> {
        let adhesive = self.config.law.adhesive();
        self.contacts()
            .filter_map(|(id, h)| {
                if let Some(b) = h.bridge {
                    Some(Bond {
                        contact: id,
                        kind: BondMechanism::LiquidBridge { volume: b.volume },
                    })
                } else if adhesive && h.attached {
                    Some(Bond {
                        contact: id,
                        kind: BondMechanism::Jkr,
                    })
                } else {
                    None
                }
            })
            .collect()
    }

    /// Material parameters of a contact's pair (E*, G*, W, θ, e, μ, μ_r).
    pub fn pair_material(&self, contact: ContactId) -> &PairMaterial {
        let m = &self.particles.material;
        match contact {
            ContactId::Pair(i, j) => self.table.particle_particle(m[i as usize], m[j as usize]),
            ContactId::Wall(i) => self.table.particle_wall(m[i as usize]),
        }
    }

    /// Reduced radius R* of a contact (wall: R_i) \[m\].
    pub fn contact_reduced_radius(&self, contact: ContactId) -> f64 {
        let r = &self.particles.radius;
        match contact {
            ContactId::Pair(i, j) => reduced_radius(r[i as usize], Some(r[j as usize])),
            ContactId::Wall(i) => r[i as usize],
        }
    }

    /// Particle–particle bonds of each particle (attached JKR contacts or liquid bridges;
    /// wall bonds not counted).
    pub fn coordination_numbers(&self) -> Vec<u32> {
        let mut z = vec![0u32; self.particles.len()];
        for b in self.bonds() {
            if let ContactId::Pair(i, j) = b.contact {
                z[i as usize] += 1;
                z[j as usize] += 1;
            }
        }
        z
    }

    /// Kinetic energy, translational plus rotational \[J\].
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|i| {
                0.5 * p.mass[i] * p.velocity[i].norm_squared()
                    + 0.5 * p.inertia(i) * p.angular_velocity[i].norm_squared()
            })
            .sum()
    }

    /// Total liquid: free on particles plus held in bridges \[m³\].
    pub fn total_liquid(&self) -> f64 {
        let free: f64 = self.particles.liquid.iter().sum();
        let bridged: f64 = self
            .contacts()
            .filter_map(|(_, h)| h.bridge.map(|b| b.volume))
            .sum();
        free + bridged
    }

    /// One velocity-Verlet step with rotation; checks for a blow-up afterwards.
    pub fn step(&mut self) -> Result<(), SimulationError> {
        let dt = self.config.time_step;
        self.kick(0.5 * dt, Some(dt), false);
        self.evaluate_forces(true);
        let bad = self.kick(0.5 * dt, None, true);
        self.time += dt;
        self.steps += 1;
        match bad {
            None => Ok(()),
            Some(i) => Err(self.blow_up(i)),
        }
    }

    /// `n` steps; stops at the first blow-up. Called from outside the rayon pool with
    /// several threads, the steps run on a pool thread: the calling thread would otherwise
    /// run the sequential parts beside the pool's idle threads, one thread more than cores.
    pub fn run(&mut self, n: u64) -> Result<(), SimulationError> {
        let steps = |sim: &mut Self| (0..n).try_for_each(|_| sim.step());
        if rayon::current_thread_index().is_none() && self.parallel() {
            rayon::scope(|_| steps(self))
        } else {
            steps(self)
        }
    }

    /// Half kick by `h` of every particle, then (with `drift`) the drift x += v·drift, one
    /// particle at a time (each reads only its own force: the same bits as pass after pass).
    /// With `check`, returns the first particle that is not fine ([`particle_fine`]).
    fn kick(&mut self, h: f64, drift: Option<f64>, check: bool) -> Option<usize> {
        use rayon::prelude::*;
        let parallel = self.parallel();
        let max_speed = self.max_speed;
        let Particles {
            position,
            velocity,
            angular_velocity,
            force,
            torque,
            radius,
            mass,
            ..
        } = &mut self.particles;
        type Body<'a> = ((&'a mut Vec3, &'a mut Vec3), &'a mut Vec3);
        let one = |(i, ((x, v), w)): (usize, Body)| {
            let inv_m = 1.0 / mass[i];
            let inv_i = 1.0 / crate::state::sphere_inertia(mass[i], radius[i]);
            *v += force[i] * (inv_m * h);
            *w += torque[i] * (inv_i * h);
            if let Some(dt) = drift {
                *x += *v * dt;
            }
            (check && !particle_fine(x, v, w, max_speed)).then_some(i)
        };
        if parallel {
            position
                .par_iter_mut()
                .zip(velocity.par_iter_mut())
                .zip(angular_velocity.par_iter_mut())
                .enumerate()
                .with_min_len(PARALLEL_CHUNK)
                .filter_map(one)
                .min()
        } else {
            position
                .iter_mut()
                .zip(velocity.iter_mut())
                .zip(angular_velocity.iter_mut())
                .enumerate()
                .filter_map(one)
                .min()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A compressed, shaken polydisperse wet cloud above a wall: 27 particles, 11–44 µm.
    pub(super) fn cloud(law: LawKind) -> Simulation {
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut p = Particles::default();
        for k in 0..27 {
            let (a, b, c) = ((k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64);
            let r = 11e-6 + 33e-6 * rnd();
            let x = Vec3::new(a, b, c) * 70e-6 + Vec3::new(rnd(), rnd(), rnd()) * 4e-6;
            p.push(x + Vec3::new(0.0, 0.0, 60e-6), r, 2500.0, 0);
            // Towards the cloud's centre, plus noise, and some spin.
            let centre = Vec3::new(70e-6, 70e-6, 130e-6);
            p.velocity[k] = (centre - p.position[k]) * 2e4
                + Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.2;
            p.angular_velocity[k] = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 1e4;
        }
        let mut config = SimConfig::new(law, 2e-10);
        config.wall = Some(Wall {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        });
        let mut sim = Simulation::new(config, p).unwrap();
        sim.set_liquid_content(0.01).unwrap();
        sim
    }

    fn digest(sim: &Simulation) -> Vec<u64> {
        let p = &sim.particles;
        p.position
            .iter()
            .chain(&p.velocity)
            .chain(&p.angular_velocity)
            .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .chain(p.liquid.iter().map(|l| l.to_bits()))
            .collect()
    }

    #[test]
    fn wet_cloud_conserves_liquid_keeps_contacts_and_is_deterministic() {
        let mut a = cloud(LawKind::WetHertzBridge);
        let total = a.total_liquid();
        let mut max_bonds = 0;
        for _ in 0..40 {
            a.run(500).unwrap();
            max_bonds = max_bonds.max(a.bonds().len());
        }
        assert!(
            max_bonds >= 10,
            "the cloud should form bridges, got {max_bonds}"
        );
        assert!(a.neighbor_builds() > 1);
        assert_eq!(a.lost_contacts(), 0);
        // Round-off of sums over 27 particles and their bridges.
        assert!((a.total_liquid() - total).abs() <= 64.0 * f64::EPSILON * total);
        assert!(a.particles.liquid.iter().all(|&l| l >= 0.0));
        let mut b = cloud(LawKind::WetHertzBridge);
        b.run(20_000).unwrap();
        assert_eq!(digest(&a), digest(&b));
    }

    #[test]
    fn momentum_is_conserved_without_wall_and_external_force() {
        for law in LawKind::ALL {
            let mut sim = cloud(law);
            sim.config.wall = None;
            sim.evaluate_forces(false);
            let momentum = |s: &Simulation| -> Vec3 {
                (0..s.particles.len())
                    .map(|i| s.particles.mass[i] * s.particles.velocity[i])
                    .sum()
            };
            let scale: f64 = (0..sim.particles.len())
                .map(|i| sim.particles.mass[i] * sim.particles.velocity[i].norm())
                .sum();
            let p0 = momentum(&sim);
            sim.run(5000).unwrap();
            assert!(sim.contacts().count() > 0, "{law:?}: no contacts");
            // Pair forces are applied as ±F: momentum changes by round-off only.
            assert!(
                (momentum(&sim) - p0).norm() <= 1e-12 * scale,
                "{law:?}: momentum drift {:e}",
                (momentum(&sim) - p0).norm() / scale
            );
        }
    }

    #[test]
    fn checkpoint_round_trip_continues_bit_for_bit() {
        for law in [LawKind::DryJkr, LawKind::WetHertzBridge] {
            let mut straight = cloud(law);
            straight.run(6000).unwrap();
            let mut first = cloud(law);
            first.run(3000).unwrap();
            let state = first.state();
            let mut resumed = Simulation::restore(first.config().clone(), state).unwrap();
            resumed.run(3000).unwrap();
            assert_eq!(digest(&straight), digest(&resumed), "{law:?}");
            assert_eq!(straight.bonds(), resumed.bonds());
        }
    }

    #[test]
    fn state_serialises_to_json() {
        let mut sim = cloud(LawKind::WetHertzBridge);
        sim.run(2000).unwrap();
        let state = sim.state();
        assert!(state.contacts.iter().any(|(_, h)| h.bridge.is_some()));
        let json = serde_json::to_string(&state).unwrap();
        let back: SimulationState = serde_json::from_str(&json).unwrap();
        // serde_json without its `float_roundtrip` feature may parse a float 1 ulp off.
        assert_eq!(back.contacts.len(), state.contacts.len());
        assert_eq!(back.steps, state.steps);
        for (a, b) in back
            .particles
            .position
            .iter()
            .zip(&state.particles.position)
        {
            assert!((a - b).norm() <= 1e-15 * b.norm());
        }
    }

    #[test]
    fn blow_up_names_particle_contact_and_stable_dt() {
        // A wet 11 µm pair just above the lubrication limit 2m*/c ≈ 1.34 ns: the velocity
        // alternation grows ×1.2 a step (it saturates below 1 m/s once the gap opens, so the
        // runaway limit is lowered to catch it).
        let mut p = Particles::default();
        p.push(Vec3::zeros(), 11e-6, 2500.0, 0);
        p.push(Vec3::new(22e-6, 0.0, 0.0), 11e-6, 2500.0, 0);
        let mut sim = Simulation::new(SimConfig::new(LawKind::WetHertzBridge, 1.5e-9), p).unwrap();
        sim.set_liquid_content(0.01).unwrap();
        sim.set_max_speed(1.0);
        let err = sim.run(10_000).unwrap_err();
        let SimulationError::BlowUp {
            particle,
            contact,
            stable_time_step,
            ..
        } = &err;
        assert!(*particle < 2);
        assert_eq!(contact.0, Some(ContactId::Pair(0, 1)));
        assert!(
            *stable_time_step > 1.2e-9 && *stable_time_step < 1.4e-9,
            "{err}"
        );
        let text = err.to_string();
        assert!(
            text.contains("particles 0–1") && text.contains("stable time step"),
            "{text}"
        );
    }

    #[test]
    fn results_do_not_depend_on_thread_count() {
        for integration in ViscousIntegration::ALL {
            thread_count_independent(LawKind::WetHertzBridge, integration, false);
        }
    }

    /// The neighbour list only names candidates: rebuilding it before every step (more
    /// often, and with other idle pairs listed, than the skin needs) gives the same bits.
    /// The skin can therefore be chosen for speed alone (paper/performance.md §7).
    #[test]
    fn results_do_not_depend_on_neighbour_rebuilds() {
        for law in [LawKind::DryJkr, LawKind::WetHertzBridge] {
            let run = |every_step: bool| {
                let mut sim = cloud(law);
                for _ in 0..3000 {
                    if every_step {
                        sim.invalidate_neighbors();
                    }
                    sim.step().unwrap();
                }
                (sim.neighbor_builds(), digest(&sim))
            };
            let (builds, skin) = run(false);
            let (rebuilds, every) = run(true);
            assert!(
                rebuilds >= 3000 && rebuilds > 10 * builds,
                "{builds} {rebuilds}"
            );
            assert_eq!(skin, every, "{law:?}");
        }
    }

    /// The same on the wall (wall contacts and wall bridges, their events found in
    /// parallel), dry and wet.
    #[test]
    fn results_do_not_depend_on_thread_count_on_the_wall() {
        for law in [LawKind::DryJkr, LawKind::WetHertzBridge] {
            thread_count_independent(law, ViscousIntegration::Explicit, true);
        }
        thread_count_independent(
            LawKind::WetHertzBridge,
            ViscousIntegration::ImplicitGlobalIterative,
            true,
        );
    }

    /// Bridges forming and rupturing, between particles and on the wall, found in
    /// parallel and applied in order: the same bits as the sequential pass.
    #[test]
    fn bridge_events_do_not_depend_on_thread_count() {
        // Groups 200 µm apart along x: pairs closing (formation), pairs separating from
        // 50 nm overlap (rupture), particles falling onto the wall and leaving it.
        let mut p = Particles::default();
        let (mut closing, mut separating) = (Vec::new(), Vec::new());
        let (mut falling, mut leaving) = (Vec::new(), Vec::new());
        for g in 0..8 {
            let x = g as f64 * 200e-6;
            let (r1, r2) = (15e-6 + g as f64 * 1e-6, 20e-6);
            let z = 100e-6;
            let gap = 0.2e-6 * (g + 1) as f64;
            let a = p.len();
            p.push(Vec3::new(x, 0.0, z), r1, 2500.0, 0);
            p.push(Vec3::new(x + r1 + r2 + gap, 0.0, z), r2, 2500.0, 0);
            p.velocity[a] = Vec3::new(1.0, 0.0, 0.0);
            p.velocity[a + 1] = Vec3::new(-1.0, 0.0, 0.0);
            closing.push((a, a + 1));
            let b = p.len();
            p.push(Vec3::new(x, 300e-6, z), r1, 2500.0, 0);
            p.push(Vec3::new(x + r1 + r2 - 50e-9, 300e-6, z), r2, 2500.0, 0);
            p.velocity[b] = Vec3::new(-3.0, 0.0, 0.0);
            p.velocity[b + 1] = Vec3::new(3.0, 0.0, 0.0);
            separating.push((b, b + 1));
            let c = p.len();
            p.push(Vec3::new(x, 600e-6, r1 + gap), r1, 2500.0, 0);
            p.velocity[c] = Vec3::new(0.0, 0.0, -1.0);
            p.push(Vec3::new(x, 900e-6, r1 - 50e-9), r1, 2500.0, 0);
            p.velocity[c + 1] = Vec3::new(0.0, 0.0, 5.0);
            falling.push(c);
            leaving.push(c + 1);
        }
        let run = |threads: usize| {
            let mut config = SimConfig::new(LawKind::WetHertzBridge, 2e-10);
            config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
            // Water's viscosity: the lubrication would stop the separating pairs otherwise.
            config.materials.liquid.viscosity = 1e-3;
            let mut sim = Simulation::new(config, p.clone()).unwrap();
            sim.set_liquid_content(0.01).unwrap();
            sim.evaluate_forces(false);
            sim.set_parallel_min_pairs(0);
            let bridged = |sim: &Simulation, &(i, j): &(usize, usize)| {
                sim.pair_history(i, j).is_some_and(|h| h.bridge.is_some())
            };
            let on_wall = |sim: &Simulation, k: usize| {
                sim.wall_history(k).is_some_and(|h| h.bridge.is_some())
            };
            assert!(separating.iter().all(|ij| bridged(&sim, ij)));
            assert!(!closing.iter().any(|ij| bridged(&sim, ij)));
            assert!(leaving.iter().all(|&k| on_wall(&sim, k)));
            assert!(!falling.iter().any(|&k| on_wall(&sim, k)));
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| sim.run(20_000).unwrap());
            assert!(closing.iter().all(|ij| bridged(&sim, ij)), "formed");
            assert!(!separating.iter().any(|ij| bridged(&sim, ij)), "ruptured");
            assert!(
                falling.iter().all(|&k| on_wall(&sim, k)),
                "formed on the wall"
            );
            assert!(!leaving.iter().any(|&k| on_wall(&sim, k)), "left the wall");
            digest(&sim)
        };
        let serial = run(1);
        assert_eq!(serial, run(2));
        assert_eq!(serial, run(3));
    }

    fn thread_count_independent(law: LawKind, integration: ViscousIntegration, on_wall: bool) {
        // On the wall: the first 9 particles there, then (the cloud mirrored in z) the last
        // 9, whose sums take contributions from several chunks of the pair list before
        // their wall contacts.
        for last in if on_wall {
            vec![false, true]
        } else {
            vec![false]
        } {
            thread_count_independent_with(law, integration, on_wall, last);
        }
    }

    fn thread_count_independent_with(
        law: LawKind,
        integration: ViscousIntegration,
        on_wall: bool,
        last: bool,
    ) {
        let run = |threads: Option<usize>| {
            let mut sim = cloud(law);
            if on_wall {
                // The bottom layer 50 nm into the wall, everything moving at it at 1 m/s.
                let p = &mut sim.particles;
                let n = p.len();
                for k in 0..n {
                    if last {
                        p.position[k].z = 264e-6 - p.position[k].z;
                        p.velocity[k].z = -p.velocity[k].z;
                    }
                    if (last && k >= n - 9) || (!last && k < 9) {
                        p.position[k].z = p.radius[k] - 50e-9;
                    }
                    p.velocity[k].z -= 1.0;
                }
                sim.evaluate_forces(false);
            }
            sim.set_viscous_integration(integration);
            match threads {
                None => sim.set_parallel_min_pairs(usize::MAX),
                Some(_) => sim.set_parallel_min_pairs(0),
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads.unwrap_or(1))
                .build()
                .unwrap();
            let mut most_on_wall = 0;
            for _ in 0..40 {
                pool.install(|| sim.run(100).unwrap());
                let on = sim
                    .contacts()
                    .filter(|(id, _)| matches!(id, ContactId::Wall(_)));
                most_on_wall = most_on_wall.max(on.count());
            }
            assert!(!sim.bonds().is_empty());
            assert!(
                !on_wall || most_on_wall >= 5,
                "{law:?}: {most_on_wall} on the wall"
            );
            digest(&sim)
        };
        let serial = run(None);
        // Two threads and more: the pair list cut in as many chunks.
        for threads in [1, 2, 3, 5] {
            assert_eq!(
                serial,
                run(Some(threads)),
                "{law:?} {integration:?} {threads} threads, last {last}"
            );
        }
    }

    #[test]
    fn external_force_toward_point() {
        let mut p = Particles::default();
        p.push(Vec3::new(1e-4, 0.0, 0.0), 11e-6, 2500.0, 0);
        let mut sim = Simulation::new(SimConfig::new(LawKind::DryJkr, 1e-9), p).unwrap();
        sim.set_external_force(ExternalForce::TowardPoint {
            centre: Vec3::zeros(),
            magnitude: vec![1e-6],
        });
        sim.evaluate_forces(false);
        assert_eq!(sim.particles.force[0], Vec3::new(-1e-6, 0.0, 0.0));
    }
}
