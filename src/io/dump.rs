//! LAMMPS/LIGGGHTS-style text dumps that OVITO reads, plus the analysis lists, and a reader.
//!
//! # Format (one frame; a file may hold several, one after another)
//! ```text
//! ITEM: TIMESTEP
//! 1000
//! ITEM: TIME                      (optional; simulated time [s], as LAMMPS `dump_modify time yes`)
//! 1e-7
//! ITEM: NUMBER OF ATOMS
//! 2
//! ITEM: BOX BOUNDS ff ff ff       (bounding box of the spheres [m])
//! xlo xhi
//! ylo yhi
//! zlo zhi
//! ITEM: CAPDEM                    (capdem metadata, `key value...` lines)
//! format 1
//! sections bonds initial_bonds    (the bond sections this frame must hold)
//! model dry                       (dry | wet; optional)
//! incident_kinetic_energy 1.5e-7  (Σ½mv² at impact start [J], for Δ; optional)
//! wall_normal 0 0 1               (unit normal of the wall, pointing into the scene; optional)
//! wall_point 0 0 0                (a point on the wall plane [m]; optional)
//! ITEM: NUMBER OF BONDS
//! 1
//! ITEM: BONDS id1 id2             (current bonds, by atom id; see crate::analysis for "bond")
//! 1 2
//! ITEM: NUMBER OF INITIAL BONDS
//! 1
//! ITEM: INITIAL BONDS id1 id2     (bonds at impact start)
//! 1 2
//! ITEM: ATOMS id type x y z radius mass vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz liquid fragment wall
//! 1 1 ...
//! ```
//! Units SI. `id` counts from 1 (LAMMPS), `type` is the material index + 1, `fragment` is the DBSCAN
//! label (0 noise, 1 the largest cluster = residual agglomerate, then by decreasing size), `wall` is 1
//! for a particle held by the wall, else 0. OVITO maps the standard column names to its Position,
//! Velocity, Force, Radius, Mass, Angular Velocity and Torque properties and keeps `liquid`, `fragment`,
//! `wall` as user properties; it skips the extra `ITEM:` sections (OVITO's LAMMPSTextDumpImporter
//! ignores unknown ITEM sections). `ITEM: ATOMS` comes last in a frame, as in LAMMPS, because
//! OVITO detects a multi-frame file by an `ITEM: TIMESTEP` right after the atoms. Checked by hand
//! with OVITO 3.17's Python module: all columns, the timestep, the time and both frames of a
//! two-frame file are read.
//!
//! # Truncation
//! Every part is counted or declared, so a cut file is refused, never read short: the atoms by
//! `NUMBER OF ATOMS` (they come last), the bond lists by their `NUMBER OF` lines and by `sections`,
//! and a cut inside the last line by the missing final newline.
//!
//! Floats are written in Rust's shortest round-trip form, so write → read is bit-identical.
//! The reader accepts any column order, and dumps from LAMMPS/LIGGGHTS (`dump custom`) as long as
//! `id x y z radius mass` are present; columns it does not know are ignored.

use crate::analysis::{AnalysisInput, BondKind};
use crate::io::atomic::write_atomic;
use crate::state::{Particles, Vec3};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Version written in the `format` key of `ITEM: CAPDEM`.
pub const DUMP_FORMAT_VERSION: u32 = 1;

/// Why a dump could not be read.
#[derive(Debug, Error)]
pub enum DumpError {
    /// The file could not be read.
    #[error("cannot read dump {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A line that is not what the format needs there.
    #[error("dump line {line}: {message}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// No `ITEM: TIMESTEP` at all.
    #[error("dump has no frame: expected 'ITEM: TIMESTEP'")]
    Empty,
}

/// Metadata of the `ITEM: CAPDEM` section.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DumpMeta {
    /// Dry or wet bond laws for the analysis.
    pub model: Option<BondKind>,
    /// Σ½mv² at impact start \[J\].
    pub incident_kinetic_energy: Option<f64>,
    /// Unit wall normal, pointing into the scene.
    pub wall_normal: Option<Vec3>,
    /// A point of the wall plane \[m\].
    pub wall_point: Option<Vec3>,
}

/// One frame of a dump, owned (what the reader returns).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DumpFrame {
    /// Step number (`ITEM: TIMESTEP`).
    pub timestep: u64,
    /// Simulated time \[s\].
    pub time: Option<f64>,
    /// Atom ids, sorted ascending; particle `i` has id `ids[i]`.
    pub ids: Vec<u64>,
    /// The particles, in id order.
    pub particles: Particles,
    /// Fragment labels as written (informational; the analysis recomputes them).
    pub fragment: Option<Vec<u32>>,
    /// Particles held by the wall (0-based); `None` when the dump has no `wall` column.
    pub wall_contacts: Option<Vec<u32>>,
    /// Current bonds (0-based); `None` when the dump has no `ITEM: BONDS`.
    pub bonds: Option<Vec<(u32, u32)>>,
    /// Bonds at impact start (0-based); `None` when the dump has no `ITEM: INITIAL BONDS`.
    pub initial_bonds: Option<Vec<(u32, u32)>>,
    /// The `ITEM: CAPDEM` section.
    pub meta: DumpMeta,
}

impl DumpFrame {
    /// The analysis view of this frame; missing lists are taken as empty.
    pub fn as_input(&self) -> AnalysisInput<'_> {
        AnalysisInput {
            particles: &self.particles,
            bonds: self.bonds.as_deref().unwrap_or(&[]),
            initial_bonds: self.initial_bonds.as_deref().unwrap_or(&[]),
            wall_contacts: self.wall_contacts.as_deref().unwrap_or(&[]),
            incident_kinetic_energy: self.meta.incident_kinetic_energy,
        }
    }

    /// A borrowed view for writing this frame back.
    pub fn view(&self) -> DumpView<'_> {
        DumpView {
            timestep: self.timestep,
            time: self.time,
            particles: &self.particles,
            fragment: self.fragment.as_deref(),
            wall_contacts: self.wall_contacts.as_deref().unwrap_or(&[]),
            bonds: self.bonds.as_deref().unwrap_or(&[]),
            initial_bonds: self.initial_bonds.as_deref().unwrap_or(&[]),
            meta: &self.meta,
        }
    }
}

/// What the writer needs, borrowed (the engine builds one without copying its state).
/// Particle `i` is written with id `i + 1`.
#[derive(Debug, Clone, Copy)]
pub struct DumpView<'a> {
    /// Step number.
    pub timestep: u64,
    /// Simulated time \[s\], if known.
    pub time: Option<f64>,
    /// The particles.
    pub particles: &'a Particles,
    /// Fragment label per particle; written as 0 when `None`.
    pub fragment: Option<&'a [u32]>,
    /// Particles held by the wall (0-based).
    pub wall_contacts: &'a [u32],
    /// Current bonds (0-based).
    pub bonds: &'a [(u32, u32)],
    /// Bonds at impact start (0-based).
    pub initial_bonds: &'a [(u32, u32)],
    /// The `ITEM: CAPDEM` section.
    pub meta: &'a DumpMeta,
}

const ATOM_COLUMNS: &str = "id type x y z radius mass vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz liquid fragment wall";

/// The dump text of one frame.
pub fn format_dump(v: &DumpView) -> String {
    let p = v.particles;
    let n = p.len();
    let mut s = String::with_capacity(300 * n + 200);
    let _ = writeln!(s, "ITEM: TIMESTEP\n{}", v.timestep);
    if let Some(t) = v.time {
        let _ = writeln!(s, "ITEM: TIME\n{t:e}");
    }
    let _ = writeln!(s, "ITEM: NUMBER OF ATOMS\n{n}");
    let _ = writeln!(s, "ITEM: BOX BOUNDS ff ff ff");
    for k in 0..3 {
        let lo = (0..n)
            .map(|i| p.position[i][k] - p.radius[i])
            .fold(f64::INFINITY, f64::min);
        let hi = (0..n)
            .map(|i| p.position[i][k] + p.radius[i])
            .fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if n == 0 { (0.0, 0.0) } else { (lo, hi) };
        let _ = writeln!(s, "{lo:e} {hi:e}");
    }
    let _ = writeln!(
        s,
        "ITEM: CAPDEM\nformat {DUMP_FORMAT_VERSION}\nsections bonds initial_bonds"
    );
    let m = v.meta;
    if let Some(k) = m.model {
        let _ = writeln!(s, "model {k}");
    }
    if let Some(e) = m.incident_kinetic_energy {
        let _ = writeln!(s, "incident_kinetic_energy {e:e}");
    }
    for (key, vec) in [("wall_normal", m.wall_normal), ("wall_point", m.wall_point)] {
        if let Some(a) = vec {
            let _ = writeln!(s, "{key} {:e} {:e} {:e}", a.x, a.y, a.z);
        }
    }
    for (title, list) in [("BONDS", v.bonds), ("INITIAL BONDS", v.initial_bonds)] {
        let _ = writeln!(s, "ITEM: NUMBER OF {title}\n{}", list.len());
        let _ = writeln!(s, "ITEM: {title} id1 id2");
        for &(a, b) in list {
            let _ = writeln!(s, "{} {}", a + 1, b + 1);
        }
    }
    let mut wall = vec![false; n];
    for &i in v.wall_contacts {
        if let Some(w) = wall.get_mut(i as usize) {
            *w = true;
        }
    }
    let _ = writeln!(s, "ITEM: ATOMS {ATOM_COLUMNS}");
    for i in 0..n {
        let (x, u, f, w, t) = (
            p.position[i],
            p.velocity[i],
            p.force[i],
            p.angular_velocity[i],
            p.torque[i],
        );
        let _ = writeln!(
            s,
            "{} {} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {} {}",
            i + 1,
            p.material[i] as u32 + 1,
            x.x,
            x.y,
            x.z,
            p.radius[i],
            p.mass[i],
            u.x,
            u.y,
            u.z,
            f.x,
            f.y,
            f.z,
            w.x,
            w.y,
            w.z,
            t.x,
            t.y,
            t.z,
            p.liquid[i],
            v.fragment.map_or(0, |fr| fr[i]),
            wall[i] as u8
        );
    }
    s
}

/// Writes one frame atomically to `path`.
pub fn write_dump(path: &Path, v: &DumpView) -> std::io::Result<()> {
    write_atomic(path, format_dump(v).as_bytes())
}

/// Reads every frame of the dump at `path`.
pub fn read_dump_frames(path: &Path) -> Result<Vec<DumpFrame>, DumpError> {
    let text = std::fs::read_to_string(path).map_err(|source| DumpError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_dump(&text)
}

/// Reads the last frame of the dump at `path`.
pub fn read_dump(path: &Path) -> Result<DumpFrame, DumpError> {
    read_dump_frames(path)?.pop().ok_or(DumpError::Empty)
}

/// Line cursor with 1-based line numbers for messages.
struct Lines<'a> {
    lines: Vec<&'a str>,
    next: usize,
}

impl<'a> Lines<'a> {
    fn peek(&self) -> Option<&'a str> {
        self.lines.get(self.next).copied()
    }
    /// Room to reserve for a header's count of one-line entries: never more than the lines
    /// left in the file (issue 18: a NUMBER OF ATOMS of 2^64 - 1 or 1e12 aborted on
    /// allocation). A count beyond them ends in the "file ends early" error of [`Self::take`].
    fn capacity_for(&self, count: usize) -> usize {
        count.min(self.lines.len() - self.next)
    }

    /// Next line, or a clear "file ends" error saying what was expected.
    fn take(&mut self, expected: &str) -> Result<(usize, &'a str), DumpError> {
        match self.lines.get(self.next) {
            Some(l) => {
                self.next += 1;
                Ok((self.next, l))
            }
            None => Err(DumpError::Parse {
                line: self.lines.len() + 1,
                message: format!("file ends early (truncated?): expected {expected}"),
            }),
        }
    }
}

fn err(line: usize, message: impl Into<String>) -> DumpError {
    DumpError::Parse {
        line,
        message: message.into(),
    }
}

fn parse_num<T: std::str::FromStr>(line: usize, what: &str, s: &str) -> Result<T, DumpError> {
    s.trim()
        .parse()
        .map_err(|_| err(line, format!("{what}: cannot parse '{}'", s.trim())))
}

/// Parses dump text into frames.
pub fn parse_dump(text: &str) -> Result<Vec<DumpFrame>, DumpError> {
    if !text.is_empty() && !text.ends_with('\n') {
        return Err(err(
            text.lines().count(),
            "last line has no final newline: the file is cut inside a line (truncated?)",
        ));
    }
    let mut c = Lines {
        lines: text.lines().collect(),
        next: 0,
    };
    let mut frames = Vec::new();
    loop {
        // Skip blank lines between frames.
        while c.peek().is_some_and(|l| l.trim().is_empty()) {
            c.next += 1;
        }
        match c.peek() {
            None => break,
            Some(l) if l.trim() == "ITEM: TIMESTEP" => frames.push(parse_frame(&mut c)?),
            Some(l) => {
                return Err(err(
                    c.next + 1,
                    format!("expected 'ITEM: TIMESTEP', found '{}'", l.trim()),
                ));
            }
        }
    }
    if frames.is_empty() {
        return Err(DumpError::Empty);
    }
    Ok(frames)
}

/// Column indices of the ATOMS header.
struct Columns(HashMap<String, usize>);

impl Columns {
    fn get(&self, name: &str) -> Option<usize> {
        self.0.get(name).copied()
    }
    fn vec3(&self, a: &str, b: &str, c: &str) -> Option<[usize; 3]> {
        Some([self.get(a)?, self.get(b)?, self.get(c)?])
    }
}

/// A bond list as read: atom-id pairs with their line numbers, resolved once the atoms are known.
type RawPairs = Vec<(u64, u64, usize)>;

fn parse_pairs(
    c: &mut Lines,
    header_line: usize,
    count: usize,
    title: &str,
) -> Result<RawPairs, DumpError> {
    let mut out = Vec::with_capacity(c.capacity_for(count));
    for k in 0..count {
        let (ln, l) = c.take(&format!(
            "{title} entry {} of {count} (header on line {header_line})",
            k + 1
        ))?;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() < 2 || f[0].starts_with("ITEM:") {
            return Err(err(
                ln,
                format!(
                    "{title}: expected 'id1 id2' (entry {} of {count}), found '{}'",
                    k + 1,
                    l.trim()
                ),
            ));
        }
        let id = |s: &str| parse_num::<u64>(ln, &format!("{title} atom id"), s);
        out.push((id(f[0])?, id(f[1])?, ln));
    }
    Ok(out)
}

/// Atom ids → particle indices.
fn resolve_pairs(
    raw: RawPairs,
    title: &str,
    index_of: &HashMap<u64, u32>,
) -> Result<Vec<(u32, u32)>, DumpError> {
    raw.into_iter()
        .map(|(a, b, ln)| {
            let index = |id: u64| {
                index_of
                    .get(&id)
                    .copied()
                    .ok_or_else(|| err(ln, format!("{title}: atom id {id} is not in ITEM: ATOMS")))
            };
            Ok((index(a)?, index(b)?))
        })
        .collect()
}

fn parse_frame(c: &mut Lines) -> Result<DumpFrame, DumpError> {
    c.take("ITEM: TIMESTEP")?;
    let (ln, l) = c.take("the timestep number")?;
    let mut frame = DumpFrame {
        timestep: parse_num(ln, "timestep", l)?,
        ..Default::default()
    };
    let mut count: Option<usize> = None;
    let mut bonds_count: HashMap<&str, (usize, usize)> = HashMap::new();
    let mut raw_bonds: Option<RawPairs> = None;
    let mut raw_initial: Option<RawPairs> = None;
    let mut have_atoms = false;
    let mut sections: Vec<String> = Vec::new();
    while let Some(line) = c.peek() {
        let t = line.trim();
        if t == "ITEM: TIMESTEP" {
            break; // next frame
        }
        if t.is_empty() {
            c.next += 1;
            continue;
        }
        let (ln, _) = c.take("an ITEM line")?;
        let Some(item) = t.strip_prefix("ITEM:").map(str::trim) else {
            return Err(err(ln, format!("expected an 'ITEM:' line, found '{t}'")));
        };
        if item == "TIME" {
            let (l2, v) = c.take("the simulated time")?;
            frame.time = Some(parse_num(l2, "time", v)?);
        } else if item == "NUMBER OF ATOMS" {
            let (l2, v) = c.take("the number of atoms")?;
            count = Some(parse_num(l2, "number of atoms", v)?);
        } else if item.starts_with("BOX BOUNDS") {
            for axis in ["x", "y", "z"] {
                c.take(&format!("the {axis} box bounds"))?;
            }
        } else if let Some(cols) = item.strip_prefix("ATOMS") {
            let n = count.ok_or_else(|| err(ln, "ITEM: ATOMS before ITEM: NUMBER OF ATOMS"))?;
            parse_atoms(c, ln, n, cols, &mut frame)?;
            have_atoms = true;
        } else if item == "CAPDEM" {
            parse_meta(c, &mut frame.meta, &mut sections)?;
        } else if let Some(title) = ["BONDS", "INITIAL BONDS"]
            .into_iter()
            .find(|t| item == format!("NUMBER OF {t}"))
        {
            let (l2, v) = c.take(&format!("the number of {}", title.to_lowercase()))?;
            bonds_count.insert(
                title,
                (parse_num(l2, &format!("number of {title}"), v)?, l2),
            );
        } else if let Some(title) = ["BONDS", "INITIAL BONDS"]
            .into_iter()
            .find(|t| item.starts_with(&format!("{t} ")) || item == *t)
        {
            let (k, _) = *bonds_count
                .get(title)
                .ok_or_else(|| err(ln, format!("ITEM: {title} without ITEM: NUMBER OF {title}")))?;
            let pairs = parse_pairs(c, ln, k, title)?;
            if title == "BONDS" {
                raw_bonds = Some(pairs);
            } else {
                raw_initial = Some(pairs);
            }
        } else {
            // Unknown section (as OVITO does): skip to the next ITEM line.
            while c
                .peek()
                .is_some_and(|l| !l.trim_start().starts_with("ITEM:"))
            {
                c.next += 1;
            }
        }
    }
    if !have_atoms {
        return Err(err(
            c.next + 1,
            "frame has no ITEM: ATOMS section (truncated?)",
        ));
    }
    let index_of: HashMap<u64, u32> = frame
        .ids
        .iter()
        .enumerate()
        .map(|(i, &id)| (id, i as u32))
        .collect();
    frame.bonds = raw_bonds
        .map(|r| resolve_pairs(r, "BONDS", &index_of))
        .transpose()?;
    frame.initial_bonds = raw_initial
        .map(|r| resolve_pairs(r, "INITIAL BONDS", &index_of))
        .transpose()?;
    for name in &sections {
        let (title, present) = match name.as_str() {
            "bonds" => ("BONDS", frame.bonds.is_some()),
            "initial_bonds" => ("INITIAL BONDS", frame.initial_bonds.is_some()),
            other => {
                return Err(err(
                    c.next,
                    format!(
                        "ITEM: CAPDEM declares unknown section '{other}' (known: bonds initial_bonds)"
                    ),
                ));
            }
        };
        if !present {
            return Err(err(
                c.next + 1,
                format!("frame declares ITEM: {title} but the file ends without it (truncated?)"),
            ));
        }
    }
    for (title, (_, l2)) in &bonds_count {
        let missing = match *title {
            "BONDS" => frame.bonds.is_none(),
            _ => frame.initial_bonds.is_none(),
        };
        if missing {
            return Err(err(
                *l2,
                format!("ITEM: NUMBER OF {title} without its ITEM: {title} list (truncated?)"),
            ));
        }
    }
    Ok(frame)
}

/// Reads `ITEM: CAPDEM`; `sections` receives the declared sections after the atoms.
fn parse_meta(
    c: &mut Lines,
    meta: &mut DumpMeta,
    sections: &mut Vec<String>,
) -> Result<(), DumpError> {
    while c
        .peek()
        .is_some_and(|l| !l.trim_start().starts_with("ITEM:"))
    {
        let (ln, l) = c.take("a metadata line")?;
        let f: Vec<&str> = l.split_whitespace().collect();
        let Some((&key, vals)) = f.split_first() else {
            continue;
        };
        let vec3 = |vals: &[&str]| -> Result<Vec3, DumpError> {
            if vals.len() != 3 {
                return Err(err(
                    ln,
                    format!("{key}: expected 3 numbers, found {}", vals.len()),
                ));
            }
            Ok(Vec3::new(
                parse_num(ln, key, vals[0])?,
                parse_num(ln, key, vals[1])?,
                parse_num(ln, key, vals[2])?,
            ))
        };
        match key {
            "format" => {
                let v: u32 = parse_num(ln, "format", vals.first().unwrap_or(&""))?;
                if v != DUMP_FORMAT_VERSION {
                    return Err(err(
                        ln,
                        format!(
                            "format {v} is not supported (this capdem reads {DUMP_FORMAT_VERSION})"
                        ),
                    ));
                }
            }
            "model" => {
                meta.model = Some(
                    vals.first()
                        .unwrap_or(&"")
                        .parse()
                        .map_err(|e: crate::error::InputError| err(ln, e.to_string()))?,
                );
            }
            "incident_kinetic_energy" => {
                meta.incident_kinetic_energy =
                    Some(parse_num(ln, key, vals.first().unwrap_or(&""))?);
            }
            "sections" => *sections = vals.iter().map(|v| v.to_string()).collect(),
            "wall_normal" => meta.wall_normal = Some(vec3(vals)?),
            "wall_point" => meta.wall_point = Some(vec3(vals)?),
            _ => {} // unknown keys: forward compatibility
        }
    }
    Ok(())
}

fn parse_atoms(
    c: &mut Lines,
    header_line: usize,
    n: usize,
    cols: &str,
    frame: &mut DumpFrame,
) -> Result<(), DumpError> {
    let names: Vec<&str> = cols.split_whitespace().collect();
    let col = Columns(
        names
            .iter()
            .enumerate()
            .map(|(i, s)| (s.to_string(), i))
            .collect(),
    );
    let need = |name: &str| {
        col.get(name).ok_or_else(|| {
            err(
                header_line,
                format!(
                    "ITEM: ATOMS lacks the required column '{name}' (needs id x y z radius mass)"
                ),
            )
        })
    };
    let (c_id, c_r, c_m) = (need("id")?, need("radius")?, need("mass")?);
    let c_x = [need("x")?, need("y")?, need("z")?];
    let c_v = col.vec3("vx", "vy", "vz");
    let c_f = col.vec3("fx", "fy", "fz");
    let c_w = col.vec3("omegax", "omegay", "omegaz");
    let c_t = col.vec3("tqx", "tqy", "tqz");
    let (c_type, c_liq, c_frag, c_wall) = (
        col.get("type"),
        col.get("liquid"),
        col.get("fragment"),
        col.get("wall"),
    );

    struct Row {
        id: u64,
        x: Vec3,
        v: Vec3,
        f: Vec3,
        w: Vec3,
        t: Vec3,
        r: f64,
        m: f64,
        material: u16,
        liquid: f64,
        fragment: u32,
        wall: bool,
    }
    let mut rows = Vec::with_capacity(c.capacity_for(n));
    for k in 0..n {
        let (ln, l) = c.take(&format!(
            "atom {} of {n} (ITEM: ATOMS on line {header_line})",
            k + 1
        ))?;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.first().is_some_and(|s| s.starts_with("ITEM:")) || f.len() != names.len() {
            return Err(err(
                ln,
                format!(
                    "atom {} of {n}: expected {} columns ({}), found {} (truncated?)",
                    k + 1,
                    names.len(),
                    names.join(" "),
                    f.len()
                ),
            ));
        }
        let num = |i: usize| parse_num::<f64>(ln, names[i], f[i]);
        let v3 = |ix: Option<[usize; 3]>| -> Result<Vec3, DumpError> {
            match ix {
                Some([a, b, cc]) => Ok(Vec3::new(num(a)?, num(b)?, num(cc)?)),
                None => Ok(Vec3::zeros()),
            }
        };
        let material = match c_type {
            Some(i) => {
                let t: u32 = parse_num(ln, "type", f[i])?;
                if t == 0 || t > u16::MAX as u32 + 1 {
                    return Err(err(
                        ln,
                        format!("type {t} is outside the valid range 1..=65536"),
                    ));
                }
                (t - 1) as u16
            }
            None => 0,
        };
        rows.push(Row {
            id: parse_num(ln, "id", f[c_id])?,
            x: v3(Some(c_x))?,
            v: v3(c_v)?,
            f: v3(c_f)?,
            w: v3(c_w)?,
            t: v3(c_t)?,
            r: num(c_r)?,
            m: num(c_m)?,
            material,
            liquid: c_liq.map_or(Ok(0.0), num)?,
            fragment: c_frag.map_or(Ok(0), |i| parse_num(ln, "fragment", f[i]))?,
            wall: match c_wall {
                Some(i) => match f[i] {
                    "0" => false,
                    "1" => true,
                    other => return Err(err(ln, format!("wall: '{other}' is neither 0 nor 1"))),
                },
                None => false,
            },
        });
    }
    rows.sort_by_key(|r| r.id);
    if let Some(w) = rows.windows(2).find(|w| w[0].id == w[1].id) {
        return Err(err(
            header_line,
            format!("atom id {} appears twice", w[0].id),
        ));
    }
    let p = &mut frame.particles;
    *p = Particles::default();
    let mut fragment = Vec::with_capacity(n);
    let mut wall = Vec::new();
    frame.ids.clear();
    for (i, r) in rows.into_iter().enumerate() {
        frame.ids.push(r.id);
        p.position.push(r.x);
        p.velocity.push(r.v);
        p.angular_velocity.push(r.w);
        p.force.push(r.f);
        p.torque.push(r.t);
        p.radius.push(r.r);
        p.mass.push(r.m);
        p.material.push(r.material);
        p.liquid.push(r.liquid);
        fragment.push(r.fragment);
        if r.wall {
            wall.push(i as u32);
        }
    }
    frame.fragment = c_frag.map(|_| fragment);
    frame.wall_contacts = c_wall.map(|_| wall);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn foreign_column_order_and_unknown_sections_are_read() {
        // A LIGGGHTS-like dump: other column order, extra column, unknown section, no capdem parts.
        let text = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n\
ITEM: ATOMS x y z id mass radius c_foo\n0.5 0 0 7 2.0 0.1 9\n0 0 0 3 1.0 0.1 9\n\
ITEM: UNKNOWN STUFF\nwhatever\n";
        let f = parse_dump(text).unwrap().pop().unwrap();
        assert_eq!(f.ids, vec![3, 7]);
        assert_eq!(f.particles.mass, vec![1.0, 2.0]);
        assert_eq!(f.particles.position[1], Vec3::new(0.5, 0.0, 0.0));
        assert!(f.bonds.is_none() && f.wall_contacts.is_none());
    }
}
