//! Contact detection for paths that are polynomials of degree ≤ 4 in θ (Dormand–Prince's and
//! the Hermite dense outputs, straight and parabolic paths): the first θ at which the centre
//! enters a feature inflated by the detection radius r₋, found as the first common point of
//! polynomial inequalities by [`super::roots::first_inside`] instead of by halving chords.
//!
//! With x(θ) = Σ cₖ θᵏ and ρ = r₋:
//! - **circle** (centre c, radius R): |x(θ) − c|² − (R + ρ)² ≤ 0, degree 2·deg x ≤ 8;
//! - **segment** [a, b] (length L, unit tangent t, normal n): the capsule of radius ρ is the
//!   rectangle {|n·(x − a)| ≤ ρ, 0 ≤ t·(x − a) ≤ L} and the two end discs. The rectangle is
//!   four inequalities of degree deg x ≤ 4 (w − ρ, −w − ρ, −u, u − L with w = n·(x − a),
//!   u = t·(x − a)); each end disc one of degree ≤ 8. The first entry into the capsule is the
//!   earliest of the three. An end disc is skipped when u stays on its side of the end for the
//!   whole step (then any point of the disc the path reaches is in the rectangle, L ≥ ρ), and
//!   the whole segment when w − ρ > 0 or −w − ρ > 0 throughout (it stays on one side). When
//!   0 ≤ u ≤ L holds for the whole step, the rectangle's first point is the first crossing of
//!   the line on the start's side (w = ρ from w(0) > ρ), one quartic inequality alone.
//!
//! κ (the graze depth that [`first_inside`](super::roots::first_inside) may ignore) is τ/4 for the
//! rectangle's inequalities (metres) and (R + ρ)·τ/4 for a squared-distance one, so an ignored
//! graze never brings the centre closer than r₋ − τ/4 > r − τ.

use super::bodies::{Body, Geometry};
use super::path::PathPolynomial;
use super::roots::{Bernstein, first_inside};
use crate::state::{Point2, Vec2};
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};

/// The earliest entry over the features of the bodies in a query's scope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Entry {
    /// The centre never comes within ρ of any feature.
    Never,
    /// It is within ρ of some feature at θ = 0 (the start rules of the general search apply).
    AtStart,
    /// First within ρ at θ > 0, of feature `k` of body `body`.
    At { theta: f64, body: usize, k: u32 },
}

/// First θ at which x(θ) is within `rho` of the disc |p − c| ≤ `radius` (as a squared distance:
/// |x − c|² − (R + ρ)² ≤ 0).
pub(super) fn disc_entry(
    x: &PathPolynomial,
    deg: usize,
    c: &Point2,
    radius: f64,
    rho: f64,
    tol: f64,
) -> Option<f64> {
    let rr = radius + rho;
    let mut e = x.c;
    e[0] -= c.coords;
    let mut a = [0.0; 9];
    for i in 0..=deg {
        for j in 0..=deg {
            a[i + j] += e[i].dot(&e[j]);
        }
    }
    let d0 = e[0].norm();
    a[0] = (d0 - rr) * (d0 + rr);
    first_inside(&[Bernstein::from_power(&a[..=2 * deg])], &[0.25 * rr * tol])
}

/// First θ at which x(θ) is within `rho` of the segment [a, b].
pub(super) fn segment_entry(
    x: &PathPolynomial,
    deg: usize,
    a: &Point2,
    b: &Point2,
    rho: f64,
    tol: f64,
) -> Option<f64> {
    let ab = b - a;
    let len = ab.norm();
    if len.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return disc_entry(x, deg, a, 0.0, rho, tol);
    }
    let t = ab / len;
    let n = Vec2::new(-t.y, t.x);
    let r0 = x.c[0] - a.coords;
    let mut w = [n.dot(&r0); 5];
    let mut u = [t.dot(&r0); 5];
    for k in 1..=deg {
        w[k] = n.dot(&x.c[k]);
        u[k] = t.dot(&x.c[k]);
    }
    // The hulls of w − ρ, −w − ρ, −u and u − L are w's and u's shifted (rounding is monotone,
    // so their extremes are exactly the shifted extremes): the tests below take them from the
    // two ranges, and only the forms the search needs are built.
    let wb = Bernstein::from_power(&w[..=deg]);
    let (w_min, w_max) = wb.range();
    if w_min - rho > 0.0 || -w_max - rho > 0.0 {
        return None;
    }
    let above = || wb.plus(-rho);
    let below = || wb.negated().plus(-rho);
    let ub = Bernstein::from_power(&u[..=deg]);
    let (u_min, u_max) = ub.range();
    let (before_max, after_max) = (-u_min, u_max - len);
    let k = 0.25 * tol;
    // Within the end planes for the whole step: from the start side, the first crossing of
    // that side's line is the first point of the rectangle (the other line lies beyond it).
    let within = before_max <= 0.0 && after_max <= 0.0;
    let mut best = if within && w[0] > rho {
        first_inside(&[above()], &[k])
    } else if within && w[0] < -rho {
        first_inside(&[below()], &[k])
    } else {
        first_inside(&[above(), below(), ub.negated(), ub.plus(-len)], &[k; 4])
    };
    let earlier = |best: Option<f64>, e: Option<f64>| match (best, e) {
        (Some(s), Some(t)) => Some(s.min(t)),
        (s, t) => s.or(t),
    };
    let clear_of = |max: f64| max <= 0.0 && len >= rho;
    if !clear_of(before_max) {
        best = earlier(best, disc_entry(x, deg, a, 0.0, rho, tol));
    }
    if !clear_of(after_max) {
        best = earlier(best, disc_entry(x, deg, b, 0.0, rho, tol));
    }
    best
}

/// The earliest entry of x(θ) into any feature of `body` inflated by `rho` that may meet
/// `bx` (the path's hull box loosened by more than `rho`), as (θ, feature).
pub(super) fn body_entry(
    body: &Body,
    x: &PathPolynomial,
    deg: usize,
    rho: f64,
    tol: f64,
    bx: &Aabb,
) -> Option<(f64, u32)> {
    match &body.geometry {
        Geometry::Circle { centre, radius } => {
            disc_entry(x, deg, centre, *radius, rho, tol).map(|t| (t, 0))
        }
        Geometry::Poly { line, .. } => {
            let mut best: Option<(f64, u32)> = None;
            let mut visit = |i: u32| {
                let s = line.segment(i);
                if !Aabb::new(s.a.inf(&s.b), s.a.sup(&s.b)).intersects(bx) {
                    return;
                }
                if let Some(t) = segment_entry(x, deg, &s.a, &s.b, rho, tol)
                    && best.is_none_or(|(b, _)| t < b)
                {
                    best = Some((t, i));
                }
            };
            if line.num_segments() <= 8 {
                (0..line.num_segments() as u32).for_each(&mut visit);
            } else {
                line.bvh().intersect_aabb(bx).for_each(&mut visit);
            }
            best
        }
    }
}

/// Box of `x`'s hull loosened by `pad`.
pub(super) fn padded_hull(x: &PathPolynomial, pad: f64) -> Aabb {
    x.hull_box_until(1.0).loosened(pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(p0: Point2, v: Vec2) -> PathPolynomial {
        let z = Vec2::zeros();
        PathPolynomial {
            c: [p0.coords, v, z, z, z],
        }
    }

    #[test]
    fn straight_path_into_a_face_enters_at_gap_minus_radius() {
        // From y = 1 straight down (dy/dθ = −2) onto the segment y = 0, x ∈ [−1, 1], ρ = 0.25:
        // entry at y = 0.25, θ = 0.375.
        let x = line(Point2::new(0.2, 1.0), Vec2::new(0.0, -2.0));
        let (a, b) = (Point2::new(-1.0, 0.0), Point2::new(1.0, 0.0));
        let t = segment_entry(&x, 1, &a, &b, 0.25, 1e-9).unwrap();
        assert!((t - 0.375).abs() < 1e-12, "{t}");
        // Beside the end, through the end disc at b = (1, 0): x = 1.2 reaches |x − b| = 0.25
        // at y = 0.15, θ = 0.425.
        let x = line(Point2::new(1.2, 1.0), Vec2::new(0.0, -2.0));
        let t = segment_entry(&x, 1, &a, &b, 0.25, 1e-9).unwrap();
        assert!((t - 0.425).abs() < 1e-9, "{t}");
        // Farther beside it: a miss.
        let x = line(Point2::new(1.3, 1.0), Vec2::new(0.0, -2.0));
        assert_eq!(segment_entry(&x, 1, &a, &b, 0.25, 1e-9), None);
    }

    #[test]
    fn parabola_into_a_circle_enters_at_the_quartic_root() {
        // x(θ) = (θ − 0.5, 1 − θ²) into the circle of radius 0.3 inflated by 0.2: the first
        // θ with |x(θ)| ≤ 0.5, from a fine grid.
        let z = Vec2::zeros();
        let x = PathPolynomial {
            c: [
                Vec2::new(-0.5, 1.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, -1.0),
                z,
                z,
            ],
        };
        let f = |t: f64| x.position(t).coords.norm() - 0.5;
        let mut want = None;
        let n = 200_000;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            if f(t) <= 0.0 {
                want = Some(t);
                break;
            }
        }
        let want = want.expect("the grid sees the entry");
        let got = disc_entry(&x, 2, &Point2::origin(), 0.3, 0.2, 1e-12).unwrap();
        assert!((got - want).abs() <= 1.0 / n as f64, "{got} vs {want}");
        assert!(f(got) <= 0.0 && f(got) > -1e-12);
    }
}
