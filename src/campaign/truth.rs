//! The digital twin's truth beside a campaign's recovered figures: read only for records
//! that have an `ID.truth.json` beside them (the twin's), never for a lab's own.

use super::{InputFile, RodCalibration};
use crate::record::ShotKind;
use crate::reduce::ShotReduction;
use serde::Serialize;
use std::collections::BTreeSet;
use std::path::Path;

/// A shot's recovered figures against the digital twin's truth (`ID.truth.json` beside a
/// record the twin made): used only when the file is there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthShot {
    pub shot_id: String,
    pub figures: Vec<TruthCheck>,
    /// (true, recovered) regime of a foam shot.
    pub regime: Option<(String, String)>,
}

/// One recovered figure against the truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthCheck {
    pub figure: &'static str,
    pub truth: f64,
    pub recovered: f64,
    pub rel: f64,
}

/// The truth checks of the shots whose records have a truth file beside them.
pub(super) fn truth_checks(
    inputs: &[InputFile],
    shots: &[ShotReduction],
    rods: &[RodCalibration],
) -> Vec<TruthShot> {
    let mut all = Vec::new();
    let mut rods_done = BTreeSet::new();
    for s in shots {
        let Some(info) = inputs.iter().find(|i| i.shot_id == s.shot_id) else {
            continue;
        };
        let Some(t) = crate::twin::truth::Truth::beside(Path::new(&info.file)) else {
            continue;
        };
        let mut out = Vec::new();
        let mut add = |figure: &'static str, truth: Option<f64>, recovered: Option<f64>| {
            if let (Some(a), Some(b)) = (truth, recovered) {
                if a != 0.0 {
                    out.push(TruthCheck {
                        figure,
                        truth: a,
                        recovered: b,
                        rel: b / a - 1.0,
                    });
                }
            }
        };
        if let Some(rod) = s.rod_id.clone().or(Some("R1".into())) {
            if let Some(rc) = rods.iter().find(|r| r.rod_id == rod) {
                if rods_done.insert(rod) {
                    add(
                        "rod factor (Pa/V)",
                        Some(t.rod.factor_pa_per_v),
                        Some(rc.fit.combined.factor_pa_per_v),
                    );
                    add(
                        "ring period (s)",
                        Some(t.rod.ring_period_s),
                        rc.fit.ring_period_s,
                    );
                }
            }
        }
        let truth_tr = t.transmitted.as_ref();
        if let Some(tr) = &s.transmitted {
            add(
                "plateau (Pa)",
                truth_tr.and_then(|x| x.plateau_pa),
                tr.plateau_pa,
            );
            add(
                "transmitted impulse (Pa s)",
                truth_tr.map(|x| x.positive_impulse_pa_s),
                Some(tr.impulse_pa_s),
            );
        }
        if let Some(a) = &s.applied {
            if s.kind == ShotKind::Foam {
                add(
                    "applied impulse (Pa s)",
                    Some(t.applied.impulse_pa_s),
                    Some(a.impulse_pa_s),
                );
            }
        }
        let regime = match (&s.transmitted, truth_tr) {
            (Some(tr), Some(want)) => Some((want.regime.clone(), tr.regime.to_string())),
            _ => None,
        };
        if !out.is_empty() || regime.is_some() {
            all.push(TruthShot {
                shot_id: s.shot_id.clone(),
                figures: out,
                regime,
            });
        }
    }
    all
}
