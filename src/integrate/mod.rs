//! Time integrators: one interface — advance a state by a step, report the error estimate,
//! interpolate inside the step (dense output).

use crate::state::StateVec;

/// Which integrator, with its step or tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorKind {
    /// Explicit Euler, fixed step `step` (s). Order 1.
    Euler { step: f64 },
    /// Classical Runge–Kutta, fixed step (s). Order 4.
    Rk4 { step: f64 },
    /// Dormand–Prince 5(4) with error control and 4th-order dense output.
    /// The error of component i is measured against `atol[i] + rtol·|y_i|`.
    Dopri5 { rtol: f64, atol: StateVec, max_step: f64 },
    /// Exponential integrator (ETD2): exact for linear drag in uniform flow, stable for any
    /// step/τ ratio. Fixed step (s).
    Exponential { step: f64 },
}
