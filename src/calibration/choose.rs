//! Which calibration a reduction uses: a factor given by hand, a named calibration file,
//! or the newest stored calibration of the record's `rod_id` dated on or before its `date`
//! (Sec 5.3.3: the rod is recalibrated from time to time; a shot is reduced with the
//! calibration in force when it was fired).

use super::store::{self, StoreError, FACTOR_RANGE};
use crate::record::Record;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// How to find the calibration.
#[derive(Debug, Clone, PartialEq)]
pub enum CalibrationChoice {
    /// A factor in Pa per volt of the filtered gauge mean, given by hand.
    Factor(f64),
    /// A calibration file, or `ROD/DATE` under the store folder.
    Named { name: String, dir: PathBuf },
    /// The newest of the record's rod dated on or before the record (the default).
    Store(PathBuf),
    /// A calibration already made (a campaign's own direct shots), with its description.
    Made {
        calibration: Box<store::Calibration>,
        source: String,
    },
}

impl CalibrationChoice {
    /// The calibration a user names: a factor in Pa per volt (positive and finite), or a
    /// stored calibration (a file, or `ROD/DATE` under `dir`); `None` when neither is given
    /// (the caller's default: the store, or a campaign's own direct shots). Both at once is
    /// refused: which one was meant cannot be told.
    pub fn given(
        factor: Option<f64>,
        name: Option<String>,
        dir: PathBuf,
    ) -> Result<Option<Self>, ChooseError> {
        match (factor, name) {
            (Some(_), Some(_)) => Err(ChooseError::Both),
            (Some(f), None) if plausible(f) => Ok(Some(CalibrationChoice::Factor(f))),
            (Some(f), None) => Err(ChooseError::BadFactor(f)),
            (None, Some(name)) => Ok(Some(CalibrationChoice::Named { name, dir })),
            (None, None) => Ok(None),
        }
    }
}

/// A factor given by hand gets the store's plausibility range ([`FACTOR_RANGE`]): one of
/// 1e300 reduced to `nrmse inf` with exit 0 (issue 49).
pub fn plausible(f: f64) -> bool {
    f.is_finite() && (FACTOR_RANGE.0..=FACTOR_RANGE.1).contains(&f)
}

/// The store folder: `dir`, else `$BLASTLAB_CALIBRATION_DIR`, else `./calibration`.
pub fn store_dir(dir: Option<&Path>) -> PathBuf {
    match dir {
        Some(d) => d.to_path_buf(),
        None => std::env::var_os("BLASTLAB_CALIBRATION_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("calibration")),
    }
}

/// The calibration a reduction used.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct UsedCalibration {
    pub factor_pa_per_v: f64,
    /// Relative standard uncertainty of the factor (None for a factor given by hand).
    pub uncertainty_rel: Option<f64>,
    /// Where it came from, for a person: the file, or "given with --factor".
    pub source: String,
    pub file: Option<PathBuf>,
    pub rod_id: Option<String>,
    pub date: Option<String>,
    /// The filter window stored with it (the rod's ring period from its direct shots).
    pub filter_window_s: Option<f64>,
    pub ring_period_s: Option<f64>,
    #[serde(skip)]
    pub rod: Option<crate::lab::rods::RodDescription>,
}

/// Why no calibration could be had.
#[derive(Debug, thiserror::Error)]
pub enum ChooseError {
    #[error("calibration factor {0:e}: expected a factor of {lo:e} to {hi:e} Pa per volt (a rod's plausible range; the seed's R1 is about 6.1e5)", lo = FACTOR_RANGE.0, hi = FACTOR_RANGE.1)]
    BadFactor(f64),
    #[error("give a calibration factor or a stored calibration, not both")]
    Both,
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{shot}: no rod_id in the record's metadata: give --calibration or --factor (or set rod_id)")]
    NoRod { shot: String },
    #[error(
        "{shot}: no date in the record's metadata: give --calibration or --factor (or set date)"
    )]
    NoDate { shot: String },
    #[error("{file}: the stored factor {factor} is not a positive, finite number")]
    BadStored { file: String, factor: f64 },
}

impl crate::error::Blame for ChooseError {
    fn is_bad_input(&self) -> bool {
        match self {
            ChooseError::Store(s) => s.is_bad_input(),
            _ => true,
        }
    }
}

fn used(
    cal: &store::Calibration,
    source: String,
    file: Option<PathBuf>,
) -> Result<UsedCalibration, ChooseError> {
    let f = cal.factor_pa_per_v;
    if !(f.is_finite() && f > 0.0) {
        return Err(ChooseError::BadStored {
            file: source,
            factor: f,
        });
    }
    let positive = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
    Ok(UsedCalibration {
        factor_pa_per_v: f,
        uncertainty_rel: Some(cal.uncertainty_rel),
        source,
        file,
        rod_id: Some(cal.rod_id.clone()),
        date: Some(cal.date.clone()),
        filter_window_s: positive(cal.filter_window_s),
        ring_period_s: positive(cal.ring_period_s),
        rod: cal.rod.clone(),
    })
}

/// The calibration `choice` gives for `record`.
pub fn choose(choice: &CalibrationChoice, record: &Record) -> Result<UsedCalibration, ChooseError> {
    match choice {
        CalibrationChoice::Factor(f) => {
            if !plausible(*f) {
                return Err(ChooseError::BadFactor(*f));
            }
            Ok(UsedCalibration {
                factor_pa_per_v: *f,
                uncertainty_rel: None,
                source: "given with --factor".into(),
                file: None,
                rod_id: record.meta.get("rod_id").map(|v| v.to_string()),
                date: None,
                filter_window_s: None,
                ring_period_s: None,
                rod: None,
            })
        }
        CalibrationChoice::Named { name, dir } => {
            let p = Path::new(name);
            let path = if p.is_file() {
                p.to_path_buf()
            } else {
                dir.join(format!("{name}.toml"))
            };
            let cal = store::load(&path)?;
            used(&cal, path.display().to_string(), Some(path))
        }
        CalibrationChoice::Store(dir) => {
            let shot = record.shot_id();
            let rod = record
                .meta
                .get("rod_id")
                .map(|v| v.to_string())
                .ok_or_else(|| ChooseError::NoRod { shot: shot.clone() })?;
            let date = record
                .meta
                .get("date")
                .map(|v| v.to_string())
                .ok_or(ChooseError::NoDate { shot })?;
            let e = store::newest_for(dir, &rod, &date)?;
            used(&e.calibration, e.path.display().to_string(), Some(e.path))
        }
        CalibrationChoice::Made {
            calibration,
            source,
        } => used(calibration, source.clone(), None),
    }
}

/// The calibration `choice` gives for `record`, or none when the choice is the store's
/// default ([`CalibrationChoice::Store`]) and the shot names no rod or no date, or its rod
/// has no calibration stored on or before the shot: a shot that may stay in volts
/// (`filter`'s default: the gauge mean in volts, no transmitted stress). A named calibration
/// that cannot be found, a factor out of range or a damaged store are still errors.
pub fn choose_if_any(
    choice: &CalibrationChoice,
    record: &Record,
) -> Result<Option<UsedCalibration>, ChooseError> {
    match choose(choice, record) {
        Ok(u) => Ok(Some(u)),
        Err(
            ChooseError::NoRod { .. }
            | ChooseError::NoDate { .. }
            | ChooseError::Store(StoreError::NoneFor { .. }),
        ) if matches!(choice, CalibrationChoice::Store(_)) => Ok(None),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::synthetic::lab_like_record;

    #[test]
    fn the_store_may_have_nothing_for_a_shot_but_a_named_calibration_must_exist() {
        let empty = std::env::temp_dir().join(format!("blastlab-choose-{}", std::process::id()));
        std::fs::create_dir_all(&empty).unwrap();
        let shot = lab_like_record("S1", 2000, 1);
        let store = CalibrationChoice::Store(empty.clone());
        // nothing stored for R1: the shot stays in volts
        assert!(choose_if_any(&store, &shot).unwrap().is_none());
        assert!(matches!(
            choose(&store, &shot),
            Err(ChooseError::Store(StoreError::NoneFor { .. }))
        ));
        let mut no_rod = shot.clone();
        no_rod.meta.remove("rod_id");
        assert!(choose_if_any(&store, &no_rod).unwrap().is_none());
        // a calibration the user names is found or refused, never skipped
        let named = CalibrationChoice::Named {
            name: "R1/2026-01-01".into(),
            dir: empty.clone(),
        };
        assert!(choose_if_any(&named, &shot).is_err());
        let factor = CalibrationChoice::Factor(6.1e5);
        let u = choose_if_any(&factor, &shot).unwrap().unwrap();
        assert_eq!(u.factor_pa_per_v, 6.1e5);
        assert!(choose_if_any(&CalibrationChoice::Factor(-1.0), &shot).is_err());
        std::fs::remove_dir_all(&empty).unwrap();
    }
}
