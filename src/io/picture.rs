//! SVG picture of an agglomerate after impact, seen along the wall normal (looking onto the
//! wall) and across it (side view, the wall a line at the bottom), coloured by fragment, in the
//! manner of thesis Figs 4:1–4:4. Spheres are drawn to scale (equal axes), far ones first.
//!
//! Colours: the residual agglomerate (fragment 1) grey, other fragments from plotters' 99-colour
//! palette, DBSCAN noise (singles, pairs) black.

use crate::io::atomic::write_atomic;
use crate::state::{Particles, Vec3};
use plotters::prelude::*;
use std::path::Path;

/// What the picture shows.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureOptions {
    /// Wall normal, pointing into the scene (need not be unit length, must not be zero).
    pub wall_normal: Vec3,
    /// A point on the wall plane \[m\]; the side view draws the wall there. `None`: origin, no wall line.
    pub wall_point: Option<Vec3>,
    /// Title drawn above the two views.
    pub title: String,
    /// Picture width \[px\].
    pub width: u32,
    /// Picture height \[px\].
    pub height: u32,
}

impl Default for PictureOptions {
    fn default() -> Self {
        PictureOptions {
            wall_normal: Vec3::z(),
            wall_point: None,
            title: String::new(),
            width: 1400,
            height: 720,
        }
    }
}

/// Two unit vectors spanning the wall plane, with (e1, e2, n) right-handed.
pub fn wall_basis(normal: Vec3) -> Option<(Vec3, Vec3, Vec3)> {
    let len = normal.norm();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let n = normal / len;
    // Start from the axis least aligned with n, for a well-conditioned cross product.
    let a = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vec3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vec3::y()
    } else {
        Vec3::z()
    };
    // e1: that axis with its normal part removed (n = z gives e1 = x, e2 = y).
    let e1 = (a - a.dot(&n) * n).normalize();
    let e2 = n.cross(&e1);
    Some((e1, e2, n))
}

fn colour(label: u32) -> RGBColor {
    match label {
        0 => BLACK,
        1 => RGBColor(170, 170, 170),
        l => {
            let (r, g, b) = Palette99::pick(l as usize).rgb();
            RGBColor(r, g, b)
        }
    }
}

/// One panel: particles projected to (u, v), drawn in order of increasing depth.
struct Panel<'a> {
    caption: &'a str,
    u_label: &'a str,
    v_label: &'a str,
    u: Vec<f64>,
    v: Vec<f64>,
    depth: Vec<f64>,
    wall_at_v: Option<f64>,
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    radius: &[f64],
    fragment: &[u32],
) -> Result<(), String> {
    let n = radius.len();
    let e = |x: f64| x * 1e6; // m → µm on the axes
    let (mut ulo, mut uhi, mut vlo, mut vhi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for ((&u, &v), &r) in panel.u.iter().zip(&panel.v).zip(radius) {
        ulo = ulo.min(u - r);
        uhi = uhi.max(u + r);
        vlo = vlo.min(v - r);
        vhi = vhi.max(v + r);
    }
    if let Some(w) = panel.wall_at_v {
        vlo = vlo.min(w);
        vhi = vhi.max(w);
    }
    if n == 0 {
        (ulo, uhi, vlo, vhi) = (-1e-4, 1e-4, -1e-4, 1e-4);
    }
    // Equal scales: a square window of the larger span, 5 % margin.
    let span = (uhi - ulo).max(vhi - vlo).max(1e-9) * 1.05;
    let (uc, vc) = (0.5 * (ulo + uhi), 0.5 * (vlo + vhi));
    let (u0, u1) = (e(uc - span / 2.0), e(uc + span / 2.0));
    // With a wall, it sits at the bottom of the window (the scene lies on one side of it).
    let v_start = match panel.wall_at_v {
        Some(_) => vlo - 0.025 * span,
        None => vc - span / 2.0,
    };
    let (v0, v1) = (e(v_start), e(v_start + span));
    let mut chart = ChartBuilder::on(area)
        .caption(panel.caption, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(u0..u1, v0..v1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(panel.u_label)
        .y_desc(panel.v_label)
        .draw()
        .map_err(|e| e.to_string())?;
    let (px_w, px_h) = chart.plotting_area().dim_in_pixel();
    let px_per_m = px_w.min(px_h) as f64 / span;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| panel.depth[a].total_cmp(&panel.depth[b]));
    chart
        .draw_series(order.iter().map(|&i| {
            let r_px = (radius[i] * px_per_m).round().max(1.0) as i32;
            Circle::new(
                (e(panel.u[i]), e(panel.v[i])),
                r_px,
                ShapeStyle::from(&colour(fragment[i])).filled(),
            )
        }))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(order.iter().map(|&i| {
            let r_px = (radius[i] * px_per_m).round().max(1.0) as i32;
            Circle::new(
                (e(panel.u[i]), e(panel.v[i])),
                r_px,
                ShapeStyle::from(&BLACK.mix(0.35)).stroke_width(1),
            )
        }))
        .map_err(|e| e.to_string())?;
    if let Some(w) = panel.wall_at_v {
        chart
            .draw_series(LineSeries::new(
                [(u0, e(w)), (u1, e(w))],
                BLUE.stroke_width(3),
            ))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The SVG text of the two views. `fragment` holds one label per particle (see module doc).
pub fn render_svg(
    particles: &Particles,
    fragment: &[u32],
    opts: &PictureOptions,
) -> Result<String, String> {
    let n = particles.len();
    if fragment.len() != n {
        return Err(format!(
            "fragment labels: {} given for {n} particles",
            fragment.len()
        ));
    }
    let (e1, e2, nrm) = wall_basis(opts.wall_normal).ok_or_else(|| {
        format!(
            "invalid wall_normal: {:?} must be a finite non-zero vector",
            opts.wall_normal
        )
    })?;
    let origin = opts.wall_point.unwrap_or_else(Vec3::zeros);
    let rel: Vec<Vec3> = particles.position.iter().map(|x| x - origin).collect();
    let dot = |b: Vec3| rel.iter().map(|r| r.dot(&b)).collect::<Vec<f64>>();
    let top = Panel {
        caption: "along the wall normal (onto the wall)",
        u_label: "e1 [µm]",
        v_label: "e2 [µm]",
        u: dot(e1),
        v: dot(e2),
        // The viewer looks down −n from inside the scene: largest n·x is nearest, drawn last.
        depth: dot(nrm),
        wall_at_v: None,
    };
    let side = Panel {
        caption: "across the wall normal (side view)",
        u_label: "e1 [µm]",
        v_label: "height above wall [µm]",
        u: dot(e1),
        v: dot(nrm),
        // Viewer on the −e2 side looking along +e2: smallest e2 is nearest, drawn last.
        depth: dot(e2).into_iter().map(|d| -d).collect(),
        wall_at_v: opts.wall_point.map(|_| 0.0),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (opts.width, opts.height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = if opts.title.is_empty() {
            root
        } else {
            root.titled(&opts.title, ("sans-serif", 26))
                .map_err(|e| e.to_string())?
        };
        let (left, right) = root.split_horizontally(opts.width / 2);
        draw_panel(&left, &top, &particles.radius, fragment)?;
        draw_panel(&right, &side, &particles.radius, fragment)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Writes [`render_svg`] atomically to `path`.
pub fn write_svg(
    path: &Path,
    particles: &Particles,
    fragment: &[u32],
    opts: &PictureOptions,
) -> Result<(), String> {
    let svg = render_svg(particles, fragment, opts)?;
    write_atomic(path, svg.as_bytes()).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_basis_is_orthonormal_and_right_handed() {
        for n in [Vec3::z(), Vec3::new(1.0, 2.0, -3.0), Vec3::x() * 5.0] {
            let (e1, e2, u) = wall_basis(n).unwrap();
            // Orthonormality to f64 rounding of a few products.
            for (a, b, want) in [
                (e1, e1, 1.0),
                (e2, e2, 1.0),
                (e1, e2, 0.0),
                (e1, u, 0.0),
                (e2, u, 0.0),
            ] {
                assert!((a.dot(&b) - want).abs() < 1e-14);
            }
            assert!((e1.cross(&e2) - u).norm() < 1e-14);
        }
        assert!(wall_basis(Vec3::zeros()).is_none());
    }
}
