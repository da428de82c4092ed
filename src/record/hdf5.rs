//! The HDF5 layout of `RECORDS.md`: root attributes hold the metadata (strings as
//! variable-length UTF-8, numbers as f64/i64), optional `channel_order`; group `/channels`
//! holds one 1-D dataset per channel (f32, f64, i16 or i32; integers with `scale` and
//! `offset`: V = offset + scale * count) with attributes `unit`, `kind`,
//! `sensitivity_pa_per_v`.
//!
//! blastlab also writes a root attribute `meta_order` (comma-separated keys) so the order of
//! the metadata survives a round trip; files without it are read in attribute-name order.
//! Files are written without object timestamps, so the same record gives the same bytes.

use super::error::{RecordError, Result};
use super::model::{Channel, Meta, MetaValue, Record};
use hdf5::types::{FixedAscii, FixedUnicode, TypeDescriptor, VarLenAscii, VarLenUnicode};
use std::path::Path;

/// Root attributes that describe the layout itself rather than the shot.
const LAYOUT_ATTRS: &[&str] = &["channel_order", "meta_order"];
/// Elements per chunk when writing (256 KiB of f32).
const CHUNK: usize = 1 << 16;
/// Deflate level of archived records: on a 2 s, 6-channel record of 16-bit samples level 2
/// makes 7.73 MB against level 4's 7.60 MB (+1.8%) in 12% less time; level 1 (zlib-rs's
/// fast strategy) makes 11.9 MB (BENCHMARKS.md).
const DEFLATE_LEVEL: u8 = 2;

/// The HDF5 signature (at offset 0, or 512, 1024, ... after a user block).
pub const SIGNATURE: &[u8] = b"\x89HDF\r\n\x1a\n";

fn h5err(path: &Path, object: impl Into<String>, e: impl Into<crate::error::Cause>) -> RecordError {
    RecordError::Hdf5 {
        path: path.to_path_buf(),
        object: object.into(),
        source: e.into(),
    }
}

/// Read one attribute as a metadata value; arrays become comma lists.
fn read_attr(path: &Path, obj: &str, attr: &hdf5::Attribute) -> Result<MetaValue> {
    let name = attr.name();
    let place = || {
        format!(
            "{obj} attribute {:?}",
            name.rsplit('/').next().unwrap_or(&name)
        )
    };
    let td = attr
        .dtype()
        .and_then(|d| d.to_descriptor())
        .map_err(|e| h5err(path, place(), e))?;
    let scalar = attr.ndim() == 0 || attr.size() == 1;
    // libhdf5 hands strings over as bytes it has not checked: a damaged file's are not UTF-8
    let text = |b: &[u8]| -> Result<String> {
        std::str::from_utf8(b)
            .map(str::to_string)
            .map_err(|_| h5err(path, place(), "the string is not UTF-8 (a damaged file?)"))
    };
    let value = match td {
        TypeDescriptor::VarLenUnicode if scalar => MetaValue::Text(text(
            attr.read_scalar::<VarLenUnicode>()
                .map_err(|e| h5err(path, place(), e))?
                .as_bytes(),
        )?),
        TypeDescriptor::VarLenAscii if scalar => MetaValue::Text(text(
            attr.read_scalar::<VarLenAscii>()
                .map_err(|e| h5err(path, place(), e))?
                .as_bytes(),
        )?),
        TypeDescriptor::FixedAscii(_) if scalar => MetaValue::Text(text(
            attr.read_scalar::<FixedAscii<4096>>()
                .map_err(|e| h5err(path, place(), e))?
                .as_bytes(),
        )?),
        TypeDescriptor::FixedUnicode(_) if scalar => MetaValue::Text(text(
            attr.read_scalar::<FixedUnicode<4096>>()
                .map_err(|e| h5err(path, place(), e))?
                .as_bytes(),
        )?),
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) | TypeDescriptor::Boolean
            if scalar =>
        {
            MetaValue::Int(
                attr.read_raw::<i64>()
                    .map_err(|e| h5err(path, place(), e))?[0],
            )
        }
        TypeDescriptor::Float(_) if scalar => MetaValue::Float(
            attr.read_raw::<f64>()
                .map_err(|e| h5err(path, place(), e))?[0],
        ),
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) | TypeDescriptor::Float(_) => {
            let v = attr
                .read_raw::<f64>()
                .map_err(|e| h5err(path, place(), e))?;
            MetaValue::Text(
                v.iter()
                    .map(|x| super::text::Shortest(*x).to_string())
                    .collect::<Vec<_>>()
                    .join(","),
            )
        }
        other => {
            return Err(h5err(
                path,
                place(),
                format!("attribute type {other} is not supported; expected a string or a number"),
            ))
        }
    };
    Ok(value)
}

fn attr_names(path: &Path, obj: &str, loc: &hdf5::Location) -> Result<Vec<String>> {
    loc.attr_names().map_err(|e| h5err(path, obj, e))
}

/// Read an HDF5 shot record.
pub fn read(path: &Path) -> Result<Record> {
    let file_len = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    let _inside = guard::Reading::begin(path, file_len);
    let file =
        hdf5::File::open(path).map_err(|e| h5err(path, "file", format!("cannot open: {e}")))?;
    let (meta, channel_order) = root_meta(path, &file)?;
    let group = file.group("channels").map_err(|_| {
        h5err(
            path,
            "/channels",
            "group is missing; expected one dataset per channel in /channels",
        )
    })?;
    let names = channel_names(path, &group, channel_order)?;
    let mut channels = Vec::with_capacity(names.len());
    for name in names {
        channels.push(read_channel(path, &group, name, file_len)?);
    }
    Ok(Record { meta, channels })
}

/// The root's attributes: the metadata in `meta_order`'s order, and `channel_order` when the
/// writer kept one.
fn root_meta(path: &Path, file: &hdf5::File) -> Result<(Meta, Option<Vec<String>>)> {
    let mut meta = Meta::new();
    let mut channel_order: Option<Vec<String>> = None;
    let mut meta_order: Option<Vec<String>> = None;
    for name in attr_names(path, "root", file)? {
        let attr = file
            .attr(&name)
            .map_err(|e| h5err(path, format!("root attribute {name:?}"), e))?;
        let value = read_attr(path, "root", &attr)?;
        let list = || {
            value
                .to_string()
                .split(',')
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect::<Vec<_>>()
        };
        match name.as_str() {
            "channel_order" => channel_order = Some(list()),
            "meta_order" => meta_order = Some(list()),
            _ => meta.set(name, value),
        }
    }
    if let Some(order) = &meta_order {
        meta.reorder(&order.iter().map(String::as_str).collect::<Vec<_>>());
    }
    Ok((meta, channel_order))
}

/// The datasets of `/channels`, those `channel_order` names first and in its order (each must
/// be there), the rest after them.
fn channel_names(
    path: &Path,
    group: &hdf5::Group,
    channel_order: Option<Vec<String>>,
) -> Result<Vec<String>> {
    let mut names = group
        .member_names()
        .map_err(|e| h5err(path, "/channels", e))?;
    if let Some(order) = channel_order {
        for n in &order {
            if !names.contains(n) {
                return Err(h5err(
                    path,
                    "root attribute \"channel_order\"",
                    format!("names channel {n:?}, which is not a dataset in /channels"),
                ));
            }
        }
        let rest: Vec<String> = names.into_iter().filter(|n| !order.contains(n)).collect();
        names = order;
        names.extend(rest);
    }
    Ok(names)
}

/// `/channels/NAME`: a 1-D dataset of floats, or of integer counts with `scale` and `offset`;
/// a size the file of `file_len` bytes cannot hold is refused before anything is allocated.
fn read_channel(path: &Path, group: &hdf5::Group, name: String, file_len: u64) -> Result<Channel> {
    let obj = format!("/channels/{name}");
    let ds = group.dataset(&name).map_err(|_| {
        h5err(
            path,
            &obj,
            "is not a dataset; expected a 1-D dataset of samples",
        )
    })?;
    if ds.ndim() != 1 {
        return Err(h5err(
            path,
            &obj,
            format!(
                "dataset has rank {} (shape {:?}); expected a 1-D dataset",
                ds.ndim(),
                ds.shape()
            ),
        ));
    }
    let mut ch = Channel::new(name.clone(), Vec::new());
    let mut scale = None;
    let mut offset = None;
    for an in attr_names(path, &obj, &ds)? {
        let attr = ds
            .attr(&an)
            .map_err(|e| h5err(path, format!("{obj} attribute {an:?}"), e))?;
        let v = read_attr(path, &obj, &attr)?;
        match an.as_str() {
            "scale" => scale = v.as_f64(),
            "offset" => offset = v.as_f64(),
            _ => ch.set_attr(&an, v, path, &format!("HDF5 {obj} attribute {an:?}"))?,
        }
    }
    let td = ds
        .dtype()
        .and_then(|d| d.to_descriptor())
        .map_err(|e| h5err(path, &obj, e))?;
    // a damaged dataspace can claim more samples than the file could hold even
    // compressed (1024:1 is more than deflate reaches): refused before allocating them
    let claimed = ds.size() as u128 * 8;
    if claimed > file_len as u128 * 1024 + (64u128 << 20) {
        return Err(h5err(
            path,
            &obj,
            format!(
                "the dataset claims {} samples, more than a file of {file_len} bytes can hold (a damaged file?)",
                ds.size()
            ),
        ));
    }
    ch.samples = match td {
        TypeDescriptor::Float(_) => match fast_f32_contiguous(path, &ds)? {
            Some(v) => v,
            None => match fast_f32_chunks(path, &ds)? {
                Some(v) => v,
                None => ds.read_raw::<f32>().map_err(|e| h5err(path, &obj, e))?,
            },
        },
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => {
            let counts = ds.read_raw::<f64>().map_err(|e| h5err(path, &obj, e))?;
            let (s, o) = (scale.unwrap_or(1.0), offset.unwrap_or(0.0));
            counts.iter().map(|&c| (o + s * c) as f32).collect()
        }
        other => {
            return Err(h5err(
                path,
                &obj,
                format!("dataset type {other} is not supported; expected f32, f64, i16 or i32"),
            ))
        }
    };
    Ok(ch)
}

/// Elements per block of the contiguous fast path (1 MiB of f32).
const BLOCK: usize = 1 << 18;

/// Where a contiguous little-endian f32 dataset without filters keeps its samples: (byte
/// offset, samples), when all of them are allocated there.
fn contiguous_plan(ds: &hdf5::Dataset) -> Option<(u64, usize)> {
    let le_f32 = ds
        .dtype()
        .is_ok_and(|d| d.is::<f32>() && d.byte_order() == hdf5::datatype::ByteOrder::LittleEndian);
    if !le_f32 || ds.layout() != hdf5::dataset::Layout::Contiguous || !ds.filters().is_empty() {
        return None;
    }
    let n = ds.size();
    let offset = ds.offset()?; // None: not allocated (fill values)
    (ds.storage_size() == 4 * n as u64).then_some((offset, n))
}

/// The fast path for contiguous datasets (h5py's and most writers' default): little-endian
/// f32, no filter, its bytes all allocated at one offset in the file. They are read straight
/// from there in blocks, in parallel, each block converted into the channel as it arrives;
/// libhdf5 would copy them through its own buffers on one core. Returns `None` for anything
/// else (compact, external, virtual, partly allocated, another type), which then goes
/// through libhdf5's own read; the two paths are compared bit for bit in the tests.
fn fast_f32_contiguous(path: &Path, ds: &hdf5::Dataset) -> Result<Option<Vec<f32>>> {
    use rayon::prelude::*;
    let Some((offset, n)) = contiguous_plan(ds) else {
        return Ok(None);
    };
    let obj = ds.name();
    let file = std::fs::File::open(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let file_len = file.metadata().map(|m| m.len()).unwrap_or(0);
    if offset
        .checked_add(4 * n as u64)
        .is_none_or(|end| end > file_len)
    {
        return Err(h5err(
            path,
            &obj,
            format!(
                "the dataset's {n} samples at byte {offset} run past the end of the file ({file_len} bytes): a truncated file?"
            ),
        ));
    }
    // read into the channel's uninitialised memory (zeroing 4n bytes first would touch them
    // twice), each block by pread at its own place, on every core
    use std::os::fd::AsRawFd;
    let fd = file.as_raw_fd();
    let mut out: Vec<f32> = Vec::with_capacity(n);
    let base = out.as_mut_ptr() as usize;
    (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .try_for_each(|k| -> Result<()> {
            let first = k * BLOCK;
            let bytes = 4 * BLOCK.min(n - first);
            let mut done = 0usize;
            while done < bytes {
                let at = offset + (4 * first + done) as u64;
                // SAFETY: the destination lies inside the vector's allocation (capacity n
                // f32, block k covers elements first..first + bytes/4 < n, and no two blocks
                // overlap); pread writes at most the bytes asked there, through a raw
                // pointer, so no reference to uninitialised memory is made
                let r = unsafe {
                    libc::pread(
                        fd,
                        (base + 4 * first + done) as *mut libc::c_void,
                        bytes - done,
                        at as libc::off_t,
                    )
                };
                if r < 0 {
                    let e = std::io::Error::last_os_error();
                    if e.kind() == std::io::ErrorKind::Interrupted {
                        continue;
                    }
                    return Err(h5err(path, &obj, format!("cannot read its samples: {e}")));
                }
                if r == 0 {
                    return Err(h5err(
                        path,
                        &obj,
                        "the file ends inside the dataset's samples: a truncated file?",
                    ));
                }
                done += r as usize;
            }
            Ok(())
        })?;
    // SAFETY: every block above was read in full (an error returned before this point), so
    // all n elements are initialised; any byte pattern is a valid f32
    unsafe { out.set_len(n) };
    // the file's order is little-endian; on a big-endian host, swap in place
    if cfg!(target_endian = "big") {
        for d in out.iter_mut() {
            *d = f32::from_bits(u32::from_le(d.to_bits()));
        }
    }
    Ok(Some(out))
}

/// A chunked f32 dataset the parallel inflate path can read: its chunk length, whether the
/// chunks are shuffled, and every chunk (filters all applied, in order, none missing).
struct ChunkPlan {
    chunk_len: usize,
    shuffled: bool,
    infos: Vec<hdf5::dataset::ChunkInfo>,
}

fn chunk_plan(ds: &hdf5::Dataset) -> Option<ChunkPlan> {
    use hdf5::filters::Filter;
    if !ds.dtype().is_ok_and(|d| d.is::<f32>()) || !ds.is_chunked() {
        return None;
    }
    let shuffled = match ds.filters().as_slice() {
        [Filter::Shuffle, Filter::Deflate(_)] => true,
        [Filter::Deflate(_)] => false,
        _ => return None,
    };
    let [chunk_len] = ds
        .chunk()
        .as_deref()
        .and_then(|c| <[usize; 1]>::try_from(c).ok())?;
    let n = ds.size();
    let n_chunks = ds.num_chunks().unwrap_or(0);
    if chunk_len == 0 || n_chunks != n.div_ceil(chunk_len) {
        return None; // unallocated chunks (fill values): let libhdf5 handle them
    }
    let mut infos = Vec::with_capacity(n_chunks);
    for i in 0..n_chunks {
        let info = ds.chunk_info(i)?;
        if info.filter_mask != 0 {
            return None;
        }
        infos.push(info);
    }
    infos.sort_by_key(|c| c.offset[0]);
    let in_order = infos
        .iter()
        .enumerate()
        .all(|(k, c)| c.offset[0] as usize == k * chunk_len);
    in_order.then_some(ChunkPlan {
        chunk_len,
        shuffled,
        infos,
    })
}

/// The fast path for datasets as blastlab writes them (native f32, chunked, shuffle then
/// deflate) and as h5py writes them with `compression="gzip"` (deflate alone), no chunk
/// skipping a filter. The compressed chunks are read straight
/// from the file and inflated and unshuffled in parallel (libhdf5 does it on one core,
/// which makes inflate the bottleneck). Returns `None` for any other dataset, which then
/// goes through libhdf5's own read; the two paths are compared in the tests.
fn fast_f32_chunks(path: &Path, ds: &hdf5::Dataset) -> Result<Option<Vec<f32>>> {
    use rayon::prelude::*;
    let obj = ds.name();
    let Some(ChunkPlan {
        chunk_len,
        shuffled,
        infos,
    }) = chunk_plan(ds)
    else {
        return Ok(None);
    };
    let n = ds.size();
    let file = std::fs::File::open(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut out = vec![0f32; n];
    out.par_chunks_mut(chunk_len)
        .zip(infos.par_iter())
        .try_for_each_init(
            || (Vec::new(), vec![0u8; chunk_len * 4]),
            |(raw, plain), (dst, info)| -> Result<()> {
                use std::os::unix::fs::FileExt;
                let place = || format!("{obj}, chunk at element {}", info.offset[0]);
                raw.resize(info.size as usize, 0);
                file.read_exact_at(raw, info.addr)
                    .map_err(|e| h5err(path, place(), format!("truncated file: {e}")))?;
                let mut z = flate2::Decompress::new(true);
                let status = z
                    .decompress(raw, plain, flate2::FlushDecompress::Finish)
                    .map_err(|e| h5err(path, place(), format!("corrupt compressed chunk: {e}")))?;
                if status != flate2::Status::StreamEnd || z.total_out() as usize != plain.len() {
                    return Err(h5err(
                        path,
                        place(),
                        "compressed chunk does not inflate to its size",
                    ));
                }
                if shuffled {
                    // unshuffle: byte k of element i is at plain[k * chunk_len + i]
                    let (b0, rest) = plain.split_at(chunk_len);
                    let (b1, rest) = rest.split_at(chunk_len);
                    let (b2, b3) = rest.split_at(chunk_len);
                    for (i, d) in dst.iter_mut().enumerate() {
                        *d = f32::from_le_bytes([b0[i], b1[i], b2[i], b3[i]]);
                    }
                } else {
                    for (d, b) in dst.iter_mut().zip(plain.chunks_exact(4)) {
                        *d = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                    }
                }
                Ok(())
            },
        )?;
    Ok(Some(out))
}

/// Which fast path reads channel `name` ("contiguous", "chunked"), or None when libhdf5's
/// own read does (for tests and benchmarks).
pub fn fast_path_of(path: &Path, name: &str) -> Result<Option<&'static str>> {
    let obj = format!("/channels/{name}");
    let file = hdf5::File::open(path).map_err(|e| h5err(path, "file", e))?;
    let ds = file.dataset(&obj).map_err(|e| h5err(path, &obj, e))?;
    Ok(if contiguous_plan(&ds).is_some() {
        Some("contiguous")
    } else if chunk_plan(&ds).is_some() {
        Some("chunked")
    } else {
        None
    })
}

/// The filtered bytes of one chunk as HDF5's shuffle then deflate filters make them: the
/// chunk's elements (the edge chunk padded with zeros to the full chunk, as HDF5 stores it)
/// split into byte planes, then zlib-deflated.
fn shuffle_deflate(samples: &[f32], chunk: usize, level: u32) -> std::io::Result<Vec<u8>> {
    use std::io::Write;
    let mut planes = vec![0u8; 4 * chunk];
    for (i, v) in samples.iter().enumerate() {
        let b = v.to_le_bytes();
        for (k, byte) in b.into_iter().enumerate() {
            planes[k * chunk + i] = byte;
        }
    }
    let mut z = flate2::write::ZlibEncoder::new(
        Vec::with_capacity(2 * chunk),
        flate2::Compression::new(level),
    );
    z.write_all(&planes)?;
    z.finish()
}

/// Write `samples` into the chunked shuffle+deflate dataset `ds`: every chunk compressed in
/// parallel (libhdf5 would run its filters on one core), then handed to libhdf5 as it is
/// (`H5Dwrite_chunk`, filter mask 0: every filter applied). The result is the file libhdf5
/// itself writes, which any HDF5 reader decompresses (tested against h5py and libhdf5).
fn write_compressed_chunks(
    path: &Path,
    ds: &hdf5::Dataset,
    samples: &[f32],
    chunk: usize,
) -> Result<()> {
    use rayon::prelude::*;
    let werr = |problem: String| RecordError::Write {
        path: path.to_path_buf(),
        source: problem.into(),
    };
    let compressed: Vec<Vec<u8>> = samples
        .par_chunks(chunk)
        .map(|c| shuffle_deflate(c, chunk, u32::from(DEFLATE_LEVEL)))
        .collect::<std::io::Result<_>>()
        .map_err(|e| werr(format!("{}: compressing a chunk: {e}", ds.name())))?;
    hdf5::sync::sync(|| {
        for (k, bytes) in compressed.iter().enumerate() {
            let offset: [hdf5_sys::h5::hsize_t; 1] = [(k * chunk) as u64];
            // SAFETY: the dataset id is open (ds is alive); offset holds one coordinate for
            // the 1-D dataset, on a chunk boundary; bytes is a live buffer of the length
            // passed; the global HDF5 lock is held (hdf5::sync)
            let status = unsafe {
                hdf5_sys::h5d::H5Dwrite_chunk(
                    ds.id(),
                    hdf5_sys::h5p::H5P_DEFAULT,
                    0,
                    offset.as_ptr(),
                    bytes.len(),
                    bytes.as_ptr().cast(),
                )
            };
            if status < 0 {
                return Err(werr(format!(
                    "{}: libhdf5 refused the chunk at element {}",
                    ds.name(),
                    k * chunk
                )));
            }
        }
        Ok(())
    })
}

/// The samples through libhdf5's own read, bypassing the fast path (for tests).
pub fn read_channel_plain(path: &Path, name: &str) -> Result<Vec<f32>> {
    let obj = format!("/channels/{name}");
    let file = hdf5::File::open(path).map_err(|e| h5err(path, "file", e))?;
    let ds = file.dataset(&obj).map_err(|e| h5err(path, &obj, e))?;
    ds.read_raw::<f32>().map_err(|e| h5err(path, &obj, e))
}

fn write_attr(path: &Path, loc: &hdf5::Location, name: &str, value: &MetaValue) -> Result<()> {
    let err = |e: hdf5::Error| RecordError::Write {
        path: path.to_path_buf(),
        source: format!("attribute {name:?}: {e}").into(),
    };
    match value {
        MetaValue::Text(t) => {
            let v: VarLenUnicode = t.parse().map_err(|e| RecordError::Write {
                path: path.to_path_buf(),
                source: format!("attribute {name:?}: {e}").into(),
            })?;
            loc.new_attr::<VarLenUnicode>()
                .create(name)
                .map_err(err)?
                .write_scalar(&v)
                .map_err(err)?;
        }
        MetaValue::Int(i) => {
            loc.new_attr::<i64>()
                .create(name)
                .map_err(err)?
                .write_scalar(i)
                .map_err(err)?;
        }
        MetaValue::Float(f) => {
            loc.new_attr::<f64>()
                .create(name)
                .map_err(err)?
                .write_scalar(f)
                .map_err(err)?;
        }
    }
    Ok(())
}

/// Write `record` as HDF5 at `path` (created or truncated). Callers wanting atomicity write
/// to a temporary path and rename (see `record::write_record`).
pub fn write(record: &Record, path: &Path, packing: super::Packing) -> Result<()> {
    let werr = |e: hdf5::Error| RecordError::Write {
        path: path.to_path_buf(),
        source: e.into(),
    };
    // No file locking: blastlab writes to a private temporary file renamed into place once
    // complete, so nobody else opens it meanwhile; and a lock would outlive the write in
    // any child process that inherited libhdf5's descriptor (it is not close-on-exec),
    // locking readers out of the finished file.
    let file = hdf5::File::with_options()
        .with_fcpl(|p| p.obj_track_times(false))
        .with_fapl(|p| p.file_locking(false))
        .create(path)
        .map_err(werr)?;
    for (k, v) in record.meta.iter() {
        if LAYOUT_ATTRS.contains(&k) {
            return Err(RecordError::Request {
                path: path.to_path_buf(),
                problem: format!("metadata key {k:?} is reserved by the HDF5 layout"),
            });
        }
        write_attr(path, &file, k, v)?;
    }
    let keys: Vec<&str> = record.meta.iter().map(|(k, _)| k).collect();
    write_attr(path, &file, "meta_order", &MetaValue::Text(keys.join(",")))?;
    let names: Vec<&str> = record.channels.iter().map(|c| c.name.as_str()).collect();
    write_attr(
        path,
        &file,
        "channel_order",
        &MetaValue::Text(names.join(",")),
    )?;
    let group = file
        .create_group_builder()
        .obj_track_times(false)
        .create("channels")
        .map_err(werr)?;
    let compress = hdf5::filters::deflate_available() && packing == super::Packing::Archive;
    for c in &record.channels {
        let n = c.samples.len();
        let chunk = CHUNK.min(n.max(1));
        let ds = if compress && n > 0 {
            // the chunks shuffled and deflated on every core, written as they are
            let ds = group
                .new_dataset::<f32>()
                .obj_track_times(false)
                .chunk(chunk)
                .shuffle()
                .deflate(DEFLATE_LEVEL)
                .shape(n)
                .create(c.name.as_str())
                .map_err(werr)?;
            write_compressed_chunks(path, &ds, &c.samples, chunk)?;
            ds
        } else {
            // contiguous, as h5py writes by default (and read back by one copy)
            group
                .new_dataset_builder()
                .obj_track_times(false)
                .with_data(&c.samples[..])
                .create(c.name.as_str())
                .map_err(werr)?
        };
        for (a, v) in c.attrs() {
            write_attr(path, &ds, &a, &v)?;
        }
    }
    file.close().map_err(werr)?;
    Ok(())
}

/// What the binary needs to turn a crash or a hang inside libhdf5 into a clear refusal.
///
/// libhdf5 (C) is not hardened against damaged files: the fuzzer found structurally
/// corrupted files on which Debian's libhdf5 segfaults or loops forever inside `H5Fopen` or
/// an attribute read, before blastlab sees any data. blastlab cannot fix the library, so
/// while [`read`] is inside it, the file's name and a prepared message sit here: the
/// binary's SIGSEGV/SIGBUS handler prints the message and exits 2 (bad input), and its
/// watchdog does the same when the read outlives [`guard::limit_s`]. Outside a read the state is
/// empty and a crash is a crash. Library callers keep libhdf5's own behaviour.
pub mod guard {
    use std::sync::atomic::{AtomicU64, AtomicU8, AtomicUsize, Ordering};

    const CAP: usize = 2048;
    static MSG: [AtomicU8; CAP] = [const { AtomicU8::new(0) }; CAP];
    static LEN: AtomicUsize = AtomicUsize::new(0);
    /// Microseconds since the Unix epoch when the read began (0: no read) and its limit.
    static SINCE_US: AtomicU64 = AtomicU64::new(0);
    static LIMIT_US: AtomicU64 = AtomicU64::new(0);

    fn now_us() -> u64 {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as u64)
    }

    /// How long a read of a file of `len` bytes may take inside libhdf5: 5 s and 50 ms per
    /// MB (blastlab reads its 30 MB records in under 0.1 s).
    pub fn limit_s(len: u64) -> f64 {
        5.0 + 0.05 * len as f64 / 1e6
    }

    /// Inside libhdf5 reading `path` (of `len` bytes) until the value is dropped.
    pub struct Reading(());

    impl Reading {
        pub fn begin(path: &std::path::Path, len: u64) -> Reading {
            let msg = format!(
                "error: {}: the HDF5 library crashed reading this file: it is damaged (or not an HDF5 file the library can read); nothing was written\n",
                path.display()
            );
            let b = msg.as_bytes();
            let n = b.len().min(CAP);
            for (slot, byte) in MSG.iter().zip(&b[..n]) {
                slot.store(*byte, Ordering::Relaxed);
            }
            LIMIT_US.store((limit_s(len) * 1e6) as u64, Ordering::Relaxed);
            SINCE_US.store(now_us(), Ordering::Relaxed);
            LEN.store(n, Ordering::Release);
            Reading(())
        }
    }

    impl Drop for Reading {
        fn drop(&mut self) {
            LEN.store(0, Ordering::Release);
            SINCE_US.store(0, Ordering::Relaxed);
        }
    }

    /// The prepared message when a read is in progress (for the signal handler: no
    /// allocation, no locks), copied into `buf`; its length.
    pub fn message_into(buf: &mut [u8; CAP]) -> usize {
        let n = LEN.load(Ordering::Acquire);
        for (b, slot) in buf.iter_mut().zip(MSG.iter()).take(n) {
            *b = slot.load(Ordering::Relaxed);
        }
        n
    }

    /// The buffer size [`message_into`] needs.
    pub const MESSAGE_CAP: usize = CAP;

    /// Seconds the current read has run past its limit (None: no read, or within it).
    pub fn overdue_s() -> Option<f64> {
        let since = SINCE_US.load(Ordering::Relaxed);
        if since == 0 || LEN.load(Ordering::Acquire) == 0 {
            return None;
        }
        let ran = now_us().saturating_sub(since);
        let limit = LIMIT_US.load(Ordering::Relaxed);
        (ran > limit).then(|| (ran - limit) as f64 / 1e6)
    }
}
