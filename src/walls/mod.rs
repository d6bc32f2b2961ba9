//! Bodies as parry2d shapes, a BVH over them, and the contact query: when, where and with
//! which normal the particle's disc first touches a body on the curved path of a step.
//!
//! Stages, each a module you can read alone:
//!
//! | module | stage |
//! |---|---|
//! | [`bodies`] | validation of a [`BodyDef`] and its world-frame geometry (parry `Polyline` boundary, signed distance, outline) |
//! | [`sweep`] | closed-form first-entry times of a point moving on a straight chord into a disc or a capsule (segment ⊕ disc) |
//! | [`broad`] | the broad phase: a parry [`Bvh`](parry2d_f64::partitioning::Bvh) over the bodies' AABBs and a fixed-size candidate list |
//! | [`path`] | [`PathSegment`] and the deviation bound of a curve from its chord |
//! | [`contact`] | [`Walls::first_contact`]: branch-and-bound over sub-chords (or, for polynomial paths, the direct search of `direct`), then a bracketed root on the true curve |
//! | `direct` | first entry of a polynomial path into a face's capsule or a circle as the first common point of polynomial inequalities |
//! | [`roots`] | Bernstein-form subdivision: the first point where a few polynomials are all ≤ 0 |
//! | [`proximity`] | [`Walls::nearest`]: the nearest surface and its signed distance |

pub mod bodies;
pub mod broad;
pub mod contact;
mod direct;
pub mod path;
pub mod proximity;
pub mod roots;
pub mod sweep;

use crate::state::{Point2, Vec2};
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};

pub use bodies::WallsError;
pub use path::{ConstantAccelerationPath, LinearPath, PathPolynomial, PathSegment};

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

name_table!(kinds Shape =>
    /// The kinds of body shape, by their scene-file names (`bodies[i].shape`).
    ShapeKind {
        Circle { .. } => "circle",
        Rectangle { .. } => "rectangle",
        ConvexPolygon { .. } => "convex-polygon",
        Polygon { .. } => "polygon",
        Polyline { .. } => "polyline",
    }
);

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::show::{Num, Pt};
        match self {
            Self::Circle { radius } => write!(f, "circle, radius {} m", Num(*radius)),
            Self::Rectangle { width, height } => {
                write!(f, "rectangle {} m × {} m", Num(*width), Num(*height))
            }
            Self::ConvexPolygon { vertices } => {
                write!(f, "convex polygon, {} vertices", vertices.len())
            }
            Self::Polygon { vertices } => write!(f, "polygon, {} vertices", vertices.len()),
            Self::Polyline { vertices } => match (vertices.first(), vertices.last()) {
                (Some(a), Some(b)) => write!(
                    f,
                    "polyline, {} vertices, {} to {}",
                    vertices.len(),
                    Pt(*a),
                    Pt(*b)
                ),
                _ => f.write_str("polyline, 0 vertices"),
            },
        }
    }
}

/// The radius with which a particle touches walls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ContactRadius {
    /// Contact when the centre comes within d/2 of the surface (the default).
    #[default]
    Actual,
    /// Contact when the centre reaches the surface (a point particle for the walls; drag and
    /// inertia still use d). For collection efficiency without interception (S1).
    Point,
}

name_table!(unit ContactRadius { Actual => "actual", Point => "point" });

/// One body placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDef {
    pub shape: Shape,
    /// Position of the body origin (m).
    pub position: Point2,
    /// Rotation of the body frame, counter-clockwise (rad).
    pub rotation: f64,
}

/// The first touch of the particle's disc with a body during a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Step parameter θ ∈ [0, 1] of the contact (time = t₀ + θ·duration).
    pub theta: f64,
    /// Index of the body touched (order of the slice given to [`Walls::new`]).
    pub body: usize,
    /// Contact point on the wall surface (m).
    pub point: Point2,
    /// Unit normal at the contact, out of the wall, towards the particle centre.
    pub normal: Vec2,
    /// Centre position at contact (m); its distance to the body is the radius within `tol`.
    pub centre: Point2,
}

/// The nearest body surface to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proximity {
    /// Index of the body.
    pub body: usize,
    /// Signed distance from the point to the body surface (m), negative inside a solid body.
    pub distance: f64,
    /// Nearest point on the body surface (m).
    pub point: Point2,
    /// Unit normal of the surface at `point`, out of the body (for an open polyline: towards the
    /// query point).
    pub normal: Vec2,
}

/// All bodies of a scene, in world coordinates, with a BVH over them.
#[derive(Clone, Debug)]
pub struct Walls {
    bodies: Vec<bodies::Body>,
    broad: broad::BroadPhase,
}

impl Walls {
    /// Validates and places the bodies and builds the BVH. Errors name the body index.
    pub fn new(defs: &[BodyDef]) -> Result<Self, WallsError> {
        let bodies = defs
            .iter()
            .enumerate()
            .map(|(i, d)| bodies::Body::new(i, d))
            .collect::<Result<Vec<_>, _>>()?;
        let broad = broad::BroadPhase::new(bodies.iter().map(|b| b.aabb));
        Ok(Self { bodies, broad })
    }

    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether a disc of radius `radius` (m) whose centre stays in the box `bx` (m) may come
    /// within the contact tolerance `tol` (m) of a body: false means that
    /// [`first_contact`](Self::first_contact) of any path inside the box, with this radius and
    /// tolerance, is `None` (a contact needs a distance ≤ radius + tol, with tol raised as the
    /// query raises it; a negative or NaN radius touches nothing, as there). One walk of the
    /// BVH, stopped at the first body met; the box is loosened by radius + twice the
    /// tolerance, so the bodies' bounding boxes need not be tight to the last ulp.
    pub fn may_touch(&self, bx: &Aabb, radius: f64, tol: f64) -> bool {
        // Every point of the box is at least as large as the query's ends: its floor is higher.
        let scale = bx.mins.coords.amax().max(bx.maxs.coords.amax()).max(radius);
        let pad = radius + 2.0 * contact::working_tolerance(tol, scale);
        if pad.is_nan() || pad < 0.0 {
            return false;
        }
        self.broad.any(&bx.loosened(pad))
    }

    /// Whether there are no bodies.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// The placed body `i` (world-frame geometry), if any.
    pub fn body(&self, i: usize) -> Option<&bodies::Body> {
        self.bodies.get(i)
    }

    /// The first solid body (circle, rectangle, polygon) whose inside holds `p`: signed
    /// distance to its surface < 0, so a point on the surface is outside. An open polyline has
    /// no inside and never holds a point.
    pub fn solid_body_at(&self, p: &Point2) -> Option<usize> {
        let q = Aabb::new(*p, *p);
        self.bodies
            .iter()
            .position(|b| b.is_solid() && b.meets(&q) && b.project(p).distance < 0.0)
    }

    /// Axis-aligned bounds `(min, max)` of all bodies (m); `None` without bodies.
    pub fn aabb(&self) -> Option<(Point2, Point2)> {
        let mut it = self.bodies.iter();
        let first = it.next()?.aabb;
        let all = it.fold(first, |acc: Aabb, b| merged(&acc, &b.aabb));
        Some((all.mins, all.maxs))
    }

    /// A closed outline of body `i` for plotting (first point repeated at the end); the vertex
    /// list of an open polyline. Circles get `segments_per_circle` (at least 3) segments.
    /// Empty for an index out of range.
    pub fn body_outline(&self, i: usize, segments_per_circle: usize) -> Vec<Point2> {
        self.bodies
            .get(i)
            .map(|b| b.outline(segments_per_circle))
            .unwrap_or_default()
    }
}

impl Walls {
    /// Curvature (1/m) of the path of a centre kept at `contact_radius` (m) from the wall while
    /// it moves over the contact `c`: 1/(R + r) on a circle of radius R, 1/r at a convex vertex
    /// (∞ for point contact) and at any vertex of an open polyline, 0 on a face or at a concave
    /// vertex. (The centripetal term of [`crate::physics::rest`].)
    pub fn centre_path_curvature(&self, c: &Contact, contact_radius: f64) -> f64 {
        let Some(b) = self.bodies.get(c.body) else {
            return 0.0;
        };
        match &b.geometry {
            bodies::Geometry::Circle { radius, .. } => 1.0 / (radius + contact_radius),
            bodies::Geometry::Poly {
                line,
                solid,
                convex,
            } => {
                let scale = c.point.coords.amax().max(contact_radius);
                let at = line
                    .vertices()
                    .iter()
                    .position(|v| (v - c.point).norm() <= 1e-12 * scale);
                match at {
                    Some(k) if !*solid || convex.get(k).copied().unwrap_or(true) => {
                        1.0 / contact_radius
                    }
                    _ => 0.0,
                }
            }
        }
    }
}

fn merged(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb::new(a.mins.inf(&b.mins), a.maxs.sup(&b.maxs))
}
