//! `capdem impact FILE --velocity V --output DIR`: one wall-normal impact (thesis 3.4) run
//! until the stopping rule holds, with the 3.5 analysis along the way.
//!
//! DIR receives `summary.json` (analysis::Summary), `timeseries.csv`, `dump.<step>.txt`
//! (LAMMPS-style) and `.vtk` files, `final.svg`, and `checkpoint.ck` (atomic) from which
//! `--resume` continues bit-identically.

use crate::agglomerate::formation::AgglomerateFile;
use crate::engine::ViscousIntegration;
use crate::impact::run::{
    Impact, ImpactCheckpoint, Provenance, SERIES_FILE, checkpoint_path, file_digest, write_scene,
};
use crate::impact::stopping::Verdict;
use crate::io::atomic::write_atomic;
use crate::io::checkpoint;
use crate::scene::Scene;
use clap::Args as ClapArgs;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Agglomerate file from `capdem form` or `capdem wet` (ignored with --resume).
    pub agglomerate: Option<PathBuf>,
    /// Scene file whose materials, laws, conventions, step and stopping rules and output
    /// cadence strike the agglomerate's geometry (default: the scene the agglomerate was made
    /// with). The flags below override it; the resolved scene is written to DIR/scene.toml.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Impact speed [m/s] (or impact.velocity in the scene).
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: Option<f64>,
    /// Output directory.
    #[arg(long)]
    pub output: PathBuf,
    /// Time step [s]. Default: dry, 1/50 of the eq-61 Hertz contact time of the smallest
    /// particle on the wall at V (and of two smallest at 2V); wet, also at most half the
    /// engine's stability estimate (the viscous bridge term limits it).
    #[arg(long, allow_hyphen_values = true)]
    pub time_step: Option<f64>,
    /// Time integration of the viscous lubrication damping (wet): explicit,
    /// exponential_per_contact, implicit_global (sparse Cholesky) or
    /// implicit_global_iterative (conjugate gradients). The implicit ones lift the viscous
    /// limit on the default time step. Default: the scene's (explicit).
    #[arg(long, value_parser = parse_integration)]
    pub viscous_integration: Option<ViscousIntegration>,
    /// Relative residual of the conjugate gradients of implicit_global_iterative, (0, 1e-2]
    /// (paper/performance/cg_tolerance_study.md measures the error against it; default the
    /// scene's, 1e-10). With --resume the checkpoint's tolerance is used.
    #[arg(long)]
    pub cg_tolerance: Option<f64>,
    /// Initial gap between wall and agglomerate [m] (default the scene's, 1 µm).
    #[arg(long, allow_hyphen_values = true)]
    pub gap: Option<f64>,
    /// Cap on simulated time [s] (default 12 (gap + R)/V, R the equivalent radius).
    #[arg(long, allow_hyphen_values = true)]
    pub max_time: Option<f64>,
    /// Samples (every 0.5 µs) between dumps (default the scene's, 20).
    #[arg(long)]
    pub dump_every: Option<u64>,
    /// Samples between checkpoints (default the scene's, 100).
    #[arg(long)]
    pub checkpoint_every: Option<u64>,
    /// Continue from DIR/checkpoint.ck.
    #[arg(long)]
    pub resume: bool,
    /// Stop after this many samples in total, leaving a checkpoint (for tests and scripts).
    #[arg(long)]
    pub stop_after_samples: Option<u64>,
}

impl Args {
    /// Puts the flags given into `scene`, and lists them (they are recorded in summary.json).
    fn override_scene(&self, scene: &mut Scene) -> Vec<String> {
        let i = &mut scene.impact;
        let mut given = Vec::new();
        let mut note = |flag: &str, value: String| given.push(format!("{flag} {value}"));
        if let Some(v) = self.velocity {
            i.velocity = Some(v);
            note("--velocity", v.to_string());
        }
        if let Some(dt) = self.time_step {
            i.time_step = Some(dt);
            note("--time-step", dt.to_string());
        }
        if let Some(v) = self.viscous_integration {
            i.viscous_integration = v;
            note("--viscous-integration", v.name().to_string());
        }
        if let Some(t) = self.cg_tolerance {
            i.cg_tolerance = t;
            note("--cg-tolerance", t.to_string());
        }
        if let Some(g) = self.gap {
            i.gap = g;
            note("--gap", g.to_string());
        }
        if let Some(t) = self.max_time {
            i.max_time = Some(t);
            note("--max-time", t.to_string());
        }
        if let Some(k) = self.dump_every {
            i.dump_every = k;
            note("--dump-every", k.to_string());
        }
        if let Some(k) = self.checkpoint_every {
            i.checkpoint_every = k;
            note("--checkpoint-every", k.to_string());
        }
        given
    }
}

/// clap parser for `--viscous-integration`.
pub fn parse_integration(name: &str) -> Result<ViscousIntegration, String> {
    ViscousIntegration::from_name(name).map_err(|e| e.to_string())
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(&args.output)?;
    let ck_path = checkpoint_path(&args.output);
    let mut impact = if args.resume {
        let ck: ImpactCheckpoint = checkpoint::load(&ck_path)?;
        Impact::resume(ck)?
    } else {
        let path =
            args.agglomerate
                .as_ref()
                .ok_or_else(|| crate::error::InputError::Malformed {
                    field: "AGGLOMERATE".into(),
                    message: "an agglomerate file is needed (or --resume)".into(),
                })?;
        let agg = AgglomerateFile::load(path)?;
        agg.check_version()?;
        let mut scene = match &args.scene {
            Some(file) => crate::scene::read(file)?,
            None => crate::impact::run::scene_of(&agg)?,
        };
        let overrides = args.override_scene(&mut scene);
        let mut imp = Impact::from_scene(&agg, &scene, None)?;
        imp.ck.provenance = Provenance {
            agglomerate: path.display().to_string(),
            agglomerate_digest: file_digest(path)?,
            scene_file: args.scene.as_ref().map(|p| p.display().to_string()),
            overrides,
        };
        imp
    };
    write_scene(&args.output, &impact.ck.scene)?;
    let st = *impact.settings();
    eprintln!(
        "impact at {} m/s, dt {:.4e} s, sample every {} steps, stopping {:?}",
        st.velocity, st.time_step, st.sample_every, st.stopping
    );
    let total_steps = (st.stopping.max_time / st.time_step).ceil() as u64;
    let bar = ProgressBar::new(total_steps);
    bar.set_style(
        ProgressStyle::with_template("[{elapsed_precise}] {bar:30} {msg} {per_sec} ETA(cap) {eta}")
            .expect("valid template"),
    );
    bar.set_position(impact.sim.steps());
    bar.reset_eta();
    let clock = std::time::Instant::now();
    let start_time = impact.sim.time();
    let mut last_log = std::time::Instant::now();
    let outcome = impact.run(Some(&args.output), args.stop_after_samples, |sim| {
        bar.set_position(sim.steps());
        bar.set_message(format!("t = {:.2} µs", sim.time() * 1e6));
        if !std::io::IsTerminal::is_terminal(&std::io::stderr())
            && last_log.elapsed().as_secs_f64() >= 30.0
        {
            // Not a terminal (a log file): a line every 30 s of wall time.
            last_log = std::time::Instant::now();
            let wall = clock.elapsed().as_secs_f64();
            let simulated = (sim.time() - start_time) * 1e6;
            eprintln!(
                "t = {:.2} µs, {} steps, {:.0} steps/s, {:.2} s per simulated µs, cap {:.1} µs",
                sim.time() * 1e6,
                sim.steps(),
                sim.steps() as f64 / wall,
                wall / simulated.max(1e-12),
                st.stopping.max_time * 1e6
            );
        }
    });
    bar.finish_and_clear();
    let wall_s = clock.elapsed().as_secs_f64();
    let sim_us = (impact.sim.time() - start_time) * 1e6;
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            // Leave what we have: the last checkpoint stays, the series so far is written.
            impact.write_series(&args.output.join(SERIES_FILE))?;
            return Err(e);
        }
    };
    impact.write_series(&args.output.join(SERIES_FILE))?;
    impact.save_checkpoint(&ck_path)?;
    eprintln!(
        "{:.2} µs simulated in {wall_s:.1} s wall: {:.2} s per simulated µs ({} particles)",
        sim_us,
        wall_s / sim_us.max(1e-12),
        impact.sim.particles.len()
    );
    let Some(out) = outcome else {
        eprintln!(
            "stopped after {} samples as asked; resume with --resume",
            impact.ck.sample_count
        );
        return Ok(());
    };
    let s = &out.analysis.summary;
    let summary = impact.summary_json(s)?;
    write_atomic(&args.output.join("summary.json"), summary.as_bytes())?;
    let title = format!(
        "{} agglomerate at {} m/s, t = {:.1} µs: {} fragmented, {} fragments",
        s.model,
        st.velocity,
        impact.sim.time() * 1e6,
        s.fragmented_particles,
        s.fragments
    );
    impact.write_picture(&args.output.join("final.svg"), &out, title)?;
    println!("{}", s.to_json());
    match out.verdict {
        Verdict::Converged => eprintln!("converged at t = {:.2} µs", impact.sim.time() * 1e6),
        Verdict::TimeCap => eprintln!(
            "warning: time cap {:.2} µs reached before the observables settled",
            st.stopping.max_time * 1e6
        ),
        Verdict::Continue => {}
    }
    Ok(())
}
