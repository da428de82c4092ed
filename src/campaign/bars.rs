//! The campaign's split-Hopkinson bar shots (issue 50): a record of a shot that is not a
//! blast shot but names its bar (`bar = NAME` in its metadata, or in the manifest) and its
//! specimen (`specimen.length_mm`, `specimen.diameter_mm`) is reduced by [`crate::shpb`]
//! (one-wave, compression, its channels by name) and listed with its fitted Eq 4.1 law
//! beside the library's law of the material it names (`specimen.material`).

use super::input::Input;
use crate::physics::bar::kolsky::Method;
use crate::physics::material::Envelope;
use crate::shpb::{Align, Mode, Request};

/// The metadata key naming a record's bar.
pub const BAR_KEY: &str = "bar";

/// One bar shot of the campaign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BarShotRow {
    pub file: String,
    pub shot_id: String,
    pub bar: String,
    pub material: Option<String>,
    pub strain_rate_per_s: Option<f64>,
    pub peak_stress_pa: f64,
    pub peak_strain: f64,
    pub plateau_stress_pa: Option<f64>,
    pub densification_strain: Option<f64>,
    /// The law fitted to the shot, and the library's for its material (when it has one).
    pub fitted: Option<Envelope>,
    pub fit_residual: Option<f64>,
    pub library: Option<Envelope>,
    /// Share of the loaded time the faces balanced within 5%.
    pub balance_share: f64,
    pub warnings: Vec<String>,
    /// The whole reduction (its waves, balance and curves), for the shot's page in the
    /// campaign's report; not in the summary's JSON, which holds the figures above.
    #[serde(skip)]
    pub reduced: Box<crate::shpb::BarShot>,
}

/// Reduce the loaded records that are bar shots: each one reduced leaves `skipped`, each one
/// that cannot be has its reason there instead of "not a blast shot".
pub(super) fn reduce(loaded: &[Input], skipped: &mut Vec<(String, String)>) -> Vec<BarShotRow> {
    let mut rows = Vec::new();
    for i in loaded {
        let h = &i.header;
        if h.shot_kind().is_blast() {
            continue;
        }
        let Some(bar) = h.meta.get(BAR_KEY).map(|v| v.to_string()) else {
            continue;
        };
        let file = &i.info.file;
        match one(i, &bar) {
            Ok(row) => {
                rows.push(row);
                skipped.retain(|s| &s.0 != file);
            }
            Err(why) => {
                for s in skipped.iter_mut().filter(|s| &s.0 == file) {
                    s.1 = format!("a bar shot on bar {bar} that cannot be reduced: {why}");
                }
            }
        }
    }
    rows
}

fn one(i: &Input, bar: &str) -> Result<BarShotRow, String> {
    let Some(specimen) = crate::shpb::specimen_of(&i.header) else {
        return Err("the record gives no specimen.length_mm and specimen.diameter_mm".into());
    };
    let material = i.header.meta.specimen().material();
    let req = Request {
        bar: crate::lab::bars::resolve(bar).map_err(|e| e.to_string())?,
        specimen,
        incident: vec![],
        transmitted: vec![],
        mode: Mode::Compression,
        method: Method::OneWave,
        dispersion: false,
        align: Align::None,
    };
    let record = i.record().map_err(|e| e.to_string())?;
    let s = crate::shpb::reduce(&record, &i.info.file, &req).map_err(|e| e.to_string())?;
    let library = material
        .as_deref()
        .and_then(|m| crate::lab::materials::resolve(m).ok())
        .and_then(|m| m.envelope);
    let foam = s.foam.as_ref();
    Ok(BarShotRow {
        file: i.info.file.clone(),
        shot_id: s.shot_id.clone(),
        bar: bar.to_string(),
        material,
        strain_rate_per_s: foam.map(|f| f.strain_rate_per_s),
        peak_stress_pa: s.peak_stress_pa,
        peak_strain: s.peak_strain,
        plateau_stress_pa: foam.and_then(|f| f.plateau_stress_pa),
        densification_strain: foam.and_then(|f| f.densification_strain),
        fitted: foam.and_then(|f| f.fit).map(|f| f.envelope),
        fit_residual: foam.and_then(|f| f.fit).map(|f| f.residual_rel),
        library,
        balance_share: s.balance.share_within,
        warnings: s.warnings.clone(),
        reduced: Box::new(s),
    })
}
