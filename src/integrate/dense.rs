//! One accepted step and its dense output (heap-free, `Copy`).

use super::exponential::flow;
use crate::state::StateVec;

#[derive(Clone, Copy, Debug)]
enum Dense {
    /// Cubic Hermite from (y0, f0, y1, f1); Lawson-consistent spin with rate `lam_w`.
    Hermite {
        f0: StateVec,
        f1: StateVec,
        lam_w: f64,
    },
    /// Dormand–Prince continuous extension (Hairer's rcont3..5); spin as for Hermite from the
    /// end derivatives g0, g1.
    Dopri {
        r3: StateVec,
        r4: StateVec,
        r5: StateVec,
        g0: f64,
        g1: f64,
        lam_w: f64,
        err: f64,
    },
    /// ETD2 continuous form.
    Exponential {
        n0: StateVec,
        dn: StateVec,
        lam_v: f64,
        lam_w: f64,
    },
}

/// One accepted step from `(t0, y0)` to `(t1, y1)` with its dense output.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    /// Start time (s).
    pub t0: f64,
    /// End time (s).
    pub t1: f64,
    /// State at t0.
    pub y0: StateVec,
    /// State at t1.
    pub y1: StateVec,
    dense: Dense,
}

impl Step {
    pub(super) fn hermite(
        t0: f64,
        t1: f64,
        y0: StateVec,
        y1: StateVec,
        f0: StateVec,
        f1: StateVec,
        lam_w: f64,
    ) -> Self {
        Self {
            t0,
            t1,
            y0,
            y1,
            dense: Dense::Hermite { f0, f1, lam_w },
        }
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn dopri(
        t0: f64,
        t1: f64,
        y0: StateVec,
        y1: StateVec,
        r3: StateVec,
        r4: StateVec,
        r5: StateVec,
        g0: f64,
        g1: f64,
        lam_w: f64,
        err: f64,
    ) -> Self {
        Self {
            t0,
            t1,
            y0,
            y1,
            dense: Dense::Dopri {
                r3,
                r4,
                r5,
                g0,
                g1,
                lam_w,
                err,
            },
        }
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn exponential(
        t0: f64,
        t1: f64,
        y0: StateVec,
        y1: StateVec,
        n0: StateVec,
        dn: StateVec,
        lam_v: f64,
        lam_w: f64,
    ) -> Self {
        Self {
            t0,
            t1,
            y0,
            y1,
            dense: Dense::Exponential {
                n0,
                dn,
                lam_v,
                lam_w,
            },
        }
    }

    /// Step size t1 − t0 (s).
    #[inline]
    pub fn h(&self) -> f64 {
        self.t1 - self.t0
    }

    /// The error estimate of an adaptive step, scaled so that 1 is the tolerance (`None` for
    /// fixed-step methods).
    pub fn error_norm(&self) -> Option<f64> {
        match self.dense {
            Dense::Dopri { err, .. } => Some(err),
            _ => None,
        }
    }

    /// The time at fraction θ of the step (s).
    #[inline]
    pub fn time_at(&self, theta: f64) -> f64 {
        self.t0 + theta * self.h()
    }

    /// State at t0 + θ h, θ ∈ [0, 1] (θ is clamped to that range; θ = 0 and 1 give y0 and y1
    /// exactly).
    pub fn at(&self, theta: f64) -> StateVec {
        let th = if theta.is_nan() {
            0.0
        } else {
            theta.clamp(0.0, 1.0)
        };
        if th == 0.0 {
            return self.y0;
        }
        if th == 1.0 {
            return self.y1;
        }
        let h = self.h();
        match self.dense {
            Dense::Hermite { f0, f1, lam_w } => {
                let (h00, h10, h01, h11) = hermite_basis(th);
                let mut y = h00 * self.y0 + (h10 * h) * f0 + h01 * self.y1 + (h11 * h) * f1;
                y[4] = spin(self.y0[4], self.y1[4], f0[4], f1[4], lam_w, h, th);
                y
            }
            Dense::Dopri {
                r3,
                r4,
                r5,
                g0,
                g1,
                lam_w,
                ..
            } => {
                let s1 = 1.0 - th;
                let r2 = self.y1 - self.y0;
                let mut y = self.y0 + th * (r2 + s1 * (r3 + th * (r4 + s1 * r5)));
                y[4] = spin(self.y0[4], self.y1[4], g0, g1, lam_w, h, th);
                y
            }
            Dense::Exponential {
                n0,
                dn,
                lam_v,
                lam_w,
            } => flow(&self.y0, &n0, &dn, lam_v, lam_w, h, th * h),
        }
    }
}

impl Step {
    /// Position and velocity `(x, y, v_x, v_y)` at t0 + θ h: [`Step::at`] without the spin,
    /// which costs exponentials in the Lawson schemes. This is what contact search calls, many
    /// times per step.
    #[inline]
    pub fn kinematics_at(&self, theta: f64) -> [f64; 4] {
        let th = if theta.is_nan() {
            0.0
        } else {
            theta.clamp(0.0, 1.0)
        };
        let y = if th == 0.0 || th == 1.0 {
            if th == 0.0 { self.y0 } else { self.y1 }
        } else {
            let h = self.h();
            match self.dense {
                Dense::Hermite { f0, f1, .. } => {
                    let (h00, h10, h01, h11) = hermite_basis(th);
                    h00 * self.y0 + (h10 * h) * f0 + h01 * self.y1 + (h11 * h) * f1
                }
                Dense::Dopri { r3, r4, r5, .. } => {
                    let s1 = 1.0 - th;
                    let r2 = self.y1 - self.y0;
                    self.y0 + th * (r2 + s1 * (r3 + th * (r4 + s1 * r5)))
                }
                Dense::Exponential { .. } => self.at(th),
            }
        };
        [y[0], y[1], y[2], y[3]]
    }
}

/// Cubic Hermite basis (h00, h10, h01, h11) at θ.
#[inline]
fn hermite_basis(th: f64) -> (f64, f64, f64, f64) {
    let s1 = 1.0 - th;
    (
        (1.0 + 2.0 * th) * s1 * s1,
        th * s1 * s1,
        th * th * (3.0 - 2.0 * th),
        th * th * (th - 1.0),
    )
}

/// Spin inside a Lawson step (see the module docs of `integrate`): Hermite on
/// `ω̃ = e^{λs} ω` for z = λh ≤ 1, the exponential blend for stiffer steps.
#[inline]
fn spin(w0: f64, w1: f64, g0: f64, g1: f64, lam: f64, h: f64, th: f64) -> f64 {
    let z = lam * h;
    let (h00, h10, h01, h11) = hermite_basis(th);
    if z <= 1.0 {
        let a = (-z * th).exp();
        let b = (z * (1.0 - th)).exp();
        a * (h00 * w0 + h10 * (h * g0 + z * w0)) + b * (h01 * w1 + h11 * (h * g1 + z * w1))
    } else {
        let e1 = (-z).exp();
        let frac = (-z * th).exp_m1() / (-z).exp_m1();
        (-z * th).exp() * w0 + (w1 - e1 * w0) * frac
    }
}
