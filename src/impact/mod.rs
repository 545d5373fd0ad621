//! Impact runs: the agglomerate thrown at the wall and run until its analysis settles.

pub mod guard;
/// The stopping rule (it judges the analysis time series, so it lives in [`crate::analysis`]).
pub use crate::analysis::stopping;

use crate::contact::{ContactHistory, LawKind};
use crate::engine::{BondMechanism, ContactId, Simulation, SimulationState};

/// Whether a contact's history makes it a bond (see [`crate::analysis`]): a liquid bridge, or
/// an attached contact of an adhesive (JKR) law.
pub fn is_bond(h: &ContactHistory, law: LawKind) -> bool {
    h.bridge.is_some() || (law.adhesive() && h.attached)
}

/// Particle–particle bonds of a saved state, (i, j) with i < j, sorted.
pub fn pair_bonds_of_state(state: &SimulationState, law: LawKind) -> Vec<(u32, u32)> {
    state
        .contacts
        .iter()
        .filter(|(_, h)| is_bond(h, law))
        .filter_map(|(id, _)| match *id {
            ContactId::Pair(i, j) => Some((i, j)),
            ContactId::Wall(_) => None,
        })
        .collect()
}

/// Particles held by the wall in a saved state, ascending.
pub fn wall_contacts_of_state(state: &SimulationState, law: LawKind) -> Vec<u32> {
    state
        .contacts
        .iter()
        .filter(|(_, h)| is_bond(h, law))
        .filter_map(|(id, _)| match *id {
            ContactId::Wall(i) => Some(i),
            ContactId::Pair(..) => None,
        })
        .collect()
}

/// Particle–particle bonds and wall contacts of a live simulation, as the analysis counts
/// them (JKR contacts and liquid bridges; particles held by the wall): pairs in (i, j) order
/// and wall contacts in particle order, each once (the engine's contact order,
/// [`Simulation::contacts`]), so no sort is needed.
pub fn bonds_and_wall_contacts(sim: &Simulation) -> (Vec<(u32, u32)>, Vec<u32>) {
    let (mut pairs, mut wall) = (Vec::new(), Vec::new());
    for b in sim.bonds() {
        let _: BondMechanism = b.kind;
        match b.contact {
            ContactId::Pair(i, j) => pairs.push((i, j)),
            ContactId::Wall(i) => wall.push(i),
        }
    }
    (pairs, wall)
}

pub mod run;
