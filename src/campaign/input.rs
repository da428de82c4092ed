//! The records of a campaign: a folder's files found by their content (known non-records
//! and hidden files passed over, the unrecognised listed as skipped), the manifest's added
//! files and metadata overrides, and each record's identity and header (kept between runs,
//! so an unchanged record is not read again).

use super::CampaignError;
use crate::record::{read_record, Layout, MetaValue, Record, RecordError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Extensions of files that are never records.
pub const NOT_RECORDS: &[&str] = &["json", "toml", "md", "svg", "html", "png", "csv.tmp"];
/// The manifest's file name.
pub const MANIFEST: &str = "manifest.toml";

/// The records of a campaign: files, each with its metadata overrides.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CampaignInput {
    /// The folder (for messages and the manifest), when one was given.
    pub folder: Option<PathBuf>,
    pub files: Vec<(PathBuf, Vec<(String, MetaValue)>)>,
    /// Shots a manifest puts together from several files, or whose channels it renames,
    /// by the first file (the one in `files`).
    pub parts: std::collections::BTreeMap<PathBuf, Parts>,
    /// Files of the folder that are not records, and why.
    pub skipped: Vec<(PathBuf, String)>,
}

/// What a manifest's entry adds to its first file: the shot's other files (an
/// oscilloscope's one file a channel, joined by [`crate::record::join::join`]: one rate, one
/// trigger, one length) and the channels' new names (old, new), applied after the join.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Parts {
    pub more: Vec<PathBuf>,
    pub rename: Vec<(String, String)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    #[serde(default)]
    record: Vec<ManifestEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestEntry {
    /// The record's file; or `files`, a shot's files joined into one record.
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    files: Vec<String>,
    /// Channels renamed (old name or label = new name), after the join.
    #[serde(default)]
    rename: toml::Table,
    #[serde(default)]
    meta: toml::Table,
}

/// The channel attributes a manifest may set (`channel.NAME.ATTR`).
pub const MANIFEST_CHANNEL_ATTRS: &[&str] = &["status", "kind", "sensitivity_pa_per_v"];

fn meta_value(v: &toml::Value) -> Option<MetaValue> {
    Some(match v {
        toml::Value::String(s) => MetaValue::from(s.as_str()),
        toml::Value::Integer(i) => MetaValue::from(*i),
        toml::Value::Float(f) => MetaValue::from(*f),
        toml::Value::Boolean(b) => MetaValue::from(if *b { "yes" } else { "no" }),
        toml::Value::Datetime(d) => MetaValue::from(d.to_string().as_str()),
        _ => return None,
    })
}

impl CampaignInput {
    /// Files given one by one.
    pub fn files(paths: &[PathBuf]) -> CampaignInput {
        CampaignInput {
            folder: None,
            files: paths.iter().map(|p| (p.clone(), Vec::new())).collect(),
            parts: Default::default(),
            skipped: Vec::new(),
        }
    }

    /// What a command line names: one folder (discovered), or record files.
    pub fn from_paths(paths: &[PathBuf]) -> Result<CampaignInput, CampaignError> {
        match paths {
            [dir] if dir.is_dir() => CampaignInput::discover(dir),
            _ => Ok(CampaignInput::files(paths)),
        }
    }

    /// Only the files `keep` takes (a watched folder's settled files: [`super::watch`]),
    /// among the records and the skipped alike; a shot of several files only when `keep`
    /// takes every one of them.
    pub fn retain_files(&mut self, keep: impl Fn(&Path) -> bool) {
        let parts = &self.parts;
        self.files.retain(|(p, _)| {
            keep(p) && parts.get(p).is_none_or(|x| x.more.iter().all(|m| keep(m)))
        });
        self.skipped.retain(|(p, _)| keep(p));
        let kept: BTreeSet<PathBuf> = self.files.iter().map(|(p, _)| p.clone()).collect();
        self.parts.retain(|p, _| kept.contains(p));
    }

    /// Every record in `dir` (by content) and its manifest, if any.
    pub fn discover(dir: &Path) -> Result<CampaignInput, CampaignError> {
        let folder_err = |source| CampaignError::Folder {
            path: dir.to_path_buf(),
            source,
        };
        let entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(folder_err)?
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .collect();
        let mut input = CampaignInput {
            folder: Some(dir.to_path_buf()),
            ..Default::default()
        };
        // records are regular files (a link to one is taken: a lab links its shots into a
        // campaign's folder); subfolders are not walked, and a FIFO, device, socket or
        // dangling link is skipped with a note before anything opens it (issue 31 case 2)
        let mut names = Vec::new();
        for p in entries {
            let hidden = p
                .file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'));
            if p.is_file() {
                names.push(p);
            } else if !p.is_dir() && !hidden {
                input.skipped.push((
                    p,
                    "not a regular file (a FIFO, device, socket or dangling link)".into(),
                ));
            }
        }
        names.sort();
        input.skipped.sort();
        for p in names {
            let name = p
                .file_name()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default();
            let ext = p
                .extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            if name.starts_with('.') || NOT_RECORDS.contains(&ext.as_str()) {
                continue;
            }
            match crate::record::detect_layout(&p) {
                Ok(_) => input.files.push((p, Vec::new())),
                Err(RecordError::UnknownLayout { found, .. }) => input
                    .skipped
                    .push((p, format!("not a shot record: {found}"))),
                Err(e) => input.skipped.push((p, format!("cannot be read: {e}"))),
            }
        }
        let mpath = dir.join(MANIFEST);
        if mpath.is_file() {
            input.apply_manifest(&mpath, dir)?;
        } else if mpath.symlink_metadata().is_ok() {
            return Err(CampaignError::Manifest {
                path: mpath,
                source: "is not a regular file (a folder, a device or a dangling link): the manifest must be a TOML file".into(),
            });
        }
        Ok(input)
    }

    fn apply_manifest(&mut self, path: &Path, dir: &Path) -> Result<(), CampaignError> {
        let bad = |problem: String| CampaignError::Manifest {
            path: path.to_path_buf(),
            source: problem.into(),
        };
        // the place is put in words only when a file cannot be read
        fn unreadable<'a>(
            path: &'a Path,
            what: impl FnOnce() -> String + 'a,
        ) -> impl FnOnce(std::io::Error) -> CampaignError + 'a {
            move |source| CampaignError::ManifestFile {
                path: path.to_path_buf(),
                what: what(),
                source,
            }
        }
        let text = crate::io::read_text(path).map_err(unreadable(path, || "cannot read".into()))?;
        let m: Manifest = toml::from_str(&text).map_err(|e| CampaignError::Manifest {
            path: path.to_path_buf(),
            source: e.into(),
        })?;
        let root = dir
            .canonicalize()
            .map_err(unreadable(path, || dir.display().to_string()))?;
        let mut seen = BTreeSet::new();
        for (k, e) in m.record.iter().enumerate() {
            let names: Vec<&String> = match (&e.file, e.files.as_slice()) {
                (Some(f), []) => vec![f],
                (None, [_, ..]) => e.files.iter().collect(),
                (Some(_), [_, ..]) => {
                    return Err(bad(format!(
                        "record[{k}]: give `file` (one record) or `files` (a shot's files joined), not both"
                    )))
                }
                (None, []) => {
                    return Err(bad(format!(
                        "record[{k}]: no `file` (or `files`, a shot's files joined into one record)"
                    )))
                }
            };
            let mut canons = Vec::new();
            for name in &names {
                let p = dir.join(name);
                let canon = p
                    .canonicalize()
                    .map_err(unreadable(path, || format!("record[{k}] file {name:?}")))?;
                if !canon.starts_with(&root) {
                    return Err(bad(format!(
                        "record[{k}] file {name:?} lies outside the campaign folder"
                    )));
                }
                if !seen.insert(canon.clone()) {
                    return Err(bad(format!("record[{k}] file {name:?} is listed twice")));
                }
                canons.push((p, canon));
            }
            let mut rename = Vec::new();
            for (old, new) in &e.rename {
                let new = new.as_str().ok_or_else(|| {
                    bad(format!(
                        "record[{k}] rename {old:?}: expected the new name as a string"
                    ))
                })?;
                rename.push((old.clone(), new.to_string()));
            }
            let mut sets = Vec::new();
            for (key, v) in &e.meta {
                let mv = meta_value(v).ok_or_else(|| {
                    bad(format!(
                        "record[{k}] meta {key}: expected a string, number or date"
                    ))
                })?;
                // a channel's status (README, docs/REDUCTION.md): the one channel attribute a
                // manifest sets, checked here and set on the channel when the record is read
                if let Some(rest) = key.strip_prefix("channel.") {
                    let attr = rest
                        .rsplit_once('.')
                        .filter(|(c, a)| !c.is_empty() && MANIFEST_CHANNEL_ATTRS.contains(a))
                        .map(|(_, a)| a);
                    let Some(attr) = attr else {
                        return Err(bad(format!(
                            "record[{k}] meta {key}: a manifest sets channel.NAME.ATTR for ATTR one of {}",
                            MANIFEST_CHANNEL_ATTRS.join(", ")
                        )));
                    };
                    if attr == "status"
                        && crate::dsp::health::Status::parse(&mv.to_string()).is_none()
                    {
                        return Err(bad(format!(
                            "record[{k}] meta {key} = {mv}: expected one of ok, dead, disconnected, drop, inverted"
                        )));
                    }
                }
                sets.push((key.clone(), mv));
            }
            // the overrides are held to the record model's rules here, where they are
            // written: on a header the rules admit, with the manifest's values on top
            let mut probe = Record::default();
            probe.meta.set("shot_id", "probe");
            probe.meta.set("kind", "foam");
            probe.meta.set("sample_rate_hz", 1.0);
            for (key, v) in sets.iter().filter(|(key, _)| !key.starts_with("channel.")) {
                probe.meta.set(key.clone(), v.clone());
            }
            match probe.validate_meta(path) {
                Err(RecordError::Invalid { place, problem, .. }) => {
                    return Err(bad(format!(
                        "record[{k}] ({:?}): {place}: {problem}",
                        e.file
                    )));
                }
                Err(RecordError::Name { place, source, .. }) => {
                    return Err(bad(format!(
                        "record[{k}] ({:?}): {place}: {source}",
                        e.file
                    )));
                }
                Err(other) => return Err(other.into()),
                Ok(()) => {}
            }
            // the shot's other files are not records of their own
            let (p, canon) = canons.remove(0);
            let others: Vec<&PathBuf> = canons.iter().map(|(_, c)| c).collect();
            self.files
                .retain(|(f, _)| !f.canonicalize().is_ok_and(|c| others.contains(&&c)));
            let first = match self
                .files
                .iter_mut()
                .find(|(f, _)| f.canonicalize().ok().as_ref() == Some(&canon))
            {
                Some(entry) => {
                    entry.1 = sets;
                    entry.0.clone()
                }
                None => {
                    self.files.push((p.clone(), sets));
                    p
                }
            };
            if !canons.is_empty() || !rename.is_empty() {
                self.parts.insert(
                    first,
                    Parts {
                        more: canons.into_iter().map(|(p, _)| p).collect(),
                        rename,
                    },
                );
            }
        }
        Ok(())
    }
}

/// A record of the campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputFile {
    pub file: String,
    pub sha256: String,
    pub layout: &'static str,
    pub shot_id: String,
    pub kind: String,
    /// Metadata keys the manifest set.
    pub overridden: Vec<String>,
    /// The shot's other files, joined to this one by the manifest.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub joined: Vec<String>,
}

/// A record of the campaign: its identity and header, and its samples once read.
pub(super) struct Input {
    pub(super) path: PathBuf,
    pub(super) sets: Vec<(String, MetaValue)>,
    pub(super) info: InputFile,
    /// [`crate::reduce::store::record_key`].
    pub(super) record_key: String,
    /// The record's metadata (after the manifest's), without samples.
    pub(super) header: Record,
    /// The record as read; None while only its kept header was needed.
    pub(super) record: Option<Record>,
    /// The manifest's other files and renames for it.
    pub(super) parts: Option<Parts>,
    /// A pressure-only shot (pressures, no gauges): reduced for its pressures, never a
    /// calibration's shot.
    pub(super) pressure_only: bool,
}

impl Input {
    /// The record with its samples: as read, or read now.
    pub(super) fn record(&self) -> Result<std::borrow::Cow<'_, Record>, CampaignError> {
        match &self.record {
            Some(r) => Ok(std::borrow::Cow::Borrowed(r)),
            None => Ok(std::borrow::Cow::Owned(
                read_with(&self.path, &self.sets, self.parts.as_ref())?.1,
            )),
        }
    }
}

/// The SHA-256 a campaign knows a record by: its file's, or for a shot a manifest puts
/// together ([`Parts`]) the digest of its files' digests in order and its renames.
pub fn shot_sha256(path: &Path, parts: Option<&Parts>) -> std::io::Result<String> {
    let first = crate::provenance::sha256_file(path)?;
    let Some(parts) = parts else {
        return Ok(first);
    };
    let mut text = format!("shot of files\n{first}\n");
    for p in &parts.more {
        text += &crate::provenance::sha256_file(p)?;
        text.push('\n');
    }
    for (old, new) in &parts.rename {
        text += &format!("{old:?} -> {new:?}\n");
    }
    Ok(crate::provenance::hex(&crate::provenance::sha256(
        text.as_bytes(),
    )))
}

/// The record at `path` with the manifest's additions: its other files joined, its channels
/// renamed, then its metadata and channel attributes set (held to the record model's rules).
pub(super) fn read_with(
    path: &Path,
    sets: &[(String, MetaValue)],
    parts: Option<&Parts>,
) -> Result<(Layout, Record), CampaignError> {
    let loaded = read_record(path)?;
    let mut record = loaded.record;
    if let Some(parts) = parts {
        if !parts.more.is_empty() {
            let mut all = vec![(path.to_path_buf(), record)];
            for p in &parts.more {
                all.push((p.clone(), read_record(p)?.record));
            }
            record = crate::record::join::join(all)?.0;
        }
        for (old, new) in &parts.rename {
            record.rename_channel(old, new, path, &format!("the manifest's rename {old:?}"))?;
        }
    }
    for (k, v) in sets {
        // channel.NAME.ATTR (checked where the manifest was read) goes on the channel
        if let Some((name, attr)) = k.strip_prefix("channel.").and_then(|r| r.rsplit_once('.')) {
            let place = format!("the manifest's {k}");
            let c = record.channel_mut(name).ok_or_else(|| {
                RecordError::invalid(path, &place, format!("the record has no channel {name:?}"))
            })?;
            if attr == "status" {
                c.extra.set("status", v.clone());
            } else {
                c.set_attr(attr, v.clone(), path, &place)?;
            }
            continue;
        }
        record.meta.set(k.clone(), v.clone());
    }
    // a manifest's overrides are held to the rules of the record's own metadata
    if !sets.is_empty() || parts.is_some() {
        record.validate(path)?;
    }
    Ok((loaded.layout, record))
}

/// A record's identity and header: kept ones from `kept` (the record is then not read), else
/// the record read and its header kept.
pub(super) fn load_input(
    path: &Path,
    sets: &[(String, MetaValue)],
    parts: Option<&Parts>,
    kept: &crate::compare::RunCacheRef,
) -> Result<Input, CampaignError> {
    use crate::reduce::store;
    let sha256 = shot_sha256(path, parts).map_err(|source| CampaignError::Hash {
        path: path.to_path_buf(),
        source,
    })?;
    let file = path.display().to_string();
    let record_key = store::record_key_of(path, &sha256, sets);
    let header = kept
        .0
        .as_ref()
        .and_then(|k| k.get(&record_key))
        .and_then(|b| store::decode_header(&b))
        // a kept header is evidence, not authority: one a fresh read would refuse is not
        // used (the record is read, and refused or kept anew)
        .filter(|(_, meta, _)| {
            Record {
                meta: meta.clone(),
                channels: Vec::new(),
            }
            .validate_meta(path)
            .is_ok()
        });
    let (layout, meta, pressure_only, record) = match header {
        Some((layout, meta, pressure_only)) => (layout, meta, pressure_only, None),
        None => {
            let (layout, record) = read_with(path, sets, parts)?;
            let pressure_only = crate::reduce::pressure::is_pressure_only(&record);
            if let Some(k) = &kept.0 {
                k.put(
                    &record_key,
                    &store::encode_header(layout, &record.meta, pressure_only),
                );
            }
            (layout, record.meta.clone(), pressure_only, Some(record))
        }
    };
    let header = Record {
        meta,
        channels: Vec::new(),
    };
    let info = InputFile {
        file,
        sha256,
        layout: match layout {
            Layout::Csv => "csv",
            Layout::Hdf5 => "h5",
            Layout::Mcap => "mcap",
            Layout::Foreign => "foreign",
            Layout::Tdms => "tdms",
            Layout::Mat => "mat",
            Layout::Sheet => "sheet",
        },
        shot_id: header.shot_id(),
        kind: header.kind(),
        overridden: sets.iter().map(|s| s.0.clone()).collect(),
        joined: parts
            .map(|p| p.more.iter().map(|f| f.display().to_string()).collect())
            .unwrap_or_default(),
    };
    Ok(Input {
        path: path.to_path_buf(),
        sets: sets.to_vec(),
        info,
        record_key,
        header,
        record,
        parts: parts.cloned(),
        pressure_only,
    })
}

/// Two records of one shot are refused, naming both.
pub(super) fn refuse_duplicates(loaded: &[Input]) -> Result<(), CampaignError> {
    for (i, a) in loaded.iter().enumerate() {
        let a = &a.info;
        if let Some(b) = loaded[..i]
            .iter()
            .map(|b| &b.info)
            .find(|b| b.shot_id == a.shot_id && !a.shot_id.is_empty())
        {
            return Err(CampaignError::Duplicate {
                shot: a.shot_id.clone(),
                a: b.file.clone(),
                b: a.file.clone(),
            });
        }
    }
    Ok(())
}

/// The files passed over, and why: those no layout recognised, and the records of shots
/// that are not blast shots.
pub(super) fn skipped(input: &CampaignInput, loaded: &[Input]) -> Vec<(String, String)> {
    let mut skipped: Vec<(String, String)> = input
        .skipped
        .iter()
        .map(|(p, w)| (p.display().to_string(), w.clone()))
        .collect();
    for i in loaded {
        if !i.header.shot_kind().is_blast() {
            skipped.push((
                i.info.file.clone(),
                format!("kind {:?}: not a blast shot", i.header.kind()),
            ));
        }
    }
    skipped
}
