//! Uniform (plug) flow: the same gas state everywhere.

use super::PotentialFlow;
use crate::state::{Point2, Vec2};

/// Uniform gas flow with velocity `velocity` (m/s), density `density` (kg/m³) and dynamic
/// viscosity `viscosity` (Pa s). Vorticity is zero. An exact inviscid solution between parallel
/// walls (scene S3 `channel`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniform {
    /// Gas velocity (m/s).
    pub velocity: Vec2,
    /// Gas density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

impl Uniform {
    /// A uniform flow.
    pub fn new(velocity: Vec2, density: f64, viscosity: f64) -> Self {
        Self {
            velocity,
            density,
            viscosity,
        }
    }
}

impl PotentialFlow for Uniform {
    #[inline]
    fn velocity_at(&self, _p: &Point2) -> Vec2 {
        self.velocity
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

    #[test]
    fn the_same_everywhere_and_irrotational() {
        let f = Uniform::new(Vec2::new(3.0, -4.0), 1.2, 1.8e-5);
        for p in [Point2::new(0.0, 0.0), Point2::new(-7.0, 1e3)] {
            let s = f.sample(&p);
            assert_eq!(s.velocity, Vec2::new(3.0, -4.0));
            assert_eq!((s.density, s.viscosity), (1.2, 1.8e-5));
            assert_eq!(f.vorticity(&p), 0.0);
        }
    }
}
