//! `capdem crosscheck lammps impact AGG --velocity V --output DIR`: one dry impact in both
//! codes from the same initial state, with the same step and end time, both final states
//! analysed by capdem's own analysis ([`crate::analysis::analyse`]).
//!
//! capdem runs [`crate::impact::run::Impact`] (the `capdem impact` run: default step, stopping
//! rule) on one thread, with the agglomerate's conventions or, with `--conventions
//! lammps_matched`, LAMMPS's JKR break and friction limit in their place
//! ([`crate::contact::ConventionsPreset`]); its end time is then LAMMPS's. LAMMPS gets the placed agglomerate as a
//! data file (`lammps/data.lmp`) and the [`super::mapping::Mapping`] input (`lammps/in.lmp`),
//! runs the same number of steps of `fix nve/sphere` on one thread, and its final state comes
//! back through the library: positions, velocities, spins (`lammps_gather_atoms`), the pairs
//! in contact (`compute property/local patom1 patom2` with `compute pair/local dist force`:
//! a JKR pair is a bond while its force is non-zero) and the wall contacts (`fix wall/gran …
//! contacts`, column 1).
//!
//! Initial state: LAMMPS forms a JKR contact only where the spheres overlap (δ > 0), so the
//! agglomerate's bonds held in tension (δ < 0) at rest do not exist in LAMMPS's first step.
//! They are counted in `comparison.json` (`initial_bonds_in_tension`); the damage ratio of
//! both codes is taken against capdem's initial bonds.

use super::lammps::{Lammps, LammpsError};
use super::mapping::{Mapping, RadiusClasses, lammps_break_separation};
use crate::agglomerate::formation::AgglomerateFile;
use crate::analysis::{AnalysisInput, AnalysisSettings, Summary, analyse, normalise_bonds};
use crate::contact::{Conventions, ConventionsPreset};
use crate::engine::ViscousIntegration;
use crate::error::{InputError, check};
use crate::impact::run::{Impact, scene_of};
use crate::io::atomic::write_atomic;
use crate::io::dump::{DumpView, write_dump};
use crate::material::PairTable;
use crate::state::{Particles, Vec3};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One code's result.
#[derive(Debug, Clone, Serialize)]
pub struct CodeRun {
    /// The code and its version (`capdem 0.1.0`, `LAMMPS … (PyPI wheel, GRANULAR)`).
    pub code: String,
    /// capdem's analysis of this code's final state.
    pub summary: Summary,
    /// Wall time of the run on one thread \[s\]: LAMMPS's `run` command; capdem's run loop,
    /// which includes its analysis every 0.5 µs (the stopping rule's samples).
    pub wall_time_s: f64,
    /// CPU time of the process over the same run \[s\] (user + system, /proc/self/stat; on a
    /// shared machine the fair comparison of the two codes). None where /proc is missing.
    pub cpu_time_s: Option<f64>,
    /// Time steps run (the same in both codes).
    pub steps: u64,
}

/// User + system CPU time of this process \[s\], from /proc/self/stat (fields 14 and 15, in
/// clock ticks of 1/100 s: Linux's USER_HZ, fixed for user space).
pub fn process_cpu_time() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: count after it.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn cpu_since(start: Option<f64>) -> Option<f64> {
    Some(process_cpu_time()? - start?)
}

/// Both codes' results side by side (`comparison.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Path of the agglomerate file.
    pub agglomerate: String,
    /// Impact speed \[m/s\].
    pub velocity_m_per_s: f64,
    /// Time step of both runs \[s\].
    pub time_step_s: f64,
    /// Simulated time of both runs \[s\].
    pub end_time_s: f64,
    /// "capdem's stopping rule" or "--end-time".
    pub end_time_from: String,
    /// Number of particles.
    pub particles: usize,
    /// Radius classes (LAMMPS atom types) of the per-type damping calibration.
    pub radius_classes: usize,
    /// `--conventions`: the agglomerate's own (`as_stated`) or `lammps_matched`.
    pub capdem_conventions_preset: ConventionsPreset,
    /// The conventions capdem's law ran with (see mapping.rs for LAMMPS's).
    pub capdem_conventions: Conventions,
    /// LAMMPS's version as YYYYMMDD ([`super::lammps::Lammps::version`]).
    pub lammps_version: i32,
    /// Bonds of the agglomerate at the start (capdem's).
    pub initial_bonds: usize,
    /// capdem initial bonds with δ < 0 (not formed in LAMMPS's first step).
    pub initial_bonds_in_tension: usize,
    /// Of those, the ones beyond LAMMPS's JKR break separation (LAMMPS cannot hold them).
    pub initial_bonds_beyond_lammps_break: usize,
    /// capdem's run.
    pub capdem: CodeRun,
    /// LAMMPS's run.
    pub lammps: CodeRun,
}

fn overlap(p: &Particles, i: usize, j: usize) -> f64 {
    p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm()
}

/// The LAMMPS data file of the placed agglomerate (atom style sphere; IDs i + 1).
fn data_file(p: &Particles, classes: &RadiusClasses) -> String {
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for i in 0..p.len() {
        for k in 0..3 {
            lo[k] = lo[k].min(p.position[i][k] - p.radius[i]);
            hi[k] = hi[k].max(p.position[i][k] + p.radius[i]);
        }
    }
    let mut s = String::from("capdem crosscheck lammps impact: the placed agglomerate\n\n");
    let _ = writeln!(s, "{} atoms\n{} atom types\n", p.len(), classes.count());
    // Shrink-wrapped boundaries follow the atoms; these bounds only have to contain them.
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "{:.17e} {:.17e} {name}lo {name}hi", lo[k], hi[k]);
    }
    s.push_str("\nAtoms # sphere\n\n");
    for i in 0..p.len() {
        let x = p.position[i];
        let density = p.mass[i] / (4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3));
        let _ = writeln!(
            s,
            "{} {} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            i + 1,
            classes.of_particle[i] + 1,
            2.0 * p.radius[i],
            density,
            x.x,
            x.y,
            x.z
        );
    }
    s.push_str("\nVelocities\n\n");
    for i in 0..p.len() {
        let (v, w) = (p.velocity[i], p.angular_velocity[i]);
        let _ = writeln!(
            s,
            "{} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            i + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    s
}

/// The LAMMPS input script (everything before `run`).
fn input_script(map: &Mapping, dt: f64, skin: f64) -> String {
    let mut s = String::from(
        "# capdem crosscheck lammps impact (issue 15): capdem's law and materials as LAMMPS GRANULAR\n",
    );
    s.push_str("units si\natom_style sphere\natom_modify map array\nboundary m m m\n");
    s.push_str("read_data data.lmp\n");
    s.push_str("comm_modify vel yes\n");
    let _ = writeln!(
        s,
        "neighbor {skin:.17e} bin\nneigh_modify delay 0 every 1 check yes"
    );
    s.push_str(&map.pair_commands());
    s.push_str(&map.group_commands());
    s.push_str(&map.wall_commands(0.0));
    s.push_str("fix integrate all nve/sphere\n");
    let _ = writeln!(s, "timestep {dt:.17e}");
    s.push_str("compute pairs all property/local patom1 patom2\n");
    s.push_str("compute pairforce all pair/local dist force\n");
    s.push_str("thermo 0\n");
    s
}

/// Runs LAMMPS from the files in `dir` for `steps` steps; returns the final particles (from
/// `initial`, with LAMMPS's positions, velocities and spins), bonds, wall contacts, wall time.
#[allow(clippy::type_complexity)]
fn run_lammps(
    dir: &Path,
    initial: &Particles,
    classes: usize,
    steps: u64,
) -> Result<
    (
        Particles,
        Vec<(u32, u32)>,
        Vec<u32>,
        (f64, Option<f64>),
        i32,
    ),
    LammpsError,
> {
    let mut lmp = Lammps::open()?;
    let version = lmp.version();
    let script = std::fs::read_to_string(dir.join("in.lmp"))
        .map_err(|e| LammpsError::Data(format!("{}: {e}", dir.join("in.lmp").display())))?;
    let here = std::env::current_dir().map_err(|e| LammpsError::Data(e.to_string()))?;
    // LAMMPS reads data.lmp relative to its working directory.
    lmp.command(&format!("shell cd {}", dir.display()))?;
    let setup = lmp.commands(&script);
    lmp.command(&format!("shell cd {}", here.display()))?;
    setup?;
    let clock = Instant::now();
    let cpu = process_cpu_time();
    lmp.command(&format!("run {steps}"))?;
    let elapsed = clock.elapsed().as_secs_f64();
    let cpu = cpu_since(cpu);
    let n = initial.len();
    if lmp.natoms() != n {
        return Err(LammpsError::Data(format!(
            "LAMMPS has {} atoms at the end, capdem {n} (atoms lost through the boundary?)",
            lmp.natoms()
        )));
    }
    let mut p = initial.clone();
    let (x, v, w) = (
        lmp.positions()?,
        lmp.velocities()?,
        lmp.angular_velocities()?,
    );
    for i in 0..n {
        p.position[i] = Vec3::from(x[i]);
        p.velocity[i] = Vec3::from(v[i]);
        p.angular_velocity[i] = Vec3::from(w[i]);
        p.force[i] = Vec3::zeros();
        p.torque[i] = Vec3::zeros();
    }
    let pairs = lmp.local_pairs("pairs")?;
    let forces = lmp.compute_local("pairforce", 2)?;
    if pairs.len() != forces.len() {
        return Err(LammpsError::Data(format!(
            "compute property/local listed {} pairs, pair/local {}",
            pairs.len(),
            forces.len()
        )));
    }
    let mut bonds = Vec::new();
    for (&(i, j), f) in pairs.iter().zip(&forces) {
        let d = (p.position[j as usize] - p.position[i as usize]).norm();
        // The two computes walk the same neighbour list: the distances must agree.
        if (d - f[0]).abs() > 1e-9 * d {
            return Err(LammpsError::Data(format!(
                "compute rows out of step: pair ({i}, {j}) at {d:e} m, pair/local says {:e} m",
                f[0]
            )));
        }
        if f[1] != 0.0 {
            bonds.push((i.min(j), i.max(j)));
        }
    }
    bonds.sort_unstable();
    bonds.dedup();
    let mut held = vec![false; n];
    for k in 1..=classes {
        for (i, c) in lmp
            .fix_atom_column(&format!("wall{k}"), 0)?
            .iter()
            .enumerate()
        {
            held[i] |= *c != 0.0 && c.is_finite();
        }
    }
    let wall = (0..n as u32).filter(|&i| held[i as usize]).collect();
    Ok((p, bonds, wall, (elapsed, cpu), version))
}

/// The side-by-side table (Markdown).
pub fn render(c: &Comparison) -> String {
    let (a, b) = (&c.capdem.summary, &c.lammps.summary);
    let opt = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{v:.4}"));
    let mut s = format!(
        "{} at {} m/s: {} particles, dt = {:.4e} s, end time {:.2} µs ({}), LAMMPS {}, {} radius classes, capdem conventions {}\n\n",
        c.agglomerate,
        c.velocity_m_per_s,
        c.particles,
        c.time_step_s,
        c.end_time_s * 1e6,
        c.end_time_from,
        c.lammps_version,
        c.radius_classes,
        c.capdem_conventions_preset
    );
    s.push_str("| quantity | capdem | LAMMPS |\n| --- | --- | --- |\n");
    let cpu = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{v:.1}"));
    let rows: [(&str, String, String); 12] = [
        (
            "fragmented particles",
            a.fragmented_particles.to_string(),
            b.fragmented_particles.to_string(),
        ),
        (
            "fragments",
            a.fragments.to_string(),
            b.fragments.to_string(),
        ),
        (
            "singles + binaries",
            a.singles_and_binaries.to_string(),
            b.singles_and_binaries.to_string(),
        ),
        (
            "capture ratio",
            format!("{:.4}", a.capture_ratio),
            format!("{:.4}", b.capture_ratio),
        ),
        (
            "initial bonds broken",
            opt(a.initial_bonds_broken),
            opt(b.initial_bonds_broken),
        ),
        ("damage ratio", opt(a.damage_ratio), opt(b.damage_ratio)),
        (
            "adhesion [N/g]",
            format!("{:.4e}", a.adhesive_force_n_per_g),
            format!("{:.4e}", b.adhesive_force_n_per_g),
        ),
        (
            "bonds at the end",
            a.bond_counts.bonds.to_string(),
            b.bond_counts.bonds.to_string(),
        ),
        (
            "kinetic energy at the end [J]",
            format!("{:.4e}", a.kinetic_energy_j),
            format!("{:.4e}", b.kinetic_energy_j),
        ),
        (
            "steps",
            c.capdem.steps.to_string(),
            c.lammps.steps.to_string(),
        ),
        (
            "wall time, one thread [s]",
            format!("{:.1}", c.capdem.wall_time_s),
            format!("{:.1}", c.lammps.wall_time_s),
        ),
        (
            "CPU time [s]",
            cpu(c.capdem.cpu_time_s),
            cpu(c.lammps.cpu_time_s),
        ),
    ];
    for (name, x, y) in rows {
        let _ = writeln!(s, "| {name} | {x} | {y} |");
    }
    let _ = writeln!(
        s,
        "\nInitial bonds: {} ({} in tension at rest, not formed in LAMMPS's first step; {} of them beyond LAMMPS's JKR break separation).",
        c.initial_bonds, c.initial_bonds_in_tension, c.initial_bonds_beyond_lammps_break
    );
    s
}

/// One impact cross-check to run (`capdem crosscheck lammps impact`'s arguments).
#[derive(Debug, Clone)]
pub struct ImpactRequest {
    /// Dry agglomerate file (`capdem form`).
    pub agglomerate: std::path::PathBuf,
    /// Impact speed \[m/s\].
    pub velocity: f64,
    /// Output directory (both summaries, the LAMMPS input, the final states).
    pub output: std::path::PathBuf,
    /// Radius classes for LAMMPS's per-type damping calibration, \[1, 64\].
    pub radius_classes: usize,
    /// End time \[s\] (`None`: the time at which capdem's stopping rule ends its run).
    pub end_time: Option<f64>,
    /// capdem's conventions: the agglomerate's own, or a preset in place of its keys.
    pub conventions: ConventionsPreset,
}

/// Runs one impact in capdem and in LAMMPS from the same state, step and end time, and
/// writes both summaries side by side into `a.output`.
pub fn cross_check_impact(a: ImpactRequest) -> Result<(), Box<dyn std::error::Error>> {
    check(
        "--radius-classes",
        a.radius_classes as f64,
        "[1, 64]",
        |k| (1.0..=64.0).contains(&k),
    )?;
    let agg = AgglomerateFile::load(&a.agglomerate)?;
    agg.check_version()?;
    super::mapping::supported(agg.law).map_err(|e| InputError::Malformed {
        field: format!("{} law", a.agglomerate.display()),
        message: e.to_string(),
    })?;
    let dir = &a.output;
    std::fs::create_dir_all(dir.join("lammps"))?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    // The `capdem impact` run of the agglomerate's own scene (Impact::new's values), with
    // `--conventions` in place of the keys its preset sets.
    let mut scene = scene_of(&agg)?;
    scene.impact.velocity = Some(a.velocity);
    scene.impact.time_step = None;
    scene.impact.gap = 1e-6;
    scene.impact.viscous_integration = ViscousIntegration::Explicit;
    if a.conventions != ConventionsPreset::AsStated {
        scene.conventions = scene.conventions.with_preset(a.conventions);
    }
    let mut impact = Impact::from_scene(&agg, &scene, None)?;
    if let Some(t) = a.end_time {
        check("--end-time", t, "(0, inf) s", |x| x > 0.0)?;
    }
    let initial = impact.sim.particles.clone();
    let initial_bonds = impact.ck.initial_bonds.clone();
    let dt = impact.settings().time_step;
    // capdem: the impact run to its stopping rule (or to --end-time), one thread.
    let clock = Instant::now();
    let cpu = process_cpu_time();
    let capdem_summary = pool.install(|| -> Result<Summary, String> {
        match a.end_time {
            None => {
                let out = impact
                    .run(None, None, |_| {})
                    .map_err(|e| e.to_string())?
                    .ok_or("capdem's impact stopped without a verdict")?;
                Ok(out.analysis.summary)
            }
            Some(t) => {
                let steps = (t / dt).round() as u64;
                impact.sim.run(steps).map_err(|e| e.to_string())?;
                Ok(impact.analyse_now().0.summary)
            }
        }
    })?;
    let capdem_wall = clock.elapsed().as_secs_f64();
    let capdem_cpu = cpu_since(cpu);
    let steps = impact.sim.steps();
    let end_time = impact.sim.time();
    eprintln!(
        "capdem: {steps} steps, {:.2} µs, {capdem_wall:.1} s wall; {} fragmented",
        end_time * 1e6,
        capdem_summary.fragmented_particles
    );
    let (capdem_bonds, capdem_wall_contacts) = crate::impact::bonds_and_wall_contacts(&impact.sim);
    // LAMMPS: the same placed state, step and number of steps.
    let radii = &initial.radius;
    let classes = RadiusClasses::log_spaced(radii, a.radius_classes);
    let map = Mapping::new(agg.law, agg.materials.clone(), classes.clone())?;
    let rmin = radii.iter().cloned().fold(f64::INFINITY, f64::min);
    write_atomic(
        &dir.join("lammps/data.lmp"),
        data_file(&initial, &classes).as_bytes(),
    )?;
    write_atomic(
        &dir.join("lammps/in.lmp"),
        input_script(&map, dt, 0.2 * rmin).as_bytes(),
    )?;
    let (lp, lbonds, lwall, (lammps_wall, lammps_cpu), version) =
        run_lammps(&dir.join("lammps"), &initial, classes.count(), steps)?;
    eprintln!("LAMMPS: {steps} steps, {lammps_wall:.1} s wall");
    let settings = AnalysisSettings::thesis(agg.kind);
    let incident = impact.ck.incident_kinetic_energy;
    let lbonds = normalise_bonds("lammps bonds", &lbonds, lp.len())?;
    let lammps_summary = analyse(
        &AnalysisInput {
            particles: &lp,
            bonds: &lbonds,
            initial_bonds: &initial_bonds,
            wall_contacts: &lwall,
            incident_kinetic_energy: Some(incident),
        },
        &settings,
    )?
    .summary;
    // Initial bonds LAMMPS does not have at its first step.
    let table = PairTable::new(&agg.materials);
    let pm = table.particle_particle(0, 0);
    let (mut tension, mut beyond) = (0, 0);
    for &(i, j) in &initial_bonds {
        let (i, j) = (i as usize, j as usize);
        let d = overlap(&initial, i, j);
        if d < 0.0 {
            tension += 1;
            let r = crate::material::reduced_radius(initial.radius[i], Some(initial.radius[j]));
            if -d > lammps_break_separation(pm, r) {
                beyond += 1;
            }
        }
    }
    let comparison = Comparison {
        agglomerate: a.agglomerate.display().to_string(),
        velocity_m_per_s: a.velocity,
        time_step_s: dt,
        end_time_s: end_time,
        end_time_from: if a.end_time.is_some() {
            "--end-time"
        } else {
            "capdem's stopping rule"
        }
        .to_string(),
        particles: initial.len(),
        radius_classes: classes.count(),
        capdem_conventions_preset: a.conventions,
        capdem_conventions: impact.sim.config().conventions,
        lammps_version: version,
        initial_bonds: initial_bonds.len(),
        initial_bonds_in_tension: tension,
        initial_bonds_beyond_lammps_break: beyond,
        capdem: CodeRun {
            code: format!("capdem {}", env!("CARGO_PKG_VERSION")),
            summary: capdem_summary,
            wall_time_s: capdem_wall,
            cpu_time_s: capdem_cpu,
            steps,
        },
        lammps: CodeRun {
            code: format!("LAMMPS {version} (PyPI wheel, GRANULAR)"),
            summary: lammps_summary,
            wall_time_s: lammps_wall,
            cpu_time_s: lammps_cpu,
            steps,
        },
    };
    write_atomic(
        &dir.join("capdem_summary.json"),
        comparison.capdem.summary.to_json().as_bytes(),
    )?;
    write_atomic(
        &dir.join("lammps_summary.json"),
        comparison.lammps.summary.to_json().as_bytes(),
    )?;
    write_atomic(
        &dir.join("comparison.json"),
        serde_json::to_string_pretty(&comparison)?.as_bytes(),
    )?;
    let table = render(&comparison);
    write_atomic(&dir.join("comparison.md"), table.as_bytes())?;
    // Both final states as dumps, for `capdem analyse`.
    let meta = impact.meta();
    for (name, p, bonds, wall) in [
        (
            "capdem_final.dump.txt",
            &impact.sim.particles,
            &capdem_bonds,
            &capdem_wall_contacts,
        ),
        ("lammps_final.dump.txt", &lp, &lbonds, &lwall),
    ] {
        write_dump(
            &dir.join(name),
            &DumpView {
                timestep: steps,
                time: Some(end_time),
                particles: p,
                fragment: None,
                wall_contacts: wall,
                bonds,
                initial_bonds: &initial_bonds,
                meta: &meta,
            },
        )?;
    }
    print!("{table}");
    Ok(())
}
