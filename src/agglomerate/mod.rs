//! The agglomerate: formation, wetting and characterisation (its particle size distribution,
//! an input of the scene, is [`crate::size_distribution`]).

pub mod characterise;
pub mod formation;
pub mod wet;
