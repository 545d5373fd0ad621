#![allow(missing_docs)]
#![allow(rustdoc::broken_intra_doc_links)]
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

#[cfg(test)]
mod same_bits;
pub mod scenes;
pub mod verify;
pub mod viscous;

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

/// A flat wall: the plane through `point` with unit `normal` pointing to the particles' side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A point of the plane [m].
    pub point: Vec3,
    /// Unit normal, towards the particles.
    pub normal: Vec3,
}

impl Wall {
    /// Checks the normal and normalises it.
    pub fn new(point: Vec3, normal: Vec3) -> Result<Self, InputError> {
        let len = normal.norm();
        check("wall.normal.length", len, "(0, inf)", |v| v > 0.0)?;
        for (k, c) in point.iter().enumerate() {
            check(&format!("wall.point[{k}]"), *c, "finite", |_| true)?;
        }
        Ok(Wall {
            point,
            normal: normal / len,
        })
    }

    /// Signed distance of `x` from the plane, positive on the particles' side [m].
    pub fn distance(&self, x: &Vec3) -> f64 {
        (x - self.point).dot(&self.normal)
    }
}

/// Everything a simulation needs besides its particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    pub materials: Materials,
    pub wall: Option<Wall>,
    pub law: LawKind,
    /// The law's conventions (options of its sub-models; [`LawKind::preset_conventions`]).
    pub conventions: Conventions,
    /// Fixed time step [s].
    pub time_step: f64,
}

impl SimConfig {
    /// Table 3:1 materials, no wall.
    pub fn new(law: LawKind, time_step: f64) -> Self {
        SimConfig {
            materials: Materials::table_3_1(),
            wall: None,
            law,
            conventions: law.preset_conventions(),
            time_step,
        }
    }
}

/// Per-particle external force (e.g. the centripetal formation force of thesis 3.3.3).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum ExternalForce {
    #[default]
    None,
    /// A constant force on each particle [N].
    Constant(Vec<Vec3>),
    /// A force of the given magnitude [N] on each particle, towards `centre` [m].
    TowardPoint { centre: Vec3, magnitude: Vec<f64> },
}

/// A contact, between two particles (i < j) or a particle and the wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ContactId {
    Pair(u32, u32),
    Wall(u32),
}

impl std::fmt::Display for ContactId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ContactId::Pair(i, j) => write!(f, "particles {i}–{j}"),
            ContactId::Wall(i) => write!(f, "particle {i}–wall"),
        }
    }
}

/// What holds a bond together.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum BondKind {
    /// An attached JKR contact (possibly necking).
    Jkr,
    /// A liquid bridge of this volume [m³].
    LiquidBridge { volume: f64 },
}

/// A current bond: an attached JKR contact or a liquid bridge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    pub contact: ContactId,
    pub kind: BondKind,
}

/// A run that stopped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationError {
    #[error(
        "simulation blew up at step {step} (t = {time:e} s): particle {particle}: {reason}; \
         contact {contact}; stable time step estimate {stable_time_step:e} s (current {time_step:e} s)"
    )]
    BlowUp {
        step: u64,
        time: f64,
        particle: usize,
        reason: String,
        /// The particle's contact with the largest overlap, if any ("none" otherwise).
        contact: ContactLabel,
        stable_time_step: f64,
        time_step: f64,
    },
}

/// A contact named in an error, or none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLabel(pub Option<ContactId>);

impl std::fmt::Display for ContactLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(c) => write!(f, "{c}"),
            None => write!(f, "none"),
        }
    }
}

/// Serialisable dynamic state (for checkpoints): particles, time, contact history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    pub particles: Particles,
    pub time: f64,
    pub steps: u64,
    /// Liquid each particle gives to a bridge [m³].
    pub bridge_share: Vec<f64>,
    /// Every non-idle contact, sorted by id.
    pub contacts: Vec<(ContactId, ContactHistory)>,
    /// The external force in effect.
    #[serde(default)]
    pub external: ExternalForce,
}

impl SimulationState {
    /// What a decoded state must hold before anything is built on it (issue 18: a file
    /// whose checksum is right but one of whose arrays is one element short): every array
    /// of the particle count, contact ids in range and in order, finite time and shares,
    /// radii and masses positive, materials in the table, vectors finite.
    pub fn validate(&self, materials: &Materials) -> Result<(), InputError> {
        self.check_ids()?;
        check_particles(&self.particles, materials)?;
        Ok(())
    }

    /// The shape part of [`Self::validate`]: array lengths, ids, time and shares.
    pub fn check_ids(&self) -> Result<(), InputError> {
        let n = check_particle_arrays(&self.particles)?;
        if self.bridge_share.len() != n {
            return Err(InputError::Malformed {
                field: "state.bridge_share".into(),
                message: format!("{} entries for {n} particles", self.bridge_share.len()),
            });
        }
        for (i, s) in self.bridge_share.iter().enumerate() {
            check(
                &format!("state.bridge_share[{i}]"),
                *s,
                "[0, inf) m^3",
                |v| v >= 0.0,
            )?;
        }
        check("state.time", self.time, "[0, inf) s", |t| t >= 0.0)?;
        let mut last: Option<ContactId> = None;
        for (id, h) in &self.contacts {
            let in_range = match *id {
                ContactId::Pair(i, j) => i < j && (j as usize) < n,
                ContactId::Wall(i) => (i as usize) < n,
            };
            if !in_range {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: format!("particle ids must be below {n} (pairs i < j)"),
                });
            }
            if last.is_some_and(|l| l >= *id) {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: "contacts must be sorted by id without repeats".into(),
                });
            }
            last = Some(*id);
            let finite = h.tangential_spring.iter().all(|c| c.is_finite())
                && h.contact_radius.is_finite()
                && h.bridge
                    .is_none_or(|b| b.volume.is_finite() && b.volume >= 0.0);
            if !finite {
                return Err(InputError::Malformed {
                    field: format!("state.contacts[{id}]"),
                    message: "non-finite spring, contact radius or negative bridge volume".into(),
                });
            }
        }
        Ok(())
    }
}

/// Checks decoded or user-built particles: arrays of one length, radii and masses positive
/// and finite, free liquid non-negative, materials in the table, vectors finite. Returns the
/// particle count.
pub fn check_particles(p: &Particles, materials: &Materials) -> Result<usize, InputError> {
    let n = check_particle_arrays(p)?;
    for i in 0..n {
        check(
            &format!("particles[{i}].radius"),
            p.radius[i],
            "(0, inf) m",
            |v| v > 0.0,
        )?;
        check(
            &format!("particles[{i}].mass"),
            p.mass[i],
            "(0, inf) kg",
            |v| v > 0.0,
        )?;
        check(
            &format!("particles[{i}].liquid"),
            p.liquid[i],
            "[0, inf) m^3",
            |v| v >= 0.0,
        )?;
        let m = p.material[i] as usize;
        if m >= materials.particles.len() {
            return Err(InputError::out_of_range(
                format!("particles[{i}].material"),
                m as f64,
                format!("[0, {}]", materials.particles.len() - 1),
            ));
        }
        for (name, v) in [
            ("position", &p.position[i]),
            ("velocity", &p.velocity[i]),
            ("angular_velocity", &p.angular_velocity[i]),
            ("force", &p.force[i]),
            ("torque", &p.torque[i]),
        ] {
            for (k, c) in v.iter().enumerate() {
                check(&format!("particles[{i}].{name}[{k}]"), *c, "finite", |_| {
                    true
                })?;
            }
        }
    }
    Ok(n)
}

/// The particle count, once every per-particle array has it.
fn check_particle_arrays(p: &Particles) -> Result<usize, InputError> {
    let n = p.radius.len();
    for (name, len) in [
        ("position", p.position.len()),
        ("velocity", p.velocity.len()),
        ("angular_velocity", p.angular_velocity.len()),
        ("force", p.force.len()),
        ("torque", p.torque.len()),
        ("mass", p.mass.len()),
        ("material", p.material.len()),
        ("liquid", p.liquid.len()),
    ] {
        if len != n {
            return Err(InputError::Malformed {
                field: format!("particles.{name}"),
                message: format!("{len} entries, but {n} radii: the arrays must agree"),
            });
        }
    }
    Ok(n)
}

/// A DEM simulation: particles, materials, wall, contact law, contact and bridge history,
/// time and time step.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The particles. After changing positions or velocities by hand, call
    /// [`Simulation::evaluate_forces`] (with `false`) before stepping again; after changing
    /// radii or free liquid, call [`Simulation::invalidate_neighbors`] first.
    pub particles: Particles,
    config: SimConfig,
    table: PairTable,
    time: f64,
    steps: u64,
    neighbors: NeighborList,
    /// History of `neighbors.pairs[k]`, same index.
    pair_history: Vec<ContactHistory>,
    /// Force pass results of `neighbors.pairs[k]` (a reused buffer).
    pair_results: Vec<Option<PairResult>>,
    /// The parallel accumulation's per-pair sums (a reused buffer).
    pair_sums: Vec<Option<PairSum>>,
    /// Each particle's pairs in pair order, for the parallel accumulation (rebuilt after
    /// the neighbour list, when the parallel path runs).
    incidence: Incidence,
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
            pair_results: Vec::new(),
            pair_sums: Vec::new(),
            incidence: Incidence::default(),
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

    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    pub fn law(&self) -> LawKind {
        self.config.law
    }
    pub fn wall(&self) -> Option<&Wall> {
        self.config.wall.as_ref()
    }
    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Time step [s].
    pub fn time_step(&self) -> f64 {
        self.config.time_step
    }
    /// Changes the time step (must be > 0) [s].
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
    /// Liquid each particle gives to one bridge [m³].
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
    pub fn cg_tolerance(&self) -> f64 {
        self.cg_tolerance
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
    /// evaluation: call it after changing radii or free liquid by hand.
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
                        kind: BondKind::LiquidBridge { volume: b.volume },
                    })
                } else if adhesive && h.attached {
                    Some(Bond {
                        contact: id,
                        kind: BondKind::Jkr,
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

    /// Reduced radius R* of a contact (wall: R_i) [m].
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

    /// Kinetic energy, translational plus rotational [J].
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|i| {
                0.5 * p.mass[i] * p.velocity[i].norm_squared()
                    + 0.5 * p.inertia(i) * p.angular_velocity[i].norm_squared()
            })
            .sum()
    }

    /// Total liquid: free on particles plus held in bridges [m³].
    pub fn total_liquid(&self) -> f64 {
        let free: f64 = self.particles.liquid.iter().sum();
        let bridged: f64 = self
            .contacts()
            .filter_map(|(_, h)| h.bridge.map(|b| b.volume))
            .sum();
        free + bridged
    }

    /// Longest surface gap at which the scene's law can act [m]: its normal model's range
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

    fn rebuild_neighbors(&mut self) {
        let range = self.interaction_range();
        let r_min = self
            .particles
            .radius
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let skin = 0.1 * r_min.min(1.0);
        let old_pairs = std::mem::take(&mut self.neighbors.pairs);
        let old_history = std::mem::take(&mut self.pair_history);
        self.neighbors.build(
            &self.particles.position,
            &self.particles.radius,
            range,
            skin,
        );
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
    /// 3. accumulation into the particles in (i, j) order, then the wall contacts (in
    ///    parallel, each particle gathers its own pairs in that order: [`Incidence`]).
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
            pair_sums,
            incidence,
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
        let bodies = Bodies {
            position,
            velocity,
            angular_velocity,
            radius,
            mass,
        };
        let liquid_params = config.materials.liquid;
        let wall = config.wall;

        // 1. Bridge life cycle. In parallel, the pairs with an event (formation, rupture)
        //    are found first; `update_bridge` is a no-op on the others.
        if L::WET {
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
                let (i, j) = (i as usize, j as usize);
                let history = &mut pair_history[k];
                // Most pairs have no event: skip building their kinematics.
                if !law.bridge_pending(bodies.gap(i, j), history) {
                    return;
                }
                if let Some(c) = bodies.pair(i, j, history.bridge.is_none(), dt) {
                    let mut account = LiquidAccount {
                        free: liquid,
                        share: bridge_share,
                        i,
                        j: Some(j),
                    };
                    let pm = table.particle_particle(material[i], material[j]);
                    law.update_bridge(&c.kin, pm, history, &mut account);
                }
            };
            if parallel {
                bridge_events.iter().for_each(|&k| update_pair(k as usize));
            } else {
                (0..neighbors.pairs.len()).for_each(update_pair);
            }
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
                        let pm = table.particle_wall(material[i]);
                        law.update_bridge(&c.kin, pm, history, &mut account);
                    }
                };
                if parallel {
                    bridge_events.iter().for_each(|&i| update_wall(i as usize));
                } else {
                    (0..n).for_each(update_wall);
                }
            }
        }

        if integration == ViscousIntegration::ImplicitGlobalIterative {
            previous_force.clear();
            previous_force.extend_from_slice(force);
        }
        // Forces start from the external force.
        for i in 0..n {
            force[i] = Vec3::zeros();
            torque[i] = Vec3::zeros();
        }
        match external {
            ExternalForce::None => {}
            ExternalForce::Constant(f) => {
                for i in 0..n.min(f.len()) {
                    force[i] += f[i];
                }
            }
            ExternalForce::TowardPoint { centre, magnitude } => {
                for i in 0..n.min(magnitude.len()) {
                    let d = *centre - position[i];
                    let len = d.norm();
                    if len > 0.0 {
                        force[i] += magnitude[i] * d / len;
                    }
                }
            }
        }
        let result_of = |c: ContactGeometry, force: crate::contact::PairForce| PairResult {
            force,
            lever_i: c.lever_i,
            lever_j: c.lever_j,
            normal: c.kin.normal,
            reduced_mass: c.kin.reduced_mass,
            normal_velocity: c.kin.normal_velocity(),
            tangential_velocity: c.kin.tangential_velocity(),
        };
        // Wall contacts, each touching only its own history (kept in particle order;
        // accumulated after the pairs).
        wall_results.clear();
        if let Some(w) = &wall {
            let contact = |(i, history): (usize, &mut ContactHistory)| {
                let c = bodies.wall(i, w, history.is_idle(), dt)?;
                let pm = table.particle_wall(material[i]);
                let f = law.pair(&c.kin, pm, &liquid_params, history);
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
        let exponential = integration == ViscousIntegration::ExponentialPerContact;
        let implicit_on = integration.is_implicit();
        // 2. Pair forces, each pair touching only its own history.
        let compute = |i: usize, j: usize, history: &mut ContactHistory| -> Option<PairResult> {
            bodies.pair(i, j, history.is_idle(), dt).map(|c| {
                let pm = table.particle_particle(material[i], material[j]);
                let f = law.pair(&c.kin, pm, &liquid_params, history);
                result_of(c, f)
            })
        };
        let fill = |((&(i, j), history), out): (
            (&(u32, u32), &mut ContactHistory),
            &mut Option<PairResult>,
        )| {
            *out = compute(i as usize, j as usize, history);
        };
        // 3. Accumulation, always in the fixed order: each particle's pairs in (i, j) order,
        //    then its wall contact.
        dampers.clear();
        let mut min_dt = f64::INFINITY;
        let stable_dt = |pf: &crate::contact::PairForce, reduced_mass: f64| {
            contact_dt(
                pf.stiffness,
                stability_damping(pf, integration),
                reduced_mass,
            )
        };
        // In parallel (without the per-contact exponential update, which needs every
        // particle's load first): the pair forces into the buffer, then each particle gathers
        // its pairs in pair order (the sums of the sequential pass, the same bits).
        let gathered = parallel && !exponential;
        if gathered {
            incidence.update(n, neighbors);
            // Each pair's force, built in place (moving whole results costs a memmove
            // each) with the sequential pass's own expressions (torques as in `apply`).
            pair_sums.clear();
            pair_sums.resize(neighbors.pairs.len(), None);
            min_dt = neighbors
                .pairs
                .par_iter()
                .zip(pair_history.par_iter_mut())
                .zip(pair_sums.par_iter_mut())
                .with_min_len(PARALLEL_CHUNK)
                .filter_map(|((&(i, j), history), out)| {
                    let (i, j) = (i as usize, j as usize);
                    let c = bodies.pair(i, j, history.is_idle(), dt)?;
                    let pm = table.particle_particle(material[i], material[j]);
                    let pf = law.pair(&c.kin, pm, &liquid_params, history);
                    let lever = c.kin.normal.cross(&pf.tangential);
                    *out = Some(PairSum {
                        force: pf.force,
                        torque_i: c.lever_i * lever + pf.rolling_torque,
                        torque_j: c.lever_j * lever - pf.rolling_torque,
                        viscous_normal: pf.viscous_normal,
                        normal: c.kin.normal,
                    });
                    Some(stable_dt(&pf, c.kin.reduced_mass))
                })
                .reduce(|| f64::INFINITY, f64::min);
            let sums = &*pair_sums;
            if implicit_on {
                dampers.par_extend(
                    neighbors
                        .pairs
                        .par_iter()
                        .zip(sums.par_iter())
                        .with_min_len(PARALLEL_CHUNK)
                        .filter_map(|(&(i, j), s)| {
                            s.filter(|s| s.viscous_normal > 0.0).map(|s| Damper {
                                i,
                                j: Some(j),
                                c: s.viscous_normal,
                                normal: s.normal,
                            })
                        }),
                );
            }
            force
                .par_iter_mut()
                .zip(torque.par_iter_mut())
                .enumerate()
                .with_min_len(PARALLEL_CHUNK / 8)
                .for_each(|(p, (f, t))| {
                    for &e in incidence.of(p) {
                        let Some(s) = &sums[(e >> 1) as usize] else {
                            continue;
                        };
                        if e & 1 == 0 {
                            *f += s.force;
                            *t += s.torque_i;
                        } else {
                            *f -= s.force;
                            *t += s.torque_j;
                        }
                    }
                });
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
                    } else if implicit_on {
                        dampers.push(Damper {
                            i: i as u32,
                            j: j.map(|j| j as u32),
                            c: r.force.viscous_normal,
                            normal: r.normal,
                        });
                    }
                }
                let pf = &r.force;
                let lever = r.normal.cross(&pf.tangential);
                force[i] += pf.force;
                torque[i] += r.lever_i * lever + pf.rolling_torque;
                if let Some(j) = j {
                    force[j] -= pf.force;
                    torque[j] += r.lever_j * lever - pf.rolling_torque;
                }
                min_dt = min_dt.min(stable_dt(pf, r.reduced_mass));
            };
        if gathered {
            // Done above.
        } else if !parallel && !exponential {
            // Sequential: accumulate each pair as soon as it is computed (same order, same
            // bits as the buffered path, without the buffer's memory traffic).
            // (Built in place, field by field: moving whole results costs a memmove each.)
            for (&(i, j), history) in neighbors.pairs.iter().zip(pair_history.iter_mut()) {
                let (i, j) = (i as usize, j as usize);
                let Some(c) = bodies.pair(i, j, history.is_idle(), dt) else {
                    continue;
                };
                let pm = table.particle_particle(material[i], material[j]);
                let mut r = PairResult {
                    force: law.pair(&c.kin, pm, &liquid_params, history),
                    lever_i: c.lever_i,
                    lever_j: c.lever_j,
                    normal: c.kin.normal,
                    reduced_mass: c.kin.reduced_mass,
                    normal_velocity: 0.0,
                    tangential_velocity: Vec3::zeros(),
                };
                apply(i, Some(j), &mut r, viscous_count, viscous_load);
            }
        } else {
            pair_results.clear();
            pair_results.resize(neighbors.pairs.len(), None);
            if parallel {
                neighbors
                    .pairs
                    .par_iter()
                    .zip(pair_history.par_iter_mut())
                    .zip(pair_results.par_iter_mut())
                    .for_each(fill);
            } else {
                neighbors
                    .pairs
                    .iter()
                    .zip(pair_history.iter_mut())
                    .zip(pair_results.iter_mut())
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
        *contact_stable_dt = min_dt;
    }

    /// Whether the passes run on the rayon pool (results do not depend on it).
    fn parallel(&self) -> bool {
        self.neighbors.pairs.len() >= self.parallel_min_pairs && rayon::current_num_threads() > 1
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

    /// The blow-up report of particle `i`: why, its deepest contact, a stable step.
    fn blow_up(&self, i: usize) -> SimulationError {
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

    /// Estimate of the largest stable time step [s]: the smaller of the per-contact bound of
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
                let c_t = (8.0 / 15.0 * (1.0 / liq.min_separation_ratio).ln() + 0.9588)
                    * 6.0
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

    /// Liquid-bridge rupture distance this engine's law (its `bridge_rupture` convention)
    /// would give a bridge of `volume` between particles i and j (`None`: the wall) [m];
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

/// Candidate-pair count above which the force pass runs on the rayon thread pool.
pub const PARALLEL_MIN_PAIRS: usize = 4096;

/// What the force pass hands to the accumulation pass for one pair.
#[derive(Debug, Clone, Copy)]
struct PairResult {
    force: crate::contact::PairForce,
    lever_i: f64,
    lever_j: f64,
    normal: Vec3,
    reduced_mass: f64,
    /// Normal and tangential relative velocity (for the viscous integration) [m/s].
    normal_velocity: f64,
    tangential_velocity: Vec3,
}

/// What the parallel accumulation gathers of one pair: its force on i, the torques on i and
/// j, and its lubrication damper (c = 0: none).
#[derive(Debug, Clone, Copy)]
struct PairSum {
    force: Vec3,
    torque_i: Vec3,
    torque_j: Vec3,
    viscous_normal: f64,
    normal: Vec3,
}

/// Items per rayon task in the parallel passes (enough work to amortise a task).
const PARALLEL_CHUNK: usize = 512;

/// Kinematics of one contact and the lever arms from each centre to the contact point.
struct ContactGeometry {
    kin: Kinematics,
    lever_i: f64,
    lever_j: f64,
}

/// A particle is fine while its state is finite and its speed at most `max_speed` (a NaN
/// speed fails the comparison too); otherwise the step is a blow-up.
fn particle_fine(x: &Vec3, v: &Vec3, w: &Vec3, max_speed: f64) -> bool {
    [x, v, w].iter().all(|u| u.iter().all(|c| c.is_finite())) && v.norm() <= max_speed
}

/// Each particle's pairs in pair-list order: entry 2k for pair k seen from its first body,
/// 2k + 1 from its second. Summing a particle's pair results in this order adds them in the
/// order the sequential pass does, so the parallel accumulation gives the same bits.
#[derive(Debug, Clone, Default)]
struct Incidence {
    /// Particle p's entries are `entries[start[p]..start[p + 1]]`.
    start: Vec<u32>,
    entries: Vec<u32>,
    /// The neighbour list build it was made from ([`NeighborList::builds`]).
    built_from: Option<u64>,
}

impl Incidence {
    /// Rebuilds it if the neighbour list changed since (only the parallel path needs it).
    fn update(&mut self, n: usize, neighbors: &NeighborList) {
        if self.built_from != Some(neighbors.builds) {
            self.build(n, &neighbors.pairs);
            self.built_from = Some(neighbors.builds);
        }
    }

    fn build(&mut self, n: usize, pairs: &[(u32, u32)]) {
        self.start.clear();
        self.start.resize(n + 1, 0);
        for &(i, j) in pairs {
            self.start[i as usize + 1] += 1;
            self.start[j as usize + 1] += 1;
        }
        for p in 0..n {
            self.start[p + 1] += self.start[p];
        }
        let mut next = self.start[..n].to_vec();
        self.entries.clear();
        self.entries.resize(2 * pairs.len(), 0);
        for (k, &(i, j)) in pairs.iter().enumerate() {
            for (body, side) in [(i as usize, 0), (j as usize, 1)] {
                self.entries[next[body] as usize] = 2 * k as u32 + side;
                next[body] += 1;
            }
        }
    }

    fn of(&self, p: usize) -> &[u32] {
        &self.entries[self.start[p] as usize..self.start[p + 1] as usize]
    }
}

/// Read-only particle arrays for building contact kinematics.
struct Bodies<'a> {
    position: &'a [Vec3],
    velocity: &'a [Vec3],
    angular_velocity: &'a [Vec3],
    radius: &'a [f64],
    mass: &'a [f64],
}

impl Bodies<'_> {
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
    #[inline]
    fn pair(&self, i: usize, j: usize, idle: bool, dt: f64) -> Option<ContactGeometry> {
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
                reduced_radius: reduced_radius(self.radius[i], Some(self.radius[j])),
                reduced_mass: reduced_mass(self.mass[i], Some(self.mass[j])),
                radius_i: self.radius[i],
                radius_j: Some(self.radius[j]),
                dt,
            },
            lever_i,
            lever_j,
        })
    }

    /// Contact of particle i with the wall; `None` when `idle` and apart.
    #[inline]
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

/// Damping that bounds the explicit step: all of it, or without the viscous part when that
/// is integrated exponentially or implicitly.
fn stability_damping(pf: &crate::contact::PairForce, integration: ViscousIntegration) -> f64 {
    match integration {
        ViscousIntegration::Explicit => pf.damping,
        _ => (pf.damping - pf.viscous_normal).max(0.0),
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

/// Stability bound of one contact under velocity Verlet: undamped spring 2/ω = 2√(m*/k),
/// pure damper 2m*/c (the half-step velocity update is explicit Euler for the damper).
fn contact_dt(stiffness: f64, damping: f64, reduced_mass: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A compressed, shaken polydisperse wet cloud above a wall: 27 particles, 11–44 µm.
    fn cloud(law: LawKind) -> Simulation {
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

    /// The bridge pass skips pairs by `Bodies::gap`; it must be the kinematics' gap bit for
    /// bit, or an event could be missed or delayed.
    #[test]
    fn gap_is_the_pair_kinematics_gap() {
        let sim = cloud(LawKind::WetHertzBridge);
        let p = &sim.particles;
        let bodies = Bodies {
            position: &p.position,
            velocity: &p.velocity,
            angular_velocity: &p.angular_velocity,
            radius: &p.radius,
            mass: &p.mass,
        };
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let c = bodies.pair(i, j, false, 1e-10).unwrap();
                assert_eq!(bodies.gap(i, j).to_bits(), c.kin.gap().to_bits(), "{i} {j}");
            }
        }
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
        let run = |threads: Option<usize>| {
            let mut sim = cloud(law);
            if on_wall {
                // The bottom layer (the first 9) 50 nm into the wall, everything moving at
                // it at 1 m/s.
                let p = &mut sim.particles;
                for k in 0..p.len() {
                    if k < 9 {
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
        assert_eq!(serial, run(Some(1)), "{law:?} {integration:?}");
        assert_eq!(serial, run(Some(3)), "{law:?} {integration:?}");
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
