//! Integration tests of the impact model through its public API (`ricochet::impact`).
//! Expectations come from the paper (Tsirkunov, Panfilov & Klychnikov 1994), `impact-model.md`,
//! `physics.md` and invariants; none is a pasted program output.

use proptest::prelude::*;
use ricochet::impact::{
    self, AlphaError, ImpactModel, Material, NormalRestitution, Regime, TangentialRestitution,
    collide, energy::specific_energy, tsirkunov,
};
use ricochet::state::Vec2;
use std::f64::consts::FRAC_PI_2;

fn materials() -> [(&'static str, Material); 3] {
    [
        ("steel", Material::steel()),
        ("copper", Material::copper()),
        ("lead", Material::lead()),
    ]
}

fn all_models() -> Vec<ImpactModel> {
    ImpactModel::NAMES
        .iter()
        .map(|n| ImpactModel::from_name(n).unwrap())
        .collect()
}

/// Velocity arriving at a wall with unit normal `n`, speed V, angle β from the wall, moving
/// along t0 = (n_y, −n_x) (or −t0 if `flip`).
fn arriving(n: Vec2, speed: f64, beta: f64, flip: bool) -> Vec2 {
    let t = Vec2::new(n.y, -n.x) * if flip { -1.0 } else { 1.0 };
    t * (speed * beta.cos()) - n * (speed * beta.sin())
}

/// 2E/m of a solid sphere with velocity `v`, spin ω (rad/s), radius r (m).
fn energy(v: Vec2, omega: f64, r: f64) -> f64 {
    specific_energy(v.x, v.y, omega * r)
}

fn mirror(v: Vec2, n: Vec2) -> Vec2 {
    // Reflection across the line of the normal: the tangential component changes sign.
    let t = Vec2::new(n.y, -n.x);
    v - t * (2.0 * v.dot(&t))
}

fn rel_close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * scale
}

// ---------------------------------------------------------------- regimes and their boundary

#[test]
fn regimes_are_continuous_across_five_sevenths_through_collide() {
    // A user material with a constant a_τ just above and just below 5/7: the outcome is
    // continuous (α_l → 0, k → 2/7 at the boundary).
    let n = Vec2::new(0.0, 1.0);
    let r = 5e-5;
    let mk = |a: f64| Material {
        normal: NormalRestitution::Constant(0.6),
        tangential: TangentialRestitution::Constant(a),
    };
    let crit = 5.0 / 7.0;
    for &(beta, w) in &[(0.3, 0.0), (1.0, 2e6), (0.7, -3e6), (FRAC_PI_2, 1e5)] {
        let v = arriving(n, 120.0, beta, false);
        let above = collide(&ImpactModel::Tsirkunov, &mk(crit + 1e-12), v, w, n, r);
        let below = collide(&ImpactModel::Tsirkunov, &mk(crit - 1e-12), v, w, n, r);
        assert_eq!(above.record.regime, Regime::Slip);
        assert_eq!(below.record.regime, Regime::Stick);
        let scale = 120.0 + (w * r).abs();
        assert!((above.vel - below.vel).norm() < 1e-9 * scale);
        assert!((above.omega - below.omega).abs() * r < 1e-9 * scale);
        assert!(below.record.alpha_l.abs() < 1e-9);
    }
}

#[test]
fn regime_follows_a_tau_and_beta_star_is_where_a_tau_is_five_sevenths() {
    // β* for each Table-1 material: the a_τ fit crosses 5/7; below it slip, above stick.
    for (name, m) in materials() {
        let (mut lo, mut hi) = (1e-3, 1.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if m.a_tau(mid) > 5.0 / 7.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let beta_star = 0.5 * (lo + hi);
        let n = Vec2::new(0.0, 1.0);
        let reg = |b: f64| {
            collide(
                &ImpactModel::Tsirkunov,
                &m,
                arriving(n, 200.0, b, false),
                0.0,
                n,
                5e-5,
            )
            .record
            .regime
        };
        assert_eq!(reg(beta_star * 0.98), Regime::Slip, "{name}");
        assert_eq!(reg(beta_star * 1.02), Regime::Stick, "{name}");
        assert_eq!(reg(FRAC_PI_2), Regime::Stick, "{name}");
        // β* is small (a few degrees to ~10°) for these fits; ordering steel > copper > lead.
        assert!(
            beta_star > 0.05 && beta_star < 0.25,
            "{name}: β* = {beta_star}"
        );
    }
}

// ---------------------------------------------------------------- eq. (7), eq. (8), Fig. 2, Fig. 3

#[test]
fn kappa_to_infinity_of_eq7_is_the_stick_regime_for_table1_materials() {
    let r = 5e-5;
    let n = Vec2::new(0.0, 1.0);
    for (_, m) in materials() {
        for &(v, beta_deg, w1) in &[(200.0, 25.0, 0.0), (200.0, 60.0, 1e6), (30.0, 80.0, -2e6)] {
            let beta = f64::to_radians(beta_deg);
            let c = collide(
                &ImpactModel::Tsirkunov,
                &m,
                arriving(n, v, beta, false),
                w1,
                n,
                r,
            );
            assert_eq!(c.record.regime, Regime::Stick);
            let (u1, v1) = (c.record.u1, c.record.v1);
            for kappa in [1e6, 1e7, 1e8] {
                let (u2, w2) = impact::eq7(u1, v1, w1, r, c.record.a_n, kappa, c.record.alpha_l);
                let tol = 1e-12 + 10.0 / (kappa * v1.abs());
                let scale = v + (w1 * r).abs();
                assert!(
                    rel_close(u2, c.record.u2, tol, scale),
                    "κ={kappa}: {u2} vs {}",
                    c.record.u2
                );
                assert!(rel_close(w2 * r, c.omega * r, tol, scale));
            }
        }
    }
}

#[test]
fn fig2_alpha_of_kappa() {
    // Paper, Fig. 2 (V1 = 200 m/s, β = 25°): α(κ) decreases with κ, is virtually at its
    // asymptote α_l from κ ≈ 1 s/m, changes by 15–20 % over 0.01 < κ < ∞, and is larger for
    // more plastic obstacles (steel < copper < lead). The change is measured relative to the
    // largest value, (α(0.01) − α_l)/α(0.01). The paper also reads α ≈ 0.3, 0.5, 0.7 off this
    // figure (its remark on the simplified model).
    let (v, beta) = (200.0, 25f64.to_radians());
    let kappas: Vec<f64> = (0..=40)
        .map(|i| 10f64.powf(-2.0 + 0.1 * i as f64))
        .collect();
    let mut curves = vec![];
    for (name, m) in materials() {
        let (a_n, a_tau) = (m.a_n(v, beta), m.a_tau(beta));
        let al = impact::alpha_limit(v, beta, a_n, a_tau).unwrap();
        let alphas: Vec<f64> = kappas
            .iter()
            .map(|&k| impact::alpha_of_kappa(k, v, beta, a_n, a_tau).unwrap())
            .collect();
        for w in alphas.windows(2) {
            assert!(w[1] < w[0], "{name}: α(κ) must decrease");
        }
        assert!(
            alphas.iter().all(|&a| a > al),
            "{name}: α(κ) > α_l (slip needs a larger α)"
        );
        let at1 = impact::alpha_of_kappa(1.0, v, beta, a_n, a_tau).unwrap();
        assert!((at1 - al) / al < 0.01, "{name}: flat from κ ≈ 1");
        let change = (alphas[0] - al) / alphas[0];
        assert!((0.15..=0.21).contains(&change), "{name}: change {change}");
        curves.push((al, alphas));
    }
    for (i, _) in kappas.iter().enumerate() {
        assert!(curves[0].1[i] < curves[1].1[i] && curves[1].1[i] < curves[2].1[i]);
    }
    for ((al, _), quoted) in curves.iter().zip([0.3, 0.5, 0.7]) {
        assert!(
            (al - quoted).abs() < 0.05,
            "α_l = {al} vs the paper's ≈ {quoted}"
        );
    }
}

#[test]
fn fig3_alpha_l_vanishes_at_beta_star_and_at_normal_incidence() {
    let v = 200.0;
    for (name, m) in materials() {
        let (mut lo, mut hi) = (1e-3, 1.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if m.a_tau(mid) > 5.0 / 7.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let al_star = impact::alpha_limit(v, hi, m.a_n(v, hi), m.a_tau(hi)).unwrap();
        assert!(al_star.abs() < 1e-9, "{name}: α_l(β*) = {al_star}");
        for i in 1..=900 {
            let beta = FRAC_PI_2 * i as f64 / 900.0;
            let (a_n, a_tau) = (m.a_n(v, beta), m.a_tau(beta));
            let al = impact::alpha_limit(v, beta, a_n, a_tau);
            if a_tau <= 5.0 / 7.0 {
                let al = al.expect("real root in the stick range");
                assert!((0.0..FRAC_PI_2).contains(&al), "{name} β={beta}: {al}");
            } else {
                assert!(
                    al.is_none_or(|a| a < 0.0),
                    "{name}: α_l < 0 or no root above 5/7"
                );
            }
        }
        let at_normal = impact::alpha_limit(v, FRAC_PI_2, m.a_n(v, FRAC_PI_2), m.a_tau(FRAC_PI_2));
        assert!(at_normal.unwrap().abs() < 1e-15);
    }
    assert_eq!(
        impact::alpha_of_kappa(-1.0, 200.0, 0.4, 0.6, 0.5),
        Err(AlphaError::Domain)
    );
}

#[test]
fn fig4_energy_restitution_limits() {
    // Steel, V1 = 200 m/s, ω1 = 0, r = 1e-4 m. At β = π/2: no tangential motion, no spin,
    // a_et = a_n² = exp(−0.2 · 200^0.61). Grazing: a_τ, a_n → 1 and ω2 → 0, so a_e → 1.
    let (m, n, r) = (Material::steel(), Vec2::new(0.0, 1.0), 1e-4);
    let c = collide(
        &ImpactModel::Tsirkunov,
        &m,
        arriving(n, 200.0, FRAC_PI_2, false),
        0.0,
        n,
        r,
    );
    let a_n = (-0.1 * 200f64.powf(0.61)).exp();
    assert!(rel_close(c.record.a_et, a_n * a_n, 1e-12, 1.0));
    assert!(c.record.a_er < 1e-20);
    let g = collide(
        &ImpactModel::Tsirkunov,
        &m,
        arriving(n, 200.0, 1e-6, false),
        0.0,
        n,
        r,
    );
    assert!((g.record.a_e - 1.0).abs() < 1e-5);
    for i in 1..=90 {
        let b = f64::to_radians(i as f64);
        let c = collide(
            &ImpactModel::Tsirkunov,
            &m,
            arriving(n, 200.0, b, false),
            0.0,
            n,
            r,
        );
        let rec = c.record;
        assert!(rec.a_e <= 1.0 && rec.a_er >= 0.0 && rec.a_et >= 0.0);
        assert!(rel_close(rec.a_e, rec.a_et + rec.a_er, 1e-15, 1.0));
    }
}

// ---------------------------------------------------------------- the paradox and the contact point

#[test]
fn contact_point_never_reverses_in_the_model_but_does_in_momentum_spin() {
    let (n, r) = (Vec2::new(0.0, 1.0), 5e-5);
    for (_, m) in materials() {
        let mut flagged = 0;
        for i in 1..=89 {
            let b = f64::to_radians(i as f64);
            let v = arriving(n, 150.0, b, false);
            let t = collide(&ImpactModel::Tsirkunov, &m, v, 0.0, n, r).record;
            // ω1 = 0: slip gives u_c2 = (7/2)(a_τ − 5/7) u1 > 0, stick gives u_c2 = 0.
            let uc2 = t.u2 + (t.omega_out * r); // s = +1 here (t = +x, n = +y)
            assert!(uc2 >= -1e-12 * t.u1, "β={i}°: u_c2 = {uc2}");
            assert!(!t.contact_reversed);
            let ms = collide(&ImpactModel::MomentumSpin, &m, v, 0.0, n, r).record;
            assert_eq!(ms.contact_reversed, ms.a_tau < 5.0 / 7.0, "β={i}°");
            let uc2 = ms.u2 + ms.omega_out * r;
            assert!(rel_close(
                uc2,
                3.5 * ms.u1 * (ms.a_tau - 5.0 / 7.0),
                1e-12,
                ms.u1
            ));
            flagged += ms.contact_reversed as usize;
        }
        assert!(
            flagged > 60,
            "most of the stick range reverses under momentum-spin"
        );
    }
}

// ---------------------------------------------------------------- symmetry

#[test]
fn mirror_symmetry_and_rotation_invariance() {
    let r = 5e-5;
    for model in all_models() {
        for (_, m) in materials() {
            for k in 0..24 {
                let th = 0.27 * k as f64;
                let n = Vec2::new(th.cos(), th.sin());
                let beta = 0.05 + 0.063 * k as f64;
                let v = arriving(n, 80.0 + 10.0 * k as f64, beta.min(FRAC_PI_2), k % 2 == 0);
                let w = (k as f64 - 11.5) * 2e5;
                let a = collide(&model, &m, v, w, n, r);
                // Mirror across the normal: the mirrored impact gives the mirrored result.
                let b = collide(&model, &m, mirror(v, n), -w, n, r);
                let scale = v.norm() + (w * r).abs();
                assert!(
                    (mirror(a.vel, n) - b.vel).norm() < 1e-12 * scale,
                    "{}",
                    model.name()
                );
                assert!((a.omega + b.omega).abs() * r < 1e-12 * scale);
                // Rotating the whole impact rotates the result and keeps the spin.
                let rot = nalgebra::Rotation2::new(0.9 + th);
                let c = collide(&model, &m, rot * v, w, rot * n, r);
                assert!((rot * a.vel - c.vel).norm() < 1e-12 * scale);
                assert!((a.omega - c.omega).abs() * r < 1e-12 * scale);
            }
        }
    }
}

#[test]
fn cli_convention_example_by_hand() {
    // Steel, 200 m/s at 90°: u1 = 0, so stick with z = 0, k = 2/7; ω1 = 1000 rad/s:
    // u2 = −(2/7) ω1 r, ω2 = (2/7) ω1, v2 = a_n · 200.
    let (n, r, w) = (Vec2::new(0.0, 1.0), 5e-5, 1000.0);
    let c = collide(
        &ImpactModel::Tsirkunov,
        &Material::steel(),
        Vec2::new(0.0, -200.0),
        w,
        n,
        r,
    );
    let a_n = (-0.1 * 200f64.powf(0.61)).exp();
    assert!(rel_close(c.vel.x, -2.0 / 7.0 * w * r, 1e-14, 1.0));
    assert!(rel_close(c.vel.y, a_n * 200.0, 1e-13, 1.0));
    assert!(rel_close(c.omega, 2.0 / 7.0 * w, 1e-14, 1.0));
}

// ---------------------------------------------------------------- energy

/// The stick regime cannot gain energy for any incoming spin iff its tangential quadratic form
/// `E1t − E2t = u1² + (2/5)W² − (7/5)(a_τ u1 − kW)²` (W = ω1 r, per unit mass, ×2) is positive
/// semi-definite, i.e. iff `D = 10 − 35k² − 14a_τ² ≥ 0` (its determinant ×25). At a_τ = 5/7,
/// k = 2/7 it is exactly 0 (rolling contact loses nothing). This checks D ≥ 0 over the whole stick
/// range of the three Table-1 materials for V1 from 1e-6 to 1e4 m/s, which is what makes the
/// energy property below hold for them.
#[test]
fn stick_regime_cannot_gain_energy_for_table1_materials() {
    for (name, m) in materials() {
        for &v in &[1e-6, 1.0, 30.0, 200.0, 1e4] {
            for i in 1..=2000 {
                let beta = FRAC_PI_2 * i as f64 / 2000.0;
                let (a_n, a_tau) = (m.a_n(v, beta), m.a_tau(beta));
                if a_tau > 5.0 / 7.0 {
                    continue;
                }
                let (sb, cb) = beta.sin_cos();
                let z = tsirkunov::limit_half_angle_tan(a_n, a_tau, sb, cb).unwrap();
                let k = tsirkunov::k_from_z(z);
                let d = 10.0 - 35.0 * k * k - 14.0 * a_tau * a_tau;
                assert!(d >= -1e-12, "{name} V1={v} β={beta}: D = {d}");
            }
        }
    }
}

/// The paper's formulas do gain energy for some *user* materials: a constant a_τ well below
/// 5/7 at near-grazing incidence gives a large α_l, k > √(2/7) and D < 0, and then a particle
/// with backspin leaves with more kinetic energy than it brought. The source is the torque
/// r f_n sin α of the normal force in eq. (5), which does work on the spin; the paper fixes α
/// from ω1 = 0 data only. Table-1 materials never get there (test above).
#[test]
fn documented_energy_gain_for_an_unphysical_user_material() {
    let m = Material {
        normal: NormalRestitution::Constant(0.5),
        tangential: TangentialRestitution::Constant(0.2),
    };
    let (n, r) = (Vec2::new(0.0, 1.0), 5e-5);
    let (v, beta) = (10.0, 0.05);
    let vel = arriving(n, v, beta, false);
    let w = -200.0 / r; // |ω1 r| = 20 V1, spin opposing the slip
    let c = collide(&ImpactModel::Tsirkunov, &m, vel, w, n, r);
    assert_eq!(c.record.regime, Regime::Stick);
    let (sb, cb) = beta.sin_cos();
    let k = tsirkunov::k_from_z(tsirkunov::limit_half_angle_tan(0.5, 0.2, sb, cb).unwrap());
    assert!(k * k > 2.0 / 7.0 && 10.0 - 35.0 * k * k - 14.0 * 0.04 < 0.0);
    let (e1, e2) = (energy(vel, w, r), energy(c.vel, c.omega, r));
    // By hand from the stick formulas: v2 = a_n|v1|, u2 = −r ω2 = a_τ u1 − kW.
    let (u1, v1, wr) = (v * beta.cos(), v * beta.sin(), w * r);
    let u2 = 0.2 * u1 - k * wr;
    let expect = ((0.5 * v1).powi(2) + 1.4 * u2 * u2) / (v * v + 0.4 * wr * wr);
    assert!(
        rel_close(e2 / e1, expect, 1e-12, 1.0),
        "{} vs {expect}",
        e2 / e1
    );
    assert!(e2 > 1.5 * e1, "E2/E1 = {}", e2 / e1);
    assert!(rel_close(c.record.a_e, expect, 1e-12, 1.0));
}

// ---------------------------------------------------------------- properties

fn any_model() -> impl Strategy<Value = ImpactModel> {
    prop_oneof![
        Just(ImpactModel::Tsirkunov),
        Just(ImpactModel::TsirkunovSimplified),
        (0.0..=1.0f64).prop_map(|e| ImpactModel::Classical { restitution: e }),
        Just(ImpactModel::RestitutionNoSpin),
        Just(ImpactModel::MomentumSpin),
        (0.0..=1.0f64, 0.0..2.0f64).prop_map(|(e, mu)| ImpactModel::HardSphere {
            restitution: e,
            friction: mu
        }),
    ]
}

fn any_beta() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-9..=FRAC_PI_2,
        1 => Just(FRAC_PI_2),
        1 => (-30.0..-6.0f64).prop_map(|e| 10f64.powf(e)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    #[test]
    fn every_impact_is_finite_leaves_the_wall_and_loses_energy(
        model in any_model(),
        mat in 0usize..3,
        log_v in -6.0..4.0f64,
        beta in any_beta(),
        spin_ratio in -20.0..20.0f64,
        log_r in -7.0..-2.0f64,
        theta in 0.0..std::f64::consts::TAU,
        flip in any::<bool>(),
    ) {
        let (v, r) = (10f64.powf(log_v), 10f64.powf(log_r));
        let m = materials()[mat].1;
        let n = Vec2::new(theta.cos(), theta.sin());
        let vel = arriving(n, v, beta, flip);
        let w = spin_ratio * v / r;
        let c = collide(&model, &m, vel, w, n, r);
        let rec = c.record;
        let all = [c.vel.x, c.vel.y, c.omega, rec.speed_in, rec.angle, rec.a_n, rec.a_tau,
                   rec.alpha_l, rec.u1, rec.v1, rec.u2, rec.v2, rec.a_et, rec.a_er, rec.a_e];
        prop_assert!(all.iter().all(|x| x.is_finite()), "{:?}", c);
        prop_assert!(rec.v2 >= 0.0);
        prop_assert!(c.vel.dot(&n) >= -1e-15 * c.vel.norm());
        prop_assert!((0.0..=1.0).contains(&rec.a_n));
        if !matches!(model, ImpactModel::HardSphere { .. }) {
            prop_assert!((0.0..=1.0).contains(&rec.a_tau));
        }
        if model != ImpactModel::MomentumSpin {
            let (e1, e2) = (energy(vel, w, r), energy(c.vel, c.omega, r));
            prop_assert!(e2 <= e1 * (1.0 + 1e-12), "{} E2/E1 = {}", model.name(), e2 / e1);
            prop_assert!(rec.a_e <= 1.0 + 1e-12);
        }
    }

    #[test]
    fn tsirkunov_contact_slip_keeps_its_sign(
        mat in 0usize..3,
        log_v in -6.0..4.0f64,
        beta in any_beta(),
        spin_ratio in -20.0..20.0f64,
        log_r in -7.0..-2.0f64,
    ) {
        // Slip: u_c2 = (7/2)(a_τ − 5/7) u_c1 (same sign, smaller); stick: u_c2 = 0.
        let (v, r) = (10f64.powf(log_v), 10f64.powf(log_r));
        let n = Vec2::new(0.0, 1.0);
        let w = spin_ratio * v / r;
        for model in [ImpactModel::Tsirkunov, ImpactModel::TsirkunovSimplified] {
            let rec = collide(&model, &materials()[mat].1, arriving(n, v, beta, false), w, n, r).record;
            let uc1 = rec.u1 + w * r;
            let uc2 = rec.u2 + rec.omega_out * r;
            let scale = v + (w * r).abs();
            prop_assert!(uc1 * uc2 >= -1e-12 * scale * scale);
            prop_assert!(uc2.abs() <= uc1.abs() + 1e-12 * scale);
        }
    }
}

// ---------------------------------------------------------------- the command line

fn ricochet(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_ricochet"))
        .args(args)
        .output()
        .expect("run ricochet")
}

#[test]
fn cli_impact_json_matches_the_library() {
    let out = ricochet(&[
        "impact",
        "--material",
        "copper",
        "--speed",
        "150",
        "--angle",
        "40",
        "--spin",
        "-3e5",
        "--radius",
        "1e-4",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "vx", "vy", "omega", "a_n", "a_tau", "regime", "alpha_l", "a_et", "a_er", "a_e",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    let b = 40f64.to_radians();
    let c = collide(
        &ImpactModel::Tsirkunov,
        &Material::copper(),
        Vec2::new(150.0 * b.cos(), -150.0 * b.sin()),
        -3e5,
        Vec2::new(0.0, 1.0),
        1e-4,
    );
    assert_eq!(v["vx"].as_f64().unwrap(), c.vel.x);
    assert_eq!(v["omega"].as_f64().unwrap(), c.omega);
    assert_eq!(v["regime"].as_str().unwrap(), "stick");
}

#[test]
fn cli_errors_name_the_option_or_the_row_and_column() {
    let out = ricochet(&["impact", "--speed", "10", "--angle", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--angle"));
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("in.csv");
    std::fs::write(
        &p,
        "material,model,speed,angle_deg,spin,radius\nsteel,tsirkunov,5,30,0,1e-4\nsteel,tsirkunov,5,30,0,-1\n",
    )
    .unwrap();
    let out = ricochet(&["impact", "--input", p.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("in.csv") && err.contains("row 2") && err.contains("'radius'"),
        "{err}"
    );
}

#[test]
fn cli_curves_write_a_labelled_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fig3.svg");
    let out = ricochet(&["curves", "--figure", "3", "--plot", svg.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("limiting angle α_l (rad)") && text.contains("lead"));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.starts_with("beta_deg,alpha_l_steel_rad,alpha_l_copper_rad,alpha_l_lead_rad"));
}
