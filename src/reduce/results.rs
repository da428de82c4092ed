//! What a reduction gives: one shot's figures ([`ShotReduction`]), each part of it typed and
//! serialisable (the JSON of `reduce --json`, docs/REDUCTION.md's keys).

use super::{direct, threat, uncertainty};
use crate::analysis::pulse::Regime;
use crate::calibration::choose::UsedCalibration;
use crate::compare::Comparison;
use crate::record::{Record, ShotKind};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// The Friedlander fit of the applied pressure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FriedlanderFit {
    pub peak_pa: f64,
    pub duration_s: f64,
    pub decay: f64,
    pub impulse_pa_s: f64,
    /// ||fit - P1|| / ||P1|| over the fitted phase.
    pub residual_rel: f64,
}

/// The applied pressure's figures (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Applied {
    pub channel: String,
    pub arrival_s: f64,
    /// The incident shock's arrival when P1 showed it before the reflected one.
    pub incident_arrival_s: Option<f64>,
    pub peak_pa: f64,
    pub raw_max_pa: f64,
    pub impulse_pa_s: f64,
    pub positive_duration_s: f64,
    pub friedlander: Option<FriedlanderFit>,
    /// The expanded uncertainties (k = 2) of the peak, the impulse and the duration
    /// ([`uncertainty`]).
    #[serde(default)]
    pub peak_uncertainty_pa: Option<f64>,
    #[serde(default)]
    pub impulse_uncertainty_pa_s: Option<f64>,
    #[serde(default)]
    pub positive_duration_uncertainty_s: Option<f64>,
}

/// The transmitted stress's figures ([`crate::analysis::pulse`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transmitted {
    pub arrival_s: f64,
    pub plateau_pa: Option<f64>,
    pub plateau_start_s: Option<f64>,
    pub plateau_duration_s: Option<f64>,
    /// Why there is no plateau, when there is none.
    pub no_plateau: Option<Cow<'static, str>>,
    pub peak_pa: f64,
    pub peak_time_s: f64,
    pub impulse_pa_s: f64,
    pub enhanced: bool,
    pub enhancement_ratio: Option<f64>,
    pub regime: Regime,
    /// The calibration's relative standard uncertainty (with the gauges left out), one of
    /// the sources of the figures' uncertainties below.
    pub uncertainty_rel: Option<f64>,
    /// The expanded uncertainties (k = 2) of the figures, from every source
    /// ([`uncertainty`]).
    pub plateau_uncertainty_pa: Option<f64>,
    pub peak_uncertainty_pa: Option<f64>,
    #[serde(default)]
    pub impulse_uncertainty_pa_s: Option<f64>,
    #[serde(default)]
    pub enhancement_ratio_uncertainty: Option<f64>,
    /// How sure the verdicts are, given the figures' uncertainties
    /// ([`uncertainty::verdicts`]).
    #[serde(default)]
    pub verdicts: Option<uncertainty::Verdicts>,
}

/// The specimen as the metadata describes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Specimen {
    pub material: String,
    pub length_m: f64,
    pub diameter_m: Option<f64>,
    pub density_kg_m3: f64,
    /// Post-test strains between ruler marks, loaded end first (`specimen.residual_strain`).
    pub residual_strain: Option<Vec<f64>>,
    /// The marks' spacing (`specimen.mark_spacing_mm`), m.
    pub mark_spacing_m: Option<f64>,
}

/// The histories behind the figures, on the record's samples (not serialised).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Traces {
    pub t_s: Vec<f64>,
    /// The sample interval and the trigger's sample (time 0).
    pub dt_s: f64,
    pub trigger: usize,
    /// The sample of the applied pressure's (reflected) arrival, the models' load start.
    pub applied_arrival: Option<usize>,
    pub applied_pa: Vec<f64>,
    /// The filtered, calibrated gauge mean (foam: the transmitted stress).
    pub transmitted_pa: Vec<f64>,
    /// The unfiltered gauge mean times the factor (direct shots' plot).
    pub raw_gauges_pa: Vec<f64>,
    /// The running impulses (momentum per area, Fig 5.13 b and 5.19 c, d) of the applied
    /// pressure from its reflected arrival and of the transmitted stress from the end of the
    /// quiet part before the shot (where the pulses are searched, at or before the trigger):
    /// signed integrals, as the momentum is (Pa s).
    pub applied_impulse_pa_s: Vec<f64>,
    pub transmitted_impulse_pa_s: Vec<f64>,
}

/// The running integral of `x` from the sample `from` (zero before).
pub fn running_impulse(x: &[f64], from: usize, dt: f64) -> Vec<f64> {
    let mut acc = 0.0;
    x.iter()
        .enumerate()
        .map(|(i, v)| {
            if i >= from {
                acc += v * dt;
            }
            acc
        })
        .collect()
}

/// The file a reduction came from (provenance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Source {
    pub file: String,
    pub sha256: String,
    pub blastlab_version: Cow<'static, str>,
}

/// One shot reduced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShotReduction {
    pub shot_id: String,
    /// Set by [`ShotReduction::with_source`] when the record came from a file.
    pub source: Option<Source>,
    pub kind: ShotKind,
    pub rod_id: Option<String>,
    pub date: Option<String>,
    pub calibration: UsedCalibration,
    pub ring_period_s: Option<f64>,
    pub filter_window_s: f64,
    pub window_source: String,
    pub bending_ratio: f64,
    pub specimen: Option<Specimen>,
    pub applied: Option<Applied>,
    pub transmitted: Option<Transmitted>,
    pub impulse_ratio: Option<f64>,
    /// The impulse ratio's expanded uncertainty (k = 2).
    #[serde(default)]
    pub impulse_ratio_uncertainty: Option<f64>,
    /// Every figure's budget: its sources, their shares, what was not stated
    /// ([`uncertainty`]).
    #[serde(default)]
    pub uncertainty: Option<uncertainty::Budget>,
    pub models: Comparison,
    pub direct: Option<direct::DirectCheck>,
    /// Every checked channel's verdict, its evidence and the action taken
    /// ([`crate::dsp::health`]).
    pub instruments: Vec<crate::dsp::health::Finding>,
    pub warnings: Vec<String>,
    /// The threat the shot was compared with (`reduce --threat`, [`threat::compare`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threat: Option<threat::ThreatComparison>,
    #[serde(skip)]
    pub traces: Option<Traces>,
    #[serde(skip)]
    pub filtered: Option<Record>,
    /// The rod a foam shot's models took as their support (its description's source).
    #[serde(skip)]
    pub rod: Option<crate::lab::rods::RodDescription>,
}

impl ShotReduction {
    /// Name the file the record came from: in the result and in the filtered record's
    /// provenance keys.
    pub fn with_source(mut self, file: &str, sha256: &str) -> Self {
        if let Some(f) = &mut self.filtered {
            f.stamp_provenance("reduce", file, sha256);
        }
        self.source = Some(Source {
            file: file.to_string(),
            sha256: sha256.to_string(),
            blastlab_version: Cow::Borrowed(crate::VERSION),
        });
        self
    }
}
