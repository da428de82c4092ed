//! The shot-record model of `RECORDS.md`: ordered metadata plus synchronised channels of
//! f32 volts sampled at one rate.

use super::error::{RecordError, Result};
pub use super::stats::ChannelStats;
use std::fmt;
use std::path::Path;

/// A metadata value: text or a number. Numbers keep their integer-ness so that
/// `sample_rate_hz: 625000` stays an integer through every layout.
#[derive(Debug, Clone, PartialEq)]
pub enum MetaValue {
    Text(String),
    Int(i64),
    Float(f64),
}

impl MetaValue {
    /// Type a value read from text (CSV comment lines, MCAP metadata, `--set`).
    ///
    /// A value is an integer only if it reads back as the same text (`625000`, `-4340`), so an
    /// identifier such as `007` or `+5` stays text; it is a float if it parses as a finite
    /// number (`1.0e5`, `0.184`); anything else is text. The text of a float may change
    /// spelling through a round trip (`1.0e5` is written back as `100000`), never value.
    pub fn from_text(s: &str) -> MetaValue {
        if let Ok(i) = s.parse::<i64>() {
            if i.to_string() == s {
                return MetaValue::Int(i);
            }
            return MetaValue::Text(s.to_string());
        }
        let looks_numeric = s
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'))
            && s.bytes().any(|b| b.is_ascii_digit());
        if looks_numeric {
            if let Ok(f) = s.parse::<f64>() {
                if f.is_finite() {
                    return MetaValue::Float(f);
                }
            }
        }
        MetaValue::Text(s.to_string())
    }

    /// The value as a number, if it is one or is text that reads as one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            MetaValue::Int(i) => Some(*i as f64),
            MetaValue::Float(f) => Some(*f),
            MetaValue::Text(t) => t.trim().parse::<f64>().ok().filter(|f| f.is_finite()),
        }
    }

    /// The value as an integer, if it is one exactly.
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            MetaValue::Int(i) => Some(*i),
            MetaValue::Float(f) if f.fract() == 0.0 && f.abs() < 9.0e15 => Some(*f as i64),
            MetaValue::Float(_) => None,
            MetaValue::Text(t) => t.trim().parse::<i64>().ok(),
        }
    }

    /// The value as JSON (numbers as numbers).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            MetaValue::Text(t) => serde_json::Value::String(t.clone()),
            MetaValue::Int(i) => serde_json::Value::from(*i),
            MetaValue::Float(f) => serde_json::Number::from_f64(*f)
                .map(serde_json::Value::Number)
                .unwrap_or(serde_json::Value::Null),
        }
    }
}

impl fmt::Display for MetaValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MetaValue::Text(t) => f.write_str(t),
            MetaValue::Int(i) => write!(f, "{i}"),
            MetaValue::Float(x) => write!(f, "{}", crate::record::text::Shortest(*x)),
        }
    }
}

impl From<&str> for MetaValue {
    fn from(s: &str) -> Self {
        MetaValue::Text(s.to_string())
    }
}
impl From<String> for MetaValue {
    fn from(s: String) -> Self {
        MetaValue::Text(s)
    }
}
impl From<i64> for MetaValue {
    fn from(i: i64) -> Self {
        MetaValue::Int(i)
    }
}
impl From<f64> for MetaValue {
    fn from(f: f64) -> Self {
        MetaValue::Float(f)
    }
}

/// The specimen's metadata keys (`RECORDS.md`): one spelling for the writers (the twin) and
/// the readers ([`SpecimenMeta`]).
pub mod specimen_keys {
    /// A library name (`cement-384`) or a material TOML file.
    pub const MATERIAL: &str = "specimen.material";
    pub const DENSITY_KG_M3: &str = "specimen.density_kg_m3";
    pub const LENGTH_MM: &str = "specimen.length_mm";
    pub const DIAMETER_MM: &str = "specimen.diameter_mm";
    /// Post-test strains between ruler marks, loaded end first, as a comma list.
    pub const RESIDUAL_STRAIN: &str = "specimen.residual_strain";
    pub const MARK_SPACING_MM: &str = "specimen.mark_spacing_mm";
}

/// The specimen a record's metadata describes, by typed accessors over its `specimen.*`
/// keys ([`specimen_keys`]); what a value must be beyond its type (a positive length, a
/// known material) is the reader's to say.
#[derive(Debug, Clone, Copy)]
pub struct SpecimenMeta<'a>(&'a Meta);

impl SpecimenMeta<'_> {
    fn number(&self, key: &str) -> Option<f64> {
        self.0.get(key).and_then(|v| v.as_f64())
    }
    /// The material's name or file, as written.
    pub fn material(&self) -> Option<String> {
        self.0.get(specimen_keys::MATERIAL).map(|v| v.to_string())
    }
    pub fn length_mm(&self) -> Option<f64> {
        self.number(specimen_keys::LENGTH_MM)
    }
    pub fn diameter_mm(&self) -> Option<f64> {
        self.number(specimen_keys::DIAMETER_MM)
    }
    pub fn mark_spacing_mm(&self) -> Option<f64> {
        self.number(specimen_keys::MARK_SPACING_MM)
    }
    /// The residual strains: None when absent, `Err(text)` when not a comma list of finite
    /// numbers.
    pub fn residual_strain(&self) -> Option<std::result::Result<Vec<f64>, NotStrains>> {
        let text = self.0.get(specimen_keys::RESIDUAL_STRAIN)?.to_string();
        let parsed: std::result::Result<Vec<f64>, _> =
            text.split(',').map(|x| x.trim().parse::<f64>()).collect();
        Some(match parsed {
            Ok(e) if !e.is_empty() && e.iter().all(|x| x.is_finite()) => Ok(e),
            _ => Err(NotStrains(text)),
        })
    }
}

/// A residual-strain profile that is not a comma list of finite strains (the text as found).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0:?}: expected a comma list of strains, loaded end first")]
pub struct NotStrains(pub String);

crate::error::always_bad_input!(NotStrains);

/// Ordered key -> value pairs (keys unique, insertion order kept).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Meta(Vec<(String, MetaValue)>);

impl Meta {
    pub fn new() -> Self {
        Meta(Vec::new())
    }
    pub fn get(&self, key: &str) -> Option<&MetaValue> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
    /// Set `key`, keeping its place if it exists, appending it otherwise.
    pub fn set(&mut self, key: impl Into<String>, value: impl Into<MetaValue>) {
        let key = key.into();
        let value = value.into();
        match self.0.iter_mut().find(|(k, _)| *k == key) {
            Some(slot) => slot.1 = value,
            None => self.0.push((key, value)),
        }
    }
    pub fn remove(&mut self, key: &str) -> Option<MetaValue> {
        let i = self.0.iter().position(|(k, _)| k == key)?;
        Some(self.0.remove(i).1)
    }
    pub fn contains(&self, key: &str) -> bool {
        self.get(key).is_some()
    }
    pub fn iter(&self) -> impl Iterator<Item = (&str, &MetaValue)> {
        self.0.iter().map(|(k, v)| (k.as_str(), v))
    }
    pub fn len(&self) -> usize {
        self.0.len()
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// The specimen the metadata describes (its `specimen.*` keys).
    pub fn specimen(&self) -> SpecimenMeta<'_> {
        SpecimenMeta(self)
    }
    /// Reorder so that the keys named in `order` come first, in that order.
    pub fn reorder(&mut self, order: &[&str]) {
        let mut rest = std::mem::take(&mut self.0);
        for key in order {
            if let Some(i) = rest.iter().position(|(k, _)| k == key) {
                self.0.push(rest.remove(i));
            }
        }
        self.0.append(&mut rest);
    }
    /// The metadata as a JSON object, in order.
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (k, v) in self.iter() {
            m.insert(k.to_string(), v.to_json());
        }
        serde_json::Value::Object(m)
    }
}

/// What a channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelKind {
    Pressure,
    Strain,
    Other,
}

impl ChannelKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ChannelKind::Pressure => "pressure",
            ChannelKind::Strain => "strain",
            ChannelKind::Other => "other",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "pressure" => Some(ChannelKind::Pressure),
            "strain" => Some(ChannelKind::Strain),
            "other" => Some(ChannelKind::Other),
            _ => None,
        }
    }
    /// The kind the lab's naming convention implies: `P1`, `P2` are pressure transducers,
    /// `SG1`..`SG4` strain gauges; anything else is `other`.
    pub fn from_name(name: &str) -> Self {
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        if name.strip_prefix("SG").is_some_and(digits) {
            ChannelKind::Strain
        } else if name.strip_prefix('P').is_some_and(digits) {
            ChannelKind::Pressure
        } else {
            ChannelKind::Other
        }
    }
}

/// One sensor's samples and attributes.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    pub name: String,
    pub kind: ChannelKind,
    /// `V` for raw records.
    pub unit: String,
    /// Transducer plus amplifier, for pressure channels.
    pub sensitivity_pa_per_v: Option<f64>,
    /// Further attributes, kept and passed through (`label`, ...).
    pub extra: Meta,
    pub samples: Vec<f32>,
}

impl Channel {
    /// A channel named by the lab's convention, in volts, with no further attributes.
    pub fn new(name: impl Into<String>, samples: Vec<f32>) -> Self {
        let name = name.into();
        Channel {
            kind: ChannelKind::from_name(&name),
            name,
            unit: "V".to_string(),
            sensitivity_pa_per_v: None,
            extra: Meta::new(),
            samples,
        }
    }

    /// Minimum, maximum (with how many samples sit at each) and mean of the samples, in one
    /// pass ([`super::stats::summarize`]); zeros when empty.
    pub fn stats(&self) -> ChannelStats {
        super::stats::summarize(&self.samples)
    }

    /// Set an attribute by its name in the layouts (`kind`, `unit`, `sensitivity_pa_per_v`,
    /// anything else goes to `extra`). `place` names where the value came from, for errors.
    pub fn set_attr(
        &mut self,
        attr: &str,
        value: MetaValue,
        path: &Path,
        place: &str,
    ) -> Result<()> {
        match attr {
            "kind" => {
                let text = value.to_string();
                self.kind = ChannelKind::parse(&text).ok_or_else(|| {
                    RecordError::invalid(
                        path,
                        place,
                        format!("channel kind {text:?} is not one of pressure, strain, other"),
                    )
                })?;
            }
            "unit" => self.unit = value.to_string(),
            "sensitivity_pa_per_v" => {
                let s = value.as_f64().filter(|s| *s != 0.0).ok_or_else(|| {
                    RecordError::invalid(
                        path,
                        place,
                        format!("sensitivity_pa_per_v {value} is not a non-zero number"),
                    )
                })?;
                self.sensitivity_pa_per_v = Some(s);
            }
            _ => self.extra.set(attr, value),
        }
        Ok(())
    }

    /// The attributes as the layouts store them, in a fixed order: kind, unit, sensitivity,
    /// then the extras.
    pub fn attrs(&self) -> Vec<(String, MetaValue)> {
        let mut out = vec![
            ("kind".to_string(), MetaValue::from(self.kind.as_str())),
            ("unit".to_string(), MetaValue::from(self.unit.as_str())),
        ];
        if let Some(s) = self.sensitivity_pa_per_v {
            out.push(("sensitivity_pa_per_v".to_string(), MetaValue::Float(s)));
        }
        out.extend(self.extra.iter().map(|(k, v)| (k.to_string(), v.clone())));
        out
    }
}

/// The shot kinds of `RECORDS.md`.
pub const SHOT_KINDS: &[&str] = &["direct", "foam", "quasistatic", "other"];

/// What a shot record is (its `kind` key, [`SHOT_KINDS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShotKind {
    /// A direct blast on the rod: calibrates it.
    Direct,
    /// A foam specimen on the rod.
    Foam,
    /// A quasi-static test of the foam (LOAD and DISP channels).
    Quasistatic,
    /// Anything else (an unimported export).
    Other,
}

impl ShotKind {
    pub fn parse(s: &str) -> Option<ShotKind> {
        match s {
            "direct" => Some(ShotKind::Direct),
            "foam" => Some(ShotKind::Foam),
            "quasistatic" => Some(ShotKind::Quasistatic),
            "other" => Some(ShotKind::Other),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            ShotKind::Direct => "direct",
            ShotKind::Foam => "foam",
            ShotKind::Quasistatic => "quasistatic",
            ShotKind::Other => "other",
        }
    }
    /// A shot the reduction takes: direct or foam.
    pub fn is_blast(self) -> bool {
        matches!(self, ShotKind::Direct | ShotKind::Foam)
    }
}

impl fmt::Display for ShotKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One shot: metadata and channels.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record {
    pub meta: Meta,
    pub channels: Vec<Channel>,
}

impl Record {
    /// The rod the record was shot on (`rod_id`; R1, the lab's rod, when it names none).
    pub fn rod_id(&self) -> String {
        self.meta
            .get("rod_id")
            .map_or_else(|| "R1".to_string(), |v| v.to_string())
    }
    pub fn shot_id(&self) -> String {
        self.meta
            .get("shot_id")
            .map(|v| v.to_string())
            .unwrap_or_default()
    }
    /// Mark a record derived from another: the action that made it, the source file's name
    /// (its last path component), the source's SHA-256 and the blastlab version.
    pub fn stamp_provenance(&mut self, action: &str, source: &str, sha256: &str) {
        let name = std::path::Path::new(source)
            .file_name()
            .map_or(source.to_string(), |s| s.to_string_lossy().to_string());
        self.meta.set("provenance.action", action);
        self.meta.set("provenance.source", name);
        self.meta.set("provenance.source_sha256", sha256);
        self.meta.set("provenance.blastlab_version", crate::VERSION);
    }

    /// The shot's kind, typed ([`ShotKind::Other`] when missing or unknown: `validate`
    /// refuses those).
    pub fn shot_kind(&self) -> ShotKind {
        ShotKind::parse(&self.kind()).unwrap_or(ShotKind::Other)
    }
    pub fn kind(&self) -> String {
        self.meta
            .get("kind")
            .map(|v| v.to_string())
            .unwrap_or_default()
    }
    /// Sample rate in Hz (0 if absent; `validate` refuses that).
    pub fn sample_rate_hz(&self) -> f64 {
        self.meta
            .get("sample_rate_hz")
            .and_then(MetaValue::as_f64)
            .unwrap_or(0.0)
    }
    /// Index of the trigger sample (time 0); default 0. May lie outside the record.
    pub fn trigger_sample(&self) -> i64 {
        self.meta
            .get("trigger_sample")
            .and_then(MetaValue::as_i64)
            .unwrap_or(0)
    }
    pub fn n_samples(&self) -> usize {
        self.channels.first().map_or(0, |c| c.samples.len())
    }
    /// Duration covered by the samples, n / fs.
    pub fn duration_s(&self) -> f64 {
        self.n_samples() as f64 / self.sample_rate_hz()
    }
    /// Time of sample `i` from the trigger.
    pub fn time_of(&self, i: usize) -> f64 {
        (i as f64 - self.trigger_sample() as f64) / self.sample_rate_hz()
    }
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }
    pub fn channel_mut(&mut self, name: &str) -> Option<&mut Channel> {
        self.channels.iter_mut().find(|c| c.name == name)
    }

    /// Rename channel `old` (its name, or the label an export gave it: a name made safe
    /// keeps the original as its `label`) to `new`; a name such as `P1` or `SG3` also gives
    /// the channel its kind. Refused when `new` names another channel, or no channel is
    /// `old` (the message lists the channels); `path` and `place` are named in the error.
    pub fn rename_channel(&mut self, old: &str, new: &str, path: &Path, place: &str) -> Result<()> {
        if self.channel(new).is_some() && old != new {
            return Err(RecordError::invalid(
                path,
                place,
                format!("a channel {new:?} exists already"),
            ));
        }
        let by_label = self
            .channels
            .iter()
            .position(|c| c.extra.get("label").is_some_and(|l| l.to_string() == old));
        let idx = self
            .channels
            .iter()
            .position(|c| c.name == old)
            .or(by_label)
            .ok_or_else(|| {
                let names: Vec<&str> = self.channels.iter().map(|c| c.name.as_str()).collect();
                RecordError::invalid(
                    path,
                    place,
                    format!("no channel {old:?} (channels: {})", names.join(", ")),
                )
            })?;
        let ch = &mut self.channels[idx];
        ch.name = new.to_string();
        let implied = ChannelKind::from_name(new);
        if implied != ChannelKind::Other {
            ch.kind = implied;
        }
        Ok(())
    }

    /// Check the record against the model; `path` is named in the error.
    ///
    /// Required: `shot_id`, `kind` (one of [`SHOT_KINDS`]), a finite positive
    /// `sample_rate_hz`; an integer `trigger_sample` if present; at least one channel;
    /// unique, non-empty channel names without `,` or `/`; equal lengths; finite samples.
    pub fn validate(&self, path: &Path) -> Result<()> {
        self.validate_meta(path)?;
        self.validate_channels(path)
    }

    /// The metadata's part of [`Record::validate`], for a header without its channels (a
    /// kept header, a record's metadata after a manifest's overrides).
    pub fn validate_meta(&self, path: &Path) -> Result<()> {
        for key in ["shot_id", "kind", "sample_rate_hz"] {
            if !self.meta.contains(key) {
                return Err(RecordError::invalid(
                    path,
                    "metadata",
                    format!("required key {key:?} is missing"),
                ));
            }
        }
        let kind = self.kind();
        if !SHOT_KINDS.contains(&kind.as_str()) {
            return Err(RecordError::invalid(
                path,
                "metadata key \"kind\"",
                format!("{kind:?} is not one of {}", SHOT_KINDS.join(", ")),
            ));
        }
        let id = self.shot_id();
        if id.trim().is_empty() {
            return Err(RecordError::invalid(
                path,
                "metadata key \"shot_id\"",
                "the shot id is empty",
            ));
        }
        // the shot id names folders, files and links of the outputs (crate::names)
        if let Err(source) = crate::names::check("the shot id", &id) {
            return Err(RecordError::Name {
                path: path.to_path_buf(),
                place: "metadata key \"shot_id\"".into(),
                source,
            });
        }
        if let Some(d) = self.meta.get("date").map(|v| v.to_string()) {
            let day_ok = d.get(..10).is_some_and(crate::units::is_date);
            let rest_ok = d.len() == 10 || matches!(d.as_bytes().get(10), Some(b'T' | b' '));
            if !(day_ok && rest_ok) {
                return Err(RecordError::invalid(
                    path,
                    "metadata key \"date\"",
                    format!("{d:?}: expected a calendar date, YYYY-MM-DD or RFC 3339 (2026-11-17T10:15:00+00:00)"),
                ));
            }
        }
        let fs = self.meta.get("sample_rate_hz").and_then(MetaValue::as_f64);
        if !fs.is_some_and(|f| f.is_finite() && f > 0.0) {
            return Err(RecordError::invalid(
                path,
                "metadata key \"sample_rate_hz\"",
                format!(
                    "expected a positive number of Hz, found {}",
                    self.meta
                        .get("sample_rate_hz")
                        .map(|v| v.to_string())
                        .unwrap_or_default()
                ),
            ));
        }
        if let Some(v) = self.meta.get("trigger_sample") {
            if v.as_i64().is_none() {
                return Err(RecordError::invalid(
                    path,
                    "metadata key \"trigger_sample\"",
                    format!("expected an integer sample index, found {v}"),
                ));
            }
        }
        for (k, v) in self.meta.iter() {
            if k.is_empty() || k.contains(['\n', ':']) || k.trim() != k || k.starts_with("channel.")
            {
                return Err(RecordError::invalid(
                    path,
                    format!("metadata key {k:?}"),
                    "keys must be non-empty, without ':' or newlines, and not start with \"channel.\"",
                ));
            }
            if let MetaValue::Text(t) = v {
                if t.contains(['\n', '\r']) {
                    return Err(RecordError::invalid(
                        path,
                        format!("metadata key {k:?}"),
                        "values must be one line",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The channels' part of [`Record::validate`].
    fn validate_channels(&self, path: &Path) -> Result<()> {
        if self.channels.is_empty() {
            return Err(RecordError::invalid(
                path,
                "channels",
                "the record has no channels",
            ));
        }
        let n = self.n_samples();
        if n == 0 {
            return Err(RecordError::invalid(
                path,
                "channels",
                "the channels hold no samples: a shot record needs at least one",
            ));
        }
        // a shot's record holds its trigger or starts after it (a negative index: exports
        // without a pre-trigger buffer); one that ends before it holds nothing of the shot.
        // An unimported export (kind "other") keeps the index its DAQ wrote, as found.
        let trig = self.trigger_sample();
        if self.shot_kind() != ShotKind::Other && trig >= n as i64 {
            return Err(RecordError::invalid(
                path,
                "metadata key \"trigger_sample\"",
                format!(
                    "{trig} lies beyond the record's {n} samples: the record ends before its trigger; set the trigger's index (blastlab import --set trigger_sample=N)"
                ),
            ));
        }
        for (i, c) in self.channels.iter().enumerate() {
            if c.name.is_empty() || c.name.contains([',', '/', '\n']) || c.name.trim() != c.name {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {}", i + 1),
                    format!(
                        "channel name {:?} must be non-empty, without ',', '/' or surrounding spaces",
                        c.name
                    ),
                ));
            }
            if self.channels[..i].iter().any(|o| o.name == c.name) {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {:?}", c.name),
                    "duplicate channel name",
                ));
            }
            if c.samples.len() != n {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {:?}", c.name),
                    format!(
                        "has {} samples but channel {:?} has {n}; all channels must have the same length",
                        c.samples.len(),
                        self.channels[0].name
                    ),
                ));
            }
            // branch-free pass first (vectorises); find the sample only when one is bad
            let all_finite = all_finite(&c.samples);
            if let Some(j) = (!all_finite)
                .then(|| c.samples.iter().position(|s| !s.is_finite()))
                .flatten()
            {
                return Err(RecordError::invalid(
                    path,
                    format!("channel {:?}, sample {j}", c.name),
                    format!("sample is {}; expected a finite voltage", c.samples[j]),
                ));
            }
        }
        Ok(())
    }
}

/// Whether every sample is finite: the largest magnitude's bits below the exponent's all
/// ones (inf and NaN have them), a max over u32 that vectorises, over both cores for long
/// channels.
fn all_finite(x: &[f32]) -> bool {
    use rayon::prelude::*;
    let block = |b: &[f32]| {
        b.iter()
            .map(|s| s.to_bits() & 0x7fff_ffff)
            .max()
            .unwrap_or(0)
            < 0x7f80_0000
    };
    if x.len() < 1 << 18 {
        block(x)
    } else {
        x.par_chunks(1 << 16).all(block)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The specimen's keys read as their types: numbers from integers, floats or numeric
    /// text; residual strains as a list, or the text back when it is not one.
    #[test]
    fn specimen_metadata_reads_typed() {
        let mut m = Meta::new();
        m.set(specimen_keys::MATERIAL, "cement-384");
        m.set(specimen_keys::LENGTH_MM, 102_i64);
        m.set(specimen_keys::DIAMETER_MM, "44.5");
        m.set(specimen_keys::RESIDUAL_STRAIN, "0.5, 0.25,0");
        let sp = m.specimen();
        assert_eq!(sp.material().as_deref(), Some("cement-384"));
        assert_eq!(
            (sp.length_mm(), sp.diameter_mm()),
            (Some(102.0), Some(44.5))
        );
        assert_eq!(sp.mark_spacing_mm(), None);
        assert_eq!(sp.residual_strain(), Some(Ok(vec![0.5, 0.25, 0.0])));
        m.set(specimen_keys::RESIDUAL_STRAIN, "0.5;0.25");
        assert_eq!(
            m.specimen().residual_strain(),
            Some(Err(NotStrains("0.5;0.25".into())))
        );
        m.set(specimen_keys::LENGTH_MM, "long");
        assert_eq!(m.specimen().length_mm(), None);
    }

    fn rec() -> Record {
        let mut meta = Meta::new();
        meta.set("shot_id", "S1");
        meta.set("kind", "direct");
        meta.set("sample_rate_hz", 625000i64);
        Record {
            meta,
            channels: vec![
                Channel::new("P1", vec![0.0, 1.0]),
                Channel::new("SG1", vec![2.0, 4.0]),
            ],
        }
    }

    #[test]
    fn meta_value_typing() {
        assert_eq!(MetaValue::from_text("625000"), MetaValue::Int(625000));
        assert_eq!(MetaValue::from_text("-4340"), MetaValue::Int(-4340));
        assert_eq!(MetaValue::from_text("007"), MetaValue::Text("007".into()));
        assert_eq!(MetaValue::from_text("1.0e5"), MetaValue::Float(1e5));
        assert_eq!(MetaValue::from_text("inf"), MetaValue::Text("inf".into()));
        assert_eq!(MetaValue::from_text("NaN"), MetaValue::Text("NaN".into()));
        assert_eq!(
            MetaValue::from_text("0.1,0.2"),
            MetaValue::Text("0.1,0.2".into())
        );
        assert_eq!(
            MetaValue::from_text("2026-12-13"),
            MetaValue::Text("2026-12-13".into())
        );
    }

    #[test]
    fn kinds_from_names() {
        assert_eq!(ChannelKind::from_name("P2"), ChannelKind::Pressure);
        assert_eq!(ChannelKind::from_name("SG4"), ChannelKind::Strain);
        assert_eq!(ChannelKind::from_name("Pitot"), ChannelKind::Other);
        assert_eq!(ChannelKind::from_name("SG"), ChannelKind::Other);
    }

    #[test]
    fn validation_catches_model_breaks() {
        let p = Path::new("x.csv");
        assert!(rec().validate(p).is_ok());
        let mut r = rec();
        r.channels[1].samples.pop();
        let e = r.validate(p).unwrap_err().to_string();
        assert!(e.contains("\"SG1\"") && e.contains("same length"), "{e}");
        let mut r = rec();
        r.channels[1].name = "P1".into();
        assert!(r.validate(p).unwrap_err().to_string().contains("duplicate"));
        let mut r = rec();
        r.channels[0].samples[1] = f32::NAN;
        let e = r.validate(p).unwrap_err().to_string();
        assert!(e.contains("sample 1") && e.contains("NaN"), "{e}");
        let mut r = rec();
        r.meta.remove("shot_id");
        assert!(r.validate(p).unwrap_err().to_string().contains("shot_id"));
        let mut r = rec();
        r.meta.set("kind", "explosive");
        assert!(r.validate(p).unwrap_err().to_string().contains("explosive"));
        let mut r = rec();
        r.meta.set("sample_rate_hz", -1i64);
        assert!(r.validate(p).is_err());
    }

    #[test]
    fn stats_and_time() {
        let mut r = rec();
        r.meta.set("trigger_sample", 1i64);
        let s = r.channels[1].stats();
        assert_eq!((s.min, s.max, s.mean), (2.0, 4.0, 3.0));
        assert_eq!(r.time_of(0), -1.0 / 625000.0);
        assert_eq!(r.time_of(1), 0.0);
        assert_eq!(r.duration_s(), 2.0 / 625000.0);
    }
}
