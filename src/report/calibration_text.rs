//! A rod's calibration as text: what `blastlab calibrate` and `blastlab calibration list`
//! print (the CLI prints these and nothing of its own), the same values as their `--json`.

#![warn(missing_docs)]

use crate::calibration::fit::RodFit;
use crate::calibration::store::Entry;
use std::path::Path;

/// The fit of rod `rod` as a person reads it: the factor with its uncertainty and its
/// parts, the other reference's factor, the ring period and the window, a row a shot, the
/// warnings, and where it was saved.
pub fn fit(f: &RodFit, rod: &str, saved: Option<&Path>) -> String {
    let mut o = String::new();
    let all = &f.combined;
    say!(
        o,
        "rod {}: {:.5e} Pa/V +- {:.2}% from {} shot(s){}",
        rod,
        all.factor_pa_per_v,
        100.0 * all.uncertainty_rel,
        f.shots.len(),
        if f.consistent { "" } else { "  INCONSISTENT" }
    );
    say!(
        o,
        "  uncertainty: shots' spread {:.2}%, the fit's choices {:.2}%, the references {:.2}%",
        100.0 * all.spread_rel,
        100.0 * all.systematic_rel,
        100.0 * all.references_rel
    );
    if let Some((n, v)) = &all.other_reference {
        say!(
            o,
            "  against {n}: {v:.5e} Pa/V ({:+.2}%)",
            100.0 * (v / all.factor_pa_per_v - 1.0)
        );
    }
    if let Some(r) = f.ring_period_s {
        say!(
            o,
            "ring period {:.2} us, filter window {:.2} us",
            r * 1e6,
            f.filter_window_s * 1e6
        );
    }
    say!(
        o,
        "  {:<16} {:>14} {:>10} {:>10}  agrees",
        "shot",
        "Pa/V",
        "lag (us)",
        "residual"
    );
    for sh in &f.shots {
        say!(
            o,
            "  {:<16} {:>14.5e} {:>10.2} {:>9.2}%  {}",
            sh.shot_id,
            sh.factor_pa_per_v,
            sh.lag_s * 1e6,
            100.0 * sh.residual_rel,
            if sh.agrees { "yes" } else { "NO" }
        );
    }
    for w in &f.warnings {
        say!(o, "warning: {w}");
    }
    if let Some(p) = saved {
        say!(o, "saved {}", p.display());
    }
    o
}

/// The stored calibrations `entries` of the folder `dir`, one line each (oldest first).
pub fn list(entries: &[Entry], dir: &Path) -> String {
    let mut o = String::new();
    if entries.is_empty() {
        say!(o, "no calibrations in {}", dir.display());
    }
    for e in entries {
        say!(
            o,
            "{:<10} {:<14} {:>13.5e} Pa/V +- {:.2}%  {}",
            e.calibration.rod_id,
            e.stem,
            e.calibration.factor_pa_per_v,
            100.0 * e.calibration.uncertainty_rel,
            e.path.display()
        );
    }
    o
}

/// `calibration list --json`.
pub fn list_json(entries: &[Entry]) -> serde_json::Value {
    use serde_json::json;
    let v: Vec<_> = entries
        .iter()
        .map(|e| json!({"rod_id": e.calibration.rod_id, "date": e.calibration.date, "file": e.path, "factor_pa_per_v": e.calibration.factor_pa_per_v, "uncertainty_rel": e.calibration.uncertainty_rel, "consistent": e.calibration.consistent}))
        .collect();
    json!({ "calibrations": v })
}

/// One stored calibration as `calibration show` prints it: its file, then its TOML.
pub fn show(e: &Entry) -> Result<String, toml::ser::Error> {
    Ok(format!(
        "# {}\n{}",
        e.path.display(),
        toml::to_string_pretty(&e.calibration)?
    ))
}
