//! A capillary law built on the exact Young–Laplace solution: a table computed once by
//! [`super::young_laplace`] and interpolated, callable by the DEM engine in place of
//! Rabinovich's closed form (issue 3).
//!
//! # Variables
//! All lengths are scaled by the pair's capillary radius R (eq 45; 2 R_i for a wall), which
//! makes the plate the continuous limit κ → 0 of the size ratio κ = R_small/R_large:
//! - V* = V/R³ (axis in ln V*), θ the contact angle (same on both solids), κ ∈ [0, 1];
//! - the separation enters as s = S/S_c ∈ [0, 1], the fraction of the exact rupture distance,
//!   so every table row ends at rupture whatever V*, θ, κ;
//! - tabulated are S_c/R divided by Lian's (1 + θ/2) V*^{1/3} (eq 51), and the force divided by
//!   Rabinovich's eq 43 with the same R. Both ratios are smooth and O(1), which is what makes a
//!   coarse grid accurate; the exact values are recovered by multiplying back.
//!
//! Interpolation is tensor-product cubic Lagrange on the four nearest nodes of each axis
//! (third order; 4⁴ = 256 nodes per force). Outside the grid the inputs are clamped to its
//! edges; [`CapillaryTable::check_domain`] tells a caller whether that happened.

use std::f64::consts::PI;
use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::closed_form::{capillary_radius, rabinovich_sphere_sphere};
use super::young_laplace::{self, BridgeError, BridgeSpec, SolverOptions};
use crate::error::InputError;

/// Largest ratio a table entry may hold. Basis: the ratios to the closed forms are O(1) by
/// construction (module doc); the shipped table spans 0.29–1.33 (force) and 0.70–1.14
/// (rupture); 10 leaves a factor 7.5.
pub const MAX_TABLE_RATIO: f64 = 10.0;

/// Why a table file was refused.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The file could not be read.
    #[error("cannot read capillary table {path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file is not a table's JSON.
    #[error("capillary table {path} is not a table's JSON: {message}")]
    Json {
        /// The file.
        path: std::path::PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The JSON decoded, but its grid or values are inconsistent or out of range.
    #[error("capillary table {path}: {source}")]
    Invalid {
        /// The file.
        path: std::path::PathBuf,
        /// What was refused.
        source: InputError,
    },
}

/// The grid of a table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableGrid {
    /// ln V* nodes.
    pub ln_volume: Vec<f64>,
    /// S/S_c nodes in [0, 1].
    pub separation_fraction: Vec<f64>,
    /// Contact-angle nodes \[rad\].
    pub contact_angle: Vec<f64>,
    /// Size-ratio nodes κ = R_small/R_large in [0, 1] (0: plate).
    pub size_ratio: Vec<f64>,
}

impl TableGrid {
    /// The default grid: V* 1e-6 … 0.2 (15 nodes), s 15 nodes clustered at contact,
    /// θ 0°…50° every 10°, κ ∈ {0, 0.1, 0.25, 0.5, 0.75, 1}.
    pub fn standard() -> Self {
        let (lo, hi, n) = ((1e-6f64).ln(), (0.2f64).ln(), 15);
        TableGrid {
            ln_volume: (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect(),
            separation_fraction: vec![
                0.0, 0.01, 0.03, 0.06, 0.1, 0.15, 0.22, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0,
            ],
            contact_angle: (0..6).map(|i| (10.0 * i as f64).to_radians()).collect(),
            size_ratio: vec![0.0, 0.1, 0.25, 0.5, 0.75, 1.0],
        }
    }

    fn dims(&self) -> [usize; 4] {
        [
            self.ln_volume.len(),
            self.separation_fraction.len(),
            self.contact_angle.len(),
            self.size_ratio.len(),
        ]
    }
}

/// The tabulated exact law (see the module doc for the variables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CapillaryTable {
    /// The nodes of the four variables.
    pub grid: TableGrid,
    /// Solver settings the table was built with.
    pub tolerance: f64,
    /// (S_c/R) / ((1 + θ/2) V*^{1/3}), index [v][θ][κ]; NaN (null in JSON) where no neck
    /// bridge exists.
    #[serde(with = "nan_as_null")]
    rupture_ratio: Vec<f64>,
    /// F_exact / F_eq43, index [v][s][θ][κ]; NaN where no neck bridge exists.
    #[serde(with = "nan_as_null")]
    force_ratio: Vec<f64>,
    /// Separation nodes in the fold coordinate w (derived, not stored).
    #[serde(skip)]
    w_nodes: Vec<f64>,
}

/// JSON has no NaN: missing nodes are written as null.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            v.iter()
                .map(|x| if x.is_finite() { Some(*x) } else { None }),
        )
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}

/// Radii (small sphere, large sphere or None) with capillary radius 1 for size ratio κ.
fn unit_pair(kappa: f64) -> (f64, Option<f64>) {
    let r_small = (1.0 + kappa) / 2.0;
    if kappa == 0.0 {
        (0.5, None)
    } else {
        (r_small, Some(r_small / kappa))
    }
}

/// Lian's rupture scale (1 + θ/2) V*^{1/3} (eq 51).
fn lian_scale(v_star: f64, theta: f64) -> f64 {
    (1.0 + 0.5 * theta) * v_star.cbrt()
}

/// Rabinovich eq 43 in units of 2πγR with R = 1.
fn eq43_unit(v_star: f64, s: f64, theta: f64) -> f64 {
    rabinovich_sphere_sphere(1.0, v_star, s, theta, 1.0) / (2.0 * PI)
}

/// Cubic (the 4 nodes nearest to x) or, with `cubic` false, linear (2 nodes) Lagrange
/// weights; x is clamped to the grid.
fn weights_of_order(nodes: &[f64], x: f64, cubic: bool) -> (usize, [f64; 4], usize) {
    let n = nodes.len();
    let x = x.clamp(nodes[0], nodes[n - 1]);
    if n < 4 || !cubic {
        // Linear between the two bracketing nodes.
        let i = nodes.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
        let w = if n == 1 {
            0.0
        } else {
            (x - nodes[i]) / (nodes[i + 1] - nodes[i])
        };
        return (i, [1.0 - w, w, 0.0, 0.0], n.min(2));
    }
    let i = nodes.partition_point(|&v| v <= x).clamp(2, n - 2) - 2;
    let xs = &nodes[i..i + 4];
    let mut w = [0.0; 4];
    for (a, wa) in w.iter_mut().enumerate() {
        let mut p = 1.0;
        for b in 0..4 {
            if b != a {
                p *= (x - xs[b]) / (xs[a] - xs[b]);
            }
        }
        *wa = p;
    }
    (i, w, 4)
}

impl CapillaryTable {
    /// Builds the table with the exact solver (in parallel). Fails on the first node the
    /// solver cannot do; the grid must stay inside the solver's domain.
    pub fn build(grid: TableGrid, opts: SolverOptions) -> Result<Self, BridgeError> {
        let [nv, ns, nt, nk] = grid.dims();
        let cells: Vec<(usize, usize, usize)> = (0..nv)
            .flat_map(|iv| (0..nt).flat_map(move |it| (0..nk).map(move |ik| (iv, it, ik))))
            .collect();
        let rows: Vec<Result<(f64, Vec<f64>), BridgeError>> = cells
            .par_iter()
            .map(|&(iv, it, ik)| {
                let v_star = grid.ln_volume[iv].exp();
                let theta = grid.contact_angle[it];
                let (r1, r2) = unit_pair(grid.size_ratio[ik]);
                let spec = BridgeSpec::new(r1, r2, v_star, 0.0, theta, 1.0);
                // A node where no neck bridge exists (the solver's typed NoBridge or
                // BeyondRupture) is stored as NaN; queries there fall back to the closed form.
                let rupture = match young_laplace::rupture(&spec, opts) {
                    Ok(r) => r,
                    Err(BridgeError::NoBridge { .. }) => return Ok((f64::NAN, vec![f64::NAN; ns])),
                    Err(e) => return Err(e),
                };
                let mut forces = Vec::with_capacity(ns);
                for &frac in &grid.separation_fraction {
                    let s = frac * rupture.distance;
                    let f = if frac >= 1.0 {
                        Ok(rupture.force)
                    } else {
                        young_laplace::solve(
                            &BridgeSpec {
                                separation: s,
                                ..spec
                            },
                            opts,
                        )
                        .map(|b| b.force)
                    };
                    let f = match f {
                        Ok(f) => f,
                        Err(BridgeError::NoBridge { .. }) => f64::NAN,
                        Err(e) => return Err(e),
                    };
                    forces.push(f / (2.0 * PI) / eq43_unit(v_star, s, theta));
                }
                Ok((rupture.distance / lian_scale(v_star, theta), forces))
            })
            .collect();
        let mut rupture_ratio = vec![0.0; nv * nt * nk];
        let mut force_ratio = vec![0.0; nv * ns * nt * nk];
        for (&(iv, it, ik), row) in cells.iter().zip(rows) {
            let (rr, forces) = row?;
            rupture_ratio[(iv * nt + it) * nk + ik] = rr;
            for (is, f) in forces.into_iter().enumerate() {
                force_ratio[((iv * ns + is) * nt + it) * nk + ik] = f;
            }
        }
        Ok(CapillaryTable {
            grid,
            tolerance: opts.tolerance,
            rupture_ratio,
            force_ratio,
            w_nodes: Vec::new(),
        }
        .with_derived())
    }

    /// The table shipped with capdem (paper/young_laplace/capillary_table.json, standard grid,
    /// solver tolerance 1e-10), parsed once on first use. Regenerate it with
    /// `capdem bridge table`.
    pub fn builtin() -> &'static CapillaryTable {
        static TABLE: std::sync::OnceLock<CapillaryTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            let text = include_str!("../../paper/young_laplace/capillary_table.json");
            let table: CapillaryTable =
                serde_json::from_str(text).expect("the shipped capillary table is valid JSON");
            table.with_derived()
        })
    }

    /// Reads a table written by [`Self::save`] and checks it ([`Self::validate`]).
    pub fn load(path: &Path) -> Result<Self, TableError> {
        let text = std::fs::read_to_string(path).map_err(|source| TableError::Io {
            path: path.into(),
            source,
        })?;
        let table: Self = serde_json::from_str(&text).map_err(|e| TableError::Json {
            path: path.into(),
            message: e.to_string(),
        })?;
        table.validate().map_err(|source| TableError::Invalid {
            path: path.into(),
            source,
        })?;
        Ok(table.with_derived())
    }

    /// Checks a decoded table (issue 18: an edited table panicked, or was accepted with 1e308
    /// or negative entries): every axis non-empty, finite and strictly increasing, fractions
    /// and size ratios in [0, 1], angles in [0, π/2); array lengths the product of the axes;
    /// every ratio NaN (no bridge) or in (0, [`MAX_TABLE_RATIO`]] (an attractive force and a
    /// positive rupture distance).
    pub fn validate(&self) -> Result<(), InputError> {
        let g = &self.grid;
        for (name, nodes, lo, hi) in [
            ("grid.ln_volume", &g.ln_volume, f64::MIN, f64::MAX),
            ("grid.separation_fraction", &g.separation_fraction, 0.0, 1.0),
            ("grid.contact_angle", &g.contact_angle, 0.0, 0.5 * PI),
            ("grid.size_ratio", &g.size_ratio, 0.0, 1.0),
        ] {
            if nodes.is_empty() {
                return Err(InputError::Malformed {
                    field: name.into(),
                    message: "no nodes".into(),
                });
            }
            for (k, &x) in nodes.iter().enumerate() {
                let range = format!("[{lo}, {hi}], above the node before");
                crate::error::check(&format!("{name}[{k}]"), x, &range, |x| {
                    x >= lo && x <= hi && (k == 0 || x > nodes[k - 1])
                })?;
            }
        }
        let [nv, ns, nt, nk] = g.dims();
        for (name, values, len) in [
            ("rupture_ratio", &self.rupture_ratio, nv * nt * nk),
            ("force_ratio", &self.force_ratio, nv * ns * nt * nk),
        ] {
            if values.len() != len {
                return Err(InputError::Malformed {
                    field: name.into(),
                    message: format!("{} entries, the grid needs {len}", values.len()),
                });
            }
            for (k, &x) in values.iter().enumerate() {
                if !x.is_nan() {
                    crate::error::check(
                        &format!("{name}[{k}]"),
                        x,
                        &format!("(0, {MAX_TABLE_RATIO}] or null (no bridge)"),
                        |x| x > 0.0 && x <= MAX_TABLE_RATIO,
                    )?;
                }
            }
        }
        Ok(())
    }

    fn with_derived(mut self) -> Self {
        self.w_nodes = self
            .grid
            .separation_fraction
            .iter()
            .map(|&s| fold_coordinate(s))
            .collect();
        self
    }

    /// Writes the table as JSON (atomically).
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let text = serde_json::to_string(self).map_err(std::io::Error::other)?;
        crate::io::atomic::write_atomic(path, text.as_bytes())
    }

    /// Loads the cached table at `path`, or builds it with `grid` and caches it there.
    pub fn load_or_build(
        path: &Path,
        grid: TableGrid,
        opts: SolverOptions,
    ) -> Result<Self, Box<dyn std::error::Error>> {
        if let Ok(table) = Self::load(path)
            && table.grid == grid
        {
            return Ok(table);
        }
        let table = Self::build(grid, opts)?;
        table.save(path)?;
        Ok(table)
    }

    /// Pair variables: (capillary radius R, V*, κ).
    fn pair(r1: f64, r2: Option<f64>, volume: f64) -> (f64, f64, f64) {
        let r = capillary_radius(r1, r2);
        let kappa = r2.map_or(0.0, |r2| r1.min(r2) / r1.max(r2));
        (r, volume / r.powi(3), kappa)
    }

    /// Errors when an input lies outside the grid (where the law would clamp).
    pub fn check_domain(
        &self,
        r1: f64,
        r2: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> Result<(), InputError> {
        let (_, v_star, _) = Self::pair(r1, r2, volume);
        let g = &self.grid;
        let (vlo, vhi) = (
            g.ln_volume[0].exp(),
            g.ln_volume[g.ln_volume.len() - 1].exp(),
        );
        crate::error::check("volume/R^3", v_star, &format!("[{vlo:e}, {vhi:e}]"), |v| {
            v >= vlo * (1.0 - 1e-12) && v <= vhi * (1.0 + 1e-12)
        })?;
        let (tlo, thi) = (
            g.contact_angle[0],
            g.contact_angle[g.contact_angle.len() - 1],
        );
        crate::error::check(
            "contact_angle",
            contact_angle,
            &format!("[{tlo}, {thi}] rad"),
            |t| t >= tlo && t <= thi,
        )?;
        Ok(())
    }

    fn rupture_star(&self, v_star: f64, theta: f64, kappa: f64) -> f64 {
        let r = self.rupture_stencil(v_star, theta, kappa, true);
        if r.is_finite() {
            r
        } else {
            self.rupture_stencil(v_star, theta, kappa, false)
        }
    }

    #[allow(clippy::needless_range_loop)] // four parallel weight arrays
    fn rupture_stencil(&self, v_star: f64, theta: f64, kappa: f64, cubic: bool) -> f64 {
        let [_, _, nt, nk] = self.grid.dims();
        let (iv, wv, mv) = weights_of_order(&self.grid.ln_volume, v_star.ln(), cubic);
        let (it, wt, mt) = weights_of_order(&self.grid.contact_angle, theta, cubic);
        let (ik, wk, mk) = weights_of_order(&self.grid.size_ratio, kappa, cubic);
        let mut ratio = 0.0;
        for a in 0..mv {
            for c in 0..mt {
                for d in 0..mk {
                    ratio += wv[a]
                        * wt[c]
                        * wk[d]
                        * self.rupture_ratio[((iv + a) * nt + it + c) * nk + ik + d];
                }
            }
        }
        let (v_c, t_c) = (self.clamp_v(v_star), self.clamp_t(theta));
        ratio * lian_scale(v_c, t_c)
    }

    fn clamp_v(&self, v_star: f64) -> f64 {
        let g = &self.grid.ln_volume;
        v_star.ln().clamp(g[0], g[g.len() - 1]).exp()
    }

    fn clamp_t(&self, theta: f64) -> f64 {
        let g = &self.grid.contact_angle;
        theta.clamp(g[0], g[g.len() - 1])
    }

    /// Rupture distance \[m\] of a bridge of `volume` between sphere r1 and sphere r2 (or a
    /// plate for `None`), contact angle θ \[rad\].
    pub fn rupture_distance(
        &self,
        r1: f64,
        r2: Option<f64>,
        volume: f64,
        contact_angle: f64,
    ) -> f64 {
        let (r, v_star, kappa) = Self::pair(r1, r2, volume);
        let s_c = self.rupture_star(v_star, contact_angle, kappa);
        if s_c.is_finite() {
            r * s_c
        } else {
            // No exact node here (no neck bridge at these V*, θ, κ): Willett's eq 52.
            super::closed_form::willett_rupture_unequal(r, volume, contact_angle, kappa)
        }
    }

    /// Whether every table node used at these inputs holds an exact bridge, so that
    /// [`Self::force`] and [`Self::rupture_distance`] interpolate exact values rather than
    /// fall back to the closed forms (Rabinovich eq 43, Willett eq 52).
    pub fn covers(
        &self,
        r1: f64,
        r2: Option<f64>,
        volume: f64,
        separation: f64,
        contact_angle: f64,
    ) -> bool {
        let (r, v_star, kappa) = Self::pair(r1, r2, volume);
        let s_c = self.rupture_star(v_star, contact_angle, kappa);
        let frac = (separation.max(0.0) / r / s_c).min(1.0);
        s_c.is_finite()
            && self
                .force_ratio_at(v_star, frac, contact_angle, kappa)
                .is_finite()
    }

    /// Attractive capillary force \[N\] (≥ 0 for wetting angles) at surface separation
    /// `separation` \[m\]; the contact value for separation ≤ 0, zero beyond rupture.
    /// Same arguments as the closed forms, so it can replace Rabinovich in a DEM pair loop.
    pub fn force(
        &self,
        r1: f64,
        r2: Option<f64>,
        volume: f64,
        separation: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> f64 {
        let (r, v_star, kappa) = Self::pair(r1, r2, volume);
        let s_c = self.rupture_star(v_star, contact_angle, kappa);
        let s = separation.max(0.0) / r;
        if !s_c.is_finite() {
            // No exact node here: Rabinovich eq 43 up to Willett's eq 52.
            let sc = super::closed_form::willett_rupture_unequal(r, volume, contact_angle, kappa);
            return if separation.max(0.0) > sc {
                0.0
            } else {
                rabinovich_sphere_sphere(
                    r,
                    volume,
                    separation.max(0.0),
                    contact_angle,
                    surface_tension,
                )
            };
        }
        if s > s_c {
            return 0.0;
        }
        let ratio = self.force_ratio_at(v_star, s / s_c, contact_angle, kappa);
        let (v_c, t_c) = (self.clamp_v(v_star), self.clamp_t(contact_angle));
        // Out of the grid, V* and θ are clamped (the rupture distance s_c was computed there).
        let ratio = if ratio.is_finite() { ratio } else { 1.0 };
        2.0 * PI * surface_tension * r * ratio * eq43_unit(v_c, s, t_c)
    }

    /// Interpolated F/F_eq43. The separation axis uses w = 1 − √(1 − S/S_c): at the fold
    /// the force has a square-root branch in S, which is smooth in w. A stencil touching a
    /// node without a bridge (NaN) is retried linearly, which needs fewer nodes.
    fn force_ratio_at(&self, v_star: f64, frac: f64, contact_angle: f64, kappa: f64) -> f64 {
        let r = self.force_ratio_stencil(v_star, frac, contact_angle, kappa, true);
        if r.is_finite() {
            r
        } else {
            self.force_ratio_stencil(v_star, frac, contact_angle, kappa, false)
        }
    }

    #[allow(clippy::needless_range_loop)] // four parallel weight arrays
    fn force_ratio_stencil(
        &self,
        v_star: f64,
        frac: f64,
        contact_angle: f64,
        kappa: f64,
        cubic: bool,
    ) -> f64 {
        let [_, ns, nt, nk] = self.grid.dims();
        let (iv, wv, mv) = weights_of_order(&self.grid.ln_volume, v_star.ln(), cubic);
        let (is, ws, ms) = weights_of_order(&self.w_nodes, fold_coordinate(frac), cubic);
        let (it, wt, mt) = weights_of_order(&self.grid.contact_angle, contact_angle, cubic);
        let (ik, wk, mk) = weights_of_order(&self.grid.size_ratio, kappa, cubic);
        let mut ratio = 0.0;
        for a in 0..mv {
            for b in 0..ms {
                let wab = wv[a] * ws[b];
                for c in 0..mt {
                    let base = (((iv + a) * ns + is + b) * nt + it + c) * nk + ik;
                    let wabc = wab * wt[c];
                    for d in 0..mk {
                        ratio += wabc * wk[d] * self.force_ratio[base + d];
                    }
                }
            }
        }
        ratio
    }
}

/// w = 1 − √(1 − s): the coordinate in which the force is smooth up to the fold s = 1.
fn fold_coordinate(s: f64) -> f64 {
    1.0 - (1.0 - s.clamp(0.0, 1.0)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange_weights_reproduce_cubics() {
        let nodes = [0.0, 0.3, 0.5, 1.0, 1.7, 2.0];
        for &x in &[0.0, 0.1, 0.77, 1.9, 2.0] {
            let (i, w, m) = weights_of_order(&nodes, x, true);
            let f = |t: f64| 1.0 + t - 2.0 * t * t + 0.5 * t * t * t;
            let v: f64 = (0..m).map(|a| w[a] * f(nodes[i + a])).sum();
            assert!((v - f(x)).abs() < 1e-12, "{x}: {v} vs {}", f(x));
        }
    }

    #[test]
    fn shipped_table_validates_and_edits_are_refused() {
        let t = CapillaryTable::builtin();
        t.validate().unwrap();
        let mut bad = t.clone();
        bad.force_ratio[5] = -0.3;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("force_ratio[5]: -0.3"), "{e}");
        let mut bad = t.clone();
        bad.rupture_ratio.pop();
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("539 entries")
        );
        let mut bad = t.clone();
        bad.grid.separation_fraction[3] = bad.grid.separation_fraction[2];
        assert!(bad.validate().is_err());
        let mut bad = t.clone();
        bad.grid.size_ratio.clear();
        assert!(bad.validate().unwrap_err().to_string().contains("no nodes"));
    }

    #[test]
    fn unit_pair_has_unit_capillary_radius() {
        for &k in &[0.0, 0.1, 0.5, 1.0] {
            let (r1, r2) = unit_pair(k);
            assert!((capillary_radius(r1, r2) - 1.0).abs() < 1e-15);
        }
    }
}
