//! The throughput workloads of `ricochet bench` and of the criterion benches (`benches/`):
//! whole runs of a scene through the run engine with no output files, and scene S4 — the
//! impact model alone on a fixed random draw of impacts.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

use crate::impact::{ImpactModel, Material, batch};
use crate::inject::Injector;
use crate::record::collect::CollectSpec;
use crate::record::summary::Summary;
use crate::run::{self, RunError, RunOptions, ThreadsError, thread_pool};
use crate::scene::Scene;
use crate::state::Vec2;
use crate::world::World;

/// One measured figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub scene: String,
    pub threads: usize,
    pub wall_s: f64,
    pub impacts: u64,
    pub steps: u64,
    pub particles: u64,
    /// Each MPI rank's share (runs on several ranks only).
    pub per_rank: Vec<crate::record::summary::RankTiming>,
}

impl Figure {
    /// The figure of a run of `scene` with `threads` threads that started at `started` and
    /// ended now with `summary`.
    fn of_run(scene: &str, threads: usize, started: Instant, summary: Summary) -> Self {
        Figure {
            scene: scene.to_string(),
            threads,
            wall_s: started.elapsed().as_secs_f64(),
            impacts: summary.impacts.total,
            steps: summary.steps,
            particles: summary.particles.injected,
            per_rank: summary.timing.per_rank,
        }
    }

    pub fn impacts_per_s(&self) -> f64 {
        self.impacts as f64 / self.wall_s.max(1e-12)
    }
    pub fn steps_per_s(&self) -> f64 {
        self.steps as f64 / self.wall_s.max(1e-12)
    }
    pub fn particles_per_s(&self) -> f64 {
        self.particles as f64 / self.wall_s.max(1e-12)
    }
}

/// The repeats of one measurement summarised: the run of median wall time, and the fastest and
/// slowest wall times (s).
#[derive(Clone, Debug, PartialEq)]
pub struct Repeated {
    pub median: Figure,
    pub fastest_s: f64,
    pub slowest_s: f64,
    pub runs: usize,
}

impl Repeated {
    /// The summary of `runs` (the same work measured again, at least one run): the median is a
    /// run itself, the one of median wall time — for an even count the slower of the two middle
    /// ones — so that its counts and its time belong together. `None` for no runs.
    pub fn of(mut runs: Vec<Figure>) -> Option<Self> {
        runs.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
        let n = runs.len();
        let (fastest_s, slowest_s) = (runs.first()?.wall_s, runs.last()?.wall_s);
        Some(Repeated {
            median: runs.swap_remove(n / 2),
            fastest_s,
            slowest_s,
            runs: n,
        })
    }
}

/// `scene` with every injector's count scaled so that there are about `n` particles in all
/// (each injector keeps at least one; CSV injectors keep their rows).
pub fn scale_particles(scene: &mut Scene, n: u64) {
    let total = scene.particle_count().max(1) as u64;
    for inj in &mut scene.injectors {
        if let Injector::Line { count, .. } | Injector::Point { count, .. } = inj {
            *count = ((*count as u64 * n) / total).max(1) as usize;
        }
    }
}

/// A whole run of `world` with `threads` threads, no output files.
pub fn run_world(world: &World, threads: usize, name: &str) -> Result<Figure, RunError> {
    let opts = RunOptions {
        threads,
        interrupt: Arc::new(AtomicBool::new(false)),
        chunk: 512,
        collect: CollectSpec {
            sampling: None,
            impacts: false,
            grid: None,
            cloud_dt: None,
            max_samples: CollectSpec::DEFAULT_MAX_SAMPLES,
        },
        scene_name: name.to_string(),
    };
    let started = Instant::now();
    let s = run::run(world, &opts, Vec::new(), &mut ())?;
    Ok(Figure::of_run(name, threads, started, s))
}

/// A whole run of `scene` with `threads` threads and all of its output files (written into
/// `out_dir`, which is created): the time from the world's build to the last file closed.
pub fn run_scene_with_outputs(
    scene: &Scene,
    threads: usize,
    out_dir: &std::path::Path,
) -> Result<Figure, RunError> {
    let started = Instant::now();
    let never = Arc::new(AtomicBool::new(false));
    let s = run::run_scene(scene, out_dir, threads, &mut (), never, None)?;
    Ok(Figure::of_run(&scene.name, threads, started, s))
}

/// One impact of the S4 draw.
#[derive(Clone, Copy, Debug)]
pub struct S4Impact {
    pub vel: Vec2,
    pub omega: f64,
    pub normal: Vec2,
}

/// Particle radius of scene S4 (m).
pub const S4_RADIUS: f64 = 50e-6;

/// `n` impacts of scene S4 from a fixed seed (Pcg64, 0x5eed_0004, as `benches/impacts.rs`):
/// V1 uniform in [1, 500] m/s, β uniform in (0, π/2], ω1 r/V1 uniform in [−1, 1], r = 50 µm, a
/// uniformly random wall orientation and tangential direction.
pub fn s4_draw(n: usize) -> Vec<S4Impact> {
    let mut rng = Pcg64::seed_from_u64(0x5eed_0004);
    (0..n)
        .map(|_| {
            let speed = rng.random_range(1.0..=500.0);
            let beta = std::f64::consts::FRAC_PI_2 * (1.0 - rng.random::<f64>());
            let spin_ratio: f64 = rng.random_range(-1.0..=1.0);
            let theta = rng.random_range(0.0..std::f64::consts::TAU);
            let flip = if rng.random::<bool>() { -1.0 } else { 1.0 };
            let normal = Vec2::new(theta.cos(), theta.sin());
            let t = Vec2::new(normal.y, -normal.x) * flip;
            let vel = t * (speed * beta.cos()) - normal * (speed * beta.sin());
            S4Impact {
                vel,
                omega: spin_ratio * speed / S4_RADIUS,
                normal,
            }
        })
        .collect()
}

/// The materials of S4, applied in turn: impact `i` of the draw hits material `i % 3`.
fn s4_materials() -> [Material; 3] {
    [Material::steel(), Material::copper(), Material::lead()]
}

/// What impact `im` of the S4 draw on `material` contributes to the checksum of
/// [`S4Throughput`] (m/s and 1 mixed: a number that changes when an output of the model
/// changes, nothing more). The scalar model: the tests' reference for the batch loop.
#[cfg(test)]
fn s4_term(model: &ImpactModel, material: &Material, im: &S4Impact) -> f64 {
    let c = crate::impact::collide(model, material, im.vel, im.omega, im.normal, S4_RADIUS);
    c.vel.x + c.vel.y + c.omega * S4_RADIUS + c.record.a_e
}

/// An S4 measurement and what it computed.
#[derive(Clone, Debug, PartialEq)]
pub struct S4Throughput {
    /// `impacts` counts the impact-model calls made.
    pub figure: Figure,
    /// The sum over every call of the rebound velocity's components, r·ω and a_e: it keeps the work from being optimised away, and
    /// tells that every impact was applied to its material once per repeat.
    pub checksum: f64,
}

/// Apply the `tsirkunov` model to every impact (materials steel, copper, lead in turn) on
/// `threads` threads, `repeat` times over.
pub fn s4_throughput(
    data: &[S4Impact],
    threads: usize,
    repeat: usize,
) -> Result<S4Throughput, ThreadsError> {
    let mats = s4_materials();
    let model = ImpactModel::Tsirkunov;
    let pool = thread_pool(threads)?;
    const CHUNK: usize = 1 << 15;
    // The batch entry applies the model to BLOCK impacts at a time (vector lanes where the
    // CPU has them); the columns are built before the clock starts.
    const BLOCK: usize = 512;
    let mut columns = batch::ImpactColumns::default();
    for (i, im) in data.iter().enumerate() {
        columns.push(im.vel, im.omega, im.normal, S4_RADIUS, (i % 3) as u8);
    }
    let started = Instant::now();
    let (mut checksum, mut calls) = (0.0, 0u64);
    for _ in 0..repeat {
        let (sum, n) = pool.install(|| {
            (0..data.len())
                .into_par_iter()
                .step_by(CHUNK)
                .map(|lo_chunk| {
                    let end = (lo_chunk + CHUNK).min(data.len());
                    let (mut a, mut n, mut out) = (0.0, 0u64, batch::Rebounds::default());
                    for lo in (lo_chunk..end).step_by(BLOCK) {
                        let hi = (lo + BLOCK).min(end);
                        batch::collide_batch(&model, &mats, columns.slice(lo..hi), &mut out);
                        n += out.a_e.len() as u64;
                        let terms = out.vel_x.iter().zip(&out.vel_y).zip(&out.omega);
                        for (((vx, vy), w), a_e) in terms.zip(&out.a_e) {
                            a += vx + vy + w * S4_RADIUS + a_e;
                        }
                    }
                    (a, n)
                })
                .reduce(|| (0.0, 0), |x, y| (x.0 + y.0, x.1 + y.1))
        });
        checksum += sum;
        calls += n;
    }
    let wall_s = started.elapsed().as_secs_f64();
    Ok(S4Throughput {
        figure: Figure {
            scene: "S4".into(),
            threads,
            wall_s,
            impacts: calls,
            steps: 0,
            particles: 0,
            per_rank: Vec::new(),
        },
        checksum: std::hint::black_box(checksum),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(wall_s: f64, impacts: u64) -> Figure {
        Figure {
            scene: "S3".into(),
            threads: 2,
            wall_s,
            impacts,
            steps: 0,
            particles: 0,
            per_rank: Vec::new(),
        }
    }

    /// The median of repeated runs is the run of median wall time, whatever the order the runs
    /// came in (for an even count the slower middle one), with the extremes beside it.
    #[test]
    fn the_median_of_repeats_is_the_run_of_median_time() {
        let odd = vec![
            figure(0.30, 3),
            figure(0.10, 1),
            figure(0.50, 5),
            figure(0.20, 2),
        ];
        let r = Repeated::of(odd[..3].to_vec()).unwrap();
        assert_eq!((r.median.impacts, r.runs), (3, 3));
        assert_eq!((r.fastest_s, r.slowest_s), (0.10, 0.50));
        let even = Repeated::of(odd).unwrap();
        assert_eq!((even.median.impacts, even.runs), (3, 4));
        assert_eq!((even.fastest_s, even.slowest_s), (0.10, 0.50));
        let one = Repeated::of(vec![figure(0.25, 7)]).unwrap();
        assert_eq!(
            (one.median.impacts, one.fastest_s, one.slowest_s),
            (7, 0.25, 0.25)
        );
        assert_eq!(Repeated::of(Vec::new()), None);
    }

    #[test]
    fn s4_draw_follows_the_spec_ranges() {
        for im in s4_draw(2000) {
            let speed = im.vel.norm();
            assert!((1.0 - 1e-9..=500.0 + 1e-9).contains(&speed));
            // moving into the wall: the normal component is negative, β ∈ (0, π/2]
            let vn = im.vel.dot(&im.normal);
            assert!(vn < 0.0);
            assert!((im.omega * S4_RADIUS).abs() <= speed * (1.0 + 1e-12));
        }
    }

    /// The parallel S4 loop applies every impact once per repeat, to the material of its place
    /// in the draw: its call count and checksum equal a plain sequential loop's (the checksum
    /// to rounding: the parallel sum adds in another order). 70 000 impacts span three of the
    /// loop's chunks, the last one partial.
    #[test]
    fn s4_throughput_applies_every_impact_once_per_repeat_to_its_material() {
        let data = s4_draw(70_000);
        let mats = s4_materials();
        let model = ImpactModel::Tsirkunov;
        let once: f64 = data
            .iter()
            .enumerate()
            .map(|(i, im)| s4_term(&model, &mats[i % 3], im))
            .sum();
        let r = s4_throughput(&data, 2, 3).unwrap();
        assert_eq!(r.figure.impacts, 3 * 70_000);
        let expected = 3.0 * once;
        assert!(
            (r.checksum - expected).abs() <= 1e-9 * expected.abs(),
            "checksum {} vs sequential {expected}",
            r.checksum
        );
    }
}
