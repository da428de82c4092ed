//! `calibrate FILES... --rod ID` as a whole: what a user asked of a rod's calibration, in
//! their words, checked here; the rod fitted on its direct shots and, when asked, saved in
//! the store; the text of [`crate::report::calibration_text`].

use super::{RequestError, Spelling};
use crate::calibration::fit::RodFit;
use crate::error::Failure;
use std::path::PathBuf;

/// What a user asked of a rod's calibration, in their words: each field is what the front
/// end's flag or keyword of the same name gave.
#[derive(Debug, Clone)]
pub struct CalibrationAsked {
    /// How the front end spells its inputs (for the refusals).
    pub spelling: Spelling,
    /// The direct-blast shot records.
    pub files: Vec<PathBuf>,
    /// The rod being calibrated.
    pub rod: String,
    /// The reference pressure channel.
    pub reference: String,
    /// The moving-average window: `auto` (each shot's ring period) or a duration.
    pub window: String,
    /// Store the calibration (`calibration/ROD/DATE.toml`).
    pub save: bool,
    /// The calibration's date (YYYY-MM-DD) when the shots carry none.
    pub date: Option<String>,
    /// The folder of calibrations (None: `$BLASTLAB_CALIBRATION_DIR`, else `./calibration`).
    pub calibration_dir: Option<PathBuf>,
    /// The folder of rod descriptions (None: `$BLASTLAB_RODS_DIR`, else `data/rods`).
    pub rods_dir: Option<PathBuf>,
}

/// What a calibration gave: the fit, and the file it was saved in. Its `Display` is the
/// text `blastlab calibrate` prints; [`Calibrated::json`] its `--json`.
#[derive(Debug)]
pub struct Calibrated {
    /// The rod's fit on its shots.
    pub fit: RodFit,
    /// The rod as the user named it.
    pub rod: String,
    /// The stored calibration's file (with `save`).
    pub saved: Option<PathBuf>,
}

impl CalibrationAsked {
    /// The command line's defaults for the shots `files` of rod `rod`, spelled as
    /// `spelling`.
    pub fn new(spelling: Spelling, files: Vec<PathBuf>, rod: &str) -> CalibrationAsked {
        CalibrationAsked {
            spelling,
            files,
            rod: rod.to_string(),
            reference: crate::dsp::condition::UPSTREAM_CHANNEL.into(),
            window: "auto".into(),
            save: false,
            date: None,
            calibration_dir: None,
            rods_dir: None,
        }
    }

    /// Check the words (the window; at least one shot), fit the rod, save it when asked.
    pub fn run(&self) -> Result<Calibrated, Failure> {
        let window = self.spelling.window(&self.window)?;
        if self.files.is_empty() {
            return Err(RequestError::NoFiles {
                key: self.spelling.name(super::Key::Files),
                what: "direct shot",
            }
            .into());
        }
        let fit = crate::calibration::fit::fit_named_rod(
            &self.files,
            &self.rod,
            &self.reference,
            window,
            self.rods_dir.as_deref(),
        )?;
        let saved = if self.save {
            let dir = crate::calibration::choose::store_dir(self.calibration_dir.as_deref());
            Some(fit.save(&dir, self.date.as_deref())?)
        } else {
            None
        };
        Ok(Calibrated {
            fit,
            rod: self.rod.clone(),
            saved,
        })
    }
}

impl Calibrated {
    /// `--json`: the fit, with `saved` (the file written) when it was saved.
    pub fn json(&self) -> serde_json::Value {
        let mut out = self.fit.to_json();
        if let Some(p) = &self.saved {
            out["saved"] = serde_json::json!(p);
        }
        out
    }
}

impl std::fmt::Display for Calibrated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::report::calibration_text::fit(
            &self.fit,
            &self.rod,
            self.saved.as_deref(),
        ))
    }
}
