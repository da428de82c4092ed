//! `campaign DIR|FILES...` as a whole: the campaign run, its summary, folders and report
//! written, and the text a person reads ([`Campaigned`]'s `Display`).

use super::{CampaignAsked, RequestError};
use crate::campaign::{CampaignInput, CampaignReport, CampaignSettings};
use crate::error::Failure;
use crate::report::html::Formats;
use std::path::PathBuf;

/// A campaign to run, with where its results go: resolved, nothing read yet.
#[derive(Debug, Clone)]
pub struct CampaignJob {
    /// A folder of shot records (found by their content), or record files.
    pub inputs: Vec<PathBuf>,
    /// How it runs. The progress listener is the caller's to set.
    pub settings: CampaignSettings,
    /// Where the summary, the calibrations and the shots' folders go.
    pub out: Option<PathBuf>,
    /// Where the HTML report goes, with the figure files written beside it.
    pub report: Option<(PathBuf, Formats)>,
}

/// What a [`CampaignJob`] gave: the campaign's report and where its files went. Its
/// `Display` is the text `blastlab campaign` prints (the summary in Markdown); `--json` is
/// the report itself.
#[derive(Debug)]
pub struct Campaigned {
    /// The campaign's figures.
    pub report: CampaignReport,
    /// The folder of the summary, the calibrations and the shots' folders.
    pub written: Option<PathBuf>,
    /// The HTML report's folder.
    pub reported: Option<PathBuf>,
}

impl CampaignJob {
    /// The job `asked` gives for `inputs`: the shots' traces kept when files or pages are
    /// written, with the finite volumes' x-t rows for the report; `format` the report's
    /// figure files (`svg`, `png`, `svg,png` or empty).
    pub fn new(
        asked: &CampaignAsked,
        inputs: Vec<PathBuf>,
        out: Option<PathBuf>,
        report: Option<PathBuf>,
        format: &str,
    ) -> Result<CampaignJob, RequestError> {
        let mut asked = asked.clone();
        let pages = out.is_some() || report.is_some();
        asked.shots.keep_traces = pages;
        asked.shots.xt_rows = pages;
        let settings = asked.campaign()?;
        let formats = asked.shots.formats(format)?;
        Ok(CampaignJob {
            inputs,
            settings,
            out,
            report: report.map(|r| (r, formats)),
        })
    }

    /// The results' two folders are apart (neither inside the other).
    pub fn check_outputs(&self) -> Result<(), Failure> {
        if let (Some(o), Some((r, _))) = (&self.out, &self.report) {
            crate::io::check_apart(("--out", o), ("--report", r))?;
        }
        Ok(())
    }

    /// Run the campaign and write its results.
    pub fn run(&self) -> Result<Campaigned, Failure> {
        self.check_outputs()?;
        let input = CampaignInput::from_paths(&self.inputs)?;
        let report = crate::campaign::run(&input, &self.settings)?;
        let (written, reported) = self.write(&report)?;
        Ok(Campaigned {
            report,
            written,
            reported,
        })
    }

    /// Write `report`'s summary and folders (`out`) and its pages (`report`), each whole;
    /// the folders written.
    pub fn write(
        &self,
        report: &CampaignReport,
    ) -> Result<(Option<PathBuf>, Option<PathBuf>), Failure> {
        let written = match &self.out {
            Some(o) => Some(crate::report::campaign::write(report, o)?),
            None => None,
        };
        let reported = match &self.report {
            Some((dir, formats)) => {
                Some(crate::report::html::write_campaign(report, dir, *formats)?)
            }
            None => None,
        };
        Ok((written, reported))
    }
}

impl std::fmt::Display for Campaigned {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(w) = &self.reported {
            writeln!(f, "report: {}/index.html", w.display())?;
        }
        f.write_str(&crate::report::campaign::markdown(&self.report))?;
        if let Some(w) = &self.written {
            writeln!(
                f,
                "\nresults in {}/: {}",
                w.display(),
                written(&self.report)
            )?;
        }
        Ok(())
    }
}

/// What a campaign's folder holds, as a lab engineer looks for it.
fn written(report: &CampaignReport) -> String {
    let mut parts = vec!["summary.md, summary.json".to_string()];
    if !report.rods.is_empty() {
        parts.push("calibration/ (rods calibrated here)".into());
    }
    if !report.shots.is_empty() {
        parts.push("one folder per shot (filtered.h5, trace.csv, plot.svg, reduction.json)".into());
    }
    parts.push("report/index.html (the HTML report)".into());
    parts.join(", ")
}
