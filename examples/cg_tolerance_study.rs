//! Error against run time of the conjugate-gradient tolerance of the implicit viscous solve
//! (`implicit_global_iterative`) on a real wet impact: a committed agglomerate file thrown
//! at the wall at the impact default step, run for a fixed number of 0.5 µs samples at each
//! relative residual tolerance. Reference: the tightest tolerance (the default, 1e-10).
//! Error of a history: max over the samples of |x − x_ref| (kinetic energy relative to the
//! incident one; capture and damage ratios absolute).
//! Run: `cargo run --release --example cg_tolerance_study [agglomerate] [velocity] [samples]
//! [tolerances comma separated] [name]`; writes paper/performance/<name>.{csv,md}.

use capdem::engine::ViscousIntegration;
use capdem::engine::viscous::CG_TOLERANCE;
use capdem::impact::run::Impact;
use capdem::impact::stopping::Sample;
use capdem::io::atomic::write_atomic;
use std::path::Path;
use std::time::Instant;

struct Outcome {
    tolerance: f64,
    samples: Vec<Sample>,
    incident: f64,
    seconds: f64,
    cpu_seconds: f64,
    iterations_per_solve: f64,
}

fn run(agg: &capdem::agglomerate::formation::AgglomerateFile, v: f64, k: u64, tol: f64) -> Outcome {
    let mut impact = Impact::with_integration(
        agg,
        v,
        None,
        None,
        1e-6,
        ViscousIntegration::ImplicitGlobalIterative,
    )
    .unwrap();
    impact.set_cg_tolerance(tol).unwrap();
    let (start, cpu_start) = (Instant::now(), cpu_seconds());
    impact.run(None, Some(k), |_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let cpu_seconds = cpu_seconds() - cpu_start;
    let (iterations, solves) = impact.sim.cg_iterations();
    Outcome {
        tolerance: tol,
        samples: impact.ck.samples.clone(),
        incident: impact.ck.incident_kinetic_energy,
        seconds,
        cpu_seconds,
        iterations_per_solve: iterations as f64 / solves.max(1) as f64,
    }
}

/// CPU time of this process so far [s] (user + system, from /proc/self/stat): less
/// sensitive than wall time to other jobs sharing the cores.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name's closing parenthesis: utime, stime are 14 and 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<f64> = rest
        .split_whitespace()
        .map(|f| f.parse().unwrap_or(0.0))
        .collect();
    let ticks = fields.get(11).unwrap_or(&0.0) + fields.get(12).unwrap_or(&0.0);
    ticks / 100.0 // USER_HZ, 100 on Linux
}

fn max_error(a: &[Sample], b: &[Sample], f: impl Fn(&Sample) -> f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (f(x) - f(y)).abs())
        .fold(0.0, f64::max)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map_or("paper/agglomerates/wet4000_0.1.ck", |s| s.as_str());
    let v: f64 = args.get(2).map_or(2.0, |s| s.parse().unwrap());
    let k: u64 = args.get(3).map_or(200, |s| s.parse().unwrap());
    let tolerances: Vec<f64> = args.get(4).map_or(vec![1e-4, 1e-6, 1e-8], |s| {
        s.split(',').map(|t| t.parse().unwrap()).collect()
    });
    let name = args.get(5).map_or("cg_tolerance_study", |s| s.as_str());
    let agg = capdem::agglomerate::formation::AgglomerateFile::load(Path::new(file)).unwrap();
    let reference = run(&agg, v, k, CG_TOLERANCE);
    eprintln!(
        "reference {CG_TOLERANCE:e}: {:.1} s ({:.1} s CPU), {:.1} iterations/solve",
        reference.seconds, reference.cpu_seconds, reference.iterations_per_solve
    );
    let mut rows = vec![reference];
    for &tol in &tolerances {
        let o = run(&agg, v, k, tol);
        eprintln!(
            "{tol:e}: {:.1} s ({:.1} s CPU), {:.1} iterations/solve",
            o.seconds, o.cpu_seconds, o.iterations_per_solve
        );
        rows.push(o);
    }
    let r = &rows[0];
    let mut csv = String::from(
        "tolerance,wall_s,cpu_s,iterations_per_solve,kinetic_energy_error,capture_error,damage_error\n",
    );
    let mut md = format!(
        "CG tolerance study: `{file}` at {v} m/s, {k} samples of 0.5 µs ({:.0} µs), one \
         process (wall and CPU time: other jobs shared the 2 cores); reference tolerance {CG_TOLERANCE:e}. Errors: max over the samples of \
         |x − x_ref|, kinetic energy relative to the incident one.\n\n\
         Command: `RAYON_NUM_THREADS=1 cargo run --release --example cg_tolerance_study -- {}`\n\n\
         | tolerance | wall [s] | CPU [s] | CG iterations / step | KE history error | capture ratio error | damage ratio error |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
        k as f64 * 0.5,
        args[1..].join(" ")
    );
    for o in &rows {
        let ke = max_error(&o.samples, &r.samples, |s| s.kinetic_energy) / r.incident;
        let cap = max_error(&o.samples, &r.samples, |s| s.capture_ratio);
        let dmg = max_error(&o.samples, &r.samples, |s| s.damage_ratio);
        csv += &format!(
            "{:e},{:.2},{:.2},{:.2},{ke:.3e},{cap:.3e},{dmg:.3e}\n",
            o.tolerance, o.seconds, o.cpu_seconds, o.iterations_per_solve
        );
        md += &format!(
            "| {:e} | {:.1} | {:.1} | {:.1} | {ke:.2e} | {cap:.2e} | {dmg:.2e} |\n",
            o.tolerance, o.seconds, o.cpu_seconds, o.iterations_per_solve
        );
    }
    let dir = Path::new("paper/performance");
    write_atomic(&dir.join(format!("{name}.csv")), csv.as_bytes()).unwrap();
    write_atomic(&dir.join(format!("{name}.md")), md.as_bytes()).unwrap();
    print!("{md}");
}
