//! The chunks of the growing datasets, filtered here and handed to HDF5 whole
//! (`H5Dwrite_chunk`): the same shuffle + deflate pipeline that the datasets declare, so the
//! files are unchanged in kind and any HDF5 reader inflates them with its own zlib — only the
//! deflate is `zlib-rs` instead of the zlib the HDF5 library was built with. On the chunks of
//! S2's trajectory file, `zlib-rs` at level 1 took about a third of the time of zlib's level 1
//! for about a fifth more bytes, at level 2 about half the time for the same bytes. Within a
//! chunk's stream, the shuffled planes in which level 1 would find few repeats (the low bytes
//! of most floats) are stored instead of deflated ([`deflate_planes`]): its fixed codes would
//! only lengthen them, at tens of instructions a byte.
//!
//! A write-out that ends inside a chunk writes that chunk padded (the padding lies past the
//! dataset's extent and is never read); the next write-out writes the chunk again with the
//! new rows, taking the rows already there from the writer's [`Tail`] (or reading them back).
//! The data a reader sees are those given, row for row.

use std::path::Path;

use hdf5::{Dataset, H5Type};
use hdf5_sys::h5d::H5Dwrite_chunk;
use hdf5_sys::h5p::H5P_DEFAULT;
use ndarray::{IxDyn, s};
use rayon::prelude::*;

use super::schema::{CHUNK_ROWS, DEFLATE_LEVEL};
use crate::io::IoError;
use crate::io::error::Hdf5Context;

/// The value types of the datasets: plain numbers, whose bytes are their value.
pub(crate) trait Plain: H5Type + Copy + Default + Send + Sync {}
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
#[cfg(test)]
fn shuffle(bytes: &[u8], size: usize, out: &mut Vec<u8>) {
    out.clear();
    if size <= 1 || bytes.len() < 2 * size {
        out.extend_from_slice(bytes);
        return;
    }
    let n = bytes.len() / size;
    out.resize(bytes.len(), 0);
    // Byte by byte, the filter's definition: the reference the gathers are tested against.
    for j in 0..size {
        for i in 0..n {
            out[j * n + i] = bytes[i * size + j];
        }
    }
    // Bytes past whole elements stay in place (there are none for whole rows).
    out[n * size..].copy_from_slice(&bytes[n * size..]);
}

/// [`shuffle`] of `real` (whole elements of `size` bytes) followed by zero elements up to
/// `total` elements, into `out` (`total · size` bytes): byte j of element i goes to
/// `j·total + i`, and every byte past the real elements of each plane is set to zero.
fn shuffle_padded(real: &[u8], size: usize, total: usize, out: &mut [u8]) {
    debug_assert_eq!(out.len(), total * size);
    let n = real.len() / size;
    debug_assert!(n <= total && n * size == real.len());
    match size {
        2 => gather::<2>(real, total, out),
        4 => gather::<4>(real, total, out),
        8 => gather8(real, total, out),
        _ => {
            for (j, plane) in out.chunks_exact_mut(total).enumerate() {
                for (d, e) in plane.iter_mut().zip(real.chunks_exact(size)) {
                    *d = e[j];
                }
            }
        }
    }
    for plane in out.chunks_exact_mut(total) {
        plane[n..].fill(0);
    }
}

/// The gather of [`shuffle_padded`] for `S`-byte elements, eight elements at a time (the
/// fixed sizes let the compiler drop the bounds checks and keep the bytes in registers).
fn gather<const S: usize>(real: &[u8], total: usize, out: &mut [u8]) {
    let n = real.len() / S;
    let blocks = real.chunks_exact(8 * S);
    let rest = blocks.remainder();
    for (b, block) in blocks.enumerate() {
        let mut planes = [[0u8; 8]; S];
        for (i, e) in block.chunks_exact(S).enumerate() {
            for j in 0..S {
                planes[j][i] = e[j];
            }
        }
        for (j, p) in planes.iter().enumerate() {
            out[j * total + 8 * b..j * total + 8 * b + 8].copy_from_slice(p);
        }
    }
    let done = n - rest.len() / S;
    for (i, e) in rest.chunks_exact(S).enumerate() {
        for j in 0..S {
            out[j * total + done + i] = e[j];
        }
    }
}

/// The gather of [`shuffle_padded`] for 8-byte elements: eight elements at a time, as an
/// 8 × 8 byte transpose of eight words (three rounds of block swaps: 4 × 4, 2 × 2, 1 × 1).
fn gather8(real: &[u8], total: usize, out: &mut [u8]) {
    let n = real.len() / 8;
    let blocks = real.chunks_exact(64);
    let rest = blocks.remainder();
    for (b, block) in blocks.enumerate() {
        let mut x = [0u64; 8];
        for (w, e) in x.iter_mut().zip(block.chunks_exact(8)) {
            *w = u64::from_le_bytes([e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]]);
        }
        transpose8(&mut x);
        for (j, w) in x.iter().enumerate() {
            out[j * total + 8 * b..j * total + 8 * b + 8].copy_from_slice(&w.to_le_bytes());
        }
    }
    let done = n - rest.len() / 8;
    for (i, e) in rest.chunks_exact(8).enumerate() {
        for (j, &byte) in e.iter().enumerate() {
            out[j * total + done + i] = byte;
        }
    }
}

/// Transpose the 8 × 8 bytes of `x` (byte j of word i, little-endian, goes to byte i of word j).
fn transpose8(x: &mut [u64; 8]) {
    for (shift, mask, pairs) in [
        (
            32u32,
            0x0000_0000_FFFF_FFFFu64,
            [(0usize, 4usize), (1, 5), (2, 6), (3, 7)],
        ),
        (16, 0x0000_FFFF_0000_FFFF, [(0, 2), (1, 3), (4, 6), (5, 7)]),
        (8, 0x00FF_00FF_00FF_00FF, [(0, 1), (2, 3), (4, 5), (6, 7)]),
    ] {
        for (i, k) in pairs {
            let (a, b) = (x[i], x[k]);
            x[i] = (a & mask) | ((b & mask) << shift);
            x[k] = ((a >> shift) & mask) | (b & !mask);
        }
    }
}

thread_local! {
    /// Per thread: the deflate state's level, the state (reset between chunks, so each chunk
    /// is one stream as from a new state) and the buffer chunks are shuffled into.
    static SCRATCH: std::cell::RefCell<Option<(u32, flate2::Compress, Vec<u8>)>> =
        const { std::cell::RefCell::new(None) };
}

/// A zlib stream (RFC 1950, what HDF5's deflate filter stores) of `input` at `level`, or
/// `None` if it would not be shorter than the input (the chunk is then stored unfiltered by
/// deflate, as HDF5's optional deflate does).
#[cfg(test)]
fn deflate(input: &[u8], level: u32) -> Option<Vec<u8>> {
    let mut c = flate2::Compress::new(flate2::Compression::new(level), true);
    deflate_with(&mut c, input)
}

/// [`deflate`] with the state `c` (fresh or reset: the stream does not depend on which).
#[cfg(test)]
fn deflate_with(c: &mut flate2::Compress, input: &[u8]) -> Option<Vec<u8>> {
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

/// The rows of a growing dataset's partly filled last chunk as last written, kept by the
/// writer so that the next append does not read them back from the file (and inflate them).
#[derive(Debug, Default)]
pub(crate) struct Tail {
    /// First row of the chunk held, and its rows' bytes; `None`: not known (read back).
    rows: Option<(usize, Vec<u8>)>,
}

impl Tail {
    /// The bytes of rows `first..old` if this tail holds exactly them; the tail is left
    /// unknown.
    fn take(&mut self, first: usize, old: usize, row_bytes: usize) -> Option<Vec<u8>> {
        match self.rows.take() {
            Some((start, b)) if start == first && b.len() == (old - first) * row_bytes => Some(b),
            _ => None,
        }
    }
}

/// Grow `ds` (chunked by [`CHUNK_ROWS`] rows, shuffle + deflate) from `old` to `old + n`
/// rows holding `values` (n × `components`, flat), chunk by chunk. The rows already in the
/// first chunk touched come from `tail` if it holds them, else they are read back; `tail`
/// then holds the rows of the new last chunk if it is partly filled (unknown if this fails).
pub(crate) fn append_rows<T: Plain>(
    ds: &Dataset,
    old: usize,
    values: &[T],
    components: usize,
    path: &Path,
    tail: &mut Tail,
) -> Result<(), IoError> {
    let n = values.len() / components;
    let what = || format!("append {n} rows to {}", ds.name());
    let size = std::mem::size_of::<T>();
    let row_bytes = size * components;
    let first = old / CHUNK_ROWS * CHUNK_ROWS;
    let kept = tail.take(first, old, row_bytes);
    // Rows already in the first chunk touched: written again with the new ones.
    let joined: Vec<u8>;
    let rows: &[u8] = if first == old {
        bytes_of(values)
    } else {
        let mut back = match kept {
            Some(b) => b,
            None => {
                let back = if components == 1 {
                    ds.read_slice::<T, _, IxDyn>(s![first..old])
                } else {
                    ds.read_slice::<T, _, IxDyn>(s![first..old, ..])
                };
                let back: Vec<T> = back.ctx(path, what)?.iter().copied().collect();
                bytes_of(&back).to_vec()
            }
        };
        back.extend_from_slice(bytes_of(values));
        joined = back;
        &joined
    };
    if components == 1 {
        ds.resize(old + n).ctx(path, what)?;
    } else {
        ds.resize((old + n, components)).ctx(path, what)?;
    }
    let chunk_bytes = CHUNK_ROWS * row_bytes;
    // The chunks are filtered in parallel (rayon's global pool, not the trackers'), then
    // handed to HDF5 one by one in order.
    let filtered: Vec<(u32, Vec<u8>)> = rows
        .par_chunks(chunk_bytes)
        .map(|piece| filter_chunk(piece, CHUNK_ROWS * components, size))
        .collect();
    for (k, (mask, data)) in filtered.iter().enumerate() {
        let row0 = (first + k * CHUNK_ROWS) as u64;
        write_chunk(ds, row0, *mask, data).ctx(path, || {
            format!("{}: write the chunk at row {row0}", what())
        })?;
    }
    let end = old + n;
    let last = end / CHUNK_ROWS * CHUNK_ROWS;
    tail.rows = Some((last, rows[(last - first) * row_bytes..].to_vec()));
    Ok(())
}

/// Hand one filtered chunk (`mask`, `data`) at row `row0` of `ds` to HDF5.
fn write_chunk(ds: &Dataset, row0: u64, mask: u32, data: &[u8]) -> hdf5::Result<()> {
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
}

/// One chunk's rows (`piece`: the bytes of at most `per_chunk` values of `size` bytes; a
/// short last chunk is padded with zeros) shuffled and deflated: the filter mask (bit i set =
/// filter i of the pipeline skipped: 0 shuffle, 1 deflate) and the bytes to store. Only the
/// real values are gathered; the padding's planes are zero-filled. The deflate state and the
/// shuffle buffer are kept per thread.
fn filter_chunk(piece: &[u8], per_chunk: usize, size: usize) -> (u32, Vec<u8>) {
    SCRATCH.with_borrow_mut(|scratch| {
        let (level, c, buf) = match scratch {
            Some((l, c, b)) => {
                c.reset();
                (l, c, b)
            }
            None => {
                let level = u32::from(DEFLATE_LEVEL);
                let c = flate2::Compress::new(flate2::Compression::new(level), true);
                let (l, c, b) = scratch.insert((level, c, Vec::new()));
                (l, c, b)
            }
        };
        buf.resize(per_chunk * size, 0);
        if size <= 1 {
            buf[..piece.len()].copy_from_slice(piece);
            buf[piece.len()..].fill(0);
        } else {
            shuffle_padded(piece, size, per_chunk, buf);
        }
        let real = piece.len() / size.max(1);
        match deflate_planes(c, level, buf, per_chunk, real) {
            Some(z) => (0, z),
            None => (1 << 1, buf.clone()),
        }
    })
}

/// The zlib stream of a shuffled chunk `buf` (planes of `total` bytes, the first `real` of
/// each from values, the rest zero padding), made with the state `c` (fresh or reset; its
/// level is `*level` and is left in it): each plane's values at [`DEFLATE_LEVEL`], or stored
/// (level 0) where they look like noise to it ([`looks_like_noise`]: the low bytes of most
/// floats), and the padding at [`DEFLATE_LEVEL`]. `None` if the stream would not be shorter
/// than `buf` (the chunk is then stored unfiltered by deflate).
fn deflate_planes(
    c: &mut flate2::Compress,
    level: &mut u32,
    buf: &[u8],
    total: usize,
    real: usize,
) -> Option<Vec<u8>> {
    use flate2::{Compression, FlushCompress, Status};
    let mut out = Vec::with_capacity(buf.len());
    let mut feed = |seg: &[u8], lvl: u32, out: &mut Vec<u8>| -> Option<()> {
        if seg.is_empty() {
            return Some(());
        }
        if lvl != *level {
            // A level changes between blocks: flush what came before (nothing at the start).
            if c.total_in() > 0 {
                c.compress_vec(&[], out, FlushCompress::Partial).ok()?;
            }
            c.set_level(Compression::new(lvl)).ok()?;
            *level = lvl;
        }
        let before = c.total_in();
        c.compress_vec(seg, out, FlushCompress::None).ok()?;
        // All taken unless the output is full (the stream would not be shorter).
        (c.total_in() - before == seg.len() as u64).then_some(())
    };
    let deflate_level = u32::from(DEFLATE_LEVEL);
    for plane in buf.chunks_exact(total) {
        let (values, padding) = plane.split_at(real);
        let lvl = if looks_like_noise(values) {
            0
        } else {
            deflate_level
        };
        feed(values, lvl, &mut out)?;
        feed(padding, deflate_level, &mut out)?;
    }
    match c.compress_vec(&[], &mut out, FlushCompress::Finish) {
        Ok(Status::StreamEnd) => Some(out),
        _ => None,
    }
}

/// Whether deflate at level 1 would find little to shorten in `bytes`: fewer than one in
/// eight of the 4-byte windows of four evenly spaced 256-byte pieces of it repeat an earlier
/// window (as remembered by a 1024-entry table, one window per slot). Level 1
/// (`deflate_quick`) codes bytes with fixed codes of 8 or 9 bits, so it gains only from such
/// repeats: on the low bytes of floats, also where every third value is an exact zero (the z
/// of points and vectors), it lengthens the data, at tens of instructions a byte. Counters
/// (0, 1, 2, …) and runs repeat and are deflated. Fewer than 1024 bytes are always deflated.
fn looks_like_noise(bytes: &[u8]) -> bool {
    const PIECE: usize = 256;
    // A slot holds its window xor this mark, so that the zeroed table holds no window.
    const MARK: u32 = 0x9E37_79B9;
    if bytes.len() < 1024 {
        return false;
    }
    let spacing = (bytes.len() - PIECE) / 3;
    let mut seen = [0u32; 1024];
    let (mut repeats, mut n) = (0usize, 0usize);
    for k in 0..4 {
        let piece = &bytes[k * spacing..k * spacing + PIECE];
        for w in piece.windows(4) {
            let v = u32::from_le_bytes([w[0], w[1], w[2], w[3]]);
            let slot = (v.wrapping_mul(2_654_435_761) >> 22) as usize;
            repeats += usize::from(seen[slot] == v ^ MARK);
            seen[slot] = v ^ MARK;
            n += 1;
        }
    }
    repeats * 8 < n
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
    fn the_byte_transpose_moves_byte_j_of_word_i_to_byte_i_of_word_j() {
        let mut x = [0u64; 8];
        for (i, w) in x.iter_mut().enumerate() {
            *w = u64::from_le_bytes(std::array::from_fn(|j| (16 * i + j) as u8));
        }
        transpose8(&mut x);
        for (j, w) in x.iter().enumerate() {
            assert_eq!(w.to_le_bytes(), std::array::from_fn(|i| (16 * i + j) as u8));
        }
    }

    #[test]
    fn the_padded_shuffle_is_the_shuffle_of_the_values_followed_by_zeros() {
        // Element counts below, at and past a block of 8, sizes with and without a fast path.
        for size in [2usize, 3, 4, 8] {
            for (n, total) in [
                (0usize, 16usize),
                (1, 16),
                (7, 16),
                (8, 16),
                (13, 32),
                (32, 32),
            ] {
                let real: Vec<u8> = (0..n * size).map(|i| (i * 37 + 11) as u8 | 1).collect();
                let mut padded = real.clone();
                padded.resize(total * size, 0);
                let mut want = Vec::new();
                shuffle(&padded, size, &mut want);
                // A reused buffer holds old bytes: the padding must be written, not assumed.
                let mut out = vec![0xAAu8; total * size];
                shuffle_padded(&real, size, total, &mut out);
                assert_eq!(out, want, "size {size}, {n} of {total} elements");
            }
        }
    }

    fn xorshift_bytes(n: usize) -> Vec<u8> {
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect()
    }

    #[test]
    fn noise_is_told_from_counters_runs_and_smooth_bytes() {
        assert!(looks_like_noise(&xorshift_bytes(8192)));
        // Noise with every third byte zero (a shuffled plane of x, y, 0 vectors) has no
        // repeats either.
        let mut xy0 = xorshift_bytes(8192);
        xy0.iter_mut().step_by(3).for_each(|b| *b = 0);
        assert!(looks_like_noise(&xy0));
        let counter: Vec<u8> = (0..8192u32).map(|i| i as u8).collect();
        assert!(!looks_like_noise(&counter), "uniform bytes, constant steps");
        assert!(!looks_like_noise(&[7u8; 8192]));
        let smooth: Vec<u8> = (0..8192u32).map(|i| (i / 40) as u8).collect();
        assert!(!looks_like_noise(&smooth));
        assert!(
            !looks_like_noise(&xorshift_bytes(1000)),
            "too short to tell"
        );
    }

    #[test]
    fn a_chunk_with_stored_noise_planes_inflates_to_the_shuffled_chunk() {
        use std::io::Read;
        // Four planes of 8192 bytes, 5000 of each from values: noise, a counter, noise,
        // a constant; the rest zero padding.
        let (total, real) = (8192usize, 5000usize);
        let noise = xorshift_bytes(2 * real);
        let mut buf = vec![0u8; 4 * total];
        for i in 0..real {
            buf[i] = noise[i];
            buf[total + i] = i as u8;
            buf[2 * total + i] = noise[real + i];
            buf[3 * total + i] = 0x40;
        }
        let mut c = flate2::Compress::new(flate2::Compression::new(1), true);
        let mut level = 1;
        let z = deflate_planes(&mut c, &mut level, &buf, total, real).expect("shrinks");
        let mut back = Vec::new();
        flate2::read::ZlibDecoder::new(&z[..])
            .read_to_end(&mut back)
            .unwrap();
        assert_eq!(back, buf);
        // The noise is stored (about its own length), the rest deflates to little.
        assert!(z.len() < 2 * real + 1000, "{} bytes", z.len());
        assert!(z.len() <= deflate(&buf, 1).unwrap().len());
        // The state ends at level 0 or 1 and a reset one gives the same stream again.
        c.reset();
        let again = deflate_planes(&mut c, &mut level, &buf, total, real).unwrap();
        assert_eq!(again, z);
    }

    #[test]
    fn a_reset_deflate_state_gives_the_stream_of_a_new_one() {
        let a: Vec<u8> = (0..20_000u32).map(|i| (i % 251) as u8).collect();
        let b: Vec<u8> = (0..30_000u32).map(|i| (i * i % 13) as u8).collect();
        let mut c = flate2::Compress::new(flate2::Compression::new(1), true);
        deflate_with(&mut c, &a).unwrap();
        c.reset();
        assert_eq!(deflate_with(&mut c, &b), deflate(&b, 1));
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
