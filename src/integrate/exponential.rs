//! ETD2RK (Cox & Matthews 2002, J. Comput. Phys. 176, eq. 22) for the particle state.
//!
//! The linear part is frozen at the step start: per axis the block
//! `d/dt (x, v) = (v, −λ_v v)` and for the spin `dω/dt = −λ_ω ω`; the rest is
//! `N(y) = f(y) − L y` (`N_x = 0`, `N_v = dv/dt + λ_v v`, `N_ω = dω/dt + λ_ω ω`). With
//! `ΔN = N(a) − N(y0)` and the predictor `a` (ETD1 over the whole step), the solution at
//! `s ∈ [0, h]` is the exact flow of `dy/dt = L y + N0 + (s/h) ΔN`:
//!
//! ```text
//! y(s) = e^{sL} y0 + s φ1(sL) N0 + (s²/h) φ2(sL) ΔN
//! ```
//!
//! which at s = h is the step and for s < h is the dense output. For the (x, v) block, with
//! `ζ = λ_v s`, the matrix functions are `φ_k(sL)(x, v) = (x/k! + s φ_{k+1}(−ζ) v, φ_k(−ζ) v)`.
//! When N is constant (Stokes drag in uniform flow, no lift) the method is exact in velocity
//! and position; for any `λh` the velocity is a convex combination of its start and the local
//! gas velocity, so it is stable and does not overshoot.

use super::phi::phi0123;
use super::{Rhs, Step};
use crate::state::StateVec;

/// `N(y) = f(y) − L y` for the frozen rates.
#[inline]
fn nonlinear(f: &StateVec, y: &StateVec, lam_v: f64, lam_w: f64) -> StateVec {
    StateVec::new(
        f[0] - y[2],
        f[1] - y[3],
        f[2] + lam_v * y[2],
        f[3] + lam_v * y[3],
        f[4] + lam_w * y[4],
    )
}

/// `y(s) = e^{sL} y0 + s φ1(sL) n0 + (s²/h) φ2(sL) dn`.
#[inline]
pub(super) fn flow(
    y0: &StateVec,
    n0: &StateVec,
    dn: &StateVec,
    lam_v: f64,
    lam_w: f64,
    h: f64,
    s: f64,
) -> StateVec {
    let (ev, p1v, p2v, p3v) = phi0123(-lam_v * s);
    let (ew, p1w, p2w, _) = phi0123(-lam_w * s);
    let g = if h > 0.0 { s * s / h } else { 0.0 };
    let mut out = StateVec::zeros();
    for i in 0..2 {
        let (x, v) = (y0[i], y0[i + 2]);
        let (nx, nv) = (n0[i], n0[i + 2]);
        let (dx, dv) = (dn[i], dn[i + 2]);
        out[i] = x + s * p1v * v + s * (nx + s * p2v * nv) + g * (0.5 * dx + s * p3v * dv);
        out[i + 2] = ev * v + s * p1v * nv + g * p2v * dv;
    }
    out[4] = ew * y0[4] + s * p1w * n0[4] + g * p2w * dn[4];
    out
}

/// One ETD2RK step of size h ending at t1; returns the step and the rhs evaluations (1; the
/// derivative at y1 is left for the next step to evaluate).
pub(super) fn etd2_step<R: Rhs>(
    rhs: &R,
    t: f64,
    y0: &StateVec,
    f0: &StateVec,
    rates: (f64, f64),
    h: f64,
    t1: f64,
) -> (Step, u64) {
    let (lam_v, lam_w) = rates;
    let n0 = nonlinear(f0, y0, lam_v, lam_w);
    let zero = StateVec::zeros();
    let a = flow(y0, &n0, &zero, lam_v, lam_w, h, h);
    let fa = rhs.eval(t1, &a);
    let dn = nonlinear(&fa, &a, lam_v, lam_w) - n0;
    let y1 = flow(y0, &n0, &dn, lam_v, lam_w, h, h);
    (Step::exponential(t, t1, *y0, y1, n0, dn, lam_v, lam_w), 1)
}
