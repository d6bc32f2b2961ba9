//! The broad phase: a parry [`Bvh`] over the bodies' AABBs.
//!
//! A query box is tested against O(log n) nodes for a bank of n well-separated bodies; the
//! candidates it yields are kept in a fixed-size array so the hot path allocates nothing.

use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};

use crate::state::Point2;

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

    /// Whether any body's AABB meets `aabb` (stops at the first; false for a NaN box).
    #[inline]
    pub fn any(&self, aabb: &Aabb) -> bool {
        let mut met = false;
        self.bvh.traverse(|node| {
            if !node.aabb().intersects(aabb) {
                TraversalAction::Prune
            } else if node.leaf_data().is_some() {
                met = true;
                TraversalAction::EarlyExit
            } else {
                TraversalAction::Continue
            }
        });
        met
    }

    /// The bodies whose AABBs meet `aabb`.
    #[inline]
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

/// Visits the pairs (i, j), i < j, of edges of the closed polygon `v` (edge i runs from vertex i
/// to vertex i + 1, the last back to vertex 0) whose bounding boxes, each grown by `pad`, meet
/// — in lexicographic order, so the first pair `f` accepts is the one an all-pairs loop would
/// find — until `f` returns `Some`. Every pair of edges that share a point is visited.
///
/// A BVH over the edge boxes makes this O(n log n) for polygons whose edges are short against
/// the polygon (each box meets a bounded number of others), where the all-pairs loop is O(n²).
pub fn first_edge_pair<T>(
    v: &[Point2],
    pad: f64,
    mut f: impl FnMut(usize, usize) -> Option<T>,
) -> Option<T> {
    let n = v.len();
    let edge_box = |i: usize| {
        let (a, b) = (v[i], v[(i + 1) % n]);
        Aabb::new(a.inf(&b), a.sup(&b)).loosened(pad)
    };
    let broad = BroadPhase::new((0..n).map(edge_box));
    let mut near = Vec::new();
    for i in 0..n {
        near.clear();
        broad.for_each(&edge_box(i), |j| {
            if j > i {
                near.push(j);
            }
        });
        near.sort_unstable();
        if let Some(t) = near.iter().find_map(|&j| f(i, j)) {
            return Some(t);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular `n`-gon of radius 1.
    fn ngon(n: usize) -> Vec<Point2> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(t.cos(), t.sin())
            })
            .collect()
    }

    #[test]
    fn edge_pairs_of_a_large_polygon_are_few_and_include_the_neighbours() {
        // An all-pairs loop would visit n(n-1)/2 ≈ 2·10¹⁰ pairs; a regular polygon's edge
        // boxes meet only their neighbours' (and, near the axes, one more on either side).
        let n = 200_000;
        let v = ngon(n);
        let mut pairs = 0usize;
        let mut neighbours = 0usize;
        let none: Option<()> = first_edge_pair(&v, 1e-12, |i, j| {
            assert!(i < j);
            pairs += 1;
            neighbours += usize::from(j == i + 1 || (i == 0 && j == n - 1));
            None
        });
        assert!(none.is_none());
        assert_eq!(neighbours, n, "every edge meets its two neighbours");
        assert!(pairs < 3 * n, "{pairs} pairs visited for n = {n}");
    }

    #[test]
    fn the_first_pair_is_the_lexicographically_first() {
        // A bow tie: edges 0 and 2 cross; all-pairs order finds (0, 1) first among all
        // visited, (0, 2) first among crossing ones.
        let v = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 0.0),
            Point2::new(0.0, 1.0),
        ];
        assert_eq!(first_edge_pair(&v, 0.0, |i, j| Some((i, j))), Some((0, 1)));
        let crossing = |i: usize, j: usize| (j == i + 2).then_some((i, j));
        assert_eq!(first_edge_pair(&v, 0.0, crossing), Some((0, 2)));
    }
}
