//! Throughput of whole runs: impacts per second of wall-clock time for the reference scenes S3
//! (`configs/channel.toml`) and S2 (`configs/cylinder.toml`), on 1 and 2 threads, with the
//! effects the scene files name (S2/S3: Schiller–Naumann drag, Oesterlé–Bui Dinh Magnus lift,
//! Dennis spin torque, tsirkunov impacts), no output files. Also particle-steps per second.
//!
//! `cargo bench --bench throughput`

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use ricochet::record::collect::CollectSpec;
use ricochet::run::{Progress, RunOptions, run};
use ricochet::scene::{self, Injector, Scene};
use ricochet::world::World;

/// The scene with every injector's count scaled to `n` particles in all.
fn scene_with(path: &str, n: usize) -> Scene {
    let mut s = scene::load(Path::new(path)).expect("shipped scene loads");
    let total: usize = s
        .injectors
        .iter()
        .map(|i| match i {
            Injector::Line { count, .. } | Injector::Point { count, .. } => *count,
            Injector::Csv { rows, .. } => rows.len(),
        })
        .sum();
    for inj in &mut s.injectors {
        if let Injector::Line { count, .. } | Injector::Point { count, .. } = inj {
            *count = ((*count * n) / total).max(1);
        }
    }
    s
}

fn options(threads: usize) -> RunOptions {
    RunOptions {
        threads,
        progress: Progress::Quiet,
        interrupt: Arc::new(AtomicBool::new(false)),
        chunk: 512,
        collect: CollectSpec { sampling: None, impacts: false, grid: None },
        scene_name: "bench".into(),
    }
}

fn bench_scene(c: &mut Criterion, name: &str, path: &str, n: usize) {
    let world = World::build(&scene_with(path, n)).expect("world builds");
    let probe = run(&world, &options(1), Vec::new()).expect("run");
    let mut g = c.benchmark_group(format!("{name}_impacts"));
    g.sample_size(10);
    g.throughput(Throughput::Elements(probe.impacts.total));
    for threads in [1, 2] {
        g.bench_with_input(BenchmarkId::from_parameter(format!("{threads}_threads")), &threads, |b, &t| {
            b.iter(|| run(&world, &options(t), Vec::new()).expect("run").impacts.total)
        });
    }
    g.finish();
    let mut g = c.benchmark_group(format!("{name}_steps"));
    g.sample_size(10);
    g.throughput(Throughput::Elements(probe.steps));
    g.bench_function("1_thread", |b| b.iter(|| run(&world, &options(1), Vec::new()).expect("run").steps));
    g.finish();
}

fn throughput(c: &mut Criterion) {
    bench_scene(c, "S3_channel", "configs/channel.toml", 2000);
    bench_scene(c, "S2_cylinder", "configs/cylinder.toml", 2000);
}

criterion_group!(benches, throughput);
criterion_main!(benches);
