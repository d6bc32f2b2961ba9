//! Concentration n/n∞ on a grid, per population, from the tracker's residence contributions.
//!
//! ## Normalisation
//!
//! The fields come from [`crate::record::concentration::ConcentrationGrid`], the one
//! normalisation of the program (see its module docs): n/n∞ = Σ_i w_i dt_i / A with
//! w_i = U_i L/N the flux share of particle i (U_i its normal injection speed). This module
//! only reads the fields: peaks and the reflected-layer width.

use serde::Serialize;

use crate::record::collect::GridSpec;
use crate::record::concentration::ConcentrationGrid;

/// The two populations and their sum.
#[derive(Clone, Debug, PartialEq)]
pub struct Fields {
    pub grid: GridSpec,
    /// Particles that have not hit a wall yet (n/n∞), `iy * nx + ix`.
    pub incident: Vec<f64>,
    /// Particles after ≥ 1 impact (n/n∞).
    pub reflected: Vec<f64>,
}

impl Fields {
    /// The n/n∞ fields of an accumulated concentration grid.
    pub fn from_grid(g: &ConcentrationGrid) -> Self {
        Self {
            grid: g.grid,
            incident: g.incident().concentration,
            reflected: g.reflected().concentration,
        }
    }

    /// Zero fields on `grid`.
    pub fn zeros(grid: GridSpec) -> Self {
        let n = grid.nx * grid.ny;
        Self {
            grid,
            incident: vec![0.0; n],
            reflected: vec![0.0; n],
        }
    }

    /// Incident + reflected.
    pub fn total(&self) -> Vec<f64> {
        self.incident
            .iter()
            .zip(&self.reflected)
            .map(|(a, b)| a + b)
            .collect()
    }

    /// Centre of cell (ix, iy) (m).
    pub fn centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        self.grid.centre(ix, iy)
    }
}

/// The largest value of a field over the cells whose centre is at x < `x_below` (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// n/n∞.
    pub value: f64,
    /// Centre of the cell (m).
    pub x: f64,
    pub y: f64,
}

/// Cells whose value is within this fraction of the largest count as tied with it: in a scene
/// symmetric about y = 0 the mirror-image cells differ only by rounding, and which of them
/// came out larger would otherwise be decided by the last bits of the summation.
pub const PEAK_TIE_REL: f64 = 1e-6;

/// The peak of `values` over cells with centre x < `x_below`; `None` if there is none or all
/// are zero. Of the cells tied with the largest value ([`PEAK_TIE_REL`]) the one with the
/// largest y is taken, then the smallest x; the value is that cell's own.
pub fn peak_upstream(f: &Fields, values: &[f64], x_below: f64) -> Option<Peak> {
    let cells = || {
        (0..f.grid.ny).flat_map(move |iy| {
            (0..f.grid.nx).filter_map(move |ix| {
                let (x, y) = f.centre(ix, iy);
                let v = values[iy * f.grid.nx + ix];
                (x < x_below && v > 0.0).then_some(Peak { value: v, x, y })
            })
        })
    };
    let top = cells().map(|c| c.value).fold(0.0, f64::max);
    let tied = top * (1.0 - PEAK_TIE_REL);
    cells()
        .filter(|c| c.value >= tied)
        .reduce(|b, c| if (c.y, -c.x) > (b.y, -b.x) { c } else { b })
}

/// The reflected layer on the stagnation line.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Layer {
    /// Distance from the body's leading edge upstream to where the band-mean reflected n/n∞
    /// falls below `threshold` × its peak, going upstream from the peak (m).
    pub width: f64,
    /// The band-mean peak (n/n∞) and the x of its column centre (m).
    pub peak: f64,
    pub peak_x: f64,
    /// The grid ended before the concentration fell below the threshold: `width` is a lower
    /// bound.
    pub reaches_grid_edge: bool,
}

/// Reflected-layer width. For every grid column with centre x < `x_le` (upstream of the
/// leading edge), average the reflected field over the rows whose centre has
/// |y − `y_axis`| ≤ `half_band`; find the column of the largest mean; walk upstream from it to
/// the first column whose mean is below `threshold` × peak; interpolate linearly between the
/// two column centres for the x where the mean equals the threshold. Width = `x_le` − that x.
/// `None` when no reflected particle is in the band upstream of the body.
pub fn layer_width(
    f: &Fields,
    x_le: f64,
    y_axis: f64,
    half_band: f64,
    threshold: f64,
) -> Option<Layer> {
    let g = f.grid;
    let rows: Vec<usize> = (0..g.ny)
        .filter(|&iy| (f.centre(0, iy).1 - y_axis).abs() <= half_band)
        .collect();
    if rows.is_empty() {
        return None;
    }
    let cols: Vec<(f64, f64)> = (0..g.nx)
        .map(|ix| {
            (
                f.centre(ix, 0).0,
                rows.iter()
                    .map(|&iy| f.reflected[iy * g.nx + ix])
                    .sum::<f64>()
                    / rows.len() as f64,
            )
        })
        .take_while(|&(x, _)| x < x_le)
        .collect();
    let (ipk, &(peak_x, peak)) = cols
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    if peak <= 0.0 {
        return None;
    }
    let thr = threshold * peak;
    for i in (0..ipk).rev() {
        let (x0, c0) = cols[i];
        if c0 < thr {
            let (x1, c1) = cols[i + 1];
            let x = x0 + (thr - c0) / (c1 - c0) * (x1 - x0);
            return Some(Layer {
                width: x_le - x,
                peak,
                peak_x,
                reaches_grid_edge: false,
            });
        }
    }
    Some(Layer {
        width: x_le - g.min.x,
        peak,
        peak_x,
        reaches_grid_edge: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::Point2;

    fn grid() -> GridSpec {
        GridSpec {
            nx: 10,
            ny: 4,
            min: Point2::new(-1.0, -0.2),
            max: Point2::new(0.0, 0.2),
        }
    }

    #[test]
    fn layer_width_interpolates_the_threshold() {
        // Columns at x = −0.95, −0.85, …, −0.05; reflected mean 0 up to x = −0.55, then
        // c(x) rising linearly to 1 at the last column; threshold 0.05 of the peak.
        let mut f = Fields::zeros(grid());
        for ix in 0..10 {
            let (x, _) = f.centre(ix, 0);
            let c = if x > -0.5 { (x + 0.55) / 0.5 } else { 0.0 };
            for iy in 0..4 {
                f.reflected[iy * 10 + ix] = c;
            }
        }
        // Peak column x = −0.05 (c = 1); walking upstream, the first column below 0.05 is
        // x = −0.55 (c = 0), the next one downstream x = −0.45 with c = 0.2: the threshold
        // is crossed at x = −0.55 + 0.05/0.2 · 0.1 = −0.525. With x_le = 0: width 0.525.
        let l = layer_width(&f, 0.0, 0.0, 0.2, 0.05).unwrap();
        assert!((l.width - 0.525).abs() < 1e-12, "{l:?}");
        assert!((l.peak - 1.0).abs() < 1e-12 && !l.reaches_grid_edge);
    }

    #[test]
    fn layer_without_reflected_particles_is_none() {
        let f = Fields::zeros(grid());
        assert_eq!(layer_width(&f, 0.0, 0.0, 0.2, 0.05), None);
    }

    #[test]
    fn peak_upstream_ignores_downstream_cells() {
        let mut f = Fields::zeros(grid());
        f.reflected[9] = 5.0; // x = −0.05
        f.reflected[3] = 2.0; // x = −0.65
        let p = peak_upstream(&f, &f.reflected.clone(), -0.1).unwrap();
        assert_eq!(p.value, 2.0);
        assert!((p.x + 0.65).abs() < 1e-12);
    }

    #[test]
    fn of_two_mirror_cells_tied_to_rounding_the_upper_one_is_the_peak_either_way() {
        let g = grid();
        let nx = g.nx;
        assert!(g.ny >= 2, "the test grid needs two rows");
        for (lower, upper) in [(3.0, 3.0 * (1.0 - 1e-12)), (3.0 * (1.0 - 1e-12), 3.0)] {
            let mut f = Fields::zeros(g);
            f.reflected[2] = lower; // row 0
            f.reflected[nx + 2] = upper; // row 1, same column
            let p = peak_upstream(&f, &f.reflected.clone(), f64::INFINITY).unwrap();
            assert_eq!((p.x, p.y), f.centre(2, 1));
            assert_eq!(p.value, upper);
        }
        // A value larger by more than the tie fraction wins wherever it is.
        let mut f = Fields::zeros(g);
        f.reflected[2] = 3.0;
        f.reflected[nx + 2] = 3.0 * (1.0 - 1e-3);
        let p = peak_upstream(&f, &f.reflected.clone(), f64::INFINITY).unwrap();
        assert_eq!(
            (p.x, p.y, p.value),
            (f.centre(2, 0).0, f.centre(2, 0).1, 3.0)
        );
    }
}
