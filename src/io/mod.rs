//! Files in and out: atomic writes (and, later, dumps, VTK, checkpoints, pictures).

pub mod atomic;
pub mod checkpoint;
pub mod dump;
pub mod format;
pub mod picture;
pub mod vtk;
