//! Accuracy maps of the closed forms against the exact bridge, the thesis's own conditions,
//! and the work-precision report: `capdem bridge maps --output paper/young_laplace`.
//!
//! Everything here is generated, never asserted: the tests live in verification/.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;
use rayon::prelude::*;

use crate::capillary::closed_form as cf;
use crate::capillary::table::{CapillaryTable, TableGrid};
use crate::capillary::young_laplace::{
    BridgeError, BridgeSpec, SolverOptions, Stepper, rupture, solve,
};
use crate::io::atomic::write_atomic;

type Res<T> = Result<T, Box<dyn std::error::Error>>;
/// (V*, S/S_c, θ [°], κ, exact force, table error, Rabinovich error)
type TableCheck = (f64, f64, f64, f64, f64, f64, f64);
/// A force method of the work-precision report: (label, bench id, evaluation).
type Method<'a> = (
    String,
    String,
    Box<dyn Fn(&BridgeSpec) -> Result<f64, BridgeError> + Sync + 'a>,
);

const GAMMA: f64 = 0.073;
/// Radius of the smaller sphere in the maps [m] (results are scale-free).
const R_SMALL: f64 = 20e-6;

/// A map geometry: sphere–sphere with size ratio R_large/R_small, or sphere–plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Geometry {
    /// Two spheres, with this size ratio R_large/R_small.
    Spheres(f64),
    /// A sphere and a flat plate.
    Plate,
}

impl Geometry {
    fn name(self) -> String {
        match self {
            Geometry::Spheres(k) => format!("sphere-sphere ratio {k}"),
            Geometry::Plate => "sphere-plate".into(),
        }
    }
    fn slug(self) -> String {
        match self {
            Geometry::Spheres(k) => format!("ratio{k}"),
            Geometry::Plate => "plate".into(),
        }
    }
    fn r2(self) -> Option<f64> {
        match self {
            Geometry::Spheres(k) => Some(k * R_SMALL),
            Geometry::Plate => None,
        }
    }
    /// Radius of the closed force law: eq 43 uses the capillary radius, eq 33 the sphere's.
    fn force_radius(self) -> f64 {
        match self {
            Geometry::Spheres(_) => cf::capillary_radius(R_SMALL, self.r2()),
            Geometry::Plate => R_SMALL,
        }
    }
    /// Radius of the rupture fits: the capillary radius (2 R_i for the plate).
    fn rupture_radius(self) -> f64 {
        cf::capillary_radius(R_SMALL, self.r2())
    }
}

/// Rabinovich eq 33 with the filling angle from eq 34's geometry, α² = 2d/R (the reading
/// under which eqs 34 and 35 describe the same bridge), instead of eq 35 as printed.
pub fn rabinovich_sphere_plate_consistent(
    radius: f64,
    volume: f64,
    separation: f64,
    theta: f64,
    gamma: f64,
) -> f64 {
    let h = separation.max(0.0);
    let d = cf::immersion_height_sphere_plate(radius, volume, h);
    let alpha = (2.0 * d / radius).sqrt();
    4.0 * PI * radius * gamma * theta.cos() / (1.0 + h / d)
        + 2.0 * PI * radius * gamma * alpha.sin() * (theta + alpha).sin()
}

/// Rabinovich's ranged force for the pair (eq 43 with R = capillary radius, or eq 33).
fn rabinovich(r1: f64, r2: Option<f64>, v: f64, s: f64, theta: f64) -> f64 {
    match r2 {
        Some(_) => cf::rabinovich_sphere_sphere(cf::capillary_radius(r1, r2), v, s, theta, GAMMA),
        None => cf::rabinovich_sphere_plate(r1, v, s, theta, GAMMA),
    }
}

/// Willett's rupture distance as the thesis applies it: eq 53 for equal spheres, eq 52 with
/// R_small/R_large for unequal ones and 0 for the wall.
fn willett(r1: f64, r2: Option<f64>, v: f64, theta: f64) -> f64 {
    cf::willett_rupture(r1, r2, v, theta)
}

fn rel(a: f64, reference: f64) -> f64 {
    (a - reference) / reference
}

fn opts() -> SolverOptions {
    SolverOptions::default()
}

struct ForceRow {
    geometry: Geometry,
    theta_deg: f64,
    v_star: f64,
    s_frac: f64,
    s_over_r: f64,
    exact: f64,
    rab: f64,
    rab_consistent: Option<f64>,
    gorge_vs_line: f64,
}

struct RuptureRow {
    geometry: Geometry,
    theta_deg: f64,
    v_star: f64,
    exact: f64,
    willett: f64,
    lian: f64,
}

const THETAS: [f64; 4] = [0.0, 5.0, 20.0, 40.0];
const S_FRACS: [f64; 13] = [
    0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.99,
];

fn geometries() -> [Geometry; 4] {
    [
        Geometry::Spheres(1.0),
        Geometry::Spheres(2.0),
        Geometry::Spheres(4.0),
        Geometry::Plate,
    ]
}

fn v_stars() -> Vec<f64> {
    (0..9).map(|i| 10f64.powf(-5.0 + 0.5 * i as f64)).collect()
}

fn compute_maps() -> (Vec<ForceRow>, Vec<RuptureRow>, Vec<String>) {
    let cases: Vec<(Geometry, f64, f64)> = geometries()
        .into_iter()
        .flat_map(|g| {
            THETAS
                .into_iter()
                .flat_map(move |t| v_stars().into_iter().map(move |v| (g, t, v)))
        })
        .collect();
    let out: Vec<(Vec<ForceRow>, Option<RuptureRow>, Vec<String>)> = cases
        .par_iter()
        .map(|&(g, theta_deg, v_star)| {
            let theta = theta_deg.to_radians();
            let v = v_star * g.force_radius().powi(3);
            let spec = BridgeSpec::new(R_SMALL, g.r2(), v, 0.0, theta, GAMMA);
            let mut failures = Vec::new();
            let rup = match rupture(&spec, opts()) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!(
                        "{}, θ={theta_deg}°, V*={v_star:.3e}: rupture: {e}",
                        g.name()
                    ));
                    return (Vec::new(), None, failures);
                }
            };
            let rr = g.rupture_radius();
            let rupture_row = RuptureRow {
                geometry: g,
                theta_deg,
                v_star,
                exact: rup.distance / rr,
                willett: willett(R_SMALL, g.r2(), v, theta) / rr,
                lian: cf::lian_rupture(rr, v, theta) / rr,
            };
            let mut rows = Vec::new();
            for &frac in &S_FRACS {
                let s = frac * rup.distance;
                match solve(
                    &BridgeSpec {
                        separation: s,
                        ..spec
                    },
                    opts(),
                ) {
                    Ok(b) => rows.push(ForceRow {
                        geometry: g,
                        theta_deg,
                        v_star,
                        s_frac: frac,
                        s_over_r: s / g.force_radius(),
                        exact: b.force,
                        rab: rabinovich(R_SMALL, g.r2(), v, s, theta),
                        rab_consistent: (g == Geometry::Plate).then(|| {
                            rabinovich_sphere_plate_consistent(R_SMALL, v, s, theta, GAMMA)
                        }),
                        gorge_vs_line: rel(b.force_contact_line, b.force),
                    }),
                    Err(e) => failures.push(format!(
                        "{}, θ={theta_deg}°, V*={v_star:.3e}, S/Sc={frac}: {e}",
                        g.name()
                    )),
                }
            }
            (rows, Some(rupture_row), failures)
        })
        .collect();
    let mut forces = Vec::new();
    let mut ruptures = Vec::new();
    let mut failures = Vec::new();
    for (f, r, e) in out {
        forces.extend(f);
        ruptures.extend(r);
        failures.extend(e);
    }
    (forces, ruptures, failures)
}

fn force_csv(rows: &[ForceRow]) -> String {
    let mut s = String::from(
        "geometry,theta_deg,v_star,s_over_rupture,s_over_R,force_exact_N,force_rabinovich_N,rel_err_rabinovich,force_rabinovich_eq34_consistent_N,rel_err_eq34_consistent,gorge_minus_contact_line_rel\n",
    );
    for r in rows {
        let (c, ce) = match r.rab_consistent {
            Some(c) => (format!("{c:.9e}"), format!("{:.6e}", rel(c, r.exact))),
            None => (String::new(), String::new()),
        };
        let _ = writeln!(
            s,
            "{},{},{:.6e},{},{:.6e},{:.9e},{:.9e},{:.6e},{c},{ce},{:.2e}",
            r.geometry.slug(),
            r.theta_deg,
            r.v_star,
            r.s_frac,
            r.s_over_r,
            r.exact,
            r.rab,
            rel(r.rab, r.exact),
            r.gorge_vs_line
        );
    }
    s
}

fn rupture_csv(rows: &[RuptureRow]) -> String {
    let mut s = String::from(
        "geometry,theta_deg,v_star,rupture_exact_over_R,willett_over_R,rel_err_willett,lian_over_R,rel_err_lian\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:.6e},{:.9e},{:.9e},{:.6e},{:.9e},{:.6e}",
            r.geometry.slug(),
            r.theta_deg,
            r.v_star,
            r.exact,
            r.willett,
            rel(r.willett, r.exact),
            r.lian,
            rel(r.lian, r.exact)
        );
    }
    s
}

/// Markdown: worst |error| of Rabinovich per geometry, θ and V*, over S in [0, 0.99 S_c],
/// and the separation range where it stays within 10 %.
fn force_md(rows: &[ForceRow]) -> String {
    let mut s = String::from(
        "# Rabinovich (eq 43 sphere–sphere, eq 33 sphere–plate) against the exact Young–Laplace force\n\n\
         Relative error (closed − exact)/exact. V* = V/R³ with R the capillary radius (eq 45) for two spheres and\n\
         the sphere radius for the plate. `at contact` is S = 0⁺ (the ranged law; the thesis uses eq 60/59 there).\n\
         `max |err|` is over S/S_c ∈ [0, 0.99] with S_c the exact rupture distance; `≤10 % up to` is the largest\n\
         S/S_c below which every sampled error stays within 10 %.\n\n",
    );
    for g in geometries() {
        let _ = writeln!(s, "## {}\n", g.name());
        let plate = g == Geometry::Plate;
        if plate {
            s += "| θ [°] | V* | at contact | max abs err | ≤10 % up to S/S_c | eq-34-consistent α: at contact | max abs err | ≤10 % up to |\n|---|---|---|---|---|---|---|---|\n";
        } else {
            s += "| θ [°] | V* | at contact | max abs err | ≤10 % up to S/S_c |\n|---|---|---|---|---|\n";
        }
        for t in THETAS {
            for v in v_stars() {
                let sel: Vec<&ForceRow> = rows
                    .iter()
                    .filter(|r| r.geometry == g && r.theta_deg == t && r.v_star == v)
                    .collect();
                if sel.is_empty() {
                    continue;
                }
                let stats = |f: &dyn Fn(&ForceRow) -> f64| {
                    let contact = sel
                        .iter()
                        .find(|r| r.s_frac == 0.0)
                        .map(|r| f(r))
                        .unwrap_or(f64::NAN);
                    let max = sel.iter().map(|r| f(r).abs()).fold(0.0, f64::max);
                    let mut ok_to = 0.0;
                    for r in &sel {
                        if f(r).abs() <= 0.1 {
                            ok_to = r.s_frac;
                        } else {
                            break;
                        }
                    }
                    (contact, max, ok_to)
                };
                let (c, m, ok) = stats(&|r: &ForceRow| rel(r.rab, r.exact));
                let _ = write!(
                    s,
                    "| {t} | {v:.2e} | {:+.1} % | {:.1} % | {ok} |",
                    100.0 * c,
                    100.0 * m
                );
                if plate {
                    let (c2, m2, ok2) =
                        stats(&|r: &ForceRow| rel(r.rab_consistent.unwrap(), r.exact));
                    let _ = write!(s, " {:+.1} % | {:.1} % | {ok2} |", 100.0 * c2, 100.0 * m2);
                }
                s += "\n";
            }
        }
        s += "\n";
    }
    s
}

fn rupture_md(rows: &[RuptureRow]) -> String {
    let mut s = String::from(
        "# Rupture distance: Willett (eq 53 equal, eq 52 unequal/plate) and Lian (eq 51) against the exact fold\n\n\
         S_c/R with R the capillary radius (eq 45; 2 R_i for the plate), V* = V/R³ with the radius of the force law\n\
         (capillary radius for spheres, sphere radius for the plate). Error = (fit − exact)/exact.\n\n\
         | geometry | θ [°] | V* | exact S_c/R | Willett | err | Lian | err |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2e} | {:.5} | {:.5} | {:+.1} % | {:.5} | {:+.1} % |",
            r.geometry.slug(),
            r.theta_deg,
            r.v_star,
            r.exact,
            r.willett,
            100.0 * rel(r.willett, r.exact),
            r.lian,
            100.0 * rel(r.lian, r.exact)
        );
    }
    s
}

struct Series {
    label: String,
    points: Vec<(f64, f64)>,
}

struct Panel {
    title: String,
    series: Vec<Series>,
}

/// A grid of line panels as SVG.
fn line_panels(
    path: &Path,
    caption: &str,
    x_label: &str,
    y_label: &str,
    panels: &[Panel],
    cols: usize,
) -> Res<()> {
    let rows = panels.len().div_ceil(cols);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (480 * cols as u32, 360 * rows as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(40);
        top.titled(caption, ("sans-serif", 20))?;
        let areas = body.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            let pts = panel
                .series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            let (mut x0, mut x1, mut y0, mut y1) = (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            );
            for p in pts {
                x0 = x0.min(p.0);
                x1 = x1.max(p.0);
                y0 = y0.min(p.1);
                y1 = y1.max(p.1);
            }
            if !x0.is_finite() {
                continue;
            }
            let pad = 0.05 * (y1 - y0).max(1e-3);
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d(x0..x1 + 1e-12, (y0 - pad)..(y1 + pad))?;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .label_style(("sans-serif", 11))
                .draw()?;
            for (i, s) in panel.series.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                    .label(s.label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 15, y)], color.stroke_width(2))
                    });
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 10))
                .draw()?;
        }
        root.present()?;
    }
    write_atomic(path, svg.as_bytes())?;
    Ok(())
}

fn force_figures(out: &Path, rows: &[ForceRow]) -> Res<()> {
    for g in geometries() {
        let mut panels = Vec::new();
        for t in THETAS {
            let mut series = Vec::new();
            for v in v_stars().into_iter().step_by(2) {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.geometry == g && r.theta_deg == t && r.v_star == v)
                    .map(|r| (r.s_frac, 100.0 * rel(r.rab, r.exact)))
                    .collect();
                if !pts.is_empty() {
                    series.push(Series {
                        label: format!("V*={v:.0e}"),
                        points: pts,
                    });
                }
            }
            if g == Geometry::Plate {
                let v = 1e-3;
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.geometry == g && r.theta_deg == t && (r.v_star - v).abs() < 1e-12)
                    .map(|r| (r.s_frac, 100.0 * rel(r.rab_consistent.unwrap(), r.exact)))
                    .collect();
                series.push(Series {
                    label: "V*=1e-3, eq-34 α".into(),
                    points: pts,
                });
            }
            panels.push(Panel {
                title: format!("θ = {t}°"),
                series,
            });
        }
        line_panels(
            &out.join(format!("force_error_{}.svg", g.slug())),
            &format!("Rabinovich vs exact force, {}", g.name()),
            "S / S_c (exact rupture)",
            "error [%]",
            &panels,
            2,
        )?;
    }
    Ok(())
}

fn rupture_figure(out: &Path, rows: &[RuptureRow]) -> Res<()> {
    let mut panels = Vec::new();
    for g in geometries() {
        let mut series = Vec::new();
        for t in THETAS {
            let sel: Vec<&RuptureRow> = rows
                .iter()
                .filter(|r| r.geometry == g && r.theta_deg == t)
                .collect();
            series.push(Series {
                label: format!("Willett θ={t}°"),
                points: sel
                    .iter()
                    .map(|r| (r.v_star.log10(), 100.0 * rel(r.willett, r.exact)))
                    .collect(),
            });
            series.push(Series {
                label: format!("Lian θ={t}°"),
                points: sel
                    .iter()
                    .map(|r| (r.v_star.log10(), 100.0 * rel(r.lian, r.exact)))
                    .collect(),
            });
        }
        panels.push(Panel {
            title: g.name(),
            series,
        });
    }
    line_panels(
        &out.join("rupture_error.svg"),
        "Rupture-distance fits vs exact fold",
        "log10 V*",
        "error [%]",
        &panels,
        2,
    )
}

struct ThesisRow {
    r1_um: f64,
    r2_um: Option<f64>,
    alpha_s: f64,
    v_star: f64,
    rupture_exact: f64,
    willett: f64,
    willett_eq53: f64,
    lian: f64,
    /// (S/S_c, exact, Rabinovich, eq-34-consistent or contact law)
    forces: Vec<(f64, f64, f64, Option<f64>)>,
    contact_law_err: f64,
}

/// The thesis's conditions: radii 11–44 µm, liquid 0.01–1 %, θ = 5°, V = 0.16 α_s (4/3)π r³
/// from each particle (the wall bridge gets the particle's share alone).
fn thesis_conditions() -> (Vec<ThesisRow>, Vec<String>) {
    let radii = [11.0, 22.0, 33.0, 44.0];
    let mut cases = Vec::new();
    for (i, &a) in radii.iter().enumerate() {
        for &b in &radii[i..] {
            cases.push((a, Some(b)));
        }
        cases.push((a, None));
    }
    let theta = 5f64.to_radians();
    let fracs = [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99];
    let jobs: Vec<((f64, Option<f64>), f64)> = cases
        .iter()
        .flat_map(|&c| [1e-4, 1e-3, 1e-2].into_iter().map(move |a| (c, a)))
        .collect();
    let out: Vec<Result<ThesisRow, String>> = jobs
        .par_iter()
        .map(|&((a, b), alpha_s)| {
            let (r1, r2) = (a * 1e-6, b.map(|b| b * 1e-6));
            let share = |r: f64| 0.16 * alpha_s * 4.0 / 3.0 * PI * r.powi(3);
            let v = share(r1) + r2.map_or(0.0, share);
            let spec = BridgeSpec::new(r1, r2, v, 0.0, theta, GAMMA);
            let tag = format!("r1={a} µm, r2={b:?} µm, α_s={alpha_s}");
            let rup = rupture(&spec, opts()).map_err(|e| format!("{tag}: rupture: {e}"))?;
            let rc = cf::capillary_radius(r1, r2);
            let rf = if r2.is_some() { rc } else { r1 };
            let mut forces = Vec::new();
            let mut contact_law_err = f64::NAN;
            for &frac in &fracs {
                let s = frac * rup.distance;
                let b = solve(
                    &BridgeSpec {
                        separation: s,
                        ..spec
                    },
                    opts(),
                )
                .map_err(|e| format!("{tag}, S/Sc={frac}: {e}"))?;
                let alt = if r2.is_none() {
                    Some(rabinovich_sphere_plate_consistent(r1, v, s, theta, GAMMA))
                } else {
                    None
                };
                if frac == 0.0 {
                    contact_law_err = rel(cf::contact_force(rc, theta, GAMMA), b.force);
                }
                forces.push((frac, b.force, rabinovich(r1, r2, v, s, theta), alt));
            }
            Ok(ThesisRow {
                r1_um: a,
                r2_um: b,
                alpha_s,
                v_star: v / rf.powi(3),
                rupture_exact: rup.distance,
                willett: willett(r1, r2, v, theta),
                willett_eq53: cf::willett_rupture_equal(rc, v, theta),
                lian: cf::lian_rupture(rc, v, theta),
                forces,
                contact_law_err,
            })
        })
        .collect();
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for r in out {
        match r {
            Ok(r) => rows.push(r),
            Err(e) => failures.push(e),
        }
    }
    (rows, failures)
}

fn thesis_outputs(rows: &[ThesisRow]) -> (String, String, String) {
    let mut csv = String::from(
        "r1_um,r2_um,alpha_s,v_star,rupture_exact_m,willett_m,rel_err_willett,willett_eq53_m,rel_err_eq53,lian_m,rel_err_lian,contact_law_rel_err,s_over_rupture,force_exact_N,force_rabinovich_N,rel_err_rabinovich,force_eq34_consistent_N,rel_err_eq34_consistent\n",
    );
    let mut md = String::from(
        "# The thesis's conditions: radii 11–44 µm, liquid 0.01–1 %, θ = 5°\n\n\
         V = 0.16 α_s (4/3)π r³ from each particle, summed over the pair (a wall bridge: the particle's share).\n\
         V* = V/R³ (capillary radius for two spheres, sphere radius for the wall). Errors (law − exact)/exact.\n\
         `contact law` is eq 60/59 (2πRγ cos θ) against the exact force at S = 0. `Rabinovich max` is over\n\
         S/S_c ∈ {0⁺, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99}.\n\n\
         | r1 [µm] | r2 [µm] | α_s | V* | exact S_c [nm] | Willett (thesis) | eq 53 for all | Lian | contact law | Rabinovich at 0⁺ | Rabinovich max abs | worst at S/S_c |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut worst_f = (0.0f64, String::new());
    let mut worst_f_ranged = (0.0f64, String::new());
    let mut worst_r = (0.0f64, String::new());
    let mut worst_c = (0.0f64, String::new());
    for r in rows {
        let r2s = r.r2_um.map_or("wall".to_string(), |b| format!("{b}"));
        let (ew, e53, el) = (
            rel(r.willett, r.rupture_exact),
            rel(r.willett_eq53, r.rupture_exact),
            rel(r.lian, r.rupture_exact),
        );
        let mut fmax = (0.0f64, 0.0f64);
        for &(frac, ex, rab, alt) in &r.forces {
            let e = rel(rab, ex);
            if e.abs() > fmax.0.abs() {
                fmax = (e, frac);
            }
            let _ = writeln!(
                csv,
                "{},{},{},{:.6e},{:.9e},{:.9e},{:.6e},{:.9e},{:.6e},{:.9e},{:.6e},{:.6e},{},{:.9e},{:.9e},{:.6e},{},{}",
                r.r1_um,
                r2s,
                r.alpha_s,
                r.v_star,
                r.rupture_exact,
                r.willett,
                ew,
                r.willett_eq53,
                e53,
                r.lian,
                el,
                r.contact_law_err,
                frac,
                ex,
                rab,
                e,
                alt.map_or(String::new(), |a| format!("{a:.9e}")),
                alt.map_or(String::new(), |a| format!("{:.6e}", rel(a, ex)))
            );
        }
        let at0 = rel(r.forces[0].2, r.forces[0].1);
        let tag = format!("r1 = {} µm, r2 = {r2s}, α_s = {}", r.r1_um, r.alpha_s);
        if fmax.0.abs() > worst_f.0.abs() {
            worst_f = (fmax.0, format!("{tag}, S/S_c = {}", fmax.1));
        }
        for &(frac, ex, rab, _) in r.forces.iter().filter(|f| f.0 > 0.0 && f.0 <= 0.9) {
            let e = rel(rab, ex);
            if e.abs() > worst_f_ranged.0.abs() {
                worst_f_ranged = (e, format!("{tag}, S/S_c = {frac}"));
            }
        }
        if ew.abs() > worst_r.0.abs() {
            worst_r = (ew, tag.clone());
        }
        if r.contact_law_err.abs() > worst_c.0.abs() {
            worst_c = (r.contact_law_err, tag.clone());
        }
        let _ = writeln!(
            md,
            "| {} | {r2s} | {} | {:.2e} | {:.1} | {:+.2} % | {:+.2} % | {:+.2} % | {:+.2} % | {:+.1} % | {:.1} % | {} |",
            r.r1_um,
            r.alpha_s,
            r.v_star,
            r.rupture_exact * 1e9,
            100.0 * ew,
            100.0 * e53,
            100.0 * el,
            100.0 * r.contact_law_err,
            100.0 * at0,
            100.0 * fmax.0.abs(),
            fmax.1
        );
    }
    let mut summary = String::new();
    let _ = writeln!(
        summary,
        "- worst Rabinovich force error over S/S_c ∈ [0⁺, 0.99]: {:+.1} % ({})",
        100.0 * worst_f.0,
        worst_f.1
    );
    let _ = writeln!(
        summary,
        "- worst Rabinovich force error over S/S_c ∈ [0.1, 0.9]: {:+.1} % ({})",
        100.0 * worst_f_ranged.0,
        worst_f_ranged.1
    );
    let _ = writeln!(
        summary,
        "- worst contact-law (eq 60/59) error at S = 0: {:+.1} % ({})",
        100.0 * worst_c.0,
        worst_c.1
    );
    let _ = writeln!(
        summary,
        "- worst Willett rupture error (as the thesis applies it): {:+.2} % ({})",
        100.0 * worst_r.0,
        worst_r.1
    );
    md += "\n## Worst cases\n\n";
    md += &summary;
    (csv, md, summary)
}

/// Deterministic sample points (V*, S/S_c, θ, κ) inside the table's domain.
pub fn sample_points(n: usize) -> Vec<(f64, f64, f64, f64)> {
    let mut state: u64 = 0x2545F4914F6CDD1D;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let kappas = [0.0, 0.25, 0.5, 1.0];
    (0..n)
        .map(|i| {
            let v = 10f64.powf(-5.0 + 4.0 * next());
            let s = 0.95 * next();
            let t = (40.0 * next()).to_radians();
            (v, s, t, kappas[i % 4])
        })
        .collect()
}

/// Sphere radii (small, large or None) with capillary radius `r_cap` for size ratio κ.
pub fn pair_for(kappa: f64, r_cap: f64) -> (f64, Option<f64>) {
    let r_small = r_cap * (1.0 + kappa) / 2.0;
    if kappa == 0.0 {
        (r_cap / 2.0, None)
    } else {
        (r_small, Some(r_small / kappa))
    }
}

struct WpRow {
    method: String,
    bench: String,
    median_err: f64,
    max_err: f64,
    failures: usize,
    first_failure: Option<String>,
}

fn work_precision(table: &CapillaryTable) -> (Vec<WpRow>, Vec<TableCheck>) {
    let pts = sample_points(24);
    let r_cap = 20e-6;
    // Reference: rk8pd at 1e-12, each point at its own exact rupture fraction.
    let reference: Vec<Option<(BridgeSpec, f64)>> = pts
        .par_iter()
        .map(|&(v_star, frac, theta, kappa)| {
            let (r1, r2) = pair_for(kappa, r_cap);
            let spec = BridgeSpec::new(r1, r2, v_star * r_cap.powi(3), 0.0, theta, GAMMA);
            let o = SolverOptions {
                stepper: Stepper::Rk8pd,
                tolerance: 1e-12,
            };
            let rup = rupture(&spec, o).ok()?;
            let spec = BridgeSpec {
                separation: frac * rup.distance,
                ..spec
            };
            Some((spec, solve(&spec, o).ok()?.force))
        })
        .collect();
    let mut methods: Vec<Method> = Vec::new();
    for (stepper, tols) in [
        (Stepper::Rk8pd, vec![1e-4, 1e-6, 1e-8, 1e-10]),
        (Stepper::Bsimp, vec![1e-4, 1e-6, 1e-8, 1e-10]),
        (Stepper::Rk4imp, vec![1e-6, 1e-8]),
    ] {
        for tol in tols {
            let o = SolverOptions {
                stepper,
                tolerance: tol,
            };
            methods.push((
                format!("exact, {} tol {tol:.0e}", stepper.name()),
                format!("bridge::young_laplace_{}_{tol:.0e}", stepper.name()),
                Box::new(move |s: &BridgeSpec| solve(s, o).map(|b| b.force)),
            ));
        }
    }
    methods.push((
        "tabulated exact law".into(),
        "bridge::table".into(),
        Box::new(|s: &BridgeSpec| {
            Ok(table.force(
                s.r1,
                s.r2,
                s.volume,
                s.separation,
                s.contact_angle_1,
                s.surface_tension,
            ))
        }),
    ));
    methods.push((
        "Rabinovich eq 43 / eq 33".into(),
        "bridge::rabinovich".into(),
        Box::new(|s: &BridgeSpec| {
            Ok(rabinovich(
                s.r1,
                s.r2,
                s.volume,
                s.separation,
                s.contact_angle_1,
            ))
        }),
    ));
    let mut rows = Vec::new();
    for (name, bench, f) in &methods {
        let results: Vec<Result<f64, BridgeError>> = reference
            .par_iter()
            .flatten()
            .map(|(spec, fref)| f(spec).map(|v| rel(v, *fref).abs()))
            .collect();
        let first_failure = results
            .iter()
            .find_map(|r| r.as_ref().err().map(|e| e.to_string()));
        let errs: Vec<Option<f64>> = results.into_iter().map(Result::ok).collect();
        let mut ok: Vec<f64> = errs.iter().flatten().copied().collect();
        ok.sort_by(f64::total_cmp);
        rows.push(WpRow {
            method: name.clone(),
            bench: bench.clone(),
            median_err: ok.get(ok.len() / 2).copied().unwrap_or(f64::NAN),
            max_err: ok.last().copied().unwrap_or(f64::NAN),
            failures: errs.iter().filter(|e| e.is_none()).count(),
            first_failure,
        });
    }
    // Table accuracy at the sample points against exact and against Rabinovich.
    let table_rows = reference
        .iter()
        .zip(&pts)
        .filter_map(|(r, p)| r.as_ref().map(|(spec, fref)| (spec, *fref, p)))
        .map(|(spec, fref, &(v, frac, theta, kappa))| {
            let ft = table.force(spec.r1, spec.r2, spec.volume, spec.separation, theta, GAMMA);
            let fr = rabinovich(spec.r1, spec.r2, spec.volume, spec.separation, theta);
            (
                v,
                frac,
                theta.to_degrees(),
                kappa,
                fref,
                rel(ft, fref),
                rel(fr, fref),
            )
        })
        .collect();
    (rows, table_rows)
}

/// Criterion medians [s] by bench id, read from `target/criterion/**/new/{benchmark,estimates}.json`.
fn criterion_medians(dir: &Path) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n == "new") {
                    let id = std::fs::read_to_string(p.join("benchmark.json"))
                        .ok()
                        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                        .and_then(|v| v["full_id"].as_str().map(str::to_string));
                    let median = std::fs::read_to_string(p.join("estimates.json"))
                        .ok()
                        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                        .and_then(|v| v["median"]["point_estimate"].as_f64());
                    if let (Some(id), Some(m)) = (id, median) {
                        out.push((id, m * 1e-9));
                    }
                } else {
                    stack.push(p);
                }
            }
        }
    }
    out
}

fn work_precision_outputs(
    out: &Path,
    rows: &[WpRow],
    medians: &[(String, f64)],
    table_rows: &[TableCheck],
) -> Res<String> {
    let cost = |bench: &str| medians.iter().find(|(id, _)| id == bench).map(|m| m.1);
    let mut md = String::from(
        "# Work-precision: error of one force evaluation against its cost\n\n\
         Error: relative force error against the exact solver at rk8pd tolerance 1e-12, over 24 deterministic\n\
         points (V* 1e-5…1e-1, S/S_c 0…0.95, θ 0…40°, κ = R_small/R_large ∈ {0 (plate), 0.25, 0.5, 1}).\n\
         Cost: criterion median of one force evaluation (benches/young_laplace.rs, one case: equal spheres\n\
         R = 20 µm, V* = 1e-3, θ = 5°, S = 0.5 S_c; the exact solver's cost varies by a few × over the domain).\n\n\
         | method | bench | median error | max error | failures | median cost per force |\n|---|---|---|---|---|---|\n",
    );
    let mut csv = String::from("method,bench,median_rel_err,max_rel_err,failures,median_cost_s\n");
    let mut points = Vec::new();
    for r in rows {
        let c = cost(&r.bench);
        let cs = c.map_or("not measured".to_string(), |c| {
            if c < 1e-6 {
                format!("{:.1} ns", c * 1e9)
            } else if c < 1e-3 {
                format!("{:.1} µs", c * 1e6)
            } else {
                format!("{:.2} ms", c * 1e3)
            }
        });
        let _ = writeln!(
            md,
            "| {} | `{}` | {:.1e} | {:.1e} | {} | {cs} |",
            r.method, r.bench, r.median_err, r.max_err, r.failures
        );
        let _ = writeln!(
            csv,
            "{},{},{:.3e},{:.3e},{},{}",
            r.method,
            r.bench,
            r.median_err,
            r.max_err,
            r.failures,
            c.map_or(String::new(), |c| format!("{c:.4e}"))
        );
        if let Some(c) = c {
            points.push((r.method.clone(), c, r.median_err.max(1e-16)));
        }
    }
    let failed: Vec<&WpRow> = rows.iter().filter(|r| r.first_failure.is_some()).collect();
    if !failed.is_empty() {
        md += "\nFailures are typed errors, not wrong answers; the first of each method:\n\n";
        for r in failed {
            let _ = writeln!(
                md,
                "- {}: {}",
                r.method,
                r.first_failure.as_deref().unwrap_or("")
            );
        }
    }
    let others: Vec<&(String, f64)> = medians
        .iter()
        .filter(|(id, _)| !rows.iter().any(|r| &r.bench == id))
        .collect();
    if !others.is_empty() {
        md += "\nOther benches:\n\n";
        for (id, m) in others {
            let _ = writeln!(md, "- `{id}`: median {:.3e} s", m);
        }
    }
    md += "\n## Tabulated law at the sample points\n\n| V* | S/S_c | θ [°] | κ | exact F [N] | table err | Rabinovich err |\n|---|---|---|---|---|---|---|\n";
    for &(v, frac, t, k, f, et, er) in table_rows {
        let _ = writeln!(
            md,
            "| {v:.2e} | {frac:.3} | {t:.1} | {k} | {f:.4e} | {:+.2e} | {:+.1} % |",
            et,
            100.0 * er
        );
    }
    write_atomic(&out.join("work_precision.csv"), csv.as_bytes())?;
    if !points.is_empty() {
        let panels = vec![Panel {
            title: "median relative error vs median cost".into(),
            series: points
                .iter()
                .map(|(m, c, e)| Series {
                    label: m.clone(),
                    points: vec![(c.log10(), e.log10()), (c.log10(), e.log10())],
                })
                .collect(),
        }];
        line_panels(
            &out.join("work_precision.svg"),
            "Work-precision of the bridge force",
            "log10 cost per force [s]",
            "log10 median relative error",
            &panels,
            1,
        )?;
    }
    Ok(md)
}

/// Regenerates everything under `out`.
pub fn run(out: &Path, criterion: &Path) -> Res<()> {
    let t0 = std::time::Instant::now();
    let table_path = out.join("capillary_table.json");
    let table = CapillaryTable::load_or_build(
        &table_path,
        TableGrid::standard(),
        SolverOptions::default(),
    )?;
    eprintln!("table ready ({:.1} s)", t0.elapsed().as_secs_f64());

    let (forces, ruptures, mut failures) = compute_maps();
    eprintln!(
        "maps computed ({:.1} s): {} forces, {} ruptures",
        t0.elapsed().as_secs_f64(),
        forces.len(),
        ruptures.len()
    );
    write_atomic(&out.join("force_map.csv"), force_csv(&forces).as_bytes())?;
    write_atomic(&out.join("force_map.md"), force_md(&forces).as_bytes())?;
    write_atomic(
        &out.join("rupture_map.csv"),
        rupture_csv(&ruptures).as_bytes(),
    )?;
    write_atomic(
        &out.join("rupture_map.md"),
        rupture_md(&ruptures).as_bytes(),
    )?;
    force_figures(out, &forces)?;
    rupture_figure(out, &ruptures)?;

    let (thesis, thesis_failures) = thesis_conditions();
    failures.extend(thesis_failures);
    let (csv, md, summary) = thesis_outputs(&thesis);
    write_atomic(&out.join("thesis_conditions.csv"), csv.as_bytes())?;
    write_atomic(&out.join("thesis_conditions.md"), md.as_bytes())?;
    eprintln!(
        "thesis conditions done ({:.1} s)\n{summary}",
        t0.elapsed().as_secs_f64()
    );

    let (wp, table_rows) = work_precision(&table);
    let medians = criterion_medians(criterion);
    let wp_md = work_precision_outputs(out, &wp, &medians, &table_rows)?;
    write_atomic(&out.join("work_precision.md"), wp_md.as_bytes())?;

    let mut fail_md = String::from("# Cases the exact solver refused (typed errors)\n\n");
    if failures.is_empty() {
        fail_md += "None.\n";
    }
    for f in &failures {
        let _ = writeln!(fail_md, "- {f}");
    }
    write_atomic(&out.join("refused_cases.md"), fail_md.as_bytes())?;
    eprintln!(
        "done in {:.1} s ({} refused cases)",
        t0.elapsed().as_secs_f64(),
        failures.len()
    );
    Ok(())
}
