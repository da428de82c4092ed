//! NI TDMS, LabVIEW's logging format (the seed's lab used NI boards), read by blastlab's own
//! reader: the `tdms` crate reads neither DAQmx raw data nor every type, so this follows
//! NI's description of the file format.
//!
//! A file is a run of segments, each a 28-byte lead-in (`TDSm`, the table-of-contents mask
//! in little-endian, then in the segment's byte order the version, the next segment's offset
//! and the raw data's offset), then
//! the metadata (objects `/'group'/'channel'` with their raw-data index and properties, in
//! the segment's byte order), then the raw data: chunks of each channel's values one channel
//! after another, or interleaved value by value, or DAQmx raw buffers (each channel a type at
//! a byte offset within a stride, turned into a physical value by its linear scale). A
//! segment without a new object list carries the previous list forward; an index of zero
//! repeats the object's previous index.
//!
//! The record: every channel with values, named by its name made safe (the original kept as
//! the attribute `label`, its group as `group`); the rate from the channels' `wf_increment`
//! (they must agree); the trigger from `wf_start_offset` (the first sample's time from the
//! trigger, so `trigger_sample = -wf_start_offset / wf_increment`); the unit from
//! `unit_string` (volts when absent, with a note); the date from `wf_start_time`; every
//! other property kept as `import.*` metadata.

use super::error::{RecordError, Result};
use super::foreign::{safe_name, ImportColumn, ImportReport};
use super::model::{Channel, MetaValue, Record};
use super::text::Shortest;
use crate::units::{signal_unit, SignalQuantity};
use std::path::Path;

/// The lead-in's tag.
pub const MAGIC: &[u8; 4] = b"TDSm";

const TOC_META: u32 = 1 << 1;
const TOC_NEW_OBJECTS: u32 = 1 << 2;
const TOC_RAW: u32 = 1 << 3;
const TOC_INTERLEAVED: u32 = 1 << 5;
const TOC_BIG_ENDIAN: u32 = 1 << 6;
const TOC_DAQMX: u32 = 1 << 7;
const NO_RAW: u32 = 0xFFFF_FFFF;
const DAQMX_FORMAT: u32 = 0x0000_1269;
const DAQMX_DIGITAL: u32 = 0x0000_126A;

/// A property value as read.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Num(f64),
    Int(i64),
    Text(String),
    /// Seconds since 1904-01-01 UTC.
    Time(f64),
}

impl Value {
    fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Num(x) | Value::Time(x) => Some(*x),
            Value::Int(i) => Some(*i as f64),
            Value::Text(t) => t.trim().parse().ok(),
        }
    }
    fn meta(&self) -> MetaValue {
        match self {
            Value::Num(x) => MetaValue::Float(*x),
            Value::Int(i) => MetaValue::Int(*i),
            Value::Text(t) => MetaValue::from(t.as_str()),
            Value::Time(s) => MetaValue::from(rfc3339(*s).as_str()),
        }
    }
}

/// How one DAQmx channel sits in the raw buffer.
#[derive(Debug, Clone, PartialEq)]
struct DaqmxScaler {
    data_type: u32,
    byte_offset: u32,
    scale_id: u32,
}

/// How an object's raw data are laid out in a segment.
#[derive(Debug, Clone, PartialEq)]
enum RawIndex {
    Plain {
        data_type: u32,
        n_values: u64,
    },
    Daqmx {
        n_values: u64,
        scalers: Vec<DaqmxScaler>,
        stride: u32,
    },
}

/// One object (root, group or channel) as built up over the segments.
#[derive(Debug, Default)]
struct Object {
    path: String,
    properties: Vec<(String, Value)>,
    index: Option<RawIndex>,
    values: Vec<f64>,
}

impl Object {
    fn prop(&self, name: &str) -> Option<&Value> {
        self.properties
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v)
    }
}

/// A cursor over the file's bytes in one byte order; errors name the byte offset.
struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
    big: bool,
    path: &'a Path,
}

impl<'a> Cursor<'a> {
    fn bad(&self, what: impl Into<String>) -> RecordError {
        RecordError::invalid(self.path, format!("byte {}", self.at), what)
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        match end {
            Some(e) => {
                let s = &self.b[self.at..e];
                self.at = e;
                Ok(s)
            }
            None => Err(self.bad(format!(
                "the file ends inside a TDMS segment (wanted {n} more bytes): a cut or unfinished file"
            ))),
        }
    }
    fn u32(&mut self) -> Result<u32> {
        let s: [u8; 4] = self.take(4)?.try_into().unwrap_or_default();
        Ok(if self.big {
            u32::from_be_bytes(s)
        } else {
            u32::from_le_bytes(s)
        })
    }
    fn u64(&mut self) -> Result<u64> {
        let s: [u8; 8] = self.take(8)?.try_into().unwrap_or_default();
        Ok(if self.big {
            u64::from_be_bytes(s)
        } else {
            u64::from_le_bytes(s)
        })
    }
    fn string(&mut self) -> Result<String> {
        let n = self.u32()? as usize;
        if n > self.b.len() {
            return Err(self.bad(format!("a string of {n} bytes, longer than the file")));
        }
        Ok(String::from_utf8_lossy(self.take(n)?).into_owned())
    }
    /// One value of TDMS type `t` (properties and raw data).
    fn value(&mut self, t: u32) -> Result<Value> {
        let big = self.big;
        macro_rules! num {
            ($ty:ty, $n:expr) => {{
                let s: [u8; $n] = self.take($n)?.try_into().unwrap_or_default();
                if big {
                    <$ty>::from_be_bytes(s)
                } else {
                    <$ty>::from_le_bytes(s)
                }
            }};
        }
        Ok(match t {
            0x01 => Value::Int(num!(i8, 1) as i64),
            0x02 => Value::Int(num!(i16, 2) as i64),
            0x03 => Value::Int(num!(i32, 4) as i64),
            0x04 => Value::Int(num!(i64, 8)),
            0x05 => Value::Int(num!(u8, 1) as i64),
            0x06 => Value::Int(num!(u16, 2) as i64),
            0x07 => Value::Int(num!(u32, 4) as i64),
            0x08 => Value::Int(num!(u64, 8) as i64),
            0x09 | 0x19 => Value::Num(num!(f32, 4) as f64),
            0x0A | 0x1A => Value::Num(num!(f64, 8)),
            0x20 => Value::Text(self.string()?),
            0x21 => Value::Int(num!(u8, 1) as i64),
            0x44 => {
                // fractions (u64, 2^-64 s) then seconds (i64) in little-endian files
                let (frac, secs) = if big {
                    let s = num!(i64, 8);
                    (num!(u64, 8), s)
                } else {
                    let f = num!(u64, 8);
                    (f, num!(i64, 8))
                };
                Value::Time(secs as f64 + frac as f64 / 18_446_744_073_709_551_616.0)
            }
            other => {
                return Err(self.bad(format!(
                    "TDMS data type 0x{other:x} is not one blastlab reads (integers, floats, strings, booleans, timestamps)"
                )))
            }
        })
    }
}

/// Bytes of one value of a fixed-size TDMS type (None: strings, unknown).
fn type_size(t: u32) -> Option<usize> {
    match t {
        0x01 | 0x05 | 0x21 => Some(1),
        0x02 | 0x06 => Some(2),
        0x03 | 0x07 | 0x09 | 0x19 => Some(4),
        0x04 | 0x08 | 0x0A | 0x1A => Some(8),
        0x44 => Some(16),
        _ => None,
    }
}

/// Read a TDMS file into a record (module doc).
pub fn read(path: &Path) -> Result<(Record, ImportReport)> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let objects = parse(&bytes, path)?;
    build(path, objects)
}

/// Every object of the file with its properties and values, in the order first seen.
fn parse(bytes: &[u8], path: &Path) -> Result<Vec<Object>> {
    let mut objects: Vec<Object> = Vec::new();
    let mut list: Vec<usize> = Vec::new();
    let mut at = 0usize;
    while at + 28 <= bytes.len() {
        let mut c = Cursor {
            b: bytes,
            at,
            big: false,
            path,
        };
        if c.take(4)? != MAGIC {
            return Err(c.bad("expected a TDMS segment's lead-in `TDSm`"));
        }
        // the ToC mask is little-endian always, the rest of the lead-in in the segment's
        // byte order
        let toc = c.u32()?;
        c.big = toc & TOC_BIG_ENDIAN != 0;
        let _version = c.u32()?;
        let next = c.u64()?;
        let raw_offset = c.u64()?;
        let start = at + 28;
        // an unfinished last segment (LabVIEW still writing): next is all ones; its data run
        // to the end of the file
        let end = if next == u64::MAX {
            bytes.len()
        } else {
            start
                .checked_add(next as usize)
                .filter(|&e| e <= bytes.len())
                .ok_or_else(|| {
                    c.bad(format!(
                        "a segment {next} bytes long runs past the file's end: a cut file"
                    ))
                })?
        };
        let data_start = start
            .checked_add(raw_offset as usize)
            .filter(|&d| d <= end)
            .ok_or_else(|| c.bad("a segment's raw data offset points past the segment"))?;
        c.big = toc & TOC_BIG_ENDIAN != 0;
        if toc & TOC_NEW_OBJECTS != 0 {
            list.clear();
        }
        if toc & TOC_META != 0 {
            read_meta(&mut c, &mut objects, &mut list)?;
        }
        if toc & TOC_RAW != 0 {
            let mut d = Cursor {
                b: &bytes[..end],
                at: data_start,
                big: c.big,
                path,
            };
            read_raw(&mut d, &mut objects, &list, toc)?;
        }
        at = end;
        if next == u64::MAX {
            break;
        }
    }
    Ok(objects)
}

/// A segment's metadata: each object's raw-data index and properties.
fn read_meta(c: &mut Cursor, objects: &mut Vec<Object>, list: &mut Vec<usize>) -> Result<()> {
    let n = c.u32()?;
    for _ in 0..n {
        let p = c.string()?;
        let k = match objects.iter().position(|o| o.path == p) {
            Some(k) => k,
            None => {
                objects.push(Object {
                    path: p.clone(),
                    ..Default::default()
                });
                objects.len() - 1
            }
        };
        let index = c.u32()?;
        match index {
            NO_RAW => {}
            0 => {
                // the same index as before
                if objects[k].index.is_none() {
                    return Err(c.bad(format!("object {p} repeats a raw data index it never had")));
                }
                if !list.contains(&k) {
                    list.push(k);
                }
            }
            DAQMX_FORMAT | DAQMX_DIGITAL => {
                let data_type = c.u32()?;
                let _dim = c.u32()?;
                let n_values = c.u64()?;
                if data_type != 0xFFFF_FFFF {
                    return Err(c.bad(format!(
                        "object {p}: a DAQmx index of data type 0x{data_type:x}"
                    )));
                }
                let ns = c.u32()?;
                let mut scalers = Vec::new();
                for _ in 0..ns {
                    let data_type = c.u32()?;
                    let _buffer = c.u32()?;
                    let byte_offset = c.u32()?;
                    let _bitmap = c.u32()?;
                    let scale_id = c.u32()?;
                    scalers.push(DaqmxScaler {
                        data_type,
                        byte_offset,
                        scale_id,
                    });
                }
                let nw = c.u32()?;
                let mut stride = 0;
                for _ in 0..nw {
                    stride = c.u32()?;
                }
                objects[k].index = Some(RawIndex::Daqmx {
                    n_values,
                    scalers,
                    stride,
                });
                if !list.contains(&k) {
                    list.push(k);
                }
            }
            _ => {
                let data_type = c.u32()?;
                let _dim = c.u32()?;
                let n_values = c.u64()?;
                if data_type == 0x20 {
                    let _total = c.u64()?;
                }
                objects[k].index = Some(RawIndex::Plain {
                    data_type,
                    n_values,
                });
                if !list.contains(&k) {
                    list.push(k);
                }
            }
        }
        let np = c.u32()?;
        for _ in 0..np {
            let name = c.string()?;
            let t = c.u32()?;
            let v = c.value(t)?;
            let props = &mut objects[k].properties;
            match props.iter_mut().find(|(n, _)| *n == name) {
                Some(slot) => slot.1 = v,
                None => props.push((name, v)),
            }
        }
    }
    Ok(())
}

/// A segment's raw data: as many chunks as fit, each channel's values appended.
fn read_raw(d: &mut Cursor, objects: &mut [Object], list: &[usize], toc: u32) -> Result<()> {
    let chans: Vec<usize> = list
        .iter()
        .copied()
        .filter(|&k| objects[k].index.is_some())
        .collect();
    if chans.is_empty() {
        return Ok(());
    }
    if toc & TOC_DAQMX != 0 {
        return read_daqmx(d, objects, &chans);
    }
    let mut sizes = Vec::new();
    for &k in &chans {
        let Some(RawIndex::Plain {
            data_type,
            n_values,
        }) = &objects[k].index
        else {
            return Err(d.bad(format!(
                "object {}: DAQmx data in a segment not marked DAQmx",
                objects[k].path
            )));
        };
        let size = type_size(*data_type).ok_or_else(|| {
            d.bad(format!(
                "channel {}: raw data of TDMS type 0x{data_type:x} (strings) are not samples",
                objects[k].path
            ))
        })?;
        sizes.push((size, *n_values as usize, *data_type));
    }
    let chunk: usize = sizes.iter().map(|(s, n, _)| s * n).sum();
    if chunk == 0 {
        return Ok(());
    }
    let n_chunks = (d.b.len() - d.at) / chunk;
    for _ in 0..n_chunks {
        if toc & TOC_INTERLEAVED != 0 {
            let n = sizes.iter().map(|s| s.1).max().unwrap_or(0);
            for _ in 0..n {
                for (&k, &(_, _, t)) in chans.iter().zip(&sizes) {
                    let v = d.value(t)?.as_f64().unwrap_or(f64::NAN);
                    objects[k].values.push(v);
                }
            }
        } else {
            for (&k, &(_, n, t)) in chans.iter().zip(&sizes) {
                objects[k].values.reserve(n);
                for _ in 0..n {
                    let v = d.value(t)?.as_f64().unwrap_or(f64::NAN);
                    objects[k].values.push(v);
                }
            }
        }
    }
    Ok(())
}

/// DAQmx raw data: rows of `stride` bytes, each channel's raw value at its first scaler's
/// offset (the scaling chain is applied with every channel's, [`scaling`]).
fn read_daqmx(d: &mut Cursor, objects: &mut [Object], chans: &[usize]) -> Result<()> {
    let mut stride = 0usize;
    for &k in chans {
        if let Some(RawIndex::Daqmx { stride: s, .. }) = &objects[k].index {
            stride = *s as usize;
        }
    }
    if stride == 0 {
        return Err(d.bad("a DAQmx segment without a raw data width"));
    }
    // one row of the raw buffer a sample of every channel
    let rows = (d.b.len() - d.at) / stride;
    let base = d.at;
    for &k in chans {
        let Some(RawIndex::Daqmx { scalers, .. }) = objects[k].index.clone() else {
            return Err(d.bad(format!(
                "object {}: plain data in a DAQmx segment",
                objects[k].path
            )));
        };
        let s = scalers.first().ok_or_else(|| {
            d.bad(format!(
                "channel {}: a DAQmx index without a scaler",
                objects[k].path
            ))
        })?;
        let t = match s.data_type {
            // DAQmx raw types: 0 u8, 1 i8, 2 u16, 3 i16, 4 u32, 5 i32, 6 u64, 7 i64, 8 f32, 9 f64
            0 => 0x05,
            1 => 0x01,
            2 => 0x06,
            3 => 0x02,
            4 => 0x07,
            5 => 0x03,
            6 => 0x08,
            7 => 0x04,
            8 => 0x09,
            9 => 0x0A,
            other => {
                return Err(d.bad(format!(
                    "channel {}: DAQmx raw type {other}",
                    objects[k].path
                )))
            }
        };
        for r in 0..rows {
            d.at = base + r * stride + s.byte_offset as usize;
            let raw = d.value(t)?.as_f64().unwrap_or(f64::NAN);
            objects[k].values.push(raw);
        }
    }
    d.at = base + rows * stride;
    Ok(())
}

/// One scale of a channel's chain (`NI_Scale[n]_...`).
#[derive(Debug, Clone, PartialEq)]
enum Scale {
    /// The raw value: a DAQmx scaler's (no scale type given), or the stored value.
    Raw,
    Linear {
        slope: f64,
        intercept: f64,
        input: u32,
    },
    Polynomial {
        coefficients: Vec<f64>,
        input: u32,
    },
}

/// The chain of scales that turns a channel's stored values into its physical values
/// (NI's `NI_Number_Of_Scales` scales, the last one the output, each naming its input:
/// another scale, or the raw data), or None when the values are already physical (no scales,
/// or `NI_Scaling_Status = scaled`). A scale type other than linear and polynomial is
/// refused by its name.
fn scaling(o: &Object, path: &Path) -> Result<Option<Vec<Scale>>> {
    let text = |k: &str| match o.prop(k) {
        Some(Value::Text(t)) => Some(t.clone()),
        _ => None,
    };
    if text("NI_Scaling_Status").as_deref() == Some("scaled") {
        return Ok(None);
    }
    let count = o
        .prop("NI_Number_Of_Scales")
        .or_else(|| o.prop("NI_Scaling_Number_Of_Scales"))
        .and_then(Value::as_f64)
        .map(|n| n as usize)
        .or_else(|| {
            o.properties
                .iter()
                .filter_map(|(k, _)| {
                    k.strip_prefix("NI_Scale[")?
                        .split(']')
                        .next()?
                        .parse::<usize>()
                        .ok()
                })
                .max()
                .map(|m| m + 1)
        });
    let Some(count) = count.filter(|&c| c > 0 && c < 64) else {
        return Ok(None);
    };
    let num = |n: usize, k: &str| {
        o.prop(&format!("NI_Scale[{n}]_{k}"))
            .and_then(Value::as_f64)
    };
    let mut out = Vec::with_capacity(count);
    for n in 0..count {
        let input = |k: &str| num(n, k).map_or(u32::MAX, |v| v as u32);
        out.push(match text(&format!("NI_Scale[{n}]_Scale_Type")).as_deref() {
            None => Scale::Raw,
            Some("Linear") => Scale::Linear {
                slope: num(n, "Linear_Slope").unwrap_or(1.0),
                intercept: num(n, "Linear_Y_Intercept").unwrap_or(0.0),
                input: input("Linear_Input_Source"),
            },
            Some("Polynomial") => {
                let size = num(n, "Polynomial_Coefficients_Size").unwrap_or(0.0) as usize;
                Scale::Polynomial {
                    coefficients: (0..size.min(64))
                        .map(|k| num(n, &format!("Polynomial_Coefficients[{k}]")).unwrap_or(0.0))
                        .collect(),
                    input: input("Polynomial_Input_Source"),
                }
            }
            Some(other) => {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {} property NI_Scale[{n}]_Scale_Type", o.path),
                    format!("{other:?} scaling is not one blastlab applies (Linear, Polynomial): export the channel scaled, or as text"),
                ))
            }
        });
    }
    Ok(Some(out))
}

/// The output of scale `n` of `chain` for the raw value `raw`.
fn apply(chain: &[Scale], n: u32, raw: f64, depth: usize) -> f64 {
    if depth > chain.len() {
        return f64::NAN;
    }
    match chain.get(n as usize) {
        None | Some(Scale::Raw) => raw,
        Some(Scale::Linear {
            slope,
            intercept,
            input,
        }) => apply(chain, *input, raw, depth + 1) * slope + intercept,
        Some(Scale::Polynomial {
            coefficients,
            input,
        }) => {
            let x = apply(chain, *input, raw, depth + 1);
            coefficients.iter().rev().fold(0.0, |acc, c| acc * x + c)
        }
    }
}

/// `/'group'/'channel'` as its two names (quotes doubled inside names undone).
fn split_path(p: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut inside = false;
    let mut chars = p.chars().peekable();
    while let Some(ch) = chars.next() {
        match ch {
            '\'' if inside && chars.peek() == Some(&'\'') => {
                chars.next();
                cur.push('\'');
            }
            '\'' if inside => {
                out.push(std::mem::take(&mut cur));
                inside = false;
            }
            '\'' => inside = true,
            _ if inside => cur.push(ch),
            _ => {}
        }
    }
    out
}

/// Seconds since 1904-01-01 UTC as RFC 3339.
fn rfc3339(s: f64) -> String {
    // 1904-01-01 to 1970-01-01: 24107 days
    let unix = s - 24_107.0 * 86_400.0;
    let days = (unix / 86_400.0).floor();
    let secs = unix - days * 86_400.0;
    let (y, m, d) = civil_from_days(days as i64);
    let (hh, mm, ss) = (
        (secs / 3600.0) as u32,
        ((secs % 3600.0) / 60.0) as u32,
        (secs % 60.0) as u32,
    );
    format!("{y:04}-{m:02}-{d:02}T{hh:02}:{mm:02}:{ss:02}+00:00")
}

/// The civil date of a day count from 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// The record of the file's channels (module doc).
fn build(path: &Path, objects: Vec<Object>) -> Result<(Record, ImportReport)> {
    let chans: Vec<&Object> = objects
        .iter()
        .filter(|o| split_path(&o.path).len() == 2 && !o.values.is_empty())
        .collect();
    let Some(first) = chans.first() else {
        return Err(RecordError::invalid(
            path,
            "channels",
            "the TDMS file holds no channel with samples",
        ));
    };
    let n = first.values.len();
    let mut notes = Vec::new();
    let mut meta = super::foreign::imported_meta(path);
    let inc = |o: &Object| o.prop("wf_increment").and_then(Value::as_f64);
    let dt = inc(first).filter(|d| d.is_finite() && *d > 0.0).ok_or_else(|| {
        RecordError::invalid(
            path,
            format!("channel {}", first.path),
            "no wf_increment property (the sample interval): give the rate with blastlab import --set sample_rate_hz=... on a copy exported as text, or log the waveform's timing",
        )
    })?;
    let fs = 1.0 / dt;
    let offset = first
        .prop("wf_start_offset")
        .and_then(Value::as_f64)
        .unwrap_or(0.0);
    let trigger = (-offset * fs).round() as i64;
    meta.set("sample_rate_hz", super::timebase::rate_value(fs, 1e-9));
    meta.set("trigger_sample", trigger);
    if let Some(Value::Time(t)) = first.prop("wf_start_time") {
        if *t > 0.0 {
            meta.set("date", rfc3339(*t));
        }
    }
    for o in objects.iter().filter(|o| split_path(&o.path).len() < 2) {
        for (k, v) in &o.properties {
            meta.set(format!("import.{}", safe_name(k, "property")), v.meta());
        }
    }
    meta.set(
        "import.source",
        path.file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
    );
    let mut channels: Vec<Channel> = Vec::new();
    let mut columns = Vec::new();
    for (j, o) in chans.iter().enumerate() {
        let parts = split_path(&o.path);
        let (group, label) = (&parts[0], &parts[1]);
        if o.values.len() != n {
            return Err(RecordError::invalid(
                path,
                format!("channel {}", o.path),
                format!(
                    "{} samples where {} has {n}: the channels of one shot share one acquisition",
                    o.values.len(),
                    first.path
                ),
            ));
        }
        if let Some(d2) = inc(o) {
            if ((d2 - dt) / dt).abs() > 1e-9 {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {}", o.path),
                    format!(
                        "wf_increment {} s where {} has {} s: one rate a record",
                        Shortest(d2),
                        first.path,
                        Shortest(dt)
                    ),
                ));
            }
        }
        let mut name = safe_name(label, &format!("CH{}", j + 1));
        if channels.iter().any(|c| c.name == name) {
            name = safe_name(&format!("{group}_{label}"), &format!("CH{}", j + 1));
        }
        let unit_text = o
            .prop("unit_string")
            .map(|v| match v {
                Value::Text(t) => t.clone(),
                other => format!("{other:?}"),
            })
            .unwrap_or_default();
        let (unit, scale, quantity) = match signal_unit(&unit_text) {
            None if unit_text.is_empty() => {
                notes.push(format!("channel {name} has no unit_string; taken as volts"));
                ("V".to_string(), 1.0, SignalQuantity::Voltage)
            }
            None => {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {} property unit_string", o.path),
                    format!("{unit_text:?} is not a unit blastlab knows (V, mV; Pa, kPa, MPa, bar, psi; strain, µε, ...)"),
                ))
            }
            Some(u) if u.quantity == SignalQuantity::Voltage => ("V".to_string(), u.to_si, u.quantity),
            Some(u) => (unit_text.clone(), 1.0, u.quantity),
        };
        let samples: Vec<f32> = match scaling(o, path)? {
            Some(chain) => {
                notes.push(format!(
                    "channel {name}: its NI_Scale chain of {} applied to the stored values",
                    chain.len()
                ));
                let last = chain.len() as u32 - 1;
                o.values
                    .iter()
                    .map(|v| (apply(&chain, last, *v, 0) * scale) as f32)
                    .collect()
            }
            None => o.values.iter().map(|v| (v * scale) as f32).collect(),
        };
        let column = ImportColumn {
            column: j + 1,
            label: label.clone(),
            name,
            unit,
            scale,
            quantity,
        };
        let mut ch = super::foreign::imported_channel(&column, samples);
        ch.extra.set("label", label.clone());
        ch.extra.set("group", group.clone());
        channels.push(ch);
        columns.push(column);
    }
    let report = ImportReport {
        delimiter: "-".into(),
        decimal_mark: "-".into(),
        encoding: "tdms".into(),
        data_start_line: 0,
        n_rows: n,
        sample_rate_hz: fs,
        sample_rate_source: format!("channel property wf_increment = {} s", Shortest(dt)),
        trigger_sample: trigger,
        trigger_source: if first.prop("wf_start_offset").is_some() {
            format!("channel property wf_start_offset = {} s", Shortest(offset))
        } else {
            "none (first sample)".into()
        },
        time_column: None,
        columns,
        header: Vec::new(),
        notes,
    };
    Ok((Record { meta, channels }, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_and_dates() {
        assert_eq!(split_path("/'Group'/'P1'"), ["Group", "P1"]);
        assert_eq!(split_path("/'a''b'/'c'"), ["a'b", "c"]);
        assert_eq!(split_path("/"), Vec::<String>::new());
        // 2019-03-06T14:39:34Z is 3 634 727 974 s after 1904-01-01 (Python's datetime)
        assert_eq!(rfc3339(3_634_727_974.0), "2019-03-06T14:39:34+00:00");
    }
}
