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
//!   key of its own inputs ([`crate::compare::store`]): changing the report options, or
//!   one shot, makes no run again but those whose inputs changed.
//!
//! The outputs are written into a staging folder and renamed into place with the record of
//! what they are (`.blastlab-outputs.json`), so a run killed midway leaves the previous
//! outputs, or none, never a mixture.

//!
//! The rooms: [`spec`] (the pipeline file, read, checked and resolved), [`planner`] (the
//! outputs' keys and what is up to date), [`runner`] (the run and the folder it writes);
//! [`store`] (the cache folder) and [`design`] (the design stage).

pub mod design;
pub mod planner;
pub mod runner;
pub mod spec;
pub mod store;

pub use planner::{plan, wanted, Plan, PlannedOutput, PlannedStage, OUTPUTS_RECORD};
pub use runner::{run, settings, RunSummary, Stores};
pub use spec::{
    load, load_text, AnalyseStage, CalibrateStage, CalibrationFrom, CompareStage, ConditionStage,
    Inputs, Output, OutputsStage, Pipeline, ReportStage, Spec, Stage, STAGES,
};

use std::path::PathBuf;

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
    #[error(transparent)]
    Request(#[from] crate::request::RequestError),
}

impl crate::error::Blame for PipelineError {
    /// All but a failure to write are the user's input.
    fn is_bad_input(&self) -> bool {
        match self {
            PipelineError::Output(e) => e.is_bad_input(),
            PipelineError::Campaign(e) => e.is_bad_input(),
            PipelineError::Request(e) => e.is_bad_input(),
            _ => true,
        }
    }
}
