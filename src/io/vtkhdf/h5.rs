//! HDF5 building blocks of the writers: the `/VTKHDF` root, string attributes, provenance, and
//! resizable chunked datasets that grow by rows.

use std::path::Path;

use hdf5::types::{FixedAscii, VarLenUnicode};
use hdf5::{Dataset, File, Group, H5Type};
use ndarray::{ArrayView2, s};

use super::batch::ArrayData;
use super::chunks::{Plain, Tail};
use super::schema::{ArraySpec, CHUNK_ROWS, DEFLATE_LEVEL, ScalarType, VtkType};
use crate::io::atomic::StagedFile;
use crate::io::error::{Hdf5Context, invalid, io_err};
use crate::io::{IoError, Provenance};

/// Create the HDF5 file `staged.temp_path()` (replacing any file there). The file is first
/// created by the operating system, so a directory that cannot take it (missing, read-only,
/// full) is reported with the final file's name and the system's reason, not HDF5's internals;
/// nothing is left behind on failure.
pub(crate) fn create_file(staged: &StagedFile) -> Result<File, IoError> {
    let tmp = staged.temp_path();
    let what = || {
        let name = tmp.file_name().unwrap_or_default().to_string_lossy();
        format!("cannot create the file (written as {name} until complete)")
    };
    std::fs::File::create(tmp).map_err(|e| io_err(staged.final_path(), what(), e))?;
    File::create(tmp)
        .ctx(staged.final_path(), what)
        .inspect_err(|_| staged.discard())
}

/// Write the provenance as string attributes of the root group `/`.
pub(crate) fn write_provenance(file: &File, prov: &Provenance, path: &Path) -> Result<(), IoError> {
    for (name, value) in prov.attributes() {
        write_str_attr(file, name, value, path)?;
    }
    Ok(())
}

/// Write a scalar variable-length UTF-8 string attribute (interior NULs are dropped: HDF5
/// strings cannot hold them).
fn write_str_attr(loc: &Group, name: &str, value: &str, path: &Path) -> Result<(), IoError> {
    let clean: String = value.chars().filter(|&c| c != '\0').collect();
    let v: VarLenUnicode = clean.parse().map_err(|e| {
        invalid(
            path,
            format!("attribute {name}: not storable as a string: {e}"),
        )
    })?;
    loc.new_attr::<VarLenUnicode>()
        .shape(())
        .create(name)
        .and_then(|a| a.write_scalar(&v))
        .ctx(path, || format!("write attribute {name}"))
}

/// Write the `Type` attribute as a fixed-length ASCII string of exactly `N` bytes.
fn write_type_attr<const N: usize>(g: &Group, ty: &str, path: &Path) -> Result<(), IoError> {
    debug_assert_eq!(ty.len(), N);
    let s = FixedAscii::<N>::from_ascii(ty.as_bytes())
        .map_err(|e| invalid(path, format!("Type {ty}: {e}")))?;
    g.new_attr::<FixedAscii<N>>()
        .shape(())
        .create("Type")
        .and_then(|a| a.write_scalar(&s))
        .ctx(path, || "write /VTKHDF Type attribute".into())
}

/// Create `/VTKHDF` with `Version = [1, 0]`, `Type`, and empty `PointData`, `CellData`,
/// `FieldData` groups.
pub(crate) fn create_root(file: &File, ty: VtkType, path: &Path) -> Result<Group, IoError> {
    let root = file
        .create_group("VTKHDF")
        .ctx(path, || "create group /VTKHDF".into())?;
    root.new_attr_builder()
        .with_data(&[1i64, 0])
        .create("Version")
        .ctx(path, || "write /VTKHDF Version attribute".into())?;
    // The fixed-string length is a type parameter: one arm per type name.
    match ty {
        VtkType::UnstructuredGrid => write_type_attr::<16>(&root, ty.name(), path)?,
        VtkType::ImageData => write_type_attr::<9>(&root, ty.name(), path)?,
    }
    for g in ["PointData", "CellData", "FieldData"] {
        root.create_group(g)
            .ctx(path, || format!("create group /VTKHDF/{g}"))?;
    }
    Ok(root)
}

/// A resizable, chunked (shuffle + deflate) dataset of `T` with `components` columns
/// (1 → shape (0,), k > 1 → shape (0, k)).
pub(crate) fn create_resizable<T: H5Type>(
    g: &Group,
    name: &str,
    components: usize,
    path: &Path,
) -> Result<Dataset, IoError> {
    let b = g.new_dataset::<T>();
    let b = if hdf5::filters::deflate_available() {
        b.shuffle().deflate(DEFLATE_LEVEL)
    } else {
        b
    };
    let res = if components == 1 {
        b.chunk(CHUNK_ROWS).shape(0..).create(name)
    } else {
        b.chunk((CHUNK_ROWS, components))
            .shape((0.., components))
            .create(name)
    };
    res.ctx(path, || format!("create dataset {}/{name}", g.name()))
}

/// [`create_resizable`] for a declared array.
pub(crate) fn create_resizable_as(
    g: &Group,
    spec: &ArraySpec,
    path: &Path,
) -> Result<Dataset, IoError> {
    match spec.scalar {
        ScalarType::F64 => create_resizable::<f64>(g, &spec.name, spec.components, path),
        ScalarType::I64 => create_resizable::<i64>(g, &spec.name, spec.components, path),
        ScalarType::I32 => create_resizable::<i32>(g, &spec.name, spec.components, path),
        ScalarType::U8 => create_resizable::<u8>(g, &spec.name, spec.components, path),
    }
}

/// Grow `ds` from `old` to `old + n` rows and write `values` (n × components, flat) there
/// (a shuffle + deflate dataset chunk by chunk, [`super::chunks::append_rows`], whose partly
/// filled last chunk `tail` keeps between calls).
pub(crate) fn append_rows<T: Plain>(
    ds: &Dataset,
    old: usize,
    values: &[T],
    components: usize,
    path: &Path,
    tail: &mut Tail,
) -> Result<(), IoError> {
    let n = values.len() / components;
    if n == 0 {
        return Ok(());
    }
    if super::chunks::filtered(ds) {
        return super::chunks::append_rows(ds, old, values, components, path, tail);
    }
    let what = || format!("append {n} rows to {}", ds.name());
    if components == 1 {
        ds.resize(old + n).ctx(path, what)?;
        ds.write_slice(values, s![old..old + n]).ctx(path, what)
    } else {
        ds.resize((old + n, components)).ctx(path, what)?;
        let view = ArrayView2::from_shape((n, components), values)
            .map_err(|e| invalid(path, format!("{}: {e}", what())))?;
        ds.write_slice(view, s![old..old + n, ..]).ctx(path, what)
    }
}

/// [`append_rows`] for a typed column.
pub(crate) fn append_column(
    ds: &Dataset,
    old: usize,
    col: &ArrayData,
    components: usize,
    path: &Path,
    tail: &mut Tail,
) -> Result<(), IoError> {
    match col {
        ArrayData::F64(v) => append_rows(ds, old, v, components, path, tail),
        ArrayData::I64(v) => append_rows(ds, old, v, components, path, tail),
        ArrayData::I32(v) => append_rows(ds, old, v, components, path, tail),
        ArrayData::U8(v) => append_rows(ds, old, v, components, path, tail),
    }
}

/// Resize `ds` to `rows` rows (keeping its columns).
pub(crate) fn resize_rows(ds: &Dataset, rows: usize) -> hdf5::Result<()> {
    let shape = ds.shape();
    if shape.len() == 2 {
        ds.resize((rows, shape[1]))
    } else {
        ds.resize(rows)
    }
}
