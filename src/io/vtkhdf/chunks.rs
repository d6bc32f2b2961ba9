//! The chunks of the growing datasets, filtered here and handed to HDF5 whole
//! (`H5Dwrite_chunk`): the same shuffle + deflate pipeline that the datasets declare, so the
//! files are unchanged in kind and any HDF5 reader inflates them with its own zlib — only the
//! deflate is `zlib-rs` instead of the zlib the HDF5 library was built with. On the chunks of
//! S2's trajectory file, `zlib-rs` at level 1 took about a third of the time of zlib's level 1
//! for about a fifth more bytes, at level 2 about half the time for the same bytes.
//!
//! A write-out that ends inside a chunk writes that chunk padded (the padding lies past the
//! dataset's extent and is never read); the next write-out reads its rows back and writes the
//! chunk again with the new rows. The data a reader sees are those given, row for row.

use std::path::Path;

use hdf5::{Dataset, H5Type};
use hdf5_sys::h5d::H5Dwrite_chunk;
use hdf5_sys::h5p::H5P_DEFAULT;
use ndarray::{IxDyn, s};

use super::schema::{CHUNK_ROWS, DEFLATE_LEVEL};
use crate::io::IoError;
use crate::io::error::Hdf5Context;

/// The value types of the datasets: plain numbers, whose bytes are their value.
pub(crate) trait Plain: H5Type + Copy + Default {}
impl Plain for f64 {}
impl Plain for i64 {}
impl Plain for i32 {}
impl Plain for u8 {}

/// The bytes of `values` as laid out in memory (native order, as the datasets are declared).
fn bytes_of<T: Plain>(values: &[T]) -> &[u8] {
    // SAFETY: `Plain` types are plain numbers without padding; any byte is initialised.
    unsafe {
        std::slice::from_raw_parts(values.as_ptr().cast::<u8>(), std::mem::size_of_val(values))
    }
}

/// HDF5's shuffle filter: byte j of element i goes to `j·n + i` (n elements of `size` bytes).
pub(crate) fn shuffle(bytes: &[u8], size: usize, out: &mut Vec<u8>) {
    out.clear();
    if size <= 1 || bytes.len() < 2 * size {
        out.extend_from_slice(bytes);
        return;
    }
    let n = bytes.len() / size;
    out.resize(bytes.len(), 0);
    for j in 0..size {
        let dst = &mut out[j * n..(j + 1) * n];
        for (i, d) in dst.iter_mut().enumerate() {
            *d = bytes[i * size + j];
        }
    }
    // Bytes past whole elements stay in place (there are none for whole rows).
    out[n * size..].copy_from_slice(&bytes[n * size..]);
}

/// A zlib stream (RFC 1950, what HDF5's deflate filter stores) of `input` at `level`, or
/// `None` if it would not be shorter than the input (the chunk is then stored unfiltered by
/// deflate, as HDF5's optional deflate does).
pub(crate) fn deflate(input: &[u8], level: u32) -> Option<Vec<u8>> {
    let mut c = flate2::Compress::new(flate2::Compression::new(level), true);
    let mut out = Vec::with_capacity(input.len());
    match c.compress_vec(input, &mut out, flate2::FlushCompress::Finish) {
        Ok(flate2::Status::StreamEnd) => Some(out),
        _ => None,
    }
}

/// Whether `ds` has the shuffle + deflate pipeline that [`append_rows`] writes itself.
pub(crate) fn filtered(ds: &Dataset) -> bool {
    use hdf5::filters::Filter;
    matches!(
        ds.filters().as_slice(),
        [Filter::Shuffle, Filter::Deflate(_)]
    )
}

/// Grow `ds` (chunked by [`CHUNK_ROWS`] rows, shuffle + deflate) from `old` to `old + n`
/// rows holding `values` (n × `components`, flat), chunk by chunk.
pub(crate) fn append_rows<T: Plain>(
    ds: &Dataset,
    old: usize,
    values: &[T],
    components: usize,
    path: &Path,
) -> Result<(), IoError> {
    let n = values.len() / components;
    let what = || format!("append {n} rows to {}", ds.name());
    let first = old / CHUNK_ROWS * CHUNK_ROWS;
    // Rows already in the first chunk touched: read back, written again with the new ones.
    let mut rows: Vec<T> = if first < old {
        let back = if components == 1 {
            ds.read_slice::<T, _, IxDyn>(s![first..old])
        } else {
            ds.read_slice::<T, _, IxDyn>(s![first..old, ..])
        };
        back.ctx(path, what)?.iter().copied().collect()
    } else {
        Vec::new()
    };
    rows.extend_from_slice(values);
    if components == 1 {
        ds.resize(old + n).ctx(path, what)?;
    } else {
        ds.resize((old + n, components)).ctx(path, what)?;
    }
    let size = std::mem::size_of::<T>();
    let per_chunk = CHUNK_ROWS * components;
    let mut padded: Vec<T> = Vec::new();
    let mut shuffled = Vec::with_capacity(per_chunk * size);
    for (k, piece) in rows.chunks(per_chunk).enumerate() {
        let whole = if piece.len() == per_chunk {
            piece
        } else {
            padded.clear();
            padded.extend_from_slice(piece);
            padded.resize(per_chunk, T::default());
            &padded
        };
        shuffle(bytes_of(whole), size, &mut shuffled);
        let compressed = deflate(&shuffled, u32::from(DEFLATE_LEVEL));
        // Filter mask: bit i set = filter i of the pipeline (0 shuffle, 1 deflate) skipped.
        let (mask, data) = match &compressed {
            Some(z) => (0u32, z.as_slice()),
            None => (1u32 << 1, shuffled.as_slice()),
        };
        let row0 = (first + k * CHUNK_ROWS) as u64;
        let offset = [row0, 0u64];
        // SAFETY: `offset` has the dataset's rank (1 or 2) entries at least; `data` is valid
        // for `data.len()` bytes; HDF5 calls are serialised by the library lock, under which
        // the error stack of a failed call is read (it carries the system's reason, e.g. a
        // full disk).
        hdf5::sync::sync(|| {
            let status = unsafe {
                H5Dwrite_chunk(
                    ds.id(),
                    H5P_DEFAULT,
                    mask,
                    offset.as_ptr(),
                    data.len(),
                    data.as_ptr().cast(),
                )
            };
            if status < 0 {
                Err(hdf5::Error::query().unwrap_or_else(|e| e))
            } else {
                Ok(())
            }
        })
        .ctx(path, || {
            format!("{}: write the chunk at row {row0}", what())
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shuffle_groups_the_bytes_by_their_place_in_the_element() {
        let v: [u32; 3] = [0x0403_0201, 0x1413_1211, 0x2423_2221];
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let mut out = Vec::new();
        shuffle(&bytes, 4, &mut out);
        assert_eq!(
            out,
            [
                0x01, 0x11, 0x21, 0x02, 0x12, 0x22, 0x03, 0x13, 0x23, 0x04, 0x14, 0x24
            ]
        );
        // One-byte elements (and a single element) are left as they are.
        shuffle(&bytes, 1, &mut out);
        assert_eq!(out, bytes);
        shuffle(&bytes[..4], 4, &mut out);
        assert_eq!(out, &bytes[..4]);
    }

    #[test]
    fn a_deflated_chunk_is_a_zlib_stream_of_the_input_and_noise_is_left_unfiltered() {
        use std::io::Read;
        let values: Vec<f64> = (0..CHUNK_ROWS)
            .map(|i| 1.0 + (i as f64 * 0.37).sin())
            .collect();
        let mut data = Vec::new();
        shuffle(bytes_of(&values), 8, &mut data);
        let z = deflate(&data, 1).expect("shuffled floats shrink");
        assert!(z.len() < data.len());
        let mut back = Vec::new();
        flate2::read::ZlibDecoder::new(&z[..])
            .read_to_end(&mut back)
            .unwrap();
        assert_eq!(back, data);
        // A xorshift byte stream does not shrink under deflate.
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let noise: Vec<u8> = (0..4096)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect();
        assert_eq!(deflate(&noise, 1), None);
    }
}
