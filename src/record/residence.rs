//! The time a polynomial path spends in each cell of a regular grid, exactly (to rounding).
//!
//! The path is the step's dense output, X(θ) = Σₖ xₖ θᵏ and Y(θ) = Σₖ yₖ θᵏ (degree ≤ 4), in
//! cell units: cell (i, j) is [i, i + 1) × [j, j + 1). [`walk`] splits θ ∈ [0, θ_end] where the
//! path enters a new cell, so each [`Piece`] lies in one cell; the time in the cell is h·Δθ and
//! the time-weighted velocity ∫ v dt is the displacement over the piece — both exact for the
//! polynomial, with no sampling.
//!
//! How: first θ is cut where X′ or Y′ changes sign (the roots of two cubics, each bracketed
//! between the roots of its own derivative, a quadratic), so that both coordinates are
//! monotone on every part. On a monotone part the faces crossed are the integers strictly
//! between the part's end values, met in order; each crossing is the one root of X(θ) − k
//! (or Y) between the last crossing and the part's end, found by Newton from a Newton step off
//! the last crossing (from the secant point for the first), with a bracketed, safeguarded
//! Newton–bisection when a Newton point leaves the bracket. The cost follows the faces
//! crossed; parts outside the grid cost their two end evaluations and a comparison.

/// Iterations of one root at most: Newton takes 2–3 from the secant point; bisection alone
/// needs ≤ 53 to reach the resolution of θ.
const ROOT_ITERATIONS: usize = 60;

/// A Newton step below this (in θ) ends the iteration with the Newton point: Newton converges
/// quadratically, so that point is off by about K·10⁻¹², K = |p″/2p′| near the root (≪ 1 for
/// a step that crosses a few cells: the time in a cell is then right to ~10⁻¹¹ of itself).
const ROOT_STEP: f64 = 1e-6;

/// The path in cell units: `x[k]`, `y[k]` the power-basis coefficients of X(θ), Y(θ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellPath {
    pub x: [f64; 5],
    pub y: [f64; 5],
}

/// The part θ ∈ [t0, t1] of the path inside cell (ix, iy), from `from` to `to` (cell units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    pub ix: usize,
    pub iy: usize,
    pub t0: f64,
    pub t1: f64,
    pub from: [f64; 2],
    pub to: [f64; 2],
}

impl CellPath {
    /// The path `c` (power-basis `[x, y]` coefficients, m) in the cells of a grid with its
    /// corner at `min` and cells `dx` × `dy` (m).
    pub fn of(c: &[[f64; 2]; 5], min: [f64; 2], dx: f64, dy: f64) -> Self {
        let scaled = |i: usize, lo: f64, d: f64| -> [f64; 5] {
            std::array::from_fn(|k| {
                if k == 0 {
                    (c[0][i] - lo) / d
                } else {
                    c[k][i] / d
                }
            })
        };
        Self {
            x: scaled(0, min[0], dx),
            y: scaled(1, min[1], dy),
        }
    }

    fn is_finite(&self) -> bool {
        self.x.iter().chain(&self.y).all(|v| v.is_finite())
    }

    fn at(&self, t: f64) -> [f64; 2] {
        [horner(&self.x, t), horner(&self.y, t)]
    }
}

/// p(t) for power-basis coefficients `c`.
#[inline(always)]
fn horner(c: &[f64; 5], t: f64) -> f64 {
    c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))
}

/// p(t) and p′(t).
#[inline(always)]
fn horner_with_slope(c: &[f64; 5], t: f64) -> (f64, f64) {
    let v = horner(c, t);
    let d = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]));
    (v, d)
}

/// Every piece of the path over θ ∈ [0, `theta_end`] inside the cells of an `nx` × `ny` grid,
/// in order, handed to `visit` (pieces of zero length and outside the grid are not). Returns
/// the polynomial evaluations spent (each is X and Y, or X or Y and its slope). A path with a
/// non-finite coefficient, or an empty or non-finite range, gives nothing. Inlined into its
/// caller, with `visit`: not inlined, the walk and the entries it makes cost a quarter more.
#[inline]
pub fn walk(
    path: &CellPath,
    theta_end: f64,
    nx: usize,
    ny: usize,
    mut visit: impl FnMut(Piece),
) -> u64 {
    // NaN is neither > 0 nor finite.
    if theta_end <= 0.0 || !theta_end.is_finite() || !path.is_finite() {
        return 0;
    }
    let mut cuts = [0.0f64; 8];
    let mut n = 0;
    for c in [&path.x, &path.y] {
        n += turning_points(c, theta_end, &mut cuts[n..n + 3]);
    }
    let cuts = &mut cuts[..n];
    cuts.sort_unstable_by(f64::total_cmp);
    let mut evaluations = 1;
    let (mut ta, mut pa) = (0.0, path.at(0.0));
    for &tb in cuts.iter().chain(std::iter::once(&theta_end)) {
        if tb <= ta {
            continue;
        }
        let pb = path.at(tb);
        evaluations += 1;
        // Finite coefficients can still overflow far out; such a path is dropped from there on.
        if !(pb[0].is_finite() && pb[1].is_finite()) {
            break;
        }
        evaluations += walk_monotone(path, (ta, pa), (tb, pb), [nx, ny], &mut visit);
        (ta, pa) = (tb, pb);
    }
    evaluations
}

/// The roots of p′ in (0, `t_end`) where p′ changes sign (p's turning points), into `out`
/// (room for 3); returns how many. The roots of p″ (a quadratic, closed form) cut (0, t_end)
/// into parts on which p′ is monotone, so each holds at most one sign change of p′, found by
/// [`root`].
fn turning_points(c: &[f64; 5], t_end: f64, out: &mut [f64]) -> usize {
    let d = [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0];
    // Fast path: p′'s Bernstein coefficients on [0, t_end] share one sign (p′ keeps it). The
    // cubic's four are written out: `walls::roots::Bernstein::from_power` gives them too, but
    // its general loop made the walk 4 % dearer (callgrind, S2).
    let (a, b, cc, e) = (
        d[0],
        d[1] * t_end,
        d[2] * t_end * t_end,
        d[3] * t_end.powi(3),
    );
    let bern = [a, a + b / 3.0, a + 2.0 * b / 3.0 + cc / 3.0, a + b + cc + e];
    if bern.iter().all(|&v| v > 0.0) || bern.iter().all(|&v| v < 0.0) {
        return 0;
    }
    let (d0, d1) = (d[0], horner(&d, t_end));
    // p″ = d[1] + 2 d[2] t + 3 d[3] t².
    let mut knots = [0.0, t_end, t_end, t_end];
    let mut m = 1;
    for r in quadratic_roots(3.0 * d[3], 2.0 * d[2], d[1]) {
        if r > 0.0 && r < t_end {
            knots[m] = r;
            m += 1;
        }
    }
    knots[1..m].sort_unstable_by(f64::total_cmp);
    knots[m] = t_end;
    let mut count = 0;
    let (mut lo, mut vlo) = (0.0, d0);
    for (k, &hi) in knots.iter().enumerate().take(m + 1).skip(1) {
        let vhi = if k == m { d1 } else { horner(&d, hi) };
        if (vlo < 0.0 && vhi > 0.0) || (vlo > 0.0 && vhi < 0.0) {
            let mut ignored = 0;
            out[count] = root(&d, 0.0, (lo, vlo), (hi, vhi), &mut ignored);
            count += 1;
        }
        (lo, vlo) = (hi, vhi);
    }
    count
}

/// The real roots of a t² + b t + c (none, or two, equal for a double root; one when a = 0),
/// NaN for the ones that do not exist. Stable form: q = −(b + sign(b)√Δ)/2, roots q/a, c/q.
fn quadratic_roots(a: f64, b: f64, c: f64) -> [f64; 2] {
    if a == 0.0 {
        return [if b != 0.0 { -c / b } else { f64::NAN }, f64::NAN];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 || disc.is_nan() {
        return [f64::NAN; 2];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    [q / a, if q != 0.0 { c / q } else { f64::NAN }]
}

/// The root of p(t) = `k` in [a, b], where p − k has opposite signs (or a zero) at the ends
/// (`fa`, `fb`: p there): safeguarded Newton from the secant point, bisection whenever the
/// Newton point leaves the bracket. Counts its evaluations into `evaluations`.
#[inline(always)]
fn root(
    c: &[f64; 5],
    k: f64,
    (mut a, fa): (f64, f64),
    (mut b, fb): (f64, f64),
    evaluations: &mut u64,
) -> f64 {
    // g = s (p − k) rises through zero on [a, b].
    let s = if fb >= fa { 1.0 } else { -1.0 };
    let (ga, gb) = (s * (fa - k), s * (fb - k));
    if ga >= 0.0 {
        return a;
    }
    if gb <= 0.0 {
        return b;
    }
    let mut t = a + (b - a) * (ga / (ga - gb));
    if !(t > a && t < b) {
        t = 0.5 * (a + b);
    }
    for _ in 0..ROOT_ITERATIONS {
        let (v, slope) = horner_with_slope(c, t);
        *evaluations += 1;
        let g = s * (v - k);
        if g == 0.0 {
            return t;
        }
        if g < 0.0 {
            a = t;
        } else {
            b = t;
        }
        let newton = t - g / (s * slope);
        let next = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if (next - t).abs() <= ROOT_STEP || next <= a || next >= b {
            return next.clamp(a, b);
        }
        t = next;
    }
    t
}

/// Newton steps of one crossing from its guess before [`root`] takes over.
const NEWTON_STEPS: usize = 4;

/// The root of p(t) = `k` in (a, b), where p is monotone and p − k changes sign (`fa`, `fb`: p
/// at the ends), by Newton from `guess`, and 1/p′ near it (for the next crossing's guess).
/// When a Newton point leaves (a, b), or Newton has not settled after [`NEWTON_STEPS`], the
/// bracketed [`root`] answers.
#[inline(always)]
fn crossing(
    c: &[f64; 5],
    k: f64,
    guess: f64,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    evaluations: &mut u64,
) -> (f64, f64) {
    let mut t = guess;
    let mut inv_slope = f64::NAN;
    if t > a && t < b {
        for _ in 0..NEWTON_STEPS {
            let (v, slope) = horner_with_slope(c, t);
            *evaluations += 1;
            inv_slope = 1.0 / slope;
            let step = (v - k) * inv_slope;
            let next = t - step;
            if !(next > a && next < b) {
                break;
            }
            if step.abs() <= ROOT_STEP {
                return (next, inv_slope);
            }
            t = next;
        }
    }
    (root(c, k, (a, fa), (b, fb), evaluations), inv_slope)
}

/// The direction of a coordinate over a monotone part: +1, −1 or 0.
fn direction(from: f64, to: f64) -> i64 {
    i64::from(to > from) - i64::from(to < from)
}

/// The cell of coordinate `v` for a path moving in direction `dir` (the cell it is in just
/// after), clamped to [−1, n] (−1 and n stand for any cell outside).
fn cell_of(v: f64, dir: i64, n: usize) -> i64 {
    let c = if dir >= 0 { v.floor() } else { v.ceil() - 1.0 };
    c.clamp(-1.0, n as f64) as i64
}

/// The next face a coordinate in cell `i` moving in direction `dir` crosses before reaching
/// `end`, if it lies on the grid (faces 0 … n).
fn next_face(i: i64, dir: i64, n: usize, end: f64) -> Option<f64> {
    let k = match dir {
        1 => i + 1,
        -1 => i,
        _ => return None,
    };
    if k < 0 || k > n as i64 {
        return None;
    }
    let kf = k as f64;
    ((dir > 0 && kf < end) || (dir < 0 && kf > end)).then_some(kf)
}

/// One axis of the walk over a monotone part: its cell, direction, end (θ, value) and its next
/// face crossing (θ = ∞ when there is none before the part's end).
struct Axis<'a> {
    c: &'a [f64; 5],
    n: usize,
    cell: i64,
    dir: i64,
    end: (f64, f64),
    next_theta: f64,
    next_face: f64,
    /// 1/p′ near the last crossing (NaN before the first).
    inv_slope: f64,
}

impl<'a> Axis<'a> {
    /// The axis with coefficients `c` over a part from `start` to `end` (θ, value), on a grid
    /// of `n` cells along it.
    #[inline(always)]
    fn new(
        c: &'a [f64; 5],
        n: usize,
        start: (f64, f64),
        end: (f64, f64),
        evaluations: &mut u64,
    ) -> Self {
        let dir = direction(start.1, end.1);
        let mut axis = Self {
            c,
            n,
            cell: cell_of(start.1, dir, n),
            dir,
            end,
            next_theta: f64::INFINITY,
            next_face: 0.0,
            inv_slope: f64::NAN,
        };
        axis.find_next(start, evaluations);
        axis
    }

    /// The crossing after `from` (θ, value there). Its guess is a Newton step from the last
    /// crossing when there is one (its 1/p′ is known), else the secant point of the bracket.
    #[inline(always)]
    fn find_next(&mut self, from: (f64, f64), evaluations: &mut u64) {
        match next_face(self.cell, self.dir, self.n, self.end.1) {
            Some(k) => {
                let guess = if self.inv_slope.is_finite() {
                    from.0 + (k - from.1) * self.inv_slope
                } else {
                    from.0 + (self.end.0 - from.0) * ((k - from.1) / (self.end.1 - from.1))
                };
                self.next_face = k;
                (self.next_theta, self.inv_slope) =
                    crossing(self.c, k, guess, from, self.end, evaluations);
            }
            None => self.next_theta = f64::INFINITY,
        }
    }

    /// Cross the next face: one cell on, and the crossing after it.
    #[inline(always)]
    fn cross(&mut self, evaluations: &mut u64) {
        self.cell += self.dir;
        self.find_next((self.next_theta, self.next_face), evaluations);
    }

    #[inline(always)]
    fn inside(&self) -> bool {
        (self.cell as u64) < self.n as u64
    }
}

/// [`walk`] over one part [ta, tb] on which X and Y are monotone (`pa`, `pb`: the path at its
/// ends; `n`: the grid's columns and rows). Returns the evaluations spent.
fn walk_monotone(
    path: &CellPath,
    (ta, pa): (f64, [f64; 2]),
    (tb, pb): (f64, [f64; 2]),
    n: [usize; 2],
    visit: &mut impl FnMut(Piece),
) -> u64 {
    let outside =
        |i: usize| pa[i].max(pb[i]) < 0.0 || pa[i].min(pb[i]) >= n[i] as f64 || pa[i].is_nan();
    if outside(0) || outside(1) {
        return 0;
    }
    let mut evaluations = 0;
    let mut x = Axis::new(&path.x, n[0], (ta, pa[0]), (tb, pb[0]), &mut evaluations);
    let mut y = Axis::new(&path.y, n[1], (ta, pa[1]), (tb, pb[1]), &mut evaluations);
    let (mut t, mut p) = (ta, pa);
    // Each crossing moves one axis one cell towards its end: at most n + 1 per axis.
    for _ in 0..(n[0] + n[1] + 4) {
        let x_first = x.next_theta <= y.next_theta;
        let next = if x_first { x.next_theta } else { y.next_theta };
        // No crossing left: the part ends in the cell it is in.
        let last = next == f64::INFINITY;
        let (t1, q) = if last {
            (tb, pb)
        } else if x_first {
            (next, [x.next_face, horner(&path.y, next)])
        } else {
            (next, [horner(&path.x, next), y.next_face])
        };
        if t1 > t && x.inside() && y.inside() {
            visit(Piece {
                ix: x.cell as usize,
                iy: y.cell as usize,
                t0: t,
                t1,
                from: p,
                to: q,
            });
        }
        if last {
            break;
        }
        evaluations += 1;
        if x_first {
            x.cross(&mut evaluations);
        } else {
            y.cross(&mut evaluations);
        }
        (t, p) = (t1, q);
    }
    evaluations
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pieces(path: &CellPath, theta_end: f64, nx: usize, ny: usize) -> Vec<Piece> {
        let mut out = Vec::new();
        walk(path, theta_end, nx, ny, |p| out.push(p));
        out
    }

    fn line(from: [f64; 2], to: [f64; 2]) -> CellPath {
        CellPath {
            x: [from[0], to[0] - from[0], 0.0, 0.0, 0.0],
            y: [from[1], to[1] - from[1], 0.0, 0.0, 0.0],
        }
    }

    /// A straight path from (0.5, 0.5) to (2.5, 1.5) crosses x = 1 at θ = 1/4, y = 1 at 1/2 and
    /// x = 2 at 3/4: four pieces of a quarter each, in cells (0,0), (1,0), (1,1), (2,1).
    #[test]
    fn a_straight_path_is_cut_at_the_faces_it_crosses() {
        let got = pieces(&line([0.5, 0.5], [2.5, 1.5]), 1.0, 4, 4);
        let cells: Vec<(usize, usize)> = got.iter().map(|p| (p.ix, p.iy)).collect();
        assert_eq!(cells, vec![(0, 0), (1, 0), (1, 1), (2, 1)]);
        for (p, (t0, t1)) in got
            .iter()
            .zip([(0.0, 0.25), (0.25, 0.5), (0.5, 0.75), (0.75, 1.0)])
        {
            assert!(
                (p.t0 - t0).abs() < 1e-15 && (p.t1 - t1).abs() < 1e-15,
                "{p:?}"
            );
        }
        assert_eq!(got[1].from, [1.0, 0.75]);
    }

    /// The parts outside the grid leave nothing; the one inside keeps its share.
    #[test]
    fn the_parts_outside_the_grid_are_dropped() {
        let got = pieces(&line([-1.0, 0.5], [1.0, 0.5]), 1.0, 4, 4);
        assert_eq!(got.len(), 1);
        assert_eq!((got[0].ix, got[0].iy), (0, 0));
        assert!((got[0].t0 - 0.5).abs() < 1e-15 && got[0].t1 == 1.0);
        // Wholly outside, or not finite: nothing.
        assert!(pieces(&line([-3.0, 0.5], [-1.0, 0.7]), 1.0, 4, 4).is_empty());
        assert!(pieces(&line([0.5, 0.5], [f64::NAN, 0.7]), 1.0, 4, 4).is_empty());
        assert!(pieces(&line([0.5, 0.5], [1.5, 0.7]), f64::NAN, 4, 4).is_empty());
        // Finite coefficients whose sum overflows at the end of the step.
        let overflowing = CellPath {
            x: [0.5, 1e308, 1e308, 0.0, 0.0],
            y: [0.5, 0.0, 0.0, 0.0, 0.0],
        };
        assert!(pieces(&overflowing, 1.0, 4, 4).is_empty());
    }

    /// X(θ) = 0.5 + 4θ(1 − θ) rises to 1.5 at θ = ½ and falls back; Y fixed at 0.5. It crosses
    /// x = 1 where 4θ(1 − θ) = ½, θ = (1 ∓ 1/√2)/2, so cell (1, 0) holds it for 1/√2 of the step.
    #[test]
    fn a_path_that_turns_back_is_cut_at_its_turn_and_both_crossings() {
        let path = CellPath {
            x: [0.5, 4.0, -4.0, 0.0, 0.0],
            y: [0.5, 0.0, 0.0, 0.0, 0.0],
        };
        let got = pieces(&path, 1.0, 4, 4);
        let in_cell =
            |ix: usize| -> f64 { got.iter().filter(|p| p.ix == ix).map(|p| p.t1 - p.t0).sum() };
        // Each crossing is within K·ROOT_STEP² of the root, K = |X″/2X′| = 8/(2·2√2) there.
        let tol = 2.0 * std::f64::consts::SQRT_2 * ROOT_STEP * ROOT_STEP;
        let r = std::f64::consts::FRAC_1_SQRT_2;
        assert!((in_cell(1) - r).abs() < tol, "{}", in_cell(1));
        assert!((in_cell(0) - (1.0 - r)).abs() < tol, "{}", in_cell(0));
        let t_in = 0.5 * (1.0 - r);
        assert!(got.iter().any(|p| p.ix == 1 && (p.t0 - t_in).abs() < tol));
    }

    /// A path through a cell's corner: the piece of zero length between the two crossings is
    /// not reported, and the time still adds up.
    #[test]
    fn a_path_through_a_corner_goes_diagonally_on() {
        let got = pieces(&line([0.5, 0.5], [1.5, 1.5]), 1.0, 4, 4);
        let cells: Vec<(usize, usize)> = got.iter().map(|p| (p.ix, p.iy)).collect();
        assert_eq!(cells, vec![(0, 0), (1, 1)]);
        assert!((got[0].t1 - 0.5).abs() < 1e-15 && (got[1].t0 - 0.5).abs() < 1e-15);
    }

    /// Brute-force reference: the time in each cell from `samples` equal θ-intervals, each
    /// given to the cell of its midpoint (converges as 1/samples).
    fn sampled(path: &CellPath, theta_end: f64, nx: usize, ny: usize, samples: usize) -> Vec<f64> {
        let mut t = vec![0.0; nx * ny];
        let d = theta_end / samples as f64;
        for i in 0..samples {
            let [x, y] = path.at((i as f64 + 0.5) * d);
            if x >= 0.0 && y >= 0.0 && x < nx as f64 && y < ny as f64 {
                t[y as usize * nx + x as usize] += d;
            }
        }
        t
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// For any quartic path: the pieces are in order, each lies in its cell (its middle
        /// evaluates there), their times match a brute-force sampling of the path cell by
        /// cell, the time inside the grid is the whole range when the path never leaves it,
        /// and the displacements add up to the path's own.
        #[test]
        fn the_pieces_tile_the_path_and_match_a_fine_sampling(
            x in proptest::array::uniform5(-6.0f64..6.0),
            y in proptest::array::uniform5(-6.0f64..6.0),
            theta_end in 0.1f64..1.0,
        ) {
            let path = CellPath { x: [x[0] + 4.0, x[1], x[2], x[3], x[4]], y: [y[0] + 4.0, y[1], y[2], y[3], y[4]] };
            let (nx, ny) = (8, 8);
            let got = pieces(&path, theta_end, nx, ny);
            let mut cells = vec![0.0; nx * ny];
            let mut last = 0.0;
            for p in &got {
                prop_assert!(p.t0 >= last - 1e-15 && p.t1 > p.t0 && p.t1 <= theta_end);
                last = p.t1;
                let [xm, ym] = path.at(0.5 * (p.t0 + p.t1));
                prop_assert!(xm >= p.ix as f64 - 1e-9 && xm <= p.ix as f64 + 1.0 + 1e-9, "{p:?} x {xm}");
                prop_assert!(ym >= p.iy as f64 - 1e-9 && ym <= p.iy as f64 + 1.0 + 1e-9, "{p:?} y {ym}");
                let [xa, ya] = path.at(p.t0);
                let [xb, yb] = path.at(p.t1);
                prop_assert!((p.from[0] - xa).abs() < 1e-9 && (p.from[1] - ya).abs() < 1e-9);
                prop_assert!((p.to[0] - xb).abs() < 1e-9 && (p.to[1] - yb).abs() < 1e-9);
                cells[p.iy * nx + p.ix] += p.t1 - p.t0;
            }
            let reference = sampled(&path, theta_end, nx, ny, 200_000);
            let tol = 4.0 * theta_end / 200_000.0 * 8.0;
            for (i, (a, b)) in cells.iter().zip(&reference).enumerate() {
                prop_assert!((a - b).abs() <= tol, "cell {i}: {a} vs sampled {b}");
            }
            let stays = (0..=1000).all(|i| {
                let [px, py] = path.at(theta_end * i as f64 / 1000.0);
                px > 0.01 && py > 0.01 && px < 7.99 && py < 7.99
            });
            if stays {
                let total: f64 = got.iter().map(|p| p.t1 - p.t0).sum();
                prop_assert!((total - theta_end).abs() < 1e-13, "{total} vs {theta_end}");
                let moved: [f64; 2] = got.iter().fold([0.0, 0.0], |s, p| {
                    [s[0] + p.to[0] - p.from[0], s[1] + p.to[1] - p.from[1]]
                });
                let (a, b) = (path.at(0.0), path.at(theta_end));
                prop_assert!((moved[0] - (b[0] - a[0])).abs() < 1e-12);
                prop_assert!((moved[1] - (b[1] - a[1])).abs() < 1e-12);
            }
        }
    }

    /// The turning points of X = θ³ − 1.5θ² + 0.5θ (X′ = 3θ² − 3θ + ½: θ = ½ ∓ √3/6) and none for
    /// a monotone cubic.
    #[test]
    fn turning_points_are_the_sign_changes_of_the_slope() {
        let mut out = [0.0; 3];
        let c = [0.0, 0.5, -1.5, 1.0, 0.0];
        assert_eq!(turning_points(&c, 1.0, &mut out), 2);
        let s = 3f64.sqrt() / 6.0;
        assert!((out[0] - (0.5 - s)).abs() < 1e-15 && (out[1] - (0.5 + s)).abs() < 1e-15);
        assert_eq!(turning_points(&[0.0, 1.0, 0.0, 1.0, 0.0], 1.0, &mut out), 0);
        // X′ = 3(θ − ½)² ≥ 0 touches zero without changing sign: no turning point.
        assert_eq!(
            turning_points(&[0.0, 0.75, -1.5, 1.0, 0.0], 1.0, &mut out),
            0
        );
    }
}
