//! The parallel force pass: the pair list cut into contiguous chunks, one per thread, each
//! running the one-thread loop (a pair's force, then at once its sums) over its own pairs.
//! The bridges' life cycle runs before it, in its fixed order (`forces.rs`).
//!
//! The same bits as the one-thread pass. A particle's sum is kept by the chunk of its first
//! pair in the list (its owner), which starts it from the external force and adds its own
//! contributions in pair order, as the one-thread pass does. A later chunk's contributions
//! to that particle are kept in pair order. A second pass, over contiguous ranges of
//! particles (one per thread), then completes each sum: the owner's, the later chunks'
//! contributions chunk after chunk, then the wall contact. These are the one-thread pass's
//! additions in its order, whatever the cut. The lubrication dampers are listed the same
//! way: each chunk's in pair order, then each range's wall dampers in particle order.
//!
//! No pair's force is stored and read back, unlike the buffered pass this replaced (every
//! pair's sums stored, then each particle gathering its own).

use super::stability::StableStep;
use super::viscous::Damper;
use crate::contact::ContactHistory;
use crate::neighbors::NeighborList;
use crate::state::Vec3;

/// `owner` of a particle in no pair: its force is the external force, its torque zero.
const NO_OWNER: u32 = u32::MAX;

/// Weight of a pair in contact at the cut, against 1 for an idle one: a contact's force
/// costs about ten idle rejects (JKR's Newton solve, the tangential spring). Only the
/// balance of the chunks depends on it, not the results.
const CONTACT_WEIGHT: u64 = 8;

/// The cut of the pair list and each chunk's sums (reused buffers).
#[derive(Debug, Clone, Default)]
pub(super) struct PairChunks {
    /// Chunk c is the pairs `bounds[c]..bounds[c + 1]`.
    pub(super) bounds: Vec<usize>,
    /// The chunk that keeps each particle's sum ([`NO_OWNER`]: none).
    pub(super) owner: Vec<u32>,
    /// Each chunk's own sums and deferred contributions.
    pub(super) chunks: Vec<ChunkSums>,
    /// Particles per range of the completing pass (range r: particles from r·`range_len`),
    /// at most as many ranges as chunks.
    pub(super) range_len: usize,
    /// Each range's wall dampers and stable-step bound.
    pub(super) ranges: Vec<RangeSums>,
    /// The neighbour list build and chunk count it was cut for.
    built_from: Option<(u64, usize)>,
}

/// One chunk's sums: the force and torque of the particles it owns (the arrays have every
/// particle's slot; only the owned ones are written), and its contributions to particles
/// that an earlier chunk owns, in pair order.
#[derive(Debug, Clone, Default)]
pub(super) struct ChunkSums {
    pub(super) owned: Vec<u32>,
    pub(super) force: Vec<Vec3>,
    pub(super) torque: Vec<Vec3>,
    /// (particle, force, torque) to add to an earlier chunk's sum, in pair order, one list
    /// per particle range.
    pub(super) deferred: Vec<Vec<(u32, Vec3, Vec3)>>,
    pub(super) stable: StableStep,
    /// Its pairs' lubrication dampers, in pair order.
    pub(super) dampers: Vec<Damper>,
}

/// What one particle range's wall contacts add beside the forces.
#[derive(Debug, Clone, Default)]
pub(super) struct RangeSums {
    /// Its wall contacts' lubrication dampers, in particle order.
    pub(super) dampers: Vec<Damper>,
    pub(super) stable: StableStep,
}

impl RangeSums {
    pub(super) fn start(&mut self) {
        self.dampers.clear();
        self.stable = StableStep::NONE;
    }
}

impl PairChunks {
    /// Cuts the list into `count` chunks of about equal weight (pairs in contact now count
    /// [`CONTACT_WEIGHT`]) if the neighbour list or the count changed since the last cut.
    pub(super) fn update(
        &mut self,
        n: usize,
        neighbors: &NeighborList,
        history: &[ContactHistory],
        count: usize,
    ) {
        if self.built_from == Some((neighbors.builds, count)) && self.owner.len() == n {
            return;
        }
        self.built_from = Some((neighbors.builds, count));
        let pairs = &neighbors.pairs;
        let weight = |h: &ContactHistory| if h.is_idle() { 1 } else { CONTACT_WEIGHT };
        let total: u64 = history.iter().map(weight).sum();
        self.bounds.clear();
        self.bounds.push(0);
        let mut sum = 0;
        for (k, h) in history.iter().enumerate() {
            // Close chunk c once its share of the weight is reached.
            let c = self.bounds.len() as u64;
            if c < count as u64 && sum * count as u64 >= c * total {
                self.bounds.push(k);
            }
            sum += weight(h);
        }
        while self.bounds.len() <= count {
            self.bounds.push(pairs.len());
        }
        self.owner.clear();
        self.owner.resize(n, NO_OWNER);
        self.range_len = n.div_ceil(count).max(1);
        let range_count = n.div_ceil(self.range_len);
        self.ranges.resize_with(range_count, RangeSums::default);
        self.chunks.resize_with(count, ChunkSums::default);
        for (c, chunk) in self.chunks.iter_mut().enumerate() {
            chunk.owned.clear();
            chunk.deferred.resize_with(range_count, Vec::new);
            chunk.force.resize(n, Vec3::zeros());
            chunk.torque.resize(n, Vec3::zeros());
            for &(i, j) in &pairs[self.bounds[c]..self.bounds[c + 1]] {
                for p in [i, j] {
                    if self.owner[p as usize] == NO_OWNER {
                        self.owner[p as usize] = c as u32;
                        chunk.owned.push(p);
                    }
                }
            }
        }
    }
}

impl ChunkSums {
    /// Starts the owned particles' sums: force `external(p)`, torque zero.
    pub(super) fn start(&mut self, external: impl Fn(usize) -> Vec3) {
        for &p in &self.owned {
            self.force[p as usize] = external(p as usize);
            self.torque[p as usize] = Vec3::zeros();
        }
        self.deferred.iter_mut().for_each(Vec::clear);
        self.stable = StableStep::NONE;
        self.dampers.clear();
    }

    /// Adds `force` and `torque` to particle p: to its sum if this chunk (`me`) owns it,
    /// else to the deferred list of its range (ranges of `range_len` particles).
    #[inline(always)]
    pub(super) fn add(
        &mut self,
        owner: &[u32],
        me: u32,
        p: usize,
        force: Vec3,
        torque: Vec3,
        range_len: usize,
    ) {
        if owner[p] == me {
            self.force[p] += force;
            self.torque[p] += torque;
        } else {
            self.deferred[p / range_len].push((p as u32, force, torque));
        }
    }
}
