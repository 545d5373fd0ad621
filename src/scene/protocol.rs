//! The simulation protocol's settings that scenes resolve and the stages run: the rest
//! criterion of formation and wetting, the formation settings, and the step rules' constants
//! (thesis 3.3.3 and 3.4). They sit below the stages (agglomerate/, impact/), which re-export
//! them, so that a scene reads them without importing the stages that read the scene.

use crate::error::{InputError, check};
use serde::{Deserialize, Serialize};

/// When a stage counts as at rest (a scene's `[formation.rest]` and `[wetting.rest]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RestCriterion {
    /// Largest particle speed allowed [m/s].
    pub max_speed: f64,
    /// Trailing simulated time over which every check must pass \[s\].
    pub window: f64,
    /// Steps between checks.
    pub check_every: u64,
}

impl Default for RestCriterion {
    fn default() -> Self {
        RestCriterion {
            max_speed: 1e-3,
            window: 20e-6,
            check_every: 100,
        }
    }
}

impl RestCriterion {
    /// The criterion, its values checked (`prefix` names its table in errors).
    pub fn checked(self, prefix: &str) -> Result<Self, InputError> {
        check(
            &format!("{prefix}.max_speed"),
            self.max_speed,
            "(0, inf) m/s",
            |v| v > 0.0,
        )?;
        check(
            &format!("{prefix}.window"),
            self.window,
            "(0, inf) s",
            |v| v > 0.0,
        )?;
        check(
            &format!("{prefix}.check_every"),
            self.check_every as f64,
            "[1, 1e9]",
            |v| (1.0..=1e9).contains(&v),
        )?;
        Ok(self)
    }
}

/// Formation settings (defaults: the thesis's, with the choices of the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FormationSettings {
    /// Number of particles (thesis: 4000).
    pub particles: usize,
    /// Seed of the radii and of the insertion positions.
    pub seed: u64,
    /// Solid volume fraction of the insertion sphere.
    pub insertion_packing: f64,
    /// Formation force / class-averaged weight (thesis: 10).
    pub force_factor: f64,
    /// Time step \[s\]; `None`: `agglomerate::formation::formation_time_step`.
    pub time_step: Option<f64>,
    /// When each stage counts as at rest.
    pub rest: RestCriterion,
    /// Cap on each stage's simulated time \[s\].
    pub max_stage_time: f64,
}

impl Default for FormationSettings {
    fn default() -> Self {
        FormationSettings {
            particles: 4000,
            seed: 1,
            insertion_packing: 0.30,
            force_factor: 10.0,
            time_step: None,
            rest: RestCriterion::default(),
            max_stage_time: 20e-3,
        }
    }
}

/// Reference speed bounding formation speeds, for the time step [m/s].
pub const FORMATION_REFERENCE_SPEED: f64 = 1.0;
/// Steps per Hertz contact time during formation.
pub const FORMATION_STEPS_PER_CONTACT: f64 = 50.0;

/// Fraction of the engine's stable-step estimate used for wet runs.
pub const WET_STEP_FRACTION: f64 = 0.5;

/// Steps per Hertz contact time for the dry default step.
pub const IMPACT_STEPS_PER_CONTACT: f64 = 50.0;
