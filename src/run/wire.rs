//! Particle results as bytes, for sending them from one MPI rank to another ([`super::cluster`]).
//!
//! Every rank runs the same executable, so the encoding is private to one build: little-endian
//! fixed-width fields in declaration order, `u64` lengths before lists, enum variants by their
//! position. Floating-point values travel as their bits, so a result decoded on rank 0 equals
//! the one tracked on another rank bit for bit (the outputs then do not depend on the ranks).

use crate::impact::{ImpactRecord, Regime};
use crate::inject::ParticleInit;
use crate::integrate::Stats;
use crate::record::collect::{CloudSample, ParticleResult, Residence, Sample};
use crate::state::{ParticleProps, ParticleState, Point2, Vec2};
use crate::track::{FailReason, Fate, ImpactEvent, Outcome, RejectReason, RestReason, Side};

/// A message that ended early or holds a value no encoder writes (a fault of the transport,
/// never of the user's input).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("malformed result message from another rank: {0}")]
pub struct WireError(pub &'static str);

/// Bytes being read, front first.
pub struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self(bytes)
    }
    fn take<const N: usize>(&mut self) -> Result<[u8; N], WireError> {
        let (head, rest) = self
            .0
            .split_first_chunk::<N>()
            .ok_or(WireError("too short"))?;
        self.0 = rest;
        Ok(*head)
    }
    pub fn u8(&mut self) -> Result<u8, WireError> {
        Ok(self.take::<1>()?[0])
    }
    pub fn u32(&mut self) -> Result<u32, WireError> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    pub fn u64(&mut self) -> Result<u64, WireError> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    pub fn usize(&mut self) -> Result<usize, WireError> {
        usize::try_from(self.u64()?).map_err(|_| WireError("index out of range"))
    }
    pub fn f64(&mut self) -> Result<f64, WireError> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn vec2(&mut self) -> Result<Vec2, WireError> {
        Ok(Vec2::new(self.f64()?, self.f64()?))
    }
    pub fn point2(&mut self) -> Result<Point2, WireError> {
        Ok(Point2::new(self.f64()?, self.f64()?))
    }
    /// Whether every byte was read.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Bytes being written.
#[derive(Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn xy(&mut self, x: f64, y: f64) {
        self.f64(x);
        self.f64(y);
    }
}

/// A value that can be sent to another rank of the same build.
pub trait Wire: Sized {
    fn put(&self, w: &mut Writer);
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError>;
}

/// The `k`-th of `all`, or an error.
fn variant<T: Copy>(all: &[T], k: u8) -> Result<T, WireError> {
    all.get(usize::from(k))
        .copied()
        .ok_or(WireError("unknown variant"))
}

impl<T: Wire> Wire for Vec<T> {
    fn put(&self, w: &mut Writer) {
        w.usize(self.len());
        self.iter().for_each(|x| x.put(w));
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        let n = r.usize()?;
        // Each element takes at least one byte: a length beyond the message is corrupt.
        if n > r.0.len() {
            return Err(WireError("list longer than the message"));
        }
        (0..n).map(|_| T::get(r)).collect()
    }
}

impl Wire for ParticleState {
    fn put(&self, w: &mut Writer) {
        w.f64(self.t);
        w.xy(self.pos.x, self.pos.y);
        w.xy(self.vel.x, self.vel.y);
        w.f64(self.omega);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            t: r.f64()?,
            pos: r.point2()?,
            vel: r.vec2()?,
            omega: r.f64()?,
        })
    }
}

impl Wire for ParticleInit {
    fn put(&self, w: &mut Writer) {
        w.u64(self.id);
        w.usize(self.injector);
        w.xy(self.props.diameter, self.props.density);
        self.state.put(w);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            id: r.u64()?,
            injector: r.usize()?,
            props: ParticleProps {
                diameter: r.f64()?,
                density: r.f64()?,
            },
            state: ParticleState::get(r)?,
        })
    }
}

impl Wire for Fate {
    fn put(&self, w: &mut Writer) {
        w.u8(self.code() as u8);
        match *self {
            Fate::Exited { side } => w.u8(side.code() as u8),
            Fate::Deposited { body } => w.usize(body),
            Fate::Rejected { reason } => match reason {
                RejectReason::InsideBody(b) => {
                    w.u8(0);
                    w.usize(b);
                }
                RejectReason::OutsideDomain => w.u8(1),
                RejectReason::NonFinite => w.u8(2),
            },
            Fate::TimedOut | Fate::MaxImpacts | Fate::Failed | Fate::Interrupted => {}
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(match r.u8()? {
            0 => Fate::Exited {
                side: variant(Side::ALL, r.u8()?)?,
            },
            1 => Fate::Deposited { body: r.usize()? },
            2 => Fate::TimedOut,
            3 => Fate::MaxImpacts,
            4 => Fate::Rejected {
                reason: match r.u8()? {
                    0 => RejectReason::InsideBody(r.usize()?),
                    1 => RejectReason::OutsideDomain,
                    2 => RejectReason::NonFinite,
                    _ => return Err(WireError("unknown reject reason")),
                },
            },
            5 => Fate::Failed,
            6 => Fate::Interrupted,
            _ => return Err(WireError("unknown fate")),
        })
    }
}

impl Wire for Option<FailReason> {
    fn put(&self, w: &mut Writer) {
        match *self {
            None => w.u8(0),
            Some(FailReason::TooStiff { lambda_h, limit }) => {
                w.u8(1);
                w.xy(lambda_h, limit);
            }
            Some(FailReason::NonFinite) => w.u8(2),
            Some(FailReason::StepSizeUnderflow) => w.u8(3),
            Some(FailReason::InvalidParameter) => w.u8(4),
            Some(FailReason::StepBudget { steps }) => {
                w.u8(5);
                w.u64(steps);
            }
            Some(FailReason::StepCollapse { h }) => {
                w.u8(6);
                w.f64(h);
            }
        }
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Some(match r.u8()? {
            0 => return Ok(None),
            1 => FailReason::TooStiff {
                lambda_h: r.f64()?,
                limit: r.f64()?,
            },
            2 => FailReason::NonFinite,
            3 => FailReason::StepSizeUnderflow,
            4 => FailReason::InvalidParameter,
            5 => FailReason::StepBudget { steps: r.u64()? },
            6 => FailReason::StepCollapse { h: r.f64()? },
            _ => return Err(WireError("unknown failure reason")),
        }))
    }
}

impl Wire for Option<RestReason> {
    fn put(&self, w: &mut Writer) {
        w.u8(match self {
            None => 0,
            Some(RestReason::CreptOn) => 1,
            Some(RestReason::SlowRebound) => 2,
            Some(RestReason::LowHop) => 3,
        });
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(match r.u8()? {
            0 => None,
            1 => Some(RestReason::CreptOn),
            2 => Some(RestReason::SlowRebound),
            3 => Some(RestReason::LowHop),
            _ => return Err(WireError("unknown rest reason")),
        })
    }
}

impl Wire for CloudSample {
    fn put(&self, w: &mut Writer) {
        w.u64(self.k);
        self.sample.put(w);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            k: r.u64()?,
            sample: Sample::get(r)?,
        })
    }
}

impl Wire for Outcome {
    fn put(&self, w: &mut Writer) {
        self.fate.put(w);
        self.last.put(w);
        w.u32(self.impacts);
        w.u64(self.work.rhs_evals);
        w.u64(self.work.accepted);
        w.u64(self.work.rejected);
        self.failure.put(w);
        self.rest.put(w);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            fate: Fate::get(r)?,
            last: ParticleState::get(r)?,
            impacts: r.u32()?,
            work: Stats {
                rhs_evals: r.u64()?,
                accepted: r.u64()?,
                rejected: r.u64()?,
            },
            failure: Option::<FailReason>::get(r)?,
            rest: Option::<RestReason>::get(r)?,
        })
    }
}

impl Wire for Sample {
    fn put(&self, w: &mut Writer) {
        self.state.put(w);
        w.u32(self.impacts);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            state: ParticleState::get(r)?,
            impacts: r.u32()?,
        })
    }
}

impl Wire for ImpactRecord {
    fn put(&self, w: &mut Writer) {
        w.xy(self.speed_in, self.angle);
        w.xy(self.a_n, self.a_tau);
        w.u8(self.regime.code());
        w.f64(self.alpha_l);
        w.xy(self.omega_in, self.omega_out);
        w.xy(self.u1, self.v1);
        w.xy(self.u2, self.v2);
        w.xy(self.a_et, self.a_er);
        w.f64(self.a_e);
        w.u8(u8::from(self.contact_reversed));
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            speed_in: r.f64()?,
            angle: r.f64()?,
            a_n: r.f64()?,
            a_tau: r.f64()?,
            regime: variant(Regime::ALL, r.u8()?)?,
            alpha_l: r.f64()?,
            omega_in: r.f64()?,
            omega_out: r.f64()?,
            u1: r.f64()?,
            v1: r.f64()?,
            u2: r.f64()?,
            v2: r.f64()?,
            a_et: r.f64()?,
            a_er: r.f64()?,
            a_e: r.f64()?,
            contact_reversed: r.u8()? != 0,
        })
    }
}

impl Wire for ImpactEvent {
    fn put(&self, w: &mut Writer) {
        w.u64(self.particle);
        w.usize(self.body);
        w.f64(self.time);
        w.xy(self.point.x, self.point.y);
        w.xy(self.centre.x, self.centre.y);
        w.xy(self.normal.x, self.normal.y);
        w.xy(self.vel_in.x, self.vel_in.y);
        w.xy(self.vel_out.x, self.vel_out.y);
        self.record.put(w);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            particle: r.u64()?,
            body: r.usize()?,
            time: r.f64()?,
            point: r.point2()?,
            centre: r.point2()?,
            normal: r.vec2()?,
            vel_in: r.vec2()?,
            vel_out: r.vec2()?,
            record: ImpactRecord::get(r)?,
        })
    }
}

impl Wire for Residence {
    fn put(&self, w: &mut Writer) {
        w.u32(self.cell);
        w.u8(self.population);
        w.f64(self.dt);
        w.xy(self.vx_dt, self.vy_dt);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            cell: r.u32()?,
            population: r.u8()?,
            dt: r.f64()?,
            vx_dt: r.f64()?,
            vy_dt: r.f64()?,
        })
    }
}

impl Wire for usize {
    fn put(&self, w: &mut Writer) {
        w.usize(*self);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        r.usize()
    }
}

impl Wire for u32 {
    fn put(&self, w: &mut Writer) {
        w.u32(*self);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        r.u32()
    }
}

/// A pair, first then second (a particle's result and what another observer measured).
impl<A: Wire, B: Wire> Wire for (A, B) {
    fn put(&self, w: &mut Writer) {
        self.0.put(w);
        self.1.put(w);
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok((A::get(r)?, B::get(r)?))
    }
}

impl Wire for ParticleResult {
    fn put(&self, w: &mut Writer) {
        self.init.put(w);
        self.outcome.put(w);
        self.samples.put(w);
        self.impacts.put(w);
        self.residence.put(w);
        self.impacts_by_body.put(w);
        self.cloud.put(w);
        w.u8(u8::from(self.thinned));
    }
    fn get(r: &mut Reader<'_>) -> Result<Self, WireError> {
        Ok(Self {
            init: ParticleInit::get(r)?,
            outcome: Outcome::get(r)?,
            samples: Vec::get(r)?,
            impacts: Vec::get(r)?,
            residence: Vec::get(r)?,
            impacts_by_body: Vec::get(r)?,
            cloud: Vec::get(r)?,
            thinned: r.u8()? != 0,
        })
    }
}

/// `values` as one message.
pub fn encode<T: Wire>(values: &Vec<T>) -> Vec<u8> {
    let mut w = Writer::default();
    values.put(&mut w);
    w.0
}

/// The values of a message of [`encode`]; every byte must be used.
pub fn decode<T: Wire>(bytes: &[u8]) -> Result<Vec<T>, WireError> {
    let mut r = Reader::new(bytes);
    let v = Vec::<T>::get(&mut r)?;
    if !r.is_empty() {
        return Err(WireError("trailing bytes"));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::record::Sampling;
    use crate::record::collect::{CollectSpec, Collector, GridSpec};
    use crate::run::{Execution, Sequential, map_particles, thread_pool};
    use crate::world::World;

    /// Results of S2 (impacts, samples, residence) survive the trip bit for bit.
    #[test]
    fn tracked_results_round_trip_exactly() {
        let mut scene = crate::scene::load(Path::new("configs/cylinder.toml")).unwrap();
        if let crate::inject::Injector::Line { count, .. } = &mut scene.injectors[0] {
            *count = 30;
        }
        let world = World::build(&scene).unwrap();
        let spec = CollectSpec {
            sampling: Some(Sampling::EverySteps(3)),
            impacts: true,
            grid: Some(GridSpec::covering(
                Point2::new(-0.1, -0.1),
                Point2::new(0.1, 0.1),
                Some(20),
                None,
            )),
            cloud_dt: Some(1e-4),
            max_samples: CollectSpec::DEFAULT_MAX_SAMPLES,
        };
        let pool = thread_pool(1).unwrap();
        let mut all: Vec<ParticleResult> = Vec::new();
        let mut sink = |_: std::ops::Range<u64>, v: Vec<ParticleResult>| {
            all.extend(v);
            Ok::<(), ()>(())
        };
        let mut work = Sequential::new(30, 30);
        let exec = Execution::uninterrupted(&pool);
        map_particles(
            &world,
            &world,
            &mut work,
            exec,
            |_| Collector::new(spec),
            &mut sink,
        )
        .unwrap();
        assert!(all.iter().any(|r| !r.impacts.is_empty()), "some impacts");
        assert!(all.iter().any(|r| !r.residence.is_empty()), "residence");
        assert!(all.iter().any(|r| !r.cloud.is_empty()), "cloud samples");
        let bytes = encode(&all);
        let back: Vec<ParticleResult> = decode(&bytes).unwrap();
        assert_eq!(back, all);
        // Cut anywhere, the message is refused, never misread.
        for cut in [1, 9, bytes.len() / 2, bytes.len() - 1] {
            assert!(
                decode::<ParticleResult>(&bytes[..cut]).is_err(),
                "cut {cut}"
            );
        }
    }

    #[test]
    fn every_fate_and_failure_round_trips() {
        let fates = [
            Fate::Exited { side: Side::YMax },
            Fate::Deposited { body: 7 },
            Fate::TimedOut,
            Fate::MaxImpacts,
            Fate::Rejected {
                reason: RejectReason::InsideBody(3),
            },
            Fate::Rejected {
                reason: RejectReason::OutsideDomain,
            },
            Fate::Rejected {
                reason: RejectReason::NonFinite,
            },
            Fate::Failed,
            Fate::Interrupted,
        ];
        let failures = [
            None,
            Some(FailReason::TooStiff {
                lambda_h: 2.5,
                limit: 2.0,
            }),
            Some(FailReason::NonFinite),
            Some(FailReason::StepSizeUnderflow),
            Some(FailReason::InvalidParameter),
            Some(FailReason::StepBudget { steps: 77 }),
            Some(FailReason::StepCollapse { h: 1e-20 }),
        ];
        for reason in [
            None,
            Some(RestReason::CreptOn),
            Some(RestReason::SlowRebound),
            Some(RestReason::LowHop),
        ] {
            let mut w = Writer::default();
            reason.put(&mut w);
            assert_eq!(
                Option::<RestReason>::get(&mut Reader::new(&w.0)),
                Ok(reason)
            );
        }
        for f in fates {
            let mut w = Writer::default();
            f.put(&mut w);
            assert_eq!(Fate::get(&mut Reader::new(&w.0)), Ok(f));
        }
        for f in failures {
            let mut w = Writer::default();
            f.put(&mut w);
            assert_eq!(Option::<FailReason>::get(&mut Reader::new(&w.0)), Ok(f));
        }
    }
}
