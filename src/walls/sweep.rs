//! Closed-form sweeps of a point on a straight chord p(s) = p₀ + s·d, s ∈ [0, 1], into a disc
//! (centre c, radius R) or a capsule (segment [a, b] ⊕ disc of radius R).
//!
//! A disc of radius r moving on the chord touches a circle of radius ρ when its centre enters
//! the disc of radius ρ + r, and touches a segment when its centre enters the capsule of radius
//! r around it; a polygon's inflated region is the union of its edge capsules (plus the polygon
//! itself, which a centre coming from outside cannot reach without crossing a capsule first).
//! Both sets are convex, so along a line the distance to them is a convex function of s: a
//! point that starts inside and is not moving deeper never comes back in along the chord. That
//! is what makes "starts touching and moves away" exact here.

use crate::state::{Point2, Vec2};

/// The outcome of sweeping a point along a chord into a convex set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sweep {
    /// The point stays outside over s ∈ [0, 1].
    Miss,
    /// The point starts outside and first reaches the set at s ∈ [0, 1].
    Enter(f64),
    /// The point starts inside (or on the boundary of) the set; `approaching` says whether the
    /// distance to the set's core (centre or segment) decreases at s = 0.
    Overlap { approaching: bool },
}

/// Sweep into the disc |x − c| ≤ `rad` (m). Entry time from the smaller root of
/// |w + s d|² = R², w = p₀ − c, in the cancellation-free form s = c₀ / (−b + √(b² − a c₀)),
/// a = d·d, b = w·d, c₀ = (|w| − R)(|w| + R).
#[inline]
pub fn disc(p0: &Point2, d: &Vec2, c: &Point2, rad: f64) -> Sweep {
    let w = p0 - c;
    let dist = w.norm();
    let b = w.dot(d);
    if dist <= rad {
        return Sweep::Overlap {
            approaching: b < 0.0,
        };
    }
    if b >= 0.0 {
        return Sweep::Miss;
    }
    let c0 = (dist - rad) * (dist + rad);
    let a = d.norm_squared();
    let disc = b * b - a * c0;
    if disc < 0.0 {
        return Sweep::Miss;
    }
    let s = c0 / (-b + disc.sqrt());
    if s <= 1.0 {
        Sweep::Enter(s)
    } else {
        Sweep::Miss
    }
}

/// Closest point of segment [a, b] to p, and the distance.
#[inline]
pub fn closest_on_segment(p: &Point2, a: &Point2, b: &Point2) -> (Point2, f64) {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let u = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = a + ab * u;
    (q, (p - q).norm())
}

/// Interval of s where lo ≤ x₀ + s·dx ≤ hi (possibly empty: returned as lo > hi).
#[inline]
fn slab_interval(x0: f64, dx: f64, lo: f64, hi: f64) -> (f64, f64) {
    if dx == 0.0 {
        if x0 >= lo && x0 <= hi {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (f64::INFINITY, f64::NEG_INFINITY)
        }
    } else {
        let s1 = (lo - x0) / dx;
        let s2 = (hi - x0) / dx;
        if s1 <= s2 { (s1, s2) } else { (s2, s1) }
    }
}

/// Sweep into the capsule {x : dist(x, [a, b]) ≤ `rad`} (m), `rad` ≥ 0 (zero: the segment
/// itself). From outside the entry time is the earliest of the entries into the rectangle
/// |w| ≤ R, 0 ≤ u ≤ L (segment frame u along, w across) and the two end discs.
/// A point exactly on the segment with `rad` = 0 counts as overlapping and not approaching.
#[inline]
pub fn capsule(p0: &Point2, d: &Vec2, a: &Point2, b: &Point2, rad: f64) -> Sweep {
    let (q, dist) = closest_on_segment(p0, a, b);
    if dist <= rad {
        let approaching = dist > 0.0 && (p0 - q).dot(d) < 0.0;
        return Sweep::Overlap { approaching };
    }
    let ab = b - a;
    let len = ab.norm();
    let mut best = f64::INFINITY;
    if len > 0.0 {
        let t = ab / len;
        let n = Vec2::new(-t.y, t.x);
        let r0 = p0 - a;
        let (lw, hw) = slab_interval(r0.dot(&n), d.dot(&n), -rad, rad);
        let (lu, hu) = slab_interval(r0.dot(&t), d.dot(&t), 0.0, len);
        let lo = lw.max(lu).max(0.0);
        let hi = hw.min(hu).min(1.0);
        if lo <= hi {
            best = lo;
        }
    }
    for end in [a, b] {
        if let Sweep::Enter(s) = disc(p0, d, end, rad) {
            best = best.min(s);
        }
    }
    if best <= 1.0 {
        Sweep::Enter(best)
    } else {
        Sweep::Miss
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_head_on_enters_at_gap_over_length() {
        // From x = −3 towards a unit disc (R = 1) at the origin along +x, chord length 4:
        // entry at x = −1, s = 2/4.
        let s = disc(
            &Point2::new(-3.0, 0.0),
            &Vec2::new(4.0, 0.0),
            &Point2::origin(),
            1.0,
        );
        assert_eq!(s, Sweep::Enter(0.5));
    }

    #[test]
    fn disc_offset_line_enters_at_chord_root() {
        // Line y = 0.6 meets the unit circle at x = −0.8: from x = −2, s = 1.2/2.
        let s = disc(
            &Point2::new(-2.0, 0.6),
            &Vec2::new(2.0, 0.0),
            &Point2::origin(),
            1.0,
        );
        let Sweep::Enter(s) = s else { panic!("{s:?}") };
        assert!((s - 0.6).abs() < 1e-15);
        // y = 1.000001 misses.
        let m = disc(
            &Point2::new(-2.0, 1.000001),
            &Vec2::new(4.0, 0.0),
            &Point2::origin(),
            1.0,
        );
        assert_eq!(m, Sweep::Miss);
    }

    #[test]
    fn disc_start_inside_reports_direction() {
        let c = Point2::origin();
        let p = Point2::new(0.5, 0.0);
        assert_eq!(
            disc(&p, &Vec2::new(1.0, 0.0), &c, 1.0),
            Sweep::Overlap { approaching: false }
        );
        assert_eq!(
            disc(&p, &Vec2::new(-1.0, 0.0), &c, 1.0),
            Sweep::Overlap { approaching: true }
        );
    }

    #[test]
    fn capsule_face_end_and_zero_radius() {
        let a = Point2::new(0.0, 0.0);
        let b = Point2::new(1.0, 0.0);
        // Straight down onto the face from y = 1 with R = 0.25: entry at y = 0.25, s = 0.75.
        let s = capsule(&Point2::new(0.5, 1.0), &Vec2::new(0.0, -1.0), &a, &b, 0.25);
        assert_eq!(s, Sweep::Enter(0.75));
        // Along the axis into the end cap at b: from x = 2, entry at x = 1.25, s = 0.75.
        let s = capsule(&Point2::new(2.0, 0.0), &Vec2::new(-1.0, 0.0), &a, &b, 0.25);
        assert_eq!(s, Sweep::Enter(0.75));
        // Zero radius: crossing the segment itself at s = 0.5.
        let s = capsule(&Point2::new(0.3, 1.0), &Vec2::new(0.0, -2.0), &a, &b, 0.0);
        assert_eq!(s, Sweep::Enter(0.5));
        // Passing beside the end misses.
        let s = capsule(&Point2::new(1.3, 1.0), &Vec2::new(0.0, -2.0), &a, &b, 0.25);
        assert_eq!(s, Sweep::Miss);
    }

    #[test]
    fn capsule_sliding_along_is_not_approaching() {
        let a = Point2::new(0.0, 0.0);
        let b = Point2::new(1.0, 0.0);
        let s = capsule(&Point2::new(0.2, 0.25), &Vec2::new(0.5, 0.0), &a, &b, 0.25);
        assert_eq!(s, Sweep::Overlap { approaching: false });
    }
}
