//! The time step validated by simulation (issue 4, part 2): two-body collisions and a small
//! agglomerate impact at a ladder of time steps, error against the smallest step, run time,
//! and which term of the contact law limits the step. `capdem dt-study` writes the results
//! to paper/timestep/.

pub mod agglomerate;
pub mod two_body;
