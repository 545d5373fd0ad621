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
    /// The scene of every run, as TOML (`sweep plan --scene`; `None`, and plans written before
    /// this field existed: the thesis's). The plan's particle count, seeds, liquid contents
    /// and velocities take the place of the scene's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
    /// Every run, in plan order.
    pub cases: Vec<SweepCase>,
}

/// Why a sweep operation failed.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A `--shard` that is not K/N with 1 ≤ K ≤ N.
    #[error("invalid shard {shard}: expected K/N with 1 <= K <= N")]
    Shard {
        /// The shard as given.
        shard: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A file could be read but not parsed.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A task panicked (the message of the panic).
    #[error("a sweep task panicked: {message}")]
    Panic {
        /// The panic's payload, as text.
        message: String,
    },
    /// An agglomerate the cases need could not be formed or wetted.
    #[error("{what} could not be made: {message}")]
    Prepare {
        /// Which agglomerate.
        what: String,
        /// Why.
        message: String,
    },
    /// One case's impact failed.
    #[error("case {id} failed: {message}")]
    Case {
        /// The case.
        id: String,
        /// Why.
        message: String,
    },
    /// `collect` on a sweep with unfinished cases.
    #[error("{} case(s) have no summary yet: {}", missing.len(), missing.join(", "))]
    Missing {
        /// The unfinished cases.
        missing: Vec<String>,
    },
}

/// The thesis's grid (chapter 4): dry, 0.01 %, 0.1 %, 1 % × 0.5–5.2 m/s.
pub const THESIS_LIQUID_CONTENTS: [f64; 4] = [0.0, 1e-4, 1e-3, 1e-2];
/// The thesis's impact velocities (Tables 4:1, 4:2) [m/s].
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
            scene: None,
            particles,
            viscous_integration: Default::default(),
            cg_tolerance: None,
            cases,
        }
    }

    /// Writes the plan to `dir/plan.json` (atomically).
    pub fn save(&self, dir: &Path) -> Result<(), SweepError> {
        let path = dir.join("plan.json");
        let text = serde_json::to_string_pretty(self).expect("plan serialises");
        write_atomic(&path, text.as_bytes()).map_err(|source| SweepError::Io { path, source })
    }

    /// Reads `dir/plan.json`.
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

/// An agglomerate that impacts share: the dry one of a seed, or that one wetted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgglomerateKey {
    /// The formation seed.
    pub seed: u64,
    /// 0 for the dry agglomerate.
    pub liquid_content: f64,
}

impl AgglomerateKey {
    /// The agglomerate `case` impacts.
    pub fn of(case: &SweepCase) -> Self {
        AgglomerateKey {
            seed: case.seed,
            liquid_content: case.liquid_content,
        }
    }

    /// The agglomerate this one is made from (a wet one is the dry one wetted).
    pub fn source(&self) -> Option<Self> {
        (self.liquid_content != 0.0).then_some(AgglomerateKey {
            seed: self.seed,
            liquid_content: 0.0,
        })
    }
}

impl std::fmt::Display for AgglomerateKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.liquid_content == 0.0 {
            write!(f, "dry agglomerate of seed {}", self.seed)
        } else {
            write!(
                f,
                "agglomerate of seed {} wetted at {}",
                self.seed, self.liquid_content
            )
        }
    }
}

/// How a shard is run on one machine.
#[derive(Debug, Clone, Copy)]
pub struct Workers {
    /// Tasks run at once (agglomerates formed or wetted, impacts), each on its own thread.
    pub jobs: usize,
    /// Threads of each task's own rayon pool; `None`: the pool of the caller (results
    /// do not depend on it).
    pub threads_per_job: Option<usize>,
}

impl Workers {
    /// One task at a time on the current rayon pool's threads.
    pub const SEQUENTIAL: Workers = Workers {
        jobs: 1,
        threads_per_job: None,
    };

    /// `jobs` tasks at once sharing the machine's cores (at least one thread each).
    pub fn sharing_cores(jobs: usize) -> Workers {
        Workers {
            jobs: jobs.max(1),
            threads_per_job: Some((cores() / jobs.max(1)).max(1)),
        }
    }

    /// One single-threaded task per core.
    pub fn one_per_core() -> Workers {
        Workers::sharing_cores(cores())
    }
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A task of a shard: make an agglomerate, or run an impact (plan index).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Task {
    Prepare(usize),
    Impact(usize),
}

/// What a free worker does next.
enum Next {
    Run(Task),
    /// Nothing is ready: wait for a running task to end.
    Wait,
    /// Every task is done, or one failed.
    Finished,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Progress {
    Waiting,
    Running,
    Done,
}

/// The shared state of the workers of [`run_shard`].
struct Schedule {
    keys: Vec<(AgglomerateKey, Progress)>,
    cases: Vec<(usize, Progress)>,
    failure: Option<SweepError>,
}

impl Schedule {
    fn key_done(&self, key: AgglomerateKey) -> bool {
        self.keys
            .iter()
            .any(|&(k, p)| k == key && p == Progress::Done)
    }

    /// The next task by priority, marked running: agglomerates first (they gate the
    /// impacts; the wettings are the long ones), then impacts in plan order whose
    /// agglomerate exists.
    fn next(&mut self, plan: &SweepPlan) -> Next {
        if self.failure.is_some() {
            return Next::Finished;
        }
        let ready = |s: &Self, key: AgglomerateKey| key.source().is_none_or(|k| s.key_done(k));
        if let Some(i) = (0..self.keys.len())
            .find(|&i| self.keys[i].1 == Progress::Waiting && ready(self, self.keys[i].0))
        {
            self.keys[i].1 = Progress::Running;
            return Next::Run(Task::Prepare(i));
        }
        if let Some(i) = (0..self.cases.len()).find(|&i| {
            self.cases[i].1 == Progress::Waiting
                && self.key_done(AgglomerateKey::of(&plan.cases[self.cases[i].0]))
        }) {
            self.cases[i].1 = Progress::Running;
            return Next::Run(Task::Impact(self.cases[i].0));
        }
        if self.cases.iter().all(|&(_, p)| p == Progress::Done) {
            Next::Finished
        } else {
            Next::Wait
        }
    }
}

/// Runs the undone cases of shard `(k, n)` on `workers`. Each agglomerate the shard needs
/// is made once by `prepare` (a wetting after its dry agglomerate) before the impacts that
/// hit it; `run_case(case, case_dir)` returns an impact's summary.json text, which is then
/// written atomically, marking the case done. Free workers take agglomerates first, then impacts
/// in plan order. Returns the ids run now in the order they finished (cases already done
/// are skipped). The first failure stops the hand-out of new tasks and is returned once the
/// running ones end. Every task is deterministic, so the outputs do not depend on
/// `workers` or on the order the tasks finish.
pub fn run_shard(
    dir: &Path,
    plan: &SweepPlan,
    (k, n): (usize, usize),
    workers: Workers,
    prepare: impl Fn(AgglomerateKey) -> Result<(), String> + Sync,
    run_case: impl Fn(&SweepCase, &Path) -> Result<String, String> + Sync,
) -> Result<Vec<String>, SweepError> {
    let mut keys: Vec<(AgglomerateKey, Progress)> = Vec::new();
    let mut cases = Vec::new();
    for (i, case) in plan.cases.iter().enumerate() {
        if i % n != k - 1 || is_done(dir, case) {
            continue;
        }
        let key = AgglomerateKey::of(case);
        for needed in key.source().into_iter().chain([key]) {
            if !keys.iter().any(|&(k, _)| k == needed) {
                keys.push((needed, Progress::Waiting));
            }
        }
        cases.push((i, Progress::Waiting));
    }
    let schedule = std::sync::Mutex::new(Schedule {
        keys,
        cases,
        failure: None,
    });
    let changed = std::sync::Condvar::new();
    let ran = std::sync::Mutex::new(Vec::new());

    let run_task = |task: Task| -> Result<(), SweepError> {
        match task {
            Task::Prepare(i) => {
                let key = schedule.lock().unwrap().keys[i].0;
                prepare(key).map_err(|message| SweepError::Prepare {
                    what: key.to_string(),
                    message,
                })
            }
            Task::Impact(i) => {
                let case = &plan.cases[i];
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
                write_atomic(&path, summary.as_bytes())
                    .map_err(|source| SweepError::Io { path, source })?;
                ran.lock().unwrap().push(case.id.clone());
                Ok(())
            }
        }
    };
    let worker = || {
        loop {
            let task = {
                let mut s = schedule.lock().unwrap();
                loop {
                    match s.next(plan) {
                        Next::Run(task) => break task,
                        Next::Finished => return,
                        Next::Wait => s = changed.wait(s).unwrap(),
                    }
                }
            };
            // A panicking task is a failure too, so the other workers do not wait forever.
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_task(task)))
                .unwrap_or_else(|panic| {
                    let message = panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "panicked".to_string());
                    Err(SweepError::Panic { message })
                });
            let mut s = schedule.lock().unwrap();
            match result {
                Ok(()) => match task {
                    Task::Prepare(i) => s.keys[i].1 = Progress::Done,
                    Task::Impact(i) => {
                        if let Some(c) = s.cases.iter_mut().find(|c| c.0 == i) {
                            c.1 = Progress::Done;
                        }
                    }
                },
                Err(e) => {
                    s.failure.get_or_insert(e);
                }
            }
            changed.notify_all();
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..workers.jobs.max(1) {
            scope.spawn(|| {
                let pool = workers.threads_per_job.and_then(|threads| {
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .ok()
                });
                match pool {
                    Some(pool) => pool.install(worker),
                    None => worker(),
                }
            });
        }
    });
    match schedule.into_inner().unwrap().failure {
        Some(e) => Err(e),
        None => Ok(ran.into_inner().unwrap()),
    }
}

/// One collected row: the case and its summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollectedRun {
    /// The case.
    pub case: SweepCase,
    /// Its summary.json.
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
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};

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

    fn no_preparation(_: AgglomerateKey) -> Result<(), String> {
        Ok(())
    }

    #[test]
    fn sharded_collect_equals_single_process_and_resume_skips_finished_cases() {
        let plan = SweepPlan::grid(6, &[0.0, 1e-3], &[0.5, 1.0, 2.0], &[1, 2]);
        let single = temp_dir("single");
        plan.save(&single).unwrap();
        assert_eq!(SweepPlan::load(&single).unwrap(), plan);
        let sequential = Workers::SEQUENTIAL;
        run_shard(
            &single,
            &plan,
            (1, 1),
            sequential,
            no_preparation,
            |c, _| Ok(fake_impact(c).to_json()),
        )
        .unwrap();
        let reference = collect(&single, &plan).unwrap();

        // Three shards; shard 2 is "killed" after its first case, then resumed.
        let sharded = temp_dir("sharded");
        let calls = AtomicUsize::new(0);
        let killed = run_shard(
            &sharded,
            &plan,
            (2, 3),
            sequential,
            no_preparation,
            |c, _| {
                if calls.fetch_add(1, Ordering::SeqCst) == 1 {
                    Err("killed".into())
                } else {
                    Ok(fake_impact(c).to_json())
                }
            },
        );
        assert!(matches!(killed, Err(SweepError::Case { .. })));
        assert!(matches!(
            collect(&sharded, &plan),
            Err(SweepError::Missing { .. })
        ));
        let resumed = run_shard(
            &sharded,
            &plan,
            (2, 3),
            sequential,
            no_preparation,
            |c, _| Ok(fake_impact(c).to_json()),
        )
        .unwrap();
        assert_eq!(
            resumed.len(),
            plan.shard(2, 3).count() - 1,
            "the finished case is not redone"
        );
        for k in [1, 3] {
            run_shard(
                &sharded,
                &plan,
                (k, 3),
                sequential,
                no_preparation,
                |c, _| Ok(fake_impact(c).to_json()),
            )
            .unwrap();
        }
        assert_eq!(collect(&sharded, &plan).unwrap(), reference);
        let everything_done = run_shard(
            &sharded,
            &plan,
            (1, 1),
            sequential,
            |_| panic!("nothing to prepare"),
            |_, _| -> Result<String, String> { panic!("everything is done") },
        );
        assert!(everything_done.unwrap().is_empty());
        std::fs::remove_dir_all(single).unwrap();
        std::fs::remove_dir_all(sharded).unwrap();
    }

    /// Several workers: every agglomerate is made once, after the one it is made from and
    /// before any impact on it; each task runs on a pool of the stated size; the results
    /// equal one worker's.
    #[test]
    fn workers_make_each_agglomerate_once_before_its_impacts() {
        let plan = SweepPlan::grid(6, &[0.0, 1e-4, 1e-3], &[0.5, 1.0, 2.0], &[1, 2]);
        let single = temp_dir("one-worker");
        run_shard(
            &single,
            &plan,
            (1, 1),
            Workers::SEQUENTIAL,
            no_preparation,
            |c, _| Ok(fake_impact(c).to_json()),
        )
        .unwrap();
        let reference = collect(&single, &plan).unwrap();

        let parallel = temp_dir("three-workers");
        let workers = Workers {
            jobs: 3,
            threads_per_job: Some(2),
        };
        let made = Mutex::new(Vec::<AgglomerateKey>::new());
        let ran = run_shard(
            &parallel,
            &plan,
            (1, 1),
            workers,
            |key| {
                assert_eq!(rayon::current_num_threads(), 2);
                let made_now = made.lock().unwrap();
                if let Some(source) = key.source() {
                    assert!(made_now.contains(&source), "{key} before {source}");
                }
                assert!(!made_now.contains(&key), "{key} made twice");
                drop(made_now);
                // Making takes time: idle workers must wait for it, not start impacts.
                std::thread::sleep(std::time::Duration::from_millis(20));
                made.lock().unwrap().push(key);
                Ok(())
            },
            |c, _| {
                assert_eq!(rayon::current_num_threads(), 2);
                let key = AgglomerateKey::of(c);
                assert!(made.lock().unwrap().contains(&key), "{} before {key}", c.id);
                Ok(fake_impact(c).to_json())
            },
        )
        .unwrap();
        assert_eq!(
            made.lock().unwrap().len(),
            2 * 3,
            "2 seeds x 3 agglomerates"
        );
        assert_eq!(ran.len(), plan.cases.len());
        assert_eq!(collect(&parallel, &plan).unwrap(), reference);
        std::fs::remove_dir_all(single).unwrap();
        std::fs::remove_dir_all(parallel).unwrap();
    }

    /// A failed wetting names its agglomerate and no impact on it runs; a panicking impact
    /// ends the run with an error instead of leaving the other workers waiting.
    #[test]
    fn a_failed_task_stops_the_run_with_its_reason() {
        let plan = SweepPlan::grid(6, &[0.0, 1e-3], &[0.5, 2.0], &[1]);
        let dir = temp_dir("failing");
        let workers = Workers {
            jobs: 2,
            threads_per_job: Some(1),
        };
        let err = run_shard(
            &dir,
            &plan,
            (1, 1),
            workers,
            |key| match key.source() {
                Some(_) => Err("liquid blew up".into()),
                None => Ok(()),
            },
            |c, _| {
                assert_eq!(
                    c.liquid_content, 0.0,
                    "{} ran without its agglomerate",
                    c.id
                );
                Ok(fake_impact(c).to_json())
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("seed 1 wetted at 0.001") && err.contains("liquid blew up"),
            "{err}"
        );
        assert!(
            plan.cases
                .iter()
                .all(|c| c.liquid_content == 0.0 || !is_done(&dir, c))
        );

        let dir2 = temp_dir("panicking");
        let err = run_shard(&dir2, &plan, (1, 1), workers, no_preparation, |c, _| {
            if c.velocity == 2.0 {
                panic!("assertion in {}", c.id)
            }
            Ok(fake_impact(c).to_json())
        })
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("panicked") && err.contains("assertion in"),
            "{err}"
        );
        let _ = std::fs::remove_dir_all(dir);
        let _ = std::fs::remove_dir_all(dir2);
    }
}
