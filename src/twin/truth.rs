//! What the twin knows about a shot it made (`ID.truth.json` beside the record), as one type
//! written by the twin and read by the campaign's truth checks: the rod, the trigger, the
//! applied blast and, for a foam shot, the specimen, the transmitted stress the physics put
//! on the rod face and the RPPL's figures. Fields are in the order of the file; sections a
//! direct shot does not have are absent.

use crate::physics::rod::Segment;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    pub shot_id: String,
    pub kind: String,
    pub generator: Generator,
    pub rod: RodTruth,
    pub trigger: TriggerTruth,
    pub applied: AppliedTruth,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specimen: Option<SpecimenTruth>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmitted: Option<TransmittedTruth>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rppl: Option<RpplTruth>,
    /// Per channel, the samples the ADC clipped (high and low).
    pub clipped_samples: serde_json::Map<String, serde_json::Value>,
    /// The record file, once written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The instrument faults made on the record ([`super::faults`]); the figures above are
    /// those of sound instruments.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<String>,
    /// Each channel's actual sensitivity over the one its record states, where the scenario
    /// states their uncertainty ([`super::instruments::Instruments::drawn`]); the figures
    /// above are the physics', so a reduction's figures differ from them by these.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub instrument_errors: std::collections::BTreeMap<String, f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Generator {
    pub blastlab_version: String,
    pub scenario: String,
    pub seed: u64,
    pub blast: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RodTruth {
    pub factor_pa_per_v: f64,
    pub ring_period_s: f64,
    pub gauge_delay_s: f64,
    pub static_gain: f64,
    pub segments: Vec<Segment>,
    pub damping_ratio: f64,
    pub e_pa: f64,
    pub rho_kg_m3: f64,
    pub gauge_x_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriggerTruth {
    pub level_pa: f64,
    pub blast_time_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AppliedTruth {
    pub arrival_s: f64,
    pub peak_pa: f64,
    pub impulse_pa_s: f64,
    pub positive_duration_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecimenTruth {
    pub material: String,
    pub density_kg_m3: f64,
    pub length_m: f64,
    pub diameter_m: f64,
    pub cells: usize,
    pub sigma_p0_pa: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransmittedTruth {
    pub arrival_s: f64,
    pub peak_pa: f64,
    pub peak_time_s: f64,
    pub plateau_pa: Option<f64>,
    pub plateau_window_s: Option<[f64; 2]>,
    pub plateau_start_s: Option<f64>,
    pub plateau_duration_s: Option<f64>,
    pub peak_over_plateau: Option<f64>,
    pub enhancement_ratio: Option<f64>,
    pub enhanced: bool,
    pub above_applied: bool,
    pub peak_over_applied: f64,
    pub regime: String,
    pub impulse_pa_s: f64,
    pub applied_impulse_pa_s: f64,
    pub positive_impulse_pa_s: f64,
    /// The stress the twin put on the rod face, every 4th sample, to 0.1 Pa.
    pub history: History,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct History {
    pub t0_s: f64,
    pub dt_s: f64,
    pub pa: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RpplTruth {
    pub sigma0_pa: f64,
    pub eps_d: f64,
    pub t_c_s: Option<f64>,
    pub l_cr_m: Option<f64>,
    pub length_over_l_cr: Option<f64>,
}

impl Truth {
    /// The truth file beside a record (`ID.truth.json`), if there is one that reads as a
    /// shot's truth.
    pub fn beside(record: &std::path::Path) -> Option<Truth> {
        let stem = record.file_stem()?;
        let p = record.with_file_name(format!("{}.truth.json", stem.to_string_lossy()));
        serde_json::from_str(&crate::io::read_text(&p).ok()?).ok()
    }
}
