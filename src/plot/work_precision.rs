//! The work-precision diagram: the error of each integrator against its wall time, log–log,
//! one panel per kind of error, with the reference's own error as a dashed line.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::backend::{DrawResult, Figure, Format, SVG_ONLY, draw_legend};
use super::colour::GRID_LINE;

/// The diagram's data: up to four panels in a 2 × 2 layout under a title and one legend.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkPrecision {
    pub title: String,
    /// The lines of every panel, in legend order: name and colour.
    pub series: Vec<(String, RGBColor)>,
    /// Legend text of the dashed line under the title.
    pub check_legend: String,
    /// Legend text of the dashed line in each panel.
    pub check_label: String,
    pub panels: Vec<Panel>,
    /// Lines of text for the fourth quarter when fewer than four panels are drawn.
    pub notes: Vec<String>,
}

/// One panel: the points of every series and the reference's own error.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub title: &'static str,
    pub y_label: &'static str,
    /// (index into [`WorkPrecision::series`], wall time (s), error), in drawing order; points
    /// that are not positive and finite cannot be shown on the log axes and are left out.
    pub points: Vec<(usize, f64, f64)>,
    /// The reference's own error (drawn dashed across the panel when positive).
    pub check: Option<f64>,
}

const GREY: RGBColor = RGBColor(90, 90, 90);

impl Figure for WorkPrecision {
    const FORMATS: &'static [Format] = SVG_ONLY;

    fn size(&self) -> (u32, u32) {
        (1300, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(70);
        self.draw_heading(&top)?;
        let areas = body.split_evenly((2, 2));
        for (panel, area) in self.panels.iter().zip(areas.iter()) {
            self.draw_panel(panel, area)?;
        }
        if self.panels.len() < 4 {
            let area = &areas[3];
            for (k, line) in self.notes.iter().enumerate() {
                area.draw_text(
                    line,
                    &("sans-serif", 16).into_text_style(area),
                    (40, 60 + 28 * k as i32),
                )?;
            }
        }
        Ok(())
    }
}

impl WorkPrecision {
    /// The title and, under it, one legend for all panels.
    fn draw_heading<DB: DrawingBackend>(&self, top: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        top.draw_text(
            &self.title,
            &("sans-serif", 22).into_text_style(top),
            (20, 8),
        )?;
        let mut x = 20;
        for (name, colour) in &self.series {
            let style = ShapeStyle::from(colour).stroke_width(3);
            top.draw(&PathElement::new(vec![(x, 50), (x + 30, 50)], style))?;
            top.draw_text(name, &("sans-serif", 17).into_text_style(top), (x + 36, 41))?;
            x += 150;
        }
        let grey = ShapeStyle::from(&GREY).stroke_width(1);
        top.draw(&PathElement::new(vec![(x, 50), (x + 10, 50)], grey))?;
        top.draw(&PathElement::new(vec![(x + 16, 50), (x + 26, 50)], grey))?;
        top.draw_text(
            &self.check_legend,
            &("sans-serif", 17).into_text_style(top),
            (x + 36, 41),
        )?;
        Ok(())
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &Panel,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult<DB> {
        let pts: Vec<(usize, f64, f64)> = panel
            .points
            .iter()
            .copied()
            .filter(|&(_, w, v)| v > 0.0 && v.is_finite() && w > 0.0 && w.is_finite())
            .collect();
        if pts.is_empty() {
            return Ok(());
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
        for &(_, w, v) in &pts {
            x0 = x0.min(w);
            x1 = x1.max(w);
            y0 = y0.min(v);
            y1 = y1.max(v);
        }
        let check = panel.check.filter(|v| *v > 0.0);
        if let Some(cv) = check {
            y0 = y0.min(cv);
            y1 = y1.max(cv);
        }
        let (x0, x1) = (x0 / 1.5, x1 * 1.5);
        let (y0, y1) = (y0 / 3.0, y1 * 3.0);
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 19))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("wall-clock time of the particle set, 1 thread (s)")
            .y_desc(panel.y_label)
            .axis_desc_style(("sans-serif", 15))
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .light_line_style(GRID_LINE)
            .draw()?;
        for (k, (_, colour)) in self.series.iter().enumerate() {
            let line: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.0 == k)
                .map(|p| (p.1, p.2))
                .collect();
            if line.is_empty() {
                continue;
            }
            let style = ShapeStyle::from(colour).stroke_width(2);
            chart.draw_series(LineSeries::new(line.iter().copied(), style))?;
            chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        }
        if let Some(cv) = check {
            let grey = ShapeStyle::from(&GREY).stroke_width(1);
            chart
                .draw_series(DashedLineSeries::new(vec![(x0, cv), (x1, cv)], 6, 5, grey))?
                .label(&self.check_label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
            // The panel's only labelled series: without it there is no legend box to draw
            // (an empty one was drawn on the η panel, which has no reference line).
            draw_legend(&mut chart, SeriesLabelPosition::LowerLeft, 13)?;
        }
        Ok(())
    }
}
