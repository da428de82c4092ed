//! Pipelines: a campaign's reduction declared in a file (`pipelines/*.toml`), run so that
//! only what the requested outputs need is computed and what was computed before with the
//! same inputs is not computed again.
//!
//! A pipeline names its inputs (a campaign folder or record files, relative to the pipeline
//! file), the settings of each stage and the outputs wanted. The stages form a fixed graph,
//! `load -> condition -> calibrate -> analyse -> compare{rppl, fv} -> bracket -> report`,
//! and each output needs a part of it ([`Output::stages`]): a table of impulses runs no
//! model, a calibration no foam shot's analysis, brackets no report. (The graph is fixed by
//! the stage kinds, so a pipeline file cannot write a cycle.)
//!
//! What is not recomputed:
//! - an output whose key (the content hashes of its inputs, the settings of every stage it
//!   needs and the blastlab build) is the one recorded when the files in the output folder
//!   were written, and whose files are still those bytes, is left as it is; when every output
//!   asked for is so, nothing is loaded;
//! - every finite-volume run (the costly stage) is kept in the cache folder under the content
//!   key of its own inputs ([`crate::compare::run_cache`]): changing the report options, or
//!   one shot, makes no run again but those whose inputs changed.
//!
//! The outputs are written into a staging folder and renamed into place with the record of
//! what they are (`.blastlab-outputs.json`), so a run killed midway leaves the previous
//! outputs, or none, never a mixture.

pub mod cache;
pub mod design;

use crate::campaign::{CampaignCalibration, CampaignInput, CampaignReport, CampaignSettings};
use crate::compare::{ModelSettings, RunCacheRef};
use crate::provenance::ContentKey;
use crate::reduce::Window;
use serde::Deserialize;
use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// Why a pipeline cannot be read or run.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error("{path}: cannot read the pipeline: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}, line {line}: {message}")]
    Spec {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{path}: --set {set}: {message}")]
    Set {
        path: PathBuf,
        set: String,
        message: String,
    },
    #[error(transparent)]
    Campaign(#[from] crate::campaign::CampaignError),
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
}

impl crate::error::Blame for PipelineError {
    /// All but a failure to write are the user's input.
    fn is_bad_input(&self) -> bool {
        match self {
            PipelineError::Output(e) => e.is_bad_input(),
            PipelineError::Campaign(e) => e.is_bad_input(),
            _ => true,
        }
    }
}

/// The pipeline file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    #[serde(default)]
    pub inputs: Inputs,
    #[serde(default)]
    pub condition: ConditionStage,
    #[serde(default)]
    pub calibrate: CalibrateStage,
    #[serde(default)]
    pub analyse: AnalyseStage,
    #[serde(default)]
    pub compare: CompareStage,
    #[serde(default)]
    pub report: ReportStage,
    /// A cladding sized for threats (Ch. 6): the `design` output.
    #[serde(default)]
    pub design: Option<design::DesignStage>,
    pub outputs: OutputsStage,
}

/// The records: a campaign folder (found by content) or files, relative to the pipeline file.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    #[serde(default)]
    pub folder: Option<toml::Spanned<String>>,
    #[serde(default)]
    pub files: Vec<toml::Spanned<String>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionStage {
    /// `calibration` (the window stored with the calibration), `auto` (this shot's ring
    /// period) or a duration such as `"64us"`.
    #[serde(default = "default_window")]
    pub window: String,
}

fn default_window() -> String {
    "calibration".into()
}

impl Default for ConditionStage {
    fn default() -> Self {
        ConditionStage {
            window: default_window(),
        }
    }
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum CalibrationFrom {
    /// The direct shots among the inputs (else the store, per rod).
    #[default]
    Campaign,
    /// The newest stored calibration of each shot's rod.
    Store,
    /// `factor`, for every shot.
    Factor,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrateStage {
    #[serde(default)]
    pub from: CalibrationFrom,
    /// Pa per volt of the filtered gauge mean (with `from = "factor"`).
    pub factor: Option<f64>,
    /// The reference pressure of the rod's fit.
    #[serde(default = "default_reference")]
    pub reference: String,
    /// The calibration folder (relative to the pipeline file).
    pub store: Option<String>,
    /// The rod descriptions' folder (relative to the pipeline file).
    pub rods: Option<String>,
}

fn default_reference() -> String {
    "P2".into()
}

impl Default for CalibrateStage {
    fn default() -> Self {
        CalibrateStage {
            from: CalibrationFrom::Campaign,
            factor: None,
            reference: default_reference(),
            store: None,
            rods: None,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalyseStage {
    /// Applied peaks within this fraction of a group's lowest are one blast.
    #[serde(default = "default_tolerance")]
    pub blast_tolerance: f64,
}

fn default_tolerance() -> f64 {
    0.15
}

impl Default for AnalyseStage {
    fn default() -> Self {
        AnalyseStage {
            blast_tolerance: default_tolerance(),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareStage {
    #[serde(default = "yes")]
    pub rppl: bool,
    #[serde(default = "yes")]
    pub fv: bool,
    /// Finite volumes also at 0.8-1.2 times each length.
    #[serde(default = "yes")]
    pub sweep: bool,
    /// The finite volumes' L_cr by bisection on length, per group.
    #[serde(default = "yes")]
    pub bisection: bool,
    /// Cells of the finite-volume bar (default: `auto`, the comparison's
    /// [`crate::compare::DEFAULT_CELLS`]; 100 is the seed's setup).
    pub cells: Option<usize>,
}

impl CompareStage {
    /// The cells the stage's comparison takes.
    pub fn fv_cells(&self) -> crate::compare::FvCells {
        self.cells.map_or(
            crate::compare::DEFAULT_CELLS,
            crate::compare::FvCells::Fixed,
        )
    }
}

fn yes() -> bool {
    true
}

impl Default for CompareStage {
    fn default() -> Self {
        CompareStage {
            rppl: true,
            fv: true,
            sweep: true,
            bisection: true,
            cells: None,
        }
    }
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ReportStage {
    /// Figure files beside the pages: "svg", "png".
    #[serde(default)]
    pub formats: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputsStage {
    /// The output folder (relative to the pipeline file).
    pub dir: toml::Spanned<String>,
    pub want: Vec<Output>,
}

/// What a pipeline can write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Output {
    /// `calibration/ROD.toml` for each rod calibrated on the direct shots.
    Calibration,
    /// `impulses.csv`: each blast shot's applied and transmitted peaks and impulses.
    Impulses,
    /// `brackets.json`: each group's measured L_cr bracket beside the models'.
    Brackets,
    /// A folder per shot: filtered record, traces, plot, reduction.
    Shots,
    /// `summary.md` and `summary.json` (the campaign report).
    Summary,
    /// `report/`: the HTML report.
    Report,
    /// `design.json` and the design charts (`design/*.svg`) of `[design]`.
    Design,
}

/// The stages, in the graph's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    Load,
    Condition,
    Calibrate,
    Analyse,
    Rppl,
    Fv,
    Bracket,
    Report,
    /// The cladding design of `[design]` (no record).
    Design,
}

pub const STAGES: [Stage; 9] = [
    Stage::Load,
    Stage::Condition,
    Stage::Calibrate,
    Stage::Analyse,
    Stage::Rppl,
    Stage::Fv,
    Stage::Bracket,
    Stage::Report,
    Stage::Design,
];

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Load => "load",
            Stage::Condition => "condition",
            Stage::Calibrate => "calibrate",
            Stage::Analyse => "analyse",
            Stage::Rppl => "compare.rppl",
            Stage::Fv => "compare.fv",
            Stage::Bracket => "bracket",
            Stage::Report => "report",
            Stage::Design => "design",
        }
    }
}

impl Output {
    pub const ALL: [Output; 7] = [
        Output::Calibration,
        Output::Impulses,
        Output::Brackets,
        Output::Shots,
        Output::Summary,
        Output::Report,
        Output::Design,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Output::Calibration => "calibration",
            Output::Impulses => "impulses",
            Output::Brackets => "brackets",
            Output::Shots => "shots",
            Output::Summary => "summary",
            Output::Report => "report",
            Output::Design => "design",
        }
    }

    /// Does this output come from the shot records?
    pub fn needs_records(self) -> bool {
        self != Output::Design
    }

    pub fn parse(s: &str) -> Option<Output> {
        Output::ALL.into_iter().find(|o| o.name() == s)
    }

    /// The stages this output needs, given the models the pipeline asks for.
    pub fn stages(self, c: &CompareStage) -> BTreeSet<Stage> {
        use Stage::*;
        if self == Output::Design {
            return [Design].into();
        }
        let mut s: BTreeSet<Stage> = [Load, Condition, Calibrate].into();
        let models = |s: &mut BTreeSet<Stage>| {
            if c.rppl {
                s.insert(Rppl);
            }
            if c.fv {
                s.insert(Fv);
            }
        };
        match self {
            Output::Calibration => {}
            Output::Impulses => {
                s.insert(Analyse);
            }
            Output::Brackets => {
                s.extend([Analyse, Bracket]);
                // the models' L_cr beside the measured bracket
                models(&mut s);
            }
            Output::Shots => {
                s.insert(Analyse);
                models(&mut s);
            }
            Output::Design => {}
            Output::Summary | Output::Report => {
                s.extend([Analyse, Bracket]);
                models(&mut s);
                if self == Output::Report {
                    s.insert(Report);
                }
            }
        }
        s
    }
}

/// A pipeline read from its file, its paths resolved.
#[derive(Debug, Clone)]
pub struct Pipeline {
    pub path: PathBuf,
    pub spec: Spec,
    /// The records (folder or files), resolved.
    pub inputs: Vec<PathBuf>,
    pub out_dir: PathBuf,
    pub store: Option<PathBuf>,
    pub rods: Option<PathBuf>,
}

/// `base/rel` without `.` and `..` components where they can be dropped, so the paths that
/// go into outputs read as the user would write them.
fn resolve(base: &Path, rel: &str) -> PathBuf {
    let joined = base.join(rel);
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if matches!(out.components().next_back(), Some(Component::Normal(_))) {
                    out.pop();
                } else {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

/// Apply `stage.key=value` to the table (the value read as TOML, else as a string); a
/// `--set` that is not of that shape is refused naming the pipeline file at `path`.
fn apply_set(table: &mut toml::Table, set: &str, path: &Path) -> Result<(), PipelineError> {
    let refused = |message: String| PipelineError::Set {
        path: path.to_path_buf(),
        set: set.to_string(),
        message,
    };
    let shape = || refused("expected stage.key=value".to_string());
    let (at, value) = set.split_once('=').ok_or_else(shape)?;
    let (stage, key) = at.trim().split_once('.').ok_or_else(shape)?;
    let value = value.trim();
    let v: toml::Value = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let section = table
        .entry(stage.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(section) = section else {
        return Err(refused(format!("{stage} is not a section")));
    };
    section.insert(key.to_string(), v);
    Ok(())
}

/// Read a pipeline file, with `sets` (`stage.key=value`) applied over it.
pub fn load(path: &Path, sets: &[String]) -> Result<Pipeline, PipelineError> {
    let text = crate::io::read_text(path).map_err(|source| PipelineError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    load_text(path, &text, sets)
}

/// [`load`] on the text of a pipeline that would be at `path` (its paths are relative to
/// `path`'s folder).
pub fn load_text(path: &Path, text: &str, sets: &[String]) -> Result<Pipeline, PipelineError> {
    let text = text.to_string();
    let spec_err = |e: toml::de::Error| PipelineError::Spec {
        path: path.to_path_buf(),
        line: e.span().map_or(1, |s| line_of(&text, s.start)),
        message: e.message().to_string(),
    };
    let mut spec: Spec = toml::from_str(&text).map_err(spec_err)?;
    if !sets.is_empty() {
        let mut table: toml::Table = toml::from_str(&text).map_err(spec_err)?;
        for set in sets {
            apply_set(&mut table, set, path)?;
        }
        let set_err = |message: String| PipelineError::Set {
            path: path.to_path_buf(),
            set: sets.join(" "),
            message,
        };
        // through the text again, so the paths keep their places for the checks below
        let text = toml::to_string(&table).map_err(|e| set_err(e.to_string()))?;
        spec =
            toml::from_str(&text).map_err(|e: toml::de::Error| set_err(e.message().to_string()))?;
        return from_spec(path, &text, spec);
    }
    from_spec(path, &text, spec)
}

/// Check and resolve a parsed pipeline (`text` for the lines of errors).
fn from_spec(path: &Path, text: &str, spec: Spec) -> Result<Pipeline, PipelineError> {
    let base = path.parent().unwrap_or(Path::new("."));
    let err = |span: std::ops::Range<usize>, message: String| PipelineError::Spec {
        path: path.to_path_buf(),
        line: line_of(text, span.start),
        message,
    };
    let mut inputs = Vec::new();
    if let Some(f) = &spec.inputs.folder {
        let p = resolve(base, f.get_ref());
        if !p.is_dir() {
            return Err(err(
                f.span(),
                format!("inputs.folder: {} is not a folder", p.display()),
            ));
        }
        inputs.push(p);
    }
    for f in &spec.inputs.files {
        let p = resolve(base, f.get_ref());
        if !p.is_file() {
            return Err(err(
                f.span(),
                format!("inputs.files: {} does not exist", p.display()),
            ));
        }
        inputs.push(p);
    }
    let records = spec.outputs.want.iter().any(|o| o.needs_records());
    if inputs.is_empty() && records {
        return Err(err(0..0, "inputs: give a folder or files".into()));
    }
    let wants_design = spec.outputs.want.contains(&Output::Design);
    match &spec.design {
        None if wants_design => {
            return Err(err(
                spec.outputs.dir.span(),
                "outputs.want: \"design\" needs a [design] section".into(),
            ))
        }
        Some(d) => {
            d.run().map_err(|m| err(0..0, m.to_string()))?;
        }
        None => {}
    }
    if spec.inputs.folder.is_some() && !spec.inputs.files.is_empty() {
        return Err(err(0..0, "inputs: a folder or files, not both".into()));
    }
    if spec.calibrate.from == CalibrationFrom::Factor
        && !spec
            .calibrate
            .factor
            .is_some_and(|f| f.is_finite() && f > 0.0)
    {
        return Err(err(
            0..0,
            "calibrate: from = \"factor\" needs a positive factor (Pa per volt)".into(),
        ));
    }
    if !(0.0..1.0).contains(&spec.analyse.blast_tolerance) {
        return Err(err(
            0..0,
            "analyse.blast_tolerance: expected a fraction in [0, 1)".into(),
        ));
    }
    // a pipeline file's window is checked before anything runs
    Window::parse(&spec.condition.window)
        .map_err(|m| err(0..0, format!("condition.window: {m}")))?;
    let list = &spec.report.formats;
    formats(list).ok_or_else(|| {
        err(
            0..0,
            format!("report.formats: {list:?}: expected \"svg\" and/or \"png\""),
        )
    })?;
    if spec.outputs.want.is_empty() {
        return Err(err(
            spec.outputs.dir.span(),
            "outputs.want: name at least one output".into(),
        ));
    }
    Ok(Pipeline {
        out_dir: resolve(base, spec.outputs.dir.get_ref()),
        store: spec.calibrate.store.as_deref().map(|s| resolve(base, s)),
        rods: spec.calibrate.rods.as_deref().map(|s| resolve(base, s)),
        path: path.to_path_buf(),
        inputs,
        spec,
    })
}

/// The report's figure formats (`["svg"]`, `["svg", "png"]`); None when one is unknown.
fn formats(list: &[String]) -> Option<crate::report::html::Formats> {
    crate::report::html::Formats::parse(&list.join(","))
}

/// One stage in the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedStage {
    pub stage: &'static str,
    /// "runs", "up to date" (every output needing it is), or "not needed".
    pub status: &'static str,
    pub why: String,
}

/// One output in the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedOutput {
    pub output: &'static str,
    pub key: String,
    pub up_to_date: bool,
    pub why: String,
}

/// What a run will do, before it does it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plan {
    pub pipeline: String,
    pub out_dir: String,
    pub cache_dir: String,
    pub outputs: Vec<PlannedOutput>,
    pub stages: Vec<PlannedStage>,
    #[serde(skip)]
    parts: Vec<(Output, Vec<(String, String)>)>,
    #[serde(skip)]
    input_hashes: Vec<(String, String)>,
}

impl Plan {
    pub fn runs(&self) -> bool {
        self.outputs.iter().any(|o| !o.up_to_date)
    }

    /// The plan as a person reads it.
    pub fn text(&self) -> String {
        let mut s = format!(
            "plan of {} (outputs in {}, cache in {}):\n",
            self.pipeline, self.out_dir, self.cache_dir
        );
        for o in &self.outputs {
            s += &format!(
                "  output {:<12} {}\n",
                o.output,
                if o.up_to_date {
                    "up to date: left as it is".to_string()
                } else {
                    format!("written: {}", o.why)
                }
            );
        }
        for st in &self.stages {
            s += &format!("  stage  {:<12} {:<11} {}\n", st.stage, st.status, st.why);
        }
        s
    }
}

/// The record of an output folder: each output's key, the parts of the key and its files.
pub const OUTPUTS_RECORD: &str = ".blastlab-outputs.json";

#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct OutputsRecord {
    blastlab_version: String,
    outputs: std::collections::BTreeMap<String, RecordedOutput>,
    /// The input records the outputs were made from (path and sets, SHA-256), to name the
    /// ones that changed.
    #[serde(default)]
    inputs: Vec<(String, String)>,
    /// The files and folders besides the records the reductions read (a rod description, a
    /// calibration store's folder, a material file) with their states
    /// ([`crate::provenance::path_state`]) when the outputs were made.
    #[serde(default)]
    reads: Vec<(String, String)>,
}

/// The states now of the paths `reads` names.
fn read_states<'a>(reads: impl IntoIterator<Item = &'a str>) -> Vec<(String, String)> {
    reads
        .into_iter()
        .map(|p| (p.to_string(), crate::provenance::path_state(Path::new(p))))
        .collect()
}

/// The key part of what the reductions read besides the records.
fn reads_key(states: &[(String, String)]) -> String {
    let mut k = ContentKey::new("reads");
    for (p, s) in states {
        k.text(p).text(s);
    }
    k.finish()
}

/// An output's key from its parts.
fn output_key(o: Output, parts: &[(String, String)]) -> String {
    let mut k = ContentKey::new(o.name());
    for (n, v) in parts {
        k.text(n).text(v);
    }
    k.finish()
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct RecordedOutput {
    key: String,
    parts: Vec<(String, String)>,
    files: Vec<(String, String)>,
}

impl OutputsRecord {
    fn load(dir: &Path) -> OutputsRecord {
        crate::io::read_text(&dir.join(OUTPUTS_RECORD))
            .ok()
            .and_then(|t| serde_json::from_str::<OutputsRecord>(&t).ok())
            .filter(|m| m.blastlab_version == crate::BUILD)
            .unwrap_or_default()
    }
}

/// Every file under `dir` (relative, sorted), but the record and the marker.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = crate::io::files_under(dir);
    out.retain(|f| f != OUTPUTS_RECORD && f != crate::io::MARKER);
    out
}

/// Which inputs changed between two lists of (input, hash): "F1 changed, F2 new, F3 gone".
fn input_changes(before: &[(String, String)], now: &[(String, String)]) -> String {
    let short = |f: &str| {
        let path = f.split(' ').next().unwrap_or(f);
        Path::new(path)
            .file_name()
            .map_or(path.to_string(), |n| n.to_string_lossy().to_string())
    };
    let mut out = Vec::new();
    for (f, h) in now {
        match before.iter().find(|(g, _)| g == f) {
            None => out.push(format!("{} new", short(f))),
            Some((_, k)) if k != h => out.push(format!("{} changed", short(f))),
            _ => {}
        }
    }
    for (g, _) in before {
        if !now.iter().any(|(f, _)| f == g) {
            out.push(format!("{} gone", short(g)));
        }
    }
    if out.is_empty() {
        "the same records, read from elsewhere".into()
    } else {
        out.join(", ")
    }
}

/// The outputs asked for: `only` when given, else the pipeline's `want`.
pub fn wanted(p: &Pipeline, only: &[Output]) -> Vec<Output> {
    let mut w: Vec<Output> = if only.is_empty() {
        p.spec.outputs.want.clone()
    } else {
        only.to_vec()
    };
    w.sort();
    w.dedup();
    w
}

/// The settings of a stage, as key material.
fn stage_settings(p: &Pipeline, s: Stage) -> String {
    let sp = &p.spec;
    match s {
        Stage::Load => String::new(),
        Stage::Condition => format!("{:?}", sp.condition),
        Stage::Calibrate => format!("{:?} {:?} {:?}", sp.calibrate, p.store, p.rods),
        Stage::Analyse => format!("{:?}", sp.analyse),
        Stage::Rppl => "rppl".into(),
        Stage::Fv => format!(
            "{:?} {:?} {:?}",
            sp.compare.fv_cells(),
            sp.compare.sweep,
            sp.compare.bisection
        ),
        Stage::Bracket => format!("{:?}", sp.analyse.blast_tolerance),
        Stage::Report => format!("{:?}", sp.report),
        Stage::Design => format!("{:?}", sp.design),
    }
}

/// The plan of a run: which outputs are up to date, which stages run and why. Hashes the
/// input records (the outputs' keys are made of their contents); loads nothing else.
pub fn plan(p: &Pipeline, only: &[Output], cache_dir: &Path) -> Result<Plan, PipelineError> {
    let wanted = wanted(p, only);
    if wanted.contains(&Output::Design) && p.spec.design.is_none() {
        return Err(PipelineError::Spec {
            path: p.path.clone(),
            line: 1,
            message: "--only design: the pipeline has no [design] section to size a cladding from"
                .into(),
        });
    }
    let files = if wanted.iter().any(|o| o.needs_records()) {
        if p.inputs.is_empty() {
            return Err(PipelineError::Spec {
                path: p.path.clone(),
                line: 1,
                message: "inputs: give a folder or files for the outputs asked for".into(),
            });
        }
        CampaignInput::from_paths(&p.inputs)?.files
    } else {
        Vec::new()
    };
    let records = cache::DirCache::of(cache_dir, "records");
    let mut unseen = Vec::new();
    let mut hashes: Vec<(String, String)> = files
        .iter()
        .map(|(f, sets)| {
            let sha = crate::provenance::sha256_file(f).map_err(|source| {
                crate::campaign::CampaignError::Hash {
                    path: f.clone(),
                    source,
                }
            })?;
            // the campaign's key of the record's header (campaign::load_input)
            let key = crate::reduce::stored::record_key_of(f, &sha, sets);
            if !records.holds(&key) {
                unseen.push(
                    f.file_name()
                        .map_or(f.display().to_string(), |n| n.to_string_lossy().to_string()),
                );
            }
            Ok((format!("{} {sets:?}", f.display()), sha))
        })
        .collect::<Result<_, PipelineError>>()?;
    hashes.sort();
    unseen.sort();
    let inputs_key = {
        let mut k = ContentKey::new("inputs");
        for (f, h) in &hashes {
            k.text(f).text(h);
        }
        k.finish()
    };
    // the folder is checked for being blastlab's before anything in it is listed
    crate::io::check_output_dir(&p.out_dir)?;
    let record = OutputsRecord::load(&p.out_dir);
    // what the last run's reductions read besides the records, as it is now
    let reads_now = read_states(record.reads.iter().map(|r| r.0.as_str()));
    let reads_part = reads_key(&reads_now);
    // files no recorded output owns (a stale or foreign file) make the folder not ours
    let owned: BTreeSet<&str> = record
        .outputs
        .values()
        .flat_map(|e| e.files.iter().map(|f| f.0.as_str()))
        .collect();
    let strays = files_under(&p.out_dir)
        .iter()
        .any(|f| !owned.contains(f.as_str()));
    let mut outputs = Vec::new();
    let mut parts_of = Vec::new();
    let mut running: BTreeSet<Stage> = BTreeSet::new();
    let mut needed: BTreeSet<Stage> = BTreeSet::new();
    for &o in &wanted {
        let stages = o.stages(&p.spec.compare);
        let mut parts = vec![("blastlab".to_string(), crate::BUILD.to_string())];
        if o.needs_records() {
            parts.push(("inputs".to_string(), inputs_key.clone()));
            parts.push(("read".to_string(), reads_part.clone()));
        }
        for &s in &stages {
            let mut k = ContentKey::new("stage settings");
            k.text(&stage_settings(p, s));
            parts.push((s.name().to_string(), k.finish()));
        }
        let key = output_key(o, &parts);
        let prev = record.outputs.get(o.name());
        // (an output may hold no file: the calibration of a campaign with no direct shot)
        let files_ok = prev.is_some_and(|e| {
            e.files.iter().all(|(rel, sha)| {
                crate::provenance::sha256_file(&p.out_dir.join(rel)).is_ok_and(|h| &h == sha)
            })
        });
        let up_to_date = prev.is_some_and(|e| e.key == key) && files_ok && !strays;
        let why = match prev {
            _ if up_to_date => String::new(),
            None => "not written before".into(),
            Some(e) if e.key != key => {
                let changed: Vec<&str> = parts
                    .iter()
                    .filter(|(n, v)| !e.parts.iter().any(|(m, w)| m == n && w == v))
                    .map(|(n, _)| n.as_str())
                    .collect();
                if changed.is_empty() {
                    "its stages changed".into()
                } else {
                    let mut why = format!("changed since it was written: {}", changed.join(", "));
                    if changed.contains(&"inputs") && !record.inputs.is_empty() {
                        why += &format!(" ({})", input_changes(&record.inputs, &hashes));
                    }
                    if changed.contains(&"read") {
                        let what: Vec<&str> = record
                            .reads
                            .iter()
                            .zip(&reads_now)
                            .filter(|(a, b)| a.1 != b.1)
                            .map(|(a, _)| a.0.as_str())
                            .collect();
                        why += &format!(" ({} changed)", what.join(", "));
                    }
                    why
                }
            }
            Some(_) if !files_ok => "its files in the output folder were changed or removed".into(),
            Some(_) => "the output folder holds files no output wrote".into(),
        };
        needed.extend(stages.iter().copied());
        if !up_to_date {
            running.extend(stages.iter().copied());
        }
        outputs.push(PlannedOutput {
            output: o.name(),
            key,
            up_to_date,
            why,
        });
        parts_of.push((o, parts));
    }
    let fv_note = if running.contains(&Stage::Fv) {
        let runs = cache::DirCache::new(cache_dir).kept();
        format!(
            "; each finite-volume run is taken from the cache when its inputs are those of a kept run ({runs} kept)"
        )
    } else {
        String::new()
    };
    let shot_note = if running.contains(&Stage::Load) {
        let shots = cache::DirCache::of(cache_dir, "shots").kept();
        let kept = |others: &str| {
            format!("{others} reduction is taken from the cache when its calibration, specimen, rod and settings are those of a kept one ({shots} kept)")
        };
        match unseen.len() {
            0 => format!("; no record is new or changed: {}", kept("each shot's")),
            n if n == files.len() => {
                format!("; all {n} records are new or changed: each is read and reduced")
            }
            n => format!(
                "; {n} of {} records new or changed, read and reduced ({}); {}",
                files.len(),
                unseen.join(", "),
                kept("each other shot's")
            ),
        }
    } else {
        String::new()
    };
    let stages = STAGES
        .iter()
        .map(|&s| {
            let users: Vec<&str> = wanted
                .iter()
                .filter(|o| o.stages(&p.spec.compare).contains(&s))
                .map(|o| o.name())
                .collect();
            let (status, why) = if running.contains(&s) {
                let mut why = format!("for {}", users.join(", "));
                if s == Stage::Fv {
                    why += &fv_note;
                }
                if s == Stage::Load {
                    why += &shot_note;
                }
                ("runs", why)
            } else if needed.contains(&s) {
                ("up to date", format!("{} up to date", users.join(", ")))
            } else {
                let why = match s {
                    Stage::Rppl | Stage::Fv if !p.spec.compare.rppl || !p.spec.compare.fv => {
                        "switched off in [compare] or not needed by the outputs asked for"
                    }
                    _ => "no output asked for needs it",
                };
                ("not needed", why.to_string())
            };
            PlannedStage {
                stage: s.name(),
                status,
                why,
            }
        })
        .collect();
    Ok(Plan {
        pipeline: p.path.display().to_string(),
        out_dir: p.out_dir.display().to_string(),
        cache_dir: cache_dir.display().to_string(),
        outputs,
        stages,
        parts: parts_of,
        input_hashes: hashes,
    })
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    pub plan: Plan,
    /// The campaign report, when a stage ran.
    #[serde(skip)]
    pub report: Option<CampaignReport>,
    pub fv_runs_from_cache: usize,
    pub fv_runs_made: usize,
    /// Shots' reductions taken from the cache, and made (and kept).
    pub shots_from_cache: usize,
    pub shots_reduced: usize,
    /// Records read for a header not kept (a new or changed record).
    pub records_read: usize,
    pub out_dir: String,
}

/// The cache folder's stores: finite-volume runs, shots' reductions, records' headers.
#[derive(Debug, Clone)]
pub struct Stores {
    pub runs: Arc<cache::DirCache>,
    pub shots: Arc<cache::DirCache>,
    pub records: Arc<cache::DirCache>,
}

impl Stores {
    pub fn new(cache_dir: &Path) -> Stores {
        Stores {
            runs: Arc::new(cache::DirCache::new(cache_dir)),
            shots: Arc::new(cache::DirCache::of(cache_dir, "shots")),
            records: Arc::new(cache::DirCache::of(cache_dir, "records")),
        }
    }
}

/// The campaign settings the pipeline's stages give for the stages in `run`, with the
/// cache's stores.
pub fn settings(p: &Pipeline, run: &BTreeSet<Stage>, stores: &Stores) -> CampaignSettings {
    let sp = &p.spec;
    let calibration = match sp.calibrate.from {
        CalibrationFrom::Factor => {
            CampaignCalibration::Given(crate::calibration::choose::CalibrationChoice::Factor(
                sp.calibrate.factor.unwrap_or(0.0),
            ))
        }
        CalibrationFrom::Store => {
            CampaignCalibration::Given(crate::calibration::choose::CalibrationChoice::Store(
                crate::calibration::choose::store_dir(p.store.as_deref()),
            ))
        }
        CalibrationFrom::Campaign => CampaignCalibration::Auto {
            store: crate::calibration::choose::store_dir(p.store.as_deref()),
        },
    };
    let mut models = ModelSettings::none();
    models.rppl = sp.compare.rppl && run.contains(&Stage::Rppl);
    models.fv = sp.compare.fv && run.contains(&Stage::Fv);
    sp.compare.fv_cells().apply(&mut models);
    if models.fv && sp.compare.sweep {
        models.sweep = crate::compare::SWEEP.to_vec();
    }
    if run.contains(&Stage::Report) {
        models.xt_rows = crate::report::XT_ROWS;
    }
    models.cache = RunCacheRef::new(stores.runs.clone());
    CampaignSettings {
        calibration,
        reference: sp.calibrate.reference.clone(),
        window: Window::parse(&sp.condition.window).unwrap_or(Window::Calibration),
        models,
        blast_tolerance: sp.analyse.blast_tolerance,
        fv_bisection: sp.compare.bisection
            && run.contains(&Stage::Bracket)
            && run.contains(&Stage::Fv),
        rods_dir: p.rods.clone(),
        keep_traces: true,
        calibration_only: !run.contains(&Stage::Analyse),
        progress: crate::progress::ProgressRef::default(),
        reductions: RunCacheRef::new(stores.shots.clone()),
        records: RunCacheRef::new(stores.records.clone()),
    }
}

/// Run the pipeline for `only` (all its outputs when empty), with the cache in `cache_dir`;
/// `progress` hears of each phase.
///
/// ```
/// use blastlab::pipeline::{load_text, run};
/// // one shot of the bundled campaign with the RPPL model: reduced once; run again, its
/// // output is up to date and nothing runs
/// let out = tempfile::tempdir()?;
/// let text = format!(
///     "[inputs]\nfiles = [\"../fixtures/twin/F480-L76.h5\"]\n\
///      [calibrate]\nfrom = \"factor\"\nfactor = 6.11e5\n\
///      [compare]\nfv = false\n\
///      [outputs]\ndir = {:?}\nwant = [\"impulses\"]\n",
///     out.path().join("result")
/// );
/// let p = load_text("pipelines/example.toml".as_ref(), &text, &[])?;
/// let cache = out.path().join("cache");
/// let first = run(&p, &[], &cache, Default::default())?;
/// assert_eq!(first.shots_reduced, 1);
/// assert!(out.path().join("result/impulses.csv").is_file());
/// let again = run(&p, &[], &cache, Default::default())?;
/// assert!(again.plan.outputs.iter().all(|o| o.up_to_date));
/// assert_eq!(again.shots_reduced, 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(
    p: &Pipeline,
    only: &[Output],
    cache_dir: &Path,
    progress: crate::progress::ProgressRef,
) -> Result<RunSummary, PipelineError> {
    let plan = plan(p, only, cache_dir)?;
    let mut summary = RunSummary {
        out_dir: p.out_dir.display().to_string(),
        report: None,
        fv_runs_from_cache: 0,
        fv_runs_made: 0,
        shots_from_cache: 0,
        shots_reduced: 0,
        records_read: 0,
        plan,
    };
    if !summary.plan.runs() {
        return Ok(summary);
    }
    let run_stages: BTreeSet<Stage> = summary
        .plan
        .parts
        .iter()
        .flat_map(|(o, _)| o.stages(&p.spec.compare))
        .collect();
    let stores = Stores::new(cache_dir);
    let report = if run_stages.contains(&Stage::Load) {
        let mut settings = settings(p, &run_stages, &stores);
        settings.progress = progress.clone();
        let input = CampaignInput::from_paths(&p.inputs)?;
        Some(crate::campaign::run(&input, &settings)?)
    } else {
        None
    };
    let count = |c: &std::sync::atomic::AtomicUsize| c.load(std::sync::atomic::Ordering::Relaxed);
    summary.fv_runs_from_cache = count(&stores.runs.hits);
    summary.fv_runs_made = count(&stores.runs.stored);
    summary.shots_from_cache = count(&stores.shots.hits);
    summary.shots_reduced = count(&stores.shots.misses);
    summary.records_read = count(&stores.records.misses);
    // every output asked for is written (the ones up to date too: the folder is replaced
    // whole); outputs written before but not asked for this time are carried over
    progress.begin("write", summary.plan.parts.len() as u64);
    let previous = OutputsRecord::load(&p.out_dir);
    let stage = crate::io::Staged::new(&p.out_dir)?;
    // what this run's reductions read, as it was when they read it (the key part the plan
    // will compare against next time)
    let reads = match &report {
        Some(r) => read_states(r.reads.iter().filter_map(|p| p.to_str())),
        None => previous.reads.clone(),
    };
    let mut record = OutputsRecord {
        blastlab_version: crate::BUILD.to_string(),
        inputs: summary.plan.input_hashes.clone(),
        reads: reads.clone(),
        ..OutputsRecord::default()
    };
    for (o, parts) in &summary.plan.parts {
        let mut parts = parts.clone();
        for (n, v) in &mut parts {
            if n == "read" {
                *v = reads_key(&reads);
            }
        }
        let before = files_under(stage.path());
        write_output(&stage, *o, report.as_ref(), &p.spec)?;
        let files = files_under(stage.path())
            .into_iter()
            .filter(|f| !before.contains(f))
            .map(|f| {
                let sha =
                    crate::provenance::sha256_file(&stage.path().join(&f)).map_err(|source| {
                        crate::io::OutputError::Io {
                            path: stage.path().join(&f),
                            source,
                        }
                    })?;
                Ok((f, sha))
            })
            .collect::<Result<Vec<_>, crate::io::OutputError>>()?;
        record.outputs.insert(
            o.name().to_string(),
            RecordedOutput {
                key: output_key(*o, &parts),
                parts,
                files,
            },
        );
        progress.advance("write");
    }
    for (name, e) in &previous.outputs {
        if record.outputs.contains_key(name) {
            continue;
        }
        let mut ok = true;
        for (rel, sha) in &e.files {
            let (from, to) = (p.out_dir.join(rel), stage.path().join(rel));
            let same = crate::provenance::sha256_file(&from).is_ok_and(|h| &h == sha);
            if !same || to.exists() {
                ok = false;
                break;
            }
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(|source| crate::io::OutputError::Io {
                    path: parent.to_path_buf(),
                    source,
                })?;
            }
            std::fs::copy(&from, &to).map_err(|source| crate::io::OutputError::Io {
                path: to.clone(),
                source,
            })?;
        }
        if ok {
            record.outputs.insert(name.clone(), e.clone());
        }
    }
    let text =
        serde_json::to_string_pretty(&record).map_err(|e| crate::io::OutputError::Render {
            path: p.out_dir.join(OUTPUTS_RECORD),
            problem: e.to_string(),
        })?;
    stage.write(OUTPUTS_RECORD, &(text + "\n"))?;
    stage.commit()?;
    progress.end("write");
    summary.report = report;
    Ok(summary)
}

/// Write one output into the staging folder (`r`: the campaign, when a record output runs).
fn write_output(
    stage: &crate::io::Staged,
    o: Output,
    r: Option<&CampaignReport>,
    spec: &Spec,
) -> Result<(), crate::io::OutputError> {
    use crate::report::campaign as rc;
    let render = |file: &str, problem: String| crate::io::OutputError::Render {
        path: stage.path().join(file),
        problem,
    };
    if o == Output::Design {
        let d = spec
            .design
            .as_ref()
            .ok_or_else(|| render("design.json", "no [design] section".into()))?
            .run()
            .map_err(|m| render("design.json", m.to_string()))?;
        let json =
            serde_json::to_string_pretty(&d).map_err(|e| render("design.json", e.to_string()))?;
        stage.write("design.json", &(json + "\n"))?;
        let charts = crate::report::design_charts::design_charts(
            &d.foam,
            &d.structure,
            &d.threats,
            &d.blasts,
            d.required_length_m,
        )
        .map_err(|e| render("design", e.to_string()))?;
        for (name, text) in charts {
            stage.write(&format!("design/{name}"), &text)?;
        }
        return Ok(());
    }
    let r = r.ok_or_else(|| render(o.name(), "the campaign did not run".into()))?;
    match o {
        Output::Calibration => rc::write_calibrations(stage, r),
        Output::Impulses => {
            stage.write("impulses.csv", &rc::impulses_csv(r))?;
            Ok(())
        }
        Output::Brackets => {
            let json = serde_json::to_string_pretty(&r.groups)
                .map_err(|e| render("brackets.json", e.to_string()))?;
            stage.write("brackets.json", &(json + "\n"))?;
            Ok(())
        }
        Output::Shots => rc::write_shots(stage, r),
        Output::Summary => rc::write_summary(stage, r),
        Output::Report => {
            let formats = formats(&spec.report.formats).unwrap_or_default();
            crate::report::html::write_campaign(r, &stage.path().join("report"), formats)?;
            Ok(())
        }
        Output::Design => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_without_dot_dot() {
        assert_eq!(
            resolve(Path::new("pipelines"), "../fixtures/twin"),
            PathBuf::from("fixtures/twin")
        );
        assert_eq!(resolve(Path::new(""), "../x"), PathBuf::from("../x"));
        assert_eq!(resolve(Path::new("/a/b"), "./c"), PathBuf::from("/a/b/c"));
    }

    /// Each output needs only its part of the graph: impulses no model, calibration no
    /// analysis, brackets no report.
    #[test]
    fn outputs_need_only_their_stages() {
        let c = CompareStage::default();
        let imp = Output::Impulses.stages(&c);
        assert!(
            imp.contains(&Stage::Analyse)
                && !imp.contains(&Stage::Fv)
                && !imp.contains(&Stage::Rppl)
        );
        let cal = Output::Calibration.stages(&c);
        assert!(!cal.contains(&Stage::Analyse));
        let br = Output::Brackets.stages(&c);
        assert!(br.contains(&Stage::Fv) && !br.contains(&Stage::Report));
        assert!(Output::Report.stages(&c).contains(&Stage::Report));
        let no_fv = CompareStage { fv: false, ..c };
        assert!(!Output::Summary.stages(&no_fv).contains(&Stage::Fv));
    }
}
