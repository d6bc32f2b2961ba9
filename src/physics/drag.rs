//! Drag: `F_drag = −(m/τ_p) f(Re_p) w` with `f = C_D Re_p/24` (physics.md).

use super::DragLaw;

/// Particle Reynolds number `Re_p = ρ|w|d/μ` (dimensionless), for gas density `rho` (kg/m³),
/// slip speed `slip` = |v − u| (m/s), diameter `d` (m) and viscosity `mu` (Pa s).
#[inline]
pub fn particle_reynolds(rho: f64, slip: f64, d: f64, mu: f64) -> f64 {
    rho * slip * d / mu
}

/// Reynolds number above which Schiller–Naumann is replaced by the Newton regime C_D = 0.44.
pub const SCHILLER_NAUMANN_RE_MAX: f64 = 1000.0;

/// Drag factor `f = C_D Re_p / 24` (dimensionless; f = 1 is Stokes drag) at `re_p` ≥ 0.
///
/// - [`DragLaw::Stokes`] gives f = 1.
/// - [`DragLaw::SchillerNaumann`] follows (Schiller & Naumann 1933; Clift, Grace & Weber 1978, Table 5.2):
///   f = 1 + 0.15 Re_p^0.687 for Re_p ≤ 1000, and C_D = 0.44 above, i.e. f = 0.44 Re_p/24.
///   The two branches do not meet exactly: at Re_p = 1000 they give 18.2613 and 18.3333, a
///   jump of +0.0720 (+0.39 %).
#[inline]
pub fn drag_factor(law: DragLaw, re_p: f64) -> f64 {
    match law {
        DragLaw::Stokes => 1.0,
        DragLaw::SchillerNaumann => schiller_naumann(re_p),
    }
}

/// Schiller–Naumann drag factor f(Re_p) (see [`drag_factor`]).
#[inline]
pub fn schiller_naumann(re_p: f64) -> f64 {
    if re_p <= SCHILLER_NAUMANN_RE_MAX {
        1.0 + 0.15 * re_p.powf(0.687)
    } else {
        0.44 * re_p / 24.0
    }
}

/// Drag coefficient `C_D = 24 f / Re_p` (dimensionless), for `re_p` > 0.
#[inline]
pub fn drag_coefficient(law: DragLaw, re_p: f64) -> f64 {
    24.0 * drag_factor(law, re_p) / re_p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stokes_is_one_and_schiller_naumann_tends_to_it() {
        assert_eq!(drag_factor(DragLaw::Stokes, 123.0), 1.0);
        assert_eq!(drag_factor(DragLaw::SchillerNaumann, 0.0), 1.0);
        assert!((drag_factor(DragLaw::SchillerNaumann, 1e-6) - 1.0).abs() < 2e-5);
    }

    #[test]
    fn schiller_naumann_textbook_values() {
        // C_D(Re = 1) = 24 (1 + 0.15) = 27.6; C_D(Re = 100) = 0.24 (1 + 0.15 · 100^0.687) ≈ 1.092 (standard curve ≈ 1.09)
        assert!((drag_coefficient(DragLaw::SchillerNaumann, 1.0) - 27.6).abs() < 1e-12);
        let cd100 = 0.24 * (1.0 + 0.15 * 100f64.powf(0.687));
        assert!((drag_coefficient(DragLaw::SchillerNaumann, 100.0) - cd100).abs() < 1e-12);
        assert!((cd100 - 1.0918).abs() < 1e-3);
        // Newton regime
        assert!((drag_coefficient(DragLaw::SchillerNaumann, 5e4) - 0.44).abs() < 1e-12);
    }

    #[test]
    fn jump_at_re_1000_is_the_documented_0_39_percent() {
        let below = schiller_naumann(1000.0);
        let above = schiller_naumann(1000.0 * (1.0 + 1e-12));
        let jump = above - below;
        assert!((below - 18.2613).abs() < 1e-3, "{below}");
        assert!((jump - 0.0720).abs() < 1e-3, "{jump}");
        assert!(jump / below < 0.004);
        // monotone across the switch
        assert!(above > below);
    }
}
