//! What a VTKHDF file holds, independent of HDF5: the VTK type codes, the storage types and
//! declared arrays of an unstructured grid ([`GridLayout`]), the cell types, the geometry of
//! an image ([`ImageGrid`]), and the fixed storage parameters of the writers.

use crate::state::Point2;

/// VTK cell type code of a vertex (one point).
pub const VTK_VERTEX: u8 = 1;
/// VTK cell type code of a poly-line (points joined in order).
pub const VTK_POLY_LINE: u8 = 4;
/// VTK cell type code of a line (a straight segment between two points).
pub const VTK_LINE: u8 = 3;
/// VTK cell type code of a quadrilateral (four corners in order around it).
pub const VTK_QUAD: u8 = 9;

/// Rows per chunk of every resizable dataset (a chunk of `Points` is 8192 × 3 float64 = 192 KiB).
pub(crate) const CHUNK_ROWS: usize = 8192;
/// Deflate level of every chunked dataset (zlib 0–9).
pub(crate) const DEFLATE_LEVEL: u8 = 1;

/// The VTKHDF 1.0 dataset types this layer writes and reads (what ParaView 5.11 reads).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VtkType {
    /// Cells of points: here poly-lines and vertices.
    UnstructuredGrid,
    /// A uniform grid of nodes.
    ImageData,
}

impl VtkType {
    /// The `Type` attribute of `/VTKHDF`.
    pub fn name(self) -> &'static str {
        match self {
            Self::UnstructuredGrid => "UnstructuredGrid",
            Self::ImageData => "ImageData",
        }
    }
}

/// Storage type of a data array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarType {
    /// float64
    F64,
    /// int64
    I64,
    /// int32
    I32,
    /// uint8
    U8,
}

/// A declared point or cell array: name, storage type, number of components.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArraySpec {
    /// Array name as ParaView shows it (no `/` or `.`).
    pub name: String,
    /// Storage type.
    pub scalar: ScalarType,
    /// Components per tuple: 1 (scalar) or 3 (vector; 2-D vectors have z = 0). Up to 9 accepted.
    pub components: usize,
}

/// The arrays of an unstructured grid, declared up front.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GridLayout {
    /// Point arrays (`/VTKHDF/PointData/<name>`), in this order in every [`CellBatch`](super::CellBatch).
    pub point_arrays: Vec<ArraySpec>,
    /// Cell arrays (`/VTKHDF/CellData/<name>`), in this order in every [`CellBatch`](super::CellBatch).
    pub cell_arrays: Vec<ArraySpec>,
}

impl GridLayout {
    /// An empty layout (no arrays).
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a point array.
    #[must_use]
    pub fn point(mut self, name: &str, scalar: ScalarType, components: usize) -> Self {
        self.point_arrays.push(ArraySpec {
            name: name.into(),
            scalar,
            components,
        });
        self
    }

    /// Add a cell array.
    #[must_use]
    pub fn cell(mut self, name: &str, scalar: ScalarType, components: usize) -> Self {
        self.cell_arrays.push(ArraySpec {
            name: name.into(),
            scalar,
            components,
        });
        self
    }

    /// Check the names (non-empty, no `/` or `.`, none twice) and component counts (1 to 9).
    pub(crate) fn validate(&self) -> Result<(), String> {
        for (group, arrays) in [("point", &self.point_arrays), ("cell", &self.cell_arrays)] {
            for (i, a) in arrays.iter().enumerate() {
                check_array_name(&a.name).map_err(|e| format!("{group} array {i}: {e}"))?;
                if !(1..=9).contains(&a.components) {
                    return Err(format!(
                        "{group} array {}: {} components (1 to 9 allowed)",
                        a.name, a.components
                    ));
                }
                if arrays[..i].iter().any(|b| b.name == a.name) {
                    return Err(format!("{group} array {} declared twice", a.name));
                }
            }
        }
        Ok(())
    }
}

/// An array name VTKHDF allows: not empty, no `/` or `.`.
pub(crate) fn check_array_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        Err("empty array name".into())
    } else if name.contains('/') || name.contains('.') {
        Err(format!(
            "array name {name:?} contains '/' or '.' (not allowed by VTKHDF)"
        ))
    } else {
        Ok(())
    }
}

/// VTK cell types this layer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellType {
    /// VTK_VERTEX (1): one point.
    Vertex,
    /// VTK_POLY_LINE (4): points joined in order.
    PolyLine,
    /// VTK_LINE (3): two points.
    Line,
}

impl CellType {
    /// The VTK type code.
    pub fn code(self) -> u8 {
        match self {
            Self::Vertex => VTK_VERTEX,
            Self::PolyLine => VTK_POLY_LINE,
            Self::Line => VTK_LINE,
        }
    }
}

/// The geometry of a VTK ImageData: node (i, j, k) of the extent sits at
/// `origin + (i, j, k) ∘ spacing` (identity `Direction`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageGrid {
    /// Position of index (0, 0, 0) (m).
    pub origin: [f64; 3],
    /// Node spacing along x, y, z (m), > 0.
    pub spacing: [f64; 3],
    /// `WholeExtent` `[i0, i1, j0, j1, k0, k1]` (inclusive node indices).
    pub extent: [i64; 6],
}

impl ImageGrid {
    /// A 2-D grid of `nx × ny` nodes (nz = 1), first node at (x0, y0), spacing (dx, dy);
    /// extent `[0, nx−1, 0, ny−1, 0, 0]`, z spacing min(dx, dy) (the thickness of the slab that
    /// [`write_image_data`](super::write_image_data) stores a planar grid as).
    pub fn planar(x0: f64, y0: f64, dx: f64, dy: f64, nx: usize, ny: usize) -> Self {
        Self {
            origin: [x0, y0, 0.0],
            spacing: [dx, dy, dx.min(dy)],
            extent: [0, nx as i64 - 1, 0, ny as i64 - 1, 0, 0],
        }
    }

    /// Nodes along x, y, z (`extent[2a+1] − extent[2a] + 1`; 0 if the extent is inverted).
    pub fn dims(&self) -> [usize; 3] {
        let d = |a: usize| (self.extent[2 * a + 1] - self.extent[2 * a] + 1).max(0) as usize;
        [d(0), d(1), d(2)]
    }

    /// Number of nodes.
    pub fn n_points(&self) -> usize {
        self.dims().iter().product()
    }

    /// Position of node (i, j) counted from the start of the extent (z ignored).
    pub fn node(&self, i: usize, j: usize) -> Point2 {
        Point2::new(
            self.origin[0] + (self.extent[0] + i as i64) as f64 * self.spacing[0],
            self.origin[1] + (self.extent[2] + j as i64) as f64 * self.spacing[1],
        )
    }

    /// Check that the origin is finite, the spacing finite and > 0, the extent not inverted.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if !self.origin.iter().all(|x| x.is_finite()) {
            return Err(format!("Origin {:?} is not finite", self.origin));
        }
        if !self.spacing.iter().all(|&h| h.is_finite() && h > 0.0) {
            return Err(format!("Spacing {:?} must be finite and > 0", self.spacing));
        }
        if (0..3).any(|a| self.extent[2 * a + 1] < self.extent[2 * a]) {
            return Err(format!("WholeExtent {:?} is inverted", self.extent));
        }
        Ok(())
    }
}
