//! A shot's reduction kept between runs, so that a campaign rerun after one record changed
//! reduces that record only (a pipeline's cache, [`crate::pipeline`]).
//!
//! A kept reduction is found under the content key of everything [`super::shot_with`]
//! reads: the record's identity (its file name, the SHA-256 of its bytes, the metadata a
//! manifest set on it), what [`super::resolve`] found for it (the calibration, and for a
//! foam shot its specimen, foam and rod, each read afresh from the files they come from),
//! the reduction's settings and the build ([`crate::BUILD`]: version and sources). So a new calibration, a changed
//! material file or rod description, a model setting, or one changed bit of the record
//! makes a new key; nothing else does.
//!
//! The bytes hold every bit: the figures as JSON (floats written shortest and read back
//! exactly), the histories, the model runs' fields and the filtered record as little-endian
//! bits. A reduction that would not come back equal to itself (a figure that is NaN, which
//! JSON cannot carry) is not kept ([`keepable`]), so a kept reduction is always the one a
//! fresh run computes. No I/O here: the store is the caller's ([`crate::compare::RunCache`]).
//!
//! The record's header (its layout and metadata) is kept the same way under the key of
//! its identity alone, so an unchanged record need not be read to find its key.

use super::{ReduceSettings, Resolved, ShotReduction, Traces};
use crate::compare::store::{read_field, write_field, Reader, Writer};
use crate::lab::rods::RodDescription;
use crate::provenance::ContentKey;
use crate::record::{Channel, ChannelKind, Layout, Meta, MetaValue, Record};

/// The key of a record's identity: its file, its bytes' SHA-256 and the metadata set on it
/// (`sets`, printed).
pub fn record_key(file: &str, sha256: &str, sets: &str) -> String {
    let mut k = ContentKey::new("record header");
    k.text(file).text(sha256).text(sets);
    k.finish()
}

/// [`record_key`] of the record at `path` whose bytes hash to `sha256`, with the metadata
/// `sets` a manifest sets on it (the campaign's and the pipeline plan's, so both agree).
pub fn record_key_of(path: &std::path::Path, sha256: &str, sets: &[(String, MetaValue)]) -> String {
    record_key(&path.display().to_string(), sha256, &format!("{sets:?}"))
}

/// The key of a reduction of the record `record_key` names, with what was resolved for it
/// and the settings.
pub fn key(record_key: &str, resolved: &Resolved, settings: &ReduceSettings) -> String {
    let mut k = ContentKey::new("shot reduction");
    k.text(record_key)
        // Debug prints every f64 in its shortest exact form: distinct values, distinct text
        .text(&format!("{resolved:?}"))
        .text(&format!("{settings:?}"));
    k.finish()
}

/// A record's layout, metadata and whether it is a pressure-only shot
/// ([`crate::reduce::pressure::is_pressure_only`]: its channels' kinds, which the metadata
/// alone do not give for every layout).
pub fn encode_header(layout: Layout, meta: &Meta, pressure_only: bool) -> Vec<u8> {
    let mut w = Writer::default();
    w.text(layout.as_str());
    write_meta(&mut w, meta);
    w.u64(u64::from(pressure_only));
    w.0
}

/// [`encode_header`] read back (None for anything else, a header kept by an earlier version
/// among them: the record is then read again).
pub fn decode_header(b: &[u8]) -> Option<(Layout, Meta, bool)> {
    let mut r = Reader(b);
    let layout = match r.text()?.as_str() {
        "csv" => Layout::Csv,
        "hdf5" => Layout::Hdf5,
        "mcap" => Layout::Mcap,
        "foreign" => Layout::Foreign,
        "tdms" => Layout::Tdms,
        "mat" => Layout::Mat,
        "sheet" => Layout::Sheet,
        _ => return None,
    };
    let meta = read_meta(&mut r)?;
    let pressure_only = match r.u64()? {
        0 => false,
        1 => true,
        _ => return None,
    };
    r.done().then_some((layout, meta, pressure_only))
}

fn write_meta(w: &mut Writer, m: &Meta) {
    w.u64(m.len() as u64);
    for (k, v) in m.iter() {
        w.text(k);
        match v {
            MetaValue::Text(t) => w.u64(0).text(t),
            MetaValue::Int(i) => w.u64(1).u64(*i as u64),
            MetaValue::Float(f) => w.u64(2).f64(*f),
        };
    }
}

fn read_meta(r: &mut Reader) -> Option<Meta> {
    let n = r.u64()?;
    let mut m = Meta::new();
    for _ in 0..n.min(1 << 20) {
        let k = r.text()?;
        let v = match r.u64()? {
            0 => MetaValue::Text(r.text()?),
            1 => MetaValue::Int(r.u64()? as i64),
            2 => MetaValue::Float(r.f64()?),
            _ => return None,
        };
        m.set(k, v);
    }
    (m.len() as u64 == n).then_some(m)
}

fn write_record(w: &mut Writer, rec: &Record) {
    write_meta(w, &rec.meta);
    w.u64(rec.channels.len() as u64);
    for c in &rec.channels {
        w.text(&c.name).text(c.kind.as_str()).text(&c.unit);
        write_opt_f64(w, c.sensitivity_pa_per_v);
        write_meta(w, &c.extra);
        w.f32s(&c.samples);
    }
}

fn read_record(r: &mut Reader) -> Option<Record> {
    let meta = read_meta(r)?;
    let n = r.u64()?;
    let mut channels = Vec::new();
    for _ in 0..n.min(1 << 16) {
        channels.push(Channel {
            name: r.text()?,
            kind: ChannelKind::parse(&r.text()?)?,
            unit: r.text()?,
            sensitivity_pa_per_v: read_opt_f64(r)?,
            extra: read_meta(r)?,
            samples: r.f32s()?,
        });
    }
    (channels.len() as u64 == n).then_some(Record { meta, channels })
}

fn write_opt_f64(w: &mut Writer, x: Option<f64>) {
    match x {
        None => w.u64(0),
        Some(v) => w.u64(1).f64(v),
    };
}

fn read_opt_f64(r: &mut Reader) -> Option<Option<f64>> {
    match r.u64()? {
        0 => Some(None),
        1 => Some(Some(r.f64()?)),
        _ => None,
    }
}

fn write_opt_f64s(w: &mut Writer, x: Option<&[f64]>) {
    match x {
        None => w.u64(0),
        Some(v) => w.u64(1).f64s(v),
    };
}

fn read_opt_f64s(r: &mut Reader) -> Option<Option<Vec<f64>>> {
    match r.u64()? {
        0 => Some(None),
        1 => Some(Some(r.f64s()?)),
        _ => None,
    }
}

/// A rod description (its `source` is not in its JSON).
fn write_rod(w: &mut Writer, rod: Option<&RodDescription>) {
    match rod.and_then(|d| serde_json::to_vec(d).ok().map(|j| (d, j))) {
        None => w.u64(0),
        Some((d, json)) => w.u64(1).bytes(&json).text(&d.source),
    };
}

fn read_rod(r: &mut Reader) -> Option<Option<RodDescription>> {
    match r.u64()? {
        0 => Some(None),
        1 => {
            let mut d: RodDescription = serde_json::from_slice(r.bytes()?).ok()?;
            d.source = r.text()?;
            Some(Some(d))
        }
        _ => None,
    }
}

fn write_traces(w: &mut Writer, t: &Traces) {
    w.f64s(&t.t_s).f64(t.dt_s).u64(t.trigger as u64);
    match t.applied_arrival {
        None => w.u64(0),
        Some(i) => w.u64(1).u64(i as u64),
    };
    w.f64s(&t.applied_pa)
        .f64s(&t.transmitted_pa)
        .f64s(&t.raw_gauges_pa)
        .f64s(&t.applied_impulse_pa_s)
        .f64s(&t.transmitted_impulse_pa_s);
}

fn read_traces(r: &mut Reader) -> Option<Traces> {
    let t_s = r.f64s()?;
    let dt_s = r.f64()?;
    let trigger = usize::try_from(r.u64()?).ok()?;
    let applied_arrival = match r.u64()? {
        0 => None,
        1 => Some(usize::try_from(r.u64()?).ok()?),
        _ => return None,
    };
    Some(Traces {
        t_s,
        dt_s,
        trigger,
        applied_arrival,
        applied_pa: r.f64s()?,
        transmitted_pa: r.f64s()?,
        raw_gauges_pa: r.f64s()?,
        applied_impulse_pa_s: r.f64s()?,
        transmitted_impulse_pa_s: r.f64s()?,
    })
}

/// The bytes of a reduction (None: its figures cannot be written as JSON).
pub fn encode(s: &ShotReduction) -> Option<Vec<u8>> {
    let json = serde_json::to_vec(s).ok()?;
    let mut w = Writer::default();
    w.bytes(&json);
    write_rod(&mut w, s.calibration.rod.as_ref());
    write_rod(&mut w, s.rod.as_ref());
    match &s.traces {
        None => {
            w.u64(0);
        }
        Some(t) => {
            w.u64(1);
            write_traces(&mut w, t);
        }
    }
    match &s.filtered {
        None => {
            w.u64(0);
        }
        Some(rec) => {
            w.u64(1);
            write_record(&mut w, rec);
        }
    }
    write_opt_f64s(&mut w, s.models.rppl_pa.as_deref());
    write_opt_f64s(&mut w, s.models.fv_pa.as_deref());
    write_field(&mut w, s.models.fv_field.as_ref());
    Some(w.0)
}

/// What [`encode`] wrote; None for anything else (truncated, padded, another layout).
pub fn decode(b: &[u8]) -> Option<ShotReduction> {
    let mut r = Reader(b);
    let mut s: ShotReduction = serde_json::from_slice(r.bytes()?).ok()?;
    s.calibration.rod = read_rod(&mut r)?;
    s.rod = read_rod(&mut r)?;
    s.traces = match r.u64()? {
        0 => None,
        1 => Some(read_traces(&mut r)?),
        _ => return None,
    };
    s.filtered = match r.u64()? {
        0 => None,
        1 => Some(read_record(&mut r)?),
        _ => return None,
    };
    s.models.rppl_pa = read_opt_f64s(&mut r)?;
    s.models.fv_pa = read_opt_f64s(&mut r)?;
    s.models.fv_field = read_field(&mut r)?;
    (r.done() && consistent(&s)).then_some(s)
}

/// What a fresh reduction always holds, checked on a decoded one (issue 31: an entry forged
/// with a consistent checksum but an arrival past the traces' end panicked the campaign,
/// one with a shot id `../escaped` wrote outside the output folder): a shot id of the
/// names rule, traces of one length (or empty where the shot's kind has none) with a
/// positive step and their indices inside them.
fn consistent(s: &ShotReduction) -> bool {
    if !crate::names::is_ok(&s.shot_id) {
        return false;
    }
    let Some(t) = &s.traces else { return true };
    let n = t.t_s.len();
    n > 0
        && t.dt_s.is_finite()
        && t.dt_s > 0.0
        && t.trigger < n
        && t.applied_pa.len() == n
        && t.applied_arrival.is_none_or(|a| a < n)
        // the others are the shot's length, or empty where its kind has none
        && [
            &t.transmitted_pa,
            &t.raw_gauges_pa,
            &t.applied_impulse_pa_s,
            &t.transmitted_impulse_pa_s,
        ]
        .iter()
        .all(|v| v.is_empty() || v.len() == n)
}

/// The bytes to keep for `s`: only when they decode to a reduction equal to `s` (a NaN
/// figure, which JSON writes as null, never is).
pub fn keepable(s: &ShotReduction) -> Option<Vec<u8>> {
    let b = encode(s)?;
    (decode(&b).as_ref() == Some(s)).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibration::choose::CalibrationChoice;
    use crate::compare::ModelSettings;
    use crate::record::synthetic::lab_like_record;
    use crate::reduce::{shot, Window};

    /// A direct shot's reduction with its traces and filtered record: what is kept needs no
    /// physics, so the record layer's signal generator does (the twin is above this layer).
    fn reduced() -> ShotReduction {
        let rec = lab_like_record("D1", 60_000, 5);
        let settings = ReduceSettings {
            calibration: CalibrationChoice::Factor(6.1e5),
            window: Window::Auto,
            models: ModelSettings::none(),
            keep_traces: true,
            ..ReduceSettings::default()
        };
        shot(&rec, &settings).unwrap().with_source("D1.csv", "00ff")
    }

    /// A reduction with its traces and filtered record comes back equal (every sample bit
    /// for bit); a cut or padded value, or another layout, is refused.
    #[test]
    fn a_reduction_round_trips_and_damage_is_refused() {
        let s = reduced();
        assert!(s.traces.is_some() && s.filtered.is_some());
        let b = keepable(&s).expect("keepable");
        let back = decode(&b).unwrap();
        assert_eq!(back, s);
        let bits = |r: &Record| -> Vec<u32> {
            r.channels
                .iter()
                .flat_map(|c| c.samples.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(
            bits(back.filtered.as_ref().unwrap()),
            bits(s.filtered.as_ref().unwrap())
        );
        for cut in [1, 4, 8, b.len() / 2, b.len() - 1] {
            assert!(decode(&b[..b.len() - cut]).is_none(), "cut {cut}");
        }
        let mut padded = b.clone();
        padded.push(0);
        assert!(decode(&padded).is_none());
    }

    /// Entries that encode well but hold what no reduction can (issue 31, case 3: an arrival
    /// past the traces' end panicked `analysis::pulse`; a shot id that escapes the output
    /// folder; empty traces) are not decoded.
    #[test]
    fn a_forged_but_well_encoded_reduction_is_refused() {
        let s = reduced();
        let n = s.traces.as_ref().unwrap().t_s.len();
        let forged = |f: &dyn Fn(&mut ShotReduction)| {
            let mut x = s.clone();
            f(&mut x);
            decode(&encode(&x).unwrap())
        };
        assert!(forged(&|_| {}).is_some());
        assert!(forged(&|x| x.traces.as_mut().unwrap().applied_arrival = Some(n)).is_none());
        assert!(
            forged(&|x| x.traces.as_mut().unwrap().applied_arrival = Some(usize::MAX / 2))
                .is_none()
        );
        assert!(forged(&|x| x.traces.as_mut().unwrap().trigger = n + 5).is_none());
        assert!(forged(&|x| x.shot_id = "../escaped".into()).is_none());
        assert!(forged(&|x| x.shot_id = "/abs".into()).is_none());
        assert!(forged(&|x| {
            let t = x.traces.as_mut().unwrap();
            t.applied_pa.clear();
        })
        .is_none());
        assert!(forged(&|x| x.traces.as_mut().unwrap().dt_s = 0.0).is_none());
    }

    /// A figure that is NaN would come back as something else (JSON writes null): such a
    /// reduction is not kept.
    #[test]
    fn a_reduction_with_a_nan_figure_is_not_kept() {
        let mut s = reduced();
        s.ring_period_s = Some(f64::NAN);
        assert!(keepable(&s).is_none());
    }

    /// Headers keep the integer-ness, order and values of the metadata.
    #[test]
    fn headers_round_trip() {
        let mut m = Meta::new();
        m.set("shot_id", "007");
        m.set("sample_rate_hz", 625000_i64);
        m.set("x", -0.0_f64);
        m.set("neg", -4340_i64);
        let b = encode_header(Layout::Mcap, &m, true);
        let (l, back, po) = decode_header(&b).unwrap();
        assert_eq!((l, &back, po), (Layout::Mcap, &m, true));
        assert!(back.get("x").is_some_and(
            |v| matches!(v, MetaValue::Float(f) if f.to_bits() == (-0.0f64).to_bits())
        ));
        assert!(decode_header(&b[..b.len() - 1]).is_none());
    }

    /// Any part of what the reduction reads changes its key; the same parts give the same key.
    #[test]
    fn the_key_follows_every_input() {
        let s = ReduceSettings::default();
        let rec = lab_like_record("D1", 60_000, 5);
        let mut with = s.clone();
        with.calibration = CalibrationChoice::Factor(1.0e6);
        let r = crate::reduce::resolve(&rec, &with).unwrap();
        let k0 = key(&record_key("a.csv", "00", "[]"), &r, &with);
        assert_eq!(k0, key(&record_key("a.csv", "00", "[]"), &r, &with));
        assert_ne!(k0, key(&record_key("a.csv", "01", "[]"), &r, &with));
        assert_ne!(k0, key(&record_key("b.csv", "00", "[]"), &r, &with));
        assert_ne!(k0, key(&record_key("a.csv", "00", "[x]"), &r, &with));
        let mut r2 = r.clone();
        r2.calibration.factor_pa_per_v *= 1.0 + f64::EPSILON;
        assert_ne!(k0, key(&record_key("a.csv", "00", "[]"), &r2, &with));
        let mut w2 = with.clone();
        w2.window = Window::Auto;
        assert_ne!(k0, key(&record_key("a.csv", "00", "[]"), &r, &w2));
    }
}
