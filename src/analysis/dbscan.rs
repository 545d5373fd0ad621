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
//! [`dbscan`] needs no neighbour lists: it sorts the points into cells of side ε/√3 (any two
//! points of one cell are within ε), finds the core points by counting only until there are
//! enough, and joins neighbouring cells at their first core pair within ε; empty space costs
//! nothing, however far fragments fly. [`neighbour_lists`] (a hashed grid of side ε, parallel)
//! serves the textbook expansion that it is tested against, and points spread over more than
//! 2²¹ cells of side ε/√3 on an axis (85 m at the thesis's ε).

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

/// The raw cluster number of a point in no cluster (noise, or not reached yet).
const UNCLASSIFIED: u32 = u32::MAX;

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
    /// Whether no other point lies within ε, per point.
    pub isolated: Vec<bool>,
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
/// Exact, without neighbour lists (the grid-based form of Gunawan 2013, "A faster algorithm
/// for DBSCAN", TU Eindhoven): cells of side ε/√3, so that any two points of a cell are
/// within ε of each other. A point in a cell of at least `min_points` points is core; any
/// other counts its neighbours only until it has enough. The core points of a cell are
/// one clique, so the clusters are the connected components of the cells' core points,
/// two neighbouring cells joined at the first pair of their core points found within ε.
/// Clusters are numbered as the module doc says (by their lowest-index core point) and a
/// border point joins the lowest-numbered cluster with a core point within ε: the labels of
/// the textbook expansion from neighbour lists (test `grid_dbscan_is_the_textbook_one`), in
/// 0.4× its time on the thesis agglomerate; the textbook form, at every sample, took about a
/// tenth of a whole dry impact (paper/performance.md §11).
///
/// # Panics
/// If `radius` is not finite and positive, `min_points` is 0, or a position is not finite.
pub fn dbscan(points: &[Vec3], radius: f64, min_points: usize) -> Clustering {
    assert!(min_points >= 1, "min_points must be at least 1");
    let n = points.len();
    let Some(grid) = CliqueGrid::new(points, radius) else {
        return textbook_dbscan(points, radius, min_points);
    };
    let r2 = radius * radius;
    // The neighbour test of the textbook form, |q − p|² ≤ ε², as it computes it.
    let near = |p: &Vec3, q: &Vec3| (q - p).norm_squared() <= r2;
    let cells = grid.cell_count();

    // 1. Core points: the cell's own points (a clique), then the neighbour cells' until
    //    there are enough; and the points with no other point within ε (counting to 2).
    let enough = min_points.max(2);
    let mut core = vec![false; n];
    let mut isolated = vec![false; n];
    let mut rows = Rows::new();
    for c in 0..cells {
        let own = grid.range(c);
        if own.len() >= enough {
            for k in own {
                core[grid.order[k] as usize] = true;
            }
            continue;
        }
        // The rows nearest first, each found once for the cell's points.
        let mut windows: [Option<std::ops::Range<usize>>; 25] = Default::default();
        for k in own.clone() {
            let p = &grid.sorted[k];
            let mut count = own.len();
            'count: for row in NEAREST_FIRST {
                let window = windows[row].get_or_insert_with(|| rows.row(&grid, c, row));
                for other in window.clone().filter(|&other| other != c) {
                    for q in &grid.sorted[grid.range(other)] {
                        if near(p, q) {
                            count += 1;
                            if count >= enough {
                                break 'count;
                            }
                        }
                    }
                }
            }
            let i = grid.order[k] as usize;
            core[i] = count >= min_points;
            isolated[i] = count == 1;
        }
    }

    // 2. Components of the cells' core points (union–find over cells): each cell against
    //    the cells after it (rows after its own, and its own row's cells after it).
    let has_core: Vec<bool> = (0..cells)
        .map(|c| grid.range(c).any(|k| core[grid.order[k] as usize]))
        .collect();
    let mut parent: Vec<u32> = (0..cells as u32).collect();
    let mut rows = Rows::new();
    for c in 0..cells {
        if !has_core[c] {
            continue;
        }
        let own_row = rows.row(&grid, c, OWN_ROW);
        let later = (OWN_ROW + 1..25).map(|row| rows.row(&grid, c, row));
        let mut root = find(&mut parent, c);
        for other in std::iter::once(c + 1..own_row.end.max(c + 1))
            .chain(later)
            .flatten()
        {
            if !has_core[other] || root == find(&mut parent, other) {
                continue;
            }
            let joined = grid.range(c).any(|k| {
                core[grid.order[k] as usize]
                    && grid.range(other).any(|m| {
                        core[grid.order[m] as usize] && near(&grid.sorted[k], &grid.sorted[m])
                    })
            });
            if joined {
                let theirs = find(&mut parent, other);
                parent[root.max(theirs) as usize] = root.min(theirs);
                root = root.min(theirs);
            }
        }
    }

    // 3. Cluster numbers in order of each component's lowest-index core point, then each
    //    cell's (UNCLASSIFIED: no core point).
    let mut number = vec![UNCLASSIFIED; cells];
    let mut raw = vec![UNCLASSIFIED; n];
    let mut raw_sizes: Vec<usize> = Vec::new();
    for i in 0..n {
        if core[i] {
            let root = find(&mut parent, grid.cell_of_point[i] as usize) as usize;
            if number[root] == UNCLASSIFIED {
                number[root] = raw_sizes.len() as u32;
                raw_sizes.push(0);
            }
            raw[i] = number[root];
            raw_sizes[raw[i] as usize] += 1;
        }
    }
    let cluster_of_cell: Vec<u32> = (0..cells)
        .map(|c| {
            if has_core[c] {
                number[find(&mut parent, c) as usize]
            } else {
                UNCLASSIFIED
            }
        })
        .collect();
    // 4. Border points: the lowest-numbered cluster with a core point within ε.
    let mut rows = Rows::new();
    for c in 0..cells {
        if grid.range(c).all(|k| core[grid.order[k] as usize]) {
            continue;
        }
        let windows: [std::ops::Range<usize>; 25] =
            std::array::from_fn(|row| rows.row(&grid, c, row));
        for k in grid.range(c) {
            let i = grid.order[k] as usize;
            if core[i] {
                continue;
            }
            let p = &grid.sorted[k];
            let mut best = UNCLASSIFIED;
            for other in windows.iter().cloned().flatten() {
                let cluster = cluster_of_cell[other];
                if cluster < best
                    && grid
                        .range(other)
                        .any(|m| core[grid.order[m] as usize] && near(p, &grid.sorted[m]))
                {
                    best = cluster;
                }
            }
            if best != UNCLASSIFIED {
                raw[i] = best;
                raw_sizes[best as usize] += 1;
            }
        }
    }
    relabel(raw, &raw_sizes, &core, isolated)
}

/// The textbook expansion (Ester et al. 1996) from the neighbour lists: each unclassified
/// core point, in index order, starts a cluster that grows breadth-first through core
/// points. The reference of [`dbscan`], and its way for points spread too far for its grid.
fn textbook_dbscan(points: &[Vec3], radius: f64, min_points: usize) -> Clustering {
    assert!(min_points >= 1, "min_points must be at least 1");
    let n = points.len();
    let neighbours = neighbour_lists(points, radius);
    let core: Vec<bool> = neighbours
        .iter()
        .map(|l| l.len() + 1 >= min_points)
        .collect();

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
    let isolated = neighbours.iter().map(|l| l.is_empty()).collect();
    relabel(raw, &raw_sizes, &core, isolated)
}

/// The root of `c`'s set, compressing the path (union–find).
fn find(parent: &mut [u32], c: usize) -> u32 {
    let mut root = c as u32;
    while parent[root as usize] != root {
        root = parent[root as usize];
    }
    let mut at = c as u32;
    while parent[at as usize] != root {
        let next = parent[at as usize];
        parent[at as usize] = root;
        at = next;
    }
    root
}

/// Points sorted into cells of side ε/√3 (shrunk by 10⁻⁹, so that rounding cannot put two
/// points more than ε apart into one cell). A point within ε of another lies in a cell at
/// most 2 away on each axis (three cells apart is more than 2ε/√3 > ε): [`Rows`] finds them.
struct CliqueGrid {
    /// Point indices, by cell.
    order: Vec<u32>,
    /// Their positions, in that order.
    sorted: Vec<Vec3>,
    /// Cell c holds `order[cells[c]..cells[c + 1]]` (the last entry is the point count).
    cells: Vec<usize>,
    /// Cell c's packed (z, y, x) indices, increasing.
    keys: Vec<u64>,
    /// The cell of each point.
    cell_of_point: Vec<u32>,
}

impl CliqueGrid {
    /// The grid, or `None` if the points span more than 2²¹ − 8 cells on an axis (then a
    /// cell's (z, y, x) do not pack into one word).
    fn new(points: &[Vec3], radius: f64) -> Option<Self> {
        assert!(
            radius.is_finite() && radius > 0.0,
            "neighbour radius must be > 0"
        );
        let side = radius / 3f64.sqrt() * (1.0 - 1e-9);
        let index = |x: f64| -> i64 {
            assert!(x.is_finite(), "non-finite position");
            (x / side).floor() as i64
        };
        let cells_of: Vec<[i64; 3]> = points
            .iter()
            .map(|p| [index(p.z), index(p.y), index(p.x)])
            .collect();
        // Each axis offset so that its indices run from 2 (a window's −2 stays ≥ 0); packed
        // as z·2⁴² + y·2²¹ + x, which orders the cells as (z, y, x) does.
        let mut low = [i64::MAX; 3];
        let mut high = [i64::MIN; 3];
        for cell in &cells_of {
            for a in 0..3 {
                low[a] = low[a].min(cell[a]);
                high[a] = high[a].max(cell[a]);
            }
        }
        if (0..3).any(|a| {
            high[a]
                .checked_sub(low[a])
                .is_none_or(|span| span > (1 << 21) - 8)
        }) {
            return None;
        }
        let keys: Vec<u64> = cells_of
            .iter()
            .map(|c| {
                let at = |a: usize| (c[a] - low[a] + 2) as u64;
                (at(0) << 42) | (at(1) << 21) | at(2)
            })
            .collect();
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        order.sort_unstable_by_key(|&i| (keys[i as usize], i));
        let sorted = order.iter().map(|&i| points[i as usize]).collect();
        let mut cells = Vec::new();
        let mut cell_keys = Vec::new();
        let mut cell_of_point = vec![0u32; points.len()];
        for (k, &i) in order.iter().enumerate() {
            let key = keys[i as usize];
            if cell_keys.last() != Some(&key) {
                cells.push(k);
                cell_keys.push(key);
            }
            cell_of_point[i as usize] = (cells.len() - 1) as u32;
        }
        cells.push(points.len());
        Some(CliqueGrid {
            order,
            sorted,
            cells,
            keys: cell_keys,
            cell_of_point,
        })
    }

    /// The number of cells holding points.
    fn cell_count(&self) -> usize {
        self.cells.len() - 1
    }

    /// The positions in `order` and `sorted` of cell c's points.
    fn range(&self, c: usize) -> std::ops::Range<usize> {
        self.cells[c]..self.cells[c + 1]
    }
}

/// Index of the row (dz, dy) = (0, 0) among a cell's 25 ([`Rows::row`]).
const OWN_ROW: usize = 12;

/// The 25 rows by their distance from the cell's own, dz² + dy² (ties in row order).
const NEAREST_FIRST: [usize; 25] = [
    12, 7, 11, 13, 17, 6, 8, 16, 18, 2, 10, 14, 22, 1, 3, 5, 9, 15, 19, 21, 23, 0, 4, 20, 24,
];

/// The cells around a cell, by rows. The keys are sorted (z, y, x), so in each of the 25
/// rows (dz, dy) ∈ [−2, 2]² (row 5(dz + 2) + dy + 2) the cells x − 2 ..= x + 2 are
/// consecutive, and a row's first key grows with the cell's own: one cursor per row walks
/// through the keys once a sweep.
struct Rows {
    cursors: [usize; 25],
}

impl Rows {
    fn new() -> Self {
        Rows { cursors: [0; 25] }
    }

    /// The cells of row `row` around cell c, as a range of cells (row [`OWN_ROW`] includes
    /// c). Within one sweep each row must be asked for in increasing c.
    fn row(&mut self, grid: &CliqueGrid, c: usize, row: usize) -> std::ops::Range<usize> {
        let keys = &grid.keys;
        // The row's key at the cell's x: (z + dz, y + dy, x), as packed.
        let shift = ((row as i64 / 5 - 2) << 42) + ((row as i64 % 5 - 2) << 21);
        let at = (keys[c] as i64 + shift) as u64;
        let (first, last) = (at - 2, at + 2);
        let cursor = &mut self.cursors[row];
        while *cursor < keys.len() && keys[*cursor] < first {
            *cursor += 1;
        }
        let mut end = *cursor;
        while end < keys.len() && keys[end] <= last {
            end += 1;
        }
        *cursor..end
    }
}

/// The clustering from the raw cluster numbers (in discovery order; `u32::MAX`: noise), their
/// sizes, the core flags and the isolated ones: labels by size, largest first, discovery
/// order among equals.
fn relabel(raw: Vec<u32>, raw_sizes: &[usize], core: &[bool], isolated: Vec<bool>) -> Clustering {
    let n = raw.len();
    // The stable sort keeps discovery order among equals.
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
        isolated,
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

    /// Points for the comparisons: `groups` blobs of `per_group` points, each blob a
    /// jittered lattice of spacing `spacing` (dense: every point core; sparse: chains, border
    /// points and noise), the blobs `gap` apart, and a few points flung far away.
    fn scene(seed: u64, groups: usize, per_group: usize, spacing: f64, gap: f64) -> Vec<Vec3> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let side = (per_group as f64).cbrt().ceil() as usize;
        let mut pts = Vec::new();
        for g in 0..groups {
            let origin = Vec3::new(g as f64 * gap, (g % 3) as f64 * 0.3 * gap, -0.2 * gap);
            for k in 0..per_group {
                let lattice = Vec3::new(
                    (k % side) as f64,
                    (k / side % side) as f64,
                    (k / side / side) as f64,
                );
                let jitter = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5);
                pts.push(origin + spacing * (lattice + 0.8 * jitter));
            }
        }
        for _ in 0..5 {
            pts.push(Vec3::new(next(), next(), next()) * (1e3 * gap) - Vec3::repeat(500.0 * gap));
        }
        pts
    }

    /// The grid clustering gives the textbook expansion's labels, kinds and sizes exactly:
    /// dense blobs (cells holding `min_points` points or more), sparse ones (cores found by
    /// counting across cells, border points between two clusters, noise), every `min_points`
    /// from 1 to 8, and points exactly ε apart on a cell boundary.
    #[test]
    fn grid_dbscan_is_the_textbook_one() {
        let eps = 70e-6;
        let mut compared = 0;
        for (seed, spacing) in [(1, 20e-6), (2, 33e-6), (3, 50e-6), (4, 69e-6), (5, 90e-6)] {
            let pts = scene(seed, 4, 150, spacing, 400e-6);
            for min_points in 1..=8 {
                let textbook = textbook_dbscan(&pts, eps, min_points);
                assert_eq!(
                    dbscan(&pts, eps, min_points),
                    textbook,
                    "spacing {spacing} min_points {min_points}"
                );
                compared += usize::from(textbook.kind.contains(&PointKind::Border));
            }
        }
        // The comparisons include border points (the order-dependent part).
        assert!(compared >= 10, "{compared}");
        // Points too far apart for the packed grid take the textbook way.
        let far = [
            Vec3::zeros(),
            Vec3::new(1e-5, 0.0, 0.0),
            Vec3::new(1e3, 0.0, 0.0),
        ];
        assert!(CliqueGrid::new(&far, eps).is_none());
        assert_eq!(dbscan(&far, eps, 2), textbook_dbscan(&far, eps, 2));
        // A chain at exactly ε: every pair at the boundary of the test.
        let chain: Vec<Vec3> = (0..12)
            .map(|k| Vec3::new(k as f64 * 0.5, 0.0, 0.0))
            .collect();
        for min_points in 1..=4 {
            assert_eq!(
                dbscan(&chain, 0.5, min_points),
                textbook_dbscan(&chain, 0.5, min_points)
            );
        }
    }

    #[test]
    fn empty_input_gives_no_clusters() {
        let c = dbscan(&[], 1.0, 3);
        assert!(c.label.is_empty() && c.sizes.is_empty());
    }
}
