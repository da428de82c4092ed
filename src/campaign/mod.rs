//! A folder of shots (seed Sec 5.4): records found by their content, the rod calibrated on
//! the campaign's direct shots (or the store, or a given factor), every foam shot reduced
//! ([`crate::reduce`]), the foam shots grouped by material and blast and ordered by length,
//! and the critical length L_cr and the threshold length L_th bracketed by each group,
//! beside the models' L_cr.
//!
//! Choices, stated:
//! - every file of the folder is looked at except known non-records (`.json`, `.toml`,
//!   `.md`, `.svg`, `.html`, `.png`, hidden files); a file no layout recognises is listed as
//!   skipped, a file recognised but broken is an error (bad data must not vanish quietly);
//! - an optional `manifest.toml` adds files (inside the folder only) and overrides
//!   metadata: `[[record]] file = "F1.h5"` with `meta = { "specimen.length_mm" = 200 }`;
//!   the records on disk are never modified;
//! - direct shots calibrate their rod against P2 ([`crate::calibration::fit::fit_rod`]);
//!   a campaign without direct shots takes each shot's calibration from the store;
//!   `--factor` or `--calibration` override both;
//! - a group holds the foam shots of one material whose applied peaks lie within
//!   `blast_tolerance` (15%) of the group's lowest; L_cr lies between the longest enhanced
//!   specimen and the shortest that is not (Sec 5.4.1), L_th between the longest whose
//!   transmitted peak exceeds the applied peak and the shortest that does not;
//! - the models' L_cr for a group are computed on the blast of its shot with the median
//!   applied peak: the RPPL's in closed form (Eq 3.11, 6.3), the finite volumes' by
//!   bisection on length between an enhanced and a not enhanced length. With a fixed
//!   `--cells N` (the seed's 100 with `--cells 100`) one bisection to 2% at N cells; with
//!   `--cells auto` (the default) bisections refined by doubling from half the cells the
//!   shot's own comparison chose until the L_cr moves by at most [`LCR_TOLERANCE`] (2%),
//!   each to a quarter of that. The cells stay the same at every length of a bisection, as
//!   in the shot's sweep.

use crate::analysis::pulse::{bracket, load_after_rise, transmitted_pulse, Bracket};
use crate::calibration::choose::CalibrationChoice;
use crate::calibration::fit::{fit_rod, CalibrationError, DirectShot, RodFit};
use crate::compare::ModelSettings;
use crate::physics::fv::Foam;
use crate::physics::load::Load;
use crate::record::{read_record, Layout, MetaValue, Record, RecordError, ShotKind};
use crate::reduce::{ReduceError, ReduceSettings, ShotReduction, Window};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Extensions of files that are never records.
pub const NOT_RECORDS: &[&str] = &["json", "toml", "md", "svg", "html", "png", "csv.tmp"];
/// The manifest's file name.
pub const MANIFEST: &str = "manifest.toml";

/// Why a campaign cannot run.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{path}: cannot read the folder: {source}")]
    Folder {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Record(#[from] RecordError),
    #[error("{path}: {problem}")]
    Manifest { path: PathBuf, problem: String },
    #[error("calibrating rod {rod}: {source}")]
    Calibration {
        rod: String,
        #[source]
        source: Box<CalibrationError>,
    },
    #[error("{file}: {source}")]
    Shot {
        file: String,
        #[source]
        source: ReduceError,
    },
    #[error("{0}: no shot records found (blastlab CSV, HDF5, MCAP or a DAQ text export)")]
    Empty(String),
    #[error("the same shot {shot} is in {a} and {b}")]
    Duplicate { shot: String, a: String, b: String },
    #[error("{path}: cannot hash: {source}")]
    Hash {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("finite volumes for {material}: {problem}")]
    Model { material: String, problem: String },
}

impl crate::error::Blame for CampaignError {
    fn is_bad_input(&self) -> bool {
        match self {
            CampaignError::Record(r) => r.is_bad_input(),
            CampaignError::Shot { source, .. } => source.is_bad_input(),
            CampaignError::Model { .. } => false,
            _ => true,
        }
    }
}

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
                Err(e) => return Err(e.into()),
            }
        }
        let mpath = dir.join(MANIFEST);
        if mpath.is_file() {
            input.apply_manifest(&mpath, dir)?;
        } else if mpath.symlink_metadata().is_ok() {
            return Err(CampaignError::Manifest {
                path: mpath,
                problem: "is not a regular file (a folder, a device or a dangling link): the manifest must be a TOML file".into(),
            });
        }
        Ok(input)
    }

    fn apply_manifest(&mut self, path: &Path, dir: &Path) -> Result<(), CampaignError> {
        let bad = |problem: String| CampaignError::Manifest {
            path: path.to_path_buf(),
            problem,
        };
        let text = crate::io::read_text(path).map_err(|e| bad(format!("cannot read: {e}")))?;
        let m: Manifest = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
        let root = dir
            .canonicalize()
            .map_err(|e| bad(format!("{}: {e}", dir.display())))?;
        let mut seen = BTreeSet::new();
        for (k, e) in m.record.iter().enumerate() {
            let p = dir.join(&e.file);
            let canon = p
                .canonicalize()
                .map_err(|err| bad(format!("record[{k}] file {:?}: {err}", e.file)))?;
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
                sets.push((key.clone(), mv));
            }
            // the overrides are held to the record model's rules here, where they are
            // written: on a header the rules admit, with the manifest's values on top
            let mut probe = Record::default();
            probe.meta.set("shot_id", "probe");
            probe.meta.set("kind", "foam");
            probe.meta.set("sample_rate_hz", 1.0);
            for (key, v) in &sets {
                probe.meta.set(key.clone(), v.clone());
            }
            if let Err(RecordError::Invalid { place, problem, .. }) = probe.validate_meta(path) {
                return Err(bad(format!(
                    "record[{k}] ({:?}): {place}: {problem}",
                    e.file
                )));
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

/// How the campaign calibrates.
#[derive(Debug, Clone, PartialEq)]
pub enum CampaignCalibration {
    /// On the campaign's direct shots; without any, from the store folder.
    Auto { store: PathBuf },
    /// One choice for every shot (`--factor`, `--calibration`).
    Given(CalibrationChoice),
}

#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSettings {
    pub calibration: CampaignCalibration,
    /// The reference of the rod's calibration (P2, Sec 5.3.3).
    pub reference: String,
    pub window: Window,
    pub models: ModelSettings,
    /// Applied peaks within this fraction of a group's lowest are "a similar blast".
    pub blast_tolerance: f64,
    /// The finite volumes' L_cr by bisection for each group.
    pub fv_bisection: bool,
    pub rods_dir: Option<PathBuf>,
    /// Keep traces and filtered records (for writing the outputs).
    pub keep_traces: bool,
    /// Stop after calibrating the rods: reduce no shot (a calibration pipeline).
    pub calibration_only: bool,
    /// Who hears of the phases (load, calibrate, reduce, bracket).
    pub progress: crate::progress::ProgressRef,
    /// Where shots' reductions are kept between runs ([`crate::reduce::stored`]).
    pub reductions: crate::compare::RunCacheRef,
    /// Where records' headers are kept between runs (so an unchanged record is not read).
    pub records: crate::compare::RunCacheRef,
}

impl Default for CampaignSettings {
    fn default() -> Self {
        CampaignSettings {
            calibration: CampaignCalibration::Auto {
                store: crate::calibration::choose::store_dir(None),
            },
            reference: "P2".into(),
            window: Window::Calibration,
            models: ModelSettings::default(),
            blast_tolerance: 0.15,
            fv_bisection: true,
            rods_dir: None,
            keep_traces: false,
            calibration_only: false,
            progress: crate::progress::ProgressRef::default(),
            reductions: crate::compare::RunCacheRef::none(),
            records: crate::compare::RunCacheRef::none(),
        }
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

/// The rod calibrations the campaign made.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RodCalibration {
    pub rod_id: String,
    pub fit: RodFit,
    /// The same shots against P1 (at the rod's face), beside the reference.
    pub against_p1_factor_pa_per_v: Option<f64>,
    /// The calibration as it would be stored.
    pub calibration: crate::calibration::store::Calibration,
}

/// The models' critical lengths of a group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelLcr {
    pub rppl: Option<f64>,
    pub fv: Option<f64>,
    /// Why the finite volumes' L_cr is missing, when it is.
    pub fv_note: Option<String>,
    /// The cells of the bisection's runs: `--cells N`, or where `--cells auto`'s doubling
    /// from the cells the blast shot's comparison chose ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_cells: Option<usize>,
    /// How `--cells auto` refined the L_cr ([`LCR_TOLERANCE`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_refinement: Option<crate::physics::fv::refine::Doubling>,
    /// The shot whose blast the models were run on.
    pub blast_shot: String,
}

/// Foam shots of one material under a similar blast, ordered by length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Group {
    pub material: String,
    pub applied_peak_pa: f64,
    pub shots: Vec<String>,
    pub lengths_m: Vec<f64>,
    pub enhanced: Vec<bool>,
    pub above_applied: Vec<bool>,
    pub l_cr_bracket_m: Option<[f64; 2]>,
    pub l_th_bracket_m: Option<[f64; 2]>,
    pub l_cr: Bracket,
    pub l_th: Bracket,
    pub model_l_cr_m: ModelLcr,
    /// Shots of the group whose instruments were degraded (a gauge left out, a channel
    /// corrected: [`crate::dsp::health`]), each with what was found: the brackets rest on
    /// them.
    pub degraded_shots: Vec<(String, String)>,
}

/// What a campaign found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignReport {
    pub blastlab_version: &'static str,
    pub folder: Option<String>,
    pub inputs: Vec<InputFile>,
    pub skipped: Vec<(String, String)>,
    /// Rods calibrated on the campaign's direct shots.
    pub rods: Vec<RodCalibration>,
    /// Every direct and foam shot, in input order.
    pub shots: Vec<ShotReduction>,
    pub groups: Vec<Group>,
    /// The twin's truth beside the recovered figures, for records that carry a truth file.
    pub truth: Vec<TruthShot>,
    pub warnings: Vec<String>,
    /// The files and folders besides the records that the reductions read
    /// ([`crate::reduce::reads`], and the rods the campaign calibrated),
    /// sorted: a pipeline records their states and reruns when one changes.
    #[serde(skip)]
    pub reads: Vec<PathBuf>,
}

/// A shot's recovered figures against the digital twin's truth (`ID.truth.json` beside a
/// record the twin made): used only when the file is there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthShot {
    pub shot_id: String,
    pub figures: Vec<TruthCheck>,
    /// (true, recovered) regime of a foam shot.
    pub regime: Option<(String, String)>,
}

/// One recovered figure against the truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthCheck {
    pub figure: &'static str,
    pub truth: f64,
    pub recovered: f64,
    pub rel: f64,
}

/// The truth checks of the shots whose records have a truth file beside them.
fn truth_checks(
    inputs: &[InputFile],
    shots: &[ShotReduction],
    rods: &[RodCalibration],
) -> Vec<TruthShot> {
    let mut all = Vec::new();
    let mut rods_done = BTreeSet::new();
    for s in shots {
        let Some(info) = inputs.iter().find(|i| i.shot_id == s.shot_id) else {
            continue;
        };
        let Some(t) = crate::twin::truth::Truth::beside(Path::new(&info.file)) else {
            continue;
        };
        let mut out = Vec::new();
        let mut add = |figure: &'static str, truth: Option<f64>, recovered: Option<f64>| {
            if let (Some(a), Some(b)) = (truth, recovered) {
                if a != 0.0 {
                    out.push(TruthCheck {
                        figure,
                        truth: a,
                        recovered: b,
                        rel: b / a - 1.0,
                    });
                }
            }
        };
        if let Some(rod) = s.rod_id.clone().or(Some("R1".into())) {
            if let Some(rc) = rods.iter().find(|r| r.rod_id == rod) {
                if rods_done.insert(rod) {
                    add(
                        "rod factor (Pa/V)",
                        Some(t.rod.factor_pa_per_v),
                        Some(rc.fit.combined.factor_pa_per_v),
                    );
                    add(
                        "ring period (s)",
                        Some(t.rod.ring_period_s),
                        rc.fit.ring_period_s,
                    );
                }
            }
        }
        let truth_tr = t.transmitted.as_ref();
        if let Some(tr) = &s.transmitted {
            add(
                "plateau (Pa)",
                truth_tr.and_then(|x| x.plateau_pa),
                tr.plateau_pa,
            );
            add(
                "transmitted impulse (Pa s)",
                truth_tr.map(|x| x.positive_impulse_pa_s),
                Some(tr.impulse_pa_s),
            );
        }
        if let Some(a) = &s.applied {
            if s.kind == ShotKind::Foam {
                add(
                    "applied impulse (Pa s)",
                    Some(t.applied.impulse_pa_s),
                    Some(a.impulse_pa_s),
                );
            }
        }
        let regime = match (&s.transmitted, truth_tr) {
            (Some(tr), Some(want)) => Some((want.regime.clone(), tr.regime.to_string())),
            _ => None,
        };
        if !out.is_empty() || regime.is_some() {
            all.push(TruthShot {
                shot_id: s.shot_id.clone(),
                figures: out,
                regime,
            });
        }
    }
    all
}

/// A record of the campaign: its identity and header, and its samples once read.
struct Input {
    path: PathBuf,
    sets: Vec<(String, MetaValue)>,
    info: InputFile,
    /// [`crate::reduce::stored::record_key`].
    record_key: String,
    /// The record's metadata (after the manifest's), without samples.
    header: Record,
    /// The record as read; None while only its kept header was needed.
    record: Option<Record>,
}

impl Input {
    /// The record with its samples: as read, or read now.
    fn record(&self) -> Result<std::borrow::Cow<'_, Record>, CampaignError> {
        match &self.record {
            Some(r) => Ok(std::borrow::Cow::Borrowed(r)),
            None => Ok(std::borrow::Cow::Owned(
                read_with(&self.path, &self.sets)?.1,
            )),
        }
    }
}

fn read_with(path: &Path, sets: &[(String, MetaValue)]) -> Result<(Layout, Record), CampaignError> {
    let loaded = read_record(path)?;
    let mut record = loaded.record;
    for (k, v) in sets {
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
fn load_input(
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

/// One shot reduced: taken from `kept` when a reduction of the same record with the same
/// calibration, specimen, rod and settings is kept there ([`crate::reduce::stored`]), else
/// made (reading the record if it was not) and kept.
fn reduce_input(
    input: &Input,
    settings: &ReduceSettings,
    kept: &crate::compare::RunCacheRef,
) -> Result<ShotReduction, CampaignError> {
    use crate::reduce::stored;
    let info = &input.info;
    let shot_err = |source| CampaignError::Shot {
        file: info.file.clone(),
        source,
    };
    let resolved = crate::reduce::resolve(&input.header, settings).map_err(shot_err)?;
    let key = stored::key(&input.record_key, &resolved, settings);
    if let Some(s) = kept
        .0
        .as_ref()
        .and_then(|k| k.get(&key))
        .and_then(|b| stored::decode(&b))
        // evidence, not authority: a kept reduction of another shot is not this one's
        .filter(|s| s.shot_id == info.shot_id)
    {
        return Ok(s);
    }
    let record = input.record()?;
    let s = crate::reduce::shot_with(&record, &resolved, settings)
        .map(|x| x.with_source(&info.file, &info.sha256))
        .map_err(shot_err)?;
    if let (Some(k), Some(b)) = (&kept.0, stored::keepable(&s)) {
        k.put(&key, &b);
    }
    Ok(s)
}

/// Run the campaign (module doc).
///
/// ```
/// use blastlab::campaign::{self, CampaignInput, CampaignSettings};
/// use blastlab::compare::ModelSettings;
/// // the bundled campaign without the models: the rod calibrated on its three direct shots
/// // (within 1% of the twin's 613059.87 Pa/V), and cement-384 at 1.1 MPa enhanced at 200 mm
/// // but not at 300 mm
/// let input = CampaignInput::discover("fixtures/twin".as_ref())?;
/// let settings = CampaignSettings { models: ModelSettings::none(), ..CampaignSettings::default() };
/// let r = campaign::run(&input, &settings)?;
/// assert!((r.rods[0].fit.combined.factor_pa_per_v / 613059.87 - 1.0).abs() < 0.01);
/// let g = r.groups.iter().find(|g| g.material == "cement-384" && g.shots.len() == 3).unwrap();
/// let [lo, hi] = g.l_cr_bracket_m.unwrap();
/// assert!((lo - 0.2).abs() < 1e-9 && (hi - 0.3).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(
    input: &CampaignInput,
    settings: &CampaignSettings,
) -> Result<CampaignReport, CampaignError> {
    let place = input
        .folder
        .as_ref()
        .map_or("the files given".to_string(), |f| f.display().to_string());
    let progress = &settings.progress;
    progress.begin("load", input.files.len() as u64);
    let mut loaded: Vec<Input> = input
        .files
        .par_iter()
        .map(|(p, sets)| {
            let r = load_input(p, sets, &settings.records);
            progress.advance("load");
            r
        })
        .collect::<Result<_, _>>()?;
    progress.end("load");
    if loaded.is_empty() {
        return Err(CampaignError::Empty(place));
    }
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
    let mut warnings = Vec::new();
    let mut skipped: Vec<(String, String)> = input
        .skipped
        .iter()
        .map(|(p, w)| (p.display().to_string(), w.clone()))
        .collect();
    for i in &loaded {
        if !i.header.shot_kind().is_blast() {
            skipped.push((
                i.info.file.clone(),
                format!("kind {:?}: not a blast shot", i.header.kind()),
            ));
        }
    }
    // the rods, calibrated on the direct shots
    progress.begin("calibrate", 0);
    let mut rods = Vec::new();
    let mut choice_of_rod: Vec<(String, CalibrationChoice)> = Vec::new();
    if let CampaignCalibration::Auto { .. } = &settings.calibration {
        // the direct shots' samples are fitted: read the ones whose header was kept
        loaded
            .par_iter_mut()
            .filter(|i| i.record.is_none() && i.header.shot_kind() == ShotKind::Direct)
            .try_for_each(|i| -> Result<(), CampaignError> {
                i.record = Some(read_with(&i.path, &i.sets)?.1);
                Ok(())
            })?;
        let direct: Vec<(&Record, &InputFile)> = loaded
            .iter()
            .filter_map(|i| Some((i.record.as_ref()?, &i.info)))
            .filter(|(r, _)| r.shot_kind() == ShotKind::Direct)
            .collect();
        let rod_ids: BTreeSet<String> = direct.iter().map(|(r, _)| r.rod_id()).collect();
        for rod in rod_ids {
            let shots: Vec<DirectShot> = direct
                .iter()
                .filter(|(r, _)| r.rod_id() == rod)
                .map(|(r, i)| DirectShot {
                    record: r,
                    file: &i.file,
                    sha256: &i.sha256,
                })
                .collect();
            let window = crate::dsp::window::Window::Auto;
            // the gauges' lag behind the face from the rod's description
            let delay = crate::rods::resolve(&rod, settings.rods_dir.as_deref())
                .ok()
                .map(|d| d.rod().gauge_delay_s());
            let fit =
                fit_rod(&shots, &rod, &settings.reference, window, delay).map_err(|source| {
                    CampaignError::Calibration {
                        rod: rod.clone(),
                        source: Box::new(source),
                    }
                })?;
            // the fit made the other reference's factor beside its own
            let against_p1 = fit
                .combined
                .other_reference
                .as_ref()
                .filter(|(n, _)| n == crate::dsp::condition::FACE_CHANNEL)
                .map(|(_, f)| *f);
            for w in &fit.warnings {
                warnings.push(format!("rod {rod}: {w}"));
            }
            if !fit.consistent {
                warnings.push(format!(
                    "rod {rod}: the direct shots' factors disagree (see the per-shot factors)"
                ));
            }
            let mut cal = fit.calibration(fit.newest_date().unwrap_or_else(|| "1970-01-01".into()));
            cal.rod = crate::rods::resolve(&rod, settings.rods_dir.as_deref()).ok();
            choice_of_rod.push((
                rod.clone(),
                CalibrationChoice::Made {
                    calibration: Box::new(cal.clone()),
                    source: format!(
                        "the campaign's {} direct shot(s) on rod {rod}, against {}",
                        fit.shots.len(),
                        settings.reference
                    ),
                },
            ));
            rods.push(RodCalibration {
                rod_id: rod,
                fit,
                against_p1_factor_pa_per_v: against_p1,
                calibration: cal,
            });
        }
    }
    let choice_for = |r: &Record| -> CalibrationChoice {
        match &settings.calibration {
            CampaignCalibration::Given(c) => c.clone(),
            CampaignCalibration::Auto { store } => {
                let rod = r.rod_id();
                choice_of_rod
                    .iter()
                    .find(|(id, _)| *id == rod)
                    .map_or(CalibrationChoice::Store(store.clone()), |c| c.1.clone())
            }
        }
    };
    progress.end("calibrate");
    // how a shot is reduced
    let reduce_settings = |r: &Record| ReduceSettings {
        calibration: choice_for(r),
        window: settings.window,
        models: if r.shot_kind() == ShotKind::Foam {
            settings.models.clone()
        } else {
            ModelSettings::none()
        },
        rods_dir: settings.rods_dir.clone(),
        reference: settings.reference.clone(),
        keep_traces: true,
    };
    // every blast shot reduced, in parallel, in input order
    let n_blast = loaded
        .iter()
        .filter(|i| i.header.shot_kind().is_blast() && !settings.calibration_only)
        .count();
    progress.begin("reduce", n_blast as u64);
    let shots: Vec<ShotReduction> = loaded
        .par_iter()
        .filter(|i| i.header.shot_kind().is_blast() && !settings.calibration_only)
        .map(|i| {
            let out = reduce_input(i, &reduce_settings(&i.header), &settings.reductions);
            progress.advance("reduce");
            out
        })
        .collect::<Result<_, _>>()?;
    progress.end("reduce");
    let groups = group(&shots, settings)?;
    let mut shots = shots;
    if !settings.keep_traces {
        for s in &mut shots {
            s.traces = None;
            s.filtered = None;
        }
    }
    for s in &shots {
        for w in &s.warnings {
            warnings.push(format!("{}: {w}", s.shot_id));
        }
    }
    let mut reads: Vec<PathBuf> = loaded
        .iter()
        .filter(|i| i.header.shot_kind().is_blast() && !settings.calibration_only)
        .flat_map(|i| crate::reduce::reads(&i.header, &reduce_settings(&i.header)))
        .chain(rods.iter().map(|r| {
            crate::rods::rods_dir(settings.rods_dir.as_deref()).join(format!("{}.toml", r.rod_id))
        }))
        .collect();
    reads.sort();
    reads.dedup();
    let inputs: Vec<InputFile> = loaded.into_iter().map(|i| i.info).collect();
    let truth = truth_checks(&inputs, &shots, &rods);
    Ok(CampaignReport {
        truth,
        blastlab_version: crate::VERSION,
        folder: input.folder.as_ref().map(|f| f.display().to_string()),
        inputs,
        reads,
        skipped,
        rods,
        shots,
        groups,
        warnings,
    })
}

/// The foam shots grouped, ordered by length, bracketed, with the models' L_cr.
fn group(
    shots: &[ShotReduction],
    settings: &CampaignSettings,
) -> Result<Vec<Group>, CampaignError> {
    let mut foam: Vec<&ShotReduction> = shots
        .iter()
        .filter(|s| s.kind == ShotKind::Foam && s.applied.is_some() && s.specimen.is_some())
        .collect();
    let key = |s: &ShotReduction| {
        (
            s.specimen
                .as_ref()
                .map(|x| x.material.clone())
                .unwrap_or_default(),
            s.applied.as_ref().map_or(0.0, |a| a.peak_pa),
        )
    };
    foam.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    let mut sets: Vec<Vec<&ShotReduction>> = Vec::new();
    for s in foam {
        let (m, p) = key(s);
        match sets.last_mut() {
            Some(g) if key(g[0]).0 == m && p <= key(g[0]).1 * (1.0 + settings.blast_tolerance) => {
                g.push(s)
            }
            _ => sets.push(vec![s]),
        }
    }
    settings.progress.begin("bracket", sets.len() as u64);
    let out = sets
        .par_iter_mut()
        .map(|g| {
            g.sort_by(|a, b| {
                let l = |s: &ShotReduction| s.specimen.as_ref().map_or(0.0, |x| x.length_m);
                l(a).total_cmp(&l(b))
            });
            let lengths: Vec<f64> = g
                .iter()
                .map(|s| s.specimen.as_ref().map_or(0.0, |x| x.length_m))
                .collect();
            let tr = |s: &ShotReduction| s.transmitted.clone();
            let enhanced: Vec<bool> = g
                .iter()
                .map(|s| tr(s).is_some_and(|t| t.enhanced))
                .collect();
            let above: Vec<bool> = g
                .iter()
                .map(|s| {
                    tr(s).is_some_and(|t| t.regime == crate::analysis::pulse::Regime::AboveApplied)
                })
                .collect();
            let series = |flags: &[bool]| -> Vec<(f64, bool)> {
                lengths.iter().copied().zip(flags.iter().copied()).collect()
            };
            let l_cr = bracket(&series(&enhanced));
            let l_th = bracket(&series(&above));
            let peaks: Vec<f64> = g
                .iter()
                .map(|s| s.applied.as_ref().map_or(0.0, |a| a.peak_pa))
                .collect();
            let mut order: Vec<usize> = (0..g.len()).collect();
            order.sort_by(|&a, &b| peaks[a].total_cmp(&peaks[b]));
            let rep = g[order[order.len() / 2]];
            let model = model_l_cr(rep, &lengths, &l_cr, settings)?;
            settings.progress.advance("bracket");
            Ok(Group {
                material: key(g[0]).0,
                applied_peak_pa: peaks.iter().sum::<f64>() / peaks.len() as f64,
                shots: g.iter().map(|s| s.shot_id.clone()).collect(),
                lengths_m: lengths.clone(),
                enhanced,
                above_applied: above,
                l_cr_bracket_m: l_cr.pair(),
                l_th_bracket_m: l_th.pair(),
                l_cr,
                l_th,
                model_l_cr_m: model,
                degraded_shots: g
                    .iter()
                    .filter_map(|s| {
                        let f: Vec<String> = s
                            .instruments
                            .iter()
                            .filter(|f| {
                                f.is_fault() || f.action != crate::dsp::health::Action::None
                            })
                            .map(|f| {
                                format!(
                                    "{} {} ({})",
                                    f.channel,
                                    f.verdict.as_str(),
                                    f.action.as_str()
                                )
                            })
                            .collect();
                        (!f.is_empty()).then(|| (s.shot_id.clone(), f.join(", ")))
                    })
                    .collect(),
            })
        })
        .collect();
    settings.progress.end("bracket");
    out
}

/// The blast of a reduced shot as the models' load, on the shot's samples: the load from the
/// top of the applied shock's rise, where it starts, and the windows the figures need.
struct Blast {
    load: Load,
    start: usize,
    dt: f64,
    trigger: usize,
    window: f64,
    ring: usize,
    n: usize,
    applied_peak: f64,
    phase_end: usize,
}

fn blast_of(s: &ShotReduction) -> Option<Blast> {
    let tr = s.traces.as_ref()?;
    let a = s.applied.as_ref()?;
    let (dt, arrival) = (tr.dt_s, tr.applied_arrival?);
    let (start, load) = load_after_rise(&tr.applied_pa, arrival, dt);
    Some(Blast {
        load,
        start,
        dt,
        trigger: tr.trigger,
        window: s.filter_window_s / dt,
        ring: (s.filter_window_s / dt).round().max(1.0) as usize,
        n: tr.t_s.len(),
        applied_peak: a.peak_pa,
        phase_end: (arrival as f64 + a.positive_duration_s / dt).round() as usize,
    })
}

/// Whether the finite-volume model of `length` under `b` shows a stress enhancement, over
/// the applied phase and 2 ms more (within the record).
fn fv_enhanced(
    b: &Blast,
    foam: Foam,
    length: f64,
    cells: usize,
    rod: &crate::physics::rod::Rod,
    models: &ModelSettings,
) -> Result<bool, crate::compare::CompareError> {
    use crate::compare::run_cache::{key_foam_rod, key_load, Reader, Writer};
    let end = (b.phase_end + (2e-3 / b.dt) as usize).min(b.n);
    let spec = crate::compare::FvSpecimen {
        foam,
        length_m: length,
        cells: Some(cells),
        xt_rows: 0,
        scheme: models.scheme,
    };
    let key = || {
        let mut k = crate::provenance::ContentKey::new("fv_enhanced");
        key_load(&mut k, &b.load);
        key_foam_rod(&mut k, &foam, rod);
        crate::compare::run_cache::key_scheme(&mut k, models.scheme);
        k.u64(b.start as u64)
            .u64(end as u64)
            .u64(b.n as u64)
            .u64(b.trigger as u64)
            .u64(b.ring as u64)
            .f64(b.dt)
            .f64(b.window)
            .f64(b.applied_peak)
            .f64(length)
            .u64(cells as u64);
        k.finish()
    };
    let decode = |bytes: &[u8]| {
        let mut r = Reader(bytes);
        let v = r.u64().filter(|v| *v <= 1)?;
        r.done().then_some(v == 1)
    };
    let encode = |v: &bool| {
        let mut w = Writer::default();
        w.u64(u64::from(*v));
        w.0
    };
    models.cache.get_or(key, decode, encode, || {
        let (x, _, _) = crate::compare::fv_on_record(
            &b.load,
            (b.start, end.saturating_sub(b.start), b.n),
            b.dt,
            b.window,
            spec,
            rod,
        )?;
        Ok(
            transmitted_pulse(&x, b.trigger.min(b.start), b.dt, b.ring, b.applied_peak)
                .is_some_and(|t| t.enhanced),
        )
    })
}

/// The RPPL's and (by bisection) the finite volumes' L_cr on the blast of `rep`.
fn model_l_cr(
    rep: &ShotReduction,
    lengths: &[f64],
    measured: &Bracket,
    settings: &CampaignSettings,
) -> Result<ModelLcr, CampaignError> {
    let spec = rep
        .specimen
        .as_ref()
        .expect("grouped shots have a specimen");
    let mut out = ModelLcr {
        rppl: None,
        fv: None,
        fv_note: None,
        fv_cells: None,
        fv_refinement: None,
        blast_shot: rep.shot_id.clone(),
    };
    let Some(b) = blast_of(rep) else {
        out.fv_note = Some("the shot's traces were not kept".into());
        return Ok(out);
    };
    let Ok(m) = crate::materials::resolve(&spec.material) else {
        return Ok(out);
    };
    out.rppl = m.rppl.compaction(&b.load).ok().map(|c| c.l_cr_m);
    if !settings.fv_bisection || !settings.models.fv {
        out.fv_note = Some("not asked for".into());
        return Ok(out);
    }
    if m.envelope.is_none() {
        out.fv_note = Some("the material has no load envelope".into());
        return Ok(out);
    }
    let foam = m.fv_foam().map_err(|e| CampaignError::Model {
        material: m.name.clone(),
        problem: e.to_string(),
    })?;
    // the rod the shot's own models stood on
    let Some(rod) = rep.rod.as_ref().map(|d| d.rod()) else {
        out.fv_note = Some("the shot's rod is not known".into());
        return Ok(out);
    };
    let enhanced = |l: f64, cells: usize| {
        fv_enhanced(&b, foam, l, cells, &rod, &settings.models).map_err(|e| CampaignError::Model {
            material: m.name.clone(),
            problem: e.to_string(),
        })
    };
    // a bracket: start from the measured one (or the group's lengths)
    let lmin = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let lmax = lengths.iter().copied().fold(0.0, f64::max);
    let bracket = (
        measured.lower_m.unwrap_or(lmin),
        measured.upper_m.unwrap_or(lmax),
    );
    let found = match settings.models.cells {
        crate::compare::FvCells::Fixed(n) => {
            out.fv_cells = Some(n);
            bisect_l_cr(|l| enhanced(l, n), bracket, LCR_BISECTION)?
        }
        crate::compare::FvCells::Auto(tol) => {
            // from half the cells the shot's own comparison chose (so that a blast whose
            // L_cr those cells already hold takes one bisection at a quarter of the cost and
            // one at them), doubled until L_cr moves by at most LCR_TOLERANCE (or the shot's
            // tolerance, if looser); each doubling bisects to a quarter of that, from the last
            // one's L_cr
            let tol = tol.max(LCR_TOLERANCE);
            let start = (rep
                .models
                .fv
                .as_ref()
                .map_or(crate::compare::SEED_CELLS, |f| f.nominal.cells)
                / 2)
            .clamp(crate::compare::AUTO_START, LCR_MAX_CELLS / 2);
            let mut near = bracket;
            let run = |n: usize| {
                let r = bisect_l_cr(|l| enhanced(l, n), near, 0.25 * tol)?;
                if let Some(l) = r.length() {
                    near = (l / 1.05, l * 1.05);
                }
                Ok::<_, CampaignError>(r)
            };
            let (last, d) = crate::physics::fv::refine::doubling(
                start,
                LCR_MAX_CELLS,
                tol,
                run,
                |r: &Bisected| vec![r.length()],
            )?;
            out.fv_cells = Some(d.cells);
            out.fv_refinement = Some(d);
            last
        }
    };
    out.fv = found.length();
    out.fv_note = found.note();
    Ok(out)
}

/// The bisection's relative bracket with fixed cells (`--cells N`): 2%.
const LCR_BISECTION: f64 = 0.02;
/// With `--cells auto`, the L_cr is refined to 2% by default (the shot's tolerance when
/// looser): 1% would take 1600 cells on the bundled campaign's cement-384 at 1.1 MPa (its L_cr
/// still moves 1.2% from 400 to 800 cells) and minutes a group, for a figure compared with a
/// measured bracket tens of millimetres wide.
pub const LCR_TOLERANCE: f64 = 0.02;
/// The most cells the L_cr's refinement doubles to.
pub const LCR_MAX_CELLS: usize = 800;

/// What a bisection on length found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Bisected {
    /// The midpoint of the last bracket.
    Found(f64),
    /// No length down to this one enhances.
    NoneEnhances(f64),
    /// Still enhanced at this length.
    StillEnhanced(f64),
}

impl Bisected {
    fn length(self) -> Option<f64> {
        match self {
            Bisected::Found(l) => Some(l),
            _ => None,
        }
    }
    /// Why there is no L_cr, for the group's `fv_note`.
    fn note(self) -> Option<String> {
        match self {
            Bisected::Found(_) => None,
            Bisected::NoneEnhances(l) => Some(format!(
                "no length down to {:.0} mm enhances: the blast hardly exceeds the plateau",
                l * 1e3
            )),
            Bisected::StillEnhanced(l) => Some(format!("still enhanced at {:.0} mm", l * 1e3)),
        }
    }
}

/// The length between an enhanced and a not enhanced one to a relative bracket `rel`, by
/// bisection from `(lo, hi)` (widened by 1.5x until it brackets): the midpoint, or why there
/// is none (nothing short enhances, or everything long does).
fn bisect_l_cr<E>(
    mut enhanced: impl FnMut(f64) -> Result<bool, E>,
    (mut lo, mut hi): (f64, f64),
    rel: f64,
) -> Result<Bisected, E> {
    if hi <= lo {
        hi = lo * 1.5;
    }
    let mut tries = 0;
    while !enhanced(lo)? {
        hi = lo;
        lo /= 1.5;
        tries += 1;
        if tries > 5 {
            return Ok(Bisected::NoneEnhances(lo));
        }
    }
    while enhanced(hi)? {
        lo = hi;
        hi *= 1.5;
        tries += 1;
        if tries > 8 {
            return Ok(Bisected::StillEnhanced(hi));
        }
    }
    while hi / lo - 1.0 > rel {
        let mid = 0.5 * (lo + hi);
        if enhanced(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Bisected::Found(0.5 * (lo + hi)))
}
