//! Test paths and distance functions shared by the contact-search tests.

use ricochet::state::{Point2, Vec2};
use ricochet::walls::{PathPolynomial, PathSegment};

/// A quartic path in θ (the degree of Dormand–Prince dense output): x = Σ c_k θ^k. With
/// `direct` it says it is a polynomial, so `Walls::first_contact` takes the direct search;
/// without, the sub-chord search.
pub struct Quartic {
    pub c: [Vec2; 5],
    pub duration: f64,
    pub direct: bool,
}

impl PathSegment for Quartic {
    fn position(&self, th: f64) -> Point2 {
        let c = &self.c;
        Point2::from(c[0] + (c[1] + (c[2] + (c[3] + c[4] * th) * th) * th) * th)
    }
    fn velocity(&self, th: f64) -> Vec2 {
        let c = &self.c;
        (c[1] + (c[2] * 2.0 + (c[3] * 3.0 + c[4] * (4.0 * th)) * th) * th) / self.duration
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn polynomial(&self) -> Option<PathPolynomial> {
        self.direct.then_some(PathPolynomial { c: self.c })
    }
}

/// Signed distance to a box of half-sizes (hx, hy) centred at `o`, turned by `a` (the textbook
/// box SDF in the box frame).
pub fn box_sdf(q: &Point2, o: &Point2, a: f64, hx: f64, hy: f64) -> f64 {
    let (s, c) = a.sin_cos();
    let w = q - o;
    let (lx, ly) = (
        (c * w.x + s * w.y).abs() - hx,
        (-s * w.x + c * w.y).abs() - hy,
    );
    let out = Vec2::new(lx.max(0.0), ly.max(0.0)).norm();
    out + lx.max(ly).min(0.0)
}
