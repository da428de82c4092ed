//! `reduce FILE...` as a whole: each record reduced for what it holds, one shot once, the
//! folders and the report written, and the text a person reads ([`Reduced`]'s `Display`).

use super::{Asked, Key, RequestError, Spelling};
use crate::error::{BadInput, Failure};
use crate::reduce::pressure::{AnyShot, PressureShot};
use crate::reduce::{ReduceSettings, ShotReduction};
use crate::report::html::Formats;
use std::path::PathBuf;

/// Shots to reduce, with where their results go: resolved, nothing read yet.
#[derive(Debug, Clone)]
pub struct ReductionJob {
    /// The records, in the order given.
    pub files: Vec<PathBuf>,
    /// How each is reduced.
    pub settings: ReduceSettings,
    /// A threat, `CHARGE@STANDOFF[:BURST]`, to compare each applied pressure with.
    pub threat: Option<String>,
    /// Where each shot's folder goes (`OUT/ID/`).
    pub out: Option<PathBuf>,
    /// Where the HTML report goes, with the figure files written beside it.
    pub report: Option<(PathBuf, Formats)>,
    spelling: Spelling,
}

/// What a [`ReductionJob`] gave: the shots, and where their files went. Its `Display` is
/// the text `blastlab reduce` prints; [`Reduced::json`] its `--json`.
#[derive(Debug)]
pub struct Reduced {
    /// The shots with the rod's gauges, in the order given.
    pub shots: Vec<ShotReduction>,
    /// The shots with pressures and no gauges.
    pub pressure_only: Vec<PressureShot>,
    /// The folder the shots' folders were written in.
    pub written: Option<PathBuf>,
    /// The report's folder (None when no page was written).
    pub reported: Option<PathBuf>,
    report_asked: bool,
}

impl ReductionJob {
    /// The job `asked` gives for `files`: each shot's traces kept when its files or pages are
    /// written, the finite volumes' x-t rows when the report draws them; `format` the
    /// report's figure files (`svg`, `png`, `svg,png` or empty).
    pub fn new(
        asked: &Asked,
        files: Vec<PathBuf>,
        out: Option<PathBuf>,
        report: Option<PathBuf>,
        format: &str,
        threat: Option<String>,
    ) -> Result<ReductionJob, RequestError> {
        let mut asked = asked.clone();
        asked.keep_traces = out.is_some() || report.is_some();
        asked.xt_rows = report.is_some();
        let settings = asked.reduction()?;
        let formats = asked.formats(format)?;
        Ok(ReductionJob {
            files,
            settings,
            threat,
            out,
            report: report.map(|r| (r, formats)),
            spelling: asked.spelling,
        })
    }

    /// Reduce every file, then write the folders (all or none: staged) and the report. A
    /// shot given twice (two records of one shot id) is refused before anything is written:
    /// its folder and page would replace the first.
    pub fn run(&self) -> Result<Reduced, Failure> {
        if let (Some(o), Some((r, _))) = (&self.out, &self.report) {
            crate::io::check_apart(("--out", o), ("--report", r))?;
        }
        let stage = match &self.out {
            Some(out) => Some(crate::io::Staged::new(out)?),
            None => None,
        };
        let mut shots: Vec<ShotReduction> = Vec::new();
        let mut pressure_only: Vec<PressureShot> = Vec::new();
        for f in &self.files {
            let file = f.display().to_string();
            match crate::reduce::pressure::any_shot_file(f, &self.settings)? {
                AnyShot::PressureOnly(r) => {
                    let r = *r;
                    let ids = shots.iter().map(|o| (&o.shot_id, o.source.as_ref())).chain(
                        pressure_only
                            .iter()
                            .map(|o| (&o.shot_id, o.source.as_ref())),
                    );
                    once(ids, &r.shot_id, &file)?;
                    if let Some(s) = &stage {
                        let json = serde_json::to_string_pretty(&r)?;
                        s.write(&format!("{}/reduction.json", r.shot_id), &json)?;
                    }
                    pressure_only.push(r);
                }
                AnyShot::Rod(r) => {
                    let mut r = *r;
                    if let Some(spec) = &self.threat {
                        threat(&mut r, spec, self.spelling)?;
                    }
                    once(
                        shots.iter().map(|o| (&o.shot_id, o.source.as_ref())),
                        &r.shot_id,
                        &file,
                    )?;
                    if let Some(s) = &stage {
                        crate::report::shot::write_into(s, &format!("{}/", r.shot_id), &r)?;
                    }
                    shots.push(r);
                }
            }
        }
        let written = match stage {
            Some(s) => Some(s.commit()?),
            None => None,
        };
        let reported = match &self.report {
            Some((dir, formats)) if !shots.is_empty() => {
                Some(crate::report::html::write_shots(&shots, dir, *formats)?)
            }
            _ => None,
        };
        Ok(Reduced {
            shots,
            pressure_only,
            written,
            reported,
            report_asked: self.report.is_some(),
        })
    }
}

/// Compare `r`'s applied pressure with the threat `spec` (`CHARGE@STANDOFF[:BURST]`,
/// [`crate::reduce::threat::compare`]); a spec that is not one is refused as `spelling`
/// names it.
pub fn threat(r: &mut ShotReduction, spec: &str, spelling: Spelling) -> Result<(), RequestError> {
    crate::reduce::threat::compare(r, spec).map_err(|source| RequestError::Threat {
        key: spelling.name(Key::Threat),
        source,
    })
}

/// One shot id, one folder and one page: a second record of a shot already reduced is
/// refused, naming both files.
fn once<'a>(
    mut earlier: impl Iterator<Item = (&'a String, Option<&'a crate::reduce::Source>)>,
    id: &str,
    file: &str,
) -> Result<(), BadInput> {
    match earlier.find(|(e, _)| e.as_str() == id) {
        Some((_, first)) => Err(BadInput(format!(
            "the same shot {id} is in {} and {file}: give each record once, or set one's shot_id (blastlab import --set shot_id=...)",
            first.map_or("an earlier record", |s| s.file.as_str())
        ))),
        None => Ok(()),
    }
}

impl Reduced {
    /// `--json`: one shot's reduction as it is, several under `shots` (and `pressure_only`).
    pub fn json(&self) -> Result<serde_json::Value, serde_json::Error> {
        use serde_json::json;
        Ok(match (self.shots.len(), self.pressure_only.len()) {
            (1, 0) => serde_json::to_value(&self.shots[0])?,
            (0, 1) => serde_json::to_value(&self.pressure_only[0])?,
            (_, 0) => json!({ "shots": self.shots }),
            _ => json!({ "shots": self.shots, "pressure_only": self.pressure_only }),
        })
    }
}

impl std::fmt::Display for Reduced {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for r in &self.shots {
            f.write_str(&crate::report::shot_text::text(r))?;
        }
        for r in &self.pressure_only {
            write!(f, "{r}")?;
        }
        if self.report_asked && !self.pressure_only.is_empty() {
            writeln!(
                f,
                "note: the report has no page for a pressure-only shot ({}); its figures are above and in --json",
                self.pressure_only
                    .iter()
                    .map(|r| r.shot_id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )?;
        }
        if let Some(w) = &self.written {
            writeln!(f, "written to {}/ (one folder per shot)", w.display())?;
        }
        if let Some(w) = &self.reported {
            writeln!(f, "report: {}/index.html", w.display())?;
        }
        Ok(())
    }
}
