//! The first point of [0, 1] at which a few polynomials are all ≤ 0, by Bernstein subdivision.
//!
//! A polynomial of degree n ≤ 8 on [0, 1] in Bernstein form, p(θ) = Σⱼ bⱼ C(n, j) θʲ (1 − θ)ⁿ⁻ʲ:
//! - **hull**: min bⱼ ≤ p ≤ max bⱼ on [0, 1], and p(0) = b₀, p(1) = bₙ;
//! - **Descartes' rule for the Bernstein basis**: p has at most as many roots in (0, 1) as
//!   the sequence b₀ … bₙ has sign changes (so exactly one root when b₀ > 0 ≥ bₙ with one
//!   change);
//! - **de Casteljau at ½** gives the Bernstein coefficients on each half, exactly up to
//!   rounding (averages only).
//!
//! [`first_inside`] walks [0, 1] depth-first, left half first: a sub-interval is dropped when
//! one polynomial has all its coefficients > 0 there (it is positive throughout), answered at
//! its start when all polynomials are ≤ 0 there, and answered by a bracketed, safeguarded Newton root
//! when all polynomials but one are ≤ 0 throughout and that one has a single sign change.
//! Otherwise it is halved. At the deepest level (2⁻⁴⁴ of the step) an interval whose violating
//! polynomials dip at most κ below zero is a graze and dropped (the callers choose κ so that
//! this is a quarter of the contact tolerance in distance); any other is answered at its
//! start. Degree ≤ 8 covers |x(θ) − c|² for a path of degree 4 (Dormand–Prince dense output).
//! Source: Farouki & Rajan, "On the numerical condition of polynomials in Bernstein form",
//! CAGD 4 (1987); Lane & Riesenfeld, "Bounds on a polynomial", BIT 21 (1981).

/// Highest degree handled.
pub const MAX_DEGREE: usize = 8;
/// Deepest subdivision (θ resolution 2⁻⁴⁴ ≈ 5.7e-14).
const MAX_DEPTH: u32 = 44;
/// Iterations of the final polish (safeguarded Newton; bisection alone needs ≤ 53).
const POLISH_ITERATIONS: usize = 80;

const N1: usize = MAX_DEGREE + 1;

/// Binomial coefficients C(n, k), n, k ≤ 8.
const fn binomials() -> [[f64; N1]; N1] {
    let mut t = [[0.0; N1]; N1];
    let mut n = 0;
    while n < N1 {
        t[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    t
}

const BINOM: [[f64; N1]; N1] = binomials();

/// RATIO[n][j][i] = C(j, i)/C(n, i), the power-to-Bernstein weights.
const fn ratios() -> [[[f64; N1]; N1]; N1] {
    let mut t = [[[0.0; N1]; N1]; N1];
    let mut n = 0;
    while n < N1 {
        let mut j = 0;
        while j <= n {
            let mut i = 0;
            while i <= j {
                t[n][j][i] = BINOM[j][i] / BINOM[n][i];
                i += 1;
            }
            j += 1;
        }
        n += 1;
    }
    t
}

const RATIO: [[[f64; N1]; N1]; N1] = ratios();

/// A polynomial on [0, 1] in Bernstein form, degree ≤ [`MAX_DEGREE`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bernstein {
    b: [f64; N1],
    n: usize,
}

impl Bernstein {
    /// From power-basis coefficients p(θ) = Σᵢ aᵢ θⁱ (at most 9 of them; at least one):
    /// bⱼ = Σ_{i ≤ j} C(j, i)/C(n, i) aᵢ.
    #[inline]
    pub fn from_power(a: &[f64]) -> Self {
        let n = a.len().clamp(1, N1) - 1;
        let w = &RATIO[n];
        let mut b = [0.0; N1];
        for (j, bj) in b.iter_mut().enumerate().take(n + 1) {
            let mut s = 0.0;
            for (i, ai) in a.iter().enumerate().take(j + 1) {
                s += w[j][i] * ai;
            }
            *bj = s;
        }
        Self { b, n }
    }

    /// The coefficients b₀ … bₙ.
    #[inline]
    pub fn coefficients(&self) -> &[f64] {
        &self.b[..=self.n]
    }

    /// p + c (the Bernstein basis sums to one).
    #[inline]
    pub fn plus(mut self, c: f64) -> Self {
        self.b[..=self.n].iter_mut().for_each(|b| *b += c);
        self
    }

    /// −p.
    #[inline]
    pub fn negated(mut self) -> Self {
        self.b[..=self.n].iter_mut().for_each(|b| *b = -*b);
        self
    }

    /// (min bⱼ, max bⱼ): bounds of p on [0, 1]. NaN coefficients give NaN bounds.
    #[inline]
    pub fn range(&self) -> (f64, f64) {
        let c = self.coefficients();
        let mut lo = c[0];
        let mut hi = c[0];
        for &v in &c[1..] {
            if v < lo || v.is_nan() {
                lo = v;
            }
            if v > hi || v.is_nan() {
                hi = v;
            }
        }
        (lo, hi)
    }

    /// Sign changes in b₀ … bₙ, zeros skipped.
    pub fn sign_changes(&self) -> usize {
        let mut last = 0.0f64;
        let mut k = 0;
        for &v in self.coefficients() {
            if v != 0.0 {
                if last != 0.0 && (v > 0.0) != (last > 0.0) {
                    k += 1;
                }
                last = v;
            }
        }
        k
    }

    /// p at t ∈ [0, 1] (de Casteljau): the value of [`Bernstein::eval_with_slope`].
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        self.eval_with_slope(t).0
    }

    /// p(t) and dp/dt at t ∈ [0, 1] from one de Casteljau triangle: its last level is
    /// p = (1 − t) w₀ + t w₁ and p′ = n (w₁ − w₀). The degrees the contact search builds (1, 2,
    /// 4 for a face, 2, 4, 8 for a disc) run with the degree a constant, so the triangle is
    /// unrolled; the arithmetic and its order are the same for every degree.
    #[inline]
    pub fn eval_with_slope(&self, t: f64) -> (f64, f64) {
        match self.n {
            0 => (self.b[0], 0.0),
            1 => casteljau::<1>(&self.b, t),
            2 => casteljau::<2>(&self.b, t),
            4 => casteljau::<4>(&self.b, t),
            8 => casteljau::<8>(&self.b, t),
            n => casteljau_n(&self.b, n, t),
        }
    }

    /// The Bernstein form on [lo, hi] ⊆ [0, 1], rescaled to [0, 1] (two de Casteljau splits).
    pub fn restricted(&self, lo: f64, hi: f64) -> Self {
        let n = self.n;
        // Left part [0, hi].
        let mut w = self.b;
        let mut l = [0.0; N1];
        l[0] = w[0];
        let s = 1.0 - hi;
        for (k, lk) in l.iter_mut().enumerate().take(n + 1).skip(1) {
            for j in 0..=n - k {
                w[j] = s * w[j] + hi * w[j + 1];
            }
            *lk = w[0];
        }
        if lo <= 0.0 || hi <= 0.0 {
            return Self { b: l, n };
        }
        // Right part [lo/hi, 1] of that.
        let t = lo / hi;
        let s = 1.0 - t;
        let mut r = [0.0; N1];
        r[n] = l[n];
        for k in 1..=n {
            for j in 0..=n - k {
                l[j] = s * l[j] + t * l[j + 1];
            }
            r[n - k] = l[n - k];
        }
        Self { b: r, n }
    }

    /// The Bernstein forms on [0, ½] and [½, 1], each rescaled to [0, 1].
    pub fn halves(&self) -> (Self, Self) {
        let n = self.n;
        let mut w = self.b;
        let mut l = [0.0; N1];
        let mut r = [0.0; N1];
        l[0] = w[0];
        r[n] = w[n];
        for k in 1..=n {
            for j in 0..=n - k {
                w[j] = 0.5 * (w[j] + w[j + 1]);
            }
            l[k] = w[0];
            r[n - k] = w[n - k];
        }
        (Self { b: l, n }, Self { b: r, n })
    }
}

/// de Casteljau's triangle of degree `N` at t: `w_j ← (1 − t) w_j + t w_{j+1}`, level by level;
/// the value and the slope from its last level (see [`Bernstein::eval_with_slope`]).
#[inline(always)]
fn casteljau<const N: usize>(b: &[f64; N1], t: f64) -> (f64, f64) {
    casteljau_n(b, N, t)
}

/// de Casteljau's triangle of degree `n` (1 ≤ n ≤ [`MAX_DEGREE`]) at t: value and slope.
#[inline(always)]
fn casteljau_n(b: &[f64; N1], n: usize, t: f64) -> (f64, f64) {
    let mut w = *b;
    let s = 1.0 - t;
    for k in 1..n {
        for j in 0..=n - k {
            w[j] = s * w[j] + t * w[j + 1];
        }
    }
    (s * w[0] + t * w[1], n as f64 * (w[1] - w[0]))
}

/// What one sub-interval of the search gives.
enum Look {
    Drop,
    Answer(f64),
    Split,
}

/// One sub-interval [lo, hi] at `depth` with the polynomials' forms `p` on it.
#[inline]
fn look<const M: usize>(
    p: &[Bernstein; M],
    kappa: &[f64; M],
    lo: f64,
    hi: f64,
    depth: u32,
) -> Look {
    let mut at_start = true;
    let mut n_mixed = 0;
    let mut mixed = 0;
    for (i, pi) in p.iter().enumerate() {
        let (min, max) = pi.range();
        if min > 0.0 || min.is_nan() || max.is_nan() {
            return Look::Drop;
        }
        at_start &= pi.b[0] <= 0.0;
        if max > 0.0 {
            n_mixed += 1;
            mixed = i;
        }
    }
    if at_start {
        return Look::Answer(lo);
    }
    if n_mixed == 1 && p[mixed].sign_changes() == 1 {
        let t = polish(&p[mixed], kappa[mixed]);
        return Look::Answer(lo + t * (hi - lo));
    }
    if depth >= MAX_DEPTH {
        let graze = p.iter().zip(kappa).any(|(pi, k)| {
            let (min, max) = pi.range();
            max > 0.0 && min > -k
        });
        return if graze { Look::Drop } else { Look::Answer(lo) };
    }
    Look::Split
}

/// The first θ ∈ [0, 1] at which every `p[i]` is ≤ 0 (see the module docs), `None` if there is
/// none up to grazes of depth ≤ `kappa[i]`. The answer is at the start of the interval when
/// all are ≤ 0 there, else a point where the last one to become ≤ 0 lies in [−κ/8, 0] (or the
/// inner end of a bracket a few ulp wide). NaN coefficients give `None`.
pub fn first_inside<const M: usize>(p: &[Bernstein; M], kappa: &[f64; M]) -> Option<f64> {
    // Most queries end at the whole step; the stack is set up only when they do not.
    match look(p, kappa, 0.0, 1.0, 0) {
        Look::Drop => return None,
        Look::Answer(t) => return Some(t),
        Look::Split => {}
    }
    // Depth-first, left half first: the current interval carries its forms, the stack holds
    // the right siblings still to look at (at most one per level), whose forms are rebuilt
    // from the whole-step ones when popped.
    let mut pending = [(0.0f64, 0.0f64, 0u32); MAX_DEPTH as usize + 1];
    let mut top = 0usize;
    let (mut lo, mut hi, mut depth, mut cur) = (0.0, 1.0, 0u32, *p);
    loop {
        // `cur` on [lo, hi] needs splitting.
        let mid = lo + 0.5 * (hi - lo);
        let mut left = cur;
        for (l, c) in left.iter_mut().zip(&cur) {
            *l = c.halves().0;
        }
        pending[top] = (mid, hi, depth + 1);
        top += 1;
        (hi, depth, cur) = (mid, depth + 1, left);
        loop {
            match look(&cur, kappa, lo, hi, depth) {
                Look::Drop => {}
                Look::Answer(t) => return Some(t),
                Look::Split => break,
            }
            if top == 0 {
                return None;
            }
            top -= 1;
            (lo, hi, depth) = pending[top];
            for (c, q) in cur.iter_mut().zip(p) {
                *c = q.restricted(lo, hi);
            }
        }
    }
}

/// The root of `p` in [0, 1] given b₀ > 0 ≥ bₙ and one sign change: safeguarded Newton
/// aimed at the middle of the band, −κ/16, until p(t) ∈ [−κ/8, 0] or the bracket is a few ulp
/// wide; the bracket end with p ≤ 0 is returned then. The slope comes with the value from the
/// same de Casteljau triangle ([`Bernstein::eval_with_slope`]). The next point is the bracket's
/// midpoint whenever the Newton point falls outside the bracket or the last evaluation did not
/// halve |p − target|: every evaluation halves the residual or the bracket, and near the root
/// convergence is quadratic. Source: Press et al., *Numerical Recipes*,
/// §9.4 (`rtsafe`).
fn polish(p: &Bernstein, kappa: f64) -> f64 {
    let eps = 0.125 * kappa;
    let target = -0.5 * eps;
    let (mut a, fa) = (0.0f64, p.b[0]);
    let (mut c, fc) = (1.0f64, p.b[p.n]);
    // First point: the secant of the bracket.
    let mut t = (a * fc - c * fa) / (fc - fa);
    let mut last = f64::INFINITY;
    for _ in 0..POLISH_ITERATIONS {
        if c - a <= 4.0 * f64::EPSILON {
            break;
        }
        if !(t > a && t < c) {
            t = 0.5 * (a + c);
        }
        let (f, slope) = p.eval_with_slope(t);
        if f <= 0.0 && f >= -eps {
            return t;
        }
        if f > 0.0 {
            a = t;
        } else if f < 0.0 {
            c = t;
        } else {
            break;
        }
        let miss = (f - target).abs();
        t = if miss <= 0.5 * last {
            t - (f - target) / slope
        } else {
            0.5 * (a + c)
        };
        last = miss;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Power coefficients of Π (θ − rᵢ) times `scale`.
    fn from_roots(roots: &[f64], scale: f64) -> Vec<f64> {
        let mut a = vec![scale];
        for &r in roots {
            let mut b = vec![0.0; a.len() + 1];
            for (i, &ai) in a.iter().enumerate() {
                b[i + 1] += ai;
                b[i] -= r * ai;
            }
            a = b;
        }
        a
    }

    fn horner(a: &[f64], t: f64) -> f64 {
        a.iter().rev().fold(0.0, |s, &c| s * t + c)
    }

    #[test]
    fn bernstein_form_evaluates_as_the_power_form_and_halves_agree() {
        let a = [0.3, -1.2, 2.5, 0.7, -3.1, 0.4, 1.1, -0.2, 0.05];
        let b = Bernstein::from_power(&a);
        let (l, r) = b.halves();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let want = horner(&a, t);
            assert!((b.eval(t) - want).abs() < 1e-14, "t = {t}");
            assert!((l.eval(t) - horner(&a, 0.5 * t)).abs() < 1e-14);
            assert!((r.eval(t) - horner(&a, 0.5 + 0.5 * t)).abs() < 1e-14);
        }
        // Hull property on a fine grid.
        let (lo, hi) = b.range();
        for k in 0..=1000 {
            let v = horner(&a, k as f64 / 1000.0);
            assert!(v >= lo - 1e-15 && v <= hi + 1e-15);
        }
    }

    #[test]
    fn restricted_form_evaluates_as_the_polynomial_on_the_sub_interval() {
        let a = [0.3, -1.2, 2.5, 0.7, -3.1];
        let b = Bernstein::from_power(&a);
        for (lo, hi) in [(0.0, 0.3), (0.25, 0.5), (0.7, 1.0), (0.123, 0.124)] {
            let r = b.restricted(lo, hi);
            for k in 0..=10 {
                let t = k as f64 / 10.0;
                let want = horner(&a, lo + t * (hi - lo));
                assert!((r.eval(t) - want).abs() < 1e-13, "[{lo}, {hi}] at {t}");
            }
        }
    }

    #[test]
    fn first_root_of_a_quartic_with_known_roots() {
        // (θ − 0.3)(θ − 0.55)(θ − 0.8)(θ + 0.4), negated so it is positive at θ = 0:
        // p > 0 on [0, 0.3), first ≤ 0 at θ = 0.3.
        let a = from_roots(&[0.3, 0.55, 0.8, -0.4], -1.0);
        assert!(horner(&a, 0.0) > 0.0);
        let t = first_inside(&[Bernstein::from_power(&a)], &[1e-12]).unwrap();
        assert!((t - 0.3).abs() < 1e-11, "{t}");
        assert!(horner(&a, t) <= 0.0);
    }

    #[test]
    fn a_positive_polynomial_has_no_point_inside() {
        // (θ − 0.5)² + 1e-6: never ≤ 0; a degree-8 one too.
        let a = [0.25 + 1e-6, -1.0, 1.0];
        assert_eq!(first_inside(&[Bernstein::from_power(&a)], &[1e-9]), None);
        let mut sq = from_roots(&[0.2, 0.2, 0.7, 0.7, 1.3, 1.3, -0.5, -0.5], 1.0);
        sq[0] += 1e-9;
        assert_eq!(first_inside(&[Bernstein::from_power(&sq)], &[1e-12]), None);
    }

    #[test]
    fn tangential_double_root_is_a_graze_within_kappa_and_a_contact_beyond() {
        // (θ − 0.5)² − d: dips to −d at θ = 0.5, roots 0.5 ± √d.
        for (d, kappa, hit) in [
            (0.0, 1e-12, false),
            (1e-14, 1e-12, false),
            (1e-8, 1e-12, true),
        ] {
            let a = [0.25 - d, -1.0, 1.0];
            let got = first_inside(&[Bernstein::from_power(&a)], &[kappa]);
            if hit {
                let t = got.expect("a dip deeper than κ is a contact");
                assert!((t - (0.5 - d.sqrt())).abs() < 1e-9, "{t}");
            } else {
                // A graze: either no answer or an answer at the touching point.
                if let Some(t) = got {
                    assert!((t - 0.5).abs() < 1e-6, "d = {d}: {t}");
                }
            }
        }
    }

    #[test]
    fn a_root_at_the_start_moving_away_is_not_inside_but_moving_in_is() {
        // p = θ(θ − 0.6) · (−1): zero at 0, positive on (0, 0.6), ≤ 0 after: p(0) = 0 ≤ 0
        // counts as inside at θ = 0 (the caller decides what a start on the boundary means).
        let a = from_roots(&[0.0, 0.6], -1.0);
        assert_eq!(
            first_inside(&[Bernstein::from_power(&a)], &[1e-12]),
            Some(0.0)
        );
        // Starting just outside and moving away, coming back at 0.6: the answer is 0.6.
        let mut b = a.clone();
        b[0] += 1e-9;
        let t = first_inside(&[Bernstein::from_power(&b)], &[1e-15]).unwrap();
        assert!((t - 0.6).abs() < 1e-8, "{t}");
    }

    #[test]
    fn roots_closer_than_the_tolerance_are_separated_or_grazed() {
        // Two roots 1e-6 apart at 0.4: p = (θ − 0.4)(θ − 0.4 − 1e-6)(2 − θ) dips by
        // ≈ 1.6 · (5e-7)² = 4e-13 between them. With κ = 1e-12 that is a graze (no answer, or
        // one at the dip); with κ = 0 the first root must be found.
        let a = from_roots(&[0.4, 0.4 + 1e-6, 2.0], -1.0);
        assert!(horner(&a, 0.0) > 0.0);
        let got = first_inside(&[Bernstein::from_power(&a)], &[1e-12]);
        if let Some(t) = got {
            assert!((t - 0.4).abs() < 2e-6, "{t}");
        }
        let t = first_inside(&[Bernstein::from_power(&a)], &[0.0]).unwrap();
        assert!((t - 0.4).abs() < 1e-9, "{t}");
        // A pair 1e-10 apart dips by 4e-21, below the rounding of coefficients of size 0.1:
        // no answer or one at the pair; never one elsewhere.
        let b = from_roots(&[0.4, 0.4 + 1e-10, 2.0], -1.0);
        if let Some(t) = first_inside(&[Bernstein::from_power(&b)], &[0.0]) {
            assert!((t - 0.4).abs() < 1e-9, "{t}");
        }
    }

    #[test]
    fn intersection_of_several_constraints_is_the_first_common_point() {
        // θ ≥ 0.2 (0.2 − θ ≤ 0), θ ≤ 0.9, and (θ − 0.5)² − 0.01 ≤ 0 (θ ∈ [0.4, 0.6]): 0.4.
        let c1 = Bernstein::from_power(&[0.2, -1.0]);
        let c2 = Bernstein::from_power(&[-0.9, 1.0]);
        let c3 = Bernstein::from_power(&[0.24, -1.0, 1.0]);
        let t = first_inside(&[c1, c2, c3], &[1e-12; 3]).unwrap();
        assert!((t - 0.4).abs() < 1e-11, "{t}");
        // Disjoint: θ ≥ 0.7 and θ ≤ 0.6.
        let d1 = Bernstein::from_power(&[0.7, -1.0]);
        let d2 = Bernstein::from_power(&[-0.6, 1.0]);
        assert_eq!(first_inside(&[d1, d2], &[1e-12; 2]), None);
    }

    #[test]
    fn the_polish_lands_in_the_band_on_either_curvature_and_on_steep_or_flat_roots() {
        // One sign change on [0, 1], root r: convex and concave decreasing, a root at the far
        // end of a steep drop, one right at the start. The answer must have p ∈ [−κ/8, 0]
        // and lie close to r.
        let cases: [(&[f64], f64); 4] = [
            (&from_roots(&[0.37, 1.4, 1.9, -0.6], 1.0), 0.37),
            (&from_roots(&[0.37, 1.4, 1.9, -0.6], -1.0), 0.37),
            (&from_roots(&[0.999, 2.0, -3.0, 5.0], 50.0), 0.999),
            (&from_roots(&[1e-6, 2.0], 1.0), 1e-6),
        ];
        for (a, r) in cases {
            let mut b = Bernstein::from_power(a);
            if b.b[0] < 0.0 {
                b = b.negated();
            }
            assert_eq!(b.sign_changes(), 1, "{a:?}");
            for kappa in [1e-6, 1e-12, 0.0] {
                let t = polish(&b, kappa);
                let f = b.eval(t);
                // κ = 0 leaves no band: the answer is then the inner end of a bracket a few
                // ulp wide, with p ≤ 0 only.
                let deepest = if kappa > 0.0 { -0.125 * kappa } else { -1e-12 };
                assert!(f <= 0.0 && f >= deepest, "{a:?}, κ {kappa}: p({t}) = {f}");
                assert!((t - r).abs() < 1e-4, "{a:?}, κ {kappa}: {t} vs {r}");
            }
        }
    }

    #[test]
    fn sign_changes_skip_zeros() {
        let b = Bernstein::from_power(&[1.0, -2.0]);
        assert_eq!(b.sign_changes(), 1);
        assert_eq!(Bernstein::from_power(&[0.0, 0.0, 1.0]).sign_changes(), 0);
        assert_eq!(
            Bernstein::from_power(&from_roots(&[0.3, 0.6], 1.0)).sign_changes(),
            2
        );
    }
}
