//! DBSCAN (Ester, Kriegel, Sander & Xu 1996, "A density-based algorithm for discovering
//! clusters in large spatial databases with noise", KDD-96) on particle centres, the
//! fragment finder of thesis section 3.5.
//!
//! Definitions (Ester et al. 1996, def. 1–5):
//! - the ε-neighbourhood of p is every point q with |p − q| ≤ ε, **p itself included**;
//! - p is a *core* point when its ε-neighbourhood holds at least `min_points` points;
//! - a non-core point within ε of a core point is a *border* point of that core's cluster;
//! - every other point is *noise*.
//!
//! Counting the point itself follows Ester et al. (|N_Eps(p)| ≥ MinPts, with p ∈ N_Eps(p)),
//! MATLAB's `dbscan` (whose range search returns the query point) that the thesis used, and the
//! thesis's own reading of Fig 3:5: B is a core point "as it is connected to two other particles,
//! E and A", and "these three particles would be considered a single fragment as three particles
//! is the minimum". So with `min_points = 3` a core point needs two other points within ε.
//!
//! A border point within ε of core points of two clusters joins the cluster found first and does
//! not merge them (border points never expand a cluster). Clusters are found in order of their
//! lowest-index core point, so the result depends only on the point order, never on chance.
//!
//! Neighbour queries use a hashed cell grid of cell side ε: all neighbours of a point lie in its
//! own cell or the 26 around it, and empty space costs nothing, however far fragments fly.
//! Building the lists is parallel (rayon); the cost is O(N × mean neighbour count): a dense
//! lattice of 10⁵ points with ~40 neighbours each takes about 0.3 s (benches/analysis.rs).

use crate::state::Vec3;
use rayon::prelude::*;
use std::collections::{HashMap, VecDeque};
use std::hash::{BuildHasherDefault, Hasher};

/// Multiply-rotate hash of the cell keys (the rustc/Firefox "Fx" scheme): the std map's
/// SipHash, built against hostile keys, took about a tenth of a whole impact's time in the
/// 27 lookups per point of every sample's fragment count (paper/performance.md §7).
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// Role of a point in the clustering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKind {
    /// At least `min_points` points (itself included) within ε.
    Core,
    /// Not core, but within ε of a core point: on the edge of its cluster.
    Border,
    /// Neither: in no cluster.
    Noise,
}

/// Result of [`dbscan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Clustering {
    /// Cluster of each point: 0 for noise, else 1..=k with 1 the largest cluster (the residual
    /// agglomerate of thesis 3.5), 2 the next largest, and so on. Equal sizes keep discovery order.
    pub label: Vec<u32>,
    /// Core, border or noise, per point.
    pub kind: Vec<PointKind>,
    /// Number of points in cluster `c` at index `c − 1`; non-increasing.
    pub sizes: Vec<usize>,
    /// Number of *other* points within ε of each point.
    pub neighbour_count: Vec<u32>,
}

impl Clustering {
    /// Number of clusters (noise excluded).
    pub fn cluster_count(&self) -> usize {
        self.sizes.len()
    }
}

/// Neighbour lists (excluding the point itself) of every point, |p − q| ≤ `radius`, found
/// through a hashed cell grid of side `radius`. Lists are sorted by index.
///
/// # Panics
/// If `radius` is not finite and positive or a position is not finite (callers validate).
pub fn neighbour_lists(points: &[Vec3], radius: f64) -> Vec<Vec<u32>> {
    assert!(
        radius.is_finite() && radius > 0.0,
        "neighbour radius must be > 0"
    );
    let cell_of = |p: &Vec3| -> [i64; 3] {
        assert!(p.iter().all(|c| c.is_finite()), "non-finite position");
        [
            (p.x / radius).floor() as i64,
            (p.y / radius).floor() as i64,
            (p.z / radius).floor() as i64,
        ]
    };
    let cells: Vec<[i64; 3]> = points.iter().map(cell_of).collect();
    // Points sorted by cell; each cell maps to its range in `order`, and `sorted` holds the
    // positions in that order, so a cell's points are scanned contiguously.
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    order.sort_unstable_by_key(|&i| (cells[i as usize], i));
    let sorted: Vec<Vec3> = order.iter().map(|&i| points[i as usize]).collect();
    let mut ranges: HashMap<[i64; 3], (usize, usize), BuildHasherDefault<CellHasher>> =
        HashMap::default();
    let mut cell_ranges = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let key = cells[order[start] as usize];
        let mut end = start + 1;
        while end < order.len() && cells[order[end] as usize] == key {
            end += 1;
        }
        ranges.insert(key, (start, end));
        cell_ranges.push((start, end));
        start = end;
    }
    let r2 = radius * radius;
    // Cell by cell: its 27 neighbour cells are looked up once for all the points in it.
    let by_cell: Vec<Vec<Vec<u32>>> = cell_ranges
        .par_iter()
        .map(|&(s, e)| {
            let [cx, cy, cz] = cells[order[s] as usize];
            let mut around = Vec::with_capacity(27);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(&range) = ranges.get(&[cx + dx, cy + dy, cz + dz]) {
                            around.push(range);
                        }
                    }
                }
            }
            (s..e)
                .map(|k| {
                    let centre = sorted[k];
                    let mut list = Vec::new();
                    for &(a, b) in &around {
                        for (m, q) in (a..b).zip(&sorted[a..b]) {
                            if m != k && (q - centre).norm_squared() <= r2 {
                                list.push(order[m]);
                            }
                        }
                    }
                    list.sort_unstable();
                    list
                })
                .collect()
        })
        .collect();
    let mut lists = vec![Vec::new(); points.len()];
    for (&(s, _), cell) in cell_ranges.iter().zip(by_cell) {
        for (k, list) in (s..).zip(cell) {
            lists[order[k] as usize] = list;
        }
    }
    lists
}

/// Clusters `points` with neighbour radius `radius` \[m\] (≤ counts as a neighbour) and
/// `min_points` (the point itself included) as described in the module doc.
///
/// # Panics
/// If `radius` is not finite and positive, `min_points` is 0, or a position is not finite.
pub fn dbscan(points: &[Vec3], radius: f64, min_points: usize) -> Clustering {
    assert!(min_points >= 1, "min_points must be at least 1");
    let n = points.len();
    let neighbours = neighbour_lists(points, radius);
    let core: Vec<bool> = neighbours
        .iter()
        .map(|l| l.len() + 1 >= min_points)
        .collect();

    const UNCLASSIFIED: u32 = u32::MAX;
    let mut raw = vec![UNCLASSIFIED; n];
    let mut raw_sizes: Vec<usize> = Vec::new();
    let mut queue = VecDeque::new();
    for seed in 0..n {
        if raw[seed] != UNCLASSIFIED || !core[seed] {
            continue;
        }
        let c = raw_sizes.len() as u32;
        let mut size = 1;
        raw[seed] = c;
        queue.push_back(seed);
        // Only core points enter the queue: border points join but do not expand.
        while let Some(p) = queue.pop_front() {
            for &q in &neighbours[p] {
                let q = q as usize;
                if raw[q] == UNCLASSIFIED {
                    raw[q] = c;
                    size += 1;
                    if core[q] {
                        queue.push_back(q);
                    }
                }
            }
        }
        raw_sizes.push(size);
    }

    // Relabel by size, largest first; the stable sort keeps discovery order among equals.
    let mut by_size: Vec<usize> = (0..raw_sizes.len()).collect();
    by_size.sort_by_key(|&c| std::cmp::Reverse(raw_sizes[c]));
    let mut new_label = vec![0u32; raw_sizes.len()];
    for (rank, &c) in by_size.iter().enumerate() {
        new_label[c] = rank as u32 + 1;
    }
    let label: Vec<u32> = raw
        .iter()
        .map(|&c| {
            if c == UNCLASSIFIED {
                0
            } else {
                new_label[c as usize]
            }
        })
        .collect();
    let kind = (0..n)
        .map(|i| {
            if core[i] {
                PointKind::Core
            } else if label[i] != 0 {
                PointKind::Border
            } else {
                PointKind::Noise
            }
        })
        .collect();
    Clustering {
        label,
        kind,
        sizes: by_size.iter().map(|&c| raw_sizes[c]).collect(),
        neighbour_count: neighbours.iter().map(|l| l.len() as u32).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force O(N²) neighbour lists: the grid must find exactly these.
    fn brute(points: &[Vec3], r: f64) -> Vec<Vec<u32>> {
        (0..points.len())
            .map(|i| {
                (0..points.len() as u32)
                    .filter(|&j| j as usize != i && (points[j as usize] - points[i]).norm() <= r)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn grid_matches_brute_force_including_negative_coordinates() {
        // A deterministic scatter (linear congruential) over ±3 cells, with cell-boundary points.
        let mut s: u64 = 12345;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts: Vec<Vec3> = (0..600)
            .map(|_| Vec3::new(next() * 6.0 - 3.0, next() * 6.0 - 3.0, next() * 2.0 - 1.0))
            .collect();
        pts.push(Vec3::new(1.0, 0.0, 0.0));
        pts.push(Vec3::new(0.0, 0.0, 0.0));
        pts.push(Vec3::new(-1.0, 0.0, 0.0));
        assert_eq!(neighbour_lists(&pts, 1.0), brute(&pts, 1.0));
    }

    #[test]
    fn empty_input_gives_no_clusters() {
        let c = dbscan(&[], 1.0, 3);
        assert!(c.label.is_empty() && c.sizes.is_empty());
    }
}
