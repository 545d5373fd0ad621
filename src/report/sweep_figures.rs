//! Figs 4:5–4:7 and the regime-border tables of a collected sweep, drawn and written: the
//! numbers are [`crate::sweep::figures`]'s (thesis 4.3–4.5).

use crate::analysis::regime::{MINOR_DEFORMATION_BORDER, Regime};
use crate::io::atomic::write_atomic;
use crate::report::plot::{colour, font, padded};
use crate::sweep::CollectedRun;
use crate::sweep::figures::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why [`write_figures`] wrote nothing or stopped.
#[derive(Debug, Error)]
pub enum FigureError {
    /// The sweep has no collected runs.
    #[error("no runs to plot")]
    NoRuns,
    /// A file or directory could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// plotters failed to draw a figure.
    #[error("{figure}: plotting failed: {message}")]
    Plot {
        /// The figure's file name.
        figure: &'static str,
        /// plotters's error, as text.
        message: String,
    },
}

/// What [`write_figures`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureReport {
    /// Every file written, in writing order.
    pub files: Vec<PathBuf>,
    /// The regime borders, as written to `regime_borders.csv` and `.md`.
    pub borders: Vec<Border>,
}

/// Long-format CSV of `quantities` per condition.
pub fn stats_csv(runs: &[CollectedRun], quantities: &[Quantity], command: &str) -> String {
    let mut out = format!(
        "# made by: {command}\n# {ERROR_BAR_NOTE}; sd = sample standard deviation\n\
         liquid_content,velocity_m_per_s,quantity,mean,sd,min,max,n\n"
    );
    for c in conditions(runs) {
        for q in quantities {
            if let Some(s) = c.stats(q) {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{},{},{}",
                    c.liquid_content, c.velocity, q.key, s.mean, s.sd, s.min, s.max, s.n
                );
            }
        }
    }
    out
}

// ---------------------------------------------------------------- borders

/// `regime_borders.csv`: one line per (liquid content, fragmentation level) border, velocity
/// and Δ (eq 67) on the mean curve and per seed, and the thesis's border from Table 4:1;
/// `command` is named in the header.
pub fn borders_csv(borders: &[Border], command: &str) -> String {
    let mut out = format!(
        "# made by: {command}\n# border = total fragmentation level [%]; mean = interpolated on the \
         mean-over-seeds curve; seed_min/seed_max = range of the per-seed borders\n\
         liquid_content,border_percent,velocity_m_per_s,velocity_status,velocity_note,\
         velocity_seed_min,velocity_seed_max,velocity_seeds_reached,seeds,delta,delta_status,\
         delta_seed_min,delta_seed_max,delta_seeds_reached,delta_seeds,thesis_velocity_m_per_s,\
         thesis_status,thesis_note\n"
    );
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for b in borders {
        let (ts, tv, tn) = match b.thesis_velocity {
            Some(t) => (t.status(), num(t.value()), t.describe(Axis::Velocity)),
            None => ("not_in_thesis", String::new(), String::new()),
        };
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{tv},{ts},{tn}",
            b.liquid_content,
            b.level,
            num(b.velocity.value()),
            b.velocity.status(),
            b.velocity.describe(Axis::Velocity),
            num(b.velocity_per_seed.range.map(|r| r.0)),
            num(b.velocity_per_seed.range.map(|r| r.1)),
            b.velocity_per_seed.reached,
            b.velocity_per_seed.seeds,
            num(b.delta.value()),
            b.delta.status(),
            num(b.delta_per_seed.range.map(|r| r.0)),
            num(b.delta_per_seed.range.map(|r| r.1)),
            b.delta_per_seed.reached,
            b.delta_per_seed.seeds,
        );
    }
    out
}

/// `regime_borders.md`: the borders of [`borders_csv`] as Markdown, with how they are
/// interpolated (thesis 4.5, Fig 4:7).
pub fn borders_md(borders: &[Border], command: &str) -> String {
    let mut out = format!(
        "# Regime borders (thesis 4.5, Fig 4:7)\n\nMade by: `{command}`\n\n\
         A border is the impact velocity (or Δ, eq 67) at which the total fragmentation (Table 4:1, \
         % of all particles) first reaches 3 % (minor → major deformation), 20 % (→ major \
         fragmentation) or 50 % (→ disintegration), by linear interpolation between the two \
         bracketing sampled velocities, as the thesis draws Fig 4:7. \"mean curve\": interpolated on \
         the mean over seeds at each velocity (Δ: the mean Δ); \"per seed\": the range of the \
         borders interpolated on each seed's own curve, with the number of seeds that reached it. \
         The thesis's border is interpolated the same way from its printed Table 4:1 (one \
         agglomerate; \"-\" read as 0 %, \"*\" not simulated, a count without a percentage as \
         count / 4000).\n\n\
         **Critical fragmentation velocity** = the velocity at which the total fragmentation \
         first reaches 3 %.\n\n"
    );
    out.push_str("## Critical fragmentation velocities\n\n| liquid content | capdem, mean curve | capdem, per seed | thesis (Table 4:1) |\n| --- | --- | --- | --- |\n");
    for b in borders
        .iter()
        .filter(|b| b.level == MINOR_DEFORMATION_BORDER)
    {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            liquid_label(b.liquid_content),
            b.velocity.describe(Axis::Velocity),
            b.velocity_per_seed.describe(Axis::Velocity),
            thesis_text(b),
        );
    }
    out.push_str(
        "\n## All borders\n\n| liquid content | border | velocity, mean curve | velocity, per seed | \
         Δ, mean curve | Δ, per seed | thesis velocity |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for b in borders {
        let _ = writeln!(
            out,
            "| {} | {} % | {} | {} | {} | {} | {} |",
            liquid_label(b.liquid_content),
            b.level,
            b.velocity.describe(Axis::Velocity),
            b.velocity_per_seed.describe(Axis::Velocity),
            b.delta.describe(Axis::Delta),
            b.delta_per_seed.describe(Axis::Delta),
            thesis_text(b),
        );
    }
    out
}

fn thesis_text(b: &Border) -> String {
    b.thesis_velocity
        .map_or("not in the thesis".into(), |t| t.describe(Axis::Velocity))
}

// ---------------------------------------------------------------- plots

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

fn plot_err(figure: &'static str) -> impl Fn(String) -> FigureError {
    move |message| FigureError::Plot { figure, message }
}

/// "dry (n = 3)" or "dry (n = 1–3)": the seeds behind a series.
fn series_label(liquid: f64, ns: &[usize]) -> String {
    let (lo, hi) = (
        ns.iter().copied().min().unwrap_or(0),
        ns.iter().copied().max().unwrap_or(0),
    );
    let n = if lo == hi {
        format!("{lo}")
    } else {
        format!("{lo}–{hi}")
    };
    let seeds = if hi == 1 { "seed" } else { "seeds" };
    format!("{} (n = {n} {seeds})", liquid_label(liquid))
}

/// How a key entry is drawn.
#[derive(Debug, Clone, Copy)]
enum Mark {
    /// A line with the mean dot of an error bar.
    LineDot,
    /// A dashed line with a cross (a border).
    DashedCross,
    /// A filled square (a regime).
    Square,
}

/// The key, drawn beside the charts so that it hides no data.
fn draw_key(area: &Area, entries: &[(String, RGBColor, Mark)]) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    area.draw_text("key", &font(13), (8, 8)).map_err(err)?;
    for (k, (label, c, mark)) in entries.iter().enumerate() {
        let y = 34 + 20 * k as i32;
        let line = c.stroke_width(2);
        match mark {
            Mark::LineDot => {
                area.draw(&PathElement::new(vec![(8, y), (32, y)], line))
                    .map_err(err)?;
                area.draw(&Rectangle::new([(17, y - 3), (23, y + 3)], c.filled()))
                    .map_err(err)?;
            }
            Mark::DashedCross => {
                for x in [8, 16, 24] {
                    area.draw(&PathElement::new(vec![(x, y), (x + 5, y)], line))
                        .map_err(err)?;
                }
            }
            Mark::Square => {
                area.draw(&Rectangle::new([(14, y - 6), (26, y + 6)], c.filled()))
                    .map_err(err)?;
            }
        }
        area.draw_text(label, &font(12), (40, y - 6)).map_err(err)?;
    }
    Ok(())
}

/// Title on top, `footer` lines (the note and the command) at the bottom, the key on the
/// right (`key_width` px); returns the area left for the charts.
fn framed<'a>(
    root: &Area<'a>,
    title: &str,
    footer: &[String],
    key: &[(String, RGBColor, Mark)],
    key_width: u32,
) -> Result<Area<'a>, String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, ("sans-serif", 20))
        .map_err(|e| e.to_string())?;
    let (width, height) = body.dim_in_pixel();
    let (body, foot) = body.split_vertically(height as i32 - 18 * footer.len() as i32 - 6);
    for (k, line) in footer.iter().enumerate() {
        foot.draw_text(line, &font(12), (10, 3 + 18 * k as i32))
            .map_err(|e| e.to_string())?;
    }
    let (charts, key_area) = body.split_horizontally(width as i32 - key_width as i32);
    draw_key(&key_area, key)?;
    Ok(charts)
}

/// Per liquid content: (liquid content, [(velocity, stats of `q`)]).
type VelocitySeries = Vec<(f64, Vec<(f64, SeedStats)>)>;

fn velocity_series(runs: &[CollectedRun], q: &Quantity) -> VelocitySeries {
    liquid_contents(runs)
        .into_iter()
        .map(|l| {
            let pts = conditions_of(runs, l)
                .iter()
                .filter_map(|c| Some((c.velocity, c.stats(q)?)))
                .collect();
            (l, pts)
        })
        .collect()
}

/// One panel of Fig 4:5/4:6: `q` against velocity, one series per liquid content (colour k
/// for the k-th liquid content of the runs).
fn velocity_panel(area: &Area, runs: &[CollectedRun], q: &Quantity) -> Result<(), String> {
    let series = velocity_series(runs, q);
    let all = || series.iter().flat_map(|(_, p)| p.iter());
    let (x0, x1) = padded(all().map(|p| p.0), 0.06);
    let (y0, y1) = padded(all().flat_map(|p| [p.1.min, p.1.max]), 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("impact velocity [m/s]")
        .y_desc(q.label)
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, (_, pts)) in series.iter().enumerate() {
        let c = colour(k);
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|(v, s)| (*v, s.mean)),
                c.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
        // The error bar's centre dot (radius 4 px) is the mean marker.
        chart
            .draw_series(pts.iter().map(|(v, s)| {
                ErrorBar::new_vertical(*v, s.min, s.mean, s.max, c.filled().stroke_width(2), 8)
            }))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Fig 4:5 or 4:6: two panels against velocity, as an SVG string.
pub fn velocity_figure_svg(
    title: &str,
    runs: &[CollectedRun],
    quantities: &[Quantity],
    command: &str,
) -> Result<String, String> {
    let key: Vec<(String, RGBColor, Mark)> = liquid_contents(runs)
        .iter()
        .enumerate()
        .map(|(k, &l)| {
            let ns: Vec<usize> = quantities
                .iter()
                .flat_map(|q| {
                    conditions_of(runs, l)
                        .iter()
                        .filter_map(|c| c.stats(q))
                        .collect::<Vec<_>>()
                })
                .map(|s| s.n)
                .collect();
            (series_label(l, &ns), colour(k), Mark::LineDot)
        })
        .collect();
    let footer = [
        format!("{ERROR_BAR_NOTE}; n = seeds per condition."),
        format!("Made by: {command}"),
    ];
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1250, 500)).into_drawing_area();
        let charts = framed(&root, title, &footer, &key, 170)?;
        for (area, q) in charts
            .split_evenly((1, quantities.len()))
            .iter()
            .zip(quantities)
        {
            velocity_panel(area, runs, q)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Marker colour of a regime on the map.
fn regime_colour(r: Regime) -> RGBColor {
    match r {
        Regime::MinorDeformation => RGBColor(44, 123, 182),
        Regime::MajorDeformationMinorFragmentation => RGBColor(253, 174, 97),
        Regime::MajorDeformationMajorFragmentation => RGBColor(215, 25, 28),
        Regime::Disintegration => RGBColor(90, 0, 90),
    }
}

const REGIMES: [(Regime, &str); 4] = [
    (Regime::MinorDeformation, "minor deformation (< 3 %)"),
    (
        Regime::MajorDeformationMinorFragmentation,
        "major deformation, minor fragm. (3–20 %)",
    ),
    (
        Regime::MajorDeformationMajorFragmentation,
        "major deformation, major fragm. (20–50 %)",
    ),
    (Regime::Disintegration, "disintegration (> 50 %)"),
];

/// Colours of the 3, 20 and 50 % borders.
const BORDER_COLOURS: [RGBColor; 3] = [
    RGBColor(0, 140, 70),
    RGBColor(120, 60, 200),
    RGBColor(0, 0, 0),
];

/// A map marker: (mean Δ, row, velocity, regime of the mean total fragmentation).
type MapPoint = (f64, f64, f64, Regime);

fn map_points(runs: &[CollectedRun], rows: &[f64]) -> Vec<MapPoint> {
    conditions(runs)
        .iter()
        .filter_map(|c| {
            let row = rows.iter().position(|&l| l == c.liquid_content)? as f64;
            let delta = c.stats(&FIG_4_7[1])?.mean;
            let percent = c.stats(&FIG_4_7[0])?.mean;
            Some((
                delta,
                row,
                c.velocity,
                Regime::from_fragmentation_percent(percent),
            ))
        })
        .filter(|p| p.0 > 0.0 && p.0.is_finite())
        .collect()
}

/// The Δ range of the map: every marker and border, with a factor 2 of margin.
fn map_x_range(points: &[MapPoint], borders: &[Border]) -> (f64, f64) {
    let border_x = borders.iter().flat_map(|b| {
        let r = b.delta_per_seed.range.map(|(a, z)| [a, z]);
        b.delta.value().into_iter().chain(r.into_iter().flatten())
    });
    let (lo, hi) = points
        .iter()
        .map(|p| p.0)
        .chain(border_x)
        .filter(|x| *x > 0.0 && x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo <= hi {
        (lo / 2.0, hi * 2.0)
    } else {
        (0.1, 10.0)
    }
}

fn map_key() -> Vec<(String, RGBColor, Mark)> {
    let regimes = REGIMES
        .iter()
        .map(|(r, name)| (name.to_string(), regime_colour(*r), Mark::Square));
    let borders = BORDER_LEVELS
        .iter()
        .zip(BORDER_COLOURS)
        .map(|(level, c)| (format!("{level} % border"), c, Mark::DashedCross));
    regimes.chain(borders).collect()
}

/// Fig 4:7, the regime map, as an SVG string.
pub fn regime_map_svg(
    runs: &[CollectedRun],
    borders: &[Border],
    command: &str,
) -> Result<String, String> {
    let rows = liquid_contents(runs);
    let points = map_points(runs, &rows);
    let (x0, x1) = map_x_range(&points, borders);
    let footer = [
        "Marker: mean Δ over seeds, coloured by the regime of the mean total fragmentation, \
         labelled with the impact velocity [m/s]."
            .to_string(),
        "Border: mean-curve interpolation over Δ (cross, joined across liquid contents); bar: \
         min–max of the per-seed borders."
            .to_string(),
        format!("Made by: {command}"),
    ];
    let mut svg = String::new();
    {
        let height = 260 + 80 * rows.len() as u32;
        let root = SVGBackend::with_string(&mut svg, (1100, height)).into_drawing_area();
        let body = framed(
            &root,
            "Fig 4:7 (capdem): regime map",
            &footer,
            &map_key(),
            290,
        )?;
        let mut chart = ChartBuilder::on(&body)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), -0.6..(rows.len() as f64 - 0.4))
            .map_err(|e| e.to_string())?;
        let labels: Vec<String> = rows.iter().map(|&l| liquid_label(l)).collect();
        let row_label = |y: &f64| {
            let i = y.round();
            let on_row = (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len();
            if on_row {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_y_mesh()
            // Rows are labelled by name only: no tick marks between them.
            .set_tick_mark_size(LabelAreaPosition::Left, 0)
            .x_desc("Δ = incident kinetic energy / bond energy (eq 67)")
            .y_desc("liquid content")
            .y_labels(10 * rows.len().max(1) + 1)
            .y_label_formatter(&row_label)
            .x_label_formatter(&|x| sig(*x))
            .draw()
            .map_err(|e| e.to_string())?;
        draw_borders(&mut chart, borders, &rows)?;
        draw_map_points(&mut chart, &points)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

type MapChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::types::RangedCoordf64,
    >,
>;

fn draw_map_points(chart: &mut MapChart, points: &[MapPoint]) -> Result<(), String> {
    chart
        .draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.0, p.1), 6, regime_colour(p.3).filled())),
        )
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(points.iter().map(|p| {
            Text::new(
                format!("{}", p.2),
                (p.0, p.1 + 0.15),
                ("sans-serif", 11).into_font(),
            )
        }))
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// The borders over Δ, one dashed line per level through the liquid-content rows, and the
/// per-seed ranges as horizontal bars.
fn draw_borders(chart: &mut MapChart, borders: &[Border], rows: &[f64]) -> Result<(), String> {
    for (level, c) in BORDER_LEVELS.iter().zip(BORDER_COLOURS) {
        let mine: Vec<(usize, &Border)> = borders
            .iter()
            .filter(|b| b.level == *level)
            .filter_map(|b| Some((rows.iter().position(|&l| l == b.liquid_content)?, b)))
            .collect();
        let line: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|(row, b)| Some((b.delta.value()?, *row as f64)))
            .collect();
        chart
            .draw_series(DashedLineSeries::new(line.clone(), 8, 4, c.stroke_width(2)))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(line.iter().map(|&p| Cross::new(p, 5, c.stroke_width(2))))
            .map_err(|e| e.to_string())?;
        for (row, b) in &mine {
            if let Some((a, z)) = b.delta_per_seed.range {
                let y = *row as f64 - 0.1;
                let bar = [
                    vec![(a, y), (z, y)],
                    vec![(a, y - 0.06), (a, y + 0.06)],
                    vec![(z, y - 0.06), (z, y + 0.06)],
                ];
                chart
                    .draw_series(
                        bar.into_iter()
                            .map(|p| PathElement::new(p, c.stroke_width(1))),
                    )
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------- output

fn write(out: &Path, name: &str, text: &str, files: &mut Vec<PathBuf>) -> Result<(), FigureError> {
    let path = out.join(name);
    write_atomic(&path, text.as_bytes()).map_err(|source| FigureError::Io {
        path: path.clone(),
        source,
    })?;
    files.push(path);
    Ok(())
}

/// Writes Figs 4:5–4:7 (SVG, each with its CSV) and the regime borders (CSV, Markdown) into
/// `out`; `command` is the command line named in every file.
pub fn write_figures(
    runs: &[CollectedRun],
    out: &Path,
    command: &str,
) -> Result<FigureReport, FigureError> {
    if runs.is_empty() {
        return Err(FigureError::NoRuns);
    }
    std::fs::create_dir_all(out).map_err(|source| FigureError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let borders = borders(runs);
    let mut files = Vec::new();
    // Each figure as SVG, with the numbers behind it as CSV.
    let figures: [(
        &'static str,
        &'static str,
        Result<String, String>,
        &[Quantity],
    ); 3] = [
        (
            "fig_4_5.svg",
            "fig_4_5.csv",
            velocity_figure_svg(
                "Fig 4:5 (capdem): damage ratio and initial bonds broken",
                runs,
                &FIG_4_5,
                command,
            ),
            &FIG_4_5,
        ),
        (
            "fig_4_6.svg",
            "fig_4_6.csv",
            velocity_figure_svg(
                "Fig 4:6 (capdem): capture ratio and total adhesive force per gram",
                runs,
                &FIG_4_6,
                command,
            ),
            &FIG_4_6,
        ),
        (
            "fig_4_7.svg",
            "fig_4_7.csv",
            regime_map_svg(runs, &borders, command),
            &FIG_4_7,
        ),
    ];
    for (svg_name, csv_name, svg, quantities) in figures {
        write(out, svg_name, &svg.map_err(plot_err(svg_name))?, &mut files)?;
        write(
            out,
            csv_name,
            &stats_csv(runs, quantities, command),
            &mut files,
        )?;
    }
    write(
        out,
        "regime_borders.csv",
        &borders_csv(&borders, command),
        &mut files,
    )?;
    write(
        out,
        "regime_borders.md",
        &borders_md(&borders, command),
        &mut files,
    )?;
    Ok(FigureReport { files, borders })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::figures::testing::{numbers, run, two_seeds};

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("capdem-figures-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    /// Dry (two seeds, above) and 0.1 % (one seed, 2 and 3 m/s).
    fn dry_and_wet() -> Vec<CollectedRun> {
        let mut runs = two_seeds();
        runs.push(run(1e-3, 2.0, 1, numbers(0.5, 0.8)));
        runs.push(run(1e-3, 3.0, 1, numbers(4.0, 1.8)));
        runs
    }

    #[test]
    fn figures_are_written_with_one_marker_per_condition() {
        let runs = dry_and_wet();
        let out = temp_dir("write");
        let report = write_figures(&runs, &out, "capdem test figures").unwrap();
        assert_eq!(report.files.len(), 8);
        let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
        // 5 conditions (3 dry, 2 wet); each panel draws one error-bar dot per condition, and
        // nothing else in these figures is a circle.
        for fig in ["fig_4_5.svg", "fig_4_6.svg"] {
            let svg = read(fig);
            assert_eq!(svg.matches("<circle").count(), 2 * 5, "{fig}");
            assert!(
                svg.contains("dry (n = 2 seeds)") && svg.contains("0.1 % (n = 1 seed)"),
                "{fig}"
            );
            assert!(svg.contains("capdem test figures"), "{fig}");
        }
        // The map: one regime marker per condition with Δ.
        let map = read("fig_4_7.svg");
        assert_eq!(map.matches("<circle").count(), 5);
        assert!(map.contains("3 % border") && map.contains("minor deformation"));
        // The data behind Fig 4:5: 5 conditions × 2 quantities, after 3 header lines.
        let csv = read("fig_4_5.csv");
        assert_eq!(csv.lines().count(), 3 + 10);
        assert!(csv.contains("0,2,damage_ratio,0.1,0,0.1,0.1,2"), "{csv}");
        // Borders: 2 liquid contents × 3 levels after 3 header lines.
        let borders = read("regime_borders.csv");
        assert_eq!(borders.lines().count(), 3 + 6);
        // Wet 0.1 %: 0.5 % at 2 m/s, 4 % at 3 m/s → 3 % at 2 + 2.5/3.5 = 2.714 m/s.
        let md = read("regime_borders.md");
        assert!(md.contains("| 0.1 % | 2.714 m/s |"), "{md}");
        assert!(md.contains("not reached (max 4 % at 3 m/s)"), "{md}");
        // Thesis 0.1 %: 2.5 m/s 0.15 %, 3 m/s 1.4 %, 5.2 m/s 16.9 %:
        // 3 % at 3 + 2.2 · 1.6/15.5 = 3.227 m/s.
        assert!(md.contains("3.227 m/s"), "{md}");
        std::fs::remove_dir_all(out).unwrap();
    }

    #[test]
    fn no_runs_is_an_error() {
        let out = temp_dir("empty");
        assert!(matches!(
            write_figures(&[], &out, "x"),
            Err(FigureError::NoRuns)
        ));
    }
}
