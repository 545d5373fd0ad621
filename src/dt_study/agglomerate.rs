//! A small agglomerate impact at a ladder of time steps: capture ratio (eq 65), initial bonds
//! broken (eq 64), damage ratio (eq 63) and the kinetic-energy history against the smallest
//! dt, and the run time.
//!
//! Every run starts from the same state (the agglomerate placed above the wall, moving at the
//! impact speed) and runs to the same simulated time `end_time`; the observables are read
//! there, the kinetic energy at `samples` + 1 evenly spaced times (linear interpolation
//! between steps). The impact of hundreds of particles is chaotic: trajectories of runs that
//! differ by round-off part after a few collisions. The error that any dt must be compared
//! with is therefore not zero but the spread of the reference itself, measured by a twin
//! reference run whose initial velocities differ by 1 part in 10⁹ ([`Ladder::noise_floor`]).
//!
//! Unstable: the engine reports a blow-up (non-finite state or a particle faster than its
//! runaway speed), or the kinetic energy exceeds 1.05 times the incident one (no bond
//! energy released can add that: the dry and wet bond energies of the initial bonds are
//! below 1 % of the incident energy at the impact speeds used, see the study's table).

use crate::agglomerate::characterise::equivalent_radius;
use crate::agglomerate::formation::AgglomerateFile;
use crate::analysis::{BondModel, bond_stats, normalise_bonds, total_bond_energy};
use crate::engine::{Simulation, SimulationError};
use crate::impact::run::Impact;
use std::time::Instant;

/// Kinetic-energy ratio beyond which a run counts as unstable (module doc).
pub const ENERGY_GAIN_LIMIT: f64 = 1.05;
/// Relative velocity perturbation of the twin reference run.
pub const TWIN_PERTURBATION: f64 = 1e-9;

pub use crate::impact::bonds_and_wall_contacts;

/// The impact observables at one instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Observables {
    /// Particles held by the wall / all (eq 65).
    pub capture_ratio: f64,
    /// Initial bonds broken / initial bonds (eq 64).
    pub initial_bonds_broken: f64,
    /// (N0 − N)/N0 (eq 63).
    pub damage_ratio: f64,
    /// Kinetic energy / incident kinetic energy.
    pub kinetic_fraction: f64,
}

/// Observables of `sim` with `initial` the normalised initial bonds and `ke0` the incident
/// kinetic energy \[J\].
pub fn observe(sim: &Simulation, initial: &[(u32, u32)], ke0: f64) -> Observables {
    let (bonds, wall) = bonds_and_wall_contacts(sim);
    let n = sim.particles.len();
    let bonds = normalise_bonds("bonds", &bonds, n).expect("engine bonds are valid");
    let stats = bond_stats(&bonds, initial);
    Observables {
        capture_ratio: wall.len() as f64 / n as f64,
        initial_bonds_broken: stats.initial_bonds_broken.unwrap_or(0.0),
        damage_ratio: stats.damage_ratio.unwrap_or(0.0),
        kinetic_fraction: crate::analysis::kinetic_energy(&sim.particles) / ke0,
    }
}

/// One impact run at one dt.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ImpactRun {
    /// Time step \[s\].
    pub dt: f64,
    /// `None`: stable; otherwise why it was stopped.
    pub unstable: Option<String>,
    /// Observables at `end_time` (at the blow-up if unstable).
    pub end: Observables,
    /// Kinetic energy / incident at the sample times (NaN after a blow-up).
    #[serde(skip)]
    pub kinetic_history: Vec<f64>,
    /// Largest kinetic energy / incident over the run.
    pub max_kinetic_fraction: f64,
    /// Steps run.
    pub steps: u64,
    /// Wall-clock time of the stepping \[s\].
    pub wall_time: f64,
}

/// Runs `sim` (set up at t = 0 with time step `sim.time_step()`) to `end_time`, sampling the
/// kinetic energy `samples` + 1 times. `initial` are the initial bonds, `ke0` the incident
/// kinetic energy \[J\].
pub fn run_impact(
    mut sim: Simulation,
    initial: &[(u32, u32)],
    ke0: f64,
    end_time: f64,
    samples: usize,
) -> ImpactRun {
    let dt = sim.time_step();
    let n = sim.particles.len();
    let initial = normalise_bonds("initial_bonds", initial, n).expect("valid initial bonds");
    let sample_dt = end_time / samples as f64;
    let mut history = Vec::with_capacity(samples + 1);
    let ke = |s: &Simulation| crate::analysis::kinetic_energy(&s.particles) / ke0;
    let (mut k_prev, mut t_prev) = (ke(&sim), sim.time());
    history.push(k_prev);
    let mut max_ke = k_prev;
    let steps = (end_time / dt).round() as u64;
    let mut unstable = None;
    let start = Instant::now();
    for _ in 0..steps {
        if let Err(SimulationError::BlowUp { reason, .. }) = sim.step() {
            unstable = Some(format!("blow-up: {reason}"));
            break;
        }
        let (k, t) = (ke(&sim), sim.time());
        // Half a step of slack: the summed time of the last step may fall a rounding short
        // of `end_time` (the value is then extrapolated by less than half a step).
        while history.len() <= samples && history.len() as f64 * sample_dt <= t + 0.5 * dt {
            let ts = history.len() as f64 * sample_dt;
            history.push(k_prev + (k - k_prev) * (ts - t_prev) / (t - t_prev));
        }
        max_ke = max_ke.max(k);
        if k > ENERGY_GAIN_LIMIT {
            unstable = Some(format!(
                "energy gain: kinetic energy {k:.3} × incident at t = {t:.3e} s"
            ));
            break;
        }
        (k_prev, t_prev) = (k, t);
    }
    let wall_time = start.elapsed().as_secs_f64();
    while history.len() <= samples {
        history.push(f64::NAN);
    }
    ImpactRun {
        dt,
        end: observe(&sim, &initial, ke0),
        unstable,
        kinetic_history: history,
        max_kinetic_fraction: max_ke,
        steps: sim.steps(),
        wall_time,
    }
}

/// Differences of a run from the reference.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImpactErrors {
    /// |Δ capture ratio| / reference capture ratio.
    pub capture_ratio: f64,
    /// |Δ initial bonds broken| / reference.
    pub initial_bonds_broken: f64,
    /// |Δ damage ratio| / reference.
    pub damage_ratio: f64,
    /// max_t |KE(t) − KE_ref(t)| / KE_incident.
    pub kinetic_history: f64,
}

impl ImpactErrors {
    /// The largest of the three: capture ratio, initial bonds broken, kinetic-energy
    /// history (infinite for an unstable run). The damage ratio is reported beside them; as a
    /// difference of two bond counts it amplifies single-bond changes.
    pub fn max(&self) -> f64 {
        [
            self.capture_ratio,
            self.initial_bonds_broken,
            self.kinetic_history,
        ]
        .into_iter()
        .fold(
            0.0,
            |a, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
        )
    }
}

/// Errors of `run` against `reference` (relative for the ratios, a fraction of the incident
/// energy for the history). A reference ratio of 0 gives the absolute difference.
pub fn impact_errors(run: &ImpactRun, reference: &ImpactRun) -> ImpactErrors {
    if run.unstable.is_some() {
        return ImpactErrors {
            capture_ratio: f64::INFINITY,
            initial_bonds_broken: f64::INFINITY,
            damage_ratio: f64::INFINITY,
            kinetic_history: f64::INFINITY,
        };
    }
    let rel = |a: f64, b: f64| {
        if b == 0.0 {
            a.abs()
        } else {
            ((a - b) / b).abs()
        }
    };
    let kinetic_history = run
        .kinetic_history
        .iter()
        .zip(&reference.kinetic_history)
        .map(|(a, b)| (a - b).abs())
        .fold(
            0.0,
            |m: f64, d| if d.is_nan() { f64::INFINITY } else { m.max(d) },
        );
    ImpactErrors {
        capture_ratio: rel(run.end.capture_ratio, reference.end.capture_ratio),
        initial_bonds_broken: rel(
            run.end.initial_bonds_broken,
            reference.end.initial_bonds_broken,
        ),
        damage_ratio: rel(run.end.damage_ratio, reference.end.damage_ratio),
        kinetic_history,
    }
}

/// Scales every particle velocity of `sim` by (1 + `TWIN_PERTURBATION` · s_i), s_i = ±1
/// alternating, and re-evaluates forces: the twin of the reference run.
pub fn perturb(sim: &mut Simulation) {
    for (i, v) in sim.particles.velocity.iter_mut().enumerate() {
        let s = if i % 2 == 0 { 1.0 } else { -1.0 };
        *v *= 1.0 + TWIN_PERTURBATION * s;
    }
    sim.evaluate_forces(false);
}

/// One agglomerate's ladder: its label, the reference and twin runs, and the ladder's runs.
#[derive(Debug, Clone)]
pub struct Ladder {
    /// "dry" or "wet α_s = …".
    pub label: String,
    /// Number of particles.
    pub particles: usize,
    /// Bonds at the start of the impact (N0 of eq 63).
    pub initial_bonds: usize,
    /// Incident kinetic energy Σ½mv² \[J\].
    pub incident_energy: f64,
    /// Σ E_bond of the initial bonds (eqs 68, 69) \[J\].
    pub bond_energy: f64,
    /// The smallest-dt run.
    pub reference: ImpactRun,
    /// The reference with initial velocities perturbed by 1 part in 10⁹: the chaotic noise
    /// floor.
    pub twin: ImpactRun,
    /// Runs at the larger dts (the first unstable one last, if any).
    pub runs: Vec<ImpactRun>,
    /// The engine's stable-dt estimate at the start \[s\].
    pub engine_estimate: f64,
    /// Viscous bound of the bonded packing, 2/λ_max(M⁻¹C), and the smallest two-body 2m*/c
    /// over its bonds (wet; None for dry) \[s\].
    pub packing_bound: Option<(f64, f64)>,
    /// Simulated time of every run \[s\].
    pub end_time: f64,
}

impl Ladder {
    /// Errors of each ladder run against the reference.
    pub fn errors(&self) -> Vec<ImpactErrors> {
        self.runs
            .iter()
            .map(|r| impact_errors(r, &self.reference))
            .collect()
    }
    /// Errors of the twin against the reference: what no dt can be judged below.
    pub fn noise_floor(&self) -> ImpactErrors {
        impact_errors(&self.twin, &self.reference)
    }
    /// Largest dt whose errors stay below `tolerance` (with every smaller dt) \[s\].
    pub fn largest_accurate_dt(&self, tolerance: f64) -> Option<f64> {
        let mut best = None;
        for (r, e) in self.runs.iter().zip(self.errors()) {
            if e.max() < tolerance {
                best = Some(r.dt);
            } else {
                break;
            }
        }
        best
    }
}

/// Settings of one agglomerate's ladder.
#[derive(Debug, Clone)]
pub struct LadderSettings {
    /// Impact speed [m/s].
    pub velocity: f64,
    /// Gap between the wall and the lowest sphere at t = 0 \[m\].
    pub gap: f64,
    /// Smallest dt (the reference and its twin) \[s\].
    pub reference_dt: f64,
    /// The ladder, run in order until the first unstable dt \[s\].
    pub dts: Vec<f64>,
    /// Simulated time in units of (gap + R)/V.
    pub horizon: f64,
    /// Kinetic-energy samples.
    pub samples: usize,
}

/// Simulated time of the study for `agg`: `horizon` (gap + R)/V, R the equivalent radius,
/// rounded up to a multiple of 100 ns so that every ladder step divides it \[s\].
pub fn end_time(agg: &AgglomerateFile, s: &LadderSettings) -> f64 {
    let radius = equivalent_radius(&agg.state.particles);
    let t = s.horizon * (s.gap + radius) / s.velocity;
    (t / 100e-9).ceil() * 100e-9
}

/// Runs the ladder of `agg` (impact set up by [`Impact::new`], the pipeline's `capdem impact`
/// setup). `progress` gets each finished run.
pub fn study_agglomerate(
    label: &str,
    agg: &AgglomerateFile,
    s: &LadderSettings,
    mut progress: impl FnMut(&ImpactRun),
) -> Result<Ladder, Box<dyn std::error::Error>> {
    let end = end_time(agg, s);
    let setup = |dt: f64| Impact::new(agg, s.velocity, Some(dt), None, s.gap);
    let first = setup(s.reference_dt)?;
    let initial = first.ck.initial_bonds.clone();
    let ke0 = first.ck.incident_kinetic_energy;
    let engine_estimate = first.sim.stable_time_step_estimate();
    let packing_bound = agg
        .law
        .viscous()
        .then(|| viscous_bound_of_packing(&first.sim.particles, &initial, &agg.materials.liquid));
    let bond_energy =
        total_bond_energy(&first.sim.particles, &initial, &BondModel::thesis(agg.kind));
    let reference = run_impact(first.sim, &initial, ke0, end, s.samples);
    progress(&reference);
    let mut twin_sim = setup(s.reference_dt)?.sim;
    perturb(&mut twin_sim);
    let twin = run_impact(twin_sim, &initial, ke0, end, s.samples);
    progress(&twin);
    let mut runs = Vec::new();
    for &dt in &s.dts {
        let r = run_impact(setup(dt)?.sim, &initial, ke0, end, s.samples);
        progress(&r);
        let unstable = r.unstable.is_some();
        runs.push(r);
        if unstable {
            break;
        }
    }
    Ok(Ladder {
        label: label.to_string(),
        particles: agg.state.particles.len(),
        initial_bonds: initial.len(),
        incident_energy: ke0,
        bond_energy,
        reference,
        twin,
        runs,
        engine_estimate,
        packing_bound,
        end_time: end,
    })
}

/// Stability bound of the explicit viscous dampers of a bonded packing \[s\]: 2/λ_max of
/// M⁻¹C, with C = Σ_bonds c_ij (e_i − e_j)(e_i − e_j)ᵀ ⊗ n_ij n_ijᵀ the normal lubrication
/// damping (eq 55 at H_min: c = 6πμR*²/H_min, H_min = ratio·R*) of every bond in contact and M
/// the particle masses. λ_max by power iteration on the symmetric M^{-1/2} C M^{-1/2}. For
/// one pair it is the two-body 2m*/c; a particle damped by several bonds at once lowers it
/// (the nodal bound of explicit finite elements: Gershgorin gives min_i m_i/Σ_j c_ij).
/// Returns (2/λ_max, the smallest two-body 2m*/c over the bonds).
pub fn viscous_bound_of_packing(
    particles: &crate::state::Particles,
    bonds: &[(u32, u32)],
    liquid: &crate::material::Liquid,
) -> (f64, f64) {
    use crate::state::Vec3;
    let p = particles;
    let n = p.len();
    let damping = |i: usize, j: usize| {
        let r = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        6.0 * std::f64::consts::PI * liquid.viscosity * r / liquid.min_separation_ratio
    };
    let pair_bound = bonds
        .iter()
        .map(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            2.0 * p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]) / damping(i, j)
        })
        .fold(f64::INFINITY, f64::min);
    let inv_sqrt_m: Vec<f64> = p.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    // y = M^{-1/2} C M^{-1/2} x.
    let apply = |x: &[Vec3]| -> Vec<Vec3> {
        let mut y = vec![Vec3::zeros(); n];
        for &(i, j) in bonds {
            let (i, j) = (i as usize, j as usize);
            let d = p.position[j] - p.position[i];
            let normal = d / d.norm();
            let rel = (x[i] * inv_sqrt_m[i] - x[j] * inv_sqrt_m[j]).dot(&normal);
            let f = damping(i, j) * rel * normal;
            y[i] += f * inv_sqrt_m[i];
            y[j] -= f * inv_sqrt_m[j];
        }
        y
    };
    let mut x: Vec<Vec3> = (0..n)
        .map(|i| {
            Vec3::new(
                1.0 + (i % 7) as f64,
                1.0 + (i % 5) as f64,
                1.0 + (i % 3) as f64,
            )
        })
        .collect();
    let mut lambda = 0.0;
    for _ in 0..2000 {
        let y = apply(&x);
        let norm = y.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt();
        let xn = x.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt();
        let next = norm / xn;
        x = y.iter().map(|v| v / norm).collect();
        if (next - lambda).abs() <= 1e-10 * next {
            lambda = next;
            break;
        }
        lambda = next;
    }
    (2.0 / lambda, pair_bound)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::LawKind;
    use crate::engine::{SimConfig, Wall};
    use crate::state::{Particles, Vec3};

    /// Two touching JKR spheres (one bond) flying at a wall.
    fn doublet(dt: f64) -> Simulation {
        let mut p = Particles::default();
        let r = 11e-6;
        p.push(Vec3::new(0.0, 0.0, r + 1e-7), r, 2500.0, 0);
        // 0.1 nm overlap: the JKR contact forms at touching.
        p.push(Vec3::new(0.0, 0.0, 3.0 * r + 1e-7 - 1e-10), r, 2500.0, 0);
        for v in p.velocity.iter_mut() {
            *v = Vec3::new(0.0, 0.0, -0.3);
        }
        let mut config = SimConfig::new(LawKind::DryJkr, dt);
        config.wall = Some(Wall {
            point: Vec3::zeros(),
            normal: Vec3::z(),
        });
        Simulation::new(config, p).unwrap()
    }

    #[test]
    fn doublet_impact_observables_and_self_error() {
        let sim = doublet(1e-9);
        let (bonds, wall) = bonds_and_wall_contacts(&sim);
        assert_eq!(bonds, vec![(0, 1)]);
        assert!(wall.is_empty());
        let ke0 = crate::analysis::kinetic_energy(&sim.particles);
        let r = run_impact(sim, &bonds, ke0, 5e-6, 50);
        assert!(r.unstable.is_none());
        assert_eq!(r.kinetic_history.len(), 51);
        assert!((r.kinetic_history[0] - 1.0).abs() < 1e-12);
        // Capture ratio is a fraction of two particles.
        assert!([0.0, 0.5, 1.0].contains(&r.end.capture_ratio));
        assert_eq!(impact_errors(&r, &r).max(), 0.0);
    }
}
