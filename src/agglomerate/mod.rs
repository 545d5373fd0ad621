//! The agglomerate: formation, wetting and characterisation (its particle size distribution,
//! an input of the scene, is [`crate::size_distribution`]).

pub mod characterise;
pub mod formation;
pub mod wet;

/// Why forming or wetting an agglomerate stopped.
#[derive(Debug, thiserror::Error)]
pub enum StageError {
    /// A value out of range (the field, the value and the valid range).
    #[error(transparent)]
    Input(#[from] crate::error::InputError),
    /// The scene could not be read or resolved.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// The engine blew up (particle, contact and a stable step).
    #[error(transparent)]
    Simulation(#[from] crate::engine::SimulationError),
    /// A formation stage moved faster than the speed its time step was chosen for.
    #[error(
        "formation stage {stage}: peak speed {peak_speed:e} m/s exceeds the {reference_speed} m/s \
         the time step was chosen for; pass a smaller --time-step"
    )]
    TooFast {
        /// The stage's name.
        stage: String,
        /// Its peak particle speed \[m/s\].
        peak_speed: f64,
        /// The reference speed of the time step \[m/s\].
        reference_speed: f64,
    },
}
