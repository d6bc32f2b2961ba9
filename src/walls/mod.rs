//! Bodies as parry2d shapes, a BVH over them, and the contact query: when, where and with
//! which normal the particle's disc first touches a body on the curved path of a step.

use crate::state::Point2;

/// A body's shape in its own frame (m). The body frame is placed by [`BodyDef::position`]
/// and [`BodyDef::rotation`].
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A circle of the given radius centred at the body origin.
    Circle { radius: f64 },
    /// An axis-aligned (in the body frame) rectangle centred at the body origin.
    Rectangle { width: f64, height: f64 },
    /// A convex polygon, vertices in order (either orientation).
    ConvexPolygon { vertices: Vec<Point2> },
    /// A closed simple polygon, possibly concave, with a solid interior.
    Polygon { vertices: Vec<Point2> },
    /// An open polyline of zero thickness (both sides are walls), e.g. channel walls.
    Polyline { vertices: Vec<Point2> },
}

/// One body placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDef {
    pub shape: Shape,
    /// Position of the body origin (m).
    pub position: Point2,
    /// Rotation of the body frame, counter-clockwise (rad).
    pub rotation: f64,
}
