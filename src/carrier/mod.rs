//! The carrier gas: a field that gives the gas state at a point.
//!
//! Vorticity is a separate query, asked only when an effect needs it (Magnus lift, spin torque,
//! Saffman lift), so an effect the scene does not name costs nothing.

use crate::state::{Point2, Vec2};

/// Gas state at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasSample {
    /// Gas velocity u (m/s).
    pub velocity: Vec2,
    /// Gas density ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

/// A prescribed carrier-gas field.
pub trait CarrierField: Send + Sync {
    /// Gas velocity, density and viscosity at `p`.
    fn sample(&self, p: &Point2) -> GasSample;
    /// Vorticity ζ = ∂u_y/∂x − ∂u_x/∂y at `p` (1/s). Called only by effects that need it.
    fn vorticity(&self, p: &Point2) -> f64;
}
pub mod grid;
