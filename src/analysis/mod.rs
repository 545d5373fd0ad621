//! Post-impact analysis (thesis section 3.5) on any saved or live state.
//!
//! The analysis sees the state only through [`AnalysisInput`]: the particles and three lists the
//! engine (or a dump file, [`crate::io::dump`]) provides. It never calls the engine.
//!
//! # What a bond is
//! A *bond* is an unordered particle–particle pair `(i, j)`, `i ≠ j`, that currently holds the two
//! particles together:
//! - **dry** (JKR): a contact that has formed (at touching, δ = 0) and not yet broken, including
//!   one in tension (δ < 0, necking) above the JKR critical separation;
//! - **wet** (Hertz + pendular bridges): a liquid bridge that exists, whether the particles touch or
//!   are at a separation below rupture. A Hertz contact without a bridge (a bridge forms at first
//!   contact, docs/model.md §3, so only where no liquid was left to give) is not a bond: wet agglomerates
//!   have no van der Waals adhesion, their cohesion is the bridges'.
//!
//! A *wall contact* is a particle held by the wall in the same sense: an attached JKR wall contact
//! (dry) or an existing wall bridge (wet). The thesis (4.4) calls these "particles in immediate
//! contact with the wall"; a wet particle held by a bridge across a small gap counts too. The
//! *initial bonds* are the bonds at the start of the impact, i.e. of the agglomerate at rest just
//! before it touches the wall.
//!
//! Bonds are written as indices into the particle arrays (0-based), in either order.

pub mod dbscan;
pub mod energy;
pub mod regime;
pub mod stopping;

pub use dbscan::{Clustering, PointKind, dbscan};
pub use energy::{BondKind, BondModel};
pub use regime::{Regime, RegimeBorders, interpolate_crossing, regime_borders};

use crate::error::{InputError, check};
use crate::state::Particles;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use thiserror::Error;

/// Thesis neighbour radius for DBSCAN (3.5) \[m\].
pub const THESIS_NEIGHBOUR_RADIUS: f64 = 70e-6;
/// Thesis minimum fragment size, the point itself included (3.5).
pub const THESIS_MIN_POINTS: usize = 3;

/// The state the analysis runs on. Build it from the engine's live state or from a
/// [`crate::io::dump::DumpFrame`] (`frame.as_input()`).
#[derive(Debug, Clone, Copy)]
pub struct AnalysisInput<'a> {
    /// Positions \[m\], velocities [m/s], radii \[m\] and masses \[kg\] are read.
    pub particles: &'a Particles,
    /// Current particle–particle bonds (see the module doc), 0-based indices.
    pub bonds: &'a [(u32, u32)],
    /// Bonds at the start of the impact (N0 = N_ID,0 of eqs 63, 64), 0-based indices.
    pub initial_bonds: &'a [(u32, u32)],
    /// Particles currently held by the wall, each once.
    pub wall_contacts: &'a [u32],
    /// Σ ½ m v² of the agglomerate at the start of the impact \[J\] (numerator of eq 67);
    /// `None` leaves Δ unset. See [`kinetic_energy`].
    pub incident_kinetic_energy: Option<f64>,
}

/// How to analyse: DBSCAN parameters and the material laws of the bonds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnalysisSettings {
    /// DBSCAN neighbour radius ε \[m\]; thesis 70 µm.
    pub neighbour_radius: f64,
    /// DBSCAN minPts, the point itself included; thesis 3.
    pub min_points: usize,
    /// Adhesion and bond-energy laws.
    pub model: BondModel,
}

impl AnalysisSettings {
    /// Thesis settings (ε = 70 µm, minPts = 3, Table 3:1 materials) for a dry or wet agglomerate.
    pub fn thesis(kind: BondKind) -> Self {
        Self::for_materials(kind, &crate::material::Materials::table_3_1())
    }

    /// Thesis DBSCAN settings with the bond laws of `materials` ([`BondModel::from_materials`]).
    pub fn for_materials(kind: BondKind, materials: &crate::material::Materials) -> Self {
        AnalysisSettings {
            neighbour_radius: THESIS_NEIGHBOUR_RADIUS,
            min_points: THESIS_MIN_POINTS,
            model: BondModel::from_materials(kind, materials),
        }
    }

    /// Refuses ε ≤ 0, minPts < 1 and non-physical bond-law parameters.
    pub fn validate(&self) -> Result<(), InputError> {
        check("neighbour_radius", self.neighbour_radius, "> 0 m", |x| {
            x > 0.0
        })?;
        check("min_points", self.min_points as f64, ">= 1", |x| x >= 1.0)?;
        self.model.validate()
    }
}

/// Why an analysis was refused.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    /// A settings value out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The state is empty.
    #[error("state has no particles: the analysis needs at least one")]
    NoParticles,
    /// A particle array's length differs from the radius array's.
    #[error("particle arrays differ in length: {field} has {len}, radius has {expected}")]
    Inconsistent {
        /// The array.
        field: &'static str,
        /// Its length.
        len: usize,
        /// The number of radii.
        expected: usize,
    },
    /// A particle with a non-finite value, or a radius or mass ≤ 0.
    #[error("particle {index}: {field} = {value} is not finite and positive as required")]
    BadParticle {
        /// The particle (0-based).
        index: usize,
        /// The quantity.
        field: &'static str,
        /// The value (a non-finite component for vectors).
        value: f64,
    },
    /// A bond or wall-contact entry names a particle that does not exist.
    #[error("{list}: entry {entry} names particle {index}, valid range 0..{count}")]
    IndexOutOfRange {
        /// The list (`bonds`, `initial_bonds`, `wall_contacts`).
        list: &'static str,
        /// The entry's position in it.
        entry: usize,
        /// The particle index given.
        index: u32,
        /// The number of particles.
        count: usize,
    },
    /// A bond from a particle to itself.
    #[error("{list}: entry {entry} bonds particle {index} to itself")]
    SelfBond {
        /// The list.
        list: &'static str,
        /// The entry's position in it.
        entry: usize,
        /// The particle.
        index: u32,
    },
    /// A bond or wall contact listed twice.
    #[error("{list}: entry {entry} repeats {what}")]
    Duplicate {
        /// The list.
        list: &'static str,
        /// The position of the repeat.
        entry: usize,
        /// What is repeated (`bond 3–7`, `particle 5`).
        what: String,
    },
}

/// Σ ½ m |v|² over all particles \[J\] (translational only, as eq 67).
pub fn kinetic_energy(particles: &Particles) -> f64 {
    particles
        .mass
        .iter()
        .zip(&particles.velocity)
        .map(|(m, v)| 0.5 * m * v.norm_squared())
        .sum()
}

/// Sorted `(min, max)` pairs; refuses out-of-range, self and repeated bonds.
pub fn normalise_bonds(
    list: &'static str,
    bonds: &[(u32, u32)],
    count: usize,
) -> Result<Vec<(u32, u32)>, AnalysisError> {
    let mut out = Vec::with_capacity(bonds.len());
    let mut seen = HashSet::with_capacity(bonds.len());
    for (entry, &(i, j)) in bonds.iter().enumerate() {
        for index in [i, j] {
            if index as usize >= count {
                return Err(AnalysisError::IndexOutOfRange {
                    list,
                    entry,
                    index,
                    count,
                });
            }
        }
        if i == j {
            return Err(AnalysisError::SelfBond {
                list,
                entry,
                index: i,
            });
        }
        let pair = (i.min(j), i.max(j));
        if !seen.insert(pair) {
            return Err(AnalysisError::Duplicate {
                list,
                entry,
                what: format!("bond {}–{}", pair.0, pair.1),
            });
        }
        out.push(pair);
    }
    out.sort_unstable();
    Ok(out)
}

fn validate_particles(p: &Particles) -> Result<(), AnalysisError> {
    let n = p.radius.len();
    if n == 0 {
        return Err(AnalysisError::NoParticles);
    }
    for (field, len) in [
        ("position", p.position.len()),
        ("velocity", p.velocity.len()),
        ("mass", p.mass.len()),
    ] {
        if len != n {
            return Err(AnalysisError::Inconsistent {
                field,
                len,
                expected: n,
            });
        }
    }
    for i in 0..n {
        for (field, value) in [("radius", p.radius[i]), ("mass", p.mass[i])] {
            if !(value.is_finite() && value > 0.0) {
                return Err(AnalysisError::BadParticle {
                    index: i,
                    field,
                    value,
                });
            }
        }
        for (field, v) in [("position", &p.position[i]), ("velocity", &p.velocity[i])] {
            if let Some(&value) = v.iter().find(|c| !c.is_finite()) {
                return Err(AnalysisError::BadParticle {
                    index: i,
                    field,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Fragment statistics of thesis 3.5 / Tables 4:1, 4:2 from a DBSCAN clustering.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FragmentStats {
    /// All particles (the initial agglomerate).
    pub particles: usize,
    /// Particles of the largest cluster: what remains of the agglomerate (0 if no cluster).
    pub residual_particles: usize,
    /// Total fragmentation: all particles not in the largest cluster.
    pub fragmented_particles: usize,
    /// 100 × fragmented / all [%].
    pub fragmented_percent: f64,
    /// Clusters of at least `min_points` particles other than the largest.
    pub fragments: usize,
    /// Particles in those fragments.
    pub particles_in_fragments: usize,
    /// Fragmented particles not in a fragment (Table 4:2's parenthesis): DBSCAN noise (singles,
    /// isolated pairs, loose particles next to a fragment's border) plus the particles of clusters
    /// smaller than `min_points`. Those need `min_points` ≥ 4 (a core point whose neighbours were
    /// all taken as border points by an earlier cluster); with minPts = 3 a border point has a
    /// single neighbour, its core, so every cluster holds at least 3 particles.
    pub singles_and_binaries: usize,
    /// Particles with no other particle within ε at all.
    pub singles: usize,
    /// DBSCAN noise points.
    pub noise_points: usize,
}

/// Counts fragments from a clustering, with `min_points` the minimum fragment size.
pub fn fragment_stats(c: &Clustering, min_points: usize) -> FragmentStats {
    let particles = c.label.len();
    let residual_particles = c.sizes.first().copied().unwrap_or(0);
    let fragmented_particles = particles - residual_particles;
    let (fragments, particles_in_fragments) = c
        .sizes
        .iter()
        .skip(1)
        .filter(|&&s| s >= min_points)
        .fold((0, 0), |(k, p), &s| (k + 1, p + s));
    let noise_points = c.label.iter().filter(|&&l| l == 0).count();
    let singles = c
        .label
        .iter()
        .zip(&c.isolated)
        .filter(|&(&l, &isolated)| l == 0 && isolated)
        .count();
    FragmentStats {
        particles,
        residual_particles,
        fragmented_particles,
        fragmented_percent: if particles == 0 {
            0.0
        } else {
            100.0 * fragmented_particles as f64 / particles as f64
        },
        fragments,
        particles_in_fragments,
        singles_and_binaries: fragmented_particles - particles_in_fragments,
        singles,
        noise_points,
    }
}

/// Bond counts and the ratios of eqs 63 and 64.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BondStats {
    /// N: current bonds.
    pub bonds: usize,
    /// N0 = N_ID,0: bonds at impact start.
    pub initial_bonds: usize,
    /// N_ID: initial bonds still present.
    pub initial_bonds_intact: usize,
    /// (N0 − N)/N0 (eq 63); negative when bonds were gained. `None` when N0 = 0.
    pub damage_ratio: Option<f64>,
    /// (N_ID,0 − N_ID)/N_ID,0 (eq 64), in [0, 1]. `None` when N_ID,0 = 0.
    pub initial_bonds_broken: Option<f64>,
}

/// Particles outside the largest connected component of the bond graph: those no chain of
/// bonds ties to what remains of the agglomerate. Unlike DBSCAN's count this needs no
/// separation: a fragment counts as soon as its last bond breaks, while it still drifts within
/// ε of the residual (0 for no particles).
pub fn detached_particles(count: usize, bonds: &[(u32, u32)]) -> usize {
    let largest = bonded_component_sizes(count, bonds)
        .into_iter()
        .max()
        .unwrap_or(0);
    count - largest
}

/// The size of each particle's connected component of the bond graph (1 for a particle with
/// no bond).
pub fn bonded_component_sizes(count: usize, bonds: &[(u32, u32)]) -> Vec<usize> {
    // Union–find with path halving and union by size.
    let mut parent: Vec<usize> = (0..count).collect();
    let mut size = vec![1usize; count];
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for &(i, j) in bonds {
        let (a, b) = (root(&mut parent, i as usize), root(&mut parent, j as usize));
        if a != b {
            let (big, small) = if size[a] >= size[b] { (a, b) } else { (b, a) };
            parent[small] = big;
            size[big] += size[small];
        }
    }
    (0..count).map(|i| size[root(&mut parent, i)]).collect()
}

/// Eqs 63, 64 from normalised (sorted, unique) bond lists.
pub fn bond_stats(bonds: &[(u32, u32)], initial: &[(u32, u32)]) -> BondStats {
    let current: HashSet<(u32, u32)> = bonds.iter().copied().collect();
    let intact = initial.iter().filter(|b| current.contains(b)).count();
    let n0 = initial.len();
    let ratio = |num: f64| (n0 > 0).then(|| num / n0 as f64);
    BondStats {
        bonds: bonds.len(),
        initial_bonds: n0,
        initial_bonds_intact: intact,
        damage_ratio: ratio(n0 as f64 - bonds.len() as f64),
        initial_bonds_broken: ratio((n0 - intact) as f64),
    }
}

/// The post-impact summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// (N0 − N)/N0 (eq 63); null when there were no initial bonds.
    pub damage_ratio: Option<f64>,
    /// (N_ID,0 − N_ID)/N_ID,0 (eq 64); null when there were no initial bonds.
    pub initial_bonds_broken: Option<f64>,
    /// Particles held by the wall / all particles (eq 65).
    pub capture_ratio: f64,
    /// Σ wall pull-off forces (eq 66 dry, eq 59 wet) per gram of agglomerate [N/g].
    #[serde(rename = "adhesive_force_N_per_g")]
    pub adhesive_force_n_per_g: f64,
    /// Particles not in the largest DBSCAN cluster (Table 4:1).
    pub fragmented_particles: usize,
    /// DBSCAN clusters of ≥ minPts particles other than the largest (Table 4:2).
    pub fragments: usize,
    /// Fragmented particles not in a fragment (Table 4:2's parenthesis).
    pub singles_and_binaries: usize,
    /// Particles outside the largest component of the bond graph ([`detached_particles`]):
    /// fragmented by their bonds, whether or not they have drifted ε away yet. Absent in
    /// summaries written before it was recorded.
    #[serde(default)]
    pub detached_particles: Option<usize>,
    /// Σ ½ m v² at impact / Σ E_bond over the initial bonds (eq 67); null without the incident
    /// kinetic energy or without initial bonds.
    pub delta: Option<f64>,
    /// Impact regime from the total fragmentation (4.5).
    pub regime: Regime,
    /// "dry" or "wet": which laws gave the adhesive force and bond energies.
    pub model: BondKind,
    /// Number of particles.
    pub particles: usize,
    /// 100 × fragmented_particles / particles [%].
    pub fragmented_percent: f64,
    /// Particles in the largest cluster.
    pub residual_particles: usize,
    /// Particles in the counted fragments.
    pub particles_in_fragments: usize,
    /// Fragmented particles with no neighbour within ε.
    pub singles: usize,
    /// Particles held by the wall.
    pub captured_particles: usize,
    /// Σ wall pull-off forces \[N\].
    #[serde(rename = "adhesive_force_N")]
    pub adhesive_force_n: f64,
    /// Agglomerate mass \[kg\].
    pub mass_kg: f64,
    /// Bond counts behind eqs 63, 64.
    pub bond_counts: BondStats,
    /// Σ E_bond over the initial bonds \[J\] (denominator of eq 67).
    #[serde(rename = "bond_energy_J")]
    pub bond_energy_j: f64,
    /// Σ ½ m v² at impact \[J\] (numerator of eq 67).
    #[serde(rename = "incident_kinetic_energy_J")]
    pub incident_kinetic_energy_j: Option<f64>,
    /// Σ ½ m v² of the analysed state \[J\].
    #[serde(rename = "kinetic_energy_J")]
    pub kinetic_energy_j: f64,
    /// DBSCAN ε used \[m\].
    pub neighbour_radius_m: f64,
    /// DBSCAN minPts used, the point itself included.
    pub min_points: usize,
}

/// Header of the time series CSV (one [`Summary::csv_row`] per line).
pub const CSV_HEADER: &str = "time_s,damage_ratio,initial_bonds_broken,capture_ratio,adhesive_force_N_per_g,fragmented_particles,fragments,singles_and_binaries,delta,regime,kinetic_energy_J,detached_particles";

impl Summary {
    /// Pretty JSON (the `summary.json` content).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a Summary always serialises")
    }

    /// One CSV line (no newline) under [`CSV_HEADER`] at simulated time `time` \[s\]; an unset
    /// value is an empty field. Floats in shortest round-trip form.
    pub fn csv_row(&self, time: f64) -> String {
        let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
        let regime = serde_json::to_value(self.regime).expect("a Regime always serialises");
        format!(
            "{time:e},{},{},{:e},{:e},{},{},{},{},{},{:e},{}",
            opt(self.damage_ratio),
            opt(self.initial_bonds_broken),
            self.capture_ratio,
            self.adhesive_force_n_per_g,
            self.fragmented_particles,
            self.fragments,
            self.singles_and_binaries,
            opt(self.delta),
            regime.as_str().unwrap_or_default(),
            self.kinetic_energy_j,
            self.detached_particles
                .map_or(String::new(), |d| d.to_string()),
        )
    }
}

/// Full result: the summary and the per-particle clustering (for dumps and pictures).
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The measures of thesis 3.5 (`summary.json`).
    pub summary: Summary,
    /// The DBSCAN label and kind of every particle.
    pub clustering: Clustering,
}

/// Σ E_bond over `bonds` (normalised or not) with the model's pair law (eqs 68, 69) \[J\].
pub fn total_bond_energy(particles: &Particles, bonds: &[(u32, u32)], model: &BondModel) -> f64 {
    bonds
        .iter()
        .map(|&(i, j)| {
            model.bond_energy(particles.radius[i as usize], particles.radius[j as usize])
        })
        .sum()
}

/// Σ wall pull-off force over the wall contacts (eq 66 dry, eq 59 wet) \[N\].
pub fn total_adhesive_force(
    particles: &Particles,
    wall_contacts: &[u32],
    model: &BondModel,
) -> f64 {
    wall_contacts
        .iter()
        .map(|&i| model.wall_pull_off_force(particles.radius[i as usize]))
        .sum()
}

/// Runs the whole analysis of section 3.5 on `input`.
pub fn analyse(
    input: &AnalysisInput,
    settings: &AnalysisSettings,
) -> Result<Analysis, AnalysisError> {
    settings.validate()?;
    let p = input.particles;
    validate_particles(p)?;
    let n = p.len();
    let bonds = normalise_bonds("bonds", input.bonds, n)?;
    let initial = normalise_bonds("initial_bonds", input.initial_bonds, n)?;
    let mut seen = HashSet::new();
    for (entry, &index) in input.wall_contacts.iter().enumerate() {
        if index as usize >= n {
            return Err(AnalysisError::IndexOutOfRange {
                list: "wall_contacts",
                entry,
                index,
                count: n,
            });
        }
        if !seen.insert(index) {
            return Err(AnalysisError::Duplicate {
                list: "wall_contacts",
                entry,
                what: format!("particle {index}"),
            });
        }
    }
    if let Some(e) = input.incident_kinetic_energy {
        check("incident_kinetic_energy", e, ">= 0 J", |x| x >= 0.0)?;
    }

    // The fragment count beside the bond and wall sums (two pool threads where there are;
    // each part is the same whichever thread runs it).
    let (clustering, (bond_counts, adhesive_force_n, bond_energy_j)) = rayon::join(
        || dbscan(&p.position, settings.neighbour_radius, settings.min_points),
        || {
            (
                bond_stats(&bonds, &initial),
                total_adhesive_force(p, input.wall_contacts, &settings.model),
                total_bond_energy(p, &initial, &settings.model),
            )
        },
    );
    let frag = fragment_stats(&clustering, settings.min_points);
    let mass_kg = p.total_mass();
    let delta = input
        .incident_kinetic_energy
        .filter(|_| bond_energy_j > 0.0)
        .map(|e| e / bond_energy_j);

    let summary = Summary {
        damage_ratio: bond_counts.damage_ratio,
        initial_bonds_broken: bond_counts.initial_bonds_broken,
        capture_ratio: input.wall_contacts.len() as f64 / n as f64,
        // kg → g: 1 kg = 1000 g.
        adhesive_force_n_per_g: adhesive_force_n / (mass_kg * 1000.0),
        fragmented_particles: frag.fragmented_particles,
        fragments: frag.fragments,
        singles_and_binaries: frag.singles_and_binaries,
        detached_particles: Some(detached_particles(n, &bonds)),
        delta,
        regime: Regime::from_fragmentation_percent(frag.fragmented_percent),
        model: settings.model.kind(),
        particles: n,
        fragmented_percent: frag.fragmented_percent,
        residual_particles: frag.residual_particles,
        particles_in_fragments: frag.particles_in_fragments,
        singles: frag.singles,
        captured_particles: input.wall_contacts.len(),
        adhesive_force_n,
        mass_kg,
        bond_counts,
        bond_energy_j,
        incident_kinetic_energy_j: input.incident_kinetic_energy,
        kinetic_energy_j: kinetic_energy(p),
        neighbour_radius_m: settings.neighbour_radius,
        min_points: settings.min_points,
    };
    Ok(Analysis {
        summary,
        clustering,
    })
}

#[cfg(test)]
mod tests {
    use super::{bonded_component_sizes, detached_particles};

    #[test]
    fn detached_counts_everything_outside_the_largest_bond_component() {
        // Components {0,1,2,3}, {4,5}, {6}: the largest holds 4 of 7.
        let bonds = [(0, 1), (1, 2), (3, 2), (4, 5)];
        assert_eq!(detached_particles(7, &bonds), 3);
        assert_eq!(bonded_component_sizes(7, &bonds), [4, 4, 4, 4, 2, 2, 1]);
        // One more bond joins {4,5} to the largest: only 6 is left.
        assert_eq!(
            detached_particles(7, &[(0, 1), (1, 2), (3, 2), (4, 5), (5, 0)]),
            1
        );
        // No bonds: every particle is its own component, the "largest" is one particle.
        assert_eq!(detached_particles(5, &[]), 4);
        assert_eq!(detached_particles(0, &[]), 0);
    }

    #[test]
    fn detached_is_independent_of_bond_order_and_direction() {
        // A chain 0-1-…-9 and a ring 10-…-14, given in scrambled order and both directions.
        let mut bonds: Vec<(u32, u32)> = (0..9).map(|i| (i + 1, i)).collect();
        bonds.extend((10..15).map(|i| (i, 10 + (i - 9) % 5)));
        bonds.reverse();
        assert_eq!(detached_particles(15, &bonds), 5);
        bonds.sort();
        assert_eq!(detached_particles(15, &bonds), 5);
    }
}
