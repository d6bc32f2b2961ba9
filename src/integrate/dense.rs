//! One accepted step and its dense output (heap-free, `Copy`).

use super::exponential::flow;
use crate::fastmath;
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

/// The empty step at t = 0 in the zero state (an output buffer for
/// [`super::Integrator::advance_into`], overwritten before it is read).
impl Default for Step {
    fn default() -> Self {
        let zero = StateVec::zeros();
        Self::hermite(0.0, 0.0, zero, zero, zero, zero, 0.0)
    }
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
        let (y0, y1) = (&self.y0, &self.y1);
        if th == 0.0 || th == 1.0 {
            let y = if th == 0.0 { y0 } else { y1 };
            return [y[0], y[1], y[2], y[3]];
        }
        let h = self.h();
        // Component by component, the same operations in the same order as `at` (so the same
        // bits), without the spin.
        match self.dense {
            Dense::Hermite { f0, f1, .. } => {
                let (h00, h10, h01, h11) = hermite_basis(th);
                let (a, b) = (h10 * h, h11 * h);
                std::array::from_fn(|k| h00 * y0[k] + a * f0[k] + h01 * y1[k] + b * f1[k])
            }
            Dense::Dopri { r3, r4, r5, .. } => {
                let s1 = 1.0 - th;
                std::array::from_fn(|k| {
                    let r2 = y1[k] - y0[k];
                    y0[k] + th * (r2 + s1 * (r3[k] + th * (r4[k] + s1 * r5[k])))
                })
            }
            Dense::Exponential { .. } => {
                let y = self.at(th);
                [y[0], y[1], y[2], y[3]]
            }
        }
    }

    /// A bound on how far the position leaves the chord inside the step, per coordinate:
    /// `|x_k(θ) − (y0_k + θ Δ_k)| ≤ d_k` for θ ∈ [0, 1] (m), from the dense output's own
    /// coefficients (no evaluation). Dormand–Prince: the deviation is
    /// `θ(1 − θ)(r3 + θ(r4 + (1 − θ) r5))`, and θ(1−θ) ≤ 1/4, θ²(1−θ) ≤ 4/27, θ²(1−θ)² ≤ 1/16
    /// give `|r3|/4 + 4|r4|/27 + |r5|/16`; cubic Hermite: `θ(1−θ)((1−θ) a − θ b)` with
    /// `a = h f0 − Δ`, `b = h f1 − Δ`, so `4(|a| + |b|)/27`. `None` for the exponential
    /// integrator. Exact arithmetic; the callers leave room for rounding.
    pub fn chord_deviation(&self) -> Option<[f64; 2]> {
        let d = self.y1 - self.y0;
        let h = self.h();
        let mut out = [0.0; 2];
        for (k, o) in out.iter_mut().enumerate() {
            *o = match self.dense {
                Dense::Dopri { r3, r4, r5, .. } => {
                    0.25 * r3[k].abs() + (4.0 / 27.0) * r4[k].abs() + 0.0625 * r5[k].abs()
                }
                Dense::Hermite { f0, f1, .. } => {
                    (4.0 / 27.0) * ((h * f0[k] - d[k]).abs() + (h * f1[k] - d[k]).abs())
                }
                Dense::Exponential { .. } => return None,
            };
        }
        Some(out)
    }
}

impl Step {
    /// The position part of the dense output as power-basis coefficients in θ,
    /// `x(θ) = Σₖ c[k] θᵏ` (`[x, y]` per k, m), for the polynomial dense outputs:
    /// Dormand–Prince (degree 4: `y0 + θ(r2 + r3) + θ²(r4 + r5 − r3) − θ³(r4 + 2 r5) + θ⁴ r5`,
    /// Hairer's form expanded) and cubic Hermite (`c2 = 3Δ − h(2 f0 + f1)`,
    /// `c3 = −2Δ + h(f0 + f1)`, Δ = y1 − y0). `None` for the exponential integrator. Agrees
    /// with [`Step::kinematics_at`] to rounding.
    pub fn position_polynomial(&self) -> Option<[[f64; 2]; 5]> {
        let d = self.y1 - self.y0;
        let h = self.h();
        let mut c = [[0.0; 2]; 5];
        for (i, k) in [0usize, 1].into_iter().enumerate() {
            let col: [f64; 5] = match self.dense {
                Dense::Dopri { r3, r4, r5, .. } => [
                    self.y0[k],
                    d[k] + r3[k],
                    r4[k] + r5[k] - r3[k],
                    -(r4[k] + 2.0 * r5[k]),
                    r5[k],
                ],
                Dense::Hermite { f0, f1, .. } => hermite_power(self.y0[k], d[k], h, f0[k], f1[k]),
                Dense::Exponential { .. } => return None,
            };
            for (ck, v) in c.iter_mut().zip(col) {
                ck[i] = v;
            }
        }
        Some(c)
    }

    /// The position as power-basis coefficients in θ for every integrator:
    /// [`Step::position_polynomial`] where the dense output is a polynomial, and for the
    /// exponential integrator the cubic Hermite of its end positions and velocities (the same
    /// order as its own dense output, which is not a polynomial). What the concentration walk
    /// follows.
    pub fn path_polynomial(&self) -> [[f64; 2]; 5] {
        self.position_polynomial().unwrap_or_else(|| {
            let (y0, y1, h) = (&self.y0, &self.y1, self.h());
            let col = |i: usize| hermite_power(y0[i], y1[i] - y0[i], h, y0[2 + i], y1[2 + i]);
            let (x, y) = (col(0), col(1));
            std::array::from_fn(|k| [x[k], y[k]])
        })
    }
}

/// The cubic Hermite from `y0` with slope `f0` to `y0 + d` with slope `f1` over a step `h`, as
/// power-basis coefficients in θ: `[y0, h f0, 3d − h(2 f0 + f1), −2d + h(f0 + f1), 0]`.
#[inline]
fn hermite_power(y0: f64, d: f64, h: f64, f0: f64, f1: f64) -> [f64; 5] {
    [
        y0,
        h * f0,
        3.0 * d - h * (2.0 * f0 + f1),
        -2.0 * d + h * (f0 + f1),
        0.0,
    ]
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
/// `ω̃ = e^{λs} ω` for z = λh ≤ 1 ([`fastmath`]'s exp, ≤ 1 ulp), the exponential blend for
/// stiffer steps.
#[inline]
fn spin(w0: f64, w1: f64, g0: f64, g1: f64, lam: f64, h: f64, th: f64) -> f64 {
    let z = lam * h;
    let (h00, h10, h01, h11) = hermite_basis(th);
    if z <= 1.0 {
        let a = fastmath::exp(-z * th);
        let b = fastmath::exp(z * (1.0 - th));
        a * (h00 * w0 + h10 * (h * g0 + z * w0)) + b * (h01 * w1 + h11 * (h * g1 + z * w1))
    } else {
        let e1 = (-z).exp();
        let frac = (-z * th).exp_m1() / (-z).exp_m1();
        (-z * th).exp() * w0 + (w1 - e1 * w0) * frac
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn horner(c: &[[f64; 2]; 5], k: usize, t: f64) -> f64 {
        c.iter().rev().fold(0.0, |s, ck| s * t + ck[k])
    }

    /// The power-basis coefficients reproduce the dense output's positions (Hairer's nested
    /// form for Dormand–Prince, the Hermite basis for RK4/Euler) at every θ, to rounding.
    #[test]
    fn position_polynomial_matches_the_dense_output() {
        let v = |a: f64| StateVec::new(0.3 + a, -0.2 * a, 4.0 - a, 2.0 * a, 10.0);
        let (y0, y1) = (v(0.0), StateVec::new(0.31, -0.19, 3.5, 1.0, 9.0));
        let steps = [
            Step::dopri(
                0.0,
                2e-3,
                y0,
                y1,
                v(0.7),
                v(-0.4),
                v(0.25),
                1.0,
                2.0,
                3.0,
                0.5,
            ),
            Step::hermite(0.0, 2e-3, y0, y1, v(1.5), v(-2.0), 3.0),
        ];
        for s in &steps {
            let c = s.position_polynomial().expect("polynomial dense output");
            for i in 0..=16 {
                let t = i as f64 / 16.0;
                let y = s.kinematics_at(t);
                for (k, yk) in y.iter().take(2).enumerate() {
                    assert!((horner(&c, k, t) - yk).abs() < 1e-15, "θ = {t}, k = {k}");
                }
            }
        }
        let e = Step::exponential(0.0, 1e-3, y0, y1, v(0.1), v(0.2), 5.0, 3.0);
        assert_eq!(e.position_polynomial(), None);
        // Its path polynomial is the cubic Hermite of the ends: the end positions, and the end
        // velocities as slopes (dx/dθ = h v).
        let c = e.path_polynomial();
        for k in 0..2 {
            let slope = |t: f64| {
                c.iter()
                    .enumerate()
                    .skip(1)
                    .map(|(j, cj)| j as f64 * cj[k] * t.powi(j as i32 - 1))
                    .sum::<f64>()
            };
            assert!((horner(&c, k, 0.0) - y0[k]).abs() < 1e-15);
            assert!((horner(&c, k, 1.0) - y1[k]).abs() < 1e-15);
            assert!((slope(0.0) - 1e-3 * y0[2 + k]).abs() < 1e-15);
            assert!((slope(1.0) - 1e-3 * y1[2 + k]).abs() < 1e-15);
        }
        assert_eq!(
            steps[0].path_polynomial(),
            steps[0].position_polynomial().unwrap()
        );
    }

    /// The chord-deviation bound holds at every θ (dense sampling), and with a single
    /// coefficient it is the attained maximum (each factor's bound is its maximum).
    #[test]
    fn the_chord_deviation_bound_holds_and_is_attained_by_each_term() {
        let v = |a: f64, b: f64| StateVec::new(a, b, 1.0, -2.0, 0.0);
        let (y0, y1) = (v(0.3, -0.2), v(0.5, 0.1));
        let z = v(0.0, 0.0);
        // (step, whether one term alone makes each coordinate's deviation)
        let mut steps = vec![
            (
                Step::dopri(
                    0.0,
                    1e-3,
                    y0,
                    y1,
                    v(0.7, -0.25),
                    v(-0.4, 0.7),
                    v(0.25, -0.4),
                    0.0,
                    0.0,
                    0.0,
                    0.1,
                ),
                false,
            ),
            (
                Step::dopri(0.0, 1e-3, y0, y1, v(1.0, -2.0), z, z, 0.0, 0.0, 0.0, 0.1),
                true,
            ),
            (
                Step::dopri(0.0, 1e-3, y0, y1, z, v(1.0, -2.0), z, 0.0, 0.0, 0.0, 0.1),
                true,
            ),
            (
                Step::dopri(0.0, 1e-3, y0, y1, z, z, v(1.0, -2.0), 0.0, 0.0, 0.0, 0.1),
                true,
            ),
            (
                Step::hermite(0.0, 1e-3, y0, y1, v(700.0, -400.0), v(250.0, 900.0), 0.0),
                false,
            ),
        ];
        // Hermite with h f1 = Δ: only a = h f0 − Δ is left.
        let d = y1 - y0;
        steps.push((
            Step::hermite(0.0, 1e-3, y0, y1, v(900.0, -300.0), d / 1e-3, 0.0),
            true,
        ));
        for (s, single) in steps {
            let dev = s.chord_deviation().expect("polynomial dense output");
            let mut seen = [0.0f64; 2];
            for i in 0..=6000 {
                let t = i as f64 / 6000.0;
                let y = s.kinematics_at(t);
                for k in 0..2 {
                    let chord = s.y0[k] + t * (s.y1[k] - s.y0[k]);
                    let e = (y[k] - chord).abs();
                    assert!(e <= dev[k] * (1.0 + 1e-12) + 1e-15, "θ = {t}, k = {k}");
                    seen[k] = seen[k].max(e);
                }
            }
            if single {
                for k in 0..2 {
                    assert!(
                        seen[k] >= 0.999 * dev[k],
                        "k = {k}: {} of {}",
                        seen[k],
                        dev[k]
                    );
                }
            }
        }
        let e = Step::exponential(0.0, 1e-3, y0, y1, v(0.1, 0.0), v(0.2, 0.0), 5.0, 3.0);
        assert_eq!(e.chord_deviation(), None);
    }
}
