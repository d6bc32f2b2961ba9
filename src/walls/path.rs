//! The path of a particle centre over one step, and how far it can stray from a chord.

use super::roots::Bernstein;
use crate::state::{Point2, Vec2};
use parry2d_f64::bounding_volume::Aabb;

/// A path of a particle centre over one integration step, θ ∈ [0, 1] ↦ position; `velocity` is
/// d(position)/dt (m/s) and `duration` the step length (s), so d(position)/dθ = duration·velocity.
///
/// The contact query is exact (to its tolerance) for paths that are polynomials of degree ≤ 4
/// in θ — the dense outputs of Euler, RK4 (cubic Hermite) and Dormand–Prince 5(4) (quartic) —
/// and asymptotically exact for any smooth path (see [`chord_deviation_bound`]).
pub trait PathSegment {
    /// Centre position at θ (m).
    fn position(&self, theta: f64) -> Point2;
    /// Centre velocity d(position)/dt at θ (m/s).
    fn velocity(&self, theta: f64) -> Vec2;
    /// Step length (s).
    fn duration(&self) -> f64;
    /// Position and velocity at θ together (for paths where both come from one evaluation,
    /// e.g. a dense output; the default calls [`position`](Self::position) and
    /// [`velocity`](Self::velocity)).
    #[inline]
    fn position_velocity(&self, theta: f64) -> (Point2, Vec2) {
        (self.position(theta), self.velocity(theta))
    }
    /// The path as a polynomial of degree ≤ 4 in θ, if it is one (the default: `None`, and the
    /// contact query takes its general branch and bound over sub-chords). With it, contact
    /// search finds the first root of the distance polynomial directly
    /// ([`super::roots`]). It must agree with [`position`](Self::position) to rounding.
    #[inline]
    fn polynomial(&self) -> Option<PathPolynomial> {
        None
    }
}

/// A path x(θ) = Σₖ c[k] θᵏ, θ ∈ [0, 1], of degree ≤ 4 (power basis, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPolynomial {
    pub c: [Vec2; 5],
}

impl PathPolynomial {
    /// Position at θ (Horner).
    #[inline]
    pub fn position(&self, theta: f64) -> Point2 {
        let c = &self.c;
        Point2::from(c[0] + (c[1] + (c[2] + (c[3] + c[4] * theta) * theta) * theta) * theta)
    }

    /// Highest k with a nonzero c[k] (0 for a point).
    #[inline]
    pub fn degree(&self) -> usize {
        (1..5)
            .rev()
            .find(|&k| self.c[k] != Vec2::zeros())
            .unwrap_or(0)
    }

    /// Whether every coefficient is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|v| v.x.is_finite() && v.y.is_finite())
    }

    /// The path on θ ∈ [0, `theta`] as a polynomial in s ∈ [0, 1]: x(θ·s), coefficient k
    /// times θᵏ.
    pub fn until(&self, theta: f64) -> PathPolynomial {
        let mut scale = 1.0;
        PathPolynomial {
            c: std::array::from_fn(|k| {
                let ck = self.c[k] * scale;
                scale *= theta;
                ck
            }),
        }
    }

    /// A box holding the path on θ ∈ [0, `theta`] (0 < θ ≤ 1): the bounding box of the
    /// Bernstein control points of x(θ·s), s ∈ [0, 1] (convex-hull property; exact to the
    /// rounding of the basis change, ~1e-16 of the coordinates).
    pub fn hull_box_until(&self, theta: f64) -> Aabb {
        let c = self.until(theta).c;
        let mut lo = c[0];
        let mut hi = c[0];
        for d in 0..2 {
            let a: [f64; 5] = std::array::from_fn(|k| c[k][d]);
            for &v in Bernstein::from_power(&a).coefficients() {
                lo[d] = lo[d].min(v);
                hi[d] = hi[d].max(v);
            }
        }
        Aabb::new(Point2::from(lo), Point2::from(hi))
    }
}

/// Straight motion at constant velocity: x(θ) = x₀ + θ·T·v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearPath {
    /// Position at θ = 0 (m).
    pub start: Point2,
    /// Constant velocity (m/s).
    pub velocity: Vec2,
    /// Step length T (s).
    pub duration: f64,
}

impl PathSegment for LinearPath {
    fn position(&self, theta: f64) -> Point2 {
        self.start + self.velocity * (theta * self.duration)
    }
    fn velocity(&self, _theta: f64) -> Vec2 {
        self.velocity
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn polynomial(&self) -> Option<PathPolynomial> {
        let z = Vec2::zeros();
        Some(PathPolynomial {
            c: [self.start.coords, self.velocity * self.duration, z, z, z],
        })
    }
}

/// Motion at constant acceleration: x(θ) = x₀ + v₀ t + a t²/2 with t = θ·T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantAccelerationPath {
    /// Position at θ = 0 (m).
    pub start: Point2,
    /// Velocity at θ = 0 (m/s).
    pub velocity: Vec2,
    /// Constant acceleration (m/s²).
    pub acceleration: Vec2,
    /// Step length T (s).
    pub duration: f64,
}

impl PathSegment for ConstantAccelerationPath {
    fn position(&self, theta: f64) -> Point2 {
        let t = theta * self.duration;
        self.start + self.velocity * t + self.acceleration * (0.5 * t * t)
    }
    fn velocity(&self, theta: f64) -> Vec2 {
        self.velocity + self.acceleration * (theta * self.duration)
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn polynomial(&self) -> Option<PathPolynomial> {
        let (t, z) = (self.duration, Vec2::zeros());
        Some(PathPolynomial {
            c: [
                self.start.coords,
                self.velocity * t,
                self.acceleration * (0.5 * t * t),
                z,
                z,
            ],
        })
    }
}

/// Safety factor on [`chord_deviation_bound`] for paths that are not polynomials of degree ≤ 4.
const DEVIATION_SAFETY: f64 = 1.5;

/// A bound on max over θ ∈ [a, b] of |x(θ) − ℓ(θ)| (m), where ℓ is the chord from x(a) to x(b)
/// traversed linearly in θ, from the end positions, the end derivatives `da = dx/dθ(a)`,
/// `db = dx/dθ(b)` and the midpoint position `xm = x((a+b)/2)`.
///
/// With s = (θ − a)/h, h = b − a, the error e(s) = x − ℓ vanishes at s = 0 and 1, so for a
/// polynomial x of degree ≤ 4, e(s) = s(1 − s) q(s) with q quadratic; q(0) = h·da − Δ,
/// q(1) = −(h·db − Δ), q(½) = 4 e(½), Δ = x(b) − x(a). Quadratic interpolation on {0, ½, 1} has
/// Lebesgue constant 5/4 and s(1 − s) ≤ 1/4, hence
/// |e| ≤ (5/16)·max(|h·da − Δ|, |h·db − Δ|, 4|e(½)|), exact as a bound for degree ≤ 4.
/// For other smooth paths the neglected terms are O(h⁵), covered by a safety factor of 1.5.
#[inline]
pub fn chord_deviation_bound(
    h: f64,
    xa: &Point2,
    xb: &Point2,
    da: &Vec2,
    db: &Vec2,
    xm: &Point2,
) -> f64 {
    let delta = xb - xa;
    let qa = (da * h - delta).norm();
    let qb = (db * h - delta).norm();
    let em = (xm - xa - delta * 0.5).norm();
    DEVIATION_SAFETY * (5.0 / 16.0) * qa.max(qb).max(4.0 * em)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry2d_f64::bounding_volume::BoundingVolume;

    #[test]
    fn hull_box_holds_the_path_on_the_part_asked_for() {
        let x = PathPolynomial {
            c: [
                Vec2::new(0.1, -0.2),
                Vec2::new(0.5, 0.3),
                Vec2::new(-0.7, 0.4),
                Vec2::new(0.2, -0.9),
                Vec2::new(0.3, 0.1),
            ],
        };
        for theta in [1.0, 0.5, 0.1] {
            // to the rounding of the basis change (the end point is a control point)
            let b = x.hull_box_until(theta).loosened(1e-15);
            for i in 0..=1000 {
                let p = x.position(theta * i as f64 / 1000.0);
                assert!(b.contains_local_point(&p), "θ ≤ {theta}: {p:?}");
            }
            // and it is the path's own box to within the hull's looseness: the ends are on it
            let end = x.position(theta);
            assert!(b.mins.x <= end.x && end.x <= b.maxs.x);
        }
        // On a short part the box is much smaller than the whole step's.
        let (whole, part) = (x.hull_box_until(1.0), x.hull_box_until(0.1));
        assert!(part.extents().norm() < 0.2 * whole.extents().norm());
    }

    /// For a parabola x = x₀ + v t + a t²/2 the largest deviation from the chord over a step
    /// of length T is |a⊥| T²/8 (at the middle). The bound must cover it and be within the
    /// safety factor times 5/4 of it.
    #[test]
    fn deviation_bound_covers_parabola() {
        let p = ConstantAccelerationPath {
            start: Point2::new(0.1, -0.2),
            velocity: Vec2::new(3.0, 1.0),
            acceleration: Vec2::new(0.0, -9.81),
            duration: 0.5,
        };
        let t = p.duration;
        let b = chord_deviation_bound(
            1.0,
            &p.position(0.0),
            &p.position(1.0),
            &(p.velocity(0.0) * t),
            &(p.velocity(1.0) * t),
            &p.position(0.5),
        );
        let exact = 9.81 * t * t / 8.0;
        assert!(b >= exact, "bound {b} < exact {exact}");
        assert!(b <= 1.5 * 1.25 * 2.0 * exact);
    }

    /// An S-shaped cubic has zero midpoint deviation; the tangent terms must still bound it.
    /// e(s) = s(1−s)(1−2s)·c has max |e| = c/(6√3) at s = ½ ± 1/(2√3).
    #[test]
    fn deviation_bound_covers_s_curve() {
        struct S;
        impl PathSegment for S {
            fn position(&self, s: f64) -> Point2 {
                Point2::new(s, s * (1.0 - s) * (1.0 - 2.0 * s))
            }
            fn velocity(&self, s: f64) -> Vec2 {
                Vec2::new(1.0, 1.0 - 6.0 * s + 6.0 * s * s)
            }
            fn duration(&self) -> f64 {
                1.0
            }
        }
        let b = chord_deviation_bound(
            1.0,
            &S.position(0.0),
            &S.position(1.0),
            &S.velocity(0.0),
            &S.velocity(1.0),
            &S.position(0.5),
        );
        let exact = 1.0 / (6.0 * 3f64.sqrt());
        assert!(b >= exact && b < 5.0 * exact, "{b} vs {exact}");
    }
}
