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
    /// Files of the folder that are not records, and why.
    pub skipped: Vec<(PathBuf, String)>,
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
    file: String,
    #[serde(default)]
    meta: toml::Table,
}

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
            let p = dir.join(&e.file);
            let canon = p.canonicalize().map_err(unreadable(path, || {
                format!("record[{k}] file {:?}", e.file)
            }))?;
            if !canon.starts_with(&root) {
                return Err(bad(format!(
                    "record[{k}] file {:?} lies outside the campaign folder",
                    e.file
                )));
            }
            if !seen.insert(canon.clone()) {
                return Err(bad(format!(
                    "record[{k}] file {:?} is listed twice",
                    e.file
                )));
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
                    let status = rest.strip_suffix(".status").filter(|c| !c.is_empty());
                    if status.is_none() {
                        return Err(bad(format!(
                            "record[{k}] meta {key}: a manifest sets channel.NAME.status only"
                        )));
                    }
                    if crate::dsp::health::Status::parse(&mv.to_string()).is_none() {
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
            match self
                .files
                .iter_mut()
                .find(|(f, _)| f.canonicalize().ok().as_ref() == Some(&canon))
            {
                Some(entry) => entry.1 = sets,
                None => self.files.push((p, sets)),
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
}

/// A record of the campaign: its identity and header, and its samples once read.
pub(super) struct Input {
    pub(super) path: PathBuf,
    pub(super) sets: Vec<(String, MetaValue)>,
    pub(super) info: InputFile,
    /// [`crate::reduce::stored::record_key`].
    pub(super) record_key: String,
    /// The record's metadata (after the manifest's), without samples.
    pub(super) header: Record,
    /// The record as read; None while only its kept header was needed.
    pub(super) record: Option<Record>,
}

impl Input {
    /// The record with its samples: as read, or read now.
    pub(super) fn record(&self) -> Result<std::borrow::Cow<'_, Record>, CampaignError> {
        match &self.record {
            Some(r) => Ok(std::borrow::Cow::Borrowed(r)),
            None => Ok(std::borrow::Cow::Owned(
                read_with(&self.path, &self.sets)?.1,
            )),
        }
    }
}

pub(super) fn read_with(
    path: &Path,
    sets: &[(String, MetaValue)],
) -> Result<(Layout, Record), CampaignError> {
    let loaded = read_record(path)?;
    let mut record = loaded.record;
    for (k, v) in sets {
        // channel.NAME.status (checked where the manifest was read) goes on the channel
        if let Some(name) = k
            .strip_prefix("channel.")
            .and_then(|r| r.strip_suffix(".status"))
        {
            let c = record.channel_mut(name).ok_or_else(|| {
                RecordError::invalid(
                    path,
                    format!("the manifest's {k}"),
                    format!("the record has no channel {name:?}"),
                )
            })?;
            c.extra.set("status", v.clone());
            continue;
        }
        record.meta.set(k.clone(), v.clone());
    }
    // a manifest's overrides are held to the rules of the record's own metadata
    if !sets.is_empty() {
        record.validate_meta(path)?;
    }
    Ok((loaded.layout, record))
}

/// A record's identity and header: kept ones from `kept` (the record is then not read), else
/// the record read and its header kept.
pub(super) fn load_input(
    path: &Path,
    sets: &[(String, MetaValue)],
    kept: &crate::compare::RunCacheRef,
) -> Result<Input, CampaignError> {
    use crate::reduce::stored;
    let sha256 = crate::provenance::sha256_file(path).map_err(|source| CampaignError::Hash {
        path: path.to_path_buf(),
        source,
    })?;
    let file = path.display().to_string();
    let record_key = stored::record_key_of(path, &sha256, sets);
    let header = kept
        .0
        .as_ref()
        .and_then(|k| k.get(&record_key))
        .and_then(|b| stored::decode_header(&b))
        // a kept header is evidence, not authority: one a fresh read would refuse is not
        // used (the record is read, and refused or kept anew)
        .filter(|(_, meta)| {
            Record {
                meta: meta.clone(),
                channels: Vec::new(),
            }
            .validate_meta(path)
            .is_ok()
        });
    let (layout, meta, record) = match header {
        Some((layout, meta)) => (layout, meta, None),
        None => {
            let (layout, record) = read_with(path, sets)?;
            if let Some(k) = &kept.0 {
                k.put(&record_key, &stored::encode_header(layout, &record.meta));
            }
            (layout, record.meta.clone(), Some(record))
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
    };
    Ok(Input {
        path: path.to_path_buf(),
        sets: sets.to_vec(),
        info,
        record_key,
        header,
        record,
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
