//! What an import changes in a record: channels renamed and metadata set, as the user gave
//! them (`blastlab import --rename OLD=NEW --set key=value`). The rules live here, so any
//! front end edits a record the same way:
//! - a rename's old name may be a channel's label as the export wrote it, commas and all
//!   (`P1, face=P1`: a piece without `=` belongs to the next);
//! - `sample_rate_hz` and `trigger_sample` are the reader's (hints it reads the export with,
//!   over what the export says), as is a column's unit (`channel.NAME.unit`: the reader
//!   converts it to SI before it checks it); all but the rate are also set as written;
//! - `channel.NAME.ATTR=value` sets a channel's attribute after the renames (so NAME is the
//!   new name); any other key is the record's metadata, its value typed from its text.

#![warn(missing_docs)]

use super::{ImportHints, MetaValue, Record, RecordError};
use std::path::Path;

/// An edit that cannot be made as given: always the user's input (exit code 2), except a
/// record's own refusal, which answers for itself.
#[derive(Debug, thiserror::Error)]
pub enum EditError {
    /// A `--rename` or `--set` that is not `KEY=VALUE`.
    #[error("--{flag} {arg:?}: expected KEY=VALUE")]
    NotPair {
        /// The flag, `rename` or `set`.
        flag: &'static str,
        /// The argument as given.
        arg: String,
    },
    /// A `trigger_sample` that is not a sample index.
    #[error("--set {arg:?}: trigger_sample must be an integer sample index")]
    TriggerSample {
        /// The argument as given.
        arg: String,
    },
    /// A `channel.` key that is not `channel.NAME.ATTR`.
    #[error("--set {key}: expected channel.NAME.ATTR=value")]
    ChannelKey {
        /// The key as given.
        key: String,
    },
    /// A channel attribute set on a channel the record does not have.
    #[error("--set {key}: no channel {name:?} (after renames)")]
    NoChannel {
        /// The key as given.
        key: String,
        /// The channel it names.
        name: String,
    },
    /// A `--resample` rate or a `sample_rate_hz` that is not a frequency.
    #[error(transparent)]
    Quantity(#[from] crate::units::UnitError),
    /// The record's own refusal of an edit.
    #[error(transparent)]
    Record(#[from] RecordError),
}

impl crate::error::Blame for EditError {
    fn is_bad_input(&self) -> bool {
        match self {
            EditError::Record(r) => r.is_bad_input(),
            _ => true,
        }
    }
}

/// The renames and settings of one import, in the order given.
#[derive(Debug, Clone, Default)]
pub struct Edits {
    /// (old name or label, new name).
    pub renames: Vec<(String, String)>,
    /// (key, value as text).
    pub sets: Vec<(String, String)>,
    /// What the reader is to take from the settings (rate, trigger, columns' units) and the
    /// resampling asked for.
    pub hints: ImportHints,
}

impl Edits {
    /// The edits from the user's `--rename` values (each `OLD=NEW[,OLD=NEW...]`), `--set`
    /// values (`key=value`) and `--resample` rate, checked as far as they can be before a
    /// record is read.
    pub fn parse(
        renames: &[String],
        sets: &[String],
        resample: Option<&str>,
    ) -> Result<Edits, EditError> {
        let mut e = Edits::default();
        for s in sets {
            let (k, v) = split_pair(s, "set")?;
            match k {
                "sample_rate_hz" => {
                    e.hints.sample_rate_hz =
                        Some(crate::units::parse_quantity(v, crate::units::FREQUENCY)?)
                }
                "trigger_sample" => {
                    e.hints.trigger_sample = Some(
                        v.parse()
                            .map_err(|_| EditError::TriggerSample { arg: s.clone() })?,
                    )
                }
                _ => {
                    // a column's unit is the reader's to know before it checks the unit
                    if let Some(name) = k
                        .strip_prefix("channel.")
                        .and_then(|r| r.strip_suffix(".unit"))
                    {
                        e.hints.units.push((name.to_string(), v.to_string()));
                    }
                }
            }
            e.sets.push((k.to_string(), v.to_string()));
        }
        if let Some(r) = resample {
            e.hints.resample_hz = Some(crate::units::parse_quantity(r, crate::units::FREQUENCY)?);
        }
        for r in renames.iter().flat_map(|r| rename_pairs(r)) {
            let (old, new) = split_pair(&r, "rename")?;
            e.renames.push((old.to_string(), new.to_string()));
        }
        Ok(e)
    }

    /// Apply the renames, then the settings, to `record` (read from `input`, which errors
    /// name). The rate was the reader's hint (in SI) and is not set again; every other key,
    /// `trigger_sample` included, is also written to the record's metadata as given.
    pub fn apply(&self, record: &mut Record, input: &Path) -> Result<(), EditError> {
        for (old, new) in &self.renames {
            record.rename_channel(old, new, input, &format!("--rename {old}={new}"))?;
        }
        for (k, v) in &self.sets {
            let value = MetaValue::from_text(v);
            if let Some(rest) = k.strip_prefix("channel.") {
                let (name, attr) = rest
                    .rsplit_once('.')
                    .ok_or_else(|| EditError::ChannelKey { key: k.clone() })?;
                let place = format!("--set {k}");
                let ch = record
                    .channel_mut(name)
                    .ok_or_else(|| EditError::NoChannel {
                        key: k.clone(),
                        name: name.to_string(),
                    })?;
                ch.set_attr(attr, value, input, &place)?;
            } else if k == "sample_rate_hz" {
                // already applied as a hint, in SI
            } else {
                record.meta.set(k.clone(), value);
            }
        }
        Ok(())
    }
}

fn split_pair<'a>(arg: &'a str, flag: &'static str) -> Result<(&'a str, &'a str), EditError> {
    arg.split_once('=')
        .map(|(k, v)| (k.trim(), v.trim()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| EditError::NotPair {
            flag,
            arg: arg.to_string(),
        })
}

/// `A1=P1,A2=P2` as its pairs; a comma inside an old name (a label such as `P1, face`) stays
/// in it: a piece without `=` belongs to the next.
fn rename_pairs(arg: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut pending = String::new();
    for piece in arg.split(',') {
        if !pending.is_empty() {
            pending.push(',');
        }
        pending.push_str(piece);
        if piece.contains('=') {
            out.push(std::mem::take(&mut pending));
        }
    }
    if !pending.is_empty() {
        out.push(pending);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_label_with_commas_is_one_old_name() {
        assert_eq!(
            rename_pairs("P1, face=P1,A2=P2"),
            vec!["P1, face=P1".to_string(), "A2=P2".to_string()]
        );
        let e = Edits::parse(&["P1, face=P1,A2=P2".into()], &[], None).unwrap();
        assert_eq!(
            e.renames,
            vec![("P1, face".into(), "P1".into()), ("A2".into(), "P2".into())]
        );
    }

    #[test]
    fn the_readers_settings_become_hints_in_si() {
        let sets = [
            "sample_rate_hz=1.25MHz".to_string(),
            "trigger_sample=120".into(),
            "channel.A1.unit=kPa".into(),
            "rod_id=R1".into(),
        ];
        let e = Edits::parse(&[], &sets, Some("1MHz")).unwrap();
        assert_eq!(e.hints.sample_rate_hz, Some(1.25e6));
        assert_eq!(e.hints.trigger_sample, Some(120));
        assert_eq!(e.hints.resample_hz, Some(1e6));
        assert_eq!(e.hints.units, vec![("A1".to_string(), "kPa".to_string())]);
        assert_eq!(e.sets.len(), 4);
        let bad = Edits::parse(&[], &["trigger_sample=1.5".into()], None).unwrap_err();
        assert_eq!(
            bad.to_string(),
            "--set \"trigger_sample=1.5\": trigger_sample must be an integer sample index"
        );
        let bad = Edits::parse(&["A1".into()], &[], None).unwrap_err();
        assert_eq!(bad.to_string(), "--rename \"A1\": expected KEY=VALUE");
    }
}
