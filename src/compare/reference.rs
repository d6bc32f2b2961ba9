//! The reference geometry of a comparison (module doc of [`crate::compare`], "Reference
//! geometry"): leading edge, length scale R, axis and crossing station from scene A's bodies.

use serde::Serialize;

use super::CompareError;
use crate::scene::Scene;
use crate::state::Point2;
use crate::world::World;

/// The reference geometry taken from body 0 of scene A (m); for a flat body 0 from the box of
/// all bodies (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// Leading edge x_le (smallest x of the body).
    pub leading_edge_x: f64,
    /// Length scale R (half the body's height).
    pub length: f64,
    /// Axis y_c and crossing station x_c (centre of the body's bounding box).
    pub axis_y: f64,
    pub station_x: f64,
}

pub(super) fn reference_of(world: &World, scene: &Scene) -> Result<Reference, CompareError> {
    let body = world.walls.body(0).ok_or_else(|| CompareError::NoBody {
        scene: scene.source.path.clone(),
    })?;
    let (b0, all) = (
        (body.aabb.mins, body.aabb.maxs),
        world
            .walls
            .aabb()
            .unwrap_or((body.aabb.mins, body.aabb.maxs)),
    );
    let r = reference_box(b0, all).ok_or_else(|| CompareError::FlatBody {
        scene: scene.source.path.clone(),
    })?;
    Ok(r)
}

/// The reference geometry from body 0's box `b0` (min, max), or — when body 0 has no height (a
/// flat wall: a horizontal polyline) — from the box `all` of every body (the channel: the gap
/// between its walls); when that too has no height, R is half its width. `None` when the box
/// has no size at all.
fn reference_box(b0: (Point2, Point2), all: (Point2, Point2)) -> Option<Reference> {
    let height = |(lo, hi): (Point2, Point2)| hi.y - lo.y;
    let (lo, hi) = if height(b0) > 0.0 { b0 } else { all };
    let half = if hi.y > lo.y {
        0.5 * (hi.y - lo.y)
    } else {
        0.5 * (hi.x - lo.x)
    };
    (half > 0.0).then(|| Reference {
        leading_edge_x: lo.x,
        length: half,
        axis_y: 0.5 * (lo.y + hi.y),
        station_x: 0.5 * (lo.x + hi.x),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2 {
        Point2::new(x, y)
    }

    #[test]
    fn a_body_with_height_sets_the_reference_alone() {
        // S2's cylinder, R = 0.05 m, beside a taller body.
        let r = reference_box(
            (p(-0.05, -0.05), p(0.05, 0.05)),
            (p(-0.05, -0.3), p(1.0, 0.3)),
        );
        assert_eq!(
            r,
            Some(Reference {
                leading_edge_x: -0.05,
                length: 0.05,
                axis_y: 0.0,
                station_x: 0.0
            })
        );
    }

    #[test]
    fn a_flat_wall_takes_the_box_of_all_bodies_then_its_width() {
        // The channel: walls y = ±5 mm from x = 0 to 1 m. R is the half gap, y_c the axis.
        let r = reference_box(
            (p(0.0, -0.005), p(1.0, -0.005)),
            (p(0.0, -0.005), p(1.0, 0.005)),
        )
        .unwrap();
        assert_eq!((r.leading_edge_x, r.axis_y, r.station_x), (0.0, 0.0, 0.5));
        assert!((r.length - 0.005).abs() < 1e-15, "{}", r.length);
        // One flat plate: half its length.
        let plate = (p(0.2, 0.1), p(0.6, 0.1));
        let r = reference_box(plate, plate).unwrap();
        assert!((r.length - 0.2).abs() < 1e-15 && r.axis_y == 0.1, "{r:?}");
        // No extent at all.
        assert_eq!(
            reference_box((p(1.0, 1.0), p(1.0, 1.0)), (p(1.0, 1.0), p(1.0, 1.0))),
            None
        );
    }
}
