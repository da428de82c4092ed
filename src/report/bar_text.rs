//! A bar shot as text: what `blastlab shpb` prints (the CLI prints this and nothing of its
//! own), the same values as its `--json` and its page ([`super::bar_page`]).

#![warn(missing_docs)]

use crate::shpb::outputs::NoMaterial;
use crate::shpb::{BarShot, Mode};
use std::path::Path;

/// The bar shot `s` of the record `path` as a person reads it: the setup, the waves' timing,
/// the peaks, the faces' balance, a foam's figures and its Eq 4.1 fit, where its material
/// file went (`out`: the folder of `--out`), the warnings.
pub fn text(
    s: &BarShot,
    path: &str,
    material: &Result<String, NoMaterial>,
    out: Option<&Path>,
) -> String {
    let mut o = String::new();
    let us = |t: f64| t * 1e6;
    say!(
        o,
        "{path}: bar shot {} on bar {}, specimen {:.2} mm x {:.2} mm, {} ({}{})",
        s.shot_id,
        s.bar,
        s.specimen.length_m * 1e3,
        s.specimen.diameter_m * 1e3,
        match s.mode {
            Mode::Compression => "compression",
            Mode::Tension => "tension",
        },
        s.method.as_str(),
        s.dispersion
            .map(|d| format!(", {d} dispersion"))
            .unwrap_or_default()
    );
    say!(
        o,
        "  incident {} (pulse {:.1} us), transmitted {} (its foot {:.1} us past the bars' travel: the specimen's transit); {}",
        s.incident_channels.join("+"),
        us(s.timing.incident_duration_s),
        s.transmitted_channels.join("+"),
        us(s.timing.specimen_transit_s),
        if s.timing.alignment_bound_s > 0.0 {
            format!(
                "reflected aligned by {:+.2} us within +-{:.2} us",
                us(s.timing.alignment_s),
                us(s.timing.alignment_bound_s)
            )
        } else {
            "waves timed by the bar's gauge distances and wave speed".into()
        }
    );
    say!(
        o,
        "  peak stress {:.3} MPa, peak strain {:.4}, peak strain rate {:.0} /s (engineering, compression positive)",
        s.peak_stress_pa / 1e6,
        s.peak_strain,
        s.peak_strain_rate_per_s
    );
    match (s.balance.from_s, s.balance.to_s) {
        (Some(a), Some(b)) => say!(
        o,
            "  balance |2 (F1 - F2) / (F1 + F2)| <= {:.0}% from {:.1} us to {:.1} us ({:.0}% of the loaded time)",
            100.0 * s.balance.tolerance,
            us(a),
            us(b),
            100.0 * s.balance.share_within
        ),
        _ => say!(o, "  balance: never within {:.0}%", 100.0 * s.balance.tolerance),
    }
    if let Some(f) = &s.foam {
        let reached = format!("not reached by {:.3}", s.peak_strain);
        let opt = |v: Option<f64>, k: f64, d: usize| {
            v.map(|v| format!("{:.*}", d, v * k))
                .unwrap_or_else(|| reached.clone())
        };
        say!(
        o,
            "  foam: plateau {} MPa, densification strain {}, energy absorbed {:.3} MJ/m3, at {:.0} /s",
            opt(f.plateau_stress_pa, 1e-6, 3),
            opt(f.densification_strain, 1.0, 3),
            f.energy_per_volume_j_m3 / 1e6,
            f.strain_rate_per_s
        );
        match &f.fit {
            Some(fit) => say!(
        o,
                "  Eq 4.1: E {:.4e} Pa, A {:.5}, alpha {:.4}, eps_p0 {:.5} (sigma_p0 {:.3} MPa), residual {:.2}%",
                fit.envelope.e_pa,
                fit.envelope.a,
                fit.envelope.alpha,
                fit.envelope.eps_p0,
                fit.envelope.sigma_p0() / 1e6,
                100.0 * fit.residual_rel
            ),
            None => say!(o, "  Eq 4.1: not fitted (no concave part beyond the elastic line)"),
        }
    }
    match (material, out) {
        (Ok(_), Some(dir)) => say!(
            o,
            "  material: {}/material.toml (use it as --material {}/material.toml)",
            dir.display(),
            dir.display()
        ),
        (Ok(_), None) => say!(o, "  material: written with --out DIR (DIR/material.toml)"),
        (Err(why), _) if s.foam.is_some() => say!(o, "  material: none: {why}"),
        _ => {}
    }
    for w in &s.warnings {
        say!(o, "warning: {w}");
    }
    o
}
