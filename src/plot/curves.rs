//! The paper's Fig. 2, 3 and 4 (Tsirkunov, Panfilov & Klychnikov 1994) from the impact model:
//! each a [`Table`] of the curves and a [`LineChart`] of them.
//!
//! - Fig. 2: α against κ (eq. 8) at β, κ log-spaced 0.01..100 s/m, plus the asymptote α_l (the
//!   table's last row has κ = inf).
//! - Fig. 3: α_l against β (degrees) over each material's stick range β ≥ β* (eq. 10).
//! - Fig. 4: a_et, a_er, a_e against β for ω1 = 0 and one particle radius.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::backend::{DrawResult, Figure, Format, SVG_ONLY, draw_legend};
use super::colour::{BLUE, GREEN, GRID_LINE, RED};
use crate::impact::{ImpactModel, Material, alpha_limit, alpha_of_kappa, collide};
use crate::state::Vec2;

/// A table: column names and rows (`None` = empty cell).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Option<f64>>>,
}

/// One curve of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub dashed: bool,
}

/// A line chart: labels, ranges and curves.
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    pub title: String,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_log: bool,
    pub series: Vec<Series>,
}

/// One figure of the paper: its table and its chart.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperFigure {
    pub table: Table,
    pub chart: LineChart,
}

/// Eq. (8) has no root: Fig. 2 cannot be drawn for this material.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "eq. (8) has no root for {material} at V1 = {speed} m/s, β = {angle_deg}° (a_τ = {a_tau:.3})"
)]
pub struct NoRoot {
    pub material: String,
    pub speed: f64,
    pub angle_deg: f64,
    pub a_tau: f64,
}

/// Colours of the materials' curves, in order.
const COLORS: [RGBColor; 3] = [BLUE, RED, GREEN];

/// Fig. 2: α(κ) at V1, β (degrees) for each material, with the asymptote α_l.
pub fn fig2(mats: &[(&str, Material)], speed: f64, angle_deg: f64) -> Result<PaperFigure, NoRoot> {
    let beta = angle_deg.to_radians();
    let kappas: Vec<f64> = (0..=80)
        .map(|i| 10f64.powf(-2.0 + 0.05 * i as f64))
        .collect();
    let mut header = vec!["kappa_s_per_m".to_string()];
    let mut cols = vec![];
    let mut series = vec![];
    let mut y_max: f64 = 0.0;
    let mut y_min = f64::INFINITY;
    for (i, (name, m)) in mats.iter().enumerate() {
        let (a_n, a_tau) = (m.a_n(speed, beta), m.a_tau(beta));
        header.push(format!("alpha_{name}_rad"));
        let col: Vec<Option<f64>> = kappas
            .iter()
            .map(|&k| alpha_of_kappa(k, speed, beta, a_n, a_tau).ok())
            .collect();
        let al = alpha_limit(speed, beta, a_n, a_tau);
        let pts: Vec<(f64, f64)> = kappas
            .iter()
            .zip(&col)
            .filter_map(|(k, a)| a.map(|a| (*k, a)))
            .collect();
        if pts.is_empty() {
            return Err(NoRoot {
                material: name.to_string(),
                speed,
                angle_deg,
                a_tau,
            });
        }
        for p in &pts {
            y_max = y_max.max(p.1);
            y_min = y_min.min(p.1);
        }
        series.push(Series {
            label: name.to_string(),
            points: pts,
            color: COLORS[i % 3],
            dashed: false,
        });
        if let Some(al) = al {
            y_min = y_min.min(al);
            series.push(Series {
                label: format!("{name}: α_l = {al:.3} rad (κ → ∞)"),
                points: vec![(kappas[0], al), (kappas[kappas.len() - 1], al)],
                color: COLORS[i % 3],
                dashed: true,
            });
        }
        let mut col = col;
        col.push(al);
        cols.push(col);
    }
    let mut rows = vec![];
    for (j, k) in kappas
        .iter()
        .chain(std::iter::once(&f64::INFINITY))
        .enumerate()
    {
        let mut row = vec![Some(*k)];
        row.extend(cols.iter().map(|c| c[j]));
        rows.push(row);
    }
    let pad = 0.08 * (y_max - y_min).max(0.05);
    let chart = LineChart {
        title: format!("Fig. 2: α(κ) from eq. (8), V1 = {speed} m/s, β = {angle_deg}°"),
        x_label: "friction coefficient κ (s/m)",
        y_label: "angle α (rad)",
        x_range: (kappas[0], kappas[kappas.len() - 1]),
        y_range: ((y_min - pad).max(0.0), y_max + pad),
        x_log: true,
        series,
    };
    Ok(PaperFigure {
        table: Table { header, rows },
        chart,
    })
}

/// Fig. 3: α_l(β) over the stick range of each material.
pub fn fig3(mats: &[(&str, Material)], speed: f64) -> PaperFigure {
    let betas: Vec<f64> = (1..=900).map(|i| 0.1 * i as f64).collect();
    let mut header = vec!["beta_deg".to_string()];
    let mut cols = vec![];
    let mut series = vec![];
    let mut y_max: f64 = 0.0;
    for (i, (name, m)) in mats.iter().enumerate() {
        header.push(format!("alpha_l_{name}_rad"));
        let col: Vec<Option<f64>> = betas
            .iter()
            .map(|&bd| {
                let b = if bd == 90.0 {
                    std::f64::consts::FRAC_PI_2
                } else {
                    bd.to_radians()
                };
                let a_tau = m.a_tau(b);
                if a_tau > 5.0 / 7.0 {
                    return None;
                }
                alpha_limit(speed, b, m.a_n(speed, b), a_tau)
            })
            .collect();
        let pts: Vec<(f64, f64)> = betas
            .iter()
            .zip(&col)
            .filter_map(|(b, a)| a.map(|a| (*b, a)))
            .collect();
        let beta_star = switch_angle(m, pts.first().map(|p| p.0));
        for p in &pts {
            y_max = y_max.max(p.1);
        }
        series.push(Series {
            label: format!("{name} (β* ≈ {beta_star:.1}°)"),
            points: pts,
            color: COLORS[i % 3],
            dashed: false,
        });
        cols.push(col);
    }
    let rows = betas
        .iter()
        .enumerate()
        .map(|(j, b)| {
            std::iter::once(Some(*b))
                .chain(cols.iter().map(|c| c[j]))
                .collect()
        })
        .collect();
    let chart = LineChart {
        title: format!("Fig. 3: limiting angle α_l (eq. 10), V1 = {speed} m/s, stick range β ≥ β*"),
        x_label: "angle of incidence β (degrees from the wall)",
        y_label: "limiting angle α_l (rad)",
        x_range: (0.0, 90.0),
        y_range: (0.0, (y_max * 1.12).max(0.05)),
        x_log: false,
        series,
    };
    PaperFigure {
        table: Table { header, rows },
        chart,
    }
}

/// β* (degrees): where a_τ(β) = 5/7, the switch from slip to stick, solved by bisection between
/// the first stick grid point `first_stick` and the grid point before it (0.1° apart); NaN when
/// the material never sticks.
fn switch_angle(m: &Material, first_stick: Option<f64>) -> f64 {
    let Some(hi) = first_stick else {
        return f64::NAN;
    };
    let sticks = |deg: f64| m.a_tau(deg.to_radians()) <= 5.0 / 7.0;
    let (mut lo, mut hi) = ((hi - 0.1).max(0.0), hi);
    if sticks(lo) {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if sticks(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Fig. 4: energy restitution against β, ω1 = 0.
pub fn fig4(mat: (&str, Material), speed: f64, radius: f64) -> PaperFigure {
    let (name, m) = mat;
    let n = Vec2::new(0.0, 1.0);
    let betas: Vec<f64> = (1..=360).map(|i| 0.25 * i as f64).collect();
    let mut rows = vec![];
    let mut s = [vec![], vec![], vec![]];
    for &bd in &betas {
        let b = bd.to_radians();
        let ux = if bd == 90.0 { 0.0 } else { speed * b.cos() };
        let c = collide(
            &ImpactModel::Tsirkunov,
            &m,
            Vec2::new(ux, -speed * b.sin()),
            0.0,
            n,
            radius,
        );
        let r = c.record;
        rows.push(vec![Some(bd), Some(r.a_et), Some(r.a_er), Some(r.a_e)]);
        s[0].push((bd, r.a_et));
        s[1].push((bd, r.a_er));
        s[2].push((bd, r.a_e));
    }
    let [et, er, e] = s;
    let series = vec![
        Series {
            label: "a_et (translation)".into(),
            points: et,
            color: COLORS[0],
            dashed: false,
        },
        Series {
            label: "a_er (rotation)".into(),
            points: er,
            color: COLORS[1],
            dashed: false,
        },
        Series {
            label: "a_e (total)".into(),
            points: e,
            color: COLORS[2],
            dashed: false,
        },
    ];
    let chart = LineChart {
        title: format!(
            "Fig. 4: energy restitution, {name}, V1 = {speed} m/s, ω1 = 0, r = {radius:e} m"
        ),
        x_label: "angle of incidence β (degrees from the wall)",
        y_label: "energy restitution coefficient (–)",
        x_range: (0.0, 90.0),
        y_range: (0.0, 1.05),
        x_log: false,
        series,
    };
    let header = ["beta_deg", "a_et", "a_er", "a_e"]
        .map(String::from)
        .to_vec();
    PaperFigure {
        table: Table { header, rows },
        chart,
    }
}

impl Figure for LineChart {
    const FORMATS: &'static [Format] = SVG_ONLY;

    fn size(&self) -> (u32, u32) {
        (900, 620)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (y0, y1) = self.y_range;
        let (x0, x1) = self.x_range;
        if self.x_log {
            self.draw_on(root, (x0..x1).log_scale(), y0..y1)
        } else {
            self.draw_on(root, x0..x1, y0..y1)
        }
    }
}

impl LineChart {
    fn draw_on<DB: DrawingBackend, X>(
        &self,
        root: &DrawingArea<DB, Shift>,
        x: X,
        y: std::ops::Range<f64>,
    ) -> DrawResult<DB>
    where
        X: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(18)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 15))
            .x_label_formatter(&|v| {
                if self.x_log {
                    format!("{v}")
                } else {
                    super::ticks::label(*v, self.x_range.1 - self.x_range.0)
                }
            })
            .y_label_formatter(&|v| super::ticks::label(*v, self.y_range.1 - self.y_range.0))
            .light_line_style(GRID_LINE)
            .draw()?;
        for s in &self.series {
            let style = ShapeStyle::from(&s.color).stroke_width(if s.dashed { 1 } else { 2 });
            let label_style = style;
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(s.points.iter().copied(), 8, 6, style))?
                    .label(&s.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], label_style));
            } else {
                chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), style))?
                    .label(&s.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], label_style));
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 15)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::impact::BuiltinMaterial;

    #[test]
    fn fig3_gives_the_solved_switch_angle_not_the_next_grid_point() {
        let steel = BuiltinMaterial::Steel.material();
        let f = fig3(&[("steel", steel)], 200.0);
        let first = f.chart.series[0].points[0].0;
        let star = switch_angle(&steel, Some(first));
        // a_τ(β*) = 5/7, and β* lies within the 0.1° before the first stick grid point.
        assert!(
            (steel.a_tau(star.to_radians()) - 5.0 / 7.0).abs() < 1e-9,
            "{star}"
        );
        assert!(star <= first && star > first - 0.1, "{star} vs {first}");
        // The paper's value for steel: 10.5°.
        assert!(
            f.chart.series[0].label.contains("β* ≈ 10.5°"),
            "{}",
            f.chart.series[0].label
        );
    }
}
