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
//! blastlab writes zstd chunks and one more metadata record, `blastlab/meta_order`, whose key
//! `keys` lists the metadata keys in order (MCAP maps are sorted). Topics outside `/daq/` are
//! ignored when reading. The reader streams the file through mcap's sans-io reader, so a
//! large record is never held twice.

use super::error::{RecordError, Result};
use super::model::{Channel, Meta, MetaValue, Record};
use super::text::Shortest;
use super::timebase::{rate_value, trigger_from_first_time};
use mcap::records::{MessageHeader, Metadata, Record as McapRecord};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::{BTreeMap, HashMap};
use std::io::{Read, Seek, Write};
use std::path::Path;

pub const SCHEMA_NAME: &str = "blastlab/SampleChunk";
pub const SCHEMA_TEXT: &str = "float64 t0_s\nfloat64 dt_s\nfloat32[] samples\n";
pub const MAGIC: &[u8] = b"\x89MCAP0\r\n";
const ORDER_RECORD: &str = "blastlab/meta_order";
const TOPIC_PREFIX: &str = "/daq/";
/// Samples per message when writing: 4096 (16 KiB, 6.6 ms at 625 kHz).
const SAMPLES_PER_MESSAGE: usize = 4096;
/// Header of a SampleChunk message: t0_s, dt_s, count.
const MSG_HEADER: usize = 8 + 8 + 4;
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

/// Read an MCAP shot record.
pub fn read(path: &Path) -> Result<Record> {
    let mut file = std::fs::File::open(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    read_from(path, &mut file)
}

fn read_from<R: Read>(path: &Path, input: &mut R) -> Result<Record> {
    // CRCs checked so corruption is reported, not read as samples; a record-length cap so a
    // damaged length field cannot ask for an absurd allocation.
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(RECORD_LENGTH_LIMIT),
    );
    let mut schemas: HashMap<u16, (String, String)> = HashMap::new();
    let mut chans: Vec<ChanState> = Vec::new();
    let mut by_id: HashMap<u16, Option<usize>> = HashMap::new();
    let mut shot: Option<BTreeMap<String, String>> = None;
    let mut order: Option<Vec<String>> = None;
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
                match rec {
                    McapRecord::Schema { header, data } => {
                        let _ = data;
                        schemas.insert(header.id, (header.name.clone(), header.encoding.clone()));
                    }
                    McapRecord::Channel(ch) => {
                        let Some(name) = ch.topic.strip_prefix(TOPIC_PREFIX) else {
                            by_id.insert(ch.id, None);
                            continue;
                        };
                        if by_id.contains_key(&ch.id) {
                            continue; // repeated channel record (summary section)
                        }
                        let place = format!("channel {:?}", ch.topic);
                        match schemas.get(&ch.schema_id) {
                            Some((n, _)) if n == SCHEMA_NAME => {}
                            other => {
                                return Err(merr(
                                    path,
                                    place,
                                    format!(
                                        "schema {:?}; expected {SCHEMA_NAME}",
                                        other.map(|s| s.0.as_str()).unwrap_or("(none)")
                                    ),
                                ))
                            }
                        }
                        if ch.message_encoding != "ros1" {
                            return Err(merr(
                                path,
                                place,
                                format!(
                                    "message encoding {:?}; expected ros1",
                                    ch.message_encoding
                                ),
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
                        by_id.insert(ch.id, Some(chans.len()));
                        chans.push(ChanState {
                            name: ch.topic.clone(),
                            channel: c,
                            starts: Vec::new(),
                        });
                    }
                    McapRecord::Message { header, data } => {
                        let idx = match by_id.get(&header.channel_id) {
                            Some(Some(i)) => *i,
                            Some(None) => continue,
                            None => {
                                return Err(merr(
                                    path,
                                    format!("message within the first {offset} bytes"),
                                    format!(
                                        "refers to channel id {} before its channel record",
                                        header.channel_id
                                    ),
                                ))
                            }
                        };
                        let st = &mut chans[idx];
                        let msg_index = st.starts.len();
                        let place = || format!("channel {:?}, message {msg_index}", st.name);
                        if data.len() < MSG_HEADER {
                            return Err(merr(
                                path,
                                place(),
                                format!(
                                    "{} bytes; a SampleChunk has at least {MSG_HEADER}",
                                    data.len()
                                ),
                            ));
                        }
                        let t0 = f64::from_le_bytes(data[0..8].try_into().unwrap_or_default());
                        let dt = f64::from_le_bytes(data[8..16].try_into().unwrap_or_default());
                        let count = u32::from_le_bytes(data[16..20].try_into().unwrap_or_default())
                            as usize;
                        let body = &data[MSG_HEADER..];
                        if body.len() != count * 4 {
                            return Err(merr(
                                path,
                                place(),
                                format!(
                                    "count says {count} samples ({} bytes) but {} bytes follow",
                                    count * 4,
                                    body.len()
                                ),
                            ));
                        }
                        let start = st.channel.samples.len();
                        st.starts.push((start, t0, dt));
                        st.channel.samples.extend(
                            body.chunks_exact(4)
                                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                        );
                    }
                    McapRecord::Metadata(Metadata { name, metadata }) => {
                        if name == "shot" {
                            shot = Some(metadata);
                        } else if name == ORDER_RECORD {
                            order = metadata
                                .get("keys")
                                .map(|k| k.split(',').map(|s| s.to_string()).collect());
                        }
                    }
                    _ => {}
                }
            }
        }
    }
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

/// Write `record` as MCAP with zstd chunks.
pub fn write<W: Write + Seek>(record: &Record, out: W, path: &Path) -> Result<()> {
    let werr = |e: mcap::McapError| RecordError::Write {
        path: path.to_path_buf(),
        problem: e.to_string(),
    };
    let mut w = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .compression_threads(0)
        .library(format!("blastlab {}", env!("CARGO_PKG_VERSION")))
        .create(out)
        .map_err(werr)?;
    let sid = w
        .add_schema(SCHEMA_NAME, "ros1msg", SCHEMA_TEXT.as_bytes())
        .map_err(werr)?;
    let mut ids = Vec::with_capacity(record.channels.len());
    for c in &record.channels {
        let md: BTreeMap<String, String> = c
            .attrs()
            .into_iter()
            .map(|(k, v)| (k, v.to_string()))
            .collect();
        ids.push(
            w.add_channel(sid, &format!("{TOPIC_PREFIX}{}", c.name), "ros1", &md)
                .map_err(werr)?,
        );
    }
    let shot: BTreeMap<String, String> = record
        .meta
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    w.write_metadata(&Metadata {
        name: "shot".to_string(),
        metadata: shot,
    })
    .map_err(werr)?;
    let keys: Vec<&str> = record.meta.iter().map(|(k, _)| k).collect();
    w.write_metadata(&Metadata {
        name: ORDER_RECORD.to_string(),
        metadata: BTreeMap::from([("keys".to_string(), keys.join(","))]),
    })
    .map_err(werr)?;
    let fs = record.sample_rate_hz();
    let dt = 1.0 / fs;
    let trig = record.trigger_sample() as f64;
    let n = record.n_samples();
    let mut buf = Vec::with_capacity(MSG_HEADER + 4 * SAMPLES_PER_MESSAGE);
    let mut seq = 0u32;
    for start in (0..n).step_by(SAMPLES_PER_MESSAGE) {
        let end = (start + SAMPLES_PER_MESSAGE).min(n);
        let t0 = (start as f64 - trig) / fs;
        let log_time = (start as f64 * 1e9 / fs).round() as u64;
        for (c, &id) in record.channels.iter().zip(&ids) {
            buf.clear();
            buf.extend_from_slice(&t0.to_le_bytes());
            buf.extend_from_slice(&dt.to_le_bytes());
            buf.extend_from_slice(&((end - start) as u32).to_le_bytes());
            for s in &c.samples[start..end] {
                buf.extend_from_slice(&s.to_le_bytes());
            }
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: id,
                    sequence: seq,
                    log_time,
                    publish_time: log_time,
                },
                &buf,
            )
            .map_err(werr)?;
        }
        seq = seq.wrapping_add(1);
    }
    w.finish().map_err(werr)?;
    Ok(())
}

/// Read from bytes (tests).
pub fn read_bytes(path: &Path, bytes: &[u8]) -> Result<Record> {
    read_from(path, &mut std::io::Cursor::new(bytes))
}
