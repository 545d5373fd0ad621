//! Determinism where the parallel path runs (paper/reliability.md, Threads).
//!
//! The engine's passes go parallel only above `PARALLEL_MIN_PAIRS` candidate pairs and with
//! more than one thread (src/engine/mod.rs), which a 300-particle agglomerate never reaches.
//! Here the committed 4000-particle agglomerates of paper/agglomerates/ (README there: formed
//! and wetted as in thesis 3.3.3 and 3.4) hit the wall at 5.2 m/s, the highest speed of the
//! thesis's grid (chapter 4, `THESIS_VELOCITIES` in src/sweep/mod.rs). From the first wall
//! contact, a segment of `SEGMENT` steps runs on a 1-thread pool (the sequential path) and on
//! a 2-thread pool (the parallel path), dry (JKR) and wet (0.1 %, lubrication integrated by
//! implicit conjugate gradients), and the full engine state (particles, contact and bridge
//! history, bincode: every f64 as its bits) must agree byte for byte.

use capdem::agglomerate::formation::AgglomerateFile;
use capdem::engine::{ContactId, PARALLEL_MIN_PAIRS, Simulation, ViscousIntegration};
use capdem::impact::run::Impact;
use std::path::Path;

/// Steps after the first wall contact: 7.2 µs at the `capdem impact` default step at
/// 5.2 m/s (7.2 ns), 37 µm of travel; bonds break (dry) or form (wet), particles reach the wall.
const SEGMENT: u64 = 1000;
const VELOCITY: f64 = 5.2;
/// The `capdem impact` default gap [m].
const GAP: f64 = 1e-6;

struct Segment {
    /// The engine state after the segment (bincode bytes).
    state: Vec<u8>,
    parallel_passes: u64,
    force_passes: u64,
    candidate_pairs: usize,
    wall_contacts: usize,
    steps_to_onset: u64,
    time_step: f64,
    wall_seconds: f64,
    /// Neighbour-list builds in the run (parallel above 1024 particles, src/neighbors.rs).
    neighbor_builds: u64,
    /// Bonds (JKR contacts, liquid bridges) at the first wall contact and at the end.
    bonds: (usize, usize),
}

fn wall_contacts(sim: &Simulation) -> usize {
    sim.contacts()
        .filter(|(id, _)| matches!(id, ContactId::Wall(_)))
        .count()
}

fn segment(file: &str, integration: ViscousIntegration, threads: usize) -> Segment {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    // AgglomerateFile::load reads the committed version-1 files too.
    let agg = AgglomerateFile::load(&path).expect("committed agglomerate loads");
    assert_eq!(agg.state.particles.len(), 4000, "{file}");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let clock = std::time::Instant::now();
    // Everything inside the pool, so the first force pass takes the same path as the rest.
    pool.install(|| {
        let mut impact = Impact::with_integration(&agg, VELOCITY, None, None, GAP, integration)
            .expect("impact sets up");
        let sim = &mut impact.sim;
        let (start, builds) = (sim.parallel_passes(), sim.neighbor_builds());
        let mut steps_to_onset = 0;
        while wall_contacts(sim) == 0 {
            sim.run(1).unwrap();
            steps_to_onset += 1;
            assert!(steps_to_onset < 1000, "{file}: no wall contact");
        }
        let bonds_at_onset = sim.bonds().len();
        sim.run(SEGMENT).unwrap();
        Segment {
            state: bincode::serde::encode_to_vec(sim.state(), bincode::config::standard()).unwrap(),
            parallel_passes: sim.parallel_passes() - start,
            force_passes: steps_to_onset + SEGMENT,
            candidate_pairs: sim.candidate_pairs(),
            wall_contacts: wall_contacts(sim),
            steps_to_onset,
            bonds: (bonds_at_onset, sim.bonds().len()),
            time_step: sim.time_step(),
            neighbor_builds: sim.neighbor_builds() - builds,
            wall_seconds: clock.elapsed().as_secs_f64(),
        }
    })
}

fn one_and_two_threads_agree(file: &str, integration: ViscousIntegration) {
    let one = segment(file, integration, 1);
    let two = segment(file, integration, 2);
    eprintln!(
        "{file} {integration:?}, dt {:.3e} s: onset after {} steps, {} candidate pairs, {} wall contacts \
         and bonds {} → {} after {SEGMENT} more, {} neighbour builds; parallel passes: {} on 1 thread ({:.1} s), {} of {} on 2 ({:.1} s)",
        one.time_step,
        one.steps_to_onset,
        one.candidate_pairs,
        one.wall_contacts,
        one.bonds.0,
        one.bonds.1,
        one.neighbor_builds,
        one.parallel_passes,
        one.wall_seconds,
        two.parallel_passes,
        two.force_passes,
        two.wall_seconds
    );
    // The paths that are compared: sequential on one thread, parallel on two.
    assert_eq!(one.parallel_passes, 0, "{file}: 1 thread ran in parallel");
    assert!(one.candidate_pairs >= PARALLEL_MIN_PAIRS, "{file}");
    assert_eq!(
        two.parallel_passes, two.force_passes,
        "{file}: every pass on 2 threads should be parallel"
    );
    // A real impact segment: particles on the wall, bonds broken or formed.
    assert!(one.wall_contacts >= 10, "{file}: {}", one.wall_contacts);
    assert_ne!(one.bonds.0, one.bonds.1, "{file}: no bond changed");
    assert_eq!(one.steps_to_onset, two.steps_to_onset, "{file}");
    assert_eq!(
        one.state.len(),
        two.state.len(),
        "{file}: state sizes differ"
    );
    if let Some(k) = (0..one.state.len()).find(|&k| one.state[k] != two.state[k]) {
        panic!(
            "{file} {integration:?}: 1 and 2 threads differ from byte {k} of {}",
            one.state.len()
        );
    }
}

#[test]
fn dry_impact_is_thread_count_independent_on_the_parallel_path() {
    one_and_two_threads_agree(
        "paper/agglomerates/dry4000.ck",
        ViscousIntegration::Explicit,
    );
}

#[test]
fn wet_implicit_impact_is_thread_count_independent_on_the_parallel_path() {
    one_and_two_threads_agree(
        "paper/agglomerates/wet4000_0.1.ck",
        ViscousIntegration::ImplicitGlobalIterative,
    );
}
