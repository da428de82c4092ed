//! `shpb FILE` as a whole: what a user asked of a split-Hopkinson bar shot, in their words,
//! checked here against its record; the record read and reduced, the material file
//! fitted, the files and the page written ([`BarJob`]); the text of
//! [`crate::report::bar_text`].

use super::{RequestError, Spelling};
use crate::physics::bar::kolsky::{Method, Specimen};
use crate::record::Record;
use crate::shpb::outputs::{self, NoMaterial};
use crate::shpb::{Align, BarShot, Mode, Request};
use std::path::{Path, PathBuf};

/// What a user asked of a bar shot, in their words: each field is what the front end's flag
/// or keyword of the same name gave.
#[derive(Debug, Clone)]
pub struct BarAsked {
    /// How the front end spells its inputs (for the refusals).
    pub spelling: Spelling,
    /// The bar: a name (`data/bars/NAME.toml`, `$BLASTLAB_BARS_DIR`; AL20 is built in) or
    /// the path of a bar TOML.
    pub bar: String,
    /// The specimen's initial length and diameter, `LENGTH:DIAMETER` (bare numbers are SI;
    /// None: the record's `specimen.length_mm` and `specimen.diameter_mm`).
    pub specimen: Option<String>,
    /// The incident bar's channels, averaged (empty: the one named like incident/input).
    pub incident: Vec<String>,
    /// The transmitted bar's channels (empty: the one named like transmitted/output).
    pub transmitted: Vec<String>,
    /// `compression` or `tension`.
    pub mode: String,
    /// `one-wave`, `two-wave` or `three-wave`.
    pub method: String,
    /// `pochhammer-chree`, `none` or None.
    pub dispersion: Option<String>,
    /// The reflected wave's alignment: `auto`, `none` or a time (None: not aligned).
    pub align_bound: Option<String>,
    /// The specimen's density, with its unit or in kg/m^3 (None: the record's).
    pub density: Option<String>,
    /// The foam's densification strain for the material file, in (0, 1].
    pub eps_d: Option<f64>,
}

/// A bar shot to reduce, with where its results go. Its words are checked when the record
/// is at hand ([`BarJob::run_record`]), in the order the command always checked them: the
/// specimen (given, else the record's), the density, the mode, the method, the dispersion,
/// the alignment, the densification strain, then the bar.
#[derive(Debug, Clone)]
pub struct BarJob {
    /// What was asked.
    pub asked: BarAsked,
    /// Where `bar-shot.json`, `curve.csv` and `material.toml` go.
    pub out: Option<PathBuf>,
    /// Where the shot's HTML page goes.
    pub report: Option<PathBuf>,
}

/// A bar shot's words resolved against its record: what [`crate::shpb::reduce`] takes but
/// the bar, and the material file's density and densification strain.
struct Resolved {
    specimen: Specimen,
    mode: Mode,
    method: Method,
    dispersion: bool,
    align: Align,
    density: Option<f64>,
    eps_d: Option<f64>,
}

/// What a [`BarJob`] gave: the shot, its material file (or why there is none), the record's
/// name. Its `Display` is the text `blastlab shpb` prints; [`BarDone::json`] its `--json`.
#[derive(Debug)]
pub struct BarDone {
    /// The shot reduced.
    pub shot: BarShot,
    /// The fitted material's TOML, or why none can be had from this shot.
    pub material: Result<String, NoMaterial>,
    /// The record's name as the shot names it (its path, or `record`).
    pub source: String,
    out: Option<PathBuf>,
}

impl Spelling {
    fn choice_expected(self, key: super::Key) -> &'static str {
        use super::Key::*;
        match (self, key) {
            (Spelling::Flags, Mode) => "compression or tension",
            (Spelling::Flags, BarMethod) => "one-wave, two-wave or three-wave",
            (Spelling::Flags, Dispersion) => "pochhammer-chree (or none)",
            (Spelling::Flags, AlignBound) => "auto, none or a time of 0 or more, such as 5us",
            (_, Mode) => "\"compression\" or \"tension\"",
            (_, BarMethod) => "\"one-wave\", \"two-wave\" or \"three-wave\"",
            (_, Dispersion) => "\"pochhammer-chree\" or None",
            (_, AlignBound) => {
                "None, \"auto\", \"none\" or a time of 0 or more (seconds, or with its unit: \"5us\")"
            }
            _ => "",
        }
    }

    fn specimen_hint(self) -> &'static str {
        match self {
            Spelling::Flags => "give --specimen LENGTH:DIAMETER",
            _ => "give specimen=(length, diameter) in metres",
        }
    }
}

impl BarAsked {
    /// The command line's defaults for `bar`, spelled as `spelling`.
    pub fn new(spelling: Spelling, bar: &str) -> BarAsked {
        BarAsked {
            spelling,
            bar: bar.to_string(),
            specimen: None,
            incident: Vec::new(),
            transmitted: Vec::new(),
            mode: "compression".into(),
            method: "one-wave".into(),
            dispersion: None,
            align_bound: None,
            density: None,
            eps_d: None,
        }
    }

    /// Check every word against `record` (named `source`) in the job's order
    /// ([`BarJob`]).
    fn resolve(&self, record: &Record, source: &str) -> Result<Resolved, RequestError> {
        use super::Key;
        let s = self.spelling;
        let choice = |key: Key, given: &str| RequestError::Choice {
            key: s.name(key),
            given: given.to_string(),
            expected: s.choice_expected(key),
        };
        let specimen = match &self.specimen {
            Some(t) => {
                let (l, d) = t
                    .split_once(':')
                    .ok_or_else(|| RequestError::SpecimenForm {
                        key: s.name(Key::Specimen),
                        given: t.clone(),
                    })?;
                Specimen {
                    length_m: positive(l, s.name(Key::SpecimenLength), crate::units::LENGTH)?,
                    diameter_m: positive(d, s.name(Key::SpecimenDiameter), crate::units::LENGTH)?,
                }
            }
            None => crate::shpb::specimen_of(record).ok_or_else(|| RequestError::NoSpecimen {
                source_name: source.to_string(),
                hint: s.specimen_hint(),
            })?,
        };
        let density = match &self.density {
            Some(d) => Some(positive(d, s.name(Key::Density), crate::units::DENSITY)?),
            None => crate::shpb::density_of(record),
        };
        let mode = Mode::parse(&self.mode).ok_or_else(|| choice(Key::Mode, &self.mode))?;
        let method =
            Method::parse(&self.method).ok_or_else(|| choice(Key::BarMethod, &self.method))?;
        let dispersion = crate::shpb::parse_dispersion(self.dispersion.as_deref())
            .ok_or_else(|| choice(Key::Dispersion, self.dispersion.as_deref().unwrap_or("")))?;
        let align = match self.align_bound.as_deref() {
            None => Align::None,
            Some(t) => Align::parse(t).ok_or_else(|| choice(Key::AlignBound, t))?,
        };
        if let Some(v) = self
            .eps_d
            .filter(|v| !(v.is_finite() && *v > 0.0 && *v <= 1.0))
        {
            return Err(RequestError::EpsD {
                key: s.name(Key::EpsD),
                value: v,
            });
        }
        Ok(Resolved {
            specimen,
            mode,
            method,
            dispersion,
            align,
            density,
            eps_d: self.eps_d,
        })
    }
}

/// A quantity of `dim` above zero, refused naming `key` and the text as given.
fn positive(text: &str, key: &'static str, dim: crate::units::Dim) -> Result<f64, RequestError> {
    let v = crate::units::parse_quantity(text, dim).map_err(|source| RequestError::Unit {
        key,
        given: text.to_string(),
        source,
    })?;
    if !(v.is_finite() && v > 0.0) {
        return Err(RequestError::NotPositive {
            key,
            given: text.to_string(),
        });
    }
    Ok(v)
}

impl BarJob {
    /// Read the record file `path`, then [`BarJob::run_record`].
    pub fn run_file(&self, path: &Path) -> Result<BarDone, crate::error::Failure> {
        let record = crate::record::read_record(path)?.record;
        self.run_record(&record, &path.display().to_string())
    }

    /// Reduce `record` (named `source`: its path), fit its material file, write the files and
    /// the page asked for (each folder whole: staged).
    pub fn run_record(
        &self,
        record: &Record,
        source: &str,
    ) -> Result<BarDone, crate::error::Failure> {
        let r = self.asked.resolve(record, source)?;
        let request = Request {
            bar: crate::lab::bars::resolve(&self.asked.bar)?,
            specimen: r.specimen,
            incident: self.asked.incident.clone(),
            transmitted: self.asked.transmitted.clone(),
            mode: r.mode,
            method: r.method,
            dispersion: r.dispersion,
            align: r.align,
        };
        let shot = crate::shpb::reduce(record, source, &request)?;
        let material = outputs::material_toml(&shot, r.density, r.eps_d, source);
        if let Some(dir) = &self.out {
            let staged = crate::io::Staged::new(dir)?;
            staged.write("bar-shot.json", &serde_json::to_string_pretty(&shot)?)?;
            staged.write("curve.csv", &outputs::curve_csv(&shot))?;
            if let Ok(m) = &material {
                staged.write("material.toml", m)?;
            }
            staged.commit()?;
        }
        if let Some(dir) = &self.report {
            let staged = crate::io::Staged::new(dir)?;
            staged.write(
                &crate::report::html::shot_file(&shot.shot_id),
                &crate::report::bar_page::bar_page(&shot),
            )?;
            staged.commit()?;
        }
        Ok(BarDone {
            shot,
            material,
            source: source.to_string(),
            out: self.out.clone(),
        })
    }
}

impl BarDone {
    /// `--json`: the shot with its material file (or why there is none).
    pub fn json(&self) -> Result<serde_json::Value, serde_json::Error> {
        outputs::answer(&self.shot, &self.material)
    }
}

impl std::fmt::Display for BarDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::report::bar_text::text(
            &self.shot,
            &self.source,
            &self.material,
            self.out.as_deref(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record() -> Record {
        crate::record::read_record(Path::new("fixtures/shpb/al-foam-351.csv"))
            .unwrap()
            .record
    }

    /// The command's order: the record's missing specimen before a wrong word, a wrong word
    /// named as the front end spells it, and a Python float read as SI.
    #[test]
    fn a_bar_shots_words_are_checked_in_the_commands_order() {
        let rec = record();
        let mut a = BarAsked::new(Spelling::Flags, "AL20");
        a.mode = "twist".into();
        let e = a.resolve(&rec, "al.csv").err().unwrap().to_string();
        assert!(e.starts_with("al.csv: the record gives no specimen"), "{e}");
        assert!(e.ends_with("give --specimen LENGTH:DIAMETER"), "{e}");
        a.specimen = Some("0.01:0.015".into());
        assert_eq!(
            a.resolve(&rec, "al.csv").err().unwrap().to_string(),
            "--mode \"twist\": expected compression or tension"
        );
        a.spelling = Spelling::Keywords;
        assert_eq!(
            a.resolve(&rec, "al.csv").err().unwrap().to_string(),
            "mode \"twist\": expected \"compression\" or \"tension\""
        );
        a.mode = "tension".into();
        a.density = Some("351".into());
        a.eps_d = Some(1.5);
        assert!(matches!(
            a.resolve(&rec, "al.csv"),
            Err(RequestError::EpsD { key: "eps_d", .. })
        ));
        a.eps_d = Some(0.8);
        let r = a.resolve(&rec, "al.csv").unwrap();
        assert_eq!((r.specimen.length_m, r.specimen.diameter_m), (0.01, 0.015));
        assert_eq!(r.density, Some(351.0));
        assert_eq!(r.mode, Mode::Tension);
        a.specimen = Some("-0.01:0.015".into());
        assert_eq!(
            a.resolve(&rec, "al.csv").err().unwrap().to_string(),
            "specimen length \"-0.01\": must be above zero"
        );
    }
}
