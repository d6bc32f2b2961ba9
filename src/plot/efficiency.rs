//! The η(Stk) figure of the S1 validation: the collection efficiency of a cylinder in potential
//! flow against the Stokes number, computed and converged, with the Israel & Rosner fit, the
//! Langmuir–Blodgett asymptote and the critical Stokes number.

use plotters::coord::Shift;
use plotters::coord::combinators::LogCoord;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::backend::{DrawResult, Figure, Format, SVG_ONLY, draw_legend};
use super::colour::{BLUE, GRID_LINE, ORANGE, RED};

/// The figure's data. The analytic curves are given as functions, sampled over the plotted
/// range; their labels come with them.
#[derive(Clone, Debug)]
pub struct EfficiencyFigure {
    /// (Stk, η) with the scene's integrator.
    pub computed: Vec<(f64, f64)>,
    /// (Stk, η) with the reference tolerance.
    pub reference: Vec<(f64, f64)>,
    /// Label of the computed curve (its integrator setting).
    pub computed_label: String,
    pub reference_label: String,
    /// A fit over all Stokes numbers (dashed).
    pub fit: Law,
    /// A large-Stk asymptote (dotted, drawn for Stk ≥ 1).
    pub asymptote: Law,
    /// The Stokes number below which no particle hits (a vertical line) and its label.
    pub critical_stokes: (f64, &'static str),
}

/// An analytic η(Stk) and its legend text.
#[derive(Clone, Copy, Debug)]
pub struct Law {
    pub label: &'static str,
    pub eta: fn(f64) -> f64,
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, RangedCoordf64>>;

impl Figure for EfficiencyFigure {
    const FORMATS: &'static [Format] = SVG_ONLY;

    fn size(&self) -> (u32, u32) {
        (1000, 680)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let all = self.computed.iter().chain(&self.reference);
        let x0 = all
            .clone()
            .map(|p| p.0)
            .fold(f64::INFINITY, f64::min)
            .min(0.1);
        let x1 = all.map(|p| p.0).fold(0.0, f64::max).max(1.0);
        let mut chart = ChartBuilder::on(root)
            .caption("Collection efficiency of a cylinder in potential flow (S1, Stokes drag, point contact)", ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(65)
            .build_cartesian_2d((x0 * 0.9..x1 * 1.1).log_scale(), 0.0..1.05)?;
        chart
            .configure_mesh()
            .x_desc("Stokes number Stk = τ_p U / R (–), τ_p = ρ_p d² / (18 μ)")
            .y_desc("collection efficiency η = hit band width / 2R (–)")
            .axis_desc_style(("sans-serif", 16))
            .label_style(("sans-serif", 14))
            .x_label_formatter(&|v| super::ticks::label(*v, *v))
            .y_label_formatter(&|v| super::ticks::label(*v, 1.0))
            .light_line_style(GRID_LINE)
            .draw()?;
        self.draw_analytic(&mut chart, x0, x1)?;
        let bs = ShapeStyle::from(&BLUE).stroke_width(2);
        chart
            .draw_series(LineSeries::new(self.computed.iter().copied(), bs))?
            .label(self.computed_label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], bs));
        chart.draw_series(
            self.computed
                .iter()
                .map(|&p| Circle::new(p, 2, BLUE.filled())),
        )?;
        chart
            .draw_series(
                self.reference
                    .iter()
                    .map(|&p| Cross::new(p, 6, ShapeStyle::from(&RED).stroke_width(2))),
            )?
            .label(self.reference_label.clone())
            .legend(move |(x, y)| {
                Cross::new((x + 10, y), 5, ShapeStyle::from(&RED).stroke_width(2))
            });
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 14)?;
        Ok(())
    }
}

impl EfficiencyFigure {
    /// The fit and the asymptote, sampled at 401 log-spaced Stokes numbers over the plotted
    /// range, and the critical Stokes number.
    fn draw_analytic<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        x0: f64,
        x1: f64,
    ) -> DrawResult<DB> {
        let n = 400;
        let fine: Vec<f64> = (0..=n)
            .map(|k| x0 * 0.9 * ((x1 * 1.1) / (x0 * 0.9)).powf(k as f64 / n as f64))
            .collect();
        let ir: Vec<(f64, f64)> = fine.iter().map(|&s| (s, (self.fit.eta)(s))).collect();
        let lb: Vec<(f64, f64)> = fine
            .iter()
            .filter(|&&s| s >= 1.0)
            .map(|&s| (s, (self.asymptote.eta)(s)))
            .collect();
        let orange = ShapeStyle::from(&ORANGE).stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(ir, 8, 5, orange))?
            .label(self.fit.label)
            // Drawn in the legend as on the chart: dashed, not solid.
            .legend(move |(x, y)| {
                plotters::element::DashedPathElement::new(vec![(x, y), (x + 24, y)], 8, 5, orange)
            });
        let grey = ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(lb, 3, 4, grey))?
            .label(self.asymptote.label)
            // Drawn in the legend as on the chart: dashed, not solid.
            .legend(move |(x, y)| {
                plotters::element::DashedPathElement::new(vec![(x, y), (x + 24, y)], 3, 4, grey)
            });
        let black = ShapeStyle::from(&BLACK).stroke_width(1);
        let (stk, label) = self.critical_stokes;
        chart
            .draw_series(LineSeries::new(vec![(stk, 0.0), (stk, 1.05)], black))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], black));
        Ok(())
    }
}
