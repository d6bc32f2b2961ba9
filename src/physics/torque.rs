//! Spin drag torque `T_spin = −8π μ r³ Ω f_R(Re_r)` (physics.md), `Ω = ω − ζ/2` (rad/s),
//! `Re_r = ρ|Ω|d²/μ` (diameter-based).

use super::TorqueLaw;

/// Rotational Reynolds number `Re_r = ρ|Ω|d²/μ` (dimensionless), for gas density `rho`
/// (kg/m³), relative spin `omega_rel` (rad/s), diameter `d` (m), viscosity `mu` (Pa s).
#[inline]
pub fn rotational_reynolds(rho: f64, omega_rel: f64, d: f64, mu: f64) -> f64 {
    rho * omega_rel.abs() * d * d / mu
}

/// Torque factor `f_R = C_R Re_r/(64π)` (dimensionless; 1 is the Stokes torque `−8πμr³Ω`).
///
/// - [`TorqueLaw::None`] gives 0 (no torque).
/// - [`TorqueLaw::Stokes`] gives 1.
/// - [`TorqueLaw::Dennis`] (Dennis, Singh & Ingham 1980) gives [`dennis`].
#[inline]
pub fn torque_factor(law: TorqueLaw, re_r: f64) -> f64 {
    match law {
        TorqueLaw::None => 0.0,
        TorqueLaw::Stokes => 1.0,
        TorqueLaw::Dennis => dennis(re_r),
    }
}

/// Dennis, Singh & Ingham (1980) torque factor: `C_R = 64π/Re_r` (f_R = 1) for Re_r ≤ 32 and
/// `C_R = 12.9/√Re_r + 128.4/Re_r` for 32 < Re_r < 1000, so
/// `f_R = (12.9 √Re_r + 128.4)/(64π)` there. Above Re_r = 1000 the second branch is extrapolated.
///
/// The branches nearly meet at Re_r = 32: the upper one gives
/// `(12.9·√32 + 128.4)/(64π) = 1.001548`, a jump of +0.155 % in f_R.
#[inline]
pub fn dennis(re_r: f64) -> f64 {
    if re_r <= 32.0 {
        1.0
    } else {
        (12.9 * re_r.sqrt() + 128.4) / (64.0 * std::f64::consts::PI)
    }
}

/// Spin drag torque `T = −8π μ r³ Ω f_R` (N m), for viscosity `mu` (Pa s), radius `r` (m),
/// relative spin `omega_rel` (rad/s) and torque factor `f_r`.
#[inline]
pub fn spin_torque(mu: f64, r: f64, omega_rel: f64, f_r: f64) -> f64 {
    -8.0 * std::f64::consts::PI * mu * r * r * r * omega_rel * f_r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleProps;

    #[test]
    fn dennis_is_stokes_at_small_re_r() {
        for re in [0.0, 1e-6, 1.0, 31.9, 32.0] {
            assert_eq!(dennis(re), 1.0);
        }
    }

    #[test]
    fn dennis_branches_meet_at_32_within_0_16_percent() {
        let upper = dennis(32.0 * (1.0 + 1e-14));
        let jump = upper - 1.0;
        assert!(jump > 0.0 && jump < 1.6e-3, "jump {jump}");
        assert!((jump - 1.548e-3).abs() < 1e-5, "jump {jump}");
        // C_R of the upper branch against the lower one at 32
        let cr_low = 64.0 * std::f64::consts::PI / 32.0;
        let cr_up = 12.9 / 32f64.sqrt() + 128.4 / 32.0;
        assert!(((cr_up - cr_low) / cr_low - jump).abs() < 1e-12);
    }

    #[test]
    fn stokes_torque_relaxes_spin_with_tau_omega() {
        // J dω/dt = −8πμr³ω ⇒ dω/dt = −ω/τ_ω with τ_ω = ρ_p d²/(60μ)
        let p = ParticleProps {
            diameter: 1e-4,
            density: 3950.0,
        };
        let mu = 1.8e-5;
        let rate = spin_torque(mu, p.radius(), 1.0, 1.0) / p.inertia();
        assert!((rate * p.tau_omega(mu) + 1.0).abs() < 1e-12);
        assert_eq!(torque_factor(TorqueLaw::None, 10.0), 0.0);
        assert_eq!(torque_factor(TorqueLaw::Stokes, 1e4), 1.0);
    }
}
