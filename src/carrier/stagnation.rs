//! Plane stagnation-point flow towards a wall (Hiemenz outer flow).

use super::PotentialFlow;
use crate::state::{Point2, Vec2};

/// Inviscid plane stagnation-point flow towards a wall through `origin` with unit wall normal
/// `normal` (pointing into the gas): in wall coordinates, `s` along the wall and `n` off it,
/// `u_s = a s`, `u_n = −a n` with strain rate `a = strain_rate` (1/s). Divergence-free and
/// irrotational (vorticity 0); the outer flow of Hiemenz's boundary-layer solution
/// (e.g. Schlichting, *Boundary-Layer Theory*, §5.9). It models the nose of any blunt body:
/// potential flow past a cylinder of radius R at speed U has `a = 2U/R` at its front.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stagnation {
    /// A point on the wall, the stagnation point (m).
    pub origin: Point2,
    /// Unit wall normal, pointing into the gas. [`Stagnation::new`] normalises it.
    pub normal: Vec2,
    /// Strain rate a (1/s); a > 0 for flow towards the wall.
    pub strain_rate: f64,
    /// Gas density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

impl Stagnation {
    /// A stagnation-point flow; `normal` is normalised (a zero normal gives the +y normal).
    pub fn new(
        origin: Point2,
        normal: Vec2,
        strain_rate: f64,
        density: f64,
        viscosity: f64,
    ) -> Self {
        let len = normal.norm();
        let normal = if len > 0.0 && len.is_finite() {
            normal / len
        } else {
            Vec2::new(0.0, 1.0)
        };
        Self {
            origin,
            normal,
            strain_rate,
            density,
            viscosity,
        }
    }

    /// Gas velocity at `p` (m/s).
    #[inline]
    pub fn velocity(&self, p: &Point2) -> Vec2 {
        let d = p - self.origin;
        let n = d.dot(&self.normal);
        let along = d - n * self.normal; // s t
        self.strain_rate * (along - n * self.normal)
    }
}

impl PotentialFlow for Stagnation {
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

    #[test]
    fn wall_coordinates_give_u_s_as_and_u_n_minus_an() {
        let f = Stagnation::new(Point2::new(1.0, 2.0), Vec2::new(3.0, 4.0), 8.0, 1.2, 1.8e-5);
        let n = Vec2::new(0.6, 0.8);
        let t = Vec2::new(-0.8, 0.6);
        assert!((f.normal - n).norm() < 1e-15);
        for (s, m) in [(0.0, 0.0), (0.5, 0.1), (-1.0, 2.0), (3.0, -0.2)] {
            let p = f.origin + s * t + m * n;
            let u = f.velocity(&p);
            assert!((u.dot(&t) - 8.0 * s).abs() < 1e-12);
            assert!((u.dot(&n) + 8.0 * m).abs() < 1e-12);
        }
    }

    #[test]
    fn no_flow_through_the_wall_and_at_rest_at_the_origin() {
        let f = Stagnation::new(Point2::origin(), Vec2::new(-1.0, 0.0), 400.0, 1.2, 1.8e-5);
        assert_eq!(f.velocity(&Point2::origin()), Vec2::zeros());
        for s in [-0.3, 0.1, 2.0] {
            let u = f.velocity(&Point2::new(0.0, s));
            assert!(u.x.abs() < 1e-15 && (u.y - 400.0 * s).abs() < 1e-12);
        }
    }

    #[test]
    fn divergence_free_and_irrotational() {
        let f = Stagnation::new(
            Point2::new(0.1, 0.0),
            Vec2::new(1.0, -1.0),
            50.0,
            1.2,
            1.8e-5,
        );
        for p in [
            Point2::new(0.3, 0.2),
            Point2::new(-1.0, 0.5),
            Point2::new(0.1, 0.0),
        ] {
            assert!(divergence(&f, p, 1e-5).abs() < 1e-8);
            assert!(curl(&f, p, 1e-5).abs() < 1e-8);
            assert_eq!(f.vorticity(&p), 0.0);
        }
    }

    #[test]
    fn matches_the_nose_of_the_cylinder_flow() {
        // a = 2U/R at the front of a cylinder in potential flow (physics.md, Stk_crit = 1/8)
        let (big_u, r) = (10.0, 0.01);
        let cyl = crate::carrier::PotentialCylinder::new(
            Point2::origin(),
            r,
            Vec2::new(big_u, 0.0),
            1.2,
            1.8e-5,
        );
        let st = Stagnation::new(
            Point2::new(-r, 0.0),
            Vec2::new(-1.0, 0.0),
            2.0 * big_u / r,
            1.2,
            1.8e-5,
        );
        let p = Point2::new(-r - 1e-7, 2e-7);
        let d = cyl.velocity(&p) - st.velocity(&p);
        assert!(d.norm() < 1e-4 * st.velocity(&p).norm(), "{d}");
    }
}
