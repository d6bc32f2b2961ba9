//! VTKHDF writing and reading: the HDF5 layout that VTK's `vtkHDFReader` (ParaView 5.11 – 6.x)
//! opens with no plug-in. Format only: this module knows nothing about particles.
//!
//! The rules, what those readers accept:
//! - root group `/VTKHDF` with attributes `Version = [1, 0]` (int64 × 2) and `Type`, a
//!   **fixed-length ASCII string of exactly its characters** (no trailing NUL, not variable
//!   length, not UTF-8) — the only form ParaView before 6.0 accepts;
//! - counts, `Offsets` and `Connectivity` are int64; `Points` is float64 (N, 3), z = 0 in 2-D;
//! - `PointData`, `CellData` and `FieldData` groups always exist, even empty;
//! - only VTKHDF 1.0 `UnstructuredGrid` and `ImageData` (what ParaView 5.11 reads).
//!
//! | module | what |
//! |---|---|
//! | [`schema`] | what a file holds: type codes, declared arrays ([`GridLayout`]), image geometry ([`ImageGrid`]), chunking and compression |
//! | [`batch`] | cells and typed columns on their way to the writer ([`CellBatch`], [`ArrayData`]) |
//! | `chunks` | the chunks of the growing datasets, shuffled and deflated here (zlib-rs) and written whole |
//! | `h5` | the HDF5 building blocks (root group, string attributes, growing datasets) |
//! | [`writer`] | [`UnstructuredGridWriter`] (streaming) and [`write_image_data`] |
//! | [`reader`] | [`read_unstructured_grid`] and [`read_image_data`] |
//! | [`surface`] | a flat grid of cells with cell data, as an `UnstructuredGrid` of quads ([`write_cell_surface`], [`read_cell_surface`]): the concentration files |
//!
//! # Writers
//! - [`UnstructuredGridWriter`]: streaming, one partition; cells (poly-lines, vertices) are
//!   appended in batches ([`CellBatch`]); every dataset is resizable and chunked with shuffle +
//!   deflate, so memory stays bounded for any number of cells (the writer keeps only counters).
//! - [`write_image_data`]: a VTKHDF 1.0 `ImageData` file in one call.
//! - [`write_cell_surface`]: a flat grid of cells with cell data, as a VTKHDF 1.0
//!   `UnstructuredGrid` of VTK_QUAD cells sharing their corners, in one call.
//!
//! # Crash safety (temp file + rename)
//! A writer works on `<final>.tmp` beside the final path, e.g. `out.hdf.tmp`, and the final name
//! appears only through a rename of a closed, consistent file ([`crate::io::atomic`]), so **the
//! final name never holds a half-written file**.
//!
//! Appended cells are buffered (up to [`DEFAULT_BUFFER_POINTS`] points, see
//! [`UnstructuredGridWriter::set_buffer_points`]) and then written out: datasets grown, counts
//! updated last, file flushed. After [`UnstructuredGridWriter::create`] and after every write-out
//! the temp file on disk is a valid VTKHDF file holding every cell written so far — even the
//! temp file left by a killed process (which loses only the buffer). A failed write-out is
//! rolled back (datasets shrunk to the last committed counts).
//!
//! Ending a writer:
//! - [`UnstructuredGridWriter::finish`]: writes out the buffer, marks the file complete
//!   (`complete = 1` root attribute), closes it and renames it to the final name;
//! - [`UnstructuredGridWriter::finish_partial`] — also what `Drop` does when neither was called
//!   (an error or Ctrl-C unwinding through the caller): writes out the buffer, closes and
//!   renames the file with `complete = 0`. On Ctrl-C or an error the file that remains is a
//!   valid VTKHDF file under the final name holding every cell appended, and the `complete`
//!   attribute tells h5py users that the run did not finish.
//!
//! # Provenance
//! What produced a file ([`Provenance`]) is written as attributes of the HDF5 root group `/` —
//! outside `/VTKHDF`, where readers ignore it — as variable-length UTF-8 strings (h5py reads
//! them as `str`). It is written at creation, so partial files carry it too.
//!
//! # Readers
//! [`read_unstructured_grid`] and [`read_image_data`] read back what the writers wrote (and any
//! single-partition VTKHDF 1.x file of those types): for tests, round trips and input fields.
//!
//! Every error is an [`IoError`] naming the file.

pub mod batch;
mod chunks;
mod h5;
pub mod reader;
pub mod schema;
pub mod surface;
pub mod writer;

pub use crate::io::{IoError, Provenance};
pub use batch::{ArrayData, CellBatch};
pub use reader::{GridContents, ImageContents, ReadArray, read_image_data, read_unstructured_grid};
pub use schema::{
    ArraySpec, CellType, GridLayout, ImageGrid, ScalarType, VTK_LINE, VTK_POLY_LINE, VTK_QUAD,
    VTK_VERTEX, VtkType,
};
pub use surface::{
    CellSurface, SurfaceArray, SurfaceContents, read_cell_surface, write_cell_surface,
};
pub use writer::{
    DEFAULT_BUFFER_POINTS, UnstructuredGridWriter, write_image_data, write_unstructured_grid,
};
