//! VTK legacy ASCII PolyData for ParaView: one vertex per particle with point data
//! `id` (1-based, as the dump), `radius` \[m\], `velocity` [m/s], `force` \[N\], `fragment`
//! (0 noise, 1 residual agglomerate, ...), `wall` (1 if held by the wall).
//!
//! Format: "VTK File Formats", VTK User's Guide (Kitware), legacy `DATASET POLYDATA` with
//! `POINTS`, `VERTICES` and `POINT_DATA` as one `FIELD` of six arrays. Checked by hand with
//! VTK 9.7's vtkPolyDataReader (every array, value for value, against OVITO's read of the dump). In ParaView, show it with the "Point Gaussian"
//! representation and scale by `radius` to see spheres (or apply a Glyph filter).

use crate::io::atomic::write_atomic;
use crate::state::Particles;
use std::fmt::Write as _;
use std::path::Path;

/// Legacy VTK text of the particles. `fragment` (per particle) is written as 0 when `None`.
pub fn format_vtk(
    particles: &Particles,
    fragment: Option<&[u32]>,
    wall_contacts: &[u32],
    title: &str,
) -> String {
    let n = particles.len();
    let mut s = String::with_capacity(200 * n + 400);
    // The title line is at most 256 characters and one line.
    let title: String = title.replace(['\n', '\r'], " ").chars().take(255).collect();
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA"
    );
    let _ = writeln!(s, "POINTS {n} double");
    for x in &particles.position {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    // One cell of one vertex per particle: "1 i" per line, 2n integers in all.
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    // All arrays as one FIELD block: every VTK legacy reader loads all of them (with SCALARS and
    // VECTORS blocks, vtkPolyDataReader keeps only the first of each kind unless told otherwise).
    let _ = writeln!(s, "POINT_DATA {n}\nFIELD point_data 6");
    let _ = writeln!(s, "id 1 {n} int");
    for i in 0..n {
        let _ = writeln!(s, "{}", i + 1);
    }
    let _ = writeln!(s, "radius 1 {n} double");
    for r in &particles.radius {
        let _ = writeln!(s, "{r:e}");
    }
    for (name, v) in [
        ("velocity", &particles.velocity),
        ("force", &particles.force),
    ] {
        let _ = writeln!(s, "{name} 3 {n} double");
        for a in v {
            let _ = writeln!(s, "{:e} {:e} {:e}", a.x, a.y, a.z);
        }
    }
    let _ = writeln!(s, "fragment 1 {n} int");
    for i in 0..n {
        let _ = writeln!(s, "{}", fragment.map_or(0, |f| f[i]));
    }
    let mut wall = vec![0u8; n];
    for &i in wall_contacts {
        if let Some(w) = wall.get_mut(i as usize) {
            *w = 1;
        }
    }
    let _ = writeln!(s, "wall 1 {n} int");
    for w in wall {
        let _ = writeln!(s, "{w}");
    }
    s
}

/// Writes [`format_vtk`] atomically to `path` (conventionally `*.vtk`).
pub fn write_vtk(
    path: &Path,
    particles: &Particles,
    fragment: Option<&[u32]>,
    wall_contacts: &[u32],
    title: &str,
) -> std::io::Result<()> {
    write_atomic(
        path,
        format_vtk(particles, fragment, wall_contacts, title).as_bytes(),
    )
}
