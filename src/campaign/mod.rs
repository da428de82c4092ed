//! A folder of shots (seed Sec 5.4): records found by their content, the rod calibrated on
//! the campaign's direct shots (or the store, or a given factor), every foam shot reduced
//! ([`crate::reduce`]), the foam shots grouped by material and blast and ordered by length,
//! and the critical length L_cr and the threshold length L_th bracketed by each group,
//! beside the models' L_cr.
//!
//! Choices, stated:
//! - every file of the folder is looked at except known non-records (`.json`, `.toml`,
//!   `.md`, `.svg`, `.html`, `.png`, hidden files); a file no layout recognises, or one that
//!   cannot be read (a damaged record, an export no reader takes), is listed under `skipped`
//!   with its reason and the rest are reduced (bad data must not vanish quietly: it is
//!   named, and `strict` makes it an error);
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
//!
//! The rooms: [`input`] (the records: discovery, the manifest, each record's identity and
//! header), [`rods`] (the rods calibrated on the direct shots), [`groups`] (the groups, their
//! brackets and the models' L_cr), [`truth`] (the twin's truth beside the recovered figures).

pub mod bars;
pub mod fv_spread;
pub mod groups;
pub mod input;
mod lcr_search;
pub mod pressures;
pub mod rods;
pub mod truth;
pub mod watch;

pub use groups::{Group, ModelLcr, LCR_MAX_CELLS, LCR_TOLERANCE};
pub use input::{shot_sha256, CampaignInput, InputFile, Parts, MANIFEST, NOT_RECORDS};
pub use rods::RodCalibration;
pub use truth::{TruthCheck, TruthShot};

use crate::calibration::choose::CalibrationChoice;
use crate::calibration::fit::CalibrationError;
use crate::compare::ModelSettings;
use crate::record::{Record, RecordError, ShotKind};
use crate::reduce::{ReduceError, ReduceSettings, ShotReduction, Window};
use input::Input;
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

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
    /// The manifest does not read or parse (the cause: the file system's or the TOML
    /// parser's error, or what the check found).
    #[error("{path}: {source}")]
    Manifest {
        path: PathBuf,
        #[source]
        source: crate::error::Cause,
    },
    /// The manifest, or a file or folder it names, that the file system cannot give.
    #[error("{path}: {what}: {source}")]
    ManifestFile {
        path: PathBuf,
        /// What was asked for: "cannot read", the folder, or the `record[k] file`.
        what: String,
        #[source]
        source: std::io::Error,
    },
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
    /// A strict campaign met a file it would otherwise pass over.
    #[error("{file}: {why} (--strict: every file of the folder must be a readable record; without --strict it is listed under skipped)")]
    Strict { file: String, why: String },
    #[error("the same shot {shot} is in {a} and {b}")]
    Duplicate { shot: String, a: String, b: String },
    /// A record that cannot be read to take its digest (the first read of every input, so a
    /// missing file is refused here: the user's word for it is "read", not "hash").
    #[error("{path}: cannot read: {source}")]
    Hash {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("finite volumes for {material}: {source}")]
    Model {
        material: String,
        #[source]
        source: crate::error::Cause,
    },
    /// Work refused before it began (`--fv-spread`'s ensembles, estimated as a whole).
    #[error(transparent)]
    Work(#[from] crate::physics::work::TooMuchWork),
}

impl crate::error::Blame for CampaignError {
    fn is_bad_input(&self) -> bool {
        match self {
            CampaignError::Record(r) => r.is_bad_input(),
            CampaignError::Shot { source, .. } => source.is_bad_input(),
            // a model's run refused for its size is the request's; a solver's failure is not
            CampaignError::Model { source, .. } => source
                .downcast_ref::<crate::compare::CompareError>()
                .is_some_and(|c| c.is_bad_input()),
            _ => true,
        }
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
    /// Where shots' reductions are kept between runs ([`crate::reduce::store`]).
    pub reductions: crate::compare::RunCacheRef,
    /// Where records' headers are kept between runs (so an unchanged record is not read).
    pub records: crate::compare::RunCacheRef,
    /// A file of the folder that cannot be read, or that no layout recognises, is an error
    /// instead of a line under `skipped` (`campaign --strict`). Records of shots that are not
    /// blast shots (quasi-static curves) are passed over either way.
    pub strict: bool,
    /// How the shots' figures' uncertainties are propagated.
    pub uncertainty: crate::reduce::uncertainty::Method,
    /// How the models' ensembles over a material's scatter are seeded and sized.
    pub spread: crate::physics::ensemble::Settings,
    /// The finite volumes' L_cr with its band over the material's scatter too, its draws
    /// at these cells (`--fv-spread[=CELLS]`, [`fv_spread::SPREAD_CELLS`] by default:
    /// [`fv_spread`], hundreds of coarse runs a group; off (None) by default, the RPPL's
    /// band is given either way).
    pub fv_spread: Option<usize>,
}

impl Default for CampaignSettings {
    fn default() -> Self {
        CampaignSettings {
            calibration: CampaignCalibration::Auto {
                store: crate::calibration::choose::store_dir(None),
            },
            reference: crate::dsp::condition::UPSTREAM_CHANNEL.into(),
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
            strict: false,
            uncertainty: crate::reduce::uncertainty::Method::Linear,
            spread: crate::physics::ensemble::Settings::default(),
            fv_spread: None,
        }
    }
}

impl CampaignSettings {
    /// These settings without the models and the L_cr searches: the shots' reduction alone
    /// (the first pass of a watched folder's round).
    pub fn without_models(&self) -> CampaignSettings {
        let mut s = self.clone();
        s.models.rppl = false;
        s.models.fv = false;
        s.fv_bisection = false;
        s
    }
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
    /// The split-Hopkinson bar shots of the folder ([`bars`]), with their fitted laws.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bar_shots: Vec<bars::BarShotRow>,
    /// The pressure-only shots ([`pressures`]): their applied figures, no transmitted part.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub pressure_shots: Vec<crate::reduce::pressure::PressureShot>,
    /// The twin's truth beside the recovered figures, for records that carry a truth file.
    pub truth: Vec<TruthShot>,
    pub warnings: Vec<String>,
    /// The files and folders besides the records that the reductions read
    /// ([`crate::reduce::reads`], and the rods the campaign calibrated),
    /// sorted: a pipeline records their states and reruns when one changes.
    #[serde(skip)]
    pub reads: Vec<PathBuf>,
}

/// One shot reduced: taken from `kept` when a reduction of the same record with the same
/// calibration, specimen, rod and settings is kept there ([`crate::reduce::store`]), else
/// made (reading the record if it was not) and kept.
fn reduce_input(
    input: &Input,
    settings: &ReduceSettings,
    kept: &crate::compare::RunCacheRef,
) -> Result<ShotReduction, CampaignError> {
    use crate::reduce::store;
    let info = &input.info;
    let shot_err = |source| CampaignError::Shot {
        file: info.file.clone(),
        source,
    };
    let resolved = crate::reduce::resolve(&input.header, settings).map_err(shot_err)?;
    let key = store::key(&input.record_key, &resolved, settings);
    if let Some(s) = kept
        .0
        .as_ref()
        .and_then(|k| k.get(&key))
        .and_then(|b| store::decode(&b))
        // evidence, not authority: a kept reduction of another shot is not this one's
        .filter(|s| s.shot_id == info.shot_id)
    {
        return Ok(s);
    }
    let record = input.record()?;
    let s = crate::reduce::shot_with(&record, &resolved, settings)
        .map(|x| x.with_source(&info.file, &info.sha256))
        .map_err(shot_err)?;
    if let (Some(k), Some(b)) = (&kept.0, store::keepable(&s)) {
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
    // the models' runs of the whole campaign, shots and searches, within the one limit
    let mut whole = settings.clone();
    whole.models.tally = crate::physics::work::Tally::new();
    let settings = &whole;
    let progress = &settings.progress;
    progress.begin("load", input.files.len() as u64);
    let results: Vec<Result<Input, CampaignError>> = input
        .files
        .par_iter()
        .map(|(p, sets)| {
            let r = input::load_input(p, sets, input.parts.get(p), &settings.records);
            progress.advance("load");
            r
        })
        .collect();
    progress.end("load");
    // a record that cannot be read is passed over with its reason (the rest are reduced),
    // unless the campaign is strict; a manifest's override that a record refuses stays an
    // error (the manifest is the lab's own word, and wrong)
    let mut unreadable: Vec<(String, String)> = Vec::new();
    let mut loaded: Vec<Input> = Vec::with_capacity(results.len());
    for ((path, sets), r) in input.files.iter().zip(results) {
        match r {
            Ok(i) => loaded.push(i),
            Err(e @ (CampaignError::Record(_) | CampaignError::Hash { .. })) if sets.is_empty() => {
                let why = format!("cannot be read: {e}");
                if settings.strict {
                    return Err(CampaignError::Strict {
                        file: path.display().to_string(),
                        why,
                    });
                }
                unreadable.push((path.display().to_string(), why));
            }
            Err(e) => return Err(e),
        }
    }
    if settings.strict {
        if let Some((file, why)) = input.skipped.first() {
            return Err(CampaignError::Strict {
                file: file.display().to_string(),
                why: why.clone(),
            });
        }
    }
    if loaded.is_empty() {
        let place = input
            .folder
            .as_ref()
            .map_or("the files given".to_string(), |f| f.display().to_string());
        return Err(CampaignError::Empty(place));
    }
    input::refuse_duplicates(&loaded)?;
    let mut warnings = Vec::new();
    let mut skipped = input::skipped(input, &loaded);
    let bar_shots = bars::reduce(&loaded, &mut skipped);
    skipped.extend(unreadable);
    skipped.sort();
    // the rods, calibrated on the direct shots
    progress.begin("calibrate", 0);
    let rods = match &settings.calibration {
        CampaignCalibration::Auto { .. } => rods::calibrate(&mut loaded, settings, &mut warnings)?,
        CampaignCalibration::Given(_) => Vec::new(),
    };
    progress.end("calibrate");
    let shots = reduce_shots(&loaded, &rods, settings)?;
    let pressure_shots = if settings.calibration_only {
        Vec::new()
    } else {
        pressures::reduce(&loaded)?
    };
    for s in &pressure_shots {
        for w in &s.warnings {
            warnings.push(format!("{}: {w}", s.shot_id));
        }
    }
    let mut groups = groups::group(&shots, settings)?;
    if let (Some(cells), true, true) = (
        settings.fv_spread,
        settings.fv_bisection,
        settings.models.fv,
    ) {
        fv_spread::spread(&mut groups, &shots, cells, settings)?;
    }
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
    let reads = reads(&loaded, &rods, settings);
    let inputs: Vec<InputFile> = loaded.into_iter().map(|i| i.info).collect();
    let truth = truth::truth_checks(&inputs, &shots, &rods);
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
        bar_shots,
        pressure_shots,
        warnings,
    })
}

/// The calibration a shot on rod `r` takes: the one given, else its rod's from the
/// campaign's direct shots, else the store's.
fn choice_for(
    r: &Record,
    rods: &[RodCalibration],
    settings: &CampaignSettings,
) -> CalibrationChoice {
    match &settings.calibration {
        CampaignCalibration::Given(c) => c.clone(),
        CampaignCalibration::Auto { store } => {
            let rod = r.rod_id();
            rods.iter()
                .find(|c| c.rod_id == rod)
                .map_or(CalibrationChoice::Store(store.clone()), |c| {
                    c.choice(&settings.reference)
                })
        }
    }
}

/// How a shot with header `r` is reduced: the models for a foam shot only.
fn reduce_settings(
    r: &Record,
    rods: &[RodCalibration],
    settings: &CampaignSettings,
) -> ReduceSettings {
    ReduceSettings {
        calibration: choice_for(r, rods, settings),
        window: settings.window,
        models: if r.shot_kind() == ShotKind::Foam {
            settings.models.clone()
        } else {
            ModelSettings::none()
        },
        rods_dir: settings.rods_dir.clone(),
        reference: settings.reference.clone(),
        keep_traces: true,
        uncertainty: settings.uncertainty,
    }
}

/// The inputs the campaign reduces as rod shots: every blast shot with gauges, unless it only
/// calibrates (the pressure-only ones are [`pressures`]'s).
fn reduced<'a>(
    loaded: &'a [Input],
    settings: &'a CampaignSettings,
) -> impl Iterator<Item = &'a Input> + 'a {
    loaded.iter().filter(|i| {
        i.header.shot_kind().is_blast() && !i.pressure_only && !settings.calibration_only
    })
}

/// Every blast shot reduced, in parallel, in input order; of several refusals, the first
/// in input order is the one reported (the same on every run, whichever finished first).
fn reduce_shots(
    loaded: &[Input],
    rods: &[RodCalibration],
    settings: &CampaignSettings,
) -> Result<Vec<ShotReduction>, CampaignError> {
    let progress = &settings.progress;
    let todo: Vec<&Input> = reduced(loaded, settings).collect();
    progress.begin("reduce", todo.len() as u64);
    let shots = todo
        .par_iter()
        .map(|i| {
            let out = reduce_input(
                i,
                &reduce_settings(&i.header, rods, settings),
                &settings.reductions,
            );
            progress.advance("reduce");
            out
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    progress.end("reduce");
    Ok(shots)
}

/// The files and folders besides the records that the reductions read, sorted: each
/// reduced shot's ([`crate::reduce::reads`]) and the descriptions of the rods calibrated.
fn reads(loaded: &[Input], rods: &[RodCalibration], settings: &CampaignSettings) -> Vec<PathBuf> {
    let mut reads: Vec<PathBuf> = reduced(loaded, settings)
        .flat_map(|i| crate::reduce::reads(&i.header, &reduce_settings(&i.header, rods, settings)))
        .chain(rods.iter().map(|r| {
            crate::lab::rods::rods_dir(settings.rods_dir.as_deref())
                .join(format!("{}.toml", r.rod_id))
        }))
        .collect();
    reads.sort();
    reads.dedup();
    reads
}
