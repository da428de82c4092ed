//! The MCAP layout of `RECORDS.md`.
//!
//! - a metadata record named `shot` with every metadata key, values as strings;
//! - one schema `blastlab/SampleChunk` (encoding `ros1msg`, text [`SCHEMA_TEXT`]);
//! - one channel per sensor, topic `/daq/NAME`, message encoding `ros1`, channel metadata
//!   `kind`, `unit`, `sensitivity_pa_per_v` (strings);
//! - messages: consecutive chunks of samples, ros1-serialised as f64 LE `t0_s` (time of the
//!   chunk's first sample from the trigger), f64 LE `dt_s`, u32 LE count, count x f32 LE;
//!   `log_time` = `publish_time` = nanoseconds from the record's first sample.
//!
//! blastlab writes zstd chunks (with zstd's content checksum, [`super::mcap_write`]) and one
//! more metadata record, `blastlab/meta_order`, whose key
//! `keys` lists the metadata keys in order (MCAP maps are sorted). Topics outside `/daq/` are
//! ignored when reading. The reader streams the file through mcap's sans-io reader and decodes
//! chunks in parallel batches, so a large record is never held twice.

pub use super::error::ChunkError;
use super::error::{RecordError, Result};
use super::model::{Channel, Meta, MetaValue, Record};
use super::text::Shortest;
use super::timebase::{rate_value, trigger_from_first_time};
use mcap::records::{Metadata, Record as McapRecord};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::{BTreeMap, HashMap};
use std::io::{Read, Seek};
use std::path::Path;

pub const SCHEMA_NAME: &str = "blastlab/SampleChunk";
pub const SCHEMA_TEXT: &str = "float64 t0_s\nfloat64 dt_s\nfloat32[] samples\n";
pub const MAGIC: &[u8] = b"\x89MCAP0\r\n";
pub(super) const ORDER_RECORD: &str = "blastlab/meta_order";
pub(super) const TOPIC_PREFIX: &str = "/daq/";
/// Samples per message when writing: 4096 (16 KiB, 6.6 ms at 625 kHz).
pub(super) const SAMPLES_PER_MESSAGE: usize = 4096;
/// Header of a SampleChunk message: t0_s, dt_s, count.
pub(super) const MSG_HEADER: usize = 8 + 8 + 4;
/// Largest record (outside chunks) the reader accepts: 256 MiB.
const RECORD_LENGTH_LIMIT: usize = 256 << 20;

fn merr(path: &Path, place: impl Into<String>, problem: impl Into<String>) -> RecordError {
    RecordError::Mcap {
        path: path.to_path_buf(),
        place: place.into(),
        problem: problem.into(),
    }
}

struct ChanState {
    name: String,
    channel: Channel,
    /// (index of the first sample, t0_s, dt_s) of every message, checked at the end.
    starts: Vec<(usize, f64, f64)>,
}

impl ChanState {
    /// Where the channel's next message is, for an error about it (put in words only then).
    fn message_place(&self) -> String {
        format!("channel {:?}, message {}", self.name, self.starts.len())
    }
}

/// One record of interest, decoded (a message's samples located in its chunk's bytes).
enum Item {
    Schema { id: u16, name: String },
    Channel(mcap::records::Channel),
    Message { channel_id: u16, body: SampleChunk },
    Metadata(Metadata),
}

/// A decoded `blastlab/SampleChunk` message, or what is wrong with it.
enum SampleChunk {
    /// `count` little-endian f32 samples at byte `at` of the chunk's decompressed bytes
    /// (copied once, into the channel, when the message is applied).
    Ok {
        t0: f64,
        dt: f64,
        at: usize,
        count: usize,
    },
    TooShort {
        len: usize,
    },
    CountMismatch {
        count: usize,
        bytes: usize,
    },
}

/// The message `data` found at byte `base` of its chunk's bytes.
fn decode_sample_chunk(data: &[u8], base: usize) -> SampleChunk {
    if data.len() < MSG_HEADER {
        return SampleChunk::TooShort { len: data.len() };
    }
    let f64_at = |i: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&data[i..i + 8]);
        f64::from_le_bytes(b)
    };
    let mut c = [0u8; 4];
    c.copy_from_slice(&data[16..20]);
    let count = u32::from_le_bytes(c) as usize;
    let body = &data[MSG_HEADER..];
    if body.len() != count * 4 {
        return SampleChunk::CountMismatch {
            count,
            bytes: body.len(),
        };
    }
    SampleChunk::Ok {
        t0: f64_at(0),
        dt: f64_at(8),
        at: base + MSG_HEADER,
        count,
    }
}

/// Append little-endian f32 bytes to `v`: one copy of the bytes on a little-endian host.
fn append_le_f32(v: &mut Vec<f32>, raw: &[u8]) {
    let count = raw.len() / 4;
    if cfg!(target_endian = "little") {
        let len = v.len();
        v.reserve(count);
        // SAFETY: `reserve` made room for `count` more elements; exactly 4 * count bytes are
        // copied into that room (raw holds at least that many), every bit pattern is a valid
        // f32, and the length is raised over the written elements only
        unsafe {
            std::ptr::copy_nonoverlapping(
                raw.as_ptr(),
                v.as_mut_ptr().add(len).cast::<u8>(),
                4 * count,
            );
            v.set_len(len + count);
        }
    } else {
        v.extend(
            raw.chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        );
    }
}

/// A parsed record as an [`Item`], if it is one we use.
fn to_item(rec: McapRecord<'_>) -> Option<Item> {
    match rec {
        McapRecord::Schema { header, .. } => Some(Item::Schema {
            id: header.id,
            name: header.name,
        }),
        McapRecord::Channel(ch) => Some(Item::Channel(ch)),
        // messages are located by decode_chunk itself
        McapRecord::Message { .. } => None,
        McapRecord::Metadata(m) => Some(Item::Metadata(m)),
        _ => None,
    }
}

/// Decompress a chunk, check its CRC and decode the records inside (run in parallel).
fn decode_chunk<'a>(
    header: &mcap::records::ChunkHeader,
    compressed: &'a [u8],
) -> std::result::Result<(std::borrow::Cow<'a, [u8]>, Vec<Item>), ChunkError> {
    let size = header.uncompressed_size as usize;
    let plain: std::borrow::Cow<'a, [u8]> =
        match header.compression.as_str() {
            "" => std::borrow::Cow::Borrowed(compressed),
            "zstd" => std::borrow::Cow::Owned(zstd::bulk::decompress(compressed, size).map_err(
                |source| ChunkError::Decompress {
                    codec: "zstd",
                    source,
                },
            )?),
            "lz4" => {
                let mut out = Vec::with_capacity(size);
                lz4::Decoder::new(compressed)
                    .and_then(|mut d| d.read_to_end(&mut out))
                    .map_err(|source| ChunkError::Decompress {
                        codec: "lz4",
                        source,
                    })?;
                std::borrow::Cow::Owned(out)
            }
            other => return Err(ChunkError::Compression(other.to_string())),
        };
    if plain.len() != size {
        return Err(ChunkError::Size {
            got: plain.len(),
            header: size,
        });
    }
    if header.uncompressed_crc != 0 {
        let crc = crc32fast::hash(&plain);
        if crc != header.uncompressed_crc {
            return Err(ChunkError::Crc {
                crc,
                stored: header.uncompressed_crc,
            });
        }
    }
    let mut items = Vec::new();
    let mut pos = 0usize;
    // a Message record: channel id (u16), sequence (u32), log and publish time (u64 each),
    // then the message's bytes
    const MESSAGE: u8 = 0x05;
    const MESSAGE_HEAD: usize = 2 + 4 + 8 + 8;
    while pos < plain.len() {
        if plain.len() - pos < 9 {
            return Err(ChunkError::Layout("chunk ends inside a record header"));
        }
        let opcode = plain[pos];
        let mut l = [0u8; 8];
        l.copy_from_slice(&plain[pos + 1..pos + 9]);
        let len = u64::from_le_bytes(l) as usize;
        let start = pos + 9;
        let end =
            start
                .checked_add(len)
                .filter(|&e| e <= plain.len())
                .ok_or(ChunkError::Layout(
                    "a record runs past the end of its chunk",
                ))?;
        if opcode == MESSAGE {
            if len < MESSAGE_HEAD {
                return Err(ChunkError::Layout(
                    "a message record shorter than its header",
                ));
            }
            let channel_id = u16::from_le_bytes([plain[start], plain[start + 1]]);
            let at = start + MESSAGE_HEAD;
            items.push(Item::Message {
                channel_id,
                body: decode_sample_chunk(&plain[at..end], at),
            });
            pos = end;
            continue;
        }
        let rec = mcap::parse_record(opcode, &plain[start..end]).map_err(ChunkError::Record)?;
        if let Some(item) = to_item(rec) {
            items.push(item);
        }
        pos = end;
    }
    Ok((plain, items))
}

/// Chunks decoded together: enough to keep both cores busy, few enough to bound memory.
const CHUNK_BATCH: usize = 8;

/// What the reader has learned so far, updated item by item in file order.
#[derive(Default)]
struct State {
    schemas: HashMap<u16, String>,
    chans: Vec<ChanState>,
    by_id: HashMap<u16, Option<usize>>,
    shot: Option<BTreeMap<String, String>>,
    order: Option<Vec<String>>,
    /// Messages per channel id, from the summary when there is one.
    counts: HashMap<u16, u64>,
}

impl State {
    /// Apply one item; a message's samples are read from `bytes` (its chunk's).
    fn apply(&mut self, path: &Path, item: Item, bytes: &[u8], offset: u64) -> Result<()> {
        match item {
            Item::Schema { id, name } => {
                self.schemas.insert(id, name);
            }
            Item::Channel(ch) => {
                let Some(name) = ch.topic.strip_prefix(TOPIC_PREFIX) else {
                    self.by_id.insert(ch.id, None);
                    return Ok(());
                };
                if self.by_id.contains_key(&ch.id) {
                    return Ok(()); // repeated channel record (summary section)
                }
                let place = format!("channel {:?}", ch.topic);
                match self.schemas.get(&ch.schema_id) {
                    Some(n) if n == SCHEMA_NAME => {}
                    other => {
                        return Err(merr(
                            path,
                            place,
                            format!(
                                "schema {:?}; expected {SCHEMA_NAME}",
                                other.map(String::as_str).unwrap_or("(none)")
                            ),
                        ))
                    }
                }
                if ch.message_encoding != "ros1" {
                    return Err(merr(
                        path,
                        place,
                        format!("message encoding {:?}; expected ros1", ch.message_encoding),
                    ));
                }
                let mut c = Channel::new(name, Vec::new());
                for (k, v) in &ch.metadata {
                    c.set_attr(
                        k,
                        MetaValue::from_text(v),
                        path,
                        &format!("MCAP {place} metadata {k:?}"),
                    )?;
                }
                self.by_id.insert(ch.id, Some(self.chans.len()));
                self.chans.push(ChanState {
                    name: ch.topic.clone(),
                    channel: c,
                    starts: Vec::new(),
                });
            }
            Item::Message { channel_id, body } => {
                let idx = match self.by_id.get(&channel_id) {
                    Some(Some(i)) => *i,
                    Some(None) => return Ok(()),
                    None => {
                        return Err(merr(
                            path,
                            format!("message within the first {offset} bytes"),
                            format!("refers to channel id {channel_id} before its channel record"),
                        ))
                    }
                };
                let st = &mut self.chans[idx];
                match body {
                    SampleChunk::Ok { t0, dt, at, count } => {
                        if st.starts.is_empty() {
                            // size for all messages of this channel (equal-sized, as a DAQ
                            // writes them); the last one is usually shorter
                            let n = self.counts.get(&channel_id).copied().unwrap_or(0) as usize;
                            st.channel
                                .samples
                                .reserve(n.saturating_mul(count).min(1 << 30));
                        }
                        st.starts.push((st.channel.samples.len(), t0, dt));
                        append_le_f32(&mut st.channel.samples, &bytes[at..at + 4 * count]);
                    }
                    SampleChunk::TooShort { len } => {
                        return Err(merr(
                            path,
                            st.message_place(),
                            format!("{len} bytes; a SampleChunk has at least {MSG_HEADER}"),
                        ))
                    }
                    SampleChunk::CountMismatch { count, bytes } => {
                        return Err(merr(
                            path,
                            st.message_place(),
                            format!(
                                "count says {count} samples ({} bytes) but {bytes} bytes follow",
                                count * 4
                            ),
                        ))
                    }
                }
            }
            Item::Metadata(Metadata { name, metadata }) => {
                if name == "shot" {
                    self.shot = Some(metadata);
                } else if name == ORDER_RECORD {
                    self.order = metadata
                        .get("keys")
                        .map(|k| k.split(',').map(|s| s.to_string()).collect());
                }
            }
        }
        Ok(())
    }

    /// Apply decoded chunks' items in file order.
    fn apply_decoded(&mut self, path: &Path, decoded: Decoded) -> Result<()> {
        for (chunk, offset) in decoded {
            let (plain, items) = chunk.map_err(|source| RecordError::McapChunk {
                path: path.to_path_buf(),
                place: format!("chunk within the first {offset} bytes"),
                source,
            })?;
            for item in items {
                self.apply(path, item, &plain, offset)?;
            }
        }
        Ok(())
    }
}

/// Chunks as read: header, compressed bytes, the file offset reached.
type Batch = Vec<(mcap::records::ChunkHeader, Vec<u8>, u64)>;
/// Chunks decoded: their bytes and items (or what is wrong), with the offset.
type Decoded = Vec<(std::result::Result<(Vec<u8>, Vec<Item>), ChunkError>, u64)>;

/// Decode a batch of chunks in parallel.
fn decode_batch(batch: Batch) -> Decoded {
    use rayon::prelude::*;
    batch
        .into_par_iter()
        .map(|(h, data, offset)| {
            let d = decode_chunk(&h, &data).map(|(plain, items)| (plain.into_owned(), items));
            (d, offset)
        })
        .collect()
}

/// The chunk pipeline: while one batch's items are applied (in file order, on one core),
/// the next batch is decompressed and decoded (on the others).
#[derive(Default)]
struct Pipeline {
    batch: Batch,
    pending: Option<Decoded>,
}

impl Pipeline {
    fn push(
        &mut self,
        state: &mut State,
        path: &Path,
        chunk: (mcap::records::ChunkHeader, Vec<u8>, u64),
    ) -> Result<()> {
        self.batch.push(chunk);
        if self.batch.len() < CHUNK_BATCH {
            return Ok(());
        }
        let batch = std::mem::take(&mut self.batch);
        match self.pending.take() {
            Some(p) => {
                let (decoded, applied) =
                    rayon::join(|| decode_batch(batch), || state.apply_decoded(path, p));
                applied?;
                self.pending = Some(decoded);
            }
            None => self.pending = Some(decode_batch(batch)),
        }
        Ok(())
    }

    /// Apply everything read so far: the decoded batch while the last one is decoded, as
    /// [`Pipeline::push`] does, then the last.
    fn drain(&mut self, state: &mut State, path: &Path) -> Result<()> {
        let batch = std::mem::take(&mut self.batch);
        let last = match self.pending.take() {
            Some(p) if !batch.is_empty() => {
                let (decoded, applied) =
                    rayon::join(|| decode_batch(batch), || state.apply_decoded(path, p));
                applied?;
                decoded
            }
            Some(p) => p,
            None if !batch.is_empty() => decode_batch(batch),
            None => return Ok(()),
        };
        state.apply_decoded(path, last)
    }
}

/// Read an MCAP shot record.
pub fn read(path: &Path) -> Result<Record> {
    let mut file = std::fs::File::open(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let counts = message_counts(&mut file).unwrap_or_default();
    use std::io::SeekFrom;
    file.seek(SeekFrom::Start(0))
        .map_err(|source| RecordError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    read_from(path, &mut file, counts)
}

/// Messages per channel from the summary's Statistics record, read through the footer; used
/// only to size the sample vectors (a file without a summary reads just as well).
fn message_counts(file: &mut std::fs::File) -> Option<HashMap<u16, u64>> {
    use std::io::SeekFrom;
    const FOOTER_LEN: usize = 1 + 8 + 8 + 8 + 4;
    let len = file.seek(SeekFrom::End(0)).ok()?;
    let tail = (FOOTER_LEN + MAGIC.len()) as u64;
    if len < tail + MAGIC.len() as u64 {
        return None;
    }
    file.seek(SeekFrom::Start(len - tail)).ok()?;
    let mut foot = [0u8; FOOTER_LEN];
    file.read_exact(&mut foot).ok()?;
    if foot[0] != mcap::records::op::FOOTER {
        return None;
    }
    let summary_start = u64::from_le_bytes(foot[9..17].try_into().ok()?);
    let footer_at = len - tail;
    if summary_start == 0
        || summary_start >= footer_at
        || footer_at - summary_start > RECORD_LENGTH_LIMIT as u64
    {
        return None;
    }
    file.seek(SeekFrom::Start(summary_start)).ok()?;
    let mut summary = vec![0u8; (footer_at - summary_start) as usize];
    file.read_exact(&mut summary).ok()?;
    let mut pos = 0;
    while pos + 9 <= summary.len() {
        let op = summary[pos];
        let n = u64::from_le_bytes(summary[pos + 1..pos + 9].try_into().ok()?) as usize;
        // a damaged length must not overflow the offset
        let end = (pos + 9).checked_add(n)?;
        let body = summary.get(pos + 9..end)?;
        if op == mcap::records::op::STATISTICS {
            if let Ok(McapRecord::Statistics(st)) = mcap::parse_record(op, body) {
                return Some(st.channel_message_counts.into_iter().collect());
            }
        }
        pos = end;
    }
    None
}

fn read_from<R: Read>(path: &Path, input: &mut R, counts: HashMap<u16, u64>) -> Result<Record> {
    // The linear reader hands over whole chunk records (decoded here in parallel batches);
    // the data-section CRC is checked as the file streams, chunk CRCs in `decode_chunk`; a
    // record-length cap keeps a damaged length field from asking for an absurd allocation.
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_emit_chunks(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(RECORD_LENGTH_LIMIT),
    );
    let mut state = State {
        counts,
        ..State::default()
    };
    let mut pipeline = Pipeline::default();
    let mut offset: u64 = 0;
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|e| {
            merr(
                path,
                format!("within the first {offset} bytes"),
                format!("corrupt or truncated file: {e}"),
            )
        })?;
        match event {
            LinearReadEvent::ReadRequest(need) => {
                let n = input
                    .read(reader.insert(need.max(1 << 16)))
                    .map_err(|source| RecordError::Read {
                        path: path.to_path_buf(),
                        source,
                    })?;
                offset += n as u64;
                reader.notify_read(n);
            }
            LinearReadEvent::Record { opcode, data } => {
                let rec = mcap::parse_record(opcode, data).map_err(|e| {
                    merr(
                        path,
                        format!("record within the first {offset} bytes"),
                        format!("cannot parse: {e}"),
                    )
                })?;
                if let McapRecord::Chunk { header, data } = rec {
                    pipeline.push(&mut state, path, (header, data.into_owned(), offset))?;
                } else if let McapRecord::Message { header, data } = rec {
                    // a message outside any chunk
                    pipeline.drain(&mut state, path)?;
                    let item = Item::Message {
                        channel_id: header.channel_id,
                        body: decode_sample_chunk(&data, 0),
                    };
                    state.apply(path, item, &data, offset)?;
                } else if let Some(item) = to_item(rec) {
                    pipeline.drain(&mut state, path)?;
                    state.apply(path, item, &[], offset)?;
                }
            }
        }
    }
    pipeline.drain(&mut state, path)?;
    let State {
        chans, shot, order, ..
    } = state;
    let shot = shot.ok_or_else(|| {
        merr(
            path,
            "metadata",
            "no metadata record named \"shot\"; expected one with the shot's keys",
        )
    })?;
    let mut meta = Meta::new();
    for (k, v) in shot {
        meta.set(k, MetaValue::from_text(&v));
    }
    if let Some(order) = order {
        meta.reorder(&order.iter().map(String::as_str).collect::<Vec<_>>());
    }
    if chans.is_empty() {
        return Err(merr(
            path,
            "channels",
            format!("no channel with a topic under {TOPIC_PREFIX}"),
        ));
    }
    check_timing(path, &mut meta, &chans)?;
    Ok(Record {
        meta,
        channels: chans.into_iter().map(|c| c.channel).collect(),
    })
}

/// The messages' t0_s and dt_s must agree with sample_rate_hz and trigger_sample (or
/// supply them when the metadata lacks them).
fn check_timing(path: &Path, meta: &mut Meta, chans: &[ChanState]) -> Result<()> {
    let first = chans.iter().find_map(|c| c.starts.first().copied());
    let Some((_, t0_first, dt_first)) = first else {
        return Ok(());
    };
    if meta
        .get("sample_rate_hz")
        .and_then(MetaValue::as_f64)
        .is_none()
        && dt_first > 0.0
    {
        meta.set("sample_rate_hz", rate_value(1.0 / dt_first, 1e-9));
    }
    let Some(fs) = meta.get("sample_rate_hz").and_then(MetaValue::as_f64) else {
        return Ok(());
    };
    if !meta.contains("trigger_sample") {
        let trig = trigger_from_first_time(t0_first, fs).round();
        if trig != 0.0 {
            meta.set("trigger_sample", trig as i64);
        }
    }
    let trig = meta
        .get("trigger_sample")
        .and_then(MetaValue::as_i64)
        .unwrap_or(0) as f64;
    for c in chans {
        for (m, &(start, t0, dt)) in c.starts.iter().enumerate() {
            let place = || format!("channel {:?}, message {m}", c.name);
            if ((dt * fs) - 1.0).abs() > 1e-6 {
                return Err(merr(
                    path,
                    place(),
                    format!(
                        "dt_s is {} but sample_rate_hz is {}",
                        Shortest(dt),
                        Shortest(fs)
                    ),
                ));
            }
            let expect = (start as f64 - trig) / fs;
            if ((t0 - expect) * fs).abs() > 0.5 {
                return Err(merr(
                    path,
                    place(),
                    format!(
                        "t0_s is {} s but the message follows {start} samples, which puts it at {} s; messages must be consecutive",
                        Shortest(t0),
                        Shortest(expect)
                    ),
                ));
            }
        }
    }
    Ok(())
}

pub use super::mcap_write::write;

#[cfg(test)]
mod tests {
    use super::*;

    fn header(size: u64, crc: u32, compression: &str) -> mcap::records::ChunkHeader {
        mcap::records::ChunkHeader {
            message_start_time: 0,
            message_end_time: 0,
            uncompressed_size: size,
            uncompressed_crc: crc,
            compression: compression.into(),
            compressed_size: size,
        }
    }

    /// A corrupt chunk is refused with what is wrong, each as a typed error whose words are
    /// the reader's message.
    #[test]
    fn corrupt_chunks_say_what_is_wrong() {
        let body = [0u8; 4];
        let msg = |h: mcap::records::ChunkHeader, b: &[u8]| match decode_chunk(&h, b) {
            Err(e) => e.to_string(),
            Ok(_) => "decoded".into(),
        };
        assert_eq!(
            msg(header(4, 0, "brotli"), &body),
            "chunk compression \"brotli\" is not supported; expected zstd, lz4 or none"
        );
        assert_eq!(
            msg(header(5, 0, ""), &body),
            "chunk decompresses to 4 bytes, its header says 5"
        );
        let crc = crc32fast::hash(&body);
        assert_eq!(
            msg(header(4, crc ^ 1, ""), &body),
            format!(
                "chunk CRC {crc:08x} does not match the stored {:08x}: the chunk is corrupt",
                crc ^ 1
            )
        );
        assert_eq!(
            msg(header(4, crc, ""), &body),
            "chunk ends inside a record header"
        );
        assert!(msg(header(4, 0, "zstd"), &body).starts_with("zstd chunk does not decompress: "));
        assert!(matches!(
            decode_chunk(&header(4, 0, "zstd"), &body),
            Err(ChunkError::Decompress { codec: "zstd", .. })
        ));
    }
}
