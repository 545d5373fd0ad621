//! `capdem export liggghts`: the benchmark scene (seeded lattice cluster pressed on the
//! wall at 2 m/s, `crate::engine::scenes`) as a LIGGGHTS data file and input script.

use crate::engine::scenes::{LatticeCluster, onto_wall};
use crate::error::check;
use crate::export::liggghts::{LiggghtsScene, data_file, input_script};
use crate::io::atomic::write_atomic;
use crate::material::Materials;
use std::path::PathBuf;

/// Target code.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Target {
    /// A LIGGGHTS data file and input script.
    Liggghts,
}

/// Arguments of `capdem export`.
// The doc comments below are also the --help text, where "[m]" is a unit, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The code to write the scene for.
    pub target: Target,
    /// Scene file whose materials the exported scene uses (default Table 3:1).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Number of particles of the lattice cluster.
    #[arg(long, default_value_t = 4000)]
    pub particles: usize,
    /// Liquid content α_s (fraction of particle volume); 0 for the dry Hertz scene.
    #[arg(long, default_value_t = 0.0)]
    pub liquid: f64,
    /// Impact speed toward the wall [m/s].
    #[arg(long, default_value_t = 2.0)]
    pub speed: f64,
    /// Time step [s].
    #[arg(long, default_value_t = 1e-10)]
    pub dt: f64,
    /// Steps to run.
    #[arg(long, default_value_t = 1000)]
    pub steps: u64,
    /// Output folder (data.capdem and in.capdem are written there).
    #[arg(long, default_value = "liggghts_scene")]
    pub out: PathBuf,
}

/// Runs `capdem export` with the parsed arguments.
pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    // The same bound as `capdem form` (a count of 2^64 - 1 aborted on allocation).
    check("particles", args.particles as f64, "[1, 1e6]", |v| {
        (1.0..=1e6).contains(&v)
    })?;
    check("liquid", args.liquid, "[0, 1)", |v| (0.0..1.0).contains(&v))?;
    check("speed", args.speed, "[0, inf) m/s", |v| v >= 0.0)?;
    check("dt", args.dt, "(0, inf) s", |v| v > 0.0)?;
    let mut p = LatticeCluster::new(args.particles).build();
    onto_wall(&mut p, 0.0, args.speed);
    let materials = match &args.scene {
        Some(path) => crate::scene::read(path)?.materials(),
        None => Materials::table_3_1(),
    };
    let scene = LiggghtsScene {
        particles: &p,
        materials: &materials,
        liquid_content: args.liquid,
        time_step: args.dt,
        steps: args.steps,
    };
    match args.target {
        Target::Liggghts => {
            crate::io::atomic::create_dir_all(&args.out)?;
            write_atomic(&args.out.join("data.capdem"), data_file(&scene).as_bytes())?;
            write_atomic(
                &args.out.join("in.capdem"),
                input_script(&scene, "data.capdem").as_bytes(),
            )?;
            println!(
                "wrote {} and {}",
                args.out.join("data.capdem").display(),
                args.out.join("in.capdem").display()
            );
        }
    }
    Ok(())
}
