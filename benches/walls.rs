//! Cost of `Walls::first_contact` for one typical step, against the number of cylinders in a
//! square bank (1 … 10 000 circles, R = 10 mm, pitch 50 mm).
//!
//! - `near`: a 100 µm particle at 200 m/s, a curved 1 µs step (0.2 mm) under a strong lateral
//!   acceleration, ending inside a cylinder: broad phase, sub-chord branch and bound, and root.
//! - `far`: the same step in the gap between four cylinders: broad phase only.
//!
//! Run: `cargo bench --bench walls`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ricochet::state::{Point2, Vec2};
use ricochet::walls::{BodyDef, ConstantAccelerationPath, Shape, Walls};
use std::hint::black_box;
use std::time::Duration;

const R: f64 = 0.01;
const PITCH: f64 = 0.05;

fn bank(n: usize) -> (Walls, Point2) {
    let side = (n as f64).sqrt().round() as usize;
    let defs: Vec<BodyDef> = (0..n)
        .map(|k| BodyDef {
            shape: Shape::Circle { radius: R },
            position: Point2::new((k % side) as f64 * PITCH, (k / side) as f64 * PITCH),
            rotation: 0.0,
        })
        .collect();
    let mid = side / 2;
    let centre = Point2::new(mid as f64 * PITCH, (mid.min((n - 1) / side)) as f64 * PITCH);
    (Walls::new(&defs).unwrap(), centre)
}

fn bench(c: &mut Criterion) {
    let radius = 5e-5;
    let tol = 1e-6 * radius;
    let mut g = c.benchmark_group("first_contact");
    g.sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for n in [1usize, 10, 100, 1000, 10_000] {
        let (walls, centre) = bank(n);
        // Starts 0.1 mm + r off the cylinder's upstream face, moving at 200 m/s into it.
        let near = ConstantAccelerationPath {
            start: centre + Vec2::new(-(R + radius + 1e-4), 0.0),
            velocity: Vec2::new(200.0, 0.0),
            acceleration: Vec2::new(0.0, 2e5),
            duration: 1e-6,
        };
        assert!(walls.first_contact(&near, radius, tol).is_some());
        let far = ConstantAccelerationPath {
            start: centre + Vec2::new(0.5 * PITCH, 0.5 * PITCH),
            ..near
        };
        assert!(walls.first_contact(&far, radius, tol).is_none());
        g.bench_with_input(BenchmarkId::new("near", n), &near, |b, p| {
            b.iter(|| walls.first_contact(black_box(p), radius, tol))
        });
        g.bench_with_input(BenchmarkId::new("far", n), &far, |b, p| {
            b.iter(|| walls.first_contact(black_box(p), radius, tol))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
