//! Per-particle collection of what recorders need: trajectory samples, impacts, and
//! concentration contributions. One [`Collector`] runs inside the tracker (on a worker thread);
//! its [`ParticleResult`] is merged in particle order on the main thread, so the output does not
//! depend on the number of threads.

use super::residence::{self, CellPath};
use super::spec::Sampling;
use crate::inject::ParticleInit;
use crate::show::Num;
use crate::state::{ParticleState, Point2};
use crate::track::{Fate, Finish, ImpactEvent, Observer, Outcome, Segment};

/// One point of a recorded trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub state: ParticleState,
    /// Impacts so far (the point after an impact counts it).
    pub impacts: u32,
}

/// The state of a particle at the cloud time t = k·Δt (see [`CollectSpec::cloud_dt`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudSample {
    /// Index k of the cloud time.
    pub k: u64,
    pub sample: Sample,
}

/// A regular grid over a box, for concentration accumulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridSpec {
    pub nx: usize,
    pub ny: usize,
    pub min: Point2,
    pub max: Point2,
}

impl GridSpec {
    /// Columns of a concentration grid that names neither `nx` nor `ny`.
    pub const DEFAULT_NX: usize = 200;
    /// Most cells a concentration grid may have (`nx × ny`), checked when the scene is read.
    pub const MAX_CELLS: usize = 4_000_000;
    /// Bytes per cell the run holds at most for a concentration grid: the accumulators (48)
    /// and, while the file is written, the fields of three populations (≈ 170).
    pub const BYTES_PER_CELL: usize = 220;

    /// The grid over [min, max] (`min < max` in both coordinates) with `nx` columns and `ny`
    /// rows where given; a count not given keeps the cells near square (rounded, within
    /// [1, 10⁶]); neither given: [`GridSpec::DEFAULT_NX`] columns.
    pub fn covering(min: Point2, max: Point2, nx: Option<usize>, ny: Option<usize>) -> Self {
        let size = max - min;
        let square = |n: usize, ratio: f64| ((n as f64 * ratio).round()).clamp(1.0, 1e6) as usize;
        let (nx, ny) = match (nx, ny) {
            (Some(nx), Some(ny)) => (nx, ny),
            (Some(nx), None) => (nx, square(nx, size.y / size.x)),
            (None, Some(ny)) => (square(ny, size.x / size.y), ny),
            (None, None) => (Self::DEFAULT_NX, square(Self::DEFAULT_NX, size.y / size.x)),
        };
        Self { nx, ny, min, max }
    }

    /// Cell size (m).
    pub fn spacing(&self) -> (f64, f64) {
        (
            (self.max.x - self.min.x) / self.nx as f64,
            (self.max.y - self.min.y) / self.ny as f64,
        )
    }

    /// Centre of cell (ix, iy) (m).
    pub fn centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        let (dx, dy) = self.spacing();
        (
            self.min.x + (ix as f64 + 0.5) * dx,
            self.min.y + (iy as f64 + 0.5) * dy,
        )
    }
}

impl std::fmt::Display for GridSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} × {} cells over x in [{}, {}], y in [{}, {}] m",
            self.nx,
            self.ny,
            Num(self.min.x),
            Num(self.max.x),
            Num(self.min.y),
            Num(self.max.y)
        )
    }
}

/// Residence of one particle in one grid cell during one sub-interval: time weight (s) and
/// time-weighted velocity (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residence {
    pub cell: u32,
    /// 0: incident (no impact yet), 1: reflected (after ≥ 1 impact).
    pub population: u8,
    pub dt: f64,
    pub vx_dt: f64,
    pub vy_dt: f64,
}

/// What one particle leaves behind.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleResult {
    pub init: ParticleInit,
    pub outcome: Outcome,
    pub samples: Vec<Sample>,
    pub impacts: Vec<ImpactEvent>,
    pub residence: Vec<Residence>,
    /// Impacts per body, `(body index, count)`, counted whether or not `impacts` are kept.
    pub impacts_by_body: Vec<(usize, u32)>,
    /// The particle at every cloud time while it was in flight, in time order.
    pub cloud: Vec<CloudSample>,
    /// The trajectory reached [`CollectSpec::max_samples`] and was thinned on the fly (every
    /// other sample between the kept points dropped, the sampling interval doubled).
    pub thinned: bool,
}

/// What to collect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollectSpec {
    /// Trajectory sampling, if trajectories are recorded.
    pub sampling: Option<Sampling>,
    /// Whether impacts are kept.
    pub impacts: bool,
    /// Concentration grid, if any.
    pub grid: Option<GridSpec>,
    /// Time between particle clouds (s), if clouds are recorded: the particle's state is kept
    /// at every t = k·Δt from its release to its end (inclusive), from the dense output.
    pub cloud_dt: Option<f64>,
    /// Trajectory samples kept per particle at most (≥ 2), not counting the injection point,
    /// both sides of every impact and the end point (always kept); past it the trajectory is
    /// thinned ([`ParticleResult::thinned`]).
    pub max_samples: usize,
}

impl CollectSpec {
    /// Default of [`CollectSpec::max_samples`] (`max_points` of `[output.trajectories]`): at
    /// 56 bytes a sample, about 0.6 MB per particle in flight.
    pub const DEFAULT_MAX_SAMPLES: usize = 10_000;

    /// Nothing collected (the tracker's outcome only).
    pub const NOTHING: CollectSpec = CollectSpec {
        sampling: None,
        impacts: false,
        grid: None,
        cloud_dt: None,
        max_samples: Self::DEFAULT_MAX_SAMPLES,
    };
}

/// Residence entries of one particle past which equal (cell, population) entries are merged
/// ([`Collector`] keeps at most about twice the number of distinct cells it visited, or this).
const RESIDENCE_COMPACT_AT: usize = 1 << 16;

/// Residence entries reserved for each particle when a grid is recorded.
const RESIDENCE_START: usize = 256;

/// The observer that fills a [`ParticleResult`].
pub struct Collector {
    spec: CollectSpec,
    init: Option<ParticleInit>,
    samples: Vec<Sample>,
    /// Per sample: always kept by thinning (injection, impact points).
    pinned: Vec<bool>,
    /// Samples that thinning may drop.
    unpinned: usize,
    impacts: Vec<ImpactEvent>,
    residence: Vec<Residence>,
    /// Residence length at which the list is next compacted.
    compact_at: usize,
    impacts_by_body: Vec<(usize, u32)>,
    cloud: Vec<CloudSample>,
    /// Index of the next cloud time to sample.
    next_cloud_k: u64,
    steps_since_sample: u32,
    next_sample_t: f64,
    impacts_seen: u32,
    /// Sampling interval multiplier (doubles at each thinning).
    stride: u32,
    thinned: bool,
    /// Path evaluations spent on the residence of the current particle.
    residence_evaluations: u64,
}

impl Collector {
    pub fn new(spec: CollectSpec) -> Self {
        Self {
            spec,
            init: None,
            samples: Vec::new(),
            pinned: Vec::new(),
            unpinned: 0,
            impacts: Vec::new(),
            residence: Vec::new(),
            compact_at: RESIDENCE_COMPACT_AT,
            impacts_by_body: Vec::new(),
            cloud: Vec::new(),
            next_cloud_k: 0,
            steps_since_sample: 0,
            next_sample_t: 0.0,
            impacts_seen: 0,
            stride: 1,
            thinned: false,
            residence_evaluations: 0,
        }
    }

    /// Path-polynomial evaluations spent on the concentration residence of the particle so far
    /// (the cost of the bookkeeping: it follows the cells crossed, not the grid's extent).
    pub fn residence_evaluations(&self) -> u64 {
        self.residence_evaluations
    }

    /// A sample that thinning may drop; thins first when the cap is reached.
    fn push_sample(&mut self, state: ParticleState, impacts: u32) {
        if self.unpinned >= self.spec.max_samples.max(2) {
            self.thin();
        }
        self.samples.push(Sample { state, impacts });
        self.pinned.push(false);
        self.unpinned += 1;
    }

    /// A sample always kept (injection, both sides of an impact, the end).
    fn push_pinned(&mut self, state: ParticleState, impacts: u32) {
        self.samples.push(Sample { state, impacts });
        self.pinned.push(true);
    }

    /// Drop every other unpinned sample (the first of each pair is kept) and double the
    /// sampling interval, so the kept samples stay about evenly spaced.
    fn thin(&mut self) {
        let mut ordinal = 0usize;
        let mut kept = 0usize;
        for k in 0..self.samples.len() {
            let keep = self.pinned[k] || {
                ordinal += 1;
                ordinal % 2 == 1
            };
            if keep {
                self.samples[kept] = self.samples[k];
                self.pinned[kept] = self.pinned[k];
                kept += 1;
            }
        }
        self.samples.truncate(kept);
        self.pinned.truncate(kept);
        self.unpinned = ordinal.div_ceil(2);
        self.stride = self.stride.saturating_mul(2);
        self.thinned = true;
    }

    /// Add `w` of time and `vdt` of velocity-weighted time (m) in `cell` for `population`,
    /// merged with the previous entry when it is the same cell; past [`Collector::compact_at`]
    /// entries the list is merged by cell, so it stays within about twice the cells visited.
    #[inline]
    fn push_residence(&mut self, cell: u32, population: u8, w: f64, vdt: [f64; 2]) {
        match self.residence.last_mut() {
            Some(r) if r.cell == cell && r.population == population => {
                r.dt += w;
                r.vx_dt += vdt[0];
                r.vy_dt += vdt[1];
            }
            _ => {
                if self.residence.len() >= self.compact_at {
                    compact_residence(&mut self.residence);
                    self.compact_at = RESIDENCE_COMPACT_AT.max(2 * self.residence.len());
                }
                self.residence.push(Residence {
                    cell,
                    population,
                    dt: w,
                    vx_dt: vdt[0],
                    vy_dt: vdt[1],
                })
            }
        }
    }

    /// The particle's state at every cloud time inside the segment, from its dense output.
    fn sample_cloud(&mut self, seg: &Segment<'_>) {
        let Some(dt) = self.spec.cloud_dt else { return };
        let (t0, t_end) = (seg.step.t0, seg.t_end());
        loop {
            let t = self.next_cloud_k as f64 * dt;
            if t > t_end {
                return;
            }
            let theta = ((t - t0) / seg.step.h()).clamp(0.0, 1.0);
            let state = ParticleState::from_vec(t, &seg.step.at(theta));
            self.cloud.push(CloudSample {
                k: self.next_cloud_k,
                sample: Sample {
                    state,
                    impacts: seg.impacts_before,
                },
            });
            self.next_cloud_k += 1;
        }
    }

    /// Residence of the segment's path in the grid cells, exact for the step's dense output
    /// ([`residence::walk`]): each piece of the path inside one cell leaves its time h·Δθ and
    /// its displacement, which is ∫ v dt over the piece. The cost follows the cells crossed.
    fn accumulate(&mut self, seg: &Segment<'_>) {
        let Some(grid) = self.spec.grid else { return };
        let step = seg.step;
        let h = step.h();
        let duration = seg.theta_end * h;
        // A NaN duration is refused too.
        if duration <= 0.0 || duration.is_nan() {
            return;
        }
        let (dx, dy) = grid.spacing();
        let path = CellPath::of(&step.path_polynomial(), [grid.min.x, grid.min.y], dx, dy);
        let population = u8::from(seg.impacts_before > 0);
        let nx = grid.nx;
        let evaluations = residence::walk(&path, seg.theta_end, nx, grid.ny, |p| {
            let cell = (p.iy * nx + p.ix) as u32;
            let moved = [(p.to[0] - p.from[0]) * dx, (p.to[1] - p.from[1]) * dy];
            self.push_residence(cell, population, h * (p.t1 - p.t0), moved);
        });
        self.residence_evaluations += evaluations;
    }
}

/// Index of the first cloud time k·`dt` at or after `t` (the release time, ≥ 0).
pub fn first_cloud_index(t: f64, dt: f64) -> u64 {
    let k = (t / dt).ceil().max(0.0);
    // ceil of a quotient that rounded up past an exact multiple: step back if k − 1 still fits.
    let k = k as u64;
    if k > 0 && (k - 1) as f64 * dt >= t {
        k - 1
    } else {
        k
    }
}

/// Merge the entries of equal (population, cell), in a stable order (so the sums do not depend
/// on anything but the particle's path).
fn compact_residence(residence: &mut Vec<Residence>) {
    residence.sort_by_key(|r| (r.population, r.cell));
    residence.dedup_by(|r, kept| {
        let same = r.cell == kept.cell && r.population == kept.population;
        if same {
            kept.dt += r.dt;
            kept.vx_dt += r.vx_dt;
            kept.vy_dt += r.vy_dt;
        }
        same
    });
}

impl Finish for Collector {
    type Output = ParticleResult;
    /// The result of the particle just tracked.
    fn finish(self, outcome: Outcome) -> ParticleResult {
        ParticleResult {
            init: self
                .init
                .expect("start() is called before the result is taken"),
            outcome,
            samples: self.samples,
            impacts: self.impacts,
            residence: self.residence,
            impacts_by_body: self.impacts_by_body,
            cloud: self.cloud,
            thinned: self.thinned,
        }
    }
}

impl Observer for Collector {
    fn start(&mut self, init: &ParticleInit) {
        self.init = Some(*init);
        self.samples.clear();
        self.pinned.clear();
        self.unpinned = 0;
        self.impacts.clear();
        self.residence.clear();
        if self.spec.grid.is_some() {
            // A particle crossing the grid leaves hundreds of entries: grown from empty, the
            // list was reallocated 7 times per particle on S2.
            self.residence.reserve(RESIDENCE_START);
        }
        self.compact_at = RESIDENCE_COMPACT_AT;
        self.impacts_by_body.clear();
        self.cloud.clear();
        if let Some(dt) = self.spec.cloud_dt {
            self.next_cloud_k = first_cloud_index(init.state.t, dt);
        }
        self.steps_since_sample = 0;
        self.impacts_seen = 0;
        self.stride = 1;
        self.thinned = false;
        self.residence_evaluations = 0;
        if let Some(Sampling::EveryDt(dt)) = self.spec.sampling {
            self.next_sample_t = init.state.t + dt;
        }
        if self.spec.sampling.is_some() {
            self.push_pinned(init.state, 0);
        }
    }

    fn segment(&mut self, seg: &Segment<'_>) {
        self.accumulate(seg);
        self.sample_cloud(seg);
        match self.spec.sampling {
            None | Some(Sampling::ImpactsOnly) => {}
            Some(Sampling::EverySteps(n)) => {
                // Only whole steps count; the piece before an impact or exit ends at a sample anyway.
                if seg.theta_end >= 1.0 {
                    self.steps_since_sample += 1;
                    if self.steps_since_sample >= n.saturating_mul(self.stride) {
                        self.steps_since_sample = 0;
                        let s = ParticleState::from_vec(seg.step.t1, &seg.step.y1);
                        self.push_sample(s, seg.impacts_before);
                    }
                }
            }
            Some(Sampling::EveryDt(dt)) => {
                let t_end = seg.t_end();
                while self.next_sample_t <= t_end {
                    let theta = (self.next_sample_t - seg.step.t0) / seg.step.h();
                    let s = ParticleState::from_vec(
                        self.next_sample_t,
                        &seg.step.at(theta.clamp(0.0, 1.0)),
                    );
                    self.push_sample(s, seg.impacts_before);
                    self.next_sample_t += dt * f64::from(self.stride);
                }
            }
        }
    }

    fn impact(&mut self, event: &ImpactEvent, before: &ParticleState, after: &ParticleState) {
        match self
            .impacts_by_body
            .iter_mut()
            .find(|(b, _)| *b == event.body)
        {
            Some((_, n)) => *n += 1,
            None => self.impacts_by_body.push((event.body, 1)),
        }
        if self.spec.impacts {
            self.impacts.push(*event);
        }
        let n = self.impacts_seen;
        self.impacts_seen += 1;
        if self.spec.sampling.is_some() {
            self.push_pinned(*before, n);
            self.push_pinned(*after, n + 1);
        }
    }

    fn end(&mut self, _fate: Fate, last: &ParticleState) {
        if self.spec.sampling.is_some() {
            let n = self.samples.last().map_or(0, |s| s.impacts);
            if self.samples.last().map(|s| s.state) != Some(*last) {
                self.push_pinned(*last, n);
            }
        }
    }
}
