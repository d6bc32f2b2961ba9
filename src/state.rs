//! Vectors, particle properties and the ODE state of one particle.
//!
//! The integrators see the state as a 5-vector `y = (x, y, v_x, v_y, ω)` ([`StateVec`]);
//! everything else uses the named view [`ParticleState`].

use nalgebra::{Point2 as NaPoint2, SVector, Vector2};

/// A 2-D vector (m, m/s, N, … as the name says).
pub type Vec2 = Vector2<f64>;
/// A point in the plane (m).
pub type Point2 = NaPoint2<f64>;
/// The integrators' state `(x, y, v_x, v_y, ω)`: m, m, m/s, m/s, rad/s.
pub type StateVec = SVector<f64, 5>;

/// `ẑ × v = (−v_y, v_x)`: the vector `v` turned a quarter turn counter-clockwise.
#[inline]
pub fn z_cross(v: &Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// Position, velocity and spin of one particle at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleState {
    /// Time (s).
    pub t: f64,
    /// Centre position (m).
    pub pos: Point2,
    /// Centre velocity (m/s).
    pub vel: Vec2,
    /// Spin ω_z, counter-clockwise positive (rad/s).
    pub omega: f64,
}

impl ParticleState {
    /// The integrators' 5-vector of this state.
    #[inline]
    pub fn to_vec(&self) -> StateVec {
        StateVec::new(self.pos.x, self.pos.y, self.vel.x, self.vel.y, self.omega)
    }

    /// The state at time `t` from an integrator 5-vector.
    #[inline]
    pub fn from_vec(t: f64, y: &StateVec) -> Self {
        Self { t, pos: Point2::new(y[0], y[1]), vel: Vec2::new(y[2], y[3]), omega: y[4] }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite() && self.to_vec().iter().all(|c| c.is_finite())
    }
}

/// Size and material of a spherical particle, with the derived mass properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleProps {
    /// Diameter d (m).
    pub diameter: f64,
    /// Material density ρ_p (kg/m³).
    pub density: f64,
}

impl ParticleProps {
    /// Radius r = d/2 (m).
    #[inline]
    pub fn radius(&self) -> f64 {
        0.5 * self.diameter
    }
    /// Mass m = ρ_p π d³ / 6 (kg).
    #[inline]
    pub fn mass(&self) -> f64 {
        self.density * std::f64::consts::PI * self.diameter.powi(3) / 6.0
    }
    /// Moment of inertia about the centre J = m d² / 10 = (2/5) m r² (kg m²).
    #[inline]
    pub fn inertia(&self) -> f64 {
        self.mass() * self.diameter * self.diameter / 10.0
    }
    /// Stokes response time τ_p = ρ_p d² / (18 μ) (s), for gas viscosity `mu` (Pa s).
    #[inline]
    pub fn tau_p(&self, mu: f64) -> f64 {
        self.density * self.diameter * self.diameter / (18.0 * mu)
    }
    /// Stokes spin relaxation time τ_ω = ρ_p d² / (60 μ) = 0.3 τ_p (s).
    #[inline]
    pub fn tau_omega(&self, mu: f64) -> f64 {
        self.density * self.diameter * self.diameter / (60.0 * mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_of_a_sphere_is_two_fifths_m_r_squared() {
        let p = ParticleProps { diameter: 1e-4, density: 3950.0 };
        let r = p.radius();
        assert!((p.inertia() - 0.4 * p.mass() * r * r).abs() <= 1e-15 * p.inertia());
        assert!((p.tau_omega(1.8e-5) / p.tau_p(1.8e-5) - 0.3).abs() < 1e-14);
    }

    #[test]
    fn state_round_trips_through_the_vector() {
        let s = ParticleState { t: 1.5, pos: Point2::new(1.0, 2.0), vel: Vec2::new(3.0, 4.0), omega: 5.0 };
        assert_eq!(ParticleState::from_vec(1.5, &s.to_vec()), s);
    }
}
