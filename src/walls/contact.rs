//! [`Walls::first_contact`]: the first touch of the particle's disc with a body on the curved
//! path of a step.
//!
//! # Algorithm
//!
//! Notation: x(θ) the path, r the particle radius, g(θ) = min over bodies of the signed
//! distance from x(θ) to the body surface, minus r (touching: g = 0). τ is the tolerance (m),
//! r₋ = max(r − τ/2, 0) a slightly smaller "detection" radius and η = τ/4.
//!
//! 1. **Broad phase.** The whole path lies within δ₀ of its chord, δ₀ from
//!    [`chord_deviation_bound`]; the chord's AABB loosened by δ₀ + r + τ is sent down the BVH
//!    and the bodies met (at most [`MAX_CANDIDATES`](super::broad::MAX_CANDIDATES), else the BVH is asked again per
//!    sub-chord) are the candidates.
//! 2. **Branch and bound over sub-chords** (depth-first, left first, fixed-size stack). For an
//!    interval [a, b] with chord ℓ and deviation bound δ: the point on ℓ is swept in closed form
//!    ([`super::sweep`]) against every candidate inflated by r₋ + δ. No entry ⇒ the curve keeps
//!    g > −τ/2 on [a, b], the interval is dropped. Entry at s₀ ⇒ nothing happens before
//!    a + s₀(b − a), so the interval shrinks to start there, and is halved. Because δ falls like
//!    (b − a)², a handful of levels bring δ ≤ η.
//! 3. **Exact chord stage** (δ ≤ η). The chord is swept at radius r₋ with the exact
//!    start rule (an overlapping start counts only when moving deeper). Entry at θ_c ⇒
//!    g(θ_c) ≤ r₋ + η − r < 0 and g > −3τ/4 on [a, θ_c): a sign change is bracketed.
//! 4. **Root on the true curve.** Illinois (regula falsi with the Illinois modification) on
//!    g_f(θ) = dist(x(θ), f) − r for the feature f (edge, vertex-capped edge or circle) that the
//!    chord hit, over [θ_lo, θ_c], θ_lo where the chord enters f inflated by r + η (g_f ≥ 0
//!    there), until |g_f| ≤ τ/8. Working on the hit feature alone keeps a wall the disc is
//!    sliding along (g ≈ 0 throughout) out of the root search.
//!
//! **Polynomial paths** ([`PathSegment::polynomial`], degree ≤ 4: the tracker's dense outputs)
//! replace stages 2–3 with a direct search (module `direct`): for every straight face and
//! circle near the path's Bernstein hull, the first θ at which x(θ) enters the feature
//! inflated by r₋ is the first common point of a few polynomial inequalities in θ (degree ≤ 8),
//! found by Bernstein subdivision, sign-change isolation and a safeguarded Newton polish
//! ([`super::roots`]); the earliest over features is θ_c, and stage 4 runs on the true curve
//! from a bracket start stepped back from θ_c to where g_f ≥ 0. A start within r₋ of a feature,
//! a detection radius r₋ < 4τ (point contact) and non-polynomial paths take stages 2–3.
//!
//! # Guarantee
//!
//! With the deviation bound valid (always for paths that are polynomials of degree ≤ 4 in θ;
//! asymptotically for other smooth paths) and up to floating-point rounding of positions:
//! a returned contact has |distance(centre, body) − r| ≤ τ (in practice ≤ τ/8) and no earlier
//! θ in the step has distance < r − τ to any body; `None` means the disc never comes closer
//! than r − τ to any body during the step. A disc that starts touching (|g(0)| ≤ τ/2) and moves
//! away is not a contact; one sliding along a wall at distance ≥ r − τ/2 is not a contact. A
//! disc that starts overlapping by more than τ/2 is a contact at θ = 0 only if it moves deeper.
//!
//! Why not parry's GJK shape cast: the cast of a ball against a segment or a circle has a
//! closed form, exact to rounding and with start-in-contact semantics under our control
//! (distance to a convex set is convex along a line), where the iterative cast carries its own
//! tolerance (~1e-7 relative) that is far above the tracker's τ ≈ 1e-6 r.

use super::bodies::Feature;
use super::broad::Candidates;
use super::direct::{self, Entry};
use super::path::{PathPolynomial, PathSegment, chord_deviation_bound};
use super::sweep::Sweep;
use super::{Contact, Walls};
use crate::state::{Point2, Vec2};
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};

/// Deepest subdivision of the step (θ resolution 2⁻⁴⁸ ≈ 3.6e-15).
const MAX_DEPTH: u32 = 48;
/// Depth-first stack: at most one pending right sibling per level.
const STACK: usize = MAX_DEPTH as usize + 4;
/// Most solid polygons that may contain the start point and be excluded (particle leaving).
const MAX_EXCLUDED: usize = 8;
/// The direct search polishes the root to |g| ≤ τ/1024: its bracket comes from stepping back
/// from θ_c, not from a chord a quarter of τ from the curve, and a tight root keeps the contact
/// point from wandering within the tolerance band between runs at different rtol.
const POLISH_DIRECT: f64 = 1.0 / 1024.0;
/// Illinois iterations before giving up on |g| ≤ τ/8 (the bracket end with g < 0 is returned).
const MAX_ROOT_ITERATIONS: usize = 100;

/// A sub-interval [a, b] of the step with its end positions and dx/dθ.
#[derive(Clone, Copy, Debug)]
struct Node {
    a: f64,
    b: f64,
    pa: Point2,
    pb: Point2,
    da: Vec2,
    db: Vec2,
    depth: u32,
}

/// The bodies taking part in one query: candidates from the broad phase minus excluded ones.
struct Scope<'w> {
    walls: &'w Walls,
    cands: Candidates,
    excluded: [u32; MAX_EXCLUDED],
    n_excluded: usize,
}

impl Scope<'_> {
    #[inline]
    fn for_each(&self, aabb: &Aabb, mut f: impl FnMut(usize)) {
        let mut visit = |i: usize| {
            if !self.excluded[..self.n_excluded].contains(&(i as u32)) {
                f(i)
            }
        };
        if self.cands.overflow {
            self.walls.broad.for_each(aabb, visit);
        } else {
            for &i in self.cands.as_slice() {
                if self.walls.bodies[i as usize].meets(aabb) {
                    visit(i as usize);
                }
            }
        }
    }

    /// A start inside a solid polygon: a contact now if moving deeper, else that body is
    /// ignored from here on (its boundary would otherwise be "hit" from inside on the way
    /// out). Circles need no such care: the disc sweep sees an inside start as an overlap.
    fn exclude_start(&mut self, q: &Query) -> Option<Contact> {
        let p0 = q.p0;
        let start_box = Aabb::new(p0, p0);
        let mut at_start: Option<Contact> = None;
        let mut excluded = [0u32; MAX_EXCLUDED];
        let mut n_excluded = 0;
        self.for_each(&start_box, |i| {
            let b = &self.walls.bodies[i];
            if at_start.is_some()
                || !b.is_solid()
                || matches!(b.geometry, super::bodies::Geometry::Circle { .. })
            {
                return;
            }
            let pr = b.project(&p0);
            if pr.distance < 0.0 {
                if q.d0.dot(&pr.normal) < 0.0 {
                    at_start = Some(Contact {
                        theta: 0.0,
                        body: i,
                        point: pr.point,
                        normal: pr.normal,
                        centre: p0,
                    });
                } else if n_excluded < MAX_EXCLUDED {
                    excluded[n_excluded] = i as u32;
                    n_excluded += 1;
                }
            }
        });
        if at_start.is_some() {
            return at_start;
        }
        self.excluded = excluded;
        self.n_excluded = n_excluded;
        None
    }

    /// Earliest (s, body, feature) at which the point p₀ + s·d comes within `rad` of a body.
    fn sweep(
        &self,
        p0: &Point2,
        d: &Vec2,
        rad: f64,
        conservative: bool,
    ) -> Option<(f64, usize, u32)> {
        let bx = chord_box(p0, d, rad);
        let mut best: Option<(f64, usize, u32)> = None;
        self.for_each(&bx, |i| {
            if let Some((s, k)) = self.walls.bodies[i].sweep(p0, d, rad, conservative, &bx)
                && best.is_none_or(|(b, _, _)| s < b)
            {
                best = Some((s, i, k));
            }
        });
        best
    }
}

/// The contact tolerance a query works with: `tol` (m) raised to 64 ulp of `scale` (the
/// magnitude of the coordinates and the radius, m), so that the rounding of the positions can
/// neither fake nor hide a contact; a non-finite `tol` is that floor.
#[inline]
pub(super) fn working_tolerance(tol: f64, scale: f64) -> f64 {
    let floor = 64.0 * f64::EPSILON * scale.max(f64::MIN_POSITIVE);
    if tol.is_finite() {
        tol.max(floor)
    } else {
        floor
    }
}

/// AABB of the chord p₀ → p₀ + d loosened by `rad`.
fn chord_box(p0: &Point2, d: &Vec2, rad: f64) -> Aabb {
    let p1 = p0 + d;
    Aabb::new(p0.inf(&p1), p0.sup(&p1)).loosened(rad)
}

#[inline]
fn finite(p: &Point2) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// The step's end data and the query's tolerances, fixed for the whole query.
#[derive(Clone, Copy, Debug)]
struct Query {
    /// Step length (s).
    dur: f64,
    p0: Point2,
    p1: Point2,
    /// Position at θ = ½.
    pm: Point2,
    /// dx/dθ at θ = 0, 1 and ½.
    d0: Vec2,
    d1: Vec2,
    dm: Vec2,
    /// Particle radius r (m).
    radius: f64,
    /// Tolerance τ (m), raised to 64 ulp of the coordinates.
    tol: f64,
    /// η = τ/4: the deviation bound below which a chord stands for the curve.
    eta: f64,
    /// r₋ = max(r − τ/2, 0): the detection radius.
    r_in: f64,
}

impl Query {
    /// The ends and midpoint of `path`, and the tolerances; `None` for a non-finite path,
    /// radius or duration, or a negative radius.
    fn new(path: &impl PathSegment, radius: f64, tol: f64) -> Option<Self> {
        let dur = path.duration();
        let (p0, v0) = path.position_velocity(0.0);
        let (p1, v1) = path.position_velocity(1.0);
        let (pm, vm) = path.position_velocity(0.5);
        let (d0, d1) = (v0 * dur, v1 * dur);
        let dm = vm * dur;
        let ends_finite = [p0, p1, pm, Point2::from(d0), Point2::from(d1)]
            .iter()
            .all(finite);
        if !(radius >= 0.0 && radius.is_finite() && dur.is_finite() && ends_finite) {
            return None;
        }
        let tol = working_tolerance(tol, p0.coords.amax().max(p1.coords.amax()).max(radius));
        Some(Self {
            dur,
            p0,
            p1,
            pm,
            d0,
            d1,
            dm,
            radius,
            tol,
            eta: 0.25 * tol,
            r_in: (radius - 0.5 * tol).max(0.0),
        })
    }

    /// The root node: the whole step.
    fn root(&self) -> Node {
        Node {
            a: 0.0,
            b: 1.0,
            pa: self.p0,
            pb: self.p1,
            da: self.d0,
            db: self.d1,
            depth: 0,
        }
    }
}

/// What one node of the branch and bound gives.
enum Visit {
    /// The query is answered (a contact, or `None` for a path that went non-finite).
    Done(Option<Contact>),
    /// No contact in the node.
    Drop,
    /// The node shrunk to start later: one node to examine.
    One(Node),
    /// The node halved: the right half, then the left (examined first).
    Two(Node, Node),
}

impl Walls {
    /// First θ ∈ [0, 1] at which the disc of radius `radius` (m) following `path` touches a
    /// body while approaching it, to within `tol` (m; the tracker passes ~1e-6·radius).
    ///
    /// Guarantee (see the [module docs](self)): at the returned θ,
    /// |distance(centre, body) − radius| ≤ `tol`, and no earlier θ in the step has distance
    /// < radius − `tol`; `None` means the disc stays farther than radius − `tol` from every
    /// body. A disc that starts touching and moves away (or slides along) is not a contact.
    /// The normal comes from the closest feature (edge or vertex) and points from the contact
    /// point to the centre. `tol` is raised to 64 ulp of the coordinates if smaller. Returns
    /// `None` for a non-finite path, radius or duration, or a negative radius.
    pub fn first_contact(&self, path: &impl PathSegment, radius: f64, tol: f64) -> Option<Contact> {
        self.first_contact_with(path, radius, tol, true)
    }

    /// [`first_contact`](Self::first_contact) by the general branch and bound over sub-chords
    /// alone, also for polynomial paths (the reference the direct search is tested against).
    pub fn first_contact_by_chords(
        &self,
        path: &impl PathSegment,
        radius: f64,
        tol: f64,
    ) -> Option<Contact> {
        self.first_contact_with(path, radius, tol, false)
    }

    fn first_contact_with(
        &self,
        path: &impl PathSegment,
        radius: f64,
        tol: f64,
        direct: bool,
    ) -> Option<Contact> {
        if self.is_empty() {
            return None;
        }
        let q = Query::new(path, radius, tol)?;
        let mut scope = self.broad_phase(&q)?;
        if let Some(c) = scope.exclude_start(&q) {
            return Some(c);
        }
        if direct
            && q.r_in >= 4.0 * q.tol
            && let Some(x) = path.polynomial().filter(|x| x.is_finite())
            && let Some(answer) = self.direct(path, &x, &q, &scope)
        {
            return answer;
        }
        self.branch_and_bound(path, &q, &scope)
    }

    /// Stages 2–3 for a polynomial path (module [`super::direct`]): the first entry into any
    /// feature inflated by r₋, then the root on the true curve as in the general search.
    /// `None` hands the query to the general search (a start within r₋ of a feature).
    fn direct(
        &self,
        path: &impl PathSegment,
        x: &PathPolynomial,
        q: &Query,
        scope: &Scope<'_>,
    ) -> Option<Option<Contact>> {
        let bx = direct::padded_hull(x, q.radius + q.tol);
        let deg = x.degree();
        let mut entry = Entry::Never;
        scope.for_each(&bx, |i| {
            if entry == Entry::AtStart {
                return;
            }
            let Some((theta, k)) = direct::body_entry(&self.bodies[i], x, deg, q.r_in, q.tol, &bx)
            else {
                return;
            };
            if theta <= 0.0 {
                entry = Entry::AtStart;
            } else if !matches!(entry, Entry::At { theta: t, .. } if t <= theta) {
                entry = Entry::At { theta, body: i, k };
            }
        });
        let (theta_c, body, k) = match entry {
            Entry::Never => return Some(None),
            Entry::AtStart => return None,
            Entry::At { theta, body, k } => (theta, body, k),
        };
        // A bracket start before θ_c with g ≥ 0 (g = distance − r to the feature), stepping
        // back by growing multiples of 2τ of path length.
        let feature = self.bodies[body].feature(k);
        let g = |t: f64| feature.project(&path.position(t)).distance - q.radius;
        let speed = (path.velocity(theta_c) * q.dur).norm();
        let mut back = if speed > 0.0 {
            2.0 * q.tol / speed
        } else {
            theta_c
        };
        let mut a = (theta_c - back).max(0.0);
        for _ in 0..40 {
            if a <= 0.0 || g(a) >= 0.0 {
                break;
            }
            back *= 4.0;
            a = (theta_c - back).max(0.0);
        }
        let (pa, va) = path.position_velocity(a);
        let (pb, vb) = path.position_velocity(theta_c);
        let node = Node {
            a,
            b: theta_c,
            pa,
            pb,
            da: va * q.dur,
            db: vb * q.dur,
            depth: 0,
        };
        let c = self.refine(
            path,
            &node,
            theta_c,
            body,
            k,
            (q.radius, q.tol),
            POLISH_DIRECT * q.tol,
        );
        let ok = finite(&c.centre) && c.normal.iter().all(|v| v.is_finite());
        Some(ok.then_some(c))
    }

    /// Stage 1: the bodies near the whole step; `None` when there are none (or the deviation
    /// bound is not finite).
    #[inline]
    fn broad_phase(&self, q: &Query) -> Option<Scope<'_>> {
        let dev0 = chord_deviation_bound(1.0, &q.p0, &q.p1, &q.d0, &q.d1, &q.pm);
        if !dev0.is_finite() {
            return None;
        }
        let step_box = chord_box(&q.p0, &(q.p1 - q.p0), dev0 + q.radius + q.tol);
        let cands = self.broad.candidates(&step_box);
        if !cands.overflow && cands.as_slice().is_empty() {
            return None;
        }
        Some(Scope {
            walls: self,
            cands,
            excluded: [0; MAX_EXCLUDED],
            n_excluded: 0,
        })
    }

    /// Stages 2–3: depth-first over sub-chords from the whole step, left first.
    fn branch_and_bound(
        &self,
        path: &impl PathSegment,
        q: &Query,
        scope: &Scope<'_>,
    ) -> Option<Contact> {
        let mut stack = [q.root(); STACK];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let room = top + 2 <= STACK;
            match self.visit(path, q, scope, &stack[top], room) {
                Visit::Done(c) => return c,
                Visit::Drop => {}
                Visit::One(n) => {
                    stack[top] = n;
                    top += 1;
                }
                Visit::Two(right, left) => {
                    stack[top] = right;
                    stack[top + 1] = left;
                    top += 2;
                }
            }
        }
        None
    }

    /// One node: the exact chord stage once the deviation bound is below η (or no deeper
    /// split is possible, `room` false when the stack is full), else the conservative sweep
    /// that drops the node, shrinks it or halves it.
    fn visit(
        &self,
        path: &impl PathSegment,
        q: &Query,
        scope: &Scope<'_>,
        n: &Node,
        room: bool,
    ) -> Visit {
        let h = n.b - n.a;
        let chord = n.pb - n.pa;
        let m = 0.5 * (n.a + n.b);
        let (pm, dm) = if n.depth == 0 {
            (q.pm, q.dm)
        } else {
            let (p, v) = path.position_velocity(m);
            (p, v * q.dur)
        };
        let dev = chord_deviation_bound(h, &n.pa, &n.pb, &n.da, &n.db, &pm);
        let exact = dev <= q.eta
            || n.depth >= MAX_DEPTH
            || !room
            || h <= 4.0 * f64::EPSILON
            || !dev.is_finite();
        if exact {
            let Some((s, body, k)) = scope.sweep(&n.pa, &chord, q.r_in, false) else {
                return Visit::Drop;
            };
            let theta_c = n.a + s * h;
            let c = self.refine(path, n, theta_c, body, k, (q.radius, q.tol), 0.125 * q.tol);
            let ok = finite(&c.centre) && c.normal.iter().all(|v| v.is_finite());
            return Visit::Done(ok.then_some(c));
        }
        let Some((s0, _, _)) = scope.sweep(&n.pa, &chord, q.r_in + dev, true) else {
            return Visit::Drop;
        };
        let a2 = n.a + s0 * h;
        let (pa2, da2) = if s0 > 0.0 {
            let (p, v) = path.position_velocity(a2);
            (p, v * q.dur)
        } else {
            (n.pa, n.da)
        };
        if !finite(&pa2) || !finite(&Point2::from(da2)) {
            return Visit::Done(None);
        }
        let depth = n.depth + 1;
        if a2 >= m {
            Visit::One(Node {
                a: a2,
                pa: pa2,
                da: da2,
                depth,
                ..*n
            })
        } else {
            Visit::Two(
                Node {
                    a: m,
                    pa: pm,
                    da: dm,
                    depth,
                    ..*n
                },
                Node {
                    a: a2,
                    b: m,
                    pa: pa2,
                    pb: pm,
                    da: da2,
                    db: dm,
                    depth,
                },
            )
        }
    }

    /// Step 4: the root of g on the true curve in [θ_lo, θ_c], g the gap to the feature `k`
    /// of `body` that the chord hit (see the module docs), until |g| ≤ `stop` (m).
    #[allow(clippy::too_many_arguments)]
    fn refine(
        &self,
        path: &impl PathSegment,
        n: &Node,
        theta_c: f64,
        body: usize,
        k: u32,
        (radius, tol): (f64, f64),
        stop: f64,
    ) -> Contact {
        let feature = self.bodies[body].feature(k);
        let eval = |theta: f64| {
            let x = path.position(theta);
            (feature.project(&x).distance - radius, x)
        };
        let contact = |theta: f64, x: Point2| {
            let pr = feature.project(&x);
            let mut normal = pr.normal;
            if let Feature::Segment { outward: None, .. } = feature
                && pr.distance == 0.0
                && normal.dot(&path.velocity(theta)) > 0.0
            {
                normal = -normal;
            }
            Contact {
                theta,
                body,
                point: pr.point,
                normal,
                centre: x,
            }
        };
        let hi = eval(theta_c);
        if hi.0 > 0.0 || hi.0.is_nan() {
            // Only if the deviation bound failed: keep the chord's answer.
            return contact(theta_c, hi.1);
        }
        // θ_lo: where the chord enters the feature inflated by r + η (g ≥ 0 there).
        let h = n.b - n.a;
        let mut lo_t = n.a;
        if let Sweep::Enter(s) = feature.sweep(&n.pa, &(n.pb - n.pa), radius + 0.25 * tol) {
            let t = n.a + s * h;
            if t < theta_c {
                lo_t = t;
            }
        }
        let mut lo = eval(lo_t);
        if lo.0 < 0.0 && lo_t > n.a {
            lo_t = n.a;
            lo = eval(lo_t);
        }
        if lo.0 <= 0.0 || lo.0.is_nan() {
            // Already within (−3τ/4, 0] at the interval start: that is the first touch.
            return contact(lo_t, lo.1);
        }
        let (mut a, mut ga) = (lo_t, lo.0);
        let (mut b, mut gb) = (theta_c, hi.0);
        let mut best = (b, hi.1);
        let mut side = 0i8;
        for _ in 0..MAX_ROOT_ITERATIONS {
            if b - a <= 2.0 * f64::EPSILON * b.abs().max(f64::MIN_POSITIVE) {
                break;
            }
            let mut t = (a * gb - b * ga) / (gb - ga);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            let (g, x) = eval(t);
            if !g.is_finite() {
                break;
            }
            if g.abs() <= stop {
                best = (t, x);
                break;
            }
            if g > 0.0 {
                a = t;
                ga = g;
                if side == 1 {
                    gb *= 0.5;
                }
                side = 1;
            } else {
                b = t;
                gb = g;
                best = (t, x);
                if side == -1 {
                    ga *= 0.5;
                }
                side = -1;
            }
        }
        contact(best.0, best.1)
    }
}
