//! Forces and torque: sign conventions, limits, branch continuity, and the proof that an effect
//! the scene does not name is never evaluated.

use ricochet::carrier::{CarrierField, GasSample, PotentialCylinder, Uniform};
use ricochet::integrate::{Integrator, IntegratorKind, Rhs};
use ricochet::physics::drag::{drag_factor, schiller_naumann};
use ricochet::physics::magnus::{
    oesterle_bui_dinh_cl, oesterle_bui_dinh_force, rubinow_keller_force,
};
use ricochet::physics::torque::{dennis, torque_factor};
use ricochet::physics::{
    DragLaw, DynamicsVisitor, Effects, LiftLaw, TorqueLaw, forces_at, with_dynamics,
};
use ricochet::state::{ParticleProps, Point2, StateVec, Vec2};

const RHO: f64 = 1.2;
const MU: f64 = 1.8e-5;

fn corundum(d: f64) -> ParticleProps {
    ParticleProps {
        diameter: d,
        density: 3950.0,
    }
}

fn effects(lift: LiftLaw, torque: TorqueLaw, saffman: bool) -> Effects {
    Effects {
        drag: DragLaw::SchillerNaumann,
        lift,
        torque,
        saffman,
        gravity: None,
    }
}

#[test]
fn magnus_pushes_a_ccw_spinning_sphere_moving_along_x_towards_plus_y() {
    // physics.md sign test: w = +x̂ (particle moving +x in still gas), ω > 0 (CCW) ⇒ F_y > 0
    let still = Uniform::new(Vec2::zeros(), RHO, MU);
    let p = corundum(1e-4);
    let y = StateVec::new(0.0, 0.0, 1.0, 0.0, 500.0);
    for lift in [LiftLaw::RubinowKeller, LiftLaw::OesterleBuiDinh] {
        let b = forces_at(&effects(lift, TorqueLaw::None, false), &still, p, &y);
        assert!(b.magnus.y > 0.0, "{lift:?}: {:?}", b.magnus);
        assert!(b.magnus.x.abs() <= 1e-12 * b.magnus.y, "{lift:?}");
        // CW spin: towards −y
        let mut y2 = y;
        y2[4] = -500.0;
        assert!(
            forces_at(&effects(lift, TorqueLaw::None, false), &still, p, &y2)
                .magnus
                .y
                < 0.0
        );
    }
}

#[test]
fn oesterle_bui_dinh_tends_to_rubinow_keller_at_small_re_p() {
    let (d, r) = (1e-4, 0.5e-4);
    for gamma in [0.05, 0.5, 3.0] {
        // C_L → 2Γ
        let cl = oesterle_bui_dinh_cl(2.0 * gamma * 1e-7, 1e-7);
        assert!(
            (cl / (2.0 * gamma) - 1.0).abs() < 1e-3,
            "Γ = {gamma}: C_L = {cl}"
        );
        // and the force, at decreasing Re_p, approaches RK monotonically
        let mut prev = f64::INFINITY;
        for slip in [1e-1, 1e-3, 1e-5] {
            let w = Vec2::new(slip, 0.0);
            let omega = gamma * slip / r;
            let ob = oesterle_bui_dinh_force(RHO, MU, d, omega, &w);
            let rk = rubinow_keller_force(RHO, r, omega, &w);
            let rel = (ob - rk).norm() / rk.norm();
            assert!(rel < prev, "Γ = {gamma}, slip {slip}: {rel}");
            prev = rel;
        }
        assert!(prev < 1e-3, "Γ = {gamma}: {prev}");
    }
}

#[test]
fn dennis_torque_is_stokes_at_small_re_r_and_continuous_at_32_within_0_16_percent() {
    for re in [1e-9, 0.1, 10.0, 32.0] {
        assert_eq!(dennis(re), 1.0);
        assert_eq!(torque_factor(TorqueLaw::Dennis, re), 1.0);
    }
    let jump = dennis(32.0 + 1e-12) - dennis(32.0);
    // (12.9·√32 + 128.4)/(64π) − 1 = 1.548e-3: the spec's constants nearly, not exactly, meet
    assert!(jump > 0.0 && jump < 1.6e-3, "jump {jump}");
    // increasing above
    assert!(dennis(100.0) > dennis(40.0) && dennis(40.0) > dennis(33.0));
}

#[test]
fn schiller_naumann_jumps_by_0_39_percent_at_1000() {
    let below = schiller_naumann(1000.0);
    let above = schiller_naumann(1000.0 + 1e-9);
    let rel = (above - below) / below;
    assert!(rel > 0.0 && rel < 4.0e-3, "relative jump {rel}");
    assert!((drag_factor(DragLaw::SchillerNaumann, 2000.0) - 0.44 * 2000.0 / 24.0).abs() < 1e-12);
}

/// A field whose vorticity must never be asked for.
struct NoVorticity(PotentialCylinder);
impl CarrierField for NoVorticity {
    fn sample(&self, p: &Point2) -> GasSample {
        self.0.sample(p)
    }
    fn vorticity(&self, _p: &Point2) -> f64 {
        panic!("vorticity() was evaluated");
    }
}

/// Integrate a short S2 trajectory through whatever dynamics the effects name.
struct Fly {
    y0: StateVec,
}
impl DynamicsVisitor for Fly {
    type Output = StateVec;
    fn visit<R: Rhs>(self, rhs: &R) -> StateVec {
        let mut it = Integrator::new(IntegratorKind::Rk4 { step: 1e-6 });
        let (mut t, mut y) = (0.0, self.y0);
        while t < 2e-4 {
            let s = it.advance(rhs, t, &y, 2e-4).unwrap();
            t = s.t1;
            y = s.y1;
        }
        y
    }
}

fn s2_field() -> NoVorticity {
    NoVorticity(PotentialCylinder::new(
        Point2::origin(),
        0.05,
        Vec2::new(200.0, 0.0),
        RHO,
        MU,
    ))
}

fn s2_start() -> StateVec {
    StateVec::new(-0.25, 0.02, 190.0, 0.0, 1e4)
}

#[test]
fn effects_that_are_off_are_never_evaluated() {
    let f = s2_field();
    let e = effects(LiftLaw::None, TorqueLaw::None, false);
    let y = with_dynamics(&e, &f, corundum(1e-4), Fly { y0: s2_start() });
    assert!(y.iter().all(|c| c.is_finite()));
    assert!(y[0] > -0.25);
    assert_eq!(y[4], 1e4, "no torque: the spin stays");
    // forces_at obeys the same rule
    let b = forces_at(&e, &f, corundum(1e-4), &s2_start());
    assert!(b.vorticity.is_none());
}

#[test]
#[should_panic(expected = "vorticity() was evaluated")]
fn magnus_on_asks_for_the_vorticity() {
    let e = effects(LiftLaw::OesterleBuiDinh, TorqueLaw::None, false);
    with_dynamics(&e, &s2_field(), corundum(1e-4), Fly { y0: s2_start() });
}

#[test]
#[should_panic(expected = "vorticity() was evaluated")]
fn torque_on_asks_for_the_vorticity() {
    let e = effects(LiftLaw::None, TorqueLaw::Dennis, false);
    with_dynamics(&e, &s2_field(), corundum(1e-4), Fly { y0: s2_start() });
}

#[test]
#[should_panic(expected = "vorticity() was evaluated")]
fn saffman_on_asks_for_the_vorticity() {
    let e = effects(LiftLaw::None, TorqueLaw::None, true);
    with_dynamics(&e, &s2_field(), corundum(1e-4), Fly { y0: s2_start() });
}

#[test]
fn spinning_particle_in_s2_is_deflected_by_magnus_lift() {
    // the point of the project: a spin (as after an impact) bends the path in potential flow
    let f = PotentialCylinder::new(Point2::origin(), 0.05, Vec2::new(200.0, 0.0), RHO, MU);
    let p = corundum(1e-4);
    let with = effects(LiftLaw::OesterleBuiDinh, TorqueLaw::Dennis, false);
    let without = effects(LiftLaw::None, TorqueLaw::Dennis, false);
    // moving upstream (as after a recoil) with CCW spin: ẑ × w with w ≈ (−390, 0) points −y
    let y0 = StateVec::new(-0.06, 0.0, -190.0, 0.0, 5e4);
    let a = with_dynamics(&with, &f, p, Fly { y0 });
    let b = with_dynamics(&without, &f, p, Fly { y0 });
    assert!(
        a[1] < b[1],
        "Magnus lift should push towards −y: {} vs {}",
        a[1],
        b[1]
    );
    assert!(a[4].abs() < 5e4, "the torque spins the particle down");
}
