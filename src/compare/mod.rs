//! Two scenes on the same particles: what rotation after recoil changes in the particle flow.
//!
//! [`compare`] runs scene A and scene B over identical injections (checked: same injectors,
//! seed, particles, and particle by particle the same initial state), and measures in each:
//!
//! - the concentration n/n∞ of the incident population, the reflected population (after ≥ 1
//!   impact) and their sum on a grid ([`field`]; normalisation documented there);
//! - per reflected particle, exactly from the integrator's dense output ([`path`]): the smallest
//!   x reached after the first impact and the first crossing of the station x = x_c;
//! - the table of quantities that separate the cases ([`table`]).
//!
//! ## Reference geometry
//!
//! Body 0 of scene A is the reference body. From its bounding box: the leading edge x_le (its
//! smallest x), the length scale R (half its height: the radius of a circle), the axis y_c and
//! the crossing station x_c (the centre of the box). For S2: x_le = −R, x_c = 0, y_c = 0.
//! A body 0 with no height (a flat wall, e.g. a channel wall) gives them from the box of all
//! the scene's bodies instead: for the channel of `configs/channel_erosion.toml` R is the half
//! gap (5 mm), y_c its axis, x_le the walls' start and x_c their middle. If that box has no
//! height either (one flat plate), R is half its width.
//!
//! ## Definitions of the table
//!
//! - second-hit share: particles with ≥ 2 impacts / particles with ≥ 1 impact.
//! - upstream reach of a reflected particle: x_le − (smallest centre x after its first impact),
//!   in m and in R; positive when it went upstream of the leading edge. Over all particles that
//!   hit.
//! - crossing: |y − y_c| at the first crossing of x = x_c after the first impact, over the
//!   reflected particles that cross it before leaving the domain.
//! - peak in front: the largest total n/n∞ over the grid cells whose centre has x < x_c (ties
//!   to [`field::PEAK_TIE_REL`]: the cell with the largest y).
//! - reflected-layer width ([`field::layer_width`]): on the stagnation line, the band
//!   |y − y_c| ≤ 0.25 R, the band-averaged reflected n/n∞ per grid column upstream of x_le;
//!   from its peak column walk upstream to where it falls below 5 % of that peak; the width is
//!   the distance from x_le to that point.
//!
//! The result does not depend on the number of threads: every particle has its own random
//! stream and every sum is merged in particle order.

pub mod error;
pub mod field;
pub mod output;
pub mod path;
pub mod reference;
pub mod stats;
pub mod table;
pub mod toml_terms;

use std::convert::Infallible;
use std::ops::Range;

use serde::Serialize;

use crate::inject::Injector;
use crate::inject::ParticleInit;
use crate::record::Sampling;
use crate::record::collect::{CollectSpec, Collector, GridSpec, ParticleResult};
use crate::record::concentration::{ConcentrationGrid, Normalisation};
use crate::record::summary::Summary;
use crate::record::walls::WallMap;
use crate::run::{Execution, MapFailure, map_job, thread_pool};
use crate::scene::Scene;
use crate::world::World;
pub use error::CompareError;
use field::{Fields, Layer, Peak};
use path::{PathObserver, ReflectedPath};
pub use reference::Reference;
use reference::reference_of;
use stats::Distribution;

/// Options of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// Multiply the particle count of every injector by this (≥ 1), in both scenes.
    pub particles_scale: u32,
    /// Concentration grid; default: scene A's `[output.concentration]` grid, else the domain
    /// with [`GridSpec::DEFAULT_NX`] columns and square cells (as a scene's default grid).
    pub grid: Option<GridSpec>,
    /// Trajectories kept per scene for the pictures (every k-th particle).
    pub max_trajectories: usize,
    /// Half-width of the stagnation-line band of the layer width, in units of R.
    pub band_half_width: f64,
    /// Particles per chunk, the unit of work of a thread and of an MPI rank (≥ 1; the results
    /// do not depend on it).
    pub chunk: usize,
    /// Fraction of the peak at which the reflected layer ends.
    pub layer_threshold: f64,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            threads: 1,
            particles_scale: 1,
            grid: None,
            max_trajectories: 160,
            band_half_width: 0.25,
            chunk: 512,
            layer_threshold: 0.05,
        }
    }
}

/// A trajectory for the pictures: particle id and (x, y, ω) per point.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub id: u64,
    pub points: Vec<(f64, f64, f64)>,
}

/// The quantities that separate the cases, for one scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Particles injected, hitting a body at least once, at least twice.
    pub particles: u64,
    pub hit: u64,
    pub hit_twice: u64,
    /// hit_twice / hit.
    pub second_hit_share: Option<f64>,
    /// Impacts per particle that hit.
    pub mean_impacts_per_hit: Option<f64>,
    /// x_le − min x after the first impact (m), over particles that hit.
    pub upstream_reach_m: Distribution,
    /// |y − y_c| at the first crossing of x = x_c after the first impact (m).
    pub crossing_abs_y_m: Distribution,
    /// Largest total n/n∞ over cells with centre x < x_c.
    pub peak_front: Option<Peak>,
    /// Reflected-layer width on the stagnation line.
    pub layer: Option<Layer>,
    /// Spin |ω| (rad/s) and speed (m/s) just after the first impact, over particles that hit.
    pub first_rebound_abs_omega: Distribution,
    pub first_rebound_speed: Distribution,
}

/// One scene's results.
#[derive(Clone, Debug)]
pub struct Case {
    pub scene_name: String,
    pub impact_model: String,
    pub summary: Summary,
    pub metrics: Metrics,
    pub fields: Fields,
    pub tracks: Vec<Track>,
    /// Contact points of all impacts (at most 200 000) (m).
    pub impact_points: Vec<(f64, f64)>,
    /// Per-particle reflected-path metrics, in particle order.
    pub paths: Vec<ReflectedPath>,
    /// The wear of the walls per `[erosion]` model of the scene (empty without one).
    pub erosion: Vec<WallErosion>,
}

/// What one erosion model gives on all the walls of a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WallErosion {
    /// The model's name in the scene file (`dnv`, `oka`, …).
    pub model: String,
    /// Wall mass eroded per second and metre of span, summed over every element
    /// (Σ rate × element length), kg/(s·m).
    pub total: f64,
    /// The largest erosion rate of any wall element, kg/(m²·s).
    pub peak: f64,
    /// Position of every element's middle along the outlines (m; the bodies one after the
    /// other, in file order) and its erosion rate (kg/(m²·s)), for the picture.
    #[serde(skip)]
    pub along: Vec<f64>,
    #[serde(skip)]
    pub rate: Vec<f64>,
}

impl WallErosion {
    /// Every model of `map`, with its total and peak over the elements.
    fn of(map: &WallMap) -> Vec<Self> {
        let mut along = Vec::new();
        let mut s = 0.0;
        for l in map.element_lengths() {
            along.push(s + 0.5 * l);
            s += l;
        }
        (0..map.models().len())
            .map(|m| {
                let rate = map.erosion_rate(m);
                let total = rate
                    .iter()
                    .zip(map.element_lengths())
                    .map(|(r, l)| r * l)
                    .sum();
                Self {
                    model: map.models()[m].name().to_string(),
                    total,
                    peak: rate.iter().copied().fold(0.0, f64::max),
                    along: along.clone(),
                    rate,
                }
            })
            .collect()
    }
}

/// The first impact of the same particles in A and B, compared (over particles that hit in
/// both). When the incident paths are the same (same carrier and effects, spin-free or equal
/// injection), this isolates the impact models: same input, different output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FirstImpactDifference {
    pub count: usize,
    /// Mean and max of |ω_A − ω_B| just after the first impact (rad/s).
    pub mean_abs_domega: Option<f64>,
    pub max_abs_domega: Option<f64>,
    /// Mean |ω_A − ω_B| / mean |ω_A| (1).
    pub relative_domega: Option<f64>,
    /// Mean and max of |v_A − v_B| just after the first impact (m/s).
    pub mean_abs_dv: Option<f64>,
    pub max_abs_dv: Option<f64>,
}

impl FirstImpactDifference {
    fn of(a: &[ReflectedPath], b: &[ReflectedPath]) -> Self {
        let (mut n, mut sw, mut mw, mut swa, mut sv, mut mv) =
            (0usize, 0.0, 0.0f64, 0.0, 0.0, 0.0f64);
        for (pa, pb) in a.iter().zip(b) {
            if let (Some(fa), Some(fb)) = (pa.first_impact, pb.first_impact) {
                let dw = (fa.omega_out - fb.omega_out).abs();
                let dv = (fa.vel_out - fb.vel_out).norm();
                n += 1;
                sw += dw;
                mw = mw.max(dw);
                swa += fa.omega_out.abs();
                sv += dv;
                mv = mv.max(dv);
            }
        }
        if n == 0 {
            return Self::default();
        }
        let k = n as f64;
        Self {
            count: n,
            mean_abs_domega: Some(sw / k),
            max_abs_domega: Some(mw),
            relative_domega: (swa > 0.0).then(|| sw / swa),
            mean_abs_dv: Some(sv / k),
            max_abs_dv: Some(mv),
        }
    }
}

/// The comparison of two scenes.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub a: Case,
    pub b: Case,
    pub reference: Reference,
    pub grid: GridSpec,
    /// What the concentration values mean.
    pub normalisation: &'static str,
    /// Particles per scene.
    pub particles: u64,
    pub particles_scale: u32,
    /// Outlines of the bodies of scene A, for pictures (m).
    pub bodies: Vec<Vec<(f64, f64)>>,
    /// The domain of scene A (m).
    pub domain: ((f64, f64), (f64, f64)),
    /// Per grid cell: 1 if its centre lies inside a body of scene A
    /// ([`crate::record::files::inside_body_mask`]).
    pub inside_body: Vec<u8>,
    /// The same particles' first impacts in A and B.
    pub first_impact_difference: FirstImpactDifference,
    /// The scene files' texts and paths (A, B), for provenance.
    pub scene_text: (String, String),
    pub scene_paths: (String, String),
}

impl Comparison {
    /// A − B of the incident, reflected and total fields.
    pub fn difference(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let d = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a - b).collect::<Vec<f64>>();
        (
            d(&self.a.fields.incident, &self.b.fields.incident),
            d(&self.a.fields.reflected, &self.b.fields.reflected),
            d(&self.a.fields.total(), &self.b.fields.total()),
        )
    }

    /// The table of [`table::rows`].
    pub fn table(&self) -> Vec<table::Row> {
        table::rows(self)
    }
}

/// `scene` with the particle count of every line and point injector multiplied by `k`.
/// CSV injectors cannot be scaled (`k` must then be 1).
pub fn scale_particles(scene: &Scene, k: u32) -> Result<Scene, CompareError> {
    if k == 0 {
        return Err(CompareError::ZeroScale);
    }
    let mut s = scene.clone();
    if k == 1 {
        return Ok(s);
    }
    for (i, inj) in s.injectors.iter_mut().enumerate() {
        match inj {
            Injector::Line { count, .. } | Injector::Point { count, .. } => {
                *count = count
                    .checked_mul(k as usize)
                    .ok_or(CompareError::ScaleOverflow {
                        index: i,
                        count: *count,
                        factor: k,
                    })?;
            }
            Injector::Csv { path, .. } => {
                return Err(CompareError::CsvScaled {
                    scene: scene.source.path.clone(),
                    index: i,
                    csv: path.clone(),
                    factor: k,
                });
            }
        }
    }
    Ok(s)
}

/// What differs between the injections of `a` and `b` (empty if they agree). Compares seed,
/// injectors and particle properties, then every initial state (a `velocity = "gas"` injector
/// takes the velocity of each scene's carrier).
pub fn injection_differences(a: &Scene, wa: &World, b: &Scene, wb: &World) -> Vec<String> {
    let mut out = Vec::new();
    if a.seed != b.seed {
        out.push(format!("seed: {} in A, {} in B", a.seed, b.seed));
    }
    if a.injectors.len() != b.injectors.len() {
        out.push(format!(
            "injectors: {} in A, {} in B",
            a.injectors.len(),
            b.injectors.len()
        ));
    } else {
        for (k, (ia, ib)) in a.injectors.iter().zip(&b.injectors).enumerate() {
            if ia != ib {
                out.push(format!(
                    "injectors[{k}]: {} in A, {} in B",
                    toml_terms::injector(ia),
                    toml_terms::injector(ib)
                ));
            }
        }
    }
    let (pa, pb) = (&a.particles, &b.particles);
    if pa.density != pb.density {
        out.push(format!(
            "particles.density: {} in A, {} in B (kg/m³)",
            pa.density, pb.density
        ));
    }
    if pa.diameter != pb.diameter {
        out.push(format!(
            "particles.diameter: {} in A, {} in B",
            toml_terms::diameter(&pa.diameter),
            toml_terms::diameter(&pb.diameter)
        ));
    }
    if pa.initial_spin != pb.initial_spin {
        out.push(format!(
            "particles.initial_spin: {} in A, {} in B (rad/s)",
            pa.initial_spin, pb.initial_spin
        ));
    }
    if out.is_empty() {
        let n = wa.injection.len();
        for id in 0..n {
            let (ia, ib) = (
                wa.injection.particle(id, &*wa.carrier),
                wb.injection.particle(id, &*wb.carrier),
            );
            if ia != ib {
                out.push(format!(
                    "particle {id} starts at {} m with velocity {} m/s in A, at {} m with {} m/s in B (an injector with velocity = \"gas\" takes each scene's carrier: the carriers differ at the injection points)",
                    toml_terms::xy(ia.state.pos.x, ia.state.pos.y),
                    toml_terms::xy(ia.state.vel.x, ia.state.vel.y),
                    toml_terms::xy(ib.state.pos.x, ib.state.pos.y),
                    toml_terms::xy(ib.state.vel.x, ib.state.vel.y)
                ));
                break;
            }
        }
    }
    out
}

/// Run `a` and `b` on the same particles and measure both. See the module doc for what is
/// measured and how.
pub fn compare(a: &Scene, b: &Scene, opts: &CompareOptions) -> Result<Comparison, CompareError> {
    let a = scale_particles(a, opts.particles_scale)?;
    let b = scale_particles(b, opts.particles_scale)?;
    let wa = World::build(&a)?;
    let wb = World::build(&b)?;
    let diffs = injection_differences(&a, &wa, &b, &wb);
    if !diffs.is_empty() {
        return Err(CompareError::DifferentInjection(diffs));
    }
    let reference = reference_of(&wa, &a)?;
    let grid = opts.grid.unwrap_or_else(|| default_grid(&a));
    if !(grid.nx > 0 && grid.ny > 0 && grid.max.x > grid.min.x && grid.max.y > grid.min.y) {
        return Err(CompareError::EmptyGrid(grid));
    }
    let n = wa.injection.len();
    let inits: Vec<ParticleInit> = (0..n)
        .map(|id| wa.injection.particle(id, &*wa.carrier))
        .collect();
    if Normalisation::for_injectors(&a.injectors) != Normalisation::Upstream {
        return Err(CompareError::NotLineInjection);
    }
    let pool = thread_pool(opts.threads)?;
    let stride = n.div_ceil(opts.max_trajectories.max(1) as u64).max(1);
    let setup = CaseSetup {
        grid,
        reference,
        injectors: &a.injectors,
        stride,
        opts,
    };
    let ca = run_case(&a, &wa, &inits, &pool, &setup)?;
    let cb = run_case(&b, &wb, &inits, &pool, &setup)?;
    let bodies = (0..wa.walls.len())
        .map(|i| {
            wa.walls
                .body_outline(i, 180)
                .into_iter()
                .map(|p| (p.x, p.y))
                .collect()
        })
        .collect();
    let first_impact_difference = FirstImpactDifference::of(&ca.paths, &cb.paths);
    Ok(Comparison {
        scene_text: (a.source.text.clone(), b.source.text.clone()),
        scene_paths: (
            a.source.path.display().to_string(),
            b.source.path.display().to_string(),
        ),
        first_impact_difference,
        a: ca,
        b: cb,
        reference,
        grid,
        normalisation: Normalisation::Upstream.describe(),
        particles: n,
        particles_scale: opts.particles_scale,
        bodies,
        inside_body: crate::record::files::inside_body_mask(&grid, &wa.walls),
        domain: (
            (wa.domain.min.x, wa.domain.min.y),
            (wa.domain.max.x, wa.domain.max.y),
        ),
    })
}

/// Scene `scene`'s concentration grid, else the default grid of a scene over its domain.
fn default_grid(scene: &Scene) -> GridSpec {
    match &scene.output.concentration {
        Some(c) => c.grid,
        None => GridSpec::covering(scene.domain.min, scene.domain.max, None, None),
    }
}

struct CaseSetup<'a> {
    grid: GridSpec,
    reference: Reference,
    injectors: &'a [Injector],
    stride: u64,
    opts: &'a CompareOptions,
}

const MAX_IMPACT_POINTS: usize = 200_000;

/// What a case gathers from its particles, in particle order.
struct Gathered {
    summary: Summary,
    concentration: ConcentrationGrid,
    tracks: Vec<Track>,
    impact_points: Vec<(f64, f64)>,
    paths: Vec<ReflectedPath>,
    /// The wall map, for a scene with `[erosion]` and a mass flow on every injector.
    walls: Option<WallMap>,
    /// Over the particles that hit: their impacts, upstream reach, crossing |y − y_c|, spin
    /// and speed after the first impact.
    impacts_of_hit: u64,
    reach: Vec<f64>,
    crossing: Vec<f64>,
    omega: Vec<f64>,
    speed: Vec<f64>,
}

impl Gathered {
    fn new(scene: &Scene, particles: usize, s: &CaseSetup<'_>) -> Self {
        Self {
            summary: Summary::new(&scene.name, particles as u64, s.opts.threads),
            concentration: ConcentrationGrid::new(s.grid, s.injectors),
            tracks: Vec::new(),
            impact_points: Vec::new(),
            paths: Vec::with_capacity(particles),
            walls: scene
                .erosion
                .as_ref()
                .map(|_| WallMap::new(scene, &scene.output.walls.clone().unwrap_or_default())),
            impacts_of_hit: 0,
            reach: Vec::new(),
            crossing: Vec::new(),
            omega: Vec::new(),
            speed: Vec::new(),
        }
    }

    /// The next particle's result and reflected path.
    fn add(&mut self, world: &World, r: &Reference, res: ParticleResult, p: ReflectedPath) {
        self.summary.add(world, &res);
        self.concentration.add(&res);
        if let Some(w) = &mut self.walls {
            w.add(&res);
        }
        for e in &res.impacts {
            if self.impact_points.len() < MAX_IMPACT_POINTS {
                self.impact_points.push((e.point.x, e.point.y));
            }
        }
        if !res.samples.is_empty() {
            self.tracks.push(Track {
                id: res.init.id,
                points: res
                    .samples
                    .iter()
                    .map(|q| (q.state.pos.x, q.state.pos.y, q.state.omega))
                    .collect(),
            });
        }
        if let Some(fi) = p.first_impact {
            self.impacts_of_hit += u64::from(res.outcome.impacts);
            if let Some(xm) = p.x_min {
                self.reach.push(r.leading_edge_x - xm);
            }
            if let Some(c) = p.crossing {
                self.crossing.push((c.y - r.axis_y).abs());
            }
            self.omega.push(fi.omega_out.abs());
            self.speed.push(fi.speed_out);
        }
        self.paths.push(p);
    }

    /// The case's metrics, fields and pictures' data.
    fn into_case(self, scene: &Scene, s: &CaseSetup<'_>) -> Case {
        let r = s.reference;
        let summary = self.summary;
        let hit = summary.particles.hit;
        let hit_twice = summary.impacts.particles_with_repeat_impacts;
        let ratio = |a: f64, b: u64| (b > 0).then(|| a / b as f64);
        let fields = Fields::from_grid(&self.concentration);
        let total = fields.total();
        let metrics = Metrics {
            particles: summary.particles.injected,
            hit,
            hit_twice,
            second_hit_share: ratio(hit_twice as f64, hit),
            mean_impacts_per_hit: ratio(self.impacts_of_hit as f64, hit),
            upstream_reach_m: Distribution::of(&self.reach),
            crossing_abs_y_m: Distribution::of(&self.crossing),
            peak_front: field::peak_upstream(&fields, &total, r.station_x),
            layer: field::layer_width(
                &fields,
                r.leading_edge_x,
                r.axis_y,
                s.opts.band_half_width * r.length,
                s.opts.layer_threshold,
            ),
            first_rebound_abs_omega: Distribution::of(&self.omega),
            first_rebound_speed: Distribution::of(&self.speed),
        };
        let impact_model = scene
            .bodies
            .first()
            .map_or_else(|| "none".to_string(), |b| b.model.name().to_string());
        Case {
            scene_name: scene.name.clone(),
            impact_model,
            summary,
            metrics,
            fields,
            tracks: self.tracks,
            impact_points: self.impact_points,
            paths: self.paths,
            erosion: self.walls.as_ref().map_or_else(Vec::new, WallErosion::of),
        }
    }
}

/// Track `inits` in `world` with the collector (trajectories of every `stride`-th particle,
/// impacts, the grid) and the path metrics, and measure the case. Under an MPI job of several
/// ranks the particles are shared out over the ranks ([`map_job`], as `run` does) and only
/// rank 0's case holds them (the other ranks' cases are empty: they write nothing).
fn run_case(
    scene: &Scene,
    world: &World,
    inits: &[ParticleInit],
    pool: &rayon::ThreadPool,
    s: &CaseSetup<'_>,
) -> Result<Case, CompareError> {
    let started = std::time::Instant::now();
    let r = s.reference;
    // Pictures: sample every 1/20 of the time the free stream takes to cross R.
    let u_ref = inits
        .iter()
        .map(|p| p.state.vel.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let picture_dt = r.length / (20.0 * u_ref);
    let observer = |init: &ParticleInit| {
        let keep = init.id.is_multiple_of(s.stride);
        let spec = CollectSpec {
            sampling: keep.then_some(Sampling::EveryDt(picture_dt)),
            impacts: true,
            grid: Some(s.grid),
            cloud_dt: None,
            max_samples: CollectSpec::DEFAULT_MAX_SAMPLES,
        };
        (Collector::new(spec), PathObserver::new(r.station_x))
    };
    let mut gathered = Gathered::new(scene, inits.len(), s);
    let mut sink = |_: Range<u64>, results: Vec<(ParticleResult, ReflectedPath)>| {
        for (res, p) in results {
            gathered.add(world, &r, res, p);
        }
        Ok::<(), Infallible>(())
    };
    let exec = Execution::uninterrupted(pool);
    let per_rank = match map_job(world, inits, s.opts.chunk, exec, observer, &mut sink) {
        Ok((_, per_rank)) => per_rank,
        Err(MapFailure::Sink(never)) => match never {},
        Err(MapFailure::Run(e)) => return Err(Box::new(e).into()),
    };
    gathered
        .summary
        .set_wall_time(started.elapsed().as_secs_f64());
    gathered.summary.ranks = crate::run::job_ranks();
    gathered.summary.timing.per_rank = per_rank;
    Ok(gathered.into_case(scene, s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Uniform gas at 10 m/s, no body in the way of the grid: particles injected with the gas
    /// velocity fly straight at U, so n/n∞ = 1 behind the injection line, inside the band it
    /// covers, and 0 outside it.
    pub(super) fn uniform_scene(count: usize) -> Scene {
        let text = format!(
            r#"
[gas]
density = 1.2
viscosity = 1.8e-5
[carrier]
kind = "uniform"
velocity = [10.0, 0.0]
[domain]
min = [0.0, -0.2]
max = [1.0, 0.2]
[[bodies]]
shape = "circle"
radius = 0.01
position = [0.9, 0.15]
material = "steel"
[particles]
density = 2500.0
diameter = 1e-5
[[injectors]]
kind = "line"
start = [0.01, -0.05]
end = [0.01, 0.05]
count = {count}
velocity = "gas"
[effects]
drag = "stokes"
[integrator]
method = "dopri5"
max_step = 1e-3
[limits]
max_time = 1.0
"#
        );
        crate::scene::parse(&text, Path::new("uniform.toml")).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn uniform_flow_gives_unit_concentration() {
        let s = uniform_scene(100);
        // Cells 0.01 m square over x ∈ [0.2, 0.6], y ∈ [−0.1, 0.1]: the band |y| < 0.05 holds
        // 10 particle lines per row of cells.
        let grid = GridSpec {
            nx: 40,
            ny: 20,
            min: crate::state::Point2::new(0.2, -0.1),
            max: crate::state::Point2::new(0.6, 0.1),
        };
        let c = compare(
            &s,
            &s,
            &CompareOptions {
                grid: Some(grid),
                ..Default::default()
            },
        )
        .unwrap();
        let f = &c.a.fields;
        let (mut inside, mut cells) = (0.0, 0);
        for iy in 0..20 {
            for ix in 0..40 {
                let (_, y) = f.centre(ix, iy);
                let v = f.incident[iy * 40 + ix];
                if y.abs() < 0.05 {
                    // The collector's residence is exact for the path: every cell.
                    assert!((v - 1.0).abs() < 1e-9, "cell ({ix}, {iy}): n/n∞ = {v}");
                    inside += v;
                    cells += 1;
                } else {
                    assert_eq!(v, 0.0, "cell ({ix}, {iy}) outside the band");
                }
                assert_eq!(f.reflected[iy * 40 + ix], 0.0);
            }
        }
        let mean = inside / cells as f64;
        assert!((mean - 1.0).abs() < 1e-9, "mean n/n∞ = {mean}");
    }

    #[test]
    fn different_injection_is_refused_with_what_differs() {
        let a = uniform_scene(100);
        let mut b = uniform_scene(100);
        b.seed = 7;
        if let Injector::Line { count, .. } = &mut b.injectors[0] {
            *count = 50;
        }
        match compare(&a, &b, &CompareOptions::default()) {
            Err(CompareError::DifferentInjection(d)) => {
                assert!(
                    d.iter().any(|m| m.starts_with("seed: 0 in A, 7 in B")),
                    "{d:?}"
                );
                assert!(
                    d.iter().any(|m| m.starts_with("injectors[0]")
                        && m.contains("count = 100")
                        && m.contains("count = 50")
                        && !m.contains("Even")),
                    "{d:?}"
                );
            }
            other => panic!("expected DifferentInjection, got {other:?}"),
        }
    }

    #[test]
    fn scaling_multiplies_line_counts() {
        let s = scale_particles(&uniform_scene(100), 3).unwrap();
        assert_eq!(s.particle_count(), 300);
        assert!(scale_particles(&s, 0).is_err());
    }
}
