//! Kinetic-energy restitution (end of the paper, Fig. 4).
//!
//! `a_et = m(u2² + v2²)/E1`, `a_er = J ω2²/E1`, `a_e = a_et + a_er`, with
//! `E1 = m(u1² + v1²) + J ω1²` and `J = 2mr²/5` (solid sphere). The mass cancels, so everything
//! is written with the rim speeds `ω r`.

/// Twice the kinetic energy per unit mass of a solid sphere: `u² + v² + (2/5)(ω r)²` (m²/s²),
/// for velocity components `u`, `v` (m/s) and rim speed `omega_r` = ω r (m/s).
#[inline]
pub fn specific_energy(u: f64, v: f64, omega_r: f64) -> f64 {
    u * u + v * v + 0.4 * omega_r * omega_r
}

/// Energy restitution coefficients `(a_et, a_er, a_e)` for the state before (`u1`, `v1`,
/// rim speed `w1r` = ω1 r) and after (`u2`, `v2`, `w2r`), all in m/s.
/// If the incoming energy is zero (particle at rest, not spinning) all three are 0.
#[inline]
pub fn energy_restitution(
    u1: f64,
    v1: f64,
    w1r: f64,
    u2: f64,
    v2: f64,
    w2r: f64,
) -> (f64, f64, f64) {
    let e1 = specific_energy(u1, v1, w1r);
    let inv = if e1 > 0.0 { 1.0 / e1 } else { 0.0 };
    let a_et = (u2 * u2 + v2 * v2) * inv;
    let a_er = 0.4 * w2r * w2r * inv;
    (a_et, a_er, a_et + a_er)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_translation_and_pure_rotation() {
        // No spin, v2 = −v1/2, u unchanged: a_et = (u² + v²/4)/(u² + v²).
        let (et, er, e) = energy_restitution(3.0, -4.0, 0.0, 3.0, 2.0, 0.0);
        assert!((et - 13.0 / 25.0).abs() < 1e-15 && er == 0.0 && e == et);
        // Rolling without translation change: rotational share (2/5) w² / (u²+v²).
        let (_, er, _) = energy_restitution(3.0, -4.0, 0.0, 0.0, 0.0, 5.0);
        assert!((er - 0.4).abs() < 1e-15);
        assert_eq!(
            energy_restitution(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn sphere_inertia_is_two_fifths() {
        // J ω² / (m r²ω²) = 2/5 for a solid sphere: check against mass properties of state.rs.
        let p = crate::state::ParticleProps {
            diameter: 1e-4,
            density: 3950.0,
        };
        let ratio = p.inertia() / (p.mass() * p.radius() * p.radius());
        assert!((ratio - 0.4).abs() < 1e-14);
    }
}
