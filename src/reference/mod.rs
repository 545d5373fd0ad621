//! Independent references behind an FFI: LAMMPS's GRANULAR package (issue 15).
//!
//! [`lammps`] loads `liblammps.so` at run time (capdem builds and runs without it),
//! [`mapping`] turns capdem's laws and materials into LAMMPS commands, [`two_body`] and
//! [`impact`] run the same scenes in both codes.

pub mod impact;
pub mod lammps;
pub mod mapping;
pub mod two_body;
