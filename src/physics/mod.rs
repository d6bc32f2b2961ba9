//! Forces and torque on a particle (`../shared/spec/physics.md`), each a small pure function
//! with its source and units, and their composition into the right-hand side of the ODE.

/// Drag law: `F_drag = −(m/τ_p) f(Re_p) w`, `f = C_D Re_p / 24`, `Re_p = ρ|w|d/μ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragLaw {
    /// f = 1.
    Stokes,
    /// Schiller & Naumann (1933): f = 1 + 0.15 Re_p^0.687 (Re_p ≤ 1000), C_D = 0.44 above.
    SchillerNaumann,
}

/// Spin-induced (Magnus) lift law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiftLaw {
    None,
    /// Rubinow & Keller (1961): F = π r³ ρ Ω ẑ × w.
    RubinowKeller,
    /// Oesterlé & Bui Dinh (1998): F = ½ ρ π r² C_L |w| sgn(Ω) ẑ × w.
    OesterleBuiDinh,
}

/// Spin drag torque law: `T = −8π μ r³ Ω f_R(Re_r)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueLaw {
    None,
    /// f_R = 1.
    Stokes,
    /// Dennis, Singh & Ingham (1980).
    Dennis,
}

/// The effects a scene names. Anything not named here is never evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    pub drag: DragLaw,
    pub lift: LiftLaw,
    pub torque: TorqueLaw,
    /// Saffman shear lift (needs vorticity).
    pub saffman: bool,
    /// Gravitational acceleration (m/s²), if named.
    pub gravity: Option<crate::state::Vec2>,
}

pub mod drag;
pub mod dynamics;
pub mod gravity;
pub mod magnus;
pub mod saffman;
pub mod torque;

pub use dynamics::{
    DennisTorque, Dynamics, DynamicsVisitor, ForceBreakdown, Lift, NoLift, NoSaffman, NoTorque,
    OesterleBuiDinh, RubinowKeller, Saffman, ShearLift, Slip, StokesTorque, Torque, forces_at,
    with_dynamics,
};
