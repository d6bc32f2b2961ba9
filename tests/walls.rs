//! Contact and proximity queries against analytic expectations.

use parry2d_f64::bounding_volume::Aabb;
use proptest::prelude::*;
use ricochet::state::{Point2, Vec2};
use ricochet::walls::{
    BodyDef, ConstantAccelerationPath, LinearPath, PathSegment, Shape, Walls, WallsError,
};
use std::hint::black_box;

mod common;
use common::paths::{Quartic, box_sdf};

/// Counts heap allocations made by the current thread (to check the hot path allocates nothing).
struct CountingAlloc;

thread_local! {
    static ALLOCS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

unsafe impl std::alloc::GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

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

fn close(a: f64, b: f64, eps: f64) -> bool {
    (a - b).abs() <= eps
}

#[test]
fn straight_line_into_rectangle_face_hits_at_gap_minus_radius_over_speed() {
    // Face x = −0.1 of a 0.2 × 0.1 rectangle; centre starts at x = −1, 10 m/s along +x.
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 0.2,
            height: 0.1,
        },
        0.0,
        0.0,
        0.0,
    )])
    .unwrap();
    let r = 1e-3;
    let tol = 1e-6 * r;
    let path = LinearPath {
        start: p(-1.0, 0.01),
        velocity: Vec2::new(10.0, 0.0),
        duration: 0.2,
    };
    let c = w.first_contact(&path, r, tol).expect("hit");
    let gap = 0.9;
    let t = (gap - r) / 10.0;
    // |Δt|·|v_n| is the centre's error along the normal.
    assert!(
        close(c.theta * 0.2, t, tol / 10.0),
        "{} vs {}",
        c.theta * 0.2,
        t
    );
    assert!(close(c.centre.x, -0.1 - r, tol) && c.centre.y == 0.01);
    assert!(close(c.point.x, -0.1, 1e-15) && close(c.point.y, 0.01, 1e-15));
    assert!(close(c.normal.x, -1.0, 1e-12) && close(c.normal.y, 0.0, 1e-12));
    assert_eq!(c.body, 0);
}

#[test]
fn straight_line_into_circle_hits_at_quadratic_root() {
    // |x0 + v t − C|² = (R + r)²  ⇒  |v|² t² + 2 (w·v) t + |w|² − (R + r)² = 0, w = x0 − C.
    let (cx, cy, big_r) = (0.3, -0.1, 0.05);
    let w = Walls::new(&[body(Shape::Circle { radius: big_r }, cx, cy, 0.0)]).unwrap();
    let r = 2e-3;
    let tol = 1e-6 * r;
    let (x0, y0, vx, vy, dur) = (-0.2, -0.13, 20.0, 3.0, 0.05);
    let (wx, wy) = (x0 - cx, y0 - cy);
    let a = vx * vx + vy * vy;
    let b = 2.0 * (wx * vx + wy * vy);
    let cc = wx * wx + wy * wy - (big_r + r) * (big_r + r);
    let t = (-b - (b * b - 4.0 * a * cc).sqrt()) / (2.0 * a);
    assert!(t > 0.0 && t < dur);
    let path = LinearPath {
        start: p(x0, y0),
        velocity: Vec2::new(vx, vy),
        duration: dur,
    };
    let c = w.first_contact(&path, r, tol).expect("hit");
    let centre = p(x0 + vx * t, y0 + vy * t);
    assert!(
        (c.centre - centre).norm() <= 10.0 * tol,
        "{:?} vs {centre:?}",
        c.centre
    );
    let n = (centre - p(cx, cy)) / (big_r + r);
    assert!((c.normal - n).norm() < 1e-6);
    assert!((c.point - (p(cx, cy) + n * big_r)).norm() < 10.0 * tol);
    assert!(close((c.centre - p(cx, cy)).norm() - big_r, r, tol));
}

#[test]
fn parabolic_path_contact_is_the_quadratic_root_not_the_chord() {
    // Floor y = 0 (top face of a wide rectangle). y(t) = y0 + v t − g t²/2 reaches r at
    // t = (v + √(v² + 2g(y0 − r)))/g with v = −0.5 (downwards); x(t) = u t.
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 4.0,
            height: 0.1,
        },
        0.0,
        -0.05,
        0.0,
    )])
    .unwrap();
    let r = 1e-3;
    let tol = 1e-6 * r;
    let (y0, u, v, g, dur) = (0.1, 1.0, -0.5, 9.81, 0.2);
    let path = ConstantAccelerationPath {
        start: p(0.0, y0),
        velocity: Vec2::new(u, v),
        acceleration: Vec2::new(0.0, -g),
        duration: dur,
    };
    let t = (v + (v * v + 2.0 * g * (y0 - r)).sqrt()) / g;
    assert!(t > 0.0 && t < dur);
    let c = w.first_contact(&path, r, tol).expect("hit");
    let vn = (v - g * t).abs();
    assert!(
        close(c.theta * dur, t, tol / vn),
        "{} vs {t}",
        c.theta * dur
    );
    assert!(close(c.centre.y, r, tol) && close(c.centre.x, u * t, tol));
    assert!(close(c.normal.y, 1.0, 1e-12));
    // The chord from y(0) to y(T) reaches y = r at θ_ch = (y0 − r)/(y0 − y(T)); there the true
    // curve is far from touching.
    let y_end = path.position(1.0).y;
    let theta_ch = (y0 - r) / (y0 - y_end);
    let miss = path.position(theta_ch).y - r;
    assert!(miss.abs() > 1e3 * tol, "chord answer off by {miss} m only");
    assert!((c.theta - theta_ch).abs() * dur * vn > 1e3 * tol);
}

#[test]
fn no_tunnelling_through_a_thin_plate_or_a_zero_thickness_wall_at_10_km_s() {
    let r = 1e-5;
    let tol = 1e-6 * r;
    // 10 km/s for 1e-4 s: a 1 m step, straight through the wall position x = 0.5.
    let path = LinearPath {
        start: p(0.0, 0.003),
        velocity: Vec2::new(1e4, 0.0),
        duration: 1e-4,
    };
    let plate = Walls::new(&[body(
        Shape::Rectangle {
            width: 1e-3,
            height: 0.1,
        },
        0.5,
        0.0,
        0.0,
    )])
    .unwrap();
    let c = plate
        .first_contact(&path, r, tol)
        .expect("the 1 mm plate must be hit");
    assert!(close(c.centre.x, 0.5 - 0.5e-3 - r, tol));
    assert!(close(c.theta, 0.5 - 0.5e-3 - r, tol));
    assert!(close(c.normal.x, -1.0, 1e-12));
    let line = Walls::new(&[body(
        Shape::Polyline {
            vertices: vec![p(0.5, -0.05), p(0.5, 0.05)],
        },
        0.0,
        0.0,
        0.0,
    )])
    .unwrap();
    let c = line
        .first_contact(&path, r, tol)
        .expect("the zero-thickness wall must be hit");
    assert!(close(c.centre.x, 0.5 - r, tol));
    assert!(close(c.normal.x, -1.0, 1e-12));
    // From the other side too: both sides of a polyline are walls.
    let back = LinearPath {
        start: p(1.0, 0.003),
        velocity: Vec2::new(-1e4, 0.0),
        duration: 1e-4,
    };
    let c = line
        .first_contact(&back, r, tol)
        .expect("hit from the right");
    assert!(close(c.centre.x, 0.5 + r, tol) && close(c.normal.x, 1.0, 1e-12));
}

#[test]
fn vertex_hit_gets_the_vertex_normal() {
    // Square of side 0.1; the centre moves along y = 0.08 towards −x with r = 0.04: the disc
    // meets the corner (0.05, 0.05) first, at x_c = 0.05 + √(r² − 0.03²).
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 0.1,
            height: 0.1,
        },
        0.0,
        0.0,
        0.0,
    )])
    .unwrap();
    let r = 0.04;
    let tol = 1e-6 * r;
    let path = LinearPath {
        start: p(0.3, 0.08),
        velocity: Vec2::new(-1.0, 0.0),
        duration: 1.0,
    };
    let c = w.first_contact(&path, r, tol).expect("hit");
    let xc = 0.05 + (r * r - 0.03f64 * 0.03).sqrt();
    assert!(close(c.centre.x, xc, 10.0 * tol), "{} vs {xc}", c.centre.x);
    assert!((c.point - p(0.05, 0.05)).norm() < 1e-12);
    let n = (c.centre - p(0.05, 0.05)).normalize();
    assert!((c.normal - n).norm() < 1e-12);
    assert!((n - Vec2::new(xc - 0.05, 0.03) / r).norm() < 1e-6);
}

#[test]
fn starting_in_contact_and_moving_away_is_not_a_contact() {
    let r = 1e-3;
    let tol = 1e-6 * r;
    let w = Walls::new(&[
        body(Shape::Circle { radius: 0.05 }, 0.0, 0.0, 0.0),
        body(
            Shape::Rectangle {
                width: 0.2,
                height: 0.1,
            },
            1.0,
            0.0,
            0.0,
        ),
    ])
    .unwrap();
    let away = LinearPath {
        start: p(-0.05 - r, 0.0),
        velocity: Vec2::new(-5.0, 1.0),
        duration: 0.01,
    };
    assert_eq!(w.first_contact(&away, r, tol), None);
    // Touching the rectangle's left face from outside and leaving along a curve.
    let away = ConstantAccelerationPath {
        start: p(0.9 - r, 0.0),
        velocity: Vec2::new(-2.0, 0.5),
        acceleration: Vec2::new(0.0, -9.81),
        duration: 0.05,
    };
    assert_eq!(w.first_contact(&away, r, tol), None);
    // Same start moving in: a contact at θ = 0.
    let into = LinearPath {
        start: p(0.9 - r, 0.0),
        velocity: Vec2::new(2.0, 0.5),
        duration: 0.01,
    };
    let c = w
        .first_contact(&into, r, tol)
        .expect("moving in from contact");
    assert!(c.theta <= tol / (2.0 * 0.01) && c.body == 1);
}

#[test]
fn a_bounce_that_comes_back_in_the_same_step_is_found() {
    // Leaves the floor y = 0 (in contact) with v_y = 1 m/s under g: back at t = 2v/g.
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 4.0,
            height: 0.1,
        },
        0.0,
        -0.05,
        0.0,
    )])
    .unwrap();
    let r = 1e-3;
    let tol = 1e-6 * r;
    let (v, g, dur) = (1.0, 9.81, 0.3);
    let path = ConstantAccelerationPath {
        start: p(0.0, r),
        velocity: Vec2::new(0.5, v),
        acceleration: Vec2::new(0.0, -g),
        duration: dur,
    };
    let c = w.first_contact(&path, r, tol).expect("comes back");
    let t = 2.0 * v / g;
    assert!(close(c.theta * dur, t, tol / v), "{} vs {t}", c.theta * dur);
}

#[test]
fn moving_parallel_at_radius_plus_two_tol_or_sliding_is_not_a_contact() {
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 2.0,
            height: 0.1,
        },
        0.0,
        -0.05,
        0.0,
    )])
    .unwrap();
    let r = 1e-3;
    let tol = 1e-6 * r;
    for y in [r + 2.0 * tol, r, r - 0.25 * tol] {
        let path = LinearPath {
            start: p(-0.5, y),
            velocity: Vec2::new(30.0, 0.0),
            duration: 0.02,
        };
        assert_eq!(w.first_contact(&path, r, tol), None, "y − r = {}", y - r);
    }
}

/// A wedge of two polyline segments at 10° with the corner at the origin, opening to +x.
/// Returns the walls, the unit directions of the upper and lower walls and their normals into
/// the wedge.
fn wedge() -> (Walls, Vec2, Vec2, Vec2, Vec2) {
    let (s, c) = 5f64.to_radians().sin_cos();
    let upper = Vec2::new(c, s);
    let lower = Vec2::new(c, -s);
    let w = Walls::new(&[body(
        Shape::Polyline {
            vertices: vec![Point2::from(upper), p(0.0, 0.0), Point2::from(lower)],
        },
        0.0,
        0.0,
        0.0,
    )])
    .unwrap();
    (w, upper, lower, Vec2::new(s, -c), Vec2::new(s, c))
}

#[test]
fn concave_corner_flying_in_hits_the_upper_wall_at_the_analytic_point() {
    let (w, upper, _, nu, _) = wedge();
    let r = 1e-3;
    let tol = 1e-6 * r;
    let c0 = p(0.5, 0.01);
    let v = Vec2::new(-10.0, 0.0);
    let path = LinearPath {
        start: c0,
        velocity: v,
        duration: 0.1,
    };
    // (c0 + v t)·n_u = r  ⇒  t = (r − c0·n_u)/(v·n_u).
    let t = (r - c0.coords.dot(&nu)) / v.dot(&nu);
    let c = w.first_contact(&path, r, tol).expect("hit");
    assert!(close(c.theta * 0.1, t, tol / v.dot(&nu).abs()));
    assert!((c.normal - nu).norm() < 1e-9);
    let centre = c0 + v * t;
    assert!((c.point - (centre - nu * r)).norm() < 10.0 * tol);
    assert!(c.point.coords.dot(&upper) > 0.0);
}

#[test]
fn concave_corner_sliding_along_one_wall_hits_the_other() {
    let (w, upper, lower, nu, nl) = wedge();
    let r = 1e-3;
    let tol = 1e-6 * r;
    // In contact with the upper wall, sliding along it into the corner.
    let c0 = Point2::from(upper * 0.5 + nu * r);
    let v = -upper * 10.0;
    let path = LinearPath {
        start: c0,
        velocity: v,
        duration: 0.1,
    };
    let t = (r - c0.coords.dot(&nl)) / v.dot(&nl);
    let c = w.first_contact(&path, r, tol).expect("hit the lower wall");
    assert!((c.normal - nl).norm() < 1e-9, "normal {:?}", c.normal);
    assert!(close(c.theta * 0.1, t, tol / v.dot(&nl).abs()));
    assert!(c.point.coords.dot(&lower) > 0.0);
}

#[test]
fn rotated_rectangle_is_placed_and_turned() {
    let a = 30f64.to_radians();
    let (s, co) = a.sin_cos();
    let (t_hat, n) = (Vec2::new(co, s), Vec2::new(-s, co));
    let w = Walls::new(&[body(
        Shape::Rectangle {
            width: 0.2,
            height: 0.02,
        },
        1.0,
        1.0,
        a,
    )])
    .unwrap();
    let r = 1e-3;
    let tol = 1e-6 * r;
    let c0 = p(1.0, 1.0) + n * 0.3 + t_hat * 0.02;
    let path = LinearPath {
        start: c0,
        velocity: -n * 5.0,
        duration: 0.1,
    };
    let c = w.first_contact(&path, r, tol).expect("hit");
    let t = (0.3 - 0.01 - r) / 5.0;
    assert!(close(c.theta * 0.1, t, tol / 5.0));
    assert!((c.normal - n).norm() < 1e-12);
    assert!((c.point - (p(1.0, 1.0) + n * 0.01 + t_hat * 0.02)).norm() < 10.0 * tol);
    let (lo, hi) = w.aabb().unwrap();
    assert!(close(lo.x, 1.0 - 0.1 * co - 0.01 * s, 1e-15));
    assert!(close(hi.y, 1.0 + 0.1 * s + 0.01 * co, 1e-15));
}

#[test]
fn earliest_of_several_bodies_wins() {
    let w = Walls::new(&[
        body(Shape::Circle { radius: 0.05 }, 1.0, 0.0, 0.0),
        body(Shape::Circle { radius: 0.05 }, 0.5, 0.0, 0.0),
        body(
            Shape::Rectangle {
                width: 0.1,
                height: 1.0,
            },
            2.0,
            0.0,
            0.0,
        ),
    ])
    .unwrap();
    let r = 1e-3;
    let path = LinearPath {
        start: p(0.0, 0.0),
        velocity: Vec2::new(100.0, 0.0),
        duration: 0.03,
    };
    let c = w.first_contact(&path, r, 1e-9).unwrap();
    assert_eq!(c.body, 1);
    assert!(close(c.centre.x, 0.45 - r, 1e-9));
}

#[test]
fn nearest_signed_distance_is_negative_inside_a_solid() {
    let w = Walls::new(&[
        body(
            Shape::Rectangle {
                width: 0.2,
                height: 0.1,
            },
            0.0,
            0.0,
            0.0,
        ),
        body(Shape::Circle { radius: 0.05 }, 1.0, 0.0, 0.0),
        body(
            Shape::Polyline {
                vertices: vec![p(-1.0, 1.0), p(1.0, 1.0)],
            },
            0.0,
            0.0,
            0.0,
        ),
        body(
            Shape::Polygon {
                vertices: vec![
                    p(0., 0.),
                    p(2., 0.),
                    p(2., 1.),
                    p(1., 1.),
                    p(1., 2.),
                    p(0., 2.),
                ],
            },
            3.0,
            0.0,
            0.0,
        ),
    ])
    .unwrap();
    let q = w.nearest(&p(0.07, 0.01), 1.0).unwrap();
    assert_eq!(q.body, 0);
    assert!(close(q.distance, -0.03, 1e-15) && close(q.normal.x, 1.0, 1e-15));
    let q = w.nearest(&p(1.02, 0.0), 1.0).unwrap();
    assert!(q.body == 1 && close(q.distance, -0.03, 1e-15));
    let q = w.nearest(&p(0.3, 1.2), 1.0).unwrap();
    assert!(q.body == 2 && close(q.distance, 0.2, 1e-15) && close(q.normal.y, 1.0, 1e-15));
    let q = w.nearest(&p(0.3, 0.8), 1.0).unwrap();
    assert!(q.body == 2 && close(q.distance, 0.2, 1e-15) && close(q.normal.y, -1.0, 1e-15));
    // Inside the L near its reflex corner (4, 1): the corner is nearest, distance −0.1√2.
    let q = w.nearest(&p(3.9, 0.9), 1.0).unwrap();
    assert!(q.body == 3 && close(q.distance, -0.1 * 2f64.sqrt(), 1e-14));
    // Outside in the notch of the L, near the same corner: positive.
    let q = w.nearest(&p(4.1, 1.1), 1.0).unwrap();
    assert!(q.body == 3 && close(q.distance, 0.1, 1e-14));
    assert_eq!(w.nearest(&p(0.0, 5.0), 1.0), None);
    assert_eq!(w.nearest(&p(f64::NAN, 0.0), 1.0), None);
}

#[test]
fn invalid_shapes_are_rejected_naming_the_body() {
    let ok = body(Shape::Circle { radius: 1.0 }, 0.0, 0.0, 0.0);
    let check = |bad: BodyDef, want: fn(&WallsError) -> bool| {
        let err = Walls::new(&[ok.clone(), ok.clone(), bad]).unwrap_err();
        assert!(want(&err), "{err:?}");
        assert!(err.to_string().starts_with("body 2:"), "{err}");
    };
    let poly = |v: Vec<Point2>| body(Shape::Polygon { vertices: v }, 0.0, 0.0, 0.0);
    let convex = |v: Vec<Point2>| body(Shape::ConvexPolygon { vertices: v }, 0.0, 0.0, 0.0);
    check(
        poly(vec![p(0., 0.), p(1., 0.), p(1., 0.), p(0., 1.)]),
        |e| {
            matches!(
                e,
                WallsError::RepeatedVertex {
                    body: 2,
                    index: 2,
                    other: 1
                }
            )
        },
    );
    check(
        poly(vec![p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.), p(0., 0.)]),
        |e| matches!(e, WallsError::RepeatedVertex { body: 2, .. }),
    );
    check(
        poly(vec![p(0., 0.), p(1., 0.), p(2., 0.), p(1., 1.)]),
        |e| matches!(e, WallsError::CollinearVertices { body: 2, index: 1 }),
    );
    check(poly(vec![p(0., 0.), p(1., 0.), p(2., 0.)]), |e| {
        matches!(e, WallsError::CollinearVertices { body: 2, .. })
    });
    // Bow-tie.
    check(
        poly(vec![p(0., 0.), p(1., 1.), p(1., 0.), p(0., 1.)]),
        |e| {
            matches!(
                e,
                WallsError::SelfIntersecting {
                    body: 2,
                    first: 0,
                    second: 2
                }
            )
        },
    );
    check(
        convex(vec![p(0., 0.), p(2., 0.), p(1., 0.5), p(2., 2.), p(0., 2.)]),
        |e| matches!(e, WallsError::NotConvex { body: 2, index: 2 }),
    );
    check(poly(vec![p(0., 0.), p(1., 0.)]), |e| {
        matches!(
            e,
            WallsError::TooFewVertices {
                body: 2,
                needed: 3,
                got: 2,
                ..
            }
        )
    });
    check(
        body(
            Shape::Polyline {
                vertices: vec![p(0., 0.)],
            },
            0.,
            0.,
            0.,
        ),
        |e| {
            matches!(
                e,
                WallsError::TooFewVertices {
                    body: 2,
                    needed: 2,
                    got: 1,
                    ..
                }
            )
        },
    );
    check(body(Shape::Circle { radius: 0.0 }, 0., 0., 0.), |e| {
        matches!(e, WallsError::NonPositive { body: 2, .. })
    });
    check(body(Shape::Circle { radius: -1.0 }, 0., 0., 0.), |e| {
        matches!(e, WallsError::NonPositive { body: 2, .. })
    });
    check(
        body(
            Shape::Rectangle {
                width: 1.0,
                height: 0.0,
            },
            0.,
            0.,
            0.,
        ),
        |e| {
            matches!(
                e,
                WallsError::NonPositive {
                    body: 2,
                    what: "rectangle height",
                    ..
                }
            )
        },
    );
    check(poly(vec![p(0., 0.), p(1., f64::NAN), p(0., 1.)]), |e| {
        matches!(e, WallsError::NonFinite { body: 2, .. })
    });
    check(
        body(Shape::Circle { radius: 1.0 }, f64::INFINITY, 0., 0.),
        |e| matches!(e, WallsError::NonFinite { body: 2, .. }),
    );
    // Both orientations of a valid convex polygon are accepted.
    let sq = vec![p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.)];
    let mut rev = sq.clone();
    rev.reverse();
    assert!(Walls::new(&[convex(sq), convex(rev)]).is_ok());
}

#[test]
fn outlines_are_closed_and_on_the_surface() {
    let w = Walls::new(&[
        body(Shape::Circle { radius: 0.5 }, 1.0, 2.0, 0.0),
        body(
            Shape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            0.0,
            0.0,
            0.3,
        ),
        body(
            Shape::Polyline {
                vertices: vec![p(0., 0.), p(1., 0.), p(1., 1.)],
            },
            0.0,
            0.0,
            0.0,
        ),
    ])
    .unwrap();
    let o = w.body_outline(0, 16);
    assert_eq!(o.len(), 17);
    assert!(
        o.iter()
            .all(|q| close((q - p(1.0, 2.0)).norm(), 0.5, 1e-15))
    );
    let o = w.body_outline(1, 16);
    assert!(o.len() == 5 && o[0] == o[4]);
    assert_eq!(w.body_outline(2, 16).len(), 3);
    assert!(w.body_outline(7, 16).is_empty());
}

/// Analytic roots of |w + v t|² = R², w = x0 − C.
fn circle_roots(w: Vec2, v: Vec2, rad: f64) -> Option<(f64, f64)> {
    let a = v.norm_squared();
    let b = w.dot(&v);
    let c = w.norm_squared() - rad * rad;
    let disc = b * b - a * c;
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    Some(((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_straight_paths_against_a_random_circle_agree_with_the_quadratic(
        cx in -1.0f64..1.0, cy in -1.0f64..1.0, big_r in 0.01f64..0.5, r in 1e-5f64..0.05,
        ang in 0.0f64..std::f64::consts::TAU, dist in 1.05f64..4.0,
        aim in -1.5f64..1.5, speed in 0.1f64..1e3, dur in 1e-4f64..1.0,
    ) {
        let walls = Walls::new(&[body(Shape::Circle { radius: big_r }, cx, cy, 0.0)]).unwrap();
        let tol = 1e-6 * r;
        let rr = big_r + r;
        // Start outside at dist·(R + r) from the centre, aiming `aim` off the centre direction.
        let start = p(cx, cy) + Vec2::new(ang.cos(), ang.sin()) * (dist * rr);
        let dir = Vec2::new(-(ang + aim).cos(), -(ang + aim).sin());
        let v = dir * speed;
        let path = LinearPath { start, velocity: v, duration: dur };
        let w = start - p(cx, cy);
        let got = walls.first_contact(&path, r, tol);
        // Entry θ into the discs of radius R + r ± tol (None: not entered within the step).
        let enter = |rad: f64| {
            circle_roots(w, v, rad).map(|(t0, _)| t0 / dur).filter(|th| (0.0..=1.0).contains(th))
        };
        let (outer, inner) = (enter(rr + tol), enter(rr - tol));
        match got {
            Some(c) => {
                let d = (c.centre - p(cx, cy)).norm();
                prop_assert!((d - rr).abs() <= tol, "distance error {}", d - rr);
                prop_assert!(outer.is_some());
                prop_assert!(c.theta >= outer.unwrap() - 1e-12);
                if let Some(th) = inner {
                    prop_assert!(c.theta <= th + 1e-12);
                }
                prop_assert!(c.normal.dot(&v) <= 0.0);
                prop_assert!(((c.point - p(cx, cy)).norm() - big_r).abs() <= 1e-12);
            }
            None => prop_assert!(inner.is_none(), "missed a contact at θ = {:?}", inner),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Curved (quartic) paths among a circle and a turned box: the answer must satisfy the
    /// documented guarantee when checked on a fine grid with the textbook distance functions:
    /// |g(θ)| ≤ tol at the contact and g ≥ −tol at every grid θ before it (or everywhere).
    #[test]
    fn curved_paths_meet_the_guarantee_on_a_fine_grid(
        c1 in (-0.6f64..0.6, -0.6f64..0.6), c2 in (-0.5f64..0.5, -0.5f64..0.5),
        c3 in (-0.3f64..0.3, -0.3f64..0.3), c4 in (-0.2f64..0.2, -0.2f64..0.2),
        x0 in (-0.4f64..0.4, -0.4f64..0.4), r in 1e-4f64..0.02, a in 0.0f64..3.0,
    ) {
        let circle = (p(0.25, 0.1), 0.08);
        let bx = (p(-0.2, -0.15), a, 0.12, 0.03);
        let walls = Walls::new(&[
            body(Shape::Circle { radius: circle.1 }, circle.0.x, circle.0.y, 0.0),
            body(Shape::Rectangle { width: 2.0 * bx.2, height: 2.0 * bx.3 }, bx.0.x, bx.0.y, bx.1),
        ]).unwrap();
        let tol = 1e-6 * r;
        let path = Quartic {
            c: [Vec2::new(x0.0, x0.1), Vec2::new(c1.0, c1.1), Vec2::new(c2.0, c2.1),
                Vec2::new(c3.0, c3.1), Vec2::new(c4.0, c4.1)],
            duration: 0.01,
            direct: false,
        };
        let g = |th: f64| {
            let q = path.position(th);
            ((q - circle.0).norm() - circle.1).min(box_sdf(&q, &bx.0, bx.1, bx.2, bx.3)) - r
        };
        // Start clear of both bodies (the tracker never starts a step penetrated).
        prop_assume!(g(0.0) > tol);
        let got = walls.first_contact(&path, r, tol);
        let end = got.map_or(1.0, |c| c.theta);
        let n = 5_000;
        for i in 0..n {
            let th = end * i as f64 / n as f64;
            prop_assert!(g(th) >= -tol, "g({th}) = {} before the answer {got:?}", g(th));
        }
        if let Some(c) = got {
            prop_assert!(g(c.theta).abs() <= tol, "g at contact = {}", g(c.theta));
            prop_assert!((c.centre - path.position(c.theta)).norm() == 0.0);
            prop_assert!(((c.centre - c.point).norm() - r).abs() <= tol);
            prop_assert!((c.normal - (c.centre - c.point).normalize()).norm() < 1e-6);
            prop_assert!(c.normal.dot(&path.velocity(c.theta)) <= 1e-9 * path.velocity(c.theta).norm());
        }
    }
}

#[test]
fn queries_do_not_allocate() {
    // A bank of 400 circles plus a 50-segment polyline and a concave polygon.
    let mut defs: Vec<BodyDef> = (0..400)
        .map(|k| {
            body(
                Shape::Circle { radius: 0.01 },
                (k % 20) as f64 * 0.05,
                (k / 20) as f64 * 0.05,
                0.0,
            )
        })
        .collect();
    let wave: Vec<Point2> = (0..51)
        .map(|i| p(i as f64 * 0.02, -0.1 + 0.01 * (i as f64).sin()))
        .collect();
    defs.push(body(Shape::Polyline { vertices: wave }, 0.0, 0.0, 0.0));
    defs.push(body(
        Shape::Polygon {
            vertices: vec![
                p(0., 0.),
                p(2., 0.),
                p(2., 1.),
                p(1., 1.),
                p(1., 2.),
                p(0., 2.),
            ],
        },
        -3.0,
        0.0,
        0.0,
    ));
    let w = Walls::new(&defs).unwrap();
    let paths = [
        ConstantAccelerationPath {
            start: p(0.5 - 0.0102, 0.5),
            velocity: Vec2::new(200.0, 0.0),
            acceleration: Vec2::new(0.0, 2e5),
            duration: 1e-6,
        },
        ConstantAccelerationPath {
            start: p(0.3, -0.05),
            velocity: Vec2::new(1.0, -20.0),
            acceleration: Vec2::new(0.0, -9.81),
            duration: 0.01,
        },
        ConstantAccelerationPath {
            start: p(-2.5, 1.5),
            velocity: Vec2::new(10.0, -10.0),
            acceleration: Vec2::new(0.0, -9.81),
            duration: 0.1,
        },
        ConstantAccelerationPath {
            start: p(0.525, 0.525),
            velocity: Vec2::new(1.0, 0.0),
            acceleration: Vec2::zeros(),
            duration: 1e-3,
        },
    ];
    // The counter sees this thread's allocations.
    let probe = ALLOCS.with(|c| c.get());
    let v = black_box(vec![1u8; 3]);
    assert!(ALLOCS.with(|c| c.get()) > probe && v.len() == 3);
    let before = ALLOCS.with(|c| c.get());
    let mut hits = 0;
    for path in &paths {
        hits += usize::from(w.first_contact(path, 5e-5, 5e-11).is_some());
        hits += usize::from(w.nearest(&path.start, 1.0).is_some());
    }
    let after = ALLOCS.with(|c| c.get());
    assert_eq!(after - before, 0, "allocations in queries");
    assert!(hits >= 6, "the queries must do real work ({hits} hits)");
}

#[test]
fn many_candidates_in_one_step_still_give_the_earliest() {
    // Two rows of 100 circles (more than the broad phase's fixed candidate list) and a long step
    // along y = 0.05 between the rows (misses), then one along the lower row (hits the first).
    let defs: Vec<BodyDef> = (0..200)
        .map(|k| {
            body(
                Shape::Circle { radius: 0.01 },
                (k % 100) as f64 * 0.05,
                (k / 100) as f64 * 0.1,
                0.0,
            )
        })
        .collect();
    let w = Walls::new(&defs).unwrap();
    let r = 1e-3;
    let between = LinearPath {
        start: p(-1.0, 0.05),
        velocity: Vec2::new(10.0, 0.0),
        duration: 1.0,
    };
    assert_eq!(w.first_contact(&between, r, 1e-9), None);
    let along = LinearPath {
        start: p(9.0, 0.0),
        velocity: Vec2::new(-10.0, 0.0),
        duration: 1.0,
    };
    let c = w.first_contact(&along, r, 1e-9).unwrap();
    assert_eq!(c.body, 99);
    assert!(close(c.centre.x, 99.0 * 0.05 + 0.01 + r, 1e-9));
}

/// `solid_body_at`: inside a circle (r < R), a rotated rectangle and a concave polygon's notch
/// (outside) by geometry; a point on an outline is outside; an open polyline holds nothing;
/// the first body holding the point is named.
#[test]
fn solid_body_at_follows_the_shapes() {
    let walls = Walls::new(&[
        body(Shape::Circle { radius: 1.0 }, 0.0, 0.0, 0.0),
        // 4 × 2 rectangle at (10, 0) turned by 90°: |x − 10| < 1, |y| < 2.
        body(
            Shape::Rectangle {
                width: 4.0,
                height: 2.0,
            },
            10.0,
            0.0,
            std::f64::consts::FRAC_PI_2,
        ),
        // A U shape opening upwards over x ∈ [20, 23], y ∈ [0, 3], notch x ∈ (21, 22), y > 1.
        body(
            Shape::Polygon {
                vertices: vec![
                    p(0.0, 0.0),
                    p(3.0, 0.0),
                    p(3.0, 3.0),
                    p(2.0, 3.0),
                    p(2.0, 1.0),
                    p(1.0, 1.0),
                    p(1.0, 3.0),
                    p(0.0, 3.0),
                ],
            },
            20.0,
            0.0,
            0.0,
        ),
        body(
            Shape::Polyline {
                vertices: vec![p(-5.0, -5.0), p(5.0, 5.0)],
            },
            0.0,
            0.0,
            0.0,
        ),
        // A second circle overlapping the first: the first one is named.
        body(Shape::Circle { radius: 1.0 }, 0.5, 0.0, 0.0),
    ])
    .unwrap();
    assert_eq!(walls.solid_body_at(&p(0.6, 0.7)), Some(0)); // r = 0.92 < 1
    assert_eq!(walls.solid_body_at(&p(0.72, 0.72)), Some(4)); // r = 1.02: only the second
    assert_eq!(walls.solid_body_at(&p(1.0, 0.0)), Some(4)); // on circle 0, inside circle 4
    assert_eq!(walls.solid_body_at(&p(-1.0, 0.0)), None); // on the outline: outside
    assert_eq!(walls.solid_body_at(&p(10.9, 1.9)), Some(1));
    assert_eq!(walls.solid_body_at(&p(11.1, 0.0)), None); // outside the turned rectangle
    assert_eq!(walls.solid_body_at(&p(11.9, 0.5)), None);
    assert_eq!(walls.solid_body_at(&p(20.5, 2.5)), Some(2)); // left arm
    assert_eq!(walls.solid_body_at(&p(21.5, 2.0)), None); // in the notch
    assert_eq!(walls.solid_body_at(&p(21.5, 0.5)), Some(2)); // below the notch
    assert_eq!(walls.solid_body_at(&p(-3.0, -3.0)), None); // on the polyline
    assert_eq!(walls.solid_body_at(&p(-3.0, -2.9)), None); // beside it
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// `may_touch` is the contact query's conservative pre-test: false must mean no contact.
    /// Straight paths start and end near a circle and a turned box, down to grazing the
    /// tolerance band and through it (`gap` from −10⁴τ to 400τ), with the path's own chord box: whenever
    /// the query finds a contact the pre-test said the box may touch, and a box whose padded
    /// form clears every body's bounding box by construction is cleared.
    #[test]
    fn may_touch_is_false_only_where_no_contact_is_found(
        ang in 0.0f64..std::f64::consts::TAU, gap in prop_oneof![-1e4f64..4.0, 4.0f64..400.0],
        r in 1e-5f64..0.02,
        along in -1.0f64..1.0, turn in 0.0f64..3.0, which in 0usize..2,
    ) {
        let (cx, cy, big_r) = (0.3, -0.1, 0.05);
        let walls = Walls::new(&[
            body(Shape::Circle { radius: big_r }, cx, cy, 0.0),
            body(Shape::Rectangle { width: 0.2, height: 0.04 }, -0.4, 0.2, turn),
        ]).unwrap();
        let tol = 1e-6 * r;
        // A chord tangent to a circle of radius R + r + gap·τ around the circle's centre (or
        // the box's), so its closest approach is that distance.
        let (centre, reach) = if which == 0 {
            (p(cx, cy), big_r + r + gap * tol)
        } else {
            (p(-0.4, 0.2), 0.1 + r + gap * tol)
        };
        let n = Vec2::new(ang.cos(), ang.sin());
        let t = Vec2::new(-n.y, n.x);
        let a = centre + n * reach + t * (0.05 * (along - 1.0));
        let b = centre + n * reach + t * (0.05 * (along + 1.0));
        let path = LinearPath { start: a, velocity: (b - a) / 0.01, duration: 0.01 };
        let may = walls.may_touch(&Aabb::new(a.inf(&b), a.sup(&b)), r, tol);
        if walls.first_contact(&path, r, tol).is_some() {
            prop_assert!(may, "a contact inside a box said to be clear");
        }
        // Far away from both bodies' boxes: clear.
        let far = Aabb::new(p(5.0 + gap.abs(), 5.0), p(6.0 + gap.abs(), 6.0));
        prop_assert!(!walls.may_touch(&far, r, tol));
    }
}

#[test]
fn may_touch_sees_a_box_within_radius_plus_tolerance_and_not_one_beyond() {
    // A circle of radius R at the origin; its bounding box reaches x = R. A box whose left edge
    // is at R + r + τ/2 may touch (a centre there is within the band); one at R + r + 3τ + 64 ulp
    // of padding cannot, nor a NaN box.
    let big_r = 0.05;
    let walls = Walls::new(&[body(Shape::Circle { radius: big_r }, 0.0, 0.0, 0.0)]).unwrap();
    let (r, tol) = (1e-3, 1e-9);
    let x_in = big_r + r + 0.5 * tol;
    let bx = |x0: f64, x1: f64| Aabb::new(p(x0, -0.01), p(x1, 0.01));
    assert!(walls.may_touch(&bx(x_in, x_in + 0.1), r, tol));
    let x_out = big_r + r + 3.0 * tol;
    assert!(!walls.may_touch(&bx(x_out, x_out + 0.1), r, tol));
    assert!(!walls.may_touch(&bx(f64::NAN, 1.0), r, tol));
}
