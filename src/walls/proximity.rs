//! The nearest body surface to a point: best-first descent of the BVH with pruning by the
//! distance from the point to a node's AABB, which bounds the distance to everything inside.

use super::{Proximity, Walls};
use crate::state::Point2;
use parry2d_f64::partitioning::TraversalAction;
use parry2d_f64::query::PointQuery;

impl Walls {
    /// Nearest body surface to `p` with signed distance ≤ `max_distance` (m), or `None`.
    ///
    /// Bodies are ranked by signed distance, so a point inside a solid body reports that body
    /// (negative distance) even if another surface is closer in absolute terms. `None` for a
    /// non-finite `p` or a NaN `max_distance`.
    pub fn nearest(&self, p: &Point2, max_distance: f64) -> Option<Proximity> {
        if !(p.x.is_finite() && p.y.is_finite()) || max_distance.is_nan() {
            return None;
        }
        let mut best: Option<Proximity> = None;
        self.broad.bvh().traverse(|node| {
            // Any body in the node has signed distance ≥ −∞ but *unsigned* distance ≥ the AABB
            // distance; a body can beat `best` only if the AABB distance ≤ max(best, 0).
            let bound = best.map_or(max_distance, |b| b.distance.max(0.0).min(max_distance));
            if node.aabb().distance_to_local_point(p, true) > bound {
                return TraversalAction::Prune;
            }
            if let Some(i) = node.leaf_data() {
                let i = i as usize;
                let pr = self.bodies[i].project(p);
                if pr.distance <= max_distance && best.is_none_or(|b| pr.distance < b.distance) {
                    best = Some(Proximity {
                        body: i,
                        distance: pr.distance,
                        point: pr.point,
                        normal: pr.normal,
                    });
                }
            }
            TraversalAction::Continue
        });
        best
    }
}
