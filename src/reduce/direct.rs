//! A direct-blast shot reduced against the calibration in use (Sec 5.3.3, Figs 5.11-5.12):
//! the rod's calibrated stress beside P1 and the reference (P2), and the factor the shot
//! itself implies against each, so a drift of the rod or its gauges shows up the day it
//! happens. No foam model runs on a direct shot.

use crate::calibration::choose::UsedCalibration;
use crate::calibration::fit::fit_shot;
use crate::dsp::condition::{Conditioned, FACE_CHANNEL};
use serde::Serialize;

/// A drift of the implied factor beyond this (or beyond three times the calibration's
/// stated uncertainty, when larger) is a warning.
pub const DRIFT_WARNING: f64 = 0.03;

/// The factor one reference implies.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Implied {
    pub reference: String,
    pub factor_pa_per_v: f64,
    /// implied / used - 1.
    pub drift_rel: f64,
    pub residual_rel: f64,
    pub lag_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct DirectCheck {
    /// The peak of the filtered, calibrated gauge mean.
    pub rod_peak_pa: f64,
    pub p1_peak_pa: Option<f64>,
    pub reference_peak_pa: Option<f64>,
    pub against_reference: Option<Implied>,
    pub against_p1: Option<Implied>,
}

fn peak(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The drift check of a conditioned direct shot.
pub fn check(
    c: &Conditioned,
    cal: &UsedCalibration,
    reference: &str,
    gauge_delay_s: Option<f64>,
    warnings: &mut Vec<String>,
) -> DirectCheck {
    let rod = c.transmitted_pa.as_ref().map_or(f64::NAN, |s| peak(s));
    let mut implied = |r: &str| -> Option<Implied> {
        match fit_shot(c, r, gauge_delay_s) {
            Ok(f) => Some(Implied {
                reference: r.to_string(),
                factor_pa_per_v: f.factor_pa_per_v,
                drift_rel: f.factor_pa_per_v / cal.factor_pa_per_v - 1.0,
                residual_rel: f.residual_rel,
                lag_s: f.lag_s,
            }),
            Err(e) => {
                warnings.push(format!("no factor against {r}: {e}"));
                None
            }
        }
    };
    let against_reference = implied(reference);
    let against_p1 = (reference != FACE_CHANNEL)
        .then(|| implied(FACE_CHANNEL))
        .flatten();
    let limit = cal
        .uncertainty_rel
        .map_or(DRIFT_WARNING, |u| (3.0 * u).max(DRIFT_WARNING));
    if let Some(i) = &against_reference {
        if i.drift_rel.abs() > limit {
            warnings.push(format!(
                "this shot implies a factor {:+.1}% from the calibration's (against {}): has the rod or a gauge changed?",
                100.0 * i.drift_rel,
                i.reference
            ));
        }
    }
    DirectCheck {
        rod_peak_pa: rod,
        p1_peak_pa: c.pressure(FACE_CHANNEL).map(|p| peak(&p.pa)),
        reference_peak_pa: c.pressure(reference).map(|p| peak(&p.pa)),
        against_reference,
        against_p1,
    }
}
