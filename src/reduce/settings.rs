//! What a reduction is asked to do ([`ReduceSettings`]) and how it can fail
//! ([`ReduceError`]).

use super::uncertainty;
use crate::calibration::choose::{CalibrationChoice, ChooseError};
use crate::compare::{CompareError, ModelSettings};
use crate::dsp::condition::DspError;
use crate::dsp::window::Window;
use std::path::PathBuf;

/// How to reduce a shot.
#[derive(Debug, Clone, PartialEq)]
pub struct ReduceSettings {
    pub calibration: CalibrationChoice,
    pub window: Window,
    pub models: ModelSettings,
    /// Where rod descriptions are looked for (None: `$BLASTLAB_RODS_DIR` or `data/rods`).
    pub rods_dir: Option<PathBuf>,
    /// The reference of a direct shot's drift check beside P1 (P2, Sec 5.3.3).
    pub reference: String,
    /// Keep the filtered record and the traces in the result (for `--out`).
    pub keep_traces: bool,
    /// How the figures' uncertainties are propagated ([`uncertainty`]).
    pub uncertainty: uncertainty::Method,
}

impl Default for ReduceSettings {
    fn default() -> Self {
        ReduceSettings {
            calibration: CalibrationChoice::Store(crate::calibration::choose::store_dir(None)),
            window: Window::Calibration,
            models: ModelSettings::default(),
            rods_dir: None,
            reference: crate::dsp::condition::UPSTREAM_CHANNEL.into(),
            keep_traces: false,
            uncertainty: uncertainty::Method::Linear,
        }
    }
}

/// Why a shot cannot be reduced.
#[derive(Debug, thiserror::Error)]
pub enum ReduceError {
    #[error("{shot}: {source}")]
    Calibration {
        shot: String,
        #[source]
        source: ChooseError,
    },
    #[error("{shot}: {source}")]
    Condition {
        shot: String,
        #[source]
        source: DspError,
    },
    #[error("{shot}: no {channel} channel ({what})")]
    NoChannel {
        shot: String,
        channel: &'static str,
        what: &'static str,
    },
    #[error("{shot}: {what}")]
    NoSignal { shot: String, what: String },
    /// A specimen key missing or refused (the cause: the value's own parse error, or what
    /// the check found).
    #[error("{shot}: metadata {key}: {source}")]
    Metadata {
        shot: String,
        key: &'static str,
        #[source]
        source: crate::error::Cause,
    },
    #[error("{shot}: {source}")]
    Material {
        shot: String,
        #[source]
        source: crate::lab::materials::MaterialError,
    },
    #[error("{shot}: {source}")]
    Rod {
        shot: String,
        #[source]
        source: crate::lab::rods::RodError,
    },
    #[error("{shot}: {source}")]
    Compare {
        shot: String,
        #[source]
        source: CompareError,
    },
    #[error("{shot}: kind {kind:?}: reduce takes foam and direct shots")]
    Kind { shot: String, kind: String },
    /// The record file could not be read (or hashed).
    #[error(transparent)]
    Read(Box<crate::record::RecordError>),
    /// A reduction's error, with the file the record came from.
    #[error("{file}: {source}")]
    InFile {
        file: String,
        #[source]
        source: Box<ReduceError>,
    },
}

impl From<crate::record::RecordError> for ReduceError {
    fn from(e: crate::record::RecordError) -> Self {
        ReduceError::Read(Box::new(e))
    }
}

impl crate::error::Blame for ReduceError {
    /// Bad input (exit 2): the record, its metadata or the settings. A model that fails on
    /// sound input is not.
    fn is_bad_input(&self) -> bool {
        match self {
            ReduceError::Calibration { source, .. } => source.is_bad_input(),
            ReduceError::Compare { source, .. } => source.is_bad_input(),
            ReduceError::Read(e) => e.is_bad_input(),
            ReduceError::InFile { source, .. } => source.is_bad_input(),
            _ => true,
        }
    }
}
