//! The pipeline file: its sections (one a stage), the outputs and the stages they need, read
//! with `--set` over it, checked and its paths resolved against the file's folder.

use super::{design, PipelineError};
use crate::reduce::Window;
use serde::Deserialize;
use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};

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
    crate::dsp::condition::UPSTREAM_CHANNEL.into()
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
    /// With `run --watch`: the files of the watched folder written to their end; a file of
    /// it not among them (still being written) is not read. None: every file.
    pub settled: Option<crate::campaign::watch::Settled>,
}

impl Pipeline {
    /// The pipeline with its compare stage off (no model, no L_cr search): the first pass of
    /// a watched folder's round.
    pub fn without_models(&self) -> Pipeline {
        let mut p = self.clone();
        p.spec.compare.rppl = false;
        p.spec.compare.fv = false;
        p.spec.compare.bisection = false;
        p
    }

    /// The records of the inputs ([`crate::campaign::CampaignInput::from_paths`]), of the settled files only
    /// when a folder is watched.
    pub fn records(
        &self,
    ) -> Result<crate::campaign::CampaignInput, crate::campaign::CampaignError> {
        let mut input = crate::campaign::CampaignInput::from_paths(&self.inputs)?;
        if let Some(s) = &self.settled {
            input.retain_files(|p| s.keeps(p));
        }
        Ok(input)
    }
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

impl Spec {
    /// What the pipeline asks of its campaign, in the resolver's words
    /// ([`crate::request::CampaignAsked`], spelled as the file's keys): the stages for which
    /// `runs` is true run (a model whose stage does not run is not asked for); the store
    /// and the rods' folders are the [`Pipeline`]'s, set by the caller.
    pub fn asked(&self, runs: impl Fn(Stage) -> bool) -> crate::request::CampaignAsked {
        use crate::request::{Asked, CampaignAsked, Spelling};
        let c = &self.compare;
        let models = [("rppl", c.rppl, Stage::Rppl), ("fv", c.fv, Stage::Fv)]
            .into_iter()
            .filter(|&(_, on, stage)| on && runs(stage))
            .map(|(name, ..)| name.to_string())
            .collect();
        CampaignAsked {
            shots: Asked {
                factor: (self.calibrate.from == CalibrationFrom::Factor)
                    .then_some(self.calibrate.factor)
                    .flatten(),
                calibrate_here: self.calibrate.from == CalibrationFrom::Campaign,
                reference: self.calibrate.reference.clone(),
                models,
                sweep: c.sweep,
                cells: c.cells.map(|n| n.to_string()),
                window: self.condition.window.clone(),
                // a pipeline's figures carry the linear budget (`reduce --uncertainty mc`
                // for a Monte Carlo of one shot)
                uncertainty: "linear".into(),
                keep_traces: true,
                xt_rows: runs(Stage::Report),
                ..Asked::new(Spelling::PipelineKeys)
            },
            blast_tolerance: self.analyse.blast_tolerance,
            bisection: c.bisection && runs(Stage::Bracket) && runs(Stage::Fv),
            // a pipeline's groups carry the RPPL's band; the finite volumes' (hundreds of
            // runs a group) is `campaign --fv-spread`
            fv_spread: None,
            strict: false,
        }
    }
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
    // and everything else the campaign takes, by the rule every front end's input meets
    spec.asked(|_| true)
        .campaign()
        .map_err(|e| err(0..0, e.to_string()))?;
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
        settled: None,
    })
}

/// The report's figure formats (`["svg"]`, `["svg", "png"]`); None when one is unknown.
pub(super) fn formats(list: &[String]) -> Option<crate::report::html::Formats> {
    crate::report::html::Formats::parse(&list.join(","))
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

    /// A pipeline's settings meet the rule the flags and the keywords meet (the resolver's):
    /// five cells, which `--cells 5` refuses, are refused at load (they ran before), and an
    /// implausible factor as `--factor 1e300` is; a model whose stage does not run is not
    /// asked for.
    #[test]
    fn a_pipeline_meets_the_resolvers_rule() {
        let text = std::fs::read_to_string("pipelines/campaign.toml").unwrap();
        let path = Path::new("pipelines/campaign.toml");
        let five = load_text(path, &text, &["compare.cells=5".into()]).unwrap_err();
        assert!(
            five.to_string().ends_with(
                "compare.cells \"5\": expected 10 to 20000 cells, or auto[:TOL] (e.g. auto:0.5%)"
            ),
            "{five}"
        );
        let huge = load_text(
            path,
            &text,
            &[
                "calibrate.from=\"factor\"".into(),
                "calibrate.factor=1e300".into(),
            ],
        )
        .unwrap_err();
        assert!(huge.to_string().contains("1e300"), "{huge}");
        let p = load_text(path, &text, &["compare.cells=100".into()]).unwrap();
        let asked = p.spec.asked(|s| s != Stage::Fv);
        assert_eq!(asked.shots.models, ["rppl"]);
        assert!(!asked.bisection);
        let s = asked.campaign().unwrap();
        assert_eq!(s.models.cells, crate::compare::FvCells::Fixed(100));
        assert!(s.models.rppl && !s.models.fv);
    }
}
