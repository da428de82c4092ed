//! Writing the MCAP layout of `RECORDS.md` (the module [`super::mcap`] documents the layout
//! and reads it). blastlab writes the file itself rather than through the `mcap` crate's
//! writer so that every zstd chunk carries zstd's own content checksum (the frame's XXH64
//! check): a flipped byte inside a chunk is caught by any zstd decoder, even by readers that
//! skip MCAP's CRCs. The file also carries MCAP's CRCs (each chunk's uncompressed records,
//! the data section, the summary), message indexes, chunk indexes, a metadata index,
//! statistics and summary offsets, as the MCAP specification lays them out.
//!
//! Chunks hold about [`CHUNK_BYTES`] of records each, messages of all channels interleaved in
//! time; they are compressed in parallel (rayon), in order, so the bytes are deterministic.

use super::error::{RecordError, Result};
use super::mcap::{
    MAGIC, MSG_HEADER, ORDER_RECORD, SAMPLES_PER_MESSAGE, SCHEMA_NAME, SCHEMA_TEXT, TOPIC_PREFIX,
};
use super::model::Record;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Uncompressed bytes of records per chunk: 1 MiB.
pub const CHUNK_BYTES: usize = 1 << 20;
/// The zstd level: 3 (zstd's default; level 1 saves ~10% of the time for ~5% more bytes on
/// these records).
const ZSTD_LEVEL: i32 = 3;

const OP_HEADER: u8 = 0x01;
const OP_FOOTER: u8 = 0x02;
const OP_SCHEMA: u8 = 0x03;
const OP_CHANNEL: u8 = 0x04;
const OP_MESSAGE: u8 = 0x05;
const OP_CHUNK: u8 = 0x06;
const OP_MESSAGE_INDEX: u8 = 0x07;
const OP_CHUNK_INDEX: u8 = 0x08;
const OP_STATISTICS: u8 = 0x0B;
const OP_METADATA: u8 = 0x0C;
const OP_METADATA_INDEX: u8 = 0x0D;
const OP_SUMMARY_OFFSET: u8 = 0x0E;
const OP_DATA_END: u8 = 0x0F;

/// Little-endian record building.
#[derive(Default)]
struct Buf(Vec<u8>);

impl Buf {
    fn u8(&mut self, v: u8) -> &mut Self {
        self.0.push(v);
        self
    }
    fn u16(&mut self, v: u16) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u32(&mut self, v: u32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u64(&mut self, v: u64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn str(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
        self
    }
    fn bytes32(&mut self, b: &[u8]) -> &mut Self {
        self.u32(b.len() as u32);
        self.0.extend_from_slice(b);
        self
    }
    fn map(&mut self, m: &BTreeMap<String, String>) -> &mut Self {
        let mut inner = Buf::default();
        for (k, v) in m {
            inner.str(k).str(v);
        }
        self.bytes32(&inner.0)
    }
}

/// One record: opcode, u64 length, content.
fn rec(op: u8, content: &[u8]) -> Vec<u8> {
    let mut v = Vec::with_capacity(9 + content.len());
    v.push(op);
    v.extend_from_slice(&(content.len() as u64).to_le_bytes());
    v.extend_from_slice(content);
    v
}

fn schema_record() -> Vec<u8> {
    let mut b = Buf::default();
    b.u16(1)
        .str(SCHEMA_NAME)
        .str("ros1msg")
        .bytes32(SCHEMA_TEXT.as_bytes());
    rec(OP_SCHEMA, &b.0)
}

fn channel_record(id: u16, topic: &str, md: &BTreeMap<String, String>) -> Vec<u8> {
    let mut b = Buf::default();
    b.u16(id).u16(1).str(topic).str("ros1").map(md);
    rec(OP_CHANNEL, &b.0)
}

fn metadata_record(name: &str, md: &BTreeMap<String, String>) -> Vec<u8> {
    let mut b = Buf::default();
    b.str(name).map(md);
    rec(OP_METADATA, &b.0)
}

/// A chunk's messages before compression, with what its indexes need.
struct PlainChunk {
    records: Vec<u8>,
    start_ns: u64,
    end_ns: u64,
    /// Per channel: (log_time, offset of the message inside `records`).
    index: BTreeMap<u16, Vec<(u64, u64)>>,
    messages: u64,
}

/// The output with the running offset and CRC of everything written (the data section's).
struct Out<W: Write> {
    w: W,
    pos: u64,
    crc: crc32fast::Hasher,
}

impl<W: Write> Out<W> {
    fn put(&mut self, b: &[u8]) -> std::io::Result<()> {
        self.w.write_all(b)?;
        self.crc.update(b);
        self.pos += b.len() as u64;
        Ok(())
    }
}

/// The messages of sample blocks `blocks` (block k: samples k * SAMPLES_PER_MESSAGE..) as one
/// chunk's records, all channels interleaved in time.
fn plain_chunk(record: &Record, blocks: std::ops::Range<usize>) -> PlainChunk {
    let fs = record.sample_rate_hz();
    let dt = 1.0 / fs;
    let trig = record.trigger_sample() as f64;
    let n = record.n_samples();
    let mut c = PlainChunk {
        records: Vec::with_capacity(CHUNK_BYTES + 64 * 1024),
        start_ns: u64::MAX,
        end_ns: 0,
        index: BTreeMap::new(),
        messages: 0,
    };
    for block in blocks {
        let start = block * SAMPLES_PER_MESSAGE;
        let end = (start + SAMPLES_PER_MESSAGE).min(n);
        let t0 = (start as f64 - trig) / fs;
        let log_time = (start as f64 * 1e9 / fs).round() as u64;
        for (k, ch) in record.channels.iter().enumerate() {
            let id = k as u16 + 1;
            let offset = c.records.len() as u64;
            let len = 2 + 4 + 8 + 8 + MSG_HEADER + 4 * (end - start);
            let mut b = Buf(std::mem::take(&mut c.records));
            b.u8(OP_MESSAGE)
                .u64(len as u64)
                .u16(id)
                .u32(block as u32)
                .u64(log_time)
                .u64(log_time);
            b.0.extend_from_slice(&t0.to_le_bytes());
            b.0.extend_from_slice(&dt.to_le_bytes());
            b.0.extend_from_slice(&((end - start) as u32).to_le_bytes());
            for s in &ch.samples[start..end] {
                b.0.extend_from_slice(&s.to_le_bytes());
            }
            c.records = b.0;
            c.index.entry(id).or_default().push((log_time, offset));
            c.start_ns = c.start_ns.min(log_time);
            c.end_ns = c.end_ns.max(log_time);
            c.messages += 1;
        }
    }
    c
}

/// Write `record` as MCAP (module doc). Chunks are made and compressed a few at a time (as
/// many as there are threads, twice), so memory stays near the record's own.
pub fn write<W: Write>(
    record: &Record,
    out: W,
    path: &Path,
    packing: super::Packing,
) -> Result<()> {
    let level = match packing {
        super::Packing::Archive => ZSTD_LEVEL,
        super::Packing::Derived => 1,
    };
    write_sections(record, out, level).map_err(|e| RecordError::Write {
        path: path.to_path_buf(),
        source: e.into(),
    })
}

/// The file's three parts in order: the head (magic, header, schema, channels, metadata),
/// the data (the chunks, each with its message indexes; the data-end record), the summary
/// with the footer.
fn write_sections<W: Write>(record: &Record, out: W, level: i32) -> std::io::Result<()> {
    let mut out = Out {
        w: std::io::BufWriter::with_capacity(1 << 20, out),
        pos: 0,
        crc: crc32fast::Hasher::new(),
    };
    let head = write_head(&mut out, record)?;
    let data = write_chunks(&mut out, record, level)?;
    write_summary(&mut out, record.channels.len(), &head, &data)?;
    out.w.flush()
}

/// What the summary repeats of the head: the schema and channel records, the metadata
/// indexes.
struct Head {
    schema: Vec<u8>,
    channels: Vec<Vec<u8>>,
    metadata_index: Vec<Vec<u8>>,
}

/// The magic, the header, the schema, one channel a record's channel (its attributes as
/// metadata), the shot's metadata and its key order.
fn write_head<W: Write>(out: &mut Out<W>, record: &Record) -> std::io::Result<Head> {
    out.put(MAGIC)?;
    let mut h = Buf::default();
    h.str("")
        .str(&format!("blastlab {}", env!("CARGO_PKG_VERSION")));
    out.put(&rec(OP_HEADER, &h.0))?;
    let schema = schema_record();
    let channels: Vec<Vec<u8>> = record
        .channels
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let md: BTreeMap<String, String> = c
                .attrs()
                .into_iter()
                .map(|(k, v)| (k, v.to_string()))
                .collect();
            channel_record(k as u16 + 1, &format!("{TOPIC_PREFIX}{}", c.name), &md)
        })
        .collect();
    out.put(&schema)?;
    for c in &channels {
        out.put(c)?;
    }
    let shot: BTreeMap<String, String> = record
        .meta
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let keys: Vec<&str> = record.meta.iter().map(|(k, _)| k).collect();
    let order = BTreeMap::from([("keys".to_string(), keys.join(","))]);
    let mut metadata_index = Vec::new();
    for (name, md) in [("shot", &shot), (ORDER_RECORD, &order)] {
        let r = metadata_record(name, md);
        let mut b = Buf::default();
        b.u64(out.pos).u64(r.len() as u64).str(name);
        metadata_index.push(rec(OP_METADATA_INDEX, &b.0));
        out.put(&r)?;
    }
    Ok(Head {
        schema,
        channels,
        metadata_index,
    })
}

/// What the summary says of the data: the chunk indexes, the messages per channel, the
/// time span and the number of chunks.
struct Data {
    chunk_indexes: Vec<Vec<u8>>,
    counts: BTreeMap<u16, u64>,
    t_lo: u64,
    t_hi: u64,
    chunks: usize,
}

/// The samples as chunks of about CHUNK_BYTES of messages, made and compressed in parallel
/// batches, each followed by its message indexes; then the data-end record with the data
/// section's CRC.
fn write_chunks<W: Write>(out: &mut Out<W>, record: &Record, level: i32) -> std::io::Result<Data> {
    let n = record.n_samples();
    let nch = record.channels.len();
    // sample blocks per chunk: about CHUNK_BYTES of messages
    let block_bytes = nch.max(1) * (9 + 22 + MSG_HEADER + 4 * SAMPLES_PER_MESSAGE);
    let per_chunk = (CHUNK_BYTES / block_bytes).max(1);
    let blocks = n.div_ceil(SAMPLES_PER_MESSAGE);
    let chunks: Vec<std::ops::Range<usize>> = (0..blocks)
        .step_by(per_chunk)
        .map(|b| b..(b + per_chunk).min(blocks))
        .collect();
    let batch = 2 * rayon::current_num_threads().max(1);
    let mut chunk_indexes = Vec::new();
    let mut counts: BTreeMap<u16, u64> = BTreeMap::new();
    let (mut t_lo, mut t_hi) = (u64::MAX, 0u64);
    for group in chunks.chunks(batch) {
        // made and compressed in parallel, each a zstd frame with its content checksum
        let made: Vec<std::io::Result<(PlainChunk, Vec<u8>, u32)>> = group
            .par_iter()
            .map(|r| {
                let c = plain_chunk(record, r.clone());
                let mut enc = zstd::bulk::Compressor::new(level)?;
                enc.include_checksum(true)?;
                enc.include_contentsize(true)?;
                let z = enc.compress(&c.records)?;
                let crc = crc32fast::hash(&c.records);
                Ok((c, z, crc))
            })
            .collect();
        for m in made {
            let (c, z, crc) = m?;
            t_lo = t_lo.min(c.start_ns);
            t_hi = t_hi.max(c.end_ns);
            for (id, e) in &c.index {
                *counts.entry(*id).or_default() += e.len() as u64;
            }
            let chunk_start = out.pos;
            let mut b = Buf::default();
            b.u64(c.start_ns)
                .u64(c.end_ns)
                .u64(c.records.len() as u64)
                .u32(crc)
                .str("zstd")
                .u64(z.len() as u64);
            out.put(&[OP_CHUNK])?;
            out.put(&((b.0.len() + z.len()) as u64).to_le_bytes())?;
            out.put(&b.0)?;
            out.put(&z)?;
            let chunk_length = out.pos - chunk_start;
            // message indexes right after their chunk
            let index_start = out.pos;
            let mut offsets = Buf::default();
            for (&id, entries) in &c.index {
                offsets.u16(id).u64(out.pos);
                let mut e = Buf::default();
                for (t, off) in entries {
                    e.u64(*t).u64(*off);
                }
                let mut mi = Buf::default();
                mi.u16(id).bytes32(&e.0);
                out.put(&rec(OP_MESSAGE_INDEX, &mi.0))?;
            }
            let index_length = out.pos - index_start;
            let mut ci = Buf::default();
            ci.u64(c.start_ns)
                .u64(c.end_ns)
                .u64(chunk_start)
                .u64(chunk_length)
                .bytes32(&offsets.0)
                .u64(index_length)
                .str("zstd")
                .u64(z.len() as u64)
                .u64(c.records.len() as u64);
            chunk_indexes.push(rec(OP_CHUNK_INDEX, &ci.0));
        }
    }
    let data_crc = out.crc.clone().finalize();
    let mut de = Buf::default();
    de.u32(data_crc);
    out.put(&rec(OP_DATA_END, &de.0))?;

    Ok(Data {
        chunk_indexes,
        counts,
        t_lo,
        t_hi,
        chunks: chunks.len(),
    })
}

/// The summary section (schema, channels, statistics, chunk indexes, metadata indexes, then
/// the offsets of each group), the footer and the closing magic.
fn write_summary<W: Write>(
    out: &mut Out<W>,
    nch: usize,
    head: &Head,
    data: &Data,
) -> std::io::Result<()> {
    let Head {
        schema,
        channels,
        metadata_index,
    } = head;
    let Data {
        ref chunk_indexes,
        ref counts,
        t_lo,
        t_hi,
        chunks,
    } = *data;
    // the summary section: groups of schema, channels, statistics, chunk indexes, metadata
    // indexes, then the offsets of each group
    let summary_start = out.pos;
    let mut summary: Vec<u8> = Vec::new();
    let mut groups: Vec<(u8, u64, u64)> = Vec::new();
    let mut group = |op: u8, recs: &[Vec<u8>], summary: &mut Vec<u8>| {
        if recs.is_empty() {
            return;
        }
        let start = summary_start + summary.len() as u64;
        for r in recs {
            summary.extend_from_slice(r);
        }
        groups.push((op, start, summary_start + summary.len() as u64 - start));
    };
    group(OP_SCHEMA, std::slice::from_ref(schema), &mut summary);
    group(OP_CHANNEL, channels, &mut summary);
    let mut st = Buf::default();
    let mut per_channel = Buf::default();
    for (&id, &k) in counts {
        per_channel.u16(id).u64(k);
    }
    st.u64(counts.values().sum())
        .u16(1)
        .u32(nch as u32)
        .u32(0)
        .u32(2)
        .u32(chunks as u32)
        .u64(if chunks == 0 { 0 } else { t_lo })
        .u64(t_hi)
        .bytes32(&per_channel.0);
    group(OP_STATISTICS, &[rec(OP_STATISTICS, &st.0)], &mut summary);
    group(OP_CHUNK_INDEX, chunk_indexes, &mut summary);
    group(OP_METADATA_INDEX, metadata_index, &mut summary);
    let summary_offset_start = summary_start + summary.len() as u64;
    for (op, start, len) in &groups {
        let mut b = Buf::default();
        b.u8(*op).u64(*start).u64(*len);
        summary.extend_from_slice(&rec(OP_SUMMARY_OFFSET, &b.0));
    }
    // the footer; its CRC covers the summary and the footer up to the CRC itself
    let mut footer = Vec::new();
    footer.push(OP_FOOTER);
    footer.extend_from_slice(&(8u64 + 8 + 4).to_le_bytes());
    footer.extend_from_slice(&summary_start.to_le_bytes());
    footer.extend_from_slice(&summary_offset_start.to_le_bytes());
    let mut hasher = crc32fast::Hasher::new();
    hasher.update(&summary);
    hasher.update(&footer);
    footer.extend_from_slice(&hasher.finalize().to_le_bytes());
    out.put(&summary)?;
    out.put(&footer)?;
    out.put(MAGIC)?;
    Ok(())
}
