//! Verlet neighbour list with skin, built from a cell list.
//!
//! A pair (i < j) is listed when its surface gap is below `range + skin`, where `range` is
//! the longest gap at which any law of the scene can act (JKR necking, or the longest
//! liquid-bridge rupture distance the scene's liquid allows, see
//! `crate::engine::Simulation::interaction_range`). The list is rebuilt when a particle
//! has moved more than skin/2 since the last build, so no interacting pair is ever missed.
//! Pairs are sorted by (i, j): the engine's force accumulation order is fixed.

use crate::state::Vec3;

/// Sorted candidate pairs and the positions they were built at.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    /// Candidate pairs (i < j), sorted.
    pub pairs: Vec<(u32, u32)>,
    reference: Vec<Vec3>,
    /// Interaction range of the last build \[m\].
    pub range: f64,
    /// Skin of the last build \[m\]: the list stays valid until a particle moves half of it.
    pub skin: f64,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighborList {
    /// Whether any particle moved more than skin/2 since the last build, or the range grew.
    /// Displacements are measured from their mean u: a common translation changes no pair's
    /// distance, and |d_i − d_j| ≤ |d_i − u| + |d_j − u| < skin for every pair, so no pair
    /// is missed while every |d_i − u| ≤ skin/2 (an agglomerate flying at the wall would
    /// otherwise rebuild every skin/(2 V dt) steps).
    pub fn needs_rebuild(&self, positions: &[Vec3], range: f64) -> bool {
        if self.reference.len() != positions.len() || range > self.range || positions.is_empty() {
            return true;
        }
        let mean: Vec3 = positions
            .iter()
            .zip(&self.reference)
            .map(|(x, x0)| x - x0)
            .sum::<Vec3>()
            / positions.len() as f64;
        // A non-finite position, now or at the last build, makes the mean non-finite: rebuild
        // (one pass fewer than testing every position first).
        if !mean.iter().all(|c| c.is_finite()) {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        let moved = |(x, x0): (&Vec3, &Vec3)| (x - x0 - mean).norm_squared() > limit;
        if positions.len() >= PARALLEL_MIN_PARTICLES && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            positions.par_iter().zip(&self.reference).any(moved)
        } else {
            positions.iter().zip(&self.reference).any(moved)
        }
    }

    /// Rebuilds the list with a cell list of edge ≥ 2 r_max + range + skin.
    pub fn build(&mut self, positions: &[Vec3], radii: &[f64], range: f64, skin: f64) {
        self.range = range;
        self.skin = skin;
        self.builds += 1;
        self.reference = positions.to_vec();
        self.pairs.clear();
        let n = positions.len();
        if n < 2 {
            return;
        }
        let r_max = radii.iter().cloned().fold(0.0, f64::max);
        let reach = range + skin;
        let mut cell = 2.0 * r_max + reach;
        let mut lo = positions[0];
        let mut hi = positions[0];
        for x in positions {
            if !x.iter().all(|c| c.is_finite()) {
                return; // a blown-up state: the engine reports it
            }
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        // Keep the grid at most ~8 cells per particle (sparse scenes) and ≥ 1 cell per axis.
        let extent = hi - lo;
        let max_cells = (8 * n).max(27) as f64;
        loop {
            let cells: f64 = extent.iter().map(|e| (e / cell).floor() + 1.0).product();
            if cells <= max_cells {
                break;
            }
            cell *= 1.5;
        }
        let dims: [usize; 3] = [0, 1, 2].map(|a| (extent[a] / cell).floor() as usize + 1);
        let index = |x: &Vec3| -> [usize; 3] {
            [0, 1, 2].map(|a| (((x[a] - lo[a]) / cell) as usize).min(dims[a] - 1))
        };
        let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        // Counting sort of particles into cells.
        let total = dims[0] * dims[1] * dims[2];
        let mut start = vec![0usize; total + 1];
        let cell_of: Vec<usize> = positions.iter().map(|x| flat(index(x))).collect();
        for &c in &cell_of {
            start[c + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; n];
        for (i, &c) in cell_of.iter().enumerate() {
            members[fill[c]] = i as u32;
            fill[c] += 1;
        }
        // Row i: the j > i within reach, sorted. Rows are independent; they are built in
        // parallel for large scenes and joined in i order (the same list either way).
        let fill_row = |i: usize, row: &mut Vec<u32>| {
            row.clear();
            let ci = index(&positions[i]);
            for dz in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let c = [dx, dy, dz];
                        let mut nc = [0usize; 3];
                        let mut inside = true;
                        for a in 0..3 {
                            let v = ci[a] as i64 + c[a];
                            if v < 0 || v >= dims[a] as i64 {
                                inside = false;
                                break;
                            }
                            nc[a] = v as usize;
                        }
                        if !inside {
                            continue;
                        }
                        let f = flat(nc);
                        for &j in &members[start[f]..start[f + 1]] {
                            if (j as usize) <= i {
                                continue;
                            }
                            let d = (positions[j as usize] - positions[i]).norm();
                            if d - radii[i] - radii[j as usize] < reach {
                                row.push(j);
                            }
                        }
                    }
                }
            }
            row.sort_unstable();
        };
        if n >= PARALLEL_MIN_PARTICLES && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            self.pairs
                .par_extend((0..n).into_par_iter().with_min_len(64).flat_map_iter(|i| {
                    let mut row = Vec::new();
                    fill_row(i, &mut row);
                    row.into_iter().map(move |j| (i as u32, j))
                }));
        } else {
            // One row buffer for all (no allocation per particle).
            let mut row = Vec::new();
            for i in 0..n {
                fill_row(i, &mut row);
                self.pairs.extend(row.iter().map(|&j| (i as u32, j)));
            }
        }
    }
}

/// Particle count from which the rows of the list are built in parallel.
const PARALLEL_MIN_PARTICLES: usize = 1024;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_pairs_within_reach() {
        // A deterministic pseudo-random polydisperse cloud (11–44 µm).
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        // Above PARALLEL_MIN_PARTICLES: the rows are built on 1 and on 3 threads.
        let n = 1500;
        let positions: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rnd(), rnd(), rnd()) * 900e-6)
            .collect();
        let radii: Vec<f64> = (0..n).map(|_| 11e-6 + 33e-6 * rnd()).collect();
        let (range, skin) = (3e-6, 2e-6);
        let built = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut list = NeighborList::default();
            pool.install(|| list.build(&positions, &radii, range, skin));
            list
        };
        let list = built(1);
        assert_eq!(built(3).pairs, list.pairs);
        let mut brute = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if (positions[j] - positions[i]).norm() - radii[i] - radii[j] < range + skin {
                    brute.push((i as u32, j as u32));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(list.pairs, brute);
        assert!(!list.needs_rebuild(&positions, range));
        let mut moved = positions.clone();
        moved[7].x += 0.6 * skin;
        assert!(list.needs_rebuild(&moved, range));
        // A common translation, however long, needs no rebuild; a relative one does once
        // a particle is skin/2 from the mean displacement.
        let shift = Vec3::new(30.0, -20.0, 10.0) * skin;
        let mut flown: Vec<Vec3> = positions.iter().map(|x| x + shift).collect();
        assert!(!list.needs_rebuild(&flown, range));
        flown[3].y += 0.45 * skin;
        flown[9].y -= 0.45 * skin;
        assert!(!list.needs_rebuild(&flown, range));
        flown[9].y -= 0.1 * skin;
        assert!(list.needs_rebuild(&flown, range));
        // While no rebuild is due, every pair within range is listed (here after the
        // translation plus two opposite moves of 0.45 skin: pairs 0.9 skin closer).
        flown[9].y += 0.1 * skin;
        for i in 0..n {
            for j in i + 1..n {
                if (flown[j] - flown[i]).norm() - radii[i] - radii[j] < range {
                    assert!(list.pairs.binary_search(&(i as u32, j as u32)).is_ok());
                }
            }
        }
    }
}
