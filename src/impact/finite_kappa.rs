//! The finite-κ solution of the paper's Cauchy problem (5)–(6), eq. (7), and the angle α(κ)
//! defined by eq. (8) (the paper's Fig. 2).
//!
//! Eq. (5), with the mean normal force over the impact time, is linear in (u, ω); in the
//! "impulse time" τ = ∫ f̂_n/m dt ∈ [0, −v1(a_n + 1)] the slip s = u + ωr obeys
//! ds/dτ = −κ(2 + A)/2 · s + (5/2) sin α, which integrates in closed form.
//!
//! **Misprint in the paper's eq. (7).** Re-deriving ω2 from eq. (5) gives the last bracket of
//! ω2 as `(1 − E − 2B/A)`, not `(1 − E + 2B/A)` as printed. Only the corrected sign has the
//! paper's own κ → ∞ limit (the stick formulas (11)–(12) with eq. (10)) and agrees with a
//! numerical integration of eq. (5); both are tests below. u2 is printed correctly.
//!
//! Numerics: `E − 1 = expm1(B)` and `1 − E + B = −(expm1(B) − B)`, the latter by its Taylor
//! series for |B| < 0.1; `A tan α = 5 sin α`, so nothing blows up as α → ±π/2.

use super::tsirkunov::limit_half_angle_tan;

/// `expm1(x) − x = x²/2 + x³/6 + …`, accurate for every x (series below |x| = 0.1, where the
/// direct difference would cancel).
#[inline]
pub fn expm1_minus_x(x: f64) -> f64 {
    if x.abs() < 0.1 {
        // Horner in x of x²(1/2 + x/6 + x²/24 + … + x⁷/362880); truncation < 1e-18 relative.
        let p = 1.0 / 362_880.0;
        let p = p * x + 1.0 / 40_320.0;
        let p = p * x + 1.0 / 5_040.0;
        let p = p * x + 1.0 / 720.0;
        let p = p * x + 1.0 / 120.0;
        let p = p * x + 1.0 / 24.0;
        let p = p * x + 1.0 / 6.0;
        let p = p * x + 0.5;
        x * x * p
    } else {
        x.exp_m1() - x
    }
}

/// Eq. (7), with the corrected sign (module docs): `(u2, ω2)` after an impact with friction
/// coefficient `kappa` = κ > 0 (s/m, finite) and force angle `alpha` = α (rad, |α| < π/2), for
/// incoming wall-frame `u1`, `v1 < 0` (m/s), `omega1` (rad/s), radius `r` (m) and normal
/// restitution `a_n`.
///
/// `A = 5 cos α`, `B = κ v1 (a_n + 1)(2 + A)/2`, `E = exp B`:
/// - `u2 = [u1(2E + A) + 2ω1 r (E − 1) + 2A tan α (1 − E + B)/((2 + A)κ)] / (2 + A)`
/// - `ω2 = [(u1/r) A (E − 1) + ω1 (AE + 2) + A² tan α (1 − E − 2B/A)/((2 + A) r κ)] / (2 + A)`
pub fn eq7(u1: f64, v1: f64, omega1: f64, r: f64, a_n: f64, kappa: f64, alpha: f64) -> (f64, f64) {
    let (sa, ca) = alpha.sin_cos();
    let a = 5.0 * ca;
    let two_a = 2.0 + a;
    let b = kappa * v1 * (a_n + 1.0) * two_a * 0.5;
    let em1 = b.exp_m1(); // E − 1
    let g = expm1_minus_x(b); // −(1 − E + B)
    let u2 = (u1 * (two_a + 2.0 * em1) + 2.0 * omega1 * r * em1 - 10.0 * sa * g / (two_a * kappa))
        / two_a;
    let omega2 = ((u1 / r) * a * em1
        + omega1 * (two_a + a * em1)
        + 5.0 * sa * (-a * em1 - 2.0 * b) / (two_a * r * kappa))
        / two_a;
    (u2, omega2)
}

/// The κ → ∞ limit of eq. (7) for a given α: `u2 = [A u1 − 2ω1 r + 5 sin α v1 (a_n + 1)]/(2 + A)`,
/// `ω2 = [−A u1/r + 2ω1 − 5 sin α v1 (a_n + 1)/r]/(2 + A)`. With α = α_l these are the stick
/// formulas (tested).
pub fn eq7_rigid(u1: f64, v1: f64, omega1: f64, r: f64, a_n: f64, alpha: f64) -> (f64, f64) {
    let (sa, ca) = alpha.sin_cos();
    let a = 5.0 * ca;
    let p = 5.0 * sa * v1 * (a_n + 1.0);
    let u2 = (a * u1 - 2.0 * omega1 * r + p) / (2.0 + a);
    let omega2 = (-a * u1 / r + 2.0 * omega1 - p / r) / (2.0 + a);
    (u2, omega2)
}

/// Eq. (8) as a residual: `u2(ω1 = 0)/u1 − a_τ` from eq. (7), for incidence speed `speed_in`
/// (m/s) and angle `beta` ∈ (0, π/2) (rad). The radius cancels out.
pub fn eq8_residual(kappa: f64, alpha: f64, speed_in: f64, beta: f64, a_n: f64, a_tau: f64) -> f64 {
    let (sb, cb) = beta.sin_cos();
    let (u1, v1) = (speed_in * cb, -speed_in * sb);
    let (u2, _) = eq7(u1, v1, 0.0, 1.0, a_n, kappa, alpha);
    u2 / u1 - a_tau
}

/// Why α(κ) could not be found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AlphaError {
    /// κ, V1 or β outside the domain (κ > 0 finite, V1 > 0, 0 < β < π/2).
    #[error("α(κ) needs κ > 0 (s/m), V1 > 0 (m/s) and 0 < β < π/2; got something else")]
    Domain,
    /// Eq. (8) has no root with |α| < π/2 for these inputs.
    #[error("eq. (8) has no root α in (−π/2, π/2) for these κ, V1, β, a_n, a_τ")]
    NoRoot,
}

/// α(κ): the root of eq. (8) of smallest magnitude in (−π/2, π/2) (the paper's Fig. 2), for
/// κ (s/m), V1 (m/s), β (rad) and the restitution coefficients `a_n`, `a_τ`.
///
/// Brackets by scanning α outward from 0 on both sides (256 steps a side), then bisects to full
/// precision. Returns [`AlphaError::NoRoot`] when no bracket exists.
pub fn alpha_of_kappa(
    kappa: f64,
    speed_in: f64,
    beta: f64,
    a_n: f64,
    a_tau: f64,
) -> Result<f64, AlphaError> {
    let ok = kappa > 0.0
        && kappa.is_finite()
        && speed_in > 0.0
        && speed_in.is_finite()
        && beta > 0.0
        && beta < std::f64::consts::FRAC_PI_2;
    if !ok {
        return Err(AlphaError::Domain);
    }
    let f = |alpha: f64| eq8_residual(kappa, alpha, speed_in, beta, a_n, a_tau);
    let f0 = f(0.0);
    if f0 == 0.0 {
        return Ok(0.0);
    }
    const N: usize = 256;
    let step = (std::f64::consts::FRAC_PI_2 * (1.0 - 1e-9)) / N as f64;
    let (mut prev_p, mut prev_m, mut fp, mut fm) = (0.0, 0.0, f0, f0);
    for i in 1..=N {
        let ap = step * i as f64;
        let fap = f(ap);
        if fap == 0.0 || (fap < 0.0) != (fp < 0.0) {
            return Ok(bisect(f, prev_p, fp, ap, fap));
        }
        let am = -ap;
        let fam = f(am);
        if fam == 0.0 || (fam < 0.0) != (fm < 0.0) {
            return Ok(bisect(f, am, fam, prev_m, fm));
        }
        (prev_p, fp, prev_m, fm) = (ap, fap, am, fam);
    }
    Err(AlphaError::NoRoot)
}

/// Bisection on [lo, hi] with f(lo), f(hi) of opposite signs (or one of them zero).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut flo: f64, mut hi: f64, fhi: f64) -> f64 {
    if flo == 0.0 {
        return lo;
    }
    if fhi == 0.0 {
        return hi;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let fmid = f(mid);
        if fmid == 0.0 {
            return mid;
        }
        if (fmid < 0.0) == (flo < 0.0) {
            (lo, flo) = (mid, fmid);
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// α_l = lim α(κ) as κ → ∞ from eq. (10): `2 atan z`. `None` when eq. (10) has no real root.
pub fn alpha_limit(speed_in: f64, beta: f64, a_n: f64, a_tau: f64) -> Option<f64> {
    let _ = speed_in; // enters only through a_n
    let (sb, cb) = beta.sin_cos();
    limit_half_angle_tan(a_n, a_tau, sb, cb).map(|z| 2.0 * z.atan())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::impact::tsirkunov::{k_from_z, stick};

    #[test]
    fn expm1_minus_x_is_accurate_both_sides_of_the_switch() {
        for &x in &[
            1e-150, 1e-8, -1e-5, 0.0999, -0.0999, 0.1, -0.1, 0.5, -3.0, -700.0,
        ] {
            let got = expm1_minus_x(x);
            // Reference: long Taylor series for small x, direct formula for large.
            let refv = if x.abs() < 0.6 {
                let (mut term, mut sum) = (x * x / 2.0, 0.0);
                for n in 3..40 {
                    sum += term;
                    term *= x / n as f64;
                }
                sum
            } else {
                x.exp_m1() - x
            };
            assert!(((got - refv) / refv).abs() < 1e-14, "{x}: {got} vs {refv}");
        }
    }

    /// RK4 integration of eq. (5) in impulse time τ ∈ [0, −v1(a_n + 1)].
    fn integrate_eq5(
        u1: f64,
        v1: f64,
        w1: f64,
        r: f64,
        a_n: f64,
        kappa: f64,
        alpha: f64,
    ) -> (f64, f64) {
        let (sa, ca) = alpha.sin_cos();
        let rhs = |u: f64, w: f64| {
            let s = u + w * r;
            (-kappa * s, 2.5 / r * (sa - kappa * s * ca))
        };
        let p = -v1 * (a_n + 1.0);
        let n = 20_000;
        let h = p / n as f64;
        let (mut u, mut w) = (u1, w1);
        for _ in 0..n {
            let k1 = rhs(u, w);
            let k2 = rhs(u + 0.5 * h * k1.0, w + 0.5 * h * k1.1);
            let k3 = rhs(u + 0.5 * h * k2.0, w + 0.5 * h * k2.1);
            let k4 = rhs(u + h * k3.0, w + h * k3.1);
            u += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        (u, w)
    }

    #[test]
    fn eq7_solves_eq5() {
        let r = 1e-4;
        for &(u1, v1, w1, a_n, kappa, alpha) in &[
            (180.0, -85.0, 0.0, 0.6, 0.01, 0.4),
            (50.0, -20.0, 3e5, 0.8, 0.05, -0.3),
            (10.0, -30.0, -2e5, 0.3, 0.002, 1.2),
            (100.0, -1.0, 1e4, 0.95, 1e-4, 0.7),
        ] {
            let (u2, w2) = eq7(u1, v1, w1, r, a_n, kappa, alpha);
            let (ui, wi) = integrate_eq5(u1, v1, w1, r, a_n, kappa, alpha);
            let scale = u1.abs() + (w1 * r).abs() + v1.abs();
            assert!((u2 - ui).abs() < 1e-9 * scale, "u2 {u2} vs {ui}");
            assert!((w2 - wi).abs() * r < 1e-9 * scale, "w2 {w2} vs {wi}");
        }
    }

    #[test]
    fn eq7_as_printed_does_not_solve_eq5() {
        // The printed "+2B/A" differs from the integration by far more than round-off.
        let (u1, v1, w1, r, a_n, kappa, alpha) = (180.0, -85.0, 0.0, 1e-4, 0.6, 0.01, 0.4);
        let (sa, ca) = f64::sin_cos(alpha);
        let a = 5.0 * ca;
        let b = kappa * v1 * (a_n + 1.0) * (2.0 + a) / 2.0;
        let e = b.exp();
        let printed = (u1 / r * a * (e - 1.0)
            + w1 * (a * e + 2.0)
            + a * a * (sa / ca) / ((2.0 + a) * r * kappa) * (1.0 - e + 2.0 * b / a))
            / (2.0 + a);
        let (_, wi) = integrate_eq5(u1, v1, w1, r, a_n, kappa, alpha);
        assert!((printed - wi).abs() * r > 1.0, "{printed} vs {wi}");
    }

    #[test]
    fn large_kappa_limit_is_the_stick_regime() {
        // κ → ∞ of eq. (7) with α = α_l from eq. (10) gives eqs. (11)–(12), stick lines.
        let r = 5e-5;
        for &(v, beta, a_n, a_tau, w1) in &[
            (200.0, 0.44, 0.61, 0.555, 0.0),
            (200.0, 0.44, 0.61, 0.555, 1e6),
            (50.0, 1.2, 0.3, 0.65, -4e5),
            (500.0, 0.9, 0.2, 0.45, 2e6),
        ] {
            let (sb, cb) = f64::sin_cos(beta);
            let (u1, v1) = (v * cb, -v * sb);
            let z = limit_half_angle_tan(a_n, a_tau, sb, cb).unwrap();
            let alpha_l = 2.0 * z.atan();
            let (us, ws) = stick(a_tau, k_from_z(z), u1, w1, r);
            let (ur, wr) = eq7_rigid(u1, v1, w1, r, a_n, alpha_l);
            let scale = v + (w1 * r).abs();
            assert!((ur - us).abs() < 1e-12 * scale && (wr - ws).abs() * r < 1e-12 * scale);
            for kappa in [1e6, 1e8, 1e10] {
                let (uk, wk) = eq7(u1, v1, w1, r, a_n, kappa, alpha_l);
                // Leading correction is O(1/κ): |Δ| ≲ 10 / (κ |v1|) relative.
                let tol = 1e-12 + 10.0 / (kappa * v1.abs());
                assert!((uk - us).abs() < tol * scale, "κ={kappa}: {uk} vs {us}");
                assert!((wk - ws).abs() * r < tol * scale, "κ={kappa}: {wk} vs {ws}");
            }
        }
    }

    #[test]
    fn alpha_of_kappa_tends_to_alpha_limit() {
        let (v, beta, a_n, a_tau) = (200.0, 0.436, 0.61, 0.555);
        let al = alpha_limit(v, beta, a_n, a_tau).unwrap();
        let a = alpha_of_kappa(1e7, v, beta, a_n, a_tau).unwrap();
        assert!((a - al).abs() < 1e-6, "{a} vs {al}");
        // The root really solves eq. (8).
        let a1 = alpha_of_kappa(0.05, v, beta, a_n, a_tau).unwrap();
        assert!(eq8_residual(0.05, a1, v, beta, a_n, a_tau).abs() < 1e-13);
    }

    #[test]
    fn alpha_of_kappa_reports_domain_and_missing_roots() {
        assert_eq!(
            alpha_of_kappa(0.0, 200.0, 0.4, 0.6, 0.5),
            Err(AlphaError::Domain)
        );
        assert_eq!(
            alpha_of_kappa(1.0, 200.0, 0.0, 0.6, 0.5),
            Err(AlphaError::Domain)
        );
        // κ → 0: no friction, eq. (7) gives u2 ≈ u1 for every α, so a_τ = 0.5 is out of reach.
        let r = alpha_of_kappa(1e-6, 200.0, 0.4, 0.6, 0.5);
        assert_eq!(r, Err(AlphaError::NoRoot));
    }
}
