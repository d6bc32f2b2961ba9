//! The writers: [`UnstructuredGridWriter`] streams cells into a VTKHDF 1.0 `UnstructuredGrid`
//! file; [`write_image_data`] writes a VTKHDF 1.0 `ImageData` file in one call. Both write
//! under `<final>.tmp` and rename ([`crate::io::atomic`]).

use std::path::{Path, PathBuf};

use hdf5::{Dataset, File};

use super::batch::CellBatch;
use super::chunks::Tail;
use super::h5::{
    append_column, append_rows, create_file, create_resizable, create_resizable_as, create_root,
    resize_rows, write_provenance,
};
use super::schema::{GridLayout, ImageGrid, VtkType, check_array_name};
use crate::io::atomic::StagedFile;
use crate::io::error::{Hdf5Context, invalid};
use crate::io::provenance::COMPLETE;
use crate::io::{IoError, Provenance};

struct UgDatasets {
    number_of_points: Dataset,
    number_of_cells: Dataset,
    number_of_connectivity_ids: Dataset,
    points: Dataset,
    types: Dataset,
    offsets: Dataset,
    connectivity: Dataset,
    point_arrays: Vec<Dataset>,
    cell_arrays: Vec<Dataset>,
    /// The partly filled last chunk of each growing dataset as last written.
    tails: UgTails,
}

/// A [`Tail`] per growing dataset of [`UgDatasets`], named as they are.
struct UgTails {
    points: Tail,
    types: Tail,
    offsets: Tail,
    connectivity: Tail,
    point_arrays: Vec<Tail>,
    cell_arrays: Vec<Tail>,
}

impl UgTails {
    fn new(layout: &GridLayout) -> Self {
        let none = |n: usize| (0..n).map(|_| Tail::default()).collect();
        Self {
            points: Tail::default(),
            types: Tail::default(),
            offsets: Tail::default(),
            connectivity: Tail::default(),
            point_arrays: none(layout.point_arrays.len()),
            cell_arrays: none(layout.cell_arrays.len()),
        }
    }
}

/// Streaming writer of a VTKHDF 1.0 `UnstructuredGrid` file (one partition).
///
/// ```no_run
/// use ricochet::io::vtkhdf::*;
/// use ricochet::state::Point2;
/// # fn main() -> Result<(), IoError> {
/// let layout = GridLayout::new()
///     .point("time", ScalarType::F64, 1)
///     .cell("particle_id", ScalarType::I64, 1);
/// let prov = Provenance::now("", Provenance::this_command_line());
/// let mut w = UnstructuredGridWriter::create("out.hdf".as_ref(), layout, &prov)?;
/// let mut b = w.new_batch();
/// b.push_poly_line(&[Point2::new(0.0, 0.0), Point2::new(1.0, 0.5)]);
/// b.point_data[0].extend_f64(&[0.0, 0.1]);
/// b.cell_data[0].push_i64(7);
/// w.append_cells(&b)?;
/// w.finish()?;
/// # Ok(()) }
/// ```
pub struct UnstructuredGridWriter {
    /// The final name and `<final>.tmp`, written until the end.
    staged: StagedFile,
    layout: GridLayout,
    // `Option`s so that finish/Drop can close the datasets before the file before the rename.
    ds: Option<UgDatasets>,
    file: Option<File>,
    /// Points and cells written to the file (and flushed).
    n_points: usize,
    n_cells: usize,
    /// Cells appended but not yet written.
    pending: CellBatch,
    /// Write out when `pending` holds this many points (or cells).
    buffer_points: usize,
    /// A write-out failed: what HDF5 holds on disk is not known to be consistent (a full disk
    /// can fail a chunk after the datasets grew, and the rollback is best effort), so the file
    /// is discarded at the end instead of renamed.
    damaged: bool,
}

/// Default [`UnstructuredGridWriter::set_buffer_points`]: 65 536 points (a few MB of values).
pub const DEFAULT_BUFFER_POINTS: usize = 1 << 16;

impl UnstructuredGridWriter {
    /// Create `<path>.tmp` with the VTKHDF structure, zero cells, the declared (empty) arrays and
    /// the provenance attributes (`complete = 0` until [`Self::finish`]). The file is valid from
    /// here on. An existing file under `path` is replaced only at the final rename.
    pub fn create(
        path: &Path,
        layout: GridLayout,
        provenance: &Provenance,
    ) -> Result<Self, IoError> {
        layout.validate().map_err(|e| invalid(path, e))?;
        let staged = StagedFile::new(path)?;
        let file = create_file(&staged)?;
        let ds = Self::create_structure(&file, &layout, provenance, staged.temp_path());
        let ds = match ds {
            Ok(ds) => ds,
            Err(e) => {
                drop(file);
                staged.discard();
                return Err(e);
            }
        };
        let w = Self {
            staged,
            pending: CellBatch::new(&layout),
            layout,
            ds: Some(ds),
            file: Some(file),
            n_points: 0,
            n_cells: 0,
            buffer_points: DEFAULT_BUFFER_POINTS,
            damaged: false,
        };
        w.flush_file()?;
        Ok(w)
    }

    fn create_structure(
        file: &File,
        layout: &GridLayout,
        provenance: &Provenance,
        p: &Path,
    ) -> Result<UgDatasets, IoError> {
        write_provenance(file, provenance, p)?;
        file.new_attr::<u8>()
            .shape(())
            .create(COMPLETE)
            .and_then(|a| a.write_scalar(&0u8))
            .ctx(p, || format!("write attribute {COMPLETE}"))?;
        let root = create_root(file, VtkType::UnstructuredGrid, p)?;
        let count = |name: &str| {
            root.new_dataset_builder()
                .with_data(&[0i64])
                .create(name)
                .ctx(p, || format!("create dataset /VTKHDF/{name}"))
        };
        let number_of_points = count("NumberOfPoints")?;
        let number_of_cells = count("NumberOfCells")?;
        let number_of_connectivity_ids = count("NumberOfConnectivityIds")?;
        let points = create_resizable::<f64>(&root, "Points", 3, p)?;
        let types = create_resizable::<u8>(&root, "Types", 1, p)?;
        let offsets = create_resizable::<i64>(&root, "Offsets", 1, p)?;
        let mut tails = UgTails::new(layout);
        append_rows(&offsets, 0, &[0i64], 1, p, &mut tails.offsets)?;
        let connectivity = create_resizable::<i64>(&root, "Connectivity", 1, p)?;
        let pd = root.group("PointData").ctx(p, || "open PointData".into())?;
        let cd = root.group("CellData").ctx(p, || "open CellData".into())?;
        let point_arrays = layout
            .point_arrays
            .iter()
            .map(|a| create_resizable_as(&pd, a, p))
            .collect::<Result<_, _>>()?;
        let cell_arrays = layout
            .cell_arrays
            .iter()
            .map(|a| create_resizable_as(&cd, a, p))
            .collect::<Result<_, _>>()?;
        Ok(UgDatasets {
            number_of_points,
            number_of_cells,
            number_of_connectivity_ids,
            points,
            types,
            offsets,
            connectivity,
            point_arrays,
            cell_arrays,
            tails,
        })
    }

    /// The declared arrays.
    pub fn layout(&self) -> &GridLayout {
        &self.layout
    }

    /// An empty batch for this writer's layout.
    pub fn new_batch(&self) -> CellBatch {
        CellBatch::new(&self.layout)
    }

    /// Cells appended so far (written or buffered).
    pub fn n_cells(&self) -> usize {
        self.n_cells + self.pending.n_cells()
    }

    /// Points appended so far (written or buffered).
    pub fn n_points(&self) -> usize {
        self.n_points + self.pending.n_points()
    }

    /// Cells written to the file and flushed (what a reader of the temp file sees).
    pub fn n_cells_written(&self) -> usize {
        self.n_cells
    }

    /// Buffer appended cells until they hold `n` points (or `n` cells), then write them out
    /// and flush (at least 1; 1 writes out at every append). Each write-out recompresses the
    /// partly filled last chunk of every dataset and flushes the file — a few ms — so
    /// writing one particle at a time unbuffered is slow.
    pub fn set_buffer_points(&mut self, n: usize) {
        self.buffer_points = n.max(1);
    }

    /// The temporary file being written (`<final>.tmp`).
    pub fn temp_path(&self) -> &Path {
        self.staged.temp_path()
    }

    /// The final file name.
    pub fn final_path(&self) -> &Path {
        self.staged.final_path()
    }

    fn flush_file(&self) -> Result<(), IoError> {
        match &self.file {
            Some(f) => f.flush().ctx(self.staged.temp_path(), || "flush".into()),
            None => Ok(()),
        }
    }

    /// Append the cells of `batch` (checked against the layout first; a batch that does not
    /// fit is refused whole). The cells are buffered and written out — datasets grown, counts
    /// updated, file flushed — when the buffer holds [`Self::set_buffer_points`] points, at
    /// [`Self::flush`], and at the end. After each write-out the temp file is a valid VTKHDF
    /// file holding every cell written so far.
    pub fn append_cells(&mut self, batch: &CellBatch) -> Result<(), IoError> {
        batch
            .check(&self.layout)
            .map_err(|e| invalid(self.staged.temp_path(), e))?;
        if self.file.is_none() {
            return Err(invalid(self.staged.temp_path(), "writer already finished"));
        }
        self.pending.extend_from(batch);
        if self.pending.n_points() >= self.buffer_points
            || self.pending.n_cells() >= self.buffer_points
        {
            self.flush()?;
        }
        Ok(())
    }

    /// Write out the buffered cells, update the counts and flush the file: afterwards the temp
    /// file is a valid VTKHDF file holding every cell appended. On an HDF5 error the datasets
    /// are shrunk back to the previous counts (best effort), the buffered cells are dropped and
    /// the error is returned.
    pub fn flush(&mut self) -> Result<(), IoError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let res = match self.ds.as_mut() {
            Some(ds) => write_batch(
                ds,
                &self.layout,
                &self.pending,
                (self.n_points, self.n_cells),
                self.staged.temp_path(),
            ),
            None => Err(invalid(self.staged.temp_path(), "writer already finished")),
        };
        let (np, nc) = (self.pending.n_points(), self.pending.n_cells());
        self.pending.clear();
        match res.and_then(|()| self.flush_file()) {
            Ok(()) => {
                self.n_points += np;
                self.n_cells += nc;
                Ok(())
            }
            Err(e) => {
                self.rollback();
                self.damaged = true;
                Err(e)
            }
        }
    }

    /// Shrink every dataset back to the committed counts and rewrite the counts.
    fn rollback(&self) {
        let Some(ds) = &self.ds else { return };
        let (np, nc) = (self.n_points, self.n_cells);
        let _ = resize_rows(&ds.points, np);
        let _ = resize_rows(&ds.connectivity, np);
        let _ = resize_rows(&ds.types, nc);
        let _ = resize_rows(&ds.offsets, nc + 1);
        for d in &ds.point_arrays {
            let _ = resize_rows(d, np);
        }
        for d in &ds.cell_arrays {
            let _ = resize_rows(d, nc);
        }
        let _ = ds.number_of_points.write(&[np as i64]);
        let _ = ds.number_of_connectivity_ids.write(&[np as i64]);
        let _ = ds.number_of_cells.write(&[nc as i64]);
        let _ = self.flush_file();
    }

    /// Write out the buffered cells, mark the file complete (`complete = 1`), close it and
    /// rename it to the final name. Returns the final path. If the write-out fails, the file is
    /// closed and removed (what HDF5 left on a failing disk is not known to be consistent) and
    /// the write-out error is returned.
    pub fn finish(mut self) -> Result<PathBuf, IoError> {
        match self.flush() {
            Ok(()) => self.close_and_rename(true),
            Err(e) => {
                let _ = self.close_and_rename(false);
                Err(e)
            }
        }
    }

    /// Write out the buffered cells, then close the file with `complete = 0` (a valid file
    /// with every cell appended) and rename it to the final name — unless a write-out failed,
    /// then the file is removed. This is also what dropping an unfinished writer does.
    pub fn finish_partial(mut self) -> Result<PathBuf, IoError> {
        let flushed = self.flush();
        let renamed = self.close_and_rename(false);
        flushed.and(renamed)
    }

    fn close_and_rename(&mut self, complete: bool) -> Result<PathBuf, IoError> {
        let p = self.staged.temp_path();
        self.ds = None;
        let Some(file) = self.file.take() else {
            return Err(invalid(p, "writer already finished"));
        };
        let mark = file
            .attr(COMPLETE)
            .and_then(|a| a.write_scalar(&u8::from(complete)));
        let closed = mark.and_then(|()| file.flush()).and_then(|()| file.close());
        if let Err(e) = closed.ctx(p, || "close".into()) {
            // A file that could not be closed (a full disk) may not open: never leave it.
            self.staged.discard();
            return Err(e);
        }
        if self.damaged {
            // Never leave a file whose write-out failed, even if it closed.
            self.staged.discard();
            return Err(invalid(p, "discarded: an earlier write to it failed"));
        }
        self.staged.commit()
    }
}

impl Drop for UnstructuredGridWriter {
    /// An unfinished writer is closed and renamed as by [`UnstructuredGridWriter::finish_partial`];
    /// errors are reported on stderr (a destructor cannot return them).
    fn drop(&mut self) {
        if self.file.is_some() {
            let flushed = self.flush();
            if let Err(e) = flushed.and(self.close_and_rename(false)) {
                eprintln!("ricochet: could not close the unfinished file: {e}");
            }
        }
    }
}

/// Write the cells of `b` after the `(np0, nc0)` points and cells already in `ds`: grow
/// every dataset, then the counts.
fn write_batch(
    ds: &mut UgDatasets,
    l: &GridLayout,
    b: &CellBatch,
    (np0, nc0): (usize, usize),
    p: &Path,
) -> Result<(), IoError> {
    let t = &mut ds.tails;
    let flat: Vec<f64> = b.points.iter().flat_map(|q| [q.x, q.y, 0.0]).collect();
    append_rows(&ds.points, np0, &flat, 3, p, &mut t.points)?;
    let conn: Vec<i64> = (np0..np0 + b.n_points()).map(|i| i as i64).collect();
    append_rows(&ds.connectivity, np0, &conn, 1, p, &mut t.connectivity)?;
    let types: Vec<u8> = b.cell_types.iter().map(|t| t.code()).collect();
    append_rows(&ds.types, nc0, &types, 1, p, &mut t.types)?;
    let offsets: Vec<i64> = b
        .cell_sizes
        .iter()
        .scan(np0, |end, &n| {
            *end += n;
            Some(*end as i64)
        })
        .collect();
    // Offsets has n_cells + 1 rows (the leading 0).
    append_rows(&ds.offsets, nc0 + 1, &offsets, 1, p, &mut t.offsets)?;
    let groups = [
        (
            &l.point_arrays,
            &b.point_data,
            &ds.point_arrays,
            np0,
            &mut t.point_arrays,
        ),
        (
            &l.cell_arrays,
            &b.cell_data,
            &ds.cell_arrays,
            nc0,
            &mut t.cell_arrays,
        ),
    ];
    for (specs, cols, datasets, old, tails) in groups {
        for (((spec, col), d), tail) in specs.iter().zip(cols).zip(datasets).zip(tails) {
            append_column(d, old, col, spec.components, p, tail)?;
        }
    }
    // Counts last: until they are written, readers see the previous consistent state.
    let np = (np0 + b.n_points()) as i64;
    let nc = (nc0 + b.n_cells()) as i64;
    let w = |d: &Dataset, v: i64| d.write(&[v]).ctx(p, || format!("write {}", d.name()));
    w(&ds.number_of_points, np)?;
    w(&ds.number_of_connectivity_ids, np)?;
    w(&ds.number_of_cells, nc)
}

/// Write a whole unstructured grid in one call (create, append `batch`, finish).
pub fn write_unstructured_grid(
    path: &Path,
    layout: GridLayout,
    batch: &CellBatch,
    provenance: &Provenance,
) -> Result<PathBuf, IoError> {
    let mut w = UnstructuredGridWriter::create(path, layout, provenance)?;
    w.append_cells(batch)?;
    w.finish()
}

/// Write a VTKHDF 1.0 `ImageData` file with point arrays, through `<path>.tmp` + rename.
///
/// Each array is `(name, components, values)`, values ordered x fastest, then y, then z, then
/// the components of a tuple: value `c` of node (i, j, k) is at `((k·ny + j)·nx + i)·comp + c`.
/// It is stored as `/VTKHDF/PointData/<name>` shaped (nz, ny, nx) or (nz, ny, nx, comp).
///
/// **A planar grid (nz = 1) is stored as two identical layers** (extent `k0..k0+1`, the second
/// layer at `z + Spacing[2]`), so the file is a slab one z-spacing thick. Reason, found by
/// reading such files: ParaView 5.11's reader (VTK 9.2) crashes (heap corruption) on any
/// nz = 1 ImageData that holds an array, whether shaped (1, ny, nx) or (ny, nx); VTK 9.7 fails
/// on (1, ny, nx) ("Error H5Dread") and reads only (ny, nx). Both read nz = 2. [`read_image_data`](super::read_image_data)
/// folds two identical layers back into nz = 1, so the round trip is exact.
///
/// Node fields only (a gridded carrier field); cell fields such as the concentration are
/// written by [`write_cell_surface`](super::write_cell_surface).
/// Values are written as given (the caller ensures they are finite).
pub fn write_image_data(
    path: &Path,
    grid: &ImageGrid,
    point_arrays: &[(&str, usize, &[f64])],
    provenance: &Provenance,
) -> Result<PathBuf, IoError> {
    grid.validate().map_err(|e| invalid(path, e))?;
    let [nx, ny, nz] = grid.dims();
    for (i, &(name, comp, values)) in point_arrays.iter().enumerate() {
        check_array_name(name).map_err(|e| invalid(path, format!("point array {i}: {e}")))?;
        if !(1..=9).contains(&comp) {
            return Err(invalid(
                path,
                format!("point array {name}: {comp} components"),
            ));
        }
        if values.len() != nx * ny * nz * comp {
            return Err(invalid(
                path,
                format!(
                    "point array {name}: {} values, need {nx}×{ny}×{nz} nodes × {comp} = {}",
                    values.len(),
                    nx * ny * nz * comp
                ),
            ));
        }
        if point_arrays[..i].iter().any(|a| a.0 == name) {
            return Err(invalid(path, format!("point array {name} given twice")));
        }
    }
    // nz = 1: two identical layers (see above).
    let (stored, layered): (ImageGrid, Vec<Vec<f64>>) = if nz == 1 {
        let mut g = *grid;
        g.extent[5] = g.extent[4] + 1;
        (
            g,
            point_arrays.iter().map(|a| [a.2, a.2].concat()).collect(),
        )
    } else {
        (*grid, Vec::new())
    };
    let arrays: Vec<(&str, usize, &[f64])> = if nz == 1 {
        point_arrays
            .iter()
            .zip(&layered)
            .map(|(a, v)| (a.0, a.1, v.as_slice()))
            .collect()
    } else {
        point_arrays.to_vec()
    };
    let staged = StagedFile::new(path)?;
    let file = create_file(&staged)?;
    let tmp = staged.temp_path();
    let written = write_image_contents(&file, &stored, &arrays, provenance, tmp)
        .and_then(|()| file.close().ctx(tmp, || "close".into()));
    if let Err(e) = written {
        staged.discard();
        return Err(e);
    }
    staged.commit()
}

fn write_image_contents(
    file: &File,
    grid: &ImageGrid,
    point_arrays: &[(&str, usize, &[f64])],
    provenance: &Provenance,
    p: &Path,
) -> Result<(), IoError> {
    write_provenance(file, provenance, p)?;
    let root = create_root(file, VtkType::ImageData, p)?;
    let attr = |name: &str, r: hdf5::Result<hdf5::Attribute>| {
        r.map(|_| ())
            .ctx(p, || format!("write /VTKHDF {name} attribute"))
    };
    attr(
        "WholeExtent",
        root.new_attr_builder()
            .with_data(&grid.extent)
            .create("WholeExtent"),
    )?;
    attr(
        "Origin",
        root.new_attr_builder()
            .with_data(&grid.origin)
            .create("Origin"),
    )?;
    attr(
        "Spacing",
        root.new_attr_builder()
            .with_data(&grid.spacing)
            .create("Spacing"),
    )?;
    // ParaView 5.11 requires Direction.
    let direction = [1.0f64, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    attr(
        "Direction",
        root.new_attr_builder()
            .with_data(&direction)
            .create("Direction"),
    )?;
    let pd = root.group("PointData").ctx(p, || "open PointData".into())?;
    let [nx, ny, nz] = grid.dims();
    for &(name, comp, values) in point_arrays {
        let b = pd.new_dataset_builder();
        let what = || format!("write PointData/{name}");
        let r = if comp == 1 {
            ndarray::ArrayView3::from_shape((nz, ny, nx), values)
                .map_err(|e| invalid(p, format!("{name}: {e}")))
                .and_then(|v| b.with_data(v).create(name).ctx(p, what))
        } else {
            ndarray::ArrayView4::from_shape((nz, ny, nx, comp), values)
                .map_err(|e| invalid(p, format!("{name}: {e}")))
                .and_then(|v| b.with_data(v).create(name).ctx(p, what))
        };
        r?;
    }
    // Written whole: complete once every array is in (the same root flag as the streamed files).
    file.new_attr::<u8>()
        .shape(())
        .create(COMPLETE)
        .and_then(|a| a.write_scalar(&1u8))
        .ctx(p, || format!("write attribute {COMPLETE}"))
}
