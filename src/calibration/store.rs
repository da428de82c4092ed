//! Calibration files: `calibration/ROD/DATE.toml`, one per calibration, history kept (a new
//! calibration on a day that has one becomes `DATE-2.toml`, ...). A reduction takes the
//! newest calibration of the shot's rod dated on or before the shot, unless one is named.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A calibration as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    pub rod: Option<crate::rods::RodDescription>,
}

/// A direct shot a calibration was made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    #[error("{path}: cannot write: {problem}")]
    Write { path: PathBuf, problem: String },
    #[error("{path}: not a calibration file: {problem}")]
    Parse { path: PathBuf, problem: String },
    #[error("no calibration for rod {rod:?} in {dir} dated on or before {date}")]
    NoneFor {
        rod: String,
        dir: PathBuf,
        date: String,
    },
    #[error("{0:?} is not a rod id: use letters, digits, '-', '_' and '.'")]
    BadRod(String),
}

impl StoreError {
    /// Bad input (exit 2) unless the machine failed to write.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, StoreError::Write { .. })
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
    if crate::rods::is_rod_id(rod) {
        Ok(())
    } else {
        Err(StoreError::BadRod(rod.to_string()))
    }
}

/// A calendar date `YYYY-MM-DD` (the month 1-12, the day within the month, leap years
/// counted): what a calibration file is named by.
pub fn is_date(d: &str) -> bool {
    let b = d.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return false;
    }
    let num = |r: std::ops::Range<usize>| d.get(r).and_then(|x| x.parse::<u32>().ok());
    let (Some(y), Some(m), Some(day)) = (num(0..4), num(5..7), num(8..10)) else {
        return false;
    };
    if !d
        .bytes()
        .enumerate()
        .all(|(i, c)| i == 4 || i == 7 || c.is_ascii_digit())
    {
        return false;
    }
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1..=days).contains(&day)
}

/// Ordering key of a file stem: (date, sequence).
fn stem_key(stem: &str) -> (String, u32) {
    match stem.get(10..).and_then(|s| s.strip_prefix('-')) {
        Some(seq) => (stem[..10].to_string(), seq.parse().unwrap_or(0)),
        None => (stem.to_string(), 1),
    }
}

/// Read one calibration file.
pub fn load(path: &Path) -> Result<Calibration, StoreError> {
    let text = std::fs::read_to_string(path).map_err(|source| StoreError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|e| StoreError::Parse {
        path: path.to_path_buf(),
        problem: e.to_string(),
    })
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
pub fn newest_for(dir: &Path, rod: &str, date: &str) -> Result<Entry, StoreError> {
    let day = date.get(..10).unwrap_or(date);
    list(dir, Some(rod))?
        .into_iter()
        .rfind(|e| e.calibration.date.as_str() <= day)
        .ok_or_else(|| StoreError::NoneFor {
            rod: rod.to_string(),
            dir: dir.to_path_buf(),
            date: day.to_string(),
        })
}

/// Save `cal` as `dir/ROD/DATE.toml` (or `DATE-N.toml` when the day has one), atomically;
/// returns the path written. Existing calibrations are never overwritten.
pub fn save(dir: &Path, cal: &Calibration) -> Result<PathBuf, StoreError> {
    check_rod(&cal.rod_id)?;
    let rod_dir = dir.join(&cal.rod_id);
    let werr = |path: &Path, problem: String| StoreError::Write {
        path: path.to_path_buf(),
        problem,
    };
    std::fs::create_dir_all(&rod_dir).map_err(|e| werr(&rod_dir, e.to_string()))?;
    let text = toml::to_string_pretty(cal).map_err(|e| werr(&rod_dir, e.to_string()))?;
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
            .map_err(|e| werr(&rod_dir, e.to_string()))?;
        std::fs::write(tmp.path(), &text).map_err(|e| werr(tmp.path(), e.to_string()))?;
        // persist_noclobber: never replaces an existing calibration
        match tmp.persist_noclobber(&path) {
            Ok(_) => return Ok(path),
            Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => seq += 1,
            Err(e) => return Err(werr(&path, e.error.to_string())),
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
            factor_pa_per_v: f,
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
        assert_eq!(pick("2026-02-15").unwrap(), 1.0);
        assert_eq!(pick("2026-03-01T10:00:00+00:00").unwrap(), 3.0);
        assert_eq!(pick("2027-01-01").unwrap(), 3.0);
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
