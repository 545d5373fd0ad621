//! Error against run time of each viscous integration and step on a wet cluster impact.
//! A seeded 300-particle lattice cluster (`capdem::engine::scenes`, 12 µm, 1 % liquid,
//! 0.1 Pa·s) thrown at the wall at 2 m/s, run for 20 µs; reference: explicit at 0.1 ns.
//! Observables at 20 µs: capture ratio (particles with a wall bond / all), share of the
//! initial particle–particle bonds broken, and the kinetic-energy history sampled every
//! 0.25 µs (error: max |E − E_ref| over the history / E_ref(0)).
//! Run: `cargo run --release --example lubrication_study [particles] [duration_s] [speed]
//! [name]`; writes paper/performance/<name>.{csv,md,svg} (name: lubrication_study).

use capdem::contact::LawKind;
use capdem::engine::scenes::{LatticeCluster, onto_wall};
use capdem::engine::{BondMechanism, ContactId, SimConfig, Simulation, ViscousIntegration, Wall};
use capdem::io::atomic::write_atomic;
use capdem::state::Vec3;
use plotters::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;
use std::time::Instant;

const SAMPLE: f64 = 0.25e-6;

struct Outcome {
    capture: f64,
    broken: f64,
    energy: Vec<f64>,
    seconds: f64,
    failed: Option<String>,
    /// Sparse factorisations of the implicit solve (symbolic, numeric).
    factorisations: (u64, u64),
}

fn run(n: usize, duration: f64, speed: f64, integration: ViscousIntegration, dt: f64) -> Outcome {
    let mut p = LatticeCluster::new(n).build();
    onto_wall(&mut p, 0.2e-6, speed);
    let mut config = SimConfig::new(LawKind::WetHertzBridge, dt);
    config.wall = Some(Wall::new(Vec3::zeros(), Vec3::z()).unwrap());
    let mut sim = Simulation::new(config, p).unwrap();
    sim.set_liquid_content(0.01).unwrap();
    sim.set_viscous_integration(integration);
    let initial: BTreeSet<ContactId> = sim
        .bonds()
        .iter()
        .filter(|b| matches!(b.contact, ContactId::Pair(..)))
        .map(|b| b.contact)
        .collect();
    let start = Instant::now();
    let mut energy = vec![sim.kinetic_energy()];
    let per_sample = (SAMPLE / dt).round().max(1.0) as u64;
    let samples = (duration / SAMPLE).round() as usize;
    let mut failed = None;
    for _ in 0..samples {
        if let Err(e) = sim.run(per_sample) {
            failed = Some(e.to_string());
            break;
        }
        energy.push(sim.kinetic_energy());
    }
    let seconds = start.elapsed().as_secs_f64();
    let bonds = sim.bonds();
    let captured: BTreeSet<u32> = bonds
        .iter()
        .filter_map(|b| match (b.contact, b.kind) {
            (ContactId::Wall(i), BondMechanism::LiquidBridge { .. } | BondMechanism::Jkr) => {
                Some(i)
            }
            _ => None,
        })
        .collect();
    let now: BTreeSet<ContactId> = bonds.iter().map(|b| b.contact).collect();
    let broken = initial.iter().filter(|c| !now.contains(c)).count();
    Outcome {
        capture: captured.len() as f64 / n as f64,
        broken: broken as f64 / initial.len().max(1) as f64,
        energy,
        seconds,
        failed,
        factorisations: sim.implicit_factorisations(),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|a| a.parse().unwrap()).unwrap_or(300);
    let duration: f64 = args.get(2).map(|a| a.parse().unwrap()).unwrap_or(20e-6);
    let speed: f64 = args.get(3).map(|a| a.parse().unwrap()).unwrap_or(2.0);
    let tag = args
        .get(4)
        .cloned()
        .unwrap_or_else(|| "lubrication_study".into());
    let limit = 1.344e-9; // explicit lubrication limit 2m*/c of an 11 µm pair (the kit's stiff case)
    let reference = run(n, duration, speed, ViscousIntegration::Explicit, 1e-10);
    eprintln!(
        "reference: {:.2} s, capture {:.4}, broken {:.4}",
        reference.seconds, reference.capture, reference.broken
    );
    let plan: Vec<(ViscousIntegration, Vec<f64>)> = vec![
        (
            ViscousIntegration::Explicit,
            vec![2e-10, 5e-10, 1e-9, 1.3e-9],
        ),
        (
            ViscousIntegration::ExponentialPerContact,
            vec![2e-10, 5e-10, 1e-9, 2e-9, 5e-9, 1.344e-8, 2e-8, 4e-8],
        ),
        (
            ViscousIntegration::ImplicitGlobal,
            vec![1e-9, 2e-9, 5e-9, 1.344e-8, 2e-8, 4e-8],
        ),
        (
            ViscousIntegration::ImplicitGlobalIterative,
            vec![1e-9, 2e-9, 5e-9, 1.344e-8, 2e-8, 4e-8],
        ),
    ];
    let e0 = reference.energy[0];
    let mut csv = String::from(
        "treatment,dt_s,dt_over_explicit_limit,run_time_s,capture_ratio,capture_error,bonds_broken,bonds_broken_error,energy_history_error,max_error,status\n",
    );
    let mut md = format!(
        "# Wet cluster impact: error against run time\n\n{n} particles, 1 % liquid, {speed} m/s, {:.0} µs; reference explicit dt = 0.1 ns \
         (capture {:.4}, bonds broken {:.4}, run {:.1} s). Errors: capture ratio and bonds broken as absolute differences of the \
         fractions, kinetic energy as max |E − E_ref| / E_ref(0) over the 0.25 µs history. Command: \
         `RAYON_NUM_THREADS=1 cargo run --release --example lubrication_study {n} {duration:e} {speed} {tag}`.\n\n\
         | treatment | dt [ns] | dt / explicit limit | run time [s] | capture | Δcapture | bonds broken | Δbroken | KE history error | max error | status |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
        duration * 1e6,
        reference.capture,
        reference.broken,
        reference.seconds
    );
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (integration, dts) in plan {
        let mut pts = Vec::new();
        for dt in dts {
            let o = run(n, duration, speed, integration, dt);
            let (ec, eb) = (
                (o.capture - reference.capture).abs(),
                (o.broken - reference.broken).abs(),
            );
            let ee = if o.failed.is_none() {
                o.energy
                    .iter()
                    .zip(&reference.energy)
                    .map(|(a, b)| (a - b).abs() / e0)
                    .fold(0.0, f64::max)
            } else {
                f64::NAN
            };
            let max = if o.failed.is_none() {
                ec.max(eb).max(ee)
            } else {
                f64::NAN
            };
            let status = match &o.failed {
                None => "ok".to_string(),
                Some(e) => format!("failed: {}", e.split(';').next().unwrap_or("")),
            };
            eprintln!(
                "{} dt {dt:e}: {:.2} s, errors {ec:.4} {eb:.4} {ee:.4} {status}; factorisations {:?}",
                integration.name(),
                o.seconds,
                o.factorisations
            );
            csv += &format!(
                "{},{dt:e},{:.3},{:.3},{:.5},{ec:.5},{:.5},{eb:.5},{ee:.5},{max:.5},{}\n",
                integration.name(),
                dt / limit,
                o.seconds,
                o.capture,
                o.broken,
                status.replace(',', ";")
            );
            md += &format!(
                "| {} | {:.2} | {:.2} | {:.2} | {:.4} | {ec:.4} | {:.4} | {eb:.4} | {ee:.4} | {max:.4} | {} |\n",
                integration.name(),
                dt * 1e9,
                dt / limit,
                o.seconds,
                o.capture,
                o.broken,
                status
            );
            if max.is_finite() {
                pts.push((o.seconds, max.max(1e-5)));
            }
        }
        series.push((integration.name().to_string(), pts));
    }
    let dir = Path::new("paper/performance");
    std::fs::create_dir_all(dir).unwrap();
    write_atomic(&dir.join(format!("{tag}.csv")), csv.as_bytes()).unwrap();
    write_atomic(&dir.join(format!("{tag}.md")), md.as_bytes()).unwrap();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 440)).into_drawing_area();
        root.fill(&WHITE).unwrap();
        let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.1.clone()).collect();
        let (x0, x1) = all
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        let (y0, y1) = all
            .iter()
            .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.1), a.1.max(p.1)));
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("Wet impact ({n} particles, {speed} m/s): max error vs run time"),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (0.8 * x0..1.25 * x1).log_scale(),
                (0.5 * y0..2.0 * y1).log_scale(),
            )
            .unwrap();
        chart
            .configure_mesh()
            .x_desc("run time [s]")
            .y_desc("max error vs explicit 0.1 ns")
            .draw()
            .unwrap();
        for (k, (name, pts)) in series.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .unwrap()
                .label(name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 15, y)], color.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .unwrap();
        }
        chart
            .draw_series(LineSeries::new(
                vec![(0.8 * x0, 0.01), (1.25 * x1, 0.01)],
                BLACK.mix(0.4),
            ))
            .unwrap()
            .label("1 % target");
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .unwrap();
        root.present().unwrap();
    }
    write_atomic(&dir.join(format!("{tag}.svg")), svg.as_bytes()).unwrap();
}
