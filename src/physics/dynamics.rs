//! The right-hand side of the particle equations, composed once from the effects a scene names:
//!
//! ```text
//! dx/dt = v
//! m dv/dt = F_drag + F_magnus + F_saffman + m g
//! J dω/dt = T_spin
//! ```
//!
//! Each optional effect is a type parameter of [`Dynamics`]; the "off" types ([`NoLift`],
//! [`NoTorque`], [`NoSaffman`]) are zero-sized and return constant zeros, so the compiler removes
//! them, and the associated constant `NEEDS_VORTICITY` decides at compile time whether
//! [`CarrierField::vorticity`] is called at all. The hot loop never branches on "is Magnus on?":
//! [`with_dynamics`] picks the monomorphised type once from [`Effects`] and hands it to a
//! [`DynamicsVisitor`]. The drag law, always on, is a [`DragLaw`] value (a perfectly predicted
//! branch).
//!
//! Pressure-gradient, added-mass and Basset history forces are left out: they are of order
//! ρ/ρ_p ≈ 3·10⁻⁴ for solid particles in a gas.

use super::drag::{SCHILLER_NAUMANN_RE_MAX, drag_factor, drag_factor_from_ln, particle_reynolds};
use super::torque::{dennis, rotational_reynolds, spin_torque, torque_factor};
use super::{DragLaw, Effects, LiftLaw, TorqueLaw, gravity, magnus, saffman};
use crate::carrier::{CarrierField, GasSample};
use crate::fastmath;
use crate::integrate::Rhs;
use crate::state::{ParticleProps, Point2, StateVec, Vec2};

/// The local relative motion that the effects see.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slip {
    /// Gas density ρ (kg/m³).
    pub rho: f64,
    /// Gas viscosity μ (Pa s).
    pub mu: f64,
    /// Particle diameter d (m).
    pub d: f64,
    /// Slip w = v − u (m/s).
    pub w: Vec2,
    /// Relative spin Ω = ω − ζ/2 (rad/s); ω itself when no effect needs the vorticity.
    pub omega_rel: f64,
    /// Gas vorticity ζ (1/s); 0 when no effect needs it.
    pub zeta: f64,
    /// Slip speed |w| (m/s).
    pub w_abs: f64,
    /// ln Re_p, shared by the drag and lift laws; computed only when one of them reads it
    /// (Schiller–Naumann drag below Re_p = 1000, or a lift law with [`Lift::NEEDS_LN_RE_P`]).
    pub ln_re_p: f64,
}

/// A spin-induced lift law.
pub trait Lift: Copy + Send + Sync {
    /// Whether the force needs the gas vorticity (through Ω = ω − ζ/2).
    const NEEDS_VORTICITY: bool;
    /// Whether the force reads [`Slip::ln_re_p`].
    const NEEDS_LN_RE_P: bool = false;
    /// The lift force (N).
    fn force(&self, s: &Slip) -> Vec2;
}

/// A spin drag torque law.
pub trait Torque: Copy + Send + Sync {
    /// Whether the torque needs the gas vorticity.
    const NEEDS_VORTICITY: bool;
    /// The torque factor f_R(Re_r) (0 for no torque): `T = −8πμr³Ω f_R`.
    fn factor(&self, re_r: f64) -> f64;
}

/// A shear-lift law.
pub trait ShearLift: Copy + Send + Sync {
    /// Whether the force needs the gas vorticity.
    const NEEDS_VORTICITY: bool;
    /// The shear lift force (N).
    fn force(&self, s: &Slip) -> Vec2;
}

/// No spin-induced lift.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoLift;
/// Rubinow & Keller (1961): `F = π r³ ρ Ω ẑ × w`.
#[derive(Clone, Copy, Debug, Default)]
pub struct RubinowKeller;
/// Oesterlé & Bui Dinh (1998).
#[derive(Clone, Copy, Debug, Default)]
pub struct OesterleBuiDinh;

impl Lift for NoLift {
    const NEEDS_VORTICITY: bool = false;
    #[inline(always)]
    fn force(&self, _s: &Slip) -> Vec2 {
        Vec2::zeros()
    }
}
impl Lift for RubinowKeller {
    const NEEDS_VORTICITY: bool = true;
    #[inline]
    fn force(&self, s: &Slip) -> Vec2 {
        magnus::rubinow_keller_force(s.rho, 0.5 * s.d, s.omega_rel, &s.w)
    }
}
impl Lift for OesterleBuiDinh {
    const NEEDS_VORTICITY: bool = true;
    const NEEDS_LN_RE_P: bool = true;
    #[inline]
    fn force(&self, s: &Slip) -> Vec2 {
        magnus::oesterle_bui_dinh_force_from_ln(
            s.rho,
            s.mu,
            s.d,
            s.omega_rel,
            &s.w,
            s.w_abs,
            s.ln_re_p,
        )
    }
}

/// No spin torque (spin stays constant between impacts).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTorque;
/// Stokes torque, f_R = 1.
#[derive(Clone, Copy, Debug, Default)]
pub struct StokesTorque;
/// Dennis, Singh & Ingham (1980).
#[derive(Clone, Copy, Debug, Default)]
pub struct DennisTorque;

impl Torque for NoTorque {
    const NEEDS_VORTICITY: bool = false;
    #[inline(always)]
    fn factor(&self, _re_r: f64) -> f64 {
        0.0
    }
}
impl Torque for StokesTorque {
    const NEEDS_VORTICITY: bool = true;
    #[inline(always)]
    fn factor(&self, _re_r: f64) -> f64 {
        1.0
    }
}
impl Torque for DennisTorque {
    const NEEDS_VORTICITY: bool = true;
    #[inline]
    fn factor(&self, re_r: f64) -> f64 {
        dennis(re_r)
    }
}

/// No Saffman lift.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoSaffman;
/// Saffman (1965) shear lift ([`saffman::saffman_force`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Saffman;

impl ShearLift for NoSaffman {
    const NEEDS_VORTICITY: bool = false;
    #[inline(always)]
    fn force(&self, _s: &Slip) -> Vec2 {
        Vec2::zeros()
    }
}
impl ShearLift for Saffman {
    const NEEDS_VORTICITY: bool = true;
    #[inline]
    fn force(&self, s: &Slip) -> Vec2 {
        saffman::saffman_force(s.d, s.rho, s.mu, s.zeta, &s.w)
    }
}

/// The particle equations for one particle in one field with one set of effects.
#[derive(Clone, Copy)]
pub struct Dynamics<'a, L: Lift, T: Torque, S: ShearLift = NoSaffman> {
    field: &'a dyn CarrierField,
    particle: ParticleProps,
    drag: DragLaw,
    lift: L,
    torque: T,
    shear: S,
    gravity: Vec2,
    /// 1/m (1/kg).
    inv_mass: f64,
    /// 18/(ρ_p d²) (m s/kg): 1/τ_p = this · μ.
    inv_tau_per_mu: f64,
}

impl<'a, L: Lift, T: Torque, S: ShearLift> Dynamics<'a, L, T, S> {
    /// Whether any effect needs the gas vorticity: decided at compile time.
    pub const NEEDS_VORTICITY: bool =
        L::NEEDS_VORTICITY || T::NEEDS_VORTICITY || S::NEEDS_VORTICITY;

    /// The equations for `particle` in `field`; `gravity` (m/s²) is zero when not named.
    pub fn new(
        field: &'a dyn CarrierField,
        particle: ParticleProps,
        drag: DragLaw,
        lift: L,
        torque: T,
        shear: S,
        gravity: Vec2,
    ) -> Self {
        let d = particle.diameter;
        Self {
            field,
            particle,
            drag,
            lift,
            torque,
            shear,
            gravity,
            inv_mass: 1.0 / particle.mass(),
            inv_tau_per_mu: 18.0 / (particle.density * d * d),
        }
    }

    /// The particle.
    pub fn particle(&self) -> ParticleProps {
        self.particle
    }

    /// The carrier field.
    pub fn field(&self) -> &'a dyn CarrierField {
        self.field
    }

    /// dy/dt and the relaxation rates (λ_v, λ_ω) (1/s) from one field sample.
    #[inline(always)]
    fn evaluate(&self, y: &StateVec) -> (StateVec, f64, f64) {
        let p = Point2::new(y[0], y[1]);
        let gas: GasSample = self.field.sample(&p);
        let zeta = if Self::NEEDS_VORTICITY {
            self.field.vorticity(&p)
        } else {
            0.0
        };
        let d = self.particle.diameter;
        let (rho, mu) = (gas.density, gas.viscosity);
        let w = Vec2::new(y[2] - gas.velocity.x, y[3] - gas.velocity.y);
        let omega_rel = y[4] - 0.5 * zeta;
        let w_abs = w.norm();
        let re_p = particle_reynolds(rho, w_abs, d, mu);
        // one ln Re_p for the drag and the lift laws
        let ln_re_p = if L::NEEDS_LN_RE_P
            || (self.drag == DragLaw::SchillerNaumann && re_p <= SCHILLER_NAUMANN_RE_MAX)
        {
            fastmath::ln(re_p)
        } else {
            0.0
        };
        let s = Slip {
            rho,
            mu,
            d,
            w,
            omega_rel,
            zeta,
            w_abs,
            ln_re_p,
        };

        let inv_tau_p = self.inv_tau_per_mu * mu;
        let f = drag_factor_from_ln(self.drag, re_p, ln_re_p);
        let lam_v = f * inv_tau_p;
        let extra = self.lift.force(&s) + self.shear.force(&s);
        let acc = -lam_v * w + self.inv_mass * extra + self.gravity;

        // J dω/dt = −8πμr³Ω f_R ⇔ dω/dt = −(f_R/τ_ω) Ω, 1/τ_ω = (10/3)/τ_p.
        let f_r = self
            .torque
            .factor(rotational_reynolds(rho, omega_rel, d, mu));
        let lam_w = f_r * (10.0 / 3.0) * inv_tau_p;
        let domega = -lam_w * omega_rel;
        (
            StateVec::new(y[2], y[3], acc.x, acc.y, domega),
            lam_v,
            lam_w,
        )
    }
}

impl<L: Lift, T: Torque, S: ShearLift> Rhs for Dynamics<'_, L, T, S> {
    #[inline(always)]
    fn eval(&self, _t: f64, y: &StateVec) -> StateVec {
        self.evaluate(y).0
    }
    /// λ_v = f(Re_p)/τ_p (the drag's own linear rate; exact for Stokes drag) and
    /// λ_ω = f_R(Re_r)/τ_ω (0 without a torque law).
    #[inline(always)]
    fn relaxation_rates(&self, _t: f64, y: &StateVec) -> (f64, f64) {
        let (_, a, b) = self.evaluate(y);
        (a, b)
    }
    #[inline(always)]
    fn eval_with_rates(&self, _t: f64, y: &StateVec) -> (StateVec, (f64, f64)) {
        let (f, a, b) = self.evaluate(y);
        (f, (a, b))
    }
}

/// Something to do with the composed right-hand side; see [`with_dynamics`].
pub trait DynamicsVisitor {
    type Output;
    fn visit<R: Rhs>(self, rhs: &R) -> Self::Output;
}

/// Build the monomorphised [`Dynamics`] that `effects` names (once, outside the hot loop) and
/// hand it to `visitor`. An effect that is not named is never evaluated; the gas vorticity is
/// queried only when Magnus lift, spin torque or Saffman lift is on.
pub fn with_dynamics<V: DynamicsVisitor>(
    effects: &Effects,
    field: &dyn CarrierField,
    particle: ParticleProps,
    visitor: V,
) -> V::Output {
    match effects.lift {
        LiftLaw::None => pick_torque(NoLift, effects, field, particle, visitor),
        LiftLaw::RubinowKeller => pick_torque(RubinowKeller, effects, field, particle, visitor),
        LiftLaw::OesterleBuiDinh => pick_torque(OesterleBuiDinh, effects, field, particle, visitor),
    }
}

fn pick_torque<L: Lift, V: DynamicsVisitor>(
    lift: L,
    effects: &Effects,
    field: &dyn CarrierField,
    particle: ParticleProps,
    visitor: V,
) -> V::Output {
    match effects.torque {
        TorqueLaw::None => pick_shear(lift, NoTorque, effects, field, particle, visitor),
        TorqueLaw::Stokes => pick_shear(lift, StokesTorque, effects, field, particle, visitor),
        TorqueLaw::Dennis => pick_shear(lift, DennisTorque, effects, field, particle, visitor),
    }
}

fn pick_shear<L: Lift, T: Torque, V: DynamicsVisitor>(
    lift: L,
    torque: T,
    effects: &Effects,
    field: &dyn CarrierField,
    particle: ParticleProps,
    visitor: V,
) -> V::Output {
    let g = effects.gravity.unwrap_or_else(Vec2::zeros);
    if effects.saffman {
        visitor.visit(&Dynamics::new(
            field,
            particle,
            effects.drag,
            lift,
            torque,
            Saffman,
            g,
        ))
    } else {
        visitor.visit(&Dynamics::new(
            field,
            particle,
            effects.drag,
            lift,
            torque,
            NoSaffman,
            g,
        ))
    }
}

/// Every force and the torque on a particle, separately (diagnostics and tests; not for the
/// hot loop). Effects that are off are zero; the vorticity is queried only if an effect needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceBreakdown {
    /// The gas at the particle centre.
    pub gas: GasSample,
    /// Gas vorticity ζ (1/s), if an effect needed it.
    pub vorticity: Option<f64>,
    /// Slip w = v − u (m/s).
    pub slip: Vec2,
    /// Relative spin Ω = ω − ζ/2 (rad/s) (ζ taken as 0 if not queried).
    pub omega_rel: f64,
    /// Re_p = ρ|w|d/μ.
    pub re_p: f64,
    /// Re_r = ρ|Ω|d²/μ.
    pub re_r: f64,
    /// Drag force (N).
    pub drag: Vec2,
    /// Magnus lift (N).
    pub magnus: Vec2,
    /// Saffman lift (N).
    pub saffman: Vec2,
    /// Weight m g (N).
    pub gravity: Vec2,
    /// Spin drag torque (N m).
    pub torque: f64,
}

impl ForceBreakdown {
    /// The sum of the forces (N).
    pub fn total_force(&self) -> Vec2 {
        self.drag + self.magnus + self.saffman + self.gravity
    }
}

/// Each force and the torque for the state `y = (x, y, v_x, v_y, ω)`, from the same pure
/// functions the composed [`Dynamics`] uses.
pub fn forces_at(
    effects: &Effects,
    field: &dyn CarrierField,
    particle: ParticleProps,
    y: &StateVec,
) -> ForceBreakdown {
    let p = Point2::new(y[0], y[1]);
    let gas = field.sample(&p);
    let needs =
        effects.lift != LiftLaw::None || effects.torque != TorqueLaw::None || effects.saffman;
    let vorticity = needs.then(|| field.vorticity(&p));
    let zeta = vorticity.unwrap_or(0.0);
    let d = particle.diameter;
    let (rho, mu) = (gas.density, gas.viscosity);
    let w = Vec2::new(y[2], y[3]) - gas.velocity;
    let omega_rel = y[4] - 0.5 * zeta;
    let re_p = particle_reynolds(rho, w.norm(), d, mu);
    let re_r = rotational_reynolds(rho, omega_rel, d, mu);
    let m = particle.mass();
    let drag = -(m / particle.tau_p(mu)) * drag_factor(effects.drag, re_p) * w;
    let magnus = match effects.lift {
        LiftLaw::None => Vec2::zeros(),
        LiftLaw::RubinowKeller => magnus::rubinow_keller_force(rho, 0.5 * d, omega_rel, &w),
        LiftLaw::OesterleBuiDinh => magnus::oesterle_bui_dinh_force(rho, mu, d, omega_rel, &w),
    };
    let saffman = if effects.saffman {
        saffman::saffman_force(d, rho, mu, zeta, &w)
    } else {
        Vec2::zeros()
    };
    let gravity = gravity::gravity_force(m, &effects.gravity.unwrap_or_else(Vec2::zeros));
    let torque = spin_torque(mu, 0.5 * d, omega_rel, torque_factor(effects.torque, re_r));
    ForceBreakdown {
        gas,
        vorticity,
        slip: w,
        omega_rel,
        re_p,
        re_r,
        drag,
        magnus,
        saffman,
        gravity,
        torque,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::carrier::PotentialCylinder;

    /// A shear flow u = (γ y, 0) with ζ = −γ, to exercise every effect.
    struct Shear(f64);
    impl CarrierField for Shear {
        fn sample(&self, p: &Point2) -> GasSample {
            GasSample {
                velocity: Vec2::new(self.0 * p.y, 0.0),
                density: 1.2,
                viscosity: 1.8e-5,
            }
        }
        fn vorticity(&self, _p: &Point2) -> f64 {
            -self.0
        }
    }

    struct Probe(StateVec);
    impl DynamicsVisitor for Probe {
        type Output = (StateVec, (f64, f64));
        fn visit<R: Rhs>(self, rhs: &R) -> Self::Output {
            (rhs.eval(0.0, &self.0), rhs.relaxation_rates(0.0, &self.0))
        }
    }

    fn all_effects() -> Vec<Effects> {
        let mut out = Vec::new();
        for drag in [DragLaw::Stokes, DragLaw::SchillerNaumann] {
            for lift in [
                LiftLaw::None,
                LiftLaw::RubinowKeller,
                LiftLaw::OesterleBuiDinh,
            ] {
                for torque in [TorqueLaw::None, TorqueLaw::Stokes, TorqueLaw::Dennis] {
                    for saffman in [false, true] {
                        for gravity in [None, Some(Vec2::new(0.0, -9.81))] {
                            out.push(Effects {
                                drag,
                                lift,
                                torque,
                                saffman,
                                gravity,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    #[test]
    fn composed_rhs_equals_the_sum_of_the_separate_forces() {
        let p = ParticleProps {
            diameter: 1e-4,
            density: 3950.0,
        };
        let field = Shear(500.0);
        let y = StateVec::new(0.01, 0.02, 3.0, -1.5, 2.0e3);
        for e in all_effects() {
            let (f, (lam_v, lam_w)) = with_dynamics(&e, &field, p, Probe(y));
            let b = forces_at(&e, &field, p, &y);
            let a = b.total_force() / p.mass();
            let dom = b.torque / p.inertia();
            assert_eq!((f[0], f[1]), (y[2], y[3]));
            let scale = a.norm().max(1.0);
            assert!(
                (f[2] - a.x).abs() < 1e-12 * scale && (f[3] - a.y).abs() < 1e-12 * scale,
                "{e:?}"
            );
            assert!((f[4] - dom).abs() < 1e-12 * dom.abs().max(1.0), "{e:?}");
            // rates: drag λ_v = f/τ_p, λ_ω = f_R/τ_ω
            let mu = 1.8e-5;
            let fd = drag_factor(e.drag, b.re_p);
            assert!((lam_v * p.tau_p(mu) - fd).abs() < 1e-12 * fd);
            let fr = torque_factor(e.torque, b.re_r);
            assert!((lam_w * p.tau_omega(mu) - fr).abs() < 1e-12 * fr.max(1.0));
            // the vorticity was queried exactly when needed
            assert_eq!(
                b.vorticity.is_some(),
                e.lift != LiftLaw::None || e.torque != TorqueLaw::None || e.saffman
            );
        }
    }

    #[test]
    fn no_spin_no_magnus_in_potential_flow() {
        // physics.md: in a potential field ζ = 0, so a particle without spin feels no lift
        let p = ParticleProps {
            diameter: 1e-4,
            density: 3950.0,
        };
        let cyl =
            PotentialCylinder::new(Point2::origin(), 0.05, Vec2::new(200.0, 0.0), 1.2, 1.8e-5);
        let e = Effects {
            drag: DragLaw::SchillerNaumann,
            lift: LiftLaw::OesterleBuiDinh,
            torque: TorqueLaw::Dennis,
            saffman: false,
            gravity: None,
        };
        let b = forces_at(&e, &cyl, p, &StateVec::new(-0.07, 0.02, 150.0, 0.0, 0.0));
        assert_eq!(b.magnus, Vec2::zeros());
        assert_eq!(b.torque, 0.0);
        assert!(b.drag.norm() > 0.0);
    }
}
