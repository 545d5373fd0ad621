//! The thesis-scale sweep as a list of independent runs: planned once, run in shares
//! (one process, several, or a cluster job array), and collected.
//!
//! - **Plan.** Every (liquid content, impact velocity, seed) is one [`SweepCase`] with a
//!   stable id; the plan is written to `DIR/plan.json`.
//! - **Run.** `run --shard K/N` takes the cases whose plan index i has i mod N = K−1
//!   (1-based K, as SLURM array task ids usually are). A case is done when its
//!   `cases/<id>/summary.json` exists; that file is written last and atomically, so a
//!   killed run leaves the case undone and a finished case is never redone.
//! - **Collect.** Reads every case's summary in plan order, so the table does not depend
//!   on how the cases were sharded.

pub mod figures;
pub mod runner;

use crate::analysis::Summary;
use crate::io::atomic::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One run of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepCase {
    /// Stable name, also the folder name: e.g. `wet0.001_v2.5_seed3`.
    pub id: String,
    /// Liquid volume fraction of particle volume; 0 means the dry (JKR) agglomerate.
    pub liquid_content: f64,
    /// Impact velocity along the wall normal [m/s].
    pub velocity: f64,
    /// Seed of the agglomerate's formation.
    pub seed: u64,
}

/// The whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    /// Particles per agglomerate.
    pub particles: usize,
    /// Time integration of the viscous damping in the wet impacts (plans written before
    /// this field existed mean explicit).
    #[serde(default)]
    pub viscous_integration: crate::engine::ViscousIntegration,
    /// Relative residual of the conjugate gradients (`None`, and plans written before this
    /// field existed: [`crate::engine::viscous::CG_TOLERANCE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_tolerance: Option<f64>,
    pub cases: Vec<SweepCase>,
}

#[derive(Debug, Error)]
pub enum SweepError {
    #[error("invalid shard {shard}: expected K/N with 1 <= K <= N")]
    Shard { shard: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Format { path: PathBuf, message: String },
    #[error("case {id} failed: {message}")]
    Case { id: String, message: String },
    #[error("{} case(s) have no summary yet: {}", missing.len(), missing.join(", "))]
    Missing { missing: Vec<String> },
}

/// The thesis's grid (chapter 4): dry, 0.01 %, 0.1 %, 1 % × 0.5–5.2 m/s.
pub const THESIS_LIQUID_CONTENTS: [f64; 4] = [0.0, 1e-4, 1e-3, 1e-2];
pub const THESIS_VELOCITIES: [f64; 7] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 5.2];

impl SweepPlan {
    /// Every combination, ordered by liquid content, then seed, then velocity (so that
    /// consecutive cases of one shard tend to share an agglomerate).
    pub fn grid(
        particles: usize,
        liquid_contents: &[f64],
        velocities: &[f64],
        seeds: &[u64],
    ) -> Self {
        let mut cases = Vec::new();
        for &liquid_content in liquid_contents {
            for &seed in seeds {
                for &velocity in velocities {
                    let wetness = if liquid_content == 0.0 {
                        "dry".to_string()
                    } else {
                        format!("wet{liquid_content}")
                    };
                    cases.push(SweepCase {
                        id: format!("{wetness}_v{velocity}_seed{seed}"),
                        liquid_content,
                        velocity,
                        seed,
                    });
                }
            }
        }
        SweepPlan {
            particles,
            viscous_integration: Default::default(),
            cg_tolerance: None,
            cases,
        }
    }

    pub fn save(&self, dir: &Path) -> Result<(), SweepError> {
        let path = dir.join("plan.json");
        let text = serde_json::to_string_pretty(self).expect("plan serialises");
        write_atomic(&path, text.as_bytes()).map_err(|source| SweepError::Io { path, source })
    }

    pub fn load(dir: &Path) -> Result<Self, SweepError> {
        let path = dir.join("plan.json");
        let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Io {
            path: path.clone(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| SweepError::Format {
            path,
            message: e.to_string(),
        })
    }

    /// The cases of shard `k` of `n` (1-based `k`): plan index i with i mod n = k − 1.
    pub fn shard(&self, k: usize, n: usize) -> impl Iterator<Item = &SweepCase> {
        self.cases
            .iter()
            .enumerate()
            .filter(move |(i, _)| i % n == k - 1)
            .map(|(_, c)| c)
    }
}

/// Parses `K/N` with 1 ≤ K ≤ N.
pub fn parse_shard(text: &str) -> Result<(usize, usize), SweepError> {
    let bad = || SweepError::Shard {
        shard: text.to_string(),
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Folder of one case's outputs.
pub fn case_dir(dir: &Path, case: &SweepCase) -> PathBuf {
    dir.join("cases").join(&case.id)
}

fn summary_path(dir: &Path, case: &SweepCase) -> PathBuf {
    case_dir(dir, case).join("summary.json")
}

/// Whether a case has finished (its summary exists).
pub fn is_done(dir: &Path, case: &SweepCase) -> bool {
    summary_path(dir, case).is_file()
}

/// Runs the undone cases of a shard with `run_case(case, case_dir)`, which returns the
/// case's summary; the summary is then written atomically, marking the case done.
/// Returns the ids run now (cases already done are skipped).
pub fn run_shard(
    dir: &Path,
    plan: &SweepPlan,
    (k, n): (usize, usize),
    mut run_case: impl FnMut(&SweepCase, &Path) -> Result<Summary, String>,
) -> Result<Vec<String>, SweepError> {
    let mut ran = Vec::new();
    for case in plan.shard(k, n) {
        if is_done(dir, case) {
            continue;
        }
        let out = case_dir(dir, case);
        std::fs::create_dir_all(&out).map_err(|source| SweepError::Io {
            path: out.clone(),
            source,
        })?;
        let summary = run_case(case, &out).map_err(|message| SweepError::Case {
            id: case.id.clone(),
            message,
        })?;
        let path = summary_path(dir, case);
        write_atomic(&path, summary.to_json().as_bytes())
            .map_err(|source| SweepError::Io { path, source })?;
        ran.push(case.id.clone());
    }
    Ok(ran)
}

/// One collected row: the case and its summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollectedRun {
    pub case: SweepCase,
    pub summary: Summary,
}

/// Reads every case's summary in plan order; refuses to collect an unfinished sweep.
pub fn collect(dir: &Path, plan: &SweepPlan) -> Result<Vec<CollectedRun>, SweepError> {
    let missing: Vec<String> = plan
        .cases
        .iter()
        .filter(|c| !is_done(dir, c))
        .map(|c| c.id.clone())
        .collect();
    if !missing.is_empty() {
        return Err(SweepError::Missing { missing });
    }
    collect_finished(dir, plan)
}

/// Reads the summaries of the finished cases in plan order (for figures of a sweep still
/// running; [`collect`] is the strict one).
pub fn collect_finished(dir: &Path, plan: &SweepPlan) -> Result<Vec<CollectedRun>, SweepError> {
    plan.cases
        .iter()
        .filter(|c| is_done(dir, c))
        .map(|case| {
            let path = summary_path(dir, case);
            let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Io {
                path: path.clone(),
                source,
            })?;
            let summary = serde_json::from_str(&text).map_err(|e| SweepError::Format {
                path,
                message: e.to_string(),
            })?;
            Ok(CollectedRun {
                case: case.clone(),
                summary,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_grid_has_every_combination_once() {
        let plan = SweepPlan::grid(
            4000,
            &THESIS_LIQUID_CONTENTS,
            &THESIS_VELOCITIES,
            &[1, 2, 3],
        );
        assert_eq!(plan.cases.len(), 4 * 7 * 3);
        let mut ids: Vec<&str> = plan.cases.iter().map(|c| c.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), plan.cases.len());
    }

    #[test]
    fn shards_partition_the_plan() {
        let plan = SweepPlan::grid(100, &THESIS_LIQUID_CONTENTS, &THESIS_VELOCITIES, &[1, 2]);
        for n in 1..=7 {
            let mut seen: Vec<String> = (1..=n)
                .flat_map(|k| plan.shard(k, n).map(|c| c.id.clone()))
                .collect();
            seen.sort();
            let mut all: Vec<String> = plan.cases.iter().map(|c| c.id.clone()).collect();
            all.sort();
            assert_eq!(seen, all, "n = {n}");
        }
    }

    #[test]
    fn shard_syntax_is_checked() {
        assert_eq!(parse_shard("2/5").unwrap(), (2, 5));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            let err = parse_shard(bad).unwrap_err().to_string();
            assert!(err.contains(bad) && err.contains("1 <= K <= N"), "{err}");
        }
    }

    /// A real (tiny) analysis whose numbers depend on the case, standing in for an impact.
    fn fake_impact(case: &SweepCase) -> Summary {
        use crate::analysis::{AnalysisInput, AnalysisSettings, BondKind, analyse};
        use crate::state::{Particles, Vec3};
        let mut p = Particles::default();
        for k in 0..6 {
            let x = k as f64 * 30e-6 * (1.0 + case.velocity);
            p.push(Vec3::new(x, case.seed as f64 * 1e-6, 0.0), 11e-6, 2500.0, 0);
        }
        let bonds = [(0, 1), (1, 2)];
        let input = AnalysisInput {
            particles: &p,
            bonds: &bonds,
            initial_bonds: &[(0, 1), (1, 2), (2, 3)],
            wall_contacts: &[0],
            incident_kinetic_energy: Some(1e-9 * case.velocity),
        };
        let kind = if case.liquid_content == 0.0 {
            BondKind::Dry
        } else {
            BondKind::Wet
        };
        analyse(&input, &AnalysisSettings::thesis(kind))
            .unwrap()
            .summary
    }

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("capdem-sweep-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn sharded_collect_equals_single_process_and_resume_skips_finished_cases() {
        let plan = SweepPlan::grid(6, &[0.0, 1e-3], &[0.5, 1.0, 2.0], &[1, 2]);
        let single = temp_dir("single");
        plan.save(&single).unwrap();
        assert_eq!(SweepPlan::load(&single).unwrap(), plan);
        run_shard(&single, &plan, (1, 1), |c, _| Ok(fake_impact(c))).unwrap();
        let reference = collect(&single, &plan).unwrap();

        // Three shards; shard 2 is "killed" after its first case, then resumed.
        let sharded = temp_dir("sharded");
        let mut calls = 0;
        let killed = run_shard(&sharded, &plan, (2, 3), |c, _| {
            calls += 1;
            if calls == 2 {
                Err("killed".into())
            } else {
                Ok(fake_impact(c))
            }
        });
        assert!(matches!(killed, Err(SweepError::Case { .. })));
        assert!(matches!(
            collect(&sharded, &plan),
            Err(SweepError::Missing { .. })
        ));
        let resumed = run_shard(&sharded, &plan, (2, 3), |c, _| Ok(fake_impact(c))).unwrap();
        assert_eq!(
            resumed.len(),
            plan.shard(2, 3).count() - 1,
            "the finished case is not redone"
        );
        for k in [1, 3] {
            run_shard(&sharded, &plan, (k, 3), |c, _| Ok(fake_impact(c))).unwrap();
        }
        assert_eq!(collect(&sharded, &plan).unwrap(), reference);
        assert!(
            run_shard(&sharded, &plan, (1, 1), |_, _| -> Result<Summary, String> {
                panic!("everything is done")
            })
            .unwrap()
            .is_empty()
        );
        std::fs::remove_dir_all(single).unwrap();
        std::fs::remove_dir_all(sharded).unwrap();
    }
}
