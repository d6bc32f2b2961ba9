//! The loop for one particle, [`track_particle`], in named stages:
//!
//! 1. **injection check** — a particle whose state or radius is not finite, whose centre is
//!    outside the domain or whose disc overlaps a body is not tracked (`Rejected`);
//! 2. **advance** — one accepted step of the scene's integrator (`Failed` if it gives up, at
//!    the step budget or when the steps collapse, and `TimedOut` at the scene's maximum
//!    particle time);
//! 3. **first event** — the first contact of the particle disc with a wall inside the step,
//!    found exactly on the step's dense output, unless the path leaves the domain before it
//!    (`Exited`); a step without either is taken whole and the loop goes on from its end;
//! 4. **impact** — go to the contact exactly, apply the body's impact model, and restart the
//!    integrator from the rebound state (or end: `Deposited` when the rebound is slower than the
//!    resting threshold or its hop lower than the resting height, `MaxImpacts` at the scene's
//!    limit);
//! 5. **finish** — every particle ends with exactly one [`Fate`]; its [`Outcome`] carries the
//!    integrator's work counters.
//!
//! The tracker emits events to an [`Observer`] (trajectory sampling, concentration, …); it does
//! not know file formats.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::impact::{self, Collision, ImpactRecord};
use crate::inject::ParticleInit;
use crate::integrate::{Integrator, Rhs, Stats, Step};
use crate::physics::{DynamicsVisitor, rest, with_dynamics};
use crate::state::{ParticleState, Point2, StateVec, Vec2};
use crate::walls::{Contact, ContactRadius, PathPolynomial, PathSegment};
use crate::world::World;

mod exit;
mod fate;
mod limits;

pub use fate::{COLLAPSE_FRACTION, COLLAPSE_RUN, FailReason, Fate, RejectReason, RestReason, Side};
pub use limits::Limits;

/// One wall hit, in global coordinates, with the impact model's full record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactEvent {
    pub particle: u64,
    pub body: usize,
    /// Particle time of the impact (s).
    pub time: f64,
    /// Contact point on the wall (m).
    pub point: Point2,
    /// Particle centre at the impact (m).
    pub centre: Point2,
    /// Unit wall normal, out of the wall.
    pub normal: Vec2,
    pub vel_in: Vec2,
    pub vel_out: Vec2,
    pub record: ImpactRecord,
}

/// A piece of an accepted integration step, `θ ∈ [0, theta_end]` of `step`.
#[derive(Clone, Copy, Debug)]
pub struct Segment<'a> {
    pub step: &'a Step,
    pub theta_end: f64,
    /// Impacts the particle had before this segment (0 ⇒ incident population).
    pub impacts_before: u32,
}

impl Segment<'_> {
    /// Particle time at the end of the segment (s).
    pub fn t_end(&self) -> f64 {
        self.step.t0 + self.theta_end * self.step.h()
    }
}

/// Receives what happens to one particle, in time order.
///
/// `()` observes nothing; `(A, B)` hands every event to `A`, then to `B`; `&mut O` observes
/// through a borrow (so an observer can be kept and read after the particle ended).
pub trait Observer {
    /// The particle starts (after injection checks passed, or rejected).
    fn start(&mut self, _init: &ParticleInit) {}
    /// A piece of trajectory was integrated.
    fn segment(&mut self, _seg: &Segment<'_>) {}
    /// An impact happened (`before`: state arriving; `after`: rebound state).
    fn impact(&mut self, _event: &ImpactEvent, _before: &ParticleState, _after: &ParticleState) {}
    /// The particle ended.
    fn end(&mut self, _fate: Fate, _last: &ParticleState) {}
}

impl Observer for () {}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn start(&mut self, init: &ParticleInit) {
        (**self).start(init);
    }
    fn segment(&mut self, seg: &Segment<'_>) {
        (**self).segment(seg);
    }
    fn impact(&mut self, event: &ImpactEvent, before: &ParticleState, after: &ParticleState) {
        (**self).impact(event, before, after);
    }
    fn end(&mut self, fate: Fate, last: &ParticleState) {
        (**self).end(fate, last);
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn start(&mut self, init: &ParticleInit) {
        self.0.start(init);
        self.1.start(init);
    }
    fn segment(&mut self, seg: &Segment<'_>) {
        self.0.segment(seg);
        self.1.segment(seg);
    }
    fn impact(&mut self, event: &ImpactEvent, before: &ParticleState, after: &ParticleState) {
        self.0.impact(event, before, after);
        self.1.impact(event, before, after);
    }
    fn end(&mut self, fate: Fate, last: &ParticleState) {
        self.0.end(fate, last);
        self.1.end(fate, last);
    }
}

/// An observer that leaves a result when its particle has ended: what a command keeps of each
/// particle (the run engine, [`crate::run::map_particles`], maps these over the particles).
/// `()` leaves the [`Outcome`] itself; `(A, B)` leaves both results; `&mut O` leaves nothing
/// (the observer is read through the borrow).
pub trait Finish: Observer {
    type Output;
    /// The result, given the tracker's outcome for the particle.
    fn finish(self, outcome: Outcome) -> Self::Output;
}

impl Finish for () {
    type Output = Outcome;
    fn finish(self, outcome: Outcome) -> Outcome {
        outcome
    }
}

impl<O: Observer + ?Sized> Finish for &mut O {
    type Output = ();
    fn finish(self, _outcome: Outcome) {}
}

impl<A: Finish, B: Finish> Finish for (A, B) {
    type Output = (A::Output, B::Output);
    fn finish(self, outcome: Outcome) -> Self::Output {
        (self.0.finish(outcome), self.1.finish(outcome))
    }
}

/// What the tracker returns for one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub fate: Fate,
    pub last: ParticleState,
    pub impacts: u32,
    /// The integrator's work on this particle: accepted steps (the steps of the trajectory),
    /// rejected trial steps, right-hand-side evaluations. All zero for a rejected particle.
    pub work: Stats,
    /// Why, when the fate is [`Fate::Failed`]; `None` otherwise.
    pub failure: Option<FailReason>,
    /// Why, when the fate is [`Fate::Deposited`]; `None` otherwise.
    pub rest: Option<RestReason>,
}

/// `integrate::Step` seen as the path of the particle centre over the step.
struct StepPath<'a>(&'a Step);

impl PathSegment for StepPath<'_> {
    #[inline]
    fn position(&self, theta: f64) -> Point2 {
        let y = self.0.kinematics_at(theta);
        Point2::new(y[0], y[1])
    }
    #[inline]
    fn velocity(&self, theta: f64) -> Vec2 {
        let y = self.0.kinematics_at(theta);
        Vec2::new(y[2], y[3])
    }
    #[inline]
    fn duration(&self) -> f64 {
        self.0.h()
    }
    #[inline]
    fn position_velocity(&self, theta: f64) -> (Point2, Vec2) {
        let y = self.0.kinematics_at(theta);
        (Point2::new(y[0], y[1]), Vec2::new(y[2], y[3]))
    }
    #[inline]
    fn polynomial(&self) -> Option<PathPolynomial> {
        let c = self.0.position_polynomial()?;
        Some(PathPolynomial {
            c: c.map(|[x, y]| Vec2::new(x, y)),
        })
    }
}

/// Track one particle of `world` to its fate, reporting to `obs`. The dynamics the scene's
/// effects name are chosen (monomorphised) once for the particle; then the stages of the
/// module doc run on them.
pub fn track_particle<O: Observer>(world: &World, init: &ParticleInit, obs: &mut O) -> Outcome {
    static NEVER: AtomicBool = AtomicBool::new(false);
    track_particle_until(world, init, obs, &NEVER)
}

/// Steps between two looks at the stop flag of [`track_particle_until`] (a relaxed atomic load
/// costs about a nanosecond; a step costs hundreds).
pub const STOP_CHECK_STEPS: u64 = 64;

/// [`track_particle`] that also ends the particle as [`Fate::Interrupted`] once `stop` is set:
/// the flag is looked at before the first step and every [`STOP_CHECK_STEPS`] accepted steps,
/// so a particle that would take hours stops within a few steps of the signal.
pub fn track_particle_until<O: Observer>(
    world: &World,
    init: &ParticleInit,
    obs: &mut O,
    stop: &AtomicBool,
) -> Outcome {
    struct Visit<'a, O> {
        world: &'a World,
        init: &'a ParticleInit,
        obs: &'a mut O,
        stop: &'a AtomicBool,
    }
    impl<O: Observer> DynamicsVisitor for Visit<'_, O> {
        type Output = Outcome;
        fn visit<R: Rhs>(self, rhs: &R) -> Outcome {
            Flight::new(self.world, rhs, self.init, self.obs).fly(self.stop)
        }
    }
    with_dynamics(
        &world.effects,
        &*world.carrier,
        init.props,
        Visit {
            world,
            init,
            obs,
            stop,
        },
    )
}

/// What ends a step early.
enum Event {
    /// The path leaves the domain box at `theta` through `side`.
    Exit { theta: f64, side: Side },
    /// The particle disc touches a wall.
    Contact(Contact),
}

/// One particle in flight: what the stages share.
struct Flight<'a, R, O> {
    world: &'a World,
    rhs: &'a R,
    init: &'a ParticleInit,
    obs: &'a mut O,
    /// Particle radius r (m).
    radius: f64,
    /// The radius the walls see: r, or 0 for point contact (m).
    contact_radius: f64,
    /// Width of the contact tolerance band (m).
    tol: f64,
    integrator: Integrator,
    /// The state the next step starts from, and the same as the integrator's vector.
    state: ParticleState,
    y: StateVec,
    impacts: u32,
    /// Accepted steps in a row shorter than the collapse bound.
    short_steps: u32,
    /// Why the particle came to rest, once it has.
    rest: Option<RestReason>,
}

impl<'a, R: Rhs, O: Observer> Flight<'a, R, O> {
    fn new(world: &'a World, rhs: &'a R, init: &'a ParticleInit, obs: &'a mut O) -> Self {
        let radius = init.props.radius();
        let contact_radius = match world.contact {
            ContactRadius::Actual => radius,
            ContactRadius::Point => 0.0,
        };
        Self {
            world,
            rhs,
            init,
            obs,
            radius,
            contact_radius,
            tol: world.limits.contact_tolerance * radius,
            integrator: Integrator::new(world.integrator),
            state: init.state,
            y: init.state.to_vec(),
            impacts: 0,
            short_steps: 0,
            rest: None,
        }
    }

    /// Injection check, then step after step until a stage ends the particle (or `stop` is
    /// seen).
    fn fly(mut self, stop: &AtomicBool) -> Outcome {
        self.obs.start(self.init);
        if let Some(reason) = self.injection_check() {
            return self.finish(Fate::Rejected { reason }, self.state, None);
        }
        let t_end = self.state.t + self.world.limits.max_time;
        let mut steps = 0u64;
        // One step buffer for the whole flight: the integrator writes into it in place.
        let mut step = Step::default();
        loop {
            if steps.is_multiple_of(STOP_CHECK_STEPS) && stop.load(Ordering::Relaxed) {
                return self.finish(Fate::Interrupted, self.state, None);
            }
            steps = steps.wrapping_add(1);
            if self.state.t >= t_end {
                return self.finish(Fate::TimedOut, self.state, None);
            }
            if let Err(reason) = self.advance(t_end, &mut step) {
                return self.finish(Fate::Failed, self.state, Some(reason));
            }
            let end = match self.first_event(&step) {
                None => {
                    self.whole_step(&step);
                    continue;
                }
                Some(Event::Exit { theta, side }) => Some(self.exit(&step, theta, side)),
                Some(Event::Contact(c)) => self.impact(&step, &c),
            };
            if let Some((fate, last)) = end {
                return self.finish(fate, last, None);
            }
        }
    }

    /// Injection check: a particle that cannot be tracked gets the fate `Rejected`, for a
    /// non-finite state or radius, a centre outside the domain, or a disc overlapping a body by
    /// more than the tolerance band.
    fn injection_check(&self) -> Option<RejectReason> {
        let (state, radius) = (&self.state, self.radius);
        if !state.is_finite() || !radius.is_finite() {
            return Some(RejectReason::NonFinite);
        }
        if !self.world.domain.contains(&state.pos) {
            return Some(RejectReason::OutsideDomain);
        }
        let (r, tol) = (self.contact_radius, self.tol);
        match self.world.walls.nearest(&state.pos, r + tol) {
            Some(p) if p.distance < r - tol => Some(RejectReason::InsideBody(p.body)),
            _ => None,
        }
    }

    /// Advance: one accepted integration step towards `t_end` into `step`, or why the
    /// integrator gave up.
    fn advance(&mut self, t_end: f64, step: &mut Step) -> Result<(), FailReason> {
        self.integrator
            .advance_into(self.rhs, self.state.t, &self.y, t_end, step)
            .map_err(|e| FailReason::from(&e))?;
        if !step.y1.iter().all(|c| c.is_finite()) {
            return Err(FailReason::NonFinite);
        }
        let limits = &self.world.limits;
        let steps = self.integrator.stats().accepted;
        if steps >= limits.max_steps {
            return Err(FailReason::StepBudget { steps });
        }
        let h = step.h();
        if h < COLLAPSE_FRACTION * limits.max_time {
            self.short_steps += 1;
            if self.short_steps >= COLLAPSE_RUN {
                return Err(FailReason::StepCollapse { h });
            }
        } else {
            self.short_steps = 0;
        }
        Ok(())
    }

    /// First event of the step: the exit from the domain if it comes before the first wall
    /// contact, else the contact, else nothing.
    fn first_event(&self, step: &Step) -> Option<Event> {
        let path = StepPath(step);
        let walls = &self.world.walls;
        // A step whose path box keeps the disc clear of every body's box has no contact: one
        // walk of the BVH instead of the contact query's evaluations and bounds.
        let step_box = exit::step_box(step);
        let contact = if walls.may_touch(&step_box, self.contact_radius, self.tol) {
            walls.first_contact(&path, self.contact_radius, self.tol)
        } else {
            None
        };
        let theta_limit = contact.map_or(1.0, |c| c.theta);
        match exit::first_exit(self.world, &path, theta_limit, &step_box) {
            Some((theta, side)) => Some(Event::Exit { theta, side }),
            None => contact.map(Event::Contact),
        }
    }

    /// The part `θ ∈ [0, theta_end]` of `step` to the observer.
    fn segment(&mut self, step: &Step, theta_end: f64) {
        self.obs.segment(&Segment {
            step,
            theta_end,
            impacts_before: self.impacts,
        });
    }

    /// A step with no event: the particle goes on from its end.
    fn whole_step(&mut self, step: &Step) {
        self.segment(step, 1.0);
        self.y = step.y1;
        self.state = ParticleState::from_vec(step.t1, &self.y);
    }

    /// The path left the domain at `theta`: the particle exits there.
    fn exit(&mut self, step: &Step, theta: f64, side: Side) -> (Fate, ParticleState) {
        self.segment(step, theta);
        let last = ParticleState::from_vec(step.t0 + theta * step.h(), &step.at(theta));
        (Fate::Exited { side }, last)
    }

    /// Impact: go to the contact exactly, apply the body's impact model, and either end the
    /// particle (it rests, or reached the impact limit) or restart the integrator from the
    /// rebound state (`None`).
    fn impact(&mut self, step: &Step, c: &Contact) -> Option<(Fate, ParticleState)> {
        self.segment(step, c.theta);
        let before = self.arrival(step, c);
        let rest_speed = self.world.limits.rest_speed;
        // A particle that reaches the wall's tolerance band with a normal speed no larger than
        // the resting threshold has crept onto it rather than hit it (e.g. the stagnation-line
        // particle below Stk = 1/8, whose gap only decays exponentially): no impact, it rests.
        if -before.vel.dot(&c.normal) <= rest_speed {
            return self.rest(RestReason::CreptOn, c.body, before);
        }
        let body = &self.world.bodies[c.body];
        let Collision { vel, omega, record } = impact::collide(
            &body.model,
            &body.material,
            before.vel,
            before.omega,
            c.normal,
            self.radius,
        );
        let after = ParticleState {
            vel,
            omega,
            ..before
        };
        self.impacts += 1;
        let event = ImpactEvent {
            particle: self.init.id,
            body: c.body,
            time: before.t,
            point: c.point,
            centre: before.pos,
            normal: c.normal,
            vel_in: before.vel,
            vel_out: after.vel,
            record,
        };
        self.obs.impact(&event, &before, &after);
        if after.vel.dot(&c.normal) <= rest_speed {
            return self.rest(RestReason::SlowRebound, c.body, after);
        }
        if self.hop_below_rest_height(&after, c) {
            return self.rest(RestReason::LowHop, c.body, after);
        }
        if self.impacts >= self.world.limits.max_impacts {
            return Some((Fate::MaxImpacts, after));
        }
        self.state = after;
        self.y = after.to_vec();
        self.integrator.restart();
        None
    }

    /// The particle comes to rest on `body` in state `last`, for `why`.
    fn rest(
        &mut self,
        why: RestReason,
        body: usize,
        last: ParticleState,
    ) -> Option<(Fate, ParticleState)> {
        self.rest = Some(why);
        Some((Fate::Deposited { body }, last))
    }

    /// Whether the hop after the rebound `after` off contact `c` rises at most
    /// `rest_height` × radius ([`crate::physics::rest`]): the wall-ward acceleration is the
    /// scene's right-hand side at the rebound state, less the centripetal term of the wall's
    /// curvature for the tangential speed.
    fn hop_below_rest_height(&self, after: &ParticleState, c: &Contact) -> bool {
        let max_height = self.world.limits.rest_height * self.radius;
        let u_n = after.vel.dot(&c.normal);
        let dy = self.rhs.eval(after.t, &after.to_vec());
        let accel = Vec2::new(dy[2], dy[3]);
        let flat = rest::wall_ward_acceleration(&accel, &c.normal, 0.0, 0.0);
        let h_flat = rest::hop_height(u_n, flat);
        if h_flat.is_nan() || h_flat > max_height {
            return false;
        }
        let v_t = (after.vel - c.normal * u_n).norm();
        let kappa = self
            .world
            .walls
            .centre_path_curvature(c, self.contact_radius);
        let a_perp = rest::wall_ward_acceleration(&accel, &c.normal, v_t, kappa);
        rest::hop_height(u_n, a_perp) <= max_height
    }

    /// The state arriving at contact `c`: the dense output at the contact, as the integrator
    /// has it. (Not moved onto the exact touching distance: a restart from there after the
    /// particle was caught up to ¾ of the tolerance band deeper would gain, at every hop, the
    /// work of the wall-ward force over that depth — enough to keep a particle pressed onto a
    /// wall bouncing for ever.)
    fn arrival(&self, step: &Step, c: &Contact) -> ParticleState {
        let yc = step.at(c.theta);
        ParticleState::from_vec(step.t0 + c.theta * step.h(), &yc)
    }

    /// Finish: tell the observer, hand back the outcome with the integrator's work counters.
    fn finish(&mut self, fate: Fate, last: ParticleState, failure: Option<FailReason>) -> Outcome {
        self.obs.end(fate, &last);
        Outcome {
            fate,
            last,
            impacts: self.impacts,
            work: self.integrator.stats(),
            failure,
            rest: if matches!(fate, Fate::Deposited { .. }) {
                self.rest
            } else {
                None
            },
        }
    }
}
