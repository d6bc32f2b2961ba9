//! The broad phase: a parry [`Bvh`] over the bodies' AABBs.
//!
//! A query box is tested against O(log n) nodes for a bank of n well-separated bodies; the
//! candidates it yields are kept in a fixed-size array so the hot path allocates nothing.

use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};

/// Most candidates kept per query; beyond that the query walks the BVH again per sub-chord.
pub const MAX_CANDIDATES: usize = 32;

/// The BVH over body AABBs (leaf index = body index).
#[derive(Clone, Debug)]
pub struct BroadPhase {
    bvh: Bvh,
}

/// The bodies whose AABBs meet a query box, in a fixed-size array.
#[derive(Clone, Copy, Debug)]
pub struct Candidates {
    ids: [u32; MAX_CANDIDATES],
    len: usize,
    /// More bodies met the box than fit: callers must ask the BVH again.
    pub overflow: bool,
}

impl Candidates {
    /// The candidates found (meaningless when `overflow`).
    #[inline]
    pub fn as_slice(&self) -> &[u32] {
        &self.ids[..self.len]
    }
}

impl BroadPhase {
    /// Builds the BVH over the given AABBs (binned SAH build).
    pub fn new(aabbs: impl Iterator<Item = Aabb>) -> Self {
        Self {
            bvh: Bvh::from_iter(BvhBuildStrategy::Binned, aabbs.enumerate()),
        }
    }

    /// Calls `f(body)` for every body whose AABB meets `aabb`.
    #[inline]
    pub fn for_each(&self, aabb: &Aabb, mut f: impl FnMut(usize)) {
        self.bvh.traverse(|node| {
            if !node.aabb().intersects(aabb) {
                TraversalAction::Prune
            } else {
                if let Some(i) = node.leaf_data() {
                    f(i as usize);
                }
                TraversalAction::Continue
            }
        });
    }

    /// The bodies whose AABBs meet `aabb`.
    pub fn candidates(&self, aabb: &Aabb) -> Candidates {
        let mut c = Candidates {
            ids: [0; MAX_CANDIDATES],
            len: 0,
            overflow: false,
        };
        self.for_each(aabb, |i| {
            if c.len < MAX_CANDIDATES {
                c.ids[c.len] = i as u32;
                c.len += 1;
            } else {
                c.overflow = true;
            }
        });
        c
    }

    /// The BVH, for nearest-surface searches.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }
}
