//! A flat grid of rectangular cells with values per cell: a VTKHDF 1.0 `UnstructuredGrid` of
//! VTK_QUAD cells that share their corner points ([`write_cell_surface`],
//! [`read_cell_surface`]). ParaView 5.11 opens it as a Surface and colours it by cell data;
//! its cells are exactly the grid's cells, so the picture covers `min`–`max` edge to edge.
//!
//! Why not ImageData with cell data: ParaView 5.11's reader aborts on a one-cell-thick
//! ImageData with cell arrays and hangs on a flat one (tried: nz = 1, 2, 3 node layers).
//!
//! # Layout
//! - `Points`: the (nx + 1)(ny + 1) cell corners, x fastest: point `j·(nx + 1) + i` is at
//!   `(x_i, y_j, z)` with `x_i = min.x + (max.x − min.x)·i/nx` (the same for y), all at one
//!   height `z`;
//! - cell `j·nx + i` (column i, row j) is a VTK_QUAD with corners
//!   `(i, j), (i+1, j), (i+1, j+1), (i, j+1)` (counter-clockwise seen from +z, normal +z);
//! - `CellData` arrays, one tuple per cell in the same order; `PointData` is empty.
//!
//! Every dataset is chunked with shuffle + deflate like the streamed files; the file is
//! written whole under `<name>.tmp` and renamed, and carries `complete = 1`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hdf5::File;

use super::batch::ArrayData;
use super::chunks::Tail;
use super::h5::{
    append_column, append_rows, create_file, create_resizable, create_resizable_as, create_root,
    write_provenance,
};
use super::reader::{ReadArray, read_unstructured_grid};
use super::schema::{ArraySpec, ScalarType, VTK_QUAD, VtkType, check_array_name};
use crate::io::atomic::StagedFile;
use crate::io::error::{Hdf5Context, format_err, invalid};
use crate::io::provenance::COMPLETE;
use crate::io::{IoError, Provenance};
use crate::state::Point2;

/// A flat grid of nx × ny equal rectangular cells over `min`–`max` at height `z` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellSurface {
    pub min: Point2,
    pub max: Point2,
    pub nx: usize,
    pub ny: usize,
    /// Height of the plane (m).
    pub z: f64,
}

impl CellSurface {
    /// How far below z = 0 [`CellSurface::below_zero`] puts the plane, as a fraction of the
    /// grid's larger side: far enough that what is drawn at z = 0 (trajectories, impacts, the
    /// bodies) is drawn in front of it, close enough to look flat.
    pub const SINK: f64 = 1e-6;

    /// The grid over `min`–`max` with nx × ny cells just below z = 0 (z = −[`Self::SINK`] ×
    /// the larger side).
    pub fn below_zero(min: Point2, max: Point2, nx: usize, ny: usize) -> Self {
        let side = (max.x - min.x).max(max.y - min.y);
        Self {
            min,
            max,
            nx,
            ny,
            z: -Self::SINK * side,
        }
    }

    /// Number of cells (nx · ny).
    pub fn n_cells(&self) -> usize {
        self.nx * self.ny
    }

    /// Number of corner points ((nx + 1)(ny + 1)).
    pub fn n_points(&self) -> usize {
        (self.nx + 1) * (self.ny + 1)
    }

    /// Corner (i, j), i ∈ 0..=nx, j ∈ 0..=ny (exactly `min` and `max` at the ends).
    pub fn node(&self, i: usize, j: usize) -> [f64; 3] {
        let at = |lo: f64, hi: f64, k: usize, n: usize| {
            if k == n {
                hi
            } else {
                lo + (hi - lo) * (k as f64 / n as f64)
            }
        };
        [
            at(self.min.x, self.max.x, i, self.nx),
            at(self.min.y, self.max.y, j, self.ny),
            self.z,
        ]
    }

    /// Centre of cell (i, j).
    pub fn cell_centre(&self, i: usize, j: usize) -> Point2 {
        let (a, b) = (self.node(i, j), self.node(i + 1, j + 1));
        Point2::new(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
    }

    /// Point ids of the corners of cell (i, j), counter-clockwise from (i, j).
    fn corners(&self, i: usize, j: usize) -> [i64; 4] {
        let p = |i: usize, j: usize| (j * (self.nx + 1) + i) as i64;
        [p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]
    }

    fn validate(&self) -> Result<(), String> {
        let finite = [self.min.x, self.min.y, self.max.x, self.max.y, self.z]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            return Err(format!("grid {self:?} is not finite"));
        }
        if !(self.max.x > self.min.x && self.max.y > self.min.y) {
            return Err(format!(
                "grid min {:?} must be below max {:?}",
                self.min, self.max
            ));
        }
        if self.nx == 0 || self.ny == 0 {
            return Err(format!("grid of {} × {} cells is empty", self.nx, self.ny));
        }
        Ok(())
    }
}

/// One cell array to write: `components` values per cell, cell after cell, stored as `scalar`.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceArray<'a> {
    pub name: &'a str,
    pub scalar: ScalarType,
    pub components: usize,
    pub values: &'a [f64],
}

impl<'a> SurfaceArray<'a> {
    /// A float64 array.
    pub fn f64(name: &'a str, components: usize, values: &'a [f64]) -> Self {
        Self {
            name,
            scalar: ScalarType::F64,
            components,
            values,
        }
    }

    /// A uint8 array of one component (values 0–255).
    pub fn u8(name: &'a str, values: &'a [f64]) -> Self {
        Self {
            name,
            scalar: ScalarType::U8,
            components: 1,
            values,
        }
    }
}

/// Rows of cells written per block (about 64 Ki cells), so the geometry is never held whole.
fn rows_per_block(nx: usize) -> usize {
    ((1 << 16) / nx.max(1)).max(1)
}

/// Write `surface` with its cell arrays to a VTKHDF 1.0 `UnstructuredGrid` file at `path`
/// (through `<path>.tmp` + rename); layout in the module doc. Values are written as given
/// (NaN included). Returns the final path.
pub fn write_cell_surface(
    path: &Path,
    surface: &CellSurface,
    arrays: &[SurfaceArray<'_>],
    provenance: &Provenance,
) -> Result<PathBuf, IoError> {
    surface.validate().map_err(|e| invalid(path, e))?;
    let n = surface.n_cells();
    for (k, a) in arrays.iter().enumerate() {
        check_array_name(a.name).map_err(|e| invalid(path, format!("cell array {k}: {e}")))?;
        if !(1..=9).contains(&a.components) {
            return Err(invalid(
                path,
                format!("cell array {}: {} components", a.name, a.components),
            ));
        }
        if a.values.len() != n * a.components {
            return Err(invalid(
                path,
                format!(
                    "cell array {}: {} values, need {} cells × {} = {}",
                    a.name,
                    a.values.len(),
                    n,
                    a.components,
                    n * a.components
                ),
            ));
        }
        if arrays[..k].iter().any(|b| b.name == a.name) {
            return Err(invalid(path, format!("cell array {} given twice", a.name)));
        }
    }
    let staged = StagedFile::new(path)?;
    let file = create_file(&staged)?;
    let tmp = staged.temp_path();
    let written = write_contents(&file, surface, arrays, provenance, tmp)
        .and_then(|()| file.close().ctx(tmp, || "close".into()));
    if let Err(e) = written {
        staged.discard();
        return Err(e);
    }
    staged.commit()
}

fn write_contents(
    file: &File,
    s: &CellSurface,
    arrays: &[SurfaceArray<'_>],
    provenance: &Provenance,
    p: &Path,
) -> Result<(), IoError> {
    write_provenance(file, provenance, p)?;
    let root = create_root(file, VtkType::UnstructuredGrid, p)?;
    let (np, nc) = (s.n_points(), s.n_cells());
    for (name, v) in [
        ("NumberOfPoints", np),
        ("NumberOfCells", nc),
        ("NumberOfConnectivityIds", 4 * nc),
    ] {
        root.new_dataset_builder()
            .with_data(&[v as i64])
            .create(name)
            .ctx(p, || format!("create dataset /VTKHDF/{name}"))?;
    }
    let points = create_resizable::<f64>(&root, "Points", 3, p)?;
    let mut tail = Tail::default();
    let block = rows_per_block(s.nx + 1);
    for j0 in (0..=s.ny).step_by(block) {
        let rows = j0..(j0 + block).min(s.ny + 1);
        // Plain loops: nested `flat_map`s cost ≈ 20 times the arithmetic here.
        let mut flat = Vec::with_capacity(rows.len() * (s.nx + 1) * 3);
        for j in rows {
            for i in 0..=s.nx {
                flat.extend_from_slice(&s.node(i, j));
            }
        }
        append_rows(&points, j0 * (s.nx + 1), &flat, 3, p, &mut tail)?;
    }
    let types = create_resizable::<u8>(&root, "Types", 1, p)?;
    let offsets = create_resizable::<i64>(&root, "Offsets", 1, p)?;
    let connectivity = create_resizable::<i64>(&root, "Connectivity", 1, p)?;
    let (mut conn_tail, mut types_tail, mut offsets_tail) = <(Tail, Tail, Tail)>::default();
    append_rows(&offsets, 0, &[0i64], 1, p, &mut offsets_tail)?;
    let block = rows_per_block(s.nx);
    for j0 in (0..s.ny).step_by(block) {
        let rows = j0..(j0 + block).min(s.ny);
        let c0 = j0 * s.nx;
        let cells = (rows.end - rows.start) * s.nx;
        let mut conn = Vec::with_capacity(4 * cells);
        for j in rows {
            for i in 0..s.nx {
                conn.extend_from_slice(&s.corners(i, j));
            }
        }
        append_rows(&connectivity, 4 * c0, &conn, 1, p, &mut conn_tail)?;
        append_rows(&types, c0, &vec![VTK_QUAD; cells], 1, p, &mut types_tail)?;
        let off: Vec<i64> = (c0 + 1..=c0 + cells).map(|c| 4 * c as i64).collect();
        append_rows(&offsets, c0 + 1, &off, 1, p, &mut offsets_tail)?;
    }
    let cd = root.group("CellData").ctx(p, || "open CellData".into())?;
    for a in arrays {
        let spec = ArraySpec {
            name: a.name.to_string(),
            scalar: a.scalar,
            components: a.components,
        };
        let ds = create_resizable_as(&cd, &spec, p)?;
        if a.scalar == ScalarType::F64 {
            append_rows(&ds, 0, a.values, a.components, p, &mut Tail::default())?;
        } else {
            let mut col = ArrayData::empty(a.scalar);
            col.extend_f64(a.values);
            append_column(&ds, 0, &col, a.components, p, &mut Tail::default())?;
        }
    }
    file.new_attr::<u8>()
        .shape(())
        .create(COMPLETE)
        .and_then(|a| a.write_scalar(&1u8))
        .ctx(p, || format!("write attribute {COMPLETE}"))
}

/// What [`read_cell_surface`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceContents {
    pub surface: CellSurface,
    /// Cell arrays by name, one tuple per cell in `j·nx + i` order.
    pub cell_data: BTreeMap<String, ReadArray>,
    /// String attributes of the root group `/` (provenance), by name.
    pub provenance: BTreeMap<String, String>,
    /// The `complete` root attribute if present.
    pub complete: Option<u8>,
}

/// Read a file written by [`write_cell_surface`] (or any VTKHDF 1.x `UnstructuredGrid` with
/// that layout): the grid is taken from the points and every point and cell is checked
/// against it (to 1e-9 of the grid's size), so a file of another layout is refused with the
/// first point or cell that does not fit.
pub fn read_cell_surface(path: &Path) -> Result<SurfaceContents, IoError> {
    let g = read_unstructured_grid(path)?;
    let bad = |what: String| format_err(path, format!("not a grid of quads: {what}"));
    let pts = &g.points;
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return Err(bad("no points".into()));
    };
    let row = pts.iter().take_while(|q| q[1] == first[1]).count();
    if row < 2 || pts.len() % row != 0 {
        return Err(bad(format!("{} points, {row} in the first row", pts.len())));
    }
    let s = CellSurface {
        min: Point2::new(first[0], first[1]),
        max: Point2::new(last[0], last[1]),
        nx: row - 1,
        ny: pts.len() / row - 1,
        z: first[2],
    };
    s.validate().map_err(bad)?;
    if g.types.len() != s.n_cells() {
        return Err(bad(format!(
            "{} cells for {} × {} points",
            g.types.len(),
            row,
            s.ny + 1
        )));
    }
    let tol = 1e-9 * (s.max.x - s.min.x).max(s.max.y - s.min.y);
    for (k, q) in pts.iter().enumerate() {
        let e = s.node(k % row, k / row);
        if (0..3).any(|a| (q[a] - e[a]).abs() > tol) {
            return Err(bad(format!("point {k} at {q:?}, expected {e:?}")));
        }
    }
    for c in 0..s.n_cells() {
        let expected = s.corners(c % s.nx, c / s.nx);
        if g.types[c] != VTK_QUAD || g.cell_points(c) != Some(&expected[..]) {
            return Err(bad(format!(
                "cell {c}: type {}, points {:?}, expected a quad on {expected:?}",
                g.types[c],
                g.cell_points(c)
            )));
        }
    }
    if let Some((name, a)) = g
        .cell_data
        .iter()
        .find(|(_, a)| a.values.len() != s.n_cells() * a.components)
    {
        return Err(bad(format!(
            "cell array {name} has {} values for {} cells",
            a.values.len(),
            s.n_cells()
        )));
    }
    Ok(SurfaceContents {
        surface: s,
        cell_data: g.cell_data,
        provenance: g.provenance,
        complete: g.complete,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface() -> CellSurface {
        CellSurface::below_zero(Point2::new(-0.3, 0.1), Point2::new(0.7, 0.6), 4, 3)
    }

    #[test]
    fn corners_span_the_box_and_cells_are_counter_clockwise() {
        let s = surface();
        assert_eq!(s.node(0, 0)[..2], [-0.3, 0.1]);
        assert_eq!(s.node(4, 3)[..2], [0.7, 0.6]);
        assert_eq!(s.z, -1e-6);
        let c = s.corners(1, 2);
        let p = |id: i64| s.node(id as usize % 5, id as usize / 5);
        // Shoelace area of the quad: positive (counter-clockwise) and Δx·Δy.
        let area: f64 = (0..4)
            .map(|k| {
                let (a, b) = (p(c[k]), p(c[(k + 1) % 4]));
                0.5 * (a[0] * b[1] - b[0] * a[1])
            })
            .sum();
        assert!((area - 0.25 * (0.5 / 3.0)).abs() < 1e-15, "{area}");
        let m = s.cell_centre(1, 2);
        assert!((m.x - (-0.3 + 0.375)).abs() < 1e-15 && (m.y - (0.1 + 2.5 / 6.0)).abs() < 1e-15);
    }

    #[test]
    fn round_trip_is_exact_and_other_layouts_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.hdf");
        let s = surface();
        let c: Vec<f64> = (0..12).map(|k| k as f64 * 0.5).chain([f64::NAN]).collect();
        let mask: Vec<f64> = (0..12).map(|k| f64::from(k % 2)).collect();
        let v: Vec<f64> = (0..36).map(f64::from).collect();
        let prov = Provenance::now("scene", Provenance::this_command_line());
        let arrays = [
            SurfaceArray::f64("c", 1, &c[..12]),
            SurfaceArray::u8("mask", &mask),
            SurfaceArray::f64("v", 3, &v),
        ];
        write_cell_surface(&path, &s, &arrays, &prov).unwrap();
        let r = read_cell_surface(&path).unwrap();
        assert_eq!(r.surface, s);
        assert_eq!(r.cell_data["c"].values, &c[..12]);
        assert_eq!(r.cell_data["mask"].values, mask);
        assert_eq!(r.cell_data["mask"].scalar, Some(ScalarType::U8));
        assert_eq!(
            (r.cell_data["v"].components, &r.cell_data["v"].values),
            (3, &v)
        );
        assert_eq!(r.complete, Some(1));
        // A trajectories-like file (each cell its own points) is not a surface.
        let layout = super::super::GridLayout::new();
        let mut b = super::super::CellBatch::new(&layout);
        b.push_poly_line(&[Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)]);
        let other = dir.path().join("lines.hdf");
        super::super::write_unstructured_grid(&other, layout, &b, &prov).unwrap();
        let e = read_cell_surface(&other).unwrap_err().to_string();
        assert!(
            e.contains("lines.hdf") && e.contains("not a grid of quads"),
            "{e}"
        );
        // Wrong lengths are refused before anything is written.
        let short = [SurfaceArray::f64("c", 1, &c[..5])];
        let e = write_cell_surface(&dir.path().join("x.hdf"), &s, &short, &prov).unwrap_err();
        assert!(e.to_string().contains("5 values"), "{e}");
        assert!(!dir.path().join("x.hdf").exists());
    }
}
