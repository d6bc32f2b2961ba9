//! The direct contact search for polynomial paths (Bernstein roots) against the general branch
//! and bound over sub-chords (`Walls::first_contact_by_chords`) and against the documented
//! guarantee checked on a fine grid with textbook distance functions.

use proptest::prelude::*;
use ricochet::state::{Point2, Vec2};
use ricochet::walls::{BodyDef, PathSegment, Shape, Walls};

mod common;
use common::paths::{Quartic, box_sdf};

fn body(shape: Shape, x: f64, y: f64, rotation: f64) -> BodyDef {
    BodyDef {
        shape,
        position: Point2::new(x, y),
        rotation,
    }
}

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// Distance from q to the segment [a, b].
fn seg_dist(q: &Point2, a: &Point2, b: &Point2) -> f64 {
    let ab = b - a;
    let u = ((q - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (q - (a + ab * u)).norm()
}

/// A scene with every hot feature: a circle, a turned box (solid polygon), an open polyline
/// of three segments (zero thickness, both sides walls).
struct Scene {
    walls: Walls,
    circle: (Point2, f64),
    bx: (Point2, f64, f64, f64),
    line: [Point2; 4],
}

impl Scene {
    fn new(a: f64) -> Self {
        let circle = (p(0.25, 0.1), 0.08);
        let bx = (p(-0.2, -0.15), a, 0.12, 0.03);
        let line = [p(-0.5, 0.3), p(-0.1, 0.35), p(0.2, 0.28), p(0.6, 0.4)];
        let walls = Walls::new(&[
            body(
                Shape::Circle { radius: circle.1 },
                circle.0.x,
                circle.0.y,
                0.0,
            ),
            body(
                Shape::Rectangle {
                    width: 2.0 * bx.2,
                    height: 2.0 * bx.3,
                },
                bx.0.x,
                bx.0.y,
                bx.1,
            ),
            body(
                Shape::Polyline {
                    vertices: line.to_vec(),
                },
                0.0,
                0.0,
                0.0,
            ),
        ])
        .unwrap();
        Self {
            walls,
            circle,
            bx,
            line,
        }
    }

    /// Distance from q to the nearest surface (signed inside the solids).
    fn dist(&self, q: &Point2) -> f64 {
        let c = (q - self.circle.0).norm() - self.circle.1;
        let b = box_sdf(q, &self.bx.0, self.bx.1, self.bx.2, self.bx.3);
        let l = (0..3)
            .map(|i| seg_dist(q, &self.line[i], &self.line[i + 1]))
            .fold(f64::INFINITY, f64::min);
        c.min(b).min(l)
    }
}

fn quartic(x0: (f64, f64), c: [(f64, f64); 4]) -> Quartic {
    Quartic {
        c: [
            Vec2::new(x0.0, x0.1),
            Vec2::new(c[0].0, c[0].1),
            Vec2::new(c[1].0, c[1].1),
            Vec2::new(c[2].0, c[2].1),
            Vec2::new(c[3].0, c[3].1),
        ],
        duration: 0.01,
        direct: true,
    }
}

#[test]
fn straight_descent_onto_a_polyline_face_hits_at_the_analytic_theta() {
    // Wall y = 0, x ∈ [0, 1]; from y = 3 mm straight down at dy/dθ = −6 mm with r = 1 mm:
    // the centre reaches y = r at θ = 2/6.
    let w = Walls::new(&[body(
        Shape::Polyline {
            vertices: vec![p(0.0, 0.0), p(1.0, 0.0)],
        },
        0.0,
        0.0,
        0.0,
    )])
    .unwrap();
    let z = Vec2::zeros();
    let path = Quartic {
        c: [Vec2::new(0.4, 3e-3), Vec2::new(0.0, -6e-3), z, z, z],
        duration: 1e-3,
        direct: true,
    };
    let r = 1e-3;
    let tol = 1e-6 * r;
    let c = w.first_contact(&path, r, tol).expect("hit");
    assert!((c.theta - 2.0 / 6.0).abs() * 6e-3 <= tol, "{c:?}");
    assert!((c.normal - Vec2::new(0.0, 1.0)).norm() < 1e-12);
    // Starting touching and moving away: no contact; the same with the wall slightly curved
    // back towards the particle at the end of the step but staying clear by 10 τ.
    let away = Quartic {
        c: [Vec2::new(0.4, r), Vec2::new(0.0, 6e-3), z, z, z],
        duration: 1e-3,
        direct: true,
    };
    assert_eq!(w.first_contact(&away, r, tol), None);
    let back = Quartic {
        c: [
            Vec2::new(0.4, r),
            Vec2::new(0.0, 1e-3),
            Vec2::new(0.0, -1e-3 + 10.0 * tol),
            z,
            z,
        ],
        duration: 1e-3,
        direct: true,
    };
    assert_eq!(w.first_contact(&back, r, tol), None);
    assert_eq!(w.first_contact_by_chords(&back, r, tol), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    /// Random quartic paths among a circle, a turned box and a polyline: the direct search
    /// meets the guarantee on a fine grid and returns the contact of the general search, to
    /// within the tolerance divided by the sine of the incidence angle.
    #[test]
    fn direct_search_agrees_with_the_chord_search_and_the_guarantee(
        c1 in (-0.6f64..0.6, -0.6f64..0.6), c2 in (-0.5f64..0.5, -0.5f64..0.5),
        c3 in (-0.3f64..0.3, -0.3f64..0.3), c4 in (-0.2f64..0.2, -0.2f64..0.2),
        x0 in (-0.4f64..0.4, -0.4f64..0.4), r in 1e-4f64..0.02, a in 0.0f64..3.0,
    ) {
        let scene = Scene::new(a);
        let path = quartic(x0, [c1, c2, c3, c4]);
        let tol = 1e-6 * r;
        let g = |th: f64| scene.dist(&path.position(th)) - r;
        prop_assume!(g(0.0) > tol);
        let got = scene.walls.first_contact(&path, r, tol);
        let old = scene.walls.first_contact_by_chords(&path, r, tol);
        let end = got.map_or(1.0, |c| c.theta);
        let n = 5_000;
        for i in 0..n {
            let th = end * i as f64 / n as f64;
            prop_assert!(g(th) >= -tol, "g({th}) = {} before the answer {got:?}", g(th));
        }
        match (got, old) {
            (Some(c), Some(o)) => {
                prop_assert!(g(c.theta).abs() <= tol, "g at contact = {}", g(c.theta));
                prop_assert!(((c.centre - c.point).norm() - r).abs() <= tol);
                let v = path.velocity(c.theta);
                prop_assert!(c.normal.dot(&v) <= 1e-9 * v.norm());
                let sin = (-c.normal.dot(&v) / v.norm()).max(1e-300);
                if sin > 1e-3 {
                    prop_assert_eq!(c.body, o.body);
                    let d = (c.centre - o.centre).norm();
                    prop_assert!(d <= 2.0 * tol / sin, "centres {d} apart, sin {sin}: {c:?} {o:?}");
                }
            }
            (None, None) => {}
            (c, o) => {
                // Only a graze within the tolerance band may tell them apart.
                let min = (0..=20_000).map(|i| g(i as f64 / 20_000.0)).fold(f64::INFINITY, f64::min);
                prop_assert!(min.abs() <= 2.0 * tol, "direct {c:?}, chords {o:?}, min g {min}");
            }
        }
    }
}
