//! Scene files (TOML, SI units): everything a run depends on, in one documented file.
//!
//! A scene holds the materials (particle, wall, particle–particle and particle–wall
//! interactions, the liquid), the size distribution, the formation, wetting and impact
//! settings (time-step rules, stopping rule, output cadence), the contact laws and their
//! conventions. Every key is optional: what a file leaves out takes the thesis's value
//! ([`Scene::thesis`]; `capdem scene thesis` writes it with the source of every value, and
//! `capdem scene reference` lists every field). Unknown keys, wrong types, wrong array lengths,
//! non-finite or out-of-range values and inconsistent combinations are refused with an error
//! that names the line, the field, the value and the valid range ([`SceneError`]).
//!
//! Two uses:
//! - the pipeline (`capdem form`, `wet`, `impact`, `sweep plan`, `export` with `--scene`):
//!   [`Scene::materials`], [`Scene::formation_settings`], [`Scene::conventions_for`], ...;
//! - an explicit-particle scene (`law`, `time_step` and `[[particles]]`): [`load`] builds the
//!   [`Simulation`].

pub mod derived;
pub mod locate;
pub mod protocol;
pub mod reference;

use crate::analysis::stopping::StoppingRule;
use crate::contact::{
    BridgeForce, BridgeRupture, ContactForceRadius, Conventions, ConventionsPreset, FrictionLimit,
    JkrBreak, LawKind,
};
use crate::engine::{SimConfig, Simulation, ViscousIntegration, Wall};
use crate::error::{InputError, check};
use crate::material::{Interaction, Liquid, Material, Materials};
use crate::size_distribution::{SizeClass, SizeDistribution, SplitMix64};
use crate::state::{Particles, Vec3};
use protocol::{FormationSettings, RestCriterion};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a scene was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// Not valid TOML, a wrong type, a missing key or an unknown key (toml's message, which
    /// names the line and shows the offending text).
    #[error("scene file: {0}")]
    Parse(String),
    /// A value out of range, or an inconsistent combination, at `line` of the file when known.
    #[error("{}{error}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    Input {
        /// 1-based line of the offending key, when the scene came from a file.
        line: Option<usize>,
        /// The field, value and valid range that were refused.
        error: InputError,
    },
    /// The scene file could not be read.
    #[error("cannot read scene file {path}: {message}")]
    Read {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        message: String,
    },
}

impl From<InputError> for SceneError {
    fn from(error: InputError) -> Self {
        SceneError::Input { line: None, error }
    }
}

/// One solid material as written; unset keys take the Table 3:1 value of that solid.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus E \[Pa\].
    pub young_modulus: Option<f64>,
    /// Poisson's ratio ν [-].
    pub poisson_ratio: Option<f64>,
    /// Density [kg/m³].
    pub density: Option<f64>,
    /// Work of adhesion W of the solid (JKR, eqs 13–15; a pair takes √(W_i W_j), eq 58)
    /// [J/m²]. `surface_energy` is accepted as its older name.
    #[serde(alias = "surface_energy")]
    pub work_of_adhesion: Option<f64>,
    /// Contact angle θ of the liquid on this solid \[degrees\].
    pub contact_angle_deg: Option<f64>,
}

impl MaterialSpec {
    fn over(&self, d: Material) -> Material {
        Material {
            young_modulus: self.young_modulus.unwrap_or(d.young_modulus),
            poisson_ratio: self.poisson_ratio.unwrap_or(d.poisson_ratio),
            density: self.density.unwrap_or(d.density),
            surface_energy: self.work_of_adhesion.unwrap_or(d.surface_energy),
            contact_angle: self
                .contact_angle_deg
                .map(f64::to_radians)
                .unwrap_or(d.contact_angle),
        }
    }

    /// Every key set, from a material.
    pub fn of(m: &Material) -> Self {
        MaterialSpec {
            young_modulus: Some(m.young_modulus),
            poisson_ratio: Some(m.poisson_ratio),
            density: Some(m.density),
            work_of_adhesion: Some(m.surface_energy),
            contact_angle_deg: Some(m.contact_angle.to_degrees()),
        }
    }
}

/// One interaction (particle–particle or particle–wall) as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// Coefficient of restitution e [-].
    pub restitution: Option<f64>,
    /// Sliding friction coefficient μ [-].
    pub friction: Option<f64>,
    /// Rolling friction coefficient μ_r [-].
    pub rolling_friction: Option<f64>,
}

impl InteractionSpec {
    fn over(&self, d: Interaction) -> Interaction {
        Interaction {
            restitution: self.restitution.unwrap_or(d.restitution),
            friction: self.friction.unwrap_or(d.friction),
            rolling_friction: self.rolling_friction.unwrap_or(d.rolling_friction),
        }
    }

    fn of(i: &Interaction) -> Self {
        InteractionSpec {
            restitution: Some(i.restitution),
            friction: Some(i.friction),
            rolling_friction: Some(i.rolling_friction),
        }
    }
}

/// The liquid as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiquidSpec {
    /// Surface tension γ [N/m].
    pub surface_tension: Option<f64>,
    /// Dynamic viscosity μ [Pa·s].
    pub viscosity: Option<f64>,
    /// Fraction of a particle's initial surface liquid given to each bridge [-].
    pub bridge_share: Option<f64>,
    /// Minimum lubrication gap over R*, H_min / R* [-].
    pub min_separation_ratio: Option<f64>,
}

/// The contact laws of the pipeline's stages (presets; their conventions in `[conventions]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawsSpec {
    /// Law while forming the dry agglomerate.
    pub formation: LawKind,
    /// Law of the dry agglomerate (written into it; its impacts use it).
    pub dry: LawKind,
    /// Law of wet agglomerates (wetting and their impacts).
    pub wet: LawKind,
}

impl Default for LawsSpec {
    fn default() -> Self {
        LawsSpec {
            formation: LawKind::DryJkrFormation,
            dry: LawKind::DryJkr,
            wet: LawKind::WetHertzBridge,
        }
    }
}

/// The conventions as written: each unset one takes the named `preset`'s where it sets it
/// ([`ConventionsPreset`]), else the law preset's ([`LawKind::preset_conventions`]). A key set
/// beside a preset that sets it must agree with it ([`Scene::validate`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConventionsSpec {
    /// A named set of conventions (`lammps_matched`: LAMMPS's granular `jkr` break and
    /// friction limit).
    pub preset: Option<ConventionsPreset>,
    /// JKR: the normal force of the sliding and rolling limits
    /// ([`Conventions::friction_limit`]; docs/model.md §5).
    pub friction_limit: Option<FrictionLimit>,
    /// JKR: whether the normal dashpot acts at negative overlap
    /// ([`Conventions::dashpot_in_tension`]).
    pub dashpot_in_tension: Option<bool>,
    /// JKR: whether the tangential spring and the rolling torque act at negative overlap
    /// ([`Conventions::tangential_in_tension`]).
    pub tangential_in_tension: Option<bool>,
    /// JKR: where an attached contact breaks ([`Conventions::jkr_break`]).
    pub jkr_break: Option<JkrBreak>,
    /// Wet: whether the viscous force acts while the solids overlap, at H_min
    /// ([`Conventions::viscous_in_overlap`]).
    pub viscous_in_overlap: Option<bool>,
    /// Wet: the radius R of the in-contact force 2πRγ cos θ, eq 60
    /// ([`Conventions::contact_force_radius`]).
    pub contact_force_radius: Option<ContactForceRadius>,
    /// Wet: the capillary force across a gap ([`Conventions::bridge_force`]).
    pub bridge_force: Option<BridgeForce>,
    /// Wet: the rupture distance ([`Conventions::bridge_rupture`]).
    pub bridge_rupture: Option<BridgeRupture>,
}

impl ConventionsSpec {
    /// Every key set, from resolved conventions.
    pub fn of(c: &Conventions) -> Self {
        ConventionsSpec {
            preset: None,
            friction_limit: Some(c.friction_limit),
            dashpot_in_tension: Some(c.dashpot_in_tension),
            tangential_in_tension: Some(c.tangential_in_tension),
            jkr_break: Some(c.jkr_break),
            viscous_in_overlap: Some(c.viscous_in_overlap),
            contact_force_radius: Some(c.contact_force_radius),
            bridge_force: Some(c.bridge_force),
            bridge_rupture: Some(c.bridge_rupture),
        }
    }

    /// These conventions with `preset` in place of the keys it sets (those keys unset here);
    /// the other keys stay as written.
    pub fn with_preset(&self, preset: ConventionsPreset) -> Self {
        let mut c = ConventionsSpec {
            preset: Some(preset),
            ..*self
        };
        for key in preset.keys() {
            match *key {
                "friction_limit" => c.friction_limit = None,
                "jkr_break" => c.jkr_break = None,
                other => unreachable!("preset key {other} has no field here"),
            }
        }
        c
    }

    /// `law`'s preset conventions, with the named preset's and then the ones set here in their
    /// place.
    pub fn over(&self, law: LawKind) -> Conventions {
        let d = self
            .preset
            .unwrap_or_default()
            .over(law.preset_conventions());
        Conventions {
            friction_limit: self.friction_limit.unwrap_or(d.friction_limit),
            dashpot_in_tension: self.dashpot_in_tension.unwrap_or(d.dashpot_in_tension),
            tangential_in_tension: self
                .tangential_in_tension
                .unwrap_or(d.tangential_in_tension),
            jkr_break: self.jkr_break.unwrap_or(d.jkr_break),
            viscous_in_overlap: self.viscous_in_overlap.unwrap_or(d.viscous_in_overlap),
            contact_force_radius: self.contact_force_radius.unwrap_or(d.contact_force_radius),
            bridge_force: self.bridge_force.unwrap_or(d.bridge_force),
            bridge_rupture: self.bridge_rupture.unwrap_or(d.bridge_rupture),
        }
    }

    /// The keys set here, by their scene names.
    fn set_keys(&self) -> Vec<&'static str> {
        [
            ("friction_limit", self.friction_limit.is_some()),
            ("dashpot_in_tension", self.dashpot_in_tension.is_some()),
            (
                "tangential_in_tension",
                self.tangential_in_tension.is_some(),
            ),
            ("jkr_break", self.jkr_break.is_some()),
            ("viscous_in_overlap", self.viscous_in_overlap.is_some()),
            ("contact_force_radius", self.contact_force_radius.is_some()),
            ("bridge_force", self.bridge_force.is_some()),
            ("bridge_rupture", self.bridge_rupture.is_some()),
        ]
        .into_iter()
        .filter_map(|(key, set)| set.then_some(key))
        .collect()
    }
}

/// One radius class: radii uniform on [r_min, r_max], with either a share of the mass or a
/// particle count (all classes the same way).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassSpec {
    /// Smallest radius \[m\].
    pub r_min: f64,
    /// Largest radius \[m\].
    pub r_max: f64,
    /// Share of the total mass [-] (normalised over the classes).
    pub mass_share: Option<f64>,
    /// Number of particles of the class (their sum is the particle count).
    pub count: Option<usize>,
}

/// The particle size distribution: radius classes, or an explicit list of radii.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SizeDistributionSpec {
    /// Radius classes (default: Table 3:3).
    pub classes: Option<Vec<ClassSpec>>,
    /// Explicit radii \[m\], one per particle (instead of `classes`).
    pub radii: Option<Vec<f64>>,
}

/// Formation of the dry agglomerate (thesis 3.3.3; `agglomerate::formation`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FormationSpec {
    /// Number of particles.
    pub particles: usize,
    /// Random seed of the radii and the insertion.
    pub seed: u64,
    /// Solid volume fraction of the insertion sphere [-].
    pub insertion_packing: f64,
    /// Formation force over the class-averaged weight [-].
    pub force_factor: f64,
    /// Steps per eq-61 Hertz contact time of the two smallest particles (the step rule).
    pub steps_per_contact: f64,
    /// Impact speed of that contact time, a bound on formation speeds [m/s].
    pub reference_speed: f64,
    /// Fixed time step instead of the rule \[s\].
    pub time_step: Option<f64>,
    /// Cap on each stage's simulated time \[s\].
    pub max_stage_time: f64,
    /// When the forming agglomerate counts as at rest.
    pub rest: RestCriterion,
}

impl Default for FormationSpec {
    fn default() -> Self {
        let f = FormationSettings::default();
        FormationSpec {
            particles: f.particles,
            seed: f.seed,
            insertion_packing: f.insertion_packing,
            force_factor: f.force_factor,
            steps_per_contact: protocol::FORMATION_STEPS_PER_CONTACT,
            reference_speed: protocol::FORMATION_REFERENCE_SPEED,
            time_step: f.time_step,
            max_stage_time: f.max_stage_time,
            rest: RestCriterion::default(),
        }
    }
}

/// Wetting of a dry agglomerate (`agglomerate::wet`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WettingSpec {
    /// Liquid content α_s, liquid volume per particle volume (`capdem wet` needs it here or
    /// as `--liquid-content`) [-].
    pub liquid_content: Option<f64>,
    /// Fraction of the engine's stable-step estimate taken as the step (the step rule) [-].
    pub step_fraction: f64,
    /// Fixed time step instead of the rule \[s\].
    pub time_step: Option<f64>,
    /// Time integration of the viscous damping.
    pub viscous_integration: ViscousIntegration,
    /// Relative residual of the conjugate gradients (`implicit_global_iterative`) [-].
    /// Not written at its default, so that scenes written before it existed keep their text
    /// (and digest).
    #[serde(skip_serializing_if = "is_default_cg_tolerance")]
    pub cg_tolerance: f64,
    /// Cap on simulated time \[s\].
    pub max_time: f64,
    /// When the wetted agglomerate counts as at rest.
    pub rest: RestCriterion,
}

fn is_default_cg_tolerance(t: &f64) -> bool {
    *t == crate::engine::viscous::CG_TOLERANCE
}

impl Default for WettingSpec {
    fn default() -> Self {
        WettingSpec {
            liquid_content: None,
            step_fraction: protocol::WET_STEP_FRACTION,
            time_step: None,
            viscous_integration: ViscousIntegration::Explicit,
            cg_tolerance: crate::engine::viscous::CG_TOLERANCE,
            max_time: 5e-3,
            rest: RestCriterion::default(),
        }
    }
}

/// The stopping rule of an impact, in units of the run's own scales
/// (`impact::run::default_stopping`): t = (gap + R)/V with R the agglomerate's
/// equivalent radius and V the impact speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StoppingSpec {
    /// Simulated time before the plateau test, in units of t [-].
    pub min_time_factor: f64,
    /// Shortest plateau window \[s\].
    pub window_min: f64,
    /// Plateau window in units of R/V, if longer than `window_min` [-].
    pub window_factor: f64,
    /// Largest change of capture and damage ratio over the window [-].
    pub ratio_tolerance: f64,
    /// Kinetic-energy threshold and drift allowance, a fraction of the incident energy [-].
    pub kinetic_fraction: f64,
    /// Largest change of the fragmented share of the particles over the window [-].
    pub fragment_tolerance: f64,
    /// Time cap in units of t [-].
    pub max_time_factor: f64,
}

impl Default for StoppingSpec {
    fn default() -> Self {
        StoppingSpec {
            min_time_factor: 1.0,
            window_min: 10e-6,
            window_factor: 0.5,
            ratio_tolerance: 2e-3,
            kinetic_fraction: 0.01,
            fragment_tolerance: 2e-3,
            max_time_factor: 12.0,
        }
    }
}

impl StoppingSpec {
    /// The rule for an agglomerate of equivalent radius `radius` at `gap` and `velocity`.
    pub fn rule(&self, radius: f64, gap: f64, velocity: f64) -> StoppingRule {
        let t = (gap + radius) / velocity;
        StoppingRule {
            min_time: self.min_time_factor * t,
            window: self.window_min.max(self.window_factor * radius / velocity),
            ratio_tolerance: self.ratio_tolerance,
            kinetic_fraction: self.kinetic_fraction,
            fragment_tolerance: self.fragment_tolerance,
            max_time: self.max_time_factor * t,
        }
    }
}

/// One impact (`impact::run`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImpactSpec {
    /// Impact speed (`capdem impact` needs it here or as `--velocity`) [m/s].
    pub velocity: Option<f64>,
    /// Initial gap between the wall and the lowest sphere surface \[m\].
    pub gap: f64,
    /// Steps per eq-61 Hertz contact time of the stiffest likely contact (the dry step rule).
    pub steps_per_contact: f64,
    /// Wet: at most this fraction of the engine's stable-step estimate [-].
    pub wet_step_fraction: f64,
    /// Fixed time step instead of the rule \[s\].
    pub time_step: Option<f64>,
    /// Time integration of the viscous damping (wet).
    pub viscous_integration: ViscousIntegration,
    /// Relative residual of the conjugate gradients (`implicit_global_iterative`) [-].
    pub cg_tolerance: f64,
    /// Simulated time between analysis samples \[s\].
    pub sample_interval: f64,
    /// Samples between dumps (0: the first and last only).
    pub dump_every: u64,
    /// Samples between checkpoints (0: none).
    pub checkpoint_every: u64,
    /// Fixed time cap instead of the stopping rule's \[s\].
    pub max_time: Option<f64>,
    /// When the impact has reached its plateau (thesis 3.4: "until asymptotic values").
    pub stopping: StoppingSpec,
}

impl Default for ImpactSpec {
    fn default() -> Self {
        ImpactSpec {
            velocity: None,
            gap: 1e-6,
            steps_per_contact: protocol::IMPACT_STEPS_PER_CONTACT,
            wet_step_fraction: protocol::WET_STEP_FRACTION,
            time_step: None,
            viscous_integration: ViscousIntegration::Explicit,
            cg_tolerance: crate::engine::viscous::CG_TOLERANCE,
            sample_interval: 0.5e-6,
            dump_every: 20,
            checkpoint_every: 100,
            max_time: None,
            stopping: StoppingSpec::default(),
        }
    }
}

/// A plane wall (explicit-particle scenes; impacts strike the plane z = 0, normal +z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// A point of the plane \[m\].
    pub point: Vec<f64>,
    /// Normal towards the particles [-].
    pub normal: Vec<f64>,
}

/// One particle of an explicit-particle scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Centre \[m\].
    pub position: Vec<f64>,
    /// Velocity [m/s].
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
    /// Angular velocity [rad/s].
    #[serde(default)]
    pub angular_velocity: Option<Vec<f64>>,
    /// Radius \[m\].
    pub radius: f64,
    /// Index into `particle_materials`.
    #[serde(default)]
    pub material: u16,
}

/// A scene file as written. Plain values come before tables (TOML's order).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Explicit-particle scenes: the contact law preset.
    #[serde(default)]
    pub law: Option<LawKind>,
    /// Explicit-particle scenes: the fixed time step \[s\].
    #[serde(default)]
    pub time_step: Option<f64>,
    /// Explicit-particle scenes: initial surface liquid α_s, a fraction of each particle's
    /// volume [-].
    #[serde(default)]
    pub liquid_content: Option<f64>,
    /// The law presets of formation, dry and wet runs.
    #[serde(default)]
    pub laws: LawsSpec,
    /// The modelling conventions the thesis does not print (docs/model.md §5).
    #[serde(default)]
    pub conventions: ConventionsSpec,
    /// Particle materials (the pipeline uses the first).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub particle_materials: Vec<MaterialSpec>,
    /// The wall's solid (Table 3:1: glass).
    #[serde(default)]
    pub wall_material: MaterialSpec,
    /// Restitution and friction of particle–particle contacts.
    #[serde(default)]
    pub particle_particle: InteractionSpec,
    /// Restitution and friction of particle–wall contacts.
    #[serde(default)]
    pub particle_wall: InteractionSpec,
    /// The liquid of wet scenes.
    #[serde(default)]
    pub liquid: LiquidSpec,
    /// The particle radii (default: Table 3:3).
    #[serde(default)]
    pub size_distribution: SizeDistributionSpec,
    /// Formation of the dry agglomerate.
    #[serde(default)]
    pub formation: FormationSpec,
    /// Wetting of the dry agglomerate.
    #[serde(default)]
    pub wetting: WettingSpec,
    /// The wall impact.
    #[serde(default)]
    pub impact: ImpactSpec,
    /// Explicit-particle scenes: the wall, if any.
    #[serde(default)]
    pub wall: Option<WallSpec>,
    /// Explicit-particle scenes: the particles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub particles: Vec<ParticleSpec>,
}

/// A 3-vector from a scene array, refusing any other length.
fn vector(field: &str, v: &[f64]) -> Result<Vec3, InputError> {
    if v.len() != 3 {
        return Err(InputError::Malformed {
            field: field.into(),
            message: format!(
                "has {} components; a 3-vector [x, y, z] is expected",
                v.len()
            ),
        });
    }
    for (k, &x) in v.iter().enumerate() {
        check(&format!("{field}[{k}]"), x, "finite", |_| true)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

impl Scene {
    /// The thesis's scene, every key set (Tables 3:1, 3:3; thesis 3.3, 3.4 and capdem's choices
    /// where it prints none: see [`mod@reference`]).
    pub fn thesis() -> Self {
        let m = Materials::table_3_1();
        let l = m.liquid;
        let classes = SizeDistribution::thesis_table_3_3()
            .classes()
            .iter()
            .map(|c| ClassSpec {
                r_min: c.r_min,
                r_max: c.r_max,
                mass_share: Some(c.mass_share),
                count: None,
            })
            .collect();
        Scene {
            law: None,
            time_step: None,
            liquid_content: None,
            laws: LawsSpec::default(),
            conventions: ConventionsSpec::of(&Conventions::THESIS),
            particle_materials: vec![MaterialSpec::of(&m.particles[0])],
            wall_material: MaterialSpec::of(&m.wall),
            particle_particle: InteractionSpec::of(&m.particle_particle),
            particle_wall: InteractionSpec::of(&m.particle_wall),
            liquid: LiquidSpec {
                surface_tension: Some(l.surface_tension),
                viscosity: Some(l.viscosity),
                bridge_share: Some(l.bridge_share),
                min_separation_ratio: Some(l.min_separation_ratio),
            },
            size_distribution: SizeDistributionSpec {
                classes: Some(classes),
                radii: None,
            },
            formation: FormationSpec::default(),
            wetting: WettingSpec::default(),
            impact: ImpactSpec::default(),
            wall: None,
            particles: Vec::new(),
        }
    }

    /// The thesis's scene with `materials` in place of Table 3:1.
    pub fn with_materials(materials: &Materials) -> Self {
        let l = materials.liquid;
        Scene {
            particle_materials: materials.particles.iter().map(MaterialSpec::of).collect(),
            wall_material: MaterialSpec::of(&materials.wall),
            particle_particle: InteractionSpec::of(&materials.particle_particle),
            particle_wall: InteractionSpec::of(&materials.particle_wall),
            liquid: LiquidSpec {
                surface_tension: Some(l.surface_tension),
                viscosity: Some(l.viscosity),
                bridge_share: Some(l.bridge_share),
                min_separation_ratio: Some(l.min_separation_ratio),
            },
            ..Scene::thesis()
        }
    }

    /// Puts `settings` into `[formation]` (the step rule's keys are kept).
    pub fn set_formation(&mut self, settings: &FormationSettings) {
        let f = &mut self.formation;
        f.particles = settings.particles;
        f.seed = settings.seed;
        f.insertion_packing = settings.insertion_packing;
        f.force_factor = settings.force_factor;
        f.time_step = settings.time_step;
        f.max_stage_time = settings.max_stage_time;
        f.rest = settings.rest;
    }

    /// This scene with `geometry`'s `[size_distribution]` and `[formation]`: the scene of a
    /// stage that takes an agglomerate made with `geometry` (its particles come from there).
    pub fn with_geometry_of(&self, geometry: &Scene) -> Scene {
        Scene {
            size_distribution: geometry.size_distribution.clone(),
            formation: geometry.formation,
            ..self.clone()
        }
    }

    /// Parses a scene; nothing is checked beyond TOML and the field types.
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        toml::from_str(text).map_err(|e| {
            let at = e.span().map(|span| {
                let before = &text[..span.start.min(text.len())];
                let line = before.matches('\n').count() + 1;
                let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
                format!("line {line}, column {column}: ")
            });
            SceneError::Parse(format!(
                "{}{}",
                at.unwrap_or_default(),
                e.message().trim_end()
            ))
        })
    }

    /// Parses and checks a scene, and builds its simulation when it has particles: what a
    /// scene file must pass (the bad-input fixtures are checked with it).
    pub fn check_text(text: &str) -> Result<(), SceneError> {
        let scene = Self::parse(text)?;
        if scene.law.is_some() || !scene.particles.is_empty() {
            simulation_of(text)?;
        }
        Ok(())
    }

    /// Parses and checks a scene (the line of a refused value is located in `text`).
    pub fn parse(text: &str) -> Result<Self, SceneError> {
        let scene = Self::from_toml(text)?;
        scene.validate().map_err(|e| locate::with_line(e, text))?;
        Ok(scene)
    }

    /// The scene as TOML (every set key; [`reference::annotated`] adds the sources).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scene always serialises")
    }

    /// FNV-1a 64 digest of [`Self::to_toml`], in hex: names the scene a result was made with
    /// (it detects changes, not tampering).
    pub fn digest(&self) -> String {
        format!(
            "{:016x}",
            crate::io::checkpoint::fnv1a(self.to_toml().as_bytes())
        )
    }

    /// The materials, Table 3:1 where the file is silent (one particle material if none given).
    pub fn materials(&self) -> Materials {
        let d = Materials::table_3_1();
        let particles = if self.particle_materials.is_empty() {
            d.particles.clone()
        } else {
            self.particle_materials
                .iter()
                .map(|m| m.over(Material::table_3_1_particle()))
                .collect()
        };
        let dl = d.liquid;
        let l = &self.liquid;
        Materials {
            particles,
            wall: self.wall_material.over(d.wall),
            particle_particle: self.particle_particle.over(d.particle_particle),
            particle_wall: self.particle_wall.over(d.particle_wall),
            liquid: Liquid {
                surface_tension: l.surface_tension.unwrap_or(dl.surface_tension),
                viscosity: l.viscosity.unwrap_or(dl.viscosity),
                bridge_share: l.bridge_share.unwrap_or(dl.bridge_share),
                min_separation_ratio: l.min_separation_ratio.unwrap_or(dl.min_separation_ratio),
            },
        }
    }

    /// The conventions `law` runs with in this scene.
    pub fn conventions_for(&self, law: LawKind) -> Conventions {
        self.conventions.over(law)
    }

    /// The formation settings of the file (stored in the agglomerate).
    pub fn formation_settings(&self) -> Result<FormationSettings, InputError> {
        let f = &self.formation;
        Ok(FormationSettings {
            particles: f.particles,
            seed: f.seed,
            insertion_packing: f.insertion_packing,
            force_factor: f.force_factor,
            time_step: f.time_step,
            rest: f.rest.checked("formation.rest")?,
            max_stage_time: f.max_stage_time,
        })
    }

    /// The radii of the agglomerate and the class of each (classes in file order; an explicit
    /// list is one class), drawn with `formation.seed`. Table 3:3 draws the radii exactly as
    /// [`SizeDistribution::sample_radii`].
    pub fn radii(&self) -> Result<(Vec<f64>, Vec<usize>), InputError> {
        let n = self.formation.particles;
        let s = &self.size_distribution;
        if let Some(radii) = &s.radii {
            if radii.len() != n {
                return Err(InputError::Malformed {
                    field: "size_distribution.radii".into(),
                    message: format!(
                        "holds {} radii, but formation.particles is {n}",
                        radii.len()
                    ),
                });
            }
            for (k, &r) in radii.iter().enumerate() {
                check(
                    &format!("size_distribution.radii[{k}]"),
                    r,
                    "(0, 1e-2] m",
                    |r| r > 0.0 && r <= 1e-2,
                )?;
            }
            return Ok((radii.clone(), vec![0; n]));
        }
        let classes = self.classes()?;
        let counted = classes.iter().all(|c| c.count.is_some());
        let sizes: Vec<SizeClass> = classes
            .iter()
            .map(|c| SizeClass {
                r_min: c.r_min,
                r_max: c.r_max,
                mass_share: c.mass_share.unwrap_or(1.0),
            })
            .collect();
        let dist = SizeDistribution::new(sizes)?;
        let counts: Vec<usize> = if counted {
            classes.iter().map(|c| c.count.unwrap_or(0)).collect()
        } else {
            dist.particle_counts(n)
        };
        let mut rng = SplitMix64(self.formation.seed);
        let (mut radii, mut class) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for (k, (c, &count)) in dist.classes().iter().zip(&counts).enumerate() {
            for _ in 0..count {
                radii.push(c.r_min + (c.r_max - c.r_min) * rng.next_f64());
                class.push(k);
            }
        }
        Ok((radii, class))
    }

    /// The radius classes, checked (Table 3:3 if the file gives neither classes nor radii).
    pub fn classes(&self) -> Result<Vec<ClassSpec>, InputError> {
        let classes = match &self.size_distribution.classes {
            Some(c) => c.clone(),
            None => Scene::thesis()
                .size_distribution
                .classes
                .unwrap_or_default(),
        };
        if classes.is_empty() {
            return Err(InputError::Malformed {
                field: "size_distribution.classes".into(),
                message: "is empty; give at least one radius class".into(),
            });
        }
        let counted = classes.iter().filter(|c| c.count.is_some()).count();
        let shared = classes.iter().filter(|c| c.mass_share.is_some()).count();
        for (k, c) in classes.iter().enumerate() {
            let field = format!("size_distribution.classes[{k}]");
            check(&format!("{field}.r_min"), c.r_min, "(0, 1e-2] m", |r| {
                r > 0.0 && r <= 1e-2
            })?;
            check(
                &format!("{field}.r_max"),
                c.r_max,
                &format!("[r_min = {}, 1e-2] m", c.r_min),
                |r| r >= c.r_min && r <= 1e-2,
            )?;
            if c.count.is_some() == c.mass_share.is_some() {
                return Err(InputError::Malformed {
                    field,
                    message: "needs exactly one of mass_share and count".into(),
                });
            }
            if let Some(w) = c.mass_share {
                check(&format!("{field}.mass_share"), w, "(0, 1]", |w| {
                    w > 0.0 && w <= 1.0
                })?;
            }
        }
        if counted > 0 && shared > 0 {
            return Err(InputError::Malformed {
                field: "size_distribution.classes".into(),
                message: format!(
                    "mixes {counted} classes with count and {shared} with mass_share; \
                     give every class the same kind"
                ),
            });
        }
        if counted > 0 {
            let total: usize = classes.iter().filter_map(|c| c.count).sum();
            if total != self.formation.particles {
                return Err(InputError::Malformed {
                    field: "size_distribution.classes".into(),
                    message: format!(
                        "counts sum to {total}, but formation.particles is {}",
                        self.formation.particles
                    ),
                });
            }
        }
        Ok(classes)
    }

    /// Checks every value and every combination; errors name the field, the value and the
    /// valid range.
    pub fn validate(&self) -> Result<(), InputError> {
        let materials = self.materials();
        materials.validate()?;
        let laws = self.laws;
        for (field, law, wet) in [
            ("laws.formation", laws.formation, false),
            ("laws.dry", laws.dry, false),
            ("laws.wet", laws.wet, true),
        ] {
            if law.wet() != wet {
                return Err(InputError::Malformed {
                    field: field.into(),
                    message: format!(
                        "'{}' is {}; this stage needs a {} law",
                        law.name(),
                        if law.wet() { "wet" } else { "dry" },
                        if wet { "wet" } else { "dry" }
                    ),
                });
            }
        }
        // An explicit-particle scene runs its own law only; a pipeline scene its stages' laws.
        let used = match self.law {
            Some(law) if !self.particles.is_empty() => vec![law],
            _ => vec![laws.formation, laws.dry, laws.wet],
        };
        if let Some(preset) = self.conventions.preset {
            // A key set beside the preset must say what the preset says.
            let resolved = serde_json::to_value(preset.over(Conventions::THESIS))
                .expect("conventions serialise");
            let written = serde_json::to_value(self.conventions).expect("conventions serialise");
            for key in preset.keys() {
                if !written[*key].is_null() && written[*key] != resolved[*key] {
                    return Err(InputError::Malformed {
                        field: format!("conventions.{key}"),
                        message: format!(
                            "is {}, but preset '{preset}' sets it to {}; leave one of them out",
                            written[*key], resolved[*key]
                        ),
                    });
                }
            }
            if !preset.keys().is_empty()
                && !used
                    .iter()
                    .any(|l| preset.keys().iter().any(|k| l.reads_convention(k)))
            {
                let names: Vec<&str> = used.iter().map(|l| l.name()).collect();
                return Err(InputError::Malformed {
                    field: "conventions.preset".into(),
                    message: format!(
                        "is '{preset}', which sets {}, but no law of this scene has them (laws: {})",
                        preset.keys().join(", "),
                        names.join(", ")
                    ),
                });
            }
        }
        for key in self.conventions.set_keys() {
            if !used.iter().any(|l| l.reads_convention(key)) {
                let names: Vec<&str> = used.iter().map(|l| l.name()).collect();
                return Err(InputError::Malformed {
                    field: format!("conventions.{key}"),
                    message: format!(
                        "is set, but no law of this scene has it (laws: {})",
                        names.join(", ")
                    ),
                });
            }
        }
        if self.conventions.bridge_force == Some(BridgeForce::Exact)
            && self.conventions.contact_force_radius == Some(ContactForceRadius::Reduced)
        {
            return Err(InputError::Malformed {
                field: "conventions.contact_force_radius".into(),
                message: "is 'reduced', but bridge_force 'exact' takes the in-contact force \
                          from the Young-Laplace table, not from eq 60"
                    .into(),
            });
        }
        let f = &self.formation;
        check("formation.particles", f.particles as f64, "[2, 1e6]", |n| {
            (2.0..=1e6).contains(&n)
        })?;
        check(
            "formation.insertion_packing",
            f.insertion_packing,
            "(0, 0.35]",
            |x| x > 0.0 && x <= 0.35,
        )?;
        check("formation.force_factor", f.force_factor, "(0, 1e3]", |x| {
            x > 0.0 && x <= 1e3
        })?;
        check(
            "formation.steps_per_contact",
            f.steps_per_contact,
            "[1, 1e4]",
            |x| (1.0..=1e4).contains(&x),
        )?;
        check(
            "formation.reference_speed",
            f.reference_speed,
            "(0, 100] m/s",
            |x| x > 0.0 && x <= 100.0,
        )?;
        check(
            "formation.max_stage_time",
            f.max_stage_time,
            "(0, 1] s",
            |x| x > 0.0 && x <= 1.0,
        )?;
        if let Some(dt) = f.time_step {
            check("formation.time_step", dt, "(0, 1e-6] s", |x| {
                x > 0.0 && x <= 1e-6
            })?;
        }
        f.rest.checked("formation.rest")?;
        self.radii()?;
        let w = &self.wetting;
        if let Some(a) = w.liquid_content {
            check("wetting.liquid_content", a, "(0, 0.1]", |x| {
                x > 0.0 && x <= 0.1
            })?;
        }
        check("wetting.step_fraction", w.step_fraction, "(0, 1]", |x| {
            x > 0.0 && x <= 1.0
        })?;
        if let Some(dt) = w.time_step {
            check("wetting.time_step", dt, "(0, 1e-6] s", |x| {
                x > 0.0 && x <= 1e-6
            })?;
        }
        crate::engine::viscous::check_cg_tolerance("wetting.cg_tolerance", w.cg_tolerance)?;
        check("wetting.max_time", w.max_time, "(0, 1] s", |x| {
            x > 0.0 && x <= 1.0
        })?;
        w.rest.checked("wetting.rest")?;
        self.validate_impact()?;
        self.validate_explicit(&materials)
    }

    fn validate_impact(&self) -> Result<(), InputError> {
        let i = &self.impact;
        if let Some(v) = i.velocity {
            check("impact.velocity", v, "(0, 100) m/s", |v| {
                v > 0.0 && v < 100.0
            })?;
        }
        check("impact.gap", i.gap, "(0, 1e-3] m", |g| g > 0.0 && g <= 1e-3)?;
        check(
            "impact.steps_per_contact",
            i.steps_per_contact,
            "[1, 1e4]",
            |x| (1.0..=1e4).contains(&x),
        )?;
        check(
            "impact.wet_step_fraction",
            i.wet_step_fraction,
            "(0, 1]",
            |x| x > 0.0 && x <= 1.0,
        )?;
        if let Some(dt) = i.time_step {
            check("impact.time_step", dt, "(0, 1e-6] s", |x| {
                x > 0.0 && x <= 1e-6
            })?;
        }
        check("impact.cg_tolerance", i.cg_tolerance, "(0, 1e-2]", |x| {
            x > 0.0 && x <= 1e-2
        })?;
        check(
            "impact.sample_interval",
            i.sample_interval,
            "(0, 1e-3] s",
            |x| x > 0.0 && x <= 1e-3,
        )?;
        if let Some(t) = i.max_time {
            check("impact.max_time", t, "(0, 1] s", |x| x > 0.0 && x <= 1.0)?;
        }
        let s = &i.stopping;
        for (field, value, range, ok) in [
            (
                "min_time_factor",
                s.min_time_factor,
                "[0, 1e3]",
                (0.0..=1e3).contains(&s.min_time_factor),
            ),
            (
                "window_min",
                s.window_min,
                "[0, 1e-2] s",
                (0.0..=1e-2).contains(&s.window_min),
            ),
            (
                "window_factor",
                s.window_factor,
                "[0, 1e3]",
                (0.0..=1e3).contains(&s.window_factor),
            ),
            (
                "ratio_tolerance",
                s.ratio_tolerance,
                "(0, 1]",
                s.ratio_tolerance > 0.0 && s.ratio_tolerance <= 1.0,
            ),
            (
                "kinetic_fraction",
                s.kinetic_fraction,
                "(0, 1]",
                s.kinetic_fraction > 0.0 && s.kinetic_fraction <= 1.0,
            ),
            (
                "fragment_tolerance",
                s.fragment_tolerance,
                "(0, 1]",
                s.fragment_tolerance > 0.0 && s.fragment_tolerance <= 1.0,
            ),
            (
                "max_time_factor",
                s.max_time_factor,
                "(0, 1e4]",
                s.max_time_factor > 0.0 && s.max_time_factor <= 1e4,
            ),
        ] {
            check(&format!("impact.stopping.{field}"), value, range, |_| ok)?;
        }
        if s.max_time_factor < s.min_time_factor {
            return Err(InputError::out_of_range(
                "impact.stopping.max_time_factor",
                s.max_time_factor,
                format!("[min_time_factor = {}, 1e4]", s.min_time_factor),
            ));
        }
        Ok(())
    }

    /// The explicit-particle part: law, step, liquid, wall and particles.
    fn validate_explicit(&self, materials: &Materials) -> Result<(), InputError> {
        if let Some(dt) = self.time_step {
            check("time_step", dt, "(0, inf) s", |v| v > 0.0)?;
        }
        let liquid = self.liquid_content.unwrap_or(0.0);
        check("liquid_content", liquid, "[0, 0.1]", |v| {
            (0.0..=0.1).contains(&v)
        })?;
        if let Some(w) = &self.wall {
            Wall::new(
                vector("wall.point", &w.point)?,
                vector("wall.normal", &w.normal)?,
            )?;
        }
        for (k, p) in self.particles.iter().enumerate() {
            vector(&format!("particles[{k}].position"), &p.position)?;
            if let Some(v) = &p.velocity {
                vector(&format!("particles[{k}].velocity"), v)?;
            }
            if let Some(w) = &p.angular_velocity {
                vector(&format!("particles[{k}].angular_velocity"), w)?;
            }
            check(
                &format!("particles[{k}].radius"),
                p.radius,
                "(0, inf) m",
                |v| v > 0.0,
            )?;
            let m = p.material as usize;
            if m >= materials.particles.len() {
                return Err(InputError::out_of_range(
                    format!("particles[{k}].material"),
                    m as f64,
                    format!("[0, {}]", materials.particles.len() - 1),
                ));
            }
        }
        let Some(law) = self.law else {
            if !self.particles.is_empty() {
                return Err(InputError::Malformed {
                    field: "law".into(),
                    message: "missing; a scene with [[particles]] needs a contact law".into(),
                });
            }
            return Ok(());
        };
        if self.time_step.is_none() {
            return Err(InputError::Malformed {
                field: "time_step".into(),
                message: "missing; a scene with a law needs a fixed time step in s".into(),
            });
        }
        if law.wet() && liquid == 0.0 && !self.particles.is_empty() {
            return Err(InputError::Malformed {
                field: "liquid_content".into(),
                message: format!(
                    "is 0, but law '{}' forms liquid bridges; give the liquid content, (0, 0.1]",
                    law.name()
                ),
            });
        }
        if !law.wet() && self.liquid_content.is_some_and(|a| a > 0.0) {
            return Err(InputError::Malformed {
                field: "liquid_content".into(),
                message: format!("is set, but law '{}' is dry", law.name()),
            });
        }
        for (section, spec) in [
            ("particle_particle", &self.particle_particle),
            ("particle_wall", &self.particle_wall),
        ] {
            if spec.rolling_friction.is_some_and(|r| r > 0.0) && !law.has_rolling() {
                return Err(InputError::Malformed {
                    field: format!("{section}.rolling_friction"),
                    message: format!("is set, but law '{}' has no rolling resistance", law.name()),
                });
            }
            if spec.friction.is_some_and(|r| r > 0.0) && !law.has_friction() {
                return Err(InputError::Malformed {
                    field: format!("{section}.friction"),
                    message: format!("is set, but law '{}' has no friction", law.name()),
                });
            }
        }
        Ok(())
    }

    /// Checks every value and builds the simulation of an explicit-particle scene.
    pub fn into_simulation(&self) -> Result<Simulation, SceneError> {
        self.validate()?;
        let law = self.law.ok_or_else(|| InputError::Malformed {
            field: "law".into(),
            message: "missing; a scene to simulate needs a contact law".into(),
        })?;
        let materials = self.materials();
        let wall = match &self.wall {
            Some(w) => Some(Wall::new(
                vector("wall.point", &w.point)?,
                vector("wall.normal", &w.normal)?,
            )?),
            None => None,
        };
        let mut particles = Particles::default();
        for (k, p) in self.particles.iter().enumerate() {
            let m = p.material as usize;
            particles.push(
                vector(&format!("particles[{k}].position"), &p.position)?,
                p.radius,
                materials.particles[m].density,
                p.material,
            );
            if let Some(v) = &p.velocity {
                particles.velocity[k] = vector(&format!("particles[{k}].velocity"), v)?;
            }
            if let Some(w) = &p.angular_velocity {
                particles.angular_velocity[k] =
                    vector(&format!("particles[{k}].angular_velocity"), w)?;
            }
        }
        let config = SimConfig {
            materials,
            wall,
            law,
            conventions: self.conventions_for(law),
            time_step: self.time_step.unwrap_or_default(),
        };
        let mut sim = Simulation::new(config, particles)?;
        sim.set_liquid_content(self.liquid_content.unwrap_or(0.0))?;
        Ok(sim)
    }
}

/// Reads and checks a scene file; errors name the path, the line and the field.
pub fn read(path: &std::path::Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    Scene::parse(&text)
}

/// Reads, checks and builds an explicit-particle scene file.
pub fn load(path: &std::path::Path) -> Result<Simulation, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    simulation_of(&text)
}

/// Parses, checks and builds an explicit-particle scene (errors carry their line).
pub fn simulation_of(text: &str) -> Result<Simulation, SceneError> {
    Scene::parse(text)?.into_simulation().map_err(|e| match e {
        SceneError::Input { line: None, error } => locate::with_line(error, text),
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_scene_uses_table_3_1() {
        let s = Scene::parse(
            "time_step = 1e-10\nlaw = \"dry_jkr\"\n[[particles]]\nposition = [0,0,0]\nradius = 11e-6\n",
        )
        .unwrap();
        assert_eq!(s.materials(), Materials::table_3_1());
        let sim = s.into_simulation().unwrap();
        assert_eq!(sim.particles.len(), 1);
    }

    #[test]
    fn unknown_keys_are_refused() {
        let err =
            Scene::from_toml("time_step = 1e-10\nlaw = \"hertz\"\ntimestep = 1\n").unwrap_err();
        assert!(
            err.to_string().contains("unknown field `timestep`"),
            "{err}"
        );
    }

    #[test]
    fn thesis_scene_round_trips() {
        let s = Scene::thesis();
        s.validate().unwrap();
        let text = s.to_toml();
        let back = Scene::parse(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.to_toml(), text);
        let annotated = reference::annotated(&s);
        assert_eq!(Scene::parse(&annotated).unwrap(), s);
        assert_eq!(s.materials(), Materials::table_3_1());
        assert_eq!(s.conventions_for(LawKind::DryJkr), Conventions::THESIS);
    }

    /// Table 3:3 through the scene draws the same radii, in the same order, as the size
    /// distribution itself (formation's bits depend on it).
    #[test]
    fn thesis_radii_are_the_size_distribution_draws() {
        for (n, seed) in [(300, 1), (500, 7), (1000, 2), (4000, 1), (4000, 3)] {
            let mut s = Scene::thesis();
            s.formation.particles = n;
            s.formation.seed = seed;
            let (radii, class) = s.radii().unwrap();
            let dist = SizeDistribution::thesis_table_3_3();
            assert_eq!(radii, dist.sample_radii(n, seed), "{n} {seed}");
            let counts = dist.particle_counts(n);
            for (k, &c) in counts.iter().enumerate() {
                assert_eq!(class.iter().filter(|&&x| x == k).count(), c);
            }
            assert!(class.windows(2).all(|w| w[0] <= w[1]));
        }
    }

    #[test]
    fn class_counts_and_explicit_radii() {
        let text = "[formation]\nparticles = 5\n[size_distribution]\nclasses = [\
            {r_min = 10e-6, r_max = 10e-6, count = 2}, {r_min = 20e-6, r_max = 30e-6, count = 3}]\n";
        let (radii, class) = Scene::parse(text).unwrap().radii().unwrap();
        assert_eq!(&radii[..2], &[10e-6, 10e-6]);
        assert!(radii[2..].iter().all(|r| (20e-6..=30e-6).contains(r)));
        assert_eq!(class, vec![0, 0, 1, 1, 1]);
        let text = "[formation]\nparticles = 2\n[size_distribution]\nradii = [1e-5, 2e-5]\n";
        let (radii, _) = Scene::parse(text).unwrap().radii().unwrap();
        assert_eq!(radii, vec![1e-5, 2e-5]);
    }

    /// `preset = "lammps_matched"` gives LAMMPS's break and friction limit, the law preset's
    /// everything else; a key beside it must agree with it; a scene without a JKR law refuses it.
    #[test]
    fn lammps_matched_preset() {
        let s = Scene::parse("[conventions]\npreset = \"lammps_matched\"\n").unwrap();
        assert_eq!(
            s.conventions_for(LawKind::DryJkr),
            Conventions::LAMMPS_MATCHED
        );
        assert_eq!(
            s.conventions_for(LawKind::WetHertzExactBridge),
            ConventionsPreset::LammpsMatched
                .over(LawKind::WetHertzExactBridge.preset_conventions())
        );
        // Round trip through the resolved TOML, and the as-stated preset is a no-op.
        assert_eq!(Scene::parse(&s.to_toml()).unwrap(), s);
        let plain = Scene::parse("[conventions]\npreset = \"as_stated\"\n").unwrap();
        assert_eq!(plain.conventions_for(LawKind::DryJkr), Conventions::THESIS);
        // A key that agrees is accepted, one that contradicts is refused with its line.
        let agree = "[conventions]\npreset = \"lammps_matched\"\njkr_break = \"max_tension\"\n";
        assert_eq!(
            Scene::parse(agree)
                .unwrap()
                .conventions_for(LawKind::DryJkr),
            Conventions::LAMMPS_MATCHED
        );
        let other = "[conventions]\npreset = \"lammps_matched\"\ndashpot_in_tension = false\n";
        assert!(
            !Scene::parse(other)
                .unwrap()
                .conventions_for(LawKind::DryJkr)
                .dashpot_in_tension
        );
        let clash = "[conventions]\npreset = \"lammps_matched\"\nfriction_limit = \"total_plus_pull_off\"\n";
        let err = Scene::parse(clash).unwrap_err().to_string();
        assert!(
            err.contains("line 3") && err.contains("conventions.friction_limit"),
            "{err}"
        );
        assert!(err.contains("preset 'lammps_matched'"), "{err}");
        let hertz = "law = \"hertz\"\ntime_step = 1e-10\n[conventions]\npreset = \"lammps_matched\"\n\
                     [[particles]]\nposition = [0, 0, 0]\nradius = 1e-5\n";
        let err = Scene::parse(hertz).unwrap_err().to_string();
        assert!(err.contains("conventions.preset"), "{err}");
        assert!(Scene::parse("[conventions]\npreset = \"lammps\"\n").is_err());
        // The thesis's scene, every key written, takes the preset in place of its keys.
        let mut t = Scene::thesis();
        t.conventions = t.conventions.with_preset(ConventionsPreset::LammpsMatched);
        t.validate().unwrap();
        assert_eq!(
            t.conventions_for(LawKind::DryJkr),
            Conventions::LAMMPS_MATCHED
        );
    }

    /// examples/scenes/lammps_matched.toml is the preset and nothing else.
    #[test]
    fn lammps_matched_example_scene() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples/scenes/lammps_matched.toml");
        let s = Scene::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
        assert_eq!(
            s.conventions_for(LawKind::DryJkr),
            Conventions::LAMMPS_MATCHED
        );
        assert_eq!(s.materials(), Materials::table_3_1());
        assert_eq!(
            Scene {
                conventions: ConventionsSpec::default(),
                ..s
            },
            Scene::default()
        );
    }

    #[test]
    fn preset_conventions_fill_what_the_scene_leaves_out() {
        let s = Scene::parse("[conventions]\njkr_break = \"max_tension\"\n").unwrap();
        let c = s.conventions_for(LawKind::DryJkrNetLimit);
        assert_eq!(c.friction_limit, FrictionLimit::Net);
        assert_eq!(c.jkr_break, JkrBreak::MaxTension);
        assert_eq!(
            s.conventions_for(LawKind::DryJkr).friction_limit,
            FrictionLimit::TotalPlusPullOff
        );
    }
}
