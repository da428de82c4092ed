//! Calibration files: `calibration/ROD/DATE.toml`, one per calibration, history kept (a new
//! calibration on a day that has one becomes `DATE-2.toml`, ...). A reduction takes the
//! newest calibration of the shot's rod dated on or before the shot, unless one is named.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A calibration as stored. Unknown keys are refused (a misspelt key would otherwise be
/// dropped without a word).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub rod_id: String,
    /// Day of the calibration (the newest source shot's date), YYYY-MM-DD.
    pub date: String,
    pub factor_pa_per_v: f64,
    pub uncertainty_rel: f64,
    pub ring_period_s: f64,
    pub filter_window_s: f64,
    pub reference: String,
    pub consistent: bool,
    pub blastlab_version: String,
    pub shots: Vec<SourceShot>,
    /// The rod's description, when the calibration carries it (else `data/rods/ROD.toml`
    /// or the built-in one is used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rod: Option<crate::lab::rods::RodDescription>,
}

/// A direct shot a calibration was made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceShot {
    pub shot_id: String,
    pub file: String,
    pub sha256: String,
    pub factor_pa_per_v: f64,
    pub lag_s: f64,
    pub residual_rel: f64,
    pub agrees: bool,
}

/// Errors of the calibration store.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: cannot read: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not a calibration file (the cause: the TOML parser's error, or what the check found).
    #[error("{path}: not a calibration file: {source}")]
    Parse {
        path: PathBuf,
        #[source]
        source: crate::error::Cause,
    },
    /// A file that parses but whose figures are refused ([`Calibration::check`]).
    #[error("{path}: not a calibration file: {source}")]
    Refused {
        path: PathBuf,
        #[source]
        source: Box<Implausible>,
    },
    #[error("no calibration for rod {rod:?} in {dir} dated on or before {date}")]
    NoneFor {
        rod: String,
        dir: PathBuf,
        date: String,
    },
    #[error("{0:?} is not a rod id: use letters, digits, '-', '_' and '.'")]
    BadRod(String),
    #[error("{path}: not stored: {source}")]
    Implausible {
        path: PathBuf,
        #[source]
        source: Box<Implausible>,
    },
    /// A calibration to save with no date: the shots carry none and none was given.
    #[error("the shots carry no date: give the calibration's date (--date YYYY-MM-DD)")]
    NoDate,
    #[error("the date {0:?}: expected a calendar date YYYY-MM-DD")]
    BadDate(String),
}

impl crate::error::Blame for StoreError {
    /// Bad input (exit 2) unless the machine failed to write.
    fn is_bad_input(&self) -> bool {
        !matches!(self, StoreError::Write { .. })
    }
}

/// A figure of a calibration that a reduction would not take ([`Calibration::check`]); each
/// names the key and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Implausible {
    #[error("factor_pa_per_v = {0}: expected a factor of {lo:e} to {hi:e} Pa per volt", lo = FACTOR_RANGE.0, hi = FACTOR_RANGE.1)]
    Factor(f64),
    #[error("uncertainty_rel = {0}: expected a fraction from 0 to {MAX_UNCERTAINTY}")]
    Uncertainty(f64),
    #[error("consistent = true but uncertainty_rel = {0}: a consistent calibration states at most {CONSISTENT_UNCERTAINTY}")]
    Inconsistent(f64),
    #[error("{key} = {value}: expected a duration above 0 and below {most} s", most = crate::dsp::window::Window::RANGE_S.1)]
    Duration { key: &'static str, value: f64 },
    #[error("date = {0:?}: expected a calendar date YYYY-MM-DD")]
    Date(String),
    #[error(transparent)]
    Name(#[from] crate::names::BadName),
    #[error("rod: {0}")]
    Rod(#[source] crate::physics::rod::GeometryError),
}

crate::error::always_bad_input!(Implausible);

/// The plausible range of a rod's factor (Pa of face stress per volt of the gauge mean). The
/// seed's rod R1 has about 6.1e5 Pa/V; amplifier gains and gauge factors move it by a few
/// decades at most, so three decades below and four above take every rod a lab would build,
/// and a 1e300 or 1e-300 (a typo, a unit slip, a damaged file) is refused (issue 31 case 14).
pub const FACTOR_RANGE: (f64, f64) = (1e2, 1e10);

/// The largest uncertainty a calibration may state and still be called consistent (20%: the
/// seed's three direct shots spread by 6.5%; a fit three times as uncertain tells a lab to
/// look at its shots before it uses the factor).
pub const CONSISTENT_UNCERTAINTY: f64 = 0.2;

/// The largest uncertainty a stored calibration may state at all: a factor uncertain by
/// more than itself is no calibration.
pub const MAX_UNCERTAINTY: f64 = 1.0;

impl Calibration {
    /// Check the figures a reduction takes from a calibration: a plausible factor
    /// ([`FACTOR_RANGE`]), an uncertainty of at most [`MAX_UNCERTAINTY`] (and of at most
    /// [`CONSISTENT_UNCERTAINTY`] when marked consistent), a ring period and filter window
    /// above zero and below the 100 ms any moving average may span
    /// ([`crate::dsp::window::Window::RANGE_S`]), a calendar date, a rod id and shot
    /// ids of the names rule, and the embedded rod description's own checks. The message
    /// names the key and what was expected.
    pub fn check(&self) -> Result<(), Implausible> {
        let f = self.factor_pa_per_v;
        let (lo, hi) = FACTOR_RANGE;
        if !(f.is_finite() && (lo..=hi).contains(&f)) {
            return Err(Implausible::Factor(f));
        }
        let u = self.uncertainty_rel;
        if !(u.is_finite() && (0.0..=MAX_UNCERTAINTY).contains(&u)) {
            return Err(Implausible::Uncertainty(u));
        }
        if self.consistent && u > CONSISTENT_UNCERTAINTY {
            return Err(Implausible::Inconsistent(u));
        }
        for (key, value) in [
            ("ring_period_s", self.ring_period_s),
            ("filter_window_s", self.filter_window_s),
        ] {
            if !crate::dsp::window::Window::in_range(value) {
                return Err(Implausible::Duration { key, value });
            }
        }
        if !is_date(&self.date) {
            return Err(Implausible::Date(self.date.clone()));
        }
        crate::names::check("rod_id", &self.rod_id)?;
        for s in &self.shots {
            crate::names::check("shots.shot_id", &s.shot_id)?;
        }
        if let Some(rod) = &self.rod {
            rod.rod().check().map_err(Implausible::Rod)?;
        }
        Ok(())
    }
}

/// A stored calibration and where it is.
#[derive(Debug, Clone)]
pub struct Entry {
    pub path: PathBuf,
    /// File stem: the date, with a `-N` suffix for later ones on the same day.
    pub stem: String,
    pub calibration: Calibration,
}

fn check_rod(rod: &str) -> Result<(), StoreError> {
    if crate::lab::rods::is_rod_id(rod) {
        Ok(())
    } else {
        Err(StoreError::BadRod(rod.to_string()))
    }
}

pub use crate::units::is_date;

/// Ordering key of a file stem: (date, sequence).
fn stem_key(stem: &str) -> (String, u32) {
    match stem.get(10..).and_then(|s| s.strip_prefix('-')) {
        Some(seq) => (stem[..10].to_string(), seq.parse().unwrap_or(0)),
        None => (stem.to_string(), 1),
    }
}

/// Read one calibration file and check it ([`Calibration::check`]; known keys only), the
/// date its name carries and the rod of the folder it is in.
pub fn load(path: &Path) -> Result<Calibration, StoreError> {
    // a calibration is a few hundred bytes of TOML; a FIFO or device is not opened
    let bytes =
        crate::io::read_regular(path, 1 << 20, true).map_err(|source| StoreError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    let text = String::from_utf8(bytes).map_err(|_| StoreError::Parse {
        path: path.to_path_buf(),
        source: "is not UTF-8 text".into(),
    })?;
    let cal: Calibration = toml::from_str(&text).map_err(|e| StoreError::Parse {
        path: path.to_path_buf(),
        source: e.into(),
    })?;
    let bad = |problem: String| StoreError::Parse {
        path: path.to_path_buf(),
        source: problem.into(),
    };
    cal.check().map_err(|e| StoreError::Refused {
        path: path.to_path_buf(),
        source: Box::new(e),
    })?;
    // a file of the store is named for its date: the two must agree, or the choice of the
    // newest calibration on or before a shot (made from the names) takes the wrong one
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    if is_rod_folder_layout(path) && stem.get(..10) != Some(cal.date.as_str()) {
        return Err(bad(format!(
            "date = {:?} but the file is named for {:?}",
            cal.date,
            stem.get(..10).unwrap_or(&stem)
        )));
    }
    let folder = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().to_string());
    if let Some(folder) = folder {
        if folder != cal.rod_id && is_rod_folder_layout(path) {
            return Err(bad(format!(
                "rod_id = {:?} but the file is in the folder of rod {folder:?}",
                cal.rod_id
            )));
        }
    }
    Ok(cal)
}

/// Whether `path` sits where the store keeps calibrations (`DIR/ROD/DATE[-N].toml`), so its
/// folder names its rod; a file named by hand elsewhere is not held to that.
fn is_rod_folder_layout(path: &Path) -> bool {
    path.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .is_some_and(|stem| stem.get(..10).is_some_and(is_date))
}

/// All calibrations of `rod` (or of every rod), oldest first.
pub fn list(dir: &Path, rod: Option<&str>) -> Result<Vec<Entry>, StoreError> {
    let mut out = Vec::new();
    let rods: Vec<String> = match rod {
        Some(r) => {
            check_rod(r)?;
            vec![r.to_string()]
        }
        None => match std::fs::read_dir(dir) {
            Ok(rd) => rd
                .filter_map(|e| e.ok())
                .filter(|e| e.path().is_dir())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect(),
            Err(_) => Vec::new(),
        },
    };
    for r in rods {
        let rd = match std::fs::read_dir(dir.join(&r)) {
            Ok(rd) => rd,
            Err(_) => continue,
        };
        for e in rd.filter_map(|e| e.ok()) {
            let path = e.path();
            if path.extension().is_some_and(|x| x == "toml") {
                let stem = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let calibration = load(&path)?;
                out.push(Entry {
                    path,
                    stem,
                    calibration,
                });
            }
        }
    }
    out.sort_by(|a, b| {
        (a.calibration.rod_id.as_str(), stem_key(&a.stem))
            .cmp(&(b.calibration.rod_id.as_str(), stem_key(&b.stem)))
    });
    Ok(out)
}

/// The newest calibration of `rod` dated on or before `date` (YYYY-MM-DD; RFC 3339 accepted).
/// The files are ordered by their names (`DATE[-N].toml`) and only the chosen one is read,
/// so a malformed older or newer file fails only when it would be the one used.
pub fn newest_for(dir: &Path, rod: &str, date: &str) -> Result<Entry, StoreError> {
    check_rod(rod)?;
    let day = date.get(..10).unwrap_or(date);
    let none = || StoreError::NoneFor {
        rod: rod.to_string(),
        dir: dir.to_path_buf(),
        date: day.to_string(),
    };
    let rd = match std::fs::read_dir(dir.join(rod)) {
        Ok(rd) => rd,
        Err(_) => return Err(none()),
    };
    let mut stems: Vec<(String, PathBuf)> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| {
            let stem = p.file_stem()?.to_string_lossy().to_string();
            let d = stem.get(..10)?;
            (is_date(d) && d <= day).then_some((stem, p))
        })
        .collect();
    stems.sort_by_key(|s| stem_key(&s.0));
    let (stem, path) = stems.pop().ok_or_else(none)?;
    let calibration = load(&path)?;
    Ok(Entry {
        path,
        stem,
        calibration,
    })
}

/// Save `cal` as `dir/ROD/DATE.toml` (or `DATE-N.toml` when the day has one), atomically;
/// returns the path written. Existing calibrations are never overwritten.
pub fn save(dir: &Path, cal: &Calibration) -> Result<PathBuf, StoreError> {
    check_rod(&cal.rod_id)?;
    // nothing is stored that would be refused when read back
    cal.check().map_err(|e| StoreError::Implausible {
        path: dir.join(&cal.rod_id),
        source: Box::new(e),
    })?;
    let rod_dir = dir.join(&cal.rod_id);
    let werr = |path: &Path, source: std::io::Error| StoreError::Write {
        path: path.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(&rod_dir).map_err(|e| werr(&rod_dir, e))?;
    let text = toml::to_string_pretty(cal).map_err(|e| werr(&rod_dir, std::io::Error::other(e)))?;
    let mut seq = 1;
    loop {
        let name = if seq == 1 {
            format!("{}.toml", cal.date)
        } else {
            format!("{}-{seq}.toml", cal.date)
        };
        let path = rod_dir.join(name);
        let tmp = tempfile::Builder::new()
            .prefix(".blastlab-partial-")
            .tempfile_in(&rod_dir)
            .map_err(|e| werr(&rod_dir, e))?;
        std::fs::write(tmp.path(), &text).map_err(|e| werr(tmp.path(), e))?;
        // persist_noclobber: never replaces an existing calibration
        match tmp.persist_noclobber(&path) {
            Ok(_) => return Ok(path),
            Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => seq += 1,
            Err(e) => return Err(werr(&path, e.error)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cal(rod: &str, date: &str, f: f64) -> Calibration {
        Calibration {
            rod_id: rod.into(),
            date: date.into(),
            // in units of 1e5 Pa/V, a plausible rod
            factor_pa_per_v: f * 1e5,
            uncertainty_rel: 0.01,
            ring_period_s: 64e-6,
            filter_window_s: 64e-6,
            reference: "P2".into(),
            consistent: true,
            blastlab_version: "test".into(),
            shots: vec![],
            rod: None,
        }
    }

    /// Stored factors that are zero, negative or NaN, a rod_id other than its folder's, an
    /// impossible date: refused; a malformed file fails only when it is the one chosen.
    #[test]
    fn bad_files_are_refused_when_chosen() {
        let dir = tempfile::tempdir().unwrap();
        save(dir.path(), &cal("R1", "2026-01-10", 1.0)).unwrap();
        save(dir.path(), &cal("R1", "2026-03-01", 2.0)).unwrap();
        let r1 = dir.path().join("R1");
        std::fs::write(r1.join("2026-02-01.toml"), "this is not toml [").unwrap();
        // the malformed file is not the newest for March or for January
        assert_eq!(
            newest_for(dir.path(), "R1", "2026-03-05")
                .unwrap()
                .calibration
                .factor_pa_per_v,
            2e5
        );
        assert_eq!(
            newest_for(dir.path(), "R1", "2026-01-20")
                .unwrap()
                .calibration
                .factor_pa_per_v,
            1e5
        );
        // ... but it is for February
        assert!(matches!(
            newest_for(dir.path(), "R1", "2026-02-10"),
            Err(StoreError::Parse { .. })
        ));
        let text = |f: &str, rod: &str, date: &str| {
            toml::to_string_pretty(&Calibration {
                factor_pa_per_v: f.parse().unwrap(),
                ..cal(rod, date, 1.0)
            })
            .unwrap()
        };
        let edited = |from: &str, to: &str| {
            let t = text("6e5", "R1", "2026-04-06");
            assert!(t.contains(from), "{t}");
            t.replace(from, to)
        };
        for (name, body, word) in [
            ("2026-04-01.toml", text("0.0", "R1", "2026-04-01"), "factor"),
            (
                "2026-04-02.toml",
                text("-5.0", "R1", "2026-04-02"),
                "factor",
            ),
            ("2026-04-03.toml", text("NaN", "R1", "2026-04-03"), "factor"),
            ("2026-04-04.toml", text("7e5", "R2", "2026-04-04"), "folder"),
            ("2026-04-05.toml", text("7e5", "R1", "2026-13-45"), "date"),
            // issue 31 case 14: implausible figures, a date other than the name's, unknown
            // keys, a huge uncertainty marked consistent
            (
                "2026-04-06.toml",
                text("1e300", "R1", "2026-04-06"),
                "factor",
            ),
            (
                "2026-04-06.toml",
                text("1e-300", "R1", "2026-04-06"),
                "factor",
            ),
            (
                "2026-04-06.toml",
                text("7e5", "R1", "2026-04-07"),
                "named for",
            ),
            (
                "2026-04-06.toml",
                edited("filter_window_s = 0.000064", "filter_window_s = -1.0"),
                "filter_window_s",
            ),
            (
                "2026-04-06.toml",
                edited("filter_window_s = 0.000064", "filter_window_s = 1e9"),
                "filter_window_s",
            ),
            (
                "2026-04-06.toml",
                edited("uncertainty_rel = 0.01", "uncertainty_rel = 1090.0"),
                "uncertainty_rel",
            ),
            (
                "2026-04-06.toml",
                edited("uncertainty_rel = 0.01", "uncertainty_rel = 0.5"),
                "consistent",
            ),
            (
                "2026-04-06.toml",
                edited("reference = ", "facter = 3.0\nreference = "),
                "facter",
            ),
        ] {
            std::fs::write(r1.join(name), body).unwrap();
            let e = newest_for(dir.path(), "R1", &name[..10])
                .unwrap_err()
                .to_string();
            assert!(e.contains(word) && e.contains(name), "{name}: {e}");
            std::fs::remove_file(r1.join(name)).unwrap();
        }
    }

    #[test]
    fn calendar_dates() {
        for d in ["2026-11-16", "2024-02-29", "2000-02-29", "1999-12-31"] {
            assert!(is_date(d), "{d}");
        }
        for d in [
            "2026-13-45",
            "2026-02-29",
            "1900-02-29",
            "2026-04-31",
            "2026-1-01",
            "2026-00-10",
            "yesterday",
            "2026-11-16T09:00",
        ] {
            assert!(!is_date(d), "{d}");
        }
    }

    #[test]
    fn history_is_kept_and_the_right_one_chosen() {
        let dir = tempfile::tempdir().unwrap();
        save(dir.path(), &cal("R1", "2026-01-10", 1.0)).unwrap();
        save(dir.path(), &cal("R1", "2026-03-01", 2.0)).unwrap();
        let p = save(dir.path(), &cal("R1", "2026-03-01", 3.0)).unwrap();
        assert!(p.ends_with("R1/2026-03-01-2.toml"), "{}", p.display());
        save(dir.path(), &cal("R2", "2026-02-01", 9.0)).unwrap();
        assert_eq!(list(dir.path(), None).unwrap().len(), 4);
        let pick = |d: &str| newest_for(dir.path(), "R1", d).map(|e| e.calibration.factor_pa_per_v);
        assert_eq!(pick("2026-02-15").unwrap(), 1e5);
        assert_eq!(pick("2026-03-01T10:00:00+00:00").unwrap(), 3e5);
        assert_eq!(pick("2027-01-01").unwrap(), 3e5);
        assert!(matches!(
            pick("2025-12-31"),
            Err(StoreError::NoneFor { .. })
        ));
        assert!(matches!(
            save(dir.path(), &cal("../x", "2026-01-01", 1.0)),
            Err(StoreError::BadRod(_))
        ));
        let back = load(&p).unwrap();
        assert_eq!(back, cal("R1", "2026-03-01", 3.0));
    }
}
