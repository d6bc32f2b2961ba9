//! Leaving the domain box: the first point of a step's path outside it, and the tests that
//! spare most steps the search.

use super::{Side, StepPath};
use crate::integrate::Step;
use crate::state::{Point2, Vec2};
use crate::walls::path::chord_deviation_bound;
use crate::walls::roots::{Bernstein, first_inside};
use crate::walls::{PathPolynomial, PathSegment};
use crate::world::{Domain, World};
use parry2d_f64::bounding_volume::Aabb;

/// Number of samples of a step's path checked against the domain box before bisection.
const EXIT_SAMPLES: usize = 8;

/// First θ ∈ (0, `theta_limit`] at which the path leaves the domain box; `step_box` is the
/// step's [`step_box`] (the tracker works it out once per step). A step that provably stays
/// inside (its box, then its Bernstein hull up to `theta_limit`, [`strictly_inside`]) costs one
/// or two tests; otherwise a polynomial dense output gets
/// the first root of each side's distance ([`polynomial_exit`]), and any other path (or a start
/// exactly on a side) is sampled ([`sampled_exit`]).
pub(super) fn first_exit(
    world: &World,
    path: &StepPath<'_>,
    theta_limit: f64,
    step_box: &Aabb,
) -> Option<(f64, Side)> {
    if strictly_inside(&world.domain, step_box) {
        return None;
    }
    // The dense output's polynomial, built once for both the hull test and the roots. The box
    // of its Bernstein control points on [0, θ_limit] holds that part of the path: a step cut
    // short by a wall contact near the domain's edge (a channel) then needs no root search.
    if let Some(x) = path.polynomial().filter(PathPolynomial::is_finite) {
        if strictly_inside(&world.domain, &x.hull_box_until(theta_limit)) {
            return None;
        }
        if let Some(exit) = polynomial_exit(&world.domain, &x, theta_limit) {
            return exit;
        }
    }
    sampled_exit(world, path, theta_limit)
}

/// Depth (relative to the domain's larger side) of an excursion beyond a side that the root
/// search may take for a graze and ignore: 1e-12, i.e. 1 pm in a 1 m domain.
const EXIT_GRAZE_REL: f64 = 1e-12;

/// First θ ∈ [0, `theta_limit`] at which the polynomial path x(θ) is on or beyond a side of the
/// box: for each side the signed distance `p(s)` (> 0 inside) of x(θ_limit·s) in Bernstein form
/// and its first point with p ≤ 0 ([`first_inside`]); the earliest side (in the order x_min,
/// x_max, y_min, y_max on a tie). Exact for the path up to the root's polish (|p| ≤ κ/8 with
/// κ = [`EXIT_GRAZE_REL`] of the box), so a path that leaves and comes back within one step
/// is seen. `None` (undecided) when the start is on or beyond a side: the caller samples.
pub(super) fn polynomial_exit(
    domain: &Domain,
    x: &PathPolynomial,
    theta_limit: f64,
) -> Option<Option<(f64, Side)>> {
    let size = (domain.max - domain.min).max();
    let kappa = [EXIT_GRAZE_REL * size];
    let scaled = x.until(theta_limit).c;
    let sides = [
        (Side::XMin, 0, domain.min.x, 1.0),
        (Side::XMax, 0, domain.max.x, -1.0),
        (Side::YMin, 1, domain.min.y, 1.0),
        (Side::YMax, 1, domain.max.y, -1.0),
    ];
    let mut best: Option<(f64, Side)> = None;
    for (side, d, bound, sign) in sides {
        // p = sign·(x_d − bound): x_min side p = x − x_min, x_max side p = x_max − x, …
        let a: [f64; 5] = std::array::from_fn(|k| {
            let ck = scaled[k][d];
            sign * if k == 0 { ck - bound } else { ck }
        });
        // on or beyond the side at the start (or NaN): undecided
        if a[0].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        if let Some(s) = first_inside(&[Bernstein::from_power(&a)], &kappa)
            && best.is_none_or(|(b, _)| s < b)
        {
            best = Some((s, side));
        }
    }
    Some(best.map(|(s, side)| (s * theta_limit, side)))
}

/// [`first_exit`] by sampling the dense output at [`EXIT_SAMPLES`] points and bisecting to
/// ~1e-12 of the step. (A path that leaves and re-enters between two of the samples within
/// one step is not seen; it serves the paths that are not polynomials.)
fn sampled_exit(world: &World, path: &StepPath<'_>, theta_limit: f64) -> Option<(f64, Side)> {
    let outside = |theta: f64| -> Option<Side> { side_outside(world, &path.position(theta)) };
    let mut lo = 0.0;
    for k in 1..=EXIT_SAMPLES {
        let hi = theta_limit * k as f64 / EXIT_SAMPLES as f64;
        if outside(hi).is_some() {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if outside(m).is_some() {
                    b = m;
                } else {
                    a = m;
                }
                if b - a < 1e-12 {
                    break;
                }
            }
            return outside(b).map(|s| (b, s));
        }
        lo = hi;
    }
    None
}

/// A box that provably holds the whole step's path (m): the chord from y0 to y1 loosened per
/// coordinate by the dense output's own deviation bound
/// ([`Step::chord_deviation`], a few operations) — or, for the exponential integrator, by
/// [`chord_deviation_bound`] (one dense-output evaluation) — with room for the rounding of the
/// dense output (4 ulp of the coordinates). NaN in the step gives NaN bounds, which every
/// comparison treats as "not inside" and "not clear".
pub(super) fn step_box(step: &Step) -> Aabb {
    let (y0, y1) = (&step.y0, &step.y1);
    let dev = match step.chord_deviation() {
        Some(d) => d,
        None => {
            let h = step.h();
            let p0 = Point2::new(y0[0], y0[1]);
            let p1 = Point2::new(y1[0], y1[1]);
            let d0 = Vec2::new(y0[2], y0[3]) * h;
            let d1 = Vec2::new(y1[2], y1[3]) * h;
            let m = step.kinematics_at(0.5);
            let pm = Point2::new(m[0], m[1]);
            let b = chord_deviation_bound(1.0, &p0, &p1, &d0, &d1, &pm);
            [b, b]
        }
    };
    let (mut lo, mut hi) = (Point2::origin(), Point2::origin());
    for k in 0..2 {
        let (a, b) = (y0[k].min(y1[k]), y0[k].max(y1[k]));
        let room = dev[k] + 4.0 * f64::EPSILON * (a.abs().max(b.abs()) + dev[k]);
        (lo[k], hi[k]) = (a - room, b + room);
    }
    Aabb::new(lo, hi)
}

/// Whether the box `b` lies strictly inside the domain box `d` (NaN anywhere makes every
/// comparison false: not inside, the search decides).
fn strictly_inside(d: &Domain, b: &Aabb) -> bool {
    b.mins.x > d.min.x && b.maxs.x < d.max.x && b.mins.y > d.min.y && b.maxs.y < d.max.y
}

fn side_outside(world: &World, p: &Point2) -> Option<Side> {
    let d = &world.domain;
    if p.x < d.min.x {
        Some(Side::XMin)
    } else if p.x > d.max.x {
        Some(Side::XMax)
    } else if p.y < d.min.y {
        Some(Side::YMin)
    } else if p.y > d.max.y {
        Some(Side::YMax)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Domain {
        Domain {
            min: Point2::new(0.0, 0.0),
            max: Point2::new(1.0, 1.0),
        }
    }

    fn path(c: [[f64; 2]; 5]) -> PathPolynomial {
        PathPolynomial {
            c: c.map(|[x, y]| Vec2::new(x, y)),
        }
    }

    #[test]
    fn a_straight_path_leaves_where_it_crosses_the_side() {
        // x = 0.5 + 0.8 θ crosses x = 1 at θ = 0.625
        let x = path([[0.5, 0.5], [0.8, 0.1], [0.0; 2], [0.0; 2], [0.0; 2]]);
        let (theta, side) = polynomial_exit(&unit_box(), &x, 1.0).unwrap().unwrap();
        assert_eq!(side, Side::XMax);
        assert!((theta - 0.625).abs() < 1e-11, "{theta}");
        // Not before a contact at θ = 0.5 that ends the step's search there.
        assert_eq!(polynomial_exit(&unit_box(), &x, 0.5), Some(None));
    }

    #[test]
    fn a_short_excursion_between_samples_is_found() {
        // y − 1 = −(θ − 0.52)(θ − 0.53): outside only on (0.52, 0.53), between the samples
        // at 4/8 and 5/8 that the sampling search looks at.
        let (r1, r2) = (0.52, 0.53);
        let (c0, c1, c2) = (1.0 - r1 * r2, r1 + r2, -1.0);
        let x = path([[0.5, c0], [0.0, c1], [0.0, c2], [0.0; 2], [0.0; 2]]);
        for s in 1..=8 {
            let y = x.position(f64::from(s) / 8.0).y;
            assert!(y <= 1.0, "sample {s} is outside: the test needs it inside");
        }
        let (theta, side) = polynomial_exit(&unit_box(), &x, 1.0).unwrap().unwrap();
        assert_eq!(side, Side::YMax);
        assert!((theta - r1).abs() < 1e-10, "{theta}");
    }

    #[test]
    fn a_quartic_path_inside_throughout_does_not_leave_and_the_earlier_side_wins() {
        let inside = path([
            [0.5, 0.5],
            [0.1, -0.2],
            [0.05, 0.1],
            [-0.02, 0.03],
            [0.01, -0.01],
        ]);
        assert_eq!(polynomial_exit(&unit_box(), &inside, 1.0), Some(None));
        // Heading for the corner (1, 0): y reaches 0 at θ = 0.5, x reaches 1 at θ = 0.8.
        let x = path([[0.6, 0.25], [0.5, -0.5], [0.0; 2], [0.0; 2], [0.0; 2]]);
        let (theta, side) = polynomial_exit(&unit_box(), &x, 1.0).unwrap().unwrap();
        assert_eq!(side, Side::YMin);
        assert!((theta - 0.5).abs() < 1e-11, "{theta}");
    }

    #[test]
    fn a_start_on_a_side_is_left_to_the_sampling() {
        let x = path([[1.0, 0.5], [-0.3, 0.0], [0.0; 2], [0.0; 2], [0.0; 2]]);
        assert_eq!(polynomial_exit(&unit_box(), &x, 1.0), None);
    }
}
