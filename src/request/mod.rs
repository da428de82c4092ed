//! What a user asked for, resolved once into what runs.
//!
//! The front ends (the command line's flags, the Python package's keywords, a pipeline
//! file's keys) each translate their own syntax into an [`Asked`] (a shot's reduction) or a
//! [`CampaignAsked`] (a folder of shots), with the words as the user gave them; this room
//! checks them, in one place and one order, and turns them into the settings the library
//! runs with ([`ReduceSettings`], [`CampaignSettings`]). A refusal names the input in the
//! front end's own spelling ([`Spelling`]: `--window`, `window`, `condition.window`), so a
//! user reads back what they typed.
//!
//! The model is ripgrep's: raw arguments resolved once into what the search runs with, and
//! nothing downstream parsing words again.
//!
//! The order of the checks is the calibration, the window, the models and their cells, the
//! uncertainty; a campaign checks its blast tolerance before them (as it always did) and
//! the cells of its finite-volume band after: with several mistakes at once the first in
//! that order is named. A bar shot's words ([`BarAsked`]) are checked against its record in
//! the order `shpb` always checked them, and a rod's calibration ([`CalibrationAsked`])
//! checks its window before its files.
//!
//! Beside the resolution, the commands' whole jobs, each with its JSON and its text as
//! `Display`: [`ReductionJob`] (`reduce FILE...`), [`CampaignJob`] (`campaign`, and the
//! rounds of a watched folder), [`BarJob`] (`shpb`), [`CalibrationAsked::run`]
//! (`calibrate`).

#![warn(missing_docs)]

mod bar;
mod calibration;
mod campaign;
mod fsi;
mod model;
mod quantity;
mod reduction;
mod tube;

pub use bar::{BarAsked, BarDone, BarJob};
pub use calibration::{Calibrated, CalibrationAsked};
pub use campaign::{CampaignJob, Campaigned};
pub use fsi::{FsiAsked, FsiDone, FsiJob, FsiTube};
pub use model::{FvAsked, FvDone, FvJob, RpplAsked, RpplDone};
pub use quantity::{Given, Implausible};
pub use reduction::{threat, Reduced, ReductionJob};
pub use tube::{MatchDone, MatchJob, TubeAsked, TubeDone, TubeJob, TubeRunJob};

use crate::calibration::choose::{store_dir, CalibrationChoice, ChooseError};
use crate::campaign::{CampaignCalibration, CampaignSettings};
use crate::compare::{FvCells, FvCellsError, ModelSettings, UnknownModel};
use crate::dsp::window::{Window, WindowError};
use crate::physics::work::Limits;
use crate::reduce::uncertainty::Method;
use crate::reduce::ReduceSettings;
use crate::report::html::Formats;
use std::path::PathBuf;

/// How a front end spells its inputs, for the refusals' words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spelling {
    /// The command line: `--blast-tolerance`.
    Flags,
    /// The Python package: `blast_tolerance`.
    Keywords,
    /// A pipeline file: `analyse.blast_tolerance`.
    PipelineKeys,
}

/// An input the resolver checks, named by [`Spelling::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// The moving-average window.
    Window,
    /// The models to compare with.
    Models,
    /// The finite volumes' cells.
    Cells,
    /// How the uncertainties are propagated.
    Uncertainty,
    /// A campaign's blast tolerance.
    BlastTolerance,
    /// The cells of a campaign's finite-volume band.
    FvSpread,
    /// The report's figure files.
    Format,
    /// A threat to compare the applied pressure with.
    Threat,
    /// A bar shot's specimen, `LENGTH:DIAMETER`.
    Specimen,
    /// The specimen's length.
    SpecimenLength,
    /// The specimen's diameter.
    SpecimenDiameter,
    /// The specimen's density.
    Density,
    /// A bar shot's mode.
    Mode,
    /// A bar shot's stress method.
    BarMethod,
    /// A bar shot's dispersion correction.
    Dispersion,
    /// A bar shot's alignment bound.
    AlignBound,
    /// A foam's densification strain for its material file.
    EpsD,
    /// The input files.
    Files,
    /// A material: a library name or a material file.
    Material,
    /// A specimen's length (a model's bar, a coupled bar, a gas column).
    Length,
    /// The end of a model's window.
    TEnd,
    /// A model's load at its loaded face.
    Load,
    /// A rigid impactor at the loaded face instead of a load.
    Impactor,
    /// The distal end of a finite-volume bar.
    Boundary,
    /// The stress a bar starts at.
    InitialStress,
    /// The times of a run's profiles.
    Profiles,
    /// A foam's tensile strength, in place of the material's.
    TensileStrength,
    /// The distal end's bond, in place of the material's.
    Bond,
    /// The permanent strain past which a cell is crushed, in place of the material's.
    CrushedStrain,
    /// A foam's density for the RPPL model.
    Rho,
    /// A foam's plateau stress for the RPPL model.
    Sigma0,
    /// A run's work and memory limits.
    Work,
    /// The sample rate of a model's answer.
    Rate,
    /// A tube's gauges.
    Gauge,
    /// A target for the tube to match.
    Match,
    /// The tube the foam stands at the end of.
    Tube,
    /// The foam model of a coupled run.
    FoamModel,
    /// A folder for charts.
    Out,
}

impl Spelling {
    /// `key` as this front end spells it.
    pub fn name(self, key: Key) -> &'static str {
        use Key::*;
        match (self, key) {
            (Spelling::Flags, Specimen) => "--specimen",
            (Spelling::Flags, SpecimenLength) => "--specimen length",
            (Spelling::Flags, SpecimenDiameter) => "--specimen diameter",
            (Spelling::Flags, Density) => "--density",
            (Spelling::Flags, Mode) => "--mode",
            (Spelling::Flags, BarMethod) => "--method",
            (Spelling::Flags, Dispersion) => "--dispersion",
            (Spelling::Flags, AlignBound) => "--align-bound",
            (Spelling::Flags, EpsD) => "--eps-d",
            (Spelling::Flags, Files) => "FILES",
            (Spelling::Flags, Material) => "--material",
            (Spelling::Flags, Length) => "--length",
            (Spelling::Flags, TEnd) => "--t-end",
            (Spelling::Flags, Load) => "--load",
            (Spelling::Flags, Impactor) => "--impactor",
            (Spelling::Flags, Boundary) => "--boundary",
            (Spelling::Flags, InitialStress) => "--initial-stress",
            (Spelling::Flags, Profiles) => "--profiles",
            (Spelling::Flags, TensileStrength) => "--tensile-strength",
            (Spelling::Flags, Bond) => "--bond",
            (Spelling::Flags, CrushedStrain) => "--crushed-strain",
            (Spelling::Flags, Rho) => "--rho",
            (Spelling::Flags, Sigma0) => "--sigma0",
            (Spelling::Flags, Work) => "--max-work and --max-memory",
            (Spelling::Flags, Rate) => "--rate",
            (Spelling::Flags, Gauge) => "--gauge",
            (Spelling::Flags, Match) => "--match",
            (Spelling::Flags, Tube) => "--tube",
            (Spelling::Flags, FoamModel) => "--foam-model",
            (Spelling::Flags, Out) => "--out",
            (_, Material) => "material",
            (_, Length) => "length",
            (_, TEnd) => "t_end",
            (_, Load) => "load",
            (_, Impactor) => "impactor",
            (_, Boundary) => "boundary",
            (_, InitialStress) => "initial_stress",
            (_, Profiles) => "profiles",
            (_, TensileStrength) => "tensile_strength",
            (_, Bond) => "bond",
            (_, CrushedStrain) => "crushed_strain",
            (_, Rho) => "rho",
            (_, Sigma0) => "sigma0",
            (_, Work) => "max_work and max_memory",
            (_, Rate) => "rate",
            (_, Gauge) => "gauges",
            (_, Match) => "target",
            (_, Tube) => "tube",
            (_, FoamModel) => "foam_model",
            (_, Out) => "out",
            (_, Specimen) => "specimen",
            (_, SpecimenLength) => "specimen length",
            (_, SpecimenDiameter) => "specimen diameter",
            (_, Density) => "density",
            (_, Mode) => "mode",
            (_, BarMethod) => "method",
            (_, Dispersion) => "dispersion",
            (_, AlignBound) => "align_bound",
            (_, EpsD) => "eps_d",
            (_, Files) => "files",
            (Spelling::Flags, Window) => "--window",
            (Spelling::Flags, Models) => "--models",
            (Spelling::Flags, Cells) => "--cells",
            (Spelling::Flags, Uncertainty) => "--uncertainty",
            (Spelling::Flags, BlastTolerance) => "--blast-tolerance",
            (Spelling::Flags, FvSpread) => "--fv-spread",
            (Spelling::Flags, Format) => "--format",
            (Spelling::Flags, Threat) => "--threat",
            (Spelling::Keywords, Window) => "window",
            (Spelling::Keywords, Models) => "models",
            (Spelling::Keywords, Cells) => "cells",
            (Spelling::Keywords, Uncertainty) => "uncertainty",
            (Spelling::Keywords, BlastTolerance) => "blast_tolerance",
            (Spelling::Keywords, FvSpread) => "fv_spread",
            (Spelling::Keywords, Format) => "format",
            (Spelling::Keywords, Threat) => "threat",
            (Spelling::PipelineKeys, Window) => "condition.window",
            (Spelling::PipelineKeys, Models) => "compare",
            (Spelling::PipelineKeys, Cells) => "compare.cells",
            (Spelling::PipelineKeys, Uncertainty) => "uncertainty",
            (Spelling::PipelineKeys, BlastTolerance) => "analyse.blast_tolerance",
            (Spelling::PipelineKeys, FvSpread) => "fv_spread",
            (Spelling::PipelineKeys, Format) => "format",
            (Spelling::PipelineKeys, Threat) => "threat",
        }
    }

    /// A window as this front end's `window` gave it: `calibration`, `auto` or a duration
    /// ([`Window::parse`]; also what `calibrate` and `filter` take alone).
    pub fn window(self, text: &str) -> Result<Window, RequestError> {
        Window::parse(text).map_err(|source| RequestError::Window {
            key: self.name(Key::Window),
            source,
        })
    }

    /// The models as the user gave them, in this front end's syntax.
    fn models_given(self, names: &[String]) -> String {
        match self {
            Spelling::Flags => names.join(","),
            _ => format!("{names:?}"),
        }
    }

    /// The model names this front end takes, in its syntax.
    fn models_expected(self) -> &'static str {
        match self {
            Spelling::Flags => "rppl, fv, rppl,fv or none",
            _ => "any of \"rppl\", \"fv\"",
        }
    }
}

/// Why what a user asked for cannot run: the input named as the front end spells it, what
/// was given and what is taken. Always the user's input (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum RequestError {
    /// The moving-average window is none the rule takes.
    #[error("{key} {source}")]
    Window {
        /// The input as the front end spells it.
        key: &'static str,
        /// The parser's own error.
        source: WindowError,
    },
    /// A model name no model has.
    #[error("{key} {given}: {unknown}; expected {expected}")]
    Models {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
        /// The first name no model has.
        unknown: UnknownModel,
        /// What is taken, in the front end's syntax.
        expected: &'static str,
    },
    /// The finite volumes' cells are neither a number in range nor `auto[:TOL]`.
    #[error("{key} {:?}: expected {}", source.got, source.expected)]
    Cells {
        /// The input as the front end spells it.
        key: &'static str,
        /// The parser's own error.
        source: FvCellsError,
    },
    /// The uncertainty method's own words ([`Method::parse`] answers in them).
    #[error("{key} {why}")]
    Uncertainty {
        /// The input as the front end spells it.
        key: &'static str,
        /// The method parser's words.
        why: String,
    },
    /// The blast tolerance is not a fraction in [0, 1).
    #[error("{key} {value}: expected a fraction in [0, 1)")]
    BlastTolerance {
        /// The input as the front end spells it.
        key: &'static str,
        /// The value given.
        value: f64,
    },
    /// The cells of the finite volumes' band lie outside 25 to 800.
    #[error(
        "{key} {value}: expected the cells of the band's runs, 25 to 800 (50: campaign --fv-spread)"
    )]
    FvSpread {
        /// The input as the front end spells it.
        key: &'static str,
        /// The value given.
        value: usize,
    },
    /// The report's figure files are not svg, png or both.
    #[error("{key} {given}: expected svg, png or svg,png")]
    Format {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// The threat is not a charge at a standoff the fits take.
    #[error("{key} {source}")]
    Threat {
        /// The input as the front end spells it.
        key: &'static str,
        /// The parser's own error.
        source: crate::physics::blast::BlastError,
    },
    /// A word out of a short list (a bar shot's mode, method, dispersion, alignment).
    #[error("{key} {given:?}: expected {expected}")]
    Choice {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
        /// What is taken, in the front end's syntax.
        expected: &'static str,
    },
    /// The specimen is not `LENGTH:DIAMETER`.
    #[error("{key} {given:?}: expected LENGTH:DIAMETER, such as 10mm:20mm")]
    SpecimenForm {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// A quantity whose number or unit cannot be read.
    #[error("{key} {given:?}: {source}")]
    Unit {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
        /// The parser's own error.
        source: crate::units::UnitError,
    },
    /// A quantity that must be above zero is not.
    #[error("{key} {given:?}: must be above zero")]
    NotPositive {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// The densification strain is not in (0, 1].
    #[error("{key} {value}: expected a positive number up to 1")]
    EpsD {
        /// The input as the front end spells it.
        key: &'static str,
        /// The value given.
        value: f64,
    },
    #[error(
        "{source_name}: the record gives no specimen.length_mm and specimen.diameter_mm: {hint}"
    )]
    /// No specimen was given and the record gives none.
    NoSpecimen {
        /// The record's name.
        source_name: String,
        /// How to give one, in the front end's syntax.
        hint: &'static str,
    },
    /// No input file was given.
    #[error("{key}: give at least one {what}")]
    NoFiles {
        /// The input as the front end spells it.
        key: &'static str,
        /// What the files are.
        what: &'static str,
    },
    /// The calibration asked for cannot be had (both a factor and a file, a factor out of range).
    #[error(transparent)]
    Calibration(#[from] ChooseError),
    /// A quantity whose number or unit cannot be read, as the unit parser says it (its words
    /// name what was given and the dimension expected; the command line's model, tube and
    /// coupled-bar commands always answered so).
    #[error(transparent)]
    Quantity(#[from] crate::units::UnitError),
    /// A quantity outside what is plausible for its input ([`Given::quantity`]), in the
    /// command line's words (`--length 200: 200 m lies outside the plausible 1e-4 to 1e1 m;
    /// did you mean 200mm? (bare numbers are SI)`) or the Python package's (`length = 200 m:
    /// expected 1e-4 to 1e1 m`).
    #[error("{0}")]
    Implausible(Box<Implausible>),
    /// Both of two inputs of which one is taken.
    #[error("give {one} or {other}, not both")]
    Both {
        /// The one, as the front end spells it.
        one: &'static str,
        /// The other.
        other: &'static str,
    },
    /// Neither of two inputs of which one is needed.
    #[error("{key} (or {or}) is required")]
    Neither {
        /// The input asked for first, as the front end spells it.
        key: &'static str,
        /// The one that may stand in for it.
        or: &'static str,
    },
    /// An input needed unless another is given.
    #[error("{key} is required (or {or})")]
    Required {
        /// The input, as the front end spells it.
        key: &'static str,
        /// What may be given instead.
        or: &'static str,
    },
    /// An impactor not given as `M_PER_AREA:V`.
    #[error("{key} {given:?}: expected M_PER_AREA:V")]
    ImpactorForm {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// A crushed strain for a foam that carries any tension (it has no strength to lose).
    #[error("{key}: this foam carries any tension (give {strength})")]
    NoTensionToCrush {
        /// The crushed strain's input, as the front end spells it.
        key: &'static str,
        /// The tensile strength's.
        strength: &'static str,
    },
    /// A match asked for with a window or gauges of its own.
    #[error(
        "{key} runs the tube over the target's window at the end wall: {t_end} and {gauge} do not apply to it"
    )]
    MatchWindow {
        /// The match's input, as the front end spells it.
        key: &'static str,
        /// The window's end's.
        t_end: &'static str,
        /// The gauges'.
        gauge: &'static str,
    },
    /// A gauge not given as `NAME:DIST`.
    #[error("{key} {given:?}: expected NAME:DIST")]
    GaugeForm {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// A gauge outside the driven section.
    #[error("{key} {given:?}: must lie in the driven section (0 to {driven_m} m from the end)")]
    GaugeOutside {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
        /// The driven section's length (m).
        driven_m: f64,
    },
    /// A window's end that is not positive.
    #[error("{key} must be positive")]
    TEndPositive {
        /// The input as the front end spells it.
        key: &'static str,
    },
    /// A sample rate that gives the window fewer than 10 or more than 1e8 samples.
    #[error("{key} {given}: the window must hold 10 to 1e8 samples")]
    RateWindow {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// A target the tube cannot reach: why, and the nearest setting with its figures.
    #[error(
        "{what} is out of reach of this tube: {reason}; the nearest setting, {setting}, gives a peak of {:.4} MPa ({:+.1}%) and {impulse_pa_s:.1} Pa s ({:+.1}%) within {:.3} ms",
        peak_pa / 1e6,
        peak_error * 100.0,
        impulse_error * 100.0,
        window_s * 1e3
    )]
    OutOfReach {
        /// What the target stands for.
        what: String,
        /// Why it is out of reach (the search's words: the tube's largest reflected
        /// pressure, the longest driver's impulse, or no run within 5%).
        reason: String,
        /// The nearest setting as a `blastlab tube` command.
        setting: String,
        /// Its reflected overpressure (Pa) and relative error.
        peak_pa: f64,
        /// The peak's relative error.
        peak_error: f64,
        /// Its impulse over the window (Pa s).
        impulse_pa_s: f64,
        /// The impulse's relative error.
        impulse_error: f64,
        /// The target's window (s).
        window_s: f64,
    },
    /// The seed's tube with cells it is not built with.
    #[error(
        "{key} {given:?}: expected sec3.6 or sec3.6:CELLS with CELLS a multiple of 20 from 20 to 100000"
    )]
    SeedTube {
        /// The input as the front end spells it.
        key: &'static str,
        /// What was given, as given.
        given: String,
    },
    /// A material without the load envelope the finite-volume foam needs.
    #[error("material {material}: {lacks} ({rppl} does not)")]
    NoEnvelope {
        /// The material's name.
        material: String,
        /// What the foam lacks (its words are the message's, not a cause of it).
        lacks: crate::physics::material::FoamError,
        /// The model that needs no envelope, in the front end's syntax.
        rppl: &'static str,
    },
    /// A folder for the outputs that cannot be made.
    #[error("{key} {}: {error}", path.display())]
    OutFolder {
        /// The input as the front end spells it.
        key: &'static str,
        /// The folder.
        path: std::path::PathBuf,
        /// The file system's error (its words are the message's).
        error: std::io::Error,
    },
    /// Work or memory limits that are not positive finite numbers.
    #[error("{key} must be positive finite numbers")]
    Limits {
        /// The inputs as the front end spells them.
        key: &'static str,
    },
}

impl crate::error::Blame for RequestError {
    fn is_bad_input(&self) -> bool {
        match self {
            RequestError::Calibration(e) => e.is_bad_input(),
            _ => true,
        }
    }
}

/// What a user asked of a shot's reduction, in their words (a campaign's shots take the
/// same). Each field is what the front end's flag or keyword of the same name gave; the
/// defaults ([`Asked::new`]) are the command line's.
#[derive(Debug, Clone)]
pub struct Asked {
    /// How the front end spells its inputs (for the refusals).
    pub spelling: Spelling,
    /// A factor in Pa per volt of the filtered gauge mean, for every shot.
    pub factor: Option<f64>,
    /// A calibration file, or `ROD/DATE` under the calibration folder, for every shot.
    pub calibration: Option<String>,
    /// The folder of calibrations (None: `$BLASTLAB_CALIBRATION_DIR`, else `./calibration`).
    pub calibration_dir: Option<PathBuf>,
    /// In a campaign given neither a factor nor a calibration: calibrate the rod on the
    /// campaign's own direct shots (true), or take the store's calibrations as they are.
    pub calibrate_here: bool,
    /// The folder of rod descriptions (None: `$BLASTLAB_RODS_DIR`, else `./data/rods`).
    pub rods_dir: Option<PathBuf>,
    /// The reference pressure of a direct shot's drift check and of the rod's fit.
    pub reference: String,
    /// The models by name: `rppl`, `fv`, `none` (none of them: no models).
    pub models: Vec<String>,
    /// The finite-volume runs at 0.8 to 1.2 times the length beside the nominal one.
    pub sweep: bool,
    /// The finite volumes' cells, `N` or `auto[:TOL]` (None: the comparison's default).
    pub cells: Option<String>,
    /// The limits of the finite volumes' work.
    pub limits: Limits,
    /// The moving-average window: `calibration`, `auto` or a duration.
    pub window: String,
    /// How the figures' uncertainties are propagated: `linear` or `mc[:DRAWS]`.
    pub uncertainty: String,
    /// Keep the filtered record and the traces in the results (for files and pages).
    pub keep_traces: bool,
    /// Keep the finite volumes' x-t rows (for the report's x-t figure).
    pub xt_rows: bool,
}

impl Asked {
    /// The command line's defaults, spelled as `spelling`.
    pub fn new(spelling: Spelling) -> Asked {
        Asked {
            spelling,
            factor: None,
            calibration: None,
            calibration_dir: None,
            calibrate_here: true,
            rods_dir: None,
            reference: crate::dsp::condition::UPSTREAM_CHANNEL.into(),
            models: vec!["rppl".into(), "fv".into()],
            sweep: true,
            cells: None,
            limits: Limits::default(),
            window: "calibration".into(),
            uncertainty: "linear".into(),
            keep_traces: false,
            xt_rows: false,
        }
    }

    /// The settings of one shot's reduction (the store's newest calibration of its rod
    /// unless a factor or a calibration is given).
    pub fn reduction(&self) -> Result<ReduceSettings, RequestError> {
        let given = self.calibration_given()?;
        let (window, models, uncertainty) = self.resolve_rest()?;
        Ok(ReduceSettings {
            calibration: given.unwrap_or_else(|| CalibrationChoice::Store(self.store())),
            window,
            models,
            rods_dir: self.rods_dir.clone(),
            reference: self.reference.clone(),
            keep_traces: self.keep_traces,
            uncertainty,
        })
    }

    fn store(&self) -> PathBuf {
        store_dir(self.calibration_dir.as_deref())
    }

    fn calibration_given(&self) -> Result<Option<CalibrationChoice>, RequestError> {
        Ok(CalibrationChoice::given(
            self.factor,
            self.calibration.clone(),
            self.store(),
        )?)
    }

    /// The window, the models with their cells, the uncertainty: in that order.
    fn resolve_rest(&self) -> Result<(Window, ModelSettings, Method), RequestError> {
        let s = self.spelling;
        let window = s.window(&self.window)?;
        let mut models = ModelSettings::named(self.models.iter().map(String::as_str), self.sweep)
            .map_err(|unknown| RequestError::Models {
            key: s.name(Key::Models),
            given: s.models_given(&self.models),
            unknown,
            expected: s.models_expected(),
        })?;
        if let Some(text) = &self.cells {
            FvCells::parse(text)
                .map_err(|source| RequestError::Cells {
                    key: s.name(Key::Cells),
                    source,
                })?
                .apply(&mut models);
        }
        models.limits = self.limits;
        if self.xt_rows {
            models.xt_rows = crate::report::XT_ROWS;
        }
        let uncertainty =
            Method::parse(&self.uncertainty).map_err(|why| RequestError::Uncertainty {
                key: s.name(Key::Uncertainty),
                why,
            })?;
        Ok((window, models, uncertainty))
    }

    /// `--format`'s figure files (empty: none).
    pub fn formats(&self, text: &str) -> Result<Formats, RequestError> {
        Formats::parse(text).ok_or_else(|| RequestError::Format {
            key: self.spelling.name(Key::Format),
            given: text.to_string(),
        })
    }
}

/// What a user asked of a campaign: its shots' reduction ([`Asked`]) and what is the
/// campaign's own.
#[derive(Debug, Clone)]
pub struct CampaignAsked {
    /// How every shot is reduced.
    pub shots: Asked,
    /// Applied peaks within this fraction of a group's lowest are one blast, in [0, 1).
    pub blast_tolerance: f64,
    /// The finite volumes' L_cr by bisection on length.
    pub bisection: bool,
    /// The cells of the finite volumes' L_cr band (None: no band), 25 to 800.
    pub fv_spread: Option<usize>,
    /// An unreadable file of the folder is an error (else listed under skipped).
    pub strict: bool,
}

impl CampaignAsked {
    /// The command line's defaults, spelled as `spelling`.
    pub fn new(spelling: Spelling) -> CampaignAsked {
        CampaignAsked {
            shots: Asked::new(spelling),
            blast_tolerance: 0.15,
            bisection: true,
            fv_spread: None,
            strict: false,
        }
    }

    /// The campaign's settings. The progress listener, the caches and what a pipeline
    /// leaves out are the caller's own (their defaults here).
    pub fn campaign(&self) -> Result<CampaignSettings, RequestError> {
        let a = &self.shots;
        let s = a.spelling;
        if !(self.blast_tolerance.is_finite() && (0.0..1.0).contains(&self.blast_tolerance)) {
            return Err(RequestError::BlastTolerance {
                key: s.name(Key::BlastTolerance),
                value: self.blast_tolerance,
            });
        }
        let calibration = match a.calibration_given()? {
            Some(c) => CampaignCalibration::Given(c),
            None if a.calibrate_here => CampaignCalibration::Auto { store: a.store() },
            None => CampaignCalibration::Given(CalibrationChoice::Store(a.store())),
        };
        let (window, models, uncertainty) = a.resolve_rest()?;
        if let Some(c) = self.fv_spread.filter(|c| !(25..=800).contains(c)) {
            return Err(RequestError::FvSpread {
                key: s.name(Key::FvSpread),
                value: c,
            });
        }
        Ok(CampaignSettings {
            calibration,
            reference: a.reference.clone(),
            window,
            models,
            blast_tolerance: self.blast_tolerance,
            fv_bisection: self.bisection,
            fv_spread: self.fv_spread,
            rods_dir: a.rods_dir.clone(),
            keep_traces: a.keep_traces,
            strict: self.strict,
            uncertainty,
            ..CampaignSettings::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_front_end_reads_its_own_spelling_back() {
        let mut a = Asked::new(Spelling::Flags);
        a.window = "-3us".into();
        let flags = a.reduction().unwrap_err().to_string();
        assert_eq!(
            flags,
            "--window -3us: the window must be a positive duration"
        );
        a.spelling = Spelling::Keywords;
        let kw = a.reduction().unwrap_err().to_string();
        assert_eq!(kw, "window -3us: the window must be a positive duration");
        a.window = "auto".into();
        a.models = vec!["rppl".into(), "fvx".into()];
        assert_eq!(
            a.reduction().unwrap_err().to_string(),
            "models [\"rppl\", \"fvx\"]: unknown model \"fvx\"; expected any of \"rppl\", \"fv\""
        );
        a.spelling = Spelling::Flags;
        assert_eq!(
            a.reduction().unwrap_err().to_string(),
            "--models rppl,fvx: unknown model \"fvx\"; expected rppl, fv, rppl,fv or none"
        );
        a.models = vec!["none".into()];
        a.cells = Some("7".into());
        // the cells' own words, behind the flag's name as typed
        let cells = a.reduction().unwrap_err().to_string();
        assert_eq!(
            cells,
            "--cells \"7\": expected 10 to 20000 cells, or auto[:TOL] (e.g. auto:0.5%)"
        );
    }

    #[test]
    fn a_campaign_checks_its_tolerance_first_and_its_band_last() {
        let mut c = CampaignAsked::new(Spelling::PipelineKeys);
        c.blast_tolerance = 1.0;
        c.shots.window = "nonsense".into();
        let e = c.campaign().unwrap_err();
        assert_eq!(
            e.to_string(),
            "analyse.blast_tolerance 1: expected a fraction in [0, 1)"
        );
        c.blast_tolerance = 0.2;
        assert!(matches!(c.campaign(), Err(RequestError::Window { .. })));
        c.shots.window = "64us".into();
        c.fv_spread = Some(24);
        assert!(matches!(
            c.campaign(),
            Err(RequestError::FvSpread { value: 24, .. })
        ));
        c.fv_spread = Some(25);
        let s = c.campaign().unwrap();
        assert_eq!(s.window, Window::Seconds(64e-6));
        assert_eq!(s.blast_tolerance, 0.2);
        assert!(matches!(s.calibration, CampaignCalibration::Auto { .. }));
        c.shots.calibrate_here = false;
        assert!(matches!(
            c.campaign().unwrap().calibration,
            CampaignCalibration::Given(CalibrationChoice::Store(_))
        ));
        c.shots.factor = Some(6.13e5);
        assert!(matches!(
            c.campaign().unwrap().calibration,
            CampaignCalibration::Given(CalibrationChoice::Factor(f)) if f == 6.13e5
        ));
    }

    #[test]
    fn the_models_and_their_cells_are_what_was_named() {
        let mut a = Asked::new(Spelling::Keywords);
        a.models = vec!["fv".into()];
        a.sweep = false;
        a.cells = Some("100".into());
        a.xt_rows = true;
        let m = a.reduction().unwrap().models;
        assert!(m.fv && !m.rppl && m.sweep.is_empty());
        assert_eq!(m.cells, FvCells::Fixed(100));
        assert_eq!(m.xt_rows, crate::report::XT_ROWS);
        a.sweep = true;
        assert_eq!(
            a.reduction().unwrap().models.sweep,
            crate::compare::SWEEP.to_vec()
        );
    }
}
