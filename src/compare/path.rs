//! Per-particle metrics of the reflected path (after the first impact), computed from the
//! integrator's dense output, not from trajectory samples:
//!
//! - the smallest centre x reached after the first impact (how far upstream the particle goes),
//!   found per step by sampling x(θ) at [`SAMPLES`] + 1 points and refining the bracket of the
//!   smallest sample by golden-section search on x(θ) itself;
//! - the first crossing of the station x = `station` after the first impact, found by a side
//!   change between samples and bisection on x(θ) − station to 1e-13 of the step.
//!
//! Both see what the dense output holds between two samples only if x(θ) is unimodal (minimum) or
//! crosses once (station) between neighbouring samples: with [`SAMPLES`] = 8 samples per step
//! and steps of at most 0.4 R of travel in the shipped scenes, that is a gap of 0.05 R.

use crate::inject::ParticleInit;
use crate::state::ParticleState;
use crate::state::Point2;
use crate::track::{Fate, Finish, ImpactEvent, Observer, Outcome, Segment};

/// Samples of x(θ) per integration step (plus the start).
pub const SAMPLES: usize = 8;

/// The first wall hit of a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstImpact {
    pub body: usize,
    /// Contact point on the wall (m).
    pub point: Point2,
    /// Particle centre at the impact (m).
    pub centre: Point2,
    /// Time of the impact (s).
    pub time: f64,
    /// Spin just after the rebound, ω_z (rad/s, counter-clockwise positive).
    pub omega_out: f64,
    /// Speed just after the rebound (m/s).
    pub speed_out: f64,
    /// Velocity just after the rebound (m/s).
    pub vel_out: crate::state::Vec2,
}

/// The first crossing of the station after the first impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Time (s).
    pub t: f64,
    /// Centre y at the crossing (m).
    pub y: f64,
}

/// What the reflected part of one particle's path did (all `None` for a particle that never
/// hit a wall).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReflectedPath {
    pub first_impact: Option<FirstImpact>,
    /// Smallest centre x after the first impact (m), the impact point included.
    pub x_min: Option<f64>,
    /// First crossing of x = station after the first impact.
    pub crossing: Option<Crossing>,
}

/// Observer that fills a [`ReflectedPath`]; allocation-free.
#[derive(Clone, Copy, Debug)]
pub struct PathObserver {
    station: f64,
    path: ReflectedPath,
    /// Side of the station (x ≥ station) at the last point seen after the first impact.
    side: bool,
}

impl PathObserver {
    /// An observer for the crossing station x = `station` (m).
    pub fn new(station: f64) -> Self {
        Self {
            station,
            path: ReflectedPath::default(),
            side: false,
        }
    }
}

impl Finish for PathObserver {
    type Output = ReflectedPath;
    /// The metrics of the particle just tracked.
    fn finish(self, _outcome: Outcome) -> ReflectedPath {
        self.path
    }
}

impl Observer for PathObserver {
    fn start(&mut self, _init: &ParticleInit) {
        self.path = ReflectedPath::default();
    }

    fn segment(&mut self, seg: &Segment<'_>) {
        if seg.impacts_before == 0 || seg.theta_end <= 0.0 {
            return;
        }
        let step = seg.step;
        let te = seg.theta_end;
        let x = |th: f64| step.kinematics_at(th)[0];
        let mut xs = [0.0; SAMPLES + 1];
        for (k, v) in xs.iter_mut().enumerate() {
            *v = x(te * k as f64 / SAMPLES as f64);
        }
        // Smallest x over the segment.
        let (kmin, &xmin_sample) = xs
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("SAMPLES + 1 > 0 samples");
        let lo = te * kmin.saturating_sub(1) as f64 / SAMPLES as f64;
        let hi = te * (kmin + 1).min(SAMPLES) as f64 / SAMPLES as f64;
        let (_, xmin_refined) = golden_min(x, lo, hi);
        let m = xmin_sample.min(xmin_refined);
        self.path.x_min = Some(self.path.x_min.map_or(m, |v| v.min(m)));
        // First crossing of the station.
        if self.path.crossing.is_none() {
            let (station, side0) = (self.station, self.side);
            if let Some(k) = (1..=SAMPLES).find(|&k| (xs[k] >= station) != side0) {
                let a = te * (k - 1) as f64 / SAMPLES as f64;
                let b = te * k as f64 / SAMPLES as f64;
                let th = bisect_side(|th| (x(th) >= station) != side0, a, b);
                self.path.crossing = Some(Crossing {
                    t: step.time_at(th),
                    y: step.kinematics_at(th)[1],
                });
            }
        }
        self.side = xs[SAMPLES] >= self.station;
    }

    fn impact(&mut self, event: &ImpactEvent, _before: &ParticleState, after: &ParticleState) {
        if self.path.first_impact.is_none() {
            self.path.first_impact = Some(FirstImpact {
                body: event.body,
                point: event.point,
                centre: event.centre,
                time: event.time,
                omega_out: after.omega,
                speed_out: after.vel.norm(),
                vel_out: after.vel,
            });
            self.path.x_min = Some(event.centre.x);
            self.side = event.centre.x >= self.station;
        }
    }

    fn end(&mut self, _fate: Fate, _last: &ParticleState) {}
}

/// The reflected path travels between MPI ranks ([`crate::run::map_job`]) beside the
/// particle's result: a presence byte before each optional part, values as their bits.
#[cfg(feature = "mpi")]
mod wire {
    use super::{Crossing, FirstImpact, ReflectedPath};
    use crate::run::wire::{Reader, Wire, WireError, Writer};

    /// `Some` as 1 and the value, `None` as 0.
    fn put_opt<T>(w: &mut Writer, v: &Option<T>, put: impl Fn(&mut Writer, &T)) {
        match v {
            Some(x) => {
                w.u8(1);
                put(w, x);
            }
            None => w.u8(0),
        }
    }

    fn get_opt<T>(
        r: &mut Reader<'_>,
        get: impl Fn(&mut Reader<'_>) -> Result<T, WireError>,
    ) -> Result<Option<T>, WireError> {
        match r.u8()? {
            0 => Ok(None),
            1 => get(r).map(Some),
            _ => Err(WireError("bad presence byte")),
        }
    }

    impl Wire for ReflectedPath {
        fn put(&self, w: &mut Writer) {
            put_opt(w, &self.first_impact, |w, f| {
                w.usize(f.body);
                w.xy(f.point.x, f.point.y);
                w.xy(f.centre.x, f.centre.y);
                w.f64(f.time);
                w.f64(f.omega_out);
                w.f64(f.speed_out);
                w.xy(f.vel_out.x, f.vel_out.y);
            });
            put_opt(w, &self.x_min, |w, x| w.f64(*x));
            put_opt(w, &self.crossing, |w, c| w.xy(c.t, c.y));
        }
        fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
            Ok(Self {
                first_impact: get_opt(r, |r| {
                    Ok(FirstImpact {
                        body: r.usize()?,
                        point: r.point2()?,
                        centre: r.point2()?,
                        time: r.f64()?,
                        omega_out: r.f64()?,
                        speed_out: r.f64()?,
                        vel_out: r.vec2()?,
                    })
                })?,
                x_min: get_opt(r, |r| r.f64())?,
                crossing: get_opt(r, |r| {
                    Ok(Crossing {
                        t: r.f64()?,
                        y: r.f64()?,
                    })
                })?,
            })
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;
        use crate::run::wire::{decode, encode};
        use crate::state::{Point2, Vec2};

        #[test]
        fn reflected_paths_round_trip_exactly_and_a_cut_message_is_refused() {
            let hit = ReflectedPath {
                first_impact: Some(FirstImpact {
                    body: 2,
                    point: Point2::new(-0.05, 0.01),
                    centre: Point2::new(-0.0501, 0.0101),
                    time: 1.25e-3,
                    omega_out: -3.5e4,
                    speed_out: 80.5,
                    vel_out: Vec2::new(-20.0, 78.0),
                }),
                x_min: Some(-0.0612),
                crossing: Some(Crossing { t: 2e-3, y: 0.033 }),
            };
            let partial = ReflectedPath {
                crossing: None,
                ..hit
            };
            let all = vec![hit, ReflectedPath::default(), partial];
            let bytes = encode(&all);
            assert_eq!(decode::<ReflectedPath>(&bytes), Ok(all));
            for cut in [1, 9, bytes.len() / 2, bytes.len() - 1] {
                assert!(decode::<ReflectedPath>(&bytes[..cut]).is_err(), "cut {cut}");
            }
        }
    }
}

/// Golden-section search for the minimum of `f` on [a, b] (assumed unimodal there): returns
/// (θ, f(θ)) with the bracket shrunk below 1e-13 (at most 80 iterations).
pub fn golden_min(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if b - a < 1e-13 {
            break;
        }
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
    }
    let (fa, fb) = (f(a), f(b));
    [(a, fa), (b, fb), (c, fc), (d, fd)]
        .into_iter()
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .expect("four candidates")
}

/// Bisection for the first θ in (a, b] where `changed(θ)` is true, given `changed(a)` false and
/// `changed(b)` true: returns the smallest θ found with `changed(θ)` true, within 1e-13.
pub fn bisect_side(changed: impl Fn(f64) -> bool, a: f64, b: f64) -> f64 {
    let (mut a, mut b) = (a, b);
    for _ in 0..80 {
        if b - a < 1e-13 {
            break;
        }
        let m = 0.5 * (a + b);
        if changed(m) {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_finds_the_vertex_of_a_parabola() {
        // x(θ) = (θ − 0.3)² − 2: minimum −2 at θ = 0.3.
        let (th, v) = golden_min(|t| (t - 0.3) * (t - 0.3) - 2.0, 0.0, 1.0);
        assert!((th - 0.3).abs() < 1e-6, "{th}");
        assert!((v + 2.0).abs() < 1e-12, "{v}");
    }

    #[test]
    fn golden_on_a_monotone_function_returns_the_end() {
        let (th, v) = golden_min(|t| 3.0 - t, 0.2, 0.7);
        assert!((th - 0.7).abs() < 1e-12 && (v - 2.3).abs() < 1e-12);
    }

    #[test]
    fn bisection_finds_the_root_of_a_line() {
        // x(θ) = 2θ − 0.5 crosses 0 at θ = 0.25.
        let th = bisect_side(|t| 2.0 * t - 0.5 >= 0.0, 0.0, 1.0);
        assert!((th - 0.25).abs() < 1e-12, "{th}");
    }
}
