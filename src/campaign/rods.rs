//! The rods a campaign calibrates on its own direct shots (against P2, Sec 5.3.3): one fit a
//! rod over its direct shots ([`crate::calibration::fit::fit_rod`]), the calibration as it
//! would be stored, and the choice each of the rod's foam shots then takes.

use super::input::{read_with, Input};
use super::{CampaignError, CampaignSettings, InputFile};
use crate::calibration::choose::CalibrationChoice;
use crate::calibration::fit::{fit_rod, DirectShot, RodFit};
use crate::record::{Record, ShotKind};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeSet;

/// The rod calibrations the campaign made.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RodCalibration {
    pub rod_id: String,
    pub fit: RodFit,
    /// The same shots against P1 (at the rod's face), beside the reference.
    pub against_p1_factor_pa_per_v: Option<f64>,
    /// The calibration as it would be stored.
    pub calibration: crate::calibration::store::Calibration,
}

impl RodCalibration {
    /// The choice the rod's shots take: this calibration, saying where it came from.
    pub(super) fn choice(&self, reference: &str) -> CalibrationChoice {
        CalibrationChoice::Made {
            calibration: Box::new(self.calibration.clone()),
            source: format!(
                "the campaign's {} direct shot(s) on rod {}, against {reference}",
                self.fit.shots.len(),
                self.rod_id
            ),
        }
    }
}

/// Each rod of the campaign's direct shots calibrated on them against the settings'
/// reference (the records whose header alone was kept are read: their samples are fitted);
/// the fits' warnings, and a disagreement between the shots, are added to `warnings`.
pub(super) fn calibrate(
    loaded: &mut [Input],
    settings: &CampaignSettings,
    warnings: &mut Vec<String>,
) -> Result<Vec<RodCalibration>, CampaignError> {
    loaded
        .par_iter_mut()
        .filter(|i| {
            i.record.is_none() && i.header.shot_kind() == ShotKind::Direct && !i.pressure_only
        })
        .map(|i| -> Result<(), CampaignError> {
            i.record = Some(read_with(&i.path, &i.sets, i.parts.as_ref())?.1);
            Ok(())
        })
        // the first refusal in input order, whichever finished first
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<(), _>>()?;
    // a pressure-only shot has no gauges to calibrate: the campaign reduces it for its
    // pressures ([`super::pressures`])
    let direct: Vec<(&Record, &InputFile)> = loaded
        .iter()
        .filter(|i| !i.pressure_only)
        .filter_map(|i| Some((i.record.as_ref()?, &i.info)))
        .filter(|(r, _)| r.shot_kind() == ShotKind::Direct)
        .collect();
    let rod_ids: BTreeSet<String> = direct.iter().map(|(r, _)| r.rod_id()).collect();
    let mut rods = Vec::new();
    for rod in rod_ids {
        let shots: Vec<DirectShot> = direct
            .iter()
            .filter(|(r, _)| r.rod_id() == rod)
            .map(|(r, i)| DirectShot {
                record: r,
                file: &i.file,
                sha256: &i.sha256,
            })
            .collect();
        rods.push(calibrate_rod(&rod, &shots, settings, warnings)?);
    }
    Ok(rods)
}

/// One rod calibrated on its direct shots.
fn calibrate_rod(
    rod: &str,
    shots: &[DirectShot],
    settings: &CampaignSettings,
    warnings: &mut Vec<String>,
) -> Result<RodCalibration, CampaignError> {
    let window = crate::dsp::window::Window::Auto;
    // the gauges' lag behind the face from the rod's description
    let description = crate::lab::rods::resolve(rod, settings.rods_dir.as_deref()).ok();
    let delay = description.as_ref().map(|d| d.rod().gauge_delay_s());
    let fit = fit_rod(shots, rod, &settings.reference, window, delay).map_err(|source| {
        CampaignError::Calibration {
            rod: rod.to_string(),
            source: Box::new(source),
        }
    })?;
    // the fit made the other reference's factor beside its own
    let against_p1 = fit
        .combined
        .other_reference
        .as_ref()
        .filter(|(n, _)| n == crate::dsp::condition::FACE_CHANNEL)
        .map(|(_, f)| *f);
    for w in &fit.warnings {
        warnings.push(format!("rod {rod}: {w}"));
    }
    if !fit.consistent {
        warnings.push(format!(
            "rod {rod}: the direct shots' factors disagree (see the per-shot factors)"
        ));
    }
    let mut calibration = fit.calibration(fit.newest_date().unwrap_or_else(|| "1970-01-01".into()));
    calibration.rod = description;
    Ok(RodCalibration {
        rod_id: rod.to_string(),
        fit,
        against_p1_factor_pa_per_v: against_p1,
        calibration,
    })
}
