//! Per-step cost of the composed right-hand side: one `Integrator::advance` (RK4, fixed step
//! 1 µs) along a scene-S2 trajectory (potential flow past R = 0.05 m at 200 m/s, d = 100 µm
//! electrocorundum in air), for growing sets of effects.
//!
//! Run: `cargo bench --bench effects`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Bencher, Criterion, criterion_group, criterion_main};
use ricochet::carrier::PotentialCylinder;
use ricochet::integrate::{Integrator, IntegratorKind, Rhs};
use ricochet::physics::{DragLaw, DynamicsVisitor, Effects, LiftLaw, TorqueLaw, with_dynamics};
use ricochet::state::{ParticleProps, Point2, StateVec, Vec2};

struct Stepping<'b, 'c> {
    b: &'b mut Bencher<'c>,
    y0: StateVec,
}

impl DynamicsVisitor for Stepping<'_, '_> {
    type Output = ();
    fn visit<R: Rhs>(self, rhs: &R) {
        let mut it = Integrator::new(IntegratorKind::Rk4 { step: 1e-6 });
        let (mut t, mut y) = (0.0, self.y0);
        self.b.iter(|| {
            if t > 1e-3 {
                // back to the start every 1000 steps (x from −5R to ≈ −1.2R)
                it.restart();
                t = 0.0;
                y = self.y0;
            }
            let s = it.advance(rhs, t, &y, 1e9).expect("step");
            t = s.t1;
            y = s.y1;
            black_box(&y);
        });
    }
}

fn bench(c: &mut Criterion) {
    let r = 0.05;
    let field = PotentialCylinder::new(Point2::origin(), r, Vec2::new(200.0, 0.0), 1.2, 1.8e-5);
    let p = ParticleProps {
        diameter: 1e-4,
        density: 3950.0,
    };
    let x0 = Point2::new(-5.0 * r, 0.3 * r);
    let u0 = field.velocity(&x0);
    // a spin as after an impact, so that lift and torque do real work
    let y0 = StateVec::new(x0.x, x0.y, u0.x, u0.y, 1e5);
    let e = |drag, lift, torque, saffman, gravity| Effects {
        drag,
        lift,
        torque,
        saffman,
        gravity,
    };
    let cases = [
        (
            "drag stokes",
            e(DragLaw::Stokes, LiftLaw::None, TorqueLaw::None, false, None),
        ),
        (
            "drag schiller-naumann",
            e(
                DragLaw::SchillerNaumann,
                LiftLaw::None,
                TorqueLaw::None,
                false,
                None,
            ),
        ),
        (
            "+ magnus oesterle-bui-dinh",
            e(
                DragLaw::SchillerNaumann,
                LiftLaw::OesterleBuiDinh,
                TorqueLaw::None,
                false,
                None,
            ),
        ),
        (
            "+ torque dennis",
            e(
                DragLaw::SchillerNaumann,
                LiftLaw::OesterleBuiDinh,
                TorqueLaw::Dennis,
                false,
                None,
            ),
        ),
        (
            "all (+ saffman, gravity)",
            e(
                DragLaw::SchillerNaumann,
                LiftLaw::OesterleBuiDinh,
                TorqueLaw::Dennis,
                true,
                Some(Vec2::new(0.0, -9.81)),
            ),
        ),
    ];
    let mut g = c.benchmark_group("rk4 step, S2");
    for (name, effects) in cases {
        g.bench_function(name, |b| {
            with_dynamics(&effects, &field, p, Stepping { b, y0 })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2)).sample_size(30);
    targets = bench
}
criterion_main!(benches);
