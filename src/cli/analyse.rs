//! `capdem analyse DUMP`: the post-impact summary (thesis 3.5) of a saved state.

use crate::analysis::{
    AnalysisSettings, BondKind, THESIS_MIN_POINTS, THESIS_NEIGHBOUR_RADIUS, analyse, kinetic_energy,
};
use crate::error::{InputError, check};
use crate::impact::run::{SavedState, saved_kind};
use crate::impact::{pair_bonds_of_state, wall_contacts_of_state};
use crate::io::atomic::write_atomic;
use crate::io::dump::{DumpFrame, DumpMeta, DumpView, read_dump, read_dump_frames, write_dump};
use crate::io::picture::{PictureOptions, write_svg};
use crate::io::vtk::write_vtk;
use crate::state::Vec3;
use clap::Args as ClapArgs;
use std::path::PathBuf;

/// Arguments of `capdem analyse`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// A capdem (or LAMMPS/LIGGGHTS `dump custom`) text dump, whose last frame is analysed, or
    /// a capdem checkpoint: an agglomerate file (`capdem form`/`wet`) or an impact checkpoint.
    pub dump: PathBuf,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// dry or wet laws for the adhesive force and bond energies (default: the dump's `model`).
    #[arg(long)]
    pub model: Option<String>,
    /// DBSCAN neighbour radius [m].
    #[arg(long, default_value_t = THESIS_NEIGHBOUR_RADIUS, allow_hyphen_values = true)]
    pub neighbour_radius: f64,
    /// DBSCAN minimum points, the point itself included.
    #[arg(long, default_value_t = THESIS_MIN_POINTS)]
    pub min_points: usize,
    /// Frame of a multi-frame dump to analyse, 0-based (default: the last).
    #[arg(long)]
    pub frame: Option<usize>,
    /// Dump of the impact start: its bonds become the initial bonds and its Σ½mv² the incident
    /// kinetic energy (for dumps without ITEM: INITIAL BONDS, e.g. from LIGGGHTS).
    #[arg(long)]
    pub initial: Option<PathBuf>,
    /// Also write the summary JSON to this file.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Also write the state with fragment ids as VTK legacy PolyData (ParaView).
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Also write an SVG picture, along and across the wall normal, coloured by fragment.
    #[arg(long)]
    pub picture: Option<PathBuf>,
    /// Also write the dump back with its `fragment` column filled in.
    #[arg(long)]
    pub labelled_dump: Option<PathBuf>,
}

/// The frames of a dump, or the one state of a capdem checkpoint as a frame.
fn read_frames(path: &std::path::Path) -> Result<Vec<DumpFrame>, Box<dyn std::error::Error>> {
    let mut head = [0u8; 8];
    let is_checkpoint = std::fs::File::open(path)
        .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut head))
        .is_ok()
        && &head == b"CAPDEMCK";
    if !is_checkpoint {
        return Ok(read_dump_frames(path)?);
    }
    let (state, law, kind, initial, incident, wall) = match saved_kind(path)? {
        SavedState::Agglomerate(a) => {
            // An agglomerate at rest: its bonds are the initial bonds, no wall, no incident energy.
            let bonds = pair_bonds_of_state(&a.state, a.law);
            (a.state, a.law, a.kind, bonds, None, None)
        }
        SavedState::Impact(c) => (
            c.state,
            c.config.law,
            c.kind,
            c.initial_bonds,
            Some(c.incident_kinetic_energy),
            Some(Vec3::z()),
        ),
    };
    let frame = DumpFrame {
        timestep: state.steps,
        time: Some(state.time),
        ids: (1..=state.particles.len() as u64).collect(),
        fragment: None,
        wall_contacts: Some(wall_contacts_of_state(&state, law)),
        bonds: Some(pair_bonds_of_state(&state, law)),
        initial_bonds: Some(initial),
        meta: DumpMeta {
            model: Some(kind),
            incident_kinetic_energy: incident,
            wall_normal: wall,
            wall_point: wall.map(|_| Vec3::zeros()),
        },
        particles: state.particles,
    };
    Ok(vec![frame])
}

/// Runs `capdem analyse` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    check("--neighbour-radius", args.neighbour_radius, "> 0 m", |x| {
        x > 0.0
    })?;
    check("--min-points", args.min_points as f64, ">= 1", |x| x >= 1.0)?;
    let mut frames = read_frames(&args.dump)?;
    let count = frames.len();
    let index = args.frame.unwrap_or(count - 1);
    if index >= count {
        return Err(InputError::out_of_range(
            "--frame",
            index as f64,
            format!("0..={}", count - 1),
        )
        .into());
    }
    let mut frame = frames.swap_remove(index);
    if let Some(path) = &args.initial {
        let start = read_dump(path)?;
        if start.ids != frame.ids {
            return Err(InputError::Malformed {
                field: "--initial".into(),
                message: format!(
                    "{} holds other particles ({} atoms) than {} ({} atoms)",
                    path.display(),
                    start.ids.len(),
                    args.dump.display(),
                    frame.ids.len()
                ),
            }
            .into());
        }
        frame.initial_bonds = Some(start.bonds.ok_or_else(|| InputError::Malformed {
            field: "--initial".into(),
            message: format!("{} has no ITEM: BONDS", path.display()),
        })?);
        frame.meta.incident_kinetic_energy = Some(
            start
                .meta
                .incident_kinetic_energy
                .unwrap_or_else(|| kinetic_energy(&start.particles)),
        );
    }
    let kind: BondKind = match (&args.model, frame.meta.model) {
        (Some(m), _) => m.parse()?,
        (None, Some(k)) => k,
        (None, None) => {
            return Err(InputError::Malformed {
                field: "--model".into(),
                message: format!(
                    "{} has no 'model' in ITEM: CAPDEM; pass --model dry or --model wet",
                    args.dump.display()
                ),
            }
            .into());
        }
    };
    for (what, missing) in [
        ("ITEM: BONDS (damage ratio)", frame.bonds.is_none()),
        (
            "ITEM: INITIAL BONDS (eqs 63, 64, Δ)",
            frame.initial_bonds.is_none(),
        ),
        (
            "a 'wall' column (capture ratio, adhesive force)",
            frame.wall_contacts.is_none(),
        ),
        (
            "incident_kinetic_energy (Δ)",
            frame.meta.incident_kinetic_energy.is_none(),
        ),
    ] {
        if missing {
            eprintln!("warning: the dump has no {what}; taken as empty or unset");
        }
    }
    let settings = AnalysisSettings {
        neighbour_radius: args.neighbour_radius,
        min_points: args.min_points,
        ..AnalysisSettings::thesis(kind)
    };
    let result = analyse(&frame.as_input(), &settings)?;
    let s = &result.summary;
    let json = s.to_json();
    if args.json {
        println!("{json}");
    } else {
        let opt = |x: Option<f64>, scale: f64| {
            x.map_or("n/a".to_string(), |v| format!("{:.4}", v * scale))
        };
        println!(
            "state                  {} (timestep {}, {} particles, {} model)",
            args.dump.display(),
            frame.timestep,
            s.particles,
            s.model
        );
        println!(
            "damage ratio           {} %  (eq 63; N0 = {}, N = {})",
            opt(s.damage_ratio, 100.0),
            s.bond_counts.initial_bonds,
            s.bond_counts.bonds
        );
        println!(
            "initial bonds broken   {} %  (eq 64; {} of {} intact)",
            opt(s.initial_bonds_broken, 100.0),
            s.bond_counts.initial_bonds_intact,
            s.bond_counts.initial_bonds
        );
        println!(
            "capture ratio          {:.4} %  (eq 65; {} on the wall)",
            100.0 * s.capture_ratio,
            s.captured_particles
        );
        println!(
            "adhesive force         {:.4} N/g  (eqs 66/59; {:.4e} N over {:.4e} g)",
            s.adhesive_force_n_per_g,
            s.adhesive_force_n,
            s.mass_kg * 1000.0
        );
        println!(
            "fragmented particles   {} ({:.2} %)  residual agglomerate {}",
            s.fragmented_particles, s.fragmented_percent, s.residual_particles
        );
        println!(
            "fragments              {} ({} particles); singles + binaries {} (singles {})",
            s.fragments, s.particles_in_fragments, s.singles_and_binaries, s.singles
        );
        println!("delta                  {}  (eq 67)", opt(s.delta, 1.0));
        println!(
            "regime                 {}",
            serde_json::to_value(s.regime)?.as_str().unwrap_or("?")
        );
    }
    if let Some(path) = &args.output {
        write_atomic(path, json.as_bytes())?;
    }
    let wall = frame.wall_contacts.as_deref().unwrap_or(&[]);
    if let Some(path) = &args.vtk {
        write_vtk(
            path,
            &frame.particles,
            Some(&result.clustering.label),
            wall,
            "capdem analyse",
        )?;
    }
    if let Some(path) = &args.picture {
        let opts = PictureOptions {
            wall_normal: frame.meta.wall_normal.unwrap_or_else(Vec3::z),
            wall_point: frame.meta.wall_point,
            title: format!(
                "{} agglomerate, timestep {}: {} fragmented, {} fragments",
                s.model, frame.timestep, s.fragmented_particles, s.fragments
            ),
            ..PictureOptions::default()
        };
        write_svg(path, &frame.particles, &result.clustering.label, &opts)?;
    }
    if let Some(path) = &args.labelled_dump {
        let view = DumpView {
            fragment: Some(&result.clustering.label),
            ..frame.view()
        };
        write_dump(path, &view)?;
    }
    Ok(())
}
