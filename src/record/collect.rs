//! Per-particle collection of what recorders need: trajectory samples, impacts, and
//! concentration contributions. One [`Collector`] runs inside the tracker (on a worker thread);
//! its [`ParticleResult`] is merged in particle order on the main thread, so the output does not
//! depend on the number of threads.

use crate::inject::ParticleInit;
use crate::scene::Sampling;
use crate::state::{ParticleState, Point2};
use crate::track::{Fate, ImpactEvent, Observer, Outcome, Segment};

/// One point of a recorded trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub state: ParticleState,
    /// Impacts so far (the point after an impact counts it).
    pub impacts: u32,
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
    /// Cell size (m).
    pub fn spacing(&self) -> (f64, f64) {
        ((self.max.x - self.min.x) / self.nx as f64, (self.max.y - self.min.y) / self.ny as f64)
    }

    /// Index `iy * nx + ix` of the cell that holds `p`, if inside.
    #[inline]
    pub fn cell(&self, p: &Point2) -> Option<u32> {
        let (dx, dy) = self.spacing();
        let fx = (p.x - self.min.x) / dx;
        let fy = (p.y - self.min.y) / dy;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        (ix < self.nx && iy < self.ny).then(|| (iy * self.nx + ix) as u32)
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
}

/// The observer that fills a [`ParticleResult`].
pub struct Collector {
    spec: CollectSpec,
    init: Option<ParticleInit>,
    samples: Vec<Sample>,
    impacts: Vec<ImpactEvent>,
    residence: Vec<Residence>,
    steps_since_sample: u32,
    next_sample_t: f64,
    impacts_seen: u32,
}

impl Collector {
    pub fn new(spec: CollectSpec) -> Self {
        Self {
            spec,
            init: None,
            samples: Vec::new(),
            impacts: Vec::new(),
            residence: Vec::new(),
            steps_since_sample: 0,
            next_sample_t: 0.0,
            impacts_seen: 0,
        }
    }

    /// The result of the particle just tracked.
    pub fn finish(self, outcome: Outcome) -> ParticleResult {
        ParticleResult {
            init: self.init.expect("start() is called before the result is taken"),
            outcome,
            samples: self.samples,
            impacts: self.impacts,
            residence: self.residence,
        }
    }

    fn push_sample(&mut self, state: ParticleState, impacts: u32) {
        self.samples.push(Sample { state, impacts });
    }

    fn accumulate(&mut self, seg: &Segment<'_>) {
        let Some(grid) = self.spec.grid else { return };
        let step = seg.step;
        let duration = seg.theta_end * step.h();
        if duration <= 0.0 {
            return;
        }
        // Sub-sample so that the particle moves at most half a cell between samples.
        let (dx, dy) = grid.spacing();
        let h_cell = 0.5 * dx.min(dy);
        let y0 = step.at(0.0);
        let y1 = step.at(seg.theta_end);
        let speed = (y0[2].hypot(y0[3])).max(y1[2].hypot(y1[3]));
        let n = ((speed * duration / h_cell).ceil() as usize).clamp(1, 100_000);
        let dt = duration / n as f64;
        let population = u8::from(seg.impacts_before > 0);
        for k in 0..n {
            let theta = seg.theta_end * (k as f64 + 0.5) / n as f64;
            let y = step.at(theta);
            let Some(cell) = grid.cell(&Point2::new(y[0], y[1])) else { continue };
            match self.residence.last_mut() {
                Some(r) if r.cell == cell && r.population == population => {
                    r.dt += dt;
                    r.vx_dt += y[2] * dt;
                    r.vy_dt += y[3] * dt;
                }
                _ => self.residence.push(Residence { cell, population, dt, vx_dt: y[2] * dt, vy_dt: y[3] * dt }),
            }
        }
    }
}

impl Observer for Collector {
    fn start(&mut self, init: &ParticleInit) {
        self.init = Some(*init);
        self.samples.clear();
        self.impacts.clear();
        self.residence.clear();
        self.steps_since_sample = 0;
        self.impacts_seen = 0;
        if let Some(Sampling::EveryDt(dt)) = self.spec.sampling {
            self.next_sample_t = init.state.t + dt;
        }
        if self.spec.sampling.is_some() {
            self.push_sample(init.state, 0);
        }
    }

    fn segment(&mut self, seg: &Segment<'_>) {
        self.accumulate(seg);
        match self.spec.sampling {
            None | Some(Sampling::ImpactsOnly) => {}
            Some(Sampling::EverySteps(n)) => {
                // Only whole steps count; the piece before an impact or exit ends at a sample anyway.
                if seg.theta_end >= 1.0 {
                    self.steps_since_sample += 1;
                    if self.steps_since_sample >= n {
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
                    let s = ParticleState::from_vec(self.next_sample_t, &seg.step.at(theta.clamp(0.0, 1.0)));
                    self.push_sample(s, seg.impacts_before);
                    self.next_sample_t += dt;
                }
            }
        }
    }

    fn impact(&mut self, event: &ImpactEvent, before: &ParticleState, after: &ParticleState) {
        if self.spec.impacts {
            self.impacts.push(*event);
        }
        let n = self.impacts_seen;
        self.impacts_seen += 1;
        if self.spec.sampling.is_some() {
            self.push_sample(*before, n);
            self.push_sample(*after, n + 1);
        }
    }

    fn end(&mut self, _fate: Fate, last: &ParticleState) {
        if self.spec.sampling.is_some() {
            let n = self.samples.last().map_or(0, |s| s.impacts);
            if self.samples.last().map(|s| s.state) != Some(*last) {
                self.push_sample(*last, n);
            }
        }
    }
}
