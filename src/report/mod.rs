//! Every table, CSV, Markdown and SVG writer of the studies, apart from the physics they
//! report on: the numbers come from the modules named in each file, this layer only lays
//! them out. One shared plotting helper ([`plot`]); no physics module imports a plotting
//! crate.

pub mod dt_study;
pub mod dt_study_agglomerate;
pub mod golden;
pub mod plot;
pub mod sweep_figures;
pub mod verification;
pub mod young_laplace_maps;
