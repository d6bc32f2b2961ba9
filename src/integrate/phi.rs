//! The φ-functions of exponential integrators, `φ_0(x) = eˣ`, `φ_{k+1}(x) = (φ_k(x) − 1/k!)/x`,
//! i.e. `φ_k(x) = Σ_{j≥0} x^j/(j+k)!`, evaluated without cancellation: a truncated Taylor series
//! for |x| < 1 and `expm1` with the recurrence otherwise (where the recurrence loses less than
//! one digit).

/// Terms of the series: x^20/23! ≈ 4·10⁻²³ for |x| < 1.
const TERMS: usize = 21;

/// `(eˣ, φ1(x), φ2(x), φ3(x))`.
#[inline]
pub fn phi0123(x: f64) -> (f64, f64, f64, f64) {
    if x == 0.0 {
        return (1.0, 1.0, 0.5, 1.0 / 6.0);
    }
    if x.abs() < 1.0 {
        // Horner on Σ x^j/(j+k)!, from the top term down: coefficient of x^j in φ_k is 1/(j+k)!.
        let series = |k: usize| {
            let mut fact = 1.0; // (TERMS - 1 + k)!
            for i in 2..=(TERMS - 1 + k) {
                fact *= i as f64;
            }
            let mut acc = 0.0;
            let mut n = TERMS - 1 + k;
            for _ in 0..TERMS {
                acc = acc * x + 1.0 / fact;
                fact /= n.max(1) as f64;
                n = n.saturating_sub(1);
            }
            acc
        };
        let p1 = series(1);
        (x.exp(), p1, series(2), series(3))
    } else {
        let em1 = x.exp_m1();
        let p1 = em1 / x;
        let p2 = (p1 - 1.0) / x;
        let p3 = (p2 - 0.5) / x;
        (em1 + 1.0, p1, p2, p3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_arguments_match_the_leading_terms() {
        for x in [1e-12, -1e-9, 3e-5, -0.2, 0.7, -0.999] {
            let (e, p1, p2, p3) = phi0123(x);
            assert!((e - f64::exp(x)).abs() < 1e-15);
            // compare with long-double-free reference: direct series with many terms
            let reference = |k: i32| {
                let mut s = 0.0;
                let mut term = 1.0;
                for i in 1..=k {
                    term /= i as f64;
                }
                for j in 0..40 {
                    s += term;
                    term *= x / (j + k + 1) as f64;
                }
                s
            };
            assert!((p1 - reference(1)).abs() < 1e-15 * reference(1), "x = {x}");
            assert!((p2 - reference(2)).abs() < 1e-15 * reference(2), "x = {x}");
            assert!((p3 - reference(3)).abs() < 1e-15 * reference(3), "x = {x}");
        }
    }

    #[test]
    fn branches_agree_at_one_and_large_arguments_behave() {
        let a = phi0123(-1.0 + 1e-15); // series
        let b = phi0123(-1.0); // recurrence
        assert!(
            (a.1 - b.1).abs() < 1e-14 && (a.2 - b.2).abs() < 1e-14 && (a.3 - b.3).abs() < 1e-14
        );
        // x → −∞: φ_k(x) ≈ −1/((k−1)! x) (leading term), finite and positive
        let x = -1e6;
        let (e, p1, p2, p3) = phi0123(x);
        assert_eq!(e, 0.0);
        assert!((p1 * -x - 1.0).abs() < 1e-12);
        assert!((p2 * -x - 1.0).abs() < 1e-5);
        assert!((p3 * -x - 0.5).abs() < 1e-5);
        // the recurrence itself: φ_{k+1}(x) = (φ_k(x) − 1/k!)/x
        let x = -3.7;
        let (e, p1, p2, p3) = phi0123(x);
        assert!((p1 - (e - 1.0) / x).abs() < 1e-15);
        assert!((p2 - (p1 - 1.0) / x).abs() < 1e-15);
        assert!((p3 - (p2 - 0.5) / x).abs() < 1e-15);
    }
}
