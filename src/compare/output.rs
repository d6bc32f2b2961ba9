//! The files of a comparison: the table (CSV, JSON), the concentration fields (HDF5 for
//! ParaView when the VTKHDF writer is in the build) and the pictures ([`crate::plot`]).

use std::path::{Path, PathBuf};

use super::{Case, Comparison, table};
use crate::io::atomic::write_file;
use crate::io::vtkhdf::{SurfaceArray, write_cell_surface};
use crate::io::{IoError, Provenance};
use crate::plot::colour::RGBColor;
use crate::plot::heat::{Cells, HeatFigure, Scale};
use crate::plot::trajectories::{Layer, Overlay, Picture};
use crate::plot::{self, PlotError};
use crate::record::collect::GridSpec;
use crate::record::files::{blank_inside, concentration_surface};

/// Why a file of a comparison was not written (each names its file).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{}: cannot create the output directory: {source}", path.display())]
    CreateDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: cannot encode the table: {source}", path.display())]
    Json {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    /// A field to write does not have one value per grid cell.
    #[error("{}: field {name} has {len} values, the grid {cells}", path.display())]
    FieldLength {
        path: PathBuf,
        name: String,
        len: usize,
        cells: usize,
    },
    #[error(transparent)]
    Io(#[from] IoError),
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// What became of the field file (`NotAvailable` is for builds without an HDF5 writer).
#[derive(Clone, Debug, PartialEq)]
pub enum FieldsOutput {
    Written(PathBuf),
    /// Not written, and why.
    NotAvailable(String),
}

/// Write cell fields `arrays` (name, values in `iy * nx + ix` order) on `grid` to `path` as
/// the run's concentration file is written ([`crate::record::files::write_concentration`]): a
/// flat grid of the cells just below z = 0, one float64 cell array per field, NaN in the cells
/// `inside_body` marks, and the `inside_body` array itself.
pub fn write_fields(
    path: &Path,
    grid: &GridSpec,
    arrays: &[(&str, &[f64])],
    inside_body: &[u8],
    provenance: &Provenance,
) -> Result<FieldsOutput, OutputError> {
    let n = grid.nx * grid.ny;
    let lengths = arrays
        .iter()
        .map(|(name, a)| (*name, a.len()))
        .chain([("inside_body", inside_body.len())]);
    if let Some((name, len)) = lengths.into_iter().find(|&(_, len)| len != n) {
        return Err(OutputError::FieldLength {
            path: path.to_path_buf(),
            name: name.to_string(),
            len,
            cells: n,
        });
    }
    let blanked: Vec<Vec<f64>> = arrays
        .iter()
        .map(|(_, v)| {
            let mut v = v.to_vec();
            blank_inside(&mut v, 1, inside_body);
            v
        })
        .collect();
    let mask: Vec<f64> = inside_body.iter().map(|&m| f64::from(m)).collect();
    let mut cell_arrays: Vec<SurfaceArray<'_>> = arrays
        .iter()
        .zip(&blanked)
        .map(|(&(name, _), v)| SurfaceArray::f64(name, 1, v))
        .collect();
    cell_arrays.push(SurfaceArray::u8("inside_body", &mask));
    let surface = concentration_surface(grid);
    let written = write_cell_surface(path, &surface, &cell_arrays, provenance)?;
    Ok(FieldsOutput::Written(written))
}

/// (kind, path) of the files written, and notes about what was not written.
pub type Written = (Vec<(String, PathBuf)>, Vec<String>);

/// Write the table, the fields and the pictures into `dir` (created if missing). Returns
/// (kind, path) of what was written, and notes about what was not.
pub fn write_all(c: &Comparison, dir: &Path) -> Result<Written, OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::CreateDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = write_tables(c, dir)?;
    let mut notes = Vec::new();
    match write_concentration(c, dir)? {
        FieldsOutput::Written(p) => written.push(("concentration".to_string(), p)),
        FieldsOutput::NotAvailable(note) => notes.push(note),
    }
    written.extend(write_heat_maps(c, dir)?);
    written.extend(write_trajectories(c, dir)?);
    written.extend(write_erosion(c, dir)?);
    Ok((written, notes))
}

/// A case's name in a legend: its scene and impact model (two scenes often share a name).
fn label(tag: &str, c: &Case) -> String {
    format!("{tag}: {} ({})", c.scene_name, c.impact_model)
}

/// The erosion rate along the walls of A, B and A − B for one model both scenes name.
pub fn erosion_chart(c: &Comparison, model: &str) -> Option<plot::curves::LineChart> {
    use plot::colour::{BLUE, GREEN, RED};
    let a = c.a.erosion.iter().find(|e| e.model == model)?;
    let b = c.b.erosion.iter().find(|e| e.model == model)?;
    if a.rate.len() != b.rate.len() {
        return None; // different walls: no element-by-element difference
    }
    let diff: Vec<f64> = a.rate.iter().zip(&b.rate).map(|(x, y)| x - y).collect();
    let curve = |label: String, v: &[f64], color, dashed| plot::curves::Series {
        label,
        points: a.along.iter().copied().zip(v.iter().copied()).collect(),
        color,
        dashed,
    };
    let all = a.rate.iter().chain(&b.rate).chain(&diff);
    let (lo, hi) = all.fold((0.0f64, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    let pad = 0.05 * (hi - lo).max(f64::MIN_POSITIVE);
    Some(plot::curves::LineChart {
        title: format!("erosion rate along the walls, {model} model"),
        x_label: "position along the body outlines (m)",
        y_label: "erosion rate (kg/(m²·s))",
        x_range: (
            0.0,
            a.along.last().copied().unwrap_or(1.0).max(1e-12) * 1.02,
        ),
        y_range: (lo - pad, hi + pad),
        x_log: false,
        series: vec![
            curve(label("A", &c.a), &a.rate, BLUE, false),
            curve(label("B", &c.b), &b.rate, RED, false),
            curve("A − B".to_string(), &diff, GREEN, true),
        ],
    })
}

/// `erosion_<model>.svg` for every erosion model both scenes name.
fn write_erosion(c: &Comparison, dir: &Path) -> Result<Vec<(String, PathBuf)>, OutputError> {
    let mut written = Vec::new();
    for e in &c.a.erosion {
        if let Some(chart) = erosion_chart(c, &e.model) {
            let p = dir.join(format!("erosion_{}.svg", e.model));
            plot::save(&chart, &p)?;
            written.push((format!("erosion_{}", e.model), p));
        }
    }
    Ok(written)
}

/// `comparison.csv` and `comparison.json`.
fn write_tables(c: &Comparison, dir: &Path) -> Result<Vec<(String, PathBuf)>, OutputError> {
    let put = |name: &str, bytes: &[u8]| write_file(&dir.join(name), bytes);
    let csv = put("comparison.csv", table::csv(c).as_bytes())?;
    let json =
        serde_json::to_string_pretty(&table::json(c)).map_err(|source| OutputError::Json {
            path: dir.join("comparison.json"),
            source,
        })?;
    let json = put("comparison.json", json.as_bytes())?;
    Ok(vec![
        ("table_csv".to_string(), csv),
        ("table_json".to_string(), json),
    ])
}

/// `concentration.hdf`: the incident, reflected and total fields of A and B and A − B.
fn write_concentration(c: &Comparison, dir: &Path) -> Result<FieldsOutput, OutputError> {
    let (ta, tb) = (c.a.fields.total(), c.b.fields.total());
    let (di, dr, dt) = c.difference();
    let arrays: Vec<(&str, &[f64])> = vec![
        ("incident_a", &c.a.fields.incident),
        ("reflected_a", &c.a.fields.reflected),
        ("total_a", &ta),
        ("incident_b", &c.b.fields.incident),
        ("reflected_b", &c.b.fields.reflected),
        ("total_b", &tb),
        ("incident_a_minus_b", &di),
        ("reflected_a_minus_b", &dr),
        ("total_a_minus_b", &dt),
    ];
    let mut prov = Provenance::now(c.scene_text.0.clone(), Provenance::this_command_line());
    prov.extra.push(("scene_b".into(), c.scene_text.1.clone()));
    prov.extra.push((
        "scene_paths".into(),
        format!("A = {}, B = {}", c.scene_paths.0, c.scene_paths.1),
    ));
    prov.extra.push((
        "normalisation".into(),
        format!(
            "{}; suffix _a: scene A, _b: scene B, _a_minus_b: A - B",
            c.normalisation
        ),
    ));
    write_fields(
        &dir.join("concentration.hdf"),
        &c.grid,
        &arrays,
        &c.inside_body,
        &prov,
    )
}

/// The heat-map cells of a concentration grid.
fn cells(g: &GridSpec) -> Cells {
    Cells {
        nx: g.nx,
        ny: g.ny,
        min: (g.min.x, g.min.y),
        max: (g.max.x, g.max.y),
    }
}

/// `concentration_a.png`, `concentration_b.png` (one log scale for both: 3 decades below the
/// larger maximum) and `concentration_difference.png` (linear, clipped at the 99th percentile
/// of |A − B| over the cells that differ).
fn write_heat_maps(c: &Comparison, dir: &Path) -> Result<Vec<(String, PathBuf)>, OutputError> {
    let mut written = Vec::new();
    let (ta, tb) = (c.a.fields.total(), c.b.fields.total());
    let vmax = ta.iter().chain(&tb).copied().fold(0.0, f64::max);
    let log = Scale::Log {
        min: (vmax * 1e-3).max(1e-12),
        max: vmax.max(1e-9),
    };
    for (case, tot, tag) in [(&c.a, &ta, "a"), (&c.b, &tb, "b")] {
        let fig = HeatFigure {
            title: format!(
                "{} ({}): particle concentration, {} particles",
                case.scene_name, case.impact_model, c.particles
            ),
            grid: cells(&c.grid),
            panels: vec![
                (
                    "reflected (after ≥ 1 impact)".into(),
                    &case.fields.reflected,
                ),
                ("total".into(), tot),
            ],
            bodies: &c.bodies,
            scale: log,
            bar_label: "n/n∞ (log)".into(),
        };
        let p = dir.join(format!("concentration_{tag}.png"));
        plot::save(&fig, &p)?;
        written.push((format!("concentration_{tag}"), p));
    }
    let (_, dr, dt) = c.difference();
    let lim = clip_limit(&dr, &dt);
    let fig = HeatFigure {
        title: format!("A − B: {} minus {}", c.a.scene_name, c.b.scene_name),
        grid: cells(&c.grid),
        panels: vec![
            ("reflected, A − B".into(), &dr),
            ("total, A − B".into(), &dt),
        ],
        bodies: &c.bodies,
        scale: Scale::Diverging { lim },
        bar_label: format!("Δ n/n∞ (clipped ±{lim:.2})"),
    };
    let p = dir.join("concentration_difference.png");
    plot::save(&fig, &p)?;
    written.push(("concentration_difference".to_string(), p));
    Ok(written)
}

/// Colour of scene A and scene B trajectories.
pub const COLOUR_A: RGBColor = RGBColor(200, 30, 40);
pub const COLOUR_B: RGBColor = RGBColor(30, 80, 200);

/// The same particles' trajectories in A (red) and B (blue, drawn first), bodies on top.
pub fn overlay(c: &Comparison) -> Overlay<'_> {
    Overlay {
        title: format!(
            "same {} particles: A = {} (red), B = {} (blue)",
            c.a.tracks.len(),
            c.a.scene_name,
            c.b.scene_name
        ),
        min: c.domain.0,
        max: c.domain.1,
        bodies: &c.bodies,
        layers: vec![layer(&c.b, COLOUR_B), layer(&c.a, COLOUR_A)],
    }
}

fn layer(case: &Case, colour: RGBColor) -> Layer<'_> {
    Layer {
        name: case.scene_name.as_str(),
        colour,
        tracks: case.tracks.iter().map(|t| t.points.as_slice()).collect(),
    }
}

/// The spin-coloured picture of one case.
pub fn spin_picture(c: &Comparison, case: &Case) -> Picture {
    Picture {
        title: format!(
            "{} ({}): trajectories coloured by spin",
            case.scene_name, case.impact_model
        ),
        min: c.domain.0,
        max: c.domain.1,
        bodies: c.bodies.clone(),
        trajectories: case.tracks.iter().map(|t| t.points.clone()).collect(),
        impacts: case.impact_points.clone(),
    }
}

/// `trajectories_overlay.{png,svg}` and `trajectories_spin_{a,b}.png`.
fn write_trajectories(c: &Comparison, dir: &Path) -> Result<Vec<(String, PathBuf)>, OutputError> {
    let mut written = Vec::new();
    let overlay = overlay(c);
    for ext in ["png", "svg"] {
        let p = dir.join(format!("trajectories_overlay.{ext}"));
        plot::save(&overlay, &p)?;
        written.push((format!("trajectories_overlay_{ext}"), p));
    }
    for (case, tag) in [(&c.a, "a"), (&c.b, "b")] {
        let p = dir.join(format!("trajectories_spin_{tag}.png"));
        plot::save(&spin_picture(c, case), &p)?;
        written.push((format!("trajectories_spin_{tag}"), p));
    }
    Ok(written)
}

/// 99th percentile of |v| over the non-zero values of both arrays (1 if all are zero).
fn clip_limit(a: &[f64], b: &[f64]) -> f64 {
    let mut v: Vec<f64> = a
        .iter()
        .chain(b)
        .map(|x| x.abs())
        .filter(|x| *x > 0.0 && x.is_finite())
        .collect();
    if v.is_empty() {
        return 1.0;
    }
    v.sort_by(f64::total_cmp);
    super::stats::quantile_sorted(&v, 0.99)
}
