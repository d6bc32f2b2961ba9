//! Per-particle collection of what recorders need: trajectory samples, impacts, and
//! concentration contributions. One [`Collector`] runs inside the tracker (on a worker thread);
//! its [`ParticleResult`] is merged in particle order on the main thread, so the output does not
//! depend on the number of threads.

use super::spec::Sampling;
use crate::inject::ParticleInit;
use crate::show::Num;
use crate::state::{ParticleState, Point2};
use crate::track::{Fate, Finish, ImpactEvent, Observer, Outcome, Segment};
use crate::walls::path::chord_deviation_bound;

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

/// Sub-chord ranges at most this long are walked one by one, longer ones are first tested
/// against the grid box as a whole.
const LINEAR_RANGE: usize = 8;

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
    /// Dense-output evaluations spent on the residence of the current particle.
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

    /// Dense-output evaluations spent on the concentration residence of the particle so far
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

    /// Add `w` of time (and velocity-weighted time) in `cell` for `population`, merged with the
    /// previous entry when it is the same cell; past [`Collector::compact_at`] entries the list
    /// is merged by cell, so it stays within about twice the cells visited.
    fn push_residence(&mut self, cell: u32, population: u8, w: f64, vx: f64, vy: f64) {
        match self.residence.last_mut() {
            Some(r) if r.cell == cell && r.population == population => {
                r.dt += w;
                r.vx_dt += vx * w;
                r.vy_dt += vy * w;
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
                    vx_dt: vx * w,
                    vy_dt: vy * w,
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

    /// Residence of the segment's path in the grid cells. The path is followed through its
    /// dense output in sub-chords of at most half a cell, and each sub-chord is split exactly at
    /// the cell faces it crosses (a 2-D DDA walk), its time shared in proportion to length: the
    /// residence of the polyline is exact, so evenly spaced particles leave no sampling stripes.
    /// Runs of sub-chords whose path provably stays outside the grid are skipped as a whole
    /// ([`Collector::deposit_range`]), so the cost follows the cells crossed, not the grid's
    /// fineness away from it.
    fn accumulate(&mut self, seg: &Segment<'_>) {
        let Some(grid) = self.spec.grid else { return };
        let step = seg.step;
        let duration = seg.theta_end * step.h();
        if duration <= 0.0 {
            return;
        }
        let (dx, dy) = grid.spacing();
        let h_cell = 0.5 * dx.min(dy);
        let y0 = step.kinematics_at(0.0);
        let y1 = step.kinematics_at(seg.theta_end);
        let speed = (y0[2].hypot(y0[3])).max(y1[2].hypot(y1[3]));
        let n = ((speed * duration / h_cell).ceil() as usize).clamp(1, 100_000);
        let walk = ChordWalk {
            grid,
            cells: Cells::of(&grid),
            step,
            theta_end: seg.theta_end,
            n,
            dt: duration / n as f64,
            population: u8::from(seg.impacts_before > 0),
            evaluations: std::cell::Cell::new(3),
        };
        let yn = step.kinematics_at(walk.theta(n));
        self.deposit_range(&walk, 0, n, &y0, &yn);
        self.residence_evaluations += walk.evaluations.get();
    }

    /// Deposit sub-chords `k0..k1` of `walk` (`a`, `b`: the path at their ends), in order:
    /// one by one when few or when the path's box lies inside the grid; not at all when it lies
    /// outside (they would deposit nothing); else split in two.
    fn deposit_range(
        &mut self,
        walk: &ChordWalk<'_>,
        k0: usize,
        k1: usize,
        a: &[f64; 4],
        b: &[f64; 4],
    ) {
        let linear = k1 - k0 <= LINEAR_RANGE
            || match walk.path_box(k0, k1, a, b) {
                Some(bx) if bx.outside(&walk.grid) => return,
                Some(bx) => bx.inside(&walk.grid),
                None => true, // non-finite: the chords themselves drop it
            };
        if linear {
            self.deposit_run(walk, k0, k1, a, b);
            return;
        }
        let km = k0 + (k1 - k0) / 2;
        let m = walk.point(km);
        self.deposit_range(walk, k0, km, a, &m);
        self.deposit_range(walk, km, k1, &m, b);
    }

    /// Deposit sub-chords `k0..k1` of `walk` one by one (`a`, `b`: the path at their ends).
    /// The points and their cell coordinates are worked out a block at a time before the
    /// cells are walked: the same arithmetic as chord by chord, but the divisions of a block
    /// no longer wait on one another nor on the walk's branches.
    fn deposit_run(
        &mut self,
        walk: &ChordWalk<'_>,
        k0: usize,
        k1: usize,
        a: &[f64; 4],
        b: &[f64; 4],
    ) {
        const BLOCK: usize = 8;
        let cells = &walk.cells;
        let mut pts = [[0.0f64; 4]; BLOCK + 1];
        let mut start = [(0.0f64, 0.0f64); BLOCK];
        let mut delta = [(0.0f64, 0.0f64); BLOCK];
        pts[0] = *a;
        let mut k = k0;
        while k < k1 {
            let m = (k1 - k).min(BLOCK);
            for (j, p) in pts.iter_mut().enumerate().take(m + 1).skip(1) {
                *p = if k + j == k1 { *b } else { walk.point(k + j) };
            }
            for j in 0..m {
                start[j] = cells.scaled(&pts[j]);
                delta[j] = cells.scaled_delta(&pts[j], &pts[j + 1]);
            }
            for j in 0..m {
                let (p, q) = (&pts[j], &pts[j + 1]);
                self.walk_chord(cells, p, q, start[j], delta[j], walk.dt, walk.population);
            }
            pts[0] = pts[m];
            k += m;
        }
    }

    /// Share `dt` of the chord from `a` to `b` (each `[x, y, v_x, v_y]`) among the cells it
    /// crosses, in proportion to the length inside each (velocity interpolated linearly).
    #[cfg(test)]
    fn deposit_chord(&mut self, grid: &Cells, a: &[f64; 4], b: &[f64; 4], dt: f64, population: u8) {
        let start = grid.scaled(a);
        let delta = grid.scaled_delta(a, b);
        self.walk_chord(grid, a, b, start, delta, dt, population);
    }

    /// [`Collector::deposit_chord`] with the chord's start and extent already in cell units
    /// (`start` = [`Cells::scaled`] of `a`, `delta` = [`Cells::scaled_delta`] from `a` to `b`).
    #[allow(clippy::too_many_arguments)]
    fn walk_chord(
        &mut self,
        grid: &Cells,
        a: &[f64; 4],
        b: &[f64; 4],
        (ax, ay): (f64, f64),
        (ddx, ddy): (f64, f64),
        dt: f64,
        population: u8,
    ) {
        if !(ax.is_finite() && ay.is_finite() && ddx.is_finite() && ddy.is_finite()) {
            return;
        }
        let (mut ix, mut iy) = (floor_i64(ax), floor_i64(ay));
        // Parameter of the next vertical / horizontal cell face; the parameter per cell is
        // only needed once the chord crosses a face (most sub-chords cross none).
        let face = |start: f64, d: f64, i: i64| -> f64 {
            if d > 0.0 {
                ((i + 1) as f64 - start) / d
            } else if d < 0.0 {
                (i as f64 - start) / d
            } else {
                f64::INFINITY
            }
        };
        let per_cell = |d: f64| -> f64 {
            if d > 0.0 {
                1.0 / d
            } else if d < 0.0 {
                -1.0 / d
            } else {
                f64::INFINITY
            }
        };
        let mut next_x = face(ax, ddx, ix);
        let mut next_y = face(ay, ddy, iy);
        let (nx, ny) = (grid.nx as i64, grid.ny as i64);
        // As unsigned, a negative index is past the end: one comparison per axis.
        let inside = |ix: i64, iy: i64| (ix as u64) < nx as u64 && (iy as u64) < ny as u64;
        // The face parameters are never NaN (finite over finite non-zero, or +∞), so the
        // smaller of two is one comparison (the sign of a zero does not matter below).
        let min = |p: f64, q: f64| if q < p { q } else { p };
        let s1 = min(min(next_x, next_y), 1.0);
        if s1 > 0.0 && inside(ix, iy) {
            self.deposit_piece(grid, a, b, dt, population, (0.0, s1), (ix, iy));
        }
        if s1 >= 1.0 {
            return;
        }
        let (step_x, step_y) = (per_cell(ddx), per_cell(ddy));
        let mut s0 = s1;
        // A chord of at most half a cell crosses at most three cells; the bound guards
        // against pathological input.
        for _ in 1..16 {
            if next_x <= next_y {
                ix += if ddx > 0.0 { 1 } else { -1 };
                next_x += step_x;
            } else {
                iy += if ddy > 0.0 { 1 } else { -1 };
                next_y += step_y;
            }
            let s1 = min(min(next_x, next_y), 1.0);
            if s1 > s0 && inside(ix, iy) {
                self.deposit_piece(grid, a, b, dt, population, (s0, s1), (ix, iy));
            }
            if s1 >= 1.0 {
                break;
            }
            s0 = s1;
        }
    }

    /// The part `s ∈ [s0, s1]` of the chord from `a` to `b` (time `dt` in all) in cell
    /// `(ix, iy)` of `grid`: its share of the time, with the velocity at its middle.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn deposit_piece(
        &mut self,
        grid: &Cells,
        a: &[f64; 4],
        b: &[f64; 4],
        dt: f64,
        population: u8,
        (s0, s1): (f64, f64),
        (ix, iy): (i64, i64),
    ) {
        let w = dt * (s1 - s0);
        let sm = 0.5 * (s0 + s1);
        let (vx, vy) = (a[2] + (b[2] - a[2]) * sm, a[3] + (b[3] - a[3]) * sm);
        let cell = (iy as usize * grid.nx + ix as usize) as u32;
        self.push_residence(cell, population, w, vx, vy);
    }
}

/// A grid's cells as the chord walk needs them: [`GridSpec`] with its spacing worked out once.
struct Cells {
    nx: usize,
    ny: usize,
    min: Point2,
    dx: f64,
    dy: f64,
}

impl Cells {
    /// Position of `p` (`[x, y, ..]`) in cell units from the grid's corner.
    #[inline]
    fn scaled(&self, p: &[f64; 4]) -> (f64, f64) {
        ((p[0] - self.min.x) / self.dx, (p[1] - self.min.y) / self.dy)
    }

    /// The step from `a` to `b` in cell units.
    #[inline]
    fn scaled_delta(&self, a: &[f64; 4], b: &[f64; 4]) -> (f64, f64) {
        ((b[0] - a[0]) / self.dx, (b[1] - a[1]) / self.dy)
    }

    fn of(grid: &GridSpec) -> Self {
        let (dx, dy) = grid.spacing();
        Self {
            nx: grid.nx,
            ny: grid.ny,
            min: grid.min,
            dx,
            dy,
        }
    }
}

/// ⌊x⌋ of a finite `x` as an integer, saturated at ±2⁶³ (equal to `x.floor() as i64`, without
/// the call to libm's `floor` where the target lacks a rounding instruction).
#[inline]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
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

/// The `n` sub-chords of one segment, θ_k = θ_end·k/n of its step.
struct ChordWalk<'a> {
    grid: GridSpec,
    cells: Cells,
    step: &'a crate::integrate::Step,
    theta_end: f64,
    n: usize,
    dt: f64,
    population: u8,
    /// Dense-output evaluations so far.
    evaluations: std::cell::Cell<u64>,
}

/// An axis-aligned box (m).
struct PathBox {
    min: Point2,
    max: Point2,
}

impl PathBox {
    fn outside(&self, g: &GridSpec) -> bool {
        self.max.x < g.min.x || self.min.x > g.max.x || self.max.y < g.min.y || self.min.y > g.max.y
    }
    fn inside(&self, g: &GridSpec) -> bool {
        self.min.x > g.min.x && self.max.x < g.max.x && self.min.y > g.min.y && self.max.y < g.max.y
    }
}

impl ChordWalk<'_> {
    fn theta(&self, k: usize) -> f64 {
        // k ≤ n ≤ 100 000 (`accumulate` clamps n): from u32 each conversion is one instruction
        // instead of the unsigned 64-bit sequence, and exact either way (the same value).
        debug_assert!(self.n <= u32::MAX as usize);
        self.theta_end * f64::from(k as u32) / f64::from(self.n as u32)
    }

    fn point(&self, k: usize) -> [f64; 4] {
        self.evaluations.set(self.evaluations.get() + 1);
        self.step.kinematics_at(self.theta(k))
    }

    /// A box holding the path over θ ∈ [θ_k0, θ_k1] (and so every sub-chord between): the
    /// chord from `a` to `b` widened by twice [`chord_deviation_bound`] (one more dense-output
    /// evaluation, at the middle); `None` when not finite.
    fn path_box(&self, k0: usize, k1: usize, a: &[f64; 4], b: &[f64; 4]) -> Option<PathBox> {
        let (t0, t1) = (self.theta(k0), self.theta(k1));
        self.evaluations.set(self.evaluations.get() + 1);
        let m = self.step.kinematics_at(0.5 * (t0 + t1));
        let hs = self.step.h();
        let (pa, pb) = (Point2::new(a[0], a[1]), Point2::new(b[0], b[1]));
        let dev = 2.0
            * chord_deviation_bound(
                t1 - t0,
                &pa,
                &pb,
                &(crate::state::Vec2::new(a[2], a[3]) * hs),
                &(crate::state::Vec2::new(b[2], b[3]) * hs),
                &Point2::new(m[0], m[1]),
            );
        let bx = PathBox {
            min: Point2::new(pa.x.min(pb.x) - dev, pa.y.min(pb.y) - dev),
            max: Point2::new(pa.x.max(pb.x) + dev, pa.y.max(pb.y) + dev),
        };
        let finite = [bx.min.x, bx.min.y, bx.max.x, bx.max.y]
            .iter()
            .all(|v| v.is_finite());
        finite.then_some(bx)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> GridSpec {
        GridSpec {
            nx: 4,
            ny: 4,
            min: Point2::new(0.0, 0.0),
            max: Point2::new(4.0, 4.0),
        }
    }

    #[test]
    fn a_chord_shares_its_time_among_the_cells_by_length() {
        let mut c = Collector::new(CollectSpec {
            grid: Some(grid()),
            cloud_dt: None,
            ..CollectSpec::NOTHING
        });
        // From (0.5, 0.5) to (2.5, 1.5): crosses x = 1 at s = 1/4, y = 1 at s = 1/2, x = 2 at 3/4.
        c.deposit_chord(
            &Cells::of(&grid()),
            &[0.5, 0.5, 2.0, 1.0],
            &[2.5, 1.5, 2.0, 1.0],
            8.0,
            0,
        );
        let got: Vec<(u32, f64)> = c.residence.iter().map(|r| (r.cell, r.dt)).collect();
        assert_eq!(got, vec![(0, 2.0), (1, 2.0), (5, 2.0), (6, 2.0)]);
        assert!(
            c.residence
                .iter()
                .all(|r| (r.vx_dt - 2.0 * r.dt).abs() < 1e-12 && (r.vy_dt - r.dt).abs() < 1e-12)
        );
    }

    #[test]
    fn the_parts_of_a_chord_outside_the_grid_are_dropped() {
        let mut c = Collector::new(CollectSpec {
            grid: Some(grid()),
            cloud_dt: None,
            ..CollectSpec::NOTHING
        });
        // From x = -1 to x = 1 along y = 0.5: half the chord is outside.
        c.deposit_chord(
            &Cells::of(&grid()),
            &[-1.0, 0.5, 1.0, 0.0],
            &[1.0, 0.5, 1.0, 0.0],
            2.0,
            1,
        );
        let got: Vec<(u32, u8, f64)> = c
            .residence
            .iter()
            .map(|r| (r.cell, r.population, r.dt))
            .collect();
        assert_eq!(got, vec![(0, 1, 1.0)]);
    }
}
