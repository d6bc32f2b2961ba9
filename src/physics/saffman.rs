//! Saffman (1965) shear-induced lift, zero in potential flow.

use super::magnus::sgn;
use crate::state::{Vec2, z_cross};

/// Saffman shear lift (N), in the vector form of Crowe et al. (*Multiphase Flows with Droplets
/// and Particles*, 2nd ed., eq. 4.118): `F = 1.615 d² √(ρμ) |ζ|^{−1/2} (u − v) × ζẑ`
/// `= 1.615 d² √(ρμ) sgn(ζ) √|ζ| ẑ × w`, for diameter `d` (m), gas density `rho` (kg/m³),
/// viscosity `mu` (Pa s), vorticity `zeta` (1/s) and slip `w = v − u` (m/s). Valid for
/// Re_p ≪ √Re_G ≪ 1, `Re_G = ρ|ζ|d²/μ`.
///
/// Sign: a particle lagging the gas in a shear flow is pushed towards the faster gas (Saffman
/// 1965). NOTE: physics.md writes `ẑ × (−w)`, which gives the opposite direction; this
/// function follows Saffman/Crowe (see the test `lagging_particle_moves_to_faster_gas`).
/// The Mei (1992) correction for larger Re_p is not implemented.
#[inline]
pub fn saffman_force(d: f64, rho: f64, mu: f64, zeta: f64, w: &Vec2) -> Vec2 {
    1.615 * d * d * (rho * mu).sqrt() * sgn(zeta) * zeta.abs().sqrt() * z_cross(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagging_particle_moves_to_faster_gas() {
        // gas u = (γ y, 0), γ > 0: ζ = ∂u_y/∂x − ∂u_x/∂y = −γ; faster gas at larger y.
        let gamma = 100.0;
        let zeta = -gamma;
        let lagging = Vec2::new(-1.0, 0.0); // v − u points against the flow
        let f = saffman_force(1e-4, 1.2, 1.8e-5, zeta, &lagging);
        assert!(f.y > 0.0 && f.x == 0.0);
        // a leading particle goes the other way
        assert!(saffman_force(1e-4, 1.2, 1.8e-5, zeta, &-lagging).y < 0.0);
    }

    #[test]
    fn magnitude_is_saffmans_and_vanishes_without_shear() {
        // |F| = 1.615 μ d² |w| √(γ/ν) (Saffman 1965 with d = 2a: 6.46 μ a² V √(κ/ν))
        let (d, rho, mu, g, wv) = (2e-5, 1.2, 1.8e-5, 400.0, 0.3);
        let f = saffman_force(d, rho, mu, g, &Vec2::new(wv, 0.0));
        let expect = 1.615 * mu * d * d * wv * (g * rho / mu).sqrt();
        assert!((f.norm() - expect).abs() < 1e-12 * expect);
        let a = d / 2.0;
        assert!((6.46 * mu * a * a * wv * (g * rho / mu).sqrt() / expect - 1.0).abs() < 1e-3);
        assert_eq!(
            saffman_force(d, rho, mu, 0.0, &Vec2::new(1.0, 1.0)),
            Vec2::zeros()
        );
    }
}
