//! The contact-law verification kit: two-body checks of every law against theory. The same
//! code computes the table that `capdem verify contacts` prints and that the
//! `verification/contacts.rs` tests assert on. Every row carries its tolerance and the basis
//! of that tolerance.
//!
//! One file per family of checks: `restitution.rs` (collisions, contact duration, energy),
//! `normal.rs` (Hertz and JKR force curves, sticking), `tangential.rs` (objectivity, Coulomb
//! and rolling limits), `liquid.rs` (liquid bridges, lubrication, the stiff step) and
//! `input.rs` (bad-input fixtures). The two-body scenes they run are
//! [`crate::engine::scenes`]'s.

mod input;
mod liquid;
mod normal;
mod restitution;
mod tangential;

pub use liquid::stiff_case;

use input::bad_input;
use liquid::{bridges, stiff, viscous};
use normal::{hertz_curve, jkr_curve, jkr_sticking};
use restitution::spec;
use restitution::{duration_and_energy, restitution};
use tangential::{coulomb, objectivity};

use crate::contact::LawKind;
use crate::engine::scenes::{DENSITY, collide, normal_force, on_wall, pair, place};
use crate::engine::{SimConfig, Simulation};
use crate::material::{Materials, reduced_mass, reduced_radius};
use crate::state::{Particles, Vec3};
use crate::timestep::hertz_contact_time;

/// How measured and expected compare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relation {
    /// |measured − expected| ≤ tolerance.
    Equal,
    /// measured ≤ expected + tolerance.
    AtMost,
}

/// One row of the verification table.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// The law or part of it checked (`hertz`, `jkr`, `bridge`, `viscous`, `input`, …).
    pub law: String,
    /// What is checked, with its parameters (e.g. `restitution pp e=0.5 v=1 m/s, dt=t_c/50`).
    pub check: String,
    /// The value the simulation gave, in `unit` (NaN: the check could not be measured).
    pub measured: f64,
    /// The value theory gives, in `unit`.
    pub expected: f64,
    /// Absolute tolerance, in the unit of `measured`.
    pub tolerance: f64,
    /// How `measured` must compare with `expected`.
    pub relation: Relation,
    /// Unit of `measured`, `expected` and `tolerance` (empty: dimensionless).
    pub unit: &'static str,
    /// Why the tolerance is what it is (e.g. the step's truncation error, round-off).
    pub basis: String,
}

impl CheckRow {
    /// Whether `measured` is finite and within `tolerance` of `expected` under `relation`.
    pub fn passed(&self) -> bool {
        let d = self.measured - self.expected;
        self.measured.is_finite()
            && match self.relation {
                Relation::Equal => d.abs() <= self.tolerance,
                Relation::AtMost => d <= self.tolerance,
            }
    }
}

fn row(
    law: &str,
    check: impl Into<String>,
    measured: f64,
    expected: f64,
    tolerance: f64,
    unit: &'static str,
    basis: impl Into<String>,
) -> CheckRow {
    CheckRow {
        law: law.to_string(),
        check: check.into(),
        measured,
        expected,
        tolerance,
        relation: Relation::Equal,
        unit,
        basis: basis.into(),
    }
}

/// Table 3:1 materials with one interaction's restitution replaced.
fn materials_with(restitution: Option<f64>, friction: Option<f64>) -> Materials {
    let mut m = Materials::table_3_1();
    if let Some(e) = restitution {
        m.particle_particle.restitution = e;
        m.particle_wall.restitution = e;
    }
    if let Some(mu) = friction {
        m.particle_particle.friction = mu;
        m.particle_wall.friction = mu;
    }
    m
}

fn max_rel(pairs: impl Iterator<Item = (f64, f64)>, scale: f64) -> f64 {
    pairs
        .map(|(m, e)| (m - e).abs() / scale)
        .fold(0.0, f64::max)
}

/// The whole kit.
pub fn contacts() -> Vec<CheckRow> {
    let mut rows = Vec::new();
    restitution(&mut rows);
    duration_and_energy(&mut rows);
    hertz_curve(&mut rows);
    jkr_curve(&mut rows);
    jkr_sticking(&mut rows);
    objectivity(&mut rows);
    coulomb(&mut rows);
    bridges(&mut rows);
    viscous(&mut rows);
    stiff(&mut rows);
    bad_input(&mut rows);
    rows
}
