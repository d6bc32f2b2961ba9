//! Inviscid (potential) flow past a circular cylinder, free stream in any direction.

use super::PotentialFlow;
use crate::state::{Point2, Vec2};

/// Potential flow past a circle of radius `radius` (m) centred at `centre`, with free stream
/// `free_stream` (m/s) in any direction; constant density (kg/m³) and viscosity (Pa s).
///
/// With `z = (x − x_c) + i(y − y_c)`, `ρ² = |z|²` and the complex free stream
/// `U∞ = U_x + iU_y`, the complex potential `F = conj(U∞) z + U∞ R²/z` gives
/// `u + iv = U∞ − conj(U∞) R² z²/ρ⁴`. For a free stream `U` along +x this is the classical
/// `u_x = U(1 − R²(x² − y²)/ρ⁴)`, `u_y = −2UR²xy/ρ⁴` (e.g. Batchelor 1967, §6.6; scenes.md S1).
///
/// The normal velocity vanishes on `ρ = R`; the field is divergence-free and irrotational
/// (vorticity 0). Inside the circle the same formula (the analytic continuation) is kept, so the
/// field is smooth through the wall — this keeps dense output and root finding near the wall
/// accurate — but `ρ²` is floored at `(R/4)²` so the field stays finite at the centre. In that
/// inner disc, deep inside the body, the field is no longer a potential flow (it is only
/// continuous there); `vorticity` still returns 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PotentialCylinder {
    /// Centre of the circle (m).
    pub centre: Point2,
    /// Radius R (m), > 0.
    pub radius: f64,
    /// Free-stream velocity far from the body (m/s).
    pub free_stream: Vec2,
    /// Gas density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

impl PotentialCylinder {
    /// Potential flow past a circle.
    pub fn new(
        centre: Point2,
        radius: f64,
        free_stream: Vec2,
        density: f64,
        viscosity: f64,
    ) -> Self {
        Self {
            centre,
            radius,
            free_stream,
            density,
            viscosity,
        }
    }

    /// Gas velocity at `p` (m/s).
    #[inline]
    pub fn velocity(&self, p: &Point2) -> Vec2 {
        let x = p.x - self.centre.x;
        let y = p.y - self.centre.y;
        let r2 = self.radius * self.radius;
        let rho2 = (x * x + y * y).max(r2 / 16.0);
        let k = r2 / (rho2 * rho2);
        // z² = a + ib
        let a = x * x - y * y;
        let b = 2.0 * x * y;
        let (ux, uy) = (self.free_stream.x, self.free_stream.y);
        Vec2::new(ux - k * (ux * a + uy * b), uy - k * (ux * b - uy * a))
    }
}

impl PotentialFlow for PotentialCylinder {
    #[inline]
    fn velocity_at(&self, p: &Point2) -> Vec2 {
        self.velocity(p)
    }
    #[inline]
    fn gas(&self) -> (f64, f64) {
        (self.density, self.viscosity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::carrier::CarrierField;
    use crate::carrier::testing::{curl, divergence};

    const R: f64 = 0.05;

    fn field(u: Vec2) -> PotentialCylinder {
        PotentialCylinder::new(Point2::new(0.3, -0.2), R, u, 1.2, 1.8e-5)
    }

    fn directions() -> [Vec2; 4] {
        [
            Vec2::new(200.0, 0.0),
            Vec2::new(0.0, -10.0),
            Vec2::new(3.0, 4.0),
            Vec2::new(-7.0, 2.0),
        ]
    }

    #[test]
    fn no_flow_through_the_surface() {
        for u in directions() {
            let f = field(u);
            for k in 0..64 {
                let a = k as f64 * std::f64::consts::TAU / 64.0;
                let n = Vec2::new(a.cos(), a.sin());
                let p = f.centre + R * n;
                let vn = f.velocity(&p).dot(&n);
                assert!(vn.abs() <= 1e-12 * u.norm(), "u_n = {vn} at angle {a}");
            }
        }
    }

    #[test]
    fn surface_speed_is_twice_the_free_stream_at_the_shoulders() {
        // Classical result: |u| = 2U sin θ on the surface, θ from the free-stream direction.
        let u = Vec2::new(3.0, 4.0);
        let f = field(u);
        let e = u / u.norm();
        let shoulder = f.centre + R * Vec2::new(-e.y, e.x);
        assert!((f.velocity(&shoulder).norm() - 2.0 * u.norm()).abs() < 1e-12);
        // and the front stagnation point is at rest
        assert!(f.velocity(&(f.centre - R * e)).norm() < 1e-12);
    }

    #[test]
    fn tends_to_the_free_stream_far_away() {
        for u in directions() {
            let f = field(u);
            for p in [
                Point2::new(1e3, 0.0),
                Point2::new(-500.0, 700.0),
                Point2::new(0.0, -1e3),
            ] {
                // deviation ~ U R²/ρ²
                assert!((f.velocity(&p) - u).norm() <= 1e-8 * u.norm());
            }
        }
    }

    #[test]
    fn matches_the_classical_formula_for_a_stream_along_x() {
        let big_u = 200.0;
        let f = PotentialCylinder::new(Point2::origin(), R, Vec2::new(big_u, 0.0), 1.2, 1.8e-5);
        for (x, y) in [
            (-0.1, 0.02),
            (0.07, -0.03),
            (0.0, 0.051),
            (-0.25, 0.0),
            (0.04, 0.04),
        ] {
            let rho4 = (x * x + y * y) * (x * x + y * y);
            let ux = big_u * (1.0 - R * R * (x * x - y * y) / rho4);
            let uy = -2.0 * big_u * R * R * x * y / rho4;
            let got = f.velocity(&Point2::new(x, y));
            assert!((got.x - ux).abs() < 1e-12 * big_u && (got.y - uy).abs() < 1e-12 * big_u);
        }
    }

    #[test]
    fn divergence_free_and_irrotational_outside() {
        for u in directions() {
            let f = field(u);
            let scale = u.norm() / R;
            for (dx, dy) in [
                (0.06, 0.0),
                (-0.04, 0.045),
                (0.1, -0.2),
                (0.0, 0.0501),
                (0.03, 0.08),
            ] {
                let p = f.centre + Vec2::new(dx, dy);
                let h = 1e-6;
                assert!(divergence(&f, p, h).abs() < 1e-6 * scale);
                assert!(curl(&f, p, h).abs() < 1e-6 * scale);
                assert_eq!(f.vorticity(&p), 0.0);
            }
        }
    }

    #[test]
    fn smooth_through_the_wall_and_finite_at_the_centre() {
        let f = field(Vec2::new(200.0, 0.0));
        // the analytic continuation is still a potential flow just inside the wall
        let p = f.centre + Vec2::new(-0.9 * R, 0.1 * R);
        assert!(divergence(&f, p, 1e-7).abs() < 1e-6 * 200.0 / R);
        for q in [
            f.centre,
            f.centre + Vec2::new(1e-300, 0.0),
            f.centre + Vec2::new(0.2 * R, 0.1 * R),
        ] {
            let v = f.velocity(&q);
            assert!(v.x.is_finite() && v.y.is_finite());
        }
        // continuous across the floor radius R/4
        let a = f.velocity(&(f.centre + Vec2::new(0.25 * R * (1.0 - 1e-9), 0.0)));
        let b = f.velocity(&(f.centre + Vec2::new(0.25 * R * (1.0 + 1e-9), 0.0)));
        assert!((a - b).norm() < 1e-5 * 200.0);
    }
}
