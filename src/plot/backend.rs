//! The one place where a figure meets a file: the format chosen by the file's extension, the
//! plotters backend for it, and the presentation of the finished drawing.

use std::error::Error;
use std::fmt;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::PlotError;

/// A picture file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text, exact coordinates).
    Svg,
    /// Portable network graphics (pixels).
    Png,
}

// The names are the file extensions (lower case, without the dot).
name_table!(unit Format {
    Svg => "svg",
    Png => "png",
});

impl Format {
    /// The format of `path` by its extension (any case), if it is one of `allowed`.
    pub fn of_path(path: &Path, allowed: &'static [Format]) -> Result<Format, PlotError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        allowed
            .iter()
            .copied()
            .find(|f| ext.eq_ignore_ascii_case(f.name()))
            .ok_or_else(|| PlotError::Extension {
                path: path.to_path_buf(),
                allowed: Formats(allowed),
            })
    }
}

/// A list of formats, shown as `.svg or .png`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Formats(pub &'static [Format]);

impl fmt::Display for Formats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, format) in self.0.iter().enumerate() {
            match k {
                0 => {}
                k if k + 1 == self.0.len() => f.write_str(" or ")?,
                _ => f.write_str(", ")?,
            }
            write!(f, ".{}", format.name())?;
        }
        Ok(())
    }
}

/// Figures that can be written as SVG or PNG.
pub const SVG_OR_PNG: &[Format] = Format::ALL;
/// Figures that are written as SVG only (line charts read best scaled).
pub const SVG_ONLY: &[Format] = &[Format::Svg];

/// What drawing on backend `DB` can fail with.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The legend box of the labelled series of `chart`, as every chart of the crate draws it:
/// at `position`, white at 90 % over the plot, a black border, sans-serif of `font_px`.
pub fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_px: u32,
) -> DrawResult<DB>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", font_px))
        .draw()
}

/// A figure: its formats, its size, and how it is drawn on any plotters backend.
pub trait Figure {
    /// The formats this figure can be written in.
    const FORMATS: &'static [Format];

    /// Size of the picture (pixels; SVG user units).
    fn size(&self) -> (u32, u32);

    /// Draw the figure on `root` (not yet presented).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;

    /// Whether `path` names a file this figure can be written to: check this before the work
    /// that makes the figure's data starts.
    fn check_path(path: &Path) -> Result<Format, PlotError>
    where
        Self: Sized,
    {
        Format::of_path(path, Self::FORMATS)
    }
}

/// Draw `figure` into the file `path`, in the format its extension names.
///
/// The file is created first, so that a path that cannot be written (no such directory, a
/// directory, no permission) fails with the operating system's reason rather than plotters'.
pub fn save<F: Figure>(figure: &F, path: &Path) -> Result<(), PlotError> {
    let format = F::check_path(path)?;
    std::fs::File::create(path).map_err(|source| PlotError::Create {
        path: path.to_path_buf(),
        source,
    })?;
    let size = figure.size();
    let drawn = match format {
        Format::Svg => present(figure, SVGBackend::new(path, size).into_drawing_area()),
        Format::Png => present(figure, BitMapBackend::new(path, size).into_drawing_area()),
    };
    drawn.map_err(|source| PlotError::Draw {
        path: path.to_path_buf(),
        source,
    })
}

fn present<F: Figure, DB: DrawingBackend>(
    figure: &F,
    root: DrawingArea<DB, Shift>,
) -> Result<(), Box<dyn Error + Send + Sync>>
where
    DB::ErrorType: 'static,
{
    figure.draw(&root)?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_chooses_the_format_in_any_case() {
        let f = |p: &str| Format::of_path(Path::new(p), SVG_OR_PNG).ok();
        assert_eq!(f("a/b.svg"), Some(Format::Svg));
        assert_eq!(f("b.PNG"), Some(Format::Png));
        assert_eq!(f("b.Svg"), Some(Format::Svg));
        assert_eq!(f("b.pdf"), None);
        assert_eq!(f("b"), None);
        assert_eq!(f("svg"), None);
        assert_eq!(
            Format::of_path(Path::new("x.png"), SVG_ONLY).ok(),
            None,
            "a PNG is refused where only SVG is written"
        );
    }

    #[test]
    fn a_refused_extension_names_the_path_once_and_the_allowed_ones() {
        let e = Format::of_path(Path::new("out/x.pdf"), SVG_OR_PNG).unwrap_err();
        assert_eq!(
            e.to_string(),
            "out/x.pdf: cannot write a picture as .pdf; allowed extensions: .svg or .png"
        );
        let e = Format::of_path(Path::new("out/x"), SVG_ONLY).unwrap_err();
        assert_eq!(
            e.to_string(),
            "out/x: cannot write a picture to a file without an extension; allowed extensions: .svg"
        );
    }

    #[test]
    fn formats_are_listed_with_commas_and_a_final_or() {
        const THREE: &[Format] = &[Format::Svg, Format::Png, Format::Svg];
        assert_eq!(Formats(THREE).to_string(), ".svg, .png or .svg");
        assert_eq!(Formats(SVG_ONLY).to_string(), ".svg");
    }
}
