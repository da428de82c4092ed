//! The campaign's pressure-only shots (issue 48): a blast shot's record with pressure
//! transducers and no strain gauges (a tube's commissioning shot, a free-field or
//! reflected-pressure calibration) is not a calibration's direct shot nor a foam shot to
//! bracket. It is reduced for what its pressures hold ([`crate::reduce::pressure`]: P1's
//! peak, impulse and positive phase, the incident shock's speed from P2 to P1, the reflected
//! to incident ratio), with no rod and no calibration, and listed in a table of its own.

use super::input::Input;
use super::CampaignError;
use crate::reduce::pressure::PressureShot;
use rayon::prelude::*;

/// Every loaded blast shot that is pressure-only, reduced in parallel, in input order.
pub(super) fn reduce(loaded: &[Input]) -> Result<Vec<PressureShot>, CampaignError> {
    loaded
        .par_iter()
        .filter(|i| i.pressure_only && i.header.shot_kind().is_blast())
        .map(|i| {
            let record = i.record()?;
            crate::reduce::pressure::shot(&record)
                .map(|s| s.with_source(&i.info.file, &i.info.sha256))
                .map_err(|source| CampaignError::Shot {
                    file: i.info.file.clone(),
                    source,
                })
        })
        .collect()
}
