//! Dormand & Prince (1980) 5(4) with FSAL, PI step-size control and the continuous extension of
//! Hairer, Nørsett & Wanner (*Solving ODEs I*, 2nd ed., §II.6; the `DOPRI5` code), with the
//! Lawson treatment of the spin described in [`super::explicit`].

use super::explicit::decay;
use super::{Rhs, Step, all_finite};
use crate::fastmath;
use crate::state::StateVec;

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// y5 − y4 weights (Hairer's e1..e7).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense-output weights (Hairer's d1..d7).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;

pub(super) struct Trial {
    pub err: f64,
    pub f1: StateVec,
    pub rates1: (f64, f64),
    pub evals: u64,
}

/// Max-norm of `v_i / (atol_i + rtol·max(|a_i|, |b_i|))`.
fn scaled_max(v: &StateVec, a: &StateVec, b: &StateVec, rtol: f64, atol: &StateVec) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..5 {
        let sc = (atol[i] + rtol * a[i].abs().max(b[i].abs())).max(f64::MIN_POSITIVE);
        let r = (v[i] / sc).abs();
        if r.is_nan() {
            return f64::INFINITY;
        }
        m = m.max(r);
    }
    m
}

/// Hairer's automatic initial step (`hinit` of DOPRI5), with the max-norm; one rhs evaluation.
#[allow(clippy::too_many_arguments)]
pub(super) fn initial_step<R: Rhs>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    remaining: f64,
    rtol: f64,
    atol: &StateVec,
    max_step: f64,
) -> (f64, u64) {
    let dnf = scaled_max(f0, y0, y0, rtol, atol);
    let dny = scaled_max(y0, y0, y0, rtol, atol);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(max_step).min(remaining);
    let y1 = y0 + h * f0;
    let f1 = rhs.eval(t + h, &y1);
    let der2 = scaled_max(&(f1 - f0), y0, y0, rtol, atol) / h;
    let der12 = der2.max(dnf);
    let h1 = if !der12.is_finite() {
        h * 1e-3
    } else if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(0.2)
    };
    ((100.0 * h).min(h1).min(max_step), 1)
}

/// Step factor after an accepted step (PI control, Hairer's constants):
/// `h / clamp(err^{α} err_old^{−β} / SAFE)`, α = 0.2 − 0.75 β, given `ln_err` = ln err and
/// `ln_err_old` = ln err_old (the caller keeps the logarithm of the error from one step to the
/// next, so each step takes one ln). The power quotient is taken as one
/// `exp(α ln err − β ln err_old)` with [`fastmath`]'s exp and ln (≤ 1 ulp each) instead of two
/// `pow`; it differs from the quotient of the two powers by a few ulp (test below), which moves
/// the next step size by as much — far inside the controller's own safety factor.
pub(super) fn next_step_accepted(h: f64, ln_err: f64, ln_err_old: f64) -> f64 {
    let quotient = fastmath::exp(EXPO1 * ln_err - BETA * ln_err_old);
    let fac = (quotient / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
    h / fac
}

/// Reduced step after a rejection.
pub(super) fn next_step_rejected(h: f64, err: f64) -> f64 {
    if !err.is_finite() {
        return h * FAC_MIN;
    }
    let fac11 = err.powf(EXPO1);
    h / (fac11 / SAFE).min(1.0 / FAC_MIN)
}

/// Largest λ_ω h for the factored Lawson weights ([`lawson_factors`]): e^{z} stays far from
/// overflow (e^{500} ≈ 1.4e217) times any κ. Above it the unfactored form is used.
const FACTORED_Z_MAX: f64 = 500.0;

/// `(e^{−z c_i}, e^{z c_i})` for the seven nodes (e^{∓z·0} = 1 exactly; c_6 = c_7 = 1 share one
/// exp): five exp calls ([`fastmath`]'s, ≤ 1 ulp, inlined) and five divisions instead of one exp
/// per nonzero tableau entry.
#[inline]
fn lawson_factors(z: f64) -> ([f64; 7], [f64; 7]) {
    let mut dn = [1.0; 7];
    let mut up = [1.0; 7];
    if z != 0.0 {
        for i in 1..6 {
            up[i] = fastmath::exp(z * C[i]);
            dn[i] = 1.0 / up[i];
        }
        up[6] = up[5];
        dn[6] = dn[5];
    }
    (dn, up)
}

/// The Lawson weights of one trial step, z = λ_ω h. `FACTORED` (z ≤ [`FACTORED_Z_MAX`]):
/// `ω_i = e^{−z c_i} (ω0 + h Σ_j a_ij e^{z c_j} κ_j)` with the factors `dn = e^{−z c}`,
/// `up = e^{z c}`; otherwise term by term, `ω_i = e^{−z c_i} ω0 + h Σ_j a_ij e^{−z (c_i − c_j)} κ_j`.
/// A constant parameter, so the common factored step carries no trace of the other form.
///
/// The factors are worked out when first needed: while ω0 and every κ_j so far are zero (a
/// particle without spin in a flow without vorticity, such as S2's before its impact), every
/// spin stage is exactly zero whatever the factors, and the five `exp` calls are skipped; the
/// results are the same bits either way.
struct Lawson<const FACTORED: bool> {
    z: f64,
    lam_w: f64,
    /// Whether `dn` and `up` hold the factors (else ones, multiplying zeros only).
    ready: bool,
    dn: [f64; 7],
    up: [f64; 7],
}

impl<const FACTORED: bool> Lawson<FACTORED> {
    #[inline(always)]
    fn new(lam_w: f64, h: f64, w0: f64) -> Self {
        let mut l = Self {
            z: lam_w * h,
            lam_w,
            ready: false,
            dn: [1.0; 7],
            up: [1.0; 7],
        };
        if w0 != 0.0 {
            l.prepare();
        }
        l
    }

    /// Fill the factors (factored form only).
    #[inline(always)]
    fn prepare(&mut self) {
        if FACTORED && !self.ready {
            (self.dn, self.up) = lawson_factors(self.z);
            self.ready = true;
        }
    }

    /// κ_j = dω/dt + λ_ω ω at stage j; in the factored form already times e^{z c_j}.
    #[inline(always)]
    fn kappa(&mut self, j: usize, dw: f64, w: f64) -> f64 {
        let kj = dw + self.lam_w * w;
        if FACTORED {
            if kj != 0.0 {
                self.prepare();
            }
            self.up[j] * kj
        } else {
            kj
        }
    }

    /// Weight of κ_j in the spin of stage i (c_i: node i, or 1 for the error estimate): exactly
    /// 1 in the factored form, so multiplying by it changes no bits there.
    #[inline(always)]
    fn weight(&self, ci: f64, j: usize) -> f64 {
        if FACTORED {
            1.0
        } else {
            decay(self.z, ci - C[j])
        }
    }

    /// ω0's part and the closing factor of the spin at node c_i.
    #[inline(always)]
    fn start(&self, ci: f64, w0: f64) -> f64 {
        if FACTORED { w0 } else { decay(self.z, ci) * w0 }
    }
    #[inline(always)]
    fn close(&self, i: usize, w: f64) -> f64 {
        if FACTORED { self.dn[i] * w } else { w }
    }
}

/// Stage `I` of the tableau (1 ≤ I ≤ 6; stage 6 is the 5th-order solution y1): the state
/// `y0 + h Σ_j a_Ij k_j` with the Lawson spin in its place. `I` is a constant, so the sums are
/// unrolled and the zero entries of A vanish at compile time; the terms are added in the order
/// j = 0, 1, … as in the textbook loop (in the factored form the weight is exactly 1).
#[inline(always)]
fn stage<const I: usize, const FACTORED: bool>(
    y0: &StateVec,
    k: &[StateVec; 7],
    q: &[f64; 7],
    h: f64,
    lawson: &Lawson<FACTORED>,
) -> StateVec {
    let mut yi = *y0;
    let mut wi = lawson.start(C[I], y0[4]);
    for j in 0..I {
        if A[I][j] != 0.0 {
            yi += (h * A[I][j]) * k[j];
            wi += h * A[I][j] * lawson.weight(C[I], j) * q[j];
        }
    }
    yi[4] = lawson.close(I, wi);
    yi
}

/// One trial step of size h = t1 − t (not yet accepted), its dense step written to `out` (the
/// caller's buffer: a step is a few hundred bytes, and each move of it is a `memcpy`).
///
/// The Lawson spin stages `ω_i = e^{−z c_i} ω0 + h Σ_j a_ij e^{−z (c_i − c_j)} κ_j` (z = λ_ω h)
/// are evaluated in the factored form `ω_i = e^{−z c_i} (ω0 + h Σ_j a_ij e^{z c_j} κ_j)` — the
/// same sum, every term scaled by one positive factor — for z ≤ [`FACTORED_Z_MAX`], and term by
/// term above it (where `e^{z c_j}` could overflow).
#[allow(clippy::too_many_arguments)]
pub(super) fn step<R: Rhs>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    lam_w: f64,
    h: f64,
    t1: f64,
    rtol: f64,
    atol: &StateVec,
    out: &mut Step,
) -> Trial {
    // The same code compiled for AVX2 where the CPU has it: the stage sums over the state's
    // components then take 4-wide registers. Without FMA (Rust never fuses a multiply and an
    // add by itself) every operation is the same IEEE operation, so the bits are the same on
    // every CPU (test `the_avx2_step_is_the_portable_step_bit_for_bit`).
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { step_avx2(rhs, t, y0, f0, lam_w, h, t1, rtol, atol, out) };
    }
    step_on(rhs, t, y0, f0, lam_w, h, t1, rtol, atol, out)
}

/// [`step_on`] compiled with AVX2 enabled (no FMA). Safety: the CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
#[target_feature(enable = "avx,avx2")]
unsafe fn step_avx2<R: Rhs>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    lam_w: f64,
    h: f64,
    t1: f64,
    rtol: f64,
    atol: &StateVec,
    out: &mut Step,
) -> Trial {
    step_on(rhs, t, y0, f0, lam_w, h, t1, rtol, atol, out)
}

/// [`step`] on the instruction set of its caller: the factored or the termwise Lawson trial.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn step_on<R: Rhs>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    lam_w: f64,
    h: f64,
    t1: f64,
    rtol: f64,
    atol: &StateVec,
    out: &mut Step,
) -> Trial {
    if lam_w * h <= FACTORED_Z_MAX {
        trial::<R, true>(rhs, t, y0, f0, lam_w, h, t1, rtol, atol, out)
    } else {
        trial::<R, false>(rhs, t, y0, f0, lam_w, h, t1, rtol, atol, out)
    }
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn trial<R: Rhs, const FACTORED: bool>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    lam_w: f64,
    h: f64,
    t1: f64,
    rtol: f64,
    atol: &StateVec,
    out: &mut Step,
) -> Trial {
    let lawson = &mut Lawson::<FACTORED>::new(lam_w, h, y0[4]);
    let mut k = [StateVec::zeros(); 7];
    let mut q = [0.0; 7];
    k[0] = *f0;
    q[0] = lawson.kappa(0, f0[4], y0[4]);
    macro_rules! rhs_stage {
        ($i:literal) => {
            let yi = stage::<$i, FACTORED>(y0, &k, &q, h, lawson);
            k[$i] = rhs.eval(t + C[$i] * h, &yi);
            q[$i] = lawson.kappa($i, k[$i][4], yi[4]);
        };
    }
    rhs_stage!(1);
    rhs_stage!(2);
    rhs_stage!(3);
    rhs_stage!(4);
    rhs_stage!(5);
    let y1 = stage::<6, FACTORED>(y0, &k, &q, h, lawson);
    // FSAL stage at y1 (with the rates, for the next step)
    let (f1, rates1) = rhs.eval_with_rates(t1, &y1);
    k[6] = f1;
    q[6] = lawson.kappa(6, f1[4], y1[4]);

    let mut e = StateVec::zeros();
    let mut ew = 0.0;
    let mut r5 = StateVec::zeros();
    for j in 0..7 {
        if E[j] != 0.0 {
            e += (h * E[j]) * k[j];
            ew += h * E[j] * lawson.weight(1.0, j) * q[j];
        }
        if D[j] != 0.0 {
            r5 += (h * D[j]) * k[j];
        }
    }
    e[4] = lawson.close(6, ew);
    let err = if all_finite(&y1) && all_finite(&f1) {
        scaled_max(&e, y0, &y1, rtol, atol)
    } else {
        f64::INFINITY
    };

    let r2 = y1 - y0;
    let r3 = h * f0 - r2;
    let r4 = r2 - h * f1 - r3;
    *out = Step::dopri(t, t1, *y0, y1, r3, r4, r5, f0[4], f1[4], lam_w, err);
    Trial {
        err,
        f1,
        rates1,
        evals: 6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook controller: two powers (Hairer's DOPRI5, `fac11 / facold^β`).
    fn with_powers(h: f64, err: f64, err_old: f64) -> f64 {
        let fac = (err.powf(EXPO1) / err_old.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        h / fac
    }

    #[test]
    fn the_step_factor_is_the_quotient_of_the_two_powers_to_a_few_ulp() {
        // err over the accepted range (0, 1], err_old over its range [1e-4, 1] (it is floored
        // at 1e-4 after each accepted step), log-spaced.
        let mut worst: f64 = 0.0;
        for i in 0..=400 {
            let err = 10f64.powf(-12.0 + 12.0 * f64::from(i) / 400.0);
            for k in 0..=40 {
                let err_old = 10f64.powf(-4.0 + 4.0 * f64::from(k) / 40.0);
                let a = next_step_accepted(1.0, fastmath::ln(err), fastmath::ln(err_old));
                let b = with_powers(1.0, err, err_old);
                worst = worst.max((a - b).abs() / b);
            }
        }
        // exp of α ln err − β ln err_old (|α ln err| ≤ 4.5): the rounding of the sum is
        // magnified by its size; 8 ulp is the bound.
        assert!(
            worst <= 8.0 * f64::EPSILON,
            "worst relative difference {worst:e}"
        );
        // The clamps: no error grows the step by FAC_MAX, a unit error shrinks it.
        let ln_floor = fastmath::ln(1e-4);
        assert_eq!(
            next_step_accepted(1.0, fastmath::ln(0.0), ln_floor),
            FAC_MAX
        );
        assert!(next_step_accepted(1.0, 0.0, ln_floor) < 1.0);
    }

    /// Linear test problem y' = A y with a spin that relaxes at a rate λ_ω and is driven by
    /// the velocity, so that κ ≠ 0 and every Lawson weight matters.
    struct Linear {
        lam_w: f64,
    }
    impl Rhs for Linear {
        fn eval(&self, _t: f64, y: &StateVec) -> StateVec {
            StateVec::new(
                y[2],
                y[3],
                -2.0 * y[2] + y[3],
                -y[2] - 3.0 * y[3],
                -self.lam_w * y[4] + y[2],
            )
        }
        fn relaxation_rates(&self, _t: f64, _y: &StateVec) -> (f64, f64) {
            (2.0, self.lam_w)
        }
    }

    /// A right-hand side with what the physics uses: square roots, divisions and `fastmath`'s
    /// exp and ln (a Schiller–Naumann-like drag and an Oesterlé–Bui Dinh-like lift on the
    /// slip against a rotating gas), so that the comparison below covers their code too.
    struct Laws;
    impl Rhs for Laws {
        fn eval(&self, _t: f64, y: &StateVec) -> StateVec {
            let (ux, uy) = (50.0 - 3.0 * y[1], 2.0 * y[0]);
            let (wx, wy) = (ux - y[2], uy - y[3]);
            let w = (wx * wx + wy * wy).sqrt();
            let re = 40.0 * w;
            let ln_re = fastmath::ln(re);
            let drag = 900.0 * (1.0 + 0.15 * fastmath::exp(0.687 * ln_re));
            let rel = y[4] - 1.5;
            let re_r = 0.3 * rel.abs() + 1e-3;
            let e = fastmath::exp(-0.05684 * fastmath::exp(0.4 * fastmath::ln(re_r) + 0.3 * ln_re));
            let lift = 0.02 * (0.45 * w + (0.01 * rel.abs() - 0.45 * w) * e) * rel.signum()
                / w.max(1e-300);
            StateVec::new(
                y[2],
                y[3],
                drag * wx - lift * wy,
                drag * wy + lift * wx,
                -(6.45 / re_r.sqrt() + 32.1 / re_r) * rel,
            )
        }
        fn relaxation_rates(&self, _t: f64, _y: &StateVec) -> (f64, f64) {
            (900.0, 60.0)
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_step_is_the_portable_step_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: only the portable step exists here");
            return;
        }
        let atol = StateVec::new(1e-9, 1e-9, 1e-4, 1e-4, 1.0);
        let mut compared = 0;
        for (i, lam_w) in [0.0, 60.0, 6e5].into_iter().enumerate() {
            for k in 0..40 {
                let s = f64::from(k);
                let y0 = StateVec::new(
                    1e-3 * s,
                    -2e-3 + 1e-4 * s,
                    49.0 + 0.1 * s,
                    -3.0 + 0.2 * s,
                    if i == 0 { 0.0 } else { 1e3 * (s - 20.0) },
                );
                let f0 = Laws.eval(0.0, &y0);
                // λ_ω h: 0 (no spin), up to 2.4 (factored), 600 and more (term by term).
                let h = 1e-6 * (1.0 + s) * if i == 0 { 1.0 } else { 1e3 };
                let (mut a, mut b) = (Step::default(), Step::default());
                let ta = step_on(&Laws, 0.0, &y0, &f0, lam_w, h, h, 1e-6, &atol, &mut a);
                // SAFETY: AVX2 checked above.
                let tb =
                    unsafe { step_avx2(&Laws, 0.0, &y0, &f0, lam_w, h, h, 1e-6, &atol, &mut b) };
                let bits = |v: &StateVec| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&a.y1), bits(&b.y1), "λ_ω {lam_w}, k {k}: y1");
                assert_eq!(bits(&ta.f1), bits(&tb.f1), "λ_ω {lam_w}, k {k}: f1");
                assert_eq!(
                    ta.err.to_bits(),
                    tb.err.to_bits(),
                    "λ_ω {lam_w}, k {k}: err"
                );
                for th in [0.1, 0.5, 0.93] {
                    assert_eq!(
                        bits(&a.at(th)),
                        bits(&b.at(th)),
                        "λ_ω {lam_w}, k {k}: θ {th}"
                    );
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 120);
    }

    #[test]
    fn the_factored_and_the_termwise_lawson_forms_take_the_same_step() {
        let y0 = StateVec::new(0.1, -0.2, 1.0, 0.5, 3.0);
        let atol = StateVec::repeat(1e-9);
        for (lam_w, h) in [(0.0, 0.1), (1.0, 0.1), (50.0, 0.1), (4000.0, 0.1)] {
            let rhs = Linear { lam_w };
            let f0 = rhs.eval(0.0, &y0);
            let (mut sa, mut sb) = (Step::default(), Step::default());
            let a = trial::<_, true>(&rhs, 0.0, &y0, &f0, lam_w, h, h, 1e-6, &atol, &mut sa);
            let b = trial::<_, false>(&rhs, 0.0, &y0, &f0, lam_w, h, h, 1e-6, &atol, &mut sb);
            for i in 0..5 {
                let scale = sa.y1[i].abs().max(1e-300);
                assert!(
                    (sa.y1[i] - sb.y1[i]).abs() <= 1e-13 * scale,
                    "λ_ω h = {}: component {i}: {} against {}",
                    lam_w * h,
                    sa.y1[i],
                    sb.y1[i]
                );
            }
            assert!((a.err - b.err).abs() <= 1e-9 * b.err.max(1e-12));
        }
    }
}
