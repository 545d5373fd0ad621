//! Two-body collisions at a ladder of time steps: does the step the thesis chose (0.1 ns)
//! and the eq-61 rule (1 % of the Hertz contact time) hold up in simulation?
//!
//! A case is a head-on collision, particle–particle (equal spheres, centre of mass at rest)
//! or particle–wall, of one radius at one normal speed, under one of the thesis's laws:
//! Hertz–Mindlin with restitution damping (e = 0.25 pp, 0.3 pw, Table 3:1), dry JKR, or wet
//! (Hertz + pendular bridge + Nase lubrication, μ = 0.1 Pa·s, α_s = 1 %). The bodies start
//! touching (δ = 0) and approaching, so contact onset falls exactly on a step for every dt
//! and only the integration and the release inside a step differ between time steps.
//!
//! Measured per run: the outcome (rebound, stuck, unstable), restitution (rebound speed over
//! impact speed once every contact and bridge is gone), contact duration (first interval of
//! solid overlap δ > 0, release interpolated linearly between steps), stopping overlap (the
//! overlap when the approach speed first falls to 1 % of v0, interpolated: the Hertz peak
//! overlap, or the viscous stopping distance ≈ v0 m*/c of a wet contact), peak overlap up to
//! the time cap (a stuck wet pair creeps towards its capillary equilibrium for ~100 µs), and
//! the normal relative-velocity history on [0, 2 t_c] (uniform samples plus geometric ones
//! from 0.01 ns, so the sub-nanosecond viscous stop is resolved). Errors are against the
//! smallest dt.
//!
//! Stability: a run is unstable when
//! - the engine reports a blow-up, or
//! - the normal relative speed ever exceeds 1.05 v0, at a full step or at the half step
//!   (the drift velocity, (δ_{n+1} − δ_n)/dt): more than the adhesive attraction can add
//!   (JKR and the capillary force add < 0.01 % here: `max_speed_ratio` of the reference runs
//!   in the CSV), so the integrator is pumping energy, or
//! - a step-to-step (period-2) oscillation of the normal velocity grows: the increment Δv
//!   changes sign and grows in magnitude (|Δv| > 10⁻⁴ v0) for 10 steps in a row, or
//!   persists (|Δv| > 10⁻³ v0, sign change at every step) for 500 steps in a row. This is
//!   the explicit damper above 2m*/c: its alternating mode grows by |dt c/m* − 1| > 1 a step
//!   until the gap opens past H_min, where c ∝ 1/H drops and the growth saturates (bounded,
//!   so no blow-up, but unphysical). Below 2m*/c the mode only decays (by ≤ 0.98 a step 2 %
//!   below the bound, starting from |1 − dt c/(2m*)| v0 ≈ 0 there), or
//! - the approach reverses within the first step (drift velocity v(dt/2) < 0). The bodies
//!   start touching, where only velocity-proportional forces act (Hertz and JKR give ≈ 0 at
//!   δ = 0), so v(dt/2) = v0 (1 − dt c/(2m*)) < 0 is the damper's dt > 2m*/c. Without this
//!   test a fast wet impact escapes the others: its first drift carries it past H_min, where
//!   c ∝ 1/H is small enough to be stable, and the run ends bounded but wrong.

use crate::contact::LawKind;
use crate::engine::scenes::{normal_state, on_wall, pair};
use crate::engine::{Simulation, SimulationError};
use crate::material::{Materials, PairTable, reduced_mass, reduced_radius};
use crate::timestep::{hertz_contact_time, hertz_max_overlap, hertz_normal_stiffness};
use std::f64::consts::PI;
use std::time::Instant;

/// Liquid content α_s of the wet cases (1 %, the thesis's wettest; the kit's value).
pub const LIQUID_CONTENT: f64 = 0.01;
/// Speed gain over the impact speed beyond which a run counts as unstable (see module doc).
pub const ENERGY_GAIN_LIMIT: f64 = 1.05;
/// Density of the particles [kg/m³] (Table 3:1), as in the verification kit's scenes.
const DENSITY: f64 = 2500.0;
/// Uniform and geometric samples of the velocity history on [0, 2 t_c].
const HISTORY_UNIFORM: usize = 400;
const HISTORY_GEOMETRIC: usize = 200;
/// First geometric sample time [s] (the reference step).
const HISTORY_FIRST: f64 = 0.01e-9;
/// Period-2 oscillation: amplitude threshold (fraction of v0) and steps of growth; amplitude
/// and steps of persistence.
const JITTER_AMPLITUDE: f64 = 1e-4;
const JITTER_STEPS: u32 = 10;
const PERSIST_AMPLITUDE: f64 = 1e-3;
const PERSIST_STEPS: u32 = 500;
/// Approach speed (fraction of v0) at which the impact counts as stopped.
const STOP_FRACTION: f64 = 0.01;

/// Collision partner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Geometry {
    /// Two equal spheres, head on.
    ParticleParticle,
    /// A sphere on the wall.
    ParticleWall,
}

impl Geometry {
    /// Short label for tables: `pp` or `pw`.
    pub fn label(self) -> &'static str {
        match self {
            Geometry::ParticleParticle => "pp",
            Geometry::ParticleWall => "pw",
        }
    }
}

/// Contact model of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Model {
    /// Hertz–Mindlin with restitution damping and rolling resistance.
    Hertz,
    /// Dry JKR with Mindlin friction and rolling resistance.
    Jkr,
    /// Hertz + pendular bridge + Nase viscous force.
    Wet,
}

impl Model {
    /// Every model, in table order.
    pub const ALL: [Model; 3] = [Model::Hertz, Model::Jkr, Model::Wet];
    /// The contact law it runs.
    pub fn law(self) -> LawKind {
        match self {
            Model::Hertz => LawKind::Hertz,
            Model::Jkr => LawKind::DryJkr,
            Model::Wet => LawKind::WetHertzBridge,
        }
    }
    /// Short label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Model::Hertz => "hertz",
            Model::Jkr => "jkr",
            Model::Wet => "wet",
        }
    }
}

/// One collision: geometry, model, particle radius \[m\], impact normal speed [m/s].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Case {
    /// Partner: another sphere or the wall.
    pub geometry: Geometry,
    /// Contact model.
    pub model: Model,
    /// Particle radius \[m\].
    pub radius: f64,
    /// Impact normal speed [m/s].
    pub speed: f64,
}

/// The time scales of a case, each a candidate for what limits the step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CaseScales {
    /// Reduced mass m* of the contact \[kg\].
    pub reduced_mass: f64,
    /// Reduced radius R* of the contact \[m\].
    pub reduced_radius: f64,
    /// Effective modulus E* of the contact (eq 10) \[Pa\].
    pub modulus: f64,
    /// Hertz contact time, eq 61 \[s\].
    pub hertz_contact_time: f64,
    /// Spring bound of velocity Verlet, 2√(m*/S_n) at the Hertz peak overlap (eq 8) \[s\].
    pub spring_bound: f64,
    /// Damper bound of the restitution damping, 2m*/γ_n at the Hertz peak overlap \[s\].
    pub restitution_damper_bound: f64,
    /// Viscous relaxation time m*/c, c = 6πμR*²/H_min (wet only) \[s\].
    pub viscous_relaxation: Option<f64>,
    /// Central-difference bound of the damped spring, (2/ω)(√(1+ζ²) − ζ) with ω = √(k/m*),
    /// ζ = (γ_n + c)/(2√(k m*)) (Belytschko, Liu & Moran, Nonlinear Finite Elements, §6.3),
    /// with k, γ_n at the Hertz peak overlap and c the viscous coefficient (wet) \[s\].
    pub damped_bound: f64,
}

impl CaseScales {
    /// Explicit-damper bound 2m*/c of the viscous term (wet only) \[s\].
    pub fn viscous_bound(&self) -> Option<f64> {
        self.viscous_relaxation.map(|t| 2.0 * t)
    }

    /// The predicted stable limit (the damped-spring bound) and the term that sets it: the
    /// one whose own bound (spring 2√(m*/k), restitution damper 2m*/γ, viscous 2m*/c) is
    /// smallest.
    pub fn limiting(&self) -> (f64, &'static str) {
        let mut term = (self.spring_bound, "Hertz spring (damped)");
        if self.restitution_damper_bound < term.0 {
            term = (self.restitution_damper_bound, "restitution damper");
        }
        if let Some(v) = self.viscous_bound()
            && v < term.0
        {
            term = (v, "viscous 2m*/c");
        }
        (self.damped_bound, term.1)
    }
}

impl Case {
    /// Table 3:1 materials (e = 0.25 pp, 0.3 pw; μ = 0.1 Pa·s).
    pub fn materials(&self) -> Materials {
        Materials::table_3_1()
    }

    /// Label for tables, e.g. `hertz pw r=11µm v=5.2m/s`.
    pub fn label(&self) -> String {
        format!(
            "{} {} r={:.0}µm v={}m/s",
            self.model.label(),
            self.geometry.label(),
            self.radius * 1e6,
            self.speed
        )
    }

    /// The case's time scales.
    pub fn scales(&self) -> CaseScales {
        let materials = self.materials();
        let table = PairTable::new(&materials);
        let m = DENSITY * 4.0 / 3.0 * PI * self.radius.powi(3);
        let (pm, m_eff, r_eff) = match self.geometry {
            Geometry::ParticleParticle => (
                *table.particle_particle(0, 0),
                reduced_mass(m, Some(m)),
                reduced_radius(self.radius, Some(self.radius)),
            ),
            Geometry::ParticleWall => (*table.particle_wall(0), m, self.radius),
        };
        let peak = hertz_max_overlap(m_eff, pm.e_star, r_eff, self.speed);
        let k = hertz_normal_stiffness(pm.e_star, r_eff, peak);
        let gamma = crate::contact::restitution_damping(pm.beta, k, m_eff);
        let viscous_relaxation = (self.model == Model::Wet).then(|| {
            crate::timestep::viscous_relaxation_time(
                m_eff,
                r_eff,
                materials.liquid.viscosity,
                materials.liquid.min_separation_ratio,
            )
        });
        let c = viscous_relaxation.map_or(0.0, |t| m_eff / t);
        let zeta = (gamma + c) / (2.0 * (k * m_eff).sqrt());
        let damped_bound = 2.0 * (m_eff / k).sqrt() * ((1.0 + zeta * zeta).sqrt() - zeta);
        CaseScales {
            damped_bound,
            reduced_mass: m_eff,
            reduced_radius: r_eff,
            modulus: pm.e_star,
            hertz_contact_time: hertz_contact_time(m_eff, pm.e_star, r_eff, self.speed),
            spring_bound: 2.0 * (m_eff / k).sqrt(),
            restitution_damper_bound: if gamma > 0.0 {
                2.0 * m_eff / gamma
            } else {
                f64::INFINITY
            },
            viscous_relaxation,
        }
    }

    /// Simulated time cap: 40 eq-61 contact times (a wet rebound must also stretch its
    /// bridge to rupture; a stuck pair is classified at the cap) \[s\].
    pub fn max_time(&self) -> f64 {
        40.0 * self.scales().hertz_contact_time
    }

    /// The scene at time step `dt`: touching, approaching at `speed`.
    pub fn simulation(&self, dt: f64) -> Simulation {
        let law = self.model.law();
        let mut sim = match self.geometry {
            Geometry::ParticleParticle => pair(
                law,
                self.materials(),
                (self.radius, self.radius),
                0.0,
                self.speed,
                dt,
            ),
            Geometry::ParticleWall => {
                on_wall(law, self.materials(), self.radius, 0.0, self.speed, dt)
            }
        };
        if self.model == Model::Wet {
            sim.set_liquid_content(LIQUID_CONTENT)
                .expect("no bridge exists before the liquid is set");
        }
        sim
    }
}

/// What a run ended in.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Outcome {
    /// The bodies separated: no contact, no bridge, moving apart.
    Rebound,
    /// Still in contact (or bridged) at the time cap.
    Stuck,
    /// Blow-up or energy gain (reason).
    Unstable(String),
}

impl Outcome {
    /// Short label for tables.
    pub fn label(&self) -> &'static str {
        match self {
            Outcome::Rebound => "rebound",
            Outcome::Stuck => "stuck",
            Outcome::Unstable(_) => "unstable",
        }
    }
    /// Whether the run blew up or gained energy.
    pub fn is_unstable(&self) -> bool {
        matches!(self, Outcome::Unstable(_))
    }
}

/// One run of one case at one dt.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Run {
    /// Time step \[s\].
    pub dt: f64,
    /// How the run ended.
    pub outcome: Outcome,
    /// Rebound speed / impact speed (0 when stuck, NaN when unstable).
    pub restitution: f64,
    /// Duration of the first solid contact δ > 0 \[s\] (NaN if it never ends).
    pub contact_duration: f64,
    /// Overlap when the approach speed first falls to 1 % of v0 \[m\].
    pub stopping_overlap: f64,
    /// Largest overlap up to the end of the run \[m\].
    pub peak_overlap: f64,
    /// Largest normal relative speed over the impact speed.
    pub max_speed_ratio: f64,
    /// Normal approach speed at [`history_times`] [m/s] (linear interpolation between steps;
    /// NaN after the run's end if it was unstable).
    #[serde(skip)]
    pub history: Vec<f64>,
    /// Steps run.
    pub steps: u64,
    /// Wall-clock time of the run \[s\].
    pub wall_time: f64,
}

/// Sample times of the velocity history of `case`: uniform on [0, 2 t_c] and geometric from
/// 0.01 ns to 2 t_c, merged \[s\].
pub fn history_times(case: &Case) -> Vec<f64> {
    let window = 2.0 * case.scales().hertz_contact_time;
    let mut t: Vec<f64> = (0..=HISTORY_UNIFORM)
        .map(|k| window * k as f64 / HISTORY_UNIFORM as f64)
        .chain((0..HISTORY_GEOMETRIC).map(|k| {
            HISTORY_FIRST * (window / HISTORY_FIRST).powf(k as f64 / HISTORY_GEOMETRIC as f64)
        }))
        .collect();
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// Runs `case` at `dt` until separation, instability or the time cap.
pub fn run(case: &Case, dt: f64) -> Run {
    let start = Instant::now();
    let mut sim = case.simulation(dt);
    let times = history_times(case);
    let v0 = case.speed;
    let mut history = Vec::with_capacity(times.len());
    history.push(v0);
    let (mut v_prev, mut t_prev) = (v0, 0.0);
    let (mut peak, mut max_speed) = (0.0f64, v0);
    let (mut contact_duration, mut stopping_overlap) = (f64::NAN, f64::NAN);
    let mut overlap_prev = 0.0;
    let (mut dv_prev, mut jitter, mut persist) = (0.0f64, 0u32, 0u32);
    let max_steps = (case.max_time() / dt).ceil() as u64;
    let mut outcome = Outcome::Stuck;
    let mut restitution = 0.0;
    for _ in 0..max_steps {
        if let Err(SimulationError::BlowUp { reason, .. }) = sim.step() {
            outcome = Outcome::Unstable(format!("blow-up: {reason}"));
            break;
        }
        let (vn, overlap) = normal_state(&sim);
        let t = sim.time();
        while history.len() < times.len() && times[history.len()] <= t {
            let ts = times[history.len()];
            history.push(v_prev + (vn - v_prev) * (ts - t_prev) / (t - t_prev));
        }
        peak = peak.max(overlap);
        // Drift velocity of this step, v(t − dt/2): head-on, so dδ/dt is the approach speed.
        let v_half = (overlap - overlap_prev) / dt;
        max_speed = max_speed.max(vn.abs()).max(v_half.abs());
        if sim.steps() == 1 && v_half < 0.0 {
            outcome = Outcome::Unstable(format!(
                "approach reversed in the first step: v(dt/2) = {:.3} v0 (damper dt > 2m*/c)",
                v_half / v0
            ));
            break;
        }
        if max_speed > ENERGY_GAIN_LIMIT * v0 {
            outcome = Outcome::Unstable(format!(
                "energy gain: normal speed {:.3} v0 at t = {:.3e} s",
                max_speed / v0,
                t
            ));
            break;
        }
        let dv = vn - v_prev;
        if dv * dv_prev < 0.0 && dv.abs() > dv_prev.abs() && dv.abs() > JITTER_AMPLITUDE * v0 {
            jitter += 1;
            if jitter >= JITTER_STEPS {
                outcome = Outcome::Unstable(format!(
                    "period-2 oscillation grew for {JITTER_STEPS} steps (|Δv| = {:.2e} v0) at t = {:.3e} s",
                    dv.abs() / v0,
                    t
                ));
                break;
            }
        } else {
            jitter = 0;
        }
        if dv * dv_prev < 0.0 && dv.abs() > PERSIST_AMPLITUDE * v0 {
            persist += 1;
            if persist >= PERSIST_STEPS {
                outcome = Outcome::Unstable(format!(
                    "period-2 oscillation persisted {PERSIST_STEPS} steps (|Δv| = {:.2e} v0) at t = {:.3e} s",
                    dv.abs() / v0,
                    t
                ));
                break;
            }
        } else {
            persist = 0;
        }
        if stopping_overlap.is_nan() && vn <= STOP_FRACTION * v0 {
            // First fall to 1 % of v0 between the last two steps: interpolate δ.
            let s = (v_prev - STOP_FRACTION * v0) / (v_prev - vn);
            stopping_overlap = overlap_prev + s * (overlap - overlap_prev);
        }
        if contact_duration.is_nan() && overlap <= 0.0 && overlap_prev > 0.0 {
            // Release between the last two steps: linear interpolation of δ(t).
            contact_duration = t - dt * overlap.abs() / (overlap_prev - overlap);
        }
        (v_prev, t_prev, dv_prev, overlap_prev) = (vn, t, dv, overlap);
        if sim.contacts().next().is_none() && vn < 0.0 {
            outcome = Outcome::Rebound;
            restitution = -vn / v0;
            break;
        }
    }
    if outcome.is_unstable() {
        restitution = f64::NAN;
    }
    // After a rebound the bodies fly free (no force): the last speed holds; a stuck run
    // reached the cap after the window; an unstable one has no history past its end.
    while history.len() < times.len() {
        history.push(if outcome.is_unstable() {
            f64::NAN
        } else {
            v_prev
        });
    }
    Run {
        dt,
        outcome,
        restitution,
        contact_duration,
        stopping_overlap,
        peak_overlap: peak,
        max_speed_ratio: max_speed / v0,
        history,
        steps: sim.steps(),
        wall_time: start.elapsed().as_secs_f64(),
    }
}

/// Relative errors of a run against the reference (smallest dt) run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Errors {
    /// |Δe|/e_ref (absolute |Δe| when the reference sticks, e_ref = 0).
    pub restitution: f64,
    /// |Δt_contact|/t_ref (0 when neither run's first contact ends).
    pub contact_duration: f64,
    /// |Δδ_stop|/δ_stop,ref, the overlap when the approach has stopped.
    pub stopping_overlap: f64,
    /// |Δδ_peak|/δ_peak,ref.
    pub peak_overlap: f64,
    /// max_t |v(t) − v_ref(t)| / v0 on [0, 2 t_c].
    pub history: f64,
}

impl Errors {
    /// The largest of the four; infinite when the outcome differs or the run is unstable.
    pub fn max(&self) -> f64 {
        [
            self.restitution,
            self.contact_duration,
            self.stopping_overlap,
            self.peak_overlap,
            self.history,
        ]
        .into_iter()
        .fold(
            0.0,
            |a, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
        )
    }
}

/// Errors of `run` against `reference`.
pub fn errors(run: &Run, reference: &Run, v0: f64) -> Errors {
    if run.outcome.is_unstable() || run.outcome.label() != reference.outcome.label() {
        return Errors {
            restitution: f64::INFINITY,
            contact_duration: f64::INFINITY,
            stopping_overlap: f64::INFINITY,
            peak_overlap: f64::INFINITY,
            history: f64::INFINITY,
        };
    }
    let rel = |a: f64, b: f64| {
        if a.is_nan() && b.is_nan() {
            0.0
        } else if b == 0.0 {
            a.abs()
        } else {
            ((a - b) / b).abs()
        }
    };
    let history = run
        .history
        .iter()
        .zip(&reference.history)
        .map(|(a, b)| (a - b).abs() / v0)
        .fold(0.0, f64::max);
    Errors {
        restitution: rel(run.restitution, reference.restitution),
        contact_duration: rel(run.contact_duration, reference.contact_duration),
        stopping_overlap: rel(run.stopping_overlap, reference.stopping_overlap),
        peak_overlap: rel(run.peak_overlap, reference.peak_overlap),
        history,
    }
}

/// Largest stable dt between a stable `lo` and an unstable `hi` \[s\], by geometric bisection
/// to a ratio hi/lo ≤ 1 + `rel_width`. Returns (lo, hi).
pub fn stability_limit(case: &Case, mut lo: f64, mut hi: f64, rel_width: f64) -> (f64, f64) {
    while hi / lo > 1.0 + rel_width {
        let mid = (lo * hi).sqrt();
        if run(case, mid).outcome.is_unstable() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (lo, hi)
}

/// The study's cases: pp and pw, the smallest and largest radius (11, 44 µm), the three
/// models, impact speeds 0.5–5.2 m/s.
pub fn cases(radii: &[f64], speeds: &[f64]) -> Vec<Case> {
    let mut out = Vec::new();
    for model in Model::ALL {
        for geometry in [Geometry::ParticleParticle, Geometry::ParticleWall] {
            for &radius in radii {
                for &speed in speeds {
                    out.push(Case {
                        geometry,
                        model,
                        radius,
                        speed,
                    });
                }
            }
        }
    }
    out
}

/// The ladder of the study \[s\]: the reference 0.01 ns, 0.02, 0.05, the thesis's 0.1 ns, then
/// 0.2–5 ns and on (1-2-5) until unstable. The reference is ten times below the thesis's step
/// because the wet stop is first order in dt (error ≈ dt c/(2m*)): against a reference only
/// twice smaller, the error of 0.1 ns would read half its size.
pub fn ladder() -> Vec<f64> {
    // From decimal text, so that 0.1 ns is the double nearest 1e-10 (not 10 × 1e-11).
    (-11..-5)
        .flat_map(|k| [1, 2, 5].map(|m| format!("{m}e{k}").parse::<f64>().unwrap()))
        .collect()
}

/// Everything measured for one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its time scales.
    pub scales: CaseScales,
    /// Runs at the ladder's dts, up to and including the first unstable one.
    pub runs: Vec<Run>,
    /// Errors of each run against `runs[0]`.
    pub errors: Vec<Errors>,
    /// Bracket of the largest stable dt (lo stable, hi unstable) \[s\]; None if the whole
    /// ladder stayed stable.
    pub stability: Option<(f64, f64)>,
}

impl CaseResult {
    /// Largest ladder dt whose error stays below `tolerance` with every smaller dt too \[s\].
    pub fn largest_accurate_dt(&self, tolerance: f64) -> Option<f64> {
        let mut best = None;
        for (r, e) in self.runs.iter().zip(&self.errors).skip(1) {
            if e.max() < tolerance {
                best = Some(r.dt);
            } else {
                break;
            }
        }
        best
    }
}

/// Runs one case through the ladder and brackets its stability limit (`rel_width` of the
/// bisection; 0 skips it).
pub fn study_case(case: &Case, ladder: &[f64], rel_width: f64) -> CaseResult {
    let mut runs: Vec<Run> = Vec::new();
    for &dt in ladder {
        let r = run(case, dt);
        let unstable = r.outcome.is_unstable();
        runs.push(r);
        if unstable {
            break;
        }
    }
    let errors = runs
        .iter()
        .map(|r| errors(r, &runs[0], case.speed))
        .collect();
    let stability = match runs.last() {
        Some(last) if last.outcome.is_unstable() && runs.len() >= 2 => {
            let lo = runs[runs.len() - 2].dt;
            Some(if rel_width > 0.0 {
                stability_limit(case, lo, last.dt, rel_width)
            } else {
                (lo, last.dt)
            })
        }
        _ => None,
    };
    CaseResult {
        case: *case,
        scales: case.scales(),
        runs,
        errors,
        stability,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ladder_starts_at_reference_and_thesis_step() {
        let l = ladder();
        assert_eq!(l[0], 1e-11);
        assert_eq!(l[3], 1e-10);
        assert!(l.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn errors_of_a_run_against_itself_are_zero_and_unstable_is_infinite() {
        let case = Case {
            geometry: Geometry::ParticleWall,
            model: Model::Hertz,
            radius: 11e-6,
            speed: 2.0,
        };
        let r = run(&case, 2e-9);
        assert_eq!(r.outcome, Outcome::Rebound);
        assert_eq!(errors(&r, &r, 2.0).max(), 0.0);
        let mut bad = r.clone();
        bad.outcome = Outcome::Unstable("test".into());
        assert_eq!(errors(&bad, &r, 2.0).max(), f64::INFINITY);
    }

    #[test]
    fn wet_scales_limit_by_viscous_term() {
        let case = Case {
            geometry: Geometry::ParticleParticle,
            model: Model::Wet,
            radius: 11e-6,
            speed: 5.2,
        };
        let (bound, term) = case.scales().limiting();
        assert_eq!(term, "viscous 2m*/c");
        // 2 × 0.672 ns (paper/tables/timestep.md), lowered slightly by the spring and the
        // restitution damping in the damped-spring bound.
        let viscous = case.scales().viscous_bound().unwrap();
        assert!((viscous - 1.344e-9).abs() < 0.01e-9, "{viscous}");
        assert!(bound < viscous && bound > 0.99 * viscous, "{bound}");
    }
}
