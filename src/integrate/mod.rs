//! Time integrators: one interface — advance a state by a step, report the error estimate,
//! interpolate inside the step (dense output).
//!
//! All four methods treat the particle state `y = (x, y, v_x, v_y, ω)` and take from the
//! [`Rhs`] the linear relaxation rates `λ_v` (slip) and `λ_ω` (spin), frozen at the start of each
//! step:
//!
//! - **Euler, RK4, Dormand–Prince 5(4)** are explicit in position and velocity. The spin, the
//!   stiffest equation (τ_ω = 0.3 τ_p), is advanced with an integrating factor (Lawson 1967,
//!   "generalized Runge–Kutta"): the method integrates `ω̃(t) = e^{λ_ω (t − t0)} ω(t)`, so a pure
//!   relaxation `dω/dt = −λ_ω ω` is integrated exactly and the spin no longer limits the step.
//!   The slip is explicit: a fixed step with `λ_v h` above the method's stability limit
//!   (2 for Euler, 2.785 for RK4) is refused with [`IntegrationError::TooStiff`] (use
//!   `Exponential`); Dormand–Prince's error control shrinks the step instead.
//! - **Exponential** (ETD2RK, Cox & Matthews 2002) takes the exact flow of the linear part
//!   `dx/dt = v, dv/dt = −λ_v v, dω/dt = −λ_ω ω` and a linear-in-time approximation of the rest:
//!   exact for Stokes drag in uniform flow (velocity and position) and stable for any `λ h`.
//!
//! Dense output: Dormand–Prince's native 4th-order continuous extension (position, velocity);
//! cubic Hermite from `(y0, f0, y1, f1)` for Euler and RK4 (`f1` is kept as the next step's
//! `f0`); the exponential integrator's own continuous form (no overshoot inside stiff steps).
//! For the explicit methods the spin's dense output is the Hermite interpolant of the Lawson
//! variable ω̃ (exact for pure relaxation) when `λ_ω h ≤ 1`, and for stiffer steps the exponential
//! blend `ω(θ) = e^{−zθ} ω0 + (ω1 − e^{−z} ω0)(1 − e^{−zθ})/(1 − e^{−z})`, `z = λ_ω h`
//! (exact for relaxation to a constant value, monotone).

mod dense;
mod dopri5;
mod explicit;
pub use explicit::{DOPRI5_LIMIT, EULER_LIMIT, RK4_LIMIT};
mod exponential;
pub mod phi;

use crate::fastmath;
use crate::state::StateVec;

pub use dense::Step;

/// Which integrator, with its step or tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorKind {
    /// Explicit Euler, fixed step `step` (s). Order 1.
    Euler { step: f64 },
    /// Classical Runge–Kutta, fixed step (s). Order 4.
    Rk4 { step: f64 },
    /// Dormand–Prince 5(4) with error control and 4th-order dense output.
    /// The error of component i is measured against `atol[i] + rtol·|y_i|`.
    Dopri5 {
        rtol: f64,
        atol: StateVec,
        max_step: f64,
    },
    /// Exponential integrator (ETD2): exact for linear drag in uniform flow, stable for any
    /// step/τ ratio. Fixed step (s).
    Exponential { step: f64 },
}

name_table!(kinds IntegratorKind =>
    /// The integration methods, by their scene-file names (`integrator.method`).
    Method {
        Euler { .. } => "euler",
        Rk4 { .. } => "rk4",
        Dopri5 { .. } => "dopri5",
        Exponential { .. } => "exponential",
    }
);

impl Method {
    /// Whether the method takes a fixed step (s) rather than tolerances.
    pub fn fixed_step(self) -> bool {
        self != Method::Dopri5
    }
}

impl IntegratorKind {
    /// Default relative tolerance of `dopri5`.
    pub const DEFAULT_RTOL: f64 = 1e-6;
    /// Default absolute tolerance of `dopri5` on the position (m).
    pub const DEFAULT_ATOL_POSITION: f64 = 1e-9;
    /// Default absolute tolerance of `dopri5` on the velocity (m/s).
    pub const DEFAULT_ATOL_VELOCITY: f64 = 1e-6;
    /// Default absolute tolerance of `dopri5` on the spin (rad/s).
    pub const DEFAULT_ATOL_SPIN: f64 = 1e-3;
    /// Default largest step of `dopri5` (s): unlimited.
    pub const DEFAULT_MAX_STEP: f64 = f64::INFINITY;
}

impl std::fmt::Display for IntegratorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::show::Num;
        match *self {
            Self::Euler { step } | Self::Rk4 { step } => {
                write!(f, "{}, step {} s", self.name(), Num(step))
            }
            Self::Exponential { step } => write!(f, "exponential (ETD2), step {} s", Num(step)),
            Self::Dopri5 {
                rtol,
                atol,
                max_step,
            } => write!(
                f,
                "dopri5, rtol {}, atol position {} m, velocity {} m/s, spin {} rad/s, max step {}",
                Num(rtol),
                Num(atol[0]),
                Num(atol[2]),
                Num(atol[4]),
                if max_step.is_finite() {
                    format!("{} s", Num(max_step))
                } else {
                    "unlimited".to_string()
                }
            ),
        }
    }
}

/// The right-hand side of `dy/dt = f(t, y)`.
pub trait Rhs {
    /// dy/dt at (t, y); y = (x, y, v_x, v_y, ω).
    fn eval(&self, t: f64, y: &StateVec) -> StateVec;
    /// Linear relaxation rates (1/s, ≥ 0) at (t, y): λ_v such that dv/dt ≈ −λ_v (v − u) + …, and
    /// λ_ω for the spin; frozen over a step by stiff-aware schemes.
    fn relaxation_rates(&self, t: f64, y: &StateVec) -> (f64, f64);
    /// Both at once (one field sample where the implementation can share the work).
    fn eval_with_rates(&self, t: f64, y: &StateVec) -> (StateVec, (f64, f64)) {
        (self.eval(t, y), self.relaxation_rates(t, y))
    }
}

/// Work counters of an [`Integrator`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected (retried) steps.
    pub rejected: u64,
}

/// Why a step could not be taken. Times in s.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum IntegrationError {
    /// `t_end` is not after `t` (or either is not finite).
    #[error(
        "cannot integrate from t = {t} s to t_end = {t_end} s: the end must be finite and after the start"
    )]
    EmptyInterval { t: f64, t_end: f64 },
    /// An integrator parameter is out of range.
    #[error("invalid integrator parameter: {what}")]
    InvalidParameter { what: &'static str },
    /// The state or its derivative is not finite.
    #[error(
        "the particle state became non-finite at t = {t} s (step {h} s); the equations blew up"
    )]
    NonFinite { t: f64, h: f64 },
    /// A fixed explicit step is beyond the method's stability limit for the slip relaxation.
    #[error(
        "{method} step {h} s is unstable for this particle: λ_v·h = {lambda_h:.3} exceeds {limit} \
         (τ_p ≈ {tau:.3e} s); use a step below {max_step:.3e} s or the `exponential` integrator"
    )]
    TooStiff {
        method: &'static str,
        h: f64,
        lambda_h: f64,
        limit: f64,
        tau: f64,
        max_step: f64,
    },
    /// The adaptive step fell below what the floating-point time can resolve.
    #[error("step size underflow at t = {t} s (h = {h} s): the tolerances cannot be met")]
    StepSizeUnderflow { t: f64, h: f64 },
    /// Too many consecutive rejected steps.
    #[error("{count} consecutive rejected steps at t = {t} s (last h = {h} s)")]
    TooManyRejections { t: f64, h: f64, count: u32 },
}

/// The derivative and rates at the end of the last step, kept for the next (FSAL).
#[derive(Clone, Copy, Debug)]
struct Cached {
    t: f64,
    y: StateVec,
    f: StateVec,
    rates: (f64, f64),
}

/// One fixed explicit step: (rhs, t, y0, f0, λ_ω, h) → (y1, rhs evaluations).
type ExplicitStep<R> = fn(&R, f64, &StateVec, &StateVec, f64, f64) -> (StateVec, u64);

/// A time integrator with its step-size memory, FSAL cache and counters.
#[derive(Clone, Debug)]
pub struct Integrator {
    kind: IntegratorKind,
    cache: Option<Cached>,
    /// Dopri5: suggested next step (0 = unknown).
    h_next: f64,
    /// Dopri5: ln of the previous accepted error norm, floored at 1e-4 (PI control).
    ln_err_old: f64,
    /// Whether `kind`'s parameters were checked (once: they never change).
    validated: bool,
    stats: Stats,
}

/// The PI controller's floor on the previous error norm (Hairer's DOPRI5).
const ERROR_FLOOR: f64 = 1e-4;

/// ln [`ERROR_FLOOR`], by the same function as the errors' logarithms.
fn ln_error_floor() -> f64 {
    fastmath::ln(ERROR_FLOOR)
}

pub(crate) fn all_finite(y: &StateVec) -> bool {
    y.iter().all(|c| c.is_finite())
}

impl Integrator {
    /// A fresh integrator.
    pub fn new(kind: IntegratorKind) -> Self {
        Self {
            kind,
            cache: None,
            h_next: 0.0,
            ln_err_old: ln_error_floor(),
            validated: false,
            stats: Stats::default(),
        }
    }

    /// The method and its parameters.
    pub fn kind(&self) -> IntegratorKind {
        self.kind
    }

    /// Forget history after the state jumped (an impact): the FSAL derivative. The last step
    /// size is kept as the first guess: the motion after a rebound has the same time scales as
    /// before it, and a guess that is too large costs one rejected trial, while a fresh
    /// automatic start costs two extra right-hand-side evaluations and a deliberately small
    /// first step every time. The PI controller's error memory is kept too: resetting it to
    /// its floor (1e-4) makes the first step after the rebound grow by the full factor
    /// `err_old^−β` on top of the guess, which is then rejected more often than not. Counters
    /// are kept.
    pub fn restart(&mut self) {
        self.cache = None;
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// One accepted step from (t, y), never past t_end; retries rejected steps internally.
    pub fn advance<R: Rhs>(
        &mut self,
        rhs: &R,
        t: f64,
        y: &StateVec,
        t_end: f64,
    ) -> Result<Step, IntegrationError> {
        let mut step = Step::default();
        self.advance_into(rhs, t, y, t_end, &mut step)?;
        Ok(step)
    }

    /// [`Integrator::advance`] into the caller's buffer `out` (the tracker's: it keeps one
    /// step for the whole flight, and the step is never moved). On an error `out` holds
    /// nothing of use.
    pub fn advance_into<R: Rhs>(
        &mut self,
        rhs: &R,
        t: f64,
        y: &StateVec,
        t_end: f64,
        out: &mut Step,
    ) -> Result<(), IntegrationError> {
        if !(t.is_finite() && t_end.is_finite() && t_end > t) {
            return Err(IntegrationError::EmptyInterval { t, t_end });
        }
        if !self.validated {
            self.validate()?;
            self.validated = true;
        }
        if !all_finite(y) {
            return Err(IntegrationError::NonFinite { t, h: 0.0 });
        }
        let (f0, rates) = self.start(rhs, t, y);
        if !all_finite(&f0) || !rates.0.is_finite() || !rates.1.is_finite() {
            return Err(IntegrationError::NonFinite { t, h: 0.0 });
        }
        let rates = (rates.0.max(0.0), rates.1.max(0.0));
        *out = match self.kind {
            IntegratorKind::Euler { step } => {
                let (h, t1) = fixed_step(t, t_end, step);
                explicit::check_stiffness(Method::Euler.name(), rates.0, h, explicit::EULER_LIMIT)?;
                self.fixed_explicit(rhs, explicit::euler_step, t, y, f0, rates, h, t1)?
            }
            IntegratorKind::Rk4 { step } => {
                let (h, t1) = fixed_step(t, t_end, step);
                explicit::check_stiffness(Method::Rk4.name(), rates.0, h, explicit::RK4_LIMIT)?;
                self.fixed_explicit(rhs, explicit::rk4_step, t, y, f0, rates, h, t1)?
            }
            IntegratorKind::Exponential { step } => {
                let (h, t1) = fixed_step(t, t_end, step);
                let (s, evals) = exponential::etd2_step(rhs, t, y, &f0, rates, h, t1);
                self.stats.rhs_evals += evals;
                if !all_finite(&s.y1) {
                    return Err(IntegrationError::NonFinite { t, h });
                }
                self.stats.accepted += 1;
                s
            }
            IntegratorKind::Dopri5 {
                rtol,
                atol,
                max_step,
            } => return self.dopri5(rhs, t, y, f0, rates, t_end, rtol, &atol, max_step, out),
        };
        Ok(())
    }

    fn validate(&self) -> Result<(), IntegrationError> {
        let ok_step = |s: f64| s.is_finite() && s > 0.0;
        match self.kind {
            IntegratorKind::Euler { step }
            | IntegratorKind::Rk4 { step }
            | IntegratorKind::Exponential { step } => {
                if !ok_step(step) {
                    return Err(IntegrationError::InvalidParameter {
                        what: "the step must be finite and > 0",
                    });
                }
            }
            IntegratorKind::Dopri5 {
                rtol,
                atol,
                max_step,
            } => {
                if !(rtol.is_finite() && rtol > 0.0) {
                    return Err(IntegrationError::InvalidParameter {
                        what: "rtol must be finite and > 0",
                    });
                }
                if !atol.iter().all(|a| a.is_finite() && *a >= 0.0) {
                    return Err(IntegrationError::InvalidParameter {
                        what: "atol must be finite and ≥ 0",
                    });
                }
                if max_step.is_nan() || max_step <= 0.0 {
                    return Err(IntegrationError::InvalidParameter {
                        what: "max_step must be > 0 (may be infinite)",
                    });
                }
            }
        }
        Ok(())
    }

    /// f and rates at (t, y): from the FSAL cache if it holds exactly this point.
    fn start<R: Rhs>(&mut self, rhs: &R, t: f64, y: &StateVec) -> (StateVec, (f64, f64)) {
        if let Some(c) = self.cache
            && c.t == t
            && c.y == *y
        {
            return (c.f, c.rates);
        }
        self.stats.rhs_evals += 1;
        rhs.eval_with_rates(t, y)
    }

    #[allow(clippy::too_many_arguments)]
    fn fixed_explicit<R: Rhs>(
        &mut self,
        rhs: &R,
        method: ExplicitStep<R>,
        t: f64,
        y: &StateVec,
        f0: StateVec,
        rates: (f64, f64),
        h: f64,
        t1: f64,
    ) -> Result<Step, IntegrationError> {
        let (y1, evals) = method(rhs, t, y, &f0, rates.1, h);
        self.stats.rhs_evals += evals;
        if !all_finite(&y1) {
            return Err(IntegrationError::NonFinite { t, h });
        }
        let (f1, rates1) = rhs.eval_with_rates(t1, &y1);
        self.stats.rhs_evals += 1;
        if !all_finite(&f1) {
            return Err(IntegrationError::NonFinite { t: t1, h });
        }
        self.cache = Some(Cached {
            t: t1,
            y: y1,
            f: f1,
            rates: rates1,
        });
        self.stats.accepted += 1;
        Ok(Step::hermite(t, t1, *y, y1, f0, f1, rates.1))
    }

    #[allow(clippy::too_many_arguments)]
    fn dopri5<R: Rhs>(
        &mut self,
        rhs: &R,
        t: f64,
        y: &StateVec,
        f0: StateVec,
        rates: (f64, f64),
        t_end: f64,
        rtol: f64,
        atol: &StateVec,
        max_step: f64,
        out: &mut Step,
    ) -> Result<(), IntegrationError> {
        let mut h = if self.h_next > 0.0 {
            self.h_next
        } else {
            let (h0, evals) = dopri5::initial_step(rhs, t, y, &f0, t_end - t, rtol, atol, max_step);
            self.stats.rhs_evals += evals;
            h0
        };
        h = h.min(max_step);
        let mut rejections = 0u32;
        loop {
            let remaining = t_end - t;
            let planned = h;
            let truncated = 1.01 * h >= remaining;
            let t1 = if truncated {
                h = remaining;
                t_end
            } else {
                t + h
            };
            if h.is_nan() || h <= 0.0 || t1 <= t {
                return Err(IntegrationError::StepSizeUnderflow { t, h });
            }
            let trial = dopri5::step(rhs, t, y, &f0, rates.1, h, t1, rtol, atol, out);
            self.stats.rhs_evals += trial.evals;
            let err = trial.err;
            if err <= 1.0 {
                let ln_err = fastmath::ln(err);
                let mut h_new = dopri5::next_step_accepted(h, ln_err, self.ln_err_old);
                if rejections > 0 {
                    h_new = h_new.min(h);
                }
                if truncated {
                    h_new = h_new.max(planned.min(max_step));
                }
                self.h_next = h_new.min(max_step);
                // ln max(err, 1e-4), the same bits as taking it of the floored error.
                self.ln_err_old = if err >= ERROR_FLOOR {
                    ln_err
                } else {
                    ln_error_floor()
                };
                self.stats.accepted += 1;
                self.cache = Some(Cached {
                    t: t1,
                    y: out.y1,
                    f: trial.f1,
                    rates: trial.rates1,
                });
                return Ok(());
            }
            self.stats.rejected += 1;
            rejections += 1;
            if rejections >= 100 {
                return Err(IntegrationError::TooManyRejections {
                    t,
                    h,
                    count: rejections,
                });
            }
            h = dopri5::next_step_rejected(h, err);
            if h < 16.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) || !h.is_finite() {
                return Err(IntegrationError::StepSizeUnderflow { t, h });
            }
        }
    }
}

/// The fixed step actually taken from t towards t_end, and its end time (exactly t_end when the
/// step reaches it).
fn fixed_step(t: f64, t_end: f64, step: f64) -> (f64, f64) {
    let remaining = t_end - t;
    if step >= remaining {
        (remaining, t_end)
    } else {
        (step, t + step)
    }
}
