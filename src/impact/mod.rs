//! The impact model of Tsirkunov, Panfilov & Klychnikov (1994) and the models it is compared
//! against. Pure functions of the wall-frame state; nothing here knows about the tracker.
//!
//! Conventions: `../shared/spec/impact-model.md`. (Implementation: see the submodules.)

use crate::state::Vec2;

/// The impact model applied at a wall hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactModel {
    /// The semiempirical model (slip for a_τ > 5/7, stick with the limiting angle α_l otherwise).
    Tsirkunov,
    /// The same with cos α_l ≈ 1 (k = 2/7 in the stick regime).
    TsirkunovSimplified,
    /// Newton: constant normal restitution ε, a_τ = 1, spin unchanged.
    Classical { restitution: f64 },
    /// The correlations for a_n and a_τ; the recoiling particle does not rotate (ω2 = 0).
    RestitutionNoSpin,
    /// ω2 = ω1 + (5/2)(u1/r)(a_τ − 1): over-rotates when a_τ < 5/7 (kept to show the paradox).
    MomentumSpin,
    /// Impulse model with constant restitution e and Coulomb friction μ_f (stick/slide).
    HardSphere { restitution: f64, friction: f64 },
}

/// Normal restitution a_n = |v2|/|v1|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalRestitution {
    /// a_n = 1 − [1 − exp(−0.1 V1^0.61)] sin β (electrocorundum, paper's ref. [3]).
    Electrocorundum,
    /// A constant.
    Constant(f64),
    /// a_n = c0 + c1 β + c2 β² + c3 β³ (β in rad; e.g. Grant & Tabakoff 1975).
    PolynomialInBeta([f64; 4]),
}

/// Tangential restitution a_τ = |u2|/|u1|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentialRestitution {
    /// a_τ = C0 + C1 x + C2 x² + C3 x³ with x = (π/2 − β)² (paper's eq. 9, Table 1).
    PolynomialInGrazing([f64; 4]),
    /// A constant.
    Constant(f64),
    /// a_τ = c0 + c1 β + c2 β² + c3 β³ (β in rad; e.g. Grant & Tabakoff 1975).
    PolynomialInBeta([f64; 4]),
}

/// A wall material: its restitution correlations (both clamped to [0, 1] when used).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub normal: NormalRestitution,
    pub tangential: TangentialRestitution,
}

/// Which branch of a model an impact took.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Regime {
    /// Tsirkunov slip regime (a_τ > 5/7); also `restitution-no-spin`/`momentum-spin`/`classical`.
    Slip = 0,
    /// Tsirkunov stick regime (a_τ ≤ 5/7), with limiting angle α_l.
    Stick = 1,
    /// Hard-sphere model, sticking branch.
    HardSphereStick = 2,
    /// Hard-sphere model, sliding branch.
    HardSphereSlide = 3,
}

/// Everything worth logging about one impact (wall frame of `impact-model.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactRecord {
    /// Incidence speed V1 = |v| (m/s).
    pub speed_in: f64,
    /// Incidence angle from the wall β ∈ (0, π/2] (rad).
    pub angle: f64,
    /// Normal and tangential restitution coefficients used (after clamping).
    pub a_n: f64,
    pub a_tau: f64,
    pub regime: Regime,
    /// Limiting angle α_l (rad); 0 outside the stick regime.
    pub alpha_l: f64,
    /// Spin before and after, global ω_z (rad/s).
    pub omega_in: f64,
    pub omega_out: f64,
    /// Wall-frame velocity components before (u1 ≥ 0, v1 < 0) and after (m/s).
    pub u1: f64,
    pub v1: f64,
    pub u2: f64,
    pub v2: f64,
    /// Energy restitution: translational, rotational, total.
    pub a_et: f64,
    pub a_er: f64,
    pub a_e: f64,
    /// `momentum-spin` only: the contact point's tangential velocity reversed (the paradox).
    pub contact_reversed: bool,
}

/// The outcome of one impact in global coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Velocity after rebound (m/s).
    pub vel: Vec2,
    /// Spin after rebound, ω_z (rad/s).
    pub omega: f64,
    pub record: ImpactRecord,
}

/// Apply `model` with `material` to a particle of radius `radius` (m) arriving with velocity
/// `vel` (m/s) and spin `omega` (rad/s) at a wall with unit outward normal `normal`.
/// Requires `vel · normal < 0`.
pub fn collide(
    _model: &ImpactModel,
    _material: &Material,
    _vel: Vec2,
    _omega: f64,
    _normal: Vec2,
    _radius: f64,
) -> Collision {
    todo!("impact::collide")
}
