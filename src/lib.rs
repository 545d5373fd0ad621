//! capdem: a verification-first discrete element workbench for wet and dry
//! agglomerates impacting a flat wall. Units: SI everywhere (see [`units`]).

#![warn(missing_docs)]

pub mod agglomerate;
pub mod analysis;
pub mod capillary;
pub mod cli;
pub mod contact;
pub mod dt_study;
pub mod engine;
pub mod error;
pub mod export;
pub mod formulas;
pub mod golden;
pub mod impact;
pub mod io;
pub mod material;
pub mod neighbors;
pub mod reference;
pub mod report;
pub mod scene;
pub mod size_distribution;
pub mod state;
pub mod sweep;
pub mod timestep;
pub mod units;
pub mod verify;
