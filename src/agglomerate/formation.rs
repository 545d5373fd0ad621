//! Dry agglomerate formation (thesis 3.3.3), and the agglomerate file all later stages read.
//!
//! 1. Radii from the Table 3:3 distribution (seeded, [`SizeDistribution::sample_radii`](crate::size_distribution::SizeDistribution::sample_radii)).
//! 2. Random sequential non-overlapping insertion in a sphere, largest particles first (they
//!    are the hardest to place), at a stated packing fraction (`insertion_packing`): the sphere
//!    radius is (ΣV_p / φ_ins)^{1/3}·(3/4π)^{1/3}. The denser the start, the less distance the
//!    particles fall and the less simulated time formation takes; 0.30 is reached by random
//!    insertion of this distribution in well under a second (the random-sequential-addition
//!    limit of monodisperse spheres is 0.38, Torquato 2002).
//! 3. Every particle of a class is pulled toward the centre by 10× the class's mass-averaged
//!    weight, 10 g ⟨m⟩_class (g = 9.81 m/s²). JKR contacts, with the torque also resisting twisting
//!    (`LawKind::DryJkrFormation`; the written agglomerate's law is `DryJkr`). Run to rest.
//! 4. The force removed, run to rest again.
//!
//! # Time step
//! Formation is quasi-static: particle speeds stay near √(2·10g·ΔR) ≈ 0.1 m/s. The step is
//! `1/50` of the Hertz contact time (eq 61) of the smallest pair at a reference speed of 1 m/s
//! (an upper bound on formation speeds; the run records its largest speed and refuses to call
//! the result formed if it exceeded it): ≈ 11 ns for 11 µm spheres, 110× the thesis's 0.1 ns.
//! 50 steps a contact is the usual DEM resolution (LIGGGHTS and Yade documentation recommend
//! ≥ 20–50 steps per collision); it is also ≤ 1/30 of the engine's per-contact stability bound.
//!
//! # Rest
//! See [`RestCriterion`]: the speed relative to the agglomerate's rigid-body motion
//! ([`max_speed`]) ≤ 1 mm/s at every check over a trailing 20 µs window, for every particle
//! during compaction and for every bonded particle after release (a particle without bonds
//! has then left the agglomerate: it flies on at constant speed forever); see [`Watched`]. The window is long enough that a particle starting from rest under the
//! formation force cannot pass (10 g × 20 µs = 2 mm/s > 1 mm/s), and 1 mm/s is 0.2 % of the
//! slowest impact (0.5 m/s, Table 4:1), i.e. a residual kinetic energy ≤ 4·10⁻⁶ of the
//! incident one. At rest, the velocities are set to zero before the file is written (the
//! rigid drift of the whole is not damped by anything and would otherwise be kept).
//!
//! # Numbering
//! The file numbers the particles along the Morton curve of their rest positions
//! ([`crate::engine::order`]): neighbours in space are neighbours in memory in every later
//! stage (on one thread the first 100 µs of an impact ran 7–16 % faster and a whole impact
//! 0–7 %, paper/performance.md §13). Insertion and formation run in the insertion order; only
//! the written state is renumbered.

use super::StageError;
use crate::analysis::BondKind;
use crate::contact::{Conventions, LawKind};
use crate::engine::order::morton_order;
use crate::engine::{ExternalForce, SimConfig, Simulation, SimulationError, SimulationState};
use crate::error::{InputError, check};
use crate::io::checkpoint::{self, CheckpointError};
use crate::material::Materials;
use crate::scene::Scene;
use crate::size_distribution::SplitMix64;
use crate::state::{Particles, Vec3};
use crate::timestep::hertz_contact_time;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Version of [`AgglomerateFile`]'s shape (bumped when it changes). Version 1 files (before
/// scenes: no conventions, no scene) are still read ([`AgglomerateFile::load`]).
pub const AGGLOMERATE_FILE_VERSION: u32 = 2;

/// Standard gravity for the formation force (thesis 3.3.3) [m/s²].
pub const GRAVITY: f64 = 9.81;

pub use crate::scene::protocol::{
    FORMATION_REFERENCE_SPEED, FORMATION_STEPS_PER_CONTACT, FormationSettings, RestCriterion,
};

/// Tracks the rest criterion over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RestTracker {
    /// The criterion tracked (speed bound and trailing window).
    pub criterion: RestCriterion,
    /// Time since which every check passed [s].
    quiet_since: Option<f64>,
}

impl RestTracker {
    /// A tracker that has seen no check yet.
    pub fn new(criterion: RestCriterion) -> Self {
        RestTracker {
            criterion,
            quiet_since: None,
        }
    }

    /// Feeds one check (time and the largest particle speed); true once at rest.
    pub fn observe(&mut self, time: f64, max_speed: f64) -> bool {
        if max_speed > self.criterion.max_speed || !max_speed.is_finite() {
            self.quiet_since = None;
            return false;
        }
        let since = *self.quiet_since.get_or_insert(time);
        time - since >= self.criterion.window
    }
}

/// The agglomerate's rigid-body motion: centre of mass, its velocity and the angular velocity
/// ω = I⁻¹L about it (I the inertia tensor of the point masses plus each sphere's (2/5)mr²).
pub fn rigid_motion(p: &Particles) -> (Vec3, Vec3, Vec3) {
    let n = p.len();
    let mass = p.total_mass();
    let centre: Vec3 = (0..n).map(|i| p.mass[i] * p.position[i]).sum::<Vec3>() / mass;
    let velocity: Vec3 = (0..n).map(|i| p.mass[i] * p.velocity[i]).sum::<Vec3>() / mass;
    let mut inertia = nalgebra::Matrix3::<f64>::zeros();
    let mut momentum = Vec3::zeros();
    for i in 0..n {
        let r = p.position[i] - centre;
        let own = p.inertia(i);
        inertia += nalgebra::Matrix3::identity() * (p.mass[i] * r.norm_squared() + own)
            - p.mass[i] * r * r.transpose();
        momentum += p.mass[i] * r.cross(&(p.velocity[i] - velocity)) + own * p.angular_velocity[i];
    }
    let omega = inertia
        .try_inverse()
        .map_or(Vec3::zeros(), |inv| inv * momentum);
    (centre, velocity, omega)
}

/// Largest particle speed relative to the agglomerate's rigid-body motion [m/s]: a drifting
/// or spinning agglomerate is at rest if nothing moves inside it (no external force damps the
/// motion of the whole, so it persists after formation).
pub fn max_speed(p: &Particles) -> f64 {
    max_speed_of(p, None)
}

/// [`max_speed`] over the particles with `counted[i]` (all when `None`).
pub fn max_speed_of(p: &Particles, counted: Option<&[bool]>) -> f64 {
    let (centre, v, omega) = rigid_motion(p);
    (0..p.len())
        .filter(|&i| counted.is_none_or(|c| c[i]))
        .map(|i| (p.velocity[i] - v - omega.cross(&(p.position[i] - centre))).norm())
        .fold(0.0, f64::max)
}

/// Particles with at least one bond. A particle with none, once the formation force is off,
/// flies on at constant speed (nothing stops it: no gravity, no drag): it has left the
/// agglomerate, and the rest criterion does not wait for it.
pub fn bonded(sim: &Simulation) -> Vec<bool> {
    let mut b = vec![false; sim.particles.len()];
    for bond in sim.bonds() {
        match bond.contact {
            crate::engine::ContactId::Pair(i, j) => {
                b[i as usize] = true;
                b[j as usize] = true;
            }
            crate::engine::ContactId::Wall(i) => b[i as usize] = true,
        }
    }
    b
}

/// Sets every velocity and angular velocity to zero (the agglomerate at rest, written out).
pub fn stop_all(p: &mut Particles) {
    for i in 0..p.len() {
        p.velocity[i] = Vec3::zeros();
        p.angular_velocity[i] = Vec3::zeros();
    }
}

/// How one stage of a run to rest ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageReport {
    /// Stage name (`compaction`, `release`, `wetting`).
    pub name: String,
    /// Simulated time of the stage \[s\].
    pub duration: f64,
    /// Time steps taken.
    pub steps: u64,
    /// Whether the rest criterion was met (false: the stage hit its time cap).
    pub at_rest: bool,
    /// Largest particle speed seen [m/s].
    pub peak_speed: f64,
    /// Largest particle speed at the end [m/s].
    pub final_max_speed: f64,
    /// Kinetic energy at the end \[J\].
    pub final_kinetic_energy: f64,
    /// Bonds at the end.
    pub bonds: usize,
    /// Wall-clock time \[s\].
    pub wall_seconds: f64,
}

/// Which particles the rest criterion watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watched {
    /// Every particle: while the formation force pulls them in, an unbonded particle is
    /// still falling (before its first contact nothing is bonded at all, and watching the
    /// bonded ones alone would call an empty set at rest).
    All,
    /// Particles with a bond ([`bonded`]): with no force, an unbonded one has left.
    Bonded,
}

/// Runs `sim` until [`RestCriterion`] holds for the `watched` particles or `max_time` of
/// stage time passed. `progress` is called at every check with (stage time, max speed).
pub fn run_to_rest(
    sim: &mut Simulation,
    name: &str,
    rest: RestCriterion,
    max_time: f64,
    watched: Watched,
    mut progress: impl FnMut(f64, f64),
) -> Result<StageReport, SimulationError> {
    let speed = |sim: &Simulation| match watched {
        Watched::All => max_speed_of(&sim.particles, None),
        Watched::Bonded => max_speed_of(&sim.particles, Some(&bonded(sim))),
    };
    let start = sim.time();
    let start_steps = sim.steps();
    let clock = std::time::Instant::now();
    let mut tracker = RestTracker::new(rest);
    let mut peak: f64 = 0.0;
    let at_rest = loop {
        sim.run(rest.check_every.max(1))?;
        let v = speed(sim);
        peak = peak.max(v);
        let t = sim.time() - start;
        progress(t, v);
        if tracker.observe(t, v) {
            break true;
        }
        if t >= max_time {
            break false;
        }
    };
    Ok(StageReport {
        name: name.into(),
        duration: sim.time() - start,
        steps: sim.steps() - start_steps,
        at_rest,
        peak_speed: peak,
        final_max_speed: speed(sim),
        final_kinetic_energy: sim.kinetic_energy(),
        bonds: sim.bonds().len(),
        wall_seconds: clock.elapsed().as_secs_f64(),
    })
}

/// 1/50 of the eq-61 Hertz contact time of two smallest particles at 1 m/s \[s\].
pub fn formation_time_step(materials: &Materials, r_min: f64) -> f64 {
    formation_time_step_rule(
        materials,
        r_min,
        FORMATION_STEPS_PER_CONTACT,
        FORMATION_REFERENCE_SPEED,
    )
}

/// 1/`steps_per_contact` of the eq-61 Hertz contact time of two smallest particles at
/// `reference_speed` \[s\] (the scene's formation step rule).
pub fn formation_time_step_rule(
    materials: &Materials,
    r_min: f64,
    steps_per_contact: f64,
    reference_speed: f64,
) -> f64 {
    let table = crate::material::PairTable::new(materials);
    let pm = table.particle_particle(0, 0);
    let m = materials.particles[0].density * 4.0 / 3.0 * PI * r_min.powi(3);
    hertz_contact_time(0.5 * m, pm.e_star, 0.5 * r_min, reference_speed) / steps_per_contact
}

/// A formed (dry or wet) agglomerate at rest: what `capdem form` and `capdem wet` write and
/// `capdem wet`, `capdem impact` and `capdem analyse` read (a [`crate::io::checkpoint`] file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgglomerateFile {
    /// File format version ([`AGGLOMERATE_FILE_VERSION`]).
    pub version: u32,
    /// Dry (JKR bonds) or wet (liquid bridges).
    pub kind: BondKind,
    /// Contact law the agglomerate is simulated with from here on.
    pub law: LawKind,
    /// Particle and wall materials.
    pub materials: Materials,
    /// Liquid volume per particle volume (0 for dry).
    pub liquid_content: f64,
    /// The formation settings it was formed with.
    pub formation: FormationSettings,
    /// Time step of the last stage \[s\].
    pub time_step: f64,
    /// Radius of the insertion sphere \[m\].
    pub insertion_radius: f64,
    /// How each stage of formation (and wetting) ended.
    pub stages: Vec<StageReport>,
    /// The particles at rest, their contacts and bridges.
    pub state: SimulationState,
    /// Conventions of `law` ([`crate::contact::Conventions`]).
    pub conventions: Conventions,
    /// The scene it was made with, as TOML ([`Scene::to_toml`]); `capdem wet` and
    /// `capdem impact` use it unless given another.
    pub scene: String,
}

/// [`AgglomerateFile`] as version 1 wrote it (no conventions, no scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct AgglomerateFileV1 {
    version: u32,
    kind: BondKind,
    law: LawKind,
    materials: Materials,
    liquid_content: f64,
    formation: FormationSettings,
    time_step: f64,
    insertion_radius: f64,
    stages: Vec<StageReport>,
    state: SimulationState,
}

#[derive(Deserialize)]
struct Head {
    version: u32,
}

impl AgglomerateFile {
    /// Reads an agglomerate file of this or an earlier version (a version-1 file gets its
    /// law's preset conventions and a scene holding its materials and formation settings: what
    /// it was made with).
    pub fn load(path: &std::path::Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
            path: path.into(),
            source,
        })?;
        Self::decode(path, &bytes)
    }

    /// [`Self::load`] of bytes already read; `path` names them in errors.
    pub fn decode(path: &std::path::Path, bytes: &[u8]) -> Result<Self, CheckpointError> {
        let head: Head = checkpoint::decode(path, bytes)?;
        match head.version {
            1 => {
                let v1: AgglomerateFileV1 = checkpoint::decode(path, bytes)?;
                let mut scene = Scene::with_materials(&v1.materials);
                scene.set_formation(&v1.formation);
                match v1.kind {
                    BondKind::Dry => scene.laws.dry = v1.law,
                    BondKind::Wet => {
                        scene.laws.wet = v1.law;
                        scene.wetting.liquid_content = Some(v1.liquid_content);
                    }
                }
                Ok(AgglomerateFile {
                    version: AGGLOMERATE_FILE_VERSION,
                    kind: v1.kind,
                    law: v1.law,
                    materials: v1.materials,
                    liquid_content: v1.liquid_content,
                    formation: v1.formation,
                    time_step: v1.time_step,
                    insertion_radius: v1.insertion_radius,
                    stages: v1.stages,
                    state: v1.state,
                    conventions: v1.law.preset_conventions(),
                    scene: scene.to_toml(),
                })
            }
            AGGLOMERATE_FILE_VERSION => checkpoint::decode(path, bytes),
            found => Err(CheckpointError::Decode {
                path: path.into(),
                message: format!(
                    "agglomerate file version {found}; this capdem reads versions 1 to \
                     {AGGLOMERATE_FILE_VERSION} (an impact checkpoint is read by \
                     `capdem impact --resume`)"
                ),
            }),
        }
    }

    /// The scene it was made with.
    pub fn scene(&self) -> Result<Scene, crate::scene::SceneError> {
        Scene::parse(&self.scene)
    }

    /// Checks the version after a load.
    pub fn check_version(&self) -> Result<(), InputError> {
        if self.version != AGGLOMERATE_FILE_VERSION {
            return Err(InputError::Malformed {
                field: "agglomerate.version".into(),
                message: format!(
                    "file has agglomerate version {}, this capdem reads {}",
                    self.version, AGGLOMERATE_FILE_VERSION
                ),
            });
        }
        Ok(())
    }
}

/// Most cells of the insertion grid (24 bytes each: 0.24 GB). 4000 Table 3:3 particles at the
/// default packing 0.3 need about 11³ = 1.3e3 (cells of the largest diameter).
pub const MAX_INSERTION_CELLS: f64 = 1e7;

/// Seeded random sequential insertion of spheres of `radii` into a sphere of radius
/// `container` about the origin, none overlapping, in decreasing radius order. Returns the
/// centres (in the order of `radii`). Fails after `max_attempts` tries for one particle.
pub fn insert_in_sphere(
    radii: &[f64],
    container: f64,
    seed: u64,
    max_attempts: u64,
) -> Result<Vec<Vec3>, InputError> {
    let r_max = radii.iter().cloned().fold(0.0, f64::max);
    let cell = 2.0 * r_max;
    // The cell grid is bounded before it is allocated (issue 18: a packing of 1e-300 asked
    // for more cells than memory holds).
    let cells_per_axis = (2.0 * container / cell).ceil().max(1.0);
    if !(cells_per_axis.powi(3) <= MAX_INSERTION_CELLS) {
        return Err(InputError::out_of_range(
            "insertion grid cells",
            cells_per_axis.powi(3),
            format!(
                "[1, {MAX_INSERTION_CELLS:e}] (container radius {container:e} m over cells of \
                 {cell:e} m): raise --insertion-packing"
            ),
        ));
    }
    let dim = cells_per_axis as usize;
    let index = |x: &Vec3| -> [usize; 3] {
        let mut c = [0; 3];
        for k in 0..3 {
            c[k] = (((x[k] + container) / cell).floor().max(0.0) as usize).min(dim - 1);
        }
        c
    };
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); dim * dim * dim];
    let mut order: Vec<usize> = (0..radii.len()).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]).then(a.cmp(&b)));
    let mut rng = SplitMix64(seed ^ 0x5EED_1A5E_u64);
    let mut centres = vec![Vec3::zeros(); radii.len()];
    for &i in &order {
        let r = radii[i];
        let reach = container - r;
        if reach < 0.0 {
            return Err(InputError::out_of_range(
                "insertion sphere radius",
                container,
                format!("> largest particle radius {r:e} m"),
            ));
        }
        let mut placed = false;
        for _ in 0..max_attempts {
            let x = Vec3::new(
                (2.0 * rng.next_f64() - 1.0) * reach,
                (2.0 * rng.next_f64() - 1.0) * reach,
                (2.0 * rng.next_f64() - 1.0) * reach,
            );
            if x.norm() > reach {
                continue;
            }
            let c = index(&x);
            let mut free = true;
            'cells: for a in c[0].saturating_sub(1)..(c[0] + 2).min(dim) {
                for b in c[1].saturating_sub(1)..(c[1] + 2).min(dim) {
                    for d in c[2].saturating_sub(1)..(c[2] + 2).min(dim) {
                        for &j in &grid[(a * dim + b) * dim + d] {
                            if (centres[j] - x).norm() < radii[j] + r {
                                free = false;
                                break 'cells;
                            }
                        }
                    }
                }
            }
            if free {
                centres[i] = x;
                grid[(c[0] * dim + c[1]) * dim + c[2]].push(i);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(InputError::Malformed {
                field: "insertion_packing".into(),
                message: format!(
                    "particle {i} (radius {r:e} m) not placed in {max_attempts} attempts: \
                     the insertion packing is too dense for random insertion; lower it"
                ),
            });
        }
    }
    Ok(centres)
}

/// The particles inserted at rest, and the insertion sphere radius \[m\] (Table 3:3 radii).
pub fn initial_particles(
    settings: &FormationSettings,
    materials: &Materials,
) -> Result<(Particles, f64, Vec<usize>), InputError> {
    let mut scene = Scene::thesis();
    scene.set_formation(settings);
    let (radii, class) = scene.radii()?;
    initial_particles_of(settings, materials, radii, class)
}

/// [`initial_particles`] with the scene's radii and the class of each.
pub fn initial_particles_of(
    settings: &FormationSettings,
    materials: &Materials,
    radii: Vec<f64>,
    class: Vec<usize>,
) -> Result<(Particles, f64, Vec<usize>), InputError> {
    check("particles", settings.particles as f64, "[2, 1e6]", |n| {
        (2.0..=1e6).contains(&n)
    })?;
    check(
        "insertion_packing",
        settings.insertion_packing,
        "(0, 0.35]",
        |x| x > 0.0 && x <= 0.35,
    )?;
    let solid: f64 = radii.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).sum();
    let container = (3.0 * solid / (4.0 * PI * settings.insertion_packing)).cbrt();
    let centres = insert_in_sphere(&radii, container, settings.seed, 1_000_000)?;
    let density = materials.particles[0].density;
    let mut p = Particles::default();
    for (x, r) in centres.iter().zip(&radii) {
        p.push(*x, *r, density, 0);
    }
    Ok((p, container, class))
}

/// Force toward the centre on each particle: `factor` × g × the mean mass of its class \[N\].
pub fn centripetal_magnitudes(p: &Particles, class: &[usize], factor: f64) -> Vec<f64> {
    let classes = class.iter().max().map_or(0, |c| c + 1);
    let (mut sum, mut count) = (vec![0.0; classes], vec![0usize; classes]);
    for (i, &c) in class.iter().enumerate() {
        sum[c] += p.mass[i];
        count[c] += 1;
    }
    class
        .iter()
        .map(|&c| factor * GRAVITY * sum[c] / count[c] as f64)
        .collect()
}

/// Forms a dry agglomerate of the thesis's scene with `settings` (module doc). `progress`
/// gets (stage name, stage time, max speed).
pub fn form(
    settings: &FormationSettings,
    progress: impl FnMut(&str, f64, f64),
) -> Result<AgglomerateFile, StageError> {
    let mut scene = Scene::thesis();
    scene.set_formation(settings);
    form_scene(&scene, progress)
}

/// Forms the dry agglomerate of `scene`: its materials, size distribution, formation
/// settings, formation and dry laws with their conventions.
pub fn form_scene(
    scene: &Scene,
    mut progress: impl FnMut(&str, f64, f64),
) -> Result<AgglomerateFile, StageError> {
    scene.validate()?;
    let settings = &scene.formation_settings()?;
    check("force_factor", settings.force_factor, "(0, inf)", |x| {
        x > 0.0
    })?;
    check(
        "max_stage_time",
        settings.max_stage_time,
        "(0, inf) s",
        |x| x > 0.0,
    )?;
    let materials = scene.materials();
    let (radii, class) = scene.radii()?;
    let (particles, container, class) = initial_particles_of(settings, &materials, radii, class)?;
    let r_min = particles
        .radius
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let dt = match settings.time_step {
        Some(dt) => check("time_step", dt, "(0, inf) s", |x| x > 0.0)?,
        None => formation_time_step_rule(
            &materials,
            r_min,
            scene.formation.steps_per_contact,
            scene.formation.reference_speed,
        ),
    };
    let mut config = SimConfig::new(scene.laws.formation, dt);
    config.conventions = scene.conventions_for(scene.laws.formation);
    config.materials = materials.clone();
    let mut sim = Simulation::new(config, particles)?;
    let magnitude = centripetal_magnitudes(&sim.particles, &class, settings.force_factor);
    sim.set_external_force(ExternalForce::TowardPoint {
        centre: Vec3::zeros(),
        magnitude,
    });
    sim.evaluate_forces(false);
    let mut stages = Vec::new();
    for (name, watched) in [("compaction", Watched::All), ("release", Watched::Bonded)] {
        if name == "release" {
            sim.set_external_force(ExternalForce::None);
            sim.evaluate_forces(false);
        }
        let report = run_to_rest(
            &mut sim,
            name,
            settings.rest,
            settings.max_stage_time,
            watched,
            |t, v| progress(name, t, v),
        )?;
        let reference = scene.formation.reference_speed;
        if report.peak_speed > reference {
            return Err(StageError::TooFast {
                stage: name.to_string(),
                peak_speed: report.peak_speed,
                reference_speed: reference,
            });
        }
        stages.push(report);
    }
    // At rest: what moves is the rigid drift of the whole (< 1 mm/s inside it); written at rest.
    stop_all(&mut sim.particles);
    // Numbered along the Morton curve of the rest positions, so that neighbours in space are
    // neighbours in memory for every later stage (paper/performance.md §13); the forces are
    // evaluated again in the new numbering.
    let order = morton_order(&sim.particles.position);
    let mut sim = Simulation::restore(sim.config().clone(), sim.state().renumbered(&order)?)?;
    sim.evaluate_forces(false);
    Ok(AgglomerateFile {
        version: AGGLOMERATE_FILE_VERSION,
        kind: BondKind::Dry,
        law: scene.laws.dry,
        materials,
        liquid_content: 0.0,
        formation: *settings,
        time_step: dt,
        insertion_radius: container,
        stages,
        state: sim.state(),
        conventions: scene.conventions_for(scene.laws.dry),
        scene: scene.to_toml(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insertion_is_non_overlapping_inside_and_seeded() {
        let s = FormationSettings {
            particles: 500,
            ..FormationSettings::default()
        };
        let m = Materials::table_3_1();
        let (p, container, class) = initial_particles(&s, &m).unwrap();
        assert_eq!(class.len(), 500);
        for i in 0..p.len() {
            assert!(p.position[i].norm() + p.radius[i] <= container);
            for j in 0..i {
                let d = (p.position[i] - p.position[j]).norm();
                assert!(d >= p.radius[i] + p.radius[j]);
            }
        }
        let (q, _, _) = initial_particles(&s, &m).unwrap();
        assert_eq!(p, q);
    }

    #[test]
    fn rest_tracker_needs_a_full_quiet_window() {
        let mut t = RestTracker::new(RestCriterion {
            max_speed: 1e-3,
            window: 20e-6,
            check_every: 1,
        });
        assert!(!t.observe(0.0, 0.0));
        assert!(!t.observe(10e-6, 5e-4));
        // A loud check restarts the window.
        assert!(!t.observe(15e-6, 2e-3));
        assert!(!t.observe(30e-6, 1e-4));
        assert!(t.observe(50e-6, 1e-4));
    }

    #[test]
    fn a_free_particle_under_the_formation_force_is_not_at_rest() {
        // 10 g over the 20 µs window gives 1.96 mm/s > 1 mm/s: the particle that starts at
        // rest fails the criterion before the window closes.
        let c = RestCriterion::default();
        let mut t = RestTracker::new(c);
        let mut rest = false;
        for k in 0..=40 {
            let time = k as f64 * 1e-6;
            rest |= t.observe(time, 10.0 * GRAVITY * time);
        }
        assert!(!rest);
    }

    #[test]
    fn time_step_is_a_fiftieth_of_the_contact_time() {
        let m = Materials::table_3_1();
        let dt = formation_time_step(&m, 11e-6);
        // By hand: m* = m/2, R* = 5.5 µm, E* = E/(2(1 − ν²)) = 0.3 GPa/1.82, v = 1 m/s.
        let mass = 2500.0 * 4.0 / 3.0 * PI * 11e-6f64.powi(3);
        let e_star = 0.3e9 / (2.0 * (1.0 - 0.09));
        let tc = 2.868 * ((0.5 * mass).powi(2) / (e_star * e_star * 5.5e-6)).powf(0.2);
        // Same formula, other evaluation order: rounding only.
        assert!((dt * 50.0 / tc - 1.0).abs() < 1e-12, "{dt:e}");
        // The thesis prints 5.67 ns as 1 % of this contact time (eq 61, particle-particle):
        // 1.5 % apart, within its unstated rounding of radius and mass.
        assert!((tc / 567e-9 - 1.0).abs() < 0.02, "{tc:e}");
    }
}
